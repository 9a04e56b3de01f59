//! The gear pair itself (the paper's Figs. 2-4): the restoring function fs(u), u = d - e,
//! with the clearance and the stages' breakpoints marked and the polynomial fits that the
//! perturbation method or a polynomial Ritz force use (or the cubic and quintic of Figs. 3-4
//! for the other methods); and the mesh stiffness k(t) and transmission error e(t) over one
//! excitation period. Nothing here needs the worker: it is all closed form.

use super::super::app::App;
use super::axes::{draw_plot, extent};
use super::number::fit;
use super::plot::{Axis, Mark, Plot, Series, Stroke};
use super::Screen;
use backlash::fit::{default_range, fit_restoring, PolynomialFit};
use backlash::model::MeshStiffness;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::Frame;

/// Samples of a curve over its range.
const SAMPLES: usize = 400;

/// The fits to draw, by name: the selected method's own, else those of the paper's figures.
fn fits(app: &App) -> Result<Vec<(String, PolynomialFit)>, String> {
    let model = app.model();
    if !model.is_symmetric() {
        return Err("an odd polynomial cannot fit an asymmetric fs".into());
    }
    let settings = app.method_settings();
    // The method's own fit where it has one (its range: the settings', else its answer's).
    let chosen: Vec<(u32, f64, String)> = backlash::methods::info(settings.method)
        .ok()
        .and_then(|info| (info.hooks.fit)(settings))
        .map(|fit| {
            let solved = fit.answer_range.and_then(|key| app.main_result()?.steady.details.get(key)?.as_f64());
            let range = fit.range.or(solved).unwrap_or_else(|| default_range(model));
            vec![(fit.order, range, fit.label)]
        })
        .unwrap_or_default();
    let chosen = if chosen.is_empty() {
        let range = default_range(model);
        vec![(3, range, "cubic fit".to_string()), (5, range, "quintic fit".to_string())]
    } else {
        chosen
    };
    chosen
        .into_iter()
        .map(|(order, range, name)| fit_restoring(model, range, order).map(|f| (name, f)).map_err(|e| e.to_string()))
        .collect()
}

fn draw_restoring(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let theme = app.theme();
    let model = app.model();
    let fs = model.restoring_function();
    let fitted = fits(app);
    let fit_range = fitted.as_ref().ok().and_then(|f| f.iter().map(|(_, p)| p.range).reduce(f64::max));
    let reach = fs.knots.iter().fold(0.0f64, |m, k| m.max(k.abs())) * 1.5;
    let reach = reach.max(fit_range.unwrap_or(0.0)).max(3.0 * model.reach_scale());
    let u = |i: usize| -reach + 2.0 * reach * i as f64 / SAMPLES as f64;
    let curve: Vec<(f64, f64)> = (0..=SAMPLES).map(|i| (u(i), fs.value(u(i)))).collect();
    let (x, y) = extent(curve.iter().copied());
    let mut plot = Plot::new("restoring", vec!["Restoring function fs(u)".to_string(), "u = d - e".into()])
        .short("fs(u)")
        .x(Axis::fit(x.0, x.1).title("u"))
        .y(Axis::fit(y.0, y.1));
    // The breakpoints: the clearance and every stage.
    let span = (y.1 - y.0).max(1e-300) * 10.0;
    let mut walls = Vec::new();
    for k in &fs.knots {
        walls.extend([(*k, y.0 - span), (*k, y.1 + span), (f64::NAN, f64::NAN)]);
    }
    if !walls.is_empty() {
        plot = plot.series(Series::new("breakpoints", theme.band, Mark::Line(Stroke::Dotted), walls).guide());
    }
    plot = plot.series(Series::new("fs", theme.series_color(0), Mark::Line(Stroke::Solid), curve));
    match &fitted {
        Ok(list) => {
            for (k, (name, f)) in list.iter().enumerate() {
                // Over its own range: that is what the method fits.
                let points: Vec<(f64, f64)> = (0..=SAMPLES)
                    .map(|i| -f.range + 2.0 * f.range * i as f64 / SAMPLES as f64)
                    .map(|d| (d, f.value(d)))
                    .collect();
                let stroke = [Stroke::Dashed, Stroke::DashDot][k % 2];
                plot = plot.series(Series::new(name.clone(), theme.series_color(k + 2), Mark::Line(stroke), points));
            }
        }
        Err(e) => plot.title.push(format!("no fit: {e}")),
    }
    draw_plot(frame, app, screen, plot, area);
}

/// A function of t over one excitation period.
fn draw_periodic(
    frame: &mut Frame,
    app: &App,
    screen: &mut Screen,
    area: Rect,
    (name, title, short, note): (&'static str, &str, &str, String),
    f: &dyn Fn(f64) -> f64,
) {
    let theme = app.theme();
    let period = app.model().period();
    let points: Vec<(f64, f64)> =
        (0..=SAMPLES).map(|i| period * i as f64 / SAMPLES as f64).map(|t| (t, f(t))).collect();
    let (x, y) = extent(points.iter().copied());
    let plot = Plot::new(name, vec![title.to_string(), note, "one period".into()])
        .short(short)
        .x(Axis::fit(x.0, x.1).title("t"))
        .y(Axis::fit(y.0.min(0.0), y.1.max(0.0)))
        .series(Series::new("", theme.series_color(1), Mark::Line(Stroke::Solid), points));
    draw_plot(frame, app, screen, plot, area);
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let [left, right] = Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(area);
    draw_restoring(frame, app, screen, left);
    let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
    let model = app.model().clone();
    let n = |x: f64| fit(x, 6).unwrap_or_default();
    let kind = match &model.mesh {
        MeshStiffness::Constant => "constant".to_string(),
        MeshStiffness::Fourier(terms) => format!("{} terms", terms.len()),
        MeshStiffness::Rectangular { contact_ratio, stiffness_ratio } => {
            format!("ε = {}, r = {}", n(*contact_ratio), n(*stiffness_ratio))
        }
    };
    let z = format!("z = {}", model.mesh_order);
    draw_periodic(frame, app, screen, top, ("mesh", "Mesh stiffness k(t)", "k(t)", kind), &|t| model.mesh_stiffness(t));
    let note = if model.transmission_error.is_empty() { "none".to_string() } else { z };
    draw_periodic(frame, app, screen, bottom, ("error", "Transmission error e(t)", "e(t)", note), &|t| {
        model.transmission_error_at(t)[0]
    });
}
