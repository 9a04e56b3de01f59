//! The status line (what ran, how long, progress, the last error) and the key footer.

use super::super::app::{App, Popup};
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

pub fn draw_status(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    let mut spans = Vec::new();
    if let Some((method, took)) = &app.status.ran {
        spans.push(Span::styled(format!(" {method} ran in {:.1} ms", took.as_secs_f64() * 1e3), theme.fg(theme.ok)));
    }
    if app.status.computing {
        let progress = match app.status.progress {
            Some((done, total)) if total > 0 => format!(" · sweep {done}/{total}"),
            _ => " · computing…".into(),
        };
        spans.push(Span::styled(progress, theme.fg(theme.warning)));
    }
    if app.hold_scale {
        spans.push(Span::styled(" · scales held", theme.fg(theme.accent)));
    }
    if let Some(message) = &app.status.message {
        spans.push(Span::styled(format!(" · {message}"), theme.fg(theme.foreground)));
    }
    if let Some(error) = &app.status.error {
        spans.push(Span::styled(format!(" · error: {error}"), theme.fg(theme.error)));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}

pub fn draw_footer(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    let keys: &[(&str, &str)] = match app.popup {
        Some(Popup::Input { .. }) | Some(Popup::SaveAs { .. }) => &[("⏎", "apply"), ("esc", "cancel")],
        Some(Popup::Presets { .. }) => &[("↑↓", "choose"), ("⏎", "load"), ("esc", "close")],
        Some(Popup::Help) => &[("esc", "close help")],
        None => &[
            ("↑↓", "select"),
            ("←→", "change"),
            ("⇧", "coarse"),
            ("⏎", "type"),
            ("1-5", "method"),
            ("c", "compare"),
            ("p", "presets"),
            ("t", "theme"),
            ("e", "export"),
            ("?", "help"),
            ("q", "quit"),
        ],
    };
    let mut spans = Vec::new();
    for (key, what) in keys {
        spans.push(Span::styled(format!(" {key}"), theme.title()));
        spans.push(Span::styled(format!(" {what} "), theme.fg(theme.muted)));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}
