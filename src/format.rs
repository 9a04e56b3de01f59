//! Versioned documents. Every JSON document the program writes is an object whose first keys
//! are `format` (`backlash.<kind>/<N>`) and `program` (`backlash <version>`); every CSV starts
//! with the comment line `# backlash.<kind>/<N>`. N rises with any change that breaks a
//! reader (docs/FORMATS.md, CHANGELOG.md); [`read`] takes a document of this build's N or
//! older of the same kind, and says which it got otherwise.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The program that writes a document: `backlash <version>`.
pub const PROGRAM: &str = concat!("backlash ", env!("CARGO_PKG_VERSION"));

/// What a document holds; each kind has its own version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DocumentKind {
    /// One steady state (`steady`).
    Steady,
    /// The coexisting attractors (`steady --all`).
    Attractors,
    /// A time response (`time`), a table.
    Time,
    /// An amplitude spectrum (`spectrum`), a table.
    Spectrum,
    /// A frequency response (`sweep`).
    Sweep,
    /// Every method at one frequency (`compare`).
    Compare,
    /// Every method's frequency response against the exact one (`compare --from/--to`).
    CompareResponses,
    /// A Poincare section (`poincare`), a table.
    Poincare,
    /// A bifurcation diagram (`bifurcation`), a table.
    Bifurcation,
    /// An exact branch with its events (`branch`).
    Branch,
    /// Event curves in two parameters (`boundary`).
    Boundary,
    /// A map of measures over two parameters and its shards (`map`, `merge`), a table.
    Map,
    /// One steady state of a gear train (`steady` on a train preset).
    TrainSteady,
    /// A gear train's frequency response (`sweep` on a train preset).
    TrainSweep,
    /// A gear train's time response (`time` on a train preset), a table.
    TrainTime,
    /// A gear train's exact branch with its events (`branch` on a train preset).
    TrainBranch,
    /// A gear train's threshold curves of one event in two parameters (`boundary` on a train
    /// preset).
    TrainBoundary,
    /// A gear train's Poincare section (`poincare` on a train preset), a table.
    TrainPoincare,
    /// A gear train's bifurcation diagram (`bifurcation` on a train preset), a table.
    TrainBifurcation,
    /// A gear train's coexisting attractors (`steady --all` on a train preset).
    TrainAttractors,
    /// The lines of one clearance's u on a gear train's steady state (`spectrum`), a table.
    TrainSpectrum,
    /// Every method on a gear train at one frequency (`compare` on a train preset).
    TrainCompare,
    /// Every method's sweep of a gear train against the exact one (`compare --from/--to` on a
    /// train preset).
    TrainCompareResponses,
    /// A map of a gear train's measures over two of its keys and its shards (`map`, `merge`
    /// on a train preset), a table.
    TrainMap,
}

impl DocumentKind {
    /// Every kind, in the order docs/FORMATS.md lists them.
    pub const ALL: [DocumentKind; 24] = [
        DocumentKind::Steady,
        DocumentKind::Attractors,
        DocumentKind::Time,
        DocumentKind::Spectrum,
        DocumentKind::Sweep,
        DocumentKind::Compare,
        DocumentKind::CompareResponses,
        DocumentKind::Poincare,
        DocumentKind::Bifurcation,
        DocumentKind::Branch,
        DocumentKind::Boundary,
        DocumentKind::Map,
        DocumentKind::TrainSteady,
        DocumentKind::TrainSweep,
        DocumentKind::TrainTime,
        DocumentKind::TrainBranch,
        DocumentKind::TrainBoundary,
        DocumentKind::TrainPoincare,
        DocumentKind::TrainBifurcation,
        DocumentKind::TrainAttractors,
        DocumentKind::TrainSpectrum,
        DocumentKind::TrainCompare,
        DocumentKind::TrainCompareResponses,
        DocumentKind::TrainMap,
    ];

