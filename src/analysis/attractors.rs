//! Coexisting attractors: the steady motions a grid of initial states settles onto, each with
//! the share of the grid in its basin. A few scouts find the attractors with the full
//! steady-state search; every start is then run forward only until an attractor already
//! found captures it (a periodic orbit it comes close to and keeps approaching, or a chaotic
//! set whose Poincare cells it stays in), so chaotic motion is one attractor, not one per
//! start, and the cost stays bounded.

use crate::control::Control;
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::fourier::Series;
use crate::methods::{self, Method};
use crate::model::{Model, State};
use crate::solution::{Start, SteadyState};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// One attractor reached from a grid of initial states, with its share of the starts.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Attractor {
    /// The steady state the starts settle on.
    #[serde(flatten)]
    pub steady: SteadyState,
    /// The fraction of the grid's starts that reach it, in \[0, 1\].
    pub share: f64,
    /// Its Poincare points (t = 0 mod T): the orbit's points, or a sample of a chaotic set.
    #[serde(skip)]
    pub poincare: Vec<State>,
    /// A start in its basin.
    #[serde(skip)]
    pub start: State,
}

/// The starts per axis [`coexisting_attractors`] takes.
pub const ATTRACTOR_GRID: std::ops::RangeInclusive<usize> = 2..=64;

/// About this many starts run the full search first.
const SCOUTS: usize = 32;
/// Excitation periods a start runs at most before it gets a full search of its own.
const CAPTURE_PERIODS: usize = 2000;
/// Poincare points that sample a chaotic set.
const CHAOS_SAMPLE: usize = 4000;
/// A start is captured by a chaotic set when all but a few of its last this many Poincare
/// points fall in the set's cells.
const CHAOS_CAPTURE: usize = 100;
const CHAOS_MISSES: usize = 5;
/// Cells per axis of a chaotic set's Poincare map, over its own extent.
const CELLS: f64 = 50.0;
/// A start is captured by a periodic orbit once within this (scaled) distance of it and
/// still approaching.
const PERIODIC_CAPTURE: f64 = 1e-4;

/// What an attractor found so far looks like on the Poincare map.
#[derive(Debug, Clone)]
enum Signature {
    /// The m points of a periodic orbit.
    Periodic(Vec<State>),
    /// The cells a chaotic set visits, on a grid over its extent.
    Chaotic { cells: HashSet<(i64, i64)>, lo: State, size: State },
}

struct Known {
    steady: SteadyState,
    signature: Signature,
    poincare: Vec<State>,
    start: State,
    count: usize,
}

/// States in the problem's own units.
#[derive(Debug, Clone, Copy)]
struct Scales {
    d: f64,
    v: f64,
}

impl Scales {
    fn distance(&self, a: State, b: State) -> f64 {
        ((a[0] - b[0]) / self.d).hypot((a[1] - b[1]) / self.v)
    }
}

impl Signature {
    fn chaotic(points: &[State]) -> Signature {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let size = [(hi[0] - lo[0]).max(1e-300), (hi[1] - lo[1]).max(1e-300)];
        let mut signature = Signature::Chaotic { cells: HashSet::new(), lo, size };
        if let Signature::Chaotic { cells, .. } = &mut signature {
            for p in points {
                cells.insert(cell(p, lo, size));
            }
        }
        signature
    }

    /// A chaotic set holds z when z's cell or a neighbour is visited.
    fn holds(&self, z: State) -> bool {
        match self {
            Signature::Chaotic { cells, lo, size } => {
                let (i, j) = cell(&z, *lo, *size);
                (-1..=1).any(|a| (-1..=1).any(|b| cells.contains(&(i + a, j + b))))
            }
            Signature::Periodic(_) => false,
        }
    }
}

fn cell(p: &State, lo: State, size: State) -> (i64, i64) {
    (((p[0] - lo[0]) / size[0] * CELLS).floor() as i64, ((p[1] - lo[1]) / size[1] * CELLS).floor() as i64)
}

