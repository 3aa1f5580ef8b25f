//! Built-in engines with their data from the seeds, in boundary (engineering) units.
//!
//! Every value says where it comes from. Where a seed shows a curve but gives no
//! numbers (cylinder pressure, liner temperature), the preset carries a documented
//! model (the single-zone Wiebe pressure model, a linear liner temperature) set to
//! what the seed's text says; `notes` lists each such choice.

use serde::Serialize;

/// The single-zone combustion model's parameters (see [`crate::engine::SingleZone`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CombustionPreset {
    /// Compression ratio [-].
    pub compression_ratio: f64,
    /// Intake (or scavenge) pressure [bar].
    pub intake_pressure_bar: f64,
    /// Exhaust back pressure [bar].
    pub exhaust_pressure_bar: f64,
    /// Peak fired pressure the heat release is calibrated to [bar].
    pub peak_pressure_bar: f64,
    /// Inlet closure [deg].
    pub ivc_deg: f64,
    /// Exhaust opening [deg].
    pub evo_deg: f64,
    /// Start of combustion [deg].
    pub soc_deg: f64,
    /// Burn duration [deg].
    pub burn_duration_deg: f64,
    /// Polytropic index of compression [-].
    pub gamma_compression: f64,
    /// Polytropic index of expansion [-].
    pub gamma_expansion: f64,
}

/// The oil of a preset, as a request would name it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum OilPreset {
    /// A named oil (`sae10w40`, `sae20w40`).
    Named(&'static str),
    /// Explicit properties.
    Properties(OilProperties),
}

/// Explicit lubricant properties in boundary units (the request's `operating.oil`
/// object). Either the three Vogel constants or the Roelands triple
/// (viscosity, reference temperature, temperature-viscosity coefficient).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct OilProperties {
    /// Vogel A [mPa s] (seed 001 Table 4 gives it in Pa s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vogel_a_mpa_s: Option<f64>,
    /// Vogel B [deg C].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vogel_b_c: Option<f64>,
    /// Vogel C [deg C].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vogel_c_c: Option<f64>,
    /// Viscosity at the reference temperature [mPa s] (Roelands form).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscosity_mpa_s: Option<f64>,
    /// Temperature-viscosity coefficient beta0 [1/K] (Roelands form).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature_viscosity_per_k: Option<f64>,
    /// Reference temperature of viscosity (Roelands) and density [deg C].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_temperature_c: Option<f64>,
    /// Density at the reference temperature [kg/m^3].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Pressure-viscosity coefficient alpha0 [1/GPa].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_viscosity_per_gpa: Option<f64>,
    /// Thermal expansion coefficient [1/K].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thermal_expansion_per_k: Option<f64>,
    /// Eyring stress tau0 [MPa].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eyring_stress_mpa: Option<f64>,
    /// Normal boiling point of the oil's volatile pseudo-component [C]: its
    /// vapour pressure, and so its evaporation from the liner
    /// (`cycle::pack_oil`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volatile_boiling_point_c: Option<f64>,
}

/// The default design of a preset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DesignPreset {
    /// Barrel (apex) offset [um], + toward the chamber.
    pub barrel_offset_um: f64,
    /// Axial height [mm].
    pub axial_height_mm: f64,
    /// Tangential tension [N].
    pub tension_n: f64,
    /// Cold end gap [mm] (as cut; the running gap follows from the ring and liner temperatures).
    pub end_gap_mm: f64,
    /// Crown height of the barrel [um].
    pub crown_height_um: f64,
}

/// The default operating point of a preset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct OperatingPreset {
    /// Engine speed [rpm].
    pub speed_rpm: f64,
    /// Oil.
    pub oil: OilPreset,
    /// Liner temperature at the ring's TDC and BDC positions [deg C] (linear along
    /// the stroke).
    pub liner_temperature_top_c: f64,
    /// See `liner_temperature_top_c`.
    pub liner_temperature_bottom_c: f64,
    /// Uncoupled gas rule: below-ring pressure fraction [-].
    pub below_ring_pressure_fraction: f64,
    /// Crankcase pressure [bar]; of a two-stroke crosshead engine the scavenge
    /// space below the piston, whose pressure the request's intake pressure
    /// sets (this field then equals the preset's intake pressure).
    pub crankcase_pressure_bar: f64,
}

/// Surfaces of the ring-liner pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SurfacePreset {
    /// Ring face rms roughness [um].
    pub ring_roughness_um: f64,
    /// Liner rms roughness [um].
    pub liner_roughness_um: f64,
    /// xi kappa sigma [-].
    pub xi_kappa_sigma: f64,
    /// sigma / kappa [-].
    pub sigma_over_kappa: f64,
    /// Ring modulus [GPa].
    pub ring_modulus_gpa: f64,
    /// Ring Poisson's ratio [-].
    pub ring_poisson: f64,
    /// Liner modulus [GPa].
    pub liner_modulus_gpa: f64,
    /// Liner Poisson's ratio [-].
    pub liner_poisson: f64,
    /// Coefficient of boundary shear strength zeta [-].
    pub boundary_shear_coefficient: f64,
}

