//! Cylinder deactivation through the coupled solver (issue 4): the built-in modes
//! and the engine sums against the directions of seed 000's study.

mod common;
use common::evaluate;
use ringpack::report::EvalResponse;
use ringpack::request::CylinderModeInput as Mode;

fn run(body: &str) -> EvalResponse {
    evaluate(body).unwrap_or_else(|e| panic!("{body}: {e:?}"))
}

#[test]
fn the_seed_000_study_directions() {
    // turnbull2021-si at 3000 rpm, 4 cylinders, 2 deactivated against none.
    let normal = run(r#"{"operating":{"engine":{"cylinders":4,"deactivated":0}}}"#)
        .engine
        .unwrap();
    let cda = run(r#"{"operating":{"engine":{"cylinders":4,"deactivated":2}}}"#)
        .engine
        .unwrap();
    assert_eq!(normal.modes.len(), 1);
    assert_eq!(cda.modes.len(), 3);
    assert!(cda.modes.iter().all(|m| m.converged));
    // Total ring losses rise (seed: +21.7 %, +60.3 W).
    let rise = cda.total_loss_power_w / normal.total_loss_power_w - 1.0;
    assert!(rise > 0.1 && rise < 0.6, "losses {rise}");
    // The normal engine is four normal cylinders.
    let one = &normal.modes[0].summary;
    assert!((normal.total_loss_power_w - 4.0 * one.total_loss_power_w.unwrap()).abs() < 1e-9);
    // Equal brake output costs less fuel under CDA (the throttle opens), so CO and
    // HC, whose indices do not change, fall with it.
    let (fn_, fc) = (normal.fuel_g_per_h.unwrap(), cda.fuel_g_per_h.unwrap());
    assert!(fc < fn_, "fuel {fn_} -> {fc}");
    assert!(cda.co_g_per_h.unwrap() < normal.co_g_per_h.unwrap());
    assert!(cda.hc_g_per_h.unwrap() < normal.hc_g_per_h.unwrap());
    // The active cylinders run with less residual gas: more NOx per kg of fuel.
    let act = &cda.modes[1].summary;
    assert!(act.ei_nox_g_per_kg.unwrap() > one.ei_nox_g_per_kg.unwrap());
    // The whole packs (every ring of every cylinder) are the modes' sums, above
    // the top rings' friction alone, and their losses add the leakage.
    for e in [&normal, &cda] {
        let sum: f64 = e
            .modes
            .iter()
            .map(|m| m.cylinders as f64 * m.summary.pack_friction_power_w)
            .sum();
        assert!(
            (e.pack_friction_power_w - sum).abs() <= 1e-12 * sum,
            "{sum}"
        );
        assert!(e.pack_friction_power_w > 2.0 * e.friction_power_w);
        let loss = e.pack_friction_power_w + e.gas_leakage_power_w;
        assert!((e.pack_total_loss_power_w - loss).abs() <= 1e-12 * loss);
    }
    // Shutting two cylinders raises the packs' losses less than the top rings'
    // (the lower rings' friction hardly depends on the load).
    let pack_rise = cda.pack_total_loss_power_w / normal.pack_total_loss_power_w - 1.0;
    assert!(pack_rise > 0.0 && pack_rise < rise, "{pack_rise} {rise}");
}

#[test]
fn active_and_deactivated_cylinders_behave_as_the_seed_describes() {
    let normal = run(r#"{"include_traces":true}"#);
    let active = run(r#"{"operating":{"cylinder_mode":"cda_active"},"include_traces":true}"#);
    let shut = run(r#"{"operating":{"cylinder_mode":"cda_deactivated"},"include_traces":true}"#);
    let (n, a, d) = (&normal.summary, &active.summary, &shut.summary);
    // Active: higher pressure and liner temperature, a thinner film, more leakage
    // (seed 000 Figs. 4, 5, 8).
    let peak = |r: &EvalResponse| {
        r.traces
            .as_ref()
            .unwrap()
            .cylinder_pressure_bar
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    };
    let hottest = |r: &EvalResponse| {
        r.traces
            .as_ref()
            .unwrap()
            .liner_temperature_c
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    };
    assert!(peak(&active) > 1.3 * peak(&normal));
    assert!(hottest(&active) > hottest(&normal));
    assert!(a.min_film_um < n.min_film_um);
    assert!(a.gas_leakage_power_w.unwrap() > n.gas_leakage_power_w.unwrap());
    // Deactivated: a gas spring with its peaks at both TDCs, a cold liner and so
    // more viscous friction than a normal cylinder (seed 000 Fig. 7), and no net
    // blow-by over the cycle (the trapped charge is what the pack leaves it).
    let t = shut.traces.as_ref().unwrap();
    let at = |c: f64| {
        let k = t.crank_deg.iter().position(|x| *x >= c).unwrap();
        t.cylinder_pressure_bar[k]
    };
    assert!((at(0.0) / at(360.0) - 1.0).abs() < 1e-6);
    assert!(at(0.0) > 5.0 * at(180.0));
    assert!(t
        .liner_temperature_c
        .iter()
        .all(|c| (*c - 90.0).abs() < 1e-9));
    assert!(d.friction_power_w > n.friction_power_w);
    assert!(d.blowby_mg_per_cycle.unwrap().abs() < 0.2 * n.blowby_mg_per_cycle.unwrap());
    // No flame: no crevice split; its ring losses are paid by the firing cylinders.
    assert!(d.crevice_unburnt_mg_per_cycle.is_none());
    assert!(d.ring_co_g_per_h.unwrap() > 0.0);
}

#[test]
fn cda_inputs_are_checked() {
    let err = |body: &str| evaluate(body).unwrap_err();
    // A preset without CDA data needs the engine.
    let e = err(r#"{"preset":"diesel-95x117","operating":{"cylinder_mode":"cda_active"}}"#);
    assert_eq!(e.field, "operating.engine.deactivated");
    let e = err(r#"{"operating":{"engine":{"cylinders":4,"deactivated":4}}}"#);
    assert_eq!(e.field, "operating.engine.deactivated");
    let e = err(r#"{"operating":{"cylinder_mode":"cda_active","engine":{"deactivated":0}}}"#);
    assert_eq!(e.field, "operating.engine.deactivated");
    let e = err(r#"{"operating":{"engine":{"cylinders":40}}}"#);
    assert_eq!(e.field, "operating.engine.cylinders");
    // An unknown mode is not a request at all (the service names its JSON path:
    // api/src/wire.rs).
    let sleeping = r#"{"operating":{"cylinder_mode":"sleeping"}}"#;
    assert!(serde_json::from_str::<ringpack::EvalRequest>(sleeping).is_err());
}

#[test]
fn an_engine_in_a_cda_mode_takes_the_presets_deactivated_cylinders() {
    // Issue 14: this request ran its cylinder as the active one of the preset's
    // 4-cylinder engine with 2 shut, yet its engine reported 0 deactivated and a
    // single normal mode. The engine is now resolved once, with the cylinder.
    let implicit = evaluate(r#"{"operating":{"cylinder_mode":"cda_active","engine":{}}}"#).unwrap();
    let explicit = evaluate(
        r#"{"operating":{"cylinder_mode":"cda_active","engine":{"cylinders":4,"deactivated":2}}}"#,
    )
    .unwrap();
    let e = implicit.engine.as_ref().unwrap();
    assert_eq!((e.cylinders, e.deactivated), (4, 2));
    let modes: Vec<_> = e.modes.iter().map(|m| (m.mode, m.cylinders)).collect();
    assert_eq!(
        modes,
        [
            (Mode::Normal, 0),
            (Mode::CdaActive, 2),
            (Mode::CdaDeactivated, 2)
        ]
    );
    assert_eq!(implicit.summary, explicit.summary);
    assert_eq!(e, explicit.engine.as_ref().unwrap());
}
