//! An x-y chart: lines in four strokes, markers in four shapes, stems and levels, a legend,
//! and optionally a logarithmic y axis (decades).

use super::FAMILY;
use anyhow::Result;
use plotters::chart::SeriesAnno;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How a line is drawn, so curves differ by more than their colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
    LongDash,
}

impl Stroke {
    /// Every stroke, in the order methods take them.
    pub const ALL: [Stroke; 4] = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted, Stroke::LongDash];

    /// (dash, gap) in pixels for a line `width` wide; None for solid.
    fn dashes(self, width: u32) -> Option<(u32, u32)> {
        let w = width.max(1);
        match self {
            Stroke::Solid => None,
            Stroke::Dashed => Some((6 * w, 4 * w)),
            Stroke::Dotted => Some((w + 1, 3 * w)),
            Stroke::LongDash => Some((14 * w, 5 * w)),
        }
    }
}

/// A point marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Triangle,
    Square,
    Cross,
    Diamond,
}

impl Marker {
    pub const ALL: [Marker; 5] = [Marker::Circle, Marker::Triangle, Marker::Square, Marker::Cross, Marker::Diamond];
}

/// What a series draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Line(Stroke),
    /// A solid line with a marker at every n-th point.
    Marked(Marker, usize),
    Points(Marker),
    /// Small markers, for dense scatters (bifurcation diagrams, Poincare sections).
    Dots(Marker),
    /// Vertical lines from the bottom of the chart (spectra).
    Stems,
    /// A horizontal line at the first point's y, across the chart.
    Level(Stroke),
}

/// One curve or set of points; an empty name keeps it out of the legend.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub color: RGBColor,
    pub kind: Kind,
    pub points: Vec<(f64, f64)>,
    /// Its points set the y range where the chart has none (false for marks of rows that are
    /// no answer, which are drawn at the edge where they lie beyond it).
    pub scales: bool,
    /// Its points are answers no exact orbit is near (the figure's notes name them).
    pub non_orbits: bool,
}

impl Series {
    pub fn new(name: impl Into<String>, color: RGBColor, kind: Kind, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), color, kind, points, scales: true, non_orbits: false }
    }

    /// Points of answers no exact orbit is near: off the scale (see [`Series::off_scale`]) and
    /// named in the figure's notes.
    pub fn of_non_orbits(self) -> Series {
        Series { non_orbits: true, ..self.off_scale() }
    }

    /// Marks that never stretch the y range: those beyond it are drawn at its edge, and the
    /// legend says how many.
    pub fn off_scale(self) -> Series {
        Series { scales: false, ..self }
    }
}

/// An x-y chart.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Decades on the y axis; values <= 0 are left out.
    pub log_y: bool,
    pub series: Vec<Series>,
    /// Fixed ranges (else from the data).
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// An automatic y range reaches down to zero (amplitudes).
    pub y_from_zero: bool,
}

/// A range around the values, a little wider than they are.
fn padded(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) || span == 0.0 {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    (lo - pad * span, hi + pad * span)
}

/// On a log axis, values below this fraction of the largest are round-off, not drawn.
const LOG_FLOOR: f64 = 1e-12;

/// A tick label: four significant digits, as in messages.
pub fn tick(x: f64) -> String {
    if x.abs() < 1e-12 {
        return "0".into();
    }
    backlash::error::number(x)
}

/// A decade's label on a logarithmic axis (ticks between decades have none).
fn decade(v: f64) -> String {
    if (v - v.round()).abs() < 1e-6 {
        format!("1e{}", v.round())
    } else {
        String::new()
    }
}

/// Font sizes and line width for a drawing area of `height` pixels.
#[derive(Debug, Clone, Copy)]
pub struct Scale {
    pub text: u32,
    pub title: u32,
    pub line: u32,
    pub marker: u32,
}

impl Scale {
    pub fn of(width: u32, height: u32) -> Scale {
        let side = width.min(height).max(100);
        let text = (side / 40).clamp(9, 40);
        Scale { text, title: text * 13 / 10, line: (side / 350).max(1), marker: (side / 160).clamp(2, 12) }
    }
}

