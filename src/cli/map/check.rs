//! Checking a map file's cell lines before `merge` writes anything: each line is the cell of
//! its place (row, x and y of the header's grid, in order), and each field is what its column
//! holds (a number in its round-trip form, a period, a stability or regime name).

use backlash::map::{Axis, Measure};

/// The grid and the columns a map's cell lines must follow.
pub struct CellCheck {
    xs: Vec<String>,
    ys: Vec<String>,
    measures: Vec<Measure>,
}

/// The words a categorical measure writes.
const STABILITIES: [&str; 3] = ["stable", "neutral", "unstable"];
const REGIMES: [&str; 4] = ["no_impact", "single_sided", "double_sided", "unbounded"];

impl CellCheck {
    pub fn new(x: &Axis, y: &Axis, measures: &[Measure]) -> CellCheck {
        let text = |v: Vec<f64>| v.into_iter().map(|v| format!("{v:?}")).collect();
        CellCheck { xs: text(x.values()), ys: text(y.values()), measures: measures.to_vec() }
    }

    /// The fields a cell line has: row, x, y, the measures, the error.
    pub fn width(&self) -> usize {
        self.measures.len() + 4
    }

    /// What is wrong with `line` as the cell of row `row` at the x of `column`, in words.
    pub fn check(&self, line: &str, row: usize, column: usize) -> Result<(), String> {
        let fields: Vec<&str> = line.splitn(self.width(), ',').collect();
        if fields.len() != self.width() {
            return Err(format!("{} fields where a cell has {}: `{}`", fields.len(), self.width(), shown(line)));
        }
        let (Some(y), Some(x)) = (self.ys.get(row), self.xs.get(column)) else {
            return Err(format!("a cell beyond the grid's {} x {} cells", self.xs.len(), self.ys.len()));
        };
        if fields[0] != row.to_string() {
            return Err(format!("row `{}` where the cell of row {row} belongs (a line moved or repeated?)", fields[0]));
        }
        if fields[1] != x.as_str() {
            let what = match self.xs.iter().position(|v| v == fields[1]) {
                Some(i) => format!("the x of cell {i} of the row (a line moved or repeated?)"),
                None => "no x value of the grid".to_string(),
            };
            return Err(format!("x = `{}` where cell {column} of row {row} has x = {x}: {what}", fields[1]));
        }
        if fields[2] != y.as_str() {
            return Err(format!("y = `{}` where row {row} has y = {y}", fields[2]));
        }
        let error = fields[3 + self.measures.len()];
        for (m, text) in self.measures.iter().zip(&fields[3..]) {
            if !text.is_empty() && !error.is_empty() {
                return Err(format!("{} = `{text}` in a cell whose method failed (it has no values)", m.name()));
            }
            valid(*m, text).map_err(|why| format!("{} = `{}`: {why}", m.name(), shown(text)))?;
        }
        if error.contains('"') && !(error.len() >= 2 && error.starts_with('"') && error.ends_with('"')) {
            return Err(format!("the error field `{}` is not quoted as a map writes it", shown(error)));
        }
        Ok(())
    }
}

/// Whether `text` is what measure `m` writes (empty: the cell has no such value).
fn valid(m: Measure, text: &str) -> Result<(), String> {
    if text.is_empty() {
        return Ok(());
    }
    match m {
        Measure::Period => match text.parse::<u32>() {
            Ok(p) if p >= 1 && p.to_string() == text => Ok(()),
            _ => Err("not a period (a whole number of excitation periods, 1 or more)".into()),
        },
        Measure::Stable => match text {
            "true" | "false" => Ok(()),
            _ => Err("not `true` or `false`".into()),
        },
        Measure::Stability => word(text, &STABILITIES, "stability"),
        Measure::Regime => word(text, &REGIMES, "regime"),
        _ => match text.parse::<f64>() {
            // The map writes the shortest round-trip form: other text was not written by it.
            Ok(v) if v.is_finite() && format!("{v:?}") == text => Ok(()),
            Ok(v) if v.is_finite() => Err(format!("not the form a map writes ({v:?})")),
            _ => Err("not a number".into()),
        },
    }
}

fn word(text: &str, words: &[&str], what: &str) -> Result<(), String> {
    if words.contains(&text) {
        Ok(())
    } else {
        Err(format!("no {what} (one of {})", words.join(", ")))
    }
}

/// A line cut to 60 characters for a message.
pub fn shown(line: &str) -> String {
    let cut: String = line.chars().take(60).collect();
    if cut.len() < line.len() {
        format!("{cut}...")
    } else {
        cut
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_checked() {
        let x = Axis::new("omega", 0.5, 0.7, 3).unwrap();
        let y = Axis::new("mean_force", 0.0, 0.01, 2).unwrap();
        let check = CellCheck::new(&x, &y, &[Measure::Amplitude, Measure::Period, Measure::Regime]);
        let (x1, y1) = (format!("{:?}", x.values()[1]), format!("{:?}", y.values()[1]));
        let good = format!("1,{x1},{y1},0.1923,2,double_sided,");
        assert_eq!(check.check(&good, 1, 1), Ok(()));
        assert_eq!(check.check(&format!("1,{x1},{y1},,,,\"solver failed: no, orbit\""), 1, 1), Ok(()));
        for (line, says) in [
            (good.replace("0.1923", "0.1923abc"), "amplitude = `0.1923abc`: not a number"),
            (good.replace("double_sided", "triple_sided"), "regime = `triple_sided`: no regime"),
            (good.replace(",2,", ",0,"), "period = `0`"),
            (good.replace("0.1923", "1e400"), "amplitude = `1e400`: not a number"),
            (good.replace("0.1923", "0.19230"), "not the form a map writes"),
            (good.replacen('1', "0", 1), "row `0` where the cell of row 1 belongs"),
            (good.replace(&x1, "0.61"), "no x value of the grid"),
            (good.replace(&y1, "0.02"), "where row 1 has y"),
            (good.replace(",double_sided,", ",double_sided"), "fields where a cell has 7"),
            (format!("{good}\"failed\""), "in a cell whose method failed"),
        ] {
            let e = check.check(&line, 1, 1).unwrap_err();
            assert!(e.contains(says), "{line}: {e}");
        }
        let e = check.check(&good, 1, 2).unwrap_err();
        assert!(e.contains("the x of cell 1 of the row"), "{e}");
    }
}
