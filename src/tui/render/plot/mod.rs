//! The plot every chart draws with: a panel with a title, a legend (in the title row when it
//! fits, else a strip above the data, never over it), braille data, and axes whose labels sit
//! on the cells their values map to.
//!
//! ```ignore
//! let plot = Plot::new("time", vec![" d(t) ".into(), "from rest".into()])
//!     .x(Axis::fit(0.0, t_end).title("t [s]"))
//!     .y(Axis::fit(d_min, d_max))
//!     .series(Series::new("exact", color, Mark::Line(Stroke::Solid), &points));
//! let frame = plot.render(frame.buffer_mut(), area, theme); // where the data went, for tests
//! ```

mod raster;
pub mod ticks;

pub use super::super::layout::{Mapping, PlotFrame, DOTS_X, DOTS_Y};
use super::super::theme::Theme;
use super::text::{fit_parts, width};
pub use raster::{Raster, Stroke};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};
use std::borrow::Cow;
use ticks::{Room, Tick};

/// How a series is drawn; each looks different without colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    /// A braille line through the points in order.
    Line(Stroke),
    /// One braille dot per point.
    Dots,
    /// A whole-cell glyph per point (markers drawn over lines).
    Glyph(char),
    /// A whole-cell glyph per point only where nothing else is drawn: marks that must never
    /// hide a curve (a series drawn after it takes the cell). Series of it go first.
    Behind(char),
    /// A braille bar from the bottom of the axis up to each point.
    Bars,
    /// A column of `fill` cells from the bottom up to each point, `offset` cells beside the
    /// point's own cell (side-by-side bars).
    Columns { fill: char, offset: i16 },
    /// A vertical rule of glyphs at each point's x, under any data.
    Rule(char),
}

impl Mark {
    /// What the legend shows: the mark as the plot draws it.
    pub fn sample(&self) -> String {
        match *self {
            Mark::Line(stroke) => {
                let mut r = Raster::new(4, 1, [0.0, 1.0], [0.0, 1.0]);
                r.polyline(&[(0.0, 2.0 / 3.0), (1.0, 2.0 / 3.0)], stroke, Color::Reset);
                (0..4).map(|c| r.ink(c, 0).symbol().map_or(' ', |(ch, _)| ch)).collect()
            }
            Mark::Dots => "⠌⠡".into(),
            Mark::Glyph(c) | Mark::Behind(c) | Mark::Rule(c) => c.to_string(),
            Mark::Bars => "⡇".into(),
            Mark::Columns { fill, .. } => format!("{fill}{fill}"),
        }
    }
}

/// One set of points; an empty name keeps it out of the legend.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    pub name: String,
    pub color: Color,
    pub mark: Mark,
    pub points: Cow<'a, [(f64, f64)]>,
    /// Drawn in a layer of its own over what came before: its cells show it alone (a
    /// reference curve other lines must not recolour or merge into).
    pub on_top: bool,
    /// Marks that do not set the scale (rows that are no answer): those beyond it are
    /// counted on the bottom border after this sample (`✗ 12 off scale`).
    pub counted: Option<char>,
    /// A reference drawn across the chart (a wall, a fit), not data: where it runs past the
    /// scale nothing is cut off, and nothing is counted.
    pub guide: bool,
}

impl<'a> Series<'a> {
    pub fn new(name: impl Into<String>, color: Color, mark: Mark, points: impl Into<Cow<'a, [(f64, f64)]>>) -> Self {
        Series { name: name.into(), color, mark, points: points.into(), on_top: false, counted: None, guide: false }
    }

    /// Its points beyond the scale counted on the chart's border after `sample`.
    pub fn counted(mut self, sample: char) -> Self {
        self.counted = Some(sample);
        self
    }

    /// A reference line, not data: what runs past the scale is not counted.
    pub fn guide(mut self) -> Self {
        self.guide = true;
        self
    }

    /// The series in a layer of its own, over the series before it.
    pub fn on_top(mut self) -> Self {
        self.on_top = true;
        self
    }
}

