//! The closed-form solution inside one linear piece: a region of fs and a phase of the mesh
//! stiffness, where the equation is `d'' + c d' + k_s d = f_s + sum_j A_j sin(W_j t + phi_j)`
//! (the excitation harmonics, and the transmission error entering as k_s e(t)).
//!
//! z(t_s + tau) = z_p(t_s + tau, tau) + Phi(tau) (z(t_s) - z_p(t_s, 0)) + f_s G(tau), with
//! Phi the 2x2 propagator of the homogeneous part, z_p the harmonics' particular part and
//! G(tau) = (int_0^tau Phi_12, Phi_12(tau)) the response to the constant force from rest. The
//! constant force is never written as a particular part f_s / k_s: that cancels against the
//! homogeneous part as k_s or c goes to zero (alpha = 1e-20 gave d = 0). Phi and G are taken
//! from the roots mu of mu^2 + c mu + k_s = 0 in forms that keep their relative accuracy in
//! every limit: the slow root as -k_s / (c/2 + r), expm1 for the separation of the roots, a
//! Taylor series while |mu| tau <= 1. Every case is closed-form: under-, critically and
//! over-damped, k_s = 0 (free flight), C = 0 and undamped resonance (a secular particular
//! part). A [`Stepper`] advances the same closed form by a fixed step with one 2x2 product
//! and one rotation per harmonic, so a search or a row of samples calls no sin, cos or exp.

mod stepper;

pub use stepper::Stepper;

use crate::linalg::{mat_vec, Mat2};
use crate::model::{CosineTerm, Model, State};

/// Search steps per period of the fastest oscillation: small enough that no interval holds two
/// extrema of the gap, so a grazing touch shows as a sign change of its rate.
pub(crate) const STEPS_PER_PERIOD: f64 = 16.0;

/// Below this |mu| tau the forced displacement is taken by its Taylor series; above, the
/// closed forms lose at most eps / SERIES_REACH^2 of it (1 - Phi_11 is about (|mu| tau)^2 / 2).
const SERIES_REACH: f64 = 0.05;

/// Steps a stepper takes before it re-seeds from the closed form (bounds round-off growth).
const RESEED: u32 = 64;

#[derive(Debug, Clone, Copy)]
enum Response {
    /// d_p = re sin(theta) + im cos(theta).
    Steady { re: f64, im: f64 },
    /// Undamped resonance, W^2 = k_s: d_p = gain tau cos(theta).
    Secular { gain: f64 },
}

/// A sinusoidal forcing term `amplitude sin(frequency t + phase)` with its particular response.
#[derive(Debug, Clone, Copy)]
pub struct Drive {
    /// The forcing's frequency, in rad/s.
    pub frequency: f64,
    /// The forcing's amplitude (a force over inertia).
    pub amplitude: f64,
    /// The forcing's phase, in radians.
    pub phase: f64,
    response: Response,
}

/// One term of e(t) = sum amplitude cos(frequency t + phase), with absolute frequency.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wave {
    /// The term's absolute frequency n z w, in rad/s.
    pub frequency: f64,
    /// The term's amplitude, in the units of d.
    pub amplitude: f64,
    /// The term's phase, in radians.
    pub phase: f64,
}

/// The transmission-error terms of a model at absolute frequencies.
pub(crate) fn waves(model: &Model, terms: &[CosineTerm]) -> Vec<Wave> {
    terms
        .iter()
        .filter(|t| t.amplitude != 0.0)
        .map(|t| Wave { frequency: t.order as f64 * model.mesh_frequency(), amplitude: t.amplitude, phase: t.phase })
        .collect()
}

/// e, e', e'' at absolute time t.
pub(crate) fn wave_sum(waves: &[Wave], t: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for w in waves {
        let (s, c) = (w.frequency * t + w.phase).sin_cos();
        out[0] += w.amplitude * c;
        out[1] -= w.amplitude * w.frequency * s;
        out[2] -= w.amplitude * w.frequency * w.frequency * c;
    }
    out
}

