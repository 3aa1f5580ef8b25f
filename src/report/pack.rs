//! The rings below the top ring in the response (boundary units): each ring's
//! cycle figures and, with traces, its friction, film and the pressures around
//! it over the cycle ([`crate::cycle::pack_rings`]).

use crate::cycle::pack_rings::LandStep;
use crate::cycle::summary::RingSummary;
use crate::cycle::CycleResult;
use crate::model::{PackLand, PackRingKind};
use serde::Serialize;

/// One ring below the top ring over the cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PackRingOut {
    /// `second`, `oil`, `third` or `fourth`.
    pub ring: &'static str,
    /// Friction work per cycle over one cylinder's swept volume [kPa].
    pub fmep_kpa: f64,
    /// Cycle-mean friction power [W].
    pub friction_power_w: f64,
    /// Smallest minimum film of its faces [um].
    pub min_film_um: f64,
    /// Where [deg].
    pub min_film_crank_deg: f64,
    /// Largest |friction| of the ring [N].
    pub peak_friction_n: f64,
    /// Where [deg].
    pub peak_friction_crank_deg: f64,
    /// Boundary share of its friction work [-].
    pub boundary_friction_share: f64,
    /// Steps at which a face's film did not converge (last cycle).
    pub failed_steps: usize,
    /// Steps that needed the bracketed fallback (last cycle).
    pub fallback_steps: usize,
    /// Share of the cycle at which a face of the ring is collapsed: pushed off
    /// the liner by the gas around it (reverse flow), that face without film
    /// or friction [-].
    pub collapsed_share: f64,
    /// Oil its uppermost face left on the liner above the ring on the
    /// downstrokes: the oil it lets up the liner [mg per cycle].
    pub oil_left_above_mg_per_cycle: f64,
}

impl PackRingOut {
    /// Its real-valued figures, by name (as on the wire).
    pub fn figures(&self) -> [(&'static str, f64); 9] {
        [
            ("fmep_kpa", self.fmep_kpa),
            ("friction_power_w", self.friction_power_w),
            ("min_film_um", self.min_film_um),
            ("min_film_crank_deg", self.min_film_crank_deg),
            ("peak_friction_n", self.peak_friction_n),
            ("peak_friction_crank_deg", self.peak_friction_crank_deg),
            ("boundary_friction_share", self.boundary_friction_share),
            (
                "oil_left_above_mg_per_cycle",
                self.oil_left_above_mg_per_cycle,
            ),
            ("collapsed_share", self.collapsed_share),
        ]
    }
}

/// One ring below the top ring, per crank step (the steps of `traces`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PackRingTraceOut {
    /// `second`, `oil`, `third` or `fourth`.
    pub ring: &'static str,
    /// Friction on the ring (its faces together), + toward the head [N].
    pub friction_n: Vec<f64>,
    /// [W]
    pub friction_power_w: Vec<f64>,
    /// Smallest minimum film of its faces [um].
    pub min_film_um: Vec<f64>,
    /// Above the ring (the land above it) [bar].
    pub above_pressure_bar: Vec<f64>,
    /// Behind the ring (its groove) [bar].
    pub back_pressure_bar: Vec<f64>,
    /// Below the ring [bar].
    pub below_pressure_bar: Vec<f64>,
}

impl PackRingTraceOut {
    /// Every trace, by name (as on the wire).
    pub fn columns(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("friction_n", &self.friction_n),
            ("friction_power_w", &self.friction_power_w),
            ("min_film_um", &self.min_film_um),
            ("above_pressure_bar", &self.above_pressure_bar),
            ("back_pressure_bar", &self.back_pressure_bar),
            ("below_pressure_bar", &self.below_pressure_bar),
        ]
    }
}

/// The figures of each ring (its faces in `lands`).
pub fn rings_out(summary: &[RingSummary], lands: &[PackLand]) -> Vec<PackRingOut> {
    summary
        .iter()
        .map(|s| PackRingOut {
            oil_left_above_mg_per_cycle: s.oil_left_above_kg_per_m
                * 1e6
                * lands
                    .iter()
                    .find(|l| l.ring == s.ring)
                    .map_or(0.0, |l| l.face_length_m),
            ring: s.ring.name(),
            fmep_kpa: s.fmep_pa * 1e-3,
            friction_power_w: s.friction_power_w,
            min_film_um: s.min_film_m * 1e6,
            min_film_crank_deg: s.min_film_crank_deg,
            peak_friction_n: s.peak_friction_n,
            peak_friction_crank_deg: s.peak_friction_crank_deg,
            boundary_friction_share: s.boundary_friction_share,
            failed_steps: s.failed_steps,
            fallback_steps: s.fallback_steps,
            collapsed_share: s.collapsed_share,
        })
        .collect()
}

