//! The view of a gear train: its scalars as rows (per gear, mesh and shaft, or per matrix
//! entry and clearance), every u_j(t) of its steady state, the frequency response, phase
//! plane and measures of the clearance chosen with `u`, and each fs_j (`g`). The worker runs
//! the same library calls as `backlash steady` and `sweep` on a train preset; results are
//! stored under the train they were computed for, so one for other parameters is never
//! shown as current.

mod export;
mod input;
mod map;
#[cfg(test)]
mod map_tests;
mod panels;
pub mod render;
mod scales;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod views_tests;

use super::app::{Cache, LaneState, Status};
use super::jobs::train::{TrainBranchKey, TrainCurveKey, TrainMain, TrainPointKey};
use super::jobs::{Lane, Msg, Payload, Request};
use super::theme::Theme;
use backlash::preset::Preset;
use backlash::train::branch::{TrainBranch, TrainBranchRow, TrainEvent};
use backlash::train::file::TrainPreset;
use backlash::train::parameters::TrainParameter;
use backlash::train::steady::{SweepRow, TrainSolver, METHODS};
use std::path::PathBuf;
use std::time::Duration;

/// A row of the parameter panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Row {
    /// A scalar of the train.
    Parameter(TrainParameter),
    SweepFrom,
    SweepTo,
    SweepPoints,
}

