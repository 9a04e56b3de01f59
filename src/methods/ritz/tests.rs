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
    Model { half_backlash: 0.1, omega, ..Model::default() }
}

/// A point whose orbit crosses |d| = b four times a period, every coefficient non-zero.
fn point(orders: &[u32]) -> DVector<f64> {
    let mut p =
        DVector::from_fn(1 + 2 * orders.len(), |i, _| 0.01 / (1.0 + i as f64) * if i % 3 == 0 { -1.0 } else { 1.0 });
    (p[0], p[1], p[2]) = (0.02, 0.15, 0.05);
    p
}

fn largest(m: &DMatrix<f64>) -> f64 {
    m.amax()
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
        let scale = largest(&dense_jtj);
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
        let b = model.half_backlash;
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

#[test]
#[ignore]
fn probe_line() {
    let pa = [
        0.027346259326955634,
        0.126751212183466,
        -0.01964228806881893,
        0.02746107013078122,
        0.05359231097079702,
        -0.0033620100665622986,
        0.001275849022904635,
        -0.0035361780916330597,
        -0.004621898911345028,
        0.0006331415062005572,
        -0.0015609649030876947,
        0.0002843353067397395,
        0.00016935459340851916,
        -0.00011589891749968924,
        0.00039675514067548433,
        -5.325336914276025e-5,
        -2.5662516536448013e-5,
        -3.4062351965795945e-5,
        8.293724860335456e-5,
    ];
    let pb = [
        0.027354260943405335,
        0.12669258553158935,
        -0.019808796245576264,
        0.02775848648482612,
        0.053525474140063825,
        -0.003338833327178712,
        0.0013083635084096801,
        -0.0035595856390629285,
        -0.004599431522395705,
        0.0006154999981951357,
        -0.001576772449706602,
        0.00028513777510686593,
        0.0001649727221532043,
        -0.0001104521337193633,
        0.0003978422737727222,
        -5.413655613781904e-5,
        -2.545024336585713e-5,
        -3.323924448342647e-5,
        8.332085635734313e-5,
    ];
    let model = Model { omega: 0.2 + 1.8 * 19.0 / 199.0, ..crate::preset::load("table1_b01", None).unwrap().model };
    let orders: Vec<u32> = (1..=9).collect();
    for samples in [2048usize, 65536] {
        let mut s = Spectral::new(Grid::new(&model, &orders, None, samples));
        let (a, b) = (DVector::from_column_slice(&pa), DVector::from_column_slice(&pb));
        let base = s.cost(&b);
        let mut line = Vec::new();
        for i in -20..=120 {
            let t = i as f64 / 100.0;
            let p = &b + (&a - &b) * t;
            line.push(format!("{t:.2}:{:.3e}", s.cost(&p) / base - 1.0));
        }
        println!("N={samples} J(old)={base:.6e} along old->new: {}", line.join(" "));
    }
}
