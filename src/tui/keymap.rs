//! Every key of the view, once: a table of (keys, action, words) per context. The handler
//! looks keys up here, and the help popup, the footer and the key tables of docs/VIEW.md are
//! made from the same tables (a test compares the document with them), so they cannot drift.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

mod popups;
mod train;
pub use popups::{ATTRACTORS, CONFIRM, CONFIRM_RESET, HELP, INPUT, MESSAGE, PICKER, SCALES};
pub use train::{TRAIN, TRAIN_MAP};

/// What a key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Select the parameter above or below (or the entry of a list).
    Select,
    /// Five parameters up or down.
    Page,
    /// The first or the last parameter.
    Jump,
    /// Change the selected parameter by one step.
    Step,
    /// Change it by a coarse step.
    StepCoarse,
    Type,
    /// Select the method of this digit (1-based).
    Method,
    /// The next or previous method.
    CycleMethod,
    /// Show or hide a method's curves in the compare view (F-key or Alt and its digit).
    ToggleCurve,
    Compare,
    /// The Poincare view, the bifurcation diagram, the gear pair (each toggles with main).
    Poincare,
    Bifurcation,
    Gear,
    /// Open the attractor finder.
    Attractors,
    /// The parameter map view, and back.
    MapView,
    /// Move the map's cursor a cell, or five.
    MoveCursor,
    MoveCursorFar,
    /// The next or previous measure of the map.
    Measure,
    /// The map's threshold curves on or off.
    Thresholds,
    /// Move w to the next or previous fold or jump.
    Landmark,
    /// The frequency chart: the exact branch with its events, or the sweeps.
    ExactBranch,
    /// Start from rest.
    Rest,
    /// Add an item to the focused list, or remove the focused item.
    AddItem,
    RemoveItem,
    Presets,
    Save,
    Reset,
    Theme,
    HoldScales,
    Export,
    Help,
    Quit,
    /// Close the popup (or error box) that is open.
    Close,
    /// Take the typed text or the highlighted entry.
    Accept,
    /// Delete the last typed character.
    Erase,
    /// Delete all the typed text.
    EraseAll,
    /// The whole error or last message, wrapped.
    Message,
    /// A train's next or previous clearance: the one measured.
    Clearance,
    /// Open the y scales of the view's charts.
    Scales,
    /// Zoom the selected chart's y scale in or out, or pan it up or down.
    Zoom,
    Pan,
    /// A log scale on the selected chart, or linear again.
    LogScale,
    /// The selected chart's own scale again.
    OwnScale,
}

/// How a binding recognises a key event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trigger {
    /// The key with no Shift, Alt or Ctrl.
    Plain(KeyCode),
    /// The key with Shift, Alt or Ctrl.
    Modified(KeyCode),
    /// A character, whatever Shift says (Shift is how it was typed).
    Char(char),
    /// Any digit 1-9.
    Digit,
    /// Alt and a digit 1-9.
    AltDigit,
    /// A function key F1-F9.
    Function,
    /// Ctrl and a letter.
    Ctrl(char),
    /// The key with any modifiers (BackTab comes with Shift).
    Any(KeyCode),
}

impl Trigger {
    fn matches(self, key: &KeyEvent) -> bool {
        let modified = key.modifiers.intersects(KeyModifiers::SHIFT | KeyModifiers::ALT | KeyModifiers::CONTROL);
        let ctrl_or_alt = key.modifiers.intersects(KeyModifiers::ALT | KeyModifiers::CONTROL);
        match self {
            Trigger::Plain(code) => key.code == code && !modified,
            Trigger::Modified(code) => key.code == code && modified,
            Trigger::Char(c) => key.code == KeyCode::Char(c) && !ctrl_or_alt,
            Trigger::Digit => matches!(key.code, KeyCode::Char('1'..='9')) && !ctrl_or_alt,
            Trigger::AltDigit => {
                matches!(key.code, KeyCode::Char('1'..='9')) && key.modifiers.contains(KeyModifiers::ALT)
            }
            Trigger::Function => matches!(key.code, KeyCode::F(1..=9)),
            Trigger::Ctrl(c) => key.code == KeyCode::Char(c) && key.modifiers.contains(KeyModifiers::CONTROL),
            Trigger::Any(code) => key.code == code,
        }
    }
}

