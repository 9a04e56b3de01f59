//! A gear pair's model from Python: presets, files and keywords; the document a result is, and
//! the helpers every function shares (its method, its model at w, its initial state, its
//! frequencies).

use crate::run::error;
use crate::{InputError, UnsupportedError};
use backlash::format::{self, DocumentKind};
use backlash::methods::{self, Method};
use backlash::preset::{self, Preset};
use backlash::response::{Directions, SweepRequest};
use backlash::{Model, State};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A gear pair's model with the preset it came from (its sweep range and initial state, which
/// the functions take as their defaults, as the command line does).
#[pyclass(module = "backlash._core", name = "Model", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyModel {
    pub preset: Preset,
}

/// The scalars of `parameters` (`{key: value}`) set on `preset`'s model in order.
fn with_parameters(mut preset: Preset, parameters: Option<&Bound<'_, PyDict>>) -> PyResult<Preset> {
    if let Some(parameters) = parameters {
        for (key, value) in parameters.iter() {
            let key: String = key.extract()?;
            if value.is_instance_of::<pyo3::types::PyBool>() {
                return Err(InputError::new_err(format!("`{key}`: expected a number, got {value}")));
            }
            let value: f64 = value.extract().map_err(|_| {
                InputError::new_err(format!(
                    "`{key}`: expected a number, got {}",
                    value.repr().map_or("?".into(), |r| r.to_string())
                ))
            })?;
            preset.model.set(&key, value).map_err(error)?;
        }
        preset.model.validate().map_err(error)?;
    }
    Ok(preset)
}

#[pymethods]
impl PyModel {
    /// The command line's default preset with `parameters` set.
    #[new]
    #[pyo3(signature = (**parameters))]
    fn new(parameters: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let preset = preset::load(preset::DEFAULT_PRESET, preset::user_dir("presets").as_deref()).map_err(error)?;
        Ok(PyModel { preset: with_parameters(preset, parameters)? })
    }

    /// A preset by name (the user's folder first, as for the command line, then the built-in
    /// ones), or a preset file by path.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        let dir = preset::user_dir("presets");
        if backlash::train::file::find(name, dir.as_deref()).map_err(error)?.is_some() {
            return Err(UnsupportedError::new_err(format!(
                "{name} is a gear train: backlash.Train.preset({name:?}) reads it"
            )));
        }
        Ok(PyModel { preset: preset::load(name, dir.as_deref()).map_err(error)? })
    }

    /// A preset file.
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        Ok(PyModel { preset: preset::load_file(&path).map_err(error)? })
    }

    /// A copy with `parameters` set.
    #[pyo3(signature = (**parameters))]
    fn with_(&self, parameters: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(PyModel { preset: with_parameters(self.preset.clone(), parameters)? })
    }

    /// One scalar by key or symbol.
    fn get(&self, key: &str) -> PyResult<f64> {
        self.preset.model.get(key).map_err(error)
    }

    /// The model as the JSON of its preset file's `[model]`.
    fn model_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.preset.model).map_err(|e| InputError::new_err(e.to_string()))
    }

    /// The model's parameters as its preset file's `[model]` table.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.model_json()?,))
    }

    /// The preset's TOML (what `Model.from_toml` reads back).
    fn to_toml(&self) -> PyResult<String> {
        preset::to_toml(&self.preset).map_err(error)
    }

    #[getter]
    fn name(&self) -> String {
        self.preset.name.clone()
    }

    #[getter]
    fn description(&self) -> String {
        self.preset.description.clone()
    }

    /// The preset's sweep range: (from, to, points).
    #[getter]
    fn sweep_range(&self) -> (f64, f64, usize) {
        let s = self.preset.sweep;
        (s.from, s.to, s.points)
    }

    /// The state (d, v) at t = 0 the preset starts from.
    #[getter]
    fn initial(&self) -> (f64, f64) {
        let s = self.preset.initial.map_or([0.0, 0.0], |i| i.state());
        (s[0], s[1])
    }

    fn __repr__(&self) -> String {
        let dir = preset::user_dir("presets");
        let changed = preset::load(&self.preset.name, dir.as_deref()).map_or(true, |p| p.model != self.preset.model);
        let how = if changed { ", changed" } else { "" };
        format!("<backlash.Model of preset {:?}{how}: w = {}>", self.preset.name, self.preset.model.omega)
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.preset.model == other.preset.model
    }
}

