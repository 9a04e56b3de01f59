//! A train's charts: every u_j(t) on the steady motion, the chosen clearance's frequency
//! response and phase plane, and each clearance's restoring force k_j fs_j(u) with the
//! range the motion covers. Curves are told apart by their strokes as well as colour.

use super::{TrainApp, CLEARANCE_LABELS};
use crate::tui::jobs::Lane;
use crate::tui::layout::Screen;
use crate::tui::render::axes::{extent, extent_within};
use crate::tui::render::method_stroke;
use crate::tui::render::number::fit;
use crate::tui::render::plot::{Axis, Mark, Plot, Series, Stroke};
use backlash::response::Direction;
use backlash::solution::{Stability, Verdict};
use backlash::train::branch::TrainEventKind;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::Frame;

/// Samples of a restoring curve.
const SAMPLES: usize = 400;

/// Draws a plot on the y scale set for it (`y`); remembers where it drew.
pub(super) fn draw_plot(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, mut plot: Plot, area: Rect) {
    crate::tui::render::scales::apply_set(app.y_scales(), &mut plot);
    if let Some(drawn) = plot.render(frame.buffer_mut(), area, app.theme()) {
        screen.plots.push(drawn);
    }
}

/// A panel's body when there is nothing to draw: why.
pub(super) fn placeholder(frame: &mut Frame, app: &TrainApp, area: Rect, title: &str, why: &str) {
    crate::tui::render::placeholder_in(frame, app.theme(), area, title, why);
}

pub fn draw_main(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    let [frequency_area, phase_area] =
        Layout::horizontal([Constraint::Percentage(58), Constraint::Percentage(42)]).areas(bottom);
    draw_time(frame, app, screen, top);
    if app.branch_shown() {
        draw_branch(frame, app, screen, frequency_area);
    } else {
        draw_frequency(frame, app, screen, frequency_area);
    }
    draw_phase(frame, app, screen, phase_area);
}

/// The walls u = b+ and u = -b- of clearance j, as vertical (`vertical`) or horizontal
/// dotted lines across `span`.
fn walls<'a>(app: &TrainApp, j: usize, span: (f64, f64), vertical: bool) -> Option<Series<'a>> {
    let c = app.preset().train.clearances.get(j)?;
    let (lo, hi) = (span.0 - (span.1 - span.0), span.1 + (span.1 - span.0));
    let mut points = Vec::new();
    for wall in [c.drive.clearance(), c.back.clearance().map(|b| -b)].into_iter().flatten() {
        let line = if vertical { [(wall, lo), (wall, hi)] } else { [(lo, wall), (hi, wall)] };
        points.extend(line);
        points.push((f64::NAN, f64::NAN));
    }
    let name = format!("{} walls", CLEARANCE_LABELS[j.min(7)]);
    (!points.is_empty()).then(|| Series::new(name, app.theme().band, Mark::Line(Stroke::Dotted), points).guide())
}

/// Clearance j's walls as vertical lines on a phase plane of u over `x` and u' over `y`,
/// where one crosses `x` (else None: a wall off the chart would stretch no scale, but says
/// nothing either).
pub(super) fn walls_across<'a>(app: &TrainApp, j: usize, (x, y): ((f64, f64), (f64, f64))) -> Option<Series<'a>> {
    let c = app.preset().train.clearances.get(j)?;
    let crosses =
        [c.drive.clearance(), c.back.clearance().map(|b| -b)].into_iter().flatten().any(|w| w > x.0 && w < x.1);
    walls(app, j, y, true).filter(|_| crosses)
}

