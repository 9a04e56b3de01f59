//! Harmonic balance's branches over a sweep range: one branch traced from a solution, the
//! branches of twice the period from its doublings, and the cover of the whole range (restarts
//! where a branch ends, the gaps no branch covers and why).

use super::{orbit_series, Hbm, HbmConfig, POLE_GAP, RESTARTS, RESTART_GAP};
use crate::arclength::End;
use crate::control::Control;
use crate::error::{Error, Result};
use crate::hbm::continuation::{reason, trace, BranchHooks, BranchPoint, Course, Stop};
use crate::hbm::coverage::{interval, odd_part_reversed, odd_share, uncovered, Doubled, Found, Traced};
use crate::model::{Model, State};
use crate::response::{BifurcationKind, Curve, SweepPoint};
use crate::solution::Start;
use nalgebra::DVector;

impl Hbm {
    /// Traces one branch from x0 along `course`, streaming its rows; `stop` (given the last
    /// orbit and the next) may end it early.
    pub(super) fn branch(
        &self,
        model: &Model,
        x0: DVector<f64>,
        course: Course,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
        stop: Option<Stop>,
    ) -> Result<Traced> {
        let here = Model { omega: course.start, ..model.clone() };
        let mut balance = self.balance(&here)?;
        let shared = self.balance(&here)?;
        let monodromy = |x: &DVector<f64>, omega: f64| self.monodromy(model, &shared.series(x, omega));
        let mut rows = Vec::new();
        let mut path = Vec::new();
        let mut on_point = |p: &BranchPoint| {
            path.push((p.omega, p.x.clone()));
            let row = SweepPoint::from_series(
                model,
                &shared.series(&p.x, p.omega),
                p.omega,
                Curve::Branch,
                self.config.nu,
                p.stability(model.damping == 0.0),
            );
            sink(&row);
            rows.push(row);
        };
        let mut hooks = BranchHooks { monodromy: &monodromy, on_point: &mut on_point, stop };
        let settings = self.continuation();
        let traced = trace(&mut balance, x0, course, &settings, control, &mut hooks)?;
        let found = traced
            .found
            .into_iter()
            .map(|l| Found { series: shared.series(&l.point.x, l.point.omega), located: l })
            .collect();
        Ok(Traced { rows, path, found, ends: vec![traced.end] })
    }

