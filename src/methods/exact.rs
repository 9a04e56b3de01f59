//! `--method exact`: the exact piecewise solution (the paper's discretization, sec. 3), see
//! [`crate::exact`].

use super::group::{Config, Group};
use super::settings::{Settings, Spec};
use super::shooting::SearchSettings;
use super::time_domain::{FlowBuilder, TimeDomain};
use super::{Method, MethodInfo};
use crate::error::Result;
use crate::exact::ExactFlow;
use crate::model::Model;

/// The registry entry of the exact piecewise method.
pub const INFO: MethodInfo = MethodInfo {
    name: "exact",
    title: "Exact piecewise",
    short: "Exact",
    summary: "closed form in each stage, exact crossing times (the paper's discretization)",
    specs,
    build,
    hooks: super::NO_HOOKS,
};

crate::settings_group! {
    /// The exact piecewise solution (the paper's "discretization").
    pub struct ExactConfig {
        settings {}
        include {
            /// How the steady state is looked for.
            search: SearchSettings;
        }
    }
}

impl Config for ExactConfig {
    const METHOD: &'static str = "exact";
}

fn specs() -> Vec<Spec> {
    ExactConfig::group_specs()
}

/// The exact flow needs nothing beyond the model.
pub(crate) struct Closed;

impl FlowBuilder for Closed {
    type Flow = ExactFlow;
    fn flow(&self, model: &Model) -> Result<ExactFlow> {
        ExactFlow::new(model)
    }
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let config = ExactConfig::from_settings(settings)?;
    Ok(Box::new(TimeDomain { name: INFO.name, builder: Closed, search: config.search, checked: None }))
}
