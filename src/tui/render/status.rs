//! The status line (what ran, how long, progress, the last error) and the key footer.

use super::super::app::App;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

pub fn draw_status(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    let mut spans = Vec::new();
    let status = app.status();
    if let Some((method, took)) = &status.ran {
        spans.push(Span::styled(format!(" {method} ran in {:.1} ms", took.as_secs_f64() * 1e3), theme.fg(theme.ok)));
    }
    if status.computing {
        let progress = match status.progress {
            Some((done, total)) if total > 0 => format!(" · sweep {done}/{total}"),
            _ => " · computing…".into(),
        };
        spans.push(Span::styled(progress, theme.fg(theme.warning)));
    }
    if app.hold_scale() {
        spans.push(Span::styled(" · scales held", theme.fg(theme.accent)));
    }
    if let Some(message) = &status.message {
        spans.push(Span::styled(format!(" · {message}"), theme.fg(theme.foreground)));
    }
    if let Some(error) = &status.error {
        spans.push(Span::styled(format!(" · error: {error}"), theme.fg(theme.error)));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}

pub fn draw_footer(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    // The hints of whatever has the keys now, from its keymap.
    let mut spans = Vec::new();
    for b in app.keymap() {
        if let Some((keys, words)) = b.hint {
            spans.push(Span::styled(format!(" {keys}"), theme.title()));
            spans.push(Span::styled(format!(" {words} "), theme.fg(theme.muted)));
        }
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}
