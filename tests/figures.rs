//! Figures: `--plot` on every command that has one, SVG that parses with its axis labels and
//! legend, PNG of the asked size with the curves drawn, and `figures` writing every file its
//! index lists.
#![cfg(feature = "cli")]

use crate::common;

use common::Folder;
use std::path::Path;

fn run(args: &[&str]) -> (i32, String, String) {
    common::run_with_threads(args, "2")
}

/// Every text of an SVG file (it must parse as XML).
fn svg_texts(path: &Path) -> Vec<String> {
    svg_text_of(&std::fs::read_to_string(path).unwrap(), &path.display().to_string())
}

/// Every text of the SVG document `text` (`name` says which in a failure).
fn svg_text_of(text: &str, name: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(|t| t.trim().to_string())
        .collect()
}

/// The size and RGB pixels of a PNG file.
fn png_pixels(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Coloured pixels: the curves and markers (axes, grid and text are grey or black).
fn curve_pixels(rgb: &[u8]) -> usize {
    rgb.chunks(3).filter(|p| p.iter().max().unwrap() - p.iter().min().unwrap() > 60).count()
}

/// Each command's --plot, as SVG and as PNG: the data is not printed without --output.
#[test]
fn every_command_plots_svg_and_png() {
    let dir = Folder::new("figures-commands");
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        ("time", vec!["time", "--preset", "table1_b01", "--periods", "5"], "time t (s)"),
        ("spectrum", vec!["spectrum", "--preset", "table1_b01", "--omega", "0.7"], "frequency (rad/s)"),
        (
            "sweep",
            vec!["sweep", "--preset", "table1_b01", "--from", "0.6", "--to", "1.1", "--points", "12"],
            "excitation frequency ω (rad/s)",
        ),
        (
            "hbm",
            vec!["sweep", "--preset", "table1_b01", "--method", "hbm", "--from", "0.6", "--to", "1.1"],
            "hbm, unstable",
        ),
        ("compare", vec!["compare", "--preset", "table1_b01", "--omega", "0.7"], "order k (frequency k ω)"),
        (
            "poincare",
            vec!["poincare", "--preset", "free_play", "--omega", "1", "--periods", "300", "--transient", "50"],
            "velocity d′ (rad/s)",
        ),
        (
            "bifurcation",
            vec![
                "bifurcation",
                "--preset",
                "free_play",
                "--from",
                "0.9",
                "--to",
                "1.1",
                "--points",
                "20",
                "--periods",
                "20",
                "--transient",
                "50",
            ],
            "sweep down",
        ),
        (
            "map",
            // Below the upper fold: its threshold curves are traced in a third of a second.
            vec!["map", "--preset", "table1_b01", "--x", "omega:0.5:0.8:6", "--y", "Fm:0:0.04:3"],
            "double-sided impacts",
        ),
    ];
    for (name, args, label) in cases {
        let svg = dir.path(&format!("{name}.svg"));
        let (code, out, err) = run(&[&args[..], &["--plot", &svg]].concat());
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed data without --output");
        let texts = svg_texts(Path::new(&svg));
        assert!(texts.iter().any(|t| t == label), "{name}: no `{label}` in {texts:?}");
        let png = dir.path(&format!("{name}.png"));
        let (code, _, err) = run(&[&args[..], &["--plot", &png, "--plot-size", "640x400"]].concat());
        assert_eq!(code, 0, "{args:?}: {err}");
        let (w, h, rgb) = png_pixels(Path::new(&png));
        assert_eq!((w, h), (640, 400), "{name}");
        let drawn = curve_pixels(&rgb);
        // More than a legend's samples alone colour.
        assert!(drawn > 400, "{name}: {drawn} curve pixels");
        assert!(
            rgb.chunks(3).filter(|p| p.iter().all(|&c| c > 250)).count() > (w * h / 10) as usize,
            "{name}: a white background"
        );
    }
    // The regime map is coloured by regime; --output still gets the data beside the figure.
    let (png, csv) = (dir.path("map-data.png"), dir.path("map-data.csv"));
    let (code, out, err) =
        run(&["map", "--x", "omega:0.5:1.2:6", "--y", "Fm:0:0.04:3", "--plot", &png, "--output", &csv]);
    assert_eq!(code, 0, "{err}");
    assert!(out.is_empty());
    assert!(std::fs::read_to_string(&csv).unwrap().starts_with("# backlash.map/1\n# program: backlash "));
}

