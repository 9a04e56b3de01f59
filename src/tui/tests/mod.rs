//! Tests that drive the app with key events and the worker; the snapshots of every view
//! (from stored results, no solver) are in `views`, what the view prints is checked against
//! the results in `truth`.

mod branch;
mod editing;
mod instrument;
mod layers;
mod map;
mod map_jobs;
mod scales;
mod truth;
mod views;

use super::app::{App, Popup, Setup};
use super::jobs::{Lane, Msg, Payload};
use super::render::Screen;
use super::{compute_now, render, theme};
use backlash::preset::{self, SweepRange};
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use std::path::PathBuf;
use std::time::Duration;

/// An app on a preset with the built-in themes only and fixed folders: the same everywhere.
pub fn app_in(preset_name: &str, user_presets: PathBuf, export_dir: PathBuf) -> App {
    let (themes, _) = theme::load_all(None);
    let mut app = App::new(Setup {
        preset: preset::load(preset_name, None).unwrap(),
        themes,
        theme: 0,
        user_presets: Some(user_presets),
        export_dir,
        exporter: super::export::export,
    });
    // A short sweep keeps the tests fast; the charts look the same.
    let sweep = *app.sweep();
    app.set_sweep(SweepRange { points: 40, ..sweep });
    app
}

pub fn app(preset_name: &str) -> App {
    app_in(preset_name, "/home/user/.config/backlash/presets".into(), std::env::temp_dir())
}

/// The exact search with an eighth of its budget, a tenth of its Lyapunov windows and no
/// budget beyond: for tests of the view on presets with chaotic bands (free_play, spur_mesh),
/// which would otherwise cost 20,000 periods a frequency. The verdicts are not their point.
pub const BOUNDED_SEARCH: [(&str, &str); 3] =
    [("max_periods", "500"), ("lyapunov_periods", "100"), ("transient_budget", "1")];

/// Computes, then blanks the timings so frames do not depend on the machine's speed.
fn settle(app: &mut App) {
    compute_now(app);
    app.blank_timings();
}

/// Runs an export's `# reproduce:` command line with `--output` to `output`; the line.
pub fn reproduce(export: &str, output: &std::path::Path) -> String {
    let line = export.lines().find_map(|l| l.strip_prefix("# reproduce: ")).expect("a reproduce line");
    let mut words: Vec<String> = line.split(' ').map(str::to_string).collect();
    words.extend(["--output".to_string(), output.display().to_string()]);
    let cli = <crate::cli::args::Cli as clap::Parser>::try_parse_from(&words).unwrap();
    crate::cli::run(cli.command.unwrap()).unwrap();
    line.to_string()
}

/// A frame drawn at w x h, with where its parts went.
pub fn draw(app: &App, w: u16, h: u16) -> (ratatui::buffer::Buffer, Screen) {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    let mut screen = Screen::default();
    terminal.draw(|f| render::draw(f, app, &mut screen)).unwrap();
    (terminal.backend().buffer().clone(), screen)
}

pub fn frame_with(app: &App, screen: &mut Screen, width: u16, height: u16) -> String {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).unwrap();
    terminal.draw(|f| render::draw(f, app, screen)).unwrap();
    render::buffer_text(terminal.backend().buffer())
}

pub fn frame(app: &App, width: u16, height: u16) -> String {
    frame_with(app, &mut Screen::default(), width, height)
}

pub fn press(app: &mut App, code: KeyCode) {
    app.on_key(KeyEvent::new(code, KeyModifiers::NONE));
}

pub fn type_text(app: &mut App, text: &str) {
    for _ in 0..20 {
        press(app, KeyCode::Backspace);
    }
    for c in text.chars() {
        press(app, KeyCode::Char(c));
    }
}

pub fn focus_on(app: &mut App, symbol: &str) {
    let target = app.sliders().iter().position(|s| s.symbol == symbol).unwrap();
    while app.focus() != target {
        press(app, KeyCode::Down);
    }
}

#[test]
fn keys_change_a_slider_and_the_frame_follows() {
    let mut a = app("table1_b1");
    settle(&mut a);
    assert!(a.needs().is_empty());
    focus_on(&mut a, "b");
    press(&mut a, KeyCode::Right);
    assert!((a.model().drive_clearance - 1.005).abs() < 1e-12);
    a.on_key(KeyEvent::new(KeyCode::Left, KeyModifiers::SHIFT));
    assert!((a.model().drive_clearance - 0.955).abs() < 1e-12, "coarse step is 10 steps");
    assert_eq!(a.needs(), [Lane::Point, Lane::Curve], "a change of b asks for the point and the sweep");
    settle(&mut a);
    let text = frame(&a, 120, 40);
    assert!(text.lines().any(|l| l.contains("half backlash") && l.contains("0.955")), "{text}");
}

