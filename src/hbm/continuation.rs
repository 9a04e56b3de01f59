//! Pseudo-arc-length continuation of harmonic balance solutions in w: tangent predictor,
//! Newton corrector on the augmented system, adaptive step, folds (the w-component of the
//! tangent changes sign) and period doublings (det(M + I) changes sign) located by bisection
//! on the step along the branch.

use super::Balance;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::linalg::{spectral_radius, Mat2};
use crate::response::BifurcationKind;
use crate::solution::Stability;
use nalgebra::{DMatrix, DVector};

/// Where the continuation runs: from `start`, first towards increasing w when `upward`, while
/// w stays in [lo, hi].
#[derive(Debug, Clone, Copy)]
pub struct Course {
    pub start: f64,
    pub upward: bool,
    pub lo: f64,
    pub hi: f64,
}

/// Every knob of the continuation and of its Newton solvers, documented once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationSettings {
    /// The first arc-length step.
    pub initial: f64,
    /// The smallest step: a corrector that fails below it has stalled.
    pub min: f64,
    /// The largest step.
    pub max: f64,
    /// Newton's residual criterion, relative to 1 + max |x|.
    pub tolerance: f64,
    /// Branch points at most.
    pub max_points: usize,
    /// Newton iterations of one corrector at most.
    pub corrector_iterations: usize,
    /// A Newton step longer than this times 1 + max |x| has diverged.
    pub divergence: f64,
    /// A corrector that converged within this many iterations grows the next step by `grow`.
    pub fast_iterations: usize,
    pub grow: f64,
    /// A corrector that needed at least this many iterations shrinks the next step by `shrink`.
    pub slow_iterations: usize,
    pub shrink: f64,
    /// A failed corrector retries with its step times `retry`.
    pub retry: f64,
    /// Bisection steps locating a fold or a period doubling at most, and the fraction of the
    /// step at which the bisection stops.
    pub locate_iterations: usize,
    pub locate_width: f64,
    /// Newton iterations at fixed w (the first point, a branch switch) at most.
    pub newton_iterations: usize,
}

impl ContinuationSettings {
    /// The defaults. Steps are in the dimensionless arc length of [`Metric`]: along w alone,
    /// a step of 0.01 is 1% of the range.
    pub fn defaults() -> Self {
        ContinuationSettings {
            initial: 0.01,
            min: 1e-9,
            max: 0.02,
            tolerance: 1e-11,
            max_points: 20_000,
            corrector_iterations: 12,
            divergence: 1e3,
            fast_iterations: 2,
            grow: 1.6,
            slow_iterations: 5,
            shrink: 0.6,
            retry: 0.5,
            locate_iterations: 40,
            locate_width: 1e-10,
            newton_iterations: 50,
        }
    }
}

/// One solution on the branch.
#[derive(Debug, Clone)]
pub struct BranchPoint {
    pub omega: f64,
    pub x: DVector<f64>,
    pub monodromy: Option<Mat2>,
}

impl BranchPoint {
    /// The stability from the monodromy (`undamped`: C = 0, at best neutral).
    pub fn stability(&self, undamped: bool) -> Option<Stability> {
        self.monodromy.map(|m| Stability::of(spectral_radius(&m), undamped))
    }
}

/// det(M + I): changes sign where a multiplier crosses -1.
fn doubling_test(m: &Mat2) -> f64 {
    (m[0][0] + 1.0) * (m[1][1] + 1.0) - m[0][1] * m[1][0]
}

/// A located bifurcation: its kind and the branch point there.
#[derive(Debug, Clone)]
pub struct Located {
    pub kind: BifurcationKind,
    pub point: BranchPoint,
}

/// Everything the continuation needs from outside: the monodromy of an orbit (from the exact
/// solver) and a sink for streamed points.
pub struct Hooks<'a> {
    pub monodromy: &'a dyn Fn(&DVector<f64>, f64) -> Option<Mat2>,
    pub on_point: &'a mut dyn FnMut(&BranchPoint),
    /// Ends the branch before a point for which it holds (e.g. a sub-harmonic that vanished).
    pub stop: Option<&'a dyn Fn(&BranchPoint) -> bool>,
}

/// A point on the branch in scaled unknowns and its unit tangent.
struct State {
    y: DVector<f64>,
    tangent: DVector<f64>,
}

/// The units of the arc length: x in units of `x` (the largest of the model's displacement
/// scale and the response's amplitude so far), w in units of `w` (the range of w), so a step
/// means the same for a model scaled in (d, b, forces), for any amplitude of the response and
/// any range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metric {
    pub x: f64,
    pub w: f64,
}

/// The balance in scaled unknowns y = (x / metric.x, w / metric.w).
struct Scaled<'a> {
    balance: &'a mut Balance,
    metric: Metric,
}

