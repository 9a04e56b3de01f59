//! Drawing on the y scales set with `y` ([`crate::tui::scales`]): a plot's range typed,
//! zoomed or panned, its series in decades on a log scale, and the strip that says which
//! chart the keys act on.

use super::plot::ticks::Tick;
use super::plot::{Mark, Plot, Range};
use super::text::fit_parts;
use crate::tui::layout::PlotFrame;
use crate::tui::scales::{Chart, Values, YScale, YScales};
use crate::tui::theme::Theme;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use std::borrow::Cow;

/// Draws `plot` on the scale set for its chart (a chart's own scale changes nothing).
pub fn apply_set(scales: &YScales, plot: &mut Plot) {
    apply(&scales.get(plot.name), plot);
}

/// The plot on this scale: its series in decades where `log` (values at or below zero are
/// not drawn, and the border counts them), its y range the typed bounds or its own, zoomed
/// and panned.
pub fn apply(scale: &YScale, plot: &mut Plot) {
    if scale.log && !plot.y.decades {
        to_decades(plot);
    }
    if !scale.moves_range() {
        return;
    }
    let own = match plot.y.range {
        Range::Fit(lo, hi) => [lo.min(hi), lo.max(hi)],
        Range::Fixed(b) => b,
    };
    let base = match scale.bounds {
        Some([lo, hi]) if plot.y.decades => [lo.log10(), hi.log10()],
        Some(b) => b,
        None => own,
    };
    let span = base[1] - base[0];
    // A chart of one value has no span of its own: a tenth of the value each way.
    let span = if span > 0.0 {
        span
    } else if base[0] != 0.0 {
        0.2 * base[0].abs()
    } else {
        1.0
    };
    let shown = span * 0.5f64.powi(scale.zoom);
    let centre = 0.5 * (base[0] + base[1]) + scale.pan * span;
    plot.y.range = Range::Fixed([centre - shown / 2.0, centre + shown / 2.0]);
}

/// A number as the strip prints it: six significant digits, no trailing zeros.
fn short(x: f64) -> String {
    super::number::fit(x, 10).unwrap_or_else(|| format!("{x:e}"))
}

/// Every series' y as its log10, the axis labelled in decades on 1-2-5 bounds around the
/// positive values; values at or below zero are not drawn and are counted on the border.
fn to_decades(plot: &mut Plot) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut dropped = 0;
    for s in plot.series.iter_mut().filter(|s| !matches!(s.mark, Mark::Rule(_))) {
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|&(x, y)| match y > 0.0 && y.is_finite() {
                true => (x, y.log10()),
                false => {
                    dropped += usize::from(y.is_finite() && !s.guide);
                    (x, f64::NAN)
                }
            })
            .collect();
        if s.counted.is_none() && !s.guide {
            for &(_, y) in points.iter().filter(|p| p.1.is_finite()) {
                (lo, hi) = (lo.min(y), hi.max(y));
            }
        }
        s.points = Cow::Owned(points);
    }
    if lo > hi {
        (lo, hi) = (0.0, 1.0);
    }
    let (lo, hi) = (round_125(lo, false), round_125(hi, true));
    plot.y.range = Range::Fixed([lo, hi]);
    plot.y.given = Some(log_ticks(lo, hi));
    plot.y.decades = true;
    if dropped > 0 {
        plot.notes.push(format!("{dropped} ≤ 0 not drawn"));
    }
}

/// The decade of `d` moved to the next 1, 2 or 5 times a power of ten, down or `up`.
fn round_125(d: f64, up: bool) -> f64 {
    let k = d.floor();
    let steps = [0.0, 2f64.log10(), 5f64.log10(), 1.0];
    let within = d - k;
    let pick = match up {
        true => steps.iter().copied().find(|s| *s >= within - 1e-12).unwrap_or(1.0),
        false => steps.iter().rev().copied().find(|s| *s <= within + 1e-12).unwrap_or(0.0),
    };
    k + pick
}

/// Ticks of a log axis over [lo, hi] (decades): the powers of ten, with 2 and 5 times them
/// where the range holds fewer than three powers, and every digit where it holds fewer than
/// two of those.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<Tick> {
    let within = |ticks: &Vec<Tick>| ticks.iter().filter(|t| t.value >= lo - 1e-9 && t.value <= hi + 1e-9).count();
    let of = |mantissas: &[u32]| -> Vec<Tick> {
        let (first, last) = (lo.floor() as i64, hi.ceil() as i64);
        (first..=last)
            .flat_map(|k| {
                mantissas.iter().map(move |&m| Tick {
                    value: k as f64 + f64::from(m).log10(),
                    label: if m == 1 { format!("1e{k}") } else { format!("{m}e{k}") },
                })
            })
            .collect()
    };
    let mut ticks = of(&[1]);
    if within(&ticks) < 3 {
        ticks = of(&[1, 2, 5]);
    }
    if within(&ticks) < 2 {
        ticks = of(&[1, 2, 3, 4, 5, 6, 7, 8, 9]);
    }
    ticks
}

