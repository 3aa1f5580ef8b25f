//! The implicit time step of the ring-pack gas: the five volume pressures and the
//! top ring's lift together (docs/model.md §12; seed 002 eq 1 and 3, isothermal as
//! seed 001 assumption 5).
//!
//! Mass balance of volume k, isothermal ideal gas at the piston temperature T:
//!
//!   (V_k / (R T)) dp_k/dt = sum_in m_dot - sum_out m_dot        (seed 002 eq 1, 3)
//!
//! with the orifice flows of [`super::orifice`] between the volumes and the two
//! boundaries (the cylinder pressure, the crankcase pressure). The volumes are small
//! and the orifices large at times (the top-land annulus), so the system is stiff:
//! backward Euler, solved by Newton's method on the five pressures with the
//! analytic Jacobian (a dense 5x5 LU, nalgebra). The orifice areas depend on the
//! ring's lift and the lift on the pressures (the gas force): each sub-step iterates
//! the two to a fixed point, the lift with [`super::ring_lift::step`].
//!
//! Conservation: summed over the volumes, backward Euler gives
//! sum_k (m_k^(n+1) - m_k^n) = dt (m_dot_in - m_dot_out)^(n+1) exactly, the internal
//! flows cancelling; the integrated in- and outflow of [`StepOutput`] are that sum,
//! so the discrete gas mass balance holds to the Newton tolerance.
//!
//! A crank step of the film is cut into sub-steps of at most `max_substep_deg`
//! ([`MAX_SUBSTEP_DEG`] by default), so that the gas and the ring lift are resolved
//! whatever the film's step, twice that while the ring sits firmly on a flank; the
//! film's friction on the ring is held over the crank step.

use super::collapse;
use super::orifice::{leakage_power, mass_flow};
use super::pack::{
    Node, RingPack, FROM_CYLINDER, LINKS, ORIFICES, PORTS, TOP_FACE, TOP_GAP, TOP_LOWER_FLANK,
    TOP_UPPER_FLANK, TO_CRANKCASE, VOLUMES,
};
use super::ring_lift::{self, gas_force, Lift, Seat, GRAVITY};
use crate::engine::{Geometry, PressureTrace};
use nalgebra::{SMatrix, SVector};

/// Default largest sub-step of the gas model [deg of crank]. The ring's lift is
/// the finest motion the march resolves: at 0.25 deg the marine preset's lift at
/// 25-50 % load fell into 2- to 4-cycle orbits that are not there at finer
/// sub-steps, with minimum films 2-6 times the converged ones; at 0.0625 deg every
/// point of the study in docs/validation.md (section 8, "The gas sub-step") is
/// within 0.2 % of 0.03125 deg in FMEP, but three marine points where the ring
/// flutters (25 % load at 90 and 120 rpm, 75 % at 120 rpm: within 2 % in FMEP,
/// 15 % in minimum film).
pub const MAX_SUBSTEP_DEG: f64 = 0.0625;
/// While the ring sits firmly on a flank, sub-steps this many times longer. (8,
/// 0.5 deg while seated as before issue 13, took the default case's run from 93
/// to 81 ms, but three of the envelope's points lost their grid convergence and
/// the deactivated SI cylinder at 5000 rpm its minimum film: docs/performance.md.)
const COARSE_FACTOR: f64 = 2.0;
/// Newton tolerance of the pressure solve: largest residual relative to the
/// volume's storage and flow scale [-]. Each sub-step's residuals add to the
/// cycle's gas mass balance (module doc); at 1e-10 that reached 3.3e-7 of the
/// diesel preset's net flow over its ~11,500 sub-steps, at 1e-12 it is below
/// 1e-9 on every preset and across the envelope (issue 16 asks for 1e-8), for
/// about one more Newton iteration where the solve had stopped short of it.
const PRESSURE_TOLERANCE: f64 = 1e-12;
/// Newton iteration limit of the pressure solve.
const PRESSURE_MAX_ITERATIONS: usize = 60;
/// Tolerance of the lift-pressure fixed point, relative to the side clearance.
const LIFT_TOLERANCE: f64 = 1e-10;
/// Iteration limit of the lift-pressure fixed point (substitution, then bisection
/// to LIFT_TOLERANCE).
const LIFT_MAX_ITERATIONS: usize = 60;
/// Bracket width at which the face-gap search stops, in ln g (relative gap) [-]:
/// where the margin jumps (a seat switching) there is no root to close on.
const COLLAPSE_GAP_TOLERANCE: f64 = 1e-9;
/// Iteration limit of the face-gap search of a collapsed ring.
const COLLAPSE_MAX_ITERATIONS: usize = 80;
/// How many times a failing sub-step may be halved (into at most 64 pieces).
const MAX_SPLITS: u32 = 6;

/// State of the gas model: the volume pressures and the top ring's lift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    /// Pressures of the volumes [Pa]: top land, top groove, second land, second
    /// groove, third land.
    pub p_pa: [f64; VOLUMES],
    /// The top ring's lift.
    pub lift: Lift,
    /// Gas gap between the top ring's face and the liner [m]: 0 unless the ring is
    /// collapsed ([`collapse`]).
    pub face_gap_m: f64,
    /// Rate of change of the pressures over the last sub-step [Pa/s]: only the
    /// start of the next sub-step's Newton iteration (p + dt dp/dt).
    pub dp_dt_pa_s: [f64; VOLUMES],
}

impl GasState {
    /// Every volume at pressure `p` [Pa], the ring on its lower flank.
    pub fn uniform(p: f64) -> Self {
        Self {
            p_pa: [p; VOLUMES],
            lift: Lift::default(),
            face_gap_m: 0.0,
            dp_dt_pa_s: [0.0; VOLUMES],
        }
    }

    /// Gas mass stored in the pack [kg].
    pub fn stored_mass(&self, pack: &RingPack) -> f64 {
        (0..VOLUMES).map(|k| pack.mass(k, self.p_pa[k])).sum()
    }
}

