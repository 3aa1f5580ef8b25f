//! Finite-difference derivatives of every value of an [`Nlp`] (objective and
//! constraints together), the perturbed points evaluated in parallel with rayon.
//! Each point is evaluated on its own and the results are gathered by index, so
//! the derivatives do not depend on the number of threads.
//!
//! Steps (Nocedal & Wright, Numerical Optimization, 2nd ed., sec. 8.1): forward
//! h_i = sqrt(eps_f) max(|x_i|, typical_i), central h_i = eps_f^(1/3)
//! max(|x_i|, typical_i), eps_f the relative noise of the function (machine
//! epsilon for a closed form; larger for a solver with tolerances), turned away
//! from a bound it would cross. The truncation error is O(h) forward and O(h^2)
//! central; forward costs n evaluations, central 2n.

use crate::nlp::{Nlp, Values};
use rayon::prelude::*;

/// Difference scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Scheme {
    /// (v(x + h e_i) - v(x)) / h.
    Forward,
    /// (v(x + h e_i) - v(x - h e_i)) / (2 h).
    Central,
}

/// Settings of the differences.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FdSettings {
    /// The scheme.
    pub scheme: Scheme,
    /// Relative noise of the evaluations eps_f [-].
    pub noise: f64,
}

impl Default for FdSettings {
    fn default() -> Self {
        Self {
            scheme: Scheme::Forward,
            noise: f64::EPSILON,
        }
    }
}

/// Derivatives at one point: the gradient of f and the Jacobians (row per
/// constraint) of c and h.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Derivatives {
    /// df/dx.
    pub grad_f: Vec<f64>,
    /// dc_i/dx, one row per inequality.
    pub jac_ineq: Vec<Vec<f64>>,
    /// dh_j/dx, one row per equality.
    pub jac_eq: Vec<Vec<f64>>,
}

/// The step of coordinate i.
pub fn step(x: f64, settings: &FdSettings) -> f64 {
    let base = x.abs().max(1.0);
    match settings.scheme {
        Scheme::Forward => settings.noise.sqrt() * base,
        Scheme::Central => settings.noise.cbrt() * base,
    }
}

/// Evaluations one set of derivatives costs in `n` variables: n forward, 2n
/// central (a side at a bound is the base point, counted all the same).
pub fn cost(n: usize, settings: &FdSettings) -> usize {
    match settings.scheme {
        Scheme::Forward => n,
        Scheme::Central => 2 * n,
    }
}

