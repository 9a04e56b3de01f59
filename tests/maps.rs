//! Parameter maps from the command line: the header, shards run as separate processes that
//! merge into the very bytes one run writes, and merges refused with what differs or is
//! missing.
#![cfg(feature = "cli")]

use crate::common;

use common::{run_with_threads as run, Folder};
/// A small map: 8 frequencies x 5 mean forces of the strongly non-linear case.
const MAP: [&str; 6] = ["--preset", "table1_b01", "--x", "omega=0.5:1.2:8", "--y", "mean_force=0:0.04:5"];

fn ok(args: &[&str]) -> String {
    let (code, out, err) = run(args, "2");
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

/// `map` on [`MAP`] with `extra` arguments.
fn with(extra: &[&str]) -> Vec<String> {
    ["map"].iter().chain(&MAP).chain(extra).map(|s| s.to_string()).collect()
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn the_header_says_what_the_map_is_of() {
    let out = ok(&refs(&with(&["--measure", "amplitude,period,regime", "--direction", "down"])));
    let lines: Vec<&str> = out.lines().collect();
    // The format and the program first, as in every CSV output.
    assert_eq!(lines[0], "# backlash.map/1");
    assert_eq!(lines[1], format!("# program: backlash {}", env!("CARGO_PKG_VERSION")));
    for line in [
        "# x: omega=0.5:1.2:8",
        "# y: mean_force=0.0:0.04:5",
        "# direction: down",
        "# method: exact",
        "# measures: amplitude,period,regime",
        "# shard: 1/1",
        "#   half_backlash = 0.1",
    ] {
        assert!(lines.contains(&line), "no `{line}` in\n{out}");
    }
    assert!(lines.iter().any(|l| l.starts_with("# settings: max_periods=")), "{out}");
    let at = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    assert_eq!(lines[at], "row,x,y,amplitude,period,regime,error");
    let cells = &lines[at + 1..];
    assert_eq!(cells.len(), 40);
    // Rows in increasing y, cells in increasing x, every cell a steady state with a regime.
    for (n, line) in cells.iter().enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 7, "{line}");
        assert_eq!(f[0], (n / 8).to_string(), "{line}");
        let x: f64 = f[1].parse().unwrap();
        assert!((x - (0.5 + 0.1 * (n % 8) as f64)).abs() < 1e-12, "{line}");
        assert!(["no_impact", "single_sided", "double_sided"].contains(&f[5]), "{line}");
        assert!(f[6].is_empty(), "{line}");
    }
    // --check computes nothing and says what a shard holds.
    let plan = ok(&refs(&with(&["--shard", "2/3", "--check"])));
    assert_eq!(plan, "map 8 x 5 = 40 cells; shard 2/3: rows 1, 4 (2 rows)\n");
    // The regime changes over the map: it is measured, not a constant.
    let regimes: std::collections::HashSet<&str> = cells.iter().map(|l| l.split(',').nth(5).unwrap()).collect();
    assert!(regimes.len() >= 2, "{regimes:?}");
}

/// Shards in separate processes, on one thread or two, merge in any order into the bytes of
/// one run; the merged file says it is the whole map.
#[test]
fn shards_merge_byte_for_byte_into_one_run() {
    let dir = Folder::new("maps-merge");
    let (full, merged) = (dir.path("full.csv"), dir.path("merged.csv"));
    let (code, _, err) = run(&refs(&with(&["--output", &full])), "2");
    assert_eq!(code, 0, "{err}");
    let mut shards = Vec::new();
    for k in 1..=3 {
        let path = dir.path(&format!("shard{k}.csv"));
        let shard = format!("{k}/3");
        let threads = if k == 2 { "1" } else { "2" };
        let (code, _, err) = run(&refs(&with(&["--shard", &shard, "--output", &path])), threads);
        assert_eq!(code, 0, "{err}");
        shards.push(path);
    }
    let figure = dir.path("merged.png");
    let (code, _, err) =
        run(&["merge", &shards[2], &shards[0], &shards[1], "--output", &merged, "--plot", &figure], "2");
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read(&figure).unwrap().starts_with(b"\x89PNG"), "the merged map's figure");
    let (a, b) = (std::fs::read(&full).unwrap(), std::fs::read(&merged).unwrap());
    assert!(a == b, "the merged map differs from the one run");
    // A shard holds its own rows only: shard 2/3 of 5 rows has rows 1 and 4.
    let second = std::fs::read_to_string(&shards[1]).unwrap();
    let rows: std::collections::BTreeSet<&str> = second
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("row"))
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(rows.into_iter().collect::<Vec<_>>(), ["1", "4"]);
    assert!(second.contains("# shard: 2/3"));
    // Standard output gets the same bytes as a file.
    assert_eq!(ok(&refs(&with(&[]))).as_bytes(), &a[..]);
}

