//! The analyses of the steady motion from Python: Poincare sections, bifurcation diagrams, the
//! coexisting attractors and parameter maps, each the library's call the command line makes.

use crate::model::{initial, method, model_at, request, Document, PyModel};
use crate::run::{error, run};
use crate::{table, InputError};
use backlash::format::{self, DocumentKind};
use numpy::{PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An array of `rows` rows of `width` numbers.
pub fn array<'py>(py: Python<'py>, width: usize, flat: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = flat.len().checked_div(width).unwrap_or(0);
    let array =
        numpy::ndarray::Array2::from_shape_vec((rows, width), flat).map_err(|e| InputError::new_err(e.to_string()))?;
    Ok(array.to_pyarray(py))
}

/// The Poincare section (d, v once an excitation period) after `transient` periods:
/// `poincare`'s rows.
#[pyfunction]
#[pyo3(signature = (model, omega, periods, transient, initial_state, progress))]
pub fn poincare<'py>(
    py: Python<'py>,
    model: &PyModel,
    omega: Option<f64>,
    periods: usize,
    transient: usize,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if periods == 0 {
        return Err(InputError::new_err("periods 0: at least 1 Poincare point is needed"));
    }
    let m = model_at(model, omega)?;
    let z = initial(model, initial_state);
    let points = run(py, progress.as_ref(), move |control| {
        backlash::analysis::poincare_section(&m, z, transient, periods, control)
    })?;
    array(py, 2, points.into_iter().flatten().collect())
}

/// Refuses a bifurcation diagram of no samples a frequency or more than 10^7 rows (the command
/// line's bound), before any work.
pub fn diagram_size(request: &backlash::response::SweepRequest, periods: usize) -> PyResult<()> {
    request.validate().map_err(error)?;
    if periods == 0 {
        return Err(InputError::new_err("periods 0: at least 1 Poincare sample per frequency is needed"));
    }
    let rows = request.points.saturating_mul(periods).saturating_mul(request.directions.list().len());
    if rows > 10_000_000 {
        return Err(InputError::new_err(format!(
            "bifurcation: {rows} rows is more than the 10^7 allowed; lower points or periods"
        )));
    }
    Ok(())
}

/// The bifurcation diagram: `periods` Poincare samples at each frequency after `transient`,
/// each frequency continued from the last: `bifurcation`'s rows as columns omega, direction,
/// d, v.
#[pyfunction]
#[pyo3(signature = (model, start, stop, points, direction, periods, transient, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn bifurcation<'py>(
    py: Python<'py>,
    model: &PyModel,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
    periods: usize,
    transient: usize,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let request = request(model, start, stop, points, direction)?;
    diagram_size(&request, periods)?;
    let m = model.preset.model.clone();
    let z = initial(model, initial_state);
    let found = run(py, progress.as_ref(), move |control| {
        backlash::analysis::bifurcation_diagram(&m, &request, z, transient, periods, control)
    })?;
    let mut csv = String::from("omega,direction,d,v");
    for c in &found {
        for p in &c.points {
            let (w, d, v) = (format::csv_number(c.omega), format::csv_number(p[0]), format::csv_number(p[1]));
            csv.push_str(&format!("\n{w},{},{d},{v}", c.direction.as_str()));
        }
    }
    table::columns(py, &csv)
}

/// The coexisting attractors from a grid of `grid` x `grid` starts as the JSON `steady --all
/// --format json` writes.
#[pyfunction]
#[pyo3(signature = (model, omega, grid, method_name, settings, progress))]
pub fn attractors(
    py: Python<'_>,
    model: &PyModel,
    omega: Option<f64>,
    grid: usize,
    method_name: &str,
    settings: Vec<(String, String)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let m = model_at(model, omega)?;
    let solver = method(method_name, &settings)?;
    let found = run(py, progress.as_ref(), move |control| {
        backlash::analysis::coexisting_attractors(solver.as_ref(), &m, grid, control)
    })?;
    Ok(Document::of(DocumentKind::Attractors, serde_json::json!({ "attractors": found })))
}

/// A map's cells, each as its CSV line (row, x, y, the columns) and its error apart (an
/// error's text may hold commas).
pub type Cells = Vec<(String, Option<String>)>;

/// Every row of `problem`'s map, its cells read in `columns`.
pub fn cells<P: backlash::map::MapProblem>(
    problem: &P,
    columns: &[backlash::map::Column],
    control: &backlash::Control,
) -> backlash::Result<Cells>
where
    P::Point: backlash::map::MapPoint,
{
    use backlash::map::MapPoint;
    let rows: Vec<usize> = (0..problem.grid().1.points).collect();
    let mut lines = Vec::new();
    backlash::map::rows_of(problem, &rows, control, &mut |row| {
        for cell in &row.cells {
            let mut fields = vec![row.index.to_string(), format!("{:?}", cell.x), format!("{:?}", row.y)];
            for c in columns {
                let text = cell.steady.as_ref().ok().and_then(|p| p.reading(*c)).map(|r| r.text());
                fields.push(text.unwrap_or_default());
            }
            lines.push((fields.join(","), cell.steady.as_ref().err().cloned()));
        }
        Ok(())
    })?;
    Ok(lines)
}

