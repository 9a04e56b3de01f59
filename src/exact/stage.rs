//! The closed-form solution inside one stage, where the equation is linear:
//! `d'' + c d' + k_s d = f_s + sum_j Fp_j sin(W_j t + phi_j)`.
//!
//! z(t_s + tau) = z_p(t_s + tau, tau) + Phi(tau) (z(t_s) - z_p(t_s, 0)), with Phi the 2x2
//! propagator of the homogeneous part. Every case is closed-form: under-, critically and
//! over-damped, k_s = 0 (free flight), C = 0 and undamped resonance (a secular particular part).

use crate::linalg::Mat2;
use crate::model::{Model, Stage, State};

#[derive(Debug, Clone, Copy)]
enum Response {
    /// d_p = re sin(theta) + im cos(theta).
    Steady { re: f64, im: f64 },
    /// Undamped resonance, W^2 = k_s: d_p = -(Fp / 2W) tau cos(theta).
    Secular { gain: f64 },
}

#[derive(Debug, Clone, Copy)]
struct Drive {
    frequency: f64,
    amplitude: f64,
    phase: f64,
    response: Response,
}

/// The linear dynamics of one stage, with its particular solution precomputed.
#[derive(Debug, Clone)]
pub struct StageDynamics {
    pub stage: Stage,
    damping: f64,
    stiffness: f64,
    constant_force: f64,
    drives: Vec<Drive>,
    /// c^2/4 - k_s: negative for under-damped stages.
    discriminant: f64,
    root: f64,
    /// The fastest oscillation of d in this stage (rad/s), to size the crossing search.
    pub fastest: f64,
}

impl StageDynamics {
    pub fn new(model: &Model, stage: Stage) -> Self {
        let (stiffness, constant_force) = model.stage_coefficients(stage);
        let damping = model.damping_per_inertia();
        let drives: Vec<Drive> = model
            .harmonics
            .iter()
            .filter(|h| h.amplitude != 0.0)
            .map(|h| {
                let frequency = h.order as f64 * model.omega;
                let real = stiffness - frequency * frequency;
                let imag = damping * frequency;
                let norm = real * real + imag * imag;
                let scale = stiffness + frequency * frequency;
                let response = if norm.sqrt() <= 1e-13 * scale {
                    Response::Secular { gain: -h.amplitude / (2.0 * frequency) }
                } else {
                    Response::Steady { re: h.amplitude * real / norm, im: -h.amplitude * imag / norm }
                };
                Drive { frequency, amplitude: h.amplitude, phase: h.phase, response }
            })
            .collect();
        let discriminant = damping * damping / 4.0 - stiffness;
        let root = discriminant.abs().sqrt();
        let natural = if discriminant < 0.0 { root } else { 0.0 };
        let top_drive = drives.iter().map(|d| d.frequency).fold(0.0, f64::max);
        let fastest = natural.max(top_drive).max(1e-9);
        StageDynamics { stage, damping, stiffness, constant_force, drives, discriminant, root, fastest }
    }

    /// The particular solution (d_p, d_p') at absolute time t, tau after the stage began.
    pub fn particular(&self, t: f64, tau: f64) -> State {
        let (mut d, mut v) = if self.stiffness > 0.0 {
            (self.constant_force / self.stiffness, 0.0)
        } else if self.damping > 0.0 {
            let drift = self.constant_force / self.damping;
            (drift * tau, drift)
        } else {
            (0.5 * self.constant_force * tau * tau, self.constant_force * tau)
        };
        for drive in &self.drives {
            let (sin, cos) = (drive.frequency * t + drive.phase).sin_cos();
            match drive.response {
                Response::Steady { re, im } => {
                    d += re * sin + im * cos;
                    v += drive.frequency * (re * cos - im * sin);
                }
                Response::Secular { gain } => {
                    d += gain * tau * cos;
                    v += gain * (cos - drive.frequency * tau * sin);
                }
            }
        }
        [d, v]
    }

    /// d'' in this stage at absolute time t.
    pub fn acceleration(&self, t: f64, state: State) -> f64 {
        let mut force = self.constant_force;
        for drive in &self.drives {
            force += drive.amplitude * (drive.frequency * t + drive.phase).sin();
        }
        force - self.damping * state[1] - self.stiffness * state[0]
    }

