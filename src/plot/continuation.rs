//! The figures of `branch` (amplitude over the parameter, stable and unstable parts apart,
//! the events marked) and `boundary` (the event's curves in the parameter plane).

use super::{parameter_label, Chart, Figure, Kind, Marker, Series, Stroke, PALETTE};
use backlash::continuation::Boundary;
use backlash::continuation::{Branch, EventKind, ParameterRange};
use backlash::solution::Stability;

/// Consecutive rows of one stability: (parameter, amplitude) points.
type StabilityRun = (Option<Stability>, Vec<(f64, f64)>);

/// An event's legend word, mark and colour.
fn event_style(kind: EventKind) -> (&'static str, Marker, usize) {
    match kind {
        EventKind::Fold => ("fold", Marker::Triangle, 3),
        EventKind::PeriodDoubling => ("period doubling", Marker::Square, 4),
        EventKind::NeimarkSacker => ("Neimark-Sacker", Marker::Diamond, 5),
        EventKind::GrazingDrive => ("grazing, drive side", Marker::Circle, 1),
        EventKind::GrazingBack => ("grazing, back side", Marker::Diamond, 2),
        EventKind::StageBoundary => ("stage boundary", Marker::Cross, 0),
    }
}

/// The branch: amplitude over the parameter, stable solid, unstable dotted, each branch of
/// twice the period long-dashed; the events as marks.
pub fn branch(b: &Branch) -> Figure {
    let mut series = Vec::new();
    let mut named = std::collections::HashSet::new();
    let branches = b.rows.iter().map(|r| r.branch).max().map_or(0, |m| m + 1);
    for index in 0..branches {
        let rows: Vec<_> = b.rows.iter().filter(|r| r.branch == index).collect();
        // Runs of one stability, each starting at the previous run's last point.
        let mut runs: Vec<StabilityRun> = Vec::new();
        for r in rows {
            let p = (r.parameter, r.point.amplitude);
            match runs.last_mut() {
                Some((s, run)) if *s == r.point.stability => run.push(p),
                last => {
                    let joined = last.and_then(|(_, run)| run.last().copied());
                    runs.push((r.point.stability, joined.into_iter().chain([p]).collect()));
                }
            }
        }
        for (stability, run) in runs {
            let period = b.rows.iter().find(|r| r.branch == index).and_then(|r| r.point.period).unwrap_or(1);
            let (what, stroke, color) = match (stability, index) {
                (_, i) if i > 0 => (format!("period {period}"), Stroke::LongDash, PALETTE[2]),
                (Some(Stability::Unstable), _) => ("unstable".to_string(), Stroke::Dotted, PALETTE[3]),
                (Some(Stability::Neutral), _) => ("neutral".to_string(), Stroke::Dashed, PALETTE[5]),
                _ => ("stable".to_string(), Stroke::Solid, PALETTE[0]),
            };
            let name = if named.insert(what.clone()) { format!("exact branch, {what}") } else { String::new() };
            series.push(Series::new(name, color, Kind::Line(stroke), run));
        }
    }
    for kind in [
        EventKind::Fold,
        EventKind::PeriodDoubling,
        EventKind::GrazingDrive,
        EventKind::GrazingBack,
        EventKind::StageBoundary,
    ] {
        let marks: Vec<(f64, f64)> =
            b.events.iter().filter(|e| e.kind == kind).map(|e| (e.parameter, e.orbit.point.amplitude)).collect();
        if !marks.is_empty() {
            let (word, marker, color) = event_style(kind);
            series.push(Series::new(format!("{word} ({})", marks.len()), PALETTE[color], Kind::Points(marker), marks));
        }
    }
    Figure::Chart(Chart {
        title: format!("Exact branch over {}", b.key),
        x_label: parameter_label(&b.key),
        y_label: "amplitude (max − min)/2 of d".into(),
        series,
        ..Chart::default()
    })
}

/// The curves of an event in the window.
pub fn boundary(found: &Boundary, (x, y): (&ParameterRange, &ParameterRange)) -> Figure {
    let (word, _, color) = event_style(found.event);
    let series = found
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let name = if i == 0 { format!("{word} ({} curves)", found.curves.len()) } else { String::new() };
            Series::new(name, PALETTE[color], Kind::Line(Stroke::Solid), c.points.iter().map(|p| (p.x, p.y)).collect())
        })
        .collect();
    Figure::Chart(Chart {
        title: format!("Where the orbit has its {word}"),
        x_label: parameter_label(&found.x_key),
        y_label: parameter_label(&found.y_key),
        series,
        x_range: Some((x.from.min(x.to), x.from.max(x.to))),
        y_range: Some((y.from.min(y.to), y.from.max(y.to))),
        ..Chart::default()
    })
}
