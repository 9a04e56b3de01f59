//! The steady state of a time-domain method: Newton shooting on the Poincare map with the
//! monodromy matrix, forward running where shooting fails or finds an unstable orbit, and the
//! measurements over whole periods of the response.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::linalg::{spectral_radius, Mat2};
use crate::model::{Model, State};
use crate::periodic::{measure_window, own_check, NewtonSettings, Scales};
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
    let newton = NewtonSettings {
        tolerance: settings.tolerance,
        iterations: settings.newton_iterations,
        step_limit: settings.newton_step_limit,
    };
    crate::periodic::newton(flow, period * multiple as f64, z, scales, &newton).ok().map(|f| (f.state, f.monodromy))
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
    // 2. Run forward; shoot whenever the Poincare points look periodic.
    let mut history: Vec<State> = vec![start];
    let mut z = start;
    let mut tried_at = vec![0usize; settings.max_multiple as usize + 1];
    for n in 1..=settings.max_periods {
        control.check()?;
        z = flow.run(0.0, z, period, &[], false)?.end;
        history.push(z);
        let scale = 1.0 + scales.norm(z);
        for m in 1..=settings.max_multiple as usize {
            if n < m {
                break;
            }
            let gap = scales.distance(z, history[n - m]);
            if gap < settings.periodicity_gap * scale && n >= tried_at[m] {
                // Back off geometrically so a failing shot does not repeat every period.
                tried_at[m] = n + (n / 4).max(4);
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
        // positive Lyapunov exponent over as many more (periodic attractors contract).
        if settings.chaos_test > 0 && n == settings.chaos_test && n < settings.max_periods {
            let (exponent, end) = tangent_run(flow, model, z, settings.chaos_test, control)?;
            if exponent * period > CHAOS_EXPONENT {
                return measure_aperiodic(flow, model, method, end, settings, control);
            }
        }
    }
    // 3. No period: measure the motion as it is.
    measure_aperiodic(flow, model, method, z, settings, control)
}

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
    crate::periodic::minimal_period(flow, period, z, multiple, monodromy, settings.minimal_period_gap, scales)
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
            state.lyapunov_exponent = Some(radius.ln() / (model.period() * multiple as f64));
        }
    }
    if settings.lyapunov == Lyapunov::Tangent {
        state.lyapunov_exponent = Some(lyapunov_exponent(flow, model, z, settings.lyapunov_periods, &Control::new())?);
    }
    Ok(state)
}

fn measure_aperiodic(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    settings: &SearchSettings,
    control: &Control,
) -> Result<SteadyState> {
    let (mut state, _) = measure_window(flow, model, method, z, 64, None)?;
    state.exact_check = Some(own_check(model, method, &state, None, None));
    if settings.lyapunov != Lyapunov::Off {
        state.lyapunov_exponent = Some(lyapunov_exponent(flow, model, z, settings.lyapunov_periods, control)?);
    }
    Ok(state)
}

/// The largest Lyapunov exponent over `periods` excitation periods from z, from the tangent
/// map renormalised every period.
pub fn lyapunov_exponent(flow: &dyn Flow, model: &Model, z: State, periods: usize, control: &Control) -> Result<f64> {
    Ok(tangent_run(flow, model, z, periods, control)?.0)
}

/// The Lyapunov exponent over `periods` periods from z, and the state it ends in.
fn tangent_run(
    flow: &dyn Flow,
    model: &Model,
    mut z: State,
    periods: usize,
    control: &Control,
) -> Result<(f64, State)> {
    let period = model.period();
    let mut tangent = [1.0, 1.0];
    let mut sum = 0.0;
    for _ in 0..periods {
        control.check()?;
        let (end, m) = flow.transition(0.0, z, period)?;
        let next = [m[0][0] * tangent[0] + m[0][1] * tangent[1], m[1][0] * tangent[0] + m[1][1] * tangent[1]];
        let norm = next[0].hypot(next[1]);
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::Solver("the tangent map degenerated".into()));
        }
        sum += norm.ln();
        tangent = [next[0] / norm, next[1] / norm];
        z = end;
    }
    Ok((sum / (periods as f64 * period), z))
}
