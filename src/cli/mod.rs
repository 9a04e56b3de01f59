//! The headless command line: the same library calls the TUI makes.

pub mod args;
mod output;

use args::{Command, MethodArgs, ModelArgs};
use backlash::analysis;
use backlash::compare::{all_methods, compare};
use backlash::methods::{self, Method};
use backlash::preset::{self, Preset};
use backlash::spectrum::{spectrum, Window};
use backlash::sweep::{frequency_response, Directions, SweepRequest};
use backlash::{Control, Harmonic, Start, State};

pub type CliResult<T> = std::result::Result<T, String>;

fn number(text: &str, what: &str) -> CliResult<f64> {
    let x: f64 = text.trim().parse().map_err(|_| format!("{what}: `{text}` is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{what}: `{text}` is not a finite number"))
    }
}

/// The preset with --harmonic, --set and --omega applied, in that order.
pub fn build_preset(args: &ModelArgs) -> CliResult<Preset> {
    let mut preset =
        preset::load(args.preset.as_deref().unwrap_or(preset::DEFAULT_PRESET)).map_err(|e| e.to_string())?;
    let model = &mut preset.model;
    if !args.harmonic.is_empty() {
        model.harmonics = args.harmonic.iter().map(|h| parse_harmonic(h)).collect::<CliResult<_>>()?;
    }
    for item in &args.set {
        let (key, value) = item.split_once('=').ok_or_else(|| format!("--set `{item}`: expected KEY=VALUE"))?;
        let value = number(value, &format!("--set {key}"))?;
        model.set(key.trim(), value).map_err(|e| e.to_string())?;
    }
    if let Some(w) = &args.omega {
        model.set("omega", number(w, "--omega")?).map_err(|e| e.to_string())?;
    }
    model.validate().map_err(|e| e.to_string())?;
    Ok(preset)
}

fn parse_harmonic(text: &str) -> CliResult<Harmonic> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(format!("--harmonic `{text}`: expected J:AMP:PHASE"));
    }
    let order: u32 = parts[0]
        .trim()
        .parse()
        .map_err(|_| format!("--harmonic `{text}`: order `{}` is not a positive integer", parts[0]))?;
    let amplitude = number(parts[1], "--harmonic amplitude")?;
    let phase = if parts.len() == 3 { number(parts[2], "--harmonic phase")? } else { 0.0 };
    Ok(Harmonic { order, amplitude, phase })
}

pub fn parse_state(text: &Option<String>) -> CliResult<State> {
    let Some(text) = text else {
        return Ok([0.0, 0.0]);
    };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 2 {
        return Err(format!("--initial `{text}`: expected D,V"));
    }
    Ok([number(parts[0], "--initial d")?, number(parts[1], "--initial v")?])
}

fn build_method(args: &MethodArgs) -> CliResult<Box<dyn Method>> {
    let options = args
        .opt
        .iter()
        .map(|o| {
            o.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| format!("--opt `{o}`: expected KEY=VALUE"))
        })
        .collect::<CliResult<Vec<_>>>()?;
    methods::build_with(&args.method, &options).map_err(|e| e.to_string())
}

/// Writes to --output atomically, or to standard output.
fn emit(text: &str, output: &Option<String>) -> CliResult<()> {
    match output {
        Some(path) => preset::write_atomic(std::path::Path::new(path), text).map_err(|e| e.to_string()),
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            // A closed pipe (`| head`) is not an error worth a message.
            let _ = out.write_all(text.as_bytes());
            Ok(())
        }
    }
}

fn directions(text: &str) -> CliResult<Directions> {
    text.parse().map_err(|e: backlash::Error| e.to_string())
}