impl Row {
    /// Its section, name and symbol.
    pub fn labels(&self) -> (&str, &str, &str) {
        match self {
            Row::Parameter(p) => (&p.section, &p.name, &p.symbol),
            Row::SweepFrom => ("sweep", "sweep from", "ω0"),
            Row::SweepTo => ("sweep", "sweep to", "ω1"),
            Row::SweepPoints => ("sweep", "sweep points", "n"),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainView {
    /// Every u_j(t), the chosen clearance's frequency response and phase plane.
    Main,
    /// Each clearance's fs_j(u) with where the motion goes.
    Gear,
    /// Every method at w and over the sweep range.
    Compare,
    /// The exact flow's Poincaré section from rest, or from the chosen attractor's basin.
    Poincare,
    /// The bifurcation diagram over the sweep range.
    Bifurcation,
    /// The steady state over w and a second scalar.
    Map,
}

#[derive(Debug, Clone, PartialEq)]
pub enum TrainPopup {
    Help {
        scroll: usize,
    },
    Presets {
        selected: usize,
    },
    /// Typing a value for the focused row; `fresh` while the text is the one it opened with.
    Input {
        text: String,
        fresh: bool,
    },
    Message {
        text: String,
    },
    /// The attractor finder: its progress, then the attractors, `selected` highlighted.
    Attractors {
        selected: usize,
    },
    /// Typing the name to save the train as.
    SaveAs {
        text: String,
    },
    /// Typing the map's axes.
    MapAxes {
        text: String,
    },
    /// A preset of this name exists in the user's folder: overwrite it?
    Overwrite {
        name: String,
    },
    /// The y scales of the view's charts, chart `selected` of [`TrainApp::charts`] chosen.
    Scales {
        selected: usize,
    },
    /// Typing the bounds of chart `selected`'s y scale.
    ScaleBounds {
        selected: usize,
        text: String,
    },
}

/// A preset of the picker: a train's or a gear pair's.
#[derive(Debug, Clone)]
pub enum Entry {
    Train(Box<TrainPreset>),
    Pair(Box<Preset>),
}

impl Entry {
    pub fn name(&self) -> &str {
        match self {
            Entry::Train(p) => &p.name,
            Entry::Pair(p) => &p.name,
        }
    }
    pub fn description(&self) -> String {
        match self {
            Entry::Train(p) => format!("gear train: {}", p.description),
            Entry::Pair(p) => p.description.clone(),
        }
    }
}

/// The sweep a chart shows.
#[derive(Debug, Clone, Copy)]
pub struct SweepShown<'a> {
    pub rows: &'a [SweepRow],
    /// Why there is no sweep.
    pub error: Option<&'a str>,
    /// For the current parameters.
    pub current: bool,
    /// Every row (else the rows so far of the sweep under way).
    pub complete: bool,
}

/// The exact branch a chart shows.
#[derive(Debug, Clone, Copy)]
pub struct BranchShown<'a> {
    pub rows: &'a [TrainBranchRow],
    pub events: &'a [TrainEvent],
    /// Why it ended, once whole.
    pub end: Option<&'a str>,
    /// Why there is none.
    pub error: Option<&'a str>,
    /// For the current parameters.
    pub current: bool,
}

/// What the session should open instead of this view (a gear pair's preset, picked here).
#[derive(Debug, Clone)]
pub enum Switch {
    Pair(Box<Preset>),
}

/// The lanes a train's view uses.
const LANES: [Lane; 4] = [Lane::Point, Lane::Curve, Lane::Map, Lane::Attractors];

#[derive(Clone)]
pub struct TrainApp {
    loaded: TrainPreset,
    preset: TrainPreset,
    rows: Vec<Row>,
    focus: usize,
    /// The clearance measured (0-based).
    clearance: usize,
    /// The method the steady state and the sweep are computed with (the branch is exact).
    solver: TrainSolver,
    /// Where the steady state's search starts, (q, q') at t = 0: rest where None, else the
    /// basin of an attractor chosen in the finder.
    start: Option<Vec<f64>>,
    view: TrainView,
    popup: Option<TrainPopup>,
    themes: Vec<Theme>,
    theme: usize,
    lanes: [LaneState; 4],
    mains: Cache<TrainPointKey, (Result<TrainMain, String>, Duration)>,
    last_main: Option<TrainPointKey>,
    sweeps: Cache<TrainCurveKey, Result<Vec<SweepRow>, String>>,
    last_sweep: Option<TrainCurveKey>,
    /// The rows so far of the sweep under way.
    streamed: Option<(TrainCurveKey, Vec<SweepRow>)>,
    /// The frequency chart shows the exact branch instead of the sweeps.
    show_branch: bool,
    branches: Cache<TrainBranchKey, Result<TrainBranch, String>>,
    last_branch: Option<TrainBranchKey>,
    /// The rows so far of the branch under way.
    streamed_branch: Option<(TrainBranchKey, Vec<TrainBranchRow>)>,
    /// The compare, Poincaré, bifurcation, attractor and map views' results.
    panels: panels::Panels,
    /// The map view's grid, measure and cursor, once opened.
    map: Option<map::TrainMapView>,
    status: Status,
    picker: Vec<Entry>,
    switch: Option<Switch>,
    quit: bool,
    /// The y scales set on charts (`y`), by chart.
    y_scales: crate::tui::scales::YScales,
    user_presets: Option<PathBuf>,
    /// Timings are not shown (snapshots).
    timings_blank: bool,
    /// Where `e` writes its files.
    export_dir: PathBuf,
}

impl TrainApp {
    pub fn new(preset: TrainPreset, themes: Vec<Theme>, theme: usize, user_presets: Option<PathBuf>) -> TrainApp {
        let mut app = TrainApp {
            loaded: preset.clone(),
            preset: preset.clone(),
            rows: Vec::new(),
            focus: 0,
            clearance: 0,
            solver: TrainSolver::default(),
            start: None,
            view: TrainView::Main,
            popup: None,
            themes,
            theme,
            lanes: Default::default(),
            mains: Cache::new(8),
            last_main: None,
            // The compare view's three methods, for two sets of parameters.
            sweeps: Cache::new(6),
            last_sweep: None,
            streamed: None,
            show_branch: false,
            branches: Cache::new(4),
            last_branch: None,
            streamed_branch: None,
            panels: Default::default(),
            map: None,
            status: Status::default(),
            picker: Vec::new(),
            switch: None,
            quit: false,
            y_scales: Default::default(),
            user_presets,
            timings_blank: false,
            export_dir: std::env::current_dir().unwrap_or_else(|_| ".".into()),
        };
        app.load(preset);
        app
    }

    /// Loads a train preset (the view, theme and results held stay).
    pub fn load(&mut self, preset: TrainPreset) {
        self.loaded = preset.clone();
        self.preset = preset;
        self.rows = rows_of(&self.preset);
        self.focus = 0;
        self.clearance = 0;
        self.start = None;
        // Its keys are another train's, its values other values.
        self.map = None;
        self.y_scales.clear();
        self.status = Status { message: Some(format!("loaded {}", self.preset.name)), ..Status::default() };
    }

    // What the drawing reads.

