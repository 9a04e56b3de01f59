//! Issue 30: the library on bad input, through its public API only. Every call below either
//! answers or refuses in one line naming what is wrong: none panics, none runs without end,
//! and none returns an answer built on a setting that means nothing.

use backlash::continuation::{boundary, branch, ContinuationSettings, EventKind, ParameterRange};
use backlash::map::{Axis, MapSpec, Shard};
use backlash::methods::build_with;
use backlash::periodic::{check, Answer, CheckSettings};
use backlash::{preset, Control, Model, Start};

fn b01() -> Model {
    preset::load("table1_b01", None).unwrap().model
}

/// One line that names `what`.
fn refused<T: std::fmt::Debug>(result: backlash::error::Result<T>, what: &str) {
    let text = result.expect_err(what).to_string();
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.contains(what), "`{what}` not named in: {text}");
}

#[test]
fn continuation_settings_that_mean_nothing_are_refused_by_every_entry() {
    let model = b01();
    let omega = ParameterRange::new("omega", 0.6, 1.1, &model).unwrap();
    let force = ParameterRange::new("mean_force", 0.0, 0.01, &model).unwrap();
    let base = ContinuationSettings::default();
    let cases = [
        (ContinuationSettings { samples: 0, ..base }, "samples"),
        (ContinuationSettings { step: f64::NAN, ..base }, "step"),
        (ContinuationSettings { step: 0.0, step_min: 0.0, ..base }, "step"),
        (ContinuationSettings { step_max: f64::INFINITY, ..base }, "step_max"),
        (ContinuationSettings { iterations: 0, ..base }, "iterations"),
        (ContinuationSettings { tolerance: -1e-11, ..base }, "tolerance"),
        (ContinuationSettings { tolerance: f64::NAN, ..base }, "tolerance"),
        (ContinuationSettings { max_points: 1, ..base }, "max_points"),
        (ContinuationSettings { max_turn: f64::NAN, ..base }, "max_turn"),
        (ContinuationSettings { newton_step: 0.0, ..base }, "newton_step"),
        (ContinuationSettings { on_hyperplane: f64::NAN, ..base }, "on_hyperplane"),
    ];
    // Every knob is reachable from --opt, each checked as validate checks it.
    for key in backlash::continuation::SETTING_KEYS {
        let mut s = base;
        assert!(s.set(key, "nonsense").is_err(), "{key}");
    }
    let mut s = base;
    s.set("newton_step", "0.1").unwrap();
    s.set("on_hyperplane", "1e-10").unwrap();
    s.set("tolerance", "1e-9").unwrap();
    s.set("iterations", "20").unwrap();
    s.set("max_turn", "0.5").unwrap();
    assert_eq!((s.newton_step, s.on_hyperplane, s.tolerance, s.iterations, s.max_turn), (0.1, 1e-10, 1e-9, 20, 0.5));
    refused(
        {
            let mut t = s;
            t.set("iterations", "0")
        },
        "iterations",
    );
    for (settings, what) in cases {
        refused(settings.validate(), what);
        refused(branch(&model, &omega, [0.0, 0.0], &settings, &Control::new(), &|_| {}), what);
        let found = boundary(&model, EventKind::Fold, &omega, &force, [0.0, 0.0], &settings, &Control::new());
        refused(found, what);
    }
    assert!(base.validate().is_ok());
}

#[test]
fn a_check_refuses_periods_and_tolerances_that_mean_nothing() {
    let model = Model { omega: 0.85, ..b01() };
    let answer = |period| Answer {
        state: [0.0, 0.05],
        period,
        amplitude: 0.06,
        mean: 0.0,
        lines: [0.06, 0.0, 0.0],
        waveform: None,
    };
    let settings = CheckSettings::default();
    refused(check(&model, &answer(Some(0)), &settings, &Control::new()), "period");
    refused(check(&model, &answer(Some(u32::MAX)), &settings, &Control::new()), "period");
    for tolerance in [f64::NAN, -0.05, 0.0, f64::INFINITY] {
        refused(check(&model, &answer(Some(1)), &CheckSettings { tolerance }, &Control::new()), "tolerance");
    }
    let bad_state = Answer { state: [f64::NAN, 0.0], ..answer(Some(1)) };
    refused(check(&model, &bad_state, &settings, &Control::new()), "state");
}

