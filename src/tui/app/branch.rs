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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OrbitsAt {
    pub orbits: usize,
    pub stable: usize,
    /// The orbits' period in excitation periods (the branch's own).
    pub period: u32,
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

    /// The frequency chart shows the exact branch instead of the sweeps.
    pub fn branch_shown(&self) -> bool {
        self.show_branch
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
        (self.show_branch && self.view != View::Compare).then(|| Request::Branch(self.branch_key()))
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

    /// The orbits of the whole branch at w: where a segment between two rows spans it. A
    /// row where the branch turns stands at its fold's located value, so that the short
    /// stretch between the last row and the fold counts too.
    pub fn orbits_at(&self, w: f64) -> Option<OrbitsAt> {
        let branch = self.exact_branch()?.branch?;
        let rows = &branch.rows;
        let folds: Vec<f64> = branch.events.iter().filter(|e| e.kind == EventKind::Fold).map(|e| e.parameter).collect();
        let mut at: Vec<f64> = rows.iter().map(|r| r.parameter).collect();
        let mut fold = vec![false; rows.len()];
        for k in 1..rows.len().saturating_sub(1) {
            let (before, here, after) = (rows[k - 1].parameter, rows[k].parameter, rows[k + 1].parameter);
            let same = rows[k - 1].branch == rows[k].branch && rows[k].branch == rows[k + 1].branch;
            if same && (here - before) * (after - here) < 0.0 {
                let reach = (here - before).abs() + (after - here).abs();
                let nearest = folds.iter().copied().min_by(|a, b| (a - here).abs().total_cmp(&(b - here).abs()));
                if let Some(p) = nearest.filter(|f| (f - here).abs() <= reach) {
                    at[k] = p;
                    fold[k] = true;
                }
            }
        }
        let period = rows.first().and_then(|r| r.point.period).unwrap_or(1);
        let mut out = OrbitsAt { orbits: 0, stable: 0, period };
        for k in 1..rows.len() {
            let (a, b) = (&rows[k - 1], &rows[k]);
            let (pa, pb) = (at[k - 1], at[k]);
            // Each crossing once: the segment holds w at its start or strictly inside it.
            let (lo, hi) = (pa.min(pb), pa.max(pb));
            let inside = a.branch == b.branch && lo < hi && (pa == w || (lo < w && w < hi && pb != w));
            if inside {
                // The orbit at a fold itself has a multiplier 1: not stable.
                let marginal = (pa == w && fold[k - 1]) || (pb == w && fold[k]);
                out.orbits += 1;
                out.stable += usize::from(!marginal && a.point.stable == Some(true) && b.point.stable == Some(true));
            }
        }
        // The branch's last row where it ends at w.
        if let Some(last) = rows.last().filter(|_| at.last() == Some(&w)) {
            out.orbits += 1;
            out.stable += usize::from(last.point.stable == Some(true));
        }
        Some(out)
    }
}
