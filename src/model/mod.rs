//! The gear-pair model with backlash (Farshidianfar et al. 2008, eqs. 1-10), generalised as
//! the paper formulates it before its eq. 10 and as Kahraman & Singh (JSV 142, 1990) solve it:
//!
//! `d'' + (C/I) d' + (K/I) k(t) fs(d - e(t)) = Fm + sum_j Fp_j sin(j w t + phi_j)`
//!
//! with fs continuous and piecewise linear (asymmetric clearance, further contact stages),
//! a mesh stiffness k(t) and a static transmission error e(t), both of mesh period T / z.
//! Eq. 10 is the special case k = 1, e = 0 and one symmetric clearance.

mod file;
mod mesh;
mod parameters;
mod restoring;
mod scales;
mod syntax;
mod validate;

use crate::error::{number, Error, Result};
pub use mesh::{cosine_series, CosineTerm, MeshClock, MeshPhase, MeshStiffness};
pub use parameters::{
    parameter, Allowed, Parameter, DEFAULT_CONTACT_RATIO, MAX_MESH_ORDER, MAX_ORDER, MAX_OSCILLATIONS,
    MAX_OSCILLATIONS_PER_PERIOD, MAX_RATE, MAX_SCALE, MAX_SIZE, MAX_STAGES, MIN_RATE, PARAMETERS,
};
pub use restoring::{Restoring, Zone};
use serde::{Deserialize, Serialize};
pub use syntax::parse_state;

/// A phase as read (a file, the command line): itself within [-pi, pi], else reduced to
/// (-pi, pi] once, through the sine and cosine, whose argument reduction is exact to the
/// last bit (a phase of 1e100 added to j w t would otherwise swamp it: the motion lost).
pub(crate) fn reduce_phase(phase: f64) -> f64 {
    if !phase.is_finite() || phase.abs() <= std::f64::consts::PI {
        return phase;
    }
    let (sin, cos) = phase.sin_cos();
    sin.atan2(cos)
}

/// Reads a phase and reduces it ([`reduce_phase`]).
pub(crate) fn read_phase<'de, D: serde::Deserializer<'de>>(reader: D) -> std::result::Result<f64, D::Error> {
    <f64 as serde::Deserialize>::deserialize(reader).map(reduce_phase)
}

/// One engine-order harmonic of the excitation: `Fp_j sin(j w t + phi_j)` (eqs. 3-4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// j, the engine order (a positive integer multiple of w).
    pub order: u32,
    /// Fp_j, the effective amplitude (torque over inertia).
    pub amplitude: f64,
    /// phi_j, the phase in radians (reduced to (-pi, pi] when read).
    #[serde(default, deserialize_with = "read_phase")]
    pub phase: f64,
}

/// A side of the clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// u > b+: the driving flanks in contact.
    Drive,
    /// u < -b-: the back flanks in contact.
    Back,
}

/// A further contact stage (a clutch damper's spring sets): beyond |u| = `at` on `side`, fs
/// has slope `stiffness` (relative to K).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactStage {
    /// The side of the clearance the stage is on.
    pub side: Side,
    /// Where the stage begins, measured from 0 (beyond that side's clearance).
    pub at: f64,
    /// The stage's slope of fs, relative to K.
    pub stiffness: f64,
}

/// Which coordinate the viscous mesh damping acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum DampingOn {
    /// d' (the paper's eq. 10): C d'.
    #[default]
    #[serde(rename = "d")]
    Displacement,
    /// u' = d' - e'(t), the dynamic transmission error's rate (Kahraman & Singh, JSV 142,
    /// 1990, write their equation in u): C (d' - e'), so the transmission error also drives
    /// through the damper, C e'(t).
    #[serde(rename = "u")]
    Transmission,
}

