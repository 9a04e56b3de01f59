//! Drawing a train's view: the tab line, the parameter rows with their keys, the readout,
//! the charts (in `charts`), the status line, the footer and the popups.

mod attractors;
mod charts;
mod map;
mod views;

use super::{Row, TrainApp, TrainPopup, TrainView};
use crate::tui::jobs::Lane;
use crate::tui::keymap;
use crate::tui::layout::Screen;
use crate::tui::render::number::{fit, fit_digits};
use crate::tui::render::popups::{centered, draw_scrolled, key_lines};
use crate::tui::render::readout::{layout, number, text, Item, Value};
use crate::tui::render::status::{footer, status_line};
use crate::tui::render::text::{ellipsize, fit_parts, width, wrap};
use crate::tui::render::too_small;
use backlash::rattle::Regime;
use backlash::solution::{Stability, Verdict};
use backlash::train::branch::TrainEventKind;
use backlash::train::parameters::ParameterKind;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph};
use ratatui::Frame;

/// The labels of each clearance's line in the readout (a train has at most 8).
const CLEARANCE_LABELS: [&str; 8] = ["u1", "u2", "u3", "u4", "u5", "u6", "u7", "u8"];

pub fn draw(frame: &mut Frame, app: &TrainApp, screen: &mut Screen) {
    let area = frame.area();
    let theme = app.theme();
    frame.buffer_mut().set_style(area, theme.base());
    screen.plots.clear();
    if too_small(frame, theme) {
        return;
    }
    let [tabs, body, status_line, footer_line] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(10), Constraint::Length(1), Constraint::Length(1)])
            .areas(area);
    draw_tabs(frame, app, tabs);
    let panel_width = match area.width {
        120.. => 44,
        90.. => 38,
        70.. => 32,
        _ => 28,
    };
    let [left, charts_area] = Layout::horizontal([Constraint::Length(panel_width), Constraint::Min(20)]).areas(body);
    let lines = readout_lines(app, left.width.saturating_sub(2) as usize);
    // The parameters keep 7 rows (border, header, four rows, the hint); the readout the rest.
    let most = if body.height >= 30 { body.height / 2 } else { body.height.saturating_sub(7) };
    let [panel_area, readout_area] =
        Layout::vertical([Constraint::Min(6), Constraint::Length((lines.len() as u16 + 2).min(most))]).areas(left);
    draw_parameters(frame, app, screen, panel_area);
    draw_readout(frame, app, readout_area, lines);
    match app.view() {
        TrainView::Main => charts::draw_main(frame, app, screen, charts_area),
        TrainView::Gear => charts::draw_gear(frame, app, screen, charts_area),
        TrainView::Compare => views::draw_compare(frame, app, screen, charts_area),
        TrainView::Poincare => views::draw_section(frame, app, screen, charts_area),
        TrainView::Bifurcation => views::draw_diagram(frame, app, screen, charts_area),
        TrainView::Map => map::draw(frame, app, screen, charts_area),
    }
    if let Some(TrainPopup::Scales { selected }) = app.popup() {
        let charts = (app.charts(), *selected);
        crate::tui::render::scales::draw_strip(
            frame.buffer_mut(),
            theme,
            charts_area,
            &screen.plots,
            charts,
            app.y_scales(),
        );
    }
    draw_status(frame, app, status_line);
    footer(frame, theme, app.keymap(), footer_line);
    draw_popup(frame, app, area);
}

/// A bordered block with the theme's colours and a title of parts, as many as fit `width`.
pub fn panel<'a, S: AsRef<str>>(app: &TrainApp, parts: &[S], width: u16) -> Block<'a> {
    crate::tui::render::panel_in(app.theme(), parts, width)
}

