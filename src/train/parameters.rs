//! The scalars of a train preset one by one, as the view lists them: each with the key that
//! [`TrainPreset::set`] and `--set` take, the part of the train it belongs to, a name and
//! symbol, and the values it may take. The directions w_j and the stages are the train's
//! shape, not listed: the preset sets them.

use super::builder::{Builder, ContactValue};
use super::file::{Form, TrainPreset};
use crate::error::Result;

/// What values a parameter takes (the train's checks refuse the others).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterKind {
    /// Greater than zero: it moves by factors.
    Positive,
    /// Zero or more.
    NonNegative,
    /// Any finite number.
    Signed,
    /// An angle in radians.
    Phase,
}

/// One scalar of a train preset.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainParameter {
    /// Its key (`gear.idler.inertia`, `mass.1.2`, `clearance.2.drive_clearance`).
    pub key: String,
    /// The gear, mesh, shaft, matrix or clearance it belongs to (`gear idler`, `mesh 1`).
    pub section: String,
    /// What it is (`inertia`, `half backlash`, `M 1,2`).
    pub name: String,
    /// Its symbol (`I`, `k`, `b`, `M12`).
    pub symbol: String,
    /// What values it takes.
    pub kind: ParameterKind,
    /// A typical size of it, for steps: its own where not zero, else the largest of its
    /// kind in the preset (a torque's the largest torque), else 1.
    pub scale: f64,
}

impl TrainPreset {
    /// One scalar by key (those of [`TrainPreset::set`]).
    pub fn get(&self, key: &str) -> Result<f64> {
        match &self.form {
            Form::Built(builder) if key != "omega" => builder.get(key),
            _ => self.train.get(key),
        }
    }

    /// Its scalars, in the order the view lists them: w first.
    pub fn parameters(&self) -> Vec<TrainParameter> {
        let mut out = vec![row("omega", "excitation", "frequency", "ω", ParameterKind::Positive)];
        match &self.form {
            Form::Built(builder) => built(builder, &mut out),
            Form::Matrix => matrix(self, &mut out),
        }
        // Each kind's typical size, for steps from zero.
        let family =
            |p: &TrainParameter| p.key.rsplit('.').find(|part| part.parse::<usize>().is_err()).map(str::to_string);
        let values: Vec<f64> = out.iter().map(|p| self.get(&p.key).unwrap_or(0.0).abs()).collect();
        let scales: Vec<f64> = out
            .iter()
            .zip(&values)
            .map(|(p, &value)| {
                let largest = out
                    .iter()
                    .zip(&values)
                    .filter(|(q, _)| forces(q) == forces(p) && (forces(p) || family(q) == family(p)))
                    .map(|(_, v)| *v)
                    .fold(0.0f64, f64::max);
                [value, largest, 1.0].into_iter().find(|x| *x > 0.0 && x.is_finite()).unwrap_or(1.0)
            })
            .collect();
        for (p, scale) in out.iter_mut().zip(scales) {
            p.scale = scale;
        }
        out
    }
}

/// True for a force or torque (mean or harmonic amplitude): they share one scale.
fn forces(p: &TrainParameter) -> bool {
    p.key.contains("mean_") || p.key.contains(".amplitude")
}

fn row(
    key: impl Into<String>,
    section: impl Into<String>,
    name: &str,
    symbol: &str,
    kind: ParameterKind,
) -> TrainParameter {
    TrainParameter {
        key: key.into(),
        section: section.into(),
        name: name.to_string(),
        symbol: symbol.to_string(),
        kind,
        scale: 1.0,
    }
}

/// The rows of a clearance's sides that have contact (`with`: drive, back).
fn sides(key: &dyn Fn(&str) -> String, section: &str, with: [bool; 2], out: &mut Vec<TrainParameter>) {
    for ((side, symbol), shown) in [("drive", "b+"), ("back", "b-")].into_iter().zip(with) {
        if shown {
            let name = format!("{side} clearance");
            out.push(row(key(&format!("{side}_clearance")), section, &name, symbol, ParameterKind::NonNegative));
        }
    }
}