/// Runs one start forward until an attractor in `known` captures it; its index, or None.
fn capture(
    flow: &dyn Flow,
    model: &Model,
    start: State,
    known: &[Known],
    scales: Scales,
    control: &Control,
) -> Result<Option<usize>> {
    let period = model.period();
    let mut z = start;
    let mut approach: Vec<Option<f64>> = vec![None; known.len()];
    // The last CHAOS_CAPTURE periods, in or out of each chaotic set.
    let mut history: Vec<std::collections::VecDeque<bool>> = vec![Default::default(); known.len()];
    let growth = crate::growth::Growth::new(model, start);
    for n in 1..=CAPTURE_PERIODS {
        control.check()?;
        z = flow.run(0.0, z, period, &[], false).map_err(|e| growth.explain(model, e, n as f64 * period))?.end;
        growth.check(model, z, n as f64 * period)?;
        for (i, k) in known.iter().enumerate() {
            match &k.signature {
                Signature::Periodic(points) => {
                    let gap = points.iter().map(|p| scales.distance(z, *p)).fold(f64::INFINITY, f64::min);
                    let closer = approach[i].is_some_and(|g| gap < g);
                    if gap < PERIODIC_CAPTURE && closer {
                        return Ok(Some(i));
                    }
                    approach[i] = Some(gap);
                }
                chaotic => {
                    let window = &mut history[i];
                    window.push_back(chaotic.holds(z));
                    if window.len() > CHAOS_CAPTURE {
                        window.pop_front();
                    }
                    if window.len() == CHAOS_CAPTURE && window.iter().filter(|x| !**x).count() <= CHAOS_MISSES {
                        return Ok(Some(i));
                    }
                }
            }
        }
    }
    Ok(None)
}

/// The Poincare points of a steady state: its orbit's points, or a sample run from it.
fn poincare_points(flow: &dyn Flow, model: &Model, steady: &SteadyState, control: &Control) -> Result<Vec<State>> {
    let period = model.period();
    let count = steady.period.map_or(CHAOS_SAMPLE, |m| m as usize);
    let mut z = steady.final_state;
    let mut out = Vec::with_capacity(count);
    let growth = crate::growth::Growth::new(model, z);
    for n in 1..=count {
        control.check()?;
        out.push(z);
        z = flow.run(0.0, z, period, &[], false).map_err(|e| growth.explain(model, e, n as f64 * period))?.end;
        growth.check(model, z, n as f64 * period)?;
    }
    Ok(out)
}

/// The same attractor: a periodic orbit through the same points, or a chaotic set that holds
/// nearly all of the other's Poincare points.
fn same(a: &Known, steady: &SteadyState, signature: &Signature, points: &[State], scales: Scales) -> bool {
    match (&a.signature, signature) {
        (Signature::Periodic(p), Signature::Periodic(q)) => {
            a.steady.period == steady.period && q.iter().any(|z| p.iter().any(|w| scales.distance(*z, *w) < 1e-6))
        }
        (Signature::Chaotic { .. }, Signature::Chaotic { .. }) => {
            let held = points.iter().filter(|z| a.signature.holds(**z)).count();
            held as f64 >= 0.8 * points.len() as f64
        }
        _ => false,
    }
}

