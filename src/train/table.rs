//! A train's results as the formats write them (docs/FORMATS.md, `backlash.train_steady/1`,
//! `backlash.train_sweep/1`, `backlash.train_time/1`): JSON documents and CSV tables whose
//! per-clearance and per-coordinate columns carry the index (`u1_amplitude`, `q2_max`).

use super::attractors::TrainAttractors;
use super::boundary::TrainBoundary;
use super::branch::{TrainBranch, TrainBranchRow};
use super::compare::{TrainComparison, TrainResponseComparison};
use super::section::TrainColumn;
use super::steady::{SweepRow, TrainState, TrainSteady};
use super::Train;
use crate::format::{csv_number, to_json, DocumentKind, Table};
use serde::Serialize;

/// The method a train's answer comes from unless another is asked for (and every branch's).
pub const METHOD: &str = "exact";

/// The chosen clearance's scalar fields beside the train's steady state.
#[derive(Serialize)]
struct Scalars<'a> {
    max: f64,
    min: f64,
    mean: f64,
    amplitude: f64,
    #[serde(flatten)]
    steady: &'a TrainSteady,
}

/// A steady-state document: the method, the chosen clearance (from 1) and its scalars.
#[derive(Serialize)]
struct SteadyBody<'a> {
    method: &'static str,
    clearance: usize,
    #[serde(flatten)]
    scalars: Scalars<'a>,
}

fn scalars(steady: &TrainSteady, clearance: usize) -> Scalars<'_> {
    let u = &steady.clearances[clearance];
    Scalars { max: u.max, min: u.min, mean: u.mean, amplitude: u.amplitude, steady }
}

/// The steady state as JSON by `method`, its scalar fields those of `clearance` (0-based).
pub fn steady_json(steady: &TrainSteady, clearance: usize, method: &'static str) -> String {
    to_json(
        DocumentKind::TrainSteady,
        &SteadyBody { method, clearance: clearance + 1, scalars: scalars(steady, clearance) },
    )
}

/// The columns of a steady state of `train` (after a sweep's `direction`).
pub fn steady_columns(train: &Train) -> Vec<String> {
    let mut head: Vec<String> =
        ["omega", "period", "verdict", "stability", "lyapunov_exponent", "transient", "crossings"]
            .map(String::from)
            .into();
    for j in 1..=train.clearances.len() {
        for what in [
            "max",
            "min",
            "amplitude",
            "mean",
            "impacts_drive",
            "impacts_back",
            "clearance_fraction",
            "impact_velocity_max",
            "regime",
        ] {
            head.push(format!("u{j}_{what}"));
        }
    }
    for i in 1..=train.coordinates() {
        for what in ["max", "min", "amplitude"] {
            head.push(format!("q{i}_{what}"));
        }
    }
    head
}

/// A steady state's row under [`steady_columns`].
pub fn steady_row(steady: &TrainSteady) -> Vec<String> {
    let mut row = vec![
        csv_number(steady.omega),
        steady.period.map_or(String::new(), |p| p.to_string()),
        steady.verdict.as_str().to_string(),
        steady.stability.map_or(String::new(), |s| s.as_str().to_string()),
        steady.lyapunov_exponent.map_or(String::new(), csv_number),
        steady.transient.to_string(),
        steady.crossings.to_string(),
    ];
    for u in &steady.clearances {
        let r = &u.rattle;
        row.extend([u.max, u.min, u.amplitude, u.mean, r.impacts_drive, r.impacts_back].map(csv_number));
        row.extend([r.clearance_fraction, r.impact_velocity_max].map(csv_number));
        row.push(r.regime.as_str().to_string());
    }
    for q in &steady.coordinates {
        row.extend([q.max, q.min, q.amplitude].map(csv_number));
    }
    row
}

/// The steady state as CSV.
pub fn steady_csv(train: &Train, steady: &TrainSteady) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainSteady));
    table.row(steady_columns(train)).row(steady_row(steady));
    table.finish()
}

