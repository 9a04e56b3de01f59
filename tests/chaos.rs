//! Motion with no period: "no period" only after the Lyapunov exponent agrees over two
//! successive windows (a transient that settles later does not), a second search budget
//! where they differ, `transient` where it stays undecided; chaotic measures over 1024
//! periods.

use backlash::methods::build_with;
use backlash::methods::shooting::{APERIODIC_SAMPLES, APERIODIC_WINDOW};
use backlash::model::{ContactStage, CosineTerm, Side};
use backlash::{preset, Control, Model, Start, SteadyState};

fn opts(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

fn steady(model: &Model, options: &[(&str, &str)], start: [f64; 2]) -> SteadyState {
    build_with("exact", &opts(options))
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
/// start reaches (exact itself reaches period 1 from d = 1e-9 and period 3 from -1e-9), so a
/// step error of 1e-10 may lead to either. Integration's answer is an orbit of the exact flow,
/// the one exact reaches from next to the origin.
#[test]
fn the_grazing_case_has_two_attractors_and_integration_finds_one() {
    let model = long_transient();
    let integration =
        build_with("integration", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    let near = steady(&model, &[], [1e-9, 0.0]);
    let other = steady(&model, &[], [-1e-9, 0.0]);
    assert_eq!((near.period, other.period), (Some(1), Some(3)));
    // Held against the exact flow from its own state (not its own check, which is itself).
    use backlash::periodic::{check, Answer, CheckSettings};
    let held = check(&model, &Answer::of_steady(&integration), &CheckSettings::default(), &Control::new()).unwrap();
    assert_eq!(held.verdict, backlash::solution::Verdict::Orbit, "{:?}", held.reason);
    assert_eq!(integration.period, near.period);
    assert!((integration.amplitude - near.amplitude).abs() < 1e-8 * near.amplitude);
}
