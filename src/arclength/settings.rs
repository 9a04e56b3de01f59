//! Every knob of a continuation, declared once: the exact branches and curves take
//! [`ContinuationSettings::default`], harmonic balance [`ContinuationSettings::harmonic_balance`].

use super::Corrector;
use crate::error::{Error, Result};

/// The knobs of a continuation, in one place. Arc lengths are dimensionless: an exact orbit's
/// state in units of the displacement scale (d' of that times w), a harmonic balance's unknowns
/// in units of its amplitude, parameters in units of the range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationSettings {
    /// The first step.
    pub step: f64,
    /// The smallest step before the continuation gives up (and says where).
    pub step_min: f64,
    /// The largest step.
    pub step_max: f64,
    /// Points at most.
    pub max_points: usize,
    /// The corrector's residual accepted, relative to the problem's own scale (1 + |z| for an
    /// orbit, the balance's residual scale for harmonic balance).
    pub tolerance: f64,
    /// Newton iterations of one corrector at most.
    pub iterations: usize,
    /// Newton steps a corrector takes at least, even where the predicted point meets the
    /// tolerance (harmonic balance takes one: its prediction is only as good as the step).
    pub min_steps: usize,
    /// The longest Newton step of a corrector, in the arc length's units: the period map is only
    /// piecewise smooth, so a longer step can jump across a kink (infinite: no limit).
    pub newton_step: f64,
    /// How near the arc-length hyperplane a corrected point must lie, in the same units.
    pub on_hyperplane: f64,
    /// The last Newton step of an event's point, relative to 1 + its largest unknown, at most:
    /// an event is located to this.
    pub event_step: f64,
    /// A Newton step longer than this times 1 + the largest unknown has diverged.
    pub divergence: f64,
    /// The largest turn of the tangent in one step (radians): more shortens the step.
    pub max_turn: f64,
    /// A corrector that converged within this many iterations lengthens the next step by `grow`.
    pub fast_iterations: usize,
    /// The factor a fast corrector lengthens the next step by.
    pub grow: f64,
    /// A corrector that needed at least this many iterations shortens the next step by `shrink`.
    pub slow_iterations: usize,
    /// The factor a slow corrector shortens the next step by.
    pub shrink: f64,
    /// A failed corrector retries with its step times `retry`.
    pub retry: f64,
    /// Bisection steps locating an event along the step at most.
    pub locate_iterations: usize,
    /// The fraction of the step at which a bisection stops.
    pub locate_width: f64,
    /// Newton iterations at a fixed parameter (a branch's first point, an event's own
    /// condition, the range's edge) at most.
    pub newton_iterations: usize,
    /// Follow the orbit of twice the period from each period doubling.
    pub follow_doubling: bool,
    /// Samples an excitation period of the measured orbit at each point.
    pub samples: usize,
}

impl Default for ContinuationSettings {
    /// The exact flow's branches, events and curves.
    fn default() -> Self {
        ContinuationSettings {
            step: 0.01,
            step_min: 1e-7,
            step_max: 0.05,
            max_points: 20_000,
            tolerance: 1e-11,
            iterations: 10,
            min_steps: 0,
            newton_step: 0.2,
            on_hyperplane: 1e-12,
            event_step: 1e-12,
            divergence: 1e3,
            max_turn: 0.25,
            fast_iterations: 3,
            grow: 1.4,
            slow_iterations: 100,
            shrink: 0.6,
            retry: 0.5,
            locate_iterations: 40,
            locate_width: 1e-10,
            newton_iterations: 30,
            follow_doubling: false,
            samples: 128,
        }
    }
}

/// A knob: where `set` writes it, its type, and the range `set` and `validate` allow.
enum Field<'a> {
    /// A finite number from `lo` to `hi` (above `lo` where `open`), or infinite where
    /// `unlimited` (no limit).
    Number { slot: &'a mut f64, lo: f64, hi: f64, open: bool, unlimited: bool, what: &'static str },
    /// A whole number from `lo` to `hi`.
    Count { slot: &'a mut usize, lo: usize, hi: usize, what: &'static str },
    /// on or off.
    Switch(&'a mut bool),
}

/// Every knob of [`ContinuationSettings`], as `--opt` names them.
pub const SETTING_KEYS: [&str; 22] = [
    "step",
    "step_min",
    "step_max",
    "max_points",
    "tolerance",
    "iterations",
    "min_steps",
    "newton_step",
    "on_hyperplane",
    "event_step",
    "divergence",
    "max_turn",
    "fast_iterations",
    "grow",
    "slow_iterations",
    "shrink",
    "retry",
    "locate_iterations",
    "locate_width",
    "newton_iterations",
    "follow_doubling",
    "samples",
];

/// The most points a continuation may be given (the command line's `--points` too).
pub const MAX_POINTS: usize = 1_000_000;

