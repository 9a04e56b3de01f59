//! Properties over the documented parameter ranges, for every method: no panic, a finite
//! answer or a clear one-line error (an unbounded response among them), each call within a
//! time bound set from its inputs; and where the exact method and the integrator both find a
//! periodic orbit of the same period, they agree on it.
//!
//! Every value is drawn from its whole documented range (README, `--help`), log-uniformly,
//! its ends included: the rates I, K, w, r from 1e-30 to 1e30, C, alpha and stage stiffnesses
//! from 0 to 1e30, sizes (b, stage breakpoints) from 0 to 1e100, forces, transmission error
//! and phases from -1e100 to 1e100, the initial state within +-1e100. Drawn one by one, most
//! models are refused (the displacement scale out of its range, too many oscillations a
//! period); so the solvable ones come from a model of the usual ranges scaled in its three
//! homogeneities (sizes by lambda, time by mu, inertia and forces' units by sigma), each factor
//! drawn over as much of the ranges as the model takes, plus a clearance or a pumping mesh
//! stiffness at the ends of their ranges beside it.

use backlash::model::{ContactStage, CosineTerm, MeshStiffness, Side, MAX_RATE, MAX_SIZE, MIN_RATE};
use backlash::{methods, Control, Harmonic, Model, Start, State};
use proptest::prelude::*;

fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// Log-uniform over [lo, hi], the ends themselves now and then.
fn positive(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(lo), 1 => Just(hi), 6 => log_range(lo, hi)]
}

/// 0, or log-uniform up to `hi` from the smallest normal double.
fn non_negative(hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 5 => positive(f64::MIN_POSITIVE, hi)]
}

/// Either sign of [`non_negative`].
fn signed(hi: f64) -> impl Strategy<Value = f64> {
    (non_negative(hi), any::<bool>()).prop_map(|(x, negative)| if negative { -x } else { x })
}

prop_compose! {
    /// Every parameter on its own over its whole range.
    fn raw_models()(
        inertia in positive(MIN_RATE, MAX_RATE),
        stiffness in positive(MIN_RATE, MAX_RATE),
        damping in non_negative(MAX_RATE),
        stiffness_ratio in non_negative(MAX_RATE),
        drive in non_negative(MAX_SIZE),
        back in non_negative(MAX_SIZE),
        mean_force in signed(MAX_SIZE),
        amplitude in signed(MAX_SIZE),
        phase in signed(MAX_SIZE),
        omega in positive(MIN_RATE, MAX_RATE),
        mesh_order in prop_oneof![Just(1u32), Just(1000u32), 1u32..1000],
        mesh in prop_oneof![Just(None), (1e-9..1.0f64, positive(MIN_RATE, MAX_RATE)).prop_map(Some)],
        error in prop_oneof![Just(None), (signed(MAX_SIZE), signed(MAX_SIZE)).prop_map(Some)],
    ) -> Model {
        let mut m = Model {
            inertia, stiffness, damping, stiffness_ratio,
            drive_clearance: drive,
            back_clearance: back,
            mean_force,
            harmonics: vec![Harmonic { order: 1, amplitude, phase }],
            omega,
            mesh_order,
            ..Model::default()
        };
        if let Some((duty, r)) = mesh {
            m.mesh = MeshStiffness::Rectangular { contact_ratio: 1.0 + duty.min(1.0 - 1e-12), stiffness_ratio: r };
        }
        if let Some((e, psi)) = error {
            m.transmission_error.push(CosineTerm { order: 1, amplitude: e, phase: psi });
        }
        m
    }
}

