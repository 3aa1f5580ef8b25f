//! The ring-pack gas model inside the coupled cycle: conservation and trends
//! (docs/model.md §V2, §V5; issue 3). The orifice closed forms, the steady
//! chain and the ring's equation of motion are unit-tested in `src/gas/`.

mod common;
use common::evaluate;
use ringpack::report::EvalResponse;

fn run(body: &str) -> EvalResponse {
    evaluate(body).unwrap_or_else(|e| panic!("{body}: {e:?}"))
}

#[test]
fn gas_mass_is_conserved_over_the_periodic_cycle_across_the_envelope() {
    // Cylinder outflow = crankcase inflow + change of the stored mass, to 1e-8
    // (issue 16), at each preset's default and where the pack is hardest: the
    // diesel's top ring lifted all cycle (5350 rpm) and collapsing (5 N), the
    // marine engine at 25 % load, the SI engine throttled and at its top speed.
    let cases = [
        r#"{"preset":"turnbull2021-si"}"#,
        r#"{"preset":"diesel-95x117"}"#,
        r#"{"preset":"wolff-marine-2s"}"#,
        r#"{"preset":"diesel-95x117","operating":{"speed_rpm":5350}}"#,
        r#"{"preset":"diesel-95x117","design":{"tension_n":5}}"#,
        r#"{"preset":"wolff-marine-2s","operating":{"speed_rpm":66,"intake_pressure_bar":1.36,"peak_pressure_bar":83}}"#,
        r#"{"operating":{"speed_rpm":1000,"intake_pressure_bar":0.4}}"#,
        r#"{"operating":{"speed_rpm":6500}}"#,
    ];
    for body in cases {
        let r = run(body);
        let d = &r.diagnostics;
        let res = d.gas_mass_balance_residual.expect("coupled by default");
        assert!(res < 1e-8, "{body}: {res}");
        assert_eq!(d.gas_failed_steps, 0, "{body}");
        let bb = r.summary.blowby_mg_per_cycle.unwrap();
        assert!(bb > 0.0, "{body}: blow-by {bb}");
    }
}

