//! Pseudo-arc-length continuation of harmonic balance solutions in w: tangent predictor,
//! Newton corrector on the augmented system, adaptive step, folds (the w-component of the
//! tangent changes sign) and period doublings (det(M + I) changes sign) located by bisection
//! on the step along the branch.

use super::Balance;
use crate::arclength::events::{self, doubling};
use crate::arclength::{self, Constraint, ContinuationSettings, End, Problem, Stepper};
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
    /// The frequency w the branch starts at.
    pub start: f64,
    /// True to go first towards increasing w.
    pub upward: bool,
    /// The lowest w the branch may reach.
    pub lo: f64,
    /// The highest w the branch may reach.
    pub hi: f64,
}

/// One solution on the branch.
#[derive(Debug, Clone)]
pub struct BranchPoint {
    /// The frequency w of the point.
    pub omega: f64,
    /// The balance's unknowns there: the mean, then the cosine and sine coefficient of each harmonic.
    pub x: DVector<f64>,
    /// The monodromy of the orbit from the exact solver, where it could be computed.
    pub monodromy: Option<Mat2>,
}

impl BranchPoint {
    /// The stability from the monodromy (`undamped`: C = 0, at best neutral).
    pub fn stability(&self, undamped: bool) -> Option<Stability> {
        self.monodromy.map(|m| Stability::of(spectral_radius(&m), undamped))
    }
}

/// A located bifurcation: its kind and the branch point there.
#[derive(Debug, Clone)]
pub struct Located {
    /// Fold or period doubling.
    pub kind: BifurcationKind,
    /// The branch point at the bifurcation.
    pub point: BranchPoint,
}

/// Everything the continuation needs from outside: the monodromy of an orbit (from the exact
/// solver) and a sink for streamed points.
pub struct BranchHooks<'a> {
    /// The monodromy of the orbit with unknowns x at w, or None where it cannot be computed.
    pub monodromy: &'a dyn Fn(&DVector<f64>, f64) -> Option<Mat2>,
    /// Called with each accepted point, as it is found.
    pub on_point: &'a mut dyn FnMut(&BranchPoint),
    /// Ends the branch before a new point (the second argument) for which it holds, given the
    /// last point of the branch (the first): e.g. a sub-harmonic that vanished.
    pub stop: Option<Stop<'a>>,
}

/// A test on the last point of a branch and the next that ends it before the next.
pub type Stop<'a> = &'a dyn Fn(&BranchPoint, &BranchPoint) -> bool;

/// A branch runs off to unbounded amplitude once its amplitude passes this many times the
/// largest response damping allows ([`Balance::damped_amplification`] times the model's
/// displacement scale or the first point's amplitude). With a constant mesh stiffness the
/// energy balance bounds every periodic orbit below that (A1 <= I Fp / (C w)); with a varying
/// one only a Floquet multiplier near +1 (the edge of a parametric resonance, where the
/// periodic response has a pole in w) lets a branch climb so far.
pub(crate) const UNBOUNDED: f64 = 10.0;

/// A branch that moved less than STILL_DISTANCE (in the arc length of [`Metric`]) over
/// STILL_POINTS points, or turned back STILL_REVERSALS steps in a row, has stopped moving.
const STILL_POINTS: usize = 50;
const STILL_DISTANCE: f64 = 1e-5;
const STILL_REVERSALS: usize = 3;

/// Where harmonic balance's branch ended and why, in the words of its sweep's notes; None
/// where it ended as asked (on an edge, or by the stop hook).
pub fn reason(end: &End) -> Option<String> {
    match end {
        End::Edge(_) | End::Stopped | End::TurnedBack(_) | End::Rejoined { .. } | End::Closed(_) => None,
        End::Stalled { at: omega, .. } => Some(format!(
            "the continuation stalled at w = {omega:.6} (no corrector converged down to the smallest step, or the branch went back and forth)"
        )),
        End::MaxPoints { at: omega, max_points } => Some(format!(
            "the branch used its {max_points} points (max_points) by w = {omega:.6}; raise max_points or step_max"
        )),
        End::Unbounded { at: omega, amplitude, radius } => Some(format!(
            "the response grows without bound at w = {omega:.6} (the branch climbs past amplitude {amplitude:.3e}, {UNBOUNDED} times the largest damped response{}: a Floquet multiplier at +1, as at the edge of a parametric resonance)",
            radius.map(|r| format!(", spectral radius {r:.6}")).unwrap_or_default()
        )),
    }
}

