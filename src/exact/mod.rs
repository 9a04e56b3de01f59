//! The exact piecewise solution (the paper's "discretization", sec. 3), for every continuous
//! piecewise-linear fs: the closed form inside each linear piece, the exact time at which
//! u = d - e(t) crosses a breakpoint of fs (a moving boundary where e(t) is not zero), the
//! switching times of a rectangular mesh stiffness as events in time, and a restart in the
//! next piece. The state transition matrix is the product of the piece propagators: fs is
//! continuous and the mesh switches at fixed times, so no event adds a jump (every saltation
//! matrix is the identity).

pub(crate) mod stage;

use crate::error::{Error, Result};
use crate::flow::{Flow, FlowResult};
use crate::linalg::{mat_mul, IDENTITY};
use crate::model::{MeshClock, MeshPhase, MeshStiffness, Model, Restoring, State};
use stage::{wave_sum, waves, Segment, StageDynamics, Stepper, Wave};

/// More crossings than this in one run means chattering: reported, never looped forever.
const MAX_CROSSINGS: usize = 50_000_000;

/// Samples in a row before a stepper takes over from closed-form evaluation.
const STEPPED_SAMPLES: usize = 4;

/// The rounding of u = d - e near a knot: how far apart two values of u at that knot can be
/// by round-off alone.
fn rounding(knot: f64, wave: f64) -> f64 {
    16.0 * f64::EPSILON * (knot.abs() + wave.abs())
}

/// The exact solver for one model.
#[derive(Debug, Clone)]
pub struct ExactFlow {
    fs: Restoring,
    /// The pieces: region r in mesh phase p is `pieces[r * phases + p]`.
    pieces: Vec<StageDynamics>,
    phases: usize,
    clock: Option<MeshClock>,
    waves: Vec<Wave>,
}

/// One boundary of the region a segment is in: a knot of fs, and which side is inside.
#[derive(Debug, Clone, Copy)]
struct Boundary {
    knot: f64,
    /// +1 when the region lies below the knot, -1 when above.
    side: f64,
    /// The knot's index in `fs.knots`.
    index: usize,
    /// Added to the gap: the rounding of d on the knot a segment starts on, so that noise at
    /// the level of |d| eps is never taken for a crossing back (a clearance far below the
    /// state's own rounding, as with b = 1e-35 beside forces of 0.03 or |d| = 1e80 beside
    /// b = 1, otherwise chatters on the knot without advancing in time).
    shift: f64,
}

impl ExactFlow {
    /// The exact solver; a Fourier-series mesh stiffness has no closed form in a piece and is
    /// refused.
    pub fn new(model: &Model) -> Result<Self> {
        model.validate()?;
        let fs = model.restoring_function();
        let waves = waves(model, &model.transmission_error);
        let (levels, clock): (Vec<f64>, Option<MeshClock>) = match &model.mesh {
            MeshStiffness::Constant => (vec![1.0], None),
            MeshStiffness::Rectangular { .. } => {
                let (double, single) = model.mesh.levels();
                (vec![double, single], Some(MeshClock { period: model.mesh_period(), duty: model.mesh.duty() }))
            }
            MeshStiffness::Fourier(_) => {
                return Err(Error::Unsupported {
                    method: "exact".into(),
                    reason: "a Fourier-series mesh stiffness has no closed form in a stage; use a rectangular k(t) (contact_ratio, mesh_stiffness_ratio) or the methods integration, hbm or ritz".into(),
                })
            }
        };
        let mut pieces = Vec::with_capacity(fs.slopes.len() * levels.len());
        for region in 0..fs.slopes.len() {
            for &k in &levels {
                pieces.push(StageDynamics::new(model, region, fs.slopes[region], fs.offsets[region], k, &waves));
            }
        }
        Ok(ExactFlow { fs, pieces, phases: levels.len(), clock, waves })
    }

    fn piece(&self, region: usize, phase: MeshPhase) -> &StageDynamics {
        let p = if self.phases == 2 && phase == MeshPhase::Single { 1 } else { 0 };
        &self.pieces[region * self.phases + p]
    }

    /// The mesh phase just after t and when it next switches.
    fn mesh_at(&self, t: f64) -> (MeshPhase, f64) {
        self.clock.map_or((MeshPhase::Double, f64::INFINITY), |c| c.phase_after(t))
    }

