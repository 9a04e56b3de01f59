//! Frequency sweeps: the steady state at N frequencies, each step starting from the state
//! the previous one ended in, so jumps and hysteresis appear as on a real rig. The up and
//! down sweeps run in parallel.

use crate::control::Control;
use crate::error::Result;
use crate::methods::Method;
use crate::model::{Model, State};
use crate::response::{Curve, Direction, Directions, FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::Start;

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
    if let Some(own) = method.frequency_response(model, request, initial, control, sink) {
        return own;
    }
    sweep(method, model, request, initial, control, sink)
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
    let points = match request.directions {
        Directions::Up => {
            control.set_total(grid.len());
            one_way(Direction::Up)?
        }
        Directions::Down => {
            control.set_total(grid.len());
            one_way(Direction::Down)?
        }
        Directions::Both => {
            control.set_total(2 * grid.len());
            let (up, down) = rayon::join(|| one_way(Direction::Up), || one_way(Direction::Down));
            let mut all = up?;
            all.extend(down?);
            all
        }
    };
    Ok(FrequencyResponse { points, bifurcations: Vec::new() })
}
