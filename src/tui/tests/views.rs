//! Snapshots of every view and popup at 80x24 and 120x40, drawn from stored results (no
//! solver runs): `Fixture` replays what the lanes sent for each scenario.

use super::super::app::{App, Popup, View};
use super::super::fixtures::Fixture;
use super::super::layout::Screen;
use super::{app, app_in, focus_on, frame, frame_with, press, type_text};
use ratatui::crossterm::event::KeyCode;

/// The sizes every view is kept at: the usual SSH terminal and a roomy one.
pub const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

pub const METHODS: [&str; 5] = ["exact", "integration", "perturbation", "ritz", "hbm"];

/// Types `text` into the slider of `symbol`.
pub fn set(a: &mut App, symbol: &str, text: &str) {
    focus_on(a, symbol);
    press(a, KeyCode::Enter);
    type_text(a, text);
    press(a, KeyCode::Enter);
}

/// Each stored scenario: its fixture name and how the app gets to its parameters.
pub fn scenario(name: &str) -> App {
    let preset = match name.split('-').next() {
        Some("b1") => "table1_b1",
        Some("free_play") => "free_play",
        Some("clutch") => "clutch_damper_asymmetric",
        Some("ks") => "kahraman_singh",
        _ => "table1_b01",
    };
    let mut a = app(preset);
    if let Some(i) = METHODS.iter().position(|m| name == format!("b01-{m}")) {
        a.select_method(i);
    }
    if let Some(omega) = name.strip_prefix("b01-compare-") {
        press(&mut a, KeyCode::Char('c'));
        set(&mut a, "ω", omega);
    }
    match name {
        "b1-perturbation-unforced" => {
            a.select_method(2); // perturbation needs an excitation
            set(&mut a, "Fp1", "0");
        }
        "b01-attractors" => press(&mut a, KeyCode::Char('f')),
        // One chaotic set, measured from rest by the readout and from a grid start by the finder.
        "free_play-chaos" => {
            set(&mut a, "ω", "1.0432");
            press(&mut a, KeyCode::Char('f'));
        }
        // A start in the basin of the large orbit (`steady --all` lists both).
        "b01-large-orbit" => set(&mut a, "d0", "0.4"),
        "b01-large-orbit-ritz" => {
            a.select_method(3);
            set(&mut a, "d0", "0.4");
        }
        "free_play-poincare" => {
            set(&mut a, "ω", "1");
            press(&mut a, KeyCode::Char('x'));
        }
        "b01-bifurcation" => press(&mut a, KeyCode::Char('b')),
        "clutch-gear" => press(&mut a, KeyCode::Char('g')),
        "ks-compare" => press(&mut a, KeyCode::Char('c')),
        // The exact branch in the frequency chart, in the hysteresis interval.
        "b01-branch" => {
            set(&mut a, "ω", "0.8");
            press(&mut a, KeyCode::Char('w'));
        }
        // The rattle map over w and the mean force, on a grid small enough to store.
        "free_play-map" => {
            focus_on(&mut a, "Fm");
            press(&mut a, KeyCode::Char('m'));
            press(&mut a, KeyCode::Char('='));
            a.on_key(ratatui::crossterm::event::KeyEvent::new(
                KeyCode::Char('u'),
                ratatui::crossterm::event::KeyModifiers::CONTROL,
            ));
            type_text(&mut a, "omega=0.3:2:36 mean_force=0:0.01:16");
            press(&mut a, KeyCode::Enter);
        }
        _ => {}
    }
    a
}

pub const SCENARIOS: [&str; 18] = [
    "b01-exact",
    "b01-integration",
    "b01-perturbation",
    "b01-ritz",
    "b01-hbm",
    "b01-compare-0.7",
    "b01-compare-0.85",
    "b1-perturbation-unforced",
    "b01-attractors",
    "b01-large-orbit",
    "b01-large-orbit-ritz",
    "free_play-poincare",
    "b01-bifurcation",
    "clutch-gear",
    "ks-compare",
    "free_play-map",
    "b01-branch",
    "free_play-chaos",
];

/// A scenario with its stored results in.
pub fn computed(name: &str) -> App {
    let mut a = scenario(name);
    Fixture::load(name).replay(&mut a);
    a.blank_timings();
    a
}

