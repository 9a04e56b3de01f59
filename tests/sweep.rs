//! Frequency sweeps: hysteresis and jumps of Table 1 with b = 0.1.

use crate::common;

use backlash::methods::build_with;
use backlash::response::{Curve, Directions, SweepRequest};
use backlash::sweep::frequency_response;
use backlash::Control;

/// A method's frequency response with its default settings, from rest.
fn response_of(name: &str, model: &backlash::Model, request: &SweepRequest) -> backlash::response::FrequencyResponse {
    let method = build_with(name, &[]).unwrap();
    frequency_response(method.as_ref(), model, request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap()
}

/// The frequency between the two points where the amplitude changes by more than `factor`.
fn jumps(points: &[(f64, f64)], factor: f64) -> Vec<f64> {
    points
        .windows(2)
        .filter(|w| (w[1].1 / w[0].1).max(w[0].1 / w[1].1) > factor)
        .map(|w| 0.5 * (w[0].0 + w[1].0))
        .collect()
}

#[test]
fn table1_b01_jumps_down_going_up_and_up_well_below_going_down() {
    let model = common::table1(0.1, 0.8);
    let request = SweepRequest { from: 0.6, to: 1.1, points: 101, directions: Directions::Both };
    let response = response_of("exact", &model, &request);
    let pick = |d: Curve| -> Vec<(f64, f64)> {
        response.points.iter().filter(|p| p.curve == d).map(|p| (p.omega, p.amplitude)).collect()
    };
    let up = pick(Curve::UP);
    let down = pick(Curve::DOWN);
    assert_eq!(up.len(), 101);
    assert_eq!(down.len(), 101);
    let up_jumps = jumps(&up, 3.0);
    let down_jumps = jumps(&down, 2.0);
    assert_eq!(up_jumps.len(), 1, "up: {up_jumps:?}");
    assert_eq!(down_jumps.len(), 1, "down: {down_jumps:?}");
    assert!((up_jumps[0] - 0.93).abs() < 0.01, "up jump at {}", up_jumps[0]);
    assert!(down_jumps[0] < 0.85, "down jump at {}", down_jumps[0]);
    // Between the jumps the two sweeps sit on different branches.
    let at = |v: &[(f64, f64)], w: f64| v.iter().find(|p| (p.0 - w).abs() < 1e-9).unwrap().1;
    assert!(at(&up, 0.8) > 3.0 * at(&down, 0.8));
    // Every point is a stable periodic orbit, the way a rig would show it.
    assert!(response.points.iter().all(|p| p.stable == Some(true)));
}

/// Cancelled mid-sweep, every method stops within one point (or one continuation step) of
/// the cancel, and says so.
#[test]
fn sweeps_stop_within_one_point_of_a_cancel() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let model = common::table1(0.1, 0.8);
    for name in ["exact", "integration", "ritz", "perturbation", "hbm"] {
        let method = build_with(name, &[]).unwrap();
        let control = Control::new();
        let seen = AtomicUsize::new(0);
        let request = SweepRequest { from: 0.6, to: 1.1, points: 400, directions: Directions::Up };
        let sink = |_: &backlash::response::SweepPoint| {
            if seen.fetch_add(1, Ordering::SeqCst) + 1 == 5 {
                control.cancel();
            }
        };
        let r = frequency_response(method.as_ref(), &model, &request, [0.0, 0.0], &control, &sink);
        assert!(r.unwrap_err().is_cancelled(), "{name}");
        let n = seen.load(Ordering::SeqCst);
        assert!((5..=6).contains(&n), "{name}: {n} points after a cancel at the fifth");
    }
}

#[test]
fn integration_sweep_agrees_with_exact() {
    let model = common::table1(0.1, 0.8);
    let request = SweepRequest { from: 0.6, to: 1.1, points: 21, directions: Directions::Up };
    let (a, b) = (response_of("exact", &model, &request), response_of("integration", &model, &request));
    for (x, y) in a.points.iter().zip(&b.points) {
        assert!((x.amplitude - y.amplitude).abs() < 1e-6, "w={}: {} vs {}", x.omega, x.amplitude, y.amplitude);
    }
}

#[test]
fn landmarks_are_the_jumps_of_the_sweeps_and_the_folds_of_the_branch() {
    use backlash::response::LandmarkKind;
    let model = common::table1(0.1, 0.8);
    let request = SweepRequest { from: 0.6, to: 1.1, points: 101, directions: Directions::Both };
    let exact = response_of("exact", &model, &request);
    let jumps: Vec<f64> = exact.landmarks().iter().filter(|l| l.kind == LandmarkKind::Jump).map(|l| l.omega).collect();
    assert_eq!(jumps.len(), 2, "{jumps:?}");
    assert!((jumps[0] - 0.7425).abs() < 0.006 && (jumps[1] - 0.9275).abs() < 0.006, "{jumps:?}");
    let hbm = response_of("hbm", &model, &request);
    let folds: Vec<f64> = hbm.landmarks().iter().filter(|l| l.kind == LandmarkKind::Fold).map(|l| l.omega).collect();
    assert_eq!(folds.len(), 2, "{folds:?}");
    // Each fold sits within one grid step of a jump.
    for (f, j) in folds.iter().zip(&jumps) {
        assert!((f - j).abs() < 0.006, "fold {f} vs jump {j}");
    }
}

