//! Least-squares polynomial fits of the restoring function fs over [-range, range] (the
//! paper's Figs. 3 and 4), used by the perturbation method and the polynomial Ritz variants.

use crate::error::{Error, Result};
use crate::model::{Model, Restoring};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// fs(d) ~ sum_p coefficients\[i\] d^powers\[i\] (odd powers: fs is odd).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolynomialFit {
    /// The half-width of the fitted interval \[-range, range\].
    pub range: f64,
    /// The powers of d, odd and ascending.
    pub powers: Vec<u32>,
    /// The coefficient of each power.
    pub coefficients: Vec<f64>,
}

impl PolynomialFit {
    /// The fitted fs at d.
    pub fn value(&self, d: f64) -> f64 {
        self.powers.iter().zip(&self.coefficients).map(|(&p, c)| c * d.powi(p as i32)).sum()
    }

    /// The fitted fs' at d.
    pub fn slope(&self, d: f64) -> f64 {
        self.powers
            .iter()
            .zip(&self.coefficients)
            .filter(|(&p, _)| p > 0)
            .map(|(&p, c)| c * p as f64 * d.powi(p as i32 - 1))
            .sum()
    }

    /// The coefficient of d^power (0 when absent).
    pub fn coefficient(&self, power: u32) -> f64 {
        self.powers.iter().position(|&p| p == power).map_or(0.0, |i| self.coefficients[i])
    }
}

/// The least-squares odd polynomial of degree `order` (1, 3, 5, ...) through fs on
/// [-range, range]. Solved in x = d / range, where the normal equations are well conditioned.
pub fn fit_restoring(model: &Model, range: f64, order: u32) -> Result<PolynomialFit> {
    fit_function(&model.restoring_function(), range, order)
}

/// The cubic fit's coefficients of d and d^3, as [`fit_function`] of order 3 gives them but
/// without allocating: the perturbation method's root search calls it thousands of times.
pub(crate) fn cubic_coefficients(fs: &Restoring, range: f64) -> Result<[f64; 2]> {
    if !(range.is_finite() && range > 0.0) {
        return Err(Error::Input(format!("fit range {range} must be > 0")));
    }
    const POWERS: [u32; 2] = [1, 3];
    let gram = |i: usize, j: usize| 2.0 / (POWERS[i] + POWERS[j] + 1) as f64;
    let rhs =
        |i: usize| (fs.moment(range, POWERS[i]) - fs.moment(-range, POWERS[i])) / range.powi(POWERS[i] as i32 + 1);
    let x = Matrix2::from_fn(gram)
        .lu()
        .solve(&Vector2::from_fn(|i, _| rhs(i)))
        .ok_or_else(|| Error::Solver("singular fit".into()))?;
    Ok([x[0] / range, x[1] / range.powi(3)])
}

/// [`fit_restoring`] of a restoring function already built (the perturbation method fits
/// at every step of its root search).
pub(crate) fn fit_function(fs: &Restoring, range: f64, order: u32) -> Result<PolynomialFit> {
    if !(range.is_finite() && range > 0.0) || order.is_multiple_of(2) || order > 9 {
        return Err(Error::Input(format!("fit range {range} must be > 0 and the order odd from 1 to 9 (got {order})")));
    }
    let powers: Vec<u32> = (1..=order).step_by(2).collect();
    let n = powers.len();
    // In x: G_ij = int_{-1}^{1} x^(pi+pj) dx, rhs_i = int fs(R x) x^pi dx.
    let gram = |i: usize, j: usize| 2.0 / (powers[i] + powers[j] + 1) as f64;
    // int_{-1}^{1} fs(R x) x^p dx = int_{-R}^{R} fs(d) d^p dd / R^(p+1), in closed form.
    let rhs =
        |i: usize| (fs.moment(range, powers[i]) - fs.moment(-range, powers[i])) / range.powi(powers[i] as i32 + 1);
    // Fixed-size solves for the common orders: this runs in the perturbation's inner loop.
    let singular = || Error::Solver("singular fit".into());
    let x: Vec<f64> = match n {
        1 => vec![rhs(0) / gram(0, 0)],
        2 => Matrix2::from_fn(gram)
            .lu()
            .solve(&Vector2::from_fn(|i, _| rhs(i)))
            .ok_or_else(singular)?
            .as_slice()
            .to_vec(),
        3 => Matrix3::from_fn(gram)
            .lu()
            .solve(&Vector3::from_fn(|i, _| rhs(i)))
            .ok_or_else(singular)?
            .as_slice()
            .to_vec(),
        _ => DMatrix::from_fn(n, n, gram)
            .lu()
            .solve(&DVector::from_fn(n, |i, _| rhs(i)))
            .ok_or_else(singular)?
            .as_slice()
            .to_vec(),
    };
    // fs(R x) ~ sum c_x x^p, so fs(d) ~ sum c_x (d / R)^p.
    let coefficients = powers.iter().enumerate().map(|(i, &p)| x[i] / range.powi(p as i32)).collect();
    Ok(PolynomialFit { range, powers, coefficients })
}

/// The default fit range: a few of the nearer clearance, so the fit sees both stages (the
/// problem's own displacement scale where there is no clearance). The nearer one: a far side
/// the motion never reaches (b- = 1e10) would spread the fit over nothing it does.
pub fn default_range(model: &Model) -> f64 {
    let b =
        [model.drive_clearance, model.back_clearance].into_iter().filter(|b| *b > 0.0).fold(f64::INFINITY, f64::min);
    if b.is_finite() {
        3.0 * b
    } else {
        3.0 * model.displacement_scale()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The allocation-free cubic fit is the general one of order 3.
    #[test]
    fn cubic_coefficients_are_the_cubic_fit() {
        let model = Model::default().with_half_backlash(0.1);
        let fs = model.restoring_function();
        for range in [0.05, 0.3, 2.0, 40.0] {
            let f = fit_restoring(&model, range, 3).unwrap();
            assert_eq!(cubic_coefficients(&fs, range).unwrap(), [f.coefficient(1), f.coefficient(3)], "{range}");
        }
        assert!(cubic_coefficients(&fs, 0.0).is_err());
    }

    #[test]
    fn linear_fs_fits_exactly_and_fits_minimise_the_error() {
        let linear = Model { stiffness_ratio: 1.0, ..Model::default() };
        let f = fit_restoring(&linear, 2.5, 3).unwrap();
        assert!((f.coefficient(1) - 1.0).abs() < 1e-12 && f.coefficient(3).abs() < 1e-12);
        let model = Model { stiffness_ratio: 0.25, ..Model::default() }.with_half_backlash(1.0);
        let f = fit_restoring(&model, 3.0, 3).unwrap();
        // Perturbing a coefficient can only raise the integrated squared error.
        let err = |c1: f64, c3: f64| -> f64 {
            (0..=6000)
                .map(|i| -3.0 + 6.0 * i as f64 / 6000.0)
                .map(|d| (model.restoring(d) - c1 * d - c3 * d * d * d).powi(2))
                .sum()
        };
        let best = err(f.coefficient(1), f.coefficient(3));
        for (dc1, dc3) in [(1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-4), (0.0, -1e-4)] {
            assert!(err(f.coefficient(1) + dc1, f.coefficient(3) + dc3) > best);
        }
        assert!(f.coefficient(3) > 0.0, "a stiffening fit");
    }
}
