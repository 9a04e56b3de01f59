//! The quadrature of J: N uniform samples over one period, the forcing there and the
//! restoring force per sample, shared by the FFT solver and the dense residual that the
//! MINPACK port and the simplex search use.

use crate::fit::PolynomialFit;
use crate::fourier::Series;
use crate::model::{Model, Restoring};
use levenberg_marquardt::LeastSquaresProblem;
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};

/// J = sum_i weight^2 E(t_i)^2 on t_i = i T / N,
/// E = d'' + (C/I) d' + (K/I) k(t) fs(d - e(t)) - F.
#[derive(Clone)]
pub(super) struct Grid {
    pub damping: f64,
    /// fs compiled into its pieces.
    fs: Restoring,
    /// (K/I) k(t_i) and e(t_i) at each sample.
    stiffness_at: Vec<f64>,
    shift_at: Vec<f64>,
    pub polynomial: Option<PolynomialFit>,
    pub omega: f64,
    pub orders: Vec<u32>,
    /// F(t_i).
    pub forcing: Vec<f64>,
    pub weight: f64,
    pub period: f64,
}

impl Grid {
    pub fn new(model: &Model, orders: &[u32], polynomial: Option<PolynomialFit>, samples: usize) -> Self {
        let top = *orders.iter().max().unwrap_or(&1) as usize;
        let degree = polynomial.as_ref().map_or(1, |p| *p.powers.iter().max().unwrap_or(&1) as usize);
        // Exact quadrature of a trigonometric polynomial of degree 2 p H needs > 2 p H points.
        let n = samples.max(2 * degree * top + 2 * top + 2);
        let period = model.period();
        // Sample i is at excitation phase 2 pi i / N.
        let phase = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
        let mut grid = Grid {
            damping: model.damping_per_inertia(),
            fs: model.restoring_function(),
            stiffness_at: (0..n)
                .map(|i| model.stiffness_per_inertia() * model.mesh_stiffness_at_phase(phase(i)))
                .collect(),
            shift_at: (0..n).map(|i| model.transmission_error_at_phase(phase(i))).collect(),
            polynomial,
            omega: model.omega,
            orders: orders.to_vec(),
            forcing: vec![0.0; n],
            weight: (period / n as f64).sqrt(),
            period,
        };
        // F is a series in w: one inverse FFT, unless an order would alias.
        let excitation = model.excitation();
        let series = Series {
            base: model.omega,
            mean: model.mean_force,
            orders: excitation.iter().map(|h| h.order).collect(),
            sine: excitation.iter().map(|h| h.amplitude * h.phase.cos()).collect(),
            cosine: excitation.iter().map(|h| h.amplitude * h.phase.sin()).collect(),
        };
        let forcing = series.sample_values(n).unwrap_or_else(|| (0..n).map(|i| model.force(grid.time(i))).collect());
        grid.forcing = forcing;
        grid
    }

    /// N.
    pub fn samples(&self) -> usize {
        self.forcing.len()
    }

    /// t_i.
    pub fn time(&self, i: usize) -> f64 {
        i as f64 * self.period / self.samples() as f64
    }

    /// The coefficients: the mean, then (sine, cosine) of each order.
    pub fn unknowns(&self) -> usize {
        1 + 2 * self.orders.len()
    }

    /// (K/I) k(t_i) fs(d - e(t_i)) and its slope in d at sample i: the one place the force
    /// law is evaluated.
    pub fn force(&self, sample: usize, d: f64) -> (f64, f64) {
        let u = d - self.shift_at[sample];
        let (value, slope) = match &self.polynomial {
            Some(p) => (p.value(u), p.slope(u)),
            None => self.fs.value_and_slope(u),
        };
        let k = self.stiffness_at[sample];
        (k * value, k * slope)
    }