/// What the gas step needs from the rest of the cycle.
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    /// Cylinder pressure over the cycle.
    pub cylinder: &'a PressureTrace,
    /// Engine geometry (piston acceleration).
    pub geometry: &'a Geometry,
    /// Crank angular speed [rad/s].
    pub omega: f64,
    /// Crank angle at the start and the end of the step [deg].
    pub crank_deg: (f64, f64),
    /// Crankcase pressure [Pa].
    pub crankcase_pa: f64,
    /// Liner friction on the top ring per unit circumference, + toward the head
    /// [N/m].
    pub friction_n_per_m: f64,
    /// Viscosity of the oil in the groove flanks [Pa s].
    pub flank_oil_viscosity_pa_s: f64,
    /// Largest sub-step [deg of crank] (default [`MAX_SUBSTEP_DEG`]).
    pub max_substep_deg: f64,
    /// The face pressure of the collapse balance ([`collapse::FaceLoad`]).
    pub face_load: collapse::FaceLoad,
}

/// What one crank step of the gas model produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    /// Orifice flows at the end of the step, from the first to the second node of
    /// [`LINKS`] [kg/s].
    pub flows_kg_s: [f64; ORIFICES],
    /// Mass that entered from the cylinder over the step [kg] (net).
    pub mass_in_kg: f64,
    /// Mass that left into the crankcase over the step [kg] (net): past the
    /// lowest ring, and on a two-stroke liner through the scavenge ports.
    pub mass_out_kg: f64,
    /// The part of `mass_out_kg` that left through the scavenge ports [kg] (net).
    pub mass_ports_kg: f64,
    /// Throttling energy lost in the top ring's orifices over the step [J]
    /// (seed 000 eq 14, integrated).
    pub leakage_energy_j: f64,
    /// The ring left a flank or moved during the step.
    pub ring_moved: bool,
    /// Smallest force holding the seated ring on its flank during the step [N/m]
    /// (infinite if it was never seated).
    pub seated_margin_n_per_m: f64,
    /// Largest face gap of the collapsed ring during the step [m] (0: never
    /// collapsed).
    pub max_face_gap_m: f64,
    /// Newton iterations of the pressure solves, all sub-steps.
    pub newton_iterations: usize,
    /// Largest scaled residual of the pressure solves.
    pub max_residual: f64,
    /// Every sub-step converged (pressures and lift).
    pub converged: bool,
}

impl StepOutput {
    /// Nothing yet: the start of an accumulation.
    fn empty() -> Self {
        Self {
            flows_kg_s: [0.0; ORIFICES],
            mass_in_kg: 0.0,
            mass_out_kg: 0.0,
            mass_ports_kg: 0.0,
            leakage_energy_j: 0.0,
            ring_moved: false,
            seated_margin_n_per_m: f64::INFINITY,
            max_face_gap_m: 0.0,
            newton_iterations: 0,
            max_residual: 0.0,
            converged: true,
        }
    }

    /// Add the later interval `o` to this one.
    fn merge(&mut self, o: &StepOutput) {
        self.flows_kg_s = o.flows_kg_s;
        self.mass_in_kg += o.mass_in_kg;
        self.mass_out_kg += o.mass_out_kg;
        self.mass_ports_kg += o.mass_ports_kg;
        self.leakage_energy_j += o.leakage_energy_j;
        self.ring_moved |= o.ring_moved;
        self.seated_margin_n_per_m = self.seated_margin_n_per_m.min(o.seated_margin_n_per_m);
        self.max_face_gap_m = self.max_face_gap_m.max(o.max_face_gap_m);
        self.newton_iterations += o.newton_iterations;
        self.max_residual = self.max_residual.max(o.max_residual);
        self.converged &= o.converged;
    }
}

/// The sub-step solutions of one pass over a crank step, the Newton starts of the
/// next pass over the same step ([`GasStep::advance_warm`]).
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// Each sub-step's solution, in order.
    steps: Vec<Solution>,
    /// Where the current pass is in `steps`.
    cursor: usize,
}

/// The solution of one sub-step, as [`Trajectory`] keeps it.
#[derive(Debug, Clone, Copy)]
struct Solution {
    /// Start and end crank angle [deg].
    cranks: (f64, f64),
    /// Pressures [Pa].
    p: [f64; VOLUMES],
    /// Lift [m].
    z: f64,
    /// Face gap [m].
    g: f64,
}

impl Trajectory {
    /// Forget every pass (a new crank step).
    pub fn clear(&mut self) {
        self.steps.clear();
        self.cursor = 0;
    }

    /// The earlier pass's solution of the sub-step `cranks`, if it had that
    /// sub-step (the same crank angles, bit for bit).
    fn find(&self, cranks: (f64, f64)) -> Option<([f64; VOLUMES], f64, f64)> {
        self.steps[self.cursor.min(self.steps.len())..]
            .iter()
            .find(|e| e.cranks == cranks)
            .map(|e| (e.p, e.z, e.g))
    }

    /// Record the solution of the sub-step `cranks` of this pass.
    fn record(&mut self, cranks: (f64, f64), p: [f64; VOLUMES], z: f64, g: f64) {
        // Entries before the cursor belong to this pass; the ones after it are the
        // earlier pass's and stay as starts until overwritten.
        match self.steps[self.cursor.min(self.steps.len())..]
            .iter()
            .position(|e| e.cranks == cranks)
        {
            Some(i) => {
                let at = self.cursor + i;
                self.steps[at] = Solution { cranks, p, z, g };
                self.cursor = at + 1;
            }
            None => {
                let at = self.cursor.min(self.steps.len());
                self.steps.insert(at, Solution { cranks, p, z, g });
                self.cursor += 1;
            }
        }
    }
}

/// The gas model of one ring pack, stepped through the cycle.
#[derive(Debug, Clone)]
pub struct GasStep {
    pack: RingPack,
}

