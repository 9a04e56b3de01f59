//! Y scales set by the user, chart by chart: bounds typed, zoom and pan in steps, and a log
//! scale on charts of magnitudes. A chart keeps its own scale (its data's extent) until one is
//! set, and `0` gives it back. The gear pair's view and a train's share it: each lists its
//! charts ([`Chart`]) and keeps a [`YScales`]; the drawing puts every plot on its scale
//! (`render::scales`).

use super::keymap::Action;
use super::sliders::format_number as short;
use ratatui::crossterm::event::{KeyCode, KeyEvent};
use std::collections::HashMap;

/// How a chart's y values may be scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Values {
    /// Signed values (d(t), d'): a linear scale only.
    Linear,
    /// Magnitudes, zero and up (A, |D_k|): linear, or log on request.
    Magnitude,
    /// Drawn in decades already (the spectrum): bounds are typed as values above zero.
    Decades,
}

/// A chart of a view whose y scale can be set: the name its plot is drawn under, and what the
/// strip calls it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chart {
    pub name: &'static str,
    pub label: &'static str,
    pub values: Values,
}

impl Chart {
    pub const fn new(name: &'static str, label: &'static str, values: Values) -> Chart {
        Chart { name, label, values }
    }
    /// Its y axis is in decades as this scale draws it.
    fn in_decades(&self, scale: &YScale) -> bool {
        self.values == Values::Decades || scale.log
    }
}

/// The largest number of zoom steps either way: 2^40 is past any double's use on a chart.
const MOST_ZOOM: i32 = 40;
/// How far the middle may move, in spans of the chart's own (or typed) bounds.
const MOST_PAN: f64 = 1000.0;

/// What the user set for one chart; the default is the chart's own scale.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct YScale {
    /// Bounds typed, in the chart's values (not decades), instead of its own.
    pub bounds: Option<[f64; 2]>,
    /// Zoom steps in: each halves the shown span (negative steps double it).
    pub zoom: i32,
    /// The middle moved up by this many spans of the own (or typed) bounds; a pan step is a
    /// quarter of the shown span, so steps at any zoom add up exactly (powers of two).
    pub pan: f64,
    /// A log scale (charts of magnitudes).
    pub log: bool,
}

/// What a key asks of the selected chart's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    Zoom(i32),
    Pan(i32),
    Log,
    Own,
    /// Typed bounds (None: the chart's own again); zoom and pan start again from them.
    Bounds(Option<[f64; 2]>),
}

impl YScale {
    pub fn is_own(&self) -> bool {
        *self == YScale::default()
    }

    /// It moves the y range from the chart's own: bounds typed, or zoomed or panned.
    pub fn moves_range(&self) -> bool {
        self.bounds.is_some() || self.zoom != 0 || self.pan != 0.0
    }

    /// What the strip says of it, beside the bounds drawn.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        match self.bounds {
            // As typed, every digit (the shortest form that reads back to them).
            Some([lo, hi]) => parts.push(format!("typed {lo} … {hi}")),
            None if !self.moves_range() => parts.push("own scale".into()),
            None => parts.push("own".into()),
        }
        if self.zoom != 0 {
            parts.push(match self.zoom > 0 {
                true => format!("zoom ×{}", short(2f64.powi(self.zoom))),
                false => format!("zoom ÷{}", short(2f64.powi(-self.zoom))),
            });
        }
        if self.pan != 0.0 {
            parts.push(format!("moved {} spans", short(self.pan)));
        }
        if self.log {
            parts.push("log".into());
        }
        parts.join(", ")
    }
}

/// Bounds typed as `LO HI` (or `LO:HI`, `LO,HI`); empty or `auto`: the chart's own. Refuses
/// what is not two finite numbers in order, and bounds at or below zero on a log scale.
pub fn parse_bounds(text: &str, positive: bool) -> Result<Option<[f64; 2]>, String> {
    let text = text.trim();
    if text.is_empty() || text == "auto" || text == "own" {
        return Ok(None);
    }
    let parts: Vec<&str> =
        text.split(|c: char| c.is_whitespace() || c == ':' || c == ',').filter(|p| !p.is_empty()).collect();
    let [lo, hi] = parts.as_slice() else {
        return Err(format!("`{text}`: type two bounds, LO HI (for example 0 1.5), or nothing for the chart's own"));
    };
    let number = |p: &str| p.parse::<f64>().ok().filter(|x| x.is_finite());
    let (Some(lo), Some(hi)) = (number(lo), number(hi)) else {
        return Err(format!("`{text}`: the bounds must be finite numbers"));
    };
    if lo >= hi {
        return Err(format!("`{text}`: the lower bound must be below the upper one"));
    }
    if positive && lo <= 0.0 {
        return Err(format!("`{text}`: a log scale needs bounds above zero"));
    }
    Ok(Some([lo, hi]))
}

