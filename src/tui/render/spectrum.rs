//! The spectrum of the steady response, amplitude in decades, the harmonics of w labelled.

use super::super::app::App;
use super::{panel, placeholder};
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};
use ratatui::Frame;

/// Decades shown below the largest line.
const DECADES: f64 = 8.0;

pub fn draw(frame: &mut Frame, app: &App, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, " Spectrum ", "computing…");
    };
    let theme = app.theme();
    let w = app.model().omega;
    let s = &main.spectrum;
    // Harmonics 0..=K of w on the x axis: labels land on each k w.
    let top_order = if area.width >= 60 { 8.0 } else { 5.0 };
    let biggest = s.amplitudes.iter().skip(1).cloned().fold(1e-300, f64::max).log10().ceil();
    let floor = biggest - DECADES;
    let bars: Vec<(f64, f64)> = s
        .frequencies
        .iter()
        .zip(&s.amplitudes)
        .map(|(f, a)| (f / w, a.max(1e-300).log10()))
        .filter(|(x, y)| *x > 0.0 && *x <= top_order + 0.25 && *y > floor)
        .collect();
    let yb = [floor, biggest];
    let decades = (yb[1] - yb[0]).round().max(1.0);
    let step = if decades > 6.0 { 2.0 } else { 1.0 };
    let ylabels: Vec<String> =
        (0..=(decades / step) as usize).map(|i| format!("1e{}", (yb[0] + i as f64 * step) as i64)).collect();
    let yb = [yb[0], yb[0] + step * (ylabels.len() - 1) as f64];
    let xlabels: Vec<String> =
        (0..=top_order as usize).map(|k| if k == 0 { "0".into() } else { format!("{k}ω") }).collect();
    // Bars rise from the floor: shift so the chart's zero is the floor.
    let shifted: Vec<(f64, f64)> = bars.iter().map(|(x, y)| (*x, *y - yb[0])).collect();
    let datasets = vec![Dataset::default()
        .marker(Marker::Braille)
        .graph_type(GraphType::Bar)
        .style(theme.fg(theme.series_color(app.method())))
        .data(&shifted)];
    let note = if main.full_spectrum { "" } else { " · main components only" };
    let sub = main.steady.subharmonic_half.amplitude;
    let half = if sub > 1e-9 * main.steady.harmonics[0].amplitude.max(1e-300) {
        format!(" · ω/2 {}", super::super::sliders::format_number(sub))
    } else {
        String::new()
    };
    let chart = Chart::new(datasets)
        .block(panel(app, format!(" Spectrum |D|{note}{half} ")))
        .x_axis(
            Axis::default()
                .title(Span::styled("frequency", theme.fg(theme.muted)))
                .bounds([0.0, top_order])
                .labels(xlabels)
                .style(theme.fg(theme.muted)),
        )
        .y_axis(Axis::default().bounds([0.0, yb[1] - yb[0]]).labels(ylabels).style(theme.fg(theme.muted)));
    frame.render_widget(chart, area);
}
