//! The ring pack of the request: the top ring's running (hot) end gap from the
//! ring's and the liner's temperatures, the pack's volumes and orifices in SI
//! (docs/model.md §5; seed 002 Fig. 2), and a deactivated cylinder's trapped
//! charge (docs/model.md §2).

use super::design::Design;
use super::engine::EngineConfig;
use super::error::{fmt_num, InputError};
use super::{range, OperatingInput, GAS_CONSTANT, GAS_GAMMA};
use crate::cycle::evaporation::{Evaporation, Volatility};
use crate::engine::{Geometry, LinerTemperature, PressureTrace};
use crate::gas::pack::Node;
use crate::gas::pack::{groove_volume_m3, land_volume_m3, ScavengePorts};
use crate::gas::{Gas, RingPack, TopRingGroove};
use crate::lubricant::Lubricant;
use crate::model::TrappedCharge;
use crate::model::{PackLand, PackRingKind};
use crate::presets::{FacePreset, LowerRingsPreset, Preset};
use crate::ring::{BarrelProfile, RingElastic};
use std::f64::consts::PI;

/// The temperature at which the ring's end gap is measured [C].
const ASSEMBLY_TEMPERATURE_C: f64 = 20.0;

/// The top ring running in its groove, and the pack around it.
pub(super) struct Pack {
    /// The ring with its hot end gap.
    pub ring: RingElastic,
    pub pack: RingPack,
    /// The faces of the rings below it.
    pub lands: Vec<PackLand>,
}

/// The hot ring and the pack of the request; an error if the ring butts.
pub(super) fn resolve_pack(
    op: &OperatingInput,
    preset: &Preset,
    design: &Design,
    liner: &LinerTemperature,
    geometry: &Geometry,
) -> Result<Pack, InputError> {
    let pk = preset.pack;
    let ring_t_c = range::RING_TEMPERATURE_C
        .check(op.ring_temperature_c.unwrap_or(pk.top_ring_temperature_c))?;
    let piston_t_c = range::PISTON_TEMPERATURE_C
        .check(op.piston_temperature_c.unwrap_or(pk.piston_temperature_c))?;
    let gap_mm = design.resolved.end_gap_mm;
    let liner_mean_c = liner.mean_k(geometry.stroke_m()) - 273.15;
    // Thermal closure of the gap from assembly at 20 C (docs/model.md §5).
    let hot_gap_m = crate::ring::elastic::hot_gap(
        gap_mm * 1e-3,
        geometry.bore_m,
        pk.liner_expansion_per_k,
        liner_mean_c - ASSEMBLY_TEMPERATURE_C,
        pk.ring_expansion_per_k,
        ring_t_c - ASSEMBLY_TEMPERATURE_C,
    );
    if hot_gap_m <= 0.0 {
        let closure_mm = gap_mm - hot_gap_m * 1e3;
        return Err(InputError::other(
            "design.end_gap_mm",
            Some(fmt_num(gap_mm)),
            &format!("> {} mm (the thermal closure)", fmt_num(closure_mm)),
            format!(
                "design.end_gap_mm = {} mm: the ring butts. Its ends close by {} mm from 20 C \
                 to running (ring at {} C, liner at {} C on average), so the cold gap must be \
                 above {} mm",
                fmt_num(gap_mm),
                fmt_num(closure_mm),
                fmt_num(ring_t_c),
                fmt_num(liner_mean_c),
                fmt_num(closure_mm)
            ),
        ));
    }
    let mut ring = design.ring;
    ring.end_gap_m = hot_gap_m;
    let pack = ring_pack(preset, design, &ring, geometry, piston_t_c);
    pack.validate()
        .map_err(|m| InputError::other("preset", Some(preset.name.to_string()), "", m))?;
    let lands = pack_lands(preset, design, geometry.bore_m);
    Ok(Pack { ring, pack, lands })
}