/// One row of a keymap.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    pub triggers: &'static [Trigger],
    pub action: Action,
    /// The keys as the help shows them.
    pub keys: &'static str,
    /// What the keys do, in words.
    pub words: &'static str,
    /// The footer's short hint (keys, words), where the binding has one.
    pub hint: Option<(&'static str, &'static str)>,
}

use Trigger::*;

const fn bind(
    triggers: &'static [Trigger],
    action: Action,
    keys: &'static str,
    words: &'static str,
    hint: Option<(&'static str, &'static str)>,
) -> Binding {
    Binding { triggers, action, keys, words, hint }
}

// Bindings the main view and a train's share.
const SELECT: Binding = bind(
    &[Plain(KeyCode::Up), Plain(KeyCode::Down), Char('k'), Char('j')],
    Action::Select,
    "↑ ↓ k j",
    "select a parameter",
    Some(("↑↓", "select")),
);
const PAGE: Binding = bind(
    &[Plain(KeyCode::PageUp), Plain(KeyCode::PageDown)],
    Action::Page,
    "PgUp PgDn",
    "five parameters up or down",
    None,
);
const JUMP: Binding = bind(
    &[Plain(KeyCode::Home), Plain(KeyCode::End)],
    Action::Jump,
    "Home End",
    "the first or the last parameter",
    None,
);
const RESET: Binding = bind(&[Char('r')], Action::Reset, "r", "reset to the loaded preset", None);
/// The gear pair's reset asks first: a letter typed with no field open never resets unseen.
const RESET_ASKS: Binding =
    bind(&[Char('r')], Action::Reset, "r", "reset to the loaded preset (asks first: y resets, n keeps)", None);
const THEME: Binding = bind(&[Char('t')], Action::Theme, "t", "next colour theme", Some(("t", "theme")));
const WHOLE_MESSAGE: Binding =
    bind(&[Char('E')], Action::Message, "E", "the whole error or last message, wrapped", None);
const HELP_KEY: Binding = bind(&[Char('?')], Action::Help, "?", "help: every key", Some(("?", "help")));
const QUIT: Binding = bind(&[Char('q')], Action::Quit, "q", "quit", Some(("q", "quit")));
const SCALES_KEY: Binding = bind(
    &[Char('y')],
    Action::Scales,
    "y",
    "set the charts' y scales: zoom, pan, type the bounds, log amplitude",
    Some(("y", "y scale")),
);
const QUIT_ANYWHERE: Binding = bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit, from anywhere", None);

