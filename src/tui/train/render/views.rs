//! A train's compare, Poincaré and bifurcation views: every method's sweep of the chosen
//! clearance over the range with a table of the methods at w and their agreement with the
//! exact sweep; the exact flow's section of (u_j, u_j') from rest; and u_j at t = nT over the
//! sweep range, up and down. Each says when it is for other parameters or under way.

use super::charts::{draw_plot, over_the_range, placeholder, walls_across};
use super::{TrainApp, CLEARANCE_LABELS};
use crate::tui::jobs::{Lane, DIAGRAM_SAMPLES, SECTION_TRANSIENT};
use crate::tui::layout::Screen;
use crate::tui::render::axes::{bulk, extent};
use crate::tui::render::method_stroke;
use crate::tui::render::number::fit;
use crate::tui::render::plot::{Axis, Mark, Plot, Series};
use crate::tui::render::table::{self, Cell, Column, Row};
use crate::tui::render::text::wrap;
use crate::tui::train::panels::MethodSweep;
use backlash::response::Direction;
use backlash::solution::{Stability, Verdict};
use backlash::train::compare::{agreement, TrainComparison};
use backlash::train::steady::{SweepRow, TrainSteady};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::Frame;

/// The compare table's columns; a row's cells follow this order.
const COLUMNS: [Column; 13] = [
    Column { header: &["method"], drop_order: 0 },
    Column { header: &["ampl.", "A"], drop_order: 1 },
    Column { header: &["Δexact", "ΔA"], drop_order: 2 },
    Column { header: &["missed", "miss"], drop_order: 3 },
    Column { header: &["extra", "xtra"], drop_order: 4 },
    Column { header: &["non-orbits", "none"], drop_order: 5 },
    Column { header: &["verified", "ok"], drop_order: 6 },
    Column { header: &["rows"], drop_order: 12 },
    Column { header: &["worst dist.", "worst"], drop_order: 10 },
    Column { header: &["median dist.", "median"], drop_order: 11 },
    Column { header: &["period", "per."], drop_order: 7 },
    Column { header: &["stable", "st."], drop_order: 8 },
    Column { header: &["ms"], drop_order: 9 },
];

/// The reference the others are measured against: the library's default method for a train,
/// the exact flow (named by the library, so the view names no method).
const EXACT: &str = backlash::train::table::METHOD;

/// A method's row name and short title.
fn names(c: &TrainComparison) -> Vec<String> {
    let short = backlash::METHODS.iter().find(|m| m.name == c.method).map(|m| m.short.to_string());
    std::iter::once(c.method.clone()).chain(short).collect()
}

/// The method's sweep rows among `sweeps`, why it has none, or None while to come (or not a
/// train's method).
fn sweep_of<'a>(sweeps: &[MethodSweep<'a>], method: &str) -> Option<Result<&'a [SweepRow], &'a str>> {
    sweeps.iter().find(|m| m.name == method).and_then(|m| m.rows)
}

/// How the method's sweep agrees with the exact one's in clearance j: missed, extra,
/// non-orbits, verified, its rows, worst and median distance.
fn agreement_cells(app: &TrainApp, sweeps: &[MethodSweep], method: &str, j: usize) -> [Cell; 7] {
    let all = |text: &str| std::array::from_fn(|_| Cell::Text(text.into()));
    let number = |x: Option<f64>| x.map_or(Cell::Text("-".into()), Cell::Number);
    let exact = sweep_of(sweeps, EXACT).and_then(|r| r.ok());
    match (sweep_of(sweeps, method), exact) {
        (Some(Ok(rows)), _) if method == EXACT => {
            let mut cells = all("-");
            cells[4] = Cell::Text(rows.len().to_string());
            cells
        }
        (Some(Ok(rows)), Some(exact)) => {
            let a = agreement(rows, exact, j);
            [
                Cell::Number(a.missed),
                number(a.extra),
                Cell::Text(a.non_orbits.to_string()),
                Cell::Text(a.verified.to_string()),
                Cell::Text(a.rows.to_string()),
                number(a.distance_worst),
                number(a.distance_median),
            ]
        }
        (Some(Err(_)), _) => all("failed"),
        (Some(Ok(_)), None) if sweep_of(sweeps, EXACT).is_some() => all("n/a"),
        _ if app.busy(Lane::Curve) => all("…"),
        _ => all("-"),
    }
}

fn stability_word(s: &TrainSteady) -> &'static str {
    match s.stability {
        Some(Stability::Stable) => "yes",
        Some(Stability::Unstable) => "no",
        Some(Stability::Neutral) => "neutral",
        None => "n/a",
    }
}

