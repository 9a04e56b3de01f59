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
    request.validate()?;
    model.validate()?;
    model.check_state(initial, "the initial state")?;
    // Rows of a method's own response (closed form, continuation) are checked against the
    // exact flow here, before anyone sees them, in batches on the thread pool; a sweep's come
    // checked from `steady`.
    let checker = Checker { model, settings: method.check_settings(), control, sink, state: Mutex::default() };
    let checking_sink = |p: &SweepPoint| checker.take(p);
    let Some(own) = method.frequency_response(model, request, initial, control, &checking_sink) else {
        return sweep(method, model, request, initial, control, sink);
    };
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
    let grid = request.grid();
    let one_way = |direction: Direction| -> Result<Vec<SweepPoint>> {
        let mut start = Start { state: initial, ..Start::default() };
        let mut rows = Vec::with_capacity(grid.len());
        let order: Box<dyn Iterator<Item = &f64>> = match direction {
            Direction::Down => Box::new(grid.iter().rev()),
            Direction::Up => Box::new(grid.iter()),
        };
        for &omega in order {
            control.check()?;
            let here = Model { omega, ..model.clone() };
            // An unbounded response is a row of its own; the sweep goes on from the initial state.
            let row = match method.steady(&here, &start, control) {
                Ok(state) => {
                    let row = SweepPoint::from_steady(&state, Curve::Sweep(direction));
                    start = Start { state: state.final_state, warm: state.warm_start, continued: true, hint: None };
                    row
                }
                Err(e) if e.is_unbounded() => {
                    start = Start { state: initial, ..Start::default() };
                    SweepPoint::unbounded(&here, Curve::Sweep(direction))
                }
                Err(e) => return Err(e),
            };
            sink(&row);
            rows.push(row);
            control.advance(1);
        }
        Ok(rows)
    };
    control.set_total(grid.len() * request.directions.list().len());
    let points = request.directions.each(one_way)?;
    Ok(FrequencyResponse { points, bifurcations: Vec::new() })
}
