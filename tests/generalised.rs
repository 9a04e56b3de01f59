//! The generalised gear model (asymmetric and multi-stage clearance, rectangular and Fourier
//! mesh stiffness, transmission error): the exact solver against the independent integrator
//! along whole trajectories, its monodromy against finite differences and Liouville, and the
//! reductions to the paper's eq. 10.

use crate::common;

use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::integrator::{Integrator, Tolerances};
use backlash::methods::build_with;
use backlash::model::{ContactStage, CosineTerm, MeshStiffness, Side};
use backlash::{Control, Model, Start};

fn stage(side: Side, at: f64, stiffness: f64) -> ContactStage {
    ContactStage { side, at, stiffness }
}

/// Table 1 with b = 0.1, a stronger force so the motion reaches the further stages.
fn base() -> Model {
    Model { harmonics: vec![backlash::Harmonic { order: 1, amplitude: 0.08, phase: 0.3 }], ..common::table1(0.1, 0.9) }
}

fn cases() -> Vec<(&'static str, Model, [f64; 2])> {
    let asymmetric = Model { drive_clearance: 0.05, back_clearance: 0.2, ..base() };
    let three_stages = Model {
        stages: vec![
            stage(Side::Drive, 0.15, 2.0),
            stage(Side::Drive, 0.25, 4.0),
            stage(Side::Drive, 0.4, 8.0),
            stage(Side::Back, 0.12, 1.5),
            stage(Side::Back, 0.2, 3.0),
            stage(Side::Back, 0.3, 6.0),
        ],
        ..base()
    };
    let rectangular = Model {
        mesh: MeshStiffness::Rectangular { contact_ratio: 1.6, stiffness_ratio: 1.5 },
        mesh_order: 3,
        ..base()
    };
    let error = Model {
        transmission_error: vec![
            CosineTerm { order: 1, amplitude: 0.04, phase: 0.2 },
            CosineTerm { order: 2, amplitude: 0.01, phase: -1.0 },
        ],
        mesh_order: 2,
        ..base()
    };
    let everything = Model {
        drive_clearance: 0.08,
        back_clearance: 0.15,
        stages: vec![stage(Side::Drive, 0.2, 3.0), stage(Side::Back, 0.3, 2.0)],
        mesh: MeshStiffness::Rectangular { contact_ratio: 1.4, stiffness_ratio: 1.8 },
        mesh_order: 2,
        transmission_error: vec![CosineTerm { order: 1, amplitude: 0.03, phase: 0.5 }],
        ..base()
    };
    let free_play = Model { stiffness_ratio: 0.0, ..everything.clone() };
    vec![
        ("asymmetric clearance", asymmetric, [0.0, 0.0]),
        ("three stages a side", three_stages, [0.3, 0.0]),
        ("rectangular k(t)", rectangular, [0.0, 0.1]),
        ("harmonic e(t)", error, [0.0, 0.0]),
        ("all of them", everything, [0.1, -0.1]),
        ("all of them in free play", free_play, [0.0, 0.0]),
    ]
}

#[test]
fn exact_and_integration_agree_along_whole_trajectories() {
    for (name, model, z0) in cases() {
        let exact = ExactFlow::new(&model).unwrap();
        let tight = Tolerances { relative: 1e-12, absolute: 1e-14, ..Tolerances::default() };
        let integrator = Integrator::new(&model, tight);
        let t_end = 20.0 * model.period();
        let times: Vec<f64> = (0..=2000).map(|k| k as f64 * t_end / 2000.0).collect();
        let a = exact.run(0.0, z0, t_end, &times, false).unwrap();
        let b = integrator.run(0.0, z0, t_end, &times, false).unwrap();
        let scale = a.samples.iter().map(|z| z[0].abs().max(z[1].abs())).fold(0.0, f64::max);
        let worst = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
            .fold(0.0, f64::max);
        assert!(a.crossings > 10, "{name}: only {} crossings", a.crossings);
        assert!(worst < 1e-8 * scale, "{name}: worst difference {worst:e} (scale {scale})");
        assert_eq!(a.crossings, b.crossings, "{name}: crossings differ");
    }
}

