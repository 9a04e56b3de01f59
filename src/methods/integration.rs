//! `--method integration`: adaptive Dormand-Prince time integration with zero-crossing
//! location (the seed's Simulink method, sec. 6), see [`crate::integrator`].

use super::settings::{Kind, Settings, Spec, Value};
use super::time_domain::{sampled_run, search_settings, search_specs};
use super::{Capabilities, Method, MethodInfo};
use crate::control::Control;
use crate::error::Result;
use crate::integrator::{Integrator, Tolerances};
use crate::model::{Model, State};
use crate::steady::{find_steady, Start, SteadyState};

pub const INFO: MethodInfo = MethodInfo {
    name: "integration",
    title: "Time integration",
    summary: "adaptive Dormand-Prince 5(4) with zero-crossing location (the seed's Simulink model)",
    specs,
    build,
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

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    Ok(Box::new(Integration { settings: settings.clone() }))
}

struct Integration {
    settings: Settings,
}

impl Integration {
    fn integrator(&self, model: &Model) -> Integrator {
        let tolerances = Tolerances {
            relative: self.settings.float("rtol"),
            absolute: self.settings.float("atol"),
            max_steps: self.settings.int("max_steps") as usize,
        };
        Integrator::new(model, tolerances)
    }
}

impl Method for Integration {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: true, stability: true, full_spectrum: true }
    }

    fn time_response(&self, model: &Model, initial: State, times: &[f64], control: &Control) -> Result<Vec<State>> {
        model.validate()?;
        sampled_run(&self.integrator(model), model, initial, times, control)
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        model.validate()?;
        let flow = self.integrator(model);
        find_steady(&flow, model, INFO.name, start, &search_settings(&self.settings), control)
    }
}
