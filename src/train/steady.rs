//! A train's steady states, sweeps and runs on its exact flow: the steady-state search of
//! one gear pair ([`crate::methods::shooting::search`]) on the 2n-dimensional state, and each
//! clearance's and coordinate's measures taken from the exact crossing instants and extrema.

use super::Train;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::methods::shooting::{search, Bounded, Outcome, Searched};
use crate::orbit::integrated::IntegratedFlow;
use crate::orbit::piecewise::{PiecewiseFlow, Walk};
use crate::rattle::{Rattle, Regime};
use crate::response::{Direction, SweepRequest};
use crate::solution::{Stability, Verdict};
use crate::space::Space;
use nalgebra::DVector;
use serde::Serialize;

/// A train's state: (q, q'), 2n numbers.
pub type TrainState = DVector<f64>;

/// How far a motion may grow, in units of the train's reach, before it is unbounded.
const GROWTH_LIMIT: f64 = 1e6;

pub(crate) use super::measures::measure;
pub use super::solver::{method_list, search_settings, TrainMethod, TrainSolver, CHEAPEST_FIRST, METHODS};

/// A train and its flow, for the search.
pub(crate) struct TrainSystem<'a> {
    /// The train.
    pub train: &'a Train,
    /// Its flow: exact, or integrated.
    pub flow: Box<dyn Walk + 'a>,
    units: DVector<f64>,
    reach: f64,
}

impl<'a> TrainSystem<'a> {
    /// The exact flow of `train`.
    pub fn new(train: &'a Train) -> Result<Self> {
        Self::with(train, TrainMethod::Exact)
    }

    /// The flow of `train` by `method`.
    pub fn with(train: &'a Train, method: TrainMethod) -> Result<Self> {
        train.validate()?;
        let system = train.system();
        let units = train.units();
        let flow: Box<dyn Walk + 'a> = match method {
            TrainMethod::Exact => Box::new(PiecewiseFlow::new(&system)?),
            TrainMethod::Integration(tolerances) => {
                Box::new(IntegratedFlow::new(&system, tolerances, units.clone(), train.fastest_frequency())?)
            }
            TrainMethod::HarmonicBalance(_) => {
                return Err(Error::Input(
                    "harmonic balance gives a train's periodic orbit as a Fourier series, not a motion from a state: it answers `steady`, `sweep` and `compare`; take --method exact or integration here".into(),
                ))
            }
        };
        Ok(TrainSystem { train, flow, units, reach: train.reach_scale() / train.displacement_scale() })
    }
}

struct TrainGrowth {
    units: DVector<f64>,
    limit: f64,
}

impl Bounded<TrainState> for TrainGrowth {
    fn check(&self, z: &TrainState, t: f64) -> Result<()> {
        let size = z.iter().zip(self.units.iter()).fold(0.0f64, |m, (v, u)| m.max((v / u).abs()));
        if size <= self.limit {
            Ok(())
        } else {
            Err(Error::Unbounded(format!(
                "the train's state reached {size:.3e} times its displacement scale by t = {t:.6}"
            )))
        }
    }

    fn explain(&self, error: Error, t: f64) -> Error {
        match error {
            Error::NotFinite { .. } => Error::Unbounded(format!("the train's numbers overflowed by t = {t:.6}")),
            e => e,
        }
    }
}

impl Searched<TrainState> for TrainSystem<'_> {
    fn flow(&self) -> &dyn Flow<TrainState> {
        &*self.flow
    }

    fn period(&self) -> f64 {
        self.train.period()
    }

    fn units(&self) -> TrainState {
        self.units.clone()
    }

    fn undamped(&self) -> bool {
        self.train.undamped()
    }

    fn growth(&self, start: &TrainState) -> Box<dyn Bounded<TrainState> + '_> {
        let size = start.iter().zip(self.units.iter()).fold(0.0f64, |m, (v, u)| m.max((v / u).abs()));
        Box::new(TrainGrowth { units: self.units.clone(), limit: GROWTH_LIMIT * (1.0 + self.reach).max(size) })
    }

    fn check_run(&self, span: f64, what: &str) -> Result<()> {
        self.train.check_run(span, what)
    }
}

