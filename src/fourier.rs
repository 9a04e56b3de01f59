//! Periodic solutions as truncated Fourier series, and their steady-state measurements. Used
//! by the frequency-domain methods (perturbation, Ritz, harmonic balance).

use crate::model::{Model, State};
use crate::steady::{measure_samples, SteadyState, SAMPLES_PER_PERIOD};
use crate::sweep::{Direction, SweepPoint};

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
    /// The measured mean and harmonics k w of a steady state, as a series in excitation time.
    pub fn from_steady(state: &SteadyState) -> Series {
        let mut series =
            Series { base: state.omega, mean: state.mean, orders: Vec::new(), sine: Vec::new(), cosine: Vec::new() };
        for line in &state.harmonics {
            // amplitude cos(k w t + phase) = A cos(phase) cos(k w t) - A sin(phase) sin(k w t)
            let (s, c) = line.phase.sin_cos();
            series.orders.push(line.order as u32);
            series.cosine.push(line.amplitude * c);
            series.sine.push(-line.amplitude * s);
        }
        series
    }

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

/// A sweep row straight from a series whose base is w / `nu` (no sampling window).
pub fn sweep_point(series: &Series, omega: f64, direction: Direction, nu: u32, stable: Option<bool>) -> SweepPoint {
    let (max, min) = series.extrema();
    let line = |k: u32| {
        let (s, c) = series.coefficients(k * nu);
        s.hypot(c)
    };
    let rms = (series.sine.iter().chain(&series.cosine).map(|x| x * x).sum::<f64>() / 2.0).sqrt();
    SweepPoint {
        omega,
        direction,
        amplitude: 0.5 * (max - min),
        max,
        min,
        mean: series.mean,
        rms,
        h1: line(1),
        h2: line(2),
        h3: line(3),
        period: Some(nu),
        stable,
    }
}

/// Measures a series over `periods` excitation periods (its period in excitation periods,
/// doubled when odd so that w / 2 is a line).
pub fn steady_from_series(model: &Model, method: &str, series: &Series, period: u32) -> SteadyState {
    let window = if period % 2 == 0 { period } else { 2 * period };
    let n = SAMPLES_PER_PERIOD * window as usize;
    let dt = model.period() * window as f64 / n as f64;
    let samples: Vec<State> = (0..n).map(|i| series.state(i as f64 * dt)).collect();
    let at = |_: f64, _: State, t: f64| series.state(t);
    let mut s = measure_samples(model, method, &samples, dt, window, &at);
    s.period = Some(period);
    s.final_state = series.state(0.0);
    s
}
