//! Perturbation and Ritz against closed forms, the exact method and an independent numerical
//! solution of the cubic equation.

use crate::common;

use backlash::fourier::Series;
use backlash::methods::build_with;
use backlash::methods::perturbation::LindstedtPoincare;
use backlash::{Control, Harmonic, Model, Start};

fn free(w0: f64, eps: f64) -> LindstedtPoincare {
    LindstedtPoincare { w0, eps, force: 0.0, mean_force: 0.0, second_order: true }
}

#[test]
fn free_duffing_backbone_in_max_displacement_is_minus_21_over_256() {
    let (w0, a): (f64, f64) = (1.3, 0.7);
    let mut errors = Vec::new();
    for eps in [0.02, 0.01] {
        let textbook = w0 + 3.0 * eps * a * a / (8.0 * w0) - 21.0 / 256.0 * eps * eps * a.powi(4) / w0.powi(3);
        errors.push((free(w0, eps).frequency(a) - textbook).abs());
    }
    // Equal to second order: what is left is O(eps^3) (here none at all).
    assert!(errors[0] < 1e-12 && errors[1] < 1e-12, "{errors:?}");
}

#[test]
fn free_duffing_backbone_in_first_harmonic_is_minus_15_over_256() {
    // The first-harmonic amplitude a1 is measured from the time response (eq. 46 rederived).
    let (w0, a): (f64, f64) = (1.0, 0.9);
    let mut errors = Vec::new();
    for eps in [0.08, 0.04] {
        let lp = free(w0, eps);
        let w = lp.frequency(a);
        let series: Series = lp.series(a, w, 0.0);
        let n = 256;
        let a1: f64 = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU / w;
                series.state(t)[0] * (w * t).cos()
            })
            .sum::<f64>()
            * 2.0
            / n as f64;
        let textbook = w0 + 3.0 * eps * a1 * a1 / (8.0 * w0) - 15.0 / 256.0 * eps * eps * a1.powi(4) / w0.powi(3);
        errors.push((w - textbook).abs());
    }
    // O(eps^3): halving eps divides the error by about 8, and the -21/256 form would leave
    // an O(eps^2) error of 6/256 eps^2 a^4 instead.
    assert!(errors[0] / errors[1] > 6.0, "{errors:?}");
    let wrong_coefficient = 6.0 / 256.0 * 0.04f64.powi(2) * a.powi(4);
    assert!(errors[1] < 0.1 * wrong_coefficient, "{errors:?}");
}

/// The even periodic solution of d'' + w0^2 d + eps d^3 = Fm + Fp cos(w t) with d(0) = a,
/// d'(0) = 0: the frequency w (near `guess`) at which d'(T/2) = 0, by RK4 and the secant
/// method, and d sampled 200 times over the period. Independent of the library.
fn cubic_periodic(w0: f64, eps: f64, fm: f64, fp: f64, a: f64, guess: f64) -> (f64, Vec<f64>) {
    let steps = 20000;
    let run = |w: f64, record: bool| -> (f64, Vec<f64>) {
        let rhs = |t: f64, y: [f64; 2]| [y[1], fm + fp * (w * t).cos() - w0 * w0 * y[0] - eps * y[0].powi(3)];
        let h = std::f64::consts::TAU / w / steps as f64;
        let (mut t, mut y) = (0.0, [a, 0.0]);
        let mut trace = Vec::new();
        let mut v_half = 0.0;
        for i in 0..steps {
            if record && i % 100 == 0 {
                trace.push(y[0]);
            }
            if i == steps / 2 {
                v_half = y[1];
            }
            let k1 = rhs(t, y);
            let k2 = rhs(t + h / 2.0, [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]]);
            let k3 = rhs(t + h / 2.0, [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]]);
            let k4 = rhs(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
            y = [
                y[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                y[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            ];
            t += h;
        }
        (v_half, trace)
    };
    let (mut x0, mut x1) = (guess, guess * (1.0 + 1e-5));
    let (mut f0, mut f1) = (run(x0, false).0, run(x1, false).0);
    for _ in 0..40 {
        if f1 == f0 {
            break;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        (x0, f0, x1) = (x1, f1, x2);
        f1 = run(x1, false).0;
        if (x1 - x0).abs() < 1e-15 {
            break;
        }
    }
    (x1, run(x1, true).1)
}

#[test]
fn small_eps_agrees_with_the_cubic_equation_to_third_order() {
    // At fixed A (d(0)), the frequency and the waveform in phase tau = w t are O(eps^3).
    let (w0, a, fmo, fpo) = (1.0, 0.6, 0.3, 0.5);
    let (mut freq_errors, mut wave_errors) = (Vec::new(), Vec::new());
    for eps in [0.1, 0.05] {
        let lp = LindstedtPoincare { w0, eps, force: eps * eps * fpo, mean_force: eps * eps * fmo, second_order: true };
        let w = lp.frequency(a);
        let (w_num, trace) = cubic_periodic(w0, eps, lp.mean_force, lp.force, a, w);
        let series = lp.series(a, w, 0.0);
        let worst = trace
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let tau = std::f64::consts::TAU * i as f64 / trace.len() as f64;
                (d - series.state(tau / w)[0]).abs()
            })
            .fold(0.0, f64::max);
        freq_errors.push((w_num - w).abs());
        wave_errors.push(worst);
    }
    eprintln!("cubic check: frequency errors {freq_errors:?}, waveform errors {wave_errors:?}");
    for errors in [&freq_errors, &wave_errors] {
        assert!(errors[0] / errors[1] > 6.0, "{errors:?}: halving eps should cut the error about 8x");
        assert!(errors[0] < 0.1f64.powi(3), "{errors:?}");
    }
}

