//! The phase plane (d, d') of the steady motion with its Poincare points.

use super::super::app::App;
use super::axes::{extent, held_axes, ticks_for};
use super::{panel, placeholder, Screen};
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};
use ratatui::Frame;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, " Phase plane ", "computing…");
    };
    let theme = app.theme();
    let orbit: Vec<(f64, f64)> = main.steady.orbit.states.iter().map(|s| (s[0], s[1])).collect();
    let poincare: Vec<(f64, f64)> = main.poincare.iter().map(|s| (s[0], s[1])).collect();
    let (x, y) = extent(orbit.iter().chain(&poincare).copied());
    let ((xb, xl), (yb, yl)) = held_axes(app, screen, "phase", x, y, ticks_for(area.width, area.height));
    let (b_plus, b_minus) = (app.model().drive_clearance, app.model().back_clearance);
    let walls = [[(b_plus, yb[0]), (b_plus, yb[1])], [(-b_minus, yb[0]), (-b_minus, yb[1])]];
    let mut datasets = Vec::new();
    for wall in &walls {
        if b_plus + b_minus > 0.0 && wall[0].0 > xb[0] && wall[0].0 < xb[1] {
            datasets.push(
                Dataset::default()
                    .marker(Marker::Braille)
                    .graph_type(GraphType::Line)
                    .style(theme.fg(theme.band))
                    .data(wall),
            );
        }
    }
    let kind = if main.steady.period.is_none() { GraphType::Scatter } else { GraphType::Line };
    datasets.push(
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(kind)
            .style(theme.fg(theme.series_color(app.method())))
            .data(&orbit),
    );
    datasets.push(
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(theme.fg(theme.cursor))
            .data(&poincare),
    );
    let period = match main.steady.period {
        Some(1) => "period 1".to_string(),
        Some(p) => format!("period {p}"),
        None => "no period found".to_string(),
    };
    let stability = match main.steady.stable {
        Some(true) => " · stable",
        Some(false) => " · unstable",
        None => "",
    };
    let chart = Chart::new(datasets)
        .block(panel(app, format!(" Phase plane · {period}{stability} · ■ Poincaré ")))
        .x_axis(
            Axis::default()
                .title(Span::styled("d", theme.fg(theme.muted)))
                .bounds(xb)
                .labels(xl)
                .style(theme.fg(theme.muted)),
        )
        .y_axis(
            Axis::default()
                .title(Span::styled("d'", theme.fg(theme.muted)))
                .bounds(yb)
                .labels(yl)
                .style(theme.fg(theme.muted)),
        );
    frame.render_widget(chart, area);
}