/// The roots of mu^2 + c mu + k_s = 0 in the form each closed form needs.
#[derive(Debug, Clone, Copy)]
enum Roots {
    /// c^2 < 4 k_s: mu = -c/2 +- i omega.
    Complex { omega: f64 },
    /// c^2 >= 4 k_s: mu = slow, slow - 2 r; `slow` = -k_s / (c/2 + r) without cancellation.
    Real { slow: f64, r: f64 },
}

/// The linear dynamics of one piece, with its particular solution and its search step
/// precomputed.
#[derive(Debug, Clone)]
pub(crate) struct StageDynamics {
    /// The region of fs this piece belongs to.
    pub region: usize,
    damping: f64,
    stiffness: f64,
    constant_force: f64,
    drives: Vec<Drive>,
    roots: Roots,
    /// The largest |mu|: below 1 / tau the closed forms are taken by their Taylor series.
    rate: f64,
    /// The search step, its propagator and forced column, and each drive's and wave's
    /// rotation over it.
    pub step: f64,
    step_propagator: Mat2,
    step_forced: State,
    drive_turns: Vec<[f64; 2]>,
    wave_turns: Vec<[f64; 2]>,
}

impl StageDynamics {
    /// The piece of `region` with fs slope `slope` and offset `offset` (relative to K) under
    /// mesh stiffness `k`.
    pub fn new(model: &Model, region: usize, slope: f64, offset: f64, k: f64, waves: &[Wave]) -> Self {
        let k_over_i = model.stiffness_per_inertia() * k;
        let stiffness = k_over_i * slope;
        let constant_force = model.mean_force - k_over_i * offset;
        let damping = model.damping_per_inertia();
        let mut forcing: Vec<(f64, f64, f64)> = model
            .excitation()
            .iter()
            .filter(|h| h.amplitude != 0.0)
            .map(|h| (h.order as f64 * model.omega, h.amplitude, h.phase))
            .collect();
        if stiffness != 0.0 {
            // k_s e(t): cos(x) = sin(x + pi/2).
            forcing.extend(
                waves.iter().map(|w| (w.frequency, stiffness * w.amplitude, w.phase + std::f64::consts::FRAC_PI_2)),
            );
        }
        let drives: Vec<Drive> = forcing
            .into_iter()
            .map(|(frequency, amplitude, phase)| {
                let real = stiffness - frequency * frequency;
                let imag = damping * frequency;
                let norm = real * real + imag * imag;
                let scale = stiffness + frequency * frequency;
                let response = if norm.sqrt() <= 1e-13 * scale {
                    Response::Secular { gain: -amplitude / (2.0 * frequency) }
                } else {
                    Response::Steady { re: amplitude * real / norm, im: -amplitude * imag / norm }
                };
                Drive { frequency, amplitude, phase, response }
            })
            .collect();
        let half_c = 0.5 * damping;
        let discriminant = half_c * half_c - stiffness;
        let (roots, rate) = if discriminant < 0.0 {
            (Roots::Complex { omega: (-discriminant).sqrt() }, stiffness.sqrt())
        } else {
            let r = discriminant.sqrt();
            let sum = half_c + r;
            let slow = if sum > 0.0 { -stiffness / sum } else { 0.0 };
            (Roots::Real { slow, r }, sum)
        };
        let natural = match roots {
            Roots::Complex { omega } => omega,
            Roots::Real { .. } => 0.0,
        };
        let top_drive = drives.iter().map(|d| d.frequency).fold(0.0, f64::max);
        let top_wave = waves.iter().map(|w| w.frequency).fold(0.0, f64::max);
        // At least w (the period every run is cut by), so the search keeps its steps per period
        // whatever the time scale.
        let fastest = natural.max(top_drive).max(top_wave).max(model.omega);
        let step = std::f64::consts::TAU / fastest / STEPS_PER_PERIOD;
        let mut dynamics = StageDynamics {
            region,
            damping,
            stiffness,
            constant_force,
            drive_turns: drives.iter().map(|d| turn(d.frequency * step)).collect(),
            wave_turns: waves.iter().map(|w| turn(w.frequency * step)).collect(),
            drives,
            roots,
            rate,
            step,
            step_propagator: [[1.0, 0.0], [0.0, 1.0]],
            step_forced: [0.0, 0.0],
        };
        (dynamics.step_propagator, dynamics.step_forced) = dynamics.flow(step);
        dynamics
    }

