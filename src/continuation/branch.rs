//! `branch`: pseudo-arclength continuation of a fixed point of the exact period map P^n(z; p)
//! in one parameter, from the steady state an initial state reaches at the range's start,
//! through folds onto the unstable parts and back, to the range's other end (or its start,
//! where the branch turns back). Along it every fold, period doubling and grazing is located
//! on its own condition; at a period doubling the branch of twice the period can be followed.

use super::locate::{Condition, EventSystem, Units};
use super::orbit::{crossings, measure, BranchRow, Extremum};
use super::{knots, ContinuationSettings, Event, EventKind, Family, ParameterRange};
use crate::arclength::{self, events, Constraint, End, FixedPoints, Stepper};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::linalg::{eigenvalues, Mat2};
use crate::methods::shooting::{find_steady, SearchSettings};
use crate::model::{Model, State};
use crate::solution::Start;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// A branch: its rows in arc-length order (the doubled branches after the main one), the
/// events located along it, and why each followed branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// The parameter's key.
    pub key: String,
    /// The rows in arc-length order, the doubled branches after the main one.
    pub rows: Vec<BranchRow>,
    /// The events located along the branch.
    pub events: Vec<Event>,
    /// One line per branch followed: where and why it ended.
    pub ends: Vec<String>,
}

/// One accepted point of the continuation with what the event tests need.
#[derive(Debug, Clone)]
struct Point {
    /// Dimensionless (z0, z1, p).
    x: DVector<f64>,
    tangent: DVector<f64>,
    monodromy: Mat2,
    extrema: Vec<Extremum>,
    row: BranchRow,
    /// On a branch of twice the period: P^(n/2)(z) - z (dimensionless), the orbit's part of
    /// the longer period. It shrinks to nothing where the branch rejoins the shorter one.
    half_gap: Option<[f64; 2]>,
}

/// Below this part of the longer period an orbit is too near the doubling it came from for
/// its multipliers to tell a fold or a doubling (they all sit at +1 there).
const NEAR_DOUBLING: f64 = 1e-4;

/// The continuation of one family in one parameter.
struct Follower<'a, 'f> {
    family: &'a Family<'f>,
    parameter: &'a ParameterRange,
    settings: &'a ContinuationSettings,
    units: Units,
    knots: Vec<(f64, EventKind)>,
    /// The branch's number in the output.
    index: usize,
    /// For a branch of twice the period, the family of the period it came from: it ends where
    /// its orbit closes after half its period again (where it rejoins).
    half: Option<Family<'f>>,
    /// Where a branch of twice the period rejoined the shorter one, once it has.
    rejoined: std::cell::Cell<Option<f64>>,
}

/// The dimensionless unknown of the continued parameter.
const PARAMETER: usize = 2;

impl Follower<'_, '_> {
    fn state(&self, x: &DVector<f64>) -> (State, f64) {
        ([x[0] * self.units.d, x[1] * self.units.v], x[PARAMETER] * self.units.parameters[0])
    }

    /// The corrector onto the branch from `guess` under `constraint`: the solution, its
    /// tangent (turned along `along`) and monodromy, and the iterations.
    fn correct(
        &self,
        guess: DVector<f64>,
        constraint: Constraint,
        along: &DVector<f64>,
    ) -> Option<(DVector<f64>, DVector<f64>, Mat2, usize)> {
        // F(x) = P^n(z; p) - z = 0 in dimensionless x = (z0, z1, p).
        let map = |z: &State, p: f64| self.family.map(*z, &[p]);
        let image = |z: &State, p: f64| self.family.image(*z, &[p]);
        let step = |p: f64| self.family.parameter_step(&[p], 0, self.units.parameters[0]);
        let mut problem = FixedPoints {
            map: &map,
            image: &image,
            scale: [self.units.d, self.units.v],
            unit: self.units.parameters[0],
            step: &step,
        };
        let found = arclength::correct(&mut problem, guess, constraint, &self.settings.corrector()).ok()?;
        let tangent = found.tangent(along)?;
        Some((found.x, tangent, found.extra, found.iterations))
    }

    /// The corrector on the hyperplane through `predicted` normal to `t`.
    fn correct_along(
        &self,
        predicted: DVector<f64>,
        t: &DVector<f64>,
    ) -> Option<(DVector<f64>, DVector<f64>, Mat2, usize)> {
        self.correct(predicted.clone(), Constraint::Arclength { tangent: t, predicted: &predicted }, t)
    }

