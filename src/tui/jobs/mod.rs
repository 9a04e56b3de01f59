//! Work off the UI thread, in lanes that never wait for each other: the point result at the
//! current parameters, the frequency responses, the Poincare section or bifurcation diagram,
//! and the attractor search. Each request names the inputs it is computed from (its key, sent
//! back with every result), so a result is stored under what made it and never shown for
//! other parameters. Within a lane the latest request wins: it cancels the running one
//! (cooperatively, through its `Control`) and supersedes any queued one; the UI drops
//! messages of a lane's older tickets. The parameter map shares the lane of the Poincare
//! section and the bifurcation diagram (one of the three views is open at a time).

mod run;
pub mod train;

pub use run::{run, Solution};

use backlash::analysis::{Attractor, BifurcationColumn};
use backlash::compare::Comparison;
use backlash::continuation::{Branch, BranchRow};
use backlash::map::{MapRow, MapSpec};
use backlash::methods::Settings;
use backlash::preset::SweepRange;
use backlash::response::{FrequencyResponse, SweepPoint};
use backlash::spectrum::Spectrum;
use backlash::{Control, Model, State, SteadyState};
use std::sync::mpsc::{channel, Sender};
use std::time::Duration;

/// Excitation periods shown in the time response from the initial state (about two decay
/// times of Table 1) and of a periodic approximation.
pub const TIME_PERIODS: f64 = 12.0;
pub const PERIODIC_PERIODS: f64 = 3.0;
/// Samples per excitation period of the time response.
pub const TIME_SAMPLES: usize = 40;
/// Poincare points shown in the phase plane.
pub const POINCARE_POINTS: usize = 100;
/// The Poincare view: periods skipped, then points, sent in chunks as they are done.
pub const SECTION_TRANSIENT: usize = 200;
pub const SECTION_POINTS: usize = 4000;
pub const SECTION_CHUNK: usize = 250;
/// The bifurcation diagram: periods skipped at each frequency, and samples kept.
pub const DIAGRAM_TRANSIENT: usize = 100;
pub const DIAGRAM_SAMPLES: usize = 30;
/// Starts per axis of the attractor search (as `steady --all`).
pub const ATTRACTOR_GRID: usize = 12;

/// A lane of work: one worker thread each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Lane {
    /// The selected method (or every method) at the current parameters.
    Point,
    /// Frequency responses over the sweep range.
    Curve,
    /// The Poincare section, the bifurcation diagram or the parameter map.
    Map,
    /// The coexisting attractors at the current parameters.
    Attractors,
}

impl Lane {
    pub const ALL: [Lane; 4] = [Lane::Point, Lane::Curve, Lane::Map, Lane::Attractors];

    pub fn index(self) -> usize {
        self as usize
    }
}

/// A method with its settings, compared by their values.
#[derive(Debug, Clone)]
pub struct MethodConfig(pub Settings);

impl PartialEq for MethodConfig {
    fn eq(&self, other: &Self) -> bool {
        self.0.method == other.0.method && self.0.values == other.0.values
    }
}

impl MethodConfig {
    pub fn name(&self) -> &'static str {
        self.0.method
    }
}

/// What a point result depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct PointKey {
    pub model: Model,
    pub method: MethodConfig,
    pub initial: State,
}

/// What the compare table depends on: every method at the current parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareKey {
    pub model: Model,
    pub methods: Vec<MethodConfig>,
    pub initial: State,
}

/// What a frequency response depends on; not w (its model has w = 1) nor the initial state
/// (a sweep starts from rest).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveKey {
    pub model: Model,
    pub method: MethodConfig,
    pub sweep: SweepRange,
}

impl CurveKey {
    pub fn new(model: &Model, method: &Settings, sweep: SweepRange) -> CurveKey {
        CurveKey { model: Model { omega: 1.0, ..model.clone() }, method: MethodConfig(method.clone()), sweep }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct AttractorKey {
    pub model: Model,
    pub method: MethodConfig,
    pub grid: usize,
}

/// The Poincare section of the exact flow from the initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionKey {
    pub model: Model,
    pub initial: State,
}

/// The bifurcation diagram over the sweep range (w = 1 in its model).
#[derive(Debug, Clone, PartialEq)]
pub struct DiagramKey {
    pub model: Model,
    pub sweep: SweepRange,
    pub initial: State,
}

/// A parameter map of a method; its model has the map's two parameters at their first
/// values (the map does not depend on them, so moving w or the cursor keeps it).
#[derive(Debug, Clone, PartialEq)]
pub struct MapKey {
    pub model: Model,
    pub method: MethodConfig,
    pub spec: MapSpec,
}

impl MapKey {
    pub fn new(model: &Model, method: &Settings, spec: &MapSpec) -> MapKey {
        let mut model = model.clone();
        // Values the spec checks on its own; a refused one leaves the key as it was.
        let _ = model.set(&spec.x.key, spec.x.from);
        let _ = model.set(&spec.y.key, spec.y.from);
        MapKey { model, method: MethodConfig(method.clone()), spec: spec.clone() }
    }
}

/// The exact branch over the sweep range (w = 1 in its model), through the orbit the
/// initial state reaches at the range's start: it depends on neither w, the method nor the
/// sweep's number of points.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchKey {
    pub model: Model,
    pub from: f64,
    pub to: f64,
    pub initial: State,
}

