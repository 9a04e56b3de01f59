//! The interactive terminal view. It sits on the library only: the worker runs the same
//! library calls as the command line, and the UI thread only handles input and draws.

pub mod app;
pub mod export;
#[cfg(test)]
mod fixtures;
pub mod jobs;
pub mod keymap;
pub mod layout;
pub mod measure;
pub mod render;
pub mod reproduce;
pub mod scales;
pub mod sliders;
#[cfg(test)]
mod tests;
pub mod text;
pub mod theme;
pub mod train;

use anyhow::{Context, Result};
use app::{App, Setup, View};
use jobs::{Lanes, Msg};
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;
use ratatui::Terminal;
use render::Screen;
use std::sync::mpsc::channel;
use std::sync::Mutex;
use train::TrainApp;

/// What the UI loop waits on: terminal input, a worker message, or a signal to end.
enum Incoming {
    Input(Event),
    Worker(Box<Msg>),
    Signal(i32),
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

/// The themes (a theme name or a TOML file), the one to start with (NO_COLOR respected) and
/// the user theme files skipped.
fn chosen_themes(theme_name: Option<&str>) -> Result<(Vec<theme::Theme>, usize, Vec<String>)> {
    let (themes, requested, errors) = themes(theme_name)?;
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    let theme = theme::initial_index(&themes, requested.as_deref(), no_color).map_err(anyhow::Error::msg)?;
    Ok((themes, theme, errors))
}

/// A gear pair's app on a preset, with the themes.
fn pair_app(preset: backlash::preset::Preset, themes: Vec<theme::Theme>, theme: usize) -> App {
    App::new(Setup {
        preset,
        themes,
        theme,
        user_presets: crate::files::user_dir("presets"),
        export_dir: std::env::current_dir().unwrap_or_else(|_| ".".into()),
        exporter: export::export,
    })
}

/// An app on a gear pair's preset and theme (a theme name or a TOML file), NO_COLOR respected.
pub fn build_app(preset_name: Option<&str>, theme_name: Option<&str>) -> Result<App> {
    let preset = crate::files::load_preset(preset_name)?;
    let (themes, theme, errors) = chosen_themes(theme_name)?;
    let mut app = pair_app(preset, themes, theme);
    if !errors.is_empty() {
        app.on_notice(format!("theme files skipped: {}", errors.join("; ")));
    }
    Ok(app)
}

/// What the view runs: a gear pair's app or a train's.
pub enum Session {
    Pair(Box<App>),
    Train(Box<TrainApp>),
}

impl Session {
    /// The view of a preset (a gear pair's or a train's) and theme.
    pub fn open(preset_name: Option<&str>, theme_name: Option<&str>) -> Result<Session> {
        let dir = crate::files::user_dir("presets");
        let train = match preset_name {
            Some(name) => backlash::train::file::find(name, dir.as_deref())?,
            None => None,
        };
        match train {
            Some(preset) => {
                let (themes, theme, errors) = chosen_themes(theme_name)?;
                let mut app = TrainApp::new(preset, themes, theme, dir);
                if !errors.is_empty() {
                    app.on_notice(format!("theme files skipped: {}", errors.join("; ")));
                }
                Ok(Session::Train(Box::new(app)))
            }
            None => Ok(Session::Pair(Box::new(build_app(preset_name, theme_name)?))),
        }
    }

    fn jobs(&mut self) -> Vec<jobs::Job> {
        match self {
            Session::Pair(app) => app.jobs(),
            Session::Train(app) => app.jobs(),
        }
    }

    fn on_key(&mut self, key: event::KeyEvent) {
        match self {
            Session::Pair(app) => app.on_key(key),
            Session::Train(app) => app.on_key(key),
        }
        self.switch();
    }

    fn on_message(&mut self, msg: Msg) {
        match self {
            Session::Pair(app) => {
                app.on_message(msg);
            }
            Session::Train(app) => {
                app.on_message(msg);
            }
        }
    }

