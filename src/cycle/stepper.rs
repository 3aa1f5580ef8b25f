//! The cycle as a stepper the caller owns (issue 14), after diffsol's split of a
//! problem, a solver and a state the caller holds, and argmin's Solver/State:
//!
//! * [`Cycle`] is the problem and the solver of one case: the crank grid, the
//!   film ([`super::ring_film::RingFilm`]: one track or the stations around the
//!   ring), the film solvers' workspaces, the gas model. It holds nothing that a
//!   step leaves for the next.
//! * [`CycleState`] is everything the march carries from step to step and from
//!   cycle to cycle: the film tracks with their BDF2 history, predictor and
//!   tracked liner oil; the gas pack's pressures and ring lift; the face load of
//!   the collapse balance; the first guess of the film-gas coupling; the current
//!   cycle's records and the cycles before it that the periodicity test looks
//!   back on; the films of the rings below the top ring ([`super::pack_rings`])
//!   and, where the liner is not tracked, the oil the top ring leaves on it
//!   (what evaporates, [`super::evaporation`]). It is `Clone + Send + Sync` and owned by the caller.
//! * [`Cycle::step`] marches one crank node, [`Cycle::cycle`] one whole engine
//!   cycle and then judges it ([`Periodicity`]: the cycle repeats the one before
//!   it, or the march has settled into an orbit of up to [`MAX_ORBIT_CYCLES`]);
//!   [`Cycle::run`] cycles to a verdict or `solver.max_cycles` and gives the
//!   [`CycleResult`].
//!
//! **Warm start** ([`Cycle::warm_state`]). The state of a nearby design's march
//! (the same crank grid, film node count, stations, cavitation model, gas model
//! and tracked liner; anything else is a [`StartMismatch`]) starts this case's
//! march. What carries over: the films and their BDF2 history and predictor, the
//! tracked liner's oil, the gas pack's pressures and ring lift, the face load
//! and the coupling's first guess, all as they were at the other design's
//! spin-up node ([`Cycle::spin_up_node`], [`SPIN_UP_DEG`] before the end of its
//! last cycle): they are where this design's periodic cycle lies near. The new
//! case is marched from there to crank 0 (the spin-up, not judged) so that the
//! film, which forgets its history within a fraction of a cycle, has adapted to
//! the new design before its first cycle begins; the slow parts of the state
//! (the gas in the pack, the oil on the liner) keep the nearby design's values
//! and settle over the cycles. What does not carry over: the cycle records.
//! The periodicity of the new design is judged on its own cycles only, the
//! first cycle compared with the second exactly as in a cold start, so a warm
//! answer is as valid as a cold one and agrees with it to the periodicity
//! tolerance; it takes at least two cycles (and the spin-up). The film solvers
//! always come from the case (its face profile and settings). The state is plain
//! data: the same state in gives the same result out. (The deactivated
//! cylinder's trapped charge is a property of the case, not of the state: see
//! [`super::run_from`].)

use super::budget::{self, Budget, Stop};
use super::face;
use super::gas_rule::{self, RingPressures};
use super::liner_oil::LinerOil;
use super::load_balance::StepOutcome;
use super::pack_rings::{LandStep, NodePressures, PackFilms, PackMotion, PackRings};
use super::ring_film::{Axisymmetric, FilmStep, Films, Recorded, RingFilm, Stations};
use super::track::{Advanced, Common, Track};
use super::{
    circumferential, contact_law, film_solver, summary, time_grid, CircumferentialTrace, CrankGrid,
    CycleResult, GtLaw, StepRecord,
};
use crate::film::friction::FrictionPerLength;
use crate::film::{Cavitation, FilmSolver, FilmState, StepConditions};
use crate::gas::collapse::FaceLoad;
use crate::gas::network::StepOutput;
use crate::gas::pack::{PORTS, TOP_FACE, TOP_GAP, TOP_LOWER_FLANK, TO_CRANKCASE};
use crate::gas::{GasState, GasStep, StepInput, Trajectory};
use crate::lubricant::OilState;
use crate::model::{Case, GasRule};

/// Relative change of the ring friction below which the film-gas coupling of a
/// step has converged [-].
const COUPLING_TOLERANCE: f64 = 1e-5;
/// Friction per unit circumference below which the coupling residual is taken
/// relative to this floor instead [N/m].
const COUPLING_FRICTION_FLOOR_N_PER_M: f64 = 1.0;
/// Largest change of the pressures around the ring between two coupling passes,
/// relative to the load pressure p_e + p_back, at which the film is not solved
/// again: a tenth of [`COUPLING_TOLERANCE`], the film's friction changing by no more
/// than its load in relative terms.
const COUPLING_PRESSURE_TOLERANCE: f64 = 0.1 * COUPLING_TOLERANCE;
/// Iteration limit of the film-gas coupling of one step.
const COUPLING_MAX_ITERATIONS: usize = 8;
/// A warm start marches the new case over the last this many degrees of crank
/// of the other design's cycle (from its state there) before the first cycle
/// begins, so that the film, the fast part of the state, has adapted to the new
/// design by crank 0 [deg].
pub const SPIN_UP_DEG: f64 = 90.0;
/// Longest orbit (in cycles) that the march recognises when the cycle does not
/// repeat itself.
pub const MAX_ORBIT_CYCLES: usize = 4;

/// What one cycle's periodicity is judged by.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleTrace {
    /// Minimum film at each step [m].
    pub films: Vec<f64>,
    /// Friction work of the cycle [J].
    pub fmep: f64,
    /// Back pressure at each step [Pa].
    pub backs: Vec<f64>,
    /// Gas into the crankcase over the cycle [kg].
    pub blowby: f64,
    /// Friction work of the rings below the top ring [J] (0 without them).
    pub pack_fmep: f64,
}

impl CycleTrace {
    /// Largest relative change from `other`: FMEP, the film node by node, the
    /// back-pressure trace against the peak cylinder pressure `p_scale`, and the
    /// blow-by of the cycle.
    pub fn difference(&self, other: &CycleTrace, p_scale: f64) -> f64 {
        let mut r: f64 = ((self.fmep - other.fmep) / self.fmep.abs().max(1e-300)).abs();
        for (a, p) in self.films.iter().zip(&other.films) {
            r = r.max(((a - p) / a).abs());
        }
        for (a, p) in self.backs.iter().zip(&other.backs) {
            r = r.max((a - p).abs() / p_scale);
        }
        if self.blowby != 0.0 {
            r = r.max(((self.blowby - other.blowby) / self.blowby).abs());
        }
        if self.pack_fmep != 0.0 {
            r = r.max(((self.pack_fmep - other.pack_fmep) / self.pack_fmep).abs());
        }
        r
    }
}

