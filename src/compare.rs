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

/// A result as its value, or `{"error": ...}`.
fn serialize_result<T: Serialize, S: serde::Serializer>(
    r: &std::result::Result<T, String>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match r {
        Ok(value) => value.serialize(s),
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

/// One method's frequency response over a range, against the exact method's.
#[derive(Debug, Clone, Serialize)]
pub struct ResponseComparison {
    pub method: String,
    pub title: String,
    /// The response, or the error that stopped the method (or its build).
    #[serde(serialize_with = "serialize_result")]
    pub response: std::result::Result<crate::response::FrequencyResponse, String>,
    /// The largest distance in amplitude from the exact method's sweeps over the range.
    pub deviation: Option<f64>,
    pub seconds: f64,
}

/// The amplitudes of a response's curves at w: each curve in its own order (a branch in
/// arc-length order may pass w several times), interpolated between neighbouring points,
/// except across a sweep's jump (where the sweep says nothing in between).
fn amplitudes_at(response: &crate::response::FrequencyResponse, omega: f64) -> Vec<f64> {
    use crate::response::{Curve, JUMP_RATIO};
    let mut out = Vec::new();
    for curve in [Curve::UP, Curve::DOWN, Curve::Branch, Curve::InPhase, Curve::OutOfPhase] {
        let points: Vec<&crate::response::SweepPoint> = response.points.iter().filter(|p| p.curve == curve).collect();
        for w in points.windows(2) {
            let (lo, hi) = (w[0].omega.min(w[1].omega), w[0].omega.max(w[1].omega));
            if !(lo <= omega && omega <= hi) || w[0].period != w[1].period {
                continue;
            }
            let (a, b) = (w[0].amplitude, w[1].amplitude);
            if matches!(curve, Curve::Sweep(_)) && a.abs().max(b.abs()) > JUMP_RATIO * a.abs().min(b.abs()) {
                continue;
            }
            let span = w[1].omega - w[0].omega;
            out.push(if span == 0.0 { a } else { a + (b - a) * (omega - w[0].omega) / span });
        }
    }
    out
}

/// How far a response is from the exact method's: for each point of the exact sweeps, the
/// nearest of the response's curves at its frequency; the largest of those distances over the
/// exact points the response covers.
pub fn deviation(
    response: &crate::response::FrequencyResponse,
    exact: &crate::response::FrequencyResponse,
) -> Option<f64> {
    exact
        .points
        .iter()
        .filter_map(|p| {
            amplitudes_at(response, p.omega).into_iter().map(|a| (a - p.amplitude).abs()).min_by(f64::total_cmp)
        })
        .max_by(f64::total_cmp)
}

/// Every method's frequency response over `request` (the exact one first), each sent to
/// `sink` as it is done, with its deviation from the exact method.
pub fn compare_responses(
    model: &Model,
    request: &crate::response::SweepRequest,
    chosen: &[Candidate],
    initial: crate::model::State,
    control: &Control,
    sink: &(dyn Fn(&ResponseComparison) + Sync),
) -> Vec<ResponseComparison> {
    let run = |name: &'static str, method: &Result<Box<dyn Method>>| -> ResponseComparison {
        let clock = Instant::now();
        let response = match method {
            Ok(m) => crate::sweep::frequency_response(m.as_ref(), model, request, initial, control, &|_| {})
                .map_err(|e| e.to_string()),
            Err(e) => Err(format!("cannot build: {e}")),
        };
        ResponseComparison {
            method: name.to_string(),
            title: title(name),
            response,
            deviation: None,
            seconds: clock.elapsed().as_secs_f64(),
        }
    };
    let mut ordered: Vec<&Candidate> = chosen.iter().filter(|(n, _)| *n == "exact").collect();
    ordered.extend(chosen.iter().filter(|(n, _)| *n != "exact"));
    let mut out: Vec<ResponseComparison> = Vec::new();
    let mut exact: Option<crate::response::FrequencyResponse> = None;
    for (name, method) in ordered {
        if control.is_cancelled() {
            break;
        }
        let mut c = run(name, method);
        if *name == "exact" {
            exact = c.response.as_ref().ok().cloned();
            c.deviation = exact.as_ref().map(|_| 0.0);
        } else if let (Some(e), Ok(r)) = (&exact, &c.response) {
            c.deviation = deviation(r, e);
        }
        sink(&c);
        out.push(c);
    }
    out
}
