//! Lubricant rheology: viscosity against temperature and pressure, density, and
//! the Eyring limiting shear stress.
//!
//! All quantities in SI: Pa s, Pa, K, kg/m^3.
//!
//! * Temperature: Vogel (seed 001, eq 1 and Table 4) or the Roelands temperature
//!   term with a thermo-viscous coefficient beta0 (seed 000, eq 9).
//! * Pressure: Roelands-Houpert (seed 000, eq 9).
//! * Density: Dowson-Higginson with thermal expansion (seed 000, eq 8).
//! * Shear: Eyring, tau = tau0 asinh(tau_N / tau0) (seed 000, eq 12 names tau0).
//!
//! Evaluation inside the film solver goes through [`OilState`], the lubricant
//! frozen at one contact temperature, so the temperature terms are computed once
//! per time step.

/// Atmospheric pressure [Pa], the reference of the pressure terms of eq 8 and 9.
pub const P_ATM: f64 = 101_325.0;

/// Roelands' asymptotic viscosity: ln(eta_inf) = -9.67 (eta_inf = 6.31e-5 Pa s).
const ROELANDS_LN_ETA_INF: f64 = -9.67;
/// Roelands' pressure constant C_p = 1.98e8 Pa (seed 000, eq 9).
const ROELANDS_CP: f64 = 1.98e8;

/// How viscosity depends on temperature at atmospheric pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViscosityTemperature {
    /// Vogel: eta = A exp(B / (T + C)), T in deg C (seed 001, eq 1; Table 4 gives
    /// A in Pa s, B and C in deg C).
    Vogel { a_pa_s: f64, b_c: f64, c_c: f64 },
    /// Roelands temperature term (seed 000, eq 9 at p = p_atm):
    /// eta = eta0 exp{(ln eta0 + 9.67) [((T - 138)/(T0 - 138))^(-S0) - 1]},
    /// S0 = beta0 (T0 - 138) / (ln eta0 + 9.67), T in K.
    Roelands {
        eta0_pa_s: f64,
        t0_k: f64,
        beta0_per_k: f64,
    },
}

/// A lubricant's properties (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lubricant {
    /// Temperature law at atmospheric pressure.
    pub viscosity_temperature: ViscosityTemperature,
    /// Pressure-viscosity coefficient alpha0 [1/Pa] (seed 000, Table 1: 2e-8).
    pub alpha0_per_pa: f64,
    /// Reference temperature of `alpha0` and of the density [K].
    pub t_ref_k: f64,
    /// Density at `t_ref_k` and atmospheric pressure [kg/m^3].
    pub density_kg_m3: f64,
    /// Thermal expansion coefficient beta of eq 8 [1/K].
    pub thermal_expansion_per_k: f64,
    /// Eyring (limiting) shear stress tau0 [Pa].
    pub eyring_stress_pa: f64,
}

impl Lubricant {
    /// Viscosity at atmospheric pressure and temperature `t_k` [Pa s].
    pub fn viscosity_at(&self, t_k: f64) -> f64 {
        match self.viscosity_temperature {
            ViscosityTemperature::Vogel { a_pa_s, b_c, c_c } => {
                let t_c = t_k - 273.15;
                a_pa_s * (b_c / (t_c + c_c)).exp()
            }
            ViscosityTemperature::Roelands {
                eta0_pa_s,
                t0_k,
                beta0_per_k,
            } => {
                let g = eta0_pa_s.ln() - ROELANDS_LN_ETA_INF;
                let s0 = beta0_per_k * (t0_k - 138.0) / g;
                let ratio = (t_k - 138.0) / (t0_k - 138.0);
                eta0_pa_s * (g * (ratio.powf(-s0) - 1.0)).exp()
            }
        }
    }

    /// Roelands pressure index Z = alpha0 C_p / (ln eta0 + 9.67), with eta0 the
    /// viscosity at the reference temperature (seed 000, text after eq 9). Z is a
    /// property of the oil, so it is fixed at `t_ref_k` rather than re-derived at
    /// every contact temperature.
    pub fn roelands_z(&self) -> f64 {
        let eta0 = self.viscosity_at(self.t_ref_k);
        self.alpha0_per_pa * ROELANDS_CP / (eta0.ln() - ROELANDS_LN_ETA_INF)
    }

