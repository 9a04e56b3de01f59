//! The application state and what keys and the mouse do to it. No drawing and no solving:
//! parameter changes raise `pending`, and the loop turns that into a job for the worker.

use super::jobs::{Job, JobKind, MainResult, Msg, Payload};
use super::sliders::{self, Scale, Slider, Target};
use super::theme::Theme;
use backlash::compare::Comparison;
use backlash::methods::{self, Settings, Value, METHODS};
use backlash::preset::{self, Preset, SweepRange, UserPreset};
use backlash::sweep::{FrequencyResponse, SweepPoint};
use backlash::Model;
use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::Rect;
use std::path::PathBuf;
use std::time::Duration;

/// Chart scales kept while sliders move: chart name to (x bounds, y bounds).
pub type HeldScales = std::cell::RefCell<std::collections::HashMap<&'static str, ([f64; 2], [f64; 2])>>;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    Main,
    Compare,
}

/// An entry of the preset picker: a preset, or a user file that failed with its error.
#[derive(Debug, Clone)]
pub struct PickerEntry {
    pub name: String,
    pub description: String,
    pub preset: Option<Preset>,
    pub error: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Popup {
    Help,
    Presets {
        selected: usize,
    },
    /// Typing a value for the focused slider.
    Input {
        text: String,
    },
    /// Typing a name to save the parameters as a preset.
    SaveAs {
        text: String,
    },
}

/// What the status line says.
#[derive(Debug, Clone, Default)]
pub struct Status {
    pub ran: Option<(String, Duration)>,
    pub progress: Option<(usize, usize)>,
    pub error: Option<String>,
    pub message: Option<String>,
    pub computing: bool,
}

pub struct App {
    pub preset: Preset,
    pub model: Model,
    pub sweep: SweepRange,
    pub settings: Vec<Settings>,
    pub method: usize,
    pub sliders: Vec<Slider>,
    pub focus: usize,
    pub view: View,
    pub popup: Option<Popup>,
    pub themes: Vec<Theme>,
    pub theme: usize,
    /// Keep the chart scales while sliders move.
    pub hold_scale: bool,
    pub held: HeldScales,
    pub generation: u64,
    pub main: Option<MainResult>,
    pub sweep_points: Vec<SweepPoint>,
    pub response: Option<FrequencyResponse>,
    pub compare: Option<Vec<Comparison>>,
    pub status: Status,
    pub picker: Vec<PickerEntry>,
    pub quit: bool,
    pub pending: bool,
    /// Where the parameter rows were drawn (for the mouse): rows, and the bar's columns.
    pub panel_rows: std::cell::Cell<Rect>,
    pub panel_scroll: std::cell::Cell<usize>,
    pub user_presets: Option<PathBuf>,
    pub export_dir: PathBuf,
    dragging: bool,
}

impl App {
    pub fn new(preset: Preset, themes: Vec<Theme>, theme: usize) -> App {
        let settings: Vec<Settings> =
            METHODS.iter().map(|m| methods::default_settings(m.name).expect("registered")).collect();
        let mut app = App {
            model: preset.model.clone(),
            sweep: preset.sweep,
            preset,
            sliders: Vec::new(),
            settings,
            method: 0,
            focus: 0,
            view: View::Main,
            popup: None,
            themes,
            theme,
            hold_scale: false,
            held: Default::default(),
            generation: 0,
            main: None,
            sweep_points: Vec::new(),
            response: None,
            compare: None,
            status: Status::default(),
            picker: Vec::new(),
            quit: false,
            pending: true,
            panel_rows: Default::default(),
            panel_scroll: Default::default(),
            user_presets: preset::user_dir(),
            export_dir: std::env::current_dir().unwrap_or_else(|_| PathBuf::from(".")),
            dragging: false,
        };
        app.rebuild_sliders();
        app
    }

    pub fn theme(&self) -> &Theme {
        &self.themes[self.theme]
    }

