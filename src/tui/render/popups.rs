//! Popups: help, the preset picker, typed input, and computation errors.

use super::super::app::{App, Popup};
use super::number::fit;
use super::panel;
use super::text::{ellipsize, width, wrap};
use crate::tui::keymap::Binding;
use crate::tui::theme::Theme;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, List, ListItem, ListState, Paragraph};
use ratatui::Frame;

pub fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect { x: area.x + (area.width - w) / 2, y: area.y + (area.height - h) / 2, width: w, height: h }
}

/// A keymap's lines for `room` cells: keys, then their words wrapped under themselves.
pub fn key_lines<'a>(theme: &Theme, keys: &[Binding], room: usize) -> Vec<Line<'a>> {
    let pairs: Vec<(&str, &str)> = keys.iter().map(|b| (b.keys, b.words)).collect();
    pair_lines(theme, &pairs, room)
}

/// Rows of (term, words) for `room` cells: the term, then its words wrapped under themselves.
fn pair_lines<'a>(theme: &Theme, pairs: &[(&str, &str)], room: usize) -> Vec<Line<'a>> {
    let key_width = pairs.iter().map(|(k, _)| width(k)).max().unwrap_or(0) + 2;
    let mut lines = Vec::new();
    for (keys, words) in pairs {
        for (i, words) in wrap(words, room.saturating_sub(key_width + 1).max(8), 3).into_iter().enumerate() {
            let keys = if i == 0 { *keys } else { "" };
            lines.push(Line::from(vec![
                Span::styled(format!(" {keys:<w$}", w = key_width - 1), theme.title()),
                Span::styled(words, theme.fg(theme.foreground)),
            ]));
        }
    }
    lines
}

/// Lines in a box of `width` centred in `area`, scrolled to `scroll` where they do not fit
/// (the title then says which are shown).
pub fn draw_scrolled(
    frame: &mut Frame,
    theme: &Theme,
    area: Rect,
    lines: Vec<Line>,
    width: u16,
    title: &str,
    scroll: usize,
) {
    let rect = centered(area, width, lines.len() as u16 + 2);
    let shown = lines.len().min(rect.height.saturating_sub(2) as usize);
    let first = scroll.min(lines.len() - shown);
    let more = if shown < lines.len() {
        format!("{}-{} of {} · ↑↓ scroll", first + 1, first + shown, lines.len())
    } else {
        String::new()
    };
    frame.render_widget(Clear, rect);
    let visible: Vec<Line> = lines.into_iter().skip(first).take(shown).collect();
    let title = format!(" {} ", super::text::fit_parts(&[title.to_string(), more], (width as usize).saturating_sub(4)));
    frame.render_widget(Paragraph::new(visible).block(super::plot::panel_block(theme, title)), rect);
}

/// What the readout's abbreviations stand for; each method's own numbers follow from the
/// registry (the view names no method).
const GLOSSARY: [(&str, &str); 8] = [
    ("A", "amplitude: (max - min) / 2 of d over the orbit (of u = d - e with a transmission error)"),
    ("period", "the orbit's period in excitation periods"),
    ("|μ|", "the largest modulus of the Floquet multipliers: below 1 stable, above 1 unstable"),
    ("λ", "the largest Lyapunov exponent per unit time: above 0 chaotic, below 0 contracting"),
    ("imp+ imp-", "impacts a period on the drive side (d = b+) and on the back side (d = -b-)"),
    ("in gap", "the share of the period spent inside the clearance (no tooth contact)"),
    ("v imp", "the largest impact velocity |d'| at a wall"),
    ("max min mean", "of d over the orbit"),
];

