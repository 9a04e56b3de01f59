//! A train's attractor finder: its progress while the grid of starts runs, then every
//! attractor with the measured clearance's amplitude and regime, the period, stability,
//! largest Floquet multiplier, Lyapunov exponent and share of the starts, and the shares no
//! attractor is claimed for; the chosen one is highlighted.

use super::{panel, regime_word, TrainApp, CLEARANCE_LABELS};
use crate::tui::jobs::{Lane, ATTRACTOR_GRID};
use crate::tui::render::attractors::{draw_list, draw_search, largest};
use crate::tui::render::number::fit;
use crate::tui::render::table::{Cell, Column, Row};
use crate::tui::render::text::wrap;
use backlash::train::attractors::TrainAttractors;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph};
use ratatui::Frame;

const COLUMNS: [Column; 8] = [
    Column { header: &["#"], drop_order: 0 },
    Column { header: &["ampl.", "A"], drop_order: 1 },
    Column { header: &["regime"], drop_order: 7 },
    Column { header: &["period", "per."], drop_order: 2 },
    Column { header: &["stability", "stab."], drop_order: 3 },
    Column { header: &["|μ|max", "|μ|"], drop_order: 5 },
    Column { header: &["Lyapunov", "λ"], drop_order: 6 },
    Column { header: &["share", "sh."], drop_order: 4 },
];

fn rows(app: &TrainApp, found: &TrainAttractors) -> Vec<Row> {
    let theme = app.theme();
    let j = app.clearance();
    found
        .attractors
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let s = &a.steady;
            let multiplier = largest(s.floquet_multipliers.as_ref());
            let stability = s.stability.map_or(if s.period.is_none() { "no period" } else { "n/a" }, |x| x.as_str());
            let c = s.clearances.get(j);
            let cells = vec![
                c.map_or(Cell::Text("-".into()), |c| Cell::Number(c.amplitude)),
                Cell::Text(c.map_or("-", |c| regime_word(c.rattle.regime)).into()),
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

pub fn draw(frame: &mut Frame, app: &TrainApp, area: Rect, selected: usize) {
    let theme = app.theme();
    let found = app.attractors();
    let width = area.width.min(76);
    let room = width.saturating_sub(2) as usize;
    let label = CLEARANCE_LABELS[app.clearance().min(7)];
    // What no attractor is claimed for, under the table (wrapped, never cut).
    let mut notes = Vec::new();
    if let Some(Ok(f)) = found {
        let percent = |x: f64| fit(100.0 * x, 5).unwrap_or_else(|| "…".into());
        let text = format!(
            "starts not settled: {} %, unbounded: {} % · ⏎ starts the steady state in the chosen one's basin (0: rest)",
            percent(f.undecided),
            percent(f.unbounded)
        );
        notes = wrap(&text, room, 3);
    }
    let count = match found {
        Some(Ok(f)) => f.attractors.len() as u16,
        _ => 0,
    };
    let height = (count + 3 + notes.len() as u16).max(7).min(area.height);
    let rect = Rect { x: area.x + (area.width - width) / 2, y: area.y + (area.height - height) / 2, width, height };
    frame.render_widget(Clear, rect);
    let omega = fit(app.preset().train.omega, 9).map_or("Attractors".into(), |w| format!("Attractors at ω = {w}"));
    let starts = format!("{ATTRACTOR_GRID}x{ATTRACTOR_GRID} starts over {label}, {label}'");
    let block = panel(app, &[omega, starts, "esc close".into()], width);
    let inner = block.inner(rect);
    frame.render_widget(block, rect);
    let message = |text: &str| -> Paragraph {
        let lines: Vec<Line> = wrap(text, room, inner.height as usize).into_iter().map(Line::from).collect();
        Paragraph::new(lines).style(theme.fg(theme.foreground))
    };
    match found {
        Some(Ok(f)) => draw_list(frame, theme, inner, (&COLUMNS, &rows(app, f)), selected, &notes),
        Some(Err(e)) => frame.render_widget(message(&format!("no attractors: {e}")), inner),
        None if app.busy(Lane::Attractors) => draw_search(frame, theme, inner, app.progress(Lane::Attractors)),
        None => frame.render_widget(message("the parameters changed since the search: f searches again"), inner),
    }
}