#[test]
fn merges_of_different_maps_or_missing_rows_are_refused() {
    let dir = Folder::new("maps-refuse");
    let shard = |name: &str, extra: &[&str]| -> String {
        let path = dir.path(name);
        let (code, _, err) = run(&refs(&with(&[extra, &["--output", &path]].concat())), "2");
        assert_eq!(code, 0, "{err}");
        path
    };
    let one = shard("one.csv", &["--shard", "1/2"]);
    let two = shard("two.csv", &["--shard", "2/2"]);
    let damped = shard("damped.csv", &["--shard", "2/2", "--set", "C=0.06"]);
    let hbm = shard("hbm.csv", &["--shard", "2/2", "--method", "hbm", "--measure", "amplitude"]);
    let third = shard("third.csv", &["--shard", "2/3"]);
    let cut = dir.path("cut.csv");
    let text = std::fs::read_to_string(&two).unwrap();
    let keep = text.lines().count() - 4;
    std::fs::write(&cut, text.lines().take(keep).map(|l| format!("{l}\n")).collect::<String>()).unwrap();
    // Damaged copies of shard 2/2: one thing wrong each, in its last cell lines.
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    let last = lines.len() - 1;
    let field = |line: &str, i: usize, to: &str| -> String {
        let mut f: Vec<String> = line.split(',').map(str::to_string).collect();
        f[i] = to.to_string();
        f.join(",")
    };
    let damage = |name: &str, change: &dyn Fn(&mut Vec<String>)| -> String {
        let mut copy = lines.clone();
        change(&mut copy);
        let path = dir.path(name);
        std::fs::write(&path, copy.join("\n") + "\n").unwrap();
        path
    };
    let at = |n: usize| format!("line {n}: ");
    let damaged = damage("damaged.csv", &|l| l[last] = l[last].replacen("3,", "9,", 1));
    let number = damage("number.csv", &|l| l[last - 2] = field(&l[last - 2], 3, "0.1923abc"));
    let regime = damage("regime.csv", &|l| l[last] = field(&l[last], 5, "triple_sided"));
    let moved = damage("moved.csv", &|l| l[last] = field(&l[last], 1, "1.15"));
    let swapped = damage("swapped.csv", &|l| l.swap(last, last - 1));
    let repeated = damage("repeated.csv", &|l| l.push(l[last].clone()));
    let version = damage("version.csv", &|l| l[1] = "# program: backlash 0.0.1".into());
    let older = damage("older.csv", &|l| l[0] = "# backlash map".into());
    for (args, needles) in [
        (vec![&one, &damaged], vec![at(last + 1), "row `9` where the cell of row 3 belongs".into()]),
        (vec![&one, &number], vec![at(last - 1), "amplitude = `0.1923abc`: not a number".into()]),
        (vec![&one, &regime], vec![at(last + 1), "regime = `triple_sided`: no regime".into()]),
        (vec![&one, &moved], vec![at(last + 1), "x = `1.15` where cell 7 of row 3".into()]),
        (vec![&one, &swapped], vec![at(last), "the x of cell 7 of the row (a line moved or repeated?)".into()]),
        (vec![&one, &repeated], vec![at(last + 2), "one line more than the 16 cells of shard 2/2".into()]),
        (vec![&one, &version], vec!["`program: backlash 0.0.1` in".into()]),
        (vec![&one, &older], vec!["older.csv: a map of the format before backlash.map/1".into()]),
    ] {
        let out = dir.path("out.csv");
        for format in ["csv", "json"] {
            let mut full: Vec<&str> = vec!["merge"];
            full.extend(args.iter().map(|s| s.as_str()));
            full.extend(["--output", &out, "--format", format]);
            let (code, stdout, err) = run(&full, "2");
            assert_ne!(code, 0, "{full:?}");
            assert!(stdout.is_empty() && err.trim().lines().count() == 1, "{full:?}: {err}");
            for needle in &needles {
                assert!(err.contains(needle.as_str()), "{full:?}: no `{needle}` in {err}");
            }
            assert!(!std::path::Path::new(&out).exists(), "{full:?} left an output");
        }
    }
    for (args, needles) in [
        (vec![&one, &damped], vec!["different maps", "`damping = 0.05` in", "`damping = 0.06` in"]),
        (vec![&one, &hbm], vec!["different maps", "`method: exact`", "`method: hbm`"]),
        (vec![&one, &third], vec!["shard 1/2", "shard 2/3", "counts differ"]),
        (vec![&one, &one], vec!["shard 1/2 is given twice"]),
        (vec![&one], vec!["rows missing: 1, 3 (2 rows)", "shard 2/2 is not given"]),
        (vec![&one, &cut], vec!["rows missing: 3 (1 row)", "ends after 1 of its 2 rows"]),
    ] {
        let out = dir.path("out.csv");
        let mut full: Vec<&str> = vec!["merge"];
        full.extend(args.iter().map(|s| s.as_str()));
        full.extend(["--output", &out]);
        let (code, stdout, err) = run(&full, "2");
        assert_ne!(code, 0, "{full:?}");
        assert!(stdout.is_empty() && err.trim().lines().count() == 1, "{full:?}: {err}");
        for needle in needles {
            assert!(err.contains(needle), "{full:?}: no `{needle}` in {err}");
        }
        assert!(!std::path::Path::new(&out).exists(), "{full:?} left an output");
    }
    let (code, _, err) = run(&["merge", &dir.path("nothing.csv")], "2");
    assert_ne!(code, 0);
    assert!(err.contains("cannot read") && err.contains("nothing.csv"), "{err}");
}