/// One point of a sweep as JSON writes it: the steady state, or the reason there is none.
#[derive(Serialize)]
#[serde(untagged)]
enum Point<'a> {
    Found {
        direction: &'static str,
        #[serde(flatten)]
        steady: Scalars<'a>,
    },
    Failed {
        direction: &'static str,
        omega: f64,
        error: &'a str,
    },
}

#[derive(Serialize)]
struct SweepBody<'a> {
    method: &'static str,
    clearance: usize,
    points: Vec<Point<'a>>,
}

/// A sweep by `method` as JSON: its points in order, the scalar fields those of `clearance`
/// (0-based).
pub fn sweep_json(rows: &[SweepRow], clearance: usize, method: &'static str) -> String {
    to_json(DocumentKind::TrainSweep, &SweepBody { method, clearance: clearance + 1, points: points(rows, clearance) })
}

/// A sweep's rows as JSON writes them.
fn points(rows: &[SweepRow], clearance: usize) -> Vec<Point<'_>> {
    rows.iter()
        .map(|row| match &row.steady {
            Ok(s) => Point::Found { direction: row.direction.as_str(), steady: scalars(s, clearance) },
            Err(e) => Point::Failed { direction: row.direction.as_str(), omega: row.omega, error: e },
        })
        .collect()
}

/// A sweep as CSV: `omega`, `direction` (as a gear pair's sweep), the other steady-state
/// columns and `error` (empty where found).
pub fn sweep_csv(train: &Train, rows: &[SweepRow]) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainSweep));
    let columns = steady_columns(train);
    let width = columns.len();
    let head = ["omega".to_string(), "direction".to_string()].into_iter();
    table.row(head.chain(columns.into_iter().skip(1)).chain(["error".to_string()]));
    for row in rows {
        let mut fields = vec![csv_number(row.omega), row.direction.as_str().to_string()];
        match &row.steady {
            Ok(s) => {
                fields.extend(steady_row(s).into_iter().skip(1));
                fields.push(String::new());
            }
            Err(e) => {
                fields.extend(std::iter::repeat_n(String::new(), width - 1));
                // One field: the reason without commas or quotes to escape.
                fields.push(e.replace([',', '"', '\n'], ";"));
            }
        }
        table.row(fields);
    }
    table.finish()
}

/// One method's entry as `backlash.train_compare/1` writes it.
#[derive(Serialize)]
struct CompareEntry<'a> {
    method: &'a str,
    title: &'a str,
    #[serde(serialize_with = "crate::compare::serialize_result")]
    steady: std::result::Result<Scalars<'a>, &'a str>,
    difference: &'a Option<Vec<super::compare::ClearanceDifference>>,
    seconds: f64,
}

/// A comparison at w as JSON, the steady states' scalar fields those of `clearance`
/// (0-based).
pub fn compare_json(rows: &[TrainComparison], omega: f64, clearance: usize) -> String {
    let methods: Vec<CompareEntry> = rows
        .iter()
        .map(|c| CompareEntry {
            method: &c.method,
            title: &c.title,
            steady: c.steady.as_ref().map(|s| scalars(s, clearance)).map_err(|e| e.as_str()),
            difference: &c.difference,
            seconds: c.seconds,
        })
        .collect();
    #[derive(Serialize)]
    struct Body<'a> {
        omega: f64,
        clearance: usize,
        methods: Vec<CompareEntry<'a>>,
    }
    to_json(DocumentKind::TrainCompare, &Body { omega, clearance: clearance + 1, methods })
}

