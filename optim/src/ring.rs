//! The ring design problem (issue 5): any of the design fields as variables, any
//! numeric summary field as the objective or a constraint, one operating point or
//! several with weights (a drive cycle), thermal butting as a constraint.
//!
//! * Variables are optimised scaled to [0, 1] over their bounds (default bounds
//!   from practice, [`default_bounds`]), so that the finite-difference steps and
//!   the quasi-Newton start fit every variable alike; their coordinates are in
//!   the order of the fields' names.
//! * Objective: the weighted mean over the operating points of a summary field.
//! * Constraints: `{field, min}` or `{field, max}`, applied at every operating
//!   point, each scaled by its limit (c = (v - max) / max(|max|, 1) <= 0).
//! * Thermal butting: the cold end gap must exceed the thermal closure of every
//!   operating point by [`BUTTING_MARGIN_MM`]: a linear constraint, and the
//!   variable's lower bound is raised to it so that no evaluation is asked for a
//!   ring that butts.
//! * Every evaluation goes through [`RingProblem::evaluate_point`], cached by its
//!   point (bit for bit), so no design is solved twice; the operating points of
//!   one design run one after another.
//!
//! The request ([`OptimisationRequest`]) is typed: the core's input types, the
//! variables keyed by [`DesignField`](ringpack::request::DesignField), the
//! objective and constraints naming
//! [`SummaryField`](ringpack::report::SummaryField)s. Its JSON text is parsed by
//! the callers (`ringpack-api`'s `wire`); errors name the field, the value and
//! what is allowed.
//!
//! * [`request`]: the request and its checks;
//! * [`problem`]: the problem, its evaluations and their cache;
//! * [`result`]: the result, its status, the hypervolume;
//! * `front`: the epsilon-constraint front and NSGA-II's.

mod front;
pub mod problem;
pub mod request;
pub mod result;

pub use problem::{build, default_bounds, Failure, RingProblem, BUTTING_MARGIN_MM};
pub use request::{Bounds, Constraint, Method, OperatingPoint, OptimisationRequest, ParetoRequest};
pub use result::{hypervolume, DesignResult, Hypervolume, OptimisationResult, Status};

use crate::auglag::{AugLagSettings, Inner};
use crate::checkpoint::{CheckpointStore, FileStore, StoredCheckpoint};
use crate::fd::{FdSettings, Scheme};
use crate::nlp::Nlp;
use crate::sqp::{minimise_observed, Outcome, SqpSettings, SqpState};
use argmin::core::checkpointing::CheckpointingFrequency;
use argmin::core::observers::Observe;
use ringpack::request::InputError;
use std::cell::RefCell;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// Largest scaled constraint violation of a feasible design (every optimiser's,
/// and [`DesignResult::feasible`]).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-6;

/// Iterations an SQP run may take (the evaluation budget stops it first).
const SQP_MAX_ITERATIONS: u64 = 10_000;

/// The SQP's settings for the ring: central differences with the solver's noise
/// (its periodicity and Newton tolerances leave about 1e-7 relative).
pub fn sqp_settings(max_evaluations: usize) -> SqpSettings {
    SqpSettings {
        fd: FdSettings {
            scheme: Scheme::Central,
            noise: 1e-7,
        },
        kkt_tolerance: 1e-4,
        feasibility_tolerance: FEASIBILITY_TOLERANCE,
        max_evaluations: Some(max_evaluations),
        ..SqpSettings::default()
    }
}

/// Check the whole request before anything runs (the run's settings, then the
/// problem and its start): the problem and its start, or the error naming the
/// field.
pub fn check(req: &OptimisationRequest) -> Result<(RingProblem, Vec<f64>), InputError> {
    req.validate()?;
    check_budget(req)?;
    build(req)
}

/// The least budget in which the request's method can finish one step, so that
/// no method is started where it would have to exceed `max_evaluations`: an SQP
/// run takes its start and the start's derivatives (1 + 2n evaluations, central
/// differences) and a front one such run per point and end; NSGA-II its first
/// population and one generation; the derivative-free methods their first
/// point.
fn least_budget(req: &OptimisationRequest) -> usize {
    let n = req.variables.len();
    let sqp_run = 1 + crate::fd::cost(n, &sqp_settings(0).fd);
    match (req.method(), &req.pareto) {
        (Method::Sqp, None) => sqp_run,
        (Method::Sqp, Some(p)) => (p.points + 1) * sqp_run,
        (Method::Nsga2, _) => front::nsga2_least_budget(),
        (Method::NelderMead | Method::ParticleSwarm, _) => 1,
    }
}

