//! Continuation of the exact orbits: periodic orbits of the exact piecewise flow followed in
//! one parameter through folds onto their unstable parts ([`branch()`]), the events along them
//! located on their own conditions (folds, period doublings, grazings of the clearance and
//! the stage boundaries), and those events continued in two parameters as curves
//! ([`boundary()`]): the rattle thresholds. Everything shoots on the exact period map with its
//! exact monodromy (the problem, [`Family`], apart from the algorithms and their step knobs,
//! [`ContinuationSettings`], with the one predictor-corrector of [`crate::arclength`]).

mod boundary;
mod branch;
mod csv;
mod locate;
mod orbit;

pub use crate::arclength::{ContinuationSettings, MAX_POINTS, SETTING_KEYS};
pub use boundary::{boundary, thresholds, Boundary, CurveEnd, CurvePoint, EventCurve, Thresholds};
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

/// A parameter a continuation moves: any `--set` key whose values form a continuum.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRange {
    /// The key as given (`omega`, `Fm`, `damping`, ...).
    pub key: String,
    /// The value the continuation starts from.
    pub from: f64,
    /// The value the continuation ends at.
    pub to: f64,
}

impl ParameterRange {
    /// `KEY=FROM:TO`, checked against the model: the key exists, is continuous, and both ends
    /// are values it takes.
    pub fn parse(text: &str, model: &Model) -> Result<ParameterRange> {
        let bad = || Error::Input(format!("`{text}`: expected KEY=FROM:TO, as omega=0.6:1.1"));
        let (key, range) = text.split_once('=').ok_or_else(bad)?;
        let (from, to) = range.split_once(':').ok_or_else(bad)?;
        let number = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
        ParameterRange::new(key.trim(), number(from)?, number(to)?, model)
    }

    /// The range `from..to` of `key`, checked as [`ParameterRange::parse`] checks it.
    /// Fails for a key that is unknown or a whole number (`mesh_order`, `z`), or an empty or
    /// non-finite range, or ends the parameter cannot take.
    pub fn new(key: &str, from: f64, to: f64, model: &Model) -> Result<ParameterRange> {
        if key == "mesh_order" || key == "z" {
            return Err(Error::Input(format!("`{key}` is a whole number of mesh cycles: it cannot be continued")));
        }
        model.get(key)?;
        if !(from.is_finite() && to.is_finite()) || from == to {
            return Err(Error::Input(format!("{key}={from}:{to}: an empty range; give two different finite ends")));
        }
        let p = ParameterRange { key: key.to_string(), from, to };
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
