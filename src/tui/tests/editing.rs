//! Typing and reading: a pre-filled field is replaced by the first character typed, the
//! preset picker's Home and End, the whole message on `E`, a final failure shown as final,
//! and the terminal restored on every way out.

use super::super::app::{App, Popup};
use super::super::jobs::{Lane, Msg, Payload};
use super::{app, focus_on, frame, press};
use ratatui::crossterm::event::KeyCode;
use std::time::Duration;

#[test]
fn the_first_character_typed_replaces_a_pre_filled_value() {
    let mut a = app("table1_b01");
    focus_on(&mut a, "C");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup(), Some(Popup::Input { fresh: true, .. })));
    for c in "0.09".chars() {
        press(&mut a, KeyCode::Char(c));
    }
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().damping, 0.09, "{:?}", a.status().message);
    // Once typed into, the text is edited, not replaced.
    press(&mut a, KeyCode::Enter);
    press(&mut a, KeyCode::Backspace);
    assert!(matches!(a.popup(), Some(Popup::Input { text, .. }) if text.is_empty()), "⌫ clears the selection");
    for c in "0.1".chars() {
        press(&mut a, KeyCode::Char(c));
    }
    press(&mut a, KeyCode::Char('2'));
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().damping, 0.12);
}

#[test]
fn home_and_end_in_the_preset_picker() {
    let mut a = app("table1_b01");
    press(&mut a, KeyCode::Char('p'));
    let last = a.picker().len() - 1;
    press(&mut a, KeyCode::End);
    assert_eq!(a.popup(), Some(&Popup::Presets { selected: last }));
    press(&mut a, KeyCode::Home);
    assert_eq!(a.popup(), Some(&Popup::Presets { selected: 0 }));
}

#[test]
fn e_shows_the_whole_message_wrapped() {
    let mut a = app("table1_b01");
    let long = "the stage at u = 0.3 has a stiffness of 4 where only values from 0 to 2 are \
                allowed beyond the back clearance and any stage must begin outside the clearance";
    a.on_notice(long.into());
    press(&mut a, KeyCode::Down); // the status line moves on; the message is kept for E
    press(&mut a, KeyCode::Char('E'));
    assert!(matches!(a.popup(), Some(Popup::Message { .. })));
    for (w, h) in [(60, 20), (80, 24), (120, 40)] {
        let text = frame(&a, w, h);
        let words: Vec<&str> = text.split(['│', ' ', '\n']).filter(|t| !t.is_empty()).collect();
        for word in long.split(' ') {
            assert!(words.contains(&word), "{w}x{h}: `{word}` not shown\n{text}");
        }
    }
    press(&mut a, KeyCode::Esc);
    assert!(a.popup().is_none());
}

fn fail_point(a: &mut App, text: &str) {
    let jobs = a.jobs();
    let ticket = jobs.iter().find(|j| j.lane == Lane::Point).unwrap().ticket;
    a.on_message(Msg { lane: Lane::Point, ticket, payload: Payload::Failed(text.into()), elapsed: Duration::ZERO });
}

/// A failure for the current inputs is final: the readout shows it, not `updating…`.
#[test]
fn a_final_failure_is_not_updating() {
    let mut a = app("table1_b01");
    fail_point(&mut a, "perturbation: no solution at C = 0.3");
    assert!(a.shown_is_current());
    let text = frame(&a, 120, 40);
    let readout = text.lines().find(|l| l.contains("Readout")).unwrap();
    assert!(!readout.contains("updating"), "{readout}");
    assert!(text.contains("perturbation: no solution"), "{text}");
    // New inputs: updating again until their answer.
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    assert!(!a.shown_is_current());
}

#[test]
fn the_cursor_is_shown_again_on_the_way_out() {
    let mut out = Vec::new();
    super::super::restore_terminal(&mut out, true);
    let text = String::from_utf8_lossy(&out);
    assert!(text.contains("\u{1b}[?25h"), "cursor shown: {text:?}");
    assert!(text.contains("\u{1b}[?1000l"), "mouse capture off: {text:?}");
}

