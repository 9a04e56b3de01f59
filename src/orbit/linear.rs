//! The exact flow of a linear system of any size under a mean force and harmonic forces,
//!
//! ```text
//! M q'' + C q' + K q = F0 + sum_h F_h sin(h w t + phi_h),
//! ```
//!
//! in closed form: with z = (q, q') and the forcing's own oscillators (1, sin, cos of each
//! harmonic) appended, the system is w' = A w with constant A, so the state after tau is
//! exp(A tau) w (Van Loan's augmented exponential). No particular solution is solved for, so a
//! singular K (a free mode drifting under a mean force) and an undamped resonance are exact too.
//! In every combination of contact stages a gear train is such a system: its exact flow is
//! made of these pieces.

use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::space::Space;
use nalgebra::{DMatrix, DVector};

/// One harmonic force: F_h sin(h w t + phi_h).
#[derive(Debug, Clone, PartialEq)]
pub struct Forcing {
    /// The order h: the force turns at h w.
    pub order: u32,
    /// F_h, one entry per coordinate.
    pub amplitude: DVector<f64>,
    /// phi_h, in radians.
    pub phase: f64,
}

/// A linear system M q'' + C q' + K q = F0 + sum_h F_h sin(h w t + phi_h) of n coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// M, symmetric positive definite.
    pub mass: DMatrix<f64>,
    /// C.
    pub damping: DMatrix<f64>,
    /// K (may be singular).
    pub stiffness: DMatrix<f64>,
    /// F0.
    pub mean_force: DVector<f64>,
    /// The harmonic forces.
    pub harmonics: Vec<Forcing>,
    /// w, the fundamental frequency of the forcing, in rad/s.
    pub omega: f64,
}

impl LinearSystem {
    /// The number of coordinates n.
    pub fn coordinates(&self) -> usize {
        self.mass.nrows()
    }

    /// The excitation period 2 pi / w.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }

    /// Refuses a system that means nothing: matrices not n x n, vectors not n long, entries not
    /// finite, M not symmetric positive definite, w not positive.
    pub fn validate(&self) -> Result<()> {
        let n = self.coordinates();
        if n == 0 {
            return Err(Error::Input("the mass matrix is empty: a system has at least one coordinate".into()));
        }
        for (name, m) in [("mass", &self.mass), ("damping", &self.damping), ("stiffness", &self.stiffness)] {
            if m.nrows() != n || m.ncols() != n {
                return Err(Error::Input(format!("`{name}` is {}x{}: it must be {n}x{n}", m.nrows(), m.ncols())));
            }
            if let Some(i) = m.iter().position(|x| !x.is_finite()) {
                return Err(Error::Input(format!("`{name}` entry ({}, {}) is not finite", i % n + 1, i / n + 1)));
            }
        }
        let forces = std::iter::once(("mean_force".to_string(), &self.mean_force))
            .chain(self.harmonics.iter().map(|h| (format!("harmonic of order {}", h.order), &h.amplitude)));
        for (name, f) in forces {
            if f.len() != n || !f.iter().all(|x| x.is_finite()) {
                return Err(Error::Input(format!("`{name}` must be {n} finite numbers (it has {})", f.len())));
            }
        }
        if let Some(h) = self.harmonics.iter().find(|h| h.order == 0 || !h.phase.is_finite()) {
            return Err(Error::Input(format!(
                "a harmonic has order {} and phase {}: the order must be at least 1, the phase finite",
                h.order, h.phase
            )));
        }
        let scale = self.mass.amax();
        if (&self.mass - self.mass.transpose()).amax() > 1e-12 * scale {
            return Err(Error::Input("`mass` is not symmetric".into()));
        }
        if self.mass.clone().cholesky().is_none() {
            return Err(Error::Input("`mass` is not positive definite".into()));
        }
        if !(self.omega > 0.0 && self.omega.is_finite()) {
            return Err(Error::Parameter {
                field: "omega".into(),
                value: self.omega,
                allowed: "> 0 and finite".into(),
            });
        }
        Ok(())
    }
}

/// The closed-form flow of a [`LinearSystem`]: a state is (q, q'), 2n numbers.
#[derive(Debug, Clone)]
pub struct LinearFlow {
    /// The augmented generator: (q, q', then s times 1, sin and cos of each harmonic's phase).
    generator: DMatrix<f64>,
    /// The frequency and phase of each harmonic: its oscillator's phase at t is nu t + phi.
    oscillators: Vec<(f64, f64)>,
    /// 2n.
    dimension: usize,
    /// s, the size the forcing's oscillators run at (the largest of M^-1 F0 and M^-1 F_h).
    scale: f64,
}

