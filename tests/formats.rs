//! docs/FORMATS.md against real output: every kind's JSON has the documented fields and no
//! others, its CSV the documented header, and the library reads the JSON back.
#![cfg(feature = "cli")]

use crate::common;

use backlash::compare::{Comparison, ResponseComparison};
use backlash::continuation::Branch;
use backlash::format::{check_csv, read, DocumentKind};
use backlash::response::FrequencyResponse;
use backlash::SteadyState;
use std::collections::{BTreeMap, HashMap};

const FORMATS: &str = include_str!("../docs/FORMATS.md");

/// One section: a kind's or an object's fields (name to type, and whether null or absent is
/// allowed), the sections it includes, and a kind's CSV columns.
#[derive(Default, Debug)]
struct Section {
    fields: BTreeMap<String, (String, bool)>,
    includes: Vec<String>,
    csv: Option<String>,
}

fn sections() -> HashMap<String, Section> {
    let mut out: HashMap<String, Section> = HashMap::new();
    let mut current = None;
    for line in FORMATS.lines() {
        if let Some(tag) = line.strip_prefix("### ") {
            current = Some(tag.trim().to_string());
            out.entry(tag.trim().to_string()).or_default();
            continue;
        }
        let Some(section) = current.as_ref().and_then(|c| out.get_mut(c)) else { continue };
        if let Some(rest) = line.strip_prefix("| `") {
            let name = rest.split('`').next().unwrap().to_string();
            let cells: Vec<&str> = line.split(" | ").collect();
            let kind = cells.get(1).map_or("", |c| c.trim()).to_string();
            let optional = line.rsplit('|').nth(1).is_some_and(|last| last.contains("absent") || last.contains("null"));
            section.fields.insert(name, (kind, optional));
        } else if let Some(rest) = line.strip_prefix("Includes: `") {
            section.includes.push(rest.split('`').next().unwrap().to_string());
        } else if let Some(rest) = line.strip_prefix("CSV columns: `") {
            section.csv = Some(rest.split('`').next().unwrap().to_string());
        }
    }
    out
}

/// A section's fields with those of the sections it includes.
fn fields_of(all: &HashMap<String, Section>, name: &str) -> BTreeMap<String, (String, bool)> {
    let section = all.get(name).unwrap_or_else(|| panic!("docs/FORMATS.md has no section `{name}`"));
    let mut fields = section.fields.clone();
    for inner in &section.includes {
        fields.extend(fields_of(all, inner));
    }
    fields
}

/// Checks `value` at `path` against section `name`: every key documented, every field that is
/// not documented as possibly null or absent present and not null, and every field whose type
/// names a section (or an array of one) checked against that section in turn.
fn check_object(all: &HashMap<String, Section>, name: &str, value: &serde_json::Value, path: &str) {
    let fields = fields_of(all, name);
    let object = value.as_object().unwrap_or_else(|| panic!("{path}: not an object ({name})"));
    for (key, inner) in object {
        let here = format!("{path}.{key}");
        let Some((kind, _)) = fields.get(key) else { panic!("{here} is not in docs/FORMATS.md (section `{name}`)") };
        let (element, is_array) = match kind.strip_prefix("array of ") {
            Some(e) => (e, true),
            None => (kind.as_str(), false),
        };
        let (element, or_error) = match element.strip_suffix(" or error") {
            Some(e) => (e, true),
            None => (element, false),
        };
        if !all.contains_key(element) || inner.is_null() {
            continue;
        }
        let each: Vec<&serde_json::Value> = if is_array {
            inner.as_array().unwrap_or_else(|| panic!("{here}: not an array")).iter().collect()
        } else {
            vec![inner]
        };
        for (i, item) in each.into_iter().enumerate() {
            let at = if is_array { format!("{here}[{i}]") } else { here.clone() };
            match item {
                serde_json::Value::Object(o) if or_error && o.len() == 1 && o.contains_key("error") => {}
                serde_json::Value::Object(_) => check_object(all, element, item, &at),
                // A unit variant (a curve's end `"window"`) is a string, not an object.
                _ => {}
            }
        }
    }
    for (field, (_, optional)) in &fields {
        if !optional {
            assert!(
                object.get(field).is_some_and(|v| !v.is_null()),
                "{path}: documented `{field}` is missing ({name})"
            );
        }
    }
}

