//! `boundary`: an event continued in two parameters. Each curve point is an orbit of the
//! exact flow that satisfies the event's condition (closure and det(M -/+ I) = 0, or closure and
//! a touch u(t_g) = k, u'(t_g) = 0), solved by Newton in (state, \[t_g,\] x, y) and stepped by
//! arc length. Seeds come from branches along x at a few y and along y at a few x; each curve
//! is followed both ways to the window's edges, a cusp, or where its event stops making sense.

use super::locate::{Condition, EventSystem, Units};
use super::orbit::relative_motion;
use super::{branch, ContinuationSettings, EventKind, Family, Parameter};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::model::{Model, State};
use crate::rattle::Regime;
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
pub struct Curve {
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
    pub curves: Vec<Curve>,
    /// The events the seeding branches found, before those on a traced curve were dropped.
    pub seeds: usize,
}

/// An event a seeding branch found: where a curve is started.
struct Seed {
    multiple: u32,
    state: State,
    x: f64,
    y: f64,
    knot: Option<f64>,
    time: Option<f64>,
}

/// Branches per axis that seed the curves.
const SEED_BRANCHES: usize = 3;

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
    x: &'a Parameter,
    y: &'a Parameter,
    settings: &'a ContinuationSettings,
}

impl Tracer<'_, '_> {
    fn inside(&self, v: &[f64]) -> bool {
        let (_, p, _) = self.system.split(v);
        self.x.contains(p[0]) && self.y.contains(p[1])
    }

    fn point(&self, v: &[f64]) -> Result<CurvePoint> {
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
            time: t,
        })
    }

    /// u'' at the touch (a grazing's curvature): where it vanishes the touch is an inflection
    /// and the grazing stops making sense.
    fn touch_curvature(&self, v: &[f64]) -> Option<f64> {
        let Condition::Grazing(_) = self.system.condition else { return None };
        let (z, p, t) = self.system.split(v);
        let (model, flow) = self.system.family.flow(&p).ok()?;
        let fs = model.restoring_function();
        let t = t?.rem_euclid(self.system.family.span(&model));
        Some(relative_motion(&flow, &model, &fs, 0.0, z, t)[2])
    }

    /// The point where the segment a -> b leaves the window, on the edge itself.
    fn edge(&self, a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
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
            let mut guess: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + (y - x) * f).collect();
            let column = 2 + i;
            guess[column] = edge / self.system.units.parameters[i];
            let mut along = vec![0.0; guess.len()];
            along[column] = 1.0;
            return self.system.newton(&guess, Some((&along, &guess)), 1e-11, 20).ok();
        }
        None
    }

    /// Follows the curve from v along t; the points and how it ended.
    fn follow(&self, mut v: Vec<f64>, mut t: Vec<f64>, control: &Control) -> Result<(Vec<Vec<f64>>, CurveEnd)> {
        let s = self.settings;
        let mut out = vec![v.clone()];
        let mut h = s.step;
        let start = v.clone();
        let mut travelled = 0.0;
        let curvature0 = self.touch_curvature(&v);
        loop {
            control.check()?;
            if out.len() >= s.max_points {
                return Ok((out, CurveEnd::Stopped(format!("used up its {} points", s.max_points))));
            }
            let predicted: Vec<f64> = v.iter().zip(&t).map(|(a, b)| a + h * b).collect();
            let next = self.system.newton(&predicted, Some((&t, &predicted)), 1e-10, s.iterations).ok();
            let next = next.and_then(|x| self.system.tangent(&x, &t).ok().map(|tn| (x, tn)));
            let turn = |tn: &[f64]| t.iter().zip(tn).map(|(a, b)| a * b).sum::<f64>().clamp(-1.0, 1.0).acos();
            let Some((x, tn)) = next.filter(|(_, tn)| turn(tn) <= s.max_turn) else {
                h *= 0.5;
                if h < s.step_min {
                    return Ok((out, CurveEnd::Stopped("the step fell below its minimum".into())));
                }
                continue;
            };
            if !self.inside(&x) {
                if let Some(e) = self.edge(&v, &x) {
                    out.push(e);
                }
                return Ok((out, CurveEnd::Window));
            }
            // In the parameter plane a fold curve turns back at a cusp.
            let plane = |w: &[f64]| (w[2], w[3]);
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
            travelled += x.iter().zip(&v).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            let home = x.iter().zip(&start).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            out.push(x.clone());
            if travelled > 10.0 * s.step_max && home < h {
                return Ok((out, CurveEnd::Closed));
            }
            v = x;
            t = tn;
            h = (h * 1.3).min(s.step_max);
        }
    }
}

