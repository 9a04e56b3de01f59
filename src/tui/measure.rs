//! `backlash measure-view`: the view's own work timed inside the binary, for the criterion
//! benchmark in `benches/tui.rs` (which cannot link the binary): drawing a frame, a slider
//! step to the frame with the new result, a key while the worker sweeps, bytes per step.

use super::app::{App, Setup};
use super::jobs::Lanes;
use super::render::{self, Screen};
use super::theme;
use anyhow::Result;
use backlash::preset::SweepRange;
use ratatui::backend::{CrosstermBackend, TestBackend};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// What `measure-view` times.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measured {
    /// Drawing a full frame.
    Draw,
    /// A slider step to the frame with the new exact result.
    Step,
    /// A key and a frame on the UI thread while the worker sweeps.
    Busy,
    /// Bytes written for the first frame and per slider step.
    Bytes,
}

/// Table 1 with b = 0.1, computed, with w focused.
fn app() -> Result<App> {
    let (themes, _) = theme::load_all(None);
    let mut app = App::new(Setup {
        preset: backlash::preset::load("table1_b01", None)?,
        themes,
        theme: 0,
        user_presets: None,
        export_dir: std::env::temp_dir(),
        exporter: super::export::export,
    });
    super::compute_now(&mut app);
    while app.sliders()[app.focus()].symbol != "ω" {
        app.on_key(key(KeyCode::Down));
    }
    Ok(app)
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

/// Runs `what` `iterations` times at 200x60; the total in nanoseconds (bytes: a summary).
pub fn measure(what: Measured, iterations: u64) -> Result<String> {
    let mut app = app()?;
    let mut screen = Screen::default();
    let mut terminal = Terminal::new(TestBackend::new(200, 60))?;
    let clock = Instant::now();
    match what {
        Measured::Draw => {
            for _ in 0..iterations {
                terminal.draw(|f| render::draw(f, &app, &mut screen))?;
            }
        }
        Measured::Step => {
            for i in 0..iterations {
                // Up and down so w stays near its preset value.
                app.on_key(key(if i % 2 == 0 { KeyCode::Right } else { KeyCode::Left }));
                // A step of w asks the point lane only: the sweep does not depend on w.
                super::compute_now(&mut app);
                terminal.draw(|f| render::draw(f, &app, &mut screen))?;
            }
        }
        Measured::Busy => {
            let mut lanes = Lanes::spawn(|_| {})?;
            app.select_method(1);
            app.set_sweep(SweepRange { points: 2000, ..*app.sweep() });
            for i in 0..iterations {
                app.on_key(key(if i % 2 == 0 { KeyCode::Right } else { KeyCode::Left }));
                for job in app.jobs() {
                    lanes.submit(job);
                }
                terminal.draw(|f| render::draw(f, &app, &mut screen))?;
            }
        }
        Measured::Bytes => {
            let counter = Counter::default();
            let options = TerminalOptions { viewport: Viewport::Fixed(Rect::new(0, 0, 200, 60)) };
            let mut terminal = Terminal::with_options(CrosstermBackend::new(counter.clone()), options)?;
            terminal.draw(|f| render::draw(f, &app, &mut screen))?;
            let full = counter.0.swap(0, Ordering::Relaxed);
            let mut steps = Vec::new();
            for _ in 0..iterations.max(1) {
                app.on_key(key(KeyCode::Right));
                super::compute_now(&mut app);
                terminal.draw(|f| render::draw(f, &app, &mut screen))?;
                steps.push(counter.0.swap(0, Ordering::Relaxed));
            }
            let mean = steps.iter().sum::<usize>() as f64 / steps.len() as f64;
            let max = steps.iter().max().copied().unwrap_or(0);
            return Ok(format!(
                "bytes at 200x60: first full frame {full}, per slider step (w, with new results) mean {mean:.0}, max {max}"
            ));
        }
    }
    Ok(clock.elapsed().as_nanos().to_string())
}
