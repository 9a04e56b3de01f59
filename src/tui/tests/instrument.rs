//! Key-driven tests of the view as an instrument: the initial state, the attractor finder,
//! the lists of the model (harmonics, stages, terms), the clearance and mesh choices, w moved
//! to folds and jumps, work asked only when needed, presets that carry their method, the
//! mouse on tabs, charts and the w bar.

use super::super::app::{Popup, View};
use super::super::fixtures::Fixture;
use super::super::jobs::Lane;
use super::super::render::Screen;
use super::views::{computed, set};
use super::{app, app_in, focus_on, frame, frame_with, press, settle, type_text};
use backlash::model::{MeshStiffness, Side};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

#[test]
fn work_is_asked_only_when_needed() {
    let mut a = computed("b01-exact");
    assert!(a.needs().is_empty());
    // w alone: the point result, never the sweep.
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    assert_eq!(a.needs(), [Lane::Point]);
    // While the lane works, the last result stays, marked as not current.
    let _ = a.jobs();
    assert!(!a.main_is_current() && a.main_result().is_some());
    let text = frame(&a, 120, 40);
    assert!(text.contains("updating…"), "{text}");
    press(&mut a, KeyCode::Left);
    let _ = a.jobs();
    assert!(a.needs().is_empty() && a.main_is_current(), "back where it was: held");
    // A step at a bound changes nothing and asks nothing.
    focus_on(&mut a, "C");
    for _ in 0..12 {
        press(&mut a, KeyCode::Left);
    }
    assert_eq!(a.model().damping, 0.0);
    let _ = a.jobs();
    press(&mut a, KeyCode::Left);
    assert!(a.needs().is_empty(), "a key at its bound asks nothing");
    assert!(a.status().message.as_deref().unwrap_or_default().contains("stays within"));
    // Switching methods and back finds the response in the cache.
    let mut b = computed("b01-exact");
    b.select_method(1);
    assert_eq!(b.needs(), [Lane::Point, Lane::Curve]);
    settle(&mut b);
    b.select_method(0);
    assert!(b.needs().is_empty(), "exact's point and sweep are held: {:?}", b.needs());
    assert!(b.curve().is_some_and(|c| c.response.is_some()));
}

#[test]
fn initial_state_sliders_move_the_start_and_only_the_point_result() {
    let mut a = computed("b01-exact");
    assert_eq!(a.initial(), [0.0, 0.0]);
    set(&mut a, "d0", "0.4");
    set(&mut a, "v0", "-0.1");
    assert_eq!(a.initial(), [0.4, -0.1]);
    assert_eq!(a.needs(), [Lane::Point], "the sweep starts from rest whatever the initial state");
    settle(&mut a);
    let steady = &a.main_result().unwrap().steady;
    assert!((steady.amplitude - 0.431).abs() < 1e-3, "the large orbit: {}", steady.amplitude);
    let text = frame(&a, 120, 40);
    assert!(text.contains("from (0.4, -0.1)"), "{text}");
    press(&mut a, KeyCode::Char('0'));
    assert_eq!(a.initial(), [0.0, 0.0], "0 starts from rest again");
}

#[test]
fn attractor_finder_finds_both_orbits_and_shows_the_chosen_one() {
    let mut a = app("table1_b01");
    settle(&mut a);
    press(&mut a, KeyCode::Char('f'));
    assert!(matches!(a.popup(), Some(Popup::Attractors { .. })));
    assert!(a.needs().contains(&Lane::Attractors));
    settle(&mut a);
    let list = a.attractors().expect("the search ran");
    let mut amplitudes: Vec<f64> = list.iter().map(|x| x.steady.amplitude).collect();
    amplitudes.sort_by(f64::total_cmp);
    assert_eq!(amplitudes.len(), 2, "{amplitudes:?}");
    assert!((amplitudes[0] - 0.0632).abs() < 1e-3 && (amplitudes[1] - 0.431).abs() < 1e-3, "{amplitudes:?}");
    let shares: f64 = list.iter().map(|x| x.share).sum();
    assert!((shares - 1.0).abs() < 1e-12);
    // The frequency-response chart marks both at w.
    let mut screen = Screen::default();
    let text = frame_with(&a, &mut screen, 120, 40);
    assert!(text.contains("Attractors at ω = 0.85"), "{text}");
    // Choosing the second puts the view on it.
    press(&mut a, KeyCode::Down);
    let second = a.attractors().unwrap()[1].clone();
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.popup(), None);
    assert_eq!(a.initial(), second.start);
    settle(&mut a);
    let shown = a.main_result().unwrap().steady.amplitude;
    assert!((shown - second.steady.amplitude).abs() < 1e-6, "{shown} vs {}", second.steady.amplitude);
    let marks = frame(&a, 120, 40);
    assert!(marks.contains('●'), "both attractors marked on A(ω):\n{marks}");
    // A new w: the marks are not for it.
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    assert!(a.attractors().is_none());
}

