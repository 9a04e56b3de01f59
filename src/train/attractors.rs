//! A gear train's coexisting attractors: the steady motions a grid of initial states settles
//! onto, each with the share of the grid in its basin. The starts lie in one clearance's plane
//! (u_J, u_J'), q and q' along its direction w_J; each runs the steady-state search. Two
//! periodic answers are one attractor where they are the same orbit (one's state at t = 0 is
//! the other's, or its image after whole periods, on the exact flow); motion with no period is
//! grouped by each clearance's amplitude (within 5 %), which is all a finite run can say of it,
//! and the group's verdict is its members' where they agree, `aperiodic` where not. A start
//! whose motion had not settled within its periods (a transient) reaches no attractor: it is
//! counted apart, as undecided. Each start runs at most [`PERIODS`] periods (fewer where the
//! search settings say so).

use super::steady::{steady, TrainMethod, TrainSolver, TrainState, TrainSteady, TrainSystem};
use super::Train;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::shooting::SearchSettings;
use crate::solution::Verdict;
use rayon::prelude::*;
use serde::Serialize;

/// The starts per axis [`attractors`] takes.
pub(crate) const GRID: std::ops::RangeInclusive<usize> = 2..=64;

/// Excitation periods a start runs at most (the search's `max_periods` where fewer).
pub const PERIODS: usize = 1000;

/// Two periodic states closer than this (in the train's units, relative to 1 + |z|) are one.
const SAME_ORBIT: f64 = 1e-6;

/// Motion with no period is one attractor where every clearance's amplitude agrees to this.
const SAME_MOTION: f64 = 0.05;

/// The attractors a grid of starts settles on, and the share that had not settled.
#[derive(Debug, Clone, Serialize)]
pub struct TrainAttractors {
    /// The attractors, most shared first.
    pub attractors: Vec<TrainAttractor>,
    /// The fraction of the starts whose motion had not settled within the periods run (a
    /// transient: no attractor is claimed for them), in [0, 1].
    pub undecided: f64,
    /// The fraction of the starts whose motion grew without bound.
    pub unbounded: f64,
}

/// One attractor and the share of the grid's starts that reach it.
#[derive(Debug, Clone, Serialize)]
pub struct TrainAttractor {
    /// The fraction of the starts that settle on it, in (0, 1].
    pub share: f64,
    /// A start in its basin: (q, q') at t = 0.
    pub start: Vec<f64>,
    /// The steady state (the first found of its basin).
    #[serde(flatten)]
    pub steady: TrainSteady,
}

/// Whether two orbits of `period` periods are one: z2 is z1 or one of its images under the
/// flow over a period of the forcing. That period is T / g, g the orders' greatest common
/// divisor (a four-cylinder engine's second order alone: T / 2), so two orbits T / g apart in
/// time are one motion.
fn same_orbit(system: &TrainSystem, a: &TrainSteady, b: &TrainSteady, units: &TrainState) -> Result<bool> {
    let (Some(n), Some(m)) = (a.period, b.period) else { return Ok(false) };
    if n != m {
        return Ok(false);
    }
    let g = forcing_divisor(system.train);
    let step = system.train.period() / g as f64;
    let (mut z, target) =
        (TrainState::from_column_slice(&a.final_state), TrainState::from_column_slice(&b.final_state));
    let size = 1.0 + target.component_div(units).amax();
    for _ in 0..n as u64 * g as u64 {
        if (&z - &target).component_div(units).amax() < SAME_ORBIT * size {
            return Ok(true);
        }
        z = system.flow.run(0.0, z, step, &[], false)?.end;
    }
    Ok(false)
}