/// A traced branch: its points in arc-length order, the bifurcations located on it, and why
/// it ended.
#[derive(Debug, Clone)]
pub struct Trace {
    /// The points in arc-length order.
    pub points: Vec<BranchPoint>,
    /// The bifurcations located on the branch.
    pub found: Vec<Located>,
    /// Why the branch ended.
    pub end: End,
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
pub(crate) struct Metric {
    /// The unit of x: the larger of the displacement scale and the amplitude so far.
    pub x: f64,
    /// The unit of w: the width of the range.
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
}

/// The balance as the core's problem: R(y) and [R_x metric.x | R_w metric.w].
impl Problem for Scaled<'_> {
    type Extra = ();

    fn evaluate(&mut self, y: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, ())> {
        let (x, omega) = self.unscale(y);
        let (r, jw) = self.balance.evaluate(&x, omega, true);
        let (jac, dw) = jw.ok_or_else(|| Error::Solver(format!("no Jacobian at w = {omega}")))?;
        let n = jac.nrows();
        let mut j = DMatrix::zeros(n, n + 1);
        j.view_mut((0, 0), (n, n)).copy_from(&(jac * self.metric.x));
        j.view_mut((0, n), (n, 1)).copy_from(&(dw * self.metric.w));
        Ok((r, j, ()))
    }

    fn residual_size(&self, y: &DVector<f64>, residual: &DVector<f64>) -> f64 {
        residual.amax() / self.balance.residual_scale(&self.unscale(y).0)
    }
}

/// The unit tangent at y, oriented along `previous`.
fn tangent(problem: &mut Scaled, y: &DVector<f64>, previous: &DVector<f64>) -> Result<DVector<f64>> {
    let omega = problem.unscale(y).1;
    let (_, j, _) = problem.evaluate(y)?;
    arclength::tangent(&j, previous).ok_or_else(|| Error::Solver(format!("no tangent at w = {omega}")))
}

/// The corrector from `predicted` on the hyperplane normal to `direction`: the point, its
/// tangent (along `direction`) and the Newton steps.
fn correct(
    problem: &mut Scaled,
    predicted: &DVector<f64>,
    direction: &DVector<f64>,
    settings: &ContinuationSettings,
) -> Option<(DVector<f64>, DVector<f64>, usize)> {
    let constraint = Constraint::Arclength { tangent: direction, predicted };
    let found = arclength::correct(problem, predicted.clone(), constraint, &settings.corrector()).ok()?;
    let t = found.tangent(direction)?;
    Some((found.x, t, found.iterations))
}