fn built(builder: &Builder, out: &mut Vec<TrainParameter>) {
    let meshed = |name: &str| builder.meshes.iter().any(|m| m.gears.iter().any(|g| g == name));
    for g in &builder.gears {
        let (key, section) = (|field: &str| format!("gear.{}.{field}", g.name), format!("gear {}", g.name));
        out.push(row(key("inertia"), &section, "inertia", "I", ParameterKind::Positive));
        if meshed(&g.name) {
            out.push(row(key("base_radius"), &section, "base radius", "r", ParameterKind::Positive));
        }
        out.push(row(key("mean_torque"), &section, "mean torque", "T0", ParameterKind::Signed));
        for (h, harmonic) in g.harmonics.iter().enumerate() {
            let name = format!("torque ×{}", harmonic.order);
            out.push(row(key(&format!("harmonic.{}.amplitude", h + 1)), &section, &name, "Th", ParameterKind::Signed));
        }
    }
    for (i, m) in builder.meshes.iter().enumerate() {
        let (key, section) = (|field: &str| format!("mesh.{}.{field}", i + 1), format!("mesh {}", i + 1));
        out.push(row(key("stiffness"), &section, "stiffness", "k", ParameterKind::Positive));
        out.push(row(key("damping"), &section, "damping", "c", ParameterKind::NonNegative));
        out.push(row(key("stiffness_ratio"), &section, "stiffness ratio", "alpha", ParameterKind::NonNegative));
        if m.half_backlash.is_some() {
            out.push(row(key("half_backlash"), &section, "half backlash", "b", ParameterKind::NonNegative));
        }
        let has = |value: Option<ContactValue>| matches!(value, Some(ContactValue::At(_)));
        sides(&key, &section, [has(m.drive_clearance), has(m.back_clearance)], out);
    }
    for i in 0..builder.shafts.len() {
        let (key, section) = (|field: &str| format!("shaft.{}.{field}", i + 1), format!("shaft {}", i + 1));
        out.push(row(key("stiffness"), &section, "stiffness", "k", ParameterKind::Positive));
        out.push(row(key("damping"), &section, "damping", "c", ParameterKind::NonNegative));
    }
}

fn matrix(preset: &TrainPreset, out: &mut Vec<TrainParameter>) {
    let train = &preset.train;
    let n = train.coordinates();
    for (name, letter, diagonal) in [
        ("mass", "M", ParameterKind::Positive),
        ("damping", "C", ParameterKind::NonNegative),
        ("stiffness", "K", ParameterKind::NonNegative),
    ] {
        for i in 1..=n {
            for j in i..=n {
                let kind = if i == j { diagonal } else { ParameterKind::Signed };
                let symbol = format!("{letter}{i}{j}");
                out.push(row(format!("{name}.{i}.{j}"), name, &format!("{letter} {i},{j}"), &symbol, kind));
            }
        }
    }
    for i in 1..=n {
        out.push(row(
            format!("mean_force.{i}"),
            "force",
            &format!("mean F0 {i}"),
            &format!("F0{i}"),
            ParameterKind::Signed,
        ));
    }
    for (h, harmonic) in train.harmonics.iter().enumerate() {
        let section = format!("harmonic {} (×{})", h + 1, harmonic.order);
        for i in 1..=n {
            let name = format!("amplitude {i}");
            out.push(row(
                format!("harmonic.{}.amplitude.{i}", h + 1),
                &section,
                &name,
                &format!("F{i}"),
                ParameterKind::Signed,
            ));
        }
        out.push(row(format!("harmonic.{}.phase", h + 1), &section, "phase", "φ", ParameterKind::Phase));
    }
    for (j, c) in train.clearances.iter().enumerate() {
        let (key, section) = (|field: &str| format!("clearance.{}.{field}", j + 1), format!("clearance {}", j + 1));
        out.push(row(key("stiffness"), &section, "stiffness", "k", ParameterKind::Positive));
        out.push(row(key("stiffness_ratio"), &section, "stiffness ratio", "alpha", ParameterKind::NonNegative));
        sides(&key, &section, [c.drive.clearance().is_some(), c.back.clearance().is_some()], out);
    }
}
