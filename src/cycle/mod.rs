//! The coupled time march over the engine cycle (seed 000, solution steps 1-7;
//! docs/model.md §8, §9, §14), axisymmetric (`1d`: one film track for the ring)
//! or circumferential (`2d`: a track per station around the ring, see
//! [`circumferential`]).
//!
//! At every crank step: kinematics and the liner temperature at the ring's
//! position give the sliding speed and the oil state; the gas rule gives the edge
//! and back pressures; the film and the load balance
//! (p_e + p_back) b = W_h + W_a are solved together, implicit in the squeeze
//! (BDF2) and in the film history (JFO); then friction, power and the
//! film mass balance are recorded. Cycles repeat until the film trace and FMEP
//! change by less than the periodicity tolerance.
//!
//! The march is a stepper the caller owns ([`stepper`]): [`Cycle`] over a case,
//! [`CycleState`] the state it advances (`step`, `cycle`, the periodicity
//! verdict on the state's cycle records). [`run`] marches from a cold start;
//! [`run_from`] from another design's periodic state (a warm start: fewer cycles,
//! the same periodicity test).
//!
//! * [`stepper`]: the stepper, its state, the periodicity and orbit tests.
//! * [`budget`]: the work a march may do and the caller's flag to stop it
//!   ([`run_within`]: stopped within a step, a [`Stop`] instead of a result).
//! * [`ring_film`]: the film of the ring (one track, or the `2d` stations) as
//!   one abstraction.
//! * [`load_balance`]: the per-step solve, with its bracketed fallback.
//! * [`face`]: the face pressure of the collapse balance where the film is pushed
//!   off the liner.
//! * [`gas_rule`]: the pressures above, behind and below the ring.
//! * [`summary`]: cycle integrals (friction work, FMEP, minimum film, shares).
//! * [`track`]: one film track and its time history.
//! * [`circumferential`]: the `2d` stations, the ring's conformity, the common
//!   load balance of all stations.
//! * [`pack_rings`]: the films of the rings below the top ring (second ring,
//!   oil ring lands, the marine engine's rings 3 and 4), stepped with the top
//!   ring's pressures.

pub mod budget;
pub mod circumferential;
pub mod crank_grid;
pub mod evaporation;
pub mod face;
pub mod gas_rule;
pub mod liner_oil;
pub mod load_balance;
pub mod pack_rings;
pub mod predictor;
pub mod ring_film;
pub mod stepper;
pub mod summary;
pub mod track;

use crate::contact::{GreenwoodTripp, Roughness};
use crate::film::friction::Asperities;
use crate::film::{FilmGrid, FilmSettings, FilmSolver, FlowRoughness};
use crate::model::{Case, GasRule};
pub use budget::{Budget, Stop};
use circumferential::{CircumferentialResult, CircumferentialTrace};
pub use crank_grid::CrankGrid;
use std::convert::Infallible;
pub use stepper::{Cycle, CycleState, Periodicity, StartMismatch};

pub use summary::{CycleSummary, Diagnostics};

