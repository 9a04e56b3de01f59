//! A train's view driven by keys and the worker: snapshots of each view and popup at the
//! four sizes, what each key changes, what is asked of the lanes, and the switch to a gear
//! pair's view and back.

use super::render;
use super::*;
use crate::tui::compute_train_now;
use crate::tui::jobs::{run, Job, Lane, Msg, Payload};
use crate::tui::layout::Screen;
use crate::tui::theme;
use backlash::preset::SweepRange;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;

/// A train's view with the built-in themes, its sweep over 1.0..2.0 in 21 points (periodic
/// all along on idler_train: its frames hold no chaotic band that rounding could move).
pub(super) fn app(name: &str) -> TrainApp {
    let (themes, _) = theme::load_all(None);
    let mut preset = backlash::train::file::find(name, None).unwrap().unwrap();
    preset.sweep = SweepRange { from: 1.0, to: 2.0, points: 21 };
    TrainApp::new(preset, themes, 0, Some("/home/user/.config/backlash/presets".into()))
}

pub(super) fn settle(app: &mut TrainApp) {
    compute_train_now(app);
    app.blank_timings();
}

pub(super) fn frame(app: &TrainApp, w: u16, h: u16) -> String {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    terminal.draw(|f| render::draw(f, app, &mut Screen::default())).unwrap();
    crate::tui::render::buffer_text(terminal.backend().buffer())
}

pub(super) fn key(app: &mut TrainApp, code: KeyCode) {
    app.on_key(KeyEvent::new(code, KeyModifiers::NONE));
}

pub(super) fn char_key(app: &mut TrainApp, c: char) {
    key(app, KeyCode::Char(c));
}

pub(super) const SIZES: [(u16, u16); 4] = [(60, 20), (80, 24), (120, 40), (200, 60)];

#[test]
fn each_view_and_popup_at_every_size() {
    let mut main = app("idler_train");
    settle(&mut main);
    let mut gear = app("idler_train");
    gear.toggle_gear();
    settle(&mut gear);
    let mut help = main.clone();
    help.open_help();
    let mut presets = main.clone();
    presets.open_presets();
    let mut typing = main.clone();
    key(&mut typing, KeyCode::Enter);
    let mut compare = app("idler_train");
    compare.toggle_view(TrainView::Compare);
    settle(&mut compare);
    let mut section = app("idler_train");
    section.toggle_view(TrainView::Poincare);
    settle(&mut section);
    let mut diagram = app("idler_train");
    diagram.toggle_view(TrainView::Bifurcation);
    settle(&mut diagram);
    let views = [
        ("main", &main),
        ("gear", &gear),
        ("help", &help),
        ("presets", &presets),
        ("input", &typing),
        ("compare", &compare),
        ("poincare", &section),
        ("bifurcation", &diagram),
    ];
    for (w, h) in SIZES {
        for (name, a) in views {
            insta::assert_snapshot!(format!("train_{name}_{w}x{h}"), frame(a, w, h));
        }
    }
    for (name, a) in views.into_iter().filter(|(_, a)| a.popup().is_none()) {
        assert_lists_what_it_draws(a, name);
    }
    // The y scale strip over the frequency response in log, its border highlighted.
    let mut scaled = main.clone();
    char_key(&mut scaled, 'y');
    key(&mut scaled, KeyCode::Down);
    char_key(&mut scaled, 'l');
    let (_, screen) = drawn(&scaled, 120, 40);
    let plot = screen.plots.iter().find(|p| p.name == "train-frequency").unwrap();
    assert!(plot.y_decades, "a log scale");
    insta::assert_snapshot!("train_scales_80x24", frame(&scaled, 80, 24));
    // Typed bounds: the chart is drawn on them, a refusal keeps the typing.
    key(&mut scaled, KeyCode::Enter);
    for c in "0.01 2".chars() {
        char_key(&mut scaled, c);
    }
    key(&mut scaled, KeyCode::Enter);
    let (_, screen) = drawn(&scaled, 120, 40);
    let plot = screen.plots.iter().find(|p| p.name == "train-frequency").unwrap();
    assert!((plot.y[0] - -2.0).abs() < 1e-12 && (plot.y[1] - 2f64.log10()).abs() < 1e-12, "{:?}", plot.y);
    key(&mut scaled, KeyCode::Enter);
    scaled.on_key(KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL));
    for c in "0 2".chars() {
        char_key(&mut scaled, c);
    }
    key(&mut scaled, KeyCode::Enter);
    assert!(matches!(scaled.popup(), Some(TrainPopup::ScaleBounds { text, .. }) if text == "0 2"));
    key(&mut scaled, KeyCode::Esc);
    char_key(&mut scaled, '0');
    char_key(&mut scaled, 'y');
    assert!(scaled.popup().is_none() && !scaled.y_scales().is_set("train-frequency"));
}

