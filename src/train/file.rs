//! Train presets in TOML: the matrix form (`[train]` with `[[train.harmonics]]` and
//! `[[train.clearances]]`) or the builder form (`omega`, `[[gears]]`, `[[meshes]]`,
//! `[[shafts]]`), each with `name`, `description` and `[sweep]`. docs/FORMATS.md documents both.

use super::builder::{contacts, Assembly, Builder, ContactValue, Gear, Mesh, Shaft};
use super::{Contact, Train, TrainClearance};
use crate::error::{Error, Result};
use crate::model::ContactStage;
use crate::orbit::linear::Forcing;
use crate::preset::SweepRange;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One harmonic force of the matrix form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HarmonicFile {
    order: u32,
    amplitude: Vec<f64>,
    #[serde(default)]
    phase: f64,
}

/// One clearance of the matrix form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClearanceFile {
    direction: Vec<f64>,
    stiffness: f64,
    #[serde(default)]
    stiffness_ratio: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    half_backlash: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    drive_clearance: Option<ContactValue>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    back_clearance: Option<ContactValue>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    stages: Vec<ContactStage>,
}

/// The matrix form, `[train]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MatrixFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    names: Option<Vec<String>>,
    mass: Vec<Vec<f64>>,
    damping: Vec<Vec<f64>>,
    stiffness: Vec<Vec<f64>>,
    mean_force: Vec<f64>,
    omega: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    harmonics: Vec<HarmonicFile>,
    clearances: Vec<ClearanceFile>,
}

/// A train preset as its file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    name: String,
    description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    omega: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    train: Option<MatrixFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    gears: Vec<Gear>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    meshes: Vec<Mesh>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    shafts: Vec<Shaft>,
    #[serde(default)]
    sweep: SweepRange,
}

/// How a train preset gives its train.
#[derive(Debug, Clone, PartialEq)]
pub enum Form {
    /// As matrices.
    Matrix,
    /// As gears, meshes and shafts (assembled again after every change).
    Built(Builder),
}

/// A train preset.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainPreset {
    /// Its name.
    pub name: String,
    /// One line on what it models.
    pub description: String,
    /// The form it was written in.
    pub form: Form,
    /// The train (assembled, for the builder form).
    pub train: Train,
    /// B, for the builder form.
    pub kinematic: Option<DMatrix<f64>>,
    /// The sweep range it suggests.
    pub sweep: SweepRange,
}

impl TrainPreset {
    /// Sets one scalar by key ([`Train::get`]'s keys for the matrix form,
    /// [`Builder::set`]'s for the builder form; `omega` in both). A refused value leaves the
    /// preset as it was.
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        match &self.form {
            Form::Matrix => self.train.set(key, value),
            Form::Built(builder) => {
                if key == "omega" {
                    return self.train.set(key, value);
                }
                let mut changed = builder.clone();
                changed.set(key, value)?;
                let Assembly { kinematic, train } = changed.assemble(self.train.omega)?;
                (self.form, self.train, self.kinematic) = (Form::Built(changed), train, Some(kinematic));
                Ok(())
            }
        }
    }
}