#[test]
fn a_larger_end_gap_gives_more_blowby() {
    let bb = |g: f64| {
        run(&format!(r#"{{"design":{{"end_gap_mm":{g}}}}}"#))
            .summary
            .blowby_mg_per_cycle
            .unwrap()
    };
    let (a, b, c) = (bb(0.2), bb(0.3), bb(0.5));
    assert!(a < b && b < c, "{a} {b} {c}");
    // Hot gaps 0.010, 0.110 and 0.310 mm: more than twice the blow-by from the
    // first to the second.
    assert!(b > 2.0 * a, "{a} {b}");
    // At small gaps the end gap's share grows in proportion to the gap: over the
    // blow-by at a 0.005 mm hot gap (the flank paths' share), hot gaps of 0.010 and
    // 0.020 mm add blow-by in the ratio of the added gap (3), within 20 %.
    let (g0, g1, g2) = (bb(0.195), bb(0.2), bb(0.21));
    let ratio = (g2 - g0) / (g1 - g0);
    assert!((ratio / 3.0 - 1.0).abs() < 0.2, "{g0} {g1} {g2}: {ratio}");
}

#[test]
fn the_top_ring_lifts_in_late_expansion_where_the_land_below_is_at_higher_pressure() {
    // Seed 002 Fig. 7: the ring leaves its lower flank late in the expansion, when
    // the second-land pressure exceeds the falling top-land pressure.
    let r = run(r#"{"include_traces":true}"#);
    let t = r.traces.unwrap();
    let lift_at = t
        .crank_deg
        .iter()
        .zip(&t.ring_lift_um)
        .position(|(c, z)| *c > 20.0 && *c < 180.0 && *z > 1.0)
        .expect("the ring lifts in the expansion stroke");
    let crank = t.crank_deg[lift_at];
    assert!(crank > 90.0, "lifts at {crank} deg");
    assert!(
        t.second_land_pressure_bar[lift_at] > t.top_land_pressure_bar[lift_at],
        "at {crank} deg: below {} bar, above {} bar",
        t.second_land_pressure_bar[lift_at],
        t.top_land_pressure_bar[lift_at]
    );
    // Near firing TDC the gas holds it on its lower flank.
    let tdc = t.crank_deg.iter().position(|c| *c > 5.0).unwrap();
    assert_eq!(t.ring_lift_um[tdc], 0.0);
    // The groove fills from the top land there: back pressure follows the cylinder.
    assert!(t.back_pressure_bar[tdc] > 0.9 * t.cylinder_pressure_bar[tdc]);
}

#[test]
fn the_uncoupled_rule_stays_an_option() {
    let r = run(r#"{"solver":{"gas_model":"uncoupled"},"include_traces":true}"#);
    assert!(r.diagnostics.converged);
    assert!(r.summary.blowby_mg_per_cycle.is_none());
    assert!(r.diagnostics.gas_mass_balance_residual.is_none());
    let t = r.traces.unwrap();
    // Above and behind: the cylinder pressure.
    assert_eq!(t.back_pressure_bar, t.cylinder_pressure_bar);
}

#[test]
fn leakage_and_friction_add_to_the_total_loss() {
    let s = run("{}").summary;
    let total = s.total_loss_power_w.unwrap();
    let leak = s.gas_leakage_power_w.unwrap();
    assert!(leak > 0.0);
    assert!((total - leak - s.friction_power_w).abs() < 1e-9 * total);
    // 1 mg per cycle at 3000 rpm (25 cycles/s) is 0.025 g/s, or 1.245 L/min at
    // 101.325 kPa and 20 C.
    let bb = s.blowby_mg_per_cycle.unwrap();
    let lpm = s.blowby_l_per_min.unwrap();
    let rho = 101_325.0 / (287.0 * 293.15);
    assert!((lpm - bb * 1e-6 * 1500.0 / rho * 1e3).abs() < 1e-9 * lpm);
}

#[test]
fn a_collapsing_ring_is_resolved_not_failed() {
    // The diesel preset with a 5 N ring (p_e 0.42 bar): late in the expansion the
    // second land stands more than 2 p_e above the top land, the gas on the lower
    // part of the face pushes the ring off the liner, and the second land vents
    // back to the cylinder past the face (blow-back).
    let r = run(r#"{"preset":"diesel-95x117","design":{"tension_n":5},"include_traces":true}"#);
    let d = &r.diagnostics;
    // Every step converges: where the film is pushed off the liner (its cavity
    // vented by the higher second land) the gas takes the film's face load
    // (src/cycle/face.rs).
    assert_eq!(d.failed_steps, 0, "{d:?}");
    assert_eq!(d.gas_failed_steps, 0);
    assert!(d.valid);
    assert!(d.gas_mass_balance_residual.unwrap() < 1e-8);
    let s = &r.summary;
    let share = s.ring_collapsed_share.unwrap();
    assert!(share > 0.02 && share < 0.5, "collapsed {share}");
    let t = r.traces.unwrap();
    let mut seen = 0;
    for k in 0..t.crank_deg.len() {
        if t.collapse_gap_um[k] > 0.0 {
            seen += 1;
            // Off the liner: nothing carries or shears the ring.
            assert_eq!(t.friction_n[k], 0.0);
            if t.second_land_pressure_bar[k] > t.top_land_pressure_bar[k] {
                assert!(
                    t.top_ring_leak_mg_per_s[k] < 0.0,
                    "at {} deg",
                    t.crank_deg[k]
                );
            }
        }
    }
    assert!(seen > 0);
    // At the preset's 30 N the ring stays on the liner.
    let r = run(r#"{"preset":"diesel-95x117"}"#);
    assert_eq!(r.summary.ring_collapsed_share, Some(0.0));
}

#[test]
fn more_tension_gives_less_blowby_only_where_the_ring_collapses() {
    let run_at = |extra: &str, t: f64| {
        run(&format!(
            r#"{{"design":{{"tension_n":{t}{extra}}}{}}}"#,
            if extra.is_empty() {
                ""
            } else {
                r#","operating":{"speed_rpm":7000}"#
            }
        ))
        .summary
    };
    // A heavy 2 mm ring at 7000 rpm: inertia holds it on its upper flank at firing,
    // the groove then sees the second land, and the ring collapses until the face
    // flow has pressurised the second land. More tension does not lengthen the
    // collapse. (Since the film decides when the ring leaves the liner,
    // src/cycle/face.rs, the collapse lasts about as long as the ring sits on its
    // upper flank: the top land stands tens of bar above the groove, against p_e
    // of 0.3 to 2 bar. Where the pressures are close, tension decides: the 5 N
    // diesel ring of `a_collapsing_ring_is_resolved_not_failed` collapses, the
    // preset's 30 N ring does not.)
    let (lo, hi) = (
        run_at(r#","axial_height_mm":2.0"#, 4.0),
        run_at(r#","axial_height_mm":2.0"#, 25.0),
    );
    let (cl, ch) = (
        lo.ring_collapsed_share.unwrap(),
        hi.ring_collapsed_share.unwrap(),
    );
    assert!(cl >= ch && ch > 0.0, "collapsed {cl} vs {ch}");
    let (bl, bh) = (
        lo.blowby_mg_per_cycle.unwrap(),
        hi.blowby_mg_per_cycle.unwrap(),
    );
    assert!(bl > 1.02 * bh, "blow-by {bl} vs {bh} mg");
    // The default ring at 3000 rpm never collapses: the gas behind it, not its
    // tension, holds it on the liner, and tension reaches the blow-by only through
    // the friction on its axial motion (under 1 %).
    let (lo, hi) = (run_at("", 4.0), run_at("", 25.0));
    assert_eq!(lo.ring_collapsed_share, Some(0.0));
    let (bl, bh) = (
        lo.blowby_mg_per_cycle.unwrap(),
        hi.blowby_mg_per_cycle.unwrap(),
    );
    assert!((bl / bh - 1.0).abs() < 0.01, "blow-by {bl} vs {bh} mg");
}
