//! What the two time-domain methods (exact, integration) share: the steady-state search
//! settings and running a flow with cancellation checks.

use super::settings::{Kind, Settings, Spec, Value};
use crate::control::Control;
use crate::error::Result;
use crate::flow::Flow;
use crate::model::{Model, State};
use crate::steady::{Lyapunov, SearchSettings};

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
            Kind::Choice(&["floquet", "tangent", "off"]),
            Value::Choice("floquet".into()),
        ),
        spec(
            "lyapunov_periods",
            "excitation periods of a tangent-map run",
            Kind::Int { min: 10, max: 10_000_000 },
            Value::Int(1000),
        ),
    ]
}

pub fn search_settings(settings: &Settings) -> SearchSettings {
    SearchSettings {
        max_periods: settings.int("max_periods") as usize,
        tolerance: settings.float("tolerance"),
        max_multiple: settings.int("max_multiple") as u32,
        lyapunov: match settings.choice("lyapunov") {
            "tangent" => Lyapunov::Tangent,
            "off" => Lyapunov::Off,
            _ => Lyapunov::Floquet,
        },
        lyapunov_periods: settings.int("lyapunov_periods") as usize,
    }
}

/// Runs `flow` over `times` in chunks of a few periods, checking for cancellation between.
pub fn sampled_run(
    flow: &dyn Flow,
    model: &Model,
    initial: State,
    times: &[f64],
    control: &Control,
) -> Result<Vec<State>> {
    let chunk = 20.0 * model.period();
    let mut out = Vec::with_capacity(times.len());
    let (mut t, mut z) = (0.0, initial);
    let mut i = 0;
    while i < times.len() {
        control.check()?;
        let end = (t + chunk).max(times[i]);
        let j = i + times[i..].iter().take_while(|&&x| x <= end).count();
        let run = flow.run(t, z, end, &times[i..j], false)?;
        out.extend(run.samples);
        t = end;
        z = run.end;
        i = j;
    }
    Ok(out)
}
