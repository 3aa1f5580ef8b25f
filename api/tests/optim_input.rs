//! Issue 15's optimisation reproducers, on the command line and in the service:
//! a bound outside the design's range refused at submission (422 naming
//! `variables.<field>.min` or `.max`), a key twice in one object refused in
//! every body, Nelder-Mead and the swarm through designs that fail (exit 101,
//! a panic in argmin, before), and a job killed and resumed that reports the
//! whole job's evaluations (before, the last process's: 29 of 67).

mod common;

use common::{get, post, ringpack, start, start_in};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The standard-error JSON of a refused command: (field, value, allowed).
fn refused(args: &[&str], body: &str) -> (String, serde_json::Value, String) {
    let (code, _, err) = ringpack(args, body);
    assert_eq!(code, 2, "{err}");
    let e = json(&err);
    let s = |k: &str| e[k].as_str().unwrap_or_default().to_string();
    (s("field"), e["value"].clone(), s("allowed"))
}

#[test]
fn a_bound_outside_the_design_range_is_refused_where_it_is_submitted() {
    // Before: the job ran, and failed at the first design out of range.
    let tension = r#"{"variables":{"tension_n":{"min":4,"max":6000}},"method":"particle_swarm"}"#;
    let (field, value, allowed) = refused(&["optimise"], tension);
    assert_eq!(field, "variables.tension_n.max");
    assert_eq!(value, "6000");
    assert_eq!(allowed, "[0.5, 5000] N");
    let s = start(1);
    let (st, ct, _, b) = post(&s.addr, "/v1/optimisations", tension);
    assert!(common::is_problem(&ct, &b, 422), "{st} {b}");
    let p = json(&b);
    assert_eq!(p["field"], "variables.tension_n.max");
    assert_eq!(p["value"], "6000");
    assert_eq!(p["allowed"], "[0.5, 5000] N");
    // A lower bound, and the barrel offset at the least axial height of the
    // run (its range follows the face: at 0.5 mm, 225 um either way).
    for (body, field) in [
        (
            r#"{"variables":{"crown_height_um":{"min":0.1}}}"#,
            "variables.crown_height_um.min",
        ),
        (
            r#"{"variables":{"axial_height_mm":{"min":0.5},"barrel_offset_um":{"min":-300,"max":300}}}"#,
            "variables.barrel_offset_um.min",
        ),
    ] {
        let (st, ct, _, b) = post(&s.addr, "/v1/optimisations", body);
        assert!(common::is_problem(&ct, &b, 422), "{st} {b}");
        assert_eq!(json(&b)["field"], field, "{b}");
    }
}

