//! `merge`: the shards of a map joined into the very file one run would have written, after
//! every line of every shard is checked.

use super::check::{self, CellCheck};
use super::figure::{check_plot_size, figure, figure_columns};
use super::header::Header;
use super::{data_output, Cells};
use crate::cli::args::MergeArgs;
use crate::files::Destination;
use crate::map_text::columns as columns_of;
use anyhow::{bail, Context, Result};
use backlash::map::{Measure, Shard};
use std::io::BufRead;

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
    let measures = header.columns()?;
    let expected = columns_of(&measures);
    if columns != expected {
        bail!("{path}: line {column_line}: the column line `{columns}` is not `{expected}` of its measures (the file is damaged)");
    }
    let bases: Vec<Measure> = measures.iter().map(|c| c.measure).collect();
    let check = CellCheck::new(&x, &y, &bases);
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
pub fn some_rows(rows: &[usize]) -> String {
    let shown: Vec<String> = rows.iter().take(8).map(|r| r.to_string()).collect();
    let more = if rows.len() > 8 { ", ..." } else { "" };
    let plural = if rows.len() == 1 { "" } else { "s" };
    format!("{}{more} ({} row{plural})", shown.join(", "), rows.len())
}

pub fn run_merge(a: MergeArgs) -> Result<()> {
    let target = crate::cli::figure_target(&a.plot, &a.output)?;
    let parts: Vec<Part> = a.shards.iter().map(|p| read_part(p)).collect::<Result<_>>()?;
    let first = &parts[0];
    if target.is_some() {
        figure_columns(&first.header.columns()?, a.plot_measure.as_deref(), None)?;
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
    let measures = whole.columns()?;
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
        target.save(&figure(&whole, &kept, a.plot_measure.as_deref(), None, Vec::new())?)?;
    }
    Ok(())
}