/// A frame and where its plots went.
fn drawn(app: &TrainApp, w: u16, h: u16) -> (String, Screen) {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).unwrap();
    let mut screen = Screen::default();
    terminal.draw(|f| render::draw(f, app, &mut screen)).unwrap();
    (crate::tui::render::buffer_text(terminal.backend().buffer()), screen)
}

/// The scale popup lists the charts the view draws by name, and nothing else.
fn assert_lists_what_it_draws(a: &TrainApp, name: &str) {
    let (_, screen) = drawn(a, 120, 40);
    let shown: std::collections::BTreeSet<&str> = screen.plots.iter().map(|p| p.name).collect();
    let listed: std::collections::BTreeSet<&str> = a.charts().iter().map(|c| c.name).collect();
    assert_eq!(listed, shown, "{name}");
}

#[test]
fn a_matrix_train_and_a_second_clearance() {
    let mut a = app("chain_unilateral");
    settle(&mut a);
    insta::assert_snapshot!("chain_unilateral_120x40", frame(&a, 120, 40));
    // `u` measures the next clearance: the idler's second mesh.
    let mut b = app("idler_train");
    settle(&mut b);
    char_key(&mut b, 'u');
    assert_eq!(b.clearance(), 1);
    let text = frame(&b, 120, 40);
    assert!(text.contains("u2 amplitude over ω"), "{text}");
    assert!(text.contains("Phase plane u2, u2'"), "{text}");
    assert!(text.contains("u2 single-sided A 0.03065 ◂"), "{text}");
    char_key(&mut b, 'u');
    assert_eq!(b.clearance(), 0, "two clearances: u wraps round");
}

/// The readout says what the library says, digit for digit at its width.
#[test]
fn the_readout_is_the_steady_state() {
    let mut a = app("idler_train");
    settle(&mut a);
    let Some((Ok(main), true)) = a.main() else { panic!("a current steady state") };
    let steady = &main.steady;
    let expected = backlash::train::steady::steady(
        &a.preset().train,
        None,
        false,
        &backlash::train::steady::TrainSolver::default(),
        &backlash::Control::new(),
    )
    .unwrap();
    assert_eq!(steady.period, expected.period);
    let text = frame(&a, 120, 40);
    for (j, c) in expected.clearances.iter().enumerate() {
        let amplitude = crate::tui::render::number::fit(c.amplitude, 8).unwrap();
        assert!(text.contains(&format!("u{} single-sided A {amplitude}", j + 1)), "{text}");
    }
    let mean = crate::tui::render::number::fit(expected.clearances[0].mean, 8).unwrap();
    assert!(text.contains(&format!("mean {mean}")), "{text}");
}

