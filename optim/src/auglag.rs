//! Derivative-free constrained minimisation: argmin's Nelder-Mead or particle
//! swarm solvers (each an argmin `Solver`, run by its `Executor`) on the
//! augmented Lagrangian of an [`Nlp`] (Powell-Hestenes-Rockafellar; Nocedal &
//! Wright, Numerical Optimization, 2nd ed., eq. 17.65):
//!
//!   L_A(x) = f + sum_j (nu_j h_j + rho/2 h_j^2)
//!              + sum_i (max(0, lambda_i + rho c_i)^2 - lambda_i^2) / (2 rho),
//!
//! minimised over the bounds (a point outside is evaluated at its projection, plus
//! a quadratic penalty on its distance, so the simplex is pulled back; the swarm
//! is confined to the bounds); after each inner run the multipliers are updated,
//! lambda_i = max(0, lambda_i + rho c_i), nu_j = nu_j + rho h_j, and rho grows
//! tenfold when the violation did not fall to a quarter. Stops when the violation
//! is within the tolerance and the objective moved by less than its tolerance,
//! or when the evaluation budget is spent. The swarm's random numbers come from a
//! seeded generator: the same seed gives the same result. The outer method is an
//! argmin `Solver` itself ([`AugLag`]), so it checkpoints and resumes.
//!
//! The cost argmin sees is guarded ([`Merit`]): argmin's Nelder-Mead unwraps the
//! cost of its starting simplex, and neither inner solver can do anything with
//! an error or a NaN. So the cost never fails: a point whose evaluation fails
//! (the model refuses it, its result is not valid, a value is not finite) costs
//! [`FAILED_COST`], a finite value above every merit a point that evaluates can
//! have, and is counted ([`AugLag::failed`]); such a point is never the best
//! point, never an inner run's result and never the optimum (the issue 13 rule:
//! nothing uses a failed evaluation as a value). Once the budget is spent or the
//! problem is cancelled ([`Nlp::cancelled`]) no more points are evaluated: the
//! cost is [`FAILED_COST`] without an evaluation and the inner solver is stopped
//! after its iteration ([`Guarded`]). An inner run none of whose points
//! evaluates stops the outer method with a reason that says so.

use crate::nlp::{project, Nlp, Values, BUDGET_SPENT};
use crate::sqp::Outcome;
use crate::sqp::SqpState;
use argmin::core::{
    CostFunction, Error, Executor, Problem, Solver, State, TerminationReason, TerminationStatus, KV,
};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The cost of a point whose evaluation failed, or that was not evaluated
/// (budget spent, run cancelled): finite, so that the inner solvers can sort
/// and sum it, and above every merit of a point that evaluates (those are held
/// below [`MAX_MERIT`]).
pub const FAILED_COST: f64 = 1e300;

/// The largest merit of a point that evaluates (a larger one is held at it):
/// below [`FAILED_COST`], whatever the penalty has grown to.
const MAX_MERIT: f64 = 1e299;

/// The inner, derivative-free solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Inner {
    /// Nelder-Mead simplex, started from a simplex of `step` (in units of each
    /// variable's range, or of max(1, |x|) where unbounded) around the point.
    NelderMead {
        /// Size of the starting simplex.
        step: f64,
    },
    /// Particle swarm over the bounds (which must be finite).
    ParticleSwarm {
        /// Particles.
        particles: usize,
        /// Seed of its random numbers.
        seed: u64,
    },
}

/// Settings of the augmented Lagrangian.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AugLagSettings {
    /// The inner solver.
    pub inner: Inner,
    /// Iterations of each inner run.
    pub inner_iterations: u64,
    /// Outer (multiplier) iterations at most.
    pub outer_iterations: usize,
    /// Starting penalty rho.
    pub penalty: f64,
    /// Violation accepted at the end.
    pub feasibility_tolerance: f64,
    /// Relative change of f between outer iterations at which they stop.
    pub objective_tolerance: f64,
    /// Evaluation budget.
    pub max_evaluations: usize,
}

