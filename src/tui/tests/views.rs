//! Snapshots of every view at 80x24 and 120x40, drawn from stored results (no solver runs):
//! `Fixture` replays what the worker sent for each scenario.

use super::super::app::{App, Popup, View};
use super::super::fixtures::Fixture;
use super::{app, app_in, focus_on, frame, press, type_text};
use ratatui::crossterm::event::KeyCode;

/// The sizes every view is kept at: the usual SSH terminal and a roomy one.
pub const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

pub const METHODS: [&str; 5] = ["exact", "integration", "perturbation", "ritz", "hbm"];

/// Each stored scenario: its fixture name and how the app gets to its parameters.
pub fn scenario(name: &str) -> App {
    let mut a = app(if name.starts_with("b1-") { "table1_b1" } else { "table1_b01" });
    if let Some(i) = METHODS.iter().position(|m| name == format!("b01-{m}")) {
        a.select_method(i);
    }
    if let Some(omega) = name.strip_prefix("b01-compare-") {
        press(&mut a, KeyCode::Char('c'));
        focus_on(&mut a, "ω");
        press(&mut a, KeyCode::Enter);
        type_text(&mut a, omega);
        press(&mut a, KeyCode::Enter);
    }
    if name == "b1-perturbation-unforced" {
        a.select_method(2); // perturbation needs an excitation
        focus_on(&mut a, "Fp1");
        press(&mut a, KeyCode::Enter);
        type_text(&mut a, "0");
        press(&mut a, KeyCode::Enter);
    }
    a
}

pub const SCENARIOS: [&str; 8] = [
    "b01-exact",
    "b01-integration",
    "b01-perturbation",
    "b01-ritz",
    "b01-hbm",
    "b01-compare-0.7",
    "b01-compare-0.85",
    "b1-perturbation-unforced",
];

/// A scenario with its stored results in.
pub fn computed(name: &str) -> App {
    let mut a = scenario(name);
    Fixture::load(name).replay(&mut a);
    a
}

/// Writes the fixtures from the solvers (a minute); run after a library change that should
/// show: `cargo test --release write_fixtures -- --ignored`.
#[test]
#[ignore]
fn write_fixtures() {
    for name in SCENARIOS {
        let mut a = scenario(name);
        Fixture::compute(&mut a).save(name);
    }
}

fn snapshot(name: &str, a: &App) {
    for (w, h) in SIZES {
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

#[test]
fn help_popup_lists_the_keymap_and_esc_never_quits() {
    let mut a = computed("b01-exact");
    press(&mut a, KeyCode::Char('?'));
    assert_eq!(a.popup(), Some(&Popup::Help));
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        for b in super::super::keymap::MAIN {
            let first = b.words.split(' ').next().unwrap_or_default();
            assert!(text.contains(b.keys) && text.contains(first), "{w}x{h}: help lacks `{}`\n{text}", b.words);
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
    assert!(a.pending());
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