    /// Phi(tau) = exp(A tau), A = [[0, 1], [-k_s, -c]], in closed form for every damping.
    pub fn propagator(&self, tau: f64) -> Mat2 {
        let half_c = 0.5 * self.damping;
        let (cosine, sine) = if self.discriminant < 0.0 {
            let decay = (-half_c * tau).exp();
            let (s, c) = (self.root * tau).sin_cos();
            (decay * c, decay * s / self.root)
        } else if self.root * tau < 1e-4 {
            // sinh(x)/x by its series: the exponential form cancels near critical damping.
            let x2 = (self.root * tau).powi(2);
            let decay = (-half_c * tau).exp();
            (decay * (1.0 + x2 / 2.0 + x2 * x2 / 24.0), decay * tau * (1.0 + x2 / 6.0 + x2 * x2 / 120.0))
        } else {
            // e^{-c tau/2} cosh and sinh written with decaying exponentials only (no overflow).
            let slow = ((self.root - half_c) * tau).exp();
            let fast = (-(self.root + half_c) * tau).exp();
            (0.5 * (slow + fast), 0.5 * (slow - fast) / self.root)
        };
        [[cosine + half_c * sine, sine], [-self.stiffness * sine, cosine - half_c * sine]]
    }
}

/// One stretch of motion inside a stage: the dynamics, when it began and its homogeneous part.
#[derive(Debug, Clone, Copy)]
pub struct Segment<'a> {
    pub dynamics: &'a StageDynamics,
    pub start: f64,
    homogeneous: State,
}

impl<'a> Segment<'a> {
    pub fn new(dynamics: &'a StageDynamics, start: f64, state: State) -> Self {
        let p = dynamics.particular(start, 0.0);
        Segment { dynamics, start, homogeneous: [state[0] - p[0], state[1] - p[1]] }
    }

    /// The state tau after the segment began.
    pub fn state(&self, tau: f64) -> State {
        let p = self.dynamics.particular(self.start + tau, tau);
        let phi = self.dynamics.propagator(tau);
        let h = self.homogeneous;
        [p[0] + phi[0][0] * h[0] + phi[0][1] * h[1], p[1] + phi[1][0] * h[0] + phi[1][1] * h[1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Harmonic;

    fn residual(model: &Model, stage: Stage, z0: State, tau: f64) -> f64 {
        // Check the ODE by central differences of the closed form.
        let dynamics = StageDynamics::new(model, stage);
        let seg = Segment::new(&dynamics, 0.3, z0);
        let h = 1e-4;
        let (a, b, c) = (seg.state(tau - h), seg.state(tau), seg.state(tau + h));
        let dd = (a[0] - 2.0 * b[0] + c[0]) / (h * h);
        let dv = (c[0] - a[0]) / (2.0 * h);
        assert!((dv - b[1]).abs() < 1e-6 * (1.0 + b[1].abs()), "velocity {dv} vs {}", b[1]);
        (dd - dynamics.acceleration(0.3 + tau, b)).abs()
    }

    #[test]
    fn every_damping_case_solves_its_ode() {
        let base = Model {
            harmonics: vec![
                Harmonic { order: 1, amplitude: 0.3, phase: 0.2 },
                Harmonic { order: 3, amplitude: 0.1, phase: -1.0 },
            ],
            ..Model::default()
        };
        // under, critical (c = 2 sqrt(k)), over-damped, undamped, free flight, resonance.
        let cases = [
            (0.05, 0.25, 0.8),
            (2.0, 1.0, 0.8),
            (5.0, 0.25, 0.8),
            (0.0, 0.25, 0.8),
            (0.3, 0.0, 0.8),
            (0.0, 0.0, 0.8),
            (0.0, 1.0, 1.0),
        ];
        for (damping, ratio, omega) in cases {
            let model = Model { damping, stiffness_ratio: ratio, omega, ..base.clone() };
            for stage in [Stage::Clearance, Stage::Drive, Stage::Back] {
                for tau in [0.0001 + 1e-3, 0.7, 5.0] {
                    let r = residual(&model, stage, [0.2, -0.1], tau);
                    assert!(r < 2e-5, "c={damping} a={ratio} {stage:?} tau={tau}: residual {r}");
                }
                let dynamics = StageDynamics::new(&model, stage);
                let seg = Segment::new(&dynamics, 0.3, [0.2, -0.1]);
                let s0 = seg.state(0.0);
                assert!((s0[0] - 0.2).abs() < 1e-14 && (s0[1] + 0.1).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn propagator_determinant_is_liouville() {
        let model = Model { damping: 0.7, ..Model::default() };
        let dynamics = StageDynamics::new(&model, Stage::Clearance);
        let phi = dynamics.propagator(2.5);
        let det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
        assert!((det - (-0.7f64 * 2.5).exp()).abs() < 1e-14);
    }
}
