//! Every method side by side at one frequency, each against the exact method (the paper's
//! comparison of its four methods, plus harmonic balance).

use crate::control::Control;
use crate::error::Result;
use crate::fourier::Series;
use crate::methods::{self, Method};
use crate::model::Model;
use crate::response::{Curve, FrequencyResponse, SweepPoint, JUMP_RATIO};
use crate::solution::Verdict;
use crate::solution::{Start, SteadyState};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A method's result minus the exact method's.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Difference {
    /// The difference in amplitude (max - min) / 2.
    pub amplitude: f64,
    /// The difference in the largest d.
    pub max: f64,
    /// The difference in the smallest d.
    pub min: f64,
    /// The difference in the mean of d.
    pub mean: f64,
    /// The difference in the amplitude of the line at w.
    pub h1: f64,
    /// The difference in the amplitude of the line at 2 w.
    pub h2: f64,
    /// The difference in the amplitude of the line at 3 w.
    pub h3: f64,
}

impl Difference {
    /// `a` minus `exact`, field by field (a missing harmonic counts as 0).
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
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Comparison {
    /// The method's registry name.
    pub method: String,
    /// The method's title, for display.
    pub title: String,
    /// The steady state, or the error that stopped the method (or its build).
    #[serde(serialize_with = "serialize_result", deserialize_with = "deserialize_result")]
    pub steady: std::result::Result<SteadyState, String>,
    /// The steady state minus the exact method's; None where either failed.
    pub difference: Option<Difference>,
    /// Wall-clock time the method took, in seconds.
    pub seconds: f64,
}

/// `{"error": ...}` as the error, anything else as the value.
fn deserialize_result<'de, T: serde::de::DeserializeOwned, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<std::result::Result<T, String>, D::Error> {
    let value = serde_json::Value::deserialize(d)?;
    let error = value.as_object().filter(|m| m.len() == 1).and_then(|m| m.get("error")).and_then(|e| e.as_str());
    if let Some(e) = error {
        return Ok(Err(e.to_string()));
    }
    T::deserialize(value).map(Ok).map_err(serde::de::Error::custom)
}

/// A result as its value, or `{"error": ...}`.
pub(crate) fn serialize_result<T: Serialize, E: AsRef<str>, S: serde::Serializer>(
    r: &std::result::Result<T, E>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match r {
        Ok(value) => value.serialize(s),
        Err(e) => {
            use serde::ser::SerializeMap;
            let mut map = s.serialize_map(Some(1))?;
            map.serialize_entry("error", e.as_ref())?;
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
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ResponseComparison {
    /// The method's registry name.
    pub method: String,
    /// The method's title, for display.
    pub title: String,
    /// The response, or the error that stopped the method (or its build).
    #[serde(serialize_with = "serialize_result", deserialize_with = "deserialize_result")]
    pub response: std::result::Result<FrequencyResponse, String>,
    /// How the response agrees with the exact flow, where both exist.
    pub agreement: Option<Agreement>,
    /// Wall-clock time the response took, in seconds.
    pub seconds: f64,
}

/// How a method's frequency response agrees with the exact flow's orbits, in amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Agreement {
    /// The largest |dA| from a periodic point of the exact sweeps to the method's nearest
    /// verified value at its frequency; a point no verified curve of the method reaches counts
    /// with its whole amplitude.
    pub missed: f64,
    /// The largest |dA| from a verified point of the method to the nearest exact orbit at its
    /// frequency: the exact sweeps' and the one its exact check found. None without verified
    /// points.
    pub extra: Option<f64>,
    /// The method's points that no exact orbit is near (verdict `none`).
    pub non_orbits: usize,
    /// The method's points with verdict `orbit`.
    pub verified: usize,
    /// The median of the verified points' distances from their exact orbits (each the largest
    /// part of the check's distance, relative to the orbit's amplitude): what the method
    /// usually achieves. None without verified points.
    #[serde(default)]
    pub distance_median: Option<f64>,
    /// The largest of those distances: where the method is at its limit (still within the
    /// check's tolerance, or it would not be verified). None without verified points.
    #[serde(default)]
    pub distance_worst: Option<f64>,
}

/// The median of sorted numbers; None for none.
pub(crate) fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    (n > 0).then(|| if n % 2 == 1 { sorted[n / 2] } else { 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]) })
}

