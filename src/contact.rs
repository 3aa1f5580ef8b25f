//! Greenwood-Tripp rough-contact (asperity) model for the ringpack mixed-lubrication solver.
//!
//! # Model
//!
//! Two nominally flat rough surfaces with a combined Gaussian height distribution of standard
//! deviation `sigma` \[m\] are separated by a local mean-plane gap `h` \[m\]. With the film ratio
//! `lambda = h / sigma` \[-\] the Greenwood & Tripp (1970) statistical integrals are
//!
//! ```text
//! F_n(lambda) = (2 pi)^(-1/2) * integral_{lambda}^{inf} (s - lambda)^n exp(-s^2/2) ds
//! ```
//!
//! and, following Turnbull et al. 2021 (Proc IMechE D 235(7)), eqs 10-13 (seed 000):
//!
//! * asperity contact pressure (eq 10, per unit nominal area)
//!   `p_a = (16 sqrt(2) / 15) * pi * (xi kappa sigma)^2 * sqrt(sigma / kappa) * E_c * F_5/2(lambda)` \[Pa\];
//! * real contact area fraction (text after eq 12) `A_e / A = pi^2 (xi kappa sigma)^2 F_2(lambda)` \[-\];
//! * composite modulus `E_c = ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)^(-1)` \[Pa\] (as printed in eq 10;
//!   several authors use `2 / (...)` instead -- we follow the seed).
//!
//! # Exact integrals (default) vs curve fits
//!
//! [`AsperityModel::Exact`] (the default) evaluates the integrals exactly:
//! `F_0`, `F_1`, `F_2` in closed form through `erfc`, and `F_3/2`, `F_5/2` from a table of
//! `ln F` built once (~3-5 ms, [`std::sync::OnceLock`]) by composite Gauss-Legendre
//! quadrature on `lambda in [0, 15]` with spacing 0.01 (nodal values agree with the reference
//! quadrature to 2e-14), evaluated at call time by O(1) cubic Hermite interpolation that uses
//! the exact slopes `d ln F_n / d lambda = -n F_(n-1) / F_n`. Measured relative error of the
//! interpolated values is 1.2e-12 at worst on `[0, 15]`. For `lambda > 15` an asymptotic series
//! is used (relative error ~1e-15).
//! No quadrature and no allocation happen at call time.
//!
//! Two published curve fits are kept as options, for comparison with published results:
//!
//! * [`AsperityModel::Polynomial`]: quintic polynomials for `F_5/2` (Turnbull eq 11) and `F_2`
//!   (Turnbull eq 13), each with its printed cut-off;
//! * [`AsperityModel::PowerLaw`]: `F_5/2 = 4.4086e-5 (4 - lambda)^6.804` (AVL study eq 21,
//!   seed 001); the seed gives no power law for `F_2`, so this option uses the exact `F_2`.
//!
//! See [`integrals::fit_comparison_table`] for how far the fits depart from the exact values.
//!
//! # Negative gaps
//!
//! `lambda < 0` (mean planes interpenetrating) is outside the validity of the model. Nothing
//! panics: the model-level API ([`GreenwoodTripp`]) clamps `lambda` to 0 (value at `lambda = 0`,
//! derivative 0, i.e. the exact derivative of the clamped function). At the integral level,
//! [`integrals::f0`], [`integrals::f1`], [`integrals::f2`] and [`integrals::f_n_quadrature`] are
//! exact for any real `lambda`, while the tabulated [`integrals::f32()`] / [`integrals::f52`]
//! return their value at `lambda = 0`. NaN input propagates as NaN.

/// Choice of evaluation of the Greenwood-Tripp statistical integrals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AsperityModel {
    /// Exact integrals (closed form `F_2`, tabulated quadrature `F_5/2`, `F_3/2`). Default.
    #[default]
    Exact,
    /// Polynomial fits of Turnbull et al. 2021, eq 11 (`F_5/2`) and eq 13 (`F_2`) (seed 000).
    Polynomial,
    /// Power law of the AVL study, eq 21 (seed 001) for `F_5/2`; exact `F_2` for the area.
    PowerLaw,
}

/// Composite (contact) elastic modulus `E_c = ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)^(-1)` \[Pa\].
///
/// Source: Turnbull et al. 2021, eq 10 (seed 000), as printed. Note that some authors
/// (e.g. the Hertzian reduced modulus `E*` convention of Greenwood & Tripp 1970) use
/// `2 / (...)`, i.e. twice this value; ringpack follows the seed.
///
/// `e1_pa`, `e2_pa`: Young's moduli \[Pa\]; `nu1`, `nu2`: Poisson ratios \[-\].
pub fn composite_modulus(e1_pa: f64, nu1: f64, e2_pa: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1_pa + (1.0 - nu2 * nu2) / e2_pa)
}

/// Surface roughness parameters of the combined (composite) rough surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roughness {
    /// Composite RMS asperity-height standard deviation `sigma` \[m\].
    pub sigma_m: f64,
    /// Roughness parameter `xi kappa sigma` \[-\] (asperity density x radius x sigma), e.g. 0.04.
    pub xi_kappa_sigma: f64,
    /// Asperity slope parameter `sigma / kappa` \[-\] (sigma over asperity radius), e.g. 0.001.
    pub sigma_over_kappa: f64,
}

/// Greenwood-Tripp asperity contact model with precomputed constants.
///
/// `p_a(h) = K_p F_5/2(h / sigma)` with
/// `K_p = (16 sqrt(2) / 15) pi (xi kappa sigma)^2 sqrt(sigma / kappa) E_c` \[Pa\]
/// (Turnbull et al. 2021, eq 10, seed 000; Greenwood & Tripp 1970), and
/// `A_e / A = K_a F_2(h / sigma)` with `K_a = pi^2 (xi kappa sigma)^2` \[-\]
/// (Turnbull et al. 2021, text after eq 12).
///
/// Evaluation is allocation-free and O(1); it is safe to call ~10^6 times per cycle.
#[derive(Debug, Clone, Copy)]
pub struct GreenwoodTripp {
    roughness: Roughness,
    composite_modulus_pa: f64,
    model: AsperityModel,
    inv_sigma: f64,
    p_coef: f64,
    a_coef: f64,
}