/// Runs a command in JSON and in CSV, checks both against the section of `kind`, and returns
/// the JSON.
fn check(kind: DocumentKind, args: &[&str]) -> String {
    let all = sections();
    let section = all.get(&kind.tag()).unwrap_or_else(|| panic!("docs/FORMATS.md has no section {}", kind.tag()));
    let (code, json, err) = common::run_with_threads(&[args, &["--format", "json"]].concat(), "2");
    assert_eq!(code, 0, "{args:?}: {err}");
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    let keys: Vec<&String> = value.as_object().unwrap().keys().collect();
    assert_eq!(keys[..2], ["format", "program"], "{args:?}");
    assert_eq!(value["format"], kind.tag().as_str());
    check_object(&all, &kind.tag(), &value, &kind.tag());
    let (code, csv, err) = common::run_with_threads(&[args, &["--format", "csv"]].concat(), "2");
    assert_eq!(code, 0, "{args:?}: {err}");
    check_csv(kind, &csv).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    let documented = section.csv.as_deref().unwrap_or_else(|| panic!("{}: no CSV columns documented", kind.tag()));
    let fixed = documented.split('<').next().unwrap();
    assert!(
        header.starts_with(fixed.trim_end_matches(',')) || fixed.is_empty(),
        "{}:\n{header}\n{documented}",
        kind.tag()
    );
    json
}

#[test]
fn results_read_back_into_the_library() {
    let steady = check(DocumentKind::Steady, &["steady", "--preset", "kahraman_singh"]);
    let state: SteadyState = read(DocumentKind::Steady, &steady).unwrap();
    assert!(state.rattle.u_amplitude.is_some() && state.exact_check.is_some());
    // Each method's details, and motion with no period (its windows), at every depth.
    for args in [
        &["steady", "--method", "ritz"][..],
        &["steady", "--method", "hbm"][..],
        &[
            "steady",
            "--preset",
            "linear",
            "--omega",
            "0.95",
            "--set",
            "C=0.002",
            "--set",
            "Fm=0",
            "--method",
            "perturbation",
        ][..],
        &["steady", "--preset", "table1_b01", "--set", "C=0", "--omega", "10", "--initial", "0.01,0"][..],
    ] {
        let json = check(DocumentKind::Steady, args);
        let state: SteadyState = read(DocumentKind::Steady, &json).unwrap();
        assert!(state.exact_check.is_some(), "{args:?}");
    }
    let sweep = check(DocumentKind::Sweep, &["sweep", "--method", "ritz", "--points", "3"]);
    let response: FrequencyResponse = read(DocumentKind::Sweep, &sweep).unwrap();
    assert_eq!(response.points.len(), 6);
    assert!(response.points.iter().all(|p| p.residual_j.is_some()));
    check(DocumentKind::Compare, &["compare", "--preset", "free_play"]);
    let compare = check(DocumentKind::Compare, &["compare"]);
    #[derive(serde::Deserialize)]
    struct Methods<T> {
        methods: Vec<T>,
    }
    let rows: Methods<Comparison> = read(DocumentKind::Compare, &compare).unwrap();
    assert_eq!(rows.methods.len(), 5);
    let responses = check(DocumentKind::CompareResponses, &["compare", "--from", "0.6", "--to", "1", "--points", "3"]);
    let rows: Methods<ResponseComparison> = read(DocumentKind::CompareResponses, &responses).unwrap();
    assert!(rows.methods.iter().any(|m| m.method == "exact" && m.response.is_ok()));
    let branch = check(DocumentKind::Branch, &["branch", "--preset", "table1_b01", "--param", "omega=0.7:0.8"]);
    let found: Branch = read(DocumentKind::Branch, &branch).unwrap();
    assert!(!found.rows.is_empty() && found.key == "omega");
    let curves = check(
        DocumentKind::Boundary,
        &[
            "boundary",
            "--preset",
            "table1_b01",
            "--event",
            "grazing_drive",
            "--x",
            "omega=0.6:1.1",
            "--y",
            "mean_force=0:0.05",
        ],
    );
    let found: backlash::continuation::Boundary = read(DocumentKind::Boundary, &curves).unwrap();
    assert!(!found.curves.is_empty());
}

