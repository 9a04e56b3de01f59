//! A train's map view: the gear pair's map drawing (cells, key, cursor line) over a train's
//! rows, the measure of the clearance chosen with `u`.

use super::super::TrainApp;
use crate::tui::jobs::Lane;
use crate::tui::layout::Screen;
use crate::tui::render::map::{draw_picture, Picture};
use crate::tui::render::placeholder_in;
use backlash::map::Column;
use ratatui::layout::Rect;
use ratatui::Frame;

const TITLE: &str = "Parameter map";

pub fn draw(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let Some(view) = app.map_view() else {
        return placeholder_in(frame, theme, area, TITLE, "no map: m opens one");
    };
    let (x, y) = (&view.spec.x, &view.spec.y);
    let method = backlash::methods::METHODS.iter().find(|i| i.name == app.method()).map_or("", |i| i.title);
    let preset = app.preset();
    let picture = Picture {
        x,
        y,
        symbols: (app.axis_label(&x.key), app.axis_label(&y.key)),
        column: Column::of(view.measure, Some(app.clearance())),
        cursor: view.cursor,
        rows: app.map_rows().map_or(&[], |(rows, _)| rows),
        progress: app.progress(Lane::Map),
        stopped: view.stopped.is_some(),
        method,
        here: (preset.get(&x.key).ok(), preset.get(&y.key).ok()),
        curves: Vec::new(),
        curves_note: String::new(),
    };
    if !draw_picture(frame, theme, screen, area, &picture) {
        placeholder_in(frame, theme, area, TITLE, "the window is too small for the map");
    }
}
