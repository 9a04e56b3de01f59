//! What keys do in a train's view: looked up in the keymap of whatever has the keys (the
//! view, or the popup open), as in a gear pair's.

use super::{rows_of, Entry, Row, Switch, TrainApp, TrainPopup, TrainView};
use crate::tui::keymap::{self, Action, Trigger};
use backlash::preset::SweepRange;
use backlash::train::file::Form;
use backlash::train::parameters::ParameterKind;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind};

impl TrainApp {
    /// The keymap of whatever has the keys now.
    pub fn keymap(&self) -> &'static [keymap::Binding] {
        match &self.popup {
            None if self.view == TrainView::Map => keymap::TRAIN_MAP,
            None => keymap::TRAIN,
            Some(TrainPopup::Help { .. }) => keymap::HELP,
            Some(TrainPopup::Presets { .. }) => keymap::PICKER,
            Some(
                TrainPopup::Input { .. }
                | TrainPopup::SaveAs { .. }
                | TrainPopup::MapAxes { .. }
                | TrainPopup::ScaleBounds { .. },
            ) => keymap::INPUT,
            Some(TrainPopup::Scales { .. }) => keymap::SCALES,
            Some(TrainPopup::Overwrite { .. }) => keymap::CONFIRM,
            Some(TrainPopup::Message { .. }) => keymap::MESSAGE,
            Some(TrainPopup::Attractors { .. }) => keymap::ATTRACTORS,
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
                    Some((action, trigger)) if self.view == TrainView::Map => self.map_action(action, trigger, &key),
                    Some((action, trigger)) => self.main_action(action, trigger, &key),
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

    fn main_action(&mut self, action: Action, trigger: Trigger, key: &KeyEvent) {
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
            Action::Method => {
                if let KeyCode::Char(c) = key.code {
                    self.select_method((c as usize).saturating_sub('1' as usize));
                }
            }
            Action::CycleMethod => self.cycle_method(forward),
            Action::Gear => self.toggle_gear(),
            Action::Compare => self.toggle_view(TrainView::Compare),
            Action::Poincare => self.toggle_view(TrainView::Poincare),
            Action::Bifurcation => self.toggle_view(TrainView::Bifurcation),
            Action::MapView => self.toggle_map(),
            Action::Attractors => self.find_attractors(),
            Action::Rest => self.start_from_rest(),
            Action::ExactBranch => self.toggle_branch(),
            Action::Save => self.popup = Some(TrainPopup::SaveAs { text: String::new() }),
            Action::Export => match self.export() {
                Ok(files) => self.status.message = Some(format!("exported {}", files.join(", "))),
                Err(e) => self.status.error = Some(crate::one_line(&e)),
            },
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
            Action::Scales => self.open_scales(),
            Action::Close => self.status.error = None,
            _ => {}
        }
    }