/// Starts `method` from a grid of initial states over the box the motion can reach and
/// groups where they settle into distinct attractors with their basin shares. `grid` starts
/// per axis, from 2 to 64; the control's progress counts the grid^2 starts.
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
    // The basins are a property of the flow: the method's own, else the reference flow.
    let flow: Box<dyn Flow + Send> = match method.flow(model) {
        Some(flow) => flow?,
        None => methods::reference_flow(model)?,
    };
    let reference;
    let own = method.flow(model).is_some();
    let search: &dyn Method = if own {
        method
    } else {
        reference = methods::reference_method(model)?;
        reference.as_ref()
    };
    let d = model.displacement_scale();
    let scales = Scales { d, v: d * model.omega };
    // A box a few times the size of the motion from rest, and never smaller than the clearance.
    let probe = search.steady(model, &Start::default(), control)?;
    let clearance = model.drive_clearance.max(model.back_clearance);
    let reach_d = (2.0 * probe.amplitude + probe.mean.abs()).max(2.0 * clearance).max(1e-3 * d);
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
    let full = |z: State| -> Result<(SteadyState, Signature, Vec<State>)> {
        let steady = search.steady(model, &Start { state: z, ..Start::default() }, control)?;
        let points = poincare_points(flow.as_ref(), model, &steady, control)?;
        let signature =
            if steady.period.is_some() { Signature::Periodic(points.clone()) } else { Signature::chaotic(&points) };
        Ok((steady, signature, points))
    };
    let mut known: Vec<Known> = Vec::new();
    let add = |known: &mut Vec<Known>,
               (steady, signature, poincare): (SteadyState, Signature, Vec<State>),
               start: State|
     -> usize {
        if let Some(i) = known.iter().position(|k| same(k, &steady, &signature, &poincare, scales)) {
            return i;
        }
        known.push(Known { steady, signature, poincare, start, count: 0 });
        known.len() - 1
    };
    // 1. Scouts find the attractors (undamped motion is never captured: every start is its own).
    let undamped = model.damping == 0.0;
    let stride = if undamped { 1 } else { starts.len().div_ceil(SCOUTS).max(1) };
    let scouts: Vec<usize> = (0..starts.len()).step_by(stride).collect();
    let found: Vec<Result<(SteadyState, Signature, Vec<State>)>> =
        scouts.par_iter().map(|&k| full(starts[k])).collect();
    let mut assigned: Vec<Option<usize>> = vec![None; starts.len()];
    for (&k, f) in scouts.iter().zip(found) {
        assigned[k] = Some(add(&mut known, f?, starts[k]));
        control.advance(1);
    }
    // 2. Every other start until an attractor captures it; the rest get a search of their own.
    let rest: Vec<usize> = (0..starts.len()).filter(|k| assigned[*k].is_none()).collect();
    let captured: Vec<Result<Option<usize>>> = rest
        .par_iter()
        .map(|&k| {
            let c = capture(flow.as_ref(), model, starts[k], &known, scales, control);
            control.advance(1);
            c
        })
        .collect();
    let mut lost = Vec::new();
    for (&k, c) in rest.iter().zip(captured) {
        match c? {
            Some(i) => assigned[k] = Some(i),
            None => lost.push(k),
        }
    }
    let searched: Vec<Result<(SteadyState, Signature, Vec<State>)>> =
        lost.par_iter().map(|&k| full(starts[k])).collect();
    for (&k, f) in lost.iter().zip(searched) {
        assigned[k] = Some(add(&mut known, f?, starts[k]));
    }
    for i in assigned.into_iter().flatten() {
        known[i].count += 1;
    }
    let total = starts.len() as f64;
    let mut out = Vec::with_capacity(known.len());
    for k in known {
        // The chosen method's own solution on a periodic attractor (a frequency-domain method
        // starts from the orbit's harmonics); chaos is the time-domain measurement.
        let steady = if own || k.steady.period.is_none() {
            k.steady
        } else {
            let hint =
                Start { state: k.steady.final_state, hint: Some(Series::from_steady(&k.steady)), ..Start::default() };
            method.steady(model, &hint, control).unwrap_or(k.steady)
        };
        out.push(Attractor { steady, share: k.count as f64 / total, poincare: k.poincare, start: k.start });
    }
    out.sort_by(|a, b| b.share.total_cmp(&a.share).then(a.steady.amplitude.total_cmp(&b.steady.amplitude)));
    Ok(out)
}