type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type Drawn<'c, 'a, DB> = Result<&'c mut SeriesAnno<'a, DB>, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws `points` as markers of `size` pixels (each shape is its own element type, so each
/// has its own call).
fn markers<'c, 'a, DB: DrawingBackend>(
    chart: &'c mut Chart2d<'a, DB>,
    marker: Marker,
    points: Vec<(f64, f64)>,
    size: i32,
    style: ShapeStyle,
) -> Drawn<'c, 'a, DB> {
    let p = points.into_iter();
    match marker {
        Marker::Circle => chart.draw_series(p.map(|c| Circle::new(c, size, style))),
        Marker::Triangle => chart.draw_series(p.map(|c| TriangleMarker::new(c, size + 1, style))),
        Marker::Cross => {
            chart.draw_series(p.map(|c| Cross::new(c, size, style.stroke_width(style.stroke_width.max(2)))))
        }
        Marker::Square => {
            chart.draw_series(p.map(|c| EmptyElement::at(c) + Rectangle::new([(-size, -size), (size, size)], style)))
        }
        Marker::Diamond => chart.draw_series(p.map(|c| {
            let d = size + 1;
            EmptyElement::at(c) + Polygon::new(vec![(0, -d), (d, 0), (0, d), (-d, 0)], style)
        })),
    }
}

/// Gives a series its legend entry: its name and a sample drawn as the series is.
fn legend<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    name: &str,
    kind: Kind,
    color: RGBColor,
    scale: Scale,
) {
    let line = color.stroke_width(scale.line + 1);
    let length = (scale.text * 2) as i32;
    let (size, half) = (scale.marker as i32, length / 2);
    let fill = color.filled();
    let anno = anno.label(name);
    let stroke = match kind {
        Kind::Line(stroke) | Kind::Level(stroke) => stroke,
        Kind::Marked(..) => Stroke::Solid,
        Kind::Stems => {
            let tall = scale.text as i32 / 2;
            anno.legend(move |(x, y)| PathElement::new(vec![(x + half, y - tall), (x + half, y + tall)], line));
            return;
        }
        Kind::Points(marker) | Kind::Dots(marker) => {
            match marker {
                Marker::Circle => anno.legend(move |(x, y)| Circle::new((x + half, y), size, fill)),
                Marker::Triangle => anno.legend(move |(x, y)| TriangleMarker::new((x + half, y), size + 1, fill)),
                Marker::Cross => anno.legend(move |(x, y)| Cross::new((x + half, y), size, color.stroke_width(2))),
                Marker::Square => anno.legend(move |(x, y)| {
                    Rectangle::new([(x + half - size, y - size), (x + half + size, y + size)], fill)
                }),
                Marker::Diamond => anno.legend(move |(x, y)| {
                    let d = size + 1;
                    Polygon::new(vec![(x + half, y - d), (x + half + d, y), (x + half, y + d), (x + half - d, y)], fill)
                }),
            };
            return;
        }
    };
    if let Kind::Marked(..) = kind {
        anno.legend(move |(x, y)| {
            let d = size + 1;
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (length, 0)], line)
                + Polygon::new(vec![(half, -d), (half + d, 0), (half, d), (half - d, 0)], fill)
        });
        return;
    }
    match stroke.dashes(scale.line) {
        None => anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + length, y)], line)),
        Some((on, off)) => {
            anno.legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + length, y)], on, off, line))
        }
    };
}

/// The corner of the chart with the fewest points near it, for the legend.
fn emptiest_corner(series: &[Vec<(f64, f64)>], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let near = |right: bool, top: bool| {
        let points = series.iter().flatten();
        points
            .filter(|(px, py)| {
                let fx = (px - x.0) / w;
                let fy = (py - y.0) / h;
                (if right { fx > 0.6 } else { fx < 0.4 }) && (if top { fy > 0.65 } else { fy < 0.35 })
            })
            .count()
    };
    // The first of the emptiest, so ties keep the usual upper right.
    let counts: Vec<usize> = corners.iter().map(|&(_, r, t)| near(r, t)).collect();
    let least = counts.iter().copied().min().unwrap_or(0);
    let at = counts.iter().position(|&c| c == least).unwrap_or(0);
    corners[at].0.clone()
}

/// Splits points at non-finite values into unbroken runs.
fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            out.last_mut().expect("one run at least").push((x, y));
        } else if !out.last().is_some_and(Vec::is_empty) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

impl Chart {
    /// The points of a series in the chart's y coordinate: log10 y on a log axis, where values
    /// below `floor` (round-off) are left out.
    fn placed(&self, s: &Series, floor: f64) -> Vec<(f64, f64)> {
        if !self.log_y {
            return s.points.clone();
        }
        s.points.iter().map(|&(x, y)| (x, if y > 0.0 && y >= floor { y.log10() } else { f64::NAN })).collect()
    }

