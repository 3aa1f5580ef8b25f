//! Closed-form checks of the film solver: rigid sliders in steady sliding.
//!
//! Smooth surfaces (sigma << h, so every flow factor is 1 and h_T = h), constant
//! viscosity (alpha0 = 0), edges at the cavitation pressure. Reference solutions:
//! * inclined slider: W = 6 eta U L^2/(K^2 h0^2) [ln(1+K) - 2K/(2+K)] and
//!   F_ring = eta U L/(K h0) ln(1+K) + (h'/2) W (integrating (h/2) p' by parts);
//! * parabolic slider: the Swift-Stieber (Reynolds) solution,
//!   p = 6 eta U int (h - h_c)/h^3 dx with the rupture point x_c where p = p' = 0,
//!   and the half-Sommerfeld solution, from quadrature of these closed-form integrands.

use ringpack::film::friction::{friction, Asperities};
use ringpack::film::{
    Cavitation, FilmGrid, FilmSettings, FilmSolver, FilmState, FlowRoughness, LoadTarget,
    StepConditions,
};
use ringpack::lubricant::{Lubricant, ViscosityTemperature, P_ATM};

struct NoContact;
impl Asperities for NoContact {
    fn pressure(&self, _h: f64) -> f64 {
        0.0
    }
    fn area_fraction(&self, _h: f64) -> f64 {
        0.0
    }
}

fn oil() -> Lubricant {
    Lubricant {
        viscosity_temperature: ViscosityTemperature::Vogel {
            a_pa_s: 0.01,
            b_c: 0.0,
            c_c: 100.0,
        },
        alpha0_per_pa: 0.0,
        t_ref_k: 313.15,
        density_kg_m3: 850.0,
        thermal_expansion_per_k: 0.0,
        eyring_stress_pa: 1e12,
    }
}

const ETA: f64 = 0.01;
const U: f64 = 2.0;
const B: f64 = 1.0e-3;

fn rough(h: f64) -> FlowRoughness {
    FlowRoughness {
        sigma_m: 1e-4 * h,
        shear_flow_weight: 0.0,
    }
}

fn steady_solve(
    n: usize,
    hs: impl Fn(f64) -> f64,
    h0: f64,
    cav: Cavitation,
) -> (f64, f64, FilmSolver, FilmState) {
    let grid = FilmGrid::new(n, -B / 2.0, B / 2.0, hs);
    let settings = FilmSettings {
        cavitation: cav,
        ..FilmSettings::default()
    };
    let mut solver = FilmSolver::new(grid, settings, rough(h0));
    let o = oil().at_temperature(313.15);
    let mass_prev = vec![0.0; n];
    let c = StepConditions {
        oil: &o,
        u: U,
        dt: f64::INFINITY,
        p_lower: P_ATM,
        p_upper: P_ATM,
        p_cav: P_ATM,
        theta_inlet: 1.0,
        mass_prev: &mass_prev,
    };
    let mut st = FilmState::flooded(n, P_ATM, h0);
    let rep = solver.solve::<fn(f64) -> (f64, f64)>(&c, &mut st, None);
    assert!(rep.converged, "{cav:?} {rep:?}");
    let pc = solver.node_cavity_pressure(&c, &st).to_vec();
    let fr = friction(
        solver.grid(),
        &st,
        &c,
        solver.roughness(),
        cav,
        &NoContact,
        0.0,
        None,
        &pc,
    );
    // Loads relative to the ambient (cavitation) pressure.
    (fr.film_load - P_ATM * B, fr.viscous, solver, st)
}

#[test]
fn inclined_slider_load_and_friction() {
    let h0 = 5e-6;
    let k = 1.2;
    // u > 0: oil enters at x = -b/2, where the gap is h0 (1 + K).
    let hs = move |x: f64| k * h0 * (0.5 - x / B);
    let w_exact =
        6.0 * ETA * U * B * B / (k * k * h0 * h0) * ((1.0 + k).ln() - 2.0 * k / (2.0 + k));
    let slope = -k * h0 / B;
    let f_exact = ETA * U * B / (k * h0) * (1.0 + k).ln() + 0.5 * slope * w_exact;
    for cav in [
        Cavitation::Jfo,
        Cavitation::Reynolds,
        Cavitation::HalfSommerfeld,
    ] {
        let (w, f, _, st) = steady_solve(201, hs, h0, cav);
        assert!(
            (w / w_exact - 1.0).abs() < 5e-3,
            "{cav:?}: W {w} vs {w_exact}"
        );
        assert!(
            (f / f_exact - 1.0).abs() < 5e-3,
            "{cav:?}: F {f} vs {f_exact}"
        );
        // Nothing cavitates in a convergent wedge.
        assert!(st.theta.iter().all(|&t| (t - 1.0).abs() < 1e-9));
    }
}

/// Adaptive Simpson on a smooth integrand.
fn integrate(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 20_000;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let x = a + h * i as f64;
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
    }
    s * h / 3.0
}