fn draw_tabs(frame: &mut Frame, app: &TrainApp, area: Rect) {
    let theme = app.theme();
    let (n, m) = (app.preset().train.coordinates(), app.preset().train.clearances.len());
    let plural = |k: usize, word: &str| format!("{k} {word}{}", if k == 1 { "" } else { "s" });
    let parts = [
        "gear train".to_string(),
        app.method().into(),
        format!("{}, {}", plural(n, "coordinate"), plural(m, "clearance")),
    ];
    let left = format!(" {} ", fit_parts(&parts, (area.width as usize / 2).saturating_sub(2)));
    let view = match app.view() {
        TrainView::Main => "main",
        TrainView::Gear => "fs(u) (g)",
        TrainView::Compare => "compare (c)",
        TrainView::Poincare => "Poincaré (x)",
        TrainView::Bifurcation => "bifurcation (b)",
        TrainView::Map => "map (m)",
    };
    let room = (area.width as usize).saturating_sub(width(&left) + 1);
    let right =
        fit_parts(&[app.preset().name.as_str(), view, &format!("theme {}", theme.name)], room.saturating_sub(1));
    let spans = vec![
        Span::styled(ellipsize(&left, area.width as usize), theme.selected()),
        Span::styled(format!("{:>w$} ", right, w = room.saturating_sub(1)), theme.fg(theme.muted)),
    ];
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
}

/// What the last row says of the focused one: its `--set` key and how it moves.
fn hint(app: &TrainApp, row: &Row) -> Vec<String> {
    match row {
        Row::Parameter(p) => {
            let moves = match p.kind {
                ParameterKind::Positive => "> 0, ×1.12 steps",
                ParameterKind::NonNegative => ">= 0",
                ParameterKind::Signed => "any",
                ParameterKind::Phase => "rad, 5° steps",
            };
            vec![format!("--set {}", p.key), moves.to_string()]
        }
        Row::SweepPoints => vec!["sweep points".into(), "2 to 100000".into()],
        _ => {
            let _ = app;
            vec!["sweep range".into(), "> 0, ×1.12 steps".into()]
        }
    }
}

fn draw_parameters(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let block = panel(app, &["Parameters · train"], area.width);
    let full = block.inner(area);
    frame.render_widget(block, area);
    if full.height == 0 {
        return;
    }
    let inner = Rect { height: full.height - 1, ..full };
    let hint_area = Rect { y: full.y + full.height - 1, height: 1, ..full };
    if let Some(row) = app.rows().get(app.focus()) {
        let text = fit_parts(&hint(app, row), full.width as usize);
        frame.render_widget(Paragraph::new(text).style(theme.fg(theme.muted)), hint_area);
    }
    // Lines: a section's header where it changes, then its rows.
    let mut lines: Vec<(Option<usize>, String)> = Vec::new();
    let mut section = "";
    for (i, row) in app.rows().iter().enumerate() {
        let (s, _, _) = row.labels();
        if s != section {
            lines.push((None, s.to_string()));
            section = s;
        }
        lines.push((Some(i), String::new()));
    }
    let height = inner.height as usize;
    let focus_line = lines.iter().position(|(i, _)| *i == Some(app.focus())).unwrap_or(0);
    // Keep the focused row in view, with its header where there is room.
    let mut scroll = screen.panel_scroll.min(lines.len().saturating_sub(height));
    if focus_line < scroll + 1 {
        scroll = focus_line.saturating_sub(1);
    } else if focus_line >= scroll + height {
        scroll = focus_line + 1 - height;
    }
    screen.panel_scroll = scroll;
    screen.panel_rows = inner;
    let room = inner.width as usize;
    let symbol_width = app.rows().iter().map(|r| width(r.labels().2)).max().unwrap_or(1).min(5) + 1;
    let value_width = if room >= 34 { 10 } else { 8 };
    let mut out = Vec::new();
    for (index, header) in lines.iter().skip(scroll).take(height) {
        let Some(i) = index else {
            out.push(Line::from(Span::styled(ellipsize(header, room), theme.fg(theme.accent))));
            continue;
        };
        let row = &app.rows()[*i];
        let (_, name, symbol) = row.labels();
        let value = app.value(row).map_or("—".to_string(), |x| {
            if *row == Row::SweepPoints {
                format!("{}", x as u64)
            } else {
                fit(x, value_width).unwrap_or_else(|| "…".into())
            }
        });
        let name_room = room.saturating_sub(symbol_width + value_width + 2);
        let symbol = ellipsize(crate::tui::sliders::display_symbol(symbol), symbol_width - 1);
        let line = format!(" {symbol:<symbol_width$}{:<name_room$}{value:>value_width$}", ellipsize(name, name_room));
        let focused = *i == app.focus();
        let style = if focused { theme.selected().add_modifier(Modifier::BOLD) } else { theme.fg(theme.foreground) };
        out.push(Line::from(Span::styled(format!("{:<room$}", ellipsize(&line, room)), style)));
    }
    frame.render_widget(Paragraph::new(out).style(theme.base()), inner);
}