    fn draw(&self, frame: &mut ratatui::Frame, screen: &mut Screen) {
        match self {
            Session::Pair(app) => render::draw(frame, app, screen),
            Session::Train(app) => train::render::draw(frame, app, screen),
        }
    }

    fn quitting(&self) -> bool {
        match self {
            Session::Pair(app) => app.quitting(),
            Session::Train(app) => app.quitting(),
        }
    }

    /// Opens the other kind of view where the picker chose a preset of that kind (the
    /// theme kept).
    fn switch(&mut self) {
        let next = match self {
            Session::Pair(app) => app.take_train().map(|preset| {
                let (themes, theme) = app.themes();
                Session::Train(Box::new(TrainApp::new(
                    *preset,
                    themes.to_vec(),
                    theme,
                    crate::files::user_dir("presets"),
                )))
            }),
            Session::Train(app) => app.take_switch().map(|train::Switch::Pair(preset)| {
                let (themes, theme) = app.themes();
                Session::Pair(Box::new(pair_app(*preset, themes.to_vec(), theme)))
            }),
        };
        if let Some(next) = next {
            *self = next;
        }
    }
}

/// An app whose jobs can be run here: a gear pair's or a train's.
trait Worked {
    fn next_jobs(&mut self) -> Vec<jobs::Job>;
    fn apply(&mut self, message: Msg);
}

impl Worked for App {
    fn next_jobs(&mut self) -> Vec<jobs::Job> {
        self.jobs()
    }
    fn apply(&mut self, message: Msg) {
        self.on_message(message);
    }
}

impl Worked for TrainApp {
    fn next_jobs(&mut self) -> Vec<jobs::Job> {
        self.jobs()
    }
    fn apply(&mut self, message: Msg) {
        self.on_message(message);
    }
}

/// Runs every job an app needs to completion on this thread, applying their messages.
fn compute_all(app: &mut impl Worked) {
    // A result can ask for more (none do today); a few rounds at most.
    for _ in 0..4 {
        let jobs = app.next_jobs();
        if jobs.is_empty() {
            break;
        }
        for job in jobs {
            let messages = Mutex::new(Vec::new());
            jobs::run(&job, &backlash::Control::new(), &|m| {
                if let Ok(mut list) = messages.lock() {
                    list.push(m);
                }
            });
            for m in messages.into_inner().unwrap_or_default() {
                app.apply(m);
            }
        }
    }
}

/// Runs every job the app needs to completion on this thread (for `render` and tests).
pub fn compute_now(app: &mut App) {
    compute_all(app);
}

/// Runs a train view's jobs to completion on this thread (for `render` and tests).
pub fn compute_train_now(app: &mut TrainApp) {
    compute_all(app);
}

pub fn run_interactive(preset_name: Option<&str>, theme_name: Option<&str>, mouse: bool) -> Result<()> {
    let mut app = Session::open(preset_name, theme_name)?;
    // ratatui's hook restores the terminal on a panic, then calls this one: mouse capture off.
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if mouse {
            let _ = execute!(std::io::stdout(), DisableMouseCapture);
        }
        previous(info);
    }));
    let (tx, rx) = channel::<Incoming>();
    // SIGTERM, SIGHUP (and a SIGINT from outside: Ctrl-C is a key here) end the loop, which
    // restores the terminal as q does.
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGTERM, SIGHUP, SIGINT]).context("cannot watch signals")?;
    let on_signal = tx.clone();
    std::thread::Builder::new()
        .name("backlash-signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let _ = on_signal.send(Incoming::Signal(signal));
            }
        })
        .context("cannot start the signal thread")?;
    let mut terminal = ratatui::try_init().context("cannot open the terminal")?;
    let result = (|| -> Result<Option<i32>> {
        if mouse {
            execute!(std::io::stdout(), EnableMouseCapture).context("cannot capture the mouse")?;
        }
        event_loop(&mut terminal, &mut app, tx, rx)
    })();
    // Every way out (q, Ctrl-C, a signal, an error) restores the same: the exit after a
    // signal runs no destructor, so the cursor is shown here, not by the terminal's drop.
    drop(terminal);
    restore_terminal(&mut std::io::stdout(), mouse);
    ratatui::restore();
    match result {
        // Ended by a signal: the exit status says which, as for the commands.
        Ok(Some(signal)) => crate::files::remove_temporaries_and_exit(128 + signal),
        Ok(None) => Ok(()),
        Err(e) => Err(e),
    }
}

