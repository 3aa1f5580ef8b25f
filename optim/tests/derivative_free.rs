//! argmin's Nelder-Mead and particle swarm, constrained through the augmented
//! Lagrangian (issue 5), on Hock-Schittkowski problems.

use ringpack_optim::auglag::{minimise, AugLagSettings, Inner};
use ringpack_optim::hs::problems;
use ringpack_optim::nlp::{Counted, Nlp, Values};
use std::sync::atomic::{AtomicUsize, Ordering};

fn hs(n: u32) -> ringpack_optim::hs::Hs {
    problems().into_iter().find(|p| p.number == n).unwrap()
}

#[test]
fn nelder_mead_with_the_augmented_lagrangian() {
    // Inequalities (HS22), an equality and an inequality (HS14), bounds and both
    // kinds (HS71).
    for n in [14, 22, 71, 35] {
        let p = hs(n);
        let out = minimise(p, p.x0.to_vec(), AugLagSettings::default()).unwrap();
        let err = (out.values.f - p.f_star).abs() / p.f_star.abs().max(1.0);
        assert!(
            err < 1e-4,
            "HS{n}: f {} vs {} ({})",
            out.values.f,
            p.f_star,
            out.termination
        );
        assert!(
            out.max_violation < 1e-5,
            "HS{n}: violation {}",
            out.max_violation
        );
        assert!(out.evaluations <= AugLagSettings::default().max_evaluations + 1);
    }
}

#[test]
fn particle_swarm_with_the_augmented_lagrangian_and_its_seed() {
    // Bounds and inequalities: HS23 (five of them, start infeasible) and HS21.
    let settings = AugLagSettings {
        inner: Inner::ParticleSwarm {
            particles: 40,
            seed: 3,
        },
        inner_iterations: 200,
        max_evaluations: 60_000,
        ..AugLagSettings::default()
    };
    for n in [23, 21] {
        let p = hs(n);
        let out = minimise(p, p.x0.to_vec(), settings).unwrap();
        let err = (out.values.f - p.f_star).abs() / p.f_star.abs().max(1.0);
        assert!(
            err < 1e-3,
            "HS{n}: f {} vs {} ({})",
            out.values.f,
            p.f_star,
            out.termination
        );
        assert!(
            out.max_violation < 1e-6,
            "HS{n}: violation {}",
            out.max_violation
        );
        // The same seed, the same result.
        let again = minimise(p, p.x0.to_vec(), settings).unwrap();
        assert_eq!(out, again);
    }
    // Unbounded variables cannot be swarmed.
    assert!(minimise(hs(14), vec![2.0, 2.0], settings).is_err());
}

#[test]
fn a_derivative_free_run_resumes_from_its_checkpoint() {
    use argmin::core::checkpointing::CheckpointingFrequency;
    use ringpack_optim::auglag::minimise_with;
    use ringpack_optim::checkpoint::StoredCheckpoint;
    let p = hs(22);
    let settings = AugLagSettings::default();
    let whole = minimise(p, p.x0.to_vec(), settings).unwrap();
    let dir = std::env::temp_dir().join(format!("ringpack-al-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hs22.ckpt");
    let ck = |max: u64| StoredCheckpoint::file(&path, CheckpointingFrequency::Always, max);
    let part = minimise_with(
        p,
        p.x0.to_vec(),
        AugLagSettings {
            outer_iterations: 2,
            ..settings
        },
        Some(ck(2)),
    )
    .unwrap();
    assert_eq!(part.iterations, 2);
    let counted = Counted::new(p);
    let resumed = minimise_with(
        &counted,
        p.x0.to_vec(),
        settings,
        Some(ck(settings.outer_iterations as u64)),
    )
    .unwrap();
    assert_eq!(resumed, whole);
    // The points before the checkpoint are not evaluated again.
    assert_eq!(counted.evaluations(), whole.evaluations - part.evaluations);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_spent_budget_stops_the_run_with_its_best_point() {
    // Nelder-Mead on HS71 in 300 evaluations: the budget binds inside an inner
    // run.
    let p = hs(71);
    let settings = AugLagSettings {
        max_evaluations: 300,
        ..AugLagSettings::default()
    };
    let out = minimise(p, p.x0.to_vec(), settings).unwrap();
    assert_eq!(out.termination, "the evaluation budget is spent");
    assert!(!out.converged);
    // The refused evaluation is counted, never made.
    assert_eq!(out.evaluations, 301);
    assert!(out.values.f.is_finite() && out.x.iter().all(|x| (1.0..=5.0).contains(x)));
}

/// A problem whose evaluation fails in a region: min (x0 - 0.7)^2 + (x1 - 0.3)^2
/// with x0 + x1 <= 0.9 over [0, 1]^2 (optimum (0.65, 0.25), f 0.005); an error
/// where x0 < 0.45 (the model refuses the point), NaN where x1 > 0.75. Counts
/// its failed evaluations.
struct Patchy {
    failed: AtomicUsize,
}

impl Nlp for Patchy {
    fn dim(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; 2], vec![1.0; 2])
    }
    fn n_ineq(&self) -> usize {
        1
    }
    fn n_eq(&self) -> usize {
        0
    }
    fn evaluate(&self, x: &[f64]) -> Result<Values, String> {
        assert!(
            x.iter().all(|v| (0.0..=1.0).contains(v)),
            "evaluated out of the bounds at {x:?}"
        );
        if x[0] < 0.45 {
            self.failed.fetch_add(1, Ordering::SeqCst);
            return Err(format!("x0 = {} is refused", x[0]));
        }
        let f = if x[1] > 0.75 {
            self.failed.fetch_add(1, Ordering::SeqCst);
            f64::NAN
        } else {
            (x[0] - 0.7).powi(2) + (x[1] - 0.3).powi(2)
        };
        Ok(Values {
            f,
            ineq: vec![x[0] + x[1] - 0.9],
            eq: vec![],
        })
    }
}

