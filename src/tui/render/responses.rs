//! The compare view's frequency responses: every method's own curves over the sweep range
//! (up and down sweeps, the continuation branch, both perturbation branches), each method in
//! its own line, and the cursor at w (a click sets w). The exact curve is drawn last, in a
//! layer of its own, so no other method hides or recolours it; where a method leaves the
//! exact curve it is marked `◇`, its unstable points are dots and its points with no exact
//! orbit near are `✗` (they never set the scale; those beyond it are counted on the border).
//! Hidden methods (F1-F5, or a click on the legend) are left out.

use super::super::app::App;
use super::super::jobs::Lane;
use super::axes::{draw_plot, extent, extent_within};
use super::plot::{Axis, LegendItem, Mark, Plot, Series};
use super::{method_stroke, Screen};
use backlash::response::{Curve, FrequencyResponse, SweepPoint};
use ratatui::layout::Rect;
use ratatui::Frame;

/// The curves of a response, in the order they are drawn.
const CURVES: [Curve; 5] = [Curve::UP, Curve::DOWN, Curve::Branch, Curve::InPhase, Curve::OutOfPhase];

/// A response's curves as one polyline each, broken by NaN between them and at every point
/// the exact check found no orbit near (never drawn as part of a curve).
pub fn polylines(response: &FrequencyResponse) -> Vec<(f64, f64)> {
    lines_where(response, |_| true)
}

/// The polylines through the points `keep` takes (the others break the line).
fn lines_where(response: &FrequencyResponse, keep: impl Fn(&SweepPoint) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for curve in CURVES {
        let on_curve: Vec<&SweepPoint> = response.points.iter().filter(|p| p.curve == curve).collect();
        let points: Vec<(f64, f64)> = super::frequency::curve_points(&on_curve)
            .into_iter()
            .zip(&on_curve)
            .map(|(xy, p)| if keep(p) { xy } else { (f64::NAN, f64::NAN) })
            .collect();
        if !points.is_empty() {
            if !out.is_empty() {
                out.push((f64::NAN, f64::NAN));
            }
            out.extend(points);
        }
    }
    out
}

fn unstable(p: &SweepPoint) -> bool {
    p.is_orbit_or_unchecked() && p.stable == Some(false)
}

/// The exact amplitudes at w: along each segment of the exact polylines that spans w (not
/// across a sweep's jump, where the line says nothing in between).
fn exact_at(exact: &[(f64, f64)], omega: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for w in exact.windows(2) {
        let ((x0, a0), (x1, a1)) = (w[0], w[1]);
        if !(x0.is_finite() && x1.is_finite() && a0.is_finite() && a1.is_finite()) {
            continue;
        }
        let (lo, hi) = (x0.min(x1), x0.max(x1));
        if omega < lo || omega > hi {
            continue;
        }
        if a0.abs().max(a1.abs()) > 1.5 * a0.abs().min(a1.abs()) + 1e-300 && (x1 - x0).abs() > 0.0 {
            // A jump: only its ends count.
            for (x, a) in [(x0, a0), (x1, a1)] {
                if x == omega {
                    out.push(a);
                }
            }
            continue;
        }
        let t = if hi > lo { (omega - x0) / (x1 - x0) } else { 0.0 };
        out.push(a0 + t * (a1 - a0));
    }
    out
}

