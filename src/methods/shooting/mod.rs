//! The steady state of a time-domain method: Newton shooting on the Poincare map with the
//! monodromy matrix, forward running where shooting fails or finds an unstable orbit, the
//! verdict on motion with no period, and the measurements over whole periods of the response.

mod forward;
mod system;
mod windows;

use forward::{Forward, Found, Step};
pub use system::{Bounded, Pair, Searched};
pub use windows::lyapunov_exponent;
use windows::two_windows;
pub use windows::Windows;

use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::linalg::{spectral_radius, Mat2};
use crate::methods::settings::Kind;
use crate::model::{Model, State};
use crate::periodic::{measure_orbit, measure_sampled, own_check};
use crate::solution::{StableOrbit, Start, SteadyState, Verdict};
use crate::space::Space;

crate::settings_group! {
    /// Settings of the steady-state search for time-domain methods (exact, integration): the
    /// knobs `--opt` sets, declared once here, and those it does not reach.
    #[derive(Copy)]
    pub struct SearchSettings {
        settings {
            /// Excitation periods run forward at most.
            max_periods: usize = 4000,
                Kind::Int { min: 1, max: 1_000_000 },
                "excitation periods run forward at most to reach the steady state";
            /// Relative tolerance on the periodic state.
            tolerance: f64 = 1e-11,
                Kind::Float { min: 1e-14, max: 1e-3, log: true },
                "relative tolerance of the periodic state (Newton shooting)";
            /// Largest response period looked for, in excitation periods.
            max_multiple: u32 = 8,
                Kind::Int { min: 1, max: 32 },
                "longest response period looked for, in excitation periods";
            /// How the largest Lyapunov exponent is found.
            lyapunov: Lyapunov = Lyapunov::Floquet,
                Kind::choice::<Lyapunov>(),
                "largest Lyapunov exponent: from the Floquet multipliers where periodic, always by the tangent map, or off";
            /// Excitation periods of a tangent-map run.
            lyapunov_periods: usize = 1000,
                Kind::Int { min: 10, max: 1_000_000 },
                "excitation periods of a tangent-map run";
            /// Periods without a period after which a positive Lyapunov exponent over as many
            /// more ends the search as chaos (0 = always run max_periods).
            chaos_test: usize = 0,
                Kind::Int { min: 0, max: 1_000_000 },
                "periods without a period after which a clearly positive Lyapunov exponent over as many more ends the search as chaos; faster through chaos, but a periodic window reached after a longer chaotic transient is then taken for chaos (0 = off: run max_periods)";
            /// How many times `max_periods` motion with no period may run in all where a stable
            /// orbit was found beside it ([`CHAOS_BUDGET`] at most where none was).
            transient_budget: usize = TRANSIENT_BUDGET,
                Kind::Int { min: 1, max: 1024 },
                "how many times max_periods motion with no period may run in all, its budget doubling, where a stable orbit was found beside it (a long transient onto it); at most 4 times where none was";
        }
        internal {
            /// Newton iterations of one shot at most.
            newton_iterations: usize = 25;
            /// The largest Newton step, relative to 1 + |z| (the Poincare map is only piecewise
            /// smooth).
            newton_step_limit: f64 = 0.5;
            /// Poincare points this close (relative to 1 + |z|) m periods apart make a shot at
            /// period m.
            periodicity_gap: f64 = 1e-4;
            /// A fixed point of P^m repeats after p | m periods when it returns this close.
            minimal_period_gap: f64 = 1e-8;
        }
    }
}

