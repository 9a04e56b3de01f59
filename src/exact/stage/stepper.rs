//! The fixed-step advance of one segment's closed form: the state, its acceleration and the
//! transmission error at every search or sampling step, with one 2x2 product and one rotation
//! per harmonic instead of sin, cos and exp (re-seeded from the closed form every [`RESEED`]
//! steps).

use super::{add_drive, affine, turn, Segment, Wave, RESEED};
use crate::linalg::Mat2;
use crate::model::State;

/// The state, its acceleration and e, e', e'' along a segment at fixed steps, without
/// transcendental calls: the homogeneous part moves by a fixed propagator and forced column,
/// each harmonic by a fixed rotation. Re-seeded from the closed form every few dozen steps.
pub struct Stepper<'s, 'a> {
    segment: &'s Segment<'a>,
    waves: &'s [Wave],
    /// The time since the segment began, at the current step.
    pub tau: f64,
    step: f64,
    propagator: Mat2,
    forced: State,
    /// Phi(tau) h + f G(tau).
    homogeneous: State,
    /// (sin, cos) of each drive's and each wave's phase now.
    phasors: Vec<[f64; 2]>,
    turns: Vec<[f64; 2]>,
    since_seed: u32,
}

impl<'s, 'a> Stepper<'s, 'a> {
    /// A stepper at tau0 with step h; the piece's own search step comes with its propagator
    /// and rotations precomputed.
    pub fn new(segment: &'s Segment<'a>, waves: &'s [Wave], tau0: f64, step: f64) -> Self {
        let d = segment.dynamics;
        let (propagator, forced, turns) = if step == d.step {
            (d.step_propagator, d.step_forced, d.drive_turns.iter().chain(&d.wave_turns).copied().collect::<Vec<_>>())
        } else {
            let (phi, forced) = d.flow(step);
            (
                phi,
                forced,
                d.drives
                    .iter()
                    .map(|x| turn(x.frequency * step))
                    .chain(waves.iter().map(|w| turn(w.frequency * step)))
                    .collect(),
            )
        };
        let mut stepper = Stepper {
            segment,
            waves,
            tau: tau0,
            step,
            propagator,
            forced,
            homogeneous: [0.0; 2],
            phasors: Vec::with_capacity(turns.len()),
            turns,
            since_seed: 0,
        };
        stepper.seed(tau0);
        stepper
    }

    /// Puts the stepper at tau from the closed form.
    pub fn seed(&mut self, tau: f64) {
        let s = self.segment;
        let t = s.start + tau;
        self.tau = tau;
        let (phi, forced) = s.dynamics.flow(tau);
        self.homogeneous = affine(&phi, forced, s.dynamics.constant_force, s.homogeneous);
        self.phasors.clear();
        for x in &s.dynamics.drives {
            self.phasors.push(turn(x.frequency * t + x.phase));
        }
        for w in self.waves {
            self.phasors.push(turn(w.frequency * t + w.phase));
        }
        self.since_seed = 0;
    }

    /// One step on.
    pub fn advance(&mut self) {
        self.since_seed += 1;
        if self.since_seed >= RESEED {
            self.seed(self.tau + self.step);
            return;
        }
        self.tau += self.step;
        self.homogeneous =
            affine(&self.propagator, self.forced, self.segment.dynamics.constant_force, self.homogeneous);
        for (p, r) in self.phasors.iter_mut().zip(&self.turns) {
            // sin(a + b), cos(a + b).
            *p = [p[0] * r[1] + p[1] * r[0], p[1] * r[1] - p[0] * r[0]];
        }
    }

    /// (d, d', d'') here. Inlined: it runs at every scan step of the flow's hot loop, and
    /// without the hint the compiler's partition can leave it a call (11 % of a sweep).
    #[inline]
    pub fn motion(&self) -> [f64; 3] {
        let d = self.segment.dynamics;
        let mut z = [0.0, 0.0];
        let mut force = d.constant_force;
        for (drive, p) in d.drives.iter().zip(&self.phasors) {
            add_drive(drive, p[0], p[1], self.tau, &mut z);
            force += drive.amplitude * p[0];
        }
        let (pos, vel) = (z[0] + self.homogeneous[0], z[1] + self.homogeneous[1]);
        [pos, vel, force - d.damping * vel - d.stiffness * pos]
    }

    /// e, e', e'' here.
    pub fn wave(&self) -> [f64; 3] {
        let mut out = [0.0; 3];
        let offset = self.segment.dynamics.drives.len();
        for (w, p) in self.waves.iter().zip(&self.phasors[offset..]) {
            out[0] += w.amplitude * p[1];
            out[1] -= w.amplitude * w.frequency * p[0];
            out[2] -= w.amplitude * w.frequency * w.frequency * p[1];
        }
        out
    }
}