/// Where the method leaves the exact curve: the last point on it (within 5% of the exact
/// amplitude there, or 1% of the exact curve's largest) before at least two points off it or
/// with no exact orbit near (one stray point is no departure). Frequencies the exact curve
/// does not reach say nothing.
pub fn departures(response: &FrequencyResponse, exact: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let top = extent(exact.iter().copied()).1 .1.abs();
    let on = |p: &SweepPoint| -> Option<bool> {
        if !p.is_orbit_or_unchecked() {
            return Some(false);
        }
        let near = exact_at(exact, p.omega);
        (!near.is_empty()).then(|| near.iter().any(|a| (p.amplitude - a).abs() <= 0.05 * a.abs().max(0.2 * top)))
    };
    let mut out = Vec::new();
    for curve in CURVES {
        let points: Vec<&SweepPoint> = response.points.iter().filter(|p| p.curve == curve).collect();
        let states: Vec<Option<bool>> = points.iter().map(|p| on(p)).collect();
        for k in 1..points.len() {
            let off_after = states[k] == Some(false) && states.get(k + 1).is_none_or(|s| *s == Some(false));
            if states[k - 1] == Some(true) && off_after {
                out.push((points[k - 1].omega, points[k - 1].amplitude));
            }
        }
    }
    out
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let n = backlash::METHODS.len();
    let mut lines: Vec<Series> = Vec::new();
    let mut marks: Vec<Series> = Vec::new();
    let mut legend: Vec<LegendItem> = Vec::new();
    let (mut unstable_count, mut non_orbits) = (0, Vec::new());
    let mut done = 0;
    let exact = app.curve_entry(0).and_then(|e| e.result.response.as_ref().ok()).map(polylines);
    let mut leaves = 0;
    // The exact method last: drawn over the others.
    for i in (1..n).chain([0]) {
        let Some(entry) = app.curve_entry(i) else { continue };
        done += 1;
        let Ok(response) = &entry.result.response else { continue };
        if app.curve_hidden(i) {
            continue;
        }
        non_orbits.extend(backlash::response::non_orbits(&response.points));
        let color = theme.series_color(i);
        let line = Series::new("", color, Mark::Line(method_stroke(i)), lines_where(response, |p| !unstable(p)));
        lines.push(if i == 0 { line.on_top() } else { line });
        let dots: Vec<(f64, f64)> =
            response.points.iter().filter(|p| unstable(p)).map(|p| (p.omega, p.amplitude)).collect();
        unstable_count += dots.len();
        if !dots.is_empty() {
            marks.push(Series::new("", color, Mark::Dots, dots));
        }
        if let Some(exact) = exact.as_deref().filter(|_| i != 0) {
            let off = departures(response, exact);
            leaves += off.len();
            if !off.is_empty() {
                marks.push(Series::new("", color, Mark::Glyph('◇'), off));
            }
        }
    }
    let all = || lines.iter().chain(&marks).flat_map(|s| s.points.iter().copied());
    let x = super::frequency::sweep_span(app, extent(all()).0);
    let mut y = extent_within(all(), x);
    // A method far off the exact response (perturbation's undamped branches near resonance)
    // would flatten the others: the scale stops at twice the exact maximum, and says so.
    let exact_top = exact.as_deref().map(|e| extent(e.iter().copied()).1 .1);
    let mut clipped = String::new();
    if let Some(top) = exact_top.filter(|t| *t > 0.0 && y.1 > 2.0 * t) {
        y.1 = 2.0 * top;
        clipped = "clipped at 2× exact".into();
    }
    // The marks' key: a strip where the chart has rows to spare, else short title parts.
    let mut notes = Vec::new();
    let roomy = area.height >= 16 && area.width >= 60;
    if unstable_count > 0 {
        legend.push(LegendItem { sample: Mark::Dots.sample(), color: theme.foreground, name: "unstable".into() });
    }
    if leaves > 0 {
        legend.push(LegendItem { sample: "◇".into(), color: theme.foreground, name: "leaves exact".into() });
        notes.push(format!("◇ leaves exact {leaves}"));
    }
    if !non_orbits.is_empty() {
        legend.push(LegendItem {
            sample: "✗".into(),
            color: theme.unstable,
            name: format!("no orbit ({})", non_orbits.len()),
        });
        notes.push(format!("✗ no orbit {}", non_orbits.len()));
        // Whole-cell marks over the curves where the chart has room; in a small one, where no
        // curve is drawn (they would cover the curves' only cells), still as ✗.
        let mark = if roomy { Mark::Glyph('✗') } else { Mark::Behind('✗') };
        marks.push(Series::new("", theme.unstable, mark, non_orbits).counted('✗'));
    }
    if roomy {
        notes.clear();
    } else {
        legend.clear();
    }
    // Marks behind everything first; dots (which merge into cells) under the exact curve's
    // layer; glyphs over everything.
    let (behind, marks): (Vec<Series>, Vec<Series>) =
        marks.into_iter().partition(|s| matches!(s.mark, Mark::Behind(_)));
    let (dots, glyphs): (Vec<Series>, Vec<Series>) = marks.into_iter().partition(|s| s.mark == Mark::Dots);
    let (exact_line, others): (Vec<Series>, Vec<Series>) = lines.into_iter().partition(|s| s.on_top);
    let mut series = behind;
    series.extend(others);
    series.extend(dots);
    series.extend(exact_line);
    series.extend(glyphs);
    series.push(super::frequency::cursor_series(app, x));
    let progress = if app.busy(Lane::Curve) {
        let sweep = app.progress(Lane::Curve).map_or(String::new(), |(d, t)| format!(", sweep {d}/{t}"));
        format!("{done}/{n} methods{sweep}")
    } else {
        String::new()
    };
    let mut title = vec!["Frequency responses".to_string(), progress, clipped];
    title.extend(notes);
    let hidden = (0..backlash::METHODS.len()).filter(|i| app.curve_hidden(*i)).count();
    title.push(if hidden == 0 { "every method".into() } else { format!("{hidden} hidden (F1-F5)") });
    let mut plot = Plot::new("responses", title)
        .short("A(ω)")
        .x(Axis::fit(x.0, x.1).title("ω [rad/s]"))
        .y(Axis::fit(0.0f64.min(y.0), y.1).title("A"))
        .legend(legend);
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}
