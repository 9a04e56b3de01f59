//! `--method ritz`: the Ritz method (the paper's sec. 5). The trial function
//! d(t) = a0 + sum_k (a_k sin k w t + b_k cos k w t) over a chosen set of harmonics minimises
//! J = integral over one period of E^2, E = d'' + (C/I) d' + (K/I) fs(d) - F(t).
//!
//! fs is either exact (J by quadrature on a fine uniform grid) or, as in the paper, a
//! least-squares polynomial of order 1, 3 or 5, for which the uniform grid with more than
//! 2 p H points integrates J exactly (E is then a trigonometric polynomial). J is a sum of
//! squares, so Levenberg-Marquardt (the `levenberg-marquardt` crate, a MINPACK port) is the
//! default; the paper's simplex search is `minimizer=nelder-mead` (argmin).

use super::settings::{Choice, Kind, Settings, Spec, Value};
use super::{Capabilities, Method, MethodInfo, SeriesTrajectory, Trajectory};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fit::{default_range, fit_restoring, PolynomialFit};
use crate::fourier::Series;
use crate::model::{Model, State};
use crate::solution::{steady_from_series, Start, SteadyState};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};
use serde_json::json;

pub const INFO: MethodInfo = MethodInfo {
    name: "ritz",
    title: "Ritz",
    short: "Ritz",
    summary: "least-squares residual of a harmonic trial function, exact fs or the paper's polynomial fits",
    specs,
    build,
};

crate::choice! {
    /// The restoring force in the residual.
    pub enum Force {
        /// fs itself, J by quadrature.
        Exact => "exact",
        /// The paper's least-squares polynomials of fs (Figs. 3, 4).
        Poly1 => "poly1",
        Poly3 => "poly3",
        Poly5 => "poly5",
    }
}

crate::choice! {
    /// How J is minimised.
    pub enum Minimizer {
        LevenbergMarquardt => "levenberg-marquardt",
        /// The paper's simplex search.
        NelderMead => "nelder-mead",
    }
}

fn specs() -> Vec<Spec> {
    vec![
        Spec {
            key: "harmonics",
            description:
                "harmonics k of the trial function (the mean is always in); the paper: 1,3 / 1,3,5 / 1,3,5,7,9",
            kind: Kind::IntList { min: 0, max: 64 },
            default: Value::IntList((0..=9).collect()),
        },
        Spec {
            key: "force",
            description: "restoring force: exact fs by quadrature, or the paper's least-squares polynomial",
            kind: Kind::choice::<Force>(),
            default: Value::Choice("exact".into()),
        },
        Spec {
            key: "fit_range",
            description: "half-width of the polynomial fit of fs; 0 = 3 b",
            kind: Kind::Float { min: 0.0, max: 1e6, log: false },
            default: Value::Float(0.0),
        },
        Spec {
            key: "minimizer",
            description: "Levenberg-Marquardt (fast) or the paper's Nelder-Mead simplex",
            kind: Kind::choice::<Minimizer>(),
            default: Value::Choice("levenberg-marquardt".into()),
        },
        Spec {
            key: "samples",
            description: "quadrature points per period (raised for polynomials to integrate J exactly)",
            kind: Kind::Int { min: 16, max: 65536 },
            default: Value::Int(2048),
        },
        Spec {
            key: "max_evaluations",
            description: "residual evaluations allowed to the minimiser",
            kind: Kind::Int { min: 10, max: 10_000_000 },
            default: Value::Int(200_000),
        },
    ]
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let orders: Vec<u32> = settings.int_list("harmonics")?.iter().filter(|&&k| k > 0).map(|&k| k as u32).collect();
    if orders.is_empty() {
        return Err(Error::Input("setting `harmonics` of `ritz`: give at least one harmonic k >= 1".into()));
    }
    Ok(Box::new(Ritz {
        orders,
        force: settings.choice("force")?,
        fit_range: settings.float("fit_range")?,
        minimizer: settings.choice("minimizer")?,
        samples: settings.count("samples")?,
        max_evaluations: settings.count("max_evaluations")?,
    }))
}

/// The Ritz method's typed configuration.
struct Ritz {
    orders: Vec<u32>,
    force: Force,
    fit_range: f64,
    minimizer: Minimizer,
    samples: usize,
    max_evaluations: usize,
}

/// The residual of the equation of motion on the quadrature grid.
#[derive(Clone)]
struct Residual {
    damping: f64,
    stiffness: f64,
    model: Model,
    polynomial: Option<PolynomialFit>,
    omega: f64,
    orders: Vec<u32>,
    /// sin and cos of k w t_i, one row per order.
    sines: Vec<Vec<f64>>,
    cosines: Vec<Vec<f64>>,
    forcing: Vec<f64>,
    weight: f64,
    params: DVector<f64>,
}