    /// The particular solution of the harmonics (d_p, d_p') at absolute time t, tau after the
    /// piece began.
    pub fn particular(&self, t: f64, tau: f64) -> State {
        self.particular_and_force(t, tau).0
    }

    /// The particular solution at t and the force f_s + sum A_j sin(W_j t + phi_j) there,
    /// from one sin and cos per drive.
    fn particular_and_force(&self, t: f64, tau: f64) -> (State, f64) {
        let mut z = [0.0, 0.0];
        let mut force = self.constant_force;
        for drive in &self.drives {
            let (sin, cos) = (drive.frequency * t + drive.phase).sin_cos();
            add_drive(drive, sin, cos, tau, &mut z);
            force += drive.amplitude * sin;
        }
        (z, force)
    }

    /// d'' in this piece at absolute time t.
    pub fn acceleration(&self, t: f64, state: State) -> f64 {
        let mut force = self.constant_force;
        for drive in &self.drives {
            force += drive.amplitude * (drive.frequency * t + drive.phase).sin();
        }
        force - self.damping * state[1] - self.stiffness * state[0]
    }

    /// Phi(tau) = exp(A tau), A = [[0, 1], [-k_s, -c]], in closed form for every damping.
    pub fn propagator(&self, tau: f64) -> Mat2 {
        self.flow(tau).0
    }

    /// Phi(tau) and the forced column G(tau) = int_0^tau Phi(s) ds (0, 1)^T: the state a unit
    /// constant force reaches from rest.
    fn flow(&self, tau: f64) -> (Mat2, State) {
        let half_c = 0.5 * self.damping;
        let k = self.stiffness;
        // S = Phi_12 is the divided difference of e^{mu tau} over the two roots; with real roots
        // Phi = [[e1 - mu1 S, S], [-k S, e2 + mu1 S]], e_i = e^{mu_i tau}, mu1 the slow root.
        let (phi, sine) = match self.roots {
            Roots::Complex { omega } => {
                let decay = (-half_c * tau).exp();
                let (s, c) = (omega * tau).sin_cos();
                let sine = decay * s / omega;
                let cosine = decay * c;
                ([[cosine + half_c * sine, sine], [-k * sine, cosine - half_c * sine]], sine)
            }
            Roots::Real { slow, r } => {
                let e1 = (slow * tau).exp();
                // (1 - e^{-2 r tau}) / (2 r) by expm1: exact as the roots merge (critical damping).
                let spread = if r > 0.0 { -(-2.0 * r * tau).exp_m1() / (2.0 * r) } else { tau };
                let sine = e1 * spread;
                let fast = slow - 2.0 * r;
                let e2 = (fast * tau).exp();
                // Phi_11 = e1 - mu1 S (a sum: mu1 <= 0), Phi_22 = e2 + mu1 S.
                ([[e1 - slow * sine, sine], [-k * sine, e2 + slow * sine]], sine)
            }
        };
        (phi, [self.forced_position(tau, phi[0][0]), sine])
    }

