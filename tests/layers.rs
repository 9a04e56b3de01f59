//! The library's modules form layers: the graph of `crate::` imports between the top-level
//! modules of `src/` (the binary's `cli` and `tui` excluded) has no cycle. A new cycle fails
//! here with the modules that form it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's top-level modules, as declared in lib.rs.
fn modules(src: &Path) -> Vec<String> {
    declared(src, "lib.rs")
}

/// The top-level modules `root` (lib.rs or main.rs) declares.
fn declared(src: &Path, root: &str) -> Vec<String> {
    let lib = std::fs::read_to_string(src.join(root)).unwrap();
    lib.lines()
        .filter_map(|l| l.trim().strip_prefix("pub mod ").or_else(|| l.trim().strip_prefix("mod ")))
        .map(|m| m.trim_end_matches(';').to_string())
        .collect()
}

fn files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// Every `crate::NAME` in code (comments skipped), as module names.
fn references(text: &str, known: &[String]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if known.contains(&name) {
                out.insert(name);
            }
        }
        // `use crate::{a, b::c}` groups.
        if let Some(group) = code.split("use crate::{").nth(1) {
            for part in group.split([',', '}']) {
                let name = part.trim().split("::").next().unwrap_or("").trim();
                if known.iter().any(|k| k == name) {
                    out.insert(name.to_string());
                }
            }
        }
    }
    out
}

/// Which of `known` each of them imports.
fn import_graph(src: &Path, known: &[String]) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for module in known {
        let mut paths = Vec::new();
        let file = src.join(format!("{module}.rs"));
        if file.exists() {
            paths.push(file);
        }
        files(&src.join(module), &mut paths);
        let mut uses = BTreeSet::new();
        // Test folders may drive everything (the view's tests run an exported command line).
        for p in paths.into_iter().filter(|p| !p.components().any(|c| c.as_os_str() == "tests")) {
            uses.extend(references(&std::fs::read_to_string(p).unwrap(), known));
        }
        uses.remove(module);
        graph.insert(module.clone(), uses);
    }
    graph
}

/// A cycle of the graph, if it has one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // Depth-first search; a back edge is a cycle.
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        path.push(node.to_string());
        for next in &graph[node] {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == next).unwrap();
                    let mut cycle = path[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if state.get(node.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(cycle) = visit(node, graph, &mut state, &mut Vec::new()) {
                return Some(cycle);
            }
        }
    }
    None
}

#[test]
fn library_modules_import_each_other_without_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let known = modules(&src);
    assert!(known.len() > 10, "{known:?}");
    let graph = import_graph(&src, &known);
    if let Some(cycle) = cycle(&graph) {
        panic!("modules import each other in a circle: {}", cycle.join(" -> "));
    }
    // The layers the design names: the model imports none of the others, methods none of
    // the modules above them.
    let model_uses: Vec<_> = graph["model"].iter().filter(|m| !["error"].contains(&m.as_str())).collect();
    assert!(model_uses.is_empty(), "model imports {model_uses:?}");
    for above in ["sweep", "compare", "analysis"] {
        assert!(!graph["methods"].contains(above), "methods imports {above}");
    }
}

/// The library has no terminal code: no ratatui, crossterm or clap outside the binary.
#[test]
fn the_library_has_no_terminal_code() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for module in modules(&src) {
        let mut paths = Vec::new();
        let file = src.join(format!("{module}.rs"));
        if file.exists() {
            paths.push(file);
        }
        files(&src.join(&module), &mut paths);
        for p in paths {
            let text = std::fs::read_to_string(&p).unwrap();
            for word in ["ratatui", "crossterm", "clap::", "anyhow"] {
                assert!(!text.contains(word), "{} uses {word}", p.display());
            }
        }
    }
}

