//! A table the library writes as CSV (a sweep's points, a branch's rows), as numpy columns: the
//! CSV's own column names and values (numbers in their shortest round-trip form read back to
//! the same bits), so `result["amplitude"]` needs no JSON read. A column's kind comes from its
//! name, never from the values a run happens to give, so a script's dtype does not change with
//! the data.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Columns of whole numbers every row has: int64.
const WHOLE: [&str; 3] = ["row", "curve", "branch"];
/// Columns of `true`, `false` or nothing: objects True, False or None.
const FLAGS: [&str; 3] = ["stable", "converged", "transient"];
/// Columns of words: objects, None where empty.
const WORDS: [&str; 8] = ["direction", "stability", "regime", "verdict", "error", "event", "kind", "method"];

/// The first table of `csv` (comment lines skipped): its column names, and each column by its
/// name's kind ([`WHOLE`], [`FLAGS`], [`WORDS`], a clearance's `uJ_regime`), every other as
/// float64 (NaN where empty).
pub fn columns<'py>(py: Python<'py>, csv: &str) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let names: Vec<String> = lines.next().map_or(Vec::new(), |h| h.split(',').map(str::to_string).collect());
    let rows: Vec<Vec<&str>> =
        lines.map(|l| l.split(',').collect()).filter(|r: &Vec<&str>| r.len() == names.len()).collect();
    let out = PyDict::new(py);
    for (i, name) in names.iter().enumerate() {
        let cells: Vec<&str> = rows.iter().map(|r| r[i]).collect();
        let words = || -> Vec<Option<&str>> { cells.iter().map(|c| (!c.is_empty()).then_some(*c)).collect() };
        let bad = |c: &str| pyo3::exceptions::PyValueError::new_err(format!("column `{name}`: `{c}` is not its kind"));
        if WHOLE.contains(&name.as_str()) {
            let values: Vec<i64> = cells.iter().map(|c| c.parse().map_err(|_| bad(c))).collect::<PyResult<_>>()?;
            out.set_item(name, PyArray1::from_vec(py, values))?;
        } else if FLAGS.contains(&name.as_str()) {
            let flags: Vec<Option<bool>> = cells
                .iter()
                .map(|c| match *c {
                    "true" => Ok(Some(true)),
                    "false" => Ok(Some(false)),
                    "" => Ok(None),
                    other => Err(bad(other)),
                })
                .collect::<PyResult<_>>()?;
            out.set_item(name, PyList::new(py, flags)?)?;
        } else if WORDS.contains(&name.as_str()) || name.ends_with("_regime") {
            out.set_item(name, PyList::new(py, words())?)?;
        } else {
            let numbers: Option<Vec<f64>> =
                cells.iter().map(|c| if c.is_empty() { Some(f64::NAN) } else { c.parse().ok() }).collect();
            match numbers {
                Some(values) => out.set_item(name, PyArray1::from_vec(py, values))?,
                // A column of words this file does not name (a new one): as words.
                None => out.set_item(name, PyList::new(py, words())?)?,
            }
        }
    }
    Ok((names, out))
}
