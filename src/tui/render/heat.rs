//! How a map cell is painted: a category (regime, stability, period) or a level of a
//! continuous measure, as a colour for half-block cells, and as a glyph where colours are
//! few or none (NO_COLOR, the 16-colour theme), so the map reads without colour too.

use super::super::theme::Theme;
use super::map::ShownPoint;
use backlash::map::{Column, MapCell, Measure, Reading};
use backlash::rattle::Regime;
use backlash::solution::Stability;
use ratatui::style::Color;

/// What one cell of the map shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Paint {
    /// Not computed (yet).
    Empty,
    /// The method found no steady state there.
    Failed,
    /// The response grows without bound there (regime `unbounded`), whatever the measure.
    Unbounded,
    /// No value of this measure (no Lyapunov exponent measured, say).
    Missing,
    Category(usize),
    /// A level of a continuous measure, 0 to LEVELS - 1.
    Level(usize),
}

/// Colour levels of a continuous measure, and glyph levels where colour is not used.
pub const LEVELS: usize = 8;
const GLYPHS: [char; 5] = ['·', '░', '▒', '▓', '█'];

/// Stops of the viridis colour map (perceptually even, readable in grey and by most colour
/// vision deficiencies), at LEVELS even steps.
const VIRIDIS: [(u8, u8, u8); LEVELS] = [
    (68, 1, 84),
    (70, 50, 127),
    (54, 92, 141),
    (39, 127, 142),
    (31, 161, 135),
    (74, 194, 109),
    (159, 218, 58),
    (253, 231, 37),
];

/// The categories of a categorical measure: their names, short names and glyphs.
pub fn categories(measure: Measure) -> &'static [(&'static str, &'static str, char)] {
    match measure {
        Measure::Regime => {
            &[("no impact", "none", '·'), ("single-sided", "1-sided", '▒'), ("double-sided", "2-sided", '█')]
        }
        Measure::Stability => &[("stable", "stable", '·'), ("neutral", "neutral", '○'), ("unstable", "unst.", '×')],
        Measure::Stable => &[("unstable", "unst.", '×'), ("stable", "stable", '·')],
        Measure::Period => &[
            ("1", "1", '1'),
            ("2", "2", '2'),
            ("3", "3", '3'),
            ("4", "4", '4'),
            ("≥5", "≥5", '5'),
            ("no period", "none", '*'),
        ],
        _ => &[],
    }
}

/// How a theme draws a map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Two cells a character, as colours ('▀' over its background): themes with 256 colours
    /// or more.
    HalfBlocks,
    /// One cell a character, as a glyph (coloured where the theme has colours).
    Glyphs,
}

pub fn style(theme: &Theme) -> Style {
    let rich = |c: Color| matches!(c, Color::Rgb(..) | Color::Indexed(_));
    if !theme.monochrome && theme.series.iter().copied().all(rich) {
        Style::HalfBlocks
    } else {
        Style::Glyphs
    }
}

/// The paint of a cell under `column`, levels spread over `range`.
pub fn paint<P: ShownPoint>(column: Column, cell: Option<&MapCell<P>>, range: (f64, f64)) -> Paint {
    let Some(cell) = cell else { return Paint::Empty };
    let Ok(point) = &cell.steady else { return Paint::Failed };
    if point.unbounded() {
        return Paint::Unbounded;
    }
    match point.reading(column) {
        Some(Reading::Regime(regime)) => match regime {
            Regime::NoImpact => Paint::Category(0),
            Regime::SingleSided => Paint::Category(1),
            Regime::DoubleSided => Paint::Category(2),
            Regime::Unbounded => Paint::Unbounded,
        },
        Some(Reading::Stability(s)) => Paint::Category(match s {
            Stability::Stable => 0,
            Stability::Neutral => 1,
            Stability::Unstable => 2,
        }),
        Some(Reading::Flag(stable)) => Paint::Category(usize::from(stable)),
        Some(Reading::Period(p)) => Paint::Category((p as usize).clamp(1, 5) - 1),
        // The last of the period's categories: no period.
        None if column.measure == Measure::Period => Paint::Category(5),
        Some(Reading::Number(v)) if v.is_finite() => Paint::Level(level(v, range)),
        _ => Paint::Missing,
    }
}

/// How much a paint says, for the cell that holds several points: a failure over any data
/// (a band of failures stays in sight), data over no data, and among data the most rattle,
/// the least stability, the longest period, the highest level.
pub fn rank(paint: Paint, measure: Measure) -> (u8, usize) {
    match paint {
        Paint::Empty => (0, 0),
        Paint::Missing => (1, 0),
        Paint::Failed => (4, 0),
        Paint::Unbounded => (4, 1),
        // Unstable (0) says more than stable (1).
        Paint::Category(c) if measure == Measure::Stable => (3, 1 - c.min(1)),
        Paint::Category(c) | Paint::Level(c) => (3, c),
    }
}

