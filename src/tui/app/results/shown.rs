//! What the drawing reads of the results: each lane's state, and the results held for the
//! current inputs only (a result for other inputs is never shown as current).

use super::super::{App, View};
use super::{CurveEntry, CurveShown};
use crate::tui::jobs::{Lane, MainResult, MapKey, Request};
use backlash::analysis::{Attractor, BifurcationColumn};
use backlash::compare::Comparison;
use backlash::map::MapRow;
use backlash::response::{FrequencyResponse, Landmark};
use backlash::State;
use std::time::Duration;

impl App {
    /// A lane is at work, and how far it is.
    pub fn busy(&self, lane: Lane) -> bool {
        self.results.lanes[lane.index()].busy
    }
    /// What a lane was last asked for.
    pub fn lane_request(&self, lane: Lane) -> Option<&Request> {
        self.results.lanes[lane.index()].request.as_ref()
    }
    pub fn progress(&self, lane: Lane) -> Option<(usize, usize)> {
        self.results.lanes[lane.index()].progress.filter(|_| self.busy(lane))
    }
    pub fn computing(&self) -> bool {
        Lane::ALL.iter().any(|l| self.busy(*l))
    }

    /// The selected method's result for the current inputs, or while the lane computes that,
    /// the last one of the same method (see `main_is_current`).
    pub fn main_result(&self) -> Option<&MainResult> {
        let key = self.point_key();
        let held = self.results.mains.get(&key).or_else(|| {
            let last = self.results.last_main.as_ref().filter(|k| k.method.name() == key.method.name())?;
            self.busy(Lane::Point).then(|| self.results.mains.get(last)).flatten()
        });
        held.map(|(r, _)| r)
    }

    /// What the result shown took to compute: (what, how long), for the current inputs only.
    pub fn ran(&self) -> Option<(String, Duration)> {
        if self.view == View::Compare {
            let (_, took) = self.results.compares.get(&self.compare_key())?;
            return Some(("all methods".into(), *took));
        }
        let (main, took) = self.results.mains.get(&self.point_key())?;
        Some((main.method.clone(), *took))
    }
    pub fn main_is_current(&self) -> bool {
        self.results.mains.get(&self.point_key()).is_some()
    }

    /// Every method at the current inputs, or the last comparison while the lane computes.
    pub fn comparison(&self) -> Option<&[Comparison]> {
        let now = self.results.compares.get(&self.compare_key());
        let last = || self.results.last_compare.as_ref().and_then(|k| self.results.compares.get(k));
        now.or_else(|| self.busy(Lane::Point).then(last).flatten()).map(|(rows, _)| rows.as_slice())
    }
    pub fn comparison_is_current(&self) -> bool {
        self.results.compares.get(&self.compare_key()).is_some()
    }

    /// The main point at the current inputs failed: its error, final until they change.
    pub fn point_failure(&self) -> Option<&str> {
        let lane = &self.results.lanes[Lane::Point.index()];
        let current = lane.request.as_ref() == Some(&Request::Main(self.point_key()));
        lane.failed.as_deref().filter(|_| current && self.view != View::Compare)
    }

    /// What the readout shows is for the current inputs (a failure there included).
    pub fn shown_is_current(&self) -> bool {
        self.main_is_current()
            || (self.view == View::Compare && self.comparison_is_current())
            || self.point_failure().is_some()
    }

    /// The steady state the readout tells: the main result's, or in the compare view the
    /// selected method's row.
    pub fn shown_steady(&self) -> Option<Result<&backlash::SteadyState, &str>> {
        if self.view == View::Compare {
            let name = self.settings[self.method].method;
            fn row<'a>(rows: &'a [Comparison], name: &str) -> Option<Result<&'a backlash::SteadyState, &'a str>> {
                rows.iter().find(|c| c.method == name).map(|c| c.steady.as_ref().map_err(String::as_str))
            }
            // The comparison at these inputs; while it computes, the main view's result at
            // them (the same orbit), else the last comparison.
            if let Some((rows, _)) = self.results.compares.get(&self.compare_key()) {
                return row(rows, name);
            }
            if let Some((main, _)) = self.results.mains.get(&self.point_key()) {
                return Some(Ok(&main.steady));
            }
            return self.comparison().and_then(|rows| row(rows, name));
        }
        if let Some(e) = self.point_failure() {
            return Some(Err(e));
        }
        self.main_result().map(|m| Ok(&m.steady))
    }

    /// The selected method's frequency response for the current inputs, whole or in progress.
    pub fn curve(&self) -> Option<CurveShown<'_>> {
        self.curve_of(self.method)
    }

    /// A method's frequency response for the current inputs.
    pub fn curve_of(&self, method: usize) -> Option<CurveShown<'_>> {
        let key = self.curve_key(method);
        if let Some(entry) = self.results.curves.get(&key) {
            return Some(match &entry.result.response {
                Ok(r) => CurveShown { points: &r.points, response: Some(r), error: None },
                Err(e) => CurveShown { points: &[], response: None, error: Some(e) },
            });
        }
        let (k, points) = self.results.streamed.as_ref()?;
        (*k == key && self.busy(Lane::Curve)).then_some(CurveShown { points, response: None, error: None })
    }

    /// A method's whole response entry for the current inputs (the compare view).
    pub fn curve_entry(&self, method: usize) -> Option<&CurveEntry> {
        self.results.curves.get(&self.curve_key(method))
    }

    /// Folds, doublings and jumps of the selected method's complete response.
    pub fn landmarks(&self) -> Vec<Landmark> {
        self.curve().and_then(|c| c.response).map(FrequencyResponse::landmarks).unwrap_or_default()
    }

    /// The attractors found at the current parameters.
    pub fn attractors(&self) -> Option<&[Attractor]> {
        let (key, list) = self.results.attractors.as_ref()?;
        (*key == self.attractor_key()).then_some(list.as_slice())
    }
    /// The search was asked for at other parameters than the current ones.
    pub fn attractors_outdated(&self) -> bool {
        self.results.attractor_request.as_ref().is_some_and(|k| *k != self.attractor_key())
            || self.results.attractors.as_ref().is_some_and(|(k, _)| *k != self.attractor_key())
    }

    /// The Poincare section from the initial state: its points so far, and whether complete.
    pub fn section(&self) -> Option<(&[State], bool)> {
        let (key, points, done) = self.results.section.as_ref()?;
        (*key == self.section_key()).then_some((points.as_slice(), *done))
    }

    /// The map's rows for the current inputs: whole, or so far (while computing or stopped).
    pub fn map_rows(&self) -> Option<&[MapRow]> {
        let key = self.map_key()?;
        if let Some(rows) = self.results.maps.get(&key) {
            return Some(rows);
        }
        self.partial_map(&key)
    }

    /// The rows so far of an unfinished map: the one under way, or one left.
    pub(super) fn partial_map(&self, key: &MapKey) -> Option<&[MapRow]> {
        match &self.results.map {
            Some((k, rows)) if k == key => Some(rows),
            _ => self.results.partial_maps.get(key).map(Vec::as_slice),
        }
    }

    /// The map for the current inputs is whole.
    pub fn map_complete(&self) -> bool {
        self.map_key().is_some_and(|k| self.results.maps.get(&k).is_some())
    }

    /// The bifurcation diagram's columns so far, and whether complete.
    pub fn diagram(&self) -> Option<(&[BifurcationColumn], bool)> {
        let (key, columns, done) = self.results.diagram.as_ref()?;
        (*key == self.diagram_key()).then_some((columns.as_slice(), *done))
    }
}
