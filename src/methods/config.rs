//! Typed configurations of the methods. Their fields are the methods' settings (the keys of
//! `--opt KEY=VALUE` and of the view's settings panel) with the same ranges: [`Config::method`]
//! checks each field against its documented range and builds the method, so a config and
//! the string settings always mean the same thing.
//!
//! ```
//! use backlash::methods::config::{Config, RitzConfig};
//! use backlash::methods::ritz::Force;
//! use backlash::{Control, Model, Start};
//! let ritz = RitzConfig { harmonics: vec![1, 3], force: Force::Poly3, ..RitzConfig::default() }.method().unwrap();
//! let model = Model { omega: 0.7, ..Model::default() };
//! let steady = ritz.steady(&model, &Start::default(), &Control::new()).unwrap();
//! assert!(steady.amplitude > 0.0);
//! ```

use super::hbm::Toggle;
use super::perturbation::Branch;
use super::ritz::{Force, Minimizer};
use super::settings::{Choice, Settings, Value};
use super::shooting::Lyapunov;
use super::{build, default_settings, Method};
use crate::error::Result;

/// A method's typed configuration.
pub trait Config: Sized {
    /// The method's name in the registry.
    const METHOD: &'static str;

    /// The fields as settings, by key.
    fn values(&self) -> Vec<(&'static str, Value)>;

    /// The configuration the string settings describe.
    fn from_settings(settings: &Settings) -> Result<Self>;

    /// The string settings of this configuration, each checked against its range.
    fn settings(&self) -> Result<Settings> {
        let mut settings = default_settings(Self::METHOD)?;
        for (key, value) in self.values() {
            settings.set_value(key, value)?;
        }
        Ok(settings)
    }

    /// The method, after checking every field (the error names the field and its range).
    fn method(&self) -> Result<Box<dyn Method>> {
        build(&self.settings()?)
    }

    /// The method's defaults (its documented settings).
    fn defaults() -> Self {
        // The registry's defaults are in range (a test builds every method with them).
        default_settings(Self::METHOD).and_then(|s| Self::from_settings(&s)).expect("the registry's defaults are valid")
    }
}

fn choice<T: Choice>(x: T) -> Value {
    Value::Choice(x.word().to_string())
}

/// How the time-domain methods (exact, integration) look for the steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchConfig {
    /// Excitation periods run forward at most to reach the steady state.
    pub max_periods: usize,
    /// Closure of the period map that counts as periodic, relative to the orbit's scale.
    pub tolerance: f64,
    /// Longest period looked for, in excitation periods.
    pub max_multiple: u32,
    /// How the largest Lyapunov exponent is reported.
    pub lyapunov: Lyapunov,
    /// Periods the exponent of motion with no period is averaged over.
    pub lyapunov_periods: usize,
    /// Periods of the 0-1 test for chaos (0: off).
    pub chaos_test: usize,
    /// Times `max_periods` motion with no period may run in all where a stable orbit was found.
    pub transient_budget: usize,
}

impl SearchConfig {
    fn values(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("max_periods", Value::Int(self.max_periods as i64)),
            ("tolerance", Value::Float(self.tolerance)),
            ("max_multiple", Value::Int(i64::from(self.max_multiple))),
            ("lyapunov", choice(self.lyapunov)),
            ("lyapunov_periods", Value::Int(self.lyapunov_periods as i64)),
            ("chaos_test", Value::Int(self.chaos_test as i64)),
            ("transient_budget", Value::Int(self.transient_budget as i64)),
        ]
    }

    /// The search settings the string settings describe.
    pub fn from_settings(s: &Settings) -> Result<Self> {
        Ok(SearchConfig {
            max_periods: s.count("max_periods")?,
            tolerance: s.float("tolerance")?,
            max_multiple: s.count("max_multiple")? as u32,
            lyapunov: s.choice("lyapunov")?,
            lyapunov_periods: s.count("lyapunov_periods")?,
            chaos_test: s.count("chaos_test")?,
            transient_budget: s.count("transient_budget")?,
        })
    }
}

