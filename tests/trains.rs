//! Gear trains (issue 27) against what is known independently: a one-coordinate train is the
//! gear pair (solved by the pair's own exact flow, written apart); a train whose clearances
//! never close is linear, with the closed form (K - w^2 M + i w C)^-1 F; the exact flow of
//! random trains against a Runge-Kutta integration restarted at every crossing; the builder's
//! matrices against the hand derivation; the energy balance of every orbit.

use backlash::control::Control;
use backlash::flow::Flow;
use backlash::methods::shooting::SearchSettings;
use backlash::orbit::piecewise::PiecewiseFlow;
use backlash::solution::{Stability, Verdict};
use backlash::train::file;
use backlash::train::steady::{self, TrainSolver};
use backlash::train::Contact;
use backlash::{Model, Start};
use nalgebra::{DMatrix, DVector};

use crate::common;

fn budget() -> TrainSolver {
    SearchSettings { max_periods: 600, lyapunov_periods: 100, ..SearchSettings::default() }.into()
}

#[test]
fn a_one_coordinate_train_is_the_gear_pair() {
    let method = backlash::methods::build_with("exact", &[]).unwrap();
    // Every gear-pair preset the train takes (kahraman_singh and spur_mesh have a mesh
    // stiffness or transmission error, which trains do not take yet), at its own w and more.
    let cases = [
        ("table1_b01", None),
        ("table1_b01", Some(0.7)),
        ("table1_b01", Some(0.95)),
        ("table1_b1", None),
        ("free_play", Some(1.37)),
        ("linear", Some(0.9)),
        ("engine_i4", None),
        ("clutch_damper", None),
        ("clutch_damper", Some(0.5)),
        ("clutch_damper_asymmetric", None),
    ];
    for (name, omega) in cases {
        let preset = backlash::preset::load(name, None).unwrap().model;
        let model = Model { omega: omega.unwrap_or(preset.omega), ..preset };
        let omega = model.omega;
        let pair = method.steady(&model, &Start::default(), &Control::new()).unwrap();
        // From the pair's orbit: free_play at 1.37 reaches it from rest only after a chaotic
        // transient longer than the budget, whose course the last bits decide.
        let start = DVector::from_column_slice(&pair.final_state);
        let train =
            steady::steady(&common::trains::pair_train(&model), Some(&start), false, &budget(), &Control::new())
                .unwrap();
        assert_eq!(train.verdict, Verdict::Orbit, "{name} at {omega}");
        assert_eq!(train.period, pair.period, "{name} at {omega}");
        let u = &train.clearances[0];
        let scale = pair.amplitude.max(pair.mean.abs());
        // Both refine their extrema on the flow; the pair's mean comes from its samples (the
        // kinks at the crossings alias, about 1e-10), the train's from the closed-form integral.
        for (what, a, b, within) in
            [("max", u.max, pair.max, 1e-11), ("min", u.min, pair.min, 1e-11), ("mean", u.mean, pair.mean, 1e-9)]
        {
            assert!((a - b).abs() < within * scale, "{name} at {omega}: {what} {a} against the pair's {b}");
        }
        let (r, p) = (&u.rattle, &pair.rattle);
        assert_eq!((r.impacts_drive, r.impacts_back, r.regime), (p.impacts_drive, p.impacts_back, p.regime), "{name}");
        // The pair interpolates its crossings between samples (to about 1e-6); the train takes
        // them from the flow. Against the pair's exact flow, bisected onto each crossing:
        let (fraction, velocity) = crossings_on_the_pairs_flow(&model, pair.final_state, pair.period.unwrap());
        assert!((r.clearance_fraction - fraction).abs() < 1e-10, "{name}: {} against {fraction}", r.clearance_fraction);
        assert!((r.impact_velocity_max - velocity).abs() < 1e-9 * velocity.max(1e-300), "{name}: {r:?} {velocity}");
        assert!((r.clearance_fraction - p.clearance_fraction).abs() < 1e-6, "{name}: {r:?} against {p:?}");
        assert_eq!(train.stability, Some(Stability::Stable));
    }
}

