//! Periodic orbits of the exact flow: the period map P^n(z) (the state n excitation periods
//! after z at t = 0) with its monodromy, Newton shooting for its fixed points, the orbit
//! measured, and the check that holds any method's answer against the exact orbit next to it.
//! The steady-state search of the time-domain methods, the exact check and the continuation
//! of exact orbits all shoot with [`newton`].

mod check;

pub use check::{
    check, check_point, check_steady, own_check, Answer, CheckSettings, CHECK_TOLERANCES, DEFAULT_CHECK_TOLERANCE,
};

use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::linalg::{solve, Mat2};
use crate::model::{Model, State};
use crate::solution::{measure_samples, SteadyState, SAMPLES_PER_PERIOD};

/// States measured against the problem's own scale, so every criterion is the same for the
/// model scaled in (d, b, forces): d against the displacement scale, d' against that times w.
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    /// The displacement scale d is measured against.
    pub d: f64,
    /// The velocity scale d' is measured against: the displacement scale times w.
    pub v: f64,
}

impl Scales {
    /// The scales of `model`.
    pub fn of(model: &Model) -> Self {
        let d = model.displacement_scale();
        Scales { d, v: d * model.omega }
    }

    /// The dimensionless size of a state (or of a difference of two).
    pub fn norm(&self, z: State) -> f64 {
        (z[0] / self.d).hypot(z[1] / self.v)
    }

    /// The dimensionless distance between two states.
    pub fn distance(&self, a: State, b: State) -> f64 {
        self.norm([a[0] - b[0], a[1] - b[1]])
    }
}

/// The longest response period the search looks for once the motion contracts without a
/// period within `max_multiple` (a stable period-16 orbit of kahraman_singh at w = 0.805 was
/// called aperiodic), in excitation periods: beyond it the verdict is `long_period`; the
/// longest an answer's period may be for the exact check too.
pub const LONG_MULTIPLE: u32 = 256;

/// The flow every answer is checked against: the exact solver, or the integrator at tight
/// tolerances where the exact solver cannot take the model (a Fourier-series mesh
/// stiffness), with the name the check reports.
pub fn reference_flow(model: &Model) -> Result<(Box<dyn Flow + Send>, &'static str)> {
    match crate::exact::ExactFlow::new(model) {
        Ok(flow) => Ok((Box::new(flow), "exact")),
        Err(Error::Unsupported { .. }) => {
            let tight = crate::integrator::Tolerances { relative: 1e-12, absolute: 1e-14, ..Default::default() };
            Ok((Box::new(crate::integrator::Integrator::new(model, tight)), "integration"))
        }
        Err(e) => Err(e),
    }
}

/// The knobs of Newton shooting on P^n(z) = z.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// The residual |P^n(z) - z| accepted, relative to 1 + |z| (both in [`Scales`] units).
    pub tolerance: f64,
    /// Iterations at most.
    pub iterations: usize,
    /// The largest step, relative to 1 + |z|: the period map is only piecewise smooth.
    pub step_limit: f64,
    /// Only a stable orbit is wanted, and only one Newton nears quickly (a search from many
    /// starts): it stops once the residual is below 1e-3 of 1 + |z| (near enough that the
    /// monodromy is the orbit's) with a multiplier outside the unit circle by more than 1e-3,
    /// or where three iterations have not halved the residual.
    pub stable_only: bool,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings { tolerance: 1e-11, iterations: 25, step_limit: 0.5, stable_only: false }
    }
}

/// A fixed point of P^n found by [`newton`].
#[derive(Debug, Clone, Copy)]
pub struct FixedPoint {
    /// The fixed point z = P^n(z), at t = 0.
    pub state: State,
    /// dP^n/dz at the fixed point.
    pub monodromy: Mat2,
    /// The residual at the start, |P^n(z0) - z0| in [`Scales`] units: how far z0 was from
    /// closing.
    pub first_residual: f64,
    /// The Newton iterations taken.
    pub iterations: usize,
}

