//! The parameter map view: its snapshots, that each grid point is painted as its row says,
//! and the keys (open, cursor, measure, axes, stop, go to a cell) and the mouse.

use super::super::app::{App, View};
use super::super::jobs::{Lane, Msg, Payload, Request};
use super::super::render::heat;
use super::super::render::plot::probe::{column_of, row_of};
use super::super::render::plot::PlotFrame;
use super::super::render::{self, Screen};
use super::views::{computed, SIZES};
use super::{app, draw, focus_on, frame, frame_with, press, settle, type_text};
use backlash::map::Measure;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// The colour of the half of a half-block cell that y's dot falls in (its upper half holds
/// dots 0 and 1 of the four, by the plot's mapping).
fn half_color(plot: &PlotFrame, y: f64, at: &ratatui::buffer::Cell) -> ratatui::style::Color {
    let dot = (1.0 - (y - plot.y[0]) / (plot.y[1] - plot.y[0])) * (plot.data.height as f64 * 4.0 - 1.0);
    if (dot.round() as i64).rem_euclid(4) < 2 {
        at.fg
    } else {
        at.bg
    }
}

/// A preset with the bounded search ([`super::BOUNDED_SEARCH`]): these tests are about the
/// map, not the verdicts.
pub(super) fn bounded(preset: &str) -> App {
    let mut a = app(preset);
    for (key, value) in super::BOUNDED_SEARCH {
        a.set_option(key, value).unwrap();
    }
    a
}

#[test]
fn map_view_snapshots() {
    let mut a = computed("free_play-map");
    assert_eq!(a.view(), View::Map);
    assert!(a.map_complete(), "the fixture holds the whole map");
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("map_{w}x{h}"), frame(&a, w, h));
    }
    // Without colour the cells are glyphs: the snapshot shows the regimes.
    a.set_theme("mono");
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("map_mono_{w}x{h}"), frame(&a, w, h));
    }
    press(&mut a, KeyCode::Char('v'));
    insta::assert_snapshot!("map_amplitude_mono_120x40", frame(&a, 120, 40));
}

/// Every grid point's own cell shows its paint: the colour of its half with half blocks, its
/// glyph without colour; read back against the rows, not the drawing code's lookup.
#[test]
fn each_grid_point_is_painted_as_its_row_says() {
    let mut a = computed("free_play-map");
    let spec = a.map_view().unwrap().spec.clone();
    for theme in ["dark", "xterm256", "mono", "ansi16"] {
        a.set_theme(theme);
        let t = a.theme().clone();
        for measure in [Measure::Regime, Measure::Amplitude, Measure::Period] {
            while a.map_view().unwrap().measure != measure {
                press(&mut a, KeyCode::Char('v'));
            }
            let rows = a.map_rows().unwrap().to_vec();
            let values: Vec<f64> = rows
                .iter()
                .flat_map(|r| &r.cells)
                .filter_map(|c| c.steady.as_ref().ok().and_then(|p| measure.value(p)))
                .collect();
            let range = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
            for (w, h) in [(120, 40), (200, 60)] {
                let (buffer, screen) = draw(&a, w, h);
                let plot = screen.plots.iter().find(|p| p.name == "map").unwrap();
                let cursor = a.map_view().unwrap().cursor;
                let mut checked = 0;
                for row in &rows {
                    for (ix, cell) in row.cells.iter().enumerate() {
                        if (ix, row.index) == cursor {
                            continue;
                        }
                        let paint = heat::paint(backlash::map::Column::pair(measure), Some(cell), range);
                        let (col, dot_row) = (column_of(plot, cell.x), row_of(plot, row.y));
                        let at = &buffer[(col as u16, dot_row as u16)];
                        if at.symbol() == "+" {
                            continue; // the main view's parameters
                        }
                        let what = format!("{theme} {} {w}x{h} ({}, {})", measure.name(), cell.x, row.y);
                        match heat::style(&t) {
                            heat::Style::HalfBlocks => {
                                // The dot's half of the cell.
                                let shown = half_color(plot, row.y, at);
                                assert_eq!(at.symbol(), "▀", "{what}");
                                assert_eq!(shown, heat::color(paint, measure, &t), "{what}: {paint:?}");
                            }
                            heat::Style::Glyphs => {
                                let glyph = heat::glyph(paint, measure).to_string();
                                assert_eq!(at.symbol(), glyph, "{what}: {paint:?}");
                            }
                        }
                        checked += 1;
                    }
                }
                assert!(checked + 2 >= spec.x.points * spec.y.points, "{theme} {w}x{h}: {checked} checked");
            }
        }
    }
}

