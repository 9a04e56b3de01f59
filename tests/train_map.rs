//! A train's map (issue 27) against what is known apart from it: a one-coordinate train's map
//! is the gear pair's (the pair's own exact flow and map, written apart); a row is the train's
//! sweep at that y to the bit, in any order of rows; refused grids say why in one line.

use backlash::map::{self, Axis, Column, MapPoint, MapSpec, Measure, Reading};
use backlash::response::{Directions, SweepRequest};
use backlash::train::file::{self, Form, TrainPreset};
use backlash::train::map::{TrainMap, TrainMapSpec};
use backlash::train::steady::{self, TrainSolver};
use backlash::{Control, Model};

use crate::common;

fn matrix_preset(model: &Model) -> TrainPreset {
    let train = common::trains::pair_train(model);
    TrainPreset {
        name: "pair".into(),
        description: String::new(),
        form: Form::Matrix,
        train,
        kinematic: None,
        sweep: Default::default(),
    }
}

#[test]
fn a_one_coordinate_trains_map_is_the_gear_pairs() {
    let model = backlash::preset::load("table1_b01", None).unwrap().model;
    let i = model.inertia;
    let preset = matrix_preset(&model);
    // The pair's Fm is the train's force per inertia.
    let pair_spec =
        MapSpec::new(Axis::new("omega", 0.6, 1.2, 4).unwrap(), Axis::new("mean_force", 0.0, 0.02, 2).unwrap());
    let x = TrainMapSpec::axis(&preset, "omega=0.6:1.2:4").unwrap();
    let y = TrainMapSpec::axis(&preset, &format!("mean_force.1=0:{:?}:2", 0.02 * i)).unwrap();
    let spec = TrainMapSpec::new(x, y);
    let exact = backlash::methods::build_with("exact", &[]).unwrap();
    let solver = TrainSolver::default();
    let mut compared = 0;
    for index in 0..2 {
        let pair = map::row(&model, exact.as_ref(), &pair_spec, index, &Control::new()).unwrap();
        let train = backlash::train::map::row(&preset, &solver, &spec, index, &Control::new()).unwrap();
        assert_eq!(train.cells.len(), pair.cells.len());
        for (t, p) in train.cells.iter().zip(&pair.cells) {
            assert_eq!(t.x, p.x);
            let (t, p) = (t.steady.as_ref().unwrap(), p.steady.as_ref().unwrap());
            let scale = p.amplitude.max(p.mean.abs());
            for m in [Measure::Amplitude, Measure::Max, Measure::Min, Measure::Mean] {
                let mine = t.reading(Column { measure: m, clearance: Some(0) }).map(Reading::value).unwrap();
                let theirs = m.value(p).unwrap();
                // The pair's mean comes from its samples (about 1e-10), the train's from the
                // closed-form integral.
                assert!((mine - theirs).abs() < 1e-9 * scale, "{} at {}: {mine} against {theirs}", m.name(), p.omega);
            }
            let period = t.reading(Column::pair(Measure::Period));
            assert_eq!(period, p.period.map(Reading::Period), "at {}", p.omega);
            let regime = t.reading(Column { measure: Measure::Regime, clearance: Some(0) });
            assert_eq!(regime, Some(Reading::Regime(p.rattle.regime)), "at {}", p.omega);
            compared += 1;
        }
    }
    assert_eq!(compared, 8);
}

#[test]
fn a_row_is_the_trains_sweep_and_rows_come_in_order() {
    let preset = file::find("idler_train", None).unwrap().unwrap();
    let x = TrainMapSpec::axis(&preset, "omega=0.9:1.3:3").unwrap();
    let y = TrainMapSpec::axis(&preset, "mesh.2.half_backlash=0.05:0.15:3").unwrap();
    let spec = TrainMapSpec::new(x, y);
    let solver = TrainSolver::default();
    let mut got = Vec::new();
    let control = Control::new();
    map::rows_of(&TrainMap { preset: &preset, solver: &solver, spec: &spec }, &[2, 0], &control, &mut |r| {
        got.push(r);
        Ok(())
    })
    .unwrap();
    assert_eq!(got.iter().map(|r| r.index).collect::<Vec<_>>(), [2, 0]);
    assert_eq!(control.progress(), (6, 6));
    let mut here = preset.clone();
    here.set("mesh.2.half_backlash", 0.15).unwrap();
    let request = SweepRequest { from: 0.9, to: 1.3, points: 3, directions: Directions::Up };
    let swept = steady::sweep(&here.train, &request, &solver, &Control::new()).unwrap();
    for (cell, row) in got[0].cells.iter().zip(&swept) {
        let (a, b) = (cell.steady.as_ref().unwrap(), row.steady.as_ref().unwrap());
        assert_eq!((cell.x, &a.final_state, a.period), (row.omega, &b.final_state, b.period));
    }
}

