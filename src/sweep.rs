//! Frequency sweeps: the steady state at N frequencies, each step starting from the state
//! the previous one ended in, so jumps and hysteresis appear as on a real rig. The up and
//! down sweeps run in parallel.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::Method;
use crate::model::{Model, State};
use crate::periodic::check_point;
use crate::response::{Curve, Direction, FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::Start;
use std::collections::HashMap;
use std::sync::Mutex;

/// The frequency response of `method`: its own where it has one, else the generic sweep.
pub fn frequency_response(
    method: &dyn Method,
    model: &Model,
    request: &SweepRequest,
    initial: State,
    control: &Control,
    sink: &(dyn Fn(&SweepPoint) + Sync),
) -> Result<FrequencyResponse> {
    check_inputs(model, request, initial)?;
    match own_response(method, model, request, initial, control, sink) {
        Some(response) => response,
        None => sweep(method, model, request, initial, control, sink),
    }
}

/// Refuses a request, model or initial state that means nothing, before any work.
fn check_inputs(model: &Model, request: &SweepRequest, initial: State) -> Result<()> {
    request.validate()?;
    model.validate()?;
    model.check_state(initial, "the initial state")
}

/// The method's own response where it has one, its rows checked against the exact flow; None
/// (at once, before any work) where the generic sweep applies.
fn own_response(
    method: &dyn Method,
    model: &Model,
    request: &SweepRequest,
    initial: State,
    control: &Control,
    sink: &(dyn Fn(&SweepPoint) + Sync),
) -> Option<Result<FrequencyResponse>> {
    // Rows of a method's own response (closed form, continuation) are checked against the
    // exact flow here, before anyone sees them, in batches on the thread pool; a sweep's come
    // checked from `steady`.
    let checker = Checker { model, settings: method.check_settings(), control, sink, state: Mutex::default() };
    let checking_sink = |p: &SweepPoint| checker.take(p);
    let own = method.frequency_response(model, request, initial, control, &checking_sink)?;
    let checked = || -> Result<FrequencyResponse> {
        checker.flush();
        let state = checker.state.into_inner().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = state.failure {
            return Err(e);
        }
        let mut response = own?;
        let mut streamed: HashMap<RowKey, Vec<SweepPoint>> = HashMap::new();
        for row in state.done {
            streamed.entry(row_key(&row)).or_default().push(row);
        }
        // Rows the method returned but never streamed are checked now, in the method's order.
        for p in &mut response.points {
            match streamed.get_mut(&row_key(p)).and_then(Vec::pop) {
                Some(row) => *p = row,
                None => check_point(model, p, &checker.settings, control)?,
            }
        }
        Ok(response)
    };
    Some(checked())
}

/// Rows checked at a time: enough to keep the pool busy, few enough to stream promptly.
const CHECK_BATCH: usize = 32;

/// Checks the rows a method streams, in batches in parallel, and hands them on in order.
struct Checker<'a> {
    model: &'a Model,
    settings: crate::periodic::CheckSettings,
    control: &'a Control,
    sink: &'a (dyn Fn(&SweepPoint) + Sync),
    state: Mutex<CheckerState>,
}

#[derive(Default)]
struct CheckerState {
    pending: Vec<SweepPoint>,
    done: Vec<SweepPoint>,
    failure: Option<Error>,
}

impl Checker<'_> {
    fn take(&self, p: &SweepPoint) {
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        state.pending.push(p.clone());
        if state.pending.len() >= CHECK_BATCH {
            self.check_pending(&mut state);
        }
    }

    fn flush(&self) {
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        self.check_pending(&mut state);
    }

    fn check_pending(&self, state: &mut CheckerState) {
        use rayon::prelude::*;
        let mut batch = std::mem::take(&mut state.pending);
        let results: Vec<Result<()>> = batch
            .par_iter_mut()
            .map(|row| match row.exact_check {
                Some(_) => Ok(()),
                None => check_point(self.model, row, &self.settings, self.control),
            })
            .collect();
        for (row, result) in batch.into_iter().zip(results) {
            // A cancel seen while handing rows on stops the rest of the batch too.
            if self.control.is_cancelled() {
                state.failure.get_or_insert(Error::Cancelled);
                break;
            }
            match result {
                Ok(()) => {
                    (self.sink)(&row);
                    state.done.push(row);
                }
                Err(e) => {
                    state.failure.get_or_insert(e);
                }
            }
        }
    }
}

/// A row of a response by its curve, frequency and amplitude to the bit.
type RowKey = (Curve, u64, u64);

