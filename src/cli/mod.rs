//! The headless command line: the same library calls the view makes.

pub mod args;
mod bifurcation;
mod continuation;
pub mod map;
mod output;
mod parts;
mod progress;
mod sweep;
mod train;

use crate::files::{self, Destination};
use crate::plot::{self, Target};
use anyhow::{bail, Context, Result};
use args::{Command, MethodArgs, ModelArgs};
use backlash::analysis;
use backlash::compare::{all_methods, compare, compare_responses};
use backlash::format::DocumentKind;
use backlash::methods::{self, Method};
use backlash::model::MeshStiffness;
use backlash::preset::{self, Preset};
use backlash::response::SweepRequest;
use backlash::spectrum::{spectrum, Window};
use backlash::{Control, Start, State};
use progress::Progress;
use serde_json::json;
use std::io::Write;
use std::ops::RangeInclusive;

/// `time --samples-per-period`.
const SAMPLES_PER_PERIOD: RangeInclusive<usize> = 2..=100_000;
/// `time` rows at most: beyond 2^53 the sample times would no longer be exact.
const TIME_ROWS: f64 = 1e15;
/// `bifurcation` rows (points x periods x directions) at most: the diagram is held whole.
pub(crate) const BIFURCATION_ROWS: usize = 10_000_000;
/// Rows computed and written at a time by the streaming commands.
const CHUNK: usize = 4096;
/// Samples a figure of `time` or `poincare` takes at most (they are held for drawing): two
/// million intervals of `time` and the sample that ends them (31,250 periods of 64).
const PLOT_SAMPLES: usize = 2_000_001;

fn number(text: &str, what: &str) -> Result<f64> {
    let x: f64 = text.trim().parse().map_err(|_| anyhow::anyhow!("{what}: `{text}` is not a number"))?;
    if !x.is_finite() {
        bail!("{what}: `{text}` is not a finite number");
    }
    Ok(x)
}

pub use crate::files::load_preset;

/// The preset with --harmonic, --set and --omega applied, in that order.
pub fn build_preset(args: &ModelArgs) -> Result<Preset> {
    train::refuse(args)?;
    if args.clearance.is_some() {
        bail!("--clearance: only a gear train has several clearances");
    }
    let mut preset = load_preset(args.preset.as_deref())?;
    let model = &mut preset.model;
    if !args.harmonic.is_empty() {
        model.harmonics = args.harmonic.iter().map(|h| item(h, "--harmonic")).collect::<Result<_>>()?;
    }
    if !args.stage.is_empty() {
        model.stages = args.stage.iter().map(|s| item(s, "--stage")).collect::<Result<_>>()?;
    }
    if !args.mesh_harmonic.is_empty() {
        let terms = args.mesh_harmonic.iter().map(|t| item(t, "--mesh-harmonic")).collect::<Result<_>>()?;
        model.mesh = MeshStiffness::Fourier(terms);
    }
    if !args.te_harmonic.is_empty() {
        model.transmission_error = args.te_harmonic.iter().map(|t| item(t, "--te-harmonic")).collect::<Result<_>>()?;
    }
    // Every flag first, the model checked once after them all: their order never changes
    // what a valid model means, and each wrong field is named.
    let mut wrong: Vec<String> = Vec::new();
    for item in &args.set {
        let (key, value) = item.split_once('=').with_context(|| format!("--set `{item}`: expected KEY=VALUE"))?;
        let value = number(value, &format!("--set {key}"))?;
        if let Err(e) = model.assign(key.trim(), value) {
            wrong.push(e.to_string());
        }
    }
    if let Some(w) = &args.omega {
        if let Err(e) = model.assign("omega", number(w, "--omega")?) {
            wrong.push(e.to_string());
        }
    }
    if wrong.is_empty() {
        model.validate()?;
    } else {
        wrong.extend(model.problems().iter().map(|e| e.to_string()));
        wrong.dedup();
        match wrong.len() {
            1 => bail!("{}", wrong[0]),
            n => bail!("the model has {n} problems: {}", wrong.join("; ")),
        }
    }
    Ok(preset)
}

/// An item of the model's lists from its flag, the flag named in the error.
fn item<T: std::str::FromStr<Err = backlash::Error>>(text: &str, flag: &str) -> Result<T> {
    text.parse::<T>().map_err(|e| anyhow::anyhow!("{flag} {e}"))
}

pub fn parse_state(text: &Option<String>) -> Result<State> {
    match text {
        None => Ok([0.0, 0.0]),
        Some(text) => backlash::model::parse_state(text).map_err(|e| anyhow::anyhow!("--initial {e}")),
    }
}