/// Derivatives of `problem` at `x` whose values are `at_x`, and the number of
/// evaluations spent ([`cost`]).
pub fn derivatives<P: Nlp + ?Sized>(
    problem: &P,
    x: &[f64],
    at_x: &Values,
    settings: &FdSettings,
) -> Result<(Derivatives, usize), String> {
    let n = x.len();
    let (lower, upper) = problem.bounds();
    // Per coordinate: the points to evaluate and how to combine them.
    let columns: Vec<Result<Vec<f64>, String>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let mut h = step(x[i], settings);
            // A value that is not finite is a failed evaluation, never a
            // difference.
            let eval_at = |d: f64| {
                let mut p = x.to_vec();
                p[i] += d;
                problem.evaluate(&p).and_then(|v| {
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(format!("a value is not finite at {p:?}"))
                    }
                })
            };
            let flat = |v: &Values| {
                let mut out = Vec::with_capacity(1 + v.ineq.len() + v.eq.len());
                out.push(v.f);
                out.extend_from_slice(&v.ineq);
                out.extend_from_slice(&v.eq);
                out
            };
            let base = flat(at_x);
            // The values at x + d (d = 0: x itself), and the difference
            // quotient of two such.
            let at = |d: f64| {
                if d == 0.0 {
                    Ok(base.clone())
                } else {
                    eval_at(d).map(|v| flat(&v))
                }
            };
            let quotient = |(hp, vp): (f64, Vec<f64>), (hm, vm): (f64, Vec<f64>)| {
                vp.iter()
                    .zip(&vm)
                    .map(|(a, b)| (a - b) / (hp - hm))
                    .collect::<Vec<f64>>()
            };
            match settings.scheme {
                Scheme::Forward => {
                    // Away from an upper bound it would cross.
                    if x[i] + h > upper[i] {
                        h = -h;
                    }
                    Ok(quotient((h, at(h)?), (0.0, base.clone())))
                }
                Scheme::Central => {
                    let (hp, hm) = if x[i] + h > upper[i] {
                        (0.0, -2.0 * h)
                    } else if x[i] - h < lower[i] {
                        (2.0 * h, 0.0)
                    } else {
                        (h, -h)
                    };
                    // A failed side is left out: the one-sided difference of the
                    // other against x (failed evaluations are never values).
                    match (at(hp), at(hm)) {
                        (Ok(vp), Ok(vm)) => Ok(quotient((hp, vp), (hm, vm))),
                        (Ok(vp), Err(_)) if hp != 0.0 => {
                            Ok(quotient((hp, vp), (0.0, base.clone())))
                        }
                        (Err(_), Ok(vm)) if hm != 0.0 => {
                            Ok(quotient((0.0, base.clone()), (hm, vm)))
                        }
                        (Err(e), _) | (_, Err(e)) => Err(e),
                    }
                }
            }
        })
        .collect();
    let mut cols = Vec::with_capacity(n);
    for c in columns {
        cols.push(c?);
    }
    let mi = at_x.ineq.len();
    let me = at_x.eq.len();
    let d = Derivatives {
        grad_f: (0..n).map(|i| cols[i][0]).collect(),
        jac_ineq: (0..mi)
            .map(|r| (0..n).map(|i| cols[i][1 + r]).collect())
            .collect(),
        jac_eq: (0..me)
            .map(|r| (0..n).map(|i| cols[i][1 + mi + r]).collect())
            .collect(),
    };
    Ok((d, cost(n, settings)))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Cubic;
    impl Nlp for Cubic {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![f64::NEG_INFINITY; 2], vec![1.0, f64::INFINITY])
        }
        fn n_ineq(&self) -> usize {
            1
        }
        fn n_eq(&self) -> usize {
            0
        }
        fn evaluate(&self, x: &[f64]) -> Result<Values, String> {
            Ok(Values {
                f: x[0].powi(3) + x[0] * x[1],
                ineq: vec![x[1].sin()],
                eq: vec![],
            })
        }
    }

    #[test]
    fn differences_match_the_derivatives_to_their_order() {
        let x = [0.7, 2.0];
        let v = Cubic.evaluate(&x).unwrap();
        let exact = [3.0 * 0.49 + 2.0, 0.7];
        for (scheme, tol) in [(Scheme::Forward, 1e-7), (Scheme::Central, 1e-9)] {
            let s = FdSettings {
                scheme,
                noise: f64::EPSILON,
            };
            let (d, n) = derivatives(&Cubic, &x, &v, &s).unwrap();
            assert!(
                (d.grad_f[0] - exact[0]).abs() < tol,
                "{scheme:?} {:?}",
                d.grad_f
            );
            assert!((d.grad_f[1] - exact[1]).abs() < tol);
            assert!((d.jac_ineq[0][1] - 2f64.cos()).abs() < tol);
            assert_eq!(n, if scheme == Scheme::Forward { 2 } else { 4 });
        }
        // At the upper bound of x0 the forward step turns back.
        let x = [1.0, 2.0];
        let v = Cubic.evaluate(&x).unwrap();
        let (d, _) = derivatives(&Cubic, &x, &v, &FdSettings::default()).unwrap();
        assert!((d.grad_f[0] - 5.0).abs() < 1e-6);
    }

    /// Cubic, its evaluation failing where x0 is above `above` or below
    /// `below`.
    struct Cliff {
        above: f64,
        below: f64,
    }

    impl Nlp for Cliff {
        fn dim(&self) -> usize {
            2
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            Cubic.bounds()
        }
        fn n_ineq(&self) -> usize {
            1
        }
        fn n_eq(&self) -> usize {
            0
        }
        fn evaluate(&self, x: &[f64]) -> Result<Values, String> {
            if x[0] > self.above || x[0] < self.below {
                return Err("fails here".into());
            }
            Cubic.evaluate(x)
        }
    }

    #[test]
    fn a_central_difference_with_a_failed_side_takes_the_other() {
        let x = [0.7, 2.0];
        let v = Cubic.evaluate(&x).unwrap();
        let s = FdSettings {
            scheme: Scheme::Central,
            noise: f64::EPSILON,
        };
        let exact = 3.0 * 0.49 + 2.0;
        // The step up fails, then the step down: one-sided, to O(h).
        for cliff in [
            Cliff {
                above: 0.7,
                below: f64::NEG_INFINITY,
            },
            Cliff {
                above: f64::INFINITY,
                below: 0.7,
            },
        ] {
            let (d, _) = derivatives(&cliff, &x, &v, &s).unwrap();
            assert!((d.grad_f[0] - exact).abs() < 1e-4, "{:?}", d.grad_f);
            assert!((d.grad_f[0] - exact).abs() > 1e-9, "not one-sided");
            assert!((d.grad_f[1] - 0.7).abs() < 1e-9);
        }
        // Both sides fail: no derivative.
        let nowhere = Cliff {
            above: 0.7,
            below: 0.7,
        };
        assert!(derivatives(&nowhere, &x, &v, &s).is_err());
    }
}
