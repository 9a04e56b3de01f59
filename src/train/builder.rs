//! A train assembled from gears, meshes and shafts, the form engineers think in.
//!
//! Gear g turns by theta_g (inertia I_g, base radius r_g, torque T_g(t)). A mesh between gears
//! a and b has the relative displacement u = r_a theta_a - r_b theta_b along its line of
//! action (each angle counted in its own gear's sense of rotation); a shaft between them has
//! u = theta_a - theta_b. With u = B theta (B the kinematic matrix, one row per mesh or shaft)
//! and each connection's force f = k u + c u' (a mesh's k through its clearance),
//!
//! ```text
//! I theta'' + B^T f = T(t)   =>   u'' = B I^-1 T - (B I^-1 B^T) f,
//! M u'' + C u' + K u + sum_j e_j k_j fs_j(u_j) = M B I^-1 T(t),   M = (B I^-1 B^T)^-1,
//! ```
//!
//! C and K diagonal (each connection's damping; each shaft's stiffness), one clearance along
//! each mesh's own coordinate. The rigid-body rotation (theta in the null space of B) drops
//! out. B I^-1 B^T is invertible exactly when no connection closes a loop: a tree (or a
//! forest) of gears. docs/trains.md writes the derivation out.

use super::{Contact, Train, TrainClearance};
use crate::error::{Error, Result};
use crate::model::{ContactStage, Harmonic};
use crate::orbit::linear::Forcing;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

/// One gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gear {
    /// Its name, as meshes and shafts refer to it.
    pub name: String,
    /// I_g, its polar moment of inertia.
    pub inertia: f64,
    /// r_g, its base radius (only its meshes use it).
    #[serde(default = "one")]
    pub base_radius: f64,
    /// T_g0, the mean torque on it (a drag torque is negative).
    #[serde(default)]
    pub mean_torque: f64,
    /// The harmonics of its torque, T_gh sin(h w t + phi_h).
    #[serde(default)]
    pub harmonics: Vec<Harmonic>,
}

/// A side's clearance as a file writes it: a number, or "none" for no contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ContactValue {
    /// Contact beyond this clearance.
    At(f64),
    /// The word "none": no contact on this side.
    Word(NoContact),
}

/// The word `none`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum NoContact {
    /// No contact.
    None,
}

impl<'de> Deserialize<'de> for ContactValue {
    fn deserialize<D: serde::Deserializer<'de>>(reader: D) -> std::result::Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = ContactValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a clearance (a number) or \"none\" for no contact on this side")
            }
            fn visit_f64<E: serde::de::Error>(self, x: f64) -> std::result::Result<ContactValue, E> {
                Ok(ContactValue::At(x))
            }
            fn visit_i64<E: serde::de::Error>(self, x: i64) -> std::result::Result<ContactValue, E> {
                Ok(ContactValue::At(x as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, x: u64) -> std::result::Result<ContactValue, E> {
                Ok(ContactValue::At(x as f64))
            }
            fn visit_str<E: serde::de::Error>(self, word: &str) -> std::result::Result<ContactValue, E> {
                if word == "none" {
                    Ok(ContactValue::Word(NoContact::None))
                } else {
                    Err(E::custom(format!("`{word}`: a clearance is a number, or \"none\" (lowercase) for no contact")))
                }
            }
        }
        reader.deserialize_any(Visitor)
    }
}

impl From<ContactValue> for Contact {
    fn from(value: ContactValue) -> Contact {
        match value {
            ContactValue::At(b) => Contact::At(b),
            ContactValue::Word(NoContact::None) => Contact::None,
        }
    }
}

impl From<Contact> for ContactValue {
    fn from(value: Contact) -> ContactValue {
        match value {
            Contact::At(b) => ContactValue::At(b),
            Contact::None => ContactValue::Word(NoContact::None),
        }
    }
}

/// The two sides from a file's `half_backlash` or `drive_clearance` and `back_clearance`
/// (`at` names the table in the message).
pub(crate) fn contacts(
    half_backlash: Option<f64>,
    drive: Option<ContactValue>,
    back: Option<ContactValue>,
    at: &str,
) -> Result<(Contact, Contact)> {
    match (half_backlash, drive, back) {
        (Some(b), None, None) => Ok((Contact::At(b), Contact::At(b))),
        (None, Some(d), Some(b)) => Ok((d.into(), b.into())),
        (Some(_), _, _) => Err(Error::field(
            at,
            format!("{at}: half_backlash and drive_clearance/back_clearance both given; give one form"),
        )),
        _ => Err(Error::field(
            at,
            format!("{at}: give half_backlash, or both drive_clearance and back_clearance (a number, or \"none\")"),
        )),
    }
}

