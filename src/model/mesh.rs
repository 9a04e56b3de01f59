//! The time-varying mesh: the stiffness k(t) (the paper's eq. 7) and the static transmission
//! error e(t) (its eq. 6), both periodic with the mesh period T / z.

use serde::{Deserialize, Serialize};

/// One term `amplitude cos(order z w t + phase)` of a mesh-periodic series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CosineTerm {
    /// n, the multiple of the mesh frequency z w.
    pub order: u32,
    /// The term's amplitude.
    pub amplitude: f64,
    /// The term's phase, in radians (reduced to (-pi, pi] when read).
    #[serde(default, deserialize_with = "super::read_phase")]
    pub phase: f64,
}

/// k(t), the mesh stiffness relative to K.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum MeshStiffness {
    /// k = 1 (the paper's eq. 10).
    #[default]
    Constant,
    /// k(t) = 1 + sum_n kappa_n cos(n z w t + phi_n).
    Fourier(Vec<CosineTerm>),
    /// Single and double tooth-pair contact: k = k_double during the first (eps - 1) of each
    /// mesh period (from t = 0), k_single for the rest, scaled so that the mean is 1.
    Rectangular {
        /// eps, in (1, 2).
        contact_ratio: f64,
        /// r = k_double / k_single, > 0.
        stiffness_ratio: f64,
    },
}

/// The two contact phases of a rectangular mesh stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshPhase {
    /// Two tooth pairs in contact (or a constant k).
    Double,
    /// One tooth pair in contact.
    Single,
}

impl MeshStiffness {
    /// (k_double, k_single) of the rectangular wave; (1, 1) otherwise.
    pub fn levels(&self) -> (f64, f64) {
        match *self {
            MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => {
                let single = 1.0 / ((contact_ratio - 1.0) * stiffness_ratio + (2.0 - contact_ratio));
                (stiffness_ratio * single, single)
            }
            _ => (1.0, 1.0),
        }
    }

    /// The fraction of the mesh period in double contact (eps - 1), or 1 when not rectangular.
    pub fn duty(&self) -> f64 {
        match *self {
            MeshStiffness::Rectangular { contact_ratio, .. } => contact_ratio - 1.0,
            _ => 1.0,
        }
    }

    /// The lowest value of k(t) (a lower bound for a Fourier series).
    pub fn minimum(&self) -> f64 {
        match self {
            MeshStiffness::Constant => 1.0,
            MeshStiffness::Fourier(terms) => 1.0 - terms.iter().map(|t| t.amplitude.abs()).sum::<f64>(),
            MeshStiffness::Rectangular { .. } => {
                let (a, b) = self.levels();
                a.min(b)
            }
        }
    }

    /// The highest value of k(t) (an upper bound for a Fourier series).
    pub fn maximum(&self) -> f64 {
        match self {
            MeshStiffness::Constant => 1.0,
            MeshStiffness::Fourier(terms) => 1.0 + terms.iter().map(|t| t.amplitude.abs()).sum::<f64>(),
            MeshStiffness::Rectangular { .. } => {
                let (a, b) = self.levels();
                a.max(b)
            }
        }
    }
}

/// The switching times of a rectangular k(t): double contact on [n Tm, (n + duty) Tm), single
/// on [(n + duty) Tm, (n + 1) Tm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshClock {
    /// Tm, the mesh period T / z.
    pub period: f64,
    /// The fraction of each mesh period in double contact, eps - 1.
    pub duty: f64,
}

impl MeshClock {
    /// The phase that holds just after t, and the next switching time after t.
    pub fn phase_after(&self, t: f64) -> (MeshPhase, f64) {
        let n = (t / self.period).floor();
        // The switches near t, from the same formula every time, so that a time set to a
        // switch compares equal to it.
        for m in [n - 1.0, n, n + 1.0] {
            let start = m * self.period;
            let middle = (m + self.duty) * self.period;
            let end = (m + 1.0) * self.period;
            if t >= start && t < middle {
                return (MeshPhase::Double, middle);
            }
            if t >= middle && t < end {
                return (MeshPhase::Single, end);
            }
        }
        (MeshPhase::Double, (n + self.duty) * self.period)
    }
}

/// e, e' and e'' of a sum of cosine terms at base frequency `base` (rad/s).
pub fn cosine_series(terms: &[CosineTerm], base: f64, t: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for term in terms {
        let w = term.order as f64 * base;
        let (s, c) = (w * t + term.phase).sin_cos();
        out[0] += term.amplitude * c;
        out[1] -= term.amplitude * w * s;
        out[2] -= term.amplitude * w * w * c;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rectangular_wave_has_mean_one_and_its_ratio() {
        let k = MeshStiffness::Rectangular { contact_ratio: 1.6, stiffness_ratio: 1.5 };
        let (double, single) = k.levels();
        assert!((double / single - 1.5).abs() < 1e-15);
        assert!((0.6 * double + 0.4 * single - 1.0).abs() < 1e-15);
        let clock = MeshClock { period: 2.0, duty: 0.6 };
        assert_eq!(clock.phase_after(0.0), (MeshPhase::Double, 1.2));
        let (phase, next) = clock.phase_after(1.2);
        assert_eq!((phase, next), (MeshPhase::Single, 2.0));
        assert_eq!(clock.phase_after(next).0, MeshPhase::Double);
        // A switch far from the origin, reached by the same formula.
        let far = (1000.0 + 0.6) * 2.0;
        assert_eq!(clock.phase_after(far).0, MeshPhase::Single);
        assert!(clock.phase_after(far).1 > far);
    }
}
