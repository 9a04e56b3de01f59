//! A train's map view: the gear pair's map drawing (cells, key, cursor line) over a train's
//! rows, the measure of the clearance chosen with `u`.

use super::super::TrainApp;
use crate::tui::jobs::{Lane, Request};
use crate::tui::layout::Screen;
use crate::tui::render::map::{draw_picture, CurveSet, Picture};
use crate::tui::render::placeholder_in;
use backlash::map::Column;
use backlash::train::branch::TrainEventKind;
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
        // The lane's progress is the map's only while it runs the map.
        progress: app
            .progress(Lane::Map)
            .filter(|_| app.busy(Lane::Map) && matches!(app.lane_request(Lane::Map), Some(Request::TrainMap(..)))),
        stopped: view.stopped.is_some(),
        method,
        here: (preset.get(&x.key).ok(), preset.get(&y.key).ok()),
        curves: curves(app),
        curves_note: threshold_note(app),
    };
    if !draw_picture(frame, theme, screen, area, &picture) {
        placeholder_in(frame, theme, area, TITLE, "the window is too small for the map");
    }
}

/// The threshold curves to draw: each event's, folds apart from grazings.
fn curves(app: &TrainApp) -> Vec<CurveSet> {
    let Some(Ok(found)) = app.map_thresholds() else { return Vec::new() };
    let points = |c: &backlash::train::boundary::TrainCurve| c.points.iter().map(|p| (p.x, p.y)).collect();
    found
        .boundaries
        .iter()
        .map(|(_, b)| (b.event == TrainEventKind::Fold, b.curves.iter().map(points).collect()))
        .collect()
}

/// The threshold curves' state, for the title: under way, how many (and the events left out),
/// or why none.
fn threshold_note(app: &TrainApp) -> String {
    if !app.map_view().is_some_and(|m| m.thresholds) {
        return String::new();
    }
    match app.map_thresholds() {
        Some(Ok(t)) => {
            let n: usize = t.boundaries.iter().map(|(_, b)| b.curves.len()).sum();
            match t.skipped.len() {
                0 => format!("{n} threshold curves"),
                k => format!("{n} threshold curves, {k} event{} not traced", if k == 1 { "" } else { "s" }),
            }
        }
        Some(Err(_)) => "no threshold curves (see E)".into(),
        None if app.busy(Lane::Map) && matches!(app.lane_request(Lane::Map), Some(Request::TrainThresholds(_))) => {
            match app.progress(Lane::Map) {
                // Events traced of all: each event's own progress starts afresh.
                Some((d, t)) if t > 0 => format!("thresholds {}/{t}", d + 1),
                _ => "thresholds…".into(),
            }
        }
        None => "thresholds after the map".into(),
    }
}
