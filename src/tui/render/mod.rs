//! Drawing: one file per panel. Everything here reads the `App` and draws; what a frame
//! remembers for the next one (scroll, the panel's rectangle for the mouse, held scales) is
//! the `Screen`, passed in as `&mut`.

pub mod attractors;
pub mod axes;
mod bifurcation;
pub mod branch;
mod compare;
mod frequency;
mod gear;
pub mod heat;
pub mod map;
pub mod number;
mod params;
mod phase;
pub mod plot;
mod poincare;
pub mod popups;
pub mod readout;
pub mod responses;
pub mod scales;
mod spectrum;
pub mod status;
pub mod table;
mod time;

use super::app::{App, View};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Wrap};
use ratatui::Frame;

pub use super::layout::Screen;
pub use super::text;

/// The rows the parameter panel keeps in a short column (its border, four parameters and the
/// focused one's hint), whatever the readout needs.
const PARAMETER_ROWS: u16 = 7;

/// The smallest terminal the full view fits in.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 20;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen) {
    let area = frame.area();
    let theme = app.theme();
    frame.buffer_mut().set_style(area, theme.base());
    screen.plots.clear();
    screen.tabs.clear();
    screen.legend.clear();
    if screen.held_epoch != app.scale_epoch() || !app.hold_scale() {
        screen.held.clear();
        screen.held_epoch = app.scale_epoch();
    }
    if too_small(frame, theme) {
        return;
    }
    let [tabs, body, status_line, footer] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(10), Constraint::Length(1), Constraint::Length(1)])
            .areas(area);
    draw_tabs(frame, app, screen, tabs);
    let panel_width = if area.width >= 120 {
        44
    } else if area.width >= 90 {
        38
    } else if area.width >= 70 {
        32
    } else {
        28
    };
    let [left, charts] = Layout::horizontal([Constraint::Length(panel_width), Constraint::Min(20)]).areas(body);
    // The readout under the parameters: every one of its lines where the column has them (the
    // parameters scroll, and keep PARAMETER_ROWS), at most half of a tall column.
    let wanted = readout::height(app, left.width);
    let most = if body.height >= 30 { body.height / 2 } else { body.height.saturating_sub(PARAMETER_ROWS) };
    let [panel_area, readout_area] =
        Layout::vertical([Constraint::Min(6), Constraint::Length(wanted.min(most))]).areas(left);
    params::draw(frame, app, screen, panel_area);
    readout::draw(frame, app, screen, readout_area);
    match app.view() {
        View::Main => draw_main(frame, app, screen, charts),
        View::Compare => compare::draw(frame, app, screen, charts),
        View::Poincare => poincare::draw(frame, app, screen, charts),
        View::Bifurcation => bifurcation::draw(frame, app, screen, charts),
        View::Gear => gear::draw(frame, app, screen, charts),
        View::Map => map::draw(frame, app, screen, charts),
    }
    if let Some(super::app::Popup::Scales { selected }) = app.popup() {
        let list = (app.charts(), *selected);
        scales::draw_strip(frame.buffer_mut(), theme, charts, &screen.plots, list, app.y_scales());
    }
    status::draw_status(frame, app, status_line);
    status::draw_footer(frame, app, footer);
    if let Some(error) = &app.status().error {
        popups::draw_error(frame, app, charts, error);
    }
    popups::draw(frame, app, area);
}

/// Where the terminal is smaller than the view needs: says so (true) and draws nothing else.
pub fn too_small(frame: &mut Frame, theme: &super::theme::Theme) -> bool {
    let area = frame.area();
    if area.width >= MIN_WIDTH && area.height >= MIN_HEIGHT {
        return false;
    }
    let text = vec![
        Line::from(Span::styled("backlash", theme.title())),
        Line::from(format!(
            "The terminal is {}x{}; the view needs at least {MIN_WIDTH}x{MIN_HEIGHT}.",
            area.width, area.height
        )),
        Line::from("Enlarge the window, or press q to quit."),
    ];
    frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }).style(theme.base()), area);
    true
}

/// The method tabs (full titles where they fit with the preset's name, else short ones) and
/// on the right what is shown, as much as fits.
fn draw_tabs(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let tabs = |short: bool| -> Vec<String> {
        backlash::METHODS
            .iter()
            .enumerate()
            .map(|(i, m)| format!(" {} {} ", i + 1, if short { m.short } else { m.title }))
            .collect()
    };
    let tabs_width = |t: &[String]| t.iter().map(|x| text::width(x)).sum::<usize>() + t.len().saturating_sub(1);
    let preset = app.preset().name.clone();
    let room = area.width as usize;
    let full = tabs(false);
    let titles = if tabs_width(&full) + 2 + text::width(&preset) <= room { full } else { tabs(true) };
    // The view before the theme: its full name, else its short one.
    let room_right = room.saturating_sub(tabs_width(&titles) + 2);
    let view = app.view();
    let right = [
        [preset.clone(), view.title().into(), format!("theme {}", theme.name)],
        [preset.clone(), view.title().into(), String::new()],
        [preset, view.short().into(), String::new()],
    ]
    .iter()
    .map(|parts| (text::fit_parts(parts, room_right), parts[1].clone()))
    .find(|(fitted, view)| fitted.contains(view.as_str()))
    .map_or_else(|| text::fit_parts(&[app.preset().name.as_str()], room_right), |(fitted, _)| fitted);
    let mut spans = Vec::new();
    let mut x = area.x;
    for (i, t) in titles.into_iter().enumerate() {
        if i > 0 {
            spans.push(Span::styled("│", theme.fg(theme.border)));
            x += 1;
        }
        let style = if i == app.method() { theme.selected() } else { theme.fg(theme.muted) };
        let w = text::width(&t) as u16;
        screen.tabs.push((Rect { x, width: w, ..area }, i));
        x += w;
        spans.push(Span::styled(t, style));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)).style(theme.base()), area);
    let width = text::width(&right) as u16 + 1;
    let right_area = Rect { x: area.right().saturating_sub(width), width: width.min(area.width), ..area };
    frame.render_widget(Paragraph::new(format!("{right} ")).style(theme.fg(theme.muted)), right_area);
}

