//! Gear trains on the command line: every command that takes a preset takes a train preset
//! (`map` apart, in `map/`), and `train show` prints what it assembles. The same library calls as everywhere.

use super::args::{self, Format, ModelArgs};
use super::progress::Progress;
use super::{emit, number, option_pairs, output, stream, CHUNK};
use crate::files;
use anyhow::{bail, Context, Result};
use backlash::format::DocumentKind;
use backlash::train::file::{self as train_file, Form, TrainPreset};
use backlash::train::steady::{self, TrainMethod, TrainRun, TrainSolver, TrainState};
use backlash::train::table;
use backlash::Control;
use nalgebra::{DMatrix, DVector};
use serde_json::json;

/// The train preset `args` names, with --set and --omega applied; None where it names a gear
/// pair's preset (or none).
pub fn load(args: &ModelArgs) -> Result<Option<TrainPreset>> {
    let Some(name) = args.preset.as_deref() else { return Ok(None) };
    let dir = files::user_dir("presets");
    let Some(mut preset) = train_file::find(name, dir.as_deref())? else { return Ok(None) };
    for (flag, given) in [
        ("--harmonic", !args.harmonic.is_empty()),
        ("--stage", !args.stage.is_empty()),
        ("--mesh-harmonic", !args.mesh_harmonic.is_empty()),
        ("--te-harmonic", !args.te_harmonic.is_empty()),
    ] {
        if given {
            bail!(
                "{flag}: {name} is a gear train; its harmonics and stages are written in the preset, its scalars set with --set KEY=VALUE (docs/TRAINS.md)"
            );
        }
    }
    for item in &args.set {
        let (key, value) = item.split_once('=').with_context(|| format!("--set `{item}`: expected KEY=VALUE"))?;
        preset.set(key.trim(), number(value, &format!("--set {key}"))?).with_context(|| format!("--set {item}"))?;
    }
    if let Some(w) = &args.omega {
        preset.set("omega", number(w, "--omega")?).context("--omega")?;
    }
    Ok(Some(preset))
}

/// Refuses a train preset where a command takes none yet.
pub fn refuse(args: &ModelArgs) -> Result<()> {
    let Some(name) = args.preset.as_deref() else { return Ok(()) };
    let dir = files::user_dir("presets");
    if let Some(preset) = train_file::find(name, dir.as_deref())? {
        bail!("{} is a gear train, which this command does not take (a gear pair's preset only)", preset.name);
    }
    Ok(())
}

/// The clearance --clearance names, 0-based.
pub(super) fn clearance(args: &ModelArgs, preset: &TrainPreset) -> Result<usize> {
    let count = preset.train.clearances.len();
    match args.clearance {
        None => Ok(0),
        Some(j) if (1..=count).contains(&j) => Ok(j - 1),
        Some(j) if count == 1 => bail!("--clearance {j}: {} has one clearance", preset.name),
        Some(j) => bail!("--clearance {j}: {} has clearances 1 to {count}", preset.name),
    }
}

/// The method and search settings from --method and --opt.
pub(super) fn settings(method: &args::MethodArgs) -> Result<TrainSolver> {
    Ok(TrainSolver::named(&method.method, &option_pairs(&method.opt)?)?)
}

/// --initial for a train: its 2n numbers q1..qn, v1..vn; rest where not given.
pub(super) fn start(text: &Option<String>, preset: &TrainPreset) -> Result<Option<TrainState>> {
    let Some(text) = text else { return Ok(None) };
    let size = 2 * preset.train.coordinates();
    let values: Vec<f64> = text.split(',').map(|x| number(x, "--initial")).collect::<Result<_>>()?;
    if values.len() != size {
        bail!("--initial: {} takes {size} numbers (q1..qn, then v1..vn), not {}", preset.name, values.len());
    }
    Ok(Some(DVector::from_vec(values)))
}

