//! The whole ring pack (issue 16, first part): every ring has a film of its
//! own, the pack's friction is the sum of its rings', and the trends a designer
//! trades on hold at each preset's default design: less tension, less friction
//! and more oil let up the liner; a larger second-ring gap, a lower second-land
//! pressure and less top-ring lift; evaporation rising with speed and falling
//! with the less volatile oil (seed 001 Figs 22-23).

mod common;

use ringpack::report::{EvalResponse, SummaryField};

fn eval(body: &str) -> EvalResponse {
    let r = common::evaluate(body).unwrap_or_else(|e| panic!("{body}: {e}"));
    assert!(r.diagnostics.valid, "{body}: {:?}", r.diagnostics);
    r
}

fn get(r: &EvalResponse, f: SummaryField) -> f64 {
    r.summary
        .get(f)
        .unwrap_or_else(|| panic!("{f} is not computed"))
}

#[test]
fn every_ring_has_a_film_and_the_pack_sums_its_friction() {
    for (preset, rings) in [
        ("turnbull2021-si", &["second", "oil"][..]),
        ("diesel-95x117", &["second", "oil"][..]),
        ("wolff-marine-2s", &["second", "third", "fourth"][..]),
    ] {
        let r = eval(&format!(r#"{{"preset":"{preset}"}}"#));
        let names: Vec<&str> = r.pack.iter().map(|p| p.ring).collect();
        assert_eq!(names, rings, "{preset}");
        let s = &r.summary;
        let sum: f64 = s.fmep_kpa + r.pack.iter().map(|p| p.fmep_kpa).sum::<f64>();
        assert!((s.pack_fmep_kpa / sum - 1.0).abs() < 1e-12, "{preset}");
        let power: f64 =
            s.friction_power_w + r.pack.iter().map(|p| p.friction_power_w).sum::<f64>();
        assert!((s.pack_friction_power_w / power - 1.0).abs() < 1e-12);
        for p in &r.pack {
            // A film that carries the ring: thicker than a hundredth of the
            // roughness, thinner than the face's crown can hold open.
            assert!(
                p.min_film_um > 0.01 && p.min_film_um < 20.0,
                "{preset} {}: {}",
                p.ring,
                p.min_film_um
            );
            assert!(p.fmep_kpa > 0.0 && p.failed_steps == 0);
        }
        assert!(r.diagnostics.pack_max_mass_balance_residual < 1e-8);
    }
    // The oil ring takes the largest share of a passenger-car pack's friction
    // (40-60 % in the measurements Tian 2002 and Richardson 2000 review).
    let r = eval("{}");
    let share = r.summary.oil_ring_friction_power_w.unwrap() / r.summary.pack_friction_power_w;
    assert!((0.4..0.7).contains(&share), "{share}");
}

#[test]
fn less_top_ring_tension_costs_less_friction_and_lets_more_oil_up_the_liner() {
    for (preset, tension) in [("turnbull2021-si", 6.0), ("diesel-95x117", 15.0)] {
        let base = eval(&format!(r#"{{"preset":"{preset}"}}"#));
        let low = eval(&format!(
            r#"{{"preset":"{preset}","design":{{"tension_n":{tension}}}}}"#
        ));
        let f = |r: &EvalResponse| get(r, SummaryField::FmepKpa);
        let oil = |r: &EvalResponse| get(r, SummaryField::OilPastTopRingMgPerCycle);
        assert!(f(&low) < f(&base), "{preset}: {} {}", f(&low), f(&base));
        assert!(
            oil(&low) > oil(&base),
            "{preset}: {} {}",
            oil(&low),
            oil(&base)
        );
    }
}

#[test]
fn less_oil_ring_tension_costs_less_friction_and_lets_more_oil_into_the_pack() {
    for (preset, tension) in [("turnbull2021-si", 15.0), ("diesel-95x117", 25.0)] {
        let base = eval(&format!(r#"{{"preset":"{preset}"}}"#));
        let low = eval(&format!(
            r#"{{"preset":"{preset}","design":{{"oil_ring_tension_n":{tension}}}}}"#
        ));
        let f = |r: &EvalResponse| get(r, SummaryField::OilRingFmepKpa);
        let oil = |r: &EvalResponse| get(r, SummaryField::OilPastOilRingMgPerCycle);
        assert!(f(&low) < f(&base), "{preset}");
        assert!(
            oil(&low) > oil(&base),
            "{preset}: {} {}",
            oil(&low),
            oil(&base)
        );
        // The pack's friction falls with it; the top ring's does not move (the
        // lower rings do not feed back on it yet).
        assert!(get(&low, SummaryField::PackFmepKpa) < get(&base, SummaryField::PackFmepKpa));
        assert_eq!(low.summary.fmep_kpa, base.summary.fmep_kpa);
    }
}

#[test]
fn a_wider_second_ring_gap_lowers_the_second_land_pressure_and_the_lift() {
    let run = |gap: f64| {
        eval(&format!(
            r#"{{"design":{{"second_ring_hot_gap_mm":{gap}}},"include_traces":true}}"#
        ))
    };
    let (narrow, wide) = (run(0.3), run(1.0));
    let peak = |r: &EvalResponse| {
        let t = r.traces.as_ref().unwrap();
        t.second_land_pressure_bar
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    };
    let mean_lift = |r: &EvalResponse| {
        let t = r.traces.as_ref().unwrap();
        t.ring_lift_um.iter().sum::<f64>() / t.ring_lift_um.len() as f64
    };
    assert!(
        peak(&wide) < peak(&narrow),
        "{} {}",
        peak(&wide),
        peak(&narrow)
    );
    assert!(mean_lift(&wide) < mean_lift(&narrow));
    let lifted = |r: &EvalResponse| get(r, SummaryField::RingLiftedShare);
    assert!(lifted(&wide) < lifted(&narrow));
    // And the pack passes more gas to the crankcase.
    let blowby = |r: &EvalResponse| get(r, SummaryField::BlowbyMgPerCycle);
    assert!(blowby(&wide) > blowby(&narrow));
}

#[test]
fn evaporation_rises_with_speed_and_falls_with_the_less_volatile_oil() {
    let evap = |body: &str| get(&eval(body), SummaryField::OilEvaporationGPerH);
    let slow = evap(r#"{"operating":{"speed_rpm":2000}}"#);
    let fast = evap(r#"{"operating":{"speed_rpm":4500}}"#);
    assert!(fast > slow && slow > 0.0, "{slow} {fast}");
    // Seed 001 Fig 23: SAE 20W40 loses less oil than SAE 10W40 at 3000 rpm.
    let thin =
        evap(r#"{"preset":"diesel-95x117","operating":{"speed_rpm":3000,"oil":"sae10w40"}}"#);
    let thick =
        evap(r#"{"preset":"diesel-95x117","operating":{"speed_rpm":3000,"oil":"sae20w40"}}"#);
    assert!(thick < thin, "{thick} {thin}");
}

#[test]
fn a_tracked_liner_closes_its_oil_ledger_with_evaporation() {
    // (This starved top ring fails 10 of its steps near firing TDC, where the
    // asperities cannot carry the gas load without a film: not valid, and
    // docs/validation.md §8 says why; its liner's bookkeeping closes all the
    // same.)
    let r =
        common::evaluate(r#"{"operating":{"oil_supply_um":5.0,"liner_oil":"tracked"}}"#).unwrap();
    let l = r.diagnostics.liner_oil.as_ref().unwrap();
    assert!(l.liner_residual < 1e-10, "{}", l.liner_residual);
    assert!(get(&r, SummaryField::OilEvaporationGPerH) > 0.0);
}

#[test]
fn the_lower_rings_design_is_checked_where_it_enters() {
    for (field, value) in [
        ("second_ring_tension_n", 0.1),
        ("oil_ring_tension_n", 1e5),
        ("second_ring_hot_gap_mm", -1.0),
        ("oil_ring_hot_gap_mm", 30.0),
    ] {
        let e = common::evaluate(&format!(r#"{{"design":{{"{field}":{value}}}}}"#)).unwrap_err();
        assert_eq!(e.field, format!("design.{field}"), "{e:?}");
    }
}

#[test]
fn a_second_ring_under_reverse_pressure_is_pushed_off_not_failed() {
    // The diesel at 1800 rpm: after the expansion the third land holds more gas
    // than the second; the second ring's face is pushed off the liner.
    let r =
        eval(r#"{"preset":"diesel-95x117","operating":{"speed_rpm":1800},"include_traces":true}"#);
    let second = &r.pack[0];
    assert_eq!(second.ring, "second");
    assert!(second.collapsed_share > 0.05, "{}", second.collapsed_share);
    assert_eq!(r.diagnostics.pack_failed_steps, 0);
    let t = &r.traces.as_ref().unwrap().pack[0];
    let mut off = 0;
    for k in 0..t.friction_n.len() {
        if t.friction_n[k] == 0.0 {
            off += 1;
            // Off the liner only where the pressure below the ring exceeds the
            // pressure above and behind it.
            assert!(
                t.below_pressure_bar[k] > t.back_pressure_bar[k],
                "step {k}: {} below, {} behind",
                t.below_pressure_bar[k],
                t.back_pressure_bar[k]
            );
        }
    }
    assert!(off > 0);
}
