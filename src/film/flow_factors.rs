//! Patir-Cheng flow and shear-stress factors for the average Reynolds equation,
//! isotropic roughness (surface pattern gamma = 1), as functions of the film ratio
//! H = h / sigma (nominal gap over composite rms roughness).
//!
//! Average Reynolds equation (seed 001 eq 17, seed 002 eq 4; Patir & Cheng 1978):
//!
//! d/dx(phi_x rho h^3/(12 eta) dp/dx) = (u/2) d(rho h_T)/dx + (u/2) sigma d(rho phi_s)/dx
//!                                      + d(rho h_T)/dt
//!
//! Shear stress (Patir & Cheng 1979; seed 001 eq 19):
//! tau = (eta u / h)(phi_f + phi_fs) - phi_fp (h/2) dp/dx.
//!
//! The fits below are Patir and Cheng's for gamma = 1, quoted for H > 0.5; below that
//! they are used as written (they stay finite and positive, and the asperities carry
//! the load there). Both surfaces may be rough: phi_s and phi_fs carry the factor
//! (Vr_liner - Vr_ring), Vr = sigma_i^2 / sigma^2, with the liner the moving surface
//! in the ring frame (Patir & Cheng 1978, eq for two rough surfaces).

use std::f64::consts::{PI, SQRT_2};

/// Pressure flow factor phi_x(H) = 1 - 0.90 exp(-0.56 H) (gamma = 1) [-].
#[inline]
pub fn phi_x(h_ratio: f64) -> f64 {
    1.0 - 0.90 * (-0.56 * h_ratio).exp()
}

/// d phi_x / dH.
#[inline]
pub fn dphi_x(h_ratio: f64) -> f64 {
    0.90 * 0.56 * (-0.56 * h_ratio).exp()
}

/// phi_x(H) and d phi_x / dH together (one exponential; the same values as
/// [`phi_x`] and [`dphi_x`]).
#[inline]
pub fn phi_x_and_derivative(h_ratio: f64) -> (f64, f64) {
    let e = (-0.56 * h_ratio).exp();
    (1.0 - 0.90 * e, 0.90 * 0.56 * e)
}

/// Decay rate of the exponential in phi_x [-].
pub const PHI_X_DECAY: f64 = 0.56;
/// Decay rate of the exponential in the H > 5 branch of Phi_s [-].
pub const PHI_S_DECAY: f64 = 0.25;
/// Upper end of the near-contact branch of Phi_s [-].
pub const PHI_S_JOIN: f64 = 5.0;

/// phi_x and d phi_x / dH from e = exp(-0.56 H) (the same formula as
/// [`phi_x_and_derivative`]). A caller whose gaps are h_m + h_s at fixed h_s can
/// form e as exp(-0.56 h_m/sigma) exp(-0.56 h_s/sigma), one exponential per film
/// instead of one per face (the product differs from the direct exponential by
/// rounding only).
#[inline]
pub fn phi_x_from_decay(e: f64) -> (f64, f64) {
    (1.0 - 0.90 * e, 0.90 * PHI_X_DECAY * e)
}

/// Phi_s and d Phi_s / dH on the H > 5 branch from e = exp(-0.25 H) (the same
/// formula as [`phi_s_and_derivative`] there; see [`phi_x_from_decay`] for the use).
#[inline]
pub fn phi_s_high_from_decay(e: f64) -> (f64, f64) {
    let ps = 1.126 * e;
    (ps, -PHI_S_DECAY * ps)
}

/// Shear flow factor of one rough moving surface, Phi_s(H) (gamma = 1):
/// 1.899 H^0.98 exp(-0.92 H + 0.05 H^2) for H <= 5, 1.126 exp(-0.25 H) above [-].
/// (The two branches meet within 0.3 % at H = 5.)
#[inline]
pub fn phi_s(h_ratio: f64) -> f64 {
    if h_ratio <= PHI_S_JOIN {
        // H^0.98 exp(q) as one exponential of (0.98 ln H + q).
        1.899 * (0.98 * h_ratio.ln() - 0.92 * h_ratio + 0.05 * h_ratio * h_ratio).exp()
    } else {
        1.126 * (-0.25 * h_ratio).exp()
    }
}

