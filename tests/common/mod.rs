//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod trains;

use backlash::{Harmonic, Model};
use serde_json::Value;

pub struct Case {
    pub name: String,
    pub model: Model,
    pub initial: [f64; 2],
    pub transient: Vec<[f64; 3]>,
    pub steady: Value,
}

/// The reference cases copied from `../shared/reference/cases.json` (computed by an
/// independent 8th-order integrator at rtol 1e-12).
pub fn reference_cases() -> Vec<Case> {
    let text = include_str!("../data/reference_cases.json");
    let all: serde_json::Map<String, Value> = serde_json::from_str(text).unwrap();
    all.into_iter()
        .map(|(name, case)| {
            let p = &case["params"];
            let f = |k: &str| p[k].as_f64().unwrap();
            let harmonics = p["harmonics"]
                .as_array()
                .unwrap()
                .iter()
                .map(|h| Harmonic {
                    order: h[0].as_u64().unwrap() as u32,
                    amplitude: h[1].as_f64().unwrap(),
                    phase: h[2].as_f64().unwrap(),
                })
                .collect();
            let model = Model {
                inertia: f("I"),
                stiffness: f("K"),
                damping: f("C"),
                stiffness_ratio: f("alpha"),
                drive_clearance: f("b"),
                back_clearance: f("b"),
                mean_force: f("Fm"),
                harmonics,
                omega: f("omega"),
                ..Model::default()
            };
            let initial = [case["initial"][0].as_f64().unwrap(), case["initial"][1].as_f64().unwrap()];
            let transient = case["transient"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| [r[0].as_f64().unwrap(), r[1].as_f64().unwrap(), r[2].as_f64().unwrap()])
                .collect();
            Case { name, model, initial, transient, steady: case["steady"].clone() }
        })
        .collect()
}

/// Seed Table 1 with the given half backlash.
pub fn table1(half_backlash: f64, omega: f64) -> Model {
    Model {
        inertia: 1.0,
        stiffness: 1.0,
        damping: 0.05,
        stiffness_ratio: 0.25,
        mean_force: 0.005,
        harmonics: vec![Harmonic { order: 1, amplitude: 0.03, phase: 0.0 }],
        omega,
        ..Model::default()
    }
    .with_half_backlash(half_backlash)
}

/// Runs the program with `args` (no user folder; `threads` rayon threads): exit code,
/// standard output, standard error.
pub fn run_with_threads(args: &[&str], threads: &str) -> (i32, String, String) {
    // Only the tests of the command line run it; the library's tests build without it.
    let Some(binary) = option_env!("CARGO_BIN_EXE_backlash") else {
        panic!("the binary needs the features cli, tui and plot");
    };
    let out = std::process::Command::new(binary)
        .args(args)
        .env("XDG_CONFIG_HOME", "/nonexistent-backlash-test")
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().unwrap_or(-1), text(&out.stdout), text(&out.stderr))
}

/// A fresh empty folder for one test, removed at the end.
pub struct Folder(pub std::path::PathBuf);

