//! The phase plane (d, d') of the steady motion with its Poincare points.

use super::super::app::App;
use super::axes::{draw_plot, extent};
use super::plot::{Axis, Mark, Plot, Series, Stroke};
use super::{placeholder, Screen};
use ratatui::layout::Rect;
use ratatui::Frame;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, "Phase plane", "computing…");
    };
    let theme = app.theme();
    let orbit: Vec<(f64, f64)> = main.steady.orbit.states.iter().map(|s| (s[0], s[1])).collect();
    let poincare: Vec<(f64, f64)> = main.poincare.iter().map(|s| (s[0], s[1])).collect();
    let (x, y) = extent(orbit.iter().chain(&poincare).copied());
    let (b_plus, b_minus) = (app.model().drive_clearance, app.model().back_clearance);
    let period = match main.steady.period {
        Some(p) => format!("period {p}"),
        None => "no period found".to_string(),
    };
    let stability = match main.steady.stable {
        Some(true) => "stable",
        Some(false) => "unstable",
        None => "",
    };
    let mut plot = Plot::new("phase", vec!["Phase plane d, d'".to_string(), period, stability.to_string()])
        .short("Phase plane")
        .x(Axis::fit(x.0, x.1).title("d"))
        .y(Axis::fit(y.0, y.1));
    // The walls |d| = b where they cross the orbit's range: one dotted series, clipped.
    let span = (y.1 - y.0).max(1e-300) * 10.0;
    let mut walls = Vec::new();
    for wall in [b_plus, -b_minus] {
        if b_plus + b_minus > 0.0 && wall > x.0 && wall < x.1 {
            walls.extend([(wall, y.0 - span), (wall, y.1 + span), (f64::NAN, f64::NAN)]);
        }
    }
    if !walls.is_empty() {
        plot = plot.series(Series::new("|d| = b", theme.band, Mark::Line(Stroke::Dotted), walls));
    }
    let mark = if main.steady.period.is_none() { Mark::Dots } else { Mark::Line(Stroke::Solid) };
    plot = plot
        .series(Series::new(main.method.clone(), theme.series_color(app.method()), mark, orbit))
        .series(Series::new("Poincaré", theme.cursor, Mark::Glyph('■'), poincare));
    draw_plot(frame, app, screen, plot, area);
}
