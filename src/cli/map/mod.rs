//! `map` and `merge`: a parameter map as CSV whose `#` header says what it is a map of (a gear
//! pair's, `backlash.map/1`, or a train's, `backlash.train_map/1`), and the shards of a map
//! joined into the very file one run would have written.
//!
//! The file: the header lines (`# key: value`, then the model as TOML), the column names
//! `row,x,y,<measures>,error`, and one line per cell, rows in increasing y and cells in
//! increasing x. Numbers are in their shortest round-trip form, so a cell's text depends
//! only on its row's computation and shards merge byte for byte.

mod check;
mod figure;
mod header;
mod merge;
pub(super) mod spool;

use super::args::{Format, MapArgs, MethodArgs, OutputArgs, RowDirection};
use super::progress::Progress;
use super::{build_preset, initial_state};
use crate::files::Destination;
use crate::map_text::{cell_text, columns as columns_of, JsonCells};
use crate::plot::Target;
use anyhow::{bail, Context, Result};
use backlash::format::DocumentKind;
use backlash::map::{self, Axis, Column, MapPoint, MapProblem, MapSpec, Measure, PairMap, Shard};
use backlash::methods::{self, Settings};
use backlash::preset::{self, Preset, SweepRange};
use backlash::response::Direction;
use backlash::train::file::{self as train_file, TrainPreset};
use backlash::train::map::{TrainMap, TrainMapSpec};
use backlash::{Control, Error};
use figure::{check_plot_size, figure, figure_columns};
use header::Header;
pub use merge::run_merge;
use spool::Spool;
use std::io::{IsTerminal, Write};

/// `KEY=FROM:TO:POINTS` (or `KEY:FROM:TO:POINTS`) over a gear pair's keys; `what` names the
/// option.
fn parse_axis(text: &str, what: &str) -> Result<Axis> {
    Axis::parse(text).map_err(|e| anyhow::anyhow!("{what} {e}"))
}

/// The columns a header's `measures` line names.
fn parse_columns(text: &str) -> Result<Vec<Column>> {
    let mut out = Vec::new();
    for name in text.split(',') {
        let c = Column::parse(name).map_err(|e| anyhow::anyhow!("--measure: {e}"))?;
        if out.contains(&c) {
            bail!("--measure: `{}` is given twice", c.name());
        }
        out.push(c);
    }
    Ok(out)
}

/// The columns of `--measure`, each one the map's model has; `default` where not given.
fn measures(
    text: Option<&str>,
    default: Vec<Column>,
    check: &dyn Fn(&Column) -> backlash::Result<()>,
) -> Result<Vec<Column>> {
    let Some(text) = text else { return Ok(default) };
    let columns = parse_columns(text)?;
    for c in &columns {
        check(c).map_err(|e| anyhow::anyhow!("--measure: {e}"))?;
    }
    Ok(columns)
}

/// The method's settings, every one written out (defaults too), so that shards run with the
/// same settings spelled differently still merge.
fn method_settings(args: &MethodArgs) -> Result<Settings> {
    let mut settings = methods::default_settings(&args.method)?;
    for o in &args.opt {
        let (k, v) = o.split_once('=').with_context(|| format!("--opt `{o}`: expected KEY=VALUE"))?;
        settings.set(k.trim(), v.trim())?;
    }
    Ok(settings)
}

/// The header lines both kinds of map have, after `program`: the axes, the direction, the
/// initial state, the method, its settings and the columns.
fn fields(
    (x, y, direction): (&Axis, &Axis, Direction),
    initial: &[f64],
    settings: &Settings,
    columns: &[Column],
) -> Vec<(&'static str, String)> {
    let written: Vec<String> =
        settings.specs.iter().zip(&settings.values).map(|(s, v)| format!("{}={v}", s.key)).collect();
    let names: Vec<String> = columns.iter().map(Column::name).collect();
    let initial: Vec<String> = initial.iter().map(|v| format!("{v:?}")).collect();
    vec![
        ("x", x.to_string()),
        ("y", y.to_string()),
        ("direction", direction.as_str().to_string()),
        ("initial", initial.join(",")),
        ("method", settings.method.to_string()),
        ("settings", written.join(" ")),
        ("measures", names.join(",")),
    ]
}

/// Where the data goes: with --plot only where --output says (None without it).
fn data_output(target: &Option<Target>, output: &OutputArgs) -> Result<Option<Destination>> {
    match (target, &output.output) {
        (Some(_), None) => Ok(None),
        (_, path) => Ok(Some(Destination::open(path.as_deref())?)),
    }
}

fn direction(d: RowDirection) -> Direction {
    match d {
        RowDirection::Up => Direction::Up,
        RowDirection::Down => Direction::Down,
    }
}