/// A method's rows of the table: its numbers at w and over the range; where it has no answer
/// at w, its range's numbers and (`roomy`) a row with why, else only why.
fn table_rows(app: &TrainApp, sweeps: &[MethodSweep], c: &TrainComparison, roomy: bool) -> Vec<Row> {
    let theme = app.theme();
    let j = app.clearance();
    let index = backlash::METHODS.iter().position(|m| m.name == c.method).unwrap_or(0);
    let style = theme.fg(theme.series_color(index));
    let [missed, extra, non_orbits, verified, rows, worst, median] = agreement_cells(app, sweeps, &c.method, j);
    let ms = Cell::Digits(c.seconds * 1e3, 2);
    let cells = |a: Cell, d: Cell, period: Cell, stable: Cell| {
        vec![a, d, missed, extra, non_orbits, verified, rows, worst, median, period, stable, ms]
    };
    let text = |t: &str| Cell::Text(t.into());
    // The row's label names the method: its reason need not.
    let reason = |e: &String| e.strip_prefix(&format!("{}: ", c.title)).unwrap_or(e).to_string();
    match &c.steady {
        Ok(s) => {
            let a = s.clearances.get(j).map_or(text("-"), |m| Cell::Number(m.amplitude));
            let d = match (&c.difference, c.method.as_str()) {
                (_, EXACT) => text("-"),
                (Some(d), _) => d.get(j).map_or(text("-"), |d| Cell::Number(d.amplitude)),
                (None, _) => text("n/a"),
            };
            let period = text(&s.period.map_or("-".into(), |p| p.to_string()));
            vec![Row { label: names(c), label_style: style, cells: Ok(cells(a, d, period, text(stability_word(s)))) }]
        }
        Err(e) if roomy && matches!(sweep_of(sweeps, &c.method), Some(Ok(_))) => vec![
            Row { label: names(c), label_style: style, cells: Ok(cells(text("-"), text("n/a"), text("-"), text("-"))) },
            Row { label: vec![String::new()], label_style: theme.fg(theme.muted), cells: Err(reason(e)) },
        ],
        Err(e) => vec![Row { label: names(c), label_style: style, cells: Err(reason(e)) }],
    }
}

/// Every method's sweep over the range above, the table of the methods at w below.
pub fn draw_compare(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let Some((rows, current)) = app.comparison() else {
        return placeholder(frame, app, area, "Compare", "computing every method…");
    };
    // The methods that take trains first: the one-coordinate ones only say why not.
    let mut ordered: Vec<&TrainComparison> = rows.iter().collect();
    ordered.sort_by_key(|c| !backlash::train::steady::METHODS.contains(&c.method.as_str()));
    let room = (area.width as usize).saturating_sub(14);
    // The sweeps once a frame, for every row.
    let sweeps = app.method_sweeps();
    let mut body: Vec<Row> = ordered.iter().flat_map(|c| table_rows(app, &sweeps, c, true)).collect();
    if body.len() + 3 > (area.height / 2) as usize {
        body = ordered.iter().flat_map(|c| table_rows(app, &sweeps, c, false)).collect();
    }
    let errors: usize = body.iter().filter_map(|r| r.cells.as_ref().err()).map(|e| wrap(e, room, 4).len() - 1).sum();
    let table_height = (3 + (body.len() + errors) as u16).min(area.height / 2);
    let [chart, table_area] = Layout::vertical([Constraint::Min(6), Constraint::Length(table_height)]).areas(area);
    draw_responses(frame, app, screen, chart);
    let w = fit(app.preset().train.omega, 9).map_or("All methods".into(), |w| format!("All methods at ω = {w}"));
    let label = CLEARANCE_LABELS[app.clearance().min(7)];
    let title = [
        w,
        if current { String::new() } else { "updating…".into() },
        format!("{label}; missed, extra: over the sweep"),
    ];
    let block = super::panel(app, &title, table_area.width);
    let inner = block.inner(table_area);
    frame.render_widget(block, table_area);
    table::draw(frame.buffer_mut(), inner, app.theme(), &COLUMNS, &body);
}

