//! The application state. No drawing and no solving: what the view needs is asked of the
//! lanes by `jobs` (in `results`), keyed by the inputs. Keys are in `input`, the mouse in
//! `mouse`, slider and list edits in `edit`.

mod branch;
mod cache;
mod edit;
mod input;
mod map;
mod mouse;
mod results;
mod scales;

pub use branch::event_word;
pub use cache::Cache;
pub use input::{cursor_step, moved_cursor, next_in};
pub use map::{spanning_range, typed_axes, MapView};
pub use results::{LaneState, Results};

use super::jobs::Lane;
use super::sliders::{self, Group, Slider, Values};
use super::theme::Theme;
use backlash::methods::{self, Settings, METHODS};
use backlash::preset::{self, Preset, SweepRange, UserPreset};
use backlash::train::file::TrainPreset;
use backlash::{Model, State};
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Time response, spectrum, frequency response and phase plane of the selected method.
    Main,
    /// Every method side by side, at w and over the sweep range.
    Compare,
    /// The Poincare section of the exact flow from the initial state.
    Poincare,
    /// The bifurcation diagram over the sweep range.
    Bifurcation,
    /// The gear pair itself: fs(d) with its fits, k(t) and e(t).
    Gear,
    /// The steady state over w and a second parameter, as a heat map.
    Map,
}

impl View {
    /// The name where room is short.
    pub fn short(self) -> &'static str {
        match self {
            View::Main => "main",
            View::Compare => "compare",
            View::Poincare => "Poincaré",
            View::Bifurcation => "bifurc.",
            View::Gear => "gear",
            View::Map => "map",
        }
    }

    /// The name in the tab row, with the key that toggles it.
    pub fn title(self) -> &'static str {
        match self {
            View::Main => "main",
            View::Compare => "compare (c)",
            View::Poincare => "Poincaré (x)",
            View::Bifurcation => "bifurcation (b)",
            View::Gear => "gear pair (g)",
            View::Map => "map (m)",
        }
    }
}

