//! The exact solver and the integrator against closed forms, each other and physical
//! identities.

use crate::common;

use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::integrator::{Integrator, Tolerances};
use backlash::methods::build_with;
use backlash::{Control, Harmonic, Model, Start};

/// The linear oscillator d'' + c d' + k d = Fm + Fp sin(w t + p) from (d0, v0), written out
/// independently of the library (under-damped).
fn linear_closed_form(m: &Model, d0: f64, v0: f64, t: f64) -> (f64, f64) {
    let c = m.damping / m.inertia;
    let k = m.stiffness / m.inertia;
    let h = m.harmonics[0];
    let w = m.omega;
    let denom = (k - w * w).powi(2) + (c * w).powi(2);
    let (a, bcos) = (h.amplitude * (k - w * w) / denom, -h.amplitude * c * w / denom);
    // particular: Fm/k + a sin(th) + bcos cos(th), th = w t + p
    let part = |t: f64| {
        let th = w * t + h.phase;
        (m.mean_force / k + a * th.sin() + bcos * th.cos(), w * (a * th.cos() - bcos * th.sin()))
    };
    let (p0, q0) = part(0.0);
    let wd = (k - c * c / 4.0).sqrt();
    let (x0, y0) = (d0 - p0, v0 - q0);
    let big_a = x0;
    let big_b = (y0 + c / 2.0 * x0) / wd;
    let e = (-c * t / 2.0).exp();
    let (s, co) = (wd * t).sin_cos();
    let dh = e * (big_a * co + big_b * s);
    let vh = e * (-c / 2.0 * (big_a * co + big_b * s) + (-big_a * wd * s + big_b * wd * co));
    let (p, q) = part(t);
    (p + dh, q + vh)
}

fn linear_model() -> Model {
    Model {
        inertia: 2.0,
        stiffness: 3.0,
        damping: 0.2,
        stiffness_ratio: 1.0,
        mean_force: 0.01,
        harmonics: vec![Harmonic { order: 1, amplitude: 0.2, phase: 0.4 }],
        omega: 1.1,
        ..Model::default()
    }
    .with_half_backlash(0.05) // many crossings, none of which may change anything
}

#[test]
fn alpha_one_transient_is_the_linear_closed_form() {
    let model = linear_model();
    let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.37).collect();
    let control = Control::new();
    for (name, tol) in [("exact", 1e-12), ("integration", 1e-8)] {
        let method = build_with(name, &[]).unwrap();
        let got = method.time_response(&model, [0.3, -0.1], &times, &control).unwrap();
        for (t, z) in times.iter().zip(&got) {
            let (d, v) = linear_closed_form(&model, 0.3, -0.1, *t);
            assert!((z[0] - d).abs() < tol && (z[1] - v).abs() < tol, "{name} t={t}: {z:?} vs {d} {v}");
        }
    }
}

#[test]
fn alpha_one_steady_state_is_the_linear_amplitude() {
    let model = linear_model();
    let c = model.damping / model.inertia;
    let k = model.stiffness / model.inertia;
    let w = model.omega;
    let amplitude = 0.2 / ((k - w * w).powi(2) + (c * w).powi(2)).sqrt();
    for name in ["exact", "integration"] {
        let method = build_with(name, &[]).unwrap();
        let s = method.steady(&model, &Start::default(), &Control::new()).unwrap();
        assert_eq!(s.period, Some(1));
        assert!((s.amplitude - amplitude).abs() < 1e-9, "{name}: {} vs {amplitude}", s.amplitude);
        assert!((s.harmonics[0].amplitude - amplitude).abs() < 1e-9);
        assert!((s.mean - model.mean_force / k).abs() < 1e-9);
        assert!((s.rms - amplitude / 2f64.sqrt()).abs() < 1e-9);
        assert!(s.harmonics[1].amplitude < 1e-9);
        // Linear multipliers: exp(lambda T) with lambda the damped eigenvalues.
        let radius = (-c / 2.0 * model.period()).exp();
        let fm = s.floquet_multipliers.unwrap();
        for z in fm {
            assert!((z[0].hypot(z[1]) - radius).abs() < 1e-9);
        }
    }
}

