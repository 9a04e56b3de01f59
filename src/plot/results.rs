//! The figure of each command's results: time response, spectrum, frequency response,
//! comparison, Poincare section, bifurcation diagram and map.

use super::{parameter_label, Chart, Figure, Kind, MapFigure, Marker, Series, Stroke, PALETTE};
use backlash::analysis::BifurcationColumn;
use backlash::compare::{Comparison, ResponseComparison};
use backlash::map::{Column, Measure};
use backlash::response::{
    non_orbits, orbit_segments, stability_runs, BifurcationKind, Curve, Direction, FrequencyResponse, SweepPoint,
};
use backlash::spectrum::Spectrum;
use backlash::{Model, State};
use plotters::style::RGBColor;

const GREY: RGBColor = RGBColor(120, 120, 120);
const BLACK: RGBColor = RGBColor(0, 0, 0);
const OMEGA: &str = "excitation frequency ω (rad/s)";
const AMPLITUDE: &str = "amplitude (max − min)/2 of d (rad)";
const DISPLACEMENT: &str = "d = θ1 − θ2 (rad)";

fn number(x: f64) -> String {
    backlash::error::number(x)
}

/// The lines d = b+ and d = -b- where the teeth meet (with no transmission error).
fn contact_levels(model: &Model) -> Vec<Series> {
    if model.drive_clearance + model.back_clearance <= 0.0 {
        return Vec::new();
    }
    let name = if model.transmission_error.is_empty() {
        "contact at d = b+, −b−"
    } else {
        "b+, −b− (contact where d − e crosses them)"
    };
    vec![
        Series::new(name, GREY, Kind::Level(Stroke::Dashed), vec![(0.0, model.drive_clearance)]),
        Series::new("", GREY, Kind::Level(Stroke::Dashed), vec![(0.0, -model.back_clearance)]),
    ]
}

/// d(t), with the clearance marked.
pub fn time(model: &Model, method: &str, times: &[f64], states: &[State]) -> Figure {
    let d: Vec<(f64, f64)> = times.iter().zip(states).map(|(t, z)| (*t, z[0])).collect();
    let mut series = vec![Series::new(format!("d(t), {method}"), PALETTE[0], Kind::Line(Stroke::Solid), d)];
    series.extend(contact_levels(model));
    Figure::Chart(Chart {
        title: format!("Time response at ω = {} rad/s ({method})", number(model.omega)),
        x_label: "time t (s)".into(),
        y_label: DISPLACEMENT.into(),
        series,
        ..Chart::default()
    })
}

/// Lines below this fraction of the largest are round-off, not drawn.
const SPECTRUM_FLOOR: f64 = 1e-10;

/// The spectrum up to `limit` rad/s in decades, the harmonics of ω marked.
pub fn spectrum(method: &str, omega: f64, s: &Spectrum, limit: f64) -> Figure {
    let lines: Vec<(f64, f64)> = s
        .frequencies
        .iter()
        .zip(&s.amplitudes)
        .filter(|(f, _)| **f > 0.0 && **f <= limit)
        .map(|(f, a)| (*f, *a))
        .collect();
    let top = lines.iter().map(|l| l.1).fold(0.0, f64::max);
    let floor = if top > 0.0 { top * SPECTRUM_FLOOR } else { 1e-12 };
    let drawn: Vec<(f64, f64)> = lines.iter().copied().filter(|l| l.1 >= floor).collect();
    let harmonics: Vec<(f64, f64)> = drawn
        .iter()
        .copied()
        .filter(|(f, _)| {
            let k = f / omega;
            (k - k.round()).abs() < 1e-6
        })
        .collect();
    Figure::Chart(Chart {
        title: format!("Spectrum of the steady state at ω = {} rad/s ({method})", number(omega)),
        x_label: "frequency (rad/s)".into(),
        y_label: "one-sided amplitude of d (rad)".into(),
        log_y: true,
        series: vec![
            Series::new(format!("spectral lines, {method}"), PALETTE[0], Kind::Stems, drawn),
            Series::new("harmonics k ω", PALETTE[3], Kind::Points(Marker::Circle), harmonics),
        ],
        x_range: Some((0.0, limit)),
        y_range: Some((floor, (2.0 * top).max(floor * 10.0))),
        ..Chart::default()
    })
}

