//! Why a continued branch ended: one type for every continuation (an exact branch, harmonic
//! balance's branch), told in the words of the output that reports it. A boundary's curves end
//! in [`crate::continuation::CurveEnd`], the boundary format's own vocabulary.

/// Why a branch ended. `at` is the continued parameter's value where it did.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// It left the range: its last point lies on this edge (harmonic balance: or just short of
    /// it, where the balance could not be solved there).
    Edge(f64),
    /// It left the range at the edge it started from: the branch turned back.
    TurnedBack(f64),
    /// A branch of twice the period rejoined the branch of `period` it came from.
    Rejoined {
        /// The period of the branch it rejoined.
        period: u32,
        /// Where.
        at: f64,
    },
    /// Back where it began: a closed branch (an isola), once round.
    Closed(f64),
    /// A hook of the caller ended it.
    Stopped,
    /// No corrector converged down to the smallest step (`step_min`), or the branch stopped
    /// moving, after the point at `at`.
    Stalled {
        /// The last point's parameter.
        at: f64,
        /// The smallest step.
        step_min: f64,
    },
    /// It used its `max_points` by `at`.
    MaxPoints {
        /// The last point's parameter.
        at: f64,
        /// The points it was allowed.
        max_points: usize,
    },
    /// Its amplitude passed a bound far above every damped response: it climbs a pole of the
    /// periodic response, with the spectral radius of the monodromy there.
    Unbounded {
        /// Where it passed the bound.
        at: f64,
        /// Its amplitude there.
        amplitude: f64,
        /// The spectral radius of the monodromy there, where it could be computed.
        radius: Option<f64>,
    },
}

impl End {
    /// The parameter's value where the branch ended, where it has one.
    pub fn at(&self) -> Option<f64> {
        match *self {
            End::Edge(at) | End::TurnedBack(at) | End::Closed(at) => Some(at),
            End::Rejoined { at, .. } | End::Stalled { at, .. } | End::MaxPoints { at, .. } => Some(at),
            End::Unbounded { at, .. } => Some(at),
            End::Stopped => None,
        }
    }

    /// The words of an exact branch's end (`backlash branch`), the continued parameter named
    /// `key`.
    pub fn words(&self, key: &str) -> String {
        match self {
            End::Edge(at) => format!("reached the range's other end, {key} = {at}"),
            End::TurnedBack(at) => format!("turned back to where it started, {key} = {at}"),
            End::Rejoined { period, at } => format!("rejoined the period-{period} branch at {key} = {at}"),
            End::Closed(at) => format!("closed on itself at {key} = {at}"),
            End::Stopped => "stopped".into(),
            End::Stalled { at, step_min } => {
                format!(
                    "stalled at {key} = {at} (the step fell below {step_min}; the orbit may graze a breakpoint there)"
                )
            }
            End::MaxPoints { at, max_points } => format!("used up its {max_points} points at {key} = {at}"),
            End::Unbounded { at, amplitude, .. } => {
                format!("grows without bound at {key} = {at} (amplitude {amplitude:.3e})")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::End;

    #[test]
    fn an_exact_branchs_ends_keep_their_words() {
        let cases = [
            (End::Edge(1.1), "reached the range's other end, omega = 1.1"),
            (End::TurnedBack(0.6), "turned back to where it started, omega = 0.6"),
            (End::Rejoined { period: 2, at: 0.97 }, "rejoined the period-2 branch at omega = 0.97"),
            (End::Closed(0.8), "closed on itself at omega = 0.8"),
            (
                End::Stalled { at: 0.9, step_min: 1e-7 },
                "stalled at omega = 0.9 (the step fell below 0.0000001; the orbit may graze a breakpoint there)",
            ),
            (End::MaxPoints { at: 1.0, max_points: 20 }, "used up its 20 points at omega = 1"),
        ];
        for (end, words) in cases {
            assert_eq!(end.words("omega"), words);
            assert!(end.at().is_some());
        }
        assert_eq!(End::Stopped.at(), None);
    }
}