#[test]
fn refused_grids_say_why_in_one_line() {
    let preset = file::find("chain_unilateral", None).unwrap().unwrap();
    let axis = |text: &str| TrainMapSpec::axis(&preset, text);
    assert!(axis("nonsense=0:1:2").unwrap_err().to_string().contains("unknown train key"));
    let spec = |x: &str, y: &str| TrainMapSpec::new(axis(x).unwrap(), axis(y).unwrap());
    let cases = [
        (spec("omega=0.5:0.8:3", "stiffness.1.2=-1.2:-0.8:2"), "set the same scalar", Some("stiffness.2.1=-1:-0.5:2")),
        (spec("omega=0.5:0.8:3", "omega=0.5:0.8:3"), "set the same scalar", None),
        (spec("omega=0.5:0.4:3", "clearance.1.stiffness=50:100:2"), "from must be less than to", None),
        (spec("omega=0.5:0.8:3", "mass.1.1=-1:1:2"), "map y axis mass.1.1: the value -1", None),
    ];
    for (mut bad, needle, other) in cases {
        if let Some(y) = other {
            bad.x = axis(y).unwrap();
        }
        let e = bad.validate(&preset).unwrap_err().to_string();
        assert!(e.contains(needle) && !e.contains('\n'), "{needle}: {e}");
    }
    let mut wrong = spec("omega=0.5:0.8:3", "clearance.1.stiffness=50:100:2");
    wrong.initial = Some(nalgebra::DVector::zeros(3));
    assert!(wrong.validate(&preset).unwrap_err().to_string().contains("the train takes 4"));
    wrong.initial = None;
    wrong.validate(&preset).unwrap();
}

/// A free mass against one stop: pushed into the stop it rattles there; pushed away it drifts
/// without bound. Those cells are the regime `unbounded` with no measures, as a gear pair's,
/// and the row goes on past them.
#[test]
fn unbounded_cells_are_their_own_regime() {
    let preset = common::trains::free_mass();
    let x = TrainMapSpec::axis(&preset, "omega=0.8:1.2:2").unwrap();
    let y = TrainMapSpec::axis(&preset, "mean_force.1=-0.05:0.05:2").unwrap();
    let spec = TrainMapSpec::new(x, y);
    let solver = TrainSolver::default();
    let regime = |cell: &map::MapCell<backlash::train::steady::TrainSteady>| {
        let s = cell.steady.as_ref().unwrap_or_else(|e| panic!("a cell, not an error: {e}"));
        s.reading(Column { measure: Measure::Regime, clearance: Some(0) })
    };
    let away = backlash::train::map::row(&preset, &solver, &spec, 0, &Control::new()).unwrap();
    assert_eq!(away.cells.len(), 2, "the row goes on past an unbounded cell");
    for cell in &away.cells {
        assert_eq!(regime(cell), Some(Reading::Regime(backlash::rattle::Regime::Unbounded)), "at {}", cell.x);
        let s = cell.steady.as_ref().unwrap();
        assert_eq!(s.reading(Column { measure: Measure::Amplitude, clearance: Some(0) }), None, "no measure");
        assert_eq!(s.period, None);
    }
    let into = backlash::train::map::row(&preset, &solver, &spec, 1, &Control::new()).unwrap();
    for cell in &into.cells {
        assert_eq!(regime(cell), Some(Reading::Regime(backlash::rattle::Regime::SingleSided)), "at {}", cell.x);
    }
}
