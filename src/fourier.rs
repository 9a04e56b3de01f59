//! Periodic solutions as truncated Fourier series: how the frequency-domain methods
//! (perturbation, Ritz, harmonic balance) represent an orbit.

use crate::model::State;
use crate::spectrum::real_fft_plans;
use realfft::num_complex::Complex;

/// d(t) = mean + sum_i (sine\[i\] sin(k_i W t) + cosine\[i\] cos(k_i W t)), W = base frequency.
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

    /// The states at t = i T / n, i < n, T = 2 pi / base, by two inverse real FFTs instead of
    /// n evaluations; None when an order is n / 2 or more (it would alias).
    pub fn sample_period(&self, n: usize) -> Option<Vec<State>> {
        let d = self.synthesize(n, self.mean, &|_, s, c| (s, c))?;
        // d' = sum k W (s cos - c sin).
        let v = self.synthesize(n, 0.0, &|k, s, c| (-(k as f64) * self.base * c, k as f64 * self.base * s))?;
        Some(d.into_iter().zip(v).map(|(d, v)| [d, v]).collect())
    }

    /// d at t = i T / n, i < n, as [`Series::sample_period`] does.
    pub fn sample_values(&self, n: usize) -> Option<Vec<f64>> {
        self.synthesize(n, self.mean, &|_, s, c| (s, c))
    }

    /// The n samples over one period of `mean` + the series with each order's (sine, cosine)
    /// coefficients mapped by `coefficient`.
    fn synthesize(&self, n: usize, mean: f64, coefficient: &dyn Fn(u32, f64, f64) -> (f64, f64)) -> Option<Vec<f64>> {
        if n == 0 || self.orders.iter().any(|&k| 2 * k as usize >= n) {
            return None;
        }
        let (_, inverse) = real_fft_plans(n);
        let mut spectrum = inverse.make_input_vec();
        spectrum[0] = Complex::new(mean, 0.0);
        for ((&k, &s), &c) in self.orders.iter().zip(&self.sine).zip(&self.cosine) {
            // s sin + c cos = 2 Re[(c - i s) / 2 e^{i k theta}]
            let (s, c) = coefficient(k, s, c);
            spectrum[k as usize] += Complex::new(c / 2.0, -s / 2.0);
        }
        let mut out = inverse.make_output_vec();
        inverse.process_with_scratch(&mut spectrum, &mut out, &mut inverse.make_scratch_vec()).ok()?;
        Some(out)
    }
}

impl Series {
    /// (max, min) of d over one period of the base frequency: samples, then Newton on d' = 0.
    pub fn extrema(&self) -> (f64, f64) {
        let top = self.orders.iter().copied().max().unwrap_or(1).max(1) as usize;
        let n = 16 * top;
        let period = std::f64::consts::TAU / self.base;
        let (states, dt) = self.samples(n);
        let values: Vec<f64> = states.iter().map(|z| z[0]).collect();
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

    /// `count` evenly spaced states over one period of the base frequency from t = 0, and
    /// their spacing: harmonics by rotation, one sin/cos a sample.
    pub fn samples(&self, count: usize) -> (Vec<State>, f64) {
        let period = std::f64::consts::TAU / self.base;
        let dt = period / count as f64;
        let top = self.orders.iter().copied().max().unwrap_or(0) as usize;
        let mut powers = vec![[0.0, 1.0]; top + 1];
        let states = (0..count)
            .map(|i| {
                let (s1, c1) = (self.base * i as f64 * dt).sin_cos();
                for k in 1..=top {
                    let [s, c] = powers[k - 1];
                    powers[k] = [s * c1 + c * s1, c * c1 - s * s1];
                }
                let mut z = [self.mean, 0.0];
                for ((&k, &a), &b) in self.orders.iter().zip(&self.sine).zip(&self.cosine) {
                    let [s, c] = powers[k as usize];
                    let w = k as f64 * self.base;
                    z[0] += a * s + b * c;
                    z[1] += w * (a * c - b * s);
                }
                z
            })
            .collect();
        (states, dt)
    }

    /// The (sine, cosine) coefficients of order k, zero when absent.
    pub fn coefficients(&self, k: u32) -> (f64, f64) {
        self.orders.iter().position(|&o| o == k).map_or((0.0, 0.0), |i| (self.sine[i], self.cosine[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_by_rotation_are_the_series() {
        let s = Series {
            base: 0.7,
            mean: 0.1,
            orders: vec![1, 3, 8],
            sine: vec![0.3, -0.1, 0.02],
            cosine: vec![0.2, 0.05, -0.01],
        };
        let (states, dt) = s.samples(64);
        for (i, z) in states.iter().enumerate() {
            let want = s.state(i as f64 * dt);
            assert!((z[0] - want[0]).abs() < 1e-14 && (z[1] - want[1]).abs() < 1e-14);
        }
    }

    #[test]
    fn fft_samples_are_the_series_evaluated() {
        let series = Series {
            base: 0.7,
            mean: 0.02,
            orders: vec![1, 3, 4, 9],
            sine: vec![0.3, -0.01, 0.002, 1e-4],
            cosine: vec![0.1, 0.02, 0.0, -3e-4],
        };
        let n = 64;
        let samples = series.sample_period(n).unwrap();
        let period = std::f64::consts::TAU / series.base;
        for (i, s) in samples.iter().enumerate() {
            let exact = series.state(i as f64 * period / n as f64);
            assert!((s[0] - exact[0]).abs() < 1e-15 && (s[1] - exact[1]).abs() < 1e-15, "{i}: {s:?} vs {exact:?}");
        }
        // Order 9 aliases on 18 samples.
        assert!(series.sample_period(18).is_none() && series.sample_values(19).is_some());
    }
}