/// Result of one implicit pressure solve.
struct Solved {
    p: [f64; VOLUMES],
    /// The lift the flows were computed at [m].
    z: f64,
    flows: [f64; ORIFICES],
    iterations: usize,
    residual: f64,
    converged: bool,
}

impl GasStep {
    /// The model of `pack` (validated by the caller).
    pub fn new(pack: RingPack) -> Self {
        Self { pack }
    }

    /// The pack.
    pub fn pack(&self) -> &RingPack {
        &self.pack
    }

    /// Set the leakage area past the top ring's face of a ring that does not
    /// conform to its bore [m^2] (see [`super::pack::TopRingGroove`]).
    pub fn set_face_leak_area(&mut self, area_m2: f64) {
        self.pack.top.face_leak_area_m2 = area_m2;
    }

    /// Set the top ring's hot end gap [m] (positive: checked where the case is
    /// built), for a bore whose radius follows the liner temperature along the
    /// stroke.
    pub fn set_top_gap(&mut self, gap_m: f64) {
        self.pack.top.hot_gap_m = gap_m;
    }

    /// Advance `state` over one crank step.
    pub fn advance(&self, state: &mut GasState, input: &StepInput) -> StepOutput {
        self.advance_warm(state, input, &mut Trajectory::default())
    }

    /// Advance `state` over one crank step, each sub-step's Newton iteration started
    /// from the solution of the same sub-step in `trajectory` where it has one
    /// (an earlier pass over the same crank step with a slightly different
    /// friction: the film-gas coupling); `trajectory` then holds this pass. Only the
    /// start changes: the result is the same to the solver tolerances.
    pub fn advance_warm(
        &self,
        state: &mut GasState,
        input: &StepInput,
        trajectory: &mut Trajectory,
    ) -> StepOutput {
        trajectory.cursor = 0;
        let (c0, c1) = input.crank_deg;
        let fine = input.max_substep_deg;
        let coarse = COARSE_FACTOR * fine;
        let s = self.pack.top.side_clearance_m;
        let mut out = StepOutput::empty();
        // Sub-steps of `fine` degrees; while the ring sits on a flank with a margin
        // that a longer sub-step does not use up, `coarse` ones. A coarse sub-step
        // is tried on a copy and kept only if the ring stayed seated with its margin
        // positive at both ends and larger than half its change (so it cannot have
        // crossed zero in between); otherwise the interval is redone finely.
        let mut c = c0;
        let mut last_margin: f64 = 0.0;
        while c1 - c > 1e-12 * c1.abs().max(1.0) {
            let seated = state.lift.v_m_s == 0.0 && (state.lift.z_m <= 0.0 || state.lift.z_m >= s);
            if seated && state.face_gap_m == 0.0 && last_margin > 0.0 && last_margin.is_finite() {
                let to = if c1 - c <= coarse * (1.0 + 1e-9) {
                    c1
                } else {
                    c + coarse
                };
                let mut trial = *state;
                let mut o = StepOutput::empty();
                self.substep(
                    &mut trial,
                    (c, to),
                    (to - c).to_radians() / input.omega,
                    input,
                    &mut o,
                    0,
                    trajectory,
                );
                let m = o.seated_margin_n_per_m;
                if o.converged
                    && o.max_face_gap_m == 0.0
                    && !o.ring_moved
                    && m > 0.0
                    && m.is_finite()
                    && m > 0.5 * (m - last_margin).abs()
                {
                    out.merge(&o);
                    *state = trial;
                    last_margin = m;
                    c = to;
                    continue;
                }
            }
            let to = if c1 - c <= fine * (1.0 + 1e-9) {
                c1
            } else {
                c + fine
            };
            let mut o = StepOutput::empty();
            self.substep(
                state,
                (c, to),
                (to - c).to_radians() / input.omega,
                input,
                &mut o,
                0,
                trajectory,
            );
            last_margin = o.seated_margin_n_per_m;
            out.merge(&o);
            c = to;
        }
        out
    }

