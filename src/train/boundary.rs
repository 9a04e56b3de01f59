//! `boundary` on a gear train: an event of its branches continued in two of its scalars, the
//! threshold curves of the parameter plane. Each curve point is a periodic orbit of the exact
//! period map P^n(z; x, y) that satisfies the event's condition g(z; x, y) = 0:
//! - fold: the real multiplier nearest +1 is 1; period doubling: the real one nearest -1 is -1;
//! - Neimark-Sacker: the complex pair nearest the unit circle is on it (|lambda|^2 = 1);
//! - grazing of clearance j: the orbit's largest u_j is b+_j (drive) or its smallest -b-_j (back).
//!
//! The 2n + 1 equations (P^n(z) - z, g) in the 2n + 2 unknowns (z, x, y) are followed by
//! pseudo-arclength on the one continuation core ([`crate::arclength`]), the period map's
//! Jacobian the exact monodromy, the parameters' columns and g's row one-sided differences.
//! Seeds are the events the train's branches meet along x at three values of y and along y at
//! three of x; a seed on a curve already traced adds nothing. Each curve runs both ways to the
//! window's edges, back to where it began, or where its event stops making sense.

use super::branch::{branch_from_orbit, branch_searched, TrainBranch, TrainBranchRow, TrainEventKind};
use super::file::TrainPreset;
use super::steady::TrainSolver;
use super::steady::{measure, ClearanceMeasures, TrainSystem};
use super::{Contact, Train};
use crate::arclength::{self, Constraint, ContinuationSettings, Problem, Stepper};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::shooting::{Lyapunov, SearchSettings};
use crate::solution::Stability;
use crate::space::Space;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// One axis of the window: a key of the preset and its range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainRange {
    /// The key (`omega`, `mesh.1.damping`, ...).
    pub key: String,
    /// One end.
    pub from: f64,
    /// The other end.
    pub to: f64,
}

impl TrainRange {
    fn width(&self) -> f64 {
        (self.to - self.from).abs()
    }

    fn contains(&self, v: f64) -> bool {
        v >= self.from.min(self.to) && v <= self.from.max(self.to)
    }

    fn middle(&self) -> f64 {
        0.5 * (self.from + self.to)
    }
}

/// A point of a curve: the two parameters and the orbit there.
#[derive(Debug, Clone, Serialize)]
pub struct TrainCurvePoint {
    /// The first parameter's value.
    pub x: f64,
    /// The second parameter's value.
    pub y: f64,
    /// The orbit's period in excitation periods.
    pub period: u32,
    /// Its stability from its multipliers.
    pub stability: Stability,
    /// Its 2n Floquet multipliers as [re, im].
    pub floquet_multipliers: Vec<[f64; 2]>,
    /// Each clearance's measures over the orbit.
    pub clearances: Vec<ClearanceMeasures>,
    /// Its state (q, q') at t = 0.
    pub state: Vec<f64>,
}

/// One curve of the event, its points in order along it.
#[derive(Debug, Clone, Serialize)]
pub struct TrainCurve {
    /// The orbits' period in excitation periods.
    pub period: u32,
    /// The points.
    pub points: Vec<TrainCurvePoint>,
    /// Why each end ends, first point's end first, in words: `window` (it left the window, the
    /// last point on the edge), `closed` (back where it began), `max_points`, `stalled` (the
    /// step fell below its minimum) or `degenerate: ...` (the event stops making sense).
    pub ends: [String; 2],
}

/// An event's curves in the window.
#[derive(Debug, Clone, Serialize)]
pub struct TrainBoundary {
    /// The event.
    pub event: TrainEventKind,
    /// The clearance a grazing is of (from 1); none for the others.
    pub clearance: Option<usize>,
    /// The first parameter.
    pub x: TrainRange,
    /// The second parameter.
    pub y: TrainRange,
    /// The curves found.
    pub curves: Vec<TrainCurve>,
}

/// The family of trains over the plane, and the event's condition on it.
struct Plane<'a> {
    preset: &'a TrainPreset,
    x: &'a TrainRange,
    y: &'a TrainRange,
    event: TrainEventKind,
    /// The clearance a grazing is of (0-based).
    clearance: usize,
    multiple: u32,
    units: DVector<f64>,
}

