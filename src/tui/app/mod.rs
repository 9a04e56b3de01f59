//! The application state. No drawing and no solving: parameter changes raise `pending`, and
//! the loop turns that into a job for the worker. Keys and the mouse are in `input`.

mod input;

use super::jobs::{Job, JobKind, MainResult, Msg, Payload};
use super::sliders::{self, Scale, Slider, Target};
use super::theme::Theme;
use backlash::compare::Comparison;
use backlash::methods::{self, Settings, Value, METHODS};
use backlash::preset::{self, Preset, SweepRange, UserPreset};
use backlash::response::{FrequencyResponse, SweepPoint};
use backlash::Model;
use std::path::PathBuf;
use std::time::Duration;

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

/// Where things start: the preset, the themes, and the user's folders.
pub struct Setup {
    pub preset: Preset,
    pub themes: Vec<Theme>,
    pub theme: usize,
    /// The user's preset folder (None: nowhere to save).
    pub user_presets: Option<PathBuf>,
    /// Where `e` writes its files.
    pub export_dir: PathBuf,
}

pub struct App {
    preset: Preset,
    model: Model,
    sweep: SweepRange,
    settings: Vec<Settings>,
    method: usize,
    sliders: Vec<Slider>,
    focus: usize,
    view: View,
    popup: Option<Popup>,
    themes: Vec<Theme>,
    theme: usize,
    /// Keep the chart scales while sliders move.
    hold_scale: bool,
    /// Raised when held scales must be forgotten (a new preset).
    scale_epoch: u64,
    generation: u64,
    main: Option<MainResult>,
    sweep_points: Vec<SweepPoint>,
    response: Option<FrequencyResponse>,
    compare: Option<Vec<Comparison>>,
    status: Status,
    picker: Vec<PickerEntry>,
    quit: bool,
    pending: bool,
    user_presets: Option<PathBuf>,
    export_dir: PathBuf,
    dragging: bool,
}

impl App {
    pub fn new(setup: Setup) -> App {
        let settings: Vec<Settings> = METHODS.iter().filter_map(|m| methods::default_settings(m.name).ok()).collect();
        let mut app = App {
            model: setup.preset.model.clone(),
            sweep: setup.preset.sweep,
            preset: setup.preset,
            sliders: Vec::new(),
            settings,
            method: 0,
            focus: 0,
            view: View::Main,
            popup: None,
            themes: setup.themes,
            theme: setup.theme,
            hold_scale: false,
            scale_epoch: 0,
            generation: 0,
            main: None,
            sweep_points: Vec::new(),
            response: None,
            compare: None,
            status: Status::default(),
            picker: Vec::new(),
            quit: false,
            pending: true,
            user_presets: setup.user_presets,
            export_dir: setup.export_dir,
            dragging: false,
        };
        app.rebuild_sliders();
        app
    }

    // What the drawing reads.

    pub fn theme(&self) -> &Theme {
        &self.themes[self.theme]
    }
    pub fn preset(&self) -> &Preset {
        &self.preset
    }
    pub fn model(&self) -> &Model {
        &self.model
    }
    pub fn sweep(&self) -> &SweepRange {
        &self.sweep
    }
    pub fn method(&self) -> usize {
        self.method
    }
    pub fn method_settings(&self) -> &Settings {
        &self.settings[self.method]
    }
    pub fn sliders(&self) -> &[Slider] {
        &self.sliders
    }
    pub fn focus(&self) -> usize {
        self.focus
    }
    pub fn view(&self) -> View {
        self.view
    }
    pub fn popup(&self) -> Option<&Popup> {
        self.popup.as_ref()
    }
    pub fn hold_scale(&self) -> bool {
        self.hold_scale
    }
    pub fn scale_epoch(&self) -> u64 {
        self.scale_epoch
    }
    pub fn main_result(&self) -> Option<&MainResult> {
        self.main.as_ref()
    }
    pub fn sweep_points(&self) -> &[SweepPoint] {
        &self.sweep_points
    }
    pub fn response(&self) -> Option<&FrequencyResponse> {
        self.response.as_ref()
    }
    pub fn comparison(&self) -> Option<&[Comparison]> {
        self.compare.as_deref()
    }
    pub fn status(&self) -> &Status {
        &self.status
    }
    pub fn picker(&self) -> &[PickerEntry] {
        &self.picker
    }
    pub fn user_presets(&self) -> Option<&PathBuf> {
        self.user_presets.as_ref()
    }
    pub fn export_dir(&self) -> &PathBuf {
        &self.export_dir
    }
    /// The user asked to quit.
    pub fn quitting(&self) -> bool {
        self.quit
    }
    /// Parameters changed since the last job.
    pub fn pending(&self) -> bool {
        self.pending
    }

