//! Gear trains: several coupled coordinates with several clearances,
//!
//! ```text
//! M q'' + C q' + K q + sum_j w_j k_j fs_j(w_j . q) = F0 + sum_h F_h sin(h w t + phi_h),
//! ```
//!
//! each clearance j acting along its relative displacement u_j = w_j . q with its own fs_j (the
//! gear pair's: a clearance of slope alpha, first contact beyond b+ and -b-, further stages; a
//! side may have no contact at all). In every combination of contact regions the train is
//! linear, so its motion is exact ([`crate::orbit::piecewise`]). A train is written as
//! matrices ([`Train`]) or assembled from gears, meshes and shafts ([`builder`]); its steady
//! states, sweeps and runs are in [`steady`].

pub mod attractors;
pub mod balance;
pub mod boundary;
pub mod branch;
pub mod builder;
pub mod check;
pub mod compare;
pub mod file;
pub mod map;
mod measures;
pub mod parameters;
pub mod section;
pub mod solver;
pub mod steady;
pub mod table;
pub mod thresholds;

use crate::error::{Error, Result};
use crate::model::{ContactStage, Restoring, Side};
use crate::orbit::linear::{Forcing, LinearSystem};
use crate::orbit::piecewise::{Clearance, PiecewiseSystem};
use nalgebra::{DMatrix, DVector};

/// One side of a clearance: contact beyond this distance from u = 0, or none at all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// Contact beyond this clearance (b+ on the drive side, b- on the back side).
    At(f64),
    /// No contact on this side: fs keeps the clearance's slope (a unilateral spring).
    None,
}

impl Contact {
    /// The clearance, where this side has contact.
    pub fn clearance(self) -> Option<f64> {
        match self {
            Contact::At(b) => Some(b),
            Contact::None => None,
        }
    }
}

/// One clearance of a train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainClearance {
    /// w_j: u_j = w_j . q (one entry per coordinate).
    pub direction: DVector<f64>,
    /// k_j, the contact stiffness.
    pub stiffness: f64,
    /// alpha_j, the slope of fs_j inside the clearance, relative to k_j.
    pub stiffness_ratio: f64,
    /// b+_j: contact when u_j > b+_j.
    pub drive: Contact,
    /// b-_j: contact when u_j < -b-_j.
    pub back: Contact,
    /// Further contact stages beyond either side's clearance.
    pub stages: Vec<ContactStage>,
}

impl TrainClearance {
    /// fs_j compiled into regions.
    pub fn restoring(&self) -> Restoring {
        Restoring::with_sides(self.stiffness_ratio, self.drive.clearance(), self.back.clearance(), &self.stages)
    }

    /// Refuses a clearance that means nothing (`at` names it in the message).
    fn validate(&self, n: usize, at: &str) -> Result<()> {
        let bad = |field: &str, value: f64, allowed: &str| Error::Parameter {
            field: format!("{at}.{field}"),
            value,
            allowed: allowed.into(),
        };
        if self.direction.len() != n || !self.direction.iter().all(|x| x.is_finite()) || self.direction.amax() == 0.0 {
            let field = format!("{at}.direction");
            return Err(Error::field(&field, format!("{field} must be {n} finite numbers, not all zero")));
        }
        if !(self.stiffness > 0.0 && self.stiffness.is_finite()) {
            return Err(bad("stiffness", self.stiffness, "> 0 and finite"));
        }
        if !(self.stiffness_ratio >= 0.0 && self.stiffness_ratio.is_finite()) {
            return Err(bad("stiffness_ratio", self.stiffness_ratio, ">= 0 and finite (as a gear pair's alpha)"));
        }
        for (name, side) in [("drive_clearance", self.drive), ("back_clearance", self.back)] {
            if let Contact::At(b) = side {
                if !b.is_finite() {
                    return Err(bad(name, b, "finite, or \"none\" for no contact"));
                }
            }
        }
        if let (Contact::At(p), Contact::At(m)) = (self.drive, self.back) {
            if p + m < 0.0 {
                return Err(Error::field(
                    at,
                    format!("{at}: drive_clearance + back_clearance = {p} + {m} must be at least 0 (the gap's width)"),
                ));
            }
        }
        for (i, stage) in self.stages.iter().enumerate() {
            let (side, name) = match stage.side {
                Side::Drive => (self.drive, "drive_clearance"),
                Side::Back => (self.back, "back_clearance"),
            };
            let Some(b) = side.clearance() else {
                return Err(Error::field(
                    at,
                    format!("{at}.stages[{}]: a stage on a side with no contact ({name} = \"none\")", i + 1),
                ));
            };
            if !(stage.at > b && stage.at.is_finite()) {
                return Err(bad(&format!("stages[{}].at", i + 1), stage.at, &format!("> {name} = {b} and finite")));
            }
            if !(stage.stiffness >= 0.0 && stage.stiffness.is_finite()) {
                return Err(bad(&format!("stages[{}].stiffness", i + 1), stage.stiffness, ">= 0 and finite"));
            }
        }
        Ok(())
    }
}

