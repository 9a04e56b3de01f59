//! `e`: what the view shows as CSV files (written atomically) in the export folder, each
//! headed by `#` lines that say what made it: the version, the `backlash ...` command line
//! that reproduces the file, its time span and sampling, the readout's numbers, the method
//! and its settings, the initial state, and the parameters as a preset (that part without its
//! `# ` is a preset file). The compare view writes every method's response and the table.

use super::app::{App, View};
use super::jobs::{DIAGRAM_SAMPLES, DIAGRAM_TRANSIENT, SECTION_POINTS, SECTION_TRANSIENT, TIME_PERIODS, TIME_SAMPLES};
use super::reproduce::command;
use crate::files::write_atomic;
use anyhow::Result;
use backlash::response::SweepPoint;
use std::fmt::Write;

/// What made an export, as `#` lines: in the compare view every method's settings.
pub fn header(app: &App) -> String {
    let line = |settings: &backlash::methods::Settings| {
        let values: Vec<String> =
            settings.specs.iter().zip(&settings.values).map(|(spec, v)| format!("{}={v}", spec.key)).collect();
        format!("# method {}: {}\n", settings.method, values.join(" "))
    };
    let [d0, v0] = app.initial();
    let mut out = format!("# backlash {}\n", env!("CARGO_PKG_VERSION"));
    if app.view() == View::Compare {
        (0..backlash::METHODS.len()).for_each(|i| out.push_str(&line(app.settings_of(i))));
    } else {
        out.push_str(&line(app.method_settings()));
    }
    let _ = writeln!(out, "# initial state d0 = {d0:?}, v0 = {v0:?}");
    // The readout's numbers, as the view shows them.
    let readout = super::render::readout::lines(app, 100);
    if !readout.is_empty() {
        let _ = writeln!(out, "# readout: {}", readout.join("; "));
    }
    let _ = writeln!(out, "# the parameters, as a preset:");
    let preset = backlash::preset::to_toml(&app.as_preset(&app.preset().name)).unwrap_or_default();
    for line in preset.lines() {
        let _ = writeln!(out, "# {line}");
    }
    out
}

fn sweep_csv(points: &[SweepPoint]) -> String {
    let mut table = backlash::format::Table::new(None);
    table.row(backlash::response::SWEEP_COLUMNS);
    for p in points {
        table.row(p.csv_fields());
    }
    table.finish()
}

/// The sweep flags of the view's range.
fn range(app: &App) -> Vec<String> {
    let r = app.sweep();
    vec![format!("--from={:?}", r.from), format!("--to={:?}", r.to), format!("--points={}", r.points)]
}