    /// One implicit sub-step from crank angle `cranks.0` to `cranks.1` (time `dt`),
    /// accumulated into `out`. A sub-step whose solve fails is cut in two (down to
    /// 1/2^[`MAX_SPLITS`] of it) before it is reported as not converged: a small
    /// step is the robust remedy for a fast transient (the implicit system is then
    /// dominated by its storage term).
    #[allow(clippy::too_many_arguments)]
    fn substep(
        &self,
        state: &mut GasState,
        cranks: (f64, f64),
        dt: f64,
        input: &StepInput,
        out: &mut StepOutput,
        depth: u32,
        trajectory: &mut Trajectory,
    ) {
        let pack = &self.pack;
        let m_ring = pack.top.mass_per_length_kg_m;
        let crank = cranks.1;
        let p_cyl = input.cylinder.at(crank);
        let a_p = input.geometry.piston_acceleration(crank, input.omega);
        let f_other = input.friction_n_per_m - m_ring * a_p - m_ring * GRAVITY;
        let old = *state;
        let earlier = trajectory.find(cranks);
        let guess: [f64; VOLUMES] = match earlier {
            Some((p, _, _)) => p,
            None => std::array::from_fn(|k| {
                let g = old.p_pa[k] + dt * old.dp_dt_pa_s[k];
                if g > 0.0 {
                    g
                } else {
                    old.p_pa[k]
                }
            }),
        };
        let ctx = Context {
            old: &old,
            guess: &guess,
            z_start: earlier.map(|e| e.1),
            f_other,
            eta: input.flank_oil_viscosity_pa_s,
            p_cyl,
            p_cc: input.crankcase_pa,
            // Only the ports' areas need the crown's position.
            crown_m: pack
                .ports
                .map_or(0.0, |_| input.geometry.distance_from_tdc_m(crank)),
            dt,
            face: input.face_load,
        };
        let g_start = earlier.map_or(old.face_gap_m, |e| e.2);
        let (attempt, face_gap, collapse_ok, iterations) = self.collapse_search(&ctx, g_start);
        let Attempt {
            solved: s,
            lift,
            seat,
            margin,
            fixed_point_ok,
            ..
        } = attempt;
        let fixed_point_ok = fixed_point_ok && collapse_ok;
        out.newton_iterations += iterations;
        // Only a failed pressure solve is helped by a shorter step.
        if !s.converged && depth < MAX_SPLITS {
            let mid = 0.5 * (cranks.0 + cranks.1);
            self.substep(
                state,
                (cranks.0, mid),
                0.5 * dt,
                input,
                out,
                depth + 1,
                trajectory,
            );
            self.substep(
                state,
                (mid, cranks.1),
                0.5 * dt,
                input,
                out,
                depth + 1,
                trajectory,
            );
            return;
        }
        out.converged &= s.converged && fixed_point_ok;
        out.max_residual = out.max_residual.max(s.residual);
        if seat == Seat::Moving || lift.z_m != old.lift.z_m {
            out.ring_moved = true;
        }
        out.seated_margin_n_per_m = out.seated_margin_n_per_m.min(margin);
        state.dp_dt_pa_s = std::array::from_fn(|k| (s.p[k] - old.p_pa[k]) / dt);
        state.p_pa = s.p;
        state.lift = lift;
        state.face_gap_m = face_gap;
        out.max_face_gap_m = out.max_face_gap_m.max(face_gap);
        trajectory.record(cranks, s.p, lift.z_m, face_gap);
        out.flows_kg_s = s.flows;
        out.mass_in_kg += dt * s.flows[FROM_CYLINDER];
        let ports: f64 = PORTS.iter().map(|&k| s.flows[k]).sum();
        out.mass_out_kg += dt * (s.flows[TO_CRANKCASE] + ports);
        out.mass_ports_kg += dt * ports;
        let t = pack.gas_temperature_k;
        for k in [TOP_GAP, TOP_UPPER_FLANK, TOP_LOWER_FLANK, TOP_FACE] {
            let (a, b) = LINKS[k];
            let pa = node_pressure(a, &s.p, p_cyl, input.crankcase_pa);
            let pb = node_pressure(b, &s.p, p_cyl, input.crankcase_pa);
            let m = s.flows[k];
            let (pu, pd) = if m >= 0.0 { (pa, pb) } else { (pb, pa) };
            out.leakage_energy_j += dt * leakage_power(&pack.gas, m.abs(), t, pu, pd);
        }
    }

