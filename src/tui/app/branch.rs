//! The exact branch in the frequency chart (`w`): asked of the curve lane instead of the
//! sweeps (they stay held, so switching back recomputes nothing), its rows drawn as they
//! come, held per key; and what the readout says of it at the current w.

use super::results::Cache;
use super::{App, View};
use crate::tui::jobs::{BranchKey, Request};
use backlash::continuation::{Branch, BranchRow, Event, EventKind};

/// The branches held, and the rows of the one under way.
#[derive(Debug, Clone)]
pub struct BranchResults {
    held: Cache<BranchKey, Result<Branch, String>>,
    streamed: Option<(BranchKey, Vec<BranchRow>)>,
}

impl Default for BranchResults {
    fn default() -> Self {
        BranchResults { held: Cache::new(4), streamed: None }
    }
}

impl BranchResults {
    pub fn held(&self, key: &BranchKey) -> bool {
        self.held.get(key).is_some()
    }
    /// A branch is asked for: its rows start again.
    pub fn start(&mut self, key: &BranchKey) {
        self.streamed = Some((key.clone(), Vec::new()));
    }
    pub fn row(&mut self, row: BranchRow) {
        if let Some((_, rows)) = &mut self.streamed {
            rows.push(row);
        }
    }
    pub fn done(&mut self, key: BranchKey, found: Result<Branch, String>) {
        self.streamed = None;
        self.held.insert(key, found);
    }
}

/// The exact branch the chart shows: whole, or its rows so far.
#[derive(Debug, Clone, Copy)]
pub struct BranchShown<'a> {
    pub rows: &'a [BranchRow],
    pub branch: Option<&'a Branch>,
    pub error: Option<&'a str>,
}

/// Orbits of the branch at one w: how many, and how many of them are stable.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OrbitsAt {
    /// Orbits of the period of the branch followed from the start.
    pub orbits: usize,
    pub stable: usize,
    /// That period, in excitation periods.
    pub period: u32,
    /// Orbits of other periods (branches followed from a doubling or from the far end), as
    /// (period, how many), by period.
    pub others: Vec<(u32, usize)>,
}

/// What an event is called where room is short.
pub fn event_word(kind: EventKind) -> &'static str {
    match kind {
        EventKind::Fold => "fold",
        EventKind::PeriodDoubling => "doubling",
        EventKind::NeimarkSacker => "Neimark-Sacker",
        EventKind::GrazingDrive => "grazing b+",
        EventKind::GrazingBack => "grazing b-",
        EventKind::StageBoundary => "stage",
    }
}

impl App {
    pub fn branch_key(&self) -> BranchKey {
        BranchKey::new(&self.model, self.sweep, self.initial)
    }

    /// The frequency chart shows the exact branch instead of the sweeps (`w`; the compare
    /// view has no such chart and keeps its sweeps).
    pub fn branch_shown(&self) -> bool {
        self.show_branch && self.view != View::Compare
    }

    /// The branch at the current inputs has failed, for good.
    pub fn branch_failed(&self) -> bool {
        self.exact_branch().is_some_and(|b| b.error.is_some())
    }

    /// `w`: the exact branch or the sweeps in the frequency chart.
    pub fn toggle_branch(&mut self) {
        self.show_branch = !self.show_branch;
        let tail = if self.view == View::Compare { " (in the main view)" } else { "" };
        self.message(if self.show_branch {
            format!("frequency chart: the exact branch, stable and unstable, with its folds and grazings{tail} (w: the sweeps)")
        } else {
            "frequency chart: the sweeps of the selected method".to_string()
        });
    }

    /// What the curve lane is asked while the branch is shown (the compare view keeps its
    /// sweeps).
    pub(super) fn branch_request(&self) -> Option<Request> {
        self.branch_shown().then(|| Request::Branch(self.branch_key()))
    }