/// `steady` on a train.
pub fn run_steady(a: &args::SteadyArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let which = clearance(&a.model, &preset)?;
    let solver = settings(&a.method)?;
    if a.all {
        if solver.method != TrainMethod::Exact || a.initial.is_some() {
            bail!("--all: a train's attractors are searched on its exact flow from a grid of starts (no --method, no --initial)");
        }
        let bar = Progress::start(control, "attractors");
        let found = backlash::train::attractors::attractors(&preset.train, which, a.grid, &solver.search, control)?;
        bar.finish();
        let text = match a.format {
            Format::Json => table::attractors_json(&found, which, a.grid),
            Format::Csv | Format::Table => table::attractors_csv(&preset.train, &found),
        };
        return emit(&text, &a.output);
    }
    let start = start(&a.initial, &preset)?;
    let found = steady::steady(&preset.train, start.as_ref(), false, &solver, control)?;
    let text = match a.format {
        Format::Json => table::steady_json(&found, which, solver.method.name()),
        Format::Csv => table::steady_csv(&preset.train, &found),
        Format::Table => {
            let (mut head, mut row) = (table::steady_columns(&preset.train), table::steady_row(&found));
            if let Some(c) = &found.exact_check {
                // The exact check of an integrated answer: its verdict, the largest distance, why.
                let largest = c.distance.iter().flatten().map(|d| d.largest()).fold(0.0, f64::max);
                head.extend(["exact_check", "check_distance", "check_reason"].map(String::from));
                row.push(c.verdict.as_str().to_string());
                row.push(if c.distance.is_some() { backlash::format::csv_number(largest) } else { String::new() });
                row.push(c.reason.clone().unwrap_or_default());
            }
            output::one_per_line(&head, &row)
        }
    };
    emit(&text, &a.output)
}

/// `branch` on a train: the exact branch in one of its keys (w over the preset's sweep range
/// by default), with its folds, period doublings, Neimark-Sacker points and grazings.
pub fn run_branch(a: &args::BranchArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    let which = clearance(&a.model, &preset)?;
    let (key, from, to) = match &a.param {
        None => ("omega".to_string(), preset.sweep.from, preset.sweep.to),
        Some(text) => range(text, "--param")?,
    };
    preset.get(&key).with_context(|| format!("--param {key}"))?;
    let settings = super::continuation::settings(&a.opt, a.max_points, "--max-points")?;
    let start = start(&a.initial, &preset)?;
    let bar = Progress::start(control, "branch");
    let found =
        backlash::train::branch::branch(&preset, &key, (from, to), start.as_ref(), &settings, control, &|_| {})?;
    bar.finish();
    let figure = target.map(|t| (t, crate::plot::train::branch(&found, which)));
    super::emit_and_plot(
        || match a.format {
            Format::Json => table::branch_json(&found),
            Format::Csv | Format::Table => table::branch_csv(&found, &preset.train),
        },
        &a.output,
        figure,
    )
}

/// KEY=FROM:TO of `flag`.
fn range(text: &str, flag: &str) -> Result<(String, f64, f64)> {
    let (key, range) = text
        .split_once('=')
        .and_then(|(k, r)| Some((k.trim(), r.split_once(':')?)))
        .with_context(|| format!("{flag} `{text}`: expected KEY=FROM:TO"))?;
    let (from, to) = (number(range.0, &format!("{flag} FROM"))?, number(range.1, &format!("{flag} TO"))?);
    Ok((key.to_string(), from, to))
}