fn patchy() -> Patchy {
    Patchy {
        failed: AtomicUsize::new(0),
    }
}

#[test]
fn failed_evaluations_are_penalised_never_the_optimum_and_never_a_panic() {
    // From the edge of both failing regions (Nelder-Mead's first simplex has a
    // failing vertex: argmin unwrapped its cost there) and by the swarm, whose
    // particles fill the box, failing regions included.
    let swarm = Inner::ParticleSwarm {
        particles: 20,
        seed: 5,
    };
    for inner in [Inner::NelderMead { step: 0.1 }, swarm] {
        let p = patchy();
        let settings = AugLagSettings {
            inner,
            inner_iterations: 100,
            max_evaluations: 6000,
            ..AugLagSettings::default()
        };
        let out = minimise(&p, vec![0.5, 0.7], settings).unwrap();
        let failed = p.failed.load(Ordering::SeqCst);
        assert!(
            failed > 0,
            "{inner:?}: the failing regions were never tried"
        );
        // The optimum is a point that evaluates, with its own values.
        assert!(out.feasible, "{inner:?}: {out:?}");
        assert_eq!(p.evaluate(&out.x).unwrap(), out.values);
        assert!(
            out.values.f.is_finite() && out.values.f < 0.0051,
            "{inner:?}: {out:?}"
        );
        assert!((out.x[0] - 0.65).abs() < 1e-2 && (out.x[1] - 0.25).abs() < 1e-2);
    }
}

#[test]
fn a_start_where_nothing_evaluates_is_a_clear_failure_not_a_panic() {
    // Every point of Nelder-Mead's first simplex fails: it cannot move, the
    // run stops and says that nothing could be evaluated.
    let p = patchy();
    let e = minimise(&p, vec![0.1, 0.9], AugLagSettings::default()).unwrap_err();
    assert!(e.to_string().contains("no point could be evaluated"), "{e}");
    assert!(p.failed.load(Ordering::SeqCst) > 0);
}

#[test]
fn a_budget_spent_within_nelder_mead_s_first_simplex_stops_the_run() {
    // argmin's Nelder-Mead unwrapped the cost of its first simplex, so a
    // budget spent there panicked. HS71 has four variables: a simplex of five.
    let p = hs(71);
    for budget in 1..=5 {
        let settings = AugLagSettings {
            max_evaluations: budget,
            ..AugLagSettings::default()
        };
        let out = minimise(p, p.x0.to_vec(), settings).unwrap();
        assert_eq!(out.termination, "the evaluation budget is spent");
        assert_eq!(out.evaluations, budget + 1);
        assert!(out.values.f.is_finite());
    }
}