    /// The lubricant frozen at contact temperature `t_k`.
    pub fn at_temperature(&self, t_k: f64) -> OilState {
        let eta_t = self.viscosity_at(t_k);
        OilState {
            eta_t,
            g: eta_t.ln() - ROELANDS_LN_ETA_INF,
            z: self.roelands_z(),
            rho_t: self.density_kg_m3 * (1.0 - self.thermal_expansion_per_k * (t_k - self.t_ref_k)),
            eyring_stress_pa: self.eyring_stress_pa,
        }
    }

    /// Check that the properties are physical over `t_min_k..t_max_k`; the error
    /// names the property, its value and the allowed range.
    pub fn validate(&self, t_min_k: f64, t_max_k: f64) -> Result<(), String> {
        let check = |name: &str, v: f64, lo: f64, hi: f64| -> Result<(), String> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(format!(
                    "{name} = {v} is outside the allowed range [{lo}, {hi}]"
                ))
            }
        };
        check("alpha0_per_pa", self.alpha0_per_pa, 0.0, 1e-7)?;
        check("density_kg_m3", self.density_kg_m3, 500.0, 1500.0)?;
        check(
            "thermal_expansion_per_k",
            self.thermal_expansion_per_k,
            0.0,
            2e-3,
        )?;
        check("eyring_stress_pa", self.eyring_stress_pa, 1e4, 1e9)?;
        for t in [t_min_k, t_max_k] {
            let eta = self.viscosity_at(t);
            if !(eta.is_finite() && (1e-5..=10.0).contains(&eta)) {
                return Err(format!(
                    "viscosity at {:.1} C = {eta} Pa s is outside the allowed range [1e-5, 10] Pa s; check the viscosity parameters",
                    t - 273.15
                ));
            }
            let rho = self.at_temperature(t).rho_t;
            if rho.is_nan() || rho <= 0.0 {
                return Err(format!(
                    "density at {:.1} C = {rho} kg/m^3 is not positive; check thermal_expansion_per_k",
                    t - 273.15
                ));
            }
        }
        Ok(())
    }
}

/// The lubricant at one temperature: the pressure-dependent laws of eq 8 and 9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OilState {
    /// Viscosity at this temperature and atmospheric pressure [Pa s].
    pub eta_t: f64,
    g: f64,
    z: f64,
    rho_t: f64,
    /// Eyring stress [Pa].
    pub eyring_stress_pa: f64,
}

impl OilState {
    /// Roelands-Houpert viscosity at absolute pressure `p` [Pa] (seed 000, eq 9):
    /// eta = eta_T exp{(ln eta_T + 9.67)[(1 + (p - p_atm)/1.98e8)^Z - 1]}.
    /// Below atmospheric pressure the pressure term is taken as zero (the law is
    /// fitted for p >= p_atm).
    #[inline]
    pub fn viscosity(&self, p: f64) -> f64 {
        let dp = (p - P_ATM).max(0.0);
        if dp == 0.0 {
            return self.eta_t;
        }
        self.eta_t * (self.g * ((1.0 + dp / ROELANDS_CP).powf(self.z) - 1.0)).exp()
    }

    /// Viscosity [Pa s] and its pressure derivative d eta / dp [Pa s / Pa] at `p`.
    #[inline]
    pub fn viscosity_and_derivative(&self, p: f64) -> (f64, f64) {
        let dp = p - P_ATM;
        if dp <= 0.0 {
            return (self.eta_t, 0.0);
        }
        let base = 1.0 + dp / ROELANDS_CP;
        let pz = base.powf(self.z);
        let eta = self.eta_t * (self.g * (pz - 1.0)).exp();
        (eta, eta * self.g * self.z * pz / (base * ROELANDS_CP))
    }

    /// Dowson-Higginson density at absolute pressure `p` [kg/m^3] (seed 000, eq 8):
    /// rho = rho_T [1 + 6e-10 dp / (1 + 1.7e-9 dp)], dp = p - p_atm.
    #[inline]
    pub fn density(&self, p: f64) -> f64 {
        let dp = p - P_ATM;
        self.rho_t * (1.0 + 6e-10 * dp / (1.0 + 1.7e-9 * dp))
    }

    /// d rho / dp [kg/m^3/Pa] of [`OilState::density`].
    #[inline]
    pub fn ddensity_dp(&self, p: f64) -> f64 {
        let dp = p - P_ATM;
        let d = 1.0 + 1.7e-9 * dp;
        self.rho_t * 6e-10 / (d * d)
    }

