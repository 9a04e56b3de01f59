//! A train's map view: its steady state over w (the sweep range) and a second scalar of the
//! train (the one selected when the view opened, `=` types others), each row a sweep as
//! `backlash map` on the train computes it. The measure shown is of the clearance chosen with
//! `u`, so `u` and `v` recompute nothing; ⏎ takes the main view to the cursor's cell, started
//! on the orbit the map found there.

use super::panels::{finish, receive};
use super::{Row, TrainApp, TrainPopup, TrainView};
use crate::tui::app::{moved_cursor, next_in, spanning_range, typed_axes};
use crate::tui::jobs::train::TrainMapKey;
use crate::tui::jobs::Request;
use backlash::map::{Axis, MapCell, MapRow, Measure};
use backlash::train::map::TrainMapSpec;
use backlash::train::steady::TrainSteady;
use backlash::train::thresholds::TrainThresholds;

/// Cells along x and y of a new map: 800 steady states (a train's cost more than a pair's).
pub const TRAIN_MAP_COLUMNS: usize = 40;
pub const TRAIN_MAP_ROWS: usize = 20;

/// The measures `v` steps through, the measured clearance's rattle regime first.
pub const TRAIN_MAP_MEASURES: [Measure; 12] = [
    Measure::Regime,
    Measure::Amplitude,
    Measure::Period,
    Measure::Stability,
    Measure::Lyapunov,
    Measure::ImpactsDrive,
    Measure::ImpactsBack,
    Measure::ClearanceFraction,
    Measure::ImpactVelocityMax,
    Measure::Max,
    Measure::Min,
    Measure::Mean,
];

/// What a train's map view shows and where its cursor is.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainMapView {
    pub spec: TrainMapSpec,
    pub measure: Measure,
    /// (column along x, row along y) of the grid.
    pub cursor: (usize, usize),
    /// The map was stopped (Esc) for these inputs: not asked for again until they change.
    pub stopped: Option<TrainMapKey>,
    /// The rattle thresholds are drawn over it (`b`), computed once the map is whole.
    pub thresholds: bool,
}

impl TrainMapView {
    /// The axes as `=` shows and takes them.
    pub fn axes_text(&self) -> String {
        format!("{} {}", self.spec.x, self.spec.y)
    }
}

/// The rows a map holds and whether they are all of them.
pub type MapRows<'a> = (&'a [MapRow<TrainSteady>], bool);

impl TrainApp {
    pub fn map_view(&self) -> Option<&TrainMapView> {
        self.map.as_ref()
    }

    /// What the map lane computes for the current inputs.
    pub fn map_key(&self) -> Option<TrainMapKey> {
        let view = self.map.as_ref()?;
        Some(TrainMapKey::new(&self.preset, &self.solver, &view.spec))
    }

