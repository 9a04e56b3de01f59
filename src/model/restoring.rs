//! The restoring function fs(u) of the clearance, u = d - e(t): continuous and piecewise
//! linear, slope alpha inside the clearance -b- <= u <= b+, slope 1 (K) in first contact on
//! each side, and the stiffness of each further stage beyond its breakpoint (the paper's
//! Fig. 2; its eq. 9 is the symmetric case with no further stages).

use super::{ContactStage, Model, Side};

/// Which part of fs a region is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Zone {
    /// u < -b-: back-side contact.
    Back,
    /// -b- <= u <= b+: inside the clearance.
    Clearance,
    /// u > b+: drive-side contact.
    Drive,
}

/// fs compiled into regions: region i lies between `knots[i - 1]` and `knots[i]` and has
/// fs(u) = slopes\[i\] u + offsets\[i\]. fs(0) = 0 and fs is continuous at every knot.
#[derive(Debug, Clone, PartialEq)]
pub struct Restoring {
    /// The breakpoints of u, ascending.
    pub knots: Vec<f64>,
    /// Each region's slope relative to K: one more than the knots.
    pub slopes: Vec<f64>,
    /// Each region's offset: fs(u) = slope u + offset there.
    pub offsets: Vec<f64>,
    /// Each region's zone.
    pub zones: Vec<Zone>,
}

impl Restoring {
    /// fs of `model` (its clearances and further stages) compiled into regions.
    pub fn new(model: &Model) -> Restoring {
        Restoring::with_sides(
            model.stiffness_ratio,
            Some(model.drive_clearance),
            Some(model.back_clearance),
            &model.stages,
        )
    }