/// The faces of the rings below the top ring (docs/model.md §15): the second
/// ring's below the second land, then the oil ring's two lands below the third
/// land, or (the marine engine) compression rings like the second, each a third
/// land's height below the one before. Depths from the top ring's face centre.
fn pack_lands(preset: &Preset, design: &Design, bore: f64) -> Vec<PackLand> {
    let pk = &preset.pack;
    let d = &design.resolved;
    let h = pk.land_height_mm.map(|v| v * 1e-3);
    let b1 = design.ring.axial_height_m;
    let b2 = pk.second_ring_axial_height_mm * 1e-3;
    let face = |b: f64, f: FacePreset| BarrelProfile {
        axial_height_m: b,
        crown_height_m: f.crown_height_um * 1e-6,
        barrel_offset_m: f.barrel_offset_um * 1e-6,
    };
    let second_length = PI * bore - d.second_ring_hot_gap_mm * 1e-3;
    let lower_length = PI * bore - d.oil_ring_hot_gap_mm * 1e-3;
    let compression = |ring, depth: f64, tension: f64, length: f64, above, back, below| PackLand {
        ring,
        profile: face(b2, pk.second_ring_face),
        elastic_pressure_pa: 2.0 * tension / (bore * b2),
        depth_below_top_m: depth,
        face_length_m: length,
        above,
        back,
        below,
    };
    let second_depth = 0.5 * b1 + h[1] + 0.5 * b2;
    let mut lands = vec![compression(
        PackRingKind::Second,
        second_depth,
        d.second_ring_tension_n,
        second_length,
        Node::Volume(2),
        Node::Volume(3),
        Node::Volume(4),
    )];
    // The top of the ring below the third land.
    let below_third = 0.5 * b1 + h[1] + b2 + h[2];
    match pk.lower_rings {
        LowerRingsPreset::OilRing(o) => {
            let (w, spacing) = (o.land_width_mm * 1e-3, o.land_spacing_mm * 1e-3);
            let centre = below_third + 0.5 * o.axial_height_mm * 1e-3;
            let p_e = 2.0 * d.oil_ring_tension_n / (bore * 2.0 * w);
            // The groove behind the oil ring and the space between its lands
            // drain to the crankcase (the drain holes of the groove).
            for (k, side) in [-0.5, 0.5].into_iter().enumerate() {
                lands.push(PackLand {
                    ring: PackRingKind::Oil,
                    profile: face(w, o.land_face),
                    elastic_pressure_pa: p_e,
                    depth_below_top_m: centre + side * spacing,
                    face_length_m: lower_length,
                    above: if k == 0 {
                        Node::Volume(4)
                    } else {
                        Node::Crankcase
                    },
                    back: Node::Crankcase,
                    below: Node::Crankcase,
                });
            }
        }
        LowerRingsPreset::CompressionRings { count } => {
            let kinds = [PackRingKind::Third, PackRingKind::Fourth];
            for (k, kind) in kinds.into_iter().take(count as usize).enumerate() {
                let depth = below_third + 0.5 * b2 + k as f64 * (b2 + h[2]);
                // The gas model lumps these rings into one orifice: the first
                // takes the third land's pressure above it, the rest the space
                // below the piston's.
                let above = if k == 0 {
                    Node::Volume(4)
                } else {
                    Node::Crankcase
                };
                lands.push(compression(
                    kind,
                    depth,
                    d.oil_ring_tension_n,
                    lower_length,
                    above,
                    above,
                    Node::Crankcase,
                ));
            }
        }
    }
    lands
}

