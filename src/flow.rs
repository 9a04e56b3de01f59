//! The time-domain interface shared by the exact solver and the integrator: advance the
//! state over an interval, with the state transition matrix when asked, and dense samples.

use crate::error::Result;
use crate::linalg::{mat_mul, spectral_radius, IDENTITY};
use crate::model::State;
use crate::space::Space;

/// What one run of a flow returns.
#[derive(Debug, Clone, Default)]
pub struct FlowResult<S: Space = State> {
    /// The state at the end time.
    pub end: S,
    /// dz(t1) / dz(t0), when asked for.
    pub jacobian: Option<S::Matrix>,
    /// The state at each requested sample time.
    pub samples: Vec<S>,
    /// How many times |d| = b was crossed.
    pub crossings: usize,
}

/// A solver of the initial value problem, on one gear pair's state unless told otherwise.
pub trait Flow<S: Space = State>: Sync {
    /// Advances from (t0, z0) to t1 and samples the state at `times` (ascending, within
    /// [t0, t1]).
    fn run(&self, t0: f64, z0: S, t1: f64, times: &[f64], jacobian: bool) -> Result<FlowResult<S>>;

    /// The relative accuracy of the end state of a run over `span`: what a Newton iteration on
    /// it can reach (0 for the exact solver, whose error is rounding).
    fn accuracy(&self, _span: f64) -> f64 {
        0.0
    }

    /// The state at t1 from (t0, z0) with the state transition matrix.
    fn transition(&self, t0: f64, z0: S, t1: f64) -> Result<(S, S::Matrix)> {
        let run = self.run(t0, z0, t1, &[], true)?;
        let jacobian = run
            .jacobian
            .ok_or_else(|| crate::error::Error::Solver("the flow returned no state transition matrix".into()))?;
        Ok((run.end, jacobian))
    }
}

/// ln of the spectral radius of the state transition matrix over [t0, t1] from z0, the
/// product taken over `pieces` equal parts rescaled as they are multiplied, so that a strongly
/// damped monodromy (exp(-(C/I) T) below the smallest double, as at w = 5e-5) keeps its
/// exponent instead of ln 0.
pub(crate) fn log_spectral_radius(flow: &dyn Flow, t0: f64, z0: State, t1: f64, pieces: usize) -> Result<f64> {
    let pieces = pieces.max(1);
    let (mut m, mut log_scale, mut z) = (IDENTITY, 0.0, z0);
    for k in 0..pieces {
        let a = t0 + (t1 - t0) * k as f64 / pieces as f64;
        let b = if k + 1 == pieces { t1 } else { t0 + (t1 - t0) * (k + 1) as f64 / pieces as f64 };
        let (end, piece) = flow.transition(a, z, b)?;
        m = mat_mul(&piece, &m);
        let size = m.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
        if !(size > 0.0 && size.is_finite()) {
            return Err(crate::error::Error::Solver("the state transition matrix degenerated".into()));
        }
        m = m.map(|row| row.map(|x| x / size));
        log_scale += size.ln();
        z = end;
    }
    Ok(log_scale + spectral_radius(&m).ln())
}

/// Pieces for [`log_spectral_radius`] over `span` at damping rate `c` (C/I): each decays by
/// about e^-1 at most, so an integrator's absolute tolerance on the variational part stays
/// small against it.
pub(crate) fn pieces_for(c: f64, span: f64) -> usize {
    ((c * span / 2.0).ceil() as usize).clamp(1, 1_000_000)
}
