//! The state spaces the periodic-orbit core works in: a state z of dimension 2n (positions and
//! velocities) and its square matrices (state transition, monodromy). One gear pair's state is
//! [`State`], two numbers with the 2x2 algebra of [`crate::linalg`] (fixed size: no allocation
//! in its hot loops, and the same arithmetic as before the core was shared); any other
//! dimension is a [`DVector`] with [`DMatrix`] algebra.

use crate::linalg::{self, Mat2};
use crate::model::State;
use nalgebra::{DMatrix, DVector};

/// A state vector and the algebra shooting, Floquet analysis and continuation need of it.
pub trait Space: Clone + std::fmt::Debug + Send + Sync + 'static {
    /// A square matrix on the space: dz(t1)/dz(t0), the monodromy.
    type Matrix: Clone + std::fmt::Debug + Send + Sync + 'static;

    /// The number of entries, 2n.
    fn dimension(&self) -> usize;

    /// self + a x.
    fn plus_scaled(&self, a: f64, x: &Self) -> Self;

    /// self - x.
    fn minus(&self, x: &Self) -> Self;

    /// a self.
    fn scaled(&self, a: f64) -> Self;

    /// The size of self with entry i measured in units of `scale[i]`: sqrt(sum (z_i / s_i)^2).
    fn norm_in(&self, scale: &Self) -> f64;

    /// Every entry finite.
    fn is_finite(&self) -> bool;

    /// The x with (M - I) x = rhs; None where M - I is singular or x not finite.
    fn solve_shifted(m: &Self::Matrix, rhs: &Self) -> Option<Self>;

    /// The eigenvalues of M (re, im), largest modulus first: Floquet multipliers.
    fn eigenvalues(m: &Self::Matrix) -> Vec<[f64; 2]>;

    /// The largest eigenvalue modulus of M.
    fn spectral_radius(m: &Self::Matrix) -> f64 {
        Self::eigenvalues(m).first().map_or(0.0, |e| e[0].hypot(e[1]))
    }

    /// det(M - shift I): it vanishes where shift is a multiplier (+1 at a fold, -1 at a period
    /// doubling).
    fn shifted_determinant(m: &Self::Matrix, shift: f64) -> f64;

    /// The entries in order.
    fn entries(&self) -> Vec<f64>;

    /// The state with these entries (as many as the space has).
    fn from_entries(entries: &[f64]) -> Self;

    /// Entry (row, column) of M.
    fn matrix_entry(m: &Self::Matrix, row: usize, column: usize) -> f64;

    /// M x.
    fn apply(m: &Self::Matrix, x: &Self) -> Self;

    /// self / a, entry by entry.
    fn divided(&self, a: f64) -> Self;

    /// The state of this dimension with every entry `value`.
    fn filled(&self, value: f64) -> Self;
}

impl Space for State {
    type Matrix = Mat2;

    #[inline]
    fn dimension(&self) -> usize {
        2
    }

    #[inline]
    fn plus_scaled(&self, a: f64, x: &Self) -> Self {
        [self[0] + a * x[0], self[1] + a * x[1]]
    }

    #[inline]
    fn minus(&self, x: &Self) -> Self {
        [self[0] - x[0], self[1] - x[1]]
    }

    #[inline]
    fn scaled(&self, a: f64) -> Self {
        [a * self[0], a * self[1]]
    }

    #[inline]
    fn norm_in(&self, scale: &Self) -> f64 {
        (self[0] / scale[0]).hypot(self[1] / scale[1])
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }

    #[inline]
    fn solve_shifted(m: &Mat2, rhs: &Self) -> Option<Self> {
        linalg::solve(&[[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]], *rhs)
    }

    #[inline]
    fn eigenvalues(m: &Mat2) -> Vec<[f64; 2]> {
        linalg::eigenvalues(m).to_vec()
    }

    #[inline]
    fn spectral_radius(m: &Mat2) -> f64 {
        linalg::spectral_radius(m)
    }

    #[inline]
    fn shifted_determinant(m: &Mat2, shift: f64) -> f64 {
        linalg::determinant(&[[m[0][0] - shift, m[0][1]], [m[1][0], m[1][1] - shift]])
    }

    #[inline]
    fn entries(&self) -> Vec<f64> {
        self.to_vec()
    }

    #[inline]
    fn from_entries(entries: &[f64]) -> Self {
        [entries[0], entries[1]]
    }

    #[inline]
    fn matrix_entry(m: &Mat2, row: usize, column: usize) -> f64 {
        m[row][column]
    }

