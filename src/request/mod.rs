//! The evaluation request: parsing, defaults from the preset, validation, and the
//! conversion from boundary units to the SI [`Case`].
//!
//! Every field is optional and defaults from the preset. Unknown fields are
//! rejected. Every value is checked where it enters; an [`InputError`] names the
//! field (as a JSON path), the value and the allowed range.

mod circumferential;
mod design;
mod emissions;
mod engine;
mod error;
mod object;
mod oil;
mod operating;
mod pack;
pub mod range;
mod solver;
mod trace;

pub use circumferential::{
    DEFAULT_CIRCUMFERENTIAL_NODES, DEFAULT_FILM_2D_CRANK_DEG, MAX_BORE_ORDERS,
    STATIONS_PER_WAVELENGTH,
};
pub use engine::EngineConfig;
pub use error::InputError;
pub use range::Range;

use crate::engine::{Geometry, Strokes};
use crate::model::{Case, GasRule, Surfaces};
use crate::presets::{self, OilProperties, Preset};
use serde::{Deserialize, Serialize};

/// Declares [`DesignInput`], [`ResolvedDesign`] and [`DesignField`] from one list
/// of the ring design variables (name, unit, doc written once).
macro_rules! design {
    ($($(#[$doc:meta])* $field:ident => $variant:ident,)*) => {
        /// The ring design variables, boundary units; unset fields from the preset.
        #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        #[serde(deny_unknown_fields, remote = "Self")]
        pub struct DesignInput {
            $($(#[$doc])* pub $field: Option<f64>,)*
        }

        /// The design as resolved (request over preset), boundary units.
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        pub struct ResolvedDesign {
            $($(#[$doc])* pub $field: f64,)*
        }

        /// A ring design variable, by name: what an optimiser varies and a
        /// sensitivity is taken to (serde: the field's name).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
        #[serde(rename_all = "snake_case")]
        pub enum DesignField {
            $($(#[$doc])* $variant,)*
        }

        impl DesignField {
            /// Every design variable, in the order of [`DesignInput`]'s fields.
            pub const ALL: &'static [DesignField] = &[$(DesignField::$variant,)*];

            /// The field's name (as on the wire).
            pub fn name(self) -> &'static str {
                match self {
                    $(DesignField::$variant => stringify!($field),)*
                }
            }
        }

        impl DesignInput {
            /// The requested value of `field`, if given.
            pub fn get(&self, field: DesignField) -> Option<f64> {
                match field {
                    $(DesignField::$variant => self.$field,)*
                }
            }

            /// Request `value` for `field`.
            pub fn set(&mut self, field: DesignField, value: f64) {
                match field {
                    $(DesignField::$variant => self.$field = Some(value),)*
                }
            }
        }

        impl ResolvedDesign {
            /// The resolved value of `field`.
            pub fn get(&self, field: DesignField) -> f64 {
                match field {
                    $(DesignField::$variant => self.$field,)*
                }
            }

            /// Every field given, as a request.
            pub fn input(&self) -> DesignInput {
                DesignInput { $($field: Some(self.$field),)* }
            }
        }
    };
}

impl std::fmt::Display for DesignField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

design! {
    /// Barrel apex offset from the face centre [um], + toward the chamber.
    barrel_offset_um => BarrelOffsetUm,
    /// Axial height [mm].
    axial_height_mm => AxialHeightMm,
    /// Tangential tension [N].
    tension_n => TensionN,
    /// Cold end gap [mm] (the gap as cut and measured in the ring's check gauge;
    /// the running gap is `summary.hot_end_gap_mm`).
    end_gap_mm => EndGapMm,
    /// Crown height [um].
    crown_height_um => CrownHeightUm,
    /// Second ring: tangential tension [N].
    second_ring_tension_n => SecondRingTensionN,
    /// Second ring: end gap in the running engine [mm].
    second_ring_hot_gap_mm => SecondRingHotGapMm,
    /// Oil ring: tangential tension of ring and expander [N] (the marine
    /// engine: of rings 3 and 4, each).
    oil_ring_tension_n => OilRingTensionN,
    /// Oil ring: end gap in the running engine [mm] (the marine engine: the gas
    /// model's one orifice for rings 3 and 4).
    oil_ring_hot_gap_mm => OilRingHotGapMm,
}

/// A pressure trace in boundary units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct TraceInput {
    /// Crank angles [deg], ascending, within one cycle.
    pub crank_deg: Vec<f64>,
    /// Absolute pressures [bar].
    pub pressure_bar: Vec<f64>,
}

/// Liner temperature: a number (uniform), `{top, bottom}` (linear along the stroke)
/// or `{position_mm, temperature}` (a table against the ring's distance below its
/// TDC position), all in deg C.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum LinerInput {
    /// Uniform [deg C].
    Uniform(f64),
    /// Linear from the top (ring at TDC) to the bottom (ring at BDC) [deg C].
    Linear(LinearLiner),
    /// Table [mm, deg C].
    Table(TableLiner),
}

/// Linear liner temperature [deg C].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct LinearLiner {
    /// At the ring's TDC position.
    pub top: f64,
    /// At the ring's BDC position.
    pub bottom: f64,
}

/// Tabulated liner temperature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct TableLiner {
    /// Ring distance below its TDC position [mm], ascending.
    pub position_mm: Vec<f64>,
    /// Temperature [deg C].
    pub temperature: Vec<f64>,
}

/// Oil: a name or explicit properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum OilInput {
    /// `sae10w40` or `sae20w40` (seed 001 Table 4).
    Named(String),
    /// Explicit properties; unset ones default from the preset's oil.
    Properties(OilProperties),
}

/// The operating point, boundary units.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct OperatingInput {
    /// Engine speed [rpm].
    pub speed_rpm: Option<f64>,
    /// Lubricant.
    pub oil: Option<OilInput>,
    /// Liner temperature [deg C].
    pub liner_temperature_c: Option<LinerInput>,
    /// Measured cylinder pressure; replaces the built-in model.
    pub pressure_trace: Option<TraceInput>,
    /// Built-in model: peak fired pressure [bar].
    pub peak_pressure_bar: Option<f64>,
    /// Built-in model: intake (or scavenge) pressure [bar].
    pub intake_pressure_bar: Option<f64>,
    /// Oil film on the liner ahead of the ring [um]; absent = fully flooded.
    pub oil_supply_um: Option<f64>,
    /// With `oil_supply_um`: `uniform` (default: the ring meets that layer on
    /// every stroke) or `tracked` (it meets it on the downstrokes, and on the
    /// upstrokes what it left itself, per liner position).
    pub liner_oil: Option<LinerOilInput>,
    /// Uncoupled gas rule: fraction of the cylinder pressure's excess over the
    /// crankcase that acts below the ring [-].
    pub below_ring_pressure_fraction: Option<f64>,
    /// Crankcase pressure [bar]; on a two-stroke, the scavenge space below the
    /// piston (default: the intake pressure).
    pub crankcase_pressure_bar: Option<f64>,
    /// A below-ring pressure trace instead of the fraction.
    pub below_ring_pressure_trace: Option<TraceInput>,
    /// Running temperature of the top ring, for its thermal gap closure [deg C].
    pub ring_temperature_c: Option<f64>,
    /// Piston temperature, the temperature of the gas in the ring pack [deg C].
    pub piston_temperature_c: Option<f64>,
    /// The motored trace that goes with a measured `pressure_trace` (for the mass
    /// fraction burnt; the built-in model makes its own).
    pub motored_pressure_trace: Option<TraceInput>,
    /// Air-fuel ratio [-] (spark ignition; or `equivalence_ratio`).
    pub afr: Option<f64>,
    /// Equivalence ratio AFR_stoich / AFR [-] (or `afr`).
    pub equivalence_ratio: Option<f64>,
    /// Spark retard from MBT timing [deg] (0 = at MBT).
    pub mbtd_deg: Option<f64>,
    /// Exhaust gas recirculation [% of the charge mass].
    pub egr_percent: Option<f64>,
    /// Residual gas fraction of the charge [-].
    pub residual_gas_fraction: Option<f64>,
    /// `normal` (default), `cda_active` (a firing cylinder of an engine under
    /// cylinder deactivation) or `cda_deactivated` (a shut one).
    pub cylinder_mode: Option<CylinderModeInput>,
    /// The engine: its cylinders and how many are deactivated. With it, the
    /// evaluation covers the engine (`engine` in the response).
    pub engine: Option<EngineInput>,
    /// Out-of-roundness of the bore (Fourier orders of its radius); needs
    /// `solver.fidelity = 2d`. Absent: a round bore.
    pub bore_distortion: Option<Vec<BoreOrderInput>>,
}

/// One Fourier order of the bore's distortion, boundary units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct BoreOrderInput {
    /// Order k (2 to 12).
    pub order: u32,
    /// Amplitude of the radius [um] (where the ring sits at top dead centre when
    /// `amplitude_bdc_um` is given; everywhere otherwise).
    pub amplitude_um: f64,
    /// Amplitude where the ring sits at bottom dead centre [um]; between the two
    /// it varies linearly with the ring's depth. Absent: the same as
    /// `amplitude_um` (a distortion uniform along the bore).
    pub amplitude_bdc_um: Option<f64>,
    /// Phase [deg]: the angle of a lobe from the ring's gap.
    pub phase_deg: Option<f64>,
}