/// A result's JSON document, written when first asked for (a long sweep's is megabytes, and a
/// script that plots a column never reads it).
#[pyclass(module = "backlash._core", frozen)]
pub struct Document {
    text: std::sync::OnceLock<String>,
    make: std::sync::Mutex<Option<Box<dyn FnOnce() -> String + Send>>>,
}

impl Document {
    /// The document of `kind` with `body`, as the command line writes it.
    pub fn of<T: serde::Serialize + Send + 'static>(kind: DocumentKind, body: T) -> Document {
        Document::with(move || format::to_json(kind, &body))
    }

    /// The document `make` writes.
    pub fn with(make: impl FnOnce() -> String + Send + 'static) -> Document {
        Document { text: std::sync::OnceLock::new(), make: std::sync::Mutex::new(Some(Box::new(make))) }
    }
}

#[pymethods]
impl Document {
    /// The JSON text, as the command line writes it.
    fn json(&self) -> String {
        self.text
            .get_or_init(|| {
                let make = self.make.lock().unwrap_or_else(|p| p.into_inner()).take();
                make.map_or_else(String::new, |f| f())
            })
            .clone()
    }
}

/// The names of the built-in presets (gear pairs).
#[pyfunction]
pub fn presets() -> Vec<String> {
    preset::built_in().into_iter().map(|p| p.name).collect()
}

/// The scalar keys a model takes, with their symbols.
#[pyfunction]
pub fn parameters() -> Vec<(&'static str, &'static str)> {
    backlash::model::PARAMETERS.iter().map(|p| (p.key, p.symbol)).collect()
}

/// The methods by name.
#[pyfunction]
pub fn method_names() -> Vec<&'static str> {
    methods::METHODS.iter().map(|m| m.name).collect()
}

pub fn method(name: &str, settings: &[(String, String)]) -> PyResult<Box<dyn Method>> {
    let options: Vec<(&str, &str)> = settings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    methods::build_with(name, &options).map_err(error)
}

/// The model at `omega` (its own where None).
pub fn model_at(model: &PyModel, omega: Option<f64>) -> PyResult<Model> {
    let mut m = model.preset.model.clone();
    if let Some(w) = omega {
        m.set("omega", w).map_err(error)?;
    }
    Ok(m)
}

pub fn initial(model: &PyModel, given: Option<(f64, f64)>) -> State {
    match given {
        Some((d, v)) => [d, v],
        None => model.preset.initial.map_or([0.0, 0.0], |i| i.state()),
    }
}

/// The frequencies from `start` to `stop` at `points` (the preset's range where None), swept
/// `direction` (up, down or both).
pub fn request(
    model: &PyModel,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
) -> PyResult<SweepRequest> {
    range(model.preset.sweep, start, stop, points, direction)
}

/// The frequencies from `start` to `stop` at `points` (`preset`'s range where None), swept
/// `direction` (up, down or both).
pub fn range(
    preset: backlash::preset::SweepRange,
    start: Option<f64>,
    stop: Option<f64>,
    points: Option<usize>,
    direction: &str,
) -> PyResult<SweepRequest> {
    let directions = match direction {
        "up" => Directions::Up,
        "down" => Directions::Down,
        "both" => Directions::Both,
        other => return Err(InputError::new_err(format!("direction `{other}`: expected up, down or both"))),
    };
    Ok(SweepRequest {
        from: start.unwrap_or(preset.from),
        to: stop.unwrap_or(preset.to),
        points: points.unwrap_or(preset.points),
        directions,
    })
}
