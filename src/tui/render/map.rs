//! The parameter map: one measure of the steady state over w and a second parameter, a cell
//! of the screen (or half of one) per point of the grid nearest it, drawn as the rows come;
//! under it the key and what the cursor's cell holds.

use super::super::app::App;
use super::super::jobs::Lane;
use super::super::sliders::display_symbol;
use super::super::theme::Theme;
use super::heat::{self, Paint};
use super::number::fit;
use super::plot::{Axis, Mapping, Mark as PlotMark, Plot, PlotFrame, Raster, Stroke};
use super::text::ellipsize;
use super::{placeholder, Screen};
use backlash::continuation::EventKind;
use backlash::map::{Column, MapCell, MapPoint, MapRow, Measure, Reading};
use backlash::model::parameter;
use backlash::solution::Stability;
use backlash::solution::Verdict;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::Frame;

const TITLE: &str = "Parameter map";

/// The symbol the view shows for a parameter key, else the key.
pub fn symbol(key: &str) -> &str {
    display_symbol(parameter(key).map_or(key, |p| p.symbol))
}

/// A map cell's point as the view reads it: a gear pair's sweep point or a train's steady
/// state.
pub trait ShownPoint: MapPoint {
    /// The motion grows without bound there (regime `unbounded`).
    fn unbounded(&self) -> bool;
    /// The exact check found no orbit near this answer (marked `✗`).
    fn no_orbit_near(&self) -> bool;
}

impl ShownPoint for backlash::response::SweepPoint {
    fn unbounded(&self) -> bool {
        self.is_unbounded()
    }
    fn no_orbit_near(&self) -> bool {
        self.verdict() == Some(Verdict::None)
    }
}

impl ShownPoint for backlash::train::steady::TrainSteady {
    fn unbounded(&self) -> bool {
        self.clearances.iter().any(|c| c.rattle.regime == backlash::rattle::Regime::Unbounded)
    }
    fn no_orbit_near(&self) -> bool {
        self.verdict == Verdict::None
    }
}

/// One event's threshold curves over a map: (folds, not grazings; each curve's points).
pub type CurveSet = (bool, Vec<Vec<(f64, f64)>>);

/// What a map view draws, whoever holds it (a gear pair's view or a train's).
pub struct Picture<'a, P> {
    pub x: &'a backlash::map::Axis,
    pub y: &'a backlash::map::Axis,
    /// The axes' symbols (`ω`, `Fm`, `b₂`).
    pub symbols: (String, String),
    /// What the cells are coloured by.
    pub column: Column,
    /// (column along x, row along y) of the grid.
    pub cursor: (usize, usize),
    /// The rows so far, in any order.
    pub rows: &'a [MapRow<P>],
    /// The lane's (done, total), while it runs.
    pub progress: Option<(usize, usize)>,
    /// The map was stopped before it was whole.
    pub stopped: bool,
    /// The method's title.
    pub method: &'a str,
    /// The view's current (x, y), marked `+`.
    pub here: (Option<f64>, Option<f64>),
    /// Threshold curves to draw over the cells, a set per event.
    pub curves: Vec<CurveSet>,
    /// The threshold curves' state, for the title (empty: not asked).
    pub curves_note: String,
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(view) = app.map_view() else {
        return placeholder(frame, app, area, TITLE, "no map: m opens one");
    };
    let shown = app.thresholds().and_then(|t| t.as_ref().ok()).filter(|_| app.thresholds_shown());
    let curves = shown.map_or_else(Vec::new, |t| {
        let points = |c: &backlash::continuation::EventCurve| c.points.iter().map(|p| (p.x, p.y)).collect();
        t.boundaries.iter().map(|b| (b.event == EventKind::Fold, b.curves.iter().map(points).collect())).collect()
    });
    let model = app.model();
    let picture = Picture {
        x: &view.spec.x,
        y: &view.spec.y,
        symbols: (symbol(&view.spec.x.key).to_string(), symbol(&view.spec.y.key).to_string()),
        column: Column::pair(view.measure),
        cursor: view.cursor,
        rows: app.map_rows().unwrap_or(&[]),
        progress: app.progress(Lane::Map),
        stopped: view.stopped.is_some(),
        method: backlash::METHODS[app.method()].title,
        here: (model.get(&view.spec.x.key).ok(), model.get(&view.spec.y.key).ok()),
        curves,
        curves_note: threshold_note(app),
    };
    if !draw_picture(frame, app.theme(), screen, area, &picture) {
        placeholder(frame, app, area, TITLE, "the window is too small for the map");
    }
}