#[test]
fn every_methods_response_is_compared_with_the_exact_sweeps() {
    use backlash::compare::{candidates, compare_responses};
    let model = common::table1(0.1, 0.8);
    let request = SweepRequest { from: 0.6, to: 1.1, points: 41, directions: Directions::Both };
    let settings: Vec<_> =
        backlash::METHODS.iter().map(|m| backlash::methods::default_settings(m.name).unwrap()).collect();
    let seen = std::sync::Mutex::new(Vec::new());
    let rows = compare_responses(&model, &request, &candidates(&settings), [0.0, 0.0], &Control::new(), &|c| {
        seen.lock().unwrap().push(c.method.clone())
    });
    assert_eq!(rows.len(), 5);
    assert_eq!(seen.into_inner().unwrap()[0], "exact", "the exact one first, each sent as it is done");
    let agreement = |name: &str| rows.iter().find(|r| r.method == name).unwrap().agreement.unwrap();
    eprintln!("agreements: {:?}", rows.iter().map(|r| (r.method.clone(), r.agreement)).collect::<Vec<_>>());
    let exact = agreement("exact");
    assert_eq!((exact.missed, exact.extra, exact.non_orbits), (0.0, Some(0.0), 0));
    // Integration lands on the exact orbits at every frequency, and every one of its points is
    // verified.
    let integration = agreement("integration");
    assert!(integration.missed < 1e-8 && integration.extra.unwrap() < 1e-8, "{integration:?}");
    assert_eq!((integration.non_orbits, integration.verified), (0, 82));
    // Harmonic balance's branch passes through every point of the exact sweeps; its 25
    // harmonics put the upper fold a little past the exact one (w = 0.9277 with A = 0.62 has
    // no exact orbit), and it is off by at most 0.2 % of that amplitude near the fold.
    let hbm = agreement("hbm");
    assert!(hbm.missed < 1e-3 && hbm.extra.unwrap() < 2e-3 * 0.62, "{hbm:?}");
    assert!(hbm.non_orbits <= 2, "{hbm:?}");
    // Perturbation and Ritz have points no exact orbit is near, and never count them
    // (perturbation's undamped phase keeps every one of its waveforms off: no extra at all).
    for name in ["perturbation", "ritz"] {
        let a = agreement(name);
        assert!(a.non_orbits > 0 && a.extra.is_none_or(|e| e < 0.05 * 0.5), "{name}: {a:?}");
        assert!(a.missed > integration.missed, "{name}: {a:?}");
    }
    // The distance distribution of the verified points (issue 30): the exact method's is 0,
    // integration's (held against the exact flow like every other method's) is its step
    // tolerance's, and an approximate method's worst verified point is within the check's
    // tolerance, its median well below.
    assert_eq!((exact.distance_median, exact.distance_worst), (Some(0.0), Some(0.0)));
    let (median, worst) = (integration.distance_median.unwrap(), integration.distance_worst.unwrap());
    assert!(median <= worst && worst < 1e-7 && worst > 0.0, "{integration:?}");
    for a in [hbm, agreement("ritz")] {
        let (median, worst) = (a.distance_median.unwrap(), a.distance_worst.unwrap());
        assert!(median <= worst && worst <= 0.05 && worst > 0.0, "{a:?}");
    }
    assert!(hbm.distance_median.unwrap() < 0.1 * hbm.distance_worst.unwrap(), "{hbm:?}");
}

/// A streamed sweep hands each row on as it is computed (a sink that refuses the third row
/// has seen three, and its error is the sweep's), and an error in one direction stops the
/// other one too; a streamed bifurcation diagram likewise.
#[test]
fn streamed_sweeps_and_diagrams_stop_at_their_sinks_error() {
    use backlash::analysis::bifurcation_columns;
    use backlash::sweep::frequency_response_streamed;
    use backlash::Error;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let model = common::table1(0.1, 0.8);
    let exact = build_with("exact", &[]).unwrap();
    let refuse_third = |seen: &AtomicUsize| -> backlash::Result<()> {
        match seen.fetch_add(1, Ordering::SeqCst) {
            2 => Err(Error::Input("the third row".into())),
            _ => Ok(()),
        }
    };
    let up = SweepRequest { from: 0.6, to: 1.1, points: 40, directions: Directions::Up };
    let seen = AtomicUsize::new(0);
    let done = frequency_response_streamed(exact.as_ref(), &model, &up, [0.0, 0.0], &Control::new(), &|_, _| {
        refuse_third(&seen)
    });
    assert!(matches!(done, Err(Error::Input(ref e)) if e == "the third row"), "{done:?}");
    assert_eq!(seen.load(Ordering::SeqCst), 3);
    // Both ways: the other direction stops within a row of the error.
    let both = SweepRequest { directions: Directions::Both, ..up };
    let seen = AtomicUsize::new(0);
    let done = frequency_response_streamed(exact.as_ref(), &model, &both, [0.0, 0.0], &Control::new(), &|part, _| {
        if part == 0 {
            refuse_third(&seen)
        } else {
            // The sweep down waits for the sweep up's error.
            while seen.load(Ordering::SeqCst) < 3 {
                std::thread::yield_now();
            }
            seen.fetch_add(1, Ordering::SeqCst);
            Ok(())
        }
    });
    assert!(matches!(done, Err(Error::Input(ref e)) if e == "the third row"), "{done:?}");
    assert!(seen.load(Ordering::SeqCst) <= 5, "rows after the error: {}", seen.load(Ordering::SeqCst) - 3);
    let seen = AtomicUsize::new(0);
    let done = bifurcation_columns(&model, &both, [0.0, 0.0], 10, 2, &Control::new(), &|_, _| refuse_third(&seen));
    assert!(matches!(done, Err(Error::Input(ref e)) if e == "the third row"), "{done:?}");
    // Each part stops at its next column: at most one more per part (8 chunks a direction on
    // up to 2 threads here) after the error, of 80.
    assert!(seen.load(Ordering::SeqCst) < 80, "{}", seen.load(Ordering::SeqCst));
}
