//! The FFT residual and normal equations against the dense residual and Jacobian, and the
//! Jacobian against finite differences.

use super::grid::{Dense, Grid};
use super::solver::LeastSquares;
use super::spectral::Spectral;
use crate::fit::fit_restoring;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Table 1 with b = 0.1.
fn model(omega: f64) -> Model {
    Model { omega, ..Model::default() }.with_half_backlash(0.1)
}

/// A point whose orbit crosses |d| = b four times a period, every coefficient non-zero.
fn point(orders: &[u32]) -> DVector<f64> {
    let mut p =
        DVector::from_fn(1 + 2 * orders.len(), |i, _| 0.01 / (1.0 + i as f64) * if i % 3 == 0 { -1.0 } else { 1.0 });
    (p[0], p[1], p[2]) = (0.02, 0.15, 0.05);
    p
}

/// The spectral J^T J and J^T r equal the dense ones to rounding, also when the sums and
/// differences of the orders pass N / 2 (the modular indices).
#[test]
fn normal_equations_match_the_dense_jacobian() {
    for (orders, samples) in [((0..=9).collect::<Vec<u32>>(), 2048), (vec![1, 3, 5, 7], 16), ((1..=7).collect(), 16)] {
        let orders: Vec<u32> = orders.into_iter().filter(|&k| k > 0).collect();
        let grid = Grid::new(&model(0.9), &orders, None, samples);
        let dense = Dense::new(grid.clone());
        let mut spectral = Spectral::new(grid);
        let p = point(&orders);
        let r = dense.residual_vector(&p);
        let cost = spectral.cost(&p);
        assert!((cost - r.norm_squared()).abs() <= 1e-13 * cost, "{cost} vs {}", r.norm_squared());
        let weight = dense.grid.weight;
        for (i, (&e, &ri)) in spectral.residual().iter().zip(r.iter()).enumerate() {
            assert!((weight * e - ri).abs() <= 1e-13 * r.amax(), "sample {i}: {} vs {ri}", weight * e);
        }
        let j = dense.jacobian_matrix(&p);
        let (dense_jtj, dense_jtr) = (j.transpose() * &j, j.transpose() * &r);
        let n = p.len();
        let (mut jtj, mut jtr) = (DMatrix::zeros(n, n), DVector::zeros(n));
        spectral.normal_equations(&p, &mut jtj, &mut jtr);
        let scale = dense_jtj.amax();
        for a in 0..n {
            for b in 0..n {
                let (x, y) = (jtj[(a, b)], dense_jtj[(a, b)]);
                assert!((x - y).abs() <= 1e-12 * scale, "N = {samples}: J^T J[{a},{b}] = {x} vs {y}");
            }
            let (x, y) = (jtr[a], dense_jtr[a]);
            assert!((x - y).abs() <= 1e-12 * dense_jtr.amax(), "N = {samples}: J^T r[{a}] = {x} vs {y}");
        }
    }
}

/// Central differences of the residual are exact for a residual linear in p except where a
/// sample crosses |d| = b within the step: the point keeps every sample away from there.
#[test]
fn dense_jacobian_matches_finite_differences() {
    let orders: Vec<u32> = (1..=9).collect();
    let model = model(0.9);
    let exact = Grid::new(&model, &orders, None, 2048);
    let poly = Grid::new(&model, &orders, Some(fit_restoring(&model, 0.3, 5).unwrap()), 2048);
    for grid in [exact, poly] {
        let dense = Dense::new(grid);
        let p = point(&orders);
        let step = 1e-7;
        let orbit = super::series(&dense.grid, &p);
        let b = model.drive_clearance;
        let nearest = (0..dense.grid.samples()).map(|i| (orbit.eval(dense.grid.time(i))[0].abs() - b).abs());
        let nearest = nearest.fold(f64::INFINITY, f64::min);
        assert!(nearest > 1e-5, "a sample lies {nearest} from |d| = b");
        let mut spectral = Spectral::new(dense.grid.clone());
        spectral.cost(&p);
        let j = dense.jacobian_matrix(&p);
        for k in 0..p.len() {
            let (mut up, mut down) = (p.clone(), p.clone());
            up[k] += step;
            down[k] -= step;
            let fd = (dense.residual_vector(&up) - dense.residual_vector(&down)) / (2.0 * step);
            for i in 0..j.nrows() {
                let tolerance = 1e-6 * j.column(k).amax();
                assert!((fd[i] - j[(i, k)]).abs() <= tolerance, "J[{i},{k}] = {} vs fd {}", j[(i, k)], fd[i]);
            }
            // The gradient of the cost is 2 J^T r.
            let slope = (spectral.cost(&up) - spectral.cost(&down)) / (2.0 * step);
            let (mut jtj, mut jtr) = (DMatrix::zeros(p.len(), p.len()), DVector::zeros(p.len()));
            spectral.normal_equations(&p, &mut jtj, &mut jtr);
            assert!((slope - 2.0 * jtr[k]).abs() <= 1e-6 * jtr.amax(), "dJ/dp[{k}] = {slope} vs {}", 2.0 * jtr[k]);
        }
    }
}