fn draw_main(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    // Narrow (60 columns): halves, so the phase plane's x axis has room for two labels, a
    // scale; the time chart needs fewer cells for its own two.
    let columns = if area.width < 40 {
        [Constraint::Percentage(50), Constraint::Percentage(50)]
    } else {
        [Constraint::Percentage(58), Constraint::Percentage(42)]
    };
    let [time_area, spectrum_area] = Layout::horizontal(columns).areas(top);
    let [frequency_area, phase_area] = Layout::horizontal(columns).areas(bottom);
    time::draw(frame, app, screen, time_area);
    spectrum::draw(frame, app, screen, spectrum_area);
    frequency::draw(frame, app, screen, frequency_area);
    phase::draw(frame, app, screen, phase_area);
}

/// A bordered block with the theme's colours and a title of parts, as many as fit `width`.
pub fn panel<'a, S: AsRef<str>>(app: &App, parts: &[S], width: u16) -> Block<'a> {
    panel_in(app.theme(), parts, width)
}

/// [`panel`] in a theme (any view's).
pub fn panel_in<'a, S: AsRef<str>>(theme: &super::theme::Theme, parts: &[S], width: u16) -> Block<'a> {
    plot::panel_block(theme, format!(" {} ", text::fit_parts(parts, (width as usize).saturating_sub(4))))
}

/// What tells method `i` apart without colour: its line and its bar fill.
pub fn method_stroke(i: usize) -> plot::Stroke {
    plot::Stroke::ALL[i % plot::Stroke::ALL.len()]
}
pub fn method_fill(i: usize) -> char {
    ['█', '▓', '▒', '░', '▚'][i % 5]
}

/// A panel's body when there is nothing to draw: why.
pub fn placeholder(frame: &mut Frame, app: &App, area: Rect, title: &str, why: &str) {
    let why = if app.computing() || app.status().error.is_none() { why } else { "no result: see the error" };
    placeholder_in(frame, app.theme(), area, title, why);
}

/// A titled panel saying `why` in muted words (any view's).
pub fn placeholder_in(frame: &mut Frame, theme: &super::theme::Theme, area: Rect, title: &str, why: &str) {
    let block = panel_in(theme, &[title], area.width);
    frame.render_widget(
        Paragraph::new(why.to_string()).wrap(Wrap { trim: true }).style(theme.fg(theme.muted)).block(block),
        area,
    );
}

/// The buffer as plain text, one line per row.
pub fn buffer_text(buffer: &Buffer) -> String {
    let area = buffer.area;
    let mut out = String::new();
    for y in 0..area.height {
        let mut line = String::new();
        for x in 0..area.width {
            line.push_str(buffer[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// The buffer with ANSI escape codes for colours and styles.
pub fn buffer_ansi(buffer: &Buffer) -> String {
    use ratatui::style::Color;
    fn sgr(color: Color, foreground: bool) -> String {
        let (base, bright, ext) = if foreground { (30, 90, 38) } else { (40, 100, 48) };
        match color {
            Color::Reset => format!("{}", if foreground { 39 } else { 49 }),
            Color::Black => format!("{base}"),
            Color::Red => format!("{}", base + 1),
            Color::Green => format!("{}", base + 2),
            Color::Yellow => format!("{}", base + 3),
            Color::Blue => format!("{}", base + 4),
            Color::Magenta => format!("{}", base + 5),
            Color::Cyan => format!("{}", base + 6),
            Color::Gray => format!("{}", base + 7),
            Color::DarkGray => format!("{bright}"),
            Color::LightRed => format!("{}", bright + 1),
            Color::LightGreen => format!("{}", bright + 2),
            Color::LightYellow => format!("{}", bright + 3),
            Color::LightBlue => format!("{}", bright + 4),
            Color::LightMagenta => format!("{}", bright + 5),
            Color::LightCyan => format!("{}", bright + 6),
            Color::White => format!("{}", bright + 7),
            Color::Indexed(i) => format!("{ext};5;{i}"),
            Color::Rgb(r, g, b) => format!("{ext};2;{r};{g};{b}"),
        }
    }
    let area = buffer.area;
    let mut out = String::new();
    for y in 0..area.height {
        let mut last: Option<Style> = None;
        for x in 0..area.width {
            let cell = &buffer[(x, y)];
            let style = cell.style();
            if last != Some(style) {
                let mut codes = vec!["0".to_string(), sgr(cell.fg, true), sgr(cell.bg, false)];
                if cell.modifier.contains(Modifier::BOLD) {
                    codes.push("1".into());
                }
                if cell.modifier.contains(Modifier::REVERSED) {
                    codes.push("7".into());
                }
                out.push_str(&format!("\x1b[{}m", codes.join(";")));
                last = Some(style);
            }
            out.push_str(cell.symbol());
        }
        out.push_str("\x1b[0m\n");
    }
    out
}
