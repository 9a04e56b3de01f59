//! A map figure: the regime map coloured by regime with its key, and beside it one measure
//! coloured on a scale with its colour bar.

use super::chart::{tick, Scale};
use super::FAMILY;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// The regimes' colours and names, by code (backlash::map::regime_code).
const REGIMES: [(RGBColor, &str); 4] = [
    (RGBColor(86, 180, 233), "no impact"),
    (RGBColor(230, 159, 0), "single-sided impacts"),
    (RGBColor(170, 30, 30), "double-sided impacts"),
    (RGBColor(20, 20, 20), "unbounded (parametric instability)"),
];
/// Cells without a value (no steady state found there).
const EMPTY: RGBColor = RGBColor(205, 205, 205);

/// Viridis at nine even stops (perceptually even, readable in grey and by the colour-blind).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let at = t * (VIRIDIS.len() - 1) as f64;
    let i = (at.floor() as usize).min(VIRIDIS.len() - 2);
    let f = at - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A map's values, row-major (row = y index, then x).
#[derive(Debug, Clone)]
pub struct MapFigure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// The regime code of each cell, None where no steady state was found.
    pub regime: Option<Vec<Option<f64>>>,
    /// A measure's label and value in each cell.
    pub heat: Option<(String, Vec<Option<f64>>)>,
    /// Curves drawn over every panel (the rattle thresholds): a name and the points of each
    /// line, lines of one name drawn alike.
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
}

/// The line style of the i-th kind of curve over a map: colours that stand out of both the
/// regime colours and viridis, and a dash pattern of their own.
const CURVE_STYLES: [(RGBColor, u32); 4] =
    [(RGBColor(255, 255, 255), 0), (RGBColor(0, 0, 0), 6), (RGBColor(230, 30, 140), 3), (RGBColor(255, 140, 0), 10)];

/// The edges of cells centred on `values`.
fn edges(values: &[f64]) -> Vec<f64> {
    match values {
        [] => vec![0.0, 1.0],
        [only] => {
            let half = if *only == 0.0 { 0.5 } else { 0.05 * only.abs() };
            vec![only - half, only + half]
        }
        _ => {
            let n = values.len();
            let mut out = vec![values[0] - 0.5 * (values[1] - values[0])];
            out.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            out.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
            out
        }
    }
}