impl Folder {
    pub fn new(name: &str) -> Folder {
        let dir = std::env::temp_dir().join(format!("backlash-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Folder(dir)
    }

    /// A file in the folder, as an argument.
    pub fn path(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The gear pair as a one-coordinate piecewise system (the n-dimensional exact flow's input):
/// I d'' + C d' + K fs(d) = I (Fm + sum Fp sin).
pub fn pair_as_system(model: &Model) -> backlash::orbit::piecewise::PiecewiseSystem {
    use backlash::orbit::linear::{Forcing, LinearSystem};
    use backlash::orbit::piecewise::{Clearance, PiecewiseSystem};
    use nalgebra::{DMatrix, DVector};
    let i = model.inertia;
    PiecewiseSystem {
        linear: LinearSystem {
            mass: DMatrix::from_row_slice(1, 1, &[i]),
            damping: DMatrix::from_row_slice(1, 1, &[model.damping]),
            stiffness: DMatrix::zeros(1, 1),
            mean_force: DVector::from_row_slice(&[i * model.mean_force]),
            harmonics: model
                .harmonics
                .iter()
                .map(|h| Forcing {
                    order: h.order,
                    amplitude: DVector::from_row_slice(&[i * h.amplitude]),
                    phase: h.phase,
                })
                .collect(),
            omega: model.omega,
        },
        clearances: vec![Clearance {
            direction: DVector::from_row_slice(&[1.0]),
            stiffness: model.stiffness,
            restoring: backlash::model::Restoring::new(model),
        }],
    }
}

/// The train's motion by the classic Runge-Kutta method at `steps` a period, each clearance's
/// region held over a step and every crossing located by bisecting the step onto it: an
/// integration independent of the exact flow's closed forms and root search.
pub fn runge_kutta(
    train: &backlash::train::Train,
    z0: &nalgebra::DVector<f64>,
    periods: usize,
    steps: usize,
) -> nalgebra::DVector<f64> {
    let n = train.coordinates();
    let fs: Vec<_> = train.clearances.iter().map(|c| c.restoring()).collect();
    let inverse_mass = train.mass.clone().try_inverse().unwrap();
    let region = |z: &nalgebra::DVector<f64>, j: usize| fs[j].region(train.gap(j, z).0);
    let field = |t: f64, z: &nalgebra::DVector<f64>, regions: &[usize]| -> nalgebra::DVector<f64> {
        let (q, v) = (z.rows(0, n), z.rows(n, n));
        let mut force = &train.mean_force - &train.damping * v - &train.stiffness * q;
        for h in &train.harmonics {
            force += &h.amplitude * (h.order as f64 * train.omega * t + h.phase).sin();
        }
        for (j, c) in train.clearances.iter().enumerate() {
            let u = c.direction.dot(&q);
            let r = regions[j];
            force -= &c.direction * (c.stiffness * (fs[j].slopes[r] * u + fs[j].offsets[r]));
        }
        let mut out = nalgebra::DVector::zeros(2 * n);
        out.rows_mut(0, n).copy_from(&v);
        out.rows_mut(n, n).copy_from(&(&inverse_mass * force));
        out
    };
    let step = |t: f64, z: &nalgebra::DVector<f64>, h: f64, regions: &[usize]| -> nalgebra::DVector<f64> {
        let k1 = field(t, z, regions);
        let k2 = field(t + h / 2.0, &(z + &k1 * (h / 2.0)), regions);
        let k3 = field(t + h / 2.0, &(z + &k2 * (h / 2.0)), regions);
        let k4 = field(t + h, &(z + &k3 * h), regions);
        z + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
    };
    let h = train.period() / steps as f64;
    let (mut t, mut z) = (0.0, z0.clone());
    let mut regions: Vec<usize> = (0..fs.len()).map(|j| region(&z, j)).collect();
    let end = train.period() * periods as f64;
    let mut k = 0;
    while k < periods * steps {
        let t_next = (k + 1) as f64 * h;
        let mut span = t_next - t;
        let next = step(t, &z, span, &regions);
        let changed = (0..fs.len()).any(|j| region(&next, j) != regions[j]);
        if !changed {
            (t, z) = (t_next, next);
            k += 1;
            continue;
        }
        // Bisect the step onto the first crossing, step to just past it and switch regions.
        let (mut lo, mut hi) = (0.0, span);
        while hi - lo > 1e-15 * end {
            let mid = 0.5 * (lo + hi);
            let trial = step(t, &z, mid, &regions);
            if (0..fs.len()).any(|j| region(&trial, j) != regions[j]) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        span = hi;
        z = step(t, &z, span, &regions);
        t += span;
        regions = (0..fs.len()).map(|j| region(&z, j)).collect();
        if (t_next - t).abs() <= 1e-15 * end {
            k += 1;
        }
    }
    z
}
