//! The exact branch in the frequency chart (`w`): asked of the curve lane instead of the
//! sweeps and held, drawn as it comes, its events marked at their located values, and a
//! readout whose orbit count agrees with what the exact sweeps reach.

use super::super::app::App;
use super::super::jobs::{BranchKey, Lane, Msg, Payload, Request};
use super::super::render;
use super::super::render::plot::probe::{column_of, row_of};
use super::views::{computed, SIZES};
use super::{draw, focus_on, frame, press, reproduce};
use backlash::continuation::{Branch, EventKind};
use backlash::response::Curve;
use ratatui::crossterm::event::KeyCode;

/// The stored branch of table1_b01 over its sweep range.
fn stored() -> Branch {
    computed("b01-branch").exact_branch().and_then(|b| b.branch).cloned().expect("the fixture holds the branch")
}

/// Sends what the curve lane would for its current ticket.
fn send(a: &mut App, ticket: u64, payload: Payload) {
    assert!(a.on_message(Msg { lane: Lane::Curve, ticket, payload, elapsed: Default::default() }));
}

/// table1_b01 with `w` pressed and `found` sent as the curve lane would send it.
fn showing(found: Result<Branch, String>) -> App {
    let mut a = computed("b01-exact");
    press(&mut a, KeyCode::Char('w'));
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Curve).unwrap();
    let Some(Request::Branch(key)) = &job.request else { panic!("{:?}", job.request) };
    send(&mut a, job.ticket, Payload::Branch(key.clone(), Box::new(found)));
    a
}

#[test]
fn branch_view_snapshots() {
    let a = computed("b01-branch");
    for (w, h) in SIZES {
        insta::assert_snapshot!(format!("branch_{w}x{h}"), frame(&a, w, h));
    }
}

/// `w` asks the curve lane for the branch (whatever w and the method, from the initial
/// state over the sweep range), draws its rows as they come, and `w` again shows the sweeps
/// with nothing recomputed either way.
#[test]
fn w_switches_the_frequency_chart_to_the_exact_branch_and_back() {
    let mut a = computed("b01-exact");
    assert!(a.needs().is_empty());
    press(&mut a, KeyCode::Char('w'));
    assert!(a.branch_shown());
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Curve).expect("the branch is asked for");
    let Some(Request::Branch(key)) = &job.request else { panic!("{:?}", job.request) };
    assert_eq!(*key, BranchKey::new(a.model(), *a.sweep(), a.initial()));
    assert_eq!(key.model.omega, 1.0, "the branch does not depend on w");
    let ticket = job.ticket;
    assert!(frame(&a, 120, 40).contains("continuing the exact orbit…"));
    let branch = stored();
    for row in &branch.rows[..50] {
        send(&mut a, ticket, Payload::BranchRow(Box::new(row.clone())));
    }
    let text = frame(&a, 120, 40);
    assert!(text.contains("Exact branch, 50 points…"), "{text}");
    let narrow = frame(&a, 60, 20);
    assert!(narrow.contains("branch 50…"), "the count stays where room is short\n{narrow}");
    assert!(text.contains("branch continuing…"), "the readout waits for the whole branch\n{text}");
    send(&mut a, ticket, Payload::Branch(key.clone(), Box::new(Ok(branch.clone()))));
    assert!(!a.busy(Lane::Curve));
    let text = frame(&a, 200, 60);
    assert!(text.contains("2 folds") && text.contains("1 grazing b+"), "{text}");
    // Neither w nor the method changes the branch.
    focus_on(&mut a, "ω");
    press(&mut a, KeyCode::Right);
    a.select_method(3);
    assert!(!a.needs().contains(&Lane::Curve), "{:?}", a.needs());
    a.select_method(0);
    press(&mut a, KeyCode::Left);
    let _ = a.jobs();
    // Back to the sweeps, held all along; and to the branch, held.
    press(&mut a, KeyCode::Char('w'));
    assert!(!a.needs().contains(&Lane::Curve));
    assert!(frame(&a, 120, 40).contains("Frequency response"));
    press(&mut a, KeyCode::Char('w'));
    assert!(!a.needs().contains(&Lane::Curve));
    // An error is final and says why, in the chart.
    let b = showing(Err("reaches no periodic orbit".into()));
    let text = frame(&b, 120, 40);
    assert!(text.contains("no exact branch from (d0, v0) at ω0 = 0.6"), "{text}");
    assert!(text.contains("reaches no"), "{text}");
    assert!(b.needs().is_empty(), "final until the inputs change");
}