/// The extent of an axis: data to fit on round bounds, or bounds kept as they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    Fit(f64, f64),
    Fixed([f64; 2]),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub range: Range,
    /// Ticks to use (thinned to fit) instead of round ones.
    pub given: Option<Vec<Tick>>,
    pub title: String,
    /// Values are decades (log10), labelled `1e-3`.
    pub decades: bool,
}

impl Axis {
    pub fn fit(lo: f64, hi: f64) -> Axis {
        Axis { range: Range::Fit(lo, hi), given: None, title: String::new(), decades: false }
    }
    pub fn fixed(bounds: [f64; 2]) -> Axis {
        Axis { range: Range::Fixed(bounds), ..Axis::fit(0.0, 1.0) }
    }
    pub fn title(mut self, title: impl Into<String>) -> Axis {
        self.title = title.into();
        self
    }
    pub fn ticks(mut self, ticks: Vec<Tick>) -> Axis {
        self.given = Some(ticks);
        self
    }
    /// Decades from `lo` to `hi` labelled 1eN.
    pub fn decades(lo: i32, hi: i32) -> Axis {
        let ticks = (lo..=hi).map(|k| Tick { value: k as f64, label: format!("1e{k}") }).collect();
        Axis { decades: true, ..Axis::fixed([lo as f64, hi as f64]).ticks(ticks) }
    }

    /// Bounds and the ticks that fit `room`.
    fn resolve(&self, room: Room) -> ([f64; 2], Vec<Tick>) {
        let (bounds, round) = match self.range {
            Range::Fit(lo, hi) => ticks::fit(lo, hi, self.given.is_some(), room),
            Range::Fixed([lo, hi]) => ticks::fit(lo, hi, true, room),
        };
        match &self.given {
            Some(given) => (bounds, ticks::thin(given, bounds, room)),
            None => (bounds, round),
        }
    }
}

/// One legend entry: the mark's sample in the series' colour, and the name.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendItem {
    pub sample: String,
    pub color: Color,
    pub name: String,
}

impl LegendItem {
    pub fn of(series: &Series) -> LegendItem {
        LegendItem { sample: series.mark.sample(), color: series.color, name: series.name.clone() }
    }
    fn width(&self) -> usize {
        width(&self.sample) + 1 + width(&self.name)
    }
    fn spans(&self, theme: &Theme) -> [Span<'static>; 2] {
        [
            Span::styled(self.sample.clone(), theme.fg(self.color)),
            Span::styled(format!(" {}", self.name), theme.fg(theme.foreground)),
        ]
    }
}

/// The legend as lines of at most `room` cells, items never split.
pub fn legend_lines(items: &[LegendItem], room: usize, theme: &Theme) -> Vec<Line<'static>> {
    let mut lines: Vec<Vec<Span>> = vec![Vec::new()];
    let mut used = 0;
    for item in items {
        // An entry wider than a line keeps its sample and loses letters, with a mark.
        let mut item = item.clone();
        if item.width() > room {
            item.name = super::text::ellipsize(&item.name, room.saturating_sub(width(&item.sample) + 1));
        }
        let gap = if used == 0 { 0 } else { 2 };
        if used > 0 && used + gap + item.width() > room {
            lines.push(Vec::new());
            used = 0;
        }
        let line = lines.last_mut().expect("one line at least");
        if used > 0 {
            line.push(Span::styled("  ", theme.base()));
            used += 2;
        }
        line.extend(item.spans(theme));
        used += item.width();
    }
    lines.into_iter().filter(|l| !l.is_empty()).map(Line::from).collect()
}

/// A bordered panel in the theme's colours with a title.
pub fn panel_block<'a>(theme: &Theme, title: String) -> Block<'a> {
    Block::bordered()
        .border_style(theme.fg(theme.border))
        .title(Line::from(Span::styled(title, theme.title())))
        .style(theme.base())
}

