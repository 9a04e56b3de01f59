//! `branch` and `boundary`: the exact orbits continued in one parameter with their events,
//! and the events continued in two.

use super::args::{BoundaryArgs, BranchArgs, Format};
use super::{build_preset, emit_and_plot, figure_target, initial_state, progress::Progress};
use crate::plot;
use anyhow::Result;
use backlash::continuation::{boundary, branch, ContinuationSettings, EventKind, ParameterRange};
use backlash::format::{to_json, DocumentKind};
use backlash::Control;

/// The continuation settings of `--opt`, with the points at most from the command's own flag
/// (`flag`: `--max-points` for `branch`, `--points` for `boundary`).
pub(super) fn settings(options: &[String], max_points: usize, flag: &str) -> Result<ContinuationSettings> {
    let mut s = ContinuationSettings { max_points, ..ContinuationSettings::default() };
    if !(2..=backlash::continuation::MAX_POINTS).contains(&max_points) {
        anyhow::bail!("{flag} {max_points}: allowed 2 to {}", backlash::continuation::MAX_POINTS);
    }
    let mut given: Vec<&str> = Vec::new();
    for option in options {
        let (key, value) =
            option.split_once('=').ok_or_else(|| anyhow::anyhow!("--opt {option}: expected KEY=VALUE"))?;
        if given.contains(&key.trim()) {
            anyhow::bail!("--opt {}: given twice; give it once", key.trim());
        }
        if key.trim() == "max_points" {
            anyhow::bail!("--opt max_points: the points are {flag} here (one way to set them)");
        }
        given.push(key.trim());
        s.set(key, value)?;
    }
    Ok(s)
}

pub fn run_branch(a: &BranchArgs, control: &Control) -> Result<()> {
    if let Some(preset) = super::train::load(&a.model)? {
        return super::train::run_branch(a, preset, control);
    }
    let target = figure_target(&a.plot, &a.output)?;
    let preset = build_preset(&a.model)?;
    let model = &preset.model;
    let parameter = match &a.param {
        Some(text) => ParameterRange::parse(text, model)?,
        None => ParameterRange::new("omega", preset.sweep.from, preset.sweep.to, model)?,
    };
    let settings = settings(&a.opt, a.max_points, "--max-points")?;
    let initial = initial_state(&a.initial, &preset)?;
    let bar = Progress::start(control, "branch");
    let found = branch(model, &parameter, initial, &settings, control, &|_| {})?;
    bar.finish();
    let figure = target.map(|t| (t, plot::continuation::branch(&found)));
    emit_and_plot(
        || match a.format {
            Format::Json => to_json(DocumentKind::Branch, &found),
            _ => found.to_csv(),
        },
        &a.output,
        figure,
    )
}

pub fn run_boundary(a: &BoundaryArgs, control: &Control) -> Result<()> {
    if let Some(preset) = super::train::load(&a.model)? {
        return super::train::run_boundary(a, preset, control);
    }
    let target = figure_target(&a.plot, &a.output)?;
    let preset = build_preset(&a.model)?;
    let model = &preset.model;
    let kind = EventKind::parse(&a.event)?;
    let (x, y) = (ParameterRange::parse(&a.x, model)?, ParameterRange::parse(&a.y, model)?);
    let settings = settings(&a.opt, a.points, "--points")?;
    let initial = initial_state(&a.initial, &preset)?;
    let bar = Progress::start(control, "boundary");
    let found = boundary(model, kind, &x, &y, initial, &settings, control)?;
    bar.finish();
    let figure = target.map(|t| (t, plot::continuation::boundary(&found, (&x, &y))));
    emit_and_plot(
        || match a.format {
            Format::Json => to_json(DocumentKind::Boundary, &found),
            _ => found.to_csv(),
        },
        &a.output,
        figure,
    )
}
