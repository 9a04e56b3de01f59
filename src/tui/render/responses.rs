//! The compare view's frequency responses: every method's own curves over the sweep range
//! (up and down sweeps, the continuation branch, both perturbation branches), each method in
//! its own line, and the cursor at w (a click sets w).

use super::super::app::App;
use super::super::jobs::Lane;
use super::axes::{draw_plot, extent, extent_within};
use super::number::fit;
use super::plot::{Axis, Mark, Plot, Series};
use super::{method_stroke, Screen};
use backlash::response::{Curve, FrequencyResponse, SweepPoint};
use ratatui::layout::Rect;
use ratatui::Frame;

/// A response's curves as one polyline each, broken by NaN between them and at every point
/// the exact check found no orbit near (never drawn as part of a curve).
pub fn polylines(response: &FrequencyResponse) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for curve in [Curve::UP, Curve::DOWN, Curve::Branch, Curve::InPhase, Curve::OutOfPhase] {
        let on_curve: Vec<&SweepPoint> = response.points.iter().filter(|p| p.curve == curve).collect();
        let points = super::frequency::curve_points(&on_curve);
        if !points.is_empty() {
            if !out.is_empty() {
                out.push((f64::NAN, f64::NAN));
            }
            out.extend(points);
        }
    }
    out
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let n = backlash::METHODS.len();
    let mut series: Vec<Series> = Vec::new();
    let mut done = 0;
    for i in 0..n {
        let Some(entry) = app.curve_entry(i) else { continue };
        done += 1;
        if let Ok(response) = &entry.result.response {
            series.push(Series::new("", theme.series_color(i), Mark::Line(method_stroke(i)), polylines(response)));
        }
    }
    let omega = app.model().omega;
    let all = || series.iter().flat_map(|s| s.points.iter().copied());
    let (x, _) = extent(all());
    let x = (x.0.min(app.sweep().from).min(omega), x.1.max(app.sweep().to).max(omega));
    let mut y = extent_within(all(), x);
    // A method far off the exact response (perturbation's undamped branches near resonance)
    // would flatten the others: the scale stops at twice the exact maximum, and says so.
    let exact_top = series.first().filter(|_| app.curve_entry(0).is_some_and(|e| e.result.response.is_ok()));
    let exact_top = exact_top.map(|s| extent(s.points.iter().copied()).1 .1);
    let mut clipped = String::new();
    if let Some(top) = exact_top.filter(|t| *t > 0.0 && y.1 > 2.0 * t) {
        y.1 = 2.0 * top;
        clipped = "clipped at 2× exact".into();
    }
    let cursor = fit(omega, 9).map_or("ω".to_string(), |w| format!("ω = {w}"));
    series.push(Series::new(cursor, theme.cursor, Mark::Rule('┊'), vec![(omega, 0.0)]));
    let progress = if app.busy(Lane::Curve) {
        let sweep = app.progress(Lane::Curve).map_or(String::new(), |(d, t)| format!(", sweep {d}/{t}"));
        format!("{done}/{n} methods{sweep}")
    } else {
        String::new()
    };
    let mut plot =
        Plot::new("responses", vec!["Frequency responses".to_string(), progress, clipped, "every method".into()])
            .short("A(ω)")
            .x(Axis::fit(x.0, x.1).title("ω"))
            .y(Axis::fit(0.0f64.min(y.0), y.1))
            .legend(Vec::new());
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}