impl Residual {
    fn new(model: &Model, orders: &[u32], polynomial: Option<PolynomialFit>, samples: usize) -> Self {
        let top = *orders.iter().max().unwrap_or(&1) as usize;
        let degree = polynomial.as_ref().map_or(1, |p| *p.powers.iter().max().unwrap_or(&1) as usize);
        // Exact quadrature of a trigonometric polynomial of degree 2 p H needs > 2 p H points.
        let n = samples.max(2 * degree * top + 2 * top + 2);
        let period = model.period();
        let times: Vec<f64> = (0..n).map(|i| i as f64 * period / n as f64).collect();
        let w = model.omega;
        let sines = orders.iter().map(|&k| times.iter().map(|t| (k as f64 * w * t).sin()).collect()).collect();
        let cosines = orders.iter().map(|&k| times.iter().map(|t| (k as f64 * w * t).cos()).collect()).collect();
        Residual {
            damping: model.damping_per_inertia(),
            stiffness: model.stiffness_per_inertia(),
            model: model.clone(),
            polynomial,
            omega: w,
            orders: orders.to_vec(),
            sines,
            cosines,
            forcing: times.iter().map(|&t| model.force(t)).collect(),
            weight: (period / n as f64).sqrt(),
            params: DVector::zeros(1 + 2 * orders.len()),
        }
    }

    fn n(&self) -> usize {
        self.forcing.len()
    }

    /// d, d', d'' at sample i.
    fn motion(&self, p: &DVector<f64>, i: usize) -> [f64; 3] {
        let mut m = [p[0], 0.0, 0.0];
        for (j, &k) in self.orders.iter().enumerate() {
            let kw = k as f64 * self.omega;
            let (a, b) = (p[1 + 2 * j], p[2 + 2 * j]);
            let (s, c) = (self.sines[j][i], self.cosines[j][i]);
            m[0] += a * s + b * c;
            m[1] += kw * (a * c - b * s);
            m[2] -= kw * kw * (a * s + b * c);
        }
        m
    }

    fn force_and_slope(&self, d: f64) -> (f64, f64) {
        match &self.polynomial {
            Some(p) => (p.value(d), p.slope(d)),
            None => (self.model.restoring(d), self.model.restoring_slope(d)),
        }
    }

    fn residual_vector(&self, p: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(self.n(), |i, _| {
            let [d, v, a] = self.motion(p, i);
            self.weight * (a + self.damping * v + self.stiffness * self.force_and_slope(d).0 - self.forcing[i])
        })
    }

    /// J = integral of E^2 over one period.
    fn cost(&self, p: &DVector<f64>) -> f64 {
        self.residual_vector(p).norm_squared()
    }

    fn jacobian_matrix(&self, p: &DVector<f64>) -> DMatrix<f64> {
        let mut jac = DMatrix::zeros(self.n(), p.len());
        for i in 0..self.n() {
            let d = self.motion(p, i)[0];
            let ks = self.stiffness * self.force_and_slope(d).1;
            jac[(i, 0)] = self.weight * ks;
            for (j, &k) in self.orders.iter().enumerate() {
                let kw = k as f64 * self.omega;
                let (s, c) = (self.sines[j][i], self.cosines[j][i]);
                jac[(i, 1 + 2 * j)] = self.weight * ((ks - kw * kw) * s + self.damping * kw * c);
                jac[(i, 2 + 2 * j)] = self.weight * ((ks - kw * kw) * c - self.damping * kw * s);
            }
        }
        jac
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Residual {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.params.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residual_vector(&self.params))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        Some(self.jacobian_matrix(&self.params))
    }
}

struct SimplexCost<'a>(&'a Residual);

impl argmin::core::CostFunction for SimplexCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.0.cost(&DVector::from_column_slice(p)))
    }
}

impl Ritz {
    fn polynomial(&self, model: &Model) -> Result<Option<PolynomialFit>> {
        let order = match self.force {
            Force::Poly1 => 1,
            Force::Poly3 => 3,
            Force::Poly5 => 5,
            Force::Exact => return Ok(None),
        };
        let range = if self.fit_range > 0.0 { self.fit_range } else { default_range(model) };
        fit_restoring(model, range, order).map(Some)
    }

