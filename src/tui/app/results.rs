//! What the lanes are asked and what they sent back. Each lane is asked for what the view
//! needs now (`wanted`), unless a result for exactly those inputs is held: a change of w
//! leaves the frequency responses' keys alone, a key that changes nothing asks nothing, and
//! switching back to a method finds its response in the cache. Results are stored under the
//! key they came with, so one for other inputs is never taken for the current one.

mod shown;

pub use super::cache::Cache;
use super::{App, Popup, View};
use crate::tui::jobs::{
    AttractorKey, CompareKey, CurveKey, CurveResult, DiagramKey, Job, Lane, MainResult, MapKey, MethodConfig, Msg,
    Payload, PointKey, Request, SectionKey, ATTRACTOR_GRID,
};
use backlash::analysis::{Attractor, BifurcationColumn};
use backlash::compare::{agreement, Agreement, Comparison};
use backlash::map::MapRow;
use backlash::methods::REFERENCE;
use backlash::response::{FrequencyResponse, SweepPoint};
use backlash::State;
use std::time::Duration;

/// A method's frequency response and how it agrees with the exact method's.
#[derive(Debug, Clone)]
pub struct CurveEntry {
    pub result: CurveResult,
    pub agreement: Option<Agreement>,
}

/// The frequency response the view shows: whole, or the points of the sweep under way.
#[derive(Debug, Clone, Copy)]
pub struct CurveShown<'a> {
    pub points: &'a [SweepPoint],
    pub response: Option<&'a FrequencyResponse>,
    pub error: Option<&'a str>,
}

/// What a lane was asked and how far it is (a train's view keeps the same per lane).
#[derive(Debug, Clone, Default)]
pub struct LaneState {
    pub ticket: u64,
    /// What the lane was last asked for (held already, or submitted).
    pub request: Option<Request>,
    pub busy: bool,
    pub progress: Option<(usize, usize)>,
    /// The request failed with this error: final, until the request changes.
    pub failed: Option<String>,
}

/// Every result held, and each lane's state.
#[derive(Debug, Clone)]
pub struct Results {
    lanes: [LaneState; 4],
    /// Point results, each with how long it took.
    mains: Cache<PointKey, (MainResult, Duration)>,
    last_main: Option<PointKey>,
    compares: Cache<CompareKey, (Vec<Comparison>, Duration)>,
    last_compare: Option<CompareKey>,
    curves: Cache<CurveKey, CurveEntry>,
    /// The points of the sweep the curve lane runs.
    streamed: Option<(CurveKey, Vec<SweepPoint>)>,
    attractors: Option<(AttractorKey, Vec<Attractor>)>,
    /// The search asked for with `f` (for the parameters of then).
    attractor_request: Option<AttractorKey>,
    /// Points so far, and whether complete.
    section: Option<(SectionKey, Vec<State>, bool)>,
    diagram: Option<(DiagramKey, Vec<BifurcationColumn>, bool)>,
    /// The map under way (or stopped): its rows so far.
    map: Option<(MapKey, Vec<MapRow>)>,
    /// Whole maps.
    maps: Cache<MapKey, Vec<MapRow>>,
    /// Maps stopped or left unfinished, with their rows so far.
    partial_maps: Cache<MapKey, Vec<MapRow>>,
    /// The threshold curves of a map's window.
    thresholds: Option<(MapKey, std::result::Result<backlash::continuation::Thresholds, String>)>,
    /// The exact branches over w.
    pub(super) branches: super::branch::BranchResults,
}

impl Default for Results {
    fn default() -> Self {
        Results {
            lanes: Default::default(),
            mains: Cache::new(16),
            last_main: None,
            compares: Cache::new(8),
            last_compare: None,
            curves: Cache::new(40),
            streamed: None,
            attractors: None,
            attractor_request: None,
            section: None,
            diagram: None,
            map: None,
            maps: Cache::new(4),
            partial_maps: Cache::new(4),
            thresholds: None,
            branches: Default::default(),
        }
    }
}

impl Results {
    #[cfg(test)]
    pub fn blank_timings(&mut self) {
        for (_, (rows, took)) in self.compares.iter_mut() {
            rows.iter_mut().for_each(|r| r.seconds = 0.0);
            *took = Duration::ZERO;
        }
        for (_, (_, took)) in self.mains.iter_mut() {
            *took = Duration::ZERO;
        }
    }

