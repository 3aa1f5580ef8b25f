//! Work that follows its caller, and numbers that say what they are (issue 15):
//! the march stops within a step when its budget's flag is set or its work done
//! passes the limit, a budget that does not stop it changes nothing, the work
//! counted is what the solve did (not what the estimate assumed), and a response
//! names every figure that is not a finite number and is then not valid.
//!
//! `cargo test --release --test work_budget -- --ignored --nocapture` prints the
//! estimate against the work done of the issue's cases (docs/reliability.md §3).

mod common;

use ringpack::cycle::{self, Budget, Cycle, Periodicity, Stop};
use ringpack::report::{evaluate_with, EvalError};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The issue's reproducer: a ring far too thin for its tension; every step fails.
const FAILING: &str = r#"{"design":{"axial_height_mm":0.3,"tension_n":5000}}"#;

fn case_of(body: &str) -> ringpack::model::Case {
    ringpack::request::resolve(&common::request(body))
        .unwrap()
        .case
}

/// The estimate of `body` and the work its evaluation did (unlimited budget).
fn estimate_and_work(body: &str) -> (f64, f64, ringpack::EvalResponse) {
    let q = common::request(body);
    let r = ringpack::request::resolve(&q).unwrap();
    let estimate = ringpack::report::work_estimate(&q, &r);
    let budget = Budget::unlimited();
    let (resp, _) = evaluate_with(&q, &budget, None).unwrap();
    (estimate, budget.done(), resp)
}

#[test]
fn a_flag_set_between_steps_stops_the_march_after_one_more_step() {
    let case = case_of("{}");
    let flag = Arc::new(AtomicBool::new(false));
    let budget = Budget::unlimited().with_cancel(flag.clone());
    let mut stepper = Cycle::with_budget(&case, &budget);
    let mut state = stepper.cold_state();
    for _ in 0..10 {
        stepper.step(&mut state);
    }
    assert_eq!(stepper.stopped(), None);
    flag.store(true, Ordering::Relaxed);
    assert_eq!(stepper.stopped(), Some(Stop::Cancelled));
    // The cycle in progress ends after the step it is in, not at its end.
    assert_eq!(stepper.cycle(&mut state), Periodicity::Open);
    assert_eq!(state.node(), 11);
    // A whole run told to stop stops, with no result.
    assert_eq!(
        cycle::run_within(&case, None, &budget),
        Err(Stop::Cancelled)
    );
    // An evaluation told to stop does not start: no response, only why.
    let work = budget.done();
    let stopped = evaluate_with(&common::request("{}"), &budget, None).map(|_| ());
    assert_eq!(stopped, Err(EvalError::Cancelled));
    assert_eq!(budget.done(), work);
}

#[test]
fn a_budget_that_does_not_stop_the_run_changes_nothing() {
    for body in ["{}", r#"{"preset":"diesel-95x117"}"#] {
        let case = case_of(body);
        let budget = Budget::new(1e12);
        let within = cycle::run_within(&case, None, &budget).unwrap();
        assert_eq!(within, cycle::run(&case), "{body}");
        assert!(budget.done() > 0.0);
        // Warm starts too.
        let start = within.state.clone().unwrap();
        let warm = cycle::run_within(&case, Some(&start), &Budget::new(1e12)).unwrap();
        assert_eq!(warm, cycle::run_from(&case, &start), "{body}");
    }
}

#[test]
fn the_work_done_is_counted_the_same_whatever_the_thread_count() {
    let work = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| estimate_and_work(r#"{"solver":{"fidelity":"2d","max_cycles":2}}"#).1)
    };
    assert_eq!(work(1), work(2));
}

#[test]
fn a_solve_that_converges_does_less_work_than_its_estimate() {
    for body in [
        "{}",
        r#"{"preset":"diesel-95x117"}"#,
        r#"{"preset":"wolff-marine-2s"}"#,
    ] {
        let (estimate, done, resp) = estimate_and_work(body);
        assert!(resp.diagnostics.valid, "{body}");
        assert!(
            done > 0.0 && done < estimate,
            "{body}: {done:e} done, {estimate:e} estimated"
        );
    }
}

#[test]
fn a_solve_that_fails_is_stopped_once_its_work_passes_the_limit() {
    // The issue: an estimate of 6 % of the limit held the only worker for 30.8 s.
    let (estimate, done, resp) = estimate_and_work(FAILING);
    assert!(!resp.diagnostics.valid);
    assert!(
        done > 1.4 * estimate,
        "{done:e} done, {estimate:e} estimated"
    );
    // A limit the estimate passes, but the work does not: stopped, the error
    // naming the solver settings, the work done and the limit.
    println!("{done:e} done, {estimate:e} estimated");
    let limit = 0.5 * (estimate + done);
    assert!(estimate < limit && limit < done);
    let budget = Budget::new(limit);
    match evaluate_with(&common::request(FAILING), &budget, None) {
        Err(EvalError::Input(e)) => {
            assert_eq!(e.field, "solver");
            assert!(e.allowed.contains(&format!("{limit:.3e}")), "{e:?}");
            assert!(e.message.contains("max_work"), "{e:?}");
            // The work done, to the three figures the error gives.
            let v: f64 = e.value.unwrap().parse().unwrap();
            assert!((v / budget.done() - 1.0).abs() < 1e-3, "{v}");
        }
        other => panic!("{other:?}"),
    }
    // Within a step of the limit: the work done when it stopped is the limit
    // plus at most one step's worth (eight coupling passes of a failed step).
    assert!(budget.done() > limit, "{:e}", budget.done());
    assert!(
        budget.done() < limit + 0.05 * estimate,
        "{:e}",
        budget.done()
    );
}

