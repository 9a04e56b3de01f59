//! `sweep` on a gear pair. Without a figure its rows are written as they are computed and none
//! is held ([`Parts`]), so a sweep of a million points runs in the memory of one. With `--plot`
//! the response is held for the figure.

use super::args::{Format, SweepArgs};
use super::parts::Parts;
use super::progress::Progress;
use super::{build_method, build_preset, emit_and_plot, figure_target, initial_state, preset_range};
use crate::files::Destination;
use crate::plot;
use anyhow::Result;
use backlash::format::{DocumentKind, PROGRAM};
use backlash::response::{Bifurcation, SweepPoint, SWEEP_COLUMNS};
use backlash::sweep::{frequency_response, frequency_response_streamed};
use backlash::Control;

pub fn run(a: &SweepArgs, control: &Control) -> Result<()> {
    let target = figure_target(&a.plot, &a.output)?;
    let preset = build_preset(&a.model)?;
    let method = build_method(&a.method)?;
    let request = preset_range(preset.sweep, a.from, a.to, a.points, a.direction.into());
    let initial = initial_state(&a.initial, &preset)?;
    if let Some(target) = target {
        let bar = Progress::start(control, "sweep");
        let response = frequency_response(method.as_ref(), &preset.model, &request, initial, control, &|_| {})?;
        bar.finish();
        notes(control);
        let figure = plot::results::sweep(method.name(), &response);
        return emit_and_plot(|| whole_text(a.format, &response), &a.output, Some((target, figure)));
    }
    let text = Text(a.format);
    let out = Destination::open(a.output.output.as_deref())?;
    let bar = Progress::beside_rows(control, "sweep", a.output.output.as_deref());
    let parts = Parts::new(out, text.begin(), control);
    let rows = |part: usize, row: SweepPoint| parts.push(part, |first| text.row(&row, first));
    let done = frequency_response_streamed(method.as_ref(), &preset.model, &request, initial, control, &rows);
    if let Some(bar) = bar {
        bar.finish();
    }
    parts.finish(done, |bifurcations| text.end(bifurcations))?;
    notes(control);
    Ok(())
}

fn notes(control: &Control) {
    control.notes().iter().for_each(|n| eprintln!("note: {n}"));
}

/// The sweep's text in pieces: the start, each row, the end (a test holds the JSON to serde's
/// whole document).
#[derive(Clone, Copy)]
struct Text(Format);

impl Text {
    fn begin(self) -> String {
        match self.0 {
            Format::Json => format!(
                "{{\n  \"format\": {},\n  \"program\": {},\n  \"points\": [",
                serde_json::Value::from(DocumentKind::Sweep.tag()),
                serde_json::Value::from(PROGRAM)
            ),
            Format::Csv | Format::Table => DocumentKind::Sweep.csv_line() + &SWEEP_COLUMNS.join(",") + "\n",
        }
    }

    /// A row; `first` of the whole output.
    fn row(self, row: &SweepPoint, first: bool) -> String {
        match self.0 {
            Format::Json => {
                let text = serde_json::to_string_pretty(row).unwrap_or_default();
                let mut out = String::from(if first { "\n" } else { ",\n" });
                for (i, line) in text.lines().enumerate() {
                    if i > 0 {
                        out.push('\n');
                    }
                    out.push_str("    ");
                    out.push_str(line);
                }
                out
            }
            Format::Csv | Format::Table => row.csv_fields().join(",") + "\n",
        }
    }

    /// The end, after every row.
    fn end(self, bifurcations: &[Bifurcation]) -> String {
        match self.0 {
            Format::Json => {
                let list = serde_json::to_string_pretty(bifurcations).unwrap_or_default().replace('\n', "\n  ");
                format!("\n  ],\n  \"bifurcations\": {list}\n}}\n")
            }
            Format::Csv | Format::Table => {
                let mut out = String::new();
                if !bifurcations.is_empty() {
                    out.push_str("# bifurcations: kind,omega,amplitude\n");
                    for b in bifurcations {
                        let num = backlash::format::csv_number;
                        out.push_str(&format!("# {},{},{}\n", b.kind.as_str(), num(b.omega), num(b.amplitude)));
                    }
                }
                out
            }
        }
    }
}

/// The whole text of a response held whole, from the same pieces.
fn whole_text(format: Format, response: &backlash::response::FrequencyResponse) -> String {
    let text = Text(format);
    let mut out = text.begin();
    for (i, row) in response.points.iter().enumerate() {
        out.push_str(&text.row(row, i == 0));
    }
    out.push_str(&text.end(&response.bifurcations));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use backlash::methods::build_with;
    use backlash::response::{Directions, FrequencyResponse, SweepRequest};
    use backlash::Model;
    use std::sync::Mutex;

    /// The streamed rows are the rows a response held whole has, in its order, and the JSON
    /// in pieces is serde's whole document byte for byte: for a sweep both ways and for a
    /// method's own response with its bifurcations.
    #[test]
    fn the_streamed_text_is_the_whole_text() {
        let model = Model::default().with_half_backlash(0.1);
        let request = SweepRequest { from: 0.7, to: 1.0, points: 5, directions: Directions::Both };
        for name in ["exact", "hbm"] {
            let method = build_with(name, &[]).unwrap();
            let whole =
                frequency_response(method.as_ref(), &model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
            let parts: [Mutex<Vec<SweepPoint>>; 2] = Default::default();
            let bifurcations = frequency_response_streamed(
                method.as_ref(),
                &model,
                &request,
                [0.0, 0.0],
                &Control::new(),
                &|part, row| {
                    parts[part].lock().unwrap().push(row);
                    Ok(())
                },
            )
            .unwrap();
            let [first, second] = parts.map(|p| p.into_inner().unwrap());
            assert_eq!(first.len() + second.len(), whole.points.len(), "{name}");
            // The rows streamed are the rows held, in their order.
            let streamed = FrequencyResponse { points: first.into_iter().chain(second).collect(), bifurcations };
            assert_eq!(serde_json::to_value(&streamed).unwrap(), serde_json::to_value(&whole).unwrap(), "{name}");
            // JSON in pieces is serde's document.
            assert_eq!(
                whole_text(Format::Json, &whole),
                backlash::format::to_json(DocumentKind::Sweep, &whole),
                "{name}"
            );
            if name == "hbm" {
                assert!(!whole.bifurcations.is_empty(), "the check covers the bifurcations' lines");
            }
        }
    }
}
