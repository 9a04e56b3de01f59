//! The parameter map: one measure of the steady state over w and a second parameter, a cell
//! of the screen (or half of one) per point of the grid nearest it, drawn as the rows come;
//! under it the key and what the cursor's cell holds.

use super::super::app::{App, MapView};
use super::super::jobs::Lane;
use super::super::sliders::display_symbol;
use super::super::theme::Theme;
use super::heat::{self, Paint};
use super::number::fit;
use super::plot::{Axis, Plot, PlotFrame};
use super::text::ellipsize;
use super::{placeholder, Screen};
use backlash::map::{MapCell, MapRow, Measure};
use backlash::model::parameter;
use backlash::solution::Stability;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::Frame;

const TITLE: &str = "Parameter map";

/// The symbol the view shows for a parameter key, else the key.
pub fn symbol(key: &'static str) -> &'static str {
    display_symbol(parameter(key).map_or(key, |p| p.symbol))
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(view) = app.map_view() else {
        return placeholder(frame, app, area, TITLE, "no map: m opens one");
    };
    let theme = app.theme();
    let rows = app.map_rows().unwrap_or(&[]);
    let (x, y) = (&view.spec.x, &view.spec.y);
    let total = x.points * y.points;
    let done: usize = rows.iter().map(|r| r.cells.len()).sum();
    let progress = match app.progress(Lane::Map) {
        Some((d, t)) if t > 0 => format!("{d}/{t} cells"),
        _ if done < total && view.stopped.is_some() => format!("stopped at {done}/{total} cells"),
        _ if done < total => format!("{done}/{total} cells"),
        _ => format!("{} x {}", x.points, y.points),
    };
    let method = backlash::METHODS[app.method()].title;
    let head = format!("{TITLE} · {} over ω and {}", view.measure.name(), symbol(y.key));
    let [plot_area, key_area, cursor_area] =
        Layout::vertical([Constraint::Min(6), Constraint::Length(1), Constraint::Length(1)]).areas(area);
    let plot = Plot::new("map", vec![head, progress, method.to_string()])
        .short(format!("Map · {}", view.measure.name()))
        .x(Axis::fixed([x.from, x.to]).title(symbol(x.key)))
        .y(Axis::fixed([y.from, y.to]))
        .legend(vec![]);
    let Some(drawn) = plot.render(frame.buffer_mut(), plot_area, theme) else {
        return placeholder(frame, app, area, TITLE, "the window is too small for the map");
    };
    let range = measure_range(view.measure, rows);
    let grid = Grid { view, rows, range };
    let style = heat::style(theme);
    let buf = frame.buffer_mut();
    grid.fill(buf, &drawn, theme, style);
    grid.mark(buf, &drawn, app, theme);
    screen.plots.push(drawn);
    let key = key_line(view.measure, range, theme, style, key_area.width as usize);
    frame.buffer_mut().set_line(key_area.x, key_area.y, &key, key_area.width);
    let info = ellipsize(&cursor_text(app, view), cursor_area.width as usize);
    frame.buffer_mut().set_string(cursor_area.x, cursor_area.y, info, theme.fg(theme.foreground));
}

/// The smallest and largest finite value of a continuous measure over the cells computed.
fn measure_range(measure: Measure, rows: &[MapRow]) -> (f64, f64) {
    let values =
        rows.iter().flat_map(|r| &r.cells).filter_map(|c| c.steady.as_ref().ok()).filter_map(|p| measure.value(p));
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// The map's cells as the view reads them.
struct Grid<'a> {
    view: &'a MapView,
    rows: &'a [MapRow],
    range: (f64, f64),
}

impl Grid<'_> {
    fn cell(&self, column: usize, row: usize) -> Option<&MapCell> {
        self.rows.iter().find(|r| r.index == row)?.cells.get(column)
    }

    fn paint_at(&self, column: usize, row: usize) -> Paint {
        heat::paint(self.view.measure, self.cell(column, row), self.range)
    }

    /// Paints every cell of the data from the grid point nearest its centre: two points a
    /// cell (its halves) with half blocks, one with glyphs.
    fn fill(&self, buf: &mut Buffer, frame: &PlotFrame, theme: &Theme, style: heat::Style) {
        let (x, y) = (&self.view.spec.x, &self.view.spec.y);
        let measure = self.view.measure;
        for col in 0..frame.data.width {
            let ix = x.nearest(frame.x_at(col));
            for row in 0..frame.data.height {
                let top = 4.0 * row as f64;
                let cell = &mut buf[(frame.data.x + col, frame.data.y + row)];
                match style {
                    heat::Style::HalfBlocks => {
                        let upper = self.paint_at(ix, y.nearest(frame.y_at_dot(top + 0.5)));
                        let lower = self.paint_at(ix, y.nearest(frame.y_at_dot(top + 2.5)));
                        let (fg, bg) = (heat::color(upper, measure, theme), heat::color(lower, measure, theme));
                        cell.set_char('▀').set_style(Style::default().fg(fg).bg(bg));
                    }
                    heat::Style::Glyphs => {
                        let paint = self.paint_at(ix, y.nearest(frame.y_at_dot(top + 1.5)));
                        let fg = heat::color(paint, measure, theme);
                        cell.set_char(heat::glyph(paint, measure)).set_style(theme.fg(fg));
                    }
                }
            }
        }
    }

    /// The screen cell of a grid point.
    fn screen_cell(&self, frame: &PlotFrame, column: usize, row: usize) -> Option<(u16, u16)> {
        let (x, y) = (self.view.spec.x.values()[column], self.view.spec.y.values()[row]);
        self.screen_cell_of(frame, x, y)
    }

    fn screen_cell_of(&self, frame: &PlotFrame, x: f64, y: f64) -> Option<(u16, u16)> {
        let along = |v: f64, [lo, hi]: [f64; 2], cells: u16, per: f64, flipped: bool| {
            let t = if hi != lo { (v - lo) / (hi - lo) } else { 0.0 };
            let t = if flipped { 1.0 - t } else { t };
            let dot = (t * (cells as f64 * per - 1.0)).round();
            (dot >= 0.0 && dot < cells as f64 * per).then(|| (dot / per).floor() as u16)
        };
        let col = along(x, frame.x, frame.data.width, 2.0, false)?;
        let row = along(y, frame.y, frame.data.height, 4.0, true)?;
        Some((frame.data.x + col, frame.data.y + row))
    }

    /// The cursor (◆) and the main view's parameters (+) where they are not the cursor's.
    fn mark(&self, buf: &mut Buffer, frame: &PlotFrame, app: &App, theme: &Theme) {
        let model = app.model();
        let here = (model.get(self.view.spec.x.key).ok(), model.get(self.view.spec.y.key).ok());
        let cursor = self.screen_cell(frame, self.view.cursor.0, self.view.cursor.1);
        let mono = |s: Style| if theme.monochrome { s.add_modifier(Modifier::REVERSED) } else { s };
        if let (Some(x), Some(y)) = here {
            if let Some(at) = self.screen_cell_of(frame, x, y).filter(|at| Some(*at) != cursor) {
                buf[at].set_char('+').set_style(mono(theme.fg(theme.foreground).bg(theme.background)));
            }
        }
        if let Some(at) = cursor {
            let style = Style::default().fg(theme.cursor).bg(theme.background).add_modifier(Modifier::BOLD);
            buf[at].set_char('◆').set_style(mono(style));
        }
    }
}

