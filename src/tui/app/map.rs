//! The parameter map view: the map asked for (x = w over the sweep range, y = the parameter
//! that was selected when the view opened), the measure it colours, and the cursor, whose
//! cell ⏎ takes the main view to. The map itself is computed on the map lane (`results`).

use super::{App, Popup, View};
use crate::tui::jobs::MapKey;
use crate::tui::sliders::{display_symbol, format_number, Target};
use backlash::map::{Axis, MapCell, MapSpec, Measure};
use backlash::model::parameter;
use backlash::Model;

/// Cells along x and y of a new map: 1800 steady states, a tenth of a second with the exact
/// method (`=` types others).
pub const MAP_COLUMNS: usize = 60;
pub const MAP_ROWS: usize = 30;

/// The most points an axis and cells a map the view takes (each frame reads every point it
/// draws; `backlash map` takes more).
pub const MAP_MOST_POINTS: usize = 1000;
pub const MAP_MOST_CELLS: usize = 250_000;

/// The measures `v` steps through, the rattle regime first.
pub const MAP_MEASURES: [Measure; 14] = [
    Measure::Regime,
    Measure::Amplitude,
    Measure::Period,
    Measure::Stability,
    Measure::Lyapunov,
    Measure::ImpactsDrive,
    Measure::ImpactsBack,
    Measure::ClearanceFraction,
    Measure::ImpactVelocityMax,
    Measure::Rms,
    Measure::H1,
    Measure::Max,
    Measure::Min,
    Measure::Mean,
];

/// What the map view shows and where its cursor is.
#[derive(Debug, Clone, PartialEq)]
pub struct MapView {
    pub spec: MapSpec,
    pub measure: Measure,
    /// (column along x, row along y) of the grid.
    pub cursor: (usize, usize),
    /// The map was stopped (Esc) for these inputs: not asked for again until they change.
    pub stopped: Option<MapKey>,
}

impl MapView {
    /// The axes as `=` shows and takes them.
    pub fn axes_text(&self) -> String {
        format!("{} {}", self.spec.x, self.spec.y)
    }
}

/// The y axis of a new map over the parameter `key` at its value `v` (see [`spanning_range`]).
fn y_axis(model: &Model, key: &'static str, rows: usize) -> Option<Axis> {
    let v = model.get(key).ok()?;
    let (lo, hi) = spanning_range(v, &|x| model.clone().set(key, x).is_ok())?;
    Axis::new(key, lo, hi, rows).ok()
}

/// The two axes typed as `X Y` (each KEY=FROM:TO:POINTS, read by `parse`), within the view's
/// limits; `shown` is the form the refusal shows (a gear pair's map and a train's).
pub fn typed_axes(
    text: &str,
    shown: &str,
    parse: &dyn Fn(&str) -> backlash::Result<Axis>,
) -> backlash::Result<(Axis, Axis)> {
    let parts: Vec<&str> = text.split_whitespace().collect();
    let (x, y) = match parts[..] {
        [x, y] => (parse(x)?, parse(y)?),
        _ => return Err(backlash::Error::Input(format!("type two axes, x then y, as `{shown}`"))),
    };
    if x.points.max(y.points) > MAP_MOST_POINTS || x.points * y.points > MAP_MOST_CELLS {
        return Err(backlash::Error::Input(format!(
            "{} x {} points: the view's map takes at most {MAP_MOST_POINTS} an axis and \
             {MAP_MOST_CELLS} cells (`backlash map` takes more)",
            x.points, y.points
        )));
    }
    Ok((x, y))
}

/// A range around a parameter's value `v`: from 0 (or v/4 where `allowed` refuses 0) to 2v,
/// so the current value sits inside it; None at 0 or where an end is refused (a gear pair's
/// map and a train's).
pub fn spanning_range(v: f64, allowed: &dyn Fn(f64) -> bool) -> Option<(f64, f64)> {
    let (lo, hi) = match v {
        v if v > 0.0 => (if allowed(0.0) { 0.0 } else { v / 4.0 }, 2.0 * v),
        v if v < 0.0 => (2.0 * v, if allowed(0.0) { 0.0 } else { v / 4.0 }),
        _ => return None,
    };
    (allowed(lo) && allowed(hi)).then_some((lo, hi))
}

