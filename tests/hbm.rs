//! Harmonic balance against closed forms and the exact method; continuation, folds and
//! stability.

use crate::common;

use backlash::fourier::Series;
use backlash::methods::build_with;
use backlash::response::{BifurcationKind, Curve, Directions, FrequencyResponse, SweepRequest};
use backlash::sweep::frequency_response;
use backlash::{Control, Harmonic, Model, Start};

fn branch(model: &Model, from: f64, to: f64, harmonics: &str) -> FrequencyResponse {
    let method = build_with("hbm", &[("harmonics", harmonics)]).unwrap();
    let request = SweepRequest { from, to, points: 100, directions: Directions::Up };
    frequency_response(method.as_ref(), model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap()
}

#[test]
fn linear_case_is_exact_with_one_harmonic() {
    let model = Model {
        stiffness_ratio: 1.0,
        harmonics: vec![Harmonic { order: 1, amplitude: 0.03, phase: 0.7 }],
        ..common::table1(0.1, 0.9)
    };
    let s =
        build_with("hbm", &[("harmonics", "1")]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let (c, k, w): (f64, f64, f64) = (0.05, 1.0, 0.9);
    let amplitude = 0.03 / ((k - w * w) * (k - w * w) + (c * w) * (c * w)).sqrt();
    assert!((s.harmonics[0].amplitude - amplitude).abs() < 1e-13, "{} vs {amplitude}", s.harmonics[0].amplitude);
    assert!((s.mean - 0.005).abs() < 1e-14);
    assert_eq!(s.stable, Some(true));
}

#[test]
fn convergence_in_harmonics_towards_the_exact_orbit() {
    let model = common::table1(0.1, 0.7);
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let mut errors = Vec::new();
    for h in ["5", "10", "25", "50", "200"] {
        let s =
            build_with("hbm", &[("harmonics", h)]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        let mut e = (s.amplitude - exact.amplitude).abs().max((s.mean - exact.mean).abs());
        for k in 0..3 {
            e = e.max((s.harmonics[k].amplitude - exact.harmonics[k].amplitude).abs());
        }
        errors.push(e);
    }
    eprintln!("hbm error against exact at w = 0.7 for H = 5, 10, 25, 50, 200: {errors:?}");
    assert!(errors[0] > errors[2] && errors[2] > errors[4], "{errors:?}");
    assert!(errors[2] < 1e-5, "H = 25 within 1e-5: {errors:?}");
    assert!(errors[4] < 1e-7, "{errors:?}");
}

#[test]
fn stable_branch_points_agree_with_the_exact_steady_state() {
    let model = common::table1(0.1, 0.8);
    let curve = branch(&model, 0.2, 2.0, "50");
    let exact = build_with("exact", &[]).unwrap();
    let hbm = build_with("hbm", &[("harmonics", "50")]).unwrap();
    // (w, initial state): the upper branch at 0.9 is reached from (0.3, 0).
    for (target, initial) in
        [(0.45, [0.0, 0.0]), (0.7, [0.0, 0.0]), (0.9, [0.3, 0.0]), (0.9, [0.0, 0.0]), (1.5, [0.0, 0.0])]
    {
        // The branch point just past the target on the stable branch the exact orbit is on.
        let here = Model { omega: target, ..model.clone() };
        let e = exact.steady(&here, &Start { state: initial, ..Start::default() }, &Control::new()).unwrap();
        assert_eq!(e.period, Some(1));
        let p = curve
            .points
            .windows(2)
            .filter(|w| w[0].stable == Some(true) && (w[0].omega - target) * (w[1].omega - target) <= 0.0)
            .map(|w| &w[0])
            .min_by(|a, b| (a.amplitude - e.amplitude).abs().total_cmp(&(b.amplitude - e.amplitude).abs()))
            .expect("a stable branch point at the target");
        let at_point = Model { omega: p.omega, ..model.clone() };
        let e = exact
            .steady(&at_point, &Start { state: e.final_state, continued: true, ..Start::default() }, &Control::new())
            .unwrap();
        let h = hbm
            .steady(&at_point, &Start { hint: Some(Series::from_steady(&e)), ..Start::default() }, &Control::new())
            .unwrap();
        assert!((h.amplitude - p.amplitude).abs() < 1e-9, "w = {}: the branch row is the steady state", p.omega);
        assert_eq!(h.stable, Some(true));
        for (a, b, what) in [
            (h.amplitude, e.amplitude, "amplitude"),
            (h.harmonics[0].amplitude, e.harmonics[0].amplitude, "h1"),
            (h.harmonics[1].amplitude, e.harmonics[1].amplitude, "h2"),
            (h.harmonics[2].amplitude, e.harmonics[2].amplitude, "h3"),
        ] {
            assert!((a - b).abs() < 1e-5, "w = {}: {what} {a} vs exact {b}", p.omega);
        }
    }
}

#[test]
fn folds_match_the_jumps_of_the_exact_sweeps_and_the_middle_branch_is_unstable() {
    let model = common::table1(0.1, 0.8);
    let curve = branch(&model, 0.6, 1.1, "25");
    let folds: Vec<f64> =
        curve.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).map(|b| b.omega).collect();
    assert_eq!(folds.len(), 2, "{:?}", curve.bifurcations);
    let (upper, lower) = (folds[0].max(folds[1]), folds[0].min(folds[1]));
    // The exact sweeps on a 0.005 grid.
    let exact = build_with("exact", &[]).unwrap();
    let request = SweepRequest { from: 0.6, to: 1.1, points: 101, directions: Directions::Both };
    let sweep = frequency_response(exact.as_ref(), &model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
    let jump = |d: Curve| -> f64 {
        let pts: Vec<_> = sweep.points.iter().filter(|p| p.curve == d).collect();
        let w = pts.windows(2).max_by(|a, b| {
            let ra = (a[1].amplitude / a[0].amplitude).max(a[0].amplitude / a[1].amplitude);
            let rb = (b[1].amplitude / b[0].amplitude).max(b[0].amplitude / b[1].amplitude);
            ra.total_cmp(&rb)
        });
        let w = w.unwrap();
        0.5 * (w[0].omega + w[1].omega)
    };
    let step = 0.005;
    assert!((upper - jump(Curve::UP)).abs() <= step, "upper fold {upper} vs up-sweep jump {}", jump(Curve::UP));
    assert!((lower - jump(Curve::DOWN)).abs() <= step, "lower fold {lower} vs down-sweep jump {}", jump(Curve::DOWN));
    // Between the folds in arc order: the middle branch, unstable throughout.
    let order: Vec<_> = curve.points.iter().collect();
    let first = order.iter().position(|p| p.stable == Some(false)).expect("an unstable stretch");
    let last = order.iter().rposition(|p| p.stable == Some(false)).unwrap();
    let middle = &order[first..=last];
    assert!(middle.iter().all(|p| p.stable == Some(false)), "one unstable stretch");
    assert!(middle.iter().all(|p| p.omega > lower - 1e-3 && p.omega < upper + 1e-3));
    assert!(middle.len() >= 5);
}

#[test]
fn sub_harmonic_branch_with_nu_two() {
    // Table 1 with b = 0.1 near w = 0.31 responds at period 2 (a period doubling of the
    // super-harmonic resonance).
    let model = common::table1(0.1, 0.31);
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    assert_eq!(exact.period, Some(2));
    // The sub-harmonic amplitude grows like the root of the distance to the period doubling, so
    // it needs many harmonics: H = 200 of w / 2.
    let s = build_with("hbm", &[("nu", "2"), ("harmonics", "200")])
        .unwrap()
        .steady(&model, &Start::default(), &Control::new())
        .unwrap();
    assert_eq!(s.period, Some(2));
    assert!(s.subharmonic_half.amplitude > 1e-3);
    assert!(
        (s.subharmonic_half.amplitude - exact.subharmonic_half.amplitude).abs() < 1e-5,
        "{} vs {}",
        s.subharmonic_half.amplitude,
        exact.subharmonic_half.amplitude
    );
    assert_eq!(s.stable, Some(true));
}

#[test]
fn period_doublings_are_located_on_the_branch() {
    let model = common::table1(0.1, 0.3);
    let curve = branch(&model, 0.25, 0.4, "25");
    let pd: Vec<f64> =
        curve.bifurcations.iter().filter(|b| b.kind == BifurcationKind::PeriodDoubling).map(|b| b.omega).collect();
    assert_eq!(pd.len(), 2, "{:?}", curve.bifurcations);
    // The exact method finds period 2 between them and period 1 outside.
    let exact = build_with("exact", &[]).unwrap();
    let period_at =
        |w: f64| exact.steady(&Model { omega: w, ..model.clone() }, &Start::default(), &Control::new()).unwrap().period;
    let (a, b) = (pd[0].min(pd[1]), pd[0].max(pd[1]));
    assert_eq!(period_at(0.5 * (a + b)), Some(2));
    assert_eq!(period_at(a - 0.01), Some(1));
    assert_eq!(period_at(b + 0.01), Some(1));
}

#[test]
fn the_doubled_branch_starts_at_a_period_doubling_and_matches_the_exact_period_two_orbits() {
    let model = common::table1(0.1, 0.3);
    let curve = branch(&model, 0.2, 2.0, "25");
    let doubled: Vec<_> = curve.points.iter().filter(|p| p.period == Some(2)).collect();
    assert!(doubled.len() >= 10, "{} period-2 points", doubled.len());
    let pd: Vec<f64> =
        curve.bifurcations.iter().filter(|b| b.kind == BifurcationKind::PeriodDoubling).map(|b| b.omega).collect();
    let (a, b) = (pd[0].min(pd[1]), pd[0].max(pd[1]));
    assert!(
        doubled.iter().all(|p| p.omega > a - 2e-3 && p.omega < b + 2e-3),
        "the doubled branch lies between the doublings"
    );
    let exact = build_with("exact", &[]).unwrap();
    // Away from the doublings by more than the truncation's shift of them (about 1e-4 in w at
    // H = 25): there the exact orbit may already be period 1.
    let inside = |w: f64| (w - a).abs() > 2e-4 && (w - b).abs() > 2e-4;
    let compared: Vec<_> = doubled.iter().filter(|p| p.stable == Some(true) && inside(p.omega)).step_by(3).collect();
    assert!(compared.len() >= 3, "{} stable period-2 points to compare", compared.len());
    for p in compared {
        let e = exact.steady(&Model { omega: p.omega, ..model.clone() }, &Start::default(), &Control::new()).unwrap();
        assert_eq!(e.period, Some(2), "w = {}", p.omega);
        assert!((p.amplitude - e.amplitude).abs() < 1e-4, "w = {}: {} vs exact {}", p.omega, p.amplitude, e.amplitude);
    }
    // No spurious turning point at the doublings.
    assert_eq!(
        curve.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).count(),
        2,
        "{:?}",
        curve.bifurcations
    );
}

// Issue 17 and 21: Newton that finds the solvable points, at every scale; one-line failures.

use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::linalg::{eigenvalues, Mat2};
use backlash::State;

fn preset(name: &str) -> Model {
    backlash::preset::load(name, None).unwrap().model
}

/// The exact periodic orbit over `periods` excitation periods next to z0 (Newton on the exact
/// period map with its monodromy): its state at t = 0, its monodromy, its amplitude, and the
/// closure |P(z0) - z0| of z0 itself, relative to the model's displacement scale.
fn exact_orbit_near(model: &Model, z0: State, periods: u32) -> Option<(State, Mat2, f64, f64)> {
    let flow = ExactFlow::new(model).ok()?;
    let period = model.period() * periods as f64;
    let scale = model.displacement_scale();
    let gap = |z: State, end: State| (end[0] - z[0]).hypot((end[1] - z[1]) / model.omega) / scale;
    let closure = gap(z0, flow.transition(0.0, z0, period).ok()?.0);
    let mut z = z0;
    let mut converged = false;
    for _ in 0..40 {
        let (end, m) = flow.transition(0.0, z, period).ok()?;
        if gap(z, end) < 1e-12 {
            converged = true;
            break;
        }
        // (M - I) dz = z - P(z)
        let (a, b, c, d) = (m[0][0] - 1.0, m[0][1], m[1][0], m[1][1] - 1.0);
        let det = a * d - b * c;
        let (r0, r1) = (z[0] - end[0], z[1] - end[1]);
        z = [z[0] + (d * r0 - b * r1) / det, z[1] + (a * r1 - c * r0) / det];
    }
    if !converged {
        return None;
    }
    let (_, monodromy) = flow.transition(0.0, z, period).ok()?;
    let times: Vec<f64> = (0..4000).map(|i| period * i as f64 / 4000.0).collect();
    let d: Vec<f64> = flow.run(0.0, z, period, &times, false).ok()?.samples.iter().map(|s| s[0]).collect();
    let (max, min) = d.iter().fold((f64::MIN, f64::MAX), |(a, b), &x| (a.max(x), b.min(x)));
    Some((z, monodromy, 0.5 * (max - min), closure))
}

fn radius(m: &Mat2) -> f64 {
    let e = eigenvalues(m);
    e[0][0].hypot(e[0][1])
}

fn scaled(model: &Model, lambda: f64) -> Model {
    let mut m = model.clone();
    m.drive_clearance *= lambda;
    m.back_clearance *= lambda;
    m.mean_force *= lambda;
    m.harmonics.iter_mut().for_each(|h| h.amplitude *= lambda);
    m.transmission_error.iter_mut().for_each(|e| e.amplitude *= lambda);
    m.stages.iter_mut().for_each(|s| s.at *= lambda);
    m
}

/// Harmonic balance at w on Kahraman & Singh at every scale: where the exact motion is chaotic
/// (no guess from it), the unstable period-1 orbit that the exact flow has there.
fn solvable_at_every_scale(omega: f64) {
    let model = Model { omega, ..preset("kahraman_singh") };
    let hbm = build_with("hbm", &[]).unwrap();
    let base = hbm.steady(&model, &Start::default(), &Control::new()).unwrap();
    for lambda in [1e-9, 1e6] {
        let s = hbm.steady(&scaled(&model, lambda), &Start::default(), &Control::new()).unwrap();
        for (a, b) in [
            (s.amplitude, base.amplitude),
            (s.mean, base.mean),
            (s.harmonics[0].amplitude, base.harmonics[0].amplitude),
        ] {
            assert!((a / lambda - b).abs() < 1e-8 * base.amplitude, "w = {omega} at scale {lambda:e}: {a:e} vs {b:e}");
        }
        assert_eq!(s.stable, base.stable);
    }
    let (_, monodromy, amplitude, closure) =
        exact_orbit_near(&model, base.final_state, 1).expect("an exact orbit next to it");
    eprintln!(
        "kahraman_singh w = {omega}: hbm amplitude {} (stable {:?}), exact orbit next to it {amplitude} (radius {}), closure {closure:.1e}",
        base.amplitude,
        base.stable,
        radius(&monodromy)
    );
    assert!(closure < 1e-4, "w = {omega}: the exact flow from the orbit's state closes to {closure:e}");
    assert!(
        (amplitude - base.amplitude).abs() < 1e-4 * amplitude,
        "w = {omega}: {} vs exact {amplitude}",
        base.amplitude
    );
    assert_eq!(base.stable, Some(radius(&monodromy) < 1.0), "w = {omega}");
}

#[test]
fn harmonic_balance_solves_kahraman_singh_at_1_3447() {
    solvable_at_every_scale(1.3447);
}

#[test]
fn harmonic_balance_gives_one_answer_at_every_scale_at_1_5() {
    solvable_at_every_scale(1.5);
}

#[test]
fn a_failure_says_solver_failed_and_harmonic_balance_once() {
    // Undamped and linear at its resonance: no periodic orbit, so nothing to converge to.
    let model = Model { damping: 0.0, ..preset("linear") };
    let method = build_with("hbm", &[]).unwrap();
    let request = SweepRequest { from: 1.0, to: 1.2, points: 10, directions: Directions::Up };
    let sweep = frequency_response(method.as_ref(), &model, &request, [0.0, 0.0], &Control::new(), &|_| {});
    let steady = method.steady(&Model { omega: 1.0, ..model.clone() }, &Start::default(), &Control::new());
    for error in [sweep.unwrap_err(), steady.unwrap_err()] {
        let text = error.to_string();
        assert!(text.starts_with("solver failed: harmonic balance: no solution at w = 1"), "{text}");
        assert_eq!(text.matches("solver failed").count(), 1, "{text}");
        assert_eq!(text.matches("harmonic balance").count(), 1, "{text}");
    }
}

// Issue 17 and 21: a branch covers the range asked for, or says which part it leaves and why.

use backlash::response::SweepPoint;

fn sweep_with(model: &Model, from: f64, to: f64, options: &[(&str, &str)], control: &Control) -> FrequencyResponse {
    let method = build_with("hbm", options).unwrap();
    let request = SweepRequest { from, to, points: 100, directions: Directions::Up };
    frequency_response(method.as_ref(), model, &request, [0.0, 0.0], control, &|_| {}).unwrap()
}

/// The rows of `period` in order, and the pairs of neighbours that bracket `w`.
fn crossings(points: &[SweepPoint], period: u32, w: f64) -> Vec<(SweepPoint, SweepPoint)> {
    let rows: Vec<&SweepPoint> = points.iter().filter(|p| p.period == Some(period)).collect();
    rows.windows(2)
        .filter(|p| (p[0].omega - w) * (p[1].omega - w) <= 0.0 && p[0].omega != p[1].omega)
        .map(|p| (p[0].clone(), p[1].clone()))
        .collect()
}

/// A row's measure interpolated at w between two neighbours.
fn at(pair: &(SweepPoint, SweepPoint), w: f64, measure: impl Fn(&SweepPoint) -> f64) -> f64 {
    let (a, b) = pair;
    let s = (w - a.omega) / (b.omega - a.omega);
    measure(a) + s * (measure(b) - measure(a))
}

#[test]
fn a_branch_that_turns_back_to_its_start_is_taken_up_from_the_far_end() {
    // free_play from 0.3: the branch through the orbit there turns at a fold at w = 0.4586
    // and runs back to 0.3; the range beyond is another branch, reached from the far end.
    let (from, to) = (0.3, 0.7);
    let control = Control::new();
    let curve = sweep_with(&preset("free_play"), from, to, &[("subharmonics", "off")], &control);
    assert!(control.notes().is_empty(), "{:?}", control.notes());
    let mut w = from;
    while w <= to {
        assert!(!crossings(&curve.points, 1, w).is_empty(), "no period-1 branch through w = {w}");
        w += 0.005;
    }
    // Beyond the fold, where the first branch never went, its stable stretch is the exact
    // steady state that a sweep down from the far end finds.
    let exact = build_with("exact", &[]).unwrap();
    let request = SweepRequest { from: 0.46, to, points: 13, directions: Directions::Down };
    let sweep =
        frequency_response(exact.as_ref(), &preset("free_play"), &request, [0.0, 0.0], &control, &|_| {}).unwrap();
    let (mut compared, mut worst) = (0, 0.0f64);
    for e in sweep.points.iter().filter(|p| p.period == Some(1) && p.stable == Some(true)) {
        let nearest = crossings(&curve.points, 1, e.omega)
            .iter()
            .filter(|p| p.0.stable == Some(true) && p.1.stable == Some(true))
            .map(|p| at(p, e.omega, |r| r.amplitude))
            .min_by(|a, b| (a - e.amplitude).abs().total_cmp(&(b - e.amplitude).abs()))
            .unwrap_or_else(|| panic!("a stable branch through w = {}", e.omega));
        assert!(
            (nearest - e.amplitude).abs() < 5e-4 * e.amplitude,
            "w = {}: branch {nearest} vs exact {}",
            e.omega,
            e.amplitude
        );
        worst = worst.max((nearest - e.amplitude).abs() / e.amplitude);
        compared += 1;
    }
    eprintln!("free_play 0.46-0.7: {compared} stable exact points, branch within {worst:.1e} (relative)");
    assert!(compared >= 10, "{compared} exact points compared");
}

#[test]
fn a_branch_climbing_a_pole_ends_with_the_reason_and_the_rest_is_covered() {
    // A rectangular mesh stiffness, parametrically excited: the periodic response has poles
    // near w = 0.4781 and 0.5010, where a Floquet multiplier is +1.
    let mut model = preset("linear");
    for (key, value) in [("b", 0.075518), ("Fp", 0.222423), ("eps", 1.534193), ("r", 2.45045), ("z", 1.0)] {
        model.set(key, value).unwrap();
    }
    let (from, to) = (0.244475, 0.603901);
    let control = Control::new();
    let curve = sweep_with(&model, from, to, &[("harmonics", "10")], &control);
    let notes = control.notes();
    assert_eq!(notes.len(), 2, "{notes:?}");
    for (note, pole) in notes.iter().zip([0.4791, 0.5017]) {
        assert!(note.contains("grows without bound"), "{note}");
        // The gap it names is narrow and at the pole.
        let numbers: Vec<f64> =
            note.split(|c: char| !(c.is_ascii_digit() || c == '.')).filter_map(|s| s.parse().ok()).collect();
        let (a, b) = (numbers[0], numbers[1]);
        assert!(a < b && b - a < 1e-3 * (to - from) && (a - pole).abs() < 1e-3, "{note}");
        // The exact flow has a real multiplier crossing +1 next to it: above 1 on one side
        // (inside the parametric resonance), all inside the unit circle on the other. The
        // model is linear in d, so its monodromy does not depend on the state.
        let multipliers = |w: f64| {
            let here = Model { omega: w, ..model.clone() };
            eigenvalues(&ExactFlow::new(&here).unwrap().transition(0.0, [0.0, 0.0], here.period()).unwrap().1)
        };
        let (below, above) = (multipliers(a - 5e-3), multipliers(b + 5e-3));
        eprintln!("pole gap [{a}, {b}]: exact multipliers {below:?} at w - 0.005, {above:?} at w + 0.005");
        let (inside, outside) = if below[0][0].hypot(below[0][1]) > 1.0 { (below, above) } else { (above, below) };
        assert!(inside[0][1] == 0.0 && inside[0][0] > 1.0, "near [{a}, {b}]: {inside:?}");
        assert!(outside[0][0].hypot(outside[0][1]) < 1.0, "near [{a}, {b}]: {outside:?}");
    }
    let mut w = from;
    while w <= to {
        let in_gap = [0.4791, 0.5017].iter().any(|p| (w - p).abs() < 2e-3);
        assert!(in_gap || !crossings(&curve.points, 1, w).is_empty(), "no branch through w = {w}");
        w += 0.002;
    }
}

#[cfg(feature = "cli")]
#[test]
fn the_command_line_says_what_a_sweep_left_uncovered() {
    let args = "sweep --preset linear --set b=0.075518 --set Fp=0.222423 --set eps=1.534193 --set r=2.45045 --set z=1 \
                --method hbm --opt harmonics=10 --from 0.47 --to 0.49";
    let (code, out, err) = common::run_with_threads(&args.split_whitespace().collect::<Vec<_>>(), "1");
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().count() > 50, "{out}");
    let notes: Vec<&str> = err.lines().filter(|l| l.starts_with("note: harmonic balance: w from 0.479")).collect();
    assert_eq!(notes.len(), 1, "{err}");
    assert!(notes[0].contains("grows without bound"), "{err}");
}

// Issue 17: a branch of twice the period once, bifurcations once.

use std::sync::OnceLock;

/// Kahraman & Singh at 0.65-1.9 with 10 harmonics: the branch of twice the period born at
/// w = 0.70 runs to the period doubling at w = 1.82 and used to come back along its shift by
/// one excitation period.
fn kahraman_singh_doubled() -> &'static FrequencyResponse {
    static CURVE: OnceLock<FrequencyResponse> = OnceLock::new();
    CURVE.get_or_init(|| sweep_with(&preset("kahraman_singh"), 0.65, 1.9, &[("harmonics", "10")], &Control::new()))
}