/// A seed: (x, y), the orbit's period and state there, and whether it was met along x.
type Seed = (f64, f64, u32, DVector<f64>, bool);

/// Excitation periods a seed's branch runs from its start to find its first orbit: briefly,
/// then longer where no line's end reached an orbit.
const SEED_PERIODS: [usize; 2] = [300, 2000];

/// Relative step of the one-sided differences, in the unknowns' own units.
const DIFFERENCE: f64 = 1e-7;

impl Plane<'_> {
    fn train(&self, x: f64, y: f64) -> Result<Train> {
        let mut preset = self.preset.clone();
        preset.set(&self.x.key, x)?;
        preset.set(&self.y.key, y)?;
        Ok(preset.train)
    }

    fn dimension(&self) -> usize {
        self.units.len()
    }

    /// (z, x, y) from dimensionless unknowns.
    fn split(&self, u: &DVector<f64>) -> (DVector<f64>, f64, f64) {
        let d = self.dimension();
        (u.rows(0, d).component_mul(&self.units), u[d] * self.x.width(), u[d + 1] * self.y.width())
    }

    fn join(&self, z: &DVector<f64>, x: f64, y: f64) -> DVector<f64> {
        let d = self.dimension();
        let mut u = z.component_div(&self.units).insert_rows(d, 2, 0.0);
        (u[d], u[d + 1]) = (x / self.x.width(), y / self.y.width());
        u
    }

    /// Whether the event's condition is read off the monodromy (all but the grazings).
    fn on_monodromy(&self) -> bool {
        !matches!(self.event, TrainEventKind::GrazingDrive | TrainEventKind::GrazingBack)
    }

    /// P^n(z) on the train at one (x, y) (its flow built once for every use there), with its
    /// monodromy where asked.
    fn map(
        &self,
        system: &TrainSystem,
        z: &DVector<f64>,
        monodromy: bool,
    ) -> Result<(DVector<f64>, Option<DMatrix<f64>>)> {
        let span = system.train.period() * self.multiple as f64;
        let run = system.flow.run(0.0, z.clone(), span, &[], monodromy)?;
        Ok((run.end, run.jacobian))
    }

    /// The event's condition at z on the train of `system`, from the monodromy there where it
    /// is given.
    fn condition(&self, system: &TrainSystem, z: &DVector<f64>, monodromy: Option<&DMatrix<f64>>) -> Result<f64> {
        let nearest = |m: &DMatrix<f64>, complex: bool, target: f64| -> Option<[f64; 2]> {
            DVector::<f64>::eigenvalues(m)
                .into_iter()
                .filter(|v| (v[1].abs() > 1e-12 * (1.0 + v[0].abs())) == complex && (!complex || v[1] > 0.0))
                .min_by(|a, b| {
                    let off =
                        |v: &[f64; 2]| if complex { (v[0].hypot(v[1]) - 1.0).abs() } else { (v[0] - target).abs() };
                    off(a).total_cmp(&off(b))
                })
        };
        let with_monodromy = |f: &dyn Fn(&DMatrix<f64>) -> Result<f64>| -> Result<f64> {
            match monodromy {
                Some(m) => f(m),
                None => f(&self.map(system, z, true)?.1.unwrap_or_else(|| DMatrix::zeros(0, 0))),
            }
        };
        // Told apart from a failure by its kind: the curve ends there, saying why.
        let degenerate =
            |what: &str| Error::Unsupported { method: "boundary".into(), reason: format!("the orbit has no {what}") };
        match self.event {
            TrainEventKind::Fold => with_monodromy(&|m| {
                nearest(m, false, 1.0).map(|v| v[0] - 1.0).ok_or_else(|| degenerate("real multiplier"))
            }),
            TrainEventKind::PeriodDoubling => with_monodromy(&|m| {
                nearest(m, false, -1.0).map(|v| v[0] + 1.0).ok_or_else(|| degenerate("real multiplier"))
            }),
            TrainEventKind::NeimarkSacker => with_monodromy(&|m| {
                nearest(m, true, 1.0)
                    .map(|v| v[0] * v[0] + v[1] * v[1] - 1.0)
                    .ok_or_else(|| degenerate("complex pair of multipliers"))
            }),
            TrainEventKind::GrazingDrive | TrainEventKind::GrazingBack => {
                let measured = measure(system, z, self.multiple)?;
                let (c, u) = (&system.train.clearances[self.clearance], &measured.clearances[self.clearance]);
                let unit = self.units.rows(0, self.dimension() / 2).amax();
                let wall = |side: Contact| side.clearance().ok_or_else(|| degenerate("wall on that side"));
                Ok(if self.event == TrainEventKind::GrazingDrive {
                    (u.max - wall(c.drive)?) / unit
                } else {
                    (-wall(c.back)? - u.min) / unit
                })
            }
        }
    }

    /// The difference step of parameter `which` (0: x, 1: y) at v, toward a side the preset
    /// takes, in the unknowns' units.
    fn step(&self, which: usize, x: f64, y: f64) -> f64 {
        let axis = if which == 0 { self.x } else { self.y };
        let inward = if axis.to >= axis.from { DIFFERENCE } else { -DIFFERENCE };
        let h = inward * axis.width();
        let moved = if which == 0 { self.train(x + h, y) } else { self.train(x, y + h) };
        if moved.is_ok() {
            inward
        } else {
            -inward
        }
    }

    fn point(&self, u: &DVector<f64>, monodromy: &DMatrix<f64>) -> Result<TrainCurvePoint> {
        let (z, x, y) = self.split(u);
        let train = self.train(x, y)?;
        let system = TrainSystem::new(&train)?;
        let measured = measure(&system, &z, self.multiple)?;
        let radius = DVector::<f64>::spectral_radius(monodromy);
        Ok(TrainCurvePoint {
            x,
            y,
            period: self.multiple,
            stability: Stability::of(radius, train.undamped()),
            floquet_multipliers: DVector::<f64>::eigenvalues(monodromy),
            clearances: measured.clearances,
            state: z.iter().copied().collect(),
        })
    }
}