/// A train preset as a file of its own form (`[train]` matrices, or gears, meshes and
/// shafts) that [`parse`] reads back to the same train.
pub fn to_toml(preset: &TrainPreset) -> Result<String> {
    let train = &preset.train;
    let (omega, matrix, builder) = match &preset.form {
        Form::Built(builder) => (Some(train.omega), None, builder.clone()),
        Form::Matrix => {
            let rows = |m: &DMatrix<f64>| (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect();
            let side = |c: Contact| Some(ContactValue::from(c));
            let matrix = MatrixFile {
                names: Some(train.names.clone()),
                mass: rows(&train.mass),
                damping: rows(&train.damping),
                stiffness: rows(&train.stiffness),
                mean_force: train.mean_force.iter().copied().collect(),
                omega: train.omega,
                harmonics: train
                    .harmonics
                    .iter()
                    .map(|h| HarmonicFile {
                        order: h.order,
                        amplitude: h.amplitude.iter().copied().collect(),
                        phase: h.phase,
                    })
                    .collect(),
                clearances: train
                    .clearances
                    .iter()
                    .map(|c| ClearanceFile {
                        direction: c.direction.iter().copied().collect(),
                        stiffness: c.stiffness,
                        stiffness_ratio: c.stiffness_ratio,
                        half_backlash: None,
                        drive_clearance: side(c.drive),
                        back_clearance: side(c.back),
                        stages: c.stages.clone(),
                    })
                    .collect(),
            };
            (None, Some(matrix), Builder { gears: Vec::new(), meshes: Vec::new(), shafts: Vec::new() })
        }
    };
    let file = PresetFile {
        name: preset.name.clone(),
        description: preset.description.clone(),
        omega,
        train: matrix,
        gears: builder.gears,
        meshes: builder.meshes,
        shafts: builder.shafts,
        sweep: preset.sweep,
    };
    toml::to_string(&file).map_err(|e| Error::Input(format!("the train preset cannot be written as TOML: {e}")))
}

/// The compiled-in train presets.
const BUILT_IN: &[(&str, &str)] = &[
    ("idler_train", include_str!("../../presets/idler_train.toml")),
    ("loose_gears", include_str!("../../presets/loose_gears.toml")),
    ("shafted_pair", include_str!("../../presets/shafted_pair.toml")),
    ("chain_unilateral", include_str!("../../presets/chain_unilateral.toml")),
];

/// The built-in train presets' names.
pub fn built_in_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(name, _)| *name).collect()
}

/// The built-in train presets.
pub fn built_in() -> Vec<TrainPreset> {
    BUILT_IN.iter().filter_map(|(name, text)| parse(text, &format!("built-in preset {name}")).ok()).collect()
}

/// True where TOML `text` is a train preset (it has `[train]` or `[[gears]]`), not a gear
/// pair's.
pub fn is_train(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("train") || t.contains_key("gears"))
}

/// A train preset by built-in name, by name in the user's folder, or by path; `None` where
/// that names no train (a gear pair's preset, or nothing: the caller says which).
pub fn find(name_or_path: &str, user_dir: Option<&Path>) -> Result<Option<TrainPreset>> {
    let is_name = !name_or_path.is_empty() && name_or_path.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-');
    // The user's file of that name first (it overrides a built-in, as for gear pairs).
    if let Some(path) = user_dir.filter(|_| is_name).map(|d| d.join(format!("{name_or_path}.toml"))) {
        if path.is_file() {
            let text = crate::preset::read_text(&path)?;
            return if is_train(&text) { parse(&text, &path.display().to_string()).map(Some) } else { Ok(None) };
        }
    }
    if let Some((name, text)) = BUILT_IN.iter().find(|(name, _)| *name == name_or_path) {
        return parse(text, &format!("built-in preset {name}")).map(Some);
    }
    let path = Path::new(name_or_path);
    if !is_name && path.is_file() {
        let text = crate::preset::read_text(path)?;
        if is_train(&text) {
            return parse(&text, &path.display().to_string()).map(Some);
        }
    }
    Ok(None)
}

/// Parses a train preset; `origin` (a path or `built-in preset NAME`) prefixes every error,
/// with the line of the field where it can be found.
pub fn parse(text: &str, origin: &str) -> Result<TrainPreset> {
    let file: PresetFile = crate::preset::from_toml(text, origin)?;
    let invalid = |e: Error| {
        let line = match &e {
            Error::Parameter { field, .. } | Error::Field { field, .. } => line_of_field(text, field),
            _ => None,
        };
        Error::Invalid { origin: origin.to_string(), line, source: Box::new(e) }
    };
    let sweep = file.sweep;
    if !(sweep.from.is_finite() && sweep.to.is_finite() && sweep.from > 0.0 && sweep.to > 0.0 && sweep.points >= 2) {
        return Err(Error::Invalid {
            origin: origin.to_string(),
            line: crate::preset::line_of(text, "from"),
            source: Box::new(Error::Input("[sweep] needs from > 0, to > 0 and points >= 2".into())),
        });
    }
    let built = !(file.gears.is_empty() && file.meshes.is_empty() && file.shafts.is_empty());
    let (form, train, kinematic) = match (file.train, built) {
        (Some(matrix), false) => {
            if file.omega.is_some() {
                return Err(invalid(Error::Input("the matrix form sets omega in [train], not at the top".into())));
            }
            (Form::Matrix, matrix_train(matrix).map_err(invalid)?, None)
        }
        (None, true) => {
            let builder = Builder { gears: file.gears, meshes: file.meshes, shafts: file.shafts };
            let Some(omega) = file.omega else {
                return Err(invalid(Error::Input("a train of [[gears]] needs `omega = ...` at the top".into())));
            };
            let Assembly { kinematic, train } = builder.assemble(omega).map_err(invalid)?;
            (Form::Built(builder), train, Some(kinematic))
        }
        (Some(_), true) => {
            return Err(invalid(Error::Input(
                "give the train as [train] matrices or as [[gears]], [[meshes]] and [[shafts]], not both".into(),
            )))
        }
        (None, false) => {
            return Err(invalid(Error::Input(
                "no train: give [train] matrices, or [[gears]] with [[meshes]] and [[shafts]]".into(),
            )))
        }
    };
    Ok(TrainPreset { name: file.name, description: file.description, form, train, kinematic, sweep })
}

