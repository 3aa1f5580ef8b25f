//! The coupled time march over the engine cycle (seed 000, solution steps 1-7;
//! DESIGN items 8, 9 and 14), axisymmetric (`1d`: one film track for the ring)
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
//! * [`load_balance`]: the per-step solve, with its bracketed fallback.
//! * [`face`]: the face pressure of the collapse balance where the film is pushed
//!   off the liner.
//! * [`gas_rule`]: the pressures above, behind and below the ring.
//! * [`summary`]: cycle integrals (friction work, FMEP, minimum film, shares).
//! * [`track`]: one film track and its time history.
//! * [`circumferential`]: the `2d` stations, the ring's conformity, the common
//!   load balance of all stations.

pub mod circumferential;
pub mod crank_grid;
pub mod face;
pub mod gas_rule;
pub mod liner_oil;
pub mod load_balance;
pub mod predictor;
pub mod summary;
pub mod track;

use crate::contact::{GreenwoodTripp, Roughness};
use crate::film::friction::{friction, Asperities, FrictionPerLength};
use crate::film::{
    Cavitation, FilmGrid, FilmSettings, FilmSolver, FilmState, FlowRoughness, StepConditions,
};
use crate::gas::collapse::FaceLoad;
use crate::gas::pack::{TOP_FACE, TOP_GAP, TOP_LOWER_FLANK, TO_CRANKCASE};
use crate::gas::{GasState, GasStep, StepInput, Trajectory};
use crate::model::{Case, GasRule};
use circumferential::{CircumferentialResult, CircumferentialTrace, RingStations};
pub use crank_grid::CrankGrid;
use load_balance::{solve_step, StepOutcome};
use track::{Common, Track};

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
    /// Gas flow into the crankcase at the end of the step [kg/s] (0 uncoupled).
    pub blowby_kg_s: f64,
    /// Gas flow past the top ring (end gap and groove) at the end of the step,
    /// + toward the crankcase [kg/s] (0 uncoupled).
    pub top_ring_leak_kg_s: f64,
    /// Gas mass from the cylinder into the pack over the step [kg].
    pub gas_in_kg: f64,
    /// Gas mass from the pack into the crankcase over the step [kg].
    pub gas_out_kg: f64,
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
/// Longest orbit (in cycles) that the march recognises when the cycle does not
/// repeat itself.
const MAX_ORBIT_CYCLES: usize = 4;

/// What one cycle's periodicity is judged by.
struct CycleTrace {
    /// Minimum film at each step [m].
    films: Vec<f64>,
    /// Friction work of the cycle [J].
    fmep: f64,
    /// Back pressure at each step [Pa].
    backs: Vec<f64>,
    /// Gas into the crankcase over the cycle [kg].
    blowby: f64,
}

impl CycleTrace {
    /// Largest relative change from `other`: FMEP, the film node by node, the
    /// back-pressure trace against the peak cylinder pressure `p_scale`, and the
    /// blow-by of the cycle.
    fn difference(&self, other: &CycleTrace, p_scale: f64) -> f64 {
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
        r
    }
}

/// The orbit of m cycles (2 <= m <= [`MAX_ORBIT_CYCLES`]) the march has settled
/// into, if any, `past` the earlier cycles newest first: `now` repeats the cycle m
/// back and the cycle before it the one m before that, to `tolerance`. (A slowly
/// damped oscillation passes the first test long before it has settled, seldom
/// both.)
fn orbit(now: &CycleTrace, past: &[CycleTrace], p_scale: f64, tolerance: f64) -> Option<usize> {
    let repeats = |a: &CycleTrace, b: &CycleTrace| a.difference(b, p_scale) <= tolerance;
    (2..=MAX_ORBIT_CYCLES)
        .find(|&m| past.len() > m && repeats(now, &past[m - 1]) && repeats(&past[0], &past[m]))
}

/// Result of a full cycle computation.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleResult {
    /// The last (periodic) cycle, one record per crank step.
    pub steps: Vec<StepRecord>,
    /// Cycle integrals.
    pub summary: CycleSummary,
    /// Convergence and accuracy figures.
    pub diagnostics: Diagnostics,
    /// `2d`: the circumferential film and the ring's conformity.
    pub circumferential: Option<CircumferentialResult>,
}

