//! The status line (what ran, how long, progress, the last error) and the key footer.

use super::super::app::App;
use super::super::jobs::{Lane, Request};
use super::number::fit_digits;
use super::text::{ellipsize, width};
use crate::tui::theme::Theme;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

pub fn draw_status(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    let status = app.status();
    let mut parts: Vec<(String, ratatui::style::Color)> = Vec::new();
    if let Some((method, took)) = &app.ran() {
        let ms = fit_digits(took.as_secs_f64() * 1e3, 7, 2).unwrap_or_default();
        parts.push((format!(" {method} ran in {ms} ms"), theme.ok));
    }
    // What each busy lane does, and how far it is.
    for (lane, word) in
        [(Lane::Point, "computing"), (Lane::Curve, "sweep"), (Lane::Map, "map"), (Lane::Attractors, "attractors")]
    {
        if app.busy(lane) {
            let word = match app.lane_request(lane) {
                Some(Request::Responses(_)) => "sweeps",
                Some(Request::Section(_)) => "section",
                Some(Request::Diagram(_)) => "diagram",
                Some(Request::ParameterMap(..)) => "map cells",
                Some(Request::Branch(_)) => "branch points",
                _ => word,
            };
            let progress = match app.progress(lane) {
                Some((done, total)) if total > 0 && lane != Lane::Point => format!(" · {word} {done}/{total}"),
                // Work of no length known ahead (the branch): its count so far.
                Some((done, 0)) if done > 0 => format!(" · {word} {done}…"),
                _ => format!(" · {word}…"),
            };
            parts.push((progress, theme.warning));
        }
    }
    if app.hold_scale() {
        parts.push((" · scales held".into(), theme.accent));
    }
    if let Some(message) = &status.message {
        parts.push((format!(" · {message}"), theme.foreground));
    }
    if let Some(error) = &status.error {
        parts.push((format!(" · error: {error}"), theme.error));
    }
    status_line(frame, theme, parts, area);
}

/// Parts of a status line in their colours; what does not fit is cut with a mark, never
/// mid-word without one.
pub fn status_line(frame: &mut Frame, theme: &Theme, parts: Vec<(String, ratatui::style::Color)>, area: Rect) {
    let mut room = area.width as usize;
    let mut spans = Vec::new();
    for (text, color) in parts {
        if room == 0 {
            break;
        }
        let shown = ellipsize(&text, room);
        room -= width(&shown);
        spans.push(Span::styled(shown, theme.fg(color)));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}

pub fn draw_footer(frame: &mut Frame, app: &App, area: Rect) {
    footer(frame, app.theme(), app.keymap(), area);
}

/// The hints of a keymap (whatever has the keys now), whole ones while they fit; the last
/// ones (help, quit) are kept first.
pub fn footer(frame: &mut Frame, theme: &Theme, keys: &[crate::tui::keymap::Binding], area: Rect) {
    let hints: Vec<(&str, &str)> = keys.iter().filter_map(|b| b.hint).collect();
    let cost = |(keys, words): &(&str, &str)| width(keys) + width(words) + 3;
    let mut room = area.width as usize;
    let mut kept = vec![false; hints.len()];
    for i in (0..hints.len()).rev().take(2).chain(0..hints.len()) {
        if !kept[i] && cost(&hints[i]) <= room {
            kept[i] = true;
            room -= cost(&hints[i]);
        }
    }
    let mut spans = Vec::new();
    for ((keys, words), _) in hints.iter().zip(&kept).filter(|(_, k)| **k) {
        spans.push(Span::styled(format!(" {keys}"), theme.title()));
        spans.push(Span::styled(format!(" {words} "), theme.fg(theme.muted)));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}
