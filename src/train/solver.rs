//! How a train's steady state is found: the method (exact, integration or harmonic balance)
//! and the search, built from `--method` and `--opt` as for a gear pair.

use crate::error::{Error, Result};
use crate::integrator::Tolerances;
use crate::methods::hbm::HbmConfig;
use crate::methods::shooting::SearchSettings;

/// How a train's motion is computed: its exact flow, step-wise integration (the independent
/// check), or harmonic balance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrainMethod {
    /// The closed form in every combination of regions ([`crate::orbit::piecewise::PiecewiseFlow`]).
    Exact,
    /// Dormand-Prince with every crossing located ([`crate::orbit::integrated::IntegratedFlow`]), with these tolerances.
    Integration(Tolerances),
    /// Harmonic balance ([`super::balance`]): a periodic orbit as a Fourier series, with no
    /// flow (it answers `steady`, `sweep` and `compare`; what runs a flow refuses it).
    HarmonicBalance(HbmConfig),
}

impl TrainMethod {
    /// The method's name, as `--method` takes it.
    pub fn name(&self) -> &'static str {
        match self {
            TrainMethod::Exact => super::table::METHOD,
            TrainMethod::Integration(_) => crate::methods::integration::INFO.name,
            TrainMethod::HarmonicBalance(_) => crate::methods::hbm::INFO.name,
        }
    }
}

/// The methods that take trains, by name.
pub const METHODS: [&str; 3] =
    [super::table::METHOD, crate::methods::integration::INFO.name, crate::methods::hbm::INFO.name];

/// The methods that take trains, the cheapest sweep first: a view that sweeps them all shows
/// the quick ones while the slow one (integration, hundreds of periods a point) runs.
pub const CHEAPEST_FIRST: [&str; 3] =
    [super::table::METHOD, crate::methods::hbm::INFO.name, crate::methods::integration::INFO.name];

/// The methods that take trains, as a sentence lists them ("exact, integration or hbm").
pub fn method_list() -> String {
    let (last, rest) = METHODS.split_last().expect("methods take trains");
    format!("{} or {last}", rest.join(", "))
}

/// Harmonic balance's settings that are the gear pair's arc-length continuation: a train's
/// sweep by harmonic balance is continued point by point, so they mean nothing there.
const CONTINUATION_SETTINGS: [&str; 4] = ["step", "step_max", "max_points", "subharmonics"];

/// What a train's steady state is found with: the method and the search.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainSolver {
    /// The flow.
    pub method: TrainMethod,
    /// How the steady state is looked for.
    pub search: SearchSettings,
}

impl Default for TrainSolver {
    fn default() -> Self {
        TrainSolver { method: TrainMethod::Exact, search: SearchSettings::default() }
    }
}

impl From<SearchSettings> for TrainSolver {
    /// The exact method with this search.
    fn from(search: SearchSettings) -> Self {
        TrainSolver { method: TrainMethod::Exact, search }
    }
}

impl TrainSolver {
    /// The method named `method` with `options` (`--opt KEY=VALUE`) applied, each checked
    /// against its range as for one gear pair; a method that does not take trains is refused.
    pub fn named(method: &str, options: &[(&str, &str)]) -> Result<Self> {
        use crate::methods::group::Config;
        if !METHODS.contains(&method) {
            return Err(Error::Input(format!(
                "--method {method}: gear trains are solved by {} (perturbation and Ritz are the paper's one-coordinate methods)",
                method_list()
            )));
        }
        if method == crate::methods::hbm::INFO.name {
            // The balance's own settings, as the pair's harmonic balance declares them, less
            // its arc-length continuation's.
            use crate::methods::group::Group;
            let specs = HbmConfig::group_specs();
            let taken: Vec<&str> = specs.iter().map(|s| s.key).filter(|k| !CONTINUATION_SETTINGS.contains(k)).collect();
            if let Some((key, _)) = options.iter().find(|(k, _)| !taken.contains(k)) {
                let why = if CONTINUATION_SETTINGS.contains(key) {
                    "a setting of the gear pair's arc-length continuation; a train's harmonic balance is continued point by point"
                } else {
                    "unknown setting of `hbm`"
                };
                return Err(Error::Input(format!("--opt {key}: {why}; a train's takes {}", taken.join(", "))));
            }
        }
        let mut settings = crate::methods::default_settings(method)?;
        for (key, value) in options {
            settings.set(key, value)?;
        }
        if method == super::table::METHOD {
            let config = crate::methods::exact::ExactConfig::from_settings(&settings)?;
            return Ok(TrainSolver { method: TrainMethod::Exact, search: config.search });
        }
        if method == crate::methods::hbm::INFO.name {
            let config = HbmConfig::from_settings(&settings)?;
            crate::hbm::samples_used(config.harmonics, config.samples)?;
            return Ok(TrainSolver { method: TrainMethod::HarmonicBalance(config), search: SearchSettings::default() });
        }
        let c = crate::methods::integration::IntegrationConfig::from_settings(&settings)?;
        let tolerances = Tolerances { relative: c.rtol, absolute: c.atol, max_steps: c.max_steps };
        Ok(TrainSolver { method: TrainMethod::Integration(tolerances), search: c.search })
    }
}

/// The search settings of the exact method with `options` (`--opt KEY=VALUE`) applied, each
/// checked against its range as for one gear pair.
pub fn search_settings(options: &[(&str, &str)]) -> Result<SearchSettings> {
    Ok(TrainSolver::named(super::table::METHOD, options)?.search)
}

#[cfg(test)]
mod tests {
    use super::{CHEAPEST_FIRST, METHODS};

    #[test]
    fn the_cheapest_first_are_the_methods_that_take_trains() {
        let (mut cheap, mut all) = (CHEAPEST_FIRST.to_vec(), METHODS.to_vec());
        cheap.sort_unstable();
        all.sort_unstable();
        assert_eq!(cheap, all);
    }
}