#[test]
fn the_attractor_search_is_cancelled_by_esc() {
    let mut a = app("table1_b01");
    press(&mut a, KeyCode::Char('f'));
    let jobs = a.jobs();
    assert!(jobs.iter().any(|j| j.lane == Lane::Attractors && j.request.is_some()));
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.popup(), None);
    let stop = a.jobs();
    let job = stop.iter().find(|j| j.lane == Lane::Attractors).expect("a stop for the attractor lane");
    assert!(job.request.is_none(), "Esc stops the search");
}

#[test]
fn harmonics_stages_and_terms_are_added_and_removed() {
    let mut a = app("engine_i4");
    assert_eq!(a.model().harmonics.iter().map(|h| h.order).collect::<Vec<_>>(), [2, 4, 6]);
    // The 6w order is a row like the others; the spectrum reaches past it.
    focus_on(&mut a, "Fp6");
    press(&mut a, KeyCode::Char('-'));
    assert_eq!(a.model().harmonics.len(), 2);
    assert!(!a.sliders().iter().any(|s| s.symbol == "Fp6"));
    focus_on(&mut a, "Fp2");
    press(&mut a, KeyCode::Char('+'));
    assert!(matches!(a.popup(), Some(Popup::Add { .. })));
    type_text(&mut a, "6:0.005:-1.1");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().harmonics.iter().map(|h| h.order).collect::<Vec<_>>(), [2, 4, 6]);
    assert_eq!(a.model().harmonics[2].phase, -1.1);
    // An order that is there already, and nonsense, are refused with a message.
    press(&mut a, KeyCode::Char('+'));
    type_text(&mut a, "4:0.1");
    press(&mut a, KeyCode::Enter);
    assert!(a.status().message.as_deref().unwrap().contains("there already"));
    press(&mut a, KeyCode::Char('+'));
    type_text(&mut a, "six");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().harmonics.len(), 3);
    settle(&mut a);
    let text = frame(&a, 120, 40);
    assert!(text.contains("7ω") || text.contains("8ω"), "the spectrum axis reaches past 6ω:\n{text}");
    // A stage: typed at its add row, checked against its clearance.
    focus_on(&mut a, "+");
    while a.sliders()[a.focus()].name != "add a stage" {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "drive:0.05:2");
    press(&mut a, KeyCode::Enter);
    assert!(a.model().stages.is_empty(), "inside the clearance: refused");
    assert!(a.status().message.as_deref().unwrap().contains("stages[0].at"));
    press(&mut a, KeyCode::Char('+'));
    type_text(&mut a, "back:0.3:3");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().stages.len(), 1);
    assert_eq!(a.model().stages[0].side, Side::Back);
    focus_on(&mut a, "ks1");
    press(&mut a, KeyCode::Right);
    assert!((a.model().stages[0].stiffness - 3.01).abs() < 1e-12);
    press(&mut a, KeyCode::Delete);
    assert!(a.model().stages.is_empty());
    // A transmission-error term brings z.
    assert!(!a.sliders().iter().any(|s| s.symbol == "z"));
    while a.sliders()[a.focus()].name != "add an e(t) term" {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Char('+'));
    type_text(&mut a, "1:0.02");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().transmission_error.len(), 1);
    assert!(a.sliders().iter().any(|s| s.symbol == "z") && a.sliders().iter().any(|s| s.symbol == "e1"));
}