    /// The kind's name in `backlash.<name>/<N>`.
    pub fn as_str(self) -> &'static str {
        match self {
            DocumentKind::Steady => "steady",
            DocumentKind::Attractors => "attractors",
            DocumentKind::Time => "time",
            DocumentKind::Spectrum => "spectrum",
            DocumentKind::Sweep => "sweep",
            DocumentKind::Compare => "compare",
            DocumentKind::CompareResponses => "compare_responses",
            DocumentKind::Poincare => "poincare",
            DocumentKind::Bifurcation => "bifurcation",
            DocumentKind::Branch => "branch",
            DocumentKind::Boundary => "boundary",
            DocumentKind::Map => "map",
            DocumentKind::TrainSteady => "train_steady",
            DocumentKind::TrainSweep => "train_sweep",
            DocumentKind::TrainTime => "train_time",
            DocumentKind::TrainBranch => "train_branch",
            DocumentKind::TrainBoundary => "train_boundary",
            DocumentKind::TrainPoincare => "train_poincare",
            DocumentKind::TrainBifurcation => "train_bifurcation",
            DocumentKind::TrainAttractors => "train_attractors",
            DocumentKind::TrainSpectrum => "train_spectrum",
            DocumentKind::TrainCompare => "train_compare",
            DocumentKind::TrainCompareResponses => "train_compare_responses",
            DocumentKind::TrainMap => "train_map",
        }
    }

    /// The version this build writes.
    pub fn version(self) -> u32 {
        match self {
            // 2: the verdicts of motion with no period (chaotic, quasi_periodic, long_period),
            // the waveform in the check's distance, lyapunov_windows and stable_orbit.
            DocumentKind::Steady
            | DocumentKind::Attractors
            | DocumentKind::Sweep
            | DocumentKind::Compare
            | DocumentKind::CompareResponses => 2,
            // 2: the continued parameter as `parameter` (`x`, `y`), its key in a comment line.
            DocumentKind::Branch | DocumentKind::Boundary => 2,
            // 2: the branches of twice the period from doublings: each row's `branch`, `ends`.
            DocumentKind::TrainBranch => 2,
            DocumentKind::Time
            | DocumentKind::Spectrum
            | DocumentKind::Poincare
            | DocumentKind::Bifurcation
            | DocumentKind::Map => 1,
            DocumentKind::TrainSteady
            | DocumentKind::TrainSweep
            | DocumentKind::TrainTime
            | DocumentKind::TrainBoundary
            | DocumentKind::TrainPoincare
            | DocumentKind::TrainBifurcation
            | DocumentKind::TrainAttractors
            | DocumentKind::TrainSpectrum
            | DocumentKind::TrainCompare
            | DocumentKind::TrainCompareResponses
            | DocumentKind::TrainMap => 1,
        }
    }

    /// `backlash.<name>/<N>`.
    pub fn tag(self) -> String {
        format!("backlash.{}/{}", self.as_str(), self.version())
    }

    /// The first line of a CSV of this kind, with its newline.
    pub fn csv_line(self) -> String {
        format!("# {}\n", self.tag())
    }

    /// Checks a `backlash.<name>/<N>` tag: this kind, a version this build reads.
    pub fn accepts(self, tag: &str) -> Result<()> {
        let expected = self.tag();
        let rest = tag.strip_prefix("backlash.").and_then(|r| r.split_once('/'));
        let Some((name, version)) = rest else {
            return Err(Error::Input(format!("format `{tag}` is not a backlash format (expected {expected})")));
        };
        if name != self.as_str() {
            return Err(Error::Input(format!("format `{tag}` is not {expected}")));
        }
        match version.parse::<u32>() {
            Ok(n) if (1..=self.version()).contains(&n) => Ok(()),
            Ok(n) if n > self.version() => {
                Err(Error::Input(format!("format `{tag}` is newer than this build reads ({expected}, {PROGRAM})")))
            }
            _ => Err(Error::Input(format!("format `{tag}`: `{version}` is not a version"))),
        }
    }
}

/// A document: its format and program, then the body's own fields.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Document<T> {
    /// `backlash.<kind>/<N>`.
    pub format: String,
    /// The program that wrote it.
    pub program: String,
    /// What the document holds, its fields beside the two above.
    #[serde(flatten)]
    pub body: T,
}

impl<T> Document<T> {
    /// A document of `kind` written by this build.
    pub fn new(kind: DocumentKind, body: T) -> Document<T> {
        Document { format: kind.tag(), program: PROGRAM.to_string(), body }
    }
}

/// A number in CSV, as every table of the program writes it: its shortest round-trip form,
/// an empty field where it is not finite (no number: an unbounded row's measures).
pub fn csv_number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
    }
}

/// One CSV table, as every CSV writer of the program builds it: the format's `#` line, further
/// `#` lines, the column line, and rows of fields joined by commas.
#[derive(Debug, Clone, Default)]
pub struct Table {
    text: String,
}

impl Table {
    /// A table headed by the `# backlash.<kind>/<N>` line of `kind`, where it has one.
    pub fn new(kind: Option<DocumentKind>) -> Table {
        Table { text: kind.map_or(String::new(), DocumentKind::csv_line) }
    }

