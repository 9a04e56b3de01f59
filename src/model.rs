//! The gear-pair model with backlash (Farshidianfar et al. 2008, eqs. 1-10):
//!
//! `I d'' + C d' + K fs(d) = I (Fm + sum_j Fp_j sin(j w t + phi_j))`, divided through by I.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// One engine-order harmonic of the excitation: `Fp_j sin(j w t + phi_j)` (eqs. 3-4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// j, the engine order (a positive integer multiple of w).
    pub order: u32,
    /// Fp_j, the effective amplitude (torque over inertia).
    pub amplitude: f64,
    /// phi_j, the phase in radians.
    #[serde(default)]
    pub phase: f64,
}

/// The parameters of the single-DOF relative-displacement equation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// I, the effective torsional inertia I1 I2 / (I1 + I2).
    pub inertia: f64,
    /// K, the mesh stiffness of the outer (tooth contact) stage.
    pub stiffness: f64,
    /// C, the viscous mesh damping.
    pub damping: f64,
    /// alpha, the inner-stage stiffness as a fraction of K (1 = linear, 0 = free play).
    pub stiffness_ratio: f64,
    /// b, half the backlash: the inner stage is |d| <= b.
    pub half_backlash: f64,
    /// Fm, the effective mean torque Tm / I.
    pub mean_force: f64,
    /// The excitation harmonics.
    pub harmonics: Vec<Harmonic>,
    /// w, the excitation (firing) frequency in rad/s.
    pub omega: f64,
}

/// Which linear piece of fs the motion is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// d < -b: back-side contact, stiffness K.
    Back,
    /// |d| <= b: inside the clearance, stiffness alpha K.
    Clearance,
    /// d > b: drive-side contact, stiffness K.
    Drive,
}

/// The state (d, d') of the relative coordinate.
pub type State = [f64; 2];

/// What values a parameter may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Allowed {
    /// Finite and > 0.
    Positive,
    /// Finite and >= 0.
    NonNegative,
    /// Any finite number.
    Finite,
}

impl Allowed {
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Allowed::Positive => value > 0.0,
                Allowed::NonNegative => value >= 0.0,
                Allowed::Finite => true,
            }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Allowed::Positive => "> 0",
            Allowed::NonNegative => ">= 0",
            Allowed::Finite => "any finite number",
        }
    }
}

/// One scalar parameter of the model, as `--set`, presets and the view's sliders know it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// The `--set` key and preset field.
    pub key: &'static str,
    /// The paper's symbol, accepted as an alias.
    pub symbol: &'static str,
    /// A short name for narrow views.
    pub short: &'static str,
    pub description: &'static str,
    pub allowed: Allowed,
    /// A range that covers the usual cases (the view's slider range).
    pub typical: (f64, f64),
    /// The parameter is best moved by factors (a log slider).
    pub logarithmic: bool,
    /// A fine step at which it is usually explored (linear parameters).
    pub step: f64,
}

/// Every scalar parameter, in the order the view lists them. [`Model::set`] and
/// [`Model::get`] take these keys (or the symbols).
pub const PARAMETERS: &[Parameter] = &[
    Parameter {
        key: "inertia",
        symbol: "I",
        short: "inertia",
        description: "effective inertia I1 I2 / (I1 + I2)",
        allowed: Allowed::Positive,
        typical: (1e-3, 1e3),
        logarithmic: true,
        step: 0.0,
    },
    Parameter {
        key: "stiffness",
        symbol: "K",
        short: "stiffness",
        description: "mesh stiffness of tooth contact",
        allowed: Allowed::Positive,
        typical: (1e-3, 1e3),
        logarithmic: true,
        step: 0.0,
    },
    Parameter {
        key: "damping",
        symbol: "C",
        short: "damping",
        description: "viscous mesh damping",
        allowed: Allowed::NonNegative,
        typical: (0.0, 10.0),
        logarithmic: false,
        step: 0.005,
    },
    Parameter {
        key: "stiffness_ratio",
        symbol: "alpha",
        short: "stiffness ratio",
        description: "inner-stage stiffness as a fraction of K (1 linear, 0 free play)",
        allowed: Allowed::NonNegative,
        typical: (0.0, 4.0),
        logarithmic: false,
        step: 0.01,
    },
    Parameter {
        key: "half_backlash",
        symbol: "b",
        short: "half backlash",
        description: "half the backlash: the clearance is |d| <= b",
        allowed: Allowed::NonNegative,
        typical: (0.0, 10.0),
        logarithmic: false,
        step: 0.005,
    },
    Parameter {
        key: "mean_force",
        symbol: "Fm",
        short: "mean force",
        description: "mean torque over inertia",
        allowed: Allowed::Finite,
        typical: (-1.0, 1.0),
        logarithmic: false,
        step: 0.001,
    },
    Parameter {
        key: "amplitude",
        symbol: "Fp",
        short: "amplitude",
        description: "the first excitation harmonic's amplitude",
        allowed: Allowed::Finite,
        typical: (-10.0, 10.0),
        logarithmic: false,
        step: 0.001,
    },
    Parameter {
        key: "omega",
        symbol: "w",
        short: "frequency",
        description: "excitation frequency in rad/s",
        allowed: Allowed::Positive,
        typical: (0.01, 10.0),
        logarithmic: false,
        step: 0.005,
    },
];