/// The asperity law seen by the friction integral, with its Gaussian tail cut where
/// it no longer matters: beyond `h_cut_pressure` the asperity pressure is below
/// [`NEGLIGIBLE_ASPERITY_PRESSURE_PA`] and beyond `h_cut_area` the contact area
/// fraction is below [`NEGLIGIBLE_AREA_FRACTION`], and both are taken as zero there.
/// (Away from the apex the Greenwood-Tripp integrals are costly asymptotic series
/// for values near 1e-50; every sum they enter is unchanged by dropping them.)
struct GtLaw<'a> {
    gt: &'a GreenwoodTripp,
    h_cut_pressure: f64,
    h_cut_area: f64,
}

/// Asperity pressures below this are dropped from the friction integral [Pa]
/// (1e-30 of atmospheric pressure).
const NEGLIGIBLE_ASPERITY_PRESSURE_PA: f64 = 1e-30 * crate::lubricant::P_ATM;
/// Contact area fractions below this are dropped from the friction integral [-].
const NEGLIGIBLE_AREA_FRACTION: f64 = 1e-30;

impl<'a> GtLaw<'a> {
    fn new(gt: &'a GreenwoodTripp) -> Self {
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

impl Asperities for GtLaw<'_> {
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
    let set = &case.solver;
    let profile = case.profile;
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

/// Run the coupled cycle of `case` to a periodic solution.
///
/// A deactivated cylinder's charge ([`Case::trapped_charge`]) was found with the
/// ring's friction taken as zero; the friction moves the ring in its groove and
/// so the flank flows that fill and empty the cylinder. The cycle is run, the
/// charge settled again under that cycle's friction (interpolated in the crank
/// angle), and the cycle run once more at the settled charge (its net blow-by is
/// the closure's remaining imbalance).
pub fn run(case: &Case) -> CycleResult {
    let first = run_periodic(case);
    let (
        Some(tc),
        GasRule::Coupled {
            pack,
            crankcase_pressure_pa,
        },
    ) = (case.trapped_charge, &case.gas)
    else {
        return first;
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
        // The charge could not be settled under the friction: the first run's
        // net flow is not closed, and its figures are not valid.
        let mut first = first;
        first.diagnostics.valid = false;
        return first;
    };
    let mut again = case.clone();
    again.cylinder_pressure = pressure;
    again.trapped_charge = Some(crate::model::TrappedCharge {
        bdc_pressure_pa: t.bdc_pressure_pa,
        ..tc
    });
    run_periodic(&again)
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

/// The march of [`run`], at the case's cylinder pressure as given.
fn run_periodic(case: &Case) -> CycleResult {
    let geo = &case.geometry;
    let set = &case.solver;
    let grid = time_grid(case);
    let n_steps = grid.len();
    let omega = grid.omega;
    let b = case.profile.axial_height_m;
    let bore = geo.bore_m;
    let face_length = case.ring.face_length(bore);
    let p_e = case.ring.elastic_pressure(bore);
    let sigma = case.surfaces.sigma();
    let gt = contact_law(case);
    let solver = film_solver(case);
    let n = solver.grid().len();
    let stroke = geo.stroke_m();

    let p0 = case.cylinder_pressure.at(0.0);
    // Time scheme: BDF2 for the storage (squeeze and film content) term, in the
    // backward-Euler form the film solver is written for (see `track::Track::
    // history`). Second order (the minimum film near TDC converged only at first
    // order with backward Euler); the first step of the march, without two past
    // levels, is backward Euler.
    let mut have_two_levels = false;
    // The film tracks: one for the axisymmetric ring, one per station around it in
    // `2d` (with the ring's conformity table).
    let stations = case.circumferential.as_ref().map(|circ| match &circ.table {
        Some(t) => t.clone(),
        // A case assembled by hand, not by `request::resolve`: its conformity
        // problems were never tried, and one that cannot be solved has no run.
        None => RingStations::build(case, circ).expect("the ring's conformity to its bore"),
    });
    let mut tracks: Vec<Track> = {
        let oil = case
            .lubricant
            .at_temperature(case.liner_temperature.at(0.0, stroke));
        let state = FilmState::flooded(n, p0, 2.0 * sigma);
        let zero = vec![0.0; n];
        let c = StepConditions {
            oil: &oil,
            u: 0.0,
            dt: grid.dt[0],
            p_lower: p0,
            p_upper: p0,
            p_cav: set.cavitation_pressure_pa,
            theta_inlet: 1.0,
            mass_prev: &zero,
        };
        let first = Track::new(solver, state, &c);
        let count = stations.as_ref().map_or(1, RingStations::len);
        vec![first; count]
    };
    let s_count = tracks.len();
    let mut delta = vec![0.0; s_count];
    let mut theta_inlets = vec![1.0; s_count];
    let mut per_station = vec![FrictionPerLength::default(); s_count];
    let mut ring_slope = -2.0;
    // The station whose film each station copies (itself where it was solved).
    let mut rep: Vec<usize> = (0..s_count).collect();
    let mut circ_record = stations
        .as_ref()
        .map(|st| CircumferentialTrace::new(st, case, &grid));
    let mut steps = vec![StepRecord::default(); n_steps];
    // The last cycles' traces, newest first, to recognise a periodic cycle (lag 1)
    // or an orbit of up to MAX_ORBIT_CYCLES cycles (confirmed over two cycles).
    let mut past_cycles: Vec<CycleTrace> = Vec::new();
    let mut periodicity_residual = f64::INFINITY;
    let mut cycles = 0;
    let mut periodic = false;
    let mut orbit_cycles = 0;
    let mut total_iterations = 0usize;
    let gt_law = GtLaw::new(&gt);
    // The gas model, when coupled: its state at the previous node, the friction on
    // the ring of the previous step (the first guess of the coupling), and the
    // stored gas mass at the start of the current cycle.
    let mut gas_model = match &case.gas {
        GasRule::Coupled {
            pack,
            crankcase_pressure_pa,
        } => Some((GasStep::new(*pack), *crankcase_pressure_pa)),
        GasRule::Uncoupled { .. } => None,
    };
    let cycle_deg = geo.strokes.cycle_deg();
    let flank_eta = match &case.gas {
        GasRule::Coupled { pack, .. } => {
            case.lubricant.at_temperature(pack.gas_temperature_k).eta_t
        }
        GasRule::Uncoupled { .. } => 0.0,
    };
    // The gas starts where a uniform pack at crankcase pressure is right: at the
    // bottom dead centre before firing TDC. Marched alone (no friction) through the
    // last stroke of the cycle, it reaches crank 0 with the groove filled as the
    // compression fills it, so the first film step sees a consistent back pressure.
    let mut gas_state = gas_model.as_ref().map(|(g, p_cc)| {
        let mut st = GasState::uniform(*p_cc);
        let start = cycle_deg - 180.0;
        let n_pre = 36;
        for j in 0..n_pre {
            let a = start + 180.0 * j as f64 / n_pre as f64;
            let b = start + 180.0 * (j + 1) as f64 / n_pre as f64;
            g.advance(
                &mut st,
                &StepInput {
                    cylinder: &case.cylinder_pressure,
                    geometry: geo,
                    omega,
                    crank_deg: (a - cycle_deg, b - cycle_deg),
                    crankcase_pa: *p_cc,
                    friction_n_per_m: 0.0,
                    flank_oil_viscosity_pa_s: flank_eta,
                    // Only a starting state: coarse sub-steps suffice.
                    max_substep_deg: set.gas_substep_deg.max(1.0),
                    face_load: FaceLoad::LINEAR,
                },
            );
        }
        st
    });
    let mut gas_mass_at_cycle_start = 0.0;
    let mut gas_mass_balance_residual = 0.0;
    let mut friction_guess = 0.0;
    let mut gas_trajectory = Trajectory::default();
    // The back pressure that set the face leak area of the last gas step, and the
    // scale of that area (the top ring's end gap orifice).
    let mut leak_back_pa = 0.0;
    // The mean liner temperature, about which the `2d` bore grows.
    let liner_mean_k = case.liner_temperature.mean_k(stroke);
    let end_gap_area = match &case.gas {
        GasRule::Coupled { pack, .. } => pack.top.hot_gap_m * pack.land_clearance_m[0],
        GasRule::Uncoupled { .. } => f64::INFINITY,
    };
    // A given oil supply, tracked: the liner's oil along the stroke (liner_oil).
    if let (Some(h), true) = (case.oil_supply_m, case.liner_oil_tracked) {
        let rho = case
            .lubricant
            .at_temperature(case.liner_temperature.at(0.0, stroke))
            .density_atm();
        for t in tracks.iter_mut() {
            t.liner = Some(liner_oil::LinerOil::new(stroke, h, rho));
        }
    }
    let mut liner_at_cycle_start = 0.0;
    // The face load of the gas model's collapse balance (`face`): the linear
    // profile, or while the ring stands off the liner the film's.
    let mut face_load = FaceLoad::LINEAR;
    while cycles < set.max_cycles.max(1) {
        if let (Some((g, _)), Some(st)) = (&gas_model, &gas_state) {
            gas_mass_at_cycle_start = st.stored_mass(g.pack());
        }
        for t in tracks.iter_mut() {
            if let Some(l) = &mut t.liner {
                l.new_cycle();
            }
        }
        liner_at_cycle_start = tracks[0].liner.as_ref().map_or(0.0, |l| l.on_cells());
        cycles += 1;
        for (k, rec) in steps.iter_mut().enumerate() {
            let crank = grid.crank_deg[k];
            let dt = grid.dt[k];
            let dt_before = grid.dt[(k + n_steps - 1) % n_steps];
            let s = geo.distance_from_tdc_m(crank);
            let t_k = case.liner_temperature.at(s, stroke);
            let oil = case.lubricant.at_temperature(t_k);
            let vp = geo.piston_velocity(crank, omega);
            let u = -vp;
            let p_cyl = case.cylinder_pressure.at(crank);
            let crank_before = if k == 0 {
                grid.crank_deg[n_steps - 1] - cycle_deg
            } else {
                grid.crank_deg[k - 1]
            };
            let s_before = geo.distance_from_tdc_m(crank_before);
            for (t, th) in tracks.iter().zip(theta_inlets.iter_mut()) {
                let supply = match &t.liner {
                    Some(l) => Some(l.layer_ahead(s_before, s, oil.density_atm())),
                    None => case.oil_supply_m,
                };
                *th = t.theta_inlet(supply, u, sigma);
            }
            let mut dt_eff = dt;
            for t in tracks.iter_mut() {
                dt_eff = t.history(have_two_levels, dt, dt_before);
                t.film_before.clone_from(&t.state);
                t.predictor
                    .predict(&mut t.state, dt, set.cavitation_pressure_pa);
            }
            // The film conditions the tracks share, at the pressures of a pass.
            let common_at = |pr: &gas_rule::RingPressures| Common {
                oil: &oil,
                u,
                dt_eff,
                p_lower: pr.below_pa,
                p_upper: pr.above_pa,
                p_cav: set.cavitation_pressure_pa,
            };
            // Film and gas together: the gas step (from the previous node's state)
            // gives the pressures around the ring for the film; the film's friction
            // moves the ring in its groove, which changes the gas flow areas. Repeat
            // until the friction the gas step used is the one the film gives, or the
            // gas step cannot depend on it (the ring sat on a flank throughout, held
            // by more than the change of friction). In `2d` the ring's conformity
            // follows the back pressure, and the leak past its face goes to the gas.
            let gas_start = gas_state;
            // Back on the liner: the linear profile again; still off it: the
            // trailing land of this step.
            face_load = match gas_start {
                Some(g) if g.face_gap_m > 0.0 && face_load != FaceLoad::LINEAR => {
                    face::pushed_off(u)
                }
                _ => FaceLoad::LINEAR,
            };
            gas_trajectory.clear();
            let mut coupling_iterations = 0;
            let mut coupling_residual;
            let mut last_film: Option<(StepOutcome, FrictionPerLength, gas_rule::RingPressures)> =
                None;
            let (out, fr, pr, gas_out, gas_end) = loop {
                coupling_iterations += 1;
                let (pr, gas_out, gas_end) = match (&mut gas_model, gas_start) {
                    (Some((g, p_cc)), Some(start)) => {
                        if let (Some(st), Some(circ)) = (&stations, &case.circumferential) {
                            g.set_face_leak_area(st.conformity(s, leak_back_pa).2);
                            g.set_top_gap(circumferential::end_gap_at(
                                case,
                                circ,
                                t_k,
                                liner_mean_k,
                            ));
                        }
                        let mut st = start;
                        let o = g.advance_warm(
                            &mut st,
                            &StepInput {
                                cylinder: &case.cylinder_pressure,
                                geometry: geo,
                                omega,
                                crank_deg: (crank_before, crank),
                                crankcase_pa: *p_cc,
                                friction_n_per_m: friction_guess,
                                flank_oil_viscosity_pa_s: flank_eta,
                                max_substep_deg: set.gas_substep_deg,
                                face_load,
                            },
                            &mut gas_trajectory,
                        );
                        let pr = gas_rule::RingPressures {
                            above_pa: st.p_pa[0],
                            back_pa: st.p_pa[1],
                            below_pa: st.p_pa[2],
                        };
                        (pr, Some(o), Some(st))
                    }
                    _ => (
                        gas_rule::pressures(&case.gas, &case.cylinder_pressure, crank)
                            .expect("an uncoupled rule gives its pressures"),
                        None,
                        None,
                    ),
                };
                let common = common_at(&pr);
                let detached = gas_end.is_some_and(|g| g.face_gap_m > 0.0);
                // The leak area this pass's gas used came from the back pressure
                // of the pass before: the coupling also waits for it to settle.
                // (Relative to the end gap's area, the leak path it adds to; only
                // with the gas model, which is what uses it.)
                let leak_change = match (&stations, &gas_end) {
                    (Some(st), Some(_)) => {
                        let used = st.conformity(s, leak_back_pa).2;
                        let now = st.conformity(s, pr.back_pa).2;
                        leak_back_pa = pr.back_pa;
                        (now - used).abs() / now.max(used).max(end_gap_area)
                    }
                    _ => 0.0,
                };
                // A later pass whose gas gives the film the pressures it was just
                // solved with (to COUPLING_PRESSURE_TOLERANCE of its load): the film
                // would return the friction this gas step used, so keep it.
                if let Some((l_out, l_fr, l_pr)) = last_film {
                    let scale = p_e + pr.back_pa;
                    let d = ((pr.above_pa - l_pr.above_pa).abs())
                        .max((pr.back_pa - l_pr.back_pa).abs())
                        .max((pr.below_pa - l_pr.below_pa).abs())
                        / scale;
                    if !detached
                        && d <= COUPLING_PRESSURE_TOLERANCE
                        && leak_change <= COUPLING_TOLERANCE
                    {
                        coupling_residual = d;
                        break (l_out, l_fr, l_pr, gas_out, gas_end);
                    }
                }
                let (out, fr) = if detached {
                    // The ring is collapsed (gas::collapse): its face stands off the
                    // liner on a gas gap, no film carries it and nothing shears the
                    // oil left on the liner. The film keeps its last solution.
                    for t in tracks.iter_mut() {
                        t.state.clone_from(&t.film_before);
                    }
                    let out = StepOutcome {
                        converged: true,
                        ..StepOutcome::default()
                    };
                    per_station.fill(FrictionPerLength::default());
                    (out, FrictionPerLength::default())
                } else {
                    let load = (p_e + pr.back_pa) * b;
                    let out: StepOutcome = match &stations {
                        None => {
                            let t = &mut tracks[0];
                            let c = common.with(&t.mass_hist, theta_inlets[0]);
                            let out = solve_step(&mut t.solver, &c, &mut t.state, load, &gt, sigma);
                            if !out.converged {
                                // A failed step keeps the last step's film, not the
                                // predictor's extrapolation, which can be far off
                                // (1.5e-12 m on the tracked diesel liner, after
                                // which every step failed): the step is counted as
                                // failed either way, and the next one starts from a
                                // film that was a solution.
                                t.state.clone_from(&t.film_before);
                            }
                            out
                        }
                        Some(st) => {
                            st.gaps(s, pr.back_pa, &mut delta);
                            circumferential::solve_ring(
                                &mut tracks,
                                &common,
                                &theta_inlets,
                                &delta,
                                &st.length_m,
                                load,
                                &gt_law,
                                sigma,
                                &mut ring_slope,
                                &mut rep,
                            )
                        }
                    };
                    total_iterations += out.iterations;
                    let solved = circumferential::map_distinct(&mut tracks, &rep, |j, t| {
                        let c = common.with(&t.mass_hist, theta_inlets[j]);
                        t.eta_node
                            .copy_from_slice(t.solver.node_viscosity(&c, &t.state));
                        t.pc_node
                            .copy_from_slice(t.solver.node_cavity_pressure(&c, &t.state));
                        friction(
                            t.solver.grid(),
                            &t.state,
                            &c,
                            t.solver.roughness(),
                            set.cavitation,
                            &gt_law,
                            case.surfaces.boundary_shear_coefficient,
                            Some(&t.eta_node),
                            &t.pc_node,
                        )
                    });
                    for (j, f) in solved.into_iter().enumerate() {
                        per_station[j] = f.unwrap_or(per_station[rep[j]]);
                    }
                    let fr = match &stations {
                        None => per_station[0],
                        Some(st) => circumferential::ring_average(&per_station, &st.length_m),
                    };
                    (out, fr)
                };
                // A film pushed off the liner where the gas held the ring on it:
                // the next pass gives the gas the face at the trailing land's
                // pressure (`face`).
                let push_off = out.pushed_off
                    && stations.is_none()
                    && gas_end.is_some()
                    && face_load != face::pushed_off(u);
                if push_off {
                    face_load = face::pushed_off(u);
                }
                let f_new = fr.viscous + fr.boundary;
                let change = (f_new - friction_guess).abs();
                let independent = match gas_out {
                    None => true,
                    Some(o) => !o.ring_moved && o.seated_margin_n_per_m > change,
                };
                coupling_residual = if independent {
                    0.0
                } else {
                    change / f_new.abs().max(COUPLING_FRICTION_FLOOR_N_PER_M)
                };
                // (Comparisons, not f64::max: a NaN residual stays NaN.)
                if leak_change > coupling_residual {
                    coupling_residual = leak_change;
                }
                let done = (!push_off
                    && ((independent && leak_change <= COUPLING_TOLERANCE)
                        || coupling_residual <= COUPLING_TOLERANCE))
                    || coupling_iterations >= COUPLING_MAX_ITERATIONS;
                friction_guess = f_new;
                if done {
                    break (out, fr, pr, gas_out, gas_end);
                }
                last_film = if detached || push_off {
                    None
                } else {
                    Some((out, fr, pr))
                };
            };
            if let Some(st) = gas_end {
                gas_state = Some(st);
            }
            let face_gap = gas_end.map_or(0.0, |g| g.face_gap_m);
            let common = common_at(&pr);
            let mass_balance_residual = if face_gap > 0.0 {
                // Collapsed: the film was not solved. The next attached step starts
                // from the last film, backward Euler from its stored mass, and the
                // predictor from no history.
                for t in tracks.iter_mut() {
                    t.predictor.reset();
                }
                have_two_levels = false;
                0.0
            } else {
                have_two_levels = true;
                let balances = circumferential::map_distinct(&mut tracks, &rep, |j, t| {
                    t.advance(&common, theta_inlets[j], dt, (s_before, s))
                });
                for j in 0..tracks.len() {
                    if rep[j] != j {
                        let (src, dst) = tracks.split_at_mut(j);
                        dst[0].copy_from(&src[rep[j]]);
                    }
                }
                balances.into_iter().flatten().fold(0.0, f64::max)
            };
            let h_min = tracks
                .iter()
                .map(|t| t.state.h_m)
                .fold(f64::INFINITY, f64::min);
            if let (Some(trace), Some(st)) = (&mut circ_record, &stations) {
                trace.record(k, st, s, pr.back_pa, &tracks, &per_station);
            }
            let f_total = (fr.viscous + fr.boundary) * face_length;
            *rec = StepRecord {
                crank_deg: crank,
                piston_velocity: vp,
                min_film_m: h_min + face_gap,
                friction_n: f_total,
                viscous_friction_n: fr.viscous * face_length,
                boundary_friction_n: fr.boundary * face_length,
                friction_power_w: (f_total * vp).abs(),
                cylinder_pressure_pa: p_cyl,
                back_pressure_pa: pr.back_pa,
                below_pressure_pa: pr.below_pa,
                film_load_n: fr.film_load * face_length,
                asperity_load_n: fr.asperity_load * face_length,
                max_asperity_pressure_pa: fr.max_asperity_pressure,
                max_film_pressure_pa: fr.max_film_pressure,
                liner_temperature_k: t_k,
                viscosity_pa_s: oil.eta_t,
                mass_balance_residual,
                newton_iterations: out.iterations,
                converged: out.converged,
                used_fallback: out.used_fallback,
                load_residual: out.load_residual,
                above_pressure_pa: pr.above_pa,
                ring_lift_m: gas_end.map_or(0.0, |g| g.lift.z_m),
                face_gap_m: face_gap,
                blowby_kg_s: gas_out.map_or(0.0, |o| o.flows_kg_s[TO_CRANKCASE]),
                top_ring_leak_kg_s: gas_out.map_or(0.0, |o| {
                    o.flows_kg_s[TOP_GAP] + o.flows_kg_s[TOP_LOWER_FLANK] + o.flows_kg_s[TOP_FACE]
                }),
                gas_in_kg: gas_out.map_or(0.0, |o| o.mass_in_kg),
                gas_out_kg: gas_out.map_or(0.0, |o| o.mass_out_kg),
                leakage_energy_j: gas_out.map_or(0.0, |o| o.leakage_energy_j),
                coupling_iterations,
                coupling_residual,
                gas_converged: gas_out.is_none_or(|o| o.converged),
            };
        }
        // Gas mass balance of this cycle: what left the cylinder = what reached the
        // crankcase + the change of what the pack holds.
        if let (Some((g, _)), Some(st)) = (&gas_model, &gas_state) {
            let m_in: f64 = steps.iter().map(|r| r.gas_in_kg).sum();
            let m_out: f64 = steps.iter().map(|r| r.gas_out_kg).sum();
            let stored = st.stored_mass(g.pack()) - gas_mass_at_cycle_start;
            gas_mass_balance_residual =
                (m_in - m_out - stored).abs() / m_in.abs().max(m_out.abs()).max(1e-300);
        }
        let films: Vec<f64> = steps.iter().map(|r| r.min_film_m).collect();
        let fmep = summary::friction_work(&steps, &grid);
        let backs: Vec<f64> = steps.iter().map(|r| r.back_pressure_pa).collect();
        let blowby: f64 = steps.iter().map(|r| r.gas_out_kg).sum();
        let p_scale = steps
            .iter()
            .map(|r| r.cylinder_pressure_pa)
            .fold(0.0, f64::max);
        let now = CycleTrace {
            films,
            fmep,
            backs,
            blowby,
        };
        if let Some(prev) = past_cycles.first() {
            periodicity_residual = now.difference(prev, p_scale);
            if periodicity_residual <= set.periodic_tolerance {
                periodic = true;
                orbit_cycles = 1;
                break;
            }
            // Not periodic: has it settled into an orbit of m cycles?
            if let Some(m) = orbit(&now, &past_cycles, p_scale, set.periodic_tolerance) {
                orbit_cycles = m;
                break;
            }
        }
        past_cycles.insert(0, now);
        past_cycles.truncate(MAX_ORBIT_CYCLES + 1);
    }
    let summary = summary::summarise(&steps, &grid, case);
    let mut diagnostics = summary::diagnose(
        &steps,
        cycles,
        periodic,
        periodicity_residual,
        total_iterations,
        &grid,
    );
    diagnostics.orbit_cycles = orbit_cycles;
    if let Some(l) = &tracks[0].liner {
        // What the downstrokes laid on the liner against what the upstrokes met
        // there, with the change of what the cells hold over the cycle.
        let c = &l.cycle;
        let held = l.on_cells() - liner_at_cycle_start;
        diagnostics.liner_oil = Some(summary::LinerOilBalance {
            laid_kg_per_m: c.laid,
            met_kg_per_m: c.met_cells + c.met_supply,
            taken_kg_per_m: c.taken,
            left_kg_per_m: c.left,
            to_top_land_kg_per_m: c.to_top_land,
            to_rings_below_kg_per_m: c.to_rings_below,
            liner_residual: (c.laid - c.met_cells - held).abs() / c.laid.abs().max(1e-300),
            ring_residual: (c.taken - c.left).abs() / c.taken.abs().max(1e-300),
        });
    }
    // Reynolds and half-Sommerfeld do not conserve mass through rupture: their
    // balance is not a measure of the solve.
    let conserving = matches!(set.cavitation, Cavitation::Jfo | Cavitation::Open);
    diagnostics.valid = diagnostics.valid
        && orbit_cycles > 0
        && (!conserving
            || diagnostics.max_mass_balance_residual <= summary::VALID_MASS_BALANCE_RESIDUAL);
    if gas_model.is_some() {
        diagnostics.gas_mass_balance_residual = Some(gas_mass_balance_residual);
    }
    CycleResult {
        steps,
        summary,
        diagnostics,
        circumferential: circ_record.map(CircumferentialTrace::finish),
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
}
