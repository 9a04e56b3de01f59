//! `--method integration`: adaptive Dormand-Prince time integration with zero-crossing
//! location (the paper's Simulink method, sec. 6), see [`crate::integrator`].

use super::group::{Config, Group};
use super::settings::{Kind, Settings, Spec};
use super::shooting::SearchSettings;
use super::time_domain::{FlowBuilder, TimeDomain};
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

crate::settings_group! {
    /// Step-wise integration with zero-crossing location.
    pub struct IntegrationConfig {
        settings {
            /// Relative tolerance of a step.
            rtol: f64 = 1e-10, Kind::Float { min: 1e-14, max: 1e-2, log: true }, "relative tolerance per step";
            /// Absolute tolerance of a step, relative to the model's displacement scale.
            atol: f64 = 1e-12, Kind::Float { min: 1e-16, max: 1e-2, log: true }, "absolute tolerance per step";
            /// Steps allowed in one run.
            max_steps: usize = 20_000_000, Kind::Int { min: 100, max: 1_000_000_000 }, "steps allowed in one run";
            /// The largest distance to an exact orbit that still counts as that orbit.
            check_tolerance: f64 = crate::periodic::DEFAULT_CHECK_TOLERANCE, super::check_tolerance_kind(),
                super::CHECK_TOLERANCE_DESCRIPTION;
        }
        include {
            /// How the steady state is looked for.
            search: SearchSettings;
        }
    }
}

impl Config for IntegrationConfig {
    const METHOD: &'static str = "integration";
}

fn specs() -> Vec<Spec> {
    IntegrationConfig::group_specs()
}

/// The integrator with its tolerances.
pub(crate) struct Adaptive(Tolerances);

impl FlowBuilder for Adaptive {
    type Flow = Integrator;
    fn flow(&self, model: &Model) -> Result<Integrator> {
        Ok(Integrator::new(model, self.0))
    }
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let c = IntegrationConfig::from_settings(settings)?;
    let tolerances = Tolerances { relative: c.rtol, absolute: c.atol, max_steps: c.max_steps };
    let checked = Some(crate::periodic::CheckSettings { tolerance: c.check_tolerance });
    Ok(Box::new(TimeDomain { name: INFO.name, builder: Adaptive(tolerances), search: c.search, checked }))
}