/// A finite number above `lo`, at most `hi`.
fn above<'a>(slot: &'a mut f64, lo: f64, hi: f64, what: &'static str) -> Field<'a> {
    Field::Number { slot, lo, hi, open: true, unlimited: false, what }
}

/// A finite number from `lo` to `hi`.
fn from<'a>(slot: &'a mut f64, lo: f64, hi: f64, what: &'static str) -> Field<'a> {
    Field::Number { slot, lo, hi, open: false, unlimited: false, what }
}

/// A whole number from `lo` to `hi`.
fn count<'a>(slot: &'a mut usize, lo: usize, hi: usize, what: &'static str) -> Field<'a> {
    Field::Count { slot, lo, hi, what }
}

impl ContinuationSettings {
    /// Harmonic balance's continuation in w: unknowns in units of the response's amplitude,
    /// w in units of the range, so a step of 0.01 along w alone is 1 % of the range.
    pub fn harmonic_balance() -> Self {
        ContinuationSettings {
            step: 0.01,
            step_min: 1e-9,
            step_max: 0.02,
            tolerance: 1e-11,
            iterations: 12,
            min_steps: 1,
            newton_step: f64::INFINITY,
            fast_iterations: 2,
            grow: 1.6,
            slow_iterations: 5,
            shrink: 0.6,
            newton_iterations: 50,
            ..ContinuationSettings::default()
        }
    }

    /// The corrector of a branch's points.
    pub fn corrector(&self) -> Corrector {
        Corrector {
            tolerance: self.tolerance,
            iterations: self.iterations,
            newton_step: self.newton_step,
            on_hyperplane: self.on_hyperplane,
            step_tolerance: f64::INFINITY,
            min_steps: self.min_steps,
            divergence: self.divergence,
        }
    }

    /// The corrector of an event's curve: a branch's, and it stops only once its last step is
    /// below `event_step`.
    pub fn curve(&self) -> Corrector {
        Corrector { step_tolerance: self.event_step, ..self.corrector() }
    }

    /// The corrector of an event on its own condition at a fixed point of the curve (or an
    /// end at the range's edge): a curve's, with at most `newton_iterations`.
    pub fn location(&self) -> Corrector {
        Corrector { iterations: self.newton_iterations, ..self.curve() }
    }