/// --initial where given, else the preset's `[initial]`, else rest.
pub fn initial_state(text: &Option<String>, preset: &Preset) -> Result<State> {
    match (text, preset.initial) {
        (None, Some(initial)) => Ok(initial.state()),
        _ => parse_state(text),
    }
}

fn build_method(args: &MethodArgs) -> Result<Box<dyn Method>> {
    let options = option_pairs(&args.opt)?;
    Ok(methods::build_with(&args.method, &options)?)
}

/// `--opt KEY=VALUE` flags as pairs.
fn option_pairs(opt: &[String]) -> Result<Vec<(&str, &str)>> {
    opt.iter()
        .map(|o| {
            o.split_once('=')
                .map(|(k, v)| (k.trim(), v.trim()))
                .with_context(|| format!("--opt `{o}`: expected KEY=VALUE"))
        })
        .collect()
}

/// The times `time` reports: even samples up to an end time, or the listed ones.
enum Times {
    Even { t_end: f64, intervals: usize },
    Listed(Vec<f64>),
}

impl Times {
    fn from_args(a: &args::TimeArgs, period: f64) -> Result<Times> {
        if !a.at.is_empty() {
            if let Some(bad) = a.at.iter().find(|x| !x.is_finite() || **x < 0.0) {
                bail!("--at {bad:?}: times must be finite and >= 0");
            }
            let mut t = a.at.clone();
            t.sort_by(f64::total_cmp);
            return Ok(Times::Listed(t));
        }
        if !SAMPLES_PER_PERIOD.contains(&a.samples_per_period) {
            bail!(
                "--samples-per-period {}: allowed {} to {}",
                a.samples_per_period,
                SAMPLES_PER_PERIOD.start(),
                SAMPLES_PER_PERIOD.end()
            );
        }
        let (t_end, given) = match (a.t_end, a.periods) {
            (Some(t), _) => (t, format!("--t-end {t:?}")),
            (None, p) => (p.unwrap_or(20.0) * period, format!("--periods {:?}", p.unwrap_or(20.0))),
        };
        if !(t_end.is_finite() && t_end > 0.0) {
            bail!("{given}: the end time must be finite and > 0");
        }
        let intervals = backlash::response::time_intervals(t_end / period, a.samples_per_period);
        if intervals > TIME_ROWS {
            bail!("{intervals:e} samples is more than the 1e15 allowed; lower --samples-per-period or the end time");
        }
        Ok(Times::Even { t_end, intervals: intervals as usize })
    }

    fn len(&self) -> usize {
        match self {
            Times::Even { intervals, .. } => intervals + 1,
            Times::Listed(t) => t.len(),
        }
    }

    /// The last time asked for.
    fn end(&self) -> f64 {
        match self {
            Times::Even { t_end, .. } => *t_end,
            Times::Listed(t) => t.last().copied().unwrap_or(0.0),
        }
    }

    fn slice(&self, from: usize, to: usize) -> Vec<f64> {
        match self {
            Times::Even { t_end, intervals } => {
                (from..to).map(|i| backlash::response::even_time(*t_end, *intervals, i)).collect()
            }
            Times::Listed(t) => t[from..to].to_vec(),
        }
    }
}

/// Writes rows to --output as `next` computes them, a chunk at a time, until it gives none or
/// standard output is closed. The first chunk comes before the output is opened, so a failure
/// there leaves no output at all; a later one removes a regular file's temporary file.
fn stream(output: &args::OutputArgs, mut rows: output::Rows, mut next: impl FnMut() -> Result<Vec<f64>>) -> Result<()> {
    let mut chunk = next()?;
    let mut out = Destination::open(output.output.as_deref())?;
    rows.begin(&mut out)?;
    while !chunk.is_empty() && !out.closed() {
        for row in chunk.chunks(rows.width) {
            rows.row(&mut out, row)?;
        }
        chunk = next()?;
    }
    rows.end(&mut out)?;
    out.commit()
}

/// Writes `text` to --output (atomically for a regular file) or standard output.
fn emit(text: &str, output: &args::OutputArgs) -> Result<()> {
    let mut out = Destination::open(output.output.as_deref())?;
    // The error names the output.
    out.write_all(text.as_bytes())?;
    out.commit()
}