    /// The exact branch for the current inputs: whole, or so far while the lane computes it.
    pub fn exact_branch(&self) -> Option<BranchShown<'_>> {
        let key = self.branch_key();
        let r = &self.results.branches;
        if let Some(found) = r.held.get(&key) {
            return Some(match found {
                Ok(b) => BranchShown { rows: &b.rows, branch: Some(b), error: None },
                Err(e) => BranchShown { rows: &[], branch: None, error: Some(e) },
            });
        }
        let (k, rows) = r.streamed.as_ref()?;
        (*k == key).then_some(BranchShown { rows, branch: None, error: None })
    }

    /// The events of the whole branch, in order of w.
    pub fn branch_events(&self) -> Vec<&Event> {
        let mut events: Vec<&Event> =
            self.exact_branch().and_then(|b| b.branch).map(|b| b.events.iter().collect()).unwrap_or_default();
        events.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
        events
    }

    /// The orbits of the whole branch at w: where a segment between two rows of one followed
    /// branch spans it, or where such a branch ends. A row where the branch turns stands at
    /// its own fold's located value, so that the short stretch between that row and the fold
    /// counts too (with the stability of the side it is on).
    pub fn orbits_at(&self, w: f64) -> Option<OrbitsAt> {
        let branch = self.exact_branch()?.branch?;
        let rows = &branch.rows;
        let same_part = |i: usize, j: usize| rows[i].branch == rows[j].branch;
        let located = located_turns(branch);
        let at_fold = |k: usize| located[k] != rows[k].parameter;
        let period = rows.first().and_then(|r| r.point.period).unwrap_or(1);
        let mut out = OrbitsAt { orbits: 0, stable: 0, period, others: Vec::new() };
        let mut count = |row: &BranchRow, stable: bool| {
            let p = row.point.period.unwrap_or(period);
            if p == period {
                out.orbits += 1;
                out.stable += usize::from(stable);
            } else {
                match out.others.iter_mut().find(|(q, _)| *q == p) {
                    Some((_, n)) => *n += 1,
                    None => out.others.push((p, 1)),
                }
            }
        };
        let stable = |k: usize| rows[k].point.stable == Some(true);
        for k in 1..rows.len() {
            let (pa, pb) = (located[k - 1], located[k]);
            let (lo, hi) = (pa.min(pb), pa.max(pb));
            // Each crossing once: the segment holds w at its start or strictly inside it.
            let spans_w = same_part(k - 1, k) && lo < hi && (pa == w || (lo < w && w < hi));
            if spans_w {
                // The orbit at a fold itself has a multiplier 1: not stable.
                let marginal = (pa == w && at_fold(k - 1)) || (pb == w && at_fold(k));
                let side = if at_fold(k - 1) {
                    stable(k)
                } else if at_fold(k) {
                    stable(k - 1)
                } else {
                    stable(k - 1) && stable(k)
                };
                count(&rows[k - 1], side && !marginal);
            }
        }
        // Where a followed branch ends at w.
        for k in 0..rows.len() {
            let last = k + 1 == rows.len() || !same_part(k, k + 1);
            if last && located[k] == w {
                count(&rows[k], stable(k));
            }
        }
        out.others.sort_unstable();
        Some(out)
    }
}

/// The rows' parameters, each row where a followed branch turns moved to the fold located
/// there: the nearest fold of the same branch on the side it turns toward (each fold once),
/// within the two steps beside it.
fn located_turns(branch: &Branch) -> Vec<f64> {
    let rows = &branch.rows;
    let mut located: Vec<f64> = rows.iter().map(|r| r.parameter).collect();
    let mut folds: Vec<&Event> = branch.events.iter().filter(|e| e.kind == EventKind::Fold).collect();
    for k in 1..rows.len().saturating_sub(1) {
        let (before, here, after) = (rows[k - 1].parameter, rows[k].parameter, rows[k + 1].parameter);
        let one_part = rows[k - 1].branch == rows[k].branch && rows[k].branch == rows[k + 1].branch;
        if !one_part || (here - before) * (after - here) >= 0.0 {
            continue;
        }
        let reach = (here - before).abs() + (after - here).abs();
        // The fold lies at or beyond the turning row, toward where the branch turned.
        let toward = (here - before).signum();
        let beyond = |p: f64| (p - here) * toward >= -1e-9 * reach && (p - here).abs() <= reach;
        let nearest = folds
            .iter()
            .enumerate()
            .filter(|(_, e)| e.orbit.branch == rows[k].branch && beyond(e.parameter))
            .min_by(|(_, a), (_, b)| (a.parameter - here).abs().total_cmp(&(b.parameter - here).abs()))
            .map(|(i, _)| i);
        if let Some(i) = nearest {
            located[k] = folds.remove(i).parameter;
        }
    }
    located
}