impl Default for AugLagSettings {
    fn default() -> Self {
        Self {
            inner: Inner::NelderMead { step: 0.1 },
            inner_iterations: 400,
            outer_iterations: 30,
            penalty: 10.0,
            feasibility_tolerance: 1e-6,
            objective_tolerance: 1e-8,
            max_evaluations: 20_000,
        }
    }
}

/// The best point seen: (violation key, f, x, values).
type Best = (f64, f64, Vec<f64>, Values);

/// The starting simplex of Nelder-Mead around x: x, and for each variable x
/// moved along it by `step` times its range (or max(1, |x_i|) where unbounded),
/// toward the interior where a bound is near.
fn simplex(x: &[f64], lower: &[f64], upper: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut simplex = vec![x.to_vec()];
    for i in 0..x.len() {
        let mut q = x.to_vec();
        let range = upper[i] - lower[i];
        let h = if range.is_finite() {
            step * range
        } else {
            step * x[i].abs().max(1.0)
        };
        q[i] = if x[i] + h <= upper[i] {
            x[i] + h
        } else {
            x[i] - h
        };
        simplex.push(q);
    }
    simplex
}

/// Why an inner run, and then the outer method, stopped before its course was
/// run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Halt {
    /// The evaluation budget is spent.
    Budget,
    /// The problem was cancelled ([`Nlp::cancelled`]).
    Cancelled,
    /// No point of the inner run could be evaluated.
    NoneEvaluated,
}

impl Halt {
    /// The reason the outer method stops with.
    fn reason(self, failed: usize) -> String {
        match self {
            Halt::Budget => BUDGET_SPENT.to_string(),
            Halt::Cancelled => "the run was cancelled".into(),
            Halt::NoneEvaluated => format!(
                "no point of the last inner run could be evaluated ({failed} failed evaluations \
                 in all)"
            ),
        }
    }
}

/// Where the cost of one inner run says that it halted (the first reason
/// kept).
#[derive(Debug, Default)]
struct Halted(Mutex<Option<Halt>>);

impl Halted {
    fn set(&self, why: Halt) {
        self.0.lock().expect("halt").get_or_insert(why);
    }

    fn get(&self) -> Option<Halt> {
        *self.0.lock().expect("halt")
    }
}

/// An argmin solver stopped after the iteration in which its cost halted:
/// argmin's Nelder-Mead and swarm cannot be told to stop from their cost (an
/// error from the cost of Nelder-Mead's starting simplex panics in argmin).
struct Guarded<'a, S> {
    solver: S,
    halted: &'a Halted,
}

impl<O, I: State, S: Solver<O, I>> Solver<O, I> for Guarded<'_, S> {
    fn name(&self) -> &str {
        self.solver.name()
    }

    fn init(&mut self, problem: &mut Problem<O>, state: I) -> Result<(I, Option<KV>), Error> {
        self.solver.init(problem, state)
    }

    fn next_iter(&mut self, problem: &mut Problem<O>, state: I) -> Result<(I, Option<KV>), Error> {
        self.solver.next_iter(problem, state)
    }

    fn terminate_internal(&mut self, state: &I) -> TerminationStatus {
        match self.halted.get() {
            Some(why) => {
                TerminationStatus::Terminated(TerminationReason::SolverExit(format!("{why:?}")))
            }
            None => self.solver.terminate_internal(state),
        }
    }
}