/// A gear train in matrix form.
#[derive(Debug, Clone, PartialEq)]
pub struct Train {
    /// Each coordinate's name (a mesh or a shaft of a built train; `q1`, `q2`, ... otherwise).
    pub names: Vec<String>,
    /// M, symmetric positive definite.
    pub mass: DMatrix<f64>,
    /// C, symmetric.
    pub damping: DMatrix<f64>,
    /// K, symmetric (may be singular: the clearances may carry all the stiffness).
    pub stiffness: DMatrix<f64>,
    /// F0.
    pub mean_force: DVector<f64>,
    /// The harmonic forces F_h sin(h w t + phi_h).
    pub harmonics: Vec<Forcing>,
    /// w, the excitation frequency in rad/s.
    pub omega: f64,
    /// The clearances.
    pub clearances: Vec<TrainClearance>,
}

/// The most coordinates a train may have.
pub(crate) const MAX_COORDINATES: usize = 32;

/// The most clearances a train may have.
pub(crate) const MAX_CLEARANCES: usize = 8;

impl Train {
    /// n, the number of coordinates.
    pub fn coordinates(&self) -> usize {
        self.mass.nrows()
    }

    /// The excitation period 2 pi / w.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }

    /// The linear part: M, C, K and the forces.
    pub fn linear(&self) -> LinearSystem {
        LinearSystem {
            mass: self.mass.clone(),
            damping: self.damping.clone(),
            stiffness: self.stiffness.clone(),
            mean_force: self.mean_force.clone(),
            // A phase of 1e300 added to h w t would swamp it: reduced once, exactly, as a gear
            // pair's is when read.
            harmonics: self
                .harmonics
                .iter()
                .map(|h| Forcing { phase: crate::model::reduce_phase(h.phase), ..h.clone() })
                .collect(),
            omega: self.omega,
        }
    }

    /// The train as the exact flow takes it.
    pub fn system(&self) -> PiecewiseSystem {
        PiecewiseSystem {
            linear: self.linear(),
            clearances: self
                .clearances
                .iter()
                .map(|c| Clearance { direction: c.direction.clone(), stiffness: c.stiffness, restoring: c.restoring() })
                .collect(),
        }
    }

