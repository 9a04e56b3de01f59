//! Steady-state responses: what every method reports at one frequency, and the driver that
//! finds it for the time-domain methods (Newton shooting on the Poincare map with the
//! monodromy matrix, forward running where shooting fails or finds an unstable orbit).

use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::{eigenvalues, Flow, Mat2};
use crate::model::{Model, State};
use crate::spectrum::real_fft;
use serde::Serialize;

/// Samples per excitation period used for the measurements.
pub const SAMPLES_PER_PERIOD: usize = 512;
/// Harmonics k w reported, k = 1..=HARMONICS_REPORTED.
pub const HARMONICS_REPORTED: usize = 10;

/// Amplitude and phase of one spectral line: `amplitude cos(frequency t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Line {
    /// Multiple of w (0.5 for the sub-harmonic w / 2).
    pub order: f64,
    pub frequency: f64,
    pub amplitude: f64,
    pub phase: f64,
}

/// The steady state at one frequency, measured over whole periods of the response.
#[derive(Debug, Clone, Serialize)]
pub struct SteadyState {
    pub method: String,
    pub omega: f64,
    /// The response period in excitation periods, or None (quasi-periodic, chaotic, not found).
    pub period: Option<u32>,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    /// (max - min) / 2.
    pub amplitude: f64,
    /// RMS of d - mean.
    pub rms: f64,
    pub harmonics: Vec<Line>,
    pub subharmonic_half: Line,
    /// Floquet multipliers as [re, im], where the method knows them.
    pub floquet_multipliers: Option<Vec<[f64; 2]>>,
    pub stable: Option<bool>,
    /// The largest Lyapunov exponent, where the method computes it.
    pub lyapunov_exponent: Option<f64>,
    /// The state at the start of the measured window (t = 0 mod T).
    pub final_state: State,
    /// What a method knows beyond the common fields (fitted coefficients, residuals, notes).
    pub details: serde_json::Map<String, serde_json::Value>,
    /// One measured window: times and states, for plots.
    #[serde(skip)]
    pub orbit: Orbit,
    /// A method's own representation to continue from at the next frequency.
    #[serde(skip)]
    pub warm_start: Option<Vec<f64>>,
}

/// Samples of d and d' over the measured window, evenly spaced from t = 0.
#[derive(Debug, Clone, Default)]
pub struct Orbit {
    pub dt: f64,
    pub states: Vec<State>,
}

/// Where a steady-state search begins: a state at t = 0, and a method's warm start.
#[derive(Debug, Clone, Default)]
pub struct Start {
    pub state: State,
    pub warm: Option<Vec<f64>>,
    /// The state is already on (or next to) an attractor, as in a sweep's next step: Newton
    /// may start from it at once. Otherwise the motion is run until it settles first, so the
    /// attractor found is the one this initial state reaches.
    pub continued: bool,
    /// A nearby orbit in any method's terms (a Fourier series in excitation time), for the
    /// frequency-domain methods to start from: `compare` passes the exact solution so every
    /// method reports the same branch of a multi-valued response.
    pub hint: Option<crate::fourier::Series>,
}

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
}

/// How `find_steady` reports the largest Lyapunov exponent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lyapunov {
    /// Periodic orbits from their Floquet multipliers, other motion by a tangent-map run.
    Floquet,
    /// Always by a tangent-map run (an independent check on periodic orbits).
    Tangent,
    /// Not computed.
    Off,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            max_periods: 4000,
            tolerance: 1e-11,
            max_multiple: 8,
            lyapunov: Lyapunov::Floquet,
            lyapunov_periods: 1000,
        }
    }
}

fn spectral_radius(m: &Mat2) -> f64 {
    let e = eigenvalues(m);
    e[0][0].hypot(e[0][1])
}

