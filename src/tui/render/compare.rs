//! The compare view: every method at the current parameters, their steady orbits overlaid,
//! their harmonics side by side, and a table of differences from the exact method.

use super::super::app::App;
use super::super::sliders::format_number;
use super::axes::{extent, held_axes, ticks_for};
use super::{panel, placeholder, Screen};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Cell, Chart, Dataset, GraphType, LegendPosition, Row, Table};
use ratatui::Frame;

/// A method's points: its name, its index (for colour and marker) and the points.
type Labelled = (String, usize, Vec<(f64, f64)>);

fn markers(app: &App, i: usize) -> Marker {
    // Without colours, methods differ by marker.
    if app.theme().monochrome {
        [Marker::Braille, Marker::Dot, Marker::Block, Marker::HalfBlock, Marker::Bar][i % 5]
    } else {
        Marker::Braille
    }
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(rows) = app.comparison() else {
        return placeholder(frame, app, area, " Compare ", "computing every method…");
    };
    let theme = app.theme();
    let [charts, table_area] = Layout::vertical([Constraint::Percentage(60), Constraint::Min(8)]).areas(area);
    let [orbits_area, harmonics_area] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(charts);
    let period = app.model().period();
    // Two excitation periods of each orbit.
    let orbits: Vec<Labelled> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let s = c.steady.as_ref().ok()?;
            let pts = s
                .orbit
                .states
                .iter()
                .enumerate()
                .map(|(k, z)| (k as f64 * s.orbit.dt, z[0]))
                .take_while(|(t, _)| *t <= 2.0 * period)
                .collect();
            Some((c.method.clone(), i, pts))
        })
        .collect();
    let (x, y) = extent(orbits.iter().flat_map(|o| o.2.iter().copied()));
    let ((xb, xl), (yb, yl)) =
        held_axes(app, screen, "compare", x, y, ticks_for(orbits_area.width, orbits_area.height));
    let datasets: Vec<Dataset> = orbits
        .iter()
        .map(|(name, i, pts)| {
            Dataset::default()
                .name(name.clone())
                .marker(markers(app, *i))
                .graph_type(GraphType::Line)
                .style(theme.fg(theme.series_color(*i)))
                .data(pts)
        })
        .collect();
    let chart = Chart::new(datasets)
        .block(panel(app, " Steady orbits d(t), two periods "))
        .x_axis(
            Axis::default()
                .title(Span::styled("t", theme.fg(theme.muted)))
                .bounds(xb)
                .labels(xl)
                .style(theme.fg(theme.muted)),
        )
        .y_axis(Axis::default().bounds(yb).labels(yl).style(theme.fg(theme.muted)))
        .legend_position(Some(LegendPosition::TopRight))
        .hidden_legend_constraints((Constraint::Ratio(1, 1), Constraint::Ratio(1, 1)));
    frame.render_widget(chart, orbits_area);
    // Harmonics 1..8 in decades, one marker series per method.
    let lines: Vec<Labelled> = rows
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let s = c.steady.as_ref().ok()?;
            let pts = s
                .harmonics
                .iter()
                .take(8)
                .map(|l| (l.order + 0.08 * i as f64 - 0.16, l.amplitude.max(1e-300).log10()))
                .filter(|(_, y)| *y > -9.0)
                .collect();
            Some((c.method.clone(), i, pts))
        })
        .collect();
    let top_decade = lines.iter().flat_map(|l| l.2.iter().map(|p| p.1)).fold(-9.0, f64::max).ceil();
    let bottom = top_decade - 8.0;
    let shifted: Vec<(usize, Vec<(f64, f64)>)> =
        lines.iter().map(|(_, i, pts)| (*i, pts.iter().map(|(x, y)| (*x, (y - bottom).max(0.0))).collect())).collect();
    let datasets: Vec<Dataset> = shifted
        .iter()
        .map(|(i, pts)| {
            Dataset::default()
                .marker(if theme.monochrome { markers(app, *i) } else { Marker::Block })
                .graph_type(GraphType::Scatter)
                .style(theme.fg(theme.series_color(*i)))
                .data(pts)
        })
        .collect();
    let ylabels: Vec<String> = (0..=4).map(|k| format!("1e{}", (bottom + 2.0 * k as f64) as i64)).collect();
    let chart = Chart::new(datasets)
        .block(panel(app, " Harmonics |D_k| "))
        .x_axis(
            Axis::default()
                .bounds([0.0, 8.5])
                .labels(
                    (0..=8)
                        .step_by(2)
                        .map(|k| if k == 0 { "0".to_string() } else { format!("{k}ω") })
                        .collect::<Vec<_>>(),
                )
                .style(theme.fg(theme.muted)),
        )
        .y_axis(Axis::default().bounds([0.0, 8.0]).labels(ylabels).style(theme.fg(theme.muted)));
    frame.render_widget(chart, harmonics_area);
    // The table: harmonics h2, h3 only where there is room.
    let wide = table_area.width >= 75;
    let mut head = vec!["method", "ampl.", "Δ exact", "h1"];
    if wide {
        head.extend(["h2", "h3"]);
    }
    head.extend(["per.", "stable", "ms"]);
    let header = Row::new(head).style(theme.title());
    let body: Vec<Row> = rows
        .iter()
        .enumerate()
        .map(|(i, c)| match &c.steady {
            Ok(s) => {
                // Lines below round-off of the main one read as ~0.
                let main = s.harmonics.first().map_or(0.0, |l| l.amplitude);
                let h = |k: usize| {
                    s.harmonics.get(k).map_or(String::new(), |l| {
                        if l.amplitude < 1e-12 * main {
                            "~0".into()
                        } else {
                            format!("{:.1e}", l.amplitude)
                        }
                    })
                };
                let delta = c.difference.map_or(String::new(), |d| format!("{:+.1e}", d.amplitude));
                let mut cells = vec![
                    Cell::from(Span::styled(c.method.clone(), theme.fg(theme.series_color(i)))),
                    Cell::from(format_number(s.amplitude)),
                    Cell::from(delta),
                    Cell::from(h(0)),
                ];
                if wide {
                    cells.extend([Cell::from(h(1)), Cell::from(h(2))]);
                }
                cells.extend([
                    Cell::from(s.period.map_or("-".into(), |p| p.to_string())),
                    Cell::from(s.stable.map_or("n/a".into(), |b| if b { "yes".into() } else { "no".to_string() })),
                    Cell::from(format!("{:.1}", c.seconds * 1e3)),
                ]);
                Row::new(cells)
            }
            Err(e) => Row::new(vec![
                Cell::from(Span::styled(c.method.clone(), theme.fg(theme.series_color(i)))),
                Cell::from(Span::styled(e.clone(), theme.fg(theme.error))),
            ]),
        })
        .collect();
    let mut widths = vec![Constraint::Length(12), Constraint::Length(8), Constraint::Length(8), Constraint::Length(7)];
    if wide {
        widths.extend([Constraint::Length(7), Constraint::Length(7)]);
    }
    widths.extend([Constraint::Length(4), Constraint::Length(6), Constraint::Length(6)]);
    let table = Table::new(body, widths)
        .header(header)
        .block(panel(
            app,
            format!(" All methods at ω = {} (perturbation neglects damping) ", format_number(app.model().omega)),
        ))
        .style(theme.base());
    frame.render_widget(table, table_area);
}