#[test]
fn the_monodromy_matches_finite_differences_and_liouville_across_time_events() {
    for (name, model, z0) in cases() {
        let flow = ExactFlow::new(&model).unwrap();
        let t = model.period();
        let z = flow.run(0.0, z0, 10.0 * t, &[], false).unwrap().end;
        let (_, m) = flow.transition(0.0, z, t).unwrap();
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let liouville = (-model.damping / model.inertia * t).exp();
        assert!((det - liouville).abs() < 1e-12 * liouville.max(1.0), "{name}: det {det} vs {liouville}");
        let h = 1e-6;
        for j in 0..2 {
            let (mut plus, mut minus) = (z, z);
            plus[j] += h;
            minus[j] -= h;
            let p = flow.run(0.0, plus, t, &[], false).unwrap().end;
            let q = flow.run(0.0, minus, t, &[], false).unwrap().end;
            for r in 0..2 {
                let fd = (p[r] - q[r]) / (2.0 * h);
                assert!(
                    (fd - m[r][j]).abs() < 1e-5 * (1.0 + m[r][j].abs()),
                    "{name}: M[{r}][{j}] {} vs fd {fd}",
                    m[r][j]
                );
            }
        }
    }
}

/// The same motion through the general code paths: a rectangular k(t) of ratio 1 (time
/// events that change nothing), zero transmission-error terms, stages beyond reach, and
/// equal clearances given apart, against the plain eq. 10 model.
#[test]
fn the_general_paths_reduce_to_eq_10() {
    let classic = common::table1(0.1, 0.85);
    let general = Model {
        drive_clearance: 0.1,
        back_clearance: 0.1,
        mesh: MeshStiffness::Rectangular { contact_ratio: 1.3, stiffness_ratio: 1.0 },
        mesh_order: 5,
        transmission_error: vec![CosineTerm { order: 1, amplitude: 0.0, phase: 0.4 }],
        stages: vec![stage(Side::Drive, 50.0, 3.0), stage(Side::Back, 60.0, 2.0)],
        ..classic.clone()
    };
    let t_end = 30.0 * classic.period();
    let times: Vec<f64> = (0..=600).map(|k| k as f64 * t_end / 600.0).collect();
    let a = ExactFlow::new(&classic).unwrap().run(0.0, [0.0, 0.0], t_end, &times, true).unwrap();
    let b = ExactFlow::new(&general).unwrap().run(0.0, [0.0, 0.0], t_end, &times, true).unwrap();
    // Round-off only: the general path restarts its segments at every mesh switch.
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!((x[0] - y[0]).abs() < 1e-12 && (x[1] - y[1]).abs() < 1e-12, "{x:?} vs {y:?}");
    }
    let (ma, mb) = (a.jacobian.unwrap(), b.jacobian.unwrap());
    for r in 0..2 {
        for c in 0..2 {
            assert!((ma[r][c] - mb[r][c]).abs() < 1e-11 * (1.0 + ma[r][c].abs()));
        }
    }
    // And every method's steady state.
    for name in ["exact", "integration", "ritz", "hbm"] {
        let method = build_with(name, &[]).unwrap();
        let s = method.steady(&classic, &Start::default(), &Control::new()).unwrap();
        let g = method.steady(&general, &Start::default(), &Control::new()).unwrap();
        let tol = if name == "integration" { 1e-9 } else { 1e-12 };
        assert!((s.amplitude - g.amplitude).abs() < tol * s.amplitude, "{name}: {} vs {}", s.amplitude, g.amplitude);
    }
}

