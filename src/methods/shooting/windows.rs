//! What the Lyapunov exponent says of motion with no period: two successive tangent-map
//! windows and the exponent against its own error bound.

use super::system::{Pair, Searched};
use super::{APERIODIC_SAMPLES, CHAOS_EXPONENT};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::model::{Model, State};
use crate::solution::Verdict;
use crate::space::Space;

/// Two successive windows' exponents from one state, and the second window sampled.
#[derive(Debug, Clone)]
pub struct Windows<S: Space> {
    /// The exponent of each window, 1/s.
    pub exponents: [f64; 2],
    /// Where the second window ended.
    pub end: S,
    /// The second window's start and [`APERIODIC_SAMPLES`] samples a period over `sampled`
    /// periods (one pass of the flow for both).
    pub window: (S, Vec<S>),
    /// The periods sampled: [`super::aperiodic_window`] of the search.
    pub sampled: u32,
    /// The excitation period, to take the exponents per period.
    period: f64,
}

impl<S: Space> Windows<S> {
    /// The mean exponent, 1/s.
    pub fn mean(&self) -> f64 {
        0.5 * (self.exponents[0] + self.exponents[1])
    }

    /// The exponent's own error bound per excitation period: half the windows' spread, and
    /// never below [`CHAOS_EXPONENT`] (a window of bounded neutral motion reads a few 1e-4
    /// either way: table1_b01 undamped at w = 10 read 3.5e-4 a period).
    pub fn bound(&self) -> f64 {
        let [a, b] = self.exponents.map(|x| x * self.period);
        (0.5 * (a - b).abs()).max(CHAOS_EXPONENT)
    }

    /// The mean exponent per excitation period.
    pub fn per_period(&self) -> f64 {
        self.mean() * self.period
    }

    /// The verdict the exponent backs: chaotic where it is positive beyond its bound,
    /// contracting (onto an orbit longer than the search's) where negative beyond it,
    /// quasi-periodic where both windows read zero within [`CHAOS_EXPONENT`]; else undecided.
    pub fn verdict(&self) -> Verdict {
        let m = self.per_period();
        let [a, b] = self.exponents.map(|x| x * self.period);
        if m > self.bound() {
            Verdict::Chaotic
        } else if m < -self.bound() {
            Verdict::LongPeriod
        } else if a.abs().max(b.abs()) <= CHAOS_EXPONENT {
            Verdict::QuasiPeriodic
        } else {
            Verdict::Aperiodic
        }
    }
}

/// The exponents of two successive windows of `periods` (the first from z unless given, the
/// second's first `sampled` periods sampled for the measurement).
pub(super) fn two_windows<S: Space>(
    system: &dyn Searched<S>,
    z: S,
    first: Option<f64>,
    (periods, sampled): (usize, u32),
    control: &Control,
) -> Result<Windows<S>> {
    let (first, middle) = match first {
        Some(exponent) => (exponent, z),
        None => {
            let (exponent, middle, _) = tangent_run(system, z, periods, 0, control)?;
            (exponent, middle)
        }
    };
    let (second, end, samples) = tangent_run(system, middle.clone(), periods, sampled as usize, control)?;
    Ok(Windows { exponents: [first, second], end, window: (middle, samples), sampled, period: system.period() })
}

/// The largest Lyapunov exponent over `periods` excitation periods from z, from the tangent
/// map renormalised every period.
pub fn lyapunov_exponent(flow: &dyn Flow, model: &Model, z: State, periods: usize, control: &Control) -> Result<f64> {
    Ok(tangent_run(&Pair { flow, model }, z, periods, 0, control)?.0)
}

/// The Lyapunov exponent over `periods` periods from z, the state it ends in, and
/// [`APERIODIC_SAMPLES`] samples a period over the first `sampled` periods (the run goes on
/// without the tangent map where `sampled` is the longer).
fn tangent_run<S: Space>(
    system: &dyn Searched<S>,
    mut z: S,
    periods: usize,
    sampled: usize,
    control: &Control,
) -> Result<(f64, S, Vec<S>)> {
    let (flow, period) = (system.flow(), system.period());
    let mut tangent = z.filled(1.0);
    let mut sum = 0.0;
    let growth = system.growth(&z);
    let dt = period / APERIODIC_SAMPLES as f64;
    let times: Vec<f64> = (0..APERIODIC_SAMPLES).map(|i| i as f64 * dt).collect();
    let mut samples = Vec::with_capacity(sampled * APERIODIC_SAMPLES);
    for n in 1..=periods.max(sampled) {
        control.check()?;
        let at: &[f64] = if n <= sampled { &times } else { &[] };
        let run = flow.run(0.0, z, period, at, n <= periods).map_err(|e| growth.explain(e, n as f64 * period))?;
        growth.check(&run.end, n as f64 * period)?;
        samples.extend(run.samples);
        if n > periods {
            z = run.end;
            continue;
        }
        let m = run.jacobian.ok_or_else(|| Error::Solver("the flow returned no state transition matrix".into()))?;
        sum += advance_tangent::<S>(&mut tangent, &m)?;
        z = run.end;
    }
    Ok((sum / (periods as f64 * period), z, samples))
}

/// Moves the unit tangent vector by a period's monodromy; ln of how much it grew.
pub(super) fn advance_tangent<S: Space>(tangent: &mut S, m: &S::Matrix) -> Result<f64> {
    let next = S::apply(m, tangent);
    let norm = next.norm_in(&next.filled(1.0));
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(Error::Solver("the tangent map degenerated".into()));
    }
    *tangent = next.divided(norm);
    Ok(norm.ln())
}
