//! The exact branch in the frequency chart (`w`): its stable and unstable parts apart, its
//! folds, doublings and grazings marked where they were located (on their own conditions,
//! not at a row), with the cursor and the attractors found at w as the sweeps' chart has.

use super::super::app::{event_word, App};
use super::super::jobs::Lane;
use super::axes::{draw_plot, extent};
use super::frequency::{attractor_series, branch_series, cursor_series};
use super::plot::{Axis, Mark, Plot, Series};
use super::{placeholder, Screen};
use backlash::continuation::{BranchRow, EventKind};
use backlash::response::SweepPoint;
use ratatui::layout::Rect;
use ratatui::Frame;

/// The glyph of each event kind (each reads apart without colour), in drawing order: where
/// two share a cell the later shows, so a fold (where the response jumps) is never hidden
/// behind the grazing a few thousandths from it.
pub const EVENT_GLYPHS: [(EventKind, char); 6] = [
    (EventKind::NeimarkSacker, '◎'),
    (EventKind::StageBoundary, '⊙'),
    (EventKind::GrazingBack, '⊖'),
    (EventKind::GrazingDrive, '⊕'),
    (EventKind::PeriodDoubling, '▲'),
    (EventKind::Fold, '◆'),
];

/// The rows of each followed branch, apart (never joined to one another).
fn parts(rows: &[BranchRow]) -> Vec<Vec<&SweepPoint>> {
    let mut out: Vec<Vec<&SweepPoint>> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        match out.last_mut() {
            Some(part) if rows[i - 1].branch == r.branch => part.push(&r.point),
            _ => out.push(vec![&r.point]),
        }
    }
    out
}

/// `1 fold`, `2 folds`, `2 grazings b+`.
fn count(n: usize, word: &str) -> String {
    match word.split_once(' ') {
        _ if n == 1 => format!("1 {word}"),
        Some((head, tail)) => format!("{n} {head}s {tail}"),
        None => format!("{n} {word}s"),
    }
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    const TITLE: &str = "Exact branch";
    let shown = app.exact_branch();
    if let Some(error) = shown.and_then(|b| b.error) {
        // The view's own ways to start elsewhere first: the branch starts at the sweep's ω0.
        let from = super::number::fit(app.sweep().from, 8).unwrap_or_default();
        let why = format!("no exact branch from (d0, v0) at ω0 = {from} (change either; w: the sweeps): {error}");
        return placeholder(frame, app, area, TITLE, &why);
    }
    let rows = shown.map_or(&[][..], |b| b.rows);
    if rows.is_empty() {
        let why = if app.busy(Lane::Curve) { "continuing the exact orbit…" } else { "no branch yet" };
        return placeholder(frame, app, area, TITLE, why);
    }
    let theme = app.theme();
    let mut series = branch_series(app, &parts(rows));
    let events = app.branch_events();
    let mut counts = Vec::new();
    for (kind, glyph) in EVENT_GLYPHS {
        let marks: Vec<(f64, f64)> =
            events.iter().filter(|e| e.kind == kind).map(|e| (e.parameter, e.orbit.point.amplitude)).collect();
        if !marks.is_empty() {
            counts.push(count(marks.len(), event_word(kind)));
            series.push(Series::new(event_word(kind), theme.warning, Mark::Glyph(glyph), marks));
        }
    }
    // Folds first in the title.
    counts.reverse();
    let sweep = app.sweep();
    let attractors = attractor_series(app);
    let all = series.iter().chain(&attractors).flat_map(|s| s.points.iter().copied());
    let (x, y) = extent(all.chain([(sweep.from, 0.0), (sweep.to, 0.0)]));
    series.extend(attractors);
    series.push(cursor_series(app, x));
    // Under way, the count of points is part of the title's first part (kept beside a legend).
    let title = match shown.and_then(|b| b.branch) {
        None if app.busy(Lane::Curve) => vec![format!("{TITLE}, {} points…", rows.len())],
        None => vec![format!("{TITLE}, {} points, stopped", rows.len())],
        Some(_) if counts.is_empty() => vec![TITLE.to_string(), "no events".to_string()],
        Some(_) => vec![TITLE.to_string(), counts.join(" · ")],
    };
    // Where room is short the count stays, in fewer words.
    let short =
        if shown.and_then(|b| b.branch).is_none() { format!("branch {}…", rows.len()) } else { "A(ω)".into() };
    let mut plot = Plot::new("frequency", title).short(short).x(Axis::fit(x.0, x.1).title("ω [rad/s]")).y(Axis::fit(
        y.0.min(0.0),
        y.1,
    )
    .title("A"));
    plot.series = series;
    draw_plot(frame, app, screen, plot, area);
}
