//! What a map shows in each cell: the measures of a steady state, as numbers for colouring
//! and columns.

use crate::error::{Error, Result};
use crate::rattle::Regime;
use crate::response::SweepPoint;
use crate::solution::Stability;

/// A quantity a map shows in each cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// Half the peak-to-peak displacement, (max - min) / 2.
    Amplitude,
    /// The largest displacement d.
    Max,
    /// The smallest displacement d.
    Min,
    /// The mean displacement d.
    Mean,
    /// The RMS of d - mean.
    Rms,
    /// The amplitude of the line at w.
    H1,
    /// The amplitude of the line at 2 w.
    H2,
    /// The amplitude of the line at 3 w.
    H3,
    /// The response period in excitation periods.
    Period,
    /// Stable (1) or not (0).
    Stable,
    /// Stable, neutral or unstable, by [`stability_code`].
    Stability,
    /// The largest Lyapunov exponent.
    Lyapunov,
    /// Drive-side impacts per excitation period.
    ImpactsDrive,
    /// Back-side impacts per excitation period.
    ImpactsBack,
    /// The fraction of time inside the clearance.
    ClearanceFraction,
    /// The largest impact velocity |u'|.
    ImpactVelocityMax,
    /// The rattle regime, by [`regime_code`].
    Regime,
    /// (u_max - u_min) / 2 of u = d - e(t), where e is not zero.
    UAmplitude,
    /// The largest u = d - e(t), where e is not zero.
    UMax,
    /// The smallest u = d - e(t), where e is not zero.
    UMin,
}

impl Measure {
    /// What a map shows unless told otherwise.
    pub const DEFAULT: [Measure; 3] = [Measure::Amplitude, Measure::Period, Measure::Regime];

    /// Every measure, in the order of a sweep's columns.
    pub const ALL: [Measure; 20] = [
        Measure::Amplitude,
        Measure::Max,
        Measure::Min,
        Measure::Mean,
        Measure::Rms,
        Measure::H1,
        Measure::H2,
        Measure::H3,
        Measure::Period,
        Measure::Stable,
        Measure::Stability,
        Measure::Lyapunov,
        Measure::ImpactsDrive,
        Measure::ImpactsBack,
        Measure::ClearanceFraction,
        Measure::ImpactVelocityMax,
        Measure::Regime,
        Measure::UAmplitude,
        Measure::UMax,
        Measure::UMin,
    ];

    /// The column name, as in a sweep's CSV.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Amplitude => "amplitude",
            Measure::Max => "max",
            Measure::Min => "min",
            Measure::Mean => "mean",
            Measure::Rms => "rms",
            Measure::H1 => "h1",
            Measure::H2 => "h2",
            Measure::H3 => "h3",
            Measure::Period => "period",
            Measure::Stable => "stable",
            Measure::Stability => "stability",
            Measure::Lyapunov => "lyapunov",
            Measure::ImpactsDrive => "impacts_drive",
            Measure::ImpactsBack => "impacts_back",
            Measure::ClearanceFraction => "clearance_fraction",
            Measure::ImpactVelocityMax => "impact_velocity_max",
            Measure::Regime => "regime",
            Measure::UAmplitude => "u_amplitude",
            Measure::UMax => "u_max",
            Measure::UMin => "u_min",
        }
    }

    /// A measure by its column name.
    pub fn parse(name: &str) -> Result<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name.trim()).ok_or_else(|| {
            let names: Vec<&str> = Measure::ALL.iter().map(|m| m.name()).collect();
            Error::Input(format!("unknown measure `{name}`; valid: {}", names.join(", ")))
        })
    }

    /// The measure as a number, for colouring: period in excitation periods, stable 1 or 0,
    /// stability and regime by [`stability_code`] and [`regime_code`]; None where unknown or
    /// not a number (the measures of an unbounded response).
    pub fn value(self, p: &SweepPoint) -> Option<f64> {
        let r = &p.rattle;
        Some(match self {
            Measure::Amplitude => p.amplitude,
            Measure::Max => p.max,
            Measure::Min => p.min,
            Measure::Mean => p.mean,
            Measure::Rms => p.rms,
            Measure::H1 => p.h1,
            Measure::H2 => p.h2,
            Measure::H3 => p.h3,
            Measure::Period => p.period? as f64,
            Measure::Stable => f64::from(u8::from(p.stable?)),
            Measure::Stability => stability_code(p.stability?),
            Measure::Lyapunov => p.lyapunov_exponent?,
            Measure::ImpactsDrive => r.impacts_drive,
            Measure::ImpactsBack => r.impacts_back,
            Measure::ClearanceFraction => r.clearance_fraction,
            Measure::ImpactVelocityMax => r.impact_velocity_max,
            Measure::Regime => regime_code(r.regime),
            Measure::UAmplitude => r.u_amplitude?,
            Measure::UMax => r.u_max?,
            Measure::UMin => r.u_min?,
        })
        .filter(|v| v.is_finite())
    }

    /// True for the measures that take a few words rather than a scale of numbers.
    pub fn is_categorical(self) -> bool {
        matches!(self, Measure::Stable | Measure::Stability | Measure::Regime)
    }
}

/// no_impact 0, single_sided 1, double_sided 2, unbounded 3.
pub fn regime_code(regime: Regime) -> f64 {
    match regime {
        Regime::NoImpact => 0.0,
        Regime::SingleSided => 1.0,
        Regime::DoubleSided => 2.0,
        Regime::Unbounded => 3.0,
    }
}

/// stable 0, neutral 1, unstable 2.
pub fn stability_code(stability: Stability) -> f64 {
    match stability {
        Stability::Stable => 0.0,
        Stability::Neutral => 1.0,
        Stability::Unstable => 2.0,
    }
}