/// `boundary` on a train: the threshold curves of one event in two of its keys.
pub fn run_boundary(a: &args::BoundaryArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    use backlash::train::boundary::{boundary, TrainRange};
    use backlash::train::branch::TrainEventKind;
    let target = super::figure_target(&a.plot, &a.output)?;
    let (kind, suffix) = TrainEventKind::parse(&a.event).map_err(|e| anyhow::anyhow!("--{e}"))?;
    let clearance = match (suffix, a.model.clearance) {
        (Some(j), Some(k)) if j != k => bail!("--event {} and --clearance {k}: two clearances; give one", a.event),
        (j, k) => j.or(k),
    };
    let (xk, xf, xt) = range(&a.x, "--x")?;
    let (yk, yf, yt) = range(&a.y, "--y")?;
    let (x, y) = (TrainRange { key: xk, from: xf, to: xt }, TrainRange { key: yk, from: yf, to: yt });
    let settings = super::continuation::settings(&a.opt, a.points, "--points")?;
    let start = start(&a.initial, &preset)?;
    let bar = Progress::start(control, "boundary");
    let found = boundary(&preset, (kind, clearance), &x, &y, start.as_ref(), &settings, control)?;
    bar.finish();
    let figure = target.map(|t| (t, crate::plot::train::boundary(&found)));
    super::emit_and_plot(
        || match a.format {
            Format::Json => table::boundary_json(&found),
            Format::Csv | Format::Table => table::boundary_csv(&found, &preset.train),
        },
        &a.output,
        figure,
    )
}

/// `spectrum` on a train: the lines of clearance --clearance's u on the steady state.
pub fn run_spectrum(a: &args::SpectrumArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    if !(a.up_to.is_finite() && a.up_to > 0.0) {
        bail!("--up-to {:?}: the highest frequency must be a positive finite multiple of w", a.up_to);
    }
    let which = clearance(&a.model, &preset)?;
    let solver = settings(&a.method)?;
    let start = start(&a.initial, &preset)?;
    let train = &preset.train;
    let found = steady::steady(train, start.as_ref(), false, &solver, control)?;
    let s = backlash::train::section::spectrum(train, &found, which, solver.method, control)?;
    let (omega, name) = (train.omega, solver.method.name());
    let limit = a.up_to * omega * (1.0 + 1e-9);
    let figure = target.map(|t| (t, crate::plot::results::spectrum(name, omega, &s, limit)));
    let json = a.format == Format::Json;
    super::emit_and_plot(|| table::spectrum_table(&s, omega, which, limit, name, json), &a.output, figure)
}

/// `poincare` on a train: its state at t = n T after the transient.
pub fn run_poincare(a: &args::PoincareArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    if a.periods == 0 {
        bail!("--periods 0: at least 1 Poincare point is needed");
    }
    let which = clearance(&a.model, &preset)?;
    let start = start(&a.initial, &preset)?;
    let train = &preset.train;
    let points =
        backlash::train::section::poincare(train, start.as_ref(), a.transient, a.periods, TrainMethod::Exact, control)?;
    let figure = target.map(|t| (t, crate::plot::train::poincare(train, train.omega, &points, which)));
    let json = a.format == Format::Json;
    super::emit_and_plot(|| table::poincare_table(train, &points, table::METHOD, json), &a.output, figure)
}

/// `bifurcation` on a train: the section after the transient at each frequency.
pub fn run_bifurcation(a: &args::BifurcationArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    if a.periods == 0 {
        bail!("--periods 0: at least 1 Poincare sample per frequency is needed");
    }
    let which = clearance(&a.model, &preset)?;
    let request = super::preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
    request.validate()?;
    let directions = request.directions.list().len();
    let rows = request.points.saturating_mul(a.periods).saturating_mul(directions);
    if rows > super::BIFURCATION_ROWS {
        bail!(
            "bifurcation: {} points x {} periods x {directions} directions = {rows} rows is more than the 10^7 allowed; lower --points or --periods",
            request.points,
            a.periods
        );
    }
    let start = start(&a.initial, &preset)?;
    let train = &preset.train;
    let bar = Progress::start(control, "bifurcation");
    let columns = backlash::train::section::bifurcation(
        train,
        &request,
        start.as_ref(),
        (a.transient, a.periods),
        TrainMethod::Exact,
        control,
    )?;
    bar.finish();
    let figure = target.map(|t| (t, crate::plot::train::bifurcation(train, &columns, which)));
    let json = a.format == Format::Json;
    super::emit_and_plot(|| table::bifurcation_table(train, &columns, table::METHOD, json), &a.output, figure)
}