/// The orbit of m cycles (2 <= m <= [`MAX_ORBIT_CYCLES`]) the march has settled
/// into, if any, `past` the earlier cycles newest first: `now` repeats the cycle m
/// back and the cycle before it the one m before that, to `tolerance`. (A slowly
/// damped oscillation passes the first test long before it has settled, seldom
/// both.)
pub fn orbit(now: &CycleTrace, past: &[CycleTrace], p_scale: f64, tolerance: f64) -> Option<usize> {
    let repeats = |a: &CycleTrace, b: &CycleTrace| a.difference(b, p_scale) <= tolerance;
    (2..=MAX_ORBIT_CYCLES)
        .find(|&m| past.len() > m && repeats(now, &past[m - 1]) && repeats(&past[0], &past[m]))
}

/// The verdict on the last complete cycle of a march.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Periodicity {
    /// No verdict yet: fewer than two cycles, or the last one neither repeats
    /// the one before it nor closes an orbit.
    Open,
    /// The last cycle repeats the one before it to `solver.periodic_tolerance`.
    Periodic,
    /// The march has settled into an orbit of this many cycles (2 to
    /// [`MAX_ORBIT_CYCLES`]).
    Orbit(usize),
}

impl Periodicity {
    /// The cycles of the orbit (1: periodic; 0: no verdict), as
    /// [`super::Diagnostics::orbit_cycles`] reports it.
    pub fn orbit_cycles(self) -> usize {
        match self {
            Self::Open => 0,
            Self::Periodic => 1,
            Self::Orbit(m) => m,
        }
    }
}

/// The records of the current cycle and of the march's cycles before it.
#[derive(Debug, Clone, PartialEq)]
struct Records {
    /// This cycle's steps (those not yet marched: the last cycle's).
    steps: Vec<StepRecord>,
    /// The lower rings' faces at this cycle's steps, face by face.
    pack: Vec<Vec<LandStep>>,
    /// Oil evaporated from the liner at this cycle's steps [kg/m], and its
    /// rate [kg/(m s)].
    evaporated: Vec<f64>,
    evaporation_rate: Vec<f64>,
    /// Oil the top ring left on the liner above itself at this cycle's
    /// downstroke steps [kg/m].
    past_top: Vec<f64>,
    /// `2d`: the circumferential film and conformity of this cycle.
    trace: Option<CircumferentialTrace>,
    /// Gas the pack held at the start of this cycle [kg].
    gas_mass_at_start: f64,
    /// Oil on the liner cells at the start of this cycle [kg/m].
    liner_at_start: f64,
    /// Gas mass balance residual of the last complete cycle (relative).
    gas_mass_residual: f64,
    /// The last complete cycles' traces, newest first.
    past: Vec<CycleTrace>,
    /// Cycles begun.
    cycles: usize,
    /// Newton iterations of the march.
    iterations: usize,
    /// Change of the last complete cycle from the one before it (relative).
    periodicity_residual: f64,
    /// Verdict on the last complete cycle.
    verdict: Periodicity,
}

impl Records {
    fn new(n_steps: usize, lands: usize, trace: Option<CircumferentialTrace>) -> Self {
        Self {
            steps: vec![StepRecord::default(); n_steps],
            pack: vec![vec![LandStep::default(); n_steps]; lands],
            evaporated: vec![0.0; n_steps],
            evaporation_rate: vec![0.0; n_steps],
            past_top: vec![0.0; n_steps],
            trace,
            gas_mass_at_start: 0.0,
            liner_at_start: 0.0,
            gas_mass_residual: 0.0,
            past: Vec::new(),
            cycles: 0,
            iterations: 0,
            periodicity_residual: f64::INFINITY,
            verdict: Periodicity::Open,
        }
    }
}

/// What the march carries from one step to the next.
#[derive(Debug, Clone, PartialEq)]
struct March {
    /// The film tracks and their history.
    films: Films,
    /// Two past film levels exist (BDF2; else the next step is backward Euler).
    two_levels: bool,
    /// The gas pack (coupled gas model).
    gas: Option<GasState>,
    /// Friction on the ring of the last step, the coupling's first guess [N/m].
    friction_guess: f64,
    /// `2d`: the back pressure that set the face leak area of the last gas step
    /// [Pa].
    leak_back_pa: f64,
    /// The face load of the gas model's collapse balance ([`face`]).
    face_load: FaceLoad,
    /// The films of the rings below the top ring.
    pack: PackFilms,
    /// With evaporation and a liner that is not tracked: the oil the top ring
    /// leaves on the liner, laid on its downstrokes and met on its upstrokes
    /// (its film stays as the case says, flooded or given the supply): what
    /// evaporates.
    deposit: Option<LinerOil>,
}

/// Everything the march carries from step to step and cycle to cycle (see the
/// module doc). Owned by the caller; [`Cycle::step`] advances it.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleState {
    /// The crank node the next step marches to (0: a new cycle begins).
    node: usize,
    /// The step-to-step state.
    march: March,
    /// The step-to-step state as the last cycle reached its spin-up node
    /// ([`Cycle::spin_up_node`]): where a warm start begins.
    restart: Option<March>,
    /// The cycle records.
    records: Records,
    /// The crank grid the state was marched on.
    grid: CrankGrid,
    /// The cavitation model its films were solved with.
    cavitation: Cavitation,
}

/// Why a state cannot start another case's march.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartMismatch {
    /// Another crank grid (engine speed, cycle or crank steps).
    CrankGrid,
    /// Another film node count.
    FilmNodes,
    /// Another fidelity or station count.
    Stations,
    /// Another cavitation model.
    Cavitation,
    /// Another ring pack below the top ring.
    PackRings,
    /// The gas model coupled in one and not in the other.
    GasModel,
    /// The liner's oil tracked in one and not the other, or another supply or
    /// stroke.
    LinerOil,
    /// The state is in the middle of a cycle.
    MidCycle,
}

impl std::fmt::Display for StartMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self {
            Self::CrankGrid => "another crank grid",
            Self::FilmNodes => "another film node count",
            Self::Stations => "another fidelity or station count",
            Self::Cavitation => "another cavitation model",
            Self::PackRings => "another ring pack below the top ring",
            Self::GasModel => "another gas model",
            Self::LinerOil => "another liner oil model, supply or stroke",
            Self::MidCycle => "a state in the middle of a cycle",
        };
        write!(f, "the start state has {what}")
    }
}

impl std::error::Error for StartMismatch {}

impl CycleState {
    /// The crank node the next step marches to (0: a new cycle begins).
    pub fn node(&self) -> usize {
        self.node
    }

    /// Cycles begun.
    pub fn cycles(&self) -> usize {
        self.records.cycles
    }

    /// The verdict on the last complete cycle.
    pub fn periodicity(&self) -> Periodicity {
        self.records.verdict
    }

    /// Change of the last complete cycle from the one before it (relative;
    /// infinite before two cycles).
    pub fn periodicity_residual(&self) -> f64 {
        self.records.periodicity_residual
    }