/// d Phi_s / dH.
#[inline]
pub fn dphi_s(h_ratio: f64) -> f64 {
    if h_ratio <= 5.0 {
        phi_s(h_ratio) * (0.98 / h_ratio - 0.92 + 0.10 * h_ratio)
    } else {
        -0.25 * phi_s(h_ratio)
    }
}

/// Phi_s(H) and d Phi_s / dH together (one evaluation of Phi_s; the same values as
/// [`phi_s`] and [`dphi_s`]).
#[inline]
pub fn phi_s_and_derivative(h_ratio: f64) -> (f64, f64) {
    let ps = phi_s(h_ratio);
    if h_ratio <= 5.0 {
        (ps, ps * (0.98 / h_ratio - 0.92 + 0.10 * h_ratio))
    } else {
        (ps, -0.25 * ps)
    }
}

/// Shear stress factor for the sliding term, phi_f(H) (Patir & Cheng 1979):
/// with z = H/3,
/// H <= 3: (35/32) z {(1 - z^2)^3 ln(300 (1 + z)) + (1/60)[-55 + z(132 + z(345 +
/// z(-160 + z(-405 + z(60 + 147 z)))))]},
/// H > 3: (35/32) z {(1 - z^2)^3 ln((z + 1)/(z - 1)) + (z/15)[66 + z^2 (30 z^2 - 80)]}.
/// Continuous at H = 3 (both give 7/6) and tends to 1 for a thick film.
pub fn phi_f(h_ratio: f64) -> f64 {
    let z = h_ratio / 3.0;
    let w = 1.0 - z * z;
    let w3 = w * w * w;
    if h_ratio <= 3.0 {
        let poly = -55.0
            + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0 + z * (60.0 + 147.0 * z)))));
        35.0 / 32.0 * z * (w3 * (300.0 * (1.0 + z)).ln() + poly / 60.0)
    } else if h_ratio < 60.0 {
        35.0 / 32.0
            * z
            * (w3 * ((z + 1.0) / (z - 1.0)).ln()
                + z / 15.0 * (66.0 + z * z * (30.0 * z * z - 80.0)))
    } else {
        // The closed form cancels catastrophically for large z; its expansion is
        // 1 + 1/(9 z^2) + O(z^-4) (checked against 50-digit arithmetic: the error
        // at H = 60 is below 3e-8).
        1.0 + 1.0 / (9.0 * z * z)
    }
}

/// Shear stress factor from the roughness of one moving surface, Phi_fs(H)
/// (gamma = 1): 11.1 H^2.31 exp(-2.38 H + 0.11 H^2) for H <= 7, 0 above [-].
#[inline]
pub fn phi_fs(h_ratio: f64) -> f64 {
    if h_ratio <= 7.0 {
        11.1 * (2.31 * h_ratio.ln() - 2.38 * h_ratio + 0.11 * h_ratio * h_ratio).exp()
    } else {
        0.0
    }
}

/// Shear stress factor of the pressure term, phi_fp(H) = 1 - 1.40 exp(-0.66 H)
/// (gamma = 1) [-].
#[inline]
pub fn phi_fp(h_ratio: f64) -> f64 {
    1.0 - 1.40 * (-0.66 * h_ratio).exp()
}