/// The main and compare views.
pub const MAIN: &[Binding] = &[
    SELECT,
    PAGE,
    JUMP,
    bind(
        &[Plain(KeyCode::Left), Plain(KeyCode::Right), Char('h'), Char('l')],
        Action::Step,
        "← → h l",
        "change the selected parameter",
        Some(("←→", "change")),
    ),
    bind(
        &[Modified(KeyCode::Left), Modified(KeyCode::Right), Char('H'), Char('L')],
        Action::StepCoarse,
        "⇧← ⇧→ H L",
        "change it by coarse steps (Alt or Ctrl with an arrow too)",
        Some(("⇧", "coarse")),
    ),
    bind(
        &[Plain(KeyCode::Enter), Char('=')],
        Action::Type,
        "⏎ =",
        "type a value (checked against its range)",
        Some(("⏎", "type")),
    ),
    bind(
        &[Digit],
        Action::Method,
        "1-5",
        "method: exact, integration, perturbation, Ritz, harmonic balance",
        Some(("1-5", "method")),
    ),
    bind(
        &[Plain(KeyCode::Tab), Any(KeyCode::BackTab)],
        Action::CycleMethod,
        "Tab ⇧Tab",
        "the next or the previous method",
        None,
    ),
    bind(
        &[Function, AltDigit],
        Action::ToggleCurve,
        "F1-F5 Alt-1-5",
        "compare view: show or hide a method's curves (a click on its legend entry too)",
        None,
    ),
    bind(
        &[Char('f')],
        Action::Attractors,
        "f",
        "find the coexisting attractors at this ω (a grid of starts); ⏎ on one shows it",
        Some(("f", "attractors")),
    ),
    bind(
        &[Char(']'), Char('[')],
        Action::Landmark,
        "] [",
        "move ω to the next or previous fold or jump of the frequency response (the branch's events with w)",
        Some(("][", "fold")),
    ),
    bind(
        &[Char('w')],
        Action::ExactBranch,
        "w",
        "frequency chart: the exact branch (stable and unstable, folds and grazings marked) or the sweeps",
        Some(("w", "branch")),
    ),
    bind(&[Char('0')], Action::Rest, "0", "start from rest again (d0 = v0 = 0)", None),
    bind(
        &[Char('+')],
        Action::AddItem,
        "+",
        "add a harmonic, stage or k(t), e(t) term to the selected list (typed as on the command line)",
        None,
    ),
    bind(
        &[Char('-'), Plain(KeyCode::Delete)],
        Action::RemoveItem,
        "- Del",
        "remove the selected harmonic, stage or term",
        None,
    ),
    bind(
        &[Char('c')],
        Action::Compare,
        "c",
        "compare view: every method at ω and over the sweep range, and back",
        Some(("c", "compare")),
    ),
    bind(
        &[Char('x')],
        Action::Poincare,
        "x",
        "Poincaré section of the exact flow from (d0, v0), and back",
        Some(("x", "Poincaré")),
    ),
    bind(
        &[Char('b')],
        Action::Bifurcation,
        "b",
        "bifurcation diagram over the sweep range, and back",
        Some(("b", "bifurcation")),
    ),
    bind(
        &[Char('m')],
        Action::MapView,
        "m",
        "map: the steady state over ω and the selected parameter (rattle regime, amplitude, ...), and back",
        Some(("m", "map")),
    ),
    bind(
        &[Char('g')],
        Action::Gear,
        "g",
        "the gear pair: fs(u) with its polynomial fits, k(t) and e(t), and back",
        None,
    ),
    bind(
        &[Char('p')],
        Action::Presets,
        "p",
        "preset picker (the built-in presets and your own)",
        Some(("p", "presets")),
    ),
    bind(
        &[Char('s')],
        Action::Save,
        "s",
        "save the parameters, method and settings as a preset (asks before overwriting)",
        None,
    ),
    RESET_ASKS,
    THEME,
    bind(&[Char('a')], Action::HoldScales, "a", "hold the chart scales while sliders move, or autoscale", None),
    SCALES_KEY,
    bind(
        &[Char('e')],
        Action::Export,
        "e",
        "export what the view shows as CSV files, headed by what made them",
        Some(("e", "export")),
    ),
    WHOLE_MESSAGE,
    HELP_KEY,
    QUIT,
    bind(
        &[Plain(KeyCode::Esc)],
        Action::Close,
        "Esc",
        "close a popup or an error box, else stop a map under way behind the view (never quits)",
        None,
    ),
    QUIT_ANYWHERE,
];