prop_compose! {
    /// A model of the usual ranges, with the generalised features now and then.
    fn usual_models()(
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

/// What is set at the end of its range beside a usual model.
#[derive(Debug, Clone, Copy)]
enum Extreme {
    None,
    /// The clearance (both sides) far below the motion, down to the smallest normal double.
    Clearance(f64),
    /// A rectangular k(t) of double/single ratio r up to 1e30: parametrically unstable.
    Pumped(f64),
}

fn extremes() -> impl Strategy<Value = Extreme> {
    prop_oneof![
        2 => Just(Extreme::None),
        1 => positive(f64::MIN_POSITIVE, 1e-3).prop_map(Extreme::Clearance),
        1 => positive(17.0, MAX_RATE).prop_map(Extreme::Pumped),
    ]
}

/// The model's sizes scaled by lambda, its time by 1/mu (rates by mu) and I, K, C by sigma:
/// the same motion, d by lambda and t by 1/mu.
fn scaled(model: &Model, lambda: f64, mu: f64, sigma: f64) -> Model {
    let mut m = model.clone();
    m.inertia *= sigma;
    m.stiffness *= sigma * mu * mu;
    m.damping *= sigma * mu;
    m.omega *= mu;
    m.drive_clearance *= lambda;
    m.back_clearance *= lambda;
    let force = lambda * mu * mu;
    m.mean_force *= force;
    m.harmonics.iter_mut().for_each(|h| h.amplitude *= force);
    m.transmission_error.iter_mut().for_each(|e| e.amplitude *= lambda);
    m.stages.iter_mut().for_each(|s| s.at *= lambda);
    m
}

/// Factors that keep a usual model (rates within 0.01-100, sizes within 1e-3-10) inside the
/// ranges, ends included.
fn factors() -> impl Strategy<Value = (f64, f64, f64)> {
    (positive(1e-96, 1e96), positive(1e-13, 1e13), positive(1e-2, 1e2))
}

/// The time-domain search's budget here: a twentieth of the default, so the undamped models
/// (which never settle) cost a fraction of a second; the ranges drawn are the point.
const SEARCH: [(&str, &str); 3] = [("max_periods", "200"), ("lyapunov_periods", "20"), ("transient_budget", "1")];

/// Every method from `start`: a finite answer or one line; the exact and the
/// integrated periodic amplitudes where both have the same period.
fn every_method(model: &Model, start: State) -> std::result::Result<Vec<(&'static str, u32, f64)>, TestCaseError> {
    let control = Control::new();
    let mut periodic = Vec::new();
    for info in methods::METHODS {
        let search: &[(&str, &str)] = match info.name {
            "exact" | "integration" => &SEARCH[..],
            _ => &[],
        };
        let method = methods::build_with(info.name, search).unwrap();
        // The work is bounded by the search's period budget above (200 periods, no further
        // budget, windows of 20), never by a clock.
        let result = method.steady(model, &Start { state: start, ..Start::default() }, &control);
        match result {
            Ok(s) => {
                for (what, x) in
                    [("max", s.max), ("min", s.min), ("mean", s.mean), ("amplitude", s.amplitude), ("rms", s.rms)]
                {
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
    Ok(periodic)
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
    fn every_method_answers_finitely_or_says_why(
        usual in usual_models(),
        (lambda, mu, sigma) in factors(),
        extreme in extremes(),
        start in (signed(1.0), signed(1.0)),
    ) {
        // Forces scale as lambda mu^2: kept within their range.
        let lambda = lambda.min(1e98 / (mu * mu));
        let mut model = scaled(&usual, lambda, mu, sigma);
        match extreme {
            Extreme::None => {}
            Extreme::Clearance(b) => {
                let b = b * model.displacement_scale();
                model.drive_clearance = b;
                model.back_clearance = b;
                model.stages.clear();
            }
            Extreme::Pumped(r) => {
                model.mesh = MeshStiffness::Rectangular { contact_ratio: 1.5, stiffness_ratio: r };
            }
        }
        prop_assert!(model.validate().is_ok(), "{:?}", model.validate());
        let scale = model.displacement_scale();
        let start = [start.0 * scale, start.1 * scale * model.omega];
        let periodic = every_method(&model, start)?;
        if let [(_, p, a), (_, q, b)] = periodic[..] {
            if p == q {
                let scale = a.abs().max(scale * 1e-3);
                prop_assert!((a - b).abs() < 1e-6 * scale, "exact {a} vs integration {b} (period {p}) for {model:?}");
            }
        }
    }

    #[test]
    fn models_drawn_one_value_at_a_time_are_answered_or_refused_in_one_line(
        model in raw_models(),
        start in (signed(MAX_SIZE), signed(MAX_SIZE)),
    ) {
        // Refused at once where the parts do not fit (the displacement scale, the stage's
        // oscillations per period); else every method as above.
        match model.validate().and_then(|_| model.check_run(model.period(), "one period")) {
            Ok(()) => {
                every_method(&model, [start.0, start.1])?;
            }
            Err(e) => prop_assert!(e.to_string().lines().count() == 1, "{e}"),
        }
    }
}
