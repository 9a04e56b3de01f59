//! Every answer is held against the exact flow: the cases where approximate methods handed out
//! orbits that do not exist, the energy bound every periodic orbit obeys, and the closure of
//! the time-domain methods' own orbits, integration's held against the exact flow.

use crate::common;

use backlash::methods::build_with;
use backlash::periodic::{check, Answer, CheckSettings};
use backlash::response::{Curve, Directions, SweepRequest};
use backlash::solution::Verdict;
use backlash::sweep::frequency_response;
use backlash::{preset, Control, Harmonic, Model, Start};
use proptest::prelude::*;

fn sweep(method: &str, model: &Model, from: f64, to: f64, points: usize) -> backlash::response::FrequencyResponse {
    let request = SweepRequest { from, to, points, directions: Directions::Up };
    let m = build_with(method, &[]).unwrap();
    frequency_response(m.as_ref(), model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap()
}

/// Ritz's up sweep over Table 1, b = 0.1 rides past the fold onto a solution of its own
/// equations that no orbit of the system has (A = 0.94 at w = 0.974, where the exact flow's
/// orbit has A = 0.043): those rows are `none`, with no stability, and the exact orbit the
/// check found is the small one.
#[test]
fn ritz_past_its_fold_is_no_orbit() {
    let model = common::table1(0.1, 0.8);
    let response = sweep("ritz", &model, 0.6, 1.1, 200);
    let near = |w: f64| response.points.iter().find(|p| (p.omega - w).abs() < 1.5e-3).unwrap();
    let row = near(0.974);
    assert!(row.amplitude > 0.9, "{}", row.amplitude);
    assert_eq!(row.verdict(), Some(Verdict::None));
    assert_eq!((row.stable, row.stability), (None, None));
    // Newton from Ritz's state lands on the one exact orbit there, A = 0.043.
    let nearest = row.exact_check.as_ref().unwrap().nearest.as_ref().map(|o| o.amplitude);
    assert!(nearest.is_none_or(|a| (a - 0.0428).abs() < 1e-3), "{nearest:?}");
    // No row of the sweep is presented as an orbit unless an exact one lies within 5 %, and
    // every stability label is the exact orbit's.
    for p in &response.points {
        let check = p.exact_check.as_ref().unwrap();
        match check.verdict {
            Verdict::Orbit => {
                let orbit = check.nearest.as_ref().unwrap();
                assert!((p.amplitude - orbit.amplitude).abs() <= 0.05 * orbit.amplitude, "w = {}", p.omega);
                assert_eq!(p.stability, Some(orbit.stability), "w = {}", p.omega);
            }
            _ => assert_eq!(p.stability, None, "w = {}", p.omega),
        }
        assert!(p.residual_j.is_some() && p.converged.is_some(), "Ritz rows carry J and convergence");
    }
    assert!(response.points.iter().filter(|p| p.verdict() == Some(Verdict::None)).count() >= 10);
}

/// On clutch_damper_asymmetric Ritz's up sweep climbed to A = 23.0 at w = 1.137, labelled
/// stable: the exact large orbit ends before it. Near its end Ritz's waveform drifts from the
/// exact orbit's (11 % at w = 1.125 with the amplitude within 1 %: not the orbit); at w = 1.101
/// it is within 3 %, and verified.
#[test]
fn ritz_beyond_the_clutch_dampers_fold_has_no_stability() {
    let model = preset::load("clutch_damper_asymmetric", None).unwrap().model;
    let response = sweep("ritz", &model, 0.1, 2.5, 200);
    let at = |w: f64| response.points.iter().find(|p| p.curve == Curve::UP && (p.omega - w).abs() < 1e-3).unwrap();
    let beyond = at(1.1372);
    assert!(beyond.amplitude > 20.0, "{}", beyond.amplitude);
    assert_eq!((beyond.verdict(), beyond.stable), (Some(Verdict::None), None));
    let drifted = at(1.1251);
    let check = drifted.exact_check.as_ref().unwrap();
    assert_eq!((drifted.verdict(), drifted.stable), (Some(Verdict::None), None));
    let (distance, orbit) = (check.distance.unwrap(), check.nearest.as_ref().unwrap());
    assert!(distance.amplitude < 0.01 && distance.waveform > 0.05, "{distance:?}");
    assert!((orbit.amplitude - 21.657).abs() < 1e-3, "{}", orbit.amplitude);
    let before = at(1.101);
    assert_eq!((before.verdict(), before.stable), (Some(Verdict::Orbit), Some(true)));
}

/// Perturbation's closed form holds near w0 only: on the linear preset at w = 0.5 it gives
/// A = 0.010 and mean 0.020 where the exact orbit has 0.040 and 0.005. `steady` refuses it in
/// one line with the check's numbers; its curve marks such rows `none`, with no stability.
#[test]
fn perturbation_far_from_resonance_is_refused() {
    let model = Model { omega: 0.5, ..preset::load("linear", None).unwrap().model };
    let method = build_with("perturbation", &[]).unwrap();
    let e = method.steady(&model, &Start::default(), &Control::new()).unwrap_err().to_string();
    assert!(e.contains("no exact orbit near its answer at w = 0.5 (amplitude 0.01") && !e.contains('\n'), "{e}");
    assert!(e.contains("amplitude 0.03998, mean 0.005"), "{e}");
    let curve = sweep("perturbation", &model, 0.2, 2.0, 200);
    let huge: Vec<_> = curve.points.iter().filter(|p| p.h1 > 1.0).collect();
    assert!(!huge.is_empty(), "the undamped expansion's rows near w0 reach h1 > 1 with Fp = 0.03");
    for p in &curve.points {
        if p.verdict() != Some(Verdict::Orbit) {
            assert_eq!((p.stable, p.stability), (None, None), "w = {}", p.omega);
        }
    }
    assert!(huge.iter().all(|p| p.verdict() == Some(Verdict::None)));
}

/// The check of a hand-made answer: a state on the exact orbit with the orbit's own amplitude
/// and mean is `orbit`; the same state claiming twice the amplitude is `none`, and the
/// reason says how far it is.
#[test]
fn the_verdict_follows_the_distance_from_the_exact_orbit() {
    let model = common::table1(0.1, 0.85);
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let mut answer = Answer::of_steady(&exact);
    let settings = CheckSettings::default();
    let ok = check(&model, &answer, &settings, &Control::new()).unwrap();
    assert_eq!(ok.verdict, Verdict::Orbit);
    assert!(ok.closure.unwrap() < 1e-9, "{:?}", ok.closure);
    answer.amplitude *= 1.04;
    assert_eq!(check(&model, &answer, &settings, &Control::new()).unwrap().verdict, Verdict::Orbit);
    answer.amplitude = 2.0 * exact.amplitude;
    let far = check(&model, &answer, &settings, &Control::new()).unwrap();
    assert_eq!(far.verdict, Verdict::None);
    assert!((far.distance.unwrap().amplitude - 1.0).abs() < 1e-6, "{:?}", far.distance);
    let reason = far.reason.unwrap();
    assert!(
        reason.starts_with("its amplitude differs from") && reason.ends_with("by 1 of that amplitude (tolerance 0.05)"),
        "{reason}"
    );
    // A state off the orbit closes badly; Newton still finds the orbit from it, and the motion
    // from that state (its waveform) is off by about the offset: not the orbit.
    answer.state = [exact.final_state[0] + 0.05, exact.final_state[1]];
    answer.amplitude = exact.amplitude;
    let moved = check(&model, &answer, &settings, &Control::new()).unwrap();
    assert!(moved.closure.unwrap() > 1e-3 && moved.verdict == Verdict::None, "{moved:?}");
    let nearest = moved.nearest.as_ref().unwrap();
    assert!((nearest.amplitude - exact.amplitude).abs() < 1e-9 * exact.amplitude);
    let off = moved.distance.unwrap().waveform * exact.amplitude;
    assert!(off > 0.5 * 0.05 && off < 1.5 * 0.05, "{off}");
    assert!(moved.reason.unwrap().starts_with("its waveform differs from"));
}

/// The energy bound: I Fp / (C w) over the line at w.
/// Integration's orbit is held against the exact flow like any other method's: at its default
/// tolerances it is the exact orbit to about 1e-10 of the amplitude, measured, not assumed;
/// with steps a million times looser it is not within 1e-9 of it, and then it is no orbit and
/// has no stability.
#[test]
fn integrations_orbit_is_held_against_the_exact_flow() {
    let model = Model { omega: 0.7, ..common::table1(0.1, 0.8) };
    let steady = |opts: &[(&str, &str)]| {
        build_with("integration", opts).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap()
    };
    let tight = steady(&[]);
    let check = tight.exact_check.as_ref().unwrap();
    assert_eq!((check.verdict, check.flow.as_str()), (Verdict::Orbit, "exact"));
    let distance = check.distance.unwrap().largest();
    assert!(distance > 0.0 && distance < 1e-8, "{distance}");
    let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let nearest = check.nearest.as_ref().unwrap();
    assert!(
        (nearest.amplitude - exact.amplitude).abs() < 1e-12 * exact.amplitude,
        "{} {}",
        nearest.amplitude,
        exact.amplitude
    );
    assert!(tight.stable.is_some());
    let loose = steady(&[("rtol", "1e-4"), ("atol", "1e-6"), ("check_tolerance", "1e-9")]);
    assert_eq!(loose.period, Some(1));
    let check = loose.exact_check.as_ref().unwrap();
    assert_eq!(check.verdict, Verdict::None, "{check:?}");
    assert!(check.distance.unwrap().largest() > 1e-9 && check.reason.is_some(), "{check:?}");
    assert_eq!((loose.stable, loose.stability, loose.lyapunov_exponent), (None, None, None));
}

fn bound(model: &Model) -> f64 {
    model.harmonics[0].amplitude / (model.damping_per_inertia() * model.omega)
}

prop_compose! {
    /// Models where the energy bound holds: one harmonic of order 1, constant k, e = 0, C > 0.
    fn bounded_models()(
        damping in 0.01..0.3f64,
        stiffness_ratio in 0.0..1.0f64,
        half_backlash in 0.01..1.0f64,
        mean_force in 0.0..0.05f64,
        amplitude in 0.005..0.2f64,
        omega in 0.3..2.5f64,
    ) -> Model {
        Model {
            damping,
            stiffness_ratio,
            mean_force,
            harmonics: vec![Harmonic { order: 1, amplitude, phase: 0.0 }],
            omega,
            ..Model::default()
        }
        .with_half_backlash(half_backlash)
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0e4e_a9c1),
        ..ProptestConfig::default()
    })]

    /// Every verified answer of every method, and every exact orbit a check finds, obeys the
    /// energy bound; every answer over it (by more than the check's tolerance) is `none`; the
    /// exact and integration orbits close on themselves to their tolerance.
    #[test]
    fn verified_answers_obey_the_energy_bound(model in bounded_models()) {
        let bound = bound(&model);
        let mut answered = 0;
        for info in backlash::METHODS {
            // The time-domain search bounded: chaotic models would run 16,000 periods each.
            let search: &[(&str, &str)] = match info.name {
                "exact" | "integration" => &[("max_periods", "1000"), ("lyapunov_periods", "100"), ("transient_budget", "2")],
                _ => &[],
            };
            let method = build_with(info.name, search).unwrap();
            let s = match method.steady(&model, &Start::default(), &Control::new()) {
                Ok(s) => s,
                // The reference methods always answer a bounded model; the others may refuse.
                Err(e) => {
                    prop_assert!(!matches!(info.name, "exact" | "integration"), "{}: {e}", info.name);
                    continue;
                }
            };
            answered += 1;
            let check = s.exact_check.as_ref().unwrap();
            let h1 = s.harmonics[0].amplitude;
            // The ratio of every periodic answer; no bound to hold motion with no period to.
            match (s.period, check.energy_ratio) {
                (Some(_), Some(ratio)) => prop_assert!((ratio - h1 / bound).abs() <= 1e-12 * ratio.max(1.0)),
                (None, ratio) => prop_assert_eq!(ratio, None),
                (Some(_), None) => prop_assert!(false, "{}: no energy ratio", info.name),
            }
            if let Some(orbit) = &check.nearest {
                prop_assert!(orbit.h1 <= bound * (1.0 + 1e-6), "{}: exact orbit h1 {} over {bound}", info.name, orbit.h1);
            }
            match (info.name, check.verdict) {
                ("exact" | "integration", Verdict::Orbit) => {
                    prop_assert!(h1 <= bound * (1.0 + 1e-6), "{}: h1 {h1} over the bound {bound}", info.name);
                    let gap = if info.name == "exact" { 1e-9 } else { 1e-7 };
                    prop_assert!(check.closure.unwrap() < gap, "{}: closure {:?}", info.name, check.closure);
                }
                (_, Verdict::Orbit) => prop_assert!(h1 <= bound * 1.05, "{}: verified h1 {h1} over {bound}", info.name),
                (_, Verdict::None) => prop_assert_eq!(s.stability, None),
                (_, v) => prop_assert!(v.is_aperiodic() && s.period.is_none(), "{}: {v:?}", info.name),
            }
            if h1 > bound * 1.05 {
                prop_assert_eq!(check.verdict, Verdict::None, "{}: h1 {} over {}", info.name, h1, bound);
            }
        }
        prop_assert!(answered >= 2, "only {answered} methods answered");
    }
}
