//! The continuation core: one predictor-corrector for every continuation of the program. A
//! [`Problem`] is n equations R(x) = 0 in n + 1 dimensionless unknowns (an orbit's state, its
//! parameter, an event's own unknowns); [`correct`] is Newton on it with one more equation (the
//! arc-length hyperplane, a fixed unknown, or none for a square system), [`tangent`] the unit
//! null vector of its Jacobian, and [`Stepper`] the step control. `branch`, `boundary`, the
//! events' location and harmonic balance's continuation all run on it, with one settings struct,
//! [`ContinuationSettings`]; the events' test functions are in [`events`].

mod end;
pub mod events;
mod fixed_points;
mod settings;

pub use end::End;
pub use fixed_points::{FixedPoints, Image, PeriodMap};
pub use settings::{ContinuationSettings, MAX_POINTS, SETTING_KEYS};

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// n equations in dimensionless unknowns: the problem apart from the algorithm.
pub trait Problem {
    /// What an evaluation gives besides R and its Jacobian (an orbit's monodromy).
    type Extra;

    /// R(x) (n entries), its Jacobian dR/dx (n rows, one column per unknown) and the extra.
    fn evaluate(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, Self::Extra)>;

    /// The size of R at x relative to the problem's own scale: the corrector compares it with
    /// its tolerance.
    fn residual_size(&self, x: &DVector<f64>, residual: &DVector<f64>) -> f64;
}

/// The equation that closes the system of one unknown more than equations.
#[derive(Debug, Clone, Copy)]
pub enum Constraint<'a> {
    /// None: the system is square (an event located on its own condition).
    Square,
    /// tangent . (x - predicted) = 0: the arc-length hyperplane.
    Arclength {
        /// The hyperplane's normal, the branch's tangent.
        tangent: &'a DVector<f64>,
        /// The predicted point it passes through.
        predicted: &'a DVector<f64>,
    },
    /// x[column] = value: the parameter held (a branch's first point, an edge of the range).
    Fixed {
        /// The unknown held.
        column: usize,
        /// Its value.
        value: f64,
    },
}

impl Constraint<'_> {
    /// The constraint's residual at x, and its row of the Jacobian (None for a square system).
    fn at(&self, x: &DVector<f64>) -> Option<(f64, DVector<f64>)> {
        match *self {
            Constraint::Square => None,
            Constraint::Arclength { tangent, predicted } => Some((tangent.dot(&(x - predicted)), tangent.clone())),
            Constraint::Fixed { column, value } => {
                let mut row = DVector::zeros(x.len());
                row[column] = 1.0;
                Some((x[column] - value, row))
            }
        }
    }
}

/// The corrector's knobs (from [`ContinuationSettings`], where each is documented).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corrector {
    /// The largest residual size accepted.
    pub tolerance: f64,
    /// Newton steps at most (the point after the last is checked too).
    pub iterations: usize,
    /// The longest Newton step, in the unknowns' units: longer ones are shortened to it (the
    /// maps continued are only piecewise smooth).
    pub newton_step: f64,
    /// How near its constraint the accepted point must lie.
    pub on_hyperplane: f64,
    /// The last Newton step of an accepted point, relative to 1 + max |x|, at most (infinite:
    /// not checked).
    pub step_tolerance: f64,
    /// Newton steps taken at least, even where the prediction meets the tolerance.
    pub min_steps: usize,
    /// A step longer than this times 1 + max |x| has diverged.
    pub divergence: f64,
}

/// A point the corrector accepted.
#[derive(Debug, Clone)]
pub struct Corrected<E> {
    /// The point.
    pub x: DVector<f64>,
    /// The Jacobian of R there, or at the iterate before where the corrector settled on a
    /// step below its `step_tolerance` (for the tangent).
    pub jacobian: DMatrix<f64>,
    /// What the evaluation there gave besides.
    pub extra: E,
    /// The Newton steps taken until the residual was within the tolerance (those that only
    /// settled the last step are not counted): how hard the prediction was to correct.
    pub iterations: usize,
}