#[test]
fn a_branch_of_twice_the_period_is_traced_once() {
    let curve = kahraman_singh_doubled();
    for w in [1.0, 1.2, 1.5, 1.7] {
        let passes = crossings(&curve.points, 2, w);
        assert!(!passes.is_empty(), "a period-2 branch through w = {w}");
        // Its shift by one period has the same amplitude, mean and h1: two passes alike in
        // all three are the same orbits twice.
        for (i, a) in passes.iter().enumerate() {
            for b in &passes[..i] {
                let alike = [|p: &SweepPoint| p.amplitude, |p: &SweepPoint| p.mean, |p: &SweepPoint| p.h1]
                    .iter()
                    .all(|m| (at(a, w, m) - at(b, w, m)).abs() < 1e-4 * at(a, w, |p| p.amplitude));
                assert!(!alike, "w = {w}: the period-2 branch passes twice at amplitude {}", at(a, w, |p| p.amplitude));
            }
        }
    }
    // The stable part next to the period doubling at 1.82 is the exact period-2 orbit.
    let model = preset("kahraman_singh");
    let pass =
        crossings(&curve.points, 2, 1.78).into_iter().find(|p| p.0.stable == Some(true)).expect("stable at 1.78");
    let e = build_with("exact", &[])
        .unwrap()
        .steady(&Model { omega: 1.78, ..model }, &Start::default(), &Control::new())
        .unwrap();
    assert_eq!(e.period, Some(2));
    let a = at(&pass, 1.78, |p| p.amplitude);
    eprintln!("kahraman_singh period 2 at w = 1.78: branch {a} vs exact {} (H = 10)", e.amplitude);
    assert!((a - e.amplitude).abs() < 2e-3 * e.amplitude, "branch {a} vs exact {}", e.amplitude);
}

#[test]
fn bifurcations_are_listed_once_each() {
    let curve = kahraman_singh_doubled();
    let b = &curve.bifurcations;
    for (i, x) in b.iter().enumerate() {
        for y in &b[..i] {
            let same = x.kind == y.kind
                && (x.omega - y.omega).abs() < 1e-4
                && (x.amplitude - y.amplitude).abs() < 1e-3 * x.amplitude;
            assert!(!same, "listed twice: {x:?} and {y:?}");
        }
    }
    // The turn of the doubled branch near w = 0.786 (Kahraman & Singh's fold) is still there.
    let folds = b.iter().filter(|x| x.kind == BifurcationKind::Fold && (x.omega - 0.786).abs() < 0.01).count();
    assert_eq!(folds, 1, "{b:?}");
}
