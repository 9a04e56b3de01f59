//! The five solution methods behind one interface. The sweep, the compare view, the command
//! line and the view use [`Method`] without knowing which method runs. A new method is one new
//! file here and one line in [`METHODS`].

pub mod config;
pub mod exact;
pub mod group;
pub mod hbm;
pub mod integration;
pub mod perturbation;
pub mod ritz;
pub mod settings;
pub mod shooting;
pub(crate) mod time_domain;

use crate::control::Control;
use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::model::{Model, State};
use crate::response::{FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::{Start, SteadyState};
pub use settings::{Choice, Kind, Settings, Spec, Value};

/// What `check_tolerance` means, for every method whose answers the exact check holds.
pub const CHECK_TOLERANCE_DESCRIPTION: &str = "largest distance (relative to the orbit's amplitude) of an answer from the exact orbit Newton shooting finds from its state, for the verdict `orbit`";

/// The values `check_tolerance` takes: [`crate::periodic::CHECK_TOLERANCES`], by factors.
pub(crate) fn check_tolerance_kind() -> Kind {
    Kind::Float {
        min: *crate::periodic::CHECK_TOLERANCES.start(),
        max: *crate::periodic::CHECK_TOLERANCES.end(),
        log: true,
    }
}

/// What a method can tell, so views it cannot give say so instead of drawing nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// Solves the initial value problem (a transient), not only the periodic steady state.
    pub transient: bool,
    /// Knows the stability (Floquet multipliers) of the orbits it finds.
    pub stability: bool,
    /// Resolves every harmonic of the response, not only the main ones.
    pub full_spectrum: bool,
}

/// A trajectory advanced piece by piece, so a long time response streams instead of being
/// held whole.
pub trait Trajectory: Send {
    /// The states at `times`: ascending, none before the last time of the previous call.
    fn advance(&mut self, times: &[f64], control: &Control) -> Result<Vec<State>>;
}

/// Times a trajectory is asked for: finite, ascending, none before `since` (where the last
/// call ended), and a span the model allows in one run. The error names the first bad time.
pub(crate) fn check_times(model: &Model, times: &[f64], since: f64) -> Result<()> {
    let mut last = since;
    for (i, &t) in times.iter().enumerate() {
        if !t.is_finite() || t < last {
            let why = if !t.is_finite() {
                "is not finite".to_string()
            } else if i == 0 {
                format!("is before {since}, where the trajectory is")
            } else {
                format!("is before the time before it ({last}): times must ascend")
            };
            return Err(Error::Input(format!("the time response: time {i} = {t} {why}")));
        }
        last = t;
    }
    model.check_run(last - since, "the time response")
}

/// The trajectory of a periodic approximation: its series evaluated at any time.
pub struct SeriesTrajectory(pub Series);

impl Trajectory for SeriesTrajectory {
    fn advance(&mut self, times: &[f64], control: &Control) -> Result<Vec<State>> {
        control.check()?;
        if let Some((i, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(Error::Input(format!("the time response: time {i} = {t} is not finite")));
        }
        Ok(times.iter().map(|&t| self.0.state(t)).collect())
    }
}

/// One solution method.
pub trait Method: Send + Sync {
    /// The registry name, e.g. `exact`.
    fn name(&self) -> &'static str;

    /// What the method can do beyond a steady state.
    fn capabilities(&self) -> Capabilities;

    /// The trajectory from `initial` at t = 0. Methods without a transient give their periodic
    /// steady-state approximation.
    fn trajectory(&self, model: &Model, initial: State, control: &Control) -> Result<Box<dyn Trajectory>>;

    /// The trajectory from `initial` at t = 0, at `times` (ascending, >= 0).
    fn time_response(&self, model: &Model, initial: State, times: &[f64], control: &Control) -> Result<Vec<State>> {
        self.trajectory(model, initial, control)?.advance(times, control)
    }

    /// The steady state at `model.omega`, reached from `start`.
    ///
    /// ```
    /// use backlash::{methods, Control, Model, Start};
    /// // The paper's Table 1 with b = 0.1 at w = 0.85, from rest.
    /// let model = Model { omega: 0.85, ..Model::default() }.with_half_backlash(0.1);
    /// let exact = methods::build_with("exact", &[]).unwrap();
    /// let steady = exact.steady(&model, &Start::default(), &Control::new()).unwrap();
    /// assert_eq!(steady.period, Some(1));
    /// assert!((steady.amplitude - 0.0632).abs() < 1e-3);
    /// assert_eq!(steady.stable, Some(true));
    /// ```
    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState>;