    fn point(&self, x: DVector<f64>, tangent: DVector<f64>, monodromy: Mat2) -> Result<Point> {
        let (z, p) = self.state(&x);
        let (mut row, extrema) = measure(self.family, self.parameter, &[p], z, &monodromy, self.settings.samples)?;
        row.branch = self.index;
        let half_gap = match &self.half {
            Some(half) => {
                let e = half.image(z, &[p])?;
                Some([(e[0] - z[0]) / self.units.d, (e[1] - z[1]) / self.units.v])
            }
            None => None,
        };
        Ok(Point { x, tangent, monodromy, extrema, row, half_gap })
    }

    /// The point on the branch at arc length s past `a` (between two accepted points).
    fn between(&self, a: &Point, s: f64) -> Option<Point> {
        let predicted = &a.x + &a.tangent * s;
        let (x, t, m, _) = self.correct_along(predicted, &a.tangent)?;
        self.point(x, t, m).ok()
    }

    /// The events' test functions between two accepted points: which changed.
    fn changes(&self, a: &Point, b: &Point) -> Vec<Condition> {
        let mut out = Vec::new();
        let far = |p: &Point| p.half_gap.is_none_or(|g| g[0].hypot(g[1]) > NEAR_DOUBLING);
        if far(a) && far(b) {
            if events::changed(events::fold(&a.tangent, PARAMETER), events::fold(&b.tangent, PARAMETER)) {
                out.push(Condition::Fold);
            }
            if events::changed(events::doubling::<State>(&a.monodromy), events::doubling::<State>(&b.monodromy)) {
                out.push(Condition::Doubling);
            }
        }
        for &(knot, _) in &self.knots {
            if crossings(&a.extrema, knot) != crossings(&b.extrema, knot) {
                out.push(Condition::Grazing(knot));
            }
        }
        out
    }

    /// Where the condition holds between a and b: Newton on the event's own condition from the
    /// interpolated point, checked to lie between them; else bisection along the branch on
    /// the condition's test until the bracket is below 1e-13 of arc length.
    fn locate(&self, condition: Condition, a: &Point, b: &Point) -> Option<Event> {
        let system = EventSystem { family: self.family, condition, units: self.units.clone() };
        let test = |p: &Point| -> f64 {
            match condition {
                Condition::Fold => events::fold(&p.tangent, PARAMETER),
                Condition::Doubling => events::doubling::<State>(&p.monodromy),
                Condition::Grazing(k) => {
                    if crossings(&p.extrema, k) == crossings(&a.extrema, k) {
                        -0.5
                    } else {
                        0.5
                    }
                }
            }
        };
        let (ta, tb) = (test(a), test(b));
        let fraction = if (ta - tb).abs() > 0.0 && !matches!(condition, Condition::Grazing(_)) {
            (ta / (ta - tb)).clamp(0.0, 1.0)
        } else {
            grazing_fraction(condition, a, b)
        };
        let guess = &a.x + (&b.x - &a.x) * fraction;
        let time = match condition {
            Condition::Grazing(k) => Some(nearest_extremum(a, b, k, fraction)?.time),
            _ => None,
        };
        let (z0, p0) = self.state(&guess);
        let x0 = system.join(z0, &[p0], time);
        let (lo, hi) = (a.x[PARAMETER].min(b.x[PARAMETER]), a.x[PARAMETER].max(b.x[PARAMETER]));
        let slack = 1e-9 + 0.05 * (hi - lo);
        let newton = system
            .solve(&x0, Constraint::Square, &self.settings.location())
            .ok()
            .filter(|x| x[PARAMETER] >= lo - slack && x[PARAMETER] <= hi + slack);
        let (x, time) = match newton {
            Some(x) => {
                let (z, p, t) = system.split(&x);
                let unknowns = [z[0] / self.units.d, z[1] / self.units.v, p[0] / self.units.parameters[0]];
                (DVector::from_column_slice(&unknowns), t)
            }
            None => {
                // Bisection along the branch on the test's sign.
                let (mut lo_s, mut hi_s) = (0.0, (&b.x - &a.x).norm());
                let mut best = b.clone();
                while hi_s - lo_s > 1e-13 {
                    let mid = 0.5 * (lo_s + hi_s);
                    let p = self.between(a, mid)?;
                    if test(&p) * ta > 0.0 {
                        lo_s = mid;
                    } else {
                        hi_s = mid;
                        best = p;
                    }
                }
                let time = match condition {
                    Condition::Grazing(k) => {
                        best.extrema.iter().min_by(|x, y| (x.u - k).abs().total_cmp(&(y.u - k).abs())).map(|e| e.time)
                    }
                    _ => None,
                };
                (best.x, time)
            }
        };
        let (z, p) = self.state(&x);
        let (_, m) = self.family.map(z, &[p]).ok()?;
        let (mut row, _) = measure(self.family, self.parameter, &[p], z, &m, self.settings.samples).ok()?;
        row.branch = self.index;
        let (kind, knot) = match condition {
            Condition::Fold | Condition::Doubling => {
                // A multiplier on the unit circle: the orbit is neither stable nor unstable
                // (its rounding would say one or the other).
                (row.point.stability, row.point.stable) = (None, None);
                let kind = if condition == Condition::Fold { EventKind::Fold } else { EventKind::PeriodDoubling };
                (kind, None)
            }
            Condition::Grazing(k) => {
                (self.knots.iter().find(|(v, _)| *v == k).map_or(EventKind::StageBoundary, |(_, kind)| *kind), Some(k))
            }
        };
        Some(Event { kind, parameter: p, orbit: row, knot, time })
    }

