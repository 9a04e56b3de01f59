//! Levenberg-Marquardt on the normal equations, written here because the crates
//! (`levenberg-marquardt`, argmin's Gauss-Newton) take the dense m x n Jacobian and factor
//! it, O(m n^2) per iteration; the Ritz residual gives J^T J and J^T r from FFTs in
//! O(N log N), leaving only the n x n damped system, solved by Cholesky. The damping follows
//! Nielsen (1999) with Marquardt's scaling by diag(J^T J); the tests and their tolerance
//! (30 eps) are MINPACK's, so both stop at the same point to rounding.

use crate::control::Control;
use crate::error::{Error, Result};
use nalgebra::{Cholesky, DMatrix, DVector};

/// A least-squares problem known through its cost and its Gauss-Newton normal equations.
pub(super) trait LeastSquares {
    fn unknowns(&self) -> usize;
    /// The sum of squared residuals at p.
    fn cost(&mut self, p: &DVector<f64>) -> f64;
    /// J^T J and J^T r at p.
    fn normal_equations(&mut self, p: &DVector<f64>, jtj: &mut DMatrix<f64>, jtr: &mut DVector<f64>);
}

/// Why a minimiser stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Termination {
    /// The residual is orthogonal to every column of J (a stationary point).
    Gradient,
    /// The step is below the tolerance relative to the point.
    Step,
    /// The actual and the predicted reduction of the cost are below the tolerance.
    Reduction,
    /// The cost fell by less than `STALL` over `WINDOW` accepted steps: a crawl along a
    /// kink of the sampled fs.
    Stalled,
    /// The residual is zero.
    ZeroResidual,
    /// `max_evaluations` ran out first.
    EvaluationLimit,
    /// The minimiser gave up otherwise (its own words).
    Other(&'static str),
}

impl Termination {
    pub fn word(self) -> &'static str {
        match self {
            Termination::Gradient => "gradient",
            Termination::Step => "step",
            Termination::Reduction => "reduction",
            Termination::Stalled => "stalled",
            Termination::ZeroResidual => "zero residual",
            Termination::EvaluationLimit => "evaluation limit",
            Termination::Other(why) => why,
        }
    }
}

/// The point a minimiser stopped at.
pub(super) struct Minimum {
    pub params: DVector<f64>,
    pub cost: f64,
    pub evaluations: usize,
    pub termination: Termination,
    /// The undamped Gauss-Newton step from `params`, relative to them in the scaled norm:
    /// rounding at a smooth minimum, the distance to the minimum the model predicts where
    /// `params` sit on a kink of the sampled fs (infinite where the normal equations are
    /// singular).
    pub gauss_newton_step: f64,
}

/// MINPACK's ftol, xtol and gtol as the `levenberg-marquardt` crate sets them.
const TOLERANCE: f64 = 30.0 * f64::EPSILON;
/// The damping (relative to diag(J^T J)) after the first rejected step; until then the steps
/// are Gauss-Newton's, as MINPACK's are inside its first trust region of 100 |D x|.
const FIRST_DAMPING: f64 = 1e-3;
/// Below this the damping changes nothing in a scaled system of unit diagonal.
const LEAST_DAMPING: f64 = 1e-12;
/// A stall: over WINDOW accepted steps the cost fell by less than STALL relative while the
/// damping stayed above CRAWL, i.e. the Gauss-Newton model kept failing (it does not near a
/// smooth minimum, where the damping falls to zero) and the steps shrank to gradient steps.
const WINDOW: usize = 5;
const STALL: f64 = 1e-6;
const CRAWL: f64 = 1.0;

/// J^T J and J^T r in y = D x, D = sqrt(diag J^T J) (Marquardt's scaling): a unit diagonal.
struct Scaled {
    scale: DVector<f64>,
    matrix: DMatrix<f64>,
    gradient: DVector<f64>,
}

impl Scaled {
    fn new(jtj: &DMatrix<f64>, jtr: &DVector<f64>) -> Self {
        let n = jtr.len();
        let floor = (f64::EPSILON * jtj.diagonal().max()).max(f64::MIN_POSITIVE);
        let scale = DVector::from_fn(n, |k, _| jtj[(k, k)].max(floor).sqrt());
        let matrix = DMatrix::from_fn(n, n, |a, b| jtj[(a, b)] / (scale[a] * scale[b]));
        let gradient = jtr.component_div(&scale);
        Scaled { scale, matrix, gradient }
    }

    /// y = D h with (D^-1 J^T J D^-1 + damping I) y = -D^-1 J^T r; None when not positive definite.
    fn step(&self, damping: f64) -> Option<DVector<f64>> {
        let mut damped = self.matrix.clone();
        for k in 0..damped.nrows() {
            damped[(k, k)] += damping;
        }
        Cholesky::new(damped).map(|factor| -factor.solve(&self.gradient))
    }

    /// |D h| / |D x| for the undamped step h from x.
    fn relative_step(&self, x: &DVector<f64>) -> f64 {
        let size = x.component_mul(&self.scale).norm();
        match self.step(0.0) {
            Some(y) if y.iter().all(|v| v.is_finite()) => y.norm() / size.max(f64::MIN_POSITIVE),
            _ => f64::INFINITY,
        }
    }
}