fn regime_word(regime: Regime) -> &'static str {
    match regime {
        Regime::NoImpact => "no impact",
        Regime::SingleSided => "single-sided",
        Regime::DoubleSided => "double-sided",
        Regime::Unbounded => "unbounded",
    }
}

/// The readout's entries: the steady state, the chosen clearance's measures, every
/// clearance's regime and amplitude.
fn readout_groups(app: &TrainApp) -> Vec<Vec<Item>> {
    let Some((found, _)) = app.shown_steady() else {
        let why = if app.busy(Lane::Point) { "computing…" } else { "no result" };
        return vec![vec![text("", &[why])]];
    };
    let s = match found {
        Ok(s) => s,
        Err(e) => return vec![vec![Item { label: "", value: Value::Text(vec![e.to_string()]) }]],
    };
    let verdict = match (s.verdict, s.period) {
        (Verdict::Orbit, Some(1)) => "period 1".to_string(),
        (Verdict::Orbit, Some(p)) => format!("period {p}"),
        (v, _) => v.as_str().replace('_', " "),
    };
    let stability = match s.stability {
        Some(Stability::Stable) => "stable",
        Some(Stability::Unstable) => "unstable",
        Some(Stability::Neutral) => "neutral",
        None => "no orbit",
    };
    let mut out = vec![vec![number("ω", s.omega), text("", &[verdict.as_str()]), text("", &[stability])]];
    // A start other than rest: the basin of an attractor the finder found.
    if app.start().is_some() {
        out.push(vec![text("start", &["an attractor's basin (0: rest)", "a basin (0: rest)"])]);
    }
    // Another method's answer: what the exact flow says of it.
    if let Some(check) = &s.exact_check {
        let verdict = check.verdict.as_str();
        out.push(vec![text("check", &[&format!("exact: {verdict}"), verdict])]);
    }
    let j = app.clearance().min(s.clearances.len().saturating_sub(1));
    // Every clearance's regime and amplitude, a line each (the measured one marked).
    for (k, c) in s.clearances.iter().enumerate() {
        let amplitude = fit(c.amplitude, 8).unwrap_or_else(|| "…".into());
        let mark = if k == j && s.clearances.len() > 1 { " ◂" } else { "" };
        let words = [
            format!("{} A {amplitude}{mark}", regime_word(c.rattle.regime)),
            format!("{} {amplitude}{mark}", regime_word(c.rattle.regime)),
        ];
        out.push(vec![Item { label: CLEARANCE_LABELS[k.min(7)], value: Value::Text(words.to_vec()) }]);
    }
    // The measured clearance in full.
    if let Some(c) = s.clearances.get(j) {
        let label = CLEARANCE_LABELS[j.min(7)];
        out.push(vec![
            Item { label, value: Value::Text(vec![app.clearance_name(j), String::new()]) },
            // A mean at round-off of the motion's size (a symmetric orbit's) reads as ~0.
            if c.mean.abs() <= 1e-12 * c.max.abs().max(c.min.abs()) {
                text("mean", &["~0"])
            } else {
                number("mean", c.mean)
            },
            number("max", c.max),
            number("min", c.min),
        ]);
        let r = &c.rattle;
        out.push(vec![
            number("imp+", r.impacts_drive),
            number("imp-", r.impacts_back),
            number("in gap", r.clearance_fraction),
            number("v imp", r.impact_velocity_max),
        ]);
    }
    if app.branch_shown() {
        out.insert(1.min(out.len()), branch_items(app));
    }
    let mut dynamics = Vec::new();
    if let Some(multipliers) = &s.floquet_multipliers {
        let largest = multipliers.iter().map(|[re, im]| re.hypot(*im)).fold(0.0, f64::max);
        dynamics.push(number("|μ|max", largest));
    }
    if let Some(l) = s.lyapunov_exponent {
        dynamics.push(number("λ", l));
    }
    if !dynamics.is_empty() {
        out.push(dynamics);
    }
    out
}

