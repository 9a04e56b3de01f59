//! Text forms of the library's results: CSV, JSON and aligned tables.

use super::args::Format;
use backlash::analysis::Attractor;
use backlash::compare::{Comparison, Difference, ResponseComparison};
use backlash::format::{to_json, DocumentKind, PROGRAM};
use backlash::response::SweepRequest;
use backlash::spectrum::Spectrum;
use backlash::{Model, SteadyState};
use serde_json::json;
use std::io::Write;

fn opt<T: ToString>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// A number in CSV: every table's one form ([`backlash::format::csv_number`]), its shortest
/// round trip, empty where it is not finite.
fn num(x: f64) -> String {
    backlash::format::csv_number(x)
}

/// A number in JSON: its shortest round-trip form, or null where it is not finite.
fn json_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

/// A table written row by row as it is computed: CSV lines, or one JSON object whose `key`
/// array gets one array per row (after the `fields` given first).
pub struct Rows {
    json: bool,
    /// CSV rows start with their 1-based number (the first column).
    numbered: bool,
    /// The values per row.
    pub width: usize,
    head: String,
    count: u64,
}

impl Rows {
    /// `columns` are the CSV header, with the row number first when `numbered`.
    pub fn new(
        kind: DocumentKind,
        format: Format,
        columns: &[&str],
        numbered: bool,
        fields: &[(&str, serde_json::Value)],
        key: &str,
    ) -> Rows {
        let json = format == Format::Json;
        let head = if json {
            let mut head = format!("{{\n  \"format\": {},\n  \"program\": {},\n", json!(kind.tag()), json!(PROGRAM));
            for (name, value) in fields {
                head.push_str(&format!("  {}: {},\n", json!(name), value));
            }
            let names: Vec<&str> = columns.iter().copied().filter(|c| !numbered || *c != columns[0]).collect();
            head.push_str(&format!("  \"columns\": {},\n  {}: [", json!(names), json!(key)));
            head
        } else {
            format!("{}{}\n", kind.csv_line(), columns.join(","))
        };
        Rows { json, numbered, width: columns.len() - usize::from(numbered), head, count: 0 }
    }

    pub fn begin(&self, out: &mut impl Write) -> std::io::Result<()> {
        out.write_all(self.head.as_bytes())
    }

    /// One row of `width` values.
    pub fn row(&mut self, out: &mut impl Write, values: &[f64]) -> std::io::Result<()> {
        self.count += 1;
        let mut line = String::with_capacity(24 * (values.len() + 1));
        if self.json {
            line.push_str(if self.count == 1 { "\n    [" } else { ",\n    [" });
            for (i, &x) in values.iter().enumerate() {
                if i > 0 {
                    line.push_str(", ");
                }
                line.push_str(&json_num(x));
            }
            line.push(']');
        } else {
            if self.numbered {
                line.push_str(&format!("{},", self.count));
            }
            for (i, &x) in values.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&num(x));
            }
            line.push('\n');
        }
        out.write_all(line.as_bytes())
    }

    pub fn end(&self, out: &mut impl Write) -> std::io::Result<()> {
        if self.json {
            out.write_all(if self.count == 0 { "]\n}\n" } else { "\n  ]\n}\n" }.as_bytes())?;
        }
        Ok(())
    }
}

/// A row as one quantity a line (`--format table` of a steady state), for reading.
pub fn one_per_line(head: &[String], row: &[String]) -> String {
    let width = head.iter().map(|h| h.len()).max().unwrap_or(0);
    let lines: Vec<String> =
        head.iter().zip(row).map(|(h, v)| format!("{h:<width$}  {}", if v.is_empty() { "n/a" } else { v })).collect();
    format!("{}\n", lines.join("\n"))
}

