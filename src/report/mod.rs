//! The evaluation response in boundary units: summary, traces, diagnostics.
//!
//! Forces and powers are of the whole ring. `wall_ms` is filled in by the caller
//! (the core does no timing, so its output stays bit-identical).

pub mod pack;

use crate::cycle::{Budget, CycleResult, Stop};
use crate::request::{EvalRequest, InputError, Resolved, ResolvedDesign};
use serde::Serialize;

/// Density of the gas at the standard condition of `blowby_l_per_min`,
/// 101.325 kPa and 20 C, with R = 287 J/(kg K) [kg/m^3].
pub const STANDARD_GAS_DENSITY_KG_M3: f64 = 101_325.0 / (287.0 * 293.15);

/// Declares [`SummaryOut`] and [`SummaryField`] from one list, so that a field's
/// name, unit, type and doc are written once: the struct, the enum (serde names
/// the same as the fields), `SummaryField::ALL` and `SummaryOut::get`.
macro_rules! summary {
    ($($(#[$doc:meta])* $field:ident: $ty:ty => $variant:ident,)*) => {
        /// Headline figures of the periodic cycle.
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        pub struct SummaryOut {
            $($(#[$doc])* pub $field: $ty,)*
        }

        /// A figure of [`SummaryOut`], by name: what an optimiser's objective and
        /// constraints, and a sensitivity's outputs, name (serde: the field's name).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, serde::Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        #[serde(rename_all = "snake_case")]
        pub enum SummaryField {
            $($(#[$doc])* $variant,)*
        }

        impl SummaryField {
            /// Every summary figure, in the order of [`SummaryOut`]'s fields.
            pub const ALL: &'static [SummaryField] = &[$(SummaryField::$variant,)*];

            /// The field's name (as on the wire).
            pub fn name(self) -> &'static str {
                match self {
                    $(SummaryField::$variant => stringify!($field),)*
                }
            }
        }

        impl SummaryOut {
            /// The value of `field`: `None` where the figure is not computed (the
            /// gas figures under the uncoupled rule, the emissions of compression
            /// ignition).
            pub fn get(&self, field: SummaryField) -> Option<f64> {
                match field {
                    $(SummaryField::$variant => Figure::value(self.$field),)*
                }
            }
        }
    };
}

/// A summary figure as a value: always there, or only where computed.
trait Figure {
    fn value(self) -> Option<f64>;
}

impl Figure for f64 {
    fn value(self) -> Option<f64> {
        Some(self)
    }
}

impl Figure for Option<f64> {
    fn value(self) -> Option<f64> {
        self
    }
}

impl std::fmt::Display for SummaryField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

summary! {
    /// Ring friction work per cycle over one cylinder's swept volume [kPa].
    fmep_kpa: f64 => FmepKpa,
    /// Cycle-mean friction power [W].
    friction_power_w: f64 => FrictionPowerW,
    /// Friction work per cycle [J].
    friction_work_j_per_cycle: f64 => FrictionWorkJPerCycle,
    /// Smallest minimum film [um].
    min_film_um: f64 => MinFilmUm,
    /// Where [deg].
    min_film_crank_deg: f64 => MinFilmCrankDeg,
    /// Smallest h_m / sigma [-].
    min_lambda: f64 => MinLambda,
    /// Largest asperity pressure [MPa].
    max_asperity_pressure_mpa: f64 => MaxAsperityPressureMpa,
    /// Boundary share of the friction work [-].
    boundary_friction_share: f64 => BoundaryFrictionShare,
    /// Largest |friction| [N].
    peak_friction_n: f64 => PeakFrictionN,
    /// Where [deg].
    peak_friction_crank_deg: f64 => PeakFrictionCrankDeg,
    /// Mean minimum film at the mid-strokes [um].
    mid_stroke_film_um: f64 => MidStrokeFilmUm,
    /// Largest film pressure [bar].
    max_film_pressure_bar: f64 => MaxFilmPressureBar,
    /// End gap of the top ring in the running engine [mm] (the cold design gap
    /// less its thermal closure).
    hot_end_gap_mm: f64 => HotEndGapMm,
    /// Net gas mass into the crankcase per cycle [mg] (null with the uncoupled gas
    /// rule, as are the other gas figures): past the lowest ring, and on a
    /// two-stroke liner through the scavenge ports.
    blowby_mg_per_cycle: Option<f64> => BlowbyMgPerCycle,
    /// The part of the blow-by that the second and third lands vent through the
    /// scavenge ports as they pass them [mg per cycle] (null without ports).
    port_outflow_mg_per_cycle: Option<f64> => PortOutflowMgPerCycle,
    /// Blow-by of this cylinder as a volume flow of gas at 101.325 kPa and 20 C
    /// [L/min].
    blowby_l_per_min: Option<f64> => BlowbyLPerMin,
    /// Cycle-mean throttling power of the gas leaking past the top ring [W]
    /// (seed 000 eq 14).
    gas_leakage_power_w: Option<f64> => GasLeakagePowerW,
    /// Friction power plus gas leakage power [W].
    total_loss_power_w: Option<f64> => TotalLossPowerW,
    /// Largest lift of the top ring off its groove's lower flank [um].
    max_ring_lift_um: Option<f64> => MaxRingLiftUm,
    /// Share of the cycle the top ring spends off its lower flank [-].
    ring_lifted_share: Option<f64> => RingLiftedShare,
    /// Share of the cycle the top ring spends radially collapsed (its face pushed
    /// off the liner by the gas, which then flows past the face) [-].
    ring_collapsed_share: Option<f64> => RingCollapsedShare,
    /// Largest gas gap between the collapsed ring's face and the liner [um].
    max_collapse_gap_um: Option<f64> => MaxCollapseGapUm,
    /// Engine-out emission index of CO [g per kg of fuel] (Shayler et al., seed 000
    /// eq 22; null for compression ignition, as are the other emission figures).
    ei_co_g_per_kg: Option<f64> => EiCoGPerKg,
    /// Engine-out emission index of HC [g/kg] (seed 000 eq 27).
    ei_hc_g_per_kg: Option<f64> => EiHcGPerKg,
    /// Engine-out emission index of NOx [g/kg] (seed 000 eq 30, resolved).
    ei_nox_g_per_kg: Option<f64> => EiNoxGPerKg,
    /// CO from the fuel burnt to make good the ring's friction and leakage power
    /// [g/h].
    ring_co_g_per_h: Option<f64> => RingCoGPerH,
    /// HC from that fuel, plus the fuel of the unburnt charge entering the crevice
    /// [g/h].
    ring_hc_g_per_h: Option<f64> => RingHcGPerH,
    /// NOx from that fuel [g/h].
    ring_nox_g_per_h: Option<f64> => RingNoxGPerH,
    /// Unburnt charge entering the top-ring crevice per cycle [mg] (seed 000 eq
    /// 18).
    crevice_unburnt_mg_per_cycle: Option<f64> => CreviceUnburntMgPerCycle,
    /// Friction work per cycle of the whole pack (top ring and every ring below
    /// it) over one cylinder's swept volume [kPa]; `fmep_kpa` is the top ring's.
    pack_fmep_kpa: f64 => PackFmepKpa,
    /// Cycle-mean friction power of the whole pack [W].
    pack_friction_power_w: f64 => PackFrictionPowerW,
    /// The second ring's friction work per cycle over the swept volume [kPa].
    second_ring_fmep_kpa: Option<f64> => SecondRingFmepKpa,
    /// The second ring's cycle-mean friction power [W].
    second_ring_friction_power_w: Option<f64> => SecondRingFrictionPowerW,
    /// The second ring's smallest minimum film [um].
    second_ring_min_film_um: Option<f64> => SecondRingMinFilmUm,
    /// The oil ring's friction work per cycle over the swept volume [kPa] (its
    /// two lands; the marine engine: rings 3 and 4 together).
    oil_ring_fmep_kpa: Option<f64> => OilRingFmepKpa,
    /// The oil ring's cycle-mean friction power [W] (the marine engine: rings 3
    /// and 4).
    oil_ring_friction_power_w: Option<f64> => OilRingFrictionPowerW,
    /// The oil ring's smallest minimum film, of either land [um] (the marine
    /// engine: of rings 3 and 4).
    oil_ring_min_film_um: Option<f64> => OilRingMinFilmUm,
    /// Oil evaporating from the liner into the chamber [g/h]: the part of the
    /// lube oil consumption that the oil the top ring leaves on the liner
    /// gives (seed 001 eq 26; `1d`, null in `2d`).
    oil_evaporation_g_per_h: Option<f64> => OilEvaporationGPerH,
    /// Oil the top ring leaves on the liner above itself on its downstrokes,
    /// carried up past it by the liner film [mg per cycle] (`1d`): the oil it
    /// meets again on its upstrokes, less what evaporates.
    oil_past_top_ring_mg_per_cycle: Option<f64> => OilPastTopRingMgPerCycle,
    /// Oil the second ring lets up the liner on its downstrokes [mg per cycle].
    oil_past_second_ring_mg_per_cycle: Option<f64> => OilPastSecondRingMgPerCycle,
    /// Oil the oil ring (its upper land; the marine engine: ring 3) lets up
    /// the liner on its downstrokes: the oil it lets into the pack [mg per
    /// cycle].
    oil_past_oil_ring_mg_per_cycle: Option<f64> => OilPastOilRingMgPerCycle,
}

/// Traces over the cycle at the crank step.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TracesOut {
    /// [deg]
    pub crank_deg: Vec<f64>,
    /// [um]
    pub min_film_um: Vec<f64>,
    /// Total friction on the ring, + toward the head [N].
    pub friction_n: Vec<f64>,
    /// [N]
    pub viscous_friction_n: Vec<f64>,
    /// [N]
    pub boundary_friction_n: Vec<f64>,
    /// [W]
    pub friction_power_w: Vec<f64>,
    /// [bar]
    pub cylinder_pressure_bar: Vec<f64>,
    /// Above the ring (the top land) [bar].
    pub top_land_pressure_bar: Vec<f64>,
    /// Behind the ring (the top groove) [bar].
    pub back_pressure_bar: Vec<f64>,
    /// Below the ring (the second land) [bar].
    pub second_land_pressure_bar: Vec<f64>,
    /// Gas flow into the crankcase [mg/s] (zero with the uncoupled rule).
    pub blowby_mg_per_s: Vec<f64>,
    /// Gas flow past the top ring (end gap, groove, and the face while the ring
    /// is collapsed), + toward the crankcase [mg/s].
    pub top_ring_leak_mg_per_s: Vec<f64>,
    /// Lift of the top ring off its groove's lower flank [um].
    pub ring_lift_um: Vec<f64>,
    /// Gas gap between the face of the collapsed top ring and the liner [um] (0
    /// while the film carries the ring).
    pub collapse_gap_um: Vec<f64>,
    /// [N]
    pub asperity_load_n: Vec<f64>,
    /// [N]
    pub film_load_n: Vec<f64>,
    /// [C]
    pub liner_temperature_c: Vec<f64>,
    /// Piston velocity, + toward the head [m/s].
    pub piston_velocity_m_per_s: Vec<f64>,
    /// Oil evaporating from the liner [mg/s] (`1d`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub oil_evaporation_mg_per_s: Option<Vec<f64>>,
    /// Each ring below the top ring: its friction, film and the pressures
    /// around it.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub pack: Vec<pack::PackRingTraceOut>,
}

impl TracesOut {
    /// Every trace, by name (as on the wire).
    pub fn columns(&self) -> [(&'static str, &[f64]); 18] {
        [
            ("crank_deg", &self.crank_deg),
            ("min_film_um", &self.min_film_um),
            ("friction_n", &self.friction_n),
            ("viscous_friction_n", &self.viscous_friction_n),
            ("boundary_friction_n", &self.boundary_friction_n),
            ("friction_power_w", &self.friction_power_w),
            ("cylinder_pressure_bar", &self.cylinder_pressure_bar),
            ("top_land_pressure_bar", &self.top_land_pressure_bar),
            ("back_pressure_bar", &self.back_pressure_bar),
            ("second_land_pressure_bar", &self.second_land_pressure_bar),
            ("blowby_mg_per_s", &self.blowby_mg_per_s),
            ("top_ring_leak_mg_per_s", &self.top_ring_leak_mg_per_s),
            ("ring_lift_um", &self.ring_lift_um),
            ("collapse_gap_um", &self.collapse_gap_um),
            ("asperity_load_n", &self.asperity_load_n),
            ("film_load_n", &self.film_load_n),
            ("liner_temperature_c", &self.liner_temperature_c),
            ("piston_velocity_m_per_s", &self.piston_velocity_m_per_s),
        ]
    }
}

/// Convergence and accuracy.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DiagnosticsOut {
    /// All steps converged and the cycle is periodic.
    pub converged: bool,
    /// Cycles computed.
    pub cycles: usize,
    /// Relative change over the last cycle.
    #[cfg_attr(feature = "openapi", schema(value_type = Option<f64>))]
    pub periodicity_residual: f64,
    /// Wall time [ms].
    pub wall_ms: f64,
    /// Crank step at the dead centres [deg].
    pub crank_step_deg: f64,
    /// Crank step at mid-stroke [deg].
    pub max_crank_step_deg: f64,
    /// Steps per cycle (the traces have one entry per step).
    pub steps_per_cycle: usize,
    /// Steps that did not converge (last cycle; with `operating.engine`, of
    /// every cylinder mode run).
    pub failed_steps: usize,
    /// Steps that needed the bracketed fallback (last cycle).
    pub fallback_steps: usize,
    /// Largest relative film mass-balance residual (last cycle).
    #[cfg_attr(feature = "openapi", schema(value_type = Option<f64>))]
    pub max_mass_balance_residual: f64,
    /// Largest relative load-balance residual (last cycle).
    #[cfg_attr(feature = "openapi", schema(value_type = Option<f64>))]
    pub max_load_residual: f64,
    /// Newton iterations, all cycles.
    pub newton_iterations: usize,
    /// Mean per step.
    pub mean_newton_iterations_per_step: f64,
    /// Gas mass balance of the last cycle, |in - out - change stored| / flow
    /// (null with the uncoupled rule).
    pub gas_mass_balance_residual: Option<f64>,
    /// Steps whose gas step did not converge (last cycle).
    pub gas_failed_steps: usize,
    /// Most film-gas coupling iterations of one step (last cycle).
    pub max_coupling_iterations: usize,
    /// Largest residual of a step's last coupling iteration: the relative friction
    /// change, or, where the film was not solved again, the relative change of the
    /// pressures it sees.
    #[cfg_attr(feature = "openapi", schema(value_type = Option<f64>))]
    pub max_coupling_residual: f64,
    /// 1: periodic; m > 1: an orbit of m cycles (the figures are of its last
    /// cycle); 0: neither within `solver.max_cycles`.
    pub orbit_cycles: usize,
    /// Steps whose friction aided the ring's motion instead of resisting it.
    pub friction_aiding_steps: usize,
    /// Friction work done with the motion at those steps, over the cycle's [-].
    pub friction_aiding_work_share: f64,
    /// Friction work at failed or fallback steps, over the cycle's [-].
    pub failed_work_share: f64,
    /// The figures can be used as values: no failed step (film, gas or any
    /// cylinder mode of an engine), friction that never aids the motion, a
    /// periodic cycle or a reported orbit, and every figure finite
    /// (`non_finite` empty).
    pub valid: bool,
    /// Every figure of the response that is not a finite number (NaN or
    /// infinite, written as `null`), by its path: `summary.fmep_kpa`,
    /// `engine.friction_power_w`, `engine.modes[1].summary.min_film_um`,
    /// `traces.friction_n`, ... (absent when there is none). A response with
    /// one is neither valid nor converged.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub non_finite: Vec<String>,
    /// With `operating.oil_supply_um`: the oil on the liner over the last cycle
    /// (whole ring).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub liner_oil: Option<LinerOilOut>,
    /// Steps of the last cycle at which a face of a ring below the top ring did
    /// not converge (counted against `valid` and `converged`).
    pub pack_failed_steps: usize,
    /// Largest film mass-balance residual of the faces of the rings below the
    /// top ring (last cycle; relative).
    #[cfg_attr(feature = "openapi", schema(value_type = Option<f64>))]
    pub pack_max_mass_balance_residual: f64,
}

impl DiagnosticsOut {
    /// Its real-valued figures, by name (as on the wire; `None` where not
    /// computed), the liner oil's among them (`liner_oil.NAME`); `wall_ms` and
    /// the crank steps, which the caller or the request sets, left out.
    pub fn figures(&self) -> Vec<(String, Option<f64>)> {
        let mut out: Vec<(String, Option<f64>)> = [
            ("periodicity_residual", Some(self.periodicity_residual)),
            (
                "max_mass_balance_residual",
                Some(self.max_mass_balance_residual),
            ),
            ("max_load_residual", Some(self.max_load_residual)),
            (
                "mean_newton_iterations_per_step",
                Some(self.mean_newton_iterations_per_step),
            ),
            ("gas_mass_balance_residual", self.gas_mass_balance_residual),
            ("max_coupling_residual", Some(self.max_coupling_residual)),
            (
                "friction_aiding_work_share",
                Some(self.friction_aiding_work_share),
            ),
            ("failed_work_share", Some(self.failed_work_share)),
            (
                "pack_max_mass_balance_residual",
                Some(self.pack_max_mass_balance_residual),
            ),
        ]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect();
        if let Some(o) = &self.liner_oil {
            let oil = [
                ("laid_mg_per_cycle", o.laid_mg_per_cycle),
                ("met_mg_per_cycle", o.met_mg_per_cycle),
                ("taken_mg_per_cycle", o.taken_mg_per_cycle),
                ("left_mg_per_cycle", o.left_mg_per_cycle),
                ("to_top_land_mg_per_cycle", o.to_top_land_mg_per_cycle),
                ("to_rings_below_mg_per_cycle", o.to_rings_below_mg_per_cycle),
                ("liner_residual", o.liner_residual),
                ("ring_residual", o.ring_residual),
            ];
            out.extend(oil.map(|(n, v)| (format!("liner_oil.{n}"), Some(v))));
        }
        out
    }
}

/// The oil the ring met, took and left over the last cycle, whole ring
/// (src/cycle/liner_oil.rs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LinerOilOut {
    /// Laid on the liner by the downstrokes [mg/cycle].
    pub laid_mg_per_cycle: f64,
    /// Met: the rings' supply on the downstrokes, its own oil on the upstrokes
    /// [mg/cycle].
    pub met_mg_per_cycle: f64,
    /// Taken into the film [mg/cycle].
    pub taken_mg_per_cycle: f64,
    /// Let out of the film's trailing edge [mg/cycle].
    pub left_mg_per_cycle: f64,
    /// Pushed ahead of the ring to TDC, onto the top land [mg/cycle].
    pub to_top_land_mg_per_cycle: f64,
    /// Passed to the rings below [mg/cycle].
    pub to_rings_below_mg_per_cycle: f64,
    /// |laid - met on the liner - change of the liner's oil| / laid [-].
    pub liner_residual: f64,
    /// |taken - left| / taken [-].
    pub ring_residual: f64,
}

/// The response.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EvalResponse {
    /// Preset used.
    pub preset: &'static str,
    /// Design used.
    pub design: ResolvedDesign,
    /// Headline figures.
    pub summary: SummaryOut,
    /// Traces (when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub traces: Option<TracesOut>,
    /// Diagnostics.
    pub diagnostics: DiagnosticsOut,
    /// The engine's sums (with `operating.engine`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineOut>,
    /// `solver.fidelity = 2d`: the circumferential film and the ring's
    /// conformability.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub circumferential: Option<CircumferentialOut>,
    /// Each ring below the top ring over the cycle (second, oil; the marine
    /// engine: second, third, fourth).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub pack: Vec<pack::PackRingOut>,
}

/// What the `2d` fidelity adds (boundary units).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CircumferentialOut {
    /// Film stations around the ring.
    pub stations: usize,
    /// Station angles from the ring's gap [deg].
    pub theta_deg: Vec<f64>,
    /// The conformability figure: the largest ring-bore gap over the cycle [um].
    pub max_ring_bore_gap_um: f64,
    /// Where it occurs [deg crank].
    pub max_ring_bore_gap_crank_deg: f64,
    /// The least share of the ring in contact with the bore over the cycle [-].
    pub min_contact_share: f64,
    /// The largest leakage area past the face (the ring-bore gap around the
    /// ring) [mm^2].
    pub max_face_leak_area_mm2: f64,
    /// The film around the ring at the chosen crank angles.
    pub snapshots: Vec<SnapshotOut>,
    /// Per crank step (with `include_traces`): the largest ring-bore gap [um].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_ring_bore_gap_um_trace: Option<Vec<f64>>,
    /// Per crank step (with `include_traces`): the leakage area past the face
    /// [mm^2].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub face_leak_area_mm2_trace: Option<Vec<f64>>,
    /// Beam nodes of the conformity solves.
    pub beam_nodes: usize,
    /// Conformity problems solved (tabulated over back pressure and depth).
    pub conformity_solves: usize,
    /// Their interior-point iterations in all.
    pub conformity_iterations: usize,
    /// Largest violation of their contact conditions (relative).
    pub conformity_violation: f64,
}

/// The film around the ring at one crank angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SnapshotOut {
    /// The crank angle asked for [deg].
    pub requested_deg: f64,
    /// The crank-grid node it fell on [deg].
    pub crank_deg: f64,
    /// Pressure behind the ring [bar].
    pub back_pressure_bar: f64,
    /// Minimum film at each station [um].
    pub min_film_um: Vec<f64>,
    /// Ring-bore gap at each station [um].
    pub ring_bore_gap_um: Vec<f64>,
    /// Film load at each station [N/m].
    pub film_load_n_per_m: Vec<f64>,
    /// Asperity load at each station [N/m].
    pub asperity_load_n_per_m: Vec<f64>,
    /// Friction at each station [N/m], + toward the head.
    pub friction_n_per_m: Vec<f64>,
}

