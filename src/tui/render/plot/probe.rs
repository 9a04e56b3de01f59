//! Reading a drawn plot back from the buffer, for tests: its tick labels as numbers with the
//! cells they are centred on.

use super::PlotFrame;
use ratatui::buffer::Buffer;

/// A label's value (decades as their exponent, `kω` as k) or None for words (axis titles).
fn value_of(token: &str, decades: bool) -> Option<f64> {
    let v: f64 = token.trim_end_matches('ω').parse().ok()?;
    Some(if decades { v.log10() } else { v })
}

/// The symbols of row `y` from `x0` to `x1` (exclusive), a char per cell.
fn row(buffer: &Buffer, y: u16, x0: u16, x1: u16) -> Vec<char> {
    (x0..x1).map(|x| buffer[(x, y)].symbol().chars().next().unwrap_or(' ')).collect()
}

/// The x labels: (column of the label's centre, value), read from the row under the axis.
pub fn x_labels(buffer: &Buffer, frame: &PlotFrame) -> Vec<(i64, f64)> {
    let y = frame.data.y + frame.data.height + 1;
    let x0 = frame.area.x;
    let cells = row(buffer, y, x0, frame.data.right());
    let mut out = Vec::new();
    let mut i = 0;
    while i < cells.len() {
        if cells[i] == ' ' {
            i += 1;
            continue;
        }
        let start = i;
        while i < cells.len() && cells[i] != ' ' {
            i += 1;
        }
        let token: String = cells[start..i].iter().collect();
        if let Some(v) = value_of(&token, frame.x_decades) {
            out.push((x0 as i64 + start as i64 + (i - start - 1) as i64 / 2, v));
        }
    }
    out
}

/// The y labels: (row, value), read from the cells left of the axis.
pub fn y_labels(buffer: &Buffer, frame: &PlotFrame) -> Vec<(i64, f64)> {
    let x0 = frame.area.x;
    (frame.data.y..frame.data.bottom())
        .filter_map(|y| {
            let text: String = row(buffer, y, x0, frame.data.x - 1).into_iter().collect();
            let token = text.split_whitespace().last()?.to_string();
            value_of(&token, frame.y_decades).map(|v| (y as i64, v))
        })
        .collect()
}

/// The cell a value is drawn in, by the plot's mapping (ratatui's canvas mapping).
pub fn column_of(frame: &PlotFrame, v: f64) -> i64 {
    let dots = frame.data.width as f64 * 2.0;
    frame.data.x as i64 + (((v - frame.x[0]) / (frame.x[1] - frame.x[0]) * (dots - 1.0)).round() as i64).div_euclid(2)
}

pub fn row_of(frame: &PlotFrame, v: f64) -> i64 {
    let dots = frame.data.height as f64 * 4.0;
    frame.data.y as i64 + (((frame.y[1] - v) / (frame.y[1] - frame.y[0]) * (dots - 1.0)).round() as i64).div_euclid(4)
}
