//! One error type for the library: every message says what is wrong and where. Messages are
//! complete on their own (one line); the io and TOML errors they came from stay reachable as
//! sources.

use std::path::PathBuf;

/// Errors from parameters, presets, themes, settings and solvers.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its allowed range or not finite.
    #[error("parameter `{field}` = {value:?} is out of range: allowed {allowed}")]
    Parameter {
        /// The parameter's key or symbol.
        field: String,
        /// The value refused.
        value: f64,
        /// What the parameter admits, in words (`> 0`, `strictly between 1 and 2`).
        allowed: String,
    },
    /// A `KEY=VALUE`, option or argument could not be understood, or means nothing.
    #[error("{0}")]
    Input(String),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file's path.
        path: PathBuf,
        /// The io error.
        #[source]
        source: std::io::Error,
    },
    /// A TOML file (preset, theme) could not be parsed.
    #[error("{origin}: line {line}, column {column}: {message}")]
    Toml {
        /// The file's path, or `built-in preset NAME`.
        origin: String,
        /// The 1-based line of the error.
        line: usize,
        /// The 1-based column of the error.
        column: usize,
        /// The parser's message.
        message: String,
        /// The parser's error (not a cause in the chain: its text repeats the position and
        /// message above, over several lines).
        parser: Box<toml::de::Error>,
    },
    /// A file parsed but one of its values is refused.
    #[error("{origin}: {}{source}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    Invalid {
        /// The file's path, or `built-in preset NAME`.
        origin: String,
        /// The 1-based line of the offending field, where it could be found.
        line: Option<usize>,
        /// Why the value is refused.
        #[source]
        source: Box<Error>,
    },
    /// A value is refused where it is named by a key (`mesh.2`, `gear.idler`,
    /// `clearance.1.direction`, `mass`), so a file's reader can point at its line.
    #[error("{reason}")]
    Field {
        /// The key of what is refused.
        field: String,
        /// Why, a whole sentence that names it.
        reason: String,
    },
    /// A method cannot answer for this model or request (outside its validity, or a feature it
    /// does not take): it says so instead of returning a number.
    #[error("{method}: {reason}")]
    Unsupported {
        /// The method's registry name.
        method: String,
        /// Why it cannot answer.
        reason: String,
    },
    /// The response grows without bound (a parametric instability of a stage, an undamped
    /// resonance): the cause, the multiplier where known, and how far it grew by when.
    #[error("unbounded response ({0})")]
    Unbounded(String),
    /// A solver could not produce the requested result.
    #[error("solver failed: {0}")]
    Solver(String),
    /// A flow's numbers overflowed within one run: the response grows without bound, or the
    /// step is too long for the numbers (a caller that knows the model says which).
    #[error("solver failed: the solution left the finite numbers by t = {t}")]
    NotFinite {
        /// The end of the run that overflowed.
        t: f64,
    },
    /// An iteration did not converge within its budget.
    #[error(
        "solver failed: {solver} did not converge in {iterations} iterations (residual {residual:.2e} of the scale)"
    )]
    NotConverged {
        /// What iterated (`Newton`, `the event's Newton iteration`).
        solver: String,
        /// The iterations taken.
        iterations: usize,
        /// The last residual, relative to the problem's scale.
        residual: f64,
    },
    /// The computation was cancelled.
    #[error("cancelled")]
    Cancelled,
}

impl Error {
    /// A refusal of what `field` names.
    pub fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Field { field: field.into(), reason: reason.into() }
    }

    /// An io error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }

    /// True for [`Error::Cancelled`].
    pub fn is_cancelled(&self) -> bool {
        matches!(self, Error::Cancelled)
    }

    /// A solver error's own words, without the kind's `solver failed: ` prefix (for a message
    /// that joins several).
    pub fn detail(&self) -> String {
        let text = self.to_string();
        match self {
            Error::Solver(_) | Error::NotFinite { .. } | Error::NotConverged { .. } => {
                text.strip_prefix("solver failed: ").map(str::to_string).unwrap_or(text)
            }
            _ => text,
        }
    }

    /// True for a response that grows without bound.
    pub fn is_unbounded(&self) -> bool {
        matches!(self, Error::Unbounded(_))
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// A number for a message: four significant digits, an exponent only when it is very large
/// or small (like C's %.4g).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exponent) {
        let decimals = (3 - exponent).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.3e}");
        // 1.250e14 -> 1.25e14
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_in_messages_read_well() {
        assert_eq!(super::number(1.0), "1");
        assert_eq!(super::number(1.592e14), "1.592e14");
        assert_eq!(super::number(1.25e154), "1.25e154");
        assert_eq!(super::number(0.85), "0.85");
        assert_eq!(super::number(-1e-300), "-1e-300");
        assert_eq!(super::number(12345.678), "12346");
    }
}