#[test]
fn typed_values_are_range_checked() {
    let mut a = app("table1_b1");
    focus_on(&mut a, "α");
    press(&mut a, KeyCode::Enter);
    assert!(matches!(a.popup(), Some(Popup::Input { .. })));
    type_text(&mut a, "99");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().stiffness_ratio, 0.25, "out of range: not applied");
    assert!(a.status().message.as_deref().unwrap().contains("within"));
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "0.5");
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.model().stiffness_ratio, 0.5);
    // Steps past the end stop at the end, with a message.
    focus_on(&mut a, "C");
    for _ in 0..30 {
        press(&mut a, KeyCode::Left);
    }
    assert_eq!(a.model().damping, 0.0);
    assert!(a.status().message.is_some());
}

#[test]
fn method_keys_switch_method_and_its_settings() {
    let mut a = app("table1_b1");
    press(&mut a, KeyCode::Char('4'));
    assert_eq!(a.method(), 3);
    assert!(a.sliders().iter().any(|s| s.name == "minimizer"));
    focus_on(&mut a, "·");
    while a.sliders()[a.focus()].name != "force" {
        press(&mut a, KeyCode::Down);
    }
    press(&mut a, KeyCode::Right);
    assert_eq!(a.method_settings().get("force").unwrap().to_string(), "poly1");
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.method(), 4);
    a.on_key(KeyEvent::new(KeyCode::BackTab, KeyModifiers::SHIFT));
    assert_eq!(a.method(), 3);
    let text = frame(&a, 120, 40);
    assert!(text.contains("Parameters · Ritz"));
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
    assert!(a.quitting());
    let mut b = app("table1_b1");
    press(&mut b, KeyCode::Char('?'));
    b.on_key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL));
    assert!(b.quitting(), "Ctrl-C quits even from a popup");
}

#[test]
fn a_stale_result_is_dropped() {
    let mut a = app("table1_b1");
    let old = a.jobs();
    let point = |jobs: &[super::jobs::Job]| jobs.iter().find(|j| j.lane == Lane::Point).unwrap().ticket;
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    let new = a.jobs();
    assert_eq!(new.len(), 1, "a step of w asks the point lane only: {new:?}");
    assert!(point(&new) > point(&old));
    let message = |ticket, text: &str| Msg {
        lane: Lane::Point,
        ticket,
        payload: Payload::Failed(text.into()),
        elapsed: Duration::ZERO,
    };
    assert!(!a.on_message(message(point(&old), "old")));
    assert!(a.status().error.is_none(), "a result for old parameters is never shown");
    assert!(a.on_message(message(point(&new), "new")));
    assert_eq!(a.status().error.as_deref(), Some("new"));
}

/// The worker itself, without the app's filter: a new job cancels the running one, which
/// never completes, and nothing of the old job arrives once the new one has begun.
#[test]
fn the_worker_cancels_a_running_job_for_the_latest() {
    use super::jobs::{CurveKey, Job, Request, Worker};
    use std::sync::mpsc::channel;
    let (tx, rx) = channel();
    let tx = std::sync::Mutex::new(tx);
    let mut worker = Worker::spawn("test", move |m| {
        let _ = tx.lock().unwrap().send(m);
    })
    .unwrap();
    let a = app("table1_b01");
    let settings = backlash::methods::default_settings("integration").unwrap();
    let job = |ticket, points| Job {
        lane: Lane::Curve,
        ticket,
        request: Some(Request::Response(CurveKey::new(
            a.model(),
            &settings,
            SweepRange { from: 0.6, to: 1.1, points },
        ))),
    };
    worker.submit(job(1, 3000));
    // Wait until the first job is under way (its first points are in), then supersede it.
    loop {
        let m = rx.recv_timeout(Duration::from_secs(60)).expect("the worker answers");
        if m.ticket == 1 && matches!(m.payload, Payload::SweepPoint(_)) {
            break;
        }
    }
    worker.submit(job(2, 10));
    let mut second_started = false;
    loop {
        let m = rx.recv_timeout(Duration::from_secs(60)).expect("the worker answers");
        if m.ticket == 1 {
            assert!(!second_started, "a message of the old job after the new one began");
            assert!(!matches!(m.payload, Payload::Response(..)), "the old sweep ran to its end: not cancelled");
            continue;
        }
        assert_eq!(m.ticket, 2);
        second_started = true;
        if let Payload::Response(_, result) = m.payload {
            assert_eq!(result.response.unwrap().points.len(), 20, "the new job's own sweep, both ways");
            break;
        }
    }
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
    let mut screen = Screen::default();
    terminal.draw(|f| render::draw(f, &a, &mut screen)).unwrap();
    let full = counter.0.swap(0, Ordering::Relaxed);
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    settle(&mut a);
    terminal.draw(|f| render::draw(f, &a, &mut screen)).unwrap();
    let step = counter.0.load(Ordering::Relaxed);
    eprintln!("bytes: first full frame {full}, one slider step {step}");
    // Only changed cells are written: the curves and a few numbers, not the frame.
    assert!(step * 4 < full, "a step wrote {step} bytes of a {full}-byte frame");
}

