#![deny(missing_docs)]
//! `backlash`: the non-linear torsional vibration of a gear pair with backlash.
//!
//! The library holds the model, the five solution methods behind one interface
//! ([`methods::Method`]), steady states, spectra, frequency sweeps and their analysis. It has
//! no terminal code: the command line and the interactive view in the binary sit on top of it.
//!
//! The modules form layers, each importing only the ones before it (a test checks it; see
//! ARCHITECTURE.md): `error`, `control`, `linalg`, `space`, `spectrum`, `model`; then `flow`,
//! `exact`, `integrator`, `orbit` (the periodic-orbit core for states of any dimension), `fit`,
//! `fourier`, `growth`, `rattle`; then the solution types `solution` and `response`; then
//! `periodic` (Newton shooting on the exact period map, the exact check); then `hbm` and
//! `methods`; then `continuation` (exact branches, their events, the events' curves); then
//! `sweep`, `compare`, `analysis`, `map`; and `preset`; then `train` (gear trains on the
//! exact flow of any dimension).
//!
//! ```
//! use backlash::{methods, solution::Verdict, Control, Model, Start};
//! let model = Model { omega: 0.7, ..Model::default() }.with_half_backlash(0.1);
//! for info in methods::METHODS {
//!     let method = methods::build_with(info.name, &[]).unwrap();
//!     match method.steady(&model, &Start::default(), &Control::new()) {
//!         // Every answer is held against the exact flow before it is called an orbit.
//!         Ok(steady) => assert_eq!(steady.exact_check.unwrap().verdict, Verdict::Orbit, "{}", info.name),
//!         // The paper's perturbation result is a near-resonance expansion: no orbit here.
//!         Err(e) => assert!(info.name == "perturbation" && e.to_string().contains("no exact orbit near")),
//!     }
//! }
//! ```

pub mod analysis;
pub mod arclength;
mod bisect;
pub mod compare;
pub mod continuation;
pub mod control;
pub mod error;
pub mod exact;
pub mod fit;
pub mod flow;
pub mod format;
pub mod fourier;
pub(crate) mod growth;
pub mod hbm;
pub mod integrator;
pub mod linalg;
pub mod map;
pub mod methods;
pub mod model;
pub mod orbit;
pub mod periodic;
pub mod preset;
pub mod rattle;
pub mod response;
pub mod solution;
pub mod space;
pub mod spectrum;
pub mod sweep;
pub mod train;

pub use control::Control;
pub use error::{Error, Result};
pub use methods::{Method, METHODS};
pub use model::{Harmonic, Model, State};
pub use solution::{Start, SteadyState};