    /// The sub-step at face gap `g`, with the top ring's radial collapse resolved:
    /// the face gap that closes the collapse balance ([`collapse`]) is found by a
    /// bracketed search on ln g (the margin rises with the gap: the face flow
    /// raises the second land and lowers the top land), each trial a full
    /// [`Self::attempt`]. Returns the attempt at the gap found, the gap, whether
    /// the search converged, and the Newton iterations.
    fn collapse_search(&self, ctx: &Context, g_start: f64) -> (Attempt, f64, bool, usize) {
        let pack = &self.pack;
        let g_max = pack.top.back_depth_m;
        let mut iterations = 0;
        let mut eval = |g: f64| {
            let a = self.attempt(ctx, g);
            iterations += a.iterations;
            let m = collapse::margin(pack, &a.solved.p, ctx.face);
            let tol = collapse::MARGIN_TOLERANCE * a.solved.p[0].max(a.solved.p[2]);
            (a, m, tol)
        };
        // Attached (the common case): one attempt.
        let g0 = if g_start > 0.0 {
            g_start.clamp(collapse::MIN_FACE_GAP_M, g_max)
        } else {
            0.0
        };
        let (a, m, tol) = eval(g0);
        if !a.solved.converged || m.abs() <= tol || (g0 == 0.0 && m >= 0.0) {
            let ok = a.solved.converged;
            return (a, g0, ok, iterations);
        }
        // Bracket the root in y = ln g: (y_lo, m_lo < 0) and (y_hi, m_hi > 0).
        let y_min = collapse::MIN_FACE_GAP_M.ln();
        let y_max = g_max.ln();
        let mut hi: Option<(f64, f64)> = None;
        let mut best = (a, g0, m, tol);
        let mut lo = if m < 0.0 {
            (if g0 > 0.0 { g0.ln() } else { y_min }, m)
        } else {
            hi = Some((g0.ln(), m));
            // Re-attached?
            let (a0, m0, tol0) = eval(0.0);
            if !a0.solved.converged || m0 >= -tol0 {
                let ok = a0.solved.converged;
                return (a0, 0.0, ok, iterations);
            }
            best = (a0, 0.0, m0, tol0);
            (y_min, m0)
        };
        // Widen upward until the margin turns positive or the ring is at the
        // groove root.
        while hi.is_none() {
            let (y_lo, _) = lo;
            if y_lo >= y_max {
                // At the groove root: collapsed as far as it goes.
                let (a, g, _, _) = best;
                let ok = a.solved.converged;
                return (a, g, ok, iterations);
            }
            let y = (y_lo.max(y_min) + 10.0f64.ln()).min(y_max);
            let (a, m, tol) = eval(y.exp());
            if !a.solved.converged {
                return (a, y.exp(), false, iterations);
            }
            if m.abs() <= tol {
                return (a, y.exp(), true, iterations);
            }
            if m < 0.0 {
                lo = (y, m);
                best = (a, y.exp(), m, tol);
            } else {
                hi = Some((y, m));
                best = (a, y.exp(), m, tol);
            }
        }
        // Illinois regula falsi on [y_lo, y_hi].
        let ((mut ya, mut fa), (mut yb, mut fb)) = (lo, hi.expect("bracketed"));
        let mut side = 0i32;
        for it in 0..COLLAPSE_MAX_ITERATIONS {
            // Every third trial a bisection: the margin can jump where the ring's
            // seat on a flank switches, and regula falsi alone then crawls.
            let mut y = (ya * fb - yb * fa) / (fb - fa);
            if it % 3 == 2 || !(y > ya.min(yb) && y < ya.max(yb)) {
                y = 0.5 * (ya + yb);
            }
            let (a, m, tol) = eval(y.exp());
            if !a.solved.converged {
                return (a, y.exp(), false, iterations);
            }
            if m.abs() <= tol || (yb - ya).abs() <= COLLAPSE_GAP_TOLERANCE {
                return (a, y.exp(), true, iterations);
            }
            if m < 0.0 {
                ya = y;
                fa = m;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                yb = y;
                fb = m;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            best = (a, y.exp(), m, tol);
        }
        let (a, g, _, _) = best;
        (a, g, false, iterations)
    }

    /// The sub-step at face gap `g`: pressures and lift. A ring in free flight has
    /// a lift affine in the gas force over the sub-step, so pressures and lift are
    /// one Newton solve, which the lift step then confirms (the ring stayed
    /// between the flanks); otherwise, and when that fails, the fixed point of
    /// [`Self::lift_fixed_point`].
    fn attempt(&self, ctx: &Context, g: f64) -> Attempt {
        let pack = &self.pack;
        let old = ctx.old;
        let tol = LIFT_TOLERANCE * pack.top.side_clearance_m;
        let mut iterations = 0;
        if let Some((z0, dz_df)) =
            ring_lift::free_flight(pack, old.lift, ctx.f_other, ctx.eta, ctx.dt)
        {
            let s = self.solve_pressures(ctx, LiftAt::Free { z0, dz_df }, g);
            iterations += s.iterations;
            if s.converged {
                let f_ext = gas_force(pack, s.p[0], s.p[2]) + ctx.f_other;
                let (l, st, mg) = ring_lift::step(pack, old.lift, f_ext, ctx.eta, ctx.dt);
                if st == Seat::Moving && (l.z_m - s.z).abs() <= tol {
                    return Attempt {
                        solved: s,
                        lift: l,
                        seat: st,
                        margin: mg,
                        fixed_point_ok: true,
                        iterations,
                    };
                }
            }
        }
        let mut a = self.lift_fixed_point(ctx, g);
        a.iterations += iterations;
        a
    }

    /// The lift and the pressures of one sub-step to a common fixed point:
    /// substitution first; once the iterates have bracketed it (the lift computed
    /// from a guess above and below the guess), bisection. The map can be
    /// discontinuous where the ring is about to leave a flank (sitting, it feels the
    /// contact; lifted by a hair, it feels the opened flank's pressure), and
    /// bisection then closes on the lift where it switches: the ring hovers at the
    /// edge.
    fn lift_fixed_point(&self, ctx: &Context, g: f64) -> Attempt {
        let pack = &self.pack;
        let old = ctx.old;
        let dt = ctx.dt;
        // Start the lift where an earlier pass ended, or where its velocity
        // carries it.
        let mut z_guess = ctx
            .z_start
            .unwrap_or(old.lift.z_m + dt * old.lift.v_m_s)
            .clamp(0.0, pack.top.side_clearance_m);
        let mut solved = None;
        let mut lift = old.lift;
        let mut seat = Seat::Lower;
        let mut margin = f64::INFINITY;
        let mut fixed_point_ok = false;
        let mut iterations = 0;
        let tol = LIFT_TOLERANCE * pack.top.side_clearance_m;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for it in 0..LIFT_MAX_ITERATIONS {
            let s = self.solve_pressures(ctx, LiftAt::Fixed(z_guess), g);
            let f_ext = gas_force(pack, s.p[0], s.p[2]) + ctx.f_other;
            let (l, st, mg) = ring_lift::step(pack, old.lift, f_ext, ctx.eta, dt);
            iterations += s.iterations;
            let ok = s.converged;
            let gap = l.z_m - z_guess;
            lift = l;
            seat = st;
            margin = mg;
            solved = Some(s);
            if !ok {
                break;
            }
            if gap.abs() <= tol {
                fixed_point_ok = true;
                break;
            }
            if gap > 0.0 {
                lo = lo.max(z_guess);
            } else {
                hi = hi.min(z_guess);
            }
            if hi - lo <= tol {
                fixed_point_ok = true;
                break;
            }
            z_guess = if it >= 4 && lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                l.z_m
            };
        }
        Attempt {
            solved: solved.expect("at least one iteration"),
            lift,
            seat,
            margin,
            fixed_point_ok,
            iterations,
        }
    }

