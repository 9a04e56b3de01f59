//! `backlash figures`: the figures of Farshidianfar, Moeenfard & Rafsanjani (2008) remade
//! with this program (Figs. 2-4 fs and its fits, 6 and 12 time responses, 7, 8 and 13 spectra,
//! 9-11 Ritz against the exact frequency response, 14 harmonic balance with its stability),
//! a comparison of the five methods and a regime map, with an index.md that says what each
//! shows and how to get its data.

use super::{results, Chart, Figure, FileType, Kind, Marker, Series, Stroke, PALETTE};
use anyhow::{bail, Context as _, Result};
use backlash::compare::{all_methods, compare};
use backlash::continuation::{thresholds, ContinuationSettings, ParameterRange};
use backlash::fit::{default_range, fit_restoring};
use backlash::map::{self, Axis, MapSpec, Measure};
use backlash::methods::build_with;
use backlash::preset;
use backlash::response::{Directions, FrequencyResponse, SweepRequest};
use backlash::spectrum::{spectrum, Window};
use backlash::sweep::frequency_response;
use backlash::{Control, Model, Start};
use rayon::prelude::*;
use std::path::Path;

/// The file type of `figures`.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    Svg,
    Png,
}

#[derive(clap::Args, Debug)]
pub struct FiguresArgs {
    /// The folder the figures and index.md go to (made if missing).
    #[arg(long, value_name = "DIR")]
    pub output: String,
    #[arg(long, value_enum, default_value = "svg")]
    pub format: FigureFormat,
    /// Each figure's size in pixels (100 to 10000 each way).
    #[arg(long, value_name = "WxH", default_value = "1000x700")]
    pub size: String,
    /// Frequencies of each frequency response (2 to 100000).
    #[arg(long, default_value_t = 200, allow_hyphen_values = true)]
    pub points: usize,
    /// The regime map's grid, XxY cells (each 2 to 1000).
    #[arg(long, value_name = "XxY", default_value = "120x60")]
    pub map_size: String,
}

/// Frequencies of the frequency responses.
const RANGE: (f64, f64) = (0.2, 2.0);
/// The frequencies of the time responses (Figs. 6, 12) and of the spectra (Figs. 7, 8, 13).
const TIME_OMEGAS: [f64; 3] = [0.5, 0.8, 1.2];
const SPECTRUM_OMEGA: f64 = 0.7;
/// The time responses run from rest to this time (s).
const TIME_END: f64 = 150.0;
/// The regime map's mean force range (rad/s^2).
const MAP_FORCE: (f64, f64) = (0.0, 0.05);

/// Computes one figure from what the figures share.
type Make = Box<dyn Fn(&Shared) -> Result<Figure> + Send + Sync>;

/// One figure of the set: its file stem, heading, caption and the command that gives its data.
struct Entry {
    stem: &'static str,
    heading: &'static str,
    caption: String,
    command: String,
    make: Make,
}

/// What several figures share, computed once.
struct Shared {
    case: Model,
    table1_b1: Model,
    points: usize,
    map_size: (usize, usize),
    exact: FrequencyResponse,
    /// The regime map's progress, one per cell.
    control: Control,
}

fn model(name: &str) -> Result<Model> {
    Ok(preset::load(name, None)?.model)
}

fn request(points: usize, directions: Directions) -> SweepRequest {
    SweepRequest { from: RANGE.0, to: RANGE.1, points, directions }
}

fn response(method: &str, options: &[(&str, &str)], model: &Model, points: usize) -> Result<FrequencyResponse> {
    let method = build_with(method, options)?;
    Ok(frequency_response(
        method.as_ref(),
        model,
        &request(points, Directions::Both),
        [0.0, 0.0],
        &Control::new(),
        &|_| {},
    )?)
}

