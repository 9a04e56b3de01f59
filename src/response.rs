//! Frequency responses: the request (range, points, directions), the rows, the curves they
//! belong to, and the bifurcations a method located.

use crate::error::{Error, Result};
use crate::format::csv_number;
use crate::fourier::Series;
use crate::model::{Model, State};
use crate::rattle::Rattle;
use crate::solution::{ExactCheck, Stability, SteadyState, Verdict};
use serde::{Deserialize, Serialize};

/// The direction of a sweep: each step starts from the state the previous one ended in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Increasing frequency.
    Up,
    /// Decreasing frequency.
    Down,
}

impl Direction {
    /// The word in JSON and CSV: `up` or `down`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// Which sweeps to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Directions {
    /// A sweep up in frequency.
    Up,
    /// A sweep down in frequency.
    Down,
    /// A sweep up, then one down.
    Both,
}

impl Directions {
    /// The sweeps in the order they are reported.
    pub fn list(self) -> &'static [Direction] {
        match self {
            Directions::Up => &[Direction::Up],
            Directions::Down => &[Direction::Down],
            Directions::Both => &[Direction::Up, Direction::Down],
        }
    }

    /// Each sweep's rows by `one_way`, in the order they are reported: both at once where both
    /// are asked (each continues its own previous state, so they are independent).
    pub fn each<T: Send>(self, one_way: impl Fn(Direction) -> Result<Vec<T>> + Sync) -> Result<Vec<T>> {
        match self {
            Directions::Both => {
                let (up, down) = rayon::join(|| one_way(Direction::Up), || one_way(Direction::Down));
                let mut all = up?;
                all.extend(down?);
                Ok(all)
            }
            one => one_way(one.list()[0]),
        }
    }
}

impl std::str::FromStr for Directions {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "up" => Ok(Directions::Up),
            "down" => Ok(Directions::Down),
            "both" => Ok(Directions::Both),
            other => Err(Error::Input(format!("unknown direction `{other}`; valid: up, down, both"))),
        }
    }
}

/// The curve a row of a frequency response belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Curve {
    /// A sweep (time-domain methods, Ritz).
    Sweep(Direction),
    /// A continuation branch (harmonic balance), in arc-length order.
    Branch,
    /// A closed-form branch in phase with the force (perturbation, A > 0).
    InPhase,
    /// A closed-form branch out of phase with the force (perturbation, A < 0).
    OutOfPhase,
}

impl Curve {
    /// The curve of a sweep up.
    pub const UP: Curve = Curve::Sweep(Direction::Up);
    /// The curve of a sweep down.
    pub const DOWN: Curve = Curve::Sweep(Direction::Down);

    /// The word in CSV rows and JSON (`direction`): up, down, branch, in_phase, out_of_phase.
    pub fn as_str(self) -> &'static str {
        match self {
            Curve::Sweep(Direction::Up) => "up",
            Curve::Sweep(Direction::Down) => "down",
            Curve::Branch => "branch",
            Curve::InPhase => "in_phase",
            Curve::OutOfPhase => "out_of_phase",
        }
    }
}

fn serialize_curve<S: serde::Serializer>(curve: &Curve, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(curve.as_str())
}

fn deserialize_curve<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Curve, D::Error> {
    let word = String::deserialize(d)?;
    [Curve::UP, Curve::DOWN, Curve::Branch, Curve::InPhase, Curve::OutOfPhase]
        .into_iter()
        .find(|c| c.as_str() == word)
        .ok_or_else(|| serde::de::Error::custom(format!("unknown direction `{word}`")))
}

/// A sweep over [from, to] with `points` frequencies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepRequest {
    /// The first frequency w, in rad/s.
    pub from: f64,
    /// The last frequency w, in rad/s.
    pub to: f64,
    /// The number of frequencies, ends included.
    pub points: usize,
    /// Which sweeps to run.
    pub directions: Directions,
}

