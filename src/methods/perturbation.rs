//! `--method perturbation`: second-order Lindstedt-Poincare (the paper's sec. 4) on
//! d'' + w0^2 d + eps d^3 = Fm + Fp cos(w t), where (K/I) fs(d) is replaced by its
//! least-squares cubic w0^2 d + eps d^3 over the fit range: by default the solution's own
//! amplitude |A| (w0 and eps then follow A), or a fixed range as in the paper's Fig. 3b.
//! Damping is neglected, as in the paper.
//!
//! Derived afresh (the extracted formulas are garbled), with the forcing scaled as eps^2 and
//! A = d(0) the maximum displacement of the generating solution A cos(w t):
//!   w  = w0 + eps w1 + eps^2 w2,   w1 = 3 A^2 / (8 w0),
//!   w2 = w1 A^2 / (32 w0^2) - 3 A^4 / (128 w0^3) - w1^2 / (2 w0) - Fpo / (2 w0 A),  Fpo = Fp / eps^2
//! (w^2 in the paper's w2 is w0^2 to this order; free Duffing: -21/256 eps^2 A^4 / w0^3), and
//!   d = A cos + eps A^3/(32 w^2) (cos 3 - cos) + eps^2 A^5/(1024 w^4) (cos 5 - cos)
//!       + (Fm / w^2)(1 - cos)          (the cos 3 term of d2 cancels exactly)
//! with the phase of the dominant excitation harmonic. First order drops the eps^2 A^4 terms of
//! w2 and the cos 5 term.

use super::group::{Config, Group};
use super::settings::{Kind, Settings, Spec};
use super::{Capabilities, Method, MethodInfo, SeriesTrajectory, Trajectory};
use crate::control::Control;
use crate::error::{Error, Result};
use crate::fit::{cubic_coefficients, default_range, fit_function, fit_restoring, PolynomialFit};
use crate::fourier::Series;
use crate::model::{MeshStiffness, Model, Restoring, State};
use crate::periodic::{check_steady, CheckSettings};
use crate::response::{Curve, FrequencyResponse, SweepPoint, SweepRequest};
use crate::solution::{steady_from_series, Start, SteadyState};
use serde_json::json;

/// The registry entry of the perturbation method.
pub const INFO: MethodInfo = MethodInfo {
    name: "perturbation",
    title: "Perturbation",
    short: "Perturb.",
    summary: "Lindstedt-Poincare to second order on the least-squares cubic of fs; undamped",
    specs,
    build,
    hooks: super::Hooks {
        fit: |settings| {
            let range = PerturbationConfig::from_settings(settings).ok()?.fit_range;
            Some(super::FitUse {
                order: 3,
                range: (range > 0.0).then_some(range),
                answer_range: Some("fit_range"),
                label: "perturbation's cubic".into(),
            })
        },
        reports: &[],
    },
};

const NOTE: &str = "damping neglected (Lindstedt-Poincare on the undamped cubic, as in the paper)";

crate::choice! {
    /// Which solution the method reports at a frequency where there are several.
    pub enum Root {
        /// The one nearest the last solution (a sweep), else the smallest |A|.
        Auto => "auto",
        /// A > 0.
        InPhase => "in_phase",
        /// A < 0.
        OutOfPhase => "out_of_phase",
    }
}

crate::settings_group! {
    /// The paper's second-order Lindstedt-Poincare result (eqs. 44-47).
    pub struct PerturbationConfig {
        settings {
            /// Half-width of the cubic fit of fs; 0: the solution's own amplitude.
            fit_range: f64 = 0.0, Kind::Float { min: 0.0, max: 1e6, log: false },
                "half-width of the cubic fit of fs; 0 = the solution's own amplitude (self-consistent)";
            /// Order of the expansion (1 or 2).
            order: usize = 2, Kind::Int { min: 1, max: 2 }, "order of the expansion in eps";
            /// Which solution is reported where there are several.
            branch: Root = Root::Auto, Kind::choice::<Root>(),
                "which solution at a frequency: nearest to the last (auto), or a branch";
            /// The largest distance to an exact orbit that still counts as that orbit.
            check_tolerance: f64 = crate::periodic::DEFAULT_CHECK_TOLERANCE, super::check_tolerance_kind(),
                super::CHECK_TOLERANCE_DESCRIPTION;
        }
    }
}

impl Config for PerturbationConfig {
    const METHOD: &'static str = "perturbation";
}

fn specs() -> Vec<Spec> {
    PerturbationConfig::group_specs()
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    let c = PerturbationConfig::from_settings(settings)?;
    Ok(Box::new(Perturbation { config: c }))
}

