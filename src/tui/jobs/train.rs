//! The work of a train's view: its steady state with the motion on it, its frequency
//! response, every method side by side, its Poincare section and bifurcation diagram. The
//! same library calls as `backlash steady`, `sweep`, `compare`, `poincare` and
//! `bifurcation` on a train preset.

use super::{Payload, TIME_SAMPLES};
use backlash::map::MapRow;
use backlash::preset::SweepRange;
use backlash::response::{Directions, SweepRequest};
use backlash::train::attractors::TrainAttractors;
use backlash::train::balance::motion;
use backlash::train::branch::{branch, TrainBranch, TrainBranchRow};
use backlash::train::file::TrainPreset;
use backlash::train::map::{TrainMap, TrainMapSpec};
use backlash::train::section::{bifurcation_streamed, poincare, TrainColumn};
use backlash::train::steady::{
    steady, sweep_streamed, SweepRow, TrainMethod, TrainRun, TrainSolver, TrainState, TrainSteady,
};
use backlash::train::thresholds::TrainThresholds;
use backlash::train::Train;
use backlash::Control;
use nalgebra::DVector;

/// Excitation periods of the motion shown where it has no period.
pub const APERIODIC_PERIODS: usize = 12;
/// At least this many excitation periods of an orbit are shown (whole orbits).
pub const ORBIT_PERIODS: usize = 3;

/// What a train's point result depends on: the train (its w included), the method and the
/// start (q, q') at t = 0 (rest where None, as `steady` without `--initial`).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainPointKey {
    pub train: Train,
    pub solver: TrainSolver,
    pub start: Option<Vec<f64>>,
}

/// What a train's frequency response depends on: the train at w = 1, the sweep range and the
/// method.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainCurveKey {
    pub train: Train,
    pub sweep: SweepRange,
    pub solver: TrainSolver,
}

impl TrainCurveKey {
    pub fn new(train: &Train, sweep: SweepRange, solver: &TrainSolver) -> TrainCurveKey {
        TrainCurveKey { train: Train { omega: 1.0, ..train.clone() }, sweep, solver: solver.clone() }
    }
}

/// A train's steady state and the motion on it: whole orbits from its state at t = 0, or
/// the measured window where it has no period.
#[derive(Debug, Clone)]
pub struct TrainMain {
    pub steady: TrainSteady,
    pub times: Vec<f64>,
    /// (q, q') at each time.
    pub states: Vec<DVector<f64>>,
    /// Excitation periods shown.
    pub periods: usize,
}

/// Periods of the motion shown: whole orbits, at least [`ORBIT_PERIODS`].
pub fn shown_periods(period: Option<u32>) -> usize {
    match period {
        Some(p) => {
            let p = p.max(1) as usize;
            p * ORBIT_PERIODS.div_ceil(p)
        }
        None => APERIODIC_PERIODS,
    }
}

/// The steady state of the key's train by its method and the motion on it: the method's own
/// (harmonic balance's series; the flow's run from the state otherwise).
pub fn main_result(key: &TrainPointKey, control: &Control) -> backlash::Result<TrainMain> {
    let start = key.start.as_deref().map(TrainState::from_column_slice);
    let steady = steady(&key.train, start.as_ref(), false, &key.solver, control)?;
    let periods = shown_periods(steady.period);
    let n = periods * TIME_SAMPLES;
    let span = periods as f64 * key.train.period();
    let times: Vec<f64> = (0..=n).map(|i| span * i as f64 / n as f64).collect();
    let states = match (&key.solver.method, &steady.warm_start) {
        (TrainMethod::HarmonicBalance(config), Some(x)) => motion(&key.train, config.nu, x, &times),
        (method, _) => {
            let start = DVector::from_column_slice(&steady.final_state);
            TrainRun::new(&key.train, start, *method)?.advance(&times, control)?
        }
    };
    Ok(TrainMain { steady, times, states, periods })
}

/// The key's sweep, both ways, its progress on `control`, each row handed to `row` as it
/// comes.
pub fn response(
    key: &TrainCurveKey,
    control: &Control,
    row: &(dyn Fn(&SweepRow) + Sync),
) -> backlash::Result<Vec<SweepRow>> {
    let request =
        SweepRequest { from: key.sweep.from, to: key.sweep.to, points: key.sweep.points, directions: Directions::Both };
    sweep_streamed(&key.train, &request, &key.solver, control, row)
}

/// The payload of a train's point result.
pub fn point_payload(key: &TrainPointKey, found: Result<TrainMain, String>) -> Payload {
    Payload::TrainMain(key.clone(), Box::new(found))
}

/// The payload of a train's frequency response.
pub fn curve_payload(key: &TrainCurveKey, found: Result<Vec<SweepRow>, String>) -> Payload {
    Payload::TrainSweep(key.clone(), Box::new(found))
}

/// What a train's exact branch in w depends on: the preset (at w = 1: the branch does not
/// depend on w) and the sweep range it spans.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainBranchKey {
    pub preset: TrainPreset,
}

impl TrainBranchKey {
    pub fn new(preset: &TrainPreset) -> TrainBranchKey {
        let mut preset = preset.clone();
        preset.train.omega = 1.0;
        TrainBranchKey { preset }
    }
}

/// The key's exact branch in w over its sweep range, from the orbit rest reaches at its start;
/// each row handed to `row` as it is found.
pub fn exact_branch(
    key: &TrainBranchKey,
    control: &Control,
    row: &dyn Fn(&TrainBranchRow),
) -> backlash::Result<TrainBranch> {
    let range = (key.preset.sweep.from, key.preset.sweep.to);
    branch(&key.preset, "omega", range, None, &backlash::arclength::ContinuationSettings::default(), control, row)
}

