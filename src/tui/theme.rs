//! Colour themes: `themes/*.toml` compiled in, overridable by files of the same name in the
//! user's folder; `mono` when NO_COLOR is set.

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

    pub fn fg(&self, color: Color) -> Style {
        Style::default().fg(color)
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
        Style::default().fg(self.accent).add_modifier(Modifier::BOLD)
    }

    pub fn series_color(&self, i: usize) -> Color {
        self.series[i % self.series.len()]
    }
}

fn color(field: &str, text: &str, origin: &str) -> Result<Color> {
    Color::from_str(text.trim()).map_err(|_| Error::File {
        path: origin.to_string(),
        message: format!("colors.{field} = \"{text}\" is not a colour: use a name (red, lightblue), #rrggbb, an index 0-255 or reset"),
    })
}

/// Parses theme text; `origin` names the file in errors.
pub fn parse(text: &str, origin: &str) -> Result<Theme> {
    let file: ThemeFile = toml::from_str(text)
        .map_err(|e| Error::File { path: origin.to_string(), message: backlash::preset::toml_error(text, &e) })?;
    let c = &file.colors;
    if c.series.is_empty() {
        return Err(Error::File {
            path: origin.to_string(),
            message: "colors.series needs at least one colour".into(),
        });
    }
    let all_reset = [&c.foreground, &c.accent, &c.up, &c.down].iter().all(|s| s.trim() == "reset");
    Ok(Theme {
        name: file.name.clone(),
        description: file.description.clone(),
        background: color("background", &c.background, origin)?,
        foreground: color("foreground", &c.foreground, origin)?,
        muted: color("muted", &c.muted, origin)?,
        border: color("border", &c.border, origin)?,
        accent: color("accent", &c.accent, origin)?,
        selection: color("selection", &c.selection, origin)?,
        error: color("error", &c.error, origin)?,
        warning: color("warning", &c.warning, origin)?,
        ok: color("ok", &c.ok, origin)?,
        band: color("band", &c.band, origin)?,
        up: color("up", &c.up, origin)?,
        down: color("down", &c.down, origin)?,
        unstable: color("unstable", &c.unstable, origin)?,
        cursor: color("cursor", &c.cursor, origin)?,
        series: c
            .series
            .iter()
            .enumerate()
            .map(|(i, s)| color(&format!("series[{i}]"), s, origin))
            .collect::<Result<_>>()?,
        monochrome: all_reset,
    })
}

/// The user's theme folder: `$XDG_CONFIG_HOME/backlash/themes`, else `~/.config/backlash/themes`.
pub fn user_dir() -> Option<PathBuf> {
    backlash::preset::user_dir().and_then(|p| p.parent().map(|d| d.join("themes")))
}

/// Built-in themes with user files merged in (same name replaces), and the errors of user
/// files that could not be read.
pub fn load_all(dir: Option<&Path>) -> (Vec<Theme>, Vec<String>) {
    let mut themes: Vec<Theme> = BUILT_IN
        .iter()
        .map(|(name, text)| parse(text, &format!("built-in theme {name}")).expect("built-in themes are tested"))
        .collect();
    let mut errors = Vec::new();
    if let Some(entries) = dir.and_then(|d| std::fs::read_dir(d).ok()) {
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        paths.sort();
        for path in paths {
            let origin = path.display().to_string();
            match std::fs::read_to_string(&path)
                .map_err(|e| Error::File { path: origin.clone(), message: e.to_string() })
                .and_then(|t| parse(&t, &origin))
            {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_ins_parse_and_mono_is_monochrome() {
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
