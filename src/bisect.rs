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
