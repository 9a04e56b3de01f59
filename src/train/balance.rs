//! Harmonic balance on a gear train: each coordinate q_i as its mean and H cosine/sine pairs
//! of the base frequency W = w / nu, each clearance's force k_j fs_j(u_j) along w_j by
//! alternating frequency-time (u_j = w_j . q at N samples, fs_j there, back to coefficients),
//! and the Jacobian through the same transform: the coefficients of k_j fs_j'(u_j) give the
//! block of every pair of coordinates, times w_ij w_lj. The linear part is exact per harmonic:
//! (K - (k W)^2 M) on the cosine and sine, +-k W C between them.
//!
//! The answer is a Fourier series, not a flow: its measures are taken from the series, and it
//! is held against the exact flow ([`super::check`]), which also gives its stability.

use super::steady::{ClearanceMeasures, CoordinateMeasures, TrainSolver, TrainState, TrainSteady, TrainSystem};
use super::{Contact, Train};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fourier::Series;
use crate::hbm::aft::{cos_index, product_matrix, Aft};
use crate::hbm::newton::{global_newton, plain_newton, refine, Equations};
use crate::methods::hbm::HbmConfig;
use crate::model::{Restoring, Zone};
use crate::orbit::piecewise::Clearance;
use crate::solution::Verdict;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Newton iterations at one frequency.
const NEWTON_ITERATIONS: usize = 40;

/// Samples of the series per AFT sample, over which its rattle measures are taken.
const MEASURE_SAMPLES: usize = 4;

/// What harmonic balance adds to a train's steady state.
#[derive(Debug, Clone, Serialize)]
pub struct BalanceDetails {
    /// H, the harmonics of the base frequency.
    pub harmonics: usize,
    /// nu: the base frequency is w / nu.
    pub nu: u32,
    /// N, the AFT's time samples per base period.
    pub samples: usize,
    /// The largest entry of the balance residual at the answer, relative to its scale.
    pub residual: f64,
    /// Newton's iterations from the guess that converged.
    pub newton_iterations: usize,
}

/// The balance equations of one train at one harmonic count.
pub struct TrainBalance {
    /// H.
    pub harmonics: usize,
    /// nu.
    pub nu: u32,
    coordinates: usize,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    clearances: Vec<Clearance>,
    /// K with every clearance in first contact ([`Train::contact_stiffness`]).
    contact: DMatrix<f64>,
    /// The forces' coefficients, block by coordinate (mean, then cos/sin of k W).
    forcing: DVector<f64>,
    /// The displacement scale: a residual is judged against it times the stiffness scale
    /// (the largest entry of `contact`).
    reference: f64,
    aft: Aft,
    /// q_i at the N samples, coordinate by coordinate.
    positions: Vec<Vec<f64>>,
    /// u_j at the N samples.
    gap: Vec<f64>,
}

impl TrainBalance {
    /// The balance of `train` with `harmonics` H, base w / `nu` and `samples` N as
    /// [`crate::hbm::samples_used`] takes them (0: 8H).
    pub fn new(train: &Train, harmonics: usize, nu: u32, samples: usize) -> Result<Self> {
        train.validate()?;
        if harmonics == 0 || nu == 0 {
            return Err(Error::Input("harmonic balance needs harmonics >= 1 and nu >= 1".into()));
        }
        let samples = crate::hbm::samples_used(harmonics, if samples == 0 { 8 * harmonics } else { samples })?;
        let (n, m) = (train.coordinates(), 2 * harmonics + 1);
        let linear = train.linear();
        let mut forcing = DVector::zeros(n * m);
        for i in 0..n {
            forcing[i * m] = linear.mean_force[i];
            for h in &linear.harmonics {
                // F sin(j w t + phi) = F sin(phi) cos(j nu W t) + F cos(phi) sin(j nu W t)
                let k = h.order as usize * nu as usize;
                if k <= harmonics {
                    forcing[i * m + cos_index(k)] += h.amplitude[i] * h.phase.sin();
                    forcing[i * m + cos_index(k) + 1] += h.amplitude[i] * h.phase.cos();
                }
            }
        }
        Ok(TrainBalance {
            harmonics,
            nu,
            coordinates: n,
            mass: train.mass.clone(),
            damping: train.damping.clone(),
            stiffness: train.stiffness.clone(),
            clearances: train.system().clearances,
            forcing,
            contact: train.contact_stiffness(),
            reference: train.displacement_scale(),
            aft: Aft::new(samples),
            positions: vec![vec![0.0; samples]; n],
            gap: vec![0.0; samples],
        })
    }