    /// The records of the current cycle's steps (beyond [`CycleState::node`]:
    /// the last cycle's).
    pub fn steps(&self) -> &[StepRecord] {
        &self.records.steps
    }

    /// The film tracks.
    pub fn tracks(&self) -> &[Track] {
        &self.march.films.tracks
    }

    /// The gas pack's state (coupled gas model).
    pub fn gas(&self) -> Option<&GasState> {
        self.march.gas.as_ref()
    }
}

/// The coupled gas model of a case.
#[derive(Debug, Clone)]
struct Gas {
    step: GasStep,
    crankcase_pa: f64,
    /// Oil viscosity in the groove's flank clearances [Pa s].
    flank_eta: f64,
    /// Scale of the face leak area: the top ring's end gap orifice [m^2].
    end_gap_area: f64,
}

/// The conditions at one crank node.
struct Node {
    k: usize,
    crank: f64,
    crank_before: f64,
    dt: f64,
    dt_before: f64,
    /// Distance from TDC now and at the node before [m].
    s: f64,
    s_before: f64,
    /// Liner temperature [K] and the oil at it.
    t_k: f64,
    oil: OilState,
    /// Piston velocity [m/s], liner velocity in the ring frame u = -v_p.
    vp: f64,
    u: f64,
    p_cyl: f64,
}

impl Node {
    /// The film conditions the tracks share at the pressures `pr`.
    fn common(&self, pr: &RingPressures, dt_eff: f64, p_cav: f64) -> Common<'_> {
        Common {
            oil: &self.oil,
            u: self.u,
            dt_eff,
            p_lower: pr.below_pa,
            p_upper: pr.above_pa,
            p_cav,
        }
    }
}

/// The outcome of a step's film-gas coupling.
struct Pass {
    out: StepOutcome,
    fr: FrictionPerLength,
    pr: RingPressures,
    gas_out: Option<StepOutput>,
    gas_end: Option<GasState>,
    iterations: usize,
    residual: f64,
}

/// The stepper of one case (see the module doc).
pub struct Cycle<'a> {
    case: &'a Case,
    grid: CrankGrid,
    law: GtLaw,
    film: Box<dyn RingFilm + 'a>,
    /// One film solver (grid and workspace) per track.
    solvers: Vec<FilmSolver>,
    gas: Option<Gas>,
    /// Per-step workspace: the tracks' inlet film fractions and friction, the gas
    /// step's sub-step trajectory.
    theta_inlets: Vec<f64>,
    per_track: Vec<FrictionPerLength>,
    trajectory: Trajectory,
    /// [`Cycle::spin_up_node`].
    spin_up: usize,
    /// What the march may spend, and the caller's flag ([`budget`]).
    budget: Option<&'a Budget>,
    /// The rings below the top ring, and a step's records of their faces.
    pack: PackRings<'a>,
    pack_out: Vec<LandStep>,
    /// The top ring's film over the step just finished (`None` while collapsed).
    top_advanced: Option<Advanced>,
}