    /// Density [kg/m^3] and d rho / dp [kg/m^3/Pa] at `p` together (the formulas
    /// of [`OilState::density`] and [`OilState::ddensity_dp`] with one division).
    #[inline]
    pub fn density_and_derivative(&self, p: f64) -> (f64, f64) {
        let dp = p - P_ATM;
        let inv = 1.0 / (1.0 + 1.7e-9 * dp);
        (
            self.rho_t * (1.0 + 6e-10 * dp * inv),
            self.rho_t * 6e-10 * inv * inv,
        )
    }

    /// Density at atmospheric pressure [kg/m^3].
    pub fn density_atm(&self) -> f64 {
        self.rho_t
    }

    /// Eyring shear: the Newtonian stress `tau_n` [Pa] becomes
    /// tau0 asinh(tau_n / tau0), which equals tau_n for |tau_n| << tau0 and grows
    /// only logarithmically beyond it.
    #[inline]
    pub fn eyring(&self, tau_n: f64) -> f64 {
        self.eyring_stress_pa * (tau_n / self.eyring_stress_pa).asinh()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sae10w40_vogel() -> Lubricant {
        Lubricant {
            viscosity_temperature: ViscosityTemperature::Vogel {
                a_pa_s: 0.132e-3,
                b_c: 737.81,
                c_c: 77.7,
            },
            alpha0_per_pa: 2e-8,
            t_ref_k: 313.15,
            density_kg_m3: 864.0,
            thermal_expansion_per_k: 6.5e-4,
            eyring_stress_pa: 2e6,
        }
    }

    #[test]
    fn vogel_reproduces_table4_law() {
        let oil = sae10w40_vogel();
        // A exp(B/(T+C)) by hand at 40 C: 0.132e-3 * exp(737.81/117.7)
        let hand = 0.132e-3 * (737.81f64 / 117.7).exp();
        assert!((oil.viscosity_at(313.15) - hand).abs() < 1e-15);
        // Vogel at 40 C lands near seed 001 Table 3 (70.4 mPa s) within 2 %.
        assert!((oil.viscosity_at(313.15) / 70.435e-3 - 1.0).abs() < 0.02);
        assert!(oil.viscosity_at(373.15) < oil.viscosity_at(313.15));
    }

    #[test]
    fn roelands_temperature_term_matches_beta0_at_reference() {
        let oil = Lubricant {
            viscosity_temperature: ViscosityTemperature::Roelands {
                eta0_pa_s: 59.99e-3,
                t0_k: 313.15,
                beta0_per_k: 0.04,
            },
            ..sae10w40_vogel()
        };
        assert!((oil.viscosity_at(313.15) - 59.99e-3).abs() < 1e-15);
        // d ln eta / dT at T0 equals -beta0 by construction of S0.
        let h = 1e-3;
        let d = (oil.viscosity_at(313.15 + h).ln() - oil.viscosity_at(313.15 - h).ln()) / (2.0 * h);
        assert!((d + 0.04).abs() < 1e-6, "{d}");
    }

    #[test]
    fn roelands_pressure_slope_is_alpha0_at_atmospheric() {
        let oil = sae10w40_vogel();
        let s = oil.at_temperature(313.15);
        let dp = 1e3;
        let slope = (s.viscosity(P_ATM + dp).ln() - s.viscosity(P_ATM).ln()) / dp;
        assert!((slope / 2e-8 - 1.0).abs() < 1e-3, "{slope}");
        let p = 3e7;
        let (eta, d) = s.viscosity_and_derivative(p);
        assert_eq!(eta, s.viscosity(p));
        let fd = (s.viscosity(p + 1e2) - s.viscosity(p - 1e2)) / 2e2;
        assert!((fd / d - 1.0).abs() < 1e-6);
    }

    #[test]
    fn dowson_higginson_limits_and_derivative() {
        let s = sae10w40_vogel().at_temperature(313.15);
        assert!((s.density(P_ATM) - 864.0).abs() < 1e-12);
        // Compressibility saturates at 1 + 6/17 for very high pressure.
        let r = s.density(1e13) / 864.0;
        assert!((r - (1.0 + 6.0 / 17.0)).abs() < 1e-3);
        let p = 5e7;
        let fd = (s.density(p + 10.0) - s.density(p - 10.0)) / 20.0;
        assert!((fd / s.ddensity_dp(p) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn eyring_is_newtonian_at_low_stress_and_sublinear_above() {
        let s = sae10w40_vogel().at_temperature(313.15);
        assert!((s.eyring(1e3) / 1e3 - 1.0).abs() < 1e-6);
        assert!(s.eyring(2e7) < 2e7 * 0.5);
        assert!(s.eyring(-5e6) < 0.0);
    }
}
