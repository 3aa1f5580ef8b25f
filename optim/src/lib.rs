//! ringpack-optim: design studies around the ringpack solver.
//!
//! For now: normalised sensitivities of the summary figures to the design
//! variables at a design (the local half of a DOE), evaluated in parallel with
//! rayon. The constrained optimisers (SQP with clarabel, argmin's derivative-free
//! methods, Pareto fronts) build on this crate in their own issue.

pub mod sensitivity;

pub use sensitivity::{sensitivities, Sensitivity, DESIGN_FIELDS};