impl LinearFlow {
    /// The flow of `system`, refused where the system means nothing.
    pub fn new(system: &LinearSystem) -> Result<Self> {
        system.validate()?;
        let n = system.coordinates();
        let h = system.harmonics.len();
        let size = 2 * n + 1 + 2 * h;
        let inverse_mass = system.mass.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| {
            Error::Input("`mass` is not positive definite".into()) // validated above; kept as an error
        })?;
        let mut a = DMatrix::zeros(size, size);
        a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-&inverse_mass * &system.stiffness));
        a.view_mut((n, n), (n, n)).copy_from(&(-&inverse_mass * &system.damping));
        // The forcing's oscillators run at the forces' own size s, their columns divided by s:
        // a generator whose force columns were 1e36 beside rates of 1 lost the motion in the
        // exponential's squarings (its norm sets how many).
        let pushes: Vec<DVector<f64>> = std::iter::once(&system.mean_force)
            .chain(system.harmonics.iter().map(|f| &f.amplitude))
            .map(|f| &inverse_mass * f)
            .collect();
        let largest = pushes.iter().fold(0.0f64, |m, p| m.max(p.amax()));
        let scale = if largest > 0.0 && largest.is_finite() { largest } else { 1.0 };
        a.view_mut((n, 2 * n), (n, 1)).copy_from(&(&pushes[0] / scale));
        let mut oscillators = Vec::with_capacity(h);
        for (k, forcing) in system.harmonics.iter().enumerate() {
            let (sin, cos) = (2 * n + 1 + 2 * k, 2 * n + 2 + 2 * k);
            let nu = forcing.order as f64 * system.omega;
            a.view_mut((n, sin), (n, 1)).copy_from(&(&pushes[k + 1] / scale));
            // d/dt sin = nu cos, d/dt cos = -nu sin.
            a[(sin, cos)] = nu;
            a[(cos, sin)] = -nu;
            oscillators.push((nu, forcing.phase));
        }
        Ok(LinearFlow { generator: a, oscillators, dimension: 2 * n, scale })
    }

    /// The number of state entries, 2n.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The augmented generator A: w' = A w.
    pub fn generator(&self) -> &DMatrix<f64> {
        &self.generator
    }

    /// The augmented state at t: z, then s times 1 and each oscillator's (sin, cos).
    pub fn augmented(&self, t: f64, z: &DVector<f64>) -> DVector<f64> {
        let mut w = DVector::zeros(self.generator.nrows());
        w.rows_mut(0, self.dimension).copy_from(z);
        w[self.dimension] = self.scale;
        for (k, &(nu, phase)) in self.oscillators.iter().enumerate() {
            let (s, c) = (nu * t + phase).sin_cos();
            w[self.dimension + 1 + 2 * k] = self.scale * s;
            w[self.dimension + 2 + 2 * k] = self.scale * c;
        }
        w
    }

    /// exp(A tau), on the augmented state.
    pub fn propagator(&self, tau: f64) -> DMatrix<f64> {
        (&self.generator * tau).exp()
    }

    /// The state transition matrix over tau: the state block of [`Self::propagator`]. The
    /// forcing's oscillators never feel the state (A is block upper triangular), so it is the
    /// exponential of A's state block alone: 2n wide instead of 2n + 1 + 2h (a fifth of the
    /// work for two coordinates and one harmonic).
    pub fn state_propagator(&self, tau: f64) -> DMatrix<f64> {
        let d = self.dimension;
        (self.generator.view((0, 0), (d, d)) * tau).exp()
    }

    /// The integral over [0, tau] of the state (q, q') from the augmented state `w0`:
    /// the lower-left block of exp([[A, 0], [P, 0]] tau) applied to w0 (Van Loan, P = [I 0]
    /// the state's rows), exact where samples would only approximate it.
    pub fn integral(&self, tau: f64, w0: &DVector<f64>) -> DVector<f64> {
        // Only the state's rows are wanted: [[A, 0], [P, 0]] with P = [I 0] picking them, 2n
        // rows narrower than the whole [[A, 0], [I, 0]].
        let (size, d) = (self.generator.nrows(), self.dimension);
        let mut big = DMatrix::zeros(size + d, size + d);
        big.view_mut((0, 0), (size, size)).copy_from(&(&self.generator * tau));
        big.view_mut((size, 0), (d, d)).copy_from(&(DMatrix::identity(d, d) * tau));
        let e = big.exp();
        (e.view((size, 0), (d, size)) * w0).into_owned()
    }

    /// The state at t1 from z at t0.
    fn advance(&self, t0: f64, z: &DVector<f64>, t1: f64) -> DVector<f64> {
        (self.propagator(t1 - t0) * self.augmented(t0, z)).rows(0, self.dimension).into_owned()
    }
}

impl Flow<DVector<f64>> for LinearFlow {
    fn run(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
    ) -> Result<FlowResult<DVector<f64>>> {
        super::check_run(t0, &z0, t1, times, self.dimension)?;
        // Each sample from the state at t0, not from the previous sample: no error carried on.
        let samples = times.iter().map(|&t| self.advance(t0, &z0, t)).collect();
        let propagator = self.propagator(t1 - t0);
        let end = (&propagator * self.augmented(t0, &z0)).rows(0, self.dimension).into_owned();
        if !end.is_finite() {
            return Err(Error::NotFinite { t: t1 });
        }
        let jacobian = jacobian.then(|| propagator.view((0, 0), (self.dimension, self.dimension)).into_owned());
        Ok(FlowResult { end, jacobian, samples, crossings: 0 })
    }
}
