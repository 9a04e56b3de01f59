//! A sixth method is one file and one line (issue 26): this file is that file for a toy method,
//! the linear response that ignores the clearance (d'' I + C d' + K d = F), written as a
//! registered method is (its settings declared once with `settings_group!`, a `MethodInfo`
//! with its hooks, a `Method`), and the shared machinery takes it without knowing it: the
//! generic sweep, `compare` beside the registered methods, and the exact check's verdicts.

use backlash::methods::config::Config;
use backlash::methods::group::Group;
use backlash::methods::{self, Capabilities, Hooks, Kind, Method, MethodInfo, Settings, Spec, Trajectory};
use backlash::response::{Directions, SweepRequest};
use backlash::solution::{Start, SteadyState, Verdict};
use backlash::{Control, Model, Result, State};

backlash::settings_group! {
    /// The toy's settings.
    pub struct ToyConfig {
        settings {
            /// How strictly its answers are held against the exact flow.
            check_tolerance: f64 = 0.05, Kind::Float { min: 1e-9, max: 1.0, log: true },
                methods::CHECK_TOLERANCE_DESCRIPTION;
        }
    }
}

impl Config for ToyConfig {
    const METHOD: &'static str = "toy";
}

/// What its registry line would name.
const INFO: MethodInfo = MethodInfo {
    name: "toy",
    title: "Linear response",
    short: "Lin.",
    summary: "the forced response of the linear system K d, the clearance ignored",
    specs,
    build,
    hooks: Hooks { fit: |_| None, reports: &[] },
};

fn specs() -> Vec<Spec> {
    ToyConfig::group_specs()
}

fn build(settings: &Settings) -> Result<Box<dyn Method>> {
    Ok(Box::new(Toy { config: ToyConfig::from_settings(settings)? }))
}

struct Toy {
    config: ToyConfig,
}

impl Toy {
    /// d(t) = Fm / K + sum_h |H_h| F_h sin(h w t + phi_h - lag_h), H_h = 1 / (K - I (h w)^2 + i C h w).
    fn series(&self, model: &Model) -> backlash::fourier::Series {
        let mut series = backlash::fourier::Series {
            base: model.omega,
            mean: model.mean_force / model.stiffness,
            orders: vec![],
            sine: vec![],
            cosine: vec![],
        };
        for h in &model.harmonics {
            let nu = h.order as f64 * model.omega;
            let (re, im) = (model.stiffness - model.inertia * nu * nu, model.damping * nu);
            let (gain, lag) = (1.0 / re.hypot(im), im.atan2(re));
            let phase = h.phase - lag;
            series.orders.push(h.order);
            series.sine.push(gain * h.amplitude * phase.cos());
            series.cosine.push(gain * h.amplitude * phase.sin());
        }
        series
    }
}

impl Method for Toy {
    fn name(&self) -> &'static str {
        INFO.name
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities { transient: false, stability: false, full_spectrum: false }
    }

    fn trajectory(&self, model: &Model, _initial: State, _control: &Control) -> Result<Box<dyn Trajectory>> {
        Ok(Box::new(methods::SeriesTrajectory(self.series(model))))
    }

    fn steady(&self, model: &Model, _start: &Start, control: &Control) -> Result<SteadyState> {
        let mut state = backlash::solution::steady_from_series(model, INFO.name, &self.series(model), 1);
        let settings = backlash::periodic::CheckSettings { tolerance: self.config.check_tolerance };
        backlash::periodic::check_steady(model, &mut state, &settings, control)?;
        Ok(state)
    }
}

fn toy() -> Box<dyn Method> {
    (INFO.build)(&Settings::new(INFO.name, (INFO.specs)())).unwrap()
}

#[test]
fn the_generic_sweep_takes_the_toy_and_the_check_judges_it() {
    // Where the stiffness does not change (alpha = 1) the linear response is the exact orbit.
    let linear = backlash::preset::load("linear", None).unwrap().model;
    let request = SweepRequest { from: 0.5, to: 1.5, points: 6, directions: Directions::Up };
    let response =
        backlash::sweep::sweep(toy().as_ref(), &linear, &request, [0.0, 0.0], &Control::new(), &|_| {}).unwrap();
    assert_eq!(response.points.len(), 6);
    for point in &response.points {
        let check = point.exact_check.as_ref().expect("checked");
        assert_eq!(check.verdict, Verdict::Orbit, "w = {}: {check:?}", point.omega);
    }
    // With the clearance near resonance it is no orbit of the system, and the check says so.
    let table1 = backlash::Model { omega: 0.9, ..backlash::Model::default() }.with_half_backlash(0.1);
    let state = toy().steady(&table1, &Start::default(), &Control::new()).unwrap();
    assert_eq!(state.exact_check.as_ref().unwrap().verdict, Verdict::None, "{:?}", state.exact_check);
}

#[test]
fn compare_takes_the_toy_beside_the_registered_methods() {
    let linear = backlash::preset::load("linear", None).unwrap().model;
    let mut chosen = backlash::compare::all_methods();
    chosen.push((INFO.name, Ok(toy())));
    let rows = backlash::compare::compare(&linear, &Start::default(), &chosen, &Control::new());
    let row = rows.iter().find(|r| r.method == "toy").expect("the toy's row");
    let exact = rows.iter().find(|r| r.method == methods::REFERENCE).unwrap().steady.as_ref().unwrap();
    let toy = row.steady.as_ref().unwrap();
    assert!(
        (toy.amplitude - exact.amplitude).abs() < 1e-9 * exact.amplitude,
        "{} against {}",
        toy.amplitude,
        exact.amplitude
    );
    assert!(row.difference.is_some(), "measured against the exact method like any other");
}

#[test]
fn its_settings_are_declared_once_and_read_back() {
    let specs = specs();
    assert_eq!(specs.len(), 1);
    assert_eq!(specs[0].key, "check_tolerance");
    let mut settings = Settings::new(INFO.name, specs);
    settings.set("check_tolerance", "0.01").unwrap();
    assert_eq!(ToyConfig::from_settings(&settings).unwrap().check_tolerance, 0.01);
    assert!(settings.set("check_tolerance", "2").is_err(), "its range comes from the one declaration");
    assert_eq!(ToyConfig::from_settings(&ToyConfig::default().settings_of()).unwrap(), ToyConfig::default());
}

trait SettingsOf {
    fn settings_of(&self) -> Settings;
}

impl SettingsOf for ToyConfig {
    /// The registry's `Config::settings` needs the method registered; a test's toy builds them
    /// from its own specs.
    fn settings_of(&self) -> Settings {
        let mut settings = Settings::new(INFO.name, specs());
        for (key, value) in self.group_values() {
            settings.set_value(key, value).unwrap();
        }
        settings
    }
}