impl Scaled<'_> {
    fn unscale(&self, y: &DVector<f64>) -> (DVector<f64>, f64) {
        let n = y.len() - 1;
        (y.rows(0, n) * self.metric.x, y[n] * self.metric.w)
    }

    fn scale(&self, x: &DVector<f64>, omega: f64) -> DVector<f64> {
        let n = x.len();
        let mut y = DVector::zeros(n + 1);
        y.rows_mut(0, n).copy_from(&(x / self.metric.x));
        y[n] = omega / self.metric.w;
        y
    }

    /// R and, when asked, dR/dy = (R_x metric.x, R_w metric.w).
    fn evaluate(&mut self, y: &DVector<f64>, jacobian: bool) -> (DVector<f64>, Option<super::Derivatives>) {
        let (x, omega) = self.unscale(y);
        let (r, jw) = self.balance.evaluate(&x, omega, jacobian);
        (r, jw.map(|(jac, dw)| (jac * self.metric.x, dw * self.metric.w)))
    }

    fn residual_scale(&self, y: &DVector<f64>) -> f64 {
        self.balance.residual_scale(&self.unscale(y).0)
    }
}

/// The augmented matrix [[R_x, R_w], [row]].
fn augmented(jac: &DMatrix<f64>, dw: &DVector<f64>, row: &DVector<f64>) -> DMatrix<f64> {
    let n = jac.nrows();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(jac);
    a.view_mut((0, n), (n, 1)).copy_from(dw);
    a.row_mut(n).copy_from(&row.transpose());
    a
}

/// The unit tangent at y, oriented along `previous`.
fn tangent(problem: &mut Scaled, y: &DVector<f64>, previous: &DVector<f64>) -> Result<DVector<f64>> {
    let omega = problem.unscale(y).1;
    let (_, jw) = problem.evaluate(y, true);
    let (jac, dw) = jw.ok_or_else(|| Error::Solver(format!("no Jacobian at w = {omega}")))?;
    let mut rhs = DVector::zeros(y.len());
    rhs[y.len() - 1] = 1.0;
    let z = augmented(&jac, &dw, previous)
        .lu()
        .solve(&rhs)
        .ok_or_else(|| Error::Solver(format!("no tangent at w = {omega}")))?;
    let t = z.normalize();
    Ok(if t.dot(previous) < 0.0 { -t } else { t })
}

/// Newton on R = 0 with t . (y - predicted) = 0.
fn correct(
    problem: &mut Scaled,
    predicted: &DVector<f64>,
    direction: &DVector<f64>,
    settings: &ContinuationSettings,
) -> Option<(DVector<f64>, usize)> {
    let mut y = predicted.clone();
    for iteration in 0..settings.corrector_iterations {
        let (r, jw) = problem.evaluate(&y, true);
        if r.amax() <= settings.tolerance * problem.residual_scale(&y) && iteration > 0 {
            return Some((y, iteration));
        }
        let (jac, dw) = jw?;
        let mut rhs = DVector::zeros(y.len());
        rhs.rows_mut(0, r.len()).copy_from(&(-&r));
        rhs[y.len() - 1] = -direction.dot(&(&y - predicted));
        let step = augmented(&jac, &dw, direction).lu().solve(&rhs)?;
        y += &step;
        // y is dimensionless: a step of many units has diverged.
        if !y.iter().all(|v| v.is_finite()) || step.amax() > settings.divergence * (1.0 + y.amax()) {
            return None;
        }
    }
    None
}