impl GreenwoodTripp {
    /// Builds the model from the roughness, the composite modulus `E_c` \[Pa\] (see
    /// [`composite_modulus`]) and the choice of integral evaluation.
    ///
    /// Precomputes `K_p = (16 sqrt(2)/15) pi (xi kappa sigma)^2 sqrt(sigma/kappa) E_c` \[Pa\] and
    /// `K_a = pi^2 (xi kappa sigma)^2` \[-\] (Turnbull et al. 2021, eqs 10 and 12, seed 000).
    /// For [`AsperityModel::Exact`] the integral table is initialised here (once per process).
    ///
    /// # Panics
    ///
    /// If `sigma_m` is not finite and strictly positive.
    pub fn new(roughness: Roughness, composite_modulus_pa: f64, model: AsperityModel) -> Self {
        assert!(
            roughness.sigma_m.is_finite() && roughness.sigma_m > 0.0,
            "GreenwoodTripp: sigma_m must be finite and > 0, got {}",
            roughness.sigma_m
        );
        let xks2 = roughness.xi_kappa_sigma * roughness.xi_kappa_sigma;
        let p_coef = 16.0 * core::f64::consts::SQRT_2 / 15.0
            * core::f64::consts::PI
            * xks2
            * roughness.sigma_over_kappa.sqrt()
            * composite_modulus_pa;
        let a_coef = core::f64::consts::PI * core::f64::consts::PI * xks2;
        if model == AsperityModel::Exact {
            integrals::init_table();
        }
        Self {
            roughness,
            composite_modulus_pa,
            model,
            inv_sigma: 1.0 / roughness.sigma_m,
            p_coef,
            a_coef,
        }
    }

    /// Asperity contact pressure `p_a` \[Pa\] at local gap `h_m` \[m\] and its derivative
    /// `d p_a / d h` \[Pa/m\].
    ///
    /// `p_a = K_p F_5/2(lambda)`, `lambda = h / sigma` (Turnbull et al. 2021, eq 10, seed 000).
    /// The derivative is consistent with the value returned for each model:
    ///
    /// * `Exact`: `d p_a/dh = -(5/2) K_p F_3/2(lambda) / sigma` (identity `F_n' = -n F_(n-1)`);
    /// * `Polynomial`: the eq 11 fit is used as printed including its cut-off (`F_5/2 = 0` for
    ///   `lambda > 2.224`); where the fit is negative (only the sliver `(2.22392, 2.224]`) the
    ///   model uses `max(0, fit)` with derivative 0, so value and derivative are continuous
    ///   apart from the derivative kink at the root. Inside its range the derivative is the
    ///   analytic derivative of the quintic;
    /// * `PowerLaw`: `F_5/2 = 4.4086e-5 (4 - lambda)^6.804` for `lambda < 4`, else 0 (AVL study
    ///   eq 21, seed 001); derivative `-6.804 * 4.4086e-5 (4 - lambda)^5.804 / sigma`.
    ///
    /// For `h < 0` the film ratio is clamped to 0: the value at `h = 0` is returned with
    /// derivative 0. NaN input gives `(NaN, NaN)`.
    #[inline]
    pub fn pressure(&self, h_m: f64) -> (f64, f64) {
        let l = h_m * self.inv_sigma;
        if l.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        let clamped = l < 0.0;
        let l = if clamped { 0.0 } else { l };
        let (f, df) = match self.model {
            AsperityModel::Exact => {
                let (f52, f32) = integrals::f52_f32(l);
                (f52, -2.5 * f32)
            }
            AsperityModel::Polynomial => {
                let f = integrals::f52_polynomial(l);
                if f > 0.0 {
                    (f, integrals::f52_polynomial_derivative(l))
                } else {
                    (0.0, 0.0)
                }
            }
            AsperityModel::PowerLaw => (
                integrals::f52_power_law(l),
                integrals::f52_power_law_derivative(l),
            ),
        };
        let dp = if clamped {
            0.0
        } else {
            self.p_coef * df * self.inv_sigma
        };
        (self.p_coef * f, dp)
    }

    /// Real contact area fraction `A_e / A = pi^2 (xi kappa sigma)^2 F_2(lambda)` \[-\] at local
    /// gap `h_m` \[m\], `lambda = h / sigma` (Turnbull et al. 2021, text after eq 12, seed 000).
    ///
    /// `Exact` and `PowerLaw` use the exact closed-form `F_2` (the AVL power-law study gives no
    /// `F_2` fit). `Polynomial` uses the eq 13 fit as printed with its cut-off (`F_2 = 0` for
    /// `lambda > 2.295`) and `max(0, fit)` (the printed fit is negative on the sliver
    /// `(2.2946, 2.295]`, so the area is 0 there). `h < 0` is clamped to `h = 0`.
    #[inline]
    pub fn area_fraction(&self, h_m: f64) -> f64 {
        let l = h_m * self.inv_sigma;
        if l.is_nan() {
            return f64::NAN;
        }
        let l = l.max(0.0);
        let f = match self.model {
            AsperityModel::Exact | AsperityModel::PowerLaw => integrals::f2(l),
            AsperityModel::Polynomial => integrals::f2_polynomial(l).max(0.0),
        };
        self.a_coef * f
    }

    /// Composite roughness standard deviation `sigma` \[m\].
    pub fn sigma(&self) -> f64 {
        self.roughness.sigma_m
    }

    /// Roughness parameters the model was built with.
    pub fn roughness(&self) -> Roughness {
        self.roughness
    }

