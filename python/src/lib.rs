//! `backlash._core`: the library's calls for the Python package `backlash` (python/backlash),
//! which gives them Python's habits. Results cross as the JSON documents the command line
//! writes for the same inputs (the same serialisation, so both say the same to the last bit),
//! or as numpy arrays for long tables; errors as the library's one-line messages. PyO3 stays
//! here: the library knows nothing of Python.

mod analysis;
mod model;
mod run;
mod table;
mod train;

use analysis::array;
use backlash::format::{self, DocumentKind};
use backlash::{Control, Model, Start};
use model::{initial, method, model_at, request, Document, PyModel};
use numpy::PyArray2;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use run::{error, run};

pyo3::create_exception!(
    backlash,
    BacklashError,
    PyException,
    "Every error backlash raises: one line saying what is wrong and where."
);
pyo3::create_exception!(
    backlash,
    InputError,
    BacklashError,
    "Input that means nothing: a value out of its range, an unknown key or setting, a file that does not parse."
);
pyo3::create_exception!(
    backlash,
    SolverError,
    BacklashError,
    "A method that found no answer (it did not converge, the motion left the finite numbers or grew without bound)."
);
pyo3::create_exception!(
    backlash,
    UnsupportedError,
    BacklashError,
    "A method that cannot answer this question for this model."
);
pyo3::create_exception!(backlash, FileError, BacklashError, "A file that cannot be read.");

/// The steady state as the JSON `steady --format json` writes.
#[pyfunction]
#[pyo3(signature = (model, omega, method_name, settings, initial_state, progress))]
fn steady(
    py: Python<'_>,
    model: &PyModel,
    omega: Option<f64>,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let m = model_at(model, omega)?;
    let solver = method(method_name, &settings)?;
    let start = Start { state: initial(model, initial_state), ..Start::default() };
    let state = run(py, progress.as_ref(), move |control| solver.steady(&m, &start, control))?;
    Ok(Document::of(DocumentKind::Steady, state))
}

/// A document's JSON with the table of its rows as numpy columns.
type Tabled<'py> = (Document, Vec<String>, Bound<'py, PyDict>);

/// The frequency response as the JSON `sweep --format json` writes, with its points as the
/// columns of `sweep`'s CSV.
#[pyfunction]
#[pyo3(signature = (model, start, stop, points, direction, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    model: &PyModel,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Tabled<'py>> {
    let request = request(model, start, stop, points, direction)?;
    let solver = method(method_name, &settings)?;
    let z = initial(model, initial_state);
    let m = model.preset.model.clone();
    let response = run(py, progress.as_ref(), move |control| {
        backlash::sweep::frequency_response(solver.as_ref(), &m, &request, z, control, &|_| {})
    })?;
    let mut csv = backlash::response::SWEEP_COLUMNS.join(",");
    for p in &response.points {
        csv.push('\n');
        csv.push_str(&p.csv_fields().join(","));
    }
    let (names, columns) = table::columns(py, &csv)?;
    Ok((Document::of(DocumentKind::Sweep, response), names, columns))
}

/// The times `time` samples: `at` where given (sorted), else `periods` excitation periods at
/// `samples_per_period` (the command line's grid: t_end i / intervals, the intervals rounded
/// up to cover t_end).
fn times_of(model: &Model, periods: f64, samples_per_period: usize, at: Option<Vec<f64>>) -> PyResult<Vec<f64>> {
    if let Some(mut t) = at {
        if let Some(bad) = t.iter().find(|x| !x.is_finite() || **x < 0.0) {
            return Err(InputError::new_err(format!("at {bad:?}: times must be finite and >= 0")));
        }
        t.sort_by(f64::total_cmp);
        return Ok(t);
    }
    if !(2..=100_000).contains(&samples_per_period) {
        return Err(InputError::new_err(format!("samples_per_period {samples_per_period}: allowed 2 to 100000")));
    }
    let period = model.period();
    let t_end = periods * period;
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(InputError::new_err(format!("periods {periods:?}: the end time must be finite and > 0")));
    }
    let intervals = backlash::response::time_intervals(t_end / period, samples_per_period);
    // Rows held in memory here (the command line streams them): 1e8 at most.
    if intervals > 1e8 {
        return Err(InputError::new_err(format!(
            "{intervals:e} samples is more than the 1e8 an array here holds; lower samples_per_period or periods"
        )));
    }
    let n = intervals as usize;
    Ok((0..=n).map(|i| backlash::response::even_time(t_end, n, i)).collect())
}

