//! What a march may spend, and the caller's word to stop: a [`Budget`] of work
//! units and an optional cancellation flag, both read between the steps of the
//! march (and between the film-gas coupling passes of one step), never a clock.
//!
//! The core does no timing (the architecture invariant): a wall-clock limit is
//! the caller's, who sets the flag from its own timer; a client that goes away
//! sets it from a drop guard. The work done is counted, not timed, in the units
//! of [`super::work_estimate`] (about a microsecond of one core each), so that
//! the same request stops at the same step on any machine and whatever the
//! thread count:
//!
//! * the film: every Newton iteration of every film solve of a step (the fast
//!   path, the bracketed fallback's trials, every coupling pass; in `2d` every
//!   station solved, a station that copies another's film not counted) costs
//!   [`FILM_UNITS_PER_NODE_ITERATION`] a node, and every solve
//!   [`FILM_UNITS_PER_NODE_SOLVE`] a node beside (it integrates the film's and
//!   the asperities' load over the face: the exact Greenwood-Tripp integrals
//!   are most of a failed step's time);
//! * the gas: every Newton iteration of the pack's pressures costs
//!   [`GAS_UNITS_PER_ITERATION`];
//! * `2d`: the conformity table, as estimated ([`CONFORMITY_TABLE_UNITS`]).
//!
//! The weights were fitted to the wall time of the default case and of the
//! issue's failing case (a 0.3 mm ring at 5000 N, 61 and 201 nodes; the count
//! follows the wall time within 1.5x over the three, docs/reliability.md §3)
//! and scaled so that the default case's converged cycle counts what the
//! estimate charges a cycle (4.6e4 units).
//!
//! A march that converges as the estimate assumes spends about what the
//! estimate says; one that does not (failed steps, fallbacks, eight coupling
//! passes a step, every cycle up to `max_cycles`) spends what it really does,
//! and stops with [`Stop::OverBudget`] once that passes the limit.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

/// Units of one film Newton iteration, a node.
pub const FILM_UNITS_PER_NODE_ITERATION: f64 = 0.38;

/// Units of one film solve (its load integrals), a node.
pub const FILM_UNITS_PER_NODE_SOLVE: f64 = 0.76;

/// The units of a film of `nodes` nodes that took `iterations` Newton
/// iterations over `solves` solves.
pub fn film_units(nodes: usize, iterations: usize, solves: usize) -> f64 {
    nodes as f64
        * (iterations as f64 * FILM_UNITS_PER_NODE_ITERATION
            + solves as f64 * FILM_UNITS_PER_NODE_SOLVE)
}

/// Units of one Newton iteration of the gas pack's pressures.
pub const GAS_UNITS_PER_ITERATION: f64 = 0.38;

/// Units of the `2d` conformity table (65 QPs on 139 beam nodes: 81 ms), as
/// [`super::work_estimate`] charges it.
pub const CONFORMITY_TABLE_UNITS: f64 = 2.0e5;

/// Why a march stopped before its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The caller set the cancellation flag (its client went away, or its
    /// wall-clock limit passed).
    Cancelled,
    /// The work done passed the budget's limit.
    OverBudget {
        /// Work done when the march stopped [units].
        done: f64,
        /// The limit [units].
        max_work: f64,
    },
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Cancelled => f.write_str("the evaluation was cancelled"),
            Stop::OverBudget { done, max_work } => write!(
                f,
                "the evaluation had done {done:.3e} units of work, past its limit of \
                 {max_work:.3e}"
            ),
        }
    }
}

impl std::error::Error for Stop {}

/// The work a run may do and the flag that stops it (see the module doc). One
/// budget may span several marches (an engine's cylinder modes, a deactivated
/// cylinder's second pass): the work adds up.
#[derive(Debug)]
pub struct Budget {
    max_work: f64,
    cancel: Option<Arc<AtomicBool>>,
    /// Work done, in units of 2^-10 (integer, so that it adds up exactly).
    done: AtomicU64,
}

/// Fixed-point scale of [`Budget::done`] (units of 2^-10).
const SCALE: f64 = 1024.0;

impl Budget {
    /// No limit and no flag: a march that always reaches its verdict.
    pub fn unlimited() -> Self {
        Self::new(f64::INFINITY)
    }

    /// A limit of `max_work` units (infinite: none).
    pub fn new(max_work: f64) -> Self {
        Budget {
            max_work,
            cancel: None,
            done: AtomicU64::new(0),
        }
    }

    /// This budget, stopped also when `flag` is set.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The limit [units].
    pub fn max_work(&self) -> f64 {
        self.max_work
    }

    /// Work done so far [units].
    pub fn done(&self) -> f64 {
        self.done.load(Ordering::Relaxed) as f64 / SCALE
    }

    /// Count `units` of work done.
    pub fn charge(&self, units: f64) {
        // (Saturating: a count past 2^54 units is past any limit.)
        let q = (units.max(0.0) * SCALE).round().min(u64::MAX as f64) as u64;
        let _ = self
            .done
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |d| {
                Some(d.saturating_add(q))
            });
    }

    /// Whether the march may go on: [`Stop::Cancelled`] once the flag is set,
    /// [`Stop::OverBudget`] once the work done passes the limit.
    pub fn check(&self) -> Result<(), Stop> {
        if self
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            return Err(Stop::Cancelled);
        }
        let done = self.done();
        if done > self.max_work {
            return Err(Stop::OverBudget {
                done,
                max_work: self.max_work,
            });
        }
        Ok(())
    }
}

impl Default for Budget {
    fn default() -> Self {
        Self::unlimited()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_stops_past_its_limit_or_on_its_flag() {
        let b = Budget::new(10.0);
        b.charge(4.0);
        b.charge(6.0);
        assert_eq!(b.done(), 10.0);
        assert_eq!(b.check(), Ok(()));
        b.charge(0.5);
        assert_eq!(
            b.check(),
            Err(Stop::OverBudget {
                done: 10.5,
                max_work: 10.0
            })
        );
        let flag = Arc::new(AtomicBool::new(false));
        let b = Budget::unlimited().with_cancel(flag.clone());
        b.charge(1e30);
        assert_eq!(b.check(), Ok(()));
        flag.store(true, Ordering::Relaxed);
        assert_eq!(b.check(), Err(Stop::Cancelled));
    }
}
