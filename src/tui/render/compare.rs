//! The compare view: every method at the current parameters, their steady orbits overlaid,
//! their harmonics side by side, their frequency responses over the sweep range, and a table
//! of differences from the exact method (at w, and the largest over the range). One legend
//! above the charts tells each method's line and bar fill; a method that does not apply to
//! the model says why in its row.

use super::super::app::App;
use super::super::jobs::Lane;
use super::axes::{draw_plot, extent};
use super::number::fit;
use super::plot::ticks::Tick;
use super::plot::{legend_lines, Axis, LegendItem, Mark, Plot, Series};
use super::table::{self, Cell, Column, Row};
use super::text::wrap;
use super::{method_fill, method_stroke, panel, placeholder, Screen};
use backlash::compare::Comparison;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::Frame;

/// The table's columns; the cells of `table_row` follow this order.
pub const COLUMNS: [Column; 16] = [
    Column { header: &["method"], drop_order: 0 },
    Column { header: &["ampl.", "A"], drop_order: 1 },
    Column { header: &["Δexact", "ΔA"], drop_order: 2 },
    Column { header: &["missed", "miss"], drop_order: 3 },
    Column { header: &["extra", "xtra"], drop_order: 4 },
    Column { header: &["non-orbits", "none"], drop_order: 5 },
    Column { header: &["verified", "ok"], drop_order: 6 },
    Column { header: &["rows"], drop_order: 14 },
    Column { header: &["worst dist.", "worst"], drop_order: 10 },
    Column { header: &["median dist.", "median"], drop_order: 11 },
    Column { header: &["h1"], drop_order: 6 },
    Column { header: &["h2"], drop_order: 12 },
    Column { header: &["h3"], drop_order: 13 },
    Column { header: &["period", "per."], drop_order: 7 },
    Column { header: &["stable", "st."], drop_order: 8 },
    Column { header: &["ms"], drop_order: 9 },
];

/// A method's name and its short title, for narrow places.
fn names(c: &Comparison) -> Vec<String> {
    let short = backlash::METHODS.iter().find(|m| m.name == c.method).map(|m| m.short.to_string());
    std::iter::once(c.method.clone()).chain(short).collect()
}

/// How method i's response agrees with the exact one's over the range: missed, extra,
/// non-orbits, verified, all its rows, and the worst and median distance of its verified
/// points, as cells.
fn agreement_cells(app: &App, i: usize) -> [Cell; 7] {
    let all = |text: &str| std::array::from_fn(|_| Cell::Text(text.into()));
    let number = |x: Option<f64>| x.map_or(Cell::Text("-".into()), Cell::Number);
    match app.curve_entry(i) {
        Some(e) => match (&e.result.response, e.agreement) {
            (Ok(response), Some(a)) => [
                Cell::Number(a.missed),
                number(a.extra),
                Cell::Text(a.non_orbits.to_string()),
                Cell::Text(a.verified.to_string()),
                Cell::Text(response.points.len().to_string()),
                number(a.distance_worst),
                number(a.distance_median),
            ],
            (Ok(_), None) => all("n/a"),
            (Err(_), _) => all("failed"),
        },
        None if app.busy(Lane::Curve) => all("…"),
        None => all("-"),
    }
}

/// Method i has an answer over the range, whatever it said at w.
fn has_range(app: &App, i: usize) -> bool {
    app.curve_entry(i).is_some_and(|e| e.result.response.is_ok() && e.agreement.is_some())
}

/// A method's row; where it has no answer at w but one over the range, its range's numbers and
/// then (`roomy`) a row with why it has none at w, else only why.
fn table_rows(app: &App, c: &Comparison, roomy: bool) -> Vec<Row> {
    let theme = app.theme();
    let i = backlash::METHODS.iter().position(|m| m.name == c.method).unwrap_or(0);
    let cells = |first: [Cell; 2], rest: [Cell; 6]| -> Vec<Cell> {
        let [missed, extra, non_orbits, verified, rows, worst, median] = agreement_cells(app, i);
        let [a, d] = first;
        let [h1, h2, h3, period, stable, ms] = rest;
        vec![a, d, missed, extra, non_orbits, verified, rows, worst, median, h1, h2, h3, period, stable, ms]
    };
    let ms = Cell::Digits(c.seconds * 1e3, 2);
    match &c.steady {
        Ok(s) => {
            // Lines below round-off of the main one read as ~0.
            let main = s.harmonics.first().map_or(0.0, |l| l.amplitude);
            let h = |k: usize| match s.harmonics.get(k) {
                Some(l) if l.amplitude < 1e-12 * main => Cell::Text("~0".into()),
                Some(l) => Cell::Number(l.amplitude),
                None => Cell::Text("-".into()),
            };
            let first = [
                Cell::Number(s.amplitude),
                c.difference.map_or(Cell::Text("n/a".into()), |d| Cell::Number(d.amplitude)),
            ];
            let period = Cell::Text(s.period.map_or("-".into(), |p| p.to_string()));
            let stable = Cell::Text(s.stable.map_or("n/a", |b| if b { "yes" } else { "no" }).into());
            let cells = cells(first, [h(0), h(1), h(2), period, stable, ms]);
            vec![Row { label: names(c), label_style: theme.fg(theme.series_color(i)), cells: Ok(cells) }]
        }
        Err(e) if roomy && has_range(app, i) => {
            let none = || Cell::Text("-".into());
            let first = [Cell::Text("-".into()), Cell::Text("n/a".into())];
            let cells = cells(first, [none(), none(), none(), none(), none(), ms]);
            vec![
                Row { label: names(c), label_style: theme.fg(theme.series_color(i)), cells: Ok(cells) },
                Row { label: vec![String::new()], label_style: theme.fg(theme.muted), cells: Err(e.clone()) },
            ]
        }
        Err(e) => vec![Row { label: names(c), label_style: theme.fg(theme.series_color(i)), cells: Err(e.clone()) }],
    }
}

