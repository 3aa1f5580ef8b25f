//! The 2D Reynolds equation over the ring face and around the ring (seed 000
//! eq 5), full film, for checking the narrow-face scheme of the `2d` fidelity
//! ([`crate::cycle::circumferential`]).
//!
//! Incompressible, isoviscous, smooth surfaces (rho and eta constant, no flow
//! factors), no cavitation: with the gauge pressure p [Pa], x across the face
//! [m] and y around the ring [m],
//!
//!   d/dx(h^3/(12 eta) dp/dx) + d/dy(h^3/(12 eta) dp/dy) = (U/2) dh/dx + dh/dt,
//!
//! which is seed 000 eq 5 divided by 2 at constant rho. p is given on the face's
//! edges (x = -b/2 below the ring, +b/2 above) and at the ring's two ends
//! (y = 0 and y = L, the end gap). Finite volumes on a uniform node grid (face
//! conductances from the mean of h^3, central Couette term), one sparse LU
//! (faer) of the five-point matrix.
//!
//! With `circumferential_flow = false` the d/dy term is dropped: every station
//! around the ring is then a 1D problem of its own, the narrow-face scheme. The
//! difference of the two is the share of the load that the circumferential
//! Poiseuille flow moves, (b k / (2 pi R))^2 away from the ends for an order-k
//! gap. The terms dropped here (cavitation, compressibility, flow factors) act
//! across the face at each station alike in both, and do not change that ratio's
//! order.

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;

/// A full-film problem on the face.
#[derive(Debug, Clone)]
pub struct FullFilm<'a> {
    /// Axial node positions, uniform, from -b/2 to b/2 [m].
    pub x_m: &'a [f64],
    /// Circumferential node positions, uniform, from 0 to L [m].
    pub y_m: &'a [f64],
    /// Clearance h at node (i, j) [m], index `j * nx + i`.
    pub h_m: &'a [f64],
    /// dh/dt at the nodes [m/s].
    pub dhdt_m_s: &'a [f64],
    /// Sliding speed U [m/s] (the liner in the ring's frame, + toward +x).
    pub u_m_s: f64,
    /// Viscosity [Pa s].
    pub eta_pa_s: f64,
    /// Gauge pressure below the ring (x = -b/2) [Pa].
    pub p_lower_pa: f64,
    /// Gauge pressure above the ring (x = +b/2) [Pa].
    pub p_upper_pa: f64,
    /// Gauge pressure at the ring's ends (y = 0, L) [Pa].
    pub p_ends_pa: f64,
    /// Keep the circumferential flow term (false: the narrow-face scheme).
    pub circumferential_flow: bool,
}

/// Solve for the node pressures [Pa], index `j * nx + i`. Errors name what is
/// wrong with the input, or the factorisation's failure.
pub fn solve(f: &FullFilm) -> Result<Vec<f64>, String> {
    let (nx, ny) = (f.x_m.len(), f.y_m.len());
    if nx < 3 || ny < 3 {
        return Err(format!("grid {nx} x {ny}: at least 3 x 3 nodes"));
    }
    if f.h_m.len() != nx * ny || f.dhdt_m_s.len() != nx * ny {
        return Err("h and dh/dt need one value per node".into());
    }
    if f.h_m.iter().any(|h| !(h.is_finite() && *h > 0.0)) {
        return Err("the clearance must be positive everywhere".into());
    }
    let dx = f.x_m[1] - f.x_m[0];
    let dy = f.y_m[1] - f.y_m[0];
    let id = |i: usize, j: usize| j * nx + i;
    let k = |a: usize, b: usize| 0.5 * (f.h_m[a].powi(3) + f.h_m[b].powi(3)) / (12.0 * f.eta_pa_s);
    let mut trip = Vec::with_capacity(5 * nx * ny);
    let mut rhs = Mat::<f64>::zeros(nx * ny, 1);
    for j in 0..ny {
        for i in 0..nx {
            let r = id(i, j);
            let edge_x = i == 0 || i == nx - 1;
            let edge_y = j == 0 || j == ny - 1;
            if edge_x || edge_y {
                trip.push(Triplet::new(r, r, 1.0));
                rhs[(r, 0)] = if i == 0 {
                    f.p_lower_pa
                } else if i == nx - 1 {
                    f.p_upper_pa
                } else {
                    f.p_ends_pa
                };
                continue;
            }
            let (ke, kw) = (k(r, id(i + 1, j)), k(r, id(i - 1, j)));
            let mut diag = -(ke + kw) / (dx * dx);
            trip.push(Triplet::new(r, id(i + 1, j), ke / (dx * dx)));
            trip.push(Triplet::new(r, id(i - 1, j), kw / (dx * dx)));
            if f.circumferential_flow {
                let (kn, ks) = (k(r, id(i, j + 1)), k(r, id(i, j - 1)));
                diag -= (kn + ks) / (dy * dy);
                trip.push(Triplet::new(r, id(i, j + 1), kn / (dy * dy)));
                trip.push(Triplet::new(r, id(i, j - 1), ks / (dy * dy)));
            }
            trip.push(Triplet::new(r, r, diag));
            rhs[(r, 0)] = 0.5 * f.u_m_s * (f.h_m[id(i + 1, j)] - f.h_m[id(i - 1, j)]) / (2.0 * dx)
                + f.dhdt_m_s[r];
        }
    }
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(nx * ny, nx * ny, &trip)
        .map_err(|e| format!("matrix assembly: {e:?}"))?;
    let lu = a.sp_lu().map_err(|e| format!("sparse LU: {e:?}"))?;
    let p = lu.solve(&rhs);
    Ok((0..nx * ny).map(|r| p[(r, 0)]).collect())
}