/// The exact branch's events by kind (their w), and how it ended.
fn branch_items(app: &TrainApp) -> Vec<Item> {
    let Some(shown) = app.exact_branch() else { return vec![text("branch", &["continuing…"])] };
    if let Some(e) = shown.error {
        return vec![Item { label: "branch", value: Value::Text(vec![e.to_string(), "none".into()]) }];
    }
    let Some(end) = shown.end else { return vec![text("branch", &["continuing…"])] };
    let at = |kinds: &[TrainEventKind]| -> Value {
        Value::Numbers(shown.events.iter().filter(|e| kinds.contains(&e.kind)).map(|e| e.parameter).collect())
    };
    vec![
        Item { label: "folds", value: at(&[TrainEventKind::Fold]) },
        Item { label: "doublings", value: at(&[TrainEventKind::PeriodDoubling]) },
        Item { label: "N-S", value: at(&[TrainEventKind::NeimarkSacker]) },
        Item { label: "grazings", value: at(&[TrainEventKind::GrazingDrive, TrainEventKind::GrazingBack]) },
        Item { label: "branch", value: Value::Text(vec![end.to_string(), "ended (E)".into()]) },
    ]
}

fn readout_lines(app: &TrainApp, room: usize) -> Vec<String> {
    layout(readout_groups(app), room)
}

fn draw_readout(frame: &mut Frame, app: &TrainApp, area: Rect, lines: Vec<String>) {
    let theme = app.theme();
    let current = app.shown_steady().is_none_or(|(_, current)| current);
    let block = panel(app, &["Readout", if current { "" } else { "updating…" }], area.width);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let text: Vec<Line> = lines
        .into_iter()
        .take(inner.height as usize)
        .map(|l| Line::from(Span::styled(l, theme.fg(theme.foreground))))
        .collect();
    frame.render_widget(Paragraph::new(text).style(theme.base()), inner);
}

fn draw_status(frame: &mut Frame, app: &TrainApp, area: Rect) {
    let theme = app.theme();
    let mut parts: Vec<(String, ratatui::style::Color)> = Vec::new();
    if let Some(took) = app.elapsed() {
        let ms = fit_digits(took.as_secs_f64() * 1e3, 7, 2).unwrap_or_default();
        parts.push((format!(" {} ran in {ms} ms", app.method()), theme.ok));
    }
    if app.busy(Lane::Point) {
        parts.push((" · computing…".into(), theme.warning));
    }
    if app.busy(Lane::Attractors) {
        parts.push((" · attractors…".into(), theme.warning));
    }
    if app.busy(Lane::Curve) {
        let progress = match app.progress(Lane::Curve) {
            Some((done, total)) if total > 0 => format!(" · sweep {done}/{total}"),
            _ => " · sweep…".into(),
        };
        parts.push((progress, theme.warning));
    }
    if let Some(message) = &app.status().message {
        parts.push((format!(" · {message}"), theme.foreground));
    }
    if let Some(error) = &app.status().error {
        parts.push((format!(" · error: {error}"), theme.error));
    }
    // The first part leads with no separator.
    if let Some(first) = parts.first_mut() {
        first.0 = format!(" {}", first.0.trim_start_matches([' ', '·']));
    }
    status_line(frame, theme, parts, area);
}

