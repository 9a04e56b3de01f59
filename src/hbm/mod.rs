//! Multi-term harmonic balance (Kim, Rook & Singh 2005): the mean and H cosine/sine pairs of
//! the base frequency W = w / nu, the restoring force by alternating frequency-time (inverse
//! real FFT to N samples, fs there, forward FFT back), and the Jacobian through the same
//! transform: the Fourier coefficients of fs'(d(t)) give every entry of dF/dx.

pub(crate) mod aft;
pub mod continuation;
pub(crate) mod coverage;
pub mod newton;

use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::model::{Model, Restoring};
use aft::{cos_index, product_matrix, Aft};
use nalgebra::{DMatrix, DVector};

/// The balance equations of one model at one harmonic count, with FFT plans and scratch
/// buffers made once and reused.
pub struct Balance {
    /// H, the number of harmonics of the base frequency W = w / nu.
    pub harmonics: usize,
    /// nu, the period in excitation periods (the base frequency is w / nu).
    pub nu: u32,
    /// N, the time samples per period for the FFT (a power of two, at least 4H + 4).
    pub samples: usize,
    damping: f64,
    /// K / I and the model's displacement scale: the residual is judged against
    /// (K / I) (scale + max |x|), the same for the model scaled in (d, b, forces).
    stiffness: f64,
    reference: f64,
    /// fs compiled into its linear pieces.
    fs: Restoring,
    /// fs(u) = u + offset in first contact on the drive and on the back side:
    /// -(1 - alpha) b+ and (1 - alpha) b-.
    contact_offsets: [f64; 2],
    /// (K/I) k(t) at each sample, and e(t) there: both depend on the sample's phase only.
    stiffness_at: Vec<f64>,
    shift_at: Vec<f64>,
    /// Forcing coefficients per unknown (mean, then cos/sin of k W).
    forcing: DVector<f64>,
    /// The coefficients of e(t) at each harmonic where the damping acts on u = d - e (the
    /// damper then sees x - e: its drive C e' grows with w, so it stays in the residual).
    damped_shift: Option<DVector<f64>>,
    aft: Aft,
    /// d at the samples, kept while the transform's samples are reused for fs and fs'.
    displacement: Vec<f64>,
}

/// dR/dx and dR/dw.
pub(crate) type Derivatives = (DMatrix<f64>, DVector<f64>);

/// The AFT samples N used for `harmonics` H when `requested` are asked for: the Jacobian needs
/// the coefficients of fs'(d) up to 2H, so N >= 4H + 4; a count below that is refused, a count
/// that is not a power of two is rounded up to the next one, and 0 takes the smallest allowed.
pub fn samples_used(harmonics: usize, requested: usize) -> Result<usize> {
    let least = 4 * harmonics + 4;
    if requested != 0 && requested < least {
        return Err(Error::Input(format!(
            "harmonic balance samples = {requested} is too few for harmonics H = {harmonics}: at least 4H+4 = {least} \
             (0 takes 8H)"
        )));
    }
    Ok(requested.max(least).next_power_of_two())
}