#[test]
fn the_map_shows_each_regime_and_says_what_the_cursor_holds() {
    let a = computed("free_play-map");
    let rows = a.map_rows().unwrap();
    let regimes: std::collections::HashSet<_> =
        rows.iter().flat_map(|r| &r.cells).filter_map(|c| c.steady.as_ref().ok()).map(|p| p.rattle.regime).collect();
    assert_eq!(regimes.len(), 3, "free play rattles on one side, both, and not at all: {regimes:?}");
    let (w, y) = a.cursor_values().unwrap();
    let cell = a.map_cell(a.map_view().unwrap().cursor.0, a.map_view().unwrap().cursor.1).unwrap();
    let point = cell.steady.as_ref().unwrap();
    for (width, height) in SIZES {
        let text = frame(&a, width, height);
        // Full digits, or fewer where that shows more of the cell: every part whole, never cut.
        let forms = [(9, " = ", ", "), (6, " ", " ")];
        let found = forms.iter().find_map(|&(digits, eq, between)| {
            let number = |v: f64| render::number::fit(v, digits).unwrap();
            let at = format!("ω{eq}{}{between}Fm{eq}{}: ", number(w), number(y));
            let line = text.lines().find(|l| l.contains(&at))?;
            Some((line.to_string(), number(point.amplitude)))
        });
        let (line, amplitude) = found.unwrap_or_else(|| panic!("{width}x{height}: no cursor line\n{text}"));
        assert!(line.contains(&point.rattle.regime.as_str().replace('_', "-")), "{line}");
        assert!(!line.contains('…'), "{line}");
        if width >= 120 {
            assert!(line.contains(&format!("amplitude {amplitude}")), "{line}");
        }
        // Whole names where they fit, short ones else; never a cut one.
        let names =
            if width >= 120 { ["no impact", "single-sided", "double-sided"] } else { ["none", "1-sided", "2-sided"] };
        for name in names {
            assert!(text.contains(name), "{width}x{height}: the key names {name}\n{text}");
        }
    }
}

/// Outside the map's data every cell keeps the theme's background.
#[test]
fn around_the_map_cells_have_the_theme_background() {
    for theme in ["dark", "light"] {
        let mut a = computed("free_play-map");
        a.set_theme(theme);
        let t = a.theme().clone();
        for (w, h) in super::truth::SIZES {
            let (buffer, screen) = draw(&a, w, h);
            let data = screen.plots.iter().find(|p| p.name == "map").map(|p| p.data).unwrap_or_default();
            for (i, cell) in buffer.content.iter().enumerate() {
                let (x, y) = (i as u16 % w, i as u16 / w);
                if data.contains(ratatui::layout::Position { x, y }) {
                    continue;
                }
                // The key's swatches are the map's colours, on the background.
                let swatch = cell.symbol() == "█" && cell.bg == t.background;
                assert!(
                    swatch || cell.bg == t.background || cell.bg == t.selection,
                    "{theme} {w}x{h}: ({x}, {y}) `{}` {:?}",
                    cell.symbol(),
                    cell.bg
                );
            }
        }
    }
}

