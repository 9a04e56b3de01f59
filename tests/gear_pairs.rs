//! The real gear pairs of the new presets (Kahraman & Singh's spur pair with transmission
//! error, with a rectangular mesh stiffness, and Duan & Singh's clutch damper): harmonic
//! balance against the exact periodic orbit, Ritz's residual falling as harmonics are added,
//! and the rattle regimes the exact method and the integrator agree on.

use backlash::methods::build_with;
use backlash::rattle::Regime;
use backlash::{preset, Control, Model, Start};

fn load(name: &str, omega: f64) -> Model {
    Model { omega, ..preset::load(name, None).unwrap().model }
}

#[test]
fn harmonic_balance_converges_to_the_exact_orbit_on_the_new_presets() {
    // Periodic orbits with impacts (single-sided; single-sided with a rectangular k(t);
    // the clutch damper on both of its stages; its asymmetric variant).
    for (name, omega) in
        [("kahraman_singh", 0.7), ("spur_mesh", 0.6), ("clutch_damper", 1.1), ("clutch_damper_asymmetric", 1.0)]
    {
        let model = load(name, omega);
        let exact = build_with("exact", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        assert_eq!(exact.period, Some(1), "{name}");
        assert!(exact.rattle.regime != Regime::NoImpact, "{name}: an orbit with impacts");
        let hint = Start { hint: Some(backlash::fourier::Series::from_steady(&exact)), ..Start::default() };
        let h = build_with("hbm", &[("harmonics", "50")]).unwrap().steady(&model, &hint, &Control::new()).unwrap();
        let scale = exact.amplitude;
        let mut worst = (h.mean - exact.mean).abs().max((h.amplitude - exact.amplitude).abs());
        for k in 0..3 {
            worst = worst.max((h.harmonics[k].amplitude - exact.harmonics[k].amplitude).abs());
        }
        assert!(worst < 1e-5 * scale.max(1.0), "{name}: hbm H = 50 off by {worst:e} (amplitude {scale})");
        assert_eq!(h.stable, exact.stable, "{name}: stability from the flow");
    }
}

#[test]
fn ritz_residual_falls_as_harmonics_are_added() {
    for (name, omega) in [("kahraman_singh", 0.7), ("spur_mesh", 0.6), ("clutch_damper", 1.1)] {
        let model = load(name, omega);
        let mut residuals = Vec::new();
        for set in ["1", "0-3", "0-7", "0-15"] {
            let s = build_with("ritz", &[("harmonics", set)])
                .unwrap()
                .steady(&model, &Start::default(), &Control::new())
                .unwrap();
            residuals.push(s.details["residual_j"].as_f64().unwrap());
        }
        for pair in residuals.windows(2) {
            assert!(pair[1] <= pair[0] * (1.0 + 1e-9), "{name}: J must not grow: {residuals:?}");
        }
        // Nested trial spaces: J never grows, and it falls over the whole set.
        assert!(residuals[3] < 0.9 * residuals[0], "{name}: J falls: {residuals:?}");
        eprintln!("{name} at w = {omega}: J for harmonics 1, 0-3, 0-7, 0-15: {residuals:?}");
    }
}

#[test]
fn an_orbit_that_stays_in_contact_is_no_impact() {
    // A mean load far above the alternating one keeps the teeth together.
    let model = Model { mean_force: 5.0, ..load("kahraman_singh", 0.9) };
    for name in ["exact", "integration", "hbm", "ritz"] {
        let s = build_with(name, &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        assert_eq!(s.rattle.regime, Regime::NoImpact, "{name}");
        assert_eq!(
            (s.rattle.impacts_drive, s.rattle.impacts_back, s.rattle.clearance_fraction),
            (0.0, 0.0, 0.0),
            "{name}"
        );
    }
}

#[test]
fn the_kahraman_singh_sweep_passes_through_all_three_regimes() {
    // An up sweep from rest at frequencies inside each regime; the exact method and the
    // integrator agree on each.
    let model = load("kahraman_singh", 0.4);
    // No budget beyond max_periods for motion with no period: its regime is what is compared.
    let bounded = &[("transient_budget", "1")];
    let exact = build_with("exact", bounded).unwrap();
    let integration = build_with("integration", bounded).unwrap();
    let mut seen = Vec::new();
    let (mut a, mut b) = (Start::default(), Start::default());
    for omega in [0.4, 0.5, 0.65, 0.8, 1.0, 1.3] {
        let here = Model { omega, ..model.clone() };
        let x = exact.steady(&here, &a, &Control::new()).unwrap();
        let y = integration.steady(&here, &b, &Control::new()).unwrap();
        assert_eq!(x.rattle.regime, y.rattle.regime, "w = {omega}");
        if x.period.is_some() {
            assert_eq!(x.period, y.period, "w = {omega}");
            assert!((x.amplitude - y.amplitude).abs() < 1e-6, "w = {omega}: {} vs {}", x.amplitude, y.amplitude);
        }
        seen.push((omega, x.rattle.regime));
        a = Start { state: x.final_state, continued: true, ..Start::default() };
        b = Start { state: y.final_state, continued: true, ..Start::default() };
    }
    for regime in [Regime::NoImpact, Regime::SingleSided, Regime::DoubleSided] {
        assert!(seen.iter().any(|(_, r)| *r == regime), "{regime:?} missing: {seen:?}");
    }
    let first = |r: Regime| seen.iter().position(|(_, x)| *x == r).unwrap();
    assert!(
        first(Regime::NoImpact) < first(Regime::SingleSided) && first(Regime::SingleSided) < first(Regime::DoubleSided),
        "{seen:?}"
    );
}

#[test]
fn methods_that_cannot_take_the_model_say_so_in_one_line() {
    let model = load("spur_mesh", 0.7);
    let e = build_with("perturbation", &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap_err();
    assert!(e.to_string().starts_with("perturbation: needs a symmetric fs and constant stiffness"), "{e}");
    let asymmetric = load("clutch_damper_asymmetric", 1.0);
    let e = build_with("ritz", &[("force", "poly3")])
        .unwrap()
        .steady(&asymmetric, &Start::default(), &Control::new())
        .unwrap_err();
    assert!(e.to_string().starts_with("ritz: force=poly3 needs a symmetric fs"), "{e}");
}