impl CircumferentialOut {
    /// Its scalar figures, by name (as on the wire).
    pub fn figures(&self) -> [(&'static str, f64); 4] {
        [
            ("max_ring_bore_gap_um", self.max_ring_bore_gap_um),
            ("min_contact_share", self.min_contact_share),
            ("max_face_leak_area_mm2", self.max_face_leak_area_mm2),
            ("conformity_violation", self.conformity_violation),
        ]
    }
}

fn circumferential_out(
    c: &crate::cycle::circumferential::CircumferentialResult,
    steps: &[crate::cycle::StepRecord],
    traces: bool,
) -> CircumferentialOut {
    let (k_max, g_max) = c
        .max_gap_m
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |b, (k, g)| if *g > b.1 { (k, *g) } else { b });
    let um = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<_>>();
    CircumferentialOut {
        stations: c.theta_deg.len(),
        theta_deg: c.theta_deg.clone(),
        max_ring_bore_gap_um: g_max * 1e6,
        max_ring_bore_gap_crank_deg: steps.get(k_max).map_or(0.0, |s| s.crank_deg),
        min_contact_share: c.contact_share.iter().copied().fold(1.0, f64::min),
        max_face_leak_area_mm2: c.leak_area_m2.iter().copied().fold(0.0, f64::max) * 1e6,
        snapshots: c
            .snapshots
            .iter()
            .map(|s| SnapshotOut {
                requested_deg: s.requested_deg,
                crank_deg: s.crank_deg,
                back_pressure_bar: s.back_pressure_pa * 1e-5,
                min_film_um: um(&s.min_film_m),
                ring_bore_gap_um: um(&s.gap_m),
                film_load_n_per_m: s.film_load_n_per_m.clone(),
                asperity_load_n_per_m: s.asperity_load_n_per_m.clone(),
                friction_n_per_m: s.friction_n_per_m.clone(),
            })
            .collect(),
        max_ring_bore_gap_um_trace: traces.then(|| um(&c.max_gap_m)),
        face_leak_area_mm2_trace: traces.then(|| c.leak_area_m2.iter().map(|a| a * 1e6).collect()),
        beam_nodes: c.beam_nodes,
        conformity_solves: c.qp_solves,
        conformity_iterations: c.qp_iterations,
        conformity_violation: c.qp_violation,
    }
}

