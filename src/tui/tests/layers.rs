//! The compare view's frequency responses: the exact curve stays visible over the others,
//! methods are switched off and on by key and by the legend, departures from the exact curve
//! are marked, and the legend says `n/a` only for a method with neither point nor curve.

use super::super::app::App;
use super::super::render::plot::probe::{column_of, row_of};
use super::super::render::plot::PlotFrame;
use super::super::render::responses::{departures, polylines};
use super::super::render::{self, Screen};
use super::views::{computed, SIZES};
use super::{frame, press};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};
use ratatui::Terminal;

fn draw(app: &App, w: u16, h: u16) -> (Buffer, Screen) {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    let mut screen = Screen::default();
    terminal.draw(|f| render::draw(f, app, &mut screen)).unwrap();
    (terminal.backend().buffer().clone(), screen)
}

fn responses(screen: &Screen) -> PlotFrame {
    screen.plots.iter().find(|p| p.name == "responses").expect("the responses chart").clone()
}

fn braille(c: char) -> bool {
    ('\u{2801}'..='\u{28ff}').contains(&c)
}

/// The data cells drawn in method i's colour.
fn cells_of(app: &App, buffer: &Buffer, plot: &PlotFrame, i: usize) -> usize {
    let color = app.theme().series_color(i);
    let d = plot.data;
    (d.y..d.bottom()).flat_map(|y| (d.x..d.right()).map(move |x| (x, y))).filter(|p| buffer[*p].fg == color).count()
}

/// Where the exact curve passes, its own cell (or the one its dot rounds into next to it)
/// shows it: no other method's line takes the cell or merges into it.
#[test]
fn the_exact_curve_is_drawn_over_every_other() {
    let a = computed("b01-compare-0.7");
    let exact = polylines(a.curve_entry(0).unwrap().result.response.as_ref().unwrap());
    let color = a.theme().series_color(0);
    for (w, h) in SIZES.into_iter().chain([(200, 60)]) {
        let (buffer, screen) = draw(&a, w, h);
        let plot = responses(&screen);
        let (mut seen, mut lost) = (0, Vec::new());
        for &(x, y) in exact.iter().filter(|p| p.0.is_finite() && p.1 >= plot.y[0] && p.1 <= plot.y[1]) {
            let (col, row) = (column_of(&plot, x) as u16, row_of(&plot, y) as u16);
            let cell = &buffer[(col, row)];
            // Marks (the cursor's column, a departure, a non-orbit) sit over any line.
            if !braille(cell.symbol().chars().next().unwrap_or(' ')) {
                continue;
            }
            seen += 1;
            if cell.fg != color {
                lost.push((x, y, cell.symbol().to_string()));
            }
        }
        assert!(seen >= 5, "{w}x{h}: {seen} exact points checked");
        assert!(lost.is_empty(), "{w}x{h}: exact cells taken by other methods: {lost:?}");
    }
}

