//! A train's compare, Poincaré and bifurcation views: what they hold is what the library's
//! calls give, what they draw says so, and a change asks only what it touches.

use super::tests::{app, char_key, frame, key, settle};
use super::*;
use crate::tui::jobs::Job;
use backlash::response::{Directions, SweepRequest};
use backlash::train::steady::{sweep, TrainMethod};
use backlash::Control;
use nalgebra::DVector;
use ratatui::crossterm::event::KeyCode;

fn request(app: &TrainApp) -> SweepRequest {
    let s = app.preset().sweep;
    SweepRequest { from: s.from, to: s.to, points: s.points, directions: Directions::Both }
}

/// The lanes a set of jobs computes something on.
fn asked(jobs: &[Job]) -> Vec<Lane> {
    jobs.iter().filter(|j| j.request.is_some()).map(|j| j.lane).collect()
}

/// `c`: every method at w and each train method's sweep, the same as the library's; the
/// table's counts are theirs; `u` and coming back to the main view compute nothing.
#[test]
fn the_compare_view_holds_every_methods_sweep() {
    let mut a = app("idler_train");
    char_key(&mut a, 'c');
    assert_eq!(a.view(), TrainView::Compare);
    let jobs = a.clone().jobs();
    assert_eq!(asked(&jobs), vec![Lane::Point, Lane::Curve], "no map lane in the compare view");
    let Some(Request::TrainSweeps(keys)) = jobs.iter().find(|j| j.lane == Lane::Curve).and_then(|j| j.request.clone())
    else {
        panic!("the compare view's sweeps")
    };
    let order: Vec<&str> = keys.iter().map(|k| k.solver.method.name()).collect();
    assert_eq!(order, ["exact", "hbm", "integration"], "cheapest first");
    settle(&mut a);
    assert!(a.jobs().is_empty(), "everything held");
    let train = a.preset().train.clone();
    let control = Control::new();
    let sweeps = a.method_sweeps();
    assert_eq!(sweeps.iter().map(|m| m.name).collect::<Vec<_>>(), ["exact", "integration", "hbm"]);
    let exact = sweep(&train, &request(&a), &TrainSolver::default(), &control).unwrap();
    for m in &sweeps {
        let Some(Ok(rows)) = m.rows else { panic!("{}: a sweep", m.name) };
        let solver = TrainSolver::named(m.name, &[]).unwrap();
        let library = sweep(&train, &request(&a), &solver, &control).unwrap();
        assert_eq!(rows.len(), library.len(), "{}", m.name);
        for (r, l) in rows.iter().zip(&library) {
            let (r, l) = (r.steady.as_ref().unwrap(), l.steady.as_ref().unwrap());
            assert_eq!((r.omega, r.clearances[0].amplitude), (l.omega, l.clearances[0].amplitude), "{}", m.name);
        }
        // The integration row's counts, as `compare --from --to` gives them.
        if m.name == "integration" {
            let counts = backlash::train::compare::agreement(&library, &exact, 0);
            let text = frame(&a, 200, 60);
            let line = text.lines().find(|l| l.contains("│integration ")).unwrap_or_else(|| panic!("{text}"));
            let cells: Vec<&str> = line.split_whitespace().collect();
            assert!(cells.contains(&counts.verified.to_string().as_str()), "{line}");
            assert!(cells.contains(&counts.rows.to_string().as_str()), "{line}");
        }
    }
    // The methods at w: the library's own comparison.
    let (rows, current) = a.comparison().unwrap();
    assert!(current);
    let library = backlash::train::compare::compare(&train, None, &control);
    for (r, l) in rows.iter().zip(&library) {
        assert_eq!(r.method, l.method);
        let amplitude = |c: &backlash::train::compare::TrainComparison| {
            c.steady.as_ref().map(|s| s.clearances[0].amplitude).map_err(|e| e.clone())
        };
        assert_eq!(amplitude(r), amplitude(l), "{}", r.method);
    }
    // The one-coordinate methods say why in their rows.
    let text = frame(&a, 120, 40);
    assert!(text.contains("one of the paper's one-coordinate methods"), "{text}");
    // `e` writes the table as `backlash compare` does, with the command that writes it.
    let dir = std::env::temp_dir().join(format!("backlash-train-compare-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    a.set_export_dir(dir.clone());
    char_key(&mut a, 'e');
    let written = std::fs::read_to_string(dir.join("idler_train-compare.csv")).unwrap();
    let expected = backlash::train::table::compare_csv(&train, a.comparison().unwrap().0);
    let (first, rest) = expected.split_once('\n').unwrap();
    let reproduce = "# reproduce: backlash compare --preset=idler_train --format=csv";
    assert_eq!(written, format!("{first}\n{reproduce}\n{rest}"));
    std::fs::remove_dir_all(&dir).unwrap();
    // Another clearance: drawn from what is held.
    char_key(&mut a, 'u');
    assert!(a.jobs().is_empty(), "the clearance measured changes no computation");
    assert!(frame(&a, 120, 40).contains("u2 amplitude"));
    // Back to the main view: its sweep (the exact one) is held already.
    char_key(&mut a, 'c');
    assert_eq!(a.view(), TrainView::Main);
    assert_eq!(asked(&a.jobs()), vec![Lane::Point], "the main view's steady state only");
}

/// The readout of the compare view is the chosen method's entry there, and says when it is
/// for other parameters; a new w asks the point lane only.
#[test]
fn the_compare_view_readout_follows_the_table() {
    let mut a = app("idler_train");
    char_key(&mut a, 'c');
    settle(&mut a);
    let (found, current) = a.shown_steady().unwrap();
    assert!(current);
    let (rows, _) = a.comparison().unwrap();
    let exact = rows.iter().find(|c| c.method == "exact").unwrap();
    assert_eq!(found.unwrap().clearances[0].amplitude, exact.steady.as_ref().unwrap().clearances[0].amplitude);
    key(&mut a, KeyCode::Right);
    assert_eq!(asked(&a.jobs()), vec![Lane::Point], "a sweep does not depend on w");
    let (_, current) = a.shown_steady().unwrap();
    assert!(!current);
    let text = frame(&a, 120, 40);
    assert!(text.matches("updating…").count() >= 2, "the table and the readout say so\n{text}");
}

/// `x`: the exact flow's section from rest, the library's points; a new w makes it not current.
#[test]
fn the_section_is_the_exact_flows() {
    let mut a = app("idler_train");
    char_key(&mut a, 'x');
    assert_eq!(a.view(), TrainView::Poincare);
    settle(&mut a);
    let (points, whole, current) = a.section().unwrap();
    assert!(whole && current);
    use crate::tui::jobs::{SECTION_POINTS, SECTION_TRANSIENT};
    let library = backlash::train::section::poincare(
        &a.preset().train,
        None,
        SECTION_TRANSIENT,
        SECTION_POINTS,
        TrainMethod::Exact,
        &Control::new(),
    )
    .unwrap();
    assert_eq!(points.len(), library.len());
    // Chunks restart the run at t = 0 from the state at nT (the forcing has period T): the
    // same points to round-off.
    let scale = library.iter().map(|z| z.amax()).fold(0.0, f64::max);
    let worst = points.iter().zip(&library).map(|(p, l)| (p - l).amax()).fold(0.0, f64::max);
    assert!(worst <= 1e-9 * scale, "section points differ by {worst:e} (scale {scale:e})");
    key(&mut a, KeyCode::Right);
    assert_eq!(asked(&a.jobs()), vec![Lane::Point, Lane::Map]);
    assert!(!a.section().is_some_and(|(_, _, current)| current));
    char_key(&mut a, 'x');
    assert_eq!(a.view(), TrainView::Main);
}

/// `b`: the diagram over the sweep range both ways, the library's columns; it does not
/// depend on w, so a new w asks nothing of the map lane.
#[test]
fn the_diagram_is_the_librarys() {
    let mut a = app("idler_train");
    char_key(&mut a, 'b');
    settle(&mut a);
    let (columns, whole, current) = a.diagram().unwrap();
    assert!(whole && current);
    use crate::tui::jobs::{DIAGRAM_SAMPLES, DIAGRAM_TRANSIENT};
    let library = backlash::train::section::bifurcation(
        &a.preset().train,
        &request(&a),
        None,
        (DIAGRAM_TRANSIENT, DIAGRAM_SAMPLES),
        TrainMethod::Exact,
        &Control::new(),
    )
    .unwrap();
    assert_eq!(columns.len(), library.len());
    for l in &library {
        let c = columns.iter().find(|c| c.omega == l.omega && c.direction == l.direction).unwrap();
        assert_eq!(c.points, l.points, "ω = {} {:?}", l.omega, l.direction);
    }
    let text = frame(&a, 120, 40);
    assert!(text.contains("up sweep") && text.contains("down sweep"), "{text}");
    key(&mut a, KeyCode::Right);
    assert_eq!(asked(&a.jobs()), vec![Lane::Point], "the diagram does not depend on w");
    assert!(a.diagram().is_some_and(|(_, _, current)| current));
}

/// `f`: the attractors of the library's search, in a popup; ⏎ starts the steady state in the
/// chosen one's basin (only the point lane computes), `0` from rest again; Esc during a
/// search stops it.
#[test]
fn the_attractor_finder_starts_in_a_basin() {
    // chain_unilateral at w = 0.7: the resonant orbit and the small one beside it.
    let mut a = app("chain_unilateral");
    a.preset.train.omega = 0.7;
    settle(&mut a);
    char_key(&mut a, 'f');
    assert!(matches!(a.popup(), Some(TrainPopup::Attractors { .. })));
    let jobs = a.clone().jobs();
    assert_eq!(asked(&jobs), vec![Lane::Attractors]);
    // Esc while it runs: the lane is stopped.
    let mut stopped = a.clone();
    let _ = stopped.jobs();
    key(&mut stopped, KeyCode::Esc);
    let jobs = stopped.jobs();
    assert!(jobs.iter().any(|j| j.lane == Lane::Attractors && j.request.is_none()), "a cancel for the search");
    assert!(stopped.jobs().is_empty(), "and only once");
    settle(&mut a);
    let found = a.attractors().unwrap().unwrap().clone();
    let library = backlash::train::attractors::attractors(
        &a.preset().train,
        0,
        crate::tui::jobs::ATTRACTOR_GRID,
        &TrainSolver::default().search,
        &Control::new(),
    )
    .unwrap();
    let shares =
        |f: &backlash::train::attractors::TrainAttractors| f.attractors.iter().map(|x| x.share).collect::<Vec<_>>();
    assert_eq!(shares(&found), shares(&library));
    for (w, h) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("train_attractors_{w}x{h}"), frame(&a, w, h));
    }
    // The first attractor's basin: the resonant orbit, which rest does not reach (↓ then ↑
    // comes back to it).
    key(&mut a, KeyCode::Down);
    key(&mut a, KeyCode::Up);
    key(&mut a, KeyCode::Enter);
    assert!(a.popup().is_none());
    assert_eq!(a.start(), Some(&found.attractors[0].start[..]));
    assert_eq!(asked(&a.clone().jobs()), vec![Lane::Point], "the start changes the steady state only");
    settle(&mut a);
    let Some((Ok(main), true)) = a.main() else { panic!("a steady state from the basin") };
    let expected = &found.attractors[0].steady;
    assert_eq!(main.steady.period, expected.period);
    let scale = expected.clearances[0].amplitude;
    assert!((main.steady.clearances[0].amplitude - scale).abs() <= 1e-9 * scale);
    assert!(frame(&a, 120, 40).contains("an attractor's basin (0: rest)"));
    // The section starts in that basin too: its points gather on that orbit's fixed point
    // (period 1), far from the other attractor's, which the section from rest would show.
    char_key(&mut a, 'x');
    settle(&mut a);
    let (points, _, current) = a.section().unwrap();
    assert!(current);
    let units = a.preset().train.units();
    let farthest = |state: &[f64]| {
        let fixed = DVector::from_column_slice(state);
        points.iter().map(|z| (z - &fixed).component_div(&units).amax()).fold(0.0, f64::max)
    };
    let (mine, other) = (farthest(&expected.final_state), farthest(&found.attractors[1].steady.final_state));
    assert!(mine < 1e-2 && other > 0.1, "{mine:e} from the chosen orbit, {other:e} from the other");
    char_key(&mut a, 'x');
    char_key(&mut a, '0');
    assert_eq!(a.start(), None);
}