/// The curves of `kind` in the window x by y, seeded from branches from `initial`.
pub fn boundary(
    model: &Model,
    kind: EventKind,
    x: &Parameter,
    y: &Parameter,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<Boundary> {
    if x.key == y.key {
        return Err(Error::Input(format!("--x and --y are both `{}`: give two different parameters", x.key)));
    }
    condition(kind, Some(0.0))?;
    // The curves do not depend on the model's own values of x and y (see `branch`).
    let mut model = model.clone();
    model.set(&x.key, x.from)?;
    model.set(&y.key, y.from)?;
    let model = &model;
    crate::exact::ExactFlow::new(model)?;
    // Seeds: the events of this kind along x at a few y, and along y at a few x.
    let mut seeds: Vec<Seed> = Vec::new();
    let quiet = |_: &super::BranchRow| {};
    for (along, across) in [(x, y), (y, x)] {
        for i in 0..SEED_BRANCHES {
            let value = across.from + (across.to - across.from) * (i as f64 + 0.5) / SEED_BRANCHES as f64;
            let base = across.model(model, value)?;
            let Ok(found) = branch(&base, along, initial, settings, control, &quiet) else {
                control.check()?;
                continue;
            };
            for e in found.events.iter().filter(|e| e.kind == kind) {
                let (px, py) = if std::ptr::eq(along, x) { (e.parameter, value) } else { (value, e.parameter) };
                let multiple = e.orbit.point.period.unwrap_or(1);
                seeds.push(Seed { multiple, state: e.orbit.point.state, x: px, y: py, knot: e.knot, time: e.time });
            }
        }
    }
    let found = seeds.len();
    let mut curves: Vec<(Vec<Vec<f64>>, Curve)> = Vec::new();
    for Seed { multiple, state: z, x: px, y: py, knot, time } in seeds {
        control.check()?;
        let family = Family::new(model, &[&x.key, &y.key], multiple);
        let units = Units::of(&family, &[x.span(), y.span()]);
        let system = EventSystem { family: &family, condition: condition(kind, knot)?, units };
        let tracer = Tracer { system, x, y, settings };
        let v0 = tracer.system.join(z, &[px, py], time);
        // A seed on a curve already traced adds nothing.
        let near =
            |w: &[f64]| w.iter().zip(&v0).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() < 2.0 * settings.step_max;
        if curves.iter().any(|(vs, c)| c.knot == knot && vs.iter().any(|w| near(w))) {
            continue;
        }
        let mut guess = vec![0.0; v0.len()];
        guess[2] = 1.0;
        let Ok(t0) = tracer.system.tangent(&v0, &guess) else { continue };
        let (forward, end_f) = tracer.follow(v0.clone(), t0.clone(), control)?;
        let back: Vec<f64> = t0.iter().map(|a| -a).collect();
        let (backward, end_b) = if end_f == CurveEnd::Closed {
            (vec![v0.clone()], CurveEnd::Closed)
        } else {
            tracer.follow(v0.clone(), back, control)?
        };
        let mut all: Vec<Vec<f64>> = backward.into_iter().rev().collect();
        all.extend(forward.into_iter().skip(1));
        let points = all.iter().map(|v| tracer.point(v)).collect::<Result<Vec<_>>>()?;
        curves.push((all, Curve { event: kind, knot, points, ends: [end_b, end_f] }));
    }
    Ok(Boundary {
        event: kind,
        x_key: x.key.clone(),
        y_key: y.key.clone(),
        curves: curves.into_iter().map(|(_, c)| c).collect(),
        seeds: found,
    })
}

/// The rattle thresholds of a window: the curves of every grazing (drive side, back side, and
/// each further stage's breakpoint where the model has stages) and of the folds. A kind whose
/// continuation fails is left out with why, in `skipped`.
pub fn thresholds(
    model: &Model,
    x: &Parameter,
    y: &Parameter,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<Thresholds> {
    let mut kinds = vec![EventKind::GrazingDrive, EventKind::GrazingBack, EventKind::Fold];
    if !model.stages.is_empty() {
        kinds.push(EventKind::StageBoundary);
    }
    let mut out = Thresholds { boundaries: Vec::new(), skipped: Vec::new() };
    for kind in kinds {
        control.check()?;
        match boundary(model, kind, x, y, initial, settings, control) {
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