/// What [`newton`] gives: the fixed point, or the start's own residual where it failed.
pub type Shot = std::result::Result<FixedPoint, f64>;

/// Newton on P^n(z) = z over `span` (n excitation periods) with the exact monodromy, from z.
/// A step that makes the residual worse is halved (up to four times) before it is taken:
/// near a grazing the map has kinks, and a full step can leave the basin of the orbit.
pub fn newton(flow: &dyn Flow, span: f64, mut z: State, scales: Scales, settings: &NewtonSettings) -> Shot {
    let residual_at = |z: State| -> Option<(State, Mat2, f64)> {
        let (end, m) = flow.transition(0.0, z, span).ok()?;
        let r = [end[0] - z[0], end[1] - z[1]];
        let norm = scales.norm(r);
        norm.is_finite().then_some((r, m, norm))
    };
    let Some((mut r, mut m, mut norm)) = residual_at(z) else { return Err(f64::INFINITY) };
    let first_residual = norm;
    for iteration in 0..=settings.iterations {
        let scale = 1.0 + scales.norm(z);
        if norm <= settings.tolerance * scale {
            return Ok(FixedPoint { state: z, monodromy: m, first_residual, iterations: iteration });
        }
        if iteration == settings.iterations {
            break;
        }
        if settings.stable_only {
            let unstable = norm <= 1e-3 * scale && crate::linalg::spectral_radius(&m) > 1.0 + 1e-3;
            if unstable || (iteration == 3 && norm > 0.5 * first_residual) {
                break;
            }
        }
        // (M - I) dz = -r
        let a = [[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]];
        let Some(dz) = solve(&a, [-r[0], -r[1]]) else { break };
        let size = scales.norm(dz);
        let limit = settings.step_limit * scale;
        let mut lambda = if size > limit { limit / size } else { 1.0 };
        let mut taken = None;
        for _ in 0..5 {
            let trial = [z[0] + lambda * dz[0], z[1] + lambda * dz[1]];
            if let Some((tr, tm, tn)) = residual_at(trial) {
                if tn < norm || taken.is_none() && tn < 2.0 * norm {
                    taken = Some((trial, tr, tm, tn));
                    if tn < norm {
                        break;
                    }
                }
            }
            lambda *= 0.5;
        }
        let Some((trial, tr, tm, tn)) = taken else { break };
        (z, r, m, norm) = (trial, tr, tm, tn);
    }
    Err(first_residual)
}

/// The smallest divisor p of n with P^p(z) = z (within `gap` relative to 1 + |z|), and the
/// monodromy over p periods; (n, monodromy) where none repeats sooner.
pub fn minimal_period(
    flow: &dyn Flow,
    period: f64,
    z: State,
    multiple: u32,
    monodromy: Mat2,
    gap: f64,
    scales: Scales,
) -> Result<(u32, Mat2)> {
    let scale = 1.0 + scales.norm(z);
    for p in (1..multiple).filter(|p| multiple.is_multiple_of(*p)) {
        let (end, m) = flow.transition(0.0, z, period * p as f64)?;
        if scales.distance(end, z) < gap * scale {
            return Ok((p, m));
        }
    }
    Ok((multiple, monodromy))
}

/// Samples `periods` excitation periods of the flow from z at t = 0 and measures them
/// (extrema located where d' = 0 between samples). `closing_after`, when given, adds the
/// state at that time (within the window) as the second value: the period map's image.
pub fn measure_window(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    periods: u32,
    closing_after: Option<f64>,
) -> Result<(SteadyState, Option<State>)> {
    measure_sampled(flow, model, method, z, periods, SAMPLES_PER_PERIOD, closing_after)
}

