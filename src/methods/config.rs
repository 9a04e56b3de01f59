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

pub use super::exact::ExactConfig;
pub use super::group::Config;
pub use super::hbm::HbmConfig;
pub use super::integration::IntegrationConfig;
pub use super::perturbation::PerturbationConfig;
pub use super::ritz::RitzConfig;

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
