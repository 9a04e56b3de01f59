//! Snapshot tests of each view (ratatui TestBackend + insta) and tests that drive the app
//! with key events.

use super::app::{App, Popup, View};
use super::jobs::{Msg, Payload};
use super::{compute_now, render, theme};
use backlash::preset;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use std::time::Duration;

/// An app on a preset with the built-in themes only, no user folders: the same everywhere.
fn app(preset_name: &str) -> App {
    let (themes, _) = theme::load_all(None);
    let mut app = App::new(preset::load(preset_name).unwrap(), themes, 0);
    app.user_presets = Some("/home/user/.config/backlash/presets".into());
    app
}

/// Computes, then blanks the timings so frames do not depend on the machine's speed.
fn settle(app: &mut App) {
    compute_now(app);
    if let Some((_, took)) = &mut app.status.ran {
        *took = Duration::ZERO;
    }
    if let Some(rows) = &mut app.compare {
        rows.iter_mut().for_each(|r| r.seconds = 0.0);
    }
}

fn frame(app: &App, width: u16, height: u16) -> String {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| render::draw(f, app)).unwrap();
    render::buffer_text(terminal.backend().buffer())
}

fn press(app: &mut App, code: KeyCode) {
    app.on_key(KeyEvent::new(code, KeyModifiers::NONE));
}

fn focus_on(app: &mut App, symbol: &str) {
    let target = app.sliders.iter().position(|s| s.symbol == symbol).unwrap();
    while app.focus != target {
        press(app, KeyCode::Down);
    }
}

#[test]
fn main_view_for_each_method() {
    for (i, name) in ["exact", "integration", "perturbation", "ritz", "hbm"].iter().enumerate() {
        let mut a = app("table1_b01");
        a.select_method(i);
        settle(&mut a);
        insta::assert_snapshot!(format!("main_{name}"), frame(&a, 120, 40));
    }
}

#[test]
fn compare_view() {
    let mut a = app("table1_b01");
    press(&mut a, KeyCode::Char('c'));
    assert_eq!(a.view, View::Compare);
    settle(&mut a);
    insta::assert_snapshot!("compare", frame(&a, 120, 40));
}

#[test]
fn help_popup() {
    let mut a = app("table1_b1");
    settle(&mut a);
    press(&mut a, KeyCode::Char('?'));
    assert_eq!(a.popup, Some(Popup::Help));
    insta::assert_snapshot!("help", frame(&a, 100, 30));
    press(&mut a, KeyCode::Esc);
    assert_eq!(a.popup, None);
    assert!(!a.quit, "Esc closes the popup first");
}

#[test]
fn preset_picker_lists_broken_files_with_their_error() {
    // A fixed-width name: the row is cut at a width that depends on the path length.
    let dir = std::env::temp_dir().join(format!("backlash-picker-{:010}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("broken.toml"), "name = \"x\"\ndescription = \"y\"\n[model]\ninertia = -1.0\n").unwrap();
    let mut a = app("table1_b1");
    a.user_presets = Some(dir.clone());
    settle(&mut a);
    press(&mut a, KeyCode::Char('p'));
    let text = frame(&a, 120, 40).replace(&dir.display().to_string(), "<dir>");
    std::fs::remove_dir_all(&dir).unwrap();
    insta::assert_snapshot!("presets", text);
    // Loading a built-in from the picker.
    press(&mut a, KeyCode::Down);
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.preset.name, "table1_b01");
    assert_eq!(a.model.half_backlash, 0.1);
    assert!(a.pending);
}

#[test]
fn an_error_is_shown_not_swallowed() {
    let mut a = app("table1_b1");
    a.select_method(2); // perturbation needs an excitation
    focus_on(&mut a, "Fp1");
    press(&mut a, KeyCode::Enter);
    for _ in 0..10 {
        press(&mut a, KeyCode::Backspace);
    }
    for c in "0".chars() {
        press(&mut a, KeyCode::Char(c));
    }
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model.harmonics[0].amplitude, 0.0);
    settle(&mut a);
    assert!(a.status.error.as_deref().unwrap_or("").contains("needs an excitation"));
    insta::assert_snapshot!("error", frame(&a, 100, 30));
}