    pub fn method_settings(&self) -> &Settings {
        &self.settings[self.method]
    }

    fn rebuild_sliders(&mut self) {
        self.sliders = sliders::build(&self.model, &self.settings[self.method]);
        self.focus = self.focus.min(self.sliders.len().saturating_sub(1));
    }

    /// The job for the current parameters, with a new generation: older results become stale.
    pub fn job(&mut self) -> Job {
        self.generation += 1;
        self.pending = false;
        self.status.computing = true;
        self.status.progress = None;
        self.sweep_points.clear();
        self.response = None;
        let kind = if self.view == View::Compare { JobKind::Compare } else { JobKind::Main };
        Job {
            generation: self.generation,
            kind,
            model: self.model.clone(),
            settings: self.settings.clone(),
            selected: self.method,
            sweep: self.sweep,
        }
    }

    /// Applies a worker message; false (and nothing changes) when it is stale.
    pub fn on_message(&mut self, msg: Msg) -> bool {
        if msg.generation != self.generation {
            return false;
        }
        match msg.payload {
            Payload::Main(result) => {
                self.status.ran = Some((result.method.clone(), msg.elapsed));
                self.status.error = None;
                self.main = Some(*result);
            }
            Payload::SweepPoint(p) => self.sweep_points.push(p),
            Payload::Progress(done, total) => self.status.progress = Some((done, total)),
            Payload::Sweep(r) => {
                self.response = Some(r);
                self.status.computing = false;
                self.status.progress = None;
            }
            Payload::Compare(rows) => {
                self.status.ran = Some(("all methods".into(), msg.elapsed));
                self.compare = Some(rows);
                self.status.computing = false;
            }
            Payload::Failed(e) => {
                self.status.error = Some(e);
                self.status.computing = false;
            }
        }
        true
    }

    fn changed(&mut self) {
        self.pending = true;
        if !self.hold_scale {
            self.held.borrow_mut().clear();
        }
    }

    fn message(&mut self, text: impl Into<String>) {
        self.status.message = Some(text.into());
    }

    /// Sets the focused slider's value, enforcing its range with a message.
    fn set_number(&mut self, index: usize, value: f64) {
        let slider = self.sliders[index].clone();
        let clamped = value.clamp(slider.min, slider.max);
        if clamped != value {
            self.message(format!(
                "{} ({}) stays within {} .. {}",
                slider.name,
                slider.symbol,
                sliders::format_number(slider.min),
                sliders::format_number(slider.max)
            ));
        }
        let result = match &slider.target {
            Target::Model(key) => {
                let mut m = self.model.clone();
                m.set(key, clamped).map(|_| self.model = m)
            }
            Target::HarmonicAmplitude(i) => {
                self.model.harmonics[*i].amplitude = clamped;
                Ok(())
            }
            Target::HarmonicPhase(i) => {
                self.model.harmonics[*i].phase = clamped;
                Ok(())
            }
            Target::SweepFrom => {
                self.sweep.from = clamped.min(self.sweep.to - 0.01).max(slider.min);
                Ok(())
            }
            Target::SweepTo => {
                self.sweep.to = clamped.max(self.sweep.from + 0.01).min(slider.max);
                Ok(())
            }
            Target::SweepPoints => {
                self.sweep.points = clamped.round() as usize;
                Ok(())
            }
            Target::Setting(key) => {
                let v = if slider.scale == Scale::Integer {
                    Value::Int(clamped.round() as i64)
                } else {
                    Value::Float(clamped)
                };
                self.settings[self.method].set_value(key, v)
            }
        };
        match result {
            Ok(()) => self.changed(),
            Err(e) => self.message(e.to_string()),
        }
    }

