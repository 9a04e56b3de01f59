//! The time response d(t) with the clearance band |d| <= b marked.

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
        return placeholder(frame, app, area, " Time response ", "computing…");
    };
    let theme = app.theme();
    let points: Vec<(f64, f64)> = main.times.iter().zip(&main.states).map(|(t, s)| (*t, s[0])).collect();
    let (b_plus, b_minus) = (app.model().drive_clearance, app.model().back_clearance);
    let (x, mut y) = extent(points.iter().copied());
    // Show the band when it is near the motion.
    let b = b_plus.max(b_minus);
    if b > 0.0 && b < 3.0 * y.1.abs().max(y.0.abs()) {
        y = (y.0.min(-b_minus), y.1.max(b_plus));
    }
    let ticks = ticks_for(area.width, area.height);
    let ((xb, xl), (yb, yl)) = held_axes(app, screen, "time", x, y, ticks);
    let band_top = [(xb[0], b_plus), (xb[1], b_plus)];
    let band_bottom = [(xb[0], -b_minus), (xb[1], -b_minus)];
    let mut datasets = vec![];
    if b > 0.0 {
        datasets.push(
            Dataset::default()
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(theme.fg(theme.band))
                .data(&band_top)
                .name("|d| = b"),
        );
        datasets.push(
            Dataset::default()
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(theme.fg(theme.band))
                .data(&band_bottom),
        );
    }
    datasets.push(
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.fg(theme.series_color(app.method())))
            .data(&points)
            .name(main.method.clone()),
    );
    let kind = if main.transient { "from rest" } else { "periodic approx., no transient" };
    let chart = Chart::new(datasets)
        .block(panel(app, format!(" d(t) {kind} ")))
        .x_axis(
            Axis::default()
                .title(Span::styled("t [s]", theme.fg(theme.muted)))
                .bounds(xb)
                .labels(xl)
                .style(theme.fg(theme.muted)),
        )
        .y_axis(
            Axis::default()
                .title(Span::styled("d [rad]", theme.fg(theme.muted)))
                .bounds(yb)
                .labels(yl)
                .style(theme.fg(theme.muted)),
        )
        .legend_position(Some(ratatui::widgets::LegendPosition::TopRight))
        .hidden_legend_constraints((
            ratatui::layout::Constraint::Ratio(1, 2),
            ratatui::layout::Constraint::Ratio(1, 3),
        ));
    frame.render_widget(chart, area);
}