/// The curves of a frequency response: sweeps up (solid) and down (dashed), a continuation
/// branch stable (solid), unstable (dotted) or of a longer period (long dashes), closed-form
/// branches as markers, and the folds and period doublings located. `who` names the method
/// in the legend; `colour` is its first colour.
pub fn response_series(response: &FrequencyResponse, who: &str, colour: usize) -> Vec<Series> {
    let pick = |c: Curve| -> Vec<&SweepPoint> { response.points.iter().filter(|p| p.curve == c).collect() };
    let (first, second) = (PALETTE[colour % PALETTE.len()], PALETTE[(colour + 1) % PALETTE.len()]);
    let mut out = Vec::new();
    for (direction, stroke, color) in [(Direction::Up, Stroke::Solid, first), (Direction::Down, Stroke::Dashed, second)]
    {
        let points = pick(Curve::Sweep(direction));
        if points.is_empty() {
            continue;
        }
        // Non-orbits and unbounded rows break the line: each stretch is drawn on its own.
        for (i, segment) in orbit_segments(&points).iter().enumerate() {
            let line = segment.iter().map(|p| (p.omega, p.amplitude)).collect();
            let name = if i == 0 { format!("{who}, sweep {}", direction.as_str()) } else { String::new() };
            out.push(Series::new(name, color, Kind::Line(stroke), line));
        }
        let unstable: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.stable == Some(false) && p.is_orbit_or_unchecked())
            .map(|p| (p.omega, p.amplitude))
            .collect();
        if !unstable.is_empty() {
            out.push(Series::new(
                format!("{who}, unstable ({})", direction.as_str()),
                PALETTE[3],
                Kind::Points(Marker::Cross),
                unstable,
            ));
        }
    }
    // Unbounded rows as crosses along the top of the bounded orbits' range.
    let unbounded: Vec<f64> = response.points.iter().filter(|p| p.is_unbounded()).map(|p| p.omega).collect();
    if !unbounded.is_empty() {
        let top = response
            .points
            .iter()
            .filter(|p| p.is_orbit_or_unchecked())
            .map(|p| p.amplitude)
            .filter(|a| a.is_finite())
            .fold(0.0, f64::max);
        let top = if top > 0.0 { top } else { 1.0 };
        out.push(
            Series::new(
                format!("{who}, unbounded (grows without limit)"),
                BLACK,
                Kind::Points(Marker::Cross),
                unbounded.into_iter().map(|w| (w, top)).collect(),
            )
            .off_scale(),
        );
    }
    let mut named = std::collections::HashSet::new();
    // Drawn last, over the bifurcation marks where they start.
    let mut doubled = Vec::new();
    for ((stable, period), run) in stability_runs(&pick(Curve::Branch)) {
        let (what, stroke, color) = match (stable, period) {
            (_, Some(p)) if p > 1 => (format!("period {p}"), Stroke::LongDash, PALETTE[2]),
            (Some(false), _) => ("unstable".to_string(), Stroke::Dotted, PALETTE[3]),
            (None, _) => ("neutral".to_string(), Stroke::Dashed, PALETTE[5]),
            (Some(true), _) => ("stable".to_string(), Stroke::Solid, first),
        };
        let name = if named.insert(what.clone()) { format!("{who}, {what}") } else { String::new() };
        if period.is_some_and(|p| p > 1) {
            // A branch of twice the period is often short (a doubling and back): its points
            // marked too, so the legend's entry is never a curve no one can see.
            doubled.push(Series::new(String::new(), color, Kind::Line(stroke), run.clone()));
            doubled.push(Series::new(name, color, Kind::Dots(Marker::Circle), run));
            continue;
        }
        out.push(Series::new(name, color, Kind::Line(stroke), run));
    }
    for (curve, name, marker, color) in [
        (Curve::InPhase, "in phase (A > 0)", Marker::Circle, first),
        (Curve::OutOfPhase, "out of phase (A < 0)", Marker::Triangle, second),
    ] {
        let points: Vec<(f64, f64)> =
            pick(curve).iter().filter(|p| p.is_orbit_or_unchecked()).map(|p| (p.omega, p.amplitude)).collect();
        if !points.is_empty() {
            out.push(Series::new(format!("{who}, {name}"), color, Kind::Dots(marker), points));
        }
    }
    let none = non_orbits(&response.points);
    if !none.is_empty() {
        let plural = if none.len() == 1 { "point" } else { "points" };
        let name = format!("{who}, {} ({} {plural}, crosses)", super::NON_ORBIT_WORDS, none.len());
        // Answers that are no orbit never set the scale (perturbation's reach A = 20 near
        // resonance, where the orbits stay below 0.3).
        out.push(Series::new(name, GREY, Kind::Points(Marker::Cross), none).of_non_orbits());
    }
    for (kind, name, marker, color) in [
        (BifurcationKind::Fold, "fold", Marker::Triangle, BLACK),
        (BifurcationKind::PeriodDoubling, "period doubling", Marker::Square, PALETTE[4]),
    ] {
        let marks: Vec<(f64, f64)> =
            response.bifurcations.iter().filter(|b| b.kind == kind).map(|b| (b.omega, b.amplitude)).collect();
        if !marks.is_empty() {
            out.push(Series::new(format!("{who}, {name}"), color, Kind::Points(marker), marks));
        }
    }
    out.extend(doubled);
    out
}