/// [`measure_window`] with `per_period` samples an excitation period.
pub fn measure_sampled(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    periods: u32,
    per_period: usize,
    closing_after: Option<f64>,
) -> Result<(SteadyState, Option<State>)> {
    let (samples, image) = sample_periods(flow, model, z, periods, per_period, closing_after)?;
    Ok((measure_run(flow, model, method, z, periods, &samples), image))
}

/// [`measure_window`] of a period-m orbit of P^m (z at t = 0) over `periods`, a multiple of
/// m: m periods of the flow are sampled and measured, and its samples repeated to fill the
/// window (the orbit closes to the shot's tolerance, and the image at m periods, returned,
/// lets the check say how well). Its line at w / 2 where m is odd is zero, as it is.
pub fn measure_orbit(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    multiple: u32,
    periods: u32,
) -> Result<(SteadyState, Option<State>)> {
    if multiple == 0 || !periods.is_multiple_of(multiple) {
        return measure_window(flow, model, method, z, periods, Some(model.period() * multiple as f64));
    }
    let span = model.period() * multiple as f64;
    let (one, image) = sample_periods(flow, model, z, multiple, SAMPLES_PER_PERIOD, Some(span))?;
    let mut state = measure_run(flow, model, method, z, multiple, &one);
    let copies = (periods / multiple) as usize;
    state.orbit.states = one.iter().copied().cycle().take(one.len() * copies).collect();
    Ok((state, image))
}

/// `per_period` evenly spaced samples an excitation period of the flow over `periods`
/// periods from z at t = 0 (the first at t = 0), and the state at `closing_after` where given
/// (within the window). A state beyond the growth bound ends the run: the response is
/// unbounded.
pub fn sample_periods(
    flow: &dyn Flow,
    model: &Model,
    z: State,
    periods: u32,
    per_period: usize,
    closing_after: Option<f64>,
) -> Result<(Vec<State>, Option<State>)> {
    let period = model.period();
    let n = per_period * periods as usize;
    let dt = period * periods as f64 / n as f64;
    let mut times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let end = period * periods as f64;
    let closing = closing_after.filter(|t| *t > 0.0 && *t <= end);
    if let Some(t) = closing {
        times.push(t);
        if t < end {
            times.sort_by(f64::total_cmp);
        }
    }
    let growth = crate::growth::Growth::new(model, z);
    let run = flow.run(0.0, z, end, &times, false).map_err(|e| growth.explain(model, e, end))?;
    for (s, &t) in run.samples.iter().zip(&times) {
        growth.check(model, *s, t)?;
    }
    let mut samples = run.samples;
    if closing == Some(end) && times.last() == Some(&end) {
        // The image at the end is the run's own end state (closed form where the flow has one;
        // a sample there may come from a stepper, a rounding or two off).
        samples.pop();
        return Ok((samples, Some(run.end)));
    }
    let image = closing.map(|t| {
        let i = times.iter().position(|x| *x == t).unwrap_or(0);
        samples.remove(i)
    });
    Ok((samples, image))
}

/// Measures samples of the flow evenly spaced over `periods` excitation periods from z at
/// t = 0 (the first at t = 0), as [`measure_sampled`] takes them.
pub fn measure_run(
    flow: &dyn Flow,
    model: &Model,
    method: &str,
    z: State,
    periods: u32,
    samples: &[State],
) -> SteadyState {
    let dt = model.period() * periods as f64 / samples.len() as f64;
    let fs = model.restoring_function();
    let refine = |t_lo: f64, z_lo: State, t: f64| -> [f64; 3] {
        let z = flow.run(t_lo, z_lo, t, &[], false).map(|r| r.end).unwrap_or(z_lo);
        let e = model.transmission_error_at(t)[0];
        let acceleration = model.force(t)
            - model.damping_per_inertia() * z[1]
            - model.stiffness_per_inertia() * model.mesh_stiffness(t) * fs.value(z[0] - e);
        [z[0], z[1], acceleration]
    };
    let mut state = measure_samples(model, method, samples, dt, periods, &refine);
    state.final_state = z;
    state
}
