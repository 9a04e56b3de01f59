//! Gear trains from Python: a train preset (matrices or gears, meshes and shafts), its steady
//! state, sweep and time response, each the library's call the command line makes and its
//! document (`backlash.train_steady/1`, ...).

use crate::analysis::{array, diagram_size};
use crate::model::Document;
use crate::run::{error, run};
use crate::{table, InputError};
use backlash::train::file::{self as train_file, TrainPreset};
use backlash::train::solver::TrainSolver;
use backlash::train::steady::{self, TrainRun, TrainState};
use backlash::train::table as train_table;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A gear train with the preset it came from.
#[pyclass(module = "backlash._core", name = "Train", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyTrain {
    pub preset: TrainPreset,
}

fn with_parameters(mut preset: TrainPreset, parameters: Option<&Bound<'_, PyDict>>) -> PyResult<TrainPreset> {
    for (key, value) in parameters.into_iter().flatten() {
        let key: String = key.extract()?;
        if value.is_instance_of::<pyo3::types::PyBool>() {
            return Err(InputError::new_err(format!("`{key}`: expected a number, got {value}")));
        }
        let value: f64 = value.extract().map_err(|_| InputError::new_err(format!("`{key}`: expected a number")))?;
        preset.set(&key, value).map_err(error)?;
    }
    Ok(preset)
}

#[pymethods]
impl PyTrain {
    /// A train preset by name (the user's folder first, then the built-in ones) or path.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let dir = backlash::preset::user_dir("presets");
        match train_file::find(name, dir.as_deref()).map_err(error)? {
            Some(preset) => Ok(PyTrain { preset }),
            None => Err(InputError::new_err(format!(
                "{name} is not a gear train preset (backlash.trains() lists the built-in ones)"
            ))),
        }
    }

    /// A copy with `parameters` set (the keys `--set` takes: `mesh.2.half_backlash`, ...).
    #[pyo3(signature = (**parameters))]
    fn with_(&self, parameters: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(PyTrain { preset: with_parameters(self.preset.clone(), parameters)? })
    }

    /// One scalar by key.
    fn get(&self, key: &str) -> PyResult<f64> {
        self.preset.get(key).map_err(error)
    }

    /// Its scalars' keys, in the order the view lists them.
    fn keys(&self) -> Vec<String> {
        self.preset.parameters().into_iter().map(|p| p.key).collect()
    }

    /// The preset as a dict: its TOML's tables (`[train]` matrices, or gears, meshes and
    /// shafts).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let toml_text = self.to_toml()?;
        let value: toml::Value = toml::from_str(&toml_text).map_err(|e| InputError::new_err(e.to_string()))?;
        let json = serde_json::to_string(&value).map_err(|e| InputError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The preset's TOML in its own form.
    fn to_toml(&self) -> PyResult<String> {
        train_file::to_toml(&self.preset).map_err(error)
    }

    #[getter]
    fn name(&self) -> String {
        self.preset.name.clone()
    }

    #[getter]
    fn description(&self) -> String {
        self.preset.description.clone()
    }

    /// The number n of coordinates.
    #[getter]
    fn coordinates(&self) -> usize {
        self.preset.train.coordinates()
    }

    /// The number of clearances.
    #[getter]
    fn clearances(&self) -> usize {
        self.preset.train.clearances.len()
    }

    #[getter]
    fn sweep_range(&self) -> (f64, f64, usize) {
        let s = self.preset.sweep;
        (s.from, s.to, s.points)
    }

    fn __repr__(&self) -> String {
        let dir = backlash::preset::user_dir("presets");
        let original = train_file::find(&self.preset.name, dir.as_deref()).ok().flatten();
        let how = if original.is_some_and(|p| p == self.preset) { "" } else { ", changed" };
        format!(
            "<backlash.Train of preset {:?}{how}: n = {}, w = {}>",
            self.preset.name,
            self.coordinates(),
            self.preset.train.omega
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.preset == other.preset
    }
}

/// The built-in train presets' names.
#[pyfunction]
pub fn trains() -> Vec<String> {
    train_file::built_in_names().into_iter().map(str::to_string).collect()
}

fn solver(method: &str, settings: &[(String, String)]) -> PyResult<TrainSolver> {
    let options: Vec<(&str, &str)> = settings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    TrainSolver::named(method, &options).map_err(error)
}

/// The clearance `clearance` (1-based) of `train`, 0-based.
fn clearance(train: &PyTrain, clearance: usize) -> PyResult<usize> {
    let count = train.clearances();
    if !(1..=count).contains(&clearance) {
        return Err(InputError::new_err(format!(
            "clearance {clearance}: {} has clearances 1 to {count}",
            train.name()
        )));
    }
    Ok(clearance - 1)
}

fn start(train: &PyTrain, initial: Option<Vec<f64>>) -> PyResult<Option<TrainState>> {
    let Some(values) = initial else { return Ok(None) };
    let size = 2 * train.coordinates();
    if values.len() != size {
        return Err(InputError::new_err(format!(
            "initial: {} takes {size} numbers (q1..qn, then v1..vn), not {}",
            train.name(),
            values.len()
        )));
    }
    Ok(Some(TrainState::from_vec(values)))
}

fn at(train: &PyTrain, omega: Option<f64>) -> PyResult<TrainPreset> {
    let mut preset = train.preset.clone();
    if let Some(w) = omega {
        preset.set("omega", w).map_err(error)?;
    }
    Ok(preset)
}

/// The steady state as the JSON `steady --preset TRAIN --format json` writes.
#[pyfunction]
#[pyo3(signature = (train, omega, method_name, settings, initial_state, which, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_steady(
    py: Python<'_>,
    train: &PyTrain,
    omega: Option<f64>,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    which: usize,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let here = at(train, omega)?;
    let (solver, j, z) = (solver(method_name, &settings)?, clearance(train, which)?, start(train, initial_state)?);
    let name = solver.method.name();
    let found =
        run(py, progress.as_ref(), move |control| steady::steady(&here.train, z.as_ref(), false, &solver, control))?;
    Ok(Document::with(move || train_table::steady_json(&found, j, name)))
}