/// The fraction of time inside the clearance and the largest entry velocity into contact of
/// the pair's orbit from `z` over `periods`, on the pair's own exact flow: every crossing of
/// +-b bracketed on 4,000 samples a period and bisected to the last bit.
fn crossings_on_the_pairs_flow(model: &Model, z: [f64; 2], periods: u32) -> (f64, f64) {
    use backlash::flow::Flow;
    let flow = backlash::exact::ExactFlow::new(model).unwrap();
    let span = model.period() * periods as f64;
    let count = 4000 * periods as usize;
    let times: Vec<f64> = (0..=count).map(|i| span * i as f64 / count as f64).collect();
    let samples = flow.run(0.0, z, span, &times, false).unwrap().samples;
    let (b_plus, b_minus) = (model.drive_clearance, model.back_clearance);
    let inside = |d: f64| d >= -b_minus && d <= b_plus;
    let (mut time_inside, mut since, mut velocity) = (0.0, 0.0, 0.0f64);
    let mut was = inside(samples[0][0]);
    for i in 1..samples.len() {
        let now = inside(samples[i][0]);
        if now != was {
            let (mut a, mut b) = (times[i - 1], times[i]);
            while b - a > 2.0 * f64::EPSILON * b {
                let m = 0.5 * (a + b);
                let d = flow.run(0.0, z, m, &[], false).unwrap().end[0];
                if inside(d) == was {
                    a = m;
                } else {
                    b = m;
                }
            }
            let at = flow.run(0.0, z, b, &[], false).unwrap().end;
            if was {
                time_inside += b - since;
                velocity = velocity.max(at[1].abs());
            } else {
                since = b;
            }
            was = now;
        }
    }
    if was {
        time_inside += span - since;
    }
    (time_inside / span, velocity)
}

#[test]
fn the_exact_flow_of_random_trains_matches_an_integration_restarted_at_every_crossing() {
    let mut draw = common::trains::Draw(27);
    let (mut crossings, mut cases) = (0, 0);
    for case in 0..12 {
        let n = 2 + case % 3;
        let train = common::trains::random_train(&mut draw, n);
        train.validate().unwrap();
        let flow = PiecewiseFlow::new(&train.system()).unwrap();
        let z0 = DVector::from_fn(2 * n, |_, _| draw.within(-0.1, 0.1));
        let periods = 3;
        let exact = flow.run(0.0, z0.clone(), train.period() * periods as f64, &[], false).unwrap();
        let integrated = common::runge_kutta(&train, &z0, periods, 8000);
        let units = train.units();
        let gap = (&exact.end - &integrated).component_div(&units).amax();
        assert!(gap < 1e-8, "case {case} (n = {n}, {} crossings): {gap:e} of the scale", exact.crossings);
        crossings += exact.crossings;
        cases += usize::from(exact.crossings > 0);
    }
    assert!(cases >= 8 && crossings >= 40, "too few crossings to test anything: {cases} cases, {crossings}");
}

#[test]
fn a_train_whose_clearances_never_close_is_linear() {
    // Wide clearances with a slope inside: (K + alpha k w w^T - w^2 M + i w C) x = F.
    let (train, inner) = common::trains::never_closing();
    let found = steady::steady(&train, None, false, &budget(), &Control::new()).unwrap();
    assert_eq!((found.verdict, found.period), (Verdict::Orbit, Some(1)));
    let n = train.coordinates();
    let static_q = inner.clone().lu().solve(&train.mean_force).unwrap();
    let h = &train.harmonics[0];
    let nu = train.omega * h.order as f64;
    let x = common::trains::linear_response(&inner, &train, nu, &h.amplitude);
    for i in 0..n {
        let amplitude = x[i].hypot(x[n + i]);
        let q = &found.coordinates[i];
        assert!((q.amplitude - amplitude).abs() < 1e-10 * amplitude, "q{}: {} against {amplitude}", i + 1, q.amplitude);
        let mid = 0.5 * (q.max + q.min);
        assert!((mid - static_q[i]).abs() < 1e-10 * amplitude, "q{}: centre {mid} against {}", i + 1, static_q[i]);
    }
    for (j, c) in train.clearances.iter().enumerate() {
        let mean = c.direction.dot(&static_q);
        assert!((found.clearances[j].mean - mean).abs() < 1e-10 * (mean.abs() + 1e-3), "u{}: mean", j + 1);
        assert_eq!(found.clearances[j].rattle.regime, backlash::rattle::Regime::NoImpact);
    }
    assert_eq!(found.stability, Some(Stability::Stable));
}

