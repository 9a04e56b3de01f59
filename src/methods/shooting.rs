//! The steady state of a time-domain method: Newton shooting on the Poincare map with the
//! monodromy matrix, forward running where shooting fails or finds an unstable orbit, and the
//! measurements over whole periods of the response.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::growth::Growth;
use crate::linalg::{spectral_radius, Mat2};
use crate::model::{Model, State};
use crate::periodic::{measure_sampled, measure_window, own_check, NewtonSettings, Scales};
use crate::solution::{Start, SteadyState};

/// Settings of the steady-state search for time-domain methods.
#[derive(Debug, Clone, Copy)]
pub struct SearchSettings {
    /// Excitation periods run forward at most.
    pub max_periods: usize,
    /// Relative tolerance on the periodic state.
    pub tolerance: f64,
    /// Largest response period looked for, in excitation periods.
    pub max_multiple: u32,
    /// How the largest Lyapunov exponent is found.
    pub lyapunov: Lyapunov,
    /// Excitation periods of a tangent-map run.
    pub lyapunov_periods: usize,
    /// Newton iterations of one shot at most.
    pub newton_iterations: usize,
    /// The largest Newton step, relative to 1 + |z| (the Poincare map is only piecewise smooth).
    pub newton_step_limit: f64,
    /// Poincare points this close (relative to 1 + |z|) m periods apart make a shot at period m.
    pub periodicity_gap: f64,
    /// A fixed point of P^m repeats after p | m periods when it returns this close.
    pub minimal_period_gap: f64,
    /// Periods without a period after which a positive Lyapunov exponent over as many more
    /// ends the search as chaos (0 = always run max_periods).
    pub chaos_test: usize,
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

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            max_periods: 4000,
            tolerance: 1e-11,
            max_multiple: 8,
            lyapunov: Lyapunov::Floquet,
            lyapunov_periods: 1000,
            newton_iterations: 25,
            newton_step_limit: 0.5,
            periodicity_gap: 1e-4,
            minimal_period_gap: 1e-8,
            chaos_test: 0,
        }
    }
}

/// Newton on P^m(z) = z with the monodromy matrix ([`crate::periodic::newton`]); returns the
/// orbit's state and monodromy.
fn shoot(
    flow: &dyn Flow,
    period: f64,
    multiple: u32,
    z: State,
    settings: &SearchSettings,
    scales: Scales,
) -> Option<(State, Mat2)> {
    let span = period * multiple as f64;
    let newton = NewtonSettings {
        // No tighter than the flow can be over the span.
        tolerance: settings.tolerance.max(flow.accuracy(span)),
        iterations: settings.newton_iterations,
        step_limit: settings.newton_step_limit,
    };
    crate::periodic::newton(flow, span, z, scales, &newton).ok().map(|f| (f.state, f.monodromy))
}