/// The sweep as the JSON `sweep --preset TRAIN --format json` writes, with its rows as the
/// columns of the sweep's CSV.
#[pyfunction]
#[pyo3(signature = (train, start, stop, points, direction, method_name, settings, which, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_sweep<'py>(
    py: Python<'py>,
    train: &PyTrain,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
    method_name: &str,
    settings: Vec<(String, String)>,
    which: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Vec<String>, Bound<'py, PyDict>)> {
    let request = crate::model::range(train.preset.sweep, start, stop, points, direction)?;
    let (solver, j) = (solver(method_name, &settings)?, clearance(train, which)?);
    let name = solver.method.name();
    let here = train.preset.train.clone();
    let rows = run(py, progress.as_ref(), move |control| steady::sweep(&here, &request, &solver, control))?;
    let (names, columns) = table::columns(py, &train_table::sweep_csv(&train.preset.train, &rows))?;
    Ok((Document::with(move || train_table::sweep_json(&rows, j, name)), names, columns))
}

/// The time response over `periods` at `samples_per_period`: `time --preset TRAIN`'s rows
/// (t, q1..qn, v1..vn, u1..um) and their names.
#[pyfunction]
#[pyo3(signature = (train, omega, periods, samples_per_period, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_time<'py>(
    py: Python<'py>,
    train: &PyTrain,
    omega: Option<f64>,
    periods: f64,
    samples_per_period: usize,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
    if !(periods > 0.0 && periods <= 1e9) {
        return Err(InputError::new_err(format!(
            "periods {periods}: a train's time response runs more than 0 and up to 1e9 periods"
        )));
    }
    if !(2..=100_000).contains(&samples_per_period) {
        return Err(InputError::new_err(format!("samples_per_period {samples_per_period}: allowed 2 to 100000")));
    }
    let here = at(train, omega)?.train;
    let method = solver(method_name, &settings)?.method;
    let z = start(train, initial_state)?.unwrap_or_else(|| TrainState::zeros(2 * here.coordinates()));
    let (span, intervals) = (here.period() * periods, backlash::response::time_intervals(periods, samples_per_period));
    if intervals > 1e8 {
        return Err(InputError::new_err(format!("{intervals:e} samples is more than the 1e8 an array here holds")));
    }
    let n = intervals as usize;
    let times: Vec<f64> = (0..=n).map(|i| backlash::response::even_time(span, n, i)).collect();
    let (flow, at_times) = (here.clone(), times.clone());
    let states =
        run(py, progress.as_ref(), move |control| TrainRun::new(&flow, z, method)?.advance(&at_times, control))?;
    let columns = train_table::time_columns(&here);
    let rows: Vec<f64> = train_table::time_rows(&here, &times, &states).into_iter().flatten().collect();
    Ok((columns.clone(), array(py, columns.len(), rows)?))
}

