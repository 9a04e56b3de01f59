//! Periodic solutions as truncated Fourier series: how the frequency-domain methods
//! (perturbation, Ritz, harmonic balance) represent an orbit.

use crate::model::State;

/// d(t) = mean + sum_i (sine[i] sin(k_i W t) + cosine[i] cos(k_i W t)), W = base frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub base: f64,
    pub mean: f64,
    pub orders: Vec<u32>,
    pub sine: Vec<f64>,
    pub cosine: Vec<f64>,
}

impl Series {
    /// (d, d', d'') at t.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        let mut out = [self.mean, 0.0, 0.0];
        for ((&k, &s), &c) in self.orders.iter().zip(&self.sine).zip(&self.cosine) {
            let w = k as f64 * self.base;
            let (sn, cs) = (w * t).sin_cos();
            out[0] += s * sn + c * cs;
            out[1] += w * (s * cs - c * sn);
            out[2] -= w * w * (s * sn + c * cs);
        }
        out
    }

    pub fn state(&self, t: f64) -> State {
        let e = self.eval(t);
        [e[0], e[1]]
    }
}

impl Series {
    /// (max, min) of d over one period of the base frequency: samples, then Newton on d' = 0.
    pub fn extrema(&self) -> (f64, f64) {
        let top = self.orders.iter().copied().max().unwrap_or(1).max(1) as usize;
        let n = 16 * top;
        let period = std::f64::consts::TAU / self.base;
        let dt = period / n as f64;
        let values: Vec<f64> = (0..n).map(|i| self.eval(i as f64 * dt)[0]).collect();
        let refine = |i: usize| -> f64 {
            let mut t = i as f64 * dt;
            for _ in 0..20 {
                let [_, v, a] = self.eval(t);
                if a == 0.0 {
                    break;
                }
                let step = (v / a).clamp(-dt, dt);
                t -= step;
                if step.abs() < 1e-15 * period {
                    break;
                }
            }
            self.eval(t)[0]
        };
        let (mut imax, mut imin) = (0, 0);
        for (i, &x) in values.iter().enumerate() {
            if x > values[imax] {
                imax = i;
            }
            if x < values[imin] {
                imin = i;
            }
        }
        (refine(imax).max(values[imax]), refine(imin).min(values[imin]))
    }

    /// The (sine, cosine) coefficients of order k, zero when absent.
    pub fn coefficients(&self, k: u32) -> (f64, f64) {
        self.orders.iter().position(|&o| o == k).map_or((0.0, 0.0), |i| (self.sine[i], self.cosine[i]))
    }
}
