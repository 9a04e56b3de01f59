//! What the view prints is true: every number read back from the frame equals its value to
//! the printed precision, every tick label sits on its value's cell, every cell has the
//! theme's background, and the marks differ without colour. At 60x20, 80x24, 120x40, 200x60.

use super::super::app::App;
use super::super::render::number::resolution;
use super::super::render::plot::probe::{column_of, row_of, x_labels, y_labels};
use super::super::render::{self, Screen};
use super::super::scales::Values;
use super::super::sliders;
use super::views::{computed, SCENARIOS};
use super::{draw, frame_with, press};
use backlash::compare::Comparison;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::KeyCode;

pub const SIZES: [(u16, u16); 4] = [(60, 20), (80, 24), (120, 40), (200, 60)];

/// The frame as rows of cells, a char each.
fn grid(buffer: &Buffer) -> Vec<Vec<char>> {
    (0..buffer.area.height)
        .map(|y| (0..buffer.area.width).map(|x| buffer[(x, y)].symbol().chars().next().unwrap_or(' ')).collect())
        .collect()
}

/// `text` is a whole number equal to `value` to its last printed digit.
fn check_number(text: &str, value: f64, what: &str) {
    let printed: f64 = text.parse().unwrap_or_else(|_| panic!("{what}: `{text}` is not a whole number"));
    let half = resolution(text).unwrap();
    assert!((printed - value).abs() <= half * (1.0 + 1e-9), "{what}: `{text}` for {value:e}");
}

/// Every cell of the compare table, read under its header, against the comparison.
fn check_table(app: &App, rows: &[Comparison], cells: &[Vec<char>], size: &str) -> usize {
    let pattern: Vec<char> = "│method".chars().collect();
    let at = |r: &Vec<char>| r.windows(pattern.len()).position(|w| w == pattern.as_slice());
    let Some(header_row) = cells.iter().position(|r| at(r).is_some()) else { panic!("{size}: no table header") };
    let line = &cells[header_row];
    let left = at(line).unwrap() + 1;
    let right = (left..line.len()).find(|&x| line[x] == '│').unwrap();
    // Header words and where they start.
    let mut heads: Vec<(usize, String)> = Vec::new();
    let mut x = left;
    while x < right {
        if line[x] == ' ' {
            x += 1;
            continue;
        }
        let start = x;
        while x < right && line[x] != ' ' {
            x += 1;
        }
        heads.push((start, line[start..x].iter().collect()));
    }
    let mut checked = 0;
    for row in &cells[header_row + 1..] {
        let text = |a: usize, b: usize| row[a..b].iter().collect::<String>().trim().to_string();
        let label = text(left, heads.get(1).map_or(right, |h| h.0));
        let Some(c) = rows
            .iter()
            .find(|c| label == c.method || backlash::METHODS.iter().any(|m| m.name == c.method && m.short == label))
        else {
            // A refusal's message wraps onto rows of its own, under no label.
            if label.is_empty() && row[left..right].iter().any(|c| *c != ' ') {
                continue;
            }
            break;
        };
        let Ok(s) = &c.steady else { continue };
        let main = s.harmonics[0].amplitude;
        for (k, (start, head)) in heads.iter().enumerate().skip(1) {
            let end = heads.get(k + 1).map_or(right, |h| h.0);
            let cell = text(*start, end);
            let what = format!("{size} {} {head}", c.method);
            let value = match head.as_str() {
                "ampl." | "A" => s.amplitude,
                "Δexact" | "ΔA" => match c.difference {
                    Some(d) => d.amplitude,
                    None => continue,
                },
                "h1" | "h2" | "h3" => {
                    let h = s.harmonics[head[1..].parse::<usize>().unwrap() - 1].amplitude;
                    if cell == "~0" {
                        assert!(h < 1e-12 * main, "{what}: ~0 for {h:e}");
                        continue;
                    }
                    h
                }
                "ms" => c.seconds * 1e3,
                "missed" | "miss" | "extra" | "xtra" => {
                    let i = backlash::METHODS.iter().position(|m| m.name == c.method).unwrap();
                    let Some(a) = app.curve_entry(i).and_then(|e| e.agreement) else { continue };
                    match if head.starts_with('m') { Some(a.missed) } else { a.extra } {
                        Some(d) => d,
                        None => continue,
                    }
                }
                "period" | "per." => {
                    assert_eq!(cell, s.period.map_or("-".into(), |p| p.to_string()), "{what}");
                    continue;
                }
                _ => continue,
            };
            check_number(&cell, value, &what);
            checked += 1;
        }
    }
    checked
}

