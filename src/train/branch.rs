//! `branch` on a gear train: pseudo-arclength continuation of a fixed point of the exact period
//! map P^n(z; p) of the 2n-dimensional state in one scalar of the preset (w, or any key the
//! preset sets), on the one continuation core ([`crate::arclength`]). Along it every fold,
//! period doubling, Neimark-Sacker point (a complex pair of multipliers crossing the unit
//! circle) and grazing of each clearance's wall is located on its own condition by bisection
//! along the branch.

use super::file::TrainPreset;
use super::steady::{measure, steady, ClearanceMeasures, TrainSolver, TrainSystem};
use super::{Contact, Train};
use crate::arclength::{self, events, Constraint, ContinuationSettings, End, FixedPoints, Stepper};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::solution::{Stability, Verdict};
use crate::space::Space;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// A point of a train's branch.
#[derive(Debug, Clone, Serialize)]
pub struct TrainBranchRow {
    /// The continued parameter's value.
    pub parameter: f64,
    /// Which branch the row is on: 0 the one followed from the start, then each branch of
    /// twice the period followed from a doubling (`follow_doubling`), in order.
    pub branch: usize,
    /// The orbit's period in excitation periods.
    pub period: u32,
    /// Its stability from the multipliers.
    pub stability: Stability,
    /// The 2n Floquet multipliers (re, im).
    pub floquet_multipliers: Vec<[f64; 2]>,
    /// Each clearance's measures over the orbit.
    pub clearances: Vec<ClearanceMeasures>,
    /// The orbit's state (q, q') at t = 0.
    pub state: Vec<f64>,
}

/// What happens at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrainEventKind {
    /// The branch turns back in the parameter (a multiplier at +1).
    Fold,
    /// A multiplier crosses -1.
    PeriodDoubling,
    /// A complex pair of multipliers crosses the unit circle.
    NeimarkSacker,
    /// The orbit's largest u_j touches the drive-side wall b+_j.
    GrazingDrive,
    /// The orbit's smallest u_j touches the back-side wall -b-_j.
    GrazingBack,
}

impl TrainEventKind {
    /// The word in the output: `fold`, `period_doubling`, `neimark_sacker`, `grazing_drive`,
    /// `grazing_back`.
    pub fn as_str(self) -> &'static str {
        match self {
            TrainEventKind::Fold => "fold",
            TrainEventKind::PeriodDoubling => "period_doubling",
            TrainEventKind::NeimarkSacker => "neimark_sacker",
            TrainEventKind::GrazingDrive => "grazing_drive",
            TrainEventKind::GrazingBack => "grazing_back",
        }
    }

    /// Every kind, in the order the messages list them.
    pub const ALL: [TrainEventKind; 5] = [
        TrainEventKind::Fold,
        TrainEventKind::PeriodDoubling,
        TrainEventKind::NeimarkSacker,
        TrainEventKind::GrazingDrive,
        TrainEventKind::GrazingBack,
    ];

    /// An event as `boundary` takes it: its word, with a grazing's clearance (1-based) after a
    /// colon (`grazing_drive:2`).
    pub fn parse(text: &str) -> crate::error::Result<(TrainEventKind, Option<usize>)> {
        use crate::error::Error;
        let (name, clearance) = match text.split_once(':') {
            Some((n, j)) => {
                let j = j
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| Error::Input(format!("event `{text}`: the clearance after `:` is a number")))?;
                (n.trim(), Some(j))
            }
            None => (text.trim(), None),
        };
        let Some(kind) = TrainEventKind::ALL.into_iter().find(|k| k.as_str() == name) else {
            let words: Vec<&str> = TrainEventKind::ALL.iter().map(|k| k.as_str()).collect();
            return Err(Error::Input(format!(
                "event `{text}`: a train's events are {} (a grazing's clearance as `grazing_drive:2`)",
                words.join(", ")
            )));
        };
        Ok((kind, clearance))
    }
}

/// An event located on the branch.
#[derive(Debug, Clone, Serialize)]
pub struct TrainEvent {
    /// What happens there.
    pub kind: TrainEventKind,
    /// The clearance a grazing is of (from 1); none for the others.
    pub clearance: Option<usize>,
    /// The continued parameter's value there.
    pub parameter: f64,
    /// The test function's value there (zero at the event), relative to its scale.
    pub residual: f64,
    /// The orbit there: its multipliers and measures.
    pub row: TrainBranchRow,
}

