//! The crank-angle grid of the time march: fine at the dead centres, coarse at
//! mid-stroke.
//!
//! The film changes fastest where the sliding speed passes through zero: at the
//! dead centres the entraining action vanishes and the film is carried by squeeze
//! alone, and the firing pressure peak lies within a few tens of degrees of the
//! firing TDC. At mid-stroke the film follows the quasi-steady sliding solution and
//! changes slowly. The step therefore follows the piston speed,
//!
//!   dtheta/ds = a + c sin^2(theta),   a = step at the dead centres,
//!                                     a + c = step at mid-stroke       [deg],
//!
//! with s the step counter, which integrates in closed form to
//!
//!   theta(s) = atan2( k sin(w s), cos(w s) ),   w = sqrt(a (a + c)),  k = sqrt(a / (a + c))
//!
//! (a, c in radians). A half stroke (0..180 deg) takes S = pi / w steps; S is
//! rounded to an even whole number N and s is rescaled to s_j = j S / N, so each
//! half stroke is N steps, the dead centres and the mid-stroke angle 90 deg are
//! grid nodes, and the grid is symmetric about mid-stroke. With a = a + c the grid
//! is uniform. (A fixed grid, not an error-controlled one: the same grid every cycle
//! keeps the periodicity test a node-by-node comparison and the output independent
//! of the history; the convergence study in docs/validation.md checks the choice.)
//!
//! The slider-crank of this product has no pin offset, so the dead centres are at
//! crank angles that are multiples of 180 deg for two and four strokes alike.

use std::f64::consts::PI;

/// The crank grid of one cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankGrid {
    /// Crank angle of each step [deg], from 0 (firing TDC) up to the cycle length
    /// (exclusive), increasing.
    pub crank_deg: Vec<f64>,
    /// Time from the previous node to this one [s]; for the first node, from the
    /// last node of the previous (periodic) cycle.
    pub dt: Vec<f64>,
    /// Trapezoid weight of each node for a periodic time integral [s]: half the
    /// time from the previous node to the next one. The weights sum to the period.
    pub weight_s: Vec<f64>,
    /// Crank angular speed [rad/s].
    pub omega: f64,
    /// Step at the dead centres [deg] (the smallest step).
    pub dead_centre_step_deg: f64,
    /// Step at mid-stroke [deg] (the largest step).
    pub mid_stroke_step_deg: f64,
}

/// Error of a crank grid request.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankGridError(pub String);

impl CrankGrid {
    /// The grid of a cycle of `cycle_deg` degrees (a whole number of half strokes,
    /// 360 or 720) at `speed_rpm`, with step `step_deg` at the dead centres and
    /// `max_step_deg` (at least `step_deg`) at mid-stroke. At least 4 steps per half
    /// stroke.
    pub fn new(
        cycle_deg: f64,
        speed_rpm: f64,
        step_deg: f64,
        max_step_deg: f64,
    ) -> Result<Self, CrankGridError> {
        let half_strokes = (cycle_deg / 180.0).round();
        if !(half_strokes >= 1.0 && (cycle_deg - 180.0 * half_strokes).abs() < 1e-9) {
            return Err(CrankGridError(format!(
                "cycle of {cycle_deg} deg is not a whole number of half strokes"
            )));
        }
        if !(step_deg > 0.0 && max_step_deg >= step_deg && max_step_deg.is_finite()) {
            return Err(CrankGridError(format!(
                "steps must satisfy 0 < step ({step_deg} deg) <= max step ({max_step_deg} deg)"
            )));
        }
        if !(speed_rpm > 0.0 && speed_rpm.is_finite()) {
            return Err(CrankGridError(format!(
                "speed must be positive, got {speed_rpm} rpm"
            )));
        }
        let a = step_deg.to_radians();
        let ac = max_step_deg.to_radians();
        let w = (a * ac).sqrt();
        let k = (a / ac).sqrt();
        let s_half = PI / w;
        let n_half = ((0.5 * s_half).round() as usize * 2).max(4);
        let ds = s_half / n_half as f64;
        let mut half = Vec::with_capacity(n_half);
        for j in 0..n_half {
            let s = ds * j as f64;
            let theta = if j == 0 {
                0.0
            } else if 2 * j == n_half {
                0.5 * PI
            } else {
                let (sn, cs) = (w * s).sin_cos();
                (k * sn).atan2(cs)
            };
            half.push(theta.to_degrees());
        }
        let n_hs = half_strokes as usize;
        let mut crank_deg = Vec::with_capacity(n_half * n_hs);
        for h in 0..n_hs {
            crank_deg.extend(half.iter().map(|t| t + 180.0 * h as f64));
        }
        let omega = speed_rpm * 2.0 * PI / 60.0;
        let n = crank_deg.len();
        let dt: Vec<f64> = (0..n)
            .map(|i| {
                let prev = if i == 0 {
                    crank_deg[n - 1] - cycle_deg
                } else {
                    crank_deg[i - 1]
                };
                (crank_deg[i] - prev).to_radians() / omega
            })
            .collect();
        let weight_s = (0..n).map(|i| 0.5 * (dt[i] + dt[(i + 1) % n])).collect();
        Ok(Self {
            crank_deg,
            dt,
            weight_s,
            omega,
            dead_centre_step_deg: step_deg,
            mid_stroke_step_deg: max_step_deg,
        })
    }

