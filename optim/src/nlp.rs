//! A smooth constrained problem, the form every optimiser of this crate solves:
//!
//!   minimise f(x)  subject to  c_i(x) <= 0 (i < m_I),  h_j(x) = 0 (j < m_E),
//!                              lower <= x <= upper,
//!
//! x in R^n. Bounds may be infinite. An evaluation returns f, c and h together (for
//! the ring, one run of the solver gives every figure at once).

/// Why a run stops when its evaluation budget is spent (every method's status
/// then).
pub const BUDGET_SPENT: &str = "the evaluation budget is spent";

/// The values of one evaluation.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Values {
    /// Objective f(x).
    pub f: f64,
    /// Inequality constraints c(x) <= 0.
    pub ineq: Vec<f64>,
    /// Equality constraints h(x) = 0.
    pub eq: Vec<f64>,
}

impl Values {
    /// Largest violation: max(0, c_i), |h_j| [same units as the constraints].
    pub fn max_violation(&self) -> f64 {
        let c = self.ineq.iter().fold(0.0f64, |m, v| m.max(*v));
        self.eq.iter().fold(c, |m, v| m.max(v.abs()))
    }

    /// Sum of violations, the L1 measure of the merit function.
    pub fn l1_violation(&self) -> f64 {
        self.ineq.iter().map(|v| v.max(0.0)).sum::<f64>()
            + self.eq.iter().map(|v| v.abs()).sum::<f64>()
    }

    /// Every value is finite.
    pub fn is_finite(&self) -> bool {
        self.f.is_finite() && self.ineq.iter().chain(&self.eq).all(|v| v.is_finite())
    }
}

/// A problem for the optimisers. `evaluate` must be deterministic (the same x gives
/// the same values) and may be called from several threads at once.
pub trait Nlp: Sync {
    /// Number of variables n.
    fn dim(&self) -> usize;
    /// Lower and upper bounds (may be infinite).
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Number of inequality constraints m_I.
    fn n_ineq(&self) -> usize;
    /// Number of equality constraints m_E.
    fn n_eq(&self) -> usize;
    /// f, c, h at x; an error where the model cannot be evaluated there.
    fn evaluate(&self, x: &[f64]) -> Result<Values, String>;
    /// `Some(x)`: the iterate x, already evaluated, is the base of the
    /// evaluations that follow until `anchor(None)` (its finite differences): a
    /// model whose evaluation can start from a nearby solution (the ring's
    /// periodic cycle) starts them all from x's, the same start for every one of
    /// them whatever the order or thread they run in. The default does nothing.
    fn anchor(&self, _x: Option<&[f64]>) {}
    /// The run was cancelled from outside: the optimisers evaluate no more
    /// points and stop (the default: never).
    fn cancelled(&self) -> bool {
        false
    }
}

/// A problem that counts the points it evaluates (every call, from any
/// thread): what a run spent, seen from the problem's side.
#[derive(Debug)]
pub struct Counted<P> {
    /// The problem.
    pub problem: P,
    evaluations: std::sync::atomic::AtomicUsize,
}

impl<P> Counted<P> {
    /// `problem`, none of its points evaluated yet.
    pub fn new(problem: P) -> Self {
        Self {
            problem,
            evaluations: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// Points evaluated so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(std::sync::atomic::Ordering::SeqCst)
    }
}

impl<P: Nlp> Nlp for Counted<P> {
    fn dim(&self) -> usize {
        self.problem.dim()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.problem.bounds()
    }
    fn n_ineq(&self) -> usize {
        self.problem.n_ineq()
    }
    fn n_eq(&self) -> usize {
        self.problem.n_eq()
    }
    fn anchor(&self, x: Option<&[f64]>) {
        self.problem.anchor(x)
    }
    fn cancelled(&self) -> bool {
        self.problem.cancelled()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Values, String> {
        self.evaluations
            .fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        self.problem.evaluate(x)
    }
}

/// x projected onto the bounds.
pub fn project(x: &[f64], lower: &[f64], upper: &[f64]) -> Vec<f64> {
    x.iter()
        .zip(lower.iter().zip(upper))
        .map(|(v, (l, u))| v.max(*l).min(*u))
        .collect()
}

impl<T: Nlp + ?Sized> Nlp for &T {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (**self).bounds()
    }
    fn n_ineq(&self) -> usize {
        (**self).n_ineq()
    }
    fn anchor(&self, x: Option<&[f64]>) {
        (**self).anchor(x)
    }
    fn n_eq(&self) -> usize {
        (**self).n_eq()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Values, String> {
        (**self).evaluate(x)
    }
    fn cancelled(&self) -> bool {
        (**self).cancelled()
    }
}