    /// L0 = d^2/dt^2 + (C/I) d/dt on the coefficients: it maps each (sin, cos) pair of order
    /// k onto itself and the mean to zero.
    pub fn operator(&self) -> DMatrix<f64> {
        let mut op = DMatrix::zeros(self.unknowns(), self.unknowns());
        for (j, &k) in self.orders.iter().enumerate() {
            let kw = k as f64 * self.omega;
            let (s, c) = (1 + 2 * j, 2 + 2 * j);
            op[(s, s)] = -kw * kw;
            op[(c, c)] = -kw * kw;
            op[(s, c)] = -self.damping * kw;
            op[(c, s)] = self.damping * kw;
        }
        op
    }
}

/// The residual as a dense vector with a dense m x n Jacobian: the `levenberg-marquardt`
/// crate's interface (`minimizer=minpack`) and the simplex's cost.
#[derive(Clone)]
pub(super) struct Dense {
    pub grid: Grid,
    /// sin and cos of k w t_i, one row per order.
    sines: Vec<Vec<f64>>,
    cosines: Vec<Vec<f64>>,
    params: DVector<f64>,
}

impl Dense {
    pub fn new(grid: Grid) -> Self {
        let table = |f: fn(f64) -> f64| -> Vec<Vec<f64>> {
            let w = grid.omega;
            grid.orders.iter().map(|&k| (0..grid.samples()).map(|i| f(k as f64 * w * grid.time(i))).collect()).collect()
        };
        let (sines, cosines) = (table(f64::sin), table(f64::cos));
        let params = DVector::zeros(grid.unknowns());
        Dense { grid, sines, cosines, params }
    }

    /// d, d', d'' at sample i.
    fn motion(&self, p: &DVector<f64>, i: usize) -> [f64; 3] {
        let mut m = [p[0], 0.0, 0.0];
        for (j, &k) in self.grid.orders.iter().enumerate() {
            let kw = k as f64 * self.grid.omega;
            let (a, b) = (p[1 + 2 * j], p[2 + 2 * j]);
            let (s, c) = (self.sines[j][i], self.cosines[j][i]);
            m[0] += a * s + b * c;
            m[1] += kw * (a * c - b * s);
            m[2] -= kw * kw * (a * s + b * c);
        }
        m
    }

    pub fn residual_vector(&self, p: &DVector<f64>) -> DVector<f64> {
        let g = &self.grid;
        DVector::from_fn(g.samples(), |i, _| {
            let [d, v, a] = self.motion(p, i);
            g.weight * (a + g.damping * v + g.force(i, d).0 - g.forcing[i])
        })
    }

    /// J = integral of E^2 over one period.
    pub fn cost(&self, p: &DVector<f64>) -> f64 {
        self.residual_vector(p).norm_squared()
    }

    pub fn jacobian_matrix(&self, p: &DVector<f64>) -> DMatrix<f64> {
        let g = &self.grid;
        let mut jac = DMatrix::zeros(g.samples(), p.len());
        for i in 0..g.samples() {
            let d = self.motion(p, i)[0];
            let ks = g.force(i, d).1;
            jac[(i, 0)] = g.weight * ks;
            for (j, &k) in g.orders.iter().enumerate() {
                let kw = k as f64 * g.omega;
                let (s, c) = (self.sines[j][i], self.cosines[j][i]);
                jac[(i, 1 + 2 * j)] = g.weight * ((ks - kw * kw) * s + g.damping * kw * c);
                jac[(i, 2 + 2 * j)] = g.weight * ((ks - kw * kw) * c - g.damping * kw * s);
            }
        }
        jac
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Dense {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.params.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residual_vector(&self.params))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        Some(self.jacobian_matrix(&self.params))
    }
}

/// The simplex search's cost.
#[cfg(feature = "simplex")]
pub(super) struct SimplexCost<'a>(pub &'a Dense);

#[cfg(feature = "simplex")]
impl argmin::core::CostFunction for SimplexCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.0.cost(&DVector::from_column_slice(p)))
    }
}
