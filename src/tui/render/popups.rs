//! Popups: help, the preset picker, typed input, and computation errors.

use super::super::app::{App, Popup};
use super::panel;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, List, ListItem, ListState, Paragraph, Wrap};
use ratatui::Frame;

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect { x: area.x + (area.width - w) / 2, y: area.y + (area.height - h) / 2, width: w, height: h }
}

pub fn draw(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    match app.popup() {
        None => {}
        Some(Popup::Help) => {
            let keys = crate::tui::keymap::MAIN;
            let rect = centered(area, 84, keys.len() as u16 + 6);
            frame.render_widget(Clear, rect);
            let mut lines: Vec<Line> = keys
                .iter()
                .map(|b| {
                    Line::from(vec![
                        Span::styled(format!(" {:<12}", b.keys), theme.title()),
                        Span::styled(b.words.to_string(), theme.fg(theme.foreground)),
                    ])
                })
                .collect();
            lines.push(Line::from(""));
            let folder = app.user_presets().map_or("(no user folder)".into(), |d| d.display().to_string());
            lines.push(Line::from(Span::styled(format!(" presets: {folder}"), theme.fg(theme.muted))));
            lines.push(Line::from(Span::styled(
                " themes: the themes folder beside it; NO_COLOR picks mono",
                theme.fg(theme.muted),
            )));
            frame.render_widget(Paragraph::new(lines).block(panel(app, " Keys ")).wrap(Wrap { trim: false }), rect);
        }
        Some(Popup::Presets { selected }) => {
            let rect = centered(
                area,
                area.width.saturating_sub(10).min(110),
                (app.picker().len() as u16 * 2 + 4).min(area.height - 2),
            );
            frame.render_widget(Clear, rect);
            let items: Vec<ListItem> = app
                .picker()
                .iter()
                .map(|e| {
                    let second = match &e.error {
                        Some(err) => Line::from(Span::styled(format!("   {err}"), theme.fg(theme.error))),
                        None => Line::from(Span::styled(format!("   {}", e.description), theme.fg(theme.muted))),
                    };
                    ListItem::new(vec![Line::from(Span::styled(format!(" {}", e.name), theme.title())), second])
                })
                .collect();
            let mut state = ListState::default().with_selected(Some(*selected));
            let list =
                List::new(items).block(panel(app, " Presets · ⏎ load · esc close ")).highlight_style(theme.selected());
            frame.render_stateful_widget(list, rect, &mut state);
        }
        Some(Popup::Input { text }) | Some(Popup::SaveAs { text }) => {
            let title = match app.popup() {
                Some(Popup::SaveAs { .. }) => " Save preset as (name) ".to_string(),
                _ => {
                    let s = &app.sliders()[app.focus()];
                    let range = if s.numeric() {
                        format!(
                            " {} .. {}",
                            super::super::sliders::format_number(s.min),
                            super::super::sliders::format_number(s.max)
                        )
                    } else {
                        String::new()
                    };
                    format!(" {} ({}){range} ", s.name, s.symbol)
                }
            };
            let rect = centered(area, 60, 3);
            frame.render_widget(Clear, rect);
            frame.render_widget(Paragraph::new(format!("{text}▏")).block(panel(app, title)), rect);
        }
    }
}

/// A computation error over the charts (not modal: the keys still work).
pub fn draw_error(frame: &mut Frame, app: &App, area: Rect, error: &str) {
    if app.popup().is_some() {
        return;
    }
    let theme = app.theme();
    let rect = centered(area, 70.min(area.width), 6);
    frame.render_widget(Clear, rect);
    let block = panel(app, Span::styled(" error ", theme.fg(theme.error))).border_style(theme.fg(theme.error));
    frame.render_widget(
        Paragraph::new(error.to_string()).wrap(Wrap { trim: true }).style(theme.fg(theme.error)).block(block),
        rect,
    );
}
