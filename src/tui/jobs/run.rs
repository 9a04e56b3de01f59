//! What each request computes: the same library calls as the command line.

use super::*;
use backlash::analysis::{bifurcation_diagram_streamed, coexisting_attractors, poincare_section};
use backlash::compare::{candidates, compare};
use backlash::fourier::Series;
use backlash::map::{self, MapRow};
use backlash::methods;
use backlash::response::{Directions, SweepRequest};
use backlash::spectrum::{spectrum, Window};
use backlash::sweep::frequency_response;
use backlash::Start;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

/// Which solution a steady state is: what the view says beside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solution {
    /// A time-domain method's motion from the initial state, after its transient.
    FromStart,
    /// A frequency-domain method's orbit, started from the exact orbit the initial state
    /// reaches (so that every method shows the same branch of a multi-valued response).
    NearReference,
    /// A frequency-domain method's own first guess (the reference orbit was not found).
    OwnGuess,
}

/// The main result of a method from `initial`, without the sweep.
pub(crate) fn main_result(
    model: &Model,
    settings: &Settings,
    initial: State,
    control: &Control,
) -> backlash::Result<MainResult> {
    let method = methods::build(settings)?;
    let capabilities = method.capabilities();
    let start = Start { state: initial, ..Start::default() };
    let (steady, solution, times, states) = if capabilities.transient {
        let n = (TIME_PERIODS * TIME_SAMPLES as f64) as usize;
        let t_end = TIME_PERIODS * model.period();
        let times: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
        let steady = method.steady(model, &start, control)?;
        let states = method.time_response(model, initial, &times, control)?;
        (steady, Solution::FromStart, times, states)
    } else {
        // The orbit the exact flow reaches from the initial state tells the branch.
        let reference = methods::reference_method(model).and_then(|m| m.steady(model, &start, control));
        if reference.as_ref().is_err_and(backlash::Error::is_cancelled) {
            return Err(backlash::Error::Cancelled);
        }
        let hinted = reference.ok().map(|r| Start { hint: Some(Series::from_steady(&r)), ..start.clone() });
        let (steady, solution) = match hinted.map(|h| method.steady(model, &h, control)) {
            Some(Ok(s)) => (s, Solution::NearReference),
            Some(Err(e)) if e.is_cancelled() => return Err(e),
            _ => (method.steady(model, &start, control)?, Solution::OwnGuess),
        };
        // Its own orbit repeated: what a periodic approximation says of d(t).
        let window = steady.orbit.states.len().max(1);
        let n = ((PERIODIC_PERIODS / steady.period.unwrap_or(1) as f64) * window as f64) as usize;
        let times = (0..=n).map(|k| k as f64 * steady.orbit.dt).collect();
        let states = (0..=n).filter_map(|k| steady.orbit.states.get(k % window).copied()).collect();
        (steady, solution, times, states)
    };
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
        solution,
    })
}

/// The sweep request of a range, both ways.
fn sweep_request(sweep: &SweepRange) -> SweepRequest {
    SweepRequest { from: sweep.from, to: sweep.to, points: sweep.points, directions: Directions::Both }
}

/// One method's frequency response over the key's range, its points sent as they come.
fn response(key: &CurveKey, control: &Control, point: &(dyn Fn(&SweepPoint) + Sync)) -> CurveResult {
    let response = methods::build(&key.method.0)
        .and_then(|m| {
            frequency_response(m.as_ref(), &key.model, &sweep_request(&key.sweep), [0.0, 0.0], control, point)
        })
        .map_err(|e| e.to_string());
    CurveResult { response }
}

/// Runs `work` while a ticker sends the control's progress every 100 ms.
fn with_progress<T>(control: &Control, send: &(dyn Fn(Payload) + Sync), work: impl FnOnce() -> T) -> T {
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
                let (d, t) = control.progress();
                if t > 0 && !done.load(Ordering::Relaxed) {
                    send(Payload::Progress(d, t));
                }
            }
        });
        let out = work();
        done.store(true, Ordering::Relaxed);
        out
    })
}

/// A result held as final for its key (its error as one line), or None where it was cancelled.
fn final_result<T>(found: backlash::Result<T>) -> Option<std::result::Result<T, String>> {
    match found {
        Err(e) if e.is_cancelled() => None,
        other => Some(other.map_err(|e| crate::one_line(&anyhow::Error::from(e)))),
    }
}

