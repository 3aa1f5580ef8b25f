//! The assembled case the solver runs, in SI units: engine, operating point,
//! lubricant, ring, surfaces, the gas-pressure rule and the solver settings.
//!
//! Built from a request by [`crate::request`] (which validates every field); the
//! solver takes it as it is.

use crate::contact::AsperityModel;
use crate::emissions::shayler::Mixture;
use crate::engine::{Geometry, LinerTemperature, PressureTrace};
use crate::film::{Cavitation, CavityVenting};
use crate::lubricant::Lubricant;
use crate::ring::{BarrelProfile, RingElastic};

/// Surfaces of the ring-liner pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surfaces {
    /// rms roughness of the ring face [m].
    pub sigma_ring_m: f64,
    /// rms roughness of the liner [m].
    pub sigma_liner_m: f64,
    /// Roughness parameter xi kappa sigma [-] (seed 000 Table 1: 0.04).
    pub xi_kappa_sigma: f64,
    /// Asperity slope measure sigma / kappa [-] (seed 000 Table 1: 0.001).
    pub sigma_over_kappa: f64,
    /// Young's modulus and Poisson's ratio of the ring [Pa, -].
    pub ring_modulus_pa: f64,
    /// Poisson's ratio of the ring [-].
    pub ring_poisson: f64,
    /// Young's modulus of the liner [Pa].
    pub liner_modulus_pa: f64,
    /// Poisson's ratio of the liner [-].
    pub liner_poisson: f64,
    /// Coefficient of boundary shear strength zeta [-] (seed 000 Table 1: 0.17).
    pub boundary_shear_coefficient: f64,
}

impl Surfaces {
    /// Composite rms roughness sigma = sqrt(sigma_ring^2 + sigma_liner^2) [m]
    /// (seed 001 eq 18).
    pub fn sigma(&self) -> f64 {
        self.sigma_ring_m.hypot(self.sigma_liner_m)
    }

    /// Weight of the Patir-Cheng shear-flow term, Vr_liner - Vr_ring [-], with the
    /// liner the moving surface in the ring frame.
    pub fn shear_flow_weight(&self) -> f64 {
        let s2 = self.sigma().powi(2);
        (self.sigma_liner_m.powi(2) - self.sigma_ring_m.powi(2)) / s2
    }
}

/// Where the pressures around the ring come from.
#[derive(Debug, Clone, PartialEq)]
pub enum GasRule {
    /// The ring-pack gas-flow model (docs/model.md §11-12, [`crate::gas`]): the top
    /// land, groove and second-land pressures and the ring's lift, solved with the
    /// film at every step.
    Coupled {
        /// The pack (boxed: it is most of the case's size).
        pack: Box<crate::gas::RingPack>,
        /// Crankcase (or scavenge-space) pressure [Pa].
        crankcase_pressure_pa: f64,
    },
    /// The documented uncoupled rule (the pressures without a gas-flow model).
    /// Above and behind the ring: cylinder pressure. Below: the crankcase pressure
    /// plus `below_fraction` of the cylinder pressure's excess over it,
    /// p_below = p_cc + f (p_cyl - p_cc), or the given trace.
    Uncoupled {
        /// Fraction f [-].
        below_fraction: f64,
        /// Crankcase pressure [Pa].
        crankcase_pressure_pa: f64,
        /// A measured or prescribed below-ring (second land) trace, instead of f.
        below_trace: Option<PressureTrace>,
    },
}

impl GasRule {
    /// The crankcase (or scavenge-space) pressure [Pa].
    pub fn crankcase_pressure_pa(&self) -> f64 {
        match self {
            GasRule::Coupled {
                crankcase_pressure_pa,
                ..
            }
            | GasRule::Uncoupled {
                crankcase_pressure_pa,
                ..
            } => *crankcase_pressure_pa,
        }
    }
}