fn row_key(p: &SweepPoint) -> RowKey {
    (p.curve, p.omega.to_bits(), p.amplitude.to_bits())
}

/// The generic sweep: steady states continued from one frequency to the next.
pub fn sweep(
    method: &dyn Method,
    model: &Model,
    request: &SweepRequest,
    initial: State,
    control: &Control,
    sink: &(dyn Fn(&SweepPoint) + Sync),
) -> Result<FrequencyResponse> {
    // Each part's rows, in order (the sweep down beside a sweep up is the second part).
    let parts: [Mutex<Vec<SweepPoint>>; 2] = Default::default();
    sweep_rows(method, model, request, initial, control, &|part, row| {
        sink(&row);
        parts[part].lock().unwrap_or_else(|e| e.into_inner()).push(row);
        Ok(())
    })?;
    let points = parts.into_iter().flat_map(|p| p.into_inner().unwrap_or_else(|e| e.into_inner())).collect();
    Ok(FrequencyResponse { points, bifurcations: Vec::new() })
}

/// Where a row of a streamed frequency response goes: `(part, row)`, the rows of part 0 first
/// in the response, then those of part 1, each part's in order. The two parts may arrive at
/// once from two threads (a sweep down beside a sweep up). An error stops the sweep.
pub type RowSink<'a> = dyn Fn(usize, SweepPoint) -> Result<()> + Sync + 'a;

/// [`frequency_response`] with each row handed to `rows` as it is computed and none held (a
/// sweep of a million points in the memory of one): the bifurcations come back. A method with
/// a response of its own computes it whole first, then hands on its rows (all of part 0).
pub fn frequency_response_streamed(
    method: &dyn Method,
    model: &Model,
    request: &SweepRequest,
    initial: State,
    control: &Control,
    rows: &RowSink,
) -> Result<Vec<crate::response::Bifurcation>> {
    check_inputs(model, request, initial)?;
    if let Some(response) = own_response(method, model, request, initial, control, &|_| {}) {
        let response = response?;
        for row in response.points {
            rows(0, row)?;
        }
        return Ok(response.bifurcations);
    }
    sweep_rows(method, model, request, initial, control, rows)?;
    Ok(Vec::new())
}

/// The generic sweep's rows, handed to `rows` as they are computed.
fn sweep_rows(
    method: &dyn Method,
    model: &Model,
    request: &SweepRequest,
    initial: State,
    control: &Control,
    rows: &RowSink,
) -> Result<()> {
    let grid = request.grid();
    let both = request.directions.list().len() == 2;
    // Each part's error; the sink's stops the other part too. The first part's is reported
    // first, as when the parts ran to their ends.
    let failed: [Mutex<Option<Error>>; 2] = Default::default();
    let stopped = std::sync::atomic::AtomicBool::new(false);
    let one_way = |direction: Direction| -> Result<Vec<()>> {
        let part = usize::from(both && direction == Direction::Down);
        let mut start = Start { state: initial, ..Start::default() };
        let order: Box<dyn Iterator<Item = &f64>> = match direction {
            Direction::Down => Box::new(grid.iter().rev()),
            Direction::Up => Box::new(grid.iter()),
        };
        for &omega in order {
            if stopped.load(std::sync::atomic::Ordering::Relaxed) {
                break;
            }
            let here = Model { omega, ..model.clone() };
            // An unbounded response is a row of its own; the sweep goes on from the initial state.
            let row = match control.check().and_then(|()| method.steady(&here, &start, control)) {
                Ok(state) => {
                    let row = SweepPoint::from_steady(&state, Curve::Sweep(direction));
                    start = Start { state: state.final_state, warm: state.warm_start, continued: true, hint: None };
                    row
                }
                Err(e) if e.is_unbounded() => {
                    start = Start { state: initial, ..Start::default() };
                    SweepPoint::unbounded(&here, Curve::Sweep(direction))
                }
                Err(e) => {
                    *failed[part].lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                    break;
                }
            };
            if let Err(e) = rows(part, row) {
                *failed[part].lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                stopped.store(true, std::sync::atomic::Ordering::Relaxed);
                break;
            }
            control.advance(1);
        }
        Ok(Vec::new())
    };
    control.set_total(grid.len() * request.directions.list().len());
    request.directions.each(one_way)?;
    let [first, second] = failed.map(|f| f.into_inner().unwrap_or_else(|p| p.into_inner()));
    first.or(second).map_or(Ok(()), Err)
}
