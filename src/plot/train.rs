//! The figures of a gear train's results: its sweep (one clearance's amplitude over w, up and
//! down, motion with no period marked) and its exact branch (stable and unstable parts apart,
//! the events marked), each of the clearance `--clearance` chooses, and its threshold curves.

use super::{parameter_label, Chart, Figure, Kind, Marker, Series, Stroke, PALETTE};
use backlash::error::number;
use backlash::response::Direction;
use backlash::solution::{Stability, Verdict};
use backlash::train::boundary::{TrainBoundary, TrainRange};
use backlash::train::branch::{TrainBranch, TrainEventKind};
use backlash::train::compare::TrainResponseComparison;
use backlash::train::section::TrainColumn;
use backlash::train::steady::{SweepRow, TrainState};
use backlash::train::Train;

fn amplitude_label(clearance: usize) -> String {
    format!("amplitude (max − min)/2 of u{}", clearance + 1)
}

/// A train's sweep: clearance `clearance`'s amplitude over w, up solid and down dashed,
/// unstable orbits and motion with no period as marks (never joined to the curves).
pub fn sweep(rows: &[SweepRow], clearance: usize, method: &str) -> Figure {
    let mut series = Vec::new();
    let (mut unstable, mut no_period) = (Vec::new(), Vec::new());
    for (direction, name, stroke, color) in
        [(Direction::Up, "up", Stroke::Solid, PALETTE[0]), (Direction::Down, "down", Stroke::Dashed, PALETTE[1])]
    {
        let mut line = Vec::new();
        let mut ordered: Vec<&SweepRow> = rows.iter().filter(|r| r.direction == direction).collect();
        ordered.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        for row in ordered {
            let Some((s, c)) = row.steady.as_ref().ok().and_then(|s| Some((s, s.clearances.get(clearance)?))) else {
                line.push((f64::NAN, f64::NAN));
                continue;
            };
            let at = (row.omega, c.amplitude);
            match (s.verdict, s.stability) {
                (Verdict::Orbit, Some(Stability::Unstable)) => unstable.push(at),
                (Verdict::Orbit, _) => {
                    line.push(at);
                    continue;
                }
                _ => no_period.push(at),
            }
            line.push((f64::NAN, f64::NAN));
        }
        series.push(Series::new(format!("sweep {name}"), color, Kind::Line(stroke), line));
    }
    if !unstable.is_empty() {
        series.push(Series::new(
            format!("unstable ({})", unstable.len()),
            PALETTE[3],
            Kind::Points(Marker::Circle),
            unstable,
        ));
    }
    if !no_period.is_empty() {
        let name = format!("no period ({})", no_period.len());
        series.push(Series::new(name, PALETTE[4], Kind::Points(Marker::Cross), no_period));
    }
    Figure::Chart(Chart {
        title: format!("Frequency response of clearance {} ({method})", clearance + 1),
        x_label: parameter_label("omega"),
        y_label: amplitude_label(clearance),
        series,
        y_from_zero: true,
        ..Chart::default()
    })
}

/// Every method's sweep over the range (`compare --from/--to --plot`): clearance J's
/// amplitude at each row with an orbit, both directions, one marker per method; the legend
/// gives each method's missed and extra against the exact sweep.
pub fn compare_responses(rows: &[TrainResponseComparison], clearance: usize) -> Figure {
    let mut series = Vec::new();
    let mut failed = Vec::new();
    for (i, c) in rows.iter().enumerate() {
        let Ok(found) = &c.rows else {
            failed.push(c.method.as_str());
            continue;
        };
        let points: Vec<(f64, f64)> = found
            .iter()
            .filter_map(|r| r.steady.as_ref().ok())
            .filter(|s| s.verdict == Verdict::Orbit)
            .filter_map(|s| Some((s.omega, s.clearances.get(clearance)?.amplitude)))
            .collect();
        let who = match &c.agreement {
            Some(a) => {
                format!("{} (missed {}, extra {})", c.method, number(a.missed), a.extra.map_or("-".into(), number))
            }
            None => c.method.clone(),
        };
        let marker = Marker::ALL[i % Marker::ALL.len()];
        series.push(Series::new(who, PALETTE[i % PALETTE.len()], Kind::Points(marker), points));
    }
    let note = if failed.is_empty() { String::new() } else { format!(" (no train: {})", failed.join(", ")) };
    Figure::Chart(Chart {
        title: format!("Clearance {}'s amplitude by every method{note}", clearance + 1),
        x_label: parameter_label("omega"),
        y_label: amplitude_label(clearance),
        series,
        y_from_zero: true,
        ..Chart::default()
    })
}

