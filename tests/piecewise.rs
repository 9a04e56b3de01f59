//! The exact piecewise-linear flow of any size (issue 26's core, the flow gear trains are made
//! of), against independent answers: the gear pair's own exact flow on the presets it can take
//! (one coordinate, one clearance), a decoupled two-mass system (the pair beside a linear
//! oscillator), a coupled one against Runge-Kutta converging onto it, its monodromy against
//! finite differences, and Newton shooting onto a stable orbit the motion settles on.

use backlash::flow::Flow;
use backlash::model::Restoring;
use backlash::orbit::linear::{Forcing, LinearSystem};
use backlash::orbit::piecewise::{Clearance, PiecewiseFlow, PiecewiseSystem};
use backlash::orbit::{newton, NewtonSettings};
use backlash::space::Space;
use backlash::Model;
use nalgebra::{DMatrix, DVector};

use crate::common;
use common::pair_as_system;

#[test]
fn one_coordinate_is_the_gear_pairs_exact_flow_on_every_preset_it_takes() {
    for (name, start) in
        [("table1_b01", [0.3, 0.0]), ("free_play", [0.0, 0.5]), ("clutch_damper_asymmetric", [1.0, 2.0])]
    {
        let model = backlash::preset::load(name, None).unwrap().model;
        let pair = backlash::exact::ExactFlow::new(&model).unwrap();
        let flow = PiecewiseFlow::new(&pair_as_system(&model)).unwrap();
        let end = 7.3 * model.period();
        let times: Vec<f64> = (1..=20).map(|k| k as f64 * end / 20.0).collect();
        let a = pair.run(0.0, start, end, &times, true).unwrap();
        let b = flow.run(0.0, DVector::from_row_slice(&start), end, &times, true).unwrap();
        assert!(a.crossings > 4, "{name}: the run crosses breakpoints ({})", a.crossings);
        assert_eq!(a.crossings, b.crossings, "{name}: the same crossings");
        let size = a.samples.iter().fold(0.0f64, |m, z| m.max(z[0].abs()).max(z[1].abs()));
        for (k, (x, y)) in a.samples.iter().chain([&a.end]).zip(b.samples.iter().chain([&b.end])).enumerate() {
            let gap = (x[0] - y[0]).abs().max((x[1] - y[1]).abs());
            assert!(gap < 1e-10 * size, "{name}, sample {k}: {x:?} against {y}");
        }
        let (ja, jb) = (a.jacobian.unwrap(), b.jacobian.unwrap());
        for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            assert!((ja[r][c] - jb[(r, c)]).abs() < 1e-9 * (1.0 + ja[r][c].abs()), "{name}: monodromy ({r}, {c})");
        }
    }
}

/// Two masses, the first with a clearance to the ground (the pair's table1_b01), the second a
/// linear oscillator of its own: the system is the two side by side.
#[test]
fn a_decoupled_pair_and_oscillator_are_each_their_own_closed_form() {
    let model = backlash::preset::load("table1_b01", None).unwrap().model;
    let pair = pair_as_system(&model);
    let mut system = pair.clone();
    let lin = &mut system.linear;
    lin.mass = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    lin.damping = DMatrix::from_row_slice(2, 2, &[model.damping, 0.0, 0.0, 0.1]);
    lin.stiffness = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 3.0]);
    lin.mean_force = DVector::from_row_slice(&[model.mean_force, 0.2]);
    let forced = |i: usize| DVector::from_fn(2, |r, _| if r == 0 { model.harmonics[i].amplitude } else { 0.1 });
    lin.harmonics = (0..model.harmonics.len())
        .map(|i| Forcing { amplitude: forced(i), ..pair.linear.harmonics[i].clone() })
        .collect();
    system.clearances[0].direction = DVector::from_row_slice(&[1.0, 0.0]);
    let flow = PiecewiseFlow::new(&system).unwrap();
    let oscillator = backlash::orbit::linear::LinearFlow::new(&LinearSystem {
        mass: DMatrix::from_row_slice(1, 1, &[2.0]),
        damping: DMatrix::from_row_slice(1, 1, &[0.1]),
        stiffness: DMatrix::from_row_slice(1, 1, &[3.0]),
        mean_force: DVector::from_row_slice(&[0.2]),
        harmonics: model
            .harmonics
            .iter()
            .map(|h| Forcing { order: h.order, amplitude: DVector::from_row_slice(&[0.1]), phase: h.phase })
            .collect(),
        omega: model.omega,
    })
    .unwrap();
    let exact = backlash::exact::ExactFlow::new(&model).unwrap();
    let end = 5.5 * model.period();
    let both = flow.run(0.0, DVector::from_row_slice(&[0.3, -0.2, 0.0, 0.1]), end, &[], false).unwrap().end;
    let first = exact.run(0.0, [0.3, 0.0], end, &[], false).unwrap().end;
    let second = oscillator.run(0.0, DVector::from_row_slice(&[-0.2, 0.1]), end, &[], false).unwrap().end;
    let expected = [first[0], second[0], first[1], second[1]];
    for (i, (x, y)) in both.iter().zip(expected).enumerate() {
        assert!((x - y).abs() < 1e-10 * (1.0 + y.abs()), "entry {i}: {x} against {y}");
    }
}

