//! Maps of a train: its steady state over a grid of two of its keys (`omega`,
//! `clearance.2.drive_clearance`, `gear.idler.inertia`, ...), each row a sweep along x
//! continued cell to cell, on the same rows and parallel schedule as a gear pair's map
//! ([`crate::map`]). Each cell's columns are measures of the whole motion (period, stability)
//! or of one clearance (`u2_amplitude`).
//!
//! ```
//! use backlash::map::{Column, MapPoint, Measure};
//! use backlash::train::{file, map::{self, TrainMapSpec}, solver::TrainSolver};
//! use backlash::Control;
//! let preset = file::find("idler_train", None)?.expect("a built-in train");
//! let x = TrainMapSpec::axis(&preset, "omega=0.8:1.0:3")?;
//! let y = TrainMapSpec::axis(&preset, "mesh.2.half_backlash=0.05:0.1:2")?;
//! let spec = TrainMapSpec::new(x, y);
//! let row = map::row(&preset, &TrainSolver::default(), &spec, 1, &Control::new())?;
//! assert_eq!((row.y, row.cells.len()), (0.1, 3));
//! let amplitude = Column { measure: Measure::Amplitude, clearance: Some(1) };
//! assert!(row.cells.iter().all(|c| c.steady.as_ref().is_ok_and(|s| s.reading(amplitude).is_some())));
//! # Ok::<(), backlash::Error>(())
//! ```

use super::file::TrainPreset;
use super::solver::TrainSolver;
use super::steady::{steady_from, TrainState, TrainSteady};
use crate::control::Control;
use crate::error::{number, Error, Result};
use crate::map::{Axis, Column, MapCell, MapPoint, MapProblem, MapRow, Measure, Reading, Solved};
use crate::response::Direction;
use crate::solution::Stability;

/// What a train's map computes: the two axes (keys of the preset), the direction of each
/// row's sweep along x, and the state each row starts from.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainMapSpec {
    /// The horizontal axis, swept along each row.
    pub x: Axis,
    /// The vertical axis, one row per value.
    pub y: Axis,
    /// The direction of each row's sweep along x.
    pub direction: Direction,
    /// The state (q, q') at t = 0 each row starts from; rest where None.
    pub initial: Option<TrainState>,
}

impl TrainMapSpec {
    /// Rows swept up along x from rest.
    pub fn new(x: Axis, y: Axis) -> TrainMapSpec {
        TrainMapSpec { x, y, direction: Direction::Up, initial: None }
    }

    /// `KEY=FROM:TO:POINTS` over a key of `preset` (as `--set` takes it).
    pub fn axis(preset: &TrainPreset, text: &str) -> Result<Axis> {
        Axis::parse_with(text, &|key| preset.get(key).map(|_| key.to_string()))
    }

    /// Checks everything before any work: each axis, that the two set different scalars,
    /// the initial state, every axis's ends and the grid's corners on `preset`. One line
    /// naming the axis, the value and what is allowed.
    pub fn validate(&self, preset: &TrainPreset) -> Result<()> {
        preset.train.validate()?;
        self.x.check("x")?;
        self.y.check("y")?;
        for (name, axis) in [("x", &self.x), ("y", &self.y)] {
            for v in [axis.from, axis.to] {
                let mut here = preset.clone();
                here.set(&axis.key, v)
                    .map_err(|e| Error::Input(format!("map {name} axis {}: the value {}: {e}", axis.key, number(v))))?;
            }
        }
        let same = || {
            Error::Input(format!(
                "map: x ({}) and y ({}) set the same scalar; a map needs two different ones",
                self.x.key, self.y.key
            ))
        };
        if self.x.key == self.y.key {
            return Err(same());
        }
        if let Some(z) = &self.initial {
            let size = 2 * preset.train.coordinates();
            if z.len() != size || !z.iter().all(|v| v.is_finite()) {
                return Err(Error::Input(format!(
                    "map initial state: {} finite numbers (q1..qn, then v1..vn) where the train takes {size}",
                    z.len()
                )));
            }
        }
        // y untouched by x at both ends of x: a matrix entry and its mirror are one scalar.
        for x in [self.x.from, self.x.to] {
            let here = self.cell(preset, x, self.y.from);
            if here.is_ok_and(|h| h.get(&self.y.key).is_ok_and(|y| y != self.y.from)) {
                return Err(same());
            }
        }
        crate::map::corners(&self.x, &self.y, &mut |x, y| {
            let here = self.cell(preset, x, y)?;
            Ok(here.train.check_run(here.train.period(), "one excitation period"))
        })
    }

