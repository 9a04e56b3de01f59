//! Harmonic balance on gear trains (`--method hbm`): against the gear pair's harmonic balance
//! on a train of one coordinate, the closed form of a train whose clearances never close, the
//! exact orbit as the harmonics grow, the exact sweep, and scaled trains; and `compare`.

use crate::common;

use backlash::control::Control;
use backlash::solution::{Stability, Verdict};
use backlash::train::compare::compare;
use backlash::train::steady::{self, TrainSolver};
use backlash::train::{file, Train};
use backlash::{Model, Start};

fn preset(name: &str) -> Train {
    file::find(name, None).unwrap().unwrap().train
}

fn hbm(options: &[(&str, &str)]) -> TrainSolver {
    TrainSolver::named("hbm", options).unwrap()
}

#[test]
fn on_one_coordinate_it_is_the_gear_pairs_harmonic_balance() {
    let pair = backlash::methods::build_with("hbm", &[("harmonics", "16")]).unwrap();
    for (name, omega) in [("table1_b01", 0.85), ("table1_b01", 1.3), ("clutch_damper_asymmetric", 0.6)] {
        let preset = backlash::preset::load(name, None).unwrap().model;
        let model = Model { omega, ..preset };
        let theirs = pair.steady(&model, &Start::default(), &Control::new()).unwrap();
        let train = common::trains::pair_train(&model);
        let mine = steady::steady(&train, None, false, &hbm(&[("harmonics", "16")]), &Control::new()).unwrap();
        let u = &mine.clearances[0];
        let scale = theirs.amplitude.max(theirs.mean.abs());
        for (what, a, b) in [("amplitude", u.amplitude, theirs.amplitude), ("mean", u.mean, theirs.mean)] {
            assert!((a - b).abs() < 1e-9 * scale, "{name} at {omega}: {what} {a} against the pair's {b}");
        }
        assert_eq!(mine.exact_check.as_ref().unwrap().verdict, Verdict::Orbit, "{name} at {omega}");
    }
}

#[test]
fn a_train_whose_clearances_never_close_balances_to_the_closed_form() {
    // (K + alpha k w w^T - w^2 M + i w C) x = F, the first harmonic exactly and nothing else.
    let (train, inner) = common::trains::never_closing();
    let found = steady::steady(&train, None, false, &hbm(&[("harmonics", "3")]), &Control::new()).unwrap();
    let n = train.coordinates();
    let h = &train.harmonics[0];
    let nu = train.omega * h.order as f64;
    let x = common::trains::linear_response(&inner, &train, nu, &h.amplitude);
    for i in 0..n {
        let amplitude = x[i].hypot(x[n + i]);
        let q = &found.coordinates[i];
        assert!((q.amplitude - amplitude).abs() < 1e-10 * amplitude, "q{}: {} against {amplitude}", i + 1, q.amplitude);
    }
    assert!(found.clearances.iter().all(|c| c.rattle.regime == backlash::rattle::Regime::NoImpact));
    assert_eq!(found.stability, Some(Stability::Stable));
}