/// The ring pack around the top ring, for the gas-flow model (boundary units; see
/// [`crate::gas::pack`]). The second ring and the oil ring are pack data; the top
/// ring's section and gap come from the design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PackPreset {
    /// Axial heights of the top, second and third lands [mm].
    pub land_height_mm: [f64; 3],
    /// Radial piston-to-liner clearance of the top, second and third lands, hot
    /// [mm].
    pub land_clearance_mm: [f64; 3],
    /// Radial depth of the groove space behind the top and the second ring [mm].
    pub groove_back_depth_mm: [f64; 2],
    /// Axial side clearance of the top and the second ring in their grooves [um].
    pub side_clearance_um: [f64; 2],
    /// Second ring: axial height [mm].
    pub second_ring_axial_height_mm: f64,
    /// Second ring: radial width [mm].
    pub second_ring_radial_width_mm: f64,
    /// Second ring: end gap in the running engine [mm].
    pub second_ring_hot_gap_mm: f64,
    /// Second ring: tangential tension [N].
    pub second_ring_tension_n: f64,
    /// Second ring: the face, a barrel (a taper-faced ring as a barrel whose apex
    /// sits near the lower edge).
    pub second_ring_face: FacePreset,
    /// Oil ring (or the rings below the second, lumped): end gap in the running
    /// engine [mm].
    pub oil_ring_hot_gap_mm: f64,
    /// The rings below the second: an oil control ring, or compression rings.
    pub lower_rings: LowerRingsPreset,
    /// Discharge coefficient of every orifice [-].
    pub discharge_coefficient: f64,
    /// Piston temperature, the temperature of the gas in the crevices [C].
    pub piston_temperature_c: f64,
    /// Running temperature of the top ring, for its thermal gap closure [C].
    pub top_ring_temperature_c: f64,
    /// Thermal expansion coefficient of the top ring [1/K].
    pub ring_expansion_per_k: f64,
    /// Thermal expansion coefficient of the liner [1/K].
    pub liner_expansion_per_k: f64,
    /// Share of the top ring's radial width over which its flank clearances hold
    /// oil (squeeze damping of the lift) [-].
    pub flank_wetted_fraction: f64,
    /// Leakage gap of a flank the ring sits on: the effective height of the flow
    /// path through the contact [um].
    pub seated_flank_gap_um: f64,
    /// Clearance at which the ring touches a flank (the flanks' roughness) [um].
    pub flank_contact_gap_um: f64,
}

/// The face of a ring (or of one land of an oil ring), a parabolic barrel
/// (boundary units; see [`crate::ring::BarrelProfile`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FacePreset {
    /// Crown height over the half width [um].
    pub crown_height_um: f64,
    /// Apex offset from the face centre [um], + toward the chamber.
    pub barrel_offset_um: f64,
}

/// A twin-land oil control ring: two narrow lands pressed on the liner by an
/// expander (a coil spring or a U-flex), their contact pressure the ring's
/// tangential tension over the lands' width, 2 F_t / (D (b_1 + b_2)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct OilRingPreset {
    /// Axial height of the ring [mm].
    pub axial_height_mm: f64,
    /// Tangential tension of ring and expander together [N].
    pub tension_n: f64,
    /// Axial width of each land's running face [mm].
    pub land_width_mm: f64,
    /// Distance between the lands' centres [mm].
    pub land_spacing_mm: f64,
    /// Each land's face.
    pub land_face: FacePreset,
}

/// The rings below the second ring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum LowerRingsPreset {
    /// A twin-land oil control ring below the third land.
    OilRing(OilRingPreset),
    /// Compression rings like the second ring (section, tension, face), the
    /// first below the third land, each next one a third land's height below
    /// the one before (the marine engine's rings 3 and 4).
    CompressionRings {
        /// How many.
        count: u8,
    },
}

/// Mixture, timing and fuel of a spark-ignition preset (boundary units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SparkIgnitionPreset {
    /// Stoichiometric air-fuel ratio of the fuel [-].
    pub afr_stoich: f64,
    /// Air-fuel ratio [-].
    pub afr: f64,
    /// Spark retard from MBT timing [deg].
    pub mbtd_deg: f64,
    /// Exhaust gas recirculation [% of the charge mass].
    pub egr_percent: f64,
    /// Residual gas fraction of the charge at this operating point [-].
    pub residual_gas_fraction: f64,
}

/// The scavenge ports of a two-stroke liner (docs/model.md §12). Their upper
/// edge is where the crown uncovers them at port opening (the cylinder
/// pressure model's, 360 deg - IVC), their lower edge where the crown is at
/// BDC (the ports fully open there, as the pressure model has them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ScavengePortsPreset {
    /// Share of the bore's circumference open between the bars of the ports
    /// [-].
    pub open_fraction: f64,
}