impl<E> Corrected<E> {
    /// The unit tangent of the solution curve there, turned to agree with `along`.
    pub fn tangent(&self, along: &DVector<f64>) -> Option<DVector<f64>> {
        tangent(&self.jacobian, along)
    }
}

/// Newton on R(x) = 0 closed by `constraint`, from `guess`. With an infinite `step_tolerance`
/// it accepts the first iterate (after `min_steps`) whose residual size is within the
/// tolerance and its constraint within `on_hyperplane`; with a finite one, the iterate after a
/// step within `step_tolerance` (relative to 1 + max |x|) from one within the tolerance, or
/// after the last step one within the tolerance. Fails where a step is not finite or diverges,
/// where the system is singular, or after `iterations` steps.
pub fn correct<P: Problem>(
    problem: &mut P,
    guess: DVector<f64>,
    constraint: Constraint,
    corrector: &Corrector,
) -> Result<Corrected<P::Extra>> {
    let mut x = guess;
    let mut size = f64::INFINITY;
    let settle = corrector.step_tolerance.is_finite();
    // The steps until the residual was first within the tolerance: those after only settle it.
    let mut reached = None;
    for iteration in 0..=corrector.iterations {
        let (r, jacobian, extra) = problem.evaluate(&x)?;
        size = problem.residual_size(&x, &r);
        if size <= corrector.tolerance && reached.is_none() {
            reached = Some(iteration);
        }
        let closing = constraint.at(&x);
        let along = closing.as_ref().map_or(0.0, |c| c.0);
        let within =
            iteration >= corrector.min_steps && size <= corrector.tolerance && along.abs() <= corrector.on_hyperplane;
        if within && (!settle || iteration == corrector.iterations) {
            return Ok(Corrected { x, jacobian, extra, iterations: iteration });
        }
        if iteration == corrector.iterations {
            break;
        }
        let (rows, columns) = jacobian.shape();
        let (matrix, rhs) = match closing {
            Some((value, row)) => {
                let a = bordered(&jacobian, &row);
                let mut rhs = DVector::zeros(rows + 1);
                rhs.rows_mut(0, rows).copy_from(&(-&r));
                rhs[rows] = -value;
                (a, rhs)
            }
            None => (jacobian.clone(), -&r),
        };
        if matrix.nrows() != columns {
            return Err(Error::Solver(format!("a system of {} equations in {columns} unknowns", matrix.nrows())));
        }
        let Some(dx) = matrix.lu().solve(&rhs) else { break };
        let length = dx.amax();
        if !length.is_finite() {
            break;
        }
        let shrink = if length > corrector.newton_step { corrector.newton_step / length } else { 1.0 };
        x += dx * shrink;
        if !x.iter().all(|v| v.is_finite()) || length > corrector.divergence * (1.0 + x.amax()) {
            break;
        }
        // Settled: the step from a point within the tolerance was below step_tolerance. The
        // Jacobian is the last iterate's, that close to x.
        if settle && size <= corrector.tolerance && length * shrink <= corrector.step_tolerance * (1.0 + x.amax()) {
            return Ok(Corrected { x, jacobian, extra, iterations: reached.unwrap_or(iteration) });
        }
    }
    Err(Error::NotConverged {
        solver: "the continuation's corrector".into(),
        iterations: corrector.iterations,
        residual: size,
    })
}

/// J with `row` below it: the system closed by one more equation.
fn bordered(jacobian: &DMatrix<f64>, row: &DVector<f64>) -> DMatrix<f64> {
    let rows = jacobian.nrows();
    let mut a = jacobian.clone().insert_row(rows, 0.0);
    a.row_mut(rows).copy_from(&row.transpose());
    a
}

/// The unit null vector of J (one column more than rows), turned to agree with `along`: the
/// bordered system [J; along] t = e_n, normalised.
pub fn tangent(jacobian: &DMatrix<f64>, along: &DVector<f64>) -> Option<DVector<f64>> {
    let rows = jacobian.nrows();
    let mut rhs = DVector::zeros(rows + 1);
    rhs[rows] = 1.0;
    let t = bordered(jacobian, along).lu().solve(&rhs)?;
    let norm = t.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let t = t / norm;
    Some(if t.dot(along) < 0.0 { -t } else { t })
}

