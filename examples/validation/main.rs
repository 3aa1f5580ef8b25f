//! Generates the validation report `docs/validation.md` and its plots in `docs/img/`.
//!
//! Run it with `cargo run --release --example validation`. Every number in the report
//! comes from this run: the solver is driven through its public JSON interface
//! ([`ringpack::report::evaluate`]) exactly as the CLI and the service drive it, with a
//! deterministic clock (wall times are measured here, around the calls, and only shown in
//! the columns labelled as such).
//!
//! Sections:
//! 1. mesh and crank-step convergence at each preset's defaults (the 1 % criterion);
//! 2. the Greenwood-Tripp integrals against the seeds' fits;
//! 3. seed 001 (diesel): film and friction against speed and oil grade;
//! 4. seed 002 (marine two-stroke): film and friction near TDC at four loads;
//! 5. seed 000 (SI engine): headline figures, cavitation and asperity options;
//! 6. plots over the cycle for each preset and film against speed for the diesel;
//! 7. how to read the comparison, the model's simplifications and the presets' notes;
//! 8. the operating envelope of every preset (`envelope.rs`), and what issue 13's
//!    gas-aware cavity and oil data moved;
//!
//! and an appendix with the diagnostics of every run.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use ringpack::contact::integrals;
use ringpack::report::{EvalResponse, TracesOut};
use serde_json::{json, Value};
use std::error::Error;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

mod envelope;

type Res<T> = Result<T, Box<dyn Error>>;

/// The presets, in report order.
const PRESETS: [&str; 3] = ["turnbull2021-si", "diesel-95x117", "wolff-marine-2s"];

/// The convergence criterion: relative change of FMEP and minimum film.
const CONVERGENCE_TOLERANCE: f64 = 0.01;

/// Marine engine bore [m] (seed 002 Table 1), for forces per unit circumference.
const MARINE_BORE_M: f64 = 0.580;

// ---------------------------------------------------------------------------------------
// Running the solver
// ---------------------------------------------------------------------------------------

/// One successful evaluation and its wall time.
struct Run {
    resp: EvalResponse,
    wall_s: f64,
}

impl Run {
    fn traces(&self) -> &TracesOut {
        self.resp
            .traces
            .as_ref()
            .expect("every request of this report asks for traces")
    }
}

/// One line of the diagnostics appendix.
struct LogRow {
    label: String,
    wall_s: f64,
    outcome: Result<ringpack::report::DiagnosticsOut, String>,
}

/// Runs requests and keeps the diagnostics of every run.
#[derive(Default)]
struct Runner {
    log: Vec<LogRow>,
}

impl Runner {
    /// Evaluate `body` (traces are always requested); an input error comes back as its
    /// message.
    fn eval(&mut self, label: &str, mut body: Value) -> Result<Run, String> {
        body["include_traces"] = json!(true);
        let t0 = Instant::now();
        let out = request_of(&body).and_then(|req| ringpack::evaluate(&req));
        let wall_s = t0.elapsed().as_secs_f64();
        match out {
            Ok(resp) => {
                eprintln!(
                    "  {label}: {wall_s:.2} s, converged {}",
                    resp.diagnostics.converged
                );
                self.log.push(LogRow {
                    label: label.to_string(),
                    wall_s,
                    outcome: Ok(resp.diagnostics.clone()),
                });
                Ok(Run { resp, wall_s })
            }
            Err(e) => {
                eprintln!("  {label}: input error: {}", e.message);
                self.log.push(LogRow {
                    label: label.to_string(),
                    wall_s,
                    outcome: Err(e.message.clone()),
                });
                Err(e.message)
            }
        }
    }

    /// Runs whose diagnostics say they did not converge, or that failed steps.
    fn flagged(&self) -> Vec<&LogRow> {
        self.log
            .iter()
            .filter(|r| match &r.outcome {
                Ok(d) => !d.converged || d.failed_steps > 0,
                Err(_) => false,
            })
            .collect()
    }
}

// ---------------------------------------------------------------------------------------
// Formatting and trace helpers
// ---------------------------------------------------------------------------------------

/// `x` to `n` significant digits (scientific notation when very small or large).
fn sig(x: f64, n: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{:.*e}", n.saturating_sub(1), x);
    }
    let decimals = (n as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A relative change as a signed percentage.
fn pct(r: f64) -> String {
    format!("{:+.3} %", r * 100.0)
}

/// Relative change of `x` against `base`.
fn rel(x: f64, base: f64) -> f64 {
    (x - base) / base
}

/// "yes" / "**no**".
fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "**no**"
    }
}

/// Cycle length [deg] of a preset.
fn cycle_deg(preset: &str) -> f64 {
    if preset == "wolff-marine-2s" {
        360.0
    } else {
        720.0
    }
}

/// Distance in crank angle from TDC (0 or a multiple of 360 deg) [deg].
fn from_tdc(crank: f64) -> f64 {
    let m = crank.rem_euclid(360.0);
    m.min(360.0 - m)
}

/// True in the middle third of a stroke (60-120 deg past each dead centre).
fn mid_third(crank: f64) -> bool {
    let m = crank.rem_euclid(180.0);
    (60.0..=120.0).contains(&m)
}

/// Smallest and largest of `v` where `keep(crank)`.
fn min_max_where(tr: &TracesOut, v: &[f64], keep: impl Fn(f64) -> bool) -> (f64, f64) {
    tr.crank_deg
        .iter()
        .zip(v)
        .filter(|(c, _)| keep(**c))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, &x)| {
            (lo.min(x), hi.max(x))
        })
}

/// Largest |v| where `keep(crank)`, with its crank angle: (signed value, crank).
fn peak_abs_where(tr: &TracesOut, v: &[f64], keep: impl Fn(f64) -> bool) -> (f64, f64) {
    tr.crank_deg.iter().zip(v).filter(|(c, _)| keep(**c)).fold(
        (0.0, f64::NAN),
        |(best, at), (&c, &x)| {
            if x.abs() > best.abs() || at.is_nan() {
                (x, c)
            } else {
                (best, at)
            }
        },
    )
}

/// Smallest v where `keep(crank)`, with its crank angle.
fn min_where(tr: &TracesOut, v: &[f64], keep: impl Fn(f64) -> bool) -> (f64, f64) {
    tr.crank_deg.iter().zip(v).filter(|(c, _)| keep(**c)).fold(
        (f64::INFINITY, f64::NAN),
        |(best, at), (&c, &x)| {
            if x < best {
                (x, c)
            } else {
                (best, at)
            }
        },
    )
}

/// A crank angle for a table [deg], to 0.1 deg (the grid's nodes are not whole
/// degrees).
fn deg(x: f64) -> String {
    format!("{x:.1}")
}

/// The value of `v` at `crank`, linearly interpolated between the trace's nodes
/// (periodically across the end of the cycle). The crank grids of different
/// resolutions are not nested, so comparisons at one angle interpolate.
fn at_crank(tr: &TracesOut, v: &[f64], crank: f64) -> f64 {
    let c = &tr.crank_deg;
    let n = c.len();
    if n == 0 {
        return f64::NAN;
    }
    // The cycle length: the trace ends one step short of it.
    let cycle = if c[n - 1] > 360.0 { 720.0 } else { 360.0 };
    let x = crank.rem_euclid(cycle);
    let j = c.partition_point(|&a| a <= x); // first node above x
    let (i0, i1, x0, x1) = if j == 0 {
        (n - 1, 0, c[n - 1] - cycle, c[0])
    } else if j == n {
        (n - 1, 0, c[n - 1], c[0] + cycle)
    } else {
        (j - 1, j, c[j - 1], c[j])
    };
    let t = (x - x0) / (x1 - x0);
    v[i0] + t * (v[i1] - v[i0])
}

// ---------------------------------------------------------------------------------------
// 1. Convergence
// ---------------------------------------------------------------------------------------

/// Convergence tables; returns each preset's default run (crank step 1.0, the
/// preset's default nodes).
fn section_convergence(rn: &mut Runner, md: &mut String) -> Res<Vec<(&'static str, Run)>> {
    writeln!(md, "## 1. Convergence at the defaults of each preset\n")?;
    writeln!(
        md,
        "Criterion (docs/model.md §V3): halving the crank step and doubling the nodes \
         across the ring face change FMEP and the minimum film by under {:.0} %. The crank \
         grid is fine at the dead centres and coarse at mid-stroke (src/cycle/crank_grid.rs): \
         the crank step is the step at the dead centres, and the mid-stroke step is 6 times \
         it unless a row says otherwise, so halving the crank step halves both. Each row is \
         compared with the default (crank step 1.0 deg, mid-stroke 6 deg, the preset's nodes: \
         61, or 101 for diesel-95x117, whose thin TDC film on a 2.5 mm face needs them); the \
         row with a 1 deg mid-stroke step is the uniform 1 deg grid. The wall time is this \
         machine's, single thread.\n",
        CONVERGENCE_TOLERANCE * 100.0
    )?;

    let mut defaults = Vec::new();
    let mut verdicts = Vec::new();
    for preset in PRESETS {
        // (dead-centre step, mid-stroke step (None: the default 6x), nodes)
        let n = ringpack::presets::find(preset).map_or(61, |p| p.default_axial_nodes);
        let settings = [
            (1.0, None, n),
            (1.0, Some(1.0), n),
            (0.5, None, n),
            (1.0, None, 2 * n - 1),
            (0.5, None, 2 * n - 1),
        ];
        writeln!(md, "### {preset}\n")?;
        writeln!(
            md,
            "| crank step [deg] | mid-stroke step [deg] | steps | nodes | FMEP [kPa] | change | \
             min film [um] | change | min film at [deg] | film at the default's min-film \
             angle [um] | change | converged | wall [s] | verdict |"
        )?;
        writeln!(
            md,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        )?;
        let mut base: Option<Run> = None;
        let mut all_converged = true;
        let mut worst_fmep: (f64, String) = (0.0, String::new());
        let mut worst_film: (f64, String) = (0.0, String::new());
        for (step, mid, nodes) in settings {
            let mid_label = mid.map_or(String::new(), |m| format!(" mid-stroke {m}"));
            let label = format!("{preset} step {step}{mid_label} nodes {nodes}");
            let mut body = json!({
                "preset": preset,
                "solver": {"crank_step_deg": step, "axial_nodes": nodes},
            });
            if let Some(m) = mid {
                body["solver"]["max_crank_step_deg"] = json!(m);
            }
            let run = match rn.eval(&label, body) {
                Ok(r) => r,
                Err(e) => {
                    writeln!(
                        md,
                        "| {step} | {mid_label} | | {nodes} | input error: {e} |||||||||| FAIL |"
                    )?;
                    all_converged = false;
                    continue;
                }
            };
            let s = run.resp.summary;
            let d = &run.resp.diagnostics;
            all_converged &= d.converged;
            match &base {
                None => {
                    writeln!(
                        md,
                        "| {step} | {} | {} | {nodes} | {} | (default) | {} | (default) | {} | {} | (default) | {} | {:.2} | |",
                        d.max_crank_step_deg,
                        d.steps_per_cycle,
                        sig(s.fmep_kpa, 5),
                        sig(s.min_film_um, 5),
                        deg(s.min_film_crank_deg),
                        sig(s.min_film_um, 5),
                        yes_no(d.converged),
                        run.wall_s
                    )?;
                    base = Some(run);
                }
                Some(b) => {
                    let bs = b.resp.summary;
                    let df = rel(s.fmep_kpa, bs.fmep_kpa);
                    let dh = rel(s.min_film_um, bs.min_film_um);
                    let tr = run.traces();
                    let same = at_crank(tr, &tr.min_film_um, bs.min_film_crank_deg);
                    let pass = df.abs() < CONVERGENCE_TOLERANCE
                        && dh.abs() < CONVERGENCE_TOLERANCE
                        && d.converged;
                    // The criterion is the row that halves the step and doubles the
                    // nodes together; the one-factor rows show each part's share.
                    let criterion_row = step == 0.5 && mid.is_none() && nodes == 2 * n - 1;
                    let at = format!("step {step} deg, {nodes} nodes");
                    if criterion_row {
                        worst_fmep = (df, at.clone());
                        worst_film = (dh, at);
                    }
                    let verdict = if !criterion_row {
                        format!("(one factor: {} / {})", pct(df), pct(dh))
                    } else if pass {
                        "PASS".to_string()
                    } else if !d.converged {
                        format!("**FAIL** (not converged; {} / {})", pct(df), pct(dh))
                    } else {
                        format!("**FAIL** ({} / {})", pct(df), pct(dh))
                    };
                    writeln!(
                        md,
                        "| {step} | {} | {} | {nodes} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {verdict} |",
                        d.max_crank_step_deg,
                        d.steps_per_cycle,
                        sig(s.fmep_kpa, 5),
                        pct(df),
                        sig(s.min_film_um, 5),
                        pct(dh),
                        deg(s.min_film_crank_deg),
                        sig(same, 5),
                        pct(rel(same, bs.min_film_um)),
                        yes_no(d.converged),
                        run.wall_s
                    )?;
                }
            }
        }
        writeln!(md)?;
        verdicts.push((preset, all_converged, worst_fmep, worst_film));
        if let Some(b) = base {
            defaults.push((preset, b));
        }
    }
    let verdict = |x: f64| {
        if x.abs() < CONVERGENCE_TOLERANCE {
            "PASS"
        } else {
            "FAIL"
        }
    };
    writeln!(
        md,
        "Summary (the criterion row: step halved and nodes doubled together):\n"
    )?;
    for (preset, converged, wf, wh) in &verdicts {
        writeln!(
            md,
            "- {preset}: FMEP **{}** ({} at {}); min film **{}** ({} at {}); all runs \
             converged: {}",
            verdict(wf.0),
            pct(wf.0),
            wf.1,
            verdict(wh.0),
            pct(wh.0),
            wh.1,
            yes_no(*converged)
        )?;
    }
    writeln!(
        md,
        "\nThe column \"film at the default's min-film angle\" reads the refined run at the \
         crank angle where the default run has its minimum (interpolated linearly between \
         the refined run's nodes): when it moves as much as the minimum itself, the change is \
         a discretisation error of the film near the dead centre (the squeeze term's time \
         step), not an artefact of where the grid samples the minimum.\n"
    )?;
    Ok(defaults)
}

