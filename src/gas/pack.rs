//! The ring pack as the gas sees it: five control volumes joined by nine orifices,
//! and on a two-stroke liner two more into the scavenge ports (docs/model.md §12;
//! seed 002 Fig. 2 with one ring fewer; seed 001 assumption 4).
//!
//! ```text
//!  cylinder ──[0 top-land annulus]── V1 top land
//!  V1 ──[1 top ring end gap]──────────────────────────── V3 second land
//!  V1 ──[2 top ring upper flank]── V2 top groove ──[3 lower flank]── V3
//!  V3 ──[4 second ring end gap]───────────────────────── V5 third land
//!  V3 ──[5 second ring upper flank]── V4 second groove ──[6 lower flank]── V5
//!  V5 ──[7 oil ring (end gap)]── crankcase
//!  V1 ──[8 top ring face, open only while the ring is collapsed]── V3
//!  V3 ──[9 scavenge ports over the second land]── crankcase (scavenge space)
//!  V5 ──[10 scavenge ports over the third land]── crankcase (scavenge space)
//! ```
//!
//! * Volumes [m^3]: a land is the annulus between piston and liner,
//!   V = pi D delta h (clearance delta, height h); a groove is the space behind the
//!   ring, pi (D - 2a - d) d (b + s), plus the side clearance around it,
//!   pi (D - a) a s (ring radial width a, back depth d, axial height b, side
//!   clearance s). Volumes are constant: the ring's axial motion moves gas between
//!   the two flank clearances of one groove but hardly changes the groove's total.
//! * End gap: area g_hot delta (hot gap times the radial clearance of the land
//!   above the ring: the gap's axial channel outside the piston).
//! * Flank clearances: area pi (D - a) s_f, s_f the clearance on that side of the
//!   ring (the top ring's from its lift; the second ring sits on its lower flank).
//!   A flank in contact keeps a leakage gap of [`RingPack::seated_gap_m`] (the
//!   flow path left through the contact; 0.01 um for the SI and diesel presets, 0.02 um for the marine one) so that no area
//!   is ever zero. The orifice law over-predicts the flow of a clearance of a few
//!   um, which is viscous there; the ring spends little time at such clearances.
//! * Top ring face: area pi D g_f, g_f the gas gap between the face and the liner
//!   while the ring is collapsed radially ([`super::collapse`]); zero otherwise.
//!   Plus, where the ring does not conform to an out-of-round bore, the ring-bore
//!   gap around it, int g(theta) R dtheta (`2d` fidelity; 0 for a round bore).
//! * Top-land annulus: area pi D delta_1 (large: the top land's pressure follows
//!   the cylinder's closely, seed 001 assumption 6).
//! * The oil ring (or, for the marine preset, the rings below the second one) is a
//!   single orifice: its end gap times the third land's clearance; its flank paths
//!   are not modelled.
//! * Scavenge ports (a two-stroke liner, [`ScavengePorts`]): while a land passes
//!   the port band, its annulus opens into the ports over the length of liner
//!   they share, area w_p L(x_c), w_p the ports' open width summed round the
//!   bore, L the overlap of the land's span (at the crown's distance x_c from
//!   TDC) with the band [x_top, x_bottom]: continuous in the crank angle, zero
//!   off the band. Behind the ports is the scavenge air, which is also the
//!   space below the piston of a crosshead engine (the "crankcase" node). The
//!   top land is not linked: it follows the cylinder through its annulus
//!   (seed 001 assumption 6), whose gas exchange through the same ports is the
//!   cylinder pressure model's. Seed 002 (Fig. 7 and its text) names the ports
//!   as what ends the top ring's lift: the second land vents, the ring returns.
//!   The ring film over the ports (the liner missing under the ring over w_p)
//!   is not modelled.
//! * All volumes' gas is at one temperature, the piston's (isothermal, seed 001
//!   assumption 5): the gas that enters a crevice is cooled to the wall at once
//!   (Namazian & Heywood 1982).

use super::orifice::{Gas, Orifice};
use std::f64::consts::PI;