fn draw_time(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let Some((found, current)) = app.main() else {
        return placeholder(frame, app, area, "Time response", "computing…");
    };
    let main = match found {
        Ok(m) => m,
        Err(e) => return placeholder(frame, app, area, "Time response", &format!("no steady state: {e}")),
    };
    let theme = app.theme();
    let train = &app.preset().train;
    let chosen = app.clearance();
    let mut series = Vec::new();
    let mut all = Vec::new();
    for j in 0..train.clearances.len() {
        let points: Vec<(f64, f64)> =
            main.times.iter().zip(&main.states).map(|(t, z)| (*t, train.gap(j, z).0)).collect();
        all.extend(points.iter().copied());
        let mut s =
            Series::new(CLEARANCE_LABELS[j.min(7)], theme.series_color(j), Mark::Line(method_stroke(j)), points);
        if j == chosen {
            s = s.on_top();
        }
        series.push(s);
    }
    let (x, mut y) = extent(all.iter().copied());
    // The chosen clearance's walls where they are near the motion.
    if let Some(c) = train.clearances.get(chosen) {
        let reach = 3.0 * y.0.abs().max(y.1.abs()).max(1e-300);
        for wall in [c.drive.clearance(), c.back.clearance().map(|b| -b)].into_iter().flatten() {
            if wall.abs() < reach {
                y = (y.0.min(wall), y.1.max(wall));
            }
        }
        if let Some(w) = walls(app, chosen, x, false) {
            series.insert(0, w);
        }
    }
    let what = match main.steady.period {
        Some(p) => format!("orbit of period {p}, {} periods", main.periods),
        None => format!("no period: {} periods after the transient", main.periods),
    };
    let title =
        if current { vec!["u(t)".to_string(), what] } else { vec!["updating…".to_string(), "u(t)".into(), what] };
    let mut plot =
        Plot::new("train-time", title).x(Axis::fit(x.0, x.1).title("t [s]")).y(Axis::fit(y.0, y.1).title("u"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}

/// A response chart's x range (the data's and the sweep range) and y range (the data's within
/// it); the cursor at w added where it lies inside (outside, the title says where; w is in
/// the readout, so the rule needs no legend entry).
pub(super) fn over_the_range(app: &TrainApp, series: &mut Vec<Series>) -> ((f64, f64), (f64, f64), bool) {
    let omega = app.preset().train.omega;
    let sweep = app.preset().sweep;
    let all = || series.iter().flat_map(|s| s.points.iter().copied());
    let (x, _) = extent(all());
    let x = (x.0.min(sweep.from.min(sweep.to)), x.1.max(sweep.from.max(sweep.to)));
    let y = extent_within(all(), x);
    let inside = omega >= x.0 && omega <= x.1;
    if inside {
        series.push(Series::new("", app.theme().cursor, Mark::Rule('┊'), vec![(omega, 0.0)]));
    }
    (x, y, inside)
}

fn draw_frequency(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let title = "Frequency response";
    let Some(shown) = app.sweep() else {
        let why = if app.busy(Lane::Curve) { "sweeping…" } else { "no sweep yet" };
        return placeholder(frame, app, area, title, why);
    };
    if let Some(e) = shown.error.filter(|_| shown.current) {
        return placeholder(frame, app, area, title, &format!("no frequency response: {e}"));
    }
    let rows = shown.rows;
    let theme = app.theme();
    let j = app.clearance();
    let mut series = Vec::new();
    let (mut no_period, mut unstable, mut failed) = (Vec::new(), Vec::new(), 0);
    for (direction, name, color, stroke) in
        [(Direction::Up, "up", theme.up, Stroke::Solid), (Direction::Down, "down", theme.down, Stroke::Dashed)]
    {
        // In w's order: the rows of a sweep under way come as both directions find them.
        let mut ordered: Vec<_> = rows.iter().filter(|r| r.direction == direction).collect();
        ordered.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        let mut line = Vec::new();
        for row in ordered {
            let Ok(s) = &row.steady else {
                failed += 1;
                line.push((f64::NAN, f64::NAN));
                continue;
            };
            let Some(c) = s.clearances.get(j) else { continue };
            let at = (row.omega, c.amplitude);
            match (s.verdict, s.stability) {
                (Verdict::Orbit, Some(Stability::Unstable)) => {
                    unstable.push(at);
                    line.push((f64::NAN, f64::NAN));
                }
                (Verdict::Orbit, _) => line.push(at),
                _ => {
                    no_period.push(at);
                    line.push((f64::NAN, f64::NAN));
                }
            }
        }
        if line.iter().any(|p| p.0.is_finite()) {
            series.push(Series::new(name, color, Mark::Line(stroke), line));
        }
    }
    if !unstable.is_empty() {
        series.push(Series::new("unstable", theme.unstable, Mark::Dots, unstable));
    }
    if !no_period.is_empty() {
        let name = format!("no period ({})", no_period.len());
        series.push(Series::new(name, theme.warning, Mark::Glyph('✱'), no_period).counted('✱'));
    }
    let (x, y, inside) = over_the_range(app, &mut series);
    let omega = app.preset().train.omega;
    let label = CLEARANCE_LABELS[j.min(7)];
    let mut parts = Vec::new();
    // What is not current or not whole says so first, where it cannot be dropped.
    if !shown.current {
        parts.push("updating…".to_string());
    }
    if !shown.complete || app.busy(Lane::Curve) {
        parts.push(match app.progress(Lane::Curve) {
            Some((done, total)) if total > 0 => format!("sweeping {done}/{total}"),
            _ => "sweeping…".into(),
        });
    }
    // What is measured, and w where the cursor cannot show it.
    let (measured, short) = if inside {
        (format!("{label} amplitude over ω"), format!("A{}(ω)", j + 1))
    } else {
        let w = fit(omega, 9).unwrap_or_else(|| "…".into());
        (format!("{label} amplitude · ω = {w} outside"), format!("A{} · ω outside", j + 1))
    };
    parts.push(measured);
    if failed > 0 {
        parts.push(format!("{failed} failed"));
    }
    let short = if (parts.len() > 1 && !shown.current) || !shown.complete { parts[0].clone() } else { short };
    let mut plot = Plot::new("train-frequency", parts)
        .short(short)
        .x(Axis::fit(x.0, x.1).title("ω [rad/s]"))
        .y(Axis::fit(0.0f64.min(y.0), y.1).title("A"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}

/// The exact branch over the sweep range: the measured clearance's amplitude, stable parts
/// solid and unstable ones dotted, each event marked where it lies.
fn draw_branch(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let title = "Exact branch";
    let Some(shown) = app.exact_branch() else {
        let why = if app.busy(Lane::Curve) { "continuing…" } else { "no branch yet" };
        return placeholder(frame, app, area, title, why);
    };
    if let Some(e) = shown.error.filter(|_| shown.current) {
        return placeholder(frame, app, area, title, &format!("no exact branch: {e}"));
    }
    let theme = app.theme();
    let j = app.clearance();
    let amplitude = |r: &backlash::train::branch::TrainBranchRow| r.clearances.get(j).map_or(f64::NAN, |c| c.amplitude);
    // Each stability its own series, broken (by NaN) where the other one runs.
    let (mut stable, mut unstable) = (Vec::new(), Vec::new());
    for (k, r) in shown.rows.iter().enumerate() {
        let at = (r.parameter, amplitude(r));
        // A branch of twice the period from a doubling is a curve of its own.
        if k > 0 && shown.rows[k - 1].branch != r.branch {
            stable.push((f64::NAN, f64::NAN));
            unstable.push((f64::NAN, f64::NAN));
        }
        let is_stable = r.stability != backlash::solution::Stability::Unstable;
        let (this, other) = if is_stable { (&mut stable, &mut unstable) } else { (&mut unstable, &mut stable) };
        this.push(at);
        // The point where a run ends joins both, so that the curve is never cut.
        let next_differs = shown
            .rows
            .get(k + 1)
            .is_some_and(|n| (n.stability != backlash::solution::Stability::Unstable) != is_stable);
        if next_differs {
            other.push((f64::NAN, f64::NAN));
            other.push(at);
        }
    }
    let mut series = vec![
        Series::new("stable", theme.up, Mark::Line(Stroke::Solid), stable),
        Series::new("unstable", theme.unstable, Mark::Line(Stroke::Dotted), unstable),
    ];
    series.retain(|s| s.points.iter().any(|p| p.0.is_finite()));
    for (kind, name, glyph) in [
        (TrainEventKind::Fold, "fold", '◆'),
        (TrainEventKind::PeriodDoubling, "doubling", '▲'),
        (TrainEventKind::NeimarkSacker, "Neimark-Sacker", '◎'),
    ] {
        let marks: Vec<(f64, f64)> =
            shown.events.iter().filter(|e| e.kind == kind).map(|e| (e.parameter, amplitude(&e.row))).collect();
        if !marks.is_empty() {
            series.push(Series::new(name, theme.warning, Mark::Glyph(glyph), marks).on_top());
        }
    }
    let grazings: Vec<(f64, f64)> = shown
        .events
        .iter()
        .filter(|e| matches!(e.kind, TrainEventKind::GrazingDrive | TrainEventKind::GrazingBack))
        .map(|e| (e.parameter, amplitude(&e.row)))
        .collect();
    if !grazings.is_empty() {
        series.push(Series::new(format!("grazing ({})", grazings.len()), theme.accent, Mark::Glyph('⊖'), grazings));
    }
    let (x, y, inside) = over_the_range(app, &mut series);
    let label = CLEARANCE_LABELS[j.min(7)];
    let mut parts = Vec::new();
    if !shown.current {
        parts.push("updating…".to_string());
    }
    if shown.end.is_none() && shown.current {
        parts.push(format!("continuing… {} points", shown.rows.len()));
    }
    parts.push(match inside {
        true => format!("{label} exact branch"),
        false => {
            let w = fit(app.preset().train.omega, 9).unwrap_or_else(|| "…".into());
            format!("{label} exact branch · ω = {w} outside")
        }
    });
    let short = if parts.len() > 1 { parts[0].clone() } else { format!("A{}, branch", j + 1) };
    let mut plot = Plot::new("train-branch", parts)
        .short(short)
        .x(Axis::fit(x.0, x.1).title("ω [rad/s]"))
        .y(Axis::fit(0.0f64.min(y.0), y.1).title("A"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}

fn draw_phase(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let Some((Ok(main), current)) = app.main() else {
        return placeholder(frame, app, area, "Phase plane", "no steady state yet");
    };
    let theme = app.theme();
    let train = &app.preset().train;
    let j = app.clearance();
    if j >= train.clearances.len() {
        return placeholder(frame, app, area, "Phase plane", "no clearance");
    }
    let points: Vec<(f64, f64)> = main.states.iter().map(|z| train.gap(j, z)).collect();
    let (x, y) = extent(points.iter().copied());
    let label = CLEARANCE_LABELS[j.min(7)];
    let name = format!("Phase plane {label}, {label}'");
    let (title, short) =
        if current { (vec![name], "Phase plane") } else { (vec!["updating…".to_string(), name], "updating…") };
    let mut plot = Plot::new("train-phase", title)
        .short(short)
        .x(Axis::fit(x.0, x.1).title(label))
        .y(Axis::fit(y.0, y.1).title(format!("{label}'")));
    if let Some(w) = walls_across(app, j, (x, y)) {
        plot = plot.series(w);
    }
    let mark = if main.steady.period.is_some() { Mark::Line(Stroke::Solid) } else { Mark::Dots };
    plot = plot.series(Series::new(label, theme.series_color(j), mark, points));
    draw_plot(frame, app, screen, plot, area);
}

/// Each clearance's k_j fs_j(u) over its walls and the motion, the motion's extremes marked.
pub fn draw_gear(frame: &mut Frame, app: &TrainApp, screen: &mut Screen, area: Rect) {
    let train = &app.preset().train;
    let n = train.clearances.len().max(1);
    let columns = if n > 1 && area.width >= 60 { 2 } else { 1 };
    let rows = n.div_ceil(columns);
    let row_areas = Layout::vertical(vec![Constraint::Ratio(1, rows as u32); rows]).split(area);
    let steady = match app.main() {
        Some((Ok(main), true)) => Some(&main.steady),
        _ => None,
    };
    let theme = app.theme();
    for (j, c) in train.clearances.iter().enumerate() {
        let cells =
            Layout::horizontal(vec![Constraint::Ratio(1, columns as u32); columns]).split(row_areas[j / columns]);
        let cell = cells[j % columns];
        let fs = c.restoring();
        let measured = steady.and_then(|s| s.clearances.get(j));
        let walls_reach = fs.knots.iter().fold(0.0f64, |m, k| m.max(k.abs()));
        let motion_reach = measured.map_or(0.0, |m| m.max.abs().max(m.min.abs()));
        let reach = (walls_reach.max(motion_reach) * 1.5).max(f64::MIN_POSITIVE);
        let u = |i: usize| -reach + 2.0 * reach * i as f64 / SAMPLES as f64;
        let curve: Vec<(f64, f64)> = (0..=SAMPLES).map(|i| (u(i), c.stiffness * fs.value(u(i)))).collect();
        let (x, y) = extent(curve.iter().copied());
        let label = CLEARANCE_LABELS[j.min(7)];
        let mut plot =
            Plot::new("train-restoring", vec![format!("{label} {}", app.clearance_name(j)), "k fs(u)".to_string()])
                .short(format!("{label} k fs(u)"))
                .x(Axis::fit(x.0, x.1).title(label))
                .y(Axis::fit(y.0, y.1));
        let span = (y.1 - y.0).max(1e-300) * 10.0;
        let mut knots = Vec::new();
        for k in &fs.knots {
            knots.extend([(*k, y.0 - span), (*k, y.1 + span), (f64::NAN, f64::NAN)]);
        }
        if !knots.is_empty() {
            plot = plot.series(Series::new("breakpoints", theme.band, Mark::Line(Stroke::Dotted), knots).guide());
        }
        plot = plot.series(Series::new("k fs", theme.series_color(j), Mark::Line(method_stroke(j)), curve));
        if let Some(m) = measured {
            let ends = vec![(m.min, c.stiffness * fs.value(m.min)), (m.max, c.stiffness * fs.value(m.max))];
            plot = plot.series(Series::new("motion's min, max", theme.cursor, Mark::Glyph('◆'), ends));
        }
        draw_plot(frame, app, screen, plot, cell);
    }
}
