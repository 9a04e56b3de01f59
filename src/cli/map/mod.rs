//! `map` and `merge`: a parameter map as CSV whose `#` header says what it is a map of, and
//! the shards of a map joined into the very file one run would have written.
//!
//! The file: the header lines (`# key: value`, then the model as TOML), the column names
//! `row,x,y,<measures>,error`, and one line per cell, rows in increasing y and cells in
//! increasing x. Numbers are in their shortest round-trip form, so a cell's text depends
//! only on its row's computation and shards merge byte for byte.

mod check;
mod header;
mod spool;

use super::args::{Format, MapArgs, MergeArgs, MethodArgs, OutputArgs, RowDirection};
use super::progress::Progress;
use super::{build_preset, initial_state};
use crate::files::Destination;
use crate::map_text::{cell_text, columns as columns_of, measure_value, JsonCells};
use crate::plot::{self, Target};
use anyhow::{bail, Context, Result};
use backlash::map::{self, Axis, MapSpec, Measure, Shard};
use backlash::methods::{self, Settings};
use backlash::response::Direction;
use backlash::{Control, Error};
use check::CellCheck;
use header::Header;
use spool::Spool;
use std::io::{BufRead, IsTerminal, Write};

/// `KEY=FROM:TO:POINTS` (or `KEY:FROM:TO:POINTS`); `what` names the option.
fn parse_axis(text: &str, what: &str) -> Result<Axis> {
    Axis::parse(text).map_err(|e| anyhow::anyhow!("{what} {e}"))
}

fn axis_text(a: &Axis) -> String {
    a.to_string()
}

