//! Sweeps a preset's frequency range with Ritz, checked against the exact flow, and prints
//! the rows as CSV: `cargo run --example sweep_csv --no-default-features -- table1_b01`.

use backlash::format::DocumentKind;
use backlash::methods::config::{Config, RitzConfig};
use backlash::methods::ritz::Force;
use backlash::response::{Directions, SweepRequest, SWEEP_COLUMNS};
use backlash::sweep::frequency_response;
use backlash::{preset, Control};

fn main() -> backlash::Result<()> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "table1_b01".into());
    let preset = preset::load(&name, None)?;
    let ritz = RitzConfig { harmonics: vec![1, 3, 5], force: Force::Poly3, ..RitzConfig::default() }.method()?;
    let range = preset.sweep;
    let request = SweepRequest { from: range.from, to: range.to, points: range.points, directions: Directions::Both };
    let response = frequency_response(ritz.as_ref(), &preset.model, &request, [0.0, 0.0], &Control::new(), &|_| {})?;
    print!("{}", DocumentKind::Sweep.csv_line());
    println!("{}", SWEEP_COLUMNS.join(","));
    for row in &response.points {
        println!("{}", row.csv_fields().join(","));
    }
    Ok(())
}
