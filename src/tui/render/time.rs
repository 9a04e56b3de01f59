//! The time response d(t) with the clearance band |d| <= b marked.

use super::super::app::App;
use super::axes::{draw_plot, extent};
use super::number::fit;
use super::plot::{Axis, Mark, Plot, Series, Stroke};
use super::{placeholder, Screen};
use ratatui::layout::Rect;
use ratatui::Frame;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, "Time response", "computing…");
    };
    let theme = app.theme();
    let points: Vec<(f64, f64)> = main.times.iter().zip(&main.states).map(|(t, s)| (*t, s[0])).collect();
    let (b_plus, b_minus) = (app.model().drive_clearance, app.model().back_clearance);
    let (x, mut y) = extent(points.iter().copied());
    // Show the band when it is near the motion.
    let b = b_plus.max(b_minus);
    let band_shown = b > 0.0 && b < 3.0 * y.1.abs().max(y.0.abs());
    if band_shown {
        y = (y.0.min(-b_minus), y.1.max(b_plus));
    }
    let [d0, v0] = app.initial();
    let kind = match (main.transient, d0 == 0.0 && v0 == 0.0) {
        (false, _) => "periodic approx., no transient".to_string(),
        (true, true) => "from rest".to_string(),
        (true, false) => {
            let n = |x: f64| fit(x, 7).unwrap_or_else(|| "…".into());
            format!("from ({}, {})", n(d0), n(v0))
        }
    };
    let updating = if app.main_is_current() { "" } else { "updating…" };
    let mut plot = Plot::new("time", vec!["d(t)".to_string(), kind, updating.to_string()])
        .x(Axis::fit(x.0, x.1).title("t [s]"))
        .y(Axis::fit(y.0, y.1));
    if band_shown {
        // Both walls as one dotted series, broken between them; clipped to the axes.
        let (x0, x1) = (x.0 - (x.1 - x.0), x.1 + (x.1 - x.0));
        let band = vec![(x0, b_plus), (x1, b_plus), (f64::NAN, f64::NAN), (x0, -b_minus), (x1, -b_minus)];
        plot = plot.series(Series::new("|d| = b", theme.band, Mark::Line(Stroke::Dotted), band));
    }
    plot = plot.series(Series::new(
        main.method.clone(),
        theme.series_color(app.method()),
        Mark::Line(Stroke::Solid),
        points,
    ));
    draw_plot(frame, app, screen, plot, area);
}
