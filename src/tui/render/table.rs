//! A table whose numbers are never cut: each number column is as wide as its numbers need at
//! full precision where there is room, narrower with fewer digits where there is not, and
//! dropped (least important first) where even one digit does not fit. A row that failed
//! shows its error across the whole row, wrapped.

use super::super::theme::Theme;
use super::number::{fit, fit_digits, significant};
use super::text::{ellipsize, width, wrap};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;

/// A cell: a number fitted to its column, or words.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Number(f64),
    /// A number worth only this many significant digits (a timing).
    Digits(f64, usize),
    Text(String),
}

impl Cell {
    /// The number in `width` cells, if it is one and fits.
    fn fit(&self, width: usize) -> Option<String> {
        match *self {
            Cell::Number(x) => fit(x, width),
            Cell::Digits(x, digits) => fit_digits(x, width, digits),
            Cell::Text(_) => None,
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Header words, longest first: the longest that fits is shown.
    pub header: &'static [&'static str],
    /// Columns go in decreasing order of this when there is no room (0: never).
    pub drop_order: u8,
}

pub struct Row {
    /// The first cell's words, longest first.
    pub label: Vec<String>,
    pub label_style: Style,
    /// The other cells, or the error that stands for them.
    pub cells: Result<Vec<Cell>, String>,
}

/// Widest a number column grows.
const NUMBER_WIDTH: usize = 9;

/// The (least, most) width of column `i` (0 is the label column).
fn widths(columns: &[Column], rows: &[Row], i: usize, digits: usize) -> Option<(usize, usize)> {
    let header = columns[i].header;
    let (mut least, mut most) =
        (header.iter().map(|h| width(h)).min().unwrap_or(0), header.iter().map(|h| width(h)).max().unwrap_or(0));
    if i == 0 {
        for r in rows {
            least = least.max(r.label.iter().map(|l| width(l)).min().unwrap_or(0));
            most = most.max(r.label.iter().map(|l| width(l)).max().unwrap_or(0));
        }
        return Some((least, most));
    }
    let cells = rows.iter().filter_map(|r| r.cells.as_ref().ok()?.get(i - 1));
    let mut need = least;
    for cell in cells {
        match cell {
            Cell::Text(t) => {
                need = need.max(width(t));
                most = most.max(width(t));
            }
            number => {
                // The narrowest width that keeps `digits` digits (or one, where more never
                // fit), and the width of all of them.
                let enough = |w: usize| number.fit(w).is_some_and(|t| significant(&t) >= digits);
                let narrowest = (1..=NUMBER_WIDTH)
                    .find(|&w| enough(w))
                    .or_else(|| (1..=NUMBER_WIDTH).find(|&w| number.fit(w).is_some()))?;
                need = need.max(narrowest);
                most = most.max(number.fit(NUMBER_WIDTH).map_or(narrowest, |t| width(&t)));
            }
        }
    }
    Some((need, most.max(need)))
}

/// The columns shown and their widths in `room` cells (one blank between columns): numbers
/// keep two digits where columns can go instead, but the three most important columns keep
/// one digit rather than go.
pub fn layout(columns: &[Column], rows: &[Row], room: usize) -> Vec<(usize, usize)> {
    let two = layout_keeping(columns, rows, room, 2);
    let one = layout_keeping(columns, rows, room, 1);
    let important = |l: &[(usize, usize)]| l.iter().filter(|(i, _)| columns[*i].drop_order <= 2).count();
    if important(&one) > important(&two) {
        one
    } else {
        two
    }
}

fn layout_keeping(columns: &[Column], rows: &[Row], room: usize, digits: usize) -> Vec<(usize, usize)> {
    let mut shown: Vec<(usize, (usize, usize))> =
        (0..columns.len()).filter_map(|i| widths(columns, rows, i, digits).map(|w| (i, w))).collect();
    let total = |s: &[(usize, (usize, usize))]| s.iter().map(|(_, (least, _))| least + 1).sum::<usize>();
    while total(&shown) > room + 1 {
        let Some(victim) = shown
            .iter()
            .enumerate()
            .filter(|(_, (i, _))| columns[*i].drop_order > 0)
            .max_by_key(|(_, (i, _))| columns[*i].drop_order)
        else {
            break;
        };
        shown.remove(victim.0);
    }
    // Room left goes to digits of the most important columns first, then to the label's
    // longer words.
    let mut spare = (room + 1).saturating_sub(total(&shown));
    let mut order: Vec<usize> = (0..shown.len()).collect();
    order.sort_by_key(|&k| (shown[k].0 == 0, columns[shown[k].0].drop_order));
    let mut out: Vec<(usize, usize)> = shown.iter().map(|(i, (least, _))| (*i, *least)).collect();
    for k in order {
        let (_, (least, most)) = shown[k];
        let grow = (most - least).min(spare);
        out[k].1 += grow;
        spare -= grow;
    }
    out
}

/// Draws the table in `area`.
pub fn draw(buf: &mut Buffer, area: Rect, theme: &Theme, columns: &[Column], rows: &[Row]) {
    let layout = layout(columns, rows, area.width as usize);
    let mut x = area.x;
    let starts: Vec<u16> = layout
        .iter()
        .map(|(_, w)| {
            let here = x;
            x += *w as u16 + 1;
            here
        })
        .collect();
    if area.height == 0 {
        return;
    }
    for ((i, w), &start) in layout.iter().zip(&starts) {
        let header = columns[*i].header.iter().find(|h| width(h) <= *w).unwrap_or(&"");
        buf.set_string(start, area.y, header, theme.title());
    }
    let mut y = area.y + 1;
    // One form of the labels for every row (all full names, or all short ones): the first
    // whose every label fits.
    let label_width = layout.first().map_or(0, |(_, w)| *w);
    let forms = rows.iter().map(|r| r.label.len()).max().unwrap_or(1);
    fn form_of(r: &Row, k: usize) -> &str {
        r.label.get(k.min(r.label.len().saturating_sub(1))).map_or("", |l| l.as_str())
    }
    let form = (0..forms).find(|&k| rows.iter().all(|r| width(form_of(r, k)) <= label_width)).unwrap_or(forms - 1);
    for (k, row) in rows.iter().enumerate() {
        if y >= area.bottom() {
            break;
        }
        let label = Some(form_of(row, form)).filter(|l| width(l) <= label_width).map(str::to_string);
        let label = label.unwrap_or_else(|| ellipsize(form_of(row, form), label_width));
        buf.set_string(area.x, y, &label, row.label_style);
        match &row.cells {
            Ok(cells) => {
                for ((i, w), &start) in layout.iter().zip(&starts).skip(1) {
                    let text = match &cells[i - 1] {
                        Cell::Text(t) => ellipsize(t, *w),
                        number => number.fit(*w).unwrap_or_default(),
                    };
                    buf.set_string(start, y, text, theme.fg(theme.foreground));
                }
                y += 1;
            }
            Err(error) => {
                let start = starts.get(1).copied().unwrap_or(area.x + label_width as u16 + 1);
                let room = area.right().saturating_sub(start) as usize;
                // The rows after it keep a line each.
                let later = (rows.len() - k - 1) as u16;
                let lines = wrap(error, room, area.bottom().saturating_sub(y + later).max(1) as usize);
                for line in lines {
                    buf.set_string(start, y, line, theme.fg(theme.error));
                    y += 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const COLUMNS: [Column; 3] = [
        Column { header: &["method"], drop_order: 0 },
        Column { header: &["Δexact"], drop_order: 1 },
        Column { header: &["h3"], drop_order: 2 },
    ];

    fn rows() -> Vec<Row> {
        vec![
            Row {
                label: vec!["integration".into(), "Integr.".into()],
                label_style: Style::default(),
                cells: Ok(vec![Cell::Number(-2.2e-13), Cell::Number(1.9e-13)]),
            },
            Row { label: vec!["ritz".into()], label_style: Style::default(), cells: Err("solver failed".into()) },
        ]
    }

    #[test]
    fn columns_go_before_digits_do() {
        assert_eq!(layout(&COLUMNS, &rows(), 40), vec![(0, 11), (1, 8), (2, 7)]);
        // Digits before the label's long words.
        assert_eq!(layout(&COLUMNS, &rows(), 22), vec![(0, 7), (1, 8), (2, 5)]);
        // -2.2e-13 needs 6 cells for one digit; the label shortens first.
        assert_eq!(layout(&COLUMNS, &rows(), 14), vec![(0, 7), (1, 6)]);
        assert_eq!(layout(&COLUMNS, &rows(), 8), vec![(0, 8)]);
    }
}