/// Every event's glyph sits on the cell of its located (w, A), or, where another event's glyph
/// has that cell, one cell beside it (both show); the title counts them.
#[test]
fn events_are_marked_where_they_were_located() {
    let a = computed("b01-branch");
    let events = stored().events;
    assert!(events.len() >= 4);
    let glyphs: Vec<String> = render::branch::EVENT_GLYPHS.iter().map(|(_, g)| g.to_string()).collect();
    for (w, h) in SIZES {
        let (buffer, screen) = draw(&a, w, h);
        let plot = screen.plots.iter().find(|p| p.name == "frequency").unwrap();
        for e in &events {
            let at = (column_of(plot, e.parameter) as u16, row_of(plot, e.orbit.point.amplitude) as u16);
            let symbol = buffer[at].symbol().to_string();
            let own = render::branch::EVENT_GLYPHS.iter().find(|(k, _)| *k == e.kind).unwrap().1.to_string();
            let other = events.iter().any(|o| {
                o.kind != e.kind
                    && (column_of(plot, o.parameter), row_of(plot, o.orbit.point.amplitude))
                        == (at.0 as i64, at.1 as i64)
            });
            let beside = [at.0 - 1, at.0 + 1].iter().any(|&x| buffer[(x, at.1)].symbol() == own);
            assert!(glyphs.contains(&symbol), "{w}x{h}: {e:?} at `{symbol}`");
            assert!(symbol == own || (other && beside), "{w}x{h}: {e:?} at `{symbol}`, not beside it either");
        }
    }
}

/// The readout's count of stable orbits at w is what the exact sweeps reach there: one orbit
/// where the up and down sweeps agree, two where they differ (hysteresis).
#[test]
fn the_orbit_count_agrees_with_the_exact_sweeps() {
    let mut a = showing(Ok(stored()));
    // The exact sweeps, held behind the branch.
    let response = a.curve().and_then(|c| c.response).cloned().unwrap();
    let up: Vec<_> = response.points.iter().filter(|p| p.curve == Curve::UP).collect();
    let (mut one, mut two) = (0, 0);
    for p in up {
        let down = response.points.iter().find(|q| q.curve == Curve::DOWN && q.omega == p.omega).unwrap();
        let reached = if (p.amplitude - down.amplitude).abs() <= 1e-6 * p.amplitude { 1 } else { 2 };
        let at = a.orbits_at(p.omega).unwrap();
        assert_eq!(at.stable, reached, "ω = {}: {at:?}", p.omega);
        assert!(at.orbits >= at.stable && at.orbits % 2 == 1, "ω = {}: {at:?}", p.omega);
        if reached == 1 {
            one += 1;
        } else {
            two += 1;
        }
    }
    assert!(one > 10 && two > 5, "both regions covered: {one} and {two} frequencies");
    // At each fold the two orbits that meet there are one: two orbits in all, three just
    // inside the hysteresis interval, one just outside.
    let folds: Vec<f64> = a.branch_events().iter().filter(|e| e.kind == EventKind::Fold).map(|e| e.parameter).collect();
    let (lower, upper) = (folds[0], folds[1]);
    for (w, orbits, stable) in
        [(lower, 2, 1), (lower * (1.0 + 1e-9), 3, 2), (lower * (1.0 - 1e-9), 1, 1), (upper, 2, 1)]
    {
        let at = a.orbits_at(w).unwrap();
        assert_eq!((at.orbits, at.stable), (orbits, stable), "ω = {w}: the fold's own orbit is not stable");
    }
    assert_eq!(a.orbits_at(upper * (1.0 - 1e-9)).unwrap().orbits, 3);
    assert_eq!(a.orbits_at(upper * (1.0 + 1e-9)).unwrap().orbits, 1);
    // `]` moves w onto the next event, and the readout says so.
    let w = a.model().omega;
    press(&mut a, KeyCode::Char(']'));
    let next = a.branch_events().into_iter().find(|e| e.parameter > w).unwrap().clone();
    assert_eq!(a.model().omega, next.parameter);
    let text = frame(&a, 120, 40);
    assert!(text.contains("at ω "), "{text}");
}

