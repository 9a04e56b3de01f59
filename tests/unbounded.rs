//! Responses that grow without bound end in one line in every method, and maps and sweeps
//! mark them `unbounded` and go on.

use backlash::map::{self, Axis, MapSpec};
use backlash::rattle::Regime;
use backlash::response::{Directions, SweepRequest};
use backlash::{analysis, methods, Control, Model, Start};

/// Excitation periods within which growth must be told: "at once" is a bound on the work (the
/// error says when the state passed the bound), never on a clock.
const AT_ONCE: f64 = 200.0;

/// The default preset with a rectangular mesh stiffness of double/single ratio r (r = 17 is
/// parametrically unstable in contact, r = 15 is not).
fn pumped(r: f64) -> Model {
    let mut model = Model::default();
    model.set("r", r).unwrap();
    model
}

/// The time the error says the state passed the growth bound by (`... by t = T)`).
fn grown_by(text: &str) -> f64 {
    let tail = text.rsplit("by t = ").next().unwrap();
    tail.trim_end_matches(')').parse().unwrap_or_else(|_| panic!("no time in {text}"))
}

fn unbounded_line(e: &backlash::Error) -> String {
    let text = e.to_string();
    assert!(text.starts_with("unbounded response (parametric instability"), "{text}");
    assert!(text.contains("multiplier 2.71") && !text.contains('\n'), "{text}");
    text
}

#[test]
fn every_time_domain_run_says_unbounded_at_once() {
    let model = pumped(17.0);
    let control = Control::new();
    for (method, options) in [
        ("exact", vec![]),
        ("exact", vec![("max_periods", "1")]),
        ("exact", vec![("lyapunov", "off")]),
        ("integration", vec![]),
        ("ritz", vec![]),
    ] {
        let m = methods::build_with(method, &options).unwrap();
        let e = m.steady(&model, &Start::default(), &control).unwrap_err();
        let text = unbounded_line(&e);
        assert!(grown_by(&text) < AT_ONCE * model.period(), "{method} {options:?}: {text}");
    }
    let exact = methods::build_with("exact", &[]).unwrap();
    let times: Vec<f64> = (0..400).map(|i| i as f64 * model.period()).collect();
    unbounded_line(&exact.time_response(&model, [0.0, 0.0], &times, &control).unwrap_err());
    unbounded_line(&analysis::poincare_section(&model, [0.0, 0.0], 10, 500, &control).unwrap_err());
    // The bounded neighbour is untouched.
    let calm = exact.steady(&pumped(15.0), &Start::default(), &control).unwrap();
    assert!(calm.period.is_some() && calm.amplitude < 2.0, "{calm:?}");
}

#[test]
fn maps_and_sweeps_mark_unbounded_cells_and_go_on() {
    let model = Model::default();
    let exact = methods::build_with("exact", &[]).unwrap();
    let spec = MapSpec::new(Axis::new("omega", 0.7, 0.9, 3).unwrap(), Axis::new("r", 15.0, 17.0, 3).unwrap());
    spec.validate(&model).unwrap();
    let row = map::row(&model, exact.as_ref(), &spec, 2, &Control::new()).unwrap();
    let regimes: Vec<Regime> = row.cells.iter().map(|c| c.steady.as_ref().unwrap().rattle.regime).collect();
    assert_eq!(regimes, [Regime::NoImpact, Regime::Unbounded, Regime::Unbounded]);
    let cell = row.cells[1].steady.as_ref().unwrap();
    assert!(cell.amplitude.is_nan() && cell.period.is_none() && cell.stable.is_none());
    // The growth rate of the pumping stage stands in for the Lyapunov exponent.
    let rate = cell.lyapunov_exponent.unwrap();
    assert!((rate - 2.713f64.ln() / pumped(17.0).period()).abs() < 1e-3 * rate, "{rate}");
    let request = SweepRequest { from: 0.7, to: 0.9, points: 3, directions: Directions::Both };
    let swept =
        backlash::sweep::sweep(exact.as_ref(), &pumped(17.0), &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
    let unbounded = swept.points.iter().filter(|p| p.is_unbounded()).count();
    assert_eq!((swept.points.len(), unbounded), (6, 4));
}
