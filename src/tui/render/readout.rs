//! The readout: the numbers of what is shown, under the parameters. The steady state's
//! amplitude, extremes and mean, its period and stability (and where that comes from), the
//! largest Floquet multiplier, the Lyapunov exponent, the residuals of Ritz and harmonic
//! balance, the rattle measures, the folds and jumps of the frequency response, and which
//! solution it is.

use super::super::app::{event_word, App, View};
use super::super::jobs::{Lane, Solution};
use super::number::fit;
use super::text::{ellipsize, width};
use super::{panel, Screen};
use backlash::rattle::Regime;
use backlash::response::LandmarkKind;
use backlash::solution::{Stability, Verdict};
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

/// What an entry shows after its label.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Numbers(Vec<f64>),
    /// Words, longest first: the longest that fits is shown.
    Text(Vec<String>),
    /// A word and its number (`fold 0.7472`): the number loses precision, never digits, and
    /// the entry takes a line of its own before it does.
    Tagged(&'static str, f64),
}

/// One entry: `label value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    pub label: &'static str,
    pub value: Value,
}

/// Widest a number of the readout is.
const NUMBER: usize = 8;

pub fn number(label: &'static str, x: f64) -> Item {
    Item { label, value: Value::Number(x) }
}

pub fn text(label: &'static str, words: &[&str]) -> Item {
    Item { label, value: Value::Text(words.iter().map(|w| w.to_string()).collect()) }
}

fn pair(d: f64, v: f64) -> String {
    let n = |x: f64| fit(x, 7).unwrap_or_else(|| "…".into());
    format!("({}, {})", n(d), n(v))
}

/// The entries in groups, most important first (the last are dropped where there is no
/// room): each group's entries share lines.
pub fn groups(app: &App) -> Vec<Vec<Item>> {
    let mut out = match app.shown_steady() {
        Some(Ok(s)) => steady_groups(app, s),
        Some(Err(e)) => vec![vec![Item { label: "", value: Value::Text(vec![e.to_string()]) }]],
        None => {
            let why = if app.busy(Lane::Point) { "computing…" } else { "no result" };
            vec![vec![text("", &[why])]]
        }
    };
    // The folds and jumps of the selected method's frequency response, or the exact branch's
    // orbits and events around w.
    let shown = app.curve();
    let curve = if app.branch_shown() {
        branch_group(app)
    } else {
        match (shown.and_then(|c| c.response), shown.and_then(|c| c.error)) {
            (Some(_), _) => {
                let marks = app.landmarks();
                let mut curve = Vec::new();
                for (label, kind) in [
                    ("folds", LandmarkKind::Fold),
                    ("jumps", LandmarkKind::Jump),
                    ("doublings", LandmarkKind::PeriodDoubling),
                ] {
                    let mut list: Vec<f64> = marks.iter().filter(|m| m.kind == kind).map(|m| m.omega).collect();
                    // Both sweeps jump at the same step: once.
                    list.dedup();
                    if !list.is_empty() || kind != LandmarkKind::PeriodDoubling {
                        curve.push(Item { label, value: Value::Numbers(list) });
                    }
                }
                curve
            }
            (None, Some(_)) => vec![text("", &["no frequency response (see its chart)"])],
            (None, None) if app.busy(Lane::Curve) => vec![text("folds, jumps", &["after the sweep"])],
            (None, None) => Vec::new(),
        }
    };
    // The branch's orbits and events are what `w` was pressed for: high up.
    let at = if app.branch_shown() { 1 } else { 4 };
    if !curve.is_empty() {
        out.insert(out.len().min(at), curve);
    }
    out
}

/// The exact branch at w: how many of its orbits are there (and stable), and its events
/// nearest below, at and above w.
fn branch_group(app: &App) -> Vec<Item> {
    let shown = app.exact_branch();
    if shown.is_some_and(|b| b.error.is_some()) {
        return vec![text("", &["no exact branch (see its chart)"])];
    }
    let w = app.model().omega;
    let Some(at) = app.orbits_at(w) else {
        return vec![text("branch", &["continuing…", "…"])];
    };
    // The branch's orbits (of its own period, which the readout's orbit above need not have).
    let orbits = match (at.orbits, at.period) {
        (0, _) if at.others.is_empty() => vec!["no orbit at ω".to_string()],
        (n, p) => {
            let kind = if p > 1 { format!(" period-{p}") } else { String::new() };
            let (s, plural) = (at.stable, if n == 1 { "" } else { "s" });
            // Orbits of other periods on the branches followed from a doubling or the far end.
            let more: String = at.others.iter().map(|(q, m)| format!(" + {m} period-{q}")).collect();
            vec![
                format!("{n}{kind} orbit{plural} at ω, {s} stable{more}"),
                format!("{n}{kind} at ω, {s} stable{more}"),
                format!("{n}, {s} stable{more}"),
                format!("{n}, {s} stable"),
            ]
        }
    };
    let mut out = vec![Item { label: "branch", value: Value::Text(orbits) }];
    let events = app.branch_events();
    let near = |e: &&&backlash::continuation::Event| (e.parameter - w).abs() <= 1e-9 * w.abs().max(1e-300);
    let below = events.iter().rev().find(|e| e.parameter < w && !near(e));
    let here: Vec<_> = events.iter().filter(near).collect();
    let above = events.iter().find(|e| e.parameter > w && !near(e));
    let value = |e: Option<&&backlash::continuation::Event>| {
        e.map_or(Value::Text(vec!["none".into()]), |e| Value::Tagged(event_word(e.kind), e.parameter))
    };
    out.push(Item { label: "below ω", value: value(below) });
    if let Some(e) = here.first() {
        out.push(Item { label: "at ω", value: value(Some(e)) });
    }
    out.push(Item { label: "above ω", value: value(above) });
    out
}