/// The train of the matrix form.
fn matrix_train(file: MatrixFile) -> Result<Train> {
    let n = file.mass.len();
    let matrix = |name: &str, rows: &[Vec<f64>]| -> Result<DMatrix<f64>> {
        if rows.len() != n || rows.iter().any(|r| r.len() != n) {
            return Err(Error::field(name, format!("`{name}` must be {n} rows of {n} numbers (as `mass` is)")));
        }
        Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
    };
    let (mass, damping, stiffness) =
        (matrix("mass", &file.mass)?, matrix("damping", &file.damping)?, matrix("stiffness", &file.stiffness)?);
    let names = file.names.unwrap_or_else(|| (1..=n).map(|i| format!("q{i}")).collect());
    let harmonics = file
        .harmonics
        .into_iter()
        .map(|h| Forcing { order: h.order, amplitude: DVector::from_vec(h.amplitude), phase: h.phase })
        .collect();
    let mut clearances = Vec::with_capacity(file.clearances.len());
    for (j, c) in file.clearances.into_iter().enumerate() {
        let at = format!("clearance.{}", j + 1);
        let (drive, back) = contacts(c.half_backlash, c.drive_clearance, c.back_clearance, &at)?;
        clearances.push(TrainClearance {
            direction: DVector::from_vec(c.direction),
            stiffness: c.stiffness,
            stiffness_ratio: c.stiffness_ratio,
            drive,
            back,
            stages: c.stages,
        });
    }
    let train = Train {
        names,
        mass,
        damping,
        stiffness,
        mean_force: DVector::from_vec(file.mean_force),
        harmonics,
        omega: file.omega,
        clearances,
    };
    train.validate()?;
    Ok(train)
}

/// The line of a field named `table.INDEX.key` (`clearance.2.stiffness`, `mesh.1.damping`,
/// `gear.idler.inertia`): the key's first line after the table's INDEX-th header (or the
/// gear's name), where it can be found.
fn line_of_field(text: &str, field: &str) -> Option<usize> {
    let parts: Vec<&str> = field.split('.').collect();
    let (table, which, key) = match parts.as_slice() {
        [table, which, key, ..] => (*table, *which, Some(key.split('[').next().unwrap_or(key))),
        // A whole item (`mesh.2`, `gear.idler`): its header, or its gear's name.
        [table, which] => (*table, *which, None),
        [key] => return crate::preset::line_of(text, key),
        _ => return None,
    };
    let lines: Vec<&str> = text.lines().collect();
    let start = match table {
        "gear" => lines.iter().position(|l| {
            let l = l.trim();
            l.starts_with("name") && l.contains(&format!("\"{which}\""))
        })?,
        _ => {
            let header = match table {
                "clearance" => "[[train.clearances]]",
                "mesh" => "[[meshes]]",
                "shaft" => "[[shafts]]",
                _ => return None,
            };
            let index: usize = which.parse().ok()?;
            lines.iter().enumerate().filter(|(_, l)| l.trim() == header).nth(index.checked_sub(1)?)?.0
        }
    };
    let Some(key) = key else { return Some(start + 1) };
    lines.iter().enumerate().skip(start).find_map(|(i, l)| {
        let l = l.trim_start();
        (l.starts_with(key) && l[key.len()..].trim_start().starts_with('=')).then_some(i + 1)
    })
}