fn draw_popup(frame: &mut Frame, app: &TrainApp, area: Rect) {
    let theme = app.theme();
    let Some(popup) = app.popup() else { return };
    match popup {
        TrainPopup::Help { scroll } => {
            let width = area.width.min(84);
            let (keys, title) = match app.view() {
                TrainView::Map => (keymap::TRAIN_MAP, "Keys · gear train's map"),
                _ => (keymap::TRAIN, "Keys · gear train"),
            };
            let lines = key_lines(theme, keys, width.saturating_sub(2) as usize);
            draw_scrolled(frame, theme, area, lines, width, title, *scroll);
        }
        TrainPopup::Presets { selected } => {
            let entries = app.picker();
            let rect = centered(
                area,
                area.width.saturating_sub(10).min(110),
                (entries.len() as u16 + 2).min(area.height.saturating_sub(2)),
            );
            let room = rect.width.saturating_sub(2) as usize;
            let shown = rect.height.saturating_sub(2) as usize;
            let first = selected.saturating_sub(shown.saturating_sub(1));
            let name_width = entries.iter().map(|e| width(e.name())).max().unwrap_or(0).min(room / 2);
            let lines: Vec<Line> = entries
                .iter()
                .enumerate()
                .skip(first)
                .take(shown)
                .map(|(i, e)| {
                    let line = format!(" {:<name_width$}  {}", e.name(), e.description());
                    let style = if i == *selected { theme.selected() } else { theme.fg(theme.foreground) };
                    Line::from(Span::styled(format!("{:<room$}", ellipsize(&line, room)), style))
                })
                .collect();
            frame.render_widget(Clear, rect);
            let title = format!("Presets · {} of {}", selected + 1, entries.len());
            frame.render_widget(Paragraph::new(lines).block(panel(app, &[title], rect.width)), rect);
        }
        TrainPopup::Input { text, .. } => {
            let row = app.rows().get(app.focus());
            let name = row.map_or("value", |r| r.labels().1);
            let rect = centered(area, area.width.min(60), 3);
            frame.render_widget(Clear, rect);
            let shown = ellipsize(&format!("{text}▏"), rect.width.saturating_sub(2) as usize);
            frame.render_widget(
                Paragraph::new(shown).block(panel(app, &[format!("{name} · ⏎ apply · esc cancel")], rect.width)),
                rect,
            );
        }
        // Drawn over the charts by the view (it knows where they are).
        TrainPopup::Scales { .. } => {}
        TrainPopup::ScaleBounds { selected, text } => {
            let rect = centered(area, area.width.min(60), 3);
            frame.render_widget(Clear, rect);
            let shown = ellipsize(&format!("{text}▏"), rect.width.saturating_sub(2) as usize);
            let label = app.charts().get(*selected).map_or("", |c| c.label);
            let title = format!("y bounds of {label}: LO HI (nothing: its own) · ⏎ apply · esc back");
            frame.render_widget(Paragraph::new(shown).block(panel(app, &[title], rect.width)), rect);
        }
        TrainPopup::MapAxes { text } => {
            let rect = centered(area, area.width.saturating_sub(4).min(90), 3);
            frame.render_widget(Clear, rect);
            let shown = ellipsize(&format!("{text}▏"), rect.width.saturating_sub(2) as usize);
            let title = "map axes, x then y (KEY=FROM:TO:POINTS) · ⏎ apply · esc cancel";
            frame.render_widget(Paragraph::new(shown).block(panel(app, &[title], rect.width)), rect);
        }
        TrainPopup::SaveAs { text } => {
            let rect = centered(area, area.width.min(60), 3);
            frame.render_widget(Clear, rect);
            let shown = ellipsize(&format!("{text}▏"), rect.width.saturating_sub(2) as usize);
            let title = "save the train as · ⏎ save · esc cancel";
            frame.render_widget(Paragraph::new(shown).block(panel(app, &[title], rect.width)), rect);
        }
        TrainPopup::Overwrite { name } => {
            let rect = centered(area, area.width.min(60), 3);
            frame.render_widget(Clear, rect);
            let text = format!("{name}.toml exists: overwrite it? y / n");
            frame.render_widget(Paragraph::new(text).block(panel(app, &["Save"], rect.width)), rect);
        }
        TrainPopup::Attractors { selected } => attractors::draw(frame, app, area, *selected),
        TrainPopup::Message { text } => {
            let rect_width = area.width.min(80);
            let lines = wrap(text, rect_width.saturating_sub(2) as usize, 20);
            let rect = centered(area, rect_width, lines.len() as u16 + 2);
            frame.render_widget(Clear, rect);
            let body: Vec<Line> = lines.into_iter().map(Line::from).collect();
            frame.render_widget(Paragraph::new(body).block(panel(app, &["Message · esc close"], rect_width)), rect);
        }
    }
}
