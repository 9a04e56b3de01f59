//! One row of a regime map: the exact steady states along w at one mean force, each cell's
//! rattle regime (rows are independent: a cluster runs them in parallel, see `map --shard`):
//! `cargo run --release --example map_row --no-default-features`.

use backlash::map::{self, Axis, MapSpec};
use backlash::methods::build_with;
use backlash::{preset, Control};

fn main() -> backlash::Result<()> {
    let model = preset::load("table1_b01", None)?.model;
    let spec = MapSpec::new(Axis::new("omega", 0.2, 2.0, 10)?, Axis::new("mean_force", 0.0, 0.05, 5)?);
    spec.validate(&model)?;
    let exact = build_with("exact", &[])?;
    let row = map::row(&model, exact.as_ref(), &spec, 2, &Control::new())?;
    println!("row {} at {} = {}:", row.index, spec.y.key, row.y);
    for cell in &row.cells {
        match &cell.steady {
            Ok(point) => println!("  w {:.3}: amplitude {:.5}, {:?}", cell.x, point.amplitude, point.rattle.regime),
            Err(why) => println!("  w {:.3}: {why}", cell.x),
        }
    }
    Ok(())
}