/// The engine's figures: its cylinders in their modes, summed at equal brake
/// output (module doc of `evaluate_engine`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EngineOut {
    /// Cylinders, and how many are deactivated.
    pub cylinders: u32,
    pub deactivated: u32,
    /// Friction plus gas leakage of all top rings [W].
    pub total_loss_power_w: f64,
    /// Friction of all top rings [W].
    pub friction_power_w: f64,
    /// Gas leakage of all top rings [W].
    pub gas_leakage_power_w: f64,
    /// Friction of every ring of every cylinder (the top ring and the rings
    /// below it) [W].
    pub pack_friction_power_w: f64,
    /// The whole packs' friction plus the gas leakage [W]. (The fuel's CDA
    /// penalty stays on the top rings' losses, `total_loss_power_w`, as seed 000
    /// defines it.)
    pub pack_total_loss_power_w: f64,
    /// Fuel the engine burns [g/h] (null for compression ignition, as are the
    /// emissions).
    pub fuel_g_per_h: Option<f64>,
    /// Engine-out CO, HC and NOx [g/h].
    pub co_g_per_h: Option<f64>,
    pub hc_g_per_h: Option<f64>,
    pub nox_g_per_h: Option<f64>,
    /// Each cylinder mode evaluated: its cylinder count and summary (`normal` is
    /// also the reference of a CDA engine's fuel).
    pub modes: Vec<ModeOut>,
}