    /// Stores a response and its agreement with the exact one over the same range (the exact
    /// one's own arrival updates the others').
    fn insert_curve(&mut self, key: CurveKey, result: CurveResult) {
        let same_range = |a: &CurveKey, b: &CurveKey| a.model == b.model && a.sweep == b.sweep;
        if key.method.name() == REFERENCE {
            if let Ok(exact) = &result.response {
                for (k, entry) in self.curves.iter_mut() {
                    if same_range(k, &key) && k.method.name() != REFERENCE {
                        entry.agreement =
                            entry.result.response.as_ref().ok().map(|r| agreement(k.method.name(), r, exact));
                    }
                }
            }
            let agreement = result.response.as_ref().ok().map(|r| agreement(REFERENCE, r, r));
            return self.curves.insert(key, CurveEntry { result, agreement });
        }
        let exact = self
            .curves
            .newest_first()
            .find(|(k, e)| same_range(k, &key) && k.method.name() == REFERENCE && e.result.response.is_ok());
        let agreement = match (exact, &result.response) {
            (Some((_, e)), Ok(r)) => e.result.response.as_ref().ok().map(|x| agreement(key.method.name(), r, x)),
            _ => None,
        };
        self.curves.insert(key, CurveEntry { result, agreement });
    }
}

impl App {
    // The inputs of each result, now.

    fn config(&self, i: usize) -> MethodConfig {
        MethodConfig(self.settings[i].clone())
    }
    pub fn point_key(&self) -> PointKey {
        PointKey { model: self.model.clone(), method: self.config(self.method), initial: self.initial }
    }
    fn compare_key(&self) -> CompareKey {
        CompareKey {
            model: self.model.clone(),
            methods: (0..self.settings.len()).map(|i| self.config(i)).collect(),
            initial: self.initial,
        }
    }
    pub fn curve_key(&self, method: usize) -> CurveKey {
        CurveKey::new(&self.model, &self.settings[method], self.sweep)
    }
    fn attractor_key(&self) -> AttractorKey {
        AttractorKey { model: self.model.clone(), method: self.config(self.method), grid: ATTRACTOR_GRID }
    }
    fn section_key(&self) -> SectionKey {
        SectionKey { model: self.model.clone(), initial: self.initial }
    }
    fn diagram_key(&self) -> DiagramKey {
        DiagramKey {
            model: backlash::Model { omega: 1.0, ..self.model.clone() },
            sweep: self.sweep,
            initial: self.initial,
        }
    }

    /// What the view needs of a lane now.
    fn wanted(&self, lane: Lane) -> Option<Request> {
        match lane {
            Lane::Point if self.view == View::Compare => Some(Request::Compare(self.compare_key())),
            Lane::Point => Some(Request::Main(self.point_key())),
            Lane::Curve if self.view == View::Compare => {
                Some(Request::Responses((0..self.settings.len()).map(|i| self.curve_key(i)).collect()))
            }
            Lane::Curve if self.branch_shown() => self.branch_request(),
            Lane::Curve => {
                // The compare view's sweeps under way go on behind the main view while they
                // include its method's (coming back to `c` then restarts none of them).
                let key = self.curve_key(self.method);
                match &self.results.lanes[Lane::Curve.index()].request {
                    Some(Request::Responses(keys)) if self.busy(Lane::Curve) && keys.contains(&key) => {
                        Some(Request::Responses(keys.clone()))
                    }
                    _ => Some(Request::Response(key)),
                }
            }
            Lane::Map => match self.view {
                View::Poincare => Some(Request::Section(self.section_key())),
                View::Bifurcation => Some(Request::Diagram(self.diagram_key())),
                // The map first; then its window's threshold curves, where asked for.
                View::Map => match self.map_request() {
                    Some(map) if !self.held(&map) => Some(map),
                    map => self.threshold_request().or(map),
                },
                // A map under way for the current inputs goes on behind the other views.
                _ => {
                    self.map_request().filter(|_| self.results.map.as_ref().map(|(k, _)| k) == self.map_key().as_ref())
                }
            },
            Lane::Attractors => {
                let key = self.attractor_key();
                (self.results.attractor_request.as_ref() == Some(&key)).then_some(Request::Attractors(key))
            }
        }
    }

    /// The threshold curves' key: the map's window on the exact flow (whatever the method).
    pub fn threshold_key(&self) -> Option<MapKey> {
        let view = self.map.as_ref()?;
        let exact = backlash::methods::default_settings(REFERENCE).ok()?;
        Some(MapKey::new(&self.model, &exact, &view.spec))
    }

    fn threshold_request(&self) -> Option<Request> {
        self.show_thresholds.then(|| self.threshold_key().map(Request::Thresholds)).flatten()
    }

