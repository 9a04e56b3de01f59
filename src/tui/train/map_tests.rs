//! A train's map view: what it holds is what `backlash::train::map` gives, `u` and `v` compute
//! nothing, ⏎ takes the main view to the cursor's cell on its orbit, and Esc stops a map that
//! then goes on where it stopped.

use super::tests::{app, char_key, frame, key, settle, SIZES};
use super::*;
use crate::tui::jobs::{Job, Msg, Payload};
use backlash::map::Column;
use backlash::Control;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// The map lane's request among `jobs`.
fn map_request(jobs: &[Job]) -> Option<&Request> {
    jobs.iter().find(|j| j.lane == Lane::Map).and_then(|j| j.request.as_ref())
}

/// `=` with the axes typed over the old ones.
fn type_axes(a: &mut TrainApp, text: &str) {
    char_key(a, '=');
    a.on_key(KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL));
    for c in text.chars() {
        char_key(a, c);
    }
    key(a, KeyCode::Enter);
}

const AXES: &str = "omega=1:1.6:4 mesh.2.half_backlash=0.05:0.15:3";

#[test]
fn the_map_holds_the_librarys_rows_and_u_and_v_compute_nothing() {
    let mut a = app("idler_train");
    char_key(&mut a, 'm');
    assert_eq!(a.view(), TrainView::Map);
    // Opened with ω focused: over ω and the first mean torque, never ω twice.
    let opened = a.map_view().unwrap().spec.clone();
    assert_eq!((opened.x.key.as_str(), opened.y.key.as_str()), ("omega", "gear.driver.mean_torque"));
    type_axes(&mut a, AXES);
    let spec = a.map_view().unwrap().spec.clone();
    assert_eq!(format!("{} {}", spec.x, spec.y), AXES.replace("=1:", "=1.0:"));
    let jobs = a.clone().jobs();
    let Some(Request::TrainMap(key_asked, rows)) = map_request(&jobs) else { panic!("a map: {jobs:?}") };
    assert_eq!(rows, &[0, 1, 2]);
    settle(&mut a);
    let (held, whole) = a.map_rows().unwrap();
    assert!(whole && held.len() == 3);
    let control = Control::new();
    for r in held {
        let library =
            backlash::train::map::row(&key_asked.preset, &key_asked.solver, &spec, r.index, &control).unwrap();
        assert_eq!((r.y, r.cells.len()), (library.y, library.cells.len()), "row {}", r.index);
        for (mine, theirs) in r.cells.iter().zip(&library.cells) {
            let (m, t) = (mine.steady.as_ref().unwrap(), theirs.steady.as_ref().unwrap());
            assert_eq!((mine.x, m.period, m.final_state.clone()), (theirs.x, t.period, t.final_state.clone()));
            for j in 0..2 {
                let (mj, tj) = (&m.clearances[j], &t.clearances[j]);
                assert_eq!((mj.amplitude, mj.rattle.regime), (tj.amplitude, tj.rattle.regime), "row {}", r.index);
            }
        }
    }
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("train_map_{w}x{h}"), frame(&a, w, h));
    }
    // u: the second clearance's regime, from the same rows.
    char_key(&mut a, 'u');
    assert!(map_request(&a.clone().jobs()).is_none(), "u asks nothing of the map lane");
    assert!(frame(&a, 120, 40).contains("u2 regime over ω"));
    char_key(&mut a, 'v');
    assert_eq!(a.map_view().unwrap().measure, backlash::map::Measure::Amplitude);
    assert!(map_request(&a.clone().jobs()).is_none(), "nor does v");
    // The cursor's line reads the cell's u2 amplitude.
    let cell = a.map_cell(a.map_view().unwrap().cursor.0, a.map_view().unwrap().cursor.1).unwrap();
    let amplitude = cell.steady.as_ref().unwrap().clearances[1].amplitude;
    let shown = crate::tui::render::number::fit(amplitude, 9).unwrap();
    assert!(frame(&a, 200, 60).contains(&format!("amplitude {shown}")), "{shown}");
}