    /// The map view's keys: the cursor, the measure, the axes; the rest as in the main view.
    fn map_action(&mut self, action: Action, trigger: Trigger, key: &KeyEvent) {
        match action {
            Action::MoveCursor | Action::MoveCursorFar => {
                let (dx, dy) = crate::tui::app::cursor_step(action == Action::MoveCursorFar, key.code);
                self.move_cursor(dx, dy);
            }
            Action::Measure => self.cycle_measure(keymap::forward(trigger)),
            Action::Thresholds => self.toggle_thresholds(),
            Action::Accept => self.go_to_cell(),
            Action::Type => self.ask_axes(),
            Action::Close if self.status.error.is_some() => self.status.error = None,
            Action::Close => self.close_map(),
            Action::Export => match self.export_map() {
                Ok(file) => self.status.message = Some(format!("exported {file}")),
                Err(e) => self.status.error = Some(crate::one_line(&e)),
            },
            _ => self.main_action(action, trigger, key),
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
            TrainPopup::Attractors { selected } => match action {
                Some(Action::Close) => {
                    self.popup = None;
                    if self.busy(crate::tui::jobs::Lane::Attractors) {
                        self.status.message = Some("attractor search stopped".into());
                    }
                    self.panels.attractor_request = None;
                }
                Some(Action::Select) => {
                    let count = self.attractors().and_then(|f| f.ok()).map_or(0, |f| f.attractors.len());
                    let selected = match forward {
                        true => (selected + 1).min(count.saturating_sub(1)),
                        false => selected.saturating_sub(1),
                    };
                    self.popup = Some(TrainPopup::Attractors { selected });
                }
                Some(Action::Accept) => self.start_in_basin(selected),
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
            TrainPopup::SaveAs { mut text } => {
                if edit(&mut text, action, key) {
                    self.popup = Some(TrainPopup::SaveAs { text });
                } else {
                    self.popup = None;
                    if action == Some(Action::Accept) {
                        self.save(text.trim(), false);
                    }
                }
            }
            TrainPopup::MapAxes { mut text } => {
                if edit(&mut text, action, key) {
                    self.popup = Some(TrainPopup::MapAxes { text });
                } else {
                    self.popup = None;
                    if action == Some(Action::Accept) {
                        self.set_axes(&text);
                    }
                }
            }
            TrainPopup::Scales { selected } => self.scales_key(selected, action, key),
            TrainPopup::ScaleBounds { selected, mut text } => {
                if edit(&mut text, action, key) {
                    self.popup = Some(TrainPopup::ScaleBounds { selected, text });
                } else if action == Some(Action::Accept) {
                    self.scale_bounds(selected, text);
                } else {
                    // Cancelled: back to the scales.
                    self.popup = Some(TrainPopup::Scales { selected });
                }
            }
            TrainPopup::Overwrite { name } => match action {
                Some(Action::Accept) => {
                    self.popup = None;
                    self.save(&name, true);
                }
                Some(Action::Close) => {
                    self.popup = None;
                    self.status.message = Some(format!("kept {name}.toml as it was"));
                }
                _ => {}
            },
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

    /// Saves the train and its sweep range as preset `name` in the user's folder (made where
    /// missing), atomically; asks first where the file exists (unless `overwrite`).
    fn save(&mut self, name: &str, overwrite: bool) {
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-') {
            self.status.error = Some(format!("`{name}`: a preset name is letters, digits, _ and - only"));
            return;
        }
        let Some(dir) = self.user_presets.clone() else {
            self.status.error = Some("no user folder to save in (set HOME or XDG_CONFIG_HOME)".into());
            return;
        };
        let path = dir.join(format!("{name}.toml"));
        if path.exists() && !overwrite {
            self.popup = Some(TrainPopup::Overwrite { name: name.to_string() });
            return;
        }
        let mut saved = self.preset.clone();
        saved.name = name.to_string();
        let written = std::fs::create_dir_all(&dir)
            .map_err(anyhow::Error::from)
            .and_then(|_| Ok(backlash::train::file::to_toml(&saved)?))
            .and_then(|text| crate::files::write_atomic(&path, text.as_bytes()));
        match written {
            Ok(()) => {
                self.status.error = None;
                self.status.message = Some(format!("saved {}", path.display()));
                self.loaded = saved.clone();
                self.preset = saved;
            }
            Err(e) => self.status.error = Some(format!("cannot save {}: {}", path.display(), crate::one_line(&e))),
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
                ParameterKind::Positive => current * 10f64.powf(steps as f64 / 20.0),
                ParameterKind::Phase => current + steps as f64 * std::f64::consts::PI / 36.0,
                ParameterKind::Signed | ParameterKind::NonNegative => {
                    let step = nice_step(p.scale);
                    let next = ((current / step).round() + steps as f64) * step;
                    if p.kind == ParameterKind::NonNegative && next < 0.0 {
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

/// A key in a popup that types a line: true where it edits `text` (erases, or types a
/// character), false where it closes the popup (Esc, or ⏎ for the caller to take the text).
fn edit(text: &mut String, action: Option<Action>, key: &KeyEvent) -> bool {
    match action {
        Some(Action::Close | Action::Accept) => false,
        Some(Action::Erase) => {
            text.pop();
            true
        }
        Some(Action::EraseAll) => {
            text.clear();
            true
        }
        _ => {
            if let KeyCode::Char(c) = key.code {
                text.push(c);
            }
            true
        }
    }
}