/// Undoes what the view set up on the terminal: mouse capture (where it was on) and the
/// hidden cursor (raw mode and the alternate screen are ratatui's `restore`).
fn restore_terminal(out: &mut impl std::io::Write, mouse: bool) {
    if mouse {
        let _ = execute!(out, DisableMouseCapture);
    }
    let _ = execute!(out, ratatui::crossterm::cursor::Show);
}

/// The UI loop; Some(signal) when a signal ended it.
fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut Session,
    tx: std::sync::mpsc::Sender<Incoming>,
    rx: std::sync::mpsc::Receiver<Incoming>,
) -> Result<Option<i32>> {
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
    let sender = std::sync::Arc::new(Mutex::new(tx));
    let mut lanes = Lanes::spawn(move |m| {
        let _ = sender.lock().map(|s| s.send(Incoming::Worker(Box::new(m))));
    })
    .context("cannot start the worker threads")?;
    let mut screen = Screen::default();
    loop {
        for job in app.jobs() {
            lanes.submit(job);
        }
        terminal.draw(|f| app.draw(f, &mut screen)).context("cannot draw")?;
        // Block until something happens; then take everything queued before drawing again.
        let Ok(first) = rx.recv() else { break };
        let mut next = Some(first);
        while let Some(incoming) = next {
            match incoming {
                Incoming::Input(Event::Key(key)) => app.on_key(key),
                Incoming::Input(Event::Mouse(m)) => {
                    if let Session::Pair(pair) = app {
                        pair.on_mouse(m, &screen)
                    }
                }
                Incoming::Input(_) => {} // resize and focus: the redraw below handles them
                Incoming::Worker(msg) => app.on_message(*msg),
                Incoming::Signal(signal) => return Ok(Some(signal)),
            }
            next = rx.try_recv().ok();
        }
        if app.quitting() {
            break;
        }
    }
    Ok(None)
}

/// The frame `backlash render` prints (its `--view`).
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RenderView {
    Main,
    Compare,
    /// The attractor finder's list at the preset's w.
    Attractors,
    /// The Poincare section from --initial.
    Poincare,
    /// The bifurcation diagram over the sweep range.
    Bifurcation,
    /// The gear pair: fs(d) with its fits, k(t) and e(t).
    Gear,
    /// The parameter map over w and the mean force (60 x 30 cells).
    Map,
    Help,
    Presets,
}

/// What `backlash render` draws: the preset, method, view and start, and how.
#[derive(Debug, Clone, Copy)]
pub struct RenderRequest<'a> {
    pub preset: Option<&'a str>,
    /// A preset with the command line's model flags applied (over `preset`).
    pub built: Option<&'a backlash::preset::Preset>,
    pub method: &'a str,
    /// The method's `--opt KEY=VALUE` settings.
    pub options: &'a [(&'a str, &'a str)],
    pub view: RenderView,
    /// Where the view starts; None: the preset's `[initial]`, else rest.
    pub initial: Option<backlash::State>,
    /// The frequency chart shows the exact branch (the view's `w`).
    pub branch: bool,
    pub size: &'a str,
    pub theme: Option<&'a str>,
    pub ansi: bool,
}

