//! The frequency response: up and down sweeps, or the continuation branch with its unstable
//! parts drawn apart and its folds marked, a cursor at the current w, and the attractors the
//! finder found there.

use super::super::app::App;
use super::super::jobs::Lane;
use super::axes::{draw_plot, extent, extent_within};
use super::number::fit;
use super::plot::{Axis, Mark, Plot, Series, Stroke};
use super::{placeholder, Screen};
use backlash::response::{stability_runs, BifurcationKind, Curve, SweepPoint};
use ratatui::layout::Rect;
use ratatui::Frame;

/// Branches as one series per kind (stable, unstable, period p), runs (and branches) broken
/// by NaN.
pub fn branch_series<'a>(app: &App, branches: &[Vec<&SweepPoint>]) -> Vec<Series<'a>> {
    let theme = app.theme();
    let mut kinds: Vec<Series<'a>> = Vec::new();
    for ((stable, period), run) in branches.iter().flat_map(|b| stability_runs(b)) {
        let (name, color, stroke) = match (stable, period) {
            (_, Some(p)) if p > 1 => (format!("period {p}"), theme.down, Stroke::DashDot),
            (Some(false), _) => ("unstable".to_string(), theme.unstable, Stroke::Dotted),
            _ => ("stable".to_string(), theme.up, Stroke::Solid),
        };
        match kinds.iter_mut().find(|k| k.name == name) {
            Some(k) => {
                let points = k.points.to_mut();
                points.push((f64::NAN, f64::NAN));
                points.extend(run);
            }
            None => kinds.push(Series::new(name, color, Mark::Line(stroke), run)),
        }
    }
    kinds
}

/// (w, amplitude) along a curve, broken (by NaN) at the points the exact check found no
/// orbit near: those are never joined.
pub fn curve_points(points: &[&SweepPoint]) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|p| if p.is_orbit_or_unchecked() { (p.omega, p.amplitude) } else { (f64::NAN, f64::NAN) })
        .collect()
}

/// The points no exact orbit is near, as `✗` with their count, in the unstable colour; those
/// beyond the scale (which they never set) are counted on the chart. Over the curves where the
/// chart is `roomy`; else behind them, so that a row of them never covers a curve's cells.
pub fn non_orbit_series<'a>(app: &App, points: &[SweepPoint], roomy: bool) -> Option<Series<'a>> {
    let marks = backlash::response::non_orbits(points);
    let mark = if roomy { Mark::Glyph('✗') } else { Mark::Behind('✗') };
    (!marks.is_empty())
        .then(|| Series::new(format!("no orbit ({})", marks.len()), app.theme().unstable, mark, marks).counted('✗'))
}

/// The attractors found at the current w, marked by kind: stable, unstable or neutral
/// orbits, and motion with no period.
pub fn attractor_series<'a>(app: &App) -> Vec<Series<'a>> {
    let theme = app.theme();
    let Some(found) = app.attractors() else { return Vec::new() };
    let w = app.model().omega;
    let mut out = Vec::new();
    for (name, glyph, pick) in [
        (
            "attractor",
            '●',
            (|s: &backlash::SteadyState| s.period.is_some() && s.stable == Some(true)) as fn(&_) -> bool,
        ),
        ("unstable", '○', |s| s.period.is_some() && s.stable == Some(false)),
        ("neutral", '◎', |s| s.period.is_some() && s.stable.is_none()),
        ("chaos", '✱', |s| s.period.is_none()),
    ] {
        let marks: Vec<(f64, f64)> =
            found.iter().filter(|a| pick(&a.steady)).map(|a| (w, a.steady.amplitude)).collect();
        if !marks.is_empty() {
            out.push(Series::new(name, theme.accent, Mark::Glyph(glyph), marks));
        }
    }
    out
}

/// The cursor at the current w, its value in the legend; on a chart spanning `x`, which a w
/// outside it does not stretch (w = 10 would squeeze a sweep to 2 into a column): the legend
/// says where it is instead.
pub fn cursor_series<'a>(app: &App, x: (f64, f64)) -> Series<'a> {
    let omega = app.model().omega;
    let mut cursor = fit(omega, 9).map_or("ω".to_string(), |w| format!("ω = {w}"));
    if omega < x.0 {
        cursor.push_str(" ← off scale");
    } else if omega > x.1 {
        cursor.push_str(" → off scale");
    }
    Series::new(cursor, app.theme().cursor, Mark::Rule('┊'), vec![(omega, 0.0)])
}