    /// The region a motion at (t, d, d') moves into: by position of u = d - e, then on a
    /// knot by the rate of u, then by its second derivative (fs is continuous, so d'' is the
    /// same on both sides).
    pub fn region_at(&self, t: f64, state: State, phase: MeshPhase) -> usize {
        let [e, _, _] = wave_sum(&self.waves, t);
        let u = state[0] - e;
        let region = self.fs.region(u);
        if !self.fs.knots.contains(&u) {
            return region;
        }
        self.region_from_knot(t, state, phase, region)
    }

    /// The knot u = d - e lies on exactly, if any.
    fn knot_at(&self, t: f64, state: State) -> Option<usize> {
        let u = state[0] - wave_sum(&self.waves, t)[0];
        self.fs.knots.iter().position(|&k| k == u)
    }

    /// The region a motion on knot `knot` (at u = knots[knot], where d - e may differ from it
    /// by round-off) moves into: above it when u is rising, else below.
    fn region_from_knot(&self, t: f64, state: State, phase: MeshPhase, knot: usize) -> usize {
        let [e, de, dde] = wave_sum(&self.waves, t);
        let region = knot;
        let rate = state[1] - de;
        let acceleration = self.piece(region, phase).acceleration(t, state) - dde;
        // A rate turned back by the acceleration before u moves past the knot's rounding is a
        // touch, not a crossing: its excursion rate^2 / (2 |u''|) would be noise.
        let excursion = rate * rate / (2.0 * acceleration.abs());
        let turned_back = rate * acceleration < 0.0 && excursion <= rounding(self.fs.knots[knot], e);
        let lean = if rate != 0.0 && !turned_back { rate } else { acceleration };
        if lean > 0.0 {
            region + 1
        } else {
            region
        }
    }

    /// The boundaries of a region; the one with index `start_knot` (the knot a segment starts
    /// on) carries the rounding `noise` as its shift.
    fn boundaries(&self, region: usize, start_knot: Option<usize>, noise: f64) -> ([Boundary; 2], usize) {
        let (lo, hi) = self.fs.bounds(region);
        let mut out = [Boundary { knot: 0.0, side: 0.0, index: 0, shift: 0.0 }; 2];
        let mut n = 0;
        let shift = |index: usize| if start_knot == Some(index) { noise } else { 0.0 };
        if lo.is_finite() {
            out[n] = Boundary { knot: lo, side: -1.0, index: region - 1, shift: shift(region - 1) };
            n += 1;
        }
        if hi.is_finite() {
            out[n] = Boundary { knot: hi, side: 1.0, index: region, shift: shift(region) };
            n += 1;
        }
        (out, n)
    }

    /// The gap to a boundary (positive inside) and its first two rates, in closed form.
    fn gap_exact(&self, segment: &Segment, boundary: Boundary, tau: f64) -> (f64, f64, f64) {
        let t = segment.start + tau;
        let [d, v, acc] = segment.motion(tau);
        let z = [d, v];
        let [e, de, dde] = wave_sum(&self.waves, t);
        let s = boundary.side;
        (s * (boundary.knot - (z[0] - e)) + boundary.shift, -s * (z[1] - de), -s * (acc - dde))
    }

