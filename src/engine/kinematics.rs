//! Exact slider-crank kinematics (no gudgeon-pin offset).
//!
//! With crank radius `r`, connecting-rod length `l`, crank angle `θ`
//! (0 = TDC) and `λ = r/l`, the piston distance below TDC is
//!
//! ```text
//! s(θ) = r + l - r cos θ - sqrt(l² - r² sin² θ)
//! ```
//!
//! Turnbull et al. (2021), eq. 7, use the first-order approximation of the
//! corresponding velocity, `U ≈ -r ω (sin θ + r/(2l) sin 2θ)`; this module uses
//! the exact form and its exact derivatives (the approximation differs by
//! `O(r ω λ³)`, see the tests).
//!
//! Sign convention: the axial coordinate is positive toward the cylinder head,
//! so the piston velocity is `-ω ds/dθ` (negative in the power stroke) and the
//! acceleration `-ω² d²s/dθ²` at constant angular speed `ω`.

use super::{check_positive, EngineError};
use std::f64::consts::PI;

/// Number of strokes per cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strokes {
    /// Four-stroke cycle, 720 deg: power 0-180, exhaust 180-360, intake
    /// 360-540, compression 540-720.
    Four,
    /// Two-stroke cycle, 360 deg, TDC at 0.
    Two,
}

impl Strokes {
    /// Length of one thermodynamic cycle \[deg\]: 720 (four-stroke) or 360 (two-stroke).
    pub fn cycle_deg(self) -> f64 {
        match self {
            Strokes::Four => 720.0,
            Strokes::Two => 360.0,
        }
    }
}

/// Cylinder and crank-train geometry.
///
/// Fields are public for reading; build with [`Geometry::new`] so that they are
/// validated. Methods never panic, but on an unvalidated geometry they may
/// return NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Cylinder bore `B` \[m\].
    pub bore_m: f64,
    /// Crank radius `r` = stroke / 2 \[m\].
    pub crank_radius_m: f64,
    /// Connecting-rod length `l` (centre to centre) \[m\].
    pub rod_length_m: f64,
    /// Geometric compression ratio `CR = (Vc + Vs) / Vc` \[-\].
    pub compression_ratio: f64,
    /// Four- or two-stroke cycle.
    pub strokes: Strokes,
}

impl Geometry {
    /// Validated geometry: bore, crank radius and rod length finite and > 0,
    /// rod length > crank radius (so `l² - r² sin² θ > 0`), compression ratio
    /// finite and > 1.
    pub fn new(
        bore_m: f64,
        crank_radius_m: f64,
        rod_length_m: f64,
        compression_ratio: f64,
        strokes: Strokes,
    ) -> Result<Self, EngineError> {
        check_positive("bore_m", bore_m)?;
        check_positive("crank_radius_m", crank_radius_m)?;
        check_positive("rod_length_m", rod_length_m)?;
        if rod_length_m <= crank_radius_m {
            return Err(EngineError::invalid(
                "rod_length_m",
                rod_length_m,
                format!("> crank_radius_m = {crank_radius_m} m"),
            ));
        }
        if !(compression_ratio.is_finite() && compression_ratio > 1.0) {
            return Err(EngineError::invalid(
                "compression_ratio",
                compression_ratio,
                "finite, > 1",
            ));
        }
        Ok(Geometry {
            bore_m,
            crank_radius_m,
            rod_length_m,
            compression_ratio,
            strokes,
        })
    }

    /// Re-check a geometry that may have been built by struct literal.
    pub fn validate(&self) -> Result<(), EngineError> {
        Geometry::new(
            self.bore_m,
            self.crank_radius_m,
            self.rod_length_m,
            self.compression_ratio,
            self.strokes,
        )
        .map(|_| ())
    }

    /// Stroke `2 r` \[m\].
    pub fn stroke_m(&self) -> f64 {
        2.0 * self.crank_radius_m
    }

    /// Piston crown area `π B² / 4` \[m²\].
    pub fn piston_area_m2(&self) -> f64 {
        0.25 * PI * self.bore_m * self.bore_m
    }

    /// Swept volume `Vs = π B²/4 · 2r` \[m³\].
    pub fn swept_volume_m3(&self) -> f64 {
        self.piston_area_m2() * self.stroke_m()
    }

    /// Clearance volume `Vc = Vs / (CR - 1)` \[m³\].
    pub fn clearance_volume_m3(&self) -> f64 {
        self.swept_volume_m3() / (self.compression_ratio - 1.0)
    }