/// The engine around one cylinder, for cylinder deactivation (CDA).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CdaPreset {
    /// Cylinders of the engine.
    pub cylinders: u32,
    /// Cylinders deactivated under CDA.
    pub deactivated: u32,
    /// Coolant temperature [C]: the liner of a deactivated cylinder, and the base
    /// of the liner's temperature excess in a firing one.
    pub coolant_temperature_c: f64,
    /// Polytropic index of the charge trapped in a deactivated cylinder [-].
    pub trapped_charge_index: f64,
}

/// One built-in engine.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Preset {
    /// Name used in requests.
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Seed and table the data come from.
    pub source: &'static str,
    /// Bore [mm].
    pub bore_mm: f64,
    /// Crank radius [mm].
    pub crank_radius_mm: f64,
    /// Connecting rod length [mm].
    pub rod_length_mm: f64,
    /// 4 or 2.
    pub strokes: u8,
    /// Ring radial thickness [mm].
    pub ring_radial_thickness_mm: f64,
    /// Ring material density [kg/m^3].
    pub ring_density_kg_m3: f64,
    /// Surfaces.
    pub surfaces: SurfacePreset,
    /// Cylinder pressure model.
    pub combustion: CombustionPreset,
    /// Default design.
    pub design: DesignPreset,
    /// Default operating point.
    pub operating: OperatingPreset,
    /// The ring pack for the gas-flow model.
    pub pack: PackPreset,
    /// Default nodes across the ring face (the resolution at which halving the
    /// crank step and doubling the nodes moves FMEP and the minimum film by under
    /// 1 %, docs/validation.md section 1).
    pub default_axial_nodes: usize,
    /// Mixture and fuel of a spark-ignition engine, for the emission indices
    /// (`None`: compression ignition, to which the Shayler correlations do not
    /// apply).
    pub spark_ignition: Option<SparkIgnitionPreset>,
    /// The engine's cylinders and its cylinder-deactivation mode (`None`: no CDA).
    pub cda: Option<CdaPreset>,
    /// The liner's scavenge ports (`None`: a four-stroke, no ports).
    pub scavenge_ports: Option<ScavengePortsPreset>,
    /// Every modelling choice the seeds do not fix.
    pub notes: &'static [&'static str],
}

impl Preset {
    /// The tension of the rings below the second: the oil ring's, or that of
    /// the compression rings that copy the second ring [N].
    pub fn lower_ring_tension_n(&self) -> f64 {
        match self.pack.lower_rings {
            LowerRingsPreset::OilRing(o) => o.tension_n,
            LowerRingsPreset::CompressionRings { .. } => self.pack.second_ring_tension_n,
        }
    }
}

/// Seed 000 Table 1 lubricant ("SAE 10W40" of Turnbull et al.): 59.99 mPa s and
/// 833.8 kg/m^3 at 40 C, beta0 = 0.04 1/K, alpha0 = 2e-8 1/Pa, expansion 6.5e-4 1/K.
pub const TURNBULL_OIL: OilProperties = OilProperties {
    vogel_a_mpa_s: None,
    vogel_b_c: None,
    vogel_c_c: None,
    viscosity_mpa_s: Some(59.99),
    temperature_viscosity_per_k: Some(0.04),
    reference_temperature_c: Some(40.0),
    density_kg_m3: Some(833.8),
    pressure_viscosity_per_gpa: Some(20.0),
    thermal_expansion_per_k: Some(6.5e-4),
    eyring_stress_mpa: Some(2.0),
    // A 10W40: the volatile fraction as n-docosane (C22, boiling at 369 C).
    volatile_boiling_point_c: Some(369.0),
};

/// A marine cylinder oil (SAE 50 class): Vogel constants chosen so that the
/// viscosity is 200 mPa s at 40 C and 18 mPa s at 100 C (typical of SAE 50
/// cylinder oils; seed 002 names no oil data).
pub const MARINE_SAE50_OIL: OilProperties = OilProperties {
    vogel_a_mpa_s: Some(0.0573),
    vogel_b_c: Some(1130.0),
    vogel_c_c: Some(98.0),
    viscosity_mpa_s: None,
    temperature_viscosity_per_k: None,
    reference_temperature_c: Some(40.0),
    density_kg_m3: Some(900.0),
    pressure_viscosity_per_gpa: Some(20.0),
    thermal_expansion_per_k: Some(6.5e-4),
    eyring_stress_mpa: Some(2.0),
    // An SAE 50 cylinder oil, heavier: n-hexacosane (C26, boiling at 412 C).
    volatile_boiling_point_c: Some(412.0),
};