/// g: the greatest common divisor of the orders of the harmonics that force the train (1
/// where none does).
fn forcing_divisor(train: &Train) -> u32 {
    fn gcd(a: u32, b: u32) -> u32 {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let g = train.harmonics.iter().filter(|h| h.amplitude.amax() > 0.0).fold(0, |g, h| gcd(g, h.order));
    g.max(1)
}

fn same_motion(a: &TrainSteady, b: &TrainSteady) -> bool {
    a.period.is_none()
        && b.period.is_none()
        && a.clearances
            .iter()
            .zip(&b.clearances)
            .all(|(x, y)| (x.amplitude - y.amplitude).abs() <= SAME_MOTION * x.amplitude.abs().max(y.amplitude.abs()))
}

/// The attractors that a grid x grid of starts in clearance `clearance`'s (u, u') plane
/// (0-based) settles on, most shared first; `search` looks for each start's steady state.
pub fn attractors(
    train: &Train,
    clearance: usize,
    grid: usize,
    search: &SearchSettings,
    control: &Control,
) -> Result<TrainAttractors> {
    if !GRID.contains(&grid) {
        return Err(Error::Input(format!(
            "attractor grid {grid}: allowed {} to {} starts per axis",
            GRID.start(),
            GRID.end()
        )));
    }
    let system = TrainSystem::new(train)?;
    let Some(wall) = train.clearances.get(clearance) else {
        return Err(Error::Input(format!("clearance {}: the train has {}", clearance + 1, train.clearances.len())));
    };
    let lean = SearchSettings { max_periods: search.max_periods.min(PERIODS), ..*search };
    let solver = TrainSolver { method: TrainMethod::Exact, search: lean };
    // A box a few times the motion from rest, never smaller than the clearance.
    let probe = steady(train, None, false, &solver, control)?;
    let u = &probe.clearances[clearance];
    let gap = wall.drive.clearance().into_iter().chain(wall.back.clearance()).fold(0.0f64, f64::max);
    let reach = (2.0 * u.amplitude + u.mean.abs()).max(2.0 * gap).max(1e-3 * train.displacement_scale());
    let rate = reach * train.omega.max(train.fastest_frequency());
    let n = train.coordinates();
    // q along w with w . q = a: the smallest such q.
    let along = &wall.direction / wall.direction.norm_squared();
    let starts: Vec<TrainState> = (0..grid * grid)
        .map(|k| {
            let (i, j) = (k / grid, k % grid);
            let a = reach * (-1.0 + 2.0 * i as f64 / (grid - 1) as f64);
            let b = rate * (-1.0 + 2.0 * j as f64 / (grid - 1) as f64);
            let mut z = TrainState::zeros(2 * n);
            z.rows_mut(0, n).copy_from(&(&along * a));
            z.rows_mut(n, n).copy_from(&(&along * b));
            z
        })
        .collect();
    control.set_total(starts.len());
    let found: Vec<Result<TrainSteady>> = starts
        .par_iter()
        .map(|z| {
            let s = steady(train, Some(z), false, &solver, control);
            control.advance(1);
            s
        })
        .collect();
    let units = train.units();
    let mut out: Vec<(usize, TrainAttractor)> = Vec::new();
    let (mut undecided, mut unbounded) = (0usize, 0usize);
    for (z, s) in starts.iter().zip(found) {
        let s = match s {
            Ok(s) if s.transient => {
                undecided += 1;
                continue;
            }
            Ok(s) => s,
            Err(e) if e.is_cancelled() => return Err(e),
            // A start whose motion grows without bound reaches no attractor; any other failure
            // is the answer's.
            Err(e) if e.is_unbounded() => {
                unbounded += 1;
                continue;
            }
            Err(e) => return Err(e),
        };
        let mut home = None;
        for (k, (_, a)) in out.iter().enumerate() {
            let one = match s.verdict {
                Verdict::Orbit => same_orbit(&system, &a.steady, &s, &units)?,
                _ => same_motion(&a.steady, &s),
            };
            if one {
                home = Some(k);
                break;
            }
        }
        match home {
            Some(k) => {
                out[k].0 += 1;
                // A set the runs call by different names is called by the weakest of them.
                if out[k].1.steady.verdict != s.verdict {
                    out[k].1.steady.verdict = Verdict::Aperiodic;
                }
            }
            None => out.push((1, TrainAttractor { share: 0.0, start: z.iter().copied().collect(), steady: s })),
        }
    }
    let total = starts.len() as f64;
    let mut out: Vec<TrainAttractor> = out
        .into_iter()
        .map(|(count, mut a)| {
            a.share = count as f64 / total;
            a
        })
        .collect();
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    Ok(TrainAttractors { attractors: out, undecided: undecided as f64 / total, unbounded: unbounded as f64 / total })
}
