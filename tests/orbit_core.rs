//! The periodic-orbit core on states of any dimension (issue 26), against closed forms: a
//! linear two-degree-of-freedom system's steady state and Floquet multipliers from its modes,
//! a free mode's drift, and one coordinate against the gear pair's own exact flow.

use backlash::arclength::{self, events, Constraint, ContinuationSettings, FixedPoints, Stepper};
use backlash::flow::Flow;
use backlash::orbit::linear::{Forcing, LinearFlow, LinearSystem};
use backlash::orbit::{minimal_period, newton, NewtonSettings};
use backlash::space::Space;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

const DAMPING: f64 = 0.08;
const OMEGA: f64 = 1.3;
const FORCE: [f64; 2] = [0.4, -0.1];
const MEAN: [f64; 2] = [0.1, 0.05];
const PHASE: f64 = 0.3;

/// M = I, K = [[2, -1], [-1, 2]] (modes (1, 1) / sqrt 2 at w^2 = 1 and (1, -1) / sqrt 2 at
/// w^2 = 3), C = c I (proportional), forced by F0 + F1 sin(w t + phi).
fn two_masses() -> LinearSystem {
    LinearSystem {
        mass: DMatrix::identity(2, 2),
        damping: DMatrix::identity(2, 2) * DAMPING,
        stiffness: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]),
        mean_force: DVector::from_row_slice(&MEAN),
        harmonics: vec![Forcing { order: 1, amplitude: DVector::from_row_slice(&FORCE), phase: PHASE }],
        omega: OMEGA,
    }
}

/// The modal closed form of the steady state at t: (q1, q2, q1', q2').
fn modal_steady_state(t: f64) -> [f64; 4] {
    modal_steady_state_at(OMEGA, t)
}

/// The same at frequency w.
fn modal_steady_state_at(omega: f64, t: f64) -> [f64; 4] {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let modes = [([s, s], 1.0), ([s, -s], 3.0)];
    let mut z = [0.0; 4];
    for (shape, w2) in modes {
        let f0 = shape[0] * MEAN[0] + shape[1] * MEAN[1];
        let f1 = shape[0] * FORCE[0] + shape[1] * FORCE[1];
        let (re, im) = (w2 - omega * omega, DAMPING * omega);
        let amplitude = f1 / re.hypot(im);
        let lag = im.atan2(re);
        let theta = omega * t + PHASE - lag;
        let (q, v) = (f0 / w2 + amplitude * theta.sin(), amplitude * omega * theta.cos());
        for i in 0..2 {
            z[i] += shape[i] * q;
            z[2 + i] += shape[i] * v;
        }
    }
    z
}

fn units() -> DVector<f64> {
    DVector::from_row_slice(&[1.0, 1.0, OMEGA, OMEGA])
}

#[test]
fn a_two_mass_system_shoots_onto_its_modal_closed_form() {
    let system = two_masses();
    let flow = LinearFlow::new(&system).unwrap();
    let period = system.period();
    let shot = newton(&flow, period, DVector::zeros(4), &units(), &NewtonSettings::default()).unwrap();
    // Linear: one Newton step lands on the orbit (a second only confirms it).
    assert!(shot.iterations <= 2, "{} iterations", shot.iterations);
    for (i, (z, exact)) in shot.state.iter().zip(modal_steady_state(0.0)).enumerate() {
        assert!((z - exact).abs() < 1e-12, "entry {i}: {z} against {exact}");
    }
    // The whole waveform, not only the state at t = 0.
    let times: Vec<f64> = (0..16).map(|k| k as f64 * period / 16.0).collect();
    let run = flow.run(0.0, shot.state.clone(), period, &times, false).unwrap();
    for (z, &t) in run.samples.iter().zip(&times) {
        for (i, (z, exact)) in z.iter().zip(modal_steady_state(t)).enumerate() {
            assert!((z - exact).abs() < 1e-12, "t = {t}, entry {i}: {z} against {exact}");
        }
    }
    let (p, _) = minimal_period(&flow, period, &shot.state, 4, shot.monodromy.clone(), 1e-9, &units()).unwrap();
    assert_eq!(p, 1, "a period-1 orbit is found as a fixed point of P^4 and reported with period 1");
}

#[test]
fn its_floquet_multipliers_are_the_exponentials_of_the_modal_roots() {
    let system = two_masses();
    let flow = LinearFlow::new(&system).unwrap();
    let period = system.period();
    let shot = newton(&flow, period, DVector::zeros(4), &units(), &NewtonSettings::default()).unwrap();
    let computed = DVector::<f64>::eigenvalues(&shot.monodromy);
    assert_eq!(computed.len(), 4);
    // lambda = -c/2 +- i sqrt(w_i^2 - c^2/4); the multiplier is exp(lambda T).
    for w2 in [1.0f64, 3.0] {
        for sign in [1.0, -1.0] {
            let (re, im) = (-DAMPING / 2.0, sign * (w2 - DAMPING * DAMPING / 4.0).sqrt());
            let modulus = (re * period).exp();
            let expected = [modulus * (im * period).cos(), modulus * (im * period).sin()];
            let nearest =
                computed.iter().map(|m| (m[0] - expected[0]).hypot(m[1] - expected[1])).fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-12, "multiplier {expected:?} missing from {computed:?}");
        }
    }
    let radius = DVector::<f64>::spectral_radius(&shot.monodromy);
    assert!((radius - (-DAMPING * period / 2.0).exp()).abs() < 1e-12);
}

