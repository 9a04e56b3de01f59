//! What a train's compare, Poincaré, bifurcation, attractor and map views hold (every method
//! at w, the diagram's columns, the section's points, the attractors, the map's rows), each
//! under the key it was computed for, and what every view asks of the lanes.

use super::LANES;
use super::{TrainApp, TrainPopup, TrainView};
use crate::tui::jobs::train::{
    TrainAttractorKey, TrainCompareKey, TrainCurveKey, TrainDiagramKey, TrainMapKey, TrainSectionKey,
};
use crate::tui::jobs::{Job, Lane, Request};
use backlash::map::MapRow;
use backlash::train::attractors::TrainAttractors;
use backlash::train::compare::TrainComparison;
use backlash::train::section::TrainColumn;
use backlash::train::steady::{SweepRow, TrainSolver, TrainState, TrainSteady, CHEAPEST_FIRST};
use backlash::train::thresholds::TrainThresholds;

/// Results streamed whole or in parts: the key, what came so far, and whether it is whole.
pub type Streamed<K, T> = Option<(K, Vec<T>, bool)>;

/// A run for `key` begins: a part of its result held already goes (the run gives it again).
pub fn restart<K: PartialEq, T>(held: &mut Streamed<K, T>, key: &K) {
    if held.as_ref().is_some_and(|(k, _, _)| k == key) {
        *held = None;
    }
}

/// Parts of the result for `key`: they replace one for another key.
pub fn receive<K: PartialEq + Clone, T>(held: &mut Streamed<K, T>, key: &K, parts: impl IntoIterator<Item = T>) {
    match held {
        Some((k, so_far, _)) if k == key => so_far.extend(parts),
        _ => *held = Some((key.clone(), parts.into_iter().collect(), false)),
    }
}

/// The result for `key` is whole (with no part, it is empty and whole).
pub fn finish<K: PartialEq + Clone, T>(held: &mut Streamed<K, T>, key: &K) {
    match held {
        Some((k, _, whole)) if k == key => *whole = true,
        _ => *held = Some((key.clone(), Vec::new(), true)),
    }
}

/// The views' results.
#[derive(Clone, Default)]
pub struct Panels {
    pub compare: Option<(TrainCompareKey, Vec<TrainComparison>)>,
    pub diagram: Streamed<TrainDiagramKey, TrainColumn>,
    pub section: Streamed<TrainSectionKey, TrainState>,
    /// The attractor search asked for (None once closed or never asked).
    pub attractor_request: Option<TrainAttractorKey>,
    pub attractors: Option<(TrainAttractorKey, Result<TrainAttractors, String>)>,
    /// The map's rows so far (in the order computed), and whether they are all of them.
    pub map: Streamed<TrainMapKey, MapRow<TrainSteady>>,
    /// The rattle thresholds over the map's window.
    pub thresholds: Option<(TrainMapKey, Result<TrainThresholds, String>)>,
}

/// One method's sweep in the compare view.
pub struct MethodSweep<'a> {
    /// Its index in the method registry (its colour and stroke).
    pub index: usize,
    pub name: &'static str,
    /// Its rows, why it has none, or None while it is to come.
    pub rows: Option<Result<&'a [SweepRow], &'a str>>,
}

impl TrainApp {
    pub fn compare_key(&self) -> TrainCompareKey {
        TrainCompareKey { train: self.preset.train.clone() }
    }
    pub fn diagram_key(&self) -> TrainDiagramKey {
        TrainDiagramKey::new(&self.preset.train, self.preset.sweep)
    }
    pub fn section_key(&self) -> TrainSectionKey {
        TrainSectionKey { train: self.preset.train.clone(), start: self.start.clone() }
    }

    /// The sweeps the compare view shows, one per method that takes trains, in the order
    /// computed: the cheapest first, so that the slow one comes last.
    pub fn compare_curve_keys(&self) -> Vec<TrainCurveKey> {
        CHEAPEST_FIRST
            .iter()
            .filter_map(|name| TrainSolver::named(name, &[]).ok())
            .map(|solver| TrainCurveKey::new(&self.preset.train, self.preset.sweep, &solver))
            .collect()
    }

    /// Every method at w, and whether it is for the current parameters.
    pub fn comparison(&self) -> Option<(&[TrainComparison], bool)> {
        let (key, rows) = self.panels.compare.as_ref()?;
        Some((rows, *key == self.compare_key()))
    }