/// Two gears on a flexible shaft with free play between them: K couples them, the clearance
/// acts on u = x2 - x1.
fn coupled() -> PiecewiseSystem {
    let mass = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.5]);
    let stiffness = DMatrix::from_row_slice(2, 2, &[1.5, -0.5, -0.5, 0.5]);
    PiecewiseSystem {
        linear: LinearSystem {
            damping: &mass * 0.02 + &stiffness * 0.02,
            mass,
            stiffness,
            mean_force: DVector::from_row_slice(&[0.05, 0.0]),
            harmonics: vec![Forcing { order: 1, amplitude: DVector::from_row_slice(&[0.3, 0.0]), phase: 0.0 }],
            omega: 0.8,
        },
        clearances: vec![Clearance {
            direction: DVector::from_row_slice(&[-1.0, 1.0]),
            stiffness: 2.0,
            restoring: free_play(0.1),
        }],
    }
}

/// fs of free play of half-width b: 0 inside, slope 1 beyond.
fn free_play(b: f64) -> Restoring {
    let model = Model { stiffness_ratio: 0.0, ..Model::default() }.with_half_backlash(b);
    Restoring::new(&model)
}

/// Classical Runge-Kutta on the same equations, fixed step.
fn runge_kutta(system: &PiecewiseSystem, z0: &DVector<f64>, end: f64, steps: usize) -> DVector<f64> {
    let lin = &system.linear;
    let inverse = lin.mass.clone().try_inverse().unwrap();
    let n = lin.mass.nrows();
    let rate = |t: f64, z: &DVector<f64>| -> DVector<f64> {
        let (q, v) = (z.rows(0, n).into_owned(), z.rows(n, n).into_owned());
        let mut force = lin.mean_force.clone() - &lin.damping * &v - &lin.stiffness * &q;
        for h in &lin.harmonics {
            force += &h.amplitude * (h.order as f64 * lin.omega * t + h.phase).sin();
        }
        for c in &system.clearances {
            force -= &c.direction * (c.stiffness * c.restoring.value(c.direction.dot(&q)));
        }
        let mut out = DVector::zeros(2 * n);
        out.rows_mut(0, n).copy_from(&v);
        out.rows_mut(n, n).copy_from(&(&inverse * force));
        out
    };
    let h = end / steps as f64;
    let mut z = z0.clone();
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = rate(t, &z);
        let k2 = rate(t + h / 2.0, &(&z + &k1 * (h / 2.0)));
        let k3 = rate(t + h / 2.0, &(&z + &k2 * (h / 2.0)));
        let k4 = rate(t + h, &(&z + &k3 * h));
        z += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    z
}

#[test]
fn runge_kutta_converges_onto_the_coupled_exact_flow() {
    let system = coupled();
    let flow = PiecewiseFlow::new(&system).unwrap();
    let z0 = DVector::from_row_slice(&[0.0, 0.3, 0.0, 0.0]);
    let end = 3.0 * system.linear.period();
    let run = flow.run(0.0, z0.clone(), end, &[], false).unwrap();
    assert!(run.crossings >= 4, "the clearance closes and opens ({} crossings)", run.crossings);
    let error = |steps: usize| (runge_kutta(&system, &z0, end, steps) - &run.end).amax();
    // Second order at least (its fourth order drops to second at the kinks of each crossing):
    // each halving of the step cuts the distance to the exact flow by 3.5 or more, down to a
    // few 1e-6 (measured: 7.0e-5, 1.5e-5, 3.4e-6). A flow off by more would stall the fall.
    let errors: Vec<f64> = [1000, 2000, 4000].into_iter().map(error).collect();
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0] / 3.5, "the error falls with the step: {errors:?}");
    }
    assert!(errors[2] < 1e-5, "Runge-Kutta at 4000 steps is {:.2e} off", errors[2]);
}