/// Follows the branch from x0 along `course` until it leaves the range or ends otherwise
/// (see [`End`]). Err only where it cannot start, or on cancel.
pub fn trace(
    balance: &mut Balance,
    x0: DVector<f64>,
    course: Course,
    settings: &ContinuationSettings,
    control: &Control,
    hooks: &mut BranchHooks,
) -> Result<Trace> {
    settings.validate()?;
    let Course { start: omega0, upward, lo, hi } = course;
    let span = hi - lo;
    let metric =
        Metric { x: balance.reference().max(x0.amax()), w: if span > 0.0 { span } else { omega0.abs().max(1e-300) } };
    let newton = settings.newton_iterations;
    let tolerance = settings.tolerance;
    let mut steps = Stepper::new(settings);
    let bounded = UNBOUNDED * balance.reference().max(x0.amax());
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
        return Ok(Trace { points, found, end: End::Edge(omega0) });
    }
    let mut checkpoint = state.y.clone();
    let (mut previous, mut reversals): (Option<DVector<f64>>, usize) = (None, 0);
    control.set_total(1000);
    let end = loop {
        control.check()?;
        if points.len() >= settings.max_points {
            break End::MaxPoints { at: first.omega, max_points: settings.max_points };
        }
        let predicted = steps.predict(&state.y, &state.tangent);
        let Some((y_new, t_new, iterations)) = correct(&mut problem, &predicted, &state.tangent, settings) else {
            if !steps.failed() {
                break End::Stalled { at: first.omega, step_min: settings.step_min };
            }
            continue;
        };
        let step = steps.h;
        let (x_new, omega) = problem.unscale(&y_new);
        if omega < lo || omega > hi {
            // Past the end of the range: the branch ends exactly on it, at fixed w, from
            // the point interpolated between the last two.
            let end = if omega > hi { hi } else { lo };
            let fraction = (end - first.omega) / (omega - first.omega);
            let guess = &first.x + (&x_new - &first.x) * fraction;
            if let Ok((x_end, _)) = problem.balance.refine(guess, end, tolerance, newton) {
                let last = BranchPoint { monodromy: (hooks.monodromy)(&x_end, end), omega: end, x: x_end };
                if hooks.stop.is_some_and(|stop| stop(&first, &last)) {
                    break End::Stopped;
                }
                (hooks.on_point)(&last);
                points.push(last);
            }
            break End::Edge(end);
        }
        let point = point_at(&problem, &y_new);
        // Folds: the w-component of the tangent turns.
        let turned = |t: &DVector<f64>| events::changed(events::fold(t, n), events::fold(&state.tangent, n));
        if turned(&t_new) {
            let at = locate(&mut problem, &state, step, settings, |_, t| turned(t));
            found.push(Located { kind: BifurcationKind::Fold, point: point_at(&problem, &at) });
        }
        // Period doublings: a multiplier crosses -1.
        if let (Some(a), Some(b)) = (first.monodromy, point.monodromy) {
            if events::changed(doubling::<crate::model::State>(&a), doubling::<crate::model::State>(&b)) {
                let sign = doubling::<crate::model::State>(&a);
                let metric = problem.metric;
                let at = locate(&mut problem, &state, step, settings, |y, _| {
                    let x = y.rows(0, n) * metric.x;
                    (hooks.monodromy)(&x, y[n] * metric.w)
                        .is_some_and(|m| doubling::<crate::model::State>(&m) * sign < 0.0)
                });
                found.push(Located { kind: BifurcationKind::PeriodDoubling, point: point_at(&problem, &at) });
            }
        }
        steps.accepted(iterations);
        // A branch that goes back and forth (at a corner of the piecewise-smooth branch
        // sharper than a right angle the corrector lands behind the corner at every other
        // step), or moves on only by the smallest steps, has stopped moving.
        let secant = &y_new - &state.y;
        reversals =
            if previous.as_ref().is_some_and(|p: &DVector<f64>| p.dot(&secant) < 0.0) { reversals + 1 } else { 0 };
        if reversals >= STILL_REVERSALS {
            break End::Stalled { at: first.omega, step_min: settings.step_min };
        }
        previous = Some(secant);
        if points.len() % STILL_POINTS == 0 {
            if (&y_new - &checkpoint).norm() < STILL_DISTANCE {
                break End::Stalled { at: first.omega, step_min: settings.step_min };
            }
            checkpoint = y_new.clone();
        }
        state = State { y: y_new, tangent: t_new };
        // The response grew: measure x in its new amplitude, tangent along the same way.
        let amplitude = point.x.amax();
        if amplitude > bounded * problem.balance.damped_amplification(point.omega) {
            // Far past every damped response: a pole in w, which arc length in units of the
            // amplitude would climb a fixed share at a time for ever.
            let radius = point.monodromy.map(|m| spectral_radius(&m));
            break End::Unbounded { at: point.omega, amplitude, radius };
        }
        if amplitude > problem.metric.x {
            let ratio = problem.metric.x / amplitude;
            problem.metric.x = amplitude;
            previous = None;
            let mut previous = state.tangent.clone();
            previous.rows_mut(0, n).scale_mut(ratio);
            let y = problem.scale(&point.x, point.omega);
            let Ok(t) = tangent(&mut problem, &y, &previous.normalize()) else {
                break End::Stalled { at: first.omega, step_min: settings.step_min };
            };
            state = State { tangent: t, y };
        }
        if hooks.stop.is_some_and(|stop| stop(&first, &point)) {
            break End::Stopped;
        }
        (hooks.on_point)(&point);
        let covered = if upward { omega - lo } else { hi - omega };
        let (done, _) = control.progress();
        let now = ((covered / span).clamp(0.0, 1.0) * 1000.0) as usize;
        control.advance(now.saturating_sub(done));
        first = point.clone();
        points.push(point);
    };
    Ok(Trace { points, found, end })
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
        let Some((y, t, _)) = correct(problem, &predicted, &state.tangent, settings) else { break };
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