/// The x span of a chart over the sweep range: the range, and any data beyond it.
pub fn sweep_span(app: &App, data: (f64, f64)) -> (f64, f64) {
    (data.0.min(app.sweep().from), data.1.max(app.sweep().to))
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    if app.branch_shown() {
        return super::branch::draw(frame, app, screen, area);
    }
    let theme = app.theme();
    let shown = app.curve();
    if let Some(error) = shown.and_then(|c| c.error) {
        return placeholder(frame, app, area, "Frequency response", &format!("no frequency response: {error}"));
    }
    let points = shown.map_or(&[][..], |c| c.points);
    if points.is_empty() {
        let why = if app.busy(Lane::Curve) { "sweeping…" } else { "no sweep yet" };
        return placeholder(frame, app, area, "Frequency response", why);
    }
    let pick = |c: Curve| -> Vec<&SweepPoint> { points.iter().filter(|p| p.curve == c).collect() };
    let line = |pts: &[&SweepPoint]| curve_points(pts);
    let mut series: Vec<Series> = Vec::new();
    // A sweep's unstable rows (by the exact flow's multipliers) are no part of its line: dots
    // in the unstable colour, as the branch's unstable parts are.
    let unstable = |p: &&SweepPoint| p.is_orbit_or_unchecked() && p.stable == Some(false);
    let mut unstable_rows: Vec<(f64, f64)> = Vec::new();
    for (curve, name, color, stroke) in
        [(Curve::UP, "up", theme.up, Stroke::Solid), (Curve::DOWN, "down", theme.down, Stroke::Dashed)]
    {
        let pts = pick(curve);
        if !pts.is_empty() {
            let stable: Vec<&SweepPoint> = pts.iter().copied().filter(|p| !unstable(p)).collect();
            let mut xy = line(&pts);
            for (p, at) in pts.iter().zip(xy.iter_mut()) {
                if unstable(p) {
                    unstable_rows.push(*at);
                    *at = (f64::NAN, f64::NAN);
                }
            }
            if !stable.is_empty() {
                series.push(Series::new(name, color, Mark::Line(stroke), xy));
            }
        }
    }
    if !unstable_rows.is_empty() {
        series.push(Series::new("unstable", theme.unstable, Mark::Dots, unstable_rows));
    }
    series.extend(branch_series(app, &[pick(Curve::Branch)]));
    for (curve, name, color, mark) in [
        (Curve::InPhase, "in phase", theme.up, Mark::Dots),
        (Curve::OutOfPhase, "out of phase", theme.down, Mark::Glyph('·')),
    ] {
        let pts = pick(curve);
        if !pts.is_empty() {
            series.push(Series::new(name, color, mark, line(&pts)));
        }
    }
    let bifurcations = shown.and_then(|c| c.response).map(|r| r.bifurcations.as_slice()).unwrap_or_default();
    for (kind, name, glyph) in
        [(BifurcationKind::Fold, "fold", '◆'), (BifurcationKind::PeriodDoubling, "doubling", '▲')]
    {
        let marks: Vec<(f64, f64)> =
            bifurcations.iter().filter(|b| b.kind == kind).map(|b| (b.omega, b.amplitude)).collect();
        if !marks.is_empty() {
            series.push(Series::new(name, theme.warning, Mark::Glyph(glyph), marks));
        }
    }
    // The sweep range on the axis; the amplitudes of the orbits shown there, from zero
    // (points no exact orbit is near do not stretch the scale).
    let all = || series.iter().flat_map(|s| s.points.iter().copied());
    let x = sweep_span(app, extent(all()).0);
    let y = extent_within(all(), x);
    series.extend(non_orbit_series(app, points, area.height >= 16 && area.width >= 60));
    let attractors = attractor_series(app);
    let y = extent(attractors.iter().flat_map(|s| s.points.iter().copied()).chain([(0.0, y.0), (0.0, y.1)])).1;
    series.extend(attractors);
    series.push(cursor_series(app, x));
    let progress = match app.progress(Lane::Curve) {
        Some((done, total)) if total > 0 => format!("{done}/{total}"),
        _ if app.busy(Lane::Curve) => "…".into(),
        _ => String::new(),
    };
    let folds = bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).count();
    let fold_note = if folds > 0 { format!("{folds} folds") } else { String::new() };
    let mut plot = Plot::new("frequency", vec!["Frequency response".to_string(), progress, fold_note])
        .short("A(ω)")
        .x(Axis::fit(x.0, x.1).title("ω [rad/s]"))
        .y(Axis::fit(0.0f64.min(y.0), y.1).title("A"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}