/// A mesh between two gears: its stiffness and damping along the line of action and its
/// clearance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// The two gears, [a, b]: u = r_a theta_a - r_b theta_b.
    pub gears: [String; 2],
    /// k, the mesh stiffness in first contact.
    pub stiffness: f64,
    /// c, the mesh damping (acting on u' throughout).
    pub damping: f64,
    /// alpha, the stiffness inside the clearance relative to k.
    #[serde(default)]
    pub stiffness_ratio: f64,
    /// b, both sides' clearance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_backlash: Option<f64>,
    /// b+, or "none".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive_clearance: Option<ContactValue>,
    /// b-, or "none".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub back_clearance: Option<ContactValue>,
    /// Further contact stages.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<ContactStage>,
}

/// A shaft between two gears: a torsional spring and damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shaft {
    /// The two gears, [a, b]: u = theta_a - theta_b.
    pub gears: [String; 2],
    /// Its torsional stiffness.
    pub stiffness: f64,
    /// Its torsional damping.
    pub damping: f64,
}

/// The gears, meshes and shafts of a train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Builder {
    /// The gears.
    pub gears: Vec<Gear>,
    /// The meshes: one coordinate and one clearance each, first.
    pub meshes: Vec<Mesh>,
    /// The shafts: one coordinate each, after the meshes.
    pub shafts: Vec<Shaft>,
}

/// The assembled matrices beside the train: what `train show` prints.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// B, one row per mesh and shaft, one column per gear.
    pub kinematic: DMatrix<f64>,
    /// The train.
    pub train: Train,
}