#[test]
fn alpha_one_perturbation_is_the_near_resonance_linear_response() {
    // Light damping: the undamped near-resonance expansion lies within the check's 5 % of the
    // exact orbit over the whole waveform (A = Fp / sqrt((1 - w^2)^2 + (C w)^2) = 0.3077 against
    // 0.3, and a phase lag atan(C w / (1 - w^2)) = 1.1 degrees: 3 % at worst). At C = 0.005 the lag
    // of 2.8 degrees alone puts the waveform 5.4 % off.
    let model =
        Model { stiffness_ratio: 1.0, damping: 0.002, mean_force: 0.0, omega: 0.95, ..common::table1(1.0, 0.95) };
    let method = build_with("perturbation", &[]).unwrap();
    let s = method.steady(&model, &Start::default(), &Control::new()).unwrap();
    assert!(s.details["eps"].as_f64().unwrap().abs() < 1e-12);
    let a = s.details["generating_amplitude"].as_f64().unwrap();
    let expected = 0.03 / (2.0 * 1.0 * (1.0 - 0.95));
    assert!((a - expected).abs() < 1e-9 * expected, "{a} vs {expected}");
    let check = s.exact_check.as_ref().unwrap();
    let nearest = check.nearest.as_ref().unwrap();
    let linear = 0.03 / ((1.0 - 0.95f64 * 0.95).powi(2) + (0.002f64 * 0.95).powi(2)).sqrt();
    assert!((nearest.amplitude - linear).abs() < 1e-9 * linear, "{} vs {linear}", nearest.amplitude);
    // Its stability is the exact orbit's: a linear orbit is stable.
    assert_eq!(s.stable, Some(true));
    assert!(s.details["stability_from"].as_str().unwrap().contains("exact orbit"));
    assert!(s.details["note"].as_str().unwrap().contains("damping neglected"));
    // 25 times the damping puts the exact orbit 8 % below the expansion: refused, in one line.
    let damped = Model { damping: 0.05, ..model };
    let e = method.steady(&damped, &Start::default(), &Control::new()).unwrap_err().to_string();
    assert!(e.starts_with("perturbation: no exact orbit near its answer at w = 0.95"), "{e}");
    assert!(e.contains("amplitude 0.2766") && !e.contains('\n'), "{e}");
}

