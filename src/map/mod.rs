//! Parameter maps: the steady state over a grid of two model parameters, x and y. Each row
//! (one y value) is a sweep along x, every step continued from the state the previous one
//! ended in (as a frequency sweep is, so a row shows the jumps a rig would). A row depends on
//! its own inputs only, so rows can run in any order, in parallel or on different machines
//! ([`Shard`]), and give the same numbers.
//!
//! ```
//! use backlash::map::{self, Axis, MapSpec};
//! use backlash::{methods, Control, Model};
//! let model = Model::default().with_half_backlash(0.1);
//! let spec = MapSpec::new(Axis::new("omega", 0.6, 1.0, 3)?, Axis::new("Fm", 0.0, 0.01, 2)?);
//! spec.validate(&model)?;
//! let exact = methods::build_with("exact", &[])?;
//! let row = map::row(&model, exact.as_ref(), &spec, 1, &Control::new())?;
//! assert_eq!((row.y, row.cells.len()), (0.01, 3));
//! assert!(row.cells.iter().all(|c| c.steady.is_ok()));
//! # Ok::<(), backlash::Error>(())
//! ```

use crate::control::Control;
use crate::error::{number, Error, Result};
use crate::methods::Method;
use crate::model::{parameter, Model, State};
use crate::response::{Curve, Direction, SweepPoint};
use crate::solution::Start;

mod column;
mod measure;
mod problem;
mod rows;
pub use column::{Column, MapPoint, Reading};
pub use measure::{regime_code, stability_code, Measure};
pub use problem::{row_cells_of, MapProblem, Solved};
pub use rows::{rows, rows_of, rows_streamed, rows_streamed_of, MapRowSink, StreamSink};

/// Points on one axis at most (as a sweep).
pub(crate) const MAX_AXIS_POINTS: usize = 1_000_000;

/// One axis of a map: a model parameter (a key of [`crate::model::PARAMETERS`]) at `points`
/// evenly spaced values from `from` to `to`.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The parameter's key (a symbol given to [`Axis::new`] becomes its key; a train's keys
    /// are its preset's, as `clearance.2.drive_clearance`).
    pub key: String,
    /// The first value.
    pub from: f64,
    /// The last value.
    pub to: f64,
    /// The number of values, ends included.
    pub points: usize,
}

impl Axis {
    /// An axis over the parameter `key` (its key or the paper's symbol).
    pub fn new(key: &str, from: f64, to: f64, points: usize) -> Result<Axis> {
        Ok(Axis { key: parameter(key)?.key.to_string(), from, to, points })
    }

    /// `KEY=FROM:TO:POINTS` (or `KEY:FROM:TO:POINTS`), as `--x omega=0.2:2:200` is written,
    /// over a gear pair's parameters.
    pub fn parse(text: &str) -> Result<Axis> {
        Axis::parse_with(text, &|key| Ok(parameter(key)?.key.to_string()))
    }

    /// [`Axis::parse`] with the key checked and spelled by `key` (a train's keys).
    pub fn parse_with(text: &str, resolve: &dyn Fn(&str) -> Result<String>) -> Result<Axis> {
        let parts: Vec<&str> = match text.split_once('=') {
            Some((key, range)) => std::iter::once(key).chain(range.split(':')).collect(),
            None => text.split(':').collect(),
        };
        let [key, from, to, points] = parts[..] else {
            return Err(Error::Input(format!("`{text}`: expected KEY=FROM:TO:POINTS (as omega=0.2:2:200)")));
        };
        let value = |what: &str, v: &str| {
            v.trim().parse::<f64>().map_err(|_| Error::Input(format!("`{text}`: {what} `{v}` is not a number")))
        };
        let points = points
            .trim()
            .parse()
            .map_err(|_| Error::Input(format!("`{text}`: points `{points}` is not a whole number")))?;
        Ok(Axis { key: resolve(key.trim())?, from: value("from", from)?, to: value("to", to)?, points })
    }

    /// The values in increasing order, spaced as a sweep's frequencies are.
    pub fn values(&self) -> Vec<f64> {
        (0..self.points).map(|i| self.value(i)).collect()
    }

    /// The value at place i of [`Axis::values`].
    pub fn value(&self, i: usize) -> f64 {
        if self.points == 1 {
            return self.from;
        }
        self.from + (self.to - self.from) * i as f64 / (self.points - 1) as f64
    }

    /// The place of the value nearest `v` (the ends for values beyond them).
    pub fn nearest(&self, v: f64) -> usize {
        let steps = (self.points.max(2) - 1) as f64;
        let t = if self.to != self.from { (v - self.from) / (self.to - self.from) } else { 0.0 };
        if t.is_nan() {
            return 0;
        }
        ((t * steps).round().max(0.0) as usize).min(self.points.max(1) - 1)
    }

