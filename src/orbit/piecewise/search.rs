//! The crossing search's pieces: the state within a scan step as its Taylor series, a wall's
//! distance as a polynomial, and the bracketed roots and minima located on them.

use nalgebra::{DMatrix, DVector, DVectorView, DVectorViewMut};

/// sum c_i s^i by Horner's rule.
pub(super) fn horner(coefficients: &[f64], s: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |sum, c| sum * s + c)
}

/// exp(A s) w for s up to a scan step: its Taylor series, or the matrix exponential where that
/// does not converge.
pub(super) fn advance_by(generator: &DMatrix<f64>, w: &DVector<f64>, s: f64) -> DVector<f64> {
    match Series::new(generator, w, s) {
        Some(series) => series.at(s),
        None => (generator * s).exp() * w,
    }
}

/// The augmented state `tau` into a segment from the states at its whole scan steps.
pub(super) fn scanned(generator: &DMatrix<f64>, scan: &[DVector<f64>], step: f64, tau: f64) -> DVector<f64> {
    let i = if step.is_finite() { ((tau / step).floor() as usize).min(scan.len() - 1) } else { 0 };
    let rest = tau - i as f64 * step.min(f64::MAX);
    if rest <= 0.0 {
        scan[i].clone()
    } else {
        advance_by(generator, &scan[i], rest)
    }
}

/// The Taylor series of exp(A s) w about s = 0 over one scan step h: terms A^i w / i!, kept
/// until each entry's term at s = h is below 1e-18 of the largest that entry took there twice
/// running (the step is a fifth of a radian of A's fastest rate: a dozen terms or so). The
/// crossing search evaluates the state dozens of times a step; each evaluation is then a few
/// vector sums instead of a matrix exponential. The terms lie end to end in one buffer (one
/// allocation a series, not one a term: a run builds one for every sample and crossing).
pub(super) struct Series {
    /// The terms, each `size` numbers, one after another.
    flat: Vec<f64>,
    size: usize,
}

/// Terms a series may take before the matrix exponential is used instead.
const MAX_TERMS: usize = 40;

impl Series {
    pub(super) fn new(generator: &DMatrix<f64>, w: &DVector<f64>, h: f64) -> Option<Series> {
        let size = w.len();
        let mut flat = Vec::with_capacity(size * 16);
        flat.extend_from_slice(w.as_slice());
        let mut largest: Vec<f64> = w.iter().map(|x| x.abs()).collect();
        let (mut power, mut quiet) = (1.0, 0);
        for i in 1..MAX_TERMS {
            flat.resize((i + 1) * size, 0.0);
            let (done, rest) = flat.split_at_mut(i * size);
            let previous = DVectorView::from_slice(&done[(i - 1) * size..], size);
            let mut term = DVectorViewMut::from_slice(rest, size);
            term.gemv(1.0 / i as f64, generator, &previous, 0.0);
            power *= h;
            let small = term.iter().zip(&largest).all(|(t, l)| (t * power).abs() <= 1e-18 * l);
            for (l, t) in largest.iter_mut().zip(term.iter()) {
                *l = l.max((t * power).abs());
            }
            quiet = if small { quiet + 1 } else { 0 };
            if quiet == 2 {
                return Some(Series { flat, size });
            }
        }
        None
    }

    /// Its terms, in order.
    pub(super) fn terms(&self) -> impl DoubleEndedIterator<Item = DVectorView<'_, f64>> {
        self.flat.chunks_exact(self.size).map(move |t| DVectorView::from_slice(t, self.size))
    }

    /// The state after s (0 <= s <= h), by Horner's rule.
    pub(super) fn at(&self, s: f64) -> DVector<f64> {
        let mut terms = self.terms().rev();
        let mut sum = terms.next().map_or_else(|| DVector::zeros(self.size), |t| t.into_owned());
        for term in terms {
            sum *= s;
            sum += term;
        }
        sum
    }
}

/// How near zero (relative to the ends' distances) the cubic through a step's ends may come
/// before the step is searched for a minimum below zero: far above the cubic's own error at a
/// fifth of a radian of the fastest rate (about 1e-5 of the distances).
pub(super) const MARGIN: f64 = 1e-2;

/// The least value over [0, h] of the cubic with values d0, d1 and rates r0, r1 at its ends.
pub(super) fn hermite_minimum(d0: f64, r0: f64, d1: f64, r1: f64, h: f64) -> f64 {
    let at = |s: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * d0
            + (s3 - 2.0 * s2 + s) * h * r0
            + (-2.0 * s3 + 3.0 * s2) * d1
            + (s3 - s2) * h * r1
    };
    (0..=16).map(|i| at(i as f64 / 16.0)).fold(f64::INFINITY, f64::min)
}

/// Where `f` changes sign in [a, b] (f(a) and f(b) of opposite signs), by bisection to the last
/// ulp: the end on f(b)'s side.
pub(super) fn sign_change(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let below_at_a = f(a) < 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        if (f(mid) < 0.0) == below_at_a {
            a = mid;
        } else {
            b = mid;
        }
    }
    b
}

/// The first instant past the root of `f` in [a, b] (f(a) >= 0 > f(b); `f` gives the value
/// and its rate): Newton kept inside the bracket, bisecting where it leaves it, then the
/// bracket closed onto the root to an ulp or two, so the state there lies across.
pub(super) fn root(mut a: f64, mut b: f64, f: impl Fn(f64) -> (f64, f64)) -> f64 {
    let ulp = |x: f64| f64::EPSILON * x.abs().max(f64::MIN_POSITIVE);
    let mut x = b;
    for _ in 0..100 {
        if b - a <= 2.0 * ulp(b) {
            return b;
        }
        let (value, rate) = f(x);
        if value < 0.0 {
            b = x;
        } else {
            a = x;
        }
        let newton = x - value / rate;
        if newton.is_finite() && (newton - x).abs() <= 2.0 * ulp(x) {
            // Converged: the first representable instant past the root, found by steps of an ulp.
            let mut t = x;
            for _ in 0..8 {
                if f(t).0 < 0.0 {
                    return t.min(b);
                }
                t += ulp(t).max(f64::MIN_POSITIVE);
            }
            return sign_change(a, b, |s| f(s).0);
        }
        x = if newton.is_finite() && newton > a && newton < b { newton } else { 0.5 * (a + b) };
    }
    sign_change(a, b, |s| f(s).0)
}