#[test]
fn m_opens_a_map_over_w_and_the_selected_parameter() {
    let mut a = bounded("free_play");
    settle(&mut a);
    focus_on(&mut a, "C");
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(a.view(), View::Map);
    let view = a.map_view().unwrap();
    assert_eq!((view.spec.x.key.as_str(), view.spec.y.key.as_str()), ("omega", "damping"));
    assert_eq!((view.spec.x.from, view.spec.x.to), (a.sweep().from, a.sweep().to));
    assert_eq!((view.spec.y.from, view.spec.y.to), (0.0, 2.0 * a.model().damping), "0 to twice the value");
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(a.view(), View::Main, "m goes back");

    // alpha = 0 in free play: no span around it, so the mean force; the same for inertia,
    // which only moves the natural frequency.
    let mut b = bounded("free_play");
    settle(&mut b);
    focus_on(&mut b, "α");
    press(&mut b, KeyCode::Char('m'));
    assert_eq!(b.map_view().unwrap().spec.y.key, "mean_force");
    press(&mut b, KeyCode::Char('m'));
    let mut b = bounded("free_play");
    settle(&mut b);
    focus_on(&mut b, "I");
    press(&mut b, KeyCode::Char('m'));
    let view = b.map_view().unwrap();
    assert_eq!(view.spec.y.key, "mean_force", "inertia only moves the natural frequency");
    assert_eq!((view.spec.y.from, view.spec.y.to), (0.0, 2.0 * b.model().mean_force));
    // The cursor starts at the grid point nearest the current parameters.
    let (w, y) = b.cursor_values().unwrap();
    let (dw, dy) = (view.spec.x.to - view.spec.x.from, view.spec.y.to - view.spec.y.from);
    assert!((w - b.model().omega).abs() <= 0.5 * dw / (view.spec.x.points - 1) as f64 + 1e-12);
    assert!((y - b.model().mean_force).abs() <= 0.5 * dy / (view.spec.y.points - 1) as f64 + 1e-12);
}

#[test]
fn the_cursor_moves_clamps_and_enter_takes_the_main_view_there() {
    let mut a = computed("free_play-map");
    let points = (a.map_view().unwrap().spec.x.points, a.map_view().unwrap().spec.y.points);
    for _ in 0..100 {
        press(&mut a, KeyCode::Left);
        press(&mut a, KeyCode::Down);
    }
    assert_eq!(a.map_view().unwrap().cursor, (0, 0), "stops at the corner");
    press(&mut a, KeyCode::Right);
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.map_view().unwrap().cursor, (1, 1), "up is larger y");
    press(&mut a, KeyCode::Char('L'));
    assert_eq!(a.map_view().unwrap().cursor, (6, 1), "shift moves five");
    for _ in 0..20 {
        press(&mut a, KeyCode::Char('K'));
        press(&mut a, KeyCode::Char('L'));
    }
    assert_eq!(a.map_view().unwrap().cursor, (points.0 - 1, points.1 - 1));
    for _ in 0..4 {
        press(&mut a, KeyCode::Char('h'));
        press(&mut a, KeyCode::Char('j'));
    }
    let (w, y) = a.cursor_values().unwrap();
    let key = a.map_key();
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.view(), View::Main);
    assert_eq!((a.model().omega, a.model().mean_force), (w, y));
    // The map's own key does not hold w or the y parameter: going there keeps it.
    assert_eq!(a.map_key(), key);
    press(&mut a, KeyCode::Char('m'));
    assert!(a.map_complete() && a.needs().iter().all(|l| *l != Lane::Map), "no recompute");
    // Another parameter is another map.
    press(&mut a, KeyCode::Char('m'));
    focus_on(&mut a, "C");
    press(&mut a, KeyCode::Right);
    assert_ne!(a.map_key(), key);
    assert!(!a.map_complete());
}

#[test]
fn v_cycles_the_measure_and_the_title_follows() {
    let mut a = computed("free_play-map");
    assert_eq!(a.map_view().unwrap().measure, Measure::Regime);
    press(&mut a, KeyCode::Char('v'));
    assert_eq!(a.map_view().unwrap().measure, Measure::Amplitude);
    assert!(frame(&a, 120, 40).contains("amplitude over ω and Fm"));
    press(&mut a, KeyCode::Char('V'));
    press(&mut a, KeyCode::Char('V'));
    assert_eq!(a.map_view().unwrap().measure, Measure::Mean, "back past the first to the last");
}

#[test]
fn typed_axes_replace_the_map_or_are_refused_with_the_reason() {
    let mut a = computed("free_play-map");
    let before = a.map_view().unwrap().spec.clone();
    let ctrl_u = KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL);
    for (text, why) in [
        ("omega=0.3:2:36", "two axes"),
        ("omega=0.3:2:36 mean_force=0:0.01", "KEY=FROM:TO:POINTS"),
        ("omega=0.3:2:36 damping=-1:1:5", "damping"),
        ("omega=0.3:2:36 bogus=0:1:5", "unknown parameter"),
    ] {
        press(&mut a, KeyCode::Char('='));
        a.on_key(ctrl_u);
        type_text(&mut a, text);
        press(&mut a, KeyCode::Enter);
        let message = a.status().error.clone().unwrap_or_default();
        assert!(message.starts_with("map axes kept") && message.contains(why), "{text}: {message}");
        press(&mut a, KeyCode::Esc);
        assert!(a.status().error.is_none(), "Esc closes the error box");
        assert_eq!(a.map_view().unwrap().spec, before, "{text}");
    }
    press(&mut a, KeyCode::Char('='));
    a.on_key(ctrl_u);
    type_text(&mut a, "omega=0.5:1.5:11 damping=0.01:0.1:4");
    press(&mut a, KeyCode::Enter);
    let spec = &a.map_view().unwrap().spec;
    assert_eq!((spec.y.key.as_str(), spec.y.points, spec.x.points), ("damping", 4, 11));
    assert!(!a.map_complete());
}

