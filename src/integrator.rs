//! Step-wise time integration (the paper's Simulink method, sec. 6) done as a good integrator
//! does it: adaptive Dormand-Prince 5(4) with dense output, zero-crossing location where
//! u = d - e(t) meets a breakpoint of fs, a restart in the new stage at each crossing, and
//! steps that end on the switching times of a rectangular mesh stiffness. A Fourier-series
//! k(t) is smooth and needs no events.
//!
//! Written by hand on purpose: the Rust ODE crates were checked and found wanting (one has
//! wrong tableau nodes for time-dependent right-hand sides, another locates events to only
//! ~1e-4). It shares no code with the exact solver, so the two check each other. The 2x2
//! variational equations ride along when a state transition matrix is asked for.

use crate::bisect::{halve, secant};
use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::model::{MeshClock, MeshStiffness, Model, Restoring, State};

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance of each step.
    pub relative: f64,
    /// Absolute tolerance relative to the problem's own scale: d is held to
    /// `absolute * Model::displacement_scale()`, d' to that times the fastest frequency, so
    /// scaling d, b and the forces together scales every answer.
    pub absolute: f64,
    /// The most steps a run may take before it fails.
    pub max_steps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { relative: 1e-10, absolute: 1e-12, max_steps: 20_000_000 }
    }
}

/// Dormand & Prince (1980) coefficients, with Hairer's dense output (dopri5): shared with the
/// train's integrator ([`crate::orbit::integrated`]).
pub(crate) mod tableau {
    pub(crate) const C2: f64 = 1.0 / 5.0;
    pub(crate) const C3: f64 = 3.0 / 10.0;
    pub(crate) const C4: f64 = 4.0 / 5.0;
    pub(crate) const C5: f64 = 8.0 / 9.0;
    pub(crate) const A21: f64 = 1.0 / 5.0;
    pub(crate) const A31: f64 = 3.0 / 40.0;
    pub(crate) const A32: f64 = 9.0 / 40.0;
    pub(crate) const A41: f64 = 44.0 / 45.0;
    pub(crate) const A42: f64 = -56.0 / 15.0;
    pub(crate) const A43: f64 = 32.0 / 9.0;
    pub(crate) const A51: f64 = 19372.0 / 6561.0;
    pub(crate) const A52: f64 = -25360.0 / 2187.0;
    pub(crate) const A53: f64 = 64448.0 / 6561.0;
    pub(crate) const A54: f64 = -212.0 / 729.0;
    pub(crate) const A61: f64 = 9017.0 / 3168.0;
    pub(crate) const A62: f64 = -355.0 / 33.0;
    pub(crate) const A63: f64 = 46732.0 / 5247.0;
    pub(crate) const A64: f64 = 49.0 / 176.0;
    pub(crate) const A65: f64 = -5103.0 / 18656.0;
    pub(crate) const A71: f64 = 35.0 / 384.0;
    pub(crate) const A73: f64 = 500.0 / 1113.0;
    pub(crate) const A74: f64 = 125.0 / 192.0;
    pub(crate) const A75: f64 = -2187.0 / 6784.0;
    pub(crate) const A76: f64 = 11.0 / 84.0;
    pub(crate) const E1: f64 = 71.0 / 57600.0;
    pub(crate) const E3: f64 = -71.0 / 16695.0;
    pub(crate) const E4: f64 = 71.0 / 1920.0;
    pub(crate) const E5: f64 = -17253.0 / 339200.0;
    pub(crate) const E6: f64 = 22.0 / 525.0;
    pub(crate) const E7: f64 = -1.0 / 40.0;
    pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
    pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
    pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
    pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
    pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
    pub(crate) const D7: f64 = 69997945.0 / 29380423.0;
}
use tableau::*;

/// Parts per period of the fastest oscillation in which a step's dense output is searched for
/// crossings (the exact solver's search steps are as fine).
pub(crate) const PARTS_PER_PERIOD: f64 = 16.0;

/// State with the variational matrix: d, v, then Phi row-major.
type Vector = [f64; 6];