/// A relative distance in percent with two significant digits ("0.31%", "12%").
fn percent(d: f64) -> String {
    let p = 100.0 * d;
    if p < 0.01 {
        "<0.01%".into()
    } else if p >= 10.0 {
        format!("{p:.0}%")
    } else if p >= 1.0 {
        format!("{p:.1}%")
    } else {
        format!("{}%", backlash::error::number(p))
    }
}

/// The excitation periods motion with no period was measured over (every time-domain
/// method's, from where its verdict ended: its samples' span); None for a periodic orbit.
pub fn aperiodic_window(s: &backlash::SteadyState) -> Option<u32> {
    let span = s.orbit.dt * s.orbit.states.len() as f64 * s.omega / std::f64::consts::TAU;
    s.period.is_none().then_some(span.round() as u32)
}

fn steady_groups(app: &App, s: &backlash::SteadyState) -> Vec<Vec<Item>> {
    let verdict = s.exact_check.as_ref().map(|c| c.verdict);
    let none = verdict == Some(Verdict::None);
    let transient = s.stable_orbit.map(|o| format!("transient? stable period-{} orbit found", o.period));
    let long = format!("contracting, period > {}", backlash::methods::shooting::LONG_MULTIPLE);
    let stability = match s.stability {
        None if none => "no exact orbit near",
        Some(Stability::Stable) => "stable",
        Some(Stability::Neutral) => "neutral",
        Some(Stability::Unstable) => "unstable",
        // Each word of motion with no period only where its verdict backs it.
        None => match verdict {
            Some(Verdict::Chaotic) => "chaotic (λ > 0)",
            Some(Verdict::QuasiPeriodic) => "quasi-periodic (λ ≈ 0)",
            Some(Verdict::LongPeriod) => long.as_str(),
            _ if transient.is_some() => transient.as_deref().unwrap_or_default(),
            _ if s.period.is_none() => "no period found (undecided)",
            _ => "stability not known",
        },
    };
    let period = s.period.map_or("none".to_string(), |p| p.to_string());
    // A frequency-domain method's stability is the exact orbit's its check found, and the
    // check says how far the answer is from it.
    let distance = s.exact_check.as_ref().and_then(|c| c.distance).map(|d| d.largest());
    let words = if s.details.contains_key("stability_from") {
        let off = distance.map_or(String::new(), |d| format!(" {} off", percent(d)));
        vec![
            format!("{stability}, exact orbit{off}"),
            format!("{stability} (exact,{off})"),
            format!("{stability} (exact)"),
            stability.into(),
        ]
    } else if none {
        let off = distance.map_or("Newton found none".to_string(), |d| format!("nearest {} off", percent(d)));
        vec![format!("{stability}: {off}"), stability.into(), "no orbit".into()]
    } else {
        vec![stability.to_string()]
    };
    let mut first = vec![
        number("A", s.amplitude),
        Item { label: "period", value: Value::Text(vec![period]) },
        Item { label: "", value: Value::Text(words) },
    ];
    // Motion with no period: its extremes depend on the window and where it starts (the
    // attractor finder's A for the same set comes from another start).
    if let Some(n) = aperiodic_window(s) {
        first.push(Item { label: "", value: Value::Text(vec![format!("A over {n} T from this start")]) });
    }
    let mut out = vec![first];
    let mut dynamics = Vec::new();
    if let Some(m) = &s.floquet_multipliers {
        dynamics.push(number("|μ|", m.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max)));
    }
    if let Some(l) = s.lyapunov_exponent {
        dynamics.push(number("λ", l));
    }
    let reports = backlash::methods::info(&s.method).map_or(&[][..], |info| info.hooks.reports);
    for report in reports {
        if let Some(x) = s.details.get(report.key).and_then(serde_json::Value::as_f64) {
            dynamics.push(number(report.label, x));
        }
    }
    if !dynamics.is_empty() {
        out.push(dynamics);
    }
    let r = &s.rattle;
    let regime = match r.regime {
        Regime::NoImpact => "no impact",
        Regime::SingleSided => "single-sided",
        Regime::DoubleSided => "double-sided",
        Regime::Unbounded => "unbounded",
    };
    out.push(vec![
        text("rattle", &[regime]),
        number("imp+", r.impacts_drive),
        number("imp-", r.impacts_back),
        number("in gap", r.clearance_fraction),
        number("v imp", r.impact_velocity_max),
    ]);
    out.push(vec![number("max", s.max), number("min", s.min), number("mean", s.mean)]);
    if app.view() != View::Compare {
        if let Some(main) = app.main_result() {
            let from = pair(app.initial()[0], app.initial()[1]);
            let words: Vec<String> = match main.solution {
                Solution::FromStart => vec![format!("from {from}, after its transient"), format!("from {from}")],
                Solution::NearReference => {
                    vec![format!("started at the exact orbit from {from}"), format!("near exact from {from}")]
                }
                Solution::OwnGuess => vec!["its own first guess (no exact orbit)".into(), "own guess".into()],
            };
            out.push(vec![Item { label: "solution", value: Value::Text(words) }]);
        }
    }
    out
}

