//! Colour themes: `themes/*.toml` compiled in, overridable by files of the same name in the
//! user's folder; `mono` when NO_COLOR is set.

use backlash::preset::{from_toml, line_of, read_text};
use backlash::{Error, Result};
use ratatui::style::{Color, Modifier, Style};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::str::FromStr;

const BUILT_IN: &[(&str, &str)] = &[
    ("dark", include_str!("../../themes/dark.toml")),
    ("light", include_str!("../../themes/light.toml")),
    ("xterm256", include_str!("../../themes/xterm256.toml")),
    ("ansi16", include_str!("../../themes/ansi16.toml")),
    ("mono", include_str!("../../themes/mono.toml")),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ThemeFile {
    name: String,
    #[serde(default)]
    description: String,
    colors: ColorsFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ColorsFile {
    background: String,
    foreground: String,
    muted: String,
    border: String,
    accent: String,
    selection: String,
    error: String,
    warning: String,
    ok: String,
    band: String,
    up: String,
    down: String,
    unstable: String,
    cursor: String,
    series: Vec<String>,
}

/// A loaded theme.
#[derive(Debug, Clone, PartialEq)]
pub struct Theme {
    pub name: String,
    pub description: String,
    pub background: Color,
    pub foreground: Color,
    pub muted: Color,
    pub border: Color,
    pub accent: Color,
    pub selection: Color,
    pub error: Color,
    pub warning: Color,
    pub ok: Color,
    pub band: Color,
    pub up: Color,
    pub down: Color,
    pub unstable: Color,
    pub cursor: Color,
    pub series: Vec<Color>,
    /// No colours at all: emphasis by modifiers only.
    pub monochrome: bool,
}

impl Theme {
    pub fn base(&self) -> Style {
        Style::default().fg(self.foreground).bg(self.background)
    }

    /// Text in a colour on the theme's background (every cell gets it, so a light theme
    /// never shows the terminal's own background through).
    pub fn fg(&self, color: Color) -> Style {
        Style::default().fg(color).bg(self.background)
    }

    /// The focused row or active tab.
    pub fn selected(&self) -> Style {
        if self.monochrome {
            Style::default().add_modifier(Modifier::REVERSED)
        } else {
            Style::default().bg(self.selection).fg(self.accent).add_modifier(Modifier::BOLD)
        }
    }

    pub fn title(&self) -> Style {
        self.fg(self.accent).add_modifier(Modifier::BOLD)
    }

    /// The colour of series i: the theme's own while they last, then each of them again with
    /// its hue turned (by the golden angle each round, so no two rounds meet), so a sixth method
    /// has a colour of its own. Named colours (the 16-colour and mono themes) repeat: there the
    /// marks tell the series apart.
    pub fn series_color(&self, i: usize) -> Color {
        let n = self.series.len();
        let (base, round) = (self.series[i % n], i / n);
        if round == 0 {
            return base;
        }
        match base {
            Color::Rgb(r, g, b) => {
                // At the theme colour's own luminance: the same contrast on the background.
                let turned = turn_hue([r, g, b], 137.507_764 * round as f64);
                let [r, g, b] = with_luminance(turned, relative_luminance([r, g, b]));
                Color::Rgb(r, g, b)
            }
            // The 6x6x6 cube of the 256 colours: its axes turned, a hue turned by thirds.
            Color::Indexed(k @ 16..=231) => {
                let c = k - 16;
                let (r, g, b) = (c / 36, c / 6 % 6, c % 6);
                let (r, g, b) = match round % 3 {
                    1 => (g, b, r),
                    2 => (b, r, g),
                    _ => (5 - r, 5 - g, 5 - b),
                };
                Color::Indexed(16 + 36 * r + 6 * g + b)
            }
            other => other,
        }
    }
}

/// A refused value of a theme file, with the line it is on.
fn invalid(text: &str, origin: &str, key: &str, message: String) -> Error {
    Error::Invalid { origin: origin.to_string(), line: line_of(text, key), source: Box::new(Error::Input(message)) }
}

/// Parses theme text; `origin` names the file in errors.
pub fn parse(text: &str, origin: &str) -> Result<Theme> {
    let file: ThemeFile = from_toml(text, origin)?;
    let color = |field: &str, value: &str| -> Result<Color> {
        Color::from_str(value.trim()).map_err(|_| {
            let key = field.split('[').next().unwrap_or(field);
            invalid(text, origin, key, format!(
                "colors.{field} = \"{value}\" is not a colour: use a name (red, lightblue), #rrggbb, an index 0-255 or reset"
            ))
        })
    };
    let c = &file.colors;
    if c.series.is_empty() {
        return Err(invalid(text, origin, "series", "colors.series needs at least one colour".into()));
    }
    let all_reset = [&c.foreground, &c.accent, &c.up, &c.down].iter().all(|s| s.trim() == "reset");
    Ok(Theme {
        name: file.name.clone(),
        description: file.description.clone(),
        background: color("background", &c.background)?,
        foreground: color("foreground", &c.foreground)?,
        muted: color("muted", &c.muted)?,
        border: color("border", &c.border)?,
        accent: color("accent", &c.accent)?,
        selection: color("selection", &c.selection)?,
        error: color("error", &c.error)?,
        warning: color("warning", &c.warning)?,
        ok: color("ok", &c.ok)?,
        band: color("band", &c.band)?,
        up: color("up", &c.up)?,
        down: color("down", &c.down)?,
        unstable: color("unstable", &c.unstable)?,
        cursor: color("cursor", &c.cursor)?,
        series: c.series.iter().enumerate().map(|(i, s)| color(&format!("series[{i}]"), s)).collect::<Result<_>>()?,
        monochrome: all_reset,
    })
}

/// Built-in themes with user files merged in (same name replaces), and the errors of user
/// files that could not be read.
pub fn load_all(dir: Option<&Path>) -> (Vec<Theme>, Vec<String>) {
    // A test parses every built-in theme, so none is skipped in a released build.
    let mut themes: Vec<Theme> =
        BUILT_IN.iter().filter_map(|(name, text)| parse(text, &format!("built-in theme {name}")).ok()).collect();
    let mut errors = Vec::new();
    if let Some(entries) = dir.and_then(|d| std::fs::read_dir(d).ok()) {
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        paths.sort();
        for path in paths {
            let origin = path.display().to_string();
            match read_text(&path).and_then(|t| parse(&t, &origin)) {
                Ok(theme) => match themes.iter_mut().find(|t| t.name == theme.name) {
                    Some(slot) => *slot = theme,
                    None => themes.push(theme),
                },
                Err(e) => errors.push(e.to_string()),
            }
        }
    }
    (themes, errors)
}

/// The theme to start with: NO_COLOR forces `mono`; else the requested one, else `dark`.
pub fn initial_index(themes: &[Theme], requested: Option<&str>, no_color: bool) -> std::result::Result<usize, String> {
    if no_color {
        return Ok(themes.iter().position(|t| t.name == "mono").unwrap_or(0));
    }
    match requested {
        None => Ok(0),
        Some(name) => themes.iter().position(|t| t.name == name).ok_or_else(|| {
            let names: Vec<&str> = themes.iter().map(|t| t.name.as_str()).collect();
            format!("unknown theme `{name}`; valid: {}", names.join(", "))
        }),
    }
}

/// sRGB to linear light, per channel.
fn linear(c: u8) -> f64 {
    let c = c as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light to sRGB, per channel.
fn encoded(c: f64) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let c = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (c * 255.0).round() as u8
}

/// WCAG's relative luminance of an sRGB colour.
fn relative_luminance(rgb: [u8; 3]) -> f64 {
    let [r, g, b] = rgb.map(linear);
    0.2126 * r + 0.7152 * g + 0.0722 * b
}

/// The colour of the same hue at relative luminance `target`: its light scaled, and where a
/// channel would pass full, mixed with white instead.
fn with_luminance(rgb: [u8; 3], target: f64) -> [u8; 3] {
    let light = rgb.map(linear);
    let now = 0.2126 * light[0] + 0.7152 * light[1] + 0.0722 * light[2];
    if now <= 0.0 {
        return rgb;
    }
    let top = light.iter().fold(0.0f64, |m, c| m.max(*c));
    let scale = target / now;
    if top * scale <= 1.0 {
        return light.map(|c| encoded(c * scale));
    }
    let full = light.map(|c| c / top);
    let reached = now / top;
    let mix = ((target - reached) / (1.0 - reached)).clamp(0.0, 1.0);
    full.map(|c| encoded(c + mix * (1.0 - c)))
}

/// An RGB colour with its hue turned by `degrees`, lightness and saturation kept (HSL); by
/// hand because it is the one colour operation the view needs, not worth a colour crate.
fn turn_hue(rgb: [u8; 3], degrees: f64) -> [u8; 3] {
    let [r, g, b] = rgb.map(|c| c as f64 / 255.0);
    let (max, min) = (r.max(g).max(b), r.min(g).min(b));
    let lightness = (max + min) / 2.0;
    let chroma = max - min;
    if chroma == 0.0 {
        return rgb;
    }
    let hue = if max == r {
        60.0 * ((g - b) / chroma).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / chroma + 2.0)
    } else {
        60.0 * ((r - g) / chroma + 4.0)
    };
    let hue = (hue + degrees).rem_euclid(360.0) / 60.0;
    let x = chroma * (1.0 - (hue.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match hue as u32 {
        0 => (chroma, x, 0.0),
        1 => (x, chroma, 0.0),
        2 => (0.0, chroma, x),
        3 => (0.0, x, chroma),
        4 => (x, 0.0, chroma),
        _ => (chroma, 0.0, x),
    };
    let m = lightness - chroma / 2.0;
    [r, g, b].map(|c| ((c + m) * 255.0).round().clamp(0.0, 255.0) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// WCAG relative luminance of an sRGB colour.
    fn luminance(c: Color) -> Option<f64> {
        let Color::Rgb(r, g, b) = c else { return None };
        let f = |v: u8| {
            let c = v as f64 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        Some(0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b))
    }

    fn contrast(a: Color, b: Color) -> Option<f64> {
        let (la, lb) = (luminance(a)?, luminance(b)?);
        Some((la.max(lb) + 0.05) / (la.min(lb) + 0.05))
    }

    /// Every truecolor theme: text at least 4.5:1 on its background (and the selected row's
    /// accent on the selection), chart colours at least 3:1 (WCAG 2.1, 1.4.3 and 1.4.11).
    #[test]
    fn truecolor_themes_have_readable_contrast() {
        let (themes, _) = load_all(None);
        let mut checked = 0;
        for t in themes.iter().filter(|t| matches!(t.background, Color::Rgb(..))) {
            let text = [
                ("foreground", t.foreground),
                ("muted", t.muted),
                ("accent", t.accent),
                ("error", t.error),
                ("warning", t.warning),
                ("ok", t.ok),
            ];
            for (name, c) in text {
                let ratio = contrast(c, t.background).unwrap();
                assert!(ratio >= 4.5, "{}: text colour {name} {c:?} is {ratio:.2}:1 on the background", t.name);
            }
            let ratio = contrast(t.accent, t.selection).unwrap();
            assert!(ratio >= 4.5, "{}: the accent is {ratio:.2}:1 on the selection", t.name);
            let mut chart = vec![("up", t.up), ("down", t.down), ("unstable", t.unstable), ("cursor", t.cursor)];
            chart.push(("band", t.band));
            chart.extend(t.series.iter().map(|c| ("series", *c)));
            // The colours past the theme's own too (a sixth method and on).
            chart.extend((t.series.len()..3 * t.series.len()).map(|i| ("derived series", t.series_color(i))));
            for (name, c) in chart {
                let ratio = contrast(c, t.background).unwrap();
                assert!(ratio >= 3.0, "{}: chart colour {name} {c:?} is {ratio:.2}:1 on the background", t.name);
            }
            checked += 1;
        }
        assert!(checked >= 2, "dark and light are truecolor");
    }

    #[test]
    fn every_method_has_a_colour_of_its_own_where_the_theme_has_colours() {
        let (themes, _) = load_all(None);
        for t in themes.iter().filter(|t| matches!(t.series[0], Color::Rgb(..) | Color::Indexed(16..=231))) {
            let colours: Vec<Color> = (0..3 * t.series.len()).map(|i| t.series_color(i)).collect();
            for (i, a) in colours.iter().enumerate() {
                assert!(!colours[..i].contains(a), "{}: series {i} repeats {a:?} ({colours:?})", t.name);
            }
        }
        assert_eq!(turn_hue([255, 0, 0], 120.0), [0, 255, 0]);
        assert_eq!(turn_hue([10, 10, 10], 90.0), [10, 10, 10], "a grey has no hue to turn");
    }

    #[test]
    fn built_ins_parse_and_mono_is_monochrome() {
        for (name, text) in BUILT_IN {
            parse(text, name).unwrap();
        }
        let (themes, errors) = load_all(None);
        assert!(errors.is_empty());
        assert_eq!(themes.len(), 5);
        assert!(themes.iter().find(|t| t.name == "mono").unwrap().monochrome);
        assert!(!themes[0].monochrome);
        assert_eq!(initial_index(&themes, Some("light"), true).unwrap(), 4);
        assert!(initial_index(&themes, Some("nope"), false).unwrap_err().contains("dark, light"));
    }

    #[test]
    fn bad_theme_files_say_where_and_what() {
        let bad = include_str!("../../themes/dark.toml").replace("\"#89b4fa\"", "\"notacolour\"");
        let e = parse(&bad, "my.toml").unwrap_err().to_string();
        assert!(e.contains("my.toml") && e.contains("colors.accent") && e.contains("notacolour"), "{e}");
        assert!(e.contains("line 9"), "{e}");
        let unknown = include_str!("../../themes/dark.toml").replace("muted =", "mutted =");
        let e = parse(&unknown, "my.toml").unwrap_err().to_string();
        assert!(e.contains("line") && e.contains("mutted"), "{e}");
    }

    #[test]
    fn user_files_override_by_name() {
        let dir = std::env::temp_dir().join(format!("backlash-themes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mine = include_str!("../../themes/dark.toml").replace("#1e1e2e", "#000000");
        std::fs::write(dir.join("dark.toml"), mine).unwrap();
        std::fs::write(dir.join("broken.toml"), "name = 1").unwrap();
        let (themes, errors) = load_all(Some(&dir));
        assert_eq!(themes.len(), 5);
        assert_eq!(themes[0].background, Color::Rgb(0, 0, 0));
        assert_eq!(errors.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