/// Figs. 2-4: fs, and its least-squares polynomials of the given orders.
fn restoring(model: &Model, orders: &[u32], title: &str) -> Result<Figure> {
    let range = default_range(model);
    let d: Vec<f64> = (0..=400).map(|i| -range + 2.0 * range * i as f64 / 400.0).collect();
    let mut series = vec![Series::new(
        "fs(d)",
        PALETTE[0],
        Kind::Line(Stroke::Solid),
        d.iter().map(|&x| (x, model.restoring(x))).collect(),
    )];
    for (i, &order) in orders.iter().enumerate() {
        let fit = fit_restoring(model, range, order)?;
        let name = format!("least-squares fit of order {order} on ±{}", backlash::error::number(range));
        let points = d.iter().map(|&x| (x, fit.value(x))).collect();
        series.push(Series::new(name, PALETTE[i + 1], Kind::Line(Stroke::ALL[i + 1]), points));
    }
    let knots = [-model.back_clearance, model.drive_clearance].map(|b| (b, model.restoring(b)));
    series.push(Series::new("stage changes d = ±b", PALETTE[6], Kind::Points(Marker::Circle), knots.to_vec()));
    Ok(Figure::Chart(Chart {
        title: title.into(),
        x_label: "d = θ1 − θ2 (rad)".into(),
        y_label: "fs(d) (rad)".into(),
        series,
        ..Chart::default()
    }))
}

/// Figs. 6 and 12: time responses from rest at several frequencies, one panel each.
fn times(model: &Model, method: &str) -> Result<Figure> {
    let m = build_with(method, &[])?;
    let t: Vec<f64> = (0..=3000).map(|i| TIME_END * i as f64 / 3000.0).collect();
    let mut charts = Vec::new();
    for w in TIME_OMEGAS {
        let here = Model { omega: w, ..model.clone() };
        let states = m.time_response(&here, [0.0, 0.0], &t, &Control::new())?;
        let Figure::Chart(chart) = results::time(&here, method, &t, &states) else {
            bail!("a time response is one chart")
        };
        charts.push(chart);
    }
    Ok(Figure::Rows(charts))
}

/// Figs. 7, 8 and 13: the spectrum of the steady state. The paper's perturbation result at
/// w = 0.7 is no orbit of the system (the exact check finds none within its tolerance): Fig. 8
/// still shows its spectrum, as the paper does, from its series over two periods, and says so.
fn steady_spectrum(model: &Model, method: &str) -> Result<Figure> {
    let here = Model { omega: SPECTRUM_OMEGA, ..model.clone() };
    let solver = build_with(method, &[])?;
    let (d, dt, window, who) = match solver.steady(&here, &Start::default(), &Control::new()) {
        Ok(state) => {
            let d: Vec<f64> = state.orbit.states.iter().map(|z| z[0]).collect();
            let window = if state.period.is_some() { Window::Rectangular } else { Window::Hann };
            (d, state.orbit.dt, window, method.to_string())
        }
        Err(backlash::Error::Unsupported { reason, .. }) if !solver.capabilities().transient => {
            let n = 2 * backlash::solution::SAMPLES_PER_PERIOD;
            let dt = 2.0 * here.period() / n as f64;
            let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
            let states = solver.time_response(&here, [0.0, 0.0], &times, &Control::new())?;
            let verdict = reason.split(':').next().unwrap_or("no exact orbit near its answer").to_string();
            (states.iter().map(|z| z[0]).collect(), dt, Window::Rectangular, format!("{method}; {verdict}"))
        }
        Err(e) => return Err(e.into()),
    };
    Ok(results::spectrum(&who, SPECTRUM_OMEGA, &spectrum(&d, dt, window), 6.0 * SPECTRUM_OMEGA))
}

/// Figs. 9-11 and 14: a method's frequency response over the exact sweeps.
fn against_exact(c: &Shared, method: &str, options: &[(&str, &str)], title: &str) -> Result<Figure> {
    let mine = response(method, options, &c.case, c.points)?;
    let mut series = results::response_series(&c.exact, "exact", 5);
    for s in &mut series {
        s.color = plotters::style::RGBColor(150, 150, 150);
    }
    series.extend(results::response_series(&mine, method, 0));
    Ok(Figure::Chart(Chart {
        title: title.into(),
        x_label: "excitation frequency ω (rad/s)".into(),
        y_label: "amplitude (max − min)/2 of d (rad)".into(),
        series,
        y_from_zero: true,
        ..Chart::default()
    }))
}

