//! The exact flow of a piecewise-linear system of any size: a linear system with clearances,
//!
//! ```text
//! M q'' + C q' + K q + sum_j w_j k_j fs_j(w_j . q) = F0 + sum_h F_h sin(h w t + phi_h),
//! ```
//!
//! each clearance j acting along its relative displacement u_j = w_j . q with stiffness k_j and
//! a continuous piecewise-linear fs_j (a clearance, contact on each side, further stages: the
//! gear pair's [`Restoring`]). In every combination of regions the system is linear, so its
//! motion is the closed form of [`super::linear`]; the run goes from piece to piece at the
//! instants some u_j reaches a breakpoint, each located on the closed form itself. fs_j is
//! continuous, so the vector field is too and the monodromy is the product of the pieces'
//! propagators (the saltation matrix at every crossing is the identity).

mod search;

use super::linear::{LinearFlow, LinearSystem};
use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::model::Restoring;
use crate::space::Space;
use nalgebra::{DMatrix, DVector};
use search::{advance_by, hermite_minimum, horner, root, scanned, sign_change, Series, MARGIN};

/// One clearance: u = w . q, its stiffness k and fs(u) (slopes relative to k).
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// w, the direction of its relative displacement (one entry per coordinate).
    pub direction: DVector<f64>,
    /// k, its stiffness.
    pub stiffness: f64,
    /// fs(u): continuous and piecewise linear, its slopes relative to k.
    pub restoring: Restoring,
}

/// A linear system with clearances.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseSystem {
    /// M, C, K, the forces and w.
    pub linear: LinearSystem,
    /// The clearances.
    pub clearances: Vec<Clearance>,
}

/// The most pieces (combinations of regions) a flow holds: each is a matrix exponential made
/// up front.
pub const MAX_PIECES: usize = 4096;

/// The most crossings of one run: more means chattering on a breakpoint.
const MAX_CROSSINGS: usize = 1_000_000;

/// The scan step, in units of the fastest rate of any piece (its generator's largest
/// eigenvalue modulus): a fifth of a radian, so a gap has at most one extremum per step.
const SCAN: f64 = 0.2;

