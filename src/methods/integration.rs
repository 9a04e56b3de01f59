//! `--method integration`: adaptive Dormand-Prince time integration with zero-crossing
//! location (the paper's Simulink method, sec. 6), see [`crate::integrator`].

use super::settings::{Kind, Settings, Spec, Value};
use super::time_domain::{search_settings, search_specs, FlowBuilder, TimeDomain};
use super::{Method, MethodInfo};
use crate::error::Result;
use crate::integrator::{Integrator, Tolerances};
use crate::model::Model;

/// The registry entry of the time-integration method.
pub const INFO: MethodInfo = MethodInfo {
    name: "integration",
    title: "Time integration",
    short: "Integr.",
    summary: "adaptive Dormand-Prince 5(4) with zero-crossing location (the paper's Simulink model)",
    specs,
    build,
    hooks: super::NO_HOOKS,
};

fn specs() -> Vec<Spec> {
    let mut specs = vec![
        Spec {
            key: "rtol",
            description: "relative tolerance per step",
            kind: Kind::Float { min: 1e-14, max: 1e-2, log: true },
            default: Value::Float(1e-10),
        },
        Spec {
            key: "atol",
            description: "absolute tolerance per step",
            kind: Kind::Float { min: 1e-16, max: 1e-2, log: true },
            default: Value::Float(1e-12),
        },
        Spec {
            key: "max_steps",
            description: "steps allowed in one run",
            kind: Kind::Int { min: 100, max: 1_000_000_000 },
            default: Value::Int(20_000_000),
        },
    ];
    specs.extend(search_specs());
    specs
}

/// The integrator with its tolerances.
pub struct Adaptive(Tolerances);

impl FlowBuilder for Adaptive {
    type Flow = Integrator;
    fn flow(&self, model: &Model) -> Result<Integrator> {
        Ok(Integrator::new(model, self.0))
    }
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    use super::config::{Config, IntegrationConfig};
    let c = IntegrationConfig::from_settings(settings)?;
    let tolerances = Tolerances { relative: c.rtol, absolute: c.atol, max_steps: c.max_steps };
    Ok(Box::new(TimeDomain { name: INFO.name, builder: Adaptive(tolerances), search: search_settings(settings)? }))
}