/// An entry as text in at most `room` cells.
fn entry(item: &Item, room: usize) -> String {
    let head = if item.label.is_empty() { String::new() } else { format!("{} ", item.label) };
    let rest = room.saturating_sub(width(&head));
    let value = match &item.value {
        Value::Number(x) => fit(*x, NUMBER.min(rest)).unwrap_or_else(|| "…".into()),
        Value::Numbers(list) if list.is_empty() => "none".into(),
        Value::Numbers(list) => {
            let mut out = String::new();
            for x in list {
                let next = fit(*x, 6).unwrap_or_default();
                if width(&out) + width(&next) + 2 > rest {
                    out.push('…');
                    break;
                }
                if !out.is_empty() {
                    out.push(' ');
                }
                out.push_str(&next);
            }
            out
        }
        Value::Tagged(word, x) => {
            let room = rest.saturating_sub(width(word) + 1);
            format!("{word} {}", fit(*x, NUMBER.min(room)).unwrap_or_else(|| "…".into()))
        }
        Value::Text(words) => words
            .iter()
            .find(|w| width(w) <= rest)
            .cloned()
            .unwrap_or_else(|| ellipsize(words.last().map_or("", |w| w), rest)),
    };
    format!("{head}{value}")
}

/// The readout's lines in `room` cells: each group's entries side by side while they fit,
/// its numbers padded alike so that wrapped lines line up.
pub fn lines(app: &App, room: usize) -> Vec<String> {
    layout(groups(app), room)
}

/// Groups of entries as lines of `room` cells (see [`lines`]).
pub fn layout(groups: Vec<Vec<Item>>, room: usize) -> Vec<String> {
    let mut out = Vec::new();
    for group in groups {
        let numbers = group.iter().filter(|i| matches!(i.value, Value::Number(_)));
        let cell = numbers.map(|i| width(&entry(i, room))).max().unwrap_or(0);
        let mut line = String::new();
        for item in &group {
            let left = if line.is_empty() { room } else { room.saturating_sub(width(&line) + 2) };
            let mut text = entry(item, left.max(1));
            // Words that only fit a line of their own go on one, and so does a number that
            // would lose digits in the room left (0.71875 is never shown as 1).
            let shortened = matches!(item.value, Value::Number(_) | Value::Tagged(..)) && text != entry(item, room);
            if !line.is_empty() && (width(&text) > left || text.ends_with('…') || shortened) {
                out.push(std::mem::take(&mut line).trim_end().to_string());
                text = entry(item, room);
            }
            if matches!(item.value, Value::Number(_)) {
                text = format!("{text:<cell$}");
            }
            if !line.is_empty() {
                line.push_str("  ");
            }
            line.push_str(&text);
        }
        out.push(line.trim_end().to_string());
    }
    out
}

/// Rows the readout wants in a column of `width` cells (borders included).
pub fn height(app: &App, width: u16) -> u16 {
    lines(app, width.saturating_sub(2) as usize).len() as u16 + 2
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let current = app.shown_is_current();
    let status = if current { "" } else { "updating…" };
    let method = backlash::METHODS[app.method()].short;
    let block = panel(app, &["Readout", method, status], area.width);
    let inner = block.inner(area);
    frame.render_widget(block, area);
    screen.readout = inner;
    let text: Vec<Line> = lines(app, inner.width as usize)
        .into_iter()
        .take(inner.height as usize)
        .map(|l| Line::from(Span::styled(l, theme.fg(theme.foreground))))
        .collect();
    frame.render_widget(Paragraph::new(text).style(theme.base()), inner);
}