impl Balance {
    /// `samples` as [`samples_used`] takes them.
    pub fn new(model: &Model, harmonics: usize, nu: u32, samples: usize) -> Result<Self> {
        model.validate()?;
        if harmonics == 0 || nu == 0 {
            return Err(Error::Input("harmonic balance needs harmonics >= 1 and nu >= 1".into()));
        }
        let samples = samples_used(harmonics, samples)?;
        let n = 2 * harmonics + 1;
        let mut forcing = DVector::zeros(n);
        forcing[0] = model.mean_force;
        for h in &model.harmonics {
            // Fp sin(j w t + phi) = Fp sin(phi) cos(j nu W t) + Fp cos(phi) sin(j nu W t)
            let k = h.order as usize * nu as usize;
            if k <= harmonics {
                forcing[cos_index(k)] += h.amplitude * h.phase.sin();
                forcing[cos_index(k) + 1] += h.amplitude * h.phase.cos();
            }
        }
        let damped_shift = (model.damping_on == crate::model::DampingOn::Transmission).then(|| {
            let mut e = DVector::zeros(n);
            for term in &model.transmission_error {
                // e_n cos(k W t + psi) = e_n cos(psi) cos(k W t) - e_n sin(psi) sin(k W t)
                let k = (term.order * model.mesh_order) as usize * nu as usize;
                if k <= harmonics {
                    e[cos_index(k)] += term.amplitude * term.phase.cos();
                    e[cos_index(k) + 1] -= term.amplitude * term.phase.sin();
                }
            }
            e
        });
        Ok(Balance {
            harmonics,
            nu,
            damped_shift,
            samples,
            damping: model.damping_per_inertia(),
            stiffness: model.stiffness_per_inertia(),
            reference: model.displacement_scale(),
            fs: model.restoring_function(),
            contact_offsets: [
                -(1.0 - model.stiffness_ratio) * model.drive_clearance,
                (1.0 - model.stiffness_ratio) * model.back_clearance,
            ],
            // Sample i of one base period nu T is at excitation phase 2 pi nu i / N.
            stiffness_at: (0..samples)
                .map(|i| {
                    let theta = std::f64::consts::TAU * (nu as f64) * i as f64 / samples as f64;
                    model.stiffness_per_inertia() * model.mesh_stiffness_at_phase(theta)
                })
                .collect(),
            shift_at: (0..samples)
                .map(|i| {
                    let theta = std::f64::consts::TAU * (nu as f64) * i as f64 / samples as f64;
                    model.transmission_error_at_phase(theta)
                })
                .collect(),
            forcing,
            aft: Aft::new(samples),
            displacement: vec![0.0; samples],
        })
    }

