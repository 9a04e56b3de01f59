//! `rust-version` in Cargo.toml tells the truth: it is at least the newest rust-version of
//! any locked dependency that is built (`cargo tree` on the lock file says which, `cargo
//! metadata` what each needs).

use std::process::Command;

/// major.minor.patch, a missing part 0.
fn parse_version(v: &str) -> Vec<u32> {
    let mut parts: Vec<u32> = v.split('.').map(|p| p.parse().unwrap_or(0)).collect();
    parts.resize(3, 0);
    parts
}

#[test]
fn rust_version_covers_every_dependency() {
    let host = String::from_utf8(Command::new("rustc").arg("-vV").output().unwrap().stdout).unwrap();
    let triple = host.lines().find_map(|l| l.strip_prefix("host: ")).unwrap().to_string();
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--locked", "--filter-platform", &triple])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Only the packages that are built: the metadata's resolve also holds optional ones.
    let tree = Command::new(env!("CARGO"))
        .args(["tree", "--locked", "-e", "normal,build,dev", "--prefix", "none", "--format", "{p}"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(tree.status.success(), "{}", String::from_utf8_lossy(&tree.stderr));
    let built: std::collections::HashSet<String> = String::from_utf8_lossy(&tree.stdout)
        .lines()
        .filter_map(|l| {
            let mut words = l.split_whitespace();
            Some(format!("{} {}", words.next()?, words.next()?.trim_start_matches('v')))
        })
        .collect();
    let mut ours = None;
    let mut newest = (vec![0], String::new());
    for p in meta["packages"].as_array().unwrap() {
        let key = format!("{} {}", p["name"].as_str().unwrap(), p["version"].as_str().unwrap());
        if !built.contains(&key) {
            continue;
        }
        let Some(rv) = p["rust_version"].as_str() else { continue };
        if p["name"] == "backlash" {
            ours = Some(parse_version(rv));
        } else if parse_version(rv) > newest.0 {
            newest = (parse_version(rv), format!("{} {} needs {rv}", p["name"], p["version"]));
        }
    }
    let ours = ours.expect("Cargo.toml sets rust-version");
    assert!(ours >= newest.0, "rust-version {ours:?} is too old: {}", newest.1);
    eprintln!("rust-version {ours:?}; the newest dependency requirement: {}", newest.1);
}