/// `e` with the branch shown writes it as `backlash branch` does, headed by the command line
/// that makes it again; run, that line writes the same rows.
#[test]
fn the_branch_exports_with_the_command_that_makes_it() {
    let dir = std::env::temp_dir().join(format!("backlash-branch-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = computed("b01-branch");
    a.set_export_dir(dir.clone());
    press(&mut a, KeyCode::Char('e'));
    let name = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with("-branch.csv"))
        .unwrap_or_else(|| panic!("no branch file: {:?}", a.status()));
    let ours = std::fs::read_to_string(&name).unwrap();
    assert!(ours.contains(&format!("# {}", backlash::format::DocumentKind::Branch.tag())), "{ours}");
    let again = dir.join("again.csv");
    let line = reproduce(&ours, &again);
    let rows = |text: &str| -> Vec<String> {
        text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("parameter,")).map(str::to_string).collect()
    };
    let theirs = std::fs::read_to_string(&again).unwrap();
    assert_eq!(rows(&ours).len(), stored().rows.len());
    assert_eq!(rows(&ours), rows(&theirs), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `e` while the branch is under way writes the rest and says the branch is not in it.
#[test]
fn an_export_during_the_branch_says_it_is_left_out() {
    let dir = std::env::temp_dir().join(format!("backlash-branch-partial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut a = computed("b01-exact");
    a.set_export_dir(dir.clone());
    press(&mut a, KeyCode::Char('w'));
    let jobs = a.jobs();
    let job = jobs.iter().find(|j| j.lane == Lane::Curve).unwrap();
    send(&mut a, job.ticket, Payload::BranchRow(Box::new(stored().rows[0].clone())));
    press(&mut a, KeyCode::Char('e'));
    let message = a.status().message.clone().unwrap_or_default();
    assert!(message.starts_with("exported ") && message.ends_with("not whole yet: not exported"), "{message}");
    let branch_files = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with("-branch.csv"));
    assert_eq!(branch_files.count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Orbits of another period (a second followed branch) are counted apart, and where the
/// first branch ends at w its last orbit counts though another branch follows it in the rows.
#[test]
fn each_followed_branch_counts_with_its_own_period_and_end() {
    let mut branch = stored();
    let second: Vec<_> = branch
        .rows
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r.branch = 1;
            r.point.period = Some(2);
            r
        })
        .collect();
    let end = branch.rows.last().unwrap().parameter;
    branch.rows.extend(second);
    let a = showing(Ok(branch));
    let at = a.orbits_at(0.65).unwrap();
    assert_eq!((at.orbits, at.stable, at.others.clone()), (1, 1, vec![(2, 1)]), "{at:?}");
    let at = a.orbits_at(end).unwrap();
    assert_eq!((at.orbits, at.others.clone()), (1, vec![(2, 1)]), "both branches end at ω = {end}: {at:?}");
    let text = frame(&a, 120, 40);
    assert!(text.contains(" period-2"), "the readout names them\n{text}");
}

/// A turning row just past its fold (unstable, yet the extreme of the rows) leaves the
/// stretch from the row before to the fold on the stable side: still two stable orbits just
/// inside the hysteresis interval.
#[test]
fn the_stretch_to_a_fold_has_the_stability_of_its_side() {
    let mut branch = stored();
    let upper = branch.events.iter().filter(|e| e.kind == EventKind::Fold).map(|e| e.parameter).fold(0.0, f64::max);
    let rows = &mut branch.rows;
    let turns = (1..rows.len() - 1)
        .filter(|&k| (rows[k].parameter - rows[k - 1].parameter) * (rows[k + 1].parameter - rows[k].parameter) < 0.0);
    let turn =
        turns.min_by(|&i, &j| (rows[i].parameter - upper).abs().total_cmp(&(rows[j].parameter - upper).abs())).unwrap();
    assert!(rows[turn].parameter < upper && upper - rows[turn].parameter < 1e-3, "the turn row is by the fold");
    rows[turn].point.stable = Some(false);
    let a = showing(Ok(branch));
    let inside = a.orbits_at(0.5 * (upper + a.exact_branch().unwrap().rows[turn].parameter)).unwrap();
    assert_eq!((inside.orbits, inside.stable), (3, 2), "{inside:?}");
}

/// The compare view keeps its sweeps: `w` there asks nothing and the readout waits for
/// nothing.
#[test]
fn the_compare_view_keeps_its_sweeps_with_w_on() {
    let mut a = computed("b01-compare-0.7");
    let _ = a.jobs();
    press(&mut a, KeyCode::Char('w'));
    assert!(!a.branch_shown());
    assert!(!a.needs().contains(&Lane::Curve));
    let text = frame(&a, 120, 40);
    assert!(!text.contains("continuing"), "{text}");
    assert!(a.status().message.as_deref().unwrap_or_default().contains("in the main view"));
}
