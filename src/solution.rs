//! What every method reports at one frequency: the steady state, measured over whole periods
//! of the response, and where a steady-state search begins.

use crate::fourier::Series;
use crate::model::{Model, State};
use crate::rattle::Rattle;
use crate::spectrum::real_fft;
use serde::{Deserialize, Serialize};

/// Samples per excitation period used for the measurements.
pub const SAMPLES_PER_PERIOD: usize = 512;
/// Harmonics k w reported, k = 1..=HARMONICS_REPORTED.
pub const HARMONICS_REPORTED: usize = 10;

/// Amplitude and phase of one spectral line: `amplitude cos(frequency t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Multiple of w (0.5 for the sub-harmonic w / 2).
    pub order: f64,
    /// The line's frequency, order times w, in rad/s.
    pub frequency: f64,
    /// The line's amplitude, in the units of d.
    pub amplitude: f64,
    /// The line's phase, in radians.
    pub phase: f64,
}

/// The steady state at one frequency, measured over whole periods of the response.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SteadyState {
    /// The registry name of the method that found it.
    pub method: String,
    /// The excitation frequency w, in rad/s.
    pub omega: f64,
    /// The response period in excitation periods, or None (quasi-periodic, chaotic, not found).
    pub period: Option<u32>,
    /// The largest displacement d over the window.
    pub max: f64,
    /// The smallest displacement d over the window.
    pub min: f64,
    /// The mean displacement d over the window.
    pub mean: f64,
    /// (max - min) / 2.
    pub amplitude: f64,
    /// RMS of d - mean.
    pub rms: f64,
    /// The lines at k w, k = 1..=[`HARMONICS_REPORTED`].
    pub harmonics: Vec<Line>,
    /// The sub-harmonic line at w / 2.
    pub subharmonic_half: Line,
    /// Floquet multipliers as [re, im], where the method knows them.
    pub floquet_multipliers: Option<Vec<[f64; 2]>>,
    /// True for an asymptotically stable orbit, false for an unstable one, None where the
    /// method does not know or the orbit is neutral (see `stability`).
    pub stable: Option<bool>,
    /// stable, neutral (undamped: multipliers on the unit circle) or unstable.
    pub stability: Option<Stability>,
    /// The largest Lyapunov exponent, where the method computes it.
    pub lyapunov_exponent: Option<f64>,
    /// Motion with no period whose Lyapunov exponent did not settle over two successive
    /// windows, even after a second search budget: it may be a long transient, not an
    /// attractor. Written only where true.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub transient: bool,
    /// The two windows' Lyapunov exponents (1/s) behind the verdict of motion with no
    /// period: their spread is the exponent's own error bound. Written only for such motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lyapunov_windows: Option<[f64; 2]>,
    /// A stable orbit found by shooting from points of a transient motion that had not
    /// reached it (written only where `transient` is true and one was found).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stable_orbit: Option<StableOrbit>,
    /// Impacts each side per excitation period, time in the clearance, impact velocity and
    /// regime (over the measured window; for motion with no period, an estimate).
    #[serde(flatten)]
    pub rattle: Rattle,
    /// The state (d, d') on the orbit at the start of the measured window, a time t = 0
    /// modulo the excitation period: the orbit's Poincare point. A sweep continues from it,
    /// and running the method's flow from it reproduces the window.
    pub final_state: State,
    /// The answer checked against the exact flow: whether an exact periodic orbit is near
    /// it (None only for a state built by hand, never for a method's answer).
    pub exact_check: Option<ExactCheck>,
    /// What a method knows beyond the common fields (fitted coefficients, residuals, notes).
    pub details: serde_json::Map<String, serde_json::Value>,
    /// One measured window: times and states, for plots.
    #[serde(skip)]
    pub orbit: Orbit,
    /// A method's own representation to continue from at the next frequency.
    #[serde(skip)]
    pub warm_start: Option<Vec<f64>>,
    /// The method's periodic series, where its answer is one (perturbation, Ritz, harmonic
    /// balance): the waveform the exact check holds against the exact orbit.
    #[serde(skip)]
    pub series: Option<Series>,
}

/// The stability of a periodic orbit from its Floquet multipliers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stability {
    /// Every multiplier inside the unit circle.
    Stable,
    /// Undamped (C = 0): the multipliers lie on the unit circle, within round-off of the
    /// flow; disturbances neither grow nor decay.
    Neutral,
    /// A multiplier outside the unit circle.
    Unstable,
}

/// How far outside the unit circle an undamped orbit's multipliers may lie and still be
/// neutral: the monodromy's own accuracy (the integrator's is about its tolerance).
pub(crate) const NEUTRAL_TOLERANCE: f64 = 1e-6;