#[test]
fn the_axes_name_their_units_and_the_legend_its_curves() {
    let dir = Folder::new("figures-labels");
    let svg = dir.path("sweep.svg");
    let (code, _, err) =
        run(&["sweep", "--preset", "table1_b01", "--from", "0.6", "--to", "1.1", "--points", "8", "--plot", &svg]);
    assert_eq!(code, 0, "{err}");
    let texts = svg_texts(Path::new(&svg));
    for want in
        ["amplitude (max − min)/2 of d (rad)", "exact, sweep up", "exact, sweep down", "Frequency response (exact)"]
    {
        assert!(texts.iter().any(|t| t == want), "no `{want}` in {texts:?}");
    }
}

#[test]
fn figures_writes_every_file_its_index_lists() {
    // The golden record of `figures` (tests/golden.rs holds every run to it byte for byte) is
    // what a run writes: its files are read there rather than computed a second time.
    let record = crate::golden::recorded("figures");
    let mut written: Vec<(&str, &str)> =
        record.split("--- file ").skip(1).map(|f| f.split_once('\n').unwrap_or((f, ""))).collect();
    written.sort();
    let index = written.iter().find(|(name, _)| *name == "index.md").map(|(_, text)| *text).expect("an index.md");
    let files: Vec<&str> =
        index.lines().filter_map(|l| l.split("](").nth(1)).map(|r| r.trim_end_matches(')')).collect();
    assert_eq!(files.len(), index.matches("\n## ").count());
    for stem in [
        "fig02",
        "fig03",
        "fig04",
        "fig06",
        "fig07",
        "fig08",
        "fig09",
        "fig10",
        "fig11",
        "fig12",
        "fig13",
        "fig14",
        "regime_map",
    ] {
        assert!(files.iter().any(|f| f.starts_with(stem)), "{stem} missing from\n{index}");
    }
    for f in &files {
        assert!(f.ends_with(".svg"), "{f}");
        let text = written.iter().find(|(name, _)| name == f).unwrap_or_else(|| panic!("{f} is not written")).1;
        let texts = svg_text_of(text, f);
        assert!(texts.len() > 5, "{f}: {texts:?}");
    }
    assert_eq!(written.len(), files.len() + 1, "{:?}", written.iter().map(|w| w.0).collect::<Vec<_>>());
    let dir = Folder::new("figures-paper");
    let out = dir.path("figs");
    // An earlier run's complete set in the folder.
    std::fs::create_dir_all(&out).unwrap();
    for (name, text) in &written {
        std::fs::write(Path::new(&out).join(name), text).unwrap();
    }
    // A run stopped part way leaves an index that says the set is incomplete, never the old
    // one beside some new figures: it is the first file a run writes.
    let binary = env!("CARGO_BIN_EXE_backlash");
    let mut child = std::process::Command::new(binary)
        .args(["figures", "--output", &out, "--points", "12", "--map-size", "6x4", "--size", "600x400"])
        .env("XDG_CONFIG_HOME", "/nonexistent-backlash-test")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let index_path = Path::new(&out).join("index.md");
    // Bounded by the run itself, not by a clock: it must say so while the run is still going.
    while !std::fs::read_to_string(&index_path).unwrap().starts_with("# Figures (incomplete)\n") {
        assert!(child.try_wait().unwrap().is_none(), "the run ended and the index never said the set is incomplete");
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let index = std::fs::read_to_string(&index_path).unwrap();
    assert!(index.starts_with("# Figures (incomplete)\n") && index.contains("did not finish"), "{index}");
    let (code, _, err) = run(&["figures", "--output", &out, "--map-size", "1x4"]);
    assert_ne!(code, 0);
    assert!(err.contains("--map-size `1x4`"), "{err}");
}