/// Draws a map picture; false where the area is too small for it.
pub fn draw_picture<P: ShownPoint>(
    frame: &mut Frame,
    theme: &Theme,
    screen: &mut Screen,
    area: Rect,
    picture: &Picture<P>,
) -> bool {
    let (x, y, rows) = (picture.x, picture.y, picture.rows);
    let measure = picture.column.measure;
    let total = x.points * y.points;
    let done: usize = rows.iter().map(|r| r.cells.len()).sum();
    let progress = match picture.progress {
        Some((d, t)) if t > 0 => format!("{d}/{t} cells"),
        _ if done < total && picture.stopped => format!("stopped at {done}/{total} cells"),
        _ if done < total => format!("{done}/{total} cells"),
        _ => format!("{} x {}", x.points, y.points),
    };
    let head = format!("{TITLE} · {} over {} and {}", picture.column_name(), picture.symbols.0, picture.symbols.1);
    let range = measure_range(picture.column, rows);
    let style = heat::style(theme);
    let non_orbits =
        rows.iter().flat_map(|r| &r.cells).filter(|c| c.steady.as_ref().is_ok_and(|p| p.no_orbit_near())).count();
    // The key wraps to further lines where one does not hold it (no item is lost).
    let has = |fold: bool| picture.curves.iter().any(|(f, curves)| *f == fold && !curves.is_empty());
    let kinds = (has(false), has(true));
    let unbounded = rows.iter().flat_map(|r| &r.cells).any(|c| c.steady.as_ref().is_ok_and(|p| p.unbounded()));
    let key = key_lines(measure, range, unbounded, theme, style, non_orbits, kinds, area.width as usize);
    let key_rows = key.len().clamp(1, 3) as u16;
    let [plot_area, key_area, cursor_area] =
        Layout::vertical([Constraint::Min(6), Constraint::Length(key_rows), Constraint::Length(1)]).areas(area);
    // The progress is worth more than the axes' names, which the axes carry.
    let short = format!("Map · {}", picture.column_name());
    let room = (plot_area.width as usize).saturating_sub(4);
    let head = if super::text::width(&head) + super::text::width(&progress) + 3 > room { short.clone() } else { head };
    let plot = Plot::new("map", vec![head, progress, picture.curves_note.clone(), picture.method.to_string()])
        .short(short)
        .x(Axis::fixed([x.from, x.to]).title(&picture.symbols.0))
        .y(Axis::fixed([y.from, y.to]))
        .legend(vec![]);
    let Some(drawn) = plot.render(frame.buffer_mut(), plot_area, theme) else {
        return false;
    };
    let grid = Grid::new(picture, range);
    let buf = frame.buffer_mut();
    grid.fill(buf, &drawn, theme, style);
    draw_thresholds(buf, &drawn, &picture.curves, theme);
    grid.mark(buf, &drawn, theme);
    screen.plots.push(drawn);
    for (i, line) in key.iter().take(key_area.height as usize).enumerate() {
        frame.buffer_mut().set_line(key_area.x, key_area.y + i as u16, line, key_area.width);
    }
    let info = cursor_line(picture, cursor_area.width as usize);
    frame.buffer_mut().set_string(cursor_area.x, cursor_area.y, info, theme.fg(theme.foreground));
    true
}

impl<P: ShownPoint> Picture<'_, P> {
    /// The name of what is shown: the measure's, with its clearance's (`u2 amplitude`).
    fn column_name(&self) -> String {
        match self.column.clearance {
            Some(j) => format!("u{} {}", j + 1, self.column.measure.name()),
            None => self.column.measure.name().to_string(),
        }
    }

    /// The cell of the map at (column, row), where computed.
    fn cell(&self, column: usize, row: usize) -> Option<&MapCell<P>> {
        self.rows.iter().find(|r| r.index == row)?.cells.get(column)
    }

    /// A measure of the same clearance as the one shown (whole-motion ones have none).
    fn of(&self, measure: Measure) -> Column {
        Column::of(measure, self.column.clearance)
    }
}