impl EngineOut {
    /// Its figures, by name (as on the wire; `None` where not computed).
    pub fn figures(&self) -> [(&'static str, Option<f64>); 9] {
        [
            ("total_loss_power_w", Some(self.total_loss_power_w)),
            ("friction_power_w", Some(self.friction_power_w)),
            ("gas_leakage_power_w", Some(self.gas_leakage_power_w)),
            ("pack_friction_power_w", Some(self.pack_friction_power_w)),
            (
                "pack_total_loss_power_w",
                Some(self.pack_total_loss_power_w),
            ),
            ("fuel_g_per_h", self.fuel_g_per_h),
            ("co_g_per_h", self.co_g_per_h),
            ("hc_g_per_h", self.hc_g_per_h),
            ("nox_g_per_h", self.nox_g_per_h),
        ]
    }
}

/// One cylinder mode of the engine.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ModeOut {
    /// The mode.
    pub mode: crate::request::CylinderModeInput,
    /// Cylinders of the engine in this mode (0 for the normal reference of a CDA
    /// engine).
    pub cylinders: u32,
    /// The summary of one such cylinder.
    pub summary: SummaryOut,
    /// Its run converged.
    pub converged: bool,
    /// Its figures can be used as values (see [`DiagnosticsOut::valid`]).
    pub valid: bool,
}