    /// Piston distance below TDC \[m\], exact slider-crank:
    /// `s = r + l - r cos θ - sqrt(l² - r² sin² θ)`, `s(0) = 0`, `s(180°) = 2r`.
    ///
    /// Evaluated in the cancellation-free form
    /// `s = 2 r sin²(θ/2) + r² sin² θ / (l + sqrt(l² - r² sin² θ))`, so `s >= 0`.
    pub fn distance_from_tdc_m(&self, crank_deg: f64) -> f64 {
        let (r, l) = (self.crank_radius_m, self.rod_length_m);
        let th = crank_deg.to_radians();
        let half = (0.5 * th).sin();
        let rs = r * th.sin();
        let root = (l * l - rs * rs).sqrt();
        (2.0 * r * half * half + rs * rs / (l + root)).max(0.0)
    }

    /// `ds/dθ` \[m/rad\] = `r sin θ + r² sin θ cos θ / sqrt(l² - r² sin² θ)`.
    fn ds_drad(&self, th: f64) -> f64 {
        let (r, l) = (self.crank_radius_m, self.rod_length_m);
        let (sn, cs) = th.sin_cos();
        let root = (l * l - r * r * sn * sn).sqrt();
        r * sn + r * r * sn * cs / root
    }

    /// `d²s/dθ²` \[m/rad²\] =
    /// `r cos θ + r² cos 2θ / A^½ + r⁴ sin² 2θ / (4 A^{3/2})`, `A = l² - r² sin² θ`.
    fn d2s_drad2(&self, th: f64) -> f64 {
        let (r, l) = (self.crank_radius_m, self.rod_length_m);
        let sn = th.sin();
        let a = l * l - r * r * sn * sn;
        let root = a.sqrt();
        let s2 = (2.0 * th).sin();
        r * th.cos() + r * r * (2.0 * th).cos() / root + r.powi(4) * s2 * s2 / (4.0 * a * root)
    }

    /// Cylinder volume `V(θ) = Vc + π B²/4 · s(θ)` \[m³\]; `V(0) = Vc`,
    /// `V(180°) = CR · Vc`.
    pub fn volume_m3(&self, crank_deg: f64) -> f64 {
        self.clearance_volume_m3() + self.piston_area_m2() * self.distance_from_tdc_m(crank_deg)
    }

    /// `dV/dθ = π B²/4 · ds/dθ` \[m³/rad\] (θ in radians).
    pub fn dvolume_drad(&self, crank_deg: f64) -> f64 {
        self.piston_area_m2() * self.ds_drad(crank_deg.to_radians())
    }

    /// Piston axial velocity \[m/s\], positive toward the head (negative in the
    /// power stroke): `U = -ω ds/dθ`, exact, at constant angular speed
    /// `omega` \[rad/s\]. Turnbull et al. 2021 eq. 7 is its first-order
    /// approximation `-r ω (sin θ + r/(2l) sin 2θ)`.
    pub fn piston_velocity(&self, crank_deg: f64, omega: f64) -> f64 {
        -omega * self.ds_drad(crank_deg.to_radians())
    }