/// The smallest and largest finite value of a continuous measure over the cells computed.
fn measure_range<P: ShownPoint>(column: Column, rows: &[MapRow<P>]) -> (f64, f64) {
    let cells = rows.iter().flat_map(|r| &r.cells).filter_map(|c| c.steady.as_ref().ok());
    let values = cells.filter_map(|p| p.reading(column)).map(Reading::value);
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo <= hi {
        (lo, hi)
    } else {
        (0.0, 0.0)
    }
}

/// Parts of the plot's data along one axis (columns, rows or half rows) and the value
/// mapping: the raster's, so a point sits in the part where a dot of its value is drawn.
#[derive(Clone, Copy)]
struct Along {
    mapping: Mapping,
    /// Dots a part.
    per: i64,
    parts: usize,
}

impl Along {
    fn columns(frame: &PlotFrame) -> Along {
        Along { mapping: frame.x_mapping(), per: 2, parts: frame.data.width as usize }
    }

    /// Rows, or half rows for `halves` = 2.
    fn rows(frame: &PlotFrame, halves: u16) -> Along {
        Along { mapping: frame.y_mapping(), per: 4 / halves as i64, parts: (frame.data.height * halves) as usize }
    }

    fn part(&self, v: f64) -> Option<usize> {
        let dot = self.mapping.dot(v);
        if !dot.is_finite() {
            return None;
        }
        let part = self.mapping.cell(v, self.per);
        usize::try_from(part).ok().filter(|p| *p < self.parts)
    }
}

/// The map's cells as the view reads them.
struct Grid<'a, P> {
    picture: &'a Picture<'a, P>,
    /// The rows by their index (None where not computed yet).
    rows: Vec<Option<&'a MapRow<P>>>,
    range: (f64, f64),
}

impl<'a, P: ShownPoint> Grid<'a, P> {
    fn new(picture: &'a Picture<'a, P>, range: (f64, f64)) -> Self {
        let mut by_index = vec![None; picture.y.points];
        for r in picture.rows {
            if let Some(slot) = by_index.get_mut(r.index) {
                *slot = Some(r);
            }
        }
        Grid { picture, rows: by_index, range }
    }

    fn paint_at(&self, column: usize, row: usize) -> Paint {
        let cell = self.rows.get(row).copied().flatten().and_then(|r| r.cells.get(column));
        heat::paint(self.picture.column, cell, self.range)
    }

