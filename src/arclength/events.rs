//! The test functions of a branch's events, written once for a state of any dimension: each
//! changes sign where its event lies between two points of the branch.
//! - fold: the parameter's component of the tangent (the branch turns back);
//! - period doubling: det(M + I) (a Floquet multiplier crosses -1);
//! - Neimark-Sacker: the product of lambda_i lambda_j - 1 over the pairs of multipliers (a complex
//!   pair crosses the unit circle; a pair of real multipliers whose product is 1, a neutral saddle,
//!   changes it too and is told apart by [`is_neimark_sacker`]).
//!
//! A grazing's test, the count of times the orbit's relative motion crosses a breakpoint, lives
//! with the orbit's measures (`continuation::orbit::crossings`): it needs the orbit's samples.

use crate::space::Space;
use nalgebra::DVector;

/// The fold's test: the component of the branch's tangent along the parameter's unknown.
pub fn fold(tangent: &DVector<f64>, parameter: usize) -> f64 {
    tangent[parameter]
}

/// A fold's condition on an orbit: det(M - I), zero where a multiplier is +1.
pub(crate) fn fold_multiplier<S: Space>(monodromy: &S::Matrix) -> f64 {
    S::shifted_determinant(monodromy, 1.0)
}

/// The period doubling's test: det(M + I).
pub fn doubling<S: Space>(monodromy: &S::Matrix) -> f64 {
    S::shifted_determinant(monodromy, -1.0)
}

/// The Neimark-Sacker test: prod over i < j of (lambda_i lambda_j - 1), real for a real M
/// (conjugate pairs give conjugate factors). One damped degree of freedom has det M < 1, so it
/// never vanishes there; with two or more it can.
pub fn neimark_sacker<S: Space>(monodromy: &S::Matrix) -> f64 {
    let values = S::eigenvalues(monodromy);
    let (mut re, mut im) = (1.0f64, 0.0f64);
    for i in 0..values.len() {
        for j in i + 1..values.len() {
            let [a, b] = values[i];
            let [c, d] = values[j];
            let (pr, pi) = (a * c - b * d - 1.0, a * d + b * c);
            (re, im) = (re * pr - im * pi, re * pi + im * pr);
        }
    }
    re
}

/// True where the multipliers nearest the unit circle, at `monodromy`, are a complex pair: the
/// Neimark-Sacker test changed sign for a torus, not a neutral saddle.
pub fn is_neimark_sacker<S: Space>(monodromy: &S::Matrix) -> bool {
    let values = S::eigenvalues(monodromy);
    values
        .iter()
        .min_by(|x, y| (x[0].hypot(x[1]) - 1.0).abs().total_cmp(&(y[0].hypot(y[1]) - 1.0).abs()))
        .is_some_and(|v| v[1] != 0.0)
}

/// True where the test function changed sign between two points.
pub fn changed(a: f64, b: f64) -> bool {
    a * b < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A map of four states: a rotation by 0.7 rad scaled by r in the first plane, and a
    /// contraction by 0.3 and 0.5 in the second.
    fn synthetic(r: f64) -> DMatrix<f64> {
        let (c, s) = (0.7f64.cos(), 0.7f64.sin());
        let mut m = DMatrix::zeros(4, 4);
        m[(0, 0)] = r * c;
        m[(0, 1)] = -r * s;
        m[(1, 0)] = r * s;
        m[(1, 1)] = r * c;
        m[(2, 2)] = 0.3;
        m[(3, 3)] = 0.5;
        m
    }

    #[test]
    fn the_neimark_sacker_test_changes_sign_where_a_complex_pair_crosses_the_unit_circle() {
        let radii: Vec<f64> = (0..20).map(|i| 0.905 + 0.01 * i as f64).collect();
        let tests: Vec<f64> = radii.iter().map(|&r| neimark_sacker::<DVector<f64>>(&synthetic(r))).collect();
        let crossings: Vec<usize> = (1..tests.len()).filter(|&i| changed(tests[i - 1], tests[i])).collect();
        // r^2 - 1 is the only factor that vanishes: once, between r = 0.995 and 1.005.
        assert_eq!(crossings, vec![10]);
        assert!(neimark_sacker::<DVector<f64>>(&synthetic(1.0)).abs() < 1e-12);
        assert!(is_neimark_sacker::<DVector<f64>>(&synthetic(1.0)));
        // The test agrees with its closed form: (r^2 - 1) times the other five factors.
        let r: f64 = 1.05;
        let (c, s) = (r * 0.7f64.cos(), r * 0.7f64.sin());
        let mut expected = r * r - 1.0;
        for mu in [0.3, 0.5] {
            // (lambda mu - 1)(conj(lambda) mu - 1) = |lambda mu - 1|^2.
            expected *= (c * mu - 1.0).powi(2) + (s * mu).powi(2);
        }
        expected *= 0.3 * 0.5 - 1.0;
        let got = neimark_sacker::<DVector<f64>>(&synthetic(r));
        assert!((got - expected).abs() < 1e-12 * expected.abs(), "{got} {expected}");
        // No other test sees it: no multiplier at +1 or -1.
        assert!(doubling::<DVector<f64>>(&synthetic(1.0)).abs() > 0.1);
    }

    #[test]
    fn a_neutral_saddle_changes_the_test_but_is_no_neimark_sacker() {
        let saddle = |k: f64| DMatrix::from_diagonal(&DVector::from_column_slice(&[2.0, k / 2.0]));
        assert!(changed(neimark_sacker::<DVector<f64>>(&saddle(0.9)), neimark_sacker::<DVector<f64>>(&saddle(1.1))));
        assert!(!is_neimark_sacker::<DVector<f64>>(&saddle(1.0)));
    }

    #[test]
    fn one_damped_degree_of_freedom_never_meets_the_neimark_sacker_condition() {
        // det M = exp(-C T) < 1: the test lambda_1 lambda_2 - 1 = det M - 1 stays negative.
        let m: crate::linalg::Mat2 = [[0.2, 1.3], [-0.7, 0.4]];
        let det = crate::linalg::determinant(&m);
        let test = neimark_sacker::<crate::model::State>(&m);
        assert!((test - (det - 1.0)).abs() < 1e-14 && test < 0.0);
        // det(M + I) by the 2x2 form.
        assert_eq!(doubling::<crate::model::State>(&m), (m[0][0] + 1.0) * (m[1][1] + 1.0) - m[0][1] * m[1][0]);
    }
}
