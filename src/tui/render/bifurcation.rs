//! The bifurcation diagram over the sweep range: at each w the Poincare samples of the
//! steady motion, continued from the neighbouring frequency, the up sweep above the down
//! sweep (each a chart of braille dots), drawn as the columns come; a click sets w. The bulk
//! of the points sets the y scale, those beyond are counted on the border.

use super::super::app::App;
use super::super::jobs::{Lane, DIAGRAM_SAMPLES};
use super::axes::{bulk, draw_plot};
use super::number::fit;
use super::plot::{Axis, Mark, Plot, Series};
use super::{placeholder, Screen};
use backlash::response::Direction;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::Frame;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let title = "Bifurcation diagram";
    let Some((columns, done)) = app.diagram().filter(|(c, _)| !c.is_empty()) else {
        let why = if app.busy(Lane::Map) { "computing the first columns…" } else { "no diagram yet" };
        return placeholder(frame, app, area, title, why);
    };
    let theme = app.theme();
    let dots = |direction: Direction| -> Vec<(f64, f64)> {
        columns
            .iter()
            .filter(|c| c.direction == direction)
            .flat_map(|c| c.points.iter().map(|p| (c.omega, p[0])))
            .collect()
    };
    let (up, down) = (dots(Direction::Up), dots(Direction::Down));
    let omega = app.model().omega;
    // The bulk of the points sets the scale; those beyond are counted on the border.
    let (y, clipped) = bulk(up.iter().chain(&down).map(|p| p.1));
    let x = (app.sweep().from.min(app.sweep().to).min(omega), app.sweep().from.max(app.sweep().to).max(omega));
    let progress = match app.progress(Lane::Map) {
        Some((d, t)) if !done => format!("{d}/{t} columns"),
        _ => format!("{DIAGRAM_SAMPLES} samples a column"),
    };
    let cursor = fit(omega, 9).map_or("ω".to_string(), |w| format!("ω = {w}"));
    let [top, bottom] = Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    for (name, word, points, part) in
        [("diagram up", "up sweep", up, top), ("diagram down", "down sweep", down, bottom)]
    {
        let mut parts = vec![format!("{title} · {word}"), progress.clone(), "d at t = nT".into()];
        if clipped {
            parts.push("scaled to the bulk".into());
        }
        let plot = Plot::new(name, parts)
            .short(word)
            .x(Axis::fit(x.0, x.1).title("ω"))
            .y(Axis::fit(y.0, y.1))
            .series(Series::new(cursor.clone(), theme.cursor, Mark::Rule('┊'), vec![(omega, 0.0)]))
            .series(Series::new("", theme.series_color(0), Mark::Dots, points).counted('⠂'));
        draw_plot(frame, app, screen, plot, part);
    }
}