/// Every value of the parameter panel against its slider.
fn check_panel(app: &App, screen: &Screen, cells: &[Vec<char>], size: &str) -> usize {
    let rows = screen.panel_rows;
    let (bar, _) = super::super::layout::bar_columns(rows);
    let mut checked = 0;
    for (k, slider) in app.sliders().iter().enumerate().skip(screen.panel_scroll).take(rows.height as usize) {
        let row = &cells[(rows.y as usize) + k - screen.panel_scroll];
        let text: String = row[rows.x as usize..bar as usize].iter().collect();
        let value = text.split_whitespace().last().unwrap_or_default();
        match sliders::number(slider, &app.values()) {
            Some(x) if x == 0.0 && slider.zero_word.is_some() => {
                assert_eq!(Some(value), slider.zero_word, "{size} {}", slider.name)
            }
            Some(x) if slider.numeric() => {
                check_number(value, x, &format!("{size} {}", slider.name));
                checked += 1;
            }
            _ => {}
        }
    }
    checked
}

#[test]
fn numbers_are_true_to_their_printed_precision_at_every_size() {
    for name in ["b01-compare-0.7", "b01-compare-0.85"] {
        let a = computed(name);
        for (w, h) in SIZES {
            let (buffer, screen) = draw(&a, w, h);
            let cells = grid(&buffer);
            let size = format!("{name} {w}x{h}");
            let rows = a.comparison().unwrap();
            let answered = rows.iter().filter(|c| c.steady.is_ok()).count();
            assert!(answered >= 4, "{size}: {answered} methods answered");
            let table = check_table(&a, rows, &cells, &size);
            assert!(table >= answered * 3, "{size}: only {table} numbers in the table");
            assert!(check_panel(&a, &screen, &cells, &size) >= if h > 20 { 5 } else { 3 }, "{size}");
            let text: String = cells.iter().map(|r| r.iter().collect::<String>() + "\n").collect();
            let omega = text.split("ω = ").nth(1).and_then(|t| t.split_whitespace().next()).expect("ω readout");
            check_number(omega, a.model().omega, &format!("{size} ω"));
        }
    }
    // The hbm settings whose 0 means automatic, scrolled into view.
    let mut a = computed("b01-hbm");
    press(&mut a, KeyCode::End);
    for (w, h) in SIZES {
        let (buffer, screen) = draw(&a, w, h);
        check_panel(&a, &screen, &grid(&buffer), &format!("hbm {w}x{h}"));
        let text = frame_with(&a, &mut Screen::default(), w, h);
        assert!(text.contains("auto"), "{w}x{h}: samples, step and step max show auto\n{text}");
    }
}

/// Every chart's labels at their values and two on each axis, at every size.
fn check_ticks(a: &App, name: &str) {
    for (w, h) in SIZES {
        let (buffer, screen) = draw(a, w, h);
        for frame in &screen.plots {
            let what = format!("{name} {w}x{h} {}", frame.name);
            let xs = x_labels(&buffer, frame);
            for &(centre, v) in &xs {
                let at = column_of(frame, v);
                assert!((centre - at).abs() <= 1, "{what}: x label {v} centred at {centre}, drawn at {at}");
            }
            let ys = y_labels(&buffer, frame);
            for &(row, v) in &ys {
                let at = row_of(frame, v);
                assert!((row - at).abs() <= 1, "{what}: y label {v} on row {row}, drawn on {at}");
            }
            // Two labels on each axis are a scale; one is not (issue 29: the phase plane
            // at 60x20 had only its 0). The compare view's harmonics are categories: one
            // label per group of bars, however many there are.
            let least_x = if frame.name == "harmonics" { 1 } else { 2 };
            assert!(xs.len() >= least_x && ys.len() >= 2, "{what}: {} x and {} y labels", xs.len(), ys.len());
        }
    }
}