    /// int_0^tau Phi_12: the displacement a unit constant force makes from rest, with
    /// Phi_11(tau) given.
    fn forced_position(&self, tau: f64, phi_11: f64) -> f64 {
        let reach = self.rate * tau;
        if reach <= SERIES_REACH {
            // Taylor series of y'' + c y' + k y = 1, y(0) = y'(0) = 0, in b_n = a_n tau^n:
            // b_{n+2} = (-c tau (n + 1) b_{n+1} - k tau^2 b_n) / ((n + 2)(n + 1)). Every term is
            // at most reach^n / n! of the first: a dozen terms reach the rounding.
            let (ct, kt) = (self.damping * tau, self.stiffness * tau * tau);
            let (mut previous, mut current) = (0.0, 0.5 * tau * tau);
            let mut sum = current;
            for n in 1..24 {
                let next = (-ct * (n + 1) as f64 * current - kt * previous) / ((n + 2) * (n + 1)) as f64;
                sum += next;
                // Two terms in a row: with c = 0 every odd one is zero.
                if next.abs().max(current.abs()) <= 1e-17 * sum.abs() {
                    break;
                }
                (previous, current) = (current, next);
            }
            return sum;
        }
        match self.roots {
            // Roots apart by at least half their mean: the divided difference of
            // int_0^tau e^{mu s} ds, each by expm1, cancels by less than a digit.
            Roots::Real { slow, r } if r >= 0.5 * (0.5 * self.damping) => {
                let integral = |mu: f64| if mu == 0.0 { tau } else { (mu * tau).exp_m1() / mu };
                (integral(slow) - integral(slow - 2.0 * r)) / (2.0 * r)
            }
            // k >= 3/4 |mu|^2 here and |mu| tau > 1: 1 - Phi_11 is of order one.
            _ => (1.0 - phi_11) / self.stiffness,
        }
    }

    /// What bounds the motion over the whole piece from a homogeneous start: the steady
    /// drives' amplitudes plus the homogeneous part, whose energy never grows (c >= 0).
    fn envelope(&self, homogeneous: State) -> Envelope {
        let (mut reach, mut speed) = (0.0, 0.0);
        for drive in &self.drives {
            match drive.response {
                Response::Steady { re, im } => {
                    let amplitude = re.hypot(im);
                    reach += amplitude;
                    speed += amplitude * drive.frequency;
                }
                // Undamped resonance grows without bound.
                Response::Secular { .. } => return Envelope::default(),
            }
        }
        let [d, v] = homogeneous;
        if self.stiffness > 0.0 {
            // About the static deflection f / k: a loose bound where k is small, never a
            // value the motion is computed from.
            let centre = self.constant_force / self.stiffness;
            let d = d - centre;
            let energy = v * v + self.stiffness * d * d;
            Envelope {
                reach: Some((centre, reach + (energy / self.stiffness).sqrt())),
                speed: Some(speed + energy.sqrt()),
            }
        } else if self.damping > 0.0 {
            // Free flight: d drifts, but d' = drift + v e^{-c tau} + the drives stays bounded.
            Envelope { reach: None, speed: Some(speed + (self.constant_force / self.damping).abs() + v.abs()) }
        } else {
            Envelope::default()
        }
    }
}

/// Bounds on a piece's motion, where it has them: d within centre +- reach, |d'| below speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Envelope {
    /// (centre, reach): d stays within centre +- reach; None where d is unbounded (free flight).
    pub reach: Option<(f64, f64)>,
    /// A bound on |d'|, where there is one.
    pub speed: Option<f64>,
}

fn turn(angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [s, c]
}

fn add_drive(drive: &Drive, sin: f64, cos: f64, tau: f64, z: &mut State) {
    match drive.response {
        Response::Steady { re, im } => {
            z[0] += re * sin + im * cos;
            z[1] += drive.frequency * (re * cos - im * sin);
        }
        Response::Secular { gain } => {
            z[0] += gain * tau * cos;
            z[1] += gain * (cos - drive.frequency * tau * sin);
        }
    }
}