    /// The range and count on their own; `name` (x or y) starts the message.
    pub(crate) fn check(&self, name: &str) -> Result<()> {
        let shown = format!("map {name} axis {}={}:{}:{}", self.key, self.from, self.to, self.points);
        if !(1..=MAX_AXIS_POINTS).contains(&self.points) {
            return Err(Error::Input(format!("{shown}: points must be from 1 to {MAX_AXIS_POINTS}")));
        }
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err(Error::Input(format!("{shown}: the range must be finite")));
        }
        let ordered = if self.points == 1 { self.from == self.to } else { self.from < self.to };
        if !ordered {
            return Err(Error::Input(format!(
                "{shown}: from must be less than to (equal for one point); the sweep direction along x is its own setting"
            )));
        }
        Ok(())
    }
}

/// `KEY=FROM:TO:POINTS` with the numbers in their shortest round-trip form (what
/// [`Axis::parse`] reads back to the same axis).
impl std::fmt::Display for Axis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={:?}:{:?}:{}", self.key, self.from, self.to, self.points)
    }
}

/// What a map computes: the two axes, the direction of each row's sweep along x, and the state
/// at t = 0 each row starts from.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The horizontal axis, swept along each row.
    pub x: Axis,
    /// The vertical axis, one row per value.
    pub y: Axis,
    /// The direction of each row's sweep along x.
    pub direction: Direction,
    /// The state (d, d') at t = 0 each row starts from.
    pub initial: State,
}

impl MapSpec {
    /// Rows swept up along x from rest.
    pub fn new(x: Axis, y: Axis) -> MapSpec {
        MapSpec { x, y, direction: Direction::Up, initial: [0.0, 0.0] }
    }

    /// The number of rows (y values).
    pub fn rows(&self) -> usize {
        self.y.points
    }

    /// Checks everything before any work: each axis, that the two are different parameters,
    /// that every value of each is allowed for `model`, and the corners of the grid together.
    /// The error is one line naming the axis, the value and what is allowed.
    pub fn validate(&self, model: &Model) -> Result<()> {
        model.validate()?;
        self.x.check("x")?;
        self.y.check("y")?;
        let both =
            |a: &str, b: &str| [a, b].contains(&"half_backlash") && [a, b].iter().any(|k| k.ends_with("_clearance"));
        if self.x.key == self.y.key || both(&self.x.key, &self.y.key) {
            return Err(Error::Input(format!(
                "map: x ({}) and y ({}) set the same parameter; a map needs two different ones",
                self.x.key, self.y.key
            )));
        }
        model.check_state(self.initial, "map initial state")?;
        for (name, axis) in [("x", &self.x), ("y", &self.y)] {
            // Integer parameters need every value checked; the others are intervals.
            let values = if parameter(&axis.key)?.step == 1.0 { axis.values() } else { vec![axis.from, axis.to] };
            for v in values {
                model
                    .clone()
                    .set(&axis.key, v)
                    .map_err(|e| Error::Input(format!("map {name} axis {}: the value {}: {e}", axis.key, number(v))))?;
            }
        }
        corners(&self.x, &self.y, &mut |x, y| {
            let here = self.cell_model(model, x, y)?;
            Ok(here.check_run(here.period(), "one excitation period"))
        })
    }

    /// The model of one cell: y set first, then x.
    fn cell_model(&self, model: &Model, x: f64, y: f64) -> Result<Model> {
        let mut here = model.clone();
        here.set(&self.y.key, y)?;
        here.set(&self.x.key, x)?;
        Ok(here)
    }
}

/// Checks the grid's four corners: `cell(x, y)` refuses a corner's model (the map is refused
/// with its error) or says whether one period runs there. A corner the solvers cannot run (too
/// many oscillations a period) may be one cell of an edge; where all four cannot, every cell
/// between cannot either, and the map is refused with the first one's reason.
pub(crate) fn corners(x: &Axis, y: &Axis, cell: &mut dyn FnMut(f64, f64) -> Result<Result<()>>) -> Result<()> {
    let mut runnable = None;
    for vx in [x.from, x.to] {
        for vy in [y.from, y.to] {
            let at = |e: Error| {
                Error::Input(format!("map: the cell {} = {}, {} = {}: {e}", x.key, number(vx), y.key, number(vy)))
            };
            match cell(vx, vy).map_err(at)? {
                Ok(()) => runnable = Some(Ok(())),
                Err(e) => {
                    runnable.get_or_insert(Err(at(e)));
                }
            }
        }
    }
    runnable.unwrap_or(Ok(()))
}

/// One cell: the x value and the steady state there (a gear pair's [`SweepPoint`], a
/// train's steady state), or the solver's error.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCell<P = SweepPoint> {
    /// The cell's x value.
    pub x: f64,
    /// The steady state, or why the method found none (the sweep goes on from the initial
    /// state after a failed cell).
    pub steady: std::result::Result<P, String>,
}