impl SweepRequest {
    /// Fails unless both ends are positive and finite and the points from 1 to 1000000.
    pub fn validate(&self) -> Result<()> {
        use crate::model::{MAX_RATE, MIN_RATE};
        let rates = MIN_RATE..=MAX_RATE;
        if !(rates.contains(&self.from) && rates.contains(&self.to)) {
            return Err(Error::Input(format!(
                "sweep range {:?}..{:?}: each end a frequency w from {MIN_RATE:e} to {MAX_RATE:e}",
                self.from, self.to
            )));
        }
        if self.points < 1 || self.points > 1_000_000 {
            return Err(Error::Input(format!("sweep points {} must be from 1 to 1000000", self.points)));
        }
        let ordered = if self.points == 1 { self.from <= self.to } else { self.from < self.to };
        if !ordered {
            return Err(Error::Input(format!(
                "sweep range {:?}..{:?}: from must be below to (equal for one point); the direction is its own setting (down, both)",
                self.from, self.to
            )));
        }
        Ok(())
    }

    /// The frequencies in increasing order.
    pub fn grid(&self) -> Vec<f64> {
        let (lo, hi) = (self.from.min(self.to), self.from.max(self.to));
        if self.points == 1 {
            return vec![lo];
        }
        (0..self.points).map(|i| lo + (hi - lo) * i as f64 / (self.points - 1) as f64).collect()
    }
}

/// One row of a frequency response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The excitation frequency w, in rad/s.
    pub omega: f64,
    /// The curve of the row, written `direction` in CSV and JSON.
    #[serde(rename = "direction", serialize_with = "serialize_curve", deserialize_with = "deserialize_curve")]
    pub curve: Curve,
    /// The amplitude (max - min) / 2 of d.
    pub amplitude: f64,
    /// The largest displacement d.
    pub max: f64,
    /// The smallest displacement d.
    pub min: f64,
    /// The mean displacement d.
    pub mean: f64,
    /// The RMS of d - mean.
    pub rms: f64,
    /// The amplitude of the line at w.
    pub h1: f64,
    /// The amplitude of the line at 2 w.
    pub h2: f64,
    /// The amplitude of the line at 3 w.
    pub h3: f64,
    /// The response period in excitation periods, or None (quasi-periodic, chaotic, not found).
    pub period: Option<u32>,
    /// As in [`SteadyState::stable`]: None where unknown or neutral.
    pub stable: Option<bool>,
    /// Stable, neutral or unstable, where the method knows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stability: Option<Stability>,
    /// The largest Lyapunov exponent (1/s) where the method measured it: from the Floquet
    /// multipliers of a periodic orbit, from the flow of an aperiodic one.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(alias = "lyapunov")]
    pub lyapunov_exponent: Option<f64>,
    /// The rattle measures.
    #[serde(flatten)]
    pub rattle: Rattle,
    /// The state (d, d') on the answer at t = 0: where its orbit is checked from, and where a
    /// run of the exact flow starts to reproduce it.
    pub state: State,
    /// The answer checked against the exact flow (None only before the check ran).
    pub exact_check: Option<ExactCheck>,
    /// Ritz's residual J of the row, and whether its minimiser converged (Ritz rows only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_j: Option<f64>,
    /// Whether Ritz's minimiser converged (Ritz rows only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub converged: Option<bool>,
    /// The answer's series until the exact check has held its waveform against the orbit
    /// (then dropped: a long response does not keep one per row).
    #[serde(skip)]
    pub waveform: Option<Series>,
}

/// The intervals of an even time grid over `periods` excitation periods at `samples_per_period`
/// samples each: rounded up to cover the span, one at least. The grid is [`even_time`]'s.
pub fn time_intervals(periods: f64, samples_per_period: usize) -> f64 {
    (periods * samples_per_period as f64).ceil().max(1.0)
}

/// The time of sample `i` of an even grid of `intervals` steps from 0 to `t_end`: the last is
/// `t_end` itself.
pub fn even_time(t_end: f64, intervals: usize, i: usize) -> f64 {
    t_end * i as f64 / intervals as f64
}

