//! Integration of gear trains, the second method for n > 1: Dormand-Prince with every crossing
//! located, against the exact flow it shares no arithmetic with, and the exact check that
//! holds an integrated answer against the exact orbit next to it.

use crate::common;

use backlash::control::Control;
use backlash::flow::Flow;
use backlash::integrator::Tolerances;
use backlash::methods::shooting::SearchSettings;
use backlash::orbit::integrated::IntegratedFlow;
use backlash::orbit::piecewise::PiecewiseFlow;
use backlash::periodic::CheckSettings;
use backlash::solution::Verdict;
use backlash::train::check::check;
use backlash::train::file;
use backlash::train::steady::{self, TrainMethod, TrainSolver};
use common::trains::{random_train, Draw};
use nalgebra::DVector;

fn integration() -> TrainSolver {
    TrainSolver {
        method: TrainMethod::Integration(Tolerances::default()),
        search: SearchSettings { max_periods: 600, lyapunov_periods: 100, ..SearchSettings::default() },
    }
}

fn exact() -> TrainSolver {
    TrainSolver { method: TrainMethod::Exact, search: integration().search }
}

#[test]
fn the_integrated_flow_of_random_trains_matches_the_exact_flow_with_its_crossings_and_monodromy() {
    let mut draw = Draw(41);
    let (mut crossings, mut cases) = (0, 0);
    for case in 0..9 {
        let n = 2 + case % 3;
        let train = random_train(&mut draw, n);
        let system = train.system();
        let exact = PiecewiseFlow::new(&system).unwrap();
        let units = train.units();
        let integrated =
            IntegratedFlow::new(&system, Tolerances::default(), units.clone(), train.fastest_frequency()).unwrap();
        let z0 = DVector::from_fn(2 * n, |_, _| draw.within(-0.1, 0.1));
        let span = 2.0 * train.period();
        let times: Vec<f64> = (0..=40).map(|i| span * i as f64 / 40.0).collect();
        let a = exact.run(0.0, z0.clone(), span, &times, true).unwrap();
        let b = integrated.run(0.0, z0.clone(), span, &times, true).unwrap();
        assert_eq!(a.crossings, b.crossings, "case {case} (n = {n}): crossings");
        let gap = (&a.end - &b.end).component_div(&units).amax();
        assert!(gap < 1e-8, "case {case} (n = {n}, {} crossings): end {gap:e} of the scale", a.crossings);
        for (i, (x, y)) in a.samples.iter().zip(&b.samples).enumerate() {
            let gap = (x - y).component_div(&units).amax();
            assert!(gap < 1e-8, "case {case}: sample {i} off by {gap:e}");
        }
        // dz(t1)/dz(t0): entry (i, k) in units[i] / units[k].
        let (ma, mb) = (a.jacobian.unwrap(), b.jacobian.unwrap());
        let scale = ma.amax().max(1.0);
        let worst = (0..2 * n)
            .flat_map(|i| (0..2 * n).map(move |k| (i, k)))
            .map(|(i, k)| ((ma[(i, k)] - mb[(i, k)]) * units[k] / units[i]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-7 * scale, "case {case}: monodromy off by {worst:e}");
        crossings += a.crossings;
        cases += usize::from(a.crossings > 0);
    }
    assert!(cases >= 6 && crossings >= 20, "too few crossings to test anything: {cases} cases, {crossings}");
}

#[test]
fn integration_finds_each_train_presets_orbit_and_the_exact_check_confirms_it() {
    for name in ["idler_train", "chain_unilateral", "shafted_pair", "loose_gears"] {
        let train = file::find(name, None).unwrap().unwrap().train;
        let a = steady::steady(&train, None, false, &exact(), &Control::new()).unwrap();
        let b = steady::steady(&train, None, false, &integration(), &Control::new()).unwrap();
        assert_eq!((a.period, a.verdict), (b.period, b.verdict), "{name}");
        assert!(a.exact_check.is_none(), "{name}: the exact answer needs no check");
        for (j, (x, y)) in a.clearances.iter().zip(&b.clearances).enumerate() {
            let unit = x.amplitude.max(1e-9);
            assert!((x.amplitude - y.amplitude).abs() < 1e-8 * unit, "{name} u{}: amplitude", j + 1);
            assert!((x.mean - y.mean).abs() < 1e-8 * unit, "{name} u{}: mean", j + 1);
            assert_eq!(x.rattle.regime, y.rattle.regime, "{name} u{}", j + 1);
        }
        let checked = b.exact_check.expect("an integrated answer is checked");
        assert_eq!(checked.verdict, Verdict::Orbit, "{name}: {:?}", checked.reason);
        let largest = checked.distance.unwrap().iter().map(|d| d.largest()).fold(0.0, f64::max);
        assert!(largest < 1e-8, "{name}: the integrated orbit is {largest:e} from the exact one");
        assert_eq!(checked.nearest.unwrap().period, a.period.unwrap(), "{name}");
    }
}

#[test]
fn the_exact_check_refuses_an_answer_off_its_orbit_or_of_the_wrong_period() {
    let control = Control::new();
    let settings = CheckSettings::default();
    // An answer whose state is off the orbit by a fifth of its amplitude: the exact motion from
    // it differs from the orbit's, though Newton from it finds the orbit.
    let train = file::find("idler_train", None).unwrap().unwrap().train;
    let found = steady::steady(&train, None, false, &exact(), &control).unwrap();
    assert_eq!(check(&train, &found, &settings, &control).unwrap().verdict, Verdict::Orbit);
    let mut off = found.clone();
    let n = train.coordinates();
    let amplitude = found.clearances[0].amplitude;
    for i in 0..n {
        off.final_state[i] += 0.2 * amplitude * train.clearances[0].direction[i];
    }
    let verdict = check(&train, &off, &settings, &control).unwrap();
    assert_eq!(verdict.verdict, Verdict::None, "a state off the orbit");
    assert!(verdict.reason.unwrap().contains("clearance"));
    // A period-2 orbit claimed as period 1: its state does not close in one period.
    let train = file::find("shafted_pair", None).unwrap().unwrap().train;
    let found = steady::steady(&train, None, false, &exact(), &control).unwrap();
    assert_eq!(found.period, Some(2));
    let mut claimed = found.clone();
    claimed.period = Some(1);
    let verdict = check(&train, &claimed, &settings, &control).unwrap();
    assert_eq!(verdict.verdict, Verdict::None, "period 2 claimed as 1: {:?}", verdict.closure);
    // No period: nothing to check.
    claimed.period = None;
    assert_eq!(check(&train, &claimed, &settings, &control).unwrap().verdict, Verdict::Aperiodic);
}

#[test]
fn an_integrated_train_scaled_in_displacement_and_force_scales_its_answer() {
    let train = file::find("chain_unilateral", None).unwrap().unwrap().train;
    let found = steady::steady(&train, None, false, &integration(), &Control::new()).unwrap();
    for s in [1e-9, 1e6] {
        let scaled = common::trains::scaled(&train, s);
        let answer = steady::steady(&scaled, None, false, &integration(), &Control::new()).unwrap();
        assert_eq!((answer.period, answer.verdict), (found.period, found.verdict), "x{s}");
        let (a, b) = (&answer.clearances[0], &found.clearances[0]);
        assert!(
            (a.amplitude / s - b.amplitude).abs() < 1e-8 * b.amplitude,
            "x{s}: {} against {}",
            a.amplitude,
            b.amplitude
        );
        assert_eq!(answer.exact_check.unwrap().verdict, Verdict::Orbit, "x{s}");
    }
}
