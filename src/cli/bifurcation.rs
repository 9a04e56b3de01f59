//! `bifurcation` on a gear pair. Without a figure its columns are written as they are
//! computed and none is held ([`Parts`]); with `--plot` the diagram is held for the figure.

use super::args::{BifurcationArgs, Format};
use super::parts::Parts;
use super::progress::Progress;
use super::{build_preset, figure_target, initial_state, preset_range, BIFURCATION_ROWS};
use crate::files::Destination;
use crate::plot;
use anyhow::{bail, Result};
use backlash::analysis::{self, BifurcationColumn};
use backlash::format::{DocumentKind, PROGRAM};
use backlash::Control;

pub fn run(a: &BifurcationArgs, control: &Control) -> Result<()> {
    let target = figure_target(&a.plot, &a.output)?;
    let preset = build_preset(&a.model)?;
    let request = preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
    request.validate()?;
    if a.periods == 0 {
        bail!("--periods 0: at least 1 Poincare sample per frequency is needed");
    }
    let directions = request.directions.list().len();
    let rows = request.points.saturating_mul(a.periods).saturating_mul(directions);
    if rows > BIFURCATION_ROWS {
        bail!(
            "bifurcation: {} points x {} periods x {directions} directions = {rows} rows is more than the \
             10^7 allowed; lower --points or --periods",
            request.points,
            a.periods
        );
    }
    let initial = initial_state(&a.initial, &preset)?;
    if let Some(target) = target {
        let bar = Progress::start(control, "bifurcation");
        let columns = analysis::bifurcation_diagram(&preset.model, &request, initial, a.transient, a.periods, control)?;
        bar.finish();
        if a.output.output.is_some() {
            super::emit(&whole_text(a.format, &columns), &a.output)?;
        }
        return target.save(&plot::results::bifurcation(&columns));
    }
    let text = Text(a.format);
    let out = Destination::open(a.output.output.as_deref())?;
    let bar = Progress::beside_rows(control, "bifurcation", a.output.output.as_deref());
    let parts = Parts::new(out, text.begin(), control);
    let sink = |part: usize, column: BifurcationColumn| parts.push(part, |first| text.column(&column, first));
    let done = analysis::bifurcation_columns(&preset.model, &request, initial, a.transient, a.periods, control, &sink);
    if let Some(bar) = bar {
        bar.finish();
    }
    parts.finish(done, |_| text.end())
}

/// The diagram's text in pieces: the start, each column's rows, the end (one CSV row per
/// Poincare sample, or the same table as JSON).
#[derive(Clone, Copy)]
struct Text(Format);

impl Text {
    fn begin(self) -> String {
        match self.0 {
            Format::Json => format!(
                "{{\n  \"format\": {},\n  \"program\": {},\n  \"columns\": [\n    \"omega\",\n    \"direction\",\n    \"d\",\n    \"v\"\n  ],\n  \"rows\": [",
                serde_json::Value::from(DocumentKind::Bifurcation.tag()),
                serde_json::Value::from(PROGRAM)
            ),
            Format::Csv | Format::Table => DocumentKind::Bifurcation.csv_line() + "omega,direction,d,v\n",
        }
    }

    /// A column's rows, one per Poincare sample; `first` of the whole output.
    fn column(self, column: &BifurcationColumn, first: bool) -> String {
        let mut out = String::new();
        let direction = column.direction.as_str();
        match self.0 {
            Format::Json => {
                let omega = serde_json::Value::from(column.omega).to_string();
                for (i, p) in column.points.iter().enumerate() {
                    out.push_str(if first && i == 0 { "\n" } else { ",\n" });
                    let (d, v) = (serde_json::Value::from(p[0]), serde_json::Value::from(p[1]));
                    out.push_str(&format!(
                        "    [\n      {omega},\n      \"{direction}\",\n      {d},\n      {v}\n    ]"
                    ));
                }
            }
            Format::Csv | Format::Table => {
                let num = backlash::format::csv_number;
                let omega = num(column.omega);
                for p in &column.points {
                    out.push_str(&format!("{omega},{direction},{},{}\n", num(p[0]), num(p[1])));
                }
            }
        }
        out
    }

    fn end(self) -> String {
        match self.0 {
            Format::Json => "\n  ]\n}\n".to_string(),
            Format::Csv | Format::Table => String::new(),
        }
    }
}

/// The whole text of a diagram held whole, from the same pieces.
fn whole_text(format: Format, columns: &[BifurcationColumn]) -> String {
    let text = Text(format);
    let mut out = text.begin();
    for (i, column) in columns.iter().enumerate() {
        out.push_str(&text.column(column, i == 0));
    }
    out.push_str(&text.end());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use backlash::response::{Directions, SweepRequest};
    use backlash::Model;
    use std::sync::Mutex;

    /// The columns streamed are the diagram's, in its order once their parts are joined, and
    /// the text in pieces is the whole text, byte for byte: CSV row by row, JSON as serde writes
    /// the document.
    #[test]
    fn the_streamed_text_is_the_whole_text() {
        let model = Model::default().with_half_backlash(0.1);
        let request = SweepRequest { from: 0.7, to: 1.0, points: 9, directions: Directions::Both };
        let whole = analysis::bifurcation_diagram(&model, &request, [0.0, 0.0], 20, 3, &Control::new()).unwrap();
        let parts: Mutex<Vec<(usize, usize, BifurcationColumn)>> = Mutex::default();
        let count = std::sync::atomic::AtomicUsize::new(0);
        analysis::bifurcation_columns(&model, &request, [0.0, 0.0], 20, 3, &Control::new(), &|part, column| {
            let n = count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            parts.lock().unwrap().push((part, n, column));
            Ok(())
        })
        .unwrap();
        let mut parts = parts.into_inner().unwrap();
        assert!(parts.iter().any(|p| p.0 > 1), "more than two parts");
        parts.sort_by_key(|p| (p.0, p.1));
        let streamed: Vec<BifurcationColumn> = parts.into_iter().map(|p| p.2).collect();
        assert_eq!(serde_json::to_value(&streamed).unwrap(), serde_json::to_value(&whole).unwrap());
        // The reference texts, written whole: CSV row by row, JSON by serde.
        let num = backlash::format::csv_number;
        let mut csv = format!("{}omega,direction,d,v\n", DocumentKind::Bifurcation.csv_line());
        for c in &whole {
            for p in &c.points {
                csv.push_str(&format!("{},{},{},{}\n", num(c.omega), c.direction.as_str(), num(p[0]), num(p[1])));
            }
        }
        let rows: Vec<serde_json::Value> = whole
            .iter()
            .flat_map(|c| c.points.iter().map(move |p| serde_json::json!([c.omega, c.direction.as_str(), p[0], p[1]])))
            .collect();
        let body = serde_json::json!({ "columns": ["omega", "direction", "d", "v"], "rows": rows });
        let json = backlash::format::to_json(DocumentKind::Bifurcation, &body);
        for (format, reference) in [(Format::Csv, csv), (Format::Json, json)] {
            assert_eq!(whole_text(format, &whole), reference, "{format:?}");
        }
    }
}