pub fn steady(state: &SteadyState, format: Format) -> String {
    match format {
        Format::Json => to_json(DocumentKind::Steady, state),
        Format::Csv | Format::Table => {
            let check = state.exact_check.as_ref();
            let mut head = vec![
                "method",
                "omega",
                "period",
                "max",
                "min",
                "mean",
                "amplitude",
                "rms",
                "stable",
                "stability",
                "lyapunov_exponent",
                "impacts_drive",
                "impacts_back",
                "clearance_fraction",
                "impact_velocity_max",
                "regime",
                "closure",
                "verdict",
                "distance",
                "u_amplitude",
                "u_max",
                "u_min",
            ]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
            let mut row = vec![
                state.method.clone(),
                num(state.omega),
                opt(state.period),
                num(state.max),
                num(state.min),
                num(state.mean),
                num(state.amplitude),
                num(state.rms),
                opt(state.stable),
                state.stability.map_or(String::new(), |s| s.as_str().into()),
                state.lyapunov_exponent.map_or(String::new(), num),
                num(state.rattle.impacts_drive),
                num(state.rattle.impacts_back),
                num(state.rattle.clearance_fraction),
                num(state.rattle.impact_velocity_max),
                state.rattle.regime.as_str().into(),
                check.and_then(|c| c.closure).map_or(String::new(), num),
                check.map_or(String::new(), |c| c.verdict.as_str().into()),
                check.and_then(|c| c.distance).map_or(String::new(), |d| num(d.largest())),
                opt(state.rattle.u_amplitude),
                opt(state.rattle.u_max),
                opt(state.rattle.u_min),
            ];
            for line in &state.harmonics {
                head.push(format!("h{}", line.order));
                row.push(num(line.amplitude));
            }
            head.push("h_half".into());
            row.push(num(state.subharmonic_half.amplitude));
            if format == Format::Table {
                return one_per_line(&head, &row);
            }
            format!("{}{}\n{}\n", DocumentKind::Steady.csv_line(), head.join(","), row.join(","))
        }
    }
}

pub fn spectrum(method: &str, omega: f64, s: &Spectrum, limit: f64, format: Format) -> String {
    let rows = s.rows_up_to(omega, limit);
    match format {
        Format::Json => to_json(
            DocumentKind::Spectrum,
            &json!({
                "method": method,
                "omega": omega,
                "columns": ["frequency", "order", "amplitude", "phase"],
                "rows": rows,
            }),
        ),
        _ => {
            let mut out = format!("{}frequency,order,amplitude,phase\n", DocumentKind::Spectrum.csv_line());
            for [f, order, amplitude, phase] in rows {
                out.push_str(&format!("{},{},{},{}\n", num(f), num(order), num(amplitude), num(phase)));
            }
            out
        }
    }
}

/// `x` right-aligned in `width` columns with `decimals` decimals, in exponent form where that
/// would be wider than the column or show a number that is not zero as zero; `n/a` for none.
pub(crate) fn fixed(x: Option<f64>, width: usize, decimals: usize) -> String {
    let Some(x) = x else { return format!("{:>width$}", "n/a") };
    let text = format!("{x:.decimals$}");
    let hidden = x != 0.0 && text.trim_start_matches('-').trim_matches(|c| c == '0' || c == '.').is_empty();
    if x.is_finite() && (text.len() > width || hidden) {
        return exponent(Some(x), width, decimals);
    }
    format!("{text:>width$}")
}

/// `x` right-aligned in `width` columns in exponent form, with up to `precision` decimals
/// (fewer where the exponent needs the room); `n/a` for none.
pub(crate) fn exponent(x: Option<f64>, width: usize, precision: usize) -> String {
    let Some(x) = x else { return format!("{:>width$}", "n/a") };
    let text = (0..=precision).rev().map(|p| format!("{x:.p$e}")).find(|t| t.len() <= width);
    format!("{:>width$}", text.unwrap_or_else(|| format!("{x:.0e}")))
}