/// `sweep` on a train.
pub fn run_sweep(a: &args::SweepArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    let which = clearance(&a.model, &preset)?;
    let solver = settings(&a.method)?;
    if a.initial.is_some() {
        bail!("--initial: a train's sweep starts from rest");
    }
    let request = super::preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
    let bar = Progress::start(control, "sweep");
    let rows = steady::sweep(&preset.train, &request, &solver, control)?;
    bar.finish();
    let figure = target.map(|t| (t, crate::plot::train::sweep(&rows, which, solver.method.name())));
    super::emit_and_plot(
        || match a.format {
            Format::Json => table::sweep_json(&rows, which, solver.method.name()),
            Format::Csv | Format::Table => table::sweep_csv(&preset.train, &rows),
        },
        &a.output,
        figure,
    )
}

/// `time` on a train: rows written as they are computed.
pub fn run_time(a: &args::TimeArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    if !a.at.is_empty() || a.t_end.is_some() {
        bail!("--at and --t-end: a gear train's time response takes --periods and --samples-per-period");
    }
    let target = super::figure_target(&a.plot, &a.output)?;
    let method = settings(&a.method)?.method;
    let periods = a.periods.unwrap_or(20.0);
    if !(periods > 0.0 && periods <= 1e9) {
        bail!("--periods {periods}: a train's time response runs more than 0 and up to 1e9 periods");
    }
    if !(2..=100_000).contains(&a.samples_per_period) {
        bail!("--samples-per-period {}: allowed 2 to 100000", a.samples_per_period);
    }
    let train = &preset.train;
    let start = start(&a.initial, &preset)?.unwrap_or_else(|| DVector::zeros(2 * train.coordinates()));
    let span = train.period() * periods;
    let intervals = backlash::response::time_intervals(periods, a.samples_per_period) as usize;
    let columns = table::time_columns(train);
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let fields = [("method", json!(method.name())), ("omega", json!(train.omega))];
    let rows = output::Rows::new(DocumentKind::TrainTime, a.format, &names, false, &fields, "rows");
    let mut run = TrainRun::new(train, start, method)?;
    if let Some(target) = target {
        // A figure holds the whole run: its samples are bounded first.
        super::check_plot_samples(&Some(target.clone()), intervals + 1, "--periods or --samples-per-period")?;
        let times: Vec<f64> = (0..=intervals).map(|i| backlash::response::even_time(span, intervals, i)).collect();
        let states = run.advance(&times, control)?;
        let values: Vec<f64> = table::time_rows(train, &times, &states).into_iter().flatten().collect();
        if a.output.output.is_some() {
            super::stream_computed(&a.output, rows, values)?;
        }
        return target.save(&crate::plot::train::time(train, method.name(), &times, &states));
    }
    let mut done = 0;
    stream(&a.output, rows, || {
        let end = (done + CHUNK).min(intervals + 1);
        let times: Vec<f64> = (done..end).map(|i| backlash::response::even_time(span, intervals, i)).collect();
        let states = run.advance(&times, control)?;
        done = end;
        Ok(table::time_rows(train, &times, &states).into_iter().flatten().collect())
    })
}