/// One inner run of `settings.inner` on the augmented Lagrangian `merit` from
/// x (the swarm seeded with its seed plus the outer iteration `outer`): its best
/// point, projected onto the bounds (x where it found none), or why it halted.
fn inner_run<O: Nlp>(
    merit: Merit<'_, O>,
    settings: &AugLagSettings,
    x: &[f64],
    outer: u64,
) -> Result<Result<Vec<f64>, Halt>, Error> {
    let (lower, upper) = (merit.lower.clone(), merit.upper.clone());
    let halted = merit.halted;
    let best = match settings.inner {
        Inner::NelderMead { step } => {
            let solver = Guarded {
                solver: NelderMead::new(simplex(x, &lower, &upper, step))
                    .with_sd_tolerance(1e-12)?,
                halted,
            };
            Executor::new(merit, solver)
                .configure(|s| s.max_iters(settings.inner_iterations))
                .run()?
                .state()
                .get_best_param()
                .cloned()
        }
        Inner::ParticleSwarm { particles, seed } => {
            let rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_add(outer));
            let solver = Guarded {
                solver: ParticleSwarm::new((lower.clone(), upper.clone()), particles)
                    .with_rng_generator(rng),
                halted,
            };
            Executor::new(merit, solver)
                .configure(|s| s.max_iters(settings.inner_iterations))
                .run()?
                .state()
                .get_best_param()
                .map(|q| q.position.clone())
        }
    };
    if let Some(why) = halted.get() {
        return Ok(Err(why));
    }
    Ok(Ok(best.map_or_else(
        || x.to_vec(),
        |q| project(&q, &lower, &upper),
    )))
}

/// The augmented Lagrangian as an argmin cost, guarded: it never fails and is
/// never NaN (a failed evaluation costs [`FAILED_COST`]).
struct Merit<'a, O: Nlp> {
    problem: &'a O,
    lower: Vec<f64>,
    upper: Vec<f64>,
    lambda: Vec<f64>,
    nu: Vec<f64>,
    rho: f64,
    evaluations: &'a AtomicUsize,
    /// Evaluations that failed (the model refused the point, its result is not
    /// valid or not finite).
    failed: &'a AtomicUsize,
    budget: usize,
    halted: &'a Halted,
    /// The best feasible-or-least-violating point seen: (violation, f, x, values).
    best: &'a Mutex<Option<Best>>,
    tolerance: f64,
}

impl<O: Nlp> Merit<'_, O> {
    /// The values at the projection `xp` of a point, or `None` (counted) where
    /// they cannot be had: halted, or a failed evaluation.
    fn values(&self, xp: &[f64]) -> Option<Values> {
        if self.halted.get().is_some() {
            return None;
        }
        if self.problem.cancelled() {
            self.halted.set(Halt::Cancelled);
            return None;
        }
        if self.evaluations.fetch_add(1, Ordering::SeqCst) >= self.budget {
            // The refused evaluation is counted, never made.
            self.halted.set(Halt::Budget);
            return None;
        }
        match self.problem.evaluate(xp) {
            Ok(v) if v.is_finite() => Some(v),
            _ if self.problem.cancelled() => {
                self.halted.set(Halt::Cancelled);
                None
            }
            _ => {
                self.failed.fetch_add(1, Ordering::SeqCst);
                None
            }
        }
    }

    /// Remember `xp` with values `v` if it is the best point so far: feasible
    /// ones by f, else the least violation.
    fn remember(&self, xp: &[f64], v: Values) {
        let viol = v.max_violation();
        let key = if viol <= self.tolerance { 0.0 } else { viol };
        let mut b = self.best.lock().expect("best");
        let better = match &*b {
            None => true,
            Some((bv, bf, _, _)) => key < *bv || (key == *bv && v.f < *bf),
        };
        if better {
            *b = Some((key, v.f, xp.to_vec(), v));
        }
    }
}

impl<O: Nlp> CostFunction for Merit<'_, O> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let xp = project(x, &self.lower, &self.upper);
        let Some(v) = self.values(&xp) else {
            return Ok(FAILED_COST);
        };
        let out: f64 = x.iter().zip(&xp).map(|(a, b)| (a - b) * (a - b)).sum();
        let mut l = v.f;
        for (h, nu) in v.eq.iter().zip(&self.nu) {
            l += nu * h + 0.5 * self.rho * h * h;
        }
        for (c, lam) in v.ineq.iter().zip(&self.lambda) {
            let t = (lam + self.rho * c).max(0.0);
            l += (t * t - lam * lam) / (2.0 * self.rho);
        }
        self.remember(&xp, v);
        // `min` also takes a NaN (an overflowing penalty) to MAX_MERIT.
        Ok((l + 1e3 * (1.0 + l.abs()) * out).min(MAX_MERIT))
    }
}