    /// The first tau in (0, horizon] at which the segment leaves its region, if any, and the
    /// index of the knot it leaves through. `start_knot` is the knot the segment starts on.
    fn find_exit(&self, segment: &Segment, horizon: f64, start_knot: Option<usize>) -> Option<(f64, usize)> {
        let e0 = wave_sum(&self.waves, segment.start)[0];
        let (bounds, n) = self.boundaries(segment.dynamics.region, start_knot, segment.rounding(e0));
        let bounds = &bounds[..n];
        if bounds.is_empty() || horizon <= 0.0 {
            return None;
        }
        let wave_reach: f64 = self.waves.iter().map(|w| w.amplitude.abs()).sum();
        let wave_speed: f64 = self.waves.iter().map(|w| w.amplitude.abs() * w.frequency).sum();
        // The whole segment at once: if u = d - e cannot reach a knot, there is no exit.
        let envelope = segment.envelope();
        if let Some((centre, reach)) = envelope.reach {
            let reach = reach + wave_reach;
            let margin = 1e-9 * (centre.abs() + reach);
            if bounds.iter().all(|b| b.side * (b.knot - centre) > reach + margin) {
                return None;
            }
        }
        let speed = envelope.speed.map(|speed| speed + wave_speed);
        let step = segment.dynamics.step.min(horizon);
        let mut stepper = Stepper::new(segment, &self.waves, 0.0, step);
        let gaps = |stepper: &Stepper| -> [(f64, f64); 2] {
            let [d, v, _] = stepper.motion();
            let [e, de, _] = stepper.wave();
            let mut out = [(f64::INFINITY, 0.0); 2];
            for (slot, b) in out.iter_mut().zip(bounds) {
                *slot = (b.side * (b.knot - (d - e)) + b.shift, -b.side * (v - de));
            }
            out
        };
        let mut left = 0.0;
        let mut at_left = gaps(&stepper);
        loop {
            // Where the gap cannot close within several steps (it closes no faster than the
            // speed bound), jump ahead in one closed-form evaluation.
            if let Some(speed) = speed {
                let nearest = at_left.iter().take(bounds.len()).map(|g| g.0).fold(f64::INFINITY, f64::min);
                let safe = nearest / speed.max(1e-300);
                let skip = (safe / step).floor();
                if skip >= 3.0 {
                    let target = left + (skip - 1.0) * step;
                    if target >= horizon {
                        return None;
                    }
                    left = target;
                    stepper.seed(left);
                    at_left = gaps(&stepper);
                }
            }
            let right = left + step;
            let at_right: [(f64, f64); 2] = if right >= horizon {
                let mut out = [(f64::INFINITY, 0.0); 2];
                for (slot, b) in out.iter_mut().zip(bounds) {
                    let g = self.gap_exact(segment, *b, horizon);
                    *slot = (g.0, g.1);
                }
                out
            } else {
                stepper.advance();
                gaps(&stepper)
            };
            let right = right.min(horizon);
            let mut best: Option<(f64, usize)> = None;
            for (i, b) in bounds.iter().enumerate() {
                let (q_left, dq_left) = at_left[i];
                let (q_right, dq_right) = at_right[i];
                // A dip below the knot within the rounding of u is no crossing.
                let noise = rounding(b.knot, wave_reach);
                let root = if q_right < -noise {
                    let rates = Some((dq_left, dq_right));
                    Some(self.bracketed_exit(segment, *b, (left, q_left), (right, q_right), rates))
                } else if dq_left < 0.0 && dq_right > 0.0 {
                    // A minimum of the gap inside: a grazing touch crosses if it dips below zero.
                    let turn = refine_root(
                        |t| {
                            let g = self.gap_exact(segment, *b, t);
                            (g.1, g.2, f64::NAN)
                        },
                        left,
                        dq_left,
                        right,
                        secant(left, dq_left, right, dq_right),
                    );
                    let q_turn = self.gap_exact(segment, *b, turn).0;
                    // The gap's rate is zero at its turn.
                    let rates = Some((dq_left, 0.0));
                    (q_turn < -noise).then(|| self.bracketed_exit(segment, *b, (left, q_left), (turn, q_turn), rates))
                } else {
                    None
                };
                if let Some(r) = root {
                    if best.is_none_or(|(x, _)| r < x) {
                        best = Some((r, b.index));
                    }
                }
            }
            if best.is_some() {
                return best;
            }
            if right >= horizon {
                return None;
            }
            left = right;
            at_left = at_right;
        }
    }

    /// The crossing inside [left, right] where q(left) >= 0 > q(right), given (t, q) at each
    /// end and, where known, the rates q' there (Newton then starts from the root of their
    /// cubic Hermite interpolant, within O(step^4) of the crossing: one or two evaluations).
    fn bracketed_exit(
        &self,
        segment: &Segment,
        boundary: Boundary,
        (mut left, mut q_left): (f64, f64),
        (right, q_right): (f64, f64),
        mut rates: Option<(f64, f64)>,
    ) -> f64 {
        if q_left <= 0.0 {
            rates = None;
            // Starting on the boundary: move the left end inside, off the root at the start.
            let mut probe = right;
            for _ in 0..80 {
                probe = left + 0.5 * (probe - left);
                let q = self.gap_exact(segment, boundary, probe).0;
                if q > 0.0 {
                    q_left = q;
                    left = probe;
                    break;
                }
            }
            if q_left <= 0.0 {
                return probe;
            }
        }
        let guess = match rates {
            Some((dq_left, dq_right)) => hermite_root(left, q_left, dq_left, right, q_right, dq_right),
            None => secant(left, q_left, right, q_right),
        };
        refine_root(|t| self.gap_exact(segment, boundary, t), left, q_left, right, guess)
    }