fn regime_map(c: &Shared) -> Result<Figure> {
    let (nx, ny) = c.map_size;
    let spec =
        MapSpec::new(Axis::new("omega", RANGE.0, RANGE.1, nx)?, Axis::new("mean_force", MAP_FORCE.0, MAP_FORCE.1, ny)?);
    let exact = build_with("exact", &[])?;
    let rows: Vec<usize> = (0..ny).collect();
    let (mut regime, mut amplitude) = (vec![None; nx * ny], vec![None; nx * ny]);
    map::rows(&c.case, exact.as_ref(), &spec, &rows, &c.control, &mut |row| {
        for (i, cell) in row.cells.iter().enumerate() {
            if let Ok(p) = &cell.steady {
                regime[row.index * nx + i] = Measure::Regime.value(p);
                amplitude[row.index * nx + i] = Measure::Amplitude.value(p);
            }
        }
        Ok(())
    })?;
    let title = "Rattle regimes of the steady state (exact, rows swept up in ω) and their thresholds".to_string();
    let x = ParameterRange::new("omega", RANGE.0, RANGE.1, &c.case)?;
    let y = ParameterRange::new("mean_force", MAP_FORCE.0, MAP_FORCE.1, &c.case)?;
    // Curves need not be finer than the map they are drawn over.
    let settings = ContinuationSettings { max_points: 16 * nx.max(ny).max(10), ..ContinuationSettings::default() };
    let curves = thresholds(&c.case, &x, &y, [0.0, 0.0], &settings, &Control::new())?;
    Ok(results::map(
        title,
        ("omega", "mean_force"),
        (spec.x.values(), spec.y.values()),
        Some(regime),
        Some((backlash::map::Column::pair(Measure::Amplitude), amplitude)),
        results::threshold_curves(&curves),
    ))
}