/// The time integrator for one model.
#[derive(Debug, Clone)]
pub struct Integrator {
    model: Model,
    tolerances: Tolerances,
    fs: Restoring,
    /// The switching times of a rectangular k(t).
    clock: Option<MeshClock>,
    /// Absolute error scales of d and d'.
    scales: [f64; 2],
    /// Nothing forces the model: its motion is homogeneous in the state it starts from (within
    /// a stage), so each run's absolute tolerance shrinks with that state's size.
    unforced: bool,
    /// The fastest frequency of the problem (rad/s), to size the crossing search.
    fastest: f64,
}

/// Which linear piece of fs a step is in, and the mesh stiffness it holds (a rectangular k(t)
/// is constant between switches; None evaluates k(t)).
#[derive(Debug, Clone, Copy)]
struct Piece {
    region: usize,
    held: Option<f64>,
}

/// One accepted step with what dense output needs.
struct Step {
    t: f64,
    h: f64,
    rcont: [Vector; 5],
}

impl Step {
    fn at(&self, t: f64) -> Vector {
        let theta = (t - self.t) / self.h;
        let theta1 = 1.0 - theta;
        let r = &self.rcont;
        std::array::from_fn(|i| r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i]))))
    }
}

impl Integrator {
    /// An integrator of `model`'s equation with these tolerances.
    pub fn new(model: &Model, tolerances: Tolerances) -> Self {
        let clock = matches!(model.mesh, MeshStiffness::Rectangular { .. })
            .then(|| MeshClock { period: model.mesh_period(), duty: model.mesh.duty() });
        let scale = model.displacement_scale();
        let fastest = model.fastest_frequency();
        Integrator {
            model: model.clone(),
            tolerances,
            fs: model.restoring_function(),
            clock,
            scales: [scale, scale * fastest],
            unforced: model.forced_scale() == 0.0,
            fastest,
        }
    }

    /// The piece a motion at (t, y) moves into, with the stiffness it holds until `until`;
    /// `on_knot` names the knot a crossing has just landed on (u may differ from it by
    /// round-off).
    fn piece_at(&self, t: f64, y: &Vector, on_knot: Option<usize>) -> (Piece, f64) {
        let (held, until) = match self.clock {
            Some(clock) => {
                let (phase, next) = clock.phase_after(t);
                let (double, single) = self.model.mesh.levels();
                (Some(if phase == crate::model::MeshPhase::Double { double } else { single }), next)
            }
            None => (None, f64::INFINITY),
        };
        let [e, de, dde] = self.model.transmission_error_at(t);
        let u = y[0] - e;
        let mut region = on_knot.unwrap_or_else(|| self.fs.region(u));
        if on_knot.is_some() || self.fs.knots.contains(&u) {
            // On a knot: by the rate of u, then by its second derivative (fs is continuous).
            let rate = y[1] - de;
            let lean = if rate != 0.0 { rate } else { self.rhs(Piece { region, held }, 2, t, y)[1] - dde };
            if lean > 0.0 {
                region += 1;
            }
        }
        (Piece { region, held }, until)
    }

    /// The knot u = d - e lies on exactly, if any.
    fn knot_at(&self, t: f64, y: &Vector) -> Option<usize> {
        let e = if self.model.transmission_error.is_empty() { 0.0 } else { self.model.transmission_error_at(t)[0] };
        let u = y[0] - e;
        self.fs.knots.iter().position(|&k| k == u)
    }

    /// The right-hand side with the piece held fixed, so it is smooth inside a step.
    fn rhs(&self, piece: Piece, dims: usize, t: f64, y: &Vector) -> Vector {
        let m = &self.model;
        let c = m.damping_per_inertia();
        let k = m.stiffness_per_inertia() * piece.held.unwrap_or_else(|| m.mesh_stiffness(t));
        let slope = self.fs.slopes[piece.region];
        let offset = self.fs.offsets[piece.region];
        let e = if m.transmission_error.is_empty() { 0.0 } else { m.transmission_error_at(t)[0] };
        let ks = k * slope;
        let mut out = [0.0; 6];
        out[0] = y[1];
        out[1] = m.force(t) - c * y[1] - k * (slope * (y[0] - e) + offset);
        if dims == 6 {
            // d/dt Phi = [[0, 1], [-ks, -c]] Phi
            out[2] = y[4];
            out[3] = y[5];
            out[4] = -ks * y[2] - c * y[4];
            out[5] = -ks * y[3] - c * y[5];
        }
        out
    }