/// The strip of the scale popup: which chart, the bounds it is drawn on, what is set, and the
/// keys; a line in a box at the bottom of `area`, or at its top where the chart is down there.
/// The chart's own border is drawn in the theme's cursor colour.
pub fn draw_strip(
    buf: &mut Buffer,
    theme: &Theme,
    area: Rect,
    plots: &[PlotFrame],
    (charts, selected): (&[Chart], usize),
    scales: &YScales,
) {
    let Some(chart) = charts.get(selected) else { return };
    let drawn = plots.iter().find(|p| p.name == chart.name);
    if let Some(p) = drawn {
        let edge = Style::default().fg(theme.cursor).bg(theme.background);
        for x in p.area.left()..p.area.right() {
            for y in [p.area.top(), p.area.bottom() - 1] {
                recolour(buf, x, y, edge);
            }
        }
        for y in p.area.top()..p.area.bottom() {
            for x in [p.area.left(), p.area.right() - 1] {
                recolour(buf, x, y, edge);
            }
        }
    }
    if area.height < 6 {
        return;
    }
    let low = drawn.is_some_and(|p| p.area.bottom() + 3 > area.bottom() && p.area.top() > area.top() + 3);
    let y = if low { area.top() } else { area.bottom() - 3 };
    let rect = Rect { x: area.x, y, width: area.width, height: 3 };
    let scale = scales.get(chart.name);
    let bounds = drawn.map_or("not drawn at this size".to_string(), |p| {
        let value = |v: f64| if p.y_decades { short(10f64.powf(v)) } else { short(v) };
        format!("{} … {}", value(p.y[0]), value(p.y[1]))
    });
    let log = if chart.values == Values::Magnitude { "l log" } else { "" };
    let parts = [
        format!("{} {bounds} · {}", chart.label, scale.describe()),
        "+ - zoom".into(),
        "PgUp PgDn pan".into(),
        "⏎ type".into(),
        log.into(),
        "0 own".into(),
    ];
    let room = rect.width.saturating_sub(2) as usize;
    let text = format!(" {}", fit_parts(&parts, room.saturating_sub(1)));
    let title = format!(" Y scale · chart {} of {} · ↑↓ chart ", selected + 1, charts.len());
    ratatui::widgets::Widget::render(ratatui::widgets::Clear, rect, buf);
    let block = super::plot::panel_block(theme, fit_parts(&[title], room));
    let inner = block.inner(rect);
    ratatui::widgets::Widget::render(block, rect, buf);
    buf.set_stringn(inner.x, inner.y, text, inner.width as usize, theme.fg(theme.foreground));
}