#[test]
fn bad_map_input_is_one_line_before_any_work() {
    for (extra, needle) in [
        (vec!["--x", "omega=2:1:8"], "from must be less than to"),
        (vec!["--x", "omega=0:1:8"], "`omega` = 0.0 is out of range: allowed from 1e-30 to 1e30"),
        (vec!["--x", "omega=0.5:1:0"], "points must be from 1 to 1000000"),
        (vec!["--x", "omega:0.5:1"], "expected KEY=FROM:TO:POINTS"),
        (vec!["--y", "omega=0.5:1:3"], "set the same parameter"),
        (vec!["--y", "nope:0:1:3"], "unknown parameter `nope`"),
        (vec!["--shard", "4/3"], "expected K/N"),
        (vec!["--shard", "6/6"], "at most 5 shards"),
        (vec!["--measure", "amplitude,amplitude"], "given twice"),
        (vec!["--plot", "map.jpg"], "must end in .svg or .png"),
        (vec!["--plot", "map.png", "--measure", "regime", "--plot-measure", "rms"], "no such column"),
    ] {
        let mut args = with(&[]);
        for pair in extra.chunks(2) {
            match args.iter().position(|a| a == pair[0]) {
                Some(i) => args[i + 1] = pair[1].to_string(),
                None => args.extend(pair.iter().map(|s| s.to_string())),
            }
        }
        let full = args;
        let (code, out, err) = run(&refs(&full), "2");
        assert_ne!(code, 0, "{full:?}");
        assert!(out.is_empty(), "{full:?}: {out}");
        assert_eq!(err.trim().lines().count(), 1, "{full:?}: {err}");
        assert!(err.contains(needle), "{full:?}: {err}");
    }
}

/// `--format json` says what the CSV says, typed, keys in the columns' order; shards are
/// refused as JSON and their merge as JSON is the JSON of one run. The format and the program
/// come first.
#[test]
fn a_map_as_json_is_its_csv_typed() {
    let measures = "amplitude,period,stable,lyapunov,regime";
    let json = ok(&refs(&with(&["--measure", measures, "--format", "json"])));
    let csv = ok(&refs(&with(&["--measure", measures])));
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(json.starts_with("{\n  \"format\": \"backlash.map/1\",\n  \"program\": \"backlash "), "{json}");
    assert_eq!(doc["program"], format!("backlash {}", env!("CARGO_PKG_VERSION")));
    assert!(doc["map"].get("program").is_none());
    assert_eq!(doc["map"]["x"], "omega=0.5:1.2:8");
    assert_eq!(doc["map"]["shard"], "1/1");
    assert_eq!(doc["model"]["model"]["half_backlash"], 0.1);
    let cells = doc["cells"].as_array().unwrap();
    let lines: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#') && !l.starts_with("row")).collect();
    assert_eq!(cells.len(), lines.len());
    for (cell, line) in cells.iter().zip(&lines) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(cell["row"].as_u64().unwrap().to_string(), f[0]);
        assert_eq!(cell["x"].as_f64().unwrap(), f[1].parse::<f64>().unwrap());
        assert_eq!(cell["amplitude"].as_f64().unwrap(), f[3].parse::<f64>().unwrap());
        assert_eq!(cell["period"].as_u64().unwrap().to_string(), f[4]);
        assert_eq!(cell["stable"].as_bool().unwrap().to_string(), f[5]);
        // A damped periodic orbit's exponent is negative: -c/2m here at most.
        assert!(cell["lyapunov"].as_f64().unwrap() < 0.0, "{cell}");
        assert_eq!(cell["regime"], f[7]);
        assert!(cell["error"].is_null());
    }
    assert!(json.contains("\n    {\"row\": 0, \"x\": 0.5, \"y\": 0.0, \"amplitude\": "), "{json}");
    let (code, _, err) = run(&refs(&with(&["--shard", "1/2", "--format", "json"])), "2");
    assert!(code != 0 && err.contains("--shard writes CSV"), "{err}");
    let dir = Folder::new("maps-json");
    let shards: Vec<String> = (1..=2)
        .map(|k| {
            let path = dir.path(&format!("s{k}.csv"));
            ok(&refs(&with(&["--measure", measures, "--shard", &format!("{k}/2"), "--output", &path])));
            path
        })
        .collect();
    assert_eq!(ok(&["merge", &shards[1], &shards[0], "--format", "json"]), json);
}