impl SearchSettings {
    /// Checks every knob: those `--opt` sets against the ranges of their specs (declared once,
    /// here), the others against what they mean;
    /// [`find_steady`] calls it before any work. The error names the field, its value and the
    /// range.
    pub fn validate(&self) -> Result<()> {
        use crate::methods::group::Group;
        use crate::methods::settings::{allowed, Spec};
        // Read once: `find_steady` validates at every point of a sweep.
        static SPECS: std::sync::LazyLock<Vec<Spec>> = std::sync::LazyLock::new(SearchSettings::group_specs);
        let specs = &*SPECS;
        let given = [
            ("max_periods", self.max_periods as f64),
            ("tolerance", self.tolerance),
            ("max_multiple", f64::from(self.max_multiple)),
            ("lyapunov_periods", self.lyapunov_periods as f64),
            ("chaos_test", self.chaos_test as f64),
            ("transient_budget", self.transient_budget as f64),
        ];
        for (key, value) in given {
            let Some(spec) = specs.iter().find(|s| s.key == key) else { continue };
            let inside = match spec.kind {
                Kind::Int { min, max } => (min as f64..=max as f64).contains(&value),
                Kind::Float { min, max, .. } => (min..=max).contains(&value),
                Kind::Choice(_) | Kind::IntList { .. } => true,
            };
            if !inside {
                return Err(Error::Input(format!("search settings: {key} = {value}: {}", allowed(&spec.kind))));
            }
        }
        if !(1..=100).contains(&self.newton_iterations) {
            return Err(Error::Input(format!(
                "search settings: newton_iterations = {}: from 1 to 100",
                self.newton_iterations
            )));
        }
        for (key, value) in [
            ("newton_step_limit", self.newton_step_limit),
            ("periodicity_gap", self.periodicity_gap),
            ("minimal_period_gap", self.minimal_period_gap),
        ] {
            if !(value.is_finite() && value > 0.0 && value <= 1.0) {
                return Err(Error::Input(format!("search settings: {key} = {value}: above 0, at most 1")));
            }
        }
        Ok(())
    }
}

crate::choice! {
    /// How `find_steady` reports the largest Lyapunov exponent.
    pub enum Lyapunov {
        /// Periodic orbits from their Floquet multipliers, other motion by a tangent-map run.
        Floquet => "floquet",
        /// Always by a tangent-map run (an independent check on periodic orbits).
        Tangent => "tangent",
        /// Not computed.
        Off => "off",
    }
}

pub use crate::periodic::LONG_MULTIPLE;

/// The longest period Newton shoots at from points of a motion with no period, looking for a
/// stable orbit it may be a transient onto (free_play at w = 1.37 wanders chaotically for
/// hundreds to thousands of periods, as rounding has it, before a stable period-2 orbit).
pub const SHOT_MULTIPLE: u32 = 8;

/// Points of the run Newton shoots from at period 1; SHOT_POINTS / m at period m (each shot
/// costs m periods a step), at least two. One shot in four from free_play's chaotic
/// transient at w = 1.37 reaches its stable period-2 orbit.
const SHOT_POINTS: usize = forward::SPREAD_POINTS;

/// Newton iterations of such a shot: enough for the orbits it converges to from a point of
/// the motion, few enough that the shots that do not converge cost little.
const SHOT_ITERATIONS: usize = 12;

/// How many times `max_periods` a motion with a stable orbit found beside it may run in all
/// before its verdict is `transient`: the budget doubles until it reaches this.
pub const TRANSIENT_BUDGET: usize = 32;

/// How many times `max_periods` a motion with no period and no stable orbit found beside it
/// runs in all before its verdict (chaotic, quasi-periodic, long-period, or undecided): a
/// chaotic transient of free_play at w = 1.137 lands on a stable period-6 orbit after 8,000
/// to 16,000 periods, where no shot from its points found that orbit.
pub const CHAOS_BUDGET: usize = 4;

/// What the search found, for a state of any dimension.
#[derive(Debug, Clone)]
pub enum Outcome<S: Space> {
    /// A periodic orbit: its state at t = 0, its minimal period in excitation periods, and its
    /// monodromy over that period.
    Periodic {
        /// The orbit's state at t = 0.
        state: S,
        /// Its minimal period.
        period: u32,
        /// Its monodromy over the period.
        monodromy: S::Matrix,
    },
    /// Motion with no period: the verdict its two Lyapunov windows back (`Aperiodic`, marked a
    /// transient, where a stable orbit was found beside it), and that stable orbit.
    NoPeriod {
        /// The two windows, the second sampled for the measurement.
        windows: Windows<S>,
        /// The verdict.
        verdict: Verdict,
        /// A stable orbit found beside the motion: its period, state and spectral radius.
        stable: Option<(u32, S, f64)>,
    },
    /// No period within the budget, and no exponent asked for (`lyapunov = off`): the state the
    /// run ended in.
    Undecided(S),
}