impl App {
    /// The map's state, where the view was opened.
    pub fn map_view(&self) -> Option<&MapView> {
        self.map.as_ref()
    }

    /// What the map lane computes for the current inputs.
    pub fn map_key(&self) -> Option<MapKey> {
        let view = self.map.as_ref()?;
        Some(MapKey::new(&self.model, &self.settings[self.method], &view.spec))
    }

    /// `m`: the map view (set up on first use from the selected parameter), and back.
    pub(super) fn toggle_map(&mut self) {
        if self.view == View::Map {
            self.view = View::Main;
            return;
        }
        if self.map.is_none() {
            self.map = Some(self.new_map());
        }
        if let Some(map) = &mut self.map {
            map.stopped = None;
        }
        self.view = View::Map;
        let y = self.map.as_ref().map_or("", |m| &m.spec.y.key);
        let y = display_symbol(parameter(y).map_or(y, |p| p.symbol));
        self.message(format!("map over ω and {y}: ⏎ takes the main view to the cursor's cell, = sets the axes"));
    }

    /// A map over w (the sweep range) and the selected parameter where it is a model
    /// scalar with a value to span, else the mean force.
    pub(super) fn new_map(&self) -> MapView {
        // Inertia and stiffness only move the natural frequency: over w they stretch the map
        // along a diagonal, so the mean force serves better (`=` takes them all the same).
        let selected = match self.sliders.get(self.focus).map(|s| &s.target) {
            Some(Target::Model(key)) if !["omega", "inertia", "stiffness"].contains(key) => Some(*key),
            Some(Target::HarmonicAmplitude(0)) => Some("amplitude"),
            _ => None,
        };
        let x = Axis::new("omega", self.sweep.from.min(self.sweep.to), self.sweep.from.max(self.sweep.to), MAP_COLUMNS)
            .expect("omega is a parameter");
        // An axis the map can take (an integer parameter's 30 values between 1 and 8 are
        // not whole numbers, say), else the mean force.
        let valid = |y: &Axis| MapSpec::new(x.clone(), y.clone()).validate(&self.model).is_ok();
        let y = selected
            .and_then(|key| y_axis(&self.model, key, MAP_ROWS))
            .filter(valid)
            .or_else(|| y_axis(&self.model, "mean_force", MAP_ROWS).filter(valid))
            .unwrap_or_else(|| {
                // No mean force to span: up to the excitation's amplitude.
                let top = self.model.harmonics.iter().map(|h| h.amplitude.abs()).fold(0.0, f64::max);
                let top = if top > 0.0 { top } else { 1.0 };
                Axis::new("mean_force", 0.0, top, MAP_ROWS).expect("mean_force is a parameter")
            });
        let mut view = MapView { spec: MapSpec::new(x, y), measure: Measure::Regime, cursor: (0, 0), stopped: None };
        view.cursor = self.cell_near(&view.spec);
        view
    }

    /// The grid cell nearest the current parameters.
    fn cell_near(&self, spec: &MapSpec) -> (usize, usize) {
        let near = |axis: &Axis| axis.nearest(self.model.get(&axis.key).unwrap_or(axis.from));
        (near(&spec.x), near(&spec.y))
    }

    /// Moves the cursor by whole cells, stopping at the edges.
    pub(super) fn move_cursor(&mut self, dx: i64, dy: i64) {
        if let Some(map) = &mut self.map {
            map.cursor = super::moved_cursor(map.cursor, (dx, dy), (map.spec.x.points, map.spec.y.points));
        }
    }

    /// Puts the cursor on a cell (the mouse).
    pub(super) fn place_cursor(&mut self, column: usize, row: usize) {
        if let Some(map) = &mut self.map {
            map.cursor = (column.min(map.spec.x.points - 1), row.min(map.spec.y.points - 1));
        }
    }

    /// The next or previous measure.
    pub(super) fn cycle_measure(&mut self, sign: i32) {
        if let Some(map) = &mut self.map {
            map.measure = super::next_in(&MAP_MEASURES, map.measure, sign > 0);
            let name = map.measure.name();
            self.message(format!("the map shows {name}"));
        }
    }