    /// Composite modulus `E_c` \[Pa\] the model was built with.
    pub fn composite_modulus(&self) -> f64 {
        self.composite_modulus_pa
    }

    /// Integral evaluation option.
    pub fn model(&self) -> AsperityModel {
        self.model
    }

    /// Pressure prefactor `K_p = (16 sqrt(2)/15) pi (xi kappa sigma)^2 sqrt(sigma/kappa) E_c`
    /// \[Pa\], so that `p_a = K_p F_5/2(lambda)` (Turnbull et al. 2021, eq 10, seed 000).
    pub fn pressure_coefficient(&self) -> f64 {
        self.p_coef
    }
}

/// Greenwood & Tripp (1970) statistical integrals
/// `F_n(lambda) = (2 pi)^(-1/2) integral_{lambda}^{inf} (s - lambda)^n exp(-s^2/2) ds` \[-\]
/// (dimensionless; `lambda = h / sigma`), exact evaluations, reference quadrature and the
/// published curve fits.
pub mod integrals {
    use std::sync::OnceLock;

    const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
    const LN_SQRT_2PI: f64 = 0.918_938_533_204_672_7;

    /// Upper end of the `ln F` table; the asymptotic series is used beyond.
    pub const TABLE_LAMBDA_MAX: f64 = 15.0;
    /// Uniform table spacing in `lambda`.
    pub const TABLE_STEP: f64 = 0.01;
    const TABLE_NODES: usize = 1501; // TABLE_LAMBDA_MAX / TABLE_STEP + 1
    const INV_STEP: f64 = 100.0;
    const ASYMPTOTIC_MAX_TERMS: usize = 40;
    /// Above this `lambda` the closed forms of `F_1`, `F_2` lose accuracy to cancellation
    /// (measured 3.5e-11 relative for `F_2` at 9) and the asymptotic series (< 4e-14 there) is
    /// used instead.
    const CLOSED_FORM_MAX: f64 = 9.0;

    /// Polynomial fit coefficients, highest power first (Turnbull et al. 2021, eq 11).
    const F52_POLY: [f64; 6] = [-0.0046, 0.0574, -0.2958, 0.7844, -1.0776, 0.6167];
    /// Cut-off of the eq 11 fit: `F_5/2 = 0` for `lambda > 2.224`.
    pub const F52_POLY_CUTOFF: f64 = 2.224;
    /// Polynomial fit coefficients, highest power first (Turnbull et al. 2021, eq 13).
    const F2_POLY: [f64; 6] = [-0.0018, 0.0281, -0.1728, 0.5258, -0.8043, 0.5003];
    /// Cut-off of the eq 13 fit: `F_2 = 0` for `lambda > 2.295`.
    pub const F2_POLY_CUTOFF: f64 = 2.295;
    const PL_COEF: f64 = 4.4086e-5;
    const PL_EXP: f64 = 6.804;
    /// Upper limit of the AVL power law: `F_5/2 = 0` for `lambda >= 4`.
    pub const POWER_LAW_CUTOFF: f64 = 4.0;

    #[inline]
    fn phi(l: f64) -> f64 {
        INV_SQRT_2PI * (-0.5 * l * l).exp()
    }

    /// `F_0(lambda) = Q(lambda) = erfc(lambda / sqrt 2) / 2` \[-\] (Greenwood & Tripp 1970;
    /// standard normal tail). Exact for any real `lambda`.
    #[inline]
    pub fn f0(l: f64) -> f64 {
        0.5 * libm::erfc(l * core::f64::consts::FRAC_1_SQRT_2)
    }

    /// `F_1(lambda) = phi(lambda) - lambda Q(lambda)` \[-\], `phi` the standard normal pdf
    /// (Greenwood & Tripp 1970). Exact for any real `lambda`; for `lambda > 9` the asymptotic
    /// series is used to avoid cancellation. Relative error < 1e-12 everywhere (measured).
    /// `F_1' = -F_0`.
    #[inline]
    pub fn f1(l: f64) -> f64 {
        if l > CLOSED_FORM_MAX {
            asymptotic(1.0, l)
        } else {
            phi(l) - l * f0(l)
        }
    }

    /// `F_2(lambda) = (1 + lambda^2) Q(lambda) - lambda phi(lambda)` \[-\]
    /// (Greenwood & Tripp 1970; used for the real contact area, Turnbull et al. 2021 eq 12).
    /// Exact for any real `lambda`; cancellation costs up to 4e-11 relative at `lambda = 9`
    /// (< 1e-12 for `lambda <= 5`), beyond which the asymptotic series is used (< 4e-14).
    /// `F_2(0) = 1/2`, `F_2' = -2 F_1`.
    #[inline]
    pub fn f2(l: f64) -> f64 {
        if l > CLOSED_FORM_MAX {
            asymptotic(2.0, l)
        } else {
            (1.0 + l * l) * f0(l) - l * phi(l)
        }
    }

    /// Exact `F_3/2(lambda)` \[-\] (Greenwood & Tripp 1970) from the `ln F` table (cubic Hermite,
    /// relative error < 1e-11 on `[0, 15]`, measured 1.2e-12) or the asymptotic series for
    /// `lambda > 15` (relative error ~1e-15). `lambda < 0` returns `F_3/2(0)`. `F_3/2' = -(3/2) F_1/2`.
    #[inline]
    pub fn f32(l: f64) -> f64 {
        f52_f32(l).1
    }

    /// Exact `F_5/2(lambda)` \[-\] (Greenwood & Tripp 1970; asperity pressure, Turnbull et al.
    /// 2021 eq 10) from the `ln F` table (cubic Hermite, relative error < 1e-11 on `[0, 15]`,
    /// measured 8e-13)
    /// or the asymptotic series for `lambda > 15` (relative error ~1e-15 up to `lambda = 35`;
    /// beyond ~37 the values are subnormal, then 0). `lambda < 0` returns `F_5/2(0) = 2^(1/4) Gamma(7/4) / sqrt(pi) = 0.61664...`.
    /// `F_5/2' = -(5/2) F_3/2`.
    #[inline]
    pub fn f52(l: f64) -> f64 {
        f52_f32(l).0
    }