#[test]
fn a_free_mode_drifts_under_a_mean_force_as_its_closed_form_says() {
    // K = 0, C = 0: q = q0 + v0 t + F0 t^2 / (2 m), no particular solution to solve for.
    let system = LinearSystem {
        mass: DMatrix::from_row_slice(1, 1, &[2.0]),
        damping: DMatrix::zeros(1, 1),
        stiffness: DMatrix::zeros(1, 1),
        mean_force: DVector::from_row_slice(&[0.5]),
        harmonics: vec![],
        omega: 1.0,
    };
    let flow = LinearFlow::new(&system).unwrap();
    let run = flow.run(0.0, DVector::from_row_slice(&[0.1, -0.2]), 3.0, &[1.0], true).unwrap();
    let at = |t: f64| [0.1 - 0.2 * t + 0.5 * t * t / 4.0, -0.2 + 0.5 * t / 2.0];
    for (z, t) in [(&run.samples[0], 1.0), (&run.end, 3.0)] {
        let exact = at(t);
        assert!((z[0] - exact[0]).abs() < 1e-14 && (z[1] - exact[1]).abs() < 1e-14, "{z} at {t}");
    }
    let jacobian = run.jacobian.unwrap();
    assert!((jacobian[(0, 1)] - 3.0).abs() < 1e-14 && (jacobian[(0, 0)] - 1.0).abs() < 1e-15);
    // No fixed point: the drift never closes, and Newton says so instead of returning one.
    let units = DVector::from_row_slice(&[1.0, 1.0]);
    assert!(newton(&flow, 2.0 * PI, DVector::zeros(2), &units, &NewtonSettings::default()).is_err());
}

#[test]
fn one_coordinate_is_the_gear_pairs_exact_flow_where_the_stiffness_does_not_change() {
    let model = backlash::preset::load("linear", None).unwrap().model;
    let pair = backlash::exact::ExactFlow::new(&model).unwrap();
    let system = LinearSystem {
        mass: DMatrix::from_row_slice(1, 1, &[model.inertia]),
        damping: DMatrix::from_row_slice(1, 1, &[model.damping]),
        stiffness: DMatrix::from_row_slice(1, 1, &[model.stiffness]),
        mean_force: DVector::from_row_slice(&[model.mean_force]),
        harmonics: model
            .harmonics
            .iter()
            .map(|h| Forcing { order: h.order, amplitude: DVector::from_row_slice(&[h.amplitude]), phase: h.phase })
            .collect(),
        omega: model.omega,
    };
    let flow = LinearFlow::new(&system).unwrap();
    let period = model.period();
    let start = [0.3, -0.1];
    let z_pair = pair.run(0.0, start, 2.5 * period, &[], false).unwrap().end;
    let z_any = flow.run(0.0, DVector::from_row_slice(&start), 2.5 * period, &[], false).unwrap().end;
    let size = z_pair[0].hypot(z_pair[1]);
    assert!((z_pair[0] - z_any[0]).abs() < 1e-12 * size && (z_pair[1] - z_any[1]).abs() < 1e-12 * size);
    let settings = NewtonSettings::default();
    let units2 = [1.0, model.omega];
    let fixed_pair = newton::<[f64; 2]>(&pair, period, [0.0, 0.0], &units2, &settings).unwrap();
    let fixed_any = newton(&flow, period, DVector::zeros(2), &DVector::from_row_slice(&units2), &settings).unwrap();
    for i in 0..2 {
        assert!((fixed_pair.state[i] - fixed_any.state[i]).abs() < 1e-12, "{fixed_pair:?} against {fixed_any:?}");
    }
}

#[test]
fn a_system_that_means_nothing_is_refused_with_what_is_wrong() {
    let mut system = two_masses();
    system.mass = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    let error = LinearFlow::new(&system).unwrap_err().to_string();
    assert!(error.contains("`mass` is not symmetric"), "{error}");
    let mut system = two_masses();
    system.mass = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    assert!(LinearFlow::new(&system).unwrap_err().to_string().contains("not positive definite"));
    let mut system = two_masses();
    system.stiffness = DMatrix::zeros(3, 3);
    assert!(LinearFlow::new(&system).unwrap_err().to_string().contains("`stiffness` is 3x3: it must be 2x2"));
    let mut system = two_masses();
    system.mean_force = DVector::from_row_slice(&[1.0]);
    assert!(LinearFlow::new(&system).unwrap_err().to_string().contains("`mean_force` must be 2 finite numbers"));
    let mut system = two_masses();
    system.omega = 0.0;
    assert!(LinearFlow::new(&system).is_err());
    let flow = LinearFlow::new(&two_masses()).unwrap();
    assert!(flow.run(0.0, DVector::zeros(3), 1.0, &[], false).is_err(), "a state of the wrong size");
    assert!(flow.run(0.0, DVector::zeros(4), 1.0, &[2.0], false).is_err(), "a sample beyond the run");
}