    /// Samples `times` (within [t, t + span]) of a segment: a stepper for each run of evenly
    /// spaced times, the closed form for the times between (a time inserted among even ones
    /// breaks only its own run).
    fn sample(&self, segment: &Segment, times: &[f64], out: &mut Vec<State>) {
        let t0 = segment.start;
        let mut i = 0;
        while i < times.len() {
            let mut j = i + 1;
            if i + 1 < times.len() {
                let dt = times[i + 1] - times[i];
                if dt > 0.0 {
                    j = i + 2;
                    while j < times.len() && ((times[j] - times[j - 1]) - dt).abs() <= 1e-9 * dt {
                        j += 1;
                    }
                }
            }
            if j - i < STEPPED_SAMPLES {
                out.push(segment.state((times[i] - t0).max(0.0)));
                i += 1;
                continue;
            }
            let dt = times[i + 1] - times[i];
            let mut stepper = Stepper::new(segment, &self.waves, (times[i] - t0).max(0.0), dt);
            for k in i..j {
                if k > i {
                    stepper.advance();
                }
                let [d, v, _] = stepper.motion();
                out.push([d, v]);
            }
            i = j;
        }
    }
}

impl Flow for ExactFlow {
    fn run(&self, t0: f64, z0: State, t1: f64, times: &[f64], jacobian: bool) -> Result<FlowResult> {
        if t1.is_nan() || t0.is_nan() || t1 < t0 || !z0.iter().all(|x| x.is_finite()) {
            return Err(Error::Solver(format!("bad interval [{t0}, {t1}] or state {z0:?}")));
        }
        let mut t = t0;
        let mut z = z0;
        let (mut phase, mut next_switch) = self.mesh_at(t);
        let mut region = self.region_at(t, z, phase);
        let mut start_knot = self.knot_at(t, z);
        let mut transition = IDENTITY;
        let mut samples = Vec::with_capacity(times.len());
        let mut next_sample = 0;
        let mut crossings = 0;
        let mut stalled_at = f64::NAN;
        loop {
            let dynamics = self.piece(region, phase);
            let segment = Segment::new(dynamics, t, z);
            let until = t1.min(next_switch);
            let exit = self.find_exit(&segment, until - t, start_knot);
            let span = exit.map_or(until - t, |(span, _)| span);
            let first = next_sample;
            while next_sample < times.len() && times[next_sample] <= t + span {
                next_sample += 1;
            }
            self.sample(&segment, &times[first..next_sample], &mut samples);
            if jacobian {
                transition = mat_mul(&dynamics.propagator(span), &transition);
            }
            z = segment.state(span);
            match exit {
                Some((_, index)) => {
                    t += span;
                    // Land exactly on the knot the motion crossed, and leave it by its lean.
                    let [e, _, _] = wave_sum(&self.waves, t);
                    // The knot is the one the exit search crossed (not the nearer bound: a
                    // clearance below the rounding of d has both within a rounding).
                    z[0] = self.fs.knots[index] + e;
                    let before = region;
                    region = self.region_from_knot(t, z, phase, index);
                    if region == before && t == stalled_at {
                        // Back in the region it could not stay in, at the same instant: the
                        // touch rule and the exit search disagree by a rounding. Cross.
                        region = if region == index { index + 1 } else { index };
                    }
                    stalled_at = t;
                    start_knot = Some(index);
                    crossings += 1;
                    if crossings > MAX_CROSSINGS {
                        return Err(Error::Solver(format!(
                            "more than {MAX_CROSSINGS} crossings of a clearance boundary before t = {t}: chattering"
                        )));
                    }
                }
                None if until >= t1 => {
                    t = t1;
                    break;
                }
                None => {
                    // The mesh switches: same state, the other stiffness.
                    t = next_switch;
                    (phase, next_switch) = self.mesh_at(t);
                    region = self.region_at(t, z, phase);
                    start_knot = self.knot_at(t, z);
                }
            }
        }
        debug_assert!(t == t1);
        while next_sample < times.len() {
            samples.push(z);
            next_sample += 1;
        }
        if !z.iter().all(|x| x.is_finite()) {
            return Err(Error::NotFinite { t: t1 });
        }
        Ok(FlowResult { end: z, jacobian: jacobian.then_some(transition), samples, crossings })
    }
}