/// The steady state of a time-domain method from `start`.
///
/// Runs forward, shooting wherever the Poincare points recur (up to `max_multiple`); where
/// none is found within `max_periods`, decides on the motion with no period: multiples up to
/// [`LONG_MULTIPLE`] where the motion contracts, shots from points of the run for a stable
/// orbit it may be a transient onto (up to [`SHOT_MULTIPLE`] periods), and further budgets,
/// each twice the last, up to [`CHAOS_BUDGET`] times `max_periods` in all (`transient_budget`
/// times, by default [`TRANSIENT_BUDGET`], where a stable orbit was found) before the verdict
/// its two Lyapunov windows back. The search itself is [`search`]; this measures what it found.
pub fn find_steady(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    start: &Start,
    settings: &SearchSettings,
    control: &Control,
) -> Result<SteadyState> {
    settings.validate()?;
    model.check_state(start.state, "the start")?;
    let pair = Pair { flow, model };
    match search(&pair, start.state, start.continued, settings, control)? {
        Outcome::Periodic { state, period, monodromy } => {
            measure_periodic(flow, model, method, state, period, Some(monodromy), settings)
        }
        Outcome::NoPeriod { windows, verdict, stable } => {
            let stable = stable.map(|(period, state, spectral_radius)| StableOrbit { period, state, spectral_radius });
            measure_aperiodic(flow, model, method, windows, verdict, stable, control)
        }
        Outcome::Undecided(z) => {
            // Nothing to decide with: the motion is measured as it is, undecided.
            let window = aperiodic_window(settings);
            let (mut state, _) = measure_sampled(flow, model, method, z, window, APERIODIC_SAMPLES, None)?;
            state.exact_check = Some(own_check(model, method, &state, None, None));
            state.transient = true;
            Ok(state)
        }
    }
}

/// The search of [`find_steady`] on any system, from `start` (`continued`: a sweep's previous
/// state, shot at first). Settings are taken as given ([`SearchSettings::validate`] them).
pub fn search<S: Space>(
    system: &dyn Searched<S>,
    start: S,
    continued: bool,
    settings: &SearchSettings,
    control: &Control,
) -> Result<Outcome<S>> {
    let period = system.period();
    let lyapunov = if settings.lyapunov == Lyapunov::Off { 0 } else { settings.lyapunov_periods };
    system.check_run(
        period * (settings.max_periods + lyapunov) as f64,
        "the steady-state search (max_periods + lyapunov_periods)",
    )?;
    let window = aperiodic_window(settings);
    let mut forward = Forward::new(system, settings, start.clone());
    let units = forward.units.clone();
    let periodic = |(z, multiple, monodromy): Found<S>| -> Result<Outcome<S>> {
        // A fixed point of P^m may repeat sooner: report the minimal period.
        let (minimal, monodromy) = minimal_period(system.flow(), period, &z, multiple, monodromy, settings, &units)?;
        Ok(Outcome::Periodic { state: z, period: minimal, monodromy })
    };
    // 1. Newton from a continued start (a sweep's previous state is usually close).
    if continued {
        if let Some((z, m)) = forward.shoot(1, start, settings.newton_iterations, false) {
            if forward.accepts(&m) {
                return Ok(Outcome::Periodic { state: z, period: 1, monodromy: m });
            }
        }
    }
    // 2. Run forward; shoot whenever the Poincare points look periodic. Chaos ends the search
    // early where asked (`chaos_test`).
    let tail = if lyapunov > 0 && lyapunov <= settings.max_periods { lyapunov } else { 0 };
    let mut first = None;
    let early = settings.chaos_test > 0 && settings.chaos_test < settings.max_periods;
    if early {
        if let Step::Periodic(found) = forward.run(settings.chaos_test, settings.max_multiple, 0, control)? {
            return periodic(found);
        }
        let windows = two_windows(system, forward.z.clone(), None, (settings.chaos_test, window), control)?;
        if settings.lyapunov != Lyapunov::Off && windows.verdict() == Verdict::Chaotic {
            return Ok(Outcome::NoPeriod { windows, verdict: Verdict::Chaotic, stable: None });
        }
    }
    let left = settings.max_periods - if early { settings.chaos_test } else { 0 };
    match forward.run(left, settings.max_multiple, tail, control)? {
        Step::Periodic(found) => return periodic(found),
        Step::Ran { tail_exponent } => first = first.or(tail_exponent),
    }
    if settings.lyapunov == Lyapunov::Off {
        return Ok(Outcome::Undecided(forward.z));
    }
    // 3. No period within the budget. Each further budget goes on from where the windows
    // ended, further from the start; one that the run limit does not allow is not run.
    let mut windows = two_windows(system, forward.z.clone(), first, (settings.lyapunov_periods, window), control)?;
    let allowed = |budget: usize| system.check_run(period * (budget + 2 * lyapunov) as f64, "").is_ok();
    let again = |forward: &mut Forward<S>,
                 windows: &mut Windows<S>,
                 multiples: u32,
                 budget: usize|
     -> Result<Option<Found<S>>> {
        forward.restart(windows.end.clone());
        match forward.run(budget, multiples, tail, control)? {
            Step::Periodic(found) => Ok(Some(found)),
            Step::Ran { tail_exponent } => {
                let periods = (settings.lyapunov_periods, window);
                *windows = two_windows(system, forward.z.clone(), tail_exponent, periods, control)?;
                Ok(None)
            }
        }
    };
    // The motion contracts, or may: onto an orbit longer than the search looked for.
    let mut long = settings.max_multiple >= LONG_MULTIPLE;
    if windows.per_period() < 0.0 && !long && allowed(2 * settings.max_periods) {
        long = true;
        if let Some(found) = again(&mut forward, &mut windows, LONG_MULTIPLE, settings.max_periods)? {
            return periodic(found);
        }
    }
    // Before any verdict of no period: a stable orbit beside the motion, which it may be a long
    // transient onto; the motion runs on, its budget doubling, until it lands on one.
    // Undamped models have none (their orbits are neutral: nothing lands).
    let stable = if system.undamped() { None } else { stable_orbit(&forward, period, settings)? };
    let times = if stable.is_some() { settings.transient_budget } else { CHAOS_BUDGET.min(settings.transient_budget) };
    let limit = times * settings.max_periods;
    let mut budget = settings.max_periods;
    while forward.total + budget <= limit && allowed(forward.total + budget) {
        // Multiples up to LONG_MULTIPLE once the motion contracts.
        let multiples = if long || windows.per_period() < 0.0 { LONG_MULTIPLE } else { settings.max_multiple };
        long |= multiples == LONG_MULTIPLE;
        if let Some(found) = again(&mut forward, &mut windows, multiples, budget)? {
            return periodic(found);
        }
        budget *= 2;
    }
    if stable.is_some() {
        return Ok(Outcome::NoPeriod { windows, verdict: Verdict::Aperiodic, stable });
    }
    let verdict = windows.verdict();
    Ok(Outcome::NoPeriod { windows, verdict, stable: None })
}