/// A frequency response of one method.
pub fn sweep(method: &str, response: &FrequencyResponse) -> Figure {
    Figure::Chart(Chart {
        title: format!("Frequency response ({method})"),
        x_label: OMEGA.into(),
        y_label: AMPLITUDE.into(),
        series: response_series(response, method, 0),
        y_from_zero: true,
        ..Chart::default()
    })
}

/// The way the `i`-th method is drawn: its colour, and a stroke (the fifth a marked line).
fn method_kind(i: usize, samples: usize) -> (RGBColor, Kind) {
    let kind = match Stroke::ALL.get(i) {
        Some(&stroke) => Kind::Line(stroke),
        None => Kind::Marked(Marker::Diamond, (samples / 16).max(1)),
    };
    (PALETTE[i % PALETTE.len()], kind)
}

/// Every method's steady orbit over its measured window and its harmonics, side by side.
pub fn compare(model: &Model, rows: &[Comparison]) -> Figure {
    let period = model.period();
    let mut orbits = Vec::new();
    let mut lines = Vec::new();
    let failed: Vec<&str> = rows.iter().filter(|c| c.steady.is_err()).map(|c| c.method.as_str()).collect();
    for (i, c) in rows.iter().enumerate() {
        let Ok(s) = &c.steady else { continue };
        let d: Vec<(f64, f64)> =
            s.orbit.states.iter().enumerate().map(|(k, z)| (k as f64 * s.orbit.dt / period, z[0])).collect();
        let (color, kind) = method_kind(i, d.len());
        orbits.push(Series::new(c.method.as_str(), color, kind, d));
        let h: Vec<(f64, f64)> = s.harmonics.iter().map(|l| (l.order, l.amplitude)).collect();
        lines.push(Series::new(c.method.as_str(), color, Kind::Points(Marker::ALL[i % Marker::ALL.len()]), h));
    }
    let note = if failed.is_empty() { String::new() } else { format!(" (no result: {})", failed.join(", ")) };
    Figure::Panels(vec![
        Chart {
            title: format!("Steady orbits at ω = {} rad/s{note}", number(model.omega)),
            x_label: "time t / T (excitation periods)".into(),
            y_label: DISPLACEMENT.into(),
            series: orbits,
            ..Chart::default()
        },
        Chart {
            title: "Harmonics of the steady state".into(),
            x_label: "order k (frequency k ω)".into(),
            y_label: "amplitude of d (rad)".into(),
            log_y: true,
            series: lines,
            x_range: Some((0.5, 10.5)),
            ..Chart::default()
        },
    ])
}

/// Every method's frequency response over one range, overlaid, with how each agrees with the
/// exact one in its legend.
pub fn compare_responses(rows: &[ResponseComparison]) -> Figure {
    let mut series = Vec::new();
    let mut failed = Vec::new();
    for (i, c) in rows.iter().enumerate() {
        let Ok(response) = &c.response else {
            failed.push(c.method.as_str());
            continue;
        };
        let who = match c.agreement.filter(|_| c.method != "exact") {
            Some(a) => {
                format!("{} (missed {}, extra {})", c.method, number(a.missed), a.extra.map_or("-".into(), number))
            }
            None => c.method.clone(),
        };
        series.extend(response_series(response, &who, 2 * i));
    }
    let note = if failed.is_empty() { String::new() } else { format!(" (no result: {})", failed.join(", ")) };
    Figure::Chart(Chart {
        title: format!("Frequency responses of every method{note}"),
        x_label: OMEGA.into(),
        y_label: AMPLITUDE.into(),
        series,
        y_from_zero: true,
        ..Chart::default()
    })
}

/// The Poincare points (d, d') once an excitation period.
pub fn poincare(omega: f64, points: &[State]) -> Figure {
    let p = points.iter().map(|z| (z[0], z[1])).collect();
    Figure::Chart(Chart {
        title: format!("Poincaré section at ω = {} rad/s ({} points)", number(omega), points.len()),
        x_label: DISPLACEMENT.into(),
        y_label: "velocity d′ (rad/s)".into(),
        series: vec![Series::new("state at t = n T", PALETTE[0], Kind::Dots(Marker::Circle), p)],
        ..Chart::default()
    })
}