impl Problem for Plane<'_> {
    /// The monodromy at the point.
    type Extra = DMatrix<f64>;

    fn evaluate(&mut self, u: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, DMatrix<f64>)> {
        let d = self.dimension();
        let (z, x, y) = self.split(u);
        let train = self.train(x, y)?;
        let here = TrainSystem::new(&train)?;
        let (image, m) = self.map(&here, &z, true)?;
        let m = m.ok_or_else(|| Error::Solver("the flow returned no monodromy".into()))?;
        let g = self.condition(&here, &z, Some(&m))?;
        let mut residual = (&image - &z).component_div(&self.units).insert_row(d, 0.0);
        residual[d] = g;
        let mut jacobian = DMatrix::zeros(d + 1, d + 2);
        for r in 0..d {
            for c in 0..d {
                let identity = if r == c { 1.0 } else { 0.0 };
                jacobian[(r, c)] = (m[(r, c)] - identity) * self.units[c] / self.units[r];
            }
        }
        for which in 0..2 {
            let h = self.step(which, x, y);
            let (xm, ym) = if which == 0 { (x + h * self.x.width(), y) } else { (x, y + h * self.y.width()) };
            let shifted = self.train(xm, ym)?;
            let there = TrainSystem::new(&shifted)?;
            // One run there gives both the image and, where the condition needs it, the monodromy.
            let (moved, monodromy) = self.map(&there, &z, self.on_monodromy())?;
            for r in 0..d {
                jacobian[(r, d + which)] = (moved[r] - image[r]) / self.units[r] / h;
            }
            jacobian[(d, d + which)] = (self.condition(&there, &z, monodromy.as_ref())? - g) / h;
        }
        for c in 0..d {
            let h = DIFFERENCE * (1.0 + u[c].abs());
            let mut moved = z.clone();
            moved[c] += h * self.units[c];
            jacobian[(d, c)] = (self.condition(&here, &moved, None)? - g) / h;
        }
        Ok((residual, jacobian, m))
    }

    /// |R| relative to 1 + |z|, both dimensionless.
    fn residual_size(&self, u: &DVector<f64>, residual: &DVector<f64>) -> f64 {
        residual.norm() / (1.0 + u.rows(0, self.dimension()).norm())
    }
}

/// A point accepted on a curve: the unknowns, the tangent and the monodromy.
struct Accepted {
    u: DVector<f64>,
    tangent: DVector<f64>,
    point: TrainCurvePoint,
}

