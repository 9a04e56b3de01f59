//! The screen's layout: where the last frame put its panels, plots, tabs and slider bars, and
//! the mapping from values to the plots' dots. Drawing writes it, the mouse reads it; neither
//! imports the other for it.

use ratatui::layout::Rect;
use std::collections::HashMap;

/// Dots per cell across and down.
pub const DOTS_X: i64 = 2;
pub const DOTS_Y: i64 = 4;

/// Values along one axis to dot positions; down the screen for y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mapping {
    pub lo: f64,
    pub hi: f64,
    pub dots: i64,
    /// Larger values have smaller dot numbers (the y axis).
    pub flipped: bool,
}

impl Mapping {
    /// The dot position of `v`, not rounded (outside 0..dots when `v` is out of bounds).
    pub fn dot(&self, v: f64) -> f64 {
        let t = (v - self.lo) / (self.hi - self.lo);
        let t = if self.flipped { 1.0 - t } else { t };
        t * (self.dots - 1) as f64
    }

    /// The cell of `v`, `per_cell` dots to a cell.
    pub fn cell(&self, v: f64, per_cell: i64) -> i64 {
        (self.dot(v).round() as i64).div_euclid(per_cell)
    }
}

/// The columns of a row's bar: the last third of a wide row, 6 cells of a narrow one.
pub fn bar_columns(rows: Rect) -> (u16, u16) {
    let width = if rows.width >= 40 { rows.width / 3 } else { 6 }.min(rows.width);
    (rows.x + rows.width - width, width)
}

/// What drawing keeps from one frame to the next.
#[derive(Debug, Clone, Default)]
pub struct Screen {
    /// Where the parameter rows were drawn (for the mouse).
    pub panel_rows: Rect,
    /// The first parameter row shown.
    pub panel_scroll: usize,
    /// Chart scales held while sliders move: chart name to (x bounds, y bounds).
    pub held: HashMap<&'static str, ([f64; 2], [f64; 2])>,
    /// The app's scale epoch the held scales belong to.
    pub held_epoch: u64,
    /// Where this frame's plots put their data.
    pub plots: Vec<PlotFrame>,
    /// Where each method's tab was drawn.
    pub tabs: Vec<(Rect, usize)>,
    /// Where the readout's lines were drawn.
    pub readout: Rect,
    /// Where the compare view's legend entries were drawn, with their method.
    pub legend: Vec<(Rect, usize)>,
}

/// Where a plot put its data, for the mouse, held scales and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotFrame {
    pub name: &'static str,
    /// The cells of the data (the axes are left of and below it).
    pub data: Rect,
    /// The data with its axes and labels.
    pub area: Rect,
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub x_decades: bool,
    pub y_decades: bool,
}

impl PlotFrame {
    /// The x value at the middle of a column of the data (the raster's mapping inverted).
    pub fn x_at(&self, column: u16) -> f64 {
        self.x_at_dot(DOTS_X as f64 * column as f64 + 0.5)
    }

    /// The x value at a dot of the data counted from its left (fractional).
    pub fn x_at_dot(&self, dot: f64) -> f64 {
        let dots = (self.data.width as i64 * DOTS_X) as f64;
        self.x[0] + dot / (dots - 1.0).max(1.0) * (self.x[1] - self.x[0])
    }

    /// The raster's mapping of x values to dots across the data.
    pub fn x_mapping(&self) -> Mapping {
        Mapping { lo: self.x[0], hi: self.x[1], dots: self.data.width as i64 * DOTS_X, flipped: false }
    }

    /// The raster's mapping of y values to dots down the data.
    pub fn y_mapping(&self) -> Mapping {
        Mapping { lo: self.y[0], hi: self.y[1], dots: self.data.height as i64 * DOTS_Y, flipped: true }
    }

    /// The y value at a dot of the data counted from its top (fractional: 1.5 is the middle
    /// of the first row).
    pub fn y_at_dot(&self, dot: f64) -> f64 {
        let dots = (self.data.height as i64 * DOTS_Y) as f64;
        self.y[1] - dot / (dots - 1.0).max(1.0) * (self.y[1] - self.y[0])
    }
}