/// The trajectory from `initial_state`: an array of rows t, d, v (and u = d - e(t) where the
/// model has a transmission error), with the column names.
#[pyfunction]
#[pyo3(signature = (model, omega, periods, samples_per_period, at, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
fn time<'py>(
    py: Python<'py>,
    model: &PyModel,
    omega: Option<f64>,
    periods: f64,
    samples_per_period: usize,
    at: Option<Vec<f64>>,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Vec<&'static str>, Bound<'py, PyArray2<f64>>)> {
    let m = model_at(model, omega)?;
    let solver = method(method_name, &settings)?;
    let z = initial(model, initial_state);
    let times = times_of(&m, periods, samples_per_period, at)?;
    let end = times.last().copied().unwrap_or(0.0);
    if solver.capabilities().transient {
        m.check_run(end, "the time response").map_err(error)?;
    }
    let (here, at_times) = (m.clone(), times.clone());
    let states = run(py, progress.as_ref(), move |control| {
        let mut trajectory = solver.trajectory(&here, z, control)?;
        trajectory.advance(&at_times, control)
    })?;
    let relative = !m.transmission_error.is_empty();
    let columns: Vec<&'static str> = if relative { vec!["t", "d", "v", "u"] } else { vec!["t", "d", "v"] };
    let rows: Vec<Vec<f64>> = times
        .iter()
        .zip(&states)
        .map(|(t, s)| {
            let mut r = vec![*t, s[0], s[1]];
            if relative {
                r.push(s[0] - m.transmission_error_at(*t)[0]);
            }
            r
        })
        .collect();
    let width = columns.len();
    Ok((columns, array(py, width, rows.into_iter().flatten().collect())?))
}

/// Every method at one frequency as the JSON `compare --format json` writes.
#[pyfunction]
#[pyo3(signature = (model, omega, initial_state, progress))]
fn compare(
    py: Python<'_>,
    model: &PyModel,
    omega: Option<f64>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let m = model_at(model, omega)?;
    let start = Start { state: initial(model, initial_state), ..Start::default() };
    let omega = m.omega;
    let rows = run(py, progress.as_ref(), move |control| {
        let rows = backlash::compare::compare(&m, &start, &backlash::compare::all_methods(), control);
        control.check()?;
        Ok(rows)
    })?;
    Ok(format::to_json(DocumentKind::Compare, &serde_json::json!({ "omega": omega, "methods": rows })))
}

/// Every method's sweep over the range, each held against the exact sweep on the same grid, as
/// the JSON `compare --from --to --format json` writes.
#[pyfunction]
#[pyo3(signature = (model, start, stop, points, direction, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
fn compare_range(
    py: Python<'_>,
    model: &PyModel,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let request = request(model, start, stop, points, direction)?;
    request.validate().map_err(error)?;
    let (m, z) = (model.preset.model.clone(), initial(model, initial_state));
    let (from, to, count) = (request.from, request.to, request.points);
    let rows = run(py, progress.as_ref(), move |control| {
        let all = backlash::compare::all_methods();
        let rows = backlash::compare::compare_responses(&m, &request, &all, z, control, &|_| {});
        control.check()?;
        Ok(rows)
    })?;
    Ok(Document::of(
        DocumentKind::CompareResponses,
        serde_json::json!({ "from": from, "to": to, "points": count, "methods": rows }),
    ))
}

/// Continuation's settings: `max_points` and the `settings` pairs, as `--max-points` and
/// `--opt` take them.
pub(crate) fn continuation_settings(
    max_points: usize,
    settings: &[(String, String)],
) -> PyResult<backlash::continuation::ContinuationSettings> {
    use backlash::continuation::{ContinuationSettings, MAX_POINTS};
    if !(2..=MAX_POINTS).contains(&max_points) {
        return Err(InputError::new_err(format!("max_points {max_points}: allowed 2 to {MAX_POINTS}")));
    }
    let mut s = ContinuationSettings { max_points, ..ContinuationSettings::default() };
    for (key, value) in settings {
        if key == "max_points" {
            return Err(InputError::new_err("max_points is its own argument here (one way to set it)"));
        }
        s.set(key, value).map_err(error)?;
    }
    Ok(s)
}

