//! A map's cells as text: CSV lines whose numbers are in their shortest round-trip form,
//! read back for figures, and the same cells as JSON. The map file's cells, shared by the
//! command line (`map`, `merge`) and the view's export.

use backlash::map::{MapCell, MapRow, Measure};

/// A CSV field: the text, quoted where it holds a comma or a quote.
pub fn quoted(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "'").replace('\n', " "))
    } else {
        text.to_string()
    }
}

pub fn measure_text(m: Measure, cell: &MapCell) -> String {
    let Ok(p) = &cell.steady else { return String::new() };
    match m {
        Measure::Period => p.period.map_or(String::new(), |x| x.to_string()),
        Measure::Stable => p.stable.map_or(String::new(), |x| x.to_string()),
        Measure::Stability => p.stability.map_or(String::new(), |s| s.as_str().to_string()),
        Measure::Regime => p.rattle.regime.as_str().to_string(),
        // Not a number (an unbounded cell's measures): empty, as a measure it does not have.
        _ => m.value(p).map_or(String::new(), backlash::format::csv_number),
    }
}

/// The text of a measure back as the number [`Measure::value`] gives.
pub fn measure_value(m: Measure, text: &str) -> Option<f64> {
    match (m, text) {
        (_, "") => None,
        (Measure::Stable, t) => Some(f64::from(u8::from(t == "true"))),
        (Measure::Stability, t) => ["stable", "neutral", "unstable"].iter().position(|w| *w == t).map(|i| i as f64),
        (Measure::Regime, t) => {
            ["no_impact", "single_sided", "double_sided", "unbounded"].iter().position(|w| *w == t).map(|i| i as f64)
        }
        (_, t) => t.parse().ok(),
    }
}

pub fn columns(measures: &[Measure]) -> String {
    let names: Vec<&str> = measures.iter().map(|m| m.name()).collect();
    format!("row,x,y,{},error", names.join(","))
}

/// A row's lines.
pub fn row_text(row: &MapRow, measures: &[Measure]) -> String {
    row.cells.iter().map(|cell| cell_text(row.index, row.y, cell, measures)).collect()
}

/// The line of one cell of row `index` (at y), with its newline.
pub fn cell_text(index: usize, y: f64, cell: &MapCell, measures: &[Measure]) -> String {
    let mut out = format!("{index},{:?},{y:?}", cell.x);
    for &m in measures {
        out.push(',');
        out.push_str(&measure_text(m, cell));
    }
    out.push(',');
    if let Err(e) = &cell.steady {
        out.push_str(&quoted(e));
    }
    out.push('\n');
    out
}

/// The text of a CSV field back: unquoted, as written by [`quoted`].
fn unquoted(text: &str) -> &str {
    text.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(text)
}

/// A measure's CSV text as JSON: numbers as numbers, `stable` as a boolean, words as
/// strings, and null where the cell has no value.
fn measure_json(m: Measure, text: &str) -> serde_json::Value {
    use serde_json::Value;
    match (m, text) {
        (_, "") => Value::Null,
        (Measure::Stable, t) => Value::Bool(t == "true"),
        (Measure::Stability | Measure::Regime, t) => Value::String(t.to_string()),
        (Measure::Period, t) => t.parse::<u64>().map_or(Value::Null, Value::from),
        (_, t) => t.parse::<f64>().ok().and_then(serde_json::Number::from_f64).map_or(Value::Null, Value::Number),
    }
}

/// One CSV cell line (`row,x,y,<measures>,error`) as a JSON object with its keys in the
/// columns' order; None where the line is not a cell of these measures.
pub fn cell_json(line: &str, measures: &[Measure]) -> Option<String> {
    use serde_json::Value;
    let fields: Vec<&str> = line.splitn(measures.len() + 4, ',').collect();
    let [row, x, y, ..] = fields[..] else { return None };
    let mut entries = vec![
        ("row", Value::from(row.parse::<u64>().ok()?)),
        ("x", Value::from(x.parse::<f64>().ok()?)),
        ("y", Value::from(y.parse::<f64>().ok()?)),
    ];
    for (i, &m) in measures.iter().enumerate() {
        entries.push((m.name(), measure_json(m, fields.get(3 + i)?)));
    }
    let error = unquoted(fields.get(3 + measures.len())?);
    entries.push(("error", if error.is_empty() { Value::Null } else { error.into() }));
    let body: Vec<String> = entries.iter().map(|(k, v)| format!("{}: {v}", Value::from(*k))).collect();
    Some(format!("{{{}}}", body.join(", ")))
}

/// Writes a map as one JSON document, cell by cell as they come (memory stays flat): the
/// header's fields, the model, then `cells`.
pub struct JsonCells {
    count: u64,
}

impl JsonCells {
    /// The document's opening: `fields` as strings, `model` as its TOML read into JSON.
    /// The document's format and the program that computed the cells (the `program` field)
    /// come first.
    pub fn begin(fields: &[(String, String)], model: &str, out: &mut impl std::io::Write) -> anyhow::Result<JsonCells> {
        let mut head = serde_json::Map::new();
        let mut program = String::new();
        for (k, v) in fields {
            if k == "program" {
                program = v.clone();
            } else {
                head.insert(k.clone(), v.clone().into());
            }
        }
        let model: toml::Value = toml::from_str(model)?;
        let mut text = String::from("{\n");
        text.push_str(&format!("  \"format\": {},\n", serde_json::Value::from(backlash::format::Kind::Map.tag())));
        text.push_str(&format!("  \"program\": {},\n", serde_json::Value::from(program)));
        text.push_str(&format!("  \"map\": {},\n", serde_json::Value::Object(head)));
        text.push_str(&format!("  \"model\": {},\n", serde_json::to_string(&model)?));
        text.push_str("  \"cells\": [");
        out.write_all(text.as_bytes())?;
        Ok(JsonCells { count: 0 })
    }

    /// The cells of CSV `lines`.
    pub fn cells(&mut self, lines: &str, measures: &[Measure], out: &mut impl std::io::Write) -> anyhow::Result<()> {
        let mut text = String::new();
        for line in lines.lines() {
            let cell = cell_json(line, measures)
                .ok_or_else(|| anyhow::anyhow!("the cell line `{line}` does not hold the map's measures"))?;
            text.push_str(if self.count == 0 { "\n    " } else { ",\n    " });
            text.push_str(&cell);
            self.count += 1;
        }
        Ok(out.write_all(text.as_bytes())?)
    }

    pub fn end(self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        out.write_all(if self.count == 0 { b"]\n}\n" } else { b"\n  ]\n}\n" })
    }
}

/// A map's cells as the CSV `map` writes (the column line, then one line per cell), for the
/// view's export.
pub fn cells_csv(rows: &[MapRow], measures: &[Measure]) -> String {
    let mut out = format!("{}\n", columns(measures));
    for row in rows {
        out.push_str(&row_text(row, measures));
    }
    out
}
