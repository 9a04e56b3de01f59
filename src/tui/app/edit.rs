//! Edits through the sliders: values within their ranges, the model checked before it is
//! taken, choices cycled, and items of the model's lists added and removed. An edit that
//! leaves everything as it was changes nothing (and so asks for no computation).

use super::{App, Popup};
use crate::tui::sliders::{self, Group, Scale, Target, CLEARANCE_WORDS, MESH_WORDS};
use backlash::methods::Value;
use backlash::model::{ContactStage, CosineTerm, Harmonic, MeshStiffness, Side, DEFAULT_CONTACT_RATIO};
use backlash::Model;

/// ORDER:AMPLITUDE[:PHASE] of a harmonic or a term, or SIDE:AT:STIFFNESS of a stage.
enum Item {
    Term(u32, f64, f64),
    Stage(ContactStage),
}

fn parse_item(group: Group, text: &str) -> Result<Item, String> {
    let fields: Vec<&str> = text.split(':').map(str::trim).collect();
    let number = |s: &str, what: &str| -> Result<f64, String> {
        s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("{what} `{s}` is not a number"))
    };
    let expected = || format!("type {}", group.syntax());
    match group {
        Group::Stages => {
            let [side, at, stiffness] = fields[..] else { return Err(expected()) };
            let side = match side {
                "drive" => Side::Drive,
                "back" => Side::Back,
                other => return Err(format!("side `{other}` is not drive or back")),
            };
            Ok(Item::Stage(ContactStage { side, at: number(at, "AT")?, stiffness: number(stiffness, "STIFFNESS")? }))
        }
        _ => {
            if !(2..=3).contains(&fields.len()) {
                return Err(expected());
            }
            let order = fields[0].parse::<u32>().map_err(|_| format!("order `{}` is not a whole number", fields[0]))?;
            let phase = fields.get(2).map_or(Ok(0.0), |p| number(p, "PHASE"))?;
            Ok(Item::Term(order, number(fields[1], "AMPLITUDE")?, phase))
        }
    }
}

impl App {
    /// Applies `edit` to a copy of the model and takes it where it is valid and different;
    /// true when the model changed.
    pub(super) fn edit_model(&mut self, edit: impl FnOnce(&mut Model) -> Result<(), String>) -> bool {
        let mut next = self.model.clone();
        match edit(&mut next).and_then(|()| next.validate().map_err(|e| e.to_string())) {
            Ok(()) if next != self.model => {
                self.model = next;
                true
            }
            Ok(()) => false,
            Err(e) => {
                self.message(e);
                false
            }
        }
    }

    /// Sets slider `index` to `value`, enforcing its range with a message.
    pub(super) fn set_number(&mut self, index: usize, value: f64) {
        let slider = self.sliders[index].clone();
        let clamped = value.clamp(slider.min, slider.max);
        if clamped != value {
            self.message(format!(
                "{} ({}) stays within {} .. {}",
                slider.name,
                slider.symbol,
                sliders::format_number(slider.min),
                sliders::format_number(slider.max)
            ));
        }
        let x = clamped;
        let term = |terms: &mut Vec<CosineTerm>, i: usize, amplitude: bool| -> Result<(), String> {
            let t = terms.get_mut(i).ok_or("no such term")?;
            *(if amplitude { &mut t.amplitude } else { &mut t.phase }) = x;
            Ok(())
        };
        let mesh = |m: &mut Model, i: usize, amplitude: bool| match &mut m.mesh {
            MeshStiffness::Fourier(terms) => term(terms, i, amplitude),
            _ => Err("k(t) is not a Fourier series".to_string()),
        };
        match &slider.target {
            Target::Model(key) => {
                self.edit_model(|m| m.set(key, x).map_err(|e| e.to_string()));
            }
            Target::HarmonicAmplitude(i) | Target::HarmonicPhase(i) => {
                let amplitude = matches!(slider.target, Target::HarmonicAmplitude(_));
                self.edit_model(|m| {
                    let h = m.harmonics.get_mut(*i).ok_or("no such harmonic")?;
                    *(if amplitude { &mut h.amplitude } else { &mut h.phase }) = x;
                    Ok(())
                });
            }
            Target::StageAt(i) | Target::StageStiffness(i) => {
                let at = matches!(slider.target, Target::StageAt(_));
                self.edit_model(|m| {
                    let s = m.stages.get_mut(*i).ok_or("no such stage")?;
                    *(if at { &mut s.at } else { &mut s.stiffness }) = x;
                    Ok(())
                });
            }
            Target::MeshAmplitude(i) => {
                self.edit_model(|m| mesh(m, *i, true));
            }
            Target::MeshPhase(i) => {
                self.edit_model(|m| mesh(m, *i, false));
            }
            Target::ErrorAmplitude(i) => {
                self.edit_model(|m| term(&mut m.transmission_error, *i, true));
            }
            Target::ErrorPhase(i) => {
                self.edit_model(|m| term(&mut m.transmission_error, *i, false));
            }
            Target::Initial(k) => self.initial[*k] = x,
            Target::SweepFrom => self.sweep.from = x.min(self.sweep.to - 0.01).max(slider.min),
            Target::SweepTo => self.sweep.to = x.max(self.sweep.from + 0.01).min(slider.max),
            Target::SweepPoints => self.sweep.points = x.round() as usize,
            Target::Setting(key) => {
                let v = if slider.scale == Scale::Integer { Value::Int(x.round() as i64) } else { Value::Float(x) };
                if let Err(e) = self.settings[self.method].set_value(key, v) {
                    self.message(e.to_string());
                }
            }
            Target::Clearance | Target::MeshKind | Target::Add(_) => {}
        }
    }

