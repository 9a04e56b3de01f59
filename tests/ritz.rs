//! The Ritz method's FFT Levenberg-Marquardt (the default) against the MINPACK port it
//! replaced (`minimizer=minpack`) on Table 1 with b = 0.1: from the same start both stop at
//! the same point wherever J has a smooth minimum.

use crate::common;

use backlash::methods::{build_with, Method};
use backlash::{Control, Start, SteadyState};

fn ritz(minimizer: &str) -> Box<dyn Method> {
    build_with("ritz", &[("minimizer", minimizer)]).unwrap()
}

/// The starts at `targets` of a sweep from `from` in steps of about 0.02: the previous
/// point's coefficients, as in a sweep.
fn starts_along(from: f64, targets: &[f64]) -> Vec<(f64, Start)> {
    let method = ritz("levenberg-marquardt");
    let (mut omega, mut start, mut out) = (from, Start::default(), Vec::new());
    for &target in targets {
        let steps = ((target - omega).abs() / 0.02).ceil().max(1.0) as usize;
        let (first, step) = (omega, (target - omega) / steps as f64);
        for i in 1..=steps {
            omega = if i == steps { target } else { first + step * i as f64 };
            if i == steps {
                out.push((omega, start.clone()));
            }
            let s = method.steady(&common::table1(0.1, omega), &start, &Control::new()).unwrap();
            start = Start { state: s.final_state, warm: s.warm_start, continued: true, hint: None };
        }
    }
    out
}

fn largest_difference(a: &SteadyState, b: &SteadyState) -> f64 {
    let mut e = (a.amplitude - b.amplitude).abs().max((a.mean - b.mean).abs());
    for (x, y) in a.harmonics.iter().zip(&b.harmonics) {
        e = e.max((x.amplitude - y.amplitude).abs());
    }
    e
}

/// At w = 0.5, 0.7, 0.9 on the upper branch (swept up) and the lower one (swept down; at
/// 0.5 the down sweep has jumped back to the upper branch) and at 1.5: within 1e-8 on the
/// amplitude, the mean and the harmonics wherever MINPACK converged. On the lower branch at
/// 0.7 the orbit grazes |d| = b and J on the samples has its minimum on a kink of fs: both
/// say they did not converge there, and stop at the same J to 1e-6.
#[test]
fn the_fft_solver_stops_where_minpack_does() {
    let mut cases = starts_along(0.2, &[0.5, 0.7, 0.9]);
    cases.extend(starts_along(1.2, &[0.9, 0.7, 0.5]));
    cases.push((1.5, Start::default()));
    let (fast, minpack) = (ritz("levenberg-marquardt"), ritz("minpack"));
    let (mut converged, mut amplitudes_at_09) = (0, Vec::new());
    for (omega, start) in &cases {
        let model = common::table1(0.1, *omega);
        let a = fast.steady(&model, start, &Control::new()).unwrap();
        let b = minpack.steady(&model, start, &Control::new()).unwrap();
        let (e, flags) = (largest_difference(&a, &b), (&a.details["converged"], &b.details["converged"]));
        let (ja, jb) = (a.details["residual_j"].as_f64().unwrap(), b.details["residual_j"].as_f64().unwrap());
        eprintln!(
            "w = {omega}: amplitude {} vs {}, difference {e:.1e}, converged {flags:?}, J {ja} vs {jb}",
            a.amplitude, b.amplitude
        );
        assert_eq!(flags.0, flags.1, "w = {omega}: converged {flags:?}");
        if b.details["converged"] == true {
            converged += 1;
            assert!(e < 1e-8, "w = {omega}: the solvers differ by {e}");
        } else {
            assert!((ja - jb).abs() <= 1e-6 * jb, "w = {omega}: J {ja} vs {jb}");
        }
        if *omega == 0.9 {
            amplitudes_at_09.push(a.amplitude);
        }
    }
    assert!(converged >= 6, "only {converged} of {} cases converged", cases.len());
    assert!(amplitudes_at_09[0] > 5.0 * amplitudes_at_09[1], "two branches at 0.9: {amplitudes_at_09:?}");
}
