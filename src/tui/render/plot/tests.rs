use super::probe::{x_labels, y_labels};
use super::*;
use crate::tui::theme;

fn theme() -> Theme {
    theme::load_all(None).0.remove(0)
}

fn draw(plot: &Plot, w: u16, h: u16) -> (Buffer, PlotFrame) {
    let mut buf = Buffer::empty(Rect::new(0, 0, w, h));
    let area = buf.area;
    let frame = plot.render(&mut buf, area, &theme()).expect("room for data");
    (buf, frame)
}

/// The columns (or rows) of the data where anything is drawn.
fn inked(buf: &Buffer, frame: &PlotFrame, across: bool) -> Vec<i64> {
    let d = frame.data;
    let mut out: Vec<i64> = Vec::new();
    for y in d.y..d.bottom() {
        for x in d.x..d.right() {
            if buf[(x, y)].symbol() != " " {
                out.push(if across { x as i64 } else { y as i64 });
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// Every label's centre is within a cell of where a line at its value is drawn.
#[test]
fn each_tick_label_sits_where_its_value_is_drawn() {
    for (w, h) in [(30u16, 10u16), (47, 13), (83, 19), (117, 28)] {
        for (lo, hi) in [(0.6, 1.1), (0.0, 120.0), (-0.043, 0.083), (0.7, 0.747), (-2e-13, 3e-13)] {
            let plot = Plot::new("t", vec!["t".into()]).x(Axis::fit(lo, hi)).y(Axis::fit(lo, hi));
            let (buf, frame) = draw(&plot, w, h);
            let xs = x_labels(&buf, &frame);
            let ys = y_labels(&buf, &frame);
            assert!(xs.len() >= 2 && ys.len() >= 2, "{w}x{h} {lo}..{hi}: {xs:?} {ys:?}");
            for (centre, v) in xs {
                let line = [(v, frame.y[0]), (v, frame.y[1])];
                let probe = Plot::new("t", vec!["t".into()])
                    .x(Axis::fixed(frame.x))
                    .y(Axis::fixed(frame.y))
                    .series(Series::new("", Color::Reset, Mark::Line(Stroke::Solid), &line[..]));
                let (b, f) = draw(&probe, w, h);
                assert_eq!(f, frame, "fixed bounds keep the layout");
                let drawn = inked(&b, &f, true);
                assert_eq!(drawn.len(), 1, "{drawn:?}");
                assert!((drawn[0] - centre).abs() <= 1, "{w}x{h}: label {v} centred at {centre}, drawn at {drawn:?}");
            }
            for (row, v) in ys {
                let line = [(frame.x[0], v), (frame.x[1], v)];
                let probe = Plot::new("t", vec!["t".into()])
                    .x(Axis::fixed(frame.x))
                    .y(Axis::fixed(frame.y))
                    .series(Series::new("", Color::Reset, Mark::Line(Stroke::Solid), &line[..]));
                let (b, f) = draw(&probe, w, h);
                let drawn = inked(&b, &f, false);
                assert_eq!(drawn, vec![row], "{w}x{h}: label {v} on row {row}");
            }
        }
    }
}

#[test]
fn the_legend_is_never_over_the_data() {
    let points = [(0.0, 0.0), (1.0, 1.0)];
    let many: Vec<Series> = ["exact", "integration", "perturbation", "ritz", "hbm"]
        .iter()
        .zip(Stroke::ALL)
        .map(|(n, s)| Series::new(*n, Color::Reset, Mark::Line(s), &points[..]))
        .collect();
    for (w, h) in [(30u16, 12u16), (60, 12), (120, 20)] {
        let mut plot = Plot::new("t", vec!["Steady orbits".into()]);
        plot.series = many.clone();
        let (buf, frame) = draw(&plot, w, h);
        let text: String =
            (0..h).map(|y| (0..w).map(|x| buf[(x, y)].symbol().to_string()).collect::<String>() + "\n").collect();
        for name in ["exact", "hbm"] {
            let at = text.lines().position(|l| l.contains(name)).unwrap_or_else(|| panic!("{name}:\n{text}"));
            assert!((at as u16) < frame.data.y, "{w}x{h}: legend row {at} in the data:\n{text}");
        }
    }
}

#[test]
fn marks_differ_without_colour() {
    let mut samples: Vec<String> = Stroke::ALL.iter().map(|s| Mark::Line(*s).sample()).collect();
    samples.extend([Mark::Dots, Mark::Glyph('•'), Mark::Bars, Mark::Rule('┊')].iter().map(Mark::sample));
    let mut unique = samples.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), samples.len(), "{samples:?}");
}

#[test]
fn every_cell_gets_the_theme_background() {
    let t = theme();
    let points = [(0.0, 0.0), (1.0, 1.0)];
    let plot = Plot::new("t", vec!["t".into()]).series(Series::new("a", t.up, Mark::Line(Stroke::Solid), &points[..]));
    let mut buf = Buffer::empty(Rect::new(0, 0, 40, 12));
    let area = buf.area;
    plot.render(&mut buf, area, &t);
    assert!(buf.content.iter().all(|c| c.bg == t.background));
}