/// The observed order of the minimum film in the crank step (steps 1, 0.5, 0.25 deg at 61
/// nodes), read at the default run's min-film angle, and a Richardson estimate of the
/// default's error.
fn section_step_order(
    rn: &mut Runner,
    md: &mut String,
    defaults: &[(&'static str, Run)],
) -> Res<()> {
    writeln!(
        md,
        "### Crank-step order of the minimum film
"
    )?;
    writeln!(
        md,
        "The film at the default run's min-film angle (interpolated linearly between each \
         run's nodes) at crank steps 1, 0.5 and 0.25 deg (mid-stroke steps 6, 3 and 1.5 deg), \
         the preset's default nodes. Observed order \
         p = log2(|h(1) - h(0.5)| / |h(0.5) - h(0.25)|); the extrapolated film is \
         h(0.25) - (h(0.5) - h(0.25)) / (2^p - 1), and the last column is the default's error \
         against it.\n"
    )?;
    writeln!(
        md,
        "| preset | angle [deg] | h(1) [um] | h(0.5) [um] | h(0.25) [um] | observed order | \
         extrapolated [um] | error of the default | FMEP(0.25) vs default |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    for (preset, base) in defaults {
        let angle = base.resp.summary.min_film_crank_deg;
        let h1 = base.resp.summary.min_film_um;
        let mut film = Vec::new();
        let mut fmep = f64::NAN;
        for step in [0.5, 0.25] {
            let body = json!({
                "preset": preset,
                "solver": {"crank_step_deg": step},
            });
            match rn.eval(&format!("{preset} step {step} (order)"), body) {
                Ok(r) => {
                    let tr = r.traces();
                    film.push(at_crank(tr, &tr.min_film_um, angle));
                    fmep = r.resp.summary.fmep_kpa;
                }
                Err(e) => writeln!(md, "| {preset} | input error at step {step}: {e} ||||||||")?,
            }
        }
        if let [h05, h025] = film[..] {
            let p = ((h1 - h05).abs() / (h05 - h025).abs()).log2();
            let (extra, err) = if p.is_finite() && p > 0.0 {
                let hx = h025 - (h05 - h025) / (2f64.powf(p) - 1.0);
                (sig(hx, 4), pct(rel(h1, hx)))
            } else {
                ("-".to_string(), "-".to_string())
            };
            writeln!(
                md,
                "| {preset} | {:.1} | {} | {} | {} | {:.2} | {extra} | {err} | {} |",
                angle,
                sig(h1, 4),
                sig(h05, 4),
                sig(h025, 4),
                p,
                pct(rel(fmep, base.resp.summary.fmep_kpa)),
            )?;
        }
    }
    writeln!(md)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 2. Greenwood-Tripp
// ---------------------------------------------------------------------------------------

/// First lambda of `rows` at which the fit in column `fit` departs from the exact value in
/// column `exact` by more than `tol` (relative).
fn first_departure(rows: &[[f64; 6]], exact: usize, fit: usize, tol: f64) -> Option<f64> {
    rows.iter()
        .find(|r| (r[fit] / r[exact] - 1.0).abs() > tol)
        .map(|r| r[0])
}

fn section_greenwood_tripp(md: &mut String) -> Res<()> {
    writeln!(
        md,
        "## 2. Greenwood-Tripp integrals against the seeds' fits\n"
    )?;
    writeln!(
        md,
        "F_n(lambda) = (2 pi)^-1/2 int_lambda^inf (s - lambda)^n exp(-s^2/2) ds. \"exact\" is \
         the solver's default (`ringpack::contact::integrals`); the fits are the raw printed \
         formulas with their cut-offs: polynomial F_5/2 (seed 000 eq 11), polynomial F_2 \
         (seed 000 eq 13), power law F_5/2 (seed 001 eq 21). rel = fit / exact - 1.\n"
    )?;
    let lambdas = [0.0, 0.5, 1.0, 1.5, 2.0, 2.2, 2.5, 3.0, 3.5];
    let rows = integrals::fit_comparison_table(&lambdas);
    writeln!(
        md,
        "| lambda | exact F5/2 | poly F5/2 (000 eq 11) | rel | power law F5/2 (001 eq 21) | rel | \
         exact F2 | poly F2 (000 eq 13) | rel |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    for r in &rows {
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r[0],
            sig(r[1], 6),
            sig(r[2], 6),
            pct(r[2] / r[1] - 1.0),
            sig(r[3], 6),
            pct(r[3] / r[1] - 1.0),
            sig(r[4], 6),
            sig(r[5], 6),
            pct(r[5] / r[4] - 1.0),
        )?;
    }
    writeln!(md)?;

    // Where they part: on the table above and on a fine grid.
    let fine: Vec<f64> = (0..=400).map(|i| i as f64 * 0.01).collect();
    let fine_rows = integrals::fit_comparison_table(&fine);
    let say = |l: Option<f64>| l.map_or("nowhere on the grid".to_string(), |v| format!("{v:.2}"));
    let fits = [
        ("polynomial F5/2 (000 eq 11)", 1, 2),
        ("power law F5/2 (001 eq 21)", 1, 3),
        ("polynomial F2 (000 eq 13)", 4, 5),
    ];
    writeln!(md, "Where the fits part from the exact values:\n")?;
    for (name, e, f) in fits {
        let worst_low = fine_rows
            .iter()
            .filter(|r| r[0] <= 1.5)
            .map(|r| (r[f] / r[e] - 1.0).abs())
            .fold(0.0, f64::max);
        let negative = fine_rows.iter().find(|r| r[f] < 0.0).map(|r| r[0]);
        writeln!(
            md,
            "- {name}: largest error on [0, 1.5] {}; first error above 5 % at lambda = {} on \
             the table, {} on a 0.01 grid; above 50 % from lambda = {} (0.01 grid){}.",
            pct(worst_low),
            say(first_departure(&rows, e, f, 0.05)),
            say(first_departure(&fine_rows, e, f, 0.05)),
            say(first_departure(&fine_rows, e, f, 0.5)),
            negative.map_or(String::new(), |l| format!(
                "; negative at lambda = {l:.2} on the grid"
            )),
        )?;
    }
    writeln!(
        md,
        "\nThe solver uses the exact integrals by default; the fits are options \
         (`solver.asperity_model`) for reproducing the seeds. In the cases below the smallest \
         lambda reached is reported with each run, so one can see whether the fits' range of \
         validity matters there.\n"
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 3. Seed 001: diesel
// ---------------------------------------------------------------------------------------

/// Seed 001 mid-stroke film ranges [um] (Fig. 14 text) and max friction power in the
/// expansion stroke [kW, whole ring pack] (Fig. 13 text), by speed.
const SEED001_FILM: [(f64, f64, f64); 3] =
    [(800.0, 0.7, 1.5), (3000.0, 2.4, 2.6), (7000.0, 3.4, 4.0)];
const SEED001_POWER_KW: [(f64, f64); 3] = [(800.0, 0.15), (3000.0, 1.23), (7000.0, 4.8)];

/// The diesel's mid-stroke film against speed: (speed, summary film, mid-third min, max).
type FilmPoint = (f64, f64, f64, f64);

fn section_diesel(rn: &mut Runner, md: &mut String) -> Res<Vec<FilmPoint>> {
    writeln!(
        md,
        "## 3. Seed 001: diesel-95x117 against speed and oil grade\n"
    )?;
    writeln!(
        md,
        "Full load, SAE 20W40 (seed 001 Table 4 Vogel constants). \"Mid-stroke film\" is the \
         solver's summary (mean minimum film at the mid-strokes); the range is the smallest \
         and largest minimum film over the middle third (60-120 deg past each dead centre) of \
         all four strokes. Seed figures are for the top ring where the seed says so; its \
         friction power is the whole pack, ours is the top ring only.\n"
    )?;
    writeln!(
        md,
        "| speed [rpm] | mid-stroke film [um] | middle-third film [um] | seed mid-stroke film [um] | \
         peak friction [N] at [deg] | FMEP [kPa] | max friction power in expansion [W] at [deg] | \
         friction power at 90 deg [W] | seed max power, whole pack [kW] | boundary share | \
         min lambda | converged |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let mut points = Vec::new();
    let mut at_4000 = None;
    let mut notes = Vec::new();
    for speed in [800.0, 3000.0, 4000.0, 5000.0, 7000.0] {
        let body = json!({
            "preset": "diesel-95x117",
            "operating": {"speed_rpm": speed, "oil": "sae20w40"},
        });
        let run = match rn.eval(&format!("diesel {speed} rpm sae20w40"), body) {
            Ok(r) => r,
            Err(e) => {
                writeln!(md, "| {speed} | input error: {e} |||||||||||")?;
                continue;
            }
        };
        let s = run.resp.summary;
        let tr = run.traces();
        let (lo, hi) = min_max_where(tr, &tr.min_film_um, mid_third);
        let (pmax, pat) = peak_abs_where(tr, &tr.friction_power_w, |c| c <= 180.0);
        let p90 = at_crank(tr, &tr.friction_power_w, 90.0);
        let seed_film = SEED001_FILM
            .iter()
            .find(|f| f.0 == speed)
            .map_or("-".to_string(), |f| format!("{} - {}", f.1, f.2));
        let seed_power = SEED001_POWER_KW
            .iter()
            .find(|f| f.0 == speed)
            .map_or("-".to_string(), |f| format!("{}", f.1));
        writeln!(
            md,
            "| {speed} | {} | {} - {} | {seed_film} | {} at {} | {} | {} at {} | {} | {seed_power} | {} | {} | {} |",
            sig(s.mid_stroke_film_um, 3),
            sig(lo, 3),
            sig(hi, 3),
            sig(s.peak_friction_n, 3),
            deg(s.peak_friction_crank_deg),
            sig(s.fmep_kpa, 4),
            sig(pmax.abs(), 3),
            pat,
            sig(p90.abs(), 3),
            sig(s.boundary_friction_share, 3),
            sig(s.min_lambda, 3),
            yes_no(run.resp.diagnostics.converged),
        )?;
        points.push((speed, s.mid_stroke_film_um, lo, hi));
        if speed == 4000.0 {
            at_4000 = Some(s);
        }
        let collapsed = s.ring_collapsed_share.unwrap_or(0.0);
        let d = &run.resp.diagnostics;
        if collapsed == 0.0 && !d.converged {
            notes.push(format!(
                "- At {speed} rpm the run is not converged: {} failed steps ({:.1} % of the \
                 friction work), periodicity residual {:.1e}; the figures are not valid \
                 (section 8 lists the point with its cause).",
                d.failed_steps,
                100.0 * d.failed_work_share,
                d.periodicity_residual
            ));
        }
        if collapsed > 0.0 {
            let (b_lo, b_hi) = min_max_where(tr, &tr.back_pressure_bar, |_| true);
            // Do the integrals settle although the step pattern does not? Four more
            // cycles.
            let cycles = run.resp.diagnostics.cycles;
            let longer = rn.eval(
                &format!("diesel {speed} rpm sae20w40, {} cycles", cycles + 4),
                json!({
                    "preset": "diesel-95x117",
                    "operating": {"speed_rpm": speed, "oil": "sae20w40"},
                    "solver": {"max_cycles": cycles + 4},
                }),
            )?;
            let l = &longer.resp.summary;
            let drift = ((l.fmep_kpa / s.fmep_kpa - 1.0).abs()).max(
                (l.blowby_mg_per_cycle.unwrap_or(f64::NAN)
                    / s.blowby_mg_per_cycle.unwrap_or(f64::NAN)
                    - 1.0)
                    .abs(),
            );
            let gap = s.max_collapse_gap_um.unwrap_or(f64::NAN);
            let lifted = s.ring_lifted_share.unwrap_or(f64::NAN);
            let mut note =
                format!(
                "- At {speed} rpm the top ring sits off its lower flank for {} of the cycle and \
                 collapses radially for {} (largest collapse gap {} um{}): where the trailing \
                 land's gas fills the face, no film carries the ring and it stands off the liner \
                 (src/cycle/face.rs).",
                pct(lifted),
                pct(collapsed),
                sig(gap, 3),
                if gap >= 499.0 { ", the groove's back depth" } else { "" },
            );
            if lifted >= 0.999 {
                note.push_str(&format!(
                    " The second land is charged at firing past the collapsed face and vents only \
                     through the end gaps (the second ring sits on its lower flank in this model; \
                     in an engine its own lift and collapse would vent it), so the groove stays at \
                     {} - {} bar through the cycle and loads the film; hence the thin mid-stroke \
                     film and the high FMEP.",
                    sig(b_lo, 3),
                    sig(b_hi, 3),
                ));
            }
            note.push_str(&if d.orbit_cycles == 1 {
                format!(
                    " The cycle is periodic (residual {:.1e}).",
                    d.periodicity_residual
                )
            } else {
                format!(
                    " The run is not periodic (residual {:.1e}); {} more cycles change FMEP and \
                     blow-by by {:.1e}.",
                    d.periodicity_residual, 4, drift
                )
            });
            notes.push(note);
        }
    }
    writeln!(md)?;
    for n in &notes {
        writeln!(md, "{n}")?;
    }

    // Trends against the seed.
    let film = |rpm: f64| points.iter().find(|p| p.0 == rpm).map(|p| p.1);
    if let (Some(f800), Some(f7000)) = (film(800.0), film(7000.0)) {
        let seed_mid = |lo: f64, hi: f64| 0.5 * (lo + hi);
        writeln!(
            md,
            "- Film 7000 rpm / 800 rpm: ours {:.2}; the seed's {:.2} (mid-range values 3.7 / 1.1), \
             between {:.2} and {:.2} over its ranges.",
            f7000 / f800,
            seed_mid(3.4, 4.0) / seed_mid(0.7, 1.5),
            3.4 / 1.5,
            4.0 / 0.7
        )?;
    }
    let monotone = points.windows(2).all(|w| w[1].1 > w[0].1);
    writeln!(
        md,
        "- Mid-stroke film grows with speed at every step of the sweep (seed 001: it does): {}.",
        yes_no(monotone)
    )?;
    if let Some(s) = at_4000 {
        let after = s.peak_friction_crank_deg > 0.0 && s.peak_friction_crank_deg < 30.0;
        writeln!(
            md,
            "- At 4000 rpm our top-ring friction peaks at {} N at {} deg (seed: 42 N just after \
             firing TDC). Peak just after firing TDC (0-30 deg): {}.",
            sig(s.peak_friction_n, 3),
            deg(s.peak_friction_crank_deg),
            yes_no(after)
        )?;
    }
    writeln!(
        md,
        "- Seed 001 reports 190.5 N at TDC at 800 rpm for the whole pack (Fig. 12); our top ring \
         alone is in the table above.\n"
    )?;

    // Oil grades at 5000 rpm.
    writeln!(md, "### SAE 10W40 against SAE 20W40 at 5000 rpm\n")?;
    writeln!(
        md,
        "| oil | mid-stroke film [um] | min film [um] at [deg] | FMEP [kPa] | hydrodynamic work [J/cycle] | \
         asperity work [J/cycle] | peak viscous friction [N] | peak boundary friction [N] | converged |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    let mut grade = Vec::new();
    for oil in ["sae10w40", "sae20w40"] {
        let body = json!({
            "preset": "diesel-95x117",
            "operating": {"speed_rpm": 5000.0, "oil": oil},
        });
        let run = match rn.eval(&format!("diesel 5000 rpm {oil}"), body) {
            Ok(r) => r,
            Err(e) => {
                writeln!(md, "| {oil} | input error: {e} ||||||||")?;
                continue;
            }
        };
        let s = run.resp.summary;
        let tr = run.traces();
        let hyd = (1.0 - s.boundary_friction_share) * s.friction_work_j_per_cycle;
        let asp = s.boundary_friction_share * s.friction_work_j_per_cycle;
        let (pv, _) = peak_abs_where(tr, &tr.viscous_friction_n, |_| true);
        let (pb, _) = peak_abs_where(tr, &tr.boundary_friction_n, |_| true);
        writeln!(
            md,
            "| {oil} | {} | {} at {} | {} | {} | {} | {} | {} | {} |",
            sig(s.mid_stroke_film_um, 3),
            sig(s.min_film_um, 3),
            deg(s.min_film_crank_deg),
            sig(s.fmep_kpa, 4),
            sig(hyd, 4),
            sig(asp, 3),
            sig(pv.abs(), 3),
            sig(pb.abs(), 3),
            yes_no(run.resp.diagnostics.converged),
        )?;
        grade.push((s.mid_stroke_film_um, hyd, asp));
    }
    writeln!(md)?;
    if let [g10, g20] = grade[..] {
        writeln!(
            md,
            "Seed 001 (Figs. 15-18): SAE 20W40 gives a thicker film, more hydrodynamic friction \
             and less asperity friction than SAE 10W40. Ours, 20W40 against 10W40:\n"
        )?;
        writeln!(
            md,
            "- thicker mid-stroke film: {} ({})",
            yes_no(g20.0 > g10.0),
            pct(rel(g20.0, g10.0))
        )?;
        writeln!(
            md,
            "- more hydrodynamic friction work: {} ({})",
            yes_no(g20.1 > g10.1),
            pct(rel(g20.1, g10.1))
        )?;
        let asp_change = if g10.2 > 0.0 {
            pct(rel(g20.2, g10.2))
        } else {
            "no asperity work with either oil".to_string()
        };
        writeln!(
            md,
            "- less asperity friction work: {} ({asp_change})\n",
            yes_no(g20.2 < g10.2)
        )?;
    }
    Ok(points)
}

// ---------------------------------------------------------------------------------------
// 4. Seed 002: marine two-stroke
// ---------------------------------------------------------------------------------------

fn section_marine(rn: &mut Runner, md: &mut String) -> Res<()> {
    writeln!(md, "## 4. Seed 002: wolff-marine-2s at four loads\n")?;
    let circumference = PI * MARINE_BORE_M;
    writeln!(
        md,
        "Load points of seed 002 (Table 2 and text). \"Near TDC\" is within 30 deg of TDC. \
         Forces per unit circumference are the ring's forces over pi x 580 mm = {:.4} m. The \
         composite roughness is sqrt(0.10^2 + 0.22^2) = {:.3} um (liner 0.22 um, seed 002; \
         ring 0.10 um assumed).\n",
        circumference,
        (0.10f64.powi(2) + 0.22f64.powi(2)).sqrt()
    )?;
    writeln!(
        md,
        "| load | speed [rpm] | scavenge [bar] | peak [bar] | min film near TDC [um] at [deg] | \
         min lambda | peak contact friction near TDC [N/m] | peak hydrodynamic friction near TDC [N/m] | \
         hydrodynamic at the min-film angle [N/m] | peak hydrodynamic friction, whole cycle [N/m] | \
         FMEP [kPa] | friction power [kW] | converged |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let loads = [
        (25, 66.0, 1.36, 83.0),
        (50, 83.0, 2.14, 112.0),
        (75, 95.0, 2.99, 141.0),
        (100, 105.0, 3.85, 156.0),
    ];
    let near = |c: f64| from_tdc(c) <= 30.0;
    let mut full = None;
    for (load, speed, scav, peak) in loads {
        let body = json!({
            "preset": "wolff-marine-2s",
            "operating": {
                "speed_rpm": speed,
                "intake_pressure_bar": scav,
                "crankcase_pressure_bar": scav,
                "peak_pressure_bar": peak,
            },
        });
        let run = match rn.eval(&format!("marine {load} % load"), body) {
            Ok(r) => r,
            Err(e) => {
                writeln!(
                    md,
                    "| {load} % | {speed} | {scav} | {peak} | rejected: {e} |||||||||"
                )?;
                continue;
            }
        };
        let s = run.resp.summary;
        let tr = run.traces();
        let (hmin, hat) = min_where(tr, &tr.min_film_um, near);
        let (fb, _) = peak_abs_where(tr, &tr.boundary_friction_n, near);
        let (fv, _) = peak_abs_where(tr, &tr.viscous_friction_n, near);
        let fv_at = at_crank(tr, &tr.viscous_friction_n, hat);
        let (fv_all, _) = peak_abs_where(tr, &tr.viscous_friction_n, |_| true);
        writeln!(
            md,
            "| {load} % | {speed} | {scav} | {peak} | {} at {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            sig(hmin, 3),
            hat,
            sig(s.min_lambda, 3),
            sig(fb.abs() / circumference, 3),
            sig(fv.abs() / circumference, 3),
            sig(fv_at.abs() / circumference, 3),
            sig(fv_all.abs() / circumference, 3),
            sig(s.fmep_kpa, 4),
            sig(s.friction_power_w * 1e-3, 3),
            yes_no(run.resp.diagnostics.converged),
        )?;
        if load == 100 {
            full = Some((hmin, fb.abs() / circumference, fv.abs() / circumference));
        }
    }
    writeln!(md)?;
    writeln!(
        md,
        "The scavenge-space (\"crankcase\") pressure follows the scavenge pressure of each load \
         (the preset's note: below the piston is the scavenge space).\n"
    )?;
    if let Some((h, fb, fv)) = full {
        writeln!(
            md,
            "At full load: minimum film near TDC {} um (seed: about 0.3 um, comparable to the \
             0.22 um liner roughness); contact friction {} N/m against hydrodynamic {} N/m \
             (seed: 4000-5000 N/m against about 50 N/m): contact is {} times hydrodynamic \
             near TDC (seed: 80-100 times). Contact friction above hydrodynamic near TDC: {}; \
             film near TDC within a factor 2 of the seed's 0.3 um: {}.\n",
            sig(h, 3),
            sig(fb, 3),
            sig(fv, 3),
            sig(fb / fv, 3),
            yes_no(fb > fv),
            yes_no(h > 0.15 && h < 0.6)
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 5. Seed 000: SI engine
// ---------------------------------------------------------------------------------------

fn option_row(md: &mut String, name: &str, run: &Run, base: &Run) -> Res<()> {
    let s = run.resp.summary;
    let d = &run.resp.diagnostics;
    writeln!(
        md,
        "| {name} | {} | {} | {} at {} | {} | {} at {} | {} | {} | {} | {} |",
        sig(s.fmep_kpa, 4),
        pct(rel(s.fmep_kpa, base.resp.summary.fmep_kpa)),
        sig(s.min_film_um, 4),
        deg(s.min_film_crank_deg),
        sig(s.min_lambda, 3),
        sig(s.peak_friction_n, 4),
        deg(s.peak_friction_crank_deg),
        sig(s.boundary_friction_share, 3),
        sig(s.max_film_pressure_bar, 4),
        sig(d.max_mass_balance_residual, 2),
        yes_no(d.converged),
    )?;
    Ok(())
}

fn section_turnbull(rn: &mut Runner, md: &mut String, base: &Run) -> Res<()> {
    writeln!(md, "## 5. Seed 000: turnbull2021-si at its defaults\n")?;
    let s = base.resp.summary;
    writeln!(
        md,
        "3000 rpm, full load, the seed 000 Table 1 lubricant; JFO cavitation, exact \
         Greenwood-Tripp integrals, crank step 1 deg at the dead centres and 6 deg at mid-stroke, 61 nodes (101 for the diesel).\n"
    )?;
    writeln!(
        md,
        "- minimum film {} um at {} deg (lambda = {})",
        sig(s.min_film_um, 4),
        deg(s.min_film_crank_deg),
        sig(s.min_lambda, 3)
    )?;
    writeln!(
        md,
        "- friction peak {} N at {} deg",
        sig(s.peak_friction_n, 4),
        deg(s.peak_friction_crank_deg)
    )?;
    writeln!(
        md,
        "- FMEP {} kPa; cycle-mean friction power {} W; friction work {} J/cycle",
        sig(s.fmep_kpa, 4),
        sig(s.friction_power_w, 4),
        sig(s.friction_work_j_per_cycle, 4)
    )?;
    writeln!(
        md,
        "- boundary share of the friction work {} %; largest asperity pressure {} MPa; largest \
         film pressure {} bar; mid-stroke film {} um\n",
        sig(s.boundary_friction_share * 100.0, 3),
        sig(s.max_asperity_pressure_mpa, 3),
        sig(s.max_film_pressure_bar, 4),
        sig(s.mid_stroke_film_um, 3)
    )?;

    let header = "| option | FMEP [kPa] | vs default | min film [um] at [deg] | min lambda | \
                  peak friction [N] at [deg] | boundary share | max film pressure [bar] | \
                  film mass-balance residual | converged |";
    writeln!(md, "### Cavitation options (`solver.cavitation`)\n")?;
    writeln!(md, "{header}\n|---|---|---|---|---|---|---|---|---|---|")?;
    option_row(md, "jfo (default)", base, base)?;
    for cav in ["reynolds", "half_sommerfeld"] {
        let body = json!({"preset": "turnbull2021-si", "solver": {"cavitation": cav}});
        match rn.eval(&format!("turnbull cavitation {cav}"), body) {
            Ok(r) => option_row(md, cav, &r, base)?,
            Err(e) => writeln!(md, "| {cav} | input error: {e} |||||||||")?,
        }
    }
    writeln!(
        md,
        "\nJFO conserves mass through film rupture and reformation; Reynolds (Swift-Stieber) and \
         half-Sommerfeld (seed 003) do not in general, so their film mass-balance residual is \
         not a measure of solver accuracy. A run that is not converged is listed with its \
         failed steps in the appendix.\n"
    )?;
    writeln!(md, "### Asperity options (`solver.asperity_model`)\n")?;
    writeln!(md, "{header}\n|---|---|---|---|---|---|---|---|---|---|")?;
    option_row(md, "exact (default)", base, base)?;
    for model in ["polynomial", "power_law"] {
        let body = json!({"preset": "turnbull2021-si", "solver": {"asperity_model": model}});
        match rn.eval(&format!("turnbull asperity {model}"), body) {
            Ok(r) => option_row(md, model, &r, base)?,
            Err(e) => writeln!(md, "| {model} | input error: {e} |||||||||")?,
        }
    }
    let l = s.min_lambda;
    let row = integrals::fit_comparison_table(&[l])[0];
    writeln!(
        md,
        "\nAt the smallest lambda of the default run, {}, the fits' errors against the exact \
         integrals are: polynomial F5/2 {}, power law F5/2 {}, polynomial F2 {} (with \
         `power_law` the contact area F2 stays exact: seed 001 gives no fit for it).\n",
        sig(l, 3),
        pct(row[2] / row[1] - 1.0),
        pct(row[3] / row[1] - 1.0),
        pct(row[5] / row[4] - 1.0),
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 6. Plots
// ---------------------------------------------------------------------------------------

/// A named line.
struct Line<'a> {
    name: &'a str,
    x: &'a [f64],
    y: &'a [f64],
    color: RGBColor,
    /// Dashed (drawn over a solid line it equals, so both stay visible).
    dashed: bool,
}

/// Draw `lines` into a chart with any y coordinate, with a legend.
fn draw_lines<'a, Y: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    lines: &[Line<'_>],
) -> Res<()> {
    for l in lines {
        let color = l.color;
        let points = l.x.iter().zip(l.y).map(|(&x, &y)| (x, y));
        let series = if l.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, color.stroke_width(2)))?
        } else {
            chart.draw_series(LineSeries::new(points, color.stroke_width(2)))?
        };
        series.label(l.name).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
        });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// A linear-axes line plot over the cycle.
fn cycle_plot(path: &Path, title: &str, y_desc: &str, cycle: f64, lines: &[Line<'_>]) -> Res<()> {
    let (lo, hi) = lines
        .iter()
        .flat_map(|l| l.y.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let pad = 0.05 * (hi - lo).max(1e-9);
    let root = SVGBackend::new(path, (800, 400)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..cycle, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("crank angle [deg] (0 = TDC)")
        .y_desc(y_desc)
        .x_labels(cycle as usize / 90 + 1)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .draw()?;
    draw_lines(&mut chart, lines)?;
    root.present()?;
    Ok(())
}

/// The minimum film over the cycle, log axis.
fn film_plot(path: &Path, title: &str, cycle: f64, tr: &TracesOut) -> Res<()> {
    let (lo, hi) = tr
        .min_film_um
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let root = SVGBackend::new(path, (800, 400)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..cycle, ((lo * 0.7).max(1e-3)..(hi * 1.4)).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("crank angle [deg] (0 = TDC)")
        .y_desc("minimum film [um] (log)")
        .x_labels(cycle as usize / 90 + 1)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .draw()?;
    draw_lines(
        &mut chart,
        &[Line {
            name: "minimum film",
            x: &tr.crank_deg,
            y: &tr.min_film_um,
            color: BLUE,
            dashed: false,
        }],
    )?;
    root.present()?;
    Ok(())
}

/// The three cycle plots of one preset; returns the markdown that embeds them.
fn preset_plots(img: &Path, preset: &str, run: &Run) -> Res<String> {
    let tr = run.traces();
    let cycle = cycle_deg(preset);
    let film = format!("{preset}-film.svg");
    let friction = format!("{preset}-friction.svg");
    let pressure = format!("{preset}-pressure.svg");
    film_plot(
        &img.join(&film),
        &format!("{preset}: minimum film"),
        cycle,
        tr,
    )?;
    cycle_plot(
        &img.join(&friction),
        &format!("{preset}: friction on the ring (+ toward the head)"),
        "friction [N]",
        cycle,
        &[
            Line {
                name: "total",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.friction_n,
                color: BLACK,
            },
            Line {
                name: "viscous",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.viscous_friction_n,
                color: BLUE,
            },
            Line {
                name: "boundary",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.boundary_friction_n,
                color: RED,
            },
        ],
    )?;
    cycle_plot(
        &img.join(&pressure),
        &format!("{preset}: gas pressures"),
        "pressure [bar]",
        cycle,
        &[
            Line {
                name: "cylinder",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.cylinder_pressure_bar,
                color: RED,
            },
            Line {
                name: "behind the ring (back pressure)",
                dashed: true,
                x: &tr.crank_deg,
                y: &tr.back_pressure_bar,
                color: GREEN,
            },
            Line {
                name: "below the ring",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.second_land_pressure_bar,
                color: BLUE,
            },
        ],
    )?;
    Ok(format!(
        "### {preset}\n\n![{preset} minimum film](img/{film})\n\n\
         ![{preset} friction](img/{friction})\n\n![{preset} pressures](img/{pressure})\n"
    ))
}

/// The diesel's mid-stroke film against speed, with the seed's ranges.
fn speed_plot(path: &Path, points: &[FilmPoint]) -> Res<()> {
    let y_hi = points
        .iter()
        .map(|p| p.3)
        .chain(SEED001_FILM.iter().map(|f| f.2))
        .fold(0.0, f64::max)
        * 1.1;
    let root = SVGBackend::new(path, (800, 400)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "diesel-95x117, SAE 20W40: mid-stroke film against speed",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..7600.0, 0.0..y_hi)?;
    chart
        .configure_mesh()
        .x_desc("engine speed [rpm]")
        .y_desc("film [um]")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .draw()?;
    let ours = BLUE;
    chart
        .draw_series(LineSeries::new(
            points.iter().map(|p| (p.0, p.1)),
            ours.stroke_width(2),
        ))?
        .label("ours: mid-stroke film (summary)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], ours.stroke_width(2)));
    chart.draw_series(
        points
            .iter()
            .map(|p| Circle::new((p.0, p.1), 4, ours.filled())),
    )?;
    let band = RGBColor(100, 150, 255);
    chart
        .draw_series(points.iter().map(|p| {
            PathElement::new(
                vec![(p.0 - 60.0, p.2), (p.0 - 60.0, p.3)],
                band.stroke_width(3),
            )
        }))?
        .label("ours: min film over the middle third of the strokes")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], band.stroke_width(3)));
    let seed = RED;
    chart
        .draw_series(SEED001_FILM.iter().map(|f| {
            PathElement::new(
                vec![(f.0 + 60.0, f.1), (f.0 + 60.0, f.2)],
                seed.stroke_width(5),
            )
        }))?
        .label("seed 001: mid-stroke film range (top ring)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], seed.stroke_width(5)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    root.present()?;
    Ok(())
}

fn section_plots(
    md: &mut String,
    img: &Path,
    defaults: &[(&'static str, Run)],
    points: &[FilmPoint],
) -> Res<()> {
    writeln!(md, "## 6. Plots\n")?;
    writeln!(
        md,
        "Each preset at its defaults (crank step 1 deg at the dead centres and 6 deg at mid-stroke, 61 nodes). Friction is the force of the \
         liner on the ring, + toward the head; the film is the minimum film across the ring \
         face.\n"
    )?;
    for (preset, run) in defaults {
        let text = preset_plots(img, preset, run)?;
        writeln!(md, "{text}")?;
    }
    writeln!(
        md,
        "Smoothness of the viscous friction (mean |second difference| per step, \
         40-130 deg of the expansion stroke against 220-310 deg of the next stroke, whose \
         pressures are low; the two windows sit at the same places of their half strokes, so \
         the grid spacing is the same in both): a ratio above 1 is roughness that the gas \
         load brings, from the film's boundaries (rupture or inlet meniscus) moving from node \
         to node. Until the pressure-driven shear was weighted by the film fraction like the \
         Couette shear (src/film/friction.rs), a node whose theta converged to 1 - 1e-13 lost \
         that shear entirely, and these ratios were 14-35; the rest is a grid effect of the \
         order of a per cent of the viscous friction (turnbull: 0.08 N on about 5 N).\n"
    )?;
    writeln!(
        md,
        "| preset | expansion 40-130 deg [N] | 220-310 deg [N] | ratio |"
    )?;
    writeln!(md, "|---|---|---|---|")?;
    for (preset, run) in defaults {
        let tr = run.traces();
        let v = &tr.viscous_friction_n;
        let rough = |lo: f64, hi: f64| {
            let d: Vec<f64> = (1..v.len() - 1)
                .filter(|&i| tr.crank_deg[i] >= lo && tr.crank_deg[i] <= hi)
                .map(|i| (v[i + 1] - 2.0 * v[i] + v[i - 1]).abs())
                .collect();
            d.iter().sum::<f64>() / d.len().max(1) as f64
        };
        let (a, b) = (rough(40.0, 130.0), rough(220.0, 310.0));
        writeln!(
            md,
            "| {preset} | {} | {} | {} |",
            sig(a, 3),
            sig(b, 3),
            sig(a / b, 3)
        )?;
    }
    writeln!(md)?;
    speed_plot(&img.join("diesel-film-vs-speed.svg"), points)?;
    writeln!(
        md,
        "### diesel-95x117: mid-stroke film against speed\n\n\
         Ours (blue, with the middle-third range drawn just left of each point) against seed \
         001's ranges (red, just right of 800, 3000 and 7000 rpm).\n\n\
         ![diesel film against speed](img/diesel-film-vs-speed.svg)\n"
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 6b. Ring-pack gas flow
// ---------------------------------------------------------------------------------------

/// Trapped intake mass per cycle of a preset's built-in pressure model [kg]:
/// p_intake V(IVC) / (R T_intake), with the model's 320 K.
fn intake_mass_kg(preset: &str) -> f64 {
    let p = ringpack::presets::find(preset).expect("a preset");
    let strokes = if p.strokes == 2 {
        ringpack::engine::Strokes::Two
    } else {
        ringpack::engine::Strokes::Four
    };
    let g = ringpack::engine::Geometry::new(
        p.bore_mm * 1e-3,
        p.crank_radius_mm * 1e-3,
        p.rod_length_mm * 1e-3,
        p.combustion.compression_ratio,
        strokes,
    )
    .expect("preset geometry");
    p.combustion.intake_pressure_bar * 1e5 * g.volume_m3(p.combustion.ivc_deg) / (287.0 * 320.0)
}

fn section_gas(
    rn: &mut Runner,
    md: &mut String,
    img: &Path,
    defaults: &[(&'static str, Run)],
) -> Res<()> {
    writeln!(
        md,
        "## 6b. Ring-pack gas flow
"
    )?;
    writeln!(
        md,
        "The coupled gas model (src/gas/): five volumes (top land, top groove, second land, \
         second groove, third land) between the cylinder and the crankcase, nine isentropic \
         orifices (the rings' end gaps, the top ring's two flank clearances from its lift, the \
         second ring's flanks, the oil ring, and the top ring's face while it is collapsed), \
         isothermal at the piston temperature, the top ring's axial motion and its radial \
         collapse. Blow-by is the net gas mass into the crankcase per cycle; the \
         gas mass balance is the cycle's |in - out - change stored| over the flow. The intake \
         mass is the trapped charge of the built-in pressure model, p_intake V(IVC) / (R 320 K).\n"
    )?;
    writeln!(
        md,
        "| preset | blow-by [mg/cycle] | [L/min] | intake [mg/cycle] | blow-by share | leakage power [W] | friction power [W] | total loss [W] | ring off its lower flank | largest lift [um] | gas mass balance |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|")?;
    for (preset, run) in defaults {
        let s = &run.resp.summary;
        let intake = intake_mass_kg(preset) * 1e6;
        let bb = s.blowby_mg_per_cycle.unwrap_or(f64::NAN);
        writeln!(
            md,
            "| {preset} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1e} |",
            sig(bb, 3),
            sig(s.blowby_l_per_min.unwrap_or(f64::NAN), 3),
            sig(intake, 4),
            pct(bb / intake),
            sig(s.gas_leakage_power_w.unwrap_or(f64::NAN), 3),
            sig(s.friction_power_w, 3),
            sig(s.total_loss_power_w.unwrap_or(f64::NAN), 3),
            pct(s.ring_lifted_share.unwrap_or(f64::NAN)),
            sig(s.max_ring_lift_um.unwrap_or(f64::NAN), 3),
            run.resp
                .diagnostics
                .gas_mass_balance_residual
                .unwrap_or(f64::NAN)
        )?;
    }
    writeln!(
        md,
        "\nPublished ranges: a passenger-car top ring at full load passes blow-by of order \
         0.5-1.5 % of the intake mass; seed 000 reports total ring losses of about 278 W (60.3 W \
         is its 21.7 % rise under CDA) for its SI engine, friction and leakage together. Ours \
         are below both for turnbull2021-si. The reasons: the only steady leak path past a \
         seated top ring here is its hot end gap (0.11 mm running gap times the 0.3 mm land \
         clearance, 0.033 mm^2); a round bore and unworn liner, no ring twist, and no flow \
         across the running face while the film carries the ring (the default designs never \
         collapse); and the flank clearance of a seated ring is a 0.01 um leakage gap. Real rings leak more through bore distortion (the 2D \
         issue), twist and flutter. The pack dimensions are assumed (the preset notes): blow-by \
         scales with them, not with the seeds.\n"
    )?;
    // End gap and tension sweeps.
    writeln!(md, "### turnbull2021-si: end gap and tension\n")?;
    writeln!(
        md,
        "| cold end gap [mm] | hot end gap [mm] | tension [N] | blow-by [mg/cycle] | leakage power [W] | FMEP [kPa] |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    for (gap, tension) in [
        (0.2, 11.5),
        (0.3, 11.5),
        (0.5, 11.5),
        (0.3, 6.0),
        (0.3, 30.0),
    ] {
        let body = json!({"design": {"end_gap_mm": gap, "tension_n": tension}});
        match rn.eval(&format!("turnbull gap {gap} tension {tension}"), body) {
            Ok(r) => {
                let s = &r.resp.summary;
                writeln!(
                    md,
                    "| {gap} | {} | {tension} | {} | {} | {} |",
                    sig(s.hot_end_gap_mm, 3),
                    sig(s.blowby_mg_per_cycle.unwrap_or(f64::NAN), 4),
                    sig(s.gas_leakage_power_w.unwrap_or(f64::NAN), 4),
                    sig(s.fmep_kpa, 4)
                )?;
            }
            Err(e) => writeln!(md, "| {gap} | | {tension} | input error: {e} |||")?,
        }
    }
    writeln!(
        md,
        "\nA larger gap gives more blow-by, by less than in proportion: the flank paths \
         that open while the ring moves between its flanks carry a share that does not \
         depend on the gap. Tension does not change the blow-by of the default design: the \
         ring never collapses (below), so its only path to the gas is the friction force in \
         the ring's axial balance.\n"
    )?;
    // Radial collapse: where tension reaches the gas.
    writeln!(
        md,
        "### Radial collapse and tension
"
    )?;
    writeln!(
        md,
        "The top ring collapses (src/gas/collapse.rs) when the gas on its face pushes it \
         inward harder than the groove gas and its elastic pressure push it out, \
         (p_groove + p_e) < p_face. p_face is seed 001's linear profile \
         (p_top land + p_second land)/2 while a film carries the ring; where no film does at \
         any gap, because the trailing land's gas fills the face (the film's cavity is vented \
         there), it is that land's pressure (src/cycle/face.rs). The face then stands off the \
         liner on a gas gap that opens until the face flow restores the balance (at most the \
         groove's back depth); no film carries or shears it meanwhile. Tension sets p_e: it \
         decides whether the ring collapses where the pressures across the face are of the \
         order of p_e, and matters little where they are tens of bar.\n"
    )?;
    writeln!(
        md,
        "| case | tension [N] | p_e [bar] | collapsed share | largest collapse gap [um] | blow-by [mg/cycle] | FMEP [kPa] | failed steps |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    let collapse_cases: [(&str, serde_json::Value, &[f64]); 3] = [
        ("turnbull2021-si, 3000 rpm", json!({}), &[4.0, 11.5, 25.0]),
        (
            "turnbull2021-si, 2 mm ring, 7000 rpm",
            json!({"design": {"axial_height_mm": 2.0}, "operating": {"speed_rpm": 7000}}),
            &[4.0, 11.5, 25.0],
        ),
        (
            "diesel-95x117",
            json!({"preset": "diesel-95x117"}),
            &[5.0, 15.0, 30.0],
        ),
    ];
    for (name, base, tensions) in collapse_cases {
        for t in tensions {
            let mut body = base.clone();
            body["design"]["tension_n"] = json!(t);
            let r = rn.eval(&format!("collapse {name} {t} N"), body.clone())?;
            let s = &r.resp.summary;
            let req = request_of(&body).expect("a valid request");
            let case = ringpack::request::resolve(&req)
                .expect("a valid request")
                .case;
            let p_e = case.ring.elastic_pressure(case.geometry.bore_m);
            writeln!(
                md,
                "| {name} | {t} | {} | {} | {} | {} | {} | {} |",
                sig(p_e / 1e5, 3),
                pct(s.ring_collapsed_share.unwrap_or(f64::NAN)),
                sig(s.max_collapse_gap_um.unwrap_or(f64::NAN), 3),
                sig(s.blowby_mg_per_cycle.unwrap_or(f64::NAN), 4),
                sig(s.fmep_kpa, 4),
                r.resp.diagnostics.failed_steps + r.resp.diagnostics.gas_failed_steps
            )?;
        }
    }
    writeln!(
        md,
        "\n- **Default SI design**: gas-loaded, it never collapses; blow-by is the same to \
         0.3 % from 4 to 25 N.\n\
         - **Heavy ring at high speed** (forward collapse): inertia holds the 2 mm ring on its \
         upper flank at firing, the groove then sees the second land, and the top land's gas \
         on the face, tens of bar above the groove, pushes it off the liner for as long as it \
         sits there, whatever its tension (the same steps from 4 to 25 N); the face opens until \
         the face flow has charged the second land. More tension narrows the gap and lowers \
         the blow-by (the trend of issue 3). The pack then stays charged through the cycle \
         (the ring sits on its upper flank throughout, the second land above the cylinder), \
         which is why this blow-by is an order of magnitude above the default's.\n\
         - **Diesel, light ring** (reverse collapse): late in the expansion and in the \
         exhaust stroke the second land stands above the top land; where it trails, its gas \
         fills the face and pushes the ring inward, and the second land vents back to the \
         cylinder past the face (blow-back, the path by which oil reaches the combustion \
         chamber). The net blow-by is not monotone in tension: the vented gas no longer \
         reaches the crankcase, but the collapse also changes the ring's lift. At the preset's \
         30 N the ring does not collapse.\n\
         - Before the collapse model every such step failed (the film cannot carry a load \
         below the mean of its edge pressures), and before the face took the film's verdict \
         (src/cycle/face.rs) the steps where the trailing land's gas filled the face failed \
         (diesel-95x117 above 4500 rpm: 5 to 17 steps a cycle).\n"
    )?;
    for (preset, run) in defaults {
        let tr = run.traces();
        let cycle = cycle_deg(preset);
        let pres = format!("{preset}-gas-pressures.svg");
        let flow = format!("{preset}-gas-flow.svg");
        let lift = format!("{preset}-ring-lift.svg");
        cycle_plot(
            &img.join(&pres),
            &format!("{preset}: pressures in the ring pack"),
            "pressure [bar]",
            cycle,
            &[
                Line {
                    name: "cylinder",
                    dashed: false,
                    x: &tr.crank_deg,
                    y: &tr.cylinder_pressure_bar,
                    color: RED,
                },
                Line {
                    name: "top land (above the ring)",
                    dashed: true,
                    x: &tr.crank_deg,
                    y: &tr.top_land_pressure_bar,
                    color: BLACK,
                },
                Line {
                    name: "top groove (behind the ring)",
                    dashed: true,
                    x: &tr.crank_deg,
                    y: &tr.back_pressure_bar,
                    color: GREEN,
                },
                Line {
                    name: "second land (below the ring)",
                    dashed: false,
                    x: &tr.crank_deg,
                    y: &tr.second_land_pressure_bar,
                    color: BLUE,
                },
            ],
        )?;
        cycle_plot(
            &img.join(&flow),
            &format!("{preset}: gas flows (+ toward the crankcase)"),
            "mass flow [mg/s]",
            cycle,
            &[
                Line {
                    name: "past the top ring (gap and groove)",
                    dashed: false,
                    x: &tr.crank_deg,
                    y: &tr.top_ring_leak_mg_per_s,
                    color: RED,
                },
                Line {
                    name: "into the crankcase (blow-by)",
                    dashed: false,
                    x: &tr.crank_deg,
                    y: &tr.blowby_mg_per_s,
                    color: BLUE,
                },
            ],
        )?;
        cycle_plot(
            &img.join(&lift),
            &format!("{preset}: top ring lift off its groove's lower flank"),
            "lift [um]",
            cycle,
            &[Line {
                name: "lift",
                dashed: false,
                x: &tr.crank_deg,
                y: &tr.ring_lift_um,
                color: BLACK,
            }],
        )?;
        writeln!(
            md,
            "### {preset}\n\n![{preset} pack pressures](img/{pres})\n\n![{preset} gas flows](img/{flow})\n\n![{preset} ring lift](img/{lift})\n"
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 7. How to read this
// ---------------------------------------------------------------------------------------

fn section_reading(md: &mut String) -> Res<()> {
    writeln!(md, "## 7. How to read this: what differs and why\n")?;
    let points = [
        "The solver is 1D axisymmetric here (fidelity `1d`): one film across the ring face, the \
         same all around the bore; no bore distortion, ring conformability or end-gap effects \
         on the film.",
        "The inlet is fully flooded unless `operating.oil_supply_um` is given. A real top ring \
         runs on the oil the rings below leave on the liner (seed 001's AVL Excite model tracks \
         oil transport; seed 003 discusses starvation), and a starved inlet thins the film, \
         most of all at high speed and in mid-stroke. Fully flooded films are an upper bound: \
         this is the first suspect for our diesel mid-stroke films being well above seed \
         001's, and for the ratio 7000/800 rpm.",
        "The film near the dead centres carries the time-discretisation error of the crank \
         step (section 1; the storage term is BDF2): the crank-step order table gives the \
         observed order and how far the default step is from the limit there. FMEP is \
         insensitive to it.",
        "The pressures above, behind and below the ring come from the coupled ring-pack gas \
         model (section 6b), with pack dimensions assumed for every preset (the seeds give \
         none). When the ring sits on its upper flank (late expansion to the intake stroke) \
         the groove takes the second land's pressure, which then loads the film from behind: \
         FMEP and the mid-stroke films differ from the uncoupled rule's for that reason \
         (turnbull2021-si: 2.55 kPa uncoupled, about 2.65 kPa coupled).",
        "The ring moves axially in its groove but does not twist: its face is always square to \
         the liner. Radial collapse (the pressure above the ring beating the back pressure and \
         the elastic pressure together) is a lumped balance (src/gas/collapse.rs, no seed \
         model): the ring leaves the liner and the gas flows past its face.",
        "Cylinder pressure comes from a single-zone Wiebe model calibrated to a peak; the seeds \
         show measured or simulated curves without numbers. Liner temperatures, ring tension, \
         crown height and some roughnesses are assumed where the seeds give none (the notes \
         below, also `ringpack presets`).",
        "Seed 001's friction power and its 190.5 N peak are for the whole pack (top, second and \
         oil ring); ours is the top ring alone. Seed 001's film figures are of the top ring.",
        "Seed 002 reports forces per unit circumference; ours are divided by pi x bore. Its \
         'contact' friction is the asperity (boundary) friction, its 'hydrodynamic' the \
         viscous shear.",
    ];
    for p in points {
        writeln!(md, "- {p}")?;
    }
    writeln!(md, "\n### Preset notes (`ringpack presets`)\n")?;
    for p in ringpack::presets::all() {
        writeln!(md, "**{}** ({}):\n", p.name, p.source)?;
        for n in p.notes {
            writeln!(md, "- {n}")?;
        }
        writeln!(md)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 6c. Emissions and cylinder deactivation
// ---------------------------------------------------------------------------------------

fn section_emissions(rn: &mut Runner, md: &mut String, img: &Path) -> Res<()> {
    use ringpack::emissions::shayler::{indices, Mixture};
    writeln!(md, "## 6c. Emissions and cylinder deactivation\n")?;
    writeln!(
        md,
        "Engine-out indices from the Shayler et al. functions of seed 000 (eq 20-30; \
         src/emissions/shayler.rs, with eq 28's numerator coefficient and dilution sign \
         resolved), at MBT timing, no EGR, 7 % residual gas unless stated:\n"
    )?;
    writeln!(
        md,
        "| AFR | phi | EI CO [g/kg] | EI HC [g/kg] | EI NOx [g/kg] |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    let base = Mixture {
        afr: 14.6,
        afr_stoich: 14.6,
        mbtd_deg: 0.0,
        egr_percent: 0.0,
        burnt_gas_fraction: 0.07,
    };
    for afr in [11.0, 12.5, 13.5, 14.6, 15.5, 16.5, 18.0, 20.0] {
        let m = Mixture { afr, ..base };
        let i = indices(&m);
        writeln!(
            md,
            "| {afr} | {} | {} | {} | {} |",
            sig(m.phi(), 3),
            sig(i.co, 3),
            sig(i.hc, 3),
            sig(i.nox, 3)
        )?;
    }
    writeln!(
        md,
        "\n| spark retard from MBT [deg] | EGR [%] | EI HC [g/kg] | EI NOx [g/kg] |"
    )?;
    writeln!(md, "|---|---|---|---|")?;
    for (mbtd, egr) in [
        (0.0, 0.0),
        (5.0, 0.0),
        (10.0, 0.0),
        (10.0, 5.0),
        (10.0, 10.0),
    ] {
        let x_b = 0.07 + 0.93 * egr / 100.0;
        let i = indices(&Mixture {
            mbtd_deg: mbtd,
            egr_percent: egr,
            burnt_gas_fraction: x_b,
            ..base
        });
        writeln!(
            md,
            "| {mbtd} | {egr} | {} | {} |",
            sig(i.hc, 3),
            sig(i.nox, 3)
        )?;
    }
    writeln!(
        md,
        "\nCO rises steeply rich of stoichiometric; NOx peaks slightly lean (AFR 16.3 before \
         dilution). With the printed constants, retarding the spark from MBT lowers HC (eq 24: \
         a = fn4 fn5 < 0 below phi 1.37) as well as NOx, as in engines (a later burn leaves \
         hotter exhaust that oxidises more HC); EGR raises HC at a retarded timing (it weakens \
         that reduction). Issue 4 expected HC to rise with retard: the seed's own constants \
         say otherwise, and we keep them.\n"
    )?;

    // The ring's share, default design.
    let r = rn.eval("emissions, turnbull default", json!({}))?;
    let case = ringpack::request::resolve(&ringpack::EvalRequest::default())
        .expect("the default request")
        .case;
    let eta_i = case
        .emissions
        .as_ref()
        .map_or(f64::NAN, |e| 1.0 / (e.fuel_per_work_kg_j * 44e6));
    let s = &r.resp.summary;
    writeln!(
        md,
        "### The ring's emissions, turnbull2021-si default design\n"
    )?;
    writeln!(
        md,
        "| crevice unburnt charge [mg/cycle] | of the charge | ring CO [g/h] | ring HC [g/h] | ring NOx [g/h] | ring losses [W] |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    let cu = s.crevice_unburnt_mg_per_cycle.unwrap_or(f64::NAN);
    writeln!(
        md,
        "| {} | {} | {} | {} | {} | {} |",
        sig(cu, 3),
        pct(cu / (intake_mass_kg("turnbull2021-si") * 1e6)),
        sig(s.ring_co_g_per_h.unwrap_or(f64::NAN), 3),
        sig(s.ring_hc_g_per_h.unwrap_or(f64::NAN), 3),
        sig(s.ring_nox_g_per_h.unwrap_or(f64::NAN), 3),
        sig(s.total_loss_power_w.unwrap_or(f64::NAN), 3)
    )?;
    writeln!(
        md,
        "\nThe ring's CO and NOx are the fuel that pays for its friction and leakage (at the \
         cylinder's own fuel per unit of indicated work, from its trapped charge and p dV loop) \
         times the indices. Its HC adds the crevice's: 13.5 % of the unburnt fuel entering \
         the top-land crevice, a calibration that makes it 38 % of the cylinder's engine-out HC \
         at this design (the crevices' share in Cheng et al., SAE 932708). Seed 000 quotes \
         4-8 % of the charge trapped in the crevices (Namazian & Heywood); the top-land crevice \
         alone takes in the share above. The built-in pressure model has no heat transfer \
         beyond its polytropic indices, so its indicated efficiency ({} with a gasoline \
         heating value of 44 MJ/kg) is above an engine's (0.35-0.4): the ring's fuel, CO and \
         NOx are that much low.\n",
        sig(eta_i, 3)
    )?;
    writeln!(
        md,
        "| design | crevice unburnt [mg/cycle] | ring HC [g/h] | ring CO [g/h] | ring NOx [g/h] |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    for (label, body) in [
        (
            "cold end gap 0.2 mm",
            json!({"design": {"end_gap_mm": 0.2}}),
        ),
        ("cold end gap 0.3 mm (default)", json!({})),
        (
            "cold end gap 0.5 mm",
            json!({"design": {"end_gap_mm": 0.5}}),
        ),
        ("tension 6 N", json!({"design": {"tension_n": 6.0}})),
        ("tension 25 N", json!({"design": {"tension_n": 25.0}})),
    ] {
        let r = rn.eval(&format!("emissions, {label}"), body)?;
        let s = &r.resp.summary;
        writeln!(
            md,
            "| {label} | {} | {} | {} | {} |",
            sig(s.crevice_unburnt_mg_per_cycle.unwrap_or(f64::NAN), 4),
            sig(s.ring_hc_g_per_h.unwrap_or(f64::NAN), 4),
            sig(s.ring_co_g_per_h.unwrap_or(f64::NAN), 4),
            sig(s.ring_nox_g_per_h.unwrap_or(f64::NAN), 4)
        )?;
    }
    writeln!(
        md,
        "\nA larger end gap passes more gas through the top-land crevice, so more unburnt \
         charge enters it; more tension raises the friction and so the ring's CO and NOx.\n"
    )?;

    // The seed 000 study.
    writeln!(
        md,
        "### Seed 000's study: 4 cylinders, 2 deactivated against none, 3000 rpm\n"
    )?;
    let study = |rn: &mut Runner, label: &str, extra: Value| -> Res<(EvalResponse, EvalResponse)> {
        let mut a = json!({"operating": {"engine": {"cylinders": 4, "deactivated": 0}}});
        let mut b = json!({"operating": {"engine": {"cylinders": 4, "deactivated": 2}}});
        if let Value::Object(m) = extra {
            for (k, v) in m {
                a["operating"][&k] = v.clone();
                b["operating"][&k] = v;
            }
        }
        let ra = rn.eval(&format!("{label}, normal engine"), a)?;
        let rb = rn.eval(&format!("{label}, CDA engine"), b)?;
        Ok((ra.resp, rb.resp))
    };
    let (full_n, full_c) = study(rn, "CDA study, full load", json!({}))?;
    let (part_n, part_c) = study(
        rn,
        "CDA study, part load",
        json!({"intake_pressure_bar": 0.5, "peak_pressure_bar": 32.0}),
    )?;
    writeln!(
        md,
        "| figure | normal, full load | CDA, full load | change | seed 000 change | normal, part load | CDA, part load | change |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    type Pick = fn(&ringpack::report::EngineOut) -> f64;
    let rows: [(&str, Pick, &str); 7] = [
        (
            "ring losses, friction + leakage [W]",
            |e| e.total_loss_power_w,
            "+21.7 % (+60.3 W)",
        ),
        ("ring friction [W]", |e| e.friction_power_w, "-"),
        ("ring gas leakage [W]", |e| e.gas_leakage_power_w, "-"),
        ("fuel [g/h]", |e| e.fuel_g_per_h.unwrap_or(f64::NAN), "-"),
        ("CO [g/h]", |e| e.co_g_per_h.unwrap_or(f64::NAN), "-8.5 %"),
        ("HC [g/h]", |e| e.hc_g_per_h.unwrap_or(f64::NAN), "-8.7 %"),
        ("NOx [g/h]", |e| e.nox_g_per_h.unwrap_or(f64::NAN), "-10 %"),
    ];
    let (en, ec, pn, pc) = (
        full_n.engine.as_ref().expect("engine"),
        full_c.engine.as_ref().expect("engine"),
        part_n.engine.as_ref().expect("engine"),
        part_c.engine.as_ref().expect("engine"),
    );
    for (name, f, seed) in rows {
        writeln!(
            md,
            "| {name} | {} | {} | {} | {seed} | {} | {} | {} |",
            sig(f(en), 4),
            sig(f(ec), 4),
            pct(f(ec) / f(en) - 1.0),
            sig(f(pn), 4),
            sig(f(pc), 4),
            pct(f(pc) / f(pn) - 1.0)
        )?;
    }
    writeln!(
        md,
        "\nPer cylinder (full load; cylinders: of the normal engine for the normal mode, of \
         the CDA engine for the others):\n\n| mode | cylinders | peak pressure [bar] | min film [um] | friction [W] | leakage [W] | blow-by [mg/cycle] | EI NOx [g/kg] |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    let mut traces = Vec::new();
    for (mode, label) in [
        ("normal", "normal"),
        ("cda_active", "CDA active"),
        ("cda_deactivated", "CDA deactivated"),
    ] {
        let r = rn.eval(
            &format!("CDA mode {mode}"),
            json!({"operating": {"cylinder_mode": mode}}),
        )?;
        let s = &r.resp.summary;
        let n = match mode {
            "normal" => en.cylinders,
            _ => ec
                .modes
                .iter()
                .find(|m| serde_json::to_value(m.mode).is_ok_and(|v| v == mode))
                .map_or(0, |m| m.cylinders),
        };
        let tr = r.traces();
        let peak = tr.cylinder_pressure_bar.iter().cloned().fold(0.0, f64::max);
        writeln!(
            md,
            "| {label} | {n} | {} | {} | {} | {} | {} | {} |",
            sig(peak, 3),
            sig(s.min_film_um, 3),
            sig(s.friction_power_w, 3),
            sig(s.gas_leakage_power_w.unwrap_or(f64::NAN), 3),
            sig(s.blowby_mg_per_cycle.unwrap_or(f64::NAN), 3),
            sig(s.ei_nox_g_per_kg.unwrap_or(f64::NAN), 3)
        )?;
        traces.push((
            label,
            tr.crank_deg.clone(),
            tr.cylinder_pressure_bar.clone(),
            tr.min_film_um.clone(),
        ));
    }
    let shut = &traces[2].2;
    let (spring_lo, spring_hi) = shut
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let colors = [BLACK, RED, BLUE];
    let lines_p: Vec<Line> = traces
        .iter()
        .zip(colors)
        .map(|((name, x, p, _), color)| Line {
            name,
            x,
            y: p,
            color,
            dashed: false,
        })
        .collect();
    cycle_plot(
        &img.join("cda-pressure.svg"),
        "turnbull2021-si: cylinder pressure by mode",
        "pressure [bar]",
        720.0,
        &lines_p,
    )?;
    let lines_h: Vec<Line> = traces
        .iter()
        .zip(colors)
        .map(|((name, x, _, h), color)| Line {
            name,
            x,
            y: h,
            color,
            dashed: false,
        })
        .collect();
    cycle_plot(
        &img.join("cda-film.svg"),
        "turnbull2021-si: minimum film by mode",
        "minimum film [um]",
        720.0,
        &lines_h,
    )?;
    writeln!(
        md,
        "\n![pressure by mode](img/cda-pressure.svg)\n\n![film by mode](img/cda-film.svg)\n"
    )?;
    writeln!(
        md,
        "Why ours differ from the seed's:\n\n\
         - **Ring losses** rise by about the seed's amount in watts ({} W against 60.3 W) but \
         more in per cent: our normal engine's top rings lose {} W against the seed's about \
         278 W (section 6b: a round bore, no twist, assumed pack data), so the same increase \
         is a larger share.\n\
         - **Fuel, CO and HC**: at full load the normal engine is unthrottled, so closing two \
         cylinders saves no throttling loss: the active cylinders need an intake pressure near \
         2 bar to carry the load (a boosted engine; the seed's 'full load' CDA point must be a \
         part load, its Fig. 4 gives no numbers), and the fuel falls only by the pumping work \
         gained. At part load (0.5 bar intake, right-hand columns) opening the throttle saves \
         more. CO and HC follow the fuel because their indices depend on the mixture alone, \
         which CDA does not change here.\n\
         - **NOx** rises in ours: the active cylinders breathe at a higher intake pressure, so \
         their residual gas falls (as 1/s, engine/cda.rs) and eq 28's dilution factor raises \
         the index. The seed reports -10 % without saying how its burned fraction changes; held \
         at the normal residual, our NOx would follow the fuel.\n\
         - The deactivated cylinder's pressure is a gas spring holding the charge at which the \
         ring pack passes no net gas ({} bar at BDC, {} bar at each TDC); the seed's measured \
         trace (its Fig. 4) peaks above the firing ones, which our model does not: it is an \
         equilibrium, not a just-shut cylinder.\n",
        sig(ec.total_loss_power_w - en.total_loss_power_w, 3),
        sig(en.total_loss_power_w, 3),
        sig(spring_lo, 3),
        sig(spring_hi, 3)
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Appendix: diagnostics of every run
// ---------------------------------------------------------------------------------------

fn section_diagnostics(md: &mut String, rn: &Runner, total_s: f64) -> Res<()> {
    writeln!(md, "## Appendix: diagnostics of every run\n")?;
    let flagged = rn.flagged();
    if flagged.is_empty() {
        writeln!(
            md,
            "Every run converged (all steps converged and the cycle became periodic).\n"
        )?;
    } else {
        writeln!(md, "**Runs whose diagnostics flag a problem:**\n")?;
        for r in flagged {
            writeln!(md, "- {}", r.label)?;
        }
        writeln!(md)?;
    }
    writeln!(
        md,
        "| run | converged | cycles | periodicity residual | failed steps | fallback steps | \
         mass-balance residual | load residual | Newton its / step | wall [s] |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|")?;
    for r in &rn.log {
        match &r.outcome {
            Ok(d) => writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.2} |",
                r.label,
                yes_no(d.converged),
                d.cycles,
                sig(d.periodicity_residual, 2),
                d.failed_steps,
                d.fallback_steps,
                sig(d.max_mass_balance_residual, 2),
                sig(d.max_load_residual, 2),
                d.mean_newton_iterations_per_step,
                r.wall_s
            )?,
            Err(e) => writeln!(md, "| {} | input error: {e} ||||||||| ", r.label)?,
        }
    }
    writeln!(
        md,
        "\n{} runs, {:.1} s in all on this machine (single thread).",
        rn.log.len(),
        total_s
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------

/// What issue 13 moved: the figures of the report before it (main at 4bbb244,
/// quoted from that report) beside the same figures now and the seeds'.
fn section_issue13(rn: &mut Runner, md: &mut String) -> Res<()> {
    writeln!(
        md,
        "### What the gas-aware cavity and the oil data moved (issue 13)\n"
    )?;
    writeln!(
        md,
        "Before: this report as generated at commit 4bbb244 (a fixed 101.325 kPa cavity, \
         SAE 10W40 from seed 001 Table 4, an inlet supply of h_oil/h_in). Now: this run.\n"
    )?;
    writeln!(md, "| figure | before | now | seed |")?;
    writeln!(md, "|---|---|---|---|")?;
    let summary =
        |rn: &mut Runner, label: &str, body: Value| rn.eval(label, body).map(|r| r.resp.summary);
    let si = summary(rn, "issue 13: turnbull default", json!({}))?;
    writeln!(
        md,
        "| turnbull2021-si FMEP [kPa] | 2.647 | {:.3} | - |",
        si.fmep_kpa
    )?;
    writeln!(
        md,
        "| turnbull2021-si min film [um] | 0.1593 | {:.4} | - |",
        si.min_film_um
    )?;
    writeln!(
        md,
        "| turnbull2021-si mid-stroke film [um] | 4.69 | {:.2} | - |",
        si.mid_stroke_film_um
    )?;
    writeln!(
        md,
        "| turnbull2021-si blow-by [mg/cycle] | 0.574 | {:.3} | - |",
        si.blowby_mg_per_cycle.unwrap_or(f64::NAN)
    )?;
    let part = summary(
        rn,
        "issue 13: turnbull part load",
        json!({"operating": {"intake_pressure_bar": 0.5, "peak_pressure_bar": 32}}),
    )?;
    writeln!(
        md,
        "| part load (0.5 bar, 32 bar peak): peak friction [N] | 214 (at 557 deg, pushing the ring) | {:.1} | - |",
        part.peak_friction_n
    )?;
    let engine = |rn: &mut Runner, d: u32| -> Res<f64> {
        let r = rn.eval(
            &format!("issue 13: engine 4 cylinders, {d} deactivated"),
            json!({"operating": {"engine": {"cylinders": 4, "deactivated": d}}}),
        )?;
        Ok(r.resp.engine.map_or(f64::NAN, |e| e.total_loss_power_w))
    };
    let (n, c) = (engine(rn, 0)?, engine(rn, 2)?);
    writeln!(
        md,
        "| CDA: ring losses, 2 of 4 cylinders shut, full load [W] | 158.0 -> 215.0 (+36.0 %) | {:.1} -> {:.1} ({:+.1} %) | +21.7 % |",
        n,
        c,
        100.0 * (c / n - 1.0)
    )?;
    for (rpm, before, seed) in [
        (800.0, 1.73, "0.7 - 1.5"),
        (3000.0, 5.99, "2.4 - 2.6"),
        (7000.0, 1.57, "3.4 - 4"),
    ] {
        let d = summary(
            rn,
            &format!("issue 13: diesel {rpm} rpm"),
            json!({"preset": "diesel-95x117", "operating": {"speed_rpm": rpm}}),
        )?;
        writeln!(
            md,
            "| diesel-95x117 {rpm:.0} rpm, 20W40: mid-stroke film [um] | {before} | {:.2} | {seed} |",
            d.mid_stroke_film_um
        )?;
    }
    let oil = |rn: &mut Runner, label: &str, oil: Value| {
        summary(
            rn,
            label,
            json!({"preset": "diesel-95x117", "operating": {"speed_rpm": 5000, "oil": oil}}),
        )
        .map(|s| s.mid_stroke_film_um)
    };
    let thick = oil(rn, "issue 13: 20W40 at 5000 rpm", json!("sae20w40"))?;
    let t3 = oil(
        rn,
        "issue 13: 10W40 (Table 3) at 5000 rpm",
        json!("sae10w40"),
    )?;
    let t4 = oil(
        rn,
        "issue 13: 10W40 (Table 4 constants) at 5000 rpm",
        json!({"vogel_a_mpa_s": 0.132, "vogel_b_c": 737.81, "vogel_c_c": 77.7}),
    )?;
    writeln!(
        md,
        "| diesel 5000 rpm: mid-stroke film, 20W40 against 10W40 | +41.2 % (Table 4) | {:+.1} % (Table 3; with Table 4's constants {:+.1} %) | thicker (Figs. 15-18) |",
        100.0 * (thick / t3 - 1.0),
        100.0 * (thick / t4 - 1.0)
    )?;
    writeln!(
        md,
        "\n#### Starvation in a fired engine (`operating.oil_supply_um`)\n\n\
         The layer on the liner ahead of the ring, met on every stroke (`liner_oil` \
         `uniform`), against the fully flooded inlet. Seed 003 (Sanda et al.): a starved \
         compression ring's film is under half the flooded one, with much greater \
         friction. Boundary work is the boundary share times the friction work.\n"
    )?;
    writeln!(
        md,
        "| preset | oil supply [um] | mid-stroke film [um] | min film [um] | FMEP [kPa] | boundary friction work [J/cycle] | valid |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    for preset in ["turnbull2021-si", "diesel-95x117"] {
        for supply in [None, Some(5.0), Some(2.0), Some(1.0), Some(0.5)] {
            let body = match supply {
                None => json!({"preset": preset}),
                Some(h) => json!({"preset": preset, "operating": {"oil_supply_um": h}}),
            };
            let r = rn.eval(&format!("issue 13: {preset} oil supply {supply:?}"), body)?;
            let (s, d) = (&r.resp.summary, &r.resp.diagnostics);
            writeln!(
                md,
                "| {preset} | {} | {:.3} | {:.4} | {:.3} | {:.4} | {} |",
                supply.map_or("flooded".to_string(), |h| format!("{h}")),
                s.mid_stroke_film_um,
                s.min_film_um,
                s.fmep_kpa,
                s.boundary_friction_share * s.friction_work_j_per_cycle,
                yes_no(d.valid)
            )?;
        }
    }
    writeln!(
        md,
        "\n#### The tracked liner (`operating.liner_oil` `tracked`, 2 um)\n\n\
         The ring meets the 2 um layer on the downstrokes and, on the upstrokes, what it left \
         itself per liner position (src/cycle/liner_oil.rs). Laid on the liner = met there \
         (the liner residual); taken into the film = let out over the cycle (the ring \
         residual, to the time discretisation). Where the tracked run is not valid, steps of \
         it fail (the failed-steps column): the load balance closes on a jump of the film's \
         load where the inlet, starved or flooded by the ring's own deposit, changes abruptly \
         between neighbouring liner cells or between the supply and the deposit at a dead \
         centre; the next step of this work.\n"
    )?;
    writeln!(
        md,
        "| preset | laid [mg/cycle] | met [mg/cycle] | taken [mg/cycle] | left [mg/cycle] | to the top land [mg/cycle] | liner residual | ring residual | failed steps | valid |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|")?;
    for preset in PRESETS {
        let r = rn.eval(
            &format!("issue 13: {preset} tracked liner 2 um"),
            json!({"preset": preset, "operating": {"oil_supply_um": 2.0, "liner_oil": "tracked"}}),
        )?;
        let d = &r.resp.diagnostics;
        if let Some(l) = d.liner_oil {
            writeln!(
                md,
                "| {preset} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {:.1e} | {:.1e} | {} | {} |",
                l.laid_mg_per_cycle,
                l.met_mg_per_cycle,
                l.taken_mg_per_cycle,
                l.left_mg_per_cycle,
                l.to_top_land_mg_per_cycle,
                l.liner_residual,
                l.ring_residual,
                d.failed_steps,
                yes_no(d.valid)
            )?;
        }
    }
    writeln!(
        md,
        "\nSAE 10W40: seed 001's Table 4 Vogel constants give 69.7 / 8.40 / 2.94 mPa s at \
         40 / 100 / 160 C, 1 / 32 / 35 % below its own Table 3 (70.435 / 12.286 / 4.520); its \
         SAE 20W40 constants reproduce Table 3 to 0.01 %. The named oil `sae10w40` is fitted \
         to Table 3 (A = 0.114051 mPa s, B = 1033.198 C, C = 120.789 C, the three points met \
         exactly), because Table 3 is the property table and the seed's two oils are then \
         consistent; Table 4's constants stay reachable as the oil object \
         `{{\"vogel_a_mpa_s\":0.132,\"vogel_b_c\":737.81,\"vogel_c_c\":77.7}}`.\n"
    )?;
    Ok(())
}

fn main() -> Res<()> {
    let t0 = Instant::now();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let docs = root.join("docs");
    let img = docs.join("img");
    std::fs::create_dir_all(&img)?;

    let mut rn = Runner::default();
    let mut md = String::new();
    writeln!(md, "# ringpack: validation\n")?;
    writeln!(
        md,
        "> Generated by `cargo run --release --example validation` (examples/validation.rs). \
         Do not edit by hand: change the example and rerun it.\n"
    )?;
    writeln!(
        md,
        "Every figure below is computed by that run through the public JSON interface \
         (`ringpack::report::evaluate`, the same path as `ringpack eval` and the service). The \
         seeds' figures are quoted beside ours; see section 7 for why they differ.\n"
    )?;

    eprintln!("1. convergence");
    let defaults = section_convergence(&mut rn, &mut md)?;
    section_step_order(&mut rn, &mut md, &defaults)?;
    eprintln!("2. Greenwood-Tripp");
    section_greenwood_tripp(&mut md)?;
    eprintln!("3. diesel");
    let points = section_diesel(&mut rn, &mut md)?;
    eprintln!("4. marine");
    section_marine(&mut rn, &mut md)?;
    eprintln!("5. turnbull");
    if let Some((_, base)) = defaults.iter().find(|(p, _)| *p == "turnbull2021-si") {
        section_turnbull(&mut rn, &mut md, base)?;
    }
    eprintln!("6. plots");
    section_plots(&mut md, &img, &defaults, &points)?;
    eprintln!("6b. gas");
    section_gas(&mut rn, &mut md, &img, &defaults)?;
    eprintln!("6c. emissions and CDA");
    section_emissions(&mut rn, &mut md, &img)?;
    md.push_str(
        "## 6d. The ring: curved beam, conformability and the `2d` film\n\n\
         In [ring.md](ring.md): the curved-beam model against closed forms, the ring's\n\
         conformability to an out-of-round bore, and the `2d` cycle against `1d` and\n\
         over ovality (tables from `cargo run --release --example ring_beam`).\n\n",
    );
    section_reading(&mut md)?;
    eprintln!("8. envelope");
    envelope::section_envelope(&mut md, &img)?;
    section_issue13(&mut rn, &mut md)?;
    md.push_str(&hand_kept_section_9(&docs.join("validation.md")));
    section_diagnostics(&mut md, &rn, t0.elapsed().as_secs_f64())?;

    std::fs::write(docs.join("validation.md"), md)?;
    eprintln!(
        "wrote docs/validation.md and docs/img/*.svg in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Section 9 (the whole ring pack) of the existing `validation.md`, kept by hand
/// with examples/validation/pack_speed_sweep.py: from its heading to the
/// appendix, carried over unchanged (empty if the file has none).
fn hand_kept_section_9(path: &std::path::Path) -> String {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let Some(start) = old.find("\n## 9. ") else {
        return String::new();
    };
    let rest = &old[start + 1..];
    let end = rest.find("\n## Appendix").map_or(rest.len(), |e| e + 1);
    rest[..end].to_string()
}

/// The typed request of a JSON body (an error names the field, as the service's).
fn request_of(body: &Value) -> Result<ringpack::EvalRequest, ringpack::InputError> {
    serde_json::from_value(body.clone()).map_err(|e| ringpack::InputError {
        field: String::new(),
        value: None,
        allowed: "the request schema".into(),
        message: e.to_string(),
    })
}
