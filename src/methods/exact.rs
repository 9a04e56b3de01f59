//! `--method exact`: the exact piecewise solution (the paper's discretization, sec. 3), see
//! [`crate::exact`].

use super::settings::{Settings, Spec};
use super::time_domain::{search_settings, search_specs, FlowBuilder, TimeDomain};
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

fn specs() -> Vec<Spec> {
    search_specs()
}

/// The exact flow needs nothing beyond the model.
pub struct Closed;

impl FlowBuilder for Closed {
    type Flow = ExactFlow;
    fn flow(&self, model: &Model) -> Result<ExactFlow> {
        ExactFlow::new(model)
    }
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    Ok(Box::new(TimeDomain { name: INFO.name, builder: Closed, search: search_settings(settings)? }))
}