#[test]
fn tables_have_one_shape() {
    for (kind, args) in [
        (DocumentKind::Time, &["time", "--preset", "kahraman_singh", "--periods", "0.1"][..]),
        (DocumentKind::Spectrum, &["spectrum"][..]),
        (DocumentKind::Poincare, &["poincare", "--periods", "2"][..]),
        (
            DocumentKind::Bifurcation,
            &["bifurcation", "--from", "0.5", "--to", "1", "--points", "2", "--periods", "2"][..],
        ),
    ] {
        let json = check(kind, args);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let width = v["columns"].as_array().unwrap().len();
        let rows = v["rows"].as_array().unwrap();
        assert!(!rows.is_empty() && rows.iter().all(|r| r.as_array().unwrap().len() == width), "{}", kind.tag());
    }
    let attractors = check(DocumentKind::Attractors, &["steady", "--all", "--grid", "2"]);
    assert!(attractors.contains("\"share\""));
}

#[test]
fn every_kind_is_documented() {
    let all = sections();
    for kind in DocumentKind::ALL {
        assert!(all.contains_key(&kind.tag()), "docs/FORMATS.md has no section {}", kind.tag());
    }
}

#[test]
fn maps_carry_their_format_and_program() {
    let args = ["map", "--x", "omega=0.5:1:3", "--y", "mean_force=0:0.05:2"];
    let (code, csv, err) = common::run_with_threads(&args, "2");
    assert_eq!(code, 0, "{err}");
    check_csv(DocumentKind::Map, &csv).unwrap();
    assert_eq!(csv.lines().nth(1), Some(format!("# program: {}", backlash::format::PROGRAM).as_str()));
    let (code, json, err) = common::run_with_threads(&[&args[..], &["--format", "json"]].concat(), "2");
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["format"], DocumentKind::Map.tag().as_str());
    assert_eq!(v["program"], backlash::format::PROGRAM);
    check(DocumentKind::Map, &args);
    // A train's: its keys on the axes, its columns per clearance.
    let train = ["map", "--preset", "idler_train", "--x", "omega=1:1.2:2", "--y", "mesh.2.half_backlash=0.05:0.1:2"];
    let json = check(DocumentKind::TrainMap, &train);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["map"]["measures"], "u1_amplitude,u2_amplitude,period,u1_regime,u2_regime");
    assert_eq!(v["cells"].as_array().unwrap().len(), 4);
    assert!(v["cells"][3]["u2_amplitude"].is_number(), "{json}");
}

/// A train's steady states and sweeps (each method's) match their documents.
#[test]
fn train_steady_states_and_sweeps_match_their_documents() {
    let steady = check(DocumentKind::TrainSteady, &["steady", "--preset", "loose_gears"]);
    let value: serde_json::Value = serde_json::from_str(&steady).unwrap();
    assert_eq!(value["clearances"].as_array().unwrap().len(), 2);
    assert_eq!(value["max"], value["clearances"][0]["max"], "the scalars are clearance 1's");
    let second = check(DocumentKind::TrainSteady, &["steady", "--preset", "loose_gears", "--clearance", "2"]);
    let value: serde_json::Value = serde_json::from_str(&second).unwrap();
    assert_eq!(value["max"], value["clearances"][1]["max"], "--clearance 2 chooses the second");
    check(
        DocumentKind::TrainSweep,
        &["sweep", "--preset", "loose_gears", "--from", "0.45", "--to", "0.5", "--points", "2"],
    );
    // Integration's answers carry the exact check, documented too.
    let integrated =
        check(DocumentKind::TrainSteady, &["steady", "--preset", "idler_train", "--method", "integration"]);
    assert!(integrated.contains("\"exact_check\""), "{integrated}");
    let sweep =
        ["sweep", "--preset", "idler_train", "--method", "integration", "--from", "1", "--to", "1.1", "--points", "2"];
    check(DocumentKind::TrainSweep, &sweep);
    let balanced = check(DocumentKind::TrainSteady, &["steady", "--preset", "idler_train", "--method", "hbm"]);
    assert!(balanced.contains("\"balance\"") && balanced.contains("\"exact_check\""), "{balanced}");
    let sweep = ["sweep", "--preset", "idler_train", "--method", "hbm", "--from", "1", "--to", "1.1", "--points", "2"];
    check(DocumentKind::TrainSweep, &sweep);
}

