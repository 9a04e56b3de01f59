//! `boundary`: an event continued in two parameters. Each curve point is an orbit of the
//! exact flow that satisfies the event's condition (closure and det(M -/+ I) = 0, or closure and
//! a touch u(t_g) = k, u'(t_g) = 0), solved by Newton in (state, \[t_g,\] x, y) and stepped by
//! arc length. Seeds come from branches along x at a few y and along y at a few x, each with the
//! branches of twice the period from its doublings (to period 8), shared by every event kind a
//! window is asked for; a seed on a curve already traced (the same event of an orbit of the same
//! amplitude next to the curve in the plane) adds nothing. Each curve is followed both ways to
//! the window's edges, a cusp, or where its event stops making sense; across a kink of the
//! period map (the orbit grazing another breakpoint on the way) the step jumps instead of
//! giving up, and where it cannot, the end says which grazing stopped it.

use super::locate::{Condition, EventSystem, Units};
use super::orbit::relative_motion;
use super::{branch, ContinuationSettings, EventKind, Family, ParameterRange};
use crate::arclength::{Constraint, Stepper};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::model::{Model, State};
use crate::rattle::Regime;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// One point of an event's curve: the two parameters and the orbit there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// The first parameter's value.
    pub x: f64,
    /// The second parameter's value.
    pub y: f64,
    /// The orbit's state at t = 0.
    pub state: State,
    /// The orbit's amplitude (max - min) / 2 of d.
    pub amplitude: f64,
    /// The orbit's period in excitation periods.
    pub period: u32,
    /// The orbit's rattle regime.
    pub regime: Regime,
    /// When the orbit touches the breakpoint (grazings only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
}

/// Why a curve ends, at each of its two ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveEnd {
    /// It leaves the window (the last point sits on its edge).
    Window,
    /// The curve turns back in the parameter plane: two folds meet.
    Cusp,
    /// The event stops making sense there (with why).
    Degenerate(String),
    /// It came back to where it began.
    Closed,
    /// The points ran out, or the step fell below its minimum.
    Stopped(String),
}

/// One curve of an event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventCurve {
    /// The event the curve follows.
    pub event: EventKind,
    /// The breakpoint of fs a grazing curve touches.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub knot: Option<f64>,
    /// The curve's points in the order traced.
    pub points: Vec<CurvePoint>,
    /// How each end came about: the first point's end, then the last's.
    pub ends: [CurveEnd; 2],
}

/// The curves of one event in a window of two parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Boundary {
    /// The event whose curves these are.
    pub event: EventKind,
    /// The key of the first (x) parameter.
    pub x_key: String,
    /// The key of the second (y) parameter.
    pub y_key: String,
    /// The event's curves in the window.
    pub curves: Vec<EventCurve>,
    /// The events the seeding branches found, before those on a traced curve were dropped.
    pub seeds: usize,
}

/// An event a seeding branch found: where a curve is started.
#[derive(Debug, Clone)]
pub(crate) struct Seed {
    kind: EventKind,
    multiple: u32,
    state: State,
    x: f64,
    y: f64,
    amplitude: f64,
    knot: Option<f64>,
    time: Option<f64>,
}

/// The events the seeding branches of a window found, every kind: found once, traced for
/// each kind asked for.
pub(crate) struct Seeds(Vec<Seed>);

/// Branches per axis that seed the curves.
const SEED_BRANCHES: usize = 3;

/// Jumps tried across a kink before a curve ends there, each twice the last from the smallest
/// step.
const JUMPS: usize = 12;

/// The condition of an event kind at a knot.
fn condition(kind: EventKind, knot: Option<f64>) -> Result<Condition> {
    match (kind, knot) {
        (EventKind::Fold, _) => Ok(Condition::Fold),
        (EventKind::PeriodDoubling, _) => Ok(Condition::Doubling),
        (k, Some(v)) if k.is_grazing() => Ok(Condition::Grazing(v)),
        (k, _) => Err(Error::Input(format!("`{}` cannot be continued as a curve", k.as_str()))),
    }
}

