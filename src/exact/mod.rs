//! The exact piecewise solution (the paper's "discretization", sec. 3): the closed form inside
//! each stage, the exact time at which |d| = b is crossed, and a restart in the next stage.
//! The state transition matrix is the product of the stage propagators: fs is continuous,
//! so the crossings add no jump (the saltation matrix is the identity).

pub mod stage;

use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::linalg::{mat_mul, IDENTITY};
use crate::model::{Model, Stage, State};
use stage::{Segment, StageDynamics};

/// More crossings than this in one run means chattering: reported, never looped forever.
const MAX_CROSSINGS: usize = 50_000_000;

/// Search steps per period of the fastest oscillation: small enough that no interval holds two
/// extrema of d, so a grazing touch shows as a sign change of d'.
const STEPS_PER_PERIOD: f64 = 16.0;

/// The exact solver for one model.
#[derive(Debug, Clone)]
pub struct ExactFlow {
    model: Model,
    back: StageDynamics,
    clearance: StageDynamics,
    drive: StageDynamics,
}

impl ExactFlow {
    pub fn new(model: &Model) -> Self {
        ExactFlow {
            model: model.clone(),
            back: StageDynamics::new(model, Stage::Back),
            clearance: StageDynamics::new(model, Stage::Clearance),
            drive: StageDynamics::new(model, Stage::Drive),
        }
    }

    fn dynamics(&self, stage: Stage) -> &StageDynamics {
        match stage {
            Stage::Back => &self.back,
            Stage::Clearance => &self.clearance,
            Stage::Drive => &self.drive,
        }
    }

    /// The boundaries of a stage as (position, +1 for an upper bound / -1 for a lower one).
    fn boundaries(&self, stage: Stage) -> &'static [(f64, f64)] {
        if self.model.half_backlash == 0.0 {
            return &[];
        }
        match stage {
            Stage::Back => &[(-1.0, 1.0)],
            Stage::Clearance => &[(-1.0, -1.0), (1.0, 1.0)],
            Stage::Drive => &[(1.0, -1.0)],
        }
    }

    /// The first tau in (0, horizon] at which the segment leaves its stage, if any.
    fn find_exit(&self, segment: &Segment, horizon: f64) -> Option<f64> {
        let bounds = self.boundaries(segment.dynamics.stage);
        if bounds.is_empty() {
            return None;
        }
        let b = self.model.half_backlash;
        // q > 0 inside; q' and q'' follow from the state and the stage acceleration.
        let gap = |tau: f64, which: usize| -> (f64, f64, f64) {
            let (unit, side) = bounds[which];
            let z = segment.state(tau);
            let acc = segment.dynamics.acceleration(segment.start + tau, z);
            (side * (unit * b - z[0]), -side * z[1], -side * acc)
        };
        let step = (std::f64::consts::TAU / segment.dynamics.fastest / STEPS_PER_PERIOD).min(horizon);
        let mut left = 0.0;
        // At most two boundaries: a fixed array keeps the hot loop free of allocation.
        let mut at_left = [(0.0, 0.0, 0.0); 2];
        for (i, slot) in at_left.iter_mut().enumerate().take(bounds.len()) {
            *slot = gap(0.0, i);
        }
        let at_left = &mut at_left[..bounds.len()];
        loop {
            let right = (left + step).min(horizon);
            let mut best: Option<f64> = None;
            for (i, &(q_left, dq_left, _)) in at_left.iter().enumerate() {
                let (q_right, dq_right, _) = gap(right, i);
                let root = if q_right < 0.0 {
                    Some(self.bracketed_exit(&gap, i, left, q_left, right))
                } else if dq_left < 0.0 && dq_right > 0.0 {
                    // A minimum of q inside: a grazing touch crosses if it dips below zero.
                    let turn = refine_root(
                        |t| {
                            let g = gap(t, i);
                            (g.1, g.2)
                        },
                        left,
                        dq_left,
                        right,
                    );
                    let q_turn = gap(turn, i).0;
                    (q_turn < 0.0).then(|| self.bracketed_exit(&gap, i, left, q_left, turn))
                } else {
                    None
                };
                if let Some(r) = root {
                    best = Some(best.map_or(r, |x: f64| x.min(r)));
                }
            }
            if best.is_some() {
                return best;
            }
            if right >= horizon {
                return None;
            }
            left = right;
            for (i, slot) in at_left.iter_mut().enumerate() {
                *slot = gap(left, i);
            }
        }
    }

    /// The crossing inside [left, right] where q(left) >= 0 > q(right).
    fn bracketed_exit(
        &self,
        gap: &impl Fn(f64, usize) -> (f64, f64, f64),
        which: usize,
        mut left: f64,
        mut q_left: f64,
        right: f64,
    ) -> f64 {
        if q_left <= 0.0 {
            // Starting on the boundary: move the left end inside, off the root at the start.
            let mut probe = right;
            for _ in 0..80 {
                probe = left + 0.5 * (probe - left);
                let q = gap(probe, which).0;
                if q > 0.0 {
                    q_left = q;
                    left = probe;
                    break;
                }
            }
            if q_left <= 0.0 {
                return probe;
            }
        }
        refine_root(
            |t| {
                let g = gap(t, which);
                (g.0, g.1)
            },
            left,
            q_left,
            right,
        )
    }
}

