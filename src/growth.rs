//! Responses that grow without bound: a stage of fs whose mesh stiffness k(t) pumps energy
//! in (a parametric instability of the linear periodic equation in that stage), an undamped
//! resonance, or a stage with no restoring force beyond it. Every time-domain loop checks its
//! state against a [`Growth`] bound once a period, so such a response ends in one line
//! ("unbounded response (...)") within a few periods instead of running until the numbers
//! overflow or the chattering limit of the crossing search.

use crate::error::{number, Error, Result};
use crate::exact::ExactFlow;
use crate::flow::Flow;
use crate::integrator::{Integrator, Tolerances};
use crate::linalg::eigenvalues;
use crate::model::{MeshStiffness, Model, State, Zone};

/// How far beyond its reference a state may go: the reference is the larger of the quality
/// factor of the stiffest stage (a resonance's amplification, 1e6 at most) and the start's
/// own size, both in units of the reach scale ([`Model::reach_scale`]: a drift across a wide
/// clearance is no growth).
pub(crate) const FACTOR: f64 = 1e6;

/// The largest quality factor the bound allows for (undamped models have none).
const MAX_QUALITY: f64 = 1e6;

/// The bound a motion of one model, started from one state, stays within.
#[derive(Debug, Clone, Copy)]
pub struct Growth {
    scale: f64,
    speed: f64,
    limit: f64,
}

impl Growth {
    /// The watch over a run of `model` from `start`, its bound relative to the model's scale.
    pub fn new(model: &Model, start: State) -> Growth {
        let scale = model.reach_scale();
        let speed = model.fastest_frequency();
        let mut growth = Growth { scale, speed, limit: f64::INFINITY };
        let fs = model.restoring_function();
        let steepest = fs.slopes.iter().copied().fold(0.0, f64::max);
        let natural = (model.stiffness_per_inertia() * steepest * model.mesh.maximum()).sqrt();
        let c = model.damping_per_inertia();
        let quality = if c > 0.0 { (natural / c).min(MAX_QUALITY) } else { MAX_QUALITY };
        growth.limit = FACTOR * (1.0 + quality).max(growth.size(start));
        growth
    }

    /// The size of a state in units of the reach scale (d' over the fastest frequency).
    pub fn size(&self, z: State) -> f64 {
        if !(z[0].is_finite() && z[1].is_finite()) {
            return f64::INFINITY;
        }
        (z[0].abs() / self.scale).max(z[1].abs() / (self.scale * self.speed))
    }

    /// A flow's error, as [`Error::Unbounded`] where its numbers overflowed (`t` the time
    /// reached before the run).
    pub fn explain(&self, model: &Model, error: Error, t: f64) -> Error {
        match &error {
            Error::NotFinite { .. } => unbounded(model, None, t),
            _ => error,
        }
    }

    /// Ok while z is within the bound; else the one-line [`Error::Unbounded`], `t` the time
    /// the state was reached.
    pub fn check(&self, model: &Model, z: State, t: f64) -> Result<()> {
        let size = self.size(z);
        if size <= self.limit {
            return Ok(());
        }
        Err(unbounded(model, Some(size), t))
    }
}

/// The error of a response found to grow without bound (`size` in units of the displacement
/// scale where known).
pub fn unbounded(model: &Model, size: Option<f64>, t: f64) -> Error {
    let cause = match stage_multiplier(model) {
        Some(m) if m.modulus > 1.0 => format!(
            "parametric instability: the {} stage's k(t) has the Floquet multiplier {} over an excitation period",
            m.zone_name(),
            m.text()
        ),
        Some(m) => format!("no parametric instability (the largest stage multiplier is {})", m.text()),
        None => "the stage multipliers are unknown".to_string(),
    };
    let grown = match size {
        Some(s) if s.is_finite() => format!(
            "the state reached {} times the model's largest length (clearance, breakpoint or static deflection)",
            number(s)
        ),
        _ => "the state left the finite numbers".to_string(),
    };
    Error::Unbounded(format!("{cause}; {grown} by t = {}", number(t)))
}

/// The largest Floquet multiplier of one stage's linear periodic equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StageMultiplier {
    /// The region of fs.
    pub region: usize,
    /// Whether the stage's monodromy is in a stable zone or which instability.
    pub zone: Zone,
    /// The multiplier over one excitation period, (re, im).
    pub value: [f64; 2],
    /// |value|: above 1 the stage alone grows without bound.
    pub modulus: f64,
}

impl StageMultiplier {
    fn zone_name(&self) -> &'static str {
        match self.zone {
            Zone::Drive => "drive-side contact",
            Zone::Back => "back-side contact",
            Zone::Clearance => "clearance",
        }
    }

    fn text(&self) -> String {
        if self.value[1] == 0.0 {
            number(self.value[0])
        } else {
            format!("{} (modulus)", number(self.modulus))
        }
    }

    /// The growth rate it means, 1/s.
    pub fn exponent(&self, model: &Model) -> f64 {
        self.modulus.ln() / model.period()
    }
}

