//! What a map is computed on, apart from how its rows are scheduled: a grid of two keys and a
//! steady state per cell, each row continued cell to cell. A gear pair's map and a train's are
//! two problems of one row loop and one parallel schedule ([`super::rows_streamed_of`]).

use super::{Axis, MapCell};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::response::Direction;

/// A map's problem: the model at each cell of a grid and the method that finds its steady
/// state there.
pub trait MapProblem: Sync {
    /// A cell's steady state.
    type Point: Clone + Send;
    /// What a row carries from one cell to the next (the state, a method's warm start).
    type Start: Clone;

    /// The grid: x (swept along each row), y (one row per value) and the rows' direction.
    fn grid(&self) -> (&Axis, &Axis, Direction);

    /// Checks the whole map before any work, in one line naming the axis and the value.
    fn validate(&self) -> Result<()>;

    /// Where each row starts, and starts again after a failed cell.
    fn cold(&self) -> Self::Start;

    /// The steady state at (x, y) from `start` and where the next cell starts (None: from
    /// [`MapProblem::cold`], as after an unbounded response drawn as its own regime), or why
    /// the method found none there. An error outside ends the row (a cell's model refused,
    /// the work cancelled).
    fn solve(&self, x: f64, y: f64, start: &Self::Start, control: &Control) -> Result<Solved<Self>>;
}

/// A cell's steady state and the next cell's start, or why the method found none.
pub type Solved<P> = std::result::Result<(<P as MapProblem>::Point, Option<<P as MapProblem>::Start>), Error>;

/// The row `index` of `problem`'s map, each cell handed to `cell` as soon as it is computed
/// (with its place in increasing x), in the sweep's order: decreasing x for
/// [`Direction::Down`]. A cell the method fails on holds its error, and the row goes on from
/// the cold start. The control's progress advances one per cell. Returns the row's y.
pub fn row_cells_of<P: MapProblem + ?Sized>(
    problem: &P,
    index: usize,
    control: &Control,
    cell: &mut dyn FnMut(usize, MapCell<P::Point>) -> Result<()>,
) -> Result<f64> {
    let (x_axis, y_axis, direction) = problem.grid();
    // The axes on their own (cheap, every row); the problem's validate checks their values
    // against the model once a map.
    x_axis.check("x")?;
    y_axis.check("y")?;
    if index >= y_axis.points {
        return Err(Error::Input(format!("map row {index}: the map has {} rows, numbered from 0", y_axis.points)));
    }
    let y = y_axis.value(index);
    let n = x_axis.points;
    let mut start = problem.cold();
    for k in 0..n {
        let i = match direction {
            Direction::Up => k,
            Direction::Down => n - 1 - k,
        };
        control.check()?;
        let x = x_axis.value(i);
        let steady = match problem.solve(x, y, &start, control)? {
            Ok((point, next)) => {
                start = next.unwrap_or_else(|| problem.cold());
                Ok(point)
            }
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => {
                start = problem.cold();
                Err(e.to_string())
            }
        };
        cell(i, MapCell { x, steady })?;
        control.advance(1);
    }
    Ok(y)
}
