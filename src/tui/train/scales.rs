//! The y scales of a train's charts: which charts each view draws, and the keys of the scale
//! popup (`y`), on [`crate::tui::scales`] as the gear pair's view has them.

use super::{TrainApp, TrainPopup, TrainView};
use crate::tui::keymap::Action;
use crate::tui::scales::{self, Chart, Next, Values, YScales};
use ratatui::crossterm::event::KeyEvent;

const MAIN: &[Chart] = &[
    Chart::new("train-time", "u(t)", Values::Linear),
    Chart::new("train-frequency", "A(ω)", Values::Magnitude),
    Chart::new("train-phase", "phase plane u'", Values::Linear),
];
const BRANCH: &[Chart] = &[
    Chart::new("train-time", "u(t)", Values::Linear),
    Chart::new("train-branch", "branch A(ω)", Values::Magnitude),
    Chart::new("train-phase", "phase plane u'", Values::Linear),
];
const GEAR: &[Chart] = &[Chart::new("train-restoring", "k fs(u), every clearance", Values::Linear)];
const COMPARE: &[Chart] = &[Chart::new("train-compare", "responses A(ω)", Values::Magnitude)];
const POINCARE: &[Chart] = &[Chart::new("train-section", "section u'", Values::Linear)];
const BIFURCATION: &[Chart] = &[
    Chart::new("train-diagram-up", "up sweep u", Values::Linear),
    Chart::new("train-diagram-down", "down sweep u", Values::Linear),
];

impl TrainApp {
    /// The charts of the view, top left first, as their plots are named.
    pub fn charts(&self) -> &'static [Chart] {
        match self.view {
            TrainView::Main if self.branch_shown() => BRANCH,
            TrainView::Main => MAIN,
            TrainView::Gear => GEAR,
            TrainView::Compare => COMPARE,
            TrainView::Poincare => POINCARE,
            TrainView::Bifurcation => BIFURCATION,
            // The map's y axis is a scalar of the train: its axes are typed (`=`).
            TrainView::Map => &[],
        }
    }

    pub fn y_scales(&self) -> &YScales {
        &self.y_scales
    }

    pub(super) fn open_scales(&mut self) {
        self.popup = Some(TrainPopup::Scales { selected: 0 });
    }

    /// A key of the scale popup, on chart `selected` of the view.
    pub(super) fn scales_key(&mut self, selected: usize, action: Option<Action>, key: &KeyEvent) {
        let charts = self.charts();
        let (next, said) = scales::key(&mut self.y_scales, charts, selected, action, key);
        self.scales_go(selected, next);
        if said.is_some() {
            self.status.message = said;
        }
    }

    /// Bounds typed for chart `selected`: taken, or refused with the typing kept.
    pub(super) fn scale_bounds(&mut self, selected: usize, text: String) {
        let charts = self.charts();
        let (next, said) = scales::typed(&mut self.y_scales, charts, selected, text);
        self.scales_go(selected, next);
        self.status.message = Some(said);
    }

    fn scales_go(&mut self, selected: usize, next: Next) {
        self.popup = match next {
            Next::Chart(selected) => Some(TrainPopup::Scales { selected }),
            Next::Typing(text) => Some(TrainPopup::ScaleBounds { selected, text }),
            Next::Closed => None,
        };
    }
}