/// The map view: the cursor has the arrows.
pub const MAP: &[Binding] = &[
    bind(
        &[
            Plain(KeyCode::Up),
            Plain(KeyCode::Down),
            Plain(KeyCode::Left),
            Plain(KeyCode::Right),
            Char('k'),
            Char('j'),
            Char('h'),
            Char('l'),
        ],
        Action::MoveCursor,
        "← → ↑ ↓ h l k j",
        "move the cursor to the next point of the map",
        Some(("←→↑↓", "cursor")),
    ),
    bind(
        &[
            Modified(KeyCode::Up),
            Modified(KeyCode::Down),
            Modified(KeyCode::Left),
            Modified(KeyCode::Right),
            Char('K'),
            Char('J'),
            Char('H'),
            Char('L'),
        ],
        Action::MoveCursorFar,
        "⇧ arrows, H L K J",
        "move it five points",
        None,
    ),
    bind(
        &[Plain(KeyCode::Enter)],
        Action::Accept,
        "⏎",
        "the main view at the cursor's cell: ω and the map's parameter set to its values, started on its orbit",
        Some(("⏎", "go there")),
    ),
    bind(&[Char('v'), Char('V')], Action::Measure, "v V", "the next or previous measure", Some(("v", "measure"))),
    bind(
        &[Char('b')],
        Action::Thresholds,
        "b",
        "the rattle thresholds: grazing and fold curves of the exact flow over the map, and off",
        None,
    ),
    bind(
        &[Char('=')],
        Action::Type,
        "=",
        "type the axes, x then y, as on the command line (omega=0.2:2:60 mean_force=0:0.02:30)",
        Some(("=", "axes")),
    ),
    bind(&[Digit], Action::Method, "1-5", "method (the map is computed with it)", None),
    bind(
        &[Plain(KeyCode::Tab), Any(KeyCode::BackTab)],
        Action::CycleMethod,
        "Tab ⇧Tab",
        "the next or previous method",
        None,
    ),
    bind(&[Char('p')], Action::Presets, "p", "preset picker", None),
    bind(&[Char('t')], Action::Theme, "t", "next colour theme", None),
    bind(&[Char('e')], Action::Export, "e", "export the map as CSV: every measure of every cell", None),
    bind(&[Char('E')], Action::Message, "E", "the whole error or last message, wrapped", None),
    bind(&[Char('?')], Action::Help, "?", "help: every key", Some(("?", "help"))),
    bind(&[Char('m')], Action::MapView, "m", "back to the main view", None),
    bind(
        &[Plain(KeyCode::Esc)],
        Action::Close,
        "Esc",
        "stop a map under way (its rows stay), else back to the main view",
        Some(("esc", "stop/back")),
    ),
    bind(&[Char('q')], Action::Quit, "q", "quit", Some(("q", "quit"))),
    bind(&[Ctrl('c')], Action::Quit, "Ctrl-C", "quit, from anywhere", None),
];

/// True for the trigger of a pair that moves forward: down, right, PgDn, End, Tab.
pub fn forward(trigger: Trigger) -> bool {
    matches!(
        trigger,
        Plain(KeyCode::Down | KeyCode::Right | KeyCode::PageDown | KeyCode::End | KeyCode::Tab)
            | Modified(KeyCode::Right)
            | Char('j' | 'l' | 'L' | ']' | 'v' | '+')
    )
}

/// The binding `key` triggers in `map`, and the trigger that matched.
pub fn lookup(map: &'static [Binding], key: &KeyEvent) -> Option<(&'static Binding, Trigger)> {
    map.iter().find_map(|b| b.triggers.iter().find(|t| t.matches(key)).map(|t| (b, *t)))
}

/// A key table of docs/VIEW.md (markdown), made from a keymap.
#[cfg(test)]
pub fn markdown_table(keys: &[Binding]) -> String {
    let mut out = String::from("| key | what |\n| --- | --- |\n");
    for b in keys {
        out.push_str(&format!("| {} | {} |\n", b.keys, b.words));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_documented_key_tables_are_the_keymap() {
        let view = include_str!("../../docs/VIEW.md");
        for (name, keys) in
            [("MAIN", MAIN), ("MAP", MAP), ("TRAIN", TRAIN), ("TRAIN_MAP", TRAIN_MAP), ("SCALES", SCALES)]
        {
            let table = markdown_table(keys);
            assert!(view.contains(&table), "docs/VIEW.md must hold this key table (keymap::{name}):\n{table}");
        }
    }

    #[test]
    fn every_trigger_reaches_its_own_binding() {
        for map in
            [MAIN, MAP, TRAIN, TRAIN_MAP, HELP, PICKER, ATTRACTORS, CONFIRM, CONFIRM_RESET, MESSAGE, INPUT, SCALES]
        {
            for b in map {
                for t in b.triggers {
                    let key = match *t {
                        Plain(code) => KeyEvent::new(code, KeyModifiers::NONE),
                        Modified(code) => KeyEvent::new(code, KeyModifiers::SHIFT),
                        Char(c) => KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE),
                        Digit => KeyEvent::new(KeyCode::Char('3'), KeyModifiers::NONE),
                        AltDigit => KeyEvent::new(KeyCode::Char('3'), KeyModifiers::ALT),
                        Function => KeyEvent::new(KeyCode::F(3), KeyModifiers::NONE),
                        Ctrl(c) => KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL),
                        Any(code) => KeyEvent::new(code, KeyModifiers::SHIFT),
                    };
                    let (found, _) = lookup(map, &key).unwrap();
                    assert_eq!(found.action, b.action, "{} is shadowed", b.keys);
                }
            }
        }
    }
}
