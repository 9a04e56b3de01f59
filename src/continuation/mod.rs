//! Continuation of the exact orbits: periodic orbits of the exact piecewise flow followed in
//! one parameter through folds onto their unstable parts ([`branch()`]), the events along them
//! located on their own conditions (folds, period doublings, grazings of the clearance and
//! the stage boundaries), and those events continued in two parameters as curves
//! ([`boundary()`]): the rattle thresholds. Everything shoots on the exact period map with its
//! exact monodromy (the problem, [`Family`], apart from the algorithms and their step knobs,
//! [`ContinuationSettings`]).

mod boundary;
mod branch;
mod csv;
mod locate;
mod orbit;

pub use boundary::{boundary, thresholds, Boundary, Curve, CurveEnd, CurvePoint, Thresholds};
pub use branch::{branch, Branch};
pub use orbit::BranchRow;

use crate::error::{Error, Result};
use crate::exact::ExactFlow;
use crate::flow::Flow;
use crate::linalg::Mat2;
use crate::model::{Model, State, Zone};
use crate::periodic::Scales;
use serde::{Deserialize, Serialize};

/// What an event along a branch is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// A Floquet multiplier crosses +1: the branch turns (a jump of a sweep).
    Fold,
    /// A multiplier crosses -1: an orbit of twice the period is born.
    PeriodDoubling,
    /// A complex pair leaves the unit circle. The period map of this 2-state system has
    /// det M = exp(-(C/I) n T) (Liouville), so a complex pair has modulus sqrt(det M) < 1
    /// whenever C > 0: it never happens with damping, and is never reported.
    NeimarkSacker,
    /// The orbit touches u = d - e(t) = b+ with zero relative velocity: the regime changes
    /// there (no impact to drive-side impacts, or from permanent drive-side contact to
    /// separation and re-impact).
    GrazingDrive,
    /// The orbit touches u = -b- with zero relative velocity: back-side impacts begin or end.
    GrazingBack,
    /// The orbit touches a further stage's breakpoint (a clutch damper's spring set).
    StageBoundary,
}

impl EventKind {
    /// The word in JSON and CSV: `fold`, `period_doubling`, `neimark_sacker`, ...
    pub fn as_str(self) -> &'static str {
        match self {
            EventKind::Fold => "fold",
            EventKind::PeriodDoubling => "period_doubling",
            EventKind::NeimarkSacker => "neimark_sacker",
            EventKind::GrazingDrive => "grazing_drive",
            EventKind::GrazingBack => "grazing_back",
            EventKind::StageBoundary => "stage_boundary",
        }
    }

    /// The kinds `boundary` continues in two parameters, by their words.
    pub fn parse(word: &str) -> Result<EventKind> {
        let all = [
            EventKind::Fold,
            EventKind::PeriodDoubling,
            EventKind::GrazingDrive,
            EventKind::GrazingBack,
            EventKind::StageBoundary,
        ];
        all.into_iter().find(|k| k.as_str() == word.trim()).ok_or_else(|| {
            let words: Vec<&str> = all.iter().map(|k| k.as_str()).collect();
            Error::Input(format!("unknown event `{word}`; valid: {}", words.join(", ")))
        })
    }

    /// True for the grazings of a breakpoint of fs.
    pub fn is_grazing(self) -> bool {
        matches!(self, EventKind::GrazingDrive | EventKind::GrazingBack | EventKind::StageBoundary)
    }
}

/// An event located along a branch: where, and the orbit there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// What happens at the event.
    pub kind: EventKind,
    /// The parameter's value, located on the event's own condition.
    pub parameter: f64,
    /// The orbit at the event: its state at t = 0 and measures.
    pub orbit: BranchRow,
    /// The breakpoint of fs a grazing touches, and when (0 <= t < n T).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub knot: Option<f64>,
    /// When a grazing orbit touches its breakpoint, 0 <= t < n T (grazings only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
}