#[test]
fn tick_labels_sit_where_their_values_are_drawn() {
    for name in SCENARIOS {
        let mut a = computed(name);
        // A popup covers the charts.
        press(&mut a, KeyCode::Esc);
        check_ticks(&a, name);
        // And on scales the user set (`y`): every chart of amplitudes in log, the others
        // zoomed in and panned up.
        press(&mut a, KeyCode::Char('y'));
        for chart in a.charts() {
            let keys: &[KeyCode] = match chart.values {
                Values::Magnitude => &[KeyCode::Char('l')],
                _ => &[KeyCode::Char('+'), KeyCode::PageUp],
            };
            for key in keys {
                press(&mut a, *key);
            }
            press(&mut a, KeyCode::Down);
        }
        press(&mut a, KeyCode::Esc);
        check_ticks(&a, &format!("{name} (scales set)"));
    }
}

#[test]
fn every_cell_has_the_theme_background() {
    for theme in ["dark", "light"] {
        for name in [
            "b01-hbm",
            "b01-compare-0.7",
            "b1-perturbation-unforced",
            "b01-attractors",
            "free_play-poincare",
            "b01-bifurcation",
            "clutch-gear",
        ] {
            let mut a = computed(name);
            a.set_theme(theme);
            let t = a.theme().clone();
            for (w, h) in SIZES {
                let (buffer, _) = draw(&a, w, h);
                for (i, cell) in buffer.content.iter().enumerate() {
                    let (x, y) = (i as u16 % w, i as u16 / w);
                    assert!(
                        cell.bg == t.background || cell.bg == t.selection,
                        "{theme} {name} {w}x{h}: cell ({x}, {y}) `{}` has {:?}",
                        cell.symbol(),
                        cell.bg
                    );
                }
            }
        }
    }
}

#[test]
fn each_method_has_its_own_bar_without_colour() {
    let mut a = computed("b01-compare-0.7");
    while !a.theme().monochrome {
        press(&mut a, KeyCode::Char('t'));
    }
    for (w, h) in SIZES {
        let (buffer, screen) = draw(&a, w, h);
        let bars = screen.plots.iter().find(|p| p.name == "harmonics").expect("the harmonics chart");
        let d = bars.data;
        let cells: String = (d.y..d.bottom())
            .flat_map(|y| (d.x..d.right()).map(move |x| (x, y)))
            .map(|p| buffer[p].symbol().to_string())
            .collect();
        // Every method that answered (perturbation finds no exact orbit near its answer here).
        let rows = a.comparison().unwrap();
        assert!(rows.iter().filter(|c| c.steady.is_ok()).count() >= 4);
        for (i, c) in rows.iter().enumerate() {
            let fill = render::method_fill(i);
            assert_eq!(cells.contains(fill), c.steady.is_ok(), "{w}x{h}: the bar of method {i} ({fill})");
        }
    }
}

#[test]
fn at_80x24_names_and_titles_are_whole() {
    let a = computed("b01-exact");
    let text = frame_with(&a, &mut Screen::default(), 80, 24);
    let tabs = text.lines().next().unwrap();
    for m in backlash::METHODS {
        assert!(tabs.contains(m.short), "tab {} missing: {tabs}", m.short);
    }
    for title in ["Parameters · Exact piecewise", "d(t)", "Spectrum |D|", "Frequency response", "Phase plane"] {
        assert!(text.contains(title), "title `{title}` cut:\n{text}");
    }
    assert!(!text.contains("stiffne ") && text.contains("stiffness"), "{text}");
    let compare = frame_with(&computed("b01-compare-0.7"), &mut Screen::default(), 80, 24);
    for title in ["Frequency responses", "Harmonics |D_k|", "All methods at ω = 0.7"] {
        assert!(compare.contains(title), "title `{title}` cut:\n{compare}");
    }
    let roomy = frame_with(&computed("b01-compare-0.7"), &mut Screen::default(), 120, 40);
    for title in ["Steady orbits d(t)", "Frequency responses", "Harmonics |D_k|", "All methods at ω = 0.7"] {
        assert!(roomy.contains(title), "title `{title}` cut:\n{roomy}");
    }
}

