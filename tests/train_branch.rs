//! A gear train's exact branch (issue 27) against what is known independently: its events'
//! multipliers against those of a Jacobian of the period map taken by central differences of
//! a Runge-Kutta integration restarted at every crossing (no saltation, no closed form), its
//! rows' orbits closing under that integration, and the events where Krack & Gross (2019)
//! show them on NLvib's chain with a unilateral spring.

use backlash::arclength::ContinuationSettings;
use backlash::control::Control;
use backlash::solution::Stability;
use backlash::train::branch::{branch, TrainEvent, TrainEventKind};
use backlash::train::file::{self, TrainPreset};
use nalgebra::{DMatrix, DVector};

use crate::common;

/// Steps a period of the integration: its error at the scales below is 1e-9 or less.
const STEPS: usize = 4000;

fn preset(name: &str) -> TrainPreset {
    file::find(name, None).unwrap().unwrap()
}

/// The multipliers of the period map at an event's orbit, from central differences of the
/// restarted Runge-Kutta integration, sorted by modulus.
fn integrated_multipliers(preset: &TrainPreset, event: &TrainEvent) -> Vec<(f64, f64)> {
    let mut at = preset.clone();
    at.set("omega", event.parameter).unwrap();
    let train = &at.train;
    let z = DVector::from_column_slice(&event.row.state);
    let units = train.units();
    let dimension = z.len();
    let mut jacobian = DMatrix::zeros(dimension, dimension);
    for c in 0..dimension {
        let h = 1e-5 * units[c];
        let mut plus = z.clone();
        plus[c] += h;
        let mut minus = z.clone();
        minus[c] -= h;
        let column =
            (common::runge_kutta(train, &plus, 1, STEPS) - common::runge_kutta(train, &minus, 1, STEPS)) / (2.0 * h);
        jacobian.set_column(c, &column);
    }
    let mut values: Vec<(f64, f64)> = jacobian.complex_eigenvalues().iter().map(|v| (v.re, v.im)).collect();
    values.sort_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)));
    values
}

/// The orbit at an event closes under the independent integration.
fn closes(preset: &TrainPreset, event: &TrainEvent) -> f64 {
    let mut at = preset.clone();
    at.set("omega", event.parameter).unwrap();
    let z = DVector::from_column_slice(&event.row.state);
    let image = common::runge_kutta(&at.train, &z, event.row.period as usize, STEPS);
    (image - &z).component_div(&at.train.units()).amax()
}

#[test]
fn a_neimark_sacker_point_of_chain_unilateral_is_a_complex_pair_on_the_unit_circle() {
    let chain = preset("chain_unilateral");
    let settings = ContinuationSettings::default();
    let found = branch(&chain, "omega", (0.64, 0.6), None, &settings, &Control::new(), &|_| {}).unwrap();
    assert!(found.ends[0].contains("other end"), "{:?}", found.ends);
    let ns: Vec<&TrainEvent> = found.events.iter().filter(|e| e.kind == TrainEventKind::NeimarkSacker).collect();
    assert_eq!(ns.len(), 1, "{:?}", found.events.iter().map(|e| (e.kind, e.parameter)).collect::<Vec<_>>());
    let event = ns[0];
    assert!((0.6..0.64).contains(&event.parameter));
    // The branch's own multipliers: the pair nearest the circle is complex, on it.
    let nearest = event
        .row
        .floquet_multipliers
        .iter()
        .min_by(|a, b| (a[0].hypot(a[1]) - 1.0).abs().total_cmp(&(b[0].hypot(b[1]) - 1.0).abs()))
        .unwrap();
    assert!(nearest[1].abs() > 0.1 && (nearest[0].hypot(nearest[1]) - 1.0).abs() < 1e-8, "{nearest:?}");
    // The independent integration: the orbit closes, and its largest multipliers are that pair.
    assert!(closes(&chain, event) < 1e-8, "{}", closes(&chain, event));
    let integrated = integrated_multipliers(&chain, event);
    let (re, im) = integrated[integrated.len() - 1];
    assert!((re.hypot(im) - 1.0).abs() < 1e-5, "{integrated:?}");
    assert!((re - nearest[0]).abs() < 1e-5 && (im.abs() - nearest[1].abs()).abs() < 1e-5, "{integrated:?} {nearest:?}");
    // Stable on one side of it, unstable on the other.
    let side = |p: f64| {
        found.rows.iter().min_by(|a, b| (a.parameter - p).abs().total_cmp(&(b.parameter - p).abs())).unwrap().stability
    };
    let (above, below) = (side(event.parameter + 0.005), side(event.parameter - 0.005));
    assert_ne!(above, below);
    assert!([above, below].contains(&Stability::Stable) && [above, below].contains(&Stability::Unstable));
}

#[test]
fn a_period_doubling_of_idler_train_has_a_multiplier_at_minus_one() {
    let idler = preset("idler_train");
    let settings = ContinuationSettings::default();
    let rows = std::sync::Mutex::new(0);
    let found =
        branch(&idler, "omega", (0.9, 0.8), None, &settings, &Control::new(), &|_| *rows.lock().unwrap() += 1).unwrap();
    assert_eq!(*rows.lock().unwrap(), found.rows.len(), "every row reaches the sink");
    let doublings: Vec<&TrainEvent> =
        found.events.iter().filter(|e| e.kind == TrainEventKind::PeriodDoubling).collect();
    assert_eq!(doublings.len(), 1);
    let event = doublings[0];
    assert!(event.row.floquet_multipliers.iter().any(|m| (m[0] + 1.0).abs() < 1e-8 && m[1] == 0.0));
    assert!(closes(&idler, event) < 1e-8);
    let integrated = integrated_multipliers(&idler, event);
    let (re, im) = integrated[integrated.len() - 1];
    assert!((re + 1.0).abs() < 1e-5 && im.abs() < 1e-5, "{integrated:?}");
    // Every row's parameter lies within the range, in order (no fold there).
    assert!(found.rows.windows(2).all(|w| w[1].parameter < w[0].parameter));
    assert!(found.rows.iter().all(|r| (0.8..=0.9).contains(&r.parameter)));
}