/// Cases that exercise every kind of stage: free flight, over-damped, undamped, b = 0,
/// several harmonics with phases, a critically damped outer stage.
fn varied_cases() -> Vec<(Model, [f64; 2])> {
    let base = common::table1(0.1, 0.9);
    vec![
        (base.clone(), [0.0, 0.0]),
        (
            Model {
                stiffness_ratio: 0.0,
                drive_clearance: 0.5,
                back_clearance: 0.5,
                mean_force: 0.2,
                harmonics: vec![Harmonic { order: 1, amplitude: 0.4, phase: 0.0 }],
                damping: 0.2,
                omega: 1.3,
                ..base.clone()
            },
            [0.0, 0.0],
        ),
        (
            Model { damping: 3.0, harmonics: vec![Harmonic { order: 1, amplitude: 1.0, phase: 0.0 }], ..base.clone() },
            [0.5, 0.0],
        ),
        (
            Model {
                damping: 2.0,
                stiffness_ratio: 0.1,
                harmonics: vec![Harmonic { order: 1, amplitude: 0.5, phase: 1.0 }],
                ..base.clone()
            },
            [0.0, 1.0],
        ),
        (Model { damping: 0.0, ..base.clone() }, [0.05, 0.0]),
        (base.clone().with_half_backlash(0.0), [0.1, 0.1]),
        (
            Model {
                harmonics: vec![
                    Harmonic { order: 2, amplitude: 0.03, phase: 0.3 },
                    Harmonic { order: 4, amplitude: 0.01, phase: -0.7 },
                    Harmonic { order: 6, amplitude: 0.005, phase: 2.0 },
                ],
                omega: 0.45,
                ..base.clone()
            },
            [0.0, 0.0],
        ),
    ]
}

#[test]
fn exact_and_integration_agree_along_whole_trajectories() {
    for (i, (model, z0)) in varied_cases().into_iter().enumerate() {
        let exact = ExactFlow::new(&model).unwrap();
        let tight = Tolerances { relative: 1e-12, absolute: 1e-14, ..Tolerances::default() };
        let integrator = Integrator::new(&model, tight);
        let t_end = 20.0 * model.period();
        let times: Vec<f64> = (0..=2000).map(|k| k as f64 * t_end / 2000.0).collect();
        let a = exact.run(0.0, z0, t_end, &times, false).unwrap();
        let b = integrator.run(0.0, z0, t_end, &times, false).unwrap();
        let scale = 1.0 + a.samples.iter().map(|z| z[0].abs().max(z[1].abs())).fold(0.0, f64::max);
        let worst = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
            .fold(0.0, f64::max);
        assert!(worst < 1e-8 * scale, "case {i}: worst difference {worst:e}");
        assert_eq!(a.crossings, b.crossings, "case {i}: crossings differ");
    }
}

#[test]
fn monodromy_matches_finite_differences_and_liouville() {
    for (i, (model, z0)) in varied_cases().into_iter().enumerate() {
        let flow = ExactFlow::new(&model).unwrap();
        let t = model.period();
        // Start from a point after the transient where the motion crosses stages.
        let z = flow.run(0.0, z0, 10.0 * t, &[], false).unwrap().end;
        let run = flow.run(0.0, z, t, &[], true).unwrap();
        let m = run.jacobian.unwrap();
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let liouville = (-model.damping / model.inertia * t).exp();
        assert!((det - liouville).abs() < 1e-12 * liouville.max(1.0), "case {i}: det {det} vs {liouville}");
        let h = 1e-6;
        for j in 0..2 {
            let mut plus = z;
            let mut minus = z;
            plus[j] += h;
            minus[j] -= h;
            let p = flow.run(0.0, plus, t, &[], false).unwrap().end;
            let q = flow.run(0.0, minus, t, &[], false).unwrap().end;
            for r in 0..2 {
                let fd = (p[r] - q[r]) / (2.0 * h);
                assert!(
                    (fd - m[r][j]).abs() < 1e-5 * (1.0 + m[r][j].abs()),
                    "case {i}: M[{r}][{j}] {} vs fd {fd}",
                    m[r][j]
                );
            }
        }
    }
}