    /// The knob `key`, each declared here once with its range.
    fn field(&mut self, key: &str) -> Option<Field<'_>> {
        let arc = "a dimensionless arc length, 0 < value <= 1";
        let distance = "a dimensionless distance from 1e-15 to 1e-3";
        let fraction = "strictly between 0 and 1";
        let below_one = 1.0 - f64::EPSILON / 2.0;
        Some(match key {
            "step" => above(&mut self.step, 0.0, 1.0, arc),
            "step_min" => above(&mut self.step_min, 0.0, 1.0, arc),
            "step_max" => above(&mut self.step_max, 0.0, 1.0, arc),
            "max_points" => count(&mut self.max_points, 2, MAX_POINTS, "points"),
            "tolerance" => from(&mut self.tolerance, 1e-15, 1e-3, "a relative residual from 1e-15 to 1e-3"),
            "iterations" => count(&mut self.iterations, 1, 100, "Newton iterations"),
            "min_steps" => count(&mut self.min_steps, 0, 100, "Newton steps, at most `iterations`"),
            "newton_step" => Field::Number {
                slot: &mut self.newton_step,
                lo: 0.0,
                hi: 10.0,
                open: true,
                unlimited: true,
                what: "a dimensionless step, 0 < value <= 10 (inf: no limit)",
            },
            "on_hyperplane" => from(&mut self.on_hyperplane, 1e-15, 1e-3, distance),
            "event_step" => from(&mut self.event_step, 1e-15, 1e-3, distance),
            "divergence" => above(&mut self.divergence, 1.0, 1e300, "a finite factor above 1"),
            "max_turn" => above(&mut self.max_turn, 0.0, std::f64::consts::PI, "an angle in radians, 0 < value <= pi"),
            "fast_iterations" => count(&mut self.fast_iterations, 0, 100, "Newton iterations, below `slow_iterations`"),
            "grow" => above(&mut self.grow, 1.0, 1e3, "a factor above 1, at most 1000"),
            "slow_iterations" => count(&mut self.slow_iterations, 1, 101, "Newton iterations, above `fast_iterations`"),
            "shrink" => above(&mut self.shrink, 0.0, below_one, fraction),
            "retry" => above(&mut self.retry, 0.0, below_one, fraction),
            "locate_iterations" => count(&mut self.locate_iterations, 1, 200, "bisection steps"),
            "locate_width" => above(&mut self.locate_width, 0.0, below_one, fraction),
            "newton_iterations" => count(&mut self.newton_iterations, 1, 1000, "Newton iterations"),
            "follow_doubling" => Field::Switch(&mut self.follow_doubling),
            "samples" => count(&mut self.samples, 16, 4096, "samples an excitation period"),
            _ => return None,
        })
    }

    /// Sets one knob from `KEY=VALUE` text (the command line's `--opt`); every knob of
    /// [`SETTING_KEYS`] is reachable, each checked by [`ContinuationSettings::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<()> {
        let key = key.trim();
        let text = value.trim();
        let unknown =
            || Error::Input(format!("unknown setting `{key}` of a continuation; valid: {}", SETTING_KEYS.join(", ")));
        match self.field(key).ok_or_else(unknown)? {
            Field::Number { slot, what, .. } => {
                *slot = text.parse::<f64>().map_err(|_| Error::Input(format!("--opt {key}={value}: {what}")))?
            }
            Field::Count { slot, lo, hi, what } => {
                *slot = text
                    .parse::<usize>()
                    .map_err(|_| Error::Input(format!("--opt {key}={value}: a whole number, {lo} to {hi} {what}")))?
            }
            Field::Switch(slot) => {
                *slot = match text {
                    "on" => true,
                    "off" => false,
                    _ => return Err(Error::Input(format!("--opt {key}={value}: on or off"))),
                }
            }
        }
        self.validate()
    }

    /// Checks every knob against its range and the knobs against each other (step_min <= step
    /// <= step_max, min_steps <= iterations, fast_iterations < slow_iterations): every entry
    /// point calls it before any work. The error names the field, its value and the range.
    pub fn validate(&self) -> Result<()> {
        let mut copy = *self;
        for key in SETTING_KEYS {
            let Some(field) = copy.field(key) else { continue };
            let refuse = |value: &dyn std::fmt::Display, what: &str| {
                Err(Error::Input(format!("continuation settings: {key} = {value}: {what}")))
            };
            match field {
                Field::Number { slot, lo, hi, open, unlimited, what } => {
                    let above = if open { *slot > lo } else { *slot >= lo };
                    let inside = above && *slot <= hi || unlimited && *slot == f64::INFINITY;
                    if !inside {
                        return refuse(slot, what);
                    }
                }
                Field::Count { slot, lo, hi, what } if !(lo..=hi).contains(slot) => {
                    return refuse(slot, &format!("{lo} to {hi} {what}"));
                }
                _ => {}
            }
        }
        let pair = |what: String| Err(Error::Input(format!("continuation settings: {what} must hold")));
        if !(self.step_min <= self.step && self.step <= self.step_max) {
            return pair(format!("step_min {} <= step {} <= step_max {}", self.step_min, self.step, self.step_max));
        }
        if self.min_steps > self.iterations {
            return pair(format!("min_steps {} <= iterations {}", self.min_steps, self.iterations));
        }
        if self.fast_iterations >= self.slow_iterations {
            return pair(format!(
                "fast_iterations {} < slow_iterations {}",
                self.fast_iterations, self.slow_iterations
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_defaults_are_valid_and_every_key_has_a_slot_and_a_range() {
        for s in [ContinuationSettings::default(), ContinuationSettings::harmonic_balance()] {
            s.validate().unwrap();
            let mut copy = s;
            for key in SETTING_KEYS {
                assert!(copy.field(key).is_some(), "{key}");
            }
        }
    }

    #[test]
    fn settings_that_mean_nothing_are_refused_with_their_knob() {
        let base = ContinuationSettings::harmonic_balance();
        let cases = [
            (ContinuationSettings { step: f64::NAN, ..base }, "step"),
            (ContinuationSettings { step_min: 0.0, ..base }, "step_min"),
            (ContinuationSettings { step: 1.0, ..base }, "step"),
            (ContinuationSettings { tolerance: -1.0, ..base }, "tolerance"),
            (ContinuationSettings { max_points: 0, ..base }, "max_points"),
            (ContinuationSettings { iterations: 0, ..base }, "iterations"),
            (ContinuationSettings { slow_iterations: 1, ..base }, "slow_iterations"),
            (ContinuationSettings { grow: 1.0, ..base }, "grow"),
            (ContinuationSettings { shrink: 1.5, ..base }, "shrink"),
            (ContinuationSettings { retry: 0.0, ..base }, "retry"),
            (ContinuationSettings { divergence: f64::INFINITY, ..base }, "divergence"),
            (ContinuationSettings { newton_step: 11.0, ..base }, "newton_step"),
            (ContinuationSettings { min_steps: 13, ..base }, "min_steps"),
        ];
        for (settings, knob) in cases {
            let error = settings.validate().unwrap_err().to_string();
            assert!(error.contains(knob), "{knob}: {error}");
        }
        let mut s = base;
        s.set("newton_step", "inf").unwrap();
        s.set("grow", "1.2").unwrap();
        assert_eq!((s.newton_step, s.grow), (f64::INFINITY, 1.2));
        assert!(s.set("retry", "1").is_err() && s.set("bogus", "1").is_err());
    }
}
