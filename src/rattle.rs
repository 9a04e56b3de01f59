//! Rattle, the way gear engineers measure it, on the relative motion u = d - e(t) of a
//! steady orbit: impacts per excitation period on the drive side (u rising through b+) and
//! on the back side (u falling through -b-), the fraction of time inside the clearance, the
//! largest impact velocity |u'| and the regime: no impact, single-sided (one flank, e.g.
//! tooth separation and re-impact on the drive side) or double-sided (back-side impacts too).

use crate::model::{Model, State};
use serde::{Deserialize, Serialize};

/// The rattle regime of a steady orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// No impact: always in contact, or always inside the clearance.
    NoImpact,
    /// Impacts on one side only.
    SingleSided,
    /// Impacts on both sides.
    DoubleSided,
    /// No steady motion: the response grows without bound (a parametric instability), so it
    /// has no rattle measures either.
    Unbounded,
}

impl Regime {
    /// The word in JSON and CSV: `no_impact`, `single_sided` or `double_sided`.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::NoImpact => "no_impact",
            Regime::SingleSided => "single_sided",
            Regime::DoubleSided => "double_sided",
            Regime::Unbounded => "unbounded",
        }
    }
}

/// The rattle measures of an orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rattle {
    /// Entries into drive-side contact per excitation period.
    pub impacts_drive: f64,
    /// Entries into back-side contact per excitation period.
    pub impacts_back: f64,
    /// The fraction of time with -b- <= u <= b+.
    pub clearance_fraction: f64,
    /// The largest |u'| at an entry into contact (0 without impacts).
    pub impact_velocity_max: f64,
    /// The rattle regime over the measured window.
    pub regime: Regime,
    /// The largest u = d - e(t) (the dynamic transmission error of Kahraman & Singh), where
    /// e is not zero; absent otherwise (u = d).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_max: Option<f64>,
    /// The smallest u, where e is not zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_min: Option<f64>,
    /// (u_max - u_min) / 2, where e is not zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u_amplitude: Option<f64>,
}

impl Default for Rattle {
    fn default() -> Self {
        Rattle {
            impacts_drive: 0.0,
            impacts_back: 0.0,
            clearance_fraction: 0.0,
            impact_velocity_max: 0.0,
            regime: Regime::NoImpact,
            u_max: None,
            u_min: None,
            u_amplitude: None,
        }
    }
}

/// Where u is relative to the clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Back,
    Inside,
    Drive,
}

/// The crossing of `level` between two samples (u, u' at each end, dt apart), by cubic
/// Hermite interpolation: (the fraction of dt, u' there).
fn crossing(u0: f64, du0: f64, u1: f64, du1: f64, dt: f64, level: f64) -> (f64, f64) {
    let p = |s: f64| -> (f64, f64) {
        let (s2, s3) = (s * s, s * s * s);
        let value = (2.0 * s3 - 3.0 * s2 + 1.0) * u0
            + (s3 - 2.0 * s2 + s) * dt * du0
            + (-2.0 * s3 + 3.0 * s2) * u1
            + (s3 - s2) * dt * du1;
        let slope = ((6.0 * s2 - 6.0 * s) * u0
            + (3.0 * s2 - 4.0 * s + 1.0) * dt * du0
            + (-6.0 * s2 + 6.0 * s) * u1
            + (3.0 * s2 - 2.0 * s) * dt * du1)
            / dt;
        (value - level, slope)
    };
    let positive_at_start = p(0.0).0 > 0.0;
    let s = crate::bisect::halve(0.0, 1.0, |m| (p(m).0 > 0.0) == positive_at_start);
    (s, p(s).1)
}

