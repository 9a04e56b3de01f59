//! The rows of the parameter panel for a model, a sweep range and the selected method's
//! settings: only what applies to the model (one b or b+ and b-, eps and r for a rectangular
//! k(t), z where k(t) or e(t) varies), each list of the model with a row to add to it.

use super::{
    abbreviate, display_symbol, narrow_name, Group, Scale, Slider, Target, Values, CLEARANCE_WORDS, MESH_WORDS, NARROW,
};
use backlash::methods::Kind;
use backlash::model::{MeshStiffness, Parameter, Side, PARAMETERS};
use std::f64::consts::PI;

fn parameter(key: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.key == key)
}

fn from_parameter(section: &'static str, key: &str) -> Option<Slider> {
    let p = parameter(key)?;
    let (min, max) = p.typical;
    let scale = if p.logarithmic {
        Scale::Log
    } else if p.step >= 1.0 {
        Scale::Integer
    } else {
        Scale::Linear { step: p.step }
    };
    let mut slider =
        Slider::number(section, p.short, display_symbol(p.symbol), Target::Model(p.key), (min, max), scale);
    if let Some(narrow) = narrow_name(p.key) {
        slider.narrow = narrow.to_string();
    }
    Some(slider)
}

/// A row with a narrow name of its own.
fn named(mut slider: Slider, narrow: &str) -> Slider {
    slider.narrow = abbreviate(narrow, NARROW);
    slider
}