/// One row of a map: the y value and its cells in increasing x, whatever the direction.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRow<P = SweepPoint> {
    /// The row's place on the y axis, 0-based.
    pub index: usize,
    /// The row's y value.
    pub y: f64,
    /// The row's cells in increasing x.
    pub cells: Vec<MapCell<P>>,
}

/// A gear pair's map: its model, the method and the grid ([`rows_streamed_of`] of it is
/// [`rows_streamed`]).
pub struct PairMap<'a> {
    /// The model every cell starts from.
    pub model: &'a Model,
    /// The method of every cell.
    pub method: &'a dyn Method,
    /// The grid.
    pub spec: &'a MapSpec,
}

impl MapProblem for PairMap<'_> {
    type Point = SweepPoint;
    type Start = Start;

    fn grid(&self) -> (&Axis, &Axis, Direction) {
        (&self.spec.x, &self.spec.y, self.spec.direction)
    }

    fn validate(&self) -> Result<()> {
        self.spec.validate(self.model)
    }

    fn cold(&self) -> Start {
        Start { state: self.spec.initial, ..Start::default() }
    }

    fn solve(&self, x: f64, y: f64, start: &Start, control: &Control) -> Result<Solved<Self>> {
        let here = self.spec.cell_model(self.model, x, y)?;
        let curve = Curve::Sweep(self.spec.direction);
        Ok(match self.method.steady(&here, start, control) {
            Ok(state) => {
                let point = SweepPoint::from_steady(&state, curve);
                let next = Start { state: state.final_state, warm: state.warm_start, continued: true, hint: None };
                Ok((point, Some(next)))
            }
            // Its own regime: drawn and keyed as such, and the row goes on from the start.
            Err(e) if e.is_unbounded() => Ok((SweepPoint::unbounded(&here, curve), None)),
            Err(e) => Err(e),
        })
    }
}

/// The row `index` of the map: a sweep along x at the y value of that index, started from
/// `spec.initial` and continued cell to cell. The control's progress advances one per cell.
/// Check the spec once with [`MapSpec::validate`] first (a cell whose model is refused ends
/// the row with that error).
pub fn row(model: &Model, method: &dyn Method, spec: &MapSpec, index: usize, control: &Control) -> Result<MapRow> {
    spec.x.check("x")?;
    let mut cells: Vec<Option<MapCell>> = vec![None; spec.x.points];
    let y = row_cells(model, method, spec, index, control, &mut |i, cell| {
        cells[i] = Some(cell);
        Ok(())
    })?;
    Ok(MapRow { index, y, cells: cells.into_iter().flatten().collect() })
}

/// The row `index` as [`row`] computes it, each cell handed to `cell` as soon as it is
/// computed (with its place in increasing x), in the sweep's order: decreasing x for
/// [`Direction::Down`]. Nothing of the row is held, so memory does not grow with its length.
/// Returns the row's y.
pub fn row_cells(
    model: &Model,
    method: &dyn Method,
    spec: &MapSpec,
    index: usize,
    control: &Control,
    cell: &mut dyn FnMut(usize, MapCell) -> Result<()>,
) -> Result<f64> {
    row_cells_of(&PairMap { model, method, spec }, index, control, cell)
}