/// Phi h + f G: the homogeneous start moved by the propagator, and the constant force's part.
fn affine(phi: &Mat2, forced: State, force: f64, homogeneous: State) -> State {
    let h = mat_vec(phi, homogeneous);
    [h[0] + force * forced[0], h[1] + force * forced[1]]
}

/// One stretch of motion inside a piece: the dynamics, when it began and its homogeneous part.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Segment<'a> {
    /// The piece's dynamics the segment moves under.
    pub dynamics: &'a StageDynamics,
    /// The time the segment began.
    pub start: f64,
    /// The start state less the harmonics' particular part.
    homogeneous: State,
    /// The particular part's displacement at the start.
    particular: f64,
    /// The state it began in: returned as it was at tau = 0, not rebuilt from its parts.
    initial: State,
}

impl<'a> Segment<'a> {
    /// The segment of `dynamics` that begins at time `start` in `state`.
    pub fn new(dynamics: &'a StageDynamics, start: f64, state: State) -> Self {
        let p = dynamics.particular(start, 0.0);
        Segment { dynamics, start, homogeneous: [state[0] - p[0], state[1] - p[1]], particular: p[0], initial: state }
    }

    /// The state tau after the segment began.
    pub fn state(&self, tau: f64) -> State {
        let [d, v, _] = self.motion(tau);
        [d, v]
    }

    /// (d, d', d'') tau after the segment began.
    pub fn motion(&self, tau: f64) -> [f64; 3] {
        let dynamics = self.dynamics;
        let (p, force) = dynamics.particular_and_force(self.start + tau, tau);
        let (d, v) = if tau == 0.0 {
            (self.initial[0], self.initial[1])
        } else {
            let (phi, forced) = dynamics.flow(tau);
            let h = affine(&phi, forced, dynamics.constant_force, self.homogeneous);
            (p[0] + h[0], p[1] + h[1])
        };
        [d, v, force - dynamics.damping * v - dynamics.stiffness * d]
    }

    /// How finely d is resolved near the start: the rounding of the particular and
    /// homogeneous parts it is the sum of, and of e (`wave`) it is compared with.
    pub fn rounding(&self, wave: f64) -> f64 {
        let drives: f64 = self
            .dynamics
            .drives
            .iter()
            .map(|d| match d.response {
                Response::Steady { re, im } => re.abs() + im.abs(),
                Response::Secular { .. } => 0.0,
            })
            .sum();
        32.0 * f64::EPSILON * (self.particular.abs() + self.homogeneous[0].abs() + drives + wave.abs())
    }

