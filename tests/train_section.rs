//! A gear train's Poincare section and bifurcation diagram: the section of a stable orbit lands
//! on the fixed point Newton shooting finds, a torus's does not close, the exact and the
//! integrated flows draw the same section, and the diagram shows the period doubling and the
//! hysteresis that chain_unilateral's branch locates.

use backlash::control::Control;
use backlash::integrator::Tolerances;
use backlash::response::{Direction, Directions, SweepRequest};
use backlash::solution::Verdict;
use backlash::train::file::{self, TrainPreset};
use backlash::train::section::{bifurcation, poincare};
use backlash::train::steady::{self, TrainMethod, TrainSolver};
use nalgebra::DVector;

fn chain(omega: f64) -> TrainPreset {
    let mut p = file::find("chain_unilateral", None).unwrap().unwrap();
    p.set("omega", omega).unwrap();
    p
}

fn distance(a: &DVector<f64>, b: &DVector<f64>, units: &DVector<f64>) -> f64 {
    (a - b).component_div(units).amax()
}

#[test]
fn the_section_of_a_stable_orbit_lands_on_its_fixed_point() {
    let train = chain(0.65).train;
    let found = steady::steady(&train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!((found.period, found.verdict), (Some(1), Verdict::Orbit));
    let fixed = DVector::from_column_slice(&found.final_state);
    let points = poincare(&train, None, 600, 3, TrainMethod::Exact, &Control::new()).unwrap();
    assert_eq!(points.len(), 3);
    for p in &points {
        let d = distance(p, &fixed, &train.units());
        assert!(d < 1e-9, "the section is {d:e} from the fixed point");
    }
}

#[test]
fn a_torus_section_never_closes_and_both_flows_draw_it_alike() {
    // Between the two Neimark-Sacker points (w = 0.582 and 0.619) the orbit is unstable.
    let train = chain(0.6).train;
    let units = train.units();
    // A torus is neutral along itself: two flows' differences grow period by period, so they
    // are compared from the start.
    let exact = poincare(&train, None, 0, 60, TrainMethod::Exact, &Control::new()).unwrap();
    let tolerances = Tolerances { relative: 1e-12, absolute: 1e-14, ..Tolerances::default() };
    let integrated = poincare(&train, None, 0, 60, TrainMethod::Integration(tolerances), &Control::new()).unwrap();
    for (i, (a, b)) in exact.iter().zip(&integrated).enumerate() {
        let d = distance(a, b, &units);
        assert!(d < 1e-6, "point {i}: the flows differ by {d:e}");
    }
    for k in 1..=8 {
        let closest =
            (20 + k..exact.len()).map(|i| distance(&exact[i], &exact[i - k], &units)).fold(f64::INFINITY, f64::min);
        assert!(closest > 1e-3, "the section repeats after {k} periods ({closest:e})");
    }
}

#[test]
fn the_bifurcation_diagram_shows_the_doubling_and_the_hysteresis() {
    let train = chain(0.65).train;
    let request = SweepRequest { from: 0.65, to: 0.745, points: 20, directions: Directions::Both };
    let columns = bifurcation(&train, &request, None, (150, 4), TrainMethod::Exact, &Control::new()).unwrap();
    assert_eq!(columns.len(), 40);
    let u = |z: &DVector<f64>| train.gap(0, z).0;
    let spread = |c: &backlash::train::section::TrainColumn| {
        let values: Vec<f64> = c.points.iter().map(u).collect();
        values.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)) - values.iter().fold(f64::INFINITY, |m, v| m.min(*v))
    };
    let at = |direction: Direction, omega: f64| {
        columns.iter().find(|c| c.direction == direction && (c.omega - omega).abs() < 1e-9).unwrap()
    };
    // Up the resonant branch: period 1 at 0.7, doubled past the doubling at 0.7388.
    assert!(spread(at(Direction::Up, 0.7)) < 1e-6);
    assert!(spread(at(Direction::Up, 0.745)) > 0.1, "period 2 at 0.745");
    // Down from 0.745 on the small branch: two orbits at 0.7 (the resonant one is reached only
    // from below), one at 0.65, below the fold at the grazing (w = 0.6534).
    let (up, down) = (u(&at(Direction::Up, 0.7).points[0]), u(&at(Direction::Down, 0.7).points[0]));
    assert!((up - down).abs() > 0.1, "two orbits at 0.7: {up} and {down}");
    let (up, down) = (u(&at(Direction::Up, 0.65).points[0]), u(&at(Direction::Down, 0.65).points[0]));
    assert!((up - down).abs() < 1e-6, "one orbit at 0.65: {up} and {down}");
}