/// Follows a curve one way from `start` along `tangent`: its points after the start and why
/// it ended.
fn follow(
    plane: &mut Plane,
    start: &Accepted,
    settings: &ContinuationSettings,
    budget: usize,
    control: &Control,
) -> Result<(Vec<TrainCurvePoint>, String)> {
    let d = plane.dimension();
    let mut steps = Stepper::new(settings);
    let (mut here_u, mut here_t) = (start.u.clone(), start.tangent.clone());
    let mut points = Vec::new();
    loop {
        control.check()?;
        if points.len() + 1 >= budget {
            return Ok((points, "max_points".into()));
        }
        let predicted = steps.predict(&here_u, &here_t);
        let constraint = Constraint::Arclength { tangent: &here_t, predicted: &predicted };
        let corrected = match arclength::correct(plane, predicted.clone(), constraint, &settings.curve()) {
            Err(Error::Unsupported { reason, .. }) => return Ok((points, format!("degenerate: {reason}"))),
            found => found.ok(),
        };
        let next = corrected.and_then(|c| {
            let t = c.tangent(&here_t)?;
            (t.dot(&here_t).clamp(-1.0, 1.0).acos() <= settings.max_turn).then_some((c, t))
        });
        let Some((found, tangent)) = next else {
            if !steps.failed() {
                return Ok((points, "stalled".into()));
            }
            continue;
        };
        let (_, x, y) = plane.split(&found.x);
        if !(plane.x.contains(x) && plane.y.contains(y)) {
            // The last point on the edge it left by.
            let (hx, hy) = (here_u[d] * plane.x.width(), here_u[d + 1] * plane.y.width());
            let (column, edge, from, to) = if !plane.x.contains(x) {
                let edge = if (x - plane.x.from).abs() < (x - plane.x.to).abs() { plane.x.from } else { plane.x.to };
                (d, edge / plane.x.width(), hx / plane.x.width(), x / plane.x.width())
            } else {
                let edge = if (y - plane.y.from).abs() < (y - plane.y.to).abs() { plane.y.from } else { plane.y.to };
                (d + 1, edge / plane.y.width(), hy / plane.y.width(), y / plane.y.width())
            };
            let guess = &here_u + (&found.x - &here_u) * ((edge - from) / (to - from));
            let fixed = Constraint::Fixed { column, value: edge };
            if let Ok(last) = arclength::correct(plane, guess, fixed, &settings.location()) {
                // Not again where the curve already stands on the edge (a seed on it).
                if (&last.x - &here_u).rows(d, 2).amax() > 1e-9 {
                    points.push(plane.point(&last.x, &last.extra)?);
                }
            }
            return Ok((points, "window".into()));
        }
        points.push(plane.point(&found.x, &found.extra)?);
        // Back where it began (in the state too: a curve may creep in the plane while its
        // orbit changes).
        let back = (&found.x - &start.u).norm();
        if points.len() > 4 && back < steps.h.max(settings.step_min) {
            return Ok((points, "closed".into()));
        }
        here_u = found.x;
        here_t = tangent;
        steps.accepted(found.iterations);
    }
}

/// Whether (x, y) lies on a curve already traced of the same period (within two of the
/// largest steps in the window's units).
fn traced(curves: &[TrainCurve], period: u32, x: f64, y: f64, plane: &Plane, settings: &ContinuationSettings) -> bool {
    let near = 2.0 * settings.step_max;
    curves
        .iter()
        .filter(|c| c.period == period)
        .flat_map(|c| &c.points)
        .any(|p| ((p.x - x) / plane.x.width()).hypot((p.y - y) / plane.y.width()) < near)
}