    /// The flow a time-domain method solves with (None for the frequency-domain methods).
    fn flow(&self, _model: &Model) -> Option<Result<Box<dyn crate::flow::Flow + Send>>> {
        None
    }

    /// How strictly the method's answers are held against the exact flow (`check_tolerance`).
    fn check_settings(&self) -> crate::periodic::CheckSettings {
        crate::periodic::CheckSettings::default()
    }

    /// The method's own frequency response (continuation, closed form) where it has one;
    /// `None` means the generic sweep of [`crate::sweep::sweep`] applies.
    fn frequency_response(
        &self,
        _model: &Model,
        _request: &SweepRequest,
        _initial: State,
        _control: &Control,
        _sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Option<Result<FrequencyResponse>> {
        None
    }
}

/// A registry entry: how to describe, configure and build a method.
pub struct MethodInfo {
    /// The registry name, e.g. `exact`, as `--method` takes it.
    pub name: &'static str,
    /// The method's title, for display.
    pub title: &'static str,
    /// The title in a few letters, for narrow views.
    pub short: &'static str,
    /// One line on what the method does.
    pub summary: &'static str,
    /// The method's settings, at their defaults.
    pub specs: fn() -> Vec<Spec>,
    /// Turns the settings into the method's typed configuration, once.
    pub build: fn(&Settings) -> Result<Box<dyn Method>>,
    /// What the view shows of the method beyond its answers.
    pub hooks: Hooks,
}

/// What a method tells the view about itself, so that the view never asks for it by name.
#[derive(Clone, Copy)]
pub struct Hooks {
    /// The polynomial fit of fs the method solves with under these settings, if any.
    pub fit: fn(&Settings) -> Option<FitUse>,
    /// The numbers of its answers' `details` worth showing, in order.
    pub reports: &'static [Report],
}

/// A method with nothing to add: no fit, no reported details.
pub(crate) const NO_HOOKS: Hooks = Hooks { fit: |_| None, reports: &[] };

/// A polynomial fit of fs that a method solves with.
#[derive(Debug, Clone, PartialEq)]
pub struct FitUse {
    /// The polynomial's order.
    pub order: u32,
    /// The half-width of u it is fitted over, where the settings fix it.
    pub range: Option<f64>,
    /// The key of the answer's `details` holding the half-width the answer used, where the
    /// settings leave it to the answer.
    pub answer_range: Option<&'static str>,
    /// How the view names it.
    pub label: String,
}

/// A number of a method's answers' `details` worth showing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    /// Its key in `details`.
    pub key: &'static str,
    /// Its label in a readout.
    pub label: &'static str,
}

/// The method every other is measured against: the exact piecewise flow.
pub const REFERENCE: &str = exact::INFO.name;

/// Every method, in the order the view and `compare` show them.
pub const METHODS: &[MethodInfo] = &[exact::INFO, integration::INFO, perturbation::INFO, ritz::INFO, hbm::INFO];

/// The registry entry for `name`.
pub fn info(name: &str) -> Result<&'static MethodInfo> {
    METHODS.iter().find(|m| m.name == name).ok_or_else(|| {
        let names: Vec<&str> = METHODS.iter().map(|m| m.name).collect();
        Error::Input(format!("unknown method `{name}`; valid: {}", names.join(", ")))
    })
}

/// Default settings of a method.
pub fn default_settings(name: &str) -> Result<Settings> {
    let info = info(name)?;
    Ok(Settings::new(info.name, (info.specs)()))
}

/// Builds a method from its settings.
pub fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    (info(settings.method)?.build)(settings)
}

/// The flow that gives the monodromy and the reference orbit of a model: the exact solver,
/// or the integrator at tight tolerances where the exact solver cannot take the model (a
/// Fourier-series mesh stiffness).
pub(crate) fn reference_flow(model: &Model) -> Result<Box<dyn crate::flow::Flow + Send>> {
    crate::periodic::reference_flow(model).map(|(flow, _)| flow)
}

/// The monodromy over `periods` excitation periods of the reference flow from a periodic
/// approximation's state at t = 0 (harmonic balance locates its bifurcations with it).
pub(crate) fn monodromy_of(model: &Model, series: &Series, periods: u32) -> Option<crate::linalg::Mat2> {
    let flow = reference_flow(model).ok()?;
    flow.transition(0.0, series.state(0.0), model.period() * periods as f64).ok().map(|(_, m)| m)
}