/// `max_evaluations` at least [`least_budget`].
fn check_budget(req: &OptimisationRequest) -> Result<(), InputError> {
    let (budget, least) = (req.budget(), least_budget(req));
    if budget >= least {
        return Ok(());
    }
    Err(InputError {
        field: "max_evaluations".into(),
        value: Some(budget.to_string()),
        allowed: format!(">= {least} for this method and these variables"),
        message: format!(
            "max_evaluations = {budget}: this method needs at least {least} evaluations \
             with {} variables before its first step",
            req.variables.len()
        ),
    })
}

/// Run the optimisation of `req`; `observer` sees every SQP iteration.
pub fn optimise(
    req: &OptimisationRequest,
    observer: impl FnMut(&str, &SqpState) + Send + 'static,
) -> Result<OptimisationResult, InputError> {
    optimise_resumable(req, observer, None, None)
}

/// Where [`optimise_resumable`] keeps its checkpoints: `KEY.0`, `KEY.1`, ... (one
/// per SQP or augmented-Lagrangian run) in `store`.
#[derive(Clone)]
pub struct Resume {
    /// The store.
    pub store: Arc<dyn CheckpointStore>,
    /// The key the run's checkpoints are named after.
    pub key: String,
}

impl Resume {
    /// Checkpoints in files beside `path` (`PATH.0`, `PATH.1`, ...).
    pub fn files(path: &std::path::Path) -> Self {
        let (store, key) = FileStore::of(path);
        Self {
            store: Arc::new(store),
            key,
        }
    }

    /// The checkpoint of run `run` of `problem` (which carries its ledger of
    /// designs solved).
    fn checkpoint(
        &self,
        run: usize,
        max_iterations: u64,
        problem: &RingProblem,
    ) -> StoredCheckpoint {
        StoredCheckpoint {
            store: self.store.clone(),
            key: format!("{}.{run}", self.key),
            frequency: CheckpointingFrequency::Always,
            max_iterations,
            ledger: Some(problem.ledger()),
        }
    }
}

/// The observer of every SQP iteration, shared by the runs of one optimisation.
type Sink = Arc<Mutex<dyn FnMut(&str, &SqpState) + Send>>;

/// The observer of one SQP run: the shared sink, told the run's label.
struct Progress {
    label: String,
    sink: Sink,
}

impl Observe<SqpState> for Progress {
    fn observe_iter(
        &mut self,
        state: &SqpState,
        _kv: &argmin::core::KV,
    ) -> Result<(), argmin::core::Error> {
        (self.sink.lock().expect("observer"))(&self.label, state);
        Ok(())
    }
}

fn failed(e: impl std::fmt::Display) -> InputError {
    InputError {
        field: String::new(),
        value: None,
        allowed: String::new(),
        message: format!("the optimisation failed: {e}"),
    }
}

/// The SQP runs of one optimisation, numbered in order: each checkpointed to
/// its own key of the store (when there is one), observed with its label.
struct SqpRuns<'a> {
    checkpoint: Option<&'a Resume>,
    sink: Sink,
    /// The checkpoints of the runs so far.
    files: RefCell<Vec<StoredCheckpoint>>,
    runs: std::cell::Cell<usize>,
}

impl<'a> SqpRuns<'a> {
    fn new(checkpoint: Option<&'a Resume>, sink: Sink) -> Self {
        Self {
            checkpoint,
            sink,
            files: RefCell::new(Vec::new()),
            runs: std::cell::Cell::new(0),
        }
    }