/// The rattle measures of evenly spaced samples (d, d') `dt` apart covering `periods` whole
/// excitation periods of a periodic motion from t = 0 (the last sample wraps to the first).
pub fn measure(model: &Model, samples: &[State], dt: f64, periods: u32) -> Rattle {
    let mut rattle = impacts(model, samples, dt, periods);
    if !model.transmission_error.is_empty() && !samples.is_empty() {
        let u = samples.iter().enumerate().map(|(i, z)| z[0] - model.transmission_error_at(i as f64 * dt)[0]);
        let (lo, hi) = u.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
        (rattle.u_max, rattle.u_min, rattle.u_amplitude) = (Some(hi), Some(lo), Some(0.5 * (hi - lo)));
    }
    rattle
}

/// The measures of contact, without u's extent.
fn impacts(model: &Model, samples: &[State], dt: f64, periods: u32) -> Rattle {
    let (b_plus, b_minus) = (model.drive_clearance, model.back_clearance);
    let n = samples.len();
    if n < 2 || b_plus + b_minus <= 0.0 {
        // No clearance: always in contact.
        return Rattle::default();
    }
    // e(t) is periodic with the excitation period: taken once a period (a long window of
    // motion with no period samples 1024 of them).
    let per_period = n / periods.max(1) as usize;
    let errors: Vec<[f64; 3]> = if model.transmission_error.is_empty() {
        Vec::new()
    } else if per_period * periods.max(1) as usize == n {
        (0..per_period).map(|i| model.transmission_error_at(i as f64 * dt)).collect()
    } else {
        (0..n).map(|i| model.transmission_error_at(i as f64 * dt)).collect()
    };
    let u: Vec<(f64, f64)> = samples
        .iter()
        .enumerate()
        .map(|(i, z)| {
            let e = if errors.is_empty() { [0.0; 3] } else { errors[i % errors.len()] };
            (z[0] - e[0], z[1] - e[1])
        })
        .collect();
    impacts_of(b_plus, b_minus, &u, dt, periods)
}

/// The measures of contact of the evenly spaced samples (u, u') `dt` apart covering `periods`
/// whole periods of a periodic motion (the last sample wraps to the first), with contact
/// beyond u = `b_plus` and below u = -`b_minus` (infinite for a side with no contact).
pub(crate) fn impacts_of(b_plus: f64, b_minus: f64, u: &[(f64, f64)], dt: f64, periods: u32) -> Rattle {
    let n = u.len();
    if n < 2 || b_plus + b_minus <= 0.0 {
        return Rattle::default();
    }
    let side = |x: f64| {
        if x > b_plus {
            Side::Drive
        } else if x < -b_minus {
            Side::Back
        } else {
            Side::Inside
        }
    };
    // Time inside in units of dt: whole intervals counted, parts of intervals added.
    let (mut drive, mut back, mut whole, mut parts, mut fastest) = (0usize, 0usize, 0usize, 0.0, 0.0f64);
    for i in 0..n {
        let (u0, du0) = u[i];
        let (u1, du1) = u[(i + 1) % n];
        let (s0, s1) = (side(u0), side(u1));
        let at = |level: f64| crossing(u0, du0, u1, du1, dt, level);
        match (s0, s1) {
            (Side::Inside, Side::Inside) => whole += 1,
            (Side::Inside, Side::Drive) => {
                let (s, v) = at(b_plus);
                parts += s;
                drive += 1;
                fastest = fastest.max(v.abs());
            }
            (Side::Inside, Side::Back) => {
                let (s, v) = at(-b_minus);
                parts += s;
                back += 1;
                fastest = fastest.max(v.abs());
            }
            (Side::Drive, Side::Inside) => parts += 1.0 - at(b_plus).0,
            (Side::Back, Side::Inside) => parts += 1.0 - at(-b_minus).0,
            // Across the whole clearance within one sample: through both boundaries.
            (Side::Drive, Side::Back) => {
                let (leave, enter) = (at(b_plus).0, at(-b_minus));
                parts += (enter.0 - leave).max(0.0);
                back += 1;
                fastest = fastest.max(enter.1.abs());
            }
            (Side::Back, Side::Drive) => {
                let (leave, enter) = (at(-b_minus).0, at(b_plus));
                parts += (enter.0 - leave).max(0.0);
                drive += 1;
                fastest = fastest.max(enter.1.abs());
            }
            _ => {}
        }
    }
    Rattle::of_impacts(drive, back, periods, ((whole as f64 + parts) / n as f64).clamp(0.0, 1.0), fastest)
}