/// One clearance's motion u_j = w_j . q over the measured window.
#[derive(Debug, Clone, Serialize)]
pub struct ClearanceMeasures {
    /// The largest u_j.
    pub max: f64,
    /// The smallest u_j.
    pub min: f64,
    /// (max - min) / 2.
    pub amplitude: f64,
    /// The mean of u_j over the window.
    pub mean: f64,
    /// Impacts each side per excitation period, time in the clearance, impact velocity,
    /// regime.
    pub rattle: Rattle,
}

/// One coordinate's motion q_i over the measured window.
#[derive(Debug, Clone, Serialize)]
pub struct CoordinateMeasures {
    /// Its name.
    pub name: String,
    /// The largest q_i.
    pub max: f64,
    /// The smallest q_i.
    pub min: f64,
    /// (max - min) / 2.
    pub amplitude: f64,
}

/// A train's steady state at one frequency.
#[derive(Debug, Clone, Serialize)]
pub struct TrainSteady {
    /// w, in rad/s.
    pub omega: f64,
    /// The response period in excitation periods, or None (no period found).
    pub period: Option<u32>,
    /// `orbit` where the exact flow closes on itself (Newton's residual within the
    /// tolerance), else the verdict on the motion with no period.
    pub verdict: Verdict,
    /// From the Floquet multipliers, for an orbit.
    pub stability: Option<Stability>,
    /// The 2n Floquet multipliers as [re, im], for an orbit.
    pub floquet_multipliers: Option<Vec<[f64; 2]>>,
    /// The largest Lyapunov exponent (1/s).
    pub lyapunov_exponent: Option<f64>,
    /// Motion that had not settled within the budget.
    pub transient: bool,
    /// Each clearance's measures, in order.
    pub clearances: Vec<ClearanceMeasures>,
    /// Each coordinate's measures, in order.
    pub coordinates: Vec<CoordinateMeasures>,
    /// The state (q, q') at t = 0 on the orbit (at the start of the window otherwise).
    pub final_state: Vec<f64>,
    /// Crossings of a breakpoint over the window.
    pub crossings: usize,
    /// An answer of another flow than the exact one, checked against the exact flow.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_check: Option<super::check::TrainCheck>,
    /// Harmonic balance's harmonics, samples, residual and iterations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance: Option<super::balance::BalanceDetails>,
    /// The method's own unknowns, which a sweep continues from (harmonic balance's
    /// coefficients).
    #[serde(skip)]
    pub warm_start: Option<Vec<f64>>,
}

impl TrainSteady {
    /// Measures with no verdict yet: `aperiodic`, no period, stability or check, which the
    /// method then fills in.
    pub(crate) fn of_measures(
        omega: f64,
        clearances: Vec<ClearanceMeasures>,
        coordinates: Vec<CoordinateMeasures>,
        final_state: Vec<f64>,
        crossings: usize,
    ) -> TrainSteady {
        TrainSteady {
            omega,
            period: None,
            verdict: Verdict::Aperiodic,
            stability: None,
            floquet_multipliers: None,
            lyapunov_exponent: None,
            transient: false,
            clearances,
            coordinates,
            final_state,
            crossings,
            exact_check: None,
            balance: None,
            warm_start: None,
        }
    }
}

impl TrainSteady {
    /// The answer for motion that grows without bound ([`crate::Error::Unbounded`]): every
    /// clearance's regime `unbounded` and every measure not a number (empty in CSV, null in
    /// JSON), no period, stability or exponent (a gear pair's [`crate::response::SweepPoint::unbounded`]).
    pub fn unbounded(train: &Train) -> TrainSteady {
        let nan = f64::NAN;
        let rattle = Rattle {
            impacts_drive: nan,
            impacts_back: nan,
            clearance_fraction: nan,
            impact_velocity_max: nan,
            regime: Regime::Unbounded,
            ..Rattle::default()
        };
        let clearances = (0..train.clearances.len())
            .map(|_| ClearanceMeasures { max: nan, min: nan, amplitude: nan, mean: nan, rattle })
            .collect();
        let coordinates = train
            .names
            .iter()
            .map(|name| CoordinateMeasures { name: name.clone(), max: nan, min: nan, amplitude: nan })
            .collect();
        TrainSteady::of_measures(train.omega, clearances, coordinates, vec![nan; 2 * train.coordinates()], 0)
    }
}

