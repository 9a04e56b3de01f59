//! Rows of a map computed in parallel and handed on in order.

use super::{row_cells_of, MapCell, MapProblem, MapRow, MapSpec, PairMap};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::Method;
use crate::model::Model;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Rows done but not yet handed on, and the sink they go to in order.
struct InOrder<'s, W> {
    waiting: BTreeMap<usize, (usize, f64, W)>,
    /// The place in `indices` of the next row for the sink.
    wanted: usize,
    sink: &'s mut (dyn FnMut(usize, f64, W) -> Result<()> + Send),
    /// The earliest failure: its place and error.
    failure: Option<(usize, Error)>,
}

impl<W> InOrder<'_, W> {
    fn fail(&mut self, at: usize, e: Error) {
        if self.failure.as_ref().is_none_or(|(first, _)| at < *first) {
            self.failure = Some((at, e));
        }
    }

    /// Hands on every row that is next in order, up to a failure.
    fn deliver(&mut self, stop: &AtomicBool) {
        while self.failure.as_ref().is_none_or(|(first, _)| self.wanted < *first) {
            let Some((index, y, cells)) = self.waiting.remove(&self.wanted) else { break };
            self.wanted += 1;
            if let Err(e) = (self.sink)(index, y, cells) {
                stop.store(true, Ordering::Relaxed);
                self.fail(self.wanted - 1, e);
            }
        }
    }
}

/// Where [`rows`] hands each finished row: called on the pool's threads, one call at a time;
/// an error stops the map ([`Error::Cancelled`] to stop quietly).
pub type MapRowSink<'a> = dyn FnMut(MapRow) -> Result<()> + Send + 'a;

/// Where [`rows_streamed`] hands each finished row: its index, its y value and what `begin`
/// and `cell` made of it.
pub type StreamSink<'a, W> = dyn FnMut(usize, f64, W) -> Result<()> + Send + 'a;

/// Computes the rows `indices` in parallel on rayon's pool and hands them to `sink` in the
/// order of `indices`, as soon as each and those before it are done (rows are taken in that
/// order, so about one row per thread waits at most). The sink runs on the pool's threads,
/// one call at a time. The first error (a row's, or the sink's) stops the work after the rows
/// being computed, and the rows before it still go to the sink; a sink that wants to stop
/// quietly returns [`Error::Cancelled`]. Sets the control's total to the cells to do.
pub fn rows(
    model: &Model,
    method: &dyn Method,
    spec: &MapSpec,
    indices: &[usize],
    control: &Control,
    sink: &mut MapRowSink,
) -> Result<()> {
    rows_of(&PairMap { model, method, spec }, indices, control, sink)
}

/// [`rows`] of any map's problem (a train's, see [`crate::train::map`]).
pub fn rows_of<P: MapProblem>(
    problem: &P,
    indices: &[usize],
    control: &Control,
    sink: &mut (dyn FnMut(MapRow<P::Point>) -> Result<()> + Send),
) -> Result<()> {
    problem.grid().0.check("x")?;
    let points = problem.grid().0.points;
    let begin = |_: usize| -> Result<Vec<Option<MapCell<P::Point>>>> { Ok(vec![None; points]) };
    let cell = |cells: &mut Vec<Option<MapCell<P::Point>>>, i: usize, c: MapCell<P::Point>| -> Result<()> {
        cells[i] = Some(c);
        Ok(())
    };
    rows_streamed_of(problem, indices, control, &begin, &cell, &mut |index, y, cells| {
        sink(MapRow { index, y, cells: cells.into_iter().flatten().collect() })
    })
}

/// [`rows`] with the cells of each row streamed as they are computed: `begin(index)` makes
/// the row's holder W (a file a row spills to, say), `cell` gets each cell with its place in
/// increasing x (in the sweep's order, see [`super::row_cells`]), and `sink(index, y, W)`
/// gets the finished rows in the order of `indices`. No row is held by the map itself: memory
/// is what the holders keep.
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub fn rows_streamed<W: Send>(
    model: &Model,
    method: &dyn Method,
    spec: &MapSpec,
    indices: &[usize],
    control: &Control,
    begin: &(dyn Fn(usize) -> Result<W> + Sync),
    cell: &(dyn Fn(&mut W, usize, MapCell) -> Result<()> + Sync),
    sink: &mut StreamSink<W>,
) -> Result<()> {
    rows_streamed_of(&PairMap { model, method, spec }, indices, control, begin, cell, sink)
}

/// [`rows_streamed`] of any map's problem (a train's, see [`crate::train::map`]): the
/// problem is validated first, then its rows are computed in parallel and handed on in the
/// order of `indices`.
#[allow(clippy::type_complexity)]
pub fn rows_streamed_of<P: MapProblem, W: Send>(
    problem: &P,
    indices: &[usize],
    control: &Control,
    begin: &(dyn Fn(usize) -> Result<W> + Sync),
    cell: &(dyn Fn(&mut W, usize, MapCell<P::Point>) -> Result<()> + Sync),
    sink: &mut StreamSink<W>,
) -> Result<()> {
    problem.validate()?;
    let (x, y, _) = problem.grid();
    if let Some(bad) = indices.iter().find(|&&i| i >= y.points) {
        return Err(Error::Input(format!("map row {bad}: the map has {} rows", y.points)));
    }
    control.set_total(indices.len() * x.points);
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let state = Mutex::new(InOrder { waiting: BTreeMap::new(), wanted: 0, sink, failure: None });
    let lock = || state.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let workers = rayon::current_num_threads().min(indices.len()).max(1);
    // A scope, not a channel to this thread: called from a pool thread (a parallel caller),
    // the thread works on the rows while it waits.
    rayon::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|_| loop {
                let at = next.fetch_add(1, Ordering::Relaxed);
                if at >= indices.len() || stop.load(Ordering::Relaxed) {
                    break;
                }
                let index = indices[at];
                let done = begin(index).and_then(|mut holder| {
                    let y = row_cells_of(problem, index, control, &mut |i, c| cell(&mut holder, i, c))?;
                    Ok((index, y, holder))
                });
                let mut state = lock();
                match done {
                    Ok(row) => {
                        state.waiting.insert(at, row);
                    }
                    Err(e) => {
                        stop.store(true, Ordering::Relaxed);
                        state.fail(at, e);
                    }
                }
                state.deliver(&stop);
            });
        }
    });
    match state.into_inner().unwrap_or_else(|poisoned| poisoned.into_inner()).failure {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}