    /// The end of the branch where it leaves the range between a and b: the orbit at the
    /// range's edge, found at fixed p.
    fn edge(&self, a: &Point, b: &Point, edge: f64) -> Option<Point> {
        let target = edge / self.units.parameters[0];
        let f = ((target - a.x[PARAMETER]) / (b.x[PARAMETER] - a.x[PARAMETER])).clamp(0.0, 1.0);
        let mut guess = &a.x + (&b.x - &a.x) * f;
        guess[PARAMETER] = target;
        let constraint = Constraint::Fixed { column: PARAMETER, value: target };
        let (x, t, m, _) = self.correct(guess, constraint, &b.tangent)?;
        self.point(x, t, m).ok()
    }

    /// Follows the branch from `start` along `tangent`, sending each row; events go to
    /// `events`. Returns why it ended.
    fn follow(
        &self,
        start: Point,
        rows: &mut Vec<BranchRow>,
        events: &mut Vec<Event>,
        control: &Control,
        sink: &dyn Fn(&BranchRow),
    ) -> Result<(End, Vec<Event>)> {
        let s = self.settings;
        let mut doublings = Vec::new();
        let mut steps = Stepper::new(s);
        let mut here = start;
        sink(&here.row);
        rows.push(here.row.clone());
        let (first, first_tangent) = (here.x.clone(), here.tangent.clone());
        let began = here.row.parameter;
        let mut travelled = 0.0;
        loop {
            control.check()?;
            if rows.len() >= s.max_points {
                return Ok((End::MaxPoints { at: here.row.parameter, max_points: s.max_points }, doublings));
            }
            let next = self.correct_along(steps.predict(&here.x, &here.tangent), &here.tangent);
            let accepted = next.filter(|(_, t, _, _)| t.dot(&here.tangent).clamp(-1.0, 1.0).acos() <= s.max_turn);
            let Some((x, tangent, m, iterations)) = accepted else {
                if !steps.failed() {
                    return Ok((End::Stalled { at: here.row.parameter, step_min: s.step_min }, doublings));
                }
                continue;
            };
            let next = self.point(x, tangent, m)?;
            for condition in self.changes(&here, &next) {
                let Some(event) = self.locate(condition, &here, &next) else { continue };
                if !self.parameter.contains(event.parameter) {
                    continue;
                }
                // Neighbouring intervals can locate the same event.
                let same = |e: &Event| same_event(e, &event, self.parameter.span());
                if events.iter().any(same) {
                    continue;
                }
                if event.kind == EventKind::PeriodDoubling {
                    doublings.push(event.clone());
                }
                events.push(event);
            }
            // Leaving the range: the last row sits on its edge.
            let p_next = next.row.parameter;
            if !self.parameter.contains(p_next) {
                let lo = self.parameter.from.min(self.parameter.to);
                let edge = if p_next < lo { lo } else { self.parameter.from.max(self.parameter.to) };
                if let Some(end) = self.edge(&here, &next, edge) {
                    sink(&end.row);
                    rows.push(end.row);
                }
                let back = (edge - began).abs() <= 1e-9 * self.parameter.span();
                return Ok((if back { End::TurnedBack(edge) } else { End::Edge(edge) }, doublings));
            }
            travelled += (&next.x - &here.x).norm();
            // A branch of twice the period rejoins the one it came from at a doubling: its part
            // of the longer period vanishes there and turns round (past it lies the same orbit
            // shifted by half its period).
            if let (Some(g), Some(h), Some(half)) = (next.half_gap, here.half_gap, &self.half) {
                if g[0] * h[0] + g[1] * h[1] < 0.0 || g[0].hypot(g[1]) < 1e-9 {
                    self.rejoined.set(Some(here.row.parameter));
                    return Ok((End::Rejoined { period: half.multiple, at: here.row.parameter }, doublings));
                }
            }
            sink(&next.row);
            rows.push(next.row.clone());
            // Back where it began: a closed branch (an isola), once round.
            let home = (&next.x - &first).norm();
            if travelled > 10.0 * s.step_max && home < 0.5 * steps.h && next.tangent.dot(&first_tangent) > 0.9 {
                return Ok((End::Closed(next.row.parameter), doublings));
            }
            here = next;
            steps.accepted(iterations);
            // Near a breakpoint of fs, shorter steps: two grazings within one step are missed.
            let closest = self
                .knots
                .iter()
                .flat_map(|(k, _)| here.extrema.iter().map(move |e| (e.u - k).abs()))
                .fold(f64::INFINITY, f64::min);
            steps.h = steps.h.min((2.0 * closest / self.units.d).max(0.2 * s.step_max));
        }
    }
}

