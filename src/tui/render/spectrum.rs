//! The spectrum of the steady response, amplitude in decades, the harmonics of w labelled.

use super::super::app::App;
use super::axes::draw_plot;
use super::number::fit;
use super::plot::ticks::Tick;
use super::plot::{Axis, Mark, Plot, Series};
use super::{placeholder, Screen};
use ratatui::layout::Rect;
use ratatui::Frame;

/// Decades shown below the largest line.
const DECADES: i32 = 8;

pub fn draw(frame: &mut Frame, app: &App, screen: &mut Screen, area: Rect) {
    let Some(main) = app.main_result() else {
        return placeholder(frame, app, area, "Spectrum", "computing…");
    };
    let theme = app.theme();
    let w = app.model().omega;
    let s = &main.spectrum;
    // Harmonics 0..=K of w on the x axis, labelled at each k w, past the highest order
    // that drives the motion (an excitation harmonic, or the mesh's e(t) terms).
    let model = app.model();
    let driven = model.harmonics.iter().map(|h| h.order).max().unwrap_or(1);
    let mesh = model.transmission_error.iter().map(|t| t.order * model.mesh_order).max().unwrap_or(0);
    let base = if area.width >= 40 { 8 } else { 5 };
    let top_order = (base as u32).max(driven.max(mesh) + 1) as usize;
    let biggest = s.amplitudes.iter().skip(1).cloned().fold(1e-300, f64::max).log10().ceil() as i32;
    let floor = biggest - DECADES;
    let bars: Vec<(f64, f64)> = s
        .frequencies
        .iter()
        .zip(&s.amplitudes)
        .map(|(f, a)| (f / w, a.max(1e-300).log10()))
        .filter(|(x, y)| *x > 0.0 && *x <= top_order as f64 + 0.5 && *y > floor as f64)
        .collect();
    let orders: Vec<Tick> = (0..=top_order)
        .map(|k| Tick { value: k as f64, label: if k == 0 { "0".into() } else { format!("{k}ω") } })
        .collect();
    let note = if main.full_spectrum { "" } else { "main components only" };
    let sub = main.steady.subharmonic_half.amplitude;
    // Against the largest line: with the excitation at 2w and up, the w line is round-off too.
    let largest = main.steady.harmonics.iter().map(|l| l.amplitude).fold(1e-300, f64::max);
    let half =
        if sub > 1e-9 * largest { fit(sub, 9).map_or(String::new(), |t| format!("ω/2 {t}")) } else { String::new() };
    let updating = if app.main_is_current() { "" } else { "updating…" };
    let plot = Plot::new("spectrum", vec!["Spectrum |D|".to_string(), updating.into(), half, note.to_string()])
        .short("|D|")
        .x(Axis::fixed([0.0, top_order as f64 + 0.5]).ticks(orders))
        .y(Axis::decades(floor, biggest))
        .series(Series::new("", theme.series_color(app.method()), Mark::Bars, bars));
    draw_plot(frame, app, screen, plot, area);
}