/// Runs one subcommand.
pub fn run(command: Command) -> CliResult<()> {
    let control = Control::new();
    match command {
        Command::Time(a) => {
            let preset = build_preset(&a.model)?;
            let model = &preset.model;
            let method = build_method(&a.method)?;
            let initial = parse_state(&a.initial)?;
            let times: Vec<f64> = if !a.at.is_empty() {
                let mut t = a.at.clone();
                if t.iter().any(|x| !x.is_finite() || *x < 0.0) {
                    return Err("--at: times must be finite and >= 0".into());
                }
                t.sort_by(f64::total_cmp);
                t
            } else {
                let t_end = a.t_end.unwrap_or(a.periods.unwrap_or(20.0) * model.period());
                if !(t_end.is_finite() && t_end > 0.0) {
                    return Err(format!("--t-end/--periods: end time {t_end} must be > 0"));
                }
                let per = a.samples_per_period.clamp(2, 100_000);
                let n = ((t_end / model.period()) * per as f64).ceil().max(1.0) as usize;
                if n > 50_000_000 {
                    return Err(format!("{n} samples is too many; lower --samples-per-period or the end time"));
                }
                (0..=n).map(|i| t_end * i as f64 / n as f64).collect()
            };
            let states = method.time_response(model, initial, &times, &control).map_err(|e| e.to_string())?;
            emit(&output::trajectory(method.name(), model.omega, &times, &states, a.format), &a.output)
        }
        Command::Steady(a) => {
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            if a.all {
                let found = analysis::coexisting_attractors(method.as_ref(), &preset.model, a.grid, &control)
                    .map_err(|e| e.to_string())?;
                return emit(&output::attractors(&found), &a.output);
            }
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control).map_err(|e| e.to_string())?;
            emit(&output::steady(&state, a.format), &a.output)
        }
        Command::Spectrum(a) => {
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control).map_err(|e| e.to_string())?;
            let d: Vec<f64> = state.orbit.states.iter().map(|z| z[0]).collect();
            // Whole periods: exact lines for periodic motion; Hann where none was found.
            let window = if state.period.is_some() { Window::Rectangular } else { Window::Hann };
            let s = spectrum(&d, state.orbit.dt, window);
            let limit = a.up_to * preset.model.omega * (1.0 + 1e-9);
            emit(&output::spectrum(method.name(), preset.model.omega, &s, limit, a.format), &a.output)
        }
        Command::Sweep(a) => {
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            let request =
                SweepRequest { from: a.from, to: a.to, points: a.points, directions: directions(&a.direction)? };
            let initial = parse_state(&a.initial)?;
            let response = frequency_response(method.as_ref(), &preset.model, &request, initial, &control, &|_| {})
                .map_err(|e| e.to_string())?;
            emit(&output::sweep(&response, a.format), &a.output)
        }
        Command::Compare(a) => {
            let preset = build_preset(&a.model)?;
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let rows = compare(&preset.model, &start, &all_methods(), &control);
            emit(&output::comparison(&preset.model, &rows, a.format), &None)
        }
        Command::Poincare(a) => {
            let preset = build_preset(&a.model)?;
            if a.method.method != "exact" {
                return Err(format!(
                    "poincare uses the exact solver; `--method {}` is not available here",
                    a.method.method
                ));
            }
            let points =
                analysis::poincare_section(&preset.model, parse_state(&a.initial)?, a.transient, a.periods, &control)
                    .map_err(|e| e.to_string())?;
            emit(&output::poincare(preset.model.omega, &points, a.format), &a.output)
        }
        Command::Bifurcation(a) => {
            let preset = build_preset(&a.model)?;
            let request =
                SweepRequest { from: a.from, to: a.to, points: a.points, directions: directions(&a.direction)? };
            let columns = analysis::bifurcation_diagram(
                &preset.model,
                &request,
                parse_state(&a.initial)?,
                a.transient,
                a.periods,
                &control,
            )
            .map_err(|e| e.to_string())?;
            emit(&output::bifurcation(&columns, a.format), &a.output)
        }
        Command::Presets => {
            let mut text = String::new();
            for p in preset::built_in() {
                text.push_str(&format!("{:<12} {}\n", p.name, p.description));
            }
            if let Some(dir) = preset::user_dir() {
                for user in preset::user_presets(&dir) {
                    match user.preset {
                        Ok(p) => {
                            text.push_str(&format!("{:<12} {} ({})\n", p.name, p.description, user.path.display()))
                        }
                        Err(e) => text.push_str(&format!("{:<12} error: {e}\n", "(broken)")),
                    }
                }
            }
            emit(&text, &None)
        }
        Command::Methods => {
            let mut text = String::new();
            for info in methods::METHODS {
                text.push_str(&format!("{} - {}: {}\n", info.name, info.title, info.summary));
                let settings = methods::default_settings(info.name).map_err(|e| e.to_string())?;
                for line in settings.describe() {
                    text.push_str(&format!("    --opt {line}\n"));
                }
            }
            emit(&text, &None)
        }
        Command::Render(a) => {
            let frame =
                crate::tui::render_frame(a.preset.as_deref(), &a.method, &a.view, &a.size, a.theme.as_deref(), a.ansi)?;
            emit(&frame, &None)
        }
    }
}
