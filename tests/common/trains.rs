//! Random gear trains for the tests: the same trains every run.

use backlash::model::{ContactStage, Side};
use backlash::orbit::linear::Forcing;
use backlash::train::{Contact, Train, TrainClearance};
use backlash::Model;
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator (the tests draw the same trains every run).
pub struct Draw(pub u64);

impl Draw {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn within(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    pub fn index(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
}

/// A random train: n masses in a chain grounded at the first, Rayleigh damping, one harmonic
/// force and a mean force, 1 to 3 clearances along a mass or between neighbours with
/// asymmetric, unilateral or staged sides.
pub fn random_train(draw: &mut Draw, n: usize) -> Train {
    let mut mass = DMatrix::from_fn(n, n, |_, _| draw.within(-0.3, 0.3));
    mass = &mass * mass.transpose() + DMatrix::from_diagonal(&DVector::from_fn(n, |_, _| draw.within(0.5, 2.0)));
    let mut stiffness = DMatrix::zeros(n, n);
    for i in 0..n {
        let k = draw.within(0.2, 1.5);
        stiffness[(i, i)] += k;
        if i > 0 {
            stiffness[(i - 1, i - 1)] += k;
            stiffness[(i - 1, i)] -= k;
            stiffness[(i, i - 1)] -= k;
        }
    }
    let damping = &stiffness * draw.within(0.01, 0.05) + &mass * draw.within(0.0, 0.03);
    let mut amplitude = DVector::zeros(n);
    amplitude[draw.index(n)] = draw.within(0.1, 0.4);
    let mean_force = DVector::from_fn(n, |_, _| draw.within(-0.02, 0.02));
    let count = 1 + draw.index(3.min(n));
    let clearances = (0..count)
        .map(|j| {
            let mut direction = DVector::zeros(n);
            direction[j] = 1.0;
            if j + 1 < n && draw.next() < 0.5 {
                direction[j + 1] = -1.0;
            }
            let drive = Contact::At(draw.within(0.02, 0.2));
            let back = if draw.next() < 0.3 { Contact::None } else { Contact::At(draw.within(-0.01, 0.2)) };
            let stages = match (drive, draw.next() < 0.4) {
                (Contact::At(b), true) => vec![ContactStage { side: Side::Drive, at: b + 0.1, stiffness: 2.5 }],
                _ => Vec::new(),
            };
            TrainClearance {
                direction,
                stiffness: draw.within(1.0, 5.0),
                stiffness_ratio: if draw.next() < 0.5 { 0.0 } else { draw.within(0.0, 0.3) },
                drive,
                back,
                stages,
            }
        })
        .collect();
    Train {
        names: (1..=n).map(|i| format!("q{i}")).collect(),
        mass,
        damping,
        stiffness,
        mean_force,
        harmonics: vec![Forcing { order: 1, amplitude, phase: draw.within(-3.0, 3.0) }],
        omega: draw.within(0.5, 1.5),
        clearances,
    }
}

/// The train with its forces and clearances scaled by s: every displacement answer scales by s.
pub fn scaled(train: &Train, s: f64) -> Train {
    let mut scaled = train.clone();
    scaled.mean_force *= s;
    for h in &mut scaled.harmonics {
        h.amplitude *= s;
    }
    for c in &mut scaled.clearances {
        for side in [&mut c.drive, &mut c.back] {
            if let Contact::At(b) = side {
                *b *= s;
            }
        }
    }
    scaled
}

/// The gear pair as a train of one coordinate: I d'' + C d' + K fs(d) = I (Fm + Fp sin).
pub fn pair_train(model: &Model) -> Train {
    let i = model.inertia;
    Train {
        names: vec!["d".into()],
        mass: DMatrix::from_element(1, 1, i),
        damping: DMatrix::from_element(1, 1, model.damping),
        stiffness: DMatrix::zeros(1, 1),
        mean_force: DVector::from_element(1, i * model.mean_force),
        harmonics: model
            .harmonics
            .iter()
            .map(|h| Forcing { order: h.order, amplitude: DVector::from_element(1, i * h.amplitude), phase: h.phase })
            .collect(),
        omega: model.omega,
        clearances: vec![TrainClearance {
            direction: DVector::from_element(1, 1.0),
            stiffness: model.stiffness,
            stiffness_ratio: model.stiffness_ratio,
            drive: Contact::At(model.drive_clearance),
            back: Contact::At(model.back_clearance),
            stages: model.stages.clone(),
        }],
    }
}

/// x solving (K - nu^2 M + i nu C) x = F as a real system of 2n: the real parts, then the
/// imaginary ones (the closed form of a linear train's response at frequency nu).
pub fn linear_response(stiffness: &DMatrix<f64>, train: &Train, nu: f64, force: &DVector<f64>) -> DVector<f64> {
    let n = train.coordinates();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let real = stiffness - &train.mass * (nu * nu);
    let imaginary = &train.damping * nu;
    a.view_mut((0, 0), (n, n)).copy_from(&real);
    a.view_mut((n, n), (n, n)).copy_from(&real);
    a.view_mut((0, n), (n, n)).copy_from(&(-&imaginary));
    a.view_mut((n, 0), (n, n)).copy_from(&imaginary);
    let mut b = DVector::zeros(2 * n);
    b.rows_mut(0, n).copy_from(force);
    a.lu().solve(&b).expect("a damped train's dynamic stiffness is invertible")
}

/// A random train of 3 coordinates whose clearances (50 wide, slope 0.4 inside) never close,
/// and its stiffness with every clearance's inner slope: K + sum alpha_j k_j w_j w_j^T.
pub fn never_closing() -> (Train, DMatrix<f64>) {
    let mut train = random_train(&mut Draw(5), 3);
    for c in &mut train.clearances {
        (c.drive, c.back, c.stiffness_ratio, c.stages) = (Contact::At(50.0), Contact::At(50.0), 0.4, Vec::new());
    }
    let mut inner = train.stiffness.clone();
    for c in &train.clearances {
        inner += &c.direction * c.direction.transpose() * (c.stiffness * c.stiffness_ratio);
    }
    (train, inner)
}

/// One mass with one stop (drive side, gap 0.5) and no spring, damped, forced at w = 1: pushed
/// into the stop (mean_force.1 > 0) it rattles there; pushed away it drifts without bound.
pub fn free_mass() -> backlash::train::file::TrainPreset {
    let text = r#"
name = "free_mass"
description = "one mass with one stop and no spring"
[train]
mass = [[1.0]]
damping = [[0.1]]
stiffness = [[0.0]]
mean_force = [0.0]
omega = 1.0
[[train.harmonics]]
order = 1
amplitude = [0.1]
phase = 0.0
[[train.clearances]]
direction = [1.0]
stiffness = 1.0
stiffness_ratio = 0.0
drive_clearance = 0.5
back_clearance = "none"
"#;
    backlash::train::file::parse(text, "free_mass.toml").unwrap()
}