/// Two events that are one: the same kind and breakpoint at one parameter value on one orbit
/// (its amplitude tells an orbit from its copy shifted by whole periods, which is the same).
fn same_event(a: &Event, b: &Event, span: f64) -> bool {
    let (x, y) = (a.orbit.point.amplitude, b.orbit.point.amplitude);
    a.kind == b.kind
        && a.knot == b.knot
        && a.orbit.point.period == b.orbit.point.period
        && (a.parameter - b.parameter).abs() <= 1e-8 * span
        && (x - y).abs() <= 1e-6 * x.abs().max(y.abs())
}

/// The extremum of u nearest the knot at a or b (interpolated in time at `fraction`).
fn nearest_extremum(a: &Point, b: &Point, knot: f64, fraction: f64) -> Option<Extremum> {
    let near = |p: &Point| p.extrema.iter().copied().min_by(|x, y| (x.u - knot).abs().total_cmp(&(y.u - knot).abs()));
    match (near(a), near(b)) {
        (Some(x), Some(y)) if (x.time - y.time).abs() < 0.25 * a.row.point.omega.recip() * std::f64::consts::TAU => {
            Some(Extremum { time: x.time + (y.time - x.time) * fraction, ..x })
        }
        (Some(x), Some(y)) => Some(if (x.u - knot).abs() < (y.u - knot).abs() { x } else { y }),
        (x, y) => x.or(y),
    }
}

/// Where between a and b the extremum nearest the knot passes through it (linear in its value).
fn grazing_fraction(condition: Condition, a: &Point, b: &Point) -> f64 {
    let Condition::Grazing(knot) = condition else { return 0.5 };
    let near = |p: &Point| p.extrema.iter().map(|e| e.u).min_by(|x, y| (x - knot).abs().total_cmp(&(y - knot).abs()));
    match (near(a), near(b)) {
        (Some(ua), Some(ub)) if ua != ub => ((knot - ua) / (ub - ua)).clamp(0.0, 1.0),
        _ => 0.5,
    }
}

/// Where a branch is started: an orbit of P^n at a parameter value, and how the first point
/// is put on the branch.
struct Seed {
    multiple: u32,
    state: State,
    parameter: f64,
    along: Along,
}

/// How a branch's first point is found.
enum Along {
    /// Newton at fixed p, then along the parameter in this direction (an end of the range).
    Parameter(f64),
    /// Across a period doubling along the eigenvector of its multiplier -1.
    Across(DVector<f64>),
}

