//! The time-domain interface shared by the exact solver and the integrator: advance the
//! state over an interval, with the state transition matrix when asked, and dense samples.

use crate::error::Result;
pub use crate::exact::stage::{mat_mul, Mat2, IDENTITY};
use crate::model::State;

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
}

/// Eigenvalues of a 2x2 matrix as (re, im) pairs, largest modulus first.
pub fn eigenvalues(m: &Mat2) -> [[f64; 2]; 2] {
    let trace = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = trace * trace / 4.0 - det;
    let mut pair = if disc >= 0.0 {
        let r = disc.sqrt();
        // The larger root directly, the smaller from the product: no cancellation.
        let big = trace / 2.0 + r.copysign(trace);
        let small = if big != 0.0 { det / big } else { trace / 2.0 - r.copysign(trace) };
        [[big, 0.0], [small, 0.0]]
    } else {
        let i = (-disc).sqrt();
        [[trace / 2.0, i], [trace / 2.0, -i]]
    };
    let modulus = |z: &[f64; 2]| z[0].hypot(z[1]);
    if modulus(&pair[1]) > modulus(&pair[0]) {
        pair.swap(0, 1);
    }
    pair
}

/// Safeguarded Newton on a bracket [a, b] where f changes sign; f returns (f, f').
/// Converges to machine precision; returns the end of the final bracket on b's side of the
/// root, so the state there has crossed.
pub fn refine_root(f: impl Fn(f64) -> (f64, f64), mut a: f64, mut fa: f64, mut b: f64) -> f64 {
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