/// A train's comparisons, at one w and over a range, match their documents.
#[test]
fn train_comparisons_match_their_documents() {
    let compared = check(DocumentKind::TrainCompare, &["compare", "--preset", "loose_gears", "--clearance", "2"]);
    let value: serde_json::Value = serde_json::from_str(&compared).unwrap();
    assert_eq!(value["methods"].as_array().unwrap().len(), backlash::methods::METHODS.len());
    assert!(value["methods"][2]["steady"]["error"].is_string(), "perturbation takes no train: {compared}");
    assert_eq!(value["methods"][1]["steady"]["max"], value["methods"][1]["steady"]["clearances"][1]["max"]);
    let range =
        ["compare", "--preset", "idler_train", "--from", "1", "--to", "1.1", "--points", "2", "--clearance", "2"];
    let compared = check(DocumentKind::TrainCompareResponses, &range);
    let value: serde_json::Value = serde_json::from_str(&compared).unwrap();
    assert_eq!(value["methods"][1]["agreement"]["rows"], 4, "{compared}");
    assert!(value["methods"][3]["sweep"]["error"].is_string(), "Ritz takes no train: {compared}");
}

/// A train's time response, branch, section, diagram, attractors and spectrum match their
/// documents.
#[test]
fn train_analyses_match_their_documents() {
    check(DocumentKind::TrainTime, &["time", "--preset", "idler_train", "--periods", "1", "--samples-per-period", "4"]);
    let branch = check(DocumentKind::TrainBranch, &["branch", "--preset", "idler_train", "--param", "omega=0.9:0.8"]);
    let value: serde_json::Value = serde_json::from_str(&branch).unwrap();
    assert_eq!(value["events"][0]["kind"], "period_doubling");
    let section = check(
        DocumentKind::TrainPoincare,
        &["poincare", "--preset", "idler_train", "--periods", "3", "--transient", "2"],
    );
    let value: serde_json::Value = serde_json::from_str(&section).unwrap();
    assert_eq!(value["rows"].as_array().unwrap().len(), 3);
    let args_bifurcation = [
        "bifurcation",
        "--preset",
        "idler_train",
        "--from",
        "1",
        "--to",
        "1.1",
        "--points",
        "2",
        "--periods",
        "2",
        "--transient",
        "5",
    ];
    check(DocumentKind::TrainBifurcation, &args_bifurcation);
    let found = check(
        DocumentKind::TrainAttractors,
        &["steady", "--preset", "chain_unilateral", "--omega", "0.7", "--all", "--grid", "3"],
    );
    let value: serde_json::Value = serde_json::from_str(&found).unwrap();
    assert!(!value["attractors"].as_array().unwrap().is_empty(), "{found}");
    let lines = check(
        DocumentKind::TrainSpectrum,
        &["spectrum", "--preset", "shafted_pair", "--up-to", "2", "--clearance", "1"],
    );
    let value: serde_json::Value = serde_json::from_str(&lines).unwrap();
    assert_eq!(value["rows"][1][1], 0.5, "a period-2 orbit's first line is at w / 2: {lines}");
}

/// A train's threshold curve matches its document.
#[test]
fn train_boundaries_match_their_documents() {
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
    ];
    let curves = check(DocumentKind::TrainBoundary, &args);
    let value: serde_json::Value = serde_json::from_str(&curves).unwrap();
    assert_eq!(value["curves"].as_array().unwrap().len(), 1, "{curves}");
}
