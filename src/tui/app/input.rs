//! What keys and the mouse do: keys are looked up in the keymap of the context that has the
//! focus (the main view, or the popup that is open), so help and footer list what is handled.

use super::{App, Popup, View};
use crate::tui::keymap::{self, Action, Trigger};
use crate::tui::render::Screen;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, MouseButton, MouseEvent, MouseEventKind};

impl App {
    /// The keymap of whatever has the keys now.
    pub fn keymap(&self) -> &'static [keymap::Binding] {
        match &self.popup {
            None => keymap::MAIN,
            Some(Popup::Help) => keymap::HELP,
            Some(Popup::Presets { .. }) => keymap::PICKER,
            Some(Popup::Input { .. }) | Some(Popup::SaveAs { .. }) => keymap::INPUT,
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
                if let Some((binding, trigger)) = found {
                    self.main_action(binding.action, trigger, &key);
                }
            }
            Some(popup) => self.popup_key(popup, found.map(|(b, t)| (b.action, t)), &key),
        }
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
            Action::Type => {
                let current = self
                    .sliders
                    .get(self.focus)
                    .map(|s| crate::tui::sliders::text(s, &self.model, &self.sweep, &self.settings[self.method]))
                    .unwrap_or_default();
                self.popup = Some(Popup::Input { text: current });
            }
            Action::Method => {
                if let KeyCode::Char(c) = key.code {
                    self.select_method((c as usize).saturating_sub('1' as usize));
                }
            }
            Action::CycleMethod => {
                let n = self.settings.len();
                self.select_method((self.method + if sign > 0 { 1 } else { n - 1 }) % n)
            }
            Action::Compare => {
                let next = if self.view == View::Main { View::Compare } else { View::Main };
                self.set_view(next);
            }
            Action::Presets => self.open_presets(),
            Action::Save => self.popup = Some(Popup::SaveAs { text: String::new() }),
            Action::Reset => {
                let preset = self.preset.clone();
                self.load_preset(preset);
                self.message("parameters reset to the preset");
            }
            Action::Theme => self.cycle_theme(),
            Action::HoldScales => {
                self.hold_scale = !self.hold_scale;
                self.message(if self.hold_scale {
                    "scales held while sliders move (a to release)"
                } else {
                    "autoscale"
                });
            }
            Action::Export => match crate::tui::export::export(self) {
                Ok(files) => self.message(format!("exported {}", files.join(", "))),
                Err(e) => self.status.error = Some(crate::one_line(&e)),
            },
            Action::Help => self.popup = Some(Popup::Help),
            // Esc with no popup open: an error box closes, nothing quits.
            Action::Close => self.status.error = None,
            Action::Accept | Action::Erase => {}
        }
    }

    fn popup_key(&mut self, popup: Popup, action: Option<(Action, Trigger)>, key: &KeyEvent) {
        if let Some((Action::Quit, _)) = action {
            self.quit = true;
            return;
        }
        match popup {
            Popup::Help => {
                if let Some((Action::Close, _)) = action {
                    self.popup = None;
                }
            }
            Popup::Presets { selected } => match action {
                Some((Action::Close, _)) => self.popup = None,
                Some((Action::Select, trigger)) => {
                    let selected = if keymap::forward(trigger) {
                        (selected + 1).min(self.picker.len().saturating_sub(1))
                    } else {
                        selected.saturating_sub(1)
                    };
                    self.popup = Some(Popup::Presets { selected });
                }
                Some((Action::Accept, _)) => {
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
                let wrap = |text: String| if saving { Popup::SaveAs { text } } else { Popup::Input { text } };
                match action.map(|(a, _)| a) {
                    Some(Action::Close) => self.popup = None,
                    Some(Action::Accept) => {
                        self.popup = None;
                        if saving {
                            self.save_as(&text);
                        } else {
                            self.apply_text(&text);
                        }
                    }
                    Some(Action::Erase) => {
                        text.pop();
                        self.popup = Some(wrap(text));
                    }
                    _ => {
                        if let KeyCode::Char(c) = key.code {
                            if !c.is_control() && text.len() < 64 {
                                text.push(c);
                                self.popup = Some(wrap(text));
                            }
                        }
                    }
                }
            }
        }
    }

    /// The slider under a screen row of the parameter panel, if any.
    fn slider_at(&self, screen: &Screen, row: u16) -> Option<usize> {
        let area = screen.panel_rows;
        if row < area.y || row >= area.y + area.height {
            return None;
        }
        let index = screen.panel_scroll + (row - area.y) as usize;
        (index < self.sliders.len()).then_some(index)
    }

    pub fn on_mouse(&mut self, mouse: MouseEvent, screen: &Screen) {
        if self.popup.is_some() {
            return;
        }
        let area = screen.panel_rows;
        let inside = mouse.column >= area.x && mouse.column < area.x + area.width;
        match mouse.kind {
            MouseEventKind::Down(MouseButton::Left) if inside => {
                if let Some(i) = self.slider_at(screen, mouse.row) {
                    self.focus = i;
                    self.dragging = true;
                    self.drag_to(screen, mouse.column);
                }
            }
            MouseEventKind::Drag(MouseButton::Left) if self.dragging => self.drag_to(screen, mouse.column),
            MouseEventKind::Up(_) => self.dragging = false,
            MouseEventKind::ScrollUp | MouseEventKind::ScrollDown if inside => {
                if let Some(i) = self.slider_at(screen, mouse.row) {
                    self.focus = i;
                    self.adjust(if mouse.kind == MouseEventKind::ScrollUp { 1 } else { -1 });
                }
            }
            _ => {}
        }
    }

    /// A press or drag on the bar (the last third of the row) sets the value by position.
    fn drag_to(&mut self, screen: &Screen, column: u16) {
        let (bar_start, bar_width) = crate::tui::render::params_bar_columns(screen.panel_rows);
        if column < bar_start {
            return;
        }
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        if slider.numeric() {
            let fraction = (column - bar_start) as f64 / (bar_width.saturating_sub(1)).max(1) as f64;
            self.set_number(self.focus, crate::tui::sliders::at_fraction(&slider, fraction));
        }
    }
}