impl MapFigure {
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (w, h) = root.dim_in_pixel();
        let scale = Scale::of(w, h);
        let root = root.titled(&self.title, (FAMILY, scale.title))?;
        // The curves' key in a strip of its own under the panels: it hides no cell.
        let root = if self.curves.is_empty() {
            root
        } else {
            let (h_root, _) = (root.dim_in_pixel().1, ());
            let (top, strip) = root.split_vertically(h_root.saturating_sub(3 * scale.text));
            self.curve_key(&strip, &scale)?;
            top
        };
        let panels = usize::from(self.regime.is_some()) + usize::from(self.heat.is_some());
        let areas = root.split_evenly((1, panels.max(1)));
        let mut areas = areas.iter();
        if let (Some(codes), Some(area)) = (&self.regime, areas.next()) {
            let (map, key) = area.split_horizontally(area.dim_in_pixel().0 * 72 / 100);
            let colour = |c: Option<f64>| c.and_then(|c| REGIMES.get(c as usize)).map_or(EMPTY, |r| r.0);
            self.cells(&map, "regime", codes, &colour, &scale)?;
            let mut entries: Vec<(RGBColor, &str)> =
                REGIMES.iter().enumerate().filter(|(i, _)| codes.contains(&Some(*i as f64))).map(|(_, r)| *r).collect();
            if codes.iter().any(Option::is_none) {
                entries.push((EMPTY, "no steady state"));
            }
            key_entries(&key, &entries, &scale)?;
        }
        if let (Some((label, values)), Some(area)) = (&self.heat, areas.next()) {
            let (map, bar) = area.split_horizontally(area.dim_in_pixel().0 * 74 / 100);
            let finite = values.iter().flatten().filter(|v| v.is_finite());
            let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            let (lo, hi) = if lo.is_finite() { (lo, if hi > lo { hi } else { lo + 1.0 }) } else { (0.0, 1.0) };
            let colour = |v: Option<f64>| v.filter(|v| v.is_finite()).map_or(EMPTY, |v| viridis((v - lo) / (hi - lo)));
            self.cells(&map, label, values, &colour, &scale)?;
            colour_bar(&bar, (lo, hi), &scale)?;
        }
        Ok(())
    }

    /// The cells coloured by `colour`, on axes of the map's parameters.
    fn cells<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        values: &[Option<f64>],
        colour: &dyn Fn(Option<f64>) -> RGBColor,
        scale: &Scale,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let (xe, ye) = (edges(&self.xs), edges(&self.ys));
        let mut chart = ChartBuilder::on(area)
            .caption(caption, (FAMILY, scale.text * 11 / 10))
            .margin(scale.text)
            .x_label_area_size(scale.text * 3)
            .y_label_area_size(scale.text * 5)
            .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FAMILY, scale.text))
            .axis_desc_style((FAMILY, scale.text))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        let nx = self.xs.len();
        let cells = (0..self.ys.len()).flat_map(|j| (0..nx).map(move |i| (i, j)));
        chart.draw_series(cells.map(|(i, j)| {
            let value = values.get(j * nx + i).copied().flatten();
            Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], colour(value).filled())
        }))?;
        let names = self.curve_names();
        for (name, points) in &self.curves {
            let k = names.iter().position(|n| n == name).unwrap_or(0);
            let (color, dash) = CURVE_STYLES[k % CURVE_STYLES.len()];
            let style = color.stroke_width(scale.line);
            let inside: Vec<(f64, f64)> =
                points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            if dash == 0 {
                chart.draw_series(std::iter::once(PathElement::new(inside, style)))?;
            } else {
                let size = dash * scale.line;
                chart.draw_series(std::iter::once(DashedPathElement::new(inside, size, size, style)))?;
            }
        }
        Ok(())
    }

    /// The names of the curves in the order they are styled.
    fn curve_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        for (name, _) in &self.curves {
            if !names.contains(&name.as_str()) {
                names.push(name);
            }
        }
        names
    }

    /// One entry a curve kind, side by side: a sample of its line and its name.
    fn curve_key<DB: DrawingBackend>(&self, strip: &DrawingArea<DB, Shift>, scale: &Scale) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let s = scale.text as i32;
        let mut x = 2 * s;
        let y = s;
        strip.draw(&Text::new("thresholds:", (x, y - s / 2), (FAMILY, scale.text).into_font()))?;
        x += 7 * s;
        for (k, name) in self.curve_names().iter().enumerate() {
            let (color, dash) = CURVE_STYLES[k % CURVE_STYLES.len()];
            // A grey backdrop so white and black lines both show.
            strip.draw(&Rectangle::new(
                [(x - s / 4, y - s / 2), (x + 3 * s + s / 4, y + s / 2)],
                RGBColor(150, 150, 150).filled(),
            ))?;
            let style = color.stroke_width(scale.line.max(2));
            let line = vec![(x, y), (x + 3 * s, y)];
            if dash == 0 {
                strip.draw(&PathElement::new(line, style))?;
            } else {
                strip.draw(&DashedPathElement::new(line, dash * scale.line, dash * scale.line, style))?;
            }
            strip.draw(&Text::new(name.to_string(), (x + 4 * s, y - s / 2), (FAMILY, scale.text).into_font()))?;
            x += 5 * s + (name.len() as i32) * s * 6 / 10;
        }
        Ok(())
    }
}

/// A key: a filled square and a name per entry, from the top of `area`.
fn key_entries<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(RGBColor, &str)],
    scale: &Scale,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let s = scale.text as i32;
    area.draw(&Text::new("regime", (s / 2, 3 * s), (FAMILY, scale.text).into_font()))?;
    for (n, (colour, name)) in entries.iter().enumerate() {
        let y = 5 * s + n as i32 * 2 * s;
        area.draw(&Rectangle::new([(s / 2, y), (s / 2 + s, y + s)], colour.filled()))?;
        area.draw(&Rectangle::new([(s / 2, y), (s / 2 + s, y + s)], BLACK.stroke_width(1)))?;
        area.draw(&Text::new(name.to_string(), (2 * s, y), (FAMILY, scale.text * 9 / 10).into_font()))?;
    }
    Ok(())
}

/// A vertical colour bar over \[lo, hi\] with its ticks; the panel's title names its quantity
/// (a rotated label beside the ticks was cut at the figure's edge).
fn colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, (lo, hi): (f64, f64), scale: &Scale) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(scale.text * 3)
        .margin_bottom(scale.text * 4)
        .margin_left(scale.text / 2)
        .right_y_label_area_size(scale.text * 6)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FAMILY, scale.text))
        .axis_desc_style((FAMILY, scale.text))
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    let steps = 128;
    chart.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new([(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))], viridis(0.5 * (a + b)).filled())
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_centred_and_viridis_runs_end_to_end() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[2.0]), vec![1.9, 2.1]);
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }
}
