//! 2x2 linear algebra for states, propagators and monodromy matrices.

/// A 2x2 matrix, row-major.
pub type Mat2 = [[f64; 2]; 2];

/// The 2x2 identity.
pub(crate) const IDENTITY: Mat2 = [[1.0, 0.0], [0.0, 1.0]];

/// The product a b.
pub(crate) fn mat_mul(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [a[0][0] * b[0][0] + a[0][1] * b[1][0], a[0][0] * b[0][1] + a[0][1] * b[1][1]],
        [a[1][0] * b[0][0] + a[1][1] * b[1][0], a[1][0] * b[0][1] + a[1][1] * b[1][1]],
    ]
}

/// The product a v.
pub(crate) fn mat_vec(a: &Mat2, v: [f64; 2]) -> [f64; 2] {
    [a[0][0] * v[0] + a[0][1] * v[1], a[1][0] * v[0] + a[1][1] * v[1]]
}

/// The determinant of m.
pub(crate) fn determinant(m: &Mat2) -> f64 {
    m[0][0] * m[1][1] - m[0][1] * m[1][0]
}

/// Solves `m x = rhs` by Cramer's rule; None when the determinant vanishes or the solution is
/// not finite.
pub fn solve(m: &Mat2, rhs: [f64; 2]) -> Option<[f64; 2]> {
    let det = determinant(m);
    if det.is_nan() || det.abs() < 1e-300 {
        return None;
    }
    let x = [(m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det, (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det];
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Eigenvalues as (re, im) pairs, largest modulus first.
pub fn eigenvalues(m: &Mat2) -> [[f64; 2]; 2] {
    let trace = m[0][0] + m[1][1];
    let det = determinant(m);
    let disc = trace * trace / 4.0 - det;
    let mut pair = if disc >= 0.0 {
        let r = disc.sqrt();
        // The larger root directly, the smaller from the product: no cancellation.
        let big = trace / 2.0 + r.copysign(trace);
        let small = if big != 0.0 { det / big } else { trace / 2.0 - r.copysign(trace) };
        [[big, 0.0], [small, 0.0]]
    } else {
        let i = (-disc).sqrt();
        [[trace / 2.0, i], [trace / 2.0, -i]]
    };
    let modulus = |z: &[f64; 2]| z[0].hypot(z[1]);
    if modulus(&pair[1]) > modulus(&pair[0]) {
        pair.swap(0, 1);
    }
    pair
}

/// The largest eigenvalue modulus.
pub fn spectral_radius(m: &Mat2) -> f64 {
    let e = eigenvalues(m);
    e[0][0].hypot(e[0][1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_rotation_and_a_diagonal() {
        let (s, c) = 0.3f64.sin_cos();
        let e = eigenvalues(&[[c, -s], [s, c]]);
        assert!((e[0][0] - c).abs() < 1e-15 && (e[0][1].abs() - s).abs() < 1e-15);
        let e = eigenvalues(&[[0.5, 0.0], [0.0, -2.0]]);
        assert_eq!(e, [[-2.0, 0.0], [0.5, 0.0]]);
        assert_eq!(spectral_radius(&[[0.5, 0.0], [0.0, -2.0]]), 2.0);
        let x = solve(&[[2.0, 1.0], [1.0, 3.0]], [3.0, 4.0]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
        assert!(solve(&[[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0]).is_none());
        assert!(solve(&[[0.0, 0.0], [0.0, 1.0]], [1.0, 1.0]).is_none());
    }
}