/// What a train's compare table depends on: the train (its w included). Every method starts
/// from rest, the others then from the exact orbit (as `backlash compare`).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainCompareKey {
    pub train: Train,
}

/// What a train's bifurcation diagram depends on: the train at w = 1 and the sweep range (the
/// exact flow, [`super::DIAGRAM_TRANSIENT`] and [`super::DIAGRAM_SAMPLES`] periods a column).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainDiagramKey {
    pub train: Train,
    pub sweep: SweepRange,
}

impl TrainDiagramKey {
    pub fn new(train: &Train, sweep: SweepRange) -> TrainDiagramKey {
        TrainDiagramKey { train: Train { omega: 1.0, ..train.clone() }, sweep }
    }
}

/// What a train's Poincare section depends on: the train (its w included) and the start (rest
/// where None, else the basin an attractor was chosen in); the exact flow.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainSectionKey {
    pub train: Train,
    pub start: Option<Vec<f64>>,
}

/// The key's bifurcation diagram over the sweep range both ways, each column handed to
/// `column` as it is done.
pub fn diagram(
    key: &TrainDiagramKey,
    control: &Control,
    column: &(dyn Fn(&TrainColumn) + Sync),
) -> backlash::Result<Vec<TrainColumn>> {
    let request =
        SweepRequest { from: key.sweep.from, to: key.sweep.to, points: key.sweep.points, directions: Directions::Both };
    let periods = (super::DIAGRAM_TRANSIENT, super::DIAGRAM_SAMPLES);
    bifurcation_streamed(&key.train, &request, None, periods, TrainMethod::Exact, control, column)
}

/// The key's Poincare section: [`super::SECTION_POINTS`] points after
/// [`super::SECTION_TRANSIENT`] periods from its start, handed to `chunk` a few hundred at a
/// time.
pub fn section(
    key: &TrainSectionKey,
    control: &Control,
    chunk: &dyn Fn(Vec<TrainState>, usize),
) -> backlash::Result<()> {
    use super::{SECTION_CHUNK, SECTION_POINTS, SECTION_TRANSIENT};
    let first = key.start.as_deref().map(TrainState::from_column_slice);
    let (mut start, mut skip, mut done) = (first, SECTION_TRANSIENT, 0);
    while done < SECTION_POINTS {
        let count = SECTION_CHUNK.min(SECTION_POINTS - done);
        // The train's forcing has period T: a run from the state at nT restarts at t = 0.
        let points = poincare(&key.train, start.as_ref(), skip, count, TrainMethod::Exact, control)?;
        start = points.last().cloned().or(start);
        done += points.len();
        chunk(points, done);
        skip = 0;
    }
    Ok(())
}

/// What a train's attractor search depends on: the train (its w included) and the clearance
/// whose (u, u') plane the grid of starts covers (as `steady --all --clearance J`).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainAttractorKey {
    pub train: Train,
    pub clearance: usize,
}

/// The key's attractors from [`super::ATTRACTOR_GRID`]² starts, on the exact flow.
pub fn attractors(key: &TrainAttractorKey, control: &Control) -> backlash::Result<TrainAttractors> {
    let search = TrainSolver::default().search;
    backlash::train::attractors::attractors(&key.train, key.clearance, super::ATTRACTOR_GRID, &search, control)
}

/// What a train's map depends on: the preset with the map's two keys at their first values
/// (the map does not depend on them, so moving w or the cursor keeps it), the method and the
/// grid (every row from rest).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainMapKey {
    pub preset: TrainPreset,
    pub solver: TrainSolver,
    pub spec: TrainMapSpec,
}

impl TrainMapKey {
    pub fn new(preset: &TrainPreset, solver: &TrainSolver, spec: &TrainMapSpec) -> TrainMapKey {
        let mut preset = preset.clone();
        // Values the spec checks on its own; a refused one leaves the key as it was.
        let _ = preset.set(&spec.x.key, spec.x.from);
        let _ = preset.set(&spec.y.key, spec.y.from);
        TrainMapKey { preset, solver: solver.clone(), spec: spec.clone() }
    }
}

/// The rows `rows` of the key's map (as `backlash map` on a train), each handed to `row` as
/// it and those before it are done.
pub fn map_rows(
    key: &TrainMapKey,
    rows: &[usize],
    control: &Control,
    row: &mut (dyn FnMut(MapRow<TrainSteady>) -> backlash::Result<()> + Send),
) -> backlash::Result<()> {
    let problem = TrainMap { preset: &key.preset, solver: &key.solver, spec: &key.spec };
    backlash::map::rows_of(&problem, rows, control, row)
}

/// The rattle thresholds over the key's map window (as `backlash map --plot` draws them):
/// curves no finer than the map; `on_event(k, n, name)` before the k-th of n events.
pub fn map_thresholds(
    key: &TrainMapKey,
    control: &Control,
    on_event: &dyn Fn(usize, usize, &str),
) -> backlash::Result<TrainThresholds> {
    use backlash::train::boundary::TrainRange;
    let axis = |a: &backlash::map::Axis| TrainRange { key: a.key.clone(), from: a.from, to: a.to };
    let spec = &key.spec;
    let most = 16 * spec.x.points.max(spec.y.points).max(10);
    let settings = backlash::arclength::ContinuationSettings { max_points: most, ..Default::default() };
    let start = spec.initial.as_ref();
    let (x, y) = (axis(&spec.x), axis(&spec.y));
    backlash::train::thresholds::thresholds(&key.preset, &x, &y, start, &settings, control, on_event)
}