/// An entry of the preset picker: a preset, or a user file that failed with its error.
#[derive(Debug, Clone)]
pub struct PickerEntry {
    pub name: String,
    pub description: String,
    pub preset: Option<Preset>,
    /// A train preset: picking it opens the train's view.
    pub train: Option<Box<TrainPreset>>,
    pub error: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Popup {
    /// Every key; the first line shown.
    Help {
        scroll: usize,
    },
    Presets {
        selected: usize,
    },
    /// Typing a value for the focused slider; `fresh` while the text is the value it was
    /// opened with, selected: the first character typed replaces it.
    Input {
        text: String,
        fresh: bool,
    },
    /// A message or error in full, wrapped (`E`).
    Message {
        text: String,
    },
    /// Typing a name to save the parameters as a preset.
    SaveAs {
        text: String,
    },
    /// A preset of this name exists: overwrite it?
    Overwrite {
        name: String,
    },
    /// Typing an item to add to a group (a harmonic, a stage, a term).
    Add {
        group: Group,
        text: String,
    },
    /// The attractor finder: its progress, then the attractors found.
    Attractors {
        selected: usize,
    },
    /// Typing the map's two axes.
    MapAxes {
        text: String,
    },
    /// Reset every parameter to the preset?
    ConfirmReset,
    /// The y scales of the view's charts, chart `selected` of [`App::charts`] chosen.
    Scales {
        selected: usize,
    },
    /// Typing the bounds of chart `selected`'s y scale.
    ScaleBounds {
        selected: usize,
        text: String,
    },
}

/// What the status line says.
#[derive(Debug, Clone, Default)]
pub struct Status {
    pub error: Option<String>,
    /// The lane whose work failed (its next result clears the error).
    pub error_lane: Option<Lane>,
    pub message: Option<String>,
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
    /// What `e` runs: writes the files of the app's results and names them (the export
    /// module's, given here so that the app never imports what reads it).
    pub exporter: Exporter,
}

/// Writes the export files of an app's results and returns their paths.
pub type Exporter = fn(&App) -> anyhow::Result<Vec<String>>;

pub struct App {
    exporter: Exporter,
    preset: Preset,
    model: Model,
    sweep: SweepRange,
    settings: Vec<Settings>,
    method: usize,
    /// (d0, v0): where the time response and the steady-state search start.
    initial: State,
    /// The clearance is edited as b+ and b- apart.
    asymmetric: bool,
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
    /// The y scales set on charts (`y`), by chart.
    y_scales: crate::tui::scales::YScales,
    results: Results,
    status: Status,
    picker: Vec<PickerEntry>,
    quit: bool,
    user_presets: Option<PathBuf>,
    export_dir: PathBuf,
    /// The last message or refusal the status line showed, for `E`.
    last_notice: Option<String>,
    /// A mouse drag on a slider's bar, or on a chart's frequency axis.
    dragging: Option<mouse::Drag>,
    /// The parameter map, once its view was opened (for the loaded preset).
    map: Option<MapView>,
    /// The map view draws its window's threshold curves.
    show_thresholds: bool,
    /// Methods (registry order) whose curves the compare view hides.
    hidden_curves: Vec<bool>,
    /// The frequency chart shows the exact branch instead of the sweeps.
    show_branch: bool,
    /// A train preset picked: the session opens its view.
    train: Option<Box<TrainPreset>>,
}

impl App {
    pub fn new(setup: Setup) -> App {
        let settings: Vec<Settings> = METHODS.iter().filter_map(|m| methods::default_settings(m.name).ok()).collect();
        let mut app = App {
            exporter: setup.exporter,
            model: setup.preset.model.clone(),
            sweep: setup.preset.sweep,
            preset: setup.preset.clone(),
            sliders: Vec::new(),
            settings,
            method: 0,
            initial: [0.0, 0.0],
            asymmetric: false,
            focus: 0,
            view: View::Main,
            popup: None,
            themes: setup.themes,
            theme: setup.theme,
            hold_scale: false,
            scale_epoch: 0,
            y_scales: Default::default(),
            results: Results::default(),
            status: Status::default(),
            picker: Vec::new(),
            quit: false,
            user_presets: setup.user_presets,
            export_dir: setup.export_dir,
            dragging: None,
            last_notice: None,
            map: None,
            hidden_curves: vec![false; METHODS.len()],
            show_thresholds: false,
            show_branch: false,
            train: None,
        };
        app.load_preset(setup.preset);
        app.status.message = None;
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
    /// The settings of method i (registry order).
    pub fn settings_of(&self, i: usize) -> &Settings {
        &self.settings[i]
    }
    pub fn initial(&self) -> State {
        self.initial
    }
    pub fn sliders(&self) -> &[Slider] {
        &self.sliders
    }
    /// What the sliders read.
    pub fn values(&self) -> Values<'_> {
        Values {
            model: &self.model,
            sweep: &self.sweep,
            settings: &self.settings[self.method],
            initial: self.initial,
            asymmetric: self.asymmetric,
        }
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
    pub fn status(&self) -> &Status {
        &self.status
    }
    pub fn picker(&self) -> &[PickerEntry] {
        &self.picker
    }
    pub fn user_presets(&self) -> Option<&PathBuf> {
        self.user_presets.as_ref()
    }
    #[cfg(test)]
    pub fn set_export_dir(&mut self, dir: PathBuf) {
        self.export_dir = dir;
    }

    pub fn export_dir(&self) -> &PathBuf {
        &self.export_dir
    }
    /// The train preset picked, once: the session opens its view.
    pub fn take_train(&mut self) -> Option<Box<TrainPreset>> {
        self.train.take()
    }
    /// The themes and the one in use (for the view the session opens next).
    pub fn themes(&self) -> (&[Theme], usize) {
        (&self.themes, self.theme)
    }

    /// The user asked to quit.
    pub fn quitting(&self) -> bool {
        self.quit
    }

    /// The map view draws the threshold curves of its window.
    pub fn thresholds_shown(&self) -> bool {
        self.show_thresholds
    }

    /// Method i's curves are hidden in the compare view.
    pub fn curve_hidden(&self, i: usize) -> bool {
        self.hidden_curves.get(i).copied().unwrap_or(false)
    }

    /// Shows or hides method i's curves in the compare view.
    pub fn toggle_curve(&mut self, i: usize) {
        let Some(hidden) = self.hidden_curves.get_mut(i) else { return };
        *hidden = !*hidden;
        let word = if *hidden { "hidden" } else { "shown" };
        let name = METHODS[i].name;
        let tail = if self.view == View::Compare { "" } else { " (in the compare view, c)" };
        self.message(format!("{name} curves {word}{tail}"));
    }

    /// Replaces the sweep range (as its three sliders would).
    pub fn set_sweep(&mut self, sweep: SweepRange) {
        self.sweep = sweep;
    }

    /// Sets a setting of the selected method (`render --opt`).
    pub fn set_option(&mut self, key: &str, text: &str) -> backlash::Result<()> {
        self.settings[self.method].set(key, text)?;
        self.rebuild_sliders();
        Ok(())
    }

    /// Starts the next computations from (d0, v0).
    pub fn set_initial(&mut self, initial: State) {
        self.initial = initial;
    }

    /// A message for the status line.
    pub fn on_notice(&mut self, text: String) {
        self.message(text);
    }

    /// `E`: the error shown, else the last message, in full.
    pub fn open_message(&mut self) {
        match self.status.error.clone().or_else(|| self.last_notice.clone()) {
            Some(text) => self.popup = Some(Popup::Message { text }),
            None => self.message("no message to show"),
        }
    }

    /// Timings blanked, so frames do not depend on the machine's speed (snapshots).
    #[cfg(test)]
    pub fn blank_timings(&mut self) {
        self.results.blank_timings();
    }

    fn rebuild_sliders(&mut self) {
        let focused = self.sliders.get(self.focus).map(|s| s.target.clone());
        self.sliders = sliders::build(&self.values());
        // The focus stays on what it was on, where that row is still there.
        if let Some(i) = focused.and_then(|t| self.sliders.iter().position(|s| s.target == t)) {
            self.focus = i;
        }
        self.focus = self.focus.min(self.sliders.len().saturating_sub(1));
    }

    fn message(&mut self, text: impl Into<String>) {
        let text = text.into();
        self.last_notice = Some(text.clone());
        self.status.message = Some(text);
    }

    pub fn select_method(&mut self, index: usize) {
        if index < self.settings.len() && index != self.method {
            self.method = index;
            self.rebuild_sliders();
        }
    }

    pub fn set_view(&mut self, view: View) {
        if view == View::Map && self.map.is_none() {
            self.map = Some(self.new_map());
        }
        self.view = view;
    }

    /// Opens the help popup (also `backlash render --view help`).
    pub fn open_help(&mut self) {
        self.popup = Some(Popup::Help { scroll: 0 });
    }

    /// The parameters, sweep and (where it has one) the method of a preset; rest as the start.
    pub fn load_preset(&mut self, preset: Preset) {
        self.model = preset.model.clone();
        self.sweep = preset.sweep;
        self.initial = preset.initial_state();
        self.asymmetric = self.model.drive_clearance != self.model.back_clearance;
        let mut note = String::new();
        if let Some(saved) = &preset.method {
            match saved.settings() {
                Ok(settings) => {
                    if let Some(i) = self.settings.iter().position(|s| s.method == settings.method) {
                        self.settings[i] = settings;
                        self.method = i;
                        note = format!(" with {}", saved.name);
                    }
                }
                Err(e) => note = format!(" (its method is not used: {e})"),
            }
        }
        self.message(format!("loaded preset {}{note}", preset.name));
        self.preset = preset;
        self.rebuild_sliders();
        self.scale_epoch += 1;
        self.y_scales.clear();
        // A map of the new parameters' own ranges.
        self.map = (self.view == View::Map).then(|| self.new_map());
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
                train: None,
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
                        train: None,
                        error: None,
                    }
                }
                // A train file of the user's folder opens the train's view.
                Err(e) => match backlash::train::file::find(&path.display().to_string(), None) {
                    Ok(Some(train)) => PickerEntry {
                        name: train.name.clone(),
                        description: format!("gear train: {} ({})", train.description, path.display()),
                        preset: None,
                        train: Some(Box::new(train)),
                        error: None,
                    },
                    Ok(None) => PickerEntry {
                        name: file,
                        description: String::new(),
                        preset: None,
                        train: None,
                        error: Some(e.to_string()),
                    },
                    Err(train_error) => PickerEntry {
                        name: file,
                        description: String::new(),
                        preset: None,
                        train: None,
                        error: Some(train_error.to_string()),
                    },
                },
            });
        }
        let users: Vec<String> = entries.iter().filter(|e| e.train.is_some()).map(|e| e.name.clone()).collect();
        for train in backlash::train::file::built_in().into_iter().filter(|t| !users.contains(&t.name)) {
            entries.push(PickerEntry {
                name: train.name.clone(),
                description: format!("gear train: {}", train.description),
                preset: None,
                train: Some(Box::new(train)),
                error: None,
            });
        }
        self.picker = entries;
        self.popup = Some(Popup::Presets { selected: 0 });
    }

    /// The file a preset name is saved to, or why it cannot be.
    fn preset_path(&self, name: &str) -> Result<PathBuf, String> {
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-') {
            return Err("a preset name is letters, digits, _ and - only".into());
        }
        let Some(dir) = &self.user_presets else { return Err("no user folder (set HOME or XDG_CONFIG_HOME)".into()) };
        Ok(dir.join(format!("{name}.toml")))
    }

    /// The current parameters, sweep, method and settings as a preset.
    pub fn as_preset(&self, name: &str) -> Preset {
        Preset {
            name: name.to_string(),
            description: format!("saved from backlash (was {})", self.preset.name),
            model: self.model.clone(),
            sweep: self.sweep,
            method: Some(preset::PresetMethod::of(&self.settings[self.method])),
            initial: (self.initial != [0.0, 0.0]).then_some(preset::Initial { d: self.initial[0], v: self.initial[1] }),
        }
    }

    /// `s` then a name: saves, or asks first where the file exists.
    fn save_as(&mut self, name: &str) {
        match self.preset_path(name) {
            Err(e) => self.message(e),
            Ok(path) if path.exists() => self.popup = Some(Popup::Overwrite { name: name.trim().to_string() }),
            Ok(_) => self.write_preset(name),
        }
    }

    fn write_preset(&mut self, name: &str) {
        let path = match self.preset_path(name) {
            Ok(p) => p,
            Err(e) => return self.message(e),
        };
        // The user's preset folder is the program's own: made on the first save, and said so.
        let folder = path.parent().filter(|dir| !dir.exists()).map(std::path::Path::to_path_buf);
        if let Some(dir) = &folder {
            if let Err(e) = std::fs::create_dir_all(dir) {
                self.status.error = Some(format!("cannot make the preset folder {}: {e}", dir.display()));
                return;
            }
        }
        let written = preset::to_toml(&self.as_preset(name.trim()))
            .map_err(anyhow::Error::from)
            .and_then(|text| crate::files::write_atomic(&path, text.as_bytes()));
        match written {
            Ok(()) => {
                // An earlier save's error is no longer true (a lane's error stays until its
                // next result).
                if self.status.error_lane.is_none() {
                    self.status.error = None;
                }
                let made = folder.map(|dir| format!(" (made the folder {})", dir.display())).unwrap_or_default();
                self.message(format!("saved {}{made}", path.display()))
            }
            Err(e) => self.status.error = Some(crate::one_line(&e)),
        }
    }

    /// The theme of this name, where there is one (tests and `render`).
    #[cfg(test)]
    pub fn set_theme(&mut self, name: &str) {
        if let Some(i) = self.themes.iter().position(|t| t.name == name) {
            self.theme = i;
        }
    }

    fn cycle_theme(&mut self) {
        self.theme = (self.theme + 1) % self.themes.len();
        self.message(format!("theme {}", self.themes[self.theme].name));
    }
}