    /// Moves the focused slider by `steps` (10 = coarse).
    pub(super) fn adjust(&mut self, steps: i32) {
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        match &slider.scale {
            Scale::Choice(words) => {
                let current = sliders::choice(&slider, &self.values()).unwrap_or_default();
                let i = words.iter().position(|w| *w == current).unwrap_or(0) as i32;
                let next = words[(i + steps.signum()).rem_euclid(words.len() as i32) as usize];
                self.choose(&slider.target, next);
            }
            Scale::List => {
                let Target::Setting(key) = slider.target else { return };
                let Ok(Value::IntList(mut list)) = self.settings[self.method].get(key).cloned() else { return };
                let stride = if list.len() >= 2 { list[list.len() - 1] - list[list.len() - 2] } else { 1 };
                if steps > 0 {
                    let next = list.last().copied().unwrap_or(0) + stride.max(1);
                    if next as f64 <= slider.max {
                        list.push(next);
                    }
                } else if list.len() > 1 {
                    list.pop();
                }
                let text: Vec<String> = list.iter().map(|x| x.to_string()).collect();
                if let Err(e) = self.settings[self.method].set(key, &text.join(",")) {
                    self.message(e.to_string());
                }
            }
            Scale::Add => {}
            _ => {
                let current = sliders::number(&slider, &self.values()).unwrap_or(0.0);
                let next = sliders::stepped(&slider, current, steps);
                self.set_number(self.focus, next);
            }
        }
    }

    /// Takes a word of a choice row.
    fn choose(&mut self, target: &Target, word: &str) {
        match target {
            Target::Setting(key) => {
                if let Err(e) = self.settings[self.method].set(key, word) {
                    self.message(e.to_string());
                }
            }
            Target::Clearance => {
                let asymmetric = word == CLEARANCE_WORDS[1];
                if !asymmetric && self.model.drive_clearance != self.model.back_clearance {
                    let b = self.model.drive_clearance;
                    self.edit_model(|m| m.set("half_backlash", b).map_err(|e| e.to_string()));
                    self.message(format!("symmetric: b- = b+ = {}", sliders::format_number(b)));
                }
                self.asymmetric = asymmetric;
                self.rebuild_sliders();
            }
            Target::MeshKind => {
                let mesh = match word {
                    "fourier" => MeshStiffness::Fourier(vec![CosineTerm { order: 1, amplitude: 0.1, phase: 0.0 }]),
                    "rectangular" => {
                        MeshStiffness::Rectangular { contact_ratio: DEFAULT_CONTACT_RATIO, stiffness_ratio: 1.5 }
                    }
                    _ => MeshStiffness::Constant,
                };
                if MESH_WORDS.contains(&word) {
                    self.edit_model(|m| {
                        m.mesh = mesh;
                        Ok(())
                    });
                    self.rebuild_sliders();
                } else {
                    self.message(format!("k(t) is one of {}", MESH_WORDS.join(", ")));
                }
            }
            _ => {}
        }
    }