#[test]
fn liouville_holds_on_periodic_orbits() {
    let method = build_with("exact", &[]).unwrap();
    for omega in [0.4, 0.8, 1.2] {
        let model = common::table1(0.1, omega);
        let s = method.steady(&model, &Start::default(), &Control::new()).unwrap();
        let p = s.period.expect("periodic") as f64;
        let fm = s.floquet_multipliers.unwrap();
        let product = if fm[0][1] == 0.0 { fm[0][0] * fm[1][0] } else { fm[0][0].powi(2) + fm[0][1].powi(2) };
        let expected = (-0.05 * model.period() * p).exp();
        assert!((product - expected).abs() < 1e-10, "w={omega}: {product} vs {expected}");
    }
}

#[test]
fn mirror_symmetry_maps_solutions_onto_solutions() {
    // Fm = 0, odd harmonics: d -> -d with t -> t + T/2.
    let model = Model {
        mean_force: 0.0,
        harmonics: vec![
            Harmonic { order: 1, amplitude: 0.05, phase: 0.2 },
            Harmonic { order: 3, amplitude: 0.02, phase: 0.5 },
        ],
        ..common::table1(0.1, 0.7)
    };
    let flow = ExactFlow::new(&model).unwrap();
    let half = model.period() / 2.0;
    let z0 = [0.13, -0.02];
    let times: Vec<f64> = (0..400).map(|k| k as f64 * 0.1).collect();
    let a = flow.run(0.0, z0, 40.0, &times, false).unwrap();
    let shifted: Vec<f64> = times.iter().map(|t| t + half).collect();
    let b = flow.run(half, [-z0[0], -z0[1]], 40.0 + half, &shifted, false).unwrap();
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!((x[0] + y[0]).abs() < 1e-12 && (x[1] + y[1]).abs() < 1e-12, "{x:?} vs {y:?}");
    }
}

#[test]
fn a_grazing_touch_is_never_missed() {
    // Undamped free motion inside the clearance, d = A sin(w_in t): b just below A is touched
    // for about 3e-6 s per swing, far shorter than any search step.
    let amplitude = 0.8;
    let base = Model { damping: 0.0, mean_force: 0.0, harmonics: vec![], stiffness_ratio: 0.25, ..Model::default() };
    let w_in = 0.5;
    let quarter = std::f64::consts::FRAC_PI_2 / w_in;
    for (gap, expected) in [(1e-12, 2), (-1e-12, 0)] {
        let model = base.clone().with_half_backlash(amplitude * (1.0 - gap));
        let flow = ExactFlow::new(&model).unwrap();
        let run = flow.run(0.0, [0.0, amplitude * w_in], 2.0 * quarter, &[], false).unwrap();
        assert_eq!(run.crossings, expected, "gap {gap}");
    }
    // The integrator resolves a touch down to its own error (rtol 1e-10), not below.
    for (gap, expected) in [(1e-8, 2), (-1e-8, 0)] {
        let model = base.clone().with_half_backlash(amplitude * (1.0 - gap));
        let integ = Integrator::new(&model, Tolerances::default())
            .run(0.0, [0.0, amplitude * w_in], 2.0 * quarter, &[], false)
            .unwrap();
        assert_eq!(integ.crossings, expected, "integrator, gap {gap}");
    }
}

#[test]
fn undamped_resonance_grows_linearly() {
    // alpha = 1, C = 0, w = sqrt(K/I): d = F/(2w) (sin(wt)/w - t cos(wt)) from rest.
    let model = Model {
        damping: 0.0,
        stiffness_ratio: 1.0,
        mean_force: 0.0,
        omega: 1.0,
        harmonics: vec![Harmonic { order: 1, amplitude: 0.1, phase: 0.0 }],
        ..Model::default()
    };
    let flow = ExactFlow::new(&model).unwrap();
    let times: Vec<f64> = (0..50).map(|k| k as f64 * 1.3).collect();
    let run = flow.run(0.0, [0.0, 0.0], 70.0, &times, false).unwrap();
    for (t, z) in times.iter().zip(&run.samples) {
        let d = 0.1 / 2.0 * (t.sin() - t * t.cos());
        assert!((z[0] - d).abs() < 1e-11, "t={t}: {} vs {d}", z[0]);
    }
}

