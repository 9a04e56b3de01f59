//! Every method side by side at one frequency, each against the exact method (the paper's
//! comparison of its four methods, plus harmonic balance).

use crate::control::Control;
use crate::error::Result;
use crate::fourier::Series;
use crate::methods::{self, Method};
use crate::model::Model;
use crate::solution::{Start, SteadyState};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// A method's result minus the exact method's.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Difference {
    pub amplitude: f64,
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    pub h1: f64,
    pub h2: f64,
    pub h3: f64,
}

impl Difference {
    pub fn between(a: &SteadyState, exact: &SteadyState) -> Self {
        let h = |s: &SteadyState, k: usize| s.harmonics.get(k).map_or(0.0, |l| l.amplitude);
        Difference {
            amplitude: a.amplitude - exact.amplitude,
            max: a.max - exact.max,
            min: a.min - exact.min,
            mean: a.mean - exact.mean,
            h1: h(a, 0) - h(exact, 0),
            h2: h(a, 1) - h(exact, 1),
            h3: h(a, 2) - h(exact, 2),
        }
    }
}

/// One method's entry in a comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub method: String,
    pub title: String,
    /// The steady state, or the error that stopped the method (or its build).
    #[serde(serialize_with = "serialize_result")]
    pub steady: std::result::Result<SteadyState, String>,
    pub difference: Option<Difference>,
    pub seconds: f64,
}

fn serialize_result<S: serde::Serializer>(
    r: &std::result::Result<SteadyState, String>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match r {
        Ok(state) => state.serialize(s),
        Err(e) => {
            use serde::ser::SerializeMap;
            let mut map = s.serialize_map(Some(1))?;
            map.serialize_entry("error", e)?;
            map.end()
        }
    }
}

/// A method to compare: built, or the error its build stopped with (reported as its row).
pub type Candidate = (&'static str, Result<Box<dyn Method>>);

fn title(name: &str) -> String {
    methods::info(name).map(|i| i.title).unwrap_or("").to_string()
}

fn run_one(
    name: &'static str,
    method: &Result<Box<dyn Method>>,
    model: &Model,
    start: &Start,
    control: &Control,
) -> Comparison {
    let clock = Instant::now();
    let steady = match method {
        Ok(m) => m.steady(model, start, control).map_err(|e| e.to_string()),
        Err(e) => Err(format!("cannot build: {e}")),
    };
    Comparison {
        method: name.to_string(),
        title: title(name),
        steady,
        difference: None,
        seconds: clock.elapsed().as_secs_f64(),
    }
}

/// Runs each method at `model.omega` from `start`: the exact method first, then the others in
/// parallel, hinted with the exact orbit so that all report the same branch. The control's
/// progress counts the methods done.
pub fn compare(model: &Model, start: &Start, chosen: &[Candidate], control: &Control) -> Vec<Comparison> {
    control.set_total(chosen.len());
    let exact_first = chosen.iter().find(|(name, _)| *name == "exact").map(|(name, m)| {
        let done = run_one(name, m, model, start, control);
        control.advance(1);
        done
    });
    let hint = exact_first.as_ref().and_then(|c| c.steady.as_ref().ok()).map(Series::from_steady);
    let hinted = Start { hint: hint.or_else(|| start.hint.clone()), ..start.clone() };
    let mut out: Vec<Comparison> = chosen
        .par_iter()
        .map(|(name, method)| match (&exact_first, *name) {
            (Some(done), "exact") => done.clone(),
            _ => {
                let done = run_one(name, method, model, &hinted, control);
                control.advance(1);
                done
            }
        })
        .collect();
    let exact = exact_first.and_then(|c| c.steady.ok());
    if let Some(exact) = exact {
        for c in &mut out {
            if let Ok(s) = &c.steady {
                c.difference = Some(Difference::between(s, &exact));
            }
        }
    }
    out
}

/// Every registered method with these settings (one per method, in registry order).
pub fn candidates(settings: &[methods::Settings]) -> Vec<Candidate> {
    settings.iter().filter_map(|s| methods::info(s.method).ok().map(|info| (info.name, methods::build(s)))).collect()
}

/// Every registered method with its default settings.
pub fn all_methods() -> Vec<Candidate> {
    methods::METHODS
        .iter()
        .map(|info| (info.name, methods::default_settings(info.name).and_then(|s| methods::build(&s))))
        .collect()
}
