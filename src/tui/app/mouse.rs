//! The mouse: a click on a method tab selects it, on a parameter row focuses it, on its bar
//! (or a drag along it) sets the value by position, the wheel steps it; a click or drag on a
//! chart whose x axis is w (the frequency response, the compare view's responses, the
//! bifurcation diagram) sets w there; on the map it moves the cursor.

use super::App;
use crate::tui::layout::{bar_columns, Screen};
use crate::tui::sliders::{self, Target};
use ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
use ratatui::layout::{Position, Rect};

/// What a held button drags.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drag {
    Slider,
    /// The chart of this name (its x axis is w).
    Chart(&'static str),
    /// The map's cursor.
    Map,
}

/// Charts whose x axis is w.
pub const FREQUENCY_CHARTS: [&str; 4] = ["frequency", "responses", "diagram up", "diagram down"];

fn inside(area: Rect, column: u16, row: u16) -> bool {
    area.contains(Position { x: column, y: row })
}

impl App {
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
        let (column, row) = (mouse.column, mouse.row);
        let in_panel = inside(screen.panel_rows, column, row);
        match mouse.kind {
            MouseEventKind::Down(MouseButton::Left) => {
                if let Some((_, method)) = screen.tabs.iter().find(|(area, _)| inside(*area, column, row)) {
                    self.select_method(*method);
                } else if let Some((_, method)) = screen.legend.iter().find(|(area, _)| inside(*area, column, row)) {
                    self.toggle_curve(*method);
                } else if in_panel {
                    if let Some(i) = self.slider_at(screen, row) {
                        self.focus = i;
                        self.dragging = Some(Drag::Slider);
                        self.drag_slider(screen, column);
                    }
                } else if let Some(plot) =
                    screen.plots.iter().find(|p| FREQUENCY_CHARTS.contains(&p.name) && inside(p.data, column, row))
                {
                    self.dragging = Some(Drag::Chart(plot.name));
                    self.drag_chart(screen, plot.name, column);
                } else if screen.plots.iter().any(|p| p.name == "map" && inside(p.data, column, row)) {
                    self.dragging = Some(Drag::Map);
                    self.drag_map(screen, column, row);
                }
            }
            MouseEventKind::Drag(MouseButton::Left) => match self.dragging {
                Some(Drag::Slider) => self.drag_slider(screen, column),
                Some(Drag::Chart(name)) => self.drag_chart(screen, name, column),
                Some(Drag::Map) => self.drag_map(screen, column, row),
                None => {}
            },
            MouseEventKind::Up(_) => self.dragging = None,
            MouseEventKind::ScrollUp | MouseEventKind::ScrollDown if in_panel => {
                if let Some(i) = self.slider_at(screen, row) {
                    self.focus = i;
                    self.adjust(if mouse.kind == MouseEventKind::ScrollUp { 1 } else { -1 });
                }
            }
            _ => {}
        }
    }

    /// A press or drag on the bar (the last third of the row) sets the value by position;
    /// the w bar spans the sweep range, so a drag moves w in fine steps where it matters.
    fn drag_slider(&mut self, screen: &Screen, column: u16) {
        let (bar_start, bar_width) = bar_columns(screen.panel_rows);
        if column < bar_start {
            return;
        }
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        if slider.numeric() {
            let fraction = (column - bar_start) as f64 / (bar_width.saturating_sub(1)).max(1) as f64;
            let value = sliders::bar_value(&slider, &self.values(), fraction);
            self.set_number(self.focus, value);
        }
    }

    /// The map's cursor to the grid point nearest the cell under the mouse.
    fn drag_map(&mut self, screen: &Screen, column: u16, row: u16) {
        let Some(plot) = screen.plots.iter().find(|p| p.name == "map") else { return };
        let Some(spec) = self.map.as_ref().map(|m| m.spec.clone()) else { return };
        let column = column.clamp(plot.data.x, plot.data.right().saturating_sub(1)) - plot.data.x;
        let row = row.clamp(plot.data.y, plot.data.bottom().saturating_sub(1)) - plot.data.y;
        let dot = 4.0 * row as f64 + 1.5;
        self.place_cursor(spec.x.nearest(plot.x_at(column)), spec.y.nearest(plot.y_at_dot(dot)));
    }

    /// w at a column of a chart whose x axis is w.
    fn drag_chart(&mut self, screen: &Screen, name: &str, column: u16) {
        let Some(plot) = screen.plots.iter().find(|p| p.name == name) else { return };
        let column = column.clamp(plot.data.x, plot.data.right().saturating_sub(1));
        let omega = plot.x_at(column - plot.data.x);
        if let Some(i) = self.sliders.iter().position(|s| s.target == Target::Model("omega")) {
            self.set_number(i, omega);
        }
    }
}