/// Each method's sweep of the chosen clearance's amplitude: its orbits as lines (its
/// stroke), unstable ones as dots, rows the exact flow finds no orbit near as `✗` (they
/// never set the scale); the exact method over the others.
fn draw_responses(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let j = app.clearance();
    let sweeps = app.method_sweeps();
    let (mut lines, mut unstable, mut non_orbits) = (Vec::new(), Vec::new(), Vec::new());
    let mut failed = Vec::new();
    for m in sweeps.iter().rev() {
        let rows = match m.rows {
            Some(Ok(rows)) => rows,
            Some(Err(_)) => {
                failed.push(m.name);
                continue;
            }
            None => continue,
        };
        let mut line = Vec::new();
        for direction in [Direction::Up, Direction::Down] {
            let mut ordered: Vec<&SweepRow> = rows.iter().filter(|r| r.direction == direction).collect();
            ordered.sort_by(|a, b| a.omega.total_cmp(&b.omega));
            line.push((f64::NAN, f64::NAN));
            for row in ordered {
                let Some((s, c)) = row.steady.as_ref().ok().and_then(|s| Some((s, s.clearances.get(j)?))) else {
                    line.push((f64::NAN, f64::NAN));
                    continue;
                };
                let at = (row.omega, c.amplitude);
                let checked = s.exact_check.as_ref().map_or(s.verdict, |check| check.verdict);
                match (checked, s.stability) {
                    (Verdict::Orbit, Some(Stability::Unstable)) => unstable.push(at),
                    (Verdict::Orbit, _) => {
                        line.push(at);
                        continue;
                    }
                    (Verdict::None, _) => non_orbits.push(at),
                    // Motion with no period: no curve, and nothing for a check to refute.
                    _ => {}
                }
                line.push((f64::NAN, f64::NAN));
            }
        }
        let series = Series::new(m.name, theme.series_color(m.index), Mark::Line(method_stroke(m.index)), line);
        lines.push(if m.name == EXACT { series.on_top() } else { series });
    }
    // The exact method's line last: over the others.
    lines.sort_by_key(|s| s.on_top);
    let mut series = lines;
    if !unstable.is_empty() {
        series.push(Series::new("unstable", theme.unstable, Mark::Dots, unstable));
    }
    let drawn = |points: &[(f64, f64)]| points.iter().any(|p| p.0.is_finite() && p.1.is_finite());
    let empty = !series.iter().any(|s| drawn(&s.points)) && !drawn(&non_orbits);
    let (x, y, inside) = over_the_range(app, &mut series);
    if !non_orbits.is_empty() {
        let name = format!("no orbit ({})", non_orbits.len());
        series.push(Series::new(name, theme.error, Mark::Glyph('✗'), non_orbits).counted('✗'));
    }
    let label = CLEARANCE_LABELS[j.min(7)];
    // The sweep under way: the first of the computing order not held.
    let running = app
        .compare_curve_keys()
        .into_iter()
        .map(|k| k.solver.method.name())
        .find(|name| sweeps.iter().any(|m| m.name == *name && m.rows.is_none()));
    let progress = match (running.filter(|_| app.busy(Lane::Curve)), app.progress(Lane::Curve)) {
        (Some(name), Some((d, t))) if t > 0 => Some(format!("sweeping {name} {d}/{t}")),
        (Some(name), _) => Some(format!("sweeping {name}…")),
        (None, _) => None,
    };
    if empty {
        let why = progress.unwrap_or_else(|| "no sweep yet".into());
        return placeholder(frame, app, area, "Frequency responses", &why);
    }
    let mut parts = Vec::new();
    parts.extend(progress);
    parts.push(match inside {
        true => format!("Frequency responses · {label} amplitude"),
        false => {
            let w = fit(app.preset().train.omega, 9).unwrap_or_else(|| "…".into());
            format!("{label} amplitude · ω = {w} outside")
        }
    });
    if !failed.is_empty() {
        parts.push(format!("no sweep: {}", failed.join(", ")));
    }
    let short = parts[0].clone();
    let mut plot = Plot::new("train-compare", parts)
        .short(short)
        .x(Axis::fit(x.0, x.1).title("ω [rad/s]"))
        .y(Axis::fit(0.0f64.min(y.0), y.1).title("A"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}

/// The exact flow's section from rest: (u_j, u_j') at t = nT after the transient.
pub fn draw_section(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let title = "Poincaré section";
    let Some((points, whole, current)) = app.section().filter(|(p, _, _)| !p.is_empty()) else {
        let why = if app.busy(Lane::Map) { "computing the first points…" } else { "no section yet" };
        return placeholder(frame, app, area, title, why);
    };
    let train = &app.preset().train;
    let j = app.clearance();
    let dots: Vec<(f64, f64)> = points.iter().map(|z| train.gap(j, z)).collect();
    let (x, y) = extent(dots.iter().copied());
    // An orbit's points gather to round-off of each other: each axis spans at least a
    // thousandth of its values' size (the walls' for u), so they read as the point they are.
    let reach = train
        .clearances
        .get(j)
        .map_or(0.0, |c| [c.drive.clearance(), c.back.clearance()].into_iter().flatten().fold(0.0, f64::max));
    let (x, y) = (at_least(x, reach), at_least(y, 0.0));
    let label = CLEARANCE_LABELS[j.min(7)];
    let progress = match app.progress(Lane::Map) {
        Some((d, t)) if !whole => format!("{d}/{t} points"),
        _ => format!("{} points", dots.len()),
    };
    let mut parts = Vec::new();
    if !current {
        parts.push("updating…".to_string());
    }
    parts.extend([
        format!("{title} {label}, {label}' at t = nT"),
        progress,
        format!("after {SECTION_TRANSIENT} periods from {}", if app.start().is_some() { "the basin" } else { "rest" }),
        "exact flow".into(),
    ]);
    let short = if current { format!("{title} {label}") } else { parts[0].clone() };
    let mut plot = Plot::new("train-section", parts)
        .short(short)
        .x(Axis::fit(x.0, x.1).title(label))
        .y(Axis::fit(y.0, y.1).title(format!("{label}'")));
    if let Some(w) = walls_across(app, j, (x, y)) {
        plot = plot.series(w);
    }
    plot = plot.series(Series::new(label, app.theme().series_color(j), Mark::Dots, dots));
    draw_plot(frame, app, screen, plot, area);
}

/// u_j at t = nT over the sweep range, each column continued from the one before: the up
/// sweep above the down sweep.
pub fn draw_diagram(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let title = "Bifurcation diagram";
    let Some((columns, whole, current)) = app.diagram().filter(|(c, _, _)| !c.is_empty()) else {
        let why = if app.busy(Lane::Map) { "computing the first columns…" } else { "no diagram yet" };
        return placeholder(frame, app, area, title, why);
    };
    let train = &app.preset().train;
    let j = app.clearance();
    let dots = |direction: Direction| -> Vec<(f64, f64)> {
        columns
            .iter()
            .filter(|c| c.direction == direction)
            .flat_map(|c| c.points.iter().map(move |z| (c.omega, train.gap(j, z).0)))
            .collect()
    };
    let label = CLEARANCE_LABELS[j.min(7)];
    let progress = match app.progress(Lane::Map) {
        Some((d, t)) if !whole => format!("{d}/{t} columns"),
        _ => format!("{DIAGRAM_SAMPLES} samples a column"),
    };
    let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    let (up, down) = (dots(Direction::Up), dots(Direction::Down));
    // One y scale for both halves, so that they read against each other.
    let mut probe =
        vec![Series::new("", app.theme().cursor, Mark::Dots, up.iter().chain(&down).copied().collect::<Vec<_>>())];
    let (x, _, _) = over_the_range(app, &mut probe);
    // The bulk of the points in the range sets the scale; those beyond are counted.
    let within = up.iter().chain(&down).filter(|p| p.0 >= x.0 && p.0 <= x.1);
    let (y, clipped) = bulk(within.map(|p| p.1));
    for (name, word, points, part) in
        [("train-diagram-up", "up", up, top), ("train-diagram-down", "down", down, bottom)]
    {
        let mut series = vec![Series::new("", app.theme().series_color(j), Mark::Dots, points).counted('⠂')];
        let (_, _, inside) = over_the_range(app, &mut series);
        let mut parts = Vec::new();
        if !current {
            parts.push("updating…".to_string());
        }
        parts.extend([format!("{title} · {word} sweep"), progress.clone(), format!("{label} at t = nT")]);
        if clipped {
            parts.push("scaled to the bulk".into());
        }
        if !inside {
            let w = fit(app.preset().train.omega, 9).unwrap_or_else(|| "…".into());
            parts.push(format!("ω = {w} outside"));
        }
        let short = if current { format!("{word} sweep") } else { parts[0].clone() };
        let mut plot = Plot::new(name, parts).short(short).x(Axis::fit(x.0, x.1).title("ω")).y(Axis::fit(y.0, y.1));
        plot.series = series;
        draw_plot(frame, app, screen, plot, part);
    }
}

/// `range` widened about its middle to a thousandth of the larger of its ends' size and
/// `scale`, where it is narrower.
fn at_least(range: (f64, f64), scale: f64) -> (f64, f64) {
    let least = 1e-3 * range.0.abs().max(range.1.abs()).max(scale);
    let middle = 0.5 * (range.0 + range.1);
    match range.1 - range.0 < least {
        true => (middle - 0.5 * least, middle + 0.5 * least),
        false => range,
    }
}
