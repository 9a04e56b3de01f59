//! The branch as CSV (`backlash.branch/1`, docs/FORMATS.md): what `backlash branch` writes
//! and the view's export.

use super::Branch;
use crate::format::Kind;
use crate::response::SWEEP_COLUMNS;

fn number(x: f64) -> String {
    format!("{x:?}")
}

impl Branch {
    /// The branch as CSV: the parameter under its key, the branch's number, a sweep's columns and
    /// the multipliers; then the events and the ends as `#` lines.
    pub fn to_csv(&self) -> String {
        let b = self;
        let mut out = Kind::Branch.csv_line()
            + &format!("{},branch,{},mu1_re,mu1_im,mu2_re,mu2_im\n", b.key, SWEEP_COLUMNS.join(","));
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
        out.push_str(&format!("# events: kind,{},amplitude,period,stability,regime,knot,time\n", b.key));
        for e in &b.events {
            let p = &e.orbit.point;
            out.push_str(&format!(
                "# {},{},{},{},{},{},{},{}\n",
                e.kind.as_str(),
                number(e.parameter),
                number(p.amplitude),
                p.period.map_or(String::new(), |n| n.to_string()),
                p.stability.map_or("", |s| s.as_str()),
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