/// Runs a job, sending its results to `sink` as they come.
pub fn run(job: &Job, control: &Control, sink: &(dyn Fn(Msg) + Sync)) {
    let Some(request) = &job.request else { return };
    let clock = Instant::now();
    let send = |payload: Payload| {
        if !control.is_cancelled() {
            sink(Msg { lane: job.lane, ticket: job.ticket, payload, elapsed: clock.elapsed() })
        }
    };
    let failed = |e: backlash::Error, what: &str| {
        if !e.is_cancelled() {
            send(Payload::Failed(format!("{what}{e}")));
        }
    };
    match request {
        Request::Main(key) => match main_result(&key.model, &key.method.0, key.initial, control) {
            Ok(result) => send(Payload::Main(key.clone(), Box::new(result))),
            Err(e) => failed(e, ""),
        },
        Request::Compare(key) => {
            let settings: Vec<Settings> = key.methods.iter().map(|m| m.0.clone()).collect();
            let start = Start { state: key.initial, ..Start::default() };
            // A method that does not apply is a row with its reason, not dropped.
            let rows = compare(&key.model, &start, &candidates(&settings), control);
            send(Payload::Compare(key.clone(), rows));
        }
        Request::Response(key) => {
            let point = |p: &SweepPoint| {
                send(Payload::SweepPoint(p.clone()));
                let (done, total) = control.progress();
                send(Payload::Progress(done, total));
            };
            let result = response(key, control, &point);
            if !control.is_cancelled() {
                send(Payload::Response(key.clone(), Box::new(result)));
            }
        }
        Request::Responses(keys) => {
            for key in keys {
                let result = with_progress(control, &send, || response(key, control, &|_| {}));
                if control.is_cancelled() {
                    return;
                }
                send(Payload::Response(key.clone(), Box::new(result)));
            }
        }
        Request::Attractors(key) => {
            let found = methods::build(&key.method.0).and_then(|method| {
                with_progress(control, &send, || coexisting_attractors(method.as_ref(), &key.model, key.grid, control))
            });
            match found {
                Ok(list) => send(Payload::Attractors(key.clone(), list)),
                Err(e) => failed(e, "attractors: "),
            }
        }
        Request::Section(key) => {
            let (mut z, mut skip, mut done) = (key.initial, SECTION_TRANSIENT, 0);
            while done < SECTION_POINTS {
                let count = SECTION_CHUNK.min(SECTION_POINTS - done);
                match poincare_section(&key.model, z, skip, count, control) {
                    Ok(points) => {
                        z = points.last().copied().unwrap_or(z);
                        done += points.len();
                        send(Payload::SectionPoints(points));
                        send(Payload::Progress(done, SECTION_POINTS));
                    }
                    Err(e) => return failed(e, "Poincaré section: "),
                }
                skip = 0;
            }
            send(Payload::Done);
        }
        Request::ParameterMap(key, rows) => {
            // Progress counts the cells held already, as the view's title does.
            let held = (key.spec.rows() - rows.len().min(key.spec.rows())) * key.spec.x.points;
            let mut row = |r: MapRow| {
                send(Payload::MapRow(r));
                let (done, total) = control.progress();
                send(Payload::Progress(held + done, held + total));
                Ok(())
            };
            let map = methods::build(&key.method.0)
                .and_then(|method| map::rows(&key.model, method.as_ref(), &key.spec, rows, control, &mut row));
            match map {
                Ok(()) => send(Payload::Done),
                Err(e) => failed(e, "map: "),
            }
        }
        Request::Thresholds(key) => {
            use backlash::continuation::{thresholds, ContinuationSettings, ParameterRange};
            let window = |a: &backlash::map::Axis| ParameterRange::new(&a.key, a.from, a.to, &key.model);
            let found = window(&key.spec.x).and_then(|x| {
                let y = window(&key.spec.y)?;
                let settings = ContinuationSettings::default();
                with_progress(control, &send, || thresholds(&key.model, &x, &y, key.spec.initial, &settings, control))
            });
            if let Some(found) = final_result(found) {
                send(Payload::Thresholds(key.clone(), Box::new(found)));
            }
        }
        Request::Branch(key) => {
            use backlash::continuation::{branch, ContinuationSettings, ParameterRange};
            let rows = AtomicUsize::new(0);
            let row = |r: &BranchRow| {
                send(Payload::BranchRow(Box::new(r.clone())));
                // The number of points so far: a branch's length is not known ahead.
                send(Payload::Progress(rows.fetch_add(1, Ordering::Relaxed) + 1, 0));
            };
            let found = ParameterRange::new("omega", key.from, key.to, &key.model)
                .and_then(|w| branch(&key.model, &w, key.initial, &ContinuationSettings::default(), control, &row));
            if let Some(found) = final_result(found) {
                send(Payload::Branch(key.clone(), Box::new(found)));
            }
        }
        Request::TrainMain(key) => {
            if let Some(found) = final_result(train::main_result(key, control)) {
                send(train::point_payload(key, found));
            }
        }
        Request::TrainSweep(key) => {
            let row = |r: &backlash::train::steady::SweepRow| send(Payload::TrainSweepRow(Box::new(r.clone())));
            let found = with_progress(control, &send, || train::response(key, control, &row));
            if let Some(found) = final_result(found) {
                send(train::curve_payload(key, found));
            }
        }
        Request::TrainBranch(key) => {
            let row = |r: &backlash::train::branch::TrainBranchRow| send(Payload::TrainBranchRow(Box::new(r.clone())));
            if let Some(found) = final_result(train::exact_branch(key, control, &row)) {
                send(Payload::TrainBranch(key.clone(), Box::new(found)));
            }
        }
        Request::TrainCompare(key) => {
            let rows = with_progress(control, &send, || backlash::train::compare::compare(&key.train, None, control));
            // A cancelled run's rows say `cancelled`: `send` drops them.
            send(Payload::TrainCompare(key.clone(), rows));
        }
        Request::TrainSweeps(keys) => {
            for key in keys {
                let found = with_progress(control, &send, || train::response(key, control, &|_| {}));
                match final_result(found) {
                    Some(found) => send(train::curve_payload(key, found)),
                    None => return,
                }
            }
            send(Payload::Done);
        }
        Request::TrainAttractors(key) => {
            let found = with_progress(control, &send, || train::attractors(key, control));
            if let Some(found) = final_result(found) {
                send(Payload::TrainAttractors(key.clone(), Box::new(found)));
            }
        }
        Request::TrainMap(key, rows) => {
            // Progress counts the rows held already, as the view's title does.
            let held = (key.spec.y.points - rows.len().min(key.spec.y.points)) * key.spec.x.points;
            let mut row = |r: MapRow<backlash::train::steady::TrainSteady>| {
                send(Payload::TrainMapRow(Box::new(r)));
                let (done, total) = control.progress();
                send(Payload::Progress(held + done, held + total));
                Ok(())
            };
            match train::map_rows(key, rows, control, &mut row) {
                Ok(()) => send(Payload::Done),
                Err(e) => failed(e, "map: "),
            }
        }
        Request::TrainThresholds(key) => {
            // Progress in events traced: each event's own progress starts afresh.
            let found = train::map_thresholds(key, control, &|k, n, _| send(Payload::Progress(k, n)));
            if let Some(found) = final_result(found) {
                send(Payload::TrainThresholds(key.clone(), Box::new(found)));
            }
        }
        Request::TrainDiagram(key) => {
            let column = |c: &backlash::train::section::TrainColumn| {
                send(Payload::TrainColumn(Box::new(c.clone())));
                let (done, total) = control.progress();
                send(Payload::Progress(done, total));
            };
            match train::diagram(key, control, &column) {
                Ok(_) => send(Payload::Done),
                Err(e) => failed(e, "bifurcation diagram: "),
            }
        }
        Request::TrainSection(key) => {
            let chunk = |points, done| {
                send(Payload::TrainSectionPoints(points));
                send(Payload::Progress(done, SECTION_POINTS));
            };
            match train::section(key, control, &chunk) {
                Ok(()) => send(Payload::Done),
                Err(e) => failed(e, "Poincaré section: "),
            }
        }
        Request::Diagram(key) => {
            let column = |c: &BifurcationColumn| {
                send(Payload::DiagramColumn(c.clone()));
                let (done, total) = control.progress();
                send(Payload::Progress(done, total));
            };
            let diagram = bifurcation_diagram_streamed(
                &key.model,
                &sweep_request(&key.sweep),
                key.initial,
                DIAGRAM_TRANSIENT,
                DIAGRAM_SAMPLES,
                control,
                &column,
            );
            match diagram {
                Ok(_) => send(Payload::Done),
                Err(e) => failed(e, "bifurcation diagram: "),
            }
        }
    }
}
