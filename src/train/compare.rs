//! Every method on a train at one frequency, side by side and each against the exact one (the
//! gear pair's [`crate::compare`] for trains). The methods are the registry's: those that take
//! trains run, the paper's one-coordinate methods answer in one line why they do not.

use super::steady::{method_list, steady, sweep, SweepRow, TrainSolver, TrainState, TrainSteady, METHODS};
use super::Train;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::response::SweepRequest;
use crate::solution::Verdict;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// One clearance's measures by a method minus the exact method's.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ClearanceDifference {
    /// In the amplitude of u_j.
    pub amplitude: f64,
    /// In the largest u_j.
    pub max: f64,
    /// In the smallest u_j.
    pub min: f64,
    /// In the mean of u_j.
    pub mean: f64,
}

/// One method's entry.
#[derive(Debug, Clone, Serialize)]
pub struct TrainComparison {
    /// The method's registry name.
    pub method: String,
    /// Its title.
    pub title: String,
    /// Its steady state, or the one line why there is none.
    #[serde(serialize_with = "crate::compare::serialize_result")]
    pub steady: std::result::Result<TrainSteady, String>,
    /// Each clearance's difference from the exact method's; None where either failed.
    pub difference: Option<Vec<ClearanceDifference>>,
    /// Wall-clock time the method took, in seconds.
    pub seconds: f64,
}

/// Runs every registered method on `train` at its w from `start` (rest where None): the exact
/// method first, then the others in parallel from the exact orbit's state, so that all report
/// the same branch. The control's progress counts the methods done.
pub fn compare(train: &Train, start: Option<&TrainState>, control: &Control) -> Vec<TrainComparison> {
    let names: Vec<&'static str> = crate::methods::METHODS.iter().map(|info| info.name).collect();
    control.set_total(names.len());
    let exact = run(train, super::table::METHOD, start, control);
    control.advance(1);
    let from_exact = exact.steady.as_ref().ok().map(|s| TrainState::from_column_slice(&s.final_state));
    let from = from_exact.as_ref().or(start);
    let mut out: Vec<TrainComparison> = names
        .par_iter()
        .map(|&name| {
            if name == super::table::METHOD {
                return exact.clone();
            }
            let done = run(train, name, from, control);
            control.advance(1);
            done
        })
        .collect();
    if let Ok(reference) = &exact.steady {
        for c in &mut out {
            if let Ok(s) = &c.steady {
                c.difference = Some(
                    s.clearances
                        .iter()
                        .zip(&reference.clearances)
                        .map(|(a, e)| ClearanceDifference {
                            amplitude: a.amplitude - e.amplitude,
                            max: a.max - e.max,
                            min: a.min - e.min,
                            mean: a.mean - e.mean,
                        })
                        .collect(),
                );
            }
        }
    }
    out
}

/// Why a one-coordinate method answers nothing for `train`.
fn one_coordinate(train: &Train, title: &str) -> String {
    format!(
        "{title}: one of the paper's one-coordinate methods; a train of {} coordinates is solved by {}",
        train.coordinates(),
        method_list()
    )
}

/// One method's steady state with its default settings, timed.
fn run(train: &Train, name: &'static str, start: Option<&TrainState>, control: &Control) -> TrainComparison {
    let clock = Instant::now();
    let title = crate::methods::info(name).map_or("", |i| i.title).to_string();
    let steady = if METHODS.contains(&name) {
        TrainSolver::named(name, &[])
            .and_then(|solver| steady(train, start, false, &solver, control))
            .map_err(|e| e.to_string())
    } else {
        Err(one_coordinate(train, &title))
    };
    TrainComparison {
        method: name.to_string(),
        title,
        steady,
        difference: None,
        seconds: clock.elapsed().as_secs_f64(),
    }
}

/// One method's sweep over a range, against the exact method's.
#[derive(Debug, Clone, Serialize)]
pub struct TrainResponseComparison {
    /// The method's registry name.
    pub method: String,
    /// Its title.
    pub title: String,
    /// Its sweep's rows, or the one line why it has none.
    #[serde(skip)]
    pub rows: std::result::Result<Vec<SweepRow>, String>,
    /// How it agrees with the exact sweep, where both exist.
    pub agreement: Option<TrainAgreement>,
    /// Wall-clock time the sweep took, in seconds.
    pub seconds: f64,
}

