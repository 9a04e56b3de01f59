//! Motion with no period: "no period" only after the Lyapunov exponent agrees over two
//! successive windows (a transient that settles later does not), a second search budget
//! where they differ, `transient` where it stays undecided; chaotic measures over 1024
//! periods.

use backlash::methods::build_with;
use backlash::methods::shooting::{APERIODIC_SAMPLES, APERIODIC_WINDOW};
use backlash::model::{ContactStage, CosineTerm, Side};
use backlash::{preset, Control, Model, Start, SteadyState};

use backlash::solution::Verdict;

fn steady(model: &Model, options: &[(&str, &str)], start: [f64; 2]) -> SteadyState {
    build_with("exact", options)
        .unwrap()
        .steady(model, &Start { state: start, ..Start::default() }, &Control::new())
        .unwrap()
}

/// Issue 21's grazing case: a transient that looks chaotic for about 300 periods, then settles
/// on a period-3 orbit.
fn long_transient() -> Model {
    let mut model = preset::load("free_play", None).unwrap().model;
    model.transmission_error = vec![CosineTerm { order: 1, amplitude: 0.079067, phase: 0.162355 }];
    model.stages = vec![ContactStage { side: Side::Back, at: 5.917478, stiffness: 3.704963 }];
    model.drive_clearance = 0.782648;
    model.back_clearance = 0.912137;
    model.omega = 1.719055;
    model
}

#[test]
fn a_transient_that_settles_after_the_budget_is_no_chaos() {
    let model = long_transient();
    let full = steady(&model, &[], [0.0, 0.0]);
    assert_eq!(full.period, Some(3));
    // With a budget of 100 periods the search once ended on "no period"; the windows after it
    // see the motion contract, and the second budget finds the orbit.
    let short = steady(&model, &[("max_periods", "100")], [0.0, 0.0]);
    assert_eq!(short.period, Some(3), "{:?} {:?}", short.period, short.lyapunov_exponent);
    assert!((short.amplitude - full.amplitude).abs() < 1e-9);
}

#[test]
fn chaotic_measures_agree_from_any_start() {
    // spur_mesh at w = 1.7518: an intermittent chaotic set; over 64 periods its amplitude
    // read 0.27 to 1.5 from different starts.
    let model = Model { omega: 1.7518, ..preset::load("spur_mesh", None).unwrap().model };
    let found: Vec<SteadyState> =
        [[0.0, 0.0], [0.5, 0.0], [-0.3, 0.0]].iter().map(|&z| steady(&model, &[], z)).collect();
    let amplitudes: Vec<f64> = found.iter().map(|s| s.amplitude).collect();
    for s in &found {
        assert_eq!(s.period, None);
        assert!(!s.transient);
        assert!(s.lyapunov_exponent.unwrap() > 0.05, "{:?}", s.lyapunov_exponent);
        assert_eq!(s.orbit.states.len(), APERIODIC_WINDOW as usize * APERIODIC_SAMPLES);
        assert_eq!(s.rattle.regime, backlash::rattle::Regime::DoubleSided);
    }
    let (lo, hi) = amplitudes.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo < 0.03 * hi, "{amplitudes:?}");
}

#[test]
fn undecided_motion_is_flagged_transient() {
    let model = Model { omega: 1.7518, ..preset::load("spur_mesh", None).unwrap().model };
    // Without an exponent there is no test to pass; a clear verdict is never given.
    let off = steady(&model, &[("lyapunov", "off"), ("max_periods", "200")], [0.0, 0.0]);
    assert_eq!(off.period, None);
    assert!(off.transient && off.lyapunov_exponent.is_none());
    let text = serde_json::to_string(&off).unwrap();
    assert!(text.contains("\"transient\":true"), "{text}");
    // A periodic answer never carries the flag.
    let periodic = steady(&long_transient(), &[], [0.0, 0.0]);
    assert!(!serde_json::to_string(&periodic).unwrap().contains("transient"));
}