    /// What bounds d and d' for the whole segment.
    pub fn envelope(&self) -> Envelope {
        self.dynamics.envelope(self.homogeneous)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Harmonic;

    fn piece(model: &Model, slope: f64, offset: f64) -> StageDynamics {
        StageDynamics::new(model, 0, slope, offset, 1.0, &[])
    }

    fn residual(model: &Model, slope: f64, z0: State, tau: f64) -> f64 {
        // Check the ODE by central differences of the closed form.
        let dynamics = piece(model, slope, 0.1);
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
        for (damping, slope, omega) in cases {
            let model = Model { damping, omega, ..base.clone() };
            for tau in [0.0001 + 1e-3, 0.7, 5.0] {
                let r = residual(&model, slope, [0.2, -0.1], tau);
                assert!(r < 2e-5, "c={damping} slope={slope} tau={tau}: residual {r}");
            }
            let dynamics = piece(&model, slope, 0.1);
            let seg = Segment::new(&dynamics, 0.3, [0.2, -0.1]);
            let s0 = seg.state(0.0);
            assert!((s0[0] - 0.2).abs() < 1e-14 && (s0[1] + 0.1).abs() < 1e-14);
        }
    }

    #[test]
    fn propagator_determinant_is_liouville() {
        let model = Model { damping: 0.7, ..Model::default() };
        let phi = piece(&model, 0.25, 0.0).propagator(2.5);
        let det = phi[0][0] * phi[1][1] - phi[0][1] * phi[1][0];
        assert!((det - (-0.7f64 * 2.5).exp()).abs() < 1e-14);
    }

    #[test]
    fn the_stepper_follows_the_closed_form_and_the_envelope_holds() {
        let model = Model {
            harmonics: vec![
                Harmonic { order: 1, amplitude: 0.3, phase: 0.2 },
                Harmonic { order: 5, amplitude: 0.1, phase: 1.0 },
            ],
            transmission_error: vec![CosineTerm { order: 2, amplitude: 0.02, phase: 0.4 }],
            ..Model::default()
        };
        let waves = waves(&model, &model.transmission_error);
        for (damping, slope) in [(0.05, 1.0), (3.0, 1.0), (0.0, 0.25), (0.4, 0.0)] {
            let model = Model { damping, ..model.clone() };
            let dynamics = StageDynamics::new(&model, 0, slope, 0.05, 1.3, &waves);
            let seg = Segment::new(&dynamics, 1.7, [0.3, -0.2]);
            let mut stepper = Stepper::new(&seg, &waves, 0.2, dynamics.step);
            let envelope = seg.envelope();
            for k in 0..300 {
                let tau = stepper.tau;
                let want = seg.state(tau);
                let got = stepper.motion();
                let e = wave_sum(&waves, seg.start + tau);
                assert!(
                    (got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12,
                    "step {k}: {got:?} vs {want:?}"
                );
                assert!((got[2] - dynamics.acceleration(seg.start + tau, want)).abs() < 1e-11);
                let w = stepper.wave();
                assert!((w[0] - e[0]).abs() < 1e-14 && (w[1] - e[1]).abs() < 1e-13 && (w[2] - e[2]).abs() < 1e-12);
                if let Some((centre, reach)) = envelope.reach {
                    assert!((want[0] - centre).abs() <= reach);
                }
                if let Some(speed) = envelope.speed {
                    assert!(want[1].abs() <= speed, "{} > {speed}", want[1]);
                }
                stepper.advance();
            }
        }
    }

    /// G(tau) = (int_0^tau Phi_12, Phi_12) against a fine Simpson rule of Phi_12 in every case
    /// and on both sides of each switch between its forms (the series below |mu| tau = 0.05, the
    /// separated roots, 1 - Phi_11 over k), relative to its own size.
    #[test]
    fn the_forced_column_is_the_integral_of_the_propagator_in_every_case() {
        // (damping, slope): under, critical, over, near-critical, free flight, undamped free,
        // stiffness and damping near zero, undamped.
        let cases = [
            (0.05, 1.0),
            (2.0, 1.0),
            (5.0, 1.0),
            (2.0, 0.999),
            (0.3, 0.0),
            (0.0, 0.0),
            (0.05, 1e-20),
            (1e-20, 1e-20),
            (0.0, 0.25),
            (1e-18, 0.0),
        ];
        for (damping, slope) in cases {
            let model = Model { damping, ..Model::default() };
            let dynamics = piece(&model, slope, 0.0);
            let rate = dynamics.rate.max(1e-3);
            for reach in [0.01, 0.049, 0.051, 0.5, 1.0, 3.0, 20.0] {
                let tau = reach / rate;
                let (phi, forced) = dynamics.flow(tau);
                assert_eq!(forced[1], phi[0][1]);
                let n = 20_000;
                let h = tau / n as f64;
                let s = |k: usize| dynamics.propagator(k as f64 * h)[0][1];
                let simpson: f64 = (0..n / 2).map(|i| h / 3.0 * (s(2 * i) + 4.0 * s(2 * i + 1) + s(2 * i + 2))).sum();
                let error = (forced[0] - simpson).abs() / simpson.abs();
                assert!(
                    error < 1e-12,
                    "c = {damping}, slope = {slope}, tau = {tau}: {} vs {simpson} ({error:e})",
                    forced[0]
                );
            }
        }
    }
}
