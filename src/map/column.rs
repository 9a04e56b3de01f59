//! A map's columns: a measure of the gear pair's steady state, or of one clearance of a
//! train's (`u2_amplitude`), and what a cell's steady state reads in each.

use super::measure::{regime_code, stability_code, Measure};
use crate::error::{Error, Result};
use crate::rattle::Regime;
use crate::response::SweepPoint;
use crate::solution::Stability;

/// One column of a map: a measure, of clearance `clearance` (0-based) for the measures a
/// train has per clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Column {
    /// What is measured.
    pub measure: Measure,
    /// The train's clearance it is measured on (its u_j = w_j . q); None for a gear pair's
    /// columns and a train's whole-motion measures (period, stability, Lyapunov exponent).
    pub clearance: Option<usize>,
}

/// The measures a train's map has of each clearance.
const PER_CLEARANCE: [Measure; 9] = [
    Measure::Amplitude,
    Measure::Max,
    Measure::Min,
    Measure::Mean,
    Measure::ImpactsDrive,
    Measure::ImpactsBack,
    Measure::ClearanceFraction,
    Measure::ImpactVelocityMax,
    Measure::Regime,
];

/// The measures a train's map has of its whole motion.
const WHOLE: [Measure; 4] = [Measure::Period, Measure::Stable, Measure::Stability, Measure::Lyapunov];

impl Column {
    /// A gear pair's column.
    pub const fn pair(measure: Measure) -> Column {
        Column { measure, clearance: None }
    }

    /// `measure` of clearance `clearance` where the measure is one a train has per
    /// clearance, else of the whole motion (period, stability, Lyapunov exponent: no
    /// clearance). A gear pair's columns are those with `clearance` None.
    pub fn of(measure: Measure, clearance: Option<usize>) -> Column {
        Column { measure, clearance: clearance.filter(|_| !WHOLE.contains(&measure)) }
    }

    /// Its name: the measure's (`amplitude`), with the clearance's prefix where it has one
    /// (`u2_amplitude`, numbered from 1 as the sweep's columns are).
    pub fn name(&self) -> String {
        match self.clearance {
            Some(j) => format!("u{}_{}", j + 1, self.measure.name()),
            None => self.measure.name().to_string(),
        }
    }

    /// A column by name: `uJ_MEASURE` (a train's clearance J) or a measure's name.
    pub fn parse(name: &str) -> Result<Column> {
        let name = name.trim();
        let digits = |j: &str| !j.is_empty() && !j.starts_with('0') && j.bytes().all(|b| b.is_ascii_digit());
        let clearance = name.strip_prefix('u').and_then(|rest| rest.split_once('_')).filter(|(j, _)| digits(j));
        match clearance {
            Some((j, measure)) => {
                let j: usize = j.parse().map_err(|_| Error::Input(format!("`{name}`: no clearance {j}")))?;
                Ok(Column { measure: Measure::parse(measure)?, clearance: Some(j - 1) })
            }
            None => Measure::parse(name).map(Column::pair),
        }
    }

    /// Every column a train with `clearances` clearances can be mapped by: its whole
    /// motion's measures, then each clearance's.
    pub fn train_columns(clearances: usize) -> Vec<Column> {
        let mut out: Vec<Column> = WHOLE.into_iter().map(Column::pair).collect();
        for j in 0..clearances {
            out.extend(PER_CLEARANCE.map(|measure| Column { measure, clearance: Some(j) }));
        }
        out
    }

    /// What a train's map shows unless told otherwise: each clearance's amplitude, the
    /// period, each clearance's regime.
    pub fn train_default(clearances: usize) -> Vec<Column> {
        let each = |measure| (0..clearances).map(move |j| Column { measure, clearance: Some(j) });
        each(Measure::Amplitude).chain([Column::pair(Measure::Period)]).chain(each(Measure::Regime)).collect()
    }