/// Expected (average) gap h_T for Gaussian roughness of rms sigma at nominal gap h
/// (Patir & Cheng 1978): h_T = (h/2)[1 + erf(H/sqrt 2)] + (sigma/sqrt(2 pi)) exp(-H^2/2).
/// Equals h to machine precision once H > 6 [m]. Returns (h_T, dh_T/dh).
#[inline]
pub fn average_gap(h: f64, sigma: f64) -> (f64, f64) {
    let hr = h / sigma;
    if hr > 8.0 {
        return (h, 1.0);
    }
    let cdf = 0.5 * libm::erfc(-hr / SQRT_2);
    let pdf = (-0.5 * hr * hr).exp() / (2.0 * PI).sqrt();
    (h * cdf + sigma * pdf, cdf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_for_thick_films() {
        assert!((phi_x(100.0) - 1.0).abs() < 1e-12);
        assert!(phi_s(100.0) < 1e-10);
        assert!((phi_f(200.0) - 1.0).abs() < 1e-4);
        assert!((phi_fp(100.0) - 1.0).abs() < 1e-12);
        assert_eq!(phi_fs(8.0), 0.0);
        let (ht, d) = average_gap(10e-6, 0.3e-6);
        assert_eq!((ht, d), (10e-6, 1.0));
    }

    #[test]
    fn phi_f_is_continuous_and_smooth_at_its_joins() {
        let a = phi_f(3.0 - 1e-9);
        let b = phi_f(3.0 + 1e-9);
        assert!(
            (a - 7.0 / 6.0).abs() < 1e-6 && (b - 7.0 / 6.0).abs() < 1e-6,
            "{a} {b}"
        );
        let c = phi_f(60.0 - 1e-9);
        let d = phi_f(60.0 + 1e-9);
        assert!((c - d).abs() < 1e-5, "{c} {d}");
        // phi_f grows toward contact (the log singularity of Patir-Cheng).
        assert!(phi_f(1.0) > phi_f(3.0));
    }

    #[test]
    fn derivatives_match_differences() {
        for h in [0.7, 1.5, 3.0, 4.9, 6.0] {
            let e = 1e-6;
            let fd = (phi_x(h + e) - phi_x(h - e)) / (2.0 * e);
            assert!((fd - dphi_x(h)).abs() < 1e-8);
            let fd = (phi_s(h + e) - phi_s(h - e)) / (2.0 * e);
            assert!((fd - dphi_s(h)).abs() < 1e-7, "{h}");
            assert_eq!(phi_x_and_derivative(h), (phi_x(h), dphi_x(h)));
            assert_eq!(phi_s_and_derivative(h), (phi_s(h), dphi_s(h)));
        }
        // The separable forms against the direct ones, with the exponential split
        // as h_m and h_s parts.
        for (hm, hs) in [(0.5, 4.7), (3.0, 12.0), (8.0, 50.0)] {
            let hr: f64 = hm + hs;
            let ex = (-PHI_X_DECAY * hm).exp() * (-PHI_X_DECAY * hs).exp();
            let (a, da) = phi_x_from_decay(ex);
            let (b, db) = phi_x_and_derivative(hr);
            assert!((a - b).abs() <= 4.0 * f64::EPSILON && (da - db).abs() <= 1e-14 * db.abs());
            let es = (-PHI_S_DECAY * hm).exp() * (-PHI_S_DECAY * hs).exp();
            let (c, dc) = phi_s_high_from_decay(es);
            let (d, dd) = phi_s_and_derivative(hr);
            assert!((c - d).abs() <= 1e-14 * d && (dc - dd).abs() <= 1e-14 * dd.abs());
        }
        let s = 0.3e-6;
        for h in [0.1e-6, 0.5e-6, 1.0e-6] {
            let e = 1e-12;
            let fd = (average_gap(h + e, s).0 - average_gap(h - e, s).0) / (2.0 * e);
            assert!((fd - average_gap(h, s).1).abs() < 1e-6);
        }
    }

    #[test]
    fn average_gap_is_the_gaussian_expectation() {
        // E[max(h + z sigma, 0)] by brute-force quadrature over z ~ N(0, 1).
        let s = 1.0;
        for h in [0.0, 0.5, 1.0, 2.0] {
            let n = 200_000;
            let (lo, hi) = (-12.0, 12.0);
            let dz = (hi - lo) / n as f64;
            let mut acc = 0.0;
            for k in 0..n {
                let z = lo + (k as f64 + 0.5) * dz;
                let g = (h + z * s).max(0.0);
                acc += g * (-0.5 * z * z).exp() / (2.0 * PI).sqrt() * dz;
            }
            assert!((acc - average_gap(h, s).0).abs() < 1e-8, "{h}");
        }
    }
}
