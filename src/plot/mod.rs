//! Figures for reports: `--plot FILE.svg|FILE.png` on the commands, and `backlash figures`.
//! Drawn with plotters; text uses the DejaVu Sans bundled in `assets/fonts` (through
//! ab_glyph), so no system font is needed, and PNG files are encoded by `png`. Every output
//! is written atomically.

mod chart;
pub mod continuation;
mod grid;
pub mod paper;
pub mod results;
pub mod train;

pub use chart::{Chart, Kind, Marker, Series, Stroke};
pub use grid::MapFigure;

use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// DejaVu Sans 2.37 from Debian's fonts-dejavu-core (license in `assets/fonts/LICENSE`).
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The family every text of a figure asks for.
const FAMILY: &str = "sans-serif";

fn register_font() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if !ok {
        bail!("the bundled font cannot be read");
    }
    Ok(())
}

/// A figure: one chart, charts side by side or one above the other, or a map.
pub enum Figure {
    Chart(Chart),
    Panels(Vec<Chart>),
    Rows(Vec<Chart>),
    Map(MapFigure),
}

/// The legend words of a series of points no exact orbit is near.
pub const NON_ORBIT_WORDS: &str = "no exact orbit near";

impl Figure {
    /// The legend entries of its points that no exact orbit is near, for the figure's notes.
    pub fn non_orbit_notes(&self) -> Vec<String> {
        let charts: Vec<&Chart> = match self {
            Figure::Chart(c) => vec![c],
            Figure::Panels(cs) | Figure::Rows(cs) => cs.iter().collect(),
            Figure::Map(_) => Vec::new(),
        };
        charts.iter().flat_map(|c| &c.series).filter(|s| s.non_orbits).map(|s| s.name.clone()).collect()
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        match self {
            Figure::Chart(c) => c.draw(root),
            Figure::Panels(charts) | Figure::Rows(charts) => {
                let n = charts.len().max(1);
                let layout = if matches!(self, Figure::Rows(_)) { (n, 1) } else { (1, n) };
                let areas = root.split_evenly(layout);
                // Text is read at the figure's size: a third of a figure must not get a third
                // of its text (Fig. 6's rows had 9 px text at 1000 x 700).
                let (w, h) = root.dim_in_pixel();
                let whole = chart::Scale::of(w, h);
                charts.iter().zip(&areas).try_for_each(|(c, a)| {
                    let (pw, ph) = a.dim_in_pixel();
                    let own = chart::Scale::of(pw, ph);
                    let text = (whole.text * 3 / 4).max(own.text);
                    c.draw_scaled(a, chart::Scale { text, title: text * 13 / 10, ..own })
                })
            }
            Figure::Map(m) => m.draw(root),
        }
    }
}

/// The two file types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileType {
    Svg,
    Png,
}

impl FileType {
    pub fn extension(self) -> &'static str {
        match self {
            FileType::Svg => "svg",
            FileType::Png => "png",
        }
    }
}

/// Where a figure goes and how large it is, checked before any work.
#[derive(Debug, Clone)]
pub struct Target {
    pub path: String,
    pub file_type: FileType,
    pub size: (u32, u32),
}

/// Sides of a figure in pixels.
const SIDE: std::ops::RangeInclusive<u32> = 100..=10_000;

/// `WxH`, each side 100 to 10000 pixels; `what` names the option.
pub fn parse_size(text: &str, what: &str) -> Result<(u32, u32)> {
    let bad = || anyhow::anyhow!("{what} `{text}`: expected WxH in pixels, each 100 to 10000 (as 1000x700)");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if !SIDE.contains(&w) || !SIDE.contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

impl Target {
    /// From `--plot FILE` and `--plot-size WxH`; None without a file.
    pub fn new(plot: Option<&str>, size: &str) -> Result<Option<Target>> {
        let Some(path) = plot else { return Ok(None) };
        let extension = Path::new(path).extension().map(|e| e.to_string_lossy().to_lowercase());
        let file_type = match extension.as_deref() {
            Some("svg") => FileType::Svg,
            Some("png") => FileType::Png,
            _ => bail!("--plot {path}: the name must end in .svg or .png, which says the file type"),
        };
        Ok(Some(Target { path: path.to_string(), file_type, size: parse_size(size, "--plot-size")? }))
    }

    /// Draws `figure` and writes it atomically.
    pub fn save(&self, figure: &Figure) -> Result<()> {
        self.prepare(figure)?.commit()
    }

    /// The figure drawn and written to its temporary file, not yet in place: `commit` puts it
    /// there (dropped, it is removed).
    pub fn prepare(&self, figure: &Figure) -> Result<crate::files::Destination> {
        use std::io::Write;
        let bytes = render(figure, self.file_type, self.size)?;
        let mut out = crate::files::Destination::create(Path::new(&self.path))?;
        // The error names the file already.
        out.write_all(&bytes)?;
        Ok(out)
    }
}

/// The figure as the bytes of an SVG or PNG file.
pub fn render(figure: &Figure, file_type: FileType, (w, h): (u32, u32)) -> Result<Vec<u8>> {
    register_font()?;
    match file_type {
        FileType::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, (w, h)).into_drawing_area();
                figure.draw(&root)?;
                root.present()?;
            }
            Ok(text.into_bytes())
        }
        FileType::Png => {
            let mut pixels = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                figure.draw(&root)?;
                root.present()?;
            }
            let mut bytes = Vec::new();
            let mut encoder = png::Encoder::new(&mut bytes, w, h);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().context("cannot encode the PNG")?;
            writer.write_image_data(&pixels).context("cannot encode the PNG")?;
            writer.finish().context("cannot encode the PNG")?;
            Ok(bytes)
        }
    }
}

/// Colour-blind-safe colours (Okabe and Ito), in the order curves take them.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// The unit of a model parameter (the model is the paper's: angles in rad, time in s,
/// forces as torque over inertia).
pub fn parameter_unit(key: &str) -> &'static str {
    match key {
        "omega" => "rad/s",
        "inertia" => "kg m²",
        "stiffness" => "N m/rad",
        "damping" => "N m s/rad",
        "mean_force" | "amplitude" => "rad/s²",
        "half_backlash" | "drive_clearance" | "back_clearance" => "rad",
        _ => "-",
    }
}

/// A parameter's axis label: the quantity's name, its symbol and unit (`mean force Fm
/// (rad/s²)`), never the internal key.
pub fn parameter_label(key: &str) -> String {
    // A key of no gear-pair parameter (a train's, `mesh.2.half_backlash`) is its own label, as
    // `--set` takes it: its unit is not known here.
    let Ok(info) = backlash::model::parameter(key) else { return key.to_string() };
    let symbol = if info.symbol == "w" { "ω" } else { info.symbol };
    format!("{} {symbol} ({})", info.short, parameter_unit(key))
}
