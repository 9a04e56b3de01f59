//! What a chart's axes cover: the data's extent, or the bounds held from an earlier frame
//! while the user holds the scales.

use super::super::app::App;
use super::plot::{Plot, Range};
use super::Screen;
use ratatui::layout::Rect;
use ratatui::Frame;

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

/// The y extent of the points whose x lies in `x`: what the chart shows.
pub fn extent_within(points: impl IntoIterator<Item = (f64, f64)>, x: (f64, f64)) -> (f64, f64) {
    extent(points.into_iter().filter(|p| p.0 >= x.0 && p.0 <= x.1)).1
}

/// Share of the values each tail may leave outside [`bulk`]'s range.
const TAIL: f64 = 0.05;

/// The range of the bulk of `values` and whether it leaves some out: from the 5th to the 95th
/// percentile, widened by a tenth of that span each way; their whole extent where it is at
/// most half as wide again (nothing then is left out). A chart on it counts the values beyond
/// on its border (a diagram's resonant branch far below a chaotic band: the band gets the rows).
pub fn bulk(values: impl IntoIterator<Item = f64>) -> ((f64, f64), bool) {
    let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return ((0.0, 1.0), false);
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let whole = (v[0], v[n - 1]);
    let (lo, hi) = (v[(TAIL * n as f64) as usize], v[(((1.0 - TAIL) * n as f64) as usize).min(n - 1)]);
    let pad = 0.1 * (hi - lo);
    let inner = (lo - pad, hi + pad);
    if hi <= lo || whole.1 - whole.0 <= 1.5 * (inner.1 - inner.0) {
        return (whole, false);
    }
    let range = (inner.0.max(whole.0), inner.1.min(whole.1));
    (range, v.iter().any(|x| *x < range.0 || *x > range.1))
}

/// Draws a plot on the y scale set for it (`y`), else on the held bounds of its chart while
/// scales are held; remembers the bounds
/// it drew with (for holding) and where it drew (for tests).
pub fn draw_plot(frame: &mut Frame, app: &App, screen: &mut Screen, mut plot: Plot, area: Rect) {
    // A scale the user set wins over one held.
    let set = app.y_scales().is_set(plot.name);
    super::scales::apply_set(app.y_scales(), &mut plot);
    if app.hold_scale() && !set {
        if let Some((x, y)) = screen.held.get(plot.name) {
            plot.x.range = Range::Fixed(*x);
            plot.y.range = Range::Fixed(*y);
        }
    }
    if let Some(drawn) = plot.render(frame.buffer_mut(), area, app.theme()) {
        screen.held.entry(drawn.name).or_insert((drawn.x, drawn.y));
        screen.plots.push(drawn);
    }
}

#[cfg(test)]
mod tests {
    use super::bulk;

    /// free_play's diagram in small: 96 % of the points in a band, 4 % far below it on the
    /// resonant branch; the band sets the scale. Points spread evenly keep their whole extent.
    #[test]
    fn the_bulk_leaves_out_a_far_tail_only() {
        let band = (0..96).map(|i| -0.6 + 0.8 * i as f64 / 95.0);
        let tail = (0..4).map(|i| -2.05 + 0.1 * i as f64);
        let ((lo, hi), clipped) = bulk(band.clone().chain(tail));
        assert!(clipped);
        assert!(lo > -1.0 && lo < -0.6 && hi >= 0.2 - 1e-12, "{lo} {hi}");
        let ((lo, hi), clipped) = bulk(band.clone());
        assert!(!clipped && lo == -0.6 && (hi - 0.2).abs() < 1e-12, "{lo} {hi}");
        // A tail of a tenth is no tail: it keeps the scale.
        let wide = band.chain((0..11).map(|i| -2.05 + 0.01 * i as f64));
        assert!(!bulk(wide).1);
        assert_eq!(bulk([f64::NAN, 1.0]).0, (1.0, 1.0));
    }
}
