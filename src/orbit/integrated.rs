//! Step-wise integration of a piecewise-linear system of any size, the independent check of
//! its exact flow: adaptive Dormand-Prince 5(4) with dense output ([`crate::integrator`]'s
//! tableau), every crossing of a breakpoint by any u_j = w_j . q located on the dense output and
//! refined with real steps, and a restart in the new region there. The right-hand side is
//! evaluated from M, C, K and the forces directly, never from the pieces' exponentials, so it
//! shares no arithmetic with [`super::piecewise`]. The 2n x 2n variational equations ride along
//! when a state transition matrix is asked for; fs_j is continuous, so no saltation is needed.

use super::piecewise::{Crossing, PiecewiseSystem, Walk};
use crate::bisect::{halve, secant};
use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::integrator::tableau::*;
use crate::integrator::{Tolerances, PARTS_PER_PERIOD};
use crate::model::Restoring;
use crate::space::Space;
use nalgebra::{DMatrix, DVector};

/// One clearance as the right-hand side needs it.
#[derive(Debug, Clone)]
struct Wall {
    direction: DVector<f64>,
    /// M^-1 w k: the acceleration per unit of fs.
    push: DVector<f64>,
    restoring: Restoring,
}

/// The integrator of one [`PiecewiseSystem`]: a state is (q, q'), 2n numbers.
#[derive(Debug, Clone)]
pub struct IntegratedFlow {
    n: usize,
    /// M^-1 C and M^-1 K.
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    /// M^-1 F0.
    mean: DVector<f64>,
    /// Each harmonic's frequency, phase and M^-1 F_h.
    harmonics: Vec<(f64, f64, DVector<f64>)>,
    walls: Vec<Wall>,
    tolerances: Tolerances,
    /// The absolute error unit of each entry of the state (q, q').
    units: DVector<f64>,
    /// The fastest rate of the problem (rad/s), to size the first step and the crossing search.
    fastest: f64,
    /// Nothing forces the system: within a region its motion is homogeneous in the start.
    unforced: bool,
}

/// A run's result, with the integral of z where it was asked for.
type Advanced = (FlowResult<DVector<f64>>, Option<DVector<f64>>);

/// Which entries a run carries: z (2n), then the transition matrix column by column (4n^2)
/// when asked, then the integral of z (2n) when asked.
#[derive(Debug, Clone, Copy)]
struct Layout {
    dimension: usize,
    jacobian: bool,
    integral: bool,
}

impl Layout {
    fn size(&self) -> usize {
        let d = self.dimension;
        d + if self.jacobian { d * d } else { 0 } + if self.integral { d } else { 0 }
    }

    /// Where the integral starts.
    fn integral_at(&self) -> usize {
        self.dimension + if self.jacobian { self.dimension * self.dimension } else { 0 }
    }
}

/// A combination of regions: M^-1 (K + sum_j slope_j k_j w_j w_j^T) and M^-1 sum_j offset_j k_j w_j.
struct Piece {
    regions: Vec<usize>,
    stiffness: DMatrix<f64>,
    constant: DVector<f64>,
}

/// One accepted step with what dense output needs.
struct Step {
    t: f64,
    h: f64,
    rcont: [Vec<f64>; 5],
}

impl Step {
    fn at(&self, t: f64, upto: usize) -> Vec<f64> {
        let theta = (t - self.t) / self.h;
        let theta1 = 1.0 - theta;
        let r = &self.rcont;
        (0..upto)
            .map(|i| r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i]))))
            .collect()
    }
}

/// Where a step leaves its piece: when, which clearance, up or down, and the vector there.
struct Exit {
    t: f64,
    clearance: usize,
    up: bool,
    y: Vec<f64>,
}

