//! The service's router in process (`tower::ServiceExt::oneshot`, no socket):
//! statuses, problem+json bodies and headers, a job's lifecycle, the metrics,
//! every route of openapi.yaml, and a store made by the service before numbered
//! migrations and SHA-256 owner keys, migrated in place.

use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use axum::Router;
use ringpack_api::service::{app, Config};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use tower::ServiceExt;

/// A fresh data directory for test `name`.
fn data_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ringpack-router-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

async fn service(dir: &Path, tokens: &[&str]) -> Router {
    service_within(dir, tokens, 4e7).await
}

async fn service_within(dir: &Path, tokens: &[&str], max_work: f64) -> Router {
    app(&Config {
        addr: String::new(),
        data_dir: dir.to_str().unwrap().to_string(),
        workers: 2,
        tokens: tokens.iter().map(|t| t.to_string()).collect(),
        max_work,
        evaluation_timeout: ringpack_api::service::REQUEST_TIMEOUT,
        limits: Default::default(),
    })
    .await
    .unwrap()
}

/// One request: status, headers, body text.
struct Answer {
    status: StatusCode,
    headers: axum::http::HeaderMap,
    body: String,
}

impl Answer {
    fn json(&self) -> Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.body))
    }

    fn header(&self, name: header::HeaderName) -> &str {
        self.headers
            .get(&name)
            .map_or("", |v| v.to_str().unwrap_or(""))
    }

    /// An RFC 9457 problem of this status, its body.
    fn problem(&self, status: u16) -> Value {
        assert_eq!(self.status.as_u16(), status, "{}", self.body);
        assert_eq!(
            self.header(header::CONTENT_TYPE),
            "application/problem+json"
        );
        let v = self.json();
        assert_eq!(v["status"], status);
        assert!(v["type"].as_str().unwrap().starts_with("/problems/"));
        assert!(v["title"].is_string() && v["detail"].is_string(), "{v}");
        v
    }
}