/// The exact branch in `key` from `start` to `stop` as the JSON `branch --preset TRAIN --format
/// json` writes, with its rows as the columns of its CSV.
#[pyfunction]
#[pyo3(signature = (train, key, start, stop, max_points, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_branch<'py>(
    py: Python<'py>,
    train: &PyTrain,
    key: &str,
    start: f64,
    stop: f64,
    max_points: usize,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Vec<String>, Bound<'py, PyDict>)> {
    train.preset.get(key).map_err(error)?;
    let settings = crate::continuation_settings(max_points, &settings)?;
    let z = self::start(train, initial_state)?;
    let (preset, key) = (train.preset.clone(), key.to_string());
    let found = run(py, progress.as_ref(), move |control| {
        backlash::train::branch::branch(&preset, &key, (start, stop), z.as_ref(), &settings, control, &|_| {})
    })?;
    let (names, columns) = table::columns(py, &train_table::branch_csv(&found, &train.preset.train))?;
    Ok((Document::with(move || train_table::branch_json(&found)), names, columns))
}

/// Every method on the train at w as the JSON `compare --preset TRAIN --format json` writes.
#[pyfunction]
#[pyo3(signature = (train, omega, initial_state, which, progress))]
pub fn train_compare(
    py: Python<'_>,
    train: &PyTrain,
    omega: Option<f64>,
    initial_state: Option<Vec<f64>>,
    which: usize,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let here = at(train, omega)?.train;
    let (j, z) = (clearance(train, which)?, start(train, initial_state)?);
    let omega = here.omega;
    let rows = run(py, progress.as_ref(), move |control| {
        let rows = backlash::train::compare::compare(&here, z.as_ref(), control);
        control.check()?;
        Ok(rows)
    })?;
    Ok(Document::with(move || train_table::compare_json(&rows, omega, j)))
}

/// The train's map over two of its keys: `map --preset TRAIN`'s cells as columns row, x, y,
/// the measures (default every clearance's amplitude, the period, every clearance's regime)
/// and error.
#[pyfunction]
#[pyo3(signature = (train, x, y, measures, direction, method_name, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_map<'py>(
    py: Python<'py>,
    train: &PyTrain,
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    measures: Option<Vec<String>>,
    direction: &str,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Vec<String>, Bound<'py, PyDict>)> {
    use backlash::map::{Axis, Column};
    use backlash::train::map::{TrainMap, TrainMapSpec};
    let count = train.clearances();
    let columns: Vec<Column> = match measures {
        None => Column::train_default(count),
        Some(names) => names
            .iter()
            .map(|n| Column::parse(n).and_then(|c| c.check_train(count).map(|()| c)))
            .collect::<backlash::Result<_>>()
            .map_err(error)?,
    };
    let axis = |(key, from, to, points): (String, f64, f64, usize)| -> PyResult<Axis> {
        train.preset.get(&key).map_err(error)?;
        Ok(Axis { key, from, to, points })
    };
    let spec = TrainMapSpec {
        x: axis(x)?,
        y: axis(y)?,
        direction: crate::analysis::row_direction(direction)?,
        initial: start(train, initial_state)?,
    };
    let (preset, solver, wanted) = (train.preset.clone(), solver(method_name, &settings)?, columns.clone());
    let found = run(py, progress.as_ref(), move |control| {
        crate::analysis::cells(&TrainMap { preset: &preset, solver: &solver, spec: &spec }, &wanted, control)
    })?;
    crate::analysis::cell_columns(py, &columns, found)
}