/// The continuation core on four states: the two-mass system's branch over w through both
/// resonances (w = 1 and sqrt 3). A linear system's response has no fold: the tangent's w
/// entry keeps its sign, every point is the modal closed form, and every monodromy's spectral
/// radius is exp(-c T / 2).
#[test]
fn the_core_follows_a_two_mass_branch_through_both_resonances_without_a_fold() {
    let (from, to) = (0.6, 2.2);
    let at = |omega: f64| LinearSystem { omega, ..two_masses() };
    let map = |z: &DVector<f64>, omega: f64| {
        let system = at(omega);
        LinearFlow::new(&system)?.transition(0.0, z.clone(), system.period())
    };
    let image = |z: &DVector<f64>, omega: f64| Ok(map(z, omega)?.0);
    let step = |omega: f64| Ok(1e-7 * omega.max(1.0));
    let mut problem = FixedPoints { map: &map, image: &image, scale: units(), unit: to - from, step: &step };
    let settings = ContinuationSettings { step_max: 0.02, ..ContinuationSettings::default() };
    let corrector = settings.corrector();
    let start = problem.join(&DVector::from_row_slice(&modal_steady_state_at(from, 0.0)), from);
    let first =
        arclength::correct(&mut problem, start, Constraint::Fixed { column: 4, value: from / (to - from) }, &corrector)
            .unwrap();
    let mut along = DVector::zeros(5);
    along[4] = 1.0;
    let (mut x, mut t) = (first.x.clone(), first.tangent(&along).unwrap());
    let mut steps = Stepper::new(&settings);
    let mut points = 0;
    while problem.split(&x).1 < to {
        assert!(points < 2000, "the branch should reach w = {to} in bounded steps");
        let predicted = steps.predict(&x, &t);
        let Ok(next) = arclength::correct(
            &mut problem,
            predicted.clone(),
            Constraint::Arclength { tangent: &t, predicted: &predicted },
            &corrector,
        ) else {
            assert!(steps.failed(), "stalled at w = {}", problem.split(&x).1);
            continue;
        };
        let tn = next.tangent(&t).unwrap();
        assert!(
            !events::changed(events::fold(&t, 4), events::fold(&tn, 4)),
            "a fold at w = {}",
            problem.split(&next.x).1
        );
        let (z, omega) = problem.split(&next.x);
        let exact = modal_steady_state_at(omega, 0.0);
        for i in 0..4 {
            assert!((z[i] - exact[i]).abs() < 1e-9, "w = {omega}, entry {i}: {} against {}", z[i], exact[i]);
        }
        let radius = DVector::<f64>::spectral_radius(&next.extra);
        let period = 2.0 * PI / omega;
        assert!((radius - (-DAMPING * period / 2.0).exp()).abs() < 1e-10, "w = {omega}: radius {radius}");
        // No multiplier at -1 or on the unit circle: no doubling, no Neimark-Sacker.
        assert!(events::doubling::<DVector<f64>>(&next.extra) > 0.0);
        steps.accepted(next.iterations);
        (x, t) = (next.x, tn);
        points += 1;
    }
    assert!(points > 50, "{points} points: the steps stay short through the resonances");
}

/// The state transition matrix is the state block of the augmented exponential (the forcing
/// never feels the state), and the state's integral is Simpson's rule on the motion itself.
#[test]
fn the_state_block_and_the_integral_are_the_augmented_flows() {
    let system = two_masses();
    let flow = LinearFlow::new(&system).unwrap();
    for tau in [0.05, 1.3, 7.0] {
        let whole = flow.propagator(tau);
        let block = flow.state_propagator(tau);
        let worst = (block - whole.view((0, 0), (4, 4))).amax() / whole.view((0, 0), (4, 4)).amax();
        assert!(worst < 1e-13, "tau = {tau}: {worst:e}");
        let (t0, z0) = (0.4, DVector::from_row_slice(&[0.1, -0.2, 0.3, 0.05]));
        let w0 = flow.augmented(t0, &z0);
        let integral = flow.integral(tau, &w0);
        let steps = 2000;
        let h = tau / steps as f64;
        let at = |k: usize| flow.propagator(k as f64 * h) * &w0;
        let mut simpson = DVector::zeros(4);
        for k in 0..=steps {
            let weight = if k == 0 || k == steps {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            simpson += at(k).rows(0, 4) * (weight * h / 3.0);
        }
        let scale = simpson.amax().max(1e-300);
        assert!((integral - &simpson).amax() < 1e-10 * scale, "tau = {tau}");
    }
}
