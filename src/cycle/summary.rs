//! Cycle integrals and diagnostics (docs/model.md §9).
//!
//! * Friction work per cycle W_f = sum_k |F V_p|_k w_k over the periodic cycle,
//!   w_k the trapezoid weights of the crank grid (half the time from the previous
//!   node to the next) [J].
//! * Mean friction power W_f / T_cycle [W].
//! * FMEP = W_f / V_s, the ring's friction work per cycle over one cylinder's swept
//!   volume [Pa].
//! * Boundary share: boundary friction work over viscous plus boundary friction
//!   work, each taken as sum |F_part V_p| dt.

use super::{CrankGrid, StepRecord};
use crate::model::Case;

/// Cycle integrals (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CycleSummary {
    /// Friction mean effective pressure [Pa].
    pub fmep_pa: f64,
    /// Mean friction power [W].
    pub friction_power_w: f64,
    /// Friction work per cycle [J].
    pub friction_work_j: f64,
    /// Smallest minimum film of the cycle [m] and where [deg].
    pub min_film_m: f64,
    /// Crank angle of the smallest film [deg].
    pub min_film_crank_deg: f64,
    /// Smallest film ratio h_m / sigma [-].
    pub min_lambda: f64,
    /// Largest asperity pressure [Pa].
    pub max_asperity_pressure_pa: f64,
    /// Boundary share of the friction work [-].
    pub boundary_friction_share: f64,
    /// Largest friction force magnitude [N] and where [deg].
    pub peak_friction_n: f64,
    /// Crank angle of the largest friction force [deg].
    pub peak_friction_crank_deg: f64,
    /// Mean of the minimum film at the mid-stroke crank angles (90, 270, 450, 630
    /// for four strokes; 90 and 270 for two) [m].
    pub mid_stroke_film_m: f64,
    /// Largest film pressure [Pa].
    pub max_film_pressure_pa: f64,
    /// The gas-flow results (coupled gas model only).
    pub gas: Option<GasSummary>,
}

/// Cycle integrals of the ring-pack gas flow (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GasSummary {
    /// Net gas mass into the crankcase per cycle [kg] (the blow-by; over a periodic
    /// cycle, also the net mass that leaves the cylinder): past the lowest ring,
    /// and on a two-stroke liner through the scavenge ports.
    pub blowby_kg_per_cycle: f64,
    /// The part of the blow-by vented through the scavenge ports [kg per cycle]
    /// (`None`: no ports).
    pub port_outflow_kg_per_cycle: Option<f64>,
    /// Mean blow-by mass flow [kg/s].
    pub blowby_kg_s: f64,
    /// Cycle mean of the throttling power lost at the top ring [W] (seed 000 eq 14).
    pub gas_leakage_power_w: f64,
    /// Largest lift of the top ring off its lower flank [m].
    pub max_ring_lift_m: f64,
    /// Share of the cycle (by time) the top ring spends off its lower flank [-].
    pub ring_lifted_share: f64,
    /// Share of the cycle (by time) the top ring spends radially collapsed, its
    /// face off the liner ([`crate::gas::collapse`]) [-].
    pub ring_collapsed_share: f64,
    /// Largest gas gap between the collapsed ring's face and the liner [m].
    pub max_collapse_gap_m: f64,
}