    /// The linear steady state with the stiffness of the linear fit: a start away from folds.
    fn linear_guess(&self, model: &Model) -> Result<DVector<f64>> {
        let k_lin = model.stiffness_per_inertia() * fit_restoring(model, default_range(model), 1)?.coefficient(1);
        let c = model.damping_per_inertia();
        let mut p = DVector::zeros(1 + 2 * self.orders.len());
        p[0] = model.mean_force / k_lin;
        for h in &model.harmonics {
            if let Some(j) = self.orders.iter().position(|&k| k == h.order) {
                // Fp sin(W t + phi) -> X = Fp / (k - W^2 + i c W): d = Re X sin(.) + Im X cos(.)
                let w = h.order as f64 * model.omega;
                let (re, im) = (k_lin - w * w, c * w);
                let norm = re * re + im * im;
                let (xr, xi) = (h.amplitude * re / norm, -h.amplitude * im / norm);
                let (s, co) = h.phase.sin_cos();
                // xr sin(Wt + phi) + xi cos(Wt + phi) in sin(Wt), cos(Wt)
                p[1 + 2 * j] = xr * co - xi * s;
                p[2 + 2 * j] = xr * s + xi * co;
            }
        }
        Ok(p)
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

    fn solve(&self, model: &Model, start: &Start, control: &Control) -> Result<(Residual, DVector<f64>, usize)> {
        model.validate()?;
        control.check()?;
        let mut problem = Residual::new(model, &self.orders, self.polynomial(model)?, self.samples);
        // A sweep's previous solution, else a hinted orbit, else the linear response.
        let guess = match (&start.warm, &start.hint) {
            (Some(w), _) if w.len() == problem.params.len() => DVector::from_column_slice(w),
            (_, Some(h)) if (h.base - model.omega).abs() <= 1e-12 * model.omega => self.guess_from_hint(h),
            _ => self.linear_guess(model)?,
        };
        let (params, evaluations) = if self.minimizer == Minimizer::NelderMead {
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
            let iterations = (self.max_evaluations / 2).max(10) as u64;
            let result = argmin::core::Executor::new(SimplexCost(&problem), solver)
                .configure(|state| state.max_iters(iterations))
                .run()
                .map_err(|e| Error::Solver(format!("Nelder-Mead: {e}")))?;
            let state = result.state();
            let best = state.best_param.clone().ok_or_else(|| Error::Solver("Nelder-Mead found no point".into()))?;
            (DVector::from_vec(best), state.iter as usize)
        } else {
            problem.set_params(&guess);
            let lm = LevenbergMarquardt::new().with_patience(self.max_evaluations / (guess.len() + 1) + 1);
            let (solved, report) = lm.minimize(problem.clone());
            if report.termination.was_usage_issue() || !solved.params.iter().all(|x| x.is_finite()) {
                return Err(Error::Solver(format!("Levenberg-Marquardt: {:?}", report.termination)));
            }
            (solved.params.clone(), report.number_of_evaluations)
        };
        problem.params = params.clone();
        Ok((problem, params, evaluations))
    }
}

impl Method for Ritz {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: false, stability: false, full_spectrum: false }
    }

    fn trajectory(&self, model: &Model, _initial: State, control: &Control) -> Result<Box<dyn Trajectory>> {
        let (problem, params, _) = self.solve(model, &Start::default(), control)?;
        Ok(Box::new(SeriesTrajectory(series(&problem, &params))))
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        let (problem, params, evaluations) = self.solve(model, start, control)?;
        let s = series(&problem, &params);
        let mut state = steady_from_series(model, INFO.name, &s, 1);
        state.warm_start = Some(params.as_slice().to_vec());
        let residual = problem.cost(&params);
        state.details.insert("residual_j".into(), json!(residual));
        state.details.insert("force".into(), json!(self.force.word()));
        state.details.insert("minimizer".into(), json!(self.minimizer.word()));
        state.details.insert("evaluations".into(), json!(evaluations));
        state.details.insert("harmonics".into(), json!(self.orders));
        state.details.insert("coefficients".into(), json!({ "mean": s.mean, "sine": s.sine, "cosine": s.cosine }));
        if let Some(p) = &problem.polynomial {
            state.details.insert("fit".into(), json!(p));
        }
        Ok(state)
    }
}

fn series(problem: &Residual, p: &DVector<f64>) -> Series {
    Series {
        base: problem.omega,
        mean: p[0],
        orders: problem.orders.clone(),
        sine: (0..problem.orders.len()).map(|j| p[1 + 2 * j]).collect(),
        cosine: (0..problem.orders.len()).map(|j| p[2 + 2 * j]).collect(),
    }
}