/// The parameter named by `key` (its key or the paper's symbol).
pub fn parameter(key: &str) -> Result<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.key == key || p.symbol == key).ok_or_else(|| {
        let valid: Vec<String> = PARAMETERS.iter().map(|p| format!("{} ({})", p.key, p.symbol)).collect();
        Error::Input(format!("unknown parameter `{key}`; valid keys: {}", valid.join(", ")))
    })
}

impl Default for Model {
    /// The paper's Table 1 with b = 1 (see `presets/table1_b1.toml`).
    fn default() -> Self {
        Model {
            inertia: 1.0,
            stiffness: 1.0,
            damping: 0.05,
            stiffness_ratio: 0.25,
            half_backlash: 1.0,
            mean_force: 0.005,
            harmonics: vec![Harmonic { order: 1, amplitude: 0.03, phase: 0.0 }],
            omega: 0.8,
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
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::Parameter { field: field.into(), value, allowed: "> 0".into() });
            }
        }
        let inertia = inertia_1 * inertia_2 / (inertia_1 + inertia_2);
        let model = Model {
            inertia,
            stiffness,
            damping,
            stiffness_ratio,
            half_backlash,
            mean_force: mean_torque / inertia,
            harmonics: torque_harmonics.iter().map(|h| Harmonic { amplitude: h.amplitude / inertia_1, ..*h }).collect(),
            omega,
        };
        model.validate()?;
        Ok(model)
    }

    /// Checks every parameter; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<()> {
        let check = |field: &str, value: f64, ok: bool, allowed: &str| -> Result<()> {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(Error::Parameter { field: field.into(), value, allowed: allowed.into() })
            }
        };
        for p in PARAMETERS.iter().filter(|p| p.key != "amplitude") {
            let value = self.get(p.key)?;
            check(p.key, value, p.allowed.admits(value), p.allowed.describe())?;
        }
        for (i, h) in self.harmonics.iter().enumerate() {
            check(&format!("harmonics[{i}].amplitude"), h.amplitude, true, "any finite number")?;
            check(&format!("harmonics[{i}].phase"), h.phase, true, "any finite number")?;
            if h.order == 0 || h.order > 64 {
                return Err(Error::Parameter {
                    field: format!("harmonics[{i}].order"),
                    value: h.order as f64,
                    allowed: "an integer from 1 to 64".into(),
                });
            }
        }
        Ok(())
    }

    /// Sets one parameter by key or by the paper's symbol (`--set KEY=VALUE`). The value is
    /// checked first: a refused value leaves the model as it was.
    ///
    /// ```
    /// use backlash::Model;
    /// let mut model = Model::default();
    /// model.set("b", 0.1).unwrap();
    /// assert_eq!(model.get("half_backlash").unwrap(), 0.1);
    /// assert!(model.set("damping", -1.0).is_err());
    /// assert_eq!(model.damping, 0.05, "unchanged after a refused value");
    /// ```
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        let p = parameter(key)?;
        if !p.allowed.admits(value) {
            return Err(Error::Parameter { field: p.key.into(), value, allowed: p.allowed.describe().into() });
        }
        let mut next = self.clone();
        match p.key {
            "inertia" => next.inertia = value,
            "stiffness" => next.stiffness = value,
            "damping" => next.damping = value,
            "stiffness_ratio" => next.stiffness_ratio = value,
            "half_backlash" => next.half_backlash = value,
            "mean_force" => next.mean_force = value,
            "omega" => next.omega = value,
            "amplitude" => match next.harmonics.first_mut() {
                Some(h) => h.amplitude = value,
                None => next.harmonics.push(Harmonic { order: 1, amplitude: value, phase: 0.0 }),
            },
            other => return Err(Error::Input(format!("parameter `{other}` has no setter"))),
        }
        next.validate()?;
        *self = next;
        Ok(())
    }

    /// Reads one parameter by the keys [`Model::set`] takes.
    pub fn get(&self, key: &str) -> Result<f64> {
        let p = parameter(key)?;
        Ok(match p.key {
            "inertia" => self.inertia,
            "stiffness" => self.stiffness,
            "damping" => self.damping,
            "stiffness_ratio" => self.stiffness_ratio,
            "half_backlash" => self.half_backlash,
            "mean_force" => self.mean_force,
            "omega" => self.omega,
            "amplitude" => self.harmonics.first().map_or(0.0, |h| h.amplitude),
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

    /// True where the restoring force is linear: alpha = 1 or b = 0.
    pub fn is_linear(&self) -> bool {
        self.stiffness_ratio == 1.0 || self.half_backlash == 0.0
    }

    /// The piecewise-linear restoring function fs(d) (eq. 9).
    pub fn restoring(&self, d: f64) -> f64 {
        let b = self.half_backlash;
        let a = self.stiffness_ratio;
        if d > b {
            d - (1.0 - a) * b
        } else if d < -b {
            d + (1.0 - a) * b
        } else {
            a * d
        }
    }

    /// The slope of fs at d (a step function).
    pub fn restoring_slope(&self, d: f64) -> f64 {
        if d.abs() > self.half_backlash {
            1.0
        } else {
            self.stiffness_ratio
        }
    }

    /// The excitation F(t) = Fm + sum_j Fp_j sin(j w t + phi_j).
    pub fn force(&self, t: f64) -> f64 {
        self.mean_force
            + self
                .harmonics
                .iter()
                .map(|h| h.amplitude * (h.order as f64 * self.omega * t + h.phase).sin())
                .sum::<f64>()
    }

    /// d'' from the equation of motion at (t, d, d') with fs evaluated at d.
    pub fn acceleration(&self, t: f64, state: State) -> f64 {
        self.force(t) - self.damping_per_inertia() * state[1] - self.stiffness_per_inertia() * self.restoring(state[0])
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

    /// Stage stiffness per inertia k_s and constant force term f_s, so that inside the
    /// stage the equation is `d'' + (C/I) d' + k_s d = f_s + harmonics`.
    pub fn stage_coefficients(&self, stage: Stage) -> (f64, f64) {
        let k = self.stiffness_per_inertia();
        let offset = k * (1.0 - self.stiffness_ratio) * self.half_backlash;
        match stage {
            Stage::Clearance => (k * self.stiffness_ratio, self.mean_force),
            Stage::Drive => (k, self.mean_force + offset),
            Stage::Back => (k, self.mean_force - offset),
        }
    }

    /// The stage a motion starting at (t, d, d') moves into: by position, then on the
    /// boundary by velocity, then by acceleration (fs is continuous, so d'' is the same on
    /// both sides).
    pub fn stage_at(&self, t: f64, state: State) -> Stage {
        let b = self.half_backlash;
        let [d, v] = state;
        if b == 0.0 {
            // fs(d) = d everywhere: one linear stage.
            return Stage::Drive;
        }
        if d > b {
            return Stage::Drive;
        }
        if d < -b {
            return Stage::Back;
        }
        let outward = if d >= b {
            1.0
        } else if d <= -b {
            -1.0
        } else {
            return Stage::Clearance;
        };
        let lean = if v != 0.0 { v } else { self.acceleration(t, state) };
        if lean * outward > 0.0 {
            if outward > 0.0 {
                Stage::Drive
            } else {
                Stage::Back
            }
        } else {
            Stage::Clearance
        }
    }

    /// The highest angular frequency in the problem, to size search and sampling steps.
    pub fn fastest_frequency(&self) -> f64 {
        let k = self.stiffness_per_inertia();
        let c = self.damping_per_inertia();
        let top_harmonic = self.harmonics.iter().map(|h| h.order).max().unwrap_or(1) as f64;
        (top_harmonic * self.omega).max(k.sqrt()).max(c).max(1e-12)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restoring_matches_the_absolute_value_form() {
        let model = Model { stiffness_ratio: 0.3, half_backlash: 0.7, ..Model::default() };
        for i in -40..=40 {
            let d = i as f64 * 0.05;
            let closed = d + (1.0 - 0.3) * ((d - 0.7_f64).abs() - (d + 0.7_f64).abs()) / 2.0;
            assert!((model.restoring(d) - closed).abs() < 1e-15, "d = {d}");
        }
    }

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
    fn boundary_stage_follows_velocity_then_acceleration() {
        let m = Model { mean_force: 0.0, harmonics: vec![], ..Model::default() };
        assert_eq!(m.stage_at(0.0, [1.0, 0.1]), Stage::Drive);
        assert_eq!(m.stage_at(0.0, [1.0, -0.1]), Stage::Clearance);
        // At rest on the boundary the restoring force pulls inward.
        assert_eq!(m.stage_at(0.0, [1.0, 0.0]), Stage::Clearance);
        assert_eq!(m.stage_at(0.0, [-1.0, 0.0]), Stage::Clearance);
        assert_eq!(m.stage_at(0.0, [-1.0, -0.1]), Stage::Back);
    }
}