/// A stable orbit of up to [`SHOT_MULTIPLE`] periods that Newton finds from points of the run
/// ([`SHOT_POINTS`] / m of them at period m), the first found (shortest period first): its
/// period, state and spectral radius. The shots spend at most `max_periods` periods (counting
/// each as its full iterations): about 1,500 of the default 4,000, less with a smaller budget.
fn stable_orbit<S: Space>(
    forward: &Forward<S>,
    period: f64,
    settings: &SearchSettings,
) -> Result<Option<(u32, S, f64)>> {
    let mut spent = 0;
    // Newest first, and every other one first: each prefix spreads over the run.
    let n = forward.spread.len();
    let points: Vec<S> =
        (0..n).rev().step_by(2).chain((0..n).rev().skip(1).step_by(2)).map(|i| forward.spread[i].clone()).collect();
    for multiple in 1..=SHOT_MULTIPLE.min(settings.max_multiple.max(1)) {
        let count = (SHOT_POINTS / multiple as usize).max(2);
        for z in points.iter().take(count) {
            spent += SHOT_ITERATIONS * multiple as usize;
            if spent > settings.max_periods {
                return Ok(None);
            }
            let Some((state, monodromy)) = forward.shoot(multiple, z.clone(), SHOT_ITERATIONS, true) else { continue };
            if !forward.accepts(&monodromy) {
                continue;
            }
            let (p, m) = minimal_period(forward.flow(), period, &state, multiple, monodromy, settings, &forward.units)?;
            return Ok(Some((p, state, S::spectral_radius(&m))));
        }
    }
    Ok(None)
}

/// Excitation periods over which motion with no period is measured (its amplitude, rattle
/// and spectrum): an intermittent chaotic set shows amplitudes from 0.27 to 1.5 over 64
/// periods (spur_mesh at w = 1.7518), within 2% of each other over 1024. A search given
/// fewer `max_periods` measures over those ([`aperiodic_window`]).
pub const APERIODIC_WINDOW: u32 = 1024;