    /// `(F_5/2(lambda), F_3/2(lambda))` \[-\] with a single table lookup (same accuracy and
    /// conventions as [`f52`] and [`f32()`]); what the pressure evaluation uses.
    #[inline]
    pub fn f52_f32(l: f64) -> (f64, f64) {
        if l.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        let l = l.max(0.0);
        if l > TABLE_LAMBDA_MAX {
            return (asymptotic(2.5, l), asymptotic(1.5, l));
        }
        let t = table();
        let x = l * INV_STEP;
        let i = (x as usize).min(TABLE_NODES - 2);
        let s = x - i as f64;
        let a = &t[i];
        let b = &t[i + 1];
        // cubic Hermite basis on [0, 1]
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let ln52 = h00 * a[0] + h10 * TABLE_STEP * a[1] + h01 * b[0] + h11 * TABLE_STEP * b[1];
        let ln32 = h00 * a[2] + h10 * TABLE_STEP * a[3] + h01 * b[2] + h11 * TABLE_STEP * b[3];
        (ln52.exp(), ln32.exp())
    }

    /// Asymptotic expansion for large `lambda` (obtained by expanding `exp(-t^2/2)` in
    /// `F_n = phi(lambda) int_0^inf t^n exp(-lambda t) exp(-t^2/2) dt`):
    /// `F_n ~ phi(lambda) / lambda^(n+1) * sum_k (-1)^k Gamma(n+2k+1) / (2^k k! lambda^(2k))`,
    /// i.e. `Gamma(n+1) phi / lambda^(n+1) * (1 - (n+1)(n+2)/(2 lambda^2) + ...)`.
    /// The series is truncated at convergence (term < 1e-17) or at its smallest term; the
    /// truncation error is bounded by the first omitted term. Measured relative error for
    /// `n <= 5/2`: 1e-10 at `lambda = 8`, < 4e-14 at `lambda >= 9`, ~1e-15 at `lambda >= 10`.
    fn asymptotic(n: f64, l: f64) -> f64 {
        let x = 1.0 / (l * l);
        let mut term = 1.0;
        let mut sum = 1.0;
        for k in 0..ASYMPTOTIC_MAX_TERMS {
            let k = k as f64;
            let next = term * -(n + 2.0 * k + 1.0) * (n + 2.0 * k + 2.0) * x / (2.0 * (k + 1.0));
            // stop at convergence or at the smallest term (optimal truncation)
            if next.abs() >= term.abs() {
                break;
            }
            term = next;
            sum += term;
            if term.abs() < 1e-17 {
                break;
            }
        }
        libm::tgamma(n + 1.0) * phi(l) / libm::pow(l, n + 1.0) * sum
    }

    /// Gauss-Legendre nodes and weights on [-1, 1] (Newton iteration on P_n).
    fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
        let mut x = [0.0; N];
        let mut w = [0.0; N];
        let nf = N as f64;
        for i in 0..N.div_ceil(2) {
            let mut z = (core::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let mut p0 = 1.0;
                let mut p1 = z;
                for k in 2..=N {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = nf * (z * p1 - p0) / (z * z - 1.0);
                let dz = p1 / dp;
                z -= dz;
                if dz.abs() < 1e-16 {
                    break;
                }
            }
            let wi = 2.0 / ((1.0 - z * z) * dp * dp);
            x[i] = -z;
            x[N - 1 - i] = z;
            w[i] = wi;
            w[N - 1 - i] = wi;
        }
        (x, w)
    }

    /// Upper limit in `u` (with `s = lambda + u^2`) beyond which the integrand is below
    /// `exp(-margin)` relative to its scale.
    fn u_max(l: f64, margin: f64) -> f64 {
        let lp = l.max(0.0);
        (-l + (lp * lp + 2.0 * margin).sqrt()).sqrt()
    }

    /// `(u^2)^n`, with plain multiplications for the half-integer and integer exponents
    /// needed by the table (pow() would dominate the table build time).
    #[inline]
    fn pow_half_int(u: f64, u2: f64, n: f64) -> f64 {
        if n == 0.5 {
            u
        } else if n == 1.5 {
            u * u2
        } else if n == 2.5 {
            u * u2 * u2
        } else {
            libm::pow(u2, n)
        }
    }