    /// The preset of one cell: y set first, then x.
    fn cell(&self, preset: &TrainPreset, x: f64, y: f64) -> Result<TrainPreset> {
        let mut here = preset.clone();
        here.set(&self.y.key, y)?;
        here.set(&self.x.key, x)?;
        Ok(here)
    }
}

/// Where a cell of a train's map starts: the state and the method's own unknowns the row's
/// previous cell ended in (harmonic balance's coefficients), or the row's initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainStart {
    /// The state (q, q') at t = 0; rest where None.
    pub state: Option<TrainState>,
    /// Harmonic balance's coefficients of the previous cell.
    pub warm: Option<Vec<f64>>,
    /// The previous cell's orbit (shot at first) rather than a cold start.
    pub continued: bool,
}

/// A train's map: the preset, the solver and the grid.
pub struct TrainMap<'a> {
    /// The train as the preset writes it (its builder's keys set through it).
    pub preset: &'a TrainPreset,
    /// The method and search of every cell.
    pub solver: &'a TrainSolver,
    /// The grid.
    pub spec: &'a TrainMapSpec,
}

impl MapProblem for TrainMap<'_> {
    type Point = TrainSteady;
    type Start = TrainStart;

    fn grid(&self) -> (&Axis, &Axis, Direction) {
        (&self.spec.x, &self.spec.y, self.spec.direction)
    }

    fn validate(&self) -> Result<()> {
        self.solver.search.validate()?;
        self.spec.validate(self.preset)
    }

    fn cold(&self) -> TrainStart {
        TrainStart { state: self.spec.initial.clone(), warm: None, continued: false }
    }

    fn solve(&self, x: f64, y: f64, start: &TrainStart, control: &Control) -> Result<Solved<Self>> {
        let here = self.spec.cell(self.preset, x, y)?;
        let found = steady_from(
            &here.train,
            start.state.as_ref(),
            start.warm.as_deref(),
            start.continued,
            self.solver,
            control,
        );
        Ok(match found {
            Ok(s) => {
                let next = TrainStart {
                    state: Some(TrainState::from_column_slice(&s.final_state)),
                    warm: s.warm_start.clone(),
                    continued: true,
                };
                Ok((s, Some(next)))
            }
            // Its own regime, as a gear pair's: drawn and keyed as such, and the row goes on
            // from the cold start.
            Err(e) if e.is_unbounded() => Ok((TrainSteady::unbounded(&here.train), None)),
            Err(e) => Err(e),
        })
    }
}

/// The row `index` of a train's map (see [`crate::map::row`]): a sweep along x at that y.
/// Check the spec once with [`TrainMapSpec::validate`] first.
pub fn row(
    preset: &TrainPreset,
    solver: &TrainSolver,
    spec: &TrainMapSpec,
    index: usize,
    control: &Control,
) -> Result<MapRow<TrainSteady>> {
    spec.x.check("x")?;
    let mut cells: Vec<Option<MapCell<TrainSteady>>> = vec![None; spec.x.points];
    let problem = TrainMap { preset, solver, spec };
    let y = crate::map::row_cells_of(&problem, index, control, &mut |i, cell| {
        cells[i] = Some(cell);
        Ok(())
    })?;
    Ok(MapRow { index, y, cells: cells.into_iter().flatten().collect() })
}

impl MapPoint for TrainSteady {
    fn reading(&self, column: Column) -> Option<Reading> {
        let number = |v: f64| v.is_finite().then_some(Reading::Number(v));
        let Some(j) = column.clearance else {
            return match column.measure {
                Measure::Period => self.period.map(Reading::Period),
                Measure::Stability => self.stability.map(Reading::Stability),
                // As a gear pair's: none where neutral.
                Measure::Stable => match self.stability? {
                    Stability::Stable => Some(Reading::Flag(true)),
                    Stability::Unstable => Some(Reading::Flag(false)),
                    Stability::Neutral => None,
                },
                Measure::Lyapunov => number(self.lyapunov_exponent?),
                _ => None,
            };
        };
        let c = self.clearances.get(j)?;
        let r = &c.rattle;
        match column.measure {
            Measure::Amplitude => number(c.amplitude),
            Measure::Max => number(c.max),
            Measure::Min => number(c.min),
            Measure::Mean => number(c.mean),
            Measure::ImpactsDrive => number(r.impacts_drive),
            Measure::ImpactsBack => number(r.impacts_back),
            Measure::ClearanceFraction => number(r.clearance_fraction),
            Measure::ImpactVelocityMax => number(r.impact_velocity_max),
            Measure::Regime => Some(Reading::Regime(r.regime)),
            _ => None,
        }
    }
}
