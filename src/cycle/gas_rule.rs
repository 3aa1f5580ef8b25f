//! Pressures around the ring without a gas-flow model: the uncoupled rule.
//!
//! Above the ring and behind it (in the groove): the cylinder pressure (seed 001,
//! assumption 6: no pressure drop across the top land; the groove fills through the
//! side clearance). Below the ring (second land): either a given trace, or
//! p_below = p_cc + f (p_cyl - p_cc) with a fraction f and the crankcase pressure
//! p_cc. This is a model of the ring pack's pressure drop, kept as the `uncoupled`
//! option once the gas-flow model exists.

use crate::engine::PressureTrace;
use crate::model::GasRule;

/// Pressures at one crank angle [Pa, absolute].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingPressures {
    /// Above the ring (x = +b/2).
    pub above_pa: f64,
    /// Behind the ring (groove back).
    pub back_pa: f64,
    /// Below the ring (x = -b/2).
    pub below_pa: f64,
}

/// The pressures of the uncoupled `rule` at `crank_deg`; `None` for the coupled
/// gas model, whose pressures come from [`crate::gas`].
pub fn pressures(
    rule: &GasRule,
    cylinder: &PressureTrace,
    crank_deg: f64,
) -> Option<RingPressures> {
    let p_cyl = cylinder.at(crank_deg);
    match rule {
        GasRule::Coupled { .. } => None,
        GasRule::Uncoupled {
            below_fraction,
            crankcase_pressure_pa,
            below_trace,
        } => {
            let below = match below_trace {
                Some(t) => t.at(crank_deg),
                None => crankcase_pressure_pa + below_fraction * (p_cyl - crankcase_pressure_pa),
            };
            Some(RingPressures {
                above_pa: p_cyl,
                back_pa: p_cyl,
                below_pa: below,
            })
        }
    }
}