/// The help lines for `room` cells: the keys of the view, what the readout's abbreviations
/// mean, then where the files are.
fn help_lines<'a>(app: &App, room: usize) -> Vec<Line<'a>> {
    let theme = app.theme();
    let mut lines = key_lines(theme, app.view_keymap(), room);
    let folder = app.user_presets().map_or("(no user folder)".into(), |d| d.display().to_string());
    lines.push(Line::from(""));
    // The readout's abbreviations, in words, then each method's own numbers.
    lines.push(Line::from(Span::styled(" The readout", theme.title())));
    let reports: Vec<(String, String)> = backlash::methods::METHODS
        .iter()
        .flat_map(|m| {
            m.hooks.reports.iter().map(move |r| (r.label.to_string(), format!("{}: its `{}`", m.title, r.key)))
        })
        .collect();
    let mut pairs: Vec<(&str, &str)> = GLOSSARY.to_vec();
    pairs.extend(reports.iter().map(|(k, w)| (k.as_str(), w.as_str())));
    lines.extend(pair_lines(theme, &pairs, room));
    lines.push(Line::from(""));
    for note in [format!("presets: {folder}"), "themes: the themes folder beside it; NO_COLOR picks mono".into()] {
        lines.push(Line::from(Span::styled(format!(" {}", ellipsize(&note, room - 1)), theme.fg(theme.muted))));
    }
    lines
}

/// The help's title: whose keys it lists.
fn keys_title(app: &App) -> &'static str {
    if app.view() == super::super::app::View::Map {
        "Keys · map view"
    } else {
        "Keys"
    }
}