/// The perturbation method: its configuration, checked when it was built.
struct Perturbation {
    config: PerturbationConfig,
}

/// The second-order Lindstedt-Poincare solution of d'' + w0^2 d + eps d^3 = Fm + Fp cos(w t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LindstedtPoincare {
    /// w0, the natural frequency of the linear term of the least-squares cubic of (K/I) fs.
    pub w0: f64,
    /// eps, the cubic coefficient of that fit.
    pub eps: f64,
    /// Fp, the amplitude of the driving harmonic.
    pub force: f64,
    /// Fm, the mean force.
    pub mean_force: f64,
    /// True to keep the second-order terms of the expansion, false for first order only.
    pub second_order: bool,
}

impl LindstedtPoincare {
    /// The response frequency for amplitude A (signed: A < 0 is out of phase with the force).
    pub fn frequency(&self, a: f64) -> f64 {
        let (w0, eps) = (self.w0, self.eps);
        let w1 = 3.0 * eps * a * a / (8.0 * w0); // eps w1
        let forcing = if a != 0.0 {
            -self.force / (2.0 * w0 * a)
        } else if self.force == 0.0 {
            0.0
        } else {
            f64::NAN
        };
        let mut w = w0 + w1 + forcing;
        if self.second_order {
            let a2 = a * a;
            w += w1 * eps * a2 / (32.0 * w0 * w0)
                - 3.0 * eps * eps * a2 * a2 / (128.0 * w0.powi(3))
                - w1 * w1 / (2.0 * w0);
        }
        w
    }

    /// The time response at response frequency w as a series in t, with cos(tau) in phase
    /// with the force: tau = w t + shift.
    pub fn series(&self, a: f64, w: f64, shift: f64) -> Series {
        let c3 = self.eps * a.powi(3) / (32.0 * w * w);
        let c5 = if self.second_order { self.eps * self.eps * a.powi(5) / (1024.0 * w.powi(4)) } else { 0.0 };
        let mean_term = self.mean_force / (w * w);
        let amps = [(1u32, a - c3 - c5 - mean_term), (3, c3), (5, c5)];
        let (mut sine, mut cosine, mut orders) = (Vec::new(), Vec::new(), Vec::new());
        for (k, amp) in amps {
            // amp cos(k tau) = amp cos(k shift) cos(k w t) - amp sin(k shift) sin(k w t)
            let (s, c) = (k as f64 * shift).sin_cos();
            orders.push(k);
            cosine.push(amp * c);
            sine.push(-amp * s);
        }
        Series { base: w, mean: mean_term, orders, sine, cosine }
    }
}

/// How far a solution lies from the expansion's assumptions, each part relative to 1:
/// `nonlinearity` 3 |eps| A^2 / (8 w0^2), the backbone's relative frequency shift (weak
/// nonlinearity); `detuning` |w - w0| / (2 w0), the relative error of treating the forcing
/// as near-resonant; `offset` |Fm / w^2| over the fit range, the mean deflection against the
/// range fs is fitted over. Reported beside the answer; whether it holds is the exact check's
/// verdict (issue 17), not a bound on these.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Validity {
    /// 3 |eps| A^2 / (8 w0^2): the backbone's relative frequency shift.
    pub nonlinearity: f64,
    /// |w - w0| / (2 w0): the relative detuning from resonance.
    pub detuning: f64,
    /// |Fm / w^2| over the fit range: the mean deflection against the fitted range.
    pub offset: f64,
}

/// The perturbation problem of one model: which harmonic drives it and how fs is fitted.
struct Problem {
    model: Model,
    /// fs of the model, built once for the many fits of the root search.
    restoring: Restoring,
    /// A fixed fit range, or None: fit over the solution's own amplitude |A|.
    fixed_range: Option<f64>,
    order_j: u32,
    phase: f64,
    force: f64,
    second_order: bool,
}

impl Problem {
    fn new(model: &Model, fit_range: f64, second_order: bool) -> Result<Self> {
        model.validate()?;
        // The expansion is of an odd cubic restoring force with constant coefficients.
        if !(model.is_symmetric() && model.mesh == MeshStiffness::Constant && model.transmission_error.is_empty()) {
            return Err(Error::Unsupported {
                method: INFO.name.into(),
                reason: "needs a symmetric fs and constant stiffness (equal clearances, mirrored stages, no mesh-stiffness variation, no transmission error)".into(),
            });
        }
        // The dominant harmonic drives the expansion (the paper has one).
        let main = model.harmonics.iter().copied().max_by(|a, b| a.amplitude.abs().total_cmp(&b.amplitude.abs()));
        let (order_j, phase, force) = main.map_or((1, 0.0, 0.0), |h| (h.order, h.phase, h.amplitude));
        if force == 0.0 {
            return Err(Error::Solver(
                "the perturbation solution needs an excitation (Fp = 0 has only the free backbone)".into(),
            ));
        }
        let fixed_range = (fit_range > 0.0).then_some(fit_range);
        Ok(Problem {
            model: model.clone(),
            restoring: model.restoring_function(),
            fixed_range,
            order_j,
            phase,
            force,
            second_order,
        })
    }

