//! The measures of a train's motion over a window from its state at t = 0: each coordinate's
//! and each clearance's extremes, amplitude and mean (extrema refined on the flow), and each
//! clearance's rattle from the run's exact crossings.

use super::steady::{ClearanceMeasures, CoordinateMeasures, TrainState, TrainSteady, TrainSystem};
use super::{Contact, Train};
use crate::error::Result;
use crate::orbit::piecewise::{Crossing, Walk};
use crate::rattle::Rattle;

/// Samples a period over which extrema are bracketed before they are refined on the flow.
const SAMPLES: usize = 64;

/// `count` equal intervals of [0, span]: the last time is the span itself (span * count /
/// count may round one ulp past it, out of the run).
fn sample_times(span: f64, count: usize) -> Vec<f64> {
    (0..=count).map(|i| if i == count { span } else { span * i as f64 / count as f64 }).collect()
}

/// The measures of the motion from z at t = 0 over `periods` excitation periods.
pub(crate) fn measure(system: &TrainSystem, z: &TrainState, periods: u32) -> Result<TrainSteady> {
    let train = system.train;
    let (n, m) = (train.coordinates(), train.clearances.len());
    let span = train.period() * periods as f64;
    let count = SAMPLES * periods as usize;
    let times = sample_times(span, count);
    let mut crossings: Vec<Crossing> = Vec::new();
    let run = system.flow.walk(0.0, z.clone(), span, &times, false, &mut |c| crossings.push(c.clone()))?;
    let samples = run.samples;
    let integral = system.flow.integral(0.0, z.clone(), span)?;
    // Each quantity a . z (a gap or a coordinate, with its rate b . z): its extrema bracketed
    // on the samples and refined where its rate changes sign, on the flow.
    // Only brackets that can hold the extreme are refined: over one sample interval dt the
    // quantity rises at most (the fastest rate sampled, doubled for its peaks between samples)
    // times dt past its ends.
    let dt = span / count as f64;
    let extent = |position: &dyn Fn(&TrainState) -> (f64, f64)| -> Result<(f64, f64)> {
        let values: Vec<(f64, f64)> = samples.iter().map(position).collect();
        let (mut lo, mut hi) =
            values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v.0), h.max(v.0)));
        let reach = 2.0 * dt * values.iter().fold(0.0f64, |m, v| m.max(v.1.abs()));
        let (sample_lo, sample_hi) = (lo, hi);
        for i in 0..values.len().saturating_sub(1) {
            let ((x0, v0), (x1, v1)) = (values[i], values[i + 1]);
            let peak = v0 > 0.0 && v1 <= 0.0 && x0.max(x1) + reach >= sample_hi;
            let trough = v0 < 0.0 && v1 >= 0.0 && x0.min(x1) - reach <= sample_lo;
            if peak || trough {
                let x = refine(&*system.flow, times[i], &samples[i], times[i + 1], position)?;
                (lo, hi) = (lo.min(x), hi.max(x));
            }
        }
        Ok((lo, hi))
    };
    let mut clearances = Vec::with_capacity(m);
    for j in 0..m {
        let (lo, hi) = extent(&|s: &TrainState| train.gap(j, s))?;
        let mean = train.gap(j, &integral).0 / span;
        let rattle = rattle(train, j, z, span, periods, &crossings);
        clearances.push(ClearanceMeasures { max: hi, min: lo, amplitude: 0.5 * (hi - lo), mean, rattle });
    }
    let mut coordinates = Vec::with_capacity(n);
    for i in 0..n {
        let (lo, hi) = extent(&|s: &TrainState| (s[i], s[n + i]))?;
        coordinates.push(CoordinateMeasures {
            name: train.names[i].clone(),
            max: hi,
            min: lo,
            amplitude: 0.5 * (hi - lo),
        });
    }
    Ok(TrainSteady::of_measures(train.omega, clearances, coordinates, z.iter().copied().collect(), crossings.len()))
}

/// The extremum of a quantity whose rate changes sign between (t0, z0) and t1: the quantity
/// where the rate is zero, that instant found by the Illinois method on the flow.
fn refine(
    flow: &dyn Walk,
    t0: f64,
    z0: &TrainState,
    t1: f64,
    position: &dyn Fn(&TrainState) -> (f64, f64),
) -> Result<f64> {
    let at = |t: f64| -> Result<(f64, f64)> { Ok(position(&flow.run(t0, z0.clone(), t, &[], false)?.end)) };
    let (mut a, mut b) = (t0, t1);
    let (mut fa, (mut value, mut fb)) = (position(z0).1, at(t1)?);
    let mut side = 0;
    for _ in 0..60 {
        if b - a <= 4.0 * f64::EPSILON * b.abs().max(a.abs()) || fa == fb {
            break;
        }
        let t = (b - fb * (b - a) / (fb - fa)).clamp(a, b);
        let (x, v) = at(t)?;
        value = x;
        if v == 0.0 {
            break;
        }
        if (v > 0.0) == (fb > 0.0) {
            (b, fb) = (t, v);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (t, v);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(value)
}

/// Clearance j's rattle measures over the window from z, from the run's exact crossings.
fn rattle(train: &Train, j: usize, z: &TrainState, span: f64, periods: u32, crossings: &[Crossing]) -> Rattle {
    let clearance = &train.clearances[j];
    let fs = clearance.restoring();
    // A clearance of zero width has no gap to rattle in: always in contact.
    let zero_width = matches!((clearance.drive, clearance.back), (Contact::At(p), Contact::At(m)) if p + m <= 0.0);
    let Some(gap) = fs.clearance().filter(|_| !zero_width) else { return Rattle::default() };
    let (u0, v0) = train.gap(j, z);
    let start = {
        let r = fs.region(u0);
        if fs.knots.get(r).is_some_and(|&k| k == u0) && v0 > 0.0 {
            r + 1
        } else {
            r
        }
    };
    let (mut drive, mut back, mut velocity) = (0usize, 0usize, 0.0f64);
    let (mut inside, mut since, mut region) = (0.0, 0.0, start);
    for c in crossings.iter().filter(|c| c.clearance == j) {
        if region == gap {
            inside += c.t - since;
        }
        if c.from == gap {
            let (_, v) = train.gap(j, &c.state);
            velocity = velocity.max(v.abs());
            if c.up {
                drive += 1;
            } else {
                back += 1;
            }
        }
        (region, since) = (c.to, c.t);
    }
    if region == gap {
        inside += span - since;
    }
    Rattle::of_impacts(drive, back, periods, inside / span, velocity)
}

#[cfg(test)]
mod tests {
    /// chain_unilateral's sweep failed at w = 0.5949748743718593 over 10 periods: the last
    /// sample fell one ulp past the run.
    #[test]
    fn sample_times_stay_within_the_run() {
        let mut rounded_past = 0;
        for k in 0..2000 {
            let omega = 0.5 + 0.7 * k as f64 / 1999.0;
            for periods in 1..=12u32 {
                let span = 2.0 * std::f64::consts::PI / omega * periods as f64;
                let count = super::SAMPLES * periods as usize;
                rounded_past += usize::from(span * count as f64 / count as f64 > span);
                let times = super::sample_times(span, count);
                assert_eq!(times.len(), count + 1);
                assert!(times.iter().all(|t| *t >= 0.0 && *t <= span) && times[count] == span);
            }
        }
        assert!(rounded_past > 0, "the grid holds the spans that rounded past");
    }
}