/// The parameters of the single-DOF relative-displacement equation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "file::ModelFile", into = "file::ModelFile")]
pub struct Model {
    /// I, the effective torsional inertia I1 I2 / (I1 + I2).
    pub inertia: f64,
    /// K, the mesh stiffness of first contact (the outer stage).
    pub stiffness: f64,
    /// C, the viscous mesh damping.
    pub damping: f64,
    /// alpha, the inner-stage stiffness as a fraction of K (1 = linear, 0 = free play).
    pub stiffness_ratio: f64,
    /// b+, the clearance on the drive side: contact when d - e > b+.
    pub drive_clearance: f64,
    /// b-, the clearance on the back side: contact when d - e < -b-.
    pub back_clearance: f64,
    /// Further contact stages beyond the clearances.
    pub stages: Vec<ContactStage>,
    /// Fm, the effective mean torque Tm / I.
    pub mean_force: f64,
    /// The excitation harmonics.
    pub harmonics: Vec<Harmonic>,
    /// w, the excitation (firing) frequency in rad/s.
    pub omega: f64,
    /// z, mesh cycles per excitation period.
    pub mesh_order: u32,
    /// k(t).
    pub mesh: MeshStiffness,
    /// e(t) = sum_n e_n cos(n z w t + psi_n), in the units of d.
    pub transmission_error: Vec<CosineTerm>,
    /// The coordinate the damping C acts on: d (default) or u = d - e(t).
    pub damping_on: DampingOn,
}

/// The state (d, d') of the relative coordinate.
pub type State = [f64; 2];

impl Default for Model {
    /// The paper's Table 1 with b = 1 (see `presets/table1_b1.toml`).
    fn default() -> Self {
        Model {
            inertia: 1.0,
            stiffness: 1.0,
            damping: 0.05,
            stiffness_ratio: 0.25,
            drive_clearance: 1.0,
            back_clearance: 1.0,
            stages: Vec::new(),
            mean_force: 0.005,
            harmonics: vec![Harmonic { order: 1, amplitude: 0.03, phase: 0.0 }],
            omega: 0.8,
            mesh_order: 1,
            mesh: MeshStiffness::Constant,
            transmission_error: Vec::new(),
            damping_on: DampingOn::Displacement,
        }
    }
}

impl Model {
    /// The effective model from the two gear inertias (eqs. 1-4):
    /// I = I1 I2 / (I1 + I2), Fm = Tm / I, Fp_j = Tp_j / I1.
    #[allow(clippy::too_many_arguments)]
    pub fn from_gears(
        inertia_1: f64,
        inertia_2: f64,
        stiffness: f64,
        damping: f64,
        stiffness_ratio: f64,
        half_backlash: f64,
        mean_torque: f64,
        torque_harmonics: &[Harmonic],
        omega: f64,
    ) -> Result<Model> {
        for (field, value) in [("I1", inertia_1), ("I2", inertia_2)] {
            if !Allowed::Positive.admits(value) {
                return Err(Error::Parameter { field: field.into(), value, allowed: Allowed::Positive.describe() });
            }
        }
        let inertia = inertia_1 * inertia_2 / (inertia_1 + inertia_2);
        let model = Model {
            inertia,
            stiffness,
            damping,
            stiffness_ratio,
            mean_force: mean_torque / inertia,
            harmonics: torque_harmonics.iter().map(|h| Harmonic { amplitude: h.amplitude / inertia_1, ..*h }).collect(),
            omega,
            ..Model::default()
        }
        .with_half_backlash(half_backlash);
        model.validate()?;
        Ok(model)
    }

    /// The same model with both clearances set to `b`.
    pub fn with_half_backlash(self, b: f64) -> Model {
        Model { drive_clearance: b, back_clearance: b, ..self }
    }