/// The level of `v` in `range` (the top level holds the maximum).
pub fn level(v: f64, (lo, hi): (f64, f64)) -> usize {
    if hi <= lo {
        return LEVELS / 2;
    }
    (((v - lo) / (hi - lo) * LEVELS as f64).floor().max(0.0) as usize).min(LEVELS - 1)
}

/// The colour of a paint in this theme.
pub fn color(paint: Paint, measure: Measure, theme: &Theme) -> Color {
    if theme.monochrome {
        return Color::Reset;
    }
    match paint {
        Paint::Empty => theme.background,
        Paint::Failed => theme.foreground,
        Paint::Unbounded => theme.accent,
        Paint::Missing => theme.muted,
        Paint::Category(c) => match measure {
            Measure::Period if c < 5 => theme.series_color(c),
            Measure::Period => theme.error,
            Measure::Stable => [theme.error, theme.ok][c.min(1)],
            _ => [theme.ok, theme.warning, theme.error][c.min(2)],
        },
        Paint::Level(l) => ramp(l, theme),
    }
}

/// Level `l` of the colour ramp in the theme's kind of colour.
fn ramp(l: usize, theme: &Theme) -> Color {
    let (r, g, b) = VIRIDIS[l.min(LEVELS - 1)];
    match theme.series.first() {
        Some(Color::Rgb(..)) => Color::Rgb(r, g, b),
        Some(Color::Indexed(_)) => {
            // The nearest colour of xterm's 6x6x6 cube.
            let six = |c: u8| ((c as f64 / 255.0 * 5.0).round() as u8).min(5);
            Color::Indexed(16 + 36 * six(r) + 6 * six(g) + six(b))
        }
        // Sixteen colours: cold to warm, with the glyphs telling the levels too.
        _ => {
            [Color::Blue, Color::Blue, Color::Cyan, Color::Cyan, Color::Green, Color::Green, Color::Yellow, Color::Red]
                [l.min(LEVELS - 1)]
        }
    }
}

/// The glyph of a paint (the glyph style, and the key).
pub fn glyph(paint: Paint, measure: Measure) -> char {
    match paint {
        Paint::Empty => ' ',
        Paint::Failed => '?',
        Paint::Unbounded => '∞',
        Paint::Missing => '-',
        Paint::Category(c) => categories(measure).get(c).map_or('?', |(_, _, g)| *g),
        Paint::Level(l) => GLYPHS[l * GLYPHS.len() / LEVELS],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_cover_the_range_and_glyphs_rise_with_them() {
        assert_eq!(level(0.0, (0.0, 1.0)), 0);
        assert_eq!(level(1.0, (0.0, 1.0)), LEVELS - 1);
        assert_eq!(level(0.5, (0.0, 1.0)), LEVELS / 2);
        let glyphs: Vec<char> = (0..LEVELS).map(|l| glyph(Paint::Level(l), Measure::Amplitude)).collect();
        let rank = |c: &char| GLYPHS.iter().position(|g| g == c).unwrap();
        assert!(glyphs.windows(2).all(|w| rank(&w[0]) <= rank(&w[1])), "{glyphs:?}");
        assert_eq!((glyphs[0], glyphs[LEVELS - 1]), ('·', '█'));
        // A failure outranks any data; the most rattle and an unstable orbit outrank the rest.
        let rank = |p: Paint, m: Measure| super::rank(p, m);
        assert!(rank(Paint::Failed, Measure::Regime) > rank(Paint::Category(2), Measure::Regime));
        assert!(rank(Paint::Unbounded, Measure::Amplitude) > rank(Paint::Failed, Measure::Amplitude));
        assert!(rank(Paint::Category(2), Measure::Regime) > rank(Paint::Category(0), Measure::Regime));
        assert!(rank(Paint::Category(0), Measure::Stable) > rank(Paint::Category(1), Measure::Stable));
        assert!(rank(Paint::Level(0), Measure::Amplitude) > rank(Paint::Missing, Measure::Amplitude));
        assert!(rank(Paint::Missing, Measure::Amplitude) > rank(Paint::Empty, Measure::Amplitude));
        // Each category its own glyph.
        for m in [Measure::Regime, Measure::Stability, Measure::Period] {
            let g: std::collections::HashSet<char> = categories(m).iter().map(|(_, _, g)| *g).collect();
            assert_eq!(g.len(), categories(m).len(), "{}", m.name());
        }
    }
}
