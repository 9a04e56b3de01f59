//! The residual of J and its Gauss-Newton normal equations through real FFTs, never the
//! N x n Jacobian. With the basis phi_k (the mean, sin k w t, cos k w t) sampled as B,
//! L0 = d^2/dt^2 + (C/I) d/dt acting on the coefficients as the block-diagonal D and
//! g_i = (K/I) fs'(d(t_i)), the Jacobian is J = weight (B D + diag(g) B), so
//!
//!   J^T J = weight^2 (D^T M(1) D + M(g) D + D^T M(g) + M(g^2)),
//!   J^T r = weight^2 (D^T B^T E + B^T (g E)),
//!
//! where M(h) = B^T diag(h) B reads the DFT of h at the sums and differences of the orders
//! (modulo N, so the discrete sums are exact) and B^T v reads the DFT of v at the orders.
//! One evaluation costs two inverse and, for the normal equations, four forward transforms:
//! O(N log N + n^3) instead of the dense O(N n^2).

use super::grid::Grid;
use super::solver::LeastSquares;
use crate::spectrum::real_fft_plans;
use nalgebra::{DMatrix, DVector};
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealToComplex};
use std::sync::Arc;

/// The residual on the grid with FFT plans and buffers made once.
pub(super) struct Spectral {
    pub grid: Grid,
    /// D.
    operator: DMatrix<f64>,
    /// D^T M(1) D: the part of J^T J / weight^2 that does not depend on the point.
    linear: DMatrix<f64>,
    forward: Arc<dyn RealToComplex<f64>>,
    inverse: Arc<dyn ComplexToReal<f64>>,
    forward_scratch: Vec<Complex<f64>>,
    inverse_scratch: Vec<Complex<f64>>,
    /// One-sided spectra: the input of the inverse transform, then two outputs of the forward.
    coefficients: Vec<Complex<f64>>,
    spectra: [Vec<Complex<f64>>; 2],
    /// d(t_i), E(t_i), g_i at the point `at`, and a buffer the forward transform may destroy.
    displacement: Vec<f64>,
    residual: Vec<f64>,
    slope: Vec<f64>,
    work: Vec<f64>,
    at: Option<DVector<f64>>,
    /// M(g), M(g^2), M(g) D for the slopes `gram_slope`, and the two projections B^T E,
    /// B^T (g E).
    grams: [DMatrix<f64>; 3],
    gram_slope: Option<Vec<f64>>,
    projections: [DVector<f64>; 2],
}

impl Spectral {
    pub fn new(grid: Grid) -> Self {
        let (n, unknowns) = (grid.samples(), grid.unknowns());
        let (forward, inverse) = real_fft_plans(n);
        let operator = grid.operator();
        let mut spectral = Spectral {
            forward_scratch: forward.make_scratch_vec(),
            inverse_scratch: inverse.make_scratch_vec(),
            coefficients: inverse.make_input_vec(),
            spectra: [forward.make_output_vec(), forward.make_output_vec()],
            displacement: vec![0.0; n],
            residual: vec![0.0; n],
            slope: vec![0.0; n],
            work: vec![0.0; n],
            at: None,
            grams: std::array::from_fn(|_| DMatrix::zeros(unknowns, unknowns)),
            gram_slope: None,
            projections: std::array::from_fn(|_| DVector::zeros(unknowns)),
            linear: DMatrix::zeros(unknowns, unknowns),
            operator,
            forward,
            inverse,
            grid,
        };
        // M(1) like every other M(h), from the DFT of ones: N at index 0.
        spectral.spectra[0][0] = Complex::new(n as f64, 0.0);
        let mut gram = DMatrix::zeros(unknowns, unknowns);
        TrigSums::new(&spectral.spectra[0], &spectral.grid).gram(&mut gram);
        spectral.linear = spectral.operator.transpose() * gram * &spectral.operator;
        spectral
    }

    /// The forward transform of `work` into `spectra[slot]` (`work` is used up).
    fn transform(&mut self, slot: usize) {
        self.forward
            .process_with_scratch(&mut self.work, &mut self.spectra[slot], &mut self.forward_scratch)
            .expect("buffers come from the plan");
    }

    /// The samples of the series with coefficients `c` (mean, then sin and cos per order)
    /// into `out`.
    fn synthesize(
        inverse: &dyn ComplexToReal<f64>,
        orders: &[u32],
        c: &DVector<f64>,
        spectrum: &mut [Complex<f64>],
        scratch: &mut [Complex<f64>],
        out: &mut [f64],
    ) {
        spectrum.iter_mut().for_each(|x| *x = Complex::new(0.0, 0.0));
        spectrum[0] = Complex::new(c[0], 0.0);
        for (j, &k) in orders.iter().enumerate() {
            // a sin + b cos = 2 Re[(b - i a) / 2 e^{i k theta}]; the grid keeps k below N / 2.
            spectrum[k as usize] = Complex::new(c[2 + 2 * j] / 2.0, -c[1 + 2 * j] / 2.0);
        }
        inverse.process_with_scratch(spectrum, out, scratch).expect("buffers come from the plan");
    }

    /// E(t_i) at the last point evaluated, unweighted.
    #[cfg(test)]
    pub fn residual(&self) -> &[f64] {
        &self.residual
    }
}

impl LeastSquares for Spectral {
    fn unknowns(&self) -> usize {
        self.grid.unknowns()
    }