/// A comparison as CSV: `method`, `exact_check`, `seconds`, the steady-state columns, each
/// clearance's differences from the exact method, and `error` (empty where found).
pub fn compare_csv(train: &Train, rows: &[TrainComparison]) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainCompare));
    let columns = steady_columns(train);
    let width = columns.len();
    let differences: Vec<String> = (1..=train.clearances.len())
        .flat_map(|j| ["d_amplitude", "d_max", "d_min", "d_mean"].map(|what| format!("u{j}_{what}")))
        .collect();
    let head = ["method", "exact_check", "seconds"].map(String::from).into_iter();
    table.row(head.chain(columns).chain(differences.iter().cloned()).chain(["error".to_string()]));
    for c in rows {
        let mut fields = vec![c.method.clone()];
        match &c.steady {
            Ok(s) => {
                fields.push(s.exact_check.as_ref().map_or(String::new(), |k| k.verdict.as_str().to_string()));
                fields.push(csv_number(c.seconds));
                fields.extend(steady_row(s));
                match &c.difference {
                    Some(d) => {
                        fields.extend(d.iter().flat_map(|d| [d.amplitude, d.max, d.min, d.mean].map(csv_number)))
                    }
                    None => fields.extend(std::iter::repeat_n(String::new(), differences.len())),
                }
                fields.push(String::new());
            }
            Err(e) => {
                fields.push(String::new());
                fields.push(csv_number(c.seconds));
                fields.extend(std::iter::repeat_n(String::new(), width + differences.len()));
                fields.push(e.replace([',', '"', '\n'], ";"));
            }
        }
        table.row(fields);
    }
    table.finish()
}

/// A sweep's points, as an object.
#[derive(Serialize)]
struct Points<'a> {
    points: Vec<Point<'a>>,
}

/// One method's entry as `backlash.train_compare_responses/1` writes it.
#[derive(Serialize)]
struct ResponseEntry<'a> {
    method: &'a str,
    title: &'a str,
    #[serde(serialize_with = "crate::compare::serialize_result")]
    sweep: std::result::Result<Points<'a>, &'a str>,
    agreement: &'a Option<super::compare::TrainAgreement>,
    seconds: f64,
}

/// Every method's sweep over `request` against the exact one as JSON, the scalar fields
/// those of `clearance` (0-based).
pub fn compare_responses_json(
    rows: &[TrainResponseComparison],
    request: &crate::response::SweepRequest,
    clearance: usize,
) -> String {
    let methods: Vec<ResponseEntry> = rows
        .iter()
        .map(|c| ResponseEntry {
            method: &c.method,
            title: &c.title,
            sweep: c.rows.as_ref().map(|r| Points { points: points(r, clearance) }).map_err(|e| e.as_str()),
            agreement: &c.agreement,
            seconds: c.seconds,
        })
        .collect();
    #[derive(Serialize)]
    struct Body<'a> {
        from: f64,
        to: f64,
        points: usize,
        clearance: usize,
        methods: Vec<ResponseEntry<'a>>,
    }
    let body = Body { from: request.from, to: request.to, points: request.points, clearance: clearance + 1, methods };
    to_json(DocumentKind::TrainCompareResponses, &body)
}

/// The agreement of every method as CSV, one row a method.
pub fn compare_responses_csv(rows: &[TrainResponseComparison]) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainCompareResponses));
    let head = "method,missed,extra,non_orbits,verified,failed,rows,distance_median,distance_worst,seconds,error";
    table.row(head.split(',').map(String::from));
    let optional = |x: Option<f64>| x.map_or(String::new(), csv_number);
    for c in rows {
        let mut fields = vec![c.method.clone()];
        match (&c.rows, &c.agreement) {
            (_, Some(a)) => {
                fields.extend([csv_number(a.missed), optional(a.extra)]);
                fields.extend([a.non_orbits, a.verified, a.failed, a.rows].map(|n| n.to_string()));
                fields.extend([optional(a.distance_median), optional(a.distance_worst)]);
                fields.extend([csv_number(c.seconds), String::new()]);
            }
            (Ok(r), None) => {
                // The exact method itself: its rows, nothing to agree with.
                let failed = r.iter().filter(|x| x.steady.is_err()).count();
                fields.extend(["", "", "", ""].map(String::from));
                fields.extend([failed.to_string(), r.len().to_string(), String::new(), String::new()]);
                fields.extend([csv_number(c.seconds), String::new()]);
            }
            (Err(e), None) => {
                fields.extend(std::iter::repeat_n(String::new(), 8));
                fields.extend([csv_number(c.seconds), e.replace([',', '"', '\n'], ";")]);
            }
        }
        table.row(fields);
    }
    table.finish()
}