/// The load per unit circumference at each station j, int p dx (trapezoid) [N/m].
pub fn station_loads(x_m: &[f64], ny: usize, p: &[f64]) -> Vec<f64> {
    let nx = x_m.len();
    let dx = x_m[1] - x_m[0];
    (0..ny)
        .map(|j| {
            let row = &p[j * nx..(j + 1) * nx];
            dx * (row.iter().sum::<f64>() - 0.5 * (row[0] + row[nx - 1]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn grid(n: usize, a: f64, b: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect()
    }

    #[test]
    fn a_flat_face_in_pure_squeeze_carries_the_closed_form_load_away_from_the_ends() {
        // p = 6 eta V (b^2/4 - x^2) / h^3, W = eta V b^3 / h^3 per unit length.
        let (b, h, v, eta) = (1.15e-3, 2e-6, 1e-3, 0.01);
        let x = grid(81, -0.5 * b, 0.5 * b);
        let y = grid(61, 0.0, 30.0 * b);
        let n = x.len() * y.len();
        let p = solve(&FullFilm {
            x_m: &x,
            y_m: &y,
            h_m: &vec![h; n],
            dhdt_m_s: &vec![-v; n],
            u_m_s: 0.0,
            eta_pa_s: eta,
            p_lower_pa: 0.0,
            p_upper_pa: 0.0,
            p_ends_pa: 0.0,
            circumferential_flow: true,
        })
        .unwrap();
        let w = station_loads(&x, y.len(), &p);
        let exact = eta * v * b.powi(3) / h.powi(3);
        // Mid-ring: 15 face widths from either end.
        let mid = w[30];
        assert!((mid / exact - 1.0).abs() < 2e-4, "{mid} against {exact}");
        // At the ends the pressure is held at the gap's: the load falls to 0 there
        // and rises over a few face widths (the end effect decays as exp(-pi y/b)).
        assert_eq!(w[0], 0.0);
        assert!(w[1] < 0.9 * exact);
        assert!(w[..=30].windows(2).all(|p| p[1] >= p[0] * (1.0 - 1e-9)));
        assert!(
            (w[6] / exact - 1.0).abs() < 1e-3,
            "3 b from the end: {}",
            w[6] / exact
        );
    }

    #[test]
    fn narrow_face_scheme_matches_the_2d_reynolds_equation() {
        // The SI preset's ring (b = 1.15 mm, R = 44.5 mm, barrel crown 8 um) over
        // a film h_m = 1 um with an order-4 ring-bore gap of 3 um, sliding at
        // 10 m/s and closing at 1 mm/s, above 10 bar and below 2 bar.
        let (b, r, c, hm) = (1.15e-3, 44.52e-3, 8e-6, 1e-6);
        let len = 2.0 * PI * r - 0.3e-3;
        let x = grid(41, -0.5 * b, 0.5 * b);
        let y = grid(1201, 0.0, len);
        let (nx, ny) = (x.len(), y.len());
        let mut h = vec![0.0; nx * ny];
        for j in 0..ny {
            let gap = 1.5e-6 * (1.0 - (4.0 * y[j] / r).cos());
            for i in 0..nx {
                h[j * nx + i] = hm + c * (2.0 * x[i] / b).powi(2) + gap;
            }
        }
        let squeeze = vec![-1e-3; nx * ny];
        let problem = |circ: bool| FullFilm {
            x_m: &x,
            y_m: &y,
            h_m: &h,
            dhdt_m_s: &squeeze,
            u_m_s: 10.0,
            eta_pa_s: 0.01,
            p_lower_pa: 2e5,
            p_upper_pa: 10e5,
            p_ends_pa: 6e5,
            circumferential_flow: circ,
        };
        let full = station_loads(&x, ny, &solve(&problem(true)).unwrap());
        let narrow = station_loads(&x, ny, &solve(&problem(false)).unwrap());
        // Away from the end gap (more than 5 b from it) the stations agree.
        let dy = y[1] - y[0];
        let far = (5.0 * b / dy).ceil() as usize;
        let mut worst: f64 = 0.0;
        for j in far..ny - far {
            worst = worst.max((full[j] / narrow[j] - 1.0).abs());
        }
        // (Measured: 8.3e-5 at the stations, 1.8e-4 on the ring's load.)
        assert!(worst < 5e-4, "largest station difference {worst}");
        // The ring's load: the narrow-face scheme to 0.05 %, the end regions
        // included (the 2D film sags toward the gap's pressure over about b).
        let total = |w: &[f64]| w.iter().sum::<f64>() * dy;
        let rel = (total(&full) / total(&narrow) - 1.0).abs();
        assert!(rel < 5e-4, "ring load differs by {rel}");
    }
}