#[test]
fn tiny_terminal_says_so() {
    let mut a = app("table1_b1");
    settle(&mut a);
    insta::assert_snapshot!("tiny", frame(&a, 40, 10));
}

#[test]
fn keys_change_a_slider_and_the_frame_follows() {
    let mut a = app("table1_b1");
    settle(&mut a);
    assert!(!a.pending);
    focus_on(&mut a, "b");
    press(&mut a, KeyCode::Right);
    assert!((a.model.half_backlash - 1.005).abs() < 1e-12);
    a.on_key(KeyEvent::new(KeyCode::Left, KeyModifiers::SHIFT));
    assert!((a.model.half_backlash - 0.955).abs() < 1e-12, "coarse step is 10 steps");
    assert!(a.pending, "a change asks for a new computation");
    settle(&mut a);
    let text = frame(&a, 120, 40);
    assert!(text.lines().any(|l| l.contains("half backlash") && l.contains("0.955")), "{text}");
}

#[test]
fn typed_values_are_range_checked() {
    let mut a = app("table1_b1");
    focus_on(&mut a, "α");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup, Some(Popup::Input { .. })));
    for _ in 0..10 {
        press(&mut a, KeyCode::Backspace);
    }
    for c in "99".chars() {
        press(&mut a, KeyCode::Char(c));
    }
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model.stiffness_ratio, 0.25, "out of range: not applied");
    assert!(a.status.message.as_deref().unwrap().contains("within"));
    press(&mut a, KeyCode::Enter);
    for _ in 0..10 {
        press(&mut a, KeyCode::Backspace);
    }
    for c in "0.5".chars() {
        press(&mut a, KeyCode::Char(c));
    }
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model.stiffness_ratio, 0.5);
    // Steps past the end stop at the end, with a message.
    focus_on(&mut a, "C");
    for _ in 0..30 {
        press(&mut a, KeyCode::Left);
    }
    assert_eq!(a.model.damping, 0.0);
    assert!(a.status.message.is_some());
}

#[test]
fn method_keys_switch_method_and_its_settings() {
    let mut a = app("table1_b1");
    press(&mut a, KeyCode::Char('4'));
    assert_eq!(a.method, 3);
    assert!(a.sliders.iter().any(|s| s.name == "minimizer"));
    focus_on(&mut a, "·");
    while a.sliders[a.focus].name != "force" {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Right);
    assert_eq!(a.method_settings().choice("force"), "poly1");
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.method, 4);
    let text = frame(&a, 120, 40);
    assert!(text.contains("Parameters · Harmonic balance"));
}

#[test]
fn theme_key_cycles_and_quit_keys_quit() {
    let mut a = app("table1_b1");
    let first = a.theme().name.clone();
    press(&mut a, KeyCode::Char('t'));
    assert_ne!(a.theme().name, first);
    for _ in 0..4 {
        press(&mut a, KeyCode::Char('t'));
    }
    assert_eq!(a.theme().name, first, "five themes cycle back");
    press(&mut a, KeyCode::Char('q'));
    assert!(a.quit);
    let mut b = app("table1_b1");
    press(&mut b, KeyCode::Char('?'));
    b.on_key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL));
    assert!(b.quit, "Ctrl-C quits even from a popup");
}

#[test]
fn a_stale_result_is_dropped() {
    let mut a = app("table1_b1");
    let old = a.job();
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    let new = a.job();
    assert!(new.generation > old.generation);
    let stale = Msg { generation: old.generation, payload: Payload::Failed("old".into()), elapsed: Duration::ZERO };
    assert!(!a.on_message(stale));
    assert!(a.status.error.is_none(), "a result for old parameters is never shown");
    let current = Msg { generation: new.generation, payload: Payload::Failed("new".into()), elapsed: Duration::ZERO };
    assert!(a.on_message(current));
    assert_eq!(a.status.error.as_deref(), Some("new"));
}

