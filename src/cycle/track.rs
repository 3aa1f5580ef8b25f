//! One film track: the 1D film across the ring face at one place around the ring,
//! with what its time march carries from step to step (the film, the stored mass
//! of the last two steps for BDF2, the predictor's history, the liner's oil).
//! The film solver (grid and workspace) is not part of the track: the stepper
//! ([`super::stepper::Cycle`]) holds one per track, so that a track is pure state
//! that a caller can keep and start another design's march from.
//!
//! The axisymmetric (`1d`) cycle runs one track for the whole ring; the
//! circumferential (`2d`) one runs a track per station ([`super::circumferential`]),
//! each with the local clearance h_m + Delta_j in `state.h_m`.

use super::predictor::Predictor;
use crate::film::{FilmGrid, FilmSolver, FilmState, StepConditions};
use crate::lubricant::OilState;

/// The film at one station and its history.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The film: the warm start before a solve, the solution after.
    pub state: FilmState,
    /// The film before the prediction of the current step (kept while the ring
    /// is collapsed).
    pub film_before: FilmState,
    /// Extrapolation of the film in time.
    pub predictor: Predictor,
    /// Stored mass M^(n-1) per node [kg/m^2].
    pub mass_prev: Vec<f64>,
    /// Stored mass M^(n-2) per node [kg/m^2].
    pub mass_prev2: Vec<f64>,
    /// History term M_hist of the current step [kg/m^2].
    pub mass_hist: Vec<f64>,
    /// The oil on the liner this track meets and leaves (`None`: flooded).
    pub liner: Option<super::liner_oil::LinerOil>,
    /// Viscosity at the nodes of the last solve [Pa s].
    pub eta_node: Vec<f64>,
    /// Cavity pressure at the nodes of the last solve [Pa].
    pub pc_node: Vec<f64>,
    mass_next: Vec<f64>,
}

/// What the step's film conditions have in common over the tracks.
#[derive(Debug, Clone, Copy)]
pub struct Common<'a> {
    /// Oil at the contact temperature.
    pub oil: &'a OilState,
    /// Liner velocity in the ring frame [m/s].
    pub u: f64,
    /// Time-step coefficient of the storage term [s].
    pub dt_eff: f64,
    /// Pressure below the ring [Pa].
    pub p_lower: f64,
    /// Pressure above the ring [Pa].
    pub p_upper: f64,
    /// Release pressure of a closed cavity [Pa] (see [`crate::film::CavityVenting`]).
    pub p_cav: f64,
}

impl<'a> Common<'a> {
    /// The film conditions of a track whose history term is `mass_hist`.
    pub fn with<'b>(&self, mass_hist: &'b [f64], theta_inlet: f64) -> StepConditions<'b>
    where
        'a: 'b,
    {
        StepConditions {
            oil: self.oil,
            u: self.u,
            dt: self.dt_eff,
            p_lower: self.p_lower,
            p_upper: self.p_upper,
            p_cav: self.p_cav,
            theta_inlet,
            mass_prev: mass_hist,
        }
    }
}

impl Track {
    /// A track starting from the film `state`, its stored mass taken as the
    /// history under the conditions `c` (with the film solver of the track).
    pub fn new(solver: &FilmSolver, state: FilmState, c: &StepConditions) -> Self {
        let n = solver.grid().len();
        let mut mass = vec![0.0; n];
        solver.stored_mass(c, &state, &mut mass);
        Self {
            film_before: state.clone(),
            state,
            predictor: Predictor::new(n),
            mass_prev: mass.clone(),
            mass_prev2: vec![0.0; n],
            mass_hist: vec![0.0; n],
            liner: None,
            eta_node: vec![0.0; n],
            pc_node: vec![0.0; n],
            mass_next: mass,
        }
    }

    /// Fill the history term of a step of `dt` after one of `dt_before` [s]:
    /// variable-step BDF2 when two past levels exist, else backward Euler.
    /// Returns the time-step coefficient dt_eff [s]:
    /// dM/dt ~ [(1+2w)/(1+w) M^n - (1+w) M^(n-1) + w^2/(1+w) M^(n-2)] / dt_n
    ///       = (M^n - M_hist) / dt_eff,
    /// M_hist = ((1+w)^2 M^(n-1) - w^2 M^(n-2)) / (1+2w), dt_eff = dt_n (1+w)/(1+2w),
    /// w = dt_n / dt_(n-1); w = 1 gives the constant-step form.
    pub fn history(&mut self, two_levels: bool, dt: f64, dt_before: f64) -> f64 {
        if two_levels {
            let w = dt / dt_before;
            let den = 1.0 + 2.0 * w;
            let (c1, c2) = ((1.0 + w) * (1.0 + w) / den, w * w / den);
            for i in 0..self.mass_hist.len() {
                self.mass_hist[i] = c1 * self.mass_prev[i] - c2 * self.mass_prev2[i];
            }
            dt * (1.0 + w) / den
        } else {
            self.mass_hist.copy_from_slice(&self.mass_prev);
            dt
        }
    }