/// The step knobs of a continuation, in one place. Arc lengths are dimensionless: states in
/// units of the displacement scale (d' of that times w), parameters in units of the range.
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
    /// Newton's residual, relative to 1 + |z|.
    pub tolerance: f64,
    /// Newton iterations of one corrector at most.
    pub iterations: usize,
    /// The largest turn of the tangent in one step (radians): more halves the step.
    pub max_turn: f64,
    /// Follow the orbit of twice the period from each period doubling.
    pub follow_doubling: bool,
    /// Samples an excitation period of the measured orbit at each point.
    pub samples: usize,
    /// The longest Newton step of a corrector, in the dimensionless units of the arc length:
    /// the period map is only piecewise smooth, so a longer step can jump across a kink.
    pub newton_step: f64,
    /// How near the arc-length hyperplane a corrected point must lie, in the same units.
    pub on_hyperplane: f64,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        ContinuationSettings {
            step: 0.01,
            step_min: 1e-7,
            step_max: 0.05,
            max_points: 20_000,
            tolerance: 1e-11,
            iterations: 10,
            max_turn: 0.25,
            follow_doubling: false,
            samples: 128,
            newton_step: 0.2,
            on_hyperplane: 1e-12,
        }
    }
}

impl ContinuationSettings {
    /// Sets one knob from `KEY=VALUE` text (the command line's `--opt`), every knob reachable:
    /// `step`, `step_min`, `step_max` (dimensionless arc lengths, 0 < step_min <= step <=
    /// step_max <= 1), `follow_doubling` (on, off), `samples` (16 to 4096 an excitation
    /// period), `max_points` (2 to 1e6), `tolerance` (1e-15 to 1e-3), `iterations` (1 to 100),
    /// `max_turn` (0 < radians <= pi), `newton_step` (0 < value <= 10) and `on_hyperplane`
    /// (1e-15 to 1e-3). Each is checked by [`ContinuationSettings::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<()> {
        let number = |allowed: &str| -> Result<f64> {
            value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0 && *v <= 1.0)
                .ok_or_else(|| Error::Input(format!("--opt {key}={value}: a dimensionless arc length, {allowed}")))
        };
        match key.trim() {
            "step" => self.step = number("0 < step <= 1")?,
            "step_min" => self.step_min = number("0 < step_min <= 1")?,
            "step_max" => self.step_max = number("0 < step_max <= 1")?,
            "follow_doubling" => {
                self.follow_doubling = match value.trim() {
                    "on" => true,
                    "off" => false,
                    other => return Err(Error::Input(format!("--opt follow_doubling={other}: on or off"))),
                }
            }
            "samples" => {
                self.samples =
                    value.trim().parse::<usize>().ok().filter(|n| (16..=4096).contains(n)).ok_or_else(|| {
                        Error::Input(format!("--opt samples={value}: 16 to 4096 samples an excitation period"))
                    })?
            }
            "max_points" | "iterations" => {
                let n = value.trim().parse::<usize>().map_err(|_| {
                    Error::Input(format!("--opt {key}={value}: a whole number (see `validate` for its range)"))
                })?;
                if key.trim() == "max_points" {
                    self.max_points = n;
                } else {
                    self.iterations = n;
                }
            }
            "tolerance" | "max_turn" | "newton_step" | "on_hyperplane" => {
                let x = value.trim().parse::<f64>().map_err(|_| {
                    Error::Input(format!("--opt {key}={value}: a number (see `validate` for its range)"))
                })?;
                match key.trim() {
                    "tolerance" => self.tolerance = x,
                    "max_turn" => self.max_turn = x,
                    "newton_step" => self.newton_step = x,
                    _ => self.on_hyperplane = x,
                }
            }
            other => {
                return Err(Error::Input(format!(
                    "unknown setting `{other}` of a continuation; valid: {}",
                    SETTING_KEYS.join(", ")
                )))
            }
        }
        self.validate()
    }

    /// Checks every knob against the range `set` allows (and those `set` does not reach
    /// against what they mean): every entry point calls it before any work. The error names
    /// the field, its value and the range.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, value: &dyn std::fmt::Display, allowed: &str| {
            Err(Error::Input(format!("continuation settings: {field} = {value}: {allowed}")))
        };
        for (field, value) in [("step", self.step), ("step_min", self.step_min), ("step_max", self.step_max)] {
            if !(value.is_finite() && value > 0.0 && value <= 1.0) {
                return bad(field, &value, "a dimensionless arc length, 0 < value <= 1");
            }
        }
        if !(self.step_min <= self.step && self.step <= self.step_max) {
            return Err(Error::Input(format!(
                "continuation settings: step_min {} <= step {} <= step_max {} must hold",
                self.step_min, self.step, self.step_max
            )));
        }
        if !(2..=MAX_POINTS).contains(&self.max_points) {
            return bad("max_points", &self.max_points, &format!("2 to {MAX_POINTS} points"));
        }
        if !(self.tolerance.is_finite() && (1e-15..=1e-3).contains(&self.tolerance)) {
            return bad("tolerance", &self.tolerance, "a relative residual from 1e-15 to 1e-3");
        }
        if !(1..=100).contains(&self.iterations) {
            return bad("iterations", &self.iterations, "1 to 100 Newton iterations");
        }
        if !(self.max_turn.is_finite() && self.max_turn > 0.0 && self.max_turn <= std::f64::consts::PI) {
            return bad("max_turn", &self.max_turn, "an angle in radians, 0 < value <= pi");
        }
        if !(16..=4096).contains(&self.samples) {
            return bad("samples", &self.samples, "16 to 4096 samples an excitation period");
        }
        if !(self.newton_step.is_finite() && self.newton_step > 0.0 && self.newton_step <= 10.0) {
            return bad("newton_step", &self.newton_step, "a dimensionless step, 0 < value <= 10");
        }
        if !(1e-15..=1e-3).contains(&self.on_hyperplane) {
            return bad("on_hyperplane", &self.on_hyperplane, "a dimensionless distance from 1e-15 to 1e-3");
        }
        Ok(())
    }
}

