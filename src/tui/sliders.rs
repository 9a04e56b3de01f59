//! The parameter panel's sliders: what each one changes, its range and its steps.

use backlash::methods::{Kind, Settings, Value};
use backlash::model::{Parameter, PARAMETERS};
use backlash::preset::SweepRange;
use backlash::Model;

/// What a slider changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A model parameter by its `Model::set` key.
    Model(&'static str),
    HarmonicAmplitude(usize),
    HarmonicPhase(usize),
    SweepFrom,
    SweepTo,
    SweepPoints,
    /// A setting of the selected method.
    Setting(&'static str),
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
}

#[derive(Debug, Clone, PartialEq)]
pub struct Slider {
    pub section: &'static str,
    pub name: String,
    /// The name for a narrow panel (at most `NARROW` characters).
    pub narrow: String,
    /// A setting whose 0 means "automatic" (its description says `0 = ...`): shown `auto`.
    pub zero_is_auto: bool,
    /// The paper's symbol.
    pub symbol: String,
    pub target: Target,
    pub min: f64,
    pub max: f64,
    pub scale: Scale,
}

impl Slider {
    fn number(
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
            zero_is_auto: false,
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
        "half_backlash" => "clearance",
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
            return super::render::text::ellipsize(&words.join(" "), room);
        };
        let excess = length(&words) - room;
        let keep = longest.chars().count().saturating_sub(excess + 1).max(3);
        words[i] = format!("{}.", longest.chars().take(keep).collect::<String>());
    }
    words.join(" ")
}

/// The sliders for a model, a sweep range and the selected method's settings. The model's
/// rows come from the model's own parameter list.
pub fn build(model: &Model, settings: &Settings) -> Vec<Slider> {
    use Scale::*;
    let from_parameter = |section: &'static str, p: &Parameter| {
        let (min, max) = p.typical;
        let scale = if p.logarithmic { Log } else { Linear { step: p.step } };
        let mut slider =
            Slider::number(section, p.short, display_symbol(p.symbol), Target::Model(p.key), (min, max), scale);
        if let Some(narrow) = narrow_name(p.key) {
            slider.narrow = narrow.to_string();
        }
        slider
    };
    // The first harmonic's amplitude has its own row among the harmonics; w goes with them.
    let mut out: Vec<Slider> = PARAMETERS
        .iter()
        .filter(|p| p.key != "amplitude" && p.key != "omega")
        .map(|p| from_parameter("model", p))
        .collect();
    for (i, h) in model.harmonics.iter().enumerate() {
        let mut amplitude = Slider::number(
            "excitation",
            &format!("amplitude {}ω", h.order),
            &format!("Fp{}", h.order),
            Target::HarmonicAmplitude(i),
            (-10.0, 10.0),
            Linear { step: 0.001 },
        );
        amplitude.narrow = format!("ampl. {}ω", h.order);
        out.push(amplitude);
        out.push(Slider::number(
            "excitation",
            &format!("phase {}ω", h.order),
            &format!("φ{}", h.order),
            Target::HarmonicPhase(i),
            (-std::f64::consts::PI, std::f64::consts::PI),
            Linear { step: 0.05 },
        ));
    }
    if let Some(p) = PARAMETERS.iter().find(|p| p.key == "omega") {
        out.push(from_parameter("excitation", p));
    }
    out.push(Slider::number("sweep", "sweep from", "ω0", Target::SweepFrom, (0.01, 10.0), Linear { step: 0.05 }));
    out.push(Slider::number("sweep", "sweep to", "ω1", Target::SweepTo, (0.01, 10.0), Linear { step: 0.05 }));
    let mut points = Slider::number("sweep", "sweep points", "N", Target::SweepPoints, (2.0, 5000.0), Integer);
    points.narrow = "sweep pts".into();
    out.push(points);
    for spec in &settings.specs {
        let (min, max, scale) = match &spec.kind {
            Kind::Float { min, max, log: true } if *min > 0.0 => (*min, *max, Log),
            Kind::Float { min, max, .. } => (*min, *max, Linear { step: (max - min).min(1.0) / 1000.0 }),
            Kind::Int { min, max } => (*min as f64, *max as f64, Integer),
            Kind::Choice(words) => (0.0, 0.0, Choice(words)),
            Kind::IntList { min, max } => (*min as f64, *max as f64, List),
        };
        let mut slider =
            Slider::number("method", &spec.key.replace('_', " "), "·", Target::Setting(spec.key), (min, max), scale);
        slider.zero_is_auto = min <= 0.0 && zero_is_auto(spec.description);
        out.push(slider);
    }
    out
}

/// A description that says what 0 stands for: `0 = 8H`, `(0 = 1% of the range)`.
fn zero_is_auto(description: &str) -> bool {
    description.starts_with("0 = ") || [" 0 = ", "(0 = "].iter().any(|p| description.contains(p))
}

/// The current value of a slider as a number, where it has one.
pub fn number(slider: &Slider, model: &Model, sweep: &SweepRange, settings: &Settings) -> Option<f64> {
    Some(match &slider.target {
        Target::Model(key) => model.get(key).ok()?,
        Target::HarmonicAmplitude(i) => model.harmonics.get(*i)?.amplitude,
        Target::HarmonicPhase(i) => model.harmonics.get(*i)?.phase,
        Target::SweepFrom => sweep.from,
        Target::SweepTo => sweep.to,
        Target::SweepPoints => sweep.points as f64,
        Target::Setting(key) => match settings.get(key).ok()? {
            Value::Float(x) => *x,
            Value::Int(x) => *x as f64,
            _ => return None,
        },
    })
}

/// The value as text, as the panel shows it.
pub fn text(slider: &Slider, model: &Model, sweep: &SweepRange, settings: &Settings) -> String {
    if let Target::Setting(key) = &slider.target {
        if !slider.numeric() {
            return settings.get(key).map(|v| v.to_string()).unwrap_or_default();
        }
    }
    match number(slider, model, sweep, settings) {
        Some(x) if x == 0.0 && slider.zero_is_auto => "auto".into(),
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
        let model = Model::default();
        let settings = backlash::methods::default_settings("hbm").unwrap();
        for s in build(&model, &settings) {
            assert!(s.narrow.chars().count() <= NARROW, "{}: {}", s.name, s.narrow);
        }
        let auto: Vec<String> =
            build(&model, &settings).into_iter().filter(|s| s.zero_is_auto).map(|s| s.name).collect();
        assert_eq!(auto, ["samples", "step", "step max"]);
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