    /// The inlet film fraction from the oil on the liner ahead of the ring
    /// `oil_supply_m` (`None`: flooded), lagged one step: the inlet gap of the
    /// previous step. A layer h_oil on the liner moves with the liner and brings
    /// u h_oil into the gap; in the film's (JFO) flux that is (u/2) theta h_T at
    /// the inlet, so theta_in = min(2 h_oil / h_T,in, 1). (The same split puts half
    /// of a full film's gap on the liner behind a ring: a ring that leaves h_out
    /// on the liner passed a film of 2 h_out.)
    /// `grid` is the film grid of the track's solver.
    pub fn theta_inlet(
        &self,
        grid: &FilmGrid,
        oil_supply_m: Option<f64>,
        u: f64,
        sigma: f64,
    ) -> f64 {
        match oil_supply_m {
            None => 1.0,
            Some(h_oil) => {
                // (A layer is never negative; the clamp only guards the
                // bookkeeping of a tracked liner that went wrong.)
                let h_oil = h_oil.max(0.0);
                let hs = &grid.hs_node;
                let hs_in = if u >= 0.0 { hs[0] } else { hs[hs.len() - 1] };
                let h_in = crate::film::flow_factors::average_gap(self.state.h_m + hs_in, sigma).0;
                (2.0 * h_oil / h_in).min(1.0)
            }
        }
    }

    /// The friction of the solved film under the conditions `common` with the
    /// inlet film fraction `theta_inlet` (seed 000 eq 12), with the viscosity
    /// and the cavity pressure at its nodes kept on the track; `solver` is the
    /// track's film solver.
    pub fn film_friction(
        &mut self,
        solver: &mut FilmSolver,
        common: &Common,
        theta_inlet: f64,
        case: &crate::model::Case,
        law: &super::GtLaw,
    ) -> crate::film::friction::FrictionPerLength {
        let c = common.with(&self.mass_hist, theta_inlet);
        self.eta_node
            .copy_from_slice(solver.node_viscosity(&c, &self.state));
        self.pc_node
            .copy_from_slice(solver.node_cavity_pressure(&c, &self.state));
        crate::film::friction::friction(
            solver.grid(),
            &self.state,
            &c,
            solver.roughness(),
            case.solver.cavitation,
            law,
            case.surfaces.boundary_shear_coefficient,
            Some(&self.eta_node),
            &self.pc_node,
        )
    }

    /// Take the film and its history from `other`, a track that was solved with
    /// the same inputs (the same result, without solving again).
    pub fn copy_from(&mut self, other: &Track) {
        self.state.clone_from(&other.state);
        self.predictor.clone_from(&other.predictor);
        self.mass_prev.copy_from_slice(&other.mass_prev);
        self.mass_prev2.copy_from_slice(&other.mass_prev2);
        self.eta_node.copy_from_slice(&other.eta_node);
        self.pc_node.copy_from_slice(&other.pc_node);
        self.liner.clone_from(&other.liner);
    }

    /// Keep the solved film as the history of the next step; returns the film's
    /// mass balance residual (relative) and the oil its leading edge took in and
    /// its trailing edge let out over the step of `dt` [s] (kg/m, by `sweep`:
    /// the ring's distance from TDC before and after the step [m]). With a
    /// tracked liner, those are booked on it. `solver` is the track's film
    /// solver.
    pub fn advance(
        &mut self,
        solver: &mut FilmSolver,
        c: &Common,
        theta_inlet: f64,
        dt: f64,
        sweep: (f64, f64),
    ) -> Advanced {
        self.predictor.record(&self.state, dt);
        let cond = c.with(&self.mass_hist, theta_inlet);
        let bal = solver.mass_balance(&cond, &self.state);
        // Leading edge: the lower one on a downstroke (the sweep, not the sign
        // of u at the step's end, which is -0 at TDC).
        let (taken, left) = if sweep.1 >= sweep.0 {
            (bal.q_lower, bal.q_upper)
        } else {
            (-bal.q_upper, -bal.q_lower)
        };
        if let Some(l) = &mut self.liner {
            l.step(sweep.0, sweep.1, c.oil.density_atm(), taken * dt, left * dt);
        }
        solver.stored_mass(&cond, &self.state, &mut self.mass_next);
        self.mass_prev2.copy_from_slice(&self.mass_prev);
        self.mass_prev.copy_from_slice(&self.mass_next);
        Advanced {
            residual: bal.relative_residual,
            taken_kg_per_m: taken * dt,
            left_kg_per_m: left * dt,
        }
    }
}

/// What [`Track::advance`] found of the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advanced {
    /// The film's mass balance residual (relative).
    pub residual: f64,
    /// Oil taken in through the leading edge [kg/m].
    pub taken_kg_per_m: f64,
    /// Oil let out through the trailing edge [kg/m].
    pub left_kg_per_m: f64,
}
