//! The exact check of a train's answer from another flow (integration): its own state z0 at
//! t = 0 run through the exact period map over its own period (the closure), Newton shooting
//! from z0 to the exact orbit next to it, and the distance between the two in each clearance's
//! amplitude, mean and whole waveform u_j(t). The verdict is `orbit` only where an exact orbit
//! lies within the tolerance in every part of every clearance; the stability is that orbit's.
//! The gear pair's check ([`crate::periodic::check`]) on the 2n-dimensional state.

use super::steady::{measure, TrainState, TrainSteady, TrainSystem};
use super::Train;
use crate::control::Control;
use crate::error::Result;
use crate::orbit::{minimal_period, newton, NewtonSettings};
use crate::periodic::CheckSettings;
use crate::solution::{Distance, Stability, Verdict};
use crate::space::Space;
use serde::Serialize;

/// Samples an excitation period of the waveform distance.
const SAMPLES: usize = 128;

/// The exact orbit next to an answer.
#[derive(Debug, Clone, Serialize)]
pub struct TrainNearest {
    /// Its minimal period in excitation periods.
    pub period: u32,
    /// Its state (q, q') at t = 0.
    pub state: Vec<f64>,
    /// Its stability from its multipliers.
    pub stability: Stability,
    /// Its 2n Floquet multipliers as [re, im].
    pub floquet_multipliers: Vec<[f64; 2]>,
    /// Each clearance's amplitude of u_j on it.
    pub amplitudes: Vec<f64>,
    /// Each clearance's mean of u_j on it.
    pub means: Vec<f64>,
}

/// A train's answer checked against the exact flow.
#[derive(Debug, Clone, Serialize)]
pub struct TrainCheck {
    /// What the exact flow says of the answer: `orbit`, `none` or `aperiodic` (no period to
    /// check).
    pub verdict: Verdict,
    /// |P(z0) - z0| of the exact period map over the answer's period from its state, in the
    /// train's units relative to 1 + |z0|; None for an answer with no period.
    pub closure: Option<f64>,
    /// The exact orbit Newton found from z0.
    pub nearest: Option<TrainNearest>,
    /// How far the answer is from it, clearance by clearance, each relative to that
    /// clearance's amplitude on the exact orbit.
    pub distance: Option<Vec<Distance>>,
    /// The flow the check ran: `exact`.
    pub flow: &'static str,
    /// Why the verdict is `none`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// u_j of the exact motion from z over n periods at SAMPLES a period, each clearance's in turn.
fn waveforms(system: &TrainSystem, z: &TrainState, periods: u32) -> Result<Vec<Vec<f64>>> {
    let span = system.train.period() * periods as f64;
    let count = SAMPLES * periods as usize;
    let times: Vec<f64> = (0..count).map(|i| span * i as f64 / count as f64).collect();
    let states = system.flow.run(0.0, z.clone(), span, &times, false)?.samples;
    Ok((0..system.train.clearances.len()).map(|j| states.iter().map(|s| system.train.gap(j, s).0).collect()).collect())
}

/// Checks `answer` (a steady state of `train` from another flow) against the exact flow.
pub fn check(train: &Train, answer: &TrainSteady, settings: &CheckSettings, control: &Control) -> Result<TrainCheck> {
    check_waveform(train, answer, None, settings, control)
}

/// [`check`], the answer's own waveform u_j(t) given by `own` (clearance j, time t) where it
/// has one (a Fourier series); else the exact flow's motion from its state stands for it.
pub(crate) fn check_waveform(
    train: &Train,
    answer: &TrainSteady,
    own: Option<&dyn Fn(usize, f64) -> f64>,
    settings: &CheckSettings,
    control: &Control,
) -> Result<TrainCheck> {
    control.check()?;
    settings.validate()?;
    let aperiodic = || TrainCheck {
        verdict: Verdict::Aperiodic,
        closure: None,
        nearest: None,
        distance: None,
        flow: "exact",
        reason: None,
    };
    let Some(n) = answer.period else { return Ok(aperiodic()) };
    train.check_run(train.period() * (2 * n) as f64, "the exact check")?;
    let system = TrainSystem::new(train)?;
    let z0 = TrainState::from_column_slice(&answer.final_state);
    let units = train.units();
    let span = train.period() * n as f64;
    let shot = newton(&*system.flow, span, z0.clone(), &units, &NewtonSettings::default());
    let size = 1.0 + z0.norm_in(&units);
    let closure = match &shot {
        Ok(f) => f.first_residual,
        Err(r) => *r,
    } / size;
    let none = |reason: String, nearest: Option<TrainNearest>, distance: Option<Vec<Distance>>| TrainCheck {
        verdict: Verdict::None,
        closure: Some(closure),
        nearest,
        distance,
        flow: "exact",
        reason: Some(reason),
    };
    let Ok(fixed) = shot else {
        return Ok(none(
            format!("Newton shooting on the exact period map from the answer's state found no orbit (closure {closure:.3e})"),
            None,
            None,
        ));
    };
    let (p, monodromy) = minimal_period(&*system.flow, train.period(), &fixed.state, n, fixed.monodromy, 1e-8, &units)?;
    let orbit = measure(&system, &fixed.state, p)?;
    let radius = TrainState::spectral_radius(&monodromy);
    let nearest = TrainNearest {
        period: p,
        state: fixed.state.iter().copied().collect(),
        stability: Stability::of(radius, train.undamped()),
        floquet_multipliers: TrainState::eigenvalues(&monodromy),
        amplitudes: orbit.clearances.iter().map(|c| c.amplitude).collect(),
        means: orbit.clearances.iter().map(|c| c.mean).collect(),
    };
    // The answer's waveform is the motion the exact flow makes from its state over its n
    // periods (a time-domain answer is a state), compared with the orbit's at the same times.
    let mine = match own {
        Some(u) => {
            let count = SAMPLES * n as usize;
            let times: Vec<f64> = (0..count).map(|i| span * i as f64 / count as f64).collect();
            (0..train.clearances.len()).map(|j| times.iter().map(|&t| u(j, t)).collect()).collect()
        }
        None => waveforms(&system, &z0, n)?,
    };
    let theirs = waveforms(&system, &fixed.state, n)?;
    let floor = 1e-6 * train.displacement_scale();
    let distance: Vec<Distance> = (0..train.clearances.len())
        .map(|j| {
            let (own, exact) = (&answer.clearances[j], &orbit.clearances[j]);
            let unit = exact.amplitude.abs().max(floor);
            let worst = mine[j].iter().zip(&theirs[j]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            Distance {
                amplitude: (own.amplitude - exact.amplitude).abs() / unit,
                mean: (own.mean - exact.mean).abs() / unit,
                waveform: worst / unit,
            }
        })
        .collect();
    let (worst_j, worst) =
        distance
            .iter()
            .map(Distance::largest)
            .enumerate()
            .fold((0, 0.0f64), |(i, w), (j, d)| if d > w { (j, d) } else { (i, w) });
    if worst > settings.tolerance {
        let reason = format!(
            "clearance {}'s motion differs from the nearest exact orbit's (amplitude {}, mean {}) by {} of that amplitude (tolerance {})",
            worst_j + 1,
            crate::error::number(nearest.amplitudes[worst_j]),
            crate::error::number(nearest.means[worst_j]),
            crate::error::number(worst),
            crate::error::number(settings.tolerance)
        );
        return Ok(none(reason, Some(nearest), Some(distance)));
    }
    Ok(TrainCheck {
        verdict: Verdict::Orbit,
        closure: Some(closure),
        nearest: Some(nearest),
        distance: Some(distance),
        flow: "exact",
        reason: None,
    })
}
