//! Work off the UI thread. Each request carries a generation number; a new request cancels
//! the running one (cooperatively, through its `Control`) and supersedes any queued one, and
//! the UI drops every message whose generation is not current.

use backlash::analysis::poincare_section;
use backlash::compare::{candidates, compare, Comparison};
use backlash::methods::{self, Settings};
use backlash::preset::SweepRange;
use backlash::response::{Directions, FrequencyResponse, SweepPoint, SweepRequest};
use backlash::spectrum::{spectrum, Spectrum, Window};
use backlash::sweep::frequency_response;
use backlash::{Control, Model, Start, State, SteadyState};
use std::sync::mpsc::{channel, Sender};
use std::time::{Duration, Instant};

/// Excitation periods shown in the time response from rest (about two decay times of Table 1)
/// and of a periodic approximation.
pub const TIME_PERIODS: f64 = 12.0;
pub const PERIODIC_PERIODS: f64 = 3.0;
/// Samples per excitation period of the time response.
pub const TIME_SAMPLES: usize = 40;
/// Poincare points shown in the phase plane.
pub const POINCARE_POINTS: usize = 100;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JobKind {
    /// The selected method: time response, steady state, spectrum, Poincare points, sweep.
    Main,
    /// Every method at the current parameters.
    Compare,
}

/// One request to the worker.
#[derive(Debug, Clone)]
pub struct Job {
    pub generation: u64,
    pub kind: JobKind,
    pub model: Model,
    /// Settings of every method, in registry order.
    pub settings: Vec<Settings>,
    pub selected: usize,
    pub sweep: SweepRange,
}

/// What the main view shows for one method at one set of parameters.
#[derive(Debug, Clone)]
pub struct MainResult {
    pub method: String,
    pub times: Vec<f64>,
    pub states: Vec<State>,
    /// True when `states` is a transient from rest; false for a periodic approximation.
    pub transient: bool,
    /// The method resolves every harmonic, not only the main ones.
    pub full_spectrum: bool,
    pub steady: SteadyState,
    pub spectrum: Spectrum,
    pub poincare: Vec<State>,
}

#[derive(Debug, Clone)]
pub enum Payload {
    Main(Box<MainResult>),
    SweepPoint(SweepPoint),
    Sweep(FrequencyResponse),
    Compare(Vec<Comparison>),
    Failed(String),
    /// A sweep step was finished: (done, total).
    Progress(usize, usize),
}

#[derive(Debug, Clone)]
pub struct Msg {
    pub generation: u64,
    pub payload: Payload,
    pub elapsed: Duration,
}

/// The main result of a method, without the sweep.
pub fn main_result(model: &Model, settings: &Settings, control: &Control) -> backlash::Result<MainResult> {
    let method = methods::build(settings)?;
    let capabilities = method.capabilities();
    let periods = if capabilities.transient { TIME_PERIODS } else { PERIODIC_PERIODS };
    let n = (periods * TIME_SAMPLES as f64) as usize;
    let t_end = periods * model.period();
    let times: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    let steady = method.steady(model, &Start::default(), control)?;
    let states = method.time_response(model, [0.0, 0.0], &times, control)?;
    let d: Vec<f64> = steady.orbit.states.iter().map(|s| s[0]).collect();
    let window = if steady.period.is_some() { Window::Rectangular } else { Window::Hann };
    let spectrum = spectrum(&d, steady.orbit.dt, window);
    let poincare = if capabilities.transient {
        poincare_section(model, steady.final_state, 0, POINCARE_POINTS, control)?
    } else {
        vec![steady.final_state]
    };
    Ok(MainResult {
        method: method.name().to_string(),
        times,
        states,
        transient: capabilities.transient,
        full_spectrum: capabilities.full_spectrum,
        steady,
        spectrum,
        poincare,
    })
}

/// Runs a job, sending its results to `sink` as they come.
pub fn run(job: &Job, control: &Control, sink: &(dyn Fn(Msg) + Sync)) {
    let clock = Instant::now();
    let send = |payload: Payload| sink(Msg { generation: job.generation, payload, elapsed: clock.elapsed() });
    let settings = &job.settings[job.selected];
    match job.kind {
        JobKind::Main => {
            match main_result(&job.model, settings, control) {
                Ok(result) => send(Payload::Main(Box::new(result))),
                Err(e) if e.is_cancelled() => return,
                Err(e) => send(Payload::Failed(e.to_string())),
            }
            let request = SweepRequest {
                from: job.sweep.from,
                to: job.sweep.to,
                points: job.sweep.points,
                directions: Directions::Both,
            };
            let method = match methods::build(settings) {
                Ok(m) => m,
                Err(e) => return send(Payload::Failed(e.to_string())),
            };
            let progress = control.clone();
            let point = |p: &SweepPoint| {
                send(Payload::SweepPoint(p.clone()));
                let (done, total) = progress.progress();
                send(Payload::Progress(done, total));
            };
            match frequency_response(method.as_ref(), &job.model, &request, [0.0, 0.0], control, &point) {
                Ok(response) => send(Payload::Sweep(response)),
                Err(e) if e.is_cancelled() => {}
                Err(e) => send(Payload::Failed(format!("sweep: {e}"))),
            }
        }
        JobKind::Compare => {
            // A method that does not build is a row with its error, not dropped.
            let rows = compare(&job.model, &Start::default(), &candidates(&job.settings), control);
            if !control.is_cancelled() {
                send(Payload::Compare(rows));
            }
        }
    }
}

/// The worker thread and the handle the UI submits to.
pub struct Worker {
    jobs: Sender<(Job, Control)>,
    running: Option<Control>,
}

impl Worker {
    /// Starts the worker; its messages go through `deliver` (into the UI's event channel).
    pub fn spawn(deliver: impl Fn(Msg) + Send + Sync + 'static) -> std::io::Result<Worker> {
        let (jobs, queue) = channel::<(Job, Control)>();
        std::thread::Builder::new().name("backlash-worker".into()).spawn(move || {
            while let Ok(mut next) = queue.recv() {
                // Only the latest request matters.
                while let Ok(newer) = queue.try_recv() {
                    next = newer;
                }
                let (job, control) = next;
                if !control.is_cancelled() {
                    run(&job, &control, &deliver);
                }
            }
        })?;
        Ok(Worker { jobs, running: None })
    }

    /// Cancels what runs and queues `job`.
    pub fn submit(&mut self, job: Job) {
        if let Some(previous) = self.running.take() {
            previous.cancel();
        }
        let control = Control::new();
        self.running = Some(control.clone());
        let _ = self.jobs.send((job, control));
    }
}