impl Stability {
    /// From the monodromy's largest multiplier modulus; undamped models have no stable
    /// orbits (the multipliers' product is exp(-(C/I) T) = 1), only neutral or unstable ones.
    pub fn of(spectral_radius: f64, undamped: bool) -> Stability {
        if undamped {
            if spectral_radius <= 1.0 + NEUTRAL_TOLERANCE {
                Stability::Neutral
            } else {
                Stability::Unstable
            }
        } else if spectral_radius < 1.0 {
            Stability::Stable
        } else {
            Stability::Unstable
        }
    }

    /// Some(true) stable, Some(false) unstable, None neutral.
    pub fn as_stable(self) -> Option<bool> {
        match self {
            Stability::Stable => Some(true),
            Stability::Unstable => Some(false),
            Stability::Neutral => None,
        }
    }

    /// The word in JSON and CSV: `stable`, `neutral` or `unstable`.
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Neutral => "neutral",
            Stability::Unstable => "unstable",
        }
    }
}

impl SteadyState {
    /// Records the Floquet multipliers of a monodromy and the stability they mean.
    pub fn set_monodromy(&mut self, monodromy: &crate::linalg::Mat2, undamped: bool) {
        let radius = crate::linalg::spectral_radius(monodromy);
        let stability = Stability::of(radius, undamped);
        self.floquet_multipliers = Some(crate::linalg::eigenvalues(monodromy).to_vec());
        self.stability = Some(stability);
        self.stable = stability.as_stable();
    }

    /// Drops every stability label (stable, stability, multipliers, exponent, where they came
    /// from): an answer no exact orbit backs has none.
    pub(crate) fn forget_stability(&mut self) {
        self.stable = None;
        self.stability = None;
        self.floquet_multipliers = None;
        self.lyapunov_exponent = None;
        self.details.remove("stability_from");
    }
}

/// What the exact flow says of an answer: an orbit, or none near it; and for motion of the
/// flow itself with no period found, what its Lyapunov exponent over two windows says, each
/// word only where the exponent is beyond its own error bound (the larger of the windows'
/// spread and [`crate::methods::shooting::CHAOS_EXPONENT`] a period).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// An exact periodic orbit lies within the check's tolerance of the answer.
    Orbit,
    /// No exact periodic orbit near the answer: it is no orbit of the system.
    None,
    /// No period, and the exponent is positive beyond its error bound over two windows that
    /// agree, with no stable orbit found by shooting from points of the run: chaos.
    Chaotic,
    /// No period, and the exponent is within its error bound of zero: quasi-periodic or
    /// neutral motion (an undamped model's free oscillation beside its forced one); no chaos
    /// is claimed.
    QuasiPeriodic,
    /// The motion contracts (the exponent is negative beyond its bound) onto a periodic orbit
    /// longer than the longest period the search looks for
    /// ([`crate::methods::shooting::LONG_MULTIPLE`]).
    LongPeriod,
    /// No period, and the exponent undecided after every budget (the windows disagree), or a
    /// stable orbit found that the motion did not reach within the longest budget: the
    /// answer's `transient` is true. Also an answer that claims no period itself.
    Aperiodic,
}

impl Verdict {
    /// The word in JSON and CSV: `orbit`, `none`, `chaotic`, `quasi_periodic`,
    /// `long_period` or `aperiodic`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Orbit => "orbit",
            Verdict::None => "none",
            Verdict::Chaotic => "chaotic",
            Verdict::QuasiPeriodic => "quasi_periodic",
            Verdict::LongPeriod => "long_period",
            Verdict::Aperiodic => "aperiodic",
        }
    }

    /// Every verdict, in the order of the type.
    pub const ALL: [Verdict; 6] = [
        Verdict::Orbit,
        Verdict::None,
        Verdict::Chaotic,
        Verdict::QuasiPeriodic,
        Verdict::LongPeriod,
        Verdict::Aperiodic,
    ];

    /// True for the verdicts of motion with no period found.
    pub fn is_aperiodic(self) -> bool {
        !matches!(self, Verdict::Orbit | Verdict::None)
    }
}

/// A stable periodic orbit found by Newton shooting from points of a motion that had not
/// reached it within its budget: the motion may be a long transient onto it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StableOrbit {
    /// Its period in excitation periods.
    pub period: u32,
    /// Its state (d, d') at t = 0.
    pub state: State,
    /// Its largest Floquet multiplier's modulus (below 1).
    pub spectral_radius: f64,
}