    /// Backward-Euler step of the pressures from `p_old` over `dt` at the lift
    /// `lift` (fixed, or the free-flight lift that follows the gas force), with the
    /// boundary pressures at the end of the step, Newton started at
    /// `start`. Newton's method with a
    /// backtracking line search on the scaled residual (an orifice law is nearly
    /// a square root of the pressure difference: a full Newton step from far away
    /// overshoots), pressures kept positive.
    fn solve_pressures(&self, ctx: &Context, lift: LiftAt, face_gap: f64) -> Solved {
        let orifices = match lift {
            LiftAt::Fixed(z) => self.pack.orifices(z, face_gap, ctx.crown_m),
            LiftAt::Free { z0, .. } => self.pack.orifices(z0, face_gap, ctx.crown_m),
        };
        let bnd = Boundaries {
            orifices,
            lift,
            face_gap,
            crown_m: ctx.crown_m,
            p_old: &ctx.old.p_pa,
            p_cyl: ctx.p_cyl,
            p_cc: ctx.p_cc,
            dt: ctx.dt,
        };
        let mut p = *ctx.guess;
        let mut ev = self.residual(&bnd, &p);
        let mut iterations = 0;
        let mut converged = false;
        for it in 0..=PRESSURE_MAX_ITERATIONS {
            iterations = it;
            if ev.max_scaled <= ev.tolerance {
                converged = true;
                break;
            }
            if it == PRESSURE_MAX_ITERATIONS {
                break;
            }
            let Some(dp) = ev.jac.lu().solve(&(-ev.r)) else {
                break;
            };
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..40 {
                let trial: [f64; VOLUMES] = std::array::from_fn(|k| p[k] + alpha * dp[k]);
                if trial.iter().all(|v| *v > 0.0) {
                    let e = self.residual(&bnd, &trial);
                    // Merit measured on the current iterate's scales.
                    let m: f64 = (0..VOLUMES)
                        .map(|k| (e.r[k] / ev.scale[k].max(f64::MIN_POSITIVE)).powi(2))
                        .sum();
                    if m <= (1.0 - 1e-4 * alpha) * ev.merit || e.max_scaled <= e.tolerance {
                        accepted = Some((trial, e));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            let Some((trial, e)) = accepted else {
                break;
            };
            p = trial;
            ev = e;
        }
        Solved {
            p,
            z: ev.z,
            flows: ev.flows,
            iterations,
            residual: ev.max_scaled,
            converged,
        }
    }

    /// Residual R_k = cap_k (p_k - p_old_k)/dt - (in - out)_k of the implicit step,
    /// its Jacobian and scales, at pressures `p`.
    fn residual(&self, b: &Boundaries, p: &[f64; VOLUMES]) -> Evaluation {
        let pack = &self.pack;
        let t = pack.gas_temperature_k;
        let mut r = SVector::<f64, VOLUMES>::zeros();
        let mut jac = SMatrix::<f64, VOLUMES, VOLUMES>::zeros();
        let mut scale = [0.0; VOLUMES];
        let mut floor = [0.0; VOLUMES];
        let mut flows = [0.0; ORIFICES];
        // In free flight the flank areas follow the lift z(p) = z0 + dz/dF F_gas(p).
        let (z, free) = match b.lift {
            LiftAt::Fixed(z) => (z, None),
            LiftAt::Free { z0, dz_df } => (z0 + dz_df * gas_force(pack, p[0], p[2]), Some(dz_df)),
        };
        let free_orifices;
        let orifices = match free {
            None => &b.orifices,
            Some(_) => {
                free_orifices = pack.orifices(z, b.face_gap, b.crown_m);
                &free_orifices
            }
        };
        // dz/dp of the top land and the second land (F_gas is linear in them).
        let dz_dp = free.map(|k| {
            let per_pa = gas_force(pack, 0.0, 1.0);
            (-k * per_pa, k * per_pa)
        });
        let (slope_up, slope_low) = pack.top_flank_gap_slopes(z);
        let flank = pack.top_flank_length_m();
        for k in 0..VOLUMES {
            let cap = pack.volumes_m3[k] / (pack.gas.gas_constant() * t);
            r[k] = cap * (p[k] - b.p_old[k]) / b.dt;
            jac[(k, k)] = cap / b.dt;
            scale[k] = cap * p[k].abs().max(b.p_old[k].abs()) / b.dt;
        }
        for (i, (na, nb)) in LINKS.iter().enumerate() {
            if orifices[i].area_m2 == 0.0 {
                // The face of a ring that is not collapsed: no flow.
                continue;
            }
            let pa = node_pressure(*na, p, b.p_cyl, b.p_cc);
            let pb = node_pressure(*nb, p, b.p_cyl, b.p_cc);
            let f = mass_flow(orifices[i], &pack.gas, t, pa, pb);
            flows[i] = f.m_dot;
            // The flow is proportional to its area: d m / d z = (m / A) dA/dz.
            let dm_dz = match (dz_dp, i) {
                (Some(_), TOP_UPPER_FLANK) => f.m_dot / orifices[i].area_m2 * flank * slope_up,
                (Some(_), TOP_LOWER_FLANK) => f.m_dot / orifices[i].area_m2 * flank * slope_low,
                _ => 0.0,
            };
            if let (Some((d1, d3)), true) = (dz_dp, dm_dz != 0.0) {
                for (col, d) in [(0, d1), (2, d3)] {
                    if let Node::Volume(ka) = *na {
                        jac[(ka, col)] += dm_dz * d;
                    }
                    if let Node::Volume(kb) = *nb {
                        jac[(kb, col)] -= dm_dz * d;
                    }
                }
            }
            // What one rounding of each end pressure does to this flow.
            let ulp_flow = f64::EPSILON * (f.d_pa.abs() * pa + f.d_pb.abs() * pb);
            // The flow leaves a and enters b.
            if let Node::Volume(ka) = *na {
                r[ka] += f.m_dot;
                scale[ka] += f.m_dot.abs();
                floor[ka] += ulp_flow;
                jac[(ka, ka)] += f.d_pa;
                if let Node::Volume(kb) = *nb {
                    jac[(ka, kb)] += f.d_pb;
                }
            }
            if let Node::Volume(kb) = *nb {
                r[kb] -= f.m_dot;
                scale[kb] += f.m_dot.abs();
                floor[kb] += ulp_flow;
                jac[(kb, kb)] -= f.d_pb;
                if let Node::Volume(ka) = *na {
                    jac[(kb, ka)] -= f.d_pa;
                }
            }
        }
        let mut merit = 0.0;
        let mut max_scaled: f64 = 0.0;
        let mut max_floor: f64 = 0.0;
        for k in 0..VOLUMES {
            let sc = scale[k].max(f64::MIN_POSITIVE);
            let x = r[k] / sc;
            merit += x * x;
            max_scaled = max_scaled.max(x.abs());
            max_floor = max_floor.max(floor[k] / sc);
        }
        Evaluation {
            r,
            jac,
            z,
            scale,
            flows,
            merit,
            max_scaled,
            tolerance: PRESSURE_TOLERANCE.max(16.0 * max_floor),
        }
    }
}

/// The fixed data of one sub-step.
struct Context<'a> {
    /// The state at the start of the sub-step.
    old: &'a GasState,
    /// Newton start of the pressures.
    guess: &'a [f64; VOLUMES],
    /// Start of the lift fixed point (an earlier pass's lift).
    z_start: Option<f64>,
    /// Friction, inertia and weight on the ring [N/m].
    f_other: f64,
    /// Flank oil viscosity [Pa s].
    eta: f64,
    /// Cylinder and crankcase pressures at the end of the sub-step [Pa].
    p_cyl: f64,
    p_cc: f64,
    /// The crown's distance below TDC at the end of the sub-step [m].
    crown_m: f64,
    /// Sub-step [s].
    dt: f64,
    /// The face pressure of the collapse balance.
    face: collapse::FaceLoad,
}

/// One solve of a sub-step at a given face gap.
struct Attempt {
    solved: Solved,
    lift: Lift,
    seat: Seat,
    /// Force holding a seated ring on its flank [N/m].
    margin: f64,
    /// Lift and pressures agree.
    fixed_point_ok: bool,
    iterations: usize,
}

/// Where the top ring is during one implicit pressure solve.
#[derive(Debug, Clone, Copy)]
enum LiftAt {
    /// At a given lift [m].
    Fixed(f64),
    /// In free flight: z = z0 + dz_df F_gas(p) ([`ring_lift::free_flight`]).
    Free { z0: f64, dz_df: f64 },
}

/// The fixed data of one implicit pressure solve.
struct Boundaries<'a> {
    /// The orifices at the fixed lift (at z0 in free flight, where they are
    /// recomputed at every evaluation).
    orifices: [super::orifice::Orifice; ORIFICES],
    lift: LiftAt,
    /// Face gap of the collapsed ring [m].
    face_gap: f64,
    /// The crown's distance below TDC [m] (the port areas).
    crown_m: f64,
    p_old: &'a [f64; VOLUMES],
    p_cyl: f64,
    p_cc: f64,
    dt: f64,
}

/// Residual, Jacobian and scales at one set of pressures.
struct Evaluation {
    r: SVector<f64, VOLUMES>,
    jac: SMatrix<f64, VOLUMES, VOLUMES>,
    /// The lift of this evaluation [m].
    z: f64,
    scale: [f64; VOLUMES],
    flows: [f64; ORIFICES],
    merit: f64,
    max_scaled: f64,
    /// The tolerance this evaluation can be held to: [`PRESSURE_TOLERANCE`], or 16
    /// times the round-off floor of the flow sums when that is larger (a pressure
    /// difference of 50 Pa between two volumes at 30 bar is known to ~1e-11 of
    /// itself).
    tolerance: f64,
}

/// Pressure at a node [Pa].
fn node_pressure(n: Node, p: &[f64; VOLUMES], p_cyl: f64, p_cc: f64) -> f64 {
    match n {
        Node::Cylinder => p_cyl,
        Node::Volume(k) => p[k],
        Node::Crankcase => p_cc,
    }
}

#[cfg(test)]
mod tests {
    use super::super::orifice::mass_flow;
    use super::super::pack::tests::test_pack;
    use super::*;
    use crate::engine::Strokes;