/// The files for the view shown: name suffix, the `#` lines of that file alone (its command
/// line, span and sampling) and the CSV body.
pub(super) fn files(app: &App) -> Result<Vec<(String, String, String)>> {
    let reproduce = |cmd: &str, settings: Option<&backlash::methods::Settings>, extra: &[String]| {
        format!("# reproduce: {}\n", command(app, cmd, settings, extra))
    };
    let mut out = Vec::new();
    match app.view() {
        View::Compare => {
            let Some(rows) = app.comparison() else { anyhow::bail!("nothing to export yet") };
            let mut table =
                String::from("method,amplitude,difference,missed,extra,non_orbits,verified,rows,distance_median,distance_worst,h1,h2,h3,period,stable,error\n");
            for (i, c) in rows.iter().enumerate() {
                // Over the range: what the method's response says, even where it refused at w.
                let entry = app.curve_entry(i);
                let count = entry
                    .and_then(|e| e.result.response.as_ref().ok())
                    .map_or(String::new(), |r| r.points.len().to_string());
                let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:?}"));
                let agreement = entry.and_then(|e| e.agreement).map_or(format!(",,,,{count},,"), |a| {
                    format!(
                        "{:?},{},{},{},{count},{},{}",
                        a.missed,
                        opt(a.extra),
                        a.non_orbits,
                        a.verified,
                        opt(a.distance_median),
                        opt(a.distance_worst)
                    )
                });
                match &c.steady {
                    Ok(s) => {
                        let h = |k: usize| s.harmonics.get(k).map_or(String::new(), |l| format!("{:?}", l.amplitude));
                        let _ = writeln!(
                            table,
                            "{},{:?},{},{agreement},{},{},{},{},{},",
                            c.method,
                            s.amplitude,
                            c.difference.map_or(String::new(), |d| format!("{:?}", d.amplitude)),
                            h(0),
                            h(1),
                            h(2),
                            s.period.map_or(String::new(), |p| p.to_string()),
                            s.stable.map_or(String::new(), |b| b.to_string()),
                        );
                    }
                    Err(e) => {
                        let _ = writeln!(table, "{},,,{agreement},,,,,,\"{}\"", c.method, e.replace('"', "'"));
                    }
                }
                if let Some(Ok(response)) = app.curve_entry(i).map(|e| &e.result.response) {
                    let head = reproduce("sweep", Some(app.settings_of(i)), &range(app));
                    out.push((format!("sweep-{}", c.method), head, sweep_csv(&response.points)));
                }
            }
            out.push(("compare".into(), reproduce("compare", None, &range(app)), table));
        }
        View::Poincare => {
            let Some((points, _)) = app.section() else { anyhow::bail!("nothing to export yet") };
            let mut text = String::from("d,v\n");
            for p in points {
                let _ = writeln!(text, "{:?},{:?}", p[0], p[1]);
            }
            let extra = [format!("--periods={SECTION_POINTS}"), format!("--transient={SECTION_TRANSIENT}")];
            let head = reproduce("poincare", None, &extra);
            out.push(("poincare".into(), head, text));
        }
        View::Bifurcation => {
            let Some((columns, _)) = app.diagram() else { anyhow::bail!("nothing to export yet") };
            let mut text = String::from("omega,direction,d,v\n");
            for c in columns {
                for p in &c.points {
                    let _ = writeln!(text, "{:?},{},{:?},{:?}", c.omega, c.direction.as_str(), p[0], p[1]);
                }
            }
            let mut extra = range(app);
            extra.extend([format!("--periods={DIAGRAM_SAMPLES}"), format!("--transient={DIAGRAM_TRANSIENT}")]);
            out.push(("bifurcation".into(), reproduce("bifurcation", None, &extra), text));
        }
        View::Map => {
            let Some(rows) = app.map_rows().filter(|r| !r.is_empty()) else { anyhow::bail!("nothing to export yet") };
            let mut text = String::new();
            let mut head = String::new();
            if let Some(map) = app.map_view() {
                let (x, y, direction) = (&map.spec.x, &map.spec.y, map.spec.direction.as_str());
                let _ = writeln!(text, "# map: x {x} y {y} direction {direction}");
                let extra = [format!("--x={x}"), format!("--y={y}"), format!("--direction={direction}")];
                head = reproduce("map", Some(app.method_settings()), &extra);
            }
            if !app.map_complete() {
                let _ = writeln!(
                    text,
                    "# incomplete: {} of {} rows",
                    rows.len(),
                    app.map_view().map_or(0, |m| m.spec.rows())
                );
            }
            text.push_str(&crate::map_text::cells_csv(
                rows,
                &backlash::map::Measure::ALL.map(backlash::map::Column::pair),
            ));
            out.push(("map".into(), head, text));
        }
        View::Main | View::Gear => {
            let Some(main) = app.main_result() else { anyhow::bail!("nothing to export yet") };
            let mut time = String::from("t,d,v\n");
            for (t, s) in main.times.iter().zip(&main.states) {
                let _ = writeln!(time, "{t:?},{:?},{:?}", s[0], s[1]);
            }
            let (first, last) = (main.times.first().copied().unwrap_or(0.0), main.times.last().copied().unwrap_or(0.0));
            let dt = if main.times.len() > 1 { (last - first) / (main.times.len() - 1) as f64 } else { 0.0 };
            let mut head = format!(
                "# time span t = {first:?} .. {last:?}: {} samples, dt = {dt:?} ({})\n",
                main.times.len(),
                if main.transient { "from the initial state" } else { "the periodic approximation repeated" }
            );
            let settings = Some(app.method_settings());
            if main.transient {
                let extra = [format!("--periods={TIME_PERIODS:?}"), format!("--samples-per-period={TIME_SAMPLES}")];
                head.push_str(&reproduce("time", settings, &extra));
            } else {
                head.push_str(&reproduce("steady", settings, &[]));
            }
            out.push(("time".into(), head, time));
            let s = &main.spectrum;
            let mut spectrum = String::from("frequency,amplitude,phase\n");
            for ((f, a), p) in s.frequencies.iter().zip(&s.amplitudes).zip(&s.phases) {
                let _ = writeln!(spectrum, "{f:?},{a:?},{p:?}");
            }
            let span = format!(
                "# spectrum of the steady orbit: {} samples, dt = {:?}\n",
                main.steady.orbit.states.len(),
                main.steady.orbit.dt
            );
            out.push(("spectrum".into(), span + &reproduce("spectrum", settings, &[]), spectrum));
            if let Some(curve) = app.curve().filter(|c| !c.points.is_empty()) {
                out.push(("sweep".into(), reproduce("sweep", settings, &range(app)), sweep_csv(curve.points)));
            }
            // The exact branch where the chart shows it whole (the message says when it is not).
            if let Some(branch) = app.exact_branch().and_then(|b| b.branch).filter(|_| app.branch_shown()) {
                let r = app.sweep();
                let param = [format!("--param=omega={:?}:{:?}", r.from, r.to)];
                out.push(("branch".into(), reproduce("branch", None, &param), branch.to_csv()));
            }
        }
    }
    if let Some(found) = app.attractors() {
        let mut text =
            String::from("amplitude,period,stability,multiplier_max,lyapunov_exponent,share,start_d,start_v\n");
        for a in found {
            let s = &a.steady;
            let multiplier =
                s.floquet_multipliers.as_ref().map(|m| m.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max));
            let _ = writeln!(
                text,
                "{:?},{},{},{},{},{:?},{:?},{:?}",
                s.amplitude,
                s.period.map_or(String::new(), |p| p.to_string()),
                s.stability.map_or("", |x| x.as_str()),
                multiplier.map_or(String::new(), |m| format!("{m:?}")),
                s.lyapunov_exponent.map_or(String::new(), |l| format!("{l:?}")),
                a.share,
                a.start[0],
                a.start[1]
            );
        }
        let extra = [format!("--grid={}", super::jobs::ATTRACTOR_GRID)];
        out.push((
            "attractors".into(),
            reproduce("steady", Some(app.method_settings()), &[vec!["--all".to_string()], extra.to_vec()].concat()),
            text,
        ));
    }
    Ok(out)
}

/// Writes what the view shows; returns the file paths.
pub fn export(app: &App) -> Result<Vec<String>> {
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let stem = format!("backlash-{}-{stamp}", app.method_settings().method);
    let head = header(app);
    let mut written = Vec::new();
    for (suffix, own, body) in files(app)? {
        let path = app.export_dir().join(format!("{stem}-{suffix}.csv"));
        // The version line first, then what this file alone needs to be made again.
        let (first, rest) = head.split_once('\n').unwrap_or((head.as_str(), ""));
        write_atomic(&path, format!("{first}\n{own}{rest}{body}").as_bytes())?;
        written.push(path.display().to_string());
    }
    Ok(written)
}