pub fn comparison(model: &Model, rows: &[Comparison], format: Format) -> String {
    match format {
        Format::Json => to_json(DocumentKind::Compare, &json!({ "omega": model.omega, "methods": rows })),
        Format::Csv => {
            let mut out = DocumentKind::Compare.csv_line()
                + "method,omega,period,amplitude,max,min,mean,h1,h2,h3,stable,d_amplitude,d_h1,verdict,closure,distance,seconds,error\n";
            for c in rows {
                match &c.steady {
                    Ok(s) => {
                        let h = |k: usize| s.harmonics.get(k).map_or(String::new(), |l| num(l.amplitude));
                        let (da, dh) =
                            c.difference.map_or((String::new(), String::new()), |d| (num(d.amplitude), num(d.h1)));
                        let check = s.exact_check.as_ref();
                        out.push_str(&format!(
                            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},\n",
                            c.method,
                            num(model.omega),
                            opt(s.period),
                            num(s.amplitude),
                            num(s.max),
                            num(s.min),
                            num(s.mean),
                            h(0),
                            h(1),
                            h(2),
                            opt(s.stable),
                            da,
                            dh,
                            check.map_or("", |c| c.verdict.as_str()),
                            check.and_then(|c| c.closure).map_or(String::new(), num),
                            check.and_then(|c| c.distance).map_or(String::new(), |d| num(d.largest())),
                            num(c.seconds)
                        ));
                    }
                    Err(e) => out.push_str(&format!(
                        "{},{},,,,,,,,,,,,,,,{},\"{}\"\n",
                        c.method,
                        num(model.omega),
                        num(c.seconds),
                        e.replace('"', "'")
                    )),
                }
            }
            out
        }
        Format::Table => {
            let mut out = format!("w = {}  (difference = method - exact)\n", num(model.omega));
            out.push_str(&format!(
                "{:<13} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>10} {:>10} {:>9}\n",
                "method", "amplitude", "max", "min", "h1", "h2", "h3", "d ampl.", "d h1", "ms"
            ));
            for c in rows {
                match &c.steady {
                    Ok(s) => {
                        let h = |k: usize| exponent(s.harmonics.get(k).map(|l| l.amplitude), 11, 3);
                        let d = |f: fn(&Difference) -> f64| exponent(c.difference.as_ref().map(f), 10, 2);
                        out.push_str(&format!(
                            "{:<13} {} {} {} {} {} {} {} {} {}\n",
                            c.method,
                            fixed(Some(s.amplitude), 11, 6),
                            fixed(Some(s.max), 11, 6),
                            fixed(Some(s.min), 11, 6),
                            h(0),
                            h(1),
                            h(2),
                            d(|d| d.amplitude),
                            d(|d| d.h1),
                            fixed(Some(c.seconds * 1e3), 9, 2)
                        ));
                    }
                    Err(e) => out.push_str(&format!("{:<13} error: {e}\n", c.method)),
                }
            }
            for c in rows {
                if let Ok(s) = &c.steady {
                    if let Some(note) = s.details.get("note").and_then(|n| n.as_str()) {
                        out.push_str(&format!("note ({}): {note}\n", c.method));
                    }
                }
            }
            out
        }
    }
}

/// Every method's frequency response over a range against the exact one: missed, extra and
/// non-orbits per method (JSON also carries each response).
pub fn response_comparison(request: &SweepRequest, rows: &[ResponseComparison], format: Format) -> String {
    let agreement = |c: &ResponseComparison| c.agreement;
    match format {
        Format::Json => to_json(
            DocumentKind::CompareResponses,
            &json!({
                "from": request.from,
                "to": request.to,
                "points": request.points,
                "methods": rows,
            }),
        ),
        Format::Csv => {
            let mut out = DocumentKind::CompareResponses.csv_line()
                + ("method,missed,extra,non_orbits,verified,rows,seconds,error,distance_median,distance_worst\n");
            for c in rows {
                let a = agreement(c);
                let count = c.response.as_ref().map_or(String::new(), |r| r.points.len().to_string());
                out.push_str(&format!(
                    "{},{},{},{},{},{count},{},{},{},{}\n",
                    c.method,
                    a.map_or(String::new(), |a| num(a.missed)),
                    a.and_then(|a| a.extra).map_or(String::new(), num),
                    a.map_or(String::new(), |a| a.non_orbits.to_string()),
                    a.map_or(String::new(), |a| a.verified.to_string()),
                    num(c.seconds),
                    c.response.as_ref().err().map_or(String::new(), |e| format!("\"{}\"", e.replace('"', "'"))),
                    a.and_then(|a| a.distance_median).map_or(String::new(), num),
                    a.and_then(|a| a.distance_worst).map_or(String::new(), num),
                ));
            }
            out
        }
        Format::Table => {
            let mut out = format!(
                "w = {} to {}, {} points  (missed: largest |dA| from an exact point to the method's nearest verified \
                 one; extra: from a verified point to the nearest exact orbit; non-orbits: points no exact orbit is near; \
                 median and worst: the verified points' distances from their exact orbits, relative to the orbit's \
                 amplitude)\n",
                num(request.from),
                num(request.to),
                request.points
            );
            out.push_str(&format!(
                "{:<13} {:>11} {:>11} {:>10} {:>9} {:>7} {:>9} {:>9} {:>9}\n",
                "method", "missed", "extra", "non-orbits", "verified", "rows", "median", "worst", "ms"
            ));
            for c in rows {
                match (&c.response, agreement(c)) {
                    (Ok(r), Some(a)) => out.push_str(&format!(
                        "{:<13} {} {} {:>10} {:>9} {:>7} {} {} {}\n",
                        c.method,
                        exponent(Some(a.missed), 11, 3),
                        exponent(a.extra, 11, 3),
                        a.non_orbits,
                        a.verified,
                        r.points.len(),
                        exponent(a.distance_median, 9, 2),
                        exponent(a.distance_worst, 9, 2),
                        fixed(Some(c.seconds * 1e3), 9, 1)
                    )),
                    (Ok(r), None) => out.push_str(&format!(
                        "{:<13} no exact response to hold it against ({} rows)\n",
                        c.method,
                        r.points.len()
                    )),
                    (Err(e), _) => out.push_str(&format!("{:<13} error: {e}\n", c.method)),
                }
            }
            out
        }
    }
}

