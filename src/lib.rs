//! `backlash`: the non-linear torsional vibration of a gear pair with backlash.
//!
//! The library holds the model, the five solution methods behind one interface
//! ([`methods::Method`]), steady states, spectra and frequency sweeps. It has no terminal
//! code: the command line and the TUI in the binary sit on top of it.

pub mod analysis;
pub mod compare;
pub mod control;
pub mod error;
pub mod exact;
pub mod fit;
pub mod flow;
pub mod fourier;
pub mod hbm;
pub mod integrator;
pub mod methods;
pub mod model;
pub mod preset;
pub mod spectrum;
pub mod steady;
pub mod sweep;

pub use control::Control;
pub use error::{Error, Result};
pub use methods::{Method, METHODS};
pub use model::{Harmonic, Model, Stage, State};
pub use steady::{Start, SteadyState};