    pub fn theme(&self) -> &Theme {
        &self.themes[self.theme.min(self.themes.len().saturating_sub(1))]
    }
    pub fn preset(&self) -> &TrainPreset {
        &self.preset
    }
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }
    pub fn focus(&self) -> usize {
        self.focus
    }
    pub fn clearance(&self) -> usize {
        self.clearance
    }
    pub fn view(&self) -> TrainView {
        self.view
    }
    pub fn popup(&self) -> Option<&TrainPopup> {
        self.popup.as_ref()
    }
    pub fn status(&self) -> &Status {
        &self.status
    }
    pub fn picker(&self) -> &[Entry] {
        &self.picker
    }
    pub fn quitting(&self) -> bool {
        self.quit
    }
    /// The fs(u) view, and back.
    pub fn toggle_gear(&mut self) {
        self.toggle_view(TrainView::Gear);
    }
    pub fn open_help(&mut self) {
        self.popup = Some(TrainPopup::Help { scroll: 0 });
    }
    /// Timings and the loading message dropped, so frames do not depend on the machine's
    /// speed (snapshots, `render`).
    pub fn blank_timings(&mut self) {
        for (_, (_, took)) in self.mains.iter_mut() {
            *took = Duration::ZERO;
        }
        for c in self.panels.compare.iter_mut().flat_map(|(_, rows)| rows.iter_mut()) {
            c.seconds = 0.0;
        }
        self.timings_blank = true;
    }

    /// A notice for the status line (skipped theme files).
    pub fn on_notice(&mut self, text: String) {
        self.status.message = Some(text);
    }

    /// What the session should open instead, once asked.
    pub fn take_switch(&mut self) -> Option<Switch> {
        self.switch.take()
    }
    /// The themes and the one in use (for a session that opens another view).
    pub fn themes(&self) -> (&[Theme], usize) {
        (&self.themes, self.theme)
    }

    /// The number a row shows.
    pub fn value(&self, row: &Row) -> Option<f64> {
        match row {
            Row::Parameter(p) => self.preset.get(&p.key).ok(),
            Row::SweepFrom => Some(self.preset.sweep.from),
            Row::SweepTo => Some(self.preset.sweep.to),
            Row::SweepPoints => Some(self.preset.sweep.points as f64),
        }
    }

    /// u_j's name: its coordinate's where w_j picks one coordinate, else `u_j`.
    pub fn clearance_name(&self, j: usize) -> String {
        let train = &self.preset.train;
        let Some(c) = train.clearances.get(j) else { return format!("u{}", j + 1) };
        let ones: Vec<usize> = (0..c.direction.len()).filter(|&i| c.direction[i] != 0.0).collect();
        match ones.as_slice() {
            [i] if c.direction[*i] == 1.0 => train.names[*i].clone(),
            _ => format!("clearance {}", j + 1),
        }
    }

    fn point_key(&self) -> TrainPointKey {
        TrainPointKey { train: self.preset.train.clone(), solver: self.solver.clone(), start: self.start.clone() }
    }
    fn curve_key(&self) -> TrainCurveKey {
        TrainCurveKey::new(&self.preset.train, self.preset.sweep, &self.solver)
    }