/// The columns of a time response: t, each q_i, each q_i', each u_j.
pub fn time_columns(train: &Train) -> Vec<String> {
    let (n, m) = (train.coordinates(), train.clearances.len());
    let mut head = vec!["t".to_string()];
    head.extend((1..=n).map(|i| format!("q{i}")));
    head.extend((1..=n).map(|i| format!("v{i}")));
    head.extend((1..=m).map(|j| format!("u{j}")));
    head
}

/// A time response's rows under [`time_columns`].
pub fn time_rows(train: &Train, times: &[f64], states: &[TrainState]) -> Vec<Vec<f64>> {
    times
        .iter()
        .zip(states)
        .map(|(t, z)| {
            let mut row = vec![*t];
            row.extend(z.iter());
            row.extend((0..train.clearances.len()).map(|j| train.gap(j, z).0));
            row
        })
        .collect()
}

/// A branch document: the method and the branch.
#[derive(Serialize)]
struct BranchBody<'a> {
    method: &'static str,
    #[serde(flatten)]
    branch: &'a TrainBranch,
}

/// A train's branch as JSON.
pub fn branch_json(branch: &TrainBranch) -> String {
    to_json(DocumentKind::TrainBranch, &BranchBody { method: METHOD, branch })
}

/// A branch row's fields after its parameter.
fn branch_fields(row: &TrainBranchRow) -> Vec<String> {
    orbit_fields(row.period, row.stability, &row.floquet_multipliers, &row.clearances)
}

/// An orbit's fields: period, stability, the largest multiplier's modulus, each clearance's
/// max, min, amplitude, mean and regime.
fn orbit_fields(
    period: u32,
    stability: crate::solution::Stability,
    multipliers: &[[f64; 2]],
    clearances: &[super::steady::ClearanceMeasures],
) -> Vec<String> {
    let largest = multipliers.iter().map(|[re, im]| re.hypot(*im)).fold(0.0, f64::max);
    let mut out = vec![period.to_string(), stability.as_str().to_string(), csv_number(largest)];
    for c in clearances {
        out.extend([c.max, c.min, c.amplitude, c.mean].map(csv_number));
        out.push(c.rattle.regime.as_str().to_string());
    }
    out
}

/// The orbit columns after the parameters: as [`orbit_fields`] writes them.
fn orbit_head(train: &Train) -> Vec<String> {
    let mut head: Vec<String> = ["period", "stability", "multiplier_max"].map(String::from).into();
    for j in 1..=train.clearances.len() {
        for what in ["max", "min", "amplitude", "mean", "regime"] {
            head.push(format!("u{j}_{what}"));
        }
    }
    head
}

/// A train's branch as CSV: a row per point (`parameter` first, its key in a `# parameter:`
/// line, then the branch it is on), then the events and each branch's end as `#` lines.
pub fn branch_csv(branch: &TrainBranch, train: &Train) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainBranch));
    table.comment(&format!("parameter: {}", branch.key));
    table.row(["parameter".to_string(), "branch".to_string()].into_iter().chain(orbit_head(train)));
    for r in &branch.rows {
        table.row([csv_number(r.parameter), r.branch.to_string()].into_iter().chain(branch_fields(r)));
    }
    table.comment("events: kind,clearance,parameter,period,stability,multiplier_max,u1_max,...");
    for e in &branch.events {
        let head = [
            e.kind.as_str().to_string(),
            e.clearance.map_or(String::new(), |j| j.to_string()),
            csv_number(e.parameter),
        ];
        let fields: Vec<String> = head.into_iter().chain(branch_fields(&e.row)).collect();
        table.comment(&fields.join(","));
    }
    for end in &branch.ends {
        table.comment(&format!("end: {end}"));
    }
    table.finish()
}