#[test]
fn a_figure_that_is_not_a_number_is_named_and_the_response_is_not_valid() {
    let (_, _, resp) = estimate_and_work(FAILING);
    let d = &resp.diagnostics;
    assert!(!d.valid && !d.converged);
    for name in &d.non_finite {
        let field = name.strip_prefix("summary.").unwrap();
        let f = ringpack::report::SummaryField::ALL
            .iter()
            .find(|f| f.name() == field)
            .unwrap();
        assert!(!resp.summary.get(*f).unwrap().is_finite(), "{name}");
    }
    // And every summary figure that is not finite is named.
    for f in ringpack::report::SummaryField::ALL {
        if resp.summary.get(*f).is_some_and(|v| !v.is_finite()) {
            assert!(d.non_finite.contains(&format!("summary.{f}")), "{f}");
        }
    }
    // A valid response has none.
    let (_, _, ok) = estimate_and_work("{}");
    assert!(ok.diagnostics.valid && ok.diagnostics.non_finite.is_empty());
}

#[test]
fn one_cycle_is_refused_as_it_can_never_converge() {
    let q = common::request(r#"{"solver":{"max_cycles":1}}"#);
    let e = ringpack::request::resolve(&q).unwrap_err();
    assert_eq!(e.field, "solver.max_cycles");
    assert!(e.allowed.contains('2'), "{e:?}");
    // Two can: the second cycle is compared with the first (here from the
    // periodic state of the same design, whose first two cycles repeat).
    let start = cycle::run(&case_of("{}")).state.unwrap();
    let two = cycle::run_from(&case_of(r#"{"solver":{"max_cycles":2}}"#), &start);
    assert_eq!(two.diagnostics.orbit_cycles, 1);
    assert_eq!(two.diagnostics.cycles, 2);
    assert!(two.diagnostics.valid);
}

/// The issue's figures: the estimate against the work done.
#[test]
#[ignore]
fn print_the_estimate_against_the_work_done() {
    println!(
        "| request | estimate | work done | done / estimate | wall [s] | us / unit done | valid |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for body in [
        "{}",
        r#"{"preset":"diesel-95x117"}"#,
        r#"{"preset":"wolff-marine-2s"}"#,
        FAILING,
        r#"{"design":{"axial_height_mm":0.3,"tension_n":5000},"solver":{"axial_nodes":201}}"#,
        r#"{"design":{"tension_n":200}}"#,
        r#"{"design":{"tension_n":1000,"axial_height_mm":0.5}}"#,
    ] {
        let t0 = std::time::Instant::now();
        let (estimate, done, resp) = estimate_and_work(body);
        let wall = t0.elapsed().as_secs_f64();
        println!(
            "| `{body}` | {estimate:.3e} | {done:.3e} | {:.2} | {wall:.2} | {:.2} | {} |",
            done / estimate,
            wall * 1e6 / done,
            resp.diagnostics.valid
        );
    }
}

#[test]
fn a_share_of_the_cycle_lies_in_zero_to_one_by_construction() {
    use ringpack::cycle::summary::time_share;
    use ringpack::cycle::{CrankGrid, StepRecord};
    let mut over = 0;
    for (speed, step) in [(2000.0, 1.0), (3000.0, 0.5), (1250.0, 0.25), (800.0, 0.05)] {
        let grid = CrankGrid::new(720.0, speed, step, 6.0 * step).unwrap();
        let lifted = StepRecord {
            ring_lift_m: 1e-6,
            ..Default::default()
        };
        let mut steps = vec![lifted; grid.len()];
        // Every step lifted: exactly 1, where the weights summed over the period
        // can pass 1 in the last bits (the issue's 1 + 1e-15).
        let naive: f64 = grid.weight_s.iter().sum::<f64>() / grid.period_s();
        over += usize::from(naive > 1.0);
        assert_eq!(time_share(&steps, &grid, |r| r.ring_lift_m > 0.0), 1.0);
        // All but one, and none: below 1, and exactly 0.
        steps[grid.len() / 2].ring_lift_m = 0.0;
        let most = time_share(&steps, &grid, |r| r.ring_lift_m > 0.0);
        assert!(most < 1.0 && most > 0.9, "{most}");
        assert_eq!(time_share(&steps, &grid, |r| r.ring_lift_m > 1.0), 0.0);
    }
    // (The reproducer: some grids do.)
    assert!(over > 0, "no grid sums its weights past the period");
}
