//! The plot's cells: braille dots (2x4 per cell) drawn with dash patterns, and whole-cell
//! glyphs. One mapping from values to dots serves the data and the tick labels, so a label
//! sits where its value is drawn (it is ratatui's canvas mapping: the bounds land on the
//! first and the last dot).

use ratatui::style::Color;

use super::super::super::layout::{Mapping, DOTS_X, DOTS_Y};

/// How a line is drawn: the on and off runs of dots along its path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
    DashDot,
    Sparse,
}

impl Stroke {
    /// Every stroke, in the order methods take them.
    pub const ALL: [Stroke; 5] = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted, Stroke::DashDot, Stroke::Sparse];

    fn pattern(self) -> &'static [bool] {
        const T: bool = true;
        const F: bool = false;
        match self {
            Stroke::Solid => &[T],
            Stroke::Dashed => &[T, T, T, T, F, F],
            Stroke::Dotted => &[T, F],
            Stroke::DashDot => &[T, T, T, F, T, F],
            Stroke::Sparse => &[T, F, F, F],
        }
    }
}

/// What a cell holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ink {
    Empty,
    /// Braille dots (bit i as in U+2800 + bits) in one colour, the colour of the last.
    Dots(u8, Color),
    /// A whole-cell glyph; `under` ones (rules) give way to any data drawn later.
    Glyph(char, Color, bool),
}

impl Ink {
    pub fn symbol(&self) -> Option<(char, Color)> {
        match *self {
            Ink::Empty => None,
            Ink::Dots(bits, color) => Some((char::from_u32(0x2800 + bits as u32).unwrap_or(' '), color)),
            Ink::Glyph(c, color, _) => Some((c, color)),
        }
    }
}

pub struct Raster {
    pub cols: u16,
    pub rows: u16,
    pub x: Mapping,
    pub y: Mapping,
    ink: Vec<Ink>,
}

/// The bit of dot (dx, dy) within a braille cell.
fn bit(dx: i64, dy: i64) -> u8 {
    const BITS: [[u8; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];
    BITS[dx as usize][dy as usize]
}

impl Raster {
    pub fn new(cols: u16, rows: u16, x: [f64; 2], y: [f64; 2]) -> Raster {
        Raster {
            cols,
            rows,
            x: Mapping { lo: x[0], hi: x[1], dots: cols as i64 * DOTS_X, flipped: false },
            y: Mapping { lo: y[0], hi: y[1], dots: rows as i64 * DOTS_Y, flipped: true },
            ink: vec![Ink::Empty; cols as usize * rows as usize],
        }
    }

    pub fn ink(&self, col: u16, row: u16) -> Ink {
        self.ink[row as usize * self.cols as usize + col as usize]
    }

    fn slot(&mut self, col: i64, row: i64) -> Option<&mut Ink> {
        let inside = (0..self.cols as i64).contains(&col) && (0..self.rows as i64).contains(&row);
        inside.then(|| &mut self.ink[row as usize * self.cols as usize + col as usize])
    }

    /// Lights dot (dx, dy); a marker glyph already there stays on top.
    pub fn dot(&mut self, dx: i64, dy: i64, color: Color) {
        let Some(slot) = self.slot(dx.div_euclid(DOTS_X), dy.div_euclid(DOTS_Y)) else { return };
        let b = bit(dx.rem_euclid(DOTS_X), dy.rem_euclid(DOTS_Y));
        *slot = match *slot {
            Ink::Dots(bits, _) => Ink::Dots(bits | b, color),
            Ink::Glyph(c, g, false) => Ink::Glyph(c, g, false),
            _ => Ink::Dots(b, color),
        };
    }

    /// A glyph in a cell; an `under` glyph only where the cell is empty. A marker whose cell
    /// another marker holds goes to an empty cell beside it (right, then left) where there is
    /// one, so that both show (a fold and a grazing 0.0003 apart in w); else it takes the cell.
    pub fn glyph(&mut self, col: i64, row: i64, c: char, color: Color, under: bool) {
        let Some(&here) = self.slot(col, row).as_deref() else { return };
        let taken = matches!(here, Ink::Glyph(other, _, false) if other != c);
        if !under && taken {
            for side in [col + 1, col - 1] {
                if let Some(slot) = self.slot(side, row) {
                    if *slot == Ink::Empty {
                        *slot = Ink::Glyph(c, color, false);
                        return;
                    }
                }
            }
        }
        if let Some(slot) = self.slot(col, row) {
            if !under || *slot == Ink::Empty {
                *slot = Ink::Glyph(c, color, under);
            }
        }
    }

    /// The cells `layer` inked replace these cells.
    pub fn overlay(&mut self, layer: &Raster) {
        for (mine, theirs) in self.ink.iter_mut().zip(&layer.ink) {
            if *theirs != Ink::Empty {
                *mine = *theirs;
            }
        }
    }

    /// The dot of a data point (possibly far outside), or None for a non-finite one.
    pub fn dot_of(&self, (x, y): (f64, f64)) -> Option<(f64, f64)> {
        let p = (self.x.dot(x), self.y.dot(y));
        (p.0.is_finite() && p.1.is_finite()).then_some(p)
    }

    /// A polyline through the points, broken at non-finite ones, clipped to the grid, its dash
    /// pattern running on along the whole path.
    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: Stroke, color: Color) {
        let pattern = stroke.pattern();
        let mut step = 0usize;
        let mut last_dot: Option<(i64, i64)> = None;
        let mut previous: Option<(f64, f64)> = None;
        for &p in points {
            let here = self.dot_of(p);
            match (previous, here) {
                (Some(a), Some(b)) => {
                    if let Some((a, b)) = clip(a, b, self.x.dots as f64, self.y.dots as f64) {
                        for d in bresenham(a, b) {
                            if last_dot != Some(d) {
                                if pattern[step % pattern.len()] {
                                    self.dot(d.0, d.1, color);
                                }
                                step += 1;
                                last_dot = Some(d);
                            }
                        }
                    }
                }
                (None, Some(b)) if points.len() == 1 => self.dot(b.0.round() as i64, b.1.round() as i64, color),
                _ => {}
            }
            previous = here;
        }
    }
}

