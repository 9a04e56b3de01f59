//! A method's own settings: declared once as specs, set from `--opt KEY=VALUE` or the view,
//! and turned into each method's typed configuration once, when the method is built.

use crate::error::{Error, Result};
use std::str::FromStr;

/// A setting that takes one of a fixed set of words: an enum whose `FromStr` error lists
/// the valid words. The methods declare theirs with the crate's own `choice!` macro.
pub trait Choice: FromStr<Err = Error> + Copy + 'static {
    /// The valid words, in the order the view cycles them.
    const WORDS: &'static [&'static str];
    /// The word of this value.
    fn word(self) -> &'static str;
}

/// Declares an enum of words with [`Choice`], `FromStr` and `Display`:
/// `choice! { pub enum Force { Exact => "exact", Poly1 => "poly1" } }`. Exported for the
/// crate's own method files (macros cross modules that way), not part of the interface.
#[doc(hidden)]
#[macro_export]
macro_rules! choice {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($(#[$vmeta:meta])* $variant:ident => $word:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        $vis enum $name { $($(#[$vmeta])* $variant),+ }

        impl $crate::methods::settings::Choice for $name {
            const WORDS: &'static [&'static str] = &[$($word),+];
            fn word(self) -> &'static str {
                match self { $($name::$variant => $word),+ }
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::Error;
            fn from_str(s: &str) -> $crate::Result<Self> {
                match s {
                    $($word => Ok($name::$variant),)+
                    other => Err($crate::Error::Input(format!(
                        "`{other}` is not one of {}",
                        <Self as $crate::methods::settings::Choice>::WORDS.join(", ")
                    ))),
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::methods::settings::Choice::word(*self))
            }
        }
    };
}

/// What values a setting takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A real number in [min, max]; `log` for sliders that move by factors.
    Float {
        /// The smallest value.
        min: f64,
        /// The largest value.
        max: f64,
        /// The slider moves by factors.
        log: bool,
    },
    /// An integer in [min, max].
    Int {
        /// The smallest value.
        min: i64,
        /// The largest value.
        max: i64,
    },
    /// One of the listed words.
    Choice(&'static [&'static str]),
    /// A comma-separated list of integers each in [min, max], e.g. `1,3,5` or `0-9`.
    IntList {
        /// The smallest value of an entry.
        min: i64,
        /// The largest value of an entry.
        max: i64,
    },
}

impl Kind {
    /// The words of a [`Choice`] enum.
    pub fn choice<T: Choice>() -> Kind {
        Kind::Choice(T::WORDS)
    }
}

/// A setting's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A real number.
    Float(f64),
    /// An integer.
    Int(i64),
    /// One of a choice's words.
    Choice(String),
    /// A list of integers.
    IntList(Vec<i64>),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Int(x) => write!(f, "{x}"),
            Value::Choice(s) => write!(f, "{s}"),
            Value::IntList(v) => {
                let parts: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                write!(f, "{}", parts.join(","))
            }
        }
    }
}

/// One declared setting.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The `--opt` key.
    pub key: &'static str,
    /// What the setting controls, for help and the view.
    pub description: &'static str,
    /// What values it takes.
    pub kind: Kind,
    /// Its value unless set.
    pub default: Value,
}

/// The settings of one method: its specs and current values.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The registry name of the method the settings belong to.
    pub method: &'static str,
    /// The declared settings, in order.
    pub specs: Vec<Spec>,
    /// The current value of each spec, in the same order.
    pub values: Vec<Value>,
}

impl Settings {
    /// The settings of `method` at the specs' defaults.
    pub fn new(method: &'static str, specs: Vec<Spec>) -> Self {
        let values = specs.iter().map(|s| s.default.clone()).collect();
        Settings { method, specs, values }
    }

    fn index(&self, key: &str) -> Result<usize> {
        self.specs.iter().position(|s| s.key == key).ok_or_else(|| {
            let keys: Vec<&str> = self.specs.iter().map(|s| s.key).collect();
            Error::Input(if keys.is_empty() {
                format!("method `{}` has no settings (got `{key}`)", self.method)
            } else {
                format!("unknown setting `{key}` for method `{}`; valid: {}", self.method, keys.join(", "))
            })
        })
    }

    /// Parses and checks `text` for `key`; the error lists what is allowed.
    pub fn set(&mut self, key: &str, text: &str) -> Result<()> {
        let i = self.index(key)?;
        let value = parse(&self.specs[i], text.trim())
            .map_err(|why| Error::Input(format!("setting `{key}` of `{}`: {why}", self.method)))?;
        self.values[i] = value;
        Ok(())
    }

