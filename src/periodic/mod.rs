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
use crate::linalg::Mat2;
use crate::model::{Model, State};
use crate::solution::{measure_samples, SteadyState, SAMPLES_PER_PERIOD};
use crate::space::Space;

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

    /// The units of each entry of a state: what [`crate::orbit`] measures sizes in.
    pub fn units(&self) -> State {
        [self.d, self.v]
    }

    /// The dimensionless size of a state (or of a difference of two).
    pub fn norm(&self, z: State) -> f64 {
        z.norm_in(&self.units())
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
pub(crate) fn reference_flow(model: &Model) -> Result<(Box<dyn Flow + Send>, &'static str)> {
    match crate::exact::ExactFlow::new(model) {
        Ok(flow) => Ok((Box::new(flow), "exact")),
        Err(Error::Unsupported { .. }) => {
            let tight = crate::integrator::Tolerances { relative: 1e-12, absolute: 1e-14, ..Default::default() };
            Ok((Box::new(crate::integrator::Integrator::new(model, tight)), "integration"))
        }
        Err(e) => Err(e),
    }
}

pub use crate::orbit::NewtonSettings;

/// [`crate::orbit::newton`] on one gear pair's period map over `span`, in its [`Scales`].
pub fn newton(
    flow: &dyn Flow,
    span: f64,
    z: State,
    scales: Scales,
    settings: &NewtonSettings,
) -> crate::orbit::Shot<State> {
    crate::orbit::newton(flow, span, z, &scales.units(), settings)
}

/// [`crate::orbit::minimal_period`] of a fixed point of one gear pair's P^n, in its [`Scales`].
pub fn minimal_period(
    flow: &dyn Flow,
    period: f64,
    z: State,
    multiple: u32,
    monodromy: Mat2,
    gap: f64,
    scales: Scales,
) -> Result<(u32, Mat2)> {
    crate::orbit::minimal_period(flow, period, &z, multiple, monodromy, gap, &scales.units())
}

/// Samples `periods` excitation periods of the flow from z at t = 0 and measures them
/// (extrema located where d' = 0 between samples). `closing_after`, when given, adds the
/// state at that time (within the window) as the second value: the period map's image.
pub(crate) fn measure_window(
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
pub(crate) fn measure_sampled(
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
pub(crate) fn measure_orbit(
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
pub(crate) fn sample_periods(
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
pub(crate) fn measure_run(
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