/// Two frequencies of one grid: equal to rounding.
fn same_omega(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The amplitudes of a response's verified points at w: rows at w itself, and along sweeps and
/// branches the values between neighbouring verified rows of one period (not across a sweep's
/// jump, where it says nothing in between). The closed-form curves of perturbation hold
/// several roots at one w, so only their own rows count.
fn verified_amplitudes_at(response: &FrequencyResponse, omega: f64) -> Vec<f64> {
    let verified = |p: &&SweepPoint| p.verdict() == Some(Verdict::Orbit);
    let mut out: Vec<f64> =
        response.points.iter().filter(verified).filter(|p| same_omega(p.omega, omega)).map(|p| p.amplitude).collect();
    for curve in [Curve::UP, Curve::DOWN, Curve::Branch] {
        let points: Vec<&SweepPoint> = response.points.iter().filter(|p| p.curve == curve).collect();
        for w in points.windows(2) {
            let (lo, hi) = (w[0].omega.min(w[1].omega), w[0].omega.max(w[1].omega));
            if !(lo < omega && omega < hi) || w[0].period != w[1].period || !w.iter().all(verified) {
                continue;
            }
            let (a, b) = (w[0].amplitude, w[1].amplitude);
            if matches!(curve, Curve::Sweep(_)) && a.abs().max(b.abs()) > JUMP_RATIO * a.abs().min(b.abs()) {
                continue;
            }
            out.push(a + (b - a) * (omega - w[0].omega) / (w[1].omega - w[0].omega));
        }
    }
    out
}

/// How `method`'s `response` agrees with the exact method's `exact` response over the same
/// range. Its distances count the rows held against an exact orbit (a time-domain method's own
/// check measures its closure, not its distance from another flow's orbit).
pub fn agreement(method: &str, response: &FrequencyResponse, exact: &FrequencyResponse) -> Agreement {
    let nearest = |values: Vec<f64>, a: f64| values.into_iter().map(|v| (v - a).abs()).min_by(f64::total_cmp);
    let missed = exact
        .points
        .iter()
        .filter(|p| p.period.is_some() && p.verdict() != Some(Verdict::None))
        .map(|p| nearest(verified_amplitudes_at(response, p.omega), p.amplitude).unwrap_or(p.amplitude.abs()))
        .fold(0.0, f64::max);
    let verified: Vec<&SweepPoint> = response.points.iter().filter(|p| p.verdict() == Some(Verdict::Orbit)).collect();
    let extra = verified
        .iter()
        .filter_map(|q| {
            let mut orbits = verified_amplitudes_at(exact, q.omega);
            // The orbit the check found, where the check ran on the exact flow (the reference's
            // own orbit is no independent evidence of itself).
            let check = q.exact_check.as_ref().filter(|c| c.flow == "exact");
            orbits.extend(check.and_then(|c| c.nearest.as_ref()).map(|o| o.amplitude));
            nearest(orbits, q.amplitude)
        })
        .max_by(f64::total_cmp);
    let non_orbits = response.points.iter().filter(|p| p.verdict() == Some(Verdict::None)).count();
    let mut distances: Vec<f64> = verified
        .iter()
        .filter_map(|p| p.exact_check.as_ref())
        .filter(|c| c.flow != method || method == methods::REFERENCE)
        .filter_map(|c| c.distance.map(|d| d.largest()))
        .filter(|d| d.is_finite())
        .collect();
    distances.sort_by(f64::total_cmp);
    let distance_median = median(&distances);
    let distance_worst = distances.last().copied();
    Agreement { missed, extra, non_orbits, verified: verified.len(), distance_median, distance_worst }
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
            agreement: None,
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
        if *name == methods::REFERENCE {
            exact = c.response.as_ref().ok().cloned();
        }
        if let (Some(e), Ok(r)) = (&exact, &c.response) {
            c.agreement = Some(agreement(name, r, e));
        }
        sink(&c);
        out.push(c);
    }
    out
}