/// 1 2 5 and Tab choose the method of the steady state and the sweeps; 3 and 4 (perturbation,
/// Ritz) say why not; a result by another method is not current, and one by harmonic balance
/// shows its check and its own motion.
#[test]
fn a_method_key_recomputes_by_that_method() {
    let mut a = app("idler_train");
    settle(&mut a);
    char_key(&mut a, '3');
    assert_eq!(a.method(), "exact");
    assert!(a.status().message.as_deref().unwrap().contains("one-coordinate"), "{:?}", a.status());
    assert!(a.clone().jobs().is_empty(), "a refused method asks nothing");
    char_key(&mut a, '5');
    assert_eq!(a.method(), "hbm");
    let lanes: Vec<Lane> = a.clone().jobs().iter().filter(|j| j.request.is_some()).map(|j| j.lane).collect();
    assert_eq!(lanes, vec![Lane::Point, Lane::Curve], "both the steady state and the sweep");
    assert!(a.main().is_some_and(|(_, current)| !current), "the exact result is not harmonic balance's");
    settle(&mut a);
    let Some((Ok(main), true)) = a.main() else { panic!("a current steady state") };
    assert!(main.steady.balance.is_some());
    // The motion drawn is the series': its u1 at t = 0 is the answer's.
    let (u0, _) = a.preset().train.gap(0, &main.states[0]);
    let want = a.preset().train.gap(0, &nalgebra::DVector::from_column_slice(&main.steady.final_state)).0;
    assert!((u0 - want).abs() < 1e-12, "{u0} against {want}");
    let text = frame(&a, 120, 40);
    assert!(text.contains("exact: orbit") && text.contains("gear train · hbm"), "{text}");
    // Tab goes on to the next that takes a train (exact), ⇧Tab back.
    key(&mut a, KeyCode::Tab);
    assert_eq!(a.method(), "exact");
    assert!(a.main().is_some_and(|(_, current)| current), "held: exact's result comes back at once");
    key(&mut a, KeyCode::BackTab);
    assert_eq!(a.method(), "hbm");
    char_key(&mut a, '2');
    assert_eq!(a.method(), "integration");
}

/// A change asks only the lanes it touches; a result for other parameters is never current.
#[test]
fn a_change_asks_only_what_it_touches() {
    let mut a = app("idler_train");
    settle(&mut a);
    assert!(a.jobs().is_empty(), "everything held");
    // w: the point result only (a sweep does not depend on w).
    let before = a.preset().train.omega;
    key(&mut a, KeyCode::Right);
    let w = a.preset().train.omega;
    assert!((w / before - 10f64.powf(0.05)).abs() < 1e-12, "{before} -> {w}");
    let jobs = a.jobs();
    assert_eq!(jobs.iter().map(|j| j.lane).collect::<Vec<_>>(), vec![Lane::Point]);
    let Some((_, current)) = a.main() else { panic!("the old result is still shown") };
    assert!(!current, "the result for the old w is not current");
    assert!(frame(&a, 120, 40).contains("updating…"));
    // A message for an older ticket is dropped.
    let stale = Msg { lane: Lane::Point, ticket: 0, payload: Payload::Progress(1, 2), elapsed: Duration::ZERO };
    assert!(!a.on_message(stale));
    // Back to the old w: held, nothing to compute.
    key(&mut a, KeyCode::Left);
    assert!((a.preset().train.omega - before).abs() < 1e-12);
    let jobs = a.jobs();
    assert!(jobs.iter().all(|j| j.request.is_none()), "held: the lane is only stopped");
    assert!(a.main().is_some_and(|(_, current)| current));
    // A mesh's stiffness: both lanes.
    let row = a.rows().iter().position(|r| matches!(r, Row::Parameter(p) if p.key == "mesh.1.stiffness")).unwrap();
    a.focus = row;
    key(&mut a, KeyCode::Right);
    let jobs = a.jobs();
    let lanes: Vec<Lane> = jobs.iter().filter(|j| j.request.is_some()).map(|j| j.lane).collect();
    assert_eq!(lanes, vec![Lane::Point, Lane::Curve]);
    // Until the new sweep's rows come, the old one is drawn as not current, first thing in
    // its title, at every size.
    let shown = a.sweep().unwrap();
    assert!(!shown.current && shown.complete);
    for (w, h) in SIZES {
        let text = frame(&a, w, h);
        assert!(text.matches("updating…").count() >= 3, "{w}x{h}: every chart and the readout say so\n{text}");
    }
    // Its first row arrives: the chart is the new sweep's, so far.
    let sweep = jobs.iter().find(|j| j.lane == Lane::Curve).unwrap();
    let mut first = None;
    let send = |m: Msg| {
        if first.is_none() {
            if let Payload::TrainSweepRow(_) = m.payload {
                first = Some(m)
            }
        }
    };
    let cell = std::sync::Mutex::new(send);
    let control = backlash::Control::new();
    // Stop the run once a row is sent: the test needs one.
    run(sweep, &control, &|m| {
        let is_row = matches!(m.payload, Payload::TrainSweepRow(_));
        (cell.lock().unwrap())(m);
        if is_row {
            control.cancel();
        }
    });
    let _ = cell.into_inner();
    assert!(a.on_message(first.expect("a row of the sweep")));
    let shown = a.sweep().unwrap();
    assert!(shown.current && !shown.complete && shown.rows.len() == 1);
    assert!(frame(&a, 120, 40).contains("sweeping"), "{}", frame(&a, 120, 40));
}