/// The scales set on a view's charts, by chart name.
#[derive(Debug, Clone, Default)]
pub struct YScales {
    set: HashMap<&'static str, YScale>,
}

impl YScales {
    pub fn get(&self, name: &str) -> YScale {
        self.set.get(name).copied().unwrap_or_default()
    }

    /// A scale is set on this chart (held scales give way to it).
    pub fn is_set(&self, name: &str) -> bool {
        !self.get(name).is_own()
    }

    /// Forgets every scale (a new preset: other values).
    pub fn clear(&mut self) {
        self.set.clear();
    }

    /// Changes the chart's scale; the message says what it is now, or why not.
    pub fn change(&mut self, chart: &Chart, change: Change) -> Result<String, String> {
        let mut scale = self.get(chart.name);
        match change {
            Change::Zoom(by) => {
                let zoom = scale.zoom + by;
                if zoom.abs() > MOST_ZOOM {
                    return Err(format!("{}: zoomed as far as it goes", chart.label));
                }
                // The middle of what is shown stays.
                scale.zoom = zoom;
            }
            Change::Pan(by) => {
                let pan = scale.pan + f64::from(by) * 0.25 * 0.5f64.powi(scale.zoom);
                if pan.abs() > MOST_PAN {
                    return Err(format!("{}: panned as far as it goes", chart.label));
                }
                scale.pan = pan;
            }
            Change::Log => {
                if chart.values != Values::Magnitude {
                    let why = match chart.values {
                        Values::Decades => "is in decades already",
                        _ => "has signed values: a log scale would drop half of them",
                    };
                    return Err(format!("{} {why}", chart.label));
                }
                if let Some([lo, _]) = scale.bounds.filter(|b| b[0] <= 0.0 && !scale.log) {
                    return Err(format!(
                        "{}: its typed bounds start at {}; a log scale needs them above zero (type new ones)",
                        chart.label, lo
                    ));
                }
                scale.log = !scale.log;
                // Zoom and pan were steps of the other scale.
                (scale.zoom, scale.pan) = (0, 0.0);
            }
            Change::Own => scale = YScale::default(),
            Change::Bounds(bounds) => {
                (scale.bounds, scale.zoom, scale.pan) = (bounds, 0, 0.0);
            }
        }
        self.set.insert(chart.name, scale);
        self.set.retain(|_, s| !s.is_own());
        Ok(format!("{}: {}", chart.label, scale.describe()))
    }

    /// The typed bounds must be above zero on this chart as its scale draws it.
    pub fn wants_positive(&self, chart: &Chart) -> bool {
        chart.in_decades(&self.get(chart.name))
    }
}

/// Where a key of the scale popup leaves it.
#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// The popup on chart `usize` (the same, or the one selected).
    Chart(usize),
    /// Typing the chart's bounds, from this text.
    Typing(String),
    Closed,
}

/// A key of the scale popup on chart `selected` of `charts`: where it leaves the popup, and
/// the message to show (what the scale is now, or why it did not change).
pub fn key(
    scales: &mut YScales,
    charts: &[Chart],
    selected: usize,
    action: Option<Action>,
    key: &KeyEvent,
) -> (Next, Option<String>) {
    let Some(chart) = charts.get(selected) else { return (Next::Closed, None) };
    let change = match action {
        Some(Action::Close) => return (Next::Closed, None),
        Some(Action::Select) => {
            let back = matches!(key.code, KeyCode::Up | KeyCode::BackTab | KeyCode::Char('k'));
            let n = charts.len();
            return (Next::Chart((selected + if back { n - 1 } else { 1 }) % n), None);
        }
        Some(Action::Type) => {
            let text = scales.get(chart.name).bounds.map_or(String::new(), |[lo, hi]| format!("{lo} {hi}"));
            return (Next::Typing(text), None);
        }
        Some(Action::Zoom) => Change::Zoom(if key.code == KeyCode::Char('-') { -1 } else { 1 }),
        Some(Action::Pan) => Change::Pan(if matches!(key.code, KeyCode::PageUp | KeyCode::Up) { 1 } else { -1 }),
        Some(Action::LogScale) => Change::Log,
        Some(Action::OwnScale) => Change::Own,
        _ => return (Next::Chart(selected), None),
    };
    let said = scales.change(chart, change).unwrap_or_else(|why| why);
    (Next::Chart(selected), Some(said))
}

/// Bounds typed for chart `selected`: taken (back to the popup on it), or refused with the
/// typing kept; the message says which.
pub fn typed(scales: &mut YScales, charts: &[Chart], selected: usize, text: String) -> (Next, String) {
    let Some(chart) = charts.get(selected) else { return (Next::Closed, String::new()) };
    match parse_bounds(&text, scales.wants_positive(chart)) {
        Ok(bounds) => {
            let said = scales.change(chart, Change::Bounds(bounds)).unwrap_or_else(|why| why);
            (Next::Chart(selected), said)
        }
        Err(why) => (Next::Typing(text), why),
    }
}