    fn geometry() -> Geometry {
        Geometry::new(0.08904, 0.03975, 0.1381, 10.5, Strokes::Four).unwrap()
    }

    fn constant_trace(p: f64) -> PressureTrace {
        PressureTrace::new(vec![0.0, 240.0, 480.0], vec![p, p, p], 720.0).unwrap()
    }

    /// March with constant boundary pressures until steady; friction chosen to hold
    /// the ring on its lower flank.
    fn steady(pack: RingPack, p_cyl: f64, p_cc: f64) -> (GasState, StepOutput) {
        steady_with_friction(pack, p_cyl, p_cc, -1e6)
    }

    /// As [`steady`], with the friction on the ring `friction` [N/m].
    /// Sub-step of these tests' marches: what they check (steady states, mass
    /// conservation) does not depend on it, only the pace of the march.
    const TEST_SUBSTEP_DEG: f64 = 0.25;

    fn steady_with_friction(
        pack: RingPack,
        p_cyl: f64,
        p_cc: f64,
        friction: f64,
    ) -> (GasState, StepOutput) {
        let g = geometry();
        let trace = constant_trace(p_cyl);
        let model = GasStep::new(pack);
        let mut st = GasState::uniform(p_cc);
        let mut out = None;
        for k in 0..2000 {
            let c0 = k as f64;
            let input = StepInput {
                cylinder: &trace,
                geometry: &g,
                omega: 1e-3, // slow crank: long steps, a steady state
                crank_deg: (c0, c0 + 1.0),
                crankcase_pa: p_cc,
                friction_n_per_m: friction,
                flank_oil_viscosity_pa_s: 0.01,
                max_substep_deg: TEST_SUBSTEP_DEG,
                face_load: super::collapse::FaceLoad::LINEAR,
            };
            out = Some(model.advance(&mut st, &input));
        }
        (st, out.unwrap())
    }