    /// Refuses a train that means nothing, naming the field and its allowed range.
    pub fn validate(&self) -> Result<()> {
        let n = self.coordinates();
        if n > MAX_COORDINATES {
            return Err(Error::Input(format!("{n} coordinates: a train has at most {MAX_COORDINATES}")));
        }
        if self.names.len() != n {
            return Err(Error::Input(format!("{} names for {n} coordinates", self.names.len())));
        }
        self.linear().validate()?;
        // Sizes as a gear pair's (forces, clearances, phases within 1e100): their squares stay
        // far inside the doubles.
        let limit = crate::model::MAX_SIZE;
        let sizes = self
            .mean_force
            .iter()
            .enumerate()
            .map(|(i, f)| (format!("mean_force.{}", i + 1), *f))
            .chain(self.harmonics.iter().enumerate().flat_map(|(k, h)| {
                let amplitudes = h
                    .amplitude
                    .iter()
                    .enumerate()
                    .map(move |(i, f)| (format!("harmonic.{}.amplitude.{}", k + 1, i + 1), *f));
                amplitudes.chain(std::iter::once((format!("harmonic.{}.phase", k + 1), h.phase)))
            }))
            .chain(self.clearances.iter().enumerate().flat_map(|(j, c)| {
                let sides = [("drive_clearance", c.drive.clearance()), ("back_clearance", c.back.clearance())];
                sides.into_iter().filter_map(move |(side, b)| Some((format!("clearance.{}.{side}", j + 1), b?)))
            }));
        for (field, value) in sizes {
            if value.is_nan() || value.abs() > limit {
                return Err(Error::Parameter { field, value, allowed: format!("-{limit:e} to {limit:e}") });
            }
        }
        for (name, m) in [("damping", &self.damping), ("stiffness", &self.stiffness)] {
            if (m - m.transpose()).amax() > 1e-12 * m.amax() {
                return Err(Error::field(name, format!("`{name}` is not symmetric")));
            }
        }
        if self.clearances.is_empty() || self.clearances.len() > MAX_CLEARANCES {
            return Err(Error::Input(format!(
                "{} clearances: a train has 1 to {MAX_CLEARANCES} (a train with none is linear)",
                self.clearances.len()
            )));
        }
        for (j, c) in self.clearances.iter().enumerate() {
            c.validate(n, &format!("clearance.{}", j + 1))?;
        }
        self.system().validate()?;
        // A direction with no stiffness even with every clearance in contact drifts freely: a
        // rigid-body mode, which a train is written without.
        let contact = self.contact_stiffness();
        let eigen = nalgebra::SymmetricEigen::new(contact);
        let largest = eigen.eigenvalues.amax();
        if let Some(k) = eigen.eigenvalues.iter().position(|&e| e <= 1e-12 * largest) {
            let mode = eigen.eigenvectors.column(k);
            let shown: Vec<String> = mode.iter().map(|x| format!("{:.3}", x / mode.amax())).collect();
            return Err(Error::Input(format!(
                "the coordinates move freely along [{}]: no stiffness there even with every clearance in contact (a rigid-body mode; write the train without it, in relative coordinates)",
                shown.join(", ")
            )));
        }
        Ok(())
    }

    /// K + sum_j k_j w_j w_j^T: the stiffness with every clearance in first contact (slope 1).
    pub fn contact_stiffness(&self) -> DMatrix<f64> {
        let mut contact = self.stiffness.clone();
        for c in &self.clearances {
            contact += &c.direction * c.direction.transpose() * c.stiffness;
        }
        contact
    }

    /// The fastest natural frequency of the train in its stiffest contact (every clearance on
    /// its stiffest side or stage): sqrt of the largest eigenvalue of M^-1 K_max, in rad/time.
    pub fn fastest_frequency(&self) -> f64 {
        let mut stiffest = self.stiffness.clone();
        for c in &self.clearances {
            let slope = c.restoring().slopes.iter().fold(0.0f64, |m, s| m.max(s.abs()));
            stiffest += &c.direction * c.direction.transpose() * (c.stiffness * slope);
        }
        // M^-1 K is similar to L^-1 K L^-T (M = L L^T): symmetric, so its eigenvalues are real.
        let Some(cholesky) = self.mass.clone().cholesky() else { return f64::NAN };
        let l_inverse = cholesky.l().try_inverse().unwrap_or_else(|| DMatrix::from_element(1, 1, f64::NAN));
        let reduced = &l_inverse * stiffest * l_inverse.transpose();
        let reduced = (&reduced + reduced.transpose()) * 0.5;
        nalgebra::SymmetricEigen::new(reduced).eigenvalues.amax().sqrt()
    }

    /// Refuses a run over `span` with more than [`crate::model::MAX_OSCILLATIONS`]
    /// oscillations of the fastest frequency, or a train with more than
    /// [`crate::model::MAX_OSCILLATIONS_PER_PERIOD`] of them per excitation
    /// period, before any work starts (as for a gear pair); `what` names the run.
    pub fn check_run(&self, span: f64, what: &str) -> Result<()> {
        use crate::model::{MAX_OSCILLATIONS, MAX_OSCILLATIONS_PER_PERIOD};
        let fastest = self.fastest_frequency();
        let per_period = fastest * self.period() / std::f64::consts::TAU;
        if per_period.is_nan() || per_period > MAX_OSCILLATIONS_PER_PERIOD {
            return Err(Error::Input(format!(
                "the train's fastest frequency ({fastest:.4e} rad/time) makes {per_period:.4e} oscillations per excitation period (w = {}); at most {MAX_OSCILLATIONS_PER_PERIOD:.0e}: raise w, or lower a stiffness or raise an inertia",
                self.omega
            )));
        }
        let total = fastest * span / std::f64::consts::TAU;
        if !(span.is_finite() && total <= MAX_OSCILLATIONS) {
            return Err(Error::Input(format!(
                "{what} spans {:.4e} excitation periods, {total:.4e} oscillations of the train's fastest frequency; at most {MAX_OSCILLATIONS:.0e} in one run",
                span / self.period()
            )));
        }
        Ok(())
    }

