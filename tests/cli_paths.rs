//! Where outputs go and what is said on the way: --output and --plot never the same file, a
//! missing folder refused as the shell does (before any work, and a figure that cannot be
//! written leaves the data file), a missing preset file called missing, a spectrum cut at what
//! its samples resolve said so.
#![cfg(feature = "cli")]

use crate::common;

use common::{run_with_threads, Folder};

fn run(args: &[&str]) -> (i32, String, String) {
    run_with_threads(args, "1")
}

#[test]
fn output_and_plot_on_one_file_are_refused() {
    let dir = Folder::new("paths-same");
    let same = dir.path("fig.svg");
    let dotted = format!("{}/./fig.svg", dir.0.display());
    for (output, plot) in [(&same, &same), (&same, &dotted)] {
        let (code, out, err) = run(&["spectrum", "--output", output, "--plot", plot]);
        assert_ne!(code, 0);
        assert!(out.is_empty() && err.contains("name the same file"), "{err}");
        assert!(!std::path::Path::new(&same).exists());
    }
    // A link to the data file is the same file too.
    let data = dir.path("data.csv");
    std::fs::write(&data, "old").unwrap();
    let link = dir.path("link.svg");
    std::os::unix::fs::symlink(&data, &link).unwrap();
    let (code, _, err) = run(&["sweep", "--points", "3", "--output", &data, "--plot", &link]);
    assert!(code != 0 && err.contains("name the same file"), "{err}");
    assert_eq!(std::fs::read_to_string(&data).unwrap(), "old");
}

#[test]
fn a_missing_folder_is_refused_and_the_help_says_so() {
    let dir = Folder::new("paths-folder");
    let inside = dir.path("nodir/out.json");
    let (code, out, err) = run(&["steady", "--output", &inside]);
    assert_ne!(code, 0);
    assert!(out.is_empty() && err.contains("there is no folder") && err.contains("nodir"), "{err}");
    assert!(!dir.0.join("nodir").exists(), "the folder was made");
    let (_, help, _) = run(&["steady", "--help"]);
    assert!(help.contains("Its folder must exist"), "{help}");
}

#[test]
fn a_missing_preset_file_is_no_such_file() {
    let (code, _, err) = run(&["steady", "--preset", "./nosuch.toml"]);
    assert_ne!(code, 0);
    assert!(err.contains("./nosuch.toml: no such file") && !err.contains("built-in"), "{err}");
    // A name is still looked up among the built-ins.
    let (_, _, err) = run(&["steady", "--preset", "nosuch"]);
    assert!(err.contains("not a built-in"), "{err}");
}

#[test]
fn a_spectrum_cut_short_says_where() {
    let (code, out, err) = run(&["spectrum", "--up-to", "1e12", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("--up-to 1000000000000: the samples resolve the spectrum up to order 256 only"), "{err}");
    assert!(out.lines().last().unwrap().contains(",256.0,"), "{out}");
    let (_, _, quiet) = run(&["spectrum", "--up-to", "10"]);
    assert!(quiet.is_empty(), "{quiet}");
}

/// Issue 30: both targets are checked before any work, and the figure is written before the
/// data: a --plot that cannot be written leaves --output as it was.
#[test]
fn a_plot_that_cannot_be_written_leaves_the_output() {
    let dir = Folder::new("plot-first");
    let data = dir.path("o.csv");
    std::fs::write(&data, "keep\n").unwrap();
    let plot = dir.path("missing/x.svg");
    let (code, _, err) =
        run(&["sweep", "--preset", "table1_b01", "--points", "20", "--plot", &plot, "--output", &data]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("there is no folder") && err.lines().count() == 1, "{err}");
    assert_eq!(std::fs::read_to_string(&data).unwrap(), "keep\n");
}

/// Issue 30: a FIFO given as a preset is refused at once (reading it blocked until a writer
/// came); a TOML error says its position once; a temporary file that a killed run left beside
/// a target is removed by the next write there, one of a running process never.
#[test]
fn fifo_presets_toml_errors_and_stale_temporaries() {
    let dir = Folder::new("stale");
    let fifo = dir.path("preset.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let (code, _, err) = run(&["steady", "--preset", &fifo]);
    assert_eq!(code, 1);
    assert!(err.contains("not a regular file") && err.lines().count() == 1, "{err}");
    let bad = dir.path("bad.toml");
    std::fs::write(&bad, "name = \"x\"\ndescription = \"y\"\n[model]\ninertia = \"a\"\n").unwrap();
    let (code, _, err) = run(&["steady", "--preset", &bad]);
    assert_eq!(code, 1);
    assert_eq!(err.matches("line 4, column 11").count(), 1, "{err}");
    assert!(!err.contains("TOML parse error"), "{err}");
    // Beyond any process id the system hands out, and this test's own (running).
    let stale = dir.path(".o.csv.4294967294.tmp");
    let live = dir.path(&format!(".o.csv.{}.tmp", std::process::id()));
    std::fs::write(&stale, "partial").unwrap();
    std::fs::write(&live, "partial").unwrap();
    let (code, _, err) = run(&["steady", "--preset", "table1_b01", "--output", &dir.path("o.csv")]);
    assert_eq!(code, 0, "{err}");
    assert!(!std::path::Path::new(&stale).exists(), "the stale temporary file is still there");
    assert!(std::path::Path::new(&live).exists(), "a running process's temporary file was removed");
}
