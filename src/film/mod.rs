//! The lubricant film between the ring face and the liner.
//!
//! * [`flow_factors`]: Patir-Cheng pressure, shear-flow and shear-stress factors and
//!   the average gap (seed 001 eq 17, App. 2; seed 002 eq 4).
//! * [`reynolds`]: the 1D average Reynolds equation with JFO / Reynolds /
//!   half-Sommerfeld cavitation, optionally coupled to the ring's load balance.
//! * [`friction`]: viscous (flow-factor shear, Eyring limit) and boundary friction
//!   (seed 000 eq 12).
//! * [`tridiag`]: the banded linear algebra the Newton iteration needs.

pub mod flow_factors;
pub mod friction;
pub mod reynolds;
pub mod reynolds2d;
pub mod tridiag;

pub use reynolds::{
    Cavitation, CavityVenting, FilmBalance, FilmGrid, FilmSettings, FilmSolver, FilmState,
    FlowRoughness, LoadTarget, SolveReport, StepConditions,
};