    /// N.
    pub fn samples(&self) -> usize {
        self.aft.samples
    }

    /// 2H + 1, the unknowns of one coordinate.
    fn block(&self) -> usize {
        2 * self.harmonics + 1
    }

    /// The number of unknowns, n (2H + 1).
    pub fn unknowns(&self) -> usize {
        self.coordinates * self.block()
    }

    /// The residual and, when asked, its Jacobian.
    fn evaluate(&mut self, x: &DVector<f64>, omega: f64, jacobian: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        let (n, m, h) = (self.coordinates, self.block(), self.harmonics);
        let base = omega / self.nu as f64;
        for i in 0..n {
            self.aft.synthesize(&x.as_slice()[i * m..(i + 1) * m], h);
            self.positions[i].copy_from_slice(&self.aft.time);
        }
        let mut r = -&self.forcing;
        let mut jac = jacobian.then(|| DMatrix::zeros(n * m, n * m));
        for i in 0..n {
            for l in 0..n {
                let (k, c, mass) = (self.stiffness[(i, l)], self.damping[(i, l)], self.mass[(i, l)]);
                r[i * m] += k * x[l * m];
                if let Some(j) = jac.as_mut() {
                    j[(i * m, l * m)] += k;
                }
                for q in 1..=h {
                    let (cq, sq) = (cos_index(q), cos_index(q) + 1);
                    let kw = q as f64 * base;
                    let dynamic = k - kw * kw * mass;
                    let (a, b) = (x[l * m + cq], x[l * m + sq]);
                    r[i * m + cq] += dynamic * a + kw * c * b;
                    r[i * m + sq] += dynamic * b - kw * c * a;
                    if let Some(j) = jac.as_mut() {
                        j[(i * m + cq, l * m + cq)] += dynamic;
                        j[(i * m + cq, l * m + sq)] += kw * c;
                        j[(i * m + sq, l * m + cq)] -= kw * c;
                        j[(i * m + sq, l * m + sq)] += dynamic;
                    }
                }
            }
        }
        for clearance in &self.clearances {
            let w = &clearance.direction;
            for (s, u) in self.gap.iter_mut().enumerate() {
                *u = (0..n).map(|i| w[i] * self.positions[i][s]).sum();
            }
            for (slot, &u) in self.aft.time.iter_mut().zip(&self.gap) {
                *slot = clearance.stiffness * clearance.restoring.value(u);
            }
            let (f0, fc, fs) = self.aft.analyse(h);
            for i in (0..n).filter(|&i| w[i] != 0.0) {
                r[i * m] += w[i] * f0;
                for q in 1..=h {
                    r[i * m + cos_index(q)] += w[i] * fc[q];
                    r[i * m + cos_index(q) + 1] += w[i] * fs[q];
                }
            }
            if let Some(j) = jac.as_mut() {
                for (slot, &u) in self.aft.time.iter_mut().zip(&self.gap) {
                    *slot = clearance.stiffness * clearance.restoring.slope(u);
                }
                let (g0, gc, gs) = self.aft.analyse(2 * h);
                let product = product_matrix(g0, &gc, &gs, h);
                for i in (0..n).filter(|&i| w[i] != 0.0) {
                    for l in (0..n).filter(|&l| w[l] != 0.0) {
                        let mut view = j.view_mut((i * m, l * m), (m, m));
                        view += &product * (w[i] * w[l]);
                    }
                }
            }
        }
        (r, jac)
    }

    /// Coordinate i's motion as a series in time (base w / nu).
    fn coordinate(&self, x: &DVector<f64>, i: usize, omega: f64) -> Series {
        self.series_of(&x.rows(i * self.block(), self.block()).into_owned(), omega)
    }

    /// u_j = w_j . q as a series.
    fn clearance_series(&self, x: &DVector<f64>, j: usize, omega: f64) -> Series {
        let m = self.block();
        let w = &self.clearances[j].direction;
        let mut u = DVector::zeros(m);
        for i in 0..self.coordinates {
            u += x.rows(i * m, m) * w[i];
        }
        self.series_of(&u, omega)
    }

    fn series_of(&self, block: &DVector<f64>, omega: f64) -> Series {
        block_series(block.as_slice(), self.harmonics, omega / self.nu as f64)
    }