/// Refuses a periodic approximation that never leaves a stage whose k(t) pumps energy in (a
/// Floquet multiplier outside the unit circle) where the reference flow from it grows
/// without bound: the response there is unbounded, and the orbit is no answer. An orbit that
/// coexists with a bounded attractor is kept (its stability says unstable).
pub(crate) fn refuse_unbounded(model: &Model, state: &SteadyState, control: &Control) -> Result<()> {
    let Some(stage) = crate::growth::confined(model, &state.orbit.states, state.orbit.dt) else { return Ok(()) };
    if stage.modulus <= 1.0 {
        return Ok(());
    }
    let flow = reference_flow(model)?;
    let period = model.period();
    let scale = model.displacement_scale();
    // Long enough for rounding to grow to the bound at this multiplier, and a margin.
    let periods = (2.0 * (1e30f64).ln() / stage.modulus.ln()).ceil().min(4000.0) as usize;
    // Off the orbit by a little on either side, so the motion leaves it along its unstable
    // direction: unbounded only where both sides grow without bound.
    let mut last = None;
    for side in [1.0, -1.0] {
        let mut z = [state.final_state[0] + side * 1e-9 * scale, state.final_state[1]];
        let growth = crate::growth::Growth::new(model, z);
        let escaped = (1..=periods).try_for_each(|n| -> Result<()> {
            control.check()?;
            let t = n as f64 * period;
            z = flow.run(0.0, z, period, &[], false).map_err(|e| growth.explain(model, e, t))?.end;
            growth.check(model, z, t)
        });
        match escaped {
            Err(e) if e.is_unbounded() => last = Some(e),
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            _ => return Ok(()),
        }
    }
    last.map_or(Ok(()), Err)
}

/// The time-domain method for a model's reference steady state: `exact`, or `integration`
/// at tight tolerances where the exact solver cannot take the model.
pub fn reference_method(model: &Model) -> Result<Box<dyn Method>> {
    reference_with(model, &[])
}

/// [`reference_method`] for a starting guess: the same search and verdicts, but no budget
/// beyond `max_periods` for motion with no period (a guess needs no long transient followed to
/// its end; a chaotic motion would otherwise run four budgets).
pub(crate) fn reference_guess(model: &Model) -> Result<Box<dyn Method>> {
    reference_with(model, &[("transient_budget", "1")])
}

fn reference_with(model: &Model, options: &[(&str, &str)]) -> Result<Box<dyn Method>> {
    if crate::exact::ExactFlow::new(model).is_ok() {
        build_with("exact", options)
    } else {
        let tight = [("rtol", "1e-12"), ("atol", "1e-14")];
        build_with("integration", &[&tight[..], options].concat())
    }
}

/// Builds a method by name with `KEY=VALUE` options applied (the command line's `--opt`).
///
/// ```
/// use backlash::methods::build_with;
/// let hbm = build_with("hbm", &[("harmonics", "50")]).unwrap();
/// assert_eq!(hbm.name(), "hbm");
/// let bad = build_with("ritz", &[("force", "poly7")]);
/// assert!(bad.err().unwrap().to_string().contains("exact, poly1, poly3, poly5"));
/// ```
pub fn build_with(name: &str, options: &[(&str, &str)]) -> Result<Box<dyn Method>> {
    let mut settings = default_settings(name)?;
    for (i, (key, value)) in options.iter().enumerate() {
        if let Some((_, first)) = options[..i].iter().find(|(k, _)| k == key) {
            return Err(Error::Input(format!(
                "setting `{key}` of `{name}` is given twice ({first} and {value}): give it once"
            )));
        }
        settings.set(key, value)?;
    }
    build(&settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every method builds with its defaults and with every word of every choice: a word a
    /// spec lists that the method's enum does not take fails here.
    #[test]
    fn every_method_builds_with_every_choice() {
        for info in METHODS {
            let defaults = default_settings(info.name).unwrap();
            build(&defaults).unwrap_or_else(|e| panic!("{}: {e}", info.name));
            for spec in &defaults.specs {
                if let Kind::Choice(words) = spec.kind {
                    for word in words {
                        let mut s = defaults.clone();
                        s.set(spec.key, word).unwrap();
                        build(&s).unwrap_or_else(|e| panic!("{} {}={word}: {e}", info.name, spec.key));
                    }
                }
            }
        }
    }
}
