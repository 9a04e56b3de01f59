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

/// Draws a plot on the held bounds of its chart while scales are held; remembers the bounds
/// it drew with (for holding) and where it drew (for tests).
pub fn draw_plot(frame: &mut Frame, app: &App, screen: &mut Screen, mut plot: Plot, area: Rect) {
    if app.hold_scale() {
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