/// The steady state of `train` at its own w from `start` (rest where None;
/// `continued`: a sweep's previous state, shot at first).
pub fn steady(
    train: &Train,
    start: Option<&TrainState>,
    continued: bool,
    solver: &TrainSolver,
    control: &Control,
) -> Result<TrainSteady> {
    steady_from(train, start, None, continued, solver, control)
}

/// [`steady`], harmonic balance continued from `warm` (a sweep's previous coefficients).
pub(crate) fn steady_from(
    train: &Train,
    start: Option<&TrainState>,
    warm: Option<&[f64]>,
    continued: bool,
    solver: &TrainSolver,
    control: &Control,
) -> Result<TrainSteady> {
    solver.search.validate()?;
    if let TrainMethod::HarmonicBalance(config) = &solver.method {
        train.validate()?;
        let start = start.filter(|z| z.len() == 2 * train.coordinates() && z.is_finite());
        return super::balance::steady(train, config, start, warm, control);
    }
    let system = TrainSystem::with(train, solver.method)?;
    let dimension = 2 * train.coordinates();
    let start = match start {
        Some(z) if z.len() == dimension && z.is_finite() => z.clone(),
        Some(z) => {
            return Err(Error::Input(format!(
                "the start has {} numbers (finite: {}); the train's state has {dimension}",
                z.len(),
                z.is_finite()
            )))
        }
        None => DVector::zeros(dimension),
    };
    let mut found = found_by(&system, start, continued, solver, control)?;
    if solver.method != TrainMethod::Exact {
        let settings = crate::periodic::CheckSettings::default();
        found.exact_check = Some(super::check::check(train, &found, &settings, control)?);
    }
    Ok(found)
}

/// The steady state by the system's own flow.
fn found_by(
    system: &TrainSystem,
    start: TrainState,
    continued: bool,
    solver: &TrainSolver,
    control: &Control,
) -> Result<TrainSteady> {
    let train = system.train;
    match search(system, start, continued, &solver.search, control)? {
        Outcome::Periodic { state, period, monodromy } => {
            let mut out = measure(system, &state, period)?;
            out.period = Some(period);
            out.verdict = Verdict::Orbit;
            let multipliers = TrainState::eigenvalues(&monodromy);
            let radius = TrainState::spectral_radius(&monodromy);
            out.stability = Some(Stability::of(radius, train.undamped()));
            out.floquet_multipliers = Some(multipliers);
            out.lyapunov_exponent = Some(radius.ln() / (train.period() * period as f64));
            Ok(out)
        }
        Outcome::NoPeriod { windows, verdict, .. } => {
            let mut out = measure(system, &windows.window.0, windows.sampled)?;
            refuse_drift(system, &windows.window.0, windows.sampled, &out)?;
            out.verdict = verdict;
            out.lyapunov_exponent = Some(windows.mean());
            out.transient = verdict == Verdict::Aperiodic;
            Ok(out)
        }
        Outcome::Undecided(z) => {
            let mut out = measure(system, &z, 1)?;
            out.verdict = Verdict::Aperiodic;
            out.transient = true;
            Ok(out)
        }
    }
}

/// Damped motion that touches no stop over the window is linear: with no period found, its
/// stiffness has a free mode, and a coordinate that runs from one end of its range to the
/// other, a thousand times beyond every breakpoint, drifts without bound along it (a mass with
/// one stop, pushed away from it). Bounded motion with no period does not move like that.
fn refuse_drift(system: &TrainSystem, start: &TrainState, periods: u32, window: &TrainSteady) -> Result<()> {
    let train = system.train;
    if window.crossings > 0 || train.undamped() {
        return Ok(());
    }
    let span = train.period() * periods as f64;
    let end = system.flow.run(0.0, start.clone(), span, &[], false)?.end;
    let far = 1e3 * train.reach_scale();
    for (i, q) in window.coordinates.iter().enumerate() {
        let (range, moved) = (q.max - q.min, end[i] - start[i]);
        if range > far && moved.abs() >= 0.9 * range {
            return Err(Error::Unbounded(format!(
                "{} drifts without bound: it moved by {} over {periods} periods touching no stop (a free mode the forces push)",
                q.name,
                crate::error::number(moved)
            )));
        }
    }
    Ok(())
}

