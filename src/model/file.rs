//! The model as presets write it: `half_backlash` or the two clearances, the rectangular
//! mesh stiffness as two numbers, and tables of stages and harmonics.

use super::{ContactStage, CosineTerm, DampingOn, Harmonic, MeshStiffness, Model};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModelFile {
    inertia: f64,
    stiffness: f64,
    damping: f64,
    stiffness_ratio: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    half_backlash: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    drive_clearance: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    back_clearance: Option<f64>,
    mean_force: f64,
    omega: f64,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    mesh_order: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    contact_ratio: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mesh_stiffness_ratio: Option<f64>,
    #[serde(default)]
    harmonics: Vec<Harmonic>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    stages: Vec<ContactStage>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    mesh_harmonics: Vec<CosineTerm>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    te_harmonics: Vec<CosineTerm>,
    #[serde(default, skip_serializing_if = "is_default")]
    damping_on: DampingOn,
}

fn is_default(x: &DampingOn) -> bool {
    *x == DampingOn::default()
}

fn one() -> u32 {
    1
}

fn is_one(x: &u32) -> bool {
    *x == 1
}

impl TryFrom<ModelFile> for Model {
    type Error = String;

    fn try_from(f: ModelFile) -> Result<Model, String> {
        let (drive_clearance, back_clearance) = match (f.half_backlash, f.drive_clearance, f.back_clearance) {
            (Some(b), None, None) => (b, b),
            (None, Some(drive), Some(back)) => (drive, back),
            (Some(_), _, _) => {
                return Err("give `half_backlash` or `drive_clearance` and `back_clearance`, not both".into())
            }
            (None, None, None) => {
                return Err("missing `half_backlash` (or `drive_clearance` and `back_clearance`)".into())
            }
            _ => return Err("`drive_clearance` and `back_clearance` go together (or give `half_backlash`)".into()),
        };
        let mesh = match (f.contact_ratio, f.mesh_stiffness_ratio, f.mesh_harmonics.is_empty()) {
            (None, None, true) => MeshStiffness::Constant,
            (None, None, false) => MeshStiffness::Fourier(f.mesh_harmonics),
            (Some(contact_ratio), Some(stiffness_ratio), true) => {
                MeshStiffness::Rectangular { contact_ratio, stiffness_ratio }
            }
            (_, _, false) => {
                return Err("the mesh stiffness is either rectangular (`contact_ratio`, `mesh_stiffness_ratio`) or a Fourier series (`mesh_harmonics`), not both".into())
            }
            _ => return Err("a rectangular mesh stiffness needs both `contact_ratio` and `mesh_stiffness_ratio`".into()),
        };
        Ok(Model {
            inertia: f.inertia,
            stiffness: f.stiffness,
            damping: f.damping,
            stiffness_ratio: f.stiffness_ratio,
            drive_clearance,
            back_clearance,
            stages: f.stages,
            mean_force: f.mean_force,
            harmonics: f.harmonics,
            omega: f.omega,
            mesh_order: f.mesh_order,
            mesh,
            transmission_error: f.te_harmonics,
            damping_on: f.damping_on,
        })
    }
}

impl From<Model> for ModelFile {
    fn from(m: Model) -> ModelFile {
        let symmetric = m.drive_clearance == m.back_clearance;
        let (contact_ratio, mesh_stiffness_ratio, mesh_harmonics) = match m.mesh {
            MeshStiffness::Constant => (None, None, Vec::new()),
            MeshStiffness::Fourier(terms) => (None, None, terms),
            MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => {
                (Some(contact_ratio), Some(stiffness_ratio), Vec::new())
            }
        };
        ModelFile {
            inertia: m.inertia,
            stiffness: m.stiffness,
            damping: m.damping,
            stiffness_ratio: m.stiffness_ratio,
            half_backlash: symmetric.then_some(m.drive_clearance),
            drive_clearance: (!symmetric).then_some(m.drive_clearance),
            back_clearance: (!symmetric).then_some(m.back_clearance),
            mean_force: m.mean_force,
            omega: m.omega,
            mesh_order: m.mesh_order,
            contact_ratio,
            mesh_stiffness_ratio,
            harmonics: m.harmonics,
            stages: m.stages,
            mesh_harmonics,
            te_harmonics: m.transmission_error,
            damping_on: m.damping_on,
        }
    }
}