    /// The method's name (`exact`, `integration`, `hbm`).
    pub fn method(&self) -> &'static str {
        self.solver.method.name()
    }

    /// Chooses the registry's method `index` (0-based, as the keys 1-5 count): one that takes
    /// trains with its default settings; the others say in the status line why not.
    pub fn select_method(&mut self, index: usize) {
        let Some(info) = backlash::methods::METHODS.get(index) else { return };
        match TrainSolver::named(info.name, &[]) {
            Ok(solver) => {
                self.solver = solver;
                self.status.message = Some(format!("method: {}", info.title));
            }
            Err(_) => {
                self.status.message = Some(format!(
                    "{}: a one-coordinate method; a train takes {}",
                    info.title,
                    backlash::train::steady::method_list()
                ))
            }
        }
    }

    /// The next (or previous) method that takes trains.
    pub fn cycle_method(&mut self, forward: bool) {
        let n = METHODS.len();
        let here = METHODS.iter().position(|m| *m == self.method()).unwrap_or(0);
        let next = METHODS[(here + if forward { 1 } else { n - 1 }) % n];
        let index = backlash::methods::METHODS.iter().position(|i| i.name == next).unwrap_or(0);
        self.select_method(index);
    }

    /// The point result shown, and whether it is for the current parameters.
    pub fn main(&self) -> Option<(&Result<TrainMain, String>, bool)> {
        let key = self.point_key();
        if let Some((found, _)) = self.mains.get(&key) {
            return Some((found, true));
        }
        self.last_main.as_ref().and_then(|k| self.mains.get(k)).map(|(found, _)| (found, false))
    }

    /// The sweep shown: the whole one for the current parameters, else the rows so far of
    /// the one under way for them, else the last one (for other parameters).
    pub fn sweep(&self) -> Option<SweepShown<'_>> {
        let key = self.curve_key();
        fn whole(found: &Result<Vec<SweepRow>, String>, current: bool) -> SweepShown<'_> {
            match found {
                Ok(rows) => SweepShown { rows, error: None, current, complete: true },
                Err(e) => SweepShown { rows: &[], error: Some(e.as_str()), current, complete: true },
            }
        }
        if let Some(found) = self.sweeps.get(&key) {
            return Some(whole(found, true));
        }
        if let Some((_, rows)) = self.streamed.as_ref().filter(|(k, rows)| *k == key && !rows.is_empty()) {
            return Some(SweepShown { rows, error: None, current: true, complete: false });
        }
        self.last_sweep.as_ref().and_then(|k| self.sweeps.get(k)).map(|found| whole(found, false))
    }

    /// The frequency chart shows the exact branch.
    pub fn branch_shown(&self) -> bool {
        self.show_branch
    }

    /// The exact branch the chart shows: the whole one for the current parameters, else the
    /// rows so far of the one under way, else the last one (for other parameters).
    pub fn exact_branch(&self) -> Option<BranchShown<'_>> {
        fn whole(found: &Result<TrainBranch, String>, current: bool) -> BranchShown<'_> {
            match found {
                Ok(b) => {
                    let end = b.ends.first().map(String::as_str);
                    BranchShown { rows: &b.rows, events: &b.events, end, error: None, current }
                }
                Err(e) => BranchShown { rows: &[], events: &[], end: None, error: Some(e), current },
            }
        }
        let key = TrainBranchKey::new(&self.preset);
        if let Some(found) = self.branches.get(&key) {
            return Some(whole(found, true));
        }
        if let Some((_, rows)) = self.streamed_branch.as_ref().filter(|(k, rows)| *k == key && !rows.is_empty()) {
            return Some(BranchShown { rows, events: &[], end: None, error: None, current: true });
        }
        self.last_branch.as_ref().and_then(|k| self.branches.get(k)).map(|found| whole(found, false))
    }

    /// The whole branch for the current parameters, with its key.
    fn held_branch(&self) -> Option<(TrainBranchKey, &Result<TrainBranch, String>)> {
        let key = TrainBranchKey::new(&self.preset);
        let found = self.branches.get(&key)?;
        Some((key, found))
    }

    /// Where `e` writes (tests).
    #[cfg(test)]
    pub fn set_export_dir(&mut self, dir: PathBuf) {
        self.export_dir = dir;
    }

    /// The frequency chart: the exact branch, or the sweeps.
    pub fn toggle_branch(&mut self) {
        self.show_branch = !self.show_branch;
        self.status.message = Some(
            if self.show_branch { "the exact branch over the sweep range" } else { "the sweeps, up and down" }.into(),
        );
    }

    pub fn busy(&self, lane: Lane) -> bool {
        self.lane(lane).is_some_and(|l| l.busy)
    }
    pub fn progress(&self, lane: Lane) -> Option<(usize, usize)> {
        self.lane(lane).and_then(|l| l.progress)
    }
    fn lane_request(&self, lane: Lane) -> Option<&Request> {
        self.lane(lane).and_then(|l| l.request.as_ref())
    }
    fn lane(&self, lane: Lane) -> Option<&LaneState> {
        LANES.iter().position(|l| *l == lane).map(|i| &self.lanes[i])
    }

    /// Applies a worker message; false when it is for an older ticket.
    pub fn on_message(&mut self, msg: Msg) -> bool {
        let Some(i) = LANES.iter().position(|l| *l == msg.lane) else { return false };
        if msg.ticket != self.lanes[i].ticket {
            return false;
        }
        match msg.payload {
            Payload::TrainMain(key, found) => {
                if let Err(e) = found.as_ref() {
                    self.status.error = Some(e.clone());
                    self.status.error_lane = Some(msg.lane);
                } else if self.status.error_lane == Some(msg.lane) {
                    self.status.error = None;
                }
                self.mains.insert(key.clone(), (*found, msg.elapsed));
                self.last_main = Some(key);
                self.lanes[i].busy = false;
            }
            Payload::TrainBranchRow(row) => {
                if let Some((_, rows)) = &mut self.streamed_branch {
                    rows.push(*row);
                }
            }
            Payload::TrainBranch(key, found) => {
                match found.as_ref() {
                    Err(e) => {
                        self.status.error = Some(format!("exact branch: {e}"));
                        self.status.error_lane = Some(msg.lane);
                    }
                    Ok(b) => {
                        self.status.message =
                            Some(format!("exact branch: {} points, {}", b.rows.len(), b.ends.join("; ")))
                    }
                }
                self.streamed_branch = None;
                self.branches.insert(key.clone(), *found);
                self.last_branch = Some(key);
                self.lanes[i].busy = false;
            }
            Payload::TrainSweepRow(row) => {
                if let Some((_, rows)) = &mut self.streamed {
                    rows.push(*row);
                }
            }
            Payload::TrainSweep(key, found) => {
                // One of the compare view's sweeps: the lane is busy until all are done, and
                // the main view's last sweep stays its own method's.
                let single = matches!(self.lanes[i].request, Some(Request::TrainSweep(_)));
                if key.solver == self.solver {
                    self.last_sweep = Some(key.clone());
                }
                if single {
                    self.streamed = None;
                    self.lanes[i].busy = false;
                }
                self.sweeps.insert(key, *found);
            }
            Payload::TrainAttractors(key, found) => {
                if let Err(e) = found.as_ref() {
                    self.status.error = Some(format!("attractors: {e}"));
                    self.status.error_lane = Some(msg.lane);
                }
                self.panels.attractors = Some((key, *found));
                if let Some(TrainPopup::Attractors { selected }) = &mut self.popup {
                    *selected = 0;
                }
                self.lanes[i].busy = false;
            }
            Payload::TrainCompare(key, rows) => {
                self.panels.compare = Some((key, rows));
                self.lanes[i].busy = false;
            }
            Payload::TrainColumn(column) => {
                if let Some(Request::TrainDiagram(key)) = &self.lanes[i].request {
                    panels::receive(&mut self.panels.diagram, key, [*column]);
                }
            }
            Payload::TrainSectionPoints(points) => {
                if let Some(Request::TrainSection(key)) = &self.lanes[i].request {
                    panels::receive(&mut self.panels.section, key, points);
                }
            }
            Payload::TrainMapRow(row) => self.on_map_row(*row),
            Payload::TrainThresholds(key, found) => {
                if let Err(e) = found.as_ref() {
                    self.status.error = Some(format!("threshold curves: {e}"));
                    self.status.error_lane = Some(msg.lane);
                }
                self.panels.thresholds = Some((*key, *found));
                self.lanes[i].busy = false;
            }
            Payload::Done => {
                if msg.lane == Lane::Map {
                    match &self.lanes[i].request {
                        Some(Request::TrainDiagram(key)) => panels::finish(&mut self.panels.diagram, key),
                        Some(Request::TrainSection(key)) => panels::finish(&mut self.panels.section, key),
                        Some(Request::TrainMap(..)) => self.on_map_done(),
                        _ => {}
                    }
                }
                self.lanes[i].busy = false;
            }
            Payload::Progress(done, total) => self.lanes[i].progress = Some((done, total)),
            Payload::Failed(e) => {
                self.status.error = Some(e);
                self.status.error_lane = Some(msg.lane);
                self.lanes[i].busy = false;
            }
            _ => {}
        }
        true
    }

    /// How long the point result took, where it is current (none where timings are blank).
    pub fn elapsed(&self) -> Option<Duration> {
        self.mains.get(&self.point_key()).map(|(_, d)| *d).filter(|_| !self.timings_blank)
    }
}

/// The rows of a preset: its scalars, then the sweep range.
fn rows_of(preset: &TrainPreset) -> Vec<Row> {
    let mut rows: Vec<Row> = preset.parameters().into_iter().map(Row::Parameter).collect();
    rows.extend([Row::SweepFrom, Row::SweepTo, Row::SweepPoints]);
    rows
}
