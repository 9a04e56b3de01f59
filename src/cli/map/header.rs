//! The `#` header of a map file: what the map is of, read back by `merge`.

use super::{axis_text, parse_axis, parse_measures};
use anyhow::{bail, Context, Result};
use backlash::map::{Axis, MapSpec, Measure, Shard};
use backlash::methods::Settings;
use backlash::preset::{self, Preset, SweepRange};

/// The format line every map file starts with; the version of the format `merge` reads.
/// The map file's format (the same as `backlash::format::Kind::Map`).
pub const FORMAT: &str = "backlash.map/1";
pub const FIRST: &str = "# backlash.map/1";
/// The first line of maps of the format before versions.
const UNVERSIONED: &str = "# backlash map";

/// The program that computed a map: its cells depend on it, so shards merge only when it is
/// the same for all.
pub fn program() -> String {
    format!("backlash {}", env!("CARGO_PKG_VERSION"))
}
const MODEL: &str = "# model (TOML):";
const MODEL_LINE: &str = "#   ";

/// What a map file is a map of.
#[derive(Debug, Clone)]
pub struct Header {
    /// (key, value) in order; the shard is kept apart.
    pub fields: Vec<(String, String)>,
    pub shard: Shard,
    pub model: Vec<String>,
}

impl Header {
    pub fn new(
        spec: &MapSpec,
        settings: &Settings,
        measures: &[Measure],
        shard: Shard,
        preset: &Preset,
    ) -> Result<Header> {
        let written: Vec<String> =
            settings.specs.iter().zip(&settings.values).map(|(s, v)| format!("{}={v}", s.key)).collect();
        let names: Vec<&str> = measures.iter().map(|m| m.name()).collect();
        let fields = vec![
            ("program", program()),
            ("x", axis_text(&spec.x)),
            ("y", axis_text(&spec.y)),
            ("direction", spec.direction.as_str().to_string()),
            ("initial", format!("{:?},{:?}", spec.initial[0], spec.initial[1])),
            ("method", settings.method.to_string()),
            ("settings", written.join(" ")),
            ("measures", names.join(",")),
        ];
        // The sweep range of the preset is no part of the map.
        let model = Preset { sweep: SweepRange::default(), ..preset.clone() };
        Ok(Header {
            fields: fields.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            shard,
            // Blank lines dropped: each header line has text.
            model: preset::to_toml(&model)?.lines().filter(|l| !l.trim().is_empty()).map(str::to_string).collect(),
        })
    }

    pub fn text(&self) -> String {
        let mut out = format!("{FIRST}\n");
        for (k, v) in &self.fields {
            out.push_str(&format!("# {k}: {v}\n"));
        }
        out.push_str(&format!("# shard: {}\n{MODEL}\n", self.shard));
        for line in &self.model {
            out.push_str(&format!("{MODEL_LINE}{line}\n"));
        }
        out
    }

    pub fn field(&self, key: &str) -> Result<&str> {
        self.fields.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str()).with_context(|| format!("no `{key}` line"))
    }

    pub fn axis(&self, key: &str) -> Result<Axis> {
        parse_axis(self.field(key)?, key)
    }

    pub fn measures(&self) -> Result<Vec<Measure>> {
        parse_measures(Some(self.field("measures")?))
    }

    /// Reads the header and the column line from `lines`; `origin` names the file. Also gives
    /// the column line's number (1-based).
    pub fn read(
        lines: &mut impl Iterator<Item = std::io::Result<String>>,
        origin: &str,
    ) -> Result<(Header, String, usize)> {
        let mut count = 0;
        let mut next = || -> Result<String> {
            count += 1;
            lines
                .next()
                .transpose()
                .with_context(|| format!("cannot read {origin}"))?
                .with_context(|| format!("{origin}: ends inside its header"))
        };
        let first = next()?;
        if first == UNVERSIONED {
            bail!("{origin}: a map of the format before {FORMAT} (an older backlash): run that map again");
        }
        if first != FIRST && first.starts_with("# backlash.map/") {
            bail!("{origin}: line 1: the format `{}` is not {FORMAT}, the one this program reads", &first[2..]);
        }
        if first != FIRST {
            bail!("{origin}: not a map written by `backlash map` (its first line is not `{FIRST}`)");
        }
        let (mut fields, mut shard, mut model) = (Vec::new(), None, Vec::new());
        loop {
            let line = next()?;
            if line == MODEL {
                continue;
            }
            if let Some(toml) = line.strip_prefix(MODEL_LINE) {
                model.push(toml.to_string());
            } else if let Some((k, v)) = line.strip_prefix("# ").and_then(|l| l.split_once(": ")) {
                if k == "shard" {
                    shard = Some(Shard::parse(v).map_err(|e| anyhow::anyhow!("{origin}: {e}"))?);
                } else {
                    fields.push((k.to_string(), v.to_string()));
                }
            } else if line.starts_with('#') {
                bail!("{origin}: the header line `{line}` is not `# key: value`");
            } else {
                let shard = shard.with_context(|| format!("{origin}: the header has no `# shard: K/N` line"))?;
                if fields.first().is_none_or(|(k, _)| k != "program") {
                    bail!("{origin}: line 2 is not `# program: backlash VERSION` (the file is damaged)");
                }
                return Ok((Header { fields, shard, model }, line, count));
            }
        }
    }

    /// What differs between this header (of the file `mine`) and `other`'s, in words; None
    /// where they are of the same map.
    pub fn difference(&self, mine: &str, other: &Header, theirs: &str) -> Option<String> {
        let count = self.fields.len().max(other.fields.len());
        let field =
            |h: &Header, i: usize| h.fields.get(i).map_or("(no line)".to_string(), |(k, v)| format!("`{k}: {v}`"));
        if let Some(i) = (0..count).find(|&i| self.fields.get(i) != other.fields.get(i)) {
            return Some(format!("{} in {mine}, {} in {theirs}", field(self, i), field(other, i)));
        }
        let count = self.model.len().max(other.model.len());
        (0..count).find(|&i| self.model.get(i) != other.model.get(i)).map(|i| {
            let line = |m: &[String]| m.get(i).map_or("(no line)".to_string(), |l| format!("`{l}`"));
            format!("the model has {} in {mine}, {} in {theirs}", line(&self.model), line(&other.model))
        })
    }
}