/// Save writes the initial state as `[initial]`, and loading the preset starts from it.
#[test]
fn a_saved_preset_keeps_the_initial_state() {
    let dir = std::env::temp_dir().join(format!("backlash-initial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = super::app_in("table1_b01", dir.join("presets"), dir.clone());
    std::fs::create_dir_all(dir.join("presets")).unwrap();
    super::views::set(&mut a, "d0", "0.05");
    super::views::set(&mut a, "v0", "-0.1");
    assert_eq!(a.initial(), [0.05, -0.1]);
    press(&mut a, KeyCode::Char('s'));
    super::type_text(&mut a, "started");
    press(&mut a, KeyCode::Enter);
    let path = dir.join("presets").join("started.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}: {:?}", a.status()));
    assert!(text.contains("[initial]"), "{text}");
    let preset = backlash::preset::load_file(&path).unwrap();
    press(&mut a, KeyCode::Char('0'));
    assert_eq!(a.initial(), [0.0, 0.0]);
    a.load_preset(preset);
    assert_eq!(a.initial(), [0.05, -0.1], "loading starts where it was saved");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Leaving the compare view while its sweeps run and coming back restarts none of them.
#[test]
fn re_entering_compare_keeps_its_sweeps_going() {
    let mut a = app("table1_b01");
    press(&mut a, KeyCode::Char('c'));
    let jobs = a.jobs();
    let sweeps = jobs.iter().find(|j| j.lane == Lane::Curve).expect("the sweeps are asked for");
    assert!(matches!(sweeps.request, Some(super::super::jobs::Request::Responses(_))));
    press(&mut a, KeyCode::Char('c'));
    assert!(a.jobs().iter().all(|j| j.lane != Lane::Curve), "back in main: the sweeps go on");
    press(&mut a, KeyCode::Char('c'));
    assert!(a.jobs().iter().all(|j| j.lane != Lane::Curve), "in compare again: nothing restarts");
    // Another parameter is other sweeps.
    press(&mut a, KeyCode::Char('c'));
    focus_on(&mut a, "C");
    press(&mut a, KeyCode::Right);
    assert!(a.jobs().iter().any(|j| j.lane == Lane::Curve));
}

/// With the lanes' own workers: the table's one-w rows arrive while every method's sweep is
/// still under way (each lane's parallel work has a pool of its own).
#[test]
fn the_compare_rows_do_not_wait_for_the_sweeps() {
    use super::super::jobs::{Lanes, Payload};
    use std::sync::mpsc::channel;
    let mut a = app("table1_b01");
    a.set_sweep(backlash::preset::SweepRange { from: 0.6, to: 1.1, points: 20000 });
    press(&mut a, KeyCode::Char('c'));
    let (tx, rx) = channel();
    let tx = std::sync::Arc::new(std::sync::Mutex::new(tx));
    let mut lanes = Lanes::spawn(move |m: Msg| {
        let _ = tx.lock().unwrap().send(m);
    })
    .unwrap();
    let jobs = a.jobs();
    // The sweeps first, and under way (both directions hold a thread each), then the rows.
    lanes.submit(jobs.iter().find(|j| j.lane == Lane::Curve).unwrap().clone());
    loop {
        let m = rx.recv_timeout(Duration::from_secs(60)).expect("the sweeps start");
        if matches!(m.payload, Payload::Progress(done, _) if done >= 2) {
            break;
        }
    }
    lanes.submit(jobs.iter().find(|j| j.lane == Lane::Point).unwrap().clone());
    // Both directions of the exact sweep hold a thread each to their end: rows that waited
    // for a free thread of a shared pool would come after half the sweep.
    let (mut responses, mut progress) = (0, (0, 1));
    loop {
        let m = rx.recv_timeout(Duration::from_secs(60)).expect("the lanes answer");
        match m.payload {
            Payload::Compare(..) => break,
            Payload::Response(..) => responses += 1,
            Payload::Progress(done, total) if m.lane == Lane::Curve => progress = (done, total.max(1)),
            _ => {}
        }
    }
    assert_eq!(responses, 0, "the rows came after {responses} of the 5 sweeps");
    assert!(progress.0 * 4 < progress.1, "the rows came after {}/{} of the first sweep", progress.0, progress.1);
    // Stop the sweeps.
    for job in a.jobs() {
        lanes.submit(job);
    }
    lanes.submit(super::super::jobs::Job { lane: Lane::Curve, ticket: u64::MAX, request: None });
}

/// Issue 29: a letter typed with no field open never resets unseen. `r` asks first: `n` keeps
/// the parameters, `y` resets them to the preset.
#[test]
fn reset_asks_first() {
    let mut a = app("table1_b1");
    focus_on(&mut a, "b");
    press(&mut a, KeyCode::Right);
    let changed = a.model().drive_clearance;
    assert!((changed - 1.005).abs() < 1e-12);
    press(&mut a, KeyCode::Char('r'));
    assert!(matches!(a.popup(), Some(Popup::ConfirmReset)));
    assert_eq!(a.model().drive_clearance, changed, "not yet");
    press(&mut a, KeyCode::Char('n'));
    assert!(a.popup().is_none());
    assert_eq!(a.model().drive_clearance, changed, "kept");
    press(&mut a, KeyCode::Char('r'));
    press(&mut a, KeyCode::Char('y'));
    assert!(a.popup().is_none());
    assert_eq!(a.model().drive_clearance, 1.0, "reset");
}