/// Seed 001 Table 4's Vogel constants of SAE 10W40 (A in mPa s, B and C in deg
/// C): 69.7 / 8.40 / 2.94 mPa s at 40 / 100 / 160 C, 1 % / 32 % / 35 % below the
/// same seed's Table 3 (70.435 / 12.286 / 4.520). Not the named oil (see
/// [`SAE10W40_TABLE3_VOGEL`]); reachable as an explicit oil object
/// `{"vogel_a_mpa_s":0.132,"vogel_b_c":737.81,"vogel_c_c":77.7}`.
pub const SAE10W40_TABLE4_VOGEL: (f64, f64, f64) = (0.132, 737.810, 77.700);

/// SAE 10W40's Vogel constants fitted to seed 001 Table 3 (the three points
/// 40 / 100 / 160 C, met exactly): A = 0.114051 mPa s, B = 1033.198 C,
/// C = 120.789 C. Table 3 and Table 4 disagree for this oil only (for SAE 20W40
/// Table 4 reproduces Table 3 to 0.01 %), and Table 3 is the one the seed's
/// results can be checked against: with Table 4 the 10W40 would be 32-35 %
/// thinner at running temperatures than the seed says it is (docs/validation.md).
pub const SAE10W40_TABLE3_VOGEL: (f64, f64, f64) = (0.114_051, 1033.198, 120.789);

/// Vogel constants of the named oils, A in mPa s: SAE 20W40 from seed 001 Table
/// 4, SAE 10W40 fitted to seed 001 Table 3 ([`SAE10W40_TABLE3_VOGEL`]).
pub fn named_oil(name: &str) -> Option<OilProperties> {
    // The volatile pseudo-components: seed 001 gives no volatility data but
    // says the 20W40 is the less volatile (its Fig. 23): the 10W40's volatile
    // fraction as n-docosane (C22, 369 C), the 20W40's as n-tetracosane (C24,
    // 391 C).
    let ((a, b, c), boiling_c) = match name {
        "sae10w40" => (SAE10W40_TABLE3_VOGEL, 369.0),
        "sae20w40" => ((0.093, 1146.250, 124.700), 391.0),
        _ => return None,
    };
    Some(OilProperties {
        vogel_a_mpa_s: Some(a),
        vogel_b_c: Some(b),
        vogel_c_c: Some(c),
        viscosity_mpa_s: None,
        temperature_viscosity_per_k: None,
        reference_temperature_c: Some(40.0),
        // Seed 001 Table 3: 864 kg/m^3 for both oils.
        density_kg_m3: Some(864.0),
        // Not in seed 001: the seed 000 values for a mineral 10W40.
        pressure_viscosity_per_gpa: Some(20.0),
        thermal_expansion_per_k: Some(6.5e-4),
        eyring_stress_mpa: Some(2.0),
        volatile_boiling_point_c: Some(boiling_c),
    })
}

/// Names of the named oils.
pub const OIL_NAMES: &[&str] = &["sae10w40", "sae20w40"];

/// All presets.
pub fn all() -> Vec<Preset> {
    vec![turnbull2021_si(), diesel_95x117(), wolff_marine_2s()]
}

/// Names of the presets.
pub const PRESET_NAMES: &[&str] = &["turnbull2021-si", "diesel-95x117", "wolff-marine-2s"];

/// The preset called `name`.
pub fn find(name: &str) -> Option<Preset> {
    all().into_iter().find(|p| p.name == name)
}

