//! The exact check: an answer's own state x0 at t = 0 run through the exact period map over
//! its own period (the closure), Newton shooting from x0 to the exact orbit next to it, the
//! distance between the two in amplitude, mean and the whole waveform, and the energy bound.
//! The verdict is `orbit` only where an exact orbit lies within the tolerance in each part;
//! stability is that orbit's.

use super::{measure_run, minimal_period, newton, reference_flow, sample_periods, NewtonSettings, Scales};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::model::{MeshStiffness, Model, State};
use crate::response::SweepPoint;
use crate::solution::{Distance, ExactCheck, NearestOrbit, Stability, SteadyState, Verdict};

/// The default largest distance of an answer from its exact orbit (relative to the orbit's
/// amplitude) that still counts as that orbit: 5 %.
pub const DEFAULT_CHECK_TOLERANCE: f64 = 0.05;

/// Samples an excitation period of the nearest orbit's measurement and of the waveform
/// distance, at least: more where a frequency present would alias ([`check_samples`]).
const CHECK_SAMPLES: usize = 128;

/// How strict the check is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckSettings {
    /// The largest [`Distance::largest`] (and energy-bound excess) of an `orbit` verdict.
    pub tolerance: f64,
}

impl Default for CheckSettings {
    fn default() -> Self {
        CheckSettings { tolerance: DEFAULT_CHECK_TOLERANCE }
    }
}

impl CheckSettings {
    /// The tolerance in the range `--opt check_tolerance` allows ([`CHECK_TOLERANCES`]).
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance.is_finite() && CHECK_TOLERANCES.contains(&self.tolerance)) {
            return Err(Error::Input(format!(
                "check settings: tolerance = {}: a distance relative to the orbit's amplitude from {:e} to {}",
                self.tolerance,
                CHECK_TOLERANCES.start(),
                CHECK_TOLERANCES.end()
            )));
        }
        Ok(())
    }
}

/// The tolerances a check may be given (`--opt check_tolerance`).
pub const CHECK_TOLERANCES: std::ops::RangeInclusive<f64> = 1e-9..=1.0;

/// What a check needs of an answer.
#[derive(Debug, Clone, Copy)]
pub struct Answer<'a> {
    /// The answer's state (d, d') at t = 0 (modulo the excitation period).
    pub state: State,
    /// Its period in excitation periods; None for an answer with no period.
    pub period: Option<u32>,
    /// Its amplitude (max - min) / 2.
    pub amplitude: f64,
    /// Its mean displacement.
    pub mean: f64,
    /// The amplitudes of its lines at w, 2 w and 3 w.
    pub lines: [f64; 3],
    /// Its waveform d(t) (t from 0, in excitation time), where the answer is a series; an
    /// answer without one (a time-domain method's state) is held by the exact flow's motion
    /// from its state.
    pub waveform: Option<&'a Series>,
}

