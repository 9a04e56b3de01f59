//! The model is homogeneous in (d, b, Fm, Fp, e, stage breakpoints): scaling them all by
//! lambda scales every answer by lambda. Every method's tolerances are relative to the
//! problem's own scale, so each reproduces the reference cases scaled by 1e-9 and 1e+6 to
//! 1e-8.

use crate::common;

use backlash::methods::build_with;
use backlash::{Control, Model, Start};

fn scaled(model: &Model, lambda: f64) -> Model {
    let mut m = model.clone();
    m.drive_clearance *= lambda;
    m.back_clearance *= lambda;
    m.mean_force *= lambda;
    m.harmonics.iter_mut().for_each(|h| h.amplitude *= lambda);
    m.transmission_error.iter_mut().for_each(|e| e.amplitude *= lambda);
    m.stages.iter_mut().for_each(|s| s.at *= lambda);
    m
}

#[test]
fn every_method_scales_with_the_problem() {
    let control = Control::new();
    let mut worst = (0.0f64, String::new());
    for case in common::reference_cases() {
        for name in ["exact", "integration", "perturbation", "ritz", "hbm"] {
            let method = build_with(name, &[]).unwrap();
            let start =
                |lambda: f64| Start { state: [case.initial[0] * lambda, case.initial[1] * lambda], ..Start::default() };
            let base = match method.steady(&case.model, &start(1.0), &control) {
                Ok(s) => s,
                // A method that cannot answer here (perturbation outside its validity) must
                // refuse at every scale too.
                Err(e) => {
                    for lambda in [1e-9, 1e6] {
                        assert!(
                            method.steady(&scaled(&case.model, lambda), &start(lambda), &control).is_err(),
                            "{name} {}: {e}",
                            case.name
                        );
                    }
                    continue;
                }
            };
            for lambda in [1e-9, 1e6] {
                let s = method.steady(&scaled(&case.model, lambda), &start(lambda), &control).unwrap();
                assert_eq!(s.period, base.period, "{name} {} at {lambda:e}", case.name);
                for (what, a, b) in [
                    ("amplitude", s.amplitude, base.amplitude),
                    ("mean", s.mean, base.mean),
                    ("h1", s.harmonics[0].amplitude, base.harmonics[0].amplitude),
                ] {
                    let error = (a / lambda - b).abs() / base.amplitude.abs().max(1e-300);
                    if error > worst.0 {
                        worst = (error, format!("{name} {} {what} at {lambda:e}", case.name));
                    }
                    assert!(
                        error < 1e-8,
                        "{name} {}: {what} {a:e} at scale {lambda:e} vs {b:e}: relative {error:e}",
                        case.name
                    );
                }
            }
        }
    }
    eprintln!("worst relative scaling error {:.2e} ({})", worst.0, worst.1);
}

/// Issue 30: an unforced damped motion is homogeneous in its start, so integration follows a
/// start of 1e-20 or 1e-301 as it follows one of 0.05: its absolute tolerance shrinks with the
/// start (held to the breakpoints' scale, it grew 1e-20 to 8e-14 and 1e-301 to 5e-294).
#[test]
fn integration_follows_an_unforced_motion_at_any_size() {
    let mut model = backlash::preset::load("table1_b01", None).unwrap().model;
    model.mean_force = 0.0;
    model.harmonics.clear();
    let times = [50.0 * model.period()];
    let at = |name: &str, start: f64| {
        build_with(name, &[]).unwrap().time_response(&model, [start, 0.0], &times, &Control::new()).unwrap()[0]
    };
    for start in [0.05, 1e-20, 1e-301] {
        let (exact, integrated) = (at("exact", start), at("integration", start));
        let size = exact[0].hypot(exact[1]);
        assert!(size > 0.0 && size < start, "{start}: {exact:?}");
        let off = (exact[0] - integrated[0]).hypot(exact[1] - integrated[1]);
        assert!(off < 1e-6 * size, "{start}: exact {exact:?}, integration {integrated:?}");
    }
}