    /// The grid indices along an axis that each part of the screen holds (a part: a column,
    /// or half a row or a row down the screen), by the plot's own mapping; a part that holds
    /// none takes the point nearest its middle (`nearest` takes a dot).
    fn parts(values: &[f64], at: Along, nearest: impl Fn(f64) -> usize) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); at.parts];
        for (i, v) in values.iter().enumerate() {
            if let Some(part) = at.part(*v) {
                out[part].push(i);
            }
        }
        for (p, held) in out.iter_mut().enumerate() {
            if held.is_empty() {
                held.push(nearest((p as f64 + 0.5) * at.per as f64 - 0.5));
            }
        }
        out
    }

    /// The paint of the points a part of the screen holds: the most severe (the most rattle,
    /// the highest level), so that a narrow region is never lost to a small window.
    fn paint_of(&self, xs: &[usize], ys: &[usize]) -> Paint {
        let measure = self.picture.column.measure;
        // Rows not computed yet are empty whatever their cells.
        let computed = ys.iter().filter(|&&j| self.rows.get(j).is_some_and(Option::is_some));
        let all = computed.flat_map(|&j| xs.iter().map(move |&i| (i, j)));
        all.map(|(i, j)| self.paint_at(i, j)).max_by_key(|p| heat::rank(*p, measure)).unwrap_or(Paint::Empty)
    }

    /// Paints every cell of the data: two parts a cell (its halves) with half blocks, one
    /// with glyphs.
    fn fill(&self, buf: &mut Buffer, frame: &PlotFrame, theme: &Theme, style: heat::Style) {
        let (x, y) = (self.picture.x, self.picture.y);
        let measure = self.picture.column.measure;
        let halves = match style {
            heat::Style::HalfBlocks => 2,
            heat::Style::Glyphs => 1,
        };
        let columns = Self::parts(&x.values(), Along::columns(frame), |dot| x.nearest(frame.x_at_dot(dot)));
        let rows = Self::parts(&y.values(), Along::rows(frame, halves), |dot| y.nearest(frame.y_at_dot(dot)));
        for (col, xs) in columns.iter().enumerate() {
            for row in 0..frame.data.height {
                let cell = &mut buf[(frame.data.x + col as u16, frame.data.y + row)];
                let r = row as usize * halves as usize;
                match style {
                    heat::Style::HalfBlocks => {
                        let upper = self.paint_of(xs, &rows[r]);
                        let lower = self.paint_of(xs, &rows[r + 1]);
                        let (fg, bg) = (heat::color(upper, measure, theme), heat::color(lower, measure, theme));
                        cell.set_char('▀').set_style(Style::default().fg(fg).bg(bg));
                    }
                    heat::Style::Glyphs => {
                        let paint = self.paint_of(xs, &rows[r]);
                        let fg = heat::color(paint, measure, theme);
                        cell.set_char(heat::glyph(paint, measure)).set_style(theme.fg(fg));
                    }
                }
            }
        }
    }

    /// The screen cell of a grid point.
    fn screen_cell(&self, frame: &PlotFrame, column: usize, row: usize) -> Option<(u16, u16)> {
        let (x, y) = (self.picture.x.value(column), self.picture.y.value(row));
        self.screen_cell_of(frame, x, y)
    }

    fn screen_cell_of(&self, frame: &PlotFrame, x: f64, y: f64) -> Option<(u16, u16)> {
        let col = Along::columns(frame).part(x)?;
        let row = Along::rows(frame, 1).part(y)?;
        Some((frame.data.x + col as u16, frame.data.y + row as u16))
    }

    /// The cursor (◆) and the main view's parameters (+) where they are not the cursor's.
    fn mark(&self, buf: &mut Buffer, frame: &PlotFrame, theme: &Theme) {
        let here = self.picture.here;
        let cursor = self.screen_cell(frame, self.picture.cursor.0, self.picture.cursor.1);
        let mono = |s: Style| if theme.monochrome { s.add_modifier(Modifier::REVERSED) } else { s };
        if let (Some(x), Some(y)) = here {
            if let Some(at) = self.screen_cell_of(frame, x, y).filter(|at| Some(*at) != cursor) {
                buf[at].set_char('+').set_style(mono(theme.fg(theme.foreground).bg(theme.background)));
            }
        }
        // Cells no exact orbit is near: their own mark over the paint.
        for (row, r) in self.rows.iter().enumerate() {
            let Some(r) = r else { continue };
            for (column, cell) in r.cells.iter().enumerate() {
                if cell.steady.as_ref().is_ok_and(|p| p.no_orbit_near()) {
                    if let Some(at) = self.screen_cell(frame, column, row).filter(|at| Some(*at) != cursor) {
                        buf[at].set_char('✗').set_style(theme.fg(theme.unstable));
                    }
                }
            }
        }
        if let Some(at) = cursor {
            let style = Style::default().fg(theme.cursor).bg(theme.background).add_modifier(Modifier::BOLD);
            buf[at].set_char('◆').set_style(mono(style));
        }
    }
}

/// How the threshold curves are drawn: grazings solid, folds dashed (apart without colour).
const GRAZING: PlotMark = PlotMark::Line(Stroke::Solid);
const FOLD: PlotMark = PlotMark::Line(Stroke::Dashed);

/// The threshold curves' state, for the title: under way, how many, or why none.
fn threshold_note(app: &App) -> String {
    use crate::tui::jobs::Request;
    if !app.thresholds_shown() {
        return String::new();
    }
    match app.thresholds() {
        Some(Ok(t)) => {
            let n: usize = t.boundaries.iter().map(|b| b.curves.len()).sum();
            format!("{n} threshold curves")
        }
        Some(Err(_)) => "no threshold curves (see E)".into(),
        None if app.busy(Lane::Map) && matches!(app.lane_request(Lane::Map), Some(Request::Thresholds(..))) => {
            match app.progress(Lane::Map) {
                Some((d, t)) if t > 0 => format!("thresholds {d}/{t}"),
                _ => "thresholds…".into(),
            }
        }
        None => "thresholds after the map".into(),
    }
}