/// `w`: the exact branch over the sweep range, with chain_unilateral's two Neimark-Sacker
/// points and its grazing marked and listed (the stable period-4 orbit rest reaches at the
/// second beside it).
#[test]
fn the_exact_branch_of_a_train_marks_its_events() {
    let mut a = app("chain_unilateral");
    a.preset.sweep = SweepRange { from: 0.55, to: 0.7, points: 21 };
    a.preset.set("omega", 0.6186).unwrap();
    char_key(&mut a, 'w');
    assert!(a.branch_shown());
    let jobs = a.jobs();
    assert!(matches!(
        jobs.iter().find(|j| j.lane == Lane::Curve).and_then(|j| j.request.as_ref()),
        Some(Request::TrainBranch(_))
    ));
    for job in jobs {
        let messages = std::sync::Mutex::new(Vec::new());
        run(&job, &backlash::Control::new(), &|m| messages.lock().unwrap().push(m));
        for m in messages.into_inner().unwrap() {
            a.on_message(m);
        }
    }
    a.blank_timings();
    let shown = a.exact_branch().unwrap();
    assert!(shown.current && shown.end.is_some_and(|e| e.contains("other end")));
    let ns: Vec<f64> = shown
        .events
        .iter()
        .filter(|e| e.kind == backlash::train::branch::TrainEventKind::NeimarkSacker)
        .map(|e| e.parameter)
        .collect();
    assert_eq!(ns.len(), 2, "{ns:?}");
    let text = frame(&a, 120, 40);
    assert!(text.contains("N-S 0.5819 0.6186") && text.contains("◎ Neimark-Sacker"), "{text}");
    insta::assert_snapshot!("train_branch_120x40", text);
    assert_lists_what_it_draws(&a, "branch");
    insta::assert_snapshot!("train_branch_80x24", frame(&a, 80, 24));
    // Back to the sweeps: the branch is kept for coming back.
    char_key(&mut a, 'w');
    assert!(!a.branch_shown());
    char_key(&mut a, 'w');
    assert!(a.jobs().iter().all(|j| j.request.is_none()), "held");
}

#[test]
fn a_gear_pairs_key_says_it_does_not_work_here() {
    let mut a = app("idler_train");
    char_key(&mut a, 'a');
    let message = a.status().message.clone().unwrap_or_default();
    assert!(message.starts_with("a: not in a gear train's view yet"), "{message}");
    char_key(&mut a, 'z');
    assert!(a.status().message.is_none(), "a key of no view says nothing");
}