#[test]
fn function_keys_alt_digits_and_legend_clicks_hide_and_show_a_method() {
    let mut a = computed("b01-compare-0.7");
    let (buffer, screen) = draw(&a, 120, 40);
    // Ritz, off the exact curve in places (where they coincide the exact curve is on top).
    assert!(cells_of(&a, &buffer, &responses(&screen), 3) > 0, "Ritz drawn");
    // Its bars in the harmonics chart go with it.
    let bars = |buffer: &ratatui::buffer::Buffer, screen: &Screen| {
        let d = screen.plots.iter().find(|p| p.name == "harmonics").unwrap().data;
        let fill = render::method_fill(3).to_string();
        (d.y..d.bottom())
            .flat_map(|y| (d.x..d.right()).map(move |x| (x, y)))
            .filter(|at| buffer[*at].symbol() == fill)
            .count()
    };
    assert!(bars(&buffer, &screen) > 0, "Ritz's bars drawn");
    press(&mut a, KeyCode::F(4));
    assert!(a.curve_hidden(3));
    let (buffer, screen) = draw(&a, 120, 40);
    assert_eq!(cells_of(&a, &buffer, &responses(&screen), 3), 0, "Ritz hidden");
    assert_eq!(bars(&buffer, &screen), 0, "and its bars");
    let text = frame(&a, 120, 40);
    assert!(text.contains("Ritz off") || text.contains("ritz off"), "the legend says so\n{text}");
    assert!(frame(&a, 200, 60).contains("1 hidden (F1-F5)"), "the title says one is hidden");
    a.on_key(KeyEvent::new(KeyCode::Char('4'), KeyModifiers::ALT));
    assert!(!a.curve_hidden(3), "Alt-4 shows it again");
    assert_eq!(a.method(), 0, "Alt-4 is no method switch");
    // A click on harmonic balance's legend entry hides it, a second shows it.
    for hidden in [true, false] {
        let (_, screen) = draw(&a, 120, 40);
        let (area, _) = *screen.legend.iter().find(|(_, m)| *m == 4).expect("HBM's legend entry");
        let click = |kind| MouseEvent { kind, column: area.x + 1, row: area.y, modifiers: KeyModifiers::NONE };
        a.on_mouse(click(MouseEventKind::Down(MouseButton::Left)), &screen);
        a.on_mouse(click(MouseEventKind::Up(MouseButton::Left)), &screen);
        assert_eq!(a.curve_hidden(4), hidden);
    }
}

/// Ritz leaves the exact curve of Table 1, b = 0.1 (its missed amplitude is 0.6 there):
/// each place is marked `◇` where it is drawn; integration follows the exact curve
/// throughout and has no mark.
#[test]
fn where_a_method_leaves_the_exact_curve_is_marked() {
    let a = computed("b01-compare-0.7");
    let exact = polylines(a.curve_entry(0).unwrap().result.response.as_ref().unwrap());
    let ritz = departures(a.curve_entry(3).unwrap().result.response.as_ref().unwrap(), &exact);
    assert!(!ritz.is_empty(), "Ritz leaves the exact curve");
    let integration = departures(a.curve_entry(1).unwrap().result.response.as_ref().unwrap(), &exact);
    assert!(integration.is_empty(), "integration stays on it: {integration:?}");
    let (buffer, screen) = draw(&a, 200, 60);
    let plot = responses(&screen);
    for (x, y) in ritz.into_iter().filter(|p| p.1 <= plot.y[1]) {
        let cell = &buffer[(column_of(&plot, x) as u16, row_of(&plot, y) as u16)];
        assert!(["◇", "✗"].contains(&cell.symbol()), "no mark at ({x}, {y}): {}", cell.symbol());
    }
    assert!(frame(&a, 200, 60).contains("◇ leaves exact"), "the chart's key names the mark");
}

/// Harmonic balance's point at w failing leaves its sweep drawn: no `n/a` for it.
#[test]
fn the_legend_says_n_a_only_without_point_and_curve() {
    let mut a = computed("b01-compare-0.7");
    let mut rows = a.comparison().unwrap().to_vec();
    rows[4].steady = Err("harmonic balance: singular Jacobian".into());
    rows[4].difference = None;
    a.replace_comparison(rows);
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        let legend: String = text.lines().take(3).collect();
        assert!(!legend.contains("HBM n/a") && !legend.contains("hbm n/a"), "{w}x{h}:\n{text}");
    }
}

/// The cursor's column is marked on the x axis, where no curve covers it.
#[test]
fn the_compare_cursor_is_marked_on_the_axis() {
    let a = computed("b01-compare-0.7");
    for (w, h) in SIZES {
        let (buffer, screen) = draw(&a, w, h);
        let plot = responses(&screen);
        let col = column_of(&plot, a.model().omega) as u16;
        let cell = &buffer[(col, plot.data.bottom())];
        assert_eq!((cell.symbol(), cell.fg), ("▲", a.theme().cursor), "{w}x{h}");
    }
}