/// Convergence and accuracy figures of a cycle run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Diagnostics {
    /// Every step converged and the cycle is periodic.
    pub converged: bool,
    /// Cycles computed.
    pub cycles: usize,
    /// Relative change of the film trace and FMEP over the last cycle.
    pub periodicity_residual: f64,
    /// Crank step at the dead centres [deg] (the smallest step of the grid).
    pub crank_step_deg: f64,
    /// Crank step at mid-stroke [deg] (the largest step of the grid).
    pub max_crank_step_deg: f64,
    /// Steps per cycle.
    pub steps_per_cycle: usize,
    /// Steps of the last cycle that did not converge.
    pub failed_steps: usize,
    /// Steps of the last cycle that needed the bracketed fallback.
    pub fallback_steps: usize,
    /// Largest film mass-balance residual of the last cycle (relative).
    pub max_mass_balance_residual: f64,
    /// Largest load-balance residual of the last cycle (relative).
    pub max_load_residual: f64,
    /// Newton iterations over all cycles.
    pub newton_iterations: usize,
    /// Gas mass balance of the last cycle: |in - out - change stored| over the
    /// larger flow (coupled gas model only).
    pub gas_mass_balance_residual: Option<f64>,
    /// Steps of the last cycle whose gas step did not converge.
    pub gas_failed_steps: usize,
    /// Most film-gas coupling iterations of a step (last cycle).
    pub max_coupling_iterations: usize,
    /// Largest coupling residual of a step's last iteration (the relative friction
    /// change, or the relative pressure change where the film was not re-solved).
    pub max_coupling_residual: f64,
    /// Mean Newton iterations per step over all cycles.
    pub mean_newton_iterations_per_step: f64,
    /// 1: the last cycle repeats the one before it (periodic); m > 1: the march
    /// settled into an orbit of m cycles (the last two cycles repeat the ones m
    /// cycles before them, and the last does not repeat the one before it); 0:
    /// neither within `max_cycles`.
    pub orbit_cycles: usize,
    /// Steps of the last cycle whose friction aided the ring's motion instead of
    /// resisting it (F V_p > [`AIDING_POWER_SHARE`] of the mean friction power).
    pub friction_aiding_steps: usize,
    /// Friction work done with the motion at those steps, over the cycle's
    /// friction work [-].
    pub friction_aiding_work_share: f64,
    /// Friction work at steps that failed or needed the bracketed fallback, over
    /// the cycle's friction work [-].
    pub failed_work_share: f64,
    /// The figures can be used as values: every step converged (film and gas),
    /// its film balances its mass (to [`VALID_MASS_BALANCE_RESIDUAL`], with the
    /// mass-conserving cavitation conditions `jfo` and `open`), friction
    /// never aided the motion, and the cycle is periodic or a reported orbit. A
    /// result that is not valid is an artefact of the solve, not an answer:
    /// `optim` counts it as a failed evaluation.
    pub valid: bool,
    /// With a given oil supply: the oil on the liner over the last cycle.
    pub liner_oil: Option<LinerOilBalance>,
    /// Steps of the last cycle at which a face of a ring below the top ring did
    /// not converge (also counted against `valid` and `converged`).
    pub pack_failed_steps: usize,
    /// Largest film mass-balance residual of those faces (relative).
    pub pack_max_mass_balance_residual: f64,
}

/// The oil the ring met, took and left over the last cycle
/// ([`super::liner_oil`]), per unit circumference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinerOilBalance {
    /// Laid on the liner by the downstrokes [kg/m].
    pub laid_kg_per_m: f64,
    /// Met by the ring: the rings' supply on the downstrokes and its own oil on
    /// the upstrokes [kg/m].
    pub met_kg_per_m: f64,
    /// Taken into the film [kg/m].
    pub taken_kg_per_m: f64,
    /// Let out of the film's trailing edge [kg/m].
    pub left_kg_per_m: f64,
    /// Pushed ahead of the ring to TDC, onto the top land [kg/m].
    pub to_top_land_kg_per_m: f64,
    /// Passed to the rings below (left on upstrokes, pushed to BDC) [kg/m].
    pub to_rings_below_kg_per_m: f64,
    /// |laid - met on the liner - evaporated - change of the liner's oil| /
    /// laid: the liner conserves the oil laid on it [-].
    pub liner_residual: f64,
    /// |taken - left| / taken: over a periodic cycle the film gives back what it
    /// takes, to its time discretisation [-].
    pub ring_residual: f64,
}

/// The liner's oil ledger of the cycle `liner` has just marched: what the
/// downstrokes laid on the liner against what the upstrokes met there, with the
/// change of what the cells hold over the cycle from `held_at_start` [kg/m].
pub fn liner_balance(liner: &super::liner_oil::LinerOil, held_at_start: f64) -> LinerOilBalance {
    let c = &liner.cycle;
    let held = liner.on_cells() - held_at_start;
    LinerOilBalance {
        laid_kg_per_m: c.laid,
        met_kg_per_m: c.met_cells + c.met_supply,
        taken_kg_per_m: c.taken,
        left_kg_per_m: c.left,
        to_top_land_kg_per_m: c.to_top_land,
        to_rings_below_kg_per_m: c.to_rings_below,
        liner_residual: (c.laid - c.met_cells - c.evaporated - held).abs()
            / c.laid.abs().max(1e-300),
        ring_residual: (c.taken - c.left).abs() / c.taken.abs().max(1e-300),
    }
}