/// The exact piecewise solution (the paper's "discretization").
#[derive(Debug, Clone, PartialEq)]
pub struct ExactConfig {
    /// How the steady state is looked for.
    pub search: SearchConfig,
}

impl Config for ExactConfig {
    const METHOD: &'static str = "exact";
    fn values(&self) -> Vec<(&'static str, Value)> {
        self.search.values()
    }
    fn from_settings(s: &Settings) -> Result<Self> {
        Ok(ExactConfig { search: SearchConfig::from_settings(s)? })
    }
}

/// Step-wise integration with zero-crossing location.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegrationConfig {
    /// Relative tolerance of a step.
    pub rtol: f64,
    /// Absolute tolerance of a step, relative to the model's displacement scale.
    pub atol: f64,
    /// Steps allowed in one run.
    pub max_steps: usize,
    /// How the steady state is looked for.
    pub search: SearchConfig,
}

impl Config for IntegrationConfig {
    const METHOD: &'static str = "integration";
    fn values(&self) -> Vec<(&'static str, Value)> {
        let mut v = vec![
            ("rtol", Value::Float(self.rtol)),
            ("atol", Value::Float(self.atol)),
            ("max_steps", Value::Int(self.max_steps as i64)),
        ];
        v.extend(self.search.values());
        v
    }
    fn from_settings(s: &Settings) -> Result<Self> {
        Ok(IntegrationConfig {
            rtol: s.float("rtol")?,
            atol: s.float("atol")?,
            max_steps: s.count("max_steps")?,
            search: SearchConfig::from_settings(s)?,
        })
    }
}

/// The paper's second-order Lindstedt-Poincare result (eqs. 44-47).
#[derive(Debug, Clone, PartialEq)]
pub struct PerturbationConfig {
    /// Half-width of the cubic fit of fs; 0: the solution's own amplitude.
    pub fit_range: f64,
    /// Order of the expansion (1 or 2).
    pub order: usize,
    /// Which solution is reported where there are several.
    pub branch: Branch,
    /// The largest distance to an exact orbit that still counts as that orbit.
    pub check_tolerance: f64,
}

impl Config for PerturbationConfig {
    const METHOD: &'static str = "perturbation";
    fn values(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("fit_range", Value::Float(self.fit_range)),
            ("order", Value::Int(self.order as i64)),
            ("branch", choice(self.branch)),
            ("check_tolerance", Value::Float(self.check_tolerance)),
        ]
    }
    fn from_settings(s: &Settings) -> Result<Self> {
        Ok(PerturbationConfig {
            fit_range: s.float("fit_range")?,
            order: s.count("order")?,
            branch: s.choice("branch")?,
            check_tolerance: s.float("check_tolerance")?,
        })
    }
}

/// Ritz: a trial Fourier series minimising the paper's residual J.
#[derive(Debug, Clone, PartialEq)]
pub struct RitzConfig {
    /// Harmonics k of the trial function (the mean is always in).
    pub harmonics: Vec<u32>,
    /// The restoring force: exact by quadrature, or the paper's least-squares polynomial.
    pub force: Force,
    /// Half-width of the polynomial fit of fs; 0: 3 b.
    pub fit_range: f64,
    /// How J is minimised.
    pub minimizer: Minimizer,
    /// Quadrature points per period.
    pub samples: usize,
    /// Residual evaluations allowed to the minimiser.
    pub max_evaluations: usize,
    /// The largest distance to an exact orbit that still counts as that orbit.
    pub check_tolerance: f64,
}

