//! The README's commands on every preset, and the figures, give the outputs recorded before a
//! refactoring (issue 26: one core for states of any dimension must change no output). Each
//! output (stdout, stderr and the exit code, timing fields masked; for `figures`, every file it
//! writes) is compared byte for byte with its gzipped record in `tests/data/golden/`.
//!
//! A change that is meant to change an output rewrites the records on purpose:
//! `GOLDEN_UPDATE=1 cargo test --profile ci --test all golden::`, and the diff of the decompressed
//! files goes with the commit that explains it.
#![cfg(feature = "cli")]

use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::Command;

/// The commands: the README's examples, smaller where a large one would only repeat the same
/// code at more points, and one steady state and one short sweep on every preset.
const COMMANDS: &[(&str, &str)] = &[
    ("render_main_hbm", "render --preset table1_b01 --method hbm --view main --size 120x40"),
    ("render_compare", "render --view compare --size 80x24"),
    ("render_attractors", "render --preset table1_b01 --view attractors"),
    ("render_ritz_initial", "render --preset table1_b01 --initial 0.4,0 --method ritz"),
    ("steady", "steady --preset table1_b01 --omega 0.85"),
    ("steady_all", "steady --preset table1_b01 --omega 0.85 --all"),
    ("sweep_both", "sweep --preset table1_b01 --from 0.6 --to 1.1 --points 60 --direction both"),
    ("sweep_hbm", "sweep --method hbm --preset table1_b01 --from 0.8 --to 1.0 --format json"),
    ("sweep_ritz", "sweep --method ritz --preset table1_b01 --from 0.6 --to 1.1 --points 30"),
    ("sweep_perturbation", "sweep --method perturbation --preset table1_b01 --from 0.6 --to 1.1 --points 30"),
    ("sweep_integration", "sweep --method integration --preset table1_b01 --from 0.6 --to 1.1 --points 10"),
    ("time_csv", "time --omega 0.9 --initial 0.1,0 --periods 4 --format csv"),
    ("time_at", "time --set b=0.1 --at 0,1.5,10"),
    ("spectrum", "spectrum --preset table1_b01 --omega 0.7 --up-to 5"),
    ("compare_point", "compare --preset table1_b01 --omega 0.7 --format json"),
    ("compare_range", "compare --preset table1_b01 --from 0.6 --to 1.1 --points 8 --format json"),
    ("poincare", "poincare --preset free_play --omega 1.0 --periods 200"),
    ("bifurcation", "bifurcation --preset free_play --from 0.8 --to 1.2 --points 12 --periods 40"),
    ("map", "map --preset table1_b01 --x omega=0.2:2:12 --y mean_force=0:0.05:6"),
    ("branch", "branch --preset table1_b01 --param omega=0.8:1.0 --format csv"),
    ("boundary", "boundary --preset table1_b01 --event grazing_drive --x omega=0.6:1.1 --y mean_force=0:0.04"),
    ("presets", "presets"),
    ("methods", "methods"),
    ("steady_table1_b1", "steady --preset table1_b1"),
    ("steady_free_play", "steady --preset free_play"),
    ("steady_linear", "steady --preset linear"),
    ("steady_engine_i4", "steady --preset engine_i4"),
    ("steady_kahraman_singh", "steady --preset kahraman_singh"),
    ("steady_spur_mesh", "steady --preset spur_mesh"),
    ("steady_clutch_damper", "steady --preset clutch_damper"),
    ("steady_clutch_damper_asymmetric", "steady --preset clutch_damper_asymmetric"),
    ("sweep_kahraman_singh", "sweep --preset kahraman_singh --points 12"),
    ("sweep_spur_mesh", "sweep --preset spur_mesh --points 12"),
    ("sweep_clutch_damper_asymmetric", "sweep --preset clutch_damper_asymmetric --points 12"),
    ("sweep_engine_i4", "sweep --preset engine_i4 --points 12"),
    // The figures, small: every file the folder gets is part of the record.
    ("figures", "figures --output {folder} --points 20 --map-size 8x4 --size 300x200"),
];

/// Replaces how long a method took, the one thing that changes from run to run: the value of
/// every JSON field `"seconds": <number>` by 0, and every `<number> ms` of the view by `# ms`.
fn mask_timing(text: &str) -> String {
    let is_number = |c: char| c.is_ascii_digit() || "+-.eE".contains(c);
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("\"seconds\":") {
        let (head, tail) = rest.split_at(at + "\"seconds\":".len());
        out.push_str(head);
        let value = tail.trim_start();
        out.push_str(" 0");
        rest = &value[value.find(|c| !is_number(c)).unwrap_or(value.len())..];
    }
    out.push_str(rest);
    let pieces: Vec<&str> = out.split(" ms").collect();
    let mut masked = String::with_capacity(out.len());
    for (i, piece) in pieces.iter().enumerate() {
        let start = piece.rfind(|c: char| !(c.is_ascii_digit() || c == '.')).map_or(0, |i| i + 1);
        let own = start < piece.len() && (start == 0 || piece[..start].ends_with(' '));
        if i + 1 < pieces.len() && own {
            masked.push_str(&piece[..start]);
            masked.push('#');
        } else {
            masked.push_str(piece);
        }
        if i + 1 < pieces.len() {
            masked.push_str(" ms");
        }
    }
    masked
}