/// Each method's line sample and bar fill, with its name (short names when the full ones
/// need more than one line); `n/a` where the method has neither a point nor a curve, `off`
/// where its curves are hidden.
fn legend(app: &App, rows: &[Comparison], room: usize) -> Vec<ratatui::text::Line<'static>> {
    let theme = app.theme();
    let items = |short: bool| -> Vec<LegendItem> {
        rows.iter()
            .enumerate()
            .map(|(i, c)| {
                let name = names(c).pop().filter(|_| short).unwrap_or_else(|| c.method.clone());
                let curve = app.curve_entry(i).map(|e| e.result.response.is_ok());
                let name = if app.curve_hidden(i) {
                    format!("{name} off")
                } else if c.steady.is_err() && curve != Some(true) {
                    format!("{name} n/a")
                } else {
                    name
                };
                let color = if app.curve_hidden(i) { theme.muted } else { theme.series_color(i) };
                LegendItem {
                    sample: format!("{}{}", Mark::Line(method_stroke(i)).sample(), method_fill(i)),
                    color,
                    name,
                }
            })
            .collect()
    };
    let full = legend_lines(&items(false), room, theme);
    if full.len() <= 1 {
        full
    } else {
        legend_lines(&items(true), room, theme)
    }
}

/// Where each legend entry of `lines` (drawn from `area`'s top left) lies, for the mouse:
/// an entry is its sample span and its name span, entries apart by a two-space span.
fn legend_hits(lines: &[ratatui::text::Line], area: Rect) -> Vec<(Rect, usize)> {
    let mut out = Vec::new();
    let mut item = 0;
    for (row, line) in lines.iter().enumerate() {
        let mut x = area.x;
        let mut start = None;
        for span in &line.spans {
            let w = super::text::width(&span.content) as u16;
            if span.content == "  " {
                x += w;
                continue;
            }
            match start.take() {
                None => start = Some(x),
                Some(s) => {
                    out.push((Rect { x: s, y: area.y + row as u16, width: x + w - s, height: 1 }, item));
                    item += 1;
                }
            }
            x += w;
        }
    }
    out
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(rows) = app.comparison() else {
        return placeholder(frame, app, area, "Compare", "computing every method…");
    };
    let theme = app.theme();
    let legend = legend(app, rows, area.width as usize);
    // A row that failed takes the lines its reason wraps to.
    let room = (area.width as usize).saturating_sub(14);
    let mut body: Vec<Row> = rows.iter().flat_map(|c| table_rows(app, c, true)).collect();
    if body.len() + 3 > (area.height / 2) as usize {
        // No room for a line more: a method with no answer at w says why in its own row (its
        // numbers over the range go), every method keeps its row.
        body = rows.iter().flat_map(|c| table_rows(app, c, false)).collect();
    }
    let errors: usize = body.iter().filter_map(|r| r.cells.as_ref().err()).map(|e| wrap(e, room, 4).len() - 1).sum();
    let table_height = (3 + (body.len() + errors) as u16).min(area.height / 2);
    let [legend_area, charts, table_area] = Layout::vertical([
        Constraint::Length(legend.len() as u16),
        Constraint::Min(6),
        Constraint::Length(table_height),
    ])
    .areas(area);
    for (i, line) in legend.iter().enumerate() {
        frame.buffer_mut().set_line(legend_area.x, legend_area.y + i as u16, line, legend_area.width);
    }
    screen.legend = legend_hits(&legend, legend_area);
    let halves = [Constraint::Percentage(55), Constraint::Percentage(45)];
    if charts.height >= 16 {
        // Orbits and harmonics at w above, the responses over the range below.
        let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(charts);
        let [orbits_area, harmonics_area] = Layout::horizontal(halves).areas(top);
        draw_orbits(frame, app, screen, rows, orbits_area);
        draw_harmonics(frame, app, screen, rows, harmonics_area);
        super::responses::draw(frame, app, screen, bottom);
    } else {
        // Short: the responses take the orbits' place.
        let [responses_area, harmonics_area] = Layout::horizontal(halves).areas(charts);
        super::responses::draw(frame, app, screen, responses_area);
        draw_harmonics(frame, app, screen, rows, harmonics_area);
    }
    let updating = if app.comparison_is_current() { "" } else { "updating…" };
    let title = [
        fit(app.model().omega, 9).map_or("All methods".into(), |w| format!("All methods at ω = {w}")),
        updating.to_string(),
        "Δsweep: largest |ΔA| over the sweep".to_string(),
        "perturbation neglects damping".to_string(),
    ];
    let block = panel(app, &title, table_area.width);
    let inner = block.inner(table_area);
    frame.render_widget(block, table_area);
    table::draw(frame.buffer_mut(), inner, theme, &COLUMNS, &body);
}

