//! The branch and the boundary as CSV (`backlash.branch/2`, `backlash.boundary/2`,
//! docs/FORMATS.md): what `backlash branch` and `backlash boundary` write and the view's
//! export. Every column has its own name: the continued parameter is `parameter` (its key in
//! a `# parameter:` line), a boundary's two are `x` and `y` (`# x:` and `# y:`), so that a
//! sweep's `omega` or an orbit's `amplitude` never comes twice.

use super::{Boundary, Branch, CurveEnd, EventKind};
use crate::format::{csv_number as number, DocumentKind, Table};
use crate::response::SWEEP_COLUMNS;

impl Branch {
    /// The branch as CSV: the parameter, the branch's number, a sweep's columns and the
    /// multipliers; then the events and the ends as `#` lines.
    pub fn to_csv(&self) -> String {
        let b = self;
        let mut table = Table::new(Some(DocumentKind::Branch));
        table.comment(&format!("parameter: {}", b.key));
        let extra = ["mu1_re", "mu1_im", "mu2_re", "mu2_im"];
        table.row(["parameter", "branch"].into_iter().chain(SWEEP_COLUMNS.iter().copied()).chain(extra));
        for r in &b.rows {
            let mu = r.multipliers;
            let head = [number(r.parameter), r.branch.to_string()];
            let tail = [mu[0][0], mu[0][1], mu[1][0], mu[1][1]].map(number);
            table.row(head.into_iter().chain(r.point.csv_fields()).chain(tail));
        }
        table.comment("events: kind,parameter,amplitude,period,stability,regime,knot,time");
        for e in &b.events {
            let p = &e.orbit.point;
            // The orbit at a fold or a doubling has a multiplier on the unit circle: neither
            // stable nor unstable, it is the event's own.
            let stability = match e.kind {
                EventKind::Fold | EventKind::PeriodDoubling => e.kind.as_str(),
                _ => p.stability.map_or("", |s| s.as_str()),
            };
            let fields = [
                e.kind.as_str().to_string(),
                number(e.parameter),
                number(p.amplitude),
                p.period.map_or(String::new(), |n| n.to_string()),
                stability.to_string(),
                p.rattle.regime.as_str().to_string(),
                e.knot.map_or(String::new(), number),
                e.time.map_or(String::new(), number),
            ];
            table.comment(&fields.join(","));
        }
        for end in &b.ends {
            table.comment(&format!("end: {end}"));
        }
        table.finish()
    }
}

impl Boundary {
    /// The curves as CSV: one row per curve point, then each curve's two ends and the seeds as
    /// `#` lines.
    pub fn to_csv(&self) -> String {
        let mut table = Table::new(Some(DocumentKind::Boundary));
        table.comment(&format!("x: {}", self.x_key)).comment(&format!("y: {}", self.y_key));
        table.row(["curve", "event", "knot", "x", "y", "amplitude", "period", "regime", "d0", "v0", "time"]);
        for (i, c) in self.curves.iter().enumerate() {
            for p in &c.points {
                table.row([
                    i.to_string(),
                    c.event.as_str().to_string(),
                    c.knot.map_or(String::new(), number),
                    number(p.x),
                    number(p.y),
                    number(p.amplitude),
                    p.period.to_string(),
                    p.regime.as_str().to_string(),
                    number(p.state[0]),
                    number(p.state[1]),
                    p.time.map_or(String::new(), number),
                ]);
            }
        }
        for (i, c) in self.curves.iter().enumerate() {
            table.comment(&format!("curve {i}: ends {} and {}", c.ends[0], c.ends[1]));
        }
        table.comment(&format!("seeds: {} events on the seeding branches", self.seeds));
        table.finish()
    }
}

impl std::fmt::Display for CurveEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            CurveEnd::Window => write!(f, "window"),
            CurveEnd::Cusp => write!(f, "cusp"),
            CurveEnd::Closed => write!(f, "closed"),
            CurveEnd::Degenerate(why) => write!(f, "degenerate ({why})"),
            CurveEnd::Stopped(why) => write!(f, "stopped ({why})"),
        }
    }
}
