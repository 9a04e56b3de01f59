//! Stored results for tests: what the worker sent for a job, as JSON under
//! `src/tui/fixtures/`, replayed into an App so that snapshots run no solver. The library's
//! result types only serialize, so their fields are mirrored here (rounded to 7 digits).
//! `cargo test --release write_fixtures -- --ignored` writes them again.

use super::jobs::{self, MainResult, Msg, Payload};
use super::App;
use backlash::compare::{Comparison, Difference};
use backlash::rattle::{Rattle, Regime};
use backlash::response::{Bifurcation, BifurcationKind, Curve, Direction, FrequencyResponse, SweepPoint};
use backlash::solution::{Line, Orbit, Stability};
use backlash::spectrum::Spectrum;
use backlash::SteadyState;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Duration;

/// Seven significant digits: small files, and the view shows four.
fn r(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.6e}").parse().unwrap_or(x)
}

fn rs(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| r(*x)).collect()
}

fn states(v: &[[f64; 2]]) -> Vec<[f64; 2]> {
    v.iter().map(|s| [r(s[0]), r(s[1])]).collect()
}

#[derive(Serialize, Deserialize)]
struct LineF(f64, f64, f64, f64);

impl LineF {
    fn of(l: &Line) -> Self {
        LineF(r(l.order), r(l.frequency), r(l.amplitude), r(l.phase))
    }
    fn line(&self) -> Line {
        Line { order: self.0, frequency: self.1, amplitude: self.2, phase: self.3 }
    }
}

#[derive(Serialize, Deserialize)]
struct SteadyF {
    method: String,
    omega: f64,
    period: Option<u32>,
    max: f64,
    min: f64,
    mean: f64,
    amplitude: f64,
    rms: f64,
    harmonics: Vec<LineF>,
    subharmonic_half: LineF,
    floquet_multipliers: Option<Vec<[f64; 2]>>,
    stable: Option<bool>,
    #[serde(default)]
    stability: Option<String>,
    lyapunov_exponent: Option<f64>,
    #[serde(default)]
    rattle: RattleF,
    final_state: [f64; 2],
    details: serde_json::Map<String, serde_json::Value>,
    dt: f64,
    orbit: Vec<[f64; 2]>,
}

impl SteadyF {
    fn of(s: &SteadyState) -> Self {
        SteadyF {
            method: s.method.clone(),
            omega: s.omega,
            period: s.period,
            max: r(s.max),
            min: r(s.min),
            mean: r(s.mean),
            amplitude: r(s.amplitude),
            rms: r(s.rms),
            harmonics: s.harmonics.iter().map(LineF::of).collect(),
            subharmonic_half: LineF::of(&s.subharmonic_half),
            floquet_multipliers: s.floquet_multipliers.as_deref().map(states),
            stable: s.stable,
            stability: s.stability.map(|x| x.as_str().to_string()),
            lyapunov_exponent: s.lyapunov_exponent.map(r),
            rattle: RattleF::of(&s.rattle),
            final_state: [r(s.final_state[0]), r(s.final_state[1])],
            details: s.details.clone(),
            dt: s.orbit.dt,
            orbit: states(&s.orbit.states),
        }
    }
    fn steady(self) -> SteadyState {
        SteadyState {
            method: self.method,
            omega: self.omega,
            period: self.period,
            max: self.max,
            min: self.min,
            mean: self.mean,
            amplitude: self.amplitude,
            rms: self.rms,
            harmonics: self.harmonics.iter().map(LineF::line).collect(),
            subharmonic_half: self.subharmonic_half.line(),
            floquet_multipliers: self.floquet_multipliers,
            stable: self.stable,
            stability: self.stability.as_deref().and_then(stability),
            lyapunov_exponent: self.lyapunov_exponent,
            rattle: self.rattle.rattle(),
            final_state: self.final_state,
            details: self.details,
            orbit: Orbit { dt: self.dt, states: self.orbit },
            warm_start: None,
        }
    }
}

/// impacts drive and back, clearance fraction, impact velocity; the regime.
#[derive(Serialize, Deserialize, Default)]
struct RattleF([f64; 4], String);