fn entries(points: usize, (nx, ny): (usize, usize)) -> Vec<Entry> {
    let sweep = |method: &str, opts: &str| {
        format!("backlash sweep --preset table1_b01 --method {method}{opts} --from 0.2 --to 2 --points {points} --direction both")
    };
    let e = |stem, heading, caption: &str, command: String, make: Make| Entry {
        stem,
        heading,
        caption: caption.to_string(),
        command,
        make,
    };
    vec![
        e("fig02_restoring", "Fig. 2: the restoring function", "fs(d) of Table 1 with b = 1: stiffness α = 0.25 inside the clearance |d| ≤ b, 1 in tooth contact.", "backlash steady --preset table1_b1 (the model; fs is eq. 9)".into(), Box::new(|c| restoring(&c.table1_b1, &[], "Fig. 2: the restoring function fs(d) (α = 0.25, b = 1)"))),
        e("fig03_polynomial_fits", "Fig. 3: polynomial fits of fs", "fs and its least-squares fits of order 5 (Fig. 3a) and 3 (Fig. 3b) over three clearances, as the paper's Ritz variants use them.", "backlash steady --preset table1_b1 --method ritz --opt force=poly5 (details.fit)".into(), Box::new(|c| restoring(&c.table1_b1, &[5, 3], "Fig. 3: fs and its fifth- and third-order fits"))),
        e("fig04_linear_fit", "Fig. 4: the linear fit of fs", "fs and its least-squares straight line: the equivalent linear system of Fig. 11.", "backlash steady --preset table1_b1 --method ritz --opt force=poly1".into(), Box::new(|c| restoring(&c.table1_b1, &[1], "Fig. 4: fs and its linear fit"))),
        e("fig06_time_exact", "Fig. 6: time responses, exact method", "d(t) from rest at ω = 0.5, 0.8 and 1.2 rad/s by the exact stage-by-stage solution; the dashed lines are the contact boundaries ±b.", format!("backlash time --preset table1_b01 --omega 0.8 --t-end {TIME_END}"), Box::new(|c| times(&c.case, "exact"))),
        e("fig07_spectrum_exact", "Fig. 7: spectrum, exact method", "The one-sided spectrum of the steady state at ω = 0.7 rad/s in decades: the harmonics k ω (circles) that the exact method resolves.", "backlash spectrum --preset table1_b01 --omega 0.7 --up-to 6".into(), Box::new(|c| steady_spectrum(&c.case, "exact"))),
        e("fig08_spectrum_perturbation", "Fig. 8: spectrum, perturbation method", "The same spectrum by second-order Lindstedt-Poincaré: only the first, third and fifth harmonics, as the paper says. At ω = 0.7 this answer is no orbit of the system (the exact check finds the nearest exact orbit 10 % away in its mean and amplitude), and the title says so.", "backlash spectrum --preset table1_b01 --omega 0.7 --up-to 6 --method perturbation".into(), Box::new(|c| steady_spectrum(&c.case, "perturbation"))),
        e("fig09_ritz_poly5", "Fig. 9: Ritz with the fifth-order fit", "The Ritz frequency response with fs replaced by its fifth-order fit (colours), over the exact up and down sweeps (grey).", sweep("ritz", " --opt force=poly5"), Box::new(|c| against_exact(c, "ritz", &[("force", "poly5")], "Fig. 9: Ritz (fifth-order fit of fs) against the exact method"))),
        e("fig10_ritz_poly3", "Fig. 10: Ritz with the third-order fit", "As Fig. 9 with the cubic fit.", sweep("ritz", " --opt force=poly3"), Box::new(|c| against_exact(c, "ritz", &[("force", "poly3")], "Fig. 10: Ritz (third-order fit of fs) against the exact method"))),
        e("fig11_ritz_linear", "Fig. 11: the equivalent linear system", "As Fig. 9 with the linear fit: the equivalent linear system misses the hardening and the jumps.", sweep("ritz", " --opt force=poly1"), Box::new(|c| against_exact(c, "ritz", &[("force", "poly1")], "Fig. 11: Ritz (linear fit of fs) against the exact method"))),
        e("fig12_time_integration", "Fig. 12: time responses, time integration", "As Fig. 6 by adaptive Dormand-Prince with event location at |d| = b (the paper's Simulink model).", format!("backlash time --preset table1_b01 --omega 0.8 --t-end {TIME_END} --method integration"), Box::new(|c| times(&c.case, "integration"))),
        e("fig13_spectrum_integration", "Fig. 13: spectrum, time integration", "As Fig. 7 by time integration: the same harmonics as the exact method.", "backlash spectrum --preset table1_b01 --omega 0.7 --up-to 6 --method integration".into(), Box::new(|c| steady_spectrum(&c.case, "integration"))),
        e("fig14_hbm_branch", "Fig. 14: harmonic balance", "The harmonic-balance branch (25 harmonics) by arc-length continuation: stable parts solid, unstable dotted, folds as triangles, period doublings as squares and the branch of twice the period long-dashed; the exact sweeps in grey.", sweep("hbm", ""), Box::new(|c| against_exact(c, "hbm", &[], "Fig. 14: harmonic balance with its stability against the exact method"))),
        e("compare_methods", "The five methods at one frequency", "Every method's steady orbit at ω = 0.7 rad/s (left) and its harmonics (right); methods differ by line style or marker as well as colour.", "backlash compare --preset table1_b01 --omega 0.7".into(), Box::new(|c| {
            let here = Model { omega: SPECTRUM_OMEGA, ..c.case.clone() };
            Ok(results::compare(&here, &compare(&here, &Start::default(), &all_methods(), &Control::new())))
        })),
        e("regime_map", "Regime map", &format!("The rattle regime (no impact, single- or double-sided impacts) and the amplitude over ω and the mean force, {nx} x {ny} exact steady states, each row swept up in ω."), format!("backlash map --preset table1_b01 --x omega=0.2:2:{nx} --y mean_force={}:{}:{ny} --measure amplitude,regime", MAP_FORCE.0, MAP_FORCE.1), Box::new(regime_map)),
    ]
}

