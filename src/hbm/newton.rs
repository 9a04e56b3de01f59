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

/// Balance equations R(x, w) = 0 that Newton solves at fixed w: the gear pair's and a
/// train's.
pub trait Equations {
    /// R(x, w) and, when asked, dR/dx.
    fn residual(&mut self, x: &DVector<f64>, omega: f64, jacobian: bool) -> (DVector<f64>, Option<DMatrix<f64>>);
    /// What a residual at x is measured against.
    fn residual_scale(&self, x: &DVector<f64>) -> f64;
    /// The displacement scale, the unit a step is cut to.
    fn reference(&self) -> f64;
    /// The stiffness scale: the regularised Jacobian adds REGULARISATION times it.
    fn stiffness(&self) -> f64;
}

impl Equations for Balance {
    fn residual(&mut self, x: &DVector<f64>, omega: f64, jacobian: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        let (r, derivatives) = self.evaluate(x, omega, jacobian);
        (r, derivatives.map(|(jac, _)| jac))
    }

    fn residual_scale(&self, x: &DVector<f64>) -> f64 {
        Balance::residual_scale(self, x)
    }

    fn reference(&self) -> f64 {
        self.reference
    }

    fn stiffness(&self) -> f64 {
        self.stiffness
    }
}

/// [`plain_newton`] from `x`, and where it fails [`global_newton`] from `x`: a solution near
/// the guess, never one of another branch.
pub fn refine<E: Equations + ?Sized>(
    equations: &mut E,
    x: DVector<f64>,
    omega: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(DVector<f64>, usize)> {
    let plain = match plain_newton(equations, x.clone(), omega, tolerance, max_iterations) {
        Ok(found) => return Ok(found),
        Err(e) => e,
    };
    global_newton(equations, x, omega, tolerance, max_iterations)
        .map_err(|global| Error::Solver(format!("{}, and globalised {}", plain.detail(), global.detail())))
}

/// Newton with full steps, stopping at the first singular Jacobian.
pub fn plain_newton<E: Equations + ?Sized>(
    equations: &mut E,
    mut x: DVector<f64>,
    omega: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(DVector<f64>, usize)> {
    for iteration in 0..max_iterations {
        let (r, jac) = equations.residual(&x, omega, true);
        if r.amax() <= tolerance * equations.residual_scale(&x) {
            return Ok((x, iteration));
        }
        let jac = jac.expect("asked for the jacobian");
        let step = jac.lu().solve(&(-&r)).ok_or_else(|| Error::Solver("singular Jacobian".into()))?;
        x += step;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Solver("Newton diverged".into()));
        }
    }
    let (r, _) = equations.residual(&x, omega, false);
    Err(not_converged(max_iterations, r.amax(), equations.residual_scale(&x)))
}

/// Newton with backtracking on |R|: each step is halved until |R| decreases; a singular
/// Jacobian is regularised; a step that decreases nothing even when short is taken whole
/// (a kink of the piecewise-linear fs can block every short step).
pub fn global_newton<E: Equations + ?Sized>(
    equations: &mut E,
    mut x: DVector<f64>,
    omega: f64,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(DVector<f64>, usize)> {
    let (mut r, mut jac) = equations.residual(&x, omega, true);
    for iteration in 0..max_iterations {
        if r.amax() <= tolerance * equations.residual_scale(&x) {
            return Ok((x, iteration));
        }
        let jacobian = jac.take().expect("asked for the jacobian");
        let mut step = step(jacobian, &r, REGULARISATION * equations.stiffness())
            .ok_or_else(|| Error::Solver("singular Jacobian, also regularised".into()))?;
        let limit = STEP_LIMIT * (equations.reference() + x.amax());
        if step.amax() > limit {
            step *= limit / step.amax();
        }
        let norm = r.norm();
        let mut lambda = 1.0;
        let mut next = None;
        for _ in 0..=BACKTRACKS {
            let trial = &x + &step * lambda;
            let (rt, _) = equations.residual(&trial, omega, false);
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
        (r, jac) = equations.residual(&x, omega, true);
    }
    Err(not_converged(max_iterations, r.amax(), equations.residual_scale(&x)))
}

/// The Newton step -J^-1 r, or the regularised one (J + `regularisation` 1) where J is
/// singular.
fn step(jac: DMatrix<f64>, r: &DVector<f64>, regularisation: f64) -> Option<DVector<f64>> {
    let finite = |s: &DVector<f64>| s.iter().all(|v| v.is_finite());
    if let Some(s) = jac.clone().lu().solve(&(-r)).filter(finite) {
        return Some(s);
    }
    let n = jac.nrows();
    let regularised = jac + DMatrix::identity(n, n) * regularisation;
    regularised.lu().solve(&(-r)).filter(finite)
}

impl Balance {
    /// Newton on R(x, w) = 0 at fixed w; Err says why it failed. [`refine`] from `x`; where
    /// that fails, the globalised iteration from [`Balance::contact_guess`].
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
        global_newton(self, contact, omega, tolerance, max_iterations).map_err(|from_contact| {
            Error::Solver(format!(
                "no solution at w = {omega}: from the guess, {}; from the contact guess, {}",
                from_guess.detail(),
                from_contact.detail()
            ))
        })
    }

    /// [`refine`] on this balance.
    pub fn refine(
        &mut self,
        x: DVector<f64>,
        omega: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<(DVector<f64>, usize)> {
        refine(self, x, omega, tolerance, max_iterations)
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
        let guess = plain_newton(self, zero.clone(), omega, 1e-14, 2).map_or_else(|_| zero, |(x, _)| x);
        self.fs = full;
        guess
    }
}

fn not_converged(iterations: usize, residual: f64, scale: f64) -> Error {
    Error::NotConverged { solver: "Newton".into(), iterations, residual: residual / scale }
}