/// The measures of `--measure`; amplitude, period and regime by default.
fn parse_measures(text: Option<&str>) -> Result<Vec<Measure>> {
    let Some(text) = text else { return Ok(Measure::DEFAULT.to_vec()) };
    let mut out = Vec::new();
    for name in text.split(',') {
        let m = Measure::parse(name).map_err(|e| anyhow::anyhow!("--measure: {e}"))?;
        if out.contains(&m) {
            bail!("--measure: `{}` is given twice", m.name());
        }
        out.push(m);
    }
    Ok(out)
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

/// What a map's figure colours: the regime where it was measured, and beside it
/// `--plot-measure` (one of the map's), else the amplitude or the first numeric measure.
fn figure_measures(measures: &[Measure], chosen: Option<&str>) -> Result<(bool, Option<Measure>)> {
    let regime = measures.contains(&Measure::Regime);
    let heat = match chosen {
        None => {
            let numeric = || measures.iter().copied().find(|m| !m.is_categorical());
            measures.iter().copied().find(|m| *m == Measure::Amplitude).or_else(numeric)
        }
        Some(name) => {
            let m = Measure::parse(name).map_err(|e| anyhow::anyhow!("--plot-measure: {e}"))?;
            if !measures.contains(&m) {
                let names: Vec<&str> = measures.iter().map(|m| m.name()).collect();
                bail!("--plot-measure {name}: the map has no such column (it has {})", names.join(","));
            }
            Some(m)
        }
    };
    if !regime && heat.is_none() {
        bail!("--plot: the map has neither the regime nor a numeric measure to colour");
    }
    Ok((regime, heat))
}

/// The figure of a map from its header and cell lines (missing cells stay empty).
fn figure(
    header: &Header,
    lines: &str,
    chosen: Option<&str>,
    thresholds: Option<&backlash::continuation::Thresholds>,
) -> Result<plot::Figure> {
    let (x, y) = (header.axis("x")?, header.axis("y")?);
    let measures = header.measures()?;
    let (regime, heat) = figure_measures(&measures, chosen)?;
    let column_of = |m: Measure| measures.iter().position(|c| *c == m);
    let cells = x.points * y.points;
    let (mut regimes, mut values) = (vec![None; cells], vec![None; cells]);
    let step = if x.points > 1 { (x.to - x.from) / (x.points - 1) as f64 } else { 1.0 };
    for line in lines.lines() {
        let fields: Vec<&str> = line.splitn(measures.len() + 4, ',').collect();
        let row = fields.first().and_then(|r| r.parse::<usize>().ok());
        let at = fields.get(1).and_then(|v| v.parse::<f64>().ok());
        // The cell's column from its x: the grid's values are from + step i.
        let column = at.map(|v| ((v - x.from) / step).round()).filter(|c| *c >= 0.0 && *c < x.points as f64);
        let (Some(row), Some(column)) = (row, column) else { continue };
        let cell = row * x.points + column as usize;
        if cell >= cells {
            continue;
        }
        let text = |m: Measure| column_of(m).and_then(|i| fields.get(3 + i)).copied().unwrap_or("");
        if regime {
            regimes[cell] = measure_value(Measure::Regime, text(Measure::Regime));
        }
        if let Some(m) = heat {
            values[cell] = measure_value(m, text(m));
        }
    }
    let method = header.field("method")?;
    let title = format!("Map of the steady state ({method}, rows swept {} along x)", header.field("direction")?);
    let grid = (x.values(), y.values());
    Ok(plot::results::map(
        title,
        (x.key, y.key),
        grid,
        regime.then_some(regimes),
        heat.map(|m| (m, values)),
        thresholds,
    ))
}

/// Cells a figure of a map takes at most (a heat map of more is not readable anyway).
const PLOT_CELLS: usize = 4_000_000;

fn check_plot_size(target: &Option<Target>, cells: usize) -> Result<()> {
    if target.is_some() && cells > PLOT_CELLS {
        bail!("--plot: the map has {cells} cells, more than the {PLOT_CELLS} a figure takes; plot a coarser map");
    }
    Ok(())
}

/// Where the data goes: with --plot only where --output says (None without it).
fn data_output(target: &Option<Target>, output: &OutputArgs) -> Result<Option<Destination>> {
    match (target, &output.output) {
        (Some(_), None) => Ok(None),
        (_, path) => Ok(Some(Destination::open(path.as_deref())?)),
    }
}

pub fn run_map(a: MapArgs, control: &Control) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    let preset = build_preset(&a.model)?;
    let settings = method_settings(&a.method)?;
    let method = methods::build(&settings)?;
    let direction = match a.direction {
        RowDirection::Up => Direction::Up,
        RowDirection::Down => Direction::Down,
    };
    let spec = MapSpec {
        x: match &a.x {
            Some(text) => parse_axis(text, "--x")?,
            None => Axis::new("omega", preset.sweep.from, preset.sweep.to, preset.sweep.points)?,
        },
        y: parse_axis(&a.y, "--y")?,
        direction,
        initial: initial_state(&a.initial, &preset)?,
    };
    spec.validate(&preset.model)?;
    let measures = parse_measures(a.measure.as_deref())?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?.unwrap_or(Shard::WHOLE);
    if shard != Shard::WHOLE && a.format == Format::Json {
        bail!("--shard writes CSV, the format `merge` reads; `merge --format json` writes the joined map as JSON");
    }
    let rows = shard.rows(spec.rows())?;
    check_plot_size(&target, spec.x.points * spec.y.points)?;
    let header = Header::new(&spec, &settings, &measures, shard, &preset)?;
    if target.is_some() {
        figure_measures(&measures, a.plot_measure.as_deref())?;
    }
    if a.check {
        let (nx, ny) = (spec.x.points, spec.y.points);
        let text = format!("map {nx} x {ny} = {} cells; shard {shard}: rows {}\n", nx * ny, some_rows(&rows));
        return super::emit(&text, &a.output);
    }
    let mut out = data_output(&target, &a.output)?;
    let on_terminal = a.output.output.is_none() && out.is_some() && std::io::stdout().is_terminal();
    let bar = (!on_terminal).then(|| Progress::start(control, "map"));
    let mut cells = out.as_mut().map(|out| Cells::begin(a.format, &header, &measures, out)).transpose()?;
    let (mut kept, mut failure) = (String::new(), None);
    // Each row's cells go to a spool file as they are computed and from there to the output
    // in order: a row of any length takes the same memory.
    let begin = |index: usize| {
        Spool::new(index, spec.y.value(index))
            .map_err(|e| Error::Input(format!("map: no temporary file for a row can be made: {e}")))
    };
    let cell = |spool: &mut Spool, _: usize, c: map::MapCell| {
        let line = cell_text(spool.index, spool.y, &c, &measures);
        spool.push(&line).map_err(|e| Error::Input(format!("map: cannot write a row's temporary file: {e}")))
    };
    let reversed = direction == Direction::Down;
    let done =
        map::rows_streamed(&preset.model, method.as_ref(), &spec, &rows, control, &begin, &cell, &mut |_, _, spool| {
            let written = spool.drain(reversed, &mut |text| {
                if let (Some(out), Some(cells)) = (&mut out, &mut cells) {
                    cells.lines(text, &measures, out)?;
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
        let thresholds = thresholds(&preset.model, &spec, control)?;
        target.save(&figure(&header, &kept, a.plot_measure.as_deref(), thresholds.as_ref())?)?;
    }
    Ok(())
}

/// The rattle thresholds of the map's window (grazing and fold curves of the exact orbits) for
/// its figure; none, with a note on standard error, where the window or the model cannot take
/// them (an integer axis, a Fourier-series k(t)).
fn thresholds(
    model: &backlash::Model,
    spec: &MapSpec,
    control: &Control,
) -> Result<Option<backlash::continuation::Thresholds>> {
    use backlash::continuation::{thresholds, ContinuationSettings, ParameterRange};
    let axis = |a: &backlash::map::Axis| ParameterRange::new(a.key, a.from, a.to, model);
    let found = axis(&spec.x)
        .and_then(|x| Ok((x, axis(&spec.y)?)))
        .and_then(|(x, y)| thresholds(model, &x, &y, spec.initial, &ContinuationSettings::default(), control));
    match found {
        Ok(t) => {
            for why in &t.skipped {
                eprintln!("note: map figure: no {why}");
            }
            Ok(Some(t))
        }
        Err(Error::Cancelled) => Err(Error::Cancelled.into()),
        Err(e) => {
            eprintln!("note: map figure: no rattle thresholds drawn: {e}");
            Ok(None)
        }
    }
}

/// How the cells go out: as their CSV lines after the header, or as one JSON document made
/// from those lines (so both say the same).
enum Cells {
    Csv,
    Json(JsonCells),
}

impl Cells {
    fn begin(format: Format, header: &Header, measures: &[Measure], out: &mut Destination) -> Result<Cells> {
        if format == Format::Json {
            let mut fields = header.fields.clone();
            fields.push(("shard".into(), header.shard.to_string()));
            return Ok(Cells::Json(JsonCells::begin(&fields, &header.model.join("\n"), out)?));
        }
        out.write_all(format!("{}{}\n", header.text(), columns_of(measures)).as_bytes())?;
        Ok(Cells::Csv)
    }

    fn lines(&mut self, text: &str, measures: &[Measure], out: &mut Destination) -> Result<()> {
        match self {
            Cells::Csv => Ok(out.write_all(text.as_bytes())?),
            Cells::Json(json) => json.cells(text, measures, out),
        }
    }

    fn end(self, out: &mut Destination) -> Result<()> {
        if let Cells::Json(json) = self {
            json.end(out)?;
        }
        Ok(())
    }
}

/// One shard file as read by the first pass of `merge`.
struct Part {
    path: String,
    header: Header,
    /// Its rows, and how many of them are complete.
    rows: Vec<usize>,
    complete: usize,
}

fn open(path: &str) -> Result<impl Iterator<Item = std::io::Result<String>>> {
    let file = std::fs::File::open(path).with_context(|| format!("cannot read {path}"))?;
    Ok(std::io::BufReader::new(file).lines())
}

/// Reads a shard's header and checks every cell line: its rows, each whole, in order, each
/// cell at its place on the header's grid with every field what its column holds. The first
/// bad line is named with its number and what is wrong.
fn read_part(path: &str) -> Result<Part> {
    let mut lines = open(path)?;
    let (header, columns, column_line) = Header::read(&mut lines, path)?;
    let (x, y) = (header.axis("x")?, header.axis("y")?);
    let rows = header.shard.rows(y.points).map_err(|e| anyhow::anyhow!("{path}: {e}"))?;
    let measures = header.measures()?;
    let expected = columns_of(&measures);
    if columns != expected {
        bail!("{path}: line {column_line}: the column line `{columns}` is not `{expected}` of its measures (the file is damaged)");
    }
    let check = CellCheck::new(&x, &y, &measures);
    let mut cells = 0usize;
    for (n, line) in lines.enumerate() {
        let number = column_line + 1 + n;
        let line = line.with_context(|| format!("cannot read {path}"))?;
        let Some(&row) = rows.get(n / x.points) else {
            bail!(
                "{path}: line {number}: `{}` is one line more than the {} cells of shard {} ({} rows of {}): a line repeated?",
                check::shown(&line),
                rows.len() * x.points,
                header.shard,
                rows.len(),
                x.points
            );
        };
        if let Err(what) = check.check(&line, row, n % x.points) {
            bail!("{path}: line {number}: {what} (the file is damaged)");
        }
        cells += 1;
    }
    Ok(Part { path: path.to_string(), header, complete: cells / x.points, rows })
}

/// Rows in words: the first few and how many.
fn some_rows(rows: &[usize]) -> String {
    let shown: Vec<String> = rows.iter().take(8).map(|r| r.to_string()).collect();
    let more = if rows.len() > 8 { ", ..." } else { "" };
    let plural = if rows.len() == 1 { "" } else { "s" };
    format!("{}{more} ({} row{plural})", shown.join(", "), rows.len())
}

pub fn run_merge(a: MergeArgs) -> Result<()> {
    let target = super::figure_target(&a.plot, &a.output)?;
    let parts: Vec<Part> = a.shards.iter().map(|p| read_part(p)).collect::<Result<_>>()?;
    let first = &parts[0];
    if target.is_some() {
        figure_measures(&first.header.measures()?, a.plot_measure.as_deref())?;
    }
    let count = first.header.shard.count;
    for p in &parts[1..] {
        if let Some(what) = first.header.difference(&first.path, &p.header, &p.path) {
            bail!("{} and {} are shards of different maps: {what}", first.path, p.path);
        }
        if p.header.shard.count != count {
            bail!(
                "{} is shard {} and {} shard {}: the shard counts differ",
                first.path,
                first.header.shard,
                p.path,
                p.header.shard
            );
        }
    }
    let mut by_index: Vec<Option<&Part>> = vec![None; count];
    for p in &parts {
        let slot = &mut by_index[p.header.shard.index - 1];
        if let Some(other) = slot {
            bail!("shard {} is given twice: {} and {}", p.header.shard, other.path, p.path);
        }
        *slot = Some(p);
    }
    let mut missing = Vec::new();
    let mut why = Vec::new();
    let y = first.header.axis("y")?;
    for (i, slot) in by_index.iter().enumerate() {
        match slot {
            None => {
                let rows = Shard { index: i + 1, count }.rows(y.points)?;
                why.push(format!("shard {}/{count} is not given", i + 1));
                missing.extend(rows);
            }
            Some(p) if p.complete < p.rows.len() => {
                why.push(format!(
                    "{} (shard {}) ends after {} of its {} rows",
                    p.path,
                    p.header.shard,
                    p.complete,
                    p.rows.len()
                ));
                missing.extend(&p.rows[p.complete..]);
            }
            Some(_) => {}
        }
    }
    if !missing.is_empty() {
        missing.sort_unstable();
        bail!("rows missing: {}: {}", some_rows(&missing), why.join("; "));
    }
    let x = first.header.axis("x")?;
    check_plot_size(&target, x.points * y.points)?;
    let whole = Header { shard: Shard::WHOLE, ..first.header.clone() };
    let mut out = data_output(&target, &a.output)?;
    let mut readers = Vec::new();
    for p in by_index.iter().flatten() {
        let mut lines = open(&p.path)?;
        Header::read(&mut lines, &p.path)?;
        readers.push(lines);
    }
    let measures = whole.measures()?;
    let mut cells = out.as_mut().map(|out| Cells::begin(a.format, &whole, &measures, out)).transpose()?;
    let mut kept = String::new();
    // Rows go round the shards: row r is in shard r mod N.
    for r in 0..y.points {
        let mut text = String::new();
        for _ in 0..x.points {
            let line = readers[r % count].next().transpose()?.with_context(|| {
                format!("{} changed while merging", by_index[r % count].map_or("", |p| p.path.as_str()))
            })?;
            text.push_str(&line);
            text.push('\n');
        }
        if let (Some(out), Some(cells)) = (&mut out, &mut cells) {
            cells.lines(&text, &measures, out)?;
        }
        if target.is_some() {
            kept.push_str(&text);
        }
        if out.as_ref().is_some_and(Destination::closed) {
            break;
        }
    }
    if let (Some(mut out), Some(cells)) = (out, cells) {
        if !out.closed() {
            cells.end(&mut out)?;
        }
        out.commit()?;
    }
    if let Some(target) = target {
        target.save(&figure(&whole, &kept, a.plot_measure.as_deref(), None)?)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map_text::{measure_text, row_text};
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
                assert_eq!(measure_value(m, &measure_text(m, cell)), m.value(point), "{}", m.name());
            }
        }
        let failed = MapCell { x: 1.0, steady: Err("solver failed: no orbit, \"here\"".into()) };
        let text = row_text(&MapRow { index: 0, y: 0.5, cells: vec![failed] }, &[Measure::Amplitude]);
        assert_eq!(text, "0,1.0,0.5,,\"solver failed: no orbit, 'here'\"\n");
        assert_eq!(parse_axis("Fm:-0.01:0.01:5", "--y").unwrap(), Axis::new("mean_force", -0.01, 0.01, 5).unwrap());
        assert_eq!(parse_axis("Fm=-0.01:0.01:5", "--y").unwrap(), Axis::new("mean_force", -0.01, 0.01, 5).unwrap());
    }
}