/// Where the window has fewer cells than the map has points, a cell shows the most severe
/// of its points: no regime of the map is lost, at any size.
#[test]
fn a_small_window_loses_no_regime() {
    let mut a = computed("free_play-map");
    for _ in 0..100 {
        press(&mut a, KeyCode::Left);
        press(&mut a, KeyCode::Down);
    }
    let rows = a.map_rows().unwrap().to_vec();
    for theme in ["mono", "dark"] {
        a.set_theme(theme);
        let t = a.theme().clone();
        for (w, h) in super::truth::SIZES {
            let (buffer, screen) = draw(&a, w, h);
            let plot = screen.plots.iter().find(|p| p.name == "map").unwrap();
            assert!(plot.data.width as usize * 2 >= 24, "{w}x{h}");
            for row in &rows {
                for cell in &row.cells {
                    let paint = heat::paint(backlash::map::Column::pair(Measure::Regime), Some(cell), (0.0, 0.0));
                    let (col, dot_row) = (column_of(plot, cell.x) as u16, row_of(plot, row.y) as u16);
                    let at = &buffer[(col, dot_row)];
                    if matches!(at.symbol(), "◆" | "+") {
                        continue;
                    }
                    // The screen cell shows this point's regime or a more severe one.
                    let shown = match heat::style(&t) {
                        heat::Style::Glyphs => heat::categories(Measure::Regime)
                            .iter()
                            .position(|(_, _, g)| at.symbol() == g.to_string())
                            .unwrap_or_else(|| panic!("{w}x{h}: `{}`", at.symbol())),
                        heat::Style::HalfBlocks => {
                            let color = half_color(plot, row.y, at);
                            (0..3)
                                .find(|c| heat::color(heat::Paint::Category(*c), Measure::Regime, &t) == color)
                                .unwrap()
                        }
                    };
                    let heat::Paint::Category(own) = paint else { panic!("{paint:?}") };
                    assert!(shown >= own, "{theme} {w}x{h} ({}, {}): {own} shown as {shown}", cell.x, row.y);
                }
            }
        }
    }
}

#[test]
fn a_click_on_the_map_moves_the_cursor_there() {
    use ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
    let mut a = computed("free_play-map");
    let mut screen = Screen::default();
    frame_with(&a, &mut screen, 120, 40);
    let plot = screen.plots.iter().find(|p| p.name == "map").unwrap().clone();
    let spec = a.map_view().unwrap().spec.clone();
    let mouse = |kind, column, row| MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE };
    // The top right corner of the data is the last grid point.
    a.on_mouse(mouse(MouseEventKind::Down(MouseButton::Left), plot.data.right() - 1, plot.data.y), &screen);
    assert_eq!(a.map_view().unwrap().cursor, (spec.x.points - 1, spec.y.points - 1));
    let target = (spec.x.values()[10], spec.y.values()[3]);
    let (col, row) = (column_of(&plot, target.0), row_of(&plot, target.1));
    a.on_mouse(mouse(MouseEventKind::Drag(MouseButton::Left), col as u16, row as u16), &screen);
    assert_eq!(a.map_view().unwrap().cursor, (10, 3));
    a.on_mouse(mouse(MouseEventKind::Up(MouseButton::Left), 0, 0), &screen);
}