impl Config for RitzConfig {
    const METHOD: &'static str = "ritz";
    fn values(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("harmonics", Value::IntList(self.harmonics.iter().map(|&k| i64::from(k)).collect())),
            ("force", choice(self.force)),
            ("fit_range", Value::Float(self.fit_range)),
            ("minimizer", choice(self.minimizer)),
            ("samples", Value::Int(self.samples as i64)),
            ("max_evaluations", Value::Int(self.max_evaluations as i64)),
            ("check_tolerance", Value::Float(self.check_tolerance)),
        ]
    }
    fn from_settings(s: &Settings) -> Result<Self> {
        Ok(RitzConfig {
            harmonics: s.int_list("harmonics")?.iter().map(|&k| k as u32).collect(),
            force: s.choice("force")?,
            fit_range: s.float("fit_range")?,
            minimizer: s.choice("minimizer")?,
            samples: s.count("samples")?,
            max_evaluations: s.count("max_evaluations")?,
            check_tolerance: s.float("check_tolerance")?,
        })
    }
}

/// Multi-term harmonic balance with arc-length continuation and Floquet stability.
#[derive(Debug, Clone, PartialEq)]
pub struct HbmConfig {
    /// Harmonics of the base frequency.
    pub harmonics: usize,
    /// The base frequency is w / nu (nu = 2: period-2 orbits).
    pub nu: u32,
    /// Time samples per period of the alternating frequency-time scheme.
    pub samples: usize,
    /// Newton's residual, relative to the force scale.
    pub tolerance: f64,
    /// First arc-length step.
    pub step: f64,
    /// Largest arc-length step.
    pub step_max: f64,
    /// Points of a branch at most.
    pub max_points: usize,
    /// Start the branch of twice the period at each period doubling.
    pub subharmonics: bool,
    /// The largest distance to an exact orbit that still counts as that orbit.
    pub check_tolerance: f64,
}

impl Config for HbmConfig {
    const METHOD: &'static str = "hbm";
    fn values(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("harmonics", Value::Int(self.harmonics as i64)),
            ("nu", Value::Int(i64::from(self.nu))),
            ("samples", Value::Int(self.samples as i64)),
            ("tolerance", Value::Float(self.tolerance)),
            ("step", Value::Float(self.step)),
            ("step_max", Value::Float(self.step_max)),
            ("max_points", Value::Int(self.max_points as i64)),
            ("subharmonics", choice(if self.subharmonics { Toggle::On } else { Toggle::Off })),
            ("check_tolerance", Value::Float(self.check_tolerance)),
        ]
    }
    fn from_settings(s: &Settings) -> Result<Self> {
        Ok(HbmConfig {
            harmonics: s.count("harmonics")?,
            nu: s.count("nu")? as u32,
            samples: s.count("samples")?,
            tolerance: s.float("tolerance")?,
            step: s.float("step")?,
            step_max: s.float("step_max")?,
            max_points: s.count("max_points")?,
            subharmonics: s.choice::<Toggle>("subharmonics")? == Toggle::On,
            check_tolerance: s.float("check_tolerance")?,
        })
    }
}

macro_rules! defaults {
    ($($name:ident),+) => {
        $(impl Default for $name {
            fn default() -> Self {
                <$name as Config>::defaults()
            }
        })+
    };
}
defaults!(ExactConfig, IntegrationConfig, PerturbationConfig, RitzConfig, HbmConfig);

#[cfg(test)]
mod tests {
    use super::*;

    /// Each config's defaults are its settings' defaults, both ways, and a field out of its
    /// range is refused with its key.
    #[test]
    fn configs_and_settings_mean_the_same() {
        fn round<C: Config + Default + PartialEq + std::fmt::Debug>() {
            let c = C::default();
            let back = C::from_settings(&c.settings().unwrap()).unwrap();
            assert_eq!(back, c, "{}", C::METHOD);
            assert!(c.method().is_ok(), "{}", C::METHOD);
        }
        round::<ExactConfig>();
        round::<IntegrationConfig>();
        round::<PerturbationConfig>();
        round::<RitzConfig>();
        round::<HbmConfig>();
        let bad = HbmConfig { harmonics: 0, ..HbmConfig::default() };
        let e = bad.method().err().unwrap().to_string();
        assert!(e.contains("harmonics"), "{e}");
        let ritz = RitzConfig { samples: 3, ..RitzConfig::default() }.method().err().unwrap().to_string();
        assert!(ritz.contains("samples") && ritz.contains("16"), "{ritz}");
    }
}