#[test]
fn enter_takes_the_main_view_to_the_cells_orbit() {
    let mut a = app("idler_train");
    char_key(&mut a, 'm');
    type_axes(&mut a, AXES);
    settle(&mut a);
    let before = a.map_view().unwrap().cursor;
    key(&mut a, KeyCode::Right);
    key(&mut a, KeyCode::Up);
    let cursor = a.map_view().unwrap().cursor;
    assert_eq!(cursor, ((before.0 + 1).min(3), (before.1 + 1).min(2)));
    let spec = a.map_view().unwrap().spec.clone();
    let cell = a.map_cell(cursor.0, cursor.1).unwrap().steady.clone().unwrap();
    key(&mut a, KeyCode::Enter);
    assert_eq!(a.view(), TrainView::Main);
    assert_eq!(a.preset().get("omega").unwrap(), spec.x.value(cursor.0));
    assert_eq!(a.preset().get("mesh.2.half_backlash").unwrap(), spec.y.value(cursor.1));
    assert_eq!(a.start(), Some(&cell.final_state[..]));
    // The main view's steady state there is the cell's orbit; the map is kept.
    settle(&mut a);
    let Some((Ok(main), true)) = a.main() else { panic!("a steady state") };
    let scale = cell.clearances[0].amplitude;
    assert!((main.steady.clearances[0].amplitude - scale).abs() <= 1e-9 * scale);
    char_key(&mut a, 'm');
    assert!(map_request(&a.clone().jobs()).is_none(), "the map does not depend on ω or the map's scalar");
}

#[test]
fn esc_stops_a_map_and_m_goes_on_where_it_stopped() {
    let mut a = app("idler_train");
    char_key(&mut a, 'm');
    type_axes(&mut a, AXES);
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Map).unwrap().clone();
    let Some(Request::TrainMap(key_asked, _)) = &job.request else { panic!("a map") };
    // The first row comes; then Esc.
    let row =
        backlash::train::map::row(&key_asked.preset, &key_asked.solver, &key_asked.spec, 0, &Control::new()).unwrap();
    let msg = |payload| Msg { lane: Lane::Map, ticket: job.ticket, payload, elapsed: Default::default() };
    assert!(a.on_message(msg(Payload::TrainMapRow(Box::new(row)))));
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.view(), TrainView::Map, "Esc stops the map first");
    let jobs = a.jobs();
    assert!(jobs.iter().any(|j| j.lane == Lane::Map && j.request.is_none()), "a cancel for the map");
    assert!(a.jobs().is_empty(), "and only once");
    let text = frame(&a, 200, 60);
    assert!(text.contains("stopped at 4/12 cells"), "{text}");
    // m twice: the rows not held.
    char_key(&mut a, 'm');
    char_key(&mut a, 'm');
    let jobs = a.clone().jobs();
    assert!(matches!(map_request(&jobs), Some(Request::TrainMap(_, rows)) if rows == &[1, 2]), "{jobs:?}");
    // Esc with nothing under way: back to the main view.
    settle(&mut a);
    assert!(a.map_rows().unwrap().1, "whole");
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.view(), TrainView::Main);
}

#[test]
fn axes_that_mean_nothing_are_refused_and_the_map_kept() {
    let mut a = app("idler_train");
    char_key(&mut a, 'm');
    let kept = a.map_view().unwrap().clone();
    for (typed, says) in [
        ("omega=1:2:4 omega=1:2:3", "the same scalar"),
        ("omega=1:2:4 mesh.9.half_backlash=0:1:3", "mesh"),
        ("omega=1:2:4", "two axes"),
        ("omega=1:2:2000 mesh.2.half_backlash=0:1:3", "at most"),
    ] {
        type_axes(&mut a, typed);
        assert_eq!(a.map_view(), Some(&kept), "{typed}");
        let error = a.status().error.clone().unwrap_or_default();
        assert!(error.starts_with("map axes kept: ") && error.contains(says), "{typed}: {error}");
        key(&mut a, KeyCode::Esc);
    }
}

