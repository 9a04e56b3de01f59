//! Beyond periodic motion: Poincare sections, bifurcation diagrams and coexisting attractors.

mod attractors;

pub use attractors::{coexisting_attractors, Attractor, ATTRACTOR_GRID};

use crate::control::Control;
use crate::error::{Error, Result};
use crate::model::{Model, State};
use crate::response::{Direction, SweepRequest};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// The state once an excitation period (t = n T) after `transient` periods, `count` points.
///
/// Once the points close a cycle of up to [`CYCLE_LENGTHS`] periods to [`CYCLE_GAP`] of the
/// state's size (a stable orbit reached to rounding), the rest of the run repeats that cycle
/// and is not computed again: it would differ from it by rounding alone.
pub fn poincare_section(
    model: &Model,
    initial: State,
    transient: usize,
    count: usize,
    control: &Control,
) -> Result<Vec<State>> {
    model.validate()?;
    model.check_state(initial, "the initial state")?;
    model.check_run(model.period() * (transient + count) as f64, "the Poincare section (transient + periods)")?;
    let flow = crate::methods::reference_flow(model)?;
    let period = model.period();
    let scales = crate::periodic::Scales::of(model);
    let growth = crate::growth::Growth::new(model, initial);
    let step = |n: usize, z: State| -> Result<State> {
        control.check()?;
        let t = n as f64 * period;
        let end = flow.run(0.0, z, period, &[], false).map_err(|e| growth.explain(model, e, t))?.end;
        growth.check(model, end, t + period)?;
        Ok(end)
    };
    // The points so far, newest last (the last CYCLE_LENGTHS + 1 of them are enough).
    let mut recent: Vec<State> = vec![initial];
    let mut points = Vec::with_capacity(count);
    let mut cycle = None;
    for n in 0..transient + count {
        let z = match cycle {
            Some(length) => recent[recent.len() - length],
            None => step(n, *recent.last().unwrap_or(&initial))?,
        };
        if cycle.is_none() {
            let size = 1.0 + scales.norm(z);
            cycle = (1..=CYCLE_LENGTHS.min(recent.len() - 1))
                .find(|&m| scales.distance(z, recent[recent.len() - m]) <= CYCLE_GAP * size);
        }
        recent.push(z);
        if recent.len() > 2 * CYCLE_LENGTHS + 2 {
            recent.drain(..CYCLE_LENGTHS + 1);
        }
        if n >= transient {
            points.push(z);
        }
    }
    Ok(points)
}

/// The longest cycle of Poincare points [`poincare_section`] looks for, in periods.
pub const CYCLE_LENGTHS: usize = 8;

/// How close (relative to 1 + the state's size in its scales) a Poincare point must return to
/// the one m periods before for the run to be taken as that cycle: a few hundred roundings
/// of the exact flow, far below anything a diagram or a table shows.
pub const CYCLE_GAP: f64 = 1e-13;

/// The Poincare samples of the steady motion at one frequency of a bifurcation diagram.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BifurcationColumn {
    /// The excitation frequency w of the column.
    pub omega: f64,
    /// The sweep direction the column was continued in.
    pub direction: Direction,
    /// The Poincare samples (d, d') at t = 0 mod T, after the transient.
    pub points: Vec<State>,
}

/// The classic bifurcation diagram: for each frequency the Poincare samples after the
/// transient, continued from the neighbouring frequency. The grid is cut into chunks that run
/// in parallel, each continued in the sweep direction.
pub fn bifurcation_diagram(
    model: &Model,
    request: &SweepRequest,
    initial: State,
    transient: usize,
    samples: usize,
    control: &Control,
) -> Result<Vec<BifurcationColumn>> {
    bifurcation_diagram_streamed(model, request, initial, transient, samples, control, &|_| {})
}