    /// Sets one parameter by key or by the paper's symbol (`--set KEY=VALUE`). The value is
    /// checked first: a refused value leaves the model as it was.
    ///
    /// ```
    /// use backlash::Model;
    /// let mut model = Model::default();
    /// model.set("b", 0.1).unwrap();
    /// assert_eq!(model.get("half_backlash").unwrap(), 0.1);
    /// assert_eq!(model.get("b+").unwrap(), 0.1);
    /// assert!(model.set("damping", -1.0).is_err());
    /// assert_eq!(model.damping, 0.05, "unchanged after a refused value");
    /// ```
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        let mut next = self.clone();
        next.assign(key, value)?;
        next.validate()?;
        *self = next;
        Ok(())
    }

    /// Sets one parameter as [`Model::set`] does, checking the value against its own range
    /// only: the model as a whole is checked once its every change is made (the command
    /// line applies a preset, then each flag, then [`Model::validate`], so the order of the
    /// flags never changes what a valid model means).
    pub fn assign(&mut self, key: &str, value: f64) -> Result<()> {
        let p = parameter(key)?;
        if !p.allowed.admits(value) {
            return Err(Error::Parameter { field: p.key.into(), value, allowed: p.allowed.describe() });
        }
        let mut next = self.clone();
        match p.key {
            "inertia" => next.inertia = value,
            "stiffness" => next.stiffness = value,
            "damping" => next.damping = value,
            "stiffness_ratio" => next.stiffness_ratio = value,
            "half_backlash" => {
                next.drive_clearance = value;
                next.back_clearance = value;
            }
            "drive_clearance" => next.drive_clearance = value,
            "back_clearance" => next.back_clearance = value,
            "mean_force" => next.mean_force = value,
            "omega" => next.omega = value,
            "amplitude" => match next.harmonics.first_mut() {
                Some(h) => h.amplitude = value,
                None => next.harmonics.push(Harmonic { order: 1, amplitude: value, phase: 0.0 }),
            },
            "mesh_order" => next.mesh_order = value as u32,
            "contact_ratio" | "mesh_stiffness_ratio" => {
                let (eps, r) = match next.mesh {
                    MeshStiffness::Constant => (DEFAULT_CONTACT_RATIO, 1.0),
                    MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => (contact_ratio, stiffness_ratio),
                    MeshStiffness::Fourier(_) => {
                        return Err(Error::Input(format!(
                            "`{}`: the mesh stiffness is a Fourier series (mesh harmonics); a rectangular k(t) replaces it only when they are removed",
                            p.key
                        )))
                    }
                };
                next.mesh = if p.key == "contact_ratio" {
                    MeshStiffness::Rectangular { contact_ratio: value, stiffness_ratio: r }
                } else {
                    MeshStiffness::Rectangular { contact_ratio: eps, stiffness_ratio: value }
                };
            }
            other => return Err(Error::Input(format!("parameter `{other}` has no setter"))),
        }
        *self = next;
        Ok(())
    }

    /// Reads one parameter by the keys [`Model::set`] takes; a key that does not apply (the
    /// contact ratio of a constant k, one b for an asymmetric clearance) is an error.
    pub fn get(&self, key: &str) -> Result<f64> {
        let p = parameter(key)?;
        Ok(match p.key {
            "inertia" => self.inertia,
            "stiffness" => self.stiffness,
            "damping" => self.damping,
            "stiffness_ratio" => self.stiffness_ratio,
            "half_backlash" => {
                if self.drive_clearance != self.back_clearance {
                    return Err(Error::Input(format!(
                        "the clearance is asymmetric (b+ = {:?}, b- = {:?}): read drive_clearance and back_clearance",
                        self.drive_clearance, self.back_clearance
                    )));
                }
                self.drive_clearance
            }
            "drive_clearance" => self.drive_clearance,
            "back_clearance" => self.back_clearance,
            "mean_force" => self.mean_force,
            "omega" => self.omega,
            "amplitude" => self.harmonics.first().map_or(0.0, |h| h.amplitude),
            "mesh_order" => self.mesh_order as f64,
            "contact_ratio" | "mesh_stiffness_ratio" => match self.mesh {
                MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => {
                    if p.key == "contact_ratio" {
                        contact_ratio
                    } else {
                        stiffness_ratio
                    }
                }
                _ => return Err(Error::Input(format!("`{}` applies to a rectangular mesh stiffness only", p.key))),
            },
            other => return Err(Error::Input(format!("parameter `{other}` has no getter"))),
        })
    }

    /// C / I.
    pub fn damping_per_inertia(&self) -> f64 {
        self.damping / self.inertia
    }

    /// K / I.
    pub fn stiffness_per_inertia(&self) -> f64 {
        self.stiffness / self.inertia
    }

    /// The excitation period T = 2 pi / w.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// The mesh period T / z of k(t) and e(t).
    pub fn mesh_period(&self) -> f64 {
        self.period() / self.mesh_order as f64
    }

    /// The mesh frequency z w.
    pub fn mesh_frequency(&self) -> f64 {
        self.mesh_order as f64 * self.omega
    }

    /// True where the restoring force is linear: one slope everywhere.
    pub fn is_linear(&self) -> bool {
        let fs = self.restoring_function();
        fs.slopes.iter().all(|&s| s == fs.slopes[0])
    }

    /// True for the paper's eq. 10: one symmetric clearance, k = 1 and e = 0.
    pub fn is_classic(&self) -> bool {
        self.is_symmetric() && self.mesh == MeshStiffness::Constant && self.transmission_error.is_empty()
    }

    /// fs is odd: equal clearances and mirrored stages.
    pub fn is_symmetric(&self) -> bool {
        let fs = self.restoring_function();
        let n = fs.knots.len();
        (0..n).all(|i| fs.knots[i] == -fs.knots[n - 1 - i]) && (0..=n).all(|i| fs.slopes[i] == fs.slopes[n - i])
    }

    /// fs compiled into its linear regions.
    pub fn restoring_function(&self) -> Restoring {
        Restoring::new(self)
    }

    /// The restoring function fs(u), u = d - e (eq. 9 and its generalisation). Solvers in
    /// loops compile [`Model::restoring_function`] once instead.
    pub fn restoring(&self, u: f64) -> f64 {
        if self.stages.is_empty() {
            // No allocation for the common case of one clearance.
            let a = self.stiffness_ratio;
            let (bp, bm) = (self.drive_clearance, self.back_clearance);
            return if u > bp {
                u - (1.0 - a) * bp
            } else if u < -bm {
                u + (1.0 - a) * bm
            } else {
                a * u
            };
        }
        self.restoring_function().value(u)
    }

    /// The slope of fs at u (a step function).
    pub fn restoring_slope(&self, u: f64) -> f64 {
        if self.stages.is_empty() {
            return if u > self.drive_clearance || u < -self.back_clearance { 1.0 } else { self.stiffness_ratio };
        }
        self.restoring_function().slope(u)
    }

    /// The excitation F(t) = Fm + sum_j Fp_j sin(j w t + phi_j), with (C/I) e'(t) where the
    /// damping acts on u ([`Model::excitation`]).
    pub fn force(&self, t: f64) -> f64 {
        // The terms as they come, not collected: the integrator asks at every step.
        self.mean_force
            + self
                .excitation_terms()
                .map(|h| h.amplitude * (h.order as f64 * self.omega * t + h.phase).sin())
                .sum::<f64>()
    }

    /// Every sinusoidal force term as a harmonic of w: the excitation's harmonics and, where
    /// the damping acts on u = d - e, the transmission error's drive through the damper,
    /// (C/I) e'(t) = sum_n -(C/I) e_n n z w sin(n z w t + psi_n). Every method's forcing.
    pub fn excitation(&self) -> Vec<Harmonic> {
        self.excitation_terms().collect()
    }

    /// [`Model::excitation`]'s terms, one at a time.
    fn excitation_terms(&self) -> impl Iterator<Item = Harmonic> + '_ {
        let through_damper = self.damping_on == DampingOn::Transmission && self.damping != 0.0;
        let c = self.damping_per_inertia();
        let drive =
            self.transmission_error.iter().filter(move |e| through_damper && e.amplitude != 0.0).map(move |e| {
                let order = e.order * self.mesh_order;
                Harmonic { order, amplitude: -c * e.amplitude * order as f64 * self.omega, phase: e.phase }
            });
        self.harmonics.iter().copied().chain(drive)
    }

    /// The mesh stiffness k(t) relative to K.
    pub fn mesh_stiffness(&self, t: f64) -> f64 {
        match &self.mesh {
            MeshStiffness::Constant => 1.0,
            MeshStiffness::Fourier(terms) => 1.0 + cosine_series(terms, self.mesh_frequency(), t)[0],
            MeshStiffness::Rectangular { .. } => {
                let clock = MeshClock { period: self.mesh_period(), duty: self.mesh.duty() };
                let (double, single) = self.mesh.levels();
                match clock.phase_after(t).0 {
                    MeshPhase::Double => double,
                    MeshPhase::Single => single,
                }
            }
        }
    }

    /// k at excitation phase theta = w t (a sample of one excitation period does not depend
    /// on w at a fixed phase).
    pub fn mesh_stiffness_at_phase(&self, theta: f64) -> f64 {
        match &self.mesh {
            MeshStiffness::Constant => 1.0,
            MeshStiffness::Fourier(terms) => 1.0 + cosine_series(terms, self.mesh_order as f64, theta)[0],
            MeshStiffness::Rectangular { .. } => {
                let cycles = self.mesh_order as f64 * theta / std::f64::consts::TAU;
                let (double, single) = self.mesh.levels();
                if cycles - cycles.floor() < self.mesh.duty() {
                    double
                } else {
                    single
                }
            }
        }
    }

    /// e at excitation phase theta = w t.
    pub fn transmission_error_at_phase(&self, theta: f64) -> f64 {
        cosine_series(&self.transmission_error, self.mesh_order as f64, theta)[0]
    }

    /// The static transmission error e(t) with e' and e''.
    pub fn transmission_error_at(&self, t: f64) -> [f64; 3] {
        cosine_series(&self.transmission_error, self.mesh_frequency(), t)
    }

    /// d'' from the equation of motion at (t, d, d').
    pub fn acceleration(&self, t: f64, state: State) -> f64 {
        let e = self.transmission_error_at(t)[0];
        self.force(t)
            - self.damping_per_inertia() * state[1]
            - self.stiffness_per_inertia() * self.mesh_stiffness(t) * self.restoring(state[0] - e)
    }

    /// Stage natural frequency sqrt(alpha K / I) inside the clearance.
    pub fn inner_natural_frequency(&self) -> f64 {
        (self.stiffness_ratio * self.stiffness_per_inertia()).sqrt()
    }

    /// Stage natural frequency sqrt(K / I) in tooth contact.
    pub fn outer_natural_frequency(&self) -> f64 {
        self.stiffness_per_inertia().sqrt()
    }

    /// C / (2 sqrt(alpha K I)); infinite where alpha = 0 and C > 0.
    pub fn inner_damping_ratio(&self) -> f64 {
        let root = (self.stiffness_ratio * self.stiffness * self.inertia).sqrt();
        if root == 0.0 {
            if self.damping == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            self.damping / (2.0 * root)
        }
    }

    /// C / (2 sqrt(K I)).
    pub fn outer_damping_ratio(&self) -> f64 {
        self.damping / (2.0 * (self.stiffness * self.inertia).sqrt())
    }

    /// Oscillations of the fastest frequency in `span` of time: what a time-domain run costs.
    pub fn oscillations(&self, span: f64) -> f64 {
        span * self.fastest_frequency() / std::f64::consts::TAU
    }

    /// Refuses a time-domain run over `span` that would take more than [`MAX_OSCILLATIONS`]
    /// oscillations of the fastest frequency, or a model with more than
    /// [`MAX_OSCILLATIONS_PER_PERIOD`] of them per excitation period, before any work starts;
    /// `what` names the run in the message.
    pub fn check_run(&self, span: f64, what: &str) -> Result<()> {
        let per_period = self.oscillations(self.period());
        if per_period.is_nan() || per_period > MAX_OSCILLATIONS_PER_PERIOD {
            return Err(Error::Input(format!(
                "the fastest frequency ({} rad/s) makes {} oscillations per excitation period (w = {}); at most {MAX_OSCILLATIONS_PER_PERIOD:.0e}: raise w or lower K/I or a stage stiffness",
                number(self.fastest_frequency()),
                number(per_period),
                number(self.omega)
            )));
        }
        let total = self.oscillations(span);
        if total.is_nan() || total > MAX_OSCILLATIONS {
            return Err(Error::Input(format!(
                "{what} spans {} excitation periods, {} oscillations of the fastest frequency; at most {MAX_OSCILLATIONS:.0e} in one run",
                number(span / self.period()),
                number(total)
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_field() {
        let mut model = Model::default();
        let err = model.set("K", -1.0).unwrap_err();
        assert!(err.to_string().contains("stiffness"), "{err}");
        assert!(model.set("nonsense", 1.0).unwrap_err().to_string().contains("valid keys"));
        model.stiffness = 1.0;
        model.omega = f64::NAN;
        assert!(model.validate().is_err());
    }

    #[test]
    fn gears_map_to_effective_values() {
        let h = [Harmonic { order: 2, amplitude: 0.6, phase: 0.1 }];
        let m = Model::from_gears(2.0, 2.0, 1.0, 0.1, 0.5, 1.0, 0.05, &h, 1.0).unwrap();
        assert_eq!(m.inertia, 1.0);
        assert!((m.mean_force - 0.05).abs() < 1e-15);
        assert!((m.harmonics[0].amplitude - 0.3).abs() < 1e-15);
    }

    #[test]
    fn keys_set_and_get_the_generalised_model() {
        let mut m = Model::default();
        m.set("b+", 0.2).unwrap();
        assert!(m.get("b").is_err(), "asymmetric: no single b");
        assert_eq!((m.get("drive_clearance").unwrap(), m.get("b-").unwrap()), (0.2, 1.0));
        m.set("b", 0.3).unwrap();
        assert_eq!((m.drive_clearance, m.back_clearance), (0.3, 0.3));
        assert!(m.get("eps").is_err());
        m.set("eps", 1.6).unwrap();
        m.set("r", 1.5).unwrap();
        assert_eq!(m.mesh, MeshStiffness::Rectangular { contact_ratio: 1.6, stiffness_ratio: 1.5 });
        for bad in [1.0, 2.0, 0.5] {
            let e = m.set("contact_ratio", bad).unwrap_err().to_string();
            assert!(e.contains("strictly between 1 and 2"), "{e}");
        }
        assert!(m.set("z", 2.5).unwrap_err().to_string().contains("integer"));
        m.set("z", 3.0).unwrap();
        assert_eq!(m.mesh_order, 3);
        // A stage inside its clearance means nothing.
        let bad = Model { stages: vec![ContactStage { side: Side::Drive, at: 0.1, stiffness: 2.0 }], ..m.clone() };
        assert!(bad.validate().unwrap_err().to_string().contains("stages[0].at"));
    }

    #[test]
    fn the_acceleration_takes_k_and_e() {
        let m = Model {
            mesh: MeshStiffness::Fourier(vec![CosineTerm { order: 1, amplitude: 0.2, phase: 0.0 }]),
            transmission_error: vec![CosineTerm { order: 2, amplitude: 0.05, phase: 0.3 }],
            ..Model::default().with_half_backlash(0.1)
        };
        let t = 0.7;
        let k = 1.0 + 0.2 * (m.omega * t).cos();
        let e = 0.05 * (2.0 * m.omega * t + 0.3).cos();
        let d = 0.4;
        let fs = (d - e) - (1.0 - 0.25) * 0.1;
        let want = m.force(t) - 0.05 * 0.2 - k * fs;
        assert!((m.acceleration(t, [d, 0.2]) - want).abs() < 1e-15);
        assert!(m.is_symmetric() && !m.is_classic());
    }
}