/// `train show`: the coordinates, the matrices and the clearances the preset assembles.
pub fn run_show(a: &args::TrainShowArgs) -> Result<()> {
    let model = ModelArgs { preset: Some(a.preset.clone()), set: a.set.clone(), ..ModelArgs::empty() };
    let Some(preset) = load(&model)? else {
        bail!("{} is not a gear train preset (`backlash presets` lists them)", a.preset);
    };
    let train = &preset.train;
    let mut text = format!("{}: {}\n", preset.name, preset.description);
    let form = match &preset.form {
        Form::Matrix => "matrices ([train])".to_string(),
        Form::Built(b) => {
            let count = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
            format!(
                "{}, {}, {} ([[gears]])",
                count(b.gears.len(), "gear", "gears"),
                count(b.meshes.len(), "mesh", "meshes"),
                count(b.shafts.len(), "shaft", "shafts")
            )
        }
    };
    text.push_str(&format!("form: {form}; omega = {}\n", train.omega));
    text.push_str(&format!("coordinates: {}\n", train.names.join(", ")));
    if let Some(b) = &preset.kinematic {
        text.push_str(&matrix("kinematic matrix B (rows: coordinates, columns: gears)", b));
    }
    text.push_str(&matrix("mass M", &train.mass));
    text.push_str(&matrix("damping C", &train.damping));
    text.push_str(&matrix("stiffness K", &train.stiffness));
    text.push_str(&format!("mean force F0: {}\n", vector(&train.mean_force)));
    for h in &train.harmonics {
        text.push_str(&format!("harmonic order {} phase {}: F = {}\n", h.order, h.phase, vector(&h.amplitude)));
    }
    for (j, c) in train.clearances.iter().enumerate() {
        let side = |s: backlash::train::Contact| s.clearance().map_or("none".to_string(), |b| b.to_string());
        text.push_str(&format!(
            "clearance {}: u = {} . q, stiffness {}, stiffness_ratio {}, drive_clearance {}, back_clearance {}{}\n",
            j + 1,
            vector(&c.direction),
            c.stiffness,
            c.stiffness_ratio,
            side(c.drive),
            side(c.back),
            if c.stages.is_empty() { String::new() } else { format!(", {} stages", c.stages.len()) }
        ));
    }
    emit(&text, &a.output)
}

fn vector(v: &DVector<f64>) -> String {
    format!("[{}]", v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", "))
}

/// A matrix, one row a line, every number in its shortest round-trip form.
fn matrix(title: &str, m: &DMatrix<f64>) -> String {
    let mut text = format!("{title}:\n");
    for row in m.row_iter() {
        let cells: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
        text.push_str(&format!("  [{}]\n", cells.join(", ")));
    }
    text
}

/// `compare` on a train: every method at w, each against the exact one.
pub fn run_compare(a: &args::CompareArgs, preset: TrainPreset, control: &Control) -> Result<()> {
    let which = clearance(&a.model, &preset)?;
    if a.from.is_some() || a.to.is_some() || a.points.is_some() {
        let target = super::figure_target(&a.plot, &a.output)?;
        if a.initial.is_some() {
            bail!("--initial: a train's sweeps start from rest");
        }
        let request = super::preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
        let bar = Progress::start(control, "compare");
        let rows = backlash::train::compare::compare_responses(&preset.train, &request, which, control, &|_| {})?;
        bar.finish();
        let figure = target.map(|t| (t, crate::plot::train::compare_responses(&rows, which)));
        let text = || match a.format {
            Format::Json => table::compare_responses_json(&rows, &request, which),
            Format::Csv => table::compare_responses_csv(&rows),
            Format::Table => responses_table(&request, &rows, which),
        };
        return super::emit_and_plot(text, &a.output, figure);
    }
    if a.plot.plot.is_some() {
        bail!(
            "--plot: a train's comparison at one w is a table; `compare --from/--to --plot` draws every method's sweep"
        );
    }
    let start = start(&a.initial, &preset)?;
    let bar = Progress::start(control, "compare");
    let rows = backlash::train::compare::compare(&preset.train, start.as_ref(), control);
    bar.finish();
    control.check()?;
    let text = match a.format {
        Format::Json => table::compare_json(&rows, preset.train.omega, which),
        Format::Csv => table::compare_csv(&preset.train, &rows),
        Format::Table => compare_table(&preset, &rows, which),
    };
    emit(&text, &a.output)
}