/// The binary's modules (the command line, the view, the figures and what they share) import
/// each other without a cycle: the view and the figures never take from the command line.
#[test]
fn binary_modules_import_each_other_without_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let known = declared(&src, "main.rs");
    assert!(["cli", "tui", "plot", "files"].iter().all(|m| known.iter().any(|k| k == m)), "{known:?}");
    let graph = import_graph(&src, &known);
    if let Some(cycle) = cycle(&graph) {
        panic!("the binary's modules import each other in a circle: {}", cycle.join(" -> "));
    }
    for below in ["tui", "plot", "files"] {
        assert!(!graph[below].contains("cli"), "{below} imports cli");
    }
}

/// The view's modules (`src/tui/*`) as each file names them: `super::` chains resolved from the
/// file's own place, and `crate::tui::` paths, groups (`use super::{a, b}`) included.
fn view_graph(tui: &Path, known: &[String]) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = known.iter().map(|k| (k.clone(), BTreeSet::new())).collect();
    let mut paths = Vec::new();
    files(tui, &mut paths);
    for path in paths.iter().filter(|p| !p.components().any(|c| c.as_os_str() == "tests")) {
        // The file's module path below tui: tui/app/mouse.rs is [app, mouse]; tui/app/mod.rs [app].
        let relative = path.strip_prefix(tui).unwrap().with_extension("");
        let mut module: Vec<String> = relative.iter().map(|c| c.to_string_lossy().into_owned()).collect();
        if module.last().is_some_and(|m| m == "mod") {
            module.pop();
        }
        let Some(owner) = module.first().filter(|m| known.contains(m)).cloned() else { continue };
        let text = std::fs::read_to_string(path).unwrap();
        let mut targets = BTreeSet::new();
        for line in text.lines() {
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(i) = rest.find(['s', 'c']) {
                let tail = &rest[i..];
                let boundary = i == 0 || !rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':');
                let (ups, after) = if boundary && tail.starts_with("crate::tui::") {
                    (None, &tail["crate::tui::".len()..])
                } else if boundary && tail.starts_with("super::") {
                    let mut after = tail;
                    let mut ups = 0;
                    while let Some(a) = after.strip_prefix("super::") {
                        after = a;
                        ups += 1;
                    }
                    (Some(ups), after)
                } else {
                    rest = &rest[i + 1..];
                    continue;
                };
                // The absolute path below tui of what follows.
                let base: Vec<String> = match ups {
                    None => Vec::new(),
                    Some(n) if n <= module.len() => module[..module.len() - n].to_vec(),
                    Some(_) => Vec::new(),
                };
                let names: Vec<String> = if let Some(group) = after.strip_prefix('{') {
                    group.split(['}']).next().unwrap_or("").split(',').map(|p| p.trim().to_string()).collect()
                } else {
                    vec![after.to_string()]
                };
                for name in names {
                    let first: String = name.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    let target = base.first().cloned().unwrap_or(first);
                    if known.contains(&target) && target != owner {
                        targets.insert(target);
                    }
                }
                rest = &rest[i + 1..];
            }
        }
        graph.get_mut(&owner).unwrap().extend(targets);
    }
    graph
}

/// The view's modules import each other without a cycle: the app (state and input) never
/// takes from the drawing, which takes the app; what both need (the screen's layout) sits in
/// a module of its own.
#[test]
fn view_modules_import_each_other_without_cycles() {
    let tui = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/tui");
    let known: Vec<String> = declared(&tui, "mod.rs").into_iter().filter(|m| m != "tests").collect();
    assert!(["app", "render", "jobs", "theme"].iter().all(|m| known.iter().any(|k| k == m)), "{known:?}");
    let graph = view_graph(&tui, &known);
    assert!(graph["render"].contains("app"), "the resolver sees render's imports of app: {graph:?}");
    for below in ["render", "export", "measure"] {
        assert!(!graph["app"].contains(below), "the app imports {below}: {graph:?}");
    }
    if let Some(cycle) = cycle(&graph) {
        panic!("the view's modules import each other in a circle: {} ({graph:?})", cycle.join(" -> "));
    }
}