/// The grazing and fold curves of the window over the cells, braille in the curve's colour
/// on the cell's own background.
fn draw_thresholds(buf: &mut Buffer, frame: &PlotFrame, sets: &[CurveSet], theme: &Theme) {
    let d = frame.data;
    for (fold, curves) in sets {
        let (mark, color) = if *fold { (FOLD, theme.warning) } else { (GRAZING, theme.foreground) };
        let PlotMark::Line(stroke) = mark else { continue };
        let mut raster = Raster::new(d.width, d.height, frame.x, frame.y);
        for points in curves {
            raster.polyline(points, stroke, color);
        }
        for row in 0..d.height {
            for col in 0..d.width {
                if let Some((c, _)) = raster.ink(col, row).symbol() {
                    let cell = &mut buf[(d.x + col, d.y + row)];
                    cell.set_char(c).set_fg(color);
                }
            }
        }
    }
}

/// The key: each category's glyph and name (short names where the full ones do not fit),
/// or the scale's ends around its levels; then the marks (`✗` with the count of cells no
/// exact orbit is near, `unbounded` where the map holds one), on as many lines as they take,
/// items whole.
#[allow(clippy::too_many_arguments)]
fn key_lines(
    measure: Measure,
    (lo, hi): (f64, f64),
    unbounded: bool,
    theme: &Theme,
    style: heat::Style,
    non_orbits: usize,
    (grazing, folds): (bool, bool),
    room: usize,
) -> Vec<Line<'static>> {
    let muted = theme.fg(theme.muted);
    let swatch = |paint: Paint| -> Span<'static> {
        let color = heat::color(paint, measure, theme);
        match style {
            heat::Style::HalfBlocks => Span::styled("█", Style::default().fg(color).bg(theme.background)),
            heat::Style::Glyphs => Span::styled(heat::glyph(paint, measure).to_string(), theme.fg(color)),
        }
    };
    let word = |text: String| Span::styled(text, muted);
    let width = |item: &[Span]| item.iter().map(|s| super::text::width(&s.content)).sum::<usize>() + 2;
    let categories = heat::categories(measure);
    let named = |short: bool| -> Vec<Vec<Span<'static>>> {
        let items = categories.iter().enumerate();
        items
            .map(|(i, (name, brief, _))| {
                vec![swatch(Paint::Category(i)), word(format!(" {}", if short { brief } else { name }))]
            })
            .collect()
    };
    let mark = |paint: Paint, name: &str| vec![swatch(paint), word(format!(" {name}"))];
    let mut marks = vec![mark(Paint::Failed, "no steady state"), mark(Paint::Missing, "not measured")];
    if unbounded {
        // Where the map holds one: before the other marks, so it stays in sight.
        marks.insert(1, mark(Paint::Unbounded, "unbounded"));
    }
    let mut items: Vec<Vec<Span>> = if !categories.is_empty() {
        // Full names where they fit with the mark of a cell without a steady state.
        let full = named(false);
        if full.iter().chain(&marks[..1]).map(|i| width(i)).sum::<usize>() < room {
            full
        } else {
            marks[0] = mark(Paint::Failed, "failed");
            named(true)
        }
    } else if lo > hi || !lo.is_finite() || (lo == 0.0 && hi == 0.0) {
        vec![vec![word(format!("{}: no values yet", measure.name()))]]
    } else {
        let (a, b) = (fit(lo, 9).unwrap_or_default(), fit(hi, 9).unwrap_or_default());
        // The measure's name where it fits (the title names it too).
        let name = format!("{} ", measure.name());
        let named =
            super::text::width(&name) + super::text::width(&a) + super::text::width(&b) + heat::LEVELS + 4 <= room;
        let mut scale = vec![word(format!("{}{a} ", if named { name.as_str() } else { "" }))];
        scale.extend((0..heat::LEVELS).map(|l| swatch(Paint::Level(l))));
        scale.push(word(format!(" {b}")));
        vec![scale]
    };
    items.extend(marks);
    if non_orbits > 0 {
        items.push(vec![
            Span::styled("✗", theme.fg(theme.unstable)),
            word(format!(" no exact orbit near ({non_orbits})")),
        ]);
    }
    if grazing {
        items.push(vec![Span::styled(GRAZING.sample(), theme.fg(theme.foreground)), word(" grazing".into())]);
    }
    if folds {
        items.push(vec![Span::styled(FOLD.sample(), theme.fg(theme.warning)), word(" fold".into())]);
    }
    items.push(vec![word("◆ cursor".into())]);
    items.push(vec![word("+ now".into())]);
    let mut lines = vec![vec![word(" ".into())]];
    let mut used = 1;
    for item in items {
        let w = width(&item);
        if used + w > room + 2 && used > 1 {
            lines.push(vec![word(" ".into())]);
            used = 1;
        }
        used += w;
        let line = lines.last_mut().expect("a line");
        line.extend(item);
        line.push(word("  ".into()));
    }
    lines.into_iter().map(Line::from).collect()
}