/// Cylinder modes (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CylinderModeInput {
    /// All cylinders fire.
    Normal,
    /// A firing cylinder under CDA: it carries the shut cylinders' load.
    CdaActive,
    /// A shut cylinder: valves closed, the trapped charge a gas spring.
    CdaDeactivated,
}

/// The engine around the cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct EngineInput {
    /// Cylinders (1-32; default: the preset's).
    pub cylinders: Option<u32>,
    /// Deactivated cylinders (0 to cylinders - 1; default: the preset's CDA).
    pub deactivated: Option<u32>,
}

/// Solver settings, boundary units.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct SolverInput {
    /// Crank step at the dead centres [deg].
    pub crank_step_deg: Option<f64>,
    /// Crank step at mid-stroke [deg] (the grid is fine at the dead centres and
    /// coarse at mid-stroke); default [`DEFAULT_MID_STROKE_STEP_RATIO`] times
    /// `crank_step_deg`; equal to it for a uniform grid.
    pub max_crank_step_deg: Option<f64>,
    /// Nodes across the ring face.
    pub axial_nodes: Option<usize>,
    /// `jfo` (default), `reynolds`, `half_sommerfeld`, `open`.
    pub cavitation: Option<CavitationInput>,
    /// `exact` (default), `polynomial`, `power_law`.
    pub asperity_model: Option<AsperityInput>,
    /// Cycles allowed to reach periodicity (default [`DEFAULT_MAX_CYCLES`]).
    pub max_cycles: Option<usize>,
    /// Periodicity tolerance (relative).
    pub periodic_tolerance: Option<f64>,
    /// A fixed cavitation pressure [kPa, absolute], in place of the gas-aware
    /// cavity (a closed cavity at atmospheric pressure, one open to a ring edge
    /// at that edge's gas pressure).
    pub cavitation_pressure_kpa: Option<f64>,
    /// `coupled` (default: the ring-pack gas-flow model) or `uncoupled` (the
    /// pressure rule without gas flow).
    pub gas_model: Option<GasModelInput>,
    /// Largest sub-step of the gas model [deg].
    pub gas_substep_deg: Option<f64>,
    /// `1d` (default: an axisymmetric film) or `2d` (the film at stations around
    /// the ring, the ring bent by the bore it sits in).
    pub fidelity: Option<FidelityInput>,
    /// `2d`: film stations around the ring.
    pub circumferential_nodes: Option<usize>,
    /// `2d`: crank angles [deg] at which the circumferential film is reported.
    pub film_2d_crank_deg: Option<Vec<f64>>,
}