/// Which rows a shard of a map holds: shard `index` of `count` (1-based, as in `3/8`) takes
/// every `count`-th row starting from row `index - 1`, so the shards of a map cost about the
/// same.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// The shard's number, 1-based.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole map as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// `K/N`, 1 <= K <= N.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = || Error::Input(format!("shard `{text}`: expected K/N with 1 <= K <= N (as 3/8)"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        let shard = Shard { index, count };
        if !(1..=count).contains(&index) {
            return Err(bad());
        }
        Ok(shard)
    }

    /// The rows of this shard in a map of `rows` rows; a shard with none is refused.
    pub fn rows(self, rows: usize) -> Result<Vec<usize>> {
        if !(1..=self.count).contains(&self.index) {
            return Err(Error::Input(format!("shard {self}: expected K/N with 1 <= K <= N (as 3/8)")));
        }
        if self.count > rows {
            return Err(Error::Input(format!(
                "shard {self}: the map has {rows} rows, so at most {rows} shards; shard {} would hold none",
                self.count
            )));
        }
        Ok((self.index - 1..rows).step_by(self.count).collect())
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::build_with;

    fn spec() -> MapSpec {
        MapSpec::new(Axis::new("omega", 0.5, 1.0, 4).unwrap(), Axis::new("Fm", 0.0, 0.02, 3).unwrap())
    }

    #[test]
    fn bad_inputs_are_refused_with_what_is_allowed() {
        let model = Model::default();
        let cases: Vec<(MapSpec, &str)> = vec![
            (MapSpec { x: Axis { points: 0, ..spec().x }, ..spec() }, "points must be from 1 to 1000000"),
            (MapSpec { x: Axis { from: 1.0, to: 0.5, ..spec().x }, ..spec() }, "from must be less than to"),
            (MapSpec { y: Axis { to: f64::NAN, ..spec().y }, ..spec() }, "finite"),
            (
                MapSpec { x: Axis { from: -0.5, ..spec().x }, ..spec() },
                "`omega` = -0.5 is out of range: allowed from 1e-30 to 1e30",
            ),
            (
                MapSpec { y: Axis::new("b", 0.0, 1.0, 2).unwrap(), x: Axis::new("b+", 0.1, 1.0, 2).unwrap(), ..spec() },
                "the same parameter",
            ),
            (MapSpec { y: Axis::new("z", 1.0, 2.0, 3).unwrap(), ..spec() }, "an integer"),
            (MapSpec { initial: [f64::INFINITY, 0.0], ..spec() }, "initial state"),
        ];
        for (bad, needle) in cases {
            let e = bad.validate(&model).unwrap_err().to_string();
            assert!(e.contains(needle) && !e.contains('\n'), "{needle}: {e}");
        }
        assert!(Axis::new("nonsense", 0.0, 1.0, 2).unwrap_err().to_string().contains("valid keys"));
        spec().validate(&model).unwrap();
    }

    #[test]
    fn shards_cover_every_row_once() {
        let mut seen = vec![0; 10];
        for k in 1..=3 {
            for r in (Shard { index: k, count: 3 }).rows(10).unwrap() {
                seen[r] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n == 1), "{seen:?}");
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        for bad in ["0/3", "4/3", "1", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        assert!(Shard { index: 1, count: 11 }.rows(10).unwrap_err().to_string().contains("at most 10 shards"));
    }

    /// A row along omega is the up sweep at that y, to the bit; rows come out in the order
    /// asked whatever order they finish in.
    #[test]
    fn a_row_is_a_sweep_and_rows_come_in_order() {
        let model = Model::default().with_half_backlash(0.1);
        let method = build_with("exact", &[]).unwrap();
        let spec = spec();
        let one = row(&model, method.as_ref(), &spec, 2, &Control::new()).unwrap();
        let here = Model { mean_force: 0.02, ..model.clone() };
        let request = crate::response::SweepRequest {
            from: 0.5,
            to: 1.0,
            points: 4,
            directions: crate::response::Directions::Up,
        };
        let swept =
            crate::sweep::sweep(method.as_ref(), &here, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
        let cells: Vec<SweepPoint> = one.cells.iter().map(|c| c.steady.clone().unwrap()).collect();
        assert_eq!(cells, swept.points);
        let mut got = Vec::new();
        let control = Control::new();
        rows(&model, method.as_ref(), &spec, &[2, 0, 1], &control, &mut |r| {
            got.push(r);
            Ok(())
        })
        .unwrap();
        assert_eq!(got.iter().map(|r| r.index).collect::<Vec<_>>(), [2, 0, 1]);
        assert_eq!(got[0], one);
        assert_eq!(control.progress(), (12, 12));
        // A sink that stops ends the work with its error, after the rows before it.
        let mut seen = Vec::new();
        let e = rows(&model, method.as_ref(), &spec, &[0, 1, 2], &Control::new(), &mut |r| {
            seen.push(r.index);
            if seen.len() == 2 {
                Err(Error::Cancelled)
            } else {
                Ok(())
            }
        });
        assert!(e.unwrap_err().is_cancelled());
        assert_eq!(seen, [0, 1]);
        // From a pool thread of a pool of one, as a parallel caller would: no deadlock.
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let mut count = 0;
        pool.install(|| {
            rows(&model, method.as_ref(), &spec, &[0, 1, 2], &Control::new(), &mut |_| {
                count += 1;
                Ok(())
            })
        })
        .unwrap();
        assert_eq!(count, 3);
    }

    #[test]
    fn down_rows_keep_cells_in_increasing_x() {
        let model = Model::default().with_half_backlash(0.1);
        let method = build_with("exact", &[]).unwrap();
        let spec = MapSpec { direction: Direction::Down, ..spec() };
        let r = row(&model, method.as_ref(), &spec, 0, &Control::new()).unwrap();
        let xs: Vec<f64> = r.cells.iter().map(|c| c.x).collect();
        assert_eq!(xs, spec.x.values());
        assert!(r.cells.iter().all(|c| c.steady.as_ref().unwrap().curve == Curve::DOWN));
        assert!(row(&model, method.as_ref(), &spec, 3, &Control::new()).is_err());
    }
}