/// A train's branch: its rows in arc-length order, its events and why it ended; with
/// `follow_doubling`, the branches of twice the period from its doublings after it.
#[derive(Debug, Clone, Serialize)]
pub struct TrainBranch {
    /// The continued key.
    pub key: String,
    /// The rows, branch by branch, each in arc-length order.
    pub rows: Vec<TrainBranchRow>,
    /// The events located, branch by branch, in the order each met them.
    pub events: Vec<TrainEvent>,
    /// Where and why each branch ended, in words: the first branch's first.
    pub ends: Vec<String>,
}

/// The family of trains along the parameter.
struct Family<'a> {
    preset: &'a TrainPreset,
    key: &'a str,
    /// The orbit's period in excitation periods.
    multiple: u32,
}

impl Family<'_> {
    fn train(&self, p: f64) -> Result<Train> {
        let mut preset = self.preset.clone();
        preset.set(self.key, p)?;
        Ok(preset.train)
    }

    /// P^n(z; p) with its monodromy.
    fn map(&self, z: &DVector<f64>, p: f64) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let train = self.train(p)?;
        let system = TrainSystem::new(&train)?;
        system.flow.transition(0.0, z.clone(), train.period() * self.multiple as f64)
    }

    fn image(&self, z: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
        let train = self.train(p)?;
        let system = TrainSystem::new(&train)?;
        Ok(system.flow.run(0.0, z.clone(), train.period() * self.multiple as f64, &[], false)?.end)
    }
}

/// One accepted point with what the events' tests need.
#[derive(Debug, Clone)]
struct Point {
    x: DVector<f64>,
    tangent: DVector<f64>,
    monodromy: DMatrix<f64>,
    row: TrainBranchRow,
}

/// A corrected point: x, its tangent, its monodromy and the Newton steps it took.
type Solved = (DVector<f64>, DVector<f64>, DMatrix<f64>, usize);

/// The continuation of one family over [from, to] of its key.
struct Follower<'a> {
    family: Family<'a>,
    settings: &'a ContinuationSettings,
    units: DVector<f64>,
    /// The width of the range: the parameter's unit.
    unit: f64,
    from: f64,
    to: f64,
    /// The index its rows carry.
    branch: usize,
}