#[test]
fn alpha_one_ritz_is_the_exact_linear_steady_state() {
    let model = Model {
        stiffness_ratio: 1.0,
        harmonics: vec![
            Harmonic { order: 1, amplitude: 0.03, phase: 0.4 },
            Harmonic { order: 2, amplitude: 0.01, phase: -1.0 },
        ],
        ..common::table1(1.0, 0.8)
    };
    let ritz = build_with("ritz", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    for k in 0..4 {
        let (r, e) = (ritz.harmonics[k], exact.harmonics[k]);
        assert!((r.amplitude - e.amplitude).abs() < 1e-10, "h{}: {} vs {}", k + 1, r.amplitude, e.amplitude);
    }
    assert!((ritz.mean - exact.mean).abs() < 1e-12);
    assert!(ritz.details["residual_j"].as_f64().unwrap() < 1e-20);
}

/// The largest error of the measured quantities against the exact steady state.
fn error_against(exact: &backlash::SteadyState, other: &backlash::SteadyState) -> f64 {
    let mut e = (other.max - exact.max).abs().max((other.min - exact.min).abs()).max((other.mean - exact.mean).abs());
    for k in 0..5 {
        e = e.max((other.harmonics[k].amplitude - exact.harmonics[k].amplitude).abs());
    }
    e
}

#[test]
fn ritz_with_exact_fs_converges_to_the_exact_orbit_as_harmonics_are_added() {
    let model = common::table1(0.1, 0.7);
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let (mut errors, mut residuals) = (Vec::new(), Vec::new());
    for set in ["1", "1-3", "1-7", "1-15", "1-31"] {
        let ritz = build_with("ritz", &[("harmonics", set), ("samples", "8192")]).unwrap();
        let s = ritz.steady(&model, &Start::default(), &Control::new()).unwrap();
        errors.push(error_against(&exact, &s));
        residuals.push(s.details["residual_j"].as_f64().unwrap());
    }
    eprintln!("ritz against exact, harmonics 1, 1-3, 1-7, 1-15, 1-31: errors {errors:?}, J {residuals:?}");
    // Nested trial spaces: the minimum of J can only fall.
    for pair in residuals.windows(2) {
        assert!(pair[1] <= pair[0] * (1.0 + 1e-9), "J must not grow: {residuals:?}");
    }
    // The orbit error falls by orders of magnitude (not monotonically in its tail: Ritz
    // minimises the residual, whose d'' term weighs the high harmonics as k^4).
    assert!(errors[1] < errors[0] / 5.0 && errors[4] < errors[1] / 100.0, "{errors:?}");
    assert!(errors[4] < 1e-5, "{errors:?}");
}

#[cfg(feature = "simplex")]
#[test]
fn polynomial_ritz_finds_the_main_component_not_the_further_ones() {
    let model = common::table1(0.1, 0.7);
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    for options in [
        vec![("harmonics", "1,3"), ("force", "poly3")],
        vec![("harmonics", "1,3,5"), ("force", "poly5")],
        vec![("harmonics", "1,3,5"), ("force", "poly5"), ("minimizer", "nelder-mead")],
    ] {
        let s = build_with("ritz", &options).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        let main = (s.harmonics[0].amplitude - exact.harmonics[0].amplitude).abs() / exact.harmonics[0].amplitude;
        assert!(main < 0.1, "{options:?}: h1 off by {main}");
        // The further components the exact orbit has (h2..h5 above 1e-4): some are badly off.
        let further = (1..5)
            .filter(|&k| exact.harmonics[k].amplitude > 1e-4)
            .map(|k| (s.harmonics[k].amplitude - exact.harmonics[k].amplitude).abs() / exact.harmonics[k].amplitude)
            .fold(0.0, f64::max);
        assert!(further > 0.2, "{options:?}: further components within {further}");
    }
}

#[cfg(feature = "simplex")]
#[test]
fn nelder_mead_and_levenberg_marquardt_find_the_same_minimum() {
    let model = common::table1(0.1, 0.7);
    let run = |m: &str| {
        build_with("ritz", &[("harmonics", "1,3"), ("force", "poly3"), ("minimizer", m)])
            .unwrap()
            .steady(&model, &Start::default(), &Control::new())
            .unwrap()
    };
    let (a, b) = (run("levenberg-marquardt"), run("nelder-mead"));
    assert!((a.harmonics[0].amplitude - b.harmonics[0].amplitude).abs() < 1e-6);
    assert!((a.harmonics[2].amplitude - b.harmonics[2].amplitude).abs() < 1e-6);
}

#[test]
fn settings_errors_list_the_valid_values() {
    let e = build_with("ritz", &[("force", "poly7")]).err().unwrap().to_string();
    assert!(e.contains("exact, poly1, poly3, poly5"), "{e}");
    let e = build_with("perturbation", &[("shape", "x")]).err().unwrap().to_string();
    assert!(e.contains("fit_range, order, branch"), "{e}");
}

#[test]
fn the_perturbation_curve_rows_match_its_steady_states() {
    use backlash::response::{Curve, Directions, SweepRequest};
    use backlash::solution::Verdict;
    use backlash::sweep::frequency_response;
    // Light damping: the undamped expansion's phase is near the exact orbit's on some rows.
    let model = Model { damping: 0.002, ..common::table1(0.1, 0.8) };
    let method = build_with("perturbation", &[("branch", "out_of_phase")]).unwrap();
    let request = SweepRequest { from: 0.85, to: 0.87, points: 5, directions: Directions::Both };
    let curve = frequency_response(method.as_ref(), &model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
    let verified: Vec<_> = curve.points.iter().filter(|p| p.verdict() == Some(Verdict::Orbit)).collect();
    assert!(!verified.is_empty() && verified.len() < curve.points.len(), "{}", verified.len());
    for row in &curve.points {
        let here = Model { omega: row.omega, ..model.clone() };
        // The root next to the row's amplitude, on its side.
        let sign = if row.curve == Curve::InPhase { 1.0 } else { -1.0 };
        let start = Start { warm: Some(vec![sign * row.amplitude]), ..Start::default() };
        let branch = if row.curve == Curve::InPhase { "in_phase" } else { "out_of_phase" };
        let on_branch = build_with("perturbation", &[("branch", branch)]).unwrap();
        match on_branch.steady(&here, &start, &Control::new()) {
            Ok(s) => {
                assert_eq!(row.verdict(), Some(Verdict::Orbit), "w = {}: the steady state is verified", row.omega);
                for (a, b) in [
                    (row.max, s.max),
                    (row.min, s.min),
                    (row.mean, s.mean),
                    (row.h1, s.harmonics[0].amplitude),
                    (row.h3, s.harmonics[2].amplitude),
                ] {
                    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
                }
                assert_eq!(row.stability, s.stability);
            }
            Err(e) => {
                assert_eq!(row.verdict(), Some(Verdict::None), "w = {}: {e}", row.omega);
                assert!(e.to_string().contains("no exact orbit near its answer"), "{e}");
            }
        }
    }
    assert!(curve.points.iter().any(|p| p.curve == Curve::InPhase));
}