#[test]
fn the_builder_assembles_the_idler_train_as_derived_by_hand() {
    let preset = file::find("idler_train", None).unwrap().unwrap();
    let train = &preset.train;
    // B = [[r1, -r2, 0], [0, r2, -r3]], I = diag(1, 0.5, 2), r = (1, 0.7, 1.4):
    // B I^-1 B^T = [[1 + 0.98, -0.98], [-0.98, 0.98 + 0.98]].
    let reduced = DMatrix::from_row_slice(2, 2, &[1.98, -0.98, -0.98, 1.96]);
    let mass = reduced.try_inverse().unwrap();
    assert!((&train.mass - &mass).amax() < 1e-14, "{}", train.mass);
    assert_eq!(train.damping, DMatrix::from_diagonal_element(2, 2, 0.05));
    assert_eq!(train.stiffness, DMatrix::zeros(2, 2));
    // F = M B I^-1 T with T on the driver only: M's first column times the torque.
    assert!((&train.mean_force - mass.column(0) * 0.02).amax() < 1e-15);
    assert!((&train.harmonics[0].amplitude - mass.column(0) * 0.02).amax() < 1e-15);
    assert_eq!(train.names, ["mesh driver-idler", "mesh idler-driven"]);
    // A third mesh closing the loop driver-idler-driven is refused.
    let text = include_str!("../presets/idler_train.toml").replace(
        "[sweep]",
        "[[meshes]]\ngears = [\"driver\", \"driven\"]\nstiffness = 1.0\ndamping = 0.05\nhalf_backlash = 0.1\n\n[sweep]",
    );
    let error = file::parse(&text, "loop.toml").unwrap_err().to_string();
    let header = text.lines().enumerate().filter(|(_, l)| l.trim() == "[[meshes]]").nth(2).unwrap().0 + 1;
    assert!(error.contains(&format!("loop.toml: line {header}")) && error.contains("mesh 3 closes a loop"), "{error}");
    // Each refusal of a file names its line, from the key the refusal carries (no message is
    // read for it): a gear no mesh knows, a matrix not symmetric, a direction of the wrong
    // length, and the four below.
    let idler = include_str!("../presets/idler_train.toml");
    let chain = include_str!("../presets/chain_unilateral.toml");
    for (text, wrong, what) in [
        (
            idler.replacen("gears = [\"idler\", \"driven\"]", "gears = [\"idler\", \"nobody\"]", 1),
            "\"nobody\"",
            "nobody",
        ),
        (
            chain.replace("damping = [[0.03, -0.03], [-0.03, 0.06]]", "damping = [[0.03, -0.03], [0.03, 0.06]]"),
            "damping =",
            "not symmetric",
        ),
        (chain.replace("direction = [1.0, 0.0]", "direction = [1.0]"), "direction =", "direction"),
        // A gear no mesh connects (its name), one named twice (the first of its names), a mesh
        // with both forms of clearance (its header), a mesh of a gear with itself.
        (
            idler.replacen(
                "[[meshes]]",
                "[[gears]]\nname = \"spare\"\ninertia = 1.0\nbase_radius = 1.0\n\n[[meshes]]",
                1,
            ),
            "name = \"spare\"",
            "gear `spare` is in no mesh",
        ),
        (idler.replace("name = \"driven\"", "name = \"idler\""), "name = \"idler\"", "named twice"),
        (
            idler.replacen("half_backlash = 0.1", "half_backlash = 0.1\ndrive_clearance = 0.1", 1),
            "[[meshes]]",
            "both given",
        ),
        (
            idler.replacen("gears = [\"driver\", \"idler\"]", "gears = [\"driver\", \"driver\"]", 1),
            "gears = [\"driver\", \"driver\"]",
            "with itself",
        ),
    ] {
        let error = file::parse(&text, "bad.toml").unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains(wrong)).unwrap() + 1;
        assert!(error.contains(&format!("bad.toml: line {line}")) && error.contains(what), "{error}");
    }
    // A tree whose inertias lie 40 decades apart is no loop: its message says what it is.
    let mut preset = file::find("idler_train", None).unwrap().unwrap();
    let error = preset.set("gear.idler.inertia", 1e-40).unwrap_err().to_string();
    assert!(error.contains("too far apart") && !error.contains("loop"), "{error}");
    // One 1e12 times lighter is assembled, and refused before any work: its idler rings 1e6
    // times an excitation period.
    preset.set("gear.idler.inertia", 1e-12).unwrap();
    let error = steady::steady(&preset.train, None, false, &TrainSolver::default(), &Control::new()).unwrap_err();
    assert!(error.to_string().contains("oscillations per excitation period"), "{error}");
}

