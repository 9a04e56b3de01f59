//! What keys do: keys are looked up in the keymap of the context that has the focus (the
//! main view, or the popup that is open), so help and footer list what is handled.

use super::{App, Popup, View};
use crate::tui::keymap::{self, Action, Trigger};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

impl App {
    /// The keymap of whatever has the keys now.
    /// The keys of the view under any popup (the help lists them).
    pub fn view_keymap(&self) -> &'static [keymap::Binding] {
        if self.view == View::Map {
            keymap::MAP
        } else {
            keymap::MAIN
        }
    }

    pub fn keymap(&self) -> &'static [keymap::Binding] {
        match &self.popup {
            None => self.view_keymap(),
            Some(Popup::Help { .. }) => keymap::HELP,
            Some(Popup::Presets { .. }) => keymap::PICKER,
            Some(Popup::Attractors { .. }) => keymap::ATTRACTORS,
            Some(Popup::Overwrite { .. }) => keymap::CONFIRM,
            Some(Popup::ConfirmReset) => keymap::CONFIRM_RESET,
            Some(Popup::Message { .. }) => keymap::MESSAGE,
            Some(Popup::Scales { .. }) => keymap::SCALES,
            Some(
                Popup::Input { .. }
                | Popup::SaveAs { .. }
                | Popup::Add { .. }
                | Popup::MapAxes { .. }
                | Popup::ScaleBounds { .. },
            ) => keymap::INPUT,
        }
    }

    pub fn on_key(&mut self, key: KeyEvent) {
        if key.kind == KeyEventKind::Release {
            return;
        }
        let found = keymap::lookup(self.keymap(), &key);
        match self.popup.clone() {
            None => {
                self.status.message = None;
                match found {
                    Some((binding, trigger)) if self.view == View::Map => {
                        self.map_action(binding.action, trigger, &key)
                    }
                    Some((binding, trigger)) => self.main_action(binding.action, trigger, &key),
                    None => {}
                }
            }
            Some(popup) => self.popup_key(popup, found.map(|(b, t)| (b.action, t)), &key),
        }
    }

    /// Toggles between a view and the main one.
    fn toggle_view(&mut self, view: View) {
        self.view = if self.view == view { View::Main } else { view };
    }

    fn main_action(&mut self, action: Action, trigger: Trigger, key: &KeyEvent) {
        let sign = if keymap::forward(trigger) { 1 } else { -1 };
        let last = self.sliders.len().saturating_sub(1);
        match action {
            Action::Quit => self.quit = true,
            Action::Select => {
                self.focus = if sign > 0 {
                    if self.focus >= last {
                        0
                    } else {
                        self.focus + 1
                    }
                } else {
                    self.focus.checked_sub(1).unwrap_or(last)
                }
            }
            Action::Page => {
                self.focus = if sign > 0 { (self.focus + 5).min(last) } else { self.focus.saturating_sub(5) }
            }
            Action::Jump => self.focus = if sign > 0 { last } else { 0 },
            Action::Step => self.adjust(sign),
            Action::StepCoarse => self.adjust(10 * sign),
            Action::Type => match self.sliders.get(self.focus).map(|s| s.target.group()) {
                Some(Some((group, None))) => self.popup = Some(Popup::Add { group, text: String::new() }),
                Some(_) => {
                    let current = crate::tui::sliders::text(&self.sliders[self.focus], &self.values());
                    self.popup = Some(Popup::Input { text: current, fresh: true });
                }
                None => {}
            },
            Action::Method => {
                if let KeyCode::Char(c) = key.code {
                    self.select_method((c as usize).saturating_sub('1' as usize));
                }
            }
            Action::CycleMethod => {
                let n = self.settings.len();
                self.select_method((self.method + if sign > 0 { 1 } else { n - 1 }) % n)
            }
            Action::ToggleCurve => match key.code {
                KeyCode::F(n) => self.toggle_curve(n as usize - 1),
                KeyCode::Char(c) => self.toggle_curve((c as usize).saturating_sub('1' as usize)),
                _ => {}
            },
            Action::Compare => self.toggle_view(View::Compare),
            Action::Poincare => self.toggle_view(View::Poincare),
            Action::Bifurcation => self.toggle_view(View::Bifurcation),
            Action::Gear => self.toggle_view(View::Gear),
            Action::MapView => self.toggle_map(),
            Action::Attractors => self.find_attractors(),
            Action::Landmark => self.jump_to_landmark(sign),
            Action::ExactBranch => self.toggle_branch(),
            Action::Rest => {
                self.initial = [0.0, 0.0];
                self.message("starting from rest");
            }
            Action::AddItem => self.ask_item(),
            Action::RemoveItem => self.remove_item(),
            Action::Presets => self.open_presets(),
            Action::Save => self.popup = Some(Popup::SaveAs { text: String::new() }),
            Action::Reset => {
                self.popup = Some(Popup::ConfirmReset);
                self.message(format!("reset every parameter to {}? y resets, n keeps them", self.preset.name));
            }
            Action::Theme => self.cycle_theme(),
            Action::Scales => self.open_scales(),
            Action::HoldScales => {
                self.hold_scale = !self.hold_scale;
                self.message(if self.hold_scale {
                    "scales held while sliders move (a to release)"
                } else {
                    "autoscale"
                });
            }
            Action::Export => match (self.exporter)(self) {
                Ok(files) => {
                    let whole = !self.branch_shown() || self.exact_branch().is_some_and(|b| b.branch.is_some());
                    let left = match whole {
                        true => "",
                        false if self.branch_failed() => "; there is no exact branch to export (see its chart)",
                        false => "; the exact branch is not whole yet: not exported",
                    };
                    self.message(format!("exported {}{left}", files.join(", ")))
                }
                Err(e) => self.status.error = Some(crate::one_line(&e)),
            },
            Action::Help => self.open_help(),
            Action::Message => self.open_message(),
            // Esc with no popup open: an error box closes, else a map under way behind the
            // view stops; nothing quits.
            Action::Close => {
                if self.status.error.take().is_none() {
                    self.stop_map();
                }
            }
            Action::Accept
            | Action::Erase
            | Action::EraseAll
            | Action::MoveCursor
            | Action::MoveCursorFar
            | Action::Thresholds
            | Action::Measure
            | Action::Clearance
            | Action::Zoom
            | Action::Pan
            | Action::LogScale
            | Action::OwnScale => {}
        }
    }

    /// The map view's keys: the cursor, the measure, the axes; the rest as in the main view.
    fn map_action(&mut self, action: Action, trigger: Trigger, key: &KeyEvent) {
        match action {
            Action::MoveCursor | Action::MoveCursorFar => {
                let (dx, dy) = cursor_step(action == Action::MoveCursorFar, key.code);
                self.move_cursor(dx, dy);
            }
            Action::Measure => self.cycle_measure(if keymap::forward(trigger) { 1 } else { -1 }),
            Action::Thresholds => {
                self.show_thresholds = !self.show_thresholds;
                self.message(if self.show_thresholds {
                    "threshold curves: computed on the exact flow after the map (b hides them)"
                } else {
                    "threshold curves hidden"
                });
            }
            Action::Accept => self.go_to_cell(),
            Action::Type => self.ask_axes(),
            Action::Close => {
                if self.status.error.take().is_none() {
                    self.close_map();
                }
            }
            other => self.main_action(other, trigger, key),
        }
    }

    /// `]` and `[`: w to the nearest fold, doubling or jump of the response above or below it
    /// (with the exact branch shown, its next event).
    fn jump_to_landmark(&mut self, sign: i32) {
        let w = self.model.omega;
        let marks: Vec<(f64, &str)> = if self.branch_shown() {
            self.branch_events().iter().map(|e| (e.parameter, super::event_word(e.kind))).collect()
        } else {
            let word = |k| match k {
                backlash::response::LandmarkKind::Fold => "fold",
                backlash::response::LandmarkKind::PeriodDoubling => "period doubling",
                backlash::response::LandmarkKind::Jump => "jump",
            };
            self.landmarks().iter().map(|m| (m.omega, word(m.kind))).collect()
        };
        let next = if sign > 0 {
            marks.iter().find(|m| m.0 > w * (1.0 + 1e-9))
        } else {
            marks.iter().rev().find(|m| m.0 < w * (1.0 - 1e-9))
        };
        let complete = if self.branch_shown() {
            self.exact_branch().is_some_and(|b| b.branch.is_some())
        } else {
            self.curve().is_some_and(|c| c.response.is_some())
        };
        let what = if self.branch_shown() { "event of the branch" } else { "fold or jump" };
        match next.copied() {
            Some((omega, word)) => {
                self.edit_model(|m| m.set("omega", omega).map_err(|e| e.to_string()));
                self.message(format!("ω = {} ({word})", crate::tui::sliders::format_number(omega)));
            }
            None if complete => {
                let side = if sign > 0 { "above" } else { "below" };
                self.message(format!("no {what} {side} this ω"))
            }
            None if self.branch_failed() => self.message("there is no exact branch (see its chart)"),
            None if self.branch_shown() => self.message("the exact branch is not complete yet"),
            None => self.message("the frequency response is not complete yet"),
        }
    }

    fn popup_key(&mut self, popup: Popup, action: Option<(Action, Trigger)>, key: &KeyEvent) {
        if let Some((Action::Quit, _)) = action {
            self.quit = true;
            return;
        }
        let choose = |selected: usize, trigger: Trigger, count: usize| {
            if keymap::forward(trigger) {
                (selected + 1).min(count.saturating_sub(1))
            } else {
                selected.saturating_sub(1)
            }
        };
        match popup {
            Popup::Help { scroll } => match action {
                Some((Action::Close, _)) => self.popup = None,
                // Drawing stops at the last page; a line a key is about the most it scrolls.
                Some((Action::Select | Action::Page, trigger)) => {
                    let step = if matches!(action, Some((Action::Page, _))) { 10 } else { 1 };
                    let scroll = if keymap::forward(trigger) { scroll + step } else { scroll.saturating_sub(step) };
                    self.popup = Some(Popup::Help { scroll: scroll.min(self.view_keymap().len()) });
                }
                _ => {}
            },
            Popup::Message { .. } => {
                if let Some((Action::Close, _)) = action {
                    self.popup = None;
                }
            }
            Popup::Presets { selected } => match action {
                Some((Action::Close, _)) => self.popup = None,
                Some((Action::Jump, trigger)) => {
                    let last = self.picker.len().saturating_sub(1);
                    self.popup = Some(Popup::Presets { selected: if keymap::forward(trigger) { last } else { 0 } })
                }
                Some((Action::Select, trigger)) => {
                    self.popup = Some(Popup::Presets { selected: choose(selected, trigger, self.picker.len()) })
                }
                Some((Action::Accept, _)) => {
                    if let Some(entry) = self.picker.get(selected).cloned() {
                        match (entry.preset, entry.train) {
                            (Some(p), _) => {
                                self.popup = None;
                                self.load_preset(p);
                            }
                            (None, Some(train)) => {
                                self.popup = None;
                                self.train = Some(train);
                            }
                            (None, None) => self.message(format!(
                                "{} cannot be loaded: {}",
                                entry.name,
                                entry.error.unwrap_or_default()
                            )),
                        }
                    }
                }
                _ => {}
            },
            Popup::Attractors { selected } => match action {
                Some((Action::Close, _)) => {
                    self.popup = None;
                    if self.busy(crate::tui::jobs::Lane::Attractors) {
                        self.stop_attractors();
                        self.message("attractor search stopped");
                    }
                }
                Some((Action::Select, trigger)) => {
                    let count = self.attractors().map_or(0, <[_]>::len);
                    self.popup = Some(Popup::Attractors { selected: choose(selected, trigger, count) });
                }
                Some((Action::Accept, _)) => {
                    if let Some(a) = self.attractors().and_then(|list| list.get(selected)) {
                        let (start, amplitude) = (a.start, a.steady.amplitude);
                        self.initial = start;
                        self.popup = None;
                        self.message(format!(
                            "starting in the basin of the attractor of amplitude {} at ({}, {})",
                            crate::tui::sliders::format_number(amplitude),
                            crate::tui::sliders::format_number(start[0]),
                            crate::tui::sliders::format_number(start[1])
                        ));
                    }
                }
                _ => {}
            },
            Popup::ConfirmReset => match action {
                Some((Action::Accept, _)) => {
                    self.popup = None;
                    let preset = self.preset.clone();
                    self.load_preset(preset);
                    self.message("parameters reset to the preset");
                }
                Some((Action::Close, _)) => {
                    self.popup = None;
                    self.message("parameters kept as they were");
                }
                _ => {}
            },
            Popup::Overwrite { name } => match action {
                Some((Action::Accept, _)) => {
                    self.popup = None;
                    self.write_preset(&name);
                }
                Some((Action::Close, _)) => {
                    self.popup = None;
                    self.message(format!("{name} kept as it was"));
                }
                _ => {}
            },
            Popup::Scales { selected } => self.scales_key(selected, action, key),
            Popup::Input { mut text, .. }
            | Popup::SaveAs { mut text }
            | Popup::Add { mut text, .. }
            | Popup::MapAxes { mut text }
            | Popup::ScaleBounds { mut text, .. } => {
                let open = self.popup.clone();
                // A pre-filled value is selected: the first edit replaces it whole.
                let fresh = matches!(open, Some(Popup::Input { fresh: true, .. }));
                let wrap = |text: String| match &open {
                    Some(Popup::SaveAs { .. }) => Popup::SaveAs { text },
                    Some(Popup::Add { group, .. }) => Popup::Add { group: *group, text },
                    Some(Popup::MapAxes { .. }) => Popup::MapAxes { text },
                    Some(Popup::ScaleBounds { selected, .. }) => Popup::ScaleBounds { selected: *selected, text },
                    _ => Popup::Input { text, fresh: false },
                };
                match action.map(|(a, _)| a) {
                    // Typed bounds cancelled: back to the scales.
                    Some(Action::Close) => {
                        self.popup = match open {
                            Some(Popup::ScaleBounds { selected, .. }) => Some(Popup::Scales { selected }),
                            _ => None,
                        }
                    }
                    Some(Action::Accept) => {
                        self.popup = None;
                        match open {
                            Some(Popup::SaveAs { .. }) => self.save_as(&text),
                            Some(Popup::Add { group, .. }) => self.add_item(group, &text),
                            Some(Popup::MapAxes { .. }) => self.set_axes(&text),
                            Some(Popup::ScaleBounds { selected, .. }) => self.scale_bounds(selected, text),
                            _ => self.apply_text(&text),
                        }
                    }
                    Some(Action::Erase) => {
                        if fresh {
                            text.clear();
                        }
                        text.pop();
                        self.popup = Some(wrap(text));
                    }
                    Some(Action::EraseAll) => self.popup = Some(wrap(String::new())),
                    // Ctrl and Alt chords are not text.
                    _ if key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) => {}
                    _ => {
                        if let KeyCode::Char(c) = key.code {
                            if !c.is_control() && text.len() < 96 {
                                if fresh {
                                    text.clear();
                                }
                                text.push(c);
                                self.popup = Some(wrap(text));
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The cells a map's cursor key moves by, (along x, along y): one, or five where `far`; up is
/// towards larger y, as a map is drawn (a gear pair's map and a train's).
pub fn cursor_step(far: bool, code: KeyCode) -> (i64, i64) {
    let n = if far { 5 } else { 1 };
    match code {
        KeyCode::Left | KeyCode::Char('h' | 'H') => (-n, 0),
        KeyCode::Right | KeyCode::Char('l' | 'L') => (n, 0),
        KeyCode::Up | KeyCode::Char('k' | 'K') => (0, n),
        _ => (0, -n),
    }
}

/// A map's cursor moved by whole cells, stopping at the edges of a grid of `size` points.
pub fn moved_cursor(cursor: (usize, usize), (dx, dy): (i64, i64), size: (usize, usize)) -> (usize, usize) {
    let clamp = |at: usize, by: i64, n: usize| (at as i64 + by).clamp(0, n as i64 - 1) as usize;
    (clamp(cursor.0, dx, size.0), clamp(cursor.1, dy, size.1))
}

/// The entry after (or before) `current` in `list`, round the end (a map's measures).
pub fn next_in<T: PartialEq + Copy>(list: &[T], current: T, forward: bool) -> T {
    let n = list.len();
    let at = list.iter().position(|m| *m == current).unwrap_or(0);
    list[(at + if forward { 1 } else { n - 1 }) % n]
}