async fn call(app: &Router, method: &str, path: &str, body: &str, token: Option<&str>) -> Answer {
    let mut req = Request::builder()
        .method(method)
        .uri(path)
        .header(header::CONTENT_TYPE, "application/json");
    if let Some(t) = token {
        req = req.header(header::AUTHORIZATION, format!("Bearer {t}"));
    }
    let resp = app
        .clone()
        .oneshot(req.body(Body::from(body.to_string())).unwrap())
        .await
        .unwrap();
    let status = resp.status();
    let headers = resp.headers().clone();
    let bytes = axum::body::to_bytes(resp.into_body(), usize::MAX)
        .await
        .unwrap();
    Answer {
        status,
        headers,
        body: String::from_utf8_lossy(&bytes).into_owned(),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_evaluation_is_answered_and_kept() {
    let dir = data_dir("eval");
    let app = service(&dir, &[]).await;
    let body = r#"{"design":{"tension_n":9},"solver":{"max_cycles":2}}"#;
    let a = call(&app, "POST", "/v1/evaluations", body, None).await;
    assert_eq!(a.status, 200, "{}", a.body);
    assert_eq!(a.header(header::CONTENT_TYPE), "application/json");
    assert!(a.json()["summary"]["fmep_kpa"].as_f64().unwrap() > 0.0);
    let loc = a.header(header::CONTENT_LOCATION).to_string();
    assert!(loc.starts_with("/v1/evaluations/"), "{loc}");
    let kept = call(&app, "GET", &loc, "", None).await;
    assert_eq!(kept.status, 200);
    assert_eq!(kept.json()["response"], a.json());
    assert_eq!(kept.json()["request"]["design"]["tension_n"], 9.0);
    // The metrics count it under its route.
    let m = call(&app, "GET", "/metrics", "", None).await;
    assert_eq!(m.status, 200);
    assert!(m.header(header::CONTENT_TYPE).starts_with("text/plain"));
    assert!(
        m.body.contains("ringpack_evaluations_total 1"),
        "{}",
        m.body
    );
    assert!(m.body.contains("ringpack_workers 2"), "{}", m.body);
    assert!(
        m.body.contains(
            r#"ringpack_http_requests_total{method="POST",route="/v1/evaluations",status="200"} 1"#
        ),
        "{}",
        m.body
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_requests_are_problems_naming_the_field() {
    let dir = data_dir("bad");
    let app = service(&dir, &[]).await;
    let a = call(
        &app,
        "POST",
        "/v1/evaluations",
        r#"{"design":{"tension_n":"ten"}}"#,
        None,
    )
    .await;
    let p = a.problem(422);
    assert_eq!(p["field"], "design.tension_n");
    assert_eq!(p["type"], "/problems/invalid-input");
    assert!(p["value"].is_null() && p["allowed"].is_string(), "{p}");
    let p = call(&app, "POST", "/v1/evaluations", "{\n  \"design\": ,", None)
        .await
        .problem(400);
    assert_eq!(
        (p["line"].as_u64(), p["type"].as_str()),
        (Some(2), Some("/problems/malformed-json"))
    );
    let p = call(
        &app,
        "POST",
        "/v1/evaluations/batch",
        r#"{"requests":[{},{"design":{"tension_n":-3}}]}"#,
        None,
    )
    .await
    .problem(422);
    assert_eq!(p["field"], "requests[1].design.tension_n");
    let p = call(
        &app,
        "POST",
        "/v1/evaluations/batch",
        r#"{"requests":[]}"#,
        None,
    )
    .await
    .problem(422);
    assert_eq!(
        (p["field"].as_str(), p["value"].as_u64()),
        (Some("requests"), Some(0))
    );
    let p = call(
        &app,
        "POST",
        "/v1/evaluations/batch",
        r#"{"requests":[{}],"x":1}"#,
        None,
    )
    .await
    .problem(422);
    assert_eq!(p["field"], "x");
    // 404s: no route, no preset (with the names allowed), no evaluation.
    let p = call(&app, "GET", "/v2/anything", "", None)
        .await
        .problem(404);
    assert_eq!(p["detail"], "no route GET /v2/anything");
    let p = call(&app, "GET", "/v1/presets/steam", "", None)
        .await
        .problem(404);
    assert_eq!(p["allowed"].as_array().unwrap().len(), 3);
    call(&app, "GET", "/v1/evaluations/abc", "", None)
        .await
        .problem(404);
    call(&app, "GET", "/v1/optimisations/nope", "", None)
        .await
        .problem(404);
    // 405 keeps its Allow header; 413 is a problem too.
    let a = call(&app, "DELETE", "/v1/evaluations", "", None).await;
    assert_eq!(a.problem(405)["type"], "/problems/method-not-allowed");
    assert!(a.header(header::ALLOW).contains("POST"), "{:?}", a.headers);
    let huge = " ".repeat(9 * 1024 * 1024);
    let p = call(&app, "POST", "/v1/evaluations", &huge, None)
        .await
        .problem(413);
    assert_eq!(p["type"], "/problems/too-large");
    let p = call(&app, "GET", "/v1/optimisations/nope/events", "", None)
        .await
        .problem(404);
    assert_eq!(p["title"], "No such optimisation");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn with_tokens_a_request_needs_one_and_rows_carry_its_sha256() {
    let dir = data_dir("auth");
    let app = service(&dir, &["alpha"]).await;
    let a = call(&app, "GET", "/v1/presets", "", None).await;
    a.problem(401);
    assert_eq!(a.header(header::WWW_AUTHENTICATE), "Bearer");
    assert_eq!(call(&app, "GET", "/healthz", "", None).await.status, 200);
    let body = r#"{"solver":{"max_cycles":2}}"#;
    let a = call(&app, "POST", "/v1/evaluations", body, Some("alpha")).await;
    assert_eq!(a.status, 200, "{}", a.body);
    let owners = query_strings(&dir, "SELECT owner FROM evaluations").await;
    assert_eq!(
        owners,
        ["8ed3f6ad685b959ead7022518e1af76cd816f8e8ec7ccdda1ed4018e8f2223f8"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Wait until job `id` has finished; the job.
async fn wait_done(app: &Router, id: &str) -> Value {
    let t0 = Instant::now();
    loop {
        let a = call(app, "GET", &format!("/v1/optimisations/{id}"), "", None).await;
        assert_eq!(a.status, 200, "{}", a.body);
        let j = a.json();
        if j["status"] != "queued" && j["status"] != "running" {
            return j;
        }
        assert!(t0.elapsed() < Duration::from_secs(300), "still {j}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_job_is_queued_runs_numbers_its_events_and_ends() {
    let dir = data_dir("job");
    let app = service(&dir, &[]).await;
    let a = call(
        &app,
        "POST",
        "/v1/optimisations",
        r#"{"variables":{"tension_n":{}},"max_evaluations":20}"#,
        None,
    )
    .await;
    assert_eq!(a.status, 202, "{}", a.body);
    assert_eq!(a.json()["status"], "queued");
    let id = a.json()["id"].as_str().unwrap().to_string();
    assert_eq!(
        a.header(header::LOCATION),
        format!("/v1/optimisations/{id}")
    );
    let j = wait_done(&app, &id).await;
    assert_eq!(j["status"], "succeeded", "{j}");
    assert!(j["result"]["best"].is_object(), "{j}");
    assert_eq!(j["progress"]["done"], true, "{j}");
    let list = call(&app, "GET", "/v1/optimisations", "", None)
        .await
        .json();
    assert_eq!(list["optimisations"][0]["id"], id.as_str());
    assert_eq!(list["optimisations"][0]["status"], "succeeded");
    // The events: numbered 1, 2, ... in the store's transaction; the last done.
    let ev = call(
        &app,
        "GET",
        &format!("/v1/optimisations/{id}/events"),
        "",
        None,
    )
    .await;
    assert_eq!(ev.status, 200);
    assert!(ev
        .header(header::CONTENT_TYPE)
        .starts_with("text/event-stream"));
    let ids: Vec<i64> = ev
        .body
        .lines()
        .filter_map(|l| l.strip_prefix("id: "))
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(
        ids,
        (1..=ids.len() as i64).collect::<Vec<_>>(),
        "{}",
        ev.body
    );
    assert!(ids.len() >= 3);
    let last = ev
        .body
        .lines()
        .filter_map(|l| l.strip_prefix("data: "))
        .next_back();
    assert_eq!(last, Some(r#"{"status":"succeeded","done":true}"#));
    // Finished: DELETE is a 409 naming its status; a bad Last-Event-ID a 400.
    let p = call(&app, "DELETE", &format!("/v1/optimisations/{id}"), "", None)
        .await
        .problem(409);
    assert_eq!(p["job"]["status"], "succeeded");
    let req = Request::builder()
        .uri(format!("/v1/optimisations/{id}/events"))
        .header("last-event-id", "minus one")
        .body(Body::empty())
        .unwrap();
    let resp = app.clone().oneshot(req).await.unwrap();
    assert_eq!(resp.status(), 400);
    // A cancelled job is gone (410, its problem carrying the job).
    let a = call(
        &app,
        "POST",
        "/v1/optimisations",
        r#"{"variables":{"tension_n":{}},"max_evaluations":20}"#,
        None,
    )
    .await;
    let id = a.json()["id"].as_str().unwrap().to_string();
    let a = call(&app, "DELETE", &format!("/v1/optimisations/{id}"), "", None).await;
    assert_eq!(a.status, 200, "{}", a.body);
    assert_eq!(a.json()["status"], "cancelled");
    let p = call(&app, "GET", &format!("/v1/optimisations/{id}"), "", None)
        .await
        .problem(410);
    assert_eq!(p["job"]["status"], "cancelled");
    call(&app, "DELETE", &format!("/v1/optimisations/{id}"), "", None)
        .await
        .problem(410);
    // A malformed Last-Event-ID is the request's fault, whatever the job's
    // state: 400 naming the header, not 410 (nor 404 for an unknown job).
    for job in [id.as_str(), "no-such-job"] {
        let req = Request::builder()
            .uri(format!("/v1/optimisations/{job}/events"))
            .header("last-event-id", ";iuG")
            .body(Body::empty())
            .unwrap();
        let resp = app.clone().oneshot(req).await.unwrap();
        assert_eq!(resp.status(), 400, "{job}");
        let body = axum::body::to_bytes(resp.into_body(), usize::MAX)
            .await
            .unwrap();
        let p: Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(p["field"], "Last-Event-ID", "{p}");
        assert_eq!(p["value"], ";iuG", "{p}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// (method, path) pairs of openapi.yaml: paths at two spaces, methods at four.
fn spec_routes() -> Vec<(String, String)> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../openapi.yaml")).unwrap();
    let mut out = Vec::new();
    let mut in_paths = false;
    let mut path = String::new();
    for line in text.lines() {
        if line.starts_with("paths:") {
            in_paths = true;
            continue;
        }
        if in_paths && !line.starts_with(' ') && !line.is_empty() {
            in_paths = false;
        }
        if !in_paths {
            continue;
        }
        if let Some(p) = line.strip_prefix("  /") {
            path = format!("/{}", p.trim_end_matches(':'));
        } else if let Some(m) = line.strip_prefix("    ") {
            let m = m.trim_end_matches(':');
            if ["get", "post", "put", "delete", "patch"].contains(&m) {
                out.push((m.to_uppercase(), path.clone()));
            }
        }
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_route_of_the_openapi_document_is_routed() {
    let dir = data_dir("spec");
    let app = service(&dir, &[]).await;
    let routes = spec_routes();
    assert_eq!(routes.len(), 12, "{routes:?}");
    for (method, path) in routes {
        // Path parameters filled, bodies malformed: a routed request answers its
        // own status (400 for a body that is not JSON), never the fallback's.
        let path = path.replace("{name}", "diesel-95x117").replace("{id}", "1");
        let a = call(&app, &method, &path, "{", None).await;
        assert_ne!(a.status, StatusCode::METHOD_NOT_ALLOWED, "{method} {path}");
        if a.status == 404 {
            assert!(
                !a.json()["detail"].as_str().unwrap().starts_with("no route"),
                "{method} {path}: {}",
                a.body
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every row of a one-column query on the store in `dir`, as text.
async fn query_strings(dir: &Path, q: &str) -> Vec<String> {
    let db = old_store(dir).await;
    let rows: Vec<String> = sqlx::query_scalar(q).fetch_all(&db).await.unwrap();
    db.close().await;
    rows
}

async fn old_store(dir: &Path) -> sqlx::SqlitePool {
    let opts = sqlx::sqlite::SqliteConnectOptions::new()
        .filename(dir.join("ringpack.sqlite"))
        .create_if_missing(true);
    sqlx::SqlitePool::connect_with(opts).await.unwrap()
}

/// The schema the service created before numbered migrations (jobs.rs at
/// e3497ed), with or without the owner column its `ALTER TABLE` added.
async fn create_old_schema(db: &sqlx::SqlitePool, with_owner: bool) {
    let mut qs = vec![
        "CREATE TABLE IF NOT EXISTS jobs (id TEXT PRIMARY KEY, request TEXT NOT NULL, \
         status TEXT NOT NULL, result TEXT, error TEXT, progress TEXT, created_at TEXT NOT NULL, \
         updated_at TEXT NOT NULL)",
        "CREATE TABLE IF NOT EXISTS events (job_id TEXT NOT NULL, seq INTEGER NOT NULL, \
         data TEXT NOT NULL, PRIMARY KEY (job_id, seq))",
        "CREATE TABLE IF NOT EXISTS checkpoints (key TEXT PRIMARY KEY, data BLOB NOT NULL, \
         updated_at TEXT NOT NULL)",
        "CREATE TABLE IF NOT EXISTS evaluations (id INTEGER PRIMARY KEY AUTOINCREMENT, \
         owner TEXT, request TEXT NOT NULL, response TEXT NOT NULL, created_at TEXT NOT NULL)",
    ];
    if with_owner {
        qs.push("ALTER TABLE jobs ADD COLUMN owner TEXT");
    }
    for q in qs {
        sqlx::query(q).execute(db).await.unwrap();
    }
}

const T0: &str = "2026-12-01T10:00:00.000000000Z";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_store_of_the_old_schema_is_migrated_in_place_and_keeps_its_owners() {
    let dir = data_dir("legacy");
    let db = old_store(&dir).await;
    create_old_schema(&db, true).await;
    // Two finished jobs of token "alpha" (its DefaultHasher key) and "beta",
    // with an event, and an evaluation of "alpha".
    for (id, owner) in [
        ("j-alpha", "3c87f3c3317bd39a"),
        ("j-beta", "bb8fd2aa1487d7ac"),
    ] {
        sqlx::query(
            "INSERT INTO jobs (id, request, status, result, progress, created_at, updated_at, owner) \
             VALUES (?, '{}', 'succeeded', '{\"best\":{}}', '{\"done\":true,\"status\":\"succeeded\"}', ?, ?, ?)",
        )
        .bind(id)
        .bind(T0)
        .bind(T0)
        .bind(owner)
        .execute(&db)
        .await
        .unwrap();
        sqlx::query("INSERT INTO events (job_id, seq, data) VALUES (?, 1, '{\"done\":true,\"status\":\"succeeded\"}')")
            .bind(id)
            .execute(&db)
            .await
            .unwrap();
    }
    sqlx::query(
        "INSERT INTO evaluations (owner, request, response, created_at) \
         VALUES ('3c87f3c3317bd39a', '{}', '{\"summary\":{}}', ?)",
    )
    .bind(T0)
    .execute(&db)
    .await
    .unwrap();
    db.close().await;
    // The service started with token "alpha" only: alpha's rows are re-keyed and
    // seen with its token; beta's wait, under their old key, for beta's return.
    let app = service(&dir, &["alpha"]).await;
    let list = call(&app, "GET", "/v1/optimisations", "", Some("alpha")).await;
    assert_eq!(list.status, 200, "{}", list.body);
    let jobs = list.json()["optimisations"].as_array().unwrap().clone();
    assert_eq!(jobs.len(), 1, "{jobs:?}");
    assert_eq!(jobs[0]["id"], "j-alpha");
    let j = call(&app, "GET", "/v1/optimisations/j-alpha", "", Some("alpha")).await;
    assert_eq!(j.status, 200, "{}", j.body);
    assert_eq!(j.json()["status"], "succeeded");
    assert!(j.json()["result"]["best"].is_object());
    let ev = call(
        &app,
        "GET",
        "/v1/optimisations/j-alpha/events",
        "",
        Some("alpha"),
    )
    .await;
    assert!(ev.body.contains("id: 1"), "{}", ev.body);
    let e = call(&app, "GET", "/v1/evaluations/1", "", Some("alpha")).await;
    assert_eq!(e.status, 200, "{}", e.body);
    drop(app);
    let owners = query_strings(&dir, "SELECT owner FROM jobs ORDER BY id").await;
    assert_eq!(
        owners,
        [
            "8ed3f6ad685b959ead7022518e1af76cd816f8e8ec7ccdda1ed4018e8f2223f8",
            "bb8fd2aa1487d7ac"
        ]
    );
    // Started again (the migrations recorded, nothing to re-key) with both tokens.
    let app = service(&dir, &["alpha", "beta"]).await;
    let list = call(&app, "GET", "/v1/optimisations", "", Some("beta")).await;
    assert_eq!(list.json()["optimisations"][0]["id"], "j-beta");
    let list = call(&app, "GET", "/v1/optimisations", "", Some("alpha")).await;
    assert_eq!(list.json()["optimisations"].as_array().unwrap().len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_store_from_before_owners_is_migrated_and_an_unknown_status_is_refused() {
    let dir = data_dir("pre-owner");
    let db = old_store(&dir).await;
    create_old_schema(&db, false).await;
    for (id, status) in [("j-old", "failed"), ("j-odd", "paused")] {
        sqlx::query(
            "INSERT INTO jobs (id, request, status, error, created_at, updated_at) \
             VALUES (?, '{}', ?, 'it failed', ?, ?)",
        )
        .bind(id)
        .bind(status)
        .bind(T0)
        .bind(T0)
        .execute(&db)
        .await
        .unwrap();
    }
    db.close().await;
    let app = service(&dir, &[]).await;
    let j = call(&app, "GET", "/v1/optimisations/j-old", "", None).await;
    assert_eq!(j.status, 200, "{}", j.body);
    assert_eq!(j.json()["status"], "failed");
    assert_eq!(j.json()["error"], "it failed");
    // A status that is none of the five is the store's fault: a 500 problem.
    let p = call(&app, "GET", "/v1/optimisations/j-odd", "", None)
        .await
        .problem(500);
    assert_eq!(p["type"], "/problems/store");
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_service_answers_the_golden_responses_bit_for_bit() {
    // The root crate's tests/golden: each response, its wall time dropped, as
    // serde_json writes it (shortest round-trip floats: equal text, equal bits).
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden");
    let cases: serde_json::Map<String, Value> =
        serde_json::from_str(&std::fs::read_to_string(golden.join("cases.json")).unwrap()).unwrap();
    let dir = data_dir("golden");
    let app = service_within(&dir, &[], 1e12).await;
    let requests: Vec<String> = cases.values().map(Value::to_string).collect();
    let body = format!(r#"{{"requests":[{}]}}"#, requests.join(","));
    let a = call(&app, "POST", "/v1/evaluations/batch", &body, None).await;
    assert_eq!(a.status, 200, "{}", a.body);
    let results = a.json()["results"].as_array().unwrap().clone();
    assert_eq!(results.len(), cases.len());
    for (name, r) in cases.keys().zip(results) {
        assert_eq!(r["status"], 200, "{name}: {r}");
        let mut resp = r["response"].clone();
        resp["diagnostics"]
            .as_object_mut()
            .unwrap()
            .remove("wall_ms");
        let text = serde_json::to_string_pretty(&resp).unwrap() + "\n";
        let stored = std::fs::read_to_string(golden.join(format!("{name}.json"))).unwrap();
        assert!(
            text == stored,
            "{name}: the service's response differs from the golden one"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failed_store_write_is_counted_and_a_problem_never_a_200() {
    let dir = data_dir("broken");
    let app = service(&dir, &[]).await;
    let db = old_store(&dir).await;
    sqlx::query("DROP TABLE evaluations")
        .execute(&db)
        .await
        .unwrap();
    sqlx::query("DROP TABLE jobs").execute(&db).await.unwrap();
    db.close().await;
    // An evaluation the store cannot keep is not answered as a result: the
    // store's problem (a missing table is neither a full disk nor a busy store:
    // 500); the metrics count the failure.
    let body = r#"{"solver":{"max_cycles":2}}"#;
    let a = call(&app, "POST", "/v1/evaluations", body, None).await;
    assert_eq!(a.problem(500)["type"], "/problems/store");
    assert!(a.headers.get(header::CONTENT_LOCATION).is_none());
    let m = call(&app, "GET", "/metrics", "", None).await;
    assert!(
        m.body.contains("ringpack_store_errors_total 1"),
        "{}",
        m.body
    );
    // A job the store cannot queue is the server's fault: 500, as a problem.
    let p = call(
        &app,
        "POST",
        "/v1/optimisations",
        r#"{"variables":{"tension_n":{}},"max_evaluations":20}"#,
        None,
    )
    .await
    .problem(500);
    assert_eq!(p["type"], "/problems/store");
    call(&app, "GET", "/v1/optimisations", "", None)
        .await
        .problem(500);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A service of one worker whose evaluations may do `max_work` units of work
/// and run for `timeout`.
async fn one_worker(dir: &Path, max_work: f64, timeout: Duration) -> Router {
    app(&Config {
        addr: String::new(),
        data_dir: dir.to_str().unwrap().to_string(),
        workers: 1,
        tokens: Vec::new(),
        max_work,
        evaluation_timeout: timeout,
        limits: Default::default(),
    })
    .await
    .unwrap()
}

/// A slow evaluation: a ring far too thin for its tension fails at every
/// step, on a fine grid (minutes to run to max_cycles).
const SLOW: &str =
    r#"{"design":{"axial_height_mm":0.3,"tension_n":5000},"solver":{"axial_nodes":801}}"#;

/// A cheap one.
const CHEAP: &str = r#"{"solver":{"max_cycles":2,"gas_model":"uncoupled"}}"#;

/// How long until a cheap evaluation gets the worker of `app` (retrying while
/// it is busy, 503), and its answer.
async fn until_a_worker(app: &Router, within: Duration) -> (Duration, Answer) {
    let t0 = Instant::now();
    loop {
        let a = call(app, "POST", "/v1/evaluations", CHEAP, None).await;
        if a.status != StatusCode::SERVICE_UNAVAILABLE || t0.elapsed() > within {
            return (t0.elapsed(), a);
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_goes_away_frees_its_worker_within_a_step() {
    let dir = data_dir("gone");
    let app = one_worker(&dir, 1e12, Duration::from_secs(600)).await;
    // The slow request holds the only worker; its client gives up after 1 s
    // (the request's future is dropped, as hyper drops it on a disconnect).
    let slow = call(&app, "POST", "/v1/evaluations", SLOW, None);
    assert!(tokio::time::timeout(Duration::from_secs(1), slow)
        .await
        .is_err());
    let gone = Instant::now();
    let busy = call(&app, "POST", "/v1/evaluations", CHEAP, None).await;
    // (It may have been freed already: then this one got it.)
    assert!(busy.status == 503 || busy.status == 200, "{}", busy.body);
    let (_, a) = until_a_worker(&app, Duration::from_secs(30)).await;
    println!(
        "a disconnected client's worker had answered another evaluation {:.3} s after \
         it went away",
        gone.elapsed().as_secs_f64()
    );
    assert_eq!(a.status, 200, "{}", a.body);
    // Nothing of the cancelled evaluation was counted or stored: the
    // evaluations answered are the cheap ones.
    let m = call(&app, "GET", "/metrics", "", None).await;
    let answered = 1 + usize::from(busy.status == 200);
    assert!(
        m.body
            .contains(&format!("ringpack_evaluations_total {answered}")),
        "{}",
        m.body
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_evaluation_past_its_time_limit_is_stopped_and_answered_504() {
    let dir = data_dir("limit");
    let app = one_worker(&dir, 1e12, Duration::from_millis(500)).await;
    let t0 = Instant::now();
    let a = call(&app, "POST", "/v1/evaluations", SLOW, None).await;
    let p = a.problem(504);
    assert_eq!(p["type"], "/problems/timeout");
    assert!(p["detail"].as_str().unwrap().contains("0.5 s"), "{p}");
    // Answered once stopped, within a step of the limit (generous bound).
    println!(
        "504 answered after {:.3} s (limit 0.5 s)",
        t0.elapsed().as_secs_f64()
    );
    assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
    // The worker is free at once.
    let b = call(&app, "POST", "/v1/evaluations", CHEAP, None).await;
    assert_eq!(b.status, 200, "{}", b.body);
    // A batch too: each request checks the flag.
    let batch = format!(r#"{{"requests":[{SLOW},{SLOW},{CHEAP}]}}"#);
    let c = call(&app, "POST", "/v1/evaluations/batch", &batch, None).await;
    c.problem(504);
    let d = call(&app, "POST", "/v1/evaluations", CHEAP, None).await;
    assert_eq!(d.status, 200, "{}", d.body);
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn work_past_max_work_is_stopped_though_the_estimate_allowed_it() {
    let dir = data_dir("budget");
    // The failing ring is estimated at 1.35e6 units (the top ring and the
    // three faces below it) and does about 2.6e6.
    let app = one_worker(&dir, 2e6, Duration::from_secs(600)).await;
    let body = r#"{"design":{"axial_height_mm":0.3,"tension_n":5000}}"#;
    let a = call(&app, "POST", "/v1/evaluations", body, None).await;
    let p = a.problem(422);
    assert_eq!(p["field"], "solver");
    assert!(p["detail"].as_str().unwrap().contains("max_work"), "{p}");
    assert!(p["allowed"].as_str().unwrap().contains("2.000e6"), "{p}");
    let done: f64 = p["value"].as_str().unwrap().parse().unwrap();
    // (The work done to the three figures the problem gives: past the limit.)
    assert!(done >= 2e6, "{p}");
    let _ = std::fs::remove_dir_all(&dir);
}