/// What the cursor's cell holds: the measure shown first, then the regime, amplitude,
/// period and stability.
/// The cursor's point and what its cell holds, in whole parts: the form (full digits, or
/// the compact `ω 0.81 Fm 0.0052: 2-sided`) that shows more of them, the full one on a tie.
fn cursor_line<P: ShownPoint>(picture: &Picture<P>, room: usize) -> String {
    let join = |(at, parts): &(String, Vec<String>), most: usize| format!("{at}{}", parts[..most].join(", "));
    let most = |form: &(String, Vec<String>)| {
        (1..=form.1.len()).rev().find(|&n| super::text::width(&join(form, n)) <= room).unwrap_or(0)
    };
    let (full, compact) = (cursor_parts(picture, false), cursor_parts(picture, true));
    let (n_full, n_compact) = (most(&full), most(&compact));
    if n_full >= n_compact && n_full > 0 {
        join(&full, n_full)
    } else if n_compact > 0 {
        join(&compact, n_compact)
    } else {
        ellipsize(&join(&compact, compact.1.len().min(1)), room)
    }
}

/// The cursor's point (`ω = 0.81, Fm = 0.0052: `), and what its cell holds, the measure
/// shown first.
fn cursor_parts<P: ShownPoint>(picture: &Picture<P>, compact: bool) -> (String, Vec<String>) {
    let (column, row) = picture.cursor;
    let (Some(x), Some(y)) = (
        (column < picture.x.points).then(|| picture.x.value(column)),
        (row < picture.y.points).then(|| picture.y.value(row)),
    ) else {
        return (String::new(), Vec::new());
    };
    let digits = if compact { 6 } else { 9 };
    let number = |v: f64| fit(v, digits).unwrap_or_else(|| "?".into());
    let (sx, sy) = (&picture.symbols.0, &picture.symbols.1);
    let at = if compact {
        format!(" {sx} {} {sy} {}: ", number(x), number(y))
    } else {
        format!(" {sx} = {}, {sy} = {}: ", number(x), number(y))
    };
    let Some(cell) = picture.cell(column, row) else {
        return (at, vec!["not computed yet".into()]);
    };
    let point = match &cell.steady {
        Ok(p) => p,
        Err(e) => return (at, vec![format!("no steady state: {e}")]),
    };
    let read = |m: Measure| point.reading(picture.of(m));
    let regime = match read(Measure::Regime) {
        Some(Reading::Regime(r)) => Some(r.as_str().replace('_', "-")),
        _ => None,
    };
    let amplitude = read(Measure::Amplitude).map_or_else(|| "?".into(), |r| number(r.value()));
    let period = match read(Measure::Period) {
        Some(Reading::Period(p)) => format!("period {p}T"),
        _ => "no period".into(),
    };
    let stability = match read(Measure::Stability) {
        Some(Reading::Stability(Stability::Stable)) => Some("stable"),
        Some(Reading::Stability(Stability::Neutral)) => Some("neutral"),
        Some(Reading::Stability(Stability::Unstable)) => Some("unstable"),
        _ => None,
    };
    let parts = [
        (Measure::Regime, regime),
        (Measure::Amplitude, Some(format!("amplitude {amplitude}"))),
        (Measure::Period, Some(period)),
        (Measure::Stability, stability.map(String::from)),
    ];
    let shown = picture.column.measure;
    let is_shown = |m: Measure| m == shown || (shown == Measure::Stable && m == Measure::Stability);
    let first = match parts.iter().find(|(m, _)| is_shown(*m)) {
        Some((_, text)) => text.clone(),
        None => Some(format!(
            "{} {}",
            shown.name(),
            point.reading(picture.column).map_or("not measured".into(), |r| number(r.value()))
        )),
    };
    let rest = parts.iter().filter(|(m, _)| !is_shown(*m)).filter_map(|(_, t)| t.clone());
    (at, first.into_iter().chain(rest).collect())
}