fn recolour(buf: &mut Buffer, x: u16, y: u16, style: Style) {
    if let Some(cell) = buf.cell_mut((x, y)) {
        cell.set_style(style);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::render::plot::{Axis, Series};
    use crate::tui::scales::{parse_bounds, Change};
    use ratatui::style::Color;

    const AMPLITUDE: Chart = Chart::new("frequency", "A(ω)", Values::Magnitude);
    const TIME: Chart = Chart::new("time", "d(t)", Values::Linear);

    fn plot(points: Vec<(f64, f64)>) -> Plot<'static> {
        let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p.1), h.max(p.1)));
        Plot::new("frequency", vec![]).y(Axis::fit(lo, hi)).series(Series::new(
            "A",
            Color::Reset,
            Mark::Line(crate::tui::render::plot::Stroke::Solid),
            points,
        ))
    }

    #[test]
    fn zoom_and_pan_move_the_own_bounds_by_halves_and_quarters() {
        let mut scales = YScales::default();
        scales.change(&TIME, Change::Zoom(1)).unwrap();
        let mut p = plot(vec![(0.0, -1.0), (1.0, 3.0)]);
        apply(&scales.get("time"), &mut p);
        assert_eq!(p.y.range, Range::Fixed([0.0, 2.0]));
        scales.change(&TIME, Change::Pan(1)).unwrap();
        let mut p = plot(vec![(0.0, -1.0), (1.0, 3.0)]);
        apply(&scales.get("time"), &mut p);
        assert_eq!(p.y.range, Range::Fixed([0.5, 2.5]));
        // Zooming in keeps the middle shown; a pan step is a quarter of what is shown.
        scales.change(&TIME, Change::Zoom(1)).unwrap();
        let mut p = plot(vec![(0.0, -1.0), (1.0, 3.0)]);
        apply(&scales.get("time"), &mut p);
        assert_eq!(p.y.range, Range::Fixed([1.0, 2.0]));
        scales.change(&TIME, Change::Pan(-1)).unwrap();
        let mut p = plot(vec![(0.0, -1.0), (1.0, 3.0)]);
        apply(&scales.get("time"), &mut p);
        assert_eq!(p.y.range, Range::Fixed([0.75, 1.75]));
        scales.change(&TIME, Change::Own).unwrap();
        assert!(!scales.is_set("time"));
    }

    #[test]
    fn typed_bounds_are_checked_and_kept_as_typed() {
        assert_eq!(parse_bounds("0 1.5", false), Ok(Some([0.0, 1.5])));
        assert_eq!(parse_bounds("-2:3", false), Ok(Some([-2.0, 3.0])));
        assert_eq!(parse_bounds(" ", false), Ok(None));
        for bad in ["1", "2 1", "0 nan", "a b", "0 1 2", "1 1"] {
            assert!(parse_bounds(bad, false).is_err(), "{bad}");
        }
        assert!(parse_bounds("0 1", true).is_err());
        let mut scales = YScales::default();
        scales.change(&TIME, Change::Bounds(Some([-0.5, 0.25]))).unwrap();
        let mut p = plot(vec![(0.0, -1.0), (1.0, 3.0)]);
        apply(&scales.get("time"), &mut p);
        assert_eq!(p.y.range, Range::Fixed([-0.5, 0.25]));
    }

    #[test]
    fn a_log_scale_is_for_magnitudes_and_counts_what_it_cannot_draw() {
        let mut scales = YScales::default();
        assert!(scales.change(&TIME, Change::Log).is_err());
        scales.change(&AMPLITUDE, Change::Log).unwrap();
        let mut p = plot(vec![(0.0, 0.0), (1.0, 0.003), (2.0, 0.4)]);
        apply_set(&scales, &mut p);
        // 0.003 to 0.4 on 1-2-5 bounds: 2e-3 to 5e-1, labelled at 1, 2 and 5 times the two
        // powers of ten inside.
        let Range::Fixed([lo, hi]) = p.y.range else { panic!("{:?}", p.y.range) };
        assert!((lo - 0.002f64.log10()).abs() < 1e-12 && (hi - 0.5f64.log10()).abs() < 1e-12, "{lo} {hi}");
        assert!(p.y.decades);
        let labels: Vec<&str> =
            p.y.given
                .as_ref()
                .unwrap()
                .iter()
                .filter(|t| t.value >= lo && t.value <= hi)
                .map(|t| t.label.as_str())
                .collect();
        assert_eq!(labels, ["2e-3", "5e-3", "1e-2", "2e-2", "5e-2", "1e-1", "2e-1", "5e-1"]);
        assert_eq!(p.series[0].points[1].1, 0.003f64.log10());
        assert!(p.series[0].points[0].1.is_nan());
        assert_eq!(p.notes, ["1 ≤ 0 not drawn"]);
        // Typed bounds of a log scale are values, drawn as their decades.
        scales.change(&AMPLITUDE, Change::Bounds(Some([1e-4, 1.0]))).unwrap();
        let mut p = plot(vec![(0.0, 0.01), (1.0, 0.4)]);
        apply_set(&scales, &mut p);
        assert_eq!(p.y.range, Range::Fixed([-4.0, 0.0]));
        // Off again, bounds at zero refuse it.
        scales.change(&AMPLITUDE, Change::Log).unwrap();
        scales.change(&AMPLITUDE, Change::Bounds(Some([0.0, 1.0]))).unwrap();
        assert!(scales.change(&AMPLITUDE, Change::Log).is_err());
    }

    #[test]
    fn a_narrow_log_range_still_gets_two_labels() {
        for (lo, hi) in [(-3.0, -1.0), (-2.7, -2.3), (0.1, 0.5), (-0.05, 0.02)] {
            let inside = log_ticks(lo, hi).into_iter().filter(|t| t.value >= lo - 1e-9 && t.value <= hi + 1e-9).count();
            assert!(inside >= 2, "{lo} {hi}: {inside}");
        }
    }
}
