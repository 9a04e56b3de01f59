//! Frequency sweeps: the steady state at N frequencies, each step starting from the state
//! the previous one ended in, so jumps and hysteresis appear as on a real rig. The up and
//! down sweeps run in parallel.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::Method;
use crate::model::{Model, State};
use crate::steady::{Start, SteadyState};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// A sweep of increasing frequency.
    Up,
    /// A sweep of decreasing frequency.
    Down,
    /// A continuation branch (harmonic balance), in arc-length order.
    Branch,
    /// A closed-form branch in phase with the force (perturbation, A > 0).
    InPhase,
    /// A closed-form branch out of phase with the force (perturbation, A < 0).
    OutOfPhase,
}

impl Direction {
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
            Direction::Branch => "branch",
            Direction::InPhase => "in_phase",
            Direction::OutOfPhase => "out_of_phase",
        }
    }
}

/// Which sweeps to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Directions {
    Up,
    Down,
    Both,
}

impl std::str::FromStr for Directions {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "up" => Ok(Directions::Up),
            "down" => Ok(Directions::Down),
            "both" => Ok(Directions::Both),
            other => Err(Error::Input(format!("unknown direction `{other}`; valid: up, down, both"))),
        }
    }
}

/// A sweep over [from, to] with `points` frequencies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepRequest {
    pub from: f64,
    pub to: f64,
    pub points: usize,
    pub directions: Directions,
}

impl SweepRequest {
    pub fn validate(&self) -> Result<()> {
        let ok = self.from.is_finite() && self.to.is_finite() && self.from > 0.0 && self.to > 0.0;
        if !ok {
            return Err(Error::Input(format!("sweep range {}..{} must be positive and finite", self.from, self.to)));
        }
        if self.points < 1 || self.points > 1_000_000 {
            return Err(Error::Input(format!("sweep points {} must be from 1 to 1000000", self.points)));
        }
        Ok(())
    }

    /// The frequencies in increasing order.
    pub fn grid(&self) -> Vec<f64> {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        if self.points == 1 {
            return vec![lo];
        }
        (0..self.points).map(|i| lo + (hi - lo) * i as f64 / (self.points - 1) as f64).collect()
    }
}

/// One row of a frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    pub omega: f64,
    pub direction: Direction,
    pub amplitude: f64,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    pub rms: f64,
    pub h1: f64,
    pub h2: f64,
    pub h3: f64,
    pub period: Option<u32>,
    pub stable: Option<bool>,
}

impl SweepPoint {
    pub fn from_steady(state: &SteadyState, direction: Direction) -> Self {
        let h = |k: usize| state.harmonics.get(k).map_or(0.0, |l| l.amplitude);
        SweepPoint {
            omega: state.omega,
            direction,
            amplitude: state.amplitude,
            max: state.max,
            min: state.min,
            mean: state.mean,
            rms: state.rms,
            h1: h(0),
            h2: h(1),
            h3: h(2),
            period: state.period,
            stable: state.stable,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationKind {
    /// A Floquet multiplier crosses +1: a turning point of the branch (a jump of a sweep).
    Fold,
    /// A Floquet multiplier crosses -1: a period-2 branch starts.
    PeriodDoubling,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bifurcation {
    pub kind: BifurcationKind,
    pub omega: f64,
    pub amplitude: f64,
}

/// A frequency response: the rows, and the bifurcations a method located.
#[derive(Debug, Clone, Default, Serialize)]
pub struct FrequencyResponse {
    pub points: Vec<SweepPoint>,
    pub bifurcations: Vec<Bifurcation>,
}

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
            _ => Box::new(grid.iter()),
        };
        for &omega in order {
            control.check()?;
            let here = Model { omega, ..model.clone() };
            let state = method.steady(&here, &start, control)?;
            let row = SweepPoint::from_steady(&state, direction);
            sink(&row);
            rows.push(row);
            control.advance(1);
            start = Start { state: state.final_state, warm: state.warm_start, continued: true, hint: None };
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
