//! The fixed ranges of the request's scalar fields, each written once: the check
//! where the value enters reads it, and so does the service's OpenAPI schema
//! (`minimum` and `maximum` of the field, api/src/openapi.rs). A range that
//! depends on the request (the barrel offset within the face, the end gap under
//! the bore's circumference, a crank angle within the cycle) is checked where it
//! is known and documented on its field.

use super::error::{check, InputError};

/// A closed range [min, max] of one field, in the field's boundary unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The field's JSON path; `[]` stands for any index of an array.
    pub field: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Unit (and any condition), as an error message gives it.
    pub unit: &'static str,
}

impl Range {
    const fn new(field: &'static str, min: f64, max: f64, unit: &'static str) -> Self {
        Range {
            field,
            min,
            max,
            unit,
        }
    }

    /// `v` if it is finite and in range, else the error naming the field.
    pub fn check(&self, v: f64) -> Result<f64, InputError> {
        check(self.field, v, self.min, self.max, self.unit)
    }

    /// As [`Range::check`], for the field at `path` (an element of an array, or a
    /// field under a prefix the caller names).
    pub fn check_at(&self, path: &str, v: f64) -> Result<f64, InputError> {
        check(path, v, self.min, self.max, self.unit)
    }
}

macro_rules! ranges {
    ($($(#[$doc:meta])* $name:ident = ($field:literal, $min:expr, $max:expr, $unit:literal);)*) => {
        $($(#[$doc])* pub const $name: Range = Range::new($field, $min, $max, $unit);)*
        /// Every fixed range, for the schema.
        pub const ALL: &[Range] = &[$($name,)*];
    };
}

ranges! {
    AXIAL_HEIGHT_MM = ("design.axial_height_mm", 0.3, 30.0, "mm");
    TENSION_N = ("design.tension_n", 0.5, 5000.0, "N");
    /// The upper end is 5 % of the bore's circumference, at most 50 mm.
    END_GAP_MM = ("design.end_gap_mm", 0.01, 50.0, "mm");
    CROWN_HEIGHT_UM = ("design.crown_height_um", 0.5, 200.0, "um");
    SECOND_RING_TENSION_N = ("design.second_ring_tension_n", 0.5, 5000.0, "N");
    /// The upper end is 5 % of the bore's circumference, at most 50 mm.
    SECOND_RING_HOT_GAP_MM = ("design.second_ring_hot_gap_mm", 0.01, 50.0, "mm");
    OIL_RING_TENSION_N = ("design.oil_ring_tension_n", 0.5, 5000.0, "N");
    /// The upper end is 5 % of the bore's circumference, at most 50 mm.
    OIL_RING_HOT_GAP_MM = ("design.oil_ring_hot_gap_mm", 0.01, 50.0, "mm");
    SPEED_RPM = ("operating.speed_rpm", 10.0, 12000.0, "rpm");
    /// Every liner temperature (uniform, linear ends, table entries).
    LINER_TEMPERATURE_C = ("operating.liner_temperature_c", -40.0, 400.0, "C");
    OIL_SUPPLY_UM = ("operating.oil_supply_um", 0.01, 1000.0, "um");
    CRANKCASE_PRESSURE_BAR = ("operating.crankcase_pressure_bar", 0.3, 10.0, "bar");
    BELOW_RING_PRESSURE_FRACTION = ("operating.below_ring_pressure_fraction", 0.0, 1.0, "");
    RING_TEMPERATURE_C = ("operating.ring_temperature_c", -40.0, 500.0, "C");
    PISTON_TEMPERATURE_C = ("operating.piston_temperature_c", -40.0, 600.0, "C");
    PEAK_PRESSURE_BAR = ("operating.peak_pressure_bar", 2.0, 400.0, "bar");
    INTAKE_PRESSURE_BAR = ("operating.intake_pressure_bar", 0.2, 10.0, "bar");
    CYLINDERS = ("operating.engine.cylinders", 1.0, 32.0, "");
    BORE_ORDER = ("operating.bore_distortion[].order", 2.0, 12.0, "");
    BORE_AMPLITUDE_UM = ("operating.bore_distortion[].amplitude_um", 0.0, 100.0, "um");
    BORE_AMPLITUDE_BDC_UM = ("operating.bore_distortion[].amplitude_bdc_um", 0.0, 100.0, "um");
    BORE_PHASE_DEG = ("operating.bore_distortion[].phase_deg", -360.0, 360.0, "deg");
    /// A trace's pressures (cylinder, motored, below the ring).
    TRACE_PRESSURE_BAR = ("operating.pressure_trace.pressure_bar[]", 0.05, 500.0, "bar");
    OIL_REFERENCE_TEMPERATURE_C = ("operating.oil.reference_temperature_c", -40.0, 300.0, "C");
    OIL_VOGEL_A_MPA_S = ("operating.oil.vogel_a_mpa_s", 1e-6, 1e3, "mPa s");
    OIL_VOGEL_B_C = ("operating.oil.vogel_b_c", 0.0, 1e4, "C");
    OIL_VOGEL_C_C = ("operating.oil.vogel_c_c", 41.0, 1e3, "C (above 40 so that T + C > 0 from -40 C)");
    OIL_VISCOSITY_MPA_S = ("operating.oil.viscosity_mpa_s", 0.1, 1e4, "mPa s");
    OIL_TEMPERATURE_VISCOSITY_PER_K = ("operating.oil.temperature_viscosity_per_k", 1e-4, 0.2, "1/K");
    OIL_PRESSURE_VISCOSITY_PER_GPA = ("operating.oil.pressure_viscosity_per_gpa", 0.0, 60.0, "1/GPa");
    OIL_DENSITY_KG_M3 = ("operating.oil.density_kg_m3", 600.0, 1200.0, "kg/m^3");
    OIL_THERMAL_EXPANSION_PER_K = ("operating.oil.thermal_expansion_per_k", 0.0, 2e-3, "1/K");
    OIL_EYRING_STRESS_MPA = ("operating.oil.eyring_stress_mpa", 0.05, 100.0, "MPa");
    OIL_VOLATILE_BOILING_POINT_C = ("operating.oil.volatile_boiling_point_c", 200.0, 700.0, "C");
    CRANK_STEP_DEG = ("solver.crank_step_deg", 0.05, 5.0, "deg");
    /// The lower end is `solver.crank_step_deg`.
    MAX_CRANK_STEP_DEG = ("solver.max_crank_step_deg", 0.05, 20.0, "deg (at least solver.crank_step_deg)");
    AXIAL_NODES = ("solver.axial_nodes", 11.0, 2001.0, "");
    /// The lower end is the least count that can converge: the periodicity test
    /// compares a cycle with the one before it (`cycle::stepper`), so one cycle
    /// can never be judged periodic.
    MAX_CYCLES = ("solver.max_cycles", 2.0, 50.0, "");
    PERIODIC_TOLERANCE = ("solver.periodic_tolerance", 1e-9, 0.1, "");
    CAVITATION_PRESSURE_KPA = ("solver.cavitation_pressure_kpa", 0.0, 500.0, "kPa");
    GAS_SUBSTEP_DEG = ("solver.gas_substep_deg", 0.01, 2.0, "deg");
    /// The lower end is four stations per wavelength of the highest bore
    /// distortion order, and at least 8.
    CIRCUMFERENTIAL_NODES = ("solver.circumferential_nodes", 8.0, 96.0, "");
}
