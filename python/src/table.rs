//! A table the library writes as CSV (a sweep's points, a branch's rows), as numpy columns: the
//! CSV's own column names and values (numbers in their shortest round-trip form read back to
//! the same bits), so `result["amplitude"]` needs no JSON read.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The first table of `csv` (comment lines skipped): its column names, and each column as a
/// float64 array (NaN where empty) where every value is a number, a bool array where every
/// value is `true` or `false`, else a list of strings (None where empty).
pub fn columns<'py>(py: Python<'py>, csv: &str) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let names: Vec<String> = lines.next().map_or(Vec::new(), |h| h.split(',').map(str::to_string).collect());
    let rows: Vec<Vec<&str>> =
        lines.map(|l| l.split(',').collect()).filter(|r: &Vec<&str>| r.len() == names.len()).collect();
    let out = PyDict::new(py);
    for (i, name) in names.iter().enumerate() {
        let cells: Vec<&str> = rows.iter().map(|r| r[i]).collect();
        let numbers: Option<Vec<f64>> =
            cells.iter().map(|c| if c.is_empty() { Some(f64::NAN) } else { c.parse().ok() }).collect();
        if let Some(values) = numbers {
            out.set_item(name, PyArray1::from_vec(py, values))?;
            continue;
        }
        let flags: Option<Vec<bool>> = cells
            .iter()
            .map(|c| match *c {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            })
            .collect();
        if let Some(values) = flags {
            out.set_item(name, PyArray1::from_vec(py, values))?;
            continue;
        }
        let words: Vec<Option<&str>> = cells.iter().map(|c| (!c.is_empty()).then_some(*c)).collect();
        out.set_item(name, PyList::new(py, words)?)?;
    }
    Ok((names, out))
}