/// The columns of a frequency response's CSV rows, in order ([`SweepPoint::csv_fields`]).
pub const SWEEP_COLUMNS: [&str; 28] = [
    "omega",
    "direction",
    "amplitude",
    "max",
    "min",
    "mean",
    "rms",
    "h1",
    "h2",
    "h3",
    "period",
    "stable",
    "stability",
    "impacts_drive",
    "impacts_back",
    "clearance_fraction",
    "impact_velocity_max",
    "regime",
    "closure",
    "verdict",
    "distance",
    "d0",
    "v0",
    "residual_j",
    "converged",
    "u_amplitude",
    "u_max",
    "u_min",
];

impl SweepPoint {
    /// The row's values under [`SWEEP_COLUMNS`]: numbers in their shortest round-trip form,
    /// empty where a value does not exist (no period, no stability, no check, not Ritz).
    pub fn csv_fields(&self) -> [String; 28] {
        let opt = |x: Option<String>| x.unwrap_or_default();
        let r = &self.rattle;
        let check = self.exact_check.as_ref();
        [
            csv_number(self.omega),
            self.curve.as_str().into(),
            csv_number(self.amplitude),
            csv_number(self.max),
            csv_number(self.min),
            csv_number(self.mean),
            csv_number(self.rms),
            csv_number(self.h1),
            csv_number(self.h2),
            csv_number(self.h3),
            opt(self.period.map(|x| x.to_string())),
            opt(self.stable.map(|x| x.to_string())),
            opt(self.stability.map(|x| x.as_str().into())),
            csv_number(r.impacts_drive),
            csv_number(r.impacts_back),
            csv_number(r.clearance_fraction),
            csv_number(r.impact_velocity_max),
            r.regime.as_str().into(),
            opt(check.and_then(|c| c.closure).map(csv_number)),
            opt(check.map(|c| c.verdict.as_str().into())),
            opt(check.and_then(|c| c.distance).map(|d| csv_number(d.largest()))),
            csv_number(self.state[0]),
            csv_number(self.state[1]),
            opt(self.residual_j.map(csv_number)),
            opt(self.converged.map(|x| x.to_string())),
            opt(r.u_amplitude.map(csv_number)),
            opt(r.u_max.map(csv_number)),
            opt(r.u_min.map(csv_number)),
        ]
    }

    /// The verdict of the row's exact check, where it ran.
    pub fn verdict(&self) -> Option<Verdict> {
        self.exact_check.as_ref().map(|c| c.verdict)
    }

    /// False for a row the exact check found no orbit near: never drawn or joined as a curve.
    pub fn is_orbit_or_unchecked(&self) -> bool {
        self.verdict() != Some(Verdict::None)
    }

    /// The row of a steady state on `curve`.
    pub fn from_steady(state: &SteadyState, curve: Curve) -> Self {
        let h = |k: usize| state.harmonics.get(k).map_or(0.0, |l| l.amplitude);
        SweepPoint {
            omega: state.omega,
            curve,
            amplitude: state.amplitude,
            max: state.max,
            min: state.min,
            mean: state.mean,
            rms: state.rms,
            h1: h(0),
            h2: h(1),
            h3: h(2),
            period: state.period,
            stable: state.stable,
            stability: state.stability,
            lyapunov_exponent: state.lyapunov_exponent,
            rattle: state.rattle,
            state: state.final_state,
            exact_check: state.exact_check.clone(),
            residual_j: state.details.get("residual_j").and_then(|v| v.as_f64()),
            converged: state.details.get("converged").and_then(|v| v.as_bool()),
            // A steady state comes checked; an unchecked one keeps its series for the check.
            waveform: if state.exact_check.is_some() { None } else { state.series.clone() },
        }
    }

    /// The row of a response that grows without bound ([`crate::Error::Unbounded`]): regime
    /// `unbounded`, no period, no stability, every measure not a number (empty in CSV, null
    /// in JSON), and the growth rate as the Lyapunov exponent where a stage's multiplier gives
    /// it.
    pub fn unbounded(model: &Model, curve: Curve) -> Self {
        let lyapunov = crate::growth::stage_multiplier(model).filter(|m| m.modulus > 1.0).map(|m| m.exponent(model));
        let nan = f64::NAN;
        SweepPoint {
            omega: model.omega,
            curve,
            amplitude: nan,
            max: nan,
            min: nan,
            mean: nan,
            rms: nan,
            h1: nan,
            h2: nan,
            h3: nan,
            period: None,
            stable: None,
            stability: None,
            lyapunov_exponent: lyapunov,
            rattle: Rattle {
                impacts_drive: nan,
                impacts_back: nan,
                clearance_fraction: nan,
                impact_velocity_max: nan,
                regime: crate::rattle::Regime::Unbounded,
                ..Rattle::default()
            },
            state: [nan, nan],
            exact_check: None,
            residual_j: None,
            converged: None,
            waveform: None,
        }
    }

