//! The frequency response: up and down sweeps, or the continuation branch with its unstable
//! parts drawn apart and its folds marked, and a cursor at the current w.

use super::super::app::App;
use super::axes::{extent, held_axes, ticks_for};
use super::{panel, placeholder, Screen};
use backlash::response::{BifurcationKind, Curve, SweepPoint};
use ratatui::layout::{Constraint, Rect};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, LegendPosition};
use ratatui::Frame;

/// Points of one stability and period.
type Run = ((Option<bool>, Option<u32>), Vec<(f64, f64)>);

/// One line or scatter of the chart: name, colour, marker, kind, points.
type Trace = (String, ratatui::style::Color, Marker, GraphType, Vec<(f64, f64)>);

/// Runs of consecutive points with the same stability, for separate line datasets.
fn runs(points: &[&SweepPoint]) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    for p in points {
        let key = (p.stable, p.period);
        match out.last_mut() {
            Some((k, run)) if *k == key => run.push((p.omega, p.amplitude)),
            last => {
                // A change of stability starts at the previous run's last point, so the line is
                // unbroken; a new period is a separate branch.
                let joined = last.filter(|(k, _)| k.1 == p.period).and_then(|(_, r)| r.last().copied());
                let mut run: Vec<(f64, f64)> = joined.into_iter().collect();
                run.push((p.omega, p.amplitude));
                out.push((key, run));
            }
        }
    }
    out
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    if app.sweep_points().is_empty() {
        let why = if app.status().computing { "sweeping…" } else { "no sweep yet" };
        return placeholder(frame, app, area, " Frequency response ", why);
    }
    let pick = |c: Curve| -> Vec<&SweepPoint> { app.sweep_points().iter().filter(|p| p.curve == c).collect() };
    let mut series: Vec<Trace> = Vec::new();
    let line = |pts: &[&SweepPoint]| pts.iter().map(|p| (p.omega, p.amplitude)).collect::<Vec<_>>();
    let up = pick(Curve::UP);
    let down = pick(Curve::DOWN);
    if !up.is_empty() {
        series.push(("up".into(), theme.up, Marker::Braille, GraphType::Line, line(&up)));
    }
    if !down.is_empty() {
        series.push(("down".into(), theme.down, Marker::Braille, GraphType::Line, line(&down)));
    }
    let branch = pick(Curve::Branch);
    let mut named = (false, false, false);
    for ((stable, period), run) in runs(&branch) {
        let (name, color, marker) = match (stable, period) {
            (_, Some(p)) if p > 1 => {
                (if named.2 { String::new() } else { format!("period {p}") }, theme.down, Marker::Braille)
            }
            (Some(false), _) => (if named.1 { String::new() } else { "unstable".into() }, theme.unstable, Marker::Dot),
            _ => (if named.0 { String::new() } else { "stable".into() }, theme.up, Marker::Braille),
        };
        match (stable, period) {
            (_, Some(p)) if p > 1 => named.2 = true,
            (Some(false), _) => named.1 = true,
            _ => named.0 = true,
        }
        series.push((name, color, marker, GraphType::Line, run));
    }
    for (d, name, color) in [(Curve::InPhase, "in phase", theme.up), (Curve::OutOfPhase, "out of phase", theme.down)] {
        let pts = pick(d);
        if !pts.is_empty() {
            series.push((name.into(), color, Marker::Braille, GraphType::Scatter, line(&pts)));
        }
    }
    let marks: Vec<(f64, f64)> =
        app.response().iter().flat_map(|r| r.bifurcations.iter().map(|b| (b.omega, b.amplitude))).collect();
    let (x, y) = extent(series.iter().flat_map(|s| s.4.iter().copied()));
    let x = (x.0.min(app.sweep().from).min(app.model().omega), x.1.max(app.sweep().to).max(app.model().omega));
    let y = (0.0f64.min(y.0), y.1);
    let ((xb, xl), (yb, yl)) = held_axes(app, screen, "frequency", x, y, ticks_for(area.width, area.height));
    let cursor = [(app.model().omega, yb[0]), (app.model().omega, yb[1])];
    let mut datasets: Vec<Dataset> = series
        .iter()
        .map(|(name, color, marker, kind, data)| {
            let d = Dataset::default().marker(*marker).graph_type(*kind).style(theme.fg(*color)).data(data);
            if name.is_empty() {
                d
            } else {
                d.name(name.clone())
            }
        })
        .collect();
    if !marks.is_empty() {
        datasets.push(
            Dataset::default()
                .marker(Marker::Block)
                .graph_type(GraphType::Scatter)
                .style(theme.fg(theme.warning))
                .data(&marks)
                .name("fold / doubling"),
        );
    }
    datasets.push(
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(theme.fg(theme.cursor))
            .data(&cursor)
            .name(format!("ω = {}", super::super::sliders::format_number(app.model().omega))),
    );
    let progress = match app.status().progress {
        Some((done, total)) if app.status().computing && total > 0 => format!(" · {done}/{total}"),
        _ if app.status().computing => " · …".into(),
        _ => String::new(),
    };
    let folds = app.response().map_or(0, |r| r.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).count());
    let fold_note = if folds > 0 { format!(" · {folds} folds") } else { String::new() };
    let chart = Chart::new(datasets)
        .block(panel(app, format!(" Frequency response{fold_note}{progress} ")))
        .x_axis(
            Axis::default()
                .title(Span::styled("ω [rad/s]", theme.fg(theme.muted)))
                .bounds(xb)
                .labels(xl)
                .style(theme.fg(theme.muted)),
        )
        .y_axis(Axis::default().bounds(yb).labels(yl).style(theme.fg(theme.muted)))
        .legend_position(Some(LegendPosition::TopRight))
        .hidden_legend_constraints((Constraint::Ratio(1, 2), Constraint::Ratio(2, 3)));
    frame.render_widget(chart, area);
}