impl BranchKey {
    pub fn new(model: &Model, sweep: SweepRange, initial: State) -> BranchKey {
        BranchKey { model: Model { omega: 1.0, ..model.clone() }, from: sweep.from, to: sweep.to, initial }
    }
}

/// One request to a lane.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    Main(PointKey),
    Compare(CompareKey),
    Response(CurveKey),
    /// Several methods' responses, computed in this order (the exact method's first).
    Responses(Vec<CurveKey>),
    Attractors(AttractorKey),
    Section(SectionKey),
    Diagram(DiagramKey),
    /// A map and the rows to compute (all of them as the view asks; the job leaves out the
    /// rows already held, so a stopped map goes on where it stopped).
    ParameterMap(MapKey, Vec<usize>),
    /// The rattle thresholds (grazing and fold curves of the exact flow) in a map's window.
    Thresholds(MapKey),
    /// The exact branch over w with its events (on the curve lane, instead of the sweeps).
    Branch(BranchKey),
    /// A train's steady state and the motion on it.
    TrainMain(train::TrainPointKey),
    /// A train's frequency response.
    TrainSweep(train::TrainCurveKey),
    /// A train's exact branch in w (on the curve lane, instead of the sweeps).
    TrainBranch(train::TrainBranchKey),
    /// Every method on a train at its w (on the point lane, in the compare view).
    TrainCompare(train::TrainCompareKey),
    /// Several methods' sweeps of a train, in this order (on the curve lane, in the compare view).
    TrainSweeps(Vec<train::TrainCurveKey>),
    /// A train's bifurcation diagram over the sweep range.
    TrainDiagram(train::TrainDiagramKey),
    /// A train's Poincare section.
    TrainSection(train::TrainSectionKey),
    /// A train's coexisting attractors.
    TrainAttractors(train::TrainAttractorKey),
    /// A train's map and the rows to compute (those not held: a stopped map goes on where
    /// it stopped).
    TrainMap(Box<train::TrainMapKey>, Vec<usize>),
    /// The rattle thresholds over a train's map window.
    TrainThresholds(Box<train::TrainMapKey>),
}

/// What a lane is asked: a request, or (None) to stop what it runs.
#[derive(Debug, Clone)]
pub struct Job {
    pub lane: Lane,
    pub ticket: u64,
    pub request: Option<Request>,
}

/// What the main view shows for one method at one set of parameters.
#[derive(Debug, Clone)]
pub struct MainResult {
    pub method: String,
    pub times: Vec<f64>,
    pub states: Vec<State>,
    /// True when `states` is a transient from the initial state; false for a periodic
    /// approximation.
    pub transient: bool,
    /// The method resolves every harmonic, not only the main ones.
    pub full_spectrum: bool,
    pub steady: SteadyState,
    pub spectrum: Spectrum,
    pub poincare: Vec<State>,
    /// Which solution `steady` is.
    pub solution: Solution,
}

/// A method's frequency response, or why it has none.
#[derive(Debug, Clone)]
pub struct CurveResult {
    pub response: Result<FrequencyResponse, String>,
}