/// Number of control volumes.
pub const VOLUMES: usize = 5;
/// Number of orifices.
pub const ORIFICES: usize = 11;

/// A node of the network: the cylinder, a control volume (0..5) or the crankcase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    /// The cylinder (a boundary: its pressure is given).
    Cylinder,
    /// Control volume k: 0 top land, 1 top groove, 2 second land, 3 second groove,
    /// 4 third land.
    Volume(usize),
    /// The crankcase (a boundary).
    Crankcase,
}

/// The orifices' end nodes, in the order of the module doc.
pub const LINKS: [(Node, Node); ORIFICES] = [
    (Node::Cylinder, Node::Volume(0)),
    (Node::Volume(0), Node::Volume(2)),
    (Node::Volume(0), Node::Volume(1)),
    (Node::Volume(1), Node::Volume(2)),
    (Node::Volume(2), Node::Volume(4)),
    (Node::Volume(2), Node::Volume(3)),
    (Node::Volume(3), Node::Volume(4)),
    (Node::Volume(4), Node::Crankcase),
    (Node::Volume(0), Node::Volume(2)),
    (Node::Volume(2), Node::Crankcase),
    (Node::Volume(4), Node::Crankcase),
];

/// Index of the top ring's end-gap orifice.
pub const TOP_GAP: usize = 1;
/// Index of the top ring's upper-flank orifice.
pub const TOP_UPPER_FLANK: usize = 2;
/// Index of the top ring's lower-flank orifice.
pub const TOP_LOWER_FLANK: usize = 3;
/// Index of the orifice into the crankcase.
pub const TO_CRANKCASE: usize = 7;
/// Index of the orifice from the cylinder.
pub const FROM_CYLINDER: usize = 0;
/// Index of the top ring's face orifice (open while the ring is collapsed).
pub const TOP_FACE: usize = 8;
/// Indices of the scavenge-port orifices of the second and the third land (open
/// while the land passes the ports).
pub const PORTS: [usize; 2] = [9, 10];

/// The scavenge ports of a two-stroke liner, as the gas sees them (SI; module
/// doc). Distances are the crown's from TDC: the crown uncovers the ports'
/// upper edge at port opening.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScavengePorts {
    /// Upper edge of the port band below the crown's TDC position x_top [m].
    pub top_edge_m: f64,
    /// Lower edge x_bottom [m].
    pub bottom_edge_m: f64,
    /// Open width of the ports summed round the bore w_p [m]: the circumference
    /// less the bars between the ports.
    pub open_width_m: f64,
}

impl ScavengePorts {
    /// Length of liner [m] that the span `[a, b]` below the crown (a land's top
    /// and bottom, [m]) shares with the port band when the crown is `crown_m`
    /// below TDC.
    pub fn overlap_m(&self, span_m: (f64, f64), crown_m: f64) -> f64 {
        let lo = (crown_m + span_m.0).max(self.top_edge_m);
        let hi = (crown_m + span_m.1).min(self.bottom_edge_m);
        (hi - lo).max(0.0)
    }
}

/// The top ring in its groove, as its axial motion needs it (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopRingGroove {
    /// Total axial side clearance s = groove height - ring height [m].
    pub side_clearance_m: f64,
    /// Ring radial width a [m].
    pub radial_width_m: f64,
    /// Ring mass per unit circumference rho a b [kg/m].
    pub mass_per_length_kg_m: f64,
    /// Hot end gap [m].
    pub hot_gap_m: f64,
    /// Radial width of the flank clearance wetted by oil, for the squeeze damping
    /// [m].
    pub wetted_flank_width_m: f64,
    /// Elastic pressure of the ring on the liner p_e [Pa] (docs/model.md §8).
    pub elastic_pressure_pa: f64,
    /// Radial depth of the groove behind the ring d [m]: how far a collapsing ring
    /// can move inward.
    pub back_depth_m: f64,
    /// Leakage area past the face of a ring that does not conform to its bore
    /// [m^2]: the ring-bore gap summed around the ring (`2d` fidelity,
    /// [`crate::cycle::circumferential`]); 0 for a round bore.
    pub face_leak_area_m2: f64,
}