    /// True for the row of an unbounded response.
    pub fn is_unbounded(&self) -> bool {
        self.rattle.regime == crate::rattle::Regime::Unbounded
    }

    /// A row straight from a series whose base is w / `nu` (no sampling window); the rattle
    /// measures from 256 samples of its period.
    pub fn from_series(
        model: &Model,
        series: &Series,
        omega: f64,
        curve: Curve,
        nu: u32,
        stability: Option<Stability>,
    ) -> Self {
        let (max, min) = series.extrema();
        let here = Model { omega, ..model.clone() };
        let (samples, dt) = series.samples(256);
        let rattle = crate::rattle::measure(&here, &samples, dt, nu);
        let line = |k: u32| {
            let (s, c) = series.coefficients(k * nu);
            s.hypot(c)
        };
        let rms = (series.sine.iter().chain(&series.cosine).map(|x| x * x).sum::<f64>() / 2.0).sqrt();
        SweepPoint {
            omega,
            curve,
            amplitude: 0.5 * (max - min),
            max,
            min,
            mean: series.mean,
            rms,
            h1: line(1),
            h2: line(2),
            h3: line(3),
            period: Some(nu),
            stable: stability.and_then(Stability::as_stable),
            stability,
            lyapunov_exponent: None,
            rattle,
            state: series.state(0.0),
            exact_check: None,
            residual_j: None,
            converged: None,
            waveform: Some(series.clone()),
        }
    }
}

/// The kind of a bifurcation a method located on a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationKind {
    /// A Floquet multiplier crosses +1: a turning point of the branch (a jump of a sweep).
    Fold,
    /// A Floquet multiplier crosses -1: a period-2 branch starts.
    PeriodDoubling,
}

impl BifurcationKind {
    /// The word in JSON and CSV: `fold` or `period_doubling`.
    pub fn as_str(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period_doubling",
        }
    }
}

/// A bifurcation a method located: where, and its kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bifurcation {
    /// Fold or period doubling.
    pub kind: BifurcationKind,
    /// The frequency w, in rad/s.
    pub omega: f64,
    /// The amplitude (max - min) / 2 of d there.
    pub amplitude: f64,
}

/// A frequency response: the rows, and the bifurcations a method located.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FrequencyResponse {
    /// The rows, in the order computed.
    pub points: Vec<SweepPoint>,
    /// The bifurcations located.
    pub bifurcations: Vec<Bifurcation>,
}

/// A frequency where a response changes character: a fold or a period doubling a method
/// located, or a jump between neighbouring points of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Landmark {
    /// The frequency w, in rad/s.
    pub omega: f64,
    /// What happens there.
    pub kind: LandmarkKind,
}

/// What a [`Landmark`] marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LandmarkKind {
    /// A fold a method located.
    Fold,
    /// A period doubling a method located.
    PeriodDoubling,
    /// A sweep's amplitude changes by more than [`JUMP_RATIO`] between two neighbouring
    /// frequencies, or (between periodic orbits) by [`JUMP_CONTRAST`] times its neighbouring
    /// steps: it jumped to another branch.
    Jump,
}

/// The amplitude ratio between neighbouring sweep points that counts as a jump.
pub const JUMP_RATIO: f64 = 1.5;
/// A step between periodic orbits this many times the larger of the steps beside it (and at
/// least [`JUMP_FLOOR`] of the larger amplitude) is a jump too: Table 1 with b = 1 falls from
/// A = 1.107 to 0.978 at its lower fold, a ratio of 1.13 with steps of 0.01 around it.
pub const JUMP_CONTRAST: f64 = 5.0;
/// The smallest relative step [`JUMP_CONTRAST`] takes for a jump.
pub const JUMP_FLOOR: f64 = 0.05;

