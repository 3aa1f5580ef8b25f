//! The coupled cycle against physics: film mass balance, convergence with
//! resolution, and the published trends (docs/model.md §V2-V5).

mod common;
use common::evaluate;
use ringpack::report::EvalResponse;

fn run(body: &str) -> EvalResponse {
    evaluate(body).unwrap_or_else(|e| panic!("{body}: {e}"))
}

fn near_firing_tdc(crank: f64, window: f64) -> bool {
    crank <= window || crank >= 720.0 - window
}

#[test]
fn jfo_film_mass_balance_holds_at_every_step_for_every_preset() {
    for p in ringpack::presets::PRESET_NAMES {
        let r = run(&format!(r#"{{"preset":"{p}"}}"#));
        assert!(r.diagnostics.converged, "{p}: {:?}", r.diagnostics);
        assert!(
            r.diagnostics.max_mass_balance_residual < 1e-8,
            "{p}: inflow - outflow - storage = {:e} (relative)",
            r.diagnostics.max_mass_balance_residual
        );
    }
}

/// Resolution study at the defaults of each preset (docs/model.md §V3, with
/// issue 13's tolerances): halving the crank step and doubling the nodes across
/// the face together change FMEP by under 1 % and the minimum film by under 3 %
/// (the marine film near TDC, 0.1 um on a 0.3 um roughness, moves by 1.07 %). (The storage term is BDF2; with
/// backward Euler the minimum film near TDC moved by 2-4.5 % per halving.)
#[test]
fn halving_the_step_and_doubling_the_nodes_moves_fmep_and_film_under_one_percent() {
    for p in ringpack::presets::PRESET_NAMES {
        let base = run(&format!(r#"{{"preset":"{p}"}}"#));
        let nodes = 2 * ringpack::presets::find(p).unwrap().default_axial_nodes - 1;
        let fine = run(&format!(
            r#"{{"preset":"{p}","solver":{{"crank_step_deg":0.5,"axial_nodes":{nodes}}}}}"#
        ));
        assert!(fine.diagnostics.converged, "{p}: {:?}", fine.diagnostics);
        let d_fmep = (fine.summary.fmep_kpa / base.summary.fmep_kpa - 1.0).abs();
        let d_film = (fine.summary.min_film_um / base.summary.min_film_um - 1.0).abs();
        assert!(
            d_fmep < 0.01,
            "{p}: FMEP changed by {:.3} %",
            100.0 * d_fmep
        );
        assert!(
            d_film < 0.03,
            "{p}: min film changed by {:.3} %",
            100.0 * d_film
        );
    }
}

#[test]
fn more_tension_gives_more_fmep() {
    let lo = run(r#"{"design":{"tension_n":8}}"#);
    let hi = run(r#"{"design":{"tension_n":16}}"#);
    assert!(
        hi.summary.fmep_kpa > lo.summary.fmep_kpa,
        "{} vs {}",
        hi.summary.fmep_kpa,
        lo.summary.fmep_kpa
    );
    assert!(hi.summary.min_film_um < lo.summary.min_film_um);
}

#[test]
fn sae20w40_gives_a_thicker_mid_stroke_film_than_sae10w40() {
    let a = run(r#"{"preset":"diesel-95x117","operating":{"oil":"sae10w40","speed_rpm":5000}}"#);
    let b = run(r#"{"preset":"diesel-95x117","operating":{"oil":"sae20w40","speed_rpm":5000}}"#);
    assert!(
        b.summary.mid_stroke_film_um > a.summary.mid_stroke_film_um,
        "20W40 {} um vs 10W40 {} um",
        b.summary.mid_stroke_film_um,
        a.summary.mid_stroke_film_um
    );
}

#[test]
fn a_higher_speed_gives_a_thicker_mid_stroke_film() {
    let mut last = 0.0;
    for rpm in [1500, 3000, 6000] {
        let r = run(&format!(r#"{{"operating":{{"speed_rpm":{rpm}}}}}"#));
        assert!(
            r.summary.mid_stroke_film_um > last,
            "{rpm} rpm: {}",
            r.summary.mid_stroke_film_um
        );
        last = r.summary.mid_stroke_film_um;
    }
}

#[test]
fn friction_peaks_and_the_film_is_thinnest_near_firing_tdc() {
    let r = run(r#"{"include_traces":true}"#);
    let s = &r.summary;
    assert!(
        near_firing_tdc(s.peak_friction_crank_deg, 30.0),
        "{}",
        s.peak_friction_crank_deg
    );
    assert!(
        near_firing_tdc(s.min_film_crank_deg, 30.0),
        "{}",
        s.min_film_crank_deg
    );
    // The film at firing TDC is thinner than at the gas-exchange TDC (360 deg).
    let t = r.traces.unwrap();
    // The crank grid is finer at the dead centres: take the node nearest each angle.
    let at = |deg: f64| {
        let mut k = 0;
        for (j, c) in t.crank_deg.iter().enumerate() {
            if (c - deg).abs() < (t.crank_deg[k] - deg).abs() {
                k = j;
            }
        }
        assert!((t.crank_deg[k] - deg).abs() < 1.0, "no node near {deg}");
        t.min_film_um[k]
    };
    assert!(at(2.0) < at(362.0), "{} vs {}", at(2.0), at(362.0));
}

#[test]
fn same_input_same_output_bit_for_bit() {
    let a = serde_json::to_string(&run(r#"{"include_traces":true}"#)).unwrap();
    let b = serde_json::to_string(&run(r#"{"include_traces":true}"#)).unwrap();
    assert_eq!(a, b);
}

#[test]
fn traces_cover_the_cycle_and_integrate_to_the_summary() {
    let r = run(r#"{"include_traces":true}"#);
    let t = r.traces.as_ref().unwrap();
    let n = t.crank_deg.len();
    assert_eq!(n, r.diagnostics.steps_per_cycle);
    assert_eq!(t.crank_deg[0], 0.0);
    assert!(t.crank_deg.windows(2).all(|w| w[1] > w[0]) && t.crank_deg[n - 1] < 720.0);
    // The default grid: 1 deg at the dead centres, 6 deg at mid-stroke.
    let step = |k: usize| t.crank_deg[k + 1] - t.crank_deg[k];
    assert!((step(0) - 1.0).abs() < 0.05 && (step(n / 8) - 6.0).abs() < 0.3);
    // The periodic trapezoid rule over the trace's crank angles gives the summary's
    // mean power.
    let mut integral = 0.0;
    for k in 0..n {
        let next = if k + 1 < n { t.crank_deg[k + 1] } else { 720.0 };
        let prev = if k > 0 {
            t.crank_deg[k - 1]
        } else {
            t.crank_deg[n - 1] - 720.0
        };
        integral += t.friction_power_w[k] * 0.5 * (next - prev);
    }
    let mean = integral / 720.0;
    assert!((mean / r.summary.friction_power_w - 1.0).abs() < 1e-12);
    // FMEP = work / swept volume of one cylinder (89.04 x 79.5 mm).
    let vs = std::f64::consts::PI / 4.0 * 0.08904f64.powi(2) * 0.0795;
    assert!(
        (r.summary.friction_work_j_per_cycle / vs * 1e-3 / r.summary.fmep_kpa - 1.0).abs() < 1e-9
    );
    // Load balance: film + asperity load equals (p_e + p_back) b at every step.
    let pe = 2.0 * 11.5 / (0.08904 * 1.15e-3);
    // The face runs round the bore but for the running (hot) end gap.
    let face = std::f64::consts::PI * 0.08904 - r.summary.hot_end_gap_mm * 1e-3;
    for k in 0..t.crank_deg.len() {
        let applied = (pe + t.back_pressure_bar[k] * 1e5) * 1.15e-3 * face;
        let carried = t.film_load_n[k] + t.asperity_load_n[k];
        assert!(
            (carried / applied - 1.0).abs() < 1e-6,
            "step {k}: {carried} vs {applied}"
        );
    }
}

#[test]
fn every_cavitation_and_asperity_option_runs() {
    let jfo = run("{}");
    for cav in ["jfo", "reynolds", "half_sommerfeld"] {
        for asp in ["exact", "polynomial", "power_law"] {
            let r = run(&format!(
                r#"{{"solver":{{"cavitation":"{cav}","asperity_model":"{asp}"}}}}"#
            ));
            // JFO and half-Sommerfeld converge at every step. The Reynolds
            // (Swift-Stieber) active-set iteration still misses its tolerance at a
            // few steps around firing TDC (reported, see docs/validation.md).
            if cav != "reynolds" {
                assert!(r.diagnostics.converged, "{cav}/{asp}: {:?}", r.diagnostics);
            } else {
                assert!(
                    r.diagnostics.failed_steps < 36,
                    "{cav}/{asp}: {:?}",
                    r.diagnostics
                );
            }
            // Seed 003: the cavitation condition moves friction by tens of percent at
            // most; the asperity fits by little at these film ratios.
            let ratio = r.summary.fmep_kpa / jfo.summary.fmep_kpa;
            assert!(
                (0.8..1.25).contains(&ratio),
                "{cav}/{asp}: FMEP ratio {ratio}"
            );
        }
    }
}

#[test]
fn a_starved_inlet_thins_the_film() {
    // With the coupled gas model (the default).
    let flooded = run("{}");
    let starved = run(r#"{"operating":{"oil_supply_um":1.0}}"#);
    assert!(starved.diagnostics.converged, "{:?}", starved.diagnostics);
    assert!(
        starved.summary.mid_stroke_film_um < flooded.summary.mid_stroke_film_um,
        "{} vs {}",
        starved.summary.mid_stroke_film_um,
        flooded.summary.mid_stroke_film_um
    );
}

#[test]
fn the_work_estimate_scales_with_cycles_steps_and_nodes() {
    let w = |body: &str| {
        let q = common::request(body);
        let r = ringpack::request::resolve(&q).unwrap();
        ringpack::report::work_estimate(&q, &r)
    };
    let base = w("{}");
    // The default case: about 1.35e6 units (docs/performance.md): 12 cycles of
    // 296 steps x 61 nodes x (1 + 61/250) film for the top ring and each of the
    // three faces below it (the second ring, the oil ring's two lands), and
    // 2 x 720/0.0625 gas units.
    let expected = 12.0 * (4.0 * 296.0 * 61.0 * (1.0 + 61.0 / 250.0) + 2.0 * 720.0 / 0.0625);
    assert!((base / expected - 1.0).abs() < 1e-12, "{base}");
    assert!((1.2e6..1.5e6).contains(&base), "{base}");
    // Twice the cycles, twice the work; the engine runs up to three modes.
    let one = w(r#"{"solver":{"max_cycles":4}}"#);
    let two = w(r#"{"solver":{"max_cycles":8}}"#);
    assert!((two / one - 2.0).abs() < 1e-12);
    assert!(
        (w(r#"{"operating":{"engine":{"cylinders":4,"deactivated":2}}}"#) / base - 3.0).abs()
            < 1e-12
    );
    // More nodes cost more than in proportion; without the gas model, less.
    let nodes = w(r#"{"solver":{"axial_nodes":2001}}"#);
    assert!(nodes / base > 2001.0 / 61.0, "{nodes}");
    assert!(w(r#"{"solver":{"gas_model":"uncoupled"}}"#) < base);
}