pub fn attractors(found: &[Attractor], format: Format) -> String {
    match format {
        Format::Json => to_json(DocumentKind::Attractors, &json!({ "attractors": found })),
        Format::Csv | Format::Table => {
            let mut out = DocumentKind::Attractors.csv_line()
                + "share,period,amplitude,max,min,mean,stability,regime,verdict,d0,v0\n";
            for a in found {
                let s = &a.steady;
                out.push_str(&format!(
                    "{},{},{},{},{},{},{},{},{},{},{}\n",
                    num(a.share),
                    opt(s.period),
                    num(s.amplitude),
                    num(s.max),
                    num(s.min),
                    num(s.mean),
                    s.stability.map_or("", |s| s.as_str()),
                    s.rattle.regime.as_str(),
                    s.exact_check.as_ref().map_or("", |c| c.verdict.as_str()),
                    num(a.start[0]),
                    num(a.start[1])
                ));
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use backlash::{methods, Control, Start};

    #[test]
    fn numbers_keep_their_column_width() {
        assert_eq!(fixed(Some(0.0765), 11, 6), "   0.076500");
        assert_eq!(fixed(Some(1e300), 11, 6), "1.00000e300");
        assert_eq!(fixed(Some(-2.5e-300), 11, 6), "-2.500e-300");
        assert_eq!(fixed(Some(0.0), 11, 6), "   0.000000");
        assert_eq!(fixed(None, 11, 6), "        n/a");
        assert_eq!(exponent(Some(1e-300), 10, 2), " 1.00e-300");
        assert_eq!(exponent(Some(-1e-300), 10, 2), "-1.00e-300");
        assert_eq!(exponent(Some(-1.5e-300), 9, 2), "-1.5e-300");
        assert_eq!(exponent(None, 10, 2), "       n/a");
    }

    #[test]
    fn the_compare_table_says_n_a_and_fits_huge_numbers() {
        let model = Model::default();
        let method = methods::build_with("exact", &[]).unwrap();
        let mut steady = method.steady(&model, &Start::default(), &Control::new()).unwrap();
        (steady.amplitude, steady.max, steady.min) = (1e300, 3e-300, -7.5e250);
        let row = |method: &str, steady| Comparison {
            method: method.into(),
            title: String::new(),
            steady,
            difference: None,
            seconds: 1e-3,
        };
        let rows = [row("exact", Err("solver failed: no orbit".into())), row("perturbation", Ok(steady))];
        let table = comparison(&model, &rows, Format::Table);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[2], "exact         error: solver failed: no orbit");
        let row = lines[3];
        assert_eq!(row.len(), lines[1].len(), "\n{}\n{row}", lines[1]);
        assert!(row.contains("1.00000e300") && row.contains("3.0000e-300") && row.contains("-7.5000e250"), "{row}");
        assert_eq!(row.matches(" n/a").count(), 2, "{row}");
        assert!(!table.contains("NaN"), "{table}");
    }
}