/// The steady state of a time-domain method from `start`.
pub fn find_steady(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    start: &Start,
    settings: &SearchSettings,
    control: &Control,
) -> Result<SteadyState> {
    let continued = start.continued;
    let start = start.state;
    let period = model.period();
    let scales = Scales::of(model);
    let lyapunov = if settings.lyapunov == Lyapunov::Off { 0 } else { settings.lyapunov_periods };
    model.check_run(
        period * (settings.max_periods + lyapunov) as f64,
        "the steady-state search (max_periods + lyapunov_periods)",
    )?;
    let undamped = model.damping == 0.0;
    let accept = |m: &Mat2| {
        let radius = spectral_radius(m);
        radius < 1.0 - 1e-9 || (undamped && radius < 1.0 + 1e-6)
    };
    // 1. Newton from a continued start (a sweep's previous state is usually close).
    if continued {
        if let Some((z, m)) = shoot(flow, period, 1, start, settings, scales) {
            if accept(&m) {
                return measure_periodic(flow, model, method, z, 1, Some(m), settings);
            }
        }
    }
    // 2. Run forward; shoot whenever the Poincare points look periodic. A state beyond the
    // growth bound ends the search: the response is unbounded.
    let growth = Growth::new(model, start);
    let mut history: Vec<State> = vec![start];
    let mut z = start;
    let mut tried_at = vec![0usize; settings.max_multiple as usize + 1];
    let mut budget = settings.max_periods;
    // The last `lyapunov` periods of each budget carry the tangent map: the first of the two
    // windows that test motion with no period, at little more than the search's own cost.
    let tail = if lyapunov > 0 && lyapunov <= settings.max_periods { lyapunov } else { 0 };
    let (mut tangent, mut log_sum) = ([1.0, 1.0], 0.0);
    let mut n = 0;
    loop {
        if n == budget {
            let first = (tail > 0).then(|| log_sum / (tail as f64 * period));
            // 3. No period within the budget: "no period" only where the Lyapunov exponent
            // agrees over two successive windows (a transient that settles later does not) and
            // the motion does not contract (onto an orbit the search has not shot yet); else a
            // second budget of the search; undecided after it, `transient`.
            let verdict = aperiodic_verdict(flow, model, z, first, settings, control)?;
            let contracting = verdict.exponent.is_some_and(|l| l * period < -CHAOS_EXPONENT);
            let second = period * (2 * settings.max_periods + 2 * lyapunov) as f64;
            let last = budget > settings.max_periods || model.check_run(second, "").is_err();
            if (verdict.decided && !contracting) || last {
                return measure_aperiodic(flow, model, method, verdict, control);
            }
            // The second budget goes on from where the windows ended, further from the start.
            budget += settings.max_periods;
            z = verdict.end;
            history.clear();
            history.push(z);
            tried_at.iter_mut().for_each(|t| *t = 0);
        }
        n += 1;
        control.check()?;
        let explain = |e| growth.explain(model, e, n as f64 * period);
        if tail > 0 && n + tail > budget {
            if n + tail == budget + 1 {
                (tangent, log_sum) = ([1.0, 1.0], 0.0);
            }
            let (end, m) = flow.transition(0.0, z, period).map_err(explain)?;
            log_sum += advance_tangent(&mut tangent, &m)?;
            z = end;
        } else {
            z = flow.run(0.0, z, period, &[], false).map_err(explain)?.end;
        }
        growth.check(model, z, n as f64 * period)?;
        history.push(z);
        // Periods run since the search (re)started from history[0].
        let k = history.len() - 1;
        let scale = 1.0 + scales.norm(z);
        for m in 1..=settings.max_multiple as usize {
            if k < m {
                break;
            }
            let gap = scales.distance(z, history[k - m]);
            if gap < settings.periodicity_gap * scale && k >= tried_at[m] {
                // Back off geometrically so a failing shot does not repeat every period.
                tried_at[m] = k + (k / 4).max(4);
                if let Some((zp, mp)) = shoot(flow, period, m as u32, z, settings, scales) {
                    if accept(&mp) {
                        // A fixed point of P^m may repeat sooner: report the minimal period.
                        let (minimal, monodromy) = minimal_period(flow, period, zp, m as u32, mp, settings, scales)?;
                        return measure_periodic(flow, model, method, zp, minimal, Some(monodromy), settings);
                    }
                }
            }
        }
        // Chaos ends the search early: after `chaos_test` periods without a period, a clearly
        // positive Lyapunov exponent agreeing over two windows of as many more (periodic
        // attractors contract).
        if settings.chaos_test > 0 && n == settings.chaos_test && n < settings.max_periods {
            let verdict = two_windows(flow, model, z, None, settings.chaos_test, control)?;
            if verdict.decided && verdict.exponent.is_some_and(|l| l * period > CHAOS_EXPONENT) {
                return measure_aperiodic(flow, model, method, verdict, control);
            }
        }
    }
}

/// Excitation periods over which motion with no period is measured (its amplitude, rattle
/// and spectrum): an intermittent chaotic set shows amplitudes from 0.27 to 1.5 over 64
/// periods (spur_mesh at w = 1.7518), within 2% of each other over 1024.
pub const APERIODIC_WINDOW: u32 = 1024;
/// Samples a period of that window: its spectrum reaches order 32, past the lines the outputs
/// show; the extrema are refined on the flow, the crossings interpolated as for periodic
/// orbits.
pub const APERIODIC_SAMPLES: usize = 64;

/// What the Lyapunov exponent says of motion with no period.
#[derive(Debug, Clone)]
struct Verdict {
    /// The mean over the two windows (None where not computed: `lyapunov = off`).
    exponent: Option<f64>,
    /// The windows agree: the motion is on its attractor (chaotic, or quasi-periodic).
    decided: bool,
    /// Where the second window ended.
    end: State,
    /// The second window sampled for the measurement: its start and [`APERIODIC_SAMPLES`]
    /// samples a period over [`APERIODIC_WINDOW`] periods (one pass of the flow for both).
    window: Option<(State, Vec<State>)>,
}

/// Two successive tangent-map windows of `lyapunov_periods`, the first the one that ended at z
/// where given; undecided with the exponent off.
fn aperiodic_verdict(
    flow: &dyn Flow,
    model: &Model,
    z: State,
    first: Option<f64>,
    settings: &SearchSettings,
    control: &Control,
) -> Result<Verdict> {
    if settings.lyapunov == Lyapunov::Off {
        return Ok(Verdict { exponent: None, decided: false, end: z, window: None });
    }
    two_windows(flow, model, z, first, settings.lyapunov_periods, control)
}

