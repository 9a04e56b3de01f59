//! The events' own conditions, as residuals in dimensionless unknowns, and a Newton solver on
//! them with a finite-difference Jacobian: square systems locate an event along a branch;
//! one unknown more and an arc-length constraint continue it as a curve in two parameters.
//!
//! Unknowns: the state z at t = 0 (d in units of the displacement scale, d' of that times w),
//! the parameters (each in units of its range) and, for a grazing, the time of the touch t_g
//! (in units of the base model's excitation period). The conditions:
//! - every event: P^n(z; p) - z = 0, the orbit closes;
//! - fold: det(M - I) = 0, a multiplier at +1; period doubling: det(M + I) = 0, one at -1
//!   (a determinant is unchanged by the diagonal scaling, so both are dimensionless);
//! - grazing of the breakpoint k: u(t_g) = k and u'(t_g) = 0, u = d - e(t).

use super::orbit::relative_motion;
use super::Family;
use crate::arclength::{self, events, Constraint, Corrected, Corrector, Problem};
use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::model::State;
use nalgebra::{DMatrix, DVector};

/// The condition that defines an event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Condition {
    Fold,
    Doubling,
    /// A grazing of this breakpoint of fs.
    Grazing(f64),
}

/// The units the unknowns are measured in.
#[derive(Debug, Clone)]
pub(crate) struct Units {
    pub d: f64,
    pub v: f64,
    /// One per parameter: its range's width.
    pub parameters: Vec<f64>,
    /// The excitation period of the base model: the unit of t_g.
    pub period: f64,
}

impl Units {
    pub fn of(family: &Family, spans: &[f64]) -> Units {
        Units { d: family.scales.d, v: family.scales.v, parameters: spans.to_vec(), period: family.base.period() }
    }
}

/// The system of one event in one or two parameters.
pub(crate) struct EventSystem<'a, 'f> {
    pub family: &'a Family<'f>,
    pub condition: Condition,
    pub units: Units,
}

impl EventSystem<'_, '_> {
    /// Unknowns: z (2), the parameters, t_g for a grazing.
    pub fn unknowns(&self) -> usize {
        2 + self.units.parameters.len() + usize::from(matches!(self.condition, Condition::Grazing(_)))
    }

    /// Equations: closure (2) and the condition (1, or 2 for a grazing).
    pub fn equations(&self) -> usize {
        2 + if matches!(self.condition, Condition::Grazing(_)) { 2 } else { 1 }
    }

    /// Unknowns in their own units from dimensionless x: (z, parameters, t_g).
    pub fn split(&self, x: &DVector<f64>) -> ([f64; 2], Vec<f64>, Option<f64>) {
        let u = &self.units;
        let np = u.parameters.len();
        let z = [x[0] * u.d, x[1] * u.v];
        let p: Vec<f64> = (0..np).map(|i| x[2 + i] * u.parameters[i]).collect();
        let t = matches!(self.condition, Condition::Grazing(_)).then(|| x[2 + np] * u.period);
        (z, p, t)
    }

    /// Dimensionless x from (z, parameters, t_g).
    pub fn join(&self, z: [f64; 2], p: &[f64], t: Option<f64>) -> DVector<f64> {
        let u = &self.units;
        let mut x = vec![z[0] / u.d, z[1] / u.v];
        x.extend(p.iter().zip(&u.parameters).map(|(v, s)| v / s));
        if let Some(t) = t {
            x.push(t / u.period);
        }
        DVector::from_vec(x)
    }

    /// The closure and the event's condition at x, each dimensionless.
    pub fn residual(&self, x: &DVector<f64>) -> Result<DVector<f64>> {
        let (z, p, t) = self.split(x);
        let (model, flow) = self.family.flow(&p)?;
        let span = self.family.span(&model);
        let (end, m) = flow.transition(0.0, z, span)?;
        let mut r = vec![(end[0] - z[0]) / self.units.d, (end[1] - z[1]) / self.units.v];
        match self.condition {
            Condition::Fold => r.push(events::fold_multiplier::<State>(&m)),
            Condition::Doubling => r.push(events::doubling::<State>(&m)),
            Condition::Grazing(knot) => {
                // The orbit is periodic: the touch's time counts modulo its period.
                let t = t.unwrap_or(0.0).rem_euclid(span);
                let fs = model.restoring_function();
                let [u, du, _] = relative_motion(&flow, &model, &fs, 0.0, z, t);
                r.push((u - knot) / self.units.d);
                r.push(du / self.units.v);
            }
        }
        if r.iter().all(|v| v.is_finite()) {
            Ok(DVector::from_vec(r))
        } else {
            Err(Error::Solver("the event's residual is not finite".into()))
        }
    }

    /// The Jacobian of the residual at x by one-sided differences (the residual at x given).
    pub fn jacobian(&self, x: &DVector<f64>, r: &DVector<f64>) -> Result<DMatrix<f64>> {
        let (m, k) = (self.equations(), self.unknowns());
        let mut j = DMatrix::zeros(m, k);
        for c in 0..k {
            let mut step = 1e-7 * x[c].abs().max(1.0);
            let mut moved = x.clone();
            moved[c] += step;
            let shifted = match self.residual(&moved) {
                Ok(v) => v,
                Err(_) => {
                    // The other side, where a parameter sits at the end of its allowed range.
                    step = -step;
                    moved[c] = x[c] + step;
                    self.residual(&moved)?
                }
            };
            j.set_column(c, &((shifted - r) / step));
        }
        Ok(j)
    }

    /// Newton from x0 with the core's corrector: a square system (`Constraint::Square`)
    /// solves the event alone; one unknown more and the arc-length hyperplane (or a fixed
    /// unknown) continue it as a curve.
    pub fn solve(&self, x0: &DVector<f64>, constraint: Constraint, corrector: &Corrector) -> Result<DVector<f64>> {
        Ok(self.corrected(x0, constraint, corrector)?.x)
    }

    /// [`EventSystem::solve`] with the Jacobian there (for the tangent) and the steps taken.
    pub fn corrected(&self, x0: &DVector<f64>, constraint: Constraint, corrector: &Corrector) -> Result<Corrected<()>> {
        arclength::correct(&mut &*self, x0.clone(), constraint, corrector)
    }

    /// The unit tangent of the solution curve at x (one unknown more than equations), turned
    /// to agree with `previous`.
    pub fn tangent(&self, x: &DVector<f64>, previous: &DVector<f64>) -> Result<DVector<f64>> {
        let r = self.residual(x)?;
        let j = self.jacobian(x, &r)?;
        arclength::tangent(&j, previous).ok_or_else(|| Error::Solver("the curve has no tangent here".into()))
    }
}

/// The event's equations as the core's problem: residual, finite-difference Jacobian, and the
/// largest residual as its size (every entry is dimensionless already).
impl Problem for &EventSystem<'_, '_> {
    type Extra = ();

    fn evaluate(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, ())> {
        let r = self.residual(x)?;
        let j = self.jacobian(x, &r)?;
        Ok((r, j, ()))
    }

    fn residual_size(&self, _: &DVector<f64>, residual: &DVector<f64>) -> f64 {
        residual.amax()
    }
}
