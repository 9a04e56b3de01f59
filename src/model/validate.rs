//! Checking a model: every parameter in its allowed range, and the parts consistent with each
//! other.

use super::parameters::{MAX_SCALE, MAX_SIZE};
use super::{Allowed, ContactStage, MeshStiffness, Model, Side, MAX_MESH_ORDER, MAX_ORDER, MAX_STAGES};
use crate::error::{Error, Result};

impl Model {
    /// Checks every parameter; the error names the field and its allowed range, or, where
    /// several are wrong, each of them.
    pub fn validate(&self) -> Result<()> {
        let mut problems = self.problems();
        match problems.len() {
            0 => Ok(()),
            1 => Err(problems.remove(0)),
            n => {
                let each: Vec<String> = problems.iter().map(|e| e.to_string()).collect();
                Err(Error::Input(format!("the model has {n} problems: {}", each.join("; "))))
            }
        }
    }

    /// Every field that is wrong, each as its own error.
    pub fn problems(&self) -> Vec<Error> {
        let mut out = Vec::new();
        if let Err(e) = self.check_fields(&mut out) {
            out.push(e);
        }
        out
    }

    /// Checks each field, pushing what is wrong; an error that makes the rest meaningless
    /// (too many stages) is returned.
    fn check_fields(&self, out: &mut Vec<Error>) -> Result<()> {
        let problems = std::cell::RefCell::new(Vec::new());
        let check = |field: &str, value: f64, allowed: Allowed| -> Result<()> {
            if !allowed.admits(value) {
                problems.borrow_mut().push(Error::Parameter {
                    field: field.into(),
                    value,
                    allowed: allowed.describe(),
                });
            }
            Ok(())
        };
        check("inertia", self.inertia, Allowed::Positive)?;
        check("stiffness", self.stiffness, Allowed::Positive)?;
        check("damping", self.damping, Allowed::NonNegative)?;
        check("stiffness_ratio", self.stiffness_ratio, Allowed::NonNegative)?;
        check("drive_clearance", self.drive_clearance, Allowed::Size)?;
        check("back_clearance", self.back_clearance, Allowed::Size)?;
        check("mean_force", self.mean_force, Allowed::Finite)?;
        check("omega", self.omega, Allowed::Positive)?;
        check("mesh_order", self.mesh_order as f64, Allowed::Count(1.0, MAX_MESH_ORDER as f64))?;
        let order = |field: String, order: u32| check(&field, order as f64, Allowed::Count(1.0, MAX_ORDER as f64));
        for (i, h) in self.harmonics.iter().enumerate() {
            check(&format!("harmonics[{i}].amplitude"), h.amplitude, Allowed::Finite)?;
            check(&format!("harmonics[{i}].phase"), h.phase, Allowed::Finite)?;
            order(format!("harmonics[{i}].order"), h.order)?;
        }
        for (i, e) in self.transmission_error.iter().enumerate() {
            check(&format!("te_harmonics[{i}].amplitude"), e.amplitude, Allowed::Finite)?;
            check(&format!("te_harmonics[{i}].phase"), e.phase, Allowed::Finite)?;
            order(format!("te_harmonics[{i}].order"), e.order)?;
        }
        for side in [Side::Drive, Side::Back] {
            let clearance = match side {
                Side::Drive => self.drive_clearance,
                Side::Back => self.back_clearance,
            };
            let mut ats: Vec<(usize, &ContactStage)> =
                self.stages.iter().enumerate().filter(|(_, s)| s.side == side).collect();
            if ats.len() > MAX_STAGES {
                return Err(Error::Input(format!(
                    "stages: {} on the {side:?} side; at most {MAX_STAGES} a side",
                    ats.len()
                )));
            }
            ats.sort_by(|a, b| a.1.at.total_cmp(&b.1.at));
            let mut previous = clearance;
            for (i, stage) in ats {
                check(&format!("stages[{i}].stiffness"), stage.stiffness, Allowed::NonNegative)?;
                if !(stage.at.is_finite() && stage.at > previous && stage.at <= MAX_SIZE) {
                    problems.borrow_mut().push(Error::Parameter {
                        field: format!("stages[{i}].at"),
                        value: stage.at,
                        allowed: format!(
                            "beyond the {} clearance and any nearer stage (> {previous:?}), at most {MAX_SIZE:e}",
                            if side == Side::Drive { "drive" } else { "back" }
                        ),
                    });
                }
                previous = stage.at;
            }
        }
        match &self.mesh {
            MeshStiffness::Constant => {}
            MeshStiffness::Fourier(terms) => {
                for (i, t) in terms.iter().enumerate() {
                    check(&format!("mesh_harmonics[{i}].amplitude"), t.amplitude, Allowed::Finite)?;
                    check(&format!("mesh_harmonics[{i}].phase"), t.phase, Allowed::Finite)?;
                    order(format!("mesh_harmonics[{i}].order"), t.order)?;
                }
                let total: f64 = terms.iter().map(|t| t.amplitude.abs()).sum();
                if total >= 1.0 {
                    problems.borrow_mut().push(Error::Input(format!(
                        "mesh_harmonics: the amplitudes add up to {total:?}; k(t) = 1 + sum kappa_n cos(..) stays positive only when they add up to less than 1"
                    )));
                }
            }
            MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => {
                check("contact_ratio", *contact_ratio, Allowed::Between(1.0, 2.0))?;
                check("mesh_stiffness_ratio", *stiffness_ratio, Allowed::Positive)?;
            }
        }
        out.extend(problems.into_inner());
        // The scale only means something once every field is in range (it divides by K/I).
        if out.is_empty() {
            self.check_scale()?;
        }
        Ok(())
    }

    /// The model's lengths within [1e-100, 1e100]: the parameters may each be allowed and
    /// still make them overflow the squares of the solvers (|Fm| = 1e100 with K/I = 1e-60),
    /// or make the forcing's scale, every tolerance's unit, underflow them.
    fn check_scale(&self) -> Result<()> {
        let forced = self.forced_scale();
        let scale = self.breakpoint_reach().max(forced);
        let allowed = |x: f64| x == 0.0 || (1.0 / MAX_SCALE..=MAX_SCALE).contains(&x);
        if allowed(scale) && allowed(forced) {
            return Ok(());
        }
        let (what, value) = if allowed(scale) {
            ("the forcing's displacement scale (the largest of |Fm| / (K/I), the sum of |Fp| / (K/I) and of the transmission error's amplitudes; every tolerance is relative to it)", forced)
        } else {
            ("the model's largest length (the largest of the clearances, the stage breakpoints, |Fm| / (K/I), the sum of |Fp| / (K/I) and of the transmission error's amplitudes)", scale)
        };
        Err(Error::Input(format!(
            "{what} is {}; allowed from {:e} to {MAX_SCALE:e} (or 0)",
            crate::error::number(value),
            1.0 / MAX_SCALE
        )))
    }

    /// Refuses an initial state (d, d') with a component beyond [`MAX_SIZE`] (or not finite);
    /// `what` names it in the message.
    pub fn check_state(&self, state: super::State, what: &str) -> Result<()> {
        for (name, x) in [("d", state[0]), ("v", state[1])] {
            if !(x.is_finite() && x.abs() <= MAX_SIZE) {
                return Err(Error::Input(format!(
                    "{what} {name} = {x:?} is out of range: allowed from {:e} to {MAX_SIZE:e}",
                    -MAX_SIZE
                )));
            }
        }
        Ok(())
    }
}