/// Newton on P^m(z) = z with the monodromy matrix; returns the orbit's state and monodromy.
fn shoot(flow: &dyn Flow, period: f64, multiple: u32, mut z: State, tolerance: f64) -> Option<(State, Mat2)> {
    let span = period * multiple as f64;
    let mut residual_norm = f64::INFINITY;
    for _ in 0..25 {
        let run = flow.run(0.0, z, span, &[], true).ok()?;
        let m = run.jacobian?;
        let r = [run.end[0] - z[0], run.end[1] - z[1]];
        let norm = r[0].hypot(r[1]);
        let scale = 1.0 + z[0].hypot(z[1]);
        if norm <= tolerance * scale {
            return Some((z, m));
        }
        if norm > 2.0 * residual_norm && residual_norm.is_finite() {
            return None; // diverging: the orbit is elsewhere
        }
        residual_norm = norm;
        // Solve (M - I) dz = -r.
        let a = [[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det.abs() < 1e-300 {
            return None;
        }
        let dz = [-(a[1][1] * r[0] - a[0][1] * r[1]) / det, -(-a[1][0] * r[0] + a[0][0] * r[1]) / det];
        // Limit the step: the map is only piecewise smooth.
        let size = dz[0].hypot(dz[1]);
        let limit = 0.5 * scale;
        let shrink = if size > limit { limit / size } else { 1.0 };
        z = [z[0] + shrink * dz[0], z[1] + shrink * dz[1]];
        if !z.iter().all(|x| x.is_finite()) {
            return None;
        }
    }
    None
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
    let undamped = model.damping == 0.0;
    let accept = |m: &Mat2| {
        let radius = spectral_radius(m);
        radius < 1.0 - 1e-9 || (undamped && radius < 1.0 + 1e-6)
    };
    // 1. Newton from a continued start (a sweep's previous state is usually close).
    if continued {
        if let Some((z, m)) = shoot(flow, period, 1, start, settings.tolerance) {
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
        let scale = 1.0 + z[0].hypot(z[1]);
        for m in 1..=settings.max_multiple as usize {
            if n < m {
                break;
            }
            let back = history[n - m];
            let gap = (z[0] - back[0]).hypot(z[1] - back[1]);
            if gap < 1e-4 * scale && n >= tried_at[m] {
                // Back off geometrically so a failing shot does not repeat every period.
                tried_at[m] = n + (n / 4).max(4);
                if let Some((zp, mp)) = shoot(flow, period, m as u32, z, settings.tolerance) {
                    if accept(&mp) {
                        // A fixed point of P^m may repeat sooner: report the minimal period.
                        let (minimal, monodromy) = minimal_period(flow, period, zp, m as u32, mp)?;
                        return measure_periodic(flow, model, method, zp, minimal, Some(monodromy), settings);
                    }
                }
            }
        }
    }
    // 3. No period: measure the motion as it is.
    measure_aperiodic(flow, model, method, z, settings, control)
}

/// The smallest divisor p of m with P^p(z) = z, and the monodromy over p periods.
fn minimal_period(flow: &dyn Flow, period: f64, z: State, multiple: u32, monodromy: Mat2) -> Result<(u32, Mat2)> {
    let scale = 1.0 + z[0].hypot(z[1]);
    for p in (1..multiple).filter(|p| multiple % p == 0) {
        let run = flow.run(0.0, z, period * p as f64, &[], true)?;
        let gap = (run.end[0] - z[0]).hypot(run.end[1] - z[1]);
        if gap < 1e-8 * scale {
            return Ok((p, run.jacobian.expect("asked for the jacobian")));
        }
    }
    Ok((multiple, monodromy))
}

/// The window measured for a period-m orbit: whole periods, even so that w/2 is a line.
fn window_periods(multiple: u32) -> u32 {
    if multiple % 2 == 0 {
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
    let mut state = measure_window(flow, model, method, z, periods)?;
    state.period = Some(multiple);
    if let Some(m) = monodromy {
        let e = eigenvalues(&m);
        state.floquet_multipliers = Some(e.to_vec());
        let radius = spectral_radius(&m);
        state.stable = Some(radius < 1.0);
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
    let mut state = measure_window(flow, model, method, z, 64)?;
    if settings.lyapunov != Lyapunov::Off {
        state.lyapunov_exponent = Some(lyapunov_exponent(flow, model, z, settings.lyapunov_periods, control)?);
    }
    Ok(state)
}

/// The largest Lyapunov exponent over `periods` excitation periods from z, from the tangent
/// map renormalised every period.
pub fn lyapunov_exponent(
    flow: &dyn Flow,
    model: &Model,
    mut z: State,
    periods: usize,
    control: &Control,
) -> Result<f64> {
    let period = model.period();
    let mut tangent = [1.0, 1.0];
    let mut sum = 0.0;
    for _ in 0..periods {
        control.check()?;
        let run = flow.run(0.0, z, period, &[], true)?;
        let m = run.jacobian.expect("asked for the jacobian");
        let next = [m[0][0] * tangent[0] + m[0][1] * tangent[1], m[1][0] * tangent[0] + m[1][1] * tangent[1]];
        let norm = next[0].hypot(next[1]);
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::Solver("the tangent map degenerated".into()));
        }
        sum += norm.ln();
        tangent = [next[0] / norm, next[1] / norm];
        z = run.end;
    }
    Ok(sum / (periods as f64 * period))
}

/// Samples `periods` excitation periods from z and measures them.
fn measure_window(flow: &dyn Flow, model: &Model, method: &str, z: State, periods: u32) -> Result<SteadyState> {
    let period = model.period();
    let n = SAMPLES_PER_PERIOD * periods as usize;
    let dt = period * periods as f64 / n as f64;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let run = flow.run(0.0, z, period * periods as f64, &times, false)?;
    let refine = |t_lo: f64, z_lo: State, t: f64| -> State {
        flow.run(t_lo, z_lo, t, &[], false).map(|r| r.end).unwrap_or(z_lo)
    };
    let mut state = measure_samples(model, method, &run.samples, dt, periods, &refine);
    state.final_state = z;
    Ok(state)
}

/// Measures evenly spaced samples covering `periods` whole excitation periods. `state_at`
/// gives the state at t from the sample state z_lo at t_lo (t_lo <= t), to locate
/// the extrema exactly where d' = 0.
pub fn measure_samples(
    model: &Model,
    method: &str,
    samples: &[State],
    dt: f64,
    periods: u32,
    state_at: &dyn Fn(f64, State, f64) -> State,
) -> SteadyState {
    let n = samples.len();
    let d: Vec<f64> = samples.iter().map(|s| s[0]).collect();
    let mean = d.iter().sum::<f64>() / n as f64;
    let rms = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let extreme = |sign: f64| -> f64 {
        let (i, _) =
            d.iter().enumerate().fold(
                (0, f64::NEG_INFINITY),
                |best, (i, &x)| {
                    if sign * x > best.1 {
                        (i, sign * x)
                    } else {
                        best
                    }
                },
            );
        // The extremum lies where d' changes sign between the neighbouring samples.
        let lo = (i + n - 1) % n;
        let t_lo = if i == 0 { -dt } else { (i - 1) as f64 * dt };
        let (z_lo, t_hi) = (samples[lo], t_lo + 2.0 * dt);
        let velocity = |t: f64| sign * state_at(t_lo, z_lo, t)[1];
        let (mut a, mut b) = (t_lo, t_hi);
        if !(velocity(a) > 0.0 && velocity(b) < 0.0) {
            return d[i];
        }
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if velocity(m) > 0.0 {
                a = m
            } else {
                b = m
            }
            if b - a < 1e-15 * (1.0 + a.abs()) {
                break;
            }
        }
        let refined = state_at(t_lo, z_lo, 0.5 * (a + b))[0];
        if sign * refined >= sign * d[i] {
            refined
        } else {
            d[i]
        }
    };
    let max = extreme(1.0);
    let min = extreme(-1.0);
    let bins = real_fft(&d);
    let line = |bin: usize, order: f64| -> Line {
        let value = bins.get(bin).copied().unwrap_or_default();
        let scale = if bin == 0 { 1.0 } else { 2.0 };
        Line {
            order,
            frequency: order * model.omega,
            amplitude: scale * value.norm() / n as f64,
            phase: value.im.atan2(value.re),
        }
    };
    let p = periods as usize;
    let harmonics = (1..=HARMONICS_REPORTED).map(|k| line(k * p, k as f64)).collect();
    let subharmonic_half = if p % 2 == 0 {
        line(p / 2, 0.5)
    } else {
        Line { order: 0.5, frequency: 0.5 * model.omega, amplitude: 0.0, phase: 0.0 }
    };
    SteadyState {
        method: method.to_string(),
        omega: model.omega,
        period: None,
        max,
        min,
        mean,
        amplitude: 0.5 * (max - min),
        rms,
        harmonics,
        subharmonic_half,
        floquet_multipliers: None,
        stable: None,
        lyapunov_exponent: None,
        final_state: samples.first().copied().unwrap_or([0.0, 0.0]),
        details: serde_json::Map::new(),
        orbit: Orbit { dt, states: samples.to_vec() },
        warm_start: None,
    }
}