    #[test]
    fn steady_chain_matches_the_orifice_equations() {
        // At steady state every series path carries one flow: cylinder -> V1, and
        // V5 -> crankcase, equal; and each orifice's flow is the closed form at the
        // converged pressures.
        let pack = test_pack();
        let (st, out) = steady(pack, 30e5, 1e5);
        let f = out.flows_kg_s;
        assert!(out.converged);
        assert!(
            (f[FROM_CYLINDER] / f[TO_CRANKCASE] - 1.0).abs() < 1e-7,
            "{f:?}"
        );
        // Node balances.
        assert!(((f[0] - f[1] - f[2]) / f[0]).abs() < 1e-7);
        assert!(((f[2] - f[3]) / f[0]).abs() < 1e-7);
        assert!(((f[1] + f[3] - f[4] - f[5]) / f[0]).abs() < 1e-7);
        // Held on the lower flank, the groove is at the top land's pressure and the
        // ring is not collapsed.
        assert_eq!(st.face_gap_m, 0.0);
        assert!(super::collapse::margin(&pack, &st.p_pa, super::collapse::FaceLoad::LINEAR) > 0.0);
        // Pressures fall along the chain.
        assert!(st.p_pa[0] < 30e5 && st.p_pa[0] > st.p_pa[2] && st.p_pa[2] > st.p_pa[4]);
        assert!(st.p_pa[4] > 1e5);
        // The choked flows are the closed form at the upstream pressure.
        let t = pack.gas_temperature_k;
        let o = pack.orifices(0.0, 0.0, 0.0);
        let direct = mass_flow(o[TOP_GAP], &pack.gas, t, st.p_pa[0], st.p_pa[2]).m_dot;
        assert!((direct / f[TOP_GAP] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_ring_held_on_its_upper_flank_collapses_until_the_face_balances() {
        // On the upper flank the groove sees the second land; with 30 bar above and
        // p_e = 0.5 bar the face gas pushes the ring off the liner. At steady state
        // the face gap has opened just enough for the drop across the face to be
        // 2 p_e (margin zero), and the flows still balance at every node.
        let mut pack = test_pack();
        pack.top.elastic_pressure_pa = 0.5e5;
        let (st, out) = steady_with_friction(pack, 30e5, 1e5, 1e6);
        assert!(out.converged);
        assert_eq!(st.lift.z_m, pack.top.side_clearance_m);
        assert!(st.face_gap_m > 0.0 && st.face_gap_m < pack.top.back_depth_m);
        let m = super::collapse::margin(&pack, &st.p_pa, super::collapse::FaceLoad::LINEAR);
        assert!(m.abs() <= 1e-7 * st.p_pa[0], "margin {m} Pa");
        assert!((st.p_pa[0] - st.p_pa[2] - 2.0 * 0.5e5).abs() < 0.02 * 0.5e5);
        let f = out.flows_kg_s;
        assert!(f[TOP_FACE] > 0.0);
        assert!(((f[0] - f[TOP_GAP] - f[TOP_UPPER_FLANK] - f[TOP_FACE]) / f[0]).abs() < 1e-7);
        assert!((f[FROM_CYLINDER] / f[TO_CRANKCASE] - 1.0).abs() < 1e-7);
        // The same pack with the ring's own tension higher than the drop needs
        // stays on the liner.
        pack.top.elastic_pressure_pa = 20e5;
        let (st, _) = steady_with_friction(pack, 30e5, 1e5, 1e6);
        assert_eq!(st.face_gap_m, 0.0);
    }

    #[test]
    fn two_orifices_in_series_against_the_scalar_solution() {
        // A pack whose only path is cylinder -> V1 -> (top gap) -> V3 -> ... with the
        // other orifices made negligible is not a clean closed form; instead solve
        // one volume between two orifices directly: m(p0, p) = m(p, p2), by
        // bisection on p, and compare with the network's V1 at steady state when the
        // downstream chain is wide open.
        let mut pack = test_pack();
        pack.land_clearance_m = [0.01e-3, 5e-3, 5e-3]; // narrow top land, wide rest
        pack.top.hot_gap_m = 0.2e-3;
        pack.second_gap_m = 20e-3;
        pack.oil_gap_m = 20e-3;
        pack.top.side_clearance_m = 40e-6;
        // A seated lower flank of 1 um: with 0.05 um against the 20 mm gaps here,
        // the conductances differ by 1e7 and the steady march converges too slowly
        // for a unit test.
        pack.seated_gap_m = 1e-6;
        let (st, out) = steady(pack, 20e5, 1e5);
        assert!(out.converged);
        // The flow from the cylinder equals the flow out of V1 (gap + upper flank).
        let f = out.flows_kg_s;
        assert!(((f[0] - f[1] - f[2]) / f[0]).abs() < 1e-7);
        // Scalar check: with V1's outflow orifices at the network's downstream
        // pressures, the V1 pressure solving m_in(p) = m_out(p) by bisection equals
        // the network's.
        let t = pack.gas_temperature_k;
        let o = pack.orifices(0.0, 0.0, 0.0);
        let g = &pack.gas;
        let net = |p: f64| {
            mass_flow(o[0], g, t, 20e5, p).m_dot
                - mass_flow(o[1], g, t, p, st.p_pa[2]).m_dot
                - mass_flow(o[2], g, t, p, st.p_pa[1]).m_dot
        };
        let (mut lo, mut hi) = (st.p_pa[2], 20e5);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if net(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert!(
            (st.p_pa[0] / lo - 1.0).abs() < 1e-7,
            "{} vs {lo}",
            st.p_pa[0]
        );
    }

    #[test]
    fn gas_mass_is_conserved_step_by_step() {
        let pack = test_pack();
        let g = geometry();
        // A real pressure swing: 1 bar to 60 bar and back.
        let trace = PressureTrace::new(
            vec![0.0, 20.0, 100.0, 300.0, 600.0, 700.0],
            vec![60.0e5, 40.0e5, 8.0e5, 1.0e5, 1.0e5, 20.0e5],
            720.0,
        )
        .unwrap();
        let model = GasStep::new(pack);
        let mut st = GasState::uniform(1e5);
        let m0 = st.stored_mass(&pack);
        let (mut min, mut mout) = (0.0, 0.0);
        let mut moved = false;
        for k in 0..720 {
            let input = StepInput {
                cylinder: &trace,
                geometry: &g,
                omega: 314.159,
                crank_deg: (k as f64, k as f64 + 1.0),
                crankcase_pa: 1e5,
                friction_n_per_m: 0.0,
                flank_oil_viscosity_pa_s: 0.005,
                max_substep_deg: TEST_SUBSTEP_DEG,
                face_load: super::collapse::FaceLoad::LINEAR,
            };
            let o = model.advance(&mut st, &input);
            assert!(o.converged, "step {k}");
            min += o.mass_in_kg;
            mout += o.mass_out_kg;
            moved |= o.ring_moved;
        }
        let m1 = st.stored_mass(&pack);
        let rel = (min - mout - (m1 - m0)).abs() / min.abs().max(mout.abs());
        // The Newton tolerance (1e-12 per volume and sub-step) bounds it.
        assert!(rel < 1e-8, "{rel}");
        assert!(min > 0.0 && mout > 0.0);
        // With these pressures and the inertia at 3000 rpm the ring leaves its flank.
        assert!(moved);
    }
}