#[test]
fn more_harmonics_bring_it_to_the_exact_orbit() {
    for (name, tolerance) in [("idler_train", 2e-6), ("chain_unilateral", 2e-5)] {
        let train = preset(name);
        let exact = steady::steady(&train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
        let errors: Vec<f64> = [8, 32, 128]
            .iter()
            .map(|h| {
                let h = h.to_string();
                let found = steady::steady(&train, None, false, &hbm(&[("harmonics", &h)]), &Control::new()).unwrap();
                let check = found.exact_check.as_ref().unwrap();
                assert_eq!(check.verdict, Verdict::Orbit, "{name}, H = {h}: {:?}", check.reason);
                assert_eq!(found.stability, exact.stability, "{name}, H = {h}");
                (0..train.clearances.len())
                    .map(|j| {
                        let (a, e) = (&found.clearances[j], &exact.clearances[j]);
                        let unit = e.amplitude;
                        ((a.amplitude - e.amplitude).abs() / unit).max((a.mean - e.mean).abs() / unit)
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        // The force's slope jumps at each contact, so the coefficients fall off as k^-2 and the
        // error with them: a fourfold H cuts it severalfold.
        assert!(errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0, "{name}: errors {errors:?}");
        assert!(errors[2] < tolerance, "{name}: errors {errors:?}");
    }
}

#[test]
fn its_sweep_follows_the_exact_sweep() {
    let train = preset("idler_train");
    let request = backlash::response::SweepRequest {
        from: 0.9,
        to: 1.4,
        points: 10,
        directions: backlash::response::Directions::Up,
    };
    let exact = steady::sweep(&train, &request, &TrainSolver::default(), &Control::new()).unwrap();
    let balanced = steady::sweep(&train, &request, &hbm(&[("harmonics", "64")]), &Control::new()).unwrap();
    let mut compared = 0;
    for (e, b) in exact.iter().zip(&balanced) {
        // Where the exact motion has no period 1 the balance may find an unstable orbit or none.
        let e = e.steady.as_ref().unwrap_or_else(|m| panic!("w = {}: {m}", e.omega));
        if e.period != Some(1) {
            continue;
        }
        let b = b.steady.as_ref().unwrap_or_else(|m| panic!("w = {}: {m}", e.omega));
        compared += 1;
        assert_eq!(b.exact_check.as_ref().unwrap().verdict, Verdict::Orbit, "w = {}", e.omega);
        for (u, v) in b.clearances.iter().zip(&e.clearances) {
            assert!(
                (u.amplitude - v.amplitude).abs() < 1e-4 * v.amplitude,
                "w = {}: {} against {}",
                e.omega,
                u.amplitude,
                v.amplitude
            );
        }
        // Continued from the point before: the warm start converges at once.
        assert!(b.balance.as_ref().unwrap().newton_iterations <= 6, "w = {}", e.omega);
    }
    assert!(compared == 10, "{compared} period-1 points");
}

#[test]
fn a_scaled_train_scales_its_balance() {
    let train = preset("loose_gears");
    let solver = hbm(&[("harmonics", "16")]);
    let base = steady::steady(&train, None, false, &solver, &Control::new()).unwrap();
    for s in [1e-9, 1e6] {
        let found = steady::steady(&common::trains::scaled(&train, s), None, false, &solver, &Control::new()).unwrap();
        for (a, b) in found.clearances.iter().zip(&base.clearances) {
            assert!(
                (a.amplitude / s - b.amplitude).abs() < 1e-9 * b.amplitude,
                "x{s}: {} against {}",
                a.amplitude / s,
                b.amplitude
            );
            assert!((a.mean / s - b.mean).abs() < 1e-9 * b.amplitude.max(b.mean.abs()), "x{s}: mean");
        }
        assert_eq!(found.balance.as_ref().unwrap().newton_iterations, base.balance.as_ref().unwrap().newton_iterations);
    }
}

#[test]
fn compare_runs_every_method_and_the_one_coordinate_ones_say_why_not() {
    let train = preset("idler_train");
    let rows = compare(&train, None, &Control::new());
    let names: Vec<&str> = rows.iter().map(|c| c.method.as_str()).collect();
    assert_eq!(names, ["exact", "integration", "perturbation", "ritz", "hbm"]);
    for c in &rows {
        match c.method.as_str() {
            "perturbation" | "ritz" => {
                let e = c.steady.as_ref().unwrap_err();
                assert!(e.contains("one-coordinate") && e.contains("2 coordinates"), "{e}");
            }
            name => {
                let s = c.steady.as_ref().unwrap();
                let exact = rows[0].steady.as_ref().unwrap();
                let d = c.difference.as_ref().unwrap();
                let bound = if name == "hbm" {
                    1e-4
                } else if name == "integration" {
                    1e-8
                } else {
                    0.0
                };
                for (j, d) in d.iter().enumerate() {
                    let unit = exact.clearances[j].amplitude;
                    for x in [d.amplitude, d.max, d.min, d.mean] {
                        assert!(x.abs() <= bound * unit, "{name}, u{}: {x}", j + 1);
                    }
                }
                if name != "exact" {
                    assert_eq!(s.exact_check.as_ref().unwrap().verdict, Verdict::Orbit, "{name}");
                }
            }
        }
    }
}

#[test]
fn compare_over_a_range_holds_each_sweep_against_the_exact_one() {
    let train = preset("idler_train");
    let request = backlash::response::SweepRequest {
        from: 1.0,
        to: 1.4,
        points: 5,
        directions: backlash::response::Directions::Both,
    };
    let exact = steady::sweep(&train, &request, &TrainSolver::default(), &Control::new()).unwrap();
    let amplitude = exact.iter().map(|r| r.steady.as_ref().unwrap().clearances[1].amplitude).fold(0.0, f64::max);
    let rows = backlash::train::compare::compare_responses(&train, &request, 1, &Control::new(), &|_| {}).unwrap();
    for c in &rows {
        match c.method.as_str() {
            "exact" => assert!(c.agreement.is_none() && c.rows.as_ref().unwrap().len() == 10),
            "perturbation" | "ritz" => assert!(c.rows.as_ref().unwrap_err().contains("one-coordinate")),
            name => {
                let a = c.agreement.unwrap();
                let bound = if name == "hbm" { 1e-4 } else { 1e-9 };
                assert_eq!((a.verified, a.non_orbits, a.failed, a.rows), (10, 0, 0, 10), "{name}");
                assert!(a.missed < bound * amplitude && a.extra.unwrap() < bound * amplitude, "{name}: {a:?}");
                assert!(a.distance_worst.unwrap() < 50.0 * bound, "{name}: {a:?}");
            }
        }
    }
    // A sweep shifted off the exact one is missed by its shift.
    let mut shifted = rows[1].rows.clone().unwrap();
    for row in &mut shifted {
        row.steady.as_mut().unwrap().clearances[1].amplitude += 0.01 * amplitude;
    }
    let a = backlash::train::compare::agreement(&shifted, &exact, 1);
    assert!((a.missed / amplitude - 0.01).abs() < 1e-6, "{a:?}");
}

#[test]
fn its_period_is_the_orbits_least_and_its_crossings_the_exact_ones() {
    // shafted_pair at w = 0.6 doubles: nu = 4 finds the period-2 orbit, and says 2.
    let train = preset("shafted_pair");
    let found =
        steady::steady(&train, None, false, &hbm(&[("nu", "4"), ("harmonics", "32")]), &Control::new()).unwrap();
    let exact = steady::steady(&train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!((found.period, exact.period), (Some(2), Some(2)));
    assert_eq!(found.stability, Some(Stability::Stable));
    assert_eq!(found.crossings, exact.crossings, "breakpoints crossed over the orbit's period");
    let idler = preset("idler_train");
    let found = steady::steady(&idler, None, false, &hbm(&[]), &Control::new()).unwrap();
    let exact = steady::steady(&idler, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!((found.period, found.crossings), (Some(1), exact.crossings));
}