    /// The threshold curves of the map's window, where computed (or why there are none).
    pub fn thresholds(&self) -> Option<&std::result::Result<backlash::continuation::Thresholds, String>> {
        let key = self.threshold_key()?;
        self.results.thresholds.as_ref().filter(|(k, _)| *k == key).map(|(_, t)| t)
    }

    /// The whole map for the current inputs, unless it was stopped.
    fn map_request(&self) -> Option<Request> {
        let key = self.map_key()?;
        let stopped = self.map.as_ref().is_some_and(|m| m.stopped.as_ref() == Some(&key));
        let rows = (0..key.spec.rows()).collect();
        (!stopped).then_some(Request::ParameterMap(key, rows))
    }

    /// A result for exactly this request is held.
    fn held(&self, request: &Request) -> bool {
        let r = &self.results;
        match request {
            Request::Main(k) => r.mains.get(k).is_some(),
            Request::Compare(k) => r.compares.get(k).is_some(),
            Request::Response(k) => r.curves.get(k).is_some(),
            Request::Responses(keys) => keys.iter().all(|k| r.curves.get(k).is_some()),
            Request::Attractors(k) => r.attractors.as_ref().is_some_and(|(a, _)| a == k),
            Request::Section(k) => r.section.as_ref().is_some_and(|(s, _, done)| s == k && *done),
            Request::Diagram(k) => r.diagram.as_ref().is_some_and(|(d, _, done)| d == k && *done),
            Request::ParameterMap(k, _) => r.maps.get(k).is_some(),
            Request::Thresholds(k) => r.thresholds.as_ref().is_some_and(|(t, _)| t == k),
            Request::Branch(k) => r.branches.held(k),
            // A train's view asks for these, never this app.
            Request::TrainMain(_)
            | Request::TrainSweep(_)
            | Request::TrainBranch(_)
            | Request::TrainCompare(_)
            | Request::TrainSweeps(_)
            | Request::TrainDiagram(_)
            | Request::TrainSection(_)
            | Request::TrainAttractors(_)
            | Request::TrainMap(..)
            | Request::TrainThresholds(_) => false,
        }
    }

    /// Replaces the comparison at the current inputs (tests of what the table draws).
    #[cfg(test)]
    pub fn replace_comparison(&mut self, rows: Vec<Comparison>) {
        let key = self.compare_key();
        self.results.compares.insert(key, (rows, Duration::ZERO));
    }

    /// The lanes that `jobs` would ask for work now (without asking).
    #[cfg(test)]
    pub fn needs(&self) -> Vec<Lane> {
        Lane::ALL
            .into_iter()
            .filter(|l| {
                let want = self.wanted(*l);
                want != self.results.lanes[l.index()].request && want.is_some_and(|r| !self.held(&r))
            })
            .collect()
    }

    /// The jobs for the lanes whose needs changed: a request for what is not held, or a stop
    /// for a lane whose work is no longer needed. Nothing when nothing changed.
    pub fn jobs(&mut self) -> Vec<Job> {
        let mut out = Vec::new();
        for lane in Lane::ALL {
            let want = self.wanted(lane);
            let i = lane.index();
            if want == self.results.lanes[i].request {
                continue;
            }
            let need = want.clone().filter(|r| !self.held(r)).map(|r| match r {
                // Only the responses not held.
                Request::Responses(keys) => {
                    Request::Responses(keys.into_iter().filter(|k| self.results.curves.get(k).is_none()).collect())
                }
                // Only the map's rows not held.
                Request::ParameterMap(key, rows) => {
                    let held: std::collections::HashSet<usize> =
                        self.partial_map(&key).unwrap_or_default().iter().map(|r| r.index).collect();
                    Request::ParameterMap(key, rows.into_iter().filter(|i| !held.contains(i)).collect())
                }
                other => other,
            });
            let results = &mut self.results;
            let state = &mut results.lanes[i];
            state.request = want;
            state.failed = None;
            if need.is_none() && !state.busy {
                continue;
            }
            state.ticket += 1;
            state.busy = need.is_some();
            state.progress = None;
            if lane == Lane::Curve {
                results.streamed = None;
            }
            match &need {
                Some(Request::Response(k)) => results.streamed = Some((k.clone(), Vec::new())),
                Some(Request::Section(k)) => results.section = Some((k.clone(), Vec::new(), false)),
                Some(Request::Diagram(k)) => results.diagram = Some((k.clone(), Vec::new(), false)),
                Some(Request::Branch(k)) => results.branches.start(k),
                // A map goes on with the rows held for its inputs; the one it replaces keeps
                // its rows for coming back.
                Some(Request::ParameterMap(k, _)) if results.map.as_ref().is_none_or(|(key, _)| key != k) => {
                    if let Some((old, rows)) = results.map.take().filter(|(_, rows)| !rows.is_empty()) {
                        results.partial_maps.insert(old, rows);
                    }
                    let rows = results.partial_maps.take(k).unwrap_or_default();
                    results.map = Some((k.clone(), rows))
                }
                _ => {}
            }
            out.push(Job { lane, ticket: state.ticket, request: need });
        }
        out
    }