/// Build the response of a run (`wall_ms` 0: the caller times it).
pub fn response(r: &Resolved, out: &CycleResult) -> EvalResponse {
    let s = &out.summary;
    let d = &out.diagnostics;
    let circumference = std::f64::consts::PI * r.case.geometry.bore_m;
    let ps = &out.pack_summary;
    let traces = r.include_traces.then(|| {
        let st = &out.steps;
        let col =
            |f: &dyn Fn(&crate::cycle::StepRecord) -> f64| st.iter().map(f).collect::<Vec<_>>();
        TracesOut {
            crank_deg: col(&|x| x.crank_deg),
            min_film_um: col(&|x| x.min_film_m * 1e6),
            friction_n: col(&|x| x.friction_n),
            viscous_friction_n: col(&|x| x.viscous_friction_n),
            boundary_friction_n: col(&|x| x.boundary_friction_n),
            friction_power_w: col(&|x| x.friction_power_w),
            cylinder_pressure_bar: col(&|x| x.cylinder_pressure_pa * 1e-5),
            top_land_pressure_bar: col(&|x| x.above_pressure_pa * 1e-5),
            back_pressure_bar: col(&|x| x.back_pressure_pa * 1e-5),
            second_land_pressure_bar: col(&|x| x.below_pressure_pa * 1e-5),
            blowby_mg_per_s: col(&|x| x.blowby_kg_s * 1e6),
            top_ring_leak_mg_per_s: col(&|x| x.top_ring_leak_kg_s * 1e6),
            ring_lift_um: col(&|x| x.ring_lift_m * 1e6),
            collapse_gap_um: col(&|x| x.face_gap_m * 1e6),
            asperity_load_n: col(&|x| x.asperity_load_n),
            film_load_n: col(&|x| x.film_load_n),
            liner_temperature_c: col(&|x| x.liner_temperature_k - 273.15),
            piston_velocity_m_per_s: col(&|x| x.piston_velocity),
            pack: pack::traces_out(&r.case.pack_lands, out),
            oil_evaporation_mg_per_s: out
                .evaporation_rate
                .as_ref()
                .map(|e| e.iter().map(|m| m * circumference * 1e6).collect()),
        }
    });
    let pf = pack::PackFigures::of(&r.case, out);
    let em = crate::emissions::ring::ring_emissions(
        &r.case,
        &out.steps,
        s.gas.map(|g| g.gas_leakage_power_w + s.friction_power_w),
    );
    EvalResponse {
        preset: r.preset,
        design: r.design,
        summary: SummaryOut {
            fmep_kpa: s.fmep_pa * 1e-3,
            friction_power_w: s.friction_power_w,
            friction_work_j_per_cycle: s.friction_work_j,
            min_film_um: s.min_film_m * 1e6,
            min_film_crank_deg: s.min_film_crank_deg,
            min_lambda: s.min_lambda,
            max_asperity_pressure_mpa: s.max_asperity_pressure_pa * 1e-6,
            boundary_friction_share: s.boundary_friction_share,
            peak_friction_n: s.peak_friction_n,
            peak_friction_crank_deg: s.peak_friction_crank_deg,
            mid_stroke_film_um: s.mid_stroke_film_m * 1e6,
            max_film_pressure_bar: s.max_film_pressure_pa * 1e-5,
            hot_end_gap_mm: r.case.ring.end_gap_m * 1e3,
            blowby_mg_per_cycle: s.gas.map(|g| g.blowby_kg_per_cycle * 1e6),
            port_outflow_mg_per_cycle: s
                .gas
                .and_then(|g| g.port_outflow_kg_per_cycle)
                .map(|m| m * 1e6),
            blowby_l_per_min: s.gas.map(|g| {
                let cycles_per_min =
                    r.case.speed_rpm / (r.case.geometry.strokes.cycle_deg() / 360.0);
                g.blowby_kg_per_cycle * cycles_per_min / STANDARD_GAS_DENSITY_KG_M3 * 1e3
            }),
            gas_leakage_power_w: s.gas.map(|g| g.gas_leakage_power_w),
            total_loss_power_w: s.gas.map(|g| g.gas_leakage_power_w + s.friction_power_w),
            max_ring_lift_um: s.gas.map(|g| g.max_ring_lift_m * 1e6),
            ring_lifted_share: s.gas.map(|g| g.ring_lifted_share),
            ring_collapsed_share: s.gas.map(|g| g.ring_collapsed_share),
            max_collapse_gap_um: s.gas.map(|g| g.max_collapse_gap_m * 1e6),
            ei_co_g_per_kg: em.map(|e| e.indices.co),
            ei_hc_g_per_kg: em.map(|e| e.indices.hc),
            ei_nox_g_per_kg: em.map(|e| e.indices.nox),
            ring_co_g_per_h: em.and_then(|e| e.ring_co_g_per_h),
            ring_hc_g_per_h: em.and_then(|e| e.ring_hc_g_per_h),
            ring_nox_g_per_h: em.and_then(|e| e.ring_nox_g_per_h),
            crevice_unburnt_mg_per_cycle: em
                .and_then(|e| e.crevice_unburnt_kg_per_cycle)
                .map(|m| m * 1e6),
            pack_fmep_kpa: pf.pack_fmep_kpa,
            pack_friction_power_w: pf.pack_friction_power_w,
            second_ring_fmep_kpa: pf.second_ring_fmep_kpa,
            second_ring_friction_power_w: pf.second_ring_friction_power_w,
            second_ring_min_film_um: pf.second_ring_min_film_um,
            oil_ring_fmep_kpa: pf.oil_ring_fmep_kpa,
            oil_ring_friction_power_w: pf.oil_ring_friction_power_w,
            oil_ring_min_film_um: pf.oil_ring_min_film_um,
            oil_evaporation_g_per_h: pf.oil_evaporation_g_per_h,
            oil_past_top_ring_mg_per_cycle: pf.oil_past_top_ring_mg_per_cycle,
            oil_past_second_ring_mg_per_cycle: pf.oil_past_second_ring_mg_per_cycle,
            oil_past_oil_ring_mg_per_cycle: pf.oil_past_oil_ring_mg_per_cycle,
        },
        traces,
        diagnostics: DiagnosticsOut {
            converged: d.converged,
            cycles: d.cycles,
            periodicity_residual: d.periodicity_residual,
            wall_ms: 0.0,
            crank_step_deg: d.crank_step_deg,
            max_crank_step_deg: d.max_crank_step_deg,
            steps_per_cycle: d.steps_per_cycle,
            failed_steps: d.failed_steps,
            fallback_steps: d.fallback_steps,
            max_mass_balance_residual: d.max_mass_balance_residual,
            max_load_residual: d.max_load_residual,
            newton_iterations: d.newton_iterations,
            mean_newton_iterations_per_step: d.mean_newton_iterations_per_step,
            gas_mass_balance_residual: d.gas_mass_balance_residual,
            gas_failed_steps: d.gas_failed_steps,
            max_coupling_iterations: d.max_coupling_iterations,
            max_coupling_residual: d.max_coupling_residual,
            orbit_cycles: d.orbit_cycles,
            friction_aiding_steps: d.friction_aiding_steps,
            friction_aiding_work_share: d.friction_aiding_work_share,
            failed_work_share: d.failed_work_share,
            valid: d.valid,
            non_finite: Vec::new(),
            pack_failed_steps: d.pack_failed_steps,
            pack_max_mass_balance_residual: d.pack_max_mass_balance_residual,
            liner_oil: d.liner_oil.map(|l| {
                let mg = 1e6 * r.case.ring.face_length(r.case.geometry.bore_m);
                LinerOilOut {
                    laid_mg_per_cycle: l.laid_kg_per_m * mg,
                    met_mg_per_cycle: l.met_kg_per_m * mg,
                    taken_mg_per_cycle: l.taken_kg_per_m * mg,
                    left_mg_per_cycle: l.left_kg_per_m * mg,
                    to_top_land_mg_per_cycle: l.to_top_land_kg_per_m * mg,
                    to_rings_below_mg_per_cycle: l.to_rings_below_kg_per_m * mg,
                    liner_residual: l.liner_residual,
                    ring_residual: l.ring_residual,
                }
            }),
        },
        engine: None,
        circumferential: out
            .circumferential
            .as_ref()
            .map(|c| circumferential_out(c, &out.steps, r.include_traces)),
        pack: pack::rings_out(ps, &r.case.pack_lands),
    }
}

