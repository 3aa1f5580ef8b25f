//! Friction of the ring on the liner, per unit circumference.
//!
//! Total friction (seed 000 eq 12): f = f_v + f_b with
//!
//! * viscous: f_v = integral tau (1 - A_e/A) dx, where the Newtonian shear stress on
//!   the ring face is tau_N = theta [(eta u / h)(phi_f + w_s phi_fs) - phi_fp (h/2) dp/dx]
//!   (Patir & Cheng 1979 shear-stress factors; seed 001 eq 19), limited by Eyring:
//!   tau = tau0 asinh(tau_N / tau0). In a cavitated zone only the oil streamers
//!   (fraction theta) shear.
//! * boundary: f_b = sign(u) integral (tau0 A_e/A + zeta p_a) dx, with the real
//!   contact area fraction A_e/A = pi^2 (xi kappa sigma)^2 F_2(lambda) and the
//!   asperity pressure p_a of Greenwood-Tripp (seed 000 eq 10-13).
//!
//! Sign: forces are on the ring, +x toward the head; the liner moves at `u` in the
//! ring frame and drags the ring along with it. Units: N/m, Pa, m.

use super::flow_factors::{average_gap, phi_f, phi_fp, phi_fs, phi_s};
use super::reynolds::{Cavitation, FilmGrid, FilmState, FlowRoughness, StepConditions};

/// Friction and loads of one film state, per unit circumference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrictionPerLength {
    /// Viscous friction on the ring [N/m].
    pub viscous: f64,
    /// Boundary (asperity) friction on the ring [N/m].
    pub boundary: f64,
    /// Load carried by the film pressure [N/m].
    pub film_load: f64,
    /// Load carried by the asperities [N/m].
    pub asperity_load: f64,
    /// Largest asperity pressure on the face [Pa].
    pub max_asperity_pressure: f64,
    /// Largest film pressure on the face [Pa, absolute].
    pub max_film_pressure: f64,
}

/// Asperity law seen by the friction integral.
pub trait Asperities {
    /// Asperity pressure [Pa] at local gap h [m].
    fn pressure(&self, h: f64) -> f64;
    /// Real contact area fraction A_e/A [-] at local gap h [m].
    fn area_fraction(&self, h: f64) -> f64;
}

/// Friction and loads of the solved `state` (see the module doc for the equations).
/// `eta_node`, when given, holds the viscosity at each node of `state` (from the
/// film solver's evaluation), which saves evaluating the Roelands law again.
/// `p_c` is the cavity pressure of each node the film was solved with
/// ([`super::FilmSolver::node_cavity_pressure`]).
#[allow(clippy::too_many_arguments)]
#[allow(clippy::needless_range_loop)] // several arrays share the node index
pub fn friction(
    grid: &FilmGrid,
    state: &FilmState,
    c: &StepConditions,
    rough: &FlowRoughness,
    cavitation: Cavitation,
    asperities: &impl Asperities,
    boundary_shear_coefficient: f64,
    eta_node: Option<&[f64]>,
    p_c: &[f64],
) -> FrictionPerLength {
    let n = grid.len();
    let sigma = rough.sigma_m;
    let ws = rough.shear_flow_weight;
    let tau0 = c.oil.eyring_stress_pa;
    let mut out = FrictionPerLength::default();
    // Film fraction seen by the shear: JFO carries its own; for the Reynolds and
    // half-Sommerfeld conditions, the Couette flux leaving the last full-film node
    // is spread over the cavitated gap (streamers), theta = G_full / G.
    let mut theta_shear = vec![1.0; n];
    if matches!(cavitation, Cavitation::Jfo | Cavitation::Open) {
        theta_shear.copy_from_slice(&state.theta);
        // The trailing edge node carries the oil that leaves, the film fraction of
        // the node before it (the solver holds the edge itself at 1).
        if c.u >= 0.0 {
            theta_shear[n - 1] = state.theta[n - 2];
        } else {
            theta_shear[0] = state.theta[1];
        }
    } else {
        let g = |i: usize| {
            let h = state.h_m + grid.hs_node[i];
            average_gap(h, sigma).0 + ws * sigma * phi_s(h / sigma)
        };
        let order: Vec<usize> = if c.u >= 0.0 {
            (0..n).collect()
        } else {
            (0..n).rev().collect()
        };
        let mut g_full = g(order[0]) * state.theta[order[0]];
        for &i in &order {
            let interior = i > 0 && i + 1 < n;
            if interior && state.p[i] <= p_c[i] {
                theta_shear[i] = (g_full / g(i)).min(1.0);
            } else {
                g_full = g(i) * state.theta[i];
                theta_shear[i] = state.theta[i];
            }
        }
    }
    let hs = cavitation == Cavitation::HalfSommerfeld;
    let sign_u = if c.u > 0.0 {
        1.0
    } else if c.u < 0.0 {
        -1.0
    } else {
        0.0
    };
    for i in 0..n {
        let w = grid.weight(i);
        let h = state.h_m + grid.hs_node[i];
        let hr = h / sigma;
        let p = if hs && i > 0 && i + 1 < n {
            state.p[i].max(p_c[i])
        } else {
            state.p[i]
        };
        let dpdx = if i == 0 {
            (state.p[1] - state.p[0]) / grid.dx
        } else if i + 1 == n {
            (state.p[n - 1] - state.p[n - 2]) / grid.dx
        } else {
            let pm = if hs {
                state.p[i - 1].max(p_c[i - 1])
            } else {
                state.p[i - 1]
            };
            let pp = if hs {
                state.p[i + 1].max(p_c[i + 1])
            } else {
                state.p[i + 1]
            };
            (pp - pm) / (2.0 * grid.dx)
        };
        // The film solver's node viscosities when given (the same law at the same
        // pressure, unless half-Sommerfeld lifted a sub-cavitation node to p_cav).
        let eta = match eta_node {
            Some(e) if p == state.p[i] => e[i],
            _ => c.oil.viscosity(p),
        };
        let couette = theta_shear[i] * eta * c.u / h * (phi_f(hr) + ws * phi_fs(hr));
        // Weighted by the film fraction like the Couette term, so that the shear is
        // continuous in theta: a full-film node whose theta converged to 1 - 1e-13
        // must not lose its pressure-driven shear (an on/off switch here made the
        // friction jump by percent between Newton solutions that agree to 1e-13).
        // In a cavitated zone p is uniform and the term vanishes with dp/dx.
        let poiseuille = -theta_shear[i] * phi_fp(hr) * 0.5 * h * dpdx;
        let tau = c.oil.eyring(couette + poiseuille);
        let ae = asperities.area_fraction(h);
        let pa = asperities.pressure(h);
        out.viscous += w * tau * (1.0 - ae);
        out.boundary += w * sign_u * (tau0 * ae + boundary_shear_coefficient * pa);
        out.film_load += w * p;
        out.asperity_load += w * pa;
        out.max_asperity_pressure = out.max_asperity_pressure.max(pa);
        out.max_film_pressure = out.max_film_pressure.max(p);
    }
    out
}
