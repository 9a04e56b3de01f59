//! The `backlash ...` command line that reproduces what the view shows: the loaded preset,
//! then every flag that makes the view's model, method and start differ from it. Exports put
//! it in their header.

use super::app::App;
use backlash::methods::Settings;
use backlash::model::{MeshStiffness, Side, PARAMETERS};

/// A number as the command line takes it back unchanged (shortest round trip).
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// The model flags: `--preset`, the lists where they differ from the preset's, then `--set`
/// for every scalar that differs (lists first: `--set amplitude` applies after `--harmonic`).
pub fn model_flags(app: &App) -> Vec<String> {
    let (model, base) = (app.model(), &app.preset().model);
    let mut out = vec!["--preset".to_string(), app.preset().name.clone()];
    if model.harmonics != base.harmonics {
        for h in &model.harmonics {
            out.push(format!("--harmonic={}:{}:{}", h.order, num(h.amplitude), num(h.phase)));
        }
    }
    if model.stages != base.stages {
        for s in &model.stages {
            let side = if s.side == Side::Drive { "drive" } else { "back" };
            out.push(format!("--stage={side}:{}:{}", num(s.at), num(s.stiffness)));
        }
    }
    if model.mesh != base.mesh {
        if let MeshStiffness::Fourier(terms) = &model.mesh {
            for t in terms {
                out.push(format!("--mesh-harmonic={}:{}:{}", t.order, num(t.amplitude), num(t.phase)));
            }
        }
    }
    if model.transmission_error != base.transmission_error {
        for t in &model.transmission_error {
            out.push(format!("--te-harmonic={}:{}:{}", t.order, num(t.amplitude), num(t.phase)));
        }
    }
    for p in PARAMETERS {
        if let (Ok(now), Ok(was)) = (model.get(p.key), base.get(p.key)) {
            if now != was {
                out.push(format!("--set={}={}", p.key, num(now)));
            }
        }
    }
    out
}

/// `--method` and an `--opt` for each setting that differs from the method's defaults.
pub fn method_flags(settings: &Settings) -> Vec<String> {
    let mut out = vec!["--method".to_string(), settings.method.to_string()];
    let defaults = backlash::methods::default_settings(settings.method).ok();
    for (i, (spec, value)) in settings.specs.iter().zip(&settings.values).enumerate() {
        if defaults.as_ref().and_then(|d| d.values.get(i)) != Some(value) {
            out.push(format!("--opt={}={value}", spec.key));
        }
    }
    out
}

/// `--initial=D,V` where the view does not start from rest.
pub fn initial_flag(app: &App) -> Vec<String> {
    let [d, v] = app.initial();
    if d == 0.0 && v == 0.0 {
        Vec::new()
    } else {
        vec![format!("--initial={},{}", num(d), num(v))]
    }
}

/// `backlash COMMAND` with the model flags, the method's (where the command takes one), the
/// start, and `extra`.
pub fn command(app: &App, command: &str, settings: Option<&Settings>, extra: &[String]) -> String {
    let mut words = vec!["backlash".to_string(), command.to_string()];
    words.extend(model_flags(app));
    if let Some(s) = settings {
        words.extend(method_flags(s));
    }
    words.extend(initial_flag(app));
    words.extend(extra.iter().cloned());
    words.join(" ")
}