impl PiecewiseSystem {
    /// Refuses a system that means nothing: the linear part's faults, a direction not n finite
    /// numbers or all zero, a stiffness negative or not finite, an fs whose regions and
    /// breakpoints do not match or are not finite and ascending, or that is not continuous.
    pub fn validate(&self) -> Result<()> {
        self.linear.validate()?;
        let n = self.linear.coordinates();
        for (j, c) in self.clearances.iter().enumerate() {
            let here = |what: String| Error::Input(format!("clearance {j}: {what}"));
            if c.direction.len() != n || !c.direction.iter().all(|x| x.is_finite()) || c.direction.amax() == 0.0 {
                return Err(here(format!("`direction` must be {n} finite numbers, not all zero")));
            }
            if !(c.stiffness >= 0.0 && c.stiffness.is_finite()) {
                return Err(here(format!("`stiffness` = {} must be finite and at least 0", c.stiffness)));
            }
            let r = &c.restoring;
            let regions = r.knots.len() + 1;
            if r.slopes.len() != regions || r.offsets.len() != regions {
                return Err(here(format!(
                    "fs has {} breakpoints: it needs {regions} slopes and offsets",
                    r.knots.len()
                )));
            }
            let finite = r.knots.iter().chain(&r.slopes).chain(&r.offsets).all(|x| x.is_finite());
            if !finite || r.knots.windows(2).any(|k| k[0] >= k[1]) {
                return Err(here(
                    "fs's breakpoints must be finite and ascending, its slopes and offsets finite".into(),
                ));
            }
            for (i, &k) in r.knots.iter().enumerate() {
                let (below, above) = (r.slopes[i] * k + r.offsets[i], r.slopes[i + 1] * k + r.offsets[i + 1]);
                if (below - above).abs() > 1e-12 * (below.abs() + above.abs() + k.abs()) {
                    return Err(here(format!(
                        "fs jumps at u = {k} ({below} below, {above} above): it must be continuous"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// One combination of regions: its linear flow and the propagator over one scan step.
#[derive(Debug, Clone)]
struct Piece {
    flow: LinearFlow,
    scan: DMatrix<f64>,
}

/// The exact flow of a [`PiecewiseSystem`]: a state is (q, q'), 2n numbers.
#[derive(Debug, Clone)]
pub struct PiecewiseFlow {
    /// Each clearance's direction and fs.
    walls: Vec<(DVector<f64>, Restoring)>,
    /// Each clearance's number of regions.
    radices: Vec<usize>,
    /// Every combination of regions, the first clearance's region varying fastest.
    pieces: Vec<Piece>,
    /// The scan step in time.
    step: f64,
    /// n.
    coordinates: usize,
}

/// Where a segment leaves its piece: after `tau`, clearance `clearance` into the region above
/// (`up`) or below.
#[derive(Debug, Clone)]
struct Exit {
    tau: f64,
    clearance: usize,
    up: bool,
    /// The augmented state there, as the search evaluated it (so the state lies across the
    /// wall by its own evaluation: the next piece starts inside its region).
    state: DVector<f64>,
}

impl PiecewiseFlow {
    /// The flow of `system`, refused where the system means nothing or has more than
    /// [`MAX_PIECES`] combinations of regions.
    pub fn new(system: &PiecewiseSystem) -> Result<Self> {
        system.validate()?;
        let radices: Vec<usize> = system.clearances.iter().map(|c| c.restoring.slopes.len()).collect();
        let count = radices.iter().try_fold(1usize, |a, &r| a.checked_mul(r)).filter(|&c| c <= MAX_PIECES);
        let Some(count) = count else {
            return Err(Error::Input(format!(
                "the clearances' regions ({radices:?}) make more than {MAX_PIECES} combinations"
            )));
        };
        let mut flows = Vec::with_capacity(count);
        for index in 0..count {
            let mut linear = system.linear.clone();
            let mut rest = index;
            for (c, &radix) in system.clearances.iter().zip(&radices) {
                let region = rest % radix;
                rest /= radix;
                let (slope, offset) = (c.restoring.slopes[region], c.restoring.offsets[region]);
                // k (slope u + offset) w moves to the left as k slope w w^T, to the right as -k offset w.
                linear.stiffness += &c.direction * c.direction.transpose() * (c.stiffness * slope);
                linear.mean_force -= &c.direction * (c.stiffness * offset);
            }
            flows.push(LinearFlow::new(&linear)?);
        }
        // The fastest rate of any piece sets the scan step.
        let rate = flows
            .iter()
            .map(|f| f.generator().complex_eigenvalues().iter().fold(0.0f64, |m, e| m.max(e.norm())))
            .fold(0.0f64, f64::max);
        let step = if rate > 0.0 { SCAN / rate } else { f64::INFINITY };
        let pieces = flows
            .into_iter()
            .map(|flow| {
                let scan = if step.is_finite() { flow.propagator(step) } else { DMatrix::identity(1, 1) };
                Piece { flow, scan }
            })
            .collect();
        let walls = system.clearances.iter().map(|c| (c.direction.clone(), c.restoring.clone())).collect();
        Ok(PiecewiseFlow { walls, radices, pieces, step, coordinates: system.linear.coordinates() })
    }

    /// u_j and u_j' of a state (or of an augmented state: its first 2n entries).
    fn gap_state(&self, j: usize, w: &DVector<f64>) -> (f64, f64) {
        let (direction, n) = (&self.walls[j].0, self.coordinates);
        (direction.dot(&w.rows(0, n)), direction.dot(&w.rows(n, n)))
    }

    /// Clearance j's u and u' as series in s from a state's series: (w . q_i, w . q'_i).
    fn gap_series(&self, j: usize, series: &Series) -> (Vec<f64>, Vec<f64>) {
        let (direction, n) = (&self.walls[j].0, self.coordinates);
        series.terms().map(|t| (direction.dot(&t.rows(0, n)), direction.dot(&t.rows(n, n)))).unzip()
    }

    /// Each clearance's region at state z; a u exactly on a breakpoint is in the region it
    /// moves into.
    fn regions_at(&self, z: &DVector<f64>) -> Vec<usize> {
        (0..self.walls.len())
            .map(|j| {
                let (u, v) = self.gap_state(j, z);
                let restoring = &self.walls[j].1;
                let region = restoring.region(u);
                let on_top = restoring.knots.get(region).is_some_and(|&k| k == u);
                if on_top && v > 0.0 {
                    region + 1
                } else {
                    region
                }
            })
            .collect()
    }

    /// The index of the combination of regions in `pieces`.
    fn piece_index(&self, regions: &[usize]) -> usize {
        regions.iter().zip(&self.radices).rev().fold(0, |a, (&r, &radix)| a * radix + r)
    }

    /// The signed distances of the augmented state w to the walls of the current regions
    /// (positive inside), with their rates: (clearance, up, distance, rate).
    fn distances(&self, regions: &[usize], w: &DVector<f64>) -> Vec<(usize, bool, f64, f64)> {
        let mut out = Vec::new();
        self.distances_into(regions, w, &mut out);
        out
    }

    /// [`Self::distances`] into `out` (the scan reuses two buffers: no allocation a step).
    fn distances_into(&self, regions: &[usize], w: &DVector<f64>, out: &mut Vec<(usize, bool, f64, f64)>) {
        out.clear();
        for (j, &region) in regions.iter().enumerate() {
            let (u, v) = self.gap_state(j, w);
            let (lo, hi) = self.walls[j].1.bounds(region);
            if lo.is_finite() {
                out.push((j, false, u - lo, v));
            }
            if hi.is_finite() {
                out.push((j, true, hi - u, -v));
            }
        }
    }

    /// The first instant within `until` where some u leaves its region from the augmented
    /// state `w0` on `piece`: scanned at the flow's step, a sign change of a distance or a
    /// minimum below zero between two samples, then located on the closed form. `scan` gets
    /// the augmented state at every whole step, from w0 on (the run's samples and end are
    /// taken from them).
    fn find_exit(
        &self,
        piece: &Piece,
        regions: &[usize],
        w0: &DVector<f64>,
        until: f64,
        scan: &mut Scan,
    ) -> Option<Exit> {
        let generator = piece.flow.generator();
        scan.clear();
        scan.push(w0);
        let mut tau = 0.0;
        // The state and the distances at both ends of the step, in buffers reused step by
        // step: a whole step allocates nothing.
        let (mut w, mut next) = (w0.clone(), DVector::zeros(w0.len()));
        let (mut before, mut after) = (Vec::new(), Vec::new());
        self.distances_into(regions, &w, &mut before);
        while tau < until {
            // A whole step wherever one fits (tau + step - tau need not be the step in
            // floating point: compared so, most steps took the matrix exponential).
            let whole = tau + self.step < until;
            let next_tau = if whole { tau + self.step } else { until };
            let h = if whole { self.step } else { until - tau };
            if whole {
                // gemv, not the product operator: nalgebra sends a dynamic product through the
                // general matrix product, whose packing costs more than this small product.
                next.gemv(1.0, &piece.scan, &w, 0.0);
            } else {
                next = advance_by(generator, &w, h);
            }
            self.distances_into(regions, &next, &mut after);
            // Leaving: below zero at the end, or a minimum below zero inside the step (only
            // looked for where the cubic through the ends' values and rates comes near zero).
            let leaving = |&(_, _, d0, r0): &(usize, bool, f64, f64), &(_, _, d1, r1): &(usize, bool, f64, f64)| {
                (
                    d1 < 0.0 && d0 >= 0.0,
                    d0 > 0.0
                        && d1 > 0.0
                        && r0 < 0.0
                        && r1 > 0.0
                        && hermite_minimum(d0, r0, d1, r1, h) < MARGIN * (d0 + d1),
                )
            };
            if before.iter().zip(&after).any(|(x, y)| {
                let (through, dip) = leaving(x, y);
                through || dip
            }) {
                // Within the step the state is the Taylor series of exp(A s) about its start
                // (a fifth of a radian of the fastest rate: a few terms), where it converges;
                // the matrix exponential from the segment's start otherwise.
                let series = Series::new(generator, &w, h);
                let start = tau;
                let local = |s: f64| -> DVector<f64> {
                    match &series {
                        Some(series) => series.at(s - start),
                        None => advance_by(generator, &w, s - start),
                    }
                };
                let distance = |s: f64, k: usize| -> (f64, f64) {
                    let d = self.distances(regions, &local(s));
                    (d[k].2, d[k].3)
                };
                let mut first: Option<Exit> = None;
                for (k, (x, y)) in before.iter().zip(&after).enumerate() {
                    let (through, dip) = leaving(x, y);
                    if !(through || dip) {
                        continue;
                    }
                    // The search runs on the wall's own series, u(s) = sum (w . T_i) s^i (a few
                    // products a evaluation instead of the whole state's).
                    let (j, up) = (x.0, x.1);
                    let (lo, hi) = self.walls[j].1.bounds(regions[j]);
                    let gap = series.as_ref().map(|series| self.gap_series(j, series));
                    let fast = |s: f64| -> (f64, f64) {
                        let Some((u, v)) = &gap else { return distance(s, k) };
                        let (u, v) = (horner(u, s - start), horner(v, s - start));
                        if up {
                            (hi - u, -v)
                        } else {
                            (u - lo, v)
                        }
                    };
                    let end = if through {
                        next_tau
                    } else {
                        let low = sign_change(tau, next_tau, |s| fast(s).1);
                        if fast(low).0 >= 0.0 {
                            continue;
                        }
                        low
                    };
                    let crossing = root(tau, end, fast);
                    // The state there must lie across the wall by its own evaluation (the next
                    // piece then starts inside its region): a few ulps on, or the search again
                    // on the whole state.
                    let mut at = crossing;
                    let mut state = local(at);
                    for _ in 0..16 {
                        if self.distances(regions, &state)[k].2 < 0.0 || at >= end {
                            break;
                        }
                        at = at.next_up().min(end);
                        state = local(at);
                    }
                    if self.distances(regions, &state)[k].2 >= 0.0 {
                        at = root(tau, end, |s| distance(s, k));
                        state = local(at);
                    }
                    if first.as_ref().is_none_or(|f| at < f.tau) {
                        first = Some(Exit { tau: at, clearance: j, up, state });
                    }
                }
                if first.is_some() {
                    return first;
                }
            }
            if whole {
                scan.push(&next);
            }
            tau = next_tau;
            std::mem::swap(&mut w, &mut next);
            std::mem::swap(&mut before, &mut after);
        }
        None
    }
}

/// Samples at evenly spaced times: the propagator over their spacing, one matrix a piece
/// (a run's samples, a few hundred a period, each then one product instead of a Taylor series
/// from the scan: 9 % of a train boundary's instructions, by callgrind). Every [`RESYNC`]th
/// sample is taken from the scan again, so the products' rounding never builds up over more
/// than that many.
struct Sampler {
    /// The spacing, where the times are evenly spaced to a few ulps of each.
    spacing: Option<f64>,
    /// The propagators made so far, by piece.
    made: Vec<(usize, DMatrix<f64>)>,
}

/// Samples in a row taken one from the next before one is taken from the scan again.
const RESYNC: usize = 32;

impl Sampler {
    fn new(times: &[f64]) -> Sampler {
        let n = times.len();
        let spacing = (n >= 3).then(|| (times[n - 1] - times[0]) / (n - 1) as f64).filter(|&h| {
            h > 0.0
                && times.iter().enumerate().all(|(k, &t)| {
                    let ulp = f64::EPSILON * t.abs().max(times[0].abs()).max(f64::MIN_POSITIVE);
                    (t - (times[0] + k as f64 * h)).abs() <= 4.0 * ulp
                })
        });
        Sampler { spacing, made: Vec::new() }
    }

    /// The propagator from sample k - 1 to sample k in piece `index`, where sample k is taken
    /// from the one before it.
    fn propagator(&mut self, index: usize, flow: &LinearFlow, k: usize) -> Option<&DMatrix<f64>> {
        let spacing = self.spacing.filter(|_| !k.is_multiple_of(RESYNC))?;
        let at = match self.made.iter().position(|(i, _)| *i == index) {
            Some(at) => at,
            None => {
                self.made.push((index, flow.propagator(spacing)));
                self.made.len() - 1
            }
        };
        Some(&self.made[at].1)
    }
}

/// The augmented states at a segment's whole scan steps, their vectors kept from segment to
/// segment (a run's scan allocates once, not a step).
#[derive(Default)]
struct Scan {
    states: Vec<DVector<f64>>,
    len: usize,
}

impl Scan {
    fn clear(&mut self) {
        self.len = 0;
    }

    fn push(&mut self, w: &DVector<f64>) {
        match self.states.get_mut(self.len) {
            Some(held) if held.len() == w.len() => held.copy_from(w),
            Some(held) => *held = w.clone(),
            None => self.states.push(w.clone()),
        }
        self.len += 1;
    }

    fn states(&self) -> &[DVector<f64>] {
        &self.states[..self.len]
    }
}

/// One crossing of a breakpoint on a run: at `t`, clearance `clearance` passed into the region
/// above (`up`) or below, from `from` to region `to` of its fs, the state there `state`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Crossing {
    /// The instant.
    pub t: f64,
    /// The clearance crossing (0-based).
    pub clearance: usize,
    /// Into the region above (u rising) or below.
    pub up: bool,
    /// The region of its fs it left.
    pub from: usize,
    /// The region it entered.
    pub to: usize,
    /// The state (q, q') at `t`.
    pub state: DVector<f64>,
}

impl PiecewiseFlow {
    /// Each clearance's direction w_j and fs_j.
    pub fn walls(&self) -> impl Iterator<Item = (&DVector<f64>, &Restoring)> {
        self.walls.iter().map(|(w, r)| (w, r))
    }

    /// The run, telling `visit` each piece's segment and each crossing.
    fn advance(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
        visit: &mut dyn FnMut(Visit),
    ) -> Result<FlowResult<DVector<f64>>> {
        let dimension = 2 * self.coordinates;
        super::check_run(t0, &z0, t1, times, dimension)?;
        let mut regions = self.regions_at(&z0);
        let (mut t, mut z) = (t0, z0);
        let mut transition = jacobian.then(|| DMatrix::identity(dimension, dimension));
        let (mut samples, mut next_sample, mut crossings) = (Vec::with_capacity(times.len()), 0, 0);
        let mut scan = Scan::default();
        let mut sampler = Sampler::new(times);
        loop {
            let index = self.piece_index(&regions);
            let piece = &self.pieces[index];
            let generator = piece.flow.generator();
            let w0 = piece.flow.augmented(t, &z);
            let exit = self.find_exit(piece, &regions, &w0, t1 - t, &mut scan);
            let span = exit.as_ref().map_or(t1 - t, |e| e.tau);
            let end = if exit.is_some() { t + span } else { t1 };
            let mut previous: Option<DVector<f64>> = None;
            while next_sample < times.len() && times[next_sample] <= end {
                // gemv, not the product operator (see find_exit).
                let from_previous = previous.take().and_then(|before| {
                    let mut w = DVector::zeros(before.len());
                    w.gemv(1.0, sampler.propagator(index, &piece.flow, next_sample)?, &before, 0.0);
                    Some(w)
                });
                let w = from_previous
                    .unwrap_or_else(|| scanned(generator, scan.states(), self.step, times[next_sample] - t));
                samples.push(w.rows(0, dimension).into_owned());
                previous = Some(w);
                next_sample += 1;
            }
            visit(Visit::Piece { flow: &piece.flow, w0: &w0, span });
            z = match &exit {
                Some(e) => e.state.rows(0, dimension).into_owned(),
                None => scanned(generator, scan.states(), self.step, span).rows(0, dimension).into_owned(),
            };
            if let Some(m) = transition.as_mut() {
                *m = piece.flow.state_propagator(span) * &*m;
            }
            if !z.is_finite() {
                return Err(Error::NotFinite { t: end });
            }
            t = end;
            let Some(exit) = exit else { break };
            let from = regions[exit.clearance];
            let to = if exit.up { from + 1 } else { from - 1 };
            regions[exit.clearance] = to;
            visit(Visit::Crossing(&Crossing { t, clearance: exit.clearance, up: exit.up, from, to, state: z.clone() }));
            crossings += 1;
            if crossings > MAX_CROSSINGS {
                return Err(Error::Solver(format!(
                    "more than {MAX_CROSSINGS} crossings of a breakpoint before t = {t}: chattering"
                )));
            }
        }
        Ok(FlowResult { end: z, jacobian: transition, samples, crossings })
    }
}

/// A flow of a piecewise-linear system that also tells its crossings and integrates its state:
/// what a train's measures need (the exact flow and the integrator both give it).
pub(crate) trait Walk: Flow<DVector<f64>> + Send {
    /// The run of [`Flow::run`], calling `crossed` at every crossing of a breakpoint, in order
    /// (the rattle measures count impacts and time in the gap from these instants).
    fn walk(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
        crossed: &mut dyn FnMut(&Crossing),
    ) -> Result<FlowResult<DVector<f64>>>;

    /// The integral of the state (q, q') over [t0, t1] from z0 (a period's mean from it).
    fn integral(&self, t0: f64, z0: DVector<f64>, t1: f64) -> Result<DVector<f64>>;
}

impl Walk for PiecewiseFlow {
    fn walk(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
        crossed: &mut dyn FnMut(&Crossing),
    ) -> Result<FlowResult<DVector<f64>>> {
        self.advance(t0, z0, t1, times, jacobian, &mut |visit| {
            if let Visit::Crossing(c) = visit {
                crossed(c)
            }
        })
    }

    // In closed form piece by piece: the mean over a period is exact, where samples would
    // alias at the crossings' kinks.
    fn integral(&self, t0: f64, z0: DVector<f64>, t1: f64) -> Result<DVector<f64>> {
        let mut sum = DVector::zeros(2 * self.coordinates);
        self.advance(t0, z0, t1, &[], false, &mut |visit| {
            if let Visit::Piece { flow, w0, span } = visit {
                sum += flow.integral(span, w0);
            }
        })?;
        Ok(sum)
    }
}

/// What a run tells its visitor: a piece's segment (its flow, the augmented state at its start,
/// its length) or a crossing.
enum Visit<'a> {
    Piece { flow: &'a LinearFlow, w0: &'a DVector<f64>, span: f64 },
    Crossing(&'a Crossing),
}

impl Flow<DVector<f64>> for PiecewiseFlow {
    fn run(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
    ) -> Result<FlowResult<DVector<f64>>> {
        self.walk(t0, z0, t1, times, jacobian, &mut |_| {})
    }
}
