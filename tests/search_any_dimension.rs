//! The steady-state search on states of any dimension (issue 26): the same search on the gear
//! pair held as a one-coordinate piecewise system (a DVector state, the n-dimensional exact
//! flow) finds what the pair's own search finds, and on a two-mass linear system the orbit of
//! its modal closed form.

use backlash::control::Control;
use backlash::error::{Error, Result};
use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::methods::shooting::{search, Bounded, Outcome, Pair, SearchSettings, Searched};
use backlash::orbit::linear::{Forcing, LinearFlow, LinearSystem};
use backlash::orbit::piecewise::PiecewiseFlow;
use backlash::solution::Verdict;
use backlash::Model;
use nalgebra::{DMatrix, DVector};

use crate::common;

/// A system of any size for the search: its flow, period, units and a plain growth bound.
struct System<F> {
    flow: F,
    period: f64,
    units: DVector<f64>,
}

/// Unbounded past 1e6 units.
struct Bound(DVector<f64>);

impl Bounded<DVector<f64>> for Bound {
    fn check(&self, z: &DVector<f64>, t: f64) -> Result<()> {
        let size = z.iter().zip(self.0.iter()).fold(0.0f64, |m, (v, u)| m.max((v / u).abs()));
        if size <= 1e6 {
            Ok(())
        } else {
            Err(Error::Solver(format!("unbounded at t = {t}")))
        }
    }
    fn explain(&self, error: Error, _: f64) -> Error {
        error
    }
}

impl<F: Flow<DVector<f64>>> Searched<DVector<f64>> for System<F> {
    fn flow(&self) -> &dyn Flow<DVector<f64>> {
        &self.flow
    }
    fn period(&self) -> f64 {
        self.period
    }
    fn units(&self) -> DVector<f64> {
        self.units.clone()
    }
    fn undamped(&self) -> bool {
        false
    }
    fn growth(&self, _: &DVector<f64>) -> Box<dyn Bounded<DVector<f64>> + '_> {
        Box::new(Bound(self.units.clone()))
    }
    fn check_run(&self, _: f64, _: &str) -> Result<()> {
        Ok(())
    }
}

/// The pair held as a one-coordinate piecewise system, for the search.
fn pair_as_system(model: &Model) -> System<PiecewiseFlow> {
    let system = common::pair_as_system(model);
    let d = model.displacement_scale();
    System {
        flow: PiecewiseFlow::new(&system).unwrap(),
        period: model.period(),
        units: DVector::from_row_slice(&[d, d * model.omega]),
    }
}

fn small_budget() -> SearchSettings {
    SearchSettings { max_periods: 600, lyapunov_periods: 100, ..SearchSettings::default() }
}

#[test]
fn the_search_on_the_pair_held_as_a_piecewise_system_finds_the_pairs_own_orbits() {
    // Period 1 on both sides of the hysteresis, and the period-2 orbit of free_play.
    for (name, omega, start, period) in
        [("table1_b01", 0.7, [0.0, 0.0], 1), ("table1_b01", 0.9, [0.3, 0.0], 1), ("free_play", 1.37, [0.0, 0.5], 2)]
    {
        let model = Model { omega, ..backlash::preset::load(name, None).unwrap().model };
        let exact = ExactFlow::new(&model).unwrap();
        let settings = SearchSettings { max_periods: 20_000, ..small_budget() };
        let own = search(&Pair { flow: &exact, model: &model }, start, false, &settings, &Control::new()).unwrap();
        let wide = pair_as_system(&model);
        let any = search(&wide, DVector::from_row_slice(&start), false, &settings, &Control::new()).unwrap();
        match (own, any) {
            (Outcome::Periodic { state: a, period: p, .. }, Outcome::Periodic { state: b, period: q, monodromy }) => {
                assert_eq!((p, q), (period, period), "{name} at {omega}");
                let gap = (a[0] - b[0]).abs().max((a[1] - b[1]).abs());
                assert!(gap < 1e-9, "{name} at {omega}: {a:?} against {b}");
                assert!(<DVector<f64> as backlash::space::Space>::spectral_radius(&monodromy) < 1.0);
            }
            (a, b) => panic!("{name} at {omega}: {a:?} against {b:?}"),
        }
    }
}

#[test]
fn the_search_finds_a_two_mass_systems_modal_orbit() {
    let system = LinearSystem {
        mass: DMatrix::identity(2, 2),
        damping: DMatrix::identity(2, 2) * 0.08,
        stiffness: DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]),
        mean_force: DVector::from_row_slice(&[0.1, 0.05]),
        harmonics: vec![Forcing { order: 1, amplitude: DVector::from_row_slice(&[0.4, -0.1]), phase: 0.3 }],
        omega: 1.3,
    };
    let wide = System {
        flow: LinearFlow::new(&system).unwrap(),
        period: system.period(),
        units: DVector::from_row_slice(&[1.0, 1.0, 1.3, 1.3]),
    };
    let found = search(&wide, DVector::zeros(4), false, &small_budget(), &Control::new()).unwrap();
    let Outcome::Periodic { state, period, .. } = found else { panic!("{found:?}") };
    assert_eq!(period, 1);
    // The orbit closes: one period of the flow returns it.
    let (end, _) = wide.flow.transition(0.0, state.clone(), wide.period).unwrap();
    assert!((&end - &state).amax() < 1e-10, "{state} -> {end}");
}

#[test]
fn motion_with_no_period_gets_the_same_verdict_in_either_dimension() {
    // free_play at w = 1.2: chaotic in the pair's own search with this budget.
    let model = Model { omega: 1.2, ..backlash::preset::load("free_play", None).unwrap().model };
    let exact = ExactFlow::new(&model).unwrap();
    let settings = SearchSettings { transient_budget: 1, ..small_budget() };
    let own = search(&Pair { flow: &exact, model: &model }, [0.0, 0.5], false, &settings, &Control::new()).unwrap();
    let any = search(&pair_as_system(&model), DVector::from_row_slice(&[0.0, 0.5]), false, &settings, &Control::new())
        .unwrap();
    match (own, any) {
        (Outcome::NoPeriod { verdict: a, windows: wa, .. }, Outcome::NoPeriod { windows: wb, .. }) => {
            // The exponents' verdict is the same in either dimension. (The search's own may
            // differ: where a shot from a Poincare point of the chaotic motion lands on a
            // stable orbit beside it, which the roundings decide, the motion is a transient.)
            assert_eq!(a, Verdict::Chaotic);
            assert_eq!(
                (wa.verdict(), wb.verdict()),
                (Verdict::Chaotic, Verdict::Chaotic),
                "{:?} {:?}",
                wa.exponents,
                wb.exponents
            );
            // Chaos parts the two flows' roundings within the windows: the exponents agree to
            // their own spread, not to the last digit.
            assert!((wa.per_period() - wb.per_period()).abs() < 0.5 * wa.per_period().abs(), "{wa:?} {wb:?}");
        }
        (a, b) => panic!("{a:?} against {b:?}"),
    }
}
