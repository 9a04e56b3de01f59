//! The two time-domain methods (exact, integration) as one generic method over the [`Flow`]
//! they run: the steady-state search settings, running the flow with cancellation checks, and
//! the [`Method`] implementation itself.

use super::settings::{Kind, Settings, Spec, Value};
use super::shooting::{find_steady, Lyapunov, SearchSettings};
use super::{Capabilities, Method, Trajectory};
use crate::control::Control;
use crate::error::Result;
use crate::flow::Flow;
use crate::model::{Model, State};
use crate::solution::{Start, SteadyState};

/// Makes the flow of one model: the only thing a time-domain method adds.
pub trait FlowBuilder: Send + Sync + 'static {
    /// The flow the builder makes.
    type Flow: Flow + Send + 'static;
    /// The flow of `model`; fails where the flow cannot take the model.
    fn flow(&self, model: &Model) -> Result<Self::Flow>;
}

/// A time-domain method: a flow, Newton shooting for the steady state, and the transient.
pub struct TimeDomain<B: FlowBuilder> {
    /// The method's registry name.
    pub name: &'static str,
    /// Makes the flow of each model.
    pub builder: B,
    /// How the steady state is looked for.
    pub search: SearchSettings,
}

impl<B: FlowBuilder> Method for TimeDomain<B> {
    fn name(&self) -> &'static str {
        self.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: true, stability: true, full_spectrum: true }
    }

    fn trajectory(&self, model: &Model, initial: State, control: &Control) -> Result<Box<dyn Trajectory>> {
        model.validate()?;
        model.check_state(initial, "the initial state")?;
        control.check()?;
        let flow = self.builder.flow(model)?;
        let growth = crate::growth::Growth::new(model, initial);
        Ok(Box::new(FlowTrajectory {
            flow,
            chunk: 4.0 * model.period(),
            t: 0.0,
            z: initial,
            model: model.clone(),
            growth,
        }))
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        model.validate()?;
        model.check_state(start.state, "the initial state")?;
        let flow = self.builder.flow(model)?;
        find_steady(&flow, model, self.name, start, &self.search, control)
    }

    fn flow(&self, model: &Model) -> Option<Result<Box<dyn Flow + Send>>> {
        Some(self.builder.flow(model).map(|f| Box::new(f) as Box<dyn Flow + Send>))
    }
}

/// The settings every time-domain method shares: the steady-state search's.
pub fn search_specs() -> Vec<Spec> {
    let spec = |key, description, kind, default| Spec { key, description, kind, default };
    vec![
        spec(
            "max_periods",
            "excitation periods run forward at most to reach the steady state",
            Kind::Int { min: 1, max: 1_000_000 },
            Value::Int(4000),
        ),
        spec(
            "tolerance",
            "relative tolerance of the periodic state (Newton shooting)",
            Kind::Float { min: 1e-14, max: 1e-3, log: true },
            Value::Float(1e-11),
        ),
        spec(
            "max_multiple",
            "longest response period looked for, in excitation periods",
            Kind::Int { min: 1, max: 32 },
            Value::Int(8),
        ),
        spec(
            "lyapunov",
            "largest Lyapunov exponent: from the Floquet multipliers where periodic, always by the tangent map, or off",
            Kind::choice::<Lyapunov>(),
            Value::Choice("floquet".into()),
        ),
        spec(
            "lyapunov_periods",
            "excitation periods of a tangent-map run",
            Kind::Int { min: 10, max: 1_000_000 },
            Value::Int(1000),
        ),
        spec(
            "chaos_test",
            "periods without a period after which a clearly positive Lyapunov exponent over as many more ends the search as chaos; faster through chaos, but a periodic window reached after a longer chaotic transient is then taken for chaos (0 = off: run max_periods)",
            Kind::Int { min: 0, max: 1_000_000 },
            Value::Int(0),
        ),
        spec(
            "transient_budget",
            "how many times max_periods motion with no period may run in all, its budget doubling, where a stable orbit was found beside it (a long transient onto it); at most 4 times where none was",
            Kind::Int { min: 1, max: 1024 },
            Value::Int(32),
        ),
    ]
}

/// The typed search settings from a method's settings (read once, by the public config).
pub fn search_settings(settings: &Settings) -> Result<SearchSettings> {
    let c = super::config::SearchConfig::from_settings(settings)?;
    Ok(SearchSettings {
        max_periods: c.max_periods,
        tolerance: c.tolerance,
        max_multiple: c.max_multiple,
        lyapunov: c.lyapunov,
        lyapunov_periods: c.lyapunov_periods,
        chaos_test: c.chaos_test,
        transient_budget: c.transient_budget,
        ..SearchSettings::default()
    })
}

/// A flow's trajectory, run in chunks of a few periods with cancellation checks between.
struct FlowTrajectory<F: Flow> {
    flow: F,
    /// Time run at most between two cancellation checks.
    chunk: f64,
    t: f64,
    z: State,
    model: Model,
    /// A response growing without bound ends the trajectory with that error.
    growth: crate::growth::Growth,
}

impl<F: Flow + Send> Trajectory for FlowTrajectory<F> {
    fn advance(&mut self, times: &[f64], control: &Control) -> Result<Vec<State>> {
        super::check_times(&self.model, times, self.t)?;
        let mut out = Vec::with_capacity(times.len());
        let mut i = 0;
        while i < times.len() {
            control.check()?;
            let end = (self.t + self.chunk).min(times[times.len() - 1]).max(times[i]);
            let j = i + times[i..].iter().take_while(|&&x| x <= end).count();
            let run = self
                .flow
                .run(self.t, self.z, end, &times[i..j], false)
                .map_err(|e| self.growth.explain(&self.model, e, self.t))?;
            for (k, &z) in run.samples.iter().enumerate() {
                self.growth.check(&self.model, z, times[i + k])?;
            }
            self.growth.check(&self.model, run.end, end)?;
            out.extend(run.samples);
            self.t = end;
            self.z = run.end;
            i = j;
        }
        Ok(out)
    }
}