    /// A branch of the excitation period through the orbit at `omega` that the exact solver
    /// settles on from `initial`, traced from there towards increasing w when `upward` (both
    /// ways when None, the rows then in one arc from its low end). A `restart` of the
    /// continuation starts from any orbit there (the contact guess first) and ends where
    /// `restart` holds (on an earlier branch).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn branch_from(
        &self,
        model: &Model,
        omega: f64,
        upward: Option<bool>,
        (lo, hi): (f64, f64),
        initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
        restart: Option<Stop>,
    ) -> Result<Traced> {
        let here = Model { omega, ..model.clone() };
        let mut balance = self.balance(&here)?;
        let (x0, _) = self.first_solution(&mut balance, &here, initial, restart.is_some(), control)?;
        let stop = restart;
        let course = |upward: bool| Course { start: omega, upward, lo, hi };
        match upward {
            Some(upward) => self.branch(model, x0, course(upward), control, sink, stop),
            None => {
                let quiet = |_: &SweepPoint| {};
                let mut down = self.branch(model, x0.clone(), course(false), control, &quiet, stop)?;
                let up = self.branch(model, x0, course(true), control, &quiet, stop)?;
                down.reverse();
                down.rows.extend(up.rows.into_iter().skip(1));
                down.path.extend(up.path.into_iter().skip(1));
                down.found.extend(up.found);
                down.ends.extend(up.ends);
                down.rows.iter().for_each(sink);
                Ok(down)
            }
        }
    }

    /// The branch of twice the period born at a period doubling: the exact solver settles on
    /// the doubled orbit just past it, harmonic balance with 2 nu converges from there, and the
    /// branch is followed both ways until its sub-harmonic part vanishes (where it rejoins).
    pub(super) fn doubled_branch(
        &self,
        model: &Model,
        pd: &Found,
        (lo, hi): (f64, f64),
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Result<Option<Doubled>> {
        // Sub-harmonic windows are narrow: small steps on the doubled branch.
        let span = hi - lo;
        let doubled = Hbm {
            config: HbmConfig {
                nu: 2 * self.config.nu,
                harmonics: 2 * self.config.harmonics,
                // Twice the harmonics need twice the samples (0 stays 8H).
                samples: 2 * self.config.samples,
                subharmonics: false,
                step: 2e-4,
                step_max: 2e-3,
                ..self.config
            },
        };
        let z = pd.series.state(0.0);
        let nudge = 1e-3 * (z[0].abs() + model.displacement_scale());
        let exact = crate::methods::reference_guess(model)?;
        for side in [1.0, -1.0] {
            let omega = pd.located.point.omega + side * 1e-3 * (hi - lo);
            if omega <= lo || omega >= hi {
                continue;
            }
            let here = Model { omega, ..model.clone() };
            let start = Start { state: [z[0] + nudge, z[1]], ..Start::default() };
            let Ok(s) = exact.steady(&here, &start, control) else { continue };
            if s.period != Some(doubled.config.nu) {
                continue;
            }
            let mut balance = doubled.balance(&here)?;
            let guess = balance.unknowns_from(&orbit_series(&s, doubled.config.nu, doubled.config.harmonics), omega);
            let Ok((x0, _)) = balance.refine(guess, omega, self.config.tolerance, self.newton_iterations()) else {
                continue;
            };
            // No more sub-harmonic than where the branch would stop at once.
            if odd_share(&balance.series(&x0, omega)) < 1e-2 {
                continue;
            }
            // Stop before the pitchfork at the far doubling, where the sub-harmonic part
            // passes through zero: past it the path runs onto the same orbits shifted by one
            // period (odd harmonics negated), the branch a second time.
            let series = |p: &BranchPoint| balance.series(&p.x, p.omega);
            let stop = |a: &BranchPoint, b: &BranchPoint| {
                let (a, b) = (series(a), series(b));
                odd_share(&b) < 1e-2 || odd_part_reversed(&a, &b)
            };
            let quiet = |_: &SweepPoint| {};
            let down_course = Course { start: omega, upward: false, lo, hi };
            let down = doubled.branch(model, x0.clone(), down_course, control, &quiet, Some(&stop))?;
            let up_course = Course { start: omega, upward: true, lo, hi };
            let up = doubled.branch(model, x0, up_course, control, &quiet, Some(&stop))?;
            let ends: Vec<String> = down
                .ends
                .iter()
                .chain(&up.ends)
                .filter_map(reason)
                .map(|r| {
                    format!(
                        "the branch of twice the period from the period doubling at w = {:.6} ends early: {r}",
                        pd.located.point.omega
                    )
                })
                .collect();
            let (mut rows, mut found) = (down.rows, down.found);
            rows.reverse();
            rows.extend(up.rows.into_iter().skip(1));
            found.extend(up.found);
            rows.iter().for_each(sink);
            // A turn at a doubling is that pitchfork, not a fold.
            let near_doubling = |f: &Found| {
                f.located.kind == BifurcationKind::Fold
                    && (rows.first().is_some_and(|r| (r.omega - f.located.point.omega).abs() < 2e-3 * span)
                        || rows.last().is_some_and(|r| (r.omega - f.located.point.omega).abs() < 2e-3 * span))
            };
            found.retain(|f| !near_doubling(f));
            return Ok(Some(Doubled { rows, found, notes: ends }));
        }
        Ok(None)
    }

    /// Branches of the excitation period that cover [lo, hi]: the first from the low end
    /// (the high end unless `upward`) through the orbit the exact solver settles on from
    /// `initial`; where it turns back to its start or ends short of the far end, restarts
    /// from the far end or inside what is left, each ending where it meets an earlier branch.
    /// With them, a note for every part of the range still uncovered, saying why.
    pub(super) fn cover(
        &self,
        model: &Model,
        (lo, hi): (f64, f64),
        upward: bool,
        initial: State,
        control: &Control,
        sink: &(dyn Fn(&SweepPoint) + Sync),
    ) -> Result<(Vec<Traced>, Vec<String>)> {
        let span = hi - lo;
        let reference = model.displacement_scale();
        let start = if upward { lo } else { hi };
        let mut branches =
            vec![self.branch_from(model, start, Some(upward), (lo, hi), initial, control, sink, None)?];
        let mut failed: Vec<((f64, f64), String)> = Vec::new();
        // What ended a branch inside the gap (a, b) (an end's own w lies past its last row).
        let ends_in = |branches: &[Traced], (a, b): (f64, f64)| -> Vec<End> {
            let inside = |w: f64| w >= a - 1e-9 * span && w <= b + 1e-9 * span;
            branches
                .iter()
                .flat_map(|t| &t.ends)
                .filter(|e| match e {
                    End::Stalled { at: w, .. } | End::MaxPoints { at: w, .. } | End::Unbounded { at: w, .. } => {
                        inside(*w)
                    }
                    _ => false,
                })
                .cloned()
                .collect()
        };
        // A gap between two climbs of one pole is the pole itself: no restart there unless it
        // is wide (two poles).
        let worth = |branches: &[Traced], (a, b): (f64, f64)| {
            let ends = ends_in(branches, (a, b));
            let pole = ends.len() >= 2 && ends.iter().all(|e| matches!(e, End::Unbounded { .. }));
            b - a > if pole { POLE_GAP } else { RESTART_GAP } * span
        };
        for _ in 0..RESTARTS {
            let covered: Vec<(f64, f64)> = branches.iter().map(Traced::covers).collect();
            let Some(gap) = uncovered(lo, hi, &covered)
                .into_iter()
                .find(|&g| worth(&branches, g) && !failed.iter().any(|(f, _)| *f == g))
            else {
                break;
            };
            let (omega, way) = if gap.1 >= hi {
                (hi, Some(false))
            } else if gap.0 <= lo {
                (lo, Some(true))
            } else {
                (0.5 * (gap.0 + gap.1), None)
            };
            let earlier = &branches;
            let on_earlier = |_: &BranchPoint, p: &BranchPoint| {
                let unit = reference.max(p.x.amax());
                earlier.iter().any(|b| b.holds(p.omega, &p.x, span, unit))
            };
            let quiet = |_: &SweepPoint| {};
            match self.branch_from(model, omega, way, (lo, hi), initial, control, &quiet, Some(&on_earlier)) {
                Ok(mut next) => {
                    // Rows in one line with the previous branch where they can: its end
                    // nearer in w first.
                    let last = branches.last().and_then(|b| b.rows.last()).map_or(omega, |r| r.omega);
                    let edge = |r: Option<&SweepPoint>| r.map_or(omega, |r| r.omega);
                    if (edge(next.rows.last()) - last).abs() < (edge(next.rows.first()) - last).abs() {
                        next.reverse();
                    }
                    next.rows.iter().for_each(sink);
                    branches.push(next);
                }
                Err(Error::Cancelled) => return Err(Error::Cancelled),
                Err(e) => failed.push((gap, format!("no branch could start at w = {omega:.6} ({})", e.detail()))),
            }
        }
        let covered: Vec<(f64, f64)> = branches.iter().map(Traced::covers).collect();
        let notes = uncovered(lo, hi, &covered)
            .into_iter()
            .map(|(a, b)| {
                let mut why: Vec<String> = ends_in(&branches, (a, b)).iter().filter_map(reason).collect();
                why.extend(failed.iter().filter(|(g, _)| g.0 < b && g.1 > a).map(|(_, m)| m.clone()));
                if why.is_empty() {
                    why.push(if worth(&branches, (a, b)) {
                        format!("no branch reaches into it within {RESTARTS} restarts")
                    } else {
                        "no branch reaches into it, and it is narrower than a restart is worth".into()
                    });
                }
                format!("w from {} not covered: {}", interval(a, b), why.join("; "))
            })
            .collect();
        Ok((branches, notes))
    }
}
