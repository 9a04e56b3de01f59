//! The two time-domain methods (exact, integration) as one generic method over the [`Flow`]
//! they run: the steady-state search settings, running the flow with cancellation checks, and
//! the [`Method`] implementation itself.

use super::shooting::{find_steady, SearchSettings};
use super::{Capabilities, Method, Trajectory};
use crate::control::Control;
use crate::error::Result;
use crate::flow::Flow;
use crate::model::{Model, State};
use crate::periodic::{check, Answer, CheckSettings};
use crate::solution::{Start, SteadyState, Verdict};

/// Makes the flow of one model: the only thing a time-domain method adds.
pub(crate) trait FlowBuilder: Send + Sync + 'static {
    /// The flow the builder makes.
    type Flow: Flow + Send + 'static;
    /// The flow of `model`; fails where the flow cannot take the model.
    fn flow(&self, model: &Model) -> Result<Self::Flow>;
}

/// A time-domain method: a flow, Newton shooting for the steady state, and the transient.
pub(crate) struct TimeDomain<B: FlowBuilder> {
    /// The method's registry name.
    pub name: &'static str,
    /// Makes the flow of each model.
    pub builder: B,
    /// How the steady state is looked for.
    pub search: SearchSettings,
    /// How strictly its periodic answers are held against the exact flow; None for the exact
    /// flow itself, whose orbits are their own check.
    pub checked: Option<CheckSettings>,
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
        let mut state = find_steady(&flow, model, self.name, start, &self.search, control)?;
        if let Some(settings) = &self.checked {
            check_periodic(model, &mut state, settings, control)?;
        }
        Ok(state)
    }

    fn check_settings(&self) -> CheckSettings {
        self.checked.unwrap_or_default()
    }

    fn flow(&self, model: &Model) -> Option<Result<Box<dyn Flow + Send>>> {
        Some(self.builder.flow(model).map(|f| Box::new(f) as Box<dyn Flow + Send>))
    }
}

/// Holds a periodic answer of another flow than the exact one against the exact flow, as every
/// frequency-domain answer is: its `exact_check` becomes the exact flow's verdict, closure and
/// distance, and its stability stays its own flow's (none where no exact orbit is near). Motion
/// with no period keeps the verdict its own exponent backs (no orbit to hold it to).
fn check_periodic(model: &Model, state: &mut SteadyState, settings: &CheckSettings, control: &Control) -> Result<()> {
    if state.period.is_none() {
        return Ok(());
    }
    let checked = check(model, &Answer::of_steady(state), settings, control)?;
    if checked.verdict == Verdict::None {
        // No exact orbit near it: its own stability describes its flow's error, not the gears.
        state.forget_stability();
    }
    state.exact_check = Some(checked);
    Ok(())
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
