//! The continuation problem of a periodic orbit, for a state of any dimension: the fixed points
//! of a period map P(z; p) in one parameter, R(x) = (P(z; p) - z) / scale = 0 in dimensionless
//! x = (z / scale, p / unit). The Jacobian is [S^-1 (M - I) S | S^-1 dP/dp unit] with the exact
//! monodromy M and a one-sided difference in p. One gear pair's branch and a train's run on it.

use super::Problem;
use crate::error::Result;
use crate::space::Space;
use nalgebra::{DMatrix, DVector};

/// The period map at (z, p): P(z; p) and its monodromy dP/dz.
pub type PeriodMap<'a, S> = dyn Fn(&S, f64) -> Result<(S, <S as Space>::Matrix)> + 'a;

/// The period map's image alone (cheaper where the monodromy is not needed).
pub type Image<'a, S> = dyn Fn(&S, f64) -> Result<S> + 'a;

/// The fixed points of a period map in one parameter.
pub struct FixedPoints<'a, S: Space> {
    /// P(z; p) with its monodromy.
    pub map: &'a PeriodMap<'a, S>,
    /// P(z; p) alone.
    pub image: &'a Image<'a, S>,
    /// The unit of each entry of z (the model's displacement scale, that times w for a velocity).
    pub scale: S,
    /// The unit of p: the width of its range.
    pub unit: f64,
    /// The difference step in p at p, toward a side the model allows (in p's own units).
    pub step: &'a dyn Fn(f64) -> Result<f64>,
}

impl<S: Space> FixedPoints<'_, S> {
    /// (z, p) from dimensionless x.
    pub fn split(&self, x: &DVector<f64>) -> (S, f64) {
        let n = x.len() - 1;
        let scale = self.scale.entries();
        let z: Vec<f64> = (0..n).map(|i| x[i] * scale[i]).collect();
        (S::from_entries(&z), x[n] * self.unit)
    }

    /// Dimensionless x from (z, p).
    pub fn join(&self, z: &S, p: f64) -> DVector<f64> {
        let (z, scale) = (z.entries(), self.scale.entries());
        let mut x: Vec<f64> = z.iter().zip(&scale).map(|(v, s)| v / s).collect();
        x.push(p / self.unit);
        DVector::from_vec(x)
    }
}

impl<S: Space> Problem for FixedPoints<'_, S> {
    /// The monodromy at the point.
    type Extra = S::Matrix;

    fn evaluate(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, S::Matrix)> {
        let (z, p) = self.split(x);
        let (image, m) = (self.map)(&z, p)?;
        let h = (self.step)(p)?;
        let moved = (self.image)(&z, p + h)?;
        let n = x.len() - 1;
        let (zs, is, ms, scale) = (z.entries(), image.entries(), moved.entries(), self.scale.entries());
        let residual = DVector::from_iterator(n, (0..n).map(|i| (is[i] - zs[i]) / scale[i]));
        let mut j = DMatrix::zeros(n, n + 1);
        for r in 0..n {
            for c in 0..n {
                let identity = if r == c { 1.0 } else { 0.0 };
                j[(r, c)] = (S::matrix_entry(&m, r, c) - identity) * scale[c] / scale[r];
            }
            j[(r, n)] = (ms[r] - is[r]) / h * self.unit / scale[r];
        }
        Ok((residual, j, m))
    }

    /// |R| relative to 1 + |z|, both dimensionless.
    fn residual_size(&self, x: &DVector<f64>, residual: &DVector<f64>) -> f64 {
        residual.norm() / (1.0 + x.rows(0, x.len() - 1).norm())
    }
}