#[test]
fn the_map_exports_every_measure_with_the_command_that_writes_it() {
    let dir = std::env::temp_dir().join(format!("backlash-train-map-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = app("idler_train");
    a.set_export_dir(dir.clone());
    char_key(&mut a, 'm');
    type_axes(&mut a, AXES);
    char_key(&mut a, 'e');
    assert!(a.status().error.as_deref().is_some_and(|e| e.contains("nothing to export yet")));
    settle(&mut a);
    char_key(&mut a, 'e');
    let text = std::fs::read_to_string(dir.join("idler_train-map.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "# map: x omega=1.0:1.6:4 y mesh.2.half_backlash=0.05:0.15:3 direction up");
    assert_eq!(
        lines[1],
        "# reproduce: backlash map --preset=idler_train --x=omega=1.0:1.6:4 --y=mesh.2.half_backlash=0.05:0.15:3 \
         --direction=up --method=exact"
    );
    let columns = Column::train_columns(2);
    let header: Vec<&str> = lines[2].split(',').collect();
    assert!(columns.iter().all(|c| header.contains(&c.name().as_str())), "{}", lines[2]);
    assert_eq!(lines.len(), 3 + 12, "a line per cell");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// table1_b01 as a train of one coordinate: its thresholds are the gear pair's, a fraction of a
/// second to trace.
fn one_coordinate_train() -> TrainApp {
    let text = r#"
name = "pair_train"
description = "table1_b01 as a one-coordinate train"
[train]
mass = [[1.0]]
damping = [[0.05]]
stiffness = [[0.0]]
mean_force = [0.005]
omega = 0.85
[[train.harmonics]]
order = 1
amplitude = [0.03]
phase = 0.0
[[train.clearances]]
direction = [1.0]
stiffness = 1.0
stiffness_ratio = 0.25
half_backlash = 0.1
[sweep]
from = 0.6
to = 1.1
points = 20
"#;
    let preset = backlash::train::file::parse(text, "test").unwrap();
    let (themes, _) = crate::tui::theme::load_all(None);
    TrainApp::new(preset, themes, 0, None)
}

#[test]
fn b_draws_the_librarys_thresholds_once_the_map_is_whole_and_esc_stops_them() {
    let mut a = one_coordinate_train();
    char_key(&mut a, 'm');
    type_axes(&mut a, "omega=0.5:0.8:4 mean_force.1=0:0.04:3");
    char_key(&mut a, 'b');
    // The map first; the thresholds after it.
    assert!(matches!(map_request(&a.clone().jobs()), Some(Request::TrainMap(..))));
    settle(&mut a);
    let Some(Ok(found)) = a.map_thresholds() else { panic!("threshold curves: {:?}", a.status().error) };
    // The one-coordinate train's back-side grazing curve is the gear pair's (traced independently by
    // the pair's continuation): every drawn point lies on the pair's polyline.
    let pair = backlash::preset::load("table1_b01", None).unwrap().model;
    let range = |k: &str, from, to| backlash::continuation::ParameterRange::new(k, from, to, &pair).unwrap();
    let (x, y) = (range("omega", 0.5, 0.8), range("mean_force", 0.0, 0.04));
    let settings = backlash::continuation::ContinuationSettings { max_points: 160, ..Default::default() };
    let control = Control::new();
    let kind = backlash::continuation::EventKind::GrazingBack;
    let expected = backlash::continuation::boundary(&pair, kind, &x, &y, [0.0, 0.0], &settings, &control).unwrap();
    let (_, drawn) = found.boundaries.iter().find(|(n, _)| n == "grazing back u1").expect("a back-side grazing");
    let counts: Vec<(&String, usize)> = found.boundaries.iter().map(|(n, b)| (n, b.curves.len())).collect();
    assert!(!drawn.curves.is_empty() && !expected.curves.is_empty(), "{counts:?} against {}", expected.curves.len());
    let segments: Vec<((f64, f64), (f64, f64))> = expected
        .curves
        .iter()
        .flat_map(|c| c.points.windows(2).map(|w| ((w[0].x / 0.3, w[0].y / 0.04), (w[1].x / 0.3, w[1].y / 0.04))))
        .collect();
    let off = |(px, py): (f64, f64)| {
        let along = |((ax, ay), (bx, by)): ((f64, f64), (f64, f64))| {
            let (dx, dy) = (bx - ax, by - ay);
            let t = (((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy).max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (px - ax - t * dx).hypot(py - ay - t * dy)
        };
        segments.iter().map(|s| along(*s)).fold(f64::INFINITY, f64::min)
    };
    for p in drawn.curves.iter().flat_map(|c| &c.points) {
        let d = off((p.x / 0.3, p.y / 0.04));
        assert!(d < 2e-3, "({}, {}) is {d:e} of the window from the pair's grazing curve", p.x, p.y);
    }
    let n: usize = found.boundaries.iter().map(|(_, b)| b.curves.len()).sum();
    assert!(frame(&a, 200, 60).contains(&format!("{n} threshold curves")));
    insta::assert_snapshot!("train_map_thresholds_120x40", frame(&a, 120, 40));
    // Hidden and shown again: held, nothing computed.
    char_key(&mut a, 'b');
    char_key(&mut a, 'b');
    assert!(map_request(&a.clone().jobs()).is_none());
    // On new axes, Esc while they are traced stops them.
    type_axes(&mut a, "omega=0.5:0.8:4 mean_force.1=0:0.03:3");
    settle_map_only(&mut a);
    let jobs = a.jobs();
    assert!(matches!(map_request(&jobs), Some(Request::TrainThresholds(_))), "{jobs:?}");
    key(&mut a, KeyCode::Esc);
    assert!(!a.map_view().unwrap().thresholds);
    assert_eq!(a.view(), TrainView::Map);
    let jobs = a.jobs();
    assert!(jobs.iter().any(|j| j.lane == Lane::Map && j.request.is_none()), "a cancel for the curves");
}

/// Computes the map alone (thresholds off while it runs, then on again).
fn settle_map_only(a: &mut TrainApp) {
    a.map.as_mut().unwrap().thresholds = false;
    settle(a);
    a.map.as_mut().unwrap().thresholds = true;
}