impl RattleF {
    fn of(x: &Rattle) -> Self {
        RattleF(
            [x.impacts_drive, x.impacts_back, x.clearance_fraction, x.impact_velocity_max].map(r),
            x.regime.as_str().into(),
        )
    }
    fn rattle(&self) -> Rattle {
        let [impacts_drive, impacts_back, clearance_fraction, impact_velocity_max] = self.0;
        let regime = match self.1.as_str() {
            "single_sided" => Regime::SingleSided,
            "double_sided" => Regime::DoubleSided,
            _ => Regime::NoImpact,
        };
        Rattle { impacts_drive, impacts_back, clearance_fraction, impact_velocity_max, regime }
    }
}

fn stability(word: &str) -> Option<Stability> {
    match word {
        "stable" => Some(Stability::Stable),
        "neutral" => Some(Stability::Neutral),
        "unstable" => Some(Stability::Unstable),
        _ => None,
    }
}

#[derive(Serialize, Deserialize)]
struct MainF {
    method: String,
    times: Vec<f64>,
    states: Vec<[f64; 2]>,
    transient: bool,
    full_spectrum: bool,
    steady: SteadyF,
    spectrum: [Vec<f64>; 3],
    poincare: Vec<[f64; 2]>,
}

#[derive(Serialize, Deserialize)]
struct PointF {
    omega: f64,
    curve: String,
    /// amplitude, max, min, mean, rms, h1, h2, h3.
    values: [f64; 8],
    period: Option<u32>,
    stable: Option<bool>,
    #[serde(default)]
    stability: Option<String>,
    #[serde(default)]
    rattle: RattleF,
}

fn curve(name: &str) -> Curve {
    match name {
        "up" => Curve::Sweep(Direction::Up),
        "down" => Curve::Sweep(Direction::Down),
        "branch" => Curve::Branch,
        "in_phase" => Curve::InPhase,
        _ => Curve::OutOfPhase,
    }
}

impl PointF {
    fn of(p: &SweepPoint) -> Self {
        let values = [p.amplitude, p.max, p.min, p.mean, p.rms, p.h1, p.h2, p.h3].map(r);
        PointF {
            omega: p.omega,
            curve: p.curve.as_str().into(),
            values,
            period: p.period,
            stable: p.stable,
            stability: p.stability.map(|x| x.as_str().to_string()),
            rattle: RattleF::of(&p.rattle),
        }
    }
    fn point(&self) -> SweepPoint {
        let [amplitude, max, min, mean, rms, h1, h2, h3] = self.values;
        SweepPoint {
            omega: self.omega,
            curve: curve(&self.curve),
            amplitude,
            max,
            min,
            mean,
            rms,
            h1,
            h2,
            h3,
            period: self.period,
            stable: self.stable,
            stability: self.stability.as_deref().and_then(stability),
            lyapunov: None,
            rattle: self.rattle.rattle(),
        }
    }
}

#[derive(Serialize, Deserialize)]
struct CompareF {
    method: String,
    title: String,
    steady: Result<SteadyF, String>,
    /// amplitude, max, min, mean, h1, h2, h3.
    difference: Option<[f64; 7]>,
    seconds: f64,
}

/// One message of a job, as stored.
#[derive(Serialize, Deserialize)]
enum PayloadF {
    Main(Box<MainF>),
    Sweep(Vec<PointF>),
    Bifurcations(Vec<(String, f64, f64)>),
    Compare(Vec<CompareF>),
    Failed(String),
}

#[derive(Serialize, Deserialize)]
pub struct Fixture {
    messages: Vec<(PayloadF, f64)>,
}

impl Fixture {
    /// What a job sent, progress left out (the sweep's points as one message).
    pub fn record(messages: &[Msg]) -> Fixture {
        let mut out = Vec::new();
        let mut points = Vec::new();
        for m in messages {
            let ms = r(m.elapsed.as_secs_f64() * 1e3);
            match &m.payload {
                Payload::Main(main) => out.push((PayloadF::Main(Box::new(main_f(main))), ms)),
                Payload::SweepPoint(p) => points.push(PointF::of(p)),
                Payload::Sweep(response) => {
                    out.push((PayloadF::Sweep(std::mem::take(&mut points)), ms));
                    let b = response.bifurcations.iter().map(|b| (b.kind.as_str().into(), r(b.omega), r(b.amplitude)));
                    out.push((PayloadF::Bifurcations(b.collect()), ms));
                }
                Payload::Compare(rows) => out.push((PayloadF::Compare(rows.iter().map(compare_f).collect()), ms)),
                Payload::Failed(e) => out.push((PayloadF::Failed(e.clone()), ms)),
                Payload::Progress(..) => {}
            }
        }
        if !points.is_empty() {
            out.push((PayloadF::Sweep(points), 0.0));
        }
        Fixture { messages: out }
    }

