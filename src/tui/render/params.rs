//! The parameter panel: one row per slider with its symbol, name, value and a bar.

use super::super::app::App;
use super::super::sliders::{self, Scale};
use super::{panel, Screen};
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

/// The columns of a row's bar: the last third of the row, at least 6 wide.
pub fn bar_columns(rows: Rect) -> (u16, u16) {
    let width = (rows.width / 3).max(6).min(rows.width);
    (rows.x + rows.width - width, width)
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let block = panel(app, format!(" Parameters · {} ", backlash::METHODS[app.method()].title));
    let full = block.inner(area);
    frame.render_widget(block, area);
    // The last row tells the focused slider's range and steps.
    let inner = Rect { height: full.height.saturating_sub(1), ..full };
    let hint_area = Rect { y: full.y + full.height.saturating_sub(1), height: full.height.min(1), ..full };
    if let Some(s) = app.sliders().get(app.focus()) {
        let range = match &s.scale {
            Scale::Linear { step } => format!(
                "{} .. {} · step {}",
                sliders::format_number(s.min),
                sliders::format_number(s.max),
                sliders::format_number(*step)
            ),
            Scale::Log => {
                format!("{} .. {} · ×1.12 steps", sliders::format_number(s.min), sliders::format_number(s.max))
            }
            Scale::Integer => {
                format!("{} .. {} · integer", sliders::format_number(s.min), sliders::format_number(s.max))
            }
            Scale::Choice(words) => words.join(" | "),
            Scale::List => format!("a list like 1,3,5 or 0-9 ({} .. {})", s.min, s.max),
        };
        let hint = format!("{} {}: {range}", s.symbol, s.name);
        frame.render_widget(Paragraph::new(hint).style(theme.fg(theme.muted)), hint_area);
    }
    let height = inner.height as usize;
    // Keep the focused row in view.
    let mut scroll = screen.panel_scroll;
    if app.focus() < scroll {
        scroll = app.focus();
    } else if app.focus() >= scroll + height {
        scroll = app.focus() + 1 - height;
    }
    scroll = scroll.min(app.sliders().len().saturating_sub(height));
    screen.panel_scroll = scroll;
    screen.panel_rows = inner;
    let (bar_start, bar_width) = bar_columns(inner);
    let text_width = (bar_start - inner.x).saturating_sub(1) as usize;
    let settings = app.method_settings();
    let mut lines = Vec::new();
    for (i, slider) in app.sliders().iter().enumerate().skip(scroll).take(height) {
        let focused = i == app.focus();
        let value = sliders::text(slider, app.model(), app.sweep(), settings);
        let symbol_width = 5;
        let value_width = value.chars().count().max(6);
        let name_width = text_width.saturating_sub(symbol_width + value_width + 1);
        let name: String = slider.name.chars().take(name_width).collect();
        let left = format!("{:<symbol_width$}{:<name_width$} {:>value_width$}", slider.symbol, name, value);
        let left: String = left.chars().take(text_width).collect();
        let bar = match slider.scale {
            Scale::Choice(_) | Scale::List => format!("{:^w$}", "⏎ edit ←→", w = bar_width as usize),
            _ => {
                let f = sliders::number(slider, app.model(), app.sweep(), settings)
                    .map(|v| sliders::fraction(slider, v))
                    .unwrap_or(0.0);
                let filled = ((bar_width as f64 - 1.0) * f).round() as usize;
                let mut s: String = "━".repeat(filled);
                s.push('●');
                s.push_str(&"─".repeat((bar_width as usize).saturating_sub(filled + 1)));
                s
            }
        };
        let section_style = match slider.section {
            "method" => theme.fg(theme.ok),
            "sweep" => theme.fg(theme.down),
            "excitation" => theme.fg(theme.warning),
            _ => theme.fg(theme.foreground),
        };
        let row_style = if focused { theme.selected() } else { section_style };
        let bar_style = if focused { theme.selected() } else { theme.fg(theme.muted) };
        let mut spans = vec![
            Span::styled(format!("{left:<text_width$}"), row_style),
            Span::styled(" ", row_style),
            Span::styled(bar, bar_style),
        ];
        if focused {
            spans[0].style = spans[0].style.add_modifier(Modifier::BOLD);
        }
        lines.push(Line::from(spans));
    }
    frame.render_widget(Paragraph::new(lines).style(theme.base()), inner);
}