#[test]
fn shards_and_axes_that_mean_nothing_are_refused() {
    refused(Shard { index: 1, count: 0 }.rows(5), "shard");
    refused(Shard { index: 0, count: 2 }.rows(5), "shard");
    refused(Shard { index: 3, count: 2 }.rows(5), "shard");
    assert_eq!(Shard { index: 2, count: 2 }.rows(5).unwrap(), vec![1, 3]);
    let model = b01();
    let exact = build_with("exact", &[]).unwrap();
    let huge = Axis { key: "omega".into(), from: 0.2, to: 2.0, points: usize::MAX };
    let spec = MapSpec::new(huge, Axis::new("mean_force", 0.0, 0.05, 3).unwrap());
    refused(backlash::map::row(&model, exact.as_ref(), &spec, 0, &Control::new()), "points");
    let spec = MapSpec::new(Axis::new("omega", 0.2, 2.0, 3).unwrap(), Axis::new("mean_force", 0.0, 0.05, 3).unwrap());
    refused(backlash::map::row(&model, exact.as_ref(), &spec, 3, &Control::new()), "row");
}

#[test]
fn time_responses_refuse_times_that_mean_nothing() {
    let model = Model { omega: 0.85, ..b01() };
    for name in ["exact", "integration"] {
        let method = build_with(name, &[]).unwrap();
        for times in [vec![f64::NAN], vec![f64::INFINITY], vec![1e300], vec![-1.0], vec![2.0, 1.0]] {
            refused(method.time_response(&model, [0.0, 0.0], &times, &Control::new()), "time");
        }
        refused(method.time_response(&model, [f64::NAN, 0.0], &[1.0], &Control::new()), "state");
        assert_eq!(method.time_response(&model, [0.0, 0.0], &[0.0, 1.0, 1.0, 2.0], &Control::new()).unwrap().len(), 4);
    }
}

#[test]
fn approximate_methods_refuse_what_their_check_cannot_run() {
    // w = 1e-20 puts 1e20 oscillations in a period: the exact check cannot follow it, so the
    // answer is refused at once instead of checked without end.
    let model = Model { omega: 1e-20, ..b01() };
    for name in ["ritz", "perturbation"] {
        let method = build_with(name, &[]).unwrap();
        refused(method.steady(&model, &Start::default(), &Control::new()), "oscillations");
    }
}

#[test]
fn ritz_refuses_starts_and_harmonics_that_mean_nothing() {
    let model = Model { omega: 0.85, ..b01() };
    let ritz = build_with("ritz", &[]).unwrap();
    for state in [[f64::NAN, 0.0], [0.0, f64::INFINITY]] {
        refused(ritz.steady(&model, &Start { state, ..Start::default() }, &Control::new()), "start");
    }
    let options = [("harmonics", "1,1,3,3")];
    refused(build_with("ritz", &options).map(|_| ()), "harmonics");
}

/// Issue 30: a map every cell of which the solvers refuse (K / I = 1e60 puts 1e30 oscillations
/// in a period at every w) is refused whole before any work; one with a runnable corner is not.
#[test]
fn a_map_no_cell_of_which_can_run_is_refused() {
    let model = Model { stiffness: 1e30, inertia: 1e-30, ..b01() };
    let spec = MapSpec::new(Axis::new("omega", 0.2, 2.0, 5).unwrap(), Axis::new("mean_force", 0.0, 0.05, 3).unwrap());
    refused(spec.validate(&model), "oscillations");
    assert!(spec.validate(&b01()).is_ok());
}

/// Issue 30: the time-domain search's settings, given as a struct, are checked against the
/// same ranges as `--opt` (and the knobs it does not reach against what they mean) before
/// any work: max_periods 0 ran nothing and answered, a NaN gap never recurred.
#[test]
fn search_settings_that_mean_nothing_are_refused() {
    use backlash::exact::ExactFlow;
    use backlash::methods::shooting::{find_steady, SearchSettings};
    let model = Model { omega: 0.85, ..b01() };
    let flow = ExactFlow::new(&model).unwrap();
    let base = SearchSettings::default();
    let cases = [
        (SearchSettings { max_periods: 0, ..base }, "max_periods"),
        (SearchSettings { tolerance: f64::NAN, ..base }, "tolerance"),
        (SearchSettings { max_multiple: 0, ..base }, "max_multiple"),
        (SearchSettings { transient_budget: 0, ..base }, "transient_budget"),
        (SearchSettings { newton_iterations: 0, ..base }, "newton_iterations"),
        (SearchSettings { periodicity_gap: f64::NAN, ..base }, "periodicity_gap"),
        (SearchSettings { newton_step_limit: -1.0, ..base }, "newton_step_limit"),
    ];
    for (settings, what) in cases {
        refused(settings.validate(), what);
        refused(find_steady(&flow, &model, "exact", &Start::default(), &settings, &Control::new()), what);
    }
    let nowhere = Start { state: [f64::NAN, 0.0], ..Start::default() };
    refused(find_steady(&flow, &model, "exact", &nowhere, &base, &Control::new()), "start");
    assert!(base.validate().is_ok());
}