impl Follower<'_> {
    fn dimension(&self) -> usize {
        self.units.len()
    }

    fn split(&self, x: &DVector<f64>) -> (DVector<f64>, f64) {
        let n = self.dimension();
        (x.rows(0, n).component_mul(&self.units), x[n] * self.unit)
    }

    /// The corrector onto the branch from `guess`: the point, its tangent along `along`, its
    /// monodromy and the Newton steps taken.
    fn correct(&self, guess: DVector<f64>, constraint: Constraint, along: &DVector<f64>) -> Option<Solved> {
        let map = |z: &DVector<f64>, p: f64| self.family.map(z, p);
        let image = |z: &DVector<f64>, p: f64| self.family.image(z, p);
        // A one-sided difference toward the range's inside (where the preset takes it).
        let step = |p: f64| -> Result<f64> {
            let h = 1e-7 * self.unit.max(p.abs());
            let inward = if self.to >= self.from { h } else { -h };
            Ok(if self.family.train(p + inward).is_ok() { inward } else { -inward })
        };
        let mut problem =
            FixedPoints { map: &map, image: &image, scale: self.units.clone(), unit: self.unit, step: &step };
        let found = arclength::correct(&mut problem, guess, constraint, &self.settings.corrector()).ok()?;
        let tangent = found.tangent(along)?;
        Some((found.x, tangent, found.extra, found.iterations))
    }

    fn correct_along(&self, predicted: DVector<f64>, t: &DVector<f64>) -> Option<Solved> {
        self.correct(predicted.clone(), Constraint::Arclength { tangent: t, predicted: &predicted }, t)
    }

    fn point(&self, x: DVector<f64>, tangent: DVector<f64>, monodromy: DMatrix<f64>) -> Result<Point> {
        let (z, p) = self.split(&x);
        let train = self.family.train(p)?;
        let system = TrainSystem::new(&train)?;
        let measured = measure(&system, &z, self.family.multiple)?;
        let radius = DVector::<f64>::spectral_radius(&monodromy);
        let row = TrainBranchRow {
            parameter: p,
            branch: self.branch,
            period: self.family.multiple,
            stability: Stability::of(radius, train.undamped()),
            floquet_multipliers: DVector::<f64>::eigenvalues(&monodromy),
            clearances: measured.clearances,
            state: z.iter().copied().collect(),
        };
        Ok(Point { x, tangent, monodromy, row })
    }

    /// The point at arc length s past `a` (between two accepted points).
    fn between(&self, a: &Point, s: f64) -> Option<Point> {
        let (x, t, m, _) = self.correct_along(&a.x + &a.tangent * s, &a.tangent)?;
        self.point(x, t, m).ok()
    }

    /// The events' test functions at a point, each with its kind and clearance: fold, period
    /// doubling, Neimark-Sacker, then each clearance's walls (u_max - b+, -b- - u_min, in the
    /// clearance's own units).
    fn tests(&self, p: &Point) -> Vec<(TrainEventKind, Option<usize>, f64)> {
        let n = self.dimension();
        let mut out = vec![
            (TrainEventKind::Fold, None, events::fold(&p.tangent, n)),
            (TrainEventKind::PeriodDoubling, None, events::doubling::<DVector<f64>>(&p.monodromy)),
            (TrainEventKind::NeimarkSacker, None, events::neimark_sacker::<DVector<f64>>(&p.monodromy)),
        ];
        let train = &self.family.preset.train;
        let unit = self.units.rows(0, n / 2).amax();
        for (j, (c, m)) in train.clearances.iter().zip(&p.row.clearances).enumerate() {
            if let Contact::At(b) = c.drive {
                out.push((TrainEventKind::GrazingDrive, Some(j + 1), (m.max - b) / unit));
            }
            if let Contact::At(b) = c.back {
                out.push((TrainEventKind::GrazingBack, Some(j + 1), (-b - m.min) / unit));
            }
        }
        out
    }

    /// The event of test `which` between accepted points a and b, by bisection in arc length.
    fn locate(&self, which: usize, a: &Point, b: &Point) -> Option<TrainEvent> {
        let value = |p: &Point| self.tests(p).get(which).map(|t| t.2);
        let (kind, clearance, _) = self.tests(a).get(which).copied()?;
        let (mut lo, mut hi) = (0.0, (&b.x - &a.x).dot(&a.tangent));
        let (mut f_lo, mut best) = (value(a)?, b.clone());
        for _ in 0..self.settings.locate_iterations {
            if (hi - lo).abs() <= self.settings.locate_width {
                break;
            }
            let mid = 0.5 * (lo + hi);
            let here = self.between(a, mid)?;
            let f = value(&here)?;
            if events::changed(f_lo, f) {
                hi = mid;
            } else {
                (lo, f_lo) = (mid, f);
            }
            best = here;
        }
        // A neutral saddle changes the Neimark-Sacker test too: only a complex pair counts.
        if kind == TrainEventKind::NeimarkSacker && !events::is_neimark_sacker::<DVector<f64>>(&best.monodromy) {
            return None;
        }
        let residual = value(&best)?;
        Some(TrainEvent { kind, clearance, parameter: best.row.parameter, residual, row: best.row })
    }

    /// For each proper divisor p of the orbit's period, P^p(z) - z in the train's units
    /// relative to 1 + |z|.
    fn gaps_after(&self, point: &Point) -> Result<Vec<(u32, DVector<f64>)>> {
        let n = self.family.multiple;
        if n == 1 {
            return Ok(Vec::new());
        }
        let (z, p) = self.split(&point.x);
        let train = self.family.train(p)?;
        let system = TrainSystem::new(&train)?;
        let size = 1.0 + z.component_div(&self.units).amax();
        (1..n)
            .filter(|d| n.is_multiple_of(*d))
            .map(|d| {
                let end = system.flow.run(0.0, z.clone(), train.period() * d as f64, &[], false)?.end;
                Ok((d, (&end - &z).component_div(&self.units) / size))
            })
            .collect()
    }

    fn inside(&self, p: f64) -> bool {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        p >= lo && p <= hi
    }

    fn follow(
        &self,
        start: Point,
        control: &Control,
        sink: &dyn Fn(&TrainBranchRow),
    ) -> Result<(Vec<TrainBranchRow>, Vec<TrainEvent>, End)> {
        let s = self.settings;
        let (mut rows, mut found) = (vec![start.row.clone()], Vec::new());
        sink(&start.row);
        let mut steps = Stepper::new(s);
        let mut closures = self.gaps_after(&start)?;
        let mut here = start;
        let n = self.dimension();
        loop {
            control.check()?;
            if rows.len() >= s.max_points {
                return Ok((rows, found, End::MaxPoints { at: here.row.parameter, max_points: s.max_points }));
            }
            let next = self.correct_along(steps.predict(&here.x, &here.tangent), &here.tangent);
            let turned = |t: &DVector<f64>| t.dot(&here.tangent).clamp(-1.0, 1.0).acos() <= s.max_turn;
            let Some((x, tangent, m, iterations)) = next.filter(|(_, t, _, _)| turned(t)) else {
                if !steps.failed() {
                    return Ok((rows, found, End::Stalled { at: here.row.parameter, step_min: s.step_min }));
                }
                continue;
            };
            let next = self.point(x, tangent, m)?;
            let (before, after) = (self.tests(&here), self.tests(&next));
            for (which, (a, b)) in before.iter().zip(&after).enumerate() {
                if events::changed(a.2, b.2) {
                    if let Some(event) = self.locate(which, &here, &next).filter(|e| self.inside(e.parameter)) {
                        found.push(event);
                    }
                }
            }
            let p = next.row.parameter;
            if !self.inside(p) {
                // The last row on the edge it left by.
                let edge = if (p - self.to).abs() < (p - self.from).abs() { self.to } else { self.from };
                let guess = &here.x + (&next.x - &here.x) * ((edge - here.row.parameter) / (p - here.row.parameter));
                let fixed = Constraint::Fixed { column: n, value: edge / self.unit };
                if let Some((x, t, m, _)) = self.correct(guess, fixed, &here.tangent) {
                    let end = self.point(x, t, m)?;
                    sink(&end.row);
                    rows.push(end.row);
                }
                let end = if edge == self.from { End::TurnedBack(edge) } else { End::Edge(edge) };
                return Ok((rows, found, end));
            }
            sink(&next.row);
            rows.push(next.row.clone());
            // An orbit of n periods that passes one whose state repeats after p < n: the branch
            // has met the period-p orbit it was born from by period doubling; past it, it
            // would run the same orbit again shifted by p periods (every event twice).
            let gaps = self.gaps_after(&next)?;
            if let Some(p) = rejoins(&closures, &gaps) {
                return Ok((rows, found, End::Rejoined { period: p, at: next.row.parameter }));
            }
            closures = gaps;
            here = next;
            steps.accepted(iterations);
        }
    }
}