/// The comparison for reading: clearance J's measures, the exact check's verdict, the
/// differences in J's amplitude and mean and the largest over every clearance.
fn compare_table(preset: &TrainPreset, rows: &[backlash::train::compare::TrainComparison], which: usize) -> String {
    use super::output::{exponent, fixed};
    let count = preset.train.clearances.len();
    let mut out = format!(
        "w = {}, clearance {} of {count}  (difference = method - exact; `largest d`: over every clearance)\n",
        backlash::format::csv_number(preset.train.omega),
        which + 1
    );
    out.push_str(&format!(
        "{:<13} {:>6} {:>8} {:>11} {:>11} {:>11} {:>11} {:>7} {:>10} {:>10} {:>10} {:>9}\n",
        "method", "period", "stab.", "amplitude", "max", "min", "mean", "check", "d ampl.", "d mean", "largest d", "ms"
    ));
    for c in rows {
        let Ok(s) = &c.steady else {
            out.push_str(&format!("{:<13} error: {}\n", c.method, c.steady.as_ref().err().map_or("", |e| e.as_str())));
            continue;
        };
        let u = &s.clearances[which];
        let d = c.difference.as_ref();
        let mine = d.map(|d| d[which]);
        let largest =
            d.map(|d| d.iter().flat_map(|x| [x.amplitude, x.max, x.min, x.mean]).fold(0.0, |m: f64, x| m.max(x.abs())));
        let check = s.exact_check.as_ref().map_or("-", |k| k.verdict.as_str());
        out.push_str(&format!(
            "{:<13} {:>6} {:>8} {} {} {} {} {:>7} {} {} {} {}\n",
            c.method,
            s.period.map_or("-".to_string(), |p| p.to_string()),
            s.stability.map_or("-", |x| x.as_str()),
            fixed(Some(u.amplitude), 11, 6),
            fixed(Some(u.max), 11, 6),
            fixed(Some(u.min), 11, 6),
            fixed(Some(u.mean), 11, 6),
            check,
            exponent(mine.map(|d| d.amplitude), 10, 2),
            exponent(mine.map(|d| d.mean), 10, 2),
            exponent(largest, 10, 2),
            fixed(Some(c.seconds * 1e3), 9, 2)
        ));
    }
    out
}

/// Every method's agreement with the exact sweep, for reading.
fn responses_table(
    request: &backlash::response::SweepRequest,
    rows: &[backlash::train::compare::TrainResponseComparison],
    which: usize,
) -> String {
    use super::output::{exponent, fixed};
    let mut out = format!(
        "w = {} to {}, {} points, clearance {}  (missed: largest |dA| from an exact orbit to the method's nearest verified row at its w; extra: from a verified row to the nearest exact orbit; non-orbits: rows no exact orbit is near; median and worst: the verified rows' distances from their exact orbits, relative to the orbit's amplitude)\n",
        backlash::format::csv_number(request.from),
        backlash::format::csv_number(request.to),
        request.points,
        which + 1
    );
    out.push_str(&format!(
        "{:<13} {:>11} {:>11} {:>10} {:>9} {:>7} {:>7} {:>9} {:>9} {:>9}\n",
        "method", "missed", "extra", "non-orbits", "verified", "failed", "rows", "median", "worst", "ms"
    ));
    for c in rows {
        let ms = fixed(Some(c.seconds * 1e3), 9, 0);
        match (&c.rows, &c.agreement) {
            (_, Some(a)) => out.push_str(&format!(
                "{:<13} {} {} {:>10} {:>9} {:>7} {:>7} {} {} {ms}\n",
                c.method,
                exponent(Some(a.missed), 11, 3),
                exponent(a.extra, 11, 3),
                a.non_orbits,
                a.verified,
                a.failed,
                a.rows,
                exponent(a.distance_median, 9, 2),
                exponent(a.distance_worst, 9, 2),
            )),
            (Ok(r), None) => {
                let failed = r.iter().filter(|x| x.steady.is_err()).count();
                out.push_str(&format!(
                    "{:<13} {:>11} {:>11} {:>10} {:>9} {failed:>7} {:>7} {:>9} {:>9} {ms}\n",
                    c.method,
                    "-",
                    "-",
                    "-",
                    "-",
                    r.len(),
                    "-",
                    "-"
                ));
            }
            (Err(e), None) => out.push_str(&format!("{:<13} error: {e}\n", c.method)),
        }
    }
    out
}
