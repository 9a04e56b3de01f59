//! Exact and integration against the independent reference cases: the exact solver to 1e-8
//! or better, the integrator at its default tolerance to 1e-6.

use crate::common;

use backlash::methods::build_with;
use backlash::{Control, Start};

fn check_method(name: &str, transient_tol: f64, steady_tol: f64) {
    let method = build_with(name, &[]).unwrap();
    let control = Control::new();
    let (mut worst_transient, mut worst_steady) = (0.0f64, 0.0f64);
    for case in common::reference_cases() {
        let times: Vec<f64> = case.transient.iter().map(|r| r[0]).collect();
        let got = method.time_response(&case.model, case.initial, &times, &control).unwrap();
        for (row, state) in case.transient.iter().zip(&got) {
            let err = (state[0] - row[1]).abs().max((state[1] - row[2]).abs());
            assert!(err < transient_tol, "{name} {}: t = {} error {err:e}", case.name, row[0]);
            worst_transient = worst_transient.max(err);
        }
        let start = Start { state: case.initial, ..Start::default() };
        let steady = method.steady(&case.model, &start, &control).unwrap();
        let want = &case.steady;
        let f = |k: &str| want[k].as_f64().unwrap();
        assert_eq!(steady.period.map(u64::from), want["period"].as_u64(), "{name} {}", case.name);
        for (key, value) in [("max", steady.max), ("min", steady.min), ("mean", steady.mean)] {
            assert!((value - f(key)).abs() < steady_tol, "{name} {}: {key} {value} vs {}", case.name, f(key));
            worst_steady = worst_steady.max((value - f(key)).abs());
        }
        let h = want["H"].as_array().unwrap();
        assert!((steady.mean.abs() - h[0].as_f64().unwrap()).abs() < steady_tol);
        for (k, reference) in h.iter().enumerate().skip(1) {
            let got = steady.harmonics[k - 1].amplitude;
            let expected = reference.as_f64().unwrap();
            assert!((got - expected).abs() < steady_tol, "{name} {}: H{k} {got} vs {expected}", case.name);
            worst_steady = worst_steady.max((got - expected).abs());
        }
        let sub = steady.subharmonic_half.amplitude;
        assert!((sub - f("sub_half")).abs() < steady_tol, "{name} {}: sub_half {sub} vs {}", case.name, f("sub_half"));
        worst_steady = worst_steady.max((sub - f("sub_half")).abs());
    }
    eprintln!("{name} against the reference: worst transient error {worst_transient:.2e}, worst steady error {worst_steady:.2e}");
}

#[test]
fn exact_matches_the_reference() {
    check_method("exact", 1e-9, 1e-8);
}

#[test]
fn integration_matches_the_reference_at_default_tolerance() {
    check_method("integration", 1e-6, 1e-6);
}