/// Resolve, run and report: the whole evaluation of one request. The response's
/// `diagnostics.wall_ms` is 0: the caller, who owns the clock, fills it in (the
/// core does no timing, so that its output stays bit-identical).
pub fn evaluate(req: &EvalRequest) -> Result<EvalResponse, InputError> {
    evaluate_within(req, f64::INFINITY)
}

/// The work of evaluating `req` (resolved as `r`), in the units of
/// [`crate::cycle::work_estimate`]: an engine evaluation runs up to three
/// cylinder modes.
pub fn work_estimate(req: &EvalRequest, r: &Resolved) -> f64 {
    let modes = if req.operating.as_ref().is_some_and(|o| o.engine.is_some()) {
        3.0
    } else {
        1.0
    };
    modes * crate::cycle::work_estimate(&r.case)
}

/// Refuse a request whose [`work_estimate`] is above `max_work`: an error that
/// names the solver settings, the estimate and the limit.
pub fn check_work(req: &EvalRequest, r: &Resolved, max_work: f64) -> Result<(), InputError> {
    let w = work_estimate(req, r);
    if w <= max_work {
        return Ok(());
    }
    Err(InputError {
        field: "solver".into(),
        value: Some(format!("{w:.3e}")),
        allowed: format!("a work estimate of at most {max_work:.3e}"),
        message: format!(
            "the solver settings ask for about {w:.3e} units of work (max_cycles x crank \
             steps x axial nodes x (1 + nodes/250) for each ring face, plus the gas \
             sub-steps); this service \
             takes at most {max_work:.3e} per evaluation: fewer solver.axial_nodes, \
             solver.max_cycles or (2d) solver.circumferential_nodes, or a coarser \
             solver.crank_step_deg"
        ),
    })
}

/// As [`evaluate`], refusing (before it runs) a request whose work estimate is
/// above `max_work` (see [`check_work`]), and stopping one whose work done
/// passes it ([`crate::cycle::Budget`]: an error naming the work done and the
/// limit).
pub fn evaluate_within(req: &EvalRequest, max_work: f64) -> Result<EvalResponse, InputError> {
    evaluate_from(req, max_work, None).map(|(resp, _)| resp)
}

/// As [`evaluate_within`], the cycle of the request's own cylinder mode started
/// from `start` (the periodic state of a nearby design: [`crate::cycle::run_from`],
/// which runs cold where the state does not fit the case); also the state the
/// cycle ended in, where it ended periodic or in an orbit. The answer is as valid
/// as a cold one (periodicity is judged on the new design's own cycles) and
/// differs from it within the periodicity tolerance. An engine's other modes run
/// cold.
pub fn evaluate_from(
    req: &EvalRequest,
    max_work: f64,
    start: Option<&crate::cycle::CycleState>,
) -> Result<(EvalResponse, Option<crate::cycle::CycleState>), InputError> {
    evaluate_with(req, &Budget::new(max_work), start).map_err(EvalError::into_input)
}

/// Why an evaluation gave no response.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    /// The request is at fault: a field (its value and allowed range), or work
    /// beyond the budget's limit, estimated before the run ([`check_work`]) or
    /// counted during it ([`work_error`]).
    Input(InputError),
    /// The budget's flag stopped the run (the caller's client went away, or its
    /// wall-clock limit passed): there is no response.
    Cancelled,
}

impl From<InputError> for EvalError {
    fn from(e: InputError) -> Self {
        EvalError::Input(e)
    }
}

impl From<Stop> for EvalError {
    fn from(s: Stop) -> Self {
        match s {
            Stop::Cancelled => EvalError::Cancelled,
            Stop::OverBudget { done, max_work } => EvalError::Input(work_error(done, max_work)),
        }
    }
}

impl EvalError {
    /// The input error of a run without a flag (which cannot be cancelled; were
    /// it, the error says so).
    fn into_input(self) -> InputError {
        match self {
            EvalError::Input(e) => e,
            EvalError::Cancelled => InputError {
                field: String::new(),
                value: None,
                allowed: "an evaluation run to its end".into(),
                message: Stop::Cancelled.to_string(),
            },
        }
    }
}