/// The divisor p whose P^p(z) - z turned round between two points of a branch (it passed
/// through zero: the orbit of p periods lies between them), if any.
fn rejoins(before: &[(u32, DVector<f64>)], after: &[(u32, DVector<f64>)]) -> Option<u32> {
    before
        .iter()
        .zip(after)
        .find(|((_, a), (_, b))| a.dot(b) < 0.0 && a.norm().min(b.norm()) < 0.1)
        .map(|((p, _), _)| *p)
}

/// The branch of `preset`'s periodic orbit in `key` over [from, to], from the steady state
/// that `start` (rest where None) reaches at `key = from`; `sink` gets each row as it is
/// found. Refused where there is no periodic orbit at the start.
pub fn branch(
    preset: &TrainPreset,
    key: &str,
    range: (f64, f64),
    start: Option<&DVector<f64>>,
    settings: &ContinuationSettings,
    control: &Control,
    sink: &dyn Fn(&TrainBranchRow),
) -> Result<TrainBranch> {
    branch_searched(preset, key, range, start, &TrainSolver::default(), settings, control, sink)
}

/// [`branch`], its first orbit looked for by `solver` (a boundary's seeds give up sooner).
#[allow(clippy::too_many_arguments)]
pub(crate) fn branch_searched(
    preset: &TrainPreset,
    key: &str,
    (from, to): (f64, f64),
    start: Option<&DVector<f64>>,
    solver: &TrainSolver,
    settings: &ContinuationSettings,
    control: &Control,
    sink: &dyn Fn(&TrainBranchRow),
) -> Result<TrainBranch> {
    let first = start_of(preset, key, (from, to), settings)?;
    let found = steady(&first.train, start, false, solver, control)?;
    let Some(multiple) = found.period.filter(|_| found.verdict == Verdict::Orbit) else {
        return Err(Error::Input(format!(
            "{key} = {from}: no periodic orbit to continue from the start (the motion is {})",
            found.verdict.as_str()
        )));
    };
    let z = DVector::from_column_slice(&found.final_state);
    branch_from_orbit(preset, key, (from, to), (&z, multiple), settings, control, sink)
}