impl IntegratedFlow {
    /// The integrator of `system` with these tolerances; `units` is the absolute error unit of
    /// each state entry (the problem's own scale: scaling the system scales the answers) and
    /// `fastest` its fastest rate.
    pub fn new(system: &PiecewiseSystem, tolerances: Tolerances, units: DVector<f64>, fastest: f64) -> Result<Self> {
        system.validate()?;
        let linear = &system.linear;
        let n = linear.coordinates();
        if units.len() != 2 * n || !units.iter().all(|u| *u > 0.0 && u.is_finite()) {
            return Err(Error::Input(format!("the integrator needs {} positive error units", 2 * n)));
        }
        let inverse = linear.mass.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| {
            Error::Input("`mass` is not positive definite".into()) // validated above; kept as an error
        })?;
        let walls = system
            .clearances
            .iter()
            .map(|c| Wall {
                direction: c.direction.clone(),
                push: &inverse * &c.direction * c.stiffness,
                restoring: c.restoring.clone(),
            })
            .collect();
        let harmonics: Vec<(f64, f64, DVector<f64>)> = linear
            .harmonics
            .iter()
            .map(|h| (h.order as f64 * linear.omega, h.phase, &inverse * &h.amplitude))
            .collect();
        let forcing = harmonics.iter().fold(0.0f64, |m, h| m.max(h.0));
        let unforced = linear.mean_force.amax() == 0.0 && linear.harmonics.iter().all(|h| h.amplitude.amax() == 0.0);
        Ok(IntegratedFlow {
            n,
            damping: &inverse * &linear.damping,
            stiffness: &inverse * &linear.stiffness,
            mean: &inverse * &linear.mean_force,
            harmonics,
            walls,
            tolerances,
            units,
            fastest: fastest.max(forcing).max(f64::MIN_POSITIVE),
            unforced,
        })
    }

    fn piece(&self, regions: Vec<usize>) -> Piece {
        let mut stiffness = self.stiffness.clone();
        let mut constant = DVector::zeros(self.n);
        for (wall, &r) in self.walls.iter().zip(&regions) {
            let (slope, offset) = (wall.restoring.slopes[r], wall.restoring.offsets[r]);
            stiffness += &wall.push * wall.direction.transpose() * slope;
            constant += &wall.push * offset;
        }
        Piece { regions, stiffness, constant }
    }

    /// u_j and u_j' of the state at the head of y.
    fn gap(&self, j: usize, y: &[f64]) -> (f64, f64) {
        let w = &self.walls[j].direction;
        let n = self.n;
        (0..n).fold((0.0, 0.0), |(u, v), i| (u + w[i] * y[i], v + w[i] * y[n + i]))
    }

    /// Each clearance's region at z; a u exactly on a breakpoint is in the region it moves into.
    fn regions_at(&self, y: &[f64]) -> Vec<usize> {
        (0..self.walls.len())
            .map(|j| {
                let (u, v) = self.gap(j, y);
                let restoring = &self.walls[j].restoring;
                let region = restoring.region(u);
                if restoring.knots.get(region).is_some_and(|&k| k == u) && v > 0.0 {
                    region + 1
                } else {
                    region
                }
            })
            .collect()
    }

    /// The right-hand side with the piece held fixed, smooth inside a step.
    fn rhs(&self, piece: &Piece, layout: Layout, t: f64, y: &[f64]) -> Vec<f64> {
        let (n, d) = (self.n, layout.dimension);
        let mut out = vec![0.0; layout.size()];
        out[..n].copy_from_slice(&y[n..d]);
        let mut force = self.mean.clone() - &piece.constant;
        for (nu, phase, amplitude) in &self.harmonics {
            force.axpy((nu * t + phase).sin(), amplitude, 1.0);
        }
        let acceleration = |top: &[f64], bottom: &[f64], out: &mut [f64], start: &DVector<f64>| {
            for i in 0..n {
                let mut a = start[i];
                for k in 0..n {
                    a -= piece.stiffness[(i, k)] * top[k] + self.damping[(i, k)] * bottom[k];
                }
                out[i] = a;
            }
        };
        acceleration(&y[..n], &y[n..d], &mut out[n..d], &force);
        if layout.jacobian {
            let zero = DVector::zeros(n);
            for c in 0..d {
                let at = d + c * d;
                out[at..at + n].copy_from_slice(&y[at + n..at + d]);
                let (top, bottom) = (y[at..at + n].to_vec(), y[at + n..at + d].to_vec());
                acceleration(&top, &bottom, &mut out[at + n..at + d], &zero);
            }
        }
        if layout.integral {
            let at = layout.integral_at();
            out[at..at + d].copy_from_slice(&y[..d]);
        }
        out
    }

    /// One Dormand-Prince step: the new vector, the error estimate and the stages.
    fn try_step(
        &self,
        piece: &Piece,
        layout: Layout,
        t: f64,
        y: &[f64],
        k1: &[f64],
        h: f64,
    ) -> (Vec<f64>, Vec<f64>, [Vec<f64>; 7]) {
        let comb = |terms: &[(f64, &[f64])]| -> Vec<f64> {
            (0..y.len()).map(|i| y[i] + h * terms.iter().map(|(a, k)| a * k[i]).sum::<f64>()).collect()
        };
        let k2 = self.rhs(piece, layout, t + C2 * h, &comb(&[(A21, k1)]));
        let k3 = self.rhs(piece, layout, t + C3 * h, &comb(&[(A31, k1), (A32, &k2)]));
        let k4 = self.rhs(piece, layout, t + C4 * h, &comb(&[(A41, k1), (A42, &k2), (A43, &k3)]));
        let k5 = self.rhs(piece, layout, t + C5 * h, &comb(&[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = self.rhs(piece, layout, t + h, &comb(&[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let y_new = comb(&[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
        let k7 = self.rhs(piece, layout, t + h, &y_new);
        let err = (0..y.len())
            .map(|i| h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]))
            .collect();
        (y_new, err, [k1.to_vec(), k2, k3, k4, k5, k6, k7])
    }

    /// The error norm over z (in its units, times the run's size) and the transition matrix
    /// (entry (i, k) in units[i] / units[k]); the integral rides along unchecked.
    fn error_norm(&self, layout: Layout, y0: &[f64], y1: &[f64], err: &[f64], size: f64) -> f64 {
        let tol = &self.tolerances;
        let d = layout.dimension;
        let checked = layout.integral_at();
        let sum: f64 = (0..checked)
            .map(|i| {
                let unit = if i < d { self.units[i] * size } else { self.units[(i - d) % d] / self.units[(i - d) / d] };
                let scale = tol.absolute * unit + tol.relative * y0[i].abs().max(y1[i].abs());
                (err[i] / scale).powi(2)
            })
            .sum();
        (sum / checked as f64).sqrt()
    }

    /// The inside-positive distances of every u_j to its region's breakpoints, with their
    /// rates: (clearance, up, distance, rate).
    fn distances(&self, regions: &[usize], y: &[f64]) -> Vec<(usize, bool, f64, f64)> {
        let mut out = Vec::with_capacity(2 * regions.len());
        for (j, &r) in regions.iter().enumerate() {
            let (u, v) = self.gap(j, y);
            let (lo, hi) = self.walls[j].restoring.bounds(r);
            if lo.is_finite() {
                out.push((j, false, u - lo, v));
            }
            if hi.is_finite() {
                out.push((j, true, hi - u, -v));
            }
        }
        out
    }

    /// The first exit inside an accepted step, found on the dense output in parts short against
    /// the fastest oscillation (a sign change of a distance, or a minimum inside that dips below
    /// zero) and refined by secant on real steps from the step's start. `shift` lifts the wall
    /// the piece began on by the rounding of u there, so it is not crossed again at once.
    #[allow(clippy::too_many_arguments)]
    fn locate_exit(
        &self,
        piece: &Piece,
        layout: Layout,
        step: &Step,
        k1: &[f64],
        y0: &[f64],
        y1: &[f64],
        shift: &dyn Fn(usize, bool) -> f64,
    ) -> Option<Exit> {
        let d = layout.dimension;
        let lifted = |t: f64, y: &[f64]| -> Vec<(usize, bool, f64, f64)> {
            let _ = t;
            let mut out = self.distances(&piece.regions, y);
            for x in &mut out {
                x.2 += shift(x.0, x.1);
            }
            out
        };
        let start = lifted(step.t, y0);
        let end = lifted(step.t + step.h, y1);
        let parts =
            ((step.h * self.fastest * PARTS_PER_PERIOD / std::f64::consts::TAU).ceil() as usize).clamp(1, 100_000);
        let mut first: Option<(f64, usize)> = None;
        for which in 0..start.len() {
            let q = |t: f64| -> (f64, f64) {
                let x = lifted(t, &step.at(t, d))[which];
                (x.2, x.3)
            };
            let (mut t0, mut g0) = (step.t, (start[which].2, start[which].3));
            for k in 1..=parts {
                let t1 = if k == parts { step.t + step.h } else { step.t + step.h * k as f64 / parts as f64 };
                let g1 = if k == parts { (end[which].2, end[which].3) } else { q(t1) };
                let right = if g1.0 < 0.0 {
                    Some(t1)
                } else if g0.1 < 0.0 && g1.1 > 0.0 {
                    // A minimum of the distance inside the part (a grazing touch).
                    let lowest = halve(t0, t1, |m| q(m).1 < 0.0);
                    (q(lowest).0 < 0.0).then_some(lowest)
                } else {
                    None
                };
                if let Some(right) = right {
                    let left = if k == 1 && g0.0 <= 0.0 { t0 + 1e-9 * step.h } else { t0 };
                    let root = halve(left, right, |m| q(m).0 >= 0.0);
                    if first.is_none_or(|(f, _)| root < f) {
                        first = Some((root, which));
                    }
                    break;
                }
                (t0, g0) = (t1, g1);
            }
        }
        let (guess, which) = first?;
        let (clearance, up) = (start[which].0, start[which].1);
        // Secant on the distance after a real step of length t - t0 from y0.
        let value = |t: f64| -> (f64, Vec<f64>) {
            let (y, _, _) = self.try_step(piece, layout, step.t, y0, k1, t - step.t);
            (lifted(t, &y)[which].2, y)
        };
        let probe = (guess + 1e-7 * step.h).min(step.t + step.h);
        let (t, y) = secant(guess, probe, step.t, step.t + step.h, value);
        Some(Exit { t, clearance, up, y })
    }

    /// The run, calling `crossed` at every crossing; with `integral`, the integral of z over
    /// the run is returned after the end state.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
        integral: bool,
        crossed: &mut dyn FnMut(&Crossing),
    ) -> Result<Advanced> {
        let d = 2 * self.n;
        super::check_run(t0, &z0, t1, times, d)?;
        let layout = Layout { dimension: d, jacobian, integral };
        let size = if self.unforced { z0.component_div(&self.units).norm().clamp(f64::MIN_POSITIVE, 1.0) } else { 1.0 };
        let mut y = vec![0.0; layout.size()];
        y[..d].copy_from_slice(z0.as_slice());
        if jacobian {
            for c in 0..d {
                y[d + c * d + c] = 1.0;
            }
        }
        let mut piece = self.piece(self.regions_at(&y));
        // The wall the run sits on after a crossing: (clearance, up side of the new region).
        let mut on_wall: Option<(usize, bool, f64)> = None;
        let mut t = t0;
        let mut k1 = self.rhs(&piece, layout, t, &y);
        let mut h = (0.05 / self.fastest).min(t1 - t0).max(f64::MIN_POSITIVE);
        let (mut samples, mut next_sample, mut crossings, mut steps) = (Vec::with_capacity(times.len()), 0, 0, 0);
        while next_sample < times.len() && times[next_sample] <= t0 {
            samples.push(z0.clone());
            next_sample += 1;
        }
        while t < t1 {
            steps += 1;
            if steps > self.tolerances.max_steps {
                return Err(Error::Solver(format!(
                    "more than {} steps before t = {t}: raise max_steps or the tolerances",
                    self.tolerances.max_steps
                )));
            }
            let last = t + h >= t1;
            let h_try = if last { t1 - t } else { h };
            let (y_new, err, k) = self.try_step(&piece, layout, t, &y, &k1, h_try);
            let norm = self.error_norm(layout, &y, &y_new, &err, size);
            if !norm.is_finite() {
                return Err(Error::NotFinite { t });
            }
            if norm > 1.0 {
                h = h_try * (0.9 * norm.powf(-0.2)).max(0.2);
                if h < 1e-14 * t.abs().max(1.0 / self.fastest) {
                    return Err(Error::Solver(format!("step size underflow at t = {t}")));
                }
                continue;
            }
            let step = Step { t, h: h_try, rcont: dense(&y, &y_new, &k, h_try) };
            let shift = |j: usize, up: bool| -> f64 {
                match on_wall {
                    Some((wall, side, noise)) if wall == j && side == up => noise,
                    _ => 0.0,
                }
            };
            let exit = self.locate_exit(&piece, layout, &step, &k1, &y, &y_new, &shift);
            let t_end = exit.as_ref().map_or(if last { t1 } else { t + h_try }, |e| e.t);
            while next_sample < times.len() && times[next_sample] <= t_end {
                samples.push(DVector::from_vec(step.at(times[next_sample], d)));
                next_sample += 1;
            }
            match exit {
                Some(Exit { t: tc, clearance, up, y: mut yc }) => {
                    // Land on the breakpoint crossed: q moved along w_j by what u_j misses.
                    let from = piece.regions[clearance];
                    let wall = &self.walls[clearance];
                    let (lo, hi) = wall.restoring.bounds(from);
                    let knot = if up { hi } else { lo };
                    let (u, _) = self.gap(clearance, &yc);
                    let along = (knot - u) / wall.direction.norm_squared();
                    for (y, w) in yc.iter_mut().zip(wall.direction.iter()) {
                        *y += along * w;
                    }
                    let to = if up { from + 1 } else { from - 1 };
                    let mut regions = piece.regions.clone();
                    regions[clearance] = to;
                    let noise =
                        32.0 * f64::EPSILON * (0..self.n).map(|i| (wall.direction[i] * yc[i]).abs()).sum::<f64>();
                    // In the new region the wall just crossed is the opposite side's.
                    on_wall = Some((clearance, !up, noise));
                    t = tc;
                    y = yc;
                    crossings += 1;
                    crossed(&Crossing { t, clearance, up, from, to, state: DVector::from_column_slice(&y[..d]) });
                    piece = self.piece(regions);
                    k1 = self.rhs(&piece, layout, t, &y);
                }
                None => {
                    t = t_end;
                    y = y_new;
                    if last {
                        break;
                    }
                    k1 = k[6].clone();
                    on_wall = None;
                    let factor = if norm == 0.0 { 5.0 } else { (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0) };
                    h = h_try * factor;
                }
            }
        }
        while next_sample < times.len() {
            samples.push(DVector::from_column_slice(&y[..d]));
            next_sample += 1;
        }
        let end = DVector::from_column_slice(&y[..d]);
        if !end.is_finite() {
            return Err(Error::NotFinite { t });
        }
        let transition = jacobian.then(|| DMatrix::from_column_slice(d, d, &y[d..d + d * d]));
        let sum = integral.then(|| DVector::from_column_slice(&y[layout.integral_at()..layout.integral_at() + d]));
        Ok((FlowResult { end, jacobian: transition, samples, crossings }, sum))
    }
}

fn dense(y0: &[f64], y1: &[f64], k: &[Vec<f64>; 7], h: f64) -> [Vec<f64>; 5] {
    let size = y0.len();
    let r2: Vec<f64> = (0..size).map(|i| y1[i] - y0[i]).collect();
    let r3: Vec<f64> = (0..size).map(|i| h * k[0][i] - r2[i]).collect();
    let r4: Vec<f64> = (0..size).map(|i| r2[i] - h * k[6][i] - r3[i]).collect();
    let r5: Vec<f64> = (0..size)
        .map(|i| h * (D1 * k[0][i] + D3 * k[2][i] + D4 * k[3][i] + D5 * k[4][i] + D6 * k[5][i] + D7 * k[6][i]))
        .collect();
    [y0.to_vec(), r2, r3, r4, r5]
}

impl Flow<DVector<f64>> for IntegratedFlow {
    /// Adaptive steps' errors add up over the oscillations of a run, as for one gear pair.
    fn accuracy(&self, span: f64) -> f64 {
        0.1 * self.tolerances.relative * (self.fastest * span / std::f64::consts::TAU).max(1.0)
    }

    fn run(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
    ) -> Result<FlowResult<DVector<f64>>> {
        Ok(self.advance(t0, z0, t1, times, jacobian, false, &mut |_| {})?.0)
    }
}

impl Walk for IntegratedFlow {
    fn walk(
        &self,
        t0: f64,
        z0: DVector<f64>,
        t1: f64,
        times: &[f64],
        jacobian: bool,
        crossed: &mut dyn FnMut(&Crossing),
    ) -> Result<FlowResult<DVector<f64>>> {
        Ok(self.advance(t0, z0, t1, times, jacobian, false, crossed)?.0)
    }

    fn integral(&self, t0: f64, z0: DVector<f64>, t1: f64) -> Result<DVector<f64>> {
        let (_, sum) = self.advance(t0, z0, t1, &[], false, true, &mut |_| {})?;
        Ok(sum.unwrap_or_else(|| DVector::zeros(2 * self.n)))
    }
}