/// Geometry and gas of one ring pack (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingPack {
    /// Bore D [m].
    pub bore_m: f64,
    /// Control volumes [m^3], in the order of [`Node::Volume`].
    pub volumes_m3: [f64; VOLUMES],
    /// Radial clearance of the top, second and third lands [m].
    pub land_clearance_m: [f64; 3],
    /// The top ring.
    pub top: TopRingGroove,
    /// Second ring: hot end gap [m].
    pub second_gap_m: f64,
    /// Second ring: side clearance [m] (the ring sits on its lower flank).
    pub second_side_clearance_m: f64,
    /// Second ring: radial width [m].
    pub second_radial_width_m: f64,
    /// Oil ring (or lumped lower rings): hot end gap [m].
    pub oil_gap_m: f64,
    /// Spans of the second and the third land below the crown [m]: (top,
    /// bottom) of each, for the ports.
    pub land_spans_m: [(f64, f64); 2],
    /// The liner's scavenge ports (a two-stroke), or none.
    pub ports: Option<ScavengePorts>,
    /// Discharge coefficient of every orifice [-].
    pub discharge: f64,
    /// Leakage gap of a flank in contact [m]: the effective height of the flow
    /// path left between a seated ring and its flank.
    pub seated_gap_m: f64,
    /// Clearance at which a flank closing on the ring makes contact (the flanks'
    /// roughness) [m]: the ring seats there, and the squeeze film of the closing
    /// clearance is not thinner.
    pub flank_contact_gap_m: f64,
    /// The gas.
    pub gas: Gas,
    /// Gas temperature in every volume (the piston's) [K].
    pub gas_temperature_k: f64,
}

/// Volume of a land: the annulus between the piston's land and the bore,
/// V = pi D c h [m^3] for bore D, radial clearance c and land height h [m].
pub fn land_volume_m3(bore_m: f64, clearance_m: f64, height_m: f64) -> f64 {
    PI * bore_m * clearance_m * height_m
}

/// Volume of a ring's groove that the gas fills: behind the ring (back depth d,
/// over the groove's height b + s) and beside it (the side clearance s over the
/// ring's radial width a), V = pi (D - 2a - d) d (b + s) + pi (D - a) a s [m^3].
pub fn groove_volume_m3(
    bore_m: f64,
    radial_width_m: f64,
    axial_height_m: f64,
    side_clearance_m: f64,
    back_depth_m: f64,
) -> f64 {
    let (a, b, s, d) = (
        radial_width_m,
        axial_height_m,
        side_clearance_m,
        back_depth_m,
    );
    PI * (bore_m - 2.0 * a - d) * d * (b + s) + PI * (bore_m - a) * a * s
}

impl RingPack {
    /// Upper and lower flank clearances of the top ring at lift `z` (0 = on the
    /// lower flank, s = on the upper flank), each at least the seated gap [m].
    pub fn top_flank_gaps(&self, lift_m: f64) -> (f64, f64) {
        let s = self.top.side_clearance_m;
        let z = lift_m.clamp(0.0, s);
        ((s - z).max(self.seated_gap_m), z.max(self.seated_gap_m))
    }

    /// Slopes d/dz of [`Self::top_flank_gaps`] at lift `z` [-]: -1 and +1 where the
    /// clearance follows the lift, 0 where it is held at the seated gap or the lift
    /// at its range.
    pub fn top_flank_gap_slopes(&self, lift_m: f64) -> (f64, f64) {
        let s = self.top.side_clearance_m;
        if !(lift_m > 0.0 && lift_m < s) {
            return (0.0, 0.0);
        }
        let up = if s - lift_m > self.seated_gap_m {
            -1.0
        } else {
            0.0
        };
        let low = if lift_m > self.seated_gap_m { 1.0 } else { 0.0 };
        (up, low)
    }