/// The exact branch in `key` from `start` to `stop` as the JSON `branch --format json` writes,
/// with its rows as the columns of `branch`'s CSV.
#[pyfunction]
#[pyo3(signature = (model, key, start, stop, max_points, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
fn branch<'py>(
    py: Python<'py>,
    model: &PyModel,
    key: &str,
    start: f64,
    stop: f64,
    max_points: usize,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Tabled<'py>> {
    use backlash::continuation::ParameterRange;
    let m = &model.preset.model;
    let parameter = ParameterRange::new(key, start, stop, m).map_err(error)?;
    let settings = continuation_settings(max_points, &settings)?;
    let z = initial(model, initial_state);
    let m = m.clone();
    let found = run(py, progress.as_ref(), move |control| {
        backlash::continuation::branch(&m, &parameter, z, &settings, control, &|_| {})
    })?;
    let (names, columns) = table::columns(py, &found.to_csv())?;
    Ok((Document::of(DocumentKind::Branch, found), names, columns))
}

/// The curves of one event in two parameters as the JSON `boundary --format json` writes,
/// with their points as the columns of `boundary`'s CSV.
#[pyfunction]
#[pyo3(signature = (model, event, x, y, points, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
fn boundary<'py>(
    py: Python<'py>,
    model: &PyModel,
    event: &str,
    x: (String, f64, f64),
    y: (String, f64, f64),
    points: usize,
    settings: Vec<(String, String)>,
    initial_state: Option<(f64, f64)>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Tabled<'py>> {
    use backlash::continuation::{EventKind, ParameterRange};
    let m = &model.preset.model;
    let kind = EventKind::parse(event).map_err(error)?;
    let x = ParameterRange::new(&x.0, x.1, x.2, m).map_err(error)?;
    let y = ParameterRange::new(&y.0, y.1, y.2, m).map_err(error)?;
    let settings = continuation_settings(points, &settings)?;
    let z = initial(model, initial_state);
    let m = m.clone();
    let found = run(py, progress.as_ref(), move |control| {
        backlash::continuation::boundary(&m, kind, &x, &y, z, &settings, control)
    })?;
    let (names, columns) = table::columns(py, &found.to_csv())?;
    Ok((Document::of(DocumentKind::Boundary, found), names, columns))
}

/// The seconds the library itself takes for `repeat` exact steady states of `model` (no
/// Python between them): what `steady`'s overhead is measured against.
#[pyfunction]
fn library_steady_seconds(model: &PyModel, repeat: usize) -> PyResult<f64> {
    let solver = method("exact", &[])?;
    let control = Control::new();
    let start = Start::default();
    let began = std::time::Instant::now();
    for _ in 0..repeat {
        std::hint::black_box(solver.steady(&model.preset.model, &start, &control).map_err(error)?);
    }
    Ok(began.elapsed().as_secs_f64())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PROGRAM", format::PROGRAM)?;
    m.add("BacklashError", py.get_type::<BacklashError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("UnsupportedError", py.get_type::<UnsupportedError>())?;
    m.add("FileError", py.get_type::<FileError>())?;
    m.add_class::<PyModel>()?;
    m.add_class::<Document>()?;
    m.add_class::<train::PyTrain>()?;
    m.add_function(wrap_pyfunction!(train::trains, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_steady, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_time, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_branch, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_compare, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_compare_range, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_map, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_boundary, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_poincare, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_attractors, m)?)?;
    m.add_function(wrap_pyfunction!(model::presets, m)?)?;
    m.add_function(wrap_pyfunction!(model::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(model::method_names, m)?)?;
    m.add_function(wrap_pyfunction!(steady, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(time, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(compare_range, m)?)?;
    m.add_function(wrap_pyfunction!(branch, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::poincare, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::attractors, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::map, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(train::train_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(boundary, m)?)?;
    m.add_function(wrap_pyfunction!(library_steady_seconds, m)?)?;
    Ok(())
}
