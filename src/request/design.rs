//! The ring design of the request over its preset's: checked, and the ring's
//! barrel profile and elastic ring (with its cold end gap) in SI.

use super::error::{check, InputError};
use super::{range, DesignInput, ResolvedDesign};
use crate::presets::Preset;
use crate::ring::{BarrelProfile, RingElastic};

/// The apex of the barrel stays within this share of the face's half height.
const APEX_WITHIN_HALF_FACE: f64 = 0.9;
/// The end gap is at most this share of the bore's circumference.
const END_GAP_PER_CIRCUMFERENCE: f64 = 0.05;

/// The design as resolved, with the ring it describes.
pub(super) struct Design {
    /// Boundary units, as the response reports it.
    pub resolved: ResolvedDesign,
    /// The face's barrel.
    pub profile: BarrelProfile,
    /// The ring with its cold end gap (the hot gap follows from the
    /// temperatures: [`super::pack`]).
    pub ring: RingElastic,
}

/// A gap that is at most [`END_GAP_PER_CIRCUMFERENCE`] of the bore's
/// circumference and within `r`.
fn gap_in(r: &range::Range, v: f64, bore_mm: f64) -> Result<f64, InputError> {
    check(
        r.field,
        v,
        r.min,
        (END_GAP_PER_CIRCUMFERENCE * std::f64::consts::PI * bore_mm).min(r.max),
        r.unit,
    )
}

/// The design of `d` over `preset`'s, every field checked.
pub(super) fn resolve_design(d: &DesignInput, preset: &Preset) -> Result<Design, InputError> {
    let p = &preset.design;
    let b_mm = range::AXIAL_HEIGHT_MM.check(d.axial_height_mm.unwrap_or(p.axial_height_mm))?;
    let half_um = 0.5 * APEX_WITHIN_HALF_FACE * b_mm * 1e3;
    let e_um = check(
        "design.barrel_offset_um",
        d.barrel_offset_um.unwrap_or(p.barrel_offset_um),
        -half_um,
        half_um,
        "um (the apex must stay within 90 % of the face)",
    )?;
    let tension = range::TENSION_N.check(d.tension_n.unwrap_or(p.tension_n))?;
    let gap_mm = gap_in(
        &range::END_GAP_MM,
        d.end_gap_mm.unwrap_or(p.end_gap_mm),
        preset.bore_mm,
    )?;
    let crown_um = range::CROWN_HEIGHT_UM.check(d.crown_height_um.unwrap_or(p.crown_height_um))?;
    let pk = &preset.pack;
    let second_tension = range::SECOND_RING_TENSION_N
        .check(d.second_ring_tension_n.unwrap_or(pk.second_ring_tension_n))?;
    let second_gap = gap_in(
        &range::SECOND_RING_HOT_GAP_MM,
        d.second_ring_hot_gap_mm
            .unwrap_or(pk.second_ring_hot_gap_mm),
        preset.bore_mm,
    )?;
    let oil_tension = range::OIL_RING_TENSION_N.check(
        d.oil_ring_tension_n
            .unwrap_or(preset.lower_ring_tension_n()),
    )?;
    let oil_gap = gap_in(
        &range::OIL_RING_HOT_GAP_MM,
        d.oil_ring_hot_gap_mm.unwrap_or(pk.oil_ring_hot_gap_mm),
        preset.bore_mm,
    )?;
    Ok(Design {
        resolved: ResolvedDesign {
            barrel_offset_um: e_um,
            axial_height_mm: b_mm,
            tension_n: tension,
            end_gap_mm: gap_mm,
            crown_height_um: crown_um,
            second_ring_tension_n: second_tension,
            second_ring_hot_gap_mm: second_gap,
            oil_ring_tension_n: oil_tension,
            oil_ring_hot_gap_mm: oil_gap,
        },
        profile: BarrelProfile {
            axial_height_m: b_mm * 1e-3,
            crown_height_m: crown_um * 1e-6,
            barrel_offset_m: e_um * 1e-6,
        },
        ring: RingElastic {
            tension_n: tension,
            axial_height_m: b_mm * 1e-3,
            radial_thickness_m: preset.ring_radial_thickness_mm * 1e-3,
            end_gap_m: gap_mm * 1e-3,
            youngs_modulus_pa: preset.surfaces.ring_modulus_gpa * 1e9,
        },
    })
}
