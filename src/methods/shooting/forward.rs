//! The forward run of the steady-state search: the motion period by period from a state,
//! Newton shooting wherever its Poincare points recur after m periods, and the last periods'
//! tangent map for the first Lyapunov window.

use super::system::{Bounded, Searched};
use super::{windows::advance_tangent, SearchSettings};
use crate::control::Control;
use crate::error::Result;
use crate::flow::Flow;
use crate::orbit::NewtonSettings;
use crate::space::Space;
use std::collections::VecDeque;

/// Periods between two points kept for the shots at a stable orbit: spread over the first
/// 4000 periods of the run (the default budget), the same points whatever the budget, so that
/// a longer budget shoots from the same points and finds the same orbits.
const SPREAD_EVERY: usize = 250;

/// Points kept for those shots.
pub(super) const SPREAD_POINTS: usize = 16;

/// A periodic orbit the search found: its state at t = 0, the multiple of the excitation
/// period it was shot at, and its monodromy over that multiple.
pub(super) type Found<S> = (S, u32, <S as Space>::Matrix);

/// The motion run forward, with what it needs to notice a period.
pub(super) struct Forward<'a, S: Space> {
    system: &'a dyn Searched<S>,
    settings: &'a SearchSettings,
    /// The unit of each entry of a state.
    pub units: S,
    growth: Box<dyn Bounded<S> + 'a>,
    /// The state now, at t = 0 modulo the excitation period.
    pub z: S,
    /// The Poincare points since the last restart, newest last, at most
    /// [`super::LONG_MULTIPLE`] + 1 of them.
    pub recent: VecDeque<S>,
    /// Poincare points taken every [`SPREAD_EVERY`] periods, the first [`SPREAD_POINTS`]:
    /// starts for shots that look for a stable orbit beside the motion.
    pub spread: VecDeque<S>,
    /// Periods since the last restart.
    since: usize,
    /// The period count before which a shot at each multiple is not tried again.
    tried_at: Vec<usize>,
    /// Periods run in all.
    pub total: usize,
}

impl<'a, S: Space> Forward<'a, S> {
    /// The run from `start` at t = 0.
    pub fn new(system: &'a dyn Searched<S>, settings: &'a SearchSettings, start: S) -> Self {
        let mut recent = VecDeque::with_capacity(super::LONG_MULTIPLE as usize + 1);
        recent.push_back(start.clone());
        Forward {
            system,
            settings,
            units: system.units(),
            growth: system.growth(&start),
            z: start,
            recent,
            spread: VecDeque::with_capacity(SPREAD_POINTS),
            since: 0,
            tried_at: vec![0; super::LONG_MULTIPLE as usize + 1],
            total: 0,
        }
    }

    /// The flow the motion runs on.
    pub fn flow(&self) -> &'a dyn Flow<S> {
        self.system.flow()
    }

    /// Forgets the recurrences so far and goes on from `z` (after a window that moved it).
    pub fn restart(&mut self, z: S) {
        self.recent.clear();
        self.recent.push_back(z.clone());
        self.z = z;
        self.since = 0;
        self.tried_at.iter_mut().for_each(|t| *t = 0);
    }

    /// An orbit a shot found is taken as the steady state: stable, or neutral where the
    /// model is undamped.
    pub fn accepts(&self, monodromy: &S::Matrix) -> bool {
        let radius = S::spectral_radius(monodromy);
        radius < 1.0 - 1e-9 || (self.system.undamped() && radius < 1.0 + 1e-6)
    }

    /// Newton on P^m(z) = z ([`crate::orbit::newton`]) with `iterations` at most, given
    /// up early where only a stable orbit is wanted and it nears an unstable one; the orbit's
    /// state and monodromy.
    pub fn shoot(&self, multiple: u32, z: S, iterations: usize, stable_only: bool) -> Option<(S, S::Matrix)> {
        let span = self.system.period() * multiple as f64;
        let flow = self.system.flow();
        let newton = NewtonSettings {
            // No tighter than the flow can be over the span.
            tolerance: self.settings.tolerance.max(flow.accuracy(span)),
            iterations,
            step_limit: self.settings.newton_step_limit,
            stable_only,
        };
        crate::orbit::newton(flow, span, z, &self.units, &newton).ok().map(|f| (f.state, f.monodromy))
    }

    /// Runs up to `periods` more periods, shooting wherever the Poincare points recur after m
    /// <= `multiples` periods; the first accepted orbit ends the run. The last `tail` periods
    /// carry the tangent map: their exponent (1/s) comes back where the run went through. A
    /// state beyond the growth bound ends the search: the response is unbounded.
    pub fn run(&mut self, periods: usize, multiples: u32, tail: usize, control: &Control) -> Result<Step<S>> {
        let period = self.system.period();
        let flow = self.system.flow();
        let multiples = multiples.min(super::LONG_MULTIPLE) as usize;
        let tail = if tail <= periods { tail } else { 0 };
        let (mut tangent, mut log_sum) = (self.z.filled(1.0), 0.0);
        for n in 1..=periods {
            control.check()?;
            self.total += 1;
            let t = self.total as f64 * period;
            let explain = |e| self.growth.explain(e, t);
            if n + tail > periods {
                let (end, m) = flow.transition(0.0, self.z.clone(), period).map_err(explain)?;
                log_sum += advance_tangent::<S>(&mut tangent, &m)?;
                self.z = end;
            } else {
                self.z = flow.run(0.0, self.z.clone(), period, &[], false).map_err(explain)?.end;
            }
            self.growth.check(&self.z, t)?;
            if self.recent.len() > multiples.max(1) {
                self.recent.pop_front();
            }
            self.recent.push_back(self.z.clone());
            self.since += 1;
            if self.total.is_multiple_of(SPREAD_EVERY) && self.spread.len() < SPREAD_POINTS {
                self.spread.push_back(self.z.clone());
            }
            if let Some(found) = self.recurrence(multiples) {
                return Ok(Step::Periodic(found));
            }
        }
        Ok(Step::Ran { tail_exponent: (tail > 0).then(|| log_sum / (tail as f64 * period)) })
    }

    /// A shot at each multiple m whose Poincare point m periods back is close, backing off
    /// geometrically so a failing shot does not repeat every period.
    fn recurrence(&mut self, multiples: usize) -> Option<Found<S>> {
        let k = self.since;
        let scale = 1.0 + self.z.norm_in(&self.units);
        let newest = self.recent.len() - 1;
        for m in 1..=multiples.min(newest) {
            let gap = self.z.minus(&self.recent[newest - m]).norm_in(&self.units);
            if gap < self.settings.periodicity_gap * scale && k >= self.tried_at[m] {
                self.tried_at[m] = k + (k / 4).max(4);
                if let Some((zp, mp)) = self.shoot(m as u32, self.z.clone(), self.settings.newton_iterations, false) {
                    if self.accepts(&mp) {
                        return Some((zp, m as u32, mp));
                    }
                }
            }
        }
        None
    }
}

/// What a forward run ended with.
pub(super) enum Step<S: Space> {
    /// An accepted orbit.
    Periodic(Found<S>),
    /// The periods ran out; the tail's exponent, where one was asked for.
    Ran { tail_exponent: Option<f64> },
}