/// Everything recorded at one crank step, whole-ring forces (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepRecord {
    /// Crank angle [deg].
    pub crank_deg: f64,
    /// Piston velocity [m/s], + toward the head.
    pub piston_velocity: f64,
    /// Minimum film h_m [m].
    pub min_film_m: f64,
    /// Total friction on the ring [N], + toward the head.
    pub friction_n: f64,
    /// Viscous part [N].
    pub viscous_friction_n: f64,
    /// Boundary part [N].
    pub boundary_friction_n: f64,
    /// Friction power |F V| [W].
    pub friction_power_w: f64,
    /// Cylinder pressure [Pa].
    pub cylinder_pressure_pa: f64,
    /// Pressure behind the ring [Pa].
    pub back_pressure_pa: f64,
    /// Pressure below the ring [Pa].
    pub below_pressure_pa: f64,
    /// Load carried by the film [N] (whole ring, absolute pressure).
    pub film_load_n: f64,
    /// Load carried by the asperities [N].
    pub asperity_load_n: f64,
    /// Largest asperity pressure [Pa].
    pub max_asperity_pressure_pa: f64,
    /// Largest film pressure [Pa].
    pub max_film_pressure_pa: f64,
    /// Liner (= contact) temperature [K].
    pub liner_temperature_k: f64,
    /// Oil viscosity at the contact temperature, atmospheric pressure [Pa s].
    pub viscosity_pa_s: f64,
    /// Film mass balance residual of this step (relative).
    pub mass_balance_residual: f64,
    /// Newton iterations of this step.
    pub newton_iterations: usize,
    /// The step converged.
    pub converged: bool,
    /// The bracketed fallback was used.
    pub used_fallback: bool,
    /// Scaled load-balance residual.
    pub load_residual: f64,
    /// Pressure above the ring (top land) [Pa].
    pub above_pressure_pa: f64,
    /// Gas gap between the face and the liner of the collapsed ring [m] (0 while
    /// the film carries it; the film thickness is then the last film's plus this).
    pub face_gap_m: f64,
    /// Lift of the top ring off its groove's lower flank [m] (0 uncoupled).
    pub ring_lift_m: f64,
    /// Gas flow into the crankcase at the end of the step [kg/s] (0 uncoupled):
    /// past the lowest ring and through the scavenge ports.
    pub blowby_kg_s: f64,
    /// Gas flow past the top ring (end gap and groove) at the end of the step,
    /// + toward the crankcase [kg/s] (0 uncoupled).
    pub top_ring_leak_kg_s: f64,
    /// Gas mass from the cylinder into the pack over the step [kg].
    pub gas_in_kg: f64,
    /// Gas mass from the pack into the crankcase over the step [kg]: past the
    /// lowest ring, and on a two-stroke liner through the scavenge ports.
    pub gas_out_kg: f64,
    /// The part of `gas_out_kg` through the scavenge ports [kg].
    pub gas_ports_kg: f64,
    /// Throttling energy lost at the top ring over the step [J] (seed 000 eq 14).
    pub leakage_energy_j: f64,
    /// Film-gas coupling iterations of the step.
    pub coupling_iterations: usize,
    /// Relative change of the friction on the ring in the last coupling
    /// iteration (0 when the gas does not depend on it), or, where the last pass's
    /// gas left the film's pressures unchanged and the film was not solved again,
    /// that pressure change relative to the load pressure.
    pub coupling_residual: f64,
    /// The gas step converged.
    pub gas_converged: bool,
}

/// Result of a full cycle computation.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleResult {
    /// The last (periodic) cycle, one record per crank step.
    pub steps: Vec<StepRecord>,
    /// The faces of the rings below the top ring over the last cycle, face by
    /// face in the order of [`Case::pack_lands`], one record per crank step.
    pub pack: Vec<Vec<pack_rings::LandStep>>,
    /// The cycle figures of each ring below the top ring.
    pub pack_summary: Vec<summary::RingSummary>,
    /// With evaporation: the oil evaporated from the liner at each step [kg
    /// per m of circumference].
    pub evaporated: Option<Vec<f64>>,
    /// With evaporation: its rate at each step [kg/(m s)].
    pub evaporation_rate: Option<Vec<f64>>,
    /// With evaporation: the oil the top ring left on the liner above itself
    /// at each step (its downstrokes) [kg/m].
    pub past_top: Option<Vec<f64>>,
    /// Cycle integrals.
    pub summary: CycleSummary,
    /// Convergence and accuracy figures.
    pub diagnostics: Diagnostics,
    /// `2d`: the circumferential film and the ring's conformity.
    pub circumferential: Option<CircumferentialResult>,
    /// The march's final state where it reached a verdict (periodic, or an
    /// orbit): the start of a nearby design's march ([`run_from`]). `None` where
    /// the march ran out of cycles without one.
    pub state: Option<CycleState>,
}

/// The asperity law seen by the friction integral, with its Gaussian tail cut where
/// it no longer matters: beyond `h_cut_pressure` the asperity pressure is below
/// [`NEGLIGIBLE_ASPERITY_PRESSURE_PA`] and beyond `h_cut_area` the contact area
/// fraction is below [`NEGLIGIBLE_AREA_FRACTION`], and both are taken as zero there.
/// (Away from the apex the Greenwood-Tripp integrals are costly asymptotic series
/// for values near 1e-50; every sum they enter is unchanged by dropping them.)
#[derive(Debug, Clone, Copy)]
pub struct GtLaw {
    /// The full law.
    pub gt: GreenwoodTripp,
    h_cut_pressure: f64,
    h_cut_area: f64,
}