#[test]
fn a_key_twice_in_one_object_is_refused_in_every_body_and_on_the_command_line() {
    let s = start(1);
    for (path, body, field) in [
        (
            "/v1/evaluations",
            r#"{"design":{"tension_n":8,"tension_n":30}}"#,
            "design.tension_n",
        ),
        (
            "/v1/evaluations/batch",
            r#"{"requests":[{},{"operating":{"speed_rpm":2000,"speed_rpm":9000}}]}"#,
            "requests[1].operating.speed_rpm",
        ),
        (
            "/v1/evaluations/batch",
            r#"{"requests":[{}],"requests":[{}]}"#,
            "requests",
        ),
        (
            "/v1/optimisations",
            r#"{"variables":{"tension_n":{"max":9},"tension_n":{"max":20}}}"#,
            "variables.tension_n",
        ),
    ] {
        let (st, ct, _, b) = post(&s.addr, path, body);
        assert!(common::is_problem(&ct, &b, 422), "{path}: {st} {b}");
        let p = json(&b);
        assert_eq!(p["field"], field, "{path}: {b}");
        assert_eq!(p["allowed"], "each key once in its object");
    }
    // The command line refuses them as the service does.
    let (field, _, _) = refused(&["eval"], r#"{"design":{"tension_n":8,"tension_n":30}}"#);
    assert_eq!(field, "design.tension_n");
    let (field, _, _) = refused(
        &["optimise"],
        r#"{"variables":{"tension_n":{}},"seed":1,"seed":2}"#,
    );
    assert_eq!(field, "seed");
}

#[test]
fn derivative_free_methods_through_designs_that_fail_never_panic() {
    // Every design of the first simplex fails (79 of 79 steps at a 0.3-0.5 mm
    // ring pressed with 5000 N): before, argmin unwrapped the cost there and
    // the command exited 101 with a backtrace. Now a clear failure.
    let hopeless = r#"{"design":{"tension_n":5000},"variables":{"axial_height_mm":{"min":0.3,"max":0.5}},
        "method":"nelder_mead","max_evaluations":20}"#;
    let (code, _, err) = ringpack(&["optimise"], hopeless);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("no point could be evaluated"), "{err}");
    // Over the whole tension range, where light rings fail: before, the first
    // failed design stopped the run. Now the failed ones are counted and the
    // best design is a valid one.
    for method in ["nelder_mead", "particle_swarm"] {
        let body = format!(
            r#"{{"variables":{{"tension_n":{{"min":0.5,"max":5000}},"axial_height_mm":{{"min":0.3,"max":2}}}},
            "method":"{method}","max_evaluations":40,"seed":1}}"#
        );
        let (code, out, err) = ringpack(&["optimise"], &body);
        assert_eq!(code, 0, "{method}: {err}");
        let r = json(&out);
        let failed = r["failed_evaluations"].as_u64().unwrap();
        assert!(failed > 0, "{method}: no design failed: {r}");
        assert!(failed < r["evaluations"].as_u64().unwrap(), "{r}");
        let best = &r["best"]["summary"][0];
        assert!(best["total_loss_power_w"].as_f64().unwrap() > 0.0, "{r}");
    }
}

#[test]
fn a_job_killed_and_resumed_reports_the_whole_job_s_evaluations() {
    let request = r#"{"variables":{"end_gap_mm":{},"tension_n":{}},
        "pareto":{"objectives":["fmep_kpa","gas_leakage_power_w"],"points":4},
        "constraints":[{"field":"min_film_um","min":0.1}],"max_evaluations":400}"#;
    let (code, out, err) = ringpack(&["optimise"], request);
    assert_eq!(code, 0, "{err}");
    let whole = json(&out);
    let dir = std::env::temp_dir().join(format!("ringpack-optim-kill-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut s = start_in(2, &dir);
    let (st, _, _, b) = post(&s.addr, "/v1/optimisations", request);
    assert_eq!(st, 202, "{b}");
    let id = json(&b)["id"].as_str().unwrap().to_string();
    let job = |addr: &str| json(&get(addr, &format!("/v1/optimisations/{id}")).3);
    let t0 = std::time::Instant::now();
    // Killed inside the sweep: the ends' runs done, a level's run under way.
    loop {
        let j = job(&s.addr);
        let p = &j["progress"];
        if p["iteration"].as_u64().unwrap_or(0) >= 1
            && p["run"].as_str().is_some_and(|r| r.contains("<="))
        {
            break;
        }
        assert!(
            j["status"] != "succeeded",
            "finished before it could be killed"
        );
        assert!(t0.elapsed().as_secs() < 300, "no progress: {j}");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    s.child.kill().unwrap(); // SIGKILL
    let _ = s.child.wait();
    drop(s);
    let s = start_in(2, &dir);
    let j = loop {
        let j = job(&s.addr);
        if j["status"] == "succeeded" || j["status"] == "failed" {
            break j;
        }
        assert!(t0.elapsed().as_secs() < 600, "not done: {j}");
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    assert_eq!(j["status"], "succeeded", "{j}");
    let r = &j["result"];
    for key in [
        "evaluations",
        "failed_evaluations",
        "history",
        "pareto",
        "iterations",
    ] {
        assert_eq!(r[key], whole[key], "{key}");
    }
    drop(s);
    let _ = std::fs::remove_dir_all(&dir);
}