/// Numerical settings of the cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Crank step at the dead centres [deg] (see [`crate::cycle::crank_grid`]).
    pub crank_step_deg: f64,
    /// Crank step at mid-stroke [deg]; equal to `crank_step_deg` for a uniform grid.
    pub max_crank_step_deg: f64,
    /// Nodes across the ring face.
    pub axial_nodes: usize,
    /// Cavitation treatment.
    pub cavitation: Cavitation,
    /// Greenwood-Tripp integrals: exact or the seeds' fits.
    pub asperity_model: AsperityModel,
    /// Release pressure of a closed cavity [Pa, absolute] (seed 003: the cavitated
    /// film is at atmospheric pressure); with [`CavityVenting::Fixed`] the
    /// pressure of every cavity.
    pub cavitation_pressure_pa: f64,
    /// Gas-aware cavities (default) or a fixed cavitation pressure (the explicit
    /// override `solver.cavitation_pressure_kpa`).
    pub cavity_venting: CavityVenting,
    /// Cycles allowed to reach a periodic solution.
    pub max_cycles: usize,
    /// Relative change of the film trace and of FMEP between two cycles below which
    /// the solution counts as periodic.
    pub periodic_tolerance: f64,
    /// Newton tolerance of each film solve (scaled residuals).
    pub film_tolerance: f64,
    /// Newton iteration limit of each film solve.
    pub film_max_iterations: usize,
    /// Largest sub-step of the gas model [deg] (the gas and the ring lift are
    /// stepped finer than the film).
    pub gas_substep_deg: f64,
}

/// Mid-stroke crank step over the dead-centre step, unless the request says [-].
pub const MID_STROKE_STEP_RATIO: f64 = 6.0;

impl Default for SolverSettings {
    /// The defaults of a request that gives no solver settings (the figures of
    /// docs/validation.md's convergence table), except the face's nodes, which
    /// each preset gives (`presets::Preset::default_axial_nodes`).
    fn default() -> Self {
        let crank_step_deg = 1.0;
        SolverSettings {
            crank_step_deg,
            // 6 deg: the grid's a + c sin^2 step (cycle::crank_grid).
            max_crank_step_deg: MID_STROKE_STEP_RATIO * crank_step_deg,
            axial_nodes: 61,
            cavitation: Cavitation::Jfo,
            asperity_model: AsperityModel::Exact,
            // The release pressure of a closed cavity is atmospheric (seed 003).
            cavitation_pressure_pa: crate::lubricant::P_ATM,
            cavity_venting: CavityVenting::Gas,
            // Twelve: with the 0.0625 deg gas sub-step the diesel preset at 1250
            // rpm on SAE 10W40 settles in 9 (its periodicity residual is 1.1e-4
            // after 8), and a run that settles sooner stops there.
            max_cycles: 12,
            periodic_tolerance: 1e-4,
            film_tolerance: 1e-11,
            film_max_iterations: 60,
            gas_substep_deg: crate::gas::network::MAX_SUBSTEP_DEG,
        }
    }
}

/// What the emissions need of a spark-ignition case (SI; seed 000 eq 15-30).
#[derive(Debug, Clone, PartialEq)]
pub struct EmissionsCase {
    /// Mixture and timing of the firing cylinders.
    pub mixture: Mixture,
    /// The motored trace of the firing cylinder, for the mass fraction burnt; `None`
    /// for a measured fired trace given without its motored one (no crevice split).
    pub motored: Option<PressureTrace>,
    /// The cylinder fires (net indicated work above zero): there is a flame to
    /// split the crevice inflow by.
    pub burns: bool,
    /// Inlet closure and exhaust opening [deg].
    pub ivc_deg: f64,
    pub evo_deg: f64,
    /// Polytropic index of the unburnt charge [-].
    pub gamma_unburnt: f64,
    /// Fuel burnt per unit of indicated work by the cylinders that pay for the
    /// ring's losses [kg/J] (fuel per cycle over net indicated work per cycle).
    pub fuel_per_work_kg_j: f64,
    /// Fuel burnt per cycle by this cylinder [kg] (0 for a deactivated one).
    pub fuel_per_cycle_kg: f64,
}

/// One order of the bore's distortion (docs/model.md §10), its amplitude varying
/// linearly with the ring's depth in the bore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistortionOrder {
    /// Fourier order k (2: ovality, 3: trefoil, 4: four lobes, ...).
    pub order: u32,
    /// Amplitude of the radius A_k [m] where the top ring sits at top dead centre.
    pub amplitude_tdc_m: f64,
    /// Amplitude A_k [m] where it sits at bottom dead centre.
    pub amplitude_bdc_m: f64,
    /// Phase phi_k [rad], theta = 0 being the ring's gap.
    pub phase_rad: f64,
}