#[test]
fn the_map_exports_as_csv_with_its_axes() {
    let dir = std::env::temp_dir().join(format!("backlash-map-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = computed("free_play-map");
    a.set_export_dir(dir.clone());
    press(&mut a, KeyCode::Char('e'));
    let message = a.status().message.clone().unwrap_or_default();
    assert!(message.starts_with("exported "), "{message:?} {:?}", a.status().error);
    let name =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).find(|p| p.to_string_lossy().contains("map"));
    let text = std::fs::read_to_string(name.expect("a map file")).unwrap();
    let axes = "# map: x omega=0.3:2.0:36 y mean_force=0.0:0.01:16 direction up";
    assert!(text.contains(axes), "{}", &text[..400.min(text.len())]);
    assert!(!text.contains("# incomplete"));
    let data: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(data[0].starts_with("row,x,y,amplitude,"), "{}", data[0]);
    assert_eq!(data.len(), 1 + 36 * 16);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The map mode of the key map lists what the map does, and the main help shows `m`.
#[test]
fn the_footer_names_the_map_keys() {
    let a = computed("free_play-map");
    let text = frame(&a, 120, 40);
    let footer = text.lines().last().unwrap();
    for hint in ["cursor", "go there", "measure", "axes"] {
        assert!(footer.contains(hint), "{footer}");
    }
}

/// ⏎ puts the main view on the cell's own orbit: the cell's state becomes the start, so the
/// steady state the view finds there is the map's (not the one reached from rest), and the
/// map keeps its axes.
#[test]
fn enter_starts_on_the_cells_own_orbit() {
    use backlash::rattle::Regime;
    let mut a = computed("free_play-map");
    let spec = a.map_view().unwrap().spec.clone();
    // The largest double-sided orbit of the map: where other orbits coexist near resonance.
    let mut best: Option<(usize, usize, backlash::response::SweepPoint)> = None;
    for row in 0..spec.y.points {
        for column in 0..spec.x.points {
            let Some(Ok(p)) = a.map_cell(column, row).map(|c| c.steady.clone()) else { continue };
            if p.rattle.regime == Regime::DoubleSided && best.as_ref().is_none_or(|b| p.amplitude > b.2.amplitude) {
                best = Some((column, row, p));
            }
        }
    }
    let (column, row, cell) = best.expect("a double-sided cell");
    for _ in 0..100 {
        press(&mut a, KeyCode::Left);
        press(&mut a, KeyCode::Down);
    }
    for _ in 0..column {
        press(&mut a, KeyCode::Right);
    }
    for _ in 0..row {
        press(&mut a, KeyCode::Up);
    }
    assert_eq!(a.map_view().unwrap().cursor, (column, row));
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.view(), View::Main);
    assert_eq!((a.model().omega, a.model().mean_force), (spec.x.values()[column], spec.y.values()[row]));
    assert_eq!(a.initial(), cell.state, "the cell's state is the start");
    // The point lane's answer only (the sweep says nothing here).
    let jobs = a.jobs();
    let point = jobs.iter().find(|j| j.lane == Lane::Point).unwrap();
    let answers = std::sync::Mutex::new(Vec::new());
    super::super::jobs::run(point, &backlash::Control::new(), &|m| answers.lock().unwrap().push(m));
    for m in answers.into_inner().unwrap() {
        a.on_message(m);
    }
    let steady = a.shown_steady().unwrap().unwrap();
    let off = (steady.amplitude - cell.amplitude).abs() / cell.amplitude;
    assert!(off < 0.02, "the view's orbit A {} is not the cell's {}", steady.amplitude, cell.amplitude);
    press(&mut a, KeyCode::Char('m'));
    assert_eq!(a.map_view().unwrap().spec, spec, "the map's axes stay");
}

/// Cells whose steady state no exact orbit is near (verdict `none`) get their own `✗`,
/// counted in the key; the key wraps rather than cut an item, at 80 and 120 columns.
#[test]
fn non_orbit_cells_are_marked_and_the_key_is_whole() {
    let mut a = bounded("free_play");
    press(&mut a, KeyCode::Char('m'));
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Map).unwrap();
    let key = a.map_key().unwrap();
    let method = backlash::methods::build(&key.method.0).unwrap();
    let mut row = backlash::map::row(&key.model, method.as_ref(), &key.spec, 0, &backlash::Control::new()).unwrap();
    let marked = [5usize, 20, 40];
    for &i in &marked {
        let point = row.cells[i].steady.as_mut().unwrap();
        point.exact_check.as_mut().unwrap().verdict = backlash::solution::Verdict::None;
    }
    a.on_message(Msg {
        lane: Lane::Map,
        ticket: job.ticket,
        payload: Payload::MapRow(row),
        elapsed: Default::default(),
    });
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        let (buffer, screen) = draw(&a, w, h);
        let plot = screen.plots.iter().find(|p| p.name == "map").unwrap();
        let spec = &a.map_view().unwrap().spec;
        let y = spec.y.values()[0];
        for &i in &marked {
            let at = (column_of(plot, spec.x.values()[i]) as u16, row_of(plot, y) as u16);
            if a.map_view().unwrap().cursor != (i, 0) {
                assert_eq!(buffer[at].symbol(), "✗", "{w}x{h}: cell {i}");
            }
        }
        let text = frame(&a, w, h);
        assert!(text.contains("✗ no exact orbit near (3)"), "{w}x{h}: the key counts them\n{text}");
        assert!(text.contains("+ now"), "{w}x{h}: the key's last item is there\n{text}");
    }
}