    #[inline]
    fn apply(m: &Mat2, x: &Self) -> Self {
        [m[0][0] * x[0] + m[0][1] * x[1], m[1][0] * x[0] + m[1][1] * x[1]]
    }

    #[inline]
    fn divided(&self, a: f64) -> Self {
        [self[0] / a, self[1] / a]
    }

    #[inline]
    fn filled(&self, value: f64) -> Self {
        [value, value]
    }
}

impl Space for DVector<f64> {
    type Matrix = DMatrix<f64>;

    fn dimension(&self) -> usize {
        self.len()
    }

    fn plus_scaled(&self, a: f64, x: &Self) -> Self {
        self + x * a
    }

    fn minus(&self, x: &Self) -> Self {
        self - x
    }

    fn scaled(&self, a: f64) -> Self {
        self * a
    }

    fn norm_in(&self, scale: &Self) -> f64 {
        // Each ratio scaled by the largest before squaring: no overflow near the largest numbers
        // (two passes over the entries, no allocation: Newton measures every iterate).
        let ratios = || self.iter().zip(scale.iter()).map(|(z, s)| z / s);
        let largest = ratios().fold(0.0f64, |m, r| m.max(r.abs()));
        if !(largest > 0.0 && largest.is_finite()) {
            return if ratios().any(f64::is_nan) { f64::NAN } else { largest };
        }
        largest * ratios().map(|r| (r / largest).powi(2)).sum::<f64>().sqrt()
    }

    fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }

    fn solve_shifted(m: &DMatrix<f64>, rhs: &Self) -> Option<Self> {
        let shifted = m - DMatrix::identity(m.nrows(), m.ncols());
        let x = shifted.lu().solve(rhs)?;
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    fn eigenvalues(m: &DMatrix<f64>) -> Vec<[f64; 2]> {
        let mut values: Vec<[f64; 2]> = m.complex_eigenvalues().iter().map(|c| [c.re, c.im]).collect();
        values.sort_by(|a, b| b[0].hypot(b[1]).total_cmp(&a[0].hypot(a[1])));
        values
    }

    fn shifted_determinant(m: &DMatrix<f64>, shift: f64) -> f64 {
        (m - DMatrix::identity(m.nrows(), m.ncols()) * shift).determinant()
    }

    fn entries(&self) -> Vec<f64> {
        self.as_slice().to_vec()
    }

    fn from_entries(entries: &[f64]) -> Self {
        DVector::from_column_slice(entries)
    }

    fn matrix_entry(m: &DMatrix<f64>, row: usize, column: usize) -> f64 {
        m[(row, column)]
    }

    fn apply(m: &DMatrix<f64>, x: &Self) -> Self {
        m * x
    }

    fn divided(&self, a: f64) -> Self {
        self / a
    }

    fn filled(&self, value: f64) -> Self {
        DVector::from_element(self.len(), value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_spaces_agree_on_a_two_dimensional_problem() {
        let m2: Mat2 = [[0.3, -0.8], [0.5, 0.1]];
        let md = DMatrix::from_row_slice(2, 2, &[0.3, -0.8, 0.5, 0.1]);
        let rhs: State = [1.0, -2.0];
        let x2 = State::solve_shifted(&m2, &rhs).unwrap();
        let xd = DVector::solve_shifted(&md, &DVector::from_row_slice(&rhs)).unwrap();
        assert!((x2[0] - xd[0]).abs() < 1e-14 && (x2[1] - xd[1]).abs() < 1e-14);
        // (M - I) x = rhs, checked by multiplying back.
        assert!(((m2[0][0] - 1.0) * x2[0] + m2[0][1] * x2[1] - rhs[0]).abs() < 1e-14);
        let (e2, ed) = (State::eigenvalues(&m2), DVector::eigenvalues(&md));
        // trace 0.4, det 0.43: 0.2 +- i sqrt(0.39).
        for e in [&e2, &ed] {
            assert!((e[0][0] - 0.2).abs() < 1e-14 && (e[0][1].abs() - 0.39f64.sqrt()).abs() < 1e-14);
        }
        let scale: State = [2.0, 0.5];
        let (a2, ad) = ([3.0, 1.0], DVector::from_row_slice(&[3.0, 1.0]));
        assert_eq!(a2.norm_in(&scale), 2.5);
        assert!((ad.norm_in(&DVector::from_row_slice(&scale)) - 2.5).abs() < 1e-15);
        assert!(State::solve_shifted(&[[1.0, 0.0], [0.0, 2.0]], &rhs).is_none());
        assert!(DVector::solve_shifted(&DMatrix::identity(3, 3), &DVector::zeros(3)).is_none());
    }
}
