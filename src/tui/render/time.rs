//! The time response d(t) with the contact boundaries marked: |d| = b, or with a static
//! transmission error the moving ones d = e(t) + b+ and d = e(t) - b- (contact is at
//! u = d - e = b+ or -b-), and each impact (u entering contact) as `•`.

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
        .y(Axis::fit(y.0, y.1).title("d"));
    let te = !app.model().transmission_error.is_empty();
    if band_shown && te {
        // The boundaries move with e(t): sampled at the response's own times (a few hundred).
        let step = (main.times.len() / 400).max(1);
        let e: Vec<(f64, f64)> =
            main.times.iter().step_by(step).map(|t| (*t, app.model().transmission_error_at(*t)[0])).collect();
        let mut walls: Vec<(f64, f64)> = e.iter().map(|(t, e)| (*t, e + b_plus)).collect();
        walls.push((f64::NAN, f64::NAN));
        walls.extend(e.iter().map(|(t, e)| (*t, e - b_minus)));
        y = extent(walls.iter().copied().chain([(x.0, y.0), (x.0, y.1)])).1;
        plot = plot.y(Axis::fit(y.0, y.1).title("d"));
        plot = plot.series(Series::new("d = e(t) ± b", theme.band, Mark::Line(Stroke::Dotted), walls));
    } else if band_shown {
        // Both walls as one dotted series, broken between them; clipped to the axes.
        let (x0, x1) = (x.0 - (x.1 - x.0), x.1 + (x.1 - x.0));
        let band = vec![(x0, b_plus), (x1, b_plus), (f64::NAN, f64::NAN), (x0, -b_minus), (x1, -b_minus)];
        plot = plot.series(Series::new("|d| = b", theme.band, Mark::Line(Stroke::Dotted), band));
    }
    let impacts = impacts(app, &main.times, &main.states);
    plot = plot.series(Series::new(
        main.method.clone(),
        theme.series_color(app.method()),
        Mark::Line(Stroke::Solid),
        points,
    ));
    // Marks only where they leave the line readable: a few cells apart on average.
    if !impacts.is_empty() && b_plus + b_minus > 0.0 && impacts.len() * 4 <= area.width as usize {
        let name = format!("impact ({})", impacts.len());
        plot = plot.series(Series::new(name, theme.warning, Mark::Glyph('•'), impacts));
    }
    draw_plot(frame, app, screen, plot, area);
}

/// The impacts of a sampled motion: where u = d - e(t) enters contact (rises through b+ or
/// falls through -b-), at the first sample in contact.
pub fn impacts(app: &App, times: &[f64], states: &[backlash::State]) -> Vec<(f64, f64)> {
    let model = app.model();
    let (b_plus, b_minus) = (model.drive_clearance, model.back_clearance);
    let te = !model.transmission_error.is_empty();
    let u = |t: f64, d: f64| if te { d - model.transmission_error_at(t)[0] } else { d };
    let mut out = Vec::new();
    let mut inside_before: Option<bool> = None;
    for (t, s) in times.iter().zip(states) {
        let here = u(*t, s[0]);
        let inside = here <= b_plus && here >= -b_minus;
        if inside_before == Some(true) && !inside {
            out.push((*t, s[0]));
        }
        inside_before = Some(inside);
    }
    out
}
