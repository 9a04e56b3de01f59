//! Speed of the interactive view (`cargo bench --bench tui`): drawing a full frame, a slider
//! step to the frame with the new exact result, and a key plus a frame while the worker
//! sweeps, all at 200x60. The view lives in the binary, so the binary times its own loop
//! (`backlash measure-view`) and criterion takes those times; the bytes written per slider
//! step are printed once.

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;
use std::time::Duration;

fn measure(what: &str, iterations: u64) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_backlash"))
        .args(["measure-view", what, "--iterations", &iterations.to_string()])
        .output()
        .expect("the backlash binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

fn timed(c: &mut Criterion, name: &str, what: &'static str) {
    c.bench_function(name, |b| {
        b.iter_custom(|iterations| Duration::from_nanos(measure(what, iterations).parse().expect("nanoseconds")))
    });
}

fn frames(c: &mut Criterion) {
    eprintln!("{}", measure("bytes", 10));
    timed(c, "draw a full frame 200x60 (main view, table1 b=0.1)", "draw");
    timed(c, "slider step to the frame with the new exact result (200x60)", "step");
    timed(c, "key and frame on the UI thread while the worker sweeps (200x60)", "busy");
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = frames
}
criterion_main!(benches);
