//! The integration tests, one binary: cargo runs test binaries one after another, so one binary
//! lets every test share the machine's cores (and links once). Each module is one file beside
//! this one, as `cargo test` would have found it.

mod common;

mod approximate;
mod beyond;
mod chaos;
mod cli;
mod cli_paths;
mod continuation;
mod edges;
mod exact_check;
mod exact_physics;
mod extremes;
mod figures;
mod formats;
mod gear_pairs;
mod generalised;
mod golden;
mod hbm;
mod layers;
mod library_inputs;
mod maps;
mod orbit_core;
mod outputs;
mod piecewise;
mod progress;
mod properties;
mod reference;
mod render;
mod ritz;
mod scale;
mod search_any_dimension;
mod settings_props;
mod sweep;
mod toolchain;
mod toy_method;
mod train_balance;
mod train_boundary;
mod train_branch;
mod train_integration;
mod train_map;
mod train_section;
mod trains;
mod trains_cli;
mod unbounded;