/// Largest film mass-balance residual of a step (relative) of a valid result:
/// a converged film balances to about 1e-10 (docs/validation.md, appendix).
pub const VALID_MASS_BALANCE_RESIDUAL: f64 = 1e-6;

/// Friction power with the ring's motion, relative to the cycle's mean friction
/// power, above which a step counts as one whose friction aids the motion [-]
/// (near the dead centres both factors vanish, and the product's sign is noise).
pub const AIDING_POWER_SHARE: f64 = 1e-6;

/// Friction work per cycle [J].
pub fn friction_work(steps: &[StepRecord], grid: &CrankGrid) -> f64 {
    steps
        .iter()
        .zip(&grid.weight_s)
        .map(|(r, w)| r.friction_power_w * w)
        .sum::<f64>()
}

/// The share of the cycle's time spent at steps where `at` holds: 0 or 1
/// exactly where it holds at no step or at every step, else the trapezoid
/// weights of those steps over the period. That lies in [0, 1] by
/// construction: the weights of the steps left out (at least one) sum to at
/// least the smallest weight, the dead centres' step (at least 0.05 deg of a
/// 720 deg cycle, 7e-5 of the period, in the solver's ranges), far more than
/// the rounding of a sum of weights against the period's sum of steps (some
/// 1e-16 of the period per step; the weights summed over every step exceeded
/// the period by 1e-15).
pub fn time_share(steps: &[StepRecord], grid: &CrankGrid, at: impl Fn(&StepRecord) -> bool) -> f64 {
    let count = steps.iter().filter(|r| at(r)).count();
    if count == steps.len() {
        return 1.0;
    }
    let time: f64 = steps
        .iter()
        .zip(&grid.weight_s)
        .filter(|(r, _)| at(r))
        .fold(0.0, |a, (_, w)| a + w);
    time / grid.period_s()
}

/// The case's ring pack has scavenge ports (a coupled two-stroke).
fn pack_has_ports(case: &Case) -> bool {
    matches!(&case.gas, crate::model::GasRule::Coupled { pack, .. } if pack.ports.is_some())
}

/// Cycle integrals of the periodic cycle.
pub fn summarise(steps: &[StepRecord], grid: &CrankGrid, case: &Case) -> CycleSummary {
    let work = friction_work(steps, grid);
    let period = grid.period_s();
    let sigma = case.surfaces.sigma();
    let mut s = CycleSummary {
        friction_work_j: work,
        friction_power_w: work / period,
        fmep_pa: work / case.geometry.swept_volume_m3(),
        min_film_m: f64::INFINITY,
        ..Default::default()
    };
    if let crate::model::GasRule::Coupled { .. } = case.gas {
        let blowby: f64 = steps.iter().map(|r| r.gas_out_kg).sum();
        let energy: f64 = steps.iter().map(|r| r.leakage_energy_j).sum();
        s.gas = Some(GasSummary {
            blowby_kg_per_cycle: blowby,
            port_outflow_kg_per_cycle: pack_has_ports(case)
                .then(|| steps.iter().map(|r| r.gas_ports_kg).sum()),
            blowby_kg_s: blowby / period,
            gas_leakage_power_w: energy / period,
            max_ring_lift_m: steps.iter().map(|r| r.ring_lift_m).fold(0.0, f64::max),
            ring_lifted_share: time_share(steps, grid, |r| r.ring_lift_m > 0.0),
            ring_collapsed_share: time_share(steps, grid, |r| r.face_gap_m > 0.0),
            max_collapse_gap_m: steps.iter().map(|r| r.face_gap_m).fold(0.0, f64::max),
        });
    }
    let mut wb = 0.0;
    let mut wv = 0.0;
    for (r, w) in steps.iter().zip(&grid.weight_s) {
        if r.min_film_m < s.min_film_m {
            s.min_film_m = r.min_film_m;
            s.min_film_crank_deg = r.crank_deg;
        }
        if r.friction_n.abs() > s.peak_friction_n {
            s.peak_friction_n = r.friction_n.abs();
            s.peak_friction_crank_deg = r.crank_deg;
        }
        s.max_asperity_pressure_pa = s.max_asperity_pressure_pa.max(r.max_asperity_pressure_pa);
        s.max_film_pressure_pa = s.max_film_pressure_pa.max(r.max_film_pressure_pa);
        wb += (r.boundary_friction_n * r.piston_velocity).abs() * w;
        wv += (r.viscous_friction_n * r.piston_velocity).abs() * w;
    }
    s.min_lambda = s.min_film_m / sigma;
    s.boundary_friction_share = if wb + wv > 0.0 { wb / (wb + wv) } else { 0.0 };
    let cycle = case.geometry.strokes.cycle_deg();
    let mids: Vec<f64> = if cycle > 400.0 {
        vec![90.0, 270.0, 450.0, 630.0]
    } else {
        vec![90.0, 270.0]
    };
    let mut acc = 0.0;
    for m in &mids {
        let k = grid.nearest(*m, cycle);
        acc += steps[k].min_film_m;
    }
    s.mid_stroke_film_m = acc / mids.len() as f64;
    s
}