    /// The cursor's (x, y) values.
    pub fn cursor_values(&self) -> Option<(f64, f64)> {
        let map = self.map.as_ref()?;
        Some((map.spec.x.values()[map.cursor.0], map.spec.y.values()[map.cursor.1]))
    }

    /// ⏎: the main view at the cursor's cell (w and the y parameter set to its values).
    pub(super) fn go_to_cell(&mut self) {
        let Some(map) = self.map.clone() else { return };
        let Some((x, y)) = self.cursor_values() else { return };
        let (xk, yk) = (map.spec.x.key.clone(), map.spec.y.key.clone());
        let set = |m: &mut Model| m.set(&yk, y).and_then(|()| m.set(&xk, x)).map_err(|e| e.to_string());
        // Refused values (inside the corners the map checked, a model that does not hold)
        // say why, and the view stays.
        let mut next = self.model.clone();
        if let Err(e) = set(&mut next).and_then(|()| next.validate().map_err(|e| e.to_string())) {
            self.status.error = Some(format!("the cell cannot be taken: {e}"));
            self.status.error_lane = None;
            return;
        }
        self.edit_model(set);
        self.rebuild_sliders();
        self.view = View::Main;
        // The cell's own orbit: its state at t = 0 is where the view starts, so the main view
        // shows the orbit the map found there (not the one reached from rest).
        let state = self.map_cell(map.cursor.0, map.cursor.1).and_then(|c| c.steady.as_ref().ok()).map(|p| p.state);
        let from = match state {
            Some(s) => {
                self.initial = s;
                format!(", from its orbit's state ({}, {})", format_number(s[0]), format_number(s[1]))
            }
            None => ", from the previous start (the cell has no orbit)".to_string(),
        };
        let symbol = |key: &str| display_symbol(parameter(key).map_or(key, |p| p.symbol)).to_string();
        self.message(format!(
            "the cell {} = {}, {} = {} of the map{from}",
            symbol(&xk),
            format_number(x),
            symbol(&yk),
            format_number(y)
        ));
    }

    /// `=`: type the axes.
    pub(super) fn ask_axes(&mut self) {
        if let Some(map) = &self.map {
            self.popup = Some(Popup::MapAxes { text: map.axes_text() });
        }
    }

    /// The axes typed as `X Y`, each KEY=FROM:TO:POINTS; refused with the reason where the
    /// map could not be computed, the old map kept.
    pub(super) fn set_axes(&mut self, text: &str) {
        let Some(map) = self.map.clone() else { return };
        let parsed = typed_axes(text, &map.axes_text(), &Axis::parse);
        let spec = parsed.map(|(x, y)| MapSpec { x, y, ..map.spec.clone() });
        match spec.and_then(|spec| spec.validate(&self.model).map(|()| spec)) {
            Ok(spec) => {
                let mut next = MapView { spec, stopped: None, ..map };
                next.cursor = self.cell_near(&next.spec);
                self.map = Some(next);
            }
            // The whole reason, in the error box: a status line would cut the allowed range.
            Err(e) => {
                self.status.error = Some(format!("map axes kept: {e}"));
                self.status.error_lane = None;
            }
        }
    }

    /// Esc: stops a map under way (its rows so far stay), else back to the main view.
    pub(super) fn close_map(&mut self) {
        if !self.stop_map() {
            self.view = View::Main;
        }
    }

    /// Stops the map under way, if one is (in its view or behind another); true if it did.
    pub(super) fn stop_map(&mut self) -> bool {
        use crate::tui::jobs::{Lane, Request};
        if self.busy(Lane::Map) && matches!(self.lane_request(Lane::Map), Some(Request::Thresholds(..))) {
            self.show_thresholds = false;
            self.message("threshold curves stopped (b asks for them again)");
            return true;
        }
        let running = self.busy(Lane::Map) && matches!(self.lane_request(Lane::Map), Some(Request::ParameterMap(..)));
        if running {
            let key = self.map_key();
            if let Some(map) = &mut self.map {
                map.stopped = key;
            }
            self.message("map stopped: its rows stay, and m (twice in its view) goes on from there");
        }
        running
    }

    /// The cell of the map at (column, row), where computed.
    pub fn map_cell(&self, column: usize, row: usize) -> Option<&MapCell> {
        self.map_rows()?.iter().find(|r| r.index == row)?.cells.get(column)
    }
}