/// The bifurcation diagram: Poincare samples of d against ω, per sweep direction.
pub fn bifurcation(columns: &[BifurcationColumn]) -> Figure {
    let mut series = Vec::new();
    for (direction, marker, color) in
        [(Direction::Up, Marker::Circle, PALETTE[0]), (Direction::Down, Marker::Cross, PALETTE[1])]
    {
        let points: Vec<(f64, f64)> = columns
            .iter()
            .filter(|c| c.direction == direction)
            .flat_map(|c| c.points.iter().map(|z| (c.omega, z[0])))
            .collect();
        if !points.is_empty() {
            series.push(Series::new(format!("sweep {}", direction.as_str()), color, Kind::Dots(marker), points));
        }
    }
    Figure::Chart(Chart {
        title: "Bifurcation diagram: d at t = n T".into(),
        x_label: OMEGA.into(),
        y_label: DISPLACEMENT.into(),
        series,
        ..Chart::default()
    })
}

/// The unit of a map measure.
fn measure_unit(m: Measure) -> &'static str {
    match m {
        Measure::ImpactsDrive | Measure::ImpactsBack => "per excitation period",
        Measure::ImpactVelocityMax => "rad/s",
        Measure::Period => "excitation periods",
        Measure::ClearanceFraction | Measure::Stable | Measure::Stability | Measure::Regime => "-",
        _ => "rad",
    }
}

/// The curves of a gear pair's rattle thresholds, each named by its event, for [`map`].
pub fn threshold_curves(t: &backlash::continuation::Thresholds) -> Vec<(String, Vec<(f64, f64)>)> {
    t.boundaries
        .iter()
        .flat_map(|b| {
            let name = b.event.as_str().replace('_', " ");
            b.curves.iter().map(move |c| (name.clone(), c.points.iter().map(|p| (p.x, p.y)).collect()))
        })
        .collect()
}

/// A map's regime panel (where the regime was measured) and `measure` beside it, with
/// `curves` (each named) drawn over both.
pub fn map(
    title: String,
    axes: (&str, &str),
    grid: (Vec<f64>, Vec<f64>),
    regime: Option<Vec<Option<f64>>>,
    heat: Option<(Column, Vec<Option<f64>>)>,
    curves: Vec<(String, Vec<(f64, f64)>)>,
) -> Figure {
    Figure::Map(MapFigure {
        title,
        x_label: parameter_label(axes.0),
        y_label: parameter_label(axes.1),
        xs: grid.0,
        ys: grid.1,
        regime,
        heat: heat.map(|(c, v)| (format!("{} ({})", c.name(), measure_unit(c.measure)), v)),
        curves,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use backlash::response::{Directions, SweepRequest};

    /// Perturbation on Table 1 with b = 0.1 towards resonance beside the exact sweep's orbits:
    /// its answers that no exact orbit is near reach A = 8 (none of them is an orbit: the
    /// paper's expansion neglects the damping, and its phase is off), the orbits stay below
    /// 0.3. The scale is the orbits'; the crosses beyond it sit at its edge, and the legend
    /// counts them.
    #[test]
    fn a_sweep_figure_is_scaled_to_its_orbits_not_its_non_orbits() {
        let preset = backlash::preset::load("table1_b01", None).unwrap();
        let request = SweepRequest { from: 0.8, to: 1.0, points: 30, directions: Directions::Both };
        let control = backlash::Control::new();
        let response_of = |name: &str| {
            let method = backlash::methods::build_with(name, &[]).unwrap();
            backlash::sweep::frequency_response(method.as_ref(), &preset.model, &request, [0.0, 0.0], &control, &|_| {})
                .unwrap()
        };
        let mut response = response_of("perturbation");
        response.points.extend(response_of("exact").points);
        let orbits = response.points.iter().filter(|p| p.is_orbit_or_unchecked()).map(|p| p.amplitude);
        let top = orbits.fold(0.0, f64::max);
        let none = non_orbits(&response.points);
        let highest = none.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!(top > 0.0 && highest > 10.0 * top, "orbits up to {top}, non-orbits up to {highest}");
        let Figure::Chart(chart) = sweep("perturbation", &response) else { panic!("one chart") };
        let (_, y, placed, beyond) = chart.layout();
        assert!(y.0 <= 0.0 && y.1 >= top && y.1 < 1.2 * top, "y {y:?}, the orbits up to {top}");
        let crosses = chart.series.iter().position(|s| s.non_orbits).unwrap();
        let outside = none.iter().filter(|p| p.1 > y.1 || p.1 < y.0).count();
        assert!(none.iter().any(|p| p.1 > y.1));
        assert_eq!(beyond[crosses], outside);
        assert!(placed[crosses].iter().all(|p| p.1 >= y.0 && p.1 <= y.1), "crosses beyond the scale at its edge");
    }
}