    /// The unknowns of a motion given by its states at N evenly spaced instants of nu
    /// excitation periods (coordinate i's samples analysed in turn).
    fn unknowns_from(&mut self, states: &[TrainState]) -> DVector<f64> {
        let (n, m, h) = (self.coordinates, self.block(), self.harmonics);
        let mut x = DVector::zeros(n * m);
        for i in 0..n {
            for (slot, z) in self.aft.time.iter_mut().zip(states) {
                *slot = z[i];
            }
            let (mean, cos, sin) = self.aft.analyse(h);
            x[i * m] = mean;
            for k in 1..=h {
                x[i * m + cos_index(k)] = cos[k];
                x[i * m + cos_index(k) + 1] = sin[k];
            }
        }
        x
    }

    /// The orbit with each clearance held on one line of fs_j: its first contact on the side
    /// the static load pushes u_j to (fs_j = u + offset there), its inner slope where that side
    /// has no contact. Linear, so solved exactly; it depends on the train alone, so it is the
    /// same guess at every scale.
    fn contact_guess(&mut self, omega: f64) -> DVector<f64> {
        let n = self.coordinates;
        let mean: DVector<f64> = DVector::from_fn(n, |i, _| self.forcing[i * self.block()]);
        let statics = self.contact.clone().lu().solve(&mean).unwrap_or_else(|| DVector::zeros(n));
        let lines: Vec<Restoring> = self
            .clearances
            .iter()
            .map(|c| {
                let fs = &c.restoring;
                let u = c.direction.dot(&statics);
                // fs's outermost line on the pushed side beyond its first breakpoint, or the
                // inner line where there is none.
                let region = if u >= 0.0 {
                    fs.knots.iter().position(|&k| k >= 0.0).map_or(fs.slopes.len() - 1, |r| r + 1)
                } else {
                    fs.knots.iter().rposition(|&k| k <= 0.0).unwrap_or(0)
                };
                let region = region.min(fs.slopes.len() - 1);
                Restoring {
                    knots: vec![],
                    slopes: vec![fs.slopes[region]],
                    offsets: vec![fs.offsets[region]],
                    zones: vec![Zone::Drive],
                }
            })
            .collect();
        let full: Vec<Restoring> =
            self.clearances.iter_mut().zip(lines).map(|(c, line)| std::mem::replace(&mut c.restoring, line)).collect();
        let zero = DVector::zeros(self.unknowns());
        // Linear: one step from anywhere is the solution; a second polishes the rounding.
        let guess = plain_newton(self, zero.clone(), omega, 1e-14, 2).map_or(zero, |(x, _)| x);
        for (c, fs) in self.clearances.iter_mut().zip(full) {
            c.restoring = fs;
        }
        guess
    }
}

impl Equations for TrainBalance {
    fn residual(&mut self, x: &DVector<f64>, omega: f64, jacobian: bool) -> (DVector<f64>, Option<DMatrix<f64>>) {
        self.evaluate(x, omega, jacobian)
    }

    fn residual_scale(&self, x: &DVector<f64>) -> f64 {
        self.contact.amax() * (self.reference + x.amax())
    }

    fn reference(&self) -> f64 {
        self.reference
    }

    fn stiffness(&self) -> f64 {
        self.contact.amax()
    }
}

/// The balance's solution at the train's w: from `warm` (a sweep's previous coefficients)
/// where given and it converges; else from the exact steady state reached from `start` where
/// that is an orbit of nu periods or a divisor of them, then from the contact guess.
pub fn solve(
    train: &Train,
    config: &HbmConfig,
    start: Option<&TrainState>,
    warm: Option<&[f64]>,
    control: &Control,
) -> Result<(TrainBalance, DVector<f64>, usize)> {
    let mut balance = TrainBalance::new(train, config.harmonics, config.nu, config.samples)?;
    let (omega, tolerance) = (train.omega, config.tolerance);
    let mut failures = Vec::new();
    if let Some(w) = warm.filter(|w| w.len() == balance.unknowns()) {
        match refine(&mut balance, DVector::from_column_slice(w), omega, tolerance, NEWTON_ITERATIONS) {
            Ok((x, i)) => return Ok((balance, x, i)),
            Err(e) => failures.push(format!("from the previous point, {}", e.detail())),
        }
    }
    control.check()?;
    let exact = super::steady::steady(train, start, false, &TrainSolver::default(), control)?;
    if let Some(p) = exact.period.filter(|p| config.nu.is_multiple_of(*p)) {
        let states = exact_samples(train, &exact, balance.samples(), config.nu)?;
        let guess = balance.unknowns_from(&states);
        match refine(&mut balance, guess, omega, tolerance, NEWTON_ITERATIONS) {
            Ok((x, i)) => return Ok((balance, x, i)),
            Err(e) => failures.push(format!("from the exact orbit of period {p}, {}", e.detail())),
        }
    }
    let contact = balance.contact_guess(omega);
    match global_newton(&mut balance, contact, omega, tolerance, NEWTON_ITERATIONS) {
        Ok((x, i)) => Ok((balance, x, i)),
        Err(e) => {
            failures.push(format!("from the contact guess, {}", e.detail()));
            Err(Error::Solver(format!("harmonic balance: no solution at w = {omega}: {}", failures.join("; "))))
        }
    }
}