#[test]
fn parabolic_slider_against_swift_stieber_and_half_sommerfeld() {
    let h0 = 4e-6;
    let c = 6e-6;
    let hfun = move |x: f64| h0 + c * (x / (B / 2.0)).powi(2);
    let xa = -B / 2.0;
    // Rupture point: int_{xa}^{xc} (h - h(xc))/h^3 dx = 0, by bisection on xc > 0.
    let g = |xc: f64| {
        let hc = hfun(xc);
        integrate(&|x| (hfun(x) - hc) / hfun(x).powi(3), xa, xc)
    };
    let (mut lo, mut hi) = (1e-9, B / 2.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let xc = 0.5 * (lo + hi);
    let hc = hfun(xc);
    let p = |x: f64| 6.0 * ETA * U * integrate(&|s| (hfun(s) - hc) / hfun(s).powi(3), xa, x);
    // Load and friction of the Swift-Stieber film.
    let w_ss = {
        let n = 400;
        let dx = (xc - xa) / n as f64;
        (0..=n)
            .map(|i| {
                let x = xa + dx * i as f64;
                let wgt = if i == 0 || i == n { 0.5 } else { 1.0 };
                wgt * p(x)
            })
            .sum::<f64>()
            * dx
    };
    let hs = move |x: f64| c * (x / (B / 2.0)).powi(2);
    for cav in [Cavitation::Jfo, Cavitation::Reynolds] {
        let (w, f, solver, st) = steady_solve(401, hs, h0, cav);
        assert!((w / w_ss - 1.0).abs() < 5e-3, "{cav:?}: W {w} vs {w_ss}");
        // Friction: eta U/h in the film, eta U h_c/h^2 in the streamers, minus
        // int (h/2) p' = +(1/2) int p h' over the full film.
        let dh = |x: f64| 2.0 * c * x / (B / 2.0).powi(2);
        let f_ss = ETA * U * integrate(&|x| 1.0 / hfun(x), xa, xc)
            + ETA * U * hc * integrate(&|x| 1.0 / hfun(x).powi(2), xc, B / 2.0)
            + 0.5 * {
                let n = 400;
                let dx = (xc - xa) / n as f64;
                (0..=n)
                    .map(|i| {
                        let x = xa + dx * i as f64;
                        let wgt = if i == 0 || i == n { 0.5 } else { 1.0 };
                        wgt * p(x) * dh(x)
                    })
                    .sum::<f64>()
                    * dx
            };
        assert!((f / f_ss - 1.0).abs() < 5e-3, "{cav:?}: F {f} vs {f_ss}");
        // The film ruptures where the analysis says (within two cells).
        let x = &solver.grid().x;
        let first_cav = (1..x.len() - 1)
            .find(|&i| x[i] > 0.0 && st.p[i] - P_ATM < 1e-6 * (w_ss / B))
            .unwrap();
        assert!(
            (x[first_cav] - xc).abs() < 2.5 * solver.grid().dx,
            "{} vs {xc}",
            x[first_cav]
        );
    }
    // Half-Sommerfeld: full Sommerfeld pressure truncated at ambient.
    let hm = move |x: f64| hfun(x);
    let i2 = integrate(&|x| 1.0 / hm(x).powi(2), xa, B / 2.0);
    let i3 = integrate(&|x| 1.0 / hm(x).powi(3), xa, B / 2.0);
    let hstar = i2 / i3;
    let pfs = |x: f64| 6.0 * ETA * U * integrate(&|s| (hm(s) - hstar) / hm(s).powi(3), xa, x);
    let w_hs = {
        let n = 400;
        let dx = B / n as f64;
        (0..=n)
            .map(|i| {
                let x = xa + dx * i as f64;
                let wgt = if i == 0 || i == n { 0.5 } else { 1.0 };
                wgt * pfs(x).max(0.0)
            })
            .sum::<f64>()
            * dx
    };
    let (w, _, _, _) = steady_solve(401, hs, h0, Cavitation::HalfSommerfeld);
    assert!((w / w_hs - 1.0).abs() < 5e-3, "HS: W {w} vs {w_hs}");
    // Seed 003: half-Sommerfeld predicts a thinner film than the Reynolds condition,
    // i.e. it carries less at the same film.
    assert!(
        w_hs < w_ss,
        "half-Sommerfeld carries less than Swift-Stieber"
    );
}

#[test]
fn load_balance_finds_the_film_that_carries_the_load() {
    // Solve the parabolic slider at a given h0, then ask the coupled solver for the
    // film that carries exactly that load from a poor start: it must find h0 again.
    let h0 = 3e-6;
    let c = 6e-6;
    let hs = move |x: f64| c * (x / (B / 2.0)).powi(2);
    let (w, _, mut solver, _) = steady_solve(201, hs, h0, Cavitation::Jfo);
    let o = oil().at_temperature(313.15);
    let mass_prev = vec![0.0; 201];
    let cond = StepConditions {
        oil: &o,
        u: U,
        dt: f64::INFINITY,
        p_lower: P_ATM,
        p_upper: P_ATM,
        p_cav: P_ATM,
        theta_inlet: 1.0,
        mass_prev: &mass_prev,
    };
    let target = LoadTarget {
        load_n_per_m: w + P_ATM * B,
        asperity: |_h: f64| (0.0, 0.0),
        h_min_m: 1e-10,
        h_max_m: 1e-3,
    };
    let mut st = FilmState::flooded(201, P_ATM, 10e-6);
    let rep = solver.solve(&cond, &mut st, Some(&target));
    assert!(rep.converged, "{rep:?}");
    assert!((st.h_m / h0 - 1.0).abs() < 1e-6, "{} vs {h0}", st.h_m);
}
