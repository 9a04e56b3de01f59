//! The parameter panel's sliders: what each one changes, its range and its steps. The rows
//! for a model are built in `build`.

mod build;

pub use build::build;

use backlash::methods::{Settings, Value};
use backlash::model::MeshStiffness;
use backlash::preset::SweepRange;
use backlash::{Model, State};

/// What a slider changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A model parameter by its `Model::set` key.
    Model(&'static str),
    HarmonicAmplitude(usize),
    HarmonicPhase(usize),
    /// Where stage i (of `Model::stages`) begins, and its stiffness.
    StageAt(usize),
    StageStiffness(usize),
    /// Term i of a Fourier mesh stiffness.
    MeshAmplitude(usize),
    MeshPhase(usize),
    /// Term i of the transmission error.
    ErrorAmplitude(usize),
    ErrorPhase(usize),
    /// d0 (0) or v0 (1) of the initial state.
    Initial(usize),
    /// One clearance b, or b+ and b- apart.
    Clearance,
    /// Constant, Fourier or rectangular k(t).
    MeshKind,
    /// The row that adds an item to a group.
    Add(Group),
    SweepFrom,
    SweepTo,
    SweepPoints,
    /// A setting of the selected method.
    Setting(&'static str),
}

/// The lists of the model whose items are added and removed in the view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    Excitation,
    Stages,
    Mesh,
    Error,
}

impl Group {
    /// What is typed to add an item, as the command line writes it.
    pub fn syntax(self) -> &'static str {
        match self {
            Group::Excitation => "ORDER:AMPLITUDE[:PHASE], e.g. 6:0.005:-1.1",
            Group::Stages => "SIDE:AT:STIFFNESS, e.g. drive:8:3",
            Group::Mesh => "ORDER:AMPLITUDE[:PHASE], e.g. 1:0.2",
            Group::Error => "ORDER:AMPLITUDE[:PHASE], e.g. 1:0.25",
        }
    }

    /// The item, with its article.
    pub fn noun(self) -> &'static str {
        match self {
            Group::Excitation => "an excitation harmonic",
            Group::Stages => "a contact stage",
            Group::Mesh => "a mesh-stiffness term",
            Group::Error => "a transmission-error term",
        }
    }
}

impl Target {
    /// The group a row belongs to, and its item (None for the group's add row).
    pub fn group(&self) -> Option<(Group, Option<usize>)> {
        Some(match *self {
            Target::HarmonicAmplitude(i) | Target::HarmonicPhase(i) => (Group::Excitation, Some(i)),
            Target::StageAt(i) | Target::StageStiffness(i) => (Group::Stages, Some(i)),
            Target::MeshAmplitude(i) | Target::MeshPhase(i) => (Group::Mesh, Some(i)),
            Target::ErrorAmplitude(i) | Target::ErrorPhase(i) => (Group::Error, Some(i)),
            Target::Add(group) => (group, None),
            _ => return None,
        })
    }
}

/// The words of the clearance and mesh-stiffness choices.
pub const CLEARANCE_WORDS: &[&str] = &["symmetric", "asymmetric"];
pub const MESH_WORDS: &[&str] = &["constant", "fourier", "rectangular"];

/// What the sliders read: the model, the sweep, the method's settings and the view's own state.
#[derive(Debug, Clone, Copy)]
pub struct Values<'a> {
    pub model: &'a Model,
    pub sweep: &'a SweepRange,
    pub settings: &'a Settings,
    pub initial: State,
    /// The clearance is shown as b+ and b- apart.
    pub asymmetric: bool,
}

/// How a slider's value moves.
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    /// Linear in steps of `step` (coarse = 10 steps).
    Linear { step: f64 },
    /// Multiplicative: fine steps of 10^(1/20), coarse of 10^(1/2).
    Log,
    /// Integers.
    Integer,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// A list of integers (typed; the arrows extend or shorten it).
    List,
    /// No value: Enter adds an item to the row's group.
    Add,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Slider {
    pub section: &'static str,
    pub name: String,
    /// The name for a narrow panel (at most `NARROW` characters).
    pub narrow: String,
    /// The word a setting's 0 is shown as, where its description says what 0 stands for
    /// (`0 = 8H` is `auto`, `0 = off` is `off`).
    pub zero_word: Option<&'static str>,
    /// The paper's symbol.
    pub symbol: String,
    pub target: Target,
    pub min: f64,
    pub max: f64,
    pub scale: Scale,
}

impl Slider {
    pub(super) fn number(
        section: &'static str,
        name: &str,
        symbol: &str,
        target: Target,
        (min, max): (f64, f64),
        scale: Scale,
    ) -> Self {
        Slider {
            section,
            name: name.to_string(),
            narrow: abbreviate(name, NARROW),
            zero_word: None,
            symbol: symbol.to_string(),
            target,
            min,
            max,
            scale,
        }
    }

    /// The longest of its names that fits `room` (abbreviated further if none does).
    pub fn label(&self, room: usize) -> String {
        if self.name.chars().count() <= room {
            self.name.clone()
        } else {
            abbreviate(&self.narrow, room)
        }
    }