impl Builder {
    /// The train at excitation frequency `omega`, refused where a number means nothing, a
    /// name is unknown or repeated, or the connections close a loop.
    pub fn assemble(&self, omega: f64) -> Result<Assembly> {
        let positive = |field: String, value: f64| -> Result<()> {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(Error::Parameter { field, value, allowed: "> 0 and finite".into() })
            }
        };
        let at_least_zero = |field: String, value: f64| -> Result<()> {
            if value >= 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(Error::Parameter { field, value, allowed: ">= 0 and finite".into() })
            }
        };
        if self.gears.len() < 2 {
            return Err(Error::Input(format!("{} gears: a train has at least two", self.gears.len())));
        }
        for (i, g) in self.gears.iter().enumerate() {
            if self.gears[..i].iter().any(|o| o.name == g.name) {
                return Err(Error::field(format!("gear.{}", g.name), format!("gear `{}` is named twice", g.name)));
            }
            positive(format!("gear.{}.inertia", g.name), g.inertia)?;
            positive(format!("gear.{}.base_radius", g.name), g.base_radius)?;
            if !g.mean_torque.is_finite() {
                return Err(Error::Parameter {
                    field: format!("gear.{}.mean_torque", g.name),
                    value: g.mean_torque,
                    allowed: "finite".into(),
                });
            }
            if let Some(h) =
                g.harmonics.iter().find(|h| h.order == 0 || !h.amplitude.is_finite() || !h.phase.is_finite())
            {
                return Err(Error::field(
                    format!("gear.{}", g.name),
                    format!(
                        "gear `{}`: a harmonic of order {}, amplitude {}, phase {}: order at least 1, the others finite",
                        g.name, h.order, h.amplitude, h.phase
                    ),
                ));
            }
        }
        // `what` names the connection in words (`mesh 2`), `key` by its key (`mesh.2`).
        let gear = |name: &str, what: &str, key: &str| -> Result<usize> {
            self.gears.iter().position(|g| g.name == name).ok_or_else(|| {
                Error::field(
                    format!("{key}.gears"),
                    format!(
                        "{what} names gear `{name}`, which is not among the gears ({})",
                        self.gears.iter().map(|g| g.name.as_str()).collect::<Vec<_>>().join(", ")
                    ),
                )
            })
        };
        let (count, rows) = (self.gears.len(), self.meshes.len() + self.shafts.len());
        if rows == 0 {
            return Err(Error::Input("no meshes or shafts: nothing connects the gears".into()));
        }
        let mut kinematic = DMatrix::zeros(rows, count);
        let (mut damping, mut stiffness) = (DMatrix::zeros(rows, rows), DMatrix::zeros(rows, rows));
        let mut names = Vec::with_capacity(rows);
        for (i, mesh) in self.meshes.iter().enumerate() {
            let (what, key) = (format!("mesh {}", i + 1), format!("mesh.{}", i + 1));
            let (a, b) = (gear(&mesh.gears[0], &what, &key)?, gear(&mesh.gears[1], &what, &key)?);
            if a == b {
                let reason = format!("{what} meshes gear `{}` with itself", mesh.gears[0]);
                return Err(Error::field(format!("{key}.gears"), reason));
            }
            positive(format!("mesh.{}.stiffness", i + 1), mesh.stiffness)?;
            at_least_zero(format!("mesh.{}.damping", i + 1), mesh.damping)?;
            at_least_zero(format!("mesh.{}.stiffness_ratio", i + 1), mesh.stiffness_ratio)?;
            if let Some(b) = mesh.half_backlash {
                at_least_zero(format!("mesh.{}.half_backlash", i + 1), b)?;
            }
            kinematic[(i, a)] = self.gears[a].base_radius;
            kinematic[(i, b)] = -self.gears[b].base_radius;
            damping[(i, i)] = mesh.damping;
            names.push(format!("mesh {}-{}", mesh.gears[0], mesh.gears[1]));
        }
        for (k, shaft) in self.shafts.iter().enumerate() {
            let (i, what, key) = (self.meshes.len() + k, format!("shaft {}", k + 1), format!("shaft.{}", k + 1));
            let (a, b) = (gear(&shaft.gears[0], &what, &key)?, gear(&shaft.gears[1], &what, &key)?);
            if a == b {
                let reason = format!("{what} joins gear `{}` to itself", shaft.gears[0]);
                return Err(Error::field(format!("{key}.gears"), reason));
            }
            positive(format!("shaft.{}.stiffness", k + 1), shaft.stiffness)?;
            at_least_zero(format!("shaft.{}.damping", k + 1), shaft.damping)?;
            kinematic[(i, a)] = 1.0;
            kinematic[(i, b)] = -1.0;
            damping[(i, i)] = shaft.damping;
            stiffness[(i, i)] = shaft.stiffness;
            names.push(format!("shaft {}-{}", shaft.gears[0], shaft.gears[1]));
        }
        if let Some(g) = (0..count).find(|&g| kinematic.column(g).amax() == 0.0) {
            let name = &self.gears[g].name;
            return Err(Error::field(
                format!("gear.{name}"),
                format!("gear `{name}` is in no mesh or shaft: connect it or leave it out"),
            ));
        }
        // A connection between gears already joined closes a loop (union-find over the gears).
        let mut root: Vec<usize> = (0..count).collect();
        fn find(root: &mut [usize], g: usize) -> usize {
            let mut g = g;
            while root[g] != g {
                root[g] = root[root[g]];
                g = root[g];
            }
            g
        }
        for (i, row) in kinematic.row_iter().enumerate() {
            let ends: Vec<usize> = (0..count).filter(|&g| row[g] != 0.0).collect();
            let (a, b) = (find(&mut root, ends[0]), find(&mut root, ends[1]));
            if a == b {
                let (table, index) =
                    if i < self.meshes.len() { ("mesh", i + 1) } else { ("shaft", i + 1 - self.meshes.len()) };
                return Err(Error::field(
                    format!("{table}.{index}"),
                    format!(
                        "{table} {index} closes a loop of gears: a train must be a tree of gears (leave one connection of the loop out)"
                    ),
                ));
            }
            root[a] = b;
        }
        let inverse_inertia =
            DMatrix::from_diagonal(&DVector::from_iterator(count, self.gears.iter().map(|g| 1.0 / g.inertia)));
        let reduced = &kinematic * &inverse_inertia * kinematic.transpose();
        // A tree's B I^-1 B^T is positive definite; singular to rounding, the inertias and
        // radii lie too far apart for the train's matrices to mean anything.
        let loop_error = || {
            let inertias = self.gears.iter().map(|g| g.inertia);
            let (lo, hi) = inertias.fold((f64::INFINITY, 0.0f64), |(l, h), i| (l.min(i), h.max(i)));
            Error::Input(format!(
                "the gears' inertias ({lo:e} to {hi:e}) and base radii lie too far apart: the train's mass matrix is singular to rounding"
            ))
        };
        let cholesky = reduced.clone().cholesky().ok_or_else(loop_error)?;
        let mass = cholesky.inverse();
        let (smallest, largest) =
            cholesky.l().diagonal().iter().fold((f64::INFINITY, 0.0f64), |(s, l), d| (s.min(d.abs()), l.max(d.abs())));
        if smallest <= 1e-7 * largest {
            return Err(loop_error());
        }
        let mass = (&mass + mass.transpose()) * 0.5;
        let participation = &mass * &kinematic * &inverse_inertia;
        let torques = DVector::from_iterator(count, self.gears.iter().map(|g| g.mean_torque));
        let mean_force = &participation * torques;
        let mut harmonics = Vec::new();
        for (g, gear) in self.gears.iter().enumerate() {
            for h in &gear.harmonics {
                harmonics.push(Forcing {
                    order: h.order,
                    amplitude: participation.column(g) * h.amplitude,
                    phase: h.phase,
                });
            }
        }
        let mut clearances = Vec::with_capacity(self.meshes.len());
        for (i, mesh) in self.meshes.iter().enumerate() {
            let at = format!("mesh.{}", i + 1);
            let (drive, back) = contacts(mesh.half_backlash, mesh.drive_clearance, mesh.back_clearance, &at)?;
            let mut direction = DVector::zeros(rows);
            direction[i] = 1.0;
            clearances.push(TrainClearance {
                direction,
                stiffness: mesh.stiffness,
                stiffness_ratio: mesh.stiffness_ratio,
                drive,
                back,
                stages: mesh.stages.clone(),
            });
        }
        let train = Train { names, mass, damping, stiffness, mean_force, harmonics, omega, clearances };
        train.validate()?;
        Ok(Assembly { kinematic, train })
    }

    /// Sets one scalar by its key: `gear.NAME.inertia`, `gear.NAME.base_radius`,
    /// `gear.NAME.mean_torque`, `gear.NAME.harmonic.H.amplitude`, `mesh.I.stiffness`,
    /// `mesh.I.damping`, `mesh.I.stiffness_ratio`, `mesh.I.half_backlash` (both sides),
    /// `mesh.I.drive_clearance`, `mesh.I.back_clearance` (one side with contact),
    /// `shaft.I.stiffness`, `shaft.I.damping` (indices from 1). The caller assembles again.
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        *self.slot(key, true)? = value;
        Ok(())
    }

    /// One scalar by its key (those of [`Builder::set`]).
    pub fn get(&self, key: &str) -> Result<f64> {
        self.clone().slot(key, false).map(|v| *v)
    }

    /// The place a key names; `writing` turns a mesh's `half_backlash` into the two sides
    /// when one side is to be set (and the sides into `half_backlash` for both).
    fn slot(&mut self, key: &str, writing: bool) -> Result<&mut f64> {
        let parts: Vec<&str> = key.split('.').collect();
        let unknown = || {
            Error::Input(format!(
                "unknown key `{key}`: a built train takes gear.NAME.inertia, .base_radius, .mean_torque, \
                 .harmonic.H.amplitude; mesh.I.stiffness, .damping, .stiffness_ratio, .half_backlash, \
                 .drive_clearance, .back_clearance; shaft.I.stiffness, .damping; and omega"
            ))
        };
        let index = |text: &str, count: usize| super::index(key, text, count);
        Ok(match parts.as_slice() {
            ["gear", name, rest @ ..] => {
                let Some(g) = self.gears.iter_mut().find(|g| g.name == *name) else {
                    return Err(Error::Input(format!("`{key}`: no gear is named `{name}`")));
                };
                match rest {
                    ["inertia"] => &mut g.inertia,
                    ["base_radius"] => &mut g.base_radius,
                    ["mean_torque"] => &mut g.mean_torque,
                    ["harmonic", h, "amplitude"] => {
                        let h = index(h, g.harmonics.len())?;
                        &mut g.harmonics[h].amplitude
                    }
                    _ => return Err(unknown()),
                }
            }
            ["mesh", i, field] => {
                let i = index(i, self.meshes.len())?;
                let m = &mut self.meshes[i];
                match *field {
                    "stiffness" => &mut m.stiffness,
                    "damping" => &mut m.damping,
                    "stiffness_ratio" => &mut m.stiffness_ratio,
                    "half_backlash" => {
                        if writing {
                            (m.drive_clearance, m.back_clearance) = (None, None);
                            m.half_backlash.get_or_insert(0.0)
                        } else {
                            m.half_backlash.as_mut().ok_or_else(|| {
                                Error::Input(format!(
                                    "`{key}`: the mesh's sides have clearances apart: read mesh.{}.drive_clearance \
                                     and .back_clearance",
                                    i + 1
                                ))
                            })?
                        }
                    }
                    side @ ("drive_clearance" | "back_clearance") => {
                        if let Some(b) = m.half_backlash.filter(|_| writing) {
                            m.half_backlash = None;
                            (m.drive_clearance, m.back_clearance) =
                                (Some(ContactValue::At(b)), Some(ContactValue::At(b)));
                        }
                        let value =
                            if side == "drive_clearance" { &mut m.drive_clearance } else { &mut m.back_clearance };
                        match (value, m.half_backlash.as_mut()) {
                            (Some(ContactValue::At(b)), _) => b,
                            (None, Some(b)) => b,
                            _ => {
                                return Err(Error::Input(format!(
                                    "`{key}`: that side has no contact (\"none\"); give it one in the preset"
                                )))
                            }
                        }
                    }
                    _ => return Err(unknown()),
                }
            }
            ["shaft", i, field] => {
                let i = index(i, self.shafts.len())?;
                let s = &mut self.shafts[i];
                match *field {
                    "stiffness" => &mut s.stiffness,
                    "damping" => &mut s.damping,
                    _ => return Err(unknown()),
                }
            }
            _ => return Err(unknown()),
        })
    }
}