    /// Refuses a column a train with `clearances` clearances does not have, naming those it
    /// has.
    pub fn check_train(&self, clearances: usize) -> Result<()> {
        if Column::train_columns(clearances).contains(self) {
            return Ok(());
        }
        let names: Vec<String> = Column::train_columns(clearances).iter().map(Column::name).collect();
        Err(Error::Input(format!(
            "unknown measure `{}` of a train with {clearances} clearance{}; valid: {}",
            self.name(),
            if clearances == 1 { "" } else { "s" },
            names.join(", ")
        )))
    }

    /// Refuses a train's column on a gear pair.
    pub fn check_pair(&self) -> Result<()> {
        match self.clearance {
            None => Ok(()),
            Some(_) => Err(Error::Input(format!(
                "unknown measure `{}`: a gear pair has one clearance, measured without a prefix (as `{}`)",
                self.name(),
                self.measure.name()
            ))),
        }
    }
}

/// What a cell reads in one column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// A finite number.
    Number(f64),
    /// A period in excitation periods.
    Period(u32),
    /// Stable or not.
    Flag(bool),
    /// Stable, neutral or unstable.
    Stability(Stability),
    /// The rattle regime.
    Regime(Regime),
}

impl Reading {
    /// As a number, for colouring: as [`Measure::value`] codes it.
    pub fn value(self) -> f64 {
        match self {
            Reading::Number(v) => v,
            Reading::Period(p) => f64::from(p),
            Reading::Flag(b) => f64::from(u8::from(b)),
            Reading::Stability(s) => stability_code(s),
            Reading::Regime(r) => regime_code(r),
        }
    }

    /// As a map's CSV writes it: numbers in their shortest round-trip form, words as their
    /// names.
    pub fn text(self) -> String {
        match self {
            Reading::Number(v) => crate::format::csv_number(v),
            Reading::Period(p) => p.to_string(),
            Reading::Flag(b) => b.to_string(),
            Reading::Stability(s) => s.as_str().to_string(),
            Reading::Regime(r) => r.as_str().to_string(),
        }
    }
}

/// A steady state a map's cell can hold: what it reads in each column it has (None where it
/// has no value there).
pub trait MapPoint {
    /// The reading in `column`.
    fn reading(&self, column: Column) -> Option<Reading>;
}

impl MapPoint for SweepPoint {
    fn reading(&self, column: Column) -> Option<Reading> {
        if column.clearance.is_some() {
            return None;
        }
        let reading = match column.measure {
            Measure::Period => Reading::Period(self.period?),
            Measure::Stable => Reading::Flag(self.stable?),
            Measure::Stability => Reading::Stability(self.stability?),
            Measure::Regime => Reading::Regime(self.rattle.regime),
            // Not a number (an unbounded cell's measures): no value.
            m => Reading::Number(m.value(self)?),
        };
        Some(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_trains_list_what_they_have() {
        for c in Column::train_columns(3).into_iter().chain(Measure::ALL.map(Column::pair)) {
            assert_eq!(Column::parse(&c.name()).unwrap(), c, "{}", c.name());
        }
        assert_eq!(Column::parse("u12_max").unwrap(), Column { measure: Measure::Max, clearance: Some(11) });
        for bad in ["u0_max", "u01_max", "u1_", "u1_rms_x", "ux_max"] {
            assert!(Column::parse(bad).is_err(), "{bad}");
        }
        // u_amplitude is the gear pair's u = d - e(t), not a clearance.
        assert_eq!(Column::parse("u_amplitude").unwrap(), Column::pair(Measure::UAmplitude));
        let e = Column::parse("u3_amplitude").unwrap().check_train(2).unwrap_err().to_string();
        assert!(e.contains("2 clearances") && e.contains("u2_regime"), "{e}");
        assert!(Column::parse("rms").unwrap().check_train(2).is_err());
        assert!(Column::parse("u1_amplitude").unwrap().check_pair().is_err());
        let names: Vec<String> = Column::train_default(2).iter().map(Column::name).collect();
        assert_eq!(names, ["u1_amplitude", "u2_amplitude", "period", "u1_regime", "u2_regime"]);
    }
}
