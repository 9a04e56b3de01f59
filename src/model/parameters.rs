//! The model's scalar parameters in one list: the keys `--set`, presets and the view's sliders
//! use, with the paper's symbols, what each allows and the range it is usually explored over.

use crate::error::{Error, Result};

/// The largest rate-like parameter (I, K, C, w, stiffness ratios) and the smallest positive
/// one: K/I, C/I and w stay within 1e-60 to 1e60, so squares of frequencies and damping rates
/// are far inside the doubles.
pub const MAX_RATE: f64 = 1e30;
/// The smallest positive rate-like parameter.
pub const MIN_RATE: f64 = 1e-30;
/// The largest size-like parameter (clearances, stage breakpoints, forces, transmission
/// error, phases) and initial state component.
pub const MAX_SIZE: f64 = 1e100;
/// The model's displacement scale ([`super::Model::displacement_scale`]) lies within
/// [1 / MAX_SCALE, MAX_SCALE]: squares of displacements and velocities stay normal doubles.
pub const MAX_SCALE: f64 = 1e100;

/// What values a parameter may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// From [`MIN_RATE`] to [`MAX_RATE`].
    Positive,
    /// From 0 to [`MAX_RATE`].
    NonNegative,
    /// From 0 to [`MAX_SIZE`].
    Size,
    /// From -[`MAX_SIZE`] to [`MAX_SIZE`].
    Finite,
    /// Strictly between the two.
    Between(f64, f64),
    /// An integer in the closed range.
    Count(f64, f64),
}

impl Allowed {
    /// True if `value` is finite and allowed.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Allowed::Positive => (MIN_RATE..=MAX_RATE).contains(&value),
                Allowed::NonNegative => (0.0..=MAX_RATE).contains(&value),
                Allowed::Size => (0.0..=MAX_SIZE).contains(&value),
                Allowed::Finite => value.abs() <= MAX_SIZE,
                Allowed::Between(lo, hi) => value > lo && value < hi,
                Allowed::Count(lo, hi) => value.fract() == 0.0 && value >= lo && value <= hi,
            }
    }

    /// The closed range, (lo, hi) (open ends for [`Allowed::Between`]).
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Allowed::Positive => (MIN_RATE, MAX_RATE),
            Allowed::NonNegative => (0.0, MAX_RATE),
            Allowed::Size => (0.0, MAX_SIZE),
            Allowed::Finite => (-MAX_SIZE, MAX_SIZE),
            Allowed::Between(lo, hi) | Allowed::Count(lo, hi) => (lo, hi),
        }
    }

    /// What is allowed, in words, for messages (`> 0`, `an integer from 1 to 8`).
    pub fn describe(self) -> String {
        match self {
            Allowed::Positive | Allowed::NonNegative | Allowed::Size | Allowed::Finite => {
                let (lo, hi) = self.bounds();
                format!("from {lo:e} to {hi:e}").replace("0e0 ", "0 ")
            }
            Allowed::Between(lo, hi) => format!("strictly between {lo} and {hi}"),
            Allowed::Count(lo, hi) => format!("an integer from {lo} to {hi}"),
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
    /// One line on what the parameter is.
    pub description: &'static str,
    /// The values it takes.
    pub allowed: Allowed,
    /// A range that covers the usual cases (the view's slider range).
    pub typical: (f64, f64),
    /// The parameter is best moved by factors (a log slider).
    pub logarithmic: bool,
    /// A fine step at which it is usually explored (linear parameters).
    pub step: f64,
}

/// Every scalar parameter, in the order the view lists them. [`Model::set`](crate::Model::set) and
/// [`Model::get`](crate::Model::get) take these keys (or the symbols).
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
        description: "half the backlash, both clearances at once: -b <= d - e <= b",
        allowed: Allowed::Size,
        typical: (0.0, 10.0),
        logarithmic: false,
        step: 0.005,
    },
    Parameter {
        key: "drive_clearance",
        symbol: "b+",
        short: "drive clear.",
        description: "the clearance on the drive side: contact when d - e > b+",
        allowed: Allowed::Size,
        typical: (0.0, 10.0),
        logarithmic: false,
        step: 0.005,
    },
    Parameter {
        key: "back_clearance",
        symbol: "b-",
        short: "back clear.",
        description: "the clearance on the back side: contact when d - e < -b-",
        allowed: Allowed::Size,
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
    Parameter {
        key: "mesh_order",
        symbol: "z",
        short: "mesh order",
        description: "mesh cycles per excitation period (the period of k(t) and e(t) is T / z)",
        allowed: Allowed::Count(1.0, MAX_MESH_ORDER as f64),
        typical: (1.0, 100.0),
        logarithmic: false,
        step: 1.0,
    },
    Parameter {
        key: "contact_ratio",
        symbol: "eps",
        short: "contact ratio",
        description: "rectangular k(t): the contact ratio, double contact for eps - 1 of each mesh period",
        allowed: Allowed::Between(1.0, 2.0),
        typical: (1.01, 1.99),
        logarithmic: false,
        step: 0.01,
    },
    Parameter {
        key: "mesh_stiffness_ratio",
        symbol: "r",
        short: "double/single",
        description: "rectangular k(t): the double- over the single-contact stiffness",
        allowed: Allowed::Positive,
        typical: (0.1, 10.0),
        logarithmic: true,
        step: 0.0,
    },
];

/// The largest mesh order z.
pub const MAX_MESH_ORDER: u32 = 1000;
/// The largest order of an excitation, mesh-stiffness or transmission-error harmonic.
pub const MAX_ORDER: u32 = 64;
/// Further contact stages on one side at most.
pub const MAX_STAGES: usize = 8;
/// A time-domain run simulates at most this many oscillations of the fastest frequency
/// (about a minute of the exact solver's work at the most).
pub const MAX_OSCILLATIONS: f64 = 1e8;
/// And at most this many per excitation period (an excitation far slower than the stiffest
/// stage is quasi-static; simulate it at a higher w or with a softer stage).
pub const MAX_OSCILLATIONS_PER_PERIOD: f64 = 1e5;
/// The contact ratio a rectangular k(t) gets when only its stiffness ratio is set.
pub const DEFAULT_CONTACT_RATIO: f64 = 1.5;

/// The parameter named by `key` (its key or the paper's symbol).
pub fn parameter(key: &str) -> Result<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.key == key || p.symbol == key).ok_or_else(|| {
        let valid: Vec<String> = PARAMETERS.iter().map(|p| format!("{} ({})", p.key, p.symbol)).collect();
        Error::Input(format!("unknown parameter `{key}`; valid keys: {}", valid.join(", ")))
    })
}