/// Writes the fixtures from the solvers (a minute or two); run after a library change that
/// should show: `cargo test --profile ci write_fixtures -- --ignored` (`FIXTURES=free_play-map`
/// for one).
#[test]
#[ignore = "writes the fixtures from the solvers (a minute or two): run by hand after a library change"]
fn write_fixtures() {
    // FIXTURES=a,b writes only those.
    let only = std::env::var("FIXTURES").ok();
    let wanted = |name: &str| only.as_deref().is_none_or(|o| o.split(',').any(|w| w == name));
    for name in SCENARIOS.into_iter().filter(|n| wanted(n)) {
        let clock = std::time::Instant::now();
        let mut a = scenario(name);
        Fixture::compute(&mut a).save(name);
        eprintln!("{name}: {:.1} s", clock.elapsed().as_secs_f64());
    }
}

/// Every view is snapshotted at the four sizes the view is built for.
fn snapshot(name: &str, a: &App) {
    for (w, h) in super::truth::SIZES {
        insta::assert_snapshot!(format!("{name}_{w}x{h}"), frame(a, w, h));
    }
}

#[test]
fn main_view_for_each_method() {
    for m in METHODS {
        snapshot(&format!("main_{m}"), &computed(&format!("b01-{m}")));
    }
}

#[test]
fn compare_view() {
    let a = computed("b01-compare-0.7");
    assert_eq!(a.view(), View::Compare);
    assert_eq!(a.model().omega, 0.7);
    snapshot("compare", &a);
}

/// Issue 29: the points no exact orbit is near are drawn as `✗` at every size, never over a
/// curve's cells where the chart is small (there they go only where nothing else is drawn).
#[test]
fn the_compare_chart_draws_its_non_orbits_at_every_size() {
    let a = computed("b01-compare-0.7");
    let mut charts = 0;
    for (w, h) in [(60, 20), (80, 24), (120, 40), (200, 60)] {
        let mut screen = Screen::default();
        let text = frame_with(&a, &mut screen, w, h);
        // 60x20 keeps the table and the orbits only.
        let Some(plot) = screen.plots.iter().find(|p| p.name == "responses") else { continue };
        charts += 1;
        let lines: Vec<Vec<char>> = text.lines().map(|l| l.chars().collect()).collect();
        let data = plot.data;
        let crosses = (data.y..data.y + data.height)
            .flat_map(|row| (data.x..data.x + data.width).map(move |col| (row, col)))
            .filter(|&(row, col)| lines[row as usize].get(col as usize) == Some(&'✗'))
            .count();
        assert!(crosses > 0, "{w}x{h}: no ✗ in the chart\n{text}");
    }
    assert!(charts >= 3, "the chart is drawn from 80x24 on");
}

/// Issue 29: at 80x24 the readout shows every one of its lines (free_play's chaotic set lost
/// imp+, imp-, in gap, v imp, max and min; the parameters scroll instead).
#[test]
fn every_readout_line_shows_at_80x24() {
    for name in ["free_play-chaos", "b01-exact", "b01-hbm", "clutch-gear"] {
        let mut a = computed(name);
        if a.popup().is_some() {
            press(&mut a, KeyCode::Esc);
        }
        let mut screen = Screen::default();
        let text = frame_with(&a, &mut screen, 80, 24);
        let lines = super::super::render::readout::lines(&a, screen.readout.width as usize);
        assert!(lines.len() >= 6, "{name}: {lines:?}");
        for line in &lines {
            assert!(text.contains(line.trim_end()), "{name}: `{line}` is not shown\n{text}");
        }
    }
}

/// Issue 29: a method refused at w keeps its numbers over the range in the export (missed,
/// extra, non-orbits, verified, rows, distances), as the command line gives them.
#[test]
fn the_compare_export_keeps_a_refused_methods_range_numbers() {
    let a = computed("b01-compare-0.7");
    let files = super::super::export::files(&a).unwrap();
    let (_, _, table) = files.iter().find(|(_, _, body)| body.starts_with("method,amplitude")).expect("the table");
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let row = |name: &str| -> Vec<String> {
        let line = table.lines().find(|l| l.starts_with(&format!("{name},"))).unwrap();
        let (fields, _) = line.split_once(",\"").unwrap_or((line, ""));
        fields.split(',').map(str::to_string).collect()
    };
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let perturbation = row("perturbation");
    assert!(a.comparison().unwrap().iter().any(|c| c.method == "perturbation" && c.steady.is_err()));
    for key in ["missed", "non_orbits", "verified", "rows"] {
        assert!(!perturbation[column(key)].is_empty(), "perturbation's {key} is empty: {table}");
    }
    let ritz = row("ritz");
    assert_eq!(ritz.len(), header.len(), "{table}");
    assert!(!ritz[column("distance_worst")].is_empty(), "{table}");
}

