//! The view of a gear train: its scalars as rows (per gear, mesh and shaft, or per matrix
//! entry and clearance), every u_j(t) of its steady state, the frequency response, phase
//! plane and measures of the clearance chosen with `u`, and each fs_j (`g`). The worker runs
//! the same library calls as `backlash steady` and `sweep` on a train preset; results are
//! stored under the train they were computed for, so one for other parameters is never
//! shown as current.

pub mod render;
#[cfg(test)]
mod tests;

use super::app::{Cache, Status};
use super::jobs::train::{TrainCurveKey, TrainMain, TrainPointKey};
use super::jobs::{Job, Lane, Msg, Payload, Request};
use super::keymap::{self, Action, Trigger};
use super::theme::Theme;
use backlash::preset::{Preset, SweepRange};
use backlash::train::file::{Form, TrainPreset};
use backlash::train::parameters::{Kind, Parameter};
use backlash::train::steady::SweepRow;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind};
use std::path::PathBuf;
use std::time::Duration;

/// A row of the parameter panel.
#[derive(Debug, Clone, PartialEq)]
pub enum Row {
    /// A scalar of the train.
    Parameter(Parameter),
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

/// What the session should open instead of this view (a gear pair's preset, picked here).
#[derive(Debug, Clone)]
pub enum Switch {
    Pair(Box<Preset>),
}

#[derive(Debug, Clone, Default)]
struct LaneState {
    ticket: u64,
    request: Option<Request>,
    busy: bool,
    progress: Option<(usize, usize)>,
}

/// The lanes a train's view uses.
const LANES: [Lane; 2] = [Lane::Point, Lane::Curve];

#[derive(Clone)]
pub struct TrainApp {
    loaded: TrainPreset,
    preset: TrainPreset,
    rows: Vec<Row>,
    focus: usize,
    /// The clearance measured (0-based).
    clearance: usize,
    view: TrainView,
    popup: Option<TrainPopup>,
    themes: Vec<Theme>,
    theme: usize,
    lanes: [LaneState; 2],
    mains: Cache<TrainPointKey, (Result<TrainMain, String>, Duration)>,
    last_main: Option<TrainPointKey>,
    sweeps: Cache<TrainCurveKey, Result<Vec<SweepRow>, String>>,
    last_sweep: Option<TrainCurveKey>,
    /// The rows so far of the sweep under way.
    streamed: Option<(TrainCurveKey, Vec<SweepRow>)>,
    status: Status,
    picker: Vec<Entry>,
    switch: Option<Switch>,
    quit: bool,
    user_presets: Option<PathBuf>,
    /// Timings are not shown (snapshots).
    timings_blank: bool,
}

impl TrainApp {
    pub fn new(preset: TrainPreset, themes: Vec<Theme>, theme: usize, user_presets: Option<PathBuf>) -> TrainApp {
        let mut app = TrainApp {
            loaded: preset.clone(),
            preset: preset.clone(),
            rows: Vec::new(),
            focus: 0,
            clearance: 0,
            view: TrainView::Main,
            popup: None,
            themes,
            theme,
            lanes: Default::default(),
            mains: Cache::new(8),
            last_main: None,
            sweeps: Cache::new(4),
            last_sweep: None,
            streamed: None,
            status: Status::default(),
            picker: Vec::new(),
            switch: None,
            quit: false,
            user_presets,
            timings_blank: false,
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
        self.view = if self.view == TrainView::Gear { TrainView::Main } else { TrainView::Gear };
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
        TrainPointKey { train: self.preset.train.clone() }
    }
    fn curve_key(&self) -> TrainCurveKey {
        TrainCurveKey::new(&self.preset.train, self.preset.sweep)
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

    pub fn busy(&self, lane: Lane) -> bool {
        self.lane(lane).is_some_and(|l| l.busy)
    }
    pub fn progress(&self, lane: Lane) -> Option<(usize, usize)> {
        self.lane(lane).and_then(|l| l.progress)
    }
    fn lane(&self, lane: Lane) -> Option<&LaneState> {
        LANES.iter().position(|l| *l == lane).map(|i| &self.lanes[i])
    }

    /// The jobs to submit now: each lane's wanted request unless held or asked already.
    pub fn jobs(&mut self) -> Vec<Job> {
        // The sweep only where a chart shows it.
        let sweep = (self.view == TrainView::Main).then(|| Request::TrainSweep(self.curve_key()));
        let wanted = [Some(Request::TrainMain(self.point_key())), sweep];
        let mut out = Vec::new();
        for ((lane, state), want) in LANES.iter().zip(&mut self.lanes).zip(wanted) {
            let Some(want) = want else { continue };
            if state.request.as_ref() == Some(&want) {
                continue;
            }
            let held = match &want {
                Request::TrainMain(k) => self.mains.get(k).is_some(),
                Request::TrainSweep(k) => self.sweeps.get(k).is_some(),
                _ => false,
            };
            state.request = Some(want.clone());
            if held && !state.busy {
                continue;
            }
            state.ticket += 1;
            state.busy = !held;
            state.progress = None;
            if let (Request::TrainSweep(k), false) = (&want, held) {
                self.streamed = Some((k.clone(), Vec::new()));
            }
            out.push(Job { lane: *lane, ticket: state.ticket, request: (!held).then_some(want) });
        }
        out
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
            Payload::TrainSweepRow(row) => {
                if let Some((_, rows)) = &mut self.streamed {
                    rows.push(*row);
                }
            }
            Payload::TrainSweep(key, found) => {
                self.streamed = None;
                self.sweeps.insert(key.clone(), *found);
                self.last_sweep = Some(key);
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

    // Keys.

    /// The keymap of whatever has the keys now.
    pub fn keymap(&self) -> &'static [keymap::Binding] {
        match &self.popup {
            None => keymap::TRAIN,
            Some(TrainPopup::Help { .. }) => keymap::HELP,
            Some(TrainPopup::Presets { .. }) => keymap::PICKER,
            Some(TrainPopup::Input { .. }) => keymap::INPUT,
            Some(TrainPopup::Message { .. }) => keymap::MESSAGE,
        }
    }

    pub fn on_key(&mut self, key: KeyEvent) {
        if key.kind == KeyEventKind::Release {
            return;
        }
        let found = keymap::lookup(self.keymap(), &key).map(|(b, t)| (b.action, t));
        match self.popup.clone() {
            None => {
                self.status.message = None;
                match found {
                    Some((action, trigger)) => self.main_action(action, trigger),
                    // A key of a gear pair's view: say it does not work here, rather than nothing.
                    None => {
                        if let Some((binding, _)) = keymap::lookup(keymap::MAIN, &key) {
                            self.status.message =
                                Some(format!("{}: not in a gear train's view yet ({})", binding.keys, binding.words));
                        }
                    }
                }
            }
            Some(popup) => self.popup_key(popup, found, &key),
        }
    }

    fn main_action(&mut self, action: Action, trigger: Trigger) {
        let forward = keymap::forward(trigger);
        let last = self.rows.len().saturating_sub(1);
        match action {
            Action::Quit => self.quit = true,
            Action::Select if forward => self.focus = if self.focus >= last { 0 } else { self.focus + 1 },
            Action::Select => self.focus = self.focus.checked_sub(1).unwrap_or(last),
            Action::Page if forward => self.focus = (self.focus + 5).min(last),
            Action::Page => self.focus = self.focus.saturating_sub(5),
            Action::Jump => self.focus = if forward { last } else { 0 },
            Action::Step => self.step(if forward { 1 } else { -1 }),
            Action::StepCoarse => self.step(if forward { 10 } else { -10 }),
            Action::Type => {
                let text = self.rows.get(self.focus).and_then(|r| self.value(r)).map(input_text).unwrap_or_default();
                self.popup = Some(TrainPopup::Input { text, fresh: true });
            }
            Action::Clearance => {
                let n = self.preset.train.clearances.len().max(1);
                self.clearance = (self.clearance + if forward { 1 } else { n - 1 }) % n;
                self.status.message =
                    Some(format!("measuring u{} ({}) of {n}", self.clearance + 1, self.clearance_name(self.clearance)));
            }
            Action::Gear => self.toggle_gear(),
            Action::Presets => self.open_presets(),
            Action::Reset => {
                let loaded = self.loaded.clone();
                self.load(loaded);
            }
            Action::Theme => {
                self.theme = (self.theme + 1) % self.themes.len().max(1);
                self.status.message = Some(format!("theme {}", self.theme().name));
            }
            Action::Message => {
                let text = self.status.error.clone().or_else(|| self.status.message.clone());
                self.popup = Some(TrainPopup::Message { text: text.unwrap_or_else(|| "no message".into()) });
            }
            Action::Help => self.open_help(),
            Action::Close => self.status.error = None,
            _ => {}
        }
    }

    fn popup_key(&mut self, popup: TrainPopup, found: Option<(Action, Trigger)>, key: &KeyEvent) {
        let action = found.map(|(a, _)| a);
        let forward = found.is_some_and(|(_, t)| keymap::forward(t));
        if action == Some(Action::Quit) {
            self.quit = true;
            return;
        }
        match popup {
            TrainPopup::Help { scroll } => match action {
                Some(Action::Close) => self.popup = None,
                Some(Action::Select) => {
                    let scroll = if forward { scroll + 1 } else { scroll.saturating_sub(1) };
                    self.popup = Some(TrainPopup::Help { scroll: scroll.min(keymap::TRAIN.len()) });
                }
                Some(Action::Page) => {
                    let scroll = if forward { scroll + 10 } else { scroll.saturating_sub(10) };
                    self.popup = Some(TrainPopup::Help { scroll: scroll.min(keymap::TRAIN.len()) });
                }
                _ => {}
            },
            TrainPopup::Message { .. } => {
                if action == Some(Action::Close) {
                    self.popup = None;
                }
            }
            TrainPopup::Presets { selected } => {
                let last = self.picker.len().saturating_sub(1);
                match action {
                    Some(Action::Close) => self.popup = None,
                    Some(Action::Select) => {
                        let next = if forward { (selected + 1).min(last) } else { selected.saturating_sub(1) };
                        self.popup = Some(TrainPopup::Presets { selected: next });
                    }
                    Some(Action::Jump) => {
                        self.popup = Some(TrainPopup::Presets { selected: if forward { last } else { 0 } })
                    }
                    Some(Action::Accept) => {
                        self.popup = None;
                        match self.picker.get(selected).cloned() {
                            Some(Entry::Train(p)) => self.load(*p),
                            Some(Entry::Pair(p)) => self.switch = Some(Switch::Pair(p)),
                            None => {}
                        }
                    }
                    _ => {}
                }
            }
            TrainPopup::Input { mut text, fresh } => match action {
                Some(Action::Close) => self.popup = None,
                Some(Action::Accept) => {
                    self.popup = None;
                    self.type_value(&text);
                }
                Some(Action::Erase) => {
                    text.pop();
                    self.popup = Some(TrainPopup::Input { text, fresh: false });
                }
                Some(Action::EraseAll) => self.popup = Some(TrainPopup::Input { text: String::new(), fresh: false }),
                _ => {
                    if let KeyCode::Char(c) = key.code {
                        if fresh {
                            text.clear();
                        }
                        text.push(c);
                        self.popup = Some(TrainPopup::Input { text, fresh: false });
                    }
                }
            },
        }
    }

    /// The picker: the train presets, then the gear pairs' (a pair opens the pair's view).
    pub fn open_presets(&mut self) {
        let dir = self.user_presets.as_deref();
        let mut entries: Vec<Entry> = Vec::new();
        for name in backlash::train::file::built_in_names() {
            if let Ok(Some(p)) = backlash::train::file::find(name, dir) {
                entries.push(Entry::Train(Box::new(p)));
            }
        }
        entries.extend(backlash::preset::built_in().into_iter().map(|p| Entry::Pair(Box::new(p))));
        let selected = entries.iter().position(|e| e.name() == self.preset.name).unwrap_or(0);
        self.picker = entries;
        self.popup = Some(TrainPopup::Presets { selected });
    }

    /// Steps the focused row: a positive scalar by factors of 10^(1/20) (10^(1/2) coarse), the
    /// others by a hundredth of their size (a tenth coarse), stopping at zero where they
    /// cannot go below it.
    fn step(&mut self, steps: i32) {
        let Some(row) = self.rows.get(self.focus).cloned() else { return };
        let Some(current) = self.value(&row) else { return };
        let next = match &row {
            Row::SweepPoints => current + steps as f64,
            Row::SweepFrom | Row::SweepTo => current * 10f64.powf(steps as f64 / 20.0),
            Row::Parameter(p) => match p.kind {
                Kind::Positive => current * 10f64.powf(steps as f64 / 20.0),
                Kind::Phase => current + steps as f64 * std::f64::consts::PI / 36.0,
                Kind::Signed | Kind::NonNegative => {
                    let step = nice_step(p.scale);
                    let next = ((current / step).round() + steps as f64) * step;
                    if p.kind == Kind::NonNegative && next < 0.0 {
                        0.0
                    } else {
                        next
                    }
                }
            },
        };
        self.set_value(&row, next);
    }

    fn type_value(&mut self, text: &str) {
        let Some(row) = self.rows.get(self.focus).cloned() else { return };
        match text.trim().parse::<f64>() {
            Ok(x) => self.set_value(&row, x),
            Err(_) => self.status.error = Some(format!("`{}` is not a number", text.trim())),
        }
    }

    /// Sets a row's value, refused (with the library's reason) where it means nothing.
    fn set_value(&mut self, row: &Row, value: f64) {
        let refused = match row {
            Row::Parameter(p) => self.preset.set(&p.key, value).err().map(|e| e.to_string()),
            Row::SweepFrom | Row::SweepTo | Row::SweepPoints => {
                let mut sweep: SweepRange = self.preset.sweep;
                match row {
                    Row::SweepFrom => sweep.from = value,
                    Row::SweepTo => sweep.to = value,
                    _ => sweep.points = value.round().max(0.0) as usize,
                }
                let fine = sweep.from > 0.0 && sweep.to > 0.0 && sweep.from.is_finite() && sweep.to.is_finite();
                if !fine || (value.fract() != 0.0 && *row == Row::SweepPoints) {
                    Some(format!("sweep range {value}: from and to > 0 and finite, points a whole number >= 2"))
                } else if !(2..=100_000).contains(&sweep.points) {
                    Some(format!("sweep points {value}: from 2 to 100000"))
                } else {
                    self.preset.sweep = sweep;
                    None
                }
            }
        };
        match refused {
            Some(e) => self.status.error = Some(e),
            None => {
                self.status.error = None;
                // The builder's form may change the rows (a side set apart from half_backlash).
                if matches!(self.preset.form, Form::Built(_)) {
                    let rows = rows_of(&self.preset);
                    if rows.len() != self.rows.len() {
                        self.rows = rows;
                        self.focus = self.focus.min(self.rows.len().saturating_sub(1));
                    }
                }
            }
        }
    }
}

/// The rows of a preset: its scalars, then the sweep range.
fn rows_of(preset: &TrainPreset) -> Vec<Row> {
    let mut rows: Vec<Row> = preset.parameters().into_iter().map(Row::Parameter).collect();
    rows.extend([Row::SweepFrom, Row::SweepTo, Row::SweepPoints]);
    rows
}

/// A step of about a hundredth of `scale`: 1, 2 or 5 times a power of ten.
fn nice_step(scale: f64) -> f64 {
    let raw = scale.abs() / 100.0;
    if !(raw > 0.0 && raw.is_finite()) {
        return 0.01;
    }
    let power = 10f64.powf(raw.log10().floor());
    let mantissa = raw / power;
    power
        * if mantissa < 2.0 {
            1.0
        } else if mantissa < 5.0 {
            2.0
        } else {
            5.0
        }
}

/// A value as the input box opens with it: every digit it has.
fn input_text(x: f64) -> String {
    format!("{x}")
}