#[test]
fn the_monodromy_is_the_derivative_of_the_flow() {
    let system = coupled();
    let flow = PiecewiseFlow::new(&system).unwrap();
    let z0 = DVector::from_row_slice(&[0.05, 0.3, -0.1, 0.2]);
    let end = 2.0 * system.linear.period();
    let run = flow.run(0.0, z0.clone(), end, &[], true).unwrap();
    let jacobian = run.jacobian.unwrap();
    let h = 1e-6;
    for c in 0..4 {
        let mut plus = z0.clone();
        plus[c] += h;
        let mut minus = z0.clone();
        minus[c] -= h;
        let column = (flow.run(0.0, plus, end, &[], false).unwrap().end
            - flow.run(0.0, minus, end, &[], false).unwrap().end)
            / (2.0 * h);
        for r in 0..4 {
            let (a, b) = (jacobian[(r, c)], column[r]);
            assert!((a - b).abs() < 1e-6 * (1.0 + a.abs()), "({r}, {c}): {a} against the difference {b}");
        }
    }
}

#[test]
fn shooting_lands_on_the_orbit_the_motion_settles_on() {
    let system = coupled();
    let flow = PiecewiseFlow::new(&system).unwrap();
    let period = system.linear.period();
    let units = DVector::from_row_slice(&[0.1, 0.1, 0.08, 0.08]);
    // The motion from rest, long enough for the transient to die (decay e^-1 every ~30 T).
    let settled = flow.run(0.0, DVector::zeros(4), 600.0 * period, &[], false).unwrap().end;
    let shot = newton(&flow, period, DVector::zeros(4), &units, &NewtonSettings::default()).unwrap();
    let closure = (flow.run(0.0, shot.state.clone(), period, &[], false).unwrap().end - &shot.state).amax();
    assert!(closure < 1e-11, "the orbit closes to {closure:.1e}");
    assert!((settled - &shot.state).amax() < 1e-6, "the settled motion is the orbit shot at");
    assert!(DVector::<f64>::spectral_radius(&shot.monodromy) < 1.0, "and it is stable");
}

#[test]
fn a_system_that_means_nothing_is_refused() {
    let mut system = coupled();
    system.clearances[0].direction = DVector::from_row_slice(&[1.0]);
    assert!(PiecewiseFlow::new(&system).unwrap_err().to_string().contains("`direction` must be 2 finite numbers"));
    let mut system = coupled();
    system.clearances[0].restoring.offsets[0] += 0.5;
    assert!(PiecewiseFlow::new(&system).unwrap_err().to_string().contains("must be continuous"));
    let mut system = coupled();
    system.clearances[0].stiffness = -1.0;
    assert!(PiecewiseFlow::new(&system).is_err());
    let mut system = coupled();
    system.clearances = vec![system.clearances[0].clone(); 8];
    assert!(PiecewiseFlow::new(&system).unwrap_err().to_string().contains("combinations"), "3^8 pieces");
}

/// A touch of the drive side 1e-7 of b deep lasts far less than a scan step: the crossing pair
/// is found inside the step, as the gear pair's exact flow finds it.
#[test]
fn a_grazing_touch_inside_one_scan_step_is_found() {
    let model = Model { harmonics: vec![], mean_force: 0.0, ..Model::default() }.with_half_backlash(0.1);
    let (zeta, alpha, b) = (model.damping / 2.0, model.stiffness_ratio, 0.1);
    let omega_d = (alpha - zeta * zeta).sqrt();
    // u = (v / w_d) e^(-zeta t) sin(w_d t) from u = 0: its first maximum 1e-7 past b.
    let peak = omega_d.atan2(zeta) / omega_d;
    let v = b * (1.0 + 1e-7) * omega_d / ((-zeta * peak).exp() * (omega_d * peak).sin());
    let pair = backlash::exact::ExactFlow::new(&model).unwrap();
    let flow = PiecewiseFlow::new(&pair_as_system(&model)).unwrap();
    let end = 2.0 * peak;
    let a = pair.run(0.0, [0.0, v], end, &[], false).unwrap();
    let z = flow.run(0.0, DVector::from_row_slice(&[0.0, v]), end, &[], false).unwrap();
    assert_eq!(a.crossings, 2, "the pair's flow touches the drive side once");
    assert_eq!(z.crossings, 2, "so does the flow of any size");
    assert!(
        (a.end[0] - z.end[0]).abs() < 1e-12 && (a.end[1] - z.end[1]).abs() < 1e-12,
        "{:?} against {}",
        a.end,
        z.end
    );
}