/// The rattle measures of every method on linear orbits, against their closed forms.
#[test]
fn rattle_measures_of_linear_orbits_are_their_closed_forms() {
    use backlash::rattle::Regime;
    let base = Model {
        stiffness_ratio: 1.0,
        mean_force: 0.0,
        harmonics: vec![Harmonic { order: 1, amplitude: 0.08, phase: 0.0 }],
        ..common::table1(0.1, 0.8)
    };
    let k: f64 = 1.0;
    let response = |m: &Model| {
        let (c, w) = (m.damping, m.omega);
        m.harmonics[0].amplitude / ((k - w * w).powi(2) + (c * w).powi(2)).sqrt()
    };
    for name in ["exact", "integration", "ritz", "hbm"] {
        let method = build_with(name, &[]).unwrap();
        // Amplitude below b: no impact, always inside.
        let small = Model { drive_clearance: 1.0, back_clearance: 1.0, ..base.clone() };
        assert!(response(&small) < 1.0);
        let s = method.steady(&small, &Start::default(), &Control::new()).unwrap();
        assert_eq!(
            (s.rattle.impacts_drive, s.rattle.impacts_back, s.rattle.regime),
            (0.0, 0.0, Regime::NoImpact),
            "{name}"
        );
        assert!((s.rattle.clearance_fraction - 1.0).abs() < 1e-12, "{name}");
        // A large orbit through both walls: one impact each side, at w sqrt(A^2 - b^2).
        let s = method.steady(&base, &Start::default(), &Control::new()).unwrap();
        let a = response(&base);
        assert!(a > 0.2);
        assert_eq!(
            (s.rattle.impacts_drive, s.rattle.impacts_back, s.rattle.regime),
            (1.0, 1.0, Regime::DoubleSided),
            "{name}"
        );
        let speed = 0.8 * (a * a - 0.01).sqrt();
        assert!(
            (s.rattle.impact_velocity_max - speed).abs() < 1e-7,
            "{name}: {} vs {speed}",
            s.rattle.impact_velocity_max
        );
        let inside = 2.0 / std::f64::consts::PI * (0.1 / a).asin();
        assert!(
            (s.rattle.clearance_fraction - inside).abs() < 1e-7,
            "{name}: {} vs {inside}",
            s.rattle.clearance_fraction
        );
    }
}

/// Free flight inside the clearance (alpha = 0, no force, C = 0: d'' = 0) beside a fast
/// transmission error that carries u = d - e past b+ by 1e-4 at each of its minima: the
/// integrator's steps grow to most of a mesh period, so one step can hold a maximum and a
/// minimum of the gap with rates of one sign at its ends; each touch must still be found and
/// located (a probe 1e-7 h past a crossing once came back as the crossing: 2e-9 off in d).
#[test]
fn the_integrator_finds_and_locates_grazing_touches_inside_long_steps() {
    use backlash::model::CosineTerm;
    let model = Model {
        damping: 0.0,
        stiffness_ratio: 0.0,
        mean_force: 0.0,
        harmonics: vec![],
        mesh_order: 5,
        transmission_error: vec![CosineTerm { order: 1, amplitude: 0.1001, phase: 0.0 }],
        omega: 1.0,
        ..Model::default()
    };
    let start = [0.9, 0.0];
    let span = 20.0 * model.mesh_period();
    let exact = ExactFlow::new(&model).unwrap().run(0.0, start, span, &[], false).unwrap();
    // Independently: the first touch gives d' = -(0.2002 sin(th) - 0.2 th) / 5, cos(th) = 0.1/0.1001,
    // to about 1e-4 of itself (d moves a little during the touch).
    let first = ExactFlow::new(&model).unwrap().run(0.0, start, model.mesh_period(), &[], false).unwrap();
    let th = (0.1f64 / 0.1001).acos();
    let kick = -(0.2002 * th.sin() - 0.2 * th) / 5.0;
    assert!((first.end[1] - kick).abs() < 1e-4 * kick.abs(), "{} vs {kick}", first.end[1]);
    assert!(exact.crossings >= 20, "{}", exact.crossings);
    for rtol in [1e-10, 1e-4] {
        let tolerances = Tolerances { relative: rtol, absolute: rtol, ..Default::default() };
        let run = Integrator::new(&model, tolerances).run(0.0, start, span, &[], false).unwrap();
        assert_eq!(run.crossings, exact.crossings, "rtol {rtol}");
        assert!((run.end[0] - exact.end[0]).abs() < 1e-11, "rtol {rtol}: {:?} vs {:?}", run.end, exact.end);
    }
}
