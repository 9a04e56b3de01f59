//! Branches as the continuation leaves them: what they cover of a range of w and what they
//! leave out, whether a point lies on one already, their bifurcations once each, and the
//! sub-harmonic part of an orbit of twice the period (how a doubled branch is told from its
//! shift by one excitation period).

use super::continuation::Located;
use crate::arclength::End;
use crate::fourier::Series;
use crate::response::{Bifurcation, BifurcationKind, SweepPoint};
use nalgebra::DVector;

/// A located bifurcation with its orbit.
#[derive(Clone)]
pub(crate) struct Found {
    /// Where the bifurcation is and its kind.
    pub located: Located,
    /// The orbit at the bifurcation.
    pub series: Series,
}

/// A point of a restarted branch this close to an earlier branch (in w per range and x per
/// amplitude) is on it: the restart ends there instead of tracing it again.
pub(crate) const SAME_BRANCH: f64 = 5e-3;

/// One traced branch: its rows and their unknowns (w, x) in arc-length order, the
/// bifurcations on it, and how each of its one or two ends came about.
pub(crate) struct Traced {
    /// The branch's rows in arc-length order.
    pub rows: Vec<SweepPoint>,
    /// The unknowns (w, x) of each row, in the same order.
    pub path: Vec<(f64, DVector<f64>)>,
    /// The bifurcations located on the branch.
    pub found: Vec<Found>,
    /// How each of its ends came about.
    pub ends: Vec<End>,
}

impl Traced {
    /// The w interval it covers: a continuous path covers everything between its extremes,
    /// and an end on an edge reaches it.
    pub fn covers(&self) -> (f64, f64) {
        let mut span = (f64::INFINITY, f64::NEG_INFINITY);
        let edges = self.ends.iter().filter_map(|e| if let End::Edge(w) = e { Some(*w) } else { None });
        for w in self.rows.iter().map(|r| r.omega).chain(edges) {
            span = (span.0.min(w), span.1.max(w));
        }
        span
    }

    /// Reverses the arc-length order of its rows and path.
    pub fn reverse(&mut self) {
        self.rows.reverse();
        self.path.reverse();
    }

    /// Whether (w, x) lies on this branch: within [`SAME_BRANCH`] of one of its chords.
    pub fn holds(&self, omega: f64, x: &DVector<f64>, span: f64, unit: f64) -> bool {
        self.path.windows(2).any(|pair| {
            let ((wa, xa), (wb, xb)) = (&pair[0], &pair[1]);
            // Distance from the point to the chord, in (w / span, x / unit).
            let (dw, dx) = ((wb - wa) / span, (xb - xa) / unit);
            let (pw, px) = ((omega - wa) / span, (x - xa) / unit);
            let length = dw * dw + dx.norm_squared();
            let t = if length > 0.0 { ((pw * dw + px.dot(&dx)) / length).clamp(0.0, 1.0) } else { 0.0 };
            let (ew, ex) = (pw - t * dw, &px - &dx * t);
            (ew * ew + ex.norm_squared()).sqrt() < SAME_BRANCH
        })
    }
}

/// A branch of twice the period: its rows, its bifurcations, and notes on how it ended where
/// that was not where it rejoins.
pub(crate) struct Doubled {
    /// The doubled branch's rows.
    pub rows: Vec<SweepPoint>,
    /// The bifurcations located on it.
    pub found: Vec<Found>,
    /// How it ended, where that was not where it rejoins.
    pub notes: Vec<String>,
}

/// Bifurcations once each: the same kind at the same w and amplitude (to a share `close`
/// of the range and of the amplitude) found twice, on two branches or on the two halves of a
/// symmetric one, is one.
pub(crate) fn once_each(all: Vec<Bifurcation>, span: f64, scale: f64, close: f64) -> Vec<Bifurcation> {
    let mut out: Vec<Bifurcation> = Vec::new();
    for b in all {
        let seen = out.iter().any(|o| {
            o.kind == b.kind
                && (o.omega - b.omega).abs() <= close * span
                && (o.amplitude - b.amplitude).abs() <= close * (o.amplitude.abs().max(b.amplitude.abs()) + scale)
        });
        if !seen {
            out.push(b);
        }
    }
    out
}

/// Folds closer than `tolerance` in w along the branch are one turn and its truncation wiggles
/// (a non-smooth force makes the truncated branch zigzag by ~1e-4 near a fold): an odd run is
/// one fold (its middle one), an even run none.
pub(crate) fn merge_wiggles(located: Vec<Found>, tolerance: f64) -> Vec<Found> {
    let mut out: Vec<Found> = Vec::new();
    let mut run: Vec<Found> = Vec::new();
    let flush = |run: &mut Vec<Found>, out: &mut Vec<Found>| {
        if run.len() % 2 == 1 {
            out.push(run.swap_remove(run.len() / 2));
        }
        run.clear();
    };
    for l in located {
        if l.located.kind != BifurcationKind::Fold {
            flush(&mut run, &mut out);
            out.push(l);
            continue;
        }
        if run.last().is_some_and(|last| (last.located.point.omega - l.located.point.omega).abs() > tolerance) {
            flush(&mut run, &mut out);
        }
        run.push(l);
    }
    flush(&mut run, &mut out);
    out
}