    /// True for sliders that hold a number in [min, max].
    pub fn numeric(&self) -> bool {
        matches!(self.scale, Scale::Linear { .. } | Scale::Log | Scale::Integer)
    }
}

/// The symbol the view shows for a parameter (Greek where the paper writes Greek).
pub fn display_symbol(symbol: &str) -> &str {
    match symbol {
        "alpha" => "α",
        "w" => "ω",
        other => other,
    }
}

/// The longest name a narrow panel shows whole.
pub const NARROW: usize = 11;

/// Names for narrow panels where abbreviating word by word would read badly.
fn narrow_name(key: &str) -> Option<&'static str> {
    Some(match key {
        "stiffness_ratio" => "stiff ratio",
        "half_backlash" => "half backl.",
        "drive_clearance" => "drive gap",
        "back_clearance" => "back gap",
        "contact_ratio" => "cont. ratio",
        "mesh_stiffness_ratio" => "dbl/single",
        _ => return None,
    })
}

/// `name` in at most `room` characters: its longest words shortened with a `.` one at a time
/// (never cut without a mark).
pub fn abbreviate(name: &str, room: usize) -> String {
    let mut words: Vec<String> = name.split(' ').map(str::to_string).collect();
    let length = |w: &[String]| w.iter().map(|x| x.chars().count()).sum::<usize>() + w.len().saturating_sub(1);
    while length(&words) > room {
        let Some((i, longest)) = words
            .iter()
            .enumerate()
            .filter(|(_, w)| !w.ends_with('.') && w.chars().count() > 4)
            .max_by_key(|(_, w)| w.chars().count())
        else {
            return super::text::ellipsize(&words.join(" "), room);
        };
        let excess = length(&words) - room;
        let keep = longest.chars().count().saturating_sub(excess + 1).max(3);
        words[i] = format!("{}.", longest.chars().take(keep).collect::<String>());
    }
    words.join(" ")
}

/// The current value of a slider as a number, where it has one.
pub fn number(slider: &Slider, v: &Values) -> Option<f64> {
    let model = v.model;
    let term = |terms: &[backlash::model::CosineTerm], i: usize, amplitude: bool| {
        terms.get(i).map(|t| if amplitude { t.amplitude } else { t.phase })
    };
    let mesh: &[backlash::model::CosineTerm] = match &model.mesh {
        MeshStiffness::Fourier(terms) => terms,
        _ => &[],
    };
    Some(match &slider.target {
        Target::Model(key) => model.get(key).ok()?,
        Target::HarmonicAmplitude(i) => model.harmonics.get(*i)?.amplitude,
        Target::HarmonicPhase(i) => model.harmonics.get(*i)?.phase,
        Target::StageAt(i) => model.stages.get(*i)?.at,
        Target::StageStiffness(i) => model.stages.get(*i)?.stiffness,
        Target::MeshAmplitude(i) => term(mesh, *i, true)?,
        Target::MeshPhase(i) => term(mesh, *i, false)?,
        Target::ErrorAmplitude(i) => term(&model.transmission_error, *i, true)?,
        Target::ErrorPhase(i) => term(&model.transmission_error, *i, false)?,
        Target::Initial(k) => v.initial[*k],
        Target::SweepFrom => v.sweep.from,
        Target::SweepTo => v.sweep.to,
        Target::SweepPoints => v.sweep.points as f64,
        Target::Setting(key) => match v.settings.get(key).ok()? {
            Value::Float(x) => *x,
            Value::Int(x) => *x as f64,
            _ => return None,
        },
        Target::Clearance | Target::MeshKind | Target::Add(_) => return None,
    })
}

/// The word a choice row shows.
pub fn choice(slider: &Slider, v: &Values) -> Option<String> {
    Some(match &slider.target {
        Target::Setting(key) => v.settings.get(key).ok()?.to_string(),
        Target::Clearance => CLEARANCE_WORDS[usize::from(v.asymmetric)].to_string(),
        Target::MeshKind => MESH_WORDS[match v.model.mesh {
            MeshStiffness::Constant => 0,
            MeshStiffness::Fourier(_) => 1,
            MeshStiffness::Rectangular { .. } => 2,
        }]
        .to_string(),
        _ => return None,
    })
}

/// The value as text, as the panel shows it.
pub fn text(slider: &Slider, v: &Values) -> String {
    if slider.scale == Scale::Add {
        return String::new();
    }
    if !slider.numeric() {
        return choice(slider, v).unwrap_or_default();
    }
    match number(slider, v) {
        Some(x) if x == 0.0 && slider.zero_word.is_some() => slider.zero_word.unwrap_or_default().into(),
        Some(x) if slider.scale == Scale::Integer => format!("{}", x.round() as i64),
        Some(x) => format_number(x),
        None => String::new(),
    }
}

/// Short, readable numbers: 4 significant digits, exponent only when needed.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

