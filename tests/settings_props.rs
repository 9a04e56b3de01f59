//! Issue 30: every public settings type, given any values (NaN, infinities, negatives, zero, the
//! largest numbers), validates without a panic, and what it accepts is what its documented
//! ranges say; the entry points that take them refuse at once what `validate` refuses. The
//! work of an accepted setting is bounded by the setting itself (periods, points, iterations),
//! so none of these runs a solver past a few steps.

use backlash::continuation::ContinuationSettings;
use backlash::map::{Axis, MapSpec};
use backlash::methods::shooting::SearchSettings;
use backlash::periodic::CheckSettings;
use backlash::response::{Directions, SweepRequest};
use backlash::{Control, Model, Start};
use proptest::prelude::*;

/// Any double, the troublesome ones often.
fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN_POSITIVE),
        4 => (-300.0f64..300.0).prop_map(|e| 10f64.powf(e)),
        4 => (-300.0f64..300.0).prop_map(|e| -(10f64.powf(e))),
        4 => -10.0f64..10.0,
    ]
}

/// Any count, the ends often.
fn any_count() -> impl Strategy<Value = usize> {
    prop_oneof![1 => Just(0usize), 1 => Just(1usize), 1 => Just(usize::MAX), 4 => 0usize..100_000]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5e77_1265),
        ..ProptestConfig::default()
    })]

    #[test]
    fn search_settings_validate_without_a_panic(
        max_periods in any_count(),
        tolerance in any_number(),
        max_multiple in prop_oneof![Just(0u32), Just(u32::MAX), 0u32..300],
        lyapunov_periods in any_count(),
        newton_iterations in any_count(),
        gaps in (any_number(), any_number(), any_number()),
        chaos_test in any_count(),
        transient_budget in any_count(),
    ) {
        let s = SearchSettings {
            max_periods,
            tolerance,
            max_multiple,
            lyapunov_periods,
            newton_iterations,
            newton_step_limit: gaps.0,
            periodicity_gap: gaps.1,
            minimal_period_gap: gaps.2,
            chaos_test,
            transient_budget,
            ..SearchSettings::default()
        };
        if s.validate().is_ok() {
            prop_assert!((1..=1_000_000).contains(&s.max_periods) && (1e-14..=1e-3).contains(&s.tolerance));
            prop_assert!((1..=32).contains(&s.max_multiple) && (1..=100).contains(&s.newton_iterations));
            prop_assert!([s.newton_step_limit, s.periodicity_gap, s.minimal_period_gap].iter().all(|g| *g > 0.0 && *g <= 1.0));
        } else {
            // find_steady refuses the same settings before any work.
            let exact = backlash::exact::ExactFlow::new(&Model::default()).unwrap();
            let found = backlash::methods::shooting::find_steady(
                &exact, &Model::default(), "exact", &Start::default(), &s, &Control::new());
            prop_assert!(found.is_err());
        }
    }

    #[test]
    fn continuation_settings_validate_without_a_panic(
        steps in (any_number(), any_number(), any_number()),
        max_points in any_count(),
        tolerance in any_number(),
        iterations in any_count(),
        max_turn in any_number(),
        samples in any_count(),
    ) {
        let s = ContinuationSettings {
            step: steps.0,
            step_min: steps.1,
            step_max: steps.2,
            max_points,
            tolerance,
            iterations,
            max_turn,
            samples,
            ..ContinuationSettings::default()
        };
        if s.validate().is_ok() {
            prop_assert!(s.step.is_finite() && s.step > 0.0 && s.step_min <= s.step && s.step <= s.step_max);
            prop_assert!((1..=100).contains(&s.iterations) && (2..=1_000_000).contains(&s.max_points));
            prop_assert!(s.max_turn > 0.0 && s.max_turn <= std::f64::consts::PI);
        }
    }

    #[test]
    fn harmonic_balance_continuation_settings_validate_without_a_panic(
        steps in (any_number(), any_number(), any_number()),
        factors in (any_number(), any_number(), any_number(), any_number()),
        counts in (any_count(), any_count(), any_count(), any_count()),
        tolerance in any_number(),
    ) {
        let base = ContinuationSettings::harmonic_balance();
        let s = ContinuationSettings {
            step: steps.0,
            step_min: steps.1,
            step_max: steps.2,
            grow: factors.0,
            shrink: factors.1,
            retry: factors.2,
            divergence: factors.3,
            max_points: counts.0,
            iterations: counts.1,
            newton_iterations: counts.2,
            slow_iterations: counts.3,
            tolerance,
            ..base
        };
        if s.validate().is_ok() {
            prop_assert!(s.step_min <= s.step && s.step <= s.step_max && s.step_max.is_finite());
            prop_assert!(s.grow > 1.0 && s.shrink > 0.0 && s.shrink < 1.0 && s.retry > 0.0 && s.retry < 1.0);
        }
    }

    #[test]
    fn check_settings_and_requests_validate_without_a_panic(
        tolerance in any_number(),
        range in (any_number(), any_number()),
        points in any_count(),
        axes in (any_number(), any_number(), any_count()),
    ) {
        let check = CheckSettings { tolerance };
        if check.validate().is_ok() {
            prop_assert!(backlash::periodic::CHECK_TOLERANCES.contains(&tolerance));
        }
        let request = SweepRequest { from: range.0, to: range.1, points, directions: Directions::Both };
        if request.validate().is_ok() {
            prop_assert!(range.0.is_finite() && range.1.is_finite() && range.0 <= range.1 && points >= 1);
        }
        let model = Model::default();
        if let (Ok(x), Ok(y)) = (Axis::new("omega", axes.0, axes.1, axes.2), Axis::new("mean_force", 0.0, 0.01, 3)) {
            let spec = MapSpec::new(x, y);
            if spec.validate(&model).is_ok() {
                prop_assert!(axes.0.is_finite() && axes.1.is_finite() && axes.2 >= 2);
            }
        }
    }

    #[test]
    fn every_model_key_takes_any_value_without_a_panic(index in 0usize..64, value in any_number()) {
        let keys = backlash::model::PARAMETERS;
        let key = keys[index % keys.len()].key;
        let mut model = Model::default();
        if model.set(key, value).is_ok() {
            let _ = model.validate();
        }
    }
}