/// With --plot the data is written only where --output says; then the figure.
fn emit_and_plot(
    text: impl FnOnce() -> String,
    output: &args::OutputArgs,
    plot: Option<(Target, plot::Figure)>,
) -> Result<()> {
    match plot {
        None => emit(&text(), output),
        Some((target, figure)) => {
            // The figure is drawn and written beside its target first: a failure there (a full
            // disk, say) leaves --output as it was.
            let drawn = target.prepare(&figure)?;
            if output.output.is_some() {
                emit(&text(), output)?;
            }
            drawn.commit()
        }
    }
}

/// Where --plot draws, checked before any work with where --output writes: each can be
/// written, and they are not the same file.
fn figure_target(plot: &args::PlotArgs, output: &args::OutputArgs) -> Result<Option<Target>> {
    if let (Some(figure), Some(data)) = (plot.plot.as_deref(), output.output.as_deref()) {
        if files::same_file(std::path::Path::new(figure), std::path::Path::new(data)) {
            bail!("--plot {figure} and --output {data} name the same file: each would overwrite the other; give two names");
        }
    }
    for path in [plot.plot.as_deref(), output.output.as_deref().filter(|p| *p != "-")].into_iter().flatten() {
        files::check_target(std::path::Path::new(path))?;
    }
    Target::new(plot.plot.as_deref(), &plot.plot_size)
}

/// Writes rows already computed (`values`, row after row) where --output says.
fn stream_computed(output: &args::OutputArgs, rows: output::Rows, values: Vec<f64>) -> Result<()> {
    let mut all = Some(values);
    stream(output, rows, || Ok(all.take().unwrap_or_default()))
}

/// A figure of a streaming command holds its samples: refused beyond [`PLOT_SAMPLES`].
fn check_plot_samples(target: &Option<Target>, samples: usize, lower: &str) -> Result<()> {
    if target.is_some() && samples > PLOT_SAMPLES {
        bail!("--plot: {samples} samples are more than the {PLOT_SAMPLES} a figure takes; lower {lower}");
    }
    Ok(())
}

/// A range of frequencies: the ends and points given, the preset's sweep range (a gear pair's
/// or a train's) for the rest.
fn preset_range(
    range: backlash::preset::SweepRange,
    from: Option<f64>,
    to: Option<f64>,
    points: Option<usize>,
    directions: backlash::response::Directions,
) -> SweepRequest {
    SweepRequest {
        from: from.unwrap_or(range.from),
        to: to.unwrap_or(range.to),
        points: points.unwrap_or(range.points),
        directions,
    }
}