/// The map's cells as columns row, x, y, the measures and error.
pub fn cell_columns<'py>(
    py: Python<'py>,
    columns: &[backlash::map::Column],
    cells: Cells,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    let names: Vec<String> = columns.iter().map(backlash::map::Column::name).collect();
    let mut csv = format!("row,x,y,{}", names.join(","));
    let mut errors = Vec::with_capacity(cells.len());
    for (line, e) in cells {
        csv.push('\n');
        csv.push_str(&line);
        errors.push(e);
    }
    let (mut head, out) = table::columns(py, &csv)?;
    out.set_item("error", pyo3::types::PyList::new(py, errors)?)?;
    head.push("error".into());
    Ok((head, out))
}

/// A map row's direction.
pub fn row_direction(direction: &str) -> PyResult<backlash::response::Direction> {
    match direction {
        "up" => Ok(backlash::response::Direction::Up),
        "down" => Ok(backlash::response::Direction::Down),
        other => Err(InputError::new_err(format!("direction `{other}`: expected up or down"))),
    }
}

/// The map of `columns` over x and y, rows swept `direction` along x: `map`'s cells as columns
/// row, x, y, the measures and error.
#[pyfunction]
#[pyo3(signature = (model, x, y, measures, direction, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn map<'py>(
    py: Python<'py>,
    model: &PyModel,
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    measures: Option<Vec<String>>,
    direction: &str,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    use backlash::map::{Axis, Column, MapSpec, Measure, PairMap};
    let columns: Vec<Column> = match measures {
        None => Measure::DEFAULT.map(Column::pair).to_vec(),
        Some(names) => names
            .iter()
            .map(|n| Column::parse(n).and_then(|c| c.check_pair().map(|()| c)))
            .collect::<backlash::Result<_>>()
            .map_err(error)?,
    };
    let spec = MapSpec {
        x: Axis::new(&x.0, x.1, x.2, x.3).map_err(error)?,
        y: Axis::new(&y.0, y.1, y.2, y.3).map_err(error)?,
        direction: row_direction(direction)?,
        initial: initial(model, initial_state),
    };
    let (m, solver) = (model.preset.model.clone(), method(method_name, &settings)?);
    let wanted = columns.clone();
    let found = run(py, progress.as_ref(), move |control| {
        cells(&PairMap { model: &m, method: solver.as_ref(), spec: &spec }, &wanted, control)
    })?;
    cell_columns(py, &columns, found)
}

/// The rows frequency, order (frequency / w), amplitude and phase of a spectrum up to `limit`,
/// flat.
pub fn spectrum_rows(s: &backlash::spectrum::Spectrum, omega: f64, limit: f64) -> Vec<f64> {
    s.rows_up_to(omega, limit).into_iter().flatten().collect()
}

/// The highest frequency a spectrum shows, `up_to` orders of w (as `spectrum --up-to`).
pub fn spectrum_limit(up_to: f64, omega: f64) -> PyResult<f64> {
    if !(up_to.is_finite() && up_to > 0.0) {
        return Err(InputError::new_err(format!(
            "up_to {up_to:?}: the highest frequency must be a positive finite multiple of w"
        )));
    }
    Ok(up_to * omega * (1.0 + 1e-9))
}

/// The amplitude spectrum of the steady state's d (whole periods: exact lines for periodic
/// motion; a Hann window where none was found): `spectrum`'s rows frequency, order,
/// amplitude, phase up to `up_to` orders of w.
#[pyfunction]
#[pyo3(signature = (model, omega, up_to, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn spectrum<'py>(
    py: Python<'py>,
    model: &PyModel,
    omega: Option<f64>,
    up_to: f64,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    use backlash::spectrum::{spectrum, Window};
    let m = model_at(model, omega)?;
    let limit = spectrum_limit(up_to, m.omega)?;
    let solver = method(method_name, &settings)?;
    let start = backlash::Start { state: initial(model, initial_state), ..backlash::Start::default() };
    let w = m.omega;
    let state = run(py, progress.as_ref(), move |control| solver.steady(&m, &start, control))?;
    let d: Vec<f64> = state.orbit.states.iter().map(|z| z[0]).collect();
    let window = if state.period.is_some() { Window::Rectangular } else { Window::Hann };
    array(py, 4, spectrum_rows(&spectrum(&d, state.orbit.dt, window), w, limit))
}