impl Rattle {
    /// The measures of `drive` and `back` entries into contact over `periods` excitation
    /// periods, the fraction of time inside the clearance and the largest entry speed; the
    /// regime from which sides were hit.
    pub fn of_impacts(drive: usize, back: usize, periods: u32, clearance_fraction: f64, fastest: f64) -> Rattle {
        let per = periods.max(1) as f64;
        let regime = match (drive > 0, back > 0) {
            (false, false) => Regime::NoImpact,
            (true, true) => Regime::DoubleSided,
            _ => Regime::SingleSided,
        };
        Rattle {
            impacts_drive: drive as f64 / per,
            impacts_back: back as f64 / per,
            clearance_fraction,
            impact_velocity_max: fastest,
            regime,
            ..Rattle::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Harmonic;

    /// The linear orbit d = mean + A cos(w t) sampled over one period.
    fn linear(model: &Model, mean: f64, amplitude: f64) -> (Vec<State>, f64) {
        let n = 512;
        let dt = model.period() / n as f64;
        let w = model.omega;
        let samples = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                [mean + amplitude * (w * t).cos(), -amplitude * w * (w * t).sin()]
            })
            .collect();
        (samples, dt)
    }

    #[test]
    fn closed_forms_of_a_linear_orbit() {
        let model = Model {
            stiffness_ratio: 1.0,
            harmonics: vec![Harmonic { order: 1, amplitude: 0.1, phase: 0.0 }],
            omega: 0.8,
            ..Model::default()
        }
        .with_half_backlash(0.2);
        // Inside the clearance all the time.
        let (s, dt) = linear(&model, 0.0, 0.15);
        let r = measure(&model, &s, dt, 1);
        assert_eq!(
            (r.impacts_drive, r.impacts_back, r.clearance_fraction, r.regime),
            (0.0, 0.0, 1.0, Regime::NoImpact)
        );
        // Through both walls once a period: impact speed w sqrt(A^2 - b^2), time inside
        // (2/pi) asin(b/A) of the period.
        let (s, dt) = linear(&model, 0.0, 0.5);
        let r = measure(&model, &s, dt, 1);
        assert_eq!((r.impacts_drive, r.impacts_back, r.regime), (1.0, 1.0, Regime::DoubleSided));
        let speed = 0.8 * (0.5f64 * 0.5 - 0.2 * 0.2).sqrt();
        assert!((r.impact_velocity_max - speed).abs() < 1e-9, "{} vs {speed}", r.impact_velocity_max);
        let inside = 2.0 / std::f64::consts::PI * (0.2f64 / 0.5).asin();
        assert!((r.clearance_fraction - inside).abs() < 1e-9, "{} vs {inside}", r.clearance_fraction);
        // Pushed onto the drive flank by the mean load, leaving it once a period.
        let (s, dt) = linear(&model, 0.5, 0.4);
        let r = measure(&model, &s, dt, 1);
        assert_eq!((r.impacts_drive, r.impacts_back, r.regime), (1.0, 0.0, Regime::SingleSided));
        // Always in contact: no impact.
        let (s, dt) = linear(&model, 1.0, 0.4);
        let r = measure(&model, &s, dt, 1);
        assert_eq!((r.impacts_drive, r.clearance_fraction, r.regime), (0.0, 0.0, Regime::NoImpact));
        // Two periods of the same orbit count per period.
        let (mut s2, dt) = linear(&model, 0.0, 0.5);
        s2.extend(s2.clone());
        assert_eq!(measure(&model, &s2, dt, 2).impacts_drive, 1.0);
    }
}