/// Runs one subcommand.
pub fn run(command: Command) -> Result<()> {
    let control = Control::new();
    match command {
        Command::Time(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_time(&a, preset, &control);
            }
            let target = figure_target(&a.plot, &a.output)?;
            let preset = build_preset(&a.model)?;
            let model = &preset.model;
            let method = build_method(&a.method)?;
            let initial = initial_state(&a.initial, &preset)?;
            let times = Times::from_args(&a, model.period())?;
            check_plot_samples(&target, times.len(), "--periods, --t-end or --samples-per-period")?;
            if method.capabilities().transient {
                model.check_run(times.end(), "the time response")?;
            }
            let mut trajectory = method.trajectory(model, initial, &control)?;
            let fields = [("method", json!(method.name())), ("omega", json!(model.omega))];
            // Where e(t) is not zero, u = d - e too: contact is at u = b+ or -b-.
            let relative = !model.transmission_error.is_empty();
            let columns: &[&str] = if relative { &["t", "d", "v", "u"] } else { &["t", "d", "v"] };
            let rows = output::Rows::new(DocumentKind::Time, a.format, columns, false, &fields, "rows");
            let row = |t: &f64, z: &backlash::State| {
                let mut r = vec![*t, z[0], z[1]];
                if relative {
                    r.push(z[0] - model.transmission_error_at(*t)[0]);
                }
                r
            };
            if let Some(target) = target {
                let t = times.slice(0, times.len());
                let states = trajectory.advance(&t, &control)?;
                if a.output.output.is_some() {
                    stream_computed(&a.output, rows, t.iter().zip(&states).flat_map(|(t, z)| row(t, z)).collect())?;
                }
                return target.save(&plot::results::time(model, method.name(), &t, &states));
            }
            let mut done = 0;
            stream(&a.output, rows, || {
                let end = (done + CHUNK).min(times.len());
                let t = times.slice(done, end);
                let states = trajectory.advance(&t, &control)?;
                done = end;
                Ok(t.iter().zip(&states).flat_map(|(t, z)| row(t, z)).collect())
            })
        }
        Command::Steady(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_steady(&a, preset, &control);
            }
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            if a.all {
                let bar = Progress::start(&control, "attractors");
                let found = analysis::coexisting_attractors(method.as_ref(), &preset.model, a.grid, &control)?;
                bar.finish();
                return emit(&output::attractors(&found, a.format), &a.output);
            }
            let start = Start { state: initial_state(&a.initial, &preset)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control)?;
            emit(&output::steady(&state, a.format), &a.output)
        }
        Command::Spectrum(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_spectrum(&a, preset, &control);
            }
            let target = figure_target(&a.plot, &a.output)?;
            let preset = build_preset(&a.model)?;
            let method = build_method(&a.method)?;
            if !(a.up_to.is_finite() && a.up_to > 0.0) {
                bail!("--up-to {:?}: the highest frequency must be a positive finite multiple of w", a.up_to);
            }
            let start = Start { state: initial_state(&a.initial, &preset)?, ..Start::default() };
            let state = method.steady(&preset.model, &start, &control)?;
            let d: Vec<f64> = state.orbit.states.iter().map(|z| z[0]).collect();
            // Whole periods: exact lines for periodic motion; Hann where none was found.
            let window = if state.period.is_some() { Window::Rectangular } else { Window::Hann };
            let s = spectrum(&d, state.orbit.dt, window);
            let limit = a.up_to * preset.model.omega * (1.0 + 1e-9);
            let omega = preset.model.omega;
            let highest = s.frequencies.last().copied().unwrap_or(0.0);
            if limit > highest * (1.0 + 1e-9) {
                eprintln!(
                    "note: --up-to {}: the samples resolve the spectrum up to order {} only; it stops there",
                    a.up_to,
                    backlash::error::number(highest / omega)
                );
            }
            let figure = target.map(|t| (t, plot::results::spectrum(method.name(), omega, &s, limit)));
            emit_and_plot(|| output::spectrum(method.name(), omega, &s, limit, a.format), &a.output, figure)
        }
        Command::Sweep(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_sweep(&a, preset, &control);
            }
            sweep::run(&a, &control)
        }
        Command::Compare(a) if train::load(&a.model)?.is_some() => {
            let preset = train::load(&a.model)?.expect("a train preset, as the guard found");
            train::run_compare(&a, preset, &control)
        }
        Command::Compare(a) if a.from.is_some() || a.to.is_some() || a.points.is_some() => {
            let target = figure_target(&a.plot, &a.output)?;
            let preset = build_preset(&a.model)?;
            let request = preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
            request.validate()?;
            let initial = initial_state(&a.initial, &preset)?;
            let bar = Progress::start(&control, "compare");
            let rows = compare_responses(&preset.model, &request, &all_methods(), initial, &control, &|_| {});
            bar.finish();
            control.check()?;
            let figure = target.map(|t| (t, plot::results::compare_responses(&rows)));
            emit_and_plot(|| output::response_comparison(&request, &rows, a.format), &a.output, figure)
        }
        Command::Compare(a) => {
            let target = figure_target(&a.plot, &a.output)?;
            let preset = build_preset(&a.model)?;
            let start = Start { state: initial_state(&a.initial, &preset)?, ..Start::default() };
            let bar = Progress::start(&control, "compare");
            let rows = compare(&preset.model, &start, &all_methods(), &control);
            bar.finish();
            let figure = target.map(|t| (t, plot::results::compare(&preset.model, &rows)));
            emit_and_plot(|| output::comparison(&preset.model, &rows, a.format), &a.output, figure)
        }
        Command::Poincare(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_poincare(&a, preset, &control);
            }
            let target = figure_target(&a.plot, &a.output)?;
            let preset = build_preset(&a.model)?;
            let model = &preset.model;
            if a.periods == 0 {
                bail!("--periods 0: at least 1 Poincare point is needed");
            }
            check_plot_samples(&target, a.periods, "--periods")?;
            let fields = [("omega", json!(model.omega))];
            let rows = output::Rows::new(DocumentKind::Poincare, a.format, &["n", "d", "v"], true, &fields, "rows");
            if let Some(target) = target {
                let points = analysis::poincare_section(
                    model,
                    initial_state(&a.initial, &preset)?,
                    a.transient,
                    a.periods,
                    &control,
                )?;
                if a.output.output.is_some() {
                    stream_computed(&a.output, rows, points.iter().flatten().copied().collect())?;
                }
                return target.save(&plot::results::poincare(model.omega, &points));
            }
            // Each chunk continues from the last point, with no new transient.
            let (mut z, mut transient, mut left) = (initial_state(&a.initial, &preset)?, a.transient, a.periods);
            stream(&a.output, rows, || {
                let count = left.min(CHUNK);
                if count == 0 {
                    return Ok(Vec::new());
                }
                let points = analysis::poincare_section(model, z, transient, count, &control)?;
                z = *points.last().unwrap_or(&z);
                (transient, left) = (0, left - count);
                Ok(points.iter().flatten().copied().collect())
            })
        }
        Command::Bifurcation(a) => {
            if let Some(preset) = train::load(&a.model)? {
                return train::run_bifurcation(&a, preset, &control);
            }
            bifurcation::run(&a, &control)
        }
        Command::Branch(a) => continuation::run_branch(&a, &control),
        Command::Boundary(a) => continuation::run_boundary(&a, &control),
        Command::Map(a) => map::run_map(a, &control),
        Command::Merge(a) => map::run_merge(a),
        Command::Figures(a) => {
            let bar = Progress::start(&control, "figures: regime map cells");
            let done = plot::paper::run(&a, &control);
            bar.finish();
            done
        }
        Command::Train(a) => match a.action {
            args::TrainAction::Show(show) => train::run_show(&show),
        },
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
            let trains = backlash::train::file::built_in();
            let width = preset::built_in_names()
                .iter()
                .chain(&backlash::train::file::built_in_names())
                .map(|n| n.len())
                .max()
                .unwrap_or(12);
            for p in preset::built_in() {
                let note = if overridden.contains(&p.name) { " (overridden by your own)" } else { "" };
                text.push_str(&format!("{:<width$} {}{note}\n", p.name, p.description));
            }
            for p in &trains {
                text.push_str(&format!("{:<width$} gear train: {}\n", p.name, p.description));
            }
            if let Some(dir) = user {
                for user in preset::user_presets(&dir) {
                    let train = preset::read_text(&user.path)
                        .ok()
                        .filter(|t| backlash::train::file::is_train(t))
                        .map(|t| backlash::train::file::parse(&t, &user.path.display().to_string()));
                    match (user.preset, train) {
                        (_, Some(Ok(p))) => text.push_str(&format!(
                            "{:<width$} gear train: {} ({})\n",
                            p.name,
                            p.description,
                            user.path.display()
                        )),
                        (_, Some(Err(e))) | (Err(e), None) => {
                            text.push_str(&format!("{:<width$} error: {e}\n", "(broken)"))
                        }
                        (Ok(p), None) => {
                            text.push_str(&format!("{:<width$} {} ({})\n", p.name, p.description, user.path.display()))
                        }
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
            let view = a.view;
            if let Some(train) = train::load(&a.model)? {
                if a.method.method != "exact" || !a.method.opt.is_empty() || a.initial.is_some() {
                    bail!(
                        "{} is a gear train: its view solves it exactly from rest (no --method, --opt or --initial)",
                        train.name
                    );
                }
                let frame =
                    crate::tui::render_train_frame(&train, view, a.branch, &a.size, a.theme.as_deref(), a.ansi)?;
                return emit(&frame, &a.output);
            }
            let preset = build_preset(&a.model)?;
            let options = option_pairs(&a.method.opt)?;
            let frame = crate::tui::render_frame(&crate::tui::RenderRequest {
                preset: None,
                built: Some(&preset),
                method: &a.method.method,
                options: &options,
                view,
                initial: a.initial.is_some().then(|| parse_state(&a.initial)).transpose()?,
                branch: a.branch,
                size: &a.size,
                theme: a.theme.as_deref(),
                ansi: a.ansi,
            })?;
            emit(&frame, &a.output)
        }
        Command::MeasureView(a) => {
            let text = crate::tui::measure::measure(a.what, a.iterations)?;
            println!("{text}");
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 30: `time --plot --periods 31250` (64 samples a period: 2,000,000 intervals and
    /// the end sample) is drawn; one sample more is refused, and without a figure any count is.
    #[test]
    fn a_figure_takes_two_million_intervals_and_their_end() {
        let target = Some(Target { path: "x.svg".into(), file_type: plot::FileType::Svg, size: (800, 600) });
        assert!(check_plot_samples(&target, 31_250 * 64 + 1, "--periods").is_ok());
        let refused = check_plot_samples(&target, 31_250 * 64 + 2, "--periods").unwrap_err().to_string();
        assert!(refused.contains("2000002 samples") && refused.contains("--periods"), "{refused}");
        assert!(check_plot_samples(&None, usize::MAX, "--periods").is_ok());
    }
}
