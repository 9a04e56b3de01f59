//! Gear trains from Python: a train preset (matrices or gears, meshes and shafts), its steady
//! state, sweep and time response, each the library's call the command line makes and its
//! document (`backlash.train_steady/1`, ...).

use crate::analysis::array;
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
        format!("Train.preset({:?}) (n = {}, w = {})", self.preset.name, self.coordinates(), self.preset.train.omega)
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
    let (span, intervals) = (here.period() * periods, (periods * samples_per_period as f64).ceil().max(1.0));
    if intervals > 1e8 {
        return Err(InputError::new_err(format!("{intervals:e} samples is more than the 1e8 an array here holds")));
    }
    let n = intervals as usize;
    let times: Vec<f64> = (0..=n).map(|i| span * i as f64 / n as f64).collect();
    let (flow, at_times) = (here.clone(), times.clone());
    let states =
        run(py, progress.as_ref(), move |control| TrainRun::new(&flow, z, method)?.advance(&at_times, control))?;
    let columns = train_table::time_columns(&here);
    let rows: Vec<f64> = train_table::time_rows(&here, &times, &states).into_iter().flatten().collect();
    Ok((columns.clone(), array(py, columns.len(), rows)?))
}
