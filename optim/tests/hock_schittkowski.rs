//! The SQP on Hock-Schittkowski problems (issue 5): |f - f*| <= 1e-6 max(1, |f*|)
//! and violation <= 1e-6 from the collection's starts, several of them
//! infeasible, with equality constraints among them.

use ringpack_optim::hs::problems;
use ringpack_optim::nlp::Counted;
use ringpack_optim::sqp::{minimise, SqpSettings};

#[test]
fn the_sqp_solves_the_hock_schittkowski_problems() {
    let mut failures = Vec::new();
    let mut report = String::new();
    for p in problems() {
        let out = minimise(p, p.x0.to_vec(), SqpSettings::default(), 200).unwrap();
        let err = (out.values.f - p.f_star).abs() / p.f_star.abs().max(1.0);
        report += &format!(
            "HS{:<3} f {:>14.9} f* {:>14.9} err {:.1e} viol {:.1e} kkt {:.1e} evals {:>4} its {:>3} {}\n",
            p.number, out.values.f, p.f_star, err, out.max_violation, out.kkt_residual.unwrap_or(f64::NAN), out.evaluations, out.iterations, out.termination
        );
        if !(err <= 1e-6 && out.max_violation <= 1e-6) {
            failures.push(p.number);
        }
    }
    eprintln!("{report}");
    assert!(failures.is_empty(), "failed: {failures:?}\n{report}");
    assert!(problems().len() >= 15);
}

#[test]
fn every_problem_reports_convergence() {
    for p in problems() {
        let out = minimise(p, p.x0.to_vec(), SqpSettings::default(), 200).unwrap();
        assert!(
            out.converged && out.feasible,
            "HS{}: {}",
            p.number,
            out.termination
        );
        assert!(out.evaluations > 0 && out.iterations > 0);
    }
}

#[test]
fn the_result_does_not_depend_on_the_thread_count() {
    let p = problems().into_iter().find(|p| p.number == 71).unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| minimise(p, p.x0.to_vec(), SqpSettings::default(), 200).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
}

#[test]
fn a_checkpointed_run_stopped_and_resumed_ends_where_an_uninterrupted_one_ends() {
    use argmin::core::checkpointing::CheckpointingFrequency;
    use ringpack_optim::checkpoint::StoredCheckpoint;
    use ringpack_optim::sqp::minimise_with;
    let p = problems().into_iter().find(|p| p.number == 43).unwrap();
    let whole = minimise(p, p.x0.to_vec(), SqpSettings::default(), 200).unwrap();
    let dir = std::env::temp_dir().join(format!("ringpack-sqp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hs43.ckpt");
    let _ = std::fs::remove_file(&path);
    let ck = |max: u64| StoredCheckpoint::file(&path, CheckpointingFrequency::Always, max);
    // Stopped after 3 iterations, its checkpoint left behind ...
    let part = minimise_with(p, p.x0.to_vec(), SqpSettings::default(), 3, Some(ck(3))).unwrap();
    assert_eq!(part.iterations, 3);
    assert!(!part.converged);
    // ... and resumed from it: the same end, bit for bit, the points before the
    // checkpoint not evaluated again.
    let counted = Counted::new(p);
    let resumed = minimise_with(
        &counted,
        p.x0.to_vec(),
        SqpSettings::default(),
        200,
        Some(ck(200)),
    )
    .unwrap();
    assert_eq!(resumed, whole);
    assert_eq!(counted.evaluations(), whole.evaluations - part.evaluations);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_checkpoint_in_an_older_format_is_not_resumed_and_the_run_starts_afresh() {
    use argmin::core::checkpointing::CheckpointingFrequency;
    use ringpack_optim::checkpoint::StoredCheckpoint;
    use ringpack_optim::sqp::minimise_with;
    let p = problems().into_iter().find(|p| p.number == 43).unwrap();
    let whole = minimise(p, p.x0.to_vec(), SqpSettings::default(), 200).unwrap();
    let dir = std::env::temp_dir().join(format!("ringpack-sqp-old-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hs43.ckpt");
    // What bincode 1 wrote: the settings first (the KKT tolerance's 8 bytes) ...
    let mut old = 1e-6f64.to_le_bytes().to_vec();
    old.extend_from_slice(&[0x2a; 300]);
    std::fs::write(&path, &old).unwrap();
    let ck = StoredCheckpoint::file(&path, CheckpointingFrequency::Always, 200);
    let counted = Counted::new(p);
    let run = minimise_with(
        &counted,
        p.x0.to_vec(),
        SqpSettings::default(),
        200,
        Some(ck),
    )
    .unwrap();
    // ... is no checkpoint: the run is the uninterrupted one from its start, and
    // its own checkpoint has replaced the old bytes.
    assert_eq!(run, whole);
    assert_eq!(counted.evaluations(), whole.evaluations);
    assert_ne!(std::fs::read(&path).unwrap(), old);
    std::fs::remove_dir_all(&dir).unwrap();
}