    /// The displacement scale every tolerance of the train is relative to: the response the
    /// forces give the train with every clearance in first contact (the static deflection
    /// under F0 and each harmonic's amplitude at its frequency, summed, largest over the
    /// coordinates); for an unforced train the smallest positive clearance, else 1. It scales
    /// with the forces and the clearances alike, and never comes from a breakpoint the motion
    /// does not reach while the train is forced.
    pub fn displacement_scale(&self) -> f64 {
        let contact = self.contact_stiffness();
        let n = self.coordinates();
        let response = |nu: f64, force: &DVector<f64>| -> f64 {
            // (K_c - nu^2 M + i nu C) x = F, solved as a real system of 2n.
            let mut a = DMatrix::zeros(2 * n, 2 * n);
            let real = &contact - &self.mass * (nu * nu);
            let imaginary = &self.damping * nu;
            a.view_mut((0, 0), (n, n)).copy_from(&real);
            a.view_mut((n, n), (n, n)).copy_from(&real);
            a.view_mut((0, n), (n, n)).copy_from(&(-&imaginary));
            a.view_mut((n, 0), (n, n)).copy_from(&imaginary);
            let mut b = DVector::zeros(2 * n);
            b.rows_mut(0, n).copy_from(force);
            a.lu().solve(&b).map_or(0.0, |x| (0..n).map(|i| x[i].hypot(x[n + i])).fold(0.0, f64::max))
        };
        let mut forced = response(0.0, &self.mean_force);
        for h in &self.harmonics {
            forced += response(h.order as f64 * self.omega, &h.amplitude);
        }
        if forced > 0.0 && forced.is_finite() {
            return forced;
        }
        let nearest = self
            .clearances
            .iter()
            .flat_map(|c| c.restoring().knots)
            .map(f64::abs)
            .filter(|k| *k > 0.0)
            .fold(f64::INFINITY, f64::min);
        if nearest.is_finite() {
            nearest
        } else {
            1.0
        }
    }

    /// The units of a state's entries: the displacement scale for each q_i, times w for q_i'.
    pub fn units(&self) -> DVector<f64> {
        let (n, d) = (self.coordinates(), self.displacement_scale());
        DVector::from_fn(2 * n, |i, _| if i < n { d } else { d * self.omega })
    }

    /// The largest length the train holds (its scale, its breakpoints): what a motion may
    /// reach without growing without bound.
    pub fn reach_scale(&self) -> f64 {
        let knots = self.clearances.iter().flat_map(|c| c.restoring().knots).map(f64::abs).fold(0.0, f64::max);
        self.displacement_scale().max(knots)
    }

    /// No damping at all.
    pub fn undamped(&self) -> bool {
        self.damping.amax() == 0.0
    }

    /// u_j and u_j' of clearance j at state z = (q, q').
    pub fn gap(&self, j: usize, z: &DVector<f64>) -> (f64, f64) {
        let (w, n) = (&self.clearances[j].direction, self.coordinates());
        (w.dot(&z.rows(0, n)), w.dot(&z.rows(n, n)))
    }