/// The preset at key = from, where the range and the settings mean something.
fn start_of(
    preset: &TrainPreset,
    key: &str,
    (from, to): (f64, f64),
    settings: &ContinuationSettings,
) -> Result<TrainPreset> {
    settings.validate()?;
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(Error::Input(format!("--param {key}={from}:{to}: two different finite ends")));
    }
    let mut first = preset.clone();
    first.set(key, from)?;
    Ok(first)
}

/// The branch of the orbit of `multiple` periods through (or next to) state z at key = from,
/// an orbit known already (a row of another branch: it need not be stable).
pub(crate) fn branch_from_orbit(
    preset: &TrainPreset,
    key: &str,
    (from, to): (f64, f64),
    (z, multiple): (&DVector<f64>, u32),
    settings: &ContinuationSettings,
    control: &Control,
    sink: &dyn Fn(&TrainBranchRow),
) -> Result<TrainBranch> {
    let first = start_of(preset, key, (from, to), settings)?;
    let units = first.train.units();
    let follower = |multiple: u32, branch: usize| Follower {
        family: Family { preset: &first, key, multiple },
        settings,
        units: units.clone(),
        unit: (to - from).abs(),
        from,
        to,
        branch,
    };
    let main = follower(multiple, 0);
    let n = units.len();
    let x = z.component_div(&units).insert_row(n, from / main.unit);
    let mut along = DVector::zeros(n + 1);
    along[n] = (to - from).signum();
    let (x, tangent, m, _) = main
        .correct(x, Constraint::Fixed { column: n, value: from / main.unit }, &along)
        .ok_or_else(|| Error::Solver(format!("the orbit at {key} = {from} could not be corrected onto the branch")))?;
    let start = main.point(x, tangent, m)?;
    let (mut rows, mut events, end) = main.follow(start, control, sink)?;
    let mut ends = vec![end.words(key)];
    if settings.follow_doubling {
        let mut found = Found { rows: &mut rows, events: &mut events, ends: &mut ends };
        follow_doublings(&follower, &mut found, control, sink)?;
    }
    Ok(TrainBranch { key: key.to_string(), rows, events, ends })
}

/// Branches followed at most, the first among them (as for a gear pair).
const MAX_BRANCHES: usize = 16;

/// Doublings are followed from branches of this period at most, so the longest branch followed
/// has twice it: a cascade toward chaos would go on for ever, its periods doubling.
const MAX_DOUBLED_FROM: u32 = 4;

/// What the branches followed so far found.
struct Found<'a> {
    rows: &'a mut Vec<TrainBranchRow>,
    events: &'a mut Vec<TrainEvent>,
    ends: &'a mut Vec<String>,
}

