//! `--method hbm`: multi-term harmonic balance with pseudo-arc-length continuation and
//! stability (the paper's reference, Kim, Rook & Singh 2005), see [`crate::hbm`]. Stability
//! comes from the Floquet multipliers of the monodromy matrix that the exact solver computes
//! from the orbit's state.

use super::group::{Config, Group};
use super::settings::{Kind, Settings, Spec};
use super::{Capabilities, Method, MethodInfo, SeriesTrajectory, Trajectory};
use crate::arclength::ContinuationSettings;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::hbm::coverage::{merge_wiggles, once_each, Doubled, Found};
use crate::hbm::Balance;
use crate::linalg::Mat2;
use crate::model::{Model, State};
use crate::response::{Bifurcation, BifurcationKind, Directions, FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::{steady_from_series, Start, SteadyState};
use crate::spectrum::real_fft;
use nalgebra::DVector;
use serde_json::json;

mod branches;

/// The registry entry of the harmonic-balance method.
pub const INFO: MethodInfo = MethodInfo {
    name: "hbm",
    title: "Harmonic balance",
    short: "HBM",
    summary:
        "multi-term harmonic balance (AFT), arc-length continuation, Floquet stability, folds and period doublings",
    specs,
    build,
    hooks: super::Hooks { fit: |_| None, reports: &[super::Report { key: "residual", label: "res" }] },
};

/// The most harmonics a continuation takes: its cost grows as H^3 per point.
pub(crate) const MAX_CONTINUATION_HARMONICS: usize = 256;

pub use super::group::Toggle;

crate::settings_group! {
    /// Multi-term harmonic balance with arc-length continuation and Floquet stability.
    #[derive(Copy)]
    pub struct HbmConfig {
        settings {
            /// Harmonics of the base frequency.
            harmonics: usize = 25, Kind::Int { min: 1, max: 1024 }, "harmonics H of the base frequency w / nu";
            /// The base frequency is w / nu (nu = 2: period-2 orbits).
            nu: u32 = 1, Kind::Int { min: 1, max: 8 }, "base frequency w / nu: 1 period-1, 2 and 3 sub-harmonic";
            /// Time samples per period of the alternating frequency-time scheme.
            samples: usize = 0, Kind::Int { min: 0, max: 65536 },
                "time samples N of the AFT: 0 = 8H, else at least 4H+4, rounded up to a power of two";
            /// Newton's residual, relative to the force scale.
            tolerance: f64 = 1e-11, Kind::Float { min: 1e-15, max: 1e-3, log: true },
                "Newton tolerance on the balance residual";
            /// First arc-length step.
            step: f64 = 0.0, Kind::Float { min: 0.0, max: 10.0, log: false },
                "first arc-length step, dimensionless: x in units of the displacement scale, w of the range (0 = auto: 0.01, or `step_max` where that is shorter)";
            /// Largest arc-length step.
            step_max: f64 = 0.0, Kind::Float { min: 0.0, max: 10.0, log: false },
                "largest arc-length step, dimensionless like `step` (0 = auto: 0.02, or `step` where that is longer; never below `step`)";
            /// Points of a branch at most.
            max_points: usize = 20_000, Kind::Int { min: 10, max: 1_000_000 }, "branch points at most";
            /// Start the branch of twice the period at each period doubling.
            subharmonics: bool = true, Kind::choice::<Toggle>(),
                "at each period doubling, start and follow the branch of twice the period";
            /// The largest distance to an exact orbit that still counts as that orbit.
            check_tolerance: f64 = crate::periodic::DEFAULT_CHECK_TOLERANCE, super::check_tolerance_kind(),
                super::CHECK_TOLERANCE_DESCRIPTION;
        }
    }
}

impl Config for HbmConfig {
    const METHOD: &'static str = "hbm";
}

fn specs() -> Vec<Spec> {
    HbmConfig::group_specs()
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let c = HbmConfig::from_settings(settings)?;
    // Too few samples for the harmonics is refused here, before any work.
    crate::hbm::samples_used(c.harmonics, c.samples)?;
    if c.step > 0.0 && c.step_max > 0.0 && c.step > c.step_max {
        return Err(Error::Input(format!(
            "settings `step` = {} and `step_max` = {} of `hbm`: the first step may not be longer than the largest",
            c.step, c.step_max
        )));
    }
    Ok(Box::new(Hbm { config: c }))
}

/// The harmonic balance method: its configuration, checked when it was built.
#[derive(Clone, Copy)]
struct Hbm {
    config: HbmConfig,
}

impl Hbm {
    /// How its answers are held against the exact flow.
    fn check(&self) -> crate::periodic::CheckSettings {
        crate::periodic::CheckSettings { tolerance: self.config.check_tolerance }
    }
}

/// A solver's error named as harmonic balance's, its kind's prefix once ("solver failed:
/// harmonic balance: ..."); other errors say where they come from themselves.
fn named(error: Error) -> Error {
    match error {
        Error::Solver(m) => Error::Solver(format!("harmonic balance: {m}")),
        e @ Error::NotConverged { .. } => Error::Solver(format!("harmonic balance: {}", e.detail())),
        other => other,
    }
}

/// The Fourier series of a measured orbit at base w / nu, from its samples.
fn orbit_series(state: &SteadyState, nu: u32, harmonics: usize) -> Series {
    let d: Vec<f64> = state.orbit.states.iter().map(|z| z[0]).collect();
    let n = d.len().max(1);
    let window = (n as f64 * state.orbit.dt * state.omega / std::f64::consts::TAU).round() as usize;
    let bins = real_fft(&d);
    let mut series =
        Series { base: state.omega / nu as f64, mean: state.mean, orders: vec![], sine: vec![], cosine: vec![] };
    for k in 1..=harmonics {
        // Frequency k w / nu is bin k window / nu.
        if !(k * window).is_multiple_of(nu as usize) {
            continue;
        }
        let Some(bin) = bins.get(k * window / nu as usize) else { break };
        series.orders.push(k as u32);
        series.cosine.push(2.0 * bin.re / n as f64);
        series.sine.push(-2.0 * bin.im / n as f64);
    }
    series
}

/// Restarts of the continuation at most, to cover what the first branch left of the range.
const RESTARTS: usize = 4;
/// Gaps narrower than this share of the range are said, not restarted in; gaps between two
/// branches climbing poles, narrower than POLE_GAP (one pole climbed from both sides).
const RESTART_GAP: f64 = 1e-3;
const POLE_GAP: f64 = 1e-2;
impl Hbm {
    fn balance(&self, model: &Model) -> Result<Balance> {
        let samples = if self.config.samples == 0 { 8 * self.config.harmonics } else { self.config.samples };
        Balance::new(model, self.config.harmonics, self.config.nu, samples)
    }

    /// The monodromy over nu periods from the orbit's state at t = 0, of the exact flow (the
    /// integrator where the exact solver cannot take the model).
    fn monodromy(&self, model: &Model, series: &Series) -> Option<Mat2> {
        let here = Model { omega: series.base * self.config.nu as f64, ..model.clone() };
        super::monodromy_of(&here, series, self.config.nu)
    }

    /// The solution at w from the exact steady state reached from `initial`: its Fourier
    /// terms are the guess where that motion is periodic. Where it has no period (chaos) its
    /// samples are one arbitrary stretch of it, different at every scale of the model by
    /// rounding: the contact guess goes first there, that stretch only after it. With
    /// `contact_first` (any orbit will do, as for a restart of the continuation) the contact
    /// guess goes first always, and the exact motion is not asked for where it converges.
    fn first_solution(
        &self,
        balance: &mut Balance,
        model: &Model,
        initial: State,
        contact_first: bool,
        control: &Control,
    ) -> Result<(DVector<f64>, usize)> {
        let (omega, tolerance, iterations) = (model.omega, self.config.tolerance, self.newton_iterations());
        let mut from_contact = None;
        if contact_first {
            let contact = balance.contact_guess(omega);
            match balance.refine(contact, omega, tolerance, iterations) {
                Ok(found) => return Ok(found),
                Err(e) => from_contact = Some(e),
            }
        }
        let exact = super::reference_guess(model)?;
        let s = exact.steady(model, &Start { state: initial, ..Start::default() }, control)?;
        let measured = balance.unknowns_from(&orbit_series(&s, self.config.nu, self.config.harmonics), omega);
        if s.period.is_some() && from_contact.is_none() {
            return balance.solve(measured, omega, tolerance, iterations);
        }
        let from_contact = match from_contact {
            Some(e) => e,
            None => {
                let contact = balance.contact_guess(omega);
                match balance.refine(contact, omega, tolerance, iterations) {
                    Ok(found) => return Ok(found),
                    Err(e) => e,
                }
            }
        };
        balance.refine(measured, omega, tolerance, iterations).map_err(|from_motion| {
            Error::Solver(format!(
                "no solution at w = {omega}: from the contact guess, {}; from the exact motion, {}",
                from_contact.detail(),
                from_motion.detail()
            ))
        })
    }

    fn continuation(&self) -> ContinuationSettings {
        let defaults = ContinuationSettings::harmonic_balance();
        // An automatic step keeps to a step set by hand: an automatic first step is no longer
        // than the largest set, an automatic largest step no shorter than the first set.
        let (step, step_max) = (self.config.step, self.config.step_max);
        let max = if step_max > 0.0 { step_max } else { defaults.step_max.max(step) };
        ContinuationSettings {
            step: if step > 0.0 { step } else { defaults.step.min(max) },
            step_max: max,
            tolerance: self.config.tolerance,
            max_points: self.config.max_points,
            ..defaults
        }
    }

    /// Newton iterations at one fixed frequency.
    fn newton_iterations(&self) -> usize {
        ContinuationSettings::harmonic_balance().newton_iterations
    }

    /// The solution at model.omega from `start`; a solver's error says it is harmonic balance's.
    fn solution(&self, model: &Model, start: &Start, control: &Control) -> Result<(Balance, DVector<f64>, usize)> {
        self.solution_here(model, start, control).map_err(named)
    }

    fn solution_here(&self, model: &Model, start: &Start, control: &Control) -> Result<(Balance, DVector<f64>, usize)> {
        let mut balance = self.balance(model)?;
        let guess = match (&start.warm, &start.hint) {
            (Some(w), _) if w.len() == balance.unknowns() => DVector::from_column_slice(w),
            (_, Some(h)) => balance.unknowns_from(h, model.omega),
            _ => {
                let (x, iterations) = self.first_solution(&mut balance, model, start.state, false, control)?;
                return Ok((balance, x, iterations));
            }
        };
        let (x, iterations) = balance.solve(guess, model.omega, self.config.tolerance, self.newton_iterations())?;
        Ok((balance, x, iterations))
    }
}

impl Method for Hbm {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: false, stability: true, full_spectrum: true }
    }

    fn trajectory(&self, model: &Model, initial: State, control: &Control) -> Result<Box<dyn Trajectory>> {
        let (balance, x, _) = self.solution(model, &Start { state: initial, ..Start::default() }, control)?;
        Ok(Box::new(SeriesTrajectory(balance.series(&x, model.omega))))
    }

    fn check_settings(&self) -> crate::periodic::CheckSettings {
        self.check()
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        let (mut balance, x, iterations) = self.solution(model, start, control)?;
        let series = balance.series(&x, model.omega);
        let mut state = steady_from_series(model, INFO.name, &series, self.config.nu);
        crate::periodic::check_steady(model, &mut state, &self.check(), control)?;
        let (r, _) = balance.evaluate(&x, model.omega, false);
        state.warm_start = Some(x.as_slice().to_vec());
        state.details.insert("harmonics".into(), json!(self.config.harmonics));
        state.details.insert("nu".into(), json!(self.config.nu));
        state.details.insert("samples".into(), json!(balance.samples));
        state.details.insert("residual".into(), json!(r.amax()));
        state.details.insert("newton_iterations".into(), json!(iterations));
        Ok(state)
    }

    /// The continuation branch over the range, with stability and bifurcations; the branches
    /// of twice the period are started at the period doublings.
    fn frequency_response(
        &self,
        model: &Model,
        request: &SweepRequest,
        initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Option<Result<FrequencyResponse>> {
        if self.config.harmonics > MAX_CONTINUATION_HARMONICS {
            return Some(Err(Error::Input(format!(
                "harmonic balance: a continuation with harmonics = {} solves {} unknowns at each of hundreds of points; sweeps take harmonics <= {MAX_CONTINUATION_HARMONICS} (`steady` takes up to 1024 at one frequency)",
                self.config.harmonics,
                2 * self.config.harmonics + 1
            ))));
        }
        let run = || -> Result<FrequencyResponse> {
            let (lo, hi) = (request.from.min(request.to), request.from.max(request.to));
            let span = hi - lo;
            let upward = request.directions != Directions::Down;
            let reference = model.displacement_scale();
            let (branches, mut notes) = self.cover(model, (lo, hi), upward, initial, control, sink)?;
            let mut points: Vec<SweepPoint> = Vec::new();
            let mut located: Vec<Found> = Vec::new();
            for t in branches {
                points.extend(t.rows);
                located.extend(merge_wiggles(t.found, 1e-3 * span));
            }
            if self.config.subharmonics {
                let doublings: Vec<Found> =
                    located.iter().filter(|l| l.located.kind == BifurcationKind::PeriodDoubling).cloned().collect();
                let mut covered: Vec<(f64, f64)> = Vec::new();
                for pd in doublings {
                    let w = pd.located.point.omega;
                    if covered.iter().any(|(a, b)| w >= a - 1e-3 * span && w <= b + 1e-3 * span) {
                        continue;
                    }
                    if let Some(Doubled { rows, found, notes: ends }) =
                        self.doubled_branch(model, &pd, (lo, hi), control, sink)?
                    {
                        let (a, b) = rows
                            .iter()
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r.omega), b.max(r.omega)));
                        covered.push((a, b));
                        points.extend(rows);
                        located.extend(merge_wiggles(found, 1e-3 * span));
                        notes.extend(ends);
                    }
                }
            }
            let bifurcations = located
                .into_iter()
                .map(|l| {
                    let (max, min) = l.series.extrema();
                    Bifurcation { kind: l.located.kind, omega: l.located.point.omega, amplitude: 0.5 * (max - min) }
                })
                .collect();
            notes.into_iter().for_each(|n| control.note(format!("harmonic balance: {n}")));
            Ok(FrequencyResponse { points, bifurcations: once_each(bifurcations, span, reference, 1e-4) })
        };
        Some(run().map_err(named))
    }
}