#[test]
fn typed_values_are_checked_and_refused_whole() {
    let mut a = app("idler_train");
    let row = a.rows().iter().position(|r| matches!(r, Row::Parameter(p) if p.key == "gear.idler.inertia")).unwrap();
    a.focus = row;
    let before = a.preset().train.clone();
    key(&mut a, KeyCode::Enter);
    for c in "-0.5".chars() {
        char_key(&mut a, c);
    }
    key(&mut a, KeyCode::Enter);
    let error = a.status().error.clone().unwrap_or_default();
    assert!(error.contains("gear.idler.inertia") && error.contains("> 0"), "{error}");
    assert_eq!(a.preset().train, before, "a refused value changes nothing");
    // A good one is taken, and the train assembled again.
    key(&mut a, KeyCode::Enter);
    for c in "0.25".chars() {
        char_key(&mut a, c);
    }
    key(&mut a, KeyCode::Enter);
    assert!(a.status().error.is_none());
    assert_eq!(a.preset().get("gear.idler.inertia").unwrap(), 0.25);
    assert_ne!(a.preset().train.mass, before.mass);
    // Text that is no number.
    key(&mut a, KeyCode::Enter);
    char_key(&mut a, 'x');
    key(&mut a, KeyCode::Enter);
    assert!(a.status().error.as_deref().is_some_and(|e| e.contains("not a number")));
    // A damping steps down to zero and stops there.
    let row = a.rows().iter().position(|r| matches!(r, Row::Parameter(p) if p.key == "mesh.1.damping")).unwrap();
    a.focus = row;
    // A hundredth of 0.05 a step, ten a coarse one: 0.05 is 10 coarse steps down.
    for _ in 0..9 {
        a.on_key(KeyEvent::new(KeyCode::Left, KeyModifiers::SHIFT));
    }
    assert!((a.preset().get("mesh.1.damping").unwrap() - 0.005).abs() < 1e-15);
    for _ in 0..3 {
        a.on_key(KeyEvent::new(KeyCode::Left, KeyModifiers::SHIFT));
    }
    assert_eq!(a.preset().get("mesh.1.damping").unwrap(), 0.0);
    assert!(a.status().error.is_none());
    // r: the loaded preset again.
    char_key(&mut a, 'r');
    assert_eq!(a.preset().train, app("idler_train").preset().train);
}

/// The picker opens a gear pair's view from a train's and a train's from a pair's.
#[test]
fn the_picker_switches_between_pairs_and_trains() {
    let mut a = app("idler_train");
    a.open_presets();
    let pair = a.picker().iter().position(|e| e.name() == "table1_b01").unwrap();
    a.popup = Some(TrainPopup::Presets { selected: pair });
    key(&mut a, KeyCode::Enter);
    match a.take_switch() {
        Some(Switch::Pair(p)) => assert_eq!(p.name, "table1_b01"),
        None => panic!("a pair's preset opens the pair's view"),
    }
    // A train of the picker loads in place.
    a.open_presets();
    let train = a.picker().iter().position(|e| e.name() == "loose_gears").unwrap();
    a.popup = Some(TrainPopup::Presets { selected: train });
    key(&mut a, KeyCode::Enter);
    assert_eq!(a.preset().name, "loose_gears");
    assert!(a.take_switch().is_none());
    // From a pair's view: the trains are listed and picked.
    let mut pair_app = crate::tui::tests::app("table1_b01");
    pair_app.open_presets();
    let at = pair_app.picker().iter().position(|e| e.name == "chain_unilateral").unwrap();
    assert!(pair_app.picker()[at].description.starts_with("gear train"));
    for _ in 0..at {
        pair_app.on_key(KeyEvent::new(KeyCode::Down, KeyModifiers::NONE));
    }
    pair_app.on_key(KeyEvent::new(KeyCode::Enter, KeyModifiers::NONE));
    assert_eq!(pair_app.take_train().map(|t| t.name), Some("chain_unilateral".to_string()));
}

/// The worker's own messages for a cancelled train job: none.
#[test]
fn a_cancelled_job_sends_nothing() {
    let a = app("idler_train");
    let key = crate::tui::jobs::train::TrainCurveKey::new(&a.preset().train, a.preset().sweep, &TrainSolver::default());
    let job = Job { lane: Lane::Curve, ticket: 1, request: Some(Request::TrainSweep(key)) };
    let control = backlash::Control::new();
    control.cancel();
    let sent = std::sync::Mutex::new(0);
    run(&job, &control, &|_| *sent.lock().unwrap() += 1);
    assert_eq!(*sent.lock().unwrap(), 0);
}