/// The largest of `xs` (0 for none), NaN if any is: a residual that is NaN must
/// not pass for a small one.
pub(crate) fn nan_max(xs: impl Iterator<Item = f64>) -> f64 {
    xs.fold(0.0, |a: f64, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    })
}

/// Friction work per cycle of one face of a lower ring over its steps,
/// sum_k |F V_p|_k w_k [J] (as [`friction_work`]).
pub fn land_friction_work(steps: &[super::pack_rings::LandStep], grid: &CrankGrid) -> f64 {
    steps
        .iter()
        .zip(&grid.weight_s)
        .map(|(r, w)| r.friction_power_w * w)
        .sum()
}

/// Cycle figures of one ring below the top ring, its faces together (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingSummary {
    /// The ring.
    pub ring: crate::model::PackRingKind,
    /// Friction work per cycle [J].
    pub friction_work_j: f64,
    /// Friction work over one cylinder's swept volume [Pa].
    pub fmep_pa: f64,
    /// Mean friction power [W].
    pub friction_power_w: f64,
    /// Smallest minimum film of its faces over the cycle [m], and where [deg].
    pub min_film_m: f64,
    /// See `min_film_m`.
    pub min_film_crank_deg: f64,
    /// Largest |friction| of its faces together [N], and where [deg].
    pub peak_friction_n: f64,
    /// See `peak_friction_n`.
    pub peak_friction_crank_deg: f64,
    /// Boundary share of its friction work [-].
    pub boundary_friction_share: f64,
    /// Steps at which a face's film did not converge.
    pub failed_steps: usize,
    /// Steps at which a face needed the bracketed fallback.
    pub fallback_steps: usize,
    /// Share of the cycle (by time) a face of the ring spends collapsed, off
    /// the liner [-].
    pub collapsed_share: f64,
    /// Largest film mass balance residual of its faces (relative).
    pub max_mass_balance_residual: f64,
    /// Oil its uppermost face left on the liner above the ring on the
    /// downstrokes: the oil it lets up the liner [kg/m per cycle].
    pub oil_left_above_kg_per_m: f64,
}

