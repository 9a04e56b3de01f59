//! The command line as scripts use it.
#![cfg(feature = "cli")]

use std::process::Command;

fn backlash(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_backlash"))
        .args(args)
        .env("XDG_CONFIG_HOME", "/nonexistent-backlash-test")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn steady_json_has_the_documented_keys() {
    let (code, out, err) = backlash(&["steady", "--preset", "table1_b01", "--omega", "0.85", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "method",
        "omega",
        "period",
        "max",
        "min",
        "mean",
        "amplitude",
        "rms",
        "harmonics",
        "subharmonic_half",
        "floquet_multipliers",
        "stable",
        "final_state",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["method"], "exact");
    assert_eq!(v["period"], 1);
    assert_eq!(v["harmonics"].as_array().unwrap().len(), 10);
    assert!(v["harmonics"][0]["order"].is_number() && v["harmonics"][0]["phase"].is_number());
    assert_eq!(v["floquet_multipliers"].as_array().unwrap().len(), 2);
}

/// The lines of a CSV of `kind` after its format line, which must be this build's.
fn csv_table<'a>(out: &'a str, kind: &str) -> Vec<&'a str> {
    let mut lines = out.lines();
    let tag = backlash::format::DocumentKind::ALL.iter().find(|k| k.as_str() == kind).unwrap().tag();
    assert_eq!(lines.next(), Some(format!("# {tag}").as_str()), "{out}");
    lines.collect()
}

#[test]
fn time_at_gives_exactly_those_times() {
    let (code, out, err) =
        backlash(&["time", "--set", "b=0.1", "--omega", "0.9", "--at", "0,1.5,10", "--initial", "0.1,0"]);
    assert_eq!(code, 0, "{err}");
    let lines = csv_table(&out, "time");
    assert_eq!(lines[0], "t,d,v");
    assert_eq!(lines.len(), 4);
    assert!(lines[1].starts_with("0.0,0.1,0.0"), "{}", lines[1]);
    assert!(lines[2].starts_with("1.5,"));
}

#[test]
fn sweep_prints_one_row_per_frequency_and_direction() {
    let (code, out, err) = backlash(&["sweep", "--from", "0.5", "--to", "1.0", "--points", "6", "--direction", "both"]);
    assert_eq!(code, 0, "{err}");
    let lines = csv_table(&out, "sweep");
    assert_eq!(
        lines[0],
        "omega,direction,amplitude,max,min,mean,rms,h1,h2,h3,period,stable,stability,impacts_drive,impacts_back,clearance_fraction,impact_velocity_max,regime,closure,verdict,distance,d0,v0,residual_j,converged,u_amplitude,u_max,u_min"
    );
    // The exact method's rows are its own orbits, checked.
    assert!(lines[1..].iter().all(|l| l.split(',').nth(19) == Some("orbit")), "{out}");
    assert_eq!(lines.len(), 13);
    assert_eq!(lines.iter().filter(|l| l.contains(",down,")).count(), 6);
}