/// One row of a train's sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    /// The sweep's direction.
    pub direction: Direction,
    /// w, in rad/s.
    pub omega: f64,
    /// The steady state, or the one-line reason there is none.
    pub steady: std::result::Result<TrainSteady, String>,
}

/// The sweep of `train` over `request` (its grid, up and or down as asked), each steady
/// state continued from the previous one of its direction; `control` counts the points.
pub fn sweep(train: &Train, request: &SweepRequest, solver: &TrainSolver, control: &Control) -> Result<Vec<SweepRow>> {
    sweep_streamed(train, request, solver, control, &|_| {})
}

/// [`sweep`], each row also handed to `row` as it is found (the two directions' rows
/// interleave where both run).
pub fn sweep_streamed(
    train: &Train,
    request: &SweepRequest,
    solver: &TrainSolver,
    control: &Control,
    row: &(dyn Fn(&SweepRow) + Sync),
) -> Result<Vec<SweepRow>> {
    request.validate()?;
    let grid = request.grid();
    let directions = request.directions.list();
    control.set_total(grid.len() * directions.len());
    let one_way = |direction: Direction| -> Result<Vec<SweepRow>> {
        let omegas: Vec<f64> = match direction {
            Direction::Up => grid.clone(),
            Direction::Down => grid.iter().rev().copied().collect(),
        };
        let mut rows = Vec::with_capacity(omegas.len());
        let mut previous: Option<(TrainState, Option<Vec<f64>>)> = None;
        for omega in omegas {
            control.check()?;
            let mut here = train.clone();
            here.omega = omega;
            let (start, warm) = previous.as_ref().map_or((None, None), |(z, w)| (Some(z), w.as_deref()));
            let steady = match steady_from(&here, start, warm, previous.is_some(), solver, control) {
                Ok(s) => {
                    previous = Some((DVector::from_column_slice(&s.final_state), s.warm_start.clone()));
                    Ok(s)
                }
                Err(e) if e.is_cancelled() => return Err(e),
                Err(e) => {
                    previous = None;
                    Err(e.to_string())
                }
            };
            let found = SweepRow { direction, omega, steady };
            row(&found);
            rows.push(found);
            control.advance(1);
        }
        Ok(rows)
    };
    request.directions.each(one_way)
}

/// A run of a train's flow from a state at t = 0, advanced in pieces (a long time
/// response is written as it is computed, never held whole).
pub struct TrainRun<'a> {
    system: TrainSystem<'a>,
    t: f64,
    z: TrainState,
}

impl<'a> TrainRun<'a> {
    /// The run of `train` from `start` at t = 0 by `method`.
    pub fn new(train: &'a Train, start: TrainState, method: TrainMethod) -> Result<Self> {
        let system = TrainSystem::with(train, method)?;
        train.check_run(train.period(), "the time response")?;
        if start.len() != 2 * train.coordinates() || !start.is_finite() {
            return Err(Error::Input(format!(
                "the start has {} numbers (finite: {}); the train's state has {}",
                start.len(),
                start.is_finite(),
                2 * train.coordinates()
            )));
        }
        Ok(TrainRun { system, t: 0.0, z: start })
    }

    /// The states at `times` (ascending, none before the last time reached); the run goes on
    /// from the last of them.
    pub fn advance(&mut self, times: &[f64], control: &Control) -> Result<Vec<TrainState>> {
        control.check()?;
        let Some(&end) = times.last() else { return Ok(Vec::new()) };
        let run = self.system.flow.run(self.t, self.z.clone(), end, times, false)?;
        (self.t, self.z) = (end, run.end);
        Ok(run.samples)
    }
}