    /// Applies typed text to the focused slider.
    pub(super) fn apply_text(&mut self, text: &str) {
        let Some(slider) = self.sliders.get(self.focus).cloned() else { return };
        if let Scale::Choice(_) | Scale::List = slider.scale {
            if let Target::Setting(key) = slider.target {
                if let Err(e) = self.settings[self.method].set(key, text) {
                    self.message(e.to_string());
                }
            } else {
                self.choose(&slider.target, text.trim());
            }
            return;
        }
        // `auto` or `off` is how the panel shows 0 of such a setting, so it may be typed back.
        let number = if slider.zero_word == Some(text.trim()) { Ok(0.0) } else { text.trim().parse::<f64>() };
        match number {
            Ok(x) if x.is_finite() => {
                if x < slider.min || x > slider.max {
                    self.message(format!(
                        "{} must be within {} .. {}; {} was not applied",
                        slider.symbol,
                        sliders::format_number(slider.min),
                        sliders::format_number(slider.max),
                        text.trim()
                    ));
                } else {
                    self.set_number(self.focus, x);
                }
            }
            _ => self.message(format!("`{}` is not a number", text.trim())),
        }
    }

    /// `+` on a row of a group (or its add row): asks for the item to add.
    pub(super) fn ask_item(&mut self) {
        match self.sliders.get(self.focus).and_then(|s| s.target.group()) {
            Some((group, _)) => self.popup = Some(Popup::Add { group, text: String::new() }),
            None => self.message("+ adds to a list: select a harmonic, a stage, a k(t) or e(t) term, or its add row"),
        }
    }

    /// Adds a typed item to its group.
    pub(super) fn add_item(&mut self, group: Group, text: &str) {
        let item = match parse_item(group, text) {
            Ok(item) => item,
            Err(e) => return self.message(format!("{}: {e}", group.noun())),
        };
        let added = self.edit_model(|m| {
            let fresh = |orders: Vec<u32>, order: u32| {
                if orders.contains(&order) {
                    Err(format!("order {order} is there already: change its amplitude"))
                } else {
                    Ok(())
                }
            };
            match (group, item) {
                (Group::Stages, Item::Stage(stage)) => m.stages.push(stage),
                (Group::Excitation, Item::Term(order, amplitude, phase)) => {
                    fresh(m.harmonics.iter().map(|h| h.order).collect(), order)?;
                    m.harmonics.push(Harmonic { order, amplitude, phase });
                    m.harmonics.sort_by_key(|h| h.order);
                }
                (Group::Mesh, Item::Term(order, amplitude, phase)) => {
                    let mut terms = match &m.mesh {
                        MeshStiffness::Fourier(terms) => terms.clone(),
                        _ => Vec::new(),
                    };
                    fresh(terms.iter().map(|t| t.order).collect(), order)?;
                    terms.push(CosineTerm { order, amplitude, phase });
                    terms.sort_by_key(|t| t.order);
                    m.mesh = MeshStiffness::Fourier(terms);
                }
                (Group::Error, Item::Term(order, amplitude, phase)) => {
                    fresh(m.transmission_error.iter().map(|t| t.order).collect(), order)?;
                    m.transmission_error.push(CosineTerm { order, amplitude, phase });
                    m.transmission_error.sort_by_key(|t| t.order);
                }
                _ => return Err("not an item of this list".into()),
            }
            Ok(())
        });
        if added {
            self.rebuild_sliders();
            self.message(format!("added {} {}", group.noun(), text.trim()));
        }
    }

    /// `-` on an item's row: removes the item.
    pub(super) fn remove_item(&mut self) {
        let Some((group, Some(i))) = self.sliders.get(self.focus).and_then(|s| s.target.group()) else {
            return self.message("- removes a harmonic, a stage or a term: select one of its rows");
        };
        let removed = self.edit_model(|m| {
            match group {
                Group::Excitation => {
                    m.harmonics.remove(i);
                }
                Group::Stages => {
                    m.stages.remove(i);
                }
                Group::Error => {
                    m.transmission_error.remove(i);
                }
                Group::Mesh => {
                    if let MeshStiffness::Fourier(terms) = &mut m.mesh {
                        terms.remove(i);
                        if terms.is_empty() {
                            m.mesh = MeshStiffness::Constant;
                        }
                    }
                }
            }
            Ok(())
        });
        if removed {
            self.rebuild_sliders();
            self.message(format!("removed {}", group.noun()));
        }
    }
}