pub fn run_map(a: MapArgs, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    if let Some(preset) = super::train::load(&a.model)? {
        return run_train_map(&a, &preset, target, control);
    }
    let preset = build_preset(&a.model)?;
    let settings = method_settings(&a.method)?;
    let method = methods::build(&settings)?;
    let spec = MapSpec {
        x: match &a.x {
            Some(text) => parse_axis(text, "--x")?,
            None => Axis::new("omega", preset.sweep.from, preset.sweep.to, preset.sweep.points)?,
        },
        y: parse_axis(&a.y, "--y")?,
        direction: direction(a.direction),
        initial: initial_state(&a.initial, &preset)?,
    };
    spec.validate(&preset.model)?;
    let default = Measure::DEFAULT.map(Column::pair).to_vec();
    let columns = measures(a.measure.as_deref(), default, &Column::check_pair)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
    let fields = fields((&spec.x, &spec.y, spec.direction), &spec.initial, &settings, &columns);
    // The sweep range of the preset is no part of the map.
    let model = preset::to_toml(&Preset { sweep: SweepRange::default(), ..preset.clone() })?;
    let header = Header::new(DocumentKind::Map, fields, shard, &model);
    let problem = PairMap { model: &preset.model, method: method.as_ref(), spec: &spec };
    let thresholds = || figure::thresholds(&preset.model, &spec, control);
    write(&a, &problem, Made { header, columns, clearance: None, target }, &thresholds, control)
}

/// `map` on a train preset: its keys on the axes, its columns per clearance.
fn run_train_map(a: &MapArgs, preset: &TrainPreset, target: Option<Target>, control: &Control) -> Result<()> {
    let settings = method_settings(&a.method)?;
    let solver = super::train::settings(&a.method)?;
    let axis = |text: &str, what: &str| TrainMapSpec::axis(preset, text).map_err(|e| anyhow::anyhow!("{what} {e}"));
    let sweep = preset.sweep;
    let spec = TrainMapSpec {
        x: match &a.x {
            Some(text) => axis(text, "--x")?,
            None => Axis { key: "omega".into(), from: sweep.from, to: sweep.to, points: sweep.points },
        },
        y: axis(&a.y, "--y")?,
        direction: direction(a.direction),
        initial: super::train::start(&a.initial, preset)?,
    };
    spec.validate(preset)?;
    let count = preset.train.clearances.len();
    let columns = measures(a.measure.as_deref(), Column::train_default(count), &|c| c.check_train(count))?;
    let clearance = super::train::clearance(&a.model, preset)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
    let rest = vec![0.0; 2 * preset.train.coordinates()];
    let initial = spec.initial.as_ref().map_or(rest, |z| z.as_slice().to_vec());
    let fields = fields((&spec.x, &spec.y, spec.direction), &initial, &settings, &columns);
    let model = train_file::to_toml(&TrainPreset { sweep: SweepRange::default(), ..preset.clone() })?;
    let header = Header::new(DocumentKind::TrainMap, fields, shard, &model);
    let problem = TrainMap { preset, solver: &solver, spec: &spec };
    let thresholds = || figure::train_thresholds(preset, &spec, control);
    write(a, &problem, Made { header, columns, clearance: Some(clearance), target }, &thresholds, control)
}

/// What a map's run has made of its arguments before any work.
struct Made {
    header: Header,
    columns: Vec<Column>,
    /// The clearance whose regime the figure colours (a train's).
    clearance: Option<usize>,
    target: Option<Target>,
}