/// [a, b] in words, with the digits that tell a from b.
pub fn interval(a: f64, b: f64) -> String {
    let width = (b - a).abs().max(f64::MIN_POSITIVE);
    if a.abs().max(b.abs()) >= 1e6 || a.abs().max(b.abs()) < 1e-3 {
        // Fixed decimals would print hundreds of digits (or none that differ).
        let digits = ((a.abs().max(b.abs()) / width).log10().ceil() as i64 + 2).clamp(6, 17) as usize;
        return format!("{a:.digits$e} to {b:.digits$e}");
    }
    let decimals = ((-width.log10()).ceil() as i64 + 2).clamp(6, 15) as usize;
    format!("{a:.decimals$} to {b:.decimals$}")
}

/// The parts of [lo, hi] that none of `covered` (closed intervals) holds, ascending.
pub(crate) fn uncovered(lo: f64, hi: f64, covered: &[(f64, f64)]) -> Vec<(f64, f64)> {
    // An empty interval (a > b: nothing traced) covers nothing.
    let mut intervals: Vec<(f64, f64)> = covered.iter().copied().filter(|(a, b)| a <= b).collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut gaps = Vec::new();
    let mut reached = lo;
    for (a, b) in intervals {
        if a > reached {
            gaps.push((reached, a.min(hi)));
        }
        reached = reached.max(b);
        if reached >= hi {
            break;
        }
    }
    if reached < hi {
        gaps.push((reached, hi));
    }
    gaps.retain(|(a, b)| b > a);
    gaps
}

/// The coefficients of the odd orders of a series of base w / 2 (sine and cosine of each):
/// the sub-harmonic part, which a shift by one excitation period negates.
pub(crate) fn odd_part(series: &Series) -> Vec<f64> {
    series
        .orders
        .iter()
        .zip(series.sine.iter().zip(&series.cosine))
        .filter(|(k, _)| *k % 2 == 1)
        .flat_map(|(_, (&s, &c))| [s, c])
        .collect()
}

/// The share of the sub-harmonic part in the oscillation: |odd| / |all| (0 on an orbit of the
/// excitation period).
pub(crate) fn odd_share(series: &Series) -> f64 {
    let odd: f64 = odd_part(series).iter().map(|v| v * v).sum();
    let all: f64 = series.sine.iter().chain(&series.cosine).map(|v| v * v).sum();
    (odd / all.max(1e-300)).sqrt()
}

/// Whether the sub-harmonic part turned over between two neighbouring points of a doubled
/// branch: it passed through zero, where the branch meets the orbit of the excitation period
/// (a period doubling, a pitchfork in these unknowns). Past it the path runs on along the
/// same orbits shifted by one excitation period.
pub(crate) fn odd_part_reversed(previous: &Series, next: &Series) -> bool {
    let (a, b) = (odd_part(previous), odd_part(next));
    a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>() <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_between_and_beyond_intervals() {
        assert_eq!(uncovered(0.0, 1.0, &[(0.0, 1.0)]), vec![]);
        assert_eq!(uncovered(0.0, 1.0, &[(0.0, 0.4)]), vec![(0.4, 1.0)]);
        assert_eq!(uncovered(0.0, 1.0, &[(0.6, 0.9), (0.0, 0.4)]), vec![(0.4, 0.6), (0.9, 1.0)]);
        assert_eq!(uncovered(0.0, 1.0, &[(0.2, 0.5), (0.3, 1.0)]), vec![(0.0, 0.2)]);
        assert_eq!(uncovered(0.0, 1.0, &[(f64::INFINITY, f64::NEG_INFINITY), (0.5, 1.0)]), vec![(0.0, 0.5)]);
        assert_eq!(uncovered(0.0, 1.0, &[]), vec![(0.0, 1.0)]);
    }

    #[test]
    fn a_shift_by_one_period_reverses_the_odd_part() {
        let s = Series {
            base: 0.5,
            mean: 0.1,
            orders: vec![1, 2, 3],
            sine: vec![0.3, 0.2, 0.1],
            cosine: vec![0.1, 0.0, -0.2],
        };
        // t -> t + T (T = 2 pi / w, half the base period): odd orders change sign.
        let shifted = Series { sine: vec![-0.3, 0.2, -0.1], cosine: vec![-0.1, 0.0, 0.2], ..s.clone() };
        assert!(odd_part_reversed(&s, &shifted));
        assert!(!odd_part_reversed(&s, &s));
        assert!((odd_share(&s) - odd_share(&shifted)).abs() < 1e-15);
    }
}