/// The exact periodic orbit a check found by Newton shooting from the answer's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NearestOrbit {
    /// Its period in excitation periods (minimal: a fixed point of P^n may repeat sooner).
    pub period: u32,
    /// Its state (d, d') at t = 0.
    pub state: State,
    /// Its amplitude (max - min) / 2.
    pub amplitude: f64,
    /// Its largest displacement d.
    pub max: f64,
    /// Its smallest displacement d.
    pub min: f64,
    /// Its mean displacement d.
    pub mean: f64,
    /// The amplitude of its line at the excitation frequency w.
    pub h1: f64,
    /// Its stability from its Floquet multipliers.
    pub stability: Stability,
    /// The Floquet multipliers of its monodromy over `period` periods, as [re, im].
    pub floquet_multipliers: Vec<[f64; 2]>,
}

/// How far an answer is from its nearest exact orbit, each part relative to that orbit's
/// amplitude (the displacement scale where the orbit stands still).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distance {
    /// The difference in amplitude.
    pub amplitude: f64,
    /// The difference in mean displacement.
    pub mean: f64,
    /// The largest difference |d_answer(t) - d_orbit(t)| over the answer's period, sampled
    /// at the same times with no shift in time (the excitation fixes the phase): an answer
    /// of the right amplitude and mean but the wrong phase or shape is far in this part.
    #[serde(default)]
    pub waveform: f64,
}

impl Distance {
    /// The largest part: what the verdict's tolerance is held against.
    pub fn largest(&self) -> f64 {
        self.amplitude.max(self.mean).max(self.waveform)
    }
}

/// An answer checked against the exact piecewise flow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExactCheck {
    /// What the exact flow says of the answer.
    pub verdict: Verdict,
    /// |P(x0) - x0| of the exact period map over the answer's own period from its own state
    /// x0 at t = 0, relative to the displacement scale (d' against that scale times w); None
    /// for an aperiodic answer.
    pub closure: Option<f64>,
    /// The exact orbit found by Newton shooting from x0, or None where Newton failed.
    pub nearest: Option<NearestOrbit>,
    /// How far the answer is from `nearest`.
    pub distance: Option<Distance>,
    /// The answer's line at the excitation frequency over the energy bound I Fp / (C j w)
    /// that every periodic orbit obeys where the bound holds (one harmonic of order j,
    /// constant mesh stiffness, no transmission error, C > 0); None elsewhere.
    pub energy_ratio: Option<f64>,
    /// The flow the check ran: `exact`, or `integration` (relative tolerance 1e-12) where the
    /// exact solver cannot take the model.
    pub flow: String,
    /// Why the verdict is `none`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl ExactCheck {
    /// True if an exact orbit lies near the answer.
    pub fn is_orbit(&self) -> bool {
        self.verdict == Verdict::Orbit
    }
}

/// Samples of d and d' over the measured window, evenly spaced from t = 0.
#[derive(Debug, Clone, Default)]
pub struct Orbit {
    /// The time between samples, in seconds.
    pub dt: f64,
    /// The states (d, d') at t = i dt.
    pub states: Vec<State>,
}

/// Where a steady-state search begins: a state at t = 0, and a method's warm start.
#[derive(Debug, Clone, Default)]
pub struct Start {
    /// The state (d, d') at t = 0 to start from.
    pub state: State,
    /// A method's own representation to start from (see [`SteadyState::warm_start`]).
    pub warm: Option<Vec<f64>>,
    /// The state is already on (or next to) an attractor, as in a sweep's next step: Newton
    /// may start from it at once. Otherwise the motion is run until it settles first, so the
    /// attractor found is the one this initial state reaches.
    pub continued: bool,
    /// A nearby orbit in any method's terms (a Fourier series in excitation time), for the
    /// frequency-domain methods to start from: `compare` passes the exact solution so every
    /// method reports the same branch of a multi-valued response.
    pub hint: Option<Series>,
}

