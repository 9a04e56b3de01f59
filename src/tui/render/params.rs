//! The parameter panel: one row per slider with its symbol, name, value and a bar.

use super::super::app::App;
use super::super::sliders::{self, Scale, Slider};
use super::number::fit;
use super::text::{ellipsize, fit_parts, width};
use super::{panel, Screen};
use crate::tui::layout::bar_columns;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

/// A number in at most `room` cells, never cut.
fn number_text(x: f64, room: usize) -> String {
    fit(x, room).unwrap_or_else(|| "…".into())
}

/// What the last row says of the focused slider: its range and steps, as much as fits.
fn hint(s: &Slider, room: usize) -> String {
    let n = |x: f64| number_text(x, 9);
    let range = format!("{} .. {}", n(s.min), n(s.max));
    let parts = match &s.scale {
        Scale::Linear { step } => vec![range, format!("step {}", n(*step))],
        Scale::Log => vec![range, "×1.12 steps".into()],
        Scale::Integer => vec![range, "integer".into()],
        Scale::Choice(words) => vec![words.join(" | ")],
        Scale::List => vec![format!("a list like 1,3,5 ({range})")],
        Scale::Add => {
            let group = s.target.group().map(|(g, _)| g);
            return fit_parts(&[format!("⏎ or + adds: {}", group.map_or("", |g| g.syntax()))], room);
        }
    };
    let mut auto = s.zero_word.map(|w| vec![format!("0 = {w}")]).unwrap_or_default();
    if matches!(s.target.group(), Some((_, Some(_)))) {
        auto.push("- removes".into());
    }
    let head = format!("{} {}", s.symbol, s.label(room.saturating_sub(width(&s.symbol) + 1)));
    let mut all = vec![format!("{head}: {}", parts[0])];
    all.extend(parts[1..].iter().cloned().chain(auto));
    if width(&all[0]) > room {
        all[0] = head;
        all.insert(1, parts[0].clone());
    }
    fit_parts(&all, room)
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let info = &backlash::METHODS[app.method()];
    let room = area.width.saturating_sub(4) as usize;
    let title = if 13 + width(info.title) <= room { info.title } else { info.short };
    let block = panel(app, &[format!("Parameters · {title}")], area.width);
    let full = block.inner(area);
    frame.render_widget(block, area);
    // The last row tells the focused slider's range and steps.
    let inner = Rect { height: full.height.saturating_sub(1), ..full };
    let hint_area = Rect { y: full.y + full.height.saturating_sub(1), height: full.height.min(1), ..full };
    if let Some(s) = app.sliders().get(app.focus()) {
        frame.render_widget(Paragraph::new(hint(s, full.width as usize)).style(theme.fg(theme.muted)), hint_area);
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
    let symbol_width = app.sliders().iter().map(|s| width(&s.symbol)).max().unwrap_or(1) + 1;
    let values = app.values();
    let most = if text_width >= 30 { 9 } else { 7 };
    let shown: Vec<(usize, &Slider, Option<f64>, String)> = app
        .sliders()
        .iter()
        .enumerate()
        .skip(scroll)
        .take(height)
        .map(|(i, slider)| {
            let number = sliders::number(slider, &values);
            let value = match number {
                Some(x)
                    if slider.numeric()
                        && !(x == 0.0 && slider.zero_word.is_some())
                        && slider.scale != Scale::Integer =>
                {
                    number_text(x, most)
                }
                _ => sliders::text(slider, &values),
            };
            (i, slider, number, value)
        })
        .collect();
    // Numbers line up in a column as wide as the widest shown; names get the rest.
    let value_width = shown.iter().filter(|r| r.1.numeric()).map(|r| width(&r.3)).max().unwrap_or(1).min(most);
    let mut lines = Vec::new();
    for (i, slider, number, value) in shown {
        let focused = i == app.focus();
        // Words (a choice) may take the name's room, then are cut with a mark.
        let rest = text_width.saturating_sub(symbol_width);
        let value = ellipsize(&value, rest);
        let value_room = width(&value).max(value_width.min(rest));
        let name_room = rest.saturating_sub(value_room + 1);
        let name = if name_room >= 3 { slider.label(name_room) } else { String::new() };
        let left = format!("{:<symbol_width$}{:<name_room$} {:>value_room$}", slider.symbol, name, value);
        let bar = match slider.scale {
            Scale::Choice(_) | Scale::List => {
                let words = if bar_width >= 9 { "⏎ edit ←→" } else { "⏎ ←→" };
                format!("{words:^w$}", w = bar_width as usize)
            }
            Scale::Add => format!("{:^w$}", "⏎ add", w = bar_width as usize),
            _ => {
                let f = number.map(|v| sliders::bar_fraction(slider, &values, v)).unwrap_or(0.0);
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
            "initial" => theme.fg(theme.accent),
            "stages" | "mesh" => theme.fg(theme.up),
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
