//! Two-objective fronts of the ring problem: the epsilon-constraint sweep of
//! SQP runs, and NSGA-II (heuropt) over the scaled design box.

use super::problem::{Epsilon, RingProblem};
use super::request::ParetoRequest;
use super::result::{hypervolume, DesignResult, OptimisationResult, Status};
use super::SqpRuns;
use crate::nlp::Nlp;
use ringpack::report::SummaryField;
use ringpack::request::InputError;

/// The points of a front: both objectives' weighted means, and the design.
type FrontPoint = (f64, f64, DesignResult);

/// The result of a front of `front` (sorted by the first objective), in `problem`
/// after `iterations`.
fn front_result(
    problem: &RingProblem,
    p: &ParetoRequest,
    front: Vec<FrontPoint>,
    history: Vec<crate::sqp::HistoryEntry>,
    iterations: u64,
) -> OptimisationResult {
    let points: Vec<(f64, f64)> = front.iter().map(|f| (f.0, f.1)).collect();
    OptimisationResult {
        status: Status::Front(front.len()),
        best: front.first().map(|f| f.2.clone()),
        pareto: front.into_iter().map(|f| f.2).collect(),
        history,
        evaluations: problem.solved(),
        failed_evaluations: problem.failed(),
        iterations,
        kkt_residual: None,
        bounds: problem.variable_bounds(),
        hypervolume: Some(hypervolume(&points, p.reference)),
    }
}

/// The epsilon-constraint sweep: the ends (each objective alone), then the first
/// objective with the second held below levels between them, each run from the
/// last one's optimum; the feasible non-dominated designs of all of them.
pub(super) fn epsilon_front(
    problem: &mut RingProblem,
    p: &ParetoRequest,
    x0: Vec<f64>,
    budget: usize,
    runs: &SqpRuns,
) -> Result<OptimisationResult, InputError> {
    // Each run within its share; the request's check (`least_budget`) makes
    // the share hold a run's start.
    let per = budget / (p.points + 1);
    let [a, b] = p.objectives;
    let mut history = Vec::new();
    let mut iterations = 0;
    problem.objective = b;
    let end_b = runs.run(problem, x0.clone(), per, format!("minimise {b}"))?;
    problem.objective = a;
    let end_a = runs.run(problem, x0, per, format!("minimise {a}"))?;
    iterations += end_a.iterations + end_b.iterations;
    history.extend(end_b.history.iter().copied());
    history.extend(end_a.history.iter().copied());
    let (Some(b_lo), Some(b_hi)) = (problem.mean_at(&end_b.x, b), problem.mean_at(&end_a.x, b))
    else {
        // The sweep's levels lie between them: none without both.
        return Err(super::failed(format!(
            "{b} cannot be evaluated at the optimum of {a} or of {b} alone: the sweep has no \
             levels"
        )));
    };
    let mut sols = vec![end_a.x.clone()];
    let mut start = end_a.x;
    let scale = (b_hi - b_lo).abs().max(1e-12);
    for k in 1..p.points {
        // The last level sits just above the second objective's minimum: the
        // first objective at (nearly) the least of the second.
        let t = (k as f64 / (p.points - 1) as f64).min(1.0 - 1e-3);
        let level = b_hi - (b_hi - b_lo) * t;
        problem.epsilon = Some(Epsilon {
            field: b,
            level,
            scale,
        });
        let label = format!("{a} with {b} <= {level:.4}");
        let out = runs.run(problem, start, per, label)?;
        iterations += out.iterations;
        history.extend(out.history.iter().copied());
        start = out.x.clone();
        sols.push(out.x);
    }
    problem.epsilon = None;
    runs.cleanup();
    sols.push(end_b.x);
    let front = non_dominated(problem, &sols, [a, b]);
    Ok(front_result(problem, p, front, history, iterations))
}