/// The exact motion from the steady state's state over nu periods at N instants.
fn exact_samples(train: &Train, found: &TrainSteady, samples: usize, nu: u32) -> Result<Vec<TrainState>> {
    let system = TrainSystem::new(train)?;
    let span = train.period() * nu as f64;
    let times: Vec<f64> = (0..samples).map(|i| span * i as f64 / samples as f64).collect();
    Ok(system.flow.run(0.0, TrainState::from_column_slice(&found.final_state), span, &times, false)?.samples)
}

/// The steady state of `train` by harmonic balance, with its exact check: its stability and
/// multipliers are those of the exact orbit the check finds, where the check says `orbit`.
pub fn steady(
    train: &Train,
    config: &HbmConfig,
    start: Option<&TrainState>,
    warm: Option<&[f64]>,
    control: &Control,
) -> Result<TrainSteady> {
    let (mut balance, x, iterations) = solve(train, config, start, warm, control)?;
    let omega = train.omega;
    let (r, _) = balance.evaluate(&x, omega, false);
    let residual = r.amax() / balance.residual_scale(&x);
    let mut found = measure(train, &balance, &x);
    found.warm_start = Some(x.as_slice().to_vec());
    found.balance = Some(BalanceDetails {
        harmonics: balance.harmonics,
        nu: balance.nu,
        samples: balance.samples(),
        residual,
        newton_iterations: iterations,
    });
    let settings = crate::periodic::CheckSettings { tolerance: config.check_tolerance };
    let series: Vec<Series> = (0..train.clearances.len()).map(|j| balance.clearance_series(&x, j, omega)).collect();
    let own = |j: usize, t: f64| series[j].eval(t)[0];
    let check = super::check::check_waveform(train, &found, Some(&own), &settings, control)?;
    if let (Verdict::Orbit, Some(nearest)) = (check.verdict, &check.nearest) {
        found.stability = Some(nearest.stability);
        found.floquet_multipliers = Some(nearest.floquet_multipliers.clone());
        let radius = nearest.floquet_multipliers.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max);
        found.lyapunov_exponent = Some(radius.ln() / (train.period() * nearest.period as f64));
    }
    found.exact_check = Some(check);
    Ok(found)
}

/// One coordinate's block of unknowns (its mean, then H cosine/sine pairs) as a series of base
/// frequency `base`.
fn block_series(block: &[f64], harmonics: usize, base: f64) -> Series {
    Series {
        base,
        mean: block[0],
        orders: (1..=harmonics as u32).collect(),
        sine: (1..=harmonics).map(|k| block[cos_index(k) + 1]).collect(),
        cosine: (1..=harmonics).map(|k| block[cos_index(k)]).collect(),
    }
}

/// The states (q, q') at `times` of the orbit whose coefficients are `coefficients` (a
/// harmonic-balance answer's `warm_start`: per coordinate its mean and H cosine/sine pairs of
/// w / `nu`).
pub fn motion(train: &Train, nu: u32, coefficients: &[f64], times: &[f64]) -> Vec<TrainState> {
    let n = train.coordinates();
    let m = coefficients.len() / n.max(1);
    let harmonics = m.saturating_sub(1) / 2;
    let series: Vec<Series> =
        (0..n).map(|i| block_series(&coefficients[i * m..(i + 1) * m], harmonics, train.omega / nu as f64)).collect();
    times
        .iter()
        .map(|&t| {
            let mut z = TrainState::zeros(2 * n);
            for (i, s) in series.iter().enumerate() {
                let [q, v] = s.state(t);
                (z[i], z[n + i]) = (q, v);
            }
            z
        })
        .collect()
}

