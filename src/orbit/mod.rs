//! The periodic-orbit core, for a state of any dimension ([`Space`]): Newton shooting on the
//! period map P^n(z) = z with its monodromy, the minimal period of a fixed point, and its
//! Floquet multipliers. One gear pair runs it on two numbers, a gear train on 2n; [`linear`]
//! is the closed-form flow of a linear system of any size (the core's test against closed
//! forms), and [`piecewise`] the exact flow of one with clearances, made of those pieces.

pub mod integrated;
pub mod linear;
pub mod piecewise;

use crate::error::Result;
use crate::flow::Flow;
use crate::space::Space;

/// The knobs of Newton shooting on P^n(z) = z.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSettings {
    /// The residual |P^n(z) - z| accepted, relative to 1 + |z| (both in the scale's units).
    pub tolerance: f64,
    /// Iterations at most.
    pub iterations: usize,
    /// The largest step, relative to 1 + |z|: the period map is only piecewise smooth.
    pub step_limit: f64,
    /// Only a stable orbit is wanted, and only one Newton nears quickly (a search from many
    /// starts): it stops once the residual is below 1e-3 of 1 + |z| (near enough that the
    /// monodromy is the orbit's) with a multiplier outside the unit circle by more than 1e-3,
    /// or where three iterations have not halved the residual.
    pub stable_only: bool,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings { tolerance: 1e-11, iterations: 25, step_limit: 0.5, stable_only: false }
    }
}

/// A fixed point of P^n found by [`newton`].
#[derive(Debug, Clone)]
pub struct FixedPoint<S: Space> {
    /// The fixed point z = P^n(z), at t = 0.
    pub state: S,
    /// dP^n/dz at the fixed point.
    pub monodromy: S::Matrix,
    /// The residual at the start, |P^n(z0) - z0| in the scale's units: how far z0 was from
    /// closing.
    pub first_residual: f64,
    /// The Newton iterations taken.
    pub iterations: usize,
}

/// What [`newton`] gives: the fixed point, or the start's own residual where it failed.
pub type Shot<S> = std::result::Result<FixedPoint<S>, f64>;

/// Newton on P^n(z) = z over `span` (n excitation periods) with the exact monodromy, from z,
/// every size measured in units of `scale` (entry by entry: the problem's own scale, so the
/// model scaled in displacement and force converges alike). A step that makes the residual
/// worse is halved (up to four times) before it is taken: near a grazing the map has kinks,
/// and a full step can leave the basin of the orbit.
pub fn newton<S: Space>(flow: &dyn Flow<S>, span: f64, mut z: S, scale: &S, settings: &NewtonSettings) -> Shot<S> {
    let residual_at = |z: &S| -> Option<(S, S::Matrix, f64)> {
        let (end, m) = flow.transition(0.0, z.clone(), span).ok()?;
        let r = end.minus(z);
        let norm = r.norm_in(scale);
        norm.is_finite().then_some((r, m, norm))
    };
    let Some((mut r, mut m, mut norm)) = residual_at(&z) else { return Err(f64::INFINITY) };
    let first_residual = norm;
    for iteration in 0..=settings.iterations {
        let size = 1.0 + z.norm_in(scale);
        if norm <= settings.tolerance * size {
            return Ok(FixedPoint { state: z, monodromy: m, first_residual, iterations: iteration });
        }
        if iteration == settings.iterations {
            break;
        }
        if settings.stable_only {
            let unstable = norm <= 1e-3 * size && S::spectral_radius(&m) > 1.0 + 1e-3;
            if unstable || (iteration == 3 && norm > 0.5 * first_residual) {
                break;
            }
        }
        // (M - I) dz = -r
        let Some(dz) = S::solve_shifted(&m, &r.scaled(-1.0)) else { break };
        let step = dz.norm_in(scale);
        let limit = settings.step_limit * size;
        let mut lambda = if step > limit { limit / step } else { 1.0 };
        let mut taken = None;
        for _ in 0..5 {
            let trial = z.plus_scaled(lambda, &dz);
            if let Some((tr, tm, tn)) = residual_at(&trial) {
                if tn < norm || taken.is_none() && tn < 2.0 * norm {
                    let better = tn < norm;
                    taken = Some((trial, tr, tm, tn));
                    if better {
                        break;
                    }
                }
            }
            lambda *= 0.5;
        }
        let Some((trial, tr, tm, tn)) = taken else { break };
        (z, r, m, norm) = (trial, tr, tm, tn);
    }
    Err(first_residual)
}

/// The smallest divisor p of n (`multiple`) with P^p(z) = z (within `gap` relative to 1 + |z|
/// in units of `scale`), and the monodromy over p periods; (n, monodromy) where none repeats
/// sooner.
pub fn minimal_period<S: Space>(
    flow: &dyn Flow<S>,
    period: f64,
    z: &S,
    multiple: u32,
    monodromy: S::Matrix,
    gap: f64,
    scale: &S,
) -> Result<(u32, S::Matrix)> {
    let size = 1.0 + z.norm_in(scale);
    for p in (1..multiple).filter(|p| multiple.is_multiple_of(*p)) {
        let (end, m) = flow.transition(0.0, z.clone(), period * p as f64)?;
        if end.minus(z).norm_in(scale) < gap * size {
            return Ok((p, m));
        }
    }
    Ok((multiple, monodromy))
}

/// Refuses a run of a flow on states of `dimension` numbers that means nothing: an interval not
/// finite or descending, a state of another size or not finite, a sample time outside the run.
pub fn check_run<S: Space>(t0: f64, z0: &S, t1: f64, times: &[f64], dimension: usize) -> Result<()> {
    if !(t0.is_finite() && t1.is_finite() && t1 >= t0) || z0.dimension() != dimension || !z0.is_finite() {
        return Err(crate::error::Error::Solver(format!(
            "bad interval [{t0}, {t1}] or a state of {} numbers where the flow takes {dimension}",
            z0.dimension()
        )));
    }
    if let Some(t) = times.iter().find(|t| !(**t >= t0 && **t <= t1)) {
        return Err(crate::error::Error::Solver(format!("sample time {t} outside the run [{t0}, {t1}]")));
    }
    Ok(())
}