#[test]
fn compare_view_says_which_methods_apply() {
    let a = computed("ks-compare");
    let rows = a.comparison().unwrap();
    let perturbation = rows.iter().find(|c| c.method == "perturbation").unwrap();
    let why = perturbation.steady.as_ref().unwrap_err();
    assert!(why.contains("perturbation"), "{why}");
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        assert!(text.contains("n/a"), "{w}x{h}: the legend marks the method that does not apply\n{text}");
    }
    snapshot("compare_unsupported", &a);
}

#[test]
fn attractor_finder_popup() {
    let a = computed("b01-attractors");
    assert!(matches!(a.popup(), Some(Popup::Attractors { .. })));
    assert_eq!(a.attractors().map(<[_]>::len), Some(2), "both orbits of Table 1 at w = 0.85");
    snapshot("attractors", &a);
}

#[test]
fn finder_and_readout_say_which_window_and_start_a_chaotic_set_is_measured_over() {
    let a = computed("free_play-chaos");
    let list = a.attractors().unwrap();
    assert_eq!(list.len(), 1, "one chaotic set");
    let (finder, readout) = (&list[0].steady, &a.main_result().unwrap().steady);
    assert!(finder.period.is_none() && readout.period.is_none());
    // The same set from two starts: its extremes over 1024 periods differ (0.4 % here), so
    // each number must say which start and window it is measured over.
    let gap = (finder.amplitude - readout.amplitude).abs() / readout.amplitude;
    assert!(gap > 1e-6, "{} vs {}", finder.amplitude, readout.amplitude);
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        assert!(text.contains("no period: A over 1024 T from its own start"), "{w}x{h}: the finder\n{text}");
    }
    // The readout says it too, where the finder's popup does not cover it (at 80x24 the
    // readout has every line, so the popup sits over its upper part).
    let mut closed = computed("free_play-chaos");
    press(&mut closed, KeyCode::Esc);
    for (w, h) in SIZES {
        let text = frame(&closed, w, h);
        assert!(text.contains("A over 1024 T from this start"), "{w}x{h}: the readout\n{text}");
    }
    // The key of the marks is wrapped, never cut.
    for (w, h) in [(60, 20), (80, 24), (200, 60)] {
        let text = frame(&a, w, h);
        assert!(text.contains("neutral") && !text.contains("no…"), "{w}x{h}: the marks' key\n{text}");
    }
    snapshot("chaos_attractors", &a);
}

#[test]
fn non_orbits_beyond_the_frequency_scale_are_counted_on_the_chart() {
    // Ritz on table1_b01 climbs past the upper fold where no exact orbit is; its orbits set
    // the scale and the chart counts the marks above it.
    let a = computed("b01-ritz");
    let points = a.curve().unwrap().points;
    let marks = backlash::response::non_orbits(points);
    for (w, h) in SIZES {
        let mut screen = super::super::render::Screen::default();
        let text = super::frame_with(&a, &mut screen, w, h);
        let chart = screen.plots.iter().find(|p| p.name == "frequency").expect("the frequency chart");
        let beyond = marks.iter().filter(|p| p.0 >= chart.x[0] && p.0 <= chart.x[1] && p.1 > chart.y[1]).count();
        assert!(beyond > 0 && chart.y[1] < 1.0, "{w}x{h}: y up to {}", chart.y[1]);
        assert!(text.contains(&format!("✗ {beyond} off scale")), "{w}x{h}: {beyond} beyond\n{text}");
    }
}

#[test]
fn the_large_orbit_from_its_basin() {
    let a = computed("b01-large-orbit");
    let steady = &a.main_result().unwrap().steady;
    assert!((steady.amplitude - 0.431).abs() < 1e-3, "{}", steady.amplitude);
    snapshot("large_orbit", &a);
    // Ritz, started at the exact orbit from there, shows the same branch and says so.
    let ritz = computed("b01-large-orbit-ritz");
    let steady = &ritz.main_result().unwrap().steady;
    assert!((steady.amplitude - 0.431).abs() < 5e-3, "{}", steady.amplitude);
    let text = frame(&ritz, 120, 40);
    assert!(text.contains("stable (exact") && text.contains("near exact from (0.4, 0)"), "{text}");
    snapshot("large_orbit_ritz", &ritz);
}

