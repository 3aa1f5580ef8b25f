//! The lubricant of the request: a named oil, or properties over the preset's.

use super::error::InputError;
use super::{range, OilInput};
use crate::lubricant::{Lubricant, ViscosityTemperature};
use crate::presets::{self, OilPreset, Preset};

/// Reference temperature of the viscosity of an oil given by properties [C].
const DEFAULT_REFERENCE_TEMPERATURE_C: f64 = 40.0;
/// Pressure-viscosity coefficient of an oil that does not give one [1/GPa].
const DEFAULT_PRESSURE_VISCOSITY_PER_GPA: f64 = 20.0;
/// Density at the reference temperature of an oil that does not give one [kg/m^3].
const DEFAULT_DENSITY_KG_M3: f64 = 860.0;
/// Thermal expansion of the density of an oil that does not give one [1/K].
const DEFAULT_THERMAL_EXPANSION_PER_K: f64 = 6.5e-4;
/// Eyring stress of an oil that does not give one [MPa].
const DEFAULT_EYRING_STRESS_MPA: f64 = 2.0;
/// Normal boiling point of the volatile pseudo-component of an oil that does not
/// give one [C] (n-docosane).
const DEFAULT_VOLATILE_BOILING_POINT_C: f64 = 369.0;

/// The lubricant of the request (a named oil or properties over the preset's
/// oil) and the normal boiling point of its volatile pseudo-component [K].
pub(super) fn resolve_oil(
    preset: &Preset,
    oil: Option<&OilInput>,
) -> Result<(Lubricant, f64), InputError> {
    let base = match preset.operating.oil {
        OilPreset::Named(n) => presets::named_oil(n).unwrap_or_default(),
        OilPreset::Properties(p) => p,
    };
    let props = match oil {
        None => base,
        Some(OilInput::Named(n)) => presets::named_oil(n).ok_or_else(|| {
            InputError::other(
                "operating.oil",
                Some(format!("\"{n}\"")),
                &format!("{} or an object of properties", presets::OIL_NAMES.join(", ")),
                format!(
                    "operating.oil = \"{n}\" is not a known oil; allowed: {} or an object of properties",
                    presets::OIL_NAMES.join(", ")
                ),
            )
        })?,
        Some(OilInput::Properties(p)) => {
            let vogel = p.vogel_a_mpa_s.is_some() || p.vogel_b_c.is_some() || p.vogel_c_c.is_some();
            let roel = p.viscosity_mpa_s.is_some() || p.temperature_viscosity_per_k.is_some();
            if vogel && roel {
                return Err(InputError::other(
                    "operating.oil",
                    None,
                    "either vogel_a_mpa_s, vogel_b_c, vogel_c_c or viscosity_mpa_s, temperature_viscosity_per_k",
                    "operating.oil: give either the Vogel constants or the Roelands pair, not both".into(),
                ));
            }
            let mut out = base;
            if vogel || roel {
                out.vogel_a_mpa_s = p.vogel_a_mpa_s;
                out.vogel_b_c = p.vogel_b_c;
                out.vogel_c_c = p.vogel_c_c;
                out.viscosity_mpa_s = p.viscosity_mpa_s;
                out.temperature_viscosity_per_k = p.temperature_viscosity_per_k;
            }
            macro_rules! take {
                ($f:ident) => {
                    if p.$f.is_some() {
                        out.$f = p.$f;
                    }
                };
            }
            take!(reference_temperature_c);
            take!(density_kg_m3);
            take!(pressure_viscosity_per_gpa);
            take!(thermal_expansion_per_k);
            take!(eyring_stress_mpa);
            take!(volatile_boiling_point_c);
            out
        }
    };
    let f = "operating.oil";
    let t_ref = range::OIL_REFERENCE_TEMPERATURE_C.check(
        props
            .reference_temperature_c
            .unwrap_or(DEFAULT_REFERENCE_TEMPERATURE_C),
    )?;
    let vt = match (props.vogel_a_mpa_s, props.vogel_b_c, props.vogel_c_c) {
        (Some(a), Some(b), Some(c)) => ViscosityTemperature::Vogel {
            a_pa_s: range::OIL_VOGEL_A_MPA_S.check(a)? * 1e-3,
            b_c: range::OIL_VOGEL_B_C.check(b)?,
            c_c: range::OIL_VOGEL_C_C.check(c)?,
        },
        (None, None, None) => match (props.viscosity_mpa_s, props.temperature_viscosity_per_k) {
            (Some(v), Some(beta)) => ViscosityTemperature::Roelands {
                eta0_pa_s: range::OIL_VISCOSITY_MPA_S.check(v)? * 1e-3,
                t0_k: t_ref + 273.15,
                beta0_per_k: range::OIL_TEMPERATURE_VISCOSITY_PER_K.check(beta)?,
            },
            _ => {
                return Err(InputError::other(
                    f,
                    None,
                    "viscosity_mpa_s with temperature_viscosity_per_k",
                    "operating.oil: the Roelands form needs both viscosity_mpa_s and temperature_viscosity_per_k".into(),
                ))
            }
        },
        _ => {
            return Err(InputError::other(
                f,
                None,
                "all three of vogel_a_mpa_s, vogel_b_c, vogel_c_c",
                "operating.oil: the Vogel form needs all three of vogel_a_mpa_s, vogel_b_c, vogel_c_c".into(),
            ))
        }
    };
    let boiling_k = range::OIL_VOLATILE_BOILING_POINT_C.check(
        props
            .volatile_boiling_point_c
            .unwrap_or(DEFAULT_VOLATILE_BOILING_POINT_C),
    )? + 273.15;
    let lubricant = Lubricant {
        viscosity_temperature: vt,
        alpha0_per_pa: range::OIL_PRESSURE_VISCOSITY_PER_GPA.check(
            props
                .pressure_viscosity_per_gpa
                .unwrap_or(DEFAULT_PRESSURE_VISCOSITY_PER_GPA),
        )? * 1e-9,
        t_ref_k: t_ref + 273.15,
        density_kg_m3: range::OIL_DENSITY_KG_M3
            .check(props.density_kg_m3.unwrap_or(DEFAULT_DENSITY_KG_M3))?,
        thermal_expansion_per_k: range::OIL_THERMAL_EXPANSION_PER_K.check(
            props
                .thermal_expansion_per_k
                .unwrap_or(DEFAULT_THERMAL_EXPANSION_PER_K),
        )?,
        eyring_stress_pa: range::OIL_EYRING_STRESS_MPA
            .check(props.eyring_stress_mpa.unwrap_or(DEFAULT_EYRING_STRESS_MPA))?
            * 1e6,
    };
    Ok((lubricant, boiling_k))
}