/// The traces of each ring (its faces in `lands`, records in `out.pack`).
pub fn traces_out(lands: &[PackLand], out: &CycleResult) -> Vec<PackRingTraceOut> {
    out.pack_summary
        .iter()
        .map(|s| {
            let faces: Vec<&Vec<LandStep>> = lands
                .iter()
                .zip(&out.pack)
                .filter(|(l, _)| l.ring == s.ring)
                .map(|(_, f)| f)
                .collect();
            let n = out.steps.len();
            let over = |f: &dyn Fn(&[&LandStep]) -> f64| -> Vec<f64> {
                (0..n)
                    .map(|k| f(&faces.iter().map(|x| &x[k]).collect::<Vec<_>>()))
                    .collect()
            };
            PackRingTraceOut {
                ring: s.ring.name(),
                friction_n: over(&|r| r.iter().map(|x| x.friction_n).sum()),
                friction_power_w: over(&|r| r.iter().map(|x| x.friction_power_w).sum()),
                min_film_um: over(&|r| {
                    r.iter().map(|x| x.min_film_m).fold(f64::INFINITY, f64::min) * 1e6
                }),
                above_pressure_bar: over(&|r| r[0].above_pa * 1e-5),
                back_pressure_bar: over(&|r| r[0].back_pa * 1e-5),
                below_pressure_bar: over(&|r| r[r.len() - 1].below_pa * 1e-5),
            }
        })
        .collect()
}

/// The ring's summary among `summary`, if the pack has it.
pub fn ring(summary: &[RingSummary], kind: PackRingKind) -> Option<&RingSummary> {
    summary.iter().find(|s| s.ring == kind)
}

/// The rings below the second ring together (the oil ring; the marine
/// engine's rings 3 and 4): friction power [W], FMEP [Pa] and the smallest
/// film [m]; `None` where the pack has none.
pub fn lower_rings(summary: &[RingSummary]) -> Option<(f64, f64, f64)> {
    let lower: Vec<&RingSummary> = summary
        .iter()
        .filter(|s| s.ring != PackRingKind::Second)
        .collect();
    (!lower.is_empty()).then(|| {
        (
            lower.iter().map(|s| s.friction_power_w).sum(),
            lower.iter().map(|s| s.fmep_pa).sum(),
            lower
                .iter()
                .map(|s| s.min_film_m)
                .fold(f64::INFINITY, f64::min),
        )
    })
}

/// The summary's figures of the rings below the top ring and of the oil on the
/// liner, in the response's units (see [`crate::report::SummaryOut`]).
pub struct PackFigures {
    pub pack_fmep_kpa: f64,
    pub pack_friction_power_w: f64,
    pub second_ring_fmep_kpa: Option<f64>,
    pub second_ring_friction_power_w: Option<f64>,
    pub second_ring_min_film_um: Option<f64>,
    pub oil_ring_fmep_kpa: Option<f64>,
    pub oil_ring_friction_power_w: Option<f64>,
    pub oil_ring_min_film_um: Option<f64>,
    pub oil_evaporation_g_per_h: Option<f64>,
    pub oil_past_top_ring_mg_per_cycle: Option<f64>,
    pub oil_past_second_ring_mg_per_cycle: Option<f64>,
    pub oil_past_oil_ring_mg_per_cycle: Option<f64>,
}

impl PackFigures {
    /// The figures of the run `out` of the case `case`.
    pub fn of(case: &crate::model::Case, out: &CycleResult) -> Self {
        let (s, ps) = (&out.summary, &out.pack_summary);
        let cycles_per_hour = case.speed_rpm * 60.0 / (case.geometry.strokes.cycle_deg() / 360.0);
        let circumference = std::f64::consts::PI * case.geometry.bore_m;
        let top_length = case.ring.face_length(case.geometry.bore_m);
        // The oil a ring lets up over its faces' contact length [mg/cycle].
        let past = |kind: PackRingKind| {
            let length = case
                .pack_lands
                .iter()
                .find(|l| l.ring == kind)
                .map_or(0.0, |l| l.face_length_m);
            ring(ps, kind).map(|p| p.oil_left_above_kg_per_m * length * 1e6)
        };
        let below_second = ps
            .iter()
            .find(|p| p.ring != PackRingKind::Second)
            .map(|p| p.ring);
        let second = ring(ps, PackRingKind::Second);
        let lower = lower_rings(ps);
        PackFigures {
            pack_fmep_kpa: (s.fmep_pa + ps.iter().map(|p| p.fmep_pa).sum::<f64>()) * 1e-3,
            pack_friction_power_w: s.friction_power_w
                + ps.iter().map(|p| p.friction_power_w).sum::<f64>(),
            second_ring_fmep_kpa: second.map(|p| p.fmep_pa * 1e-3),
            second_ring_friction_power_w: second.map(|p| p.friction_power_w),
            second_ring_min_film_um: second.map(|p| p.min_film_m * 1e6),
            oil_ring_fmep_kpa: lower.map(|l| l.1 * 1e-3),
            oil_ring_friction_power_w: lower.map(|l| l.0),
            oil_ring_min_film_um: lower.map(|l| l.2 * 1e6),
            // [kg per m of circumference per cycle] -> [g/h].
            oil_evaporation_g_per_h: out
                .evaporated
                .as_ref()
                .map(|e| e.iter().sum::<f64>() * circumference * 1e3 * cycles_per_hour),
            oil_past_top_ring_mg_per_cycle: out
                .past_top
                .as_ref()
                .map(|e| e.iter().sum::<f64>() * top_length * 1e6),
            oil_past_second_ring_mg_per_cycle: past(PackRingKind::Second),
            oil_past_oil_ring_mg_per_cycle: below_second.and_then(past),
        }
    }
}
