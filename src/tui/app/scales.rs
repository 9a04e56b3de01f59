//! The y scales of the gear pair's charts: which charts each view draws, and the keys of the
//! scale popup (`y`). The scales themselves are [`crate::tui::scales`]'s, shared with a train.

use super::{App, Popup, View};
use crate::tui::keymap::{Action, Trigger};
use crate::tui::scales::{self, Chart, Next, Values, YScales};
use ratatui::crossterm::event::KeyEvent;

const MAIN: &[Chart] = &[
    Chart::new("time", "d(t)", Values::Linear),
    Chart::new("spectrum", "spectrum |D|", Values::Decades),
    Chart::new("frequency", "A(ω)", Values::Magnitude),
    Chart::new("phase", "phase plane d'", Values::Linear),
];
const COMPARE: &[Chart] = &[
    Chart::new("compare", "orbits d(t)", Values::Linear),
    Chart::new("harmonics", "harmonics |D_k|", Values::Magnitude),
    Chart::new("responses", "responses A(ω)", Values::Magnitude),
];
const POINCARE: &[Chart] = &[Chart::new("section", "section d'", Values::Linear)];
const BIFURCATION: &[Chart] = &[
    Chart::new("diagram up", "up sweep d", Values::Linear),
    Chart::new("diagram down", "down sweep d", Values::Linear),
];
const GEAR: &[Chart] = &[
    Chart::new("restoring", "fs(u)", Values::Linear),
    Chart::new("mesh", "k(t)", Values::Linear),
    Chart::new("error", "e(t)", Values::Linear),
];

impl App {
    /// The charts of the view, top left first, as their plots are named.
    pub fn charts(&self) -> &'static [Chart] {
        match self.view {
            View::Main => MAIN,
            View::Compare => COMPARE,
            View::Poincare => POINCARE,
            View::Bifurcation => BIFURCATION,
            View::Gear => GEAR,
            // The map's y axis is a parameter: its axes are typed (`=`).
            View::Map => &[],
        }
    }

    pub fn y_scales(&self) -> &YScales {
        &self.y_scales
    }

    pub(super) fn open_scales(&mut self) {
        if self.charts().is_empty() {
            self.message("this view has no chart with a y scale to set (the map's axes are typed with =)");
        } else {
            self.popup = Some(Popup::Scales { selected: 0 });
        }
    }

    /// A key of the scale popup, on chart `selected` of the view.
    pub(super) fn scales_key(&mut self, selected: usize, action: Option<(Action, Trigger)>, key: &KeyEvent) {
        let charts = self.charts();
        let (next, said) = scales::key(&mut self.y_scales, charts, selected, action.map(|a| a.0), key);
        self.scales_go(selected, next);
        if let Some(said) = said {
            self.message(said);
        }
    }

    /// Bounds typed for chart `selected`: taken, or refused with the typing kept.
    pub(super) fn scale_bounds(&mut self, selected: usize, text: String) {
        let charts = self.charts();
        let (next, said) = scales::typed(&mut self.y_scales, charts, selected, text);
        self.scales_go(selected, next);
        self.message(said);
    }

    fn scales_go(&mut self, selected: usize, next: Next) {
        self.popup = match next {
            Next::Chart(selected) => Some(Popup::Scales { selected }),
            Next::Typing(text) => Some(Popup::ScaleBounds { selected, text }),
            Next::Closed => None,
        };
    }
}
