//! Speed of the interactive view (run with `cargo bench --bench tui`): drawing a full frame,
//! a slider step to the frame with the new exact result, and a key plus a frame while the
//! worker sweeps. Bytes written per slider step are printed once.

#[allow(dead_code, unused_imports)]
#[path = "../src/tui/mod.rs"]
mod tui;

use criterion::{criterion_group, criterion_main, Criterion};
use ratatui::backend::{CrosstermBackend, TestBackend};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use tui::app::App;

fn app() -> App {
    let (themes, _) = tui::theme::load_all(None);
    let mut app = App::new(backlash::preset::load("table1_b01").unwrap(), themes, 0);
    tui::compute_now(&mut app);
    let omega = app.sliders.iter().position(|s| s.symbol == "ω").unwrap();
    app.focus = omega;
    app
}

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

#[derive(Clone, Default)]
struct Counter(Arc<AtomicUsize>);

impl std::io::Write for Counter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.fetch_add(buf.len(), Ordering::Relaxed);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn bytes_per_step() {
    let mut app = app();
    let counter = Counter::default();
    let options = TerminalOptions { viewport: Viewport::Fixed(Rect::new(0, 0, 200, 60)) };
    let mut terminal = Terminal::with_options(CrosstermBackend::new(counter.clone()), options).unwrap();
    terminal.draw(|f| tui::render::draw(f, &app)).unwrap();
    let full = counter.0.swap(0, Ordering::Relaxed);
    let mut steps = Vec::new();
    for _ in 0..10 {
        app.on_key(key(KeyCode::Right));
        tui::compute_now(&mut app);
        terminal.draw(|f| tui::render::draw(f, &app)).unwrap();
        steps.push(counter.0.swap(0, Ordering::Relaxed));
    }
    let mean = steps.iter().sum::<usize>() as f64 / steps.len() as f64;
    eprintln!(
        "bytes at 200x60: first full frame {full}, per slider step (w, with new results) mean {mean:.0}, max {}",
        steps.iter().max().unwrap()
    );
}

fn frames(c: &mut Criterion) {
    bytes_per_step();
    let app = app();
    let mut terminal = Terminal::new(TestBackend::new(200, 60)).unwrap();
    c.bench_function("draw a full frame 200x60 (main view, table1 b=0.1)", |b| {
        b.iter(|| {
            terminal.draw(|f| tui::render::draw(f, &app)).unwrap();
        })
    });
    let mut app = app;
    let mut step = 1i32;
    c.bench_function("slider step to the frame with the new exact result (200x60)", |b| {
        b.iter(|| {
            // Up and down so w stays near its preset value.
            step = -step;
            app.on_key(key(if step > 0 { KeyCode::Right } else { KeyCode::Left }));
            let job = app.job();
            let settings = &job.settings[job.selected];
            let result = tui::jobs::main_result(&job.model, settings, &backlash::Control::new()).unwrap();
            app.on_message(tui::jobs::Msg {
                generation: job.generation,
                payload: tui::jobs::Payload::Main(Box::new(result)),
                elapsed: Default::default(),
            });
            terminal.draw(|f| tui::render::draw(f, &app)).unwrap();
            black_box(app.main.is_some())
        })
    });
    // The UI thread's work for one key while the worker runs an integration sweep.
    let (tx, _rx) = std::sync::mpsc::channel();
    let tx = std::sync::Mutex::new(tx);
    let mut worker = tui::jobs::Worker::spawn(move |m| {
        let _ = tx.lock().unwrap().send(m);
    });
    app.select_method(1);
    app.sweep.points = 2000;
    c.bench_function("key and frame on the UI thread while the worker sweeps (200x60)", |b| {
        b.iter(|| {
            app.on_key(key(KeyCode::Right));
            if app.pending {
                worker.submit(app.job());
            }
            terminal.draw(|f| tui::render::draw(f, &app)).unwrap();
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = frames
}
criterion_main!(benches);