/// Every kind of a train's event, in the order a figure's legend lists them.
const EVENTS: [TrainEventKind; 5] = [
    TrainEventKind::Fold,
    TrainEventKind::PeriodDoubling,
    TrainEventKind::NeimarkSacker,
    TrainEventKind::GrazingDrive,
    TrainEventKind::GrazingBack,
];

/// An event's words, mark and colour.
fn event_style(kind: TrainEventKind) -> (&'static str, Marker, usize) {
    match kind {
        TrainEventKind::Fold => ("fold", Marker::Triangle, 3),
        TrainEventKind::PeriodDoubling => ("period doubling", Marker::Square, 4),
        TrainEventKind::NeimarkSacker => ("Neimark-Sacker", Marker::Diamond, 5),
        TrainEventKind::GrazingDrive => ("grazing, drive side", Marker::Circle, 1),
        TrainEventKind::GrazingBack => ("grazing, back side", Marker::Cross, 2),
    }
}

/// A train's threshold curves: each curve of the event in the window's plane.
pub fn boundary(b: &TrainBoundary) -> Figure {
    let (word, _, color) = event_style(b.event);
    let of = b.clearance.map_or(String::new(), |j| format!(" of clearance {j}"));
    let series = b
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let count = match b.curves.len() {
                1 => "1 curve".to_string(),
                n => format!("{n} curves"),
            };
            let name = if i == 0 { format!("{word}{of} ({count})") } else { String::new() };
            Series::new(name, PALETTE[color], Kind::Line(Stroke::Solid), c.points.iter().map(|p| (p.x, p.y)).collect())
        })
        .collect();
    let range = |a: &TrainRange| Some((a.from.min(a.to), a.from.max(a.to)));
    Figure::Chart(Chart {
        title: format!("Where the train's orbit has its {word}{of} (exact)"),
        x_label: parameter_label(&b.x.key),
        y_label: parameter_label(&b.y.key),
        series,
        x_range: range(&b.x),
        y_range: range(&b.y),
        ..Chart::default()
    })
}

/// A run of rows of one stability on one branch: the stability, the branch, the points.
type Run = (Stability, usize, Vec<(f64, f64)>);

