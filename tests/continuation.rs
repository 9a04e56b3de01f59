//! The exact continuation against what is known without it: inside the clearance and in full
//! contact the orbit is linear, so its grazings have closed forms; the folds sit inside the
//! exact sweeps' jumps; a doubling's branch is the one the flow settles on; Liouville holds
//! along every branch.

use crate::common;

use backlash::continuation::{boundary, branch, ContinuationSettings, EventKind, ParameterRange};
use backlash::response::{Curve, Directions, SweepRequest};
use backlash::{methods, preset, Control, Model};

fn follow(model: &Model, key: &str, from: f64, to: f64) -> backlash::continuation::Branch {
    let p = ParameterRange::new(key, from, to, model).unwrap();
    branch(model, &p, [0.0, 0.0], &ContinuationSettings::default(), &Control::new(), &|_| {}).unwrap()
}

/// The exact sweeps up and down over from..to, from rest.
fn exact_sweeps(model: &Model, from: f64, to: f64, points: usize) -> backlash::response::FrequencyResponse {
    let exact = methods::build_with("exact", &[]).unwrap();
    let request = SweepRequest { from, to, points, directions: Directions::Both };
    backlash::sweep::frequency_response(exact.as_ref(), model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap()
}

/// The squared frequency at which a linear orbit of stiffness k (per inertia) has amplitude
/// A under Fp sin(w t) with damping c: (k - s)^2 + c^2 s = (Fp / A)^2, the root above
/// resonance.
fn linear_grazing(k: f64, c: f64, force: f64, amplitude: f64) -> f64 {
    let b = 2.0 * k - c * c;
    let q = k * k - (force / amplitude).powi(2);
    ((b + (b * b - 4.0 * q).sqrt()) / 2.0).sqrt()
}

fn first(b: &backlash::continuation::Branch, kind: EventKind) -> f64 {
    b.events.iter().filter(|e| e.kind == kind).map(|e| e.parameter).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn grazings_of_linear_orbits_are_their_closed_forms() {
    // Inside the clearance (stiffness alpha K): mean Fm / (alpha K), grazing b+ when the
    // amplitude reaches b+ - mean; coming down in w from 1.5 the first event is that touch.
    let inner = common::table1(0.1, 1.5);
    let b = follow(&inner, "omega", 1.5, 0.75);
    let want = linear_grazing(0.25, 0.05, 0.03, 0.1 - 0.02);
    let got = first(&b, EventKind::GrazingDrive);
    assert!((got - want).abs() < 1e-9 * want, "drive: {got} against {want}");
    // The back side of an asymmetric clearance: Fm < 0 puts the mean at -0.02, so the
    // orbit touches -b- = -0.1 first, while b+ = 0.15 is still far.
    let back = Model { mean_force: -0.005, drive_clearance: 0.15, back_clearance: 0.1, ..inner.clone() };
    let b = follow(&back, "omega", 1.5, 0.75);
    let got = first(&b, EventKind::GrazingBack);
    assert!((got - want).abs() < 1e-9 * want, "back: {got} against {want}");
    assert!(b.events.iter().all(|e| e.kind != EventKind::GrazingDrive || e.parameter < got), "{:?}", b.events);
    // In full drive contact (stiffness K, equilibrium Fm / K + (1 - alpha) b = 0.125): the
    // orbit separates from the flank once its amplitude reaches 0.025.
    let contact = Model { mean_force: 0.05, ..common::table1(0.1, 3.0) };
    let b = follow(&contact, "omega", 3.0, 1.2);
    let want = linear_grazing(1.0, 0.05, 0.03, 0.125 - 0.1);
    let got = first(&b, EventKind::GrazingDrive);
    assert!((got - want).abs() < 1e-9 * want, "contact: {got} against {want}");
}

#[test]
fn a_grazing_boundary_is_the_closed_form_along_its_whole_length() {
    let model = common::table1(0.1, 0.85);
    let x = ParameterRange::new("omega", 0.6, 1.1, &model).unwrap();
    let y = ParameterRange::new("mean_force", 0.0, 0.01, &model).unwrap();
    let found = boundary(
        &model,
        EventKind::GrazingDrive,
        &x,
        &y,
        [0.0, 0.0],
        &ContinuationSettings::default(),
        &Control::new(),
    )
    .unwrap();
    // The inner orbit's grazing: Fm / (alpha K) + A(w) = b+.
    let inner = found.curves.iter().find(|c| c.points.iter().all(|p| p.amplitude < 0.1 + 1e-12)).expect("the curve");
    assert!(inner.points.len() > 10);
    for p in &inner.points {
        let amplitude = 0.03 / ((0.25 - p.x * p.x).powi(2) + (0.05 * p.x).powi(2)).sqrt();
        let gap = p.y / 0.25 + amplitude - 0.1;
        assert!(gap.abs() < 1e-9 * 0.1, "({}, {}): {gap:e}", p.x, p.y);
    }
    use backlash::continuation::CurveEnd;
    assert_eq!(inner.ends, [CurveEnd::Window, CurveEnd::Window], "it crosses the window");
}

#[test]
fn folds_sit_in_the_jumps_and_on_their_curve() {
    let model = common::table1(0.1, 0.6);
    let b = follow(&model, "omega", 0.6, 1.1);
    let folds: Vec<f64> = b.events.iter().filter(|e| e.kind == EventKind::Fold).map(|e| e.parameter).collect();
    assert_eq!(folds.len(), 2, "{:?}", b.events);
    // The exact sweeps jump between neighbouring points that bracket the folds.
    let sweeps = exact_sweeps(&model, 0.6, 1.1, 801);
    let jump = |curve: Curve| {
        let points: Vec<_> = sweeps.points.iter().filter(|p| p.curve == curve).collect();
        let w =
            points.windows(2).find(|w| w[0].amplitude.max(w[1].amplitude) > 2.0 * w[0].amplitude.min(w[1].amplitude));
        let w = w.expect("a jump");
        (w[0].omega.min(w[1].omega), w[0].omega.max(w[1].omega))
    };
    let (up, down) = (jump(Curve::UP), jump(Curve::DOWN));
    assert!(up.0 <= folds[1] && folds[1] <= up.1, "upper fold {} outside the up sweep's jump {up:?}", folds[1]);
    assert!(down.0 <= folds[0] && folds[0] <= down.1, "lower fold {} outside the down sweep's jump {down:?}", folds[0]);
    // The fold curve over (w, C) passes through both folds at C = 0.05.
    let x = ParameterRange::new("omega", 0.6, 1.1, &model).unwrap();
    let y = ParameterRange::new("damping", 0.04, 0.06, &model).unwrap();
    let curves =
        boundary(&model, EventKind::Fold, &x, &y, [0.0, 0.0], &ContinuationSettings::default(), &Control::new())
            .unwrap();
    for fold in folds {
        let through = curves.curves.iter().any(|c| {
            c.points.windows(2).any(|w| {
                let (a, b) = (w[0], w[1]);
                if (a.y - 0.05) * (b.y - 0.05) > 0.0 || a.y == b.y {
                    return false;
                }
                let w_at = a.x + (b.x - a.x) * (0.05 - a.y) / (b.y - a.y);
                (w_at - fold).abs() < 1e-5
            })
        });
        assert!(through, "no fold curve through w = {fold} at C = 0.05: {:?}", curves.curves.len());
    }
}

#[test]
fn doublings_on_kahraman_singh_lead_to_the_orbit_the_flow_settles_on() {
    let model = preset::load("kahraman_singh", None).unwrap().model;
    let p = ParameterRange::new("omega", 0.3, 0.65, &model).unwrap();
    let settings = ContinuationSettings { follow_doubling: true, ..ContinuationSettings::default() };
    let b = branch(&model, &p, [0.0, 0.0], &settings, &Control::new(), &|_| {}).unwrap();
    let doublings: Vec<f64> =
        b.events.iter().filter(|e| e.kind == EventKind::PeriodDoubling).map(|e| e.parameter).collect();
    assert!(doublings.len() >= 2, "{:?}", b.events);
    let doubled: Vec<_> = b.rows.iter().filter(|r| r.point.period == Some(2)).collect();
    assert!(!doubled.is_empty(), "{:?}", b.ends);
    // Between the two doublings the exact flow settles on a period-2 orbit on that branch.
    let w = 0.5 * (doublings[0] + doublings[1]);
    let here = Model { omega: w, ..model.clone() };
    let near = doubled.iter().min_by(|a, b| (a.parameter - w).abs().total_cmp(&(b.parameter - w).abs())).unwrap();
    let start = backlash::Start { state: near.point.state, ..backlash::Start::default() };
    let steady = methods::build_with("exact", &[]).unwrap().steady(&here, &start, &Control::new()).unwrap();
    assert_eq!(steady.period, Some(2));
}

#[test]
fn stage_boundaries_are_touches_of_the_stage_knot() {
    let model = preset::load("clutch_damper_asymmetric", None).unwrap().model;
    let b = follow(&model, "omega", 0.1, 2.5);
    let stages: Vec<_> = b.events.iter().filter(|e| e.kind == EventKind::StageBoundary).collect();
    assert!(!stages.is_empty(), "{:?}", b.events);
    for e in stages {
        // No transmission error: u = d, and the orbit's largest d is the stage's breakpoint.
        assert_eq!(e.knot, Some(8.0));
        assert!((e.orbit.point.max - 8.0).abs() < 1e-9 * 8.0, "max {} at w = {}", e.orbit.point.max, e.parameter);
    }
}

/// Liouville along every row: det M = exp(-(C/I) n T), so a complex pair of multipliers has
/// modulus exp(-(C/I) n T / 2) < 1 and no Neimark-Sacker bifurcation can happen.
#[test]
fn every_branch_row_obeys_liouville() {
    let model = common::table1(0.1, 0.6);
    let b = follow(&model, "omega", 0.6, 1.1);
    assert!(b.rows.len() > 50);
    for r in &b.rows {
        let [m1, m2] = r.multipliers;
        let det = (m1[0] * m2[0] - m1[1] * m2[1], m1[0] * m2[1] + m1[1] * m2[0]);
        let period = std::f64::consts::TAU / r.parameter;
        let want = (-0.05 * period).exp();
        assert!((det.0 - want).abs() < 1e-9 && det.1.abs() < 1e-9, "w = {}: det {det:?} vs {want}", r.parameter);
    }
    assert!(b.events.iter().all(|e| e.kind != EventKind::NeimarkSacker));
    // The branch covers the range and goes round both folds onto the unstable part.
    assert!(b.rows.iter().any(|r| r.point.stable == Some(false)));
    assert!(b.ends[0].contains("reached the range's other end"), "{:?}", b.ends);
}

#[test]
fn bad_input_is_refused_in_one_line() {
    let model = common::table1(0.1, 0.6);
    for (text, needle) in [
        ("nonsense=0:1", "unknown parameter"),
        ("omega=0.6:0.6", "an empty range"),
        ("damping=-1:0.1", "damping"),
        ("omega=0.6", "expected KEY=FROM:TO"),
    ] {
        let e = ParameterRange::parse(text, &model).unwrap_err().to_string();
        assert!(e.contains(needle) && !e.contains('\n'), "{text}: {e}");
    }
    let free_play = preset::load("free_play", None).unwrap().model;
    let p = ParameterRange::new("omega", 0.3, 2.0, &free_play).unwrap();
    let e = branch(&free_play, &p, [0.0, 0.0], &ContinuationSettings::default(), &Control::new(), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("reaches no periodic orbit at omega = 0.3") && e.contains("Lyapunov"), "{e}");
}

/// At a low mean force the orbit touches the back knot with a rate within the rounding of u:
/// the exact stepping must cross there, not return to the same instant (it looped for minutes).
#[test]
fn a_branch_through_a_touch_at_the_rounding_reaches_its_end() {
    let mut model = preset::load("table1_b01", None).unwrap().model;
    model.set("mean_force", 0.01).unwrap();
    let b = follow(&model, "omega", 0.2, 2.0);
    let last = b.rows.last().unwrap().parameter;
    assert!((last - 2.0).abs() < 1e-9 || b.rows.iter().any(|r| (r.parameter - 2.0).abs() < 1e-9), "{:?}", b.ends);
    assert!(b.ends.iter().all(|e| !e.contains("stalled")), "{:?}", b.ends);
}

/// The model's own value of the continued parameter is overridden from FROM on, so it
/// changes nothing: the same rows and events whatever it was (the view's branch, made with
/// w = 1, and `backlash branch --set omega=0.8` agree row for row).
#[test]
fn the_continued_parameters_own_value_changes_nothing() {
    let at = |w: f64| follow(&common::table1(0.1, w), "omega", 0.6, 1.1);
    let (a, b) = (at(0.8), at(1.7));
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.events, b.events);
    // Nor the model's own x and y for a boundary in (x, y).
    let curves = |w: f64, force: f64| {
        let mut model = common::table1(0.1, w);
        model.mean_force = force;
        let x = ParameterRange::new("omega", 0.6, 1.1, &model).unwrap();
        let y = ParameterRange::new("mean_force", 0.0, 0.01, &model).unwrap();
        let settings = ContinuationSettings::default();
        boundary(&model, EventKind::GrazingDrive, &x, &y, [0.0, 0.0], &settings, &Control::new()).unwrap().curves
    };
    let (a, b) = (curves(0.95, 0.005), curves(1.7, 0.02));
    assert!(!a.is_empty());
    assert_eq!(a, b);
}

/// Every fold where an exact sweep jumps is listed as a jump of that sweep, within one grid
/// step: on Table 1 with b = 1, over 0.45-0.6, the down sweep falls only from A = 1.107 to
/// 0.978 at its lower fold (a ratio of 1.13, steps of 0.005 beside it).
#[test]
fn the_view_lists_every_jump_the_exact_sweeps_make_at_a_fold() {
    let model = common::table1(1.0, 0.45);
    let b = follow(&model, "omega", 0.45, 0.6);
    let folds: Vec<f64> = b.events.iter().filter(|e| e.kind == EventKind::Fold).map(|e| e.parameter).collect();
    assert_eq!(folds.len(), 2, "{:?}", b.events);
    let sweeps = exact_sweeps(&model, 0.45, 0.6, 200);
    let step = 0.15 / 199.0;
    let jumps: Vec<f64> = sweeps
        .landmarks()
        .iter()
        .filter(|l| l.kind == backlash::response::LandmarkKind::Jump)
        .map(|l| l.omega)
        .collect();
    for fold in folds {
        assert!(jumps.iter().any(|j| (j - fold).abs() <= step), "no jump listed at the fold {fold}: {jumps:?}");
    }
    // And none where the sweeps follow their orbits: one jump each way.
    assert_eq!(jumps.len(), 2, "{jumps:?}");
}

/// Issue 25: `follow_doubling` follows the cascade to period 8, as the README says (it stopped
/// at 4): kahraman_singh doubles at w = 0.7072 (1 to 2), 0.7941 (2 to 4), 0.8057 (4 to 8), and
/// the period-8 branch's own doubling (0.8077) is located, its period-16 branch not followed.
#[test]
fn doublings_are_followed_to_period_eight() {
    let model = preset::load("kahraman_singh", None).unwrap().model;
    let p = ParameterRange { key: "omega".into(), from: 0.7, to: 0.85 };
    let settings = ContinuationSettings { follow_doubling: true, ..ContinuationSettings::default() };
    let found = branch(&model, &p, [0.0, 0.0], &settings, &Control::new(), &|_| {}).unwrap();
    let periods: std::collections::BTreeSet<u32> = found.rows.iter().filter_map(|r| r.point.period).collect();
    assert_eq!(periods, [1, 2, 4, 8].into_iter().collect(), "{periods:?}");
    let doublings: Vec<(u32, f64)> = found
        .events
        .iter()
        .filter(|e| e.kind == EventKind::PeriodDoubling)
        .map(|e| (e.orbit.point.period.unwrap(), e.parameter))
        .collect();
    assert_eq!(doublings.iter().map(|d| d.0).collect::<Vec<_>>(), [1, 2, 4, 8], "{doublings:?}");
    for ((_, at), expected) in doublings.iter().zip([0.70722, 0.79406, 0.80569, 0.80771]) {
        assert!((at - expected).abs() < 1e-4, "{doublings:?}");
    }
    // A doubling's own orbit is neither stable nor unstable.
    let mut at_doublings = found.events.iter().filter(|e| e.kind == EventKind::PeriodDoubling);
    assert!(at_doublings.all(|e| e.orbit.point.stable.is_none()));
}

/// Issue 25: the back-side grazing of table1_b01 with Fm = 0.05, Fp = 0.01 over w 0.5-1.5 and
/// the amplitude 0.002-0.03 came out twice (curves 0 and 1 identical): each curve is found once,
/// and this one runs from edge to edge of the window.
#[test]
fn a_boundary_curve_is_found_once_and_whole() {
    use backlash::continuation::CurveEnd;
    let mut model = Model { mean_force: 0.05, ..preset::load("table1_b01", None).unwrap().model };
    model.set("amplitude", 0.01).unwrap();
    let x = ParameterRange { key: "omega".into(), from: 0.5, to: 1.5 };
    let y = ParameterRange { key: "amplitude".into(), from: 0.002, to: 0.03 };
    let found =
        boundary(&model, EventKind::GrazingBack, &x, &y, [0.0, 0.0], &ContinuationSettings::default(), &Control::new())
            .unwrap();
    assert_eq!(found.curves.len(), 1, "{:?}", found.curves.iter().map(|c| &c.ends).collect::<Vec<_>>());
    assert_eq!(found.curves[0].ends, [CurveEnd::Window, CurveEnd::Window]);
}