/// Without `--x` the map is over w on the preset's sweep range and points.
#[test]
fn without_x_the_map_is_over_the_presets_sweep() {
    let y = ["--y", "mean_force=0.01:0.01:1", "--measure", "amplitude"];
    let given: Vec<&str> = ["map", "--preset", "table1_b1", "--x", "omega=0.2:2:200"].into_iter().chain(y).collect();
    let default: Vec<&str> = ["map", "--preset", "table1_b1"].into_iter().chain(y).collect();
    let (a, b) = (ok(&given), ok(&default));
    assert!(b.contains("# x: omega=0.2:2.0:200"), "{b}");
    assert_eq!(a, b);
}

/// A train's map: its keys on the axes, a column per clearance, shards merging into the bytes
/// of one run, its figure; what a train has not (a pair's columns, a clearance beyond its
/// count) refused in one line, and a train's columns refused on a gear pair.
#[test]
fn a_trains_map_shards_and_merges_as_a_pairs() {
    let dir = Folder::new("maps-train");
    let train = ["--preset", "idler_train", "--x", "omega=0.9:1.5:4", "--y", "mesh.2.half_backlash=0.05:0.15:3"];
    let map =
        |extra: &[&str]| -> Vec<String> { ["map"].iter().chain(&train).chain(extra).map(|s| s.to_string()).collect() };
    let full = dir.path("full.csv");
    ok(&refs(&map(&["--measure", "u2_amplitude,period,u2_regime,u1_impacts_drive", "--output", &full])));
    let text = std::fs::read_to_string(&full).unwrap();
    assert!(text.starts_with("# backlash.train_map/1\n"), "{text}");
    assert!(text.contains("\nrow,x,y,u2_amplitude,period,u2_regime,u1_impacts_drive,error\n"), "{text}");
    let cells: Vec<&str> = text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("row")).collect();
    assert_eq!(cells.len(), 12);
    assert!(cells.iter().all(|l| l.ends_with(',') && l.split(',').nth(4) == Some("1")), "every cell an orbit: {text}");
    let mut shards = Vec::new();
    for k in 1..=2 {
        let path = dir.path(&format!("shard{k}.csv"));
        let shard = format!("{k}/2");
        ok(&refs(&map(&[
            "--measure",
            "u2_amplitude,period,u2_regime,u1_impacts_drive",
            "--shard",
            &shard,
            "--output",
            &path,
        ])));
        shards.push(path);
    }
    let (merged, figure) = (dir.path("merged.csv"), dir.path("merged.svg"));
    ok(&["merge", &shards[1], &shards[0], "--output", &merged, "--plot", &figure]);
    assert!(
        std::fs::read(&full).unwrap() == std::fs::read(&merged).unwrap(),
        "the merged map differs from the one run"
    );
    assert!(std::fs::read_to_string(&figure).unwrap().contains("u2_amplitude"), "the figure's heat is u2's amplitude");
    for (extra, needle) in [
        (vec!["--measure", "rms"], "unknown measure `rms` of a train with 2 clearances"),
        (vec!["--measure", "u3_amplitude"], "unknown measure `u3_amplitude`"),
        (vec!["--y", "gear.nope.inertia=1:2:2"], "no gear is named `nope`"),
        (vec!["--y", "omega=1:2:2"], "set the same scalar"),
        (vec!["--initial", "0,0"], "takes 4 numbers"),
    ] {
        let mut args = map(&[]);
        for pair in extra.chunks(2) {
            match args.iter().position(|a| a == pair[0]) {
                Some(i) => args[i + 1] = pair[1].to_string(),
                None => args.extend(pair.iter().map(|s| s.to_string())),
            }
        }
        let (code, out, err) = run(&refs(&args), "2");
        assert!(code != 0 && out.is_empty(), "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let (code, _, err) = run(&refs(&with(&["--measure", "u1_amplitude"])), "2");
    assert!(code != 0 && err.contains("a gear pair has one clearance"), "{err}");
}