    /// Scaled integrals `G_j = int_0^umax 2 u^(2 n_j + 1) exp(-lambda u^2 - u^4/2) du`
    /// (so that `F_n = phi(lambda) G` for `lambda >= 0`) for several exponents at once.
    fn scaled_quadrature<const N: usize, const M: usize>(
        ns: [f64; M],
        l: f64,
        panels: usize,
        margin: f64,
        gl: &([f64; N], [f64; N]),
    ) -> [f64; M] {
        let um = u_max(l, margin);
        let width = um / panels as f64;
        let mut acc = [0.0; M];
        let lp = l.max(0.0);
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * width;
            for (xi, wi) in gl.0.iter().zip(gl.1.iter()) {
                let u = mid + 0.5 * width * xi;
                let u2 = u * u;
                // exp(-(l+u^2)^2/2 + lp^2/2): scaled so that nothing underflows for l >= 0
                let e = (-0.5 * (l + u2) * (l + u2) + 0.5 * lp * lp).exp();
                let base = 2.0 * wi * e * u;
                for (a, &n) in acc.iter_mut().zip(ns.iter()) {
                    *a += base * pow_half_int(u, u2, n);
                }
            }
        }
        for a in acc.iter_mut() {
            *a *= 0.5 * width;
        }
        acc
    }

    /// `F_n(lambda)` \[-\] by direct composite Gauss-Legendre quadrature (Greenwood & Tripp 1970
    /// definition) after the substitution `s - lambda = u^2`, which removes the `sqrt`
    /// singularity: `F_n = (2 pi)^(-1/2) int_0^inf 2 u^(2n+1) exp(-(lambda+u^2)^2/2) du`.
    /// 64 panels x 20 points up to where the integrand is `< exp(-80)` of its scale; relative
    /// accuracy ~1e-14 for `-1/2 <= n <= 5` and any real `lambda` with `|lambda| <= 37`.
    /// Slow (1280 exponentials); reference and table construction only. Returns NaN for
    /// `n <= -1` (divergent) or NaN `lambda`.
    pub fn f_n_quadrature(n: f64, l: f64) -> f64 {
        if n.is_nan() || n <= -1.0 || l.is_nan() {
            return f64::NAN;
        }
        let gl = gauss_legendre::<20>();
        let g = scaled_quadrature::<20, 1>([n], l, 64, 80.0, &gl)[0];
        let lp = l.max(0.0);
        g * phi(lp)
    }

    /// Table rows: `[ln F_5/2, d ln F_5/2/d lambda, ln F_3/2, d ln F_3/2/d lambda]`.
    type Row = [f64; 4];

    fn build_table() -> Vec<Row> {
        let gl = gauss_legendre::<20>();
        (0..TABLE_NODES)
            .map(|i| {
                let l = i as f64 * TABLE_STEP;
                // exponents of u^2 (besides the common 2u): n = 5/2, 3/2, 1/2
                let [g52, g32, g12] = scaled_quadrature::<20, 3>([2.5, 1.5, 0.5], l, 8, 75.0, &gl);
                let ln_phi = -0.5 * l * l - LN_SQRT_2PI;
                [
                    g52.ln() + ln_phi,
                    -2.5 * g32 / g52,
                    g32.ln() + ln_phi,
                    -1.5 * g12 / g32,
                ]
            })
            .collect()
    }

    static TABLE: OnceLock<Vec<Row>> = OnceLock::new();

    #[inline]
    fn table() -> &'static [Row] {
        TABLE.get_or_init(build_table)
    }

    /// Forces construction of the `ln F_5/2`, `ln F_3/2` table (done automatically on first
    /// use; a few milliseconds, once per process).
    pub fn init_table() {
        let _ = table();
    }

    #[inline]
    fn horner(c: &[f64], l: f64) -> f64 {
        c.iter().fold(0.0, |acc, &ci| acc * l + ci)
    }

    #[inline]
    fn horner_derivative(c: &[f64], l: f64) -> f64 {
        let deg = c.len() - 1;
        c[..deg]
            .iter()
            .enumerate()
            .fold(0.0, |acc, (i, &ci)| acc * l + ci * (deg - i) as f64)
    }

    /// Raw polynomial fit of `F_5/2` \[-\], Turnbull et al. 2021, eq 11 (seed 000), as printed:
    /// `-0.0046 l^5 + 0.0574 l^4 - 0.2958 l^3 + 0.7844 l^2 - 1.0776 l + 0.6167` for
    /// `l <= 2.224`, else 0. Not clamped: the printed cut-off is the (rounded) root of the
    /// quintic, which is negative on the sliver `(2.22392, 2.224]` (-1.25e-6 at 2.224).
    /// For `l < 0` the polynomial is evaluated as is.
    #[inline]
    pub fn f52_polynomial(l: f64) -> f64 {
        if l <= F52_POLY_CUTOFF {
            horner(&F52_POLY, l)
        } else {
            0.0
        }
    }

    /// Analytic derivative `d/d lambda` of [`f52_polynomial`] (0 beyond the cut-off).
    #[inline]
    pub fn f52_polynomial_derivative(l: f64) -> f64 {
        if l <= F52_POLY_CUTOFF {
            horner_derivative(&F52_POLY, l)
        } else {
            0.0
        }
    }

    /// Raw polynomial fit of `F_2` \[-\], Turnbull et al. 2021, eq 13 (seed 000), as printed:
    /// `-0.0018 l^5 + 0.0281 l^4 - 0.1728 l^3 + 0.5258 l^2 - 0.8043 l + 0.5003` for
    /// `l <= 2.295`, else 0. Not clamped: the printed cut-off is the (rounded) root of the
    /// quintic, which is negative on the sliver `(2.2946, 2.295]` (-5.2e-6 at 2.295).
    #[inline]
    pub fn f2_polynomial(l: f64) -> f64 {
        if l <= F2_POLY_CUTOFF {
            horner(&F2_POLY, l)
        } else {
            0.0
        }
    }

    /// Analytic derivative `d/d lambda` of [`f2_polynomial`] (0 beyond the cut-off).
    #[inline]
    pub fn f2_polynomial_derivative(l: f64) -> f64 {
        if l <= F2_POLY_CUTOFF {
            horner_derivative(&F2_POLY, l)
        } else {
            0.0
        }
    }

    /// Power-law fit of `F_5/2` \[-\], AVL study eq 21 (seed 001):
    /// `4.4086e-5 (4 - lambda)^6.804` for `lambda < 4`, else 0. Always >= 0.
    #[inline]
    pub fn f52_power_law(l: f64) -> f64 {
        if l < POWER_LAW_CUTOFF {
            PL_COEF * libm::pow(POWER_LAW_CUTOFF - l, PL_EXP)
        } else {
            0.0
        }
    }

    /// Analytic derivative of [`f52_power_law`]: `-6.804 * 4.4086e-5 (4 - lambda)^5.804`
    /// for `lambda < 4`, else 0.
    #[inline]
    pub fn f52_power_law_derivative(l: f64) -> f64 {
        if l < POWER_LAW_CUTOFF {
            -PL_EXP * PL_COEF * libm::pow(POWER_LAW_CUTOFF - l, PL_EXP - 1.0)
        } else {
            0.0
        }
    }

    /// Rows `[lambda, exact F_5/2, poly F_5/2, power-law F_5/2, exact F_2, poly F_2]` for a
    /// documentation table; the fits are the raw functions ([`f52_polynomial`],
    /// [`f52_power_law`], [`f2_polynomial`]), including their cut-offs, not clamped.
    ///
    /// Measured departures (relative error `fit/exact - 1`; "0 (cut)" = beyond the printed
    /// cut-off):
    ///
    /// | lambda | exact F5/2 | poly F5/2 (eq 11) | rel | power law (eq 21) | rel | exact F2 | poly F2 (eq 13) | rel |
    /// |---|---|---|---|---|---|---|---|---|
    /// | 0   | 6.16634e-1 | 6.16700e-1 | +1.07e-4 | 5.50449e-1 | -1.07e-1 | 5.00000e-1 | 5.00300e-1 | +6.00e-4 |
    /// | 0.5 | 2.40402e-1 | 2.40469e-1 | +2.79e-4 | 2.21891e-1 | -7.70e-2 | 2.09639e-1 | 2.09700e-1 | +2.90e-4 |
    /// | 1   | 8.05623e-2 | 8.05000e-2 | -7.74e-4 | 7.77381e-2 | -3.51e-2 | 7.53398e-2 | 7.53000e-2 | -5.28e-4 |
    /// | 1.5 | 2.28631e-2 | 2.25313e-2 | -1.45e-2 | 2.24846e-2 | -1.66e-2 | 2.28470e-2 | 2.22875e-2 | -2.45e-2 |
    /// | 2   | 5.42371e-3 | 3.90000e-3 | -2.81e-1 | 4.92616e-3 | -9.17e-2 | 5.76873e-3 | 4.50000e-3 | -2.20e-1 |
    /// | 2.2 | 2.89376e-3 | 3.59968e-4 | -8.76e-1 | 2.40533e-3 | -1.69e-1 | 3.15203e-3 | 1.23158e-3 | -6.09e-1 |
    /// | 2.5 | 1.06369e-3 | 0 (cut)    | -1       | 6.95706e-4 | -3.46e-1 | 1.19932e-3 | 0 (cut)    | -1       |
    /// | 3   | 1.70873e-4 | 0 (cut)    | -1       | 4.40860e-5 | -7.42e-1 | 2.03435e-4 | 0 (cut)    | -1       |
    /// | 3.5 | 2.23124e-5 | 0 (cut)    | -1       | 3.94541e-7 | -9.82e-1 | 2.79459e-5 | 0 (cut)    | -1       |
    ///
    /// Summary: on `[0, 1.5]` the polynomial fits are within 1.45% (F5/2) and 2.45% (F2) of the
    /// exact values (worst at 1.5), the power law within 10.7% on `[0, 2]` (worst at 0). The
    /// polynomials then collapse towards their cut-offs, which are their (rounded) roots: F5/2
    /// fit is negative on `(2.22392, 2.224]` (-1.25e-6 at 2.224), F2 fit on `(2.2946, 2.295]`
    /// (-5.2e-6 at 2.295); past lambda = 2.2 the F2 fit is more than 50% low. The power law
    /// decays too fast in the tail (-74% at 3, -98% at 3.5, 0 from 4).
    pub fn fit_comparison_table(lambdas: &[f64]) -> Vec<[f64; 6]> {
        lambdas
            .iter()
            .map(|&l| {
                [
                    l,
                    f52(l),
                    f52_polynomial(l),
                    f52_power_law(l),
                    f2(l),
                    f2_polynomial(l),
                ]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::integrals::*;
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Off-grid sample points (never on a table node) in `[a, b]`.
    fn off_grid(a: f64, b: f64, step: f64) -> Vec<f64> {
        let mut v = Vec::new();
        let mut l = a + 0.003_37;
        while l <= b {
            v.push(l);
            l += step;
        }
        v
    }

    fn ring_liner() -> (Roughness, f64) {
        let r = Roughness {
            sigma_m: 0.37e-6,
            xi_kappa_sigma: 0.04,
            sigma_over_kappa: 0.001,
        };
        (r, composite_modulus(203e9, 0.3, 92.3e9, 0.211))
    }

    #[test]
    fn closed_forms_match_quadrature() {
        for l in [0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0] {
            assert!(rel(f0(l), f_n_quadrature(0.0, l)) < 1e-10, "F0 at {l}");
            assert!(rel(f1(l), f_n_quadrature(1.0, l)) < 1e-10, "F1 at {l}");
            assert!(rel(f2(l), f_n_quadrature(2.0, l)) < 1e-10, "F2 at {l}");
        }
        // asymptotic branch of F1, F2 and the switch-over point
        for l in [8.99, 9.01, 10.0, 15.0, 20.0, 30.0] {
            assert!(rel(f1(l), f_n_quadrature(1.0, l)) < 1e-12, "F1 at {l}");
            assert!(rel(f2(l), f_n_quadrature(2.0, l)) < 1e-10, "F2 at {l}");
        }
        // closed forms hold for negative lambda too
        for l in [-0.5, -2.0, -4.0] {
            assert!(rel(f1(l), f_n_quadrature(1.0, l)) < 1e-12, "F1 at {l}");
            assert!(rel(f2(l), f_n_quadrature(2.0, l)) < 1e-12, "F2 at {l}");
        }
        // simple sanity values: F0(0) = 1/2, F1(0) = 1/sqrt(2 pi)
        assert!((f0(0.0) - 0.5).abs() < 1e-16);
        assert!((f1(0.0) - 0.398_942_280_401_432_7).abs() < 1e-16);
    }

    #[test]
    fn table_matches_quadrature() {
        for l in off_grid(0.0, 8.0, 0.0173) {
            let q52 = f_n_quadrature(2.5, l);
            let q32 = f_n_quadrature(1.5, l);
            assert!(rel(f52(l), q52) < 1e-9, "F5/2 at {l}: {} vs {q52}", f52(l));
            assert!(rel(f32(l), q32) < 1e-9, "F3/2 at {l}: {} vs {q32}", f32(l));
        }
        // rest of the table and the asymptotic range, also tight
        for l in off_grid(8.0, 35.0, 0.371) {
            assert!(rel(f52(l), f_n_quadrature(2.5, l)) < 1e-9, "F5/2 at {l}");
            assert!(rel(f32(l), f_n_quadrature(1.5, l)) < 1e-9, "F3/2 at {l}");
        }
        // continuity across the table end
        let above = f64::from_bits(TABLE_LAMBDA_MAX.to_bits() + 1);
        assert!(rel(f52(TABLE_LAMBDA_MAX), f52(above)) < 1e-11);
        assert!(rel(f32(TABLE_LAMBDA_MAX), f32(above)) < 1e-11);
    }

    #[test]
    fn known_values_at_zero() {
        // F_n(0) = 2^(n/2 - 1) Gamma((n+1)/2) / sqrt(pi)
        let at0 = |n: f64| {
            libm::pow(2.0, n / 2.0 - 1.0) * libm::tgamma((n + 1.0) / 2.0)
                / core::f64::consts::PI.sqrt()
        };
        for n in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0] {
            assert!(rel(f_n_quadrature(n, 0.0), at0(n)) < 1e-13, "n = {n}");
        }
        assert!((f2(0.0) - 0.5).abs() < 1e-15);
        assert!(rel(f52(0.0), at0(2.5)) < 1e-12);
        assert!(rel(f32(0.0), at0(1.5)) < 1e-12);
        // 2^(1/4) Gamma(7/4) / sqrt(pi)
        assert!((f52(0.0) - 0.616_634_218_996_8).abs() < 1e-12);
        // negative lambda: documented clamp to lambda = 0, no panic; NaN propagates
        assert_eq!(f52(-3.0), f52(0.0));
        assert_eq!(f32(-1e300), f32(0.0));
        assert!(f52(f64::NAN).is_nan());
        assert_eq!(f52(1e6), 0.0);
        assert_eq!(f52(f64::INFINITY), 0.0);
    }

    #[test]
    fn derivative_identity() {
        let d = 1e-5;
        for l in off_grid(0.0, 8.0, 0.0917)
            .into_iter()
            .chain([0.5, 1.0, 12.0, 14.999, 20.0])
        {
            let num = (f52(l + d) - f52(l - d)) / (2.0 * d);
            assert!(rel(num, -2.5 * f32(l)) < 1e-7, "F5/2' at {l}");
            let num = (f32(l + d) - f32(l - d)) / (2.0 * d);
            let exact = -1.5 * f_n_quadrature(0.5, l);
            assert!(rel(num, exact) < 1e-7, "F3/2' at {l}");
        }
        // closed forms: cancellation noise (~1e-11 at lambda = 8) divided by the step limits
        // the central difference, so check them where they are accurate plus the series range
        for l in off_grid(0.0, 6.0, 0.0917).into_iter().chain([10.0, 20.0]) {
            let num = (f2(l + d) - f2(l - d)) / (2.0 * d);
            assert!(rel(num, -2.0 * f1(l)) < 1e-7, "F2' at {l}");
            let num = (f1(l + d) - f1(l - d)) / (2.0 * d);
            assert!(rel(num, -f0(l)) < 1e-7, "F1' at {l}");
        }
    }

    #[test]
    fn fits_versus_exact() {
        let mut worst52 = 0.0f64;
        let mut worst2 = 0.0f64;
        let mut worst_pl = 0.0f64;
        for i in 0..=1500 {
            let l = i as f64 * 1e-3;
            worst52 = worst52.max(rel(f52_polynomial(l), f52(l)));
            worst2 = worst2.max(rel(f2_polynomial(l), f2(l)));
        }
        for i in 0..=2000 {
            let l = i as f64 * 1e-3;
            worst_pl = worst_pl.max(rel(f52_power_law(l), f52(l)));
        }
        // measured: 1.451e-2, 2.449e-2, 1.073e-1 (all worst at the ends)
        assert!(worst52 < 0.015 && worst52 > 0.014, "poly F5/2 {worst52}");
        assert!(worst2 < 0.025 && worst2 > 0.024, "poly F2 {worst2}");
        assert!(worst_pl < 0.108 && worst_pl > 0.107, "power law {worst_pl}");
        // the polynomial fits collapse near their cut-offs
        assert!(rel(f52_polynomial(2.0), f52(2.0)) > 0.25);
        assert!(rel(f52_polynomial(2.2), f52(2.2)) > 0.85);
        assert!(rel(f2_polynomial(2.2), f2(2.2)) > 0.5);
        // and are (slightly) negative just below the printed cut-off
        assert!(f52_polynomial(2.224) < 0.0 && f52_polynomial(2.2239) > 0.0);
        assert!(f2_polynomial(2.295) < 0.0 && f2_polynomial(2.2945) > 0.0);
        // beyond cut-offs
        assert_eq!(f52_polynomial(2.2241), 0.0);
        assert_eq!(f2_polynomial(2.2951), 0.0);
        assert_eq!(f52_power_law(4.0), 0.0);
        // power law is far too steep in the tail
        assert!(rel(f52_power_law(3.0), f52(3.0)) > 0.7);
        // table rows
        let t = fit_comparison_table(&[0.0, 1.0]);
        assert_eq!(t.len(), 2);
        assert_eq!(t[1][0], 1.0);
        assert_eq!(t[1][1], f52(1.0));
        assert_eq!(t[1][5], f2_polynomial(1.0));
        // analytic fit derivatives
        let d = 1e-6;
        for l in [0.1, 0.9, 1.7, 2.1] {
            let num = (f52_polynomial(l + d) - f52_polynomial(l - d)) / (2.0 * d);
            assert!(rel(num, f52_polynomial_derivative(l)) < 1e-6);
            let num = (f2_polynomial(l + d) - f2_polynomial(l - d)) / (2.0 * d);
            assert!(rel(num, f2_polynomial_derivative(l)) < 1e-6);
            let num = (f52_power_law(l + d) - f52_power_law(l - d)) / (2.0 * d);
            assert!(rel(num, f52_power_law_derivative(l)) < 1e-6);
        }
    }

    #[test]
    fn composite_modulus_value() {
        let ec = composite_modulus(203e9, 0.3, 92.3e9, 0.211);
        let expect = 1.0 / ((1.0 - 0.09) / 203e9 + (1.0 - 0.211 * 0.211) / 92.3e9);
        assert!(rel(ec, expect) < 1e-15);
        assert!(ec > 6.7e10 && ec < 6.75e10);
    }

    #[test]
    fn greenwood_tripp_pressure_derivative_and_bounds() {
        let (r, ec) = ring_liner();
        let s = r.sigma_m;
        for model in [
            AsperityModel::Exact,
            AsperityModel::Polynomial,
            AsperityModel::PowerLaw,
        ] {
            let gt = GreenwoodTripp::new(r, ec, model);
            assert_eq!(gt.sigma(), s);
            assert_eq!(gt.model(), model);
            // value at lambda = 0 equals K_p * F(0)
            let k = 16.0 * 2f64.sqrt() / 15.0
                * core::f64::consts::PI
                * 0.04
                * 0.04
                * 0.001f64.sqrt()
                * ec;
            assert!(rel(gt.pressure_coefficient(), k) < 1e-14);
            let f0_model = match model {
                AsperityModel::Exact => f52(0.0),
                AsperityModel::Polynomial => f52_polynomial(0.0),
                AsperityModel::PowerLaw => f52_power_law(0.0),
            };
            assert!(rel(gt.pressure(0.0).0, k * f0_model) < 1e-14);
            // derivative vs central finite difference (away from fit cut-offs)
            let lambdas: &[f64] = match model {
                AsperityModel::Exact => &[0.05, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0],
                AsperityModel::Polynomial => &[0.05, 0.5, 1.0, 1.5, 2.0, 2.2],
                AsperityModel::PowerLaw => &[0.05, 0.5, 1.0, 2.0, 3.0, 3.9],
            };
            for &l in lambdas {
                let h = l * s;
                let dh = 1e-6 * s;
                let (p, dp) = gt.pressure(h);
                assert!(p > 0.0 && dp < 0.0, "{model:?} at {l}");
                let num = (gt.pressure(h + dh).0 - gt.pressure(h - dh).0) / (2.0 * dh);
                assert!(rel(num, dp) < 1e-6, "{model:?} at {l}: {num} vs {dp}");
            }
            // beyond every cut-off / far away: zero contact, no panic
            assert_eq!(gt.pressure(50.0 * s), (0.0, 0.0));
            assert_eq!(gt.pressure(1.0), (0.0, 0.0));
            // negative gap: clamped to h = 0, zero derivative
            let (pn, dpn) = gt.pressure(-2.0 * s);
            assert_eq!(pn, gt.pressure(0.0).0);
            assert_eq!(dpn, 0.0);
            assert!(gt.pressure(f64::NAN).0.is_nan());
            // realistic area fraction in [0, 1)
            for i in -10..=400 {
                let a = gt.area_fraction(i as f64 * 0.01 * s);
                assert!((0.0..1.0).contains(&a), "{model:?} area {a}");
            }
            assert!(gt.area_fraction(0.0) > 0.0);
        }
    }

    #[test]
    fn exact_pressure_monotone() {
        let (r, ec) = ring_liner();
        let gt = GreenwoodTripp::new(r, ec, AsperityModel::Exact);
        let s = r.sigma_m;
        let mut prev = f64::INFINITY;
        for i in -100..=40_000 {
            let (p, dp) = gt.pressure(i as f64 * 1e-3 * s);
            assert!(p <= prev, "not monotone at lambda {}", i as f64 * 1e-3);
            assert!(dp <= 0.0);
            assert!(p >= 0.0);
            prev = p;
        }
        // pressure at lambda = 0 for the ring-liner data, by hand:
        // K_p = 1.508494 * pi * 1.6e-3 * 0.0316228 * 6.740978e10 = 1.616353e7 Pa, x 0.616634
        let p0 = gt.pressure(0.0).0;
        assert!((p0 - 9.96699e6).abs() < 0.0001e6, "{p0}");
    }

    #[test]
    fn area_fraction_values() {
        let (r, ec) = ring_liner();
        let exact = GreenwoodTripp::new(r, ec, AsperityModel::Exact);
        let pl = GreenwoodTripp::new(r, ec, AsperityModel::PowerLaw);
        let poly = GreenwoodTripp::new(r, ec, AsperityModel::Polynomial);
        let k = core::f64::consts::PI.powi(2) * 0.04 * 0.04;
        let s = r.sigma_m;
        assert!(rel(exact.area_fraction(0.0), 0.5 * k) < 1e-14);
        // power-law option uses the exact F2
        assert_eq!(pl.area_fraction(1.3 * s), exact.area_fraction(1.3 * s));
        // polynomial option: max(0, fit), zero in the negative sliver and past the cut-off
        assert_eq!(poly.area_fraction(2.295 * s), 0.0);
        assert_eq!(poly.area_fraction(2.4 * s), 0.0);
        assert!(rel(poly.area_fraction(s), k * f2_polynomial(1.0)) < 1e-14);
    }
}