/// A boundary document: the method and the curves.
#[derive(Serialize)]
struct BoundaryBody<'a> {
    method: &'static str,
    #[serde(flatten)]
    boundary: &'a TrainBoundary,
}

/// A train's threshold curves as JSON.
pub fn boundary_json(boundary: &TrainBoundary) -> String {
    to_json(DocumentKind::TrainBoundary, &BoundaryBody { method: METHOD, boundary })
}

/// A train's threshold curves as CSV: a row per point (`curve` from 1, then `x`, `y` and the
/// orbit's columns), the keys and each curve's ends as `#` lines.
pub fn boundary_csv(boundary: &TrainBoundary, train: &Train) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainBoundary));
    let event = match boundary.clearance {
        Some(j) => format!("{}:{j}", boundary.event.as_str()),
        None => boundary.event.as_str().to_string(),
    };
    table.comment(&format!("event: {event}"));
    table.comment(&format!("x: {}", boundary.x.key));
    table.comment(&format!("y: {}", boundary.y.key));
    table.row(["curve", "x", "y"].map(String::from).into_iter().chain(orbit_head(train)));
    for (i, curve) in boundary.curves.iter().enumerate() {
        for p in &curve.points {
            let head = [(i + 1).to_string(), csv_number(p.x), csv_number(p.y)];
            table.row(head.into_iter().chain(orbit_fields(
                p.period,
                p.stability,
                &p.floquet_multipliers,
                &p.clearances,
            )));
        }
    }
    for (i, curve) in boundary.curves.iter().enumerate() {
        table.comment(&format!("curve {}: ends {} and {}", i + 1, curve.ends[0], curve.ends[1]));
    }
    table.finish()
}

/// The columns of a section point after `lead`: q1..qn, v1..vn, then each clearance's u_J and
/// its rate du_J.
pub(crate) fn section_columns(train: &Train, lead: &[&str]) -> Vec<String> {
    let (n, m) = (train.coordinates(), train.clearances.len());
    let mut head: Vec<String> = lead.iter().map(|s| s.to_string()).collect();
    head.extend((1..=n).map(|i| format!("q{i}")));
    head.extend((1..=n).map(|i| format!("v{i}")));
    head.extend((1..=m).map(|j| format!("u{j}")));
    head.extend((1..=m).map(|j| format!("du{j}")));
    head
}

/// A section point's values under [`section_columns`] (after the lead).
fn section_values(train: &Train, z: &TrainState) -> Vec<f64> {
    let m = train.clearances.len();
    let gaps: Vec<(f64, f64)> = (0..m).map(|j| train.gap(j, z)).collect();
    z.iter().copied().chain(gaps.iter().map(|g| g.0)).chain(gaps.iter().map(|g| g.1)).collect()
}

/// A table document: its method, any fields before the table, the columns and the rows.
#[derive(Serialize)]
struct TableBody {
    method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    omega: Option<f64>,
    columns: Vec<String>,
    rows: Vec<serde_json::Value>,
}

/// A Poincare section of `train` (at its w) by `method`: JSON or CSV rows `n` (from 1) and the
/// point.
pub fn poincare_table(train: &Train, points: &[TrainState], method: &'static str, json: bool) -> String {
    let columns = section_columns(train, &["n"]);
    if json {
        let rows = points
            .iter()
            .enumerate()
            .map(|(i, z)| {
                serde_json::json!(std::iter::once((i + 1) as f64).chain(section_values(train, z)).collect::<Vec<_>>())
            })
            .collect();
        return to_json(DocumentKind::TrainPoincare, &TableBody { method, omega: Some(train.omega), columns, rows });
    }
    let mut table = Table::new(Some(DocumentKind::TrainPoincare));
    table.comment(&format!("omega: {}", csv_number(train.omega)));
    table.row(columns);
    for (i, z) in points.iter().enumerate() {
        table.row(std::iter::once((i + 1).to_string()).chain(section_values(train, z).into_iter().map(csv_number)));
    }
    table.finish()
}