/// [`bifurcation_diagram`], each column sent to `sink` as it is done (in the order the
/// parallel chunks finish them).
pub fn bifurcation_diagram_streamed(
    model: &Model,
    request: &SweepRequest,
    initial: State,
    transient: usize,
    samples: usize,
    control: &Control,
    sink: &(dyn Fn(&BifurcationColumn) + Sync),
) -> Result<Vec<BifurcationColumn>> {
    let parts: Mutex<Vec<Vec<BifurcationColumn>>> = Mutex::default();
    bifurcation_columns(model, request, initial, transient, samples, control, &|part, column| {
        sink(&column);
        let mut parts = parts.lock().unwrap_or_else(|e| e.into_inner());
        if parts.len() <= part {
            parts.resize_with(part + 1, Vec::new);
        }
        parts[part].push(column);
        Ok(())
    })?;
    Ok(parts.into_inner().unwrap_or_else(|e| e.into_inner()).into_iter().flatten().collect())
}

/// Where a column of a streamed diagram goes: `(part, column)`. The diagram is the parts in
/// increasing order, each part's columns in the order they come; parts are computed at once on
/// the thread pool. An error stops the diagram.
pub(crate) type ColumnSink<'a> = dyn Fn(usize, BifurcationColumn) -> Result<()> + Sync + 'a;

/// [`bifurcation_diagram`] with each column handed to `sink` as it is done and none held: a
/// diagram of any size in the memory of its parts' columns under way.
pub fn bifurcation_columns(
    model: &Model,
    request: &SweepRequest,
    initial: State,
    transient: usize,
    samples: usize,
    control: &Control,
    sink: &ColumnSink,
) -> Result<()> {
    request.validate()?;
    model.validate()?;
    let grid = request.grid();
    let directions = request.directions.list();
    // The costliest frequency of the grid, times every column's periods.
    let slowest = Model { omega: grid[0], ..model.clone() };
    let columns = (grid.len() * directions.len()) as f64;
    slowest.check_run(
        slowest.period() * columns * (transient + samples) as f64,
        "the bifurcation diagram (points x (transient + periods))",
    )?;
    let chunk = grid.len().div_ceil(4 * rayon::current_num_threads()).max(1);
    let chunks = grid.len().div_ceil(chunk);
    control.set_total(grid.len() * directions.len());
    // The sink's error stops every part at its next column (a part's own error ends that
    // part alone, as before, the first in order reported).
    let stopped = std::sync::atomic::AtomicBool::new(false);
    for (d, &direction) in directions.iter().enumerate() {
        let ordered: Vec<f64> = match direction {
            Direction::Down => grid.iter().rev().copied().collect(),
            Direction::Up => grid.clone(),
        };
        // Every part runs to its end; the first part's error in order is the one reported.
        let done: Vec<Result<()>> = ordered
            .par_chunks(chunk)
            .enumerate()
            .map(|(k, omegas)| -> Result<()> {
                let mut z = initial;
                for (i, &omega) in omegas.iter().enumerate() {
                    if stopped.load(std::sync::atomic::Ordering::Relaxed) {
                        return Err(Error::Cancelled);
                    }
                    let here = Model { omega, ..model.clone() };
                    // The first frequency of a chunk starts cold: a longer transient.
                    let skip = if i == 0 { 3 * transient } else { transient };
                    let points = poincare_section(&here, z, skip, samples, control)?;
                    z = *points.last().unwrap_or(&z);
                    if let Err(e) = sink(d * chunks + k, BifurcationColumn { omega, direction, points }) {
                        stopped.store(true, std::sync::atomic::Ordering::Relaxed);
                        return Err(e);
                    }
                    control.advance(1);
                }
                Ok(())
            })
            .collect();
        // The first part's own error in order, not another's stop.
        let mut errors: Vec<Error> = done.into_iter().filter_map(|r| r.err()).collect();
        if let Some(i) = errors.iter().position(|e| !matches!(e, Error::Cancelled)) {
            return Err(errors.swap_remove(i));
        }
        if let Some(e) = errors.pop() {
            return Err(e);
        }
    }
    Ok(())
}
