//! The interactive terminal view. It sits on the library only: the worker runs the same
//! library calls as the command line, and the UI thread only handles input and draws.

pub mod app;
pub mod export;
#[cfg(test)]
mod fixtures;
pub mod jobs;
pub mod keymap;
pub mod measure;
pub mod render;
pub mod sliders;
#[cfg(test)]
mod tests;
pub mod theme;

use anyhow::{Context, Result};
use app::{App, Setup, View};
use jobs::{Msg, Worker};
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;
use ratatui::Terminal;
use render::Screen;
use std::sync::mpsc::channel;
use std::sync::Mutex;

/// What the UI loop waits on: terminal input or a worker message.
enum Incoming {
    Input(Event),
    Worker(Box<Msg>),
}

/// The themes, with a theme file given by path added; errors of user theme files.
fn themes(theme_name: Option<&str>) -> Result<(Vec<theme::Theme>, Option<String>, Vec<String>)> {
    let (mut themes, errors) = theme::load_all(crate::files::user_dir("themes").as_deref());
    let mut requested = theme_name.map(str::to_string);
    if let Some(path) = theme_name.filter(|t| std::path::Path::new(t).is_file()) {
        let text = backlash::preset::read_text(std::path::Path::new(path))?;
        let loaded = theme::parse(&text, path)?;
        requested = Some(loaded.name.clone());
        themes.retain(|t| t.name != loaded.name);
        themes.push(loaded);
    }
    Ok((themes, requested, errors))
}

/// An app on a preset and theme (a theme name or a TOML file), NO_COLOR respected.
pub fn build_app(preset_name: Option<&str>, theme_name: Option<&str>) -> Result<App> {
    let preset = crate::cli::load_preset(preset_name)?;
    let (themes, requested, errors) = themes(theme_name)?;
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    let theme = theme::initial_index(&themes, requested.as_deref(), no_color).map_err(anyhow::Error::msg)?;
    let mut app = App::new(Setup {
        preset,
        themes,
        theme,
        user_presets: crate::files::user_dir("presets"),
        export_dir: std::env::current_dir().unwrap_or_else(|_| ".".into()),
    });
    if !errors.is_empty() {
        app.on_notice(format!("theme files skipped: {}", errors.join("; ")));
    }
    Ok(app)
}

/// Runs a job to completion on this thread and applies its messages (for `render` and tests).
pub fn compute_now(app: &mut App) {
    let job = app.job();
    let messages = Mutex::new(Vec::new());
    jobs::run(&job, &backlash::Control::new(), &|m| {
        if let Ok(mut list) = messages.lock() {
            list.push(m);
        }
    });
    for m in messages.into_inner().unwrap_or_default() {
        app.on_message(m);
    }
}

pub fn run_interactive(preset_name: Option<&str>, theme_name: Option<&str>, mouse: bool) -> Result<()> {
    let mut app = build_app(preset_name, theme_name)?;
    // ratatui's hook restores the terminal on a panic, then calls this one: mouse capture off.
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if mouse {
            let _ = execute!(std::io::stdout(), DisableMouseCapture);
        }
        previous(info);
    }));
    let mut terminal = ratatui::try_init().context("cannot open the terminal")?;
    let result = (|| -> Result<()> {
        if mouse {
            execute!(std::io::stdout(), EnableMouseCapture).context("cannot capture the mouse")?;
        }
        event_loop(&mut terminal, &mut app)
    })();
    if mouse {
        let _ = execute!(std::io::stdout(), DisableMouseCapture);
    }
    ratatui::restore();
    result
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, app: &mut App) -> Result<()> {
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
        .context("cannot start the input thread")?;
    let sender = Mutex::new(tx);
    let mut worker = Worker::spawn(move |m| {
        let _ = sender.lock().map(|s| s.send(Incoming::Worker(Box::new(m))));
    })
    .context("cannot start the worker thread")?;
    let mut screen = Screen::default();
    loop {
        if app.pending() {
            worker.submit(app.job());
        }
        terminal.draw(|f| render::draw(f, app, &mut screen)).context("cannot draw")?;
        // Block until something happens; then take everything queued before drawing again.
        let Ok(first) = rx.recv() else { break };
        let mut next = Some(first);
        while let Some(incoming) = next {
            match incoming {
                Incoming::Input(Event::Key(key)) => app.on_key(key),
                Incoming::Input(Event::Mouse(m)) => app.on_mouse(m, &screen),
                Incoming::Input(_) => {} // resize and focus: the redraw below handles them
                Incoming::Worker(msg) => {
                    app.on_message(*msg);
                }
            }
            next = rx.try_recv().ok();
        }
        if app.quitting() {
            break;
        }
    }
    Ok(())
}

/// The frame `backlash render` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RenderView {
    Main,
    Compare,
    Help,
    Presets,
}

/// `backlash render`: one frame as text, computed on this thread.
pub fn render_frame(
    preset_name: Option<&str>,
    method: &str,
    view: RenderView,
    size: &str,
    theme_name: Option<&str>,
    ansi: bool,
) -> Result<String> {
    let (w, h) = size
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u16>().ok()?, h.trim().parse::<u16>().ok()?)))
        .filter(|(w, h)| (1..=1000).contains(w) && (1..=1000).contains(h))
        .with_context(|| format!("--size `{size}`: expected WxH, e.g. 120x40 (1 to 1000 each)"))?;
    let mut app = build_app(preset_name, theme_name)?;
    let index = backlash::methods::METHODS.iter().position(|m| m.name == method).with_context(|| {
        let names: Vec<&str> = backlash::METHODS.iter().map(|m| m.name).collect();
        format!("unknown method `{method}`; valid: {}", names.join(", "))
    })?;
    app.select_method(index);
    match view {
        RenderView::Main => {}
        RenderView::Compare => app.set_view(View::Compare),
        RenderView::Help => app.open_help(),
        RenderView::Presets => app.open_presets(),
    }
    compute_now(&mut app);
    let mut terminal = Terminal::new(TestBackend::new(w, h))?;
    terminal.draw(|f| render::draw(f, &app, &mut Screen::default()))?;
    let buffer = terminal.backend().buffer();
    Ok(if ansi { render::buffer_ansi(buffer) } else { render::buffer_text(buffer) })
}