#[test]
fn an_error_in_the_table_wraps_across_its_row() {
    let mut a = computed("b01-compare-0.7");
    let mut rows = a.comparison().unwrap().to_vec();
    let error = "the minimiser stopped after 200000 residual evaluations without converging";
    rows[3].steady = Err(error.into());
    rows[3].difference = None;
    a.replace_comparison(rows);
    for (w, h) in SIZES {
        let text = frame_with(&a, &mut Screen::default(), w, h);
        let words: Vec<&str> = text.split(['│', ' ', '\n']).filter(|t| !t.is_empty()).collect();
        let shown: Vec<&str> = error.split(' ').filter(|word| words.contains(word)).collect();
        // Whole words in order, the rest marked with an ellipsis.
        let all = shown.len() == error.split(' ').count();
        assert!(all || text.contains('…'), "{w}x{h}: {shown:?}\n{text}");
        // Where the table is short, one line (every method keeps its row).
        assert!(shown.len() >= if h > 20 { 3 } else { 1 }, "{w}x{h}: {shown:?}\n{text}");
        for m in [["exact", "Exact"], ["integration", "Integr."], ["perturbation", "Perturb."], ["hbm", "HBM"]] {
            let row = m.iter().any(|name| text.contains(&format!("│{name} ")));
            assert!(row, "{w}x{h}: the row of {} is gone\n{text}", m[0]);
        }
    }
}

/// Every number of the readout, read after its label within the readout's rows.
fn check_readout(app: &App, screen: &Screen, cells: &[Vec<char>], size: &str) -> usize {
    use super::super::render::readout::{groups, Value};
    let area = screen.readout;
    let rows: Vec<String> = (area.y..area.bottom())
        .map(|y| cells[y as usize][area.x as usize..area.right() as usize].iter().collect())
        .collect();
    let mut checked = 0;
    for item in groups(app).into_iter().flatten().filter(|i| !i.label.is_empty()) {
        // The token after `label ` where the label starts a line or follows a blank.
        let after = rows.iter().find_map(|row| {
            let at =
                row.match_indices(&format!("{} ", item.label)).find(|(i, _)| *i == 0 || row[..*i].ends_with(' '))?.0;
            Some(row[at + item.label.len() + 1..].to_string())
        });
        let Some(after) = after else { continue };
        match &item.value {
            Value::Number(x) => {
                let token = after.split_whitespace().next().unwrap_or_default();
                check_number(token, *x, &format!("{size} readout {}", item.label));
                checked += 1;
            }
            Value::Numbers(list) => {
                for (token, x) in after.split_whitespace().zip(list).take_while(|(t, _)| !t.contains('…')) {
                    check_number(token, *x, &format!("{size} readout {}", item.label));
                    checked += 1;
                }
            }
            Value::Tagged(word, x) => {
                let token = after.strip_prefix(&format!("{word} ")).and_then(|t| t.split_whitespace().next());
                let token =
                    token.unwrap_or_else(|| panic!("{size} readout {}: `{word}` expected in `{after}`", item.label));
                check_number(token, *x, &format!("{size} readout {} {word}", item.label));
                checked += 1;
            }
            Value::Text(_) => {}
        }
    }
    checked
}