    /// Piston axial acceleration \[m/s²\], positive toward the head:
    /// `a = -ω² d²s/dθ²`, exact, at constant angular speed `omega` \[rad/s\].
    pub fn piston_acceleration(&self, crank_deg: f64, omega: f64) -> f64 {
        -omega * omega * self.d2s_drad2(crank_deg.to_radians())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> Geometry {
        Geometry::new(0.08904, 0.03975, 0.1381, 10.5, Strokes::Four).unwrap()
    }

    #[test]
    fn cycle_lengths() {
        assert_eq!(Strokes::Four.cycle_deg(), 720.0);
        assert_eq!(Strokes::Two.cycle_deg(), 360.0);
    }

    #[test]
    fn rejects_bad_geometry() {
        let e = Geometry::new(-0.1, 0.04, 0.14, 10.0, Strokes::Four).unwrap_err();
        assert!(e.to_string().contains("bore_m"));
        let e = Geometry::new(0.1, 0.04, 0.04, 10.0, Strokes::Four).unwrap_err();
        assert!(e.to_string().contains("rod_length_m"));
        let e = Geometry::new(0.1, 0.04, 0.14, 1.0, Strokes::Four).unwrap_err();
        assert!(e.to_string().contains("compression_ratio"));
        assert!(Geometry::new(0.1, f64::NAN, 0.14, 10.0, Strokes::Four).is_err());
        assert!(Geometry::new(0.1, 0.04, f64::INFINITY, 10.0, Strokes::Two).is_err());
    }

    #[test]
    fn position_end_points() {
        let g = geom();
        assert_eq!(g.distance_from_tdc_m(0.0), 0.0);
        assert!((g.distance_from_tdc_m(180.0) - 2.0 * g.crank_radius_m).abs() < 1e-15);
        assert!((g.distance_from_tdc_m(360.0)).abs() < 1e-15);
        assert!((g.distance_from_tdc_m(540.0) - g.stroke_m()).abs() < 1e-15);
        for i in 0..=720 {
            assert!(g.distance_from_tdc_m(i as f64) >= 0.0);
        }
    }

    #[test]
    fn position_matches_textbook_formula() {
        let g = geom();
        let (r, l) = (g.crank_radius_m, g.rod_length_m);
        for i in 0..72 {
            let th = (i as f64 * 10.0).to_radians();
            let s = r + l - r * th.cos() - (l * l - r * r * th.sin().powi(2)).sqrt();
            assert!((g.distance_from_tdc_m(i as f64 * 10.0) - s).abs() < 1e-15);
        }
    }

    #[test]
    fn volumes() {
        let g = geom();
        let vc = g.clearance_volume_m3();
        assert!((g.volume_m3(0.0) - vc).abs() < 1e-18);
        assert!((g.volume_m3(180.0) / g.volume_m3(0.0) - 10.5).abs() < 1e-12);
        assert!((g.volume_m3(180.0) - g.volume_m3(0.0) - g.swept_volume_m3()).abs() < 1e-15);
    }

    #[test]
    fn dvolume_matches_central_difference() {
        let g = geom();
        let h = 1e-3_f64;
        for i in 0..72 {
            let d = i as f64 * 10.0 + 3.0;
            let fd = (g.volume_m3(d + h) - g.volume_m3(d - h)) / (2.0 * h.to_radians());
            assert!((g.dvolume_drad(d) - fd).abs() < 1e-9 * g.swept_volume_m3());
        }
    }

    #[test]
    fn velocity_matches_central_difference_of_position() {
        let g = geom();
        let omega = 2.0 * PI * 3000.0 / 60.0;
        let h = 1e-3_f64;
        for i in 0..144 {
            let d = i as f64 * 5.0 + 1.0;
            let fd = -omega * (g.distance_from_tdc_m(d + h) - g.distance_from_tdc_m(d - h))
                / (2.0 * h.to_radians());
            let v = g.piston_velocity(d, omega);
            assert!(
                (v - fd).abs() < 1e-7 * g.crank_radius_m * omega,
                "{d}: {v} vs {fd}"
            );
        }
        // negative in the power stroke (piston moving away from the head)
        assert!(g.piston_velocity(90.0, omega) < 0.0);
        assert!(g.piston_velocity(630.0, omega) > 0.0);
    }

    #[test]
    fn acceleration_matches_central_difference_of_velocity() {
        let g = geom();
        let omega = 2.0 * PI * 3000.0 / 60.0;
        let h = 1e-3_f64;
        for i in 0..144 {
            let d = i as f64 * 5.0 + 1.0;
            let fd = (g.piston_velocity(d + h, omega) - g.piston_velocity(d - h, omega))
                / (2.0 * h.to_radians() / omega);
            let a = g.piston_acceleration(d, omega);
            assert!(
                (a - fd).abs() < 1e-6 * g.crank_radius_m * omega * omega,
                "{d}: {a} vs {fd}"
            );
        }
        // at TDC the piston decelerates toward the head: a = -r ω² (1 + λ)
        let lam = g.crank_radius_m / g.rod_length_m;
        let a0 = g.piston_acceleration(0.0, omega);
        assert!((a0 + g.crank_radius_m * omega * omega * (1.0 + lam)).abs() < 1e-9 * a0.abs());
    }

    #[test]
    fn turnbull_eq7_approximation_is_third_order_in_lambda() {
        let omega = 100.0;
        let r = 0.04;
        let mut errs = Vec::new();
        for &l in &[0.14, 0.28, 0.56] {
            let g = Geometry::new(0.09, r, l, 10.0, Strokes::Four).unwrap();
            let lam = r / l;
            let mut max_err = 0.0_f64;
            for i in 0..720 {
                let d = i as f64;
                let th = d.to_radians();
                let approx = -r * omega * (th.sin() + lam / 2.0 * (2.0 * th).sin());
                max_err = max_err.max((g.piston_velocity(d, omega) - approx).abs());
            }
            assert!(max_err <= 0.25 * r * omega * lam.powi(3), "{max_err}");
            errs.push(max_err);
        }
        // halving lambda divides the error by ~8
        assert!((errs[0] / errs[1] - 8.0).abs() < 1.0, "{errs:?}");
        assert!((errs[1] / errs[2] - 8.0).abs() < 0.5, "{errs:?}");
    }

    #[test]
    fn no_panic_on_unvalidated_geometry() {
        let g = Geometry {
            bore_m: f64::NAN,
            crank_radius_m: 1.0,
            rod_length_m: 0.5,
            compression_ratio: 1.0,
            strokes: Strokes::Two,
        };
        assert!(g.validate().is_err());
        let _ = g.volume_m3(90.0);
        let _ = g.piston_acceleration(f64::NAN, 1.0);
    }
}
