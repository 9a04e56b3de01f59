//! Gear trains on the command line: the commands that take them answer as the library does,
//! and the others refuse them in one line.
#![cfg(feature = "cli")]

use crate::common;

use backlash::control::Control;
use backlash::train::steady::TrainSolver;
use backlash::train::{file, steady};

#[test]
fn steady_on_a_train_preset_writes_what_the_library_finds() {
    let (code, json, err) = common::run_with_threads(&["steady", "--preset", "shafted_pair", "--format", "json"], "1");
    assert_eq!(code, 0, "{err}");
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    let preset = file::find("shafted_pair", None).unwrap().unwrap();
    let found = steady::steady(&preset.train, None, false, &TrainSolver::default(), &Control::new()).unwrap();
    assert_eq!(value["period"], serde_json::json!(found.period));
    assert_eq!(value["clearances"][0]["max"].as_f64().unwrap(), found.clearances[0].max);
    assert_eq!(value["coordinates"].as_array().unwrap().len(), 3);
    assert_eq!(value["floquet_multipliers"].as_array().unwrap().len(), 6);
    // --set reaches the builder's keys, and the gear's torque changes the answer.
    let (code, json, err) = common::run_with_threads(
        &["steady", "--preset", "shafted_pair", "--set", "gear.motor.harmonic.1.amplitude=0.01", "--format", "json"],
        "1",
    );
    assert_eq!(code, 0, "{err}");
    let smaller: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(smaller["amplitude"].as_f64().unwrap() < value["amplitude"].as_f64().unwrap());
}

