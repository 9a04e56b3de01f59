//! `--method hbm`: multi-term harmonic balance with pseudo-arc-length continuation and
//! stability (the paper's reference, Kim, Rook & Singh 2005), see [`crate::hbm`]. Stability
//! comes from the Floquet multipliers of the monodromy matrix that the exact solver computes
//! from the orbit's state.

use super::group::{Config, Group};
use super::settings::{Kind, Settings, Spec};
use super::{Capabilities, Method, MethodInfo, SeriesTrajectory, Trajectory};
use crate::arclength::ContinuationSettings;
use crate::arclength::End;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::hbm::continuation::{reason, trace, BranchHooks, BranchPoint, Course, Stop};
use crate::hbm::coverage::{
    interval, merge_wiggles, odd_part_reversed, odd_share, once_each, uncovered, Doubled, Found, Traced,
};
use crate::hbm::Balance;
use crate::linalg::Mat2;
use crate::model::{Model, State};
use crate::response::{Bifurcation, BifurcationKind, Curve, Directions, FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::{steady_from_series, Start, SteadyState};
use crate::spectrum::real_fft;
use nalgebra::DVector;
use serde_json::json;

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

    /// Traces one branch from x0 along `course`, streaming its rows; `stop` (given the last
    /// orbit and the next) may end it early.
    fn branch(
        &self,
        model: &Model,
        x0: DVector<f64>,
        course: Course,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
        stop: Option<Stop>,
    ) -> Result<Traced> {
        let here = Model { omega: course.start, ..model.clone() };
        let mut balance = self.balance(&here)?;
        let shared = self.balance(&here)?;
        let monodromy = |x: &DVector<f64>, omega: f64| self.monodromy(model, &shared.series(x, omega));
        let mut rows = Vec::new();
        let mut path = Vec::new();
        let mut on_point = |p: &BranchPoint| {
            path.push((p.omega, p.x.clone()));
            let row = SweepPoint::from_series(
                model,
                &shared.series(&p.x, p.omega),
                p.omega,
                Curve::Branch,
                self.config.nu,
                p.stability(model.damping == 0.0),
            );
            sink(&row);
            rows.push(row);
        };
        let mut hooks = BranchHooks { monodromy: &monodromy, on_point: &mut on_point, stop };
        let settings = self.continuation();
        let traced = trace(&mut balance, x0, course, &settings, control, &mut hooks)?;
        let found = traced
            .found
            .into_iter()
            .map(|l| Found { series: shared.series(&l.point.x, l.point.omega), located: l })
            .collect();
        Ok(Traced { rows, path, found, ends: vec![traced.end] })
    }

    /// A branch of the excitation period through the orbit at `omega` that the exact solver
    /// settles on from `initial`, traced from there towards increasing w when `upward` (both
    /// ways when None, the rows then in one arc from its low end). A `restart` of the
    /// continuation starts from any orbit there (the contact guess first) and ends where
    /// `restart` holds (on an earlier branch).
    #[allow(clippy::too_many_arguments)]
    fn branch_from(
        &self,
        model: &Model,
        omega: f64,
        upward: Option<bool>,
        (lo, hi): (f64, f64),
        initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
        restart: Option<Stop>,
    ) -> Result<Traced> {
        let here = Model { omega, ..model.clone() };
        let mut balance = self.balance(&here)?;
        let (x0, _) = self.first_solution(&mut balance, &here, initial, restart.is_some(), control)?;
        let stop = restart;
        let course = |upward: bool| Course { start: omega, upward, lo, hi };
        match upward {
            Some(upward) => self.branch(model, x0, course(upward), control, sink, stop),
            None => {
                let quiet = |_: &SweepPoint| {};
                let mut down = self.branch(model, x0.clone(), course(false), control, &quiet, stop)?;
                let up = self.branch(model, x0, course(true), control, &quiet, stop)?;
                down.reverse();
                down.rows.extend(up.rows.into_iter().skip(1));
                down.path.extend(up.path.into_iter().skip(1));
                down.found.extend(up.found);
                down.ends.extend(up.ends);
                down.rows.iter().for_each(sink);
                Ok(down)
            }
        }
    }

    /// The branch of twice the period born at a period doubling: the exact solver settles on
    /// the doubled orbit just past it, harmonic balance with 2 nu converges from there, and the
    /// branch is followed both ways until its sub-harmonic part vanishes (where it rejoins).
    fn doubled_branch(
        &self,
        model: &Model,
        pd: &Found,
        (lo, hi): (f64, f64),
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Result<Option<Doubled>> {
        // Sub-harmonic windows are narrow: small steps on the doubled branch.
        let span = hi - lo;
        let doubled = Hbm {
            config: HbmConfig {
                nu: 2 * self.config.nu,
                harmonics: 2 * self.config.harmonics,
                // Twice the harmonics need twice the samples (0 stays 8H).
                samples: 2 * self.config.samples,
                subharmonics: false,
                step: 2e-4,
                step_max: 2e-3,
                ..self.config
            },
        };
        let z = pd.series.state(0.0);
        let nudge = 1e-3 * (z[0].abs() + model.displacement_scale());
        let exact = super::reference_guess(model)?;
        for side in [1.0, -1.0] {
            let omega = pd.located.point.omega + side * 1e-3 * (hi - lo);
            if omega <= lo || omega >= hi {
                continue;
            }
            let here = Model { omega, ..model.clone() };
            let start = Start { state: [z[0] + nudge, z[1]], ..Start::default() };
            let Ok(s) = exact.steady(&here, &start, control) else { continue };
            if s.period != Some(doubled.config.nu) {
                continue;
            }
            let mut balance = doubled.balance(&here)?;
            let guess = balance.unknowns_from(&orbit_series(&s, doubled.config.nu, doubled.config.harmonics), omega);
            let Ok((x0, _)) = balance.refine(guess, omega, self.config.tolerance, self.newton_iterations()) else {
                continue;
            };
            // No more sub-harmonic than where the branch would stop at once.
            if odd_share(&balance.series(&x0, omega)) < 1e-2 {
                continue;
            }
            // Stop before the pitchfork at the far doubling, where the sub-harmonic part
            // passes through zero: past it the path runs onto the same orbits shifted by one
            // period (odd harmonics negated), the branch a second time.
            let series = |p: &BranchPoint| balance.series(&p.x, p.omega);
            let stop = |a: &BranchPoint, b: &BranchPoint| {
                let (a, b) = (series(a), series(b));
                odd_share(&b) < 1e-2 || odd_part_reversed(&a, &b)
            };
            let quiet = |_: &SweepPoint| {};
            let down_course = Course { start: omega, upward: false, lo, hi };
            let down = doubled.branch(model, x0.clone(), down_course, control, &quiet, Some(&stop))?;
            let up_course = Course { start: omega, upward: true, lo, hi };
            let up = doubled.branch(model, x0, up_course, control, &quiet, Some(&stop))?;
            let ends: Vec<String> = down
                .ends
                .iter()
                .chain(&up.ends)
                .filter_map(reason)
                .map(|r| {
                    format!(
                        "the branch of twice the period from the period doubling at w = {:.6} ends early: {r}",
                        pd.located.point.omega
                    )
                })
                .collect();
            let (mut rows, mut found) = (down.rows, down.found);
            rows.reverse();
            rows.extend(up.rows.into_iter().skip(1));
            found.extend(up.found);
            rows.iter().for_each(sink);
            // A turn at a doubling is that pitchfork, not a fold.
            let near_doubling = |f: &Found| {
                f.located.kind == BifurcationKind::Fold
                    && (rows.first().is_some_and(|r| (r.omega - f.located.point.omega).abs() < 2e-3 * span)
                        || rows.last().is_some_and(|r| (r.omega - f.located.point.omega).abs() < 2e-3 * span))
            };
            found.retain(|f| !near_doubling(f));
            return Ok(Some(Doubled { rows, found, notes: ends }));
        }
        Ok(None)
    }

    /// Branches of the excitation period that cover [lo, hi]: the first from the low end
    /// (the high end unless `upward`) through the orbit the exact solver settles on from
    /// `initial`; where it turns back to its start or ends short of the far end, restarts
    /// from the far end or inside what is left, each ending where it meets an earlier branch.
    /// With them, a note for every part of the range still uncovered, saying why.
    fn cover(
        &self,
        model: &Model,
        (lo, hi): (f64, f64),
        upward: bool,
        initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Result<(Vec<Traced>, Vec<String>)> {
        let span = hi - lo;
        let reference = model.displacement_scale();
        let start = if upward { lo } else { hi };
        let mut branches =
            vec![self.branch_from(model, start, Some(upward), (lo, hi), initial, control, sink, None)?];
        let mut failed: Vec<((f64, f64), String)> = Vec::new();
        // What ended a branch inside the gap (a, b) (an end's own w lies past its last row).
        let ends_in = |branches: &[Traced], (a, b): (f64, f64)| -> Vec<End> {
            let inside = |w: f64| w >= a - 1e-9 * span && w <= b + 1e-9 * span;
            branches
                .iter()
                .flat_map(|t| &t.ends)
                .filter(|e| match e {
                    End::Stalled { at: w, .. } | End::MaxPoints { at: w, .. } | End::Unbounded { at: w, .. } => {
                        inside(*w)
                    }
                    _ => false,
                })
                .cloned()
                .collect()
        };
        // A gap between two climbs of one pole is the pole itself: no restart there unless it
        // is wide (two poles).
        let worth = |branches: &[Traced], (a, b): (f64, f64)| {
            let ends = ends_in(branches, (a, b));
            let pole = ends.len() >= 2 && ends.iter().all(|e| matches!(e, End::Unbounded { .. }));
            b - a > if pole { POLE_GAP } else { RESTART_GAP } * span
        };
        for _ in 0..RESTARTS {
            let covered: Vec<(f64, f64)> = branches.iter().map(Traced::covers).collect();
            let Some(gap) = uncovered(lo, hi, &covered)
                .into_iter()
                .find(|&g| worth(&branches, g) && !failed.iter().any(|(f, _)| *f == g))
            else {
                break;
            };
            let (omega, way) = if gap.1 >= hi {
                (hi, Some(false))
            } else if gap.0 <= lo {
                (lo, Some(true))
            } else {
                (0.5 * (gap.0 + gap.1), None)
            };
            let earlier = &branches;
            let on_earlier = |_: &BranchPoint, p: &BranchPoint| {
                let unit = reference.max(p.x.amax());
                earlier.iter().any(|b| b.holds(p.omega, &p.x, span, unit))
            };
            let quiet = |_: &SweepPoint| {};
            match self.branch_from(model, omega, way, (lo, hi), initial, control, &quiet, Some(&on_earlier)) {
                Ok(mut next) => {
                    // Rows in one line with the previous branch where they can: its end
                    // nearer in w first.
                    let last = branches.last().and_then(|b| b.rows.last()).map_or(omega, |r| r.omega);
                    let edge = |r: Option<&SweepPoint>| r.map_or(omega, |r| r.omega);
                    if (edge(next.rows.last()) - last).abs() < (edge(next.rows.first()) - last).abs() {
                        next.reverse();
                    }
                    next.rows.iter().for_each(sink);
                    branches.push(next);
                }
                Err(Error::Cancelled) => return Err(Error::Cancelled),
                Err(e) => failed.push((gap, format!("no branch could start at w = {omega:.6} ({})", e.detail()))),
            }
        }
        let covered: Vec<(f64, f64)> = branches.iter().map(Traced::covers).collect();
        let notes = uncovered(lo, hi, &covered)
            .into_iter()
            .map(|(a, b)| {
                let mut why: Vec<String> = ends_in(&branches, (a, b)).iter().filter_map(reason).collect();
                why.extend(failed.iter().filter(|(g, _)| g.0 < b && g.1 > a).map(|(_, m)| m.clone()));
                if why.is_empty() {
                    why.push(if worth(&branches, (a, b)) {
                        format!("no branch reaches into it within {RESTARTS} restarts")
                    } else {
                        "no branch reaches into it, and it is narrower than a restart is worth".into()
                    });
                }
                format!("w from {} not covered: {}", interval(a, b), why.join("; "))
            })
            .collect();
        Ok((branches, notes))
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
