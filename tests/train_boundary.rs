//! A gear train's threshold curves: every point of a Neimark-Sacker curve and of a grazing
//! curve of chain_unilateral is checked on the train's integrated flow (which shares no
//! arithmetic with the exact flow the curves are traced on): the orbit closes, and a complex
//! pair of its multipliers lies on the unit circle, or its largest u touches the wall.

use backlash::arclength::ContinuationSettings;
use backlash::control::Control;
use backlash::flow::Flow;
use backlash::integrator::Tolerances;
use backlash::orbit::integrated::IntegratedFlow;
use backlash::space::Space;
use backlash::train::boundary::{boundary, TrainBoundary, TrainRange};
use backlash::train::branch::TrainEventKind;
use backlash::train::file::{self, TrainPreset};
use nalgebra::DVector;

fn preset() -> TrainPreset {
    file::find("chain_unilateral", None).unwrap().unwrap()
}

fn window(event: TrainEventKind, x: (f64, f64), y: (f64, f64)) -> TrainBoundary {
    let x = TrainRange { key: "omega".into(), from: x.0, to: x.1 };
    let y = TrainRange { key: "harmonic.1.amplitude.2".into(), from: y.0, to: y.1 };
    let settings = ContinuationSettings { max_points: 400, ..ContinuationSettings::default() };
    boundary(&preset(), (event, None), &x, &y, None, &settings, &Control::new()).unwrap()
}

/// The integrated flow of the preset at (omega, F) over one period from `state`: the end and
/// the monodromy, and the largest u1 sampled at 4000 points.
fn integrated(omega: f64, force: f64, state: &[f64]) -> (f64, Vec<[f64; 2]>, f64) {
    let mut p = preset();
    p.set("omega", omega).unwrap();
    p.set("harmonic.1.amplitude.2", force).unwrap();
    let train = &p.train;
    let units = train.units();
    let tolerances = Tolerances { relative: 1e-12, absolute: 1e-14, ..Tolerances::default() };
    let flow = IntegratedFlow::new(&train.system(), tolerances, units.clone(), train.fastest_frequency()).unwrap();
    let z = DVector::from_column_slice(state);
    // The last sample the period itself (period * 4000 / 4000 may round past the run).
    let times: Vec<f64> =
        (0..=4000).map(|i| if i == 4000 { train.period() } else { train.period() * i as f64 / 4000.0 }).collect();
    let run = flow.run(0.0, z.clone(), train.period(), &times, true).unwrap();
    let closure = (&run.end - &z).component_div(&units).amax();
    let top = run.samples.iter().map(|s| train.gap(0, s).0).fold(f64::NEG_INFINITY, f64::max);
    (closure, DVector::<f64>::eigenvalues(&run.jacobian.unwrap()), top)
}

#[test]
fn every_point_of_a_neimark_sacker_curve_has_a_complex_pair_on_the_unit_circle() {
    let found = window(TrainEventKind::NeimarkSacker, (0.6, 0.64), (0.095, 0.105));
    assert_eq!(
        found.curves.len(),
        1,
        "one curve crosses the window: {:?}",
        found.curves.iter().map(|c| &c.ends).collect::<Vec<_>>()
    );
    let curve = &found.curves[0];
    assert_eq!(curve.ends, ["window".to_string(), "window".to_string()]);
    let (first, last) = (&curve.points[0], curve.points.last().unwrap());
    assert!(first.y.min(last.y) == 0.095 && first.y.max(last.y) == 0.105, "from edge to edge: {first:?} {last:?}");
    for p in &curve.points {
        let (closure, multipliers, _) = integrated(p.x, p.y, &p.state);
        assert!(closure < 1e-8, "({}, {}): the orbit does not close ({closure:e})", p.x, p.y);
        let pair = multipliers.iter().filter(|m| m[1] > 1e-6).map(|m| m[0].hypot(m[1])).fold(0.0, f64::max);
        assert!((pair - 1.0).abs() < 1e-9, "({}, {}): the complex pair's modulus is {pair}", p.x, p.y);
    }
    // Stronger forcing moves it to lower w (the curve is not flat: a test of its slope).
    let slope = (last.x - first.x) / (last.y - first.y);
    assert!(slope.abs() > 1e-3, "slope {slope}");
}

#[test]
fn every_point_of_a_grazing_curve_touches_the_wall() {
    let found = window(TrainEventKind::GrazingDrive, (0.65, 0.68), (0.095, 0.105));
    assert_eq!(found.clearance, Some(1));
    assert!(!found.curves.is_empty());
    for curve in &found.curves {
        for p in &curve.points {
            let (closure, _, top) = integrated(p.x, p.y, &p.state);
            assert!(closure < 1e-8, "({}, {}): the orbit does not close ({closure:e})", p.x, p.y);
            // The wall is at u1 = 1; 4000 samples a period see the top to about 3e-7.
            assert!(top <= 1.0 + 1e-9 && top > 1.0 - 1e-6, "({}, {}): the largest u1 is {top}", p.x, p.y);
        }
    }
}

#[test]
fn a_boundary_that_means_nothing_is_refused() {
    let settings = ContinuationSettings::default();
    let control = Control::new();
    let axis = |key: &str, from: f64, to: f64| TrainRange { key: key.into(), from, to };
    let p = preset();
    let (x, y) = (axis("omega", 0.6, 0.64), axis("harmonic.1.amplitude.2", 0.09, 0.1));
    for (event, x, y, words) in [
        ((TrainEventKind::Fold, None), &x, &x, "two keys"),
        ((TrainEventKind::Fold, Some(1)), &x, &y, "not of a clearance"),
        ((TrainEventKind::GrazingDrive, Some(2)), &x, &y, "clearances 1 to 1"),
        ((TrainEventKind::Fold, None), &axis("omega", 0.6, 0.6), &y, "two different finite ends"),
        ((TrainEventKind::Fold, None), &x, &axis("mass.3.3", 0.1, 0.2), "mass.3.3"),
    ] {
        let error = boundary(&p, event, x, y, None, &settings, &control).unwrap_err().to_string();
        assert!(error.contains(words), "{error}");
    }
    let cancelled = Control::new();
    cancelled.cancel();
    assert!(boundary(&p, (TrainEventKind::Fold, None), &x, &y, None, &settings, &cancelled)
        .unwrap_err()
        .is_cancelled());
}