#[test]
fn the_worker_delivers_the_latest_request_only() {
    use std::sync::mpsc::channel;
    let (tx, rx) = channel();
    let tx = std::sync::Mutex::new(tx);
    let mut worker = super::jobs::Worker::spawn(move |m| {
        let _ = tx.lock().unwrap().send(m);
    });
    let mut a = app("table1_b01");
    let first = a.job();
    worker.submit(first);
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    let second = a.job();
    let latest = second.generation;
    worker.submit(second);
    // Apply everything until the sweep of the latest request is in.
    loop {
        let m = rx.recv_timeout(Duration::from_secs(60)).expect("the worker answers");
        let done = m.generation == latest && matches!(m.payload, Payload::Sweep(_));
        a.on_message(m);
        if done {
            break;
        }
    }
    assert!(
        (a.main.as_ref().unwrap().steady.omega - a.model.omega).abs() < 1e-15,
        "the shown result is for the current w"
    );
    assert!(a
        .sweep_points
        .iter()
        .all(|p| p.direction == backlash::sweep::Direction::Up || p.direction == backlash::sweep::Direction::Down));
}

/// A writer that counts the bytes the terminal backend sends.
#[derive(Clone, Default)]
pub struct Counter(pub std::sync::Arc<std::sync::atomic::AtomicUsize>);

impl std::io::Write for Counter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.fetch_add(buf.len(), std::sync::atomic::Ordering::Relaxed);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn few_bytes_are_written_per_slider_step() {
    use ratatui::backend::CrosstermBackend;
    use ratatui::layout::Rect;
    use ratatui::{TerminalOptions, Viewport};
    use std::sync::atomic::Ordering;
    let mut a = app("table1_b01");
    settle(&mut a);
    let counter = Counter::default();
    let size = Rect::new(0, 0, 200, 60);
    let mut terminal = Terminal::with_options(
        CrosstermBackend::new(counter.clone()),
        TerminalOptions { viewport: Viewport::Fixed(size) },
    )
    .unwrap();
    terminal.draw(|f| render::draw(f, &a)).unwrap();
    let full = counter.0.swap(0, Ordering::Relaxed);
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    settle(&mut a);
    terminal.draw(|f| render::draw(f, &a)).unwrap();
    let step = counter.0.load(Ordering::Relaxed);
    eprintln!("bytes: first full frame {full}, one slider step {step}");
    assert!(step < full, "only changed cells are written: {step} vs {full}");
}

#[test]
fn render_command_prints_a_frame() {
    let text = super::render_frame(Some("table1_b1"), "exact", "main", "100x30", Some("dark"), false).unwrap();
    assert_eq!(text.lines().count(), 30);
    assert!(text.contains("d(t) from rest"));
    let ansi = super::render_frame(Some("table1_b1"), "exact", "help", "100x30", Some("dark"), true).unwrap();
    assert!(ansi.contains("\u{1b}["));
    assert!(super::render_frame(None, "magic", "main", "100x30", None, false).unwrap_err().contains("unknown method"));
    assert!(super::render_frame(None, "exact", "main", "100by30", None, false).unwrap_err().contains("WxH"));
}

#[test]
fn mouse_clicks_focus_scrolls_and_drags_change_values() {
    use ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
    let mut a = app("table1_b1");
    settle(&mut a);
    frame(&a, 120, 40); // lays out the panel the mouse reads
    let rows = a.panel_rows.get();
    let mouse = |kind, column, row| MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE };
    let b_row = a.sliders.iter().position(|s| s.symbol == "b").unwrap() as u16;
    a.on_mouse(mouse(MouseEventKind::Down(MouseButton::Left), rows.x + 1, rows.y + b_row));
    a.on_mouse(mouse(MouseEventKind::Up(MouseButton::Left), rows.x + 1, rows.y + b_row));
    assert_eq!(a.sliders[a.focus].symbol, "b", "a click focuses the row");
    assert_eq!(a.model.half_backlash, 1.0, "a click on the name does not move the value");
    a.on_mouse(mouse(MouseEventKind::ScrollUp, rows.x + 1, rows.y + b_row));
    assert!((a.model.half_backlash - 1.005).abs() < 1e-12);
    // Dragging to the right end of the bar sets the maximum.
    let (bar_start, bar_width) = super::render::params_bar_columns(rows);
    a.on_mouse(mouse(MouseEventKind::Down(MouseButton::Left), bar_start, rows.y + b_row));
    assert_eq!(a.model.half_backlash, 0.0);
    a.on_mouse(mouse(MouseEventKind::Drag(MouseButton::Left), bar_start + bar_width - 1, rows.y + b_row));
    assert_eq!(a.model.half_backlash, 10.0);
}
