//! The interactive terminal view. It sits on the library only: the worker runs the same
//! library calls as the command line, and the UI thread only handles input and draws.

pub mod app;
pub mod export;
pub mod jobs;
pub mod render;
pub mod sliders;
#[cfg(test)]
mod tests;
pub mod theme;

use app::{App, Popup, View};
use backlash::preset;
use jobs::{Msg, Worker};
use ratatui::backend::{CrosstermBackend, TestBackend};
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{disable_raw_mode, enable_raw_mode, EnterAlternateScreen, LeaveAlternateScreen};
use ratatui::Terminal;
use std::sync::mpsc::channel;
use std::sync::Mutex;

/// What the UI loop waits on: terminal input or a worker message.
enum Incoming {
    Input(Event),
    Worker(Msg),
}

/// An app on a preset and theme (a theme name or a TOML file), NO_COLOR respected.
pub fn build_app(preset_name: Option<&str>, theme_name: Option<&str>) -> Result<App, String> {
    let preset = preset::load(preset_name.unwrap_or(preset::DEFAULT_PRESET)).map_err(|e| e.to_string())?;
    let (mut themes, errors) = theme::load_all(theme::user_dir().as_deref());
    let mut requested = theme_name.map(str::to_string);
    if let Some(path) = theme_name.filter(|t| std::path::Path::new(t).is_file()) {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let loaded = theme::parse(&text, path).map_err(|e| e.to_string())?;
        requested = Some(loaded.name.clone());
        themes.retain(|t| t.name != loaded.name);
        themes.push(loaded);
    }
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    let index = theme::initial_index(&themes, requested.as_deref(), no_color)?;
    let mut app = App::new(preset, themes, index);
    if !errors.is_empty() {
        app.status.message = Some(format!("theme files skipped: {}", errors.join("; ")));
    }
    Ok(app)
}

/// Runs a job to completion on this thread and applies its messages (for `render` and tests).
pub fn compute_now(app: &mut App) {
    let job = app.job();
    let messages = Mutex::new(Vec::new());
    jobs::run(&job, &backlash::Control::new(), &|m| messages.lock().expect("not poisoned").push(m));
    for m in messages.into_inner().expect("not poisoned") {
        app.on_message(m);
    }
}

/// Puts the terminal back: raw mode off, main screen, mouse released, cursor shown.
fn restore_terminal(mouse: bool) {
    let _ = disable_raw_mode();
    let mut out = std::io::stdout();
    if mouse {
        let _ = execute!(out, DisableMouseCapture);
    }
    let _ = execute!(out, LeaveAlternateScreen, ratatui::crossterm::cursor::Show);
}

struct RestoreOnDrop(bool);

impl Drop for RestoreOnDrop {
    fn drop(&mut self) {
        restore_terminal(self.0);
    }
}

pub fn run_interactive(preset_name: Option<&str>, theme_name: Option<&str>, mouse: bool) -> Result<(), String> {
    let mut app = build_app(preset_name, theme_name)?;
    let io = |e: std::io::Error| format!("terminal: {e}");
    // A panic restores the terminal before its message is printed.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        restore_terminal(mouse);
        default_hook(info);
    }));
    enable_raw_mode().map_err(io)?;
    let _restore = RestoreOnDrop(mouse);
    let mut stdout = std::io::stdout();
    execute!(stdout, EnterAlternateScreen).map_err(io)?;
    if mouse {
        execute!(stdout, EnableMouseCapture).map_err(io)?;
    }
    let mut terminal = Terminal::new(CrosstermBackend::new(stdout)).map_err(io)?;
    let (tx, rx) = channel::<Incoming>();
    let input = tx.clone();
    std::thread::Builder::new()
        .name("backlash-input".into())
        .spawn(move || {
            while let Ok(ev) = event::read() {
                if input.send(Incoming::Input(ev)).is_err() {
                    break;
                }
            }
        })
        .map_err(io)?;
    let sender = Mutex::new(tx);
    let mut worker = Worker::spawn(move |m| {
        let _ = sender.lock().map(|s| s.send(Incoming::Worker(m)));
    });
    loop {
        if app.pending {
            worker.submit(app.job());
        }
        terminal.draw(|f| render::draw(f, &app)).map_err(io)?;
        // Block until something happens; then take everything queued before drawing again.
        let Ok(first) = rx.recv() else { break };
        let mut next = Some(first);
        while let Some(incoming) = next {
            match incoming {
                Incoming::Input(Event::Key(key)) => app.on_key(key),
                Incoming::Input(Event::Mouse(m)) => app.on_mouse(m),
                Incoming::Input(_) => {} // resize and focus: the redraw below handles them
                Incoming::Worker(msg) => {
                    app.on_message(msg);
                }
            }
            next = rx.try_recv().ok();
        }
        if app.quit {
            break;
        }
    }
    Ok(())
}

/// `backlash render`: one frame as text, computed on this thread.
pub fn render_frame(
    preset_name: Option<&str>,
    method: &str,
    view: &str,
    size: &str,
    theme_name: Option<&str>,
    ansi: bool,
) -> Result<String, String> {
    let (w, h) = size
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u16>().ok()?, h.trim().parse::<u16>().ok()?)))
        .filter(|(w, h)| (1..=1000).contains(w) && (1..=1000).contains(h))
        .ok_or_else(|| format!("--size `{size}`: expected WxH, e.g. 120x40 (1 to 1000 each)"))?;
    let mut app = build_app(preset_name, theme_name)?;
    let index = backlash::METHODS.iter().position(|m| m.name == method).ok_or_else(|| {
        let names: Vec<&str> = backlash::METHODS.iter().map(|m| m.name).collect();
        format!("unknown method `{method}`; valid: {}", names.join(", "))
    })?;
    app.select_method(index);
    match view {
        "main" => {}
        "compare" => app.view = View::Compare,
        "help" => app.popup = Some(Popup::Help),
        "presets" => app.open_presets(),
        other => return Err(format!("unknown view `{other}`; valid: main, compare, help, presets")),
    }
    compute_now(&mut app);
    let mut terminal = Terminal::new(TestBackend::new(w, h)).map_err(|e| e.to_string())?;
    terminal.draw(|f| render::draw(f, &app)).map_err(|e| e.to_string())?;
    let buffer = terminal.backend().buffer();
    Ok(if ansi { render::buffer_ansi(buffer) } else { render::buffer_text(buffer) })
}