#[test]
fn every_train_preset_solves_and_its_orbits_balance_their_energy() {
    for preset in file::built_in() {
        let train = &preset.train;
        let found = steady::steady(train, None, false, &budget(), &Control::new()).unwrap();
        assert!(found.crossings > 0, "{}: no contact at all at w = {}", preset.name, train.omega);
        let Some(period) = found.period else { panic!("{}: {:?}", preset.name, found.verdict) };
        // Over a closed orbit the forces' work equals what the damping takes out:
        // int q'^T F(t) dt = int q'^T C q' dt.
        let n = train.coordinates();
        let flow = PiecewiseFlow::new(&train.system()).unwrap();
        let span = train.period() * period as f64;
        let count = 20_000 * period as usize;
        let times: Vec<f64> = (0..=count).map(|i| span * i as f64 / count as f64).collect();
        let z = DVector::from_column_slice(&found.final_state);
        let samples = flow.run(0.0, z, span, &times, false).unwrap().samples;
        let (mut input, mut dissipated) = (0.0, 0.0);
        for (i, s) in samples.iter().enumerate() {
            let weight = if i == 0 || i == count { 0.5 } else { 1.0 };
            let v = s.rows(n, n);
            let mut force = train.mean_force.clone();
            for h in &train.harmonics {
                force += &h.amplitude * (h.order as f64 * train.omega * times[i] + h.phase).sin();
            }
            input += weight * v.dot(&force);
            dissipated += weight * v.dot(&(&train.damping * v));
        }
        assert!((input - dissipated).abs() < 1e-6 * dissipated, "{}: {input} in, {dissipated} out", preset.name);
    }
}

#[test]
fn train_keys_set_what_they_name_and_refuse_the_rest() {
    let mut preset = file::find("chain_unilateral", None).unwrap().unwrap();
    preset.set("mass.1.2", 0.1).unwrap();
    assert_eq!((preset.train.mass[(0, 1)], preset.train.mass[(1, 0)]), (0.1, 0.1));
    preset.set("clearance.1.drive_clearance", 0.5).unwrap();
    assert_eq!(preset.train.clearances[0].drive, Contact::At(0.5));
    let error = preset.set("clearance.1.back_clearance", 0.5).unwrap_err().to_string();
    assert!(error.contains("no contact"), "{error}");
    let error = preset.set("mass.1.1", -1.0).unwrap_err().to_string();
    assert!(error.contains("positive definite"), "{error}");
    assert_eq!(preset.train.mass[(0, 0)], 1.0, "a refused value leaves the train as it was");
    assert!(preset.set("mass.3.1", 1.0).unwrap_err().to_string().contains("within 1 to 2"));
    let mut built = file::find("idler_train", None).unwrap().unwrap();
    built.set("gear.idler.inertia", 1.0).unwrap();
    assert!(
        (built.train.mass[(0, 1)] - file::find("idler_train", None).unwrap().unwrap().train.mass[(0, 1)]).abs() > 1e-3
    );
    assert!(built.set("gear.nobody.inertia", 1.0).unwrap_err().to_string().contains("nobody"));
    // A bad value in a file names the file, the line and the field.
    let text = include_str!("../presets/idler_train.toml").replace("inertia = 0.5", "inertia = -0.5");
    let error = file::parse(&text, "bad.toml").unwrap_err();
    let line = text.lines().position(|l| l.contains("inertia = -0.5")).unwrap() + 1;
    assert!(
        error.to_string().contains(&format!("bad.toml: line {line}"))
            && error.to_string().contains("gear.idler.inertia"),
        "{error}"
    );
}

/// The view's rows: every scalar of every train preset is read and set by its key, setting a
/// value back leaves the train as it was, and setting another changes it; the sides of a
/// built mesh's `half_backlash` are set apart by their own keys.
#[test]
fn every_listed_parameter_reads_and_sets_by_its_key() {
    for name in file::built_in_names() {
        let preset = file::find(name, None).unwrap().unwrap();
        let parameters = preset.parameters();
        assert_eq!(parameters[0].key, "omega");
        for p in &parameters {
            let value = preset.get(&p.key).unwrap_or_else(|e| panic!("{name}: {}: {e}", p.key));
            assert!(p.scale > 0.0 && p.scale.is_finite(), "{name}: {}", p.key);
            let mut same = preset.clone();
            same.set(&p.key, value).unwrap();
            assert_eq!(same.train, preset.train, "{name}: {} set to its own value", p.key);
            let mut changed = preset.clone();
            let other = if value == 0.0 { 0.5 * p.scale } else { 1.25 * value };
            match changed.set(&p.key, other) {
                Ok(()) => {
                    assert_eq!(changed.get(&p.key).unwrap(), other, "{name}: {}", p.key);
                    assert_ne!(changed.train, preset.train, "{name}: {} changes the train", p.key);
                }
                // Only an off-diagonal entry may take the matrix out of its range.
                Err(e) => assert!(p.key.matches('.').count() == 2 && e.to_string().contains("definite"), "{e}"),
            }
        }
    }
    let mut built = file::find("idler_train", None).unwrap().unwrap();
    assert_eq!(built.get("mesh.1.drive_clearance").unwrap(), 0.1);
    built.set("mesh.1.drive_clearance", 0.2).unwrap();
    assert_eq!(built.train.clearances[0].drive, Contact::At(0.2));
    assert_eq!(built.train.clearances[0].back, Contact::At(0.1));
    assert!(built.get("mesh.1.half_backlash").unwrap_err().to_string().contains("apart"));
    let keys: Vec<String> = built.parameters().into_iter().map(|p| p.key).collect();
    assert!(keys.contains(&"mesh.1.back_clearance".to_string()) && !keys.contains(&"mesh.1.half_backlash".to_string()));
    built.set("mesh.1.half_backlash", 0.3).unwrap();
    assert_eq!((built.train.clearances[0].drive, built.train.clearances[0].back), (Contact::At(0.3), Contact::At(0.3)));
}

