//! The Poincare section: the state once every excitation period, from the initial state
//! after a transient, as braille dots (so the folds of a strange attractor show), drawn as
//! the points come.

use super::super::app::App;
use super::super::jobs::{Lane, SECTION_POINTS, SECTION_TRANSIENT};
use super::axes::{draw_plot, extent};
use super::number::fit;
use super::phase::walls;
use super::plot::{Axis, Mark, Plot, Series};
use super::{placeholder, Screen};
use backlash::model::MeshStiffness;
use ratatui::layout::Rect;
use ratatui::Frame;

/// Which flow gives the section.
pub fn flow_name(app: &App) -> &'static str {
    if matches!(app.model().mesh, MeshStiffness::Fourier(_)) {
        "tight integration (Fourier k(t))"
    } else {
        "exact flow"
    }
}

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let title = "Poincaré section";
    let Some((points, done)) = app.section().filter(|(p, _)| !p.is_empty()) else {
        let why = format!("running {SECTION_TRANSIENT} periods of transient from (d0, v0)…");
        let why = if app.busy(Lane::Map) { why.as_str() } else { "no section yet" };
        return placeholder(frame, app, area, title, why);
    };
    let theme = app.theme();
    let dots: Vec<(f64, f64)> = points.iter().map(|s| (s[0], s[1])).collect();
    let (x, y) = extent(dots.iter().copied());
    let count =
        if done { format!("{} points", points.len()) } else { format!("{}/{SECTION_POINTS} points", points.len()) };
    let omega = fit(app.model().omega, 9).map_or(String::new(), |w| format!("ω = {w}"));
    let mut plot = Plot::new(
        "section",
        vec![
            title.to_string(),
            omega,
            count,
            "d' over d at t = nT".to_string(),
            format!("after {SECTION_TRANSIENT} periods"),
            flow_name(app).to_string(),
        ],
    )
    .short("Poincaré")
    .x(Axis::fit(x.0, x.1).title("d"))
    .y(Axis::fit(y.0, y.1));
    if let Some(w) = walls(app, x, y) {
        plot = plot.series(w);
    }
    plot = plot.series(Series::new("", theme.series_color(0), Mark::Dots, dots));
    draw_plot(frame, app, screen, plot, area);
}
