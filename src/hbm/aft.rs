//! The alternating frequency-time transform of one signal, shared by the gear pair's balance
//! and the train's: Fourier coefficients (mean, then cos k W t and sin k W t) to N samples of
//! one base period by an inverse real FFT, samples back to coefficients by a forward one, and
//! the block of the Jacobian that the coefficients of a slope signal give.

use nalgebra::DMatrix;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// Index of the cosine coefficient of harmonic k (k >= 1) in a block of 2H + 1 unknowns (the
/// mean first); the sine follows it.
pub(crate) fn cos_index(k: usize) -> usize {
    2 * k - 1
}

/// FFT plans and buffers for N samples, made once and reused.
pub(crate) struct Aft {
    /// N.
    pub samples: usize,
    inverse: Arc<dyn ComplexToReal<f64>>,
    forward: Arc<dyn RealToComplex<f64>>,
    spectrum: Vec<Complex<f64>>,
    /// The samples: filled by [`Aft::synthesize`], or by the caller before [`Aft::analyse`].
    pub time: Vec<f64>,
    scratch_c2r: Vec<Complex<f64>>,
    scratch_r2c: Vec<Complex<f64>>,
}

impl Aft {
    /// Plans for `samples` points.
    pub fn new(samples: usize) -> Aft {
        let mut planner = RealFftPlanner::<f64>::new();
        let inverse = planner.plan_fft_inverse(samples);
        let forward = planner.plan_fft_forward(samples);
        Aft {
            samples,
            scratch_c2r: inverse.make_scratch_vec(),
            scratch_r2c: forward.make_scratch_vec(),
            spectrum: inverse.make_input_vec(),
            time: inverse.make_output_vec(),
            inverse,
            forward,
        }
    }

    /// The signal whose coefficients are `x` (2H + 1 of them) at the N samples, into `time`.
    pub fn synthesize(&mut self, x: &[f64], harmonics: usize) {
        self.spectrum.iter_mut().for_each(|c| *c = Complex::new(0.0, 0.0));
        self.spectrum[0] = Complex::new(x[0], 0.0);
        for k in 1..=harmonics {
            let (a, b) = (x[cos_index(k)], x[cos_index(k) + 1]);
            self.spectrum[k] = Complex::new(a / 2.0, -b / 2.0);
        }
        self.inverse
            .process_with_scratch(&mut self.spectrum, &mut self.time, &mut self.scratch_c2r)
            .expect("buffers come from the plan");
    }

    /// Fourier coefficients (mean, cos_l, sin_l for l = 0..=top) of the samples in `time`
    /// (which the transform overwrites).
    pub fn analyse(&mut self, top: usize) -> (f64, Vec<f64>, Vec<f64>) {
        self.forward
            .process_with_scratch(&mut self.time, &mut self.spectrum, &mut self.scratch_r2c)
            .expect("buffers come from the plan");
        let n = self.samples as f64;
        let cos = (0..=top).map(|l| 2.0 * self.spectrum[l].re / n).collect();
        let sin = (0..=top).map(|l| -2.0 * self.spectrum[l].im / n).collect();
        (self.spectrum[0].re / n, cos, sin)
    }
}

/// The derivative of the coefficients of g(t) u(t) by those of u (harmonics H), from the
/// coefficients of g up to 2H (`analyse(2 * harmonics)` of g's samples): the nonlinear force's
/// Jacobian block where g is the slope of the force along u.
pub(crate) fn product_matrix(g0: f64, gc: &[f64], gs: &[f64], harmonics: usize) -> DMatrix<f64> {
    // (1/N) sum g cos(l t) and (1/N) sum g sin(l t) for any integer l.
    let ch = |l: i64| if l == 0 { g0 } else { gc[l.unsigned_abs() as usize] / 2.0 };
    let sh = |l: i64| if l == 0 { 0.0 } else { l.signum() as f64 * gs[l.unsigned_abs() as usize] / 2.0 };
    let n = 2 * harmonics + 1;
    let mut jac = DMatrix::zeros(n, n);
    jac[(0, 0)] = ch(0);
    for m in 1..=harmonics as i64 {
        let (cm, sm) = (cos_index(m as usize), cos_index(m as usize) + 1);
        jac[(0, cm)] = ch(m);
        jac[(0, sm)] = sh(m);
    }
    for k in 1..=harmonics as i64 {
        let (ck, sk) = (cos_index(k as usize), cos_index(k as usize) + 1);
        jac[(ck, 0)] = 2.0 * ch(k);
        jac[(sk, 0)] = 2.0 * sh(k);
        for m in 1..=harmonics as i64 {
            let (cm, sm) = (cos_index(m as usize), cos_index(m as usize) + 1);
            jac[(ck, cm)] = ch(k - m) + ch(k + m);
            jac[(ck, sm)] = sh(m + k) + sh(m - k);
            jac[(sk, cm)] = sh(k + m) + sh(k - m);
            jac[(sk, sm)] = ch(k - m) - ch(k + m);
        }
    }
    jac
}