#[test]
fn a_fourier_mesh_stiffness_is_refused_by_the_exact_solver_in_one_line() {
    let model =
        Model { mesh: MeshStiffness::Fourier(vec![CosineTerm { order: 1, amplitude: 0.2, phase: 0.0 }]), ..base() };
    let e = ExactFlow::new(&model).unwrap_err().to_string();
    assert!(e.starts_with("exact: a Fourier-series mesh stiffness"), "{e}");
    assert_eq!(e.lines().count(), 1);
    let e = build_with("perturbation", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap_err();
    assert_eq!(e.to_string().split(" (").next().unwrap(), "perturbation: needs a symmetric fs and constant stiffness");
    // The integrator takes it, and harmonic balance takes its stability from it.
    let s = build_with("hbm", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
    assert!(s.stable.is_some());
}

/// Damping on u = d - e(t) (Kahraman and Singh's form): with alpha = 1 the model is linear,
/// d'' + C d' + K d = Fm + C e' + K e, whose orbit has the closed form
/// A = e1 sqrt(K^2 + (C w)^2) / sqrt((K - I w^2)^2 + (C w)^2) about Fm / K. Exact and harmonic
/// balance match it; damping on d (the default) gives e1 K / sqrt(...) instead.
#[test]
fn damping_on_u_adds_the_transmission_errors_rate_through_the_damper() {
    use backlash::model::DampingOn;
    let (e1, w) = (0.25, 0.8);
    let linear = Model {
        stiffness_ratio: 1.0,
        damping: 0.1,
        mean_force: 0.1,
        harmonics: vec![],
        omega: w,
        transmission_error: vec![CosineTerm { order: 1, amplitude: e1, phase: 0.0 }],
        damping_on: DampingOn::Transmission,
        ..Model::default()
    };
    let denominator = ((1.0 - w * w).powi(2) + (0.1 * w).powi(2)).sqrt();
    let on_u = e1 * (1.0 + (0.1 * w).powi(2)).sqrt() / denominator;
    let on_d = e1 / denominator;
    for (damping_on, expected) in [(DampingOn::Transmission, on_u), (DampingOn::Displacement, on_d)] {
        let model = Model { damping_on, ..linear.clone() };
        for method in ["exact", "hbm"] {
            let s = build_with(method, &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
            assert!(
                (s.amplitude - expected).abs() < 1e-8 * expected,
                "{method} {damping_on:?}: {} vs {expected}",
                s.amplitude
            );
            assert!((s.mean - 0.1).abs() < 1e-9, "{method}: mean {}", s.mean);
        }
    }
}

/// The kahraman_singh preset damps u: its no-impact edge (the drive-side grazing of the
/// period-1 branch) is at w = 0.53506, where damping d puts it at 0.53173.
#[test]
fn the_kahraman_singh_preset_damps_the_dynamic_transmission_error() {
    use backlash::continuation::{branch, ContinuationSettings, EventKind, ParameterRange};
    let preset = backlash::preset::load("kahraman_singh", None).unwrap();
    assert_eq!(preset.model.damping_on, backlash::model::DampingOn::Transmission);
    let edge = |model: &Model| {
        let p = ParameterRange { key: "omega".into(), from: 0.4, to: 0.7 };
        let found = branch(model, &p, [0.0, 0.0], &ContinuationSettings::default(), &Control::new(), &|_| {}).unwrap();
        found.events.iter().find(|e| e.kind == EventKind::GrazingDrive).unwrap().parameter
    };
    assert!((edge(&preset.model) - 0.53506).abs() < 1e-5, "{}", edge(&preset.model));
    let on_d = Model { damping_on: backlash::model::DampingOn::Displacement, ..preset.model.clone() };
    assert!((edge(&on_d) - 0.53173).abs() < 1e-5, "{}", edge(&on_d));
}

/// Issue 30: a phase is reduced once when read. One harmonic's phase only shifts the steady
/// motion in time, so its amplitude is the same at phase 0 and at phase 1e100 (which, added to
/// j w t unreduced, swamped it: A = 0 and verdict `orbit`).
#[test]
fn a_huge_phase_is_reduced_when_read() {
    let text = |phase: &str| {
        format!(
            "name = \"phase\"\ndescription = \"one harmonic\"\n[model]\ninertia = 1.0\nstiffness = 1.0\ndamping = 0.05\nstiffness_ratio = 0.25\nhalf_backlash = 0.1\nmean_force = 0.005\nomega = 1.5\n[[model.harmonics]]\norder = 1\namplitude = 0.03\nphase = {phase}\n"
        )
    };
    let amplitude = |phase: &str| {
        let model = backlash::preset::parse(&text(phase), "test").unwrap().model;
        assert!(model.harmonics[0].phase.abs() <= std::f64::consts::PI);
        let exact = backlash::methods::build_with("exact", &[]).unwrap();
        exact.steady(&model, &backlash::Start::default(), &backlash::Control::new()).unwrap().amplitude
    };
    let (zero, huge) = (amplitude("0.0"), amplitude("1e100"));
    assert!(zero > 0.01 && (huge - zero).abs() < 1e-9 * zero, "{zero} vs {huge}");
    let parsed: backlash::model::Harmonic = "1:0.1:1e100".parse().unwrap();
    assert!(parsed.phase.abs() <= std::f64::consts::PI && parsed.phase != 0.0);
}