#[test]
fn poincare_view() {
    let a = computed("free_play-poincare");
    assert_eq!(a.section().map(|(p, done)| (p.len(), done)), Some((4000, true)));
    snapshot("poincare", &a);
}

#[test]
fn bifurcation_view() {
    let a = computed("b01-bifurcation");
    assert!(a.diagram().is_some_and(|(c, done)| c.len() == 80 && done));
    snapshot("bifurcation", &a);
}

#[test]
fn gear_view_with_stages_and_asymmetry() {
    let a = computed("clutch-gear");
    let text = frame(&a, 120, 40);
    for part in ["Restoring function fs(u)", "Mesh stiffness k(t)", "Transmission error e(t)", "b+", "b-", "s1"] {
        assert!(text.contains(part), "{part}:\n{text}");
    }
    snapshot("gear", &a);
}

#[test]
fn add_and_overwrite_popups() {
    let dir = std::env::temp_dir().join(format!("backlash-popups-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = app_in("table1_b01", dir.clone(), std::env::temp_dir());
    Fixture::load("b01-exact").replay(&mut a);
    a.blank_timings();
    focus_on(&mut a, "Fp1");
    press(&mut a, KeyCode::Char('+'));
    type_text(&mut a, "6:0.005");
    snapshot("add_popup", &a);
    press(&mut a, KeyCode::Esc);
    std::fs::write(dir.join("mine.toml"), "").unwrap();
    press(&mut a, KeyCode::Char('s'));
    type_text(&mut a, "mine");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.popup(), Some(&Popup::Overwrite { name: "mine".into() }));
    snapshot("overwrite_popup", &a);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn help_popup_lists_the_keymap_and_esc_never_quits() {
    let mut a = computed("b01-exact");
    press(&mut a, KeyCode::Char('?'));
    assert_eq!(a.popup(), Some(&Popup::Help { scroll: 0 }));
    // Where the screen is short the list scrolls; scrolled through, every key is there.
    for (w, h) in SIZES {
        let mut seen = String::new();
        for _ in 0..40 {
            seen.push_str(&frame(&a, w, h));
            press(&mut a, KeyCode::Down);
        }
        for b in super::super::keymap::MAIN {
            let first = b.words.split(' ').next().unwrap_or_default();
            assert!(seen.contains(b.keys) && seen.contains(first), "{w}x{h}: help lacks `{}`", b.words);
        }
        for _ in 0..40 {
            press(&mut a, KeyCode::Up);
        }
    }
    snapshot("help", &a);
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.popup(), None);
    press(&mut a, KeyCode::Esc);
    assert!(!a.quitting(), "Esc with nothing open does not quit");
}

#[test]
fn preset_picker_lists_broken_files_with_their_error() {
    // A fixed-width name: the row is cut at a width that depends on the path length.
    let dir = std::env::temp_dir().join(format!("backlash-picker-{:010}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("broken.toml"), "name = \"x\"\ndescription = \"y\"\n[model]\ninertia = -1.0\n").unwrap();
    let mut a = app_in("table1_b01", dir.clone(), std::env::temp_dir());
    Fixture::load("b01-exact").replay(&mut a);
    a.blank_timings();
    press(&mut a, KeyCode::Char('p'));
    for (w, h) in SIZES {
        let text = frame(&a, w, h).replace(&dir.display().to_string(), "<dir>");
        insta::assert_snapshot!(format!("presets_{w}x{h}"), text);
    }
    std::fs::remove_dir_all(&dir).unwrap();
    // Loading a built-in from the picker.
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.preset().name, "table1_b01");
    assert_eq!(a.model().drive_clearance, 0.1);
}

#[test]
fn an_error_is_shown_not_swallowed() {
    let mut a = computed("b1-perturbation-unforced");
    assert_eq!(a.model().harmonics[0].amplitude, 0.0);
    let error = a.status().error.clone().unwrap_or_default();
    assert!(error.contains("needs an excitation"), "{error}");
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        // The box shows the whole message, wrapped at words.
        let shown: String = text.lines().filter(|l| l.contains('│')).collect::<Vec<_>>().join(" ");
        assert!(error.split(' ').all(|word| shown.contains(word)), "{w}x{h}: {error}\n{text}");
    }
    snapshot("error", &a);
    press(&mut a, KeyCode::Esc);
    assert!(a.status().error.is_none(), "Esc closes the error box");
    assert!(!a.quitting());
}

#[test]
fn tiny_terminal_says_so() {
    insta::assert_snapshot!("tiny", frame(&computed("b01-exact"), 40, 10));
}
