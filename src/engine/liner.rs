//! Liner temperature along the stroke.
//!
//! Turnbull et al. (2021): the lubricant in the ring/liner contact takes the
//! liner temperature at the ring's current position. The position is given as
//! the ring's distance below its own TDC position, `s` in `0 ..= stroke` \[m\]
//! (the piston distance from TDC, [`super::Geometry::distance_from_tdc_m`]).

use super::EngineError;

/// Lowest allowed liner temperature \[K\] (exclusive).
pub const T_MIN_K: f64 = 200.0;
/// Highest allowed liner temperature \[K\] (exclusive).
pub const T_MAX_K: f64 = 700.0;

/// Liner temperature distribution `T(s)` \[K\] along the ring travel.
#[derive(Debug, Clone, PartialEq)]
pub enum LinerTemperature {
    /// Same temperature everywhere \[K\].
    Uniform {
        /// Liner temperature \[K\].
        t_k: f64,
    },
    /// Linear from `top_k` at the ring's TDC position (`s = 0`) to `bottom_k`
    /// at its BDC position (`s = stroke`) \[K\].
    Linear {
        /// Temperature at `s = 0` (ring at TDC) \[K\].
        top_k: f64,
        /// Temperature at `s = stroke` (ring at BDC) \[K\].
        bottom_k: f64,
    },
    /// Piecewise-linear table `T(s)`: `distance_from_tdc_m` strictly
    /// ascending \[m\], `t_k` \[K\], same length, at least 2 points.
    Table {
        /// Ring distance below its TDC position \[m\], strictly ascending.
        distance_from_tdc_m: Vec<f64>,
        /// Liner temperature at those distances \[K\].
        t_k: Vec<f64>,
    },
}

fn check_t(name: &str, t: f64) -> Result<(), EngineError> {
    if t.is_finite() && t > T_MIN_K && t < T_MAX_K {
        Ok(())
    } else {
        Err(EngineError::invalid(
            name,
            t,
            format!("finite, {T_MIN_K} K < T < {T_MAX_K} K"),
        ))
    }
}

impl LinerTemperature {
    /// Check the distribution: every temperature finite with
    /// 200 K < T < 700 K; a table has >= 2 points, equal lengths, finite and
    /// strictly ascending distances.
    pub fn validate(&self) -> Result<(), EngineError> {
        match self {
            LinerTemperature::Uniform { t_k } => check_t("t_k", *t_k),
            LinerTemperature::Linear { top_k, bottom_k } => {
                check_t("top_k", *top_k)?;
                check_t("bottom_k", *bottom_k)
            }
            LinerTemperature::Table {
                distance_from_tdc_m,
                t_k,
            } => {
                let n = distance_from_tdc_m.len();
                if n < 2 {
                    return Err(EngineError::invalid(
                        "distance_from_tdc_m.len()",
                        n as f64,
                        ">= 2 points",
                    ));
                }
                if t_k.len() != n {
                    return Err(EngineError::invalid(
                        "t_k.len()",
                        t_k.len() as f64,
                        format!("equal to distance_from_tdc_m.len() = {n}"),
                    ));
                }
                for (i, &s) in distance_from_tdc_m.iter().enumerate() {
                    if !s.is_finite() {
                        return Err(EngineError::invalid(
                            format!("distance_from_tdc_m[{i}]"),
                            s,
                            "finite",
                        ));
                    }
                    if i > 0 && s <= distance_from_tdc_m[i - 1] {
                        return Err(EngineError::invalid(
                            format!("distance_from_tdc_m[{i}]"),
                            s,
                            format!(
                                "strictly ascending: > distance_from_tdc_m[{}] = {}",
                                i - 1,
                                distance_from_tdc_m[i - 1]
                            ),
                        ));
                    }
                }
                for (i, &t) in t_k.iter().enumerate() {
                    check_t(&format!("t_k[{i}]"), t)?;
                }
                Ok(())
            }
        }
    }

    /// Mean liner temperature over the ring's travel \[K\]: the average of
    /// [`LinerTemperature::at`] over `0 ..= stroke_m` (trapezoid rule on 400
    /// intervals; exact for `Uniform` and `Linear`).
    pub fn mean_k(&self, stroke_m: f64) -> f64 {
        let n = 400;
        let mut acc = 0.0;
        for i in 0..=n {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            acc += w * self.at(stroke_m * i as f64 / n as f64, stroke_m);
        }
        acc / n as f64
    }