impl<'a> Answer<'a> {
    /// What a check needs of a steady state.
    pub fn of_steady(s: &'a SteadyState) -> Answer<'a> {
        Answer {
            state: s.final_state,
            period: s.period,
            amplitude: s.amplitude,
            mean: s.mean,
            lines: [1, 2, 3].map(|j| line(s, j)),
            waveform: s.series.as_ref(),
        }
    }

    /// What a check needs of a sweep row.
    pub fn of_point(p: &'a SweepPoint) -> Answer<'a> {
        Answer {
            state: p.state,
            period: p.period,
            amplitude: p.amplitude,
            mean: p.mean,
            lines: [p.h1, p.h2, p.h3],
            waveform: p.waveform.as_ref(),
        }
    }
}

/// Samples an excitation period for a check: [`CHECK_SAMPLES`], or four times the highest
/// multiple of w present where that is more (the excitation's orders, the mesh's and the
/// transmission error's orders times z, the answer's own top line), so that no line aliases.
pub(crate) fn check_samples(model: &Model, waveform: Option<&Series>) -> usize {
    let harmonics = model.harmonics.iter().map(|h| h.order as f64).fold(0.0, f64::max);
    let mesh_orders = match &model.mesh {
        MeshStiffness::Fourier(terms) => terms.iter().map(|t| t.order).max().unwrap_or(0),
        MeshStiffness::Rectangular { .. } | MeshStiffness::Constant => 0,
    };
    let te_orders = model.transmission_error.iter().map(|t| t.order).max().unwrap_or(0);
    let mesh = mesh_orders.max(te_orders) as f64 * model.mesh_order as f64;
    let own = waveform.map_or(0.0, |s| s.orders.iter().copied().max().unwrap_or(0) as f64 * s.base / model.omega);
    let top = harmonics.max(mesh).max(own);
    let wanted = (4.0 * top).ceil();
    if wanted.is_finite() && wanted > CHECK_SAMPLES as f64 {
        wanted as usize
    } else {
        CHECK_SAMPLES
    }
}

/// The energy bound: over a period of any periodic orbit the power the excitation puts in
/// equals the power the damper takes out, so with one harmonic Fp_j sin(j w t + phi), a
/// restoring force of d alone (constant k, e = 0) and C > 0, the line at j w obeys
/// A_j <= I Fp_j / (C j w). Returns A_j over that bound, where it holds.
fn energy_ratio(model: &Model, harmonic_amplitude: impl Fn(u32) -> f64) -> Option<f64> {
    let [h] = model.harmonics.as_slice() else { return None };
    let applies = model.mesh == MeshStiffness::Constant
        && model.transmission_error.is_empty()
        && model.damping > 0.0
        && h.amplitude != 0.0;
    if !applies {
        return None;
    }
    let w = h.order as f64 * model.omega;
    let bound = h.amplitude.abs() / (model.damping_per_inertia() * w);
    Some(harmonic_amplitude(h.order) / bound)
}

/// The line at order j of a measured state (j = 1 is the excitation frequency).
fn line(s: &SteadyState, order: u32) -> f64 {
    s.harmonics.get(order as usize - 1).map_or(0.0, |l| l.amplitude)
}

/// The nearest orbit in a check's terms, from its measured window and monodromy.
fn nearest_from(s: &SteadyState, period: u32, monodromy: &crate::linalg::Mat2, undamped: bool) -> NearestOrbit {
    let radius = crate::linalg::spectral_radius(monodromy);
    NearestOrbit {
        period,
        state: s.final_state,
        amplitude: s.amplitude,
        max: s.max,
        min: s.min,
        mean: s.mean,
        h1: line(s, 1),
        stability: Stability::of(radius, undamped),
        floquet_multipliers: crate::linalg::eigenvalues(monodromy).to_vec(),
    }
}

/// The distance of an answer from an orbit, relative to the orbit's amplitude (with the
/// displacement scale times 1e-6 as its floor, for an orbit that stands still): amplitude,
/// mean, and the largest pointwise difference of the answer's displacement `answer_at` (sample
/// index to d) from the orbit's `samples`.
fn distance(
    model: &Model,
    answer: &Answer,
    orbit: &NearestOrbit,
    answer_at: impl Fn(usize) -> f64,
    samples: &[State],
) -> Distance {
    let unit = orbit.amplitude.abs().max(1e-6 * model.displacement_scale());
    let worst = samples.iter().enumerate().map(|(i, z)| (answer_at(i) - z[0]).abs()).fold(0.0, f64::max);
    Distance {
        amplitude: (answer.amplitude - orbit.amplitude).abs() / unit,
        mean: (answer.mean - orbit.mean).abs() / unit,
        waveform: worst / unit,
    }
}

/// Checks an answer against the exact flow at `model.omega`.
pub fn check(model: &Model, answer: &Answer, settings: &CheckSettings, control: &Control) -> Result<ExactCheck> {
    control.check()?;
    settings.validate()?;
    if !answer.state.iter().all(|x| x.is_finite()) {
        return Err(Error::Input(format!("the check: the answer's state {:?} is not finite", answer.state)));
    }
    if let Some(n) = answer.period {
        if !(1..=super::LONG_MULTIPLE).contains(&n) {
            return Err(Error::Input(format!(
                "the check: the answer's period {n} must be from 1 to {} excitation periods",
                super::LONG_MULTIPLE
            )));
        }
        // The check runs the exact flow over the answer's period (and a window of its own).
        model.check_run(model.period() * (2 * n) as f64, "the exact check")?;
    }
    let (flow, flow_name) = reference_flow(model)?;
    let energy =
        energy_ratio(model, |j| answer.lines.get(j as usize - 1).copied().unwrap_or(f64::NAN)).filter(|r| !r.is_nan());
    let Some(n) = answer.period else {
        return Ok(ExactCheck {
            verdict: Verdict::Aperiodic,
            closure: None,
            nearest: None,
            distance: None,
            energy_ratio: None,
            flow: flow_name.to_string(),
            reason: None,
        });
    };
    let scales = Scales::of(model);
    let period = model.period();
    let shot = newton(flow.as_ref(), period * n as f64, answer.state, scales, &NewtonSettings::default());
    let closure = match &shot {
        Ok(f) => f.first_residual,
        Err(r) => *r,
    };
    let none = |reason: String, nearest: Option<NearestOrbit>, distance: Option<Distance>| ExactCheck {
        verdict: Verdict::None,
        closure: Some(closure),
        nearest,
        distance,
        energy_ratio: energy,
        flow: flow_name.to_string(),
        reason: Some(reason),
    };
    let Ok(fixed) = shot else {
        return Ok(none(
            format!("Newton shooting on the exact period map from the answer's state found no orbit (closure {closure:.3e})"),
            None,
            None,
        ));
    };
    let (p, monodromy) = minimal_period(flow.as_ref(), period, fixed.state, n, fixed.monodromy, 1e-8, scales)?;
    // The extrema are located exactly between samples; the mean and the line at w of an
    // orbit whose force is continuous converge as N^-4 in the samples, so 128 a period give
    // them to about 1e-8 of the amplitude, far inside any tolerance of the verdict. The
    // waveform is compared over the answer's own n periods at the same samples.
    let per_period = check_samples(model, answer.waveform);
    let (samples, _) = sample_periods(flow.as_ref(), model, fixed.state, n, per_period, None)?;
    let own = &samples[..p as usize * per_period];
    let measured = measure_run(flow.as_ref(), model, flow_name, fixed.state, p, own);
    let orbit = nearest_from(&measured, p, &monodromy, model.damping == 0.0);
    let dt = period * n as f64 / samples.len() as f64;
    let d = match answer.waveform {
        Some(waveform) => distance(model, answer, &orbit, |i| waveform.eval(i as f64 * dt)[0], &samples),
        // An answer that is a state (a time-domain method's): its waveform is the motion the
        // exact flow makes from it over its n periods.
        None => {
            let (from_answer, _) = sample_periods(flow.as_ref(), model, answer.state, n, per_period, None)?;
            distance(model, answer, &orbit, |i| from_answer[i][0], &samples)
        }
    };
    let tolerance = settings.tolerance;
    if d.largest() > tolerance {
        let part = if d.waveform >= d.amplitude.max(d.mean) {
            "its waveform differs from"
        } else if d.amplitude >= d.mean {
            "its amplitude differs from"
        } else {
            "its mean differs from"
        };
        let reason = format!(
            "{part} the nearest exact orbit's (amplitude {}, mean {}) by {} of that amplitude (tolerance {})",
            crate::error::number(orbit.amplitude),
            crate::error::number(orbit.mean),
            crate::error::number(d.largest()),
            crate::error::number(tolerance)
        );
        return Ok(none(reason, Some(orbit), Some(d)));
    }
    if let Some(ratio) = energy.filter(|r| *r > 1.0 + tolerance) {
        let reason = format!(
            "its line at w is {} times the energy bound I Fp / (C w) that every orbit obeys",
            crate::error::number(ratio)
        );
        return Ok(none(reason, Some(orbit), Some(d)));
    }
    Ok(ExactCheck {
        verdict: Verdict::Orbit,
        closure: Some(closure),
        nearest: Some(orbit),
        distance: Some(d),
        energy_ratio: energy,
        flow: flow_name.to_string(),
        reason: None,
    })
}

/// The check of the exact flow's own orbit (and of any flow's motion with no period): the orbit is its own nearest, and the
/// closure is that of its own flow (`image` is P^n(x0)); aperiodic where it has no period.
pub fn own_check(
    model: &Model,
    flow_name: &str,
    state: &SteadyState,
    image: Option<State>,
    monodromy: Option<&crate::linalg::Mat2>,
) -> ExactCheck {
    let energy = energy_ratio(model, |j| line(state, j));
    let (Some(p), Some(m)) = (state.period, monodromy) else {
        return ExactCheck {
            verdict: Verdict::Aperiodic,
            closure: None,
            nearest: None,
            distance: None,
            energy_ratio: None,
            flow: flow_name.to_string(),
            reason: None,
        };
    };
    let closure = image.map(|z| Scales::of(model).distance(z, state.final_state));
    ExactCheck {
        verdict: Verdict::Orbit,
        closure,
        nearest: Some(nearest_from(state, p, m, model.damping == 0.0)),
        distance: Some(Distance { amplitude: 0.0, mean: 0.0, waveform: 0.0 }),
        energy_ratio: energy,
        flow: flow_name.to_string(),
        reason: None,
    }
}

/// Checks a frequency-domain method's steady state and puts the verdict's consequences in
/// it: the stability, multipliers and Lyapunov exponent of the exact orbit where the verdict
/// is `orbit`, none at all where it is `none`.
pub fn check_steady(model: &Model, state: &mut SteadyState, settings: &CheckSettings, control: &Control) -> Result<()> {
    let result = check(model, &Answer::of_steady(state), settings, control)?;
    state.forget_stability();
    if let (Verdict::Orbit, Some(orbit)) = (result.verdict, &result.nearest) {
        state.stability = Some(orbit.stability);
        state.stable = orbit.stability.as_stable();
        state.floquet_multipliers = Some(orbit.floquet_multipliers.clone());
        state.lyapunov_exponent = Some(orbit_exponent(model, orbit));
        state.details.insert("stability_from".into(), serde_json::json!(STABILITY_FROM));
    }
    state.exact_check = Some(result);
    Ok(())
}

/// The largest Floquet exponent of an exact orbit: from its multipliers, or, where they are
/// damped below what one product resolves (exp(-(C/I) T) underflows at slow excitations),
/// from the monodromy in rescaled pieces: always finite.
fn orbit_exponent(model: &Model, orbit: &NearestOrbit) -> f64 {
    let span = model.period() * orbit.period as f64;
    let radius = orbit.floquet_multipliers.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max);
    if radius > 1e-6 {
        return radius.ln() / span;
    }
    let pieces = crate::flow::pieces_for(model.damping_per_inertia(), span);
    reference_flow(model)
        .and_then(|(flow, _)| crate::flow::log_spectral_radius(flow.as_ref(), 0.0, orbit.state, span, pieces))
        .map_or(-model.damping_per_inertia() / 2.0, |l| l / span)
}

/// Where a checked answer's stability comes from, as its details say it.
pub(crate) const STABILITY_FROM: &str = "the exact orbit the check found from the answer's state at t = 0";

/// Checks one row of a frequency response (at its own w) in place, as [`check_steady`].
pub fn check_point(model: &Model, point: &mut SweepPoint, settings: &CheckSettings, control: &Control) -> Result<()> {
    if point.is_unbounded() {
        return Ok(()); // no state to check: the response grows without bound
    }
    let here = Model { omega: point.omega, ..model.clone() };
    let result = check(&here, &Answer::of_point(point), settings, control)?;
    point.waveform = None;
    point.stable = None;
    point.stability = None;
    point.lyapunov_exponent = None;
    if let (Verdict::Orbit, Some(orbit)) = (result.verdict, &result.nearest) {
        point.stability = Some(orbit.stability);
        point.stable = orbit.stability.as_stable();
        point.lyapunov_exponent = Some(orbit_exponent(&here, orbit));
    }
    point.exact_check = Some(result);
    Ok(())
}