    /// fs with slope `stiffness_ratio` (alpha) inside the clearance, first contact beyond
    /// b+ (`drive`) and -b- (`back`) and the further `stages`; a side of `None` has no contact
    /// at all (a unilateral spring: the clearance's slope runs on to infinity there, and no
    /// stage may lie on it). A clearance of zero width (b+ + b- = 0) is none: first contact
    /// runs through u = 0.
    pub fn with_sides(
        stiffness_ratio: f64,
        drive: Option<f64>,
        back: Option<f64>,
        stages: &[ContactStage],
    ) -> Restoring {
        let sorted = |side: Side| {
            let mut v: Vec<(f64, f64)> =
                stages.iter().filter(|s| s.side == side).map(|s| (s.at, s.stiffness)).collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let zero_width = matches!((drive, back), (Some(p), Some(m)) if p + m <= 0.0);
        // Regions from the far back side to the far drive side.
        let (mut knots, mut slopes, mut zones) = (Vec::new(), Vec::new(), Vec::new());
        if let Some(b_minus) = back {
            for (at, stiffness) in sorted(Side::Back).into_iter().rev() {
                slopes.push(stiffness);
                zones.push(Zone::Back);
                knots.push(-at);
            }
            if !zero_width {
                slopes.push(1.0);
                zones.push(Zone::Back);
                knots.push(-b_minus);
            }
        }
        // Offsets by continuity outward from the region holding u = 0 (offset 0 there): the
        // clearance, or first contact where there is no clearance.
        let home = slopes.len();
        slopes.push(if zero_width { 1.0 } else { stiffness_ratio });
        zones.push(Zone::Clearance);
        if let Some(b_plus) = drive {
            if !zero_width {
                knots.push(b_plus);
                slopes.push(1.0);
                zones.push(Zone::Drive);
            }
            for (at, stiffness) in sorted(Side::Drive) {
                knots.push(at);
                slopes.push(stiffness);
                zones.push(Zone::Drive);
            }
        }
        let mut offsets = vec![0.0; slopes.len()];
        for i in home..knots.len() {
            offsets[i + 1] = offsets[i] + (slopes[i] - slopes[i + 1]) * knots[i];
        }
        for i in (0..home).rev() {
            offsets[i] = offsets[i + 1] + (slopes[i + 1] - slopes[i]) * knots[i];
        }
        Restoring { knots, slopes, offsets, zones }
    }

    /// The region holding u (a knot belongs to the region below it).
    pub fn region(&self, u: f64) -> usize {
        self.knots.iter().take_while(|&&k| u > k).count()
    }

    /// fs(u), relative to K.
    pub fn value(&self, u: f64) -> f64 {
        let i = self.region(u);
        self.slopes[i] * u + self.offsets[i]
    }

    /// fs'(u): the slope of the region holding u.
    pub fn slope(&self, u: f64) -> f64 {
        self.slopes[self.region(u)]
    }

    /// fs(u) and its slope, from one region lookup (Ritz evaluates both at every sample).
    pub fn value_and_slope(&self, u: f64) -> (f64, f64) {
        let i = self.region(u);
        (self.slopes[i] * u + self.offsets[i], self.slopes[i])
    }

    /// The region index of the clearance, where there is one.
    pub fn clearance(&self) -> Option<usize> {
        self.zones.iter().position(|z| *z == Zone::Clearance)
    }

    /// The lower and upper knot of region i (infinite beyond the last ones).
    pub fn bounds(&self, i: usize) -> (f64, f64) {
        let lo = if i == 0 { f64::NEG_INFINITY } else { self.knots[i - 1] };
        let hi = self.knots.get(i).copied().unwrap_or(f64::INFINITY);
        (lo, hi)
    }

    /// Integral of fs(u) u^p over [0, r] (r of either sign), in closed form.
    pub fn moment(&self, r: f64, p: u32) -> f64 {
        let (lo, hi) = if r >= 0.0 { (0.0, r) } else { (r, 0.0) };
        let mut points: Vec<f64> = vec![lo];
        points.extend(self.knots.iter().copied().filter(|&k| k > lo && k < hi));
        points.push(hi);
        let total: f64 = points
            .windows(2)
            .map(|w| {
                let i = self.region(0.5 * (w[0] + w[1]));
                signed_piece(self.slopes[i], self.offsets[i], w[0], w[1], p)
            })
            .sum();
        if r >= 0.0 {
            total
        } else {
            -total
        }
    }
}

/// int_a^b (s u + o) u^p du for integer p (exact for negative a, b).
fn signed_piece(s: f64, o: f64, a: f64, b: f64, p: u32) -> f64 {
    let n = p as i32;
    let pow = |x: f64, k: i32| x.powi(k);
    s * (pow(b, n + 2) - pow(a, n + 2)) / (n + 2) as f64 + o * (pow(b, n + 1) - pow(a, n + 1)) / (n + 1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ContactStage;

    #[test]
    fn the_symmetric_case_is_the_papers_eq_9() {
        let model = Model { stiffness_ratio: 0.3, ..Model::default() }.with_half_backlash(0.7);
        let fs = Restoring::new(&model);
        assert_eq!(fs.knots, vec![-0.7, 0.7]);
        for i in -40..=40 {
            let d = i as f64 * 0.05;
            let closed = d + (1.0 - 0.3) * ((d - 0.7_f64).abs() - (d + 0.7_f64).abs()) / 2.0;
            assert!((fs.value(d) - closed).abs() < 1e-15, "d = {d}");
        }
        assert_eq!(fs.clearance(), Some(1));
        // Value and slope together are the two apart, on the knots too.
        for d in [-2.0, -0.7, -0.3, 0.0, 0.7, 0.70001, 3.0] {
            assert_eq!(fs.value_and_slope(d), (fs.value(d), fs.slope(d)), "d = {d}");
        }
        assert_eq!(fs.value_and_slope(0.0).1, 0.3);
    }

    #[test]
    fn stages_and_asymmetry_stay_continuous() {
        let model = Model {
            stiffness_ratio: 0.2,
            drive_clearance: 0.5,
            back_clearance: 1.0,
            stages: vec![
                ContactStage { side: Side::Drive, at: 1.5, stiffness: 3.0 },
                ContactStage { side: Side::Drive, at: 2.5, stiffness: 6.0 },
                ContactStage { side: Side::Back, at: 2.0, stiffness: 4.0 },
            ],
            ..Model::default()
        };
        let fs = Restoring::new(&model);
        assert_eq!(fs.knots, vec![-2.0, -1.0, 0.5, 1.5, 2.5]);
        assert_eq!(fs.slopes, vec![4.0, 1.0, 0.2, 1.0, 3.0, 6.0]);
        assert_eq!(fs.value(0.0), 0.0);
        for &k in &fs.knots {
            let (a, b) = (fs.value(k - 1e-12), fs.value(k + 1e-12));
            assert!((a - b).abs() < 1e-10, "jump at {k}");
        }
        // By hand: 0.2 * 0.5 + (1.5 - 0.5) + 3 * (2.5 - 1.5) + 6 * 0.5 at u = 3.
        assert!((fs.value(3.0) - (0.1 + 1.0 + 3.0 + 3.0)).abs() < 1e-14);
        assert!((fs.value(-3.0) - -(0.2 + 1.0 + 4.0)).abs() < 1e-14);
        // Moments against a fine midpoint rule.
        for (r, p) in [(3.0, 1), (-2.7, 1), (3.0, 3), (-3.0, 5), (0.3, 2)] {
            let n = 200_000;
            let h = r / n as f64;
            let quad: f64 = (0..n)
                .map(|i| {
                    let u = (i as f64 + 0.5) * h;
                    fs.value(u) * u.powi(p as i32) * h
                })
                .sum();
            assert!(
                (fs.moment(r, p) - quad).abs() < 1e-6 * quad.abs().max(1.0),
                "r {r} p {p}: {} vs {quad}",
                fs.moment(r, p)
            );
        }
    }

    #[test]
    fn no_clearance_is_one_linear_stage() {
        let fs = Restoring::new(&Model::default().with_half_backlash(0.0));
        assert!(fs.knots.is_empty());
        assert_eq!(fs.value(2.0), 2.0);
        assert_eq!(fs.zones, vec![Zone::Clearance]);
    }
}