    /// Moves the focused slider by `steps` (10 = coarse).
    fn adjust(&mut self, steps: i32) {
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        match &slider.scale {
            Scale::Choice(words) => {
                if let Target::Setting(key) = slider.target {
                    let current = self.settings[self.method].get(key).to_string();
                    let i = words.iter().position(|w| *w == current).unwrap_or(0) as i32;
                    let next = words[(i + steps.signum()).rem_euclid(words.len() as i32) as usize];
                    if self.settings[self.method].set(key, next).is_ok() {
                        self.changed();
                    }
                }
            }
            Scale::List => {
                if let Target::Setting(key) = slider.target {
                    let Value::IntList(list) = self.settings[self.method].get(key).clone() else { return };
                    let mut list = list;
                    let stride = if list.len() >= 2 { list[list.len() - 1] - list[list.len() - 2] } else { 1 };
                    if steps > 0 {
                        let next = list.last().copied().unwrap_or(0) + stride.max(1);
                        if next as f64 <= slider.max {
                            list.push(next);
                        }
                    } else if list.len() > 1 {
                        list.pop();
                    }
                    let text: Vec<String> = list.iter().map(|x| x.to_string()).collect();
                    match self.settings[self.method].set(key, &text.join(",")) {
                        Ok(()) => self.changed(),
                        Err(e) => self.message(e.to_string()),
                    }
                }
            }
            _ => {
                let current =
                    sliders::number(&slider, &self.model, &self.sweep, &self.settings[self.method]).unwrap_or(0.0);
                let next = sliders::stepped(&slider, current, steps);
                self.set_number(self.focus, next);
            }
        }
    }

    /// Applies typed text to the focused slider.
    fn apply_text(&mut self, text: &str) {
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        if let Target::Setting(key) = slider.target {
            if !slider.numeric() {
                match self.settings[self.method].set(key, text) {
                    Ok(()) => self.changed(),
                    Err(e) => self.message(e.to_string()),
                }
                return;
            }
        }
        match text.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => {
                if x < slider.min || x > slider.max {
                    self.message(format!(
                        "{} must be within {} .. {}; {} was not applied",
                        slider.symbol,
                        sliders::format_number(slider.min),
                        sliders::format_number(slider.max),
                        text.trim()
                    ));
                } else {
                    self.set_number(self.focus, x);
                }
            }
            _ => self.message(format!("`{}` is not a number", text.trim())),
        }
    }

    pub fn select_method(&mut self, index: usize) {
        if index < self.settings.len() && index != self.method {
            self.method = index;
            self.main = None;
            self.rebuild_sliders();
            self.changed();
        }
    }

    pub fn load_preset(&mut self, preset: Preset) {
        self.model = preset.model.clone();
        self.sweep = preset.sweep;
        self.message(format!("loaded preset {}", preset.name));
        self.preset = preset;
        self.rebuild_sliders();
        self.held.borrow_mut().clear();
        self.changed();
    }

    /// Opens the preset picker over the built-in and the user's presets.
    pub fn open_presets(&mut self) {
        let mut entries: Vec<PickerEntry> = preset::built_in()
            .into_iter()
            .map(|p| PickerEntry {
                name: p.name.clone(),
                description: p.description.clone(),
                preset: Some(p),
                error: None,
            })
            .collect();
        if let Some(dir) = &self.user_presets {
            for UserPreset { path, preset } in preset::user_presets(dir) {
                let file = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                entries.push(match preset {
                    Ok(p) => PickerEntry {
                        name: p.name.clone(),
                        description: format!("{} ({})", p.description, path.display()),
                        preset: Some(p),
                        error: None,
                    },
                    Err(e) => {
                        PickerEntry { name: file, description: String::new(), preset: None, error: Some(e.to_string()) }
                    }
                });
            }
        }
        self.picker = entries;
        self.popup = Some(Popup::Presets { selected: 0 });
    }