#[test]
fn clearance_and_mesh_choices_show_only_what_applies() {
    let mut a = app("table1_b01");
    let has = |a: &super::super::app::App, symbol: &str| a.sliders().iter().any(|s| s.symbol == symbol);
    assert!(has(&a, "b") && !has(&a, "b+") && !has(&a, "eps"));
    focus_on(&mut a, "b±");
    press(&mut a, KeyCode::Right);
    assert!(!has(&a, "b") && has(&a, "b+") && has(&a, "b-"));
    set(&mut a, "b+", "0.2");
    assert_eq!((a.model().drive_clearance, a.model().back_clearance), (0.2, 0.1));
    focus_on(&mut a, "b±");
    press(&mut a, KeyCode::Left);
    assert!(has(&a, "b"));
    assert_eq!((a.model().drive_clearance, a.model().back_clearance), (0.2, 0.2));
    focus_on(&mut a, "k(t)");
    press(&mut a, KeyCode::Right);
    assert!(matches!(a.model().mesh, MeshStiffness::Fourier(_)) && has(&a, "κ1") && has(&a, "z"));
    press(&mut a, KeyCode::Right);
    assert!(matches!(a.model().mesh, MeshStiffness::Rectangular { .. }) && has(&a, "eps") && has(&a, "r"));
    set(&mut a, "eps", "1.6");
    assert_eq!(a.model().get("contact_ratio").unwrap(), 1.6);
    focus_on(&mut a, "k(t)");
    press(&mut a, KeyCode::Right);
    assert_eq!(a.model().mesh, MeshStiffness::Constant);
    assert!(!has(&a, "eps") && !has(&a, "z"));
}

#[test]
fn brackets_move_w_to_folds_and_jumps() {
    let mut a = computed("b01-exact");
    let marks = a.landmarks();
    assert!(!marks.is_empty());
    let w = a.model().omega;
    press(&mut a, KeyCode::Char(']'));
    let next = marks.iter().find(|m| m.omega > w).unwrap().omega;
    assert_eq!(a.model().omega, next);
    assert_eq!(a.needs(), [Lane::Point], "w moved: the sweep stays");
    press(&mut a, KeyCode::Char('['));
    assert!(a.model().omega < next);
    settle(&mut a);
    let text = frame(&a, 120, 40);
    assert!(text.contains("jumps") && text.contains("folds"), "{text}");
}

