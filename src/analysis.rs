//! Beyond periodic motion: Poincare sections, bifurcation diagrams and coexisting attractors.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::methods::Method;
use crate::model::{Model, State};
use crate::response::{Direction, SweepRequest};
use crate::solution::{Start, SteadyState};
use rayon::prelude::*;
use serde::Serialize;

/// The state once an excitation period (t = n T) after `transient` periods, `count` points.
pub fn poincare_section(
    model: &Model,
    initial: State,
    transient: usize,
    count: usize,
    control: &Control,
) -> Result<Vec<State>> {
    model.validate()?;
    let flow = crate::methods::reference_flow(model)?;
    let period = model.period();
    let mut z = initial;
    for _ in 0..transient {
        control.check()?;
        z = flow.run(0.0, z, period, &[], false)?.end;
    }
    let mut points = Vec::with_capacity(count);
    for _ in 0..count {
        control.check()?;
        z = flow.run(0.0, z, period, &[], false)?.end;
        points.push(z);
    }
    Ok(points)
}

/// The Poincare samples of the steady motion at one frequency of a bifurcation diagram.
#[derive(Debug, Clone, Serialize)]
pub struct BifurcationColumn {
    pub omega: f64,
    pub direction: Direction,
    pub points: Vec<State>,
}

/// The classic bifurcation diagram: for each frequency the Poincare samples after the
/// transient, continued from the neighbouring frequency. The grid is cut into chunks that run
/// in parallel, each continued in the sweep direction.
pub fn bifurcation_diagram(
    model: &Model,
    request: &SweepRequest,
    initial: State,
    transient: usize,
    samples: usize,
    control: &Control,
) -> Result<Vec<BifurcationColumn>> {
    request.validate()?;
    model.validate()?;
    let grid = request.grid();
    let directions = request.directions.list();
    let chunk = grid.len().div_ceil(4 * rayon::current_num_threads()).max(1);
    control.set_total(grid.len() * directions.len());
    let mut out = Vec::new();
    for &direction in directions {
        let ordered: Vec<f64> = match direction {
            Direction::Down => grid.iter().rev().copied().collect(),
            Direction::Up => grid.clone(),
        };
        let parts: Vec<Result<Vec<BifurcationColumn>>> = ordered
            .par_chunks(chunk)
            .map(|omegas| {
                let mut z = initial;
                let mut cols = Vec::with_capacity(omegas.len());
                for (i, &omega) in omegas.iter().enumerate() {
                    let here = Model { omega, ..model.clone() };
                    // The first frequency of a chunk starts cold: a longer transient.
                    let skip = if i == 0 { 3 * transient } else { transient };
                    let points = poincare_section(&here, z, skip, samples, control)?;
                    z = *points.last().unwrap_or(&z);
                    cols.push(BifurcationColumn { omega, direction, points });
                    control.advance(1);
                }
                Ok(cols)
            })
            .collect();
        for part in parts {
            out.extend(part?);
        }
    }
    Ok(out)
}

/// One attractor reached from a grid of initial states, with its share of the starts.
#[derive(Debug, Clone, Serialize)]
pub struct Attractor {
    #[serde(flatten)]
    pub steady: SteadyState,
    pub share: f64,
}

/// The starts per axis [`coexisting_attractors`] takes.
pub const ATTRACTOR_GRID: std::ops::RangeInclusive<usize> = 2..=64;

/// Starts `method` from a grid of initial states (in parallel) over the box the motion can
/// reach, and groups the steady states reached into distinct attractors. `grid` starts per
/// axis, from 2 to 64; the control's progress counts the grid^2 starts.
pub fn coexisting_attractors(
    method: &dyn Method,
    model: &Model,
    grid: usize,
    control: &Control,
) -> Result<Vec<Attractor>> {
    if !ATTRACTOR_GRID.contains(&grid) {
        return Err(Error::Input(format!(
            "attractor grid {grid}: allowed {} to {} starts per axis",
            ATTRACTOR_GRID.start(),
            ATTRACTOR_GRID.end()
        )));
    }
    model.validate()?;
    // A box a few times the size of the motion from rest, and never smaller than the clearance.
    let probe = method.steady(model, &Start::default(), control)?;
    let clearance = model.drive_clearance.max(model.back_clearance);
    let reach_d =
        (2.0 * probe.amplitude + probe.mean.abs()).max(2.0 * clearance).max(1e-3 * model.displacement_scale());
    let reach_v = reach_d * model.omega.max(model.outer_natural_frequency());
    let starts: Vec<State> = (0..grid * grid)
        .map(|k| {
            let (i, j) = (k / grid, k % grid);
            let u = -1.0 + 2.0 * i as f64 / (grid - 1) as f64;
            let w = -1.0 + 2.0 * j as f64 / (grid - 1) as f64;
            [u * reach_d, w * reach_v]
        })
        .collect();
    control.set_total(starts.len());
    let results: Vec<Result<SteadyState>> = starts
        .par_iter()
        .map(|&z| {
            let reached = method.steady(model, &Start { state: z, ..Start::default() }, control);
            control.advance(1);
            reached
        })
        .collect();
    let mut groups: Vec<(SteadyState, usize)> = Vec::new();
    for r in results {
        let s = r?;
        let same = groups.iter_mut().find(|(g, _)| {
            g.period == s.period
                && (g.amplitude - s.amplitude).abs() <= 1e-6 * (1.0 + g.amplitude.abs())
                && (g.mean - s.mean).abs() <= 1e-6 * (1.0 + g.amplitude.abs())
                && (g.max - s.max).abs() <= 1e-6 * (1.0 + g.amplitude.abs())
        });
        match same {
            Some((_, n)) => *n += 1,
            None => groups.push((s, 1)),
        }
    }
    let total = (grid * grid) as f64;
    let mut out: Vec<Attractor> =
        groups.into_iter().map(|(steady, n)| Attractor { steady, share: n as f64 / total }).collect();
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    Ok(out)
}