/// The root inside [a, b] of the cubic Hermite interpolant of (f, f') at a and b, where f
/// changes sign: safeguarded Newton on the cubic from the secant's root (no evaluation of
/// the flow; a guess, which [`refine_root`] refines).
fn hermite_root(a: f64, fa: f64, dfa: f64, b: f64, fb: f64, dfb: f64) -> f64 {
    let h = b - a;
    let (ma, mb) = (h * dfa, h * dfb);
    let cubic = |s: f64| -> (f64, f64) {
        let (s2, s3) = (s * s, s * s * s);
        let value =
            (2.0 * s3 - 3.0 * s2 + 1.0) * fa + (s3 - 2.0 * s2 + s) * ma + (3.0 * s2 - 2.0 * s3) * fb + (s3 - s2) * mb;
        let slope = (6.0 * s2 - 6.0 * s) * fa
            + (3.0 * s2 - 4.0 * s + 1.0) * ma
            + (6.0 * s - 6.0 * s2) * fb
            + (3.0 * s2 - 2.0 * s) * mb;
        (value, slope)
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut s = fa / (fa - fb);
    if !(s > 0.0 && s < 1.0) {
        s = 0.5;
    }
    for _ in 0..8 {
        let (value, slope) = cubic(s);
        if (value > 0.0) == (fa > 0.0) {
            lo = s;
        } else {
            hi = s;
        }
        let next = s - value / slope;
        s = if next.is_finite() && next > lo && next < hi { next } else { 0.5 * (lo + hi) };
    }
    a + s * h
}

/// The root of the line through (a, fa) and (b, fb).
fn secant(a: f64, fa: f64, b: f64, fb: f64) -> f64 {
    a + fa * (b - a) / (fa - fb)
}

/// Safeguarded Newton on a bracket [a, b] where f changes sign; f returns (f, f', f'') (f''
/// NaN where it is not known). Converges to
/// machine precision; returns the point Newton converged to, or the end of the final bracket
/// on b's side of the root, starting from `guess` (the midpoint where it is not inside). A
/// Newton step that would leave the bracket, or that does not at least halve f as a
/// converging one does, is a bisection instead (Numerical Recipes' rtsafe):
/// near the root f has a floor of rounding (|f| ~ 1e-15 of one sign over a few ulps), on which
/// plain Newton creeps an ulp a step and never crosses (z = 40 with e(t): a crossing 0.007
/// early, d jumping by 0.02).
fn refine_root(f: impl Fn(f64) -> (f64, f64, f64), mut a: f64, mut fa: f64, mut b: f64, guess: f64) -> f64 {
    // Newton from the secant's root of the bracket's ends: where the step was short (it
    // mostly is) that is within a few per cent of the root, two evaluations from it.
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    let mut x = if guess > lo && guess < hi { guess } else { 0.5 * (a + b) };
    let (mut step, mut last_step) = ((b - a).abs(), (b - a).abs());
    let (mut fx, mut dfx, mut ddfx) = f(x);
    for _ in 0..200 {
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == (fa > 0.0) {
            a = x;
            fa = fx;
        } else {
            b = x;
        }
        let width = (b - a).abs();
        if width <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) + 1e-300 {
            return b;
        }
        let newton = x - fx / dfx;
        let converging = (2.0 * fx).abs() <= (last_step * dfx).abs();
        if converging && (newton - x).abs() <= 4.0 * f64::EPSILON * x.abs() + 1e-300 {
            // Newton's step is below the rounding of x, which is a bracket's end: the root
            // (tested before the bracket, which a step shorter than an ulp cannot enter).
            return x;
        }
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let inside = newton.is_finite() && newton > lo && newton < hi;
        if !inside || !converging {
            last_step = step;
            step = 0.5 * width;
            x = 0.5 * (a + b);
        } else {
            last_step = step;
            step = (newton - x).abs();
            x = newton;
            // What this step leaves of the error, (f'' / 2 f') step^2: below the rounding of
            // x, the step has reached the root and no evaluation is needed to say so.
            let left_over = (ddfx / (2.0 * dfx)).abs() * step * step;
            if step <= 4.0 * f64::EPSILON * x.abs() + 1e-300 || left_over <= f64::EPSILON * x.abs() {
                return x;
            }
        }
        (fx, dfx, ddfx) = f(x);
    }
    b
}