/// The exponents of two successive windows of `periods` (the first from z unless given, the
/// second sampled for the measurement) agree when they differ by at most a quarter of the
/// larger, or by a fifth of [`CHAOS_EXPONENT`] per period near zero.
fn two_windows(
    flow: &dyn Flow,
    model: &Model,
    z: State,
    first: Option<f64>,
    periods: usize,
    control: &Control,
) -> Result<Verdict> {
    let period = model.period();
    let (first, middle) = match first {
        Some(exponent) => (exponent, z),
        None => {
            let (exponent, middle, _) = tangent_run(flow, model, z, periods, 0, control)?;
            (exponent, middle)
        }
    };
    let window = APERIODIC_WINDOW as usize;
    let (second, end, samples) = tangent_run(flow, model, middle, periods, window, control)?;
    let (a, b) = (first * period, second * period);
    let decided = (a - b).abs() <= (0.25 * a.abs().max(b.abs())).max(0.2 * CHAOS_EXPONENT);
    Ok(Verdict { exponent: Some(0.5 * (first + second)), decided, end, window: Some((middle, samples)) })
}

/// A monodromy's spectral radius below which its Floquet exponent is taken from a product in
/// pieces ([`crate::flow::log_spectral_radius`]) instead.
pub const SMALL_RADIUS: f64 = 1e-6;

/// The Lyapunov exponent per excitation period above which [`find_steady`] takes motion for
/// chaos (a stable orbit's is negative, a neutral one's within noise of zero).
pub const CHAOS_EXPONENT: f64 = 0.01;

/// The smallest divisor p of m with P^p(z) = z, and the monodromy over p periods.
fn minimal_period(
    flow: &dyn Flow,
    period: f64,
    z: State,
    multiple: u32,
    monodromy: Mat2,
    settings: &SearchSettings,
    scales: Scales,
) -> Result<(u32, Mat2)> {
    // No tighter than the flow can be over the orbit.
    let gap = settings.minimal_period_gap.max(10.0 * flow.accuracy(period * multiple as f64));
    crate::periodic::minimal_period(flow, period, z, multiple, monodromy, gap, scales)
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
    let closing = model.period() * multiple as f64;
    let (mut state, image) = measure_window(flow, model, method, z, periods, Some(closing))?;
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

/// Motion with no period, measured over [`APERIODIC_WINDOW`] periods from where the verdict
/// ended; `transient` where the verdict is undecided.
fn measure_aperiodic(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    verdict: Verdict,
    control: &Control,
) -> Result<SteadyState> {
    control.check()?;
    let mut state = match verdict.window {
        Some((start, samples)) => crate::periodic::measure_run(flow, model, method, start, APERIODIC_WINDOW, &samples),
        None => measure_sampled(flow, model, method, verdict.end, APERIODIC_WINDOW, APERIODIC_SAMPLES, None)?.0,
    };
    state.exact_check = Some(own_check(model, method, &state, None, None));
    state.lyapunov_exponent = verdict.exponent;
    state.transient = !verdict.decided;
    Ok(state)
}

/// The largest Lyapunov exponent over `periods` excitation periods from z, from the tangent
/// map renormalised every period.
pub fn lyapunov_exponent(flow: &dyn Flow, model: &Model, z: State, periods: usize, control: &Control) -> Result<f64> {
    Ok(tangent_run(flow, model, z, periods, 0, control)?.0)
}

/// The Lyapunov exponent over `periods` periods from z, the state it ends in, and
/// [`APERIODIC_SAMPLES`] samples a period over the first `sampled` periods (the run goes on
/// without the tangent map where `sampled` is the longer).
fn tangent_run(
    flow: &dyn Flow,
    model: &Model,
    mut z: State,
    periods: usize,
    sampled: usize,
    control: &Control,
) -> Result<(f64, State, Vec<State>)> {
    let period = model.period();
    let mut tangent = [1.0, 1.0];
    let mut sum = 0.0;
    let growth = Growth::new(model, z);
    let dt = period / APERIODIC_SAMPLES as f64;
    let times: Vec<f64> = (0..APERIODIC_SAMPLES).map(|i| i as f64 * dt).collect();
    let mut samples = Vec::with_capacity(sampled * APERIODIC_SAMPLES);
    for n in 1..=periods.max(sampled) {
        control.check()?;
        let at: &[f64] = if n <= sampled { &times } else { &[] };
        let run =
            flow.run(0.0, z, period, at, n <= periods).map_err(|e| growth.explain(model, e, n as f64 * period))?;
        growth.check(model, run.end, n as f64 * period)?;
        samples.extend(run.samples);
        if n > periods {
            z = run.end;
            continue;
        }
        let m = run.jacobian.ok_or_else(|| Error::Solver("the flow returned no state transition matrix".into()))?;
        sum += advance_tangent(&mut tangent, &m)?;
        z = run.end;
    }
    Ok((sum / (periods as f64 * period), z, samples))
}

/// Moves the unit tangent vector by a period's monodromy; ln of how much it grew.
fn advance_tangent(tangent: &mut [f64; 2], m: &Mat2) -> Result<f64> {
    let next = [m[0][0] * tangent[0] + m[0][1] * tangent[1], m[1][0] * tangent[0] + m[1][1] * tangent[1]];
    let norm = next[0].hypot(next[1]);
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(Error::Solver("the tangent map degenerated".into()));
    }
    *tangent = [next[0] / norm, next[1] / norm];
    Ok(norm.ln())
}