/// The error of a run stopped when its work done, `done`, passed `max_work`:
/// the estimate allowed it, the solve did not behave as the estimate assumes
/// (failed steps, fallbacks, every coupling pass and cycle allowed).
pub fn work_error(done: f64, max_work: f64) -> InputError {
    InputError {
        field: "solver".into(),
        value: Some(format!("{done:.3e}")),
        allowed: format!("at most {max_work:.3e} units of work done"),
        message: format!(
            "the evaluation was stopped after {done:.3e} units of work, past this service's \
             limit (max_work) of {max_work:.3e}: its solve does not converge as the work \
             estimate assumes (failed or fallback steps, every coupling pass, every cycle of \
             solver.max_cycles); a design or solver settings that converge, or fewer \
             solver.max_cycles"
        ),
    }
}

/// As [`evaluate_from`], under `budget`: refused before it runs where the work
/// estimate passes the budget's limit, stopped within a step (no response)
/// where the work done passes it or the budget's flag is set. Where it is not
/// stopped the response is [`evaluate_from`]'s, bit for bit.
pub fn evaluate_with(
    req: &EvalRequest,
    budget: &Budget,
    start: Option<&crate::cycle::CycleState>,
) -> Result<(EvalResponse, Option<crate::cycle::CycleState>), EvalError> {
    let r = crate::request::resolve(req)?;
    check_work(req, &r, budget.max_work())?;
    // (A batch's later requests, once its flag is set, do not start.)
    budget.check()?;
    let out = crate::cycle::run_within(&r.case, start, budget)?;
    let mut resp = response(&r, &out);
    mark_non_finite(&mut resp);
    if req.operating.as_ref().is_some_and(|o| o.engine.is_some()) {
        let (engine, failed_elsewhere) = evaluate_engine(req, &r, &resp, budget)?;
        // The engine's figures are only as good as its worst mode.
        let d = &mut resp.diagnostics;
        d.valid &= engine.modes.iter().all(|m| m.valid);
        d.converged &= engine.modes.iter().all(|m| m.converged);
        d.failed_steps += failed_elsewhere;
        resp.engine = Some(engine);
        mark_non_finite(&mut resp);
    }
    Ok((resp, out.state))
}

/// Name every figure of `resp` that is not finite in its diagnostics
/// (`non_finite`); a response with one is neither valid nor converged.
fn mark_non_finite(resp: &mut EvalResponse) {
    let names = non_finite(resp);
    let d = &mut resp.diagnostics;
    d.valid &= names.is_empty();
    d.converged &= names.is_empty();
    d.non_finite = names;
}

/// The paths of the figures of `resp` that are not finite numbers: the
/// summary's, the diagnostics' (residuals, shares, the liner oil's), the
/// traces', the `2d` figures', the engine's and its modes'.
pub fn non_finite(resp: &EvalResponse) -> Vec<String> {
    let mut out = Vec::new();
    let mut note = |path: String, finite: bool| {
        if !finite {
            out.push(path);
        }
    };
    for (name, v) in summary_figures(&resp.summary) {
        note(format!("summary.{name}"), v.is_finite());
    }
    for (name, v) in resp.diagnostics.figures() {
        note(format!("diagnostics.{name}"), v.is_none_or(f64::is_finite));
    }
    if let Some(t) = &resp.traces {
        for (name, col) in t.columns() {
            note(format!("traces.{name}"), col.iter().all(|x| x.is_finite()));
        }
        if let Some(col) = &t.oil_evaporation_mg_per_s {
            note(
                "traces.oil_evaporation_mg_per_s".into(),
                col.iter().all(|x| x.is_finite()),
            );
        }
        for (k, ring) in t.pack.iter().enumerate() {
            for (name, col) in ring.columns() {
                note(
                    format!("traces.pack[{k}].{name}"),
                    col.iter().all(|x| x.is_finite()),
                );
            }
        }
    }
    for (k, ring) in resp.pack.iter().enumerate() {
        for (name, v) in ring.figures() {
            note(format!("pack[{k}].{name}"), v.is_finite());
        }
    }
    if let Some(c) = &resp.circumferential {
        for (name, v) in c.figures() {
            note(format!("circumferential.{name}"), v.is_finite());
        }
    }
    if let Some(e) = &resp.engine {
        for (name, v) in e.figures() {
            note(format!("engine.{name}"), v.is_none_or(f64::is_finite));
        }
        for (k, m) in e.modes.iter().enumerate() {
            for (name, v) in summary_figures(&m.summary) {
                note(format!("engine.modes[{k}].summary.{name}"), v.is_finite());
            }
        }
    }
    out
}