    /// Replaces the sweep range (as its three sliders would).
    pub fn set_sweep(&mut self, sweep: SweepRange) {
        if sweep != self.sweep {
            self.sweep = sweep;
            self.changed();
        }
    }

    /// A message for the status line.
    pub fn on_notice(&mut self, text: String) {
        self.status.message = Some(text);
    }

    /// Timings blanked, so frames do not depend on the machine's speed (snapshots).
    #[cfg(test)]
    pub fn blank_timings(&mut self) {
        if let Some((_, took)) = &mut self.status.ran {
            *took = Duration::ZERO;
        }
        if let Some(rows) = &mut self.compare {
            rows.iter_mut().for_each(|r| r.seconds = 0.0);
        }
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
            Target::Model(key) => self.model.set(key, clamped),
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
                    let current = self.settings[self.method].get(key).map(|v| v.to_string()).unwrap_or_default();
                    let i = words.iter().position(|w| *w == current).unwrap_or(0) as i32;
                    let next = words[(i + steps.signum()).rem_euclid(words.len() as i32) as usize];
                    if self.settings[self.method].set(key, next).is_ok() {
                        self.changed();
                    }
                }
            }
            Scale::List => {
                if let Target::Setting(key) = slider.target {
                    let Ok(Value::IntList(list)) = self.settings[self.method].get(key).cloned() else { return };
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
        // `auto` is how the panel shows 0 of such a setting, so it may be typed back.
        let number = if slider.zero_is_auto && text.trim() == "auto" { Ok(0.0) } else { text.trim().parse::<f64>() };
        match number {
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

    pub fn set_view(&mut self, view: View) {
        if view != self.view {
            self.view = view;
            self.changed();
        }
    }

    /// Opens the help popup (also `backlash render --view help`).
    pub fn open_help(&mut self) {
        self.popup = Some(Popup::Help);
    }

    pub fn load_preset(&mut self, preset: Preset) {
        self.model = preset.model.clone();
        self.sweep = preset.sweep;
        self.message(format!("loaded preset {}", preset.name));
        self.preset = preset;
        self.rebuild_sliders();
        self.scale_epoch += 1;
        self.changed();
    }

    /// Opens the preset picker over the built-in and the user's presets; a user preset with a
    /// built-in's name overrides it, and the picker says so.
    pub fn open_presets(&mut self) {
        let users: Vec<UserPreset> = self.user_presets.as_deref().map(preset::user_presets).unwrap_or_default();
        let overriding: Vec<String> =
            users.iter().filter_map(|u| u.preset.as_ref().ok().map(|p| p.name.clone())).collect();
        let mut entries: Vec<PickerEntry> = preset::built_in()
            .into_iter()
            .filter(|p| !overriding.contains(&p.name))
            .map(|p| PickerEntry {
                name: p.name.clone(),
                description: p.description.clone(),
                preset: Some(p),
                error: None,
            })
            .collect();
        let built_in = preset::built_in_names();
        for UserPreset { path, preset } in users {
            let file = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            entries.push(match preset {
                Ok(p) => {
                    let note = if built_in.contains(&p.name.as_str()) { "; overrides the built-in" } else { "" };
                    PickerEntry {
                        name: p.name.clone(),
                        description: format!("{} ({}{note})", p.description, path.display()),
                        preset: Some(p),
                        error: None,
                    }
                }
                Err(e) => {
                    PickerEntry { name: file, description: String::new(), preset: None, error: Some(e.to_string()) }
                }
            });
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
            // The method and its settings go with the parameters.
            method: Some(preset::PresetMethod::of(&self.settings[self.method])),
        };
        let written = preset::to_toml(&preset)
            .map_err(anyhow::Error::from)
            .and_then(|text| crate::files::write_atomic(&path, text.as_bytes()));
        match written {
            Ok(()) => self.message(format!("saved {}", path.display())),
            Err(e) => self.status.error = Some(crate::one_line(&e)),
        }
    }

    fn cycle_theme(&mut self) {
        self.theme = (self.theme + 1) % self.themes.len();
        self.message(format!("theme {}", self.themes[self.theme].name));
    }
}