    /// The range fs is fitted over for the amplitude A.
    fn range(&self, a: f64) -> f64 {
        let floor = 1e-9 * default_range(&self.model);
        self.fixed_range.unwrap_or(a.abs().max(floor))
    }

    fn fit(&self, a: f64) -> Result<PolynomialFit> {
        fit_function(&self.restoring, self.range(a), 3)
    }

    fn expansion(&self, a: f64) -> Result<LindstedtPoincare> {
        let [linear, cubic] = cubic_coefficients(&self.restoring, self.range(a))?;
        let k = self.model.stiffness_per_inertia();
        let w0_sq = k * linear;
        if w0_sq.is_nan() || w0_sq <= 0.0 {
            return Err(Error::Solver(format!(
                "the cubic fit has no linear stiffness (w0^2 = {w0_sq}); set fit_range"
            )));
        }
        Ok(LindstedtPoincare {
            w0: w0_sq.sqrt(),
            eps: k * cubic,
            force: self.force,
            mean_force: self.model.mean_force,
            second_order: self.second_order,
        })
    }

    fn frequency(&self, a: f64) -> f64 {
        self.expansion(a).map_or(f64::NAN, |e| e.frequency(a))
    }

    /// How far the solution of amplitude A at excitation frequency `omega` is from what the
    /// expansion assumes.
    fn validity(&self, a: f64, omega: f64) -> Result<Validity> {
        let e = self.expansion(a)?;
        let w = self.order_j as f64 * omega;
        let range = self.range(a);
        Ok(Validity {
            nonlinearity: 3.0 * e.eps.abs() * a * a / (8.0 * e.w0 * e.w0),
            detuning: (w - e.w0).abs() / (2.0 * e.w0),
            offset: (self.model.mean_force / (w * w)).abs() / range,
        })
    }

    /// (A, frequency(A)) on a log grid of |A| for each sign, to find roots by sign changes.
    fn scan_table(&self) -> [Vec<(f64, f64)>; 2] {
        let scale = default_range(&self.model).max(self.force.abs() / self.model.stiffness_per_inertia());
        [1.0, -1.0].map(|sign| {
            (0..=400)
                .map(|i| sign * scale * 10f64.powf(-7.0 + 9.0 * i as f64 / 400.0))
                .map(|a| (a, self.frequency(a)))
                .collect()
        })
    }

    /// Every amplitude A with frequency(A) = w.
    fn amplitudes(&self, w: f64) -> Vec<f64> {
        self.amplitudes_in(&self.scan_table(), w)
    }

    fn amplitudes_in(&self, table: &[Vec<(f64, f64)>; 2], w: f64) -> Vec<f64> {
        let mut roots = Vec::new();
        for grid in table {
            for pair in grid.windows(2) {
                let ((a0, f0), (a1, f1)) = ((pair[0].0, pair[0].1 - w), (pair[1].0, pair[1].1 - w));
                if f0 * f1 >= 0.0 || f0.is_nan() || f1.is_nan() {
                    continue;
                }
                roots.push(crate::bisect::halve(a0, a1, |mid| (self.frequency(mid) - w > 0.0) == (f0 > 0.0)));
            }
        }
        roots
    }

    /// The solution for amplitude A as a series in excitation time.
    fn series(&self, a: f64, omega: f64) -> Result<Series> {
        let w = self.order_j as f64 * omega;
        let shift = self.phase - std::f64::consts::FRAC_PI_2; // Fp sin(w t + phi) = Fp cos(tau)
        let mut s = self.expansion(a)?.series(a, w, shift);
        s.orders.iter_mut().for_each(|k| *k *= self.order_j);
        s.base = omega;
        Ok(s)
    }
}

impl Perturbation {
    /// How its answers are held against the exact flow.
    fn check(&self) -> CheckSettings {
        CheckSettings { tolerance: self.config.check_tolerance }
    }

    fn pick(&self, roots: &[f64], previous: Option<f64>) -> Option<f64> {
        let allowed = roots.iter().copied().filter(|a| match self.config.branch {
            Root::InPhase => *a > 0.0,
            Root::OutOfPhase => *a < 0.0,
            Root::Auto => true,
        });
        match previous {
            Some(p) => allowed.min_by(|x, y| (x - p).abs().total_cmp(&(y - p).abs())),
            None => allowed.min_by(|x, y| x.abs().total_cmp(&y.abs())),
        }
    }

