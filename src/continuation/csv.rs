//! The branch and the boundary as CSV (`backlash.branch/2`, `backlash.boundary/2`,
//! docs/FORMATS.md): what `backlash branch` and `backlash boundary` write and the view's
//! export. Every column has its own name: the continued parameter is `parameter` (its key in
//! a `# parameter:` line), a boundary's two are `x` and `y` (`# x:` and `# y:`), so that a
//! sweep's `omega` or an orbit's `amplitude` never comes twice.

use super::{Boundary, Branch, CurveEnd, EventKind};
use crate::format::Kind;
use crate::response::SWEEP_COLUMNS;

fn number(x: f64) -> String {
    format!("{x:?}")
}

impl Branch {
    /// The branch as CSV: the parameter, the branch's number, a sweep's columns and the
    /// multipliers; then the events and the ends as `#` lines.
    pub fn to_csv(&self) -> String {
        let b = self;
        let mut out = Kind::Branch.csv_line()
            + &format!("# parameter: {}\n", b.key)
            + &format!("parameter,branch,{},mu1_re,mu1_im,mu2_re,mu2_im\n", SWEEP_COLUMNS.join(","));
        for r in &b.rows {
            let mu = r.multipliers;
            out.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                number(r.parameter),
                r.branch,
                r.point.csv_fields().join(","),
                number(mu[0][0]),
                number(mu[0][1]),
                number(mu[1][0]),
                number(mu[1][1])
            ));
        }
        out.push_str("# events: kind,parameter,amplitude,period,stability,regime,knot,time\n");
        for e in &b.events {
            let p = &e.orbit.point;
            // The orbit at a fold or a doubling has a multiplier on the unit circle: neither
            // stable nor unstable, it is the event's own.
            let stability = match e.kind {
                EventKind::Fold | EventKind::PeriodDoubling => e.kind.as_str(),
                _ => p.stability.map_or("", |s| s.as_str()),
            };
            out.push_str(&format!(
                "# {},{},{},{},{},{},{},{}\n",
                e.kind.as_str(),
                number(e.parameter),
                number(p.amplitude),
                p.period.map_or(String::new(), |n| n.to_string()),
                stability,
                p.rattle.regime.as_str(),
                e.knot.map_or(String::new(), number),
                e.time.map_or(String::new(), number)
            ));
        }
        for end in &b.ends {
            out.push_str(&format!("# end: {end}\n"));
        }
        out
    }
}

impl Boundary {
    /// The curves as CSV: one row per curve point, then each curve's two ends and the seeds as
    /// `#` lines.
    pub fn to_csv(&self) -> String {
        let mut out = Kind::Boundary.csv_line()
            + &format!("# x: {}\n# y: {}\n", self.x_key, self.y_key)
            + "curve,event,knot,x,y,amplitude,period,regime,d0,v0,time\n";
        for (i, c) in self.curves.iter().enumerate() {
            for p in &c.points {
                out.push_str(&format!(
                    "{i},{},{},{},{},{},{},{},{},{},{}\n",
                    c.event.as_str(),
                    c.knot.map_or(String::new(), number),
                    number(p.x),
                    number(p.y),
                    number(p.amplitude),
                    p.period,
                    p.regime.as_str(),
                    number(p.state[0]),
                    number(p.state[1]),
                    p.time.map_or(String::new(), number)
                ));
            }
        }
        for (i, c) in self.curves.iter().enumerate() {
            out.push_str(&format!("# curve {i}: ends {} and {}\n", c.ends[0], c.ends[1]));
        }
        out.push_str(&format!("# seeds: {} events on the seeding branches\n", self.seeds));
        out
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