struct Tracer<'a, 'f> {
    system: EventSystem<'a, 'f>,
    x: &'a ParameterRange,
    y: &'a ParameterRange,
    settings: &'a ContinuationSettings,
}

impl Tracer<'_, '_> {
    fn inside(&self, v: &DVector<f64>) -> bool {
        let (_, p, _) = self.system.split(v);
        self.x.contains(p[0]) && self.y.contains(p[1])
    }

    fn point(&self, v: &DVector<f64>) -> Result<CurvePoint> {
        let (z, p, t) = self.system.split(v);
        let (model, flow) = self.system.family.flow(&p)?;
        let n = self.system.family.multiple;
        let (s, _) = crate::periodic::measure_sampled(&flow, &model, "exact", z, n, self.settings.samples, None)?;
        Ok(CurvePoint {
            x: p[0],
            y: p[1],
            state: z,
            amplitude: s.amplitude,
            period: n,
            regime: s.rattle.regime,
            // The touch recurs every n T: reported within the orbit's first period.
            time: t.map(|t| t.rem_euclid(self.system.family.span(&model))),
        })
    }

    /// u'' at the touch (a grazing's curvature): where it vanishes the touch is an inflection
    /// and the grazing stops making sense.
    fn touch_curvature(&self, v: &DVector<f64>) -> Option<f64> {
        let Condition::Grazing(_) = self.system.condition else { return None };
        let (z, p, t) = self.system.split(v);
        let (model, flow) = self.system.family.flow(&p).ok()?;
        let fs = model.restoring_function();
        let t = t?.rem_euclid(self.system.family.span(&model));
        Some(relative_motion(&flow, &model, &fs, 0.0, z, t)[2])
    }

    /// The curve's point on the hyperplane through `predicted` normal to t, its tangent
    /// (along t) and the Newton steps.
    fn along(&self, predicted: &DVector<f64>, t: &DVector<f64>) -> Result<(DVector<f64>, DVector<f64>, usize)> {
        let constraint = Constraint::Arclength { tangent: t, predicted };
        let found = self.system.corrected(predicted, constraint, &self.settings.curve())?;
        let next = found.tangent(t).ok_or_else(|| Error::Solver("the curve has no tangent here".into()))?;
        Ok((found.x, next, found.iterations))
    }

    /// The point where the segment a -> b leaves the window, on the edge itself.
    fn edge(&self, a: &DVector<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
        let (_, pa, _) = self.system.split(a);
        let (_, pb, _) = self.system.split(b);
        for (i, range) in [self.x, self.y].into_iter().enumerate() {
            let (lo, hi) = (range.from.min(range.to), range.from.max(range.to));
            let edge = if pb[i] < lo {
                lo
            } else if pb[i] > hi {
                hi
            } else {
                continue;
            };
            let f = ((edge - pa[i]) / (pb[i] - pa[i])).clamp(0.0, 1.0);
            let mut guess = a + (b - a) * f;
            let column = 2 + i;
            guess[column] = edge / self.system.units.parameters[i];
            let fixed = Constraint::Fixed { column, value: guess[column] };
            return self.system.solve(&guess, fixed, &self.settings.location()).ok();
        }
        None
    }

    /// A point of the curve beyond a kink at v: Newton from steps along t each twice the last,
    /// from the smallest step to the largest, with no limit on the tangent's turn (at a kink it
    /// turns at once); the point and its tangent, turned to go on forward.
    fn jump(&self, v: &DVector<f64>, t: &DVector<f64>) -> Option<(DVector<f64>, DVector<f64>)> {
        let s = self.settings;
        let mut h = 4.0 * s.step_min;
        for _ in 0..JUMPS {
            if h > s.step_max {
                break;
            }
            let predicted = v + t * h;
            if let Ok((x, _, _)) = self.along(&predicted, t) {
                let secant = &x - v;
                let length = secant.norm();
                // On the same curve a little further: not back, not far off.
                let ahead = secant.dot(t) > 0.5 * length;
                if ahead && length <= 4.0 * h {
                    if let Ok(tn) = self.system.tangent(&x, &secant) {
                        return Some((x, tn));
                    }
                }
            }
            h *= 2.0;
        }
        None
    }