/// The key: each category's glyph and name, or the scale's ends around its levels; whole
/// items while they fit, never one cut.
fn key_line(measure: Measure, (lo, hi): (f64, f64), theme: &Theme, style: heat::Style, room: usize) -> Line<'static> {
    let muted = theme.fg(theme.muted);
    let swatch = |paint: Paint| -> Span<'static> {
        let color = heat::color(paint, measure, theme);
        match style {
            heat::Style::HalfBlocks => Span::styled("█", Style::default().fg(color).bg(theme.background)),
            heat::Style::Glyphs => Span::styled(heat::glyph(paint, measure).to_string(), theme.fg(color)),
        }
    };
    let word = |text: String| Span::styled(text, muted);
    let mut items: Vec<Vec<Span>> = Vec::new();
    let categories = heat::categories(measure);
    if !categories.is_empty() {
        for (i, (name, _)) in categories.iter().enumerate() {
            items.push(vec![swatch(Paint::Category(i)), word(format!(" {name}"))]);
        }
    } else if lo > hi || !lo.is_finite() || (lo == 0.0 && hi == 0.0) {
        items.push(vec![word(format!("{}: no values yet", measure.name()))]);
    } else {
        let (a, b) = (fit(lo, 9).unwrap_or_default(), fit(hi, 9).unwrap_or_default());
        let mut scale = vec![word(format!("{} {a} ", measure.name()))];
        scale.extend((0..heat::LEVELS).map(|l| swatch(Paint::Level(l))));
        scale.push(word(format!(" {b}")));
        items.push(scale);
    }
    for (paint, name) in [(Paint::Failed, "no steady state"), (Paint::Missing, "not measured")] {
        items.push(vec![swatch(paint), word(format!(" {name}"))]);
    }
    items.push(vec![word("◆ cursor".into())]);
    items.push(vec![word("+ now".into())]);
    let mut spans = vec![word(" ".into())];
    let mut used = 1;
    for item in items {
        let w: usize = item.iter().map(|s| super::text::width(&s.content)).sum();
        if used + w > room {
            break;
        }
        used += w + 2;
        spans.extend(item);
        spans.push(word("  ".into()));
    }
    Line::from(spans)
}

/// What the cursor's cell holds.
fn cursor_text(app: &App, view: &MapView) -> String {
    let Some((x, y)) = app.cursor_values() else { return String::new() };
    let number = |v: f64| fit(v, 9).unwrap_or_else(|| "?".into());
    let at = format!(" {} = {}, {} = {}: ", symbol(view.spec.x.key), number(x), symbol(view.spec.y.key), number(y));
    let Some(cell) = app.map_cell(view.cursor.0, view.cursor.1) else {
        return format!("{at}not computed yet");
    };
    let point = match &cell.steady {
        Ok(p) => p,
        Err(e) => return format!("{at}no steady state: {e}"),
    };
    let mut parts = vec![point.rattle.regime.as_str().replace('_', "-")];
    parts.push(format!("amplitude {}", number(point.amplitude)));
    parts.push(point.period.map_or("no period".into(), |p| format!("period {p}T")));
    if let Some(s) = point.stability {
        parts.push(
            match s {
                Stability::Stable => "stable",
                Stability::Neutral => "neutral",
                Stability::Unstable => "unstable",
            }
            .into(),
        );
    }
    let shown = [Measure::Regime, Measure::Amplitude, Measure::Period, Measure::Stability, Measure::Stable];
    if !shown.contains(&view.measure) {
        let value = view.measure.value(point).map_or("not measured".into(), number);
        parts.push(format!("{} {value}", view.measure.name()));
    }
    format!("{at}{}", parts.join(", "))
}