/// Two excitation periods of each steady orbit.
fn draw_orbits(frame: &mut Frame, app: &App, screen: &mut Screen, rows: &[Comparison], area: Rect) {
    let period = app.model().period();
    let theme = app.theme();
    // The exact orbit last, over the others.
    let order = (1..rows.len()).chain((!rows.is_empty()).then_some(0));
    let series: Vec<Series> = order
        .map(|i| (i, &rows[i]))
        .filter(|(i, _)| !app.curve_hidden(*i))
        .filter_map(|(i, c)| {
            let s = c.steady.as_ref().ok()?;
            let pts: Vec<(f64, f64)> = s
                .orbit
                .states
                .iter()
                .enumerate()
                .map(|(k, z)| (k as f64 * s.orbit.dt, z[0]))
                .take_while(|(t, _)| *t <= 2.0 * period)
                .collect();
            let line = Series::new(c.method.clone(), theme.series_color(i), Mark::Line(method_stroke(i)), pts);
            Some(if i == 0 { line.on_top() } else { line })
        })
        .collect();
    let (x, y) = extent(series.iter().flat_map(|s| s.points.iter().copied()));
    let updating = if app.comparison_is_current() { "" } else { "updating…" };
    let title = vec!["Steady orbits d(t)".to_string(), updating.into(), "two periods".to_string()];
    let mut plot = Plot::new("compare", title)
        .short("Orbits")
        .x(Axis::fit(x.0, x.1).title("t [s]"))
        .y(Axis::fit(y.0, y.1).title("d"))
        .legend(Vec::new());
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}

/// Harmonics 1..K in decades, the methods' bars side by side at each k w.
fn draw_harmonics(frame: &mut Frame, app: &App, screen: &mut Screen, rows: &[Comparison], area: Rect) {
    let theme = app.theme();
    let n = rows.len().max(1);
    // Bars of every method and a blank per harmonic, in the data's width (borders and the
    // decade labels off).
    let columns = area.width.saturating_sub(7) as usize;
    let orders = (columns / (n + 1)).clamp(1, 8);
    let amplitudes = |c: &Comparison| -> Vec<(f64, f64)> {
        c.steady.as_ref().map_or(Vec::new(), |s| {
            s.harmonics.iter().take(orders).map(|l| (l.order, l.amplitude.max(1e-300).log10())).collect()
        })
    };
    let top = rows.iter().flat_map(amplitudes).map(|p| p.1).fold(-9.0, f64::max).ceil() as i32;
    let bottom = top - 8;
    let mut plot = Plot::new("harmonics", vec!["Harmonics |D_k|".to_string(), format!("k ≤ {orders}")])
        .short("|D_k|")
        .x(Axis::fixed([0.5, orders as f64 + 0.5])
            .ticks((1..=orders).map(|k| Tick { value: k as f64, label: format!("{k}ω") }).collect()))
        .y(Axis::decades(bottom, top))
        .legend(Vec::new());
    // A hidden method's bars go with its curves (its place stays empty).
    for (i, c) in rows.iter().enumerate().filter(|(i, _)| !app.curve_hidden(*i)) {
        let offset = i as i16 - (n / 2) as i16;
        let mark = Mark::Columns { fill: method_fill(i), offset };
        plot = plot.series(Series::new(c.method.clone(), theme.series_color(i), mark, amplitudes(c)));
    }
    draw_plot(frame, app, screen, plot, area);
}
