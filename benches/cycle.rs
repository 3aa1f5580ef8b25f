//! Timing of the coupled cycle at the default resolution (1 deg crank step, 61 nodes
//! across the face): one full cycle from a cold start, the full run to
//! periodicity, and a single film + load-balance step.
//!
//! `cargo bench --bench cycle` (about a minute). Results are discussed in
//! `docs/performance.md`.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use ringpack::contact::GreenwoodTripp;
use ringpack::cycle::load_balance::solve_step;
use ringpack::cycle::{contact_law, film_solver, gas_rule, time_grid, TimeGrid};
use ringpack::film::{FilmSolver, FilmState, StepConditions};
use ringpack::model::Case;
use std::time::Duration;

/// The default case, `{}` resolved as the service and the CLI resolve it.
fn default_case() -> Case {
    ringpack::request::resolve(&ringpack::request::parse("{}").unwrap())
        .unwrap()
        .case
}

/// Everything one crank step needs, set up as [`ringpack::cycle::run`] sets it up.
struct StepSetup {
    case: Case,
    solver: FilmSolver,
    gt: GreenwoodTripp,
    state: FilmState,
    mass_prev: Vec<f64>,
    omega: f64,
    dt: f64,
    step_deg: f64,
}

impl StepSetup {
    fn new(case: Case) -> Self {
        let geo = &case.geometry;
        let set = &case.solver;
        let TimeGrid {
            step_deg,
            omega,
            dt,
            ..
        } = time_grid(&case);
        let sigma = case.surfaces.sigma();
        let gt = contact_law(&case);
        let solver = film_solver(&case);
        let n = solver.grid().len();
        let p0 = case.cylinder_pressure.at(0.0);
        let state = FilmState::flooded(n, p0, 2.0 * sigma);
        let oil = case
            .lubricant
            .at_temperature(case.liner_temperature.at(0.0, geo.stroke_m()));
        let mut mass_prev = vec![0.0; n];
        let c = StepConditions {
            oil: &oil,
            u: 0.0,
            dt,
            p_lower: p0,
            p_upper: p0,
            p_cav: set.cavitation_pressure_pa,
            theta_inlet: 1.0,
            mass_prev: &vec![0.0; n],
        };
        solver.stored_mass(&c, &state, &mut mass_prev);
        Self {
            case,
            solver,
            gt,
            state,
            mass_prev,
            omega,
            dt,
            step_deg,
        }
    }

    /// Solve crank step `k` from `state` and `mass_prev` (flooded inlet); returns
    /// the Newton iterations and leaves the solution in `state`.
    fn step(&mut self, k: usize, state: &mut FilmState, mass_prev: &[f64]) -> usize {
        let case = &self.case;
        let geo = &case.geometry;
        let crank = self.step_deg * k as f64;
        let s = geo.distance_from_tdc_m(crank);
        let oil = case
            .lubricant
            .at_temperature(case.liner_temperature.at(s, geo.stroke_m()));
        let u = -geo.piston_velocity(crank, self.omega);
        let pr = gas_rule::pressures(&case.gas, &case.cylinder_pressure, crank);
        let c = StepConditions {
            oil: &oil,
            u,
            dt: self.dt,
            p_lower: pr.below_pa,
            p_upper: pr.above_pa,
            p_cav: case.solver.cavitation_pressure_pa,
            theta_inlet: 1.0,
            mass_prev,
        };
        let load =
            (case.ring.elastic_pressure(geo.bore_m) + pr.back_pa) * case.profile.axial_height_m;
        let sigma = case.surfaces.sigma();
        solve_step(&mut self.solver, &c, state, load, &self.gt, sigma).iterations
    }

    /// March steps `0..k` from the cold start, so that `state` and `mass_prev` are
    /// the warm start of step `k`.
    fn march_to(&mut self, k: usize) {
        let mut state = self.state.clone();
        let mut mass = self.mass_prev.clone();
        for j in 0..k {
            self.step(j, &mut state, &mass);
            let geo = &self.case.geometry;
            let crank = self.step_deg * j as f64;
            let t = self
                .case
                .liner_temperature
                .at(geo.distance_from_tdc_m(crank), geo.stroke_m());
            let oil = self.case.lubricant.at_temperature(t);
            let c = StepConditions {
                oil: &oil,
                u: 0.0,
                dt: self.dt,
                p_lower: 0.0,
                p_upper: 0.0,
                p_cav: 0.0,
                theta_inlet: 1.0,
                mass_prev: &mass,
            };
            let mut next = vec![0.0; mass.len()];
            self.solver.stored_mass(&c, &state, &mut next);
            mass = next;
        }
        self.state = state;
        self.mass_prev = mass;
    }
}

fn bench_cycle(c: &mut Criterion) {
    let case = default_case();

    let mut one = case.clone();
    one.solver.max_cycles = 1;
    c.bench_function("one cycle (cold start, 720 steps)", |b| {
        b.iter(|| ringpack::cycle::run(black_box(&one)))
    });

    c.bench_function("run to periodicity (default)", |b| {
        b.iter(|| ringpack::cycle::run(black_box(&case)))
    });

    // One step at mid-stroke of the expansion stroke (crank 450 deg = 90 deg after
    // firing TDC), warm-started from the march of the preceding steps.
    for (name, k) in [
        ("single step, mid-stroke (450 deg)", 450usize),
        ("single step, gas-exchange TDC (362 deg)", 362usize),
    ] {
        let mut setup = StepSetup::new(case.clone());
        setup.march_to(k);
        let start = setup.state.clone();
        let mass = setup.mass_prev.clone();
        c.bench_function(name, |b| {
            b.iter_batched_ref(
                || start.clone(),
                |st| setup.step(k, st, &mass),
                BatchSize::SmallInput,
            )
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    targets = bench_cycle
}
criterion_main!(benches);