/// The periods motion with no period is measured over by a search with these settings:
/// [`APERIODIC_WINDOW`], or `max_periods` where that is smaller (a budget asked to be small
/// is not exceeded fivefold by the measurement).
pub fn aperiodic_window(settings: &SearchSettings) -> u32 {
    APERIODIC_WINDOW.min(settings.max_periods.clamp(1, APERIODIC_WINDOW as usize) as u32)
}
/// Samples a period of that window: its spectrum reaches order 32, past the lines the outputs
/// show; the extrema are refined on the flow, the crossings interpolated as for periodic
/// orbits.
pub const APERIODIC_SAMPLES: usize = 64;

/// A monodromy's spectral radius below which its Floquet exponent is taken from a product in
/// pieces ([`crate::flow::log_spectral_radius`]) instead.
pub(crate) const SMALL_RADIUS: f64 = 1e-6;

/// The Lyapunov exponent per excitation period above which [`find_steady`] takes motion for
/// chaos (a stable orbit's is negative, a neutral one's within noise of zero).
pub const CHAOS_EXPONENT: f64 = 0.01;

/// The smallest divisor p of m with P^p(z) = z, and the monodromy over p periods.
fn minimal_period<S: Space>(
    flow: &dyn Flow<S>,
    period: f64,
    z: &S,
    multiple: u32,
    monodromy: S::Matrix,
    settings: &SearchSettings,
    units: &S,
) -> Result<(u32, S::Matrix)> {
    // No tighter than the flow can be over the orbit.
    let gap = settings.minimal_period_gap.max(10.0 * flow.accuracy(period * multiple as f64));
    crate::orbit::minimal_period(flow, period, z, multiple, monodromy, gap, units)
}

/// The window measured for a period-m orbit: whole periods, even so that w/2 is a line.
fn window_periods(multiple: u32) -> u32 {
    if multiple.is_multiple_of(2) {
        multiple
    } else {
        2 * multiple
    }
}

fn measure_periodic(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    multiple: u32,
    monodromy: Option<Mat2>,
    settings: &SearchSettings,
) -> Result<SteadyState> {
    let periods = window_periods(multiple);
    let (mut state, image) = measure_orbit(flow, model, method, z, multiple, periods)?;
    state.period = Some(multiple);
    state.exact_check = Some(own_check(model, method, &state, image, monodromy.as_ref()));
    if let Some(m) = monodromy {
        state.set_monodromy(&m, model.damping == 0.0);
        let radius = spectral_radius(&m);
        if settings.lyapunov == Lyapunov::Floquet {
            let span = model.period() * multiple as f64;
            let mut exponent = radius.ln() / span;
            if radius.is_nan() || radius <= SMALL_RADIUS {
                // Damped below what one product resolves (the integrator's variational part
                // is held to its absolute tolerance; exp(-(C/I) T) may underflow): in pieces.
                let pieces = crate::flow::pieces_for(model.damping_per_inertia(), span);
                exponent = crate::flow::log_spectral_radius(flow, 0.0, z, span, pieces)? / span;
            }
            state.lyapunov_exponent = Some(exponent);
        }
    }
    if settings.lyapunov == Lyapunov::Tangent {
        state.lyapunov_exponent = Some(lyapunov_exponent(flow, model, z, settings.lyapunov_periods, &Control::new())?);
    }
    Ok(state)
}

/// Motion with no period, measured over [`aperiodic_window`] periods from where the second
/// window began, with the verdict its exponent backs; `transient` where it is undecided, with
/// the stable orbit found beside it where there is one.
fn measure_aperiodic(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    windows: Windows<State>,
    verdict: Verdict,
    stable: Option<StableOrbit>,
    control: &Control,
) -> Result<SteadyState> {
    control.check()?;
    let (start, samples) = &windows.window;
    let mut state = crate::periodic::measure_run(flow, model, method, *start, windows.sampled, samples);
    let mut check = own_check(model, method, &state, None, None);
    check.verdict = verdict;
    state.exact_check = Some(check);
    state.lyapunov_exponent = Some(windows.mean());
    state.lyapunov_windows = Some(windows.exponents);
    state.transient = verdict == Verdict::Aperiodic;
    state.stable_orbit = stable;
    Ok(state)
}
