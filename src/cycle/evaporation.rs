//! Oil evaporating from the liner into the chamber (issue 16; seed 001 eq 26,
//! its Figs 21-23; docs/model.md §16): the part of the lube oil consumption
//! that the oil the top ring leaves on the liner above itself gives.
//!
//! Per unit area of wetted liner above the piston's crown, seed 001 eq 26 with
//! the oil vapour's partial pressure in the bulk gas taken as zero:
//!
//!   m'' = beta rho_v(T),   rho_v = p_v(T) M / (R T)   [kg/(m^2 s)]
//!
//! (the seed writes the combustion pressure for the bulk gas's side, P_film -
//! P_gas, which is far above any oil's vapour pressure and would make the flux
//! negative; we read it as the vapour's partial pressure, zero in a chamber
//! that is swept every cycle). T is the liner's temperature where the oil lies;
//! p_v the vapour pressure of one volatile pseudo-component, Clausius-Clapeyron
//! from its normal boiling point T_b, p_v = p_atm exp(-(dH/R)(1/T - 1/T_b)),
//! with n-docosane's enthalpy and molar mass ([`ENTHALPY_J_MOL`],
//! [`MOLAR_MASS_KG_MOL`]) and the oil's T_b carrying its volatility
//! (`operating.oil.volatile_boiling_point_c`). beta = h / (rho_g c_p) is the
//! mass transfer coefficient of the Chilton-Colburn analogy at a Lewis number
//! of 1 [m/s], from Woschni's heat transfer coefficient without its combustion
//! term, h = 3.26 B^-0.2 p^0.8 T_g^-0.55 (2.28 S_p)^0.8 [W/(m^2 K)] (p in kPa,
//! B in m; Heywood 1988, eq 12.19), T_g = p V / (m R) the bulk gas temperature
//! from the charge at the BDC before firing at the intake temperature.
//!
//! The flux is bounded by the oil there: a cell gives at most what it holds.
//! Units: SI.

/// Enthalpy of vaporisation of the pseudo-component [J/mol] (n-docosane near
/// its boiling point: 96 kJ/mol; held for every oil).
pub const ENTHALPY_J_MOL: f64 = 96e3;
/// Molar mass of the pseudo-component [kg/mol] (n-docosane, C22H46; held for
/// every oil: the boiling point carries the oil's volatility).
pub const MOLAR_MASS_KG_MOL: f64 = 0.3106;
/// Woschni's velocity coefficient of the compression and expansion strokes,
/// w = C1 S_p (Heywood 1988, eq 12.19) [-].
const WOSCHNI_C1: f64 = 2.28;
/// Specific heat at constant pressure of the chamber's gas [J/(kg K)] (burnt
/// gas near 1500 K; Heywood 1988, Fig. 4-10).
const GAS_CP_J_KG_K: f64 = 1200.0;
/// Gas constant of the chamber's gas [J/(kg K)].
pub const GAS_R_J_KG_K: f64 = 287.0;
/// Universal gas constant [J/(mol K)].
const R_UNIVERSAL: f64 = 8.314_462_618;

/// The oil's volatile pseudo-component (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Volatility {
    /// Normal boiling point [K].
    pub boiling_point_k: f64,
    /// Enthalpy of vaporisation [J/mol].
    pub enthalpy_j_mol: f64,
    /// Molar mass [kg/mol].
    pub molar_mass_kg_mol: f64,
}

impl Volatility {
    /// The pseudo-component boiling at `boiling_point_k` [K], with
    /// [`ENTHALPY_J_MOL`] and [`MOLAR_MASS_KG_MOL`].
    pub fn from_boiling_point(boiling_point_k: f64) -> Self {
        Self {
            boiling_point_k,
            enthalpy_j_mol: ENTHALPY_J_MOL,
            molar_mass_kg_mol: MOLAR_MASS_KG_MOL,
        }
    }

    /// Vapour pressure at `t_k` [Pa] (Clausius-Clapeyron from the normal
    /// boiling point).
    pub fn vapour_pressure_pa(&self, t_k: f64) -> f64 {
        crate::lubricant::P_ATM
            * (-(self.enthalpy_j_mol / R_UNIVERSAL) * (1.0 / t_k - 1.0 / self.boiling_point_k))
                .exp()
    }

    /// Vapour density at the oil's surface at `t_k` [kg/m^3]: p_v M / (R T).
    pub fn vapour_density_kg_m3(&self, t_k: f64) -> f64 {
        self.vapour_pressure_pa(t_k) * self.molar_mass_kg_mol / (R_UNIVERSAL * t_k)
    }
}

/// What evaporation needs of a case (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaporation {
    /// The oil's volatile pseudo-component.
    pub volatility: Volatility,
    /// Height of the top land, crown to the top ring's groove [m].
    pub top_land_height_m: f64,
    /// Mass of the cylinder's charge, for the bulk gas temperature [kg].
    pub charge_mass_kg: f64,
}

/// The mass transfer coefficient beta = h / (rho_g c_p) [m/s] between the
/// chamber's gas at `p_pa` and `t_gas_k` and the liner of a bore `bore_m`, at
/// the mean piston speed `mean_piston_speed` [m/s] (see the module doc).
pub fn mass_transfer_coefficient(
    p_pa: f64,
    t_gas_k: f64,
    bore_m: f64,
    mean_piston_speed: f64,
) -> f64 {
    let h = 3.26
        * bore_m.powf(-0.2)
        * (p_pa * 1e-3).powf(0.8)
        * t_gas_k.powf(-0.55)
        * (WOSCHNI_C1 * mean_piston_speed).powf(0.8);
    let rho_g = p_pa / (GAS_R_J_KG_K * t_gas_k);
    h / (rho_g * GAS_CP_J_KG_K)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vapour_pressure_is_one_atmosphere_at_the_boiling_point() {
        let v = Volatility::from_boiling_point(642.0);
        assert!((v.vapour_pressure_pa(642.0) / crate::lubricant::P_ATM - 1.0).abs() < 1e-15);
        // Clausius-Clapeyron: ln(p1/p2) = -(dH/R)(1/T1 - 1/T2).
        let r = (v.vapour_pressure_pa(450.0) / v.vapour_pressure_pa(500.0)).ln();
        let want = -(ENTHALPY_J_MOL / R_UNIVERSAL) * (1.0 / 450.0 - 1.0 / 500.0);
        assert!((r - want).abs() < 1e-12);
    }

    #[test]
    fn the_mass_transfer_coefficient_follows_woschni() {
        // h ~ p^0.8: beta = h / (rho c_p) ~ p^-0.2 at one temperature.
        let (b, s) = (0.089, 10.0);
        let r = mass_transfer_coefficient(4e6, 1800.0, b, s)
            / mass_transfer_coefficient(1e6, 1800.0, b, s);
        assert!((r - 4f64.powf(-0.2)).abs() < 1e-12, "{r}");
        // Heywood's example magnitude: h of order 1 kW/(m^2 K) at 40 bar,
        // 1800 K and 10 m/s in a 89 mm bore.
        let beta = mass_transfer_coefficient(4e6, 1800.0, b, s);
        let h = beta * 4e6 / (GAS_R_J_KG_K * 1800.0) * GAS_CP_J_KG_K;
        assert!((500.0..5000.0).contains(&h), "{h}");
    }
}