/// A bifurcation diagram of `train` by `method`: JSON or CSV rows `omega`, `direction` and a
/// section point, one a sample.
pub fn bifurcation_table(train: &Train, columns: &[TrainColumn], method: &'static str, json: bool) -> String {
    let head = section_columns(train, &["omega", "direction"]);
    if json {
        let rows = columns
            .iter()
            .flat_map(|c| {
                c.points.iter().map(move |z| {
                    let mut row = vec![serde_json::json!(c.omega), serde_json::json!(c.direction.as_str())];
                    row.extend(section_values(train, z).into_iter().map(|v| serde_json::json!(v)));
                    serde_json::Value::Array(row)
                })
            })
            .collect();
        return to_json(DocumentKind::TrainBifurcation, &TableBody { method, omega: None, columns: head, rows });
    }
    let mut table = Table::new(Some(DocumentKind::TrainBifurcation));
    table.row(head);
    for c in columns {
        for z in &c.points {
            let lead = [csv_number(c.omega), c.direction.as_str().to_string()];
            table.row(lead.into_iter().chain(section_values(train, z).into_iter().map(csv_number)));
        }
    }
    table.finish()
}

/// An attractors document: the method, the clearance whose plane the starts fill (from 1),
/// the grid and the attractors.
#[derive(Serialize)]
struct AttractorsBody<'a> {
    method: &'static str,
    clearance: usize,
    grid: usize,
    #[serde(flatten)]
    found: &'a TrainAttractors,
}

/// A train's attractors as JSON, the starts in clearance `clearance`'s plane (0-based).
pub fn attractors_json(found: &TrainAttractors, clearance: usize, grid: usize) -> String {
    to_json(DocumentKind::TrainAttractors, &AttractorsBody { method: METHOD, clearance: clearance + 1, grid, found })
}

/// A train's attractors as CSV: `share`, then a steady state's columns; the undecided and
/// unbounded shares as `#` lines.
pub fn attractors_csv(train: &Train, found: &TrainAttractors) -> String {
    let mut table = Table::new(Some(DocumentKind::TrainAttractors));
    table.comment(&format!("undecided: {}", csv_number(found.undecided)));
    table.comment(&format!("unbounded: {}", csv_number(found.unbounded)));
    table.row(std::iter::once("share".to_string()).chain(steady_columns(train)));
    for a in &found.attractors {
        table.row(std::iter::once(csv_number(a.share)).chain(steady_row(&a.steady)));
    }
    table.finish()
}

/// A spectrum document: the method, w, the clearance (from 1) and the lines.
#[derive(Serialize)]
struct SpectrumBody {
    method: &'static str,
    omega: f64,
    clearance: usize,
    columns: [&'static str; 4],
    rows: Vec<[f64; 4]>,
}

/// The lines of clearance `clearance`'s u (0-based) up to `limit` rad/s, as JSON or CSV.
pub fn spectrum_table(
    s: &crate::spectrum::Spectrum,
    omega: f64,
    clearance: usize,
    limit: f64,
    method: &'static str,
    json: bool,
) -> String {
    let columns = ["frequency", "order", "amplitude", "phase"];
    let rows = s.rows_up_to(omega, limit);
    if json {
        return to_json(
            DocumentKind::TrainSpectrum,
            &SpectrumBody { method, omega, clearance: clearance + 1, columns, rows },
        );
    }
    let mut table = Table::new(Some(DocumentKind::TrainSpectrum));
    table.comment(&format!("clearance: {}", clearance + 1));
    table.row(columns);
    for r in rows {
        table.row(r.map(csv_number));
    }
    table.finish()
}
