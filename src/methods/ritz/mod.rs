//! `--method ritz`: the Ritz method (the paper's sec. 5). The trial function
//! d(t) = a0 + sum_k (a_k sin k w t + b_k cos k w t) over a chosen set of harmonics minimises
//! J = integral over one period of E^2, E = d'' + (C/I) d' + (K/I) fs(d) - F(t).
//!
//! fs is either exact (J by quadrature on a fine uniform grid) or, as in the paper, a
//! least-squares polynomial of order 1, 3 or 5, for which the uniform grid with more than
//! 2 p H points integrates J exactly (E is then a trigonometric polynomial). J is a sum of
//! squares: the default minimiser is Levenberg-Marquardt on normal equations built by FFTs
//! (`spectral`, `solver`); `minimizer=minpack` is the `levenberg-marquardt` crate (a MINPACK
//! port) on the dense Jacobian, and the paper's simplex search is `minimizer=nelder-mead`
//! (argmin). All three minimise the same J on the same grid (`grid`).

mod grid;
mod solver;
mod spectral;
#[cfg(test)]
mod tests;

use super::group::{Config, Group};
use super::settings::{Choice, Kind, Settings, Spec};
use super::{Capabilities, Method, MethodInfo, SeriesTrajectory, Trajectory};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fit::{default_range, fit_restoring, PolynomialFit};
use crate::fourier::Series;
use crate::model::{Model, State};
use crate::solution::{steady_from_periodic_series, Start, SteadyState};
#[cfg(feature = "simplex")]
use grid::SimplexCost;
use grid::{Dense, Grid};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::DVector;
use serde_json::json;
use solver::Termination;
use spectral::Spectral;

/// The registry entry of the Ritz method.
pub const INFO: MethodInfo = MethodInfo {
    name: "ritz",
    title: "Ritz",
    short: "Ritz",
    summary: "least-squares residual of a harmonic trial function, exact fs or the paper's polynomial fits",
    specs,
    build,
    hooks: super::Hooks {
        fit: |settings| {
            let config = RitzConfig::from_settings(settings).ok()?;
            let order = match config.force {
                Force::Exact => return None,
                Force::Poly1 => 1,
                Force::Poly3 => 3,
                Force::Poly5 => 5,
            };
            Some(super::FitUse {
                order,
                range: (config.fit_range > 0.0).then_some(config.fit_range),
                answer_range: None,
                label: format!("Ritz's {}", config.force.word()),
            })
        },
        reports: &[super::Report { key: "residual_j", label: "J" }],
    },
};

crate::choice! {
    /// The restoring force in the residual.
    pub enum Force {
        /// fs itself, J by quadrature.
        Exact => "exact",
        /// The paper's least-squares polynomial of fs of order 1 (Figs. 3, 4).
        Poly1 => "poly1",
        /// The least-squares polynomial of order 3.
        Poly3 => "poly3",
        /// The least-squares polynomial of order 5.
        Poly5 => "poly5",
    }
}

crate::choice! {
    /// How J is minimised.
    pub enum Minimizer {
        /// Levenberg-Marquardt on normal equations built by FFTs.
        LevenbergMarquardt => "levenberg-marquardt",
        /// The `levenberg-marquardt` crate (MINPACK) on the dense Jacobian: the previous
        /// default, kept to check the fast one against.
        Minpack => "minpack",
        /// The paper's simplex search.
        NelderMead => "nelder-mead",
    }
}

crate::settings_group! {
    /// Ritz: a trial Fourier series minimising the paper's residual J.
    pub struct RitzConfig {
        settings {
            /// Harmonics k of the trial function (the mean is always in).
            harmonics: Vec<u32> = (0..=9).collect(), Kind::IntList { min: 0, max: 64 },
                "harmonics k of the trial function (the mean is always in); the paper: 1,3 / 1,3,5 / 1,3,5,7,9";
            /// The restoring force: exact by quadrature, or the paper's least-squares polynomial.
            force: Force = Force::Exact, Kind::choice::<Force>(),
                "restoring force: exact fs by quadrature, or the paper's least-squares polynomial";
            /// Half-width of the polynomial fit of fs; 0: 3 b.
            fit_range: f64 = 0.0, Kind::Float { min: 0.0, max: 1e6, log: false },
                "half-width of the polynomial fit of fs; 0 = 3 b";
            /// How J is minimised.
            minimizer: Minimizer = Minimizer::LevenbergMarquardt, Kind::choice::<Minimizer>(),
                "Levenberg-Marquardt on FFT normal equations (fast), the same on the dense Jacobian (minpack, slow) or the paper's Nelder-Mead simplex";
            /// Quadrature points per period.
            samples: usize = 2048, Kind::Int { min: 16, max: 65536 },
                "quadrature points per period (raised for polynomials to integrate J exactly)";
            /// Residual evaluations allowed to the minimiser.
            max_evaluations: usize = 200_000, Kind::Int { min: 10, max: 10_000_000 },
                "residual evaluations allowed to the minimiser";
            /// The largest distance to an exact orbit that still counts as that orbit.
            check_tolerance: f64 = crate::periodic::DEFAULT_CHECK_TOLERANCE, super::check_tolerance_kind(),
                super::CHECK_TOLERANCE_DESCRIPTION;
        }
    }
}