/// Every knob of [`ContinuationSettings`], as `--opt` names them.
pub const SETTING_KEYS: [&str; 11] = [
    "step",
    "step_min",
    "step_max",
    "follow_doubling",
    "samples",
    "max_points",
    "tolerance",
    "iterations",
    "max_turn",
    "newton_step",
    "on_hyperplane",
];

/// The most points a continuation may be given (the command line's `--points` too).
pub const MAX_POINTS: usize = 1_000_000;

/// A parameter a continuation moves: any `--set` key whose values form a continuum.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The key as given (`omega`, `Fm`, `damping`, ...).
    pub key: String,
    /// The value the continuation starts from.
    pub from: f64,
    /// The value the continuation ends at.
    pub to: f64,
}

impl Parameter {
    /// `KEY=FROM:TO`, checked against the model: the key exists, is continuous, and both ends
    /// are values it takes.
    pub fn parse(text: &str, model: &Model) -> Result<Parameter> {
        let bad = || Error::Input(format!("`{text}`: expected KEY=FROM:TO, as omega=0.6:1.1"));
        let (key, range) = text.split_once('=').ok_or_else(bad)?;
        let (from, to) = range.split_once(':').ok_or_else(bad)?;
        let number = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
        Parameter::new(key.trim(), number(from)?, number(to)?, model)
    }

    /// The range `from..to` of `key`, checked as [`Parameter::parse`] checks it.
    /// Fails for a key that is unknown or a whole number (`mesh_order`, `z`), or an empty or
    /// non-finite range, or ends the parameter cannot take.
    pub fn new(key: &str, from: f64, to: f64, model: &Model) -> Result<Parameter> {
        if key == "mesh_order" || key == "z" {
            return Err(Error::Input(format!("`{key}` is a whole number of mesh cycles: it cannot be continued")));
        }
        model.get(key)?;
        if !(from.is_finite() && to.is_finite()) || from == to {
            return Err(Error::Input(format!("{key}={from}:{to}: an empty range; give two different finite ends")));
        }
        let p = Parameter { key: key.to_string(), from, to };
        p.model(model, from)?;
        p.model(model, to)?;
        Ok(p)
    }

    /// The model at parameter value `value`.
    pub fn model(&self, base: &Model, value: f64) -> Result<Model> {
        let mut m = base.clone();
        m.set(&self.key, value)?;
        Ok(m)
    }