/// The computed figures of a summary, by name (those not computed left out).
fn summary_figures(s: &SummaryOut) -> impl Iterator<Item = (&'static str, f64)> + '_ {
    SummaryField::ALL
        .iter()
        .filter_map(move |&f| s.get(f).map(|v| (f.name(), v)))
}

/// A cylinder mode's run: converged, valid, failed steps.
type ModeVerdict = (bool, bool, usize);

/// The engine of `req`: every cylinder mode it runs in, summed.
///
/// * Normal engine (no cylinder deactivated): n times the normal cylinder.
/// * CDA engine: n_a active and n_d deactivated cylinders (engine::cda: the
///   active cylinders' pressure closes the indicated work balance at equal brake
///   output). Fuel-flow model: the active cylinders' fuel per cycle (their
///   charge at IVC), plus the fuel that makes good the change of ring losses
///   against the normal engine at the active cylinders' fuel per unit of
///   indicated work, so that both engines deliver the same brake power:
///   m_f = n_a m_f,a f + (sum of ring losses under CDA - n P_ring,n) (m_f / W_i)_a.
/// * Emissions: the fuel of each firing mode times its indices (the indices
///   include the crevice HC; the ring-attributable figures are the cylinders').
///
/// `first` is the response of the request's own mode, reused where it is one of
/// the modes needed; the other modes run under `budget` too. Also the failed
/// steps of the modes other than the request's own.
fn evaluate_engine(
    req: &EvalRequest,
    r: &Resolved,
    first: &EvalResponse,
    budget: &Budget,
) -> Result<(EngineOut, usize), EvalError> {
    use crate::request::CylinderModeInput as M;
    let op = req.operating.clone().unwrap_or_default();
    let own = r.mode;
    // The engine as the request's own mode resolved it (a CDA mode without
    // `deactivated` takes the preset's).
    let (cylinders, deactivated) = (r.engine.cylinders, r.engine.deactivated);
    // Run one mode (or reuse the request's own): its converged, valid and
    // failed steps (0 for the own mode, counted already).
    let run_mode = |m: M| -> Result<(Resolved, SummaryOut, ModeVerdict), EvalError> {
        let mut q = req.clone();
        let mut o = op.clone();
        o.cylinder_mode = Some(m);
        q.operating = Some(o);
        q.include_traces = Some(false);
        let rr = crate::request::resolve(&q)?;
        if m == own {
            let d = &first.diagnostics;
            return Ok((rr, first.summary, (d.converged, d.valid, 0)));
        }
        let out = crate::cycle::run_within(&rr.case, None, budget)?;
        let mut resp = response(&rr, &out);
        mark_non_finite(&mut resp);
        let d = &resp.diagnostics;
        Ok((rr, resp.summary, (d.converged, d.valid, d.failed_steps)))
    };
    let loss = |s: &SummaryOut| s.total_loss_power_w.unwrap_or(s.friction_power_w);
    let leak = |s: &SummaryOut| s.gas_leakage_power_w.unwrap_or(0.0);
    let pack = |s: &SummaryOut| s.pack_friction_power_w;
    let cycles_per_h = r.case.speed_rpm * 60.0 / (r.case.geometry.strokes.cycle_deg() / 360.0);
    let fuel_of = |rr: &Resolved| rr.case.emissions.as_ref().map(|x| x.fuel_per_cycle_kg);
    let ei = |s: &SummaryOut| (s.ei_co_g_per_kg, s.ei_hc_g_per_kg, s.ei_nox_g_per_kg);
    let (normal_r, normal_s, normal_ok) = run_mode(M::Normal)?;
    let n = cylinders as f64;
    if deactivated == 0 {
        let fuel_kg_h = fuel_of(&normal_r).map(|f| n * f * cycles_per_h);
        let (co, hc, nox) = ei(&normal_s);
        let per = |x: Option<f64>| fuel_kg_h.and_then(|f| x.map(|i| f * i));
        let engine = EngineOut {
            cylinders,
            deactivated,
            total_loss_power_w: n * loss(&normal_s),
            friction_power_w: n * normal_s.friction_power_w,
            gas_leakage_power_w: n * leak(&normal_s),
            pack_friction_power_w: n * pack(&normal_s),
            pack_total_loss_power_w: n * (pack(&normal_s) + leak(&normal_s)),
            fuel_g_per_h: fuel_kg_h.map(|f| f * 1e3),
            co_g_per_h: per(co),
            hc_g_per_h: per(hc),
            nox_g_per_h: per(nox),
            modes: vec![ModeOut {
                mode: M::Normal,
                cylinders,
                summary: normal_s,
                converged: normal_ok.0,
                valid: normal_ok.1,
            }],
        };
        return Ok((engine, normal_ok.2));
    }
    let (active_r, active_s, active_ok) = run_mode(M::CdaActive)?;
    let (_, deact_s, deact_ok) = run_mode(M::CdaDeactivated)?;
    let (n_a, n_d) = ((cylinders - deactivated) as f64, deactivated as f64);
    let total = n_a * loss(&active_s) + n_d * loss(&deact_s);
    let fuel_kg_h = match (fuel_of(&active_r), active_r.case.emissions.as_ref()) {
        (Some(f), Some(x)) => {
            let extra_kg_s = (total - n * loss(&normal_s)) * x.fuel_per_work_kg_j;
            Some(n_a * f * cycles_per_h + extra_kg_s * 3600.0)
        }
        _ => None,
    };
    let (co, hc, nox) = ei(&active_s);
    let per = |x: Option<f64>| fuel_kg_h.and_then(|f| x.map(|i| f * i));
    let engine = EngineOut {
        cylinders,
        deactivated,
        total_loss_power_w: total,
        friction_power_w: n_a * active_s.friction_power_w + n_d * deact_s.friction_power_w,
        gas_leakage_power_w: n_a * leak(&active_s) + n_d * leak(&deact_s),
        pack_friction_power_w: n_a * pack(&active_s) + n_d * pack(&deact_s),
        pack_total_loss_power_w: n_a * (pack(&active_s) + leak(&active_s))
            + n_d * (pack(&deact_s) + leak(&deact_s)),
        fuel_g_per_h: fuel_kg_h.map(|f| f * 1e3),
        co_g_per_h: per(co),
        hc_g_per_h: per(hc),
        nox_g_per_h: per(nox),
        modes: vec![
            ModeOut {
                mode: M::Normal,
                cylinders: 0,
                summary: normal_s,
                converged: normal_ok.0,
                valid: normal_ok.1,
            },
            ModeOut {
                mode: M::CdaActive,
                cylinders: cylinders - deactivated,
                summary: active_s,
                converged: active_ok.0,
                valid: active_ok.1,
            },
            ModeOut {
                mode: M::CdaDeactivated,
                cylinders: deactivated,
                summary: deact_s,
                converged: deact_ok.0,
                valid: deact_ok.1,
            },
        ],
    };
    Ok((engine, normal_ok.2 + active_ok.2 + deact_ok.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_that_is_not_finite_is_named_and_makes_the_response_not_valid() {
        let q = EvalRequest {
            solver: Some(crate::request::SolverInput {
                gas_model: Some(crate::request::GasModelInput::Uncoupled),
                ..Default::default()
            }),
            include_traces: Some(true),
            ..Default::default()
        };
        let mut resp = evaluate(&q).unwrap();
        assert!(resp.diagnostics.valid && resp.diagnostics.non_finite.is_empty());
        resp.summary.fmep_kpa = f64::NAN;
        resp.summary.min_film_um = f64::INFINITY;
        if let Some(t) = &mut resp.traces {
            t.friction_n[3] = f64::NAN;
        }
        mark_non_finite(&mut resp);
        let d = &resp.diagnostics;
        assert_eq!(
            d.non_finite,
            [
                "summary.fmep_kpa",
                "summary.min_film_um",
                "traces.friction_n"
            ]
        );
        assert!(!d.valid && !d.converged);
        // The figures not computed (null by design: the gas figures here) are
        // not named.
        assert!(resp.summary.blowby_l_per_min.is_none());
    }

    #[test]
    fn an_engine_is_valid_only_where_every_mode_is() {
        let q = EvalRequest {
            operating: Some(crate::request::OperatingInput {
                engine: Some(crate::request::EngineInput {
                    cylinders: Some(4),
                    deactivated: Some(2),
                }),
                ..Default::default()
            }),
            ..Default::default()
        };
        let mut resp = evaluate(&q).unwrap();
        assert!(resp.diagnostics.valid);
        let e = resp.engine.as_mut().unwrap();
        e.modes[2].summary.friction_power_w = f64::NAN;
        e.friction_power_w = f64::NAN;
        mark_non_finite(&mut resp);
        assert_eq!(
            resp.diagnostics.non_finite,
            [
                "engine.friction_power_w",
                "engine.modes[2].summary.friction_power_w"
            ]
        );
        assert!(!resp.diagnostics.valid);
    }
}
