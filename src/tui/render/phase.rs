//! The phase plane (d, d') of the steady motion with its Poincare points.

use super::super::app::App;
use super::axes::{draw_plot, extent};
use super::plot::{Axis, Mark, Plot, Series, Stroke};
use super::{placeholder, Screen};
use ratatui::layout::Rect;
use ratatui::Frame;

/// The walls d = b+ and d = -b- where they cross the shown range: one dotted series, clipped.
pub fn walls<'a>(app: &App, x: (f64, f64), y: (f64, f64)) -> Option<Series<'a>> {
    let (b_plus, b_minus) = (app.model().drive_clearance, app.model().back_clearance);
    let span = (y.1 - y.0).max(1e-300) * 10.0;
    let mut walls = Vec::new();
    for wall in [b_plus, -b_minus] {
        if b_plus + b_minus > 0.0 && wall > x.0 && wall < x.1 {
            walls.extend([(wall, y.0 - span), (wall, y.1 + span), (f64::NAN, f64::NAN)]);
        }
    }
    let theme = app.theme();
    let name = if app.model().transmission_error.is_empty() { "|d| = b" } else { "|u| = b" };
    (!walls.is_empty()).then(|| Series::new(name, theme.band, Mark::Line(Stroke::Dotted), walls).guide())
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, "Phase plane", "computing…");
    };
    let theme = app.theme();
    // With a transmission error contact is at u = d - e(t) = b+ or -b-: the plane of
    // (u, u') has the fixed walls (Kahraman and Singh's coordinates).
    let model = app.model();
    let te = !model.transmission_error.is_empty();
    let relative = |t: f64, s: &backlash::State| -> (f64, f64) {
        if te {
            let e = model.transmission_error_at(t);
            (s[0] - e[0], s[1] - e[1])
        } else {
            (s[0], s[1])
        }
    };
    let dt = main.steady.orbit.dt;
    let orbit: Vec<(f64, f64)> =
        main.steady.orbit.states.iter().enumerate().map(|(k, s)| relative(k as f64 * dt, s)).collect();
    // Poincaré points are at whole excitation periods, where e(t) = e(0).
    let poincare: Vec<(f64, f64)> = main.poincare.iter().map(|s| relative(0.0, s)).collect();
    let (x, y) = extent(orbit.iter().chain(&poincare).copied());
    let period = match main.steady.period {
        Some(p) => format!("period {p}"),
        None => "no period found".to_string(),
    };
    let stability = match main.steady.stable {
        Some(true) => "stable",
        Some(false) => "unstable",
        None => "",
    };
    // A frequency-domain method's stability is the exact flow's: it says so.
    let flow =
        if main.steady.details.contains_key("stability_from") && !stability.is_empty() { " (exact flow)" } else { "" };
    let updating = if app.main_is_current() { "" } else { "updating…" };
    let mut plot = Plot::new(
        "phase",
        vec![
            if te { "Phase plane u = d - e, u'" } else { "Phase plane d, d'" }.to_string(),
            period,
            format!("{stability}{flow}"),
            updating.to_string(),
        ],
    )
    .short("Phase plane")
    .x(Axis::fit(x.0, x.1).title(if te { "u = d - e" } else { "d" }))
    .y(Axis::fit(y.0, y.1).title(if te { "u'" } else { "d'" }));
    if let Some(w) = walls(app, x, y) {
        plot = plot.series(w);
    }
    let periodic = main.steady.period.is_some();
    let mark = if periodic { Mark::Line(Stroke::Solid) } else { Mark::Dots };
    plot = plot.series(Series::new(main.method.clone(), theme.series_color(app.method()), mark, orbit));
    // A periodic orbit's few Poincare points as marks; a chaotic set's are the Poincare view's.
    if periodic {
        plot = plot.series(Series::new("Poincaré", theme.cursor, Mark::Glyph('■'), poincare));
    }
    draw_plot(frame, app, screen, plot, area);
}