#[test]
fn a_grid_of_starts_finds_both_orbits_of_the_hysteresis_and_their_shares() {
    use backlash::methods::shooting::SearchSettings;
    use backlash::train::attractors::attractors;
    // At w = 0.7 chain_unilateral has the resonant orbit (impacting) and the small one beside
    // it, each stable: a grid over u1 and u1' reaches both, and nothing else.
    let train = chain(0.7).train;
    let search = SearchSettings { max_periods: 600, lyapunov_periods: 100, ..SearchSettings::default() };
    let found = attractors(&train, 0, 6, &search, &Control::new()).unwrap();
    assert_eq!(
        found.attractors.len(),
        2,
        "{:?}",
        found.attractors.iter().map(|a| (a.share, a.steady.verdict)).collect::<Vec<_>>()
    );
    let total: f64 = found.attractors.iter().map(|a| a.share).sum::<f64>() + found.undecided + found.unbounded;
    assert!((total - 1.0).abs() < 1e-12, "the shares add up: {total}");
    let regimes: Vec<_> = found.attractors.iter().map(|a| a.steady.clearances[0].rattle.regime.as_str()).collect();
    assert!(regimes.contains(&"no_impact") && regimes.contains(&"single_sided"), "{regimes:?}");
    for a in &found.attractors {
        assert_eq!((a.steady.period, a.steady.verdict), (Some(1), Verdict::Orbit));
        // Its own start reaches it again.
        let again =
            steady::steady(&train, Some(&DVector::from_column_slice(&a.start)), false, &search.into(), &Control::new())
                .unwrap();
        let d = distance(
            &DVector::from_column_slice(&again.final_state),
            &DVector::from_column_slice(&a.steady.final_state),
            &train.units(),
        );
        assert!(d < 1e-8, "a start in the basin reaches another state ({d:e})");
    }
    assert!(attractors(&train, 0, 1, &search, &Control::new()).is_err(), "a grid of 1 is refused");
    assert!(attractors(&train, 1, 4, &search, &Control::new()).is_err(), "clearance 2 is refused");
}

/// loose_gears is forced by the engine's second order alone, so a period-1 orbit (period T)
/// and the same orbit half a period later (T / 2, the forcing's own period) are two fixed
/// points of the period map but one motion: one attractor, all the starts its share.
#[test]
fn orbits_one_forcing_period_apart_are_one_attractor() {
    use backlash::methods::shooting::SearchSettings;
    use backlash::train::attractors::attractors;
    use backlash::train::steady::TrainRun;
    let train = file::find("loose_gears", None).unwrap().unwrap().train;
    let search = SearchSettings { max_periods: 600, lyapunov_periods: 100, ..SearchSettings::default() };
    let found = attractors(&train, 0, 6, &search, &Control::new()).unwrap();
    let shares: Vec<f64> = found.attractors.iter().map(|a| a.share).collect();
    assert_eq!(shares, [1.0], "one attractor");
    let orbit = &found.attractors[0].steady;
    assert_eq!(orbit.period, Some(1));
    // Half a period on, the state is another one, whose own steady state is the same motion.
    let z = DVector::from_column_slice(&orbit.final_state);
    let half = TrainRun::new(&train, z.clone(), TrainMethod::Exact)
        .unwrap()
        .advance(&[train.period() / 2.0], &Control::new())
        .unwrap()
        .pop()
        .unwrap();
    assert!(distance(&half, &z, &train.units()) > 1e-3, "a period-T orbit, not one of T / 2");
    let again = steady::steady(&train, Some(&half), false, &search.into(), &Control::new()).unwrap();
    assert_eq!(again.period, Some(1));
    assert!(distance(&DVector::from_column_slice(&again.final_state), &half, &train.units()) < 1e-8);
    let a = orbit.clearances[0].amplitude;
    assert!((again.clearances[0].amplitude - a).abs() < 1e-9 * a, "the same motion");
}

#[test]
fn a_trains_lines_rebuild_its_motion_and_its_mean() {
    use backlash::train::section::spectrum;
    use backlash::train::steady::TrainRun;
    // shafted_pair's orbit has period 2: lines at every half order of w.
    let train = file::find("shafted_pair", None).unwrap().unwrap().train;
    let found = steady::steady(&train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!(found.period, Some(2));
    let s = spectrum(&train, &found, 0, TrainMethod::Exact, &Control::new()).unwrap();
    let u = &found.clearances[0];
    // The line at 0 is the sampled mean (256 samples a period: the kinks at the crossings alias
    // at about 1e-9 of the amplitude); the mean beside it is the exact integral.
    assert!(
        (s.amplitudes[0] - u.mean).abs() < 1e-8 * u.amplitude,
        "the line at 0 is the mean: {} {}",
        s.amplitudes[0],
        u.mean
    );
    let half = s.frequencies.iter().position(|f| (f / train.omega - 0.5).abs() < 1e-9).unwrap();
    assert!(s.amplitudes[half] > 0.1 * u.amplitude, "a period-2 orbit has its line at w / 2");
    // The lines summed at t rebuild u(t) on the exact flow.
    let z0 = DVector::from_column_slice(&found.final_state);
    let mut run = TrainRun::new(&train, z0, TrainMethod::Exact).unwrap();
    let t = 0.37 * train.period();
    let u_t = train.gap(0, &run.advance(&[t], &Control::new()).unwrap()[0]).0;
    let rebuilt: f64 =
        (0..s.frequencies.len()).map(|i| s.amplitudes[i] * (s.frequencies[i] * t + s.phases[i]).cos()).sum();
    assert!((rebuilt - u_t).abs() < 1e-6 * u.amplitude, "u({t}) = {u_t}, the lines give {rebuilt}");
}
