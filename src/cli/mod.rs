//! The headless command line: the same library calls the view makes.

pub mod args;
mod output;

use crate::files::{self, Destination};
use anyhow::{bail, Context, Result};
use args::{Command, MethodArgs, ModelArgs, ViewArg};
use backlash::analysis;
use backlash::compare::{all_methods, compare};
use backlash::methods::{self, Method};
use backlash::preset::{self, Preset};
use backlash::response::SweepRequest;
use backlash::spectrum::{spectrum, Window};
use backlash::sweep::frequency_response;
use backlash::{Control, Harmonic, Start, State};
use std::io::Write;

fn number(text: &str, what: &str) -> Result<f64> {
    let x: f64 = text.trim().parse().map_err(|_| anyhow::anyhow!("{what}: `{text}` is not a number"))?;
    if !x.is_finite() {
        bail!("{what}: `{text}` is not a finite number");
    }
    Ok(x)
}

/// A preset by name, with the user's folder consulted.
pub fn load_preset(name: Option<&str>) -> Result<Preset> {
    let dir = files::user_dir("presets");
    Ok(preset::load(name.unwrap_or(preset::DEFAULT_PRESET), dir.as_deref())?)
}

/// The preset with --harmonic, --set and --omega applied, in that order.
pub fn build_preset(args: &ModelArgs) -> Result<Preset> {
    let mut preset = load_preset(args.preset.as_deref())?;
    let model = &mut preset.model;
    if !args.harmonic.is_empty() {
        model.harmonics = args.harmonic.iter().map(|h| parse_harmonic(h)).collect::<Result<_>>()?;
    }
    for item in &args.set {
        let (key, value) = item.split_once('=').with_context(|| format!("--set `{item}`: expected KEY=VALUE"))?;
        let value = number(value, &format!("--set {key}"))?;
        model.set(key.trim(), value)?;
    }
    if let Some(w) = &args.omega {
        model.set("omega", number(w, "--omega")?)?;
    }
    model.validate()?;
    Ok(preset)
}

fn parse_harmonic(text: &str) -> Result<Harmonic> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&parts.len()) {
        bail!("--harmonic `{text}`: expected J:AMP:PHASE");
    }
    let order: u32 = parts[0]
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("--harmonic `{text}`: order `{}` is not a positive integer", parts[0]))?;
    let amplitude = number(parts[1], "--harmonic amplitude")?;
    let phase = if parts.len() == 3 { number(parts[2], "--harmonic phase")? } else { 0.0 };
    Ok(Harmonic { order, amplitude, phase })
}

pub fn parse_state(text: &Option<String>) -> Result<State> {
    let Some(text) = text else {
        return Ok([0.0, 0.0]);
    };
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 2 {
        bail!("--initial `{text}`: expected D,V");
    }
    Ok([number(parts[0], "--initial d")?, number(parts[1], "--initial v")?])
}