/// Asperity pressures below this are dropped from the friction integral [Pa]
/// (1e-30 of atmospheric pressure).
const NEGLIGIBLE_ASPERITY_PRESSURE_PA: f64 = 1e-30 * crate::lubricant::P_ATM;
/// Contact area fractions below this are dropped from the friction integral [-].
const NEGLIGIBLE_AREA_FRACTION: f64 = 1e-30;

impl GtLaw {
    /// The law `gt` with its tails cut.
    pub fn new(gt: GreenwoodTripp) -> Self {
        let h_max = 60.0 * gt.sigma();
        Self {
            gt,
            h_cut_pressure: tail_start(
                |h| gt.pressure(h).0,
                NEGLIGIBLE_ASPERITY_PRESSURE_PA,
                h_max,
            ),
            h_cut_area: tail_start(|h| gt.area_fraction(h), NEGLIGIBLE_AREA_FRACTION, h_max),
        }
    }
}

/// A gap beyond which the non-increasing `f` is at most `below` (bisection on
/// [0, h_max]); infinite when `f(h_max)` is still above it.
fn tail_start(f: impl Fn(f64) -> f64, below: f64, h_max: f64) -> f64 {
    let at_max = f(h_max);
    if at_max.is_nan() || at_max > below {
        return f64::INFINITY;
    }
    let (mut lo, mut hi) = (0.0, h_max);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if f(mid) <= below {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

impl Asperities for GtLaw {
    fn pressure(&self, h: f64) -> f64 {
        if h > self.h_cut_pressure {
            return 0.0;
        }
        self.gt.pressure(h).0
    }
    fn area_fraction(&self, h: f64) -> f64 {
        if h > self.h_cut_area {
            return 0.0;
        }
        self.gt.area_fraction(h)
    }
}

/// The crank grid of `case` (see [`crank_grid`]). The settings were validated
/// where they entered, so the grid exists.
pub fn time_grid(case: &Case) -> CrankGrid {
    let set = &case.solver;
    CrankGrid::new(
        case.geometry.strokes.cycle_deg(),
        case.speed_rpm,
        set.crank_step_deg,
        set.max_crank_step_deg.max(set.crank_step_deg),
    )
    .expect("crank grid of a validated case")
}

/// An upper bound of the work of running `case`, in units of about a microsecond
/// of one core: per cycle (at most `max_cycles`) the film's node-steps, weighted
/// by `1 + N/250` for the Newton iterations that grow with the node count N, plus
/// two units per sub-step of the coupled gas model. Calibrated on the CI machine
/// (docs/performance.md): the default case is about 5.5e5 units (12 cycles
/// allowed), 2001 nodes about 5.3e6 units per cycle (4.9 s). A
/// service uses it to refuse, before it starts, work too long for one request.
pub fn work_estimate(case: &Case) -> f64 {
    let set = &case.solver;
    let steps = time_grid(case).len() as f64;
    let n = set.axial_nodes as f64;
    let film = steps * n * (1.0 + n / 250.0);
    let gas = match case.gas {
        GasRule::Coupled { .. } => 2.0 * case.geometry.strokes.cycle_deg() / set.gas_substep_deg,
        GasRule::Uncoupled { .. } => 0.0,
    };
    // `2d`: every station's film, each step's load balance taking 3.2 trials of
    // a fixed-clearance solve (1.9 Newton iterations each against the joint
    // Newton's 3.25), measured at 1.6 x the 1D film per station where no station
    // shares another's film (docs/performance.md): counted as 2 x; and the
    // conformity table's QPs (65 of them, 81 ms in all on 139 beam nodes).
    let (film, table) = match &case.circumferential {
        None => (film, 0.0),
        Some(c) => (film * 2.0 * c.stations as f64, 2.0e5),
    };
    // The faces of the rings below the top ring: a 1D film each.
    let film = film + steps * n * (1.0 + n / 250.0) * case.pack_lands.len() as f64;
    // A deactivated cylinder whose charge the cycle settles runs twice.
    let runs = if case.trapped_charge.is_some() {
        2.0
    } else {
        1.0
    };
    runs * set.max_cycles as f64 * (film + gas) + table
}

/// The Greenwood-Tripp law of the case's surface pair (seed 000 eq 10-13).
pub fn contact_law(case: &Case) -> GreenwoodTripp {
    let sf = &case.surfaces;
    GreenwoodTripp::new(
        Roughness {
            sigma_m: sf.sigma(),
            xi_kappa_sigma: sf.xi_kappa_sigma,
            sigma_over_kappa: sf.sigma_over_kappa,
        },
        crate::contact::composite_modulus(
            sf.ring_modulus_pa,
            sf.ring_poisson,
            sf.liner_modulus_pa,
            sf.liner_poisson,
        ),
        case.solver.asperity_model,
    )
}

/// The film solver of the case: the grid over the ring face, the solver settings
/// and the flow-factor roughness.
pub fn film_solver(case: &Case) -> FilmSolver {
    film_solver_for(case, &case.profile)
}

/// The film solver of a face `profile` under the case's settings and surfaces
/// (the top ring's, or a ring's below it: [`pack_rings`]).
pub fn film_solver_for(case: &Case, profile: &crate::ring::BarrelProfile) -> FilmSolver {
    let set = &case.solver;
    let profile = *profile;
    let grid = FilmGrid::new(set.axial_nodes, profile.x_min(), profile.x_max(), |x| {
        profile.height(x)
    });
    FilmSolver::new(
        grid,
        FilmSettings {
            cavitation: set.cavitation,
            max_iterations: set.film_max_iterations,
            tolerance: set.film_tolerance,
            venting: set.cavity_venting,
        },
        FlowRoughness {
            sigma_m: case.surfaces.sigma(),
            shear_flow_weight: case.surfaces.shear_flow_weight(),
        },
    )
}

/// Run the coupled cycle of `case` to a periodic solution from a cold start
/// ([`Cycle::cold_state`]).
///
/// A deactivated cylinder's charge ([`Case::trapped_charge`]) was found with the
/// ring's friction taken as zero; the friction moves the ring in its groove and
/// so the flank flows that fill and empty the cylinder. The cycle is run, the
/// charge settled again under that cycle's friction (interpolated in the crank
/// angle), and the cycle run once more at the settled charge (its net blow-by is
/// the closure's remaining imbalance).
pub fn run(case: &Case) -> CycleResult {
    let Ok(out) = settled_run(case, None, |c, s| {
        Ok::<_, Infallible>(march(&mut Cycle::new(c), s))
    });
    out
}

/// Run the coupled cycle of `case` to a periodic solution from `start`, the
/// final state of a nearby design's run ([`CycleResult::state`]): a warm start
/// ([`Cycle::warm_state`]; see [`stepper`] for what carries over). The cycle's
/// periodicity is judged on this case's own cycles exactly as in [`run`], so the
/// answer is as valid as a cold one and agrees with it to the periodicity
/// tolerance, in fewer cycles. A state that does not fit the case (another crank
/// grid, node count, fidelity, cavitation, gas or liner oil model:
/// [`Cycle::check_start`]) is not used: the run starts cold, as [`run`].
/// The same `case` and `start` give the same result, bit for bit.
///
/// A deactivated cylinder's charge does not carry over: it is the case's, settled
/// again under the case's own first pass's friction as in [`run`] (the first pass
/// starts from `start`, the second from the first's final state), so that the
/// charge, like the cycle, is the one a cold run finds.
pub fn run_from(case: &Case, start: &CycleState) -> CycleResult {
    let Ok(out) = settled_run(case, Some(start), |c, s| {
        Ok::<_, Infallible>(march(&mut Cycle::new(c), s))
    });
    out
}

/// As [`run`] (no `start`) or [`run_from`], every march counting its work
/// against `budget` and stopped within a step once the budget says so (its
/// flag set, or its work past the limit: [`Budget::check`]): then why, instead
/// of a result. Where it does not stop, the result is that of [`run`] or
/// [`run_from`], bit for bit.
pub fn run_within(
    case: &Case,
    start: Option<&CycleState>,
    budget: &Budget,
) -> Result<CycleResult, Stop> {
    settled_run(case, start, |c, s| {
        let mut cycle = Cycle::with_budget(c, budget);
        let state = start_state(&cycle, s);
        cycle.run_within(state)
    })
}

/// The run of `case` from `start` by `march`, its deactivated cylinder's charge
/// settled again under the first pass's friction (see [`run`] and [`run_from`]).
fn settled_run<E>(
    case: &Case,
    start: Option<&CycleState>,
    mut march: impl FnMut(&Case, Option<&CycleState>) -> Result<CycleResult, E>,
) -> Result<CycleResult, E> {
    let first = march(case, start)?;
    Ok(match settle_charge(case, &first) {
        Charge::AsGiven => first,
        Charge::Unsettled => invalid(first),
        // (A cold run's second pass starts cold too; a warm one's from the
        // first pass's end, or its own start where the first found no verdict.)
        Charge::Settled(again) => {
            let from = start.map(|s| first.state.as_ref().unwrap_or(s));
            march(&again, from)?
        }
    })
}

/// The march of `cycle` from `start` where it fits the case, else cold.
fn march(cycle: &mut Cycle, start: Option<&CycleState>) -> CycleResult {
    let state = start_state(cycle, start);
    cycle.run(state)
}

/// The state a march of `cycle` starts from: `start` where it fits the case,
/// else cold.
fn start_state(cycle: &Cycle, start: Option<&CycleState>) -> CycleState {
    start
        .and_then(|s| cycle.warm_state(s).ok())
        .unwrap_or_else(|| cycle.cold_state())
}

/// The trapped charge of a run's case after its first pass.
enum Charge {
    /// No deactivated cylinder (or no gas model to settle it in).
    AsGiven,
    /// The charge could not be settled under the friction.
    Unsettled,
    /// The case at the charge settled under the first pass's friction.
    Settled(Box<Case>),
}

/// The first pass's figures where its charge could not be settled: the net flow
/// is not closed, and they are not valid.
fn invalid(mut first: CycleResult) -> CycleResult {
    first.diagnostics.valid = false;
    first
}

/// The deactivated cylinder's charge of `case` settled under the friction of
/// `first`, its run at the charge as given ([`crate::gas::trapped`]).
fn settle_charge(case: &Case, first: &CycleResult) -> Charge {
    let (
        Some(tc),
        GasRule::Coupled {
            pack,
            crankcase_pressure_pa,
        },
    ) = (case.trapped_charge, &case.gas)
    else {
        return Charge::AsGiven;
    };
    let face = case.ring.face_length(case.geometry.bore_m);
    let cycle_deg = case.geometry.strokes.cycle_deg();
    let crank: Vec<f64> = first.steps.iter().map(|r| r.crank_deg).collect();
    let f: Vec<f64> = first.steps.iter().map(|r| r.friction_n / face).collect();
    let friction = |c: f64| periodic_linear(&crank, &f, cycle_deg, c);
    let omega = case.speed_rpm * std::f64::consts::PI / 30.0;
    let eta = case.lubricant.at_temperature(pack.gas_temperature_k).eta_t;
    let settled = crate::gas::trapped::equilibrium(&crate::gas::trapped::Spring {
        pack,
        geom: &case.geometry,
        omega,
        crankcase_pa: *crankcase_pressure_pa,
        index: tc.index,
        flank_eta: eta,
        friction: &friction,
        substep_deg: case.solver.gas_substep_deg,
    })
    .ok()
    .and_then(|t| {
        crate::engine::cda::gas_spring(&case.geometry, t.bdc_pressure_pa, tc.index, 1.0)
            .ok()
            .map(|p| (t, p))
    });
    let Some((t, pressure)) = settled else {
        return Charge::Unsettled;
    };
    let mut again = case.clone();
    again.cylinder_pressure = pressure;
    again.trapped_charge = Some(crate::model::TrappedCharge {
        bdc_pressure_pa: t.bdc_pressure_pa,
        ..tc
    });
    Charge::Settled(Box::new(again))
}

/// `y` at `x` by linear interpolation over the periodic samples (`xs` ascending
/// within one period `period`).
fn periodic_linear(xs: &[f64], ys: &[f64], period: f64, x: f64) -> f64 {
    let n = xs.len();
    if n == 0 {
        return 0.0;
    }
    let x = x.rem_euclid(period);
    let k = xs.partition_point(|&v| v <= x);
    let (x0, y0, x1, y1) = if k == 0 {
        (xs[n - 1] - period, ys[n - 1], xs[0], ys[0])
    } else if k == n {
        (xs[n - 1], ys[n - 1], xs[0] + period, ys[0])
    } else {
        (xs[k - 1], ys[k - 1], xs[k], ys[k])
    };
    if x1 > x0 {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    } else {
        y0
    }
}