    fn save_as(&mut self, name: &str) {
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-') {
            self.message("a preset name is letters, digits, _ and - only");
            return;
        }
        let Some(dir) = &self.user_presets else {
            self.message("no user folder (set HOME or XDG_CONFIG_HOME)");
            return;
        };
        let path = dir.join(format!("{name}.toml"));
        let preset = Preset {
            name: name.to_string(),
            description: format!("saved from backlash (was {})", self.preset.name),
            model: self.model.clone(),
            sweep: self.sweep,
        };
        match preset::save(&preset, &path) {
            Ok(()) => self.message(format!("saved {}", path.display())),
            Err(e) => self.status.error = Some(e.to_string()),
        }
    }

    fn cycle_theme(&mut self) {
        self.theme = (self.theme + 1) % self.themes.len();
        self.message(format!("theme {}", self.themes[self.theme].name));
    }

    fn toggle_view(&mut self) {
        self.view = if self.view == View::Main { View::Compare } else { View::Main };
        self.changed();
    }

    pub fn on_key(&mut self, key: KeyEvent) {
        if key.kind == KeyEventKind::Release {
            return;
        }
        let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
        if ctrl && key.code == KeyCode::Char('c') {
            self.quit = true;
            return;
        }
        if let Some(popup) = self.popup.clone() {
            self.on_popup_key(popup, key);
            return;
        }
        self.status.message = None;
        let shift = key.modifiers.contains(KeyModifiers::SHIFT);
        let coarse = if shift || key.modifiers.contains(KeyModifiers::ALT) || ctrl { 10 } else { 1 };
        match key.code {
            KeyCode::Char('q') | KeyCode::Esc => self.quit = true,
            KeyCode::Up | KeyCode::Char('k') => {
                self.focus = self.focus.checked_sub(1).unwrap_or(self.sliders.len() - 1)
            }
            KeyCode::Down | KeyCode::Char('j') => self.focus = (self.focus + 1) % self.sliders.len(),
            KeyCode::PageUp => self.focus = self.focus.saturating_sub(5),
            KeyCode::PageDown => self.focus = (self.focus + 5).min(self.sliders.len() - 1),
            KeyCode::Home => self.focus = 0,
            KeyCode::End => self.focus = self.sliders.len() - 1,
            KeyCode::Left | KeyCode::Char('h') => self.adjust(-coarse),
            KeyCode::Right | KeyCode::Char('l') => self.adjust(coarse),
            KeyCode::Char('H') => self.adjust(-10),
            KeyCode::Char('L') => self.adjust(10),
            KeyCode::Enter | KeyCode::Char('=') => {
                let current = self
                    .sliders
                    .get(self.focus)
                    .map(|s| sliders::text(s, &self.model, &self.sweep, &self.settings[self.method]))
                    .unwrap_or_default();
                self.popup = Some(Popup::Input { text: current });
            }
            KeyCode::Char(c @ '1'..='9') => self.select_method(c as usize - '1' as usize),
            KeyCode::Tab => self.select_method((self.method + 1) % self.settings.len()),
            KeyCode::BackTab => self.select_method((self.method + self.settings.len() - 1) % self.settings.len()),
            KeyCode::Char('c') => self.toggle_view(),
            KeyCode::Char('p') => self.open_presets(),
            KeyCode::Char('s') => self.popup = Some(Popup::SaveAs { text: String::new() }),
            KeyCode::Char('t') => self.cycle_theme(),
            KeyCode::Char('a') => {
                self.hold_scale = !self.hold_scale;
                self.message(if self.hold_scale {
                    "scales held while sliders move (a to release)"
                } else {
                    "autoscale"
                });
                if !self.hold_scale {
                    self.held.borrow_mut().clear();
                }
            }
            KeyCode::Char('e') => match super::export::export(self) {
                Ok(files) => self.message(format!("exported {}", files.join(", "))),
                Err(e) => self.status.error = Some(e),
            },
            KeyCode::Char('r') => {
                let preset = self.preset.clone();
                self.load_preset(preset);
                self.message("parameters reset to the preset");
            }
            KeyCode::Char('?') => self.popup = Some(Popup::Help),
            _ => {}
        }
    }

    fn on_popup_key(&mut self, popup: Popup, key: KeyEvent) {
        match popup {
            Popup::Help => {
                if matches!(key.code, KeyCode::Esc | KeyCode::Char('?') | KeyCode::Char('q') | KeyCode::Enter) {
                    self.popup = None;
                }
            }
            Popup::Presets { selected } => match key.code {
                KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('p') => self.popup = None,
                KeyCode::Up | KeyCode::Char('k') => {
                    self.popup = Some(Popup::Presets { selected: selected.saturating_sub(1) })
                }
                KeyCode::Down | KeyCode::Char('j') => {
                    self.popup =
                        Some(Popup::Presets { selected: (selected + 1).min(self.picker.len().saturating_sub(1)) })
                }
                KeyCode::Enter => {
                    if let Some(entry) = self.picker.get(selected).cloned() {
                        match entry.preset {
                            Some(p) => {
                                self.popup = None;
                                self.load_preset(p);
                            }
                            None => self.message(format!(
                                "{} cannot be loaded: {}",
                                entry.name,
                                entry.error.unwrap_or_default()
                            )),
                        }
                    }
                }
                _ => {}
            },
            Popup::Input { mut text } | Popup::SaveAs { mut text } => {
                let saving = matches!(self.popup, Some(Popup::SaveAs { .. }));
                match key.code {
                    KeyCode::Esc => self.popup = None,
                    KeyCode::Enter => {
                        self.popup = None;
                        if saving {
                            self.save_as(&text);
                        } else {
                            self.apply_text(&text);
                        }
                    }
                    KeyCode::Backspace => {
                        text.pop();
                        self.popup = Some(if saving { Popup::SaveAs { text } } else { Popup::Input { text } });
                    }
                    KeyCode::Char(c) if !c.is_control() && text.len() < 64 => {
                        text.push(c);
                        self.popup = Some(if saving { Popup::SaveAs { text } } else { Popup::Input { text } });
                    }
                    _ => {}
                }
            }
        }
    }

    /// The slider under a screen row of the parameter panel, if any.
    fn slider_at(&self, row: u16) -> Option<usize> {
        let area = self.panel_rows.get();
        if row < area.y || row >= area.y + area.height {
            return None;
        }
        let index = self.panel_scroll.get() + (row - area.y) as usize;
        (index < self.sliders.len()).then_some(index)
    }

    pub fn on_mouse(&mut self, mouse: MouseEvent) {
        if self.popup.is_some() {
            return;
        }
        let area = self.panel_rows.get();
        let inside = mouse.column >= area.x && mouse.column < area.x + area.width;
        match mouse.kind {
            MouseEventKind::Down(MouseButton::Left) if inside => {
                if let Some(i) = self.slider_at(mouse.row) {
                    self.focus = i;
                    self.dragging = true;
                    self.drag_to(mouse.column);
                }
            }
            MouseEventKind::Drag(MouseButton::Left) if self.dragging => self.drag_to(mouse.column),
            MouseEventKind::Up(_) => self.dragging = false,
            MouseEventKind::ScrollUp | MouseEventKind::ScrollDown if inside => {
                if let Some(i) = self.slider_at(mouse.row) {
                    self.focus = i;
                    self.adjust(if mouse.kind == MouseEventKind::ScrollUp { 1 } else { -1 });
                }
            }
            _ => {}
        }
    }

    /// A press or drag on the bar (the last third of the row) sets the value by position.
    fn drag_to(&mut self, column: u16) {
        let (bar_start, bar_width) = super::render::params_bar_columns(self.panel_rows.get());
        if column < bar_start {
            return;
        }
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        if slider.numeric() {
            let fraction = (column - bar_start) as f64 / (bar_width.saturating_sub(1)).max(1) as f64;
            self.set_number(self.focus, sliders::at_fraction(&slider, fraction));
        }
    }
}
