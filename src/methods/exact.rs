//! `--method exact`: the exact piecewise solution (seed sec. 3), see [`crate::exact`].

use super::settings::{Settings, Spec};
use super::time_domain::{sampled_run, search_settings, search_specs};
use super::{Capabilities, Method, MethodInfo};
use crate::control::Control;
use crate::error::Result;
use crate::exact::ExactFlow;
use crate::model::{Model, State};
use crate::steady::{find_steady, Start, SteadyState};

pub const INFO: MethodInfo = MethodInfo {
    name: "exact",
    title: "Exact piecewise",
    summary: "closed form in each stage, exact crossing times (the seed's discretization)",
    specs,
    build,
};

fn specs() -> Vec<Spec> {
    search_specs()
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    Ok(Box::new(Exact { settings: settings.clone() }))
}

struct Exact {
    settings: Settings,
}

impl Method for Exact {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: true, stability: true, full_spectrum: true }
    }

    fn time_response(&self, model: &Model, initial: State, times: &[f64], control: &Control) -> Result<Vec<State>> {
        model.validate()?;
        sampled_run(&ExactFlow::new(model), model, initial, times, control)
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        model.validate()?;
        let flow = ExactFlow::new(model);
        find_steady(&flow, model, INFO.name, start, &search_settings(&self.settings), control)
    }
}