impl Config for RitzConfig {
    const METHOD: &'static str = "ritz";
}

fn specs() -> Vec<Spec> {
    RitzConfig::group_specs()
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let c = RitzConfig::from_settings(settings)?;
    let orders: Vec<u32> = c.harmonics.iter().copied().filter(|&k| k > 0).collect();
    if orders.is_empty() {
        return Err(Error::Input("setting `harmonics` of `ritz`: give at least one harmonic k >= 1".into()));
    }
    Ok(Box::new(Ritz { orders, config: c }))
}

/// The Ritz method: its configuration, checked when it was built, and the harmonics of its
/// trial function.
struct Ritz {
    /// The orders k >= 1 of `harmonics` (the mean is always in).
    orders: Vec<u32>,
    config: RitzConfig,
}

/// Where a minimiser stopped, and the cost there.
struct Solution {
    grid: Grid,
    params: DVector<f64>,
    evaluations: usize,
    termination: Termination,
    residual_j: f64,
    /// The undamped Gauss-Newton step from `params`, relative.
    gauss_newton_step: f64,
}

impl Solution {
    /// At a smooth minimum of J: not stopped by the evaluation limit, nor on a kink of the
    /// sampled fs, where the minimum is not one point to rounding and minimisers stop a
    /// path-dependent distance apart.
    fn converged(&self) -> bool {
        !matches!(self.termination, Termination::EvaluationLimit | Termination::Other(_))
            && self.gauss_newton_step <= STATIONARY
    }
}

/// The relative Gauss-Newton step below which a point is a smooth minimum.
const STATIONARY: f64 = 1e-9;

impl Ritz {
    /// How its answers are held against the exact flow.
    fn check(&self) -> crate::periodic::CheckSettings {
        crate::periodic::CheckSettings { tolerance: self.config.check_tolerance }
    }

    fn polynomial(&self, model: &Model) -> Result<Option<PolynomialFit>> {
        let order = match self.config.force {
            Force::Poly1 => 1,
            Force::Poly3 => 3,
            Force::Poly5 => 5,
            Force::Exact => return Ok(None),
        };
        // The fits are odd polynomials: they stand for a symmetric fs only.
        if !model.is_symmetric() {
            return Err(Error::Unsupported {
                method: INFO.name.into(),
                reason: format!(
                    "force={} needs a symmetric fs (equal clearances, mirrored stages); use force=exact",
                    self.config.force
                ),
            });
        }
        let range = if self.config.fit_range > 0.0 { self.config.fit_range } else { default_range(model) };
        fit_restoring(model, range, order).map(Some)
    }

    /// The linear steady state with the stiffness of the linear fit: a start away from folds.
    fn linear_guess(&self, model: &Model) -> Result<DVector<f64>> {
        let k_lin = model.stiffness_per_inertia() * fit_restoring(model, default_range(model), 1)?.coefficient(1);
        Ok(self.response_about(model, model.mean_force / k_lin, k_lin))
    }

    /// The linear response about the static equilibrium fs(d) = Fm I / K with the slope
    /// there, where that equilibrium lies in contact (beyond a clearance): with free play the
    /// linear guess can sit inside the clearance, where J has no slope to leave it by.
    fn contact_guess(&self, model: &Model) -> Option<DVector<f64>> {
        let fs = model.restoring_function();
        let target = model.mean_force / model.stiffness_per_inertia();
        let clearance = fs.clearance()?;
        let region = (0..fs.slopes.len()).find(|&i| {
            let (lo, hi) = fs.bounds(i);
            let (a, b) = (fs.slopes[i] * lo + fs.offsets[i], fs.slopes[i] * hi + fs.offsets[i]);
            fs.slopes[i] > 0.0 && a.min(b) <= target && target <= a.max(b) || (lo.is_infinite() && hi.is_infinite())
        })?;
        if region == clearance {
            return None;
        }
        let static_d = (target - fs.offsets[region]) / fs.slopes[region];
        Some(self.response_about(model, static_d, model.stiffness_per_inertia() * fs.slopes[region]))
    }