pub struct Plot<'a> {
    pub name: &'static str,
    /// Title parts by priority: the first is kept, the others while they fit.
    pub title: Vec<String>,
    /// The first part where it does not fit.
    pub short: Option<String>,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series<'a>>,
    /// Entries shown in the legend besides the series' own (none: the series').
    pub legend: Option<Vec<LegendItem>>,
    /// Notes for the bottom border, after the counts of points beyond the scale.
    pub notes: Vec<String>,
}

impl<'a> Plot<'a> {
    pub fn new(name: &'static str, title: Vec<String>) -> Plot<'a> {
        Plot {
            name,
            title,
            short: None,
            x: Axis::fit(0.0, 1.0),
            y: Axis::fit(0.0, 1.0),
            series: Vec::new(),
            legend: None,
            notes: Vec::new(),
        }
    }
    pub fn x(mut self, axis: Axis) -> Self {
        self.x = axis;
        self
    }
    pub fn y(mut self, axis: Axis) -> Self {
        self.y = axis;
        self
    }
    pub fn short(mut self, title: impl Into<String>) -> Self {
        self.short = Some(title.into());
        self
    }
    pub fn series(mut self, series: Series<'a>) -> Self {
        self.series.push(series);
        self
    }
    /// A legend of these entries instead of the named series (an empty list: none).
    pub fn legend(mut self, items: Vec<LegendItem>) -> Self {
        self.legend = Some(items);
        self
    }

    fn legend_items(&self) -> Vec<LegendItem> {
        match &self.legend {
            Some(items) => items.clone(),
            None => self.series.iter().filter(|s| !s.name.is_empty()).map(LegendItem::of).collect(),
        }
    }

    /// Draws the panel; None when it is too small for any data.
    pub fn render(&self, buf: &mut Buffer, area: Rect, theme: &Theme) -> Option<PlotFrame> {
        let items = self.legend_items();
        let legend_width = items.iter().map(LegendItem::width).sum::<usize>() + 2 * items.len().saturating_sub(1);
        let room = (area.width as usize).saturating_sub(4);
        // The legend takes the title row when it fits beside the title's first part (or its
        // short form): a row more for the data.
        let mut title = self.title.clone();
        let first = title.first().map_or(0, |t| width(t));
        let short = self.short.as_ref().map_or(first, |t| width(t));
        let beside = |w: usize| !items.is_empty() && w + legend_width + 3 <= room;
        // The short title only where a row of data is dear.
        let on_border = beside(first) || (area.height < 16 && beside(short));
        let title_room = if on_border { room - legend_width - 3 } else { room };
        if let (Some(head), Some(s)) = (title.first_mut(), &self.short) {
            if width(head) > title_room {
                *head = s.clone();
            }
        }
        let mut block = panel_block(theme, format!(" {} ", fit_parts(&title, title_room)));
        if on_border {
            let mut spans = vec![Span::styled(" ", theme.base())];
            spans.extend(legend_lines(&items, legend_width, theme).into_iter().flat_map(|l| l.spans));
            spans.push(Span::styled(" ", theme.base()));
            block = block.title_top(Line::from(spans).right_aligned());
        }
        let inner = block.inner(area);
        block.render(area, buf);
        buf.set_style(inner, theme.base());
        let mut rest = inner;
        if !on_border && !items.is_empty() {
            let lines = legend_lines(&items, inner.width as usize, theme);
            let rows = (lines.len() as u16).min(inner.height.saturating_sub(4));
            for (i, line) in lines.into_iter().take(rows as usize).enumerate() {
                buf.set_line(inner.x, inner.y + i as u16, &line, inner.width);
            }
            rest = Rect { y: inner.y + rows, height: inner.height - rows, ..inner };
        }
        let drawn = self.draw_axes_and_data(buf, rest, theme)?;
        // What lies beyond the scale, on the bottom border: marks that do not set it, each
        // counted after its sample; then the data a set or held scale cuts off.
        let (x, y) = (drawn.x, drawn.y);
        let within = |p: &&(f64, f64)| p.0 >= x[0] && p.0 <= x[1] && p.1.is_finite();
        let mut notes: Vec<String> = self
            .series
            .iter()
            .filter_map(|s| {
                let sample = s.counted?;
                let n = s.points.iter().filter(within).filter(|p| p.1 < y[0] || p.1 > y[1]).count();
                (n > 0).then(|| format!("{sample} {n} off scale"))
            })
            .collect();
        let cut: usize = self
            .series
            .iter()
            .filter(|s| s.counted.is_none() && !s.guide && !matches!(s.mark, Mark::Rule(_)))
            .map(|s| {
                // Bars and columns rise from the bottom: only their tops can be cut.
                let rises = matches!(s.mark, Mark::Bars | Mark::Columns { .. });
                s.points.iter().filter(within).filter(|p| p.1 > y[1] || (!rises && p.1 < y[0])).count()
            })
            .sum();
        if cut > 0 {
            notes.push(format!("{cut} points off scale"));
        }
        notes.extend(self.notes.iter().cloned());
        // The notes that fit, first ones first.
        while !notes.is_empty() && width(&format!(" {} ", notes.join(" · "))) as u16 + 2 > area.width {
            notes.pop();
        }
        if !notes.is_empty() {
            let note = format!(" {} ", notes.join(" · "));
            let w = width(&note) as u16;
            let style = theme.fg(theme.unstable);
            buf.set_string(area.right() - 1 - w, area.bottom() - 1, &note, style);
        }
        Some(drawn)
    }

    fn draw_axes_and_data(&self, buf: &mut Buffer, area: Rect, theme: &Theme) -> Option<PlotFrame> {
        if area.height < 3 || area.width < 8 {
            return None;
        }
        let rows = area.height - 2;
        let (yb, yticks) = self.y.resolve(Room { cells: rows, horizontal: false, overhang: (0, 0) });
        let label_width = yticks.iter().map(|t| width(&t.label)).max().unwrap_or(0).max(1) as u16;
        let cols = area.width.checked_sub(label_width + 1).filter(|c| *c >= 4)?;
        let room = Room { cells: cols, horizontal: true, overhang: (label_width + 1, 0) };
        let (xb, xticks) = self.x.resolve(room);
        let data = Rect { x: area.x + label_width + 1, y: area.y, width: cols, height: rows };
        let mut raster = Raster::new(cols, rows, xb, yb);
        // Marks behind everything first, so that whatever comes after takes their cells.
        let behind = |s: &&Series| matches!(s.mark, Mark::Behind(_));
        for s in self.series.iter().filter(behind).chain(self.series.iter().filter(|s| !behind(s))) {
            if s.on_top {
                let mut layer = Raster::new(cols, rows, xb, yb);
                draw_series(&mut layer, s);
                raster.overlay(&layer);
            } else {
                draw_series(&mut raster, s);
            }
        }
        for row in 0..rows {
            for col in 0..cols {
                if let Some((c, color)) = raster.ink(col, row).symbol() {
                    let cell = &mut buf[(data.x + col, data.y + row)];
                    cell.set_char(c).set_style(Style::default().fg(color).bg(theme.background));
                }
            }
        }
        let axis = theme.fg(theme.border);
        let labels = theme.fg(theme.muted);
        let (axis_x, axis_y) = (data.x - 1, data.y + rows);
        for row in 0..rows {
            buf[(axis_x, data.y + row)].set_char('│').set_style(axis);
        }
        buf[(axis_x, axis_y)].set_char('└').set_style(axis);
        for col in 0..cols {
            buf[(data.x + col, axis_y)].set_char('─').set_style(axis);
        }
        for t in &yticks {
            let row = data.y + room_cell(rows, false, yb, t.value) as u16;
            buf[(axis_x, row)].set_char('┤').set_style(axis);
            let w = width(&t.label) as u16;
            buf.set_string(area.x + label_width - w, row, &t.label, labels);
        }
        let mut last_end = area.x;
        let mut first_start = None;
        for t in &xticks {
            let col = room_cell(cols, true, xb, t.value);
            buf[(data.x + col as u16, axis_y)].set_char('┬').set_style(axis);
            let start = (data.x as i64 + col - (width(&t.label) as i64 - 1) / 2) as u16;
            buf.set_string(start, axis_y + 1, &t.label, labels);
            first_start.get_or_insert(start);
            last_end = start + width(&t.label) as u16;
        }
        // The y quantity at the bottom left, under its labels, where the x labels leave room.
        let y_title = format!("↑{}", self.y.title);
        let y_width = width(&y_title) as u16;
        if !self.y.title.is_empty() && area.x + y_width < first_start.unwrap_or(area.right()) {
            buf.set_string(area.x, axis_y + 1, &y_title, labels);
        }
        // A rule (the cursor) also marks its column on the x axis, where no curve hides it.
        for s in self.series.iter().filter(|s| matches!(s.mark, Mark::Rule(_))) {
            for &(x, _) in s.points.iter().filter(|p| p.0 >= xb[0] && p.0 <= xb[1]) {
                let col = raster.x.cell(x, DOTS_X).clamp(0, cols as i64 - 1) as u16;
                buf[(data.x + col, axis_y)].set_char('▲').set_style(theme.fg(s.color));
            }
        }
        let title = width(&self.x.title) as u16;
        if title > 0 && last_end + 2 + title <= area.right() {
            buf.set_string(area.right() - title, axis_y + 1, &self.x.title, labels);
        }
        Some(PlotFrame {
            name: self.name,
            data,
            area,
            x: xb,
            y: yb,
            x_decades: self.x.decades,
            y_decades: self.y.decades,
        })
    }
}

/// The cell a value's label is centred on: the raster's own mapping.
fn room_cell(cells: u16, horizontal: bool, bounds: [f64; 2], value: f64) -> i64 {
    Room { cells, horizontal, overhang: (0, 0) }.cell(bounds, value).clamp(0, cells as i64 - 1)
}

fn draw_series(r: &mut Raster, s: &Series) {
    let color = s.color;
    match s.mark {
        Mark::Line(stroke) => r.polyline(&s.points, stroke, color),
        Mark::Dots => {
            for p in s.points.iter() {
                if let Some((x, y)) = r.dot_of(*p) {
                    r.dot(x.round() as i64, y.round() as i64, color);
                }
            }
        }
        Mark::Glyph(c) | Mark::Behind(c) => {
            let behind = matches!(s.mark, Mark::Behind(_));
            for &(x, y) in s.points.iter().filter(|(x, y)| x.is_finite() && y.is_finite()) {
                if (r.x.lo..=r.x.hi).contains(&x) && (r.y.lo..=r.y.hi).contains(&y) {
                    r.glyph(r.x.cell(x, DOTS_X), r.y.cell(y, DOTS_Y), c, color, behind);
                }
            }
        }
        Mark::Bars => {
            let bottom = r.y.lo;
            for &(x, y) in s.points.iter().filter(|p| p.1 > bottom) {
                r.polyline(&[(x, bottom), (x, y)], Stroke::Solid, color);
            }
        }
        Mark::Columns { fill, offset } => {
            let (bottom, top) = (r.y.lo, r.y.hi);
            for &(x, y) in s.points.iter().filter(|p| p.1 > bottom && p.0.is_finite()) {
                let col = r.x.cell(x, DOTS_X) + offset as i64;
                let top = r.y.cell(y.min(top), DOTS_Y).max(0);
                for row in top..r.rows as i64 {
                    r.glyph(col, row, fill, color, false);
                }
            }
        }
        Mark::Rule(c) => {
            let span = r.x.lo..=r.x.hi;
            for &(x, _) in s.points.iter().filter(|p| span.contains(&p.0)) {
                let col = r.x.cell(x, DOTS_X);
                for row in 0..r.rows as i64 {
                    r.glyph(col, row, c, color, true);
                }
            }
        }
    }
}

#[cfg(test)]
pub mod probe;
#[cfg(test)]
mod tests;
