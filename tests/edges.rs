//! The exact flow at the edges of its accepted ranges, against the integrator at rtol 1e-13
//! (at 1e-12 its own error over a dozen lightly damped periods reaches 1e-8; it falls as the
//! tolerance does, towards the exact flow):
//! a stiffness or a damping rate near zero (alpha down to the smallest normal double; the
//! single-contact stiffness of a rectangular k(t) with r up to 1e30), breakpoints the motion
//! never reaches (a back clearance or a stage out to 1e100), each beside a model of the usual
//! ranges. The closed forms' limits are the free-flight forms; a far breakpoint must change
//! nothing the motion does, nor any tolerance.

use backlash::exact::ExactFlow;
use backlash::flow::Flow;
use backlash::integrator::{Integrator, Tolerances};
use backlash::model::{ContactStage, CosineTerm, MeshStiffness, Side};
use backlash::{methods, Control, Harmonic, Model, Start};
use proptest::prelude::*;

fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// What is set at the edge of its range.
#[derive(Debug, Clone, Copy)]
enum Edge {
    /// alpha near zero: the clearance's stiffness.
    Stiffness(f64),
    /// C near zero with alpha = 0: free flight with a damping rate near zero.
    Damping(f64),
    /// Both at once.
    Both(f64, f64),
    /// A rectangular k(t) of ratio r: its single-contact stiffness is about 1 / r.
    Ratio(f64, f64),
    /// The back clearance far beyond the motion.
    FarClearance(f64),
    /// A further drive stage far beyond the motion.
    FarStage(f64),
}

fn edges() -> impl Strategy<Value = Edge> {
    prop_oneof![
        log_range(f64::MIN_POSITIVE, 1e-6).prop_map(Edge::Stiffness),
        log_range(f64::MIN_POSITIVE, 1e-6).prop_map(Edge::Damping),
        (log_range(f64::MIN_POSITIVE, 1e-6), log_range(f64::MIN_POSITIVE, 1e-6)).prop_map(|(a, c)| Edge::Both(a, c)),
        (1.1..1.9f64, log_range(1e6, 1e30)).prop_map(|(eps, r)| Edge::Ratio(eps, r)),
        log_range(1e6, 1e100).prop_map(Edge::FarClearance),
        log_range(1e6, 1e100).prop_map(Edge::FarStage),
    ]
}

prop_compose! {
    /// A gear pair of the usual ranges.
    fn usual()(
        damping in 0.01..0.3f64,
        stiffness_ratio in 0.0..0.5f64,
        b in 0.05..1.0f64,
        mean_force in -0.05..0.05f64,
        amplitude in 0.02..0.3f64,
        phase in -3.0..3.0f64,
        omega in 0.3..2.0f64,
        error in prop_oneof![Just(0.0), 0.0..0.2f64],
    ) -> Model {
        Model {
            damping,
            stiffness_ratio,
            mean_force,
            harmonics: vec![Harmonic { order: 1, amplitude, phase }],
            omega,
            transmission_error: if error > 0.0 { vec![CosineTerm { order: 1, amplitude: error * b, phase: 0.3 }] } else { vec![] },
            ..Model::default()
        }
        .with_half_backlash(b)
    }
}

fn with_edge(model: &Model, edge: Edge) -> Model {
    let mut m = model.clone();
    match edge {
        Edge::Stiffness(a) => m.stiffness_ratio = a,
        Edge::Damping(c) => (m.stiffness_ratio, m.damping) = (0.0, c),
        Edge::Both(a, c) => (m.stiffness_ratio, m.damping) = (a, c),
        Edge::Ratio(eps, r) => m.mesh = MeshStiffness::Rectangular { contact_ratio: eps, stiffness_ratio: r },
        Edge::FarClearance(b) => m.back_clearance = b,
        Edge::FarStage(at) => m.stages.push(ContactStage { side: Side::Drive, at, stiffness: 3.0 }),
    }
    m
}

/// The largest difference of the exact flow from the integrator (rtol 1e-13) over `span` from
/// `start`, in d and d', each relative to the motion's own largest |d| and |d'|.
fn flow_gap(model: &Model, start: [f64; 2], span: f64) -> (f64, f64) {
    let exact = ExactFlow::new(model).unwrap();
    let tight = Tolerances { relative: 1e-13, absolute: 1e-16, ..Tolerances::default() };
    let integrator = Integrator::new(model, tight);
    let times: Vec<f64> = (0..=384).map(|i| span * i as f64 / 384.0).collect();
    let a = exact.run(0.0, start, span, &times, false).unwrap().samples;
    let b = integrator.run(0.0, start, span, &times, false).unwrap().samples;
    let size = |k: usize| b.iter().map(|z| z[k].abs()).fold(0.0, f64::max);
    let gap = |k: usize| a.iter().zip(&b).map(|(x, y)| (x[k] - y[k]).abs()).fold(0.0, f64::max) / size(k);
    (gap(0), gap(1))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0ed6_e5a1),
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_exact_flow_is_the_integrated_one_at_the_edges_of_its_ranges(
        model in usual(),
        edge in edges(),
        start in (-0.5..0.5f64, -0.5..0.5f64),
    ) {
        let model = with_edge(&model, edge);
        prop_assert!(model.validate().is_ok(), "{:?}", model.validate());
        let b = model.drive_clearance;
        let (gap_d, gap_v) = flow_gap(&model, [start.0 * b, start.1 * b], 12.0 * model.period());
        prop_assert!(gap_d < 1e-8 && gap_v < 1e-8, "{edge:?}: d {gap_d:e}, v {gap_v:e} for {model:?}");
    }
}