    fn cost(&mut self, p: &DVector<f64>) -> f64 {
        let inverse = self.inverse.as_ref();
        let orders = &self.grid.orders;
        let (spectrum, scratch) = (&mut self.coefficients, &mut self.inverse_scratch);
        Self::synthesize(inverse, orders, p, spectrum, scratch, &mut self.displacement);
        // L0 d, which E starts from.
        Self::synthesize(inverse, orders, &(&self.operator * p), spectrum, scratch, &mut self.residual);
        let samples = self.residual.iter_mut().zip(&mut self.slope).zip(&self.displacement).zip(&self.grid.forcing);
        for (i, (((e, g), &d), &forcing)) in samples.enumerate() {
            let (force, slope) = self.grid.force(i, d);
            *e += force - forcing;
            *g = slope;
        }
        // Four running sums: no chain of dependent additions through the whole grid.
        let mut sums = [0.0; 4];
        let chunks = self.residual.chunks_exact(4);
        let tail: f64 = chunks.remainder().iter().map(|e| e * e).sum();
        for chunk in chunks {
            for (sum, e) in sums.iter_mut().zip(chunk) {
                *sum += e * e;
            }
        }
        let sum = sums.iter().sum::<f64>() + tail;
        self.at = Some(p.clone());
        self.grid.weight * self.grid.weight * sum
    }

    fn normal_equations(&mut self, p: &DVector<f64>, jtj: &mut DMatrix<f64>, jtr: &mut DVector<f64>) {
        if self.at.as_ref() != Some(p) {
            self.cost(p);
        }
        let w2 = self.grid.weight * self.grid.weight;
        // The slopes often stay the same from one point to the next (no sample crossed a
        // kink): their grams then too.
        if self.gram_slope.as_ref() != Some(&self.slope) {
            self.work.copy_from_slice(&self.slope);
            self.transform(0);
            self.work.iter_mut().zip(&self.slope).for_each(|(w, &g)| *w = g * g);
            self.transform(1);
            let [slope, square, mixed] = &mut self.grams;
            TrigSums::new(&self.spectra[0], &self.grid).gram(slope);
            TrigSums::new(&self.spectra[1], &self.grid).gram(square);
            mixed.gemm(1.0, slope, &self.operator, 0.0);
            match &mut self.gram_slope {
                Some(kept) => kept.copy_from_slice(&self.slope),
                None => self.gram_slope = Some(self.slope.clone()),
            }
        }
        let [_, square, mixed] = &self.grams;
        for a in 0..jtj.nrows() {
            for b in 0..jtj.ncols() {
                jtj[(a, b)] = w2 * (self.linear[(a, b)] + mixed[(a, b)] + mixed[(b, a)] + square[(a, b)]);
            }
        }
        self.work.copy_from_slice(&self.residual);
        self.transform(0);
        self.work.iter_mut().zip(self.slope.iter().zip(&self.residual)).for_each(|(w, (&g, &e))| *w = g * e);
        self.transform(1);
        let [plain, weighted] = &mut self.projections;
        TrigSums::new(&self.spectra[0], &self.grid).project(plain);
        TrigSums::new(&self.spectra[1], &self.grid).project(weighted);
        jtr.gemv_tr(w2, &self.operator, plain, 0.0);
        jtr.axpy(w2, weighted, 1.0);
    }
}

/// Sums over the grid of samples h_i times trigonometric functions, from the one-sided DFT of h.
struct TrigSums<'a> {
    spectrum: &'a [Complex<f64>],
    n: usize,
    orders: &'a [u32],
}

impl<'a> TrigSums<'a> {
    fn new(spectrum: &'a [Complex<f64>], grid: &'a Grid) -> Self {
        TrigSums { spectrum, n: grid.samples(), orders: &grid.orders }
    }

    /// (sum_i h_i cos(m theta_i), sum_i h_i sin(m theta_i)), theta_i = 2 pi i / N, any integer m.
    fn at(&self, m: i64) -> (f64, f64) {
        let r = m.rem_euclid(self.n as i64) as usize;
        let value = if r <= self.n / 2 { self.spectrum[r] } else { self.spectrum[self.n - r].conj() };
        (value.re, -value.im)
    }

    /// M(h) = B^T diag(h) B.
    fn gram(&self, out: &mut DMatrix<f64>) {
        out[(0, 0)] = self.at(0).0;
        for (j, &kj) in self.orders.iter().enumerate() {
            let (sj, cj, kj) = (1 + 2 * j, 2 + 2 * j, kj as i64);
            let (c, s) = self.at(kj);
            (out[(0, sj)], out[(sj, 0)], out[(0, cj)], out[(cj, 0)]) = (s, s, c, c);
            for (l, &kl) in self.orders.iter().enumerate() {
                let (sl, cl, kl) = (1 + 2 * l, 2 + 2 * l, kl as i64);
                let ((c_minus, s_minus), (c_plus, s_plus)) = (self.at(kj - kl), self.at(kj + kl));
                out[(sj, sl)] = 0.5 * (c_minus - c_plus);
                out[(cj, cl)] = 0.5 * (c_minus + c_plus);
                out[(sj, cl)] = 0.5 * (s_plus + s_minus);
                out[(cj, sl)] = 0.5 * (s_plus - s_minus);
            }
        }
    }

    /// B^T h.
    fn project(&self, out: &mut DVector<f64>) {
        out[0] = self.at(0).0;
        for (j, &k) in self.orders.iter().enumerate() {
            let (c, s) = self.at(k as i64);
            (out[1 + 2 * j], out[2 + 2 * j]) = (s, c);
        }
    }
}