/// The augmented-Lagrangian method as an argmin [`Solver`]: one outer iteration
/// (an inner Nelder-Mead or swarm run, then the multiplier update) per
/// `next_iter`, its whole state serialisable, so argmin's checkpoints and
/// observers serve it as they serve the SQP.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AugLag {
    /// Settings.
    pub settings: AugLagSettings,
    x: Vec<f64>,
    lambda: Vec<f64>,
    nu: Vec<f64>,
    rho: f64,
    last_violation: f64,
    last_f: f64,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Evaluations that failed so far (each cost [`FAILED_COST`]).
    pub failed: usize,
    best: Option<Best>,
    stop: Option<String>,
    converged: bool,
    outer: u64,
}

impl AugLag {
    /// A solver with `settings`.
    pub fn new(settings: AugLagSettings) -> Self {
        Self {
            settings,
            x: Vec::new(),
            lambda: Vec::new(),
            nu: Vec::new(),
            rho: settings.penalty,
            last_violation: f64::INFINITY,
            last_f: f64::NAN,
            evaluations: 0,
            failed: 0,
            best: None,
            stop: None,
            converged: false,
            outer: 0,
        }
    }

    /// After an inner run whose point has the values `v`: the multipliers,
    /// lambda_i = max(0, lambda_i + rho c_i), nu_j = nu_j + rho h_j (Nocedal &
    /// Wright, sections 17.3-17.4); converged when the violation is
    /// within the tolerance and f moved by at most `objective_tolerance` max(1,
    /// |f|); rho tenfold when the violation did not fall to a quarter; stopped
    /// when the budget is spent. Returns the violation.
    fn update(&mut self, v: &Values) -> f64 {
        let settings = self.settings;
        for (lam, c) in self.lambda.iter_mut().zip(&v.ineq) {
            *lam = (*lam + self.rho * c).max(0.0);
        }
        for (m, h) in self.nu.iter_mut().zip(&v.eq) {
            *m += self.rho * h;
        }
        let viol = v.max_violation();
        let settled = self.last_f.is_finite()
            && (v.f - self.last_f).abs() <= settings.objective_tolerance * v.f.abs().max(1.0);
        if viol <= settings.feasibility_tolerance && settled {
            self.converged = true;
        }
        if viol > 0.25 * self.last_violation {
            self.rho *= 10.0;
        }
        self.last_violation = viol;
        self.last_f = v.f;
        if self.evaluations >= settings.max_evaluations {
            self.stop = Some(BUDGET_SPENT.to_string());
        }
        viol
    }
}

impl<O: Nlp> Solver<O, SqpState> for AugLag {
    fn name(&self) -> &str {
        "augmented Lagrangian (argmin Nelder-Mead or particle swarm inside)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: SqpState,
    ) -> Result<(SqpState, Option<KV>), Error> {
        if !self.x.is_empty() {
            return Ok((state, None)); // resumed
        }
        let x0 = state
            .take_param()
            .ok_or_else(|| Error::msg("no starting point"))?;
        let (x, m_i, m_e, n) = problem.problem("auglag_init", |p| {
            let (lower, upper) = p.bounds();
            if x0.len() != p.dim() {
                return Err(Error::msg(format!(
                    "start has {} values, the problem {}",
                    x0.len(),
                    p.dim()
                )));
            }
            if let Inner::ParticleSwarm { .. } = self.settings.inner {
                if lower.iter().chain(&upper).any(|b| !b.is_finite()) {
                    return Err(Error::msg(
                        "particle swarm needs finite bounds on every variable",
                    ));
                }
            }
            Ok((project(&x0, &lower, &upper), p.n_ineq(), p.n_eq(), p.dim()))
        })?;
        let _ = n;
        self.lambda = vec![0.0; m_i];
        self.nu = vec![0.0; m_e];
        self.x = x.clone();
        Ok((state.param(x), None))
    }