/// Measures evenly spaced samples covering `periods` whole excitation periods. `motion`
/// gives (d, d', d'') at t from the sample state z_lo at t_lo (t_lo <= t), to locate the
/// extrema exactly where d' = 0.
pub(crate) fn measure_samples(
    model: &Model,
    method: &str,
    samples: &[State],
    dt: f64,
    periods: u32,
    motion: &dyn Fn(f64, State, f64) -> [f64; 3],
) -> SteadyState {
    let n = samples.len();
    let d: Vec<f64> = samples.iter().map(|s| s[0]).collect();
    let mean = d.iter().sum::<f64>() / n as f64;
    // Scaled before squaring, so an orbit near the largest numbers has a finite rms.
    let spread = d.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
    let rms = if spread > 0.0 && spread.is_finite() {
        spread * (d.iter().map(|x| ((x - mean) / spread).powi(2)).sum::<f64>() / n as f64).sqrt()
    } else {
        spread
    };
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
        // The extremum lies where d' changes sign between the neighbouring samples:
        // safeguarded Newton on d' (its rate d'' comes with it), bisecting where Newton leaves
        // the bracket.
        let lo = (i + n - 1) % n;
        let t_lo = if i == 0 { -dt } else { (i - 1) as f64 * dt };
        let z_lo = samples[lo];
        let velocity = |t: f64| {
            let m = motion(t_lo, z_lo, t);
            (sign * m[1], sign * m[2], m[0])
        };
        let (mut a, mut b) = (t_lo, t_lo + 2.0 * dt);
        if !(velocity(a).0 > 0.0 && velocity(b).0 < 0.0) {
            return d[i];
        }
        let mut t = t_lo + dt;
        let mut best = d[i];
        for _ in 0..40 {
            let (v, acc, x) = velocity(t);
            if sign * x > sign * best {
                best = x;
            }
            if v == 0.0 {
                break;
            }
            if v > 0.0 {
                a = t;
            } else {
                b = t;
            }
            let newton = t - v / acc;
            // A Newton step this small moves d by (v / acc)^2 acc / 2, far below its rounding:
            // converged (tested before the bracket, which a step of an ulp may not enter).
            if (newton - t).abs() <= 1e-15 * (dt + t.abs()) || b - a <= 1e-15 * (dt + a.abs()) {
                break;
            }
            t = if newton.is_finite() && newton > a && newton < b { newton } else { 0.5 * (a + b) };
        }
        best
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
    let subharmonic_half = if p.is_multiple_of(2) {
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
        stability: None,
        lyapunov_exponent: None,
        transient: false,
        lyapunov_windows: None,
        stable_orbit: None,
        rattle: crate::rattle::measure(model, samples, dt, periods),
        final_state: samples.first().copied().unwrap_or([0.0, 0.0]),
        exact_check: None,
        details: serde_json::Map::new(),
        orbit: Orbit { dt, states: samples.to_vec() },
        warm_start: None,
        series: None,
    }
}

/// Measures a series over `periods` excitation periods (its period in excitation periods,
/// doubled when odd so that w / 2 is a line).
pub fn steady_from_series(model: &Model, method: &str, series: &Series, period: u32) -> SteadyState {
    let window = if period.is_multiple_of(2) { period } else { 2 * period };
    let n = SAMPLES_PER_PERIOD * window as usize;
    let dt = model.period() * window as f64 / n as f64;
    let samples: Vec<State> = (0..n).map(|i| series.state(i as f64 * dt)).collect();
    measure_series(model, method, series, period, window, &samples)
}

/// [`steady_from_series`] for a series of the excitation period (base w), its samples taken
/// by FFT: the same measurement to rounding, at a fraction of the cost.
pub(crate) fn steady_from_periodic_series(model: &Model, method: &str, series: &Series) -> SteadyState {
    match series.sample_period(SAMPLES_PER_PERIOD) {
        Some(one_period) if series.base == model.omega => {
            let samples = [one_period.as_slice(), one_period.as_slice()].concat();
            measure_series(model, method, series, 1, 2, &samples)
        }
        _ => steady_from_series(model, method, series, 1),
    }
}

/// Measures `samples` of `series` evenly spaced over `window` excitation periods.
fn measure_series(
    model: &Model,
    method: &str,
    series: &Series,
    period: u32,
    window: u32,
    samples: &[State],
) -> SteadyState {
    let dt = model.period() * window as f64 / samples.len() as f64;
    let at = |_: f64, _: State, t: f64| series.eval(t);
    let mut s = measure_samples(model, method, samples, dt, window, &at);
    s.period = Some(period);
    s.final_state = series.state(0.0);
    s.series = Some(series.clone());
    s
}

impl Series {
    /// The measured mean and harmonics k w of a steady state, as a series in excitation time.
    pub fn from_steady(state: &SteadyState) -> Series {
        let mut series =
            Series { base: state.omega, mean: state.mean, orders: Vec::new(), sine: Vec::new(), cosine: Vec::new() };
        for line in &state.harmonics {
            // amplitude cos(k w t + phase) = A cos(phase) cos(k w t) - A sin(phase) sin(k w t)
            let (s, c) = line.phase.sin_cos();
            series.orders.push(line.order as u32);
            series.cosine.push(line.amplitude * c);
            series.sine.push(-line.amplitude * s);
        }
        series
    }
}
