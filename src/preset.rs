//! Preset cases: `presets/*.toml` compiled in, plus the user's own files (the binary says where
//! the user's folder is). Errors name the file, the line and the field.

use crate::error::{Error, Result};
use crate::model::Model;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Preset and theme files are read up to this size: a path such as /dev/zero is refused, not
/// read until memory runs out.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads a small text file (a preset or a theme), refusing one larger than [`MAX_FILE_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    // A FIFO or a device would block or never end: only regular files are read (a link to one
    // is followed).
    if let Ok(meta) = std::fs::metadata(path) {
        if !meta.is_file() {
            let what = if meta.is_dir() { "a folder" } else { "not a regular file (a FIFO or a device)" };
            return Err(Error::Input(format!("{}: {what}; a preset or theme is a TOML file", path.display())));
        }
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut text = String::new();
    file.take(MAX_FILE_BYTES + 1).read_to_string(&mut text).map_err(|e| Error::io(path, e))?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(Error::Input(format!(
            "{}: larger than {} bytes; a preset or theme file is a few lines of TOML",
            path.display(),
            MAX_FILE_BYTES
        )));
    }
    Ok(text)
}

/// The sweep range a preset suggests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRange {
    /// The sweep's first frequency w, in rad/s.
    pub from: f64,
    /// The sweep's last frequency w, in rad/s.
    pub to: f64,
    /// The number of frequencies, ends included.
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
    /// The preset's name, as `--preset` takes it.
    pub name: String,
    /// One line on what the preset models.
    pub description: String,
    /// The model's parameters.
    pub model: Model,
    /// The sweep range it suggests.
    #[serde(default)]
    pub sweep: SweepRange,
    /// The method the preset was saved with, and its settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<PresetMethod>,
    /// Where the motion starts, (d0, v0) at t = 0: `[initial]` `d = 0.05`, `v = 0.0`. None is
    /// rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
}

/// The initial state of a preset: the displacement d and velocity v = d' at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// The relative displacement d at t = 0.
    #[serde(default)]
    pub d: f64,
    /// The relative velocity v = d' at t = 0.
    #[serde(default)]
    pub v: f64,
}

impl Initial {
    /// As a state [d, v].
    pub fn state(self) -> crate::model::State {
        [self.d, self.v]
    }
}

impl Preset {
    /// (d0, v0): the preset's initial state, rest where it has none.
    pub fn initial_state(&self) -> crate::model::State {
        self.initial.map_or([0.0, 0.0], Initial::state)
    }
}

/// A method by name with its settings as `--opt KEY=VALUE` would give them:
/// `[method]` `name = "hbm"`, `[method.settings]` `harmonics = 50`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetMethod {
    /// The method's registry name.
    pub name: String,
    /// The method's settings by key, as `--opt KEY=VALUE` would set them.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub settings: std::collections::BTreeMap<String, SettingText>,
}

/// A setting's value as a preset writes it: a number, a word or a list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SettingText {
    /// An integer.
    Integer(i64),
    /// A real number.
    Number(f64),
    /// A word.
    Text(String),
    /// A list of integers.
    List(Vec<i64>),
}

impl SettingText {
    /// The text `Settings::set` takes.
    pub fn text(&self) -> String {
        match self {
            SettingText::Integer(x) => x.to_string(),
            SettingText::Number(x) => format!("{x:?}"),
            SettingText::Text(s) => s.clone(),
            SettingText::List(v) => v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","),
        }
    }
}

impl PresetMethod {
    /// The method's settings with these applied; an unknown method or setting is an error.
    pub fn settings(&self) -> Result<crate::methods::Settings> {
        let mut settings = crate::methods::default_settings(&self.name)?;
        for (key, value) in &self.settings {
            settings.set(key, &value.text())?;
        }
        Ok(settings)
    }

    /// The method and the settings that differ from its defaults.
    pub fn of(settings: &crate::methods::Settings) -> PresetMethod {
        let defaults = crate::methods::default_settings(settings.method).ok();
        let mut out = std::collections::BTreeMap::new();
        for (i, spec) in settings.specs.iter().enumerate() {
            let value = &settings.values[i];
            if defaults.as_ref().is_some_and(|d| &d.values[i] == value) {
                continue;
            }
            out.insert(spec.key.to_string(), SettingText::Text(value.to_string()));
        }
        PresetMethod { name: settings.method.to_string(), settings: out }
    }
}

