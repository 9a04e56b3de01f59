//! A gear train's Poincare section (its state at t = 0 mod T, period after period) and its
//! bifurcation diagram (the section after a transient at each frequency of a grid, each
//! continued from the last state of the frequency before), on the train's exact flow, or its
//! integrated one.

use super::steady::{TrainMethod, TrainRun, TrainState};
use super::Train;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::response::{Direction, SweepRequest};
use nalgebra::DVector;

/// How far the state may grow, in units of the train's displacement scale and its rate, before
/// the motion is unbounded.
const GROWTH_LIMIT: f64 = 1e12;

/// The state at t = n T for n = transient + 1 .. transient + count, from `start` at t = 0
/// (rest where None).
pub fn poincare(
    train: &Train,
    start: Option<&TrainState>,
    transient: usize,
    count: usize,
    method: TrainMethod,
    control: &Control,
) -> Result<Vec<TrainState>> {
    let periods = transient.checked_add(count).filter(|p| *p as f64 <= 1e9).ok_or_else(|| {
        Error::Input(format!("the Poincare section: {transient} + {count} periods: at most 1e9 in all"))
    })?;
    train.check_run(train.period() * periods as f64, "the Poincare section (transient + periods)")?;
    let start = start.cloned().unwrap_or_else(|| DVector::zeros(2 * train.coordinates()));
    let mut run = TrainRun::new(train, start, method)?;
    let units = train.units();
    let period = train.period();
    let mut points = Vec::with_capacity(count);
    for n in 1..=periods {
        let z = match run.advance(&[period * n as f64], control) {
            Ok(mut states) => states.pop().unwrap_or_else(|| DVector::zeros(units.len())),
            Err(Error::NotFinite { .. }) => return Err(unbounded(f64::INFINITY, period * n as f64)),
            Err(e) => return Err(e),
        };
        let size = z.component_div(&units).amax();
        if size > GROWTH_LIMIT {
            return Err(unbounded(size, period * n as f64));
        }
        if n > transient {
            points.push(z);
        }
    }
    Ok(points)
}

fn unbounded(size: f64, t: f64) -> Error {
    Error::Unbounded(format!("the train's state reached {size:.3e} times its scale by t = {t:.6}"))
}

/// One frequency of a bifurcation diagram.
#[derive(Debug, Clone)]
pub struct TrainColumn {
    /// w.
    pub omega: f64,
    /// The sweep direction the column was continued in.
    pub direction: Direction,
    /// The sections' states after the transient.
    pub points: Vec<TrainState>,
}

/// The bifurcation diagram of `train` over `request`'s grid (each direction asked), `samples`
/// section points after `transient` periods at each frequency, the first from `start` (rest
/// where None) and each after from the last state of the one before.
pub fn bifurcation(
    train: &Train,
    request: &SweepRequest,
    start: Option<&TrainState>,
    (transient, samples): (usize, usize),
    method: TrainMethod,
    control: &Control,
) -> Result<Vec<TrainColumn>> {
    bifurcation_streamed(train, request, start, (transient, samples), method, control, &|_| {})
}

/// [`bifurcation`], each column handed to `column` as it is done (the two directions run at
/// the same time, so their columns interleave).
pub fn bifurcation_streamed(
    train: &Train,
    request: &SweepRequest,
    start: Option<&TrainState>,
    (transient, samples): (usize, usize),
    method: TrainMethod,
    control: &Control,
    column: &(dyn Fn(&TrainColumn) + Sync),
) -> Result<Vec<TrainColumn>> {
    request.validate()?;
    let grid = request.grid();
    let directions = request.directions.list();
    // Refused before any work: the slowest frequency's run times every column.
    let mut slowest = train.clone();
    slowest.omega = grid.iter().copied().fold(f64::INFINITY, f64::min);
    let columns = (grid.len() * directions.len()) as f64;
    slowest.check_run(slowest.period() * columns * (transient + samples) as f64, "the bifurcation diagram")?;
    control.set_total(grid.len() * directions.len());
    let one_way = |direction: Direction| -> Result<Vec<TrainColumn>> {
        let omegas: Vec<f64> = match direction {
            Direction::Up => grid.clone(),
            Direction::Down => grid.iter().rev().copied().collect(),
        };
        let mut out = Vec::with_capacity(omegas.len());
        let mut last = start.cloned();
        for omega in omegas {
            control.check()?;
            let mut here = train.clone();
            here.omega = omega;
            let points = poincare(&here, last.as_ref(), transient, samples, method, control)?;
            last = points.last().cloned();
            let done = TrainColumn { omega, direction, points };
            column(&done);
            out.push(done);
            control.advance(1);
        }
        Ok(out)
    };
    request.directions.each(one_way)
}

/// Samples an excitation period of a spectrum's record.
const SPECTRUM_SAMPLES: usize = 256;

/// Excitation periods of the record of motion with no period.
const SPECTRUM_PERIODS: u32 = 64;

/// The lines of clearance `clearance`'s u (0-based) on a steady state of `train`: its orbit's
/// own periods sampled whole (exact lines, no window), or 64 periods under a Hann window where
/// it has no period.
pub fn spectrum(
    train: &Train,
    found: &super::steady::TrainSteady,
    clearance: usize,
    method: TrainMethod,
    control: &Control,
) -> Result<crate::spectrum::Spectrum> {
    use crate::spectrum::{spectrum, Window};
    if clearance >= train.clearances.len() {
        return Err(Error::Input(format!("clearance {}: the train has {}", clearance + 1, train.clearances.len())));
    }
    let (periods, window) = match found.period {
        Some(p) => (p, Window::Rectangular),
        None => (SPECTRUM_PERIODS, Window::Hann),
    };
    let count = SPECTRUM_SAMPLES * periods as usize;
    let span = train.period() * periods as f64;
    let dt = span / count as f64;
    let times: Vec<f64> = (1..=count).map(|i| if i == count { span } else { dt * i as f64 }).collect();
    let mut run = TrainRun::new(train, TrainState::from_column_slice(&found.final_state), method)?;
    // The record from t = 0: the start, then the samples up to one step short of the span.
    let mut states = vec![TrainState::from_column_slice(&found.final_state)];
    states.extend(run.advance(&times, control)?);
    states.truncate(count);
    let u: Vec<f64> = states.iter().map(|z| train.gap(clearance, z).0).collect();
    Ok(spectrum(&u, dt, window))
}
