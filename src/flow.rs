//! The time-domain interface shared by the exact solver and the integrator: advance the
//! state over an interval, with the state transition matrix when asked, and dense samples.

use crate::error::Result;
use crate::linalg::Mat2;
use crate::model::State;

/// How a flow's error begins when its numbers overflowed (a response growing without bound
/// within one run), so callers can say so.
pub const NOT_FINITE: &str = "the solution left the finite numbers";

/// What one run of a flow returns.
#[derive(Debug, Clone, Default)]
pub struct FlowResult {
    /// The state at the end time.
    pub end: State,
    /// dz(t1) / dz(t0), when asked for.
    pub jacobian: Option<Mat2>,
    /// The state at each requested sample time.
    pub samples: Vec<State>,
    /// How many times |d| = b was crossed.
    pub crossings: usize,
}

/// A solver of the initial value problem.
pub trait Flow: Sync {
    /// Advances from (t0, z0) to t1 and samples the state at `times` (ascending, within
    /// [t0, t1]).
    fn run(&self, t0: f64, z0: State, t1: f64, times: &[f64], jacobian: bool) -> Result<FlowResult>;

    /// The state at t1 from (t0, z0) with the state transition matrix.
    fn transition(&self, t0: f64, z0: State, t1: f64) -> Result<(State, Mat2)> {
        let run = self.run(t0, z0, t1, &[], true)?;
        let jacobian = run
            .jacobian
            .ok_or_else(|| crate::error::Error::Solver("the flow returned no state transition matrix".into()))?;
        Ok((run.end, jacobian))
    }
}
