//! What the steady-state search needs of the system it runs on, for a state of any dimension:
//! its flow, excitation period, the units its states are measured in, whether it is damped, and
//! the bound its motion stays within. One gear pair is [`Pair`]; a train gives its own.

use crate::error::{Error, Result};
use crate::flow::Flow;
use crate::growth::Growth;
use crate::model::{Model, State};
use crate::periodic::Scales;
use crate::space::Space;

/// A system the search runs on.
pub trait Searched<S: Space> {
    /// Its flow.
    fn flow(&self) -> &dyn Flow<S>;

    /// The excitation period T.
    fn period(&self) -> f64;

    /// The unit of each entry of a state (displacements, and velocities in them times w).
    fn units(&self) -> S;

    /// No damping: its orbits are at best neutral.
    fn undamped(&self) -> bool;

    /// The bound a motion from `start` stays within.
    fn growth(&self, start: &S) -> Box<dyn Bounded<S> + '_>;

    /// Refuses a run over `span` the system cannot take (its oscillation limit), saying `what`.
    fn check_run(&self, span: f64, what: &str) -> Result<()>;
}

/// The growth bound of a run.
pub trait Bounded<S> {
    /// Ok while z, reached at t, is within the bound; else the response is unbounded.
    fn check(&self, z: &S, t: f64) -> Result<()>;

    /// A flow's error as [`Error::Unbounded`] where its numbers overflowed (`t` the time
    /// reached before the run).
    fn explain(&self, error: Error, t: f64) -> Error;
}

/// One gear pair: a flow of the model.
#[derive(Clone, Copy)]
pub struct Pair<'a> {
    /// The flow.
    pub flow: &'a dyn Flow,
    /// The model it solves.
    pub model: &'a Model,
}

impl Searched<State> for Pair<'_> {
    #[inline]
    fn flow(&self) -> &dyn Flow<State> {
        self.flow
    }

    #[inline]
    fn period(&self) -> f64 {
        self.model.period()
    }

    #[inline]
    fn units(&self) -> State {
        Scales::of(self.model).units()
    }

    #[inline]
    fn undamped(&self) -> bool {
        self.model.damping == 0.0
    }

    #[inline]
    fn growth(&self, start: &State) -> Box<dyn Bounded<State> + '_> {
        Box::new(PairGrowth { growth: Growth::new(self.model, *start), model: self.model })
    }

    #[inline]
    fn check_run(&self, span: f64, what: &str) -> Result<()> {
        self.model.check_run(span, what)
    }
}

/// The pair's growth bound.
struct PairGrowth<'a> {
    growth: Growth,
    model: &'a Model,
}

impl Bounded<State> for PairGrowth<'_> {
    #[inline]
    fn check(&self, z: &State, t: f64) -> Result<()> {
        self.growth.check(self.model, *z, t)
    }

    #[inline]
    fn explain(&self, error: Error, t: f64) -> Error {
        self.growth.explain(self.model, error, t)
    }
}