/// `XxY` cells of the regime map, each 2 to 1000.
fn parse_map_size(text: &str) -> Result<(usize, usize)> {
    let bad = || anyhow::anyhow!("--map-size `{text}`: expected XxY, each 2 to 1000 (as 120x60)");
    let (x, y) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (x, y): (usize, usize) = (x.trim().parse().map_err(|_| bad())?, y.trim().parse().map_err(|_| bad())?);
    if !(2..=1000).contains(&x) || !(2..=1000).contains(&y) {
        return Err(bad());
    }
    Ok((x, y))
}

/// The figures; `control` counts the regime map's cells (the longest part by far at large
/// `--map-size`), for a progress bar.
pub fn run(a: &FiguresArgs, control: &Control) -> Result<()> {
    let size = super::parse_size(&a.size, "--size")?;
    let map_size = parse_map_size(&a.map_size)?;
    if !(2..=100_000).contains(&a.points) {
        bail!("--points {}: allowed 2 to 100000", a.points);
    }
    let file_type = match a.format {
        FigureFormat::Svg => FileType::Svg,
        FigureFormat::Png => FileType::Png,
    };
    let dir = Path::new(&a.output);
    if dir.exists() && !dir.is_dir() {
        bail!("--output {}: not a folder", dir.display());
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the folder {}", dir.display()))?;
    // The index says the set is incomplete until every figure is written: an interrupted or
    // failed run never leaves new figures under an old index that does not describe them.
    let incomplete = format!(
        "# Figures (incomplete)\n\nA `backlash figures` run (backlash {}) began writing this set and did not \
         finish: the figures here may be missing, or mix this run's with an older one's. Run it again.\n",
        env!("CARGO_PKG_VERSION")
    );
    crate::files::write_atomic(&dir.join("index.md"), incomplete.as_bytes())?;
    let case = model("table1_b01")?;
    let exact = response("exact", &[], &case, a.points)?;
    let context =
        Shared { case, table1_b1: model("table1_b1")?, points: a.points, map_size, exact, control: control.clone() };
    let entries = entries(a.points, map_size);
    let ext = file_type.extension();
    // Each figure is computed and drawn on its own; the first error stops the set. Its points
    // that no exact orbit is near go in its notes.
    let notes: Vec<Vec<String>> = entries
        .par_iter()
        .map(|e| -> Result<Vec<String>> {
            let figure = (e.make)(&context).with_context(|| format!("figure {}", e.stem))?;
            let bytes = super::render(&figure, file_type, size)?;
            crate::files::write_atomic(&dir.join(format!("{}.{ext}", e.stem)), &bytes)?;
            Ok(figure.non_orbit_notes())
        })
        .collect::<Result<_>>()?;
    let mut index =
        format!(
        "# Figures\n\nMade by `backlash figures --output {} --format {ext} --size {}x{} --points {} --map-size {}x{}` \
         (backlash {}). The model is the preset `table1_b01` (the paper's Table 1 with b = 0.1, the strongly \
         non-linear case) except in Figs. 2-4, which show `table1_b1` (b = 1). Each figure's data comes from the \
         command under it.\n",
        a.output, size.0, size.1, a.points, map_size.0, map_size.1, env!("CARGO_PKG_VERSION")
    );
    for (e, notes) in entries.iter().zip(&notes) {
        let notes = if notes.is_empty() {
            String::new()
        } else {
            format!("\n\nNot orbits of the system, by the exact check: {}.", notes.join("; "))
        };
        index.push_str(&format!(
            "\n## {}\n\n![{}]({}.{ext})\n\n{}{notes}\n\nData: `{}`\n",
            e.heading, e.heading, e.stem, e.caption, e.command
        ));
    }
    crate::files::write_atomic(&dir.join("index.md"), index.as_bytes())
}
