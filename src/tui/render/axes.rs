//! Axis bounds on round numbers with evenly spaced tick labels (ratatui spreads labels evenly
//! between the bounds, so the bounds themselves must be ticks).

use super::super::app::App;
use super::super::sliders::format_number;
use super::Screen;

/// A step of 1, 2 or 5 times a power of ten near `raw`.
fn nice_step(raw: f64) -> f64 {
    let power = 10f64.powf(raw.log10().floor());
    let f = raw / power;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * power
}

/// An axis: its bounds and tick labels.
pub type AxisSpec = ([f64; 2], Vec<String>);

/// Bounds on ticks covering [lo, hi] and the labels of at most `max_ticks` ticks.
pub fn nice_axis(lo: f64, hi: f64, max_ticks: usize) -> ([f64; 2], Vec<String>) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() { (lo.min(hi), lo.max(hi)) } else { (0.0, 1.0) };
    if hi - lo <= 1e-12 * (lo.abs() + hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo -= pad;
        hi += pad;
    }
    // Two intervals at least: a range across zero always spans two steps.
    let intervals = max_ticks.max(3) - 1;
    let mut step = nice_step((hi - lo) / intervals as f64);
    let (mut a, mut b) = ((lo / step).floor() * step, (hi / step).ceil() * step);
    for _ in 0..60 {
        if ((b - a) / step).round() as usize <= intervals {
            break;
        }
        step = nice_step(step * 1.5);
        a = (lo / step).floor() * step;
        b = (hi / step).ceil() * step;
    }
    let n = ((b - a) / step).round() as usize;
    let labels = (0..=n).map(|i| format_number(a + i as f64 * step)).collect();
    ([a, b], labels)
}

/// The axes of chart `name`: computed from the data, or the held ones while scales are held.
pub fn held_axes(
    app: &App,
    screen: &mut Screen,
    name: &'static str,
    x: (f64, f64),
    y: (f64, f64),
    ticks: (usize, usize),
) -> (AxisSpec, AxisSpec) {
    let fresh = (nice_axis(x.0, x.1, ticks.0), nice_axis(y.0, y.1, ticks.1));
    let held = &mut screen.held;
    if app.hold_scale() {
        if let Some((xb, yb)) = held.get(name) {
            let relabel = |b: [f64; 2], n: usize| -> ([f64; 2], Vec<String>) {
                let n = n.max(2);
                (b, (0..n).map(|i| format_number(b[0] + (b[1] - b[0]) * i as f64 / (n - 1) as f64)).collect())
            };
            return (relabel(*xb, fresh.0 .1.len()), relabel(*yb, fresh.1 .1.len()));
        }
    }
    held.insert(name, (fresh.0 .0, fresh.1 .0));
    fresh
}

/// Data bounds of points, ignoring non-finite ones.
pub fn extent(points: impl IntoIterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for (a, b) in points {
        if a.is_finite() && b.is_finite() {
            x = (x.0.min(a), x.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
    }
    if x.0 > x.1 {
        x = (0.0, 1.0);
    }
    if y.0 > y.1 {
        y = (0.0, 1.0);
    }
    (x, y)
}

/// Tick counts that fit an area: one x label per ~12 columns, one y label per ~3 rows.
pub fn ticks_for(width: u16, height: u16) -> (usize, usize) {
    (((width / 12) as usize).clamp(3, 7), ((height / 3) as usize).clamp(3, 6))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_data() {
        let (b, labels) = nice_axis(-0.043, 0.083, 5);
        assert!(b[0] <= -0.043 && b[1] >= 0.083);
        assert!(labels.len() <= 5, "{labels:?}");
        assert_eq!(labels.first().unwrap(), "-0.05");
        let (b, _) = nice_axis(3.0, 3.0, 4);
        assert!(b[0] < 3.0 && b[1] > 3.0);
        // Few ticks across zero still terminate with round bounds.
        let (b, labels) = nice_axis(-0.0565, 0.0965, 2);
        assert_eq!(b, [-0.1, 0.1]);
        assert_eq!(labels.len(), 3);
    }
}
