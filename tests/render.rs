//! `backlash render` draws any screen headless: it takes every model flag the other commands
//! take (`--set`, `--omega`, `--harmonic`, `--stage`, `--mesh-harmonic`, `--te-harmonic`), the
//! method's `--opt`, and a preset's `[initial]` state.

use std::process::Command;

fn render(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_backlash"))
        .arg("render")
        .args(args)
        .env("XDG_CONFIG_HOME", "/nonexistent-backlash-test")
        .env("HOME", "/nonexistent-backlash-test")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The parameter row of `name` in the frame.
fn row<'a>(text: &'a str, name: &str) -> &'a str {
    text.lines().find(|l| l.contains(name)).unwrap_or_else(|| panic!("no row {name}:\n{text}"))
}

#[test]
fn render_takes_every_model_flag_and_opt() {
    let (code, text, err) = render(&[
        "--preset",
        "table1_b01",
        "--set",
        "damping=0.07",
        "--omega",
        "0.9",
        "--harmonic",
        "1:0.03:0",
        "--harmonic",
        "2:0.01:0",
        "--stage",
        "drive:0.3:2",
        "--te-harmonic",
        "1:0.01:0",
        "--mesh-harmonic",
        "1:0.1:0",
        "--method",
        "integration",
        "--opt",
        "rtol=1e-7",
        "--size",
        "120x60",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(row(&text, "damping").contains("0.07"), "{text}");
    assert!(row(&text, "frequency").contains("0.9"), "{text}");
    assert!(text.contains("2ω amplitude"), "the second harmonic:\n{text}");
    assert!(row(&text, "rtol").contains("1e-7"), "--opt reaches the method:\n{text}");
    assert!(text.contains("Parameters · Time integration"), "{text}");
    // Bad flags are refused as the other commands refuse them.
    let (code, _, err) = render(&["--set", "damping=-1"]);
    assert_ne!(code, 0);
    assert!(err.contains("damping"), "{err}");
    let (code, _, err) = render(&["--opt", "bogus=1"]);
    assert_ne!(code, 0);
    assert!(err.contains("bogus"), "{err}");
}

#[test]
fn a_presets_initial_state_is_where_render_starts() {
    let dir = std::env::temp_dir().join(format!("backlash-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("started.toml");
    let text = include_str!("../presets/table1_b01.toml").to_string() + "\n[initial]\nd = 0.05\nv = -0.1\n";
    std::fs::write(&path, text).unwrap();
    let (code, frame, err) = render(&["--preset", path.to_str().unwrap(), "--size", "120x40"]);
    assert_eq!(code, 0, "{err}");
    assert!(frame.contains("from (0.05, -0.1)"), "{frame}");
    // --initial still wins.
    let (code, frame, err) = render(&["--preset", path.to_str().unwrap(), "--initial", "0,0", "--size", "120x40"]);
    assert_eq!(code, 0, "{err}");
    assert!(frame.contains("from rest"), "{frame}");
    std::fs::remove_dir_all(&dir).unwrap();
}