    fn solve(&self, model: &Model, previous: Option<f64>) -> Result<(Problem, f64)> {
        let problem = Problem::new(model, self.config.fit_range, self.config.order == 2)?;
        let roots = problem.amplitudes(problem.order_j as f64 * model.omega);
        let a = self.pick(&roots, previous).ok_or_else(|| {
            Error::Solver(format!(
                "no {} solution of the perturbation equation at w = {}",
                self.config.branch, model.omega
            ))
        })?;
        Ok((problem, a))
    }
}

impl Method for Perturbation {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: false, stability: true, full_spectrum: false }
    }

    fn trajectory(&self, model: &Model, _initial: State, _control: &Control) -> Result<Box<dyn Trajectory>> {
        let (problem, a) = self.solve(model, None)?;
        Ok(Box::new(SeriesTrajectory(problem.series(a, model.omega)?)))
    }

    fn check_settings(&self) -> CheckSettings {
        self.check()
    }

    fn steady(&self, model: &Model, start: &Start, control: &Control) -> Result<SteadyState> {
        // A sweep's previous amplitude, else the hinted orbit's first harmonic projected on the
        // force (its sign tells the branch).
        let previous = start.warm.as_ref().and_then(|w| w.first().copied()).or_else(|| {
            let hint = start.hint.as_ref()?;
            let problem = Problem::new(model, self.config.fit_range, self.config.order == 2).ok()?;
            let (s, c) = hint.coefficients(problem.order_j);
            // In phase with Fp sin(j w t + phi) means along sin(phi) cos + cos(phi) sin.
            let (sp, cp) = problem.phase.sin_cos();
            Some(s * cp + c * sp)
        });
        let (problem, a) = self.solve(model, previous)?;
        let validity = problem.validity(a, model.omega)?;
        let series = problem.series(a, model.omega)?;
        let mut state = steady_from_series(model, INFO.name, &series, 1);
        check_steady(model, &mut state, &self.check(), control)?;
        if let Some(refused) = state.exact_check.as_ref().filter(|c| !c.is_orbit()) {
            return Err(Error::Unsupported {
                method: INFO.name.into(),
                reason: format!(
                    "no exact orbit near its answer at w = {} (amplitude {}): {}",
                    crate::error::number(model.omega),
                    crate::error::number(state.amplitude),
                    refused.reason.as_deref().unwrap_or("verdict none")
                ),
            });
        }
        state.details.insert("validity".into(), json!(validity));
        state.warm_start = Some(vec![a]);
        let e = problem.expansion(a)?;
        let fit = problem.fit(a)?;
        let fit1 = fit_restoring(model, fit.range, 1)?;
        let fit5 = fit_restoring(model, fit.range, 5)?;
        state.details.insert("note".into(), json!(NOTE));
        state.details.insert("generating_amplitude".into(), json!(a));
        state.details.insert("w0".into(), json!(e.w0));
        state.details.insert("eps".into(), json!(e.eps));
        state.details.insert("eps_a2_over_w0_sq".into(), json!(e.eps * a * a / (e.w0 * e.w0)));
        state.details.insert("order".into(), json!(self.config.order));
        state.details.insert("fit_range".into(), json!(fit.range));
        state.details.insert("fit_cubic".into(), json!(fit.coefficients));
        state.details.insert("fit_linear".into(), json!(fit1.coefficients));
        state.details.insert("fit_fifth".into(), json!(fit5.coefficients));
        Ok(state)
    }

    /// The closed-form curve A(w): every solution at each frequency, by branch.
    fn frequency_response(
        &self,
        model: &Model,
        request: &SweepRequest,
        _initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Option<Result<FrequencyResponse>> {
        let run = || -> Result<FrequencyResponse> {
            let problem = Problem::new(model, self.config.fit_range, self.config.order == 2)?;
            let table = problem.scan_table();
            let grid = request.grid();
            control.set_total(grid.len());
            let mut points = Vec::new();
            for &omega in &grid {
                control.check()?;
                for a in problem.amplitudes_in(&table, problem.order_j as f64 * omega) {
                    let s = problem.series(a, omega)?;
                    let curve = if a > 0.0 { Curve::InPhase } else { Curve::OutOfPhase };
                    let point = SweepPoint::from_series(model, &s, omega, curve, 1, None);
                    sink(&point);
                    points.push(point);
                }
                control.advance(1);
            }
            Ok(FrequencyResponse { points, bifurcations: Vec::new() })
        };
        Some(run())
    }
}