/// Seed 000: 4-cylinder 4-stroke SI engine, Table 1, 3000 rpm full load.
pub fn turnbull2021_si() -> Preset {
    Preset {
        name: "turnbull2021-si",
        description: "4-stroke SI engine of Turnbull et al. 2021, 3000 rpm, full load",
        source: "seed 000 (Turnbull et al. 2021), Table 1",
        bore_mm: 89.04,
        crank_radius_mm: 39.75,
        rod_length_mm: 138.1,
        strokes: 4,
        ring_radial_thickness_mm: 3.5,
        ring_density_kg_m3: 7850.0,
        surfaces: SurfacePreset {
            ring_roughness_um: 0.12,
            liner_roughness_um: 0.35,
            xi_kappa_sigma: 0.04,
            sigma_over_kappa: 0.001,
            ring_modulus_gpa: 203.0,
            ring_poisson: 0.3,
            liner_modulus_gpa: 92.3,
            liner_poisson: 0.211,
            boundary_shear_coefficient: 0.17,
        },
        combustion: CombustionPreset {
            compression_ratio: 10.5,
            intake_pressure_bar: 1.0,
            exhaust_pressure_bar: 1.1,
            peak_pressure_bar: 65.0,
            ivc_deg: 580.0,
            evo_deg: 130.0,
            soc_deg: 705.0,
            burn_duration_deg: 50.0,
            gamma_compression: 1.32,
            gamma_expansion: 1.28,
        },
        design: DesignPreset {
            barrel_offset_um: 0.0,
            axial_height_mm: 1.15,
            // From the free gap of Table 1 (10.5 mm) by the curved-beam relation of
            // ring::elastic::tension_from_free_gap with a 0.3 mm closed gap.
            tension_n: 11.5,
            end_gap_mm: 0.3,
            crown_height_um: 8.0,
        },
        operating: OperatingPreset {
            speed_rpm: 3000.0,
            oil: OilPreset::Properties(TURNBULL_OIL),
            liner_temperature_top_c: 135.0,
            liner_temperature_bottom_c: 95.0,
            below_ring_pressure_fraction: 0.25,
            crankcase_pressure_bar: 1.0,
        },
        pack: PackPreset {
            land_height_mm: [6.0, 4.5, 3.5],
            land_clearance_mm: [0.30, 0.20, 0.30],
            groove_back_depth_mm: [0.4, 0.4],
            side_clearance_um: [40.0, 40.0],
            second_ring_axial_height_mm: 1.5,
            second_ring_radial_width_mm: 3.5,
            second_ring_hot_gap_mm: 0.50,
            second_ring_tension_n: 9.0,
            second_ring_face: FacePreset {
                crown_height_um: 10.0,
                barrel_offset_um: -500.0,
            },
            oil_ring_hot_gap_mm: 0.80,
            lower_rings: LowerRingsPreset::OilRing(OilRingPreset {
                axial_height_mm: 2.5,
                tension_n: 25.0,
                land_width_mm: 0.25,
                land_spacing_mm: 1.5,
                land_face: FacePreset {
                    crown_height_um: 1.0,
                    barrel_offset_um: 0.0,
                },
            }),
            discharge_coefficient: 0.7,
            piston_temperature_c: 200.0,
            top_ring_temperature_c: 170.0,
            ring_expansion_per_k: 11.5e-6,
            liner_expansion_per_k: 11.0e-6,
            flank_wetted_fraction: 0.25,
            seated_flank_gap_um: 0.01,
            flank_contact_gap_um: 1.0,
        },
        default_axial_nodes: 61,
        spark_ignition: Some(SparkIgnitionPreset {
            // Gasoline, stoichiometric ((A/F)s = 14.6, Heywood, Internal
            // Combustion Engine Fundamentals, App. D), at MBT timing without EGR;
            // residual gas 7 % at full load (typical of SI engines at wide-open
            // throttle, Heywood ch. 6).
            afr_stoich: 14.6,
            afr: 14.6,
            mbtd_deg: 0.0,
            egr_percent: 0.0,
            residual_gas_fraction: 0.07,
        }),
        cda: Some(CdaPreset {
            // Seed 000: a 4-cylinder engine, 2 cylinders deactivated under CDA.
            cylinders: 4,
            deactivated: 2,
            coolant_temperature_c: 90.0,
            trapped_charge_index: 1.3,
        }),
        scavenge_ports: None,
        notes: &[
            "Geometry, materials, lubricant and roughness parameters: seed 000 Table 1.",
            "Ring pack for the gas model (seed 000 models the top ring's crevices only and gives no pack dimensions): lands 6 / 4.5 / 3.5 mm high with hot clearances 0.30 / 0.20 / 0.30 mm, 0.4 mm deep groove backs, 40 um side clearances, a 1.5 x 3.5 mm second ring with a 0.50 mm running gap, an oil ring with a 0.80 mm running gap; typical of an 89 mm SI piston.",
            "Design end gap 0.3 mm is the cold gap; the hot gap follows from a 170 C top ring (steel, 11.5e-6 1/K) in a cast-iron liner (11e-6 1/K) at its mean temperature; crevice gas at the piston's 200 C.",
            "Tension 11.5 N: the free gap of 10.5 mm closed to 0.3 mm in the bore (uniform-pressure curved beam, E = 203 GPa, 1.15 x 3.5 mm).",
            "Cylinder pressure: seed 000 Fig. 4(a) gives a curve, not numbers; a single-zone Wiebe model calibrated to a 65 bar peak (typical naturally aspirated SI at full load), compression ratio 10.5 assumed.",
            "Liner temperature: seed 000 Fig. 4(b) shows the top-to-bottom variation without numbers; linear 135 C at the ring's TDC to 95 C at BDC assumed.",
            "Roughness: Table 1 gives xi kappa sigma and sigma/kappa but not sigma; 0.12 um (ring) and 0.35 um (plateau-honed liner) assumed, composite 0.37 um.",
            "Crown height 8 um over the half-width and a symmetric barrel: not in the seed; a typical barrel for a 1.15 mm top ring.",
            "Eyring stress 2 MPa: the value the seed's group uses; not in Table 1.",
            "Second ring (a film of its own): 9 N tension (elastic pressure 0.135 MPa), a taper-faced scraper modelled as a barrel whose apex sits 0.25 mm above the lower edge (crown 10 um over the half width: 1.1 um at the lower edge, 28 um at the upper); assumed, typical of a 1.5 mm Napier or taper second ring.",
            "Oil ring: a twin-land 2.5 mm ring with a coil expander, 25 N tension on two 0.25 mm lands 1.5 mm apart (contact pressure 1.12 MPa), each land crowned 1 um; assumed, typical of an 89 mm passenger-car oil ring (15-30 N).",
        ],
    }
}