/// How a method's sweep agrees with the exact one in the measured clearance's amplitude, on
/// the same grid (the gear pair's [`crate::compare::Agreement`] for trains).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrainAgreement {
    /// The largest |dA| from an exact orbit of the exact sweeps to the method's nearest
    /// verified row at its w (its whole amplitude where the method has none there).
    pub missed: f64,
    /// The largest |dA| from a verified row of the method to the nearest exact orbit at its
    /// w: the exact sweeps' and the one its exact check found. None without verified rows.
    pub extra: Option<f64>,
    /// Rows whose exact check is not `orbit`.
    pub non_orbits: usize,
    /// Rows whose exact check is `orbit`.
    pub verified: usize,
    /// Rows with no steady state (the method's error).
    pub failed: usize,
    /// Every row of the method, both directions.
    pub rows: usize,
    /// The median over the verified rows of their check's largest distance (relative to each
    /// clearance's amplitude on the exact orbit). None without verified rows.
    pub distance_median: Option<f64>,
    /// The largest of those distances.
    pub distance_worst: Option<f64>,
}

/// How `rows` (a method's sweep) agree with `exact` (the exact sweep on the same grid) in
/// clearance `clearance`'s amplitude.
pub fn agreement(rows: &[SweepRow], exact: &[SweepRow], clearance: usize) -> TrainAgreement {
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let amplitude = |s: &TrainSteady| s.clearances[clearance].amplitude;
    let check = |s: &TrainSteady| s.exact_check.as_ref().map(|c| c.verdict);
    let verified: Vec<&TrainSteady> =
        rows.iter().filter_map(|r| r.steady.as_ref().ok()).filter(|s| check(s) == Some(Verdict::Orbit)).collect();
    let orbits: Vec<&TrainSteady> =
        exact.iter().filter_map(|r| r.steady.as_ref().ok()).filter(|s| s.verdict == Verdict::Orbit).collect();
    let nearest = |values: &mut dyn Iterator<Item = f64>, a: f64| values.map(|v| (v - a).abs()).min_by(f64::total_cmp);
    let missed = orbits
        .iter()
        .map(|e| {
            let mut theirs = verified.iter().filter(|s| same(s.omega, e.omega)).map(|s| amplitude(s));
            nearest(&mut theirs, amplitude(e)).unwrap_or(amplitude(e).abs())
        })
        .fold(0.0, f64::max);
    let extra = verified
        .iter()
        .filter_map(|s| {
            let found = s.exact_check.as_ref().and_then(|c| c.nearest.as_ref()).map(|o| o.amplitudes[clearance]);
            let mut mine = orbits.iter().filter(|e| same(e.omega, s.omega)).map(|e| amplitude(e)).chain(found);
            nearest(&mut mine, amplitude(s))
        })
        .max_by(f64::total_cmp);
    let mut distances: Vec<f64> = verified
        .iter()
        .filter_map(|s| s.exact_check.as_ref()?.distance.as_ref())
        .map(|d| d.iter().map(|x| x.largest()).fold(0.0, f64::max))
        .collect();
    distances.sort_by(f64::total_cmp);
    let median = crate::compare::median(&distances);
    let answered = rows.iter().filter_map(|r| r.steady.as_ref().ok());
    TrainAgreement {
        missed,
        extra,
        non_orbits: answered.filter(|s| check(s) == Some(Verdict::None)).count(),
        verified: verified.len(),
        failed: rows.iter().filter(|r| r.steady.is_err()).count(),
        rows: rows.len(),
        distance_median: median,
        distance_worst: distances.last().copied(),
    }
}

/// Every registered method's sweep of `train` over `request` (the exact one first), each
/// against the exact sweep in clearance `clearance`'s amplitude; the one-coordinate methods
/// answer why they take no train. Each goes to `sink` as it is done.
pub fn compare_responses(
    train: &Train,
    request: &SweepRequest,
    clearance: usize,
    control: &Control,
    sink: &(dyn Fn(&TrainResponseComparison) + Sync),
) -> Result<Vec<TrainResponseComparison>> {
    request.validate()?;
    train.validate()?;
    if clearance >= train.clearances.len() {
        return Err(Error::Input(format!(
            "clearance {}: the train has clearances 1 to {}",
            clearance + 1,
            train.clearances.len()
        )));
    }
    let mut out = Vec::new();
    let mut exact: Option<Vec<SweepRow>> = None;
    for info in crate::methods::METHODS.iter() {
        control.check()?;
        let clock = Instant::now();
        let rows = if METHODS.contains(&info.name) {
            match TrainSolver::named(info.name, &[]).and_then(|solver| sweep(train, request, &solver, control)) {
                Err(e) if e.is_cancelled() => return Err(e),
                other => other.map_err(|e| e.to_string()),
            }
        } else {
            Err(one_coordinate(train, info.title))
        };
        if info.name == super::table::METHOD {
            exact = rows.as_ref().ok().cloned();
        }
        let agreement = match (&exact, &rows) {
            (Some(e), Ok(r)) if info.name != super::table::METHOD => Some(agreement(r, e, clearance)),
            _ => None,
        };
        let done = TrainResponseComparison {
            method: info.name.to_string(),
            title: info.title.to_string(),
            rows,
            agreement,
            seconds: clock.elapsed().as_secs_f64(),
        };
        sink(&done);
        out.push(done);
    }
    Ok(out)
}