/// The stage's multiplier where every sample of an orbit (t = i dt from 0) lies inside one
/// region of fs: an orbit that never leaves a stage whose k(t) pumps energy in is unstable
/// with that stage's multiplier.
pub(crate) fn confined(model: &Model, states: &[State], dt: f64) -> Option<StageMultiplier> {
    let fs = model.restoring_function();
    let region = |i: usize, z: &State| fs.region(z[0] - model.transmission_error_at(i as f64 * dt)[0]);
    let first = region(0, states.first()?);
    if !states.iter().enumerate().all(|(i, z)| region(i, z) == first) {
        return None;
    }
    stage_multipliers(model).into_iter().find(|m| m.region == first)
}

/// The stage with the largest Floquet multiplier of `d'' + (C/I) d' + (K/I) s k(t) d = 0`
/// over an excitation period, s its slope of fs; None where it cannot be computed. Every
/// multiplier lies inside the unit circle for a constant k and C > 0.
pub(crate) fn stage_multiplier(model: &Model) -> Option<StageMultiplier> {
    let all = stage_multipliers(model);
    if all.is_empty() {
        return None;
    }
    all.into_iter().reduce(|a, b| if b.modulus > a.modulus { b } else { a })
}

/// Every stage's largest multiplier (the stages of slope 0, free flight, left out); empty
/// where one cannot be computed.
pub(crate) fn stage_multipliers(model: &Model) -> Vec<StageMultiplier> {
    let fs = model.restoring_function();
    let mut out = Vec::new();
    for (region, (&slope, &zone)) in fs.slopes.iter().zip(&fs.zones).enumerate() {
        if slope <= 0.0 {
            continue; // free flight: multipliers 1 and exp(-(C/I) T)
        }
        let linear = Model {
            stiffness: model.stiffness * slope,
            stiffness_ratio: 1.0,
            drive_clearance: 0.0,
            back_clearance: 0.0,
            stages: Vec::new(),
            mean_force: 0.0,
            harmonics: Vec::new(),
            transmission_error: Vec::new(),
            ..model.clone()
        };
        let flow: Box<dyn Flow> = match &model.mesh {
            MeshStiffness::Fourier(_) => {
                let tight = Tolerances { relative: 1e-12, absolute: 1e-14, ..Default::default() };
                Box::new(Integrator::new(&linear, tight))
            }
            _ => match ExactFlow::new(&linear) {
                Ok(flow) => Box::new(flow),
                Err(_) => return Vec::new(),
            },
        };
        let Ok((_, monodromy)) = flow.transition(0.0, [0.0, 0.0], model.period()) else { return Vec::new() };
        let value = eigenvalues(&monodromy)[0];
        let modulus = value[0].hypot(value[1]);
        if !modulus.is_finite() {
            return Vec::new();
        }
        out.push(StageMultiplier { region, zone, value, modulus });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_strong_rectangular_mesh_is_parametrically_unstable_in_contact() {
        let mut model = Model::default();
        model.set("r", 16.0).unwrap();
        let calm = stage_multiplier(&model).unwrap();
        model.set("r", 17.0).unwrap();
        let pumped = stage_multiplier(&model).unwrap();
        assert!(pumped.modulus > 1.0 && pumped.zone != Zone::Clearance, "{pumped:?}");
        assert!(calm.modulus < pumped.modulus, "{calm:?} {pumped:?}");
        // A constant k never pumps: the damped multipliers lie inside the unit circle.
        assert!(stage_multiplier(&Model::default()).unwrap().modulus < 1.0);
        let text = unbounded(&model, Some(3e7), 12.5).to_string();
        assert!(text.starts_with("unbounded response (parametric instability") && !text.contains('\n'), "{text}");
    }

    #[test]
    fn the_bound_scales_with_the_model_and_the_start() {
        let model = Model::default();
        let g = Growth::new(&model, [0.0, 0.0]);
        assert!(g.check(&model, [1e3, 0.0], 0.0).is_ok());
        assert!(g.check(&model, [1e12, 0.0], 0.0).is_err());
        assert!(g.check(&model, [f64::NAN, 0.0], 0.0).is_err());
        // A large start is its own reference; the model scaled by 1e-9 has the bound scaled.
        assert!(Growth::new(&model, [1e80, 0.0]).check(&model, [1e80, 0.0], 0.0).is_ok());
        let small = Model { mean_force: 0.005e-9, ..model.clone() }.with_half_backlash(1e-9);
        let small = Model { harmonics: vec![crate::Harmonic { order: 1, amplitude: 0.03e-9, phase: 0.0 }], ..small };
        let g = Growth::new(&small, [0.0, 0.0]);
        assert!(g.check(&small, [1e-6, 0.0], 0.0).is_ok() && g.check(&small, [1e3, 0.0], 0.0).is_err());
    }
}
