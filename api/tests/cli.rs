//! The `ringpack` command line: the default evaluation, the presets listing, and
//! bad input (exit code 2 and a JSON error on standard error naming the field).

mod common;

use common::ringpack;

#[test]
fn empty_object_evaluates_the_default_preset() {
    let (code, out, err) = ringpack(&["eval"], "{}");
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["preset"], "turnbull2021-si");
    for k in [
        "fmep_kpa",
        "friction_power_w",
        "friction_work_j_per_cycle",
        "min_film_um",
        "min_film_crank_deg",
        "min_lambda",
        "max_asperity_pressure_mpa",
        "boundary_friction_share",
    ] {
        assert!(v["summary"][k].is_number(), "summary.{k} missing");
    }
    for k in ["converged", "cycles", "periodicity_residual", "wall_ms"] {
        assert!(!v["diagnostics"][k].is_null(), "diagnostics.{k} missing");
    }
    assert!(v.get("traces").is_none());
}

#[test]
fn a_file_argument_and_traces_work() {
    let dir = std::env::temp_dir().join(format!("ringpack-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("req.json");
    std::fs::write(
        &f,
        r#"{"include_traces": true, "design": {"tension_n": 14}}"#,
    )
    .unwrap();
    let (code, out, err) = ringpack(&["eval", f.to_str().unwrap()], "");
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["design"]["tension_n"], 14.0);
    let steps = v["diagnostics"]["steps_per_cycle"].as_u64().unwrap() as usize;
    assert!(steps > 100, "{steps}");
    for k in [
        "crank_deg",
        "min_film_um",
        "friction_n",
        "friction_power_w",
        "cylinder_pressure_bar",
    ] {
        assert_eq!(
            v["traces"][k].as_array().unwrap().len(),
            steps,
            "traces.{k}"
        );
    }
}

#[test]
fn presets_lists_all_three_with_defaults() {
    let (code, out, _) = ringpack(&["presets"], "");
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = v["presets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["turnbull2021-si", "diesel-95x117", "wolff-marine-2s"]
    );
    assert_eq!(v["presets"][0]["bore_mm"], 89.04);
}

fn expect_error(body: &str, field: &str) -> serde_json::Value {
    let (code, out, err) = ringpack(&["eval"], body);
    assert_eq!(code, 2, "{body}: stdout {out}");
    assert!(out.is_empty());
    let v: serde_json::Value =
        serde_json::from_str(&err).unwrap_or_else(|_| panic!("not JSON: {err}"));
    assert_eq!(v["error"], "invalid_input");
    assert_eq!(v["field"], field, "{body}: {v}");
    assert!(v["message"].as_str().unwrap().len() > 10);
    v
}

#[test]
fn out_of_range_values_name_the_field_value_and_range() {
    let v = expect_error(r#"{"design":{"tension_n":-3}}"#, "design.tension_n");
    assert_eq!(v["value"], "-3");
    assert!(v["allowed"].as_str().unwrap().contains("[0.5, 5000]"));
    expect_error(
        r#"{"design":{"barrel_offset_um":900}}"#,
        "design.barrel_offset_um",
    );
    expect_error(r#"{"operating":{"speed_rpm":0}}"#, "operating.speed_rpm");
    expect_error(r#"{"solver":{"axial_nodes":3}}"#, "solver.axial_nodes");
    // A cold gap smaller than its thermal closure: the ring butts.
    let v = expect_error(r#"{"design":{"end_gap_mm":0.1}}"#, "design.end_gap_mm");
    assert!(v["message"].as_str().unwrap().contains("butts"), "{v}");
    expect_error(
        r#"{"solver":{"gas_model":"labyrinth"}}"#,
        "solver.gas_model",
    );
    // The mid-stroke step may not be finer than the dead-centre step.
    let v = expect_error(
        r#"{"solver":{"crank_step_deg":2,"max_crank_step_deg":1}}"#,
        "solver.max_crank_step_deg",
    );
    assert!(v["allowed"].as_str().unwrap().contains("[2, 20]"));
    expect_error(r#"{"operating":{"oil":"castor"}}"#, "operating.oil");
    expect_error(r#"{"preset":"v12"}"#, "preset");
    expect_error(
        r#"{"operating":{"pressure_trace":{"crank_deg":[0,10,5],"pressure_bar":[1,2,3]}}}"#,
        "operating.pressure_trace.crank_deg[2]",
    );
}

#[test]
fn wrong_types_unknown_fields_and_malformed_json_are_rejected() {
    expect_error(r#"{"design":{"tension_n":"ten"}}"#, "design.tension_n");
    let v = expect_error(r#"{"design":{"tension":10}}"#, "design.tension");
    assert!(v["message"].as_str().unwrap().contains("unknown field"));
    expect_error(r#"{"bogus":1}"#, "bogus");
    expect_error(r#"{"design":"#, "");
    expect_error("", "");
    expect_error("[1,2]", "");
}

#[test]
fn a_measured_trace_is_accepted() {
    // A crude motored-like trace: the solver must take it and converge.
    let crank: Vec<f64> = (0..72).map(|i| i as f64 * 10.0).collect();
    let p: Vec<f64> = crank
        .iter()
        .map(|c| {
            let d = ((c + 360.0) % 720.0 - 360.0f64).abs();
            1.0 + 40.0 * (-(d / 40.0).powi(2)).exp()
        })
        .collect();
    let body = serde_json::json!({"operating": {"pressure_trace": {"crank_deg": crank, "pressure_bar": p}}});
    let (code, out, err) = ringpack(&["eval"], &body.to_string());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["diagnostics"]["converged"], true);
}

#[test]
fn optimise_prints_a_result_and_reports_bad_requests() {
    let (code, out, err) = ringpack(
        &["optimise"],
        r#"{"variables":{"tension_n":{}},"constraints":[{"field":"min_film_um","min":0.12}],"max_evaluations":40}"#,
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["best"]["feasible"].as_bool().unwrap());
    assert!(v["evaluations"].as_u64().unwrap() > 0);
    assert!(
        err.contains("iteration"),
        "progress on standard error: {err}"
    );
    let (code, _, err) = ringpack(&["optimise"], r#"{"variables":{"colour":{}}}"#);
    assert_eq!(code, 2);
    let e: serde_json::Value = serde_json::from_str(&err[err.find('{').unwrap()..]).unwrap();
    assert_eq!(e["field"], "variables.colour");
}

#[test]
fn an_optimisation_killed_and_restarted_ends_where_an_uninterrupted_one_ends() {
    let request = r#"{"variables":{"tension_n":{},"crown_height_um":{}},
        "objective":"total_loss_power_w",
        "constraints":[{"field":"blowby_l_per_min","max":0.8},{"field":"min_film_um","min":0.12}],
        "max_evaluations":80}"#;
    let dir = std::env::temp_dir().join(format!("ringpack-kill-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let req_path = dir.join("req.json");
    std::fs::write(&req_path, request).unwrap();
    let ck = dir.join("job");
    let first = dir.join("job.0");
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ringpack"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap()
    };
    let req = req_path.to_str().unwrap();
    let whole = run(&["optimise", req]).wait_with_output().unwrap();
    assert!(whole.status.success());
    // Start with checkpoints; kill it (SIGKILL) once its first checkpoint is down.
    let mut child = run(&["optimise", req, "--checkpoint", ck.to_str().unwrap()]);
    let t0 = std::time::Instant::now();
    while !first.exists() {
        assert!(t0.elapsed().as_secs() < 120, "no checkpoint written");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let _ = child.wait();
    assert!(first.exists(), "the killed run left its checkpoint");
    // Restart on the same checkpoint: the same end.
    let resumed = run(&["optimise", req, "--checkpoint", ck.to_str().unwrap()])
        .wait_with_output()
        .unwrap();
    assert!(resumed.status.success());
    let a: serde_json::Value = serde_json::from_slice(&whole.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert_eq!(a["best"], b["best"]);
    assert_eq!(a["history"], b["history"]);
    assert_eq!(a["iterations"], b["iterations"]);
    // Done: its checkpoints are gone.
    assert!(!first.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_result_that_is_not_valid_is_printed_and_exits_3_saying_why() {
    // The issue's ring far too thin for its tension: steps fail.
    let (code, out, err) = ringpack(
        &["eval"],
        r#"{"design":{"axial_height_mm":0.3,"tension_n":5000}}"#,
    );
    assert_eq!(code, 3, "{err}");
    let resp: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(resp["diagnostics"]["valid"], false);
    let e: serde_json::Value = serde_json::from_str(&err).unwrap();
    assert_eq!(e["error"], "invalid_result");
    let failed = resp["diagnostics"]["failed_steps"].as_u64().unwrap();
    assert!(
        e["message"]
            .as_str()
            .unwrap()
            .contains(&format!("{failed} steps failed")),
        "{e}"
    );
}