/// Seed 001: single-cylinder 4-stroke diesel, 95 x 117 mm, Tables 1-4.
pub fn diesel_95x117() -> Preset {
    Preset {
        name: "diesel-95x117",
        description: "4-stroke diesel, bore 95 mm, stroke 117 mm, full load (AVL Excite study)",
        source: "seed 001, Tables 1-4",
        bore_mm: 95.0,
        crank_radius_mm: 58.5,
        rod_length_mm: 200.0,
        strokes: 4,
        ring_radial_thickness_mm: 4.4,
        ring_density_kg_m3: 7850.0,
        surfaces: SurfacePreset {
            // Table 2: r.m.s. roughness 0.2 um (taken as the composite, split
            // evenly between ring and liner).
            ring_roughness_um: 0.1414,
            liner_roughness_um: 0.1414,
            xi_kappa_sigma: 0.04,
            sigma_over_kappa: 0.001,
            ring_modulus_gpa: 90.0,
            ring_poisson: 0.3,
            liner_modulus_gpa: 90.0,
            liner_poisson: 0.3,
            boundary_shear_coefficient: 0.17,
        },
        combustion: CombustionPreset {
            compression_ratio: 17.5,
            intake_pressure_bar: 1.0,
            exhaust_pressure_bar: 1.1,
            peak_pressure_bar: 120.0,
            ivc_deg: 570.0,
            evo_deg: 130.0,
            soc_deg: 715.0,
            burn_duration_deg: 60.0,
            gamma_compression: 1.35,
            gamma_expansion: 1.30,
        },
        design: DesignPreset {
            barrel_offset_um: 0.0,
            axial_height_mm: 2.5,
            tension_n: 30.0,
            end_gap_mm: 0.35,
            crown_height_um: 20.0,
        },
        operating: OperatingPreset {
            speed_rpm: 4000.0,
            oil: OilPreset::Named("sae20w40"),
            liner_temperature_top_c: 180.0,
            liner_temperature_bottom_c: 130.0,
            below_ring_pressure_fraction: 0.2,
            crankcase_pressure_bar: 1.0,
        },
        pack: PackPreset {
            land_height_mm: [12.0, 6.0, 5.0],
            land_clearance_mm: [0.35, 0.20, 0.20],
            groove_back_depth_mm: [0.5, 0.5],
            side_clearance_um: [60.0, 50.0],
            second_ring_axial_height_mm: 2.0,
            second_ring_radial_width_mm: 4.0,
            second_ring_hot_gap_mm: 0.50,
            second_ring_tension_n: 15.0,
            second_ring_face: FacePreset {
                crown_height_um: 12.0,
                barrel_offset_um: -650.0,
            },
            oil_ring_hot_gap_mm: 0.40,
            lower_rings: LowerRingsPreset::OilRing(OilRingPreset {
                axial_height_mm: 3.0,
                tension_n: 40.0,
                land_width_mm: 0.3,
                land_spacing_mm: 1.8,
                land_face: FacePreset {
                    crown_height_um: 1.0,
                    barrel_offset_um: 0.0,
                },
            }),
            discharge_coefficient: 0.7,
            piston_temperature_c: 250.0,
            top_ring_temperature_c: 200.0,
            ring_expansion_per_k: 1.15e-5,
            liner_expansion_per_k: 11.0e-6,
            flank_wetted_fraction: 0.25,
            seated_flank_gap_um: 0.01,
            flank_contact_gap_um: 1.0,
        },
        // The 2.5 mm face with its 20 um crown and the thin film at firing TDC
        // (lambda 0.5) need a finer grid than the SI ring: 61 nodes left the minimum
        // film 2 % from the doubled grid.
        default_axial_nodes: 101,
        spark_ignition: None,
        cda: None,
        scavenge_ports: None,
        notes: &[
            "Ring pack for the gas model: seed 001 names the chambers and throttles (assumptions 4-7) and the ring temperatures and expansion (Table 2: top ring 200 C, 1.15e-5 1/K) but no dimensions; lands 12 / 6 / 5 mm high with hot clearances 0.35 / 0.20 / 0.20 mm, 60 / 50 um side clearances, a 2 x 4 mm second ring with a 0.50 mm running gap, an oil ring with a 0.40 mm running gap, piston at 250 C: typical of a 95 mm diesel piston.",
            "Bore, stroke and speed range (800-7000 rpm): Table 1; liner and ring moduli and roughness: Table 2; Vogel constants: Table 4 for SAE 20W40, SAE 10W40 fitted to Table 3 (A 0.114051 mPa s, B 1033.198 C, C 120.789 C: Table 4's 10W40 constants are 32-35 % below Table 3 at 100-160 C, its 20W40 ones agree with Table 3 to 0.01 %; Table 4's stay reachable as the oil object {vogel_a_mpa_s: 0.132, vogel_b_c: 737.81, vogel_c_c: 77.7}); density: Table 3.",
            "Connecting rod 200 mm: not in the seed (rod/crank ratio 3.4 assumed).",
            "Ring 2.5 x 4.4 mm (24.6 g in steel, below the 30.6 g top-ring mass of Table 2, which includes a keystone section we do not model); tension 30 N and crown 20 um assumed.",
            "Cylinder pressure: seed 001 Fig. 4 gives curves without numbers; a single-zone Wiebe model at 120 bar peak, compression ratio 17.5, assumed.",
            "Liner temperature: not given; linear 180 C (TDC) to 130 C (BDC) assumed, below the 200 C top-ring temperature of Table 2 (SAE 20W40 then has 5.2 mPa s at 160 C, as Table 3).",
            "Default 4000 rpm with SAE 20W40: the case of seed 001 Figs. 10-11.",
            "Second ring (a film of its own): 15 N tension (0.16 MPa), a taper-faced scraper modelled as a barrel whose apex sits 0.35 mm above the lower edge (crown 12 um over the half width); assumed.",
            "Oil ring: seed 001 models a top, a second and an oil ring (Figs. 11-13) without their data; a twin-land 3 mm ring, 40 N on two 0.3 mm lands 1.8 mm apart (1.4 MPa), each land crowned 1 um, assumed (typical of a 95 mm diesel oil ring).",
        ],
    }
}