/// The cases, each against the integrator up to t = 20: alpha = 1e-20 froze d at 0
/// while v moved, 1e-16 was 2 % off; r = 1e25 froze d the same way (a response that then grows
/// without bound, the single contact's k(t) pumping it).
#[test]
fn a_tiny_stiffness_moves_d_as_free_flight_does() {
    let base = Model::default().with_half_backlash(5.0);
    for model in [
        Model { stiffness_ratio: 1e-20, ..base.clone() },
        Model { stiffness_ratio: 1e-16, ..base.clone() },
        Model {
            mesh: MeshStiffness::Rectangular { contact_ratio: 1.000001, stiffness_ratio: 1e25 },
            ..Model::default()
        },
    ] {
        let (gap_d, gap_v) = flow_gap(&model, [0.0, 0.0], 20.0);
        assert!(gap_d < 1e-9 && gap_v < 1e-9, "d {gap_d:e}, v {gap_v:e} for {model:?}");
    }
}

/// A breakpoint the motion never reaches changes neither the answer nor the check's verdict:
/// table1_b01 at w = 0.9 with Fp = 0.2 has A = 0.49300546 with b- = 2, and the same with b- =
/// 1e10 or a stage at 1e12 (it was 1.037 and 0.4906); Ritz keeps its own distance (it became
/// `orbit` at 16 % once the tolerances took the far clearance for their scale).
#[test]
fn a_breakpoint_never_reached_changes_nothing() {
    let base = backlash::preset::load("table1_b01", None).unwrap().model;
    let mut near = Model { omega: 0.9, back_clearance: 2.0, ..base };
    near.harmonics[0].amplitude = 0.2;
    let far = [
        Model { back_clearance: 1e10, ..near.clone() },
        Model { back_clearance: 1e12, ..near.clone() },
        Model { stages: vec![ContactStage { side: Side::Back, at: 1e12, stiffness: 2.0 }], ..near.clone() },
    ];
    let control = Control::new();
    for name in ["exact", "integration", "ritz"] {
        let method = methods::build_with(name, &[]).unwrap();
        let reference = method.steady(&near, &Start::default(), &control).unwrap();
        if name == "exact" {
            assert!((reference.amplitude - 0.49300546).abs() < 1e-8, "{}", reference.amplitude);
        }
        let distance = |s: &backlash::SteadyState| s.exact_check.as_ref().unwrap().distance.unwrap().largest();
        for model in &far {
            let s = method.steady(model, &Start::default(), &control).unwrap();
            assert!(
                (s.amplitude - reference.amplitude).abs() < 1e-9 * reference.amplitude,
                "{name}: {} for {model:?}",
                s.amplitude
            );
            let (a, b) = (distance(&s), distance(&reference));
            assert!((a - b).abs() <= 1e-6 + 1e-3 * b, "{name}: distance {a} against {b}");
        }
    }
}

/// A fast transmission error at every allowed mesh order, with a constant and a rectangular
/// k(t): the exact flow is the integrated one. At z = 40 a crossing was taken 0.007 early (the
/// root search crept an ulp a step on the gap's floor of rounding until its iterations ran
/// out), and d jumped by 0.02 while v stayed; at z = 1000 the steady state was `aperiodic`.
#[test]
fn a_fast_transmission_error_is_followed_at_every_mesh_order() {
    let base = backlash::preset::load("kahraman_singh", None).unwrap().model;
    for z in [1, 40, 100, backlash::model::MAX_MESH_ORDER] {
        for mesh in [MeshStiffness::Constant, MeshStiffness::Rectangular { contact_ratio: 1.6, stiffness_ratio: 1.5 }] {
            let model = Model { mesh_order: z, omega: 0.3, mesh: mesh.clone(), ..base.clone() };
            // Long enough at z = 40 to reach the crossing that went wrong (t = 464).
            let periods = if z <= 40 { 24.0 } else { 3.0 };
            let (gap_d, gap_v) = flow_gap(&model, [0.0, 0.0], periods * model.period());
            assert!(gap_d < 1e-8 && gap_v < 1e-8, "z = {z}, {mesh:?}: d {gap_d:e}, v {gap_v:e}");
        }
    }
}
