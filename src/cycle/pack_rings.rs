//! The films of the rings below the top ring (issue 16; docs/model.md §15):
//! the second ring, each land of the oil ring, the marine engine's rings 3 and
//! 4. Each face is a film of its own, the 1D average Reynolds equation across
//! its width with its own profile, solved with its load balance at every crank
//! step exactly as the top ring's `1d` film is ([`super::load_balance`]):
//!
//!   (p_e + p_back) b = W_h(h_m) + W_a(h_m)   per unit circumference,
//!
//! p_e = 2 F_t / (D sum b) the ring's elastic pressure over the width of all its
//! lands [Pa], b the face's width [m], p_back the pressure of the volume behind
//! the ring, and the film's edges at the pressures of the volumes above and
//! below the face ([`crate::model::PackLand`]). The oil is at the liner
//! temperature where the face is (the top ring's position plus the face's depth
//! below it, held at the BDC temperature below the top ring's BDC position).
//! Friction is seed 000 eq 12 on each face, its whole-ring force the force per
//! length times pi D - g_hot.
//!
//! **Collapse.** Where the gas around a face carries more than presses the
//! ring on the liner at every film (the third land above the second land's
//! pressure, behind the second ring: reverse flow), the ring is pushed off the
//! liner radially, as the top ring is ([`crate::gas::collapse`]): the face
//! keeps its last film, carries no load and has no friction; the step is
//! recorded as collapsed, not failed. Its gas gap is not given to the gas
//! model (the top ring's is).
//!
//! **Coupling** (our simplification, named): the lower rings are stepped after
//! the top ring's film-gas coupling has converged, with that step's pressures;
//! their friction does not move the second ring in its groove (the gas model
//! holds it on its lower flank) and their films do not change the gas flow.
//! They are flooded at their leading edge. In `2d` they stay axisymmetric.
//!
//! Units: SI throughout.

use super::budget::{self, Budget};
use super::load_balance::solve_step;
use super::track::{Common, Track};
use super::{film_solver_for, GtLaw};
use crate::film::friction::FrictionPerLength;
use crate::film::{FilmSolver, FilmState, StepConditions};
use crate::gas::pack::Node;
use crate::model::{Case, PackLand};

/// What one face did at one crank step (whole-ring forces, SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LandStep {
    /// Minimum film h_m [m].
    pub min_film_m: f64,
    /// Friction on the face, + toward the head [N].
    pub friction_n: f64,
    /// Viscous part [N].
    pub viscous_friction_n: f64,
    /// Boundary part [N].
    pub boundary_friction_n: f64,
    /// |F v_p| [W].
    pub friction_power_w: f64,
    /// Piston velocity v_p [m/s], + toward the head.
    pub piston_velocity: f64,
    /// Load carried by the asperities [N].
    pub asperity_load_n: f64,
    /// Pressures above, behind and below the face [Pa].
    pub above_pa: f64,
    /// See `above_pa`.
    pub back_pa: f64,
    /// See `above_pa`.
    pub below_pa: f64,
    /// Film and load balance converged, or the ring is collapsed.
    pub converged: bool,
    /// The gas around the face carries more than presses the ring on the
    /// liner at every film the search tried (the face pushed off: radial
    /// collapse, `load_balance::StepOutcome::pushed_off`): no film, no
    /// friction.
    pub collapsed: bool,
    /// The bracketed fallback ran.
    pub used_fallback: bool,
    /// Newton iterations of the step.
    pub newton_iterations: usize,
    /// Load residual, relative to the load.
    pub load_residual: f64,
    /// Film mass balance residual (relative).
    pub mass_balance_residual: f64,
    /// Oil the face left on the liner above itself over the step: its
    /// trailing outflow on a downstroke, 0 on an upstroke [kg/m].
    pub oil_left_above_kg_per_m: f64,
}

/// The lower rings' films and their histories: part of the march's state.
#[derive(Debug, Clone, PartialEq)]
pub struct PackFilms {
    /// One track per face, in the order of [`Case::pack_lands`].
    pub tracks: Vec<Track>,
    /// Two past film levels exist (BDF2).
    pub two_levels: bool,
}

/// The pressures of one step at the pack's nodes [Pa].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodePressures {
    /// The cylinder.
    pub cylinder: f64,
    /// The five volumes of [`crate::gas::pack`].
    pub volumes: [f64; crate::gas::pack::VOLUMES],
    /// The crankcase (or scavenge space).
    pub crankcase: f64,
}

impl NodePressures {
    /// The pressure at `node` [Pa].
    pub fn at(&self, node: Node) -> f64 {
        match node {
            Node::Cylinder => self.cylinder,
            Node::Volume(k) => self.volumes[k],
            Node::Crankcase => self.crankcase,
        }
    }
}

/// Where the pack is at one step: the top ring's distance from TDC before and
/// after the step [m], the step and the one before it [s], the liner's
/// velocity in the ring frame u = -v_p and the piston's v_p [m/s].
#[derive(Debug, Clone, Copy)]
pub struct PackMotion {
    pub s_before: f64,
    pub s: f64,
    pub dt: f64,
    pub dt_before: f64,
    pub u: f64,
    pub vp: f64,
}

/// The lower rings of one case: their faces and a film solver for each.
pub struct PackRings<'a> {
    case: &'a Case,
    lands: &'a [PackLand],
    solvers: Vec<FilmSolver>,
}