/// The circumferential (`2d`) fidelity: the ring's stations around the bore and
/// what bends the ring there (see [`crate::cycle::circumferential`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Circumferential {
    /// Film stations around the ring (each a 1D film across the face).
    pub stations: usize,
    /// Ring section and material of the curved-beam model.
    pub section: crate::ring::beam::RingSection,
    /// Bore distortion orders (empty: a round bore).
    pub distortion: Vec<DistortionOrder>,
    /// Thermal expansion coefficient of the liner [1/K]: the bore grows with the
    /// liner temperature along the stroke, about the mean that sets the hot gap.
    pub liner_expansion_per_k: f64,
    /// Crank angles [deg] at which the circumferential film is reported.
    pub snapshot_crank_deg: Vec<f64>,
    /// The stations and the ring's conformity table, built where the request is
    /// resolved (so that a contact problem that cannot be solved is an input
    /// error there, not a failure of the run); `None`: the cycle builds it.
    pub table: Option<crate::cycle::circumferential::RingStations>,
}

/// A ring of the pack below the top ring, by its place (what the response names
/// it by).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PackRingKind {
    /// The second ring.
    Second,
    /// The oil control ring (its lands together).
    Oil,
    /// A third compression ring (the marine engine).
    Third,
    /// A fourth compression ring (the marine engine).
    Fourth,
}

impl PackRingKind {
    /// The ring's name (as the response gives it).
    pub fn name(self) -> &'static str {
        match self {
            Self::Second => "second",
            Self::Oil => "oil",
            Self::Third => "third",
            Self::Fourth => "fourth",
        }
    }
}

/// One running face of a ring below the top ring: a compression ring's face, or
/// one land of an oil ring (see [`crate::cycle::pack_rings`]). SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackLand {
    /// The ring it belongs to.
    pub ring: PackRingKind,
    /// The face across its axial width b (the land's width for an oil ring).
    pub profile: BarrelProfile,
    /// Elastic pressure on the face, 2 F_t / (D sum b) over all the ring's
    /// lands [Pa].
    pub elastic_pressure_pa: f64,
    /// Distance of the face's centre below the top ring's face centre [m].
    pub depth_below_top_m: f64,
    /// Circumferential length of the face in contact, pi D - g_hot [m].
    pub face_length_m: f64,
    /// The pack's volumes above the face, behind the ring and below the face
    /// ([`crate::gas::pack::Node`]).
    pub above: crate::gas::pack::Node,
    /// See `above`.
    pub back: crate::gas::pack::Node,
    /// See `above`.
    pub below: crate::gas::pack::Node,
}

/// One case: everything the cycle needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Engine geometry.
    pub geometry: Geometry,
    /// Engine speed [rev/min].
    pub speed_rpm: f64,
    /// Cylinder pressure over the cycle (fired).
    pub cylinder_pressure: PressureTrace,
    /// Liner temperature along the stroke.
    pub liner_temperature: LinerTemperature,
    /// Lubricant.
    pub lubricant: Lubricant,
    /// Ring face.
    pub profile: BarrelProfile,
    /// Ring tension and section.
    pub ring: RingElastic,
    /// The faces of the rings below the top ring, each a film of its own
    /// (empty: the top ring alone).
    pub pack_lands: Vec<PackLand>,
    /// Surface pair.
    pub surfaces: Surfaces,
    /// `Some`: the circumferential (`2d`) fidelity; `None`: axisymmetric (`1d`).
    pub circumferential: Option<Circumferential>,
    /// Pressures around the ring.
    pub gas: GasRule,
    /// Oil film available on the liner ahead of the ring [m]; `None` = flooded.
    pub oil_supply_m: Option<f64>,
    /// With `oil_supply_m`: the liner's oil tracked along the stroke
    /// ([`crate::cycle::liner_oil`]); else the supply met on every stroke.
    pub liner_oil_tracked: bool,
    /// Numerical settings.
    pub solver: SolverSettings,
    /// Oil evaporating from the liner into the chamber (`1d`; `None`: not
    /// computed).
    pub evaporation: Option<crate::cycle::evaporation::Evaporation>,
    /// Emissions (spark ignition only).
    pub emissions: Option<EmissionsCase>,
    /// A deactivated cylinder whose charge is what the ring pack leaves it
    /// ([`crate::gas::trapped`]): `cylinder_pressure` is its gas spring, which the
    /// cycle settles again with the ring's friction (see [`crate::cycle::run`]).
    pub trapped_charge: Option<TrappedCharge>,
}

/// The gas spring of a deactivated cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrappedCharge {
    /// Polytropic index of the charge [-].
    pub index: f64,
    /// Its BDC pressure [Pa], found with the ring's friction taken as zero.
    pub bdc_pressure_pa: f64,
}