    /// Applies a worker message; false (and nothing changes) when it is for an older ticket.
    pub fn on_message(&mut self, msg: Msg) -> bool {
        let i = msg.lane.index();
        if msg.ticket != self.results.lanes[i].ticket {
            return false;
        }
        let mut finished = true;
        let r = &mut self.results;
        match msg.payload {
            Payload::Main(key, result) => {
                r.mains.insert(key.clone(), (*result, msg.elapsed));
                r.last_main = Some(key);
            }
            Payload::Compare(key, rows) => {
                r.compares.insert(key.clone(), (rows, msg.elapsed));
                r.last_compare = Some(key);
            }
            Payload::SweepPoint(p) => {
                finished = false;
                if let Some((_, points)) = &mut r.streamed {
                    points.push(p);
                }
            }
            Payload::Response(key, result) => {
                r.insert_curve(key, *result);
                if let Some(Request::Responses(keys)) = &r.lanes[i].request {
                    finished = keys.iter().all(|k| r.curves.get(k).is_some());
                }
            }
            Payload::Attractors(key, list) => {
                r.attractors = Some((key, list));
                if let Some(Popup::Attractors { selected }) = &mut self.popup {
                    *selected = 0;
                }
            }
            Payload::SectionPoints(points) => {
                finished = false;
                if let Some((_, all, _)) = &mut r.section {
                    all.extend(points);
                }
            }
            Payload::DiagramColumn(column) => {
                finished = false;
                if let Some((_, all, _)) = &mut r.diagram {
                    all.push(column);
                }
            }
            // The end of what the lane was asked for (its ticket is the latest).
            Payload::Done => match &r.lanes[i].request {
                Some(Request::Section(k)) => {
                    if let Some((key, _, done)) = &mut r.section {
                        *done |= key == k;
                    }
                }
                Some(Request::Diagram(k)) => {
                    if let Some((key, _, done)) = &mut r.diagram {
                        *done |= key == k;
                    }
                }
                Some(Request::ParameterMap(k, _)) => {
                    if let Some((key, rows)) = r.map.take_if(|(key, _)| key == k) {
                        r.maps.insert(key, rows);
                    }
                }
                _ => {}
            },
            Payload::Thresholds(key, found) => r.thresholds = Some((key, *found)),
            Payload::TrainMain(..)
            | Payload::TrainSweep(..)
            | Payload::TrainSweepRow(_)
            | Payload::TrainBranch(..)
            | Payload::TrainBranchRow(_)
            | Payload::TrainCompare(..)
            | Payload::TrainColumn(_)
            | Payload::TrainSectionPoints(_)
            | Payload::TrainAttractors(..)
            | Payload::TrainMapRow(_)
            | Payload::TrainThresholds(..) => {}
            Payload::BranchRow(row) => {
                finished = false;
                r.branches.row(*row);
            }
            Payload::Branch(key, found) => r.branches.done(key, *found),
            Payload::MapRow(row) => {
                finished = false;
                // In row order, whatever order the runs came in.
                if let Some((_, rows)) = &mut r.map {
                    match rows.binary_search_by_key(&row.index, |r| r.index) {
                        Ok(at) => rows[at] = row,
                        Err(at) => rows.insert(at, row),
                    }
                }
            }
            Payload::Progress(done, total) => {
                finished = false;
                r.lanes[i].progress = Some((done, total));
            }
            Payload::Failed(e) => {
                self.results.lanes[i].failed = Some(e.clone());
                self.status.error = Some(e);
                self.status.error_lane = Some(msg.lane);
                self.results.lanes[i].busy = false;
                return true;
            }
        }
        if finished {
            self.results.lanes[i].busy = false;
            if self.status.error_lane == Some(msg.lane) {
                self.status.error = None;
                self.status.error_lane = None;
            }
        }
        true
    }

    /// Asks for the attractor search at the current parameters.
    pub fn find_attractors(&mut self) {
        self.results.attractor_request = Some(self.attractor_key());
        self.popup = Some(Popup::Attractors { selected: 0 });
    }

    /// Stops the attractor search (its results, where complete, stay).
    pub(super) fn stop_attractors(&mut self) {
        self.results.attractor_request = None;
    }
}