#[test]
fn readout_numbers_are_true_at_every_size() {
    for name in ["b01-exact", "b01-ritz", "b01-hbm", "b01-large-orbit", "clutch-gear", "b01-compare-0.85", "b01-branch"]
    {
        let a = computed(name);
        for (w, h) in SIZES {
            let (buffer, screen) = draw(&a, w, h);
            let size = format!("{name} {w}x{h}");
            let checked = check_readout(&a, &screen, &grid(&buffer), &size);
            let least = if h >= 40 {
                10
            } else if h >= 24 {
                4
            } else {
                2
            };
            assert!(checked >= least, "{size}: only {checked} readout numbers shown");
        }
    }
    // Ritz's residual and harmonic balance's, where they fit.
    let text = frame_with(&computed("b01-ritz"), &mut Screen::default(), 120, 40);
    assert!(text.contains("J ") && text.contains("stable (exact"), "{text}");
    let text = frame_with(&computed("b01-hbm"), &mut Screen::default(), 120, 40);
    assert!(text.contains("res "), "{text}");
}

#[test]
fn attractor_table_numbers_are_true() {
    let a = computed("b01-attractors");
    let list = a.attractors().unwrap();
    for (w, h) in SIZES.iter().skip(1) {
        let (buffer, _) = draw(&a, *w, *h);
        let cells = grid(&buffer);
        let text: Vec<String> = cells.iter().map(|r| r.iter().collect()).collect();
        for (k, at) in list.iter().enumerate() {
            let row = text.iter().find(|l| l.contains(&format!("│{} ", k + 1))).expect("the attractor's row");
            let after = row.split(&format!("│{} ", k + 1)).nth(1).unwrap();
            // Up to the popup's right border.
            let tokens: Vec<&str> = after.split('│').next().unwrap().split_whitespace().collect();
            check_number(tokens[0], at.steady.amplitude, &format!("{w}x{h} attractor {k} A"));
            assert_eq!(tokens[1], at.steady.period.map_or("none".into(), |p| p.to_string()));
            check_number(tokens.last().unwrap(), at.share, &format!("{w}x{h} attractor {k} share"));
        }
    }
}

/// A readout number never loses digits for want of room on its line: at every width it reads
/// as it does with the whole line to itself (0.71875 is `0.7188`, never `1`); it moves to a
/// line of its own instead.
#[test]
fn readout_numbers_keep_their_digits_at_every_width() {
    use super::super::render::readout::{groups, lines, Value};
    use super::super::render::text::width;
    // free_play's chaotic set has imp+ 0.875 and imp- 0.71875.
    for name in ["free_play-poincare", "b01-exact", "b01-ritz", "b01-hbm", "clutch-gear", "b01-compare-0.85"] {
        let a = computed(name);
        for room in 24..=200 {
            let text = lines(&a, room);
            for item in groups(&a).into_iter().flatten().filter(|i| !i.label.is_empty()) {
                let Value::Number(x) = item.value else { continue };
                let label = format!("{} ", item.label);
                let found = text.iter().find_map(|row| {
                    let at = row.match_indices(&label).find(|(i, _)| *i == 0 || row[..*i].ends_with(' '))?.0;
                    row[at + label.len()..].split_whitespace().next().map(str::to_string)
                });
                let Some(token) = found else { continue };
                let whole = super::super::render::number::fit(x, 8.min(room.saturating_sub(width(&label)))).unwrap();
                assert_eq!(token, whole, "{name} at {room}: {} {x}", item.label);
            }
        }
    }
}

/// A w typed beyond the sweep range moves the cursor, not the scale: the response keeps the
/// chart's width, and the legend says the cursor is off it.
#[test]
fn a_cursor_beyond_the_sweep_keeps_the_scale() {
    use super::{focus_on, type_text};
    let mut a = computed("b01-exact");
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "10");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().omega, 10.0);
    for (w, h) in [(80, 24), (120, 40)] {
        let (buffer, screen) = draw(&a, w, h);
        let frame = screen.plots.iter().find(|p| p.name == "frequency").expect("the frequency chart");
        assert!(frame.x[1] < 2.0, "{w}x{h}: the x axis reaches {}", frame.x[1]);
        let text: String = grid(&buffer).into_iter().map(|r| r.into_iter().collect::<String>() + "\n").collect();
        assert!(text.contains("ω = 10 → off scale"), "{w}x{h}:\n{text}");
    }
}