pub fn draw(frame: &mut Frame, app: &App, area: Rect) {
    let theme = app.theme();
    match app.popup() {
        None => {}
        Some(Popup::Help { scroll }) => {
            let width = area.width.min(84);
            let lines = help_lines(app, width.saturating_sub(2) as usize);
            // Where the screen is too short, the list scrolls (↑ ↓) and the title says so.
            draw_scrolled(frame, theme, area, lines, width, keys_title(app), *scroll);
        }
        Some(Popup::Presets { selected }) => {
            let rect = centered(
                area,
                area.width.saturating_sub(10).min(110),
                (app.picker().len() as u16 * 2 + 4).min(area.height - 2),
            );
            let room = rect.width.saturating_sub(5) as usize;
            frame.render_widget(Clear, rect);
            let items: Vec<ListItem> = app
                .picker()
                .iter()
                .map(|e| {
                    let second = match &e.error {
                        Some(err) => {
                            Line::from(Span::styled(format!("   {}", ellipsize(err, room)), theme.fg(theme.error)))
                        }
                        None => Line::from(Span::styled(
                            format!("   {}", ellipsize(&e.description, room)),
                            theme.fg(theme.muted),
                        )),
                    };
                    let name = Line::from(Span::styled(format!(" {}", ellipsize(&e.name, room)), theme.title()));
                    ListItem::new(vec![name, second])
                })
                .collect();
            let mut state = ListState::default().with_selected(Some(*selected));
            let block = panel(app, &["Presets", "⏎ load", "esc close"], rect.width);
            let list = List::new(items).block(block).highlight_style(theme.selected());
            frame.render_stateful_widget(list, rect, &mut state);
        }
        Some(Popup::Attractors { selected }) => super::attractors::draw(frame, app, area, *selected),
        Some(Popup::ConfirmReset) => {
            let rect = centered(area, 60, 4);
            frame.render_widget(Clear, rect);
            let text = vec![
                Line::from(format!("Reset every parameter to {}?", ellipsize(&app.preset().name, 36))),
                Line::from("y reset  ·  n keep them"),
            ];
            frame.render_widget(Paragraph::new(text).block(panel(app, &["Reset?"], rect.width)), rect);
        }
        Some(Popup::Overwrite { name }) => {
            let rect = centered(area, 60, 4);
            frame.render_widget(Clear, rect);
            let text = vec![
                Line::from(format!("{}.toml exists in your presets.", ellipsize(name, 40))),
                Line::from("Overwrite it?  y yes  ·  n no"),
            ];
            frame.render_widget(Paragraph::new(text).block(panel(app, &["Overwrite?"], rect.width)), rect);
        }
        Some(Popup::Message { text }) => {
            let width = 74.min(area.width);
            let lines = wrap(text, width.saturating_sub(2) as usize, area.height.saturating_sub(4) as usize);
            let rect = centered(area, width, lines.len() as u16 + 2);
            frame.render_widget(Clear, rect);
            let body: Vec<Line> = lines.into_iter().map(Line::from).collect();
            frame.render_widget(Paragraph::new(body).block(panel(app, &["Message", "esc closes"], width)), rect);
        }
        // Drawn over the charts by the view (it knows where they are).
        Some(Popup::Scales { .. }) => {}
        Some(Popup::Input { text, .. })
        | Some(Popup::SaveAs { text })
        | Some(Popup::Add { text, .. })
        | Some(Popup::MapAxes { text })
        | Some(Popup::ScaleBounds { text, .. }) => {
            let title = match app.popup() {
                Some(Popup::SaveAs { .. }) => vec!["Save preset as (name)".to_string()],
                Some(Popup::MapAxes { .. }) => vec!["Map axes: x then y".to_string()],
                Some(Popup::ScaleBounds { selected, .. }) => {
                    let label = app.charts().get(*selected).map_or("", |c| c.label);
                    vec![format!("Y bounds of {label}"), "LO HI".into()]
                }
                Some(Popup::Add { group, .. }) => vec![format!("Add {}", group.noun())],
                _ => {
                    let s = &app.sliders()[app.focus()];
                    let range = if s.numeric() {
                        let n = |x: f64| fit(x, 9).unwrap_or_default();
                        format!("{} .. {}", n(s.min), n(s.max))
                    } else {
                        String::new()
                    };
                    vec![format!("{} ({})", s.name, s.symbol), range]
                }
            };
            // Adding an item: how to type it, under the text.
            let hint = match app.popup() {
                Some(Popup::Add { group, .. }) => Some(format!("type {}", group.syntax())),
                Some(Popup::MapAxes { .. }) => Some("each KEY=FROM:TO:POINTS, as map --x and --y take them".into()),
                Some(Popup::ScaleBounds { .. }) => {
                    Some("two numbers, lower first (0 1.5); nothing: the chart's own".into())
                }
                _ => None,
            };
            let rect = centered(area, 60, 3 + u16::from(hint.is_some()));
            frame.render_widget(Clear, rect);
            // A text wider than the box shows its end, where the typing is.
            let room = rect.width.saturating_sub(3) as usize;
            let chars: Vec<char> = text.chars().collect();
            let shown = if chars.len() > room {
                format!("…{}", chars[chars.len() + 1 - room..].iter().collect::<String>())
            } else {
                text.clone()
            };
            // A pre-filled value is selected (typing replaces it).
            let fresh = matches!(app.popup(), Some(Popup::Input { fresh: true, .. }));
            let mut lines = vec![if fresh {
                Line::from(vec![Span::styled(shown, theme.selected()), Span::raw("▏")])
            } else {
                Line::from(format!("{shown}▏"))
            }];
            if let Some(hint) = hint {
                lines.push(Line::from(Span::styled(ellipsize(&hint, 58), theme.fg(theme.muted))));
            }
            frame.render_widget(Paragraph::new(lines).block(panel(app, &title, rect.width)), rect);
        }
    }
}

/// A computation error over the charts (not modal: the keys still work), wrapped whole.
pub fn draw_error(frame: &mut Frame, app: &App, area: Rect, error: &str) {
    if app.popup().is_some() {
        return;
    }
    let theme = app.theme();
    let width = 70.min(area.width);
    let lines = wrap(error, width.saturating_sub(2) as usize, area.height.saturating_sub(2) as usize);
    let rect = centered(area, width, lines.len() as u16 + 2);
    frame.render_widget(Clear, rect);
    let block = panel(app, &["error", "esc closes"], width).border_style(theme.fg(theme.error));
    let text: Vec<Line> = lines.into_iter().map(|l| Line::from(Span::styled(l, theme.fg(theme.error)))).collect();
    frame.render_widget(Paragraph::new(text).style(theme.fg(theme.error)).block(block), rect);
}