/// The step between points k and k + 1 of a sweep is a jump (see [`LandmarkKind::Jump`]).
fn is_jump(curve: &[&SweepPoint], k: usize) -> bool {
    let amplitude = |i: usize| curve[i].amplitude.abs();
    let (a, b) = (amplitude(k), amplitude(k + 1));
    if a.max(b) > JUMP_RATIO * a.min(b) {
        return true;
    }
    // The contrast needs periodic orbits on both sides and a step beside it to compare with.
    let lo = k.saturating_sub(1);
    let hi = (k + 2).min(curve.len() - 1);
    if (lo..=hi).any(|i| curve[i].period.is_none() || !curve[i].is_orbit_or_unchecked()) || hi - lo < 2 {
        return false;
    }
    let step = (b - a).abs();
    let beside = (lo..hi).filter(|&i| i != k).map(|i| (amplitude(i + 1) - amplitude(i)).abs()).fold(0.0, f64::max);
    step >= JUMP_FLOOR * a.max(b) && step > JUMP_CONTRAST * beside
}

impl FrequencyResponse {
    /// Folds, period doublings and jumps, by frequency.
    pub fn landmarks(&self) -> Vec<Landmark> {
        let mut out: Vec<Landmark> = self
            .bifurcations
            .iter()
            .map(|b| Landmark {
                omega: b.omega,
                kind: match b.kind {
                    BifurcationKind::Fold => LandmarkKind::Fold,
                    BifurcationKind::PeriodDoubling => LandmarkKind::PeriodDoubling,
                },
            })
            .collect();
        for direction in [Curve::UP, Curve::DOWN] {
            let curve: Vec<&SweepPoint> = self.points.iter().filter(|p| p.curve == direction).collect();
            for k in 0..curve.len().saturating_sub(1) {
                if is_jump(&curve, k) {
                    out.push(Landmark { omega: 0.5 * (curve[k].omega + curve[k + 1].omega), kind: LandmarkKind::Jump });
                }
            }
        }
        out.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        out
    }
}

/// Points (w, amplitude) of a curve with one stability and period.
pub type Run = ((Option<bool>, Option<u32>), Vec<(f64, f64)>);

/// Consecutive points of one curve with the same stability and period, for drawing apart.
/// A change of stability starts at the previous run's last point, so a branch is unbroken;
/// a new period is a separate branch. Points the exact check found no orbit near are left
/// out and break the curve: they are never joined (see [`non_orbits`]).
pub fn stability_runs(points: &[&SweepPoint]) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    let mut broken = false;
    for p in points {
        if !p.is_orbit_or_unchecked() {
            broken = true;
            continue;
        }
        let key = (p.stable, p.period);
        match out.last_mut() {
            Some((k, run)) if *k == key && !broken => run.push((p.omega, p.amplitude)),
            last => {
                let joined = last.filter(|(k, _)| k.1 == p.period && !broken).and_then(|(_, r)| r.last().copied());
                let mut run: Vec<(f64, f64)> = joined.into_iter().collect();
                run.push((p.omega, p.amplitude));
                out.push((key, run));
            }
        }
        broken = false;
    }
    out
}

/// Consecutive points of one curve with no point between them that the exact check found no
/// orbit near: the pieces a sweep is drawn as.
pub fn orbit_segments<'a>(points: &[&'a SweepPoint]) -> Vec<Vec<&'a SweepPoint>> {
    points
        .split(|p| !p.is_orbit_or_unchecked() || p.is_unbounded())
        .filter(|s| !s.is_empty())
        .map(<[_]>::to_vec)
        .collect()
}

/// The points (w, amplitude) that the exact check found no orbit near: drawn as marks of
/// their own (`✗`), never as part of a curve.
pub fn non_orbits(points: &[SweepPoint]) -> Vec<(f64, f64)> {
    points.iter().filter(|p| !p.is_orbit_or_unchecked()).map(|p| (p.omega, p.amplitude)).collect()
}