    /// The range's width: the unit of the parameter in arc lengths.
    pub fn span(&self) -> f64 {
        (self.to - self.from).abs()
    }

    /// True if `value` lies in the range, ends included, whichever way it runs.
    pub fn contains(&self, value: f64) -> bool {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        value >= lo && value <= hi
    }
}

/// The problem: the exact period map of the models a parameter (or two) sweeps out, and a
/// multiple n of the excitation period: P^n(z; p).
pub struct Family<'a> {
    /// The model the parameters are set on.
    pub base: &'a Model,
    /// The keys of the parameters moved, one per value passed to [`Family::model`].
    pub keys: Vec<String>,
    /// n, the multiple of the excitation period the map runs over.
    pub multiple: u32,
    /// The scales states are measured in, fixed by the base model.
    pub scales: Scales,
}

impl<'a> Family<'a> {
    /// The family of `base` over `keys`, for P^n with n = `multiple`.
    pub fn new(base: &'a Model, keys: &[&str], multiple: u32) -> Family<'a> {
        Family { base, keys: keys.iter().map(|k| k.to_string()).collect(), multiple, scales: Scales::of(base) }
    }

    /// The model at parameter values `values` (one per key).
    pub fn model(&self, values: &[f64]) -> Result<Model> {
        let mut m = self.base.clone();
        for (key, v) in self.keys.iter().zip(values) {
            m.set(key, *v)?;
        }
        Ok(m)
    }

    /// The model and its exact flow.
    pub fn flow(&self, values: &[f64]) -> Result<(Model, ExactFlow)> {
        let m = self.model(values)?;
        let flow = ExactFlow::new(&m)?;
        Ok((m, flow))
    }

    /// The span of n excitation periods of `model`.
    pub fn span(&self, model: &Model) -> f64 {
        model.period() * self.multiple as f64
    }

    /// P^n(z) and its monodromy at parameter values `values`.
    pub fn map(&self, z: State, values: &[f64]) -> Result<(State, Mat2)> {
        let (m, flow) = self.flow(values)?;
        flow.transition(0.0, z, self.span(&m))
    }

    /// P^n(z) alone.
    pub fn image(&self, z: State, values: &[f64]) -> Result<State> {
        let (m, flow) = self.flow(values)?;
        Ok(flow.run(0.0, z, self.span(&m), &[], false)?.end)
    }

    /// A finite-difference step for parameter `i` at `values`, relative to `unit`, taken
    /// toward whichever side the model allows.
    pub fn parameter_step(&self, values: &[f64], i: usize, unit: f64) -> Result<f64> {
        let h = 1e-7 * unit.max(values[i].abs() * 1e-3);
        for step in [h, -h] {
            let mut v = values.to_vec();
            v[i] += step;
            if self.model(&v).is_ok() {
                return Ok(step);
            }
        }
        Err(Error::Input(format!("`{}` = {}: no neighbouring value is allowed", self.keys[i], values[i])))
    }

    /// dP^n/dp_i at (z, values) by a one-sided difference of step `step`, given P^n(z).
    pub fn parameter_derivative(&self, z: State, values: &[f64], i: usize, image: State, step: f64) -> Result<State> {
        let mut v = values.to_vec();
        v[i] += step;
        let moved = self.image(z, &v)?;
        Ok([(moved[0] - image[0]) / step, (moved[1] - image[1]) / step])
    }
}

/// The breakpoints of fs a grazing can touch, with the kind of event each means.
pub fn knots(model: &Model) -> Vec<(f64, EventKind)> {
    let fs = model.restoring_function();
    let clearance = model.drive_clearance + model.back_clearance > 0.0;
    fs.knots
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let (below, above) = (fs.zones[i], fs.zones[i + 1]);
            let kind = match (below, above) {
                (Zone::Clearance, Zone::Drive) if clearance => EventKind::GrazingDrive,
                (Zone::Back, Zone::Clearance) if clearance => EventKind::GrazingBack,
                _ => EventKind::StageBoundary,
            };
            (k, kind)
        })
        .collect()
}
