//! A map's cells as text: CSV lines whose numbers are in their shortest round-trip form,
//! read back for figures, and the same cells as JSON. The map file's cells, shared by the
//! command line (`map`, `merge`) and the view's export.

use backlash::format::DocumentKind;
use backlash::map::{Column, MapCell, MapPoint, MapRow, Measure};

/// A CSV field: the text, quoted where it holds a comma or a quote.
pub fn quoted(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "'").replace('\n', " "))
    } else {
        text.to_string()
    }
}

/// A cell's text in `column`: empty where it has no value (a failed cell, an unbounded
/// cell's numbers, a period not found).
pub fn measure_text<P: MapPoint>(column: Column, cell: &MapCell<P>) -> String {
    let Ok(p) = &cell.steady else { return String::new() };
    p.reading(column).map_or(String::new(), |r| r.text())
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

pub fn columns(measures: &[Column]) -> String {
    let names: Vec<String> = measures.iter().map(Column::name).collect();
    format!("row,x,y,{},error", names.join(","))
}

/// A row's lines.
pub fn row_text<P: MapPoint>(row: &MapRow<P>, measures: &[Column]) -> String {
    row.cells.iter().map(|cell| cell_text(row.index, row.y, cell, measures)).collect()
}

/// The line of one cell of row `index` (at y), with its newline.
pub fn cell_text<P: MapPoint>(index: usize, y: f64, cell: &MapCell<P>, measures: &[Column]) -> String {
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
pub fn cell_json(line: &str, measures: &[Column]) -> Option<String> {
    use serde_json::Value;
    let fields: Vec<&str> = line.splitn(measures.len() + 4, ',').collect();
    let [row, x, y, ..] = fields[..] else { return None };
    let mut entries = vec![
        ("row".to_string(), Value::from(row.parse::<u64>().ok()?)),
        ("x".to_string(), Value::from(x.parse::<f64>().ok()?)),
        ("y".to_string(), Value::from(y.parse::<f64>().ok()?)),
    ];
    for (i, &c) in measures.iter().enumerate() {
        entries.push((c.name(), measure_json(c.measure, fields.get(3 + i)?)));
    }
    let error = unquoted(fields.get(3 + measures.len())?);
    entries.push(("error".to_string(), if error.is_empty() { Value::Null } else { error.into() }));
    let body: Vec<String> = entries.iter().map(|(k, v)| format!("{}: {v}", Value::from(k.as_str()))).collect();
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
    pub fn begin(
        kind: DocumentKind,
        fields: &[(String, String)],
        model: &str,
        out: &mut impl std::io::Write,
    ) -> anyhow::Result<JsonCells> {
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
        text.push_str(&format!("  \"format\": {},\n", serde_json::Value::from(kind.tag())));
        text.push_str(&format!("  \"program\": {},\n", serde_json::Value::from(program)));
        text.push_str(&format!("  \"map\": {},\n", serde_json::Value::Object(head)));
        text.push_str(&format!("  \"model\": {},\n", serde_json::to_string(&model)?));
        text.push_str("  \"cells\": [");
        out.write_all(text.as_bytes())?;
        Ok(JsonCells { count: 0 })
    }

    /// The cells of CSV `lines`.
    pub fn cells(&mut self, lines: &str, measures: &[Column], out: &mut impl std::io::Write) -> anyhow::Result<()> {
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
pub fn cells_csv<P: MapPoint>(rows: &[MapRow<P>], measures: &[Column]) -> String {
    let mut out = format!("{}\n", columns(measures));
    for row in rows {
        out.push_str(&row_text(row, measures));
    }
    out
}