    /// The lowest value a log axis shows: its range's, else 1e-12 of the largest value.
    fn floor(&self) -> f64 {
        match self.y_range {
            Some((lo, _)) => lo,
            None => {
                let top = self
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| p.1))
                    .filter(|y| y.is_finite())
                    .fold(0.0, f64::max);
                top * LOG_FLOOR
            }
        }
    }

    /// The x and y ranges, every series' points in chart coordinates (those of off-scale
    /// series beyond the y range moved to its edge) and how many each had beyond it.
    #[allow(clippy::type_complexity)]
    pub fn layout(&self) -> ((f64, f64), (f64, f64), Vec<Vec<(f64, f64)>>, Vec<usize>) {
        let floor = self.floor();
        let mut placed: Vec<Vec<(f64, f64)>> = self.series.iter().map(|s| self.placed(s, floor)).collect();
        // Levels and stems do not set the x range.
        let spans = || self.series.iter().zip(&placed).filter(|(s, _)| !matches!(s.kind, Kind::Level(_)));
        let x_range = self.x_range.unwrap_or_else(|| padded(spans().flat_map(|(_, p)| p.iter().map(|q| q.0)), 0.0));
        let y_range = match self.y_range {
            Some((lo, hi)) if self.log_y => (lo.log10(), hi.log10()),
            Some(r) => r,
            None => {
                let ys = |all: bool| {
                    let series = self.series.iter().zip(&placed).filter(move |(s, _)| all || s.scales);
                    series.flat_map(|(_, p)| p.iter().map(|q| q.1)).filter(|y| y.is_finite()).collect::<Vec<_>>()
                };
                let mut scaling = ys(false);
                if scaling.is_empty() {
                    scaling = ys(true);
                }
                let zero = (self.y_from_zero && !self.log_y).then_some(0.0);
                padded(scaling.into_iter().chain(zero), 0.05)
            }
        };
        let mut beyond = vec![0; self.series.len()];
        for ((s, points), count) in self.series.iter().zip(&mut placed).zip(&mut beyond) {
            if s.scales {
                continue;
            }
            for p in points.iter_mut().filter(|p| p.1.is_finite()) {
                if p.1 < y_range.0 || p.1 > y_range.1 {
                    p.1 = p.1.clamp(y_range.0, y_range.1);
                    *count += 1;
                }
            }
        }
        (x_range, y_range, placed, beyond)
    }

    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = area.dim_in_pixel();
        self.draw_scaled(area, Scale::of(w, h))
    }

    /// Draws with the text and line sizes given.
    pub fn draw_scaled<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, scale: Scale) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (x_range, y_range, placed, beyond) = self.layout();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FAMILY, scale.title))
            .margin(scale.text)
            .x_label_area_size(scale.text * 3)
            .y_label_area_size(scale.text * 5)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
        let log = self.log_y;
        let y_format = move |v: &f64| if log { decade(*v) } else { tick(*v) };
        // A log axis asks for about one label a decade, so that they fall on whole decades.
        let y_labels = if log { ((y_range.1 - y_range.0).ceil() as usize + 1).clamp(2, 12) } else { 10 };
        chart
            .configure_mesh()
            .y_labels(y_labels)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FAMILY, scale.text))
            .axis_desc_style((FAMILY, scale.text))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&y_format)
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let mut named = false;
        for ((s, points), &off) in self.series.iter().zip(&placed).zip(&beyond) {
            let name = if off > 0 && !s.name.is_empty() {
                format!("{}; {off} beyond the scale, at its edge", s.name)
            } else {
                s.name.clone()
            };
            let style = s.color.stroke_width(scale.line + 1);
            let finite: Vec<(f64, f64)> =
                points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            // The series' first drawing carries its legend entry.
            let mut first: Option<&mut SeriesAnno<DB>> = None;
            match s.kind {
                Kind::Line(stroke) | Kind::Level(stroke) => {
                    let lines = match s.kind {
                        Kind::Level(_) => {
                            points.first().map(|p| vec![vec![(x_range.0, p.1), (x_range.1, p.1)]]).unwrap_or_default()
                        }
                        _ => runs(points),
                    };
                    for (i, run) in lines.into_iter().enumerate() {
                        let anno = match stroke.dashes(scale.line) {
                            None => chart.draw_series(LineSeries::new(run, style))?,
                            Some((on, off)) => chart.draw_series(DashedLineSeries::new(run, on, off, style))?,
                        };
                        if i == 0 && !s.name.is_empty() {
                            legend(anno, &name, s.kind, s.color, scale);
                            named = true;
                        }
                    }
                }
                Kind::Marked(marker, every) => {
                    for run in runs(points) {
                        chart.draw_series(LineSeries::new(run, style))?;
                    }
                    let marks = finite.iter().copied().step_by(every.max(1)).collect();
                    first = Some(markers(&mut chart, marker, marks, scale.marker as i32, s.color.filled())?);
                }
                Kind::Points(marker) | Kind::Dots(marker) => {
                    let size = if matches!(s.kind, Kind::Dots(_)) { (scale.marker / 2).max(1) } else { scale.marker };
                    first = Some(markers(&mut chart, marker, finite, size as i32, s.color.filled())?);
                }
                Kind::Stems => {
                    let bottom = y_range.0;
                    first = Some(chart.draw_series(
                        finite.into_iter().map(|(x, y)| PathElement::new(vec![(x, bottom), (x, y)], style)),
                    )?);
                }
            }
            if let (Some(anno), false) = (first, name.is_empty()) {
                legend(anno, &name, s.kind, s.color, scale);
                named = true;
            }
        }
        if named {
            chart
                .configure_series_labels()
                .position(emptiest_corner(&placed, x_range, y_range))
                .legend_area_size(scale.text * 3)
                .label_font((FAMILY, scale.text))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()?;
        }
        Ok(())
    }
}
