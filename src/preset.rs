//! Preset cases: `presets/*.toml` compiled in, plus the user's own files. Errors name the
//! file, the line and the field; saving is atomic (temporary file, then rename).

use crate::error::{Error, Result};
use crate::model::Model;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The sweep range a preset suggests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRange {
    pub from: f64,
    pub to: f64,
    pub points: usize,
}

impl Default for SweepRange {
    fn default() -> Self {
        SweepRange { from: 0.2, to: 2.0, points: 200 }
    }
}

/// A preset as written in its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    pub name: String,
    pub description: String,
    pub model: Model,
    #[serde(default)]
    pub sweep: SweepRange,
}

/// The compiled-in presets; the first is the default.
const BUILT_IN: &[(&str, &str)] = &[
    ("table1_b1", include_str!("../presets/table1_b1.toml")),
    ("table1_b01", include_str!("../presets/table1_b01.toml")),
    ("free_play", include_str!("../presets/free_play.toml")),
    ("linear", include_str!("../presets/linear.toml")),
    ("engine_i4", include_str!("../presets/engine_i4.toml")),
];

pub const DEFAULT_PRESET: &str = "table1_b1";

/// A TOML error as one line: `line L, column C: what`.
pub fn toml_error(text: &str, error: &toml::de::Error) -> String {
    match error.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {}", error.message().trim())
        }
        None => error.message().trim().to_string(),
    }
}

/// Parses preset text; `origin` (a path or `built-in NAME`) prefixes every error.
pub fn parse(text: &str, origin: &str) -> Result<Preset> {
    let preset: Preset =
        toml::from_str(text).map_err(|e| Error::File { path: origin.to_string(), message: toml_error(text, &e) })?;
    preset.model.validate().map_err(|e| {
        let field = match &e {
            Error::Parameter { field, .. } => field.split(['[', '.']).next().unwrap_or("").to_string(),
            _ => String::new(),
        };
        let line = line_of(text, &field).map(|l| format!("line {l}: ")).unwrap_or_default();
        Error::File { path: origin.to_string(), message: format!("{line}{e}") }
    })?;
    if !(preset.sweep.from > 0.0 && preset.sweep.to > 0.0 && preset.sweep.points >= 2) {
        let line = line_of(text, "from").map(|l| format!("line {l}: ")).unwrap_or_default();
        return Err(Error::File {
            path: origin.to_string(),
            message: format!("{line}[sweep] needs from > 0, to > 0 and points >= 2"),
        });
    }
    Ok(preset)
}

/// The 1-based line where `key = ...` is first set.
fn line_of(text: &str, key: &str) -> Option<usize> {
    if key.is_empty() {
        return None;
    }
    text.lines()
        .position(|l| {
            let l = l.trim_start();
            l.strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}

/// All compiled-in presets.
pub fn built_in() -> Vec<Preset> {
    BUILT_IN
        .iter()
        .map(|(name, text)| parse(text, &format!("built-in preset {name}")).expect("built-in presets are tested"))
        .collect()
}

/// The user's preset folder: `$XDG_CONFIG_HOME/backlash/presets`, else
/// `~/.config/backlash/presets`.
pub fn user_dir() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("backlash").join("presets"))
}

/// A preset file in the user's folder, loaded or with the error that stopped it.
#[derive(Debug, Clone)]
pub struct UserPreset {
    pub path: PathBuf,
    pub preset: Result<Preset>,
}

/// The user's presets (`*.toml` in `dir`), sorted by file name; broken files are listed with
/// their errors, never dropped.
pub fn user_presets(dir: &Path) -> Vec<UserPreset> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths.into_iter().map(|path| UserPreset { preset: load_file(&path), path }).collect()
}

/// Loads a preset file.
pub fn load_file(path: &Path) -> Result<Preset> {
    let origin = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| Error::File { path: origin.clone(), message: e.to_string() })?;
    parse(&text, &origin)
}

/// A preset by built-in name, by name in the user's folder, or by file path.
pub fn load(name_or_path: &str) -> Result<Preset> {
    if let Some(p) = built_in().into_iter().find(|p| p.name == name_or_path) {
        return Ok(p);
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        return load_file(path);
    }
    if let Some(dir) = user_dir() {
        let candidate = dir.join(format!("{name_or_path}.toml"));
        if candidate.exists() {
            return load_file(&candidate);
        }
    }
    let names: Vec<String> = built_in().into_iter().map(|p| p.name).collect();
    Err(Error::Input(format!(
        "unknown preset `{name_or_path}`: not a built-in ({}), a file, or a file in {}",
        names.join(", "),
        user_dir().map_or("the user folder".into(), |d| d.display().to_string())
    )))
}

/// The preset as TOML text.
pub fn to_toml(preset: &Preset) -> Result<String> {
    toml::to_string_pretty(preset).map_err(|e| Error::Input(format!("cannot write preset: {e}")))
}

/// Writes `contents` to `path` atomically: a temporary file beside it, then a rename, so a
/// crash never leaves a half-written file.
pub fn write_atomic(path: &Path, contents: &str) -> Result<()> {
    let origin = path.display().to_string();
    let io = |e: std::io::Error| Error::File { path: origin.clone(), message: e.to_string() };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = path.with_file_name(format!(".{file_name}.{}.tmp", std::process::id()));
    {
        use std::io::Write;
        let mut f = std::fs::File::create(&temp).map_err(io)?;
        f.write_all(contents.as_bytes()).map_err(io)?;
        f.sync_all().map_err(io)?;
    }
    std::fs::rename(&temp, path).map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        io(e)
    })
}

/// Saves a preset as TOML at `path`, atomically.
pub fn save(preset: &Preset, path: &Path) -> Result<()> {
    preset.model.validate()?;
    write_atomic(path, &to_toml(preset)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_ins_parse_and_the_default_is_first() {
        let all = built_in();
        assert_eq!(all.len(), BUILT_IN.len());
        assert_eq!(all[0].name, DEFAULT_PRESET);
        for p in &all {
            assert!(!p.description.is_empty());
        }
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let text = include_str!("../presets/table1_b1.toml").replace("stiffness = 1.0", "stiffness = -1.0");
        let e = parse(&text, "mine.toml").unwrap_err().to_string();
        assert!(e.starts_with("mine.toml: line 6:"), "{e}");
        assert!(e.contains("stiffness") && e.contains("> 0"), "{e}");
        let unknown = include_str!("../presets/table1_b1.toml").replace("damping =", "dampnig =");
        let e = parse(&unknown, "x.toml").unwrap_err().to_string();
        assert!(e.contains("x.toml") && e.contains("line") && e.contains("dampnig"), "{e}");
    }

    #[test]
    fn save_round_trips_atomically() {
        let dir = std::env::temp_dir().join(format!("backlash-preset-{}", std::process::id()));
        let path = dir.join("mine.toml");
        let mut p = built_in().remove(1);
        p.name = "mine".into();
        save(&p, &path).unwrap();
        assert_eq!(load_file(&path).unwrap(), p);
        let listed = user_presets(&dir);
        assert_eq!(listed.len(), 1);
        std::fs::write(dir.join("broken.toml"), "name = 3").unwrap();
        let listed = user_presets(&dir);
        assert_eq!(listed.len(), 2);
        assert!(listed[0].preset.is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