/// A train preset written out (as the view saves it) reads back to the same preset, in its
/// own form, after changes that part a side from half_backlash or move a matrix entry.
#[test]
fn a_train_preset_written_as_toml_reads_back_the_same() {
    for name in file::built_in_names() {
        let mut preset = file::find(name, None).unwrap().unwrap();
        let key = &preset.parameters()[1].key.clone();
        let value = preset.get(key).unwrap();
        preset.set(key, if value == 0.0 { 0.01 } else { value * 1.1 }).unwrap();
        if name == "idler_train" {
            preset.set("mesh.2.drive_clearance", 0.15).unwrap();
        }
        let text = file::to_toml(&preset).unwrap();
        let back = file::parse(&text, "saved.toml").unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(back, preset, "{name}:\n{text}");
    }
}

#[test]
fn a_train_scaled_in_displacement_and_force_scales_every_answer() {
    let train = file::find("loose_gears", None).unwrap().unwrap().train;
    let found = steady::steady(&train, None, false, &budget(), &Control::new()).unwrap();
    // 1e40: forces that large once swamped the exact flow's exponentials (its forcing columns
    // set the squarings), giving another orbit.
    for s in [1e-9, 1e6, 1e40] {
        let scaled = common::trains::scaled(&train, s);
        let answer = steady::steady(&scaled, None, false, &budget(), &Control::new()).unwrap();
        assert_eq!((answer.period, answer.verdict), (found.period, found.verdict), "x{s}");
        for (a, b) in answer.clearances.iter().zip(&found.clearances) {
            assert!(
                (a.amplitude / s - b.amplitude).abs() < 1e-9 * b.amplitude,
                "x{s}: {} against {}",
                a.amplitude,
                b.amplitude
            );
            assert!((a.mean / s - b.mean).abs() < 1e-9 * b.amplitude, "x{s}: mean");
            assert_eq!(a.rattle.regime, b.rattle.regime, "x{s}");
            assert!(
                (a.rattle.impact_velocity_max / s - b.rattle.impact_velocity_max).abs()
                    < 1e-9 * b.rattle.impact_velocity_max
            );
        }
        let (m, n) = (answer.floquet_multipliers.unwrap(), found.floquet_multipliers.clone().unwrap());
        for (x, y) in m.iter().zip(&n) {
            assert!((x[0] - y[0]).abs() + (x[1] - y[1]).abs() < 1e-9, "x{s}: multipliers {m:?} against {n:?}");
        }
    }
}

/// A mass with one stop and no spring, pushed away from the stop, drifts: the steady state says
/// `unbounded` in one line (before, it was called quasi-periodic at u = -7e4); pushed into the
/// stop it rattles there on an orbit (of period 4 at w = 0.8).
#[test]
fn a_free_mass_pushed_away_from_its_stop_is_unbounded() {
    let mut preset = common::trains::free_mass();
    preset.set("omega", 0.8).unwrap();
    preset.set("mean_force.1", -0.05).unwrap();
    let e = steady::steady(&preset.train, None, false, &TrainSolver::default(), &Control::new()).unwrap_err();
    assert!(e.is_unbounded() && e.to_string().contains("q1 drifts without bound"), "{e}");
    preset.set("mean_force.1", 0.05).unwrap();
    let s = steady::steady(&preset.train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!(s.verdict, Verdict::Orbit, "an orbit of period {:?}", s.period);
    assert!(s.clearances[0].max > 0.5, "it reaches the stop");
}
