//! Halving a bracket: the one bisection every root and touch search here shares.

/// Halves [lo, hi] 60 times (to the last bit of a double), keeping the upper half where
/// `keep_upper(mid)` holds and the lower half otherwise; the last midpoint.
pub(crate) fn halve(mut lo: f64, mut hi: f64, keep_upper: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if keep_upper(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The secant method on g from `guess`, its second point `probe` (both within (lo, hi]), eight
/// steps at most: the nearer to zero of its last two points, with what `value` gave there
/// beside g. The integrators refine a crossing located on the dense output this way with real
/// steps, so its time is as accurate as the step itself.
pub(crate) fn secant<T>(guess: f64, probe: f64, lo: f64, hi: f64, value: impl Fn(f64) -> (f64, T)) -> (f64, T) {
    let (mut ta, mut tb) = (guess, probe);
    let ((mut ga, mut ya), (mut gb, mut yb)) = (value(ta), value(tb));
    for _ in 0..8 {
        if gb == ga || ga == 0.0 || gb == 0.0 {
            break;
        }
        let tc = tb - gb * (tb - ta) / (gb - ga);
        if !tc.is_finite() || tc <= lo || tc > hi {
            break;
        }
        let (gc, yc) = value(tc);
        (ta, ga, ya) = (tb, gb, yb);
        (tb, gb, yb) = (tc, gc, yc);
        if (tb - ta).abs() < 1e-15 * tb.abs().max(1.0) {
            break;
        }
    }
    // The nearer of the last two to zero (the guess itself where the secant could not improve
    // on it).
    if ga.abs() < gb.abs() {
        (ta, ya)
    } else {
        (tb, yb)
    }
}
