//! Round ticks for an axis of known cells: bounds that fit the data closely on a round grid,
//! and the finest 1-2-5 step whose labels, each centred on its value's cell, do not touch.

use crate::tui::layout::{Mapping, DOTS_X, DOTS_Y};

/// A labelled value on an axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub label: String,
}

/// Where labels go: along a row (x) or down a column (y).
#[derive(Debug, Clone, Copy)]
pub struct Room {
    pub cells: u16,
    pub horizontal: bool,
    /// Cells a label may reach past the first and the last cell (x only).
    pub overhang: (u16, u16),
}

impl Room {
    fn mapping(&self, bounds: [f64; 2]) -> (Mapping, i64) {
        let per = if self.horizontal { DOTS_X } else { DOTS_Y };
        let m = Mapping { lo: bounds[0], hi: bounds[1], dots: self.cells as i64 * per, flipped: !self.horizontal };
        (m, per)
    }

    /// The cell each label is centred on.
    pub fn cell(&self, bounds: [f64; 2], value: f64) -> i64 {
        let (m, per) = self.mapping(bounds);
        m.cell(value, per)
    }

    /// The ticks whose labels fit without touching (one blank between labels across, one row
    /// down), with the first and last kept where they fit.
    fn span(&self, bounds: [f64; 2], t: &Tick) -> (i64, i64) {
        let c = self.cell(bounds, t.value);
        let len = if self.horizontal { t.label.chars().count() as i64 } else { 1 };
        let start = c - (len - 1) / 2;
        (start, start + len - 1)
    }

    /// The ticks whose labels fit inside the room (a label at an end may not), if the kept
    /// ones do not touch.
    fn keep(&self, bounds: [f64; 2], ticks: Vec<Tick>) -> Option<Vec<Tick>> {
        let (lo, hi) = if self.horizontal {
            (-(self.overhang.0 as i64), self.cells as i64 - 1 + self.overhang.1 as i64)
        } else {
            (0, self.cells as i64 - 1)
        };
        let kept: Vec<Tick> = ticks
            .into_iter()
            .filter(|t| {
                let (start, end) = self.span(bounds, t);
                start >= lo && end <= hi
            })
            .collect();
        let mut spans: Vec<(i64, i64)> = kept.iter().map(|t| self.span(bounds, t)).collect();
        spans.sort();
        // One blank between labels; a column of two rows has none to spare, and its two
        // labels, each on its own row, do not run together.
        let gap = if !self.horizontal && self.cells <= 2 { 0 } else { 1 };
        spans.windows(2).all(|w| w[1].0 > w[0].1 + gap).then_some(kept)
    }
}

/// The next step of the 1-2-5 ladder at or above `x`.
fn ladder(x: f64) -> f64 {
    let power = 10f64.powf(x.log10().floor());
    let f = x / power;
    let m = if f <= 1.0 + 1e-9 {
        1.0
    } else if f <= 2.0 + 1e-9 {
        2.0
    } else if f <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    m * power
}

/// The grid bounds snap to: half a step of 1 or 2, a fifth of a step of 5.
fn minor(step: f64) -> f64 {
    let m = step / 10f64.powf(step.log10().floor());
    if (m - 5.0).abs() < 1e-6 {
        step / 5.0
    } else {
        step / 2.0
    }
}

/// A tick label: decimals enough for the step, exponent form for the very large and small.
pub fn label(v: f64, step: f64, largest: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&largest) {
        let decimals = (v.abs().log10().floor() - step.log10().floor()).clamp(0.0, 6.0) as usize;
        return format!("{v:.decimals$e}");
    }
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// `k` times `grid`, rid of the binary noise of the product (12 x 0.05 is 0.6, not 0.6000000000000001).
fn times(k: f64, grid: f64) -> f64 {
    let scale = 10f64.powi((1.0 - grid.log10().floor()) as i32);
    if scale.is_finite() && scale > 0.0 {
        (k * grid * scale).round() / scale
    } else {
        k * grid
    }
}

/// The multiples of `step` within `bounds`, labelled.
fn multiples(bounds: [f64; 2], step: f64) -> Vec<Tick> {
    let first = (bounds[0] / step - 1e-9).ceil() as i64;
    let last = (bounds[1] / step + 1e-9).floor() as i64;
    let largest = bounds[0].abs().max(bounds[1].abs());
    (first..=last).map(|k| times(k as f64, step)).map(|v| Tick { value: v, label: label(v, step, largest) }).collect()
}