    /// Liner temperature \[K\] at the ring's distance below its TDC position
    /// `distance_from_tdc_m` \[m\] (nominally `0 ..= stroke_m`).
    ///
    /// * `Uniform`: `t_k`.
    /// * `Linear`: `T = top + (bottom - top) · s / stroke`, with `s/stroke`
    ///   clamped to `\[0, 1\]` (a non-positive or non-finite `stroke_m` gives
    ///   `top_k`).
    /// * `Table`: linear interpolation; beyond the table the end values are
    ///   held, i.e. **extrapolation by a constant**.
    ///
    /// Returns NaN for a NaN position (or an empty table); never panics.
    pub fn at(&self, distance_from_tdc_m: f64, stroke_m: f64) -> f64 {
        if distance_from_tdc_m.is_nan() {
            return f64::NAN;
        }
        match self {
            LinerTemperature::Uniform { t_k } => *t_k,
            LinerTemperature::Linear { top_k, bottom_k } => {
                let f = if stroke_m.is_finite() && stroke_m > 0.0 {
                    (distance_from_tdc_m / stroke_m).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                top_k + (bottom_k - top_k) * f
            }
            LinerTemperature::Table {
                distance_from_tdc_m: xs,
                t_k: ts,
            } => {
                let n = xs.len().min(ts.len());
                if n == 0 {
                    return f64::NAN;
                }
                let (xs, ts) = (&xs[..n], &ts[..n]);
                let s = distance_from_tdc_m;
                if s <= xs[0] {
                    return ts[0];
                }
                if s >= xs[n - 1] {
                    return ts[n - 1];
                }
                // first index with xs[j] > s; 1 <= j <= n-1 here
                let j = xs.partition_point(|&x| x <= s).clamp(1, n - 1);
                let (x0, x1, t0, t1) = (xs[j - 1], xs[j], ts[j - 1], ts[j]);
                let dx = x1 - x0;
                if dx > 0.0 {
                    t0 + (t1 - t0) * (s - x0) / dx
                } else {
                    t0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform() {
        let l = LinerTemperature::Uniform { t_k: 400.0 };
        l.validate().unwrap();
        assert_eq!(l.at(0.03, 0.08), 400.0);
    }

    #[test]
    fn linear_end_points_and_clamp() {
        let l = LinerTemperature::Linear {
            top_k: 450.0,
            bottom_k: 370.0,
        };
        l.validate().unwrap();
        assert_eq!(l.at(0.0, 0.08), 450.0);
        assert_eq!(l.at(0.08, 0.08), 370.0);
        assert!((l.at(0.04, 0.08) - 410.0).abs() < 1e-12);
        assert_eq!(l.at(-1.0, 0.08), 450.0);
        assert_eq!(l.at(1.0, 0.08), 370.0);
        assert_eq!(l.at(0.04, 0.0), 450.0);
        assert!(l.at(f64::NAN, 0.08).is_nan());
    }

    #[test]
    fn table_interpolates_and_holds_ends() {
        let l = LinerTemperature::Table {
            distance_from_tdc_m: vec![0.01, 0.03, 0.07],
            t_k: vec![460.0, 420.0, 380.0],
        };
        l.validate().unwrap();
        assert_eq!(l.at(0.0, 0.08), 460.0); // held (constant extrapolation)
        assert_eq!(l.at(0.08, 0.08), 380.0); // held
        assert!((l.at(0.02, 0.08) - 440.0).abs() < 1e-9);
        assert!((l.at(0.05, 0.08) - 400.0).abs() < 1e-9);
        assert_eq!(l.at(0.03, 0.08), 420.0);
    }

    #[test]
    fn validation_errors_name_the_field() {
        let e = LinerTemperature::Uniform { t_k: 800.0 }
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("t_k") && e.to_string().contains("800"));
        let e = LinerTemperature::Linear {
            top_k: 400.0,
            bottom_k: 150.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("bottom_k"));
        let e = LinerTemperature::Table {
            distance_from_tdc_m: vec![0.0, 0.02, 0.01],
            t_k: vec![400.0, 400.0, 400.0],
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("distance_from_tdc_m[2]"), "{e}");
        let e = LinerTemperature::Table {
            distance_from_tdc_m: vec![0.0],
            t_k: vec![400.0],
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains(">= 2"));
        let e = LinerTemperature::Table {
            distance_from_tdc_m: vec![0.0, 0.1],
            t_k: vec![400.0],
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("t_k.len()"));
        assert!(LinerTemperature::Table {
            distance_from_tdc_m: vec![0.0, f64::NAN],
            t_k: vec![400.0, 400.0],
        }
        .validate()
        .is_err());
    }

    #[test]
    fn unvalidated_table_does_not_panic() {
        let l = LinerTemperature::Table {
            distance_from_tdc_m: vec![],
            t_k: vec![],
        };
        assert!(l.at(0.01, 0.08).is_nan());
        let l = LinerTemperature::Table {
            distance_from_tdc_m: vec![0.05, 0.01, 0.02],
            t_k: vec![400.0, 410.0],
        };
        let _ = l.at(0.03, 0.08);
        let _ = l.at(0.0, 0.08);
    }
}
