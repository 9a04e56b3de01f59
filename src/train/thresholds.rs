//! A train's rattle thresholds over a window of two of its keys: where the exact orbits graze
//! each clearance's walls (each side that has contact) and where they fold, each traced by
//! [`boundary`] from the seeds it finds in the window (as a gear pair's
//! [`crate::continuation::thresholds`]).

use super::boundary::{boundary, TrainBoundary, TrainRange};
use super::branch::TrainEventKind;
use super::file::TrainPreset;
use crate::arclength::ContinuationSettings;
use crate::control::Control;
use crate::error::{Error, Result};
use nalgebra::DVector;

/// The curves [`thresholds`] found, one boundary per event traced.
#[derive(Debug, Clone)]
pub struct TrainThresholds {
    /// One boundary per event that could be traced (its name, as [`event_name`] gives it).
    pub boundaries: Vec<(String, TrainBoundary)>,
    /// The events left out, each with its name and why.
    pub skipped: Vec<(String, String)>,
}

/// An event's name: `grazing drive u1`, `fold`.
pub fn event_name(kind: TrainEventKind, clearance: Option<usize>) -> String {
    match clearance {
        Some(j) => format!("{} u{j}", kind.as_str().replace('_', " ")),
        None => kind.as_str().replace('_', " "),
    }
}

/// The grazing curves of every clearance's sides with contact and the fold curves of `preset`
/// in the window x by y, seeded from the branches that `start` (rest where None) reaches. An
/// event that cannot be traced there is left out with why; a cancel stops them all.
/// `on_event(k, n, name)` is told before the k-th of the n events (from 0) is traced: each
/// event's [`boundary`] sets the control's progress afresh.
pub fn thresholds(
    preset: &TrainPreset,
    x: &TrainRange,
    y: &TrainRange,
    start: Option<&DVector<f64>>,
    settings: &ContinuationSettings,
    control: &Control,
    on_event: &dyn Fn(usize, usize, &str),
) -> Result<TrainThresholds> {
    let mut events = Vec::new();
    for (j, c) in preset.train.clearances.iter().enumerate() {
        if c.drive.clearance().is_some() {
            events.push((TrainEventKind::GrazingDrive, Some(j + 1)));
        }
        if c.back.clearance().is_some() {
            events.push((TrainEventKind::GrazingBack, Some(j + 1)));
        }
    }
    events.push((TrainEventKind::Fold, None));
    let mut out = TrainThresholds { boundaries: Vec::new(), skipped: Vec::new() };
    let count = events.len();
    for (k, event) in events.into_iter().enumerate() {
        let name = event_name(event.0, event.1);
        on_event(k, count, &name);
        match boundary(preset, event, x, y, start, settings, control) {
            Ok(found) => out.boundaries.push((name, found)),
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => out.skipped.push((name, e.to_string())),
        }
    }
    Ok(out)
}