/// The feasible designs among `sols` that no other of them dominates in
/// `objectives`, by the first objective, repeats dropped.
fn non_dominated(
    problem: &RingProblem,
    sols: &[Vec<f64>],
    [a, b]: [SummaryField; 2],
) -> Vec<FrontPoint> {
    let mut front: Vec<FrontPoint> = sols
        .iter()
        .filter_map(|u| {
            Some((
                problem.mean_at(u, a)?,
                problem.mean_at(u, b)?,
                problem.design_result(u)?,
            ))
        })
        .filter(|(_, _, d)| d.feasible)
        .collect();
    let all = front.clone();
    front.retain(|(fa, fb, _)| {
        !all.iter()
            .any(|(ga, gb, _)| (ga <= fa && gb <= fb) && (ga < fa || gb < fb))
    });
    front.sort_by(|x, y| x.0.total_cmp(&y.0));
    front.dedup_by(|x, y| x.0 == y.0 && x.1 == y.1);
    front
}

/// The two-objective ring problem for heuropt: objectives the weighted means,
/// constraint violation the largest scaled one (infinite where the ring cannot be
/// evaluated).
struct TwoObjectives<'a> {
    problem: &'a RingProblem,
    objectives: [SummaryField; 2],
}

impl heuropt::core::problem::Problem for TwoObjectives<'_> {
    type Decision = Vec<f64>;
    fn objectives(&self) -> heuropt::core::objective::ObjectiveSpace {
        use heuropt::core::objective::{Objective, ObjectiveSpace};
        ObjectiveSpace::new(vec![
            Objective::minimize(self.objectives[0].name()),
            Objective::minimize(self.objectives[1].name()),
        ])
    }
    fn evaluate(&self, u: &Vec<f64>) -> heuropt::core::evaluation::Evaluation {
        use heuropt::core::evaluation::Evaluation;
        match self.problem.run(u) {
            Ok((v, s)) => {
                let [a, b] = self
                    .objectives
                    .map(|o| self.problem.mean(&s, o).unwrap_or(f64::INFINITY));
                Evaluation::constrained(vec![a, b], v.max_violation())
            }
            Err(_) => Evaluation::constrained(vec![f64::INFINITY, f64::INFINITY], f64::INFINITY),
        }
    }
}

/// Individuals of NSGA-II's population.
const POPULATION: usize = 20;

/// The least budget of an NSGA-II front: the first population and one
/// generation.
pub(super) fn nsga2_least_budget() -> usize {
    2 * POPULATION
}

/// A front by NSGA-II: a population of [`POPULATION`] over the budget, seeded.
pub(super) fn nsga2_front(
    problem: &RingProblem,
    p: &ParetoRequest,
    budget: usize,
    seed: u64,
) -> OptimisationResult {
    use heuropt::prelude::*;
    let n = problem.dim();
    // The first population, then a population per generation: within the
    // budget (at least two, `nsga2_least_budget`).
    let generations = (budget / POPULATION).saturating_sub(1).max(1);
    let box01 = vec![(0.0f64, 1.0f64); n];
    let mut opt = Nsga2::new(
        Nsga2Config {
            population_size: POPULATION,
            generations,
            seed,
        },
        RealBounds::new(box01.clone()),
        CompositeVariation {
            crossover: SimulatedBinaryCrossover::new(box01.clone(), 15.0, 0.5),
            mutation: PolynomialMutation::new(box01, 20.0, 1.0 / n as f64),
        },
    );
    let mo = TwoObjectives {
        problem,
        objectives: p.objectives,
    };
    let r = opt.run(&mo);
    let mut front: Vec<FrontPoint> = r
        .pareto_front
        .iter()
        .filter(|c| c.evaluation.is_feasible())
        .filter_map(|c| {
            let o = &c.evaluation.objectives;
            Some((o[0], o[1], problem.design_result(&c.decision)?))
        })
        .collect();
    front.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    front.dedup_by(|x, y| x.0 == y.0 && x.1 == y.1);
    front_result(problem, p, front, vec![], generations as u64)
}