/// The shard's rows of `problem`, written as they come (or only counted with --check), and the
/// figure.
fn write<P: MapProblem>(
    a: &MapArgs,
    problem: &P,
    made: Made,
    thresholds: &dyn Fn() -> Result<Vec<figure::Curve>>,
    control: &Control,
) -> Result<()>
where
    P::Point: MapPoint,
{
    let Made { header, columns, clearance, target } = made;
    let shard = header.shard;
    if shard != Shard::WHOLE && a.format == Format::Json {
        bail!("--shard writes CSV, the format `merge` reads; `merge --format json` writes the joined map as JSON");
    }
    let (x, y, direction) = problem.grid();
    let rows = shard.rows(y.points)?;
    check_plot_size(&target, x.points * y.points)?;
    if target.is_some() {
        figure_columns(&columns, a.plot_measure.as_deref(), clearance)?;
    }
    if a.check {
        let (nx, ny) = (x.points, y.points);
        let text = format!("map {nx} x {ny} = {} cells; shard {shard}: rows {}\n", nx * ny, merge::some_rows(&rows));
        return super::emit(&text, &a.output);
    }
    let mut out = data_output(&target, &a.output)?;
    let on_terminal = a.output.output.is_none() && out.is_some() && std::io::stdout().is_terminal();
    let bar = (!on_terminal).then(|| Progress::start(control, "map"));
    let mut cells = out.as_mut().map(|out| Cells::begin(a.format, &header, &columns, out)).transpose()?;
    let (mut kept, mut failure) = (String::new(), None);
    // Each row's cells go to a spool file as they are computed and from there to the output
    // in order: a row of any length takes the same memory.
    let begin = |index: usize| {
        Spool::new(index, y.value(index))
            .map_err(|e| Error::Input(format!("map: no temporary file for a row can be made: {e}")))
    };
    let cell = |spool: &mut Spool, _: usize, c: map::MapCell<P::Point>| {
        let line = cell_text(spool.index, spool.y, &c, &columns);
        spool.push(&line).map_err(|e| Error::Input(format!("map: cannot write a row's temporary file: {e}")))
    };
    let reversed = direction == Direction::Down;
    let done = map::rows_streamed_of(problem, &rows, control, &begin, &cell, &mut |_, _, spool| {
        let written = spool.drain(reversed, &mut |text| {
            if let (Some(out), Some(cells)) = (&mut out, &mut cells) {
                cells.lines(text, &columns, out)?;
            }
            if target.is_some() {
                kept.push_str(text);
            }
            Ok(())
        });
        if let Err(e) = written {
            failure = Some(e);
            return Err(Error::Cancelled);
        }
        if out.as_ref().is_some_and(Destination::closed) {
            return Err(Error::Cancelled);
        }
        Ok(())
    });
    if let Some(bar) = bar {
        bar.finish();
    }
    if let Some(e) = failure {
        return Err(e);
    }
    let closed = out.as_ref().is_some_and(Destination::closed);
    match done {
        Err(Error::Cancelled) if closed => {}
        other => other?,
    }
    if let (Some(mut out), Some(cells)) = (out, cells) {
        if !closed {
            cells.end(&mut out)?;
        }
        out.commit()?;
    }
    if let Some(target) = target {
        let curves = thresholds()?;
        target.save(&figure(&header, &kept, a.plot_measure.as_deref(), clearance, curves)?)?;
    }
    Ok(())
}

/// How the cells go out: as their CSV lines after the header, or as one JSON document made
/// from those lines (so both say the same).
enum Cells {
    Csv,
    Json(JsonCells),
}

impl Cells {
    fn begin(format: Format, header: &Header, columns: &[Column], out: &mut Destination) -> Result<Cells> {
        if format == Format::Json {
            let mut fields = header.fields.clone();
            fields.push(("shard".into(), header.shard.to_string()));
            return Ok(Cells::Json(JsonCells::begin(header.kind, &fields, &header.model.join("\n"), out)?));
        }
        out.write_all(format!("{}{}\n", header.text(), columns_of(columns)).as_bytes())?;
        Ok(Cells::Csv)
    }

    fn lines(&mut self, text: &str, columns: &[Column], out: &mut Destination) -> Result<()> {
        match self {
            Cells::Csv => Ok(out.write_all(text.as_bytes())?),
            Cells::Json(json) => json.cells(text, columns, out),
        }
    }

    fn end(self, out: &mut Destination) -> Result<()> {
        if let Cells::Json(json) = self {
            json.end(out)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map_text::{measure_text, measure_value, row_text};
    use backlash::map::{MapCell, MapRow};
    use backlash::{methods::build_with, Control, Model};

    /// What a cell's text says reads back as the number the library gives, for the
    /// figure of a merged map.
    #[test]
    fn cell_texts_read_back_as_their_values() {
        let model = Model::default().with_half_backlash(0.1);
        let spec = MapSpec::new(Axis::new("omega", 0.6, 1.0, 3).unwrap(), Axis::new("Fm", 0.0, 0.02, 2).unwrap());
        let method = build_with("exact", &[]).unwrap();
        let row = map::row(&model, method.as_ref(), &spec, 1, &Control::new()).unwrap();
        for cell in &row.cells {
            let point = cell.steady.as_ref().unwrap();
            for m in Measure::ALL {
                assert_eq!(measure_value(m, &measure_text(Column::pair(m), cell)), m.value(point), "{}", m.name());
            }
        }
        let failed: MapCell = MapCell { x: 1.0, steady: Err("solver failed: no orbit, \"here\"".into()) };
        let text = row_text(&MapRow { index: 0, y: 0.5, cells: vec![failed] }, &[Column::pair(Measure::Amplitude)]);
        assert_eq!(text, "0,1.0,0.5,,\"solver failed: no orbit, 'here'\"\n");
        assert_eq!(parse_axis("Fm:-0.01:0.01:5", "--y").unwrap(), Axis::new("mean_force", -0.01, 0.01, 5).unwrap());
        assert_eq!(parse_axis("Fm=-0.01:0.01:5", "--y").unwrap(), Axis::new("mean_force", -0.01, 0.01, 5).unwrap());
    }
}
