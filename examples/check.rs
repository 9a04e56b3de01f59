//! Holds one approximate answer (Ritz with three harmonics) against the exact flow: Newton
//! shooting from its state finds the nearest exact orbit, and the verdict says whether the
//! answer's whole waveform is that orbit's: `cargo run --release --example check
//! --no-default-features`.

use backlash::methods::config::{Config, RitzConfig};
use backlash::periodic::{check, Answer, CheckSettings};
use backlash::{preset, Control, Model, Start};

fn main() -> backlash::Result<()> {
    let model = Model { omega: 0.85, ..preset::load("table1_b01", None)?.model };
    let ritz = RitzConfig { harmonics: vec![1, 3, 5], ..RitzConfig::default() }.method()?;
    let answer = ritz.steady(&model, &Start::default(), &Control::new())?;
    let held = check(&model, &Answer::of_steady(&answer), &CheckSettings::default(), &Control::new())?;
    println!("Ritz: amplitude {:.6}; the exact check: {:?}", answer.amplitude, held.verdict);
    if let (Some(orbit), Some(distance)) = (&held.nearest, &held.distance) {
        println!(
            "nearest exact orbit: amplitude {:.6}, {:?}; distance: amplitude {:.2e}, mean {:.2e}, waveform {:.2e}",
            orbit.amplitude, orbit.stability, distance.amplitude, distance.mean, distance.waveform
        );
    }
    if let Some(reason) = &held.reason {
        println!("why not: {reason}");
    }
    Ok(())
}