    /// Why the curve cannot go on from v: a grazing of a breakpoint the orbit touches there
    /// (the period map has a kink and the event ends at it), or the step's minimum.
    fn stuck(&self, v: &DVector<f64>) -> CurveEnd {
        match self.other_grazing(v) {
            Some(knot) => CurveEnd::Degenerate(format!(
                "the orbit also grazes the breakpoint u = {} here: the period map has a kink and the event does not go on past it",
                crate::error::number(knot)
            )),
            None => CurveEnd::Stopped("the step fell below its minimum".into()),
        }
    }

    /// The breakpoint the orbit at v grazes besides the curve's own touch, if any.
    fn other_grazing(&self, v: &DVector<f64>) -> Option<f64> {
        let (z, p, touch) = self.system.split(v);
        let (model, flow) = self.system.family.flow(&p).ok()?;
        let n = self.system.family.multiple;
        let per_period = self.settings.samples;
        let (samples, _) = crate::periodic::sample_periods(&flow, &model, z, n, per_period, None).ok()?;
        let dt = model.period() / per_period as f64;
        let scale = model.displacement_scale();
        let own = match self.system.condition {
            Condition::Grazing(k) => Some((k, touch)),
            _ => None,
        };
        super::orbit::extrema(&flow, &model, &samples, dt).into_iter().find_map(|e| {
            let knot = super::knots(&model)
                .into_iter()
                .map(|(k, _)| k)
                .min_by(|a, b| (e.u - a).abs().total_cmp(&(e.u - b).abs()))?;
            // The curve's own touch is no other grazing.
            let own_touch = own.is_some_and(|(k, t)| {
                k == knot && t.is_some_and(|t| (t.rem_euclid(dt * samples.len() as f64) - e.time).abs() < 2.0 * dt)
            });
            ((e.u - knot).abs() <= 1e-6 * scale && !own_touch).then_some(knot)
        })
    }

    /// Follows the curve from v along t; the points and how it ended.
    fn follow(
        &self,
        mut v: DVector<f64>,
        mut t: DVector<f64>,
        control: &Control,
    ) -> Result<(Vec<DVector<f64>>, CurveEnd)> {
        let s = self.settings;
        let mut out = vec![v.clone()];
        let mut steps = Stepper::new(s);
        let start = v.clone();
        let mut travelled = 0.0;
        let curvature0 = self.touch_curvature(&v);
        loop {
            control.check()?;
            if out.len() >= s.max_points {
                return Ok((out, CurveEnd::Stopped(format!("used up its {} points", s.max_points))));
            }
            let predicted = &v + &t * steps.h;
            let next = self.along(&predicted, &t).ok();
            let turn = |tn: &DVector<f64>| t.dot(tn).clamp(-1.0, 1.0).acos();
            let Some((x, tn, iterations)) = next.filter(|(_, tn, _)| turn(tn) <= s.max_turn) else {
                if steps.failed() {
                    continue;
                }
                // A kink of the period map (another touch of a breakpoint on the orbit): the
                // curve goes on past it with another tangent. Jump across.
                match self.jump(&v, &t) {
                    Some((x, tn)) => {
                        out.push(x.clone());
                        v = x;
                        t = tn;
                        steps = Stepper::new(s);
                        continue;
                    }
                    None => return Ok((out, self.stuck(&v))),
                }
            };
            if !self.inside(&x) {
                if let Some(e) = self.edge(&v, &x) {
                    out.push(e);
                }
                return Ok((out, CurveEnd::Window));
            }
            // In the parameter plane a fold curve turns back at a cusp.
            let plane = |w: &DVector<f64>| (w[2], w[3]);
            let (a, b) = (plane(&t), plane(&tn));
            let projected = (a.0 * b.0 + a.1 * b.1) / (a.0.hypot(a.1) * b.0.hypot(b.1)).max(1e-300);
            if self.system.condition == Condition::Fold && projected < 0.0 {
                out.push(x);
                return Ok((out, CurveEnd::Cusp));
            }
            if let (Some(c0), Some(c)) = (curvature0, self.touch_curvature(&x)) {
                if c0 * c <= 0.0 {
                    out.push(x);
                    let why =
                        "the touch turns into an inflection (u'' = 0): beyond it the orbit crosses the breakpoint";
                    return Ok((out, CurveEnd::Degenerate(why.into())));
                }
            }
            travelled += (&x - &v).norm();
            let home = (&x - &start).norm();
            out.push(x.clone());
            if travelled > 10.0 * s.step_max && home < steps.h {
                return Ok((out, CurveEnd::Closed));
            }
            v = x;
            t = tn;
            steps.accepted(iterations);
        }
    }
}

