//! Random gear trains for the tests: the same trains every run.

use backlash::model::{ContactStage, Side};
use backlash::orbit::linear::Forcing;
use backlash::train::{Contact, Train, TrainClearance};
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