/// The command's output; where its arguments name `{folder}`, a new temporary folder there,
/// whose files (in name order) are part of the output.
fn run(args: &str) -> String {
    let home = std::env::temp_dir().join(format!("backlash-golden-{}", std::process::id()));
    let folder = args.contains("{folder}").then(|| {
        let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos();
        std::env::temp_dir().join(format!("backlash-golden-files-{}-{stamp}", std::process::id()))
    });
    let words: Vec<String> = args
        .split_whitespace()
        .map(|w| match &folder {
            Some(f) => w.replace("{folder}", &f.display().to_string()),
            None => w.to_string(),
        })
        .collect();
    let out = Command::new(env!("CARGO_BIN_EXE_backlash"))
        .args(&words)
        .env("XDG_CONFIG_HOME", &home)
        .env("HOME", &home)
        .env_remove("NO_COLOR")
        .output()
        .unwrap();
    let mut text = format!(
        "$ backlash {args}\nexit: {:?}\n--- stdout\n{}--- stderr\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if let Some(folder) = folder {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        for file in &files {
            let name = file.file_name().unwrap().to_string_lossy();
            text.push_str(&format!("--- file {name}\n{}", String::from_utf8_lossy(&std::fs::read(file).unwrap())));
        }
        std::fs::remove_dir_all(&folder).unwrap();
        // Its path varies from run to run: the record names it `{folder}`.
        text = text.replace(&folder.display().to_string(), "{folder}");
    }
    mask_timing(&text)
}

/// The recorded output of the command named `name`, decompressed.
pub(crate) fn recorded(name: &str) -> String {
    let bytes = std::fs::read(record(name)).unwrap_or_else(|e| panic!("the record of {name}: {e}"));
    let mut text = String::new();
    GzDecoder::new(&bytes[..]).read_to_string(&mut text).unwrap();
    text
}

fn record(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden").join(format!("{name}.gz"))
}

/// Where two outputs first differ, and the largest relative difference of their numbers when
/// only numbers differ (a rounding-level change reads differently from a changed answer).
fn difference(old: &str, new: &str) -> String {
    let (mut largest, mut words) = (0.0f64, true);
    for (a, b) in old.split_whitespace().zip(new.split_whitespace()) {
        if a == b {
            continue;
        }
        let number = |s: &str| s.trim_matches(|c: char| ",[]{}\"".contains(c)).parse::<f64>().ok();
        match (number(a), number(b)) {
            (Some(x), Some(y)) => largest = largest.max((x - y).abs() / x.abs().max(y.abs()).max(f64::MIN_POSITIVE)),
            _ => words = false,
        }
    }
    let line = old.lines().zip(new.lines()).position(|(a, b)| a != b).map_or(0, |i| i + 1);
    let numbers = if words && old.split_whitespace().count() == new.split_whitespace().count() {
        format!("only numbers differ, by {largest:.1e} relative at most")
    } else {
        "words or lengths differ".to_string()
    };
    format!("first at line {line}; {numbers}")
}

/// Runs the commands at `part` of every [`PARTS`]th (the harness runs the parts side by side),
/// writing the records instead where `GOLDEN_UPDATE=1`.
fn check_part(part: usize) {
    let update = std::env::var_os("GOLDEN_UPDATE").is_some_and(|v| v == "1");
    let mut changed = Vec::new();
    for (name, args) in COMMANDS.iter().skip(part).step_by(PARTS) {
        let new = run(args);
        let path = record(name);
        if update {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            let mut encoder = GzEncoder::new(Vec::new(), flate2::Compression::best());
            encoder.write_all(new.as_bytes()).unwrap();
            std::fs::write(&path, encoder.finish().unwrap()).unwrap();
            continue;
        }
        let Ok(bytes) = std::fs::read(&path) else {
            changed.push(format!("{name}: no record at {} (GOLDEN_UPDATE=1 writes it)", path.display()));
            continue;
        };
        let mut old = String::new();
        GzDecoder::new(&bytes[..]).read_to_string(&mut old).unwrap();
        if old != new {
            changed.push(format!("{name} (`backlash {args}`): {}", difference(&old, &new)));
        }
    }
    assert!(changed.is_empty(), "outputs differ from their records:\n{}", changed.join("\n"));
}

const PARTS: usize = 4;

#[test]
fn outputs_of_part_0_are_the_recorded_ones() {
    check_part(0);
}

#[test]
fn outputs_of_part_1_are_the_recorded_ones() {
    check_part(1);
}

#[test]
fn outputs_of_part_2_are_the_recorded_ones() {
    check_part(2);
}

#[test]
fn outputs_of_part_3_are_the_recorded_ones() {
    check_part(3);
}

#[test]
fn every_command_has_a_record_and_no_record_is_stale() {
    let names: Vec<&str> = COMMANDS.iter().map(|(name, _)| *name).collect();
    let unique: std::collections::BTreeSet<&str> = names.iter().copied().collect();
    assert_eq!(unique.len(), names.len(), "two commands share a record name");
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden");
    for entry in std::fs::read_dir(&folder).unwrap() {
        let file = entry.unwrap().file_name().to_string_lossy().into_owned();
        let name = file.strip_suffix(".gz").unwrap_or(&file);
        assert!(unique.contains(name), "{file} in tests/data/golden records no command");
    }
}

#[test]
fn timing_is_masked_and_nothing_else() {
    let text = "{\"seconds\": 1.5e-3, \"mean\": 0.25,\n \"seconds\":12}";
    assert_eq!(mask_timing(text), "{\"seconds\": 0, \"mean\": 0.25,\n \"seconds\": 0}");
    assert_eq!(mask_timing("exact ran in 0.29 ms · x2 ms, 12 ms"), "exact ran in # ms · x2 ms, # ms");
}