/// Liang-Barsky: the part of segment a-b inside [-0.5, w - 0.5] x [-0.5, h - 0.5].
fn clip(a: (f64, f64), b: (f64, f64), w: f64, h: f64) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 + 0.5), (dx, w - 0.5 - a.0), (-dy, a.1 + 0.5), (dy, h - 0.5 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    // Clamped too: with huge coordinates the ends lose precision, never their bounds.
    let inside = |x: f64, y: f64| (x.clamp(-0.5, w - 0.5), y.clamp(-0.5, h - 0.5));
    (t0 <= t1).then(|| (inside(a.0 + t0 * dx, a.1 + t0 * dy), inside(a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// The dots of a segment between two dot positions (rounded), first to last.
fn bresenham(a: (f64, f64), b: (f64, f64)) -> impl Iterator<Item = (i64, i64)> {
    let (mut x, mut y) = (a.0.round() as i64, a.1.round() as i64);
    let (x1, y1) = (b.0.round() as i64, b.1.round() as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = ((x1 - x).signum(), (y1 - y).signum());
    let mut err = dx + dy;
    let mut done = false;
    std::iter::from_fn(move || {
        if done {
            return None;
        }
        let here = (x, y);
        if x == x1 && y == y1 {
            done = true;
        } else {
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
        Some(here)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_map_to_the_first_and_last_dot() {
        let r = Raster::new(10, 5, [0.0, 1.0], [-1.0, 1.0]);
        assert_eq!(r.x.cell(0.0, DOTS_X), 0);
        assert_eq!(r.x.cell(1.0, DOTS_X), 9);
        assert_eq!(r.y.cell(1.0, DOTS_Y), 0);
        assert_eq!(r.y.cell(-1.0, DOTS_Y), 4);
    }

    #[test]
    fn lines_clip_and_dash() {
        let mut r = Raster::new(10, 2, [0.0, 1.0], [0.0, 1.0]);
        r.polyline(&[(-1e9, 0.5), (1e9, 0.5)], Stroke::Solid, Color::Reset);
        let lit = (0..10).filter(|&c| (0..2).any(|row| r.ink(c, row) != Ink::Empty)).count();
        assert_eq!(lit, 10, "a line far outside is clipped, not lost or looped over");
        let mut d = Raster::new(10, 2, [0.0, 1.0], [0.0, 1.0]);
        d.polyline(&[(0.0, 0.5), (1.0, 0.5)], Stroke::Dotted, Color::Reset);
        let dots: u32 = (0..10)
            .flat_map(|c| (0..2).map(move |row| (c, row)))
            .map(|(c, row)| match d.ink(c, row) {
                Ink::Dots(b, _) => b.count_ones(),
                _ => 0,
            })
            .sum();
        assert_eq!(dots, 10, "one dot in two of twenty");
    }
}