/// `e` writes the steady state and the sweep in the command line's formats; each file's
/// `# reproduce:` line, run, writes the same rows (a changed scalar goes as `--set`).
#[test]
fn an_export_is_what_its_command_line_writes() {
    let folder = std::env::temp_dir().join(format!("backlash-train-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    let mut a = app("idler_train");
    a.set_export_dir(folder.clone());
    char_key(&mut a, 'e');
    assert!(a.status().error.as_deref().is_some_and(|e| e.contains("nothing to export yet")), "before any result");
    let row = a.rows().iter().position(|r| matches!(r, Row::Parameter(p) if p.key == "mesh.1.damping")).unwrap();
    a.focus = row;
    key(&mut a, KeyCode::Left);
    settle(&mut a);
    char_key(&mut a, 'e');
    assert!(a.status().error.is_none(), "{:?}", a.status().error);
    let rows =
        |text: &str| -> Vec<String> { text.lines().filter(|l| !l.starts_with('#')).map(str::to_string).collect() };
    for (name, kind) in [("steady", "train_steady"), ("sweep", "train_sweep")] {
        let path = folder.join(format!("idler_train-{name}.csv"));
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with(&format!("# backlash.{kind}/1")), "{text}");
        let line = text.lines().nth(1).unwrap();
        assert!(line.contains("--set=mesh.1.damping=0.0495"), "{line}");
        let again = folder.join(format!("{name}-again.csv"));
        crate::tui::tests::reproduce(&text, &again);
        assert_eq!(rows(&text), rows(&std::fs::read_to_string(&again).unwrap()), "{name}");
    }
    // By harmonic balance: the command names the method and writes the same rows.
    char_key(&mut a, '5');
    settle(&mut a);
    char_key(&mut a, 'e');
    let text = std::fs::read_to_string(folder.join("idler_train-steady.csv")).unwrap();
    assert!(text.lines().nth(1).unwrap().contains("--method=hbm"), "{text}");
    let again = folder.join("hbm-again.csv");
    crate::tui::tests::reproduce(&text, &again);
    assert_eq!(rows(&text), rows(&std::fs::read_to_string(&again).unwrap()));
    let _ = std::fs::remove_dir_all(&folder);
}

/// `s` saves the train in the user's folder (made where missing), which reads back to the
/// same train; an existing name asks first, and `n` keeps the file.
#[test]
fn a_saved_train_reads_back_and_an_existing_one_is_asked_for() {
    let root = std::env::temp_dir().join(format!("backlash-train-save-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let folder = root.join("presets");
    let mut a = app("idler_train");
    a.user_presets = Some(folder.clone());
    let row = a.rows().iter().position(|r| matches!(r, Row::Parameter(p) if p.key == "gear.idler.inertia")).unwrap();
    a.focus = row;
    key(&mut a, KeyCode::Right);
    let save = |a: &mut TrainApp, name: &str| {
        char_key(a, 's');
        for c in name.chars() {
            char_key(a, c);
        }
        key(a, KeyCode::Enter);
    };
    save(&mut a, "my_idler");
    let path = folder.join("my_idler.toml");
    assert!(a.status().message.as_deref().is_some_and(|m| m.contains("saved")), "{:?}", a.status());
    let back = backlash::train::file::parse(&std::fs::read_to_string(&path).unwrap(), "saved").unwrap();
    assert_eq!(back.train, a.preset().train);
    assert_eq!(back.name, "my_idler");
    // Again: asked, and n keeps the file as it was.
    let before = std::fs::read_to_string(&path).unwrap();
    key(&mut a, KeyCode::Right);
    save(&mut a, "my_idler");
    assert!(matches!(a.popup(), Some(TrainPopup::Overwrite { .. })));
    char_key(&mut a, 'n');
    assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
    save(&mut a, "my_idler");
    char_key(&mut a, 'y');
    assert_ne!(std::fs::read_to_string(&path).unwrap(), before);
    // A name that is no file name is refused.
    save(&mut a, "../x");
    assert!(a.status().error.as_deref().is_some_and(|e| e.contains("letters, digits")));
    let _ = std::fs::remove_dir_all(&root);
}