#[test]
fn render_command_prints_a_frame() {
    use super::{render_frame, RenderRequest, RenderView};
    let base = RenderRequest {
        preset: Some("table1_b1"),
        built: None,
        method: "exact",
        options: &[],
        view: RenderView::Main,
        initial: None,
        branch: false,
        size: "100x30",
        theme: Some("dark"),
        ansi: false,
    };
    let text = render_frame(&base).unwrap();
    assert_eq!(text.lines().count(), 30);
    assert!(text.contains("d(t) · from rest"));
    let ansi = render_frame(&RenderRequest { view: RenderView::Help, ansi: true, ..base }).unwrap();
    assert!(ansi.contains("\u{1b}["));
    // The initial state and the Poincare view, headless; free_play's chaotic band with a
    // bounded search (the frame is the point, not the verdicts).
    let section = RenderRequest {
        preset: Some("free_play"),
        view: RenderView::Poincare,
        initial: Some([0.05, 0.0]),
        options: &BOUNDED_SEARCH,
        ..base
    };
    let text = render_frame(&RenderRequest { size: "160x40", ..section }).unwrap();
    assert!(text.contains("Poincaré section") && text.contains("4000 points"), "{text}");
    let err = |r: anyhow::Result<String>| crate::one_line(&r.unwrap_err());
    assert!(err(render_frame(&RenderRequest { method: "magic", ..base })).contains("unknown method"));
    assert!(err(render_frame(&RenderRequest { size: "100by30", ..base })).contains("WxH"));
}

#[test]
fn export_writes_the_shown_data_as_csv() {
    let dir = std::env::temp_dir().join(format!("backlash-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = app_in("table1_b01", dir.join("presets"), dir.clone());
    settle(&mut a);
    press(&mut a, KeyCode::Char('e'));
    let message = a.status().message.clone().unwrap_or_default();
    assert!(message.starts_with("exported "), "{message:?} {:?}", a.status().error);
    let mut names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names.len(), 3, "{names:?}");
    for (name, header) in names.iter().zip(["frequency,amplitude", "omega,direction", "t,d,v"]) {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        // What made it, then the data.
        assert!(text.starts_with("# backlash "), "{name}: {}", &text[..40.min(text.len())]);
        for part in ["# method exact:", "# initial state d0 = 0.0, v0 = 0.0", "# half_backlash = 0.1", "# [sweep]"] {
            assert!(text.contains(part), "{name} lacks {part}:\n{text}");
        }
        let data: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert!(data[0].starts_with(header), "{name}: {}", data[0]);
        assert!(data.len() > 10, "{name}");
        assert!(text.contains("# reproduce: backlash "), "{name}: the command line\n{text}");
        assert!(text.contains("# readout: A 0.06324"), "{name}: the readout's numbers\n{text}");
    }
    let sweep = std::fs::read_to_string(dir.join(&names[1])).unwrap();
    assert!(sweep.lines().find(|l| !l.starts_with('#')).unwrap().contains(",stability,"), "{sweep}");
    // The time file's command line, run, writes the same samples.
    let time = std::fs::read_to_string(dir.join(&names[2])).unwrap();
    assert!(time.contains("# time span t = 0.0 .. "), "{time}");
    let again = dir.join("again.csv");
    let line = reproduce(&time, &again);
    let rows = |text: &str| -> Vec<Vec<f64>> {
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
            .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
            .collect()
    };
    let (ours, theirs) = (rows(&time), rows(&std::fs::read_to_string(&again).unwrap()));
    assert_eq!(ours.len(), theirs.len(), "{line}");
    for (a, b) in ours.iter().zip(&theirs) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{line}: {a:?} against {b:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mouse_clicks_focus_scrolls_and_drags_change_values() {
    use ratatui::crossterm::event::{MouseButton, MouseEvent, MouseEventKind};
    let mut a = app("table1_b1");
    settle(&mut a);
    let mut screen = Screen::default();
    frame_with(&a, &mut screen, 120, 40); // lays out the panel the mouse reads
    let rows = screen.panel_rows;
    let mouse = |kind, column, row| MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE };
    let b_row = a.sliders().iter().position(|s| s.symbol == "b").unwrap() as u16;
    a.on_mouse(mouse(MouseEventKind::Down(MouseButton::Left), rows.x + 1, rows.y + b_row), &screen);
    a.on_mouse(mouse(MouseEventKind::Up(MouseButton::Left), rows.x + 1, rows.y + b_row), &screen);
    assert_eq!(a.sliders()[a.focus()].symbol, "b", "a click focuses the row");
    assert_eq!(a.model().drive_clearance, 1.0, "a click on the name does not move the value");
    a.on_mouse(mouse(MouseEventKind::ScrollUp, rows.x + 1, rows.y + b_row), &screen);
    assert!((a.model().drive_clearance - 1.005).abs() < 1e-12);
    // Dragging to the right end of the bar sets the maximum.
    let (bar_start, bar_width) = super::layout::bar_columns(rows);
    a.on_mouse(mouse(MouseEventKind::Down(MouseButton::Left), bar_start, rows.y + b_row), &screen);
    assert_eq!(a.model().drive_clearance, 0.0);
    a.on_mouse(mouse(MouseEventKind::Drag(MouseButton::Left), bar_start + bar_width - 1, rows.y + b_row), &screen);
    assert_eq!(a.model().drive_clearance, 10.0);
}