impl Flow for ExactFlow {
    fn run(&self, t0: f64, z0: State, t1: f64, times: &[f64], jacobian: bool) -> Result<FlowResult> {
        if t1.is_nan() || t0.is_nan() || t1 < t0 || !z0.iter().all(|x| x.is_finite()) {
            return Err(Error::Solver(format!("bad interval [{t0}, {t1}] or state {z0:?}")));
        }
        let b = self.model.half_backlash;
        let mut t = t0;
        let mut z = z0;
        let mut stage = self.model.stage_at(t, z);
        let mut transition = IDENTITY;
        let mut samples = Vec::with_capacity(times.len());
        let mut next_sample = 0;
        let mut crossings = 0;
        loop {
            let dynamics = self.dynamics(stage);
            let segment = Segment::new(dynamics, t, z);
            let exit = self.find_exit(&segment, t1 - t);
            let span = exit.unwrap_or(t1 - t);
            while next_sample < times.len() && times[next_sample] <= t + span {
                samples.push(segment.state((times[next_sample] - t).max(0.0)));
                next_sample += 1;
            }
            if jacobian {
                transition = mat_mul(&dynamics.propagator(span), &transition);
            }
            z = segment.state(span);
            match exit {
                None => {
                    t = t1;
                    break;
                }
                Some(_) => {
                    t += span;
                    // Land exactly on the boundary the motion crossed.
                    z[0] = if z[0] > 0.0 { b } else { -b };
                    stage = self.model.stage_at(t, z);
                    crossings += 1;
                    if crossings > MAX_CROSSINGS {
                        return Err(Error::Solver(format!(
                            "more than {MAX_CROSSINGS} crossings of |d| = b before t = {t}: chattering"
                        )));
                    }
                }
            }
        }
        debug_assert!(t == t1);
        while next_sample < times.len() {
            samples.push(z);
            next_sample += 1;
        }
        if !z.iter().all(|x| x.is_finite()) {
            return Err(Error::Solver(format!("the solution left the finite numbers by t = {t1}")));
        }
        Ok(FlowResult { end: z, jacobian: jacobian.then_some(transition), samples, crossings })
    }
}

/// Safeguarded Newton on a bracket [a, b] where f changes sign; f returns (f, f').
/// Converges to machine precision; returns the end of the final bracket on b's side of the
/// root, so the state there has crossed.
fn refine_root(f: impl Fn(f64) -> (f64, f64), mut a: f64, mut fa: f64, mut b: f64) -> f64 {
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == (fa > 0.0) {
            a = x;
            fa = fx;
        } else {
            b = x;
        }
        if (b - a).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-300 {
            return b;
        }
        let newton = x - fx / dfx;
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        x = if newton.is_finite() && newton > lo && newton < hi && (newton - x).abs() < 0.5 * (hi - lo) {
            newton
        } else {
            0.5 * (a + b)
        };
    }
    b
}