/// The steady state `initial` reaches at `value`: periodic, or the one-line reason.
fn steady_at(
    model: &Model,
    parameter: &ParameterRange,
    value: f64,
    initial: State,
    control: &Control,
) -> Result<(u32, State)> {
    let here = parameter.model(model, value)?;
    let steady = find_steady(
        &crate::exact::ExactFlow::new(&here)?,
        &here,
        "exact",
        &Start { state: initial, ..Start::default() },
        &SearchSettings::default(),
        control,
    )?;
    steady.period.map(|n| (n, steady.final_state)).ok_or_else(|| {
        Error::Input(format!(
            "the initial state ({}, {}) reaches no periodic orbit at {} = {value}: it settles on motion with no period{}; start elsewhere (--initial) or at another {}",
            initial[0],
            initial[1],
            parameter.key,
            steady.lyapunov_exponent.map_or(String::new(), |l| format!(" (Lyapunov exponent {})", crate::error::number(l))),
            parameter.key
        ))
    })
}

/// The branch of `parameter` through the steady state `initial` reaches at its start. Where
/// that branch turns back to the start, the branch through the steady state reached at the
/// far end is followed too (back toward the start), so the range is covered where the
/// initial state's orbits reach it.
pub fn branch(
    model: &Model,
    parameter: &ParameterRange,
    initial: State,
    settings: &ContinuationSettings,
    control: &Control,
    sink: &dyn Fn(&BranchRow),
) -> Result<Branch> {
    settings.validate()?;
    // The model's own value of the continued parameter sets the scales the steps are measured
    // in: it starts at FROM, so the branch is the same whatever that value was.
    let mut model = model.clone();
    model.set(&parameter.key, parameter.from)?;
    let model = &model;
    crate::exact::ExactFlow::new(model)?;
    let (n, z) = steady_at(model, parameter, parameter.from, initial, control)?;
    let mut rows: Vec<BranchRow> = Vec::new();
    let mut events = Vec::new();
    let mut ends = Vec::new();
    let direction = (parameter.to - parameter.from).signum();
    let mut todo = vec![Seed { multiple: n, state: z, parameter: parameter.from, along: Along::Parameter(direction) }];
    let mut followed = 0;
    let mut seeded: Vec<Event> = Vec::new();
    while let Some(seed) = todo.pop() {
        if followed >= MAX_BRANCHES {
            ends.push(format!("stopped after {MAX_BRANCHES} branches"));
            break;
        }
        let (multiple, p) = (seed.multiple, seed.parameter);
        let family = Family::new(model, &[&parameter.key], multiple);
        let units = Units::of(&family, &[parameter.span()]);
        let half = matches!(seed.along, Along::Across(_)).then(|| Family::new(model, &[&parameter.key], multiple / 2));
        let follower = Follower {
            family: &family,
            parameter,
            settings,
            units,
            knots: knots(model),
            index: followed,
            half,
            rejoined: std::cell::Cell::new(None),
        };
        let x = DVector::from_column_slice(&[
            seed.state[0] / follower.units.d,
            seed.state[1] / follower.units.v,
            p / follower.units.parameters[0],
        ]);
        let start = match seed.along {
            Along::Parameter(sign) => follower.correct(
                x.clone(),
                Constraint::Fixed { column: PARAMETER, value: x[PARAMETER] },
                &DVector::from_column_slice(&[0.0, 0.0, sign]),
            ),
            // Off the doubling along its eigenvector, nearer where a small bubble needs it.
            Along::Across(ref t) => [1.0, 0.25, 0.0625, 0.015625].into_iter().find_map(|f| {
                let predicted = &x + t * (f * settings.step);
                let found = follower.correct_along(predicted, t)?;
                let (zs, ps) = follower.state(&found.0);
                let half = Family::new(model, &[&parameter.key], multiple / 2);
                let gap = half.image(zs, &[ps]).map(|e| half.scales.distance(e, zs)).unwrap_or(0.0);
                (gap >= 1e-6).then_some(found)
            }),
        };
        let Some((x_start, mut tangent, m, _)) = start else {
            ends.push(format!("could not start the period-{multiple} branch at {} = {p}", parameter.key));
            continue;
        };
        // Across a doubling the branch leads away from the orbit it came from.
        if matches!(seed.along, Along::Across(_)) && tangent.dot(&(&x_start - &x)) < 0.0 {
            tangent = -tangent;
        }
        let x = x_start;
        if let Some(half) = &follower.half {
            // The doubled orbit must not be the period-n one it came from.
            let (zs, ps) = follower.state(&x);
            let gap = half.image(zs, &[ps]).map(|e| half.scales.distance(e, zs)).unwrap_or(0.0);
            if gap < 1e-6 {
                ends.push(format!("no orbit of period {multiple} next to the doubling at {} = {p}", parameter.key));
                continue;
            }
        }
        let first = follower.point(x.clone(), tangent, m)?;
        // A start on a branch already followed adds nothing.
        let (zs, ps) = follower.state(&x);
        let known = rows.iter().any(|r| {
            r.point.period == Some(multiple)
                && (r.parameter - ps).abs() <= 1e-9 * parameter.span()
                && follower.family.scales.distance(r.point.state, zs) <= 1e-6
        });
        if known {
            ends.push(format!("the orbit at {} = {p} lies on the branch already followed", parameter.key));
            continue;
        }
        let (why, doublings) = follower.follow(first, &mut rows, &mut events, control, sink)?;
        let turned_back = matches!(why, End::TurnedBack(_));
        // The doubling it rejoined at leads onto this same branch: not followed again.
        if let Some(at) = follower.rejoined.get() {
            let near = |q: f64| (q - at).abs() <= 1e-3 * parameter.span();
            todo.retain(|t| !(t.multiple == multiple && matches!(t.along, Along::Across(_)) && near(t.parameter)));
        }
        ends.push(format!("period-{multiple} branch: {}", why.words(&parameter.key)));
        followed += 1;
        if settings.follow_doubling && multiple <= MAX_DOUBLED_FROM {
            for pd in doublings {
                // Each doubling once, whichever copy of the orbit it was found on.
                if seeded.iter().any(|e| same_event(e, &pd, parameter.span())) {
                    continue;
                }
                seeded.push(pd.clone());
                let m = follower.family.map(pd.orbit.point.state, &[pd.parameter])?.1;
                if let Some(v) = eigenvector(&m, -1.0) {
                    let (d, w) = (follower.units.d, follower.units.v);
                    let t = DVector::from_column_slice(&[v[0] / d, v[1] / w, 0.0]).normalize();
                    todo.push(Seed {
                        multiple: 2 * multiple,
                        state: pd.orbit.point.state,
                        parameter: pd.parameter,
                        along: Along::Across(t),
                    });
                }
            }
        }
        // The first branch went back to the start: the far end's own orbit, followed back.
        if followed == 1 && turned_back {
            match steady_at(model, parameter, parameter.to, initial, control) {
                Ok((n, z)) => todo.push(Seed {
                    multiple: n,
                    state: z,
                    parameter: parameter.to,
                    along: Along::Parameter(-direction),
                }),
                Err(e) => ends.push(format!("nothing followed from the range's end: {e}")),
            }
        }
    }
    events.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
    Ok(Branch { key: parameter.key.clone(), rows, events, ends })
}

/// Branches followed at most (the first, the far end's, and those of twice the period).
const MAX_BRANCHES: usize = 16;

/// Doublings are followed from branches of this period at most, so the longest branch followed
/// has twice it (period 8): a cascade toward chaos would go on for ever, its periods doubling.
const MAX_DOUBLED_FROM: u32 = 4;

/// The eigenvector of M for the real eigenvalue nearest `target`.
fn eigenvector(m: &Mat2, target: f64) -> Option<[f64; 2]> {
    let e = eigenvalues(m);
    let lambda = e
        .iter()
        .filter(|z| z[1] == 0.0)
        .map(|z| z[0])
        .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()))?;
    // (M - lambda I) v = 0: v from the row with the larger entries.
    let rows = [[m[0][0] - lambda, m[0][1]], [m[1][0], m[1][1] - lambda]];
    let r = if rows[0][0].hypot(rows[0][1]) >= rows[1][0].hypot(rows[1][1]) { rows[0] } else { rows[1] };
    let v = [-r[1], r[0]];
    let norm = v[0].hypot(v[1]);
    (norm > 0.0).then(|| [v[0] / norm, v[1] / norm])
}