    /// A `# ` line.
    pub fn comment(&mut self, line: &str) -> &mut Table {
        self.text.push_str("# ");
        self.text.push_str(line);
        self.text.push('\n');
        self
    }

    /// A line of fields (the column line, or a row) joined by commas.
    pub fn row<I, T>(&mut self, fields: I) -> &mut Table
    where
        I: IntoIterator<Item = T>,
        T: AsRef<str>,
    {
        for (i, field) in fields.into_iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            self.text.push_str(field.as_ref());
        }
        self.text.push('\n');
        self
    }

    /// The table's text.
    pub fn finish(self) -> String {
        self.text
    }
}

/// The JSON text of a document of `kind` holding `body` (pretty, with a final newline).
pub fn to_json<T: Serialize>(kind: DocumentKind, body: &T) -> String {
    let mut text = serde_json::to_string_pretty(&Document::new(kind, body)).unwrap_or_default();
    text.push('\n');
    text
}

/// Reads a JSON document of `kind` as the CLI writes it: its format checked first.
pub fn read<T: DeserializeOwned>(kind: DocumentKind, text: &str) -> Result<T> {
    #[derive(Deserialize)]
    struct Head {
        format: Option<String>,
    }
    let head: Head = serde_json::from_str(text).map_err(|e| Error::Input(format!("not a JSON document: {e}")))?;
    let Some(tag) = head.format else {
        return Err(Error::Input(format!("the document has no `format` (expected {})", kind.tag())));
    };
    kind.accepts(&tag)?;
    let document: Document<T> = serde_json::from_str(text).map_err(|e| Error::Input(format!("{tag}: {e}")))?;
    Ok(document.body)
}

/// Checks the first line of a CSV of `kind`.
pub fn check_csv(kind: DocumentKind, text: &str) -> Result<()> {
    let first = text.lines().next().unwrap_or("");
    let Some(tag) = first.strip_prefix("# ") else {
        return Err(Error::Input(format!("the first line is not `# {}`", kind.tag())));
    };
    kind.accepts(tag.trim())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_writes_its_lines_and_numbers_one_way() {
        let mut t = Table::new(Some(DocumentKind::Branch));
        t.comment("parameter: omega").row(["a", "b"]).row([csv_number(0.1), csv_number(f64::NAN)]);
        let expected = format!("# {}\n# parameter: omega\na,b\n0.1,\n", DocumentKind::Branch.tag());
        assert_eq!(t.finish(), expected);
        assert_eq!((csv_number(1e-300), csv_number(f64::INFINITY)), ("1e-300".into(), String::new()));
    }

    #[test]
    fn tags_are_checked_by_kind_and_version() {
        // Every version up to this build's is read; a later one is refused by name.
        assert!(DocumentKind::Sweep.accepts("backlash.sweep/1").is_ok());
        assert!(DocumentKind::Sweep.accepts("backlash.sweep/2").is_ok());
        let newer = DocumentKind::Sweep.accepts("backlash.sweep/3").unwrap_err().to_string();
        assert!(newer.contains("newer than this build reads"), "{newer}");
        assert!(DocumentKind::Sweep
            .accepts("backlash.time/1")
            .unwrap_err()
            .to_string()
            .contains("is not backlash.sweep/2"));
        assert!(DocumentKind::Sweep.accepts("other/1").is_err());
        assert!(DocumentKind::Sweep.accepts("backlash.sweep/x").is_err());
        assert!(DocumentKind::Sweep.accepts("backlash.sweep/0").is_err());
        let names: std::collections::HashSet<_> = DocumentKind::ALL.iter().map(|k| k.as_str()).collect();
        assert_eq!(names.len(), DocumentKind::ALL.len());
    }

    #[test]
    fn a_document_reads_back_its_body() {
        let text = to_json(DocumentKind::Steady, &serde_json::json!({"omega": 0.5}));
        assert!(text.starts_with("{\n  \"format\": \"backlash.steady/2\",\n  \"program\": \"backlash "), "{text}");
        let body: serde_json::Value = read(DocumentKind::Steady, &text).unwrap();
        assert_eq!(body["omega"], 0.5);
        assert!(read::<serde_json::Value>(DocumentKind::Sweep, &text).is_err());
        assert!(read::<serde_json::Value>(DocumentKind::Steady, "{\"omega\": 1}")
            .unwrap_err()
            .to_string()
            .contains("no `format`"));
    }
}