/// Minimises the cost of `problem` from `start`, with at most `max_evaluations` costs.
pub(super) fn minimize(
    problem: &mut impl LeastSquares,
    start: DVector<f64>,
    max_evaluations: usize,
    control: &Control,
) -> Result<Minimum> {
    let n = problem.unknowns();
    let mut x = start;
    let mut cost = problem.cost(&x);
    let mut evaluations = 1;
    if !cost.is_finite() {
        return Err(Error::Solver("Levenberg-Marquardt: the residual at the start is not finite".into()));
    }
    let (mut jtj, mut jtr) = (DMatrix::zeros(n, n), DVector::zeros(n));
    let (mut damping, mut growth) = (0.0, 2.0);
    // The cost after each of the last WINDOW accepted steps.
    let mut history = std::collections::VecDeque::with_capacity(WINDOW + 1);
    // Trials in a row with the damping at CRAWL or more.
    let mut crawling = 0;
    loop {
        if cost <= f64::MIN_POSITIVE {
            return Ok(Minimum {
                params: x,
                cost,
                evaluations,
                termination: Termination::ZeroResidual,
                gauss_newton_step: 0.0,
            });
        }
        problem.normal_equations(&x, &mut jtj, &mut jtr);
        if !(jtj.iter().all(|v| v.is_finite()) && jtr.iter().all(|v| v.is_finite())) {
            return Err(Error::Solver("Levenberg-Marquardt: the Jacobian is not finite".into()));
        }
        let scaled = Scaled::new(&jtj, &jtr);
        if scaled.gradient.amax() <= TOLERANCE * cost.sqrt() {
            return Ok(Minimum::at(x, cost, evaluations, Termination::Gradient, &scaled));
        }
        let size = x.component_mul(&scaled.scale).norm();
        // Damped steps from x until one lowers the cost.
        loop {
            control.check()?;
            let Some(y) = scaled.step(damping) else {
                if damping > 1e300 {
                    return Err(Error::Solver("Levenberg-Marquardt: the damped normal equations stay singular".into()));
                }
                (damping, growth) = ((damping * growth).max(FIRST_DAMPING), 2.0 * growth);
                continue;
            };
            if y.norm() <= TOLERANCE * size {
                return Ok(Minimum::at(x, cost, evaluations, Termination::Step, &scaled));
            }
            let trial = &x + y.component_div(&scaled.scale);
            let trial_cost = problem.cost(&trial);
            evaluations += 1;
            // The fall the linear model predicts, f - |r + J h|^2, in the stable form.
            let predicted = y.dot(&(&scaled.matrix * &y)) + 2.0 * damping * y.norm_squared();
            let actual = cost - trial_cost;
            let small = actual.abs() <= TOLERANCE * cost && predicted <= TOLERANCE * cost;
            let accepted = trial_cost.is_finite() && actual > 0.0;
            if accepted {
                let ratio = actual / predicted;
                damping *= (1.0 / 3.0f64).max(1.0 - (2.0 * ratio - 1.0).powi(3));
                if damping < LEAST_DAMPING {
                    damping = 0.0;
                }
                growth = 2.0;
                (x, cost) = (trial, trial_cost);
                history.push_back(cost);
                if history.len() > WINDOW {
                    history.pop_front();
                }
            }
            if small {
                return Ok(Minimum::after(problem, x, cost, evaluations, Termination::Reduction));
            }
            crawling = if damping >= CRAWL { crawling + 1 } else { 0 };
            if crawling >= WINDOW && history.len() == WINDOW && history[0] - cost <= STALL * cost {
                return Ok(Minimum::after(problem, x, cost, evaluations, Termination::Stalled));
            }
            if evaluations >= max_evaluations {
                return Ok(Minimum::after(problem, x, cost, evaluations, Termination::EvaluationLimit));
            }
            if accepted {
                break;
            }
            (damping, growth) = ((damping * growth).max(FIRST_DAMPING), 2.0 * growth);
        }
    }
}

impl Minimum {
    /// Stopped at x, whose normal equations are `scaled`.
    fn at(x: DVector<f64>, cost: f64, evaluations: usize, termination: Termination, scaled: &Scaled) -> Self {
        let gauss_newton_step = scaled.relative_step(&x);
        Minimum { params: x, cost, evaluations, termination, gauss_newton_step }
    }

    /// Stopped at x after a step, its normal equations still to build.
    fn after(
        problem: &mut impl LeastSquares,
        x: DVector<f64>,
        cost: f64,
        evaluations: usize,
        termination: Termination,
    ) -> Self {
        let gauss_newton_step = gauss_newton_step(problem, &x);
        Minimum { params: x, cost, evaluations, termination, gauss_newton_step }
    }
}

/// [`Minimum::gauss_newton_step`] at any p.
pub(super) fn gauss_newton_step(problem: &mut impl LeastSquares, p: &DVector<f64>) -> f64 {
    let n = problem.unknowns();
    let (mut jtj, mut jtr) = (DMatrix::zeros(n, n), DVector::zeros(n));
    problem.normal_equations(p, &mut jtj, &mut jtr);
    Scaled::new(&jtj, &jtr).relative_step(p)
}