/// The figures of each ring below the top ring (in the order of their first
/// face in `lands`) from its faces' records `steps` (face by face).
pub fn pack_summary(
    lands: &[crate::model::PackLand],
    steps: &[Vec<super::pack_rings::LandStep>],
    grid: &CrankGrid,
    case: &Case,
) -> Vec<RingSummary> {
    let mut rings: Vec<crate::model::PackRingKind> = Vec::new();
    for l in lands {
        if !rings.contains(&l.ring) {
            rings.push(l.ring);
        }
    }
    let period = grid.period_s();
    rings
        .into_iter()
        .map(|ring| {
            let faces: Vec<&Vec<super::pack_rings::LandStep>> = lands
                .iter()
                .zip(steps)
                .filter(|(l, _)| l.ring == ring)
                .map(|(_, s)| s)
                .collect();
            let work: f64 = faces.iter().map(|f| land_friction_work(f, grid)).sum();
            let uppermost = lands
                .iter()
                .zip(steps)
                .filter(|(l, _)| l.ring == ring)
                .min_by(|a, b| a.0.depth_below_top_m.total_cmp(&b.0.depth_below_top_m))
                .map_or(0.0, |(_, s)| {
                    s.iter().map(|r| r.oil_left_above_kg_per_m).sum()
                });
            let mut s = RingSummary {
                ring,
                friction_work_j: work,
                fmep_pa: work / case.geometry.swept_volume_m3(),
                friction_power_w: work / period,
                min_film_m: f64::INFINITY,
                min_film_crank_deg: 0.0,
                peak_friction_n: 0.0,
                peak_friction_crank_deg: 0.0,
                boundary_friction_share: 0.0,
                failed_steps: 0,
                fallback_steps: 0,
                collapsed_share: 0.0,
                oil_left_above_kg_per_m: uppermost,
                max_mass_balance_residual: nan_max(
                    faces
                        .iter()
                        .flat_map(|f| f.iter().map(|r| r.mass_balance_residual)),
                ),
            };
            let (mut wb, mut wv) = (0.0, 0.0);
            for (k, w) in grid.weight_s.iter().enumerate() {
                let crank = grid.crank_deg[k];
                let mut force = 0.0;
                let (mut failed, mut fallback, mut collapsed) = (false, false, false);
                for f in &faces {
                    let r = &f[k];
                    if r.min_film_m < s.min_film_m {
                        s.min_film_m = r.min_film_m;
                        s.min_film_crank_deg = crank;
                    }
                    force += r.friction_n;
                    failed |= !r.converged;
                    fallback |= r.used_fallback;
                    collapsed |= r.collapsed;
                    wb += (r.boundary_friction_n * r.piston_velocity).abs() * w;
                    wv += (r.viscous_friction_n * r.piston_velocity).abs() * w;
                }
                if force.abs() > s.peak_friction_n {
                    s.peak_friction_n = force.abs();
                    s.peak_friction_crank_deg = crank;
                }
                s.failed_steps += usize::from(failed);
                if collapsed {
                    s.collapsed_share += w / period;
                }
                s.fallback_steps += usize::from(fallback);
            }
            s.boundary_friction_share = if wb + wv > 0.0 { wb / (wb + wv) } else { 0.0 };
            s
        })
        .collect()
}

/// Diagnostics of the periodic cycle.
pub fn diagnose(
    steps: &[StepRecord],
    cycles: usize,
    periodic: bool,
    periodicity_residual: f64,
    newton_iterations: usize,
    grid: &CrankGrid,
) -> Diagnostics {
    let failed = steps
        .iter()
        .filter(|r| !r.converged || !r.gas_converged)
        .count();
    let work = friction_work(steps, grid);
    let mean_power = work / grid.period_s();
    let mut aiding = 0;
    let mut aiding_work = 0.0;
    let mut failed_work = 0.0;
    for (r, w) in steps.iter().zip(&grid.weight_s) {
        let with_motion = r.friction_n * r.piston_velocity;
        if with_motion > AIDING_POWER_SHARE * mean_power {
            aiding += 1;
            aiding_work += with_motion * w;
        }
        if !r.converged || !r.gas_converged || r.used_fallback {
            failed_work += r.friction_power_w * w;
        }
    }
    let share = |x: f64| if work > 0.0 { x / work } else { 0.0 };
    Diagnostics {
        converged: periodic && failed == 0,
        orbit_cycles: usize::from(periodic),
        friction_aiding_steps: aiding,
        friction_aiding_work_share: share(aiding_work),
        failed_work_share: share(failed_work),
        valid: failed == 0 && aiding == 0 && work.is_finite(),
        liner_oil: None,
        pack_failed_steps: 0,
        pack_max_mass_balance_residual: 0.0,
        cycles,
        periodicity_residual,
        crank_step_deg: grid.dead_centre_step_deg,
        max_crank_step_deg: grid.mid_stroke_step_deg,
        steps_per_cycle: grid.len(),
        failed_steps: failed,
        fallback_steps: steps.iter().filter(|r| r.used_fallback).count(),
        // NaN-propagating: a NaN residual must not pass for a small one.
        max_mass_balance_residual: nan_max(steps.iter().map(|r| r.mass_balance_residual)),
        max_load_residual: nan_max(steps.iter().map(|r| r.load_residual)),
        newton_iterations,
        mean_newton_iterations_per_step: newton_iterations as f64
            / (cycles * steps.len()).max(1) as f64,
        gas_mass_balance_residual: None,
        gas_failed_steps: steps.iter().filter(|r| !r.gas_converged).count(),
        max_coupling_iterations: steps
            .iter()
            .map(|r| r.coupling_iterations)
            .max()
            .unwrap_or(0),
        max_coupling_residual: nan_max(steps.iter().map(|r| r.coupling_residual)),
    }
}