/// Issue 29: on a fresh machine the user's preset folder does not exist yet: the first save
/// makes it and says where; an error of a save that failed is cleared by one that works.
#[test]
fn the_first_save_makes_the_preset_folder_and_clears_an_old_error() {
    let root = std::env::temp_dir().join(format!("backlash-fresh-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let dir = root.join("config").join("backlash").join("presets");
    let mut a = app_in("table1_b01", dir.clone(), std::env::temp_dir());
    let save = |a: &mut super::super::app::App, name: &str| {
        press(a, KeyCode::Char('s'));
        type_text(a, name);
        press(a, KeyCode::Enter);
    };
    save(&mut a, "first");
    assert!(dir.join("first.toml").is_file());
    let said = a.status().message.clone().unwrap_or_default();
    assert!(said.starts_with("saved") && said.contains("made the folder"), "{said}");
    assert!(a.status().error.is_none());
    // A folder where the file would go: that save fails, the next one clears its error.
    std::fs::create_dir_all(dir.join("taken.toml")).unwrap();
    save(&mut a, "taken");
    if a.popup() == Some(&Popup::Overwrite { name: "taken".into() }) {
        press(&mut a, KeyCode::Char('y'));
    }
    assert!(a.status().error.as_deref().is_some_and(|e| e.contains("folder")), "{:?}", a.status());
    save(&mut a, "second");
    assert!(dir.join("second.toml").is_file());
    assert!(a.status().error.is_none(), "{:?}", a.status());
    assert!(!a.status().message.clone().unwrap_or_default().contains("made the folder"));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn presets_carry_their_method_and_ask_before_overwriting() {
    let dir = std::env::temp_dir().join(format!("backlash-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = app_in("table1_b01", dir.clone(), std::env::temp_dir());
    press(&mut a, KeyCode::Char('4'));
    focus_on(&mut a, "·");
    while a.sliders()[a.focus()].name != "force" {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Right); // poly1
    let save = |a: &mut super::super::app::App| {
        press(a, KeyCode::Char('s'));
        type_text(a, "mine");
        press(a, KeyCode::Enter);
    };
    save(&mut a);
    assert!(dir.join("mine.toml").exists());
    save(&mut a);
    assert_eq!(a.popup(), Some(&Popup::Overwrite { name: "mine".into() }));
    press(&mut a, KeyCode::Char('n'));
    assert!(a.status().message.as_deref().unwrap().contains("kept"));
    save(&mut a);
    press(&mut a, KeyCode::Char('y'));
    assert!(a.status().message.as_deref().unwrap().starts_with("saved"));
    // Loading it selects Ritz with its force.
    let mut b = app_in("table1_b1", dir.clone(), std::env::temp_dir());
    press(&mut b, KeyCode::Char('p'));
    while !matches!(b.popup(), Some(Popup::Presets { selected }) if b.picker()[*selected].name == "mine") {
        press(&mut b, KeyCode::Down);
    }
    press(&mut b, KeyCode::Enter);
    assert_eq!(b.method(), 3);
    assert_eq!(b.method_settings().get("force").unwrap().to_string(), "poly1");
    assert_eq!(b.model().drive_clearance, 0.1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn views_toggle_with_their_keys() {
    let mut a = app("table1_b01");
    for (key, view) in [('c', View::Compare), ('x', View::Poincare), ('b', View::Bifurcation), ('g', View::Gear)] {
        press(&mut a, KeyCode::Char(key));
        assert_eq!(a.view(), view);
        press(&mut a, KeyCode::Char(key));
        assert_eq!(a.view(), View::Main);
    }
    press(&mut a, KeyCode::Char('x'));
    assert!(a.needs().contains(&Lane::Map));
    press(&mut a, KeyCode::Char('x'));
    let _ = a.jobs();
    assert!(!a.needs().contains(&Lane::Map), "the section is not wanted outside its view");
}

#[test]
fn mouse_on_tabs_charts_and_the_w_bar() {
    use ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
    let mut a = computed("b01-exact");
    let mut screen = Screen::default();
    frame_with(&a, &mut screen, 120, 40);
    let click = |kind, column, row| MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE };
    // A tab.
    let (tab, _) = screen.tabs[3];
    a.on_mouse(click(MouseEventKind::Down(MouseButton::Left), tab.x + 1, tab.y), &screen);
    assert_eq!(a.method(), 3);
    a.select_method(0);
    // The frequency response: a click sets w at its column.
    let plot = screen.plots.iter().find(|p| p.name == "frequency").unwrap().clone();
    let column = plot.data.x + plot.data.width / 3;
    a.on_mouse(click(MouseEventKind::Down(MouseButton::Left), column, plot.data.y + 1), &screen);
    a.on_mouse(click(MouseEventKind::Up(MouseButton::Left), column, plot.data.y + 1), &screen);
    let want = plot.x_at(column - plot.data.x);
    assert!((a.model().omega - want).abs() < 1e-12, "{} vs {want}", a.model().omega);
    assert_eq!(super::super::render::plot::probe::column_of(&plot, a.model().omega), column as i64);
    // The w bar spans the sweep range: its ends are the sweep's.
    let rows = screen.panel_rows;
    let w_row = a.sliders().iter().position(|s| s.symbol == "ω").unwrap() - screen.panel_scroll;
    let (bar_start, bar_width) = super::super::layout::bar_columns(rows);
    let row = rows.y + w_row as u16;
    a.on_mouse(click(MouseEventKind::Down(MouseButton::Left), bar_start, row), &screen);
    assert_eq!(a.model().omega, a.sweep().from);
    a.on_mouse(click(MouseEventKind::Drag(MouseButton::Left), bar_start + bar_width - 1, row), &screen);
    assert_eq!(a.model().omega, a.sweep().to);
    a.on_key(KeyEvent::new(KeyCode::Char('q'), KeyModifiers::NONE));
    assert!(a.quitting());
}

#[test]
fn a_fixture_replays_only_into_its_own_jobs() {
    // Replayed into an app whose parameters differ, stored results are not taken for current.
    let mut a = app("table1_b01");
    set(&mut a, "ω", "0.9");
    Fixture::load("b01-exact").replay(&mut a);
    assert!(a.main_result().is_some(), "the point result comes under the app's own key");
    let stored = a.main_result().unwrap().steady.omega;
    assert_eq!(stored, 0.85, "it is the stored one: computed at 0.85");
}

/// Opening the compare view at inputs the main view has computed keeps the readout: the
/// selected method's orbit there is the one the comparison will show.
#[test]
fn the_readout_keeps_the_main_result_while_the_comparison_computes() {
    let mut a = computed("b01-exact");
    let amplitude = a.main_result().unwrap().steady.amplitude;
    press(&mut a, KeyCode::Char('c'));
    assert!(!a.comparison_is_current(), "the comparison is still to compute");
    let shown = a.shown_steady().unwrap().unwrap();
    assert_eq!(shown.amplitude, amplitude);
    assert!(a.shown_is_current());
    let text = frame(&a, 120, 40);
    assert!(!text.contains("updating…") && text.contains("Readout · Exact ─"), "{text}");
}