    /// The number of unknowns, 2H + 1: the mean and a cosine and sine per harmonic.
    pub fn unknowns(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// What a residual at x is measured against.
    pub fn residual_scale(&self, x: &DVector<f64>) -> f64 {
        self.stiffness * (self.reference + x.amax())
    }

    /// The model's displacement scale, the unit of x along a branch.
    pub fn reference(&self) -> f64 {
        self.reference
    }

    /// How far damping lets a linear resonance near w amplify the static response:
    /// (K/I) / ((C/I) w), at least 1; 1 without damping, where nothing bounds a resonance.
    pub fn damped_amplification(&self, omega: f64) -> f64 {
        if self.damping > 0.0 && omega > 0.0 {
            (self.stiffness / (self.damping * omega)).max(1.0)
        } else {
            1.0
        }
    }

    /// The residual R(x, w) and, when asked, dR/dx and dR/dw.
    pub fn evaluate(&mut self, x: &DVector<f64>, omega: f64, jacobian: bool) -> (DVector<f64>, Option<Derivatives>) {
        let h = self.harmonics;
        let n = self.unknowns();
        let base = omega / self.nu as f64;
        self.aft.synthesize(x.as_slice(), h);
        self.displacement.copy_from_slice(&self.aft.time);
        // Nonlinear force (K/I) k(t) fs(d - e(t)) in time, back to coefficients.
        for (i, (slot, &di)) in self.aft.time.iter_mut().zip(&self.displacement).enumerate() {
            *slot = self.stiffness_at[i] * self.fs.value(di - self.shift_at[i]);
        }
        let (f0, fc, fs) = self.aft.analyse(h);
        let mut r = DVector::zeros(n);
        r[0] = f0 - self.forcing[0];
        for k in 1..=h {
            let kw = k as f64 * base;
            let (a, b) = (x[cos_index(k)], x[cos_index(k) + 1]);
            let (da, db) = self.damped(k, a, b);
            r[cos_index(k)] = -kw * kw * a + self.damping * kw * db + fc[k] - self.forcing[cos_index(k)];
            r[cos_index(k) + 1] = -kw * kw * b - self.damping * kw * da + fs[k] - self.forcing[cos_index(k) + 1];
        }
        if !jacobian {
            return (r, None);
        }
        // g = (K/I) k(t) fs'(d - e(t)): its coefficients up to 2H give dF/dx.
        for (i, (slot, &di)) in self.aft.time.iter_mut().zip(&self.displacement).enumerate() {
            *slot = self.stiffness_at[i] * self.fs.slope(di - self.shift_at[i]);
        }
        let (g0, gc, gs) = self.aft.analyse(2 * h);
        let mut jac = product_matrix(g0, &gc, &gs, h);
        for k in 1..=h {
            let (ck, sk) = (cos_index(k), cos_index(k) + 1);
            let kw = k as f64 * base;
            jac[(ck, ck)] -= kw * kw;
            jac[(sk, sk)] -= kw * kw;
            jac[(ck, sk)] += self.damping * kw;
            jac[(sk, ck)] -= self.damping * kw;
        }
        // dR/dw through W = w / nu.
        let mut dw = DVector::zeros(n);
        for k in 1..=h {
            let kk = k as f64 / self.nu as f64;
            let (a, b) = (x[cos_index(k)], x[cos_index(k) + 1]);
            let (da, db) = self.damped(k, a, b);
            dw[cos_index(k)] = -2.0 * kk * kk * omega * a + self.damping * kk * db;
            dw[cos_index(k) + 1] = -2.0 * kk * kk * omega * b - self.damping * kk * da;
        }
        (r, Some((jac, dw)))
    }

    /// The cosine and sine coefficients at harmonic k the damper acts on: those of d, or of
    /// u = d - e where the damping acts on u.
    fn damped(&self, k: usize, a: f64, b: f64) -> (f64, f64) {
        match &self.damped_shift {
            Some(e) => (a - e[cos_index(k)], b - e[cos_index(k) + 1]),
            None => (a, b),
        }
    }

    /// The unknowns as a series in time (base w / nu).
    pub fn series(&self, x: &DVector<f64>, omega: f64) -> Series {
        let orders: Vec<u32> = (1..=self.harmonics as u32).collect();
        Series {
            base: omega / self.nu as f64,
            mean: x[0],
            sine: (1..=self.harmonics).map(|k| x[cos_index(k) + 1]).collect(),
            cosine: (1..=self.harmonics).map(|k| x[cos_index(k)]).collect(),
            orders,
        }
    }

    /// Unknowns from any series whose base is w / nu times an integer (harmonics beyond H drop).
    pub fn unknowns_from(&self, series: &Series, omega: f64) -> DVector<f64> {
        let mut x = DVector::zeros(self.unknowns());
        x[0] = series.mean;
        let ratio = series.base / (omega / self.nu as f64);
        for ((&k, &s), &c) in series.orders.iter().zip(&series.sine).zip(&series.cosine) {
            let kk = (k as f64 * ratio).round() as usize;
            if kk >= 1 && kk <= self.harmonics && ((k as f64 * ratio) - kk as f64).abs() < 1e-9 {
                x[cos_index(kk)] = c;
                x[cos_index(kk) + 1] = s;
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        let model = Model { omega: 0.9, ..Model::default() }.with_half_backlash(0.1);
        let mut balance = Balance::new(&model, 6, 1, 64).unwrap();
        let mut x =
            DVector::from_fn(balance.unknowns(), |i, _| 0.05 / (1.0 + i as f64) * if i % 3 == 0 { -1.0 } else { 1.0 });
        x[1] = 0.3;
        let (r0, jw) = balance.evaluate(&x, 0.9, true);
        let (jac, dw) = jw.unwrap();
        let h = 1e-7;
        for j in 0..balance.unknowns() {
            let mut xp = x.clone();
            xp[j] += h;
            let (rp, _) = balance.evaluate(&xp, 0.9, false);
            for i in 0..balance.unknowns() {
                let fd = (rp[i] - r0[i]) / h;
                // Samples near |d| = b switch slope under the step: a loose but real check.
                assert!((fd - jac[(i, j)]).abs() < 2e-2, "J[{i},{j}] = {} vs fd {fd}", jac[(i, j)]);
            }
        }
        let (rp, _) = balance.evaluate(&x, 0.9 + h, false);
        for i in 0..balance.unknowns() {
            assert!(((rp[i] - r0[i]) / h - dw[i]).abs() < 1e-5);
        }
    }
}