    /// The linear response to the excitation with stiffness `k_lin` about the mean `mean`.
    fn response_about(&self, model: &Model, mean: f64, k_lin: f64) -> DVector<f64> {
        let c = model.damping_per_inertia();
        let mut p = DVector::zeros(1 + 2 * self.orders.len());
        p[0] = mean;
        // The excitation harmonics, and the transmission error as the force k e(t) it makes in
        // contact (cos(x) = sin(x + pi/2)), each as (order, amplitude, phase) of a sine.
        let forcing = model.excitation().into_iter().map(|h| (h.order, h.amplitude, h.phase)).chain(
            model
                .transmission_error
                .iter()
                .map(|e| (e.order * model.mesh_order, k_lin * e.amplitude, e.phase + std::f64::consts::FRAC_PI_2)),
        );
        for (order, amplitude, phase) in forcing {
            if let Some(j) = self.orders.iter().position(|&k| k == order) {
                // F sin(W t + phi) -> X = F / (k - W^2 + i c W): d = Re X sin(.) + Im X cos(.)
                let w = order as f64 * model.omega;
                let (re, im) = (k_lin - w * w, c * w);
                let norm = re * re + im * im;
                let (xr, xi) = (amplitude * re / norm, -amplitude * im / norm);
                let (s, co) = phase.sin_cos();
                // xr sin(Wt + phi) + xi cos(Wt + phi) in sin(Wt), cos(Wt)
                p[1 + 2 * j] += xr * co - xi * s;
                p[2 + 2 * j] += xr * s + xi * co;
            }
        }
        p
    }

    /// The trial coefficients nearest a hinted orbit.
    fn guess_from_hint(&self, hint: &Series) -> DVector<f64> {
        let mut p = DVector::zeros(1 + 2 * self.orders.len());
        p[0] = hint.mean;
        for (j, &k) in self.orders.iter().enumerate() {
            let (s, c) = hint.coefficients(k);
            p[1 + 2 * j] = s;
            p[2 + 2 * j] = c;
        }
        p
    }

    fn solve(&self, model: &Model, start: &Start, control: &Control) -> Result<Solution> {
        model.validate()?;
        model.check_state(start.state, "the start")?;
        if let Some(w) = start.warm.as_ref().filter(|w| !w.iter().all(|x| x.is_finite())) {
            return Err(Error::Input(format!("the start: its warm coefficients {w:?} are not all finite")));
        }
        control.check()?;
        let grid = Grid::new(model, &self.orders, self.polynomial(model)?, self.config.samples);
        // A sweep's previous solution, else a hinted orbit, else the linear response.
        let guess = match (&start.warm, &start.hint) {
            (Some(w), _) if w.len() == grid.unknowns() => DVector::from_column_slice(w),
            (_, Some(h)) if (h.base - model.omega).abs() <= 1e-12 * model.omega => self.guess_from_hint(h),
            _ => {
                // From nothing: the linear response, and where the static load holds the teeth
                // in contact, the response about that contact too; the smaller J wins.
                let first = self.minimize(grid.clone(), self.linear_guess(model)?, model, control)?;
                let Some(contact) = self.contact_guess(model) else { return Ok(first) };
                let second = self.minimize(grid, contact, model, control)?;
                return Ok(if second.residual_j < first.residual_j { second } else { first });
            }
        };
        self.minimize(grid, guess, model, control)
    }

    fn minimize(&self, grid: Grid, guess: DVector<f64>, model: &Model, control: &Control) -> Result<Solution> {
        match self.config.minimizer {
            Minimizer::LevenbergMarquardt => self.by_normal_equations(grid, guess, control),
            Minimizer::Minpack => self.by_minpack(grid, guess),
            Minimizer::NelderMead => self.by_simplex(grid, guess, model),
        }
    }

    fn by_normal_equations(&self, grid: Grid, guess: DVector<f64>, control: &Control) -> Result<Solution> {
        let mut problem = Spectral::new(grid);
        let found = solver::minimize(&mut problem, guess, self.config.max_evaluations, control)?;
        Ok(Solution {
            grid: problem.grid,
            params: found.params,
            evaluations: found.evaluations,
            termination: found.termination,
            residual_j: found.cost,
            gauss_newton_step: found.gauss_newton_step,
        })
    }

    fn by_minpack(&self, grid: Grid, guess: DVector<f64>) -> Result<Solution> {
        let mut problem = Dense::new(grid);
        problem.set_params(&guess);
        let lm = LevenbergMarquardt::new().with_patience(self.config.max_evaluations / (guess.len() + 1) + 1);
        let (solved, report) = lm.minimize(problem);
        if report.termination.was_usage_issue() || !solved.params().iter().all(|x| x.is_finite()) {
            return Err(Error::Solver(format!("Levenberg-Marquardt: {:?}", report.termination)));
        }
        let params = solved.params();
        Ok(Solution {
            gauss_newton_step: solver::gauss_newton_step(&mut Spectral::new(solved.grid.clone()), &params),
            residual_j: solved.cost(&params),
            grid: solved.grid,
            params,
            evaluations: report.number_of_evaluations,
            termination: minpack_termination(&report.termination),
        })
    }