#[test]
fn a_branch_of_a_bad_key_or_range_is_refused_and_a_cancel_stops_it() {
    let idler = preset("idler_train");
    let settings = ContinuationSettings::default();
    let error = branch(&idler, "gear.nobody.inertia", (1.0, 2.0), None, &settings, &Control::new(), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(error.contains("nobody"), "{error}");
    let error = branch(&idler, "omega", (1.0, 1.0), None, &settings, &Control::new(), &|_| {}).unwrap_err().to_string();
    assert!(error.contains("two different"), "{error}");
    let control = Control::new();
    control.cancel();
    assert!(branch(&idler, "omega", (1.0, 2.0), None, &settings, &control, &|_| {}).unwrap_err().is_cancelled());
}

#[test]
fn a_doubled_orbits_branch_ends_where_it_rejoins_the_orbit_it_was_born_from() {
    // idler_train at w = 0.7 has a stable period-6 orbit, born by period doubling from a
    // period-3 one at w = 0.716: its branch turns at a fold and meets that orbit there. Past it
    // the branch would run the same orbit shifted by three periods, every event twice. From
    // rest the motion is chaotic or settles on the orbit as the last bits of its long transient
    // decide: the start is a state near the orbit (the search reaches the orbit from it).
    let idler = preset("idler_train");
    let settings = ContinuationSettings::default();
    let near = DVector::from_vec(vec![0.1233, 0.0373, 0.0316, -0.0792]);
    let found = branch(&idler, "omega", (0.7, 0.75), Some(&near), &settings, &Control::new(), &|_| {}).unwrap();
    assert!(found.ends[0].starts_with("rejoined the period-3 branch at omega = 0.71"), "{:?}", found.ends);
    assert!(found.rows.iter().all(|r| r.period == 6));
    for (i, a) in found.events.iter().enumerate() {
        for b in &found.events[i + 1..] {
            let twice = a.kind == b.kind && (a.parameter - b.parameter).abs() < 1e-6;
            assert!(!twice, "{:?} at {} listed twice", a.kind, a.parameter);
        }
    }
    assert!(found.events.iter().any(|e| e.kind == TrainEventKind::Fold), "the fold at 0.745 on the way");
}

/// Issue 27: `follow_doubling` on a train. chain_unilateral's large period-1 orbit doubles at
/// w = 0.7388 and again at 0.7556: between them a bubble of period 2. From the first doubling
/// the period-2 branch is followed to where it meets its base at the second, which starts
/// nothing more. Its orbits close after two periods and not after one under the independent
/// integration, and the turn of the branch where it meets its base is not called a fold.
#[test]
fn a_doubling_starts_the_branch_of_twice_the_period_and_its_bubble_closes() {
    let chain = preset("chain_unilateral");
    let settings = ContinuationSettings { follow_doubling: true, ..ContinuationSettings::default() };
    let near = DVector::from_vec(vec![-1.124, -0.7937, 0.8402, -0.0929]);
    let found = branch(&chain, "omega", (0.735, 0.76), Some(&near), &settings, &Control::new(), &|_| {}).unwrap();
    assert_eq!(found.ends.len(), 2, "{:?}", found.ends);
    let from = "period-2 branch from the doubling at omega = 0.7387";
    assert!(found.ends[1].starts_with(from) && found.ends[1].contains("rejoined the period-1 branch at omega = 0.755"));
    let doubled: Vec<_> = found.rows.iter().filter(|r| r.branch == 1).collect();
    assert!(doubled.len() > 20 && doubled.iter().all(|r| r.period == 2), "{} rows", doubled.len());
    assert!(found.rows.iter().filter(|r| r.branch == 0).all(|r| r.period == 1));
    let doublings: Vec<f64> =
        found.events.iter().filter(|e| e.kind == TrainEventKind::PeriodDoubling).map(|e| e.parameter).collect();
    assert_eq!(doublings.len(), 2, "{doublings:?}");
    for e in found.events.iter().filter(|e| e.kind == TrainEventKind::Fold && e.row.period == 2) {
        assert!(doublings.iter().all(|q| (e.parameter - q).abs() > 1e-6), "a fold at the doubling {}", e.parameter);
    }
    // A stable period-2 orbit amid the bubble, held to the independent integration.
    let middle = doubled
        .iter()
        .filter(|r| r.stability == Stability::Stable)
        .min_by(|a, b| (a.parameter - 0.747).abs().total_cmp(&(b.parameter - 0.747).abs()))
        .unwrap();
    let mut at = chain.clone();
    at.set("omega", middle.parameter).unwrap();
    let z = DVector::from_column_slice(&middle.state);
    let units = at.train.units();
    let after = |periods: usize| (common::runge_kutta(&at.train, &z, periods, STEPS) - &z).component_div(&units).amax();
    assert!(after(2) < 1e-7, "closes after two periods: {:e}", after(2));
    assert!(after(1) > 1e-2, "not after one: {:e}", after(1));
}