/// The compiled-in presets; the first is the default.
const BUILT_IN: &[(&str, &str)] = &[
    ("table1_b1", include_str!("../presets/table1_b1.toml")),
    ("table1_b01", include_str!("../presets/table1_b01.toml")),
    ("free_play", include_str!("../presets/free_play.toml")),
    ("linear", include_str!("../presets/linear.toml")),
    ("engine_i4", include_str!("../presets/engine_i4.toml")),
    ("kahraman_singh", include_str!("../presets/kahraman_singh.toml")),
    ("spur_mesh", include_str!("../presets/spur_mesh.toml")),
    ("clutch_damper", include_str!("../presets/clutch_damper.toml")),
    ("clutch_damper_asymmetric", include_str!("../presets/clutch_damper_asymmetric.toml")),
];

/// The built-in preset used when none is named.
pub const DEFAULT_PRESET: &str = "table1_b1";

/// Where in `text` a TOML error points: (line, column), 1-based.
fn position(text: &str, error: &toml::de::Error) -> (usize, usize) {
    match error.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        }
        None => (1, 1),
    }
}

/// Parses TOML text into `T`; the error names `origin`, the line, the column and what is wrong.
pub fn from_toml<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = position(text, &e);
        Error::Toml {
            origin: origin.to_string(),
            line,
            column,
            message: e.message().trim().to_string(),
            parser: Box::new(e),
        }
    })
}

/// Parses preset text; `origin` (a path or `built-in preset NAME`) prefixes every error.
pub fn parse(text: &str, origin: &str) -> Result<Preset> {
    let preset: Preset = from_toml(text, origin)?;
    preset.model.validate().map_err(|e| {
        let field = match &e {
            Error::Parameter { field, .. } => field.split(['[', '.']).next().unwrap_or("").to_string(),
            _ => String::new(),
        };
        Error::Invalid { origin: origin.to_string(), line: line_of(text, &field), source: Box::new(e) }
    })?;
    if let Some(method) = &preset.method {
        method.settings().map_err(|e| Error::Invalid {
            origin: origin.to_string(),
            line: method.settings.keys().find_map(|k| line_of(text, k)).or_else(|| line_of(text, "name")),
            source: Box::new(e),
        })?;
    }
    if let Some(Initial { d, v }) = preset.initial {
        if !(d.is_finite() && v.is_finite()) {
            let key = if d.is_finite() { "v" } else { "d" };
            return Err(Error::Invalid {
                origin: origin.to_string(),
                line: line_of(text, key),
                source: Box::new(Error::Input(format!("[initial] {key} must be a finite number"))),
            });
        }
    }
    let sweep = preset.sweep;
    if !(sweep.from.is_finite() && sweep.to.is_finite() && sweep.from > 0.0 && sweep.to > 0.0 && sweep.points >= 2) {
        return Err(Error::Invalid {
            origin: origin.to_string(),
            line: line_of(text, "from"),
            source: Box::new(Error::Input("[sweep] needs from > 0, to > 0 and points >= 2".into())),
        });
    }
    Ok(preset)
}

/// The 1-based line where `key = ...` is first set.
pub fn line_of(text: &str, key: &str) -> Option<usize> {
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
    // A test parses every one of them, so this cannot fail for a released build.
    BUILT_IN.iter().filter_map(|(name, text)| parse(text, &format!("built-in preset {name}")).ok()).collect()
}

/// The names of the compiled-in presets.
pub fn built_in_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|(name, _)| *name).collect()
}

/// A preset file in the user's folder, loaded or with the error that stopped it.
#[derive(Debug)]
pub struct UserPreset {
    /// The file's path.
    pub path: PathBuf,
    /// The preset, or the error that stopped it loading.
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
    parse(&read_text(path)?, &path.display().to_string())
}

/// The user's folder of `sub` (`presets` or `themes`): `$XDG_CONFIG_HOME/backlash/SUB`, else
/// `~/.config/backlash/SUB`; None where neither variable is set.
pub fn user_dir(sub: &str) -> Option<std::path::PathBuf> {
    let base =
        std::env::var_os("XDG_CONFIG_HOME").filter(|v| !v.is_empty()).map(std::path::PathBuf::from).or_else(|| {
            std::env::var_os("HOME").filter(|h| !h.is_empty()).map(|h| std::path::PathBuf::from(h).join(".config"))
        })?;
    Some(base.join("backlash").join(sub))
}