    /// The job's messages for `app`'s current job, as the worker would send them.
    pub fn replay(self, app: &mut App) {
        let generation = app.job().generation;
        let mut sweep: Vec<SweepPoint> = Vec::new();
        for (payload, ms) in self.messages {
            let elapsed = Duration::from_secs_f64(ms / 1e3);
            let mut send = |payload| app.on_message(Msg { generation, payload, elapsed });
            match payload {
                PayloadF::Main(m) => {
                    send(Payload::Main(Box::new(main_result(*m))));
                }
                PayloadF::Sweep(points) => {
                    sweep = points.iter().map(PointF::point).collect();
                    for p in &sweep {
                        send(Payload::SweepPoint(p.clone()));
                    }
                }
                PayloadF::Bifurcations(list) => {
                    let bifurcations = list
                        .into_iter()
                        .map(|(kind, omega, amplitude)| Bifurcation {
                            kind: if kind == "fold" { BifurcationKind::Fold } else { BifurcationKind::PeriodDoubling },
                            omega,
                            amplitude,
                        })
                        .collect();
                    send(Payload::Sweep(FrequencyResponse { points: std::mem::take(&mut sweep), bifurcations }));
                }
                PayloadF::Compare(rows) => {
                    send(Payload::Compare(rows.into_iter().map(comparison).collect()));
                }
                PayloadF::Failed(e) => {
                    send(Payload::Failed(e));
                }
            }
        }
    }

    fn path(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/tui/fixtures").join(format!("{name}.json"))
    }

    pub fn load(name: &str) -> Fixture {
        let path = Fixture::path(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    pub fn save(&self, name: &str) {
        let path = Fixture::path(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, serde_json::to_string(self).unwrap() + "\n").unwrap();
    }

    /// Runs `app`'s job with the solvers (for writing fixtures) and records what it sent.
    pub fn compute(app: &mut App) -> Fixture {
        let job = app.job();
        let messages = std::sync::Mutex::new(Vec::new());
        jobs::run(&job, &backlash::Control::new(), &|m| messages.lock().unwrap().push(m));
        Fixture::record(&messages.into_inner().unwrap())
    }
}

fn main_f(m: &MainResult) -> MainF {
    MainF {
        method: m.method.clone(),
        times: rs(&m.times),
        states: states(&m.states),
        transient: m.transient,
        full_spectrum: m.full_spectrum,
        steady: SteadyF::of(&m.steady),
        spectrum: [rs(&m.spectrum.frequencies), rs(&m.spectrum.amplitudes), rs(&m.spectrum.phases)],
        poincare: states(&m.poincare),
    }
}

fn main_result(m: MainF) -> MainResult {
    let [frequencies, amplitudes, phases] = m.spectrum;
    MainResult {
        method: m.method,
        times: m.times,
        states: m.states,
        transient: m.transient,
        full_spectrum: m.full_spectrum,
        steady: m.steady.steady(),
        spectrum: Spectrum { frequencies, amplitudes, phases },
        poincare: m.poincare,
    }
}

fn compare_f(c: &Comparison) -> CompareF {
    CompareF {
        method: c.method.clone(),
        title: c.title.clone(),
        steady: c.steady.as_ref().map(SteadyF::of).map_err(Clone::clone),
        difference: c.difference.map(|d| [d.amplitude, d.max, d.min, d.mean, d.h1, d.h2, d.h3].map(r)),
        seconds: r(c.seconds),
    }
}

fn comparison(c: CompareF) -> Comparison {
    Comparison {
        method: c.method,
        title: c.title,
        steady: c.steady.map(SteadyF::steady),
        difference: c.difference.map(|[amplitude, max, min, mean, h1, h2, h3]| Difference {
            amplitude,
            max,
            min,
            mean,
            h1,
            h2,
            h3,
        }),
        seconds: c.seconds,
    }
}
