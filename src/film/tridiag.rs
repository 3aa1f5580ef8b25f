//! Tridiagonal LU with partial pivoting (the LAPACK `gttrf`/`gttrs` scheme).
//!
//! Written here rather than taken from faer: the film solver factors a tridiagonal
//! of a few hundred rows several times per time step, reusing the factors for two
//! right-hand sides (the bordered load-balance system). A general sparse LU would
//! spend more on symbolic analysis and allocation than on the arithmetic; this
//! routine allocates nothing after construction. Partial pivoting matters because
//! the complementarity rows of cavitated nodes are not diagonally dominant.

/// Workspace and factors for an n x n tridiagonal system.
#[derive(Debug, Clone, Default)]
pub struct Tridiag {
    /// Sub-diagonal (len n-1), becomes the multipliers.
    pub lower: Vec<f64>,
    /// Diagonal (len n), becomes U's diagonal.
    pub diag: Vec<f64>,
    /// Super-diagonal (len n-1), becomes U's first super-diagonal.
    pub upper: Vec<f64>,
    upper2: Vec<f64>,
    pivot: Vec<bool>,
}

/// The factorisation met an exactly zero pivot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularPivot(pub usize);

impl Tridiag {
    /// Workspace for systems of size `n`.
    pub fn new(n: usize) -> Self {
        Self {
            lower: vec![0.0; n.saturating_sub(1)],
            diag: vec![0.0; n],
            upper: vec![0.0; n.saturating_sub(1)],
            upper2: vec![0.0; n.saturating_sub(2)],
            pivot: vec![false; n.saturating_sub(1)],
        }
    }

    /// Size of the system.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// True for the empty system.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// Factor in place (after filling `lower`, `diag`, `upper`).
    pub fn factor(&mut self) -> Result<(), SingularPivot> {
        let n = self.diag.len();
        for v in self.upper2.iter_mut() {
            *v = 0.0;
        }
        for i in 0..n.saturating_sub(1) {
            if self.diag[i].abs() >= self.lower[i].abs() {
                // No interchange.
                self.pivot[i] = false;
                if self.diag[i] == 0.0 {
                    return Err(SingularPivot(i));
                }
                let f = self.lower[i] / self.diag[i];
                self.lower[i] = f;
                self.diag[i + 1] -= f * self.upper[i];
            } else {
                // Interchange rows i and i+1.
                self.pivot[i] = true;
                let f = self.diag[i] / self.lower[i];
                self.diag[i] = self.lower[i];
                self.lower[i] = f;
                let temp = self.upper[i];
                self.upper[i] = self.diag[i + 1];
                self.diag[i + 1] = temp - f * self.diag[i + 1];
                if i + 1 < n - 1 {
                    self.upper2[i] = self.upper[i + 1];
                    self.upper[i + 1] *= -f;
                }
            }
        }
        if n > 0 && self.diag[n - 1] == 0.0 {
            return Err(SingularPivot(n - 1));
        }
        Ok(())
    }

    /// Solve with the factors, overwriting `b` with the solution.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.diag.len();
        // Forward: L y = P b.
        for i in 0..n.saturating_sub(1) {
            if self.pivot[i] {
                b.swap(i, i + 1);
            }
            b[i + 1] -= self.lower[i] * b[i];
        }
        // Back: U x = y.
        if n == 0 {
            return;
        }
        b[n - 1] /= self.diag[n - 1];
        if n > 1 {
            b[n - 2] = (b[n - 2] - self.upper[n - 2] * b[n - 1]) / self.diag[n - 2];
        }
        for i in (0..n.saturating_sub(2)).rev() {
            b[i] = (b[i] - self.upper[i] * b[i + 1] - self.upper2[i] * b[i + 2]) / self.diag[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matvec(l: &[f64], d: &[f64], u: &[f64], x: &[f64]) -> Vec<f64> {
        let n = d.len();
        (0..n)
            .map(|i| {
                let mut s = d[i] * x[i];
                if i > 0 {
                    s += l[i - 1] * x[i - 1];
                }
                if i + 1 < n {
                    s += u[i] * x[i + 1];
                }
                s
            })
            .collect()
    }

    #[test]
    fn solves_systems_that_need_pivoting() {
        let n = 9;
        // Zero and tiny diagonals force interchanges.
        let l: Vec<f64> = (0..n - 1).map(|i| 1.0 + i as f64).collect();
        let d: Vec<f64> = (0..n)
            .map(|i| {
                if i + 1 == n {
                    3.0
                } else if i % 2 == 0 {
                    0.0
                } else {
                    1e-3
                }
            })
            .collect();
        let u: Vec<f64> = (0..n - 1).map(|i| 2.0 - 0.1 * i as f64).collect();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() + 0.3).collect();
        let mut b = matvec(&l, &d, &u, &x);
        let mut t = Tridiag::new(n);
        t.lower.copy_from_slice(&l);
        t.diag.copy_from_slice(&d);
        t.upper.copy_from_slice(&u);
        t.factor().unwrap();
        t.solve(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-10, "{i}: {} vs {}", b[i], x[i]);
        }
    }

    #[test]
    fn reports_singular_pivot() {
        let mut t = Tridiag::new(2);
        t.lower[0] = 0.0;
        t.diag.copy_from_slice(&[0.0, 1.0]);
        t.upper[0] = 1.0;
        assert_eq!(t.factor(), Err(SingularPivot(0)));
    }
}
