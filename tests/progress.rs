//! The library's long computations count their progress (the command line draws it) and refuse
//! settings that mean nothing instead of clamping them.

use backlash::analysis::coexisting_attractors;
use backlash::compare::{all_methods, compare};
use backlash::hbm::{samples_used, Balance};
use backlash::{methods, Control, Model, Start};

#[test]
fn compare_counts_the_methods_done() {
    let control = Control::new();
    let rows = compare(&Model::default(), &Start::default(), &all_methods(), &control);
    assert_eq!(control.progress(), (rows.len(), rows.len()));
    assert_eq!(rows.len(), methods::METHODS.len());
}

#[test]
fn attractors_count_the_starts_and_refuse_a_grid_out_of_range() {
    let method = methods::build_with("exact", &[]).unwrap();
    let control = Control::new();
    coexisting_attractors(method.as_ref(), &Model::default(), 3, &control).unwrap();
    assert_eq!(control.progress(), (9, 9));
    for grid in [0, 1, 65, 100_000] {
        let err = coexisting_attractors(method.as_ref(), &Model::default(), grid, &control).unwrap_err();
        assert!(err.to_string().contains(&format!("grid {grid}: allowed 2 to 64")), "{err}");
    }
}

#[test]
fn harmonic_balance_refuses_too_few_samples_and_rounds_up_the_rest() {
    assert_eq!(samples_used(25, 0).unwrap(), 128);
    assert_eq!(samples_used(25, 104).unwrap(), 128);
    assert_eq!(samples_used(25, 129).unwrap(), 256);
    let err = samples_used(25, 103).unwrap_err().to_string();
    assert!(err.contains("samples = 103") && err.contains("H = 25") && err.contains("4H+4 = 104"), "{err}");
    assert!(Balance::new(&Model::default(), 25, 1, 64).is_err());
    assert_eq!(Balance::new(&Model::default(), 25, 1, 200).unwrap().samples, 256);
    let err = methods::build_with("hbm", &[("samples", "16")]).err().unwrap().to_string();
    assert!(err.contains("4H+4 = 104"), "{err}");
}