/// The threshold curves of one event (`fold`, `period_doubling`, `neimark_sacker`,
/// `grazing_drive:J`, `grazing_back:J`) in two of the train's keys, as the JSON `boundary
/// --preset TRAIN --format json` writes, with the curves' points as its CSV's columns.
#[pyfunction]
#[pyo3(signature = (train, event, x, y, points, settings, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_boundary<'py>(
    py: Python<'py>,
    train: &PyTrain,
    event: &str,
    x: (String, f64, f64),
    y: (String, f64, f64),
    points: usize,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Vec<String>, Bound<'py, PyDict>)> {
    use backlash::train::boundary::{boundary, TrainRange};
    let event = backlash::train::branch::TrainEventKind::parse(event).map_err(error)?;
    let (x, y) = (TrainRange { key: x.0, from: x.1, to: x.2 }, TrainRange { key: y.0, from: y.1, to: y.2 });
    let settings = crate::continuation_settings(points, &settings)?;
    let (z, preset) = (start(train, initial_state)?, train.preset.clone());
    let found =
        run(py, progress.as_ref(), move |control| boundary(&preset, event, &x, &y, z.as_ref(), &settings, control))?;
    let (names, columns) = table::columns(py, &train_table::boundary_csv(&found, &train.preset.train))?;
    Ok((Document::with(move || train_table::boundary_json(&found)), names, columns))
}

/// The Poincare section of the exact flow after `transient` periods: `poincare --preset
/// TRAIN`'s document, with its rows as the CSV's columns (n, then every q, v, u and u').
#[pyfunction]
#[pyo3(signature = (train, omega, periods, transient, initial_state, progress))]
pub fn train_poincare<'py>(
    py: Python<'py>,
    train: &PyTrain,
    omega: Option<f64>,
    periods: usize,
    transient: usize,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Vec<String>, Bound<'py, PyDict>)> {
    use backlash::train::steady::TrainMethod;
    if periods == 0 {
        return Err(InputError::new_err("periods 0: at least 1 Poincare point is needed"));
    }
    let (here, z) = (at(train, omega)?.train, start(train, initial_state)?);
    let flow = here.clone();
    let points = run(py, progress.as_ref(), move |control| {
        backlash::train::section::poincare(&flow, z.as_ref(), transient, periods, TrainMethod::Exact, control)
    })?;
    let csv = train_table::poincare_table(&here, &points, train_table::METHOD, false);
    let (names, columns) = table::columns(py, &csv)?;
    Ok((Document::with(move || train_table::poincare_table(&here, &points, train_table::METHOD, true)), names, columns))
}