impl<'a> PackRings<'a> {
    /// The lower rings of `case` (none where it has no pack lands).
    pub fn new(case: &'a Case) -> Self {
        let lands = &case.pack_lands[..];
        Self {
            case,
            lands,
            solvers: lands
                .iter()
                .map(|l| film_solver_for(case, &l.profile))
                .collect(),
        }
    }

    /// The faces.
    pub fn lands(&self) -> &[PackLand] {
        self.lands
    }

    /// Film nodes of each face (the case's `solver.axial_nodes`).
    fn nodes(&self) -> usize {
        self.case.solver.axial_nodes
    }

    /// The films of a cold start: flooded, at twice sigma, every volume at
    /// `p0` [Pa].
    pub fn cold(&self, p0: f64, dt: f64) -> PackFilms {
        let case = self.case;
        let sigma = case.surfaces.sigma();
        let stroke = case.geometry.stroke_m();
        let tracks = self
            .lands
            .iter()
            .zip(&self.solvers)
            .map(|(l, sv)| {
                let n = sv.grid().len();
                let oil = case
                    .lubricant
                    .at_temperature(case.liner_temperature.at(l.depth_below_top_m, stroke));
                let zero = vec![0.0; n];
                let c = StepConditions {
                    oil: &oil,
                    u: 0.0,
                    dt,
                    p_lower: p0,
                    p_upper: p0,
                    p_cav: case.solver.cavitation_pressure_pa,
                    theta_inlet: 1.0,
                    mass_prev: &zero,
                };
                Track::new(sv, FilmState::flooded(n, p0, 2.0 * sigma), &c)
            })
            .collect();
        PackFilms {
            tracks,
            two_levels: false,
        }
    }

    /// `films` can carry on this case's march: a face for each face, each with
    /// this case's film nodes.
    pub fn fits(&self, films: &PackFilms) -> bool {
        films.tracks.len() == self.lands.len()
            && films.tracks.iter().all(|t| t.state.p.len() == self.nodes())
    }

    /// Step every face through one crank step at the pressures `p`; the
    /// faces' records into `out` (one per face). Work is charged to `budget`.
    pub fn step(
        &mut self,
        films: &mut PackFilms,
        at: &PackMotion,
        p: &NodePressures,
        law: &GtLaw,
        budget: Option<&Budget>,
        out: &mut [LandStep],
    ) {
        let case = self.case;
        let stroke = case.geometry.stroke_m();
        let sigma = case.surfaces.sigma();
        let p_cav = case.solver.cavitation_pressure_pa;
        for (j, (land, sv)) in self.lands.iter().zip(self.solvers.iter_mut()).enumerate() {
            let t = &mut films.tracks[j];
            let depth = land.depth_below_top_m;
            let oil = case
                .lubricant
                .at_temperature(case.liner_temperature.at(at.s + depth, stroke));
            let dt_eff = t.history(films.two_levels, at.dt, at.dt_before);
            t.film_before.clone_from(&t.state);
            t.predictor.predict(&mut t.state, at.dt, p_cav);
            let (above, back, below) = (p.at(land.above), p.at(land.back), p.at(land.below));
            let common = Common {
                oil: &oil,
                u: at.u,
                dt_eff,
                p_lower: below,
                p_upper: above,
                p_cav,
            };
            let theta_inlet = 1.0;
            let cond = common.with(&t.mass_hist, theta_inlet);
            let load = (land.elastic_pressure_pa + back) * land.profile.axial_height_m;
            let solved = solve_step(sv, &cond, &mut t.state, load, &law.gt, sigma);
            let collapsed = !solved.converged && solved.pushed_off;
            if !solved.converged {
                // As the top ring's: a failed (or collapsed) step keeps the
                // last step's film.
                t.state.clone_from(&t.film_before);
            }
            let fr = if collapsed {
                FrictionPerLength::default()
            } else {
                t.film_friction(sv, &common, theta_inlet, case, law)
            };
            let sweep = (at.s_before + depth, at.s + depth);
            let adv = t.advance(sv, &common, theta_inlet, at.dt, sweep);
            if let Some(b) = budget {
                b.charge(budget::film_units(
                    sv.grid().len(),
                    solved.iterations,
                    solved.solves,
                ));
            }
            let len = land.face_length_m;
            let f = (fr.viscous + fr.boundary) * len;
            out[j] = LandStep {
                min_film_m: t.state.h_m,
                friction_n: f,
                viscous_friction_n: fr.viscous * len,
                boundary_friction_n: fr.boundary * len,
                friction_power_w: (f * at.vp).abs(),
                piston_velocity: at.vp,
                asperity_load_n: fr.asperity_load * len,
                above_pa: above,
                back_pa: back,
                below_pa: below,
                converged: solved.converged || collapsed,
                collapsed,
                used_fallback: solved.used_fallback,
                newton_iterations: solved.iterations,
                load_residual: solved.load_residual,
                // (A collapsed face's film was not solved: its balance is no
                // measure, as the top ring's is not.)
                mass_balance_residual: if collapsed { 0.0 } else { adv.residual },
                oil_left_above_kg_per_m: if sweep.1 > sweep.0 {
                    adv.left_kg_per_m
                } else {
                    0.0
                },
            };
        }
        films.two_levels = true;
    }
}