/// The next value after `steps` steps (negative goes down; |steps| = 10 is a coarse step).
pub fn stepped(slider: &Slider, current: f64, steps: i32) -> f64 {
    match slider.scale {
        Scale::Linear { step } => {
            let snapped = (current / step).round() * step;
            let base = if (snapped - current).abs() < 1e-9 * step.max(current.abs()) { snapped } else { current };
            base + steps as f64 * step
        }
        Scale::Log => {
            let floor = if slider.min > 0.0 { slider.min } else { 1e-12 };
            current.max(floor) * 10f64.powf(steps as f64 / 20.0)
        }
        Scale::Integer => {
            let step = if steps.abs() >= 10 {
                (current.abs() * 0.1).round().max(10.0) * steps.signum() as f64
            } else {
                steps as f64
            };
            current.round() + step
        }
        _ => current,
    }
}

/// The value at a fraction 0..1 along the slider (a mouse drag).
pub fn at_fraction(slider: &Slider, fraction: f64) -> f64 {
    let f = fraction.clamp(0.0, 1.0);
    match slider.scale {
        Scale::Log => (slider.min.ln() + f * (slider.max.ln() - slider.min.ln())).exp(),
        Scale::Integer => (slider.min + f * (slider.max - slider.min)).round(),
        _ => slider.min + f * (slider.max - slider.min),
    }
}

/// Where a value sits along the slider, 0..1.
pub fn fraction(slider: &Slider, value: f64) -> f64 {
    let f = match slider.scale {
        Scale::Log => (value.max(slider.min).ln() - slider.min.ln()) / (slider.max.ln() - slider.min.ln()),
        _ => (value - slider.min) / (slider.max - slider.min),
    };
    if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The range a slider's bar spans: its own, but the sweep range for w, so the bar (and a
/// drag along it) is where the frequency response is drawn.
fn bar_range(slider: &Slider, v: &Values) -> Slider {
    let mut bar = slider.clone();
    if slider.target == Target::Model("omega") {
        let (lo, hi) = (v.sweep.from.min(v.sweep.to), v.sweep.from.max(v.sweep.to));
        (bar.min, bar.max, bar.scale) = (lo, hi, Scale::Linear { step: 0.0 });
    }
    bar
}

/// Where a value sits along the slider's bar, 0..1.
pub fn bar_fraction(slider: &Slider, v: &Values, value: f64) -> f64 {
    fraction(&bar_range(slider, v), value)
}

/// The value at a fraction 0..1 of the slider's bar.
pub fn bar_value(slider: &Slider, v: &Values, f: f64) -> f64 {
    at_fraction(&bar_range(slider, v), f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        assert_eq!(format_number(0.05), "0.05");
        assert_eq!(format_number(1.0), "1");
        assert_eq!(format_number(0.8500000000000001), "0.85");
        assert_eq!(format_number(1e-10), "1.000e-10");
        assert_eq!(format_number(-0.005), "-0.005");
    }

    #[test]
    fn narrow_names_are_whole_or_marked() {
        assert_eq!(abbreviate("max multiple", 11), "max multip.");
        assert_eq!(abbreviate("lyapunov periods", 11), "lya. perio.");
        assert_eq!(abbreviate("inertia", 11), "inertia");
        let settings = backlash::methods::default_settings("hbm").unwrap();
        let sweep = SweepRange::default();
        for preset in backlash::preset::built_in() {
            for asymmetric in [false, true] {
                let v =
                    Values { model: &preset.model, sweep: &sweep, settings: &settings, initial: [0.0; 2], asymmetric };
                for s in build(&v) {
                    assert!(s.narrow.chars().count() <= NARROW, "{}: {}: {}", preset.name, s.name, s.narrow);
                }
            }
        }
        let model = Model::default();
        let v = Values { model: &model, sweep: &sweep, settings: &settings, initial: [0.0; 2], asymmetric: false };
        let words: Vec<(String, &'static str)> =
            build(&v).into_iter().filter_map(|s| Some((s.name, s.zero_word?))).collect();
        fn named(pairs: &[(&str, &'static str)]) -> Vec<(String, &'static str)> {
            pairs.iter().map(|&(n, w)| (n.to_string(), w)).collect()
        }
        assert_eq!(words, named(&[("samples", "auto"), ("step", "auto"), ("step max", "auto")]));
        let exact = backlash::methods::default_settings("exact").unwrap();
        let v = Values { model: &model, sweep: &sweep, settings: &exact, initial: [0.0; 2], asymmetric: false };
        let words: Vec<(String, &'static str)> =
            build(&v).into_iter().filter_map(|s| Some((s.name, s.zero_word?))).collect();
        assert_eq!(words, named(&[("chaos test", "off")]));
    }

    #[test]
    fn steps_snap_and_scale() {
        let s =
            Slider::number("m", "b", "b", Target::Model("half_backlash"), (0.0, 10.0), Scale::Linear { step: 0.005 });
        assert!((stepped(&s, 0.1, 1) - 0.105).abs() < 1e-12);
        assert!((stepped(&s, 0.1, -10) - 0.05).abs() < 1e-12);
        let l = Slider::number("m", "K", "K", Target::Model("stiffness"), (1e-3, 1e3), Scale::Log);
        assert!((stepped(&l, 1.0, 20) - 10.0).abs() < 1e-12);
        assert!((at_fraction(&l, fraction(&l, 3.0)) - 3.0).abs() < 1e-9);
    }
}