/// Bounds and ticks. `fixed`: the bounds stay as given (held scales); otherwise they cover
/// [lo, hi] on the round grid of the chosen step.
pub fn fit(lo: f64, hi: f64, fixed: bool, room: Room) -> ([f64; 2], Vec<Tick>) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() { (lo.min(hi), lo.max(hi)) } else { (0.0, 1.0) };
    if hi - lo <= 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo -= pad;
        hi += pad;
    }
    // The 1-2-5 steps from `first` up to four times the range.
    let ladder_from = |first: f64| -> Vec<f64> {
        std::iter::successors(Some(first), |s| Some(ladder(s * 1.01)))
            .take_while(|s| *s <= 4.0 * (hi - lo))
            .take(40)
            .collect()
    };
    let first_step = ladder((hi - lo) / room.cells.max(1) as f64);
    let steps = ladder_from(first_step);
    let bounds_for = |g: f64| {
        if fixed {
            [lo, hi]
        } else {
            [times((lo / g + 1e-9).floor(), g), times((hi / g - 1e-9).ceil(), g)]
        }
    };
    // In order of preference: close bounds with two labels or more; bounds on whole steps
    // that stretch the data's range by a quarter at most; close bounds with one label.
    // Two labels on bounds more than twice the data's range squeeze the data into a corner
    // (0 and 2 around 0.6..1.1): every n-th label of a finer step is the better scale.
    let close = |step: f64, least: usize| {
        let bounds = bounds_for(minor(step));
        let ticks = room.keep(bounds, multiples(bounds, step))?;
        let loose = least >= 2 && !fixed && bounds[1] - bounds[0] > 2.0 * (hi - lo);
        (ticks.len() >= least && !loose).then_some((bounds, ticks))
    };
    let whole = |step: f64| {
        let bounds = bounds_for(step);
        let ticks = room.keep(bounds, multiples(bounds, step))?;
        let snug = bounds[1] - bounds[0] <= 1.25 * (hi - lo);
        (snug && ticks.len() >= 2).then_some((bounds, ticks))
    };
    // Close bounds with every n-th multiple labelled (0.2 steps of a ±0.25 axis in six rows:
    // -0.2, 0, 0.2), aligned on n steps, rather than a lone label.
    // Where those leave one label (-1, 0, 1 in three rows), every n-th from the first instead
    // (-1 and 1): two labels at their values are a scale, one is not.
    let thinned = |step: f64| {
        let bounds = bounds_for(minor(step));
        let all = multiples(bounds, step);
        let first = all.first().map_or(0, |t| (t.value / step).round() as i64);
        (2..=5).find_map(|n: i64| {
            [0, first].into_iter().find_map(|origin| {
                let picked: Vec<Tick> = all
                    .iter()
                    .filter(|t| ((t.value / step).round() as i64 - origin).rem_euclid(n) == 0)
                    .cloned()
                    .collect();
                room.keep(bounds, picked).filter(|t| t.len() >= 2).map(|t| (bounds, t))
            })
        })
    };
    let found = steps.iter().find_map(|&s| close(s, 2)).or_else(|| steps.iter().find_map(|&s| whole(s)));
    let found = found.or_else(|| steps.iter().find_map(|&s| thinned(s)));
    // Else thinned labels of a step finer than one label a cell: on an axis of two rows,
    // every third 0.2 of ±0.4 labels -0.4 and 0.2, where the coarser steps label 0 alone.
    let found = found
        .or_else(|| ladder_from(ladder((hi - lo) / (4.0 * room.cells.max(1) as f64))).into_iter().find_map(thinned));
    let found = found.or_else(|| steps.iter().find_map(|&s| close(s, 1)));
    // Nothing fits a label: the finest close bounds, unlabelled.
    found.unwrap_or_else(|| (bounds_for(minor(first_step)), Vec::new()))
}

