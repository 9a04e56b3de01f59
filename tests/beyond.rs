//! Beyond periodic motion: Lyapunov exponents, Poincare sections, bifurcation diagrams and
//! coexisting attractors.

use crate::common;

use backlash::analysis::{bifurcation_diagram, coexisting_attractors, poincare_section};
use backlash::methods::build_with;
use backlash::preset;
use backlash::response::{Directions, SweepRequest};
use backlash::{Control, Model, Start};

#[test]
fn periodic_lyapunov_exponent_from_the_tangent_map_matches_floquet() {
    for omega in [0.5, 0.85] {
        let model = common::table1(0.1, omega);
        let floquet = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        let tangent = build_with("exact", &[("lyapunov", "tangent"), ("lyapunov_periods", "3000")])
            .unwrap()
            .steady(&model, &Start::default(), &Control::new())
            .unwrap();
        let fm = floquet.floquet_multipliers.unwrap();
        let expected = fm[0][0].hypot(fm[0][1]).ln() / (model.period() * floquet.period.unwrap() as f64);
        let got = tangent.lyapunov_exponent.unwrap();
        assert!(got < 0.0);
        assert!((got - expected).abs() < 0.01 * expected.abs(), "w = {omega}: {got} vs {expected}");
    }
}

#[test]
fn free_play_with_light_damping_is_chaotic() {
    let model = Model { omega: 1.0, ..preset::load("free_play", None).unwrap().model };
    let run = |periods: &str| {
        build_with("exact", &[("lyapunov_periods", periods)])
            .unwrap()
            .steady(&model, &Start::default(), &Control::new())
            .unwrap()
    };
    let (short, long) = (run("1000"), run("4000"));
    assert_eq!(short.period, None, "no period found");
    let (a, b) = (short.lyapunov_exponent.unwrap(), long.lyapunov_exponent.unwrap());
    assert!(a > 0.02 && b > 0.02, "positive: {a} {b}");
    assert!((a - b).abs() < 0.1 * b, "stable in the run length: {a} vs {b}");
}

#[test]
fn coexisting_responses_of_table1_b01_near_085_are_both_found() {
    let model = common::table1(0.1, 0.85);
    let method = build_with("exact", &[("lyapunov", "off")]).unwrap();
    let found = coexisting_attractors(method.as_ref(), &model, 10, &Control::new()).unwrap();
    let amplitudes: Vec<f64> = found.iter().map(|a| a.steady.amplitude).collect();
    assert!(found.len() >= 2, "{amplitudes:?}");
    assert!(amplitudes.iter().any(|a| (a - 0.0632).abs() < 1e-3), "low branch: {amplitudes:?}");
    assert!(amplitudes.iter().any(|a| (a - 0.4312).abs() < 1e-3), "high branch: {amplitudes:?}");
    let total: f64 = found.iter().map(|a| a.share).sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn poincare_points_repeat_with_the_response_period() {
    let control = Control::new();
    let one = poincare_section(&common::table1(0.1, 0.7), [0.0, 0.0], 400, 6, &control).unwrap();
    assert!(one.windows(2).all(|w| (w[0][0] - w[1][0]).abs() < 1e-9));
    let two = poincare_section(&common::table1(0.1, 0.31), [0.0, 0.0], 600, 6, &control).unwrap();
    assert!((two[0][0] - two[1][0]).abs() > 1e-4 && (two[0][0] - two[2][0]).abs() < 1e-8);
}

#[test]
fn bifurcation_diagram_shows_one_point_at_period_one_and_two_at_period_two() {
    let model = common::table1(0.1, 0.3);
    let request = SweepRequest { from: 0.29, to: 0.33, points: 9, directions: Directions::Both };
    let columns = bifurcation_diagram(&model, &request, [0.0, 0.0], 300, 20, &Control::new()).unwrap();
    assert_eq!(columns.len(), 18);
    let distinct = |points: &[[f64; 2]]| {
        let mut d: Vec<f64> = points.iter().map(|p| p[0]).collect();
        d.sort_by(f64::total_cmp);
        d.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
        d.len()
    };
    let at = |w: f64| columns.iter().find(|c| (c.omega - w).abs() < 1e-9).unwrap();
    assert_eq!(distinct(&at(0.29).points), 1);
    assert_eq!(distinct(&at(0.31).points), 2);
}

#[test]
fn chaotic_starts_are_one_attractor_with_its_lyapunov_exponent() {
    let model = Model { omega: 1.0, ..preset::load("free_play", None).unwrap().model };
    // No budget beyond max_periods: the set's verdict rests on its two windows alone.
    let method = build_with("exact", &[("transient_budget", "1")]).unwrap();
    let found = coexisting_attractors(method.as_ref(), &model, 12, &Control::new()).unwrap();
    assert_eq!(found.len(), 1, "{:?}", found.iter().map(|a| (a.steady.period, a.share)).collect::<Vec<_>>());
    let chaos = &found[0];
    assert_eq!(chaos.steady.period, None);
    assert_eq!(chaos.share, 1.0);
    assert!(chaos.steady.lyapunov_exponent.unwrap() > 0.02);
}

#[test]
fn undamped_orbits_are_neutral_not_stable_by_round_off() {
    use backlash::solution::Stability;
    // Linear and undamped: every orbit is neutrally stable, multipliers on the unit circle.
    let model = Model { damping: 0.0, stiffness_ratio: 1.0, ..common::table1(0.1, 0.7) };
    for name in ["exact", "integration", "hbm"] {
        let s = build_with(name, &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        assert_eq!(s.stability, Some(Stability::Neutral), "{name}");
        assert_eq!(s.stable, None, "{name}: neither stable nor unstable");
        for z in s.floquet_multipliers.unwrap() {
            assert!((z[0].hypot(z[1]) - 1.0).abs() < 1e-6, "{name}: {z:?}");
        }
    }
    // Damped: stable, not neutral.
    let damped = common::table1(0.1, 0.7);
    let s = build_with("exact", &[]).unwrap().steady(&damped, &Start::default(), &Control::new()).unwrap();
    assert_eq!(s.stability, Some(Stability::Stable));
}

#[test]
fn the_chaos_test_ends_the_search_on_chaos_and_keeps_periodic_orbits() {
    let chaotic = Model { omega: 1.0, ..preset::load("free_play", None).unwrap().model };
    let quick = build_with("exact", &[("chaos_test", "200")]).unwrap();
    let s = quick.steady(&chaotic, &Start::default(), &Control::new()).unwrap();
    assert_eq!(s.period, None);
    assert!(s.lyapunov_exponent.unwrap() > 0.02);
    // A periodic orbit is found as without the test.
    let periodic = common::table1(0.1, 0.85);
    let a = quick.steady(&periodic, &Start::default(), &Control::new()).unwrap();
    let b = build_with("exact", &[]).unwrap().steady(&periodic, &Start::default(), &Control::new()).unwrap();
    assert_eq!((a.period, a.amplitude), (b.period, b.amplitude));
}