    /// Flank area per unit clearance of the top ring's flank orifices [m]: the
    /// circumference at the mean flank radius.
    pub fn top_flank_length_m(&self) -> f64 {
        PI * (self.bore_m - self.top.radial_width_m)
    }

    /// Squeeze-film clearances of the upper and lower flank at lift `z`: the
    /// clearances, but not below the contact gap [m].
    pub fn top_squeeze_gaps(&self, lift_m: f64) -> (f64, f64) {
        let (u, l) = self.top_flank_gaps(lift_m);
        (
            u.max(self.flank_contact_gap_m),
            l.max(self.flank_contact_gap_m),
        )
    }

    /// The orifices at top-ring lift `lift_m`, face gap `face_gap_m` (0 unless
    /// the ring is collapsed) and the crown `crown_m` below TDC (for the ports).
    pub fn orifices(&self, lift_m: f64, face_gap_m: f64, crown_m: f64) -> [Orifice; ORIFICES] {
        let d = self.bore_m;
        let [c1, c2, c3] = self.land_clearance_m;
        let (up, low) = self.top_flank_gaps(lift_m);
        let flank_top = self.top_flank_length_m();
        let flank_second = PI * (d - self.second_radial_width_m);
        let port = |span: (f64, f64)| {
            self.ports
                .map_or(0.0, |p| p.open_width_m * p.overlap_m(span, crown_m))
        };
        let areas = [
            PI * d * c1,
            self.top.hot_gap_m * c1,
            flank_top * up,
            flank_top * low,
            self.second_gap_m * c2,
            flank_second * self.second_side_clearance_m.max(self.seated_gap_m),
            flank_second * self.seated_gap_m,
            self.oil_gap_m * c3,
            PI * d * face_gap_m + self.top.face_leak_area_m2,
            port(self.land_spans_m[0]),
            port(self.land_spans_m[1]),
        ];
        areas.map(|a| Orifice {
            area_m2: a,
            discharge: self.discharge,
        })
    }

    /// Gas mass of volume k at pressure p [kg]: p V / (R T).
    pub fn mass(&self, k: usize, p: f64) -> f64 {
        p * self.volumes_m3[k] / (self.gas.gas_constant() * self.gas_temperature_k)
    }