impl<'a> Cycle<'a> {
    /// The stepper of `case` (with `2d`, its conformity table built where the case
    /// does not carry it).
    pub fn new(case: &'a Case) -> Self {
        let film: Box<dyn RingFilm + 'a> = match &case.circumferential {
            None => Box::new(Axisymmetric),
            Some(circ) => Box::new(Stations::new(case, circ)),
        };
        let count = film.track_count();
        let gas = match &case.gas {
            GasRule::Coupled {
                pack,
                crankcase_pressure_pa,
            } => Some(Gas {
                step: GasStep::new(**pack),
                crankcase_pa: *crankcase_pressure_pa,
                flank_eta: case.lubricant.at_temperature(pack.gas_temperature_k).eta_t,
                end_gap_area: pack.top.hot_gap_m * pack.land_clearance_m[0],
            }),
            GasRule::Uncoupled { .. } => None,
        };
        let grid = time_grid(case);
        let spin_up_from = case.geometry.strokes.cycle_deg() - SPIN_UP_DEG;
        let spin_up = grid.crank_deg.partition_point(|&a| a < spin_up_from).max(1);
        Self {
            case,
            spin_up,
            grid,
            law: GtLaw::new(contact_law(case)),
            film,
            solvers: vec![film_solver(case); count],
            gas,
            theta_inlets: vec![1.0; count],
            per_track: vec![FrictionPerLength::default(); count],
            trajectory: Trajectory::default(),
            budget: None,
            pack: PackRings::new(case),
            pack_out: vec![LandStep::default(); case.pack_lands.len()],
            top_advanced: None,
        }
    }

    /// The stepper of `case` whose march counts its work against `budget` and
    /// stops (within a step) once the budget says so ([`Cycle::run_within`]);
    /// with `2d`, the conformity table is charged as built.
    pub fn with_budget(case: &'a Case, budget: &'a Budget) -> Self {
        let mut cycle = Self::new(case);
        if case.circumferential.is_some() {
            budget.charge(budget::CONFORMITY_TABLE_UNITS);
        }
        cycle.budget = Some(budget);
        cycle
    }

    /// Why the march must stop now, if it must: its budget's verdict
    /// ([`Budget::check`]; never without a budget).
    pub fn stopped(&self) -> Option<Stop> {
        self.budget.and_then(|b| b.check().err())
    }

    /// Count one coupling pass's work: its gas Newton iterations, its film
    /// solves and their Newton iterations ([`budget`]).
    fn charge(&self, gas_iterations: usize, film: &StepOutcome) {
        if let Some(b) = self.budget {
            let nodes = self.solvers[0].grid().len();
            b.charge(
                gas_iterations as f64 * budget::GAS_UNITS_PER_ITERATION
                    + budget::film_units(nodes, film.iterations, film.solves),
            );
        }
    }

    /// The crank grid.
    pub fn grid(&self) -> &CrankGrid {
        &self.grid
    }

    /// The state a march starts from with no other to start from: a flooded
    /// film at twice sigma and the cylinder pressure of crank 0 on every track,
    /// the tracked liner holding the supply layer, and the gas pack marched alone
    /// (no friction) from a uniform crankcase pressure at the bottom dead centre
    /// before crank 0, so that the first step sees the groove filled as the
    /// compression fills it.
    pub fn cold_state(&self) -> CycleState {
        let case = self.case;
        let set = &case.solver;
        let stroke = case.geometry.stroke_m();
        let sigma = case.surfaces.sigma();
        let solver = film_solver(case);
        let n = solver.grid().len();
        let p0 = case.cylinder_pressure.at(0.0);
        let oil = case
            .lubricant
            .at_temperature(case.liner_temperature.at(0.0, stroke));
        let zero = vec![0.0; n];
        let c = StepConditions {
            oil: &oil,
            u: 0.0,
            dt: self.grid.dt[0],
            p_lower: p0,
            p_upper: p0,
            p_cav: set.cavitation_pressure_pa,
            theta_inlet: 1.0,
            mass_prev: &zero,
        };
        let mut track = Track::new(&solver, FilmState::flooded(n, p0, 2.0 * sigma), &c);
        // A given oil supply, tracked: the liner's oil along the stroke.
        if let (Some(h), true) = (case.oil_supply_m, case.liner_oil_tracked) {
            track.liner = Some(LinerOil::new(stroke, h, oil.density_atm()));
        }
        let march = March {
            films: Films::new(track, self.film.track_count()),
            two_levels: false,
            gas: self.gas.as_ref().map(|g| self.gas_start(g)),
            friction_guess: 0.0,
            leak_back_pa: 0.0,
            face_load: FaceLoad::LINEAR,
            pack: self.pack.cold(p0, self.grid.dt[0]),
            deposit: self
                .wants_deposit()
                .then(|| LinerOil::new(stroke, 0.0, oil.density_atm())),
        };
        CycleState {
            node: 0,
            march,
            restart: None,
            records: self.new_records(),
            grid: self.grid.clone(),
            cavitation: set.cavitation,
        }
    }

    fn new_records(&self) -> Records {
        Records::new(
            self.grid.len(),
            self.case.pack_lands.len(),
            self.film.trace(self.case, &self.grid),
        )
    }

    /// The gas pack at crank 0 of a cold start: uniform at the crankcase pressure
    /// at the BDC before, marched alone through the last stroke of the cycle in
    /// 36 steps (the pack as resolved, without a `2d` face leak).
    fn gas_start(&self, gas: &Gas) -> GasState {
        let case = self.case;
        let fresh = match &case.gas {
            GasRule::Coupled { pack, .. } => GasStep::new(**pack),
            GasRule::Uncoupled { .. } => gas.step.clone(),
        };
        let cycle_deg = case.geometry.strokes.cycle_deg();
        let mut st = GasState::uniform(gas.crankcase_pa);
        let start = cycle_deg - 180.0;
        let n_pre = 36;
        for j in 0..n_pre {
            let a = start + 180.0 * j as f64 / n_pre as f64;
            let b = start + 180.0 * (j + 1) as f64 / n_pre as f64;
            fresh.advance(
                &mut st,
                &StepInput {
                    cylinder: &case.cylinder_pressure,
                    geometry: &case.geometry,
                    omega: self.grid.omega,
                    crank_deg: (a - cycle_deg, b - cycle_deg),
                    crankcase_pa: gas.crankcase_pa,
                    friction_n_per_m: 0.0,
                    flank_oil_viscosity_pa_s: gas.flank_eta,
                    // Only a starting state: coarse sub-steps suffice.
                    max_substep_deg: case.solver.gas_substep_deg.max(1.0),
                    face_load: FaceLoad::LINEAR,
                },
            );
        }
        st
    }

    /// Why `from` cannot start this case's march, if it cannot.
    pub fn check_start(&self, from: &CycleState) -> Result<(), StartMismatch> {
        let case = self.case;
        let n = self.solvers[0].grid().len();
        let liner = (case.oil_supply_m, case.liner_oil_tracked);
        let liner_ok = from
            .march
            .films
            .tracks
            .iter()
            .all(|t| match (&t.liner, liner) {
                (None, (_, false)) | (None, (None, true)) => true,
                (Some(l), (Some(h), true)) => l.same_liner(case.geometry.stroke_m(), h),
                _ => false,
            });
        let checks = [
            (from.node == 0, StartMismatch::MidCycle),
            (from.grid == self.grid, StartMismatch::CrankGrid),
            (
                from.march.films.tracks.len() == self.film.track_count(),
                StartMismatch::Stations,
            ),
            (
                from.march.films.tracks.iter().all(|t| t.state.p.len() == n),
                StartMismatch::FilmNodes,
            ),
            (
                from.cavitation == case.solver.cavitation,
                StartMismatch::Cavitation,
            ),
            (
                from.march.gas.is_some() == self.gas.is_some(),
                StartMismatch::GasModel,
            ),
            (liner_ok, StartMismatch::LinerOil),
            (self.pack.fits(&from.march.pack), StartMismatch::PackRings),
            (
                from.march.deposit.is_some() == self.wants_deposit(),
                StartMismatch::LinerOil,
            ),
        ];
        match checks.iter().find(|(ok, _)| !ok) {
            Some((_, why)) => Err(*why),
            None => Ok(()),
        }
    }

    /// This case's march started from `from`, another (nearby) design's state:
    /// its films, history, liner oil, gas and coupling memory, with new cycle
    /// records (see the module doc). `Err` where the state does not fit this
    /// case; a caller then starts cold.
    pub fn warm_state(&self, from: &CycleState) -> Result<CycleState, StartMismatch> {
        self.check_start(from)?;
        let (node, march) = match &from.restart {
            Some(r) => (self.spin_up, r.clone()),
            None => (0, from.march.clone()),
        };
        Ok(CycleState {
            node,
            march,
            restart: None,
            records: self.new_records(),
            grid: from.grid.clone(),
            cavitation: from.cavitation,
        })
    }

    /// The node from which a warm start marches the new case through the end of
    /// the other design's cycle before its own first cycle begins: the first
    /// node within [`SPIN_UP_DEG`] of the cycle's end.
    pub fn spin_up_node(&self) -> usize {
        self.spin_up
    }

    /// March `state` through its next crank node (beginning a cycle at node 0,
    /// and judging the cycle after its last node; keeping the restart snapshot
    /// at the spin-up node).
    pub fn step(&mut self, state: &mut CycleState) {
        if state.node == 0 {
            self.begin_cycle(state);
        }
        if state.node == self.spin_up {
            state.restart = Some(state.march.clone());
        }
        let at = self.node(state.node);
        self.inlets(state, &at);
        let dt_eff = predict(state, &at, self.case.solver.cavitation_pressure_pa);
        // Back on the liner: the linear profile again; still off it: the trailing
        // land of this step.
        state.march.face_load = match state.march.gas {
            Some(g) if g.face_gap_m > 0.0 && state.march.face_load != FaceLoad::LINEAR => {
                face::pushed_off(at.u)
            }
            _ => FaceLoad::LINEAR,
        };
        self.trajectory.clear();
        let pass = self.couple(state, &at, dt_eff);
        if let Some(st) = pass.gas_end {
            state.march.gas = Some(st);
        }
        let record = self.finish_step(state, &at, dt_eff, &pass);
        state.records.steps[at.k] = record;
        self.pack_step(state, &at, &pass);
        self.evaporate(state, &at);
        state.node += 1;
        if state.node == self.grid.len() {
            state.node = 0;
            // (A warm start's spin-up, before any cycle has begun, is not judged.)
            if state.records.cycles > 0 {
                self.end_cycle(state);
            }
        }
    }

    /// March `state` to the end of the cycle it is in (a whole cycle from node
    /// 0), and return the verdict on that cycle. From a warm state
    /// ([`Cycle::warm_state`]) the first call completes the spin-up, which is not
    /// judged ([`Periodicity::Open`]).
    /// With a budget ([`Cycle::with_budget`]) that stops the march, it returns
    /// [`Periodicity::Open`] after the step in which it stopped, mid-cycle: see
    /// [`Cycle::stopped`].
    pub fn cycle(&mut self, state: &mut CycleState) -> Periodicity {
        loop {
            self.step(state);
            if state.node == 0 {
                return state.records.verdict;
            }
            if self.stopped().is_some() {
                return Periodicity::Open;
            }
        }
    }

    /// Cycles from `state` until a cycle repeats the one before it or closes an
    /// orbit, or `solver.max_cycles` cycles have begun; the result of the last
    /// cycle, carrying the final state where the march reached a verdict.
    pub fn run(&mut self, mut state: CycleState) -> CycleResult {
        while state.records.cycles < self.case.solver.max_cycles.max(1) {
            if self.cycle(&mut state) != Periodicity::Open {
                break;
            }
        }
        self.result(state)
    }

    /// As [`Cycle::run`], stopped within a step (between steps, and between the
    /// coupling passes of one) once the budget of [`Cycle::with_budget`] says so:
    /// then no result, only why ([`Stop`]). Where it does not stop, the result
    /// is [`Cycle::run`]'s, bit for bit (the budget only counts).
    pub fn run_within(&mut self, mut state: CycleState) -> Result<CycleResult, Stop> {
        while state.records.cycles < self.case.solver.max_cycles.max(1) {
            let verdict = self.cycle(&mut state);
            if let Some(why) = self.stopped() {
                return Err(why);
            }
            if verdict != Periodicity::Open {
                break;
            }
        }
        Ok(self.result(state))
    }

    fn begin_cycle(&self, state: &mut CycleState) {
        if let (Some(g), Some(st)) = (&self.gas, &state.march.gas) {
            state.records.gas_mass_at_start = st.stored_mass(g.step.pack());
        }
        for t in state.march.films.tracks.iter_mut() {
            if let Some(l) = &mut t.liner {
                l.new_cycle();
            }
        }
        state.records.liner_at_start = state.march.films.tracks[0]
            .liner
            .as_ref()
            .map_or(0.0, |l| l.on_cells());
        state.records.cycles += 1;
    }

    fn node(&self, k: usize) -> Node {
        let case = self.case;
        let geo = &case.geometry;
        let grid = &self.grid;
        let n_steps = grid.len();
        let stroke = geo.stroke_m();
        let crank = grid.crank_deg[k];
        let crank_before = if k == 0 {
            grid.crank_deg[n_steps - 1] - geo.strokes.cycle_deg()
        } else {
            grid.crank_deg[k - 1]
        };
        let s = geo.distance_from_tdc_m(crank);
        let t_k = case.liner_temperature.at(s, stroke);
        let vp = geo.piston_velocity(crank, grid.omega);
        Node {
            k,
            crank,
            crank_before,
            dt: grid.dt[k],
            dt_before: grid.dt[(k + n_steps - 1) % n_steps],
            s,
            s_before: geo.distance_from_tdc_m(crank_before),
            t_k,
            oil: case.lubricant.at_temperature(t_k),
            vp,
            u: -vp,
            p_cyl: case.cylinder_pressure.at(crank),
        }
    }

    /// Each track's inlet film fraction: flooded, the given supply, or the
    /// tracked liner's layer ahead of the ring.
    fn inlets(&mut self, state: &CycleState, at: &Node) {
        let sigma = self.case.surfaces.sigma();
        for ((t, sv), th) in state
            .march
            .films
            .tracks
            .iter()
            .zip(&self.solvers)
            .zip(self.theta_inlets.iter_mut())
        {
            let supply = match &t.liner {
                Some(l) => Some(l.layer_ahead(at.s_before, at.s, at.oil.density_atm())),
                None => self.case.oil_supply_m,
            };
            *th = t.theta_inlet(sv.grid(), supply, at.u, sigma);
        }
    }

    /// Film and gas together: the gas step (from the previous node's state)
    /// gives the pressures around the ring for the film; the film's friction
    /// moves the ring in its groove, which changes the gas flow areas. Repeat
    /// until the friction the gas step used is the one the film gives, or the gas
    /// step cannot depend on it (the ring sat on a flank throughout, held by more
    /// than the change of friction). In `2d` the ring's conformity follows the
    /// back pressure, and the leak past its face goes to the gas.
    fn couple(&mut self, state: &mut CycleState, at: &Node, dt_eff: f64) -> Pass {
        let gas_start = state.march.gas;
        let p_cav = self.case.solver.cavitation_pressure_pa;
        let p_e = self.case.ring.elastic_pressure(self.case.geometry.bore_m);
        let mut iterations = 0;
        let mut last_film: Option<(StepOutcome, FrictionPerLength, RingPressures)> = None;
        loop {
            iterations += 1;
            let (pr, gas_out, gas_end) = self.gas_pass(state, at, gas_start);
            self.charge(
                gas_out.map_or(0, |o| o.newton_iterations),
                &StepOutcome::default(),
            );
            let common = at.common(&pr, dt_eff, p_cav);
            let detached = gas_end.is_some_and(|g| g.face_gap_m > 0.0);
            let leak_change = self.leak_change(state, at, &pr, gas_end.is_some());
            // A later pass whose gas gives the film the pressures it was just
            // solved with (to COUPLING_PRESSURE_TOLERANCE of its load): the film
            // would return the friction this gas step used, so keep it.
            if let Some((out, fr, l_pr)) = last_film {
                let d = ((pr.above_pa - l_pr.above_pa).abs())
                    .max((pr.back_pa - l_pr.back_pa).abs())
                    .max((pr.below_pa - l_pr.below_pa).abs())
                    / (p_e + pr.back_pa);
                if !detached
                    && d <= COUPLING_PRESSURE_TOLERANCE
                    && leak_change <= COUPLING_TOLERANCE
                {
                    let pr = l_pr;
                    let residual = d;
                    return Pass {
                        out,
                        fr,
                        pr,
                        gas_out,
                        gas_end,
                        iterations,
                        residual,
                    };
                }
            }
            let (out, fr) = if detached {
                self.detach(state)
            } else {
                self.film_pass(state, at, &common, &pr)
            };
            self.charge(0, &out);
            // A film pushed off the liner where the gas held the ring on it: the
            // next pass gives the gas the face at the trailing land's pressure.
            let push_off = out.pushed_off
                && gas_end.is_some()
                && state.march.face_load != face::pushed_off(at.u);
            if push_off {
                state.march.face_load = face::pushed_off(at.u);
            }
            let f_new = fr.viscous + fr.boundary;
            let change = (f_new - state.march.friction_guess).abs();
            let independent = match gas_out {
                None => true,
                Some(o) => !o.ring_moved && o.seated_margin_n_per_m > change,
            };
            let mut residual = if independent {
                0.0
            } else {
                change / f_new.abs().max(COUPLING_FRICTION_FLOOR_N_PER_M)
            };
            // (Comparisons, not f64::max: a NaN residual stays NaN.)
            if leak_change > residual {
                residual = leak_change;
            }
            // (A march told to stop ends the step here: it is given up.)
            let done = (!push_off
                && ((independent && leak_change <= COUPLING_TOLERANCE)
                    || residual <= COUPLING_TOLERANCE))
                || iterations >= COUPLING_MAX_ITERATIONS
                || self.stopped().is_some();
            state.march.friction_guess = f_new;
            if done {
                return Pass {
                    out,
                    fr,
                    pr,
                    gas_out,
                    gas_end,
                    iterations,
                    residual,
                };
            }
            last_film = if detached || push_off {
                None
            } else {
                Some((out, fr, pr))
            };
        }
    }

    /// The pressures around the ring of one coupling pass: the gas step from
    /// `start` under the friction guess (coupled), or the uncoupled rule.
    fn gas_pass(
        &mut self,
        state: &CycleState,
        at: &Node,
        start: Option<GasState>,
    ) -> (RingPressures, Option<StepOutput>, Option<GasState>) {
        let case = self.case;
        let (Some(g), Some(start)) = (&mut self.gas, start) else {
            let pr = gas_rule::pressures(&case.gas, &case.cylinder_pressure, at.crank)
                .expect("an uncoupled rule gives its pressures");
            return (pr, None, None);
        };
        if let Some((leak, gap)) = self
            .film
            .gas_geometry(at.s, state.march.leak_back_pa, at.t_k)
        {
            g.step.set_face_leak_area(leak);
            g.step.set_top_gap(gap);
        }
        let mut st = start;
        let o = g.step.advance_warm(
            &mut st,
            &StepInput {
                cylinder: &case.cylinder_pressure,
                geometry: &case.geometry,
                omega: self.grid.omega,
                crank_deg: (at.crank_before, at.crank),
                crankcase_pa: g.crankcase_pa,
                friction_n_per_m: state.march.friction_guess,
                flank_oil_viscosity_pa_s: g.flank_eta,
                max_substep_deg: case.solver.gas_substep_deg,
                face_load: state.march.face_load,
            },
            &mut self.trajectory,
        );
        let pr = RingPressures {
            above_pa: st.p_pa[0],
            back_pa: st.p_pa[1],
            below_pa: st.p_pa[2],
        };
        (pr, Some(o), Some(st))
    }

    /// The change of the face leak area between the back pressure the pass's gas
    /// used and the one it gave, relative to the end gap's area, the leak path it
    /// adds to (only with the gas model, which is what uses it); the coupling
    /// also waits for it to settle.
    fn leak_change(&self, state: &mut CycleState, at: &Node, pr: &RingPressures, gas: bool) -> f64 {
        let used = self.film.leak_area(at.s, state.march.leak_back_pa);
        let now = self.film.leak_area(at.s, pr.back_pa);
        match (gas, used, now, &self.gas) {
            (true, Some(used), Some(now), Some(g)) => {
                state.march.leak_back_pa = pr.back_pa;
                (now - used).abs() / now.max(used).max(g.end_gap_area)
            }
            _ => 0.0,
        }
    }

    /// The ring is collapsed (gas::collapse): its face stands off the liner on a
    /// gas gap, no film carries it and nothing shears the oil left on the liner.
    /// The film keeps its last solution.
    fn detach(&mut self, state: &mut CycleState) -> (StepOutcome, FrictionPerLength) {
        for t in state.march.films.tracks.iter_mut() {
            t.state.clone_from(&t.film_before);
        }
        self.per_track.fill(FrictionPerLength::default());
        let out = StepOutcome {
            converged: true,
            ..StepOutcome::default()
        };
        (out, FrictionPerLength::default())
    }

    /// Solve the film at the pass's pressures and integrate each track's
    /// friction (seed 000 eq 12); the ring's.
    fn film_pass(
        &mut self,
        state: &mut CycleState,
        at: &Node,
        common: &Common,
        pr: &RingPressures,
    ) -> (StepOutcome, FrictionPerLength) {
        let case = self.case;
        let bore = case.geometry.bore_m;
        let load = (case.ring.elastic_pressure(bore) + pr.back_pa) * case.profile.axial_height_m;
        let step = FilmStep {
            common,
            theta_inlets: &self.theta_inlets,
            depth_m: at.s,
            back_pa: pr.back_pa,
            load_n_per_m: load,
            law: &self.law,
            sigma: case.surfaces.sigma(),
        };
        let out = self
            .film
            .solve(&mut state.march.films, &mut self.solvers, &step);
        state.records.iterations += out.iterations;
        let (law, th) = (&self.law, &self.theta_inlets);
        let films = &mut state.march.films;
        let solved = circumferential::map_distinct(
            &mut films.tracks,
            &mut self.solvers,
            &films.rep,
            |j, t, sv| t.film_friction(sv, common, th[j], case, law),
        );
        for (j, f) in solved.into_iter().enumerate() {
            self.per_track[j] = f.unwrap_or(self.per_track[films.rep[j]]);
        }
        (out, self.film.ring_friction(&self.per_track))
    }

    /// Keep the step's films as the history of the next step, book the liner
    /// oil, record the step.
    fn finish_step(
        &mut self,
        state: &mut CycleState,
        at: &Node,
        dt_eff: f64,
        pass: &Pass,
    ) -> StepRecord {
        let face_gap = pass.gas_end.map_or(0.0, |g| g.face_gap_m);
        let common = at.common(&pass.pr, dt_eff, self.case.solver.cavitation_pressure_pa);
        let films = &mut state.march.films;
        self.top_advanced = None;
        let mass_balance_residual = if face_gap > 0.0 {
            // Collapsed: the film was not solved. The next attached step starts
            // from the last film, backward Euler from its stored mass, and the
            // predictor from no history.
            for t in films.tracks.iter_mut() {
                t.predictor.reset();
            }
            state.march.two_levels = false;
            0.0
        } else {
            state.march.two_levels = true;
            let th = &self.theta_inlets;
            let balances = circumferential::map_distinct(
                &mut films.tracks,
                &mut self.solvers,
                &films.rep,
                |j, t, sv| t.advance(sv, &common, th[j], at.dt, (at.s_before, at.s)),
            );
            for j in 0..films.tracks.len() {
                let r = films.rep[j];
                if r != j {
                    let (src, dst) = films.tracks.split_at_mut(j);
                    dst[0].copy_from(&src[r]);
                }
            }
            self.top_advanced = balances[0];
            balances
                .into_iter()
                .flatten()
                .map(|a| a.residual)
                .fold(0.0, f64::max)
        };
        let h_min = films
            .tracks
            .iter()
            .map(|t| t.state.h_m)
            .fold(f64::INFINITY, f64::min);
        if let Some(trace) = &mut state.records.trace {
            let rec = Recorded {
                depth_m: at.s,
                back_pa: pass.pr.back_pa,
                tracks: &films.tracks,
                per_track: &self.per_track,
            };
            self.film.record(trace, at.k, rec);
        }
        let face_length = self.case.ring.face_length(self.case.geometry.bore_m);
        step_record(
            at,
            pass,
            h_min + face_gap,
            mass_balance_residual,
            face_length,
        )
    }

    /// The case evaporates oil from a liner that the top ring's track does not
    /// hold (flooded, or a uniform supply): the march keeps the deposit.
    fn wants_deposit(&self) -> bool {
        self.case.evaporation.is_some()
            && !(self.case.liner_oil_tracked && self.case.oil_supply_m.is_some())
    }

    /// The oil the top ring left on the liner over the step (on the deposit
    /// where the liner is not tracked), and what evaporates from the liner
    /// above the crown (see [`super::evaporation`]).
    fn evaporate(&self, state: &mut CycleState, at: &Node) {
        let case = self.case;
        let Some(ev) = &case.evaporation else {
            return;
        };
        let (taken, left) = self
            .top_advanced
            .map_or((0.0, 0.0), |a| (a.taken_kg_per_m, a.left_kg_per_m));
        state.records.past_top[at.k] = if at.s > at.s_before { left } else { 0.0 };
        let rho = at.oil.density_atm();
        if let Some(d) = &mut state.march.deposit {
            d.step(at.s_before, at.s, rho, taken, left);
        }
        let liner = match (
            &mut state.march.deposit,
            state.march.films.tracks.first_mut(),
        ) {
            (Some(d), _) => d,
            (None, Some(t)) => match &mut t.liner {
                Some(l) => l,
                None => return,
            },
            (None, None) => return,
        };
        let geo = &case.geometry;
        let stroke = geo.stroke_m();
        let crown_s = at.s - 0.5 * case.profile.axial_height_m - ev.top_land_height_m;
        let t_gas = at.p_cyl * geo.volume_m3(at.crank)
            / (ev.charge_mass_kg * super::evaporation::GAS_R_J_KG_K);
        let mean_speed = stroke * self.grid.omega / std::f64::consts::PI;
        let beta =
            super::evaporation::mass_transfer_coefficient(at.p_cyl, t_gas, geo.bore_m, mean_speed);
        let vol = ev.volatility;
        let lt = &case.liner_temperature;
        let e = liner.evaporate(crown_s, at.dt, |s| {
            beta * vol.vapour_density_kg_m3(lt.at(s, stroke))
        });
        state.records.evaporated[at.k] = e;
        state.records.evaporation_rate[at.k] = e / at.dt;
    }

    /// Step the rings below the top ring with the pressures of the step the top
    /// ring's coupling settled on.
    fn pack_step(&mut self, state: &mut CycleState, at: &Node, pass: &Pass) {
        if self.pack_out.is_empty() {
            return;
        }
        let p = match (&self.gas, &pass.gas_end) {
            (Some(g), Some(st)) => NodePressures {
                cylinder: at.p_cyl,
                volumes: st.p_pa,
                crankcase: g.crankcase_pa,
            },
            // The uncoupled rule: the top ring's pressures above and behind it
            // on the top land and its groove, the pressure below it on the
            // second land and groove, the crankcase's below the second ring.
            _ => {
                let cc = self.case.gas.crankcase_pressure_pa();
                let pr = &pass.pr;
                NodePressures {
                    cylinder: at.p_cyl,
                    volumes: [pr.above_pa, pr.back_pa, pr.below_pa, pr.below_pa, cc],
                    crankcase: cc,
                }
            }
        };
        let motion = PackMotion {
            s_before: at.s_before,
            s: at.s,
            dt: at.dt,
            dt_before: at.dt_before,
            u: at.u,
            vp: at.vp,
        };
        self.pack.step(
            &mut state.march.pack,
            &motion,
            &p,
            &self.law,
            self.budget,
            &mut self.pack_out,
        );
        for (rec, out) in state.records.pack.iter_mut().zip(&self.pack_out) {
            rec[at.k] = *out;
        }
    }

    /// The cycle just marched: its gas mass balance, and the verdict on it
    /// against the cycles before.
    fn end_cycle(&self, state: &mut CycleState) {
        let r = &mut state.records;
        let steps = &r.steps;
        // Gas mass balance of this cycle: what left the cylinder = what reached
        // the crankcase + the change of what the pack holds.
        if let (Some(g), Some(st)) = (&self.gas, &state.march.gas) {
            let m_in: f64 = steps.iter().map(|r| r.gas_in_kg).sum();
            let m_out: f64 = steps.iter().map(|r| r.gas_out_kg).sum();
            let stored = st.stored_mass(g.step.pack()) - r.gas_mass_at_start;
            r.gas_mass_residual =
                (m_in - m_out - stored).abs() / m_in.abs().max(m_out.abs()).max(1e-300);
        }
        let now = CycleTrace {
            films: steps.iter().map(|r| r.min_film_m).collect(),
            fmep: summary::friction_work(steps, &self.grid),
            backs: steps.iter().map(|r| r.back_pressure_pa).collect(),
            blowby: steps.iter().map(|r| r.gas_out_kg).sum(),
            pack_fmep: r
                .pack
                .iter()
                .map(|land| summary::land_friction_work(land, &self.grid))
                .sum(),
        };
        let p_scale = steps
            .iter()
            .map(|r| r.cylinder_pressure_pa)
            .fold(0.0, f64::max);
        let tolerance = self.case.solver.periodic_tolerance;
        r.verdict = Periodicity::Open;
        if let Some(prev) = r.past.first() {
            r.periodicity_residual = now.difference(prev, p_scale);
            if r.periodicity_residual <= tolerance {
                r.verdict = Periodicity::Periodic;
            } else if let Some(m) = orbit(&now, &r.past, p_scale, tolerance) {
                // Not periodic: it has settled into an orbit of m cycles.
                r.verdict = Periodicity::Orbit(m);
            }
        }
        r.past.insert(0, now);
        r.past.truncate(MAX_ORBIT_CYCLES + 1);
    }

    /// The result of the march so far: the last cycle's steps, integrals and
    /// diagnostics, and the state where the march reached a verdict.
    pub fn result(&self, state: CycleState) -> CycleResult {
        let case = self.case;
        let r = &state.records;
        let orbit_cycles = r.verdict.orbit_cycles();
        let summary = summary::summarise(&r.steps, &self.grid, case);
        let mut diagnostics = summary::diagnose(
            &r.steps,
            r.cycles,
            r.verdict == Periodicity::Periodic,
            r.periodicity_residual,
            r.iterations,
            &self.grid,
        );
        diagnostics.orbit_cycles = orbit_cycles;
        if let Some(l) = &state.march.films.tracks[0].liner {
            diagnostics.liner_oil = Some(summary::liner_balance(l, r.liner_at_start));
        }
        // Reynolds and half-Sommerfeld do not conserve mass through rupture: their
        // balance is not a measure of the solve.
        let conserving = matches!(case.solver.cavitation, Cavitation::Jfo | Cavitation::Open);
        let pack = summary::pack_summary(&case.pack_lands, &r.pack, &self.grid, case);
        diagnostics.pack_failed_steps = pack.iter().map(|p| p.failed_steps).sum();
        diagnostics.pack_max_mass_balance_residual =
            summary::nan_max(pack.iter().map(|p| p.max_mass_balance_residual));
        let pack_ok = diagnostics.pack_failed_steps == 0
            && (!conserving
                || diagnostics.pack_max_mass_balance_residual
                    <= summary::VALID_MASS_BALANCE_RESIDUAL);
        diagnostics.converged &= diagnostics.pack_failed_steps == 0;
        diagnostics.valid = diagnostics.valid
            && orbit_cycles > 0
            && pack_ok
            && (!conserving
                || diagnostics.max_mass_balance_residual <= summary::VALID_MASS_BALANCE_RESIDUAL);
        if self.gas.is_some() {
            diagnostics.gas_mass_balance_residual = Some(r.gas_mass_residual);
        }
        CycleResult {
            steps: r.steps.clone(),
            pack: r.pack.clone(),
            pack_summary: pack,
            evaporated: case.evaporation.map(|_| r.evaporated.clone()),
            evaporation_rate: case.evaporation.map(|_| r.evaporation_rate.clone()),
            past_top: case.evaporation.map(|_| r.past_top.clone()),
            summary,
            diagnostics,
            circumferential: r.trace.clone().map(CircumferentialTrace::finish),
            state: (orbit_cycles > 0).then_some(state),
        }
    }
}