    /// Each method's sweep over the range for the current parameters, in the registry's order.
    pub fn method_sweeps(&self) -> Vec<MethodSweep<'_>> {
        let keys = self.compare_curve_keys();
        backlash::methods::METHODS
            .iter()
            .enumerate()
            .filter_map(|(index, info)| {
                let key = keys.iter().find(|k| k.solver.method.name() == info.name)?;
                let rows = self.sweeps.get(key).map(|found| found.as_deref().map_err(|e| e.as_str()));
                Some(MethodSweep { index, name: info.name, rows })
            })
            .collect()
    }

    /// The diagram's columns so far, whether they are whole, and whether they are for the
    /// current parameters.
    pub fn diagram(&self) -> Option<(&[TrainColumn], bool, bool)> {
        let (key, columns, whole) = self.panels.diagram.as_ref()?;
        Some((columns, *whole, *key == self.diagram_key()))
    }

    /// The section's points so far, whether they are whole, and whether they are for the
    /// current parameters.
    pub fn section(&self) -> Option<(&[TrainState], bool, bool)> {
        let (key, points, whole) = self.panels.section.as_ref()?;
        Some((points, *whole, *key == self.section_key()))
    }

    /// The steady state the readout measures, and whether it is for the current parameters:
    /// in the compare view, the chosen method's entry there; elsewhere the point result.
    pub fn shown_steady(&self) -> Option<(Result<&TrainSteady, &str>, bool)> {
        if self.view == TrainView::Compare {
            let (rows, current) = self.comparison()?;
            let entry = rows.iter().find(|c| c.method == self.method())?;
            return Some((entry.steady.as_ref().map_err(|e| e.as_str()), current));
        }
        self.main().map(|(found, current)| (found.as_ref().map(|m| &m.steady).map_err(|e| e.as_str()), current))
    }

    pub fn attractor_key(&self) -> TrainAttractorKey {
        TrainAttractorKey { train: self.preset.train.clone(), clearance: self.clearance }
    }

    /// The attractors found for the current parameters (and the clearance measured), or why
    /// there are none; None while the search runs or was never asked.
    pub fn attractors(&self) -> Option<Result<&TrainAttractors, &str>> {
        let (key, found) = self.panels.attractors.as_ref()?;
        (*key == self.attractor_key()).then(|| found.as_ref().map_err(|e| e.as_str()))
    }

    /// `f`: the search at the current parameters, in its popup.
    pub fn find_attractors(&mut self) {
        self.panels.attractor_request = Some(self.attractor_key());
        self.popup = Some(TrainPopup::Attractors { selected: 0 });
    }

    /// ⏎ in the finder: the steady state starts in the basin of attractor `index`.
    pub(super) fn start_in_basin(&mut self, index: usize) {
        let Some(Ok(found)) = self.attractors() else { return };
        let Some(a) = found.attractors.get(index) else { return };
        let (start, period) = (a.start.clone(), a.steady.period);
        let what = period.map_or("the motion with no period".into(), |p| format!("the period-{p} orbit"));
        self.start = Some(start);
        self.popup = None;
        self.status.message = Some(format!("starting in the basin of {what} (attractor {}; 0: rest)", index + 1));
    }

    /// `0`: the steady state's search starts from rest again.
    pub(super) fn start_from_rest(&mut self) {
        self.start = None;
        self.status.message = Some("starting from rest".into());
    }

    /// The start of the steady state's search, where it is not rest.
    pub fn start(&self) -> Option<&[f64]> {
        self.start.as_deref()
    }

    /// The compare, Poincaré and bifurcation views, each toggling with the main view.
    pub fn toggle_view(&mut self, view: TrainView) {
        self.view = if self.view == view { TrainView::Main } else { view };
    }

    /// The jobs to submit now: each lane's wanted request unless held or asked already (the
    /// part of it not held).
    pub fn jobs(&mut self) -> Vec<Job> {
        let mut out = Vec::new();
        for (i, lane) in LANES.iter().enumerate() {
            let Some(want) = self.wanted(*lane) else {
                // A search no longer asked for, or a map stopped, stops; the other lanes' work
                // goes on.
                let map_stopped =
                    *lane == Lane::Map && self.lanes[i].request.as_ref().is_some_and(|r| self.map_dropped(r));
                let state = &mut self.lanes[i];
                if (*lane == Lane::Attractors || map_stopped) && state.request.is_some() {
                    state.request = None;
                    state.ticket += 1;
                    state.busy = false;
                    out.push(Job { lane: *lane, ticket: state.ticket, request: None });
                }
                continue;
            };
            if self.lanes[i].request.as_ref() == Some(&want) {
                continue;
            }
            let need = self.needed(&want);
            let state = &mut self.lanes[i];
            state.request = Some(want);
            if need.is_none() && !state.busy {
                continue;
            }
            state.ticket += 1;
            state.busy = need.is_some();
            state.progress = None;
            match &need {
                Some(Request::TrainSweep(k)) => self.streamed = Some((k.clone(), Vec::new())),
                Some(Request::TrainBranch(k)) => self.streamed_branch = Some((k.clone(), Vec::new())),
                // The one for other parameters stays, not current, until the first new part
                // comes; a part of this one starts again.
                Some(Request::TrainDiagram(k)) => restart(&mut self.panels.diagram, k),
                Some(Request::TrainSection(k)) => restart(&mut self.panels.section, k),
                _ => {}
            }
            out.push(Job { lane: *lane, ticket: state.ticket, request: need });
        }
        out
    }

    /// What each lane is asked for the view shown (None: nothing new; what runs goes on).
    pub(super) fn wanted(&self, lane: Lane) -> Option<Request> {
        match (lane, self.view) {
            (Lane::Point, TrainView::Compare) => Some(Request::TrainCompare(self.compare_key())),
            (Lane::Point, _) => Some(Request::TrainMain(self.point_key())),
            (Lane::Curve, TrainView::Compare) => Some(Request::TrainSweeps(self.compare_curve_keys())),
            (Lane::Curve, TrainView::Main) if self.show_branch => {
                Some(Request::TrainBranch(crate::tui::jobs::train::TrainBranchKey::new(&self.preset)))
            }
            (Lane::Curve, TrainView::Main) => Some(Request::TrainSweep(self.curve_key())),
            (Lane::Map, TrainView::Bifurcation) => Some(Request::TrainDiagram(self.diagram_key())),
            (Lane::Map, TrainView::Poincare) => Some(Request::TrainSection(self.section_key())),
            (Lane::Map, TrainView::Map) => self.wanted_map(),
            (Lane::Attractors, _) => self.panels.attractor_request.clone().map(Request::TrainAttractors),
            _ => None,
        }
    }

    /// What of `want` is still to compute: None where all of it is held.
    pub(super) fn needed(&self, want: &Request) -> Option<Request> {
        let whole = |streamed: Option<bool>| streamed == Some(true);
        match want {
            Request::TrainMain(k) => self.mains.get(k).is_none().then(|| want.clone()),
            Request::TrainSweep(k) => self.sweeps.get(k).is_none().then(|| want.clone()),
            Request::TrainBranch(k) => self.branches.get(k).is_none().then(|| want.clone()),
            Request::TrainCompare(k) => {
                self.panels.compare.as_ref().is_none_or(|(key, _)| key != k).then(|| want.clone())
            }
            Request::TrainSweeps(keys) => {
                let rest: Vec<TrainCurveKey> = keys.iter().filter(|k| self.sweeps.get(k).is_none()).cloned().collect();
                (!rest.is_empty()).then_some(Request::TrainSweeps(rest))
            }
            Request::TrainAttractors(k) => {
                self.panels.attractors.as_ref().is_none_or(|(key, _)| key != k).then(|| want.clone())
            }
            Request::TrainDiagram(k) => {
                let held = self.panels.diagram.as_ref().filter(|(key, _, _)| key == k).map(|d| d.2);
                (!whole(held)).then(|| want.clone())
            }
            Request::TrainSection(k) => {
                let held = self.panels.section.as_ref().filter(|(key, _, _)| key == k).map(|s| s.2);
                (!whole(held)).then(|| want.clone())
            }
            Request::TrainMap(k, rows) => self.needed_map(k, rows),
            Request::TrainThresholds(k) => {
                self.panels.thresholds.as_ref().is_none_or(|(key, _)| key != k.as_ref()).then(|| want.clone())
            }
            _ => None,
        }
    }
}
