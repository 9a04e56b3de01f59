//! The command line as scripts use it.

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

#[test]
fn time_at_gives_exactly_those_times() {
    let (code, out, err) =
        backlash(&["time", "--set", "b=0.1", "--omega", "0.9", "--at", "0,1.5,10", "--initial", "0.1,0"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "t,d,v");
    assert_eq!(lines.len(), 4);
    assert!(lines[1].starts_with("0.0,0.1,0.0"), "{}", lines[1]);
    assert!(lines[2].starts_with("1.5,"));
}

#[test]
fn sweep_prints_one_row_per_frequency_and_direction() {
    let (code, out, err) = backlash(&["sweep", "--from", "0.5", "--to", "1.0", "--points", "6", "--direction", "both"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "omega,direction,amplitude,max,min,mean,rms,h1,h2,h3,period,stable");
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
        (vec!["steady", "--method", "magic"], "unknown method `magic`"),
        (vec!["steady", "--opt", "rtol=1e-9"], "valid: max_periods"),
        (vec!["steady", "--method", "integration", "--opt", "rtol=abc"], "not a number"),
        (vec!["sweep", "--from", "0.5"], "--to"),
        (vec!["time", "--harmonic", "x:1"], "--harmonic"),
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
    let freq = s["frequency"].as_array().unwrap();
    let amp = s["amplitude"].as_array().unwrap();
    for k in 1..=3 {
        let i = freq.iter().position(|f| (f.as_f64().unwrap() - 0.7 * k as f64).abs() < 1e-9).unwrap();
        let want = steady["harmonics"][k - 1]["amplitude"].as_f64().unwrap();
        assert!((amp[i].as_f64().unwrap() - want).abs() < 1e-12, "h{k}");
    }
}