    /// One SQP run of `problem` from `x0` within `budget` evaluations, resumed
    /// from its checkpoint when the store holds it.
    fn run(
        &self,
        problem: &RingProblem,
        x0: Vec<f64>,
        budget: usize,
        label: String,
    ) -> Result<Outcome, InputError> {
        let k = self.runs.get();
        self.runs.set(k + 1);
        let ck = self.checkpoint.map(|r| {
            let c = r.checkpoint(k, SQP_MAX_ITERATIONS, problem);
            self.files.borrow_mut().push(c.clone());
            c
        });
        let observer: Box<dyn Observe<SqpState>> = Box::new(Progress {
            label,
            sink: self.sink.clone(),
        });
        minimise_observed(
            problem,
            x0,
            sqp_settings(budget),
            SQP_MAX_ITERATIONS,
            ck,
            Some(observer),
        )
        .map_err(failed)
    }

    /// Remove the runs' checkpoints (the optimisation completed).
    fn cleanup(&self) {
        for c in self.files.borrow().iter() {
            let _ = c.store.remove(&c.key);
        }
    }
}

/// The result of `problem` at its optimum `out` (one run, no front).
fn optimum(problem: &RingProblem, out: Outcome, kkt_residual: Option<f64>) -> OptimisationResult {
    OptimisationResult {
        status: Status::of(out.converged, &out.termination),
        best: problem.design_result(&out.x),
        pareto: vec![],
        history: out.history,
        evaluations: problem.solved(),
        failed_evaluations: problem.failed(),
        iterations: out.iterations,
        kkt_residual,
        bounds: problem.variable_bounds(),
        hypervolume: None,
    }
}

/// Nelder-Mead or the particle swarm (seeded) on the augmented Lagrangian,
/// checkpointed to run 0 of `checkpoint`.
fn derivative_free(
    problem: &RingProblem,
    x0: Vec<f64>,
    req: &OptimisationRequest,
    checkpoint: Option<&Resume>,
) -> Result<OptimisationResult, InputError> {
    let inner = match req.method() {
        Method::NelderMead => Inner::NelderMead { step: 0.1 },
        _ => Inner::ParticleSwarm {
            particles: (4 * problem.dim()).max(10),
            seed: req.seed.unwrap_or(0),
        },
    };
    let settings = AugLagSettings {
        inner,
        inner_iterations: 60,
        max_evaluations: req.budget(),
        feasibility_tolerance: FEASIBILITY_TOLERANCE,
        objective_tolerance: 1e-6,
        ..AugLagSettings::default()
    };
    let ck = checkpoint.map(|r| r.checkpoint(0, settings.outer_iterations as u64, problem));
    let done = ck.clone();
    let out = crate::auglag::minimise_with(problem, x0, settings, ck).map_err(failed)?;
    if let Some(c) = done {
        let _ = c.store.remove(&c.key);
    }
    Ok(optimum(problem, out, None))
}

/// As [`optimise`], the SQP and augmented-Lagrangian runs checkpointed after
/// every iteration to `checkpoint` and resumed from it when it holds them: a run
/// killed part way and started again with the same request and store ends with
/// the result of an uninterrupted run. The checkpoints are removed when the run
/// completes. (NSGA-II runs whole.) From the moment `cancel` is set, every
/// evaluation fails ([`Failure::Cancelled`]).
pub fn optimise_resumable(
    req: &OptimisationRequest,
    observer: impl FnMut(&str, &SqpState) + Send + 'static,
    checkpoint: Option<&Resume>,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<OptimisationResult, InputError> {
    let (mut problem, x0) = check(req)?;
    problem.cancel = cancel;
    let budget = req.budget();
    match (req.method(), &req.pareto) {
        (Method::NelderMead | Method::ParticleSwarm, None) => {
            derivative_free(&problem, x0, req, checkpoint)
        }
        (Method::Nsga2, Some(p)) => Ok(front::nsga2_front(
            &problem,
            p,
            budget,
            req.seed.unwrap_or(0),
        )),
        (Method::Sqp, pareto) => {
            let runs = SqpRuns::new(checkpoint, Arc::new(Mutex::new(observer)));
            match pareto {
                Some(p) => front::epsilon_front(&mut problem, p, x0, budget, &runs),
                None => {
                    let out = runs.run(&problem, x0, budget, "sqp".into())?;
                    runs.cleanup();
                    let kkt = out.kkt_residual;
                    Ok(optimum(&problem, out, kkt))
                }
            }
        }
        (Method::Nsga2, None) | (Method::NelderMead | Method::ParticleSwarm, Some(_)) => {
            Err(request::method_error(req.method()))
        }
    }
}
