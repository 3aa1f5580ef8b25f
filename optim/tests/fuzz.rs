//! Optimisation requests fuzzed (proptest, a fixed number of cases): random
//! variables and bounds (out of range, reversed, huge), methods, budgets from 0
//! to the largest, fronts, constraints, and solver settings that make most
//! designs fail (one cycle: never periodic). No request panics: it is refused
//! naming a field, or it runs to a result whose best design and front are valid
//! evaluations, or it fails saying why. `PROPTEST_CASES` runs more.

use proptest::prelude::*;
use ringpack::report::SummaryField;
use ringpack::request::{DesignField, SolverInput};
use ringpack_optim::ring::{check, optimise, Bounds, Constraint, Method, OptimisationRequest};
use ringpack_optim::ring::{ParetoRequest, Status};
use std::collections::BTreeMap;

/// A bound: none (the default), in the design's range, or far outside it.
fn bound() -> impl Strategy<Value = Option<f64>> + Clone {
    prop_oneof![
        Just(None),
        (0.0f64..30.0).prop_map(Some),
        prop::sample::select(vec![-1e308, -1.0, 0.0, 1e-300, 5000.0, 5001.0, 1e308]).prop_map(Some),
    ]
}

/// A variable's bounds from `bound`.
fn variables(
    bound: impl Strategy<Value = Option<f64>> + Clone,
    most: usize,
) -> impl Strategy<Value = BTreeMap<DesignField, Bounds>> {
    prop::collection::btree_map(
        prop::sample::select(DesignField::ALL.to_vec()),
        (bound.clone(), bound).prop_map(|(min, max)| Bounds { min, max }),
        0..=most,
    )
}

/// A bound that the design ranges allow for most fields (the defaults, or
/// near them), so that most requests run.
fn near_default() -> impl Strategy<Value = Option<f64>> + Clone {
    prop_oneof![Just(None), (0.6f64..20.0).prop_map(Some)]
}

fn method() -> impl Strategy<Value = Option<Method>> {
    prop::sample::select(vec![
        None,
        Some(Method::Sqp),
        Some(Method::NelderMead),
        Some(Method::ParticleSwarm),
        Some(Method::Nsga2),
    ])
}

fn field() -> impl Strategy<Value = SummaryField> {
    prop::sample::select(vec![
        SummaryField::FmepKpa,
        SummaryField::TotalLossPowerW,
        SummaryField::MinFilmUm,
        SummaryField::BlowbyLPerMin,
        SummaryField::GasLeakagePowerW,
    ])
}

fn constraints() -> impl Strategy<Value = Vec<Constraint>> {
    let limit = prop_oneof![Just(None), (-10.0f64..10.0).prop_map(Some)];
    prop::collection::vec(
        (field(), limit.clone(), limit).prop_map(|(field, min, max)| Constraint {
            field,
            min,
            max,
        }),
        0..=2,
    )
}

fn pareto(points: impl Strategy<Value = usize>) -> impl Strategy<Value = Option<ParetoRequest>> {
    prop_oneof![
        Just(None),
        (field(), field(), points).prop_map(|(a, b, points)| Some(ParetoRequest {
            objectives: [a, b],
            points,
            reference: None,
        })),
    ]
}

/// A request of `variables` with a budget from `budget` and fronts of `points`;
/// one cycle at most where `short` (every evaluation not valid).
fn request(
    variables: impl Strategy<Value = BTreeMap<DesignField, Bounds>>,
    budget: impl Strategy<Value = usize>,
    points: impl Strategy<Value = usize>,
) -> impl Strategy<Value = OptimisationRequest> {
    (
        variables,
        method(),
        budget,
        constraints(),
        pareto(points),
        any::<u64>(),
        any::<bool>(),
    )
        .prop_map(
            |(variables, method, budget, constraints, pareto, seed, short)| OptimisationRequest {
                preset: None,
                operating: None,
                operating_points: None,
                design: None,
                // Short runs: the fewest cycles a request may ask for.
                solver: short.then(|| SolverInput {
                    max_cycles: Some(ringpack::request::range::MAX_CYCLES.min as _),
                    ..SolverInput::default()
                }),
                variables,
                objective: None,
                constraints,
                pareto,
                method,
                max_evaluations: Some(budget),
                seed: Some(seed),
            },
        )
}

/// `req` made to pass the checks that do not concern the bounds: a variable
/// at least, a method that goes with its front or its lack of one, a limit on
/// each constraint.
fn consistent(mut req: OptimisationRequest) -> OptimisationRequest {
    if req.variables.is_empty() {
        req.variables
            .insert(DesignField::TensionN, Bounds::default());
    }
    req.method = match (req.method, &req.pareto) {
        (Some(Method::NelderMead | Method::ParticleSwarm), Some(_)) => Some(Method::Nsga2),
        (Some(Method::Nsga2), None) => Some(Method::ParticleSwarm),
        (m, _) => m,
    };
    for c in &mut req.constraints {
        if c.min.is_none() && c.max.is_none() {
            c.max = Some(1.0);
        }
    }
    req
}

/// What a run gives: a result whose designs are valid evaluations, or an error
/// that says what failed.
fn assert_sound(req: &OptimisationRequest) {
    match optimise(req, |_, _| {}) {
        Ok(r) => {
            assert!(r.failed_evaluations <= r.evaluations, "{r:?}");
            // The budget holds, whatever the method.
            assert!(r.evaluations <= req.budget(), "{r:?}");
            // The figures the run used are finite at every design it reports.
            let mut used: Vec<SummaryField> = req.constraints.iter().map(|c| c.field).collect();
            match &req.pareto {
                Some(p) => used.extend(p.objectives),
                None => used.push(req.objective()),
            }
            for d in r.best.iter().chain(&r.pareto) {
                assert!(d.max_violation.is_finite(), "{d:?}");
                for (s, f) in d
                    .summary
                    .iter()
                    .flat_map(|s| used.iter().map(move |f| (s, *f)))
                {
                    assert!(s.get(f).is_some_and(f64::is_finite), "{f}: {s:?}");
                }
            }
            if let Status::Front(n) = r.status {
                assert_eq!(n, r.pareto.len());
            }
        }
        Err(e) => assert!(!e.message.is_empty()),
    }
}

/// `n` cases, or `PROPTEST_CASES` of them (a longer run: `PROPTEST_CASES=500`).
fn cases(n: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), failure_persistence: None, ..ProptestConfig::default() })]

    /// Any request is checked without a panic, and one refused names a field.
    #[test]
    fn any_request_is_checked_without_a_panic(
        req in request(
            variables(bound(), 3),
            prop_oneof![0usize..=20, Just(100_000), Just(100_001), Just(usize::MAX)],
            0usize..=60,
        )
    ) {
        if let Err(e) = check(&req) {
            prop_assert!(!e.field.is_empty(), "{e:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(10), failure_persistence: None, ..ProptestConfig::default() })]

    /// A request that passes its checks runs (within a small budget) to a
    /// sound result or a clear failure.
    #[test]
    fn a_checked_request_runs_without_a_panic(
        req in request(variables(near_default(), 2), 10usize..=14, 2usize..=3)
            .prop_map(consistent)
    ) {
        match check(&req) {
            Ok(_) => assert_sound(&req),
            // Only a bound can be refused here, naming itself, or a budget below
            // the method's first step (a front's several runs, NSGA-II's
            // populations).
            Err(e) => prop_assert!(
                e.field.starts_with("variables.") || e.field == "max_evaluations",
                "{e:?}"
            ),
        }
    }
}
