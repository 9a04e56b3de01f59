//! The `#` header of a map file: what the map is of, read back by `merge`.

use super::{parse_axis, parse_columns};
use anyhow::{bail, Context, Result};
use backlash::format::DocumentKind;
use backlash::map::{Axis, Column, Shard};

/// The kinds of map file: a gear pair's, a train's.
const KINDS: [DocumentKind; 2] = [DocumentKind::Map, DocumentKind::TrainMap];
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
    /// A gear pair's map or a train's.
    pub kind: DocumentKind,
    /// (key, value) in order, `program` first; the shard is kept apart.
    pub fields: Vec<(String, String)>,
    pub shard: Shard,
    pub model: Vec<String>,
}

impl Header {
    /// The header of a map of `kind`: the program, then `fields` in order, the shard, and the
    /// model's TOML.
    pub fn new(kind: DocumentKind, fields: Vec<(&str, String)>, shard: Shard, model: &str) -> Header {
        let program = std::iter::once(("program".to_string(), program()));
        Header {
            kind,
            fields: program.chain(fields.into_iter().map(|(k, v)| (k.to_string(), v))).collect(),
            shard,
            // Blank lines dropped: each header line has text.
            model: model.lines().filter(|l| !l.trim().is_empty()).map(str::to_string).collect(),
        }
    }

    pub fn text(&self) -> String {
        let mut out = self.kind.csv_line();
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

    /// An axis; a train's keys are those of its preset, read as written.
    pub fn axis(&self, key: &str) -> Result<Axis> {
        match self.kind {
            DocumentKind::TrainMap => Ok(Axis::parse_with(self.field(key)?, &|k| Ok(k.to_string()))?),
            _ => parse_axis(self.field(key)?, key),
        }
    }

    pub fn columns(&self) -> Result<Vec<Column>> {
        parse_columns(self.field("measures")?)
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
            bail!(
                "{origin}: a map of the format before {} (an older backlash): run that map again",
                DocumentKind::Map.tag()
            );
        }
        let Some(kind) = KINDS.into_iter().find(|k| first == k.csv_line().trim_end()) else {
            if let Some(k) = KINDS.into_iter().find(|k| first.starts_with(&format!("# backlash.{}/", k.as_str()))) {
                bail!("{origin}: line 1: the format `{}` is not {}, the one this program reads", &first[2..], k.tag());
            }
            let tags: Vec<String> = KINDS.iter().map(|k| format!("`{}`", k.csv_line().trim_end())).collect();
            bail!("{origin}: not a map written by `backlash map` (its first line is not {})", tags.join(" or "));
        };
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
                return Ok((Header { kind, fields, shard, model }, line, count));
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
