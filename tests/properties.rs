//! Properties over the documented parameter ranges, for every method: no panic, a finite
//! answer or a clear error, each call within a time bound set from its inputs; and where
//! the exact method and the integrator both find a periodic orbit of the same period, they
//! agree on it.

use backlash::model::{ContactStage, CosineTerm, MeshStiffness, Side};
use backlash::{methods, Control, Harmonic, Model, Start};
use proptest::prelude::*;
use std::time::{Duration, Instant};

fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

prop_compose! {
    /// A model from the documented ranges, with the generalised features now and then.
    fn models()(
        inertia in log_range(0.1, 10.0),
        stiffness in log_range(0.1, 10.0),
        damping in prop_oneof![Just(0.0), 0.0..0.5],
        stiffness_ratio in 0.0..2.0f64,
        drive in 0.0..1.0f64,
        asymmetry in prop_oneof![Just(1.0), 0.3..3.0f64],
        mean_force in -0.2..0.2f64,
        amplitude in 0.0..0.5f64,
        phase in -3.0..3.0f64,
        omega in 0.2..3.0f64,
        stage in prop_oneof![Just(None), (1.2..3.0f64, 0.5..5.0f64).prop_map(Some)],
        mesh in prop_oneof![Just(None), (1.1..1.9f64, 0.5..2.0f64).prop_map(Some)],
        error in prop_oneof![Just(None), (0.0..0.3f64, -3.0..3.0f64).prop_map(Some)],
    ) -> Model {
        let mut m = Model {
            inertia,
            stiffness,
            damping,
            stiffness_ratio,
            drive_clearance: drive,
            back_clearance: drive * asymmetry,
            mean_force,
            harmonics: vec![Harmonic { order: 1, amplitude, phase }],
            omega,
            ..Model::default()
        };
        if let Some((factor, k)) = stage {
            m.stages.push(ContactStage { side: Side::Drive, at: factor * drive.max(0.05), stiffness: k });
        }
        if let Some((eps, r)) = mesh {
            m.mesh = MeshStiffness::Rectangular { contact_ratio: eps, stiffness_ratio: r };
        }
        if let Some((e, psi)) = error {
            m.transmission_error.push(CosineTerm { order: 1, amplitude: e * drive.max(0.05), phase: psi });
        }
        m
    }
}

/// A generous bound from the work a steady state may take (the default search runs at most
/// 5000 excitation periods): it catches a hang, never a slow machine.
fn time_bound(model: &Model) -> Duration {
    let oscillations = model.oscillations(5000.0 * model.period());
    Duration::from_secs_f64(10.0 + oscillations * 2e-5)
}

proptest! {
    // A fixed seed: the same cases on every run (and in CI); set PROPTEST_CASES and change the
    // seed to explore further.
    #![proptest_config(ProptestConfig {
        cases: 12,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6ea5_2a77),
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_method_answers_finitely_or_says_why(model in models()) {
        prop_assert!(model.validate().is_ok());
        let control = Control::new();
        let mut periodic = Vec::new();
        for info in methods::METHODS {
            let method = methods::build_with(info.name, &[]).unwrap();
            let clock = Instant::now();
            let result = method.steady(&model, &Start::default(), &control);
            let took = clock.elapsed();
            prop_assert!(took < time_bound(&model), "{}: {took:?} for {model:?}", info.name);
            match result {
                Ok(s) => {
                    for (what, x) in [("max", s.max), ("min", s.min), ("mean", s.mean), ("amplitude", s.amplitude), ("rms", s.rms)] {
                        prop_assert!(x.is_finite(), "{} {what} = {x} for {model:?}", info.name);
                    }
                    prop_assert!(s.harmonics.iter().all(|l| l.amplitude.is_finite()));
                    if let (Some(p), "exact" | "integration") = (s.period, info.name) {
                        periodic.push((info.name, p, s.amplitude));
                    }
                }
                Err(e) => {
                    let text = e.to_string();
                    prop_assert!(!text.is_empty() && text.lines().count() == 1, "{}: {text:?}", info.name);
                }
            }
        }
        if let [(_, p, a), (_, q, b)] = periodic[..] {
            if p == q {
                let scale = a.abs().max(model.displacement_scale() * 1e-3);
                prop_assert!((a - b).abs() < 1e-6 * scale, "exact {a} vs integration {b} (period {p}) for {model:?}");
            }
        }
    }
}