/// Fidelity names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub enum FidelityInput {
    /// Axisymmetric film.
    #[serde(rename = "1d")]
    OneD,
    /// Film at stations around the ring, with the ring's conformability.
    #[serde(rename = "2d")]
    TwoD,
}

/// Gas model names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum GasModelInput {
    /// The ring-pack gas-flow model.
    Coupled,
    /// The uncoupled pressure rule.
    Uncoupled,
}

/// How the oil on the liner is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum LinerOilInput {
    /// The supply layer on every stroke.
    Uniform,
    /// The supply on the downstrokes, the ring's own oil on the upstrokes.
    Tracked,
}

/// Cavitation option names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum CavitationInput {
    /// Mass-conserving JFO.
    Jfo,
    /// Swift-Stieber.
    Reynolds,
    /// Half-Sommerfeld.
    HalfSommerfeld,
    /// Open cavitation: separation without reformation.
    Open,
}

/// Asperity model names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum AsperityInput {
    /// Exact Greenwood-Tripp integrals.
    Exact,
    /// Seed 000 eq 11 and 13.
    Polynomial,
    /// Seed 001 eq 21.
    PowerLaw,
}

/// One evaluation request (`ringpack eval`, `POST /v1/evaluations`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct EvalRequest {
    /// Preset name (default `turnbull2021-si`).
    pub preset: Option<String>,
    /// Design; unset fields from the preset.
    pub design: Option<DesignInput>,
    /// Operating point; unset fields from the preset.
    pub operating: Option<OperatingInput>,
    /// Solver settings.
    pub solver: Option<SolverInput>,
    /// Return the traces over the cycle.
    pub include_traces: Option<bool>,
}

