//! Speed targets (run with `cargo bench`). Numbers are reported in the issue notes.

use backlash::methods::build_with;
use backlash::preset;
use backlash::response::{Directions, SweepRequest};
use backlash::sweep::frequency_response;
use backlash::{Control, Model, Start};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn table1_b01() -> Model {
    preset::load("table1_b01", None).unwrap().model
}

fn sweep(c: &mut Criterion, name: &str, method: &str, options: &[(&str, &str)], request: SweepRequest) {
    sweep_of(c, table1_b01(), name, method, options, request);
}

fn sweep_of(
    c: &mut Criterion,
    model: Model,
    name: &str,
    method: &str,
    options: &[(&str, &str)],
    request: SweepRequest,
) {
    let method = build_with(method, options).unwrap();
    c.bench_function(name, |b| {
        b.iter(|| {
            let r =
                frequency_response(method.as_ref(), &model, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
            black_box(r.points.len())
        })
    });
}

fn exact_sweep(c: &mut Criterion) {
    let request = SweepRequest { from: 0.2, to: 2.0, points: 400, directions: Directions::Both };
    sweep(c, "exact sweep 400 points both directions (table1 b=0.1, 0.2..2.0)", "exact", &[], request);
    // The spur pair with a rectangular mesh stiffness and transmission error: the exact method
    // with time events and moving boundaries, over the same 400 points.
    let spur = preset::load("spur_mesh", None).unwrap().model;
    let request = SweepRequest { from: 0.3, to: 3.0, points: 400, directions: Directions::Both };
    sweep_of(c, spur, "exact sweep 400 points both directions (spur_mesh, 0.3..3.0)", "exact", &[], request);
}

/// `bifurcation --preset free_play --from 0.8 --to 1.2 --points 200 --periods 100` (its default
/// transient of 300 periods, both directions): the target is under 300 ms.
fn bifurcation_diagram(c: &mut Criterion) {
    let model = preset::load("free_play", None).unwrap().model;
    let request = SweepRequest { from: 0.8, to: 1.2, points: 200, directions: Directions::Both };
    let mut group = c.benchmark_group("bifurcation");
    group.sample_size(10);
    group.bench_function("bifurcation diagram free_play 0.8..1.2, 200 points, 300 + 100 periods, both", |b| {
        b.iter(|| {
            let columns =
                backlash::analysis::bifurcation_diagram(&model, &request, [0.0, 0.0], 300, 100, &Control::new())
                    .unwrap();
            black_box(columns.len())
        })
    });
    group.finish();
}

fn approximate_curves(c: &mut Criterion) {
    let both = SweepRequest { from: 0.2, to: 2.0, points: 200, directions: Directions::Both };
    sweep(c, "ritz sweep 200 points both directions, default settings (table1 b=0.1, 0.2..2.0)", "ritz", &[], both);
    let ritz = SweepRequest { from: 0.2, to: 2.0, points: 200, directions: Directions::Up };
    sweep(
        c,
        "ritz 200 points, harmonics 1,3,5,7,9, exact fs (table1 b=0.1)",
        "ritz",
        &[("harmonics", "1,3,5,7,9")],
        ritz,
    );
    let curve = SweepRequest { from: 0.2, to: 2.0, points: 2000, directions: Directions::Both };
    sweep(c, "perturbation curve 2000 frequencies, both branches (table1 b=0.1)", "perturbation", &[], curve);
}

fn harmonic_balance_and_bifurcations(c: &mut Criterion) {
    let request = SweepRequest { from: 0.2, to: 2.0, points: 100, directions: Directions::Up };
    sweep(c, "hbm continuation H=25 with stability, 0.2..2.0 (table1 b=0.1)", "hbm", &[("harmonics", "25")], request);
    let model = table1_b01();
    let grid = SweepRequest { from: 0.2, to: 2.0, points: 200, directions: Directions::Both };
    c.bench_function(
        "bifurcation diagram 200 frequencies x 100 Poincare samples, both directions (table1 b=0.1)",
        |b| {
            b.iter(|| {
                let columns =
                    backlash::analysis::bifurcation_diagram(&model, &grid, [0.0, 0.0], 300, 100, &Control::new())
                        .unwrap();
                black_box(columns.len())
            })
        },
    );
}

/// The map of issue 13: 200 x 100 exact steady states, rows in parallel (target: under 4 s on
/// two cores).
fn parameter_map(c: &mut Criterion) {
    use backlash::map::{self, Axis, MapSpec};
    let model = table1_b01();
    let method = build_with("exact", &[]).unwrap();
    let spec =
        MapSpec::new(Axis::new("omega", 0.2, 2.0, 200).unwrap(), Axis::new("mean_force", 0.0, 0.05, 100).unwrap());
    let rows: Vec<usize> = (0..spec.rows()).collect();
    let mut group = c.benchmark_group("map");
    group.sample_size(10);
    group.bench_function("exact map 200 omega (0.2..2) x 100 mean_force (0..0.05), table1 b=0.1", |b| {
        b.iter(|| {
            let mut cells = 0;
            map::rows(&model, method.as_ref(), &spec, &rows, &Control::new(), &mut |row| {
                cells += row.cells.len();
                Ok(())
            })
            .unwrap();
            black_box(cells)
        })
    });
    group.finish();
}

fn steady_points(c: &mut Criterion) {
    let model = Model { omega: 0.85, ..table1_b01() };
    for name in ["exact", "integration"] {
        let method = build_with(name, &[]).unwrap();
        c.bench_function(&format!("{name} steady state from rest (table1 b=0.1, w=0.85)"), |b| {
            b.iter(|| black_box(method.steady(&model, &Start::default(), &Control::new()).unwrap().amplitude))
        });
    }
}

/// The exact check of one answer (Newton shooting on the exact period map from its state,
/// the orbit measured): what it adds to each point of an approximate method's sweep.
fn exact_checks(c: &mut Criterion) {
    use backlash::periodic::{check, Answer, CheckSettings};
    for (preset_name, omega, method) in
        [("table1_b01", 0.85, "ritz"), ("table1_b01", 0.85, "hbm"), ("clutch_damper", 0.8, "hbm")]
    {
        let model = Model { omega, ..preset::load(preset_name, None).unwrap().model };
        let answer = build_with(method, &[]).unwrap().steady(&model, &Start::default(), &Control::new()).unwrap();
        let answer = Answer::of_steady(&answer);
        c.bench_function(&format!("exact check of one {method} answer ({preset_name}, w={omega})"), |b| {
            b.iter(|| black_box(check(&model, &answer, &CheckSettings::default(), &Control::new()).unwrap().verdict))
        });
    }
    let clutch = preset::load("clutch_damper", None).unwrap().model;
    let request = SweepRequest { from: 0.1, to: 2.5, points: 200, directions: Directions::Up };
    let mut group = c.benchmark_group("checked continuation");
    group.sample_size(10);
    let hbm = build_with("hbm", &[]).unwrap();
    group.bench_function("hbm continuation H=25 over clutch_damper 0.1..2.5, every point checked", |b| {
        b.iter(|| {
            let r = frequency_response(hbm.as_ref(), &clutch, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
            black_box(r.points.len())
        })
    });
    group.finish();
}

/// The exact continuation of issue 18: the branch over Table 1, b = 0.1, 0.6-1.1 against the
/// 400-point exact sweep of the same range (target: at most 3x its time), and the rattle
/// thresholds as curves against the 200 x 100 map of the same window.
fn exact_continuation(c: &mut Criterion) {
    use backlash::continuation::{boundary, branch, ContinuationSettings, EventKind, ParameterRange};
    let model = table1_b01();
    let request = SweepRequest { from: 0.6, to: 1.1, points: 400, directions: Directions::Both };
    sweep(c, "exact sweep 400 points both directions (table1 b=0.1, 0.6..1.1)", "exact", &[], request);
    let omega = ParameterRange::new("omega", 0.6, 1.1, &model).unwrap();
    let settings = ContinuationSettings::default();
    c.bench_function("exact branch over omega 0.6..1.1 with its events (table1 b=0.1)", |b| {
        b.iter(|| {
            black_box(branch(&model, &omega, [0.0, 0.0], &settings, &Control::new(), &|_| {}).unwrap().rows.len())
        })
    });
    let force = ParameterRange::new("mean_force", 0.0, 0.01, &model).unwrap();
    let mut group = c.benchmark_group("boundary");
    group.sample_size(10);
    group.bench_function("grazing_drive curve over omega 0.6..1.1 x mean_force 0..0.01 (table1 b=0.1)", |b| {
        b.iter(|| {
            let found =
                boundary(&model, EventKind::GrazingDrive, &omega, &force, [0.0, 0.0], &settings, &Control::new());
            black_box(found.unwrap().curves.len())
        })
    });
    let damping = ParameterRange::new("damping", 0.02, 0.08, &model).unwrap();
    group.bench_function("fold curves over omega 0.6..1.1 x damping 0.02..0.08 (table1 b=0.1)", |b| {
        b.iter(|| {
            let found = boundary(&model, EventKind::Fold, &omega, &damping, [0.0, 0.0], &settings, &Control::new());
            black_box(found.unwrap().curves.len())
        })
    });
    use backlash::map::{self, Axis, MapSpec};
    let method = build_with("exact", &[]).unwrap();
    let spec =
        MapSpec::new(Axis::new("omega", 0.6, 1.1, 200).unwrap(), Axis::new("mean_force", 0.0, 0.01, 100).unwrap());
    let rows: Vec<usize> = (0..spec.rows()).collect();
    group.bench_function("exact map 200 omega (0.6..1.1) x 100 mean_force (0..0.01), table1 b=0.1", |b| {
        b.iter(|| {
            let mut cells = 0;
            map::rows(&model, method.as_ref(), &spec, &rows, &Control::new(), &mut |row| {
                cells += row.cells.len();
                Ok(())
            })
            .unwrap();
            black_box(cells)
        })
    });
    group.finish();
}

/// Gear trains on the exact flow of any dimension: idler_train's steady state and a 400-point
/// sweep (issue 27's targets: 2,000x SciPy for the steady state, the sweep under 0.5 s), and
/// the cost per period of a chain of n masses with one clearance, n = 1, 2, 4, 8.
fn trains(c: &mut Criterion) {
    use backlash::train::steady::{self, TrainRun, TrainSolver};
    let idler = backlash::train::file::find("idler_train", None).unwrap().unwrap().train;
    let settings = TrainSolver::default();
    c.bench_function("train idler_train steady state from rest (w=1.2)", |b| {
        b.iter(|| black_box(steady::steady(&idler, None, false, &settings, &Control::new()).unwrap().period))
    });
    // Harmonic balance (H = 25) with its exact check, from rest and continued point by point.
    let balance = TrainSolver::named("hbm", &[]).unwrap();
    c.bench_function("train idler_train hbm steady state H=25 with its exact check (w=1.2)", |b| {
        b.iter(|| black_box(steady::steady(&idler, None, false, &balance, &Control::new()).unwrap().period))
    });
    let mut group = c.benchmark_group("train");
    group.sample_size(10);
    let request = SweepRequest { from: 1.0, to: 2.0, points: 400, directions: Directions::Up };
    group.bench_function("idler_train exact sweep 400 points up 1.0..2.0", |b| {
        b.iter(|| black_box(steady::sweep(&idler, &request, &settings, &Control::new()).unwrap().len()))
    });
    group.bench_function("idler_train hbm sweep H=25 400 points up 1.0..2.0, every point checked", |b| {
        b.iter(|| black_box(steady::sweep(&idler, &request, &balance, &Control::new()).unwrap().len()))
    });
    // The exact branch through chain_unilateral's Neimark-Sacker point (about 60 points).
    let unilateral = backlash::train::file::find("chain_unilateral", None).unwrap().unwrap();
    let continuation = backlash::arclength::ContinuationSettings::default();
    group.bench_function("chain_unilateral exact branch omega 0.64..0.6", |b| {
        b.iter(|| {
            let found = backlash::train::branch::branch(
                &unilateral,
                "omega",
                (0.64, 0.6),
                None,
                &continuation,
                &Control::new(),
                &|_| {},
            );
            black_box(found.unwrap().rows.len())
        })
    });
    for n in [1, 2, 4, 8] {
        let chain = chain(n);
        let span = chain.period() * 100.0;
        group.bench_function(format!("chain of {n} masses, one clearance: 100 periods from rest"), |b| {
            b.iter(|| {
                let mut run =
                    TrainRun::new(&chain, nalgebra::DVector::zeros(2 * n), steady::TrainMethod::Exact).unwrap();
                black_box(run.advance(&[span], &Control::new()).unwrap())
            })
        });
    }
    group.finish();
}

/// n unit masses in a chain grounded at the first, unit springs, damping 0.02 K, a clearance
/// (stiffness 5, b = 0.1) at the first mass and a force of 0.2 on the last at w = 0.8.
fn chain(n: usize) -> backlash::train::Train {
    use backlash::orbit::linear::Forcing;
    use backlash::train::{Contact, Train, TrainClearance};
    use nalgebra::{DMatrix, DVector};
    let stiffness = DMatrix::from_fn(n, n, |i, j| match (i, j) {
        (i, j) if i == j => {
            if i + 1 < n {
                2.0
            } else {
                1.0
            }
        }
        (i, j) if i.abs_diff(j) == 1 => -1.0,
        _ => 0.0,
    });
    let mut force = DVector::zeros(n);
    force[n - 1] = 0.2;
    let mut direction = DVector::zeros(n);
    direction[0] = 1.0;
    Train {
        names: (1..=n).map(|i| format!("q{i}")).collect(),
        mass: DMatrix::identity(n, n),
        damping: &stiffness * 0.02,
        stiffness,
        mean_force: DVector::zeros(n),
        harmonics: vec![Forcing { order: 1, amplitude: force, phase: 0.0 }],
        omega: 0.8,
        clearances: vec![TrainClearance {
            direction,
            stiffness: 5.0,
            stiffness_ratio: 0.0,
            drive: Contact::At(0.1),
            back: Contact::At(0.1),
            stages: Vec::new(),
        }],
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = trains, exact_sweep, bifurcation_diagram, approximate_curves, harmonic_balance_and_bifurcations, parameter_map, steady_points, exact_checks, exact_continuation
}
criterion_main!(benches);