    /// Without the `simplex` feature (argmin) there is no Nelder-Mead: said, never replaced.
    #[cfg(not(feature = "simplex"))]
    fn by_simplex(&self, _grid: Grid, _guess: DVector<f64>, _model: &Model) -> Result<Solution> {
        Err(Error::Unsupported {
            method: INFO.name.into(),
            reason: "minimizer=nelder-mead needs the library's `simplex` feature (argmin)".into(),
        })
    }

    #[cfg(feature = "simplex")]
    fn by_simplex(&self, grid: Grid, guess: DVector<f64>, model: &Model) -> Result<Solution> {
        let problem = Dense::new(grid);
        let n = guess.len();
        let scale = guess.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-3 * default_range(model));
        let mut simplex = vec![guess.as_slice().to_vec()];
        for i in 0..n {
            let mut v = guess.as_slice().to_vec();
            v[i] += 0.1 * scale;
            simplex.push(v);
        }
        let solver = argmin::solver::neldermead::NelderMead::new(simplex)
            .with_sd_tolerance(1e-16)
            .map_err(|e| Error::Solver(e.to_string()))?;
        let iterations = (self.config.max_evaluations / 2).max(10) as u64;
        let result = argmin::core::Executor::new(SimplexCost(&problem), solver)
            .configure(|state| state.max_iters(iterations))
            .run()
            .map_err(|e| Error::Solver(format!("Nelder-Mead: {e}")))?;
        let state = result.state();
        let best = state.best_param.clone().ok_or_else(|| Error::Solver("Nelder-Mead found no point".into()))?;
        let params = DVector::from_vec(best);
        let termination = if state.iter >= iterations { Termination::EvaluationLimit } else { Termination::Reduction };
        Ok(Solution {
            gauss_newton_step: solver::gauss_newton_step(&mut Spectral::new(problem.grid.clone()), &params),
            residual_j: problem.cost(&params),
            evaluations: state.iter as usize,
            grid: problem.grid,
            params,
            termination,
        })
    }
}

/// The crate's reasons in the words of [`Termination`].
fn minpack_termination(reason: &TerminationReason) -> Termination {
    match reason {
        TerminationReason::ResidualsZero => Termination::ZeroResidual,
        TerminationReason::Orthogonal => Termination::Gradient,
        TerminationReason::Converged { xtol: true, .. } => Termination::Step,
        TerminationReason::Converged { .. } => Termination::Reduction,
        TerminationReason::LostPatience => Termination::EvaluationLimit,
        TerminationReason::NoImprovementPossible(_) => Termination::Other("no improvement possible"),
        _ => Termination::Other("stopped"),
    }
}

impl Method for Ritz {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: false, stability: true, full_spectrum: false }
    }

    fn trajectory(&self, model: &Model, _initial: State, control: &Control) -> Result<Box<dyn Trajectory>> {
        let solution = self.solve(model, &Start::default(), control)?;
        Ok(Box::new(SeriesTrajectory(series(&solution.grid, &solution.params))))
    }

    fn check_settings(&self) -> crate::periodic::CheckSettings {
        self.check()
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        let solution = self.solve(model, start, control)?;
        let s = series(&solution.grid, &solution.params);
        let mut state = steady_from_periodic_series(model, INFO.name, &s);
        super::refuse_unbounded(model, &state, control)?;
        crate::periodic::check_steady(model, &mut state, &self.check(), control)?;
        state.warm_start = Some(solution.params.as_slice().to_vec());
        state.details.insert("residual_j".into(), json!(solution.residual_j));
        state.details.insert("force".into(), json!(self.config.force.word()));
        state.details.insert("minimizer".into(), json!(self.config.minimizer.word()));
        state.details.insert("evaluations".into(), json!(solution.evaluations));
        state.details.insert("termination".into(), json!(solution.termination.word()));
        state.details.insert("converged".into(), json!(solution.converged()));
        state.details.insert("gauss_newton_step".into(), json!(solution.gauss_newton_step));
        state.details.insert("harmonics".into(), json!(self.orders));
        state.details.insert("coefficients".into(), json!({ "mean": s.mean, "sine": s.sine, "cosine": s.cosine }));
        if let Some(p) = &solution.grid.polynomial {
            state.details.insert("fit".into(), json!(p));
        }
        Ok(state)
    }
}

fn series(grid: &Grid, p: &DVector<f64>) -> Series {
    Series {
        base: grid.omega,
        mean: p[0],
        orders: grid.orders.clone(),
        sine: (0..grid.orders.len()).map(|j| p[1 + 2 * j]).collect(),
        cosine: (0..grid.orders.len()).map(|j| p[2 + 2 * j]).collect(),
    }
}