    /// Check the pack's data; the error names the quantity and its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| -> Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v} must be positive and finite"))
            }
        };
        positive("bore", self.bore_m)?;
        for (k, v) in self.volumes_m3.iter().enumerate() {
            positive(&format!("volume {k}"), *v)?;
        }
        for (k, c) in self.land_clearance_m.iter().enumerate() {
            positive(&format!("land clearance {k}"), *c)?;
        }
        positive("top ring side clearance", self.top.side_clearance_m)?;
        positive("top ring radial width", self.top.radial_width_m)?;
        positive("top ring mass", self.top.mass_per_length_kg_m)?;
        positive("top ring hot gap", self.top.hot_gap_m)?;
        positive("top groove back depth", self.top.back_depth_m)?;
        if !(self.top.elastic_pressure_pa.is_finite() && self.top.elastic_pressure_pa >= 0.0) {
            return Err(format!(
                "top ring elastic pressure = {} Pa must be finite and not negative",
                self.top.elastic_pressure_pa
            ));
        }
        positive("second ring gap", self.second_gap_m)?;
        positive("oil ring gap", self.oil_gap_m)?;
        positive("discharge coefficient", self.discharge)?;
        positive("seated flank gap", self.seated_gap_m)?;
        positive("flank contact gap", self.flank_contact_gap_m)?;
        positive("gas temperature", self.gas_temperature_k)?;
        if let Some(p) = self.ports {
            positive("scavenge port open width", p.open_width_m)?;
            if !(p.top_edge_m.is_finite() && p.bottom_edge_m > p.top_edge_m) {
                return Err(format!(
                    "the scavenge ports' lower edge ({} m) must be below their upper edge ({} m)",
                    p.bottom_edge_m, p.top_edge_m
                ));
            }
        }
        if self.seated_gap_m >= self.top.side_clearance_m
            || 2.0 * self.flank_contact_gap_m >= self.top.side_clearance_m
        {
            return Err(
                "the seated flank gap and twice the flank contact gap must be below the side clearance"
                    .into(),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A pack like the turnbull preset's, for the gas-model tests.
    pub fn test_pack() -> RingPack {
        RingPack {
            bore_m: 0.089,
            volumes_m3: [0.5e-6, 0.12e-6, 0.19e-6, 0.12e-6, 0.15e-6],
            land_clearance_m: [0.3e-3, 0.15e-3, 0.15e-3],
            top: TopRingGroove {
                side_clearance_m: 40e-6,
                radial_width_m: 3.5e-3,
                mass_per_length_kg_m: 7850.0 * 3.5e-3 * 1.15e-3,
                hot_gap_m: 0.11e-3,
                wetted_flank_width_m: 0.875e-3,
                elastic_pressure_pa: 2.2e5,
                back_depth_m: 0.4e-3,
                face_leak_area_m2: 0.0,
            },
            second_gap_m: 0.4e-3,
            second_side_clearance_m: 40e-6,
            second_radial_width_m: 3.5e-3,
            oil_gap_m: 0.35e-3,
            land_spans_m: [(5.2e-3, 8.7e-3), (9.9e-3, 12.9e-3)],
            ports: None,
            discharge: 0.7,
            seated_gap_m: 0.05e-6,
            flank_contact_gap_m: 1e-6,
            gas: Gas::new(1.35, 287.0).unwrap(),
            gas_temperature_k: 473.15,
        }
    }

    #[test]
    fn flank_gaps_follow_the_lift_and_never_close() {
        let p = test_pack();
        assert_eq!(p.top_flank_gaps(0.0), (40e-6, 0.05e-6));
        assert_eq!(p.top_flank_gaps(40e-6), (0.05e-6, 40e-6));
        assert_eq!(p.top_squeeze_gaps(0.0), (40e-6, 1e-6));
        let (u, l) = p.top_flank_gaps(15e-6);
        assert!((u - 25e-6).abs() < 1e-18 && (l - 15e-6).abs() < 1e-18);
        let o = p.orifices(0.0, 0.0, 0.0);
        assert!(o[..TOP_FACE].iter().all(|o| o.area_m2 > 0.0));
        assert_eq!(o[TOP_FACE].area_m2, 0.0);
        assert!(PORTS.iter().all(|&k| o[k].area_m2 == 0.0));
        assert!((o[TOP_GAP].area_m2 - 0.11e-3 * 0.3e-3).abs() < 1e-18);
        assert!(p.validate().is_ok());
    }

    #[test]
    fn a_land_opens_into_the_ports_by_the_liner_it_shares_with_them() {
        let mut p = test_pack();
        let ports = ScavengePorts {
            top_edge_m: 60e-3,
            bottom_edge_m: 80e-3,
            open_width_m: 0.15,
        };
        p.ports = Some(ports);
        let (a, b) = p.land_spans_m[0];
        // Above the band, entering it, inside it, leaving it, below it.
        for (crown, overlap) in [
            (50e-3, 0.0),
            (60e-3 - b - 1e-3, 0.0),
            (60e-3 - b + 1e-3, 1e-3),
            (70e-3, b - a),
            (80e-3 - a - 0.5e-3, 0.5e-3),
            (80e-3, 0.0),
        ] {
            assert!((ports.overlap_m((a, b), crown) - overlap).abs() < 1e-15);
            let o = p.orifices(0.0, 0.0, crown);
            assert!((o[PORTS[0]].area_m2 - 0.15 * overlap).abs() < 1e-15);
        }
        // Continuous across an edge: a crown 1 nm on either side of it.
        let edge = 60e-3 - b;
        let d = ports.overlap_m((a, b), edge + 1e-9) - ports.overlap_m((a, b), edge - 1e-9);
        assert!(d.abs() <= 1.000001e-9);
        assert!(p.validate().is_ok());
        p.ports = Some(ScavengePorts {
            bottom_edge_m: 50e-3,
            ..ports
        });
        assert!(p.validate().is_err());
    }
}