/// Issue 21's "integration lands on another attractor than exact" near the grazing orbit:
/// the two coexist and the ~300-period chaotic transient between them decides which one a
/// start reaches (starts 1e-9 apart have reached either, which one changing with the last bits
/// of the flow's arithmetic), so a step error of 1e-10 may lead to either. The attractor finder
/// sees both (and a period-5 orbit); integration's answer is one of the exact flow's orbits.
#[test]
fn the_grazing_case_has_two_attractors_and_integration_finds_one() {
    let model = long_transient();
    let integration =
        build_with("integration", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let exact = build_with("exact", &[]).unwrap();
    let found = backlash::analysis::coexisting_attractors(exact.as_ref(), &model, 4, &Control::new()).unwrap();
    let reached: Vec<SteadyState> = found.into_iter().map(|a| a.steady).collect();
    let periods: std::collections::BTreeSet<_> = reached.iter().map(|s| s.period).collect();
    assert!(periods.contains(&Some(1)) && periods.contains(&Some(3)), "{periods:?}");
    // Held against the exact flow from its own state (not its own check, which is itself).
    use backlash::periodic::{check, Answer, CheckSettings};
    let held = check(&model, &Answer::of_steady(&integration), &CheckSettings::default(), &Control::new()).unwrap();
    assert_eq!(held.verdict, backlash::solution::Verdict::Orbit, "{:?}", held.reason);
    let same = reached.iter().find(|s| s.period == integration.period).expect("one of the two");
    assert!((integration.amplitude - same.amplitude).abs() < 1e-8 * same.amplitude);
}

/// Issue 25: free_play at w = 1.37 wanders chaotically (exponent 0.125) for thousands of
/// periods, then lands on a period-2 orbit; how long depends on the rounding of every step
/// (15,500 periods by one integrator, from under 1,000 to over 6,000 by the exact flow as its
/// root search changed). The stable orbit is found by shooting from points of the run, and the
/// run goes on until it lands: the answer is the orbit, not chaos. With no further budget the
/// same motion either has landed (the orbit) or is `transient` and names the stable orbit it
/// has not reached: never chaos.
#[test]
fn a_long_chaotic_transient_runs_on_to_its_stable_orbit() {
    let model = Model { omega: 1.37, ..preset::load("free_play", None).unwrap().model };
    let landed = steady(&model, &[], [0.0, 0.0]);
    assert_eq!(landed.period, Some(2));
    assert_eq!(landed.exact_check.as_ref().unwrap().verdict, Verdict::Orbit);
    let cut = steady(&model, &[("transient_budget", "1")], [0.0, 0.0]);
    let verdict = cut.exact_check.as_ref().unwrap().verdict;
    if cut.period.is_some() {
        assert_eq!((cut.period, verdict), (Some(2), Verdict::Orbit), "{cut:?}");
        return;
    }
    assert!(cut.transient && verdict == Verdict::Aperiodic, "{cut:?}");
    let orbit = cut.stable_orbit.expect("the stable orbit beside the transient");
    assert_eq!(orbit.period, 2);
    assert!(orbit.spectral_radius < 1.0);
    // The orbit it names is a stable orbit of the exact flow (its state at t = 0 starts it);
    // not necessarily the one the longer run lands on: two stable period-2 orbits coexist here
    // (amplitudes 0.2474 and 0.2407).
    let on = steady(&model, &[], orbit.state);
    assert_eq!((on.period, on.stable), (Some(2), Some(true)));
    let closure = on.exact_check.as_ref().unwrap().closure.unwrap();
    assert!(closure < 1e-9, "{closure}");
    assert!(
        (on.final_state[0] - orbit.state[0]).abs() < 1e-8 * landed.amplitude,
        "{:?} vs {:?}",
        on.final_state,
        orbit.state
    );
}

/// Issue 25: kahraman_singh with its damping on d (as the preset was) at w = 0.805 contracts
/// (exponent -0.005) onto a stable period-16 orbit, longer than the default `max_multiple` of
/// 8: the search goes on to longer periods where the motion contracts, and reports it.
#[test]
fn contracting_motion_is_searched_for_longer_periods() {
    let preset = preset::load("kahraman_singh", None).unwrap().model;
    let model = Model { omega: 0.805, damping_on: backlash::model::DampingOn::Displacement, ..preset };
    let s = steady(&model, &[], [0.0, 0.0]);
    let period = s.period.expect("a period");
    assert!(period > 8, "{period}");
    assert_eq!(s.exact_check.as_ref().unwrap().verdict, Verdict::Orbit);
    assert_eq!(s.stable, Some(true));
}

/// Issue 25: table1_b01 undamped at w = 10 from d = 0.01 never leaves the inner stage: a
/// linear undamped motion, two incommensurate frequencies. Its finite-window exponent is
/// positive (5.5e-4) but within its own bound: quasi-periodic, never chaotic.
#[test]
fn undamped_linear_motion_is_quasi_periodic_not_chaos() {
    let model = Model { damping: 0.0, omega: 10.0, ..preset::load("table1_b01", None).unwrap().model };
    let s = steady(&model, &[("max_periods", "1000"), ("lyapunov_periods", "200")], [0.01, 0.0]);
    assert_eq!(s.period, None);
    assert!(s.amplitude < model.drive_clearance, "{}", s.amplitude);
    assert_eq!(s.exact_check.as_ref().unwrap().verdict, Verdict::QuasiPeriodic);
    let [a, b] = s.lyapunov_windows.unwrap();
    assert!(a.abs() < 0.01 / model.period() && b.abs() < 0.01 / model.period(), "{a} {b}");
}

/// A clearly chaotic set keeps its verdict: free_play at w = 1.05 (exponent about 0.11 in
/// both windows).
#[test]
fn a_chaotic_set_is_chaotic() {
    let model = Model { omega: 1.05, ..preset::load("free_play", None).unwrap().model };
    let s = steady(&model, &[], [0.0, 0.0]);
    assert_eq!((s.period, s.exact_check.as_ref().unwrap().verdict), (None, Verdict::Chaotic));
    let [a, b] = s.lyapunov_windows.unwrap();
    assert!(a > 0.05 && b > 0.05, "{a} {b}");
    assert!(!s.transient);
}