/// Seed 002: marine two-stroke crosshead engine, bore 580 mm, stroke 2416 mm.
pub fn wolff_marine_2s() -> Preset {
    Preset {
        name: "wolff-marine-2s",
        description: "marine 2-stroke crosshead engine, bore 580 mm, stroke 2416 mm, 105 rpm, 100 % load",
        source: "seed 002 (Wolff), Tables 1-2",
        bore_mm: 580.0,
        crank_radius_mm: 1208.0,
        rod_length_mm: 2900.0,
        strokes: 2,
        ring_radial_thickness_mm: 18.0,
        ring_density_kg_m3: 7850.0,
        surfaces: SurfacePreset {
            // Seed 002: liner rms roughness 0.22 um; a chromium-ceramic coated ring
            // face of 0.1 um assumed.
            ring_roughness_um: 0.10,
            liner_roughness_um: 0.22,
            xi_kappa_sigma: 0.04,
            sigma_over_kappa: 0.001,
            ring_modulus_gpa: 150.0,
            ring_poisson: 0.3,
            liner_modulus_gpa: 120.0,
            liner_poisson: 0.26,
            boundary_shear_coefficient: 0.17,
        },
        combustion: CombustionPreset {
            compression_ratio: 15.0,
            // Table 2, 100 % load: scavenge air 3.85 bar, peak 156 bar (text).
            intake_pressure_bar: 3.85,
            exhaust_pressure_bar: 3.6,
            peak_pressure_bar: 156.0,
            ivc_deg: 250.0,
            evo_deg: 110.0,
            soc_deg: 358.0,
            burn_duration_deg: 50.0,
            gamma_compression: 1.35,
            gamma_expansion: 1.30,
        },
        design: DesignPreset {
            barrel_offset_um: 0.0,
            axial_height_mm: 16.0,
            tension_n: 700.0,
            end_gap_mm: 3.0,
            crown_height_um: 20.0,
        },
        operating: OperatingPreset {
            speed_rpm: 105.0,
            oil: OilPreset::Properties(MARINE_SAE50_OIL),
            liner_temperature_top_c: 200.0,
            liner_temperature_bottom_c: 100.0,
            below_ring_pressure_fraction: 0.3,
            crankcase_pressure_bar: 3.85,
        },
        pack: PackPreset {
            land_height_mm: [30.0, 25.0, 25.0],
            land_clearance_mm: [1.5, 1.2, 1.2],
            groove_back_depth_mm: [2.0, 2.0],
            side_clearance_um: [350.0, 350.0],
            second_ring_axial_height_mm: 16.0,
            second_ring_radial_width_mm: 18.0,
            second_ring_hot_gap_mm: 2.5,
            second_ring_tension_n: 700.0,
            second_ring_face: FacePreset {
                crown_height_um: 20.0,
                barrel_offset_um: 0.0,
            },
            oil_ring_hot_gap_mm: 2.5,
            lower_rings: LowerRingsPreset::CompressionRings { count: 2 },
            discharge_coefficient: 0.7,
            piston_temperature_c: 250.0,
            top_ring_temperature_c: 220.0,
            ring_expansion_per_k: 10.5e-6,
            liner_expansion_per_k: 11.0e-6,
            flank_wetted_fraction: 0.25,
            seated_flank_gap_um: 0.02,
            flank_contact_gap_um: 2.0,
        },
        default_axial_nodes: 61,
        spark_ignition: None,
        cda: None,
        // Not in the seed: bars take 40 % of the circumference, typical of the
        // ports of a uniflow crosshead liner.
        scavenge_ports: Some(ScavengePortsPreset { open_fraction: 0.6 }),
        notes: &[
            "Ring pack for the gas model: seed 002 Fig. 2 has four rings and nine volumes but gives no dimensions; here the top and second ring with their grooves and lands, and rings 3 and 4 lumped into one orifice (running gap 2.5 mm) into the scavenge space. Side clearance 0.35 mm for every ring: seed 002's text (\"the nominal axial clearance of each ring in piston groove equals 0,35 mm\"). Lands 30 / 25 / 25 mm high with hot clearances 1.5 / 1.2 / 1.2 mm, cast-iron rings (10.5e-6 1/K) at 220 C in a cast-iron liner, piston at 250 C: assumed, typical of a 580 mm crosshead piston.",
            "Bore, stroke, speed: Table 1. Load points (Table 2 and text): 25/50/75/100 % at 66/83/95/105 rpm, scavenge 1.36/2.14/2.99/3.85 bar, peak pressure 83/112/141/156 bar: set operating.speed_rpm, operating.intake_pressure_bar and operating.peak_pressure_bar.",
            "Crank angle: 0 = TDC (seed 002 counts from BDC; its 180 deg is our 0).",
            "Connecting rod 2900 mm, compression ratio 15 (effective, with late exhaust closure), port timing (closure 250, opening 110 deg): not in the seed; typical of long-stroke crosshead engines.",
            "Below the piston is the scavenge space: the 'crankcase' pressure of the gas rule is the scavenge pressure.",
            "Scavenge ports (docs/model.md §12): open 60 % of the circumference (the rest bars), from where the crown is at port opening (110 deg) down to where it is at BDC; assumed. While the second or third land passes them it vents into the scavenge space: the second land's venting is what ends the top ring's lift in seed 002 (Fig. 7).",
            "Ring 16 x 18 mm, tension 700 N (elastic pressure 0.15 MPa), crown 20 um: not in the seed (Fig. 5 shows the asymmetric barrel without numbers).",
            "Oil: an SAE 50 class cylinder oil (200 mPa s at 40 C, 18 mPa s at 100 C); the seed gives no oil data.",
            "Liner temperature: linear 200 C (TDC) to 100 C (BDC) assumed.",
            "Rings 2, 3 and 4 (each a film of its own): the top ring's 16 x 18 mm section, 700 N and a symmetric 20 um barrel, assumed (seed 002 Fig. 2 has four compression rings, no oil ring: the cylinder is lubricated through the liner); ring 4 sits a third land's height (25 mm) below ring 3. The gas model lumps rings 3 and 4 into one orifice; ring 3's film takes the third land's pressure above and the scavenge space's below, ring 4's the scavenge space's on both sides.",
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A exp(B / (T + C)) [mPa s] of a named oil at `t_c` [deg C].
    fn vogel_mpa_s(name: &str, t_c: f64) -> f64 {
        let o = named_oil(name).expect("a named oil");
        let (a, b, c) = (
            o.vogel_a_mpa_s.unwrap(),
            o.vogel_b_c.unwrap(),
            o.vogel_c_c.unwrap(),
        );
        a * (b / (t_c + c)).exp()
    }

    #[test]
    fn scavenge_ports_and_the_scavenge_space_belong_to_two_strokes() {
        for p in all() {
            let two = p.strokes == 2;
            assert_eq!(p.scavenge_ports.is_some(), two, "{}", p.name);
            if two {
                assert_eq!(
                    p.operating.crankcase_pressure_bar, p.combustion.intake_pressure_bar,
                    "{}",
                    p.name
                );
            }
            if let Some(sp) = p.scavenge_ports {
                assert!(sp.open_fraction > 0.0 && sp.open_fraction < 1.0);
            }
        }
    }

    #[test]
    fn named_oils_reproduce_seed_001_table_3() {
        // Seed 001 Table 3 [mPa s] at 40, 100 and 160 C.
        let table3 = [
            ("sae10w40", [70.435, 12.286, 4.520]),
            ("sae20w40", [97.951, 15.273, 5.212]),
        ];
        for (name, eta) in table3 {
            for (t, e) in [40.0, 100.0, 160.0].into_iter().zip(eta) {
                let v = vogel_mpa_s(name, t);
                assert!(
                    (v / e - 1.0).abs() < 1e-3,
                    "{name} at {t} C: {v} against {e}"
                );
            }
        }
        // Table 4's 10W40 constants are what Table 3 is not: 32-35 % thinner hot.
        let (a, b, c) = SAE10W40_TABLE4_VOGEL;
        let t4 = |t: f64| a * (b / (t + c)).exp();
        assert!((t4(100.0) / 12.286 - 1.0) < -0.3);
        assert!((t4(160.0) / 4.520 - 1.0) < -0.3);
    }
}

crate::object_only!(OilProperties,);
