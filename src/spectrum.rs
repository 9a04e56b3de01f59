//! Amplitude-correct one-sided spectra of sampled responses (the paper's Figs. 7 and 13).

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::sync::Arc;

/// The window applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// No window: exact for a periodic signal sampled over whole periods.
    Rectangular,
    /// Hann: for signals that are not periodic in the record.
    Hann,
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Spectrum {
    /// Angular frequency of each line (rad/s).
    pub frequencies: Vec<f64>,
    /// One-sided amplitude: a pure `A cos(W t + p)` shows as A at W.
    pub amplitudes: Vec<f64>,
    /// Phase of each line in the cosine convention.
    pub phases: Vec<f64>,
}

impl Spectrum {
    /// The lines up to `limit` (rad/s) as rows frequency, order (frequency / `omega`),
    /// amplitude, phase: what `spectrum` writes.
    pub fn rows_up_to(&self, omega: f64, limit: f64) -> Vec<[f64; 4]> {
        (0..self.frequencies.len())
            .filter(|&i| self.frequencies[i] <= limit)
            .map(|i| [self.frequencies[i], self.frequencies[i] / omega, self.amplitudes[i], self.phases[i]])
            .collect()
    }
}

thread_local! {
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
}

/// The complex one-sided transform of `samples`, plans cached per thread.
pub(crate) fn real_fft(samples: &[f64]) -> Vec<realfft::num_complex::Complex<f64>> {
    PLANNER.with(|planner| {
        let plan = planner.borrow_mut().plan_fft_forward(samples.len());
        let mut input = samples.to_vec();
        let mut output = plan.make_output_vec();
        plan.process(&mut input, &mut output).expect("buffer lengths come from the plan");
        output
    })
}

/// The forward and inverse real transforms of length `n`, plans cached per thread: a solver
/// made once per frequency of a sweep plans nothing after the first.
pub(crate) fn real_fft_plans(n: usize) -> (Arc<dyn RealToComplex<f64>>, Arc<dyn ComplexToReal<f64>>) {
    PLANNER.with(|planner| {
        let mut planner = planner.borrow_mut();
        (planner.plan_fft_forward(n), planner.plan_fft_inverse(n))
    })
}

/// The spectrum of `samples` taken `dt` apart.
pub fn spectrum(samples: &[f64], dt: f64, window: Window) -> Spectrum {
    let n = samples.len();
    if n < 2 || dt.is_nan() || dt <= 0.0 {
        return Spectrum::default();
    }
    let weights: Vec<f64> = match window {
        Window::Rectangular => vec![1.0; n],
        Window::Hann => (0..n).map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos()).collect(),
    };
    let gain: f64 = weights.iter().sum();
    let windowed: Vec<f64> = samples.iter().zip(&weights).map(|(x, w)| x * w).collect();
    let bins = real_fft(&windowed);
    let resolution = std::f64::consts::TAU / (n as f64 * dt);
    let mut out = Spectrum::default();
    for (k, value) in bins.iter().enumerate() {
        let one_sided = if k == 0 || (n.is_multiple_of(2) && k == n / 2) { 1.0 } else { 2.0 };
        out.frequencies.push(k as f64 * resolution);
        out.amplitudes.push(one_sided * value.norm() / gain);
        out.phases.push(value.im.atan2(value.re));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cosine_shows_its_amplitude_and_phase() {
        let n = 512;
        let dt = 0.01;
        let w = std::f64::consts::TAU * 8.0 / (n as f64 * dt);
        let x: Vec<f64> = (0..n).map(|i| 0.3 + 1.7 * (w * i as f64 * dt + 0.4).cos()).collect();
        let s = spectrum(&x, dt, Window::Rectangular);
        assert!((s.amplitudes[0] - 0.3).abs() < 1e-12);
        assert!((s.amplitudes[8] - 1.7).abs() < 1e-12);
        assert!((s.phases[8] - 0.4).abs() < 1e-12);
        assert!((s.frequencies[8] - w).abs() < 1e-12);
        let hann = spectrum(&x, dt, Window::Hann);
        assert!((hann.amplitudes[8] - 1.7).abs() < 1e-12);
    }
}