fn choice(section: &'static str, name: &str, symbol: &str, target: Target, words: &'static [&'static str]) -> Slider {
    Slider::number(section, name, symbol, target, (0.0, 0.0), Scale::Choice(words))
}

fn add_row(section: &'static str, group: Group, name: &str) -> Slider {
    named(Slider::number(section, name, "+", Target::Add(group), (0.0, 0.0), Scale::Add), name)
}

/// The amplitude and phase rows of a harmonic term.
#[allow(clippy::too_many_arguments)]
fn term_rows(
    out: &mut Vec<Slider>,
    section: &'static str,
    (name, narrow): (&str, &str),
    (amplitude_symbol, phase_symbol): (&str, &str),
    (amplitude, phase): (Target, Target),
    range: (f64, f64),
    step: f64,
) {
    out.push(named(
        Slider::number(
            section,
            &format!("{name} amplitude"),
            amplitude_symbol,
            amplitude,
            range,
            Scale::Linear { step },
        ),
        &format!("{narrow} ampl."),
    ));
    out.push(named(
        Slider::number(section, &format!("{name} phase"), phase_symbol, phase, (-PI, PI), Scale::Linear { step: 0.05 }),
        &format!("{narrow} phase"),
    ));
}

/// The sliders for what `v` holds.
pub fn build(v: &Values) -> Vec<Slider> {
    use Scale::*;
    let model = v.model;
    let mut out: Vec<Slider> = ["inertia", "stiffness", "damping", "stiffness_ratio"]
        .iter()
        .filter_map(|k| from_parameter("model", k))
        .collect();
    if v.asymmetric {
        out.extend(["drive_clearance", "back_clearance"].iter().filter_map(|k| from_parameter("model", k)));
    } else {
        out.extend(from_parameter("model", "half_backlash"));
    }
    out.extend(from_parameter("model", "mean_force"));
    // The first harmonic's amplitude has its own row among the harmonics; w goes with them.
    for (i, h) in model.harmonics.iter().enumerate() {
        let j = h.order;
        term_rows(
            &mut out,
            "excitation",
            (&format!("{j}ω"), &format!("{j}ω")),
            (&format!("Fp{j}"), &format!("φ{j}")),
            (Target::HarmonicAmplitude(i), Target::HarmonicPhase(i)),
            (-10.0, 10.0),
            0.001,
        );
    }
    out.push(add_row("excitation", Group::Excitation, "add a harmonic"));
    out.extend(from_parameter("excitation", "omega"));
    for (k, (name, symbol)) in [("initial d", "d0"), ("initial d'", "v0")].into_iter().enumerate() {
        out.push(Slider::number("initial", name, symbol, Target::Initial(k), (-10.0, 10.0), Linear { step: 0.005 }));
    }
    // The gear pair beyond eq. 10: the clearance's symmetry, the stages, k(t), e(t) and z.
    out.push(choice("stages", "clearance", "b±", Target::Clearance, CLEARANCE_WORDS));
    // Contact stages beyond the clearances.
    for (i, stage) in model.stages.iter().enumerate() {
        let side = if stage.side == Side::Drive { "drive" } else { "back" };
        let n = i + 1;
        out.push(named(
            Slider::number(
                "stages",
                &format!("{side} stage at"),
                &format!("s{n}"),
                Target::StageAt(i),
                (0.0, 50.0),
                Linear { step: 0.01 },
            ),
            &format!("{side} at"),
        ));
        out.push(named(
            Slider::number(
                "stages",
                &format!("{side} stage stiffness"),
                &format!("ks{n}"),
                Target::StageStiffness(i),
                (0.0, 50.0),
                Linear { step: 0.01 },
            ),
            &format!("{side} stiff."),
        ));
    }
    out.push(add_row("stages", Group::Stages, "add a stage"));
    // The mesh: k(t), then e(t), then z where either varies.
    out.push(choice("mesh", "mesh stiffness", "k(t)", Target::MeshKind, MESH_WORDS));
    match &model.mesh {
        MeshStiffness::Constant => {}
        MeshStiffness::Rectangular { .. } => {
            out.extend(["contact_ratio", "mesh_stiffness_ratio"].iter().filter_map(|k| from_parameter("mesh", k)));
        }
        MeshStiffness::Fourier(terms) => {
            for (i, t) in terms.iter().enumerate() {
                let n = t.order;
                term_rows(
                    &mut out,
                    "mesh",
                    (&format!("k(t) {n}z"), &format!("k {n}z")),
                    (&format!("κ{n}"), &format!("φκ{n}")),
                    (Target::MeshAmplitude(i), Target::MeshPhase(i)),
                    (-0.99, 0.99),
                    0.005,
                );
            }
            out.push(add_row("mesh", Group::Mesh, "add a k(t) term"));
        }
    }
    for (i, t) in model.transmission_error.iter().enumerate() {
        let n = t.order;
        term_rows(
            &mut out,
            "mesh",
            (&format!("e(t) {n}z"), &format!("e {n}z")),
            (&format!("e{n}"), &format!("ψ{n}")),
            (Target::ErrorAmplitude(i), Target::ErrorPhase(i)),
            (-10.0, 10.0),
            0.001,
        );
    }
    out.push(add_row("mesh", Group::Error, "add an e(t) term"));
    if model.mesh != MeshStiffness::Constant || !model.transmission_error.is_empty() {
        out.extend(from_parameter("mesh", "mesh_order"));
    }
    out.push(Slider::number("sweep", "sweep from", "ω0", Target::SweepFrom, (0.01, 10.0), Linear { step: 0.05 }));
    out.push(Slider::number("sweep", "sweep to", "ω1", Target::SweepTo, (0.01, 10.0), Linear { step: 0.05 }));
    let mut points = Slider::number("sweep", "sweep points", "N", Target::SweepPoints, (2.0, 5000.0), Integer);
    points.narrow = "sweep pts".into();
    out.push(points);
    for spec in &v.settings.specs {
        let (min, max, scale) = match &spec.kind {
            Kind::Float { min, max, log: true } if *min > 0.0 => (*min, *max, Log),
            Kind::Float { min, max, .. } => (*min, *max, Linear { step: (max - min).min(1.0) / 1000.0 }),
            Kind::Int { min, max } => (*min as f64, *max as f64, Integer),
            Kind::Choice(words) => (0.0, 0.0, Choice(words)),
            Kind::IntList { min, max } => (*min as f64, *max as f64, List),
        };
        let mut slider =
            Slider::number("method", &spec.key.replace('_', " "), "·", Target::Setting(spec.key), (min, max), scale);
        slider.zero_word = if min <= 0.0 { zero_word(spec.description) } else { None };
        out.push(slider);
    }
    out
}

/// How 0 reads where a description says what it stands for: `off` for `0 = off`, `auto`
/// for the rest (`0 = 8H`, `(0 = 1% of the range)`); None where it says nothing.
fn zero_word(description: &str) -> Option<&'static str> {
    let at = ["0 = ", " 0 = ", "(0 = "]
        .iter()
        .filter_map(|p| description.find(p).filter(|&i| i == 0 || p.starts_with([' ', '('])).map(|i| i + p.len()))
        .min()?;
    Some(if description[at..].starts_with("off") { "off" } else { "auto" })
}