#[derive(Debug, Clone)]
pub enum Payload {
    Main(PointKey, Box<MainResult>),
    Compare(CompareKey, Vec<Comparison>),
    /// A point of the running sweep.
    SweepPoint(SweepPoint),
    Response(CurveKey, Box<CurveResult>),
    Attractors(AttractorKey, Vec<Attractor>),
    /// More points of the running Poincare section.
    SectionPoints(Vec<State>),
    /// A column of the running bifurcation diagram.
    DiagramColumn(BifurcationColumn),
    /// A row of the running parameter map (rows come in order).
    MapRow(MapRow),
    /// The threshold curves of a map's window, or why there are none.
    Thresholds(MapKey, Box<std::result::Result<backlash::continuation::Thresholds, String>>),
    /// A point of the exact branch under way, in arc-length order.
    BranchRow(Box<BranchRow>),
    /// The whole exact branch, or why there is none (final for its key).
    Branch(BranchKey, Box<std::result::Result<Branch, String>>),
    /// A train's steady state and its motion, or why there is none (final for its key).
    TrainMain(train::TrainPointKey, Box<std::result::Result<train::TrainMain, String>>),
    /// A row of the train's exact branch under way, in arc-length order.
    TrainBranchRow(Box<backlash::train::branch::TrainBranchRow>),
    /// A train's exact branch, or why there is none (final for its key).
    TrainBranch(train::TrainBranchKey, Box<std::result::Result<backlash::train::branch::TrainBranch, String>>),
    /// A row of the train's sweep under way.
    TrainSweepRow(Box<backlash::train::steady::SweepRow>),
    /// A train's sweep, or why there is none (final for its key).
    TrainSweep(train::TrainCurveKey, Box<std::result::Result<Vec<backlash::train::steady::SweepRow>, String>>),
    /// Every method on a train at its w (final for its key).
    TrainCompare(train::TrainCompareKey, Vec<backlash::train::compare::TrainComparison>),
    /// A column of a train's bifurcation diagram under way.
    TrainColumn(Box<backlash::train::section::TrainColumn>),
    /// More points of a train's Poincare section under way.
    TrainSectionPoints(Vec<backlash::train::steady::TrainState>),
    /// A train's attractors, or why there are none (final for its key).
    TrainAttractors(
        train::TrainAttractorKey,
        Box<std::result::Result<backlash::train::attractors::TrainAttractors, String>>,
    ),
    /// A row of a train's map under way (rows come in order).
    TrainMapRow(Box<MapRow<backlash::train::steady::TrainSteady>>),
    /// The thresholds over a train's map window, or why there are none (final for its key).
    TrainThresholds(
        Box<train::TrainMapKey>,
        Box<std::result::Result<backlash::train::thresholds::TrainThresholds, String>>,
    ),
    /// A streamed job (section, diagram) is complete.
    Done,
    /// Steps done of the lane's work: (done, total).
    Progress(usize, usize),
    Failed(String),
}

#[derive(Debug, Clone)]
pub struct Msg {
    pub lane: Lane,
    pub ticket: u64,
    pub payload: Payload,
    pub elapsed: Duration,
}

/// One lane's worker thread and the handle the UI submits to.
pub struct Worker {
    jobs: Sender<(Job, Control)>,
    running: Option<Control>,
}

impl Worker {
    /// Starts a worker; its messages go through `deliver` (into the UI's event channel).
    pub fn spawn(name: &str, deliver: impl Fn(Msg) + Send + Sync + 'static) -> std::io::Result<Worker> {
        let (jobs, queue) = channel::<(Job, Control)>();
        // A rayon pool of the lane's own: the library's parallel loops of one lane (a sweep's
        // points) never queue another's (the compare table's methods at w) behind them.
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name({
                let name = name.to_string();
                move |i| format!("backlash-{name}-{i}")
            })
            .build()
            .map_err(std::io::Error::other)?;
        std::thread::Builder::new().name(format!("backlash-{name}")).spawn(move || {
            while let Ok(mut next) = queue.recv() {
                // Only the latest request matters.
                while let Ok(newer) = queue.try_recv() {
                    next = newer;
                }
                let (job, control) = next;
                if !control.is_cancelled() {
                    pool.install(|| run(&job, &control, &deliver));
                }
            }
        })?;
        Ok(Worker { jobs, running: None })
    }

    /// Cancels what runs and queues `job` (a job without a request only cancels).
    pub fn submit(&mut self, job: Job) {
        if let Some(previous) = self.running.take() {
            previous.cancel();
        }
        if job.request.is_some() {
            let control = Control::new();
            self.running = Some(control.clone());
            let _ = self.jobs.send((job, control));
        }
    }
}

/// A worker per lane.
pub struct Lanes {
    workers: Vec<Worker>,
}

impl Lanes {
    pub fn spawn(deliver: impl Fn(Msg) + Clone + Send + Sync + 'static) -> std::io::Result<Lanes> {
        let names = ["point", "curve", "map", "attractors"];
        let workers = Lane::ALL
            .iter()
            .map(|lane| Worker::spawn(names[lane.index()], deliver.clone()))
            .collect::<std::io::Result<_>>()?;
        Ok(Lanes { workers })
    }

    pub fn submit(&mut self, job: Job) {
        self.workers[job.lane.index()].submit(job);
    }
}