/// Start the step at `at`: each track's history term (BDF2, or backward Euler
/// without two past levels), its film before the step kept, the predictor's
/// extrapolation as the warm start. Returns the time-step coefficient dt_eff [s].
fn predict(state: &mut CycleState, at: &Node, p_cav: f64) -> f64 {
    let mut dt_eff = at.dt;
    for t in state.march.films.tracks.iter_mut() {
        dt_eff = t.history(state.march.two_levels, at.dt, at.dt_before);
        t.film_before.clone_from(&t.state);
        t.predictor.predict(&mut t.state, at.dt, p_cav);
    }
    dt_eff
}

/// The record of the step at `at` (whole-ring forces over `face_length` [m]).
fn step_record(
    at: &Node,
    pass: &Pass,
    min_film_m: f64,
    mass_balance_residual: f64,
    face_length: f64,
) -> StepRecord {
    let (fr, pr, out, gas_out) = (&pass.fr, &pass.pr, &pass.out, pass.gas_out);
    let f_total = (fr.viscous + fr.boundary) * face_length;
    StepRecord {
        crank_deg: at.crank,
        piston_velocity: at.vp,
        min_film_m,
        friction_n: f_total,
        viscous_friction_n: fr.viscous * face_length,
        boundary_friction_n: fr.boundary * face_length,
        friction_power_w: (f_total * at.vp).abs(),
        cylinder_pressure_pa: at.p_cyl,
        back_pressure_pa: pr.back_pa,
        below_pressure_pa: pr.below_pa,
        film_load_n: fr.film_load * face_length,
        asperity_load_n: fr.asperity_load * face_length,
        max_asperity_pressure_pa: fr.max_asperity_pressure,
        max_film_pressure_pa: fr.max_film_pressure,
        liner_temperature_k: at.t_k,
        viscosity_pa_s: at.oil.eta_t,
        mass_balance_residual,
        newton_iterations: out.iterations,
        converged: out.converged,
        used_fallback: out.used_fallback,
        load_residual: out.load_residual,
        above_pressure_pa: pr.above_pa,
        ring_lift_m: pass.gas_end.map_or(0.0, |g| g.lift.z_m),
        face_gap_m: pass.gas_end.map_or(0.0, |g| g.face_gap_m),
        blowby_kg_s: gas_out.map_or(0.0, |o| {
            o.flows_kg_s[TO_CRANKCASE] + PORTS.iter().map(|&k| o.flows_kg_s[k]).sum::<f64>()
        }),
        top_ring_leak_kg_s: gas_out.map_or(0.0, |o| {
            o.flows_kg_s[TOP_GAP] + o.flows_kg_s[TOP_LOWER_FLANK] + o.flows_kg_s[TOP_FACE]
        }),
        gas_in_kg: gas_out.map_or(0.0, |o| o.mass_in_kg),
        gas_out_kg: gas_out.map_or(0.0, |o| o.mass_out_kg),
        gas_ports_kg: gas_out.map_or(0.0, |o| o.mass_ports_kg),
        leakage_energy_j: gas_out.map_or(0.0, |o| o.leakage_energy_j),
        coupling_iterations: pass.iterations,
        coupling_residual: pass.residual,
        gas_converged: gas_out.is_none_or(|o| o.converged),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cycle whose FMEP is `fmep` (films, backs and blow-by equal).
    fn trace(fmep: f64) -> CycleTrace {
        CycleTrace {
            films: vec![1e-6; 4],
            fmep,
            backs: vec![1e5; 4],
            blowby: 0.0,
            pack_fmep: 0.0,
        }
    }

    #[test]
    fn an_orbit_must_repeat_over_two_cycles() {
        let tol = 1e-4;
        // A sustained 2-cycle orbit, newest first: 1, 2, 1, 2, then now = 2.
        let past: Vec<CycleTrace> = [1.0, 2.0, 1.0, 2.0].map(trace).into();
        assert_eq!(orbit(&trace(2.0), &past, 1e5, tol), Some(2));
        // Seen once only (the cycle before now does not repeat its own two back).
        let short: Vec<CycleTrace> = [1.0, 2.0].map(trace).into();
        assert_eq!(orbit(&trace(2.0), &short, 1e5, tol), None);
        // A damped alternation whose last lag-2 change is under the tolerance but
        // the one before is not: not an orbit yet.
        let damped: Vec<CycleTrace> = [1.0, 2.00005, 1.01, 2.2].map(trace).into();
        assert_eq!(orbit(&trace(2.0), &damped, 1e5, tol), None);
        // A 3-cycle orbit.
        let three: Vec<CycleTrace> = [2.0, 1.0, 3.0, 2.0].map(trace).into();
        assert_eq!(orbit(&trace(3.0), &three, 1e5, tol), Some(3));
    }

    #[test]
    fn periodicity_reads_as_the_orbit_cycles() {
        assert_eq!(Periodicity::Open.orbit_cycles(), 0);
        assert_eq!(Periodicity::Periodic.orbit_cycles(), 1);
        assert_eq!(Periodicity::Orbit(3).orbit_cycles(), 3);
    }
}