/// Given ticks thinned to every n-th (the smallest n whose labels fit).
pub fn thin(ticks: &[Tick], bounds: [f64; 2], room: Room) -> Vec<Tick> {
    let inside: Vec<Tick> =
        ticks.iter().filter(|t| t.value >= bounds[0] - 1e-9 && t.value <= bounds[1] + 1e-9).cloned().collect();
    for n in 1..=inside.len().max(1) {
        if let Some(kept) = room.keep(bounds, inside.iter().step_by(n).cloned().collect()) {
            return kept;
        }
    }
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn across(cells: u16) -> Room {
        Room { cells, horizontal: true, overhang: (3, 0) }
    }

    #[test]
    fn a_sweep_range_is_the_axis() {
        let (b, ticks) = fit(0.6, 1.1, false, across(40));
        assert_eq!(b, [0.6, 1.1]);
        assert!(ticks.len() >= 3, "{ticks:?}");
        assert!(ticks.iter().all(|t| (t.label.parse::<f64>().unwrap() - t.value).abs() < 1e-9));
    }

    #[test]
    fn small_data_gets_a_small_axis() {
        let (b, _) = fit(0.0, 0.63, false, Room { cells: 10, horizontal: false, overhang: (0, 0) });
        assert!(b[1] >= 0.63 && b[1] <= 0.7, "{b:?}");
        let (b, ticks) = fit(-2.0e-13, 3.0e-13, false, across(30));
        assert!(b[0] <= -2.0e-13 && b[1] >= 3.0e-13 && b[1] < 1e-12, "{b:?}");
        assert!(ticks.iter().all(|t| t.label.contains('e') || t.label == "0"), "{ticks:?}");
    }

    /// d(t) of Table 1 at w = 0.6 in the six rows of an 80x24 frame: more than a lone `0`.
    #[test]
    fn a_short_axis_keeps_two_labels_or_more() {
        let room = Room { cells: 6, horizontal: false, overhang: (0, 0) };
        let (b, ticks) = fit(-0.2456, 0.262, false, room);
        assert!(b[0] <= -0.2456 && b[1] >= 0.262, "{b:?}");
        assert!(ticks.len() >= 2, "{ticks:?}");
        assert_eq!(room.keep(b, ticks.clone()).as_ref(), Some(&ticks), "labels do not touch");
    }

    /// Issue 29: three rows (a 60x20 frame's d(t)) still get a scale, its two ends.
    #[test]
    fn three_rows_keep_two_labels() {
        let room = Room { cells: 3, horizontal: false, overhang: (0, 0) };
        for (lo, hi) in [(-0.5, 0.5), (-0.47, 0.52), (-1.2, 0.9), (0.0, 0.63)] {
            let (b, ticks) = fit(lo, hi, false, room);
            assert!(b[0] <= lo && b[1] >= hi, "{b:?}");
            assert!(ticks.len() >= 2, "{lo}..{hi}: {ticks:?}");
            assert_eq!(room.keep(b, ticks.clone()).as_ref(), Some(&ticks), "labels do not touch");
        }
    }

    /// Issue 29: two rows (a 60x20 frame's A(w) and phase plane) get both ends labelled.
    #[test]
    fn two_rows_keep_two_labels() {
        let room = Room { cells: 2, horizontal: false, overhang: (0, 0) };
        // (-0.35, 0.4): the large orbit's d' at 60x20, which had its 0 alone.
        for (lo, hi) in [(-0.5, 0.5), (0.0, 0.63), (-0.06, 0.06), (-0.35, 0.4)] {
            let (b, ticks) = fit(lo, hi, false, room);
            assert!(b[0] <= lo && b[1] >= hi, "{b:?}");
            assert_eq!(ticks.len(), 2, "{lo}..{hi}: {ticks:?}");
            // Each label on its own row, at its value.
            let rows: Vec<i64> = ticks.iter().map(|t| room.cell(b, t.value)).collect();
            assert!(rows[0] != rows[1], "{ticks:?} on rows {rows:?}");
        }
    }

    /// Issue 29: the phase plane's x axis at 60x20 (nine cells) and A(w)'s, whose two labels
    /// must not sit on bounds that squeeze the data into a corner: at ten cells under a y label
    /// of three (overhang four) 0.6..1.1 got 0 and 2.
    #[test]
    fn a_narrow_axis_keeps_a_scale_on_snug_bounds() {
        for (cells, overhang, lo, hi) in [(9u16, 5, -0.0432, 0.0832), (10, 4, 0.6, 1.1), (13, 4, 0.6, 1.1)] {
            let room = Room { cells, horizontal: true, overhang: (overhang, 0) };
            let (b, ticks) = fit(lo, hi, false, room);
            assert!(ticks.len() >= 2, "{cells} cells, {lo}..{hi}: {ticks:?}");
            assert!(b[1] - b[0] <= 2.0 * (hi - lo), "{cells} cells, {lo}..{hi}: bounds {b:?}");
        }
    }

    #[test]
    fn labels_never_touch() {
        for cells in [8u16, 13, 20, 37, 90] {
            let room = across(cells);
            let (b, ticks) = fit(-0.0565, 0.0965, false, room);
            assert_eq!(room.keep(b, ticks.clone()).as_ref(), Some(&ticks), "{cells}: {ticks:?}");
        }
    }
}