/// The step control of the predictor x + h t: a failed corrector retries shorter, a fast one
/// lengthens the next step, a slow one shortens it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepper {
    /// The next step.
    pub h: f64,
    settings: ContinuationSettings,
}

impl Stepper {
    /// The first step of `settings`.
    pub fn new(settings: &ContinuationSettings) -> Stepper {
        Stepper { h: settings.step, settings: *settings }
    }

    /// The predicted point h along t from x.
    pub fn predict(&self, x: &DVector<f64>, t: &DVector<f64>) -> DVector<f64> {
        x + t * self.h
    }

    /// A corrector failed: the step shortens by `retry`. False once it is below `step_min`
    /// (the continuation has stalled).
    pub fn failed(&mut self) -> bool {
        self.h *= self.settings.retry;
        self.h >= self.settings.step_min
    }

    /// A corrector converged in `iterations` Newton steps: the next step grows by `grow`
    /// where it was fast (at most `fast_iterations`) and shrinks by `shrink` where slow (at
    /// least `slow_iterations`), within [step_min, step_max].
    pub fn accepted(&mut self, iterations: usize) {
        let s = &self.settings;
        if iterations <= s.fast_iterations {
            self.h = (self.h * s.grow).min(s.step_max);
        } else if iterations >= s.slow_iterations {
            self.h = (self.h * s.shrink).max(s.step_min);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit circle x0^2 + x1^2 = 1 in two unknowns.
    struct Circle;

    impl Problem for Circle {
        type Extra = ();
        fn evaluate(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>, ())> {
            let r = DVector::from_element(1, x[0] * x[0] + x[1] * x[1] - 1.0);
            Ok((r, DMatrix::from_row_slice(1, 2, &[2.0 * x[0], 2.0 * x[1]]), ()))
        }
        fn residual_size(&self, _: &DVector<f64>, r: &DVector<f64>) -> f64 {
            r.amax()
        }
    }

    fn corrector() -> Corrector {
        let s = ContinuationSettings::default();
        s.corrector()
    }

    #[test]
    fn the_corrector_lands_on_the_circle_on_the_hyperplane_and_at_a_fixed_unknown() {
        let t = DVector::from_column_slice(&[0.0, 1.0]);
        let predicted = DVector::from_column_slice(&[1.0, 0.3]);
        let c = correct(
            &mut Circle,
            predicted.clone(),
            Constraint::Arclength { tangent: &t, predicted: &predicted },
            &corrector(),
        )
        .unwrap();
        // On the hyperplane x1 = 0.3 and the circle.
        assert!((c.x[1] - 0.3).abs() < 1e-14 && (c.x[0] - (1.0f64 - 0.09).sqrt()).abs() < 1e-12);
        let tangent = c.tangent(&t).unwrap();
        // Perpendicular to the radius, turned along +x1.
        assert!(tangent.dot(&c.x).abs() < 1e-12 && tangent[1] > 0.0);
        let fixed = correct(&mut Circle, predicted, Constraint::Fixed { column: 0, value: 0.6 }, &corrector()).unwrap();
        assert!((fixed.x[1] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn a_corrector_that_cannot_converge_says_so() {
        // The line x1 = 2 misses the circle.
        let t = DVector::from_column_slice(&[0.0, 1.0]);
        let predicted = DVector::from_column_slice(&[0.0, 2.0]);
        let c = correct(
            &mut Circle,
            predicted.clone(),
            Constraint::Arclength { tangent: &t, predicted: &predicted },
            &corrector(),
        );
        assert!(matches!(c, Err(Error::NotConverged { .. })), "{c:?}");
    }

    #[test]
    fn the_stepper_retries_shorter_and_grows_after_fast_correctors() {
        let s = ContinuationSettings::default();
        let mut stepper = Stepper::new(&s);
        stepper.accepted(0);
        assert_eq!(stepper.h, (s.step * s.grow).min(s.step_max));
        let mut failures = 0;
        while stepper.failed() {
            failures += 1;
        }
        assert!(stepper.h < s.step_min && failures > 5);
    }
}