/// The curves of `kind` in the window x by y, seeded from branches from `initial`.
pub fn boundary(
    model: &Model,
    kind: EventKind,
    x: &ParameterRange,
    y: &ParameterRange,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<Boundary> {
    condition(kind, Some(0.0))?;
    let (model, seeds) = seeds(model, x, y, initial, settings, control)?;
    trace(&model, kind, x, y, &seeds, settings, control)
}

/// The window's model (its x and y at their ranges' starts) and the events of its seeding
/// branches: along x at [`SEED_BRANCHES`] values of y and along y at as many of x, each with
/// the branches of twice the period its doublings start.
pub(crate) fn seeds(
    model: &Model,
    x: &ParameterRange,
    y: &ParameterRange,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<(Model, Seeds)> {
    // Every two-parameter entry starts here: the settings are checked once, before any work.
    settings.validate()?;
    if x.key == y.key {
        return Err(Error::Input(format!("--x and --y are both `{}`: give two different parameters", x.key)));
    }
    // The curves do not depend on the model's own values of x and y (see `branch`).
    let mut model = model.clone();
    model.set(&x.key, x.from)?;
    model.set(&y.key, y.from)?;
    crate::exact::ExactFlow::new(&model)?;
    let mut seeds: Vec<Seed> = Vec::new();
    let quiet = |_: &super::BranchRow| {};
    let seeding = ContinuationSettings { follow_doubling: true, ..*settings };
    for (along, across) in [(x, y), (y, x)] {
        for i in 0..SEED_BRANCHES {
            let value = across.from + (across.to - across.from) * (i as f64 + 0.5) / SEED_BRANCHES as f64;
            let base = across.model(&model, value)?;
            let Ok(found) = branch(&base, along, initial, &seeding, control, &quiet) else {
                control.check()?;
                continue;
            };
            for e in found.events {
                let (px, py) = if std::ptr::eq(along, x) { (e.parameter, value) } else { (value, e.parameter) };
                seeds.push(Seed {
                    kind: e.kind,
                    multiple: e.orbit.point.period.unwrap_or(1),
                    state: e.orbit.point.state,
                    x: px,
                    y: py,
                    amplitude: e.orbit.point.amplitude,
                    knot: e.knot,
                    time: e.time,
                });
            }
        }
    }
    Ok((model, Seeds(seeds)))
}

/// True where a seed lies on a traced curve: the same event at the same knot and period, its
/// (x, y) within `reach` (in units of the ranges) of a segment of the curve, and its orbit's
/// amplitude the one the curve has there. Amplitude and place do not change with the point of
/// the orbit a seed starts on, nor with which period of the orbit it touches in.
fn on_curve(curve: &EventCurve, seed: &Seed, x: &ParameterRange, y: &ParameterRange, reach: f64, scale: f64) -> bool {
    if curve.knot != seed.knot || curve.points.first().is_none_or(|p| p.period != seed.multiple) {
        return false;
    }
    let plane = |px: f64, py: f64| ((px - x.from) / x.span(), (py - y.from) / y.span());
    let s = plane(seed.x, seed.y);
    let near = |a: &CurvePoint, b: &CurvePoint| {
        let (pa, pb) = (plane(a.x, a.y), plane(b.x, b.y));
        let (dx, dy) = (pb.0 - pa.0, pb.1 - pa.1);
        let length = dx * dx + dy * dy;
        let f = if length > 0.0 { (((s.0 - pa.0) * dx + (s.1 - pa.1) * dy) / length).clamp(0.0, 1.0) } else { 0.0 };
        let gap = (s.0 - pa.0 - f * dx).hypot(s.1 - pa.1 - f * dy);
        let amplitude = a.amplitude + f * (b.amplitude - a.amplitude);
        gap <= reach && (amplitude - seed.amplitude).abs() <= 1e-2 * amplitude.abs() + 1e-6 * scale
    };
    match curve.points.as_slice() {
        [only] => near(only, only),
        points => points.windows(2).any(|w| near(&w[0], &w[1])),
    }
}

/// The curves of `kind` through the seeds of that kind, each traced once.
pub(crate) fn trace(
    model: &Model,
    kind: EventKind,
    x: &ParameterRange,
    y: &ParameterRange,
    seeds: &Seeds,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<Boundary> {
    let ours: Vec<&Seed> = seeds.0.iter().filter(|s| s.kind == kind).collect();
    let found = ours.len();
    let scale = model.displacement_scale();
    let mut curves: Vec<EventCurve> = Vec::new();
    for seed in ours {
        control.check()?;
        if curves.iter().any(|c| on_curve(c, seed, x, y, 2.0 * settings.step_max, scale)) {
            continue;
        }
        let family = Family::new(model, &[&x.key, &y.key], seed.multiple);
        let units = Units::of(&family, &[x.span(), y.span()]);
        let system = EventSystem { family: &family, condition: condition(kind, seed.knot)?, units };
        let tracer = Tracer { system, x, y, settings };
        let v0 = tracer.system.join(seed.state, &[seed.x, seed.y], seed.time);
        let mut guess = DVector::zeros(v0.len());
        guess[2] = 1.0;
        let Ok(t0) = tracer.system.tangent(&v0, &guess) else { continue };
        let (forward, end_f) = tracer.follow(v0.clone(), t0.clone(), control)?;
        let back = -&t0;
        let (backward, end_b) = if end_f == CurveEnd::Closed {
            (vec![v0.clone()], CurveEnd::Closed)
        } else {
            tracer.follow(v0.clone(), back, control)?
        };
        let mut all: Vec<DVector<f64>> = backward.into_iter().rev().collect();
        all.extend(forward.into_iter().skip(1));
        let points = all.iter().map(|v| tracer.point(v)).collect::<Result<Vec<_>>>()?;
        curves.push(EventCurve { event: kind, knot: seed.knot, points, ends: [end_b, end_f] });
    }
    Ok(Boundary { event: kind, x_key: x.key.clone(), y_key: y.key.clone(), curves, seeds: found })
}

/// The rattle thresholds of a window: the curves of every grazing (drive side, back side, and
/// each further stage's breakpoint where the model has stages), of the folds and of the period
/// doublings, all from one set of seeding branches. A kind whose continuation fails is left out
/// with why, in `skipped`.
pub fn thresholds(
    model: &Model,
    x: &ParameterRange,
    y: &ParameterRange,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<Thresholds> {
    let mut kinds = vec![EventKind::GrazingDrive, EventKind::GrazingBack, EventKind::Fold, EventKind::PeriodDoubling];
    if !model.stages.is_empty() {
        kinds.push(EventKind::StageBoundary);
    }
    let (model, seeds) = seeds(model, x, y, initial, settings, control)?;
    let mut out = Thresholds { boundaries: Vec::new(), skipped: Vec::new() };
    for kind in kinds {
        control.check()?;
        match trace(&model, kind, x, y, &seeds, settings, control) {
            Ok(b) => out.boundaries.push(b),
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => out.skipped.push(format!("{}: {e}", kind.as_str())),
        }
    }
    Ok(out)
}

/// The curves [`thresholds`] found, one boundary per event kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Thresholds {
    /// One boundary per event kind that could be traced.
    pub boundaries: Vec<Boundary>,
    /// The event kinds left out, each with why (`KIND: error`).
    pub skipped: Vec<String>,
}
