//! Every method on a train at one frequency, side by side and each against the exact one (the
//! gear pair's [`crate::compare`] for trains). The methods are the registry's: those that take
//! trains run, the paper's one-coordinate methods answer in one line why they do not.

use super::steady::{method_list, steady, TrainSolver, TrainState, TrainSteady, METHODS};
use super::Train;
use crate::control::Control;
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

/// One method's steady state with its default settings, timed.
fn run(train: &Train, name: &'static str, start: Option<&TrainState>, control: &Control) -> TrainComparison {
    let clock = Instant::now();
    let title = crate::methods::info(name).map_or("", |i| i.title).to_string();
    let steady = if METHODS.contains(&name) {
        TrainSolver::named(name, &[])
            .and_then(|solver| steady(train, start, false, &solver, control))
            .map_err(|e| e.to_string())
    } else {
        Err(format!(
            "{title}: one of the paper's one-coordinate methods; a train of {} coordinates is solved by {}",
            train.coordinates(),
            method_list()
        ))
    };
    TrainComparison {
        method: name.to_string(),
        title,
        steady,
        difference: None,
        seconds: clock.elapsed().as_secs_f64(),
    }
}