    /// The map's rows so far for the current inputs, and whether they are all of them.
    pub fn map_rows(&self) -> Option<MapRows<'_>> {
        let key = self.map_key()?;
        let (held, rows, whole) = self.panels.map.as_ref()?;
        (*held == key).then_some((rows.as_slice(), *whole))
    }

    /// The cell of the map at (column, row), where computed.
    pub fn map_cell(&self, column: usize, row: usize) -> Option<&MapCell<TrainSteady>> {
        self.map_rows()?.0.iter().find(|r| r.index == row)?.cells.get(column)
    }

    /// A row's label on a map's axis: its symbol and where it belongs (`b (mesh 2)`).
    pub fn axis_label(&self, key: &str) -> String {
        if key == "omega" {
            return "ω".into();
        }
        let found = self.rows.iter().find_map(|r| match r {
            Row::Parameter(p) if p.key == key => Some(p),
            _ => None,
        });
        match found {
            Some(p) if p.section.is_empty() => p.symbol.clone(),
            Some(p) => format!("{} ({})", p.symbol, p.section),
            None => key.to_string(),
        }
    }

    /// `m`: the map view (set up on first use from the selected scalar), and back.
    pub fn toggle_map(&mut self) {
        if self.view == TrainView::Map {
            self.view = TrainView::Main;
            return;
        }
        if self.map.is_none() {
            self.map = Some(self.new_map());
        }
        if let Some(map) = &mut self.map {
            map.stopped = None;
        }
        self.view = TrainView::Map;
        let y = self.map.as_ref().map_or(String::new(), |m| self.axis_label(&m.spec.y.key));
        self.status.message =
            Some(format!("map over ω and {y}: ⏎ takes the main view to the cursor's cell, = sets the axes"));
    }

    /// A map over w (the sweep range) and the selected scalar where it has a value to span,
    /// else the first mean load, excitation amplitude or clearance that has.
    fn new_map(&self) -> TrainMapView {
        let sweep = self.preset.sweep;
        let x = Axis::new("omega", sweep.from.min(sweep.to), sweep.from.max(sweep.to), TRAIN_MAP_COLUMNS)
            .expect("omega is a train's key");
        let axis = |key: &str| -> Option<Axis> {
            let v = self.preset.get(key).ok()?;
            let allowed = |value: f64| self.preset.clone().set(key, value).is_ok();
            let (from, to) = spanning_range(v, &allowed)?;
            let y = Axis { key: key.to_string(), from, to, points: TRAIN_MAP_ROWS };
            let spec = TrainMapSpec::new(x.clone(), y.clone());
            spec.validate(&self.preset).is_ok().then_some(y)
        };
        let keys: Vec<&str> = self
            .rows
            .iter()
            .filter_map(|r| match r {
                Row::Parameter(p) if p.key != "omega" => Some(p.key.as_str()),
                _ => None,
            })
            .collect();
        let focused = match self.rows.get(self.focus) {
            Some(Row::Parameter(p)) if p.key != "omega" => Some(p.key.as_str()),
            _ => None,
        };
        let preferred = ["mean_torque", "mean_force", "amplitude", "half_backlash", "drive_clearance"];
        let by_preference = preferred.iter().flat_map(|part| keys.iter().filter(move |k| k.contains(part)));
        let y = focused
            .into_iter()
            .chain(by_preference.copied())
            .chain(keys.iter().copied())
            .find_map(axis)
            // No scalar with a value to span (every one is 0): the first, up to 1; the map
            // says why where the train refuses it, and `=` types others.
            .unwrap_or_else(|| Axis {
                key: keys.first().unwrap_or(&"omega").to_string(),
                from: 0.0,
                to: 1.0,
                points: TRAIN_MAP_ROWS,
            });
        let mut view = TrainMapView {
            spec: TrainMapSpec::new(x, y),
            measure: Measure::Regime,
            cursor: (0, 0),
            stopped: None,
            thresholds: false,
        };
        view.cursor = self.cell_near(&view.spec);
        view
    }

    /// The grid cell nearest the current parameters.
    fn cell_near(&self, spec: &TrainMapSpec) -> (usize, usize) {
        let near = |axis: &Axis| axis.nearest(self.preset.get(&axis.key).unwrap_or(axis.from));
        (near(&spec.x), near(&spec.y))
    }

    /// Moves the cursor by whole cells, stopping at the edges.
    pub(super) fn move_cursor(&mut self, dx: i64, dy: i64) {
        if let Some(map) = &mut self.map {
            map.cursor = moved_cursor(map.cursor, (dx, dy), (map.spec.x.points, map.spec.y.points));
        }
    }

    /// The next or previous measure.
    pub(super) fn cycle_measure(&mut self, forward: bool) {
        if let Some(map) = &mut self.map {
            map.measure = next_in(&TRAIN_MAP_MEASURES, map.measure, forward);
            self.status.message = Some(format!("the map shows {}", map.measure.name()));
        }
    }

    /// ⏎: the main view at the cursor's cell (w and the map's scalar set to its values),
    /// started on the orbit the map found there.
    pub(super) fn go_to_cell(&mut self) {
        let Some(map) = self.map.clone() else { return };
        let (x, y) = (map.spec.x.value(map.cursor.0), map.spec.y.value(map.cursor.1));
        let mut next = self.preset.clone();
        let set = next.set(&map.spec.y.key, y).and_then(|()| next.set(&map.spec.x.key, x));
        if let Err(e) = set.and_then(|()| next.train.validate()) {
            self.status.error = Some(format!("the cell cannot be taken: {e}"));
            return;
        }
        let state = self.map_cell(map.cursor.0, map.cursor.1).and_then(|c| c.steady.as_ref().ok());
        let start = state.filter(|s| s.final_state.iter().all(|v| v.is_finite())).map(|s| s.final_state.clone());
        let from = if start.is_some() { "from its orbit's state" } else { "from rest (the cell has no orbit)" };
        self.preset = next;
        self.start = start;
        self.view = TrainView::Main;
        let number = |v: f64| crate::tui::sliders::format_number(v);
        self.status.message = Some(format!(
            "the cell {} = {}, {} = {} of the map, {from} (0: rest)",
            self.axis_label(&map.spec.x.key),
            number(x),
            self.axis_label(&map.spec.y.key),
            number(y)
        ));
    }

    /// `=`: type the axes.
    pub(super) fn ask_axes(&mut self) {
        if let Some(map) = &self.map {
            self.popup = Some(TrainPopup::MapAxes { text: map.axes_text() });
        }
    }

    /// The axes typed as `X Y`, each KEY=FROM:TO:POINTS over the train's keys; refused with
    /// the reason where the map could not be computed, the old map kept.
    pub(super) fn set_axes(&mut self, text: &str) {
        let Some(map) = self.map.clone() else { return };
        let parsed = typed_axes(text, &map.axes_text(), &|t| TrainMapSpec::axis(&self.preset, t));
        let checked = parsed.and_then(|(x, y)| {
            let spec = TrainMapSpec { x, y, ..map.spec.clone() };
            spec.validate(&self.preset).map(|()| spec)
        });
        match checked {
            Ok(spec) => {
                let mut next = TrainMapView { spec, stopped: None, ..map };
                next.cursor = self.cell_near(&next.spec);
                self.map = Some(next);
            }
            Err(e) => self.status.error = Some(format!("map axes kept: {e}")),
        }
    }

    /// `b`: the rattle thresholds over the map, and off.
    pub(super) fn toggle_thresholds(&mut self) {
        if let Some(map) = &mut self.map {
            map.thresholds = !map.thresholds;
            self.status.message = Some(
                if map.thresholds {
                    "threshold curves: grazings and folds of the exact flow, computed after the map (b hides them)"
                } else {
                    "threshold curves hidden"
                }
                .into(),
            );
        }
    }

    /// The threshold curves for the current inputs, where asked and held.
    pub fn map_thresholds(&self) -> Option<&Result<TrainThresholds, String>> {
        let key = self.map_key().filter(|_| self.map.as_ref().is_some_and(|m| m.thresholds))?;
        self.panels.thresholds.as_ref().filter(|(k, _)| *k == key).map(|(_, found)| found)
    }

    /// A request the map lane runs that is no longer wanted: a map stopped, thresholds hidden.
    pub(super) fn map_dropped(&self, request: &Request) -> bool {
        match request {
            Request::TrainMap(..) => self.map_stopped(),
            Request::TrainThresholds(_) => !self.map.as_ref().is_some_and(|m| m.thresholds),
            _ => false,
        }
    }

    /// Esc: stops threshold curves or a map under way (its rows so far stay), else back to
    /// the main view.
    pub(super) fn close_map(&mut self) {
        let request = self.lane_request(crate::tui::jobs::Lane::Map).filter(|_| self.busy(crate::tui::jobs::Lane::Map));
        if matches!(request, Some(Request::TrainThresholds(_))) {
            if let Some(map) = &mut self.map {
                map.thresholds = false;
            }
            self.status.message = Some("threshold curves stopped (b asks for them again)".into());
            return;
        }
        let running = matches!(request, Some(Request::TrainMap(..)));
        if !running {
            self.view = TrainView::Main;
            return;
        }
        let key = self.map_key();
        if let Some(map) = &mut self.map {
            map.stopped = key;
        }
        self.status.message = Some("map stopped: its rows stay, and m (twice in its view) goes on from there".into());
    }

    /// The map was stopped for the current inputs.
    pub(super) fn map_stopped(&self) -> bool {
        self.map.as_ref().is_some_and(|m| m.stopped.is_some() && m.stopped == self.map_key())
    }

    /// What the map lane is asked in the map view: every row not stopped, then the
    /// thresholds where asked.
    pub(super) fn wanted_map(&self) -> Option<Request> {
        let key = self.map_key().filter(|_| !self.map_stopped())?;
        if self.map_rows().is_some_and(|(_, whole)| whole) && self.map.as_ref().is_some_and(|m| m.thresholds) {
            return Some(Request::TrainThresholds(Box::new(key)));
        }
        let rows = (0..key.spec.y.points).collect();
        Some(Request::TrainMap(Box::new(key), rows))
    }

    /// The rows of `key` still to compute: None where all are held.
    pub(super) fn needed_map(&self, key: &TrainMapKey, rows: &[usize]) -> Option<Request> {
        let held = self.panels.map.as_ref().filter(|(k, _, _)| k == key);
        if held.is_some_and(|(_, _, whole)| *whole) {
            return None;
        }
        let have = |i: &usize| held.is_some_and(|(_, got, _)| got.iter().any(|r| r.index == *i));
        let rest: Vec<usize> = rows.iter().filter(|i| !have(i)).copied().collect();
        (!rest.is_empty()).then(|| Request::TrainMap(Box::new(key.clone()), rest))
    }

    /// A row of the map under way.
    pub(super) fn on_map_row(&mut self, row: MapRow<TrainSteady>) {
        if let Some(Request::TrainMap(key, _)) = self.lane_request(crate::tui::jobs::Lane::Map).cloned() {
            receive(&mut self.panels.map, &key, [row]);
        }
    }

    /// The map under way is done: with the rows held before, it is whole.
    pub(super) fn on_map_done(&mut self) {
        if let Some(Request::TrainMap(key, _)) = self.lane_request(crate::tui::jobs::Lane::Map).cloned() {
            finish(&mut self.panels.map, &key);
        }
    }
}