#[test]
fn integration_on_a_train_is_checked_against_the_exact_flow() {
    let args = ["steady", "--preset", "idler_train", "--method", "integration", "--format", "json"];
    let (code, json, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(value["method"], "integration");
    assert_eq!(value["exact_check"]["verdict"], "orbit", "{json}");
    assert_eq!(value["exact_check"]["distance"].as_array().unwrap().len(), 2);
    let (code, exact, err) = common::run_with_threads(&["steady", "--preset", "idler_train", "--format", "json"], "1");
    assert_eq!(code, 0, "{err}");
    let exact: serde_json::Value = serde_json::from_str(&exact).unwrap();
    assert!(exact.get("exact_check").is_none(), "the exact answer carries no check of itself");
    let (a, b) = (value["amplitude"].as_f64().unwrap(), exact["amplitude"].as_f64().unwrap());
    assert!((a - b).abs() < 1e-8 * b, "{a} against {b}");
    // --opt reaches the integrator's tolerances, in their ranges.
    let (code, _, err) = common::run_with_threads(
        &["steady", "--preset", "idler_train", "--method", "integration", "--opt", "rtol=1"],
        "1",
    );
    assert_ne!(code, 0);
    assert!(err.contains("rtol"), "{err}");
    let args = ["time", "--preset", "idler_train", "--method", "integration", "--periods", "2", "--format", "csv"];
    let (code, csv, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    assert!(csv.starts_with("# backlash.train_time/"), "{csv}");
}

#[test]
fn a_trains_threshold_curves_are_written_and_drawn() {
    let folder = common::Folder::new("train-boundary");
    let (svg, csv) = (folder.path("ns.svg"), folder.path("ns.csv"));
    let args = [
        "boundary",
        "--preset",
        "chain_unilateral",
        "--event",
        "neimark_sacker",
        "--x",
        "omega=0.6:0.64",
        "--y",
        "harmonic.1.amplitude.2=0.098:0.102",
        "--plot",
        &svg,
        "--output",
        &csv,
    ];
    let (code, _, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.contains("# event: neimark_sacker") && text.contains("# curve 1: ends window and window"), "{text}");
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(figure.contains("Neimark-Sacker (1 curve)"), "the legend names the curves");
}

#[test]
fn train_show_prints_the_assembled_matrices() {
    let (code, text, err) = common::run_with_threads(&["train", "show", "idler_train"], "1");
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("coordinates: mesh driver-idler, mesh idler-driven"), "{text}");
    assert!(text.contains("kinematic matrix B") && text.contains("[1.0, -0.7, 0.0]"), "{text}");
    let (code, _, err) = common::run_with_threads(&["train", "show", "table1_b01"], "1");
    assert_ne!(code, 0, "{err}");
    assert!(err.contains("is not a gear train preset"), "{err}");
}

#[test]
fn what_cannot_take_a_train_says_so_in_one_line() {
    for (args, words) in [
        (&["map", "--preset", "idler_train", "--measure", "u1_h1", "--y", "omega=1:2:3"][..], "set the same scalar"),
        (
            &["map", "--preset", "idler_train", "--measure", "u1_h1", "--y", "mesh.1.damping=0:1:3"][..],
            "`u1_h1` of a train",
        ),
        (&["compare", "--preset", "idler_train", "--from", "1", "--initial", "0,0,0,0"][..], "start from rest"),
        (&["compare", "--preset", "idler_train", "--plot", "x.svg"][..], "a train's comparison at one w is a table"),
        (&["time", "--preset", "idler_train", "--method", "hbm"][..], "take --method exact or integration here"),
        (
            &["steady", "--preset", "idler_train", "--method", "hbm", "--opt", "step=0.1"][..],
            "continued point by point",
        ),
        (
            &["steady", "--preset", "idler_train", "--method", "hbm", "--opt", "foo=1"][..],
            "unknown setting of `hbm`; a train's takes harmonics, nu, samples, tolerance, check_tolerance",
        ),
        (&["steady", "--preset", "idler_train", "--method", "hbm", "--opt", "samples=8"][..], "too few for harmonics"),
        (&["spectrum", "--preset", "idler_train", "--up-to", "0"][..], "positive finite multiple of w"),
        (&["poincare", "--preset", "idler_train", "--periods", "0"][..], "at least 1 Poincare point"),
        (
            &[
                "boundary",
                "--preset",
                "idler_train",
                "--event",
                "stage_boundary",
                "--x",
                "omega=1:2",
                "--y",
                "omega=0:1",
            ][..],
            "a train's events are fold, period_doubling, neimark_sacker, grazing_drive, grazing_back",
        ),
        (
            &[
                "boundary",
                "--preset",
                "idler_train",
                "--event",
                "grazing_back:3",
                "--x",
                "omega=1:2",
                "--y",
                "mesh.1.damping=0:0.1",
            ][..],
            "clearances 1 to 2",
        ),
        (
            &[
                "boundary",
                "--preset",
                "idler_train",
                "--event",
                "grazing_back:1",
                "--clearance",
                "2",
                "--x",
                "omega=1:2",
                "--y",
                "omega=0:1",
            ][..],
            "two clearances",
        ),
        (&["branch", "--preset", "idler_train", "--param", "omega"][..], "KEY=FROM:TO"),
        (&["steady", "--preset", "idler_train", "--method", "ritz"][..], "solved by exact, integration or hbm"),
        (&["steady", "--preset", "idler_train", "--clearance", "3"][..], "clearances 1 to 2"),
        (&["steady", "--preset", "idler_train", "--set", "mass.1.1=2"][..], "unknown key"),
        (&["steady", "--preset", "chain_unilateral", "--initial", "0,0"][..], "takes 4 numbers"),
        (&["steady", "--preset", "table1_b01", "--clearance", "1"][..], "only a gear train"),
    ] {
        let (code, out, err) = common::run_with_threads(args, "1");
        assert_ne!(code, 0, "{args:?}: {out}");
        assert!(err.contains(words) && err.trim().lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn render_prints_a_trains_view() {
    // A train file of its own with a short sweep (the preset's 200 points take seconds).
    let folder = common::Folder::new("render-train");
    let path = folder.0.join("short_chain.toml");
    let text = include_str!("../presets/chain_unilateral.toml")
        .replace("name = \"chain_unilateral\"", "name = \"short_chain\"")
        .replace("from = 0.5\nto = 1.2\npoints = 200", "from = 0.8\nto = 1.0\npoints = 5");
    std::fs::write(&path, text).unwrap();
    let file = path.display().to_string();
    let args = ["render", "--preset", &file, "--size", "100x30", "--set", "omega=0.7"];
    let (code, text, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("gear train") && text.contains("short_chain"), "{text}");
    assert!(text.contains("ω 0.7"), "--set reaches the view: {text}");
    assert!(
        text.contains("u1 no impact") && (text.contains("A1 · ω outside") || text.contains("ω = 0.7 outside")),
        "{text}"
    );
    let (code, text, err) = common::run_with_threads(&["render", "--preset", "idler_train", "--view", "gear"], "1");
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("u2 mesh idler-driven"), "{text}");
    // The compare view on the short chain: every method over its five points.
    let (code, text, err) = common::run_with_threads(&["render", "--preset", &file, "--view", "compare"], "1");
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("All methods at ω") && text.contains("integration"), "{text}");
    // The attractor finder's popup on the short chain.
    let (code, text, err) = common::run_with_threads(&["render", "--preset", &file, "--view", "attractors"], "1");
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("Attractors") && text.contains("share"), "{text}");
    let (code, _, err) = common::run_with_threads(&["render", "--preset", "idler_train", "--method", "hbm"], "1");
    assert_ne!(code, 0);
    assert!(err.contains("exactly"), "{err}");
}

#[test]
fn a_trains_branch_and_sweep_are_drawn() {
    let folder = common::Folder::new("train-figures");
    let (svg, csv) = (folder.path("branch.svg"), folder.path("branch.csv"));
    let args =
        ["branch", "--preset", "chain_unilateral", "--param", "omega=0.64:0.6", "--plot", &svg, "--output", &csv];
    let (code, _, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).expect("well-formed SVG");
    assert!(text.contains("Neimark-Sacker (1)") && text.contains("exact branch, stable"), "the legend");
    assert!(std::fs::read_to_string(&csv).unwrap().contains("# neimark_sacker,"));
    let svg = folder.path("sweep.svg");
    let args = [
        "sweep",
        "--preset",
        "idler_train",
        "--from",
        "1",
        "--to",
        "2",
        "--points",
        "5",
        "--clearance",
        "2",
        "--plot",
        &svg,
    ];
    let (code, _, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("sweep up") && text.contains("of u2"), "the legend and axis");
    assert!(text.contains("(exact)"), "the method in the title");
    // Every method's sweep over a range, each named with its missed and extra.
    let svg = folder.path("compare.svg");
    let args = ["compare", "--preset", "idler_train", "--from", "1", "--to", "1.2", "--points", "3", "--plot", &svg];
    let (code, _, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("hbm (missed") && text.contains("integration (missed"), "the legend");
    assert!(text.contains("no train: perturbation, ritz"), "the title");
    // The time response's figure: every clearance's u(t), and the rows beside it.
    let (svg, csv) = (folder.path("time.svg"), folder.path("time.csv"));
    let args = ["time", "--preset", "idler_train", "--periods", "2", "--plot", &svg, "--output", &csv];
    let (code, _, err) = common::run_with_threads(&args, "1");
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("u1(t)") && text.contains("u2(t)"), "both clearances in the legend");
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(rows.starts_with("# backlash.train_time/1\nt,q1,q2,v1,v2,u1,u2\n") && rows.lines().count() > 60, "{rows}");
}
