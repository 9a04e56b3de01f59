//! Newton at one fixed w: the plain iteration first (quadratic where it works), and where it
//! fails a globalised one (backtracking on |R|, a regularised Jacobian where it is singular)
//! from the same guess and from the contact guess. With alpha = 0 a guess that never reaches
//! contact has fs' = 0 at every sample, so the mean's row of dR/dx is zero: the plain
//! iteration stops there on a singular Jacobian although the balance has a solution.

use super::Balance;
use crate::error::{Error, Result};
use crate::model::{Restoring, Zone};
use nalgebra::{DMatrix, DVector};

/// Halvings of a globalised Newton step at most.
const BACKTRACKS: usize = 12;
/// A step is cut to this many times (displacement scale + max |x|): a near-singular
/// Jacobian otherwise throws the iterate arbitrarily far.
const STEP_LIMIT: f64 = 10.0;
/// The regularised Jacobian dR/dx + REGULARISATION (K/I) 1: the Jacobian of a restoring force
/// stiffer by REGULARISATION K everywhere. It moves the mean of a free-flight guess towards
/// contact, where the true Jacobian tells nothing.
const REGULARISATION: f64 = 0.1;

impl Balance {
    /// Newton on R(x, w) = 0 at fixed w; Err says why it failed. [`Balance::refine`] from
    /// `x`; where that fails, the globalised iteration from [`Balance::contact_guess`].
    pub fn solve(
        &mut self,
        x: DVector<f64>,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(DVector<f64>, usize)> {
        let from_guess = match self.refine(x, omega, tolerance, max_iterations) {
            Ok(found) => return Ok(found),
            Err(e) => e,
        };
        let contact = self.contact_guess(omega);
        self.global_newton(contact, omega, tolerance, max_iterations).map_err(|from_contact| {
            Error::Solver(format!(
                "no solution at w = {omega}: from the guess, {}; from the contact guess, {}",
                from_guess.detail(),
                from_contact.detail()
            ))
        })
    }

    /// The plain iteration from `x`, and where it fails the globalised one from `x`: a
    /// solution near the guess, never one of another branch.
    pub fn refine(
        &mut self,
        x: DVector<f64>,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(DVector<f64>, usize)> {
        let plain = match self.plain_newton(x.clone(), omega, tolerance, max_iterations) {
            Ok(found) => return Ok(found),
            Err(e) => e,
        };
        self.global_newton(x, omega, tolerance, max_iterations)
            .map_err(|global| Error::Solver(format!("{}, and globalised {}", plain.detail(), global.detail())))
    }

    /// Newton with full steps, stopping at the first singular Jacobian.
    pub fn plain_newton(
        &mut self,
        mut x: DVector<f64>,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(DVector<f64>, usize)> {
        for iteration in 0..max_iterations {
            let (r, jw) = self.evaluate(&x, omega, true);
            if r.amax() <= tolerance * self.residual_scale(&x) {
                return Ok((x, iteration));
            }
            let (jac, _) = jw.expect("asked for the jacobian");
            let step = jac.lu().solve(&(-&r)).ok_or_else(|| Error::Solver("singular Jacobian".into()))?;
            x += step;
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::Solver("Newton diverged".into()));
            }
        }
        let (r, _) = self.evaluate(&x, omega, false);
        Err(not_converged(max_iterations, r.amax(), self.residual_scale(&x)))
    }

    /// Newton with backtracking on |R|: each step is halved until |R| decreases; a singular
    /// Jacobian is regularised; a step that decreases nothing even when short is taken whole
    /// (a kink of the piecewise-linear fs can block every short step).
    pub fn global_newton(
        &mut self,
        mut x: DVector<f64>,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(DVector<f64>, usize)> {
        let (mut r, mut jw) = self.evaluate(&x, omega, true);
        for iteration in 0..max_iterations {
            if r.amax() <= tolerance * self.residual_scale(&x) {
                return Ok((x, iteration));
            }
            let (jac, _) = jw.take().expect("asked for the jacobian");
            let mut step =
                self.step(jac, &r).ok_or_else(|| Error::Solver("singular Jacobian, also regularised".into()))?;
            let limit = STEP_LIMIT * (self.reference + x.amax());
            if step.amax() > limit {
                step *= limit / step.amax();
            }
            let norm = r.norm();
            let mut lambda = 1.0;
            let mut next = None;
            for _ in 0..=BACKTRACKS {
                let trial = &x + &step * lambda;
                let (rt, _) = self.evaluate(&trial, omega, false);
                if rt.norm() < (1.0 - 1e-4 * lambda) * norm {
                    next = Some(trial);
                    break;
                }
                lambda *= 0.5;
            }
            x = next.unwrap_or_else(|| &x + &step);
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::Solver("Newton diverged".into()));
            }
            (r, jw) = self.evaluate(&x, omega, true);
        }
        Err(not_converged(max_iterations, r.amax(), self.residual_scale(&x)))
    }

    /// The Newton step -J^-1 r, or the regularised one where J is singular.
    fn step(&self, jac: DMatrix<f64>, r: &DVector<f64>) -> Option<DVector<f64>> {
        let finite = |s: &DVector<f64>| s.iter().all(|v| v.is_finite());
        if let Some(s) = jac.clone().lu().solve(&(-r)).filter(finite) {
            return Some(s);
        }
        let n = jac.nrows();
        let regularised = jac + DMatrix::identity(n, n) * (REGULARISATION * self.stiffness);
        regularised.lu().solve(&(-r)).filter(finite)
    }

    /// The orbit in permanent first contact on the side the mean force pushes to (fs replaced
    /// by its first-contact line there): a linear balance, solved exactly. It depends on the
    /// model alone, so it is the same guess at every scale of (d, b, forces).
    pub fn contact_guess(&mut self, omega: f64) -> DVector<f64> {
        let offset = if self.forcing[0] >= 0.0 { self.contact_offsets[0] } else { self.contact_offsets[1] };
        let line = Restoring { knots: vec![], slopes: vec![1.0], offsets: vec![offset], zones: vec![Zone::Drive] };
        let full = std::mem::replace(&mut self.fs, line);
        let zero = DVector::zeros(self.unknowns());
        // Linear: one step from anywhere is the solution; a second polishes the rounding.
        let guess = self.plain_newton(zero.clone(), omega, 1e-14, 2).map_or_else(|_| zero, |(x, _)| x);
        self.fs = full;
        guess
    }
}

fn not_converged(iterations: usize, residual: f64, scale: f64) -> Error {
    Error::NotConverged { solver: "Newton".into(), iterations, residual: residual / scale }
}
