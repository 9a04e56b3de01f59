//! States and models far from the problem's own scale: a clearance below the rounding of d
//! (b = 1e-35 beside forces of 0.03, |d| = 1e80 or forces of 1e40 beside b = 1, e = 1e100)
//! once made the exact stepping chatter on a knot without advancing; they finish, with the
//! answer of the model without that clearance. Beyond the documented ranges (sizes 1e100,
//! rates 1e-30 to 1e30) values are refused; inside them the time scale is free.

use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::model::CosineTerm;
use backlash::{methods, Control, Model, Start};

/// Crossings a run of 50 time units may make at most here: the old hangs chattered on a knot
/// without end; the work is bounded by what the motion does, never by a clock.
const CROSSINGS: usize = 1000;

/// The closed form of d'' + c d' + k d = 0 from (d0, 0): what the default model is from
/// |d| = 1e80, where the clearance and the forces are below the rounding of d.
fn damped(model: &Model, d0: f64, t: f64) -> f64 {
    let (c, k) = (model.damping_per_inertia(), model.stiffness_per_inertia());
    let wd = (k - c * c / 4.0).sqrt();
    d0 * (-c * t / 2.0).exp() * ((wd * t).cos() + c / (2.0 * wd) * (wd * t).sin())
}

#[test]
fn huge_states_and_tiny_clearances_step_on() {
    let model = Model::default();
    let flow = ExactFlow::new(&model).unwrap();
    for t in [0.3, 7.0, 50.0] {
        let run = flow.run(0.0, [1e80, 0.0], t, &[], false).unwrap();
        assert!(run.crossings <= CROSSINGS, "t {t}: {} crossings", run.crossings);
        let end = run.end;
        let want = damped(&model, 1e80, t);
        assert!((end[0] - want).abs() < 1e-9 * 1e80, "t {t}: {} vs {want}", end[0]);
    }
    let exact = methods::build_with("exact", &[]).unwrap();
    let control = Control::new();
    let settled = exact.steady(&model, &Start { state: [1e80, 0.0], ..Start::default() }, &control).unwrap();
    let rest = exact.steady(&model, &Start::default(), &control).unwrap();
    assert!((settled.amplitude - rest.amplitude).abs() < 1e-9 * rest.amplitude);
    // A clearance below the rounding of d is no clearance: b = 1e-35 is b = 0.
    let tiny = exact.steady(&model.clone().with_half_backlash(1e-35), &Start::default(), &control).unwrap();
    let none = exact.steady(&model.clone().with_half_backlash(0.0), &Start::default(), &control).unwrap();
    assert!((tiny.amplitude - none.amplitude).abs() < 1e-9 * none.amplitude, "{} {}", tiny.amplitude, none.amplitude);
    // Forces of 1e40 beside b = 1, and a transmission error of 1e100: the linear answer, scaled.
    let mut loud = model.clone();
    loud.set("Fp", 1e40).unwrap();
    loud.set("Fm", 0.0).unwrap();
    let mut quiet = model.clone().with_half_backlash(0.0);
    quiet.set("Fm", 0.0).unwrap();
    let loud = exact.steady(&loud, &Start::default(), &control).unwrap();
    let quiet = exact.steady(&quiet, &Start::default(), &control).unwrap();
    let ratio = 1e40 / 0.03;
    assert!((loud.amplitude - ratio * quiet.amplitude).abs() < 1e-9 * loud.amplitude);
    let error =
        |amplitude| Model { transmission_error: vec![CosineTerm { order: 1, amplitude, phase: 0.0 }], ..model.clone() };
    let s = exact.steady(&error(1e100), &Start::default(), &control).unwrap();
    assert!(s.rms.is_finite() && s.amplitude > 1e99 && s.amplitude.is_finite(), "{s:?}");
    // Beyond the documented range (1e100): refused, saying so.
    let e = exact.steady(&error(1e300), &Start::default(), &control).unwrap_err().to_string();
    assert!(e.contains("te_harmonics[0].amplitude") && e.contains("from -1e100 to 1e100"), "{e}");
    let e = exact.steady(&model, &Start { state: [1e101, 0.0], ..Start::default() }, &control).unwrap_err();
    assert!(e.to_string().contains("from -1e100 to 1e100"), "{e}");
}

/// A slow excitation (10000 oscillations of the stage a period at w = 1e-4, 20000 at 5e-5):
/// the integrator's period map is accurate to about a tenth of rtol per oscillation, so Newton
/// is held to that (it once retried a tolerance of 1e-11 it could not reach for minutes); the
/// monodromy exp(-(C/I) T) is below the smallest double at w = 5e-5, and the Floquet exponent
/// comes out as -C/(2I) (once -inf), from a product rescaled in pieces.
#[test]
fn slow_excitations_finish_with_finite_exponents() {
    let control = Control::new();
    let integration = methods::build_with("integration", &[]).unwrap();
    let exact = methods::build_with("exact", &[]).unwrap();
    let slow = Model { omega: 1e-4, ..Model::default() };
    let s = integration.steady(&slow, &Start::default(), &control).unwrap();
    let e = exact.steady(&slow, &Start::default(), &control).unwrap();
    assert_eq!(s.period, Some(1));
    assert!((s.amplitude - e.amplitude).abs() < 1e-6 * e.amplitude, "{} vs {}", s.amplitude, e.amplitude);
    assert!((s.lyapunov_exponent.unwrap() + 0.025).abs() < 1e-3, "{:?}", s.lyapunov_exponent);
    let slower = Model { omega: 5e-5, ..Model::default() };
    for name in ["exact", "ritz"] {
        let s = methods::build_with(name, &[]).unwrap().steady(&slower, &Start::default(), &control).unwrap();
        assert!((s.lyapunov_exponent.unwrap() + 0.025).abs() < 1e-9, "{name}: {:?}", s.lyapunov_exponent);
    }
}

/// The model scaled in time (rates by mu, forces per inertia by mu^2): the same motion in
/// d. Absolute floors on step sizes (1e-12 s, 1e-14 s, a 1e-9 rad/s search frequency) once
/// refused or failed it at mu = 1e-20 and 1e20.
#[test]
fn a_model_scaled_in_time_moves_the_same() {
    let control = Control::new();
    let base = Model::default().with_half_backlash(0.1);
    for name in ["exact", "integration"] {
        let method = methods::build_with(name, &[]).unwrap();
        let reference = method.steady(&base, &Start::default(), &control).unwrap();
        for mu in [1e-20, 1e20] {
            // K/I by mu^2 and C/I by mu, each parameter inside its range.
            let mut m = base.clone();
            m.stiffness *= mu;
            m.inertia /= mu;
            m.omega *= mu;
            m.mean_force *= mu * mu;
            m.harmonics.iter_mut().for_each(|h| h.amplitude *= mu * mu);
            let s = method.steady(&m, &Start::default(), &control).unwrap_or_else(|e| panic!("{name} mu {mu}: {e}"));
            assert_eq!(s.period, reference.period, "{name} mu {mu}");
            let error = (s.amplitude - reference.amplitude).abs() / reference.amplitude;
            assert!(error < 1e-8, "{name} mu {mu}: {} vs {}", s.amplitude, reference.amplitude);
        }
    }
}