    /// Steps per cycle.
    pub fn len(&self) -> usize {
        self.crank_deg.len()
    }

    /// Whether the grid is empty (never, for a grid from [`CrankGrid::new`]).
    pub fn is_empty(&self) -> bool {
        self.crank_deg.is_empty()
    }

    /// The period [s].
    pub fn period_s(&self) -> f64 {
        self.dt.iter().sum()
    }

    /// Index of the node at crank angle `deg` (nearest node, modulo the cycle).
    pub fn nearest(&self, deg: f64, cycle_deg: f64) -> usize {
        let d = deg.rem_euclid(cycle_deg);
        let mut best = 0;
        let mut best_d = f64::INFINITY;
        for (i, c) in self.crank_deg.iter().enumerate() {
            let e = (c - d).abs().min(cycle_deg - (c - d).abs());
            if e < best_d {
                best_d = e;
                best = i;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_when_the_steps_are_equal() {
        let g = CrankGrid::new(720.0, 3000.0, 1.0, 1.0).unwrap();
        assert_eq!(g.len(), 720);
        for (i, c) in g.crank_deg.iter().enumerate() {
            assert!((c - i as f64).abs() < 1e-9, "{i}: {c}");
        }
        let dt = 1f64.to_radians() / g.omega;
        for d in &g.dt {
            assert!((d - dt).abs() < 1e-12 * dt);
        }
    }

    #[test]
    fn spacing_follows_the_rule_and_the_weights_sum_to_the_period() {
        let (a, m) = (1.0, 4.0);
        let g = CrankGrid::new(720.0, 3000.0, a, m).unwrap();
        // Closed-form count per half stroke: pi / sqrt(a (a + c)) = 180 / sqrt(a m) = 90.
        assert_eq!(g.len(), 4 * 90);
        let period = 4.0 * PI / g.omega;
        assert!((g.period_s() - period).abs() < 1e-12 * period);
        let wsum: f64 = g.weight_s.iter().sum();
        assert!((wsum - period).abs() < 1e-12 * period);
        // Dead centres and mid-stroke are nodes.
        for d in [0.0, 90.0, 180.0, 270.0, 360.0, 450.0, 540.0, 630.0] {
            let i = g.nearest(d, 720.0);
            assert!((g.crank_deg[i] - d).abs() < 1e-9, "{d}");
        }
        // Local step against a + c sin^2(theta) (midpoint rule, to O(step^2)).
        for i in 1..g.len() {
            let step = g.crank_deg[i] - g.crank_deg[i - 1];
            let mid = 0.5 * (g.crank_deg[i] + g.crank_deg[i - 1]);
            let rule = a + (m - a) * mid.to_radians().sin().powi(2);
            assert!((step - rule).abs() < 0.02 * rule, "{mid}: {step} vs {rule}");
        }
        // Symmetric about mid-stroke.
        for j in 1..45 {
            let lo = g.crank_deg[j];
            let hi = g.crank_deg[90 - j];
            assert!((lo + hi - 180.0).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_requests_are_errors() {
        assert!(CrankGrid::new(700.0, 3000.0, 1.0, 2.0).is_err());
        assert!(CrankGrid::new(720.0, 3000.0, 2.0, 1.0).is_err());
        assert!(CrankGrid::new(720.0, 0.0, 1.0, 1.0).is_err());
        assert!(CrankGrid::new(720.0, 3000.0, 0.0, 1.0).is_err());
    }
}