/// `--size WxH`, each 1 to 1000.
fn frame_size(size: &str) -> Result<(u16, u16)> {
    size.split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u16>().ok()?, h.trim().parse::<u16>().ok()?)))
        .filter(|(w, h)| (1..=1000).contains(w) && (1..=1000).contains(h))
        .with_context(|| format!("--size `{size}`: expected WxH, e.g. 120x40 (1 to 1000 each)"))
}

/// `backlash render` on a train preset: one frame of its view (main, compare, the attractor
/// finder, Poincaré, bifurcation, gear, map, help or presets),
/// the frequency chart the exact branch where `branch`.
pub fn render_train_frame(
    preset: &backlash::train::file::TrainPreset,
    view: RenderView,
    branch: bool,
    size: &str,
    theme_name: Option<&str>,
    ansi: bool,
) -> Result<String> {
    let (w, h) = frame_size(size)?;
    let (themes, theme, _) = chosen_themes(theme_name)?;
    let mut app = TrainApp::new(preset.clone(), themes, theme, crate::files::user_dir("presets"));
    if branch {
        app.toggle_branch();
    }
    match view {
        RenderView::Main => {}
        RenderView::Gear => app.toggle_gear(),
        RenderView::Compare => app.toggle_view(train::TrainView::Compare),
        RenderView::Poincare => app.toggle_view(train::TrainView::Poincare),
        RenderView::Bifurcation => app.toggle_view(train::TrainView::Bifurcation),
        RenderView::Map => app.toggle_map(),
        RenderView::Attractors => app.find_attractors(),
        RenderView::Help => app.open_help(),
        RenderView::Presets => app.open_presets(),
    }
    compute_train_now(&mut app);
    app.blank_timings();
    let mut terminal = Terminal::new(TestBackend::new(w, h))?;
    terminal.draw(|f| train::render::draw(f, &app, &mut Screen::default()))?;
    let buffer = terminal.backend().buffer();
    Ok(if ansi { render::buffer_ansi(buffer) } else { render::buffer_text(buffer) })
}

/// `backlash render`: one frame as text, computed on this thread.
pub fn render_frame(request: &RenderRequest) -> Result<String> {
    let RenderRequest {
        preset: preset_name,
        built,
        method,
        options,
        view,
        initial,
        branch,
        size,
        theme: theme_name,
        ansi,
    } = *request;
    let (w, h) = frame_size(size)?;
    let mut app = build_app(preset_name, theme_name)?;
    if let Some(preset) = built {
        app.load_preset(preset.clone());
    }
    let index = backlash::methods::METHODS.iter().position(|m| m.name == method).with_context(|| {
        let names: Vec<&str> = backlash::METHODS.iter().map(|m| m.name).collect();
        format!("unknown method `{method}`; valid: {}", names.join(", "))
    })?;
    app.select_method(index);
    for (key, value) in options {
        app.set_option(key, value).with_context(|| format!("--opt {key}={value}"))?;
    }
    if let Some(initial) = initial {
        app.set_initial(initial);
    }
    if branch {
        app.toggle_branch();
    }
    match view {
        RenderView::Main => {}
        RenderView::Compare => app.set_view(View::Compare),
        RenderView::Attractors => app.find_attractors(),
        RenderView::Poincare => app.set_view(View::Poincare),
        RenderView::Bifurcation => app.set_view(View::Bifurcation),
        RenderView::Gear => app.set_view(View::Gear),
        RenderView::Map => app.set_view(View::Map),
        RenderView::Help => app.open_help(),
        RenderView::Presets => app.open_presets(),
    }
    compute_now(&mut app);
    let mut terminal = Terminal::new(TestBackend::new(w, h))?;
    terminal.draw(|f| render::draw(f, &app, &mut Screen::default()))?;
    let buffer = terminal.backend().buffer();
    Ok(if ansi { render::buffer_ansi(buffer) } else { render::buffer_text(buffer) })
}