/// The bifurcation diagram on the exact flow: `bifurcation --preset TRAIN`'s document, with its
/// rows as the CSV's columns.
#[pyfunction]
#[pyo3(signature = (train, start_omega, stop_omega, points, direction, periods, transient, initial_state, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_bifurcation<'py>(
    py: Python<'py>,
    train: &PyTrain,
    start_omega: Option<f64>,
    stop_omega: Option<f64>,
    points: Option<usize>,
    direction: &str,
    periods: usize,
    transient: usize,
    initial_state: Option<Vec<f64>>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Vec<String>, Bound<'py, PyDict>)> {
    use backlash::train::steady::TrainMethod;
    let request = crate::model::range(train.preset.sweep, start_omega, stop_omega, points, direction)?;
    diagram_size(&request, periods)?;
    let (here, z) = (train.preset.train.clone(), start(train, initial_state)?);
    let flow = here.clone();
    let found = run(py, progress.as_ref(), move |control| {
        backlash::train::section::bifurcation(
            &flow,
            &request,
            z.as_ref(),
            (transient, periods),
            TrainMethod::Exact,
            control,
        )
    })?;
    let csv = train_table::bifurcation_table(&here, &found, train_table::METHOD, false);
    let (names, columns) = table::columns(py, &csv)?;
    Ok((
        Document::with(move || train_table::bifurcation_table(&here, &found, train_table::METHOD, true)),
        names,
        columns,
    ))
}

/// The coexisting attractors of the exact flow from a grid of starts over the clearance's u
/// and u': `steady --all --preset TRAIN`'s document.
#[pyfunction]
#[pyo3(signature = (train, omega, grid, which, settings, progress))]
pub fn train_attractors(
    py: Python<'_>,
    train: &PyTrain,
    omega: Option<f64>,
    grid: usize,
    which: usize,
    settings: Vec<(String, String)>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let (here, j, search) = (at(train, omega)?.train, clearance(train, which)?, solver("exact", &settings)?.search);
    let found = run(py, progress.as_ref(), move |control| {
        backlash::train::attractors::attractors(&here, j, grid, &search, control)
    })?;
    Ok(Document::with(move || train_table::attractors_json(&found, j, grid)))
}

/// Every method's sweep of the train over the range against the exact sweep, as the JSON
/// `compare --preset TRAIN --from --to --format json` writes.
#[pyfunction]
#[pyo3(signature = (train, start_omega, stop_omega, points, direction, which, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_compare_range(
    py: Python<'_>,
    train: &PyTrain,
    start_omega: Option<f64>,
    stop_omega: Option<f64>,
    points: Option<usize>,
    direction: &str,
    which: usize,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Document> {
    let request = crate::model::range(train.preset.sweep, start_omega, stop_omega, points, direction)?;
    request.validate().map_err(error)?;
    let (here, j) = (train.preset.train.clone(), clearance(train, which)?);
    let asked = request;
    let rows = run(py, progress.as_ref(), move |control| {
        backlash::train::compare::compare_responses(&here, &asked, j, control, &|_| {})
    })?;
    Ok(Document::with(move || train_table::compare_responses_json(&rows, &request, j)))
}

/// The spectrum of clearance `which`'s u on the train's steady state: `spectrum --preset
/// TRAIN`'s document and its rows frequency, order, amplitude, phase.
#[pyfunction]
#[pyo3(signature = (train, omega, up_to, method_name, settings, initial_state, which, progress))]
#[allow(clippy::too_many_arguments)]
pub fn train_spectrum<'py>(
    py: Python<'py>,
    train: &PyTrain,
    omega: Option<f64>,
    up_to: f64,
    method_name: &str,
    settings: Vec<(String, String)>,
    initial_state: Option<Vec<f64>>,
    which: usize,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Document, Bound<'py, PyArray2<f64>>)> {
    let here = at(train, omega)?.train;
    let limit = crate::analysis::spectrum_limit(up_to, here.omega)?;
    let (solver, j, z) = (solver(method_name, &settings)?, clearance(train, which)?, start(train, initial_state)?);
    let (name, w, flow) = (solver.method.name(), here.omega, here.clone());
    let lines = run(py, progress.as_ref(), move |control| {
        let found = steady::steady(&flow, z.as_ref(), false, &solver, control)?;
        backlash::train::section::spectrum(&flow, &found, j, solver.method, control)
    })?;
    let rows = array(py, 4, crate::analysis::spectrum_rows(&lines, w, limit))?;
    Ok((Document::with(move || train_table::spectrum_table(&lines, w, j, limit, name, true)), rows))
}