/// `b` asks the map lane for the threshold curves of the map's window once the map is
/// whole, draws them over the cells (braille in the curve's colour), names them in the key
/// and the title, and `b` again hides them.
#[test]
fn b_draws_the_threshold_curves_over_the_map() {
    use backlash::continuation::{Boundary, CurveEnd, CurvePoint, EventCurve, EventKind, Thresholds};
    let mut a = computed("free_play-map");
    let _ = a.jobs();
    press(&mut a, KeyCode::Char('b'));
    assert!(a.thresholds_shown());
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Map).expect("the curves are asked for");
    let Some(Request::Thresholds(key)) = &job.request else { panic!("{:?}", job.request) };
    let spec = a.map_view().unwrap().spec.clone();
    assert_eq!(key.spec, spec, "the map's own window");
    assert!(frame(&a, 120, 40).contains("thresholds…"), "under way, said in the title");
    // A grazing curve across the window, as the lane would send it.
    let along = |k: usize, lo: f64, hi: f64| lo + (hi - lo) * k as f64 / 40.0;
    let points = (0..=40)
        .map(|k| CurvePoint {
            x: along(k, spec.x.from, spec.x.to),
            y: along(k, spec.y.from, spec.y.to),
            state: [0.0, 0.0],
            amplitude: 0.1,
            period: 1,
            regime: backlash::rattle::Regime::SingleSided,
            time: None,
        })
        .collect();
    let curve = EventCurve {
        event: EventKind::GrazingDrive,
        knot: Some(0.1),
        points,
        ends: [CurveEnd::Window, CurveEnd::Window],
    };
    let found = Thresholds {
        boundaries: vec![Boundary {
            event: EventKind::GrazingDrive,
            x_key: "omega".into(),
            y_key: "mean_force".into(),
            curves: vec![curve.clone()],
            seeds: 1,
        }],
        skipped: Vec::new(),
    };
    let payload = Payload::Thresholds(key.clone(), Box::new(Ok(found)));
    a.on_message(Msg { lane: Lane::Map, ticket: job.ticket, payload, elapsed: Default::default() });
    let braille = |s: &str| s.chars().next().is_some_and(|c| ('\u{2801}'..='\u{28ff}').contains(&c));
    for (w, h) in SIZES {
        let (buffer, screen) = draw(&a, w, h);
        let plot = screen.plots.iter().find(|p| p.name == "map").unwrap();
        let mut drawn = 0;
        for p in &curve.points {
            let at = (column_of(plot, p.x) as u16, row_of(plot, p.y) as u16);
            let cell = &buffer[at];
            if !["◆", "+"].contains(&cell.symbol()) {
                assert!(braille(cell.symbol()) && cell.fg == a.theme().foreground, "{w}x{h}: ({}, {})", p.x, p.y);
                drawn += 1;
            }
        }
        assert!(drawn > 10, "{w}x{h}");
        let text = frame(&a, w, h);
        assert!(text.contains("grazing"), "{w}x{h}: the key names them\n{text}");
        assert!(w < 120 || text.contains("1 threshold curves"), "{w}x{h}: the title counts them\n{text}");
    }
    press(&mut a, KeyCode::Char('b'));
    let (buffer, screen) = draw(&a, 120, 40);
    let d = screen.plots.iter().find(|p| p.name == "map").unwrap().data;
    let any = (d.y..d.bottom()).any(|y| (d.x..d.right()).any(|x| braille(buffer[(x, y)].symbol())));
    assert!(!any, "b hides them");
}