/// A train's exact branch: clearance `clearance`'s amplitude over the parameter, stable solid,
/// unstable dotted; each kind of event as marks.
pub fn branch(b: &TrainBranch, clearance: usize) -> Figure {
    let amplitude =
        |r: &backlash::train::branch::TrainBranchRow| r.clearances.get(clearance).map_or(f64::NAN, |c| c.amplitude);
    // Runs of one stability, each starting at the previous run's last point on its branch (a
    // branch of twice the period from a doubling is a curve of its own).
    let mut runs: Vec<Run> = Vec::new();
    for r in &b.rows {
        let p = (r.parameter, amplitude(r));
        match runs.last_mut() {
            Some((s, branch, run)) if *s == r.stability && *branch == r.branch => run.push(p),
            last => {
                let joined =
                    last.filter(|(_, branch, _)| *branch == r.branch).and_then(|(_, _, run)| run.last().copied());
                runs.push((r.stability, r.branch, joined.into_iter().chain([p]).collect()));
            }
        }
    }
    let mut named = std::collections::HashSet::new();
    let mut series: Vec<Series> = runs
        .into_iter()
        .map(|(stability, _, run)| {
            let (what, stroke, color) = match stability {
                Stability::Unstable => ("unstable", Stroke::Dotted, PALETTE[3]),
                Stability::Neutral => ("neutral", Stroke::Dashed, PALETTE[5]),
                Stability::Stable => ("stable", Stroke::Solid, PALETTE[0]),
            };
            let name = if named.insert(what) { format!("exact branch, {what}") } else { String::new() };
            Series::new(name, color, Kind::Line(stroke), run)
        })
        .collect();
    for kind in EVENTS {
        let (word, marker, color) = event_style(kind);
        let marks: Vec<(f64, f64)> =
            b.events.iter().filter(|e| e.kind == kind).map(|e| (e.parameter, amplitude(&e.row))).collect();
        if !marks.is_empty() {
            series.push(Series::new(format!("{word} ({})", marks.len()), PALETTE[color], Kind::Points(marker), marks));
        }
    }
    Figure::Chart(Chart {
        title: format!("Exact branch over {} (clearance {})", b.key, clearance + 1),
        x_label: parameter_label(&b.key),
        y_label: amplitude_label(clearance),
        series,
        ..Chart::default()
    })
}

/// A train's Poincare section: clearance `clearance`'s (u, u') at t = n T.
pub fn poincare(train: &Train, omega: f64, points: &[TrainState], clearance: usize) -> Figure {
    let p = points.iter().map(|z| train.gap(clearance, z)).collect();
    let j = clearance + 1;
    Figure::Chart(Chart {
        title: format!("Poincaré section of clearance {j} at ω = {omega} rad/s ({} points)", points.len()),
        x_label: format!("u{j}"),
        y_label: format!("u{j}′ (per unit time)"),
        series: vec![Series::new("state at t = n T", PALETTE[0], Kind::Dots(Marker::Circle), p)],
        ..Chart::default()
    })
}

/// A train's bifurcation diagram: clearance `clearance`'s u at t = n T against w, per sweep
/// direction.
pub fn bifurcation(train: &Train, columns: &[TrainColumn], clearance: usize) -> Figure {
    let mut series = Vec::new();
    for (direction, marker, color) in
        [(Direction::Up, Marker::Circle, PALETTE[0]), (Direction::Down, Marker::Cross, PALETTE[1])]
    {
        let points: Vec<(f64, f64)> = columns
            .iter()
            .filter(|c| c.direction == direction)
            .flat_map(|c| c.points.iter().map(move |z| (c.omega, train.gap(clearance, z).0)))
            .collect();
        if !points.is_empty() {
            series.push(Series::new(format!("sweep {}", direction.as_str()), color, Kind::Dots(marker), points));
        }
    }
    Figure::Chart(Chart {
        title: format!("Bifurcation diagram of a gear train: u{} at t = n T", clearance + 1),
        x_label: parameter_label("omega"),
        y_label: format!("u{}", clearance + 1),
        series,
        ..Chart::default()
    })
}

/// A train's time response: every clearance's u_j(t), each in its own stroke (told apart
/// without colour).
pub fn time(train: &Train, method: &str, times: &[f64], states: &[TrainState]) -> Figure {
    let strokes = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted];
    let series = (0..train.clearances.len())
        .map(|j| {
            let u: Vec<(f64, f64)> = times.iter().zip(states).map(|(t, z)| (*t, train.gap(j, z).0)).collect();
            let (stroke, color) = (strokes[j % strokes.len()], PALETTE[j % PALETTE.len()]);
            Series::new(format!("u{}(t)", j + 1), color, Kind::Line(stroke), u)
        })
        .collect();
    Figure::Chart(Chart {
        title: format!("Time response of a gear train at ω = {} rad/s ({method})", train.omega),
        x_label: "time t".into(),
        y_label: "u_j = w_j · q".into(),
        series,
        ..Chart::default()
    })
}
