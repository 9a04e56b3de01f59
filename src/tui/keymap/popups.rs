//! The keys of the popups: help, the preset picker, the attractor finder, questions, a message,
//! the y scales and typing.

use super::Trigger::*;
use super::{bind, Action, Binding};
use ratatui::crossterm::event::KeyCode;

/// The help popup.
pub const HELP: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(
        &[Plain(KeyCode::Up), Plain(KeyCode::Down), Char('k'), Char('j')],
        Action::Select,
        "↑ ↓ k j",
        "scroll",
        Some(("↑↓", "scroll")),
    ),
    bind(&[Plain(KeyCode::PageUp), Plain(KeyCode::PageDown)], Action::Page, "PgUp PgDn", "scroll a page", None),
    bind(
        &[Plain(KeyCode::Esc), Char('?'), Char('q'), Plain(KeyCode::Enter)],
        Action::Close,
        "Esc ? q ⏎",
        "close help",
        Some(("esc", "close help")),
    ),
];

/// The preset picker.
pub const PICKER: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(
        &[Plain(KeyCode::Up), Plain(KeyCode::Down), Char('k'), Char('j')],
        Action::Select,
        "↑ ↓ k j",
        "choose a preset",
        Some(("↑↓", "choose")),
    ),
    bind(&[Plain(KeyCode::Home), Plain(KeyCode::End)], Action::Jump, "Home End", "the first or the last preset", None),
    bind(&[Plain(KeyCode::Enter)], Action::Accept, "⏎", "load the preset", Some(("⏎", "load"))),
    bind(
        &[Plain(KeyCode::Esc), Char('q'), Char('p')],
        Action::Close,
        "Esc q p",
        "close the picker",
        Some(("esc", "close")),
    ),
];

/// The attractor finder.
pub const ATTRACTORS: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(
        &[Plain(KeyCode::Up), Plain(KeyCode::Down), Char('k'), Char('j')],
        Action::Select,
        "↑ ↓ k j",
        "choose an attractor",
        Some(("↑↓", "choose")),
    ),
    bind(&[Plain(KeyCode::Enter)], Action::Accept, "⏎", "show it (start in its basin)", Some(("⏎", "show it"))),
    bind(
        &[Plain(KeyCode::Esc), Char('q'), Char('f')],
        Action::Close,
        "Esc q f",
        "close (stops a search under way)",
        Some(("esc", "close")),
    ),
];

/// A question: overwrite the preset?
pub const CONFIRM: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(&[Char('y'), Plain(KeyCode::Enter)], Action::Accept, "y ⏎", "yes, overwrite", Some(("y", "overwrite"))),
    bind(&[Char('n'), Plain(KeyCode::Esc)], Action::Close, "n Esc", "no, keep the file", Some(("n", "keep it"))),
];

/// A question: reset every parameter to the preset?
pub const CONFIRM_RESET: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(&[Char('y'), Plain(KeyCode::Enter)], Action::Accept, "y ⏎", "yes, reset to the preset", Some(("y", "reset"))),
    bind(
        &[Char('n'), Plain(KeyCode::Esc)],
        Action::Close,
        "n Esc",
        "no, keep the parameters",
        Some(("n", "keep them")),
    ),
];

/// A message in full.
pub const MESSAGE: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(
        &[Plain(KeyCode::Esc), Char('q'), Char('E'), Plain(KeyCode::Enter)],
        Action::Close,
        "Esc q E ⏎",
        "close",
        Some(("esc", "close")),
    ),
];

/// The y scales of the view's charts (the selected chart's border is highlighted).
pub const SCALES: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(
        &[Plain(KeyCode::Up), Plain(KeyCode::Down), Char('k'), Char('j'), Plain(KeyCode::Tab), Any(KeyCode::BackTab)],
        Action::Select,
        "↑ ↓ k j Tab",
        "the previous or the next chart",
        Some(("↑↓", "chart")),
    ),
    bind(&[Char('+'), Char('-')], Action::Zoom, "+ -", "zoom in (half the span) or out", Some(("+-", "zoom"))),
    bind(
        &[Plain(KeyCode::PageUp), Plain(KeyCode::PageDown), Modified(KeyCode::Up), Modified(KeyCode::Down)],
        Action::Pan,
        "PgUp PgDn ⇧↑ ⇧↓",
        "pan up or down a quarter of the span",
        Some(("PgUp PgDn", "pan")),
    ),
    bind(
        &[Plain(KeyCode::Enter), Char('=')],
        Action::Type,
        "⏎ =",
        "type the bounds: LO HI (nothing: the chart's own)",
        Some(("⏎", "type")),
    ),
    bind(&[Char('l')], Action::LogScale, "l", "log scale on a chart of amplitudes, or linear", Some(("l", "log"))),
    bind(
        &[Char('0'), Plain(KeyCode::Delete), Plain(KeyCode::Backspace)],
        Action::OwnScale,
        "0 Del ⌫",
        "the chart's own scale again",
        Some(("0", "own")),
    ),
    bind(
        &[Plain(KeyCode::Esc), Char('y'), Char('q')],
        Action::Close,
        "Esc y q",
        "done (the scales stay)",
        Some(("esc", "done")),
    ),
];

/// Typing a value or a name.
pub const INPUT: &[Binding] = &[
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit", None),
    bind(&[Plain(KeyCode::Enter)], Action::Accept, "⏎", "apply", Some(("⏎", "apply"))),
    bind(&[Plain(KeyCode::Esc)], Action::Close, "Esc", "cancel", Some(("esc", "cancel"))),
    bind(&[Plain(KeyCode::Backspace)], Action::Erase, "⌫", "delete a character", None),
    bind(&[Ctrl('u')], Action::EraseAll, "Ctrl-U", "delete the whole line", None),
];