    /// Sets one scalar by its key (see [`Train::get`] for the keys). The train is checked
    /// afterwards: a refused value leaves it as it was.
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        let mut changed = self.clone();
        *changed.slot(key)? = value;
        if let Some((name, i, j)) = matrix_key(key) {
            if i != j {
                // M, C and K are symmetric: the mirrored entry follows.
                let m = changed.matrix_mut(name).expect("a matrix key names a matrix");
                m[(j, i)] = value;
            }
        }
        changed.validate()?;
        *self = changed;
        Ok(())
    }

    /// One scalar by its key: `omega`; `mass.I.J`, `damping.I.J`, `stiffness.I.J` (setting one
    /// sets its mirror too); `mean_force.I`; `harmonic.H.amplitude.I`, `harmonic.H.phase`
    /// (the H-th harmonic as listed, not the one of order H); `clearance.J.stiffness`, `.stiffness_ratio`,
    /// `.drive_clearance`, `.back_clearance` (a side with contact), `.direction.I`. Indices
    /// count from 1.
    pub fn get(&self, key: &str) -> Result<f64> {
        self.clone().slot(key).map(|v| *v)
    }

    fn matrix_mut(&mut self, name: &str) -> Option<&mut DMatrix<f64>> {
        match name {
            "mass" => Some(&mut self.mass),
            "damping" => Some(&mut self.damping),
            "stiffness" => Some(&mut self.stiffness),
            _ => None,
        }
    }

    /// The place a key names.
    fn slot(&mut self, key: &str) -> Result<&mut f64> {
        let n = self.coordinates();
        let unknown = || {
            Error::Input(format!(
                "unknown train key `{key}`: the keys are omega, mass.I.J, damping.I.J, stiffness.I.J, \
                 mean_force.I, harmonic.H.amplitude.I, harmonic.H.phase, clearance.J.stiffness, \
                 clearance.J.stiffness_ratio, clearance.J.drive_clearance, clearance.J.back_clearance, \
                 clearance.J.direction.I (indices from 1)"
            ))
        };
        let parts: Vec<&str> = key.split('.').collect();
        if let Some((name, i, j)) = matrix_key(key) {
            if i >= n || j >= n {
                return Err(Error::Input(format!("`{key}`: an index is not within 1 to {n}")));
            }
            return Ok(&mut self.matrix_mut(name).expect("a matrix key names a matrix")[(i, j)]);
        }
        match parts.as_slice() {
            ["omega"] => Ok(&mut self.omega),
            ["mean_force", i] => {
                let i = index(key, i, n)?;
                Ok(&mut self.mean_force[i])
            }
            ["harmonic", h, rest @ ..] => {
                let h = index(key, h, self.harmonics.len())?;
                let harmonic = &mut self.harmonics[h];
                match rest {
                    ["phase"] => Ok(&mut harmonic.phase),
                    ["amplitude", i] => {
                        let i = index(key, i, n)?;
                        Ok(&mut harmonic.amplitude[i])
                    }
                    _ => Err(unknown()),
                }
            }
            ["clearance", j, rest @ ..] => {
                let j = index(key, j, self.clearances.len())?;
                let c = &mut self.clearances[j];
                match rest {
                    ["stiffness"] => Ok(&mut c.stiffness),
                    ["stiffness_ratio"] => Ok(&mut c.stiffness_ratio),
                    ["direction", i] => {
                        let i = index(key, i, n)?;
                        Ok(&mut c.direction[i])
                    }
                    [side @ ("drive_clearance" | "back_clearance")] => {
                        let contact = if *side == "drive_clearance" { &mut c.drive } else { &mut c.back };
                        match contact {
                            Contact::At(b) => Ok(b),
                            Contact::None => Err(Error::Input(format!(
                                "`{key}`: that side has no contact (\"none\"); give it one in the preset"
                            ))),
                        }
                    }
                    _ => Err(unknown()),
                }
            }
            _ => Err(unknown()),
        }
    }
}

/// The 0-based index of a key's 1-based `text` among `count` (`key` names it in the error).
pub(crate) fn index(key: &str, text: &str, count: usize) -> Result<usize> {
    match text.parse::<usize>() {
        Ok(i) if (1..=count).contains(&i) => Ok(i - 1),
        _ if count == 0 => Err(Error::Input(format!("`{key}`: there are none to set"))),
        _ if count == 1 => Err(Error::Input(format!("`{key}`: {text} is not 1, the only one"))),
        _ => Err(Error::Input(format!("`{key}`: {text} is not within 1 to {count}"))),
    }
}

/// A key `mass.I.J`, `damping.I.J` or `stiffness.I.J`: the matrix and its 0-based entry.
fn matrix_key(key: &str) -> Option<(&str, usize, usize)> {
    let mut parts = key.split('.');
    let name = parts.next()?;
    if !matches!(name, "mass" | "damping" | "stiffness") {
        return None;
    }
    let i: usize = parts.next()?.parse().ok()?;
    let j: usize = parts.next()?.parse().ok()?;
    (parts.next().is_none() && i >= 1 && j >= 1).then(|| (name, i - 1, j - 1))
}
