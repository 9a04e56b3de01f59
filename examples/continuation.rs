//! The exact branch over w with its folds and grazings, then the drive-side grazing curve (the
//! single-sided rattle threshold) over w and the mean force: `cargo run --release --example
//! continuation --no-default-features`.

use backlash::continuation::{boundary, branch, ContinuationSettings, EventKind, ParameterRange};
use backlash::{preset, Control};

fn main() -> backlash::Result<()> {
    let model = preset::load("table1_b01", None)?.model;
    let settings = ContinuationSettings::default();
    let omega = ParameterRange::new("omega", 0.6, 1.1, &model)?;
    let found = branch(&model, &omega, [0.0, 0.0], &settings, &Control::new(), &|_| {})?;
    println!("branch: {} points; ends: {}", found.rows.len(), found.ends.join("; "));
    for event in &found.events {
        println!("  {:?} at w = {:.6}, amplitude {:.6}", event.kind, event.parameter, event.orbit.point.amplitude);
    }
    let force = ParameterRange::new("mean_force", 0.0, 0.01, &model)?;
    let curves = boundary(&model, EventKind::GrazingDrive, &omega, &force, [0.0, 0.0], &settings, &Control::new())?;
    for curve in &curves.curves {
        let (first, last) = (&curve.points[0], &curve.points[curve.points.len() - 1]);
        println!(
            "grazing curve: {} points from (w {:.4}, Fm {:.5}) to (w {:.4}, Fm {:.5}); ends {:?}",
            curve.points.len(),
            first.x,
            first.y,
            last.x,
            last.y,
            curve.ends
        );
    }
    Ok(())
}
