//! One error type for the library: every message says what is wrong and where.

use std::fmt;

/// Errors from parameters, presets, themes, settings and solvers.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter is outside its allowed range or not finite.
    Parameter { field: String, value: f64, allowed: String },
    /// A `KEY=VALUE` or option the user gave could not be understood.
    Input(String),
    /// A file (preset, theme) could not be read or parsed.
    File { path: String, message: String },
    /// A solver could not produce the requested result.
    Solver(String),
    /// The computation was cancelled.
    Cancelled,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter { field, value, allowed } => {
                write!(f, "parameter `{field}` = {value} is out of range: allowed {allowed}")
            }
            Error::Input(message) => write!(f, "{message}"),
            Error::File { path, message } => write!(f, "{path}: {message}"),
            Error::Solver(message) => write!(f, "solver failed: {message}"),
            Error::Cancelled => write!(f, "cancelled"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