/// The measures of the series: extrema refined on the series, means exact, each clearance's
/// rattle from MEASURE_SAMPLES N samples of u_j and u_j' over the base period.
fn measure(train: &Train, balance: &TrainBalance, x: &DVector<f64>) -> TrainSteady {
    let omega = train.omega;
    let n = train.coordinates();
    let count = MEASURE_SAMPLES * balance.samples();
    let period = minimal_period(x, balance);
    let mut crossings = 0;
    let clearances = (0..train.clearances.len())
        .map(|j| {
            let series = balance.clearance_series(x, j, omega);
            let (max, min) = series.extrema();
            let c = &train.clearances[j];
            let (states, dt) = series.samples(count);
            let u: Vec<(f64, f64)> = states.iter().map(|z| (z[0], z[1])).collect();
            // Breakpoints crossed over the orbit's own period (the samples span nu of them,
            // the last wrapping to the first).
            for knot in c.restoring().knots {
                let above = |k: usize| u[k % u.len()].0 > knot;
                crossings += (0..u.len()).filter(|&k| above(k) != above(k + 1)).count();
            }
            let rattle = if c.restoring().clearance().is_none() {
                crate::rattle::Rattle::default()
            } else {
                let side = |contact: Contact| contact.clearance().unwrap_or(f64::INFINITY);
                crate::rattle::impacts_of(side(c.drive), side(c.back), &u, dt, balance.nu)
            };
            ClearanceMeasures { max, min, amplitude: 0.5 * (max - min), mean: series.mean, rattle }
        })
        .collect();
    // Over the orbit's own p periods of the nu the samples span.
    let crossings = crossings * period as usize / balance.nu as usize;
    let mut state = vec![0.0; 2 * n];
    let coordinates = (0..n)
        .map(|i| {
            let series = balance.coordinate(x, i, omega);
            let [q, v] = series.state(0.0);
            (state[i], state[n + i]) = (q, v);
            let (max, min) = series.extrema();
            CoordinateMeasures { name: train.names[i].clone(), max, min, amplitude: 0.5 * (max - min) }
        })
        .collect();
    let mut found = TrainSteady::of_measures(omega, clearances, coordinates, state, crossings);
    (found.period, found.verdict) = (Some(period), Verdict::Orbit);
    found
}

/// The orbit's minimal period in excitation periods: the least p dividing nu whose series
/// has no harmonic of W = w / nu but multiples of nu / p (to 1e-9 of its largest
/// coefficient), as a period-1 orbit found at nu = 2 has only even ones.
fn minimal_period(x: &DVector<f64>, balance: &TrainBalance) -> u32 {
    let (m, h, nu) = (balance.block(), balance.harmonics, balance.nu);
    let size = |i: usize, k: usize| x[i * m + cos_index(k)].hypot(x[i * m + cos_index(k) + 1]);
    let largest = (0..balance.coordinates).flat_map(|i| (1..=h).map(move |k| size(i, k))).fold(0.0, f64::max);
    (1..=nu)
        .filter(|p| nu.is_multiple_of(*p))
        .find(|p| {
            let step = (nu / p) as usize;
            (0..balance.coordinates).all(|i| (1..=h).filter(|k| k % step != 0).all(|k| size(i, k) <= 1e-9 * largest))
        })
        .unwrap_or(nu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jacobian_is_the_residuals_derivative() {
        let train = crate::train::file::find("idler_train", None).unwrap().unwrap().train;
        let mut balance = TrainBalance::new(&train, 5, 1, 64).unwrap();
        let x = DVector::from_fn(balance.unknowns(), |i, _| 0.3 * ((i * 7 % 11) as f64 / 11.0 - 0.4));
        let (r0, jac) = balance.evaluate(&x, train.omega, true);
        let jac = jac.unwrap();
        let step = 1e-7;
        let mut worst = 0.0f64;
        for l in 0..balance.unknowns() {
            let mut xp = x.clone();
            xp[l] += step;
            let (rp, _) = balance.evaluate(&xp, train.omega, false);
            for i in 0..balance.unknowns() {
                worst = worst.max(((rp[i] - r0[i]) / step - jac[(i, l)]).abs() / jac.amax());
            }
        }
        // Samples crossing a breakpoint under the step switch slope: the derivative holds to
        // the step's share of a sample's weight.
        assert!(worst < 1e-3, "worst entry off by {worst:e} of the largest");
    }
}