#[test]
fn bad_input_is_one_clear_line_and_non_zero() {
    for (args, needle) in [
        (vec!["steady", "--set", "K=-1"], "stiffness"),
        (vec!["steady", "--set", "bogus=1"], "unknown parameter `bogus`"),
        (vec!["steady", "--omega", "1.x"], "not a number"),
        (vec!["steady", "--preset", "nope"], "unknown preset `nope`"),
        (vec!["steady", "--method", "magic"], "invalid value 'magic' for '--method"),
        (vec!["steady", "--opt", "rtol=1e-9"], "valid: max_periods"),
        (vec!["steady", "--method", "integration", "--opt", "rtol=abc"], "not a number"),
        (vec!["sweep", "--points", "0"], "sweep points 0 must be from 1"),
        (vec!["time", "--harmonic", "x:1"], "--harmonic"),
        // Refused, never clamped: each names the value and what is allowed.
        (vec!["spectrum", "--up-to", "nan"], "--up-to NaN"),
        (vec!["spectrum", "--up-to", "-1"], "--up-to -1.0"),
        (vec!["bifurcation", "--from", "0.5", "--to", "1", "--periods", "0"], "--periods 0"),
        (vec!["bifurcation", "--from", "0.5", "--to", "1", "--points", "1000000"], "more than the 10^7 allowed"),
        (vec!["poincare", "--periods", "0"], "--periods 0"),
        (vec!["steady", "--method", "ritz", "--opt", "harmonics=1,,3"], "empty element"),
        (vec!["steady", "--all", "--grid", "0"], "grid 0: allowed 2 to 64"),
        (vec!["steady", "--all", "--grid", "100000"], "grid 100000: allowed 2 to 64"),
        (vec!["steady", "--method", "hbm", "--opt", "samples=16"], "H = 25: at least 4H+4 = 104"),
        (vec!["sweep", "--method", "hbm", "--opt", "samples=64", "--from", "0.5", "--to", "1"], "at least 4H+4"),
        (vec!["time", "--samples-per-period", "1"], "--samples-per-period 1: allowed 2 to 100000"),
        (vec!["time", "--samples-per-period", "100001"], "--samples-per-period 100001: allowed 2 to 100000"),
        (vec!["time", "--periods", "1e300"], "more than the 1e15 allowed"),
        (vec!["time", "--t-end", "nan"], "--t-end NaN"),
        (vec!["time", "--periods", "0"], "--periods 0.0"),
    ] {
        let (code, out, err) = backlash(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn presets_lists_every_built_in() {
    let (code, out, _) = backlash(&["presets"]);
    assert_eq!(code, 0);
    for name in ["table1_b1", "table1_b01", "free_play", "linear", "engine_i4"] {
        assert!(out.lines().any(|l| l.starts_with(name)), "{name} missing");
    }
}

#[test]
fn no_subcommand_without_a_terminal_points_to_render() {
    let (code, out, err) = backlash(&[]);
    assert_ne!(code, 0);
    assert!(out.is_empty());
    assert!(err.contains("needs a terminal") && err.contains("render"), "{err}");
}

#[test]
fn spectrum_lines_are_the_steady_harmonics() {
    let (code, out, err) = backlash(&["spectrum", "--preset", "table1_b01", "--omega", "0.7", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (_, steady, _) = backlash(&["steady", "--preset", "table1_b01", "--omega", "0.7"]);
    let steady: serde_json::Value = serde_json::from_str(&steady).unwrap();
    assert_eq!(s["format"], "backlash.spectrum/1");
    assert_eq!(s["columns"], serde_json::json!(["frequency", "order", "amplitude", "phase"]));
    let rows = s["rows"].as_array().unwrap();
    let at = |row: &serde_json::Value, i: usize| row[i].as_f64().unwrap();
    for k in 1..=3 {
        let row = rows.iter().find(|r| (at(r, 0) - 0.7 * k as f64).abs() < 1e-9).unwrap();
        let want = steady["harmonics"][k - 1]["amplitude"].as_f64().unwrap();
        assert!((at(row, 2) - want).abs() < 1e-12, "h{k}");
    }
}

/// A CSV line's fields, commas inside double quotes kept.
fn fields(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(String::new()),
            _ => out.last_mut().unwrap().push(c),
        }
    }
    out
}

#[test]
fn compare_prints_every_method_as_a_table_json_or_csv() {
    let base = ["compare", "--preset", "table1_b01", "--omega", "0.7"];
    let (code, table, err) = backlash(&base);
    assert_eq!(code, 0, "{err}");
    for name in ["exact", "integration", "perturbation", "ritz", "hbm"] {
        assert!(table.lines().any(|l| l.starts_with(name)), "{name} missing:\n{table}");
    }
    let (code, json, err) = backlash(&[&base[..], &["--format", "json"]].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rows = v["methods"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    let exact = rows.iter().find(|r| r["method"] == "exact").unwrap();
    assert_eq!(exact["difference"]["amplitude"], 0.0);
    let (code, csv, err) = backlash(&[&base[..], &["--format", "csv"]].concat());
    assert_eq!(code, 0, "{err}");
    let lines = csv_table(&csv, "compare");
    assert!(lines[0].starts_with("method,omega,period,amplitude"), "{}", lines[0]);
    assert_eq!(lines.len(), 6);
    let columns = fields(lines[0]).len();
    assert!(lines.iter().all(|l| fields(l).len() == columns), "{csv}");
    // The CSV and JSON agree on the numbers.
    let hbm_csv: Vec<String> = fields(lines.iter().find(|l| l.starts_with("hbm,")).unwrap());
    let hbm = rows.iter().find(|r| r["method"] == "hbm").unwrap();
    assert_eq!(hbm_csv[3].parse::<f64>().unwrap(), hbm["steady"]["amplitude"].as_f64().unwrap());
}

#[test]
fn every_printing_command_takes_output() {
    let dir = std::env::temp_dir().join(format!("backlash-cli-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases: Vec<(&str, Vec<&str>)> = vec![
        ("time.csv", vec!["time", "--periods", "2"]),
        ("steady.json", vec!["steady"]),
        ("spectrum.csv", vec!["spectrum"]),
        ("sweep.csv", vec!["sweep", "--from", "0.5", "--to", "0.6", "--points", "3"]),
        ("compare.txt", vec!["compare"]),
        ("poincare.csv", vec!["poincare", "--periods", "3", "--transient", "10"]),
        ("bifurcation.csv", vec!["bifurcation", "--from", "0.5", "--to", "0.6", "--points", "3", "--periods", "2"]),
        ("presets.txt", vec!["presets"]),
        ("methods.txt", vec!["methods"]),
        ("render.txt", vec!["render", "--size", "80x24"]),
    ];
    for (file, mut args) in cases {
        let path = dir.join(file);
        let path_text = path.display().to_string();
        args.extend(["--output", path_text.as_str()]);
        let (code, out, err) = backlash(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed to stdout");
        let written = std::fs::read_to_string(&path).unwrap();
        assert!(written.lines().count() >= 2, "{args:?}: {written}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn poincare_points_of_a_period_one_orbit_repeat() {
    let (code, out, err) =
        backlash(&["poincare", "--preset", "table1_b01", "--omega", "0.7", "--periods", "4", "--transient", "400"]);
    assert_eq!(code, 0, "{err}");
    let lines = csv_table(&out, "poincare");
    assert_eq!(lines[0], "n,d,v");
    assert_eq!(lines.len(), 5);
    let d: Vec<f64> = lines[1..].iter().map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert!(d.windows(2).all(|w| (w[0] - w[1]).abs() < 1e-9), "{d:?}");
    // Only the exact solver is offered, and the help says so: nothing it lists is refused.
    let (code, _, err) = backlash(&["poincare", "--method", "ritz"]);
    assert_ne!(code, 0);
    assert!(err.contains("possible values: exact"), "{err}");
    let (_, help, _) = backlash(&["poincare", "--help"]);
    assert!(help.contains("[possible values: exact]") && !help.contains("ritz"), "{help}");
}

#[test]
fn bifurcation_prints_samples_per_frequency_and_direction() {
    let (code, out, err) = backlash(&[
        "bifurcation",
        "--preset",
        "table1_b01",
        "--from",
        "0.29",
        "--to",
        "0.33",
        "--points",
        "3",
        "--periods",
        "4",
        "--transient",
        "300",
        "--direction",
        "up",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["format"], "backlash.bifurcation/1");
    assert_eq!(v["columns"], serde_json::json!(["omega", "direction", "d", "v"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 12);
    assert!(rows.iter().all(|r| r[1] == "up"));
    // At w = 0.31 the response has period 2: the samples alternate between two points.
    let mid: Vec<&serde_json::Value> = rows.iter().filter(|r| (r[0].as_f64().unwrap() - 0.31).abs() < 1e-12).collect();
    assert_eq!(mid.len(), 4);
    let d = |i: usize| mid[i][2].as_f64().unwrap();
    assert!((d(0) - d(2)).abs() < 1e-8 && (d(0) - d(1)).abs() > 1e-4, "{mid:?}");
}

#[test]
fn methods_lists_every_setting_with_its_range() {
    let (code, out, err) = backlash(&["methods"]);
    assert_eq!(code, 0, "{err}");
    for name in ["exact", "integration", "perturbation", "ritz", "hbm"] {
        assert!(out.lines().any(|l| l.starts_with(&format!("{name} - "))), "{name} missing");
    }
    assert!(out.contains("--opt force=exact (one of exact, poly1, poly3, poly5;"), "{out}");
    assert!(out.contains("--opt harmonics=25 (an integer from 1 to 1024;"), "{out}");
}

/// Runs `args` and checks the one-line refusal names `needle` and is not clap's complaint
/// about an option it did not expect.
fn refused(args: &[&str], needle: &str) -> String {
    let (code, out, err) = backlash(args);
    assert_ne!(code, 0, "{args:?}");
    assert!(out.is_empty(), "{args:?}: {out}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("unexpected argument") && !err.contains("panicked"), "{args:?}: {err}");
    err
}

#[test]
fn negative_numbers_are_values() {
    let (code, out, err) = backlash(&["time", "--initial", "-0.1,0", "--at", "0,1"]);
    assert_eq!(code, 0, "{err}");
    assert!(csv_table(&out, "time")[1].starts_with("0.0,-0.1,0.0"), "{out}");
    refused(&["time", "--initial", "-0.1"], "--initial `-0.1`: expected D,V");
    refused(&["steady", "--omega", "-1"], "parameter `omega` = -1.0 is out of range");
    refused(&["time", "--at", "-1"], "--at -1.0: times must be finite and >= 0");
    refused(&["sweep", "--from", "-1", "--to", "1"], "sweep range -1.0..1.0");
    refused(&["bifurcation", "--from", "-1", "--to", "1"], "sweep range -1.0..1.0");
    refused(&["time", "--harmonic", "-1:0.5:0"], "order `-1` is not a positive integer");
    refused(&["time", "--periods", "-2"], "--periods -2.0: the end time must be finite and > 0");
    refused(&["sweep", "--from", "0.5", "--to", "1", "--points", "-3"], "--points");
}

#[test]
fn messages_read_well() {
    // The value as typed, not a 330-digit decimal.
    let err = refused(&["steady", "--set", "C=-1e-300"], "parameter `damping` = -1e-300 is out of range");
    assert!(err.len() < 120, "{err}");
    let dir = std::env::temp_dir().join(format!("backlash-cli-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let folder = format!("{}/", dir.display());
    refused(&["time", "--periods", "1", "--output", &folder], "names a folder, not a file");
    refused(&["time", "--periods", "1", "--output", &dir.display().to_string()], "it is a folder");
    let file = dir.join("plain");
    std::fs::write(&file, "x").unwrap();
    refused(&["time", "--periods", "1", "--output", &format!("{}/out.csv", file.display())], "is not a folder");
    if std::path::Path::new("/proc/version").exists() {
        refused(&["time", "--periods", "1", "--output", "/proc/version"], "/proc/version: the file is read-only");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn time_json_is_row_wise_and_agrees_with_csv() {
    let args = ["time", "--preset", "table1_b01", "--periods", "2", "--samples-per-period", "8"];
    let (code, json, err) = backlash(&[&args[..], &["--format", "json"]].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["method"], "exact");
    assert_eq!(v["columns"], serde_json::json!(["t", "d", "v"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 17);
    let (code, csv, err) = backlash(&args);
    assert_eq!(code, 0, "{err}");
    for (line, row) in csv_table(&csv, "time").iter().skip(1).zip(rows) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let json: Vec<f64> = row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(cells, json);
    }
    // --at goes the same way, sorted.
    let (code, json, err) = backlash(&["time", "--at", "3,1", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["rows"][0][0], 1.0);
    assert_eq!(v["rows"][1][0], 3.0);
}

#[test]
fn hbm_samples_are_rounded_up_to_a_power_of_two_and_reported() {
    for (asked, used) in [("0", 256), ("104", 128), ("200", 256)] {
        let (code, out, err) =
            backlash(&["steady", "--method", "hbm", "--opt", &format!("samples={asked}"), "--format", "json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["details"]["samples"], used, "samples={asked}");
    }
}

#[test]
fn long_commands_print_nothing_extra_without_a_terminal() {
    for args in [
        vec!["sweep", "--from", "0.5", "--to", "1.0", "--points", "6"],
        vec!["steady", "--all", "--grid", "3"],
        vec!["compare"],
        vec!["bifurcation", "--from", "0.5", "--to", "0.6", "--points", "3", "--periods", "2"],
    ] {
        let (code, out, err) = backlash(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(!out.is_empty());
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

#[test]
fn a_presets_initial_state_starts_every_command() {
    let dir = std::env::temp_dir().join(format!("backlash-cli-initial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let preset = dir.join("held.toml");
    let base = include_str!("../presets/table1_b01.toml");
    std::fs::write(&preset, format!("{base}\n[initial]\nd = 0.5\nv = -0.25\n")).unwrap();
    let path = preset.display().to_string();
    let (code, out, err) = backlash(&["time", "--preset", &path, "--at", "0"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(csv_table(&out, "time")[1], "0.0,0.5,-0.25");
    // --initial wins over the preset's.
    let (code, out, err) = backlash(&["time", "--preset", &path, "--at", "0", "--initial", "0.1,0"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(csv_table(&out, "time")[1], "0.0,0.1,0.0");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 30's small inconsistencies: a repeated --opt, a reversed range or one beyond the
/// frequencies a model takes, and an empty --output are refused in one line, never resolved
/// silently.
#[test]
fn repeated_options_reversed_ranges_and_empty_names_are_refused() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["sweep", "--preset", "table1_b01", "--method", "hbm", "--from", "0.6", "--to", "1e300"],
            "each end a frequency",
        ),
        (&["steady", "--preset", "table1_b01", "--opt", "max_periods=100", "--opt", "max_periods=200"], "twice"),
        (
            &[
                "branch",
                "--preset",
                "table1_b01",
                "--param",
                "omega=0.6:1.1",
                "--opt",
                "step=0.01",
                "--opt",
                "step=0.02",
            ],
            "twice",
        ),
        (&["sweep", "--preset", "table1_b01", "--from", "1", "--to", "0.5", "--points", "5"], "from must be below to"),
        (&["steady", "--preset", "table1_b01", "--output", ""], "empty name"),
    ];
    for (args, said) in cases {
        let (code, out, err) = backlash(args);
        assert_ne!(code, 0, "{args:?} was accepted: {out}");
        assert!(err.contains(said) && err.trim().lines().count() == 1, "{args:?}: {err}");
    }
}

/// A continuation's points at most are its command's own flag, and a refusal names that flag.
#[test]
fn the_points_refusals_name_the_commands_own_flag() {
    let boundary =
        ["boundary", "--preset", "table1_b01", "--event", "fold", "--x", "omega=0.6:1.1", "--y", "Fm=0:0.04"];
    refused(&[&boundary[..], &["--opt", "max_points=50"]].concat(), "the points are --points here");
    refused(&[&boundary[..], &["--points", "1"]].concat(), "--points 1: allowed 2 to");
    let branch = ["branch", "--preset", "table1_b01", "--param", "omega=0.6:1.1"];
    refused(&[&branch[..], &["--opt", "max_points=50"]].concat(), "the points are --max-points here");
    refused(&[&branch[..], &["--max-points", "1"]].concat(), "--max-points 1: allowed 2 to");
}

/// Issue 30: a harmonic's phase may be left out (0) and a stage's stiffness may not, and both
/// the help and the refusal say so.
#[test]
fn the_help_says_which_numbers_of_a_term_may_be_left_out() {
    let (code, out, _) = backlash(&["steady", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("--harmonic <J:AMP[:PHASE]>") && out.contains("0 where left out"), "{out}");
    assert!(out.contains("--stage <SIDE:AT:STIFFNESS>") && out.contains("all three are needed"), "{out}");
    let (code, _, err) = backlash(&["steady", "--preset", "table1_b01", "--harmonic", "1:0.03"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = backlash(&["steady", "--preset", "table1_b01", "--stage", "drive:0.2"]);
    assert_ne!(code, 0);
    assert!(err.contains("a stage's stiffness has no default"), "{err}");
}