    /// Sets an already typed value, with the same range checks.
    pub fn set_value(&mut self, key: &str, value: Value) -> Result<()> {
        let text = value.to_string();
        self.set(key, &text)
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Result<&Value> {
        Ok(&self.values[self.index(key)?])
    }

    fn mismatch(&self, key: &str, wanted: &str, got: &Value) -> Error {
        Error::Input(format!("setting `{key}` of `{}` is {got:?}, not {wanted}", self.method))
    }

    /// A number (an integer setting reads as its value).
    pub fn float(&self, key: &str) -> Result<f64> {
        match self.get(key)? {
            Value::Float(x) => Ok(*x),
            Value::Int(x) => Ok(*x as f64),
            other => Err(self.mismatch(key, "a number", other)),
        }
    }

    /// An integer; fails for any other kind of value or an unknown key.
    pub fn int(&self, key: &str) -> Result<i64> {
        match self.get(key)? {
            Value::Int(x) => Ok(*x),
            other => Err(self.mismatch(key, "an integer", other)),
        }
    }

    /// A non-negative integer as a count.
    pub fn count(&self, key: &str) -> Result<usize> {
        let x = self.int(key)?;
        usize::try_from(x).map_err(|_| Error::Input(format!("setting `{key}` of `{}` = {x} is negative", self.method)))
    }

    /// A choice as its typed enum; the error lists the valid words.
    pub fn choice<T: Choice>(&self, key: &str) -> Result<T> {
        match self.get(key)? {
            Value::Choice(word) => {
                word.parse().map_err(|e: Error| Error::Input(format!("setting `{key}` of `{}`: {e}", self.method)))
            }
            other => Err(self.mismatch(key, "a choice", other)),
        }
    }

    /// A list of integers; fails for any other kind of value or an unknown key.
    pub fn int_list(&self, key: &str) -> Result<&[i64]> {
        match self.get(key)? {
            Value::IntList(v) => Ok(v),
            other => Err(self.mismatch(key, "a list of integers", other)),
        }
    }

    /// One line per setting: key, allowed values, default, description (for --help).
    pub fn describe(&self) -> Vec<String> {
        self.specs
            .iter()
            .map(|s| format!("{}={} ({}; {})", s.key, s.default, allowed(&s.kind), s.description))
            .collect()
    }
}

/// What a kind allows, in words.
pub fn allowed(kind: &Kind) -> String {
    match kind {
        Kind::Float { min, max, .. } => format!("a number from {min:?} to {max:?}"),
        Kind::Int { min, max } => format!("an integer from {min} to {max}"),
        Kind::Choice(words) => format!("one of {}", words.join(", ")),
        Kind::IntList { min, max } => {
            format!("a list like 1,3,5 or 0-9 of integers from {min} to {max}")
        }
    }
}

fn parse(spec: &Spec, text: &str) -> std::result::Result<Value, String> {
    let range = || allowed(&spec.kind);
    match &spec.kind {
        Kind::Float { min, max, .. } => {
            let x: f64 = text.parse().map_err(|_| format!("`{text}` is not a number; allowed {}", range()))?;
            if x.is_finite() && x >= *min && x <= *max {
                Ok(Value::Float(x))
            } else {
                Err(format!("{x} is out of range; allowed {}", range()))
            }
        }
        Kind::Int { min, max } => {
            let x: i64 = text.parse().map_err(|_| format!("`{text}` is not an integer; allowed {}", range()))?;
            if x >= *min && x <= *max {
                Ok(Value::Int(x))
            } else {
                Err(format!("{x} is out of range; allowed {}", range()))
            }
        }
        Kind::Choice(words) => words
            .iter()
            .find(|w| w.eq_ignore_ascii_case(text))
            .map(|w| Value::Choice(w.to_string()))
            .ok_or_else(|| format!("`{text}` is not allowed; {}", range())),
        Kind::IntList { min, max } => {
            let mut out = Vec::new();
            for part in text.split(',').map(str::trim) {
                if part.is_empty() {
                    return Err(format!("`{text}` has an empty element; allowed {}", range()));
                }
                let bad = || format!("`{part}` is not an integer or a range a-b; allowed {}", range());
                let (lo, hi) = match part.split_once('-') {
                    Some((a, b)) => {
                        (a.trim().parse::<i64>().map_err(|_| bad())?, b.trim().parse::<i64>().map_err(|_| bad())?)
                    }
                    None => {
                        let x = part.parse::<i64>().map_err(|_| bad())?;
                        (x, x)
                    }
                };
                if lo < *min || hi > *max || lo > hi {
                    return Err(format!("`{part}` is out of range; allowed {}", range()));
                }
                out.extend(lo..=hi);
            }
            out.sort_unstable();
            if let Some(w) = out.windows(2).find(|w| w[0] == w[1]) {
                return Err(format!("`{text}` gives {} more than once; each element once, allowed {}", w[0], range()));
            }
            if out.is_empty() {
                return Err(format!("the list is empty; allowed {}", range()));
            }
            Ok(Value::IntList(out))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Settings {
        Settings::new(
            "demo",
            vec![
                Spec {
                    key: "rtol",
                    description: "",
                    kind: Kind::Float { min: 1e-14, max: 1e-2, log: true },
                    default: Value::Float(1e-10),
                },
                Spec {
                    key: "force",
                    description: "",
                    kind: Kind::Choice(&["exact", "poly3"]),
                    default: Value::Choice("exact".into()),
                },
                Spec {
                    key: "harmonics",
                    description: "",
                    kind: Kind::IntList { min: 0, max: 40 },
                    default: Value::IntList(vec![1]),
                },
            ],
        )
    }

    #[test]
    fn parses_and_rejects_with_the_allowed_values() {
        let mut s = sample();
        s.set("rtol", "1e-9").unwrap();
        assert_eq!(s.float("rtol").unwrap(), 1e-9);
        s.set("harmonics", "0-3,5").unwrap();
        assert_eq!(s.int_list("harmonics").unwrap(), &[0, 1, 2, 3, 5]);
        assert!(s.set("harmonics", "1,,3").unwrap_err().to_string().contains("empty element"));
        assert!(s.int("force").is_err(), "a mismatch is an error, not a panic");
        let e = s.set("force", "poly7").unwrap_err().to_string();
        assert!(e.contains("exact, poly3"), "{e}");
        let e = s.set("nope", "1").unwrap_err().to_string();
        assert!(e.contains("valid: rtol, force, harmonics"), "{e}");
        assert!(s.set("rtol", "1").is_err());
        assert!(s.set("harmonics", "41").is_err());
    }
}