/// The curves of `event` (of clearance `clearance`, from 1, for a grazing) of `preset` in the
/// window x by y, seeded from the branches that `start` (rest where None) reaches.
pub fn boundary(
    preset: &TrainPreset,
    (event, clearance): (TrainEventKind, Option<usize>),
    x: &TrainRange,
    y: &TrainRange,
    start: Option<&DVector<f64>>,
    settings: &ContinuationSettings,
    control: &Control,
) -> Result<TrainBoundary> {
    settings.validate()?;
    for axis in [x, y] {
        if !(axis.from.is_finite() && axis.to.is_finite() && axis.from != axis.to) {
            return Err(Error::Input(format!(
                "--x/--y {}={}:{}: two different finite ends",
                axis.key, axis.from, axis.to
            )));
        }
        preset.get(&axis.key)?;
    }
    if x.key == y.key {
        return Err(Error::Input(format!("--x and --y both take {}: a plane needs two keys", x.key)));
    }
    let count = preset.train.clearances.len();
    let grazing = matches!(event, TrainEventKind::GrazingDrive | TrainEventKind::GrazingBack);
    let clearance = match (grazing, clearance) {
        (false, None) => None,
        (false, Some(j)) => {
            return Err(Error::Input(format!(
                "clearance {j}: a {} is of the whole orbit, not of a clearance",
                event.as_str()
            )))
        }
        (true, None) => Some(1),
        (true, Some(j)) if (1..=count).contains(&j) => Some(j),
        (true, Some(j)) => {
            return Err(Error::Input(format!("clearance {j}: {} has clearances 1 to {count}", preset.name)))
        }
    };
    if let Some(j) = clearance {
        let c = &preset.train.clearances[j - 1];
        let side = if event == TrainEventKind::GrazingDrive { c.drive } else { c.back };
        if side.clearance().is_none() {
            return Err(Error::Input(format!(
                "{}: clearance {j} of {} has no contact on that side (\"none\"): there is no wall to graze",
                event.as_str(),
                preset.name
            )));
        }
    }
    // Every corner of the window is a train the preset takes, and its runs are refused before
    // any work where they would be too long (w near 0), as for every command.
    for (cx, cy) in [(x.from, y.from), (x.from, y.to), (x.to, y.from), (x.to, y.to)] {
        let mut corner = preset.clone();
        corner.set(&x.key, cx)?;
        corner.set(&y.key, cy)?;
        corner.train.validate()?;
        corner.train.check_run(corner.train.period() * SEED_PERIODS[1] as f64, "the boundary's seed branches")?;
    }
    // Seeds: the events of the branches along each axis, from each end (a branch that turns
    // back at a fold sees only its side), at three values of the other.
    let mut seeds = Vec::new();
    let lines: Vec<(bool, f64, bool)> = [y, x]
        .iter()
        .enumerate()
        .flat_map(|(i, other)| [other.from, other.middle(), other.to].map(|v| (i == 0, v)))
        .flat_map(|(along_x, v)| [(along_x, v, false), (along_x, v, true)])
        .collect();
    control.set_total(lines.len());
    // The seeds' branches take the points they need (--points bounds each curve), and give up
    // soon on a start with no period (quasi-periodic motion past a Neimark-Sacker point): the
    // line from the other end may still find an orbit there.
    let along = ContinuationSettings {
        max_points: ContinuationSettings::default().max_points.max(settings.max_points),
        ..*settings
    };
    let lean = |periods: usize| {
        TrainSolver::from(SearchSettings {
            max_periods: periods,
            transient_budget: 1,
            lyapunov: Lyapunov::Off,
            ..SearchSettings::default()
        })
    };
    // The orbits the lines' branches pass, by line: where a line's own ends reach no orbit
    // (chaos or a torus from rest), the orbit another line's branch passes where the two
    // lines cross starts its branch instead (stable or not).
    let mut passed: Vec<(bool, f64, Vec<TrainBranchRow>)> = Vec::new();
    type Passed = Vec<(bool, f64, Vec<TrainBranchRow>)>;
    let take = |found: TrainBranch, along_x: bool, held: f64, seeds: &mut Vec<Seed>, passed: &mut Passed| {
        for e in found.events.iter().filter(|e| e.kind == event && e.clearance == clearance) {
            let (ex, ey) = if along_x { (e.parameter, held) } else { (held, e.parameter) };
            seeds.push((ex, ey, e.row.period, DVector::from_vec(e.row.state.clone()), along_x));
        }
        passed.push((along_x, held, found.rows));
    };
    let mut missed = Vec::new();
    // The lines' ends from rest, searched briefly; where none reaches an orbit (a long
    // transient from rest everywhere), once more with a longer search.
    for periods in SEED_PERIODS {
        for &(along_x, held, reversed) in &lines {
            control.check()?;
            let (run, other) = if along_x { (x, y) } else { (y, x) };
            let mut line = preset.clone();
            line.set(&other.key, held)?;
            let ends = if reversed { (run.to, run.from) } else { (run.from, run.to) };
            match branch_searched(&line, &run.key, ends, start, &lean(periods), &along, control, &|_| {}) {
                Ok(found) => take(found, along_x, held, &mut seeds, &mut passed),
                Err(e) if e.is_cancelled() => return Err(e),
                Err(_) => missed.push((along_x, held, ends)), // no orbit at this end of the line
            }
            control.advance(1);
        }
        if !passed.is_empty() {
            break;
        }
        missed.clear();
        control.set_total(2 * lines.len());
    }
    // Only a line neither of whose ends reached an orbit.
    missed.retain(|(a, h, _)| !passed.iter().any(|(pa, ph, _)| pa == a && ph == h));
    missed.dedup_by(|p, q| p.0 == q.0 && p.1 == q.1);
    for (along_x, held, (from, _)) in missed {
        control.check()?;
        let (run, other) = if along_x { (x, y) } else { (y, x) };
        // The nearest row, to `held`, of a crossing line's branch (its own parameter is the
        // crossing line's held value).
        let crossing = passed
            .iter()
            .filter(|(a, _, _)| *a != along_x)
            .flat_map(|(_, v, rows)| rows.iter().map(move |r| (*v, r)))
            .min_by(|a, b| (a.1.parameter - held).abs().total_cmp(&(b.1.parameter - held).abs()));
        let Some((at, row)) = crossing.filter(|(_, r)| (r.parameter - held).abs() <= 0.05 * other.width()) else {
            continue;
        };
        let (z, period) = (DVector::from_column_slice(&row.state), row.period);
        let mut line = preset.clone();
        line.set(&other.key, held)?;
        // From the crossing toward this line's missed end.
        match branch_from_orbit(&line, &run.key, (at, from), (&z, period), &along, control, &|_| {}) {
            Ok(found) => take(found, along_x, held, &mut seeds, &mut passed),
            Err(e) if e.is_cancelled() => return Err(e),
            Err(_) => {} // the crossing's orbit could not be continued along this line
        }
    }
    let mut curves: Vec<TrainCurve> = Vec::new();
    for (sx, sy, period, z, along_x) in seeds {
        control.check()?;
        let mut plane = Plane {
            preset,
            x,
            y,
            event,
            clearance: clearance.map_or(0, |j| j - 1),
            multiple: period,
            units: preset.train.units(),
        };
        if traced(&curves, period, sx, sy, &plane, settings) {
            continue;
        }
        // Onto the curve with the parameter its branch held kept.
        let d = plane.dimension();
        let u = plane.join(&z, sx, sy);
        let held = if along_x {
            Constraint::Fixed { column: d + 1, value: u[d + 1] }
        } else {
            Constraint::Fixed { column: d, value: u[d] }
        };
        let Ok(first) = arclength::correct(&mut plane, u, held, &settings.location()) else { continue };
        let mut along = DVector::zeros(d + 2);
        along[if along_x { d + 1 } else { d }] = 1.0;
        let Some(tangent) = first.tangent(&along) else { continue };
        let start_point = plane.point(&first.x, &first.extra)?;
        let (fx, fy) = (start_point.x, start_point.y);
        if traced(&curves, period, fx, fy, &plane, settings) {
            continue;
        }
        let budget = settings.max_points;
        let ahead = Accepted { u: first.x.clone(), tangent: tangent.clone(), point: start_point.clone() };
        let (forward, forward_end) = follow(&mut plane, &ahead, settings, budget, control)?;
        let (backward, backward_end) = if forward_end == "closed" {
            (Vec::new(), "closed".to_string())
        } else {
            let behind = Accepted { u: first.x, tangent: -tangent, point: start_point.clone() };
            follow(&mut plane, &behind, settings, budget.saturating_sub(forward.len()), control)?
        };
        let mut points: Vec<TrainCurvePoint> = backward.into_iter().rev().collect();
        points.push(ahead.point);
        points.extend(forward);
        curves.push(TrainCurve { period, points, ends: [backward_end, forward_end] });
    }
    Ok(TrainBoundary { event, clearance, x: x.clone(), y: y.clone(), curves })
}