/// From each period doubling found (on a branch of period m up to [`MAX_DOUBLED_FROM`]), the
/// branch of period 2m: started off the doubling along the eigenvector of its multiplier -1,
/// led away from the period-m orbit, followed as any branch. A doubling that a branch of 2m
/// rejoined its base at leads onto that same branch: it starts nothing more.
fn follow_doublings<'a>(
    follower: &dyn Fn(u32, usize) -> Follower<'a>,
    found: &mut Found,
    control: &Control,
    sink: &dyn Fn(&TrainBranchRow),
) -> Result<()> {
    let doubling = |e: &&TrainEvent| e.kind == TrainEventKind::PeriodDoubling && e.row.period <= MAX_DOUBLED_FROM;
    let mut todo: std::collections::VecDeque<TrainEvent> = found.events.iter().filter(doubling).cloned().collect();
    // (period, parameter range) of the doublings seeded or rejoined.
    let mut done: Vec<(u32, f64, f64)> = Vec::new();
    let mut followed = 1;
    while let Some(pd) = todo.pop_front() {
        let (m, p) = (pd.row.period, pd.parameter);
        let base = follower(m, 0);
        let key = base.family.key;
        let margin = 1e-6 * base.unit;
        if done.iter().any(|&(dm, lo, hi)| dm == m && p >= lo - margin && p <= hi + margin) {
            continue;
        }
        done.push((m, p, p));
        if followed >= MAX_BRANCHES {
            found.ends.push(format!("the doubling at {key} = {p} starts no branch: {MAX_BRANCHES} followed already"));
            continue;
        }
        let doubled = follower(2 * m, followed);
        let (units, unit, n) = (&base.units, base.unit, base.dimension());
        let z = DVector::from_column_slice(&pd.row.state);
        let x0 = z.component_div(units).insert_row(n, p / unit);
        let monodromy = base.family.map(&z, p)?.1;
        let Some(v) = eigenvector(&monodromy, -1.0) else {
            found.ends.push(format!("the doubling at {key} = {p} has no real multiplier near -1: no branch started"));
            continue;
        };
        let t = v.component_div(units).insert_row(n, 0.0).normalize();
        // Off the doubling along its eigenvector, nearer where a small bubble needs it; the
        // orbit found must not be the period-m one it came from.
        let start = [1.0, 0.25, 0.0625, 0.015625].into_iter().find_map(|f| {
            let solved = doubled.correct_along(&x0 + &t * (f * base.settings.step), &t)?;
            let (zs, ps) = doubled.split(&solved.0);
            let after = base.family.image(&zs, ps).ok()?;
            let gap = (&after - &zs).component_div(units).amax() / (1.0 + zs.component_div(units).amax());
            (gap >= 1e-6).then_some(solved)
        });
        let Some((x, mut tangent, m2, _)) = start else {
            found.ends.push(format!("could not start the period-{} branch at the doubling at {key} = {p}", 2 * m));
            continue;
        };
        // Across a doubling the branch leads away from the orbit it came from.
        if tangent.dot(&(&x - &x0)) < 0.0 {
            tangent = -tangent;
        }
        let first = doubled.point(x, tangent, m2)?;
        let (rows, mut events, end) = doubled.follow(first, control, sink)?;
        // Where a branch of 2m meets its base at a doubling, its parameter turns there (the tip
        // of the pitchfork): that turn is the doubling, not a fold.
        let at_base: Vec<f64> = found
            .events
            .iter()
            .filter(|e| e.kind == TrainEventKind::PeriodDoubling && e.row.period == m)
            .map(|e| e.parameter)
            .collect();
        events.retain(|e| {
            e.kind != TrainEventKind::Fold || at_base.iter().all(|q| (e.parameter - q).abs() > 1e-6 * unit)
        });
        // Rejoined its base about its last two rows (the rejoining is seen a step past it): the
        // doubling there is this same branch's.
        if let (End::Rejoined { .. }, [.., a, b]) = (&end, rows.as_slice()) {
            let reach = (a.parameter - b.parameter).abs().max(1e-3 * unit);
            done.push((m, a.parameter.min(b.parameter) - reach, a.parameter.max(b.parameter) + reach));
        }
        todo.extend(events.iter().filter(doubling).cloned());
        found.ends.push(format!("period-{} branch from the doubling at {key} = {p}: {}", 2 * m, end.words(key)));
        found.rows.extend(rows);
        found.events.extend(events);
        followed += 1;
    }
    Ok(())
}

/// The real eigenvector of `m` for its real eigenvalue nearest `target`, unit length.
fn eigenvector(m: &DMatrix<f64>, target: f64) -> Option<DVector<f64>> {
    let lambda = DVector::<f64>::eigenvalues(m)
        .into_iter()
        .filter(|[re, im]| im.abs() <= 1e-9 * re.abs().max(1.0))
        .map(|[re, _]| re)
        .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()))?;
    let shifted = m - DMatrix::identity(m.nrows(), m.ncols()) * lambda;
    let svd = shifted.svd(false, true);
    let v_t = svd.v_t?;
    let smallest = svd.singular_values.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?.0;
    let v = v_t.row(smallest).transpose();
    let norm = v.norm();
    (norm > 0.0 && norm.is_finite()).then(|| v / norm)
}
