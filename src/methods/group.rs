//! Settings declared once: [`settings_group!`](crate::settings_group) turns one list of
//! fields (key, type, default, range, description) into the typed struct, its specs (what
//! `--opt`, the view's settings panel and `backlash methods` read), reading it from the string
//! settings and writing it back. A setting is never declared anywhere else.

use super::settings::{Choice, Settings, Spec, Value};
use super::{build, default_settings, Method};
use crate::error::Result;

/// A typed value one setting holds, as the string settings carry it.
pub trait SettingValue: Sized {
    /// The value as the settings carry it.
    fn value(&self) -> Value;
    /// The value of setting `key` (checked against its range when it was set).
    fn read(settings: &Settings, key: &str) -> Result<Self>;
}

impl SettingValue for f64 {
    fn value(&self) -> Value {
        Value::Float(*self)
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        settings.float(key)
    }
}

impl SettingValue for usize {
    fn value(&self) -> Value {
        Value::Int(*self as i64)
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        settings.count(key)
    }
}

impl SettingValue for u32 {
    fn value(&self) -> Value {
        Value::Int(i64::from(*self))
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        // The spec's range keeps it within u32.
        Ok(settings.count(key)? as u32)
    }
}

impl SettingValue for Vec<u32> {
    fn value(&self) -> Value {
        Value::IntList(self.iter().map(|&k| i64::from(k)).collect())
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        Ok(settings.int_list(key)?.iter().map(|&k| k as u32).collect())
    }
}

impl<T: Choice> SettingValue for T {
    fn value(&self) -> Value {
        Value::Choice(self.word().to_string())
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        settings.choice(key)
    }
}

crate::choice! {
    /// A setting that is on or off.
    pub enum Toggle {
        /// On.
        On => "on",
        /// Off.
        Off => "off",
    }
}

impl SettingValue for bool {
    fn value(&self) -> Value {
        (if *self { Toggle::On } else { Toggle::Off }).value()
    }
    fn read(settings: &Settings, key: &str) -> Result<Self> {
        Ok(settings.choice::<Toggle>(key)? == Toggle::On)
    }
}

/// A struct of settings declared by [`settings_group!`](crate::settings_group).
pub trait Group: Sized + Default {
    /// The specs of its settings, in their declared order (an included group's after).
    fn group_specs() -> Vec<Spec>;
    /// Its settings' values by key, in the same order.
    fn group_values(&self) -> Vec<(&'static str, Value)>;
    /// The struct the string settings describe (the knobs `--opt` does not reach at their
    /// defaults).
    fn read_group(settings: &Settings) -> Result<Self>;
}

/// A method's typed configuration: its settings group, named for the registry.
pub trait Config: Group {
    /// The method's name in the registry.
    const METHOD: &'static str;

    /// The fields as settings, by key.
    fn values(&self) -> Vec<(&'static str, Value)> {
        self.group_values()
    }

    /// The configuration the string settings describe.
    fn from_settings(settings: &Settings) -> Result<Self> {
        Self::read_group(settings)
    }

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
        Self::default()
    }
}

/// Declares a struct of settings with [`Group`] and `Default`. Each setting is written once:
///
/// ```text
/// settings_group! {
///     /// What the group is.
///     pub struct Name {
///         settings {
///             /// What the field is.
///             key: Type = default, Kind::Int { min: 1, max: 9 }, "its description for --opt";
///         }
///         include { /// doc
///             inner: OtherGroup; }        // optional: another group's settings after these
///         internal { /// doc
///             knob: Type = default; }     // optional: knobs --opt does not reach
///     }
/// }
/// ```
#[macro_export]
macro_rules! settings_group {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            settings {
                $( $(#[doc = $doc:literal])* $field:ident : $ty:ty = $default:expr, $kind:expr, $description:expr; )*
            }
            $( include { $(#[doc = $idoc:literal])* $inner_field:ident : $inner:ty; } )?
            $( internal { $( $(#[doc = $hdoc:literal])* $hidden:ident : $hty:ty = $hdefault:expr; )* } )?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: $ty, )*
            $( $(#[doc = $idoc])* pub $inner_field: $inner, )?
            $( $( $(#[doc = $hdoc])* pub $hidden: $hty, )* )?
        }

        impl Default for $name {
            fn default() -> Self {
                $name {
                    $( $field: $default, )*
                    $( $inner_field: <$inner as Default>::default(), )?
                    $( $( $hidden: $hdefault, )* )?
                }
            }
        }

        impl $crate::methods::group::Group for $name {
            fn group_specs() -> Vec<$crate::methods::Spec> {
                #[allow(unused_variables)]
                let defaults = <$name as Default>::default();
                #[allow(unused_mut)]
                let mut specs = vec![$(
                    $crate::methods::Spec {
                        key: stringify!($field),
                        description: $description,
                        kind: $kind,
                        default: $crate::methods::group::SettingValue::value(&defaults.$field),
                    },
                )*];
                $( specs.extend(<$inner as $crate::methods::group::Group>::group_specs()); )?
                specs
            }

            fn group_values(&self) -> Vec<(&'static str, $crate::methods::Value)> {
                #[allow(unused_mut)]
                let mut values = vec![$( (stringify!($field), $crate::methods::group::SettingValue::value(&self.$field)), )*];
                $( values.extend($crate::methods::group::Group::group_values(&self.$inner_field)); )?
                values
            }

            #[allow(clippy::needless_update)]
            fn read_group(settings: &$crate::methods::Settings) -> $crate::Result<Self> {
                Ok($name {
                    $( $field: $crate::methods::group::SettingValue::read(settings, stringify!($field))?, )*
                    $( $inner_field: <$inner as $crate::methods::group::Group>::read_group(settings)?, )?
                    ..<$name as Default>::default()
                })
            }
        }
    };
}
