//! The short written forms of the model's list items, as the command line and the view take
//! them: `J:AMP:PHASE` an excitation harmonic, `N:AMP:PHASE` a mesh-stiffness or
//! transmission-error term (the phase may be left out), `SIDE:AT:STIFFNESS` a contact stage,
//! and `D,V` a state. Each error says what was expected and what is wrong.

use super::{ContactStage, CosineTerm, Harmonic, Side, State};
use crate::error::{Error, Result};
use std::str::FromStr;

/// A finite number, or an error naming `what` and the text.
fn number(text: &str, what: &str) -> Result<f64> {
    let text = text.trim();
    let x: f64 = text.parse().map_err(|_| Error::Input(format!("{what} `{text}` is not a number")))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::Input(format!("{what} `{text}` is not a finite number")))
    }
}

/// ORDER:AMPLITUDE[:PHASE].
fn term(text: &str, syntax: &str) -> Result<(u32, f64, f64)> {
    let parts: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(Error::Input(format!("`{text}`: expected {syntax}")));
    }
    let order: u32 = parts[0]
        .trim()
        .parse()
        .map_err(|_| Error::Input(format!("`{text}`: order `{}` is not a positive integer", parts[0].trim())))?;
    let amplitude = number(parts[1], "amplitude")?;
    let phase = if parts.len() == 3 { super::reduce_phase(number(parts[2], "phase")?) } else { 0.0 };
    Ok((order, amplitude, phase))
}

impl FromStr for Harmonic {
    type Err = Error;

    /// `J:AMP:PHASE`, e.g. `1:0.03:0` (`1:0.03` for phase 0).
    fn from_str(text: &str) -> Result<Harmonic> {
        let (order, amplitude, phase) = term(text, "J:AMP:PHASE, e.g. 1:0.03:0")?;
        Ok(Harmonic { order, amplitude, phase })
    }
}

impl FromStr for CosineTerm {
    type Err = Error;

    /// `N:AMP:PHASE`, e.g. `1:0.2:0` (`1:0.2` for phase 0).
    fn from_str(text: &str) -> Result<CosineTerm> {
        let (order, amplitude, phase) = term(text, "N:AMP:PHASE, e.g. 1:0.2:0")?;
        Ok(CosineTerm { order, amplitude, phase })
    }
}

impl FromStr for Side {
    type Err = Error;

    fn from_str(text: &str) -> Result<Side> {
        match text.trim() {
            "drive" => Ok(Side::Drive),
            "back" => Ok(Side::Back),
            other => Err(Error::Input(format!("side `{other}` is not drive or back"))),
        }
    }
}

impl FromStr for ContactStage {
    type Err = Error;

    /// `SIDE:AT:STIFFNESS`, e.g. `drive:8:3`.
    fn from_str(text: &str) -> Result<ContactStage> {
        let parts: Vec<&str> = text.split(':').collect();
        let [side, at, stiffness] = parts[..] else {
            return Err(Error::Input(format!(
                "`{text}`: expected SIDE:AT:STIFFNESS, e.g. drive:0.3:2 (a stage's stiffness has no default)"
            )));
        };
        Ok(ContactStage { side: side.parse()?, at: number(at, "AT")?, stiffness: number(stiffness, "STIFFNESS")? })
    }
}

/// `D,V`: a state (d, d'), e.g. `0.1,0` or `-0.1,0.05`.
pub fn parse_state(text: &str) -> Result<State> {
    let parts: Vec<&str> = text.split(',').collect();
    let [d, v] = parts[..] else { return Err(Error::Input(format!("`{text}`: expected D,V, e.g. 0.1,0"))) };
    Ok([number(d, "d")?, number(v, "v")?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_syntax_reads_and_says_what_is_wrong() {
        assert_eq!("2:0.5:-1".parse::<Harmonic>().unwrap(), Harmonic { order: 2, amplitude: 0.5, phase: -1.0 });
        assert_eq!("1:0.2".parse::<CosineTerm>().unwrap(), CosineTerm { order: 1, amplitude: 0.2, phase: 0.0 });
        let stage: ContactStage = "back: 2 :3".parse().unwrap();
        assert_eq!((stage.side, stage.at, stage.stiffness), (Side::Back, 2.0, 3.0));
        assert_eq!(parse_state("-0.1,0.05").unwrap(), [-0.1, 0.05]);
        for (result, needle) in [
            ("1".parse::<Harmonic>().map(|_| ()), "expected J:AMP:PHASE"),
            ("x:1".parse::<Harmonic>().map(|_| ()), "order `x` is not a positive integer"),
            ("1:inf".parse::<CosineTerm>().map(|_| ()), "amplitude `inf` is not a finite number"),
            ("up:1:2".parse::<ContactStage>().map(|_| ()), "side `up` is not drive or back"),
            (parse_state("1").map(|_| ()), "expected D,V"),
        ] {
            let e = result.unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