/// Isentropic exponent of the ring-pack gas (burnt gas near the piston's
/// temperature) [-].
pub const GAS_GAMMA: f64 = 1.35;
/// Intake charge temperature of the built-in pressure model and of the trapped
/// charge's mass [K].
pub const INTAKE_TEMPERATURE_K: f64 = 320.0;
/// Gas constant of the charge (air) [J/(kg K)].
pub(crate) const CHARGE_GAS_CONSTANT: f64 = 287.0;
/// Gas constant of the ring-pack gas [J/(kg K)].
pub const GAS_CONSTANT: f64 = 287.0;

/// A request resolved against its preset and converted to SI.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The preset's name.
    pub preset: &'static str,
    /// The design used.
    pub design: ResolvedDesign,
    /// The cylinder's mode.
    pub mode: CylinderModeInput,
    /// The engine around the cylinder (resolved once: the engine sums read it).
    pub engine: EngineConfig,
    /// The solver case.
    pub case: Case,
    /// Whether traces were asked for.
    pub include_traces: bool,
}

/// Resolve a parsed request against its preset, validate it and build the case.
pub fn resolve(req: &EvalRequest) -> Result<Resolved, InputError> {
    resolve_with(req, true)
}

/// As [`resolve`], every field checked, but the `2d` conformity table left for
/// the cycle to build (it is 65 contact problems, ~0.1 s): for checking a request
/// and estimating its work without running it. A request that passes here may
/// still fail in [`resolve`] if the ring's contact with its bore cannot be
/// solved.
pub fn resolve_deferred(req: &EvalRequest) -> Result<Resolved, InputError> {
    resolve_with(req, false)
}

/// The request's preset (default `turnbull2021-si`).
fn preset_of(req: &EvalRequest) -> Result<Preset, InputError> {
    let name = req.preset.as_deref().unwrap_or("turnbull2021-si");
    presets::find(name).ok_or_else(|| {
        InputError::other(
            "preset",
            Some(format!("\"{name}\"")),
            &presets::PRESET_NAMES.join(", "),
            format!(
                "preset = \"{name}\" is not a preset; allowed: {}",
                presets::PRESET_NAMES.join(", ")
            ),
        )
    })
}

/// The preset's engine geometry in SI.
fn geometry_of(preset: &Preset) -> Result<Geometry, InputError> {
    let strokes = if preset.strokes == 2 {
        Strokes::Two
    } else {
        Strokes::Four
    };
    Geometry::new(
        preset.bore_mm * 1e-3,
        preset.crank_radius_mm * 1e-3,
        preset.rod_length_mm * 1e-3,
        preset.combustion.compression_ratio,
        strokes,
    )
    .map_err(|e| InputError::other("preset", None, "", e.to_string()))
}

/// The preset's surfaces in SI.
fn surfaces_of(preset: &Preset) -> Surfaces {
    let p = preset.surfaces;
    Surfaces {
        sigma_ring_m: p.ring_roughness_um * 1e-6,
        sigma_liner_m: p.liner_roughness_um * 1e-6,
        xi_kappa_sigma: p.xi_kappa_sigma,
        sigma_over_kappa: p.sigma_over_kappa,
        ring_modulus_pa: p.ring_modulus_gpa * 1e9,
        ring_poisson: p.ring_poisson,
        liner_modulus_pa: p.liner_modulus_gpa * 1e9,
        liner_poisson: p.liner_poisson,
        boundary_shear_coefficient: p.boundary_shear_coefficient,
    }
}