/// The preset's ring pack in SI around the top ring `ring` (its hot gap set).
fn ring_pack(
    preset: &Preset,
    design: &Design,
    ring: &RingElastic,
    geometry: &Geometry,
    piston_t_c: f64,
) -> RingPack {
    let bore = geometry.bore_m;
    let pk = preset.pack;
    let a1 = preset.ring_radial_thickness_mm * 1e-3;
    let b1 = ring.axial_height_m;
    let s1 = pk.side_clearance_um[0] * 1e-6;
    let s2 = pk.side_clearance_um[1] * 1e-6;
    let a2 = pk.second_ring_radial_width_mm * 1e-3;
    let b2 = pk.second_ring_axial_height_mm * 1e-3;
    let c = pk.land_clearance_mm.map(|v| v * 1e-3);
    let h = pk.land_height_mm.map(|v| v * 1e-3);
    let d = pk.groove_back_depth_mm.map(|v| v * 1e-3);
    RingPack {
        bore_m: bore,
        volumes_m3: [
            land_volume_m3(bore, c[0], h[0]),
            groove_volume_m3(bore, a1, b1, s1, d[0]),
            land_volume_m3(bore, c[1], h[1]),
            groove_volume_m3(bore, a2, b2, s2, d[1]),
            land_volume_m3(bore, c[2], h[2]),
        ],
        land_clearance_m: c,
        top: TopRingGroove {
            side_clearance_m: s1,
            radial_width_m: a1,
            mass_per_length_kg_m: preset.ring_density_kg_m3 * a1 * b1,
            hot_gap_m: ring.end_gap_m,
            wetted_flank_width_m: pk.flank_wetted_fraction * a1,
            elastic_pressure_pa: ring.elastic_pressure(bore),
            back_depth_m: d[0],
            face_leak_area_m2: 0.0,
        },
        second_gap_m: design.resolved.second_ring_hot_gap_mm * 1e-3,
        second_side_clearance_m: s2,
        second_radial_width_m: a2,
        oil_gap_m: design.resolved.oil_ring_hot_gap_mm * 1e-3,
        land_spans_m: [
            (h[0] + b1, h[0] + b1 + h[1]),
            (h[0] + b1 + h[1] + b2, h[0] + b1 + h[1] + b2 + h[2]),
        ],
        ports: preset.scavenge_ports.map(|sp| ScavengePorts {
            top_edge_m: geometry.distance_from_tdc_m(
                crate::engine::pressure::scavenge_port_opening_deg(preset.combustion.ivc_deg),
            ),
            bottom_edge_m: geometry.stroke_m(),
            open_width_m: sp.open_fraction * PI * bore,
        }),
        discharge: pk.discharge_coefficient,
        seated_gap_m: pk.seated_flank_gap_um * 1e-6,
        flank_contact_gap_m: pk.flank_contact_gap_um * 1e-6,
        gas: Gas::new(GAS_GAMMA, GAS_CONSTANT).expect("the built-in gas constants are valid"),
        gas_temperature_k: piston_t_c + 273.15,
    }
}

/// A deactivated cylinder's charge: the gas spring that holds what the ring pack
/// leaves it (no net flow over a cycle, with the liner friction not yet known:
/// `cycle::run` settles it again under the cycle's friction). Its pressure trace
/// and the charge.
pub(super) fn trapped_charge(
    pack: &RingPack,
    geometry: &Geometry,
    speed_rpm: f64,
    crankcase_bar: f64,
    engine: &EngineConfig,
    lubricant: &Lubricant,
) -> Result<(PressureTrace, TrappedCharge), InputError> {
    let omega = speed_rpm * std::f64::consts::PI / 30.0;
    let eta = lubricant.at_temperature(pack.gas_temperature_k).eta_t;
    let t = crate::gas::trapped::equilibrium(&crate::gas::trapped::Spring {
        pack,
        geom: geometry,
        omega,
        crankcase_pa: crankcase_bar * 1e5,
        index: engine.trapped_charge_index,
        flank_eta: eta,
        friction: &|_| 0.0,
        substep_deg: crate::gas::trapped::SUBSTEP_DEG,
    })
    .map_err(|m| {
        InputError::other(
            "operating.cylinder_mode",
            Some("\"cda_deactivated\"".into()),
            "",
            m,
        )
    })?;
    let spring = crate::engine::cda::gas_spring(
        geometry,
        t.bdc_pressure_pa,
        engine.trapped_charge_index,
        1.0,
    )
    .map_err(|e| InputError::other("operating.cylinder_mode", None, "", e.to_string()))?;
    Ok((
        spring,
        TrappedCharge {
            index: engine.trapped_charge_index,
            bdc_pressure_pa: t.bdc_pressure_pa,
        },
    ))
}

/// What the oil's evaporation from the liner needs (`1d`; docs/model.md §16):
/// the volatile pseudo-component boiling at `volatile_boiling_k` [K], the top
/// land's height and the cylinder's charge, taken at the BDC before firing at
/// the intake temperature from `cylinder`'s pressure there.
pub(super) fn evaporation(
    preset: &Preset,
    volatile_boiling_k: f64,
    geometry: &Geometry,
    cylinder: &PressureTrace,
) -> Evaporation {
    let bdc = geometry.strokes.cycle_deg() - 180.0;
    Evaporation {
        volatility: Volatility::from_boiling_point(volatile_boiling_k),
        top_land_height_m: preset.pack.land_height_mm[0] * 1e-3,
        charge_mass_kg: cylinder.at(bdc) * geometry.volume_m3(bdc)
            / (super::CHARGE_GAS_CONSTANT * super::INTAKE_TEMPERATURE_K),
    }
}
