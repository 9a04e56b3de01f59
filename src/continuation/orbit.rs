//! One point of a continuation measured: the orbit sampled over its n periods, its rows as a
//! sweep's, its multipliers, and the local extrema of u = d - e(t) that tell where it stands
//! against each breakpoint of fs (how often it crosses it, how far it is from touching it).

use super::{Family, ParameterRange};
use crate::error::Result;
use crate::exact::ExactFlow;
use crate::flow::Flow;
use crate::linalg::{eigenvalues, spectral_radius, Mat2};
use crate::model::{Model, Restoring, State};
use crate::periodic::{measure_sampled, own_check};
use crate::response::{Curve, SweepPoint};
use serde::{Deserialize, Serialize};

/// One orbit of a branch: the parameter's value, the orbit's rows as a sweep gives them (its
/// state at t = 0 among them) and its Floquet multipliers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchRow {
    /// The continued parameter's value.
    pub parameter: f64,
    /// Which branch the row is on: 0 the one followed from the start, then each branch of
    /// twice the period followed from a doubling, in order.
    pub branch: usize,
    /// The orbit's measures as a sweep row.
    #[serde(flatten)]
    pub point: SweepPoint,
    /// The multipliers of the monodromy over the orbit's period, as [re, im].
    pub multipliers: [[f64; 2]; 2],
}

/// A local extremum of u on the orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Extremum {
    pub time: f64,
    pub u: f64,
    /// +1 for a maximum, -1 for a minimum.
    pub sign: f64,
}

/// u, u' and u'' at t on the flow from (t_lo, z_lo).
pub(crate) fn relative_motion(
    flow: &ExactFlow,
    model: &Model,
    fs: &Restoring,
    t_lo: f64,
    z_lo: State,
    t: f64,
) -> [f64; 3] {
    let z = if t == t_lo { z_lo } else { flow.run(t_lo, z_lo, t, &[], false).map(|r| r.end).unwrap_or(z_lo) };
    let [e, de, dde] = model.transmission_error_at(t);
    let acceleration = model.force(t)
        - model.damping_per_inertia() * z[1]
        - model.stiffness_per_inertia() * model.mesh_stiffness(t) * fs.value(z[0] - e);
    [z[0] - e, z[1] - de, acceleration - dde]
}

/// The local extrema of u over the sampled window (`states` every `dt` from t = 0, the window
/// periodic), each located where u' = 0 between its samples.
pub fn extrema(flow: &ExactFlow, model: &Model, states: &[State], dt: f64) -> Vec<Extremum> {
    let fs = model.restoring_function();
    let n = states.len();
    let rate = |i: usize| states[i % n][1] - model.transmission_error_at((i % n) as f64 * dt)[1];
    let mut out = Vec::new();
    for (i, &z0) in states.iter().enumerate() {
        let (a, b) = (rate(i), rate(i + 1));
        if !(a > 0.0 && b <= 0.0 || a < 0.0 && b >= 0.0) {
            continue;
        }
        let sign = if a > 0.0 { 1.0 } else { -1.0 };
        let t0 = i as f64 * dt;
        // Safeguarded Newton on u' over the bracket [t0, t0 + dt].
        let (mut lo, mut hi) = (t0, t0 + dt);
        let mut t = t0 + dt * a / (a - b);
        let mut m = relative_motion(flow, model, &fs, t0, z0, t);
        for _ in 0..40 {
            if sign * m[1] > 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let newton = t - m[1] / m[2];
            let next = if newton.is_finite() && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            let done = (next - t).abs() <= 1e-14 * (1.0 + t.abs()) || hi - lo <= 1e-14 * (1.0 + t.abs());
            t = next;
            m = relative_motion(flow, model, &fs, t0, z0, t);
            if done {
                break;
            }
        }
        out.push(Extremum { time: t, u: m[0], sign });
    }
    out
}

/// How often u crosses `knot` over the window: the consecutive extrema that straddle it.
pub fn crossings(extrema: &[Extremum], knot: f64) -> usize {
    let n = extrema.len();
    (0..n).filter(|&i| (extrema[i].u - knot) * (extrema[(i + 1) % n].u - knot) < 0.0).count()
}

/// The orbit of P^n from z at `values`, measured: its row, and the extrema of u.
pub fn measure(
    family: &Family,
    parameter: &ParameterRange,
    values: &[f64],
    z: State,
    monodromy: &Mat2,
    samples: usize,
) -> Result<(BranchRow, Vec<Extremum>)> {
    let (model, flow) = family.flow(values)?;
    let n = family.multiple;
    let span = family.span(&model);
    let (mut steady, image) = measure_sampled(&flow, &model, "exact", z, n, samples, Some(span))?;
    steady.period = Some(n);
    steady.set_monodromy(monodromy, model.damping == 0.0);
    let radius = spectral_radius(monodromy);
    steady.lyapunov_exponent = Some(radius.ln() / span);
    steady.exact_check = Some(own_check(&model, "exact", &steady, image, Some(monodromy)));
    let found = extrema(&flow, &model, &steady.orbit.states, steady.orbit.dt);
    let point = SweepPoint::from_steady(&steady, Curve::Branch);
    let value = values[family.keys.iter().position(|k| *k == parameter.key).unwrap_or(0)];
    Ok((BranchRow { parameter: value, branch: 0, point, multipliers: eigenvalues(monodromy) }, found))
}