/// A preset by name in the user's folder (which overrides a built-in of the same name), by
/// built-in name, or by file path.
pub fn load(name_or_path: &str, user_dir: Option<&Path>) -> Result<Preset> {
    let is_name = !name_or_path.is_empty() && name_or_path.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-');
    if let Some(dir) = user_dir.filter(|_| is_name) {
        let candidate = dir.join(format!("{name_or_path}.toml"));
        if candidate.is_file() {
            return load_file(&candidate);
        }
    }
    if let Some(p) = built_in().into_iter().find(|p| p.name == name_or_path) {
        return Ok(p);
    }
    let path = Path::new(name_or_path);
    if path.exists() {
        return load_file(path);
    }
    if !is_name {
        // A path (it has a `/`, a `.` or other characters no name has): the file is missing.
        return Err(Error::Input(format!("preset {name_or_path}: no such file")));
    }
    Err(Error::Input(format!(
        "unknown preset `{name_or_path}`: not a built-in ({}), a file, or a file in {}",
        built_in_names().join(", "),
        user_dir.map_or("the user folder".into(), |d| d.display().to_string())
    )))
}

/// The preset as TOML text.
pub fn to_toml(preset: &Preset) -> Result<String> {
    preset.model.validate()?;
    toml::to_string_pretty(preset).map_err(|e| Error::Input(format!("cannot write preset: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_ins_parse_and_the_default_is_first() {
        for (name, text) in BUILT_IN {
            parse(text, name).unwrap();
        }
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
        assert!(text.len() < MAX_FILE_BYTES as usize);
        assert!(e.contains("stiffness") && e.contains("from 1e-30 to 1e30"), "{e}");
        let unknown = include_str!("../presets/table1_b1.toml").replace("damping =", "dampnig =");
        let e = parse(&unknown, "x.toml").unwrap_err().to_string();
        assert!(e.contains("x.toml") && e.contains("line") && e.contains("dampnig"), "{e}");
    }

    #[test]
    fn the_initial_state_is_written_and_read_back() {
        let mut p = built_in().remove(0);
        assert_eq!(p.initial_state(), [0.0, 0.0], "none is rest");
        p.initial = Some(Initial { d: 0.05, v: -0.25 });
        let text = to_toml(&p).unwrap();
        assert!(text.contains("[initial]") && text.contains("d = 0.05") && text.contains("v = -0.25"), "{text}");
        let back = parse(&text, "mine.toml").unwrap();
        assert_eq!(back.initial_state(), [0.05, -0.25]);
        let bad = text.replace("d = 0.05", "d = nan");
        let e = parse(&bad, "mine.toml").unwrap_err().to_string();
        assert!(e.contains("mine.toml") && e.contains("[initial] d"), "{e}");
        let unknown = text.replace("v = -0.25", "w = 1.0");
        assert!(parse(&unknown, "mine.toml").unwrap_err().to_string().contains('w'));
    }

    #[test]
    fn written_presets_read_back_and_user_files_are_listed() {
        let dir = std::env::temp_dir().join(format!("backlash-preset-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("mine.toml");
        let mut p = built_in().remove(1);
        p.name = "mine".into();
        std::fs::write(&path, to_toml(&p).unwrap()).unwrap();
        assert_eq!(load_file(&path).unwrap(), p);
        assert_eq!(load("mine", Some(&dir)).unwrap(), p);
        let listed = user_presets(&dir);
        assert_eq!(listed.len(), 1);
        // A method and its settings travel with the preset.
        let mut settings = crate::methods::default_settings("hbm").unwrap();
        settings.set("harmonics", "50").unwrap();
        let with = Preset { method: Some(PresetMethod::of(&settings)), ..p.clone() };
        let text = to_toml(&with).unwrap();
        let back = parse(&text, "mine.toml").unwrap();
        assert_eq!(back.method.unwrap().settings().unwrap().values, settings.values);
        let bad = text.replace("harmonics = \"50\"", "harmonics = \"5000\"");
        let e = parse(&bad, "mine.toml").unwrap_err().to_string();
        assert!(e.starts_with("mine.toml: line ") && e.contains("harmonics"), "{e}");
        std::fs::write(dir.join("broken.toml"), "name = 3").unwrap();
        let listed = user_presets(&dir);
        assert_eq!(listed.len(), 2);
        assert!(listed[0].preset.is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
