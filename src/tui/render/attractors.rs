//! The attractor finder's popup: its progress while the grid of starts runs, then every
//! attractor with its amplitude, period, stability, largest Floquet multiplier, Lyapunov
//! exponent and share of the starts; the chosen one is highlighted.

use super::super::app::App;
use super::super::jobs::{Lane, ATTRACTOR_GRID};
use super::super::theme::Theme;
use super::number::fit;
use super::panel;
use super::table::{self, Cell, Column, Row};
use super::text::wrap;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph};
use ratatui::Frame;

pub const COLUMNS: [Column; 7] = [
    Column { header: &["#"], drop_order: 0 },
    Column { header: &["ampl.", "A"], drop_order: 1 },
    Column { header: &["period", "per."], drop_order: 2 },
    Column { header: &["stability", "stab."], drop_order: 3 },
    Column { header: &["|μ|max", "|μ|"], drop_order: 5 },
    Column { header: &["Lyapunov", "λ"], drop_order: 6 },
    Column { header: &["share", "sh."], drop_order: 4 },
];

fn rows(app: &App, list: &[backlash::analysis::Attractor]) -> Vec<Row> {
    let theme = app.theme();
    list.iter()
        .enumerate()
        .map(|(i, a)| {
            let s = &a.steady;
            let multiplier = largest(s.floquet_multipliers.as_ref());
            let stability = s.stability.map_or(if s.period.is_none() { "chaos" } else { "n/a" }, |x| x.as_str());
            let cells = vec![
                Cell::Number(s.amplitude),
                Cell::Text(s.period.map_or("none".into(), |p| p.to_string())),
                Cell::Text(stability.into()),
                multiplier.map_or(Cell::Text("-".into()), Cell::Number),
                s.lyapunov_exponent.map_or(Cell::Text("-".into()), Cell::Number),
                Cell::Digits(a.share, 3),
            ];
            Row { label: vec![format!("{}", i + 1)], label_style: theme.title(), cells: Ok(cells) }
        })
        .collect()
}

pub fn draw(frame: &mut Frame, app: &App, area: Rect, selected: usize) {
    let theme = app.theme();
    let found = app.attractors();
    let count = found.map_or(0, <[_]>::len) as u16;
    let width = area.width.min(72);
    // The notes under the table, wrapped to the popup's inner width (never cut).
    let mut notes = Vec::new();
    if let Some(list) = found {
        let room = width.saturating_sub(2) as usize;
        notes = wrap("the chart of A(ω) marks each: ● stable, ○ unstable, ◎ neutral, ✱ no period", room, 3);
        // A chaotic set's extremes depend on where its window starts: say which start.
        if let Some(n) = list.iter().find_map(|a| super::readout::aperiodic_window(&a.steady)) {
            notes.extend(wrap(&format!("no period: A over {n} T from its own start (⏎ shows it)"), room, 3));
        }
    }
    let height = (count + 3 + notes.len() as u16).max(7).min(area.height);
    let rect = Rect { x: area.x + (area.width - width) / 2, y: area.y + (area.height - height) / 2, width, height };
    frame.render_widget(Clear, rect);
    let omega = fit(app.model().omega, 9).map_or("Attractors".into(), |w| format!("Attractors at ω = {w}"));
    let starts = format!("{ATTRACTOR_GRID}x{ATTRACTOR_GRID} starts");
    let block = panel(app, &[omega, starts, "⏎ show it".into(), "esc close".into()], width);
    let inner = block.inner(rect);
    frame.render_widget(block, rect);
    let room = inner.width as usize;
    let message = |text: &str| -> Paragraph {
        let lines: Vec<Line> = wrap(text, room, inner.height as usize).into_iter().map(Line::from).collect();
        Paragraph::new(lines).style(theme.fg(theme.foreground))
    };
    match found {
        Some(list) => draw_list(frame, theme, inner, (&COLUMNS, &rows(app, list)), selected, &notes),
        None if app.busy(Lane::Attractors) => draw_search(frame, theme, inner, app.progress(Lane::Attractors)),
        None if app.attractors_outdated() => {
            frame.render_widget(message("the parameters changed since the search: f searches again"), inner)
        }
        None => frame.render_widget(message("no search: see the error"), inner),
    }
}

/// The finder's table of attractors in `inner`, the `selected` row highlighted and `notes`
/// under it (a gear pair's and a train's).
pub fn draw_list(
    frame: &mut Frame,
    theme: &Theme,
    inner: Rect,
    (columns, body): (&[Column], &[Row]),
    selected: usize,
    notes: &[String],
) {
    table::draw(frame.buffer_mut(), inner, theme, columns, body);
    let row = inner.y + 1 + selected as u16;
    if row < inner.bottom() && !body.is_empty() {
        frame.buffer_mut().set_style(Rect { y: row, height: 1, ..inner }, theme.selected());
    }
    let first = inner.y + 1 + body.len() as u16;
    for (y, note) in (first..inner.bottom()).zip(notes) {
        frame.buffer_mut().set_string(inner.x, y, note, theme.fg(theme.muted));
    }
}

/// The finder while its grid of starts runs: how many have run, and a bar.
pub fn draw_search(frame: &mut Frame, theme: &Theme, inner: Rect, progress: Option<(usize, usize)>) {
    let room = inner.width as usize;
    let (done, total) = progress.unwrap_or((0, ATTRACTOR_GRID * ATTRACTOR_GRID));
    let filled = (room * done).checked_div(total).unwrap_or(0).min(room);
    let bar = format!("{}{}", "━".repeat(filled), "─".repeat(room - filled));
    let text = format!("searching: {done}/{total} starts run until an attractor captures them");
    let lines: Vec<Line> = wrap(&text, room, inner.height as usize).into_iter().map(Line::from).collect();
    frame.render_widget(Paragraph::new(lines).style(theme.fg(theme.foreground)), inner);
    if inner.height > 2 {
        frame.buffer_mut().set_string(inner.x, inner.y + 2, bar, theme.fg(theme.accent));
    }
}

/// The largest |multiplier| of a list of [re, im].
pub fn largest(multipliers: Option<&Vec<[f64; 2]>>) -> Option<f64> {
    multipliers.map(|m| m.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max))
}