    /// One Dormand-Prince step; returns the new vector, the error estimate and the stages.
    fn try_step(
        &self,
        piece: Piece,
        dims: usize,
        t: f64,
        y: &Vector,
        k1: &Vector,
        h: f64,
    ) -> (Vector, Vector, [Vector; 7]) {
        let comb = |terms: &[(f64, &Vector)]| -> Vector {
            std::array::from_fn(|i| y[i] + h * terms.iter().map(|(a, k)| a * k[i]).sum::<f64>())
        };
        let k2 = self.rhs(piece, dims, t + C2 * h, &comb(&[(A21, k1)]));
        let k3 = self.rhs(piece, dims, t + C3 * h, &comb(&[(A31, k1), (A32, &k2)]));
        let k4 = self.rhs(piece, dims, t + C4 * h, &comb(&[(A41, k1), (A42, &k2), (A43, &k3)]));
        let k5 = self.rhs(piece, dims, t + C5 * h, &comb(&[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = self.rhs(piece, dims, t + h, &comb(&[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let y_new = comb(&[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
        let k7 = self.rhs(piece, dims, t + h, &y_new);
        let err: Vector =
            std::array::from_fn(|i| h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]));
        (y_new, err, [*k1, k2, k3, k4, k5, k6, k7])
    }

    fn error_norm(&self, dims: usize, y0: &Vector, y1: &Vector, err: &Vector, size: f64) -> f64 {
        let tol = &self.tolerances;
        let sum: f64 = (0..dims)
            .map(|i| {
                // d and d' against the problem's scale (times the run's `size`); the
                // variational part is scale-free.
                let absolute = tol.absolute * if i < 2 { self.scales[i] * size } else { 1.0 };
                let scale = absolute + tol.relative * y0[i].abs().max(y1[i].abs());
                (err[i] / scale).powi(2)
            })
            .sum();
        (sum / dims as f64).sqrt()
    }

    /// Inside-positive distance of u = d - e(t) to the piece's knots, and its rate.
    fn gaps(&self, piece: Piece, t: f64, y: &Vector) -> [(f64, f64); 2] {
        let none = (f64::INFINITY, 0.0);
        let (lo, hi) = self.fs.bounds(piece.region);
        let [e, de, _] =
            if self.model.transmission_error.is_empty() { [0.0; 3] } else { self.model.transmission_error_at(t) };
        let (u, du) = (y[0] - e, y[1] - de);
        [if lo.is_finite() { (u - lo, du) } else { none }, if hi.is_finite() { (hi - u, -du) } else { none }]
    }

    /// The exit through one knot inside a part [t0, t1] of a step, from the gap q and its rate
    /// at the ends: a sign change of q, or a minimum inside (the rate from - to +) that dips
    /// below zero (a grazing touch). `first` marks the step's first part, which may start on
    /// the knot.
    fn part_exit(
        &self,
        q: &dyn Fn(f64) -> (f64, f64),
        (t0, g0): (f64, (f64, f64)),
        (t1, g1): (f64, (f64, f64)),
        first: bool,
        h: f64,
    ) -> Option<f64> {
        let mut right = None;
        if g1.0 < 0.0 {
            right = Some(t1);
        } else if g0.1 < 0.0 && g1.1 > 0.0 {
            // Minimum of the gap inside the part (a grazing touch): bisect on its rate.
            let lowest = halve(t0, t1, |m| q(m).1 < 0.0);
            if q(lowest).0 < 0.0 {
                right = Some(lowest);
            }
        }
        let right = right?;
        // Starting on the boundary: the root at the start is not an exit.
        let left = if first && g0.0 <= 0.0 { t0 + 1e-9 * h } else { t0 };
        Some(halve(left, right, |m| q(m).0 >= 0.0))
    }

    /// Locates the first exit inside an accepted step from the dense output, then refines
    /// it with true Runge-Kutta steps from the step start (secant), so the crossing time is
    /// as accurate as the step itself.
    #[allow(clippy::too_many_arguments)]
    fn locate_exit(
        &self,
        piece: Piece,
        dims: usize,
        step: &Step,
        k1: &Vector,
        y0: &Vector,
        y1: &Vector,
        start_knot: Option<usize>,
    ) -> Option<(f64, Vector, usize)> {
        // The knot the piece started on is left only past the rounding of d there: a
        // clearance far below |d| eps (b = 1e-290 beside d = 1e-96) is crossed in no time
        // instead of chattering on its knots.
        let e0 =
            if self.model.transmission_error.is_empty() { 0.0 } else { self.model.transmission_error_at(step.t)[0] };
        let noise = 32.0 * f64::EPSILON * (y0[0].abs() + e0.abs());
        let knots = [piece.region.checked_sub(1), Some(piece.region)];
        let shift: [f64; 2] =
            std::array::from_fn(|i| if knots[i].is_some() && knots[i] == start_knot { noise } else { 0.0 });
        let shifted = |g: [(f64, f64); 2]| [(g[0].0 + shift[0], g[0].1), (g[1].0 + shift[1], g[1].1)];
        let start = shifted(self.gaps(piece, step.t, y0));
        let end = shifted(self.gaps(piece, step.t + step.h, y1));
        // The dense output checked in parts short against the fastest oscillation (of u = d - e
        // too), so no part holds two extrema of a gap: a step that a smooth d makes long (free
        // flight, d'' = 0, beside a fast e) cannot jump over a grazing touch. Most steps are
        // one part.
        let parts =
            ((step.h * self.fastest * PARTS_PER_PERIOD / std::f64::consts::TAU).ceil() as usize).clamp(1, 100_000);
        let mut first: Option<(f64, usize)> = None;
        for which in 0..2 {
            if start[which].0.is_infinite() {
                continue;
            }
            let q = |t: f64| shifted(self.gaps(piece, t, &step.at(t)))[which];
            let (mut t0, mut g0) = (step.t, start[which]);
            for k in 1..=parts {
                let t1 = if k == parts { step.t + step.h } else { step.t + step.h * k as f64 / parts as f64 };
                let g1 = if k == parts { end[which] } else { q(t1) };
                if let Some(root) = self.part_exit(&q, (t0, g0), (t1, g1), k == 1, step.h) {
                    if first.is_none_or(|(f, _)| root < f) {
                        first = Some((root, which));
                    }
                    break;
                }
                (t0, g0) = (t1, g1);
            }
        }
        let (guess, which) = first?;
        let index = if which == 0 { piece.region - 1 } else { piece.region };
        // Secant on the gap of a real RK step of length (t* - t0), started from y0.
        let value = |t: f64| -> (f64, Vector) {
            let h = t - step.t;
            let (y, _, _) = self.try_step(piece, dims, step.t, y0, k1, h);
            (shifted(self.gaps(piece, t, &y))[which].0, y)
        };
        // The nearer of the last two to the knot (the guess itself where the secant could not
        // improve on it: a guess exactly on the knot once returned the probe 1e-7 h after it,
        // a state 2e-9 off the knot at a grazing entry).
        let probe = (guess + 1e-7 * step.h).min(step.t + step.h);
        let (t, y) = secant(guess, probe, step.t, step.t + step.h, value);
        Some((t, y, index))
    }
}

impl Flow for Integrator {
    /// The error of adaptive steps adds up over the oscillations of a run: a Newton iteration
    /// on the period map cannot go below about a tenth of the relative tolerance per
    /// oscillation (w = 5e-5 with K/I = 1 is 2e4 oscillations a period).
    fn accuracy(&self, span: f64) -> f64 {
        0.1 * self.tolerances.relative * self.model.oscillations(span)
    }

    fn run(&self, t0: f64, z0: State, t1: f64, times: &[f64], jacobian: bool) -> Result<FlowResult> {
        if t1.is_nan() || t0.is_nan() || t1 < t0 || !z0.iter().all(|x| x.is_finite()) {
            return Err(Error::Solver(format!("bad interval [{t0}, {t1}] or state {z0:?}")));
        }
        let dims = if jacobian { 6 } else { 2 };
        // Unforced, the run's motion is as small as its start (a start of 1e-20 would else be
        // held to the absolute tolerance of the breakpoints' scale and gain motion of that size).
        let size = if self.unforced {
            (z0[0] / self.scales[0]).hypot(z0[1] / self.scales[1]).clamp(f64::MIN_POSITIVE, 1.0)
        } else {
            1.0
        };
        let mut t = t0;
        let mut y: Vector = [z0[0], z0[1], 1.0, 0.0, 0.0, 1.0];
        let (mut piece, mut switch) = self.piece_at(t, &y, None);
        let mut start_knot = self.knot_at(t, &y);
        let mut k1 = self.rhs(piece, dims, t, &y);
        let mut h = (0.05 / self.fastest).min(t1 - t0).max(f64::MIN_POSITIVE);
        let mut samples = Vec::with_capacity(times.len());
        let mut next_sample = 0;
        let mut crossings = 0;
        let mut steps = 0;
        while next_sample < times.len() && times[next_sample] <= t0 {
            samples.push(z0);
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
            // Steps end on t1 and on the mesh's switching times.
            let until = t1.min(switch);
            let last = t + h >= until;
            let h_try = if last { until - t } else { h };
            let (y_new, err, k) = self.try_step(piece, dims, t, &y, &k1, h_try);
            let norm = self.error_norm(dims, &y, &y_new, &err, size);
            if !norm.is_finite() {
                return Err(Error::NotFinite { t });
            }
            if norm > 1.0 {
                h = h_try * (0.9 * norm.powf(-0.2)).max(0.2);
                // Relative to the time and the problem's own time scale.
                if h < 1e-14 * t.abs().max(1.0 / self.fastest) {
                    return Err(Error::Solver(format!("step size underflow at t = {t}")));
                }
                continue;
            }
            let rcont = dense(&y, &y_new, &k, h_try);
            let step = Step { t, h: h_try, rcont };
            let exit = self.locate_exit(piece, dims, &step, &k1, &y, &y_new, start_knot);
            let (t_end, mut y_end) = match exit {
                Some((tc, yc, _)) => (tc, yc),
                None => (if last { until } else { t + h_try }, y_new),
            };
            while next_sample < times.len() && times[next_sample] <= t_end {
                let v = step.at(times[next_sample]);
                samples.push([v[0], v[1]]);
                next_sample += 1;
            }
            let factor = if norm == 0.0 { 5.0 } else { (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0) };
            if let Some((_, _, index)) = exit {
                // Land on the knot that was crossed.
                let e = if self.model.transmission_error.is_empty() {
                    0.0
                } else {
                    self.model.transmission_error_at(t_end)[0]
                };
                y_end[0] = self.fs.knots[index] + e;
                start_knot = Some(index);
                crossings += 1;
                t = t_end;
                y = y_end;
                (piece, switch) = self.piece_at(t, &y, Some(index));
                k1 = self.rhs(piece, dims, t, &y);
            } else {
                t = t_end;
                y = y_end;
                if last && until >= t1 {
                    break;
                }
                if last {
                    // A mesh switch: same state, the next stiffness.
                    t = switch;
                    (piece, switch) = self.piece_at(t, &y, None);
                    start_knot = self.knot_at(t, &y);
                    k1 = self.rhs(piece, dims, t, &y);
                } else {
                    k1 = k[6];
                }
                h = h_try * factor;
            }
        }
        while next_sample < times.len() {
            samples.push([y[0], y[1]]);
            next_sample += 1;
        }
        Ok(FlowResult {
            end: [y[0], y[1]],
            jacobian: jacobian.then_some([[y[2], y[3]], [y[4], y[5]]]),
            samples,
            crossings,
        })
    }
}

fn dense(y0: &Vector, y1: &Vector, k: &[Vector; 7], h: f64) -> [Vector; 5] {
    let r1 = *y0;
    let r2: Vector = std::array::from_fn(|i| y1[i] - y0[i]);
    let r3: Vector = std::array::from_fn(|i| h * k[0][i] - r2[i]);
    let r4: Vector = std::array::from_fn(|i| r2[i] - h * k[6][i] - r3[i]);
    let r5: Vector = std::array::from_fn(|i| {
        h * (D1 * k[0][i] + D3 * k[2][i] + D4 * k[3][i] + D5 * k[4][i] + D6 * k[5][i] + D7 * k[6][i])
    });
    [r1, r2, r3, r4, r5]
}