fn build_method(args: &MethodArgs) -> Result<Box<dyn Method>> {
    let options = args
        .opt
        .iter()
        .map(|o| {
            o.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .with_context(|| format!("--opt `{o}`: expected KEY=VALUE"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(methods::build_with(&args.method, &options)?)
}

/// Writes `text` to --output (atomically for a regular file) or standard output.
fn emit(text: &str, output: &args::OutputArgs) -> Result<()> {
    let mut out = Destination::open(output.output.as_deref())?;
    out.write_all(text.as_bytes()).context("cannot write the output")?;
    out.commit()
}

/// Runs one subcommand.
pub fn run(command: Command) -> Result<()> {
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
                    bail!("--at: times must be finite and >= 0");
                }
                t.sort_by(f64::total_cmp);
                t
            } else {
                let t_end = a.t_end.unwrap_or(a.periods.unwrap_or(20.0) * model.period());
                if !(t_end.is_finite() && t_end > 0.0) {
                    bail!("--t-end/--periods: end time {t_end:?} must be > 0");
                }
                let per = a.samples_per_period.clamp(2, 100_000);
                let n = ((t_end / model.period()) * per as f64).ceil().max(1.0) as usize;
                if n > 50_000_000 {
                    bail!("{n} samples is too many; lower --samples-per-period or the end time");
                }
                (0..=n).map(|i| t_end * i as f64 / n as f64).collect()
            };
            let states = method.time_response(model, initial, &times, &control)?;
            emit(&output::trajectory(method.name(), model.omega, &times, &states, a.format), &a.output)
        }
        Command::Steady(a) => {
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            if a.all {
                let found = analysis::coexisting_attractors(method.as_ref(), &preset.model, a.grid, &control)?;
                return emit(&output::attractors(&found), &a.output);
            }
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control)?;
            emit(&output::steady(&state, a.format), &a.output)
        }
        Command::Spectrum(a) => {
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control)?;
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
            let request = SweepRequest { from: a.from, to: a.to, points: a.points, directions: a.direction.into() };
            let initial = parse_state(&a.initial)?;
            let response = frequency_response(method.as_ref(), &preset.model, &request, initial, &control, &|_| {})?;
            emit(&output::sweep(&response, a.format), &a.output)
        }
        Command::Compare(a) => {
            let preset = build_preset(&a.model)?;
            let start = Start { state: parse_state(&a.initial)?, ..Start::default() };
            let rows = compare(&preset.model, &start, &all_methods(), &control);
            emit(&output::comparison(&preset.model, &rows, a.format), &a.output)
        }
        Command::Poincare(a) => {
            let preset = build_preset(&a.model)?;
            if a.method.method != "exact" {
                bail!("poincare uses the exact solver; `--method {}` is not available here", a.method.method);
            }
            let points =
                analysis::poincare_section(&preset.model, parse_state(&a.initial)?, a.transient, a.periods, &control)?;
            emit(&output::poincare(preset.model.omega, &points, a.format), &a.output)
        }
        Command::Bifurcation(a) => {
            let preset = build_preset(&a.model)?;
            let request = SweepRequest { from: a.from, to: a.to, points: a.points, directions: a.direction.into() };
            let columns = analysis::bifurcation_diagram(
                &preset.model,
                &request,
                parse_state(&a.initial)?,
                a.transient,
                a.periods,
                &control,
            )?;
            emit(&output::bifurcation(&columns, a.format), &a.output)
        }
        Command::Presets(a) => {
            let mut text = String::new();
            let user = files::user_dir("presets");
            let overridden: Vec<String> = user
                .as_deref()
                .map(preset::user_presets)
                .unwrap_or_default()
                .into_iter()
                .filter_map(|u| u.preset.ok().map(|p| p.name))
                .collect();
            for p in preset::built_in() {
                let note = if overridden.contains(&p.name) { " (overridden by your own)" } else { "" };
                text.push_str(&format!("{:<12} {}{note}\n", p.name, p.description));
            }
            if let Some(dir) = user {
                for user in preset::user_presets(&dir) {
                    match user.preset {
                        Ok(p) => {
                            text.push_str(&format!("{:<12} {} ({})\n", p.name, p.description, user.path.display()))
                        }
                        Err(e) => text.push_str(&format!("{:<12} error: {e}\n", "(broken)")),
                    }
                }
            }
            emit(&text, &a.output)
        }
        Command::Methods(a) => {
            let mut text = String::new();
            for info in methods::METHODS {
                text.push_str(&format!("{} - {}: {}\n", info.name, info.title, info.summary));
                for line in methods::default_settings(info.name)?.describe() {
                    text.push_str(&format!("    --opt {line}\n"));
                }
            }
            emit(&text, &a.output)
        }
        Command::Render(a) => {
            let view = match a.view {
                ViewArg::Main => crate::tui::RenderView::Main,
                ViewArg::Compare => crate::tui::RenderView::Compare,
                ViewArg::Help => crate::tui::RenderView::Help,
                ViewArg::Presets => crate::tui::RenderView::Presets,
            };
            let frame =
                crate::tui::render_frame(a.preset.as_deref(), &a.method, view, &a.size, a.theme.as_deref(), a.ansi)?;
            emit(&frame, &a.output)
        }
        Command::MeasureView(a) => {
            let text = crate::tui::measure::measure(a.what, a.iterations)?;
            println!("{text}");
            Ok(())
        }
    }
}