/// Resolve the request section by section, in the order its errors are reported
/// in: design, operating point (speed, oil, cylinder and engine, liner, pressure,
/// oil on the liner, below the ring), ring pack, emissions, solver, `2d`.
fn resolve_with(req: &EvalRequest, build_table: bool) -> Result<Resolved, InputError> {
    let preset = preset_of(req)?;
    let op = req.operating.clone().unwrap_or_default();
    let sv = req.solver.clone().unwrap_or_default();
    let geometry = geometry_of(&preset)?;
    let cycle_deg = geometry.strokes.cycle_deg();
    let design = design::resolve_design(&req.design.unwrap_or_default(), &preset)?;
    let speed = range::SPEED_RPM.check(op.speed_rpm.unwrap_or(preset.operating.speed_rpm))?;
    let (lubricant, volatile_boiling_k) = oil::resolve_oil(&preset, op.oil.as_ref())?;
    let cylinder = engine::resolve_cylinder(&op, &preset, &geometry)?;
    let liner_temperature =
        operating::liner_temperature(&op, &preset, &geometry, &cylinder, &lubricant)?;
    let (mut cylinder_pressure, mut motored_pressure) =
        operating::cylinder_pressure(&op, &cylinder, cycle_deg)?;
    let (oil_supply_m, liner_oil_tracked) = operating::liner_oil(&op)?;
    let below = operating::below_ring(&op, &preset, cycle_deg)?;
    let pack::Pack {
        ring,
        pack,
        lands: pack_lands,
    } = pack::resolve_pack(&op, &preset, &design, &liner_temperature, &geometry)?;
    let deactivated = cylinder.mode == CylinderModeInput::CdaDeactivated;
    let mut trapped_charge = None;
    if deactivated && op.pressure_trace.is_none() {
        let (spring, charge) = pack::trapped_charge(
            &pack,
            &geometry,
            speed,
            below.crankcase_bar,
            &cylinder.engine,
            &lubricant,
        )?;
        cylinder_pressure = spring;
        motored_pressure = None;
        trapped_charge = Some(charge);
    }
    // Who pays for the ring's losses: the cylinder itself, or for a shut one the
    // firing cylinders of the engine.
    let payer = match (cylinder.mode, &cylinder.active) {
        (CylinderModeInput::CdaDeactivated, Some(a)) => a.cycles.fired.clone(),
        _ => cylinder_pressure.clone(),
    };
    let emissions = emissions::resolve_emissions(
        &op,
        &preset,
        &geometry,
        &cylinder_pressure,
        motored_pressure,
        &payer,
        cylinder.active.as_ref().map(|a| a.residual_gas_fraction),
        !deactivated,
    )?;
    let solver = solver::resolve_solver(&sv, &preset)?;
    let evaporation = (sv.fidelity != Some(FidelityInput::TwoD))
        .then(|| pack::evaporation(&preset, volatile_boiling_k, &geometry, &cylinder_pressure));
    let circumferential = circumferential::resolve_circumferential(
        &sv,
        &op,
        &preset,
        &ring,
        cycle_deg,
        geometry.bore_m,
    )?;
    let crankcase_pressure_pa = below.crankcase_bar * 1e5;
    let gas = match sv.gas_model.unwrap_or(GasModelInput::Coupled) {
        GasModelInput::Coupled => GasRule::Coupled {
            pack: Box::new(pack),
            crankcase_pressure_pa,
        },
        GasModelInput::Uncoupled => GasRule::Uncoupled {
            below_fraction: below.fraction,
            crankcase_pressure_pa,
            below_trace: below.trace,
        },
    };
    let case = Case {
        geometry,
        speed_rpm: speed,
        cylinder_pressure,
        liner_temperature,
        lubricant,
        profile: design.profile,
        ring,
        pack_lands,
        surfaces: surfaces_of(&preset),
        gas,
        oil_supply_m,
        liner_oil_tracked,
        solver,
        evaporation,
        emissions,
        circumferential,
        trapped_charge,
    };
    Ok(Resolved {
        preset: preset.name,
        design: design.resolved,
        mode: cylinder.mode,
        engine: cylinder.engine,
        case: circumferential::with_conformity_table(case, build_table)?,
        include_traces: req.include_traces.unwrap_or(false),
    })
}

crate::object_only!(
    DesignInput,
    TraceInput,
    LinearLiner,
    TableLiner,
    OperatingInput,
    BoreOrderInput,
    EngineInput,
    SolverInput,
    EvalRequest,
);