/// Follows the branch from x0 along `course`. Returns the points and the bifurcations located between them.
pub fn trace(
    balance: &mut Balance,
    x0: DVector<f64>,
    course: Course,
    settings: &ContinuationSettings,
    control: &Control,
    hooks: &mut Hooks,
) -> Result<(Vec<BranchPoint>, Vec<Located>)> {
    let Course { start: omega0, upward, lo, hi } = course;
    let span = hi - lo;
    let metric =
        Metric { x: balance.reference().max(x0.amax()), w: if span > 0.0 { span } else { omega0.abs().max(1e-300) } };
    let newton = settings.newton_iterations;
    let tolerance = settings.tolerance;
    let mut problem = Scaled { balance, metric };
    let n = x0.len();
    let mut seed = DVector::zeros(n + 1);
    seed[n] = if upward { 1.0 } else { -1.0 };
    let y = problem.scale(&x0, omega0);
    let mut state = State { tangent: tangent(&mut problem, &y, &seed)?, y };
    let point_at = |problem: &Scaled, y: &DVector<f64>| -> BranchPoint {
        let (x, omega) = problem.unscale(y);
        BranchPoint { monodromy: (hooks.monodromy)(&x, omega), omega, x }
    };
    let mut first = point_at(&problem, &state.y);
    let mut points = vec![first.clone()];
    (hooks.on_point)(&first);
    let mut found = Vec::new();
    if span <= 0.0 {
        // A range of one frequency is its one point.
        return Ok((points, found));
    }
    let mut step = settings.initial;
    control.set_total(1000);
    loop {
        control.check()?;
        if points.len() >= settings.max_points {
            return Err(Error::Solver(format!(
                "the branch used its {} points (max_points) by w = {:.6}, before reaching w = {}; raise max_points or step_max",
                settings.max_points,
                first.omega,
                if upward { hi } else { lo }
            )));
        }
        let predicted = &state.y + &state.tangent * step;
        let Some((y_new, iterations)) = correct(&mut problem, &predicted, &state.tangent, settings) else {
            step *= settings.retry;
            if step < settings.min {
                return Err(Error::Solver(format!("continuation stalled at w = {:.6}", first.omega)));
            }
            continue;
        };
        let t_new = tangent(&mut problem, &y_new, &state.tangent)?;
        let (x_new, omega) = problem.unscale(&y_new);
        if omega < lo || omega > hi {
            // Past the end of the range: the branch ends exactly on it, at fixed w, from
            // the point interpolated between the last two.
            let end = if omega > hi { hi } else { lo };
            let fraction = (end - first.omega) / (omega - first.omega);
            let guess = &first.x + (&x_new - &first.x) * fraction;
            if let Ok((x_end, _)) = problem.balance.refine(guess, end, tolerance, newton) {
                let last = BranchPoint { monodromy: (hooks.monodromy)(&x_end, end), omega: end, x: x_end };
                if !hooks.stop.is_some_and(|stop| stop(&last)) {
                    (hooks.on_point)(&last);
                    points.push(last);
                }
            }
            break;
        }
        let point = point_at(&problem, &y_new);
        // Folds: the w-component of the tangent turns.
        if t_new[n] * state.tangent[n] < 0.0 {
            let at = locate(&mut problem, &state, step, settings, |_, t| t[n] * state.tangent[n] < 0.0);
            found.push(Located { kind: BifurcationKind::Fold, point: point_at(&problem, &at) });
        }
        // Period doublings: a multiplier crosses -1.
        if let (Some(a), Some(b)) = (first.monodromy, point.monodromy) {
            if doubling_test(&a) * doubling_test(&b) < 0.0 {
                let sign = doubling_test(&a);
                let metric = problem.metric;
                let at = locate(&mut problem, &state, step, settings, |y, _| {
                    let x = y.rows(0, n) * metric.x;
                    (hooks.monodromy)(&x, y[n] * metric.w).is_some_and(|m| doubling_test(&m) * sign < 0.0)
                });
                found.push(Located { kind: BifurcationKind::PeriodDoubling, point: point_at(&problem, &at) });
            }
        }
        step = if iterations <= settings.fast_iterations {
            (step * settings.grow).min(settings.max)
        } else if iterations >= settings.slow_iterations {
            (step * settings.shrink).max(settings.min)
        } else {
            step
        };
        state = State { y: y_new, tangent: t_new };
        // The response grew: measure x in its new amplitude, tangent along the same way.
        let amplitude = point.x.amax();
        if amplitude > problem.metric.x {
            let ratio = problem.metric.x / amplitude;
            problem.metric.x = amplitude;
            let mut previous = state.tangent.clone();
            previous.rows_mut(0, n).scale_mut(ratio);
            let y = problem.scale(&point.x, point.omega);
            state = State { tangent: tangent(&mut problem, &y, &previous.normalize())?, y };
        }
        if hooks.stop.is_some_and(|stop| stop(&point)) {
            break;
        }
        (hooks.on_point)(&point);
        let covered = if upward { omega - lo } else { hi - omega };
        let (done, _) = control.progress();
        let now = ((covered / span).clamp(0.0, 1.0) * 1000.0) as usize;
        control.advance(now.saturating_sub(done));
        first = point.clone();
        points.push(point);
    }
    Ok((points, found))
}

/// Bisection on the step from `state` for the first place where `crossed` holds.
fn locate(
    problem: &mut Scaled,
    state: &State,
    step: f64,
    settings: &ContinuationSettings,
    crossed: impl Fn(&DVector<f64>, &DVector<f64>) -> bool,
) -> DVector<f64> {
    let (mut a, mut b) = (0.0, step);
    let mut best = state.y.clone();
    for _ in 0..settings.locate_iterations {
        let mid = 0.5 * (a + b);
        let predicted = &state.y + &state.tangent * mid;
        let Some((y, _)) = correct(problem, &predicted, &state.tangent, settings) else { break };
        let Ok(t) = tangent(problem, &y, &state.tangent) else { break };
        if crossed(&y, &t) {
            b = mid;
        } else {
            a = mid;
        }
        best = y;
        if b - a < settings.locate_width * step.max(1e-12) {
            break;
        }
    }
    best
}