    /// One outer iteration: an inner run on the augmented Lagrangian
    /// ([`inner_run`]), the values at its point, and the multiplier and penalty
    /// update ([`AugLag::update`]).
    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: SqpState,
    ) -> Result<(SqpState, Option<KV>), Error> {
        self.outer += 1;
        let settings = self.settings;
        let evaluations = AtomicUsize::new(self.evaluations);
        let failed = AtomicUsize::new(self.failed);
        let halted = Halted::default();
        let best = Mutex::new(self.best.clone());
        let inner = problem.problem("auglag_iteration", |p| {
            let (lower, upper) = p.bounds();
            let merit = Merit {
                problem: p,
                lower,
                upper,
                lambda: self.lambda.clone(),
                nu: self.nu.clone(),
                rho: self.rho,
                evaluations: &evaluations,
                failed: &failed,
                budget: settings.max_evaluations,
                halted: &halted,
                best: &best,
                tolerance: settings.feasibility_tolerance,
            };
            let next = match inner_run(merit, &settings, &self.x, self.outer)? {
                Ok(next) => next,
                Err(why) => return Ok(Err(why)),
            };
            // Its values again, within the budget like every other evaluation
            // (the refused one counted, never made).
            if evaluations.fetch_add(1, Ordering::SeqCst) >= settings.max_evaluations {
                return Ok(Err(Halt::Budget));
            }
            // The inner run's best point fails only where none of its points
            // evaluated (each failed one costs more than any that evaluated).
            Ok(match p.evaluate(&next) {
                Ok(v) if v.is_finite() => Ok((next, v)),
                _ if p.cancelled() => Err(Halt::Cancelled),
                _ => {
                    failed.fetch_add(1, Ordering::SeqCst);
                    Err(Halt::NoneEvaluated)
                }
            })
        })?;
        self.evaluations = evaluations.load(Ordering::SeqCst);
        self.failed = failed.load(Ordering::SeqCst);
        self.best = best.into_inner().expect("best");
        let (x, v) = match inner {
            Ok(next) => next,
            Err(why) => {
                self.stop = Some(why.reason(self.failed));
                return Ok((state, None));
            }
        };
        let viol = self.update(&v);
        self.x = x.clone();
        let kv =
            argmin::kv!("f" => v.f; "violation" => viol; "evaluations" => self.evaluations as u64;);
        Ok((state.param(x).cost(v.f), Some(kv)))
    }

    fn terminate(&mut self, _state: &SqpState) -> TerminationStatus {
        if self.converged {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else if let Some(s) = &self.stop {
            TerminationStatus::Terminated(TerminationReason::SolverExit(s.clone()))
        } else {
            TerminationStatus::NotTerminated
        }
    }
}

/// Minimise `problem` from `x0` without derivatives.
pub fn minimise<O: Nlp>(
    problem: O,
    x0: Vec<f64>,
    settings: AugLagSettings,
) -> Result<Outcome, Error> {
    minimise_with(problem, x0, settings, None)
}

/// As [`minimise`], checkpointed to (and resumed from) `checkpoint` when given.
pub fn minimise_with<O: Nlp>(
    problem: O,
    x0: Vec<f64>,
    settings: AugLagSettings,
    checkpoint: Option<crate::checkpoint::StoredCheckpoint>,
) -> Result<Outcome, Error> {
    let mut ex = Executor::new(problem, AugLag::new(settings))
        .configure(|s| s.param(x0).max_iters(settings.outer_iterations as u64));
    if let Some(c) = checkpoint {
        ex = ex.checkpointing(c);
    }
    let res = ex.run()?;
    let solver = &res.solver;
    let (_, _, xb, vb) = solver.best.clone().ok_or_else(|| {
        Error::msg(format!(
            "no point could be evaluated: {} of {} evaluations failed",
            solver.failed, solver.evaluations
        ))
    })?;
    let viol = vb.max_violation();
    let termination = if solver.converged {
        "converged".to_string()
    } else {
        res.state()
            .get_termination_reason()
            .map_or_else(|| "running".to_string(), |r| r.text().to_string())
    };
    Ok(Outcome {
        x: xb,
        converged: solver.converged,
        max_violation: viol,
        feasible: viol <= settings.feasibility_tolerance.max(1e-6),
        kkt_residual: None,
        evaluations: solver.evaluations,
        iterations: res.state().get_iter(),
        termination,
        history: Vec::new(),
        values: vb,
    })
}
