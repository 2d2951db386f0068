//! The API contract as tools consume it: the OpenAPI document validates with
//! `openapi-spec-validator`, and schemathesis (every check, stateful phase included) finds
//! nothing against a live `spat serve` on SQLite and on PostgreSQL.
//!
//! The Python tools come from the interpreter in `SPAT_PYTHON` (default `python3`; CI
//! makes a venv from `tests/python/requirements.txt`). A missing tool skips the test with
//! a loud message, except when `CI` is set: then it fails.

mod common;

use common::ADMIN;
use common::process::Server;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::Command;

fn python() -> String {
    std::env::var("SPAT_PYTHON").unwrap_or_else(|_| "python3".to_string())
}

/// True when `module` imports; otherwise skips loudly (or panics under `CI`).
fn have(module: &str) -> bool {
    let ok = Command::new(python())
        .args(["-c", &format!("import {module}")])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        let msg = format!(
            "{} cannot import {module}; install tests/python/requirements.txt into a venv and set SPAT_PYTHON",
            python()
        );
        if std::env::var_os("CI").is_some() {
            panic!("{msg}\n(CI is set, so this is a failure)");
        }
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "\n==================== SKIPPED ====================\n{msg}\n=================================================\n"
        );
    }
    ok
}

fn document_file() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("openapi.json");
    std::fs::write(&path, spat::api::openapi().to_pretty_json().unwrap()).unwrap();
    (dir, path)
}

#[test]
fn openapi_document_validates() {
    if !have("openapi_spec_validator") {
        return;
    }
    let (_dir, path) = document_file();
    let out = Command::new(python())
        .args([
            "-c",
            "import sys, json\n\
             from openapi_spec_validator import validate, OpenAPIV31SpecValidator\n\
             d = json.load(open(sys.argv[1]))\n\
             assert d['openapi'].startswith('3.1'), d['openapi']\n\
             validate(d, cls=OpenAPIV31SpecValidator)\n\
             print('valid')",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "openapi-spec-validator rejects the document:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_error_is_a_listed_problem() {
    let doc: serde_json::Value = serde_json::to_value(spat::api::openapi()).unwrap();
    let mut ops = 0;
    for (path, item) in doc["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            ops += 1;
            for (code, r) in op["responses"].as_object().unwrap() {
                let n: u16 = code
                    .parse()
                    .unwrap_or_else(|_| panic!("{method} {path}: status {code:?} is not one code"));
                assert!(
                    r["description"].as_str().is_some_and(|d| !d.is_empty()),
                    "{method} {path} {code}: no description"
                );
                if n >= 400 {
                    let content = r["content"].as_object().unwrap();
                    assert_eq!(
                        content.keys().collect::<Vec<_>>(),
                        ["application/problem+json"],
                        "{method} {path} {code}"
                    );
                    assert_eq!(
                        content["application/problem+json"]["schema"]["$ref"],
                        "#/components/schemas/Problem"
                    );
                }
            }
        }
    }
    assert!(ops > 40);
    let strategy = &doc["components"]["schemas"]["PlanStrategy"]["enum"];
    assert_eq!(strategy, &serde_json::json!(["optimal", "greedy"]));
}

/// Counts the 2xx answers per write operation from the server's own request metrics.
async fn write_successes(server: &Server) -> BTreeMap<String, u64> {
    let (status, body) = server.call("GET", "/metrics", None, None).await;
    assert_eq!(status, 200);
    let text = body.as_str().unwrap_or_default().to_string();
    let mut out = BTreeMap::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("spat_http_requests_total{") else {
            continue;
        };
        let Some((labels, n)) = rest.split_once("} ") else {
            continue;
        };
        let label = |k: &str| {
            labels
                .split(',')
                .find_map(|kv| kv.strip_prefix(&format!("{k}=\"")))
                .map(|v| v.trim_end_matches('"').to_string())
                .unwrap_or_default()
        };
        let (method, route, status) = (label("method"), label("route"), label("status"));
        if method == "GET" || !route.starts_with("/api/") {
            continue;
        }
        let op = format!("{method} {route}");
        if !WRITES.contains(&op.as_str()) {
            continue;
        }
        if !status.starts_with('2') {
            eprintln!("  {op} -> {status}: {}", n.trim());
        }
        let e = out.entry(op).or_insert(0);
        if status.starts_with('2') {
            *e += n.trim().parse::<u64>().unwrap_or(0);
        }
    }
    out
}

/// The fixtures whose tokens the schemathesis configuration names: an environment (robot
/// token), a crowd session to post into, and one with every item placed, to complete.
async fn bearer_fixtures(server: &Server) -> serde_json::Value {
    let (_, tasks) = server
        .call("GET", "/api/v1/tasks?limit=1", None, None)
        .await;
    let task = &tasks["items"][0];
    let (_, configs) = server
        .call(
            "GET",
            &format!("/api/v1/worlds/{}/configurations", task["world_id"]),
            None,
            None,
        )
        .await;
    let surfaces: Vec<_> = configs[0]["layout"]["rooms"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| {
            r["surface"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["name"].clone())
        })
        .take(3)
        .collect();
    let items: Vec<_> = task["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["item"].clone())
        .take(3)
        .collect();
    let (status, env) = server
        .call(
            "POST",
            "/api/v1/environments",
            Some(ADMIN),
            Some(&json!({"name": "Contract flat", "surfaces": surfaces, "items": items})),
        )
        .await;
    assert_eq!(status, 201, "{env}");
    let start = format!("/api/v1/tasks/{}/sessions", task["id"]);
    let (_, s1) = server.call("POST", &start, None, None).await;
    let (status, s2) = server.call("POST", &start, None, None).await;
    assert_eq!(status, 201, "{s2}");
    let surface = &s2["configuration"]["layout"]["rooms"][0]["surface"][0]["name"];
    let mut seq = 0;
    for it in s2["items"].as_array().unwrap() {
        for _ in 0..it["count"].as_i64().unwrap() {
            let p = json!({"item": it["item"], "surface": surface,
                "pose": {"x": 0.0, "y": 0.0, "theta": 0.0}, "seq": seq});
            let path = format!("/api/v1/sessions/{}/placements", s2["session"]["id"]);
            let (status, body) = server
                .call("POST", &path, s2["token"].as_str(), Some(&p))
                .await;
            assert_eq!(status, 201, "{body}");
            seq += 1;
        }
    }
    json!({"env": env, "s1": s1, "s2": s2})
}

/// Runs schemathesis against a live server on `url` (demo data loaded first, so ids and
/// names in the document's examples exist) and fails on any finding.
async fn fuzz(url: &str, backend: &str) {
    let store = spat::store::connect(url).await.unwrap();
    // The demo with its crowd, so the fixtures can train a template and pin a model of it.
    spat::demo_load::load(store.as_ref(), 7).await.unwrap();
    drop(store);
    let server = Server::start(
        url,
        &[
            "--workers",
            "1",
            "--debounce-ms",
            "100",
            "--placement-rate",
            "10000",
            // One fuzzer is one client with a handful of tokens: the per-token limit would
            // answer most of its requests with 429 and hide the write paths.
            "--token-rate",
            "100000",
            "--session-rate",
            "10000",
        ],
    )
    .await;
    let base = format!("http://127.0.0.1:{}", server.port);
    let (dir, doc) = document_file();
    let fixtures = bearer_fixtures(&server).await;
    let before = write_successes(&server).await;
    // Each operation gets the token it needs through the configuration, so schemathesis's
    // auth checks can take it away: the robot's on its calls, each crowd session's on its
    // own, the admin token everywhere else (tests/python/contract_hooks.py makes the
    // valid requests).
    let robot = fixtures["env"]["robot_token"].as_str().unwrap();
    let s1 = fixtures["s1"]["token"].as_str().unwrap();
    let s2 = fixtures["s2"]["token"].as_str().unwrap();
    let rules = [
        (
            "exclude",
            r"^/api/v1/(sessions/|environments/\{id\}/(snapshots|moves)$)",
            ADMIN,
        ),
        (
            "include",
            r"^/api/v1/environments/\{id\}/(snapshots|moves)$",
            robot,
        ),
        ("include", r"^/api/v1/sessions/\{id\}(/placements)?$", s1),
        ("include", r"^/api/v1/sessions/\{id\}/complete$", s2),
    ];
    let config = dir.path().join("schemathesis.toml");
    let text: String = rules
        .iter()
        .map(|(how, re, token)| {
            format!("[[operations]]\n{how}-path-regex = '{re}'\nheaders = {{ Authorization = \"Bearer {token}\" }}\n")
        })
        .collect();
    // positive_data_acceptance: a schema-valid request may still be refused for what no
    // JSON Schema can state — a snapshot naming a surface the environment lacks, a name
    // used twice in a layout (422), a task or world that is not there (404), a name that
    // exists already or an unfinished session (409), an unknown credential (401) or one
    // that may not do this (403), a stale ETag (412), the per-token limit (429). Each is
    // checked only where the operation documents it (status_code_conformance covers the
    // rest); 5xx is never accepted.
    let text = format!(
        "[checks.positive_data_acceptance]\nexpected-statuses = [\"2xx\", \"304\", \"401\", \"403\", \"404\", \"409\", \"412\", \"422\", \"429\"]\n\n{text}"
    );
    std::fs::write(&config, text).unwrap();
    let move_log = dir.path().join("moves.log");
    let hooks = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/python");
    let out = Command::new(python())
        // Schemathesis keeps a cache in its working directory: the temporary one.
        .current_dir(dir.path())
        .env("PYTHONPATH", &hooks)
        .env("SCHEMATHESIS_HOOKS", "contract_hooks")
        .env("SPAT_BASE", &base)
        .env("SPAT_ADMIN", ADMIN)
        .env("SPAT_FIXTURES", fixtures.to_string())
        .env("SPAT_MOVE_LOG", &move_log)
        .args(["-m", "schemathesis.cli", "--config-file"])
        .arg(&config)
        .arg("run")
        .arg(&doc)
        .args(["--url", &base])
        .args(["--checks", "all"])
        .args(["--phases", "examples,coverage,fuzzing,stateful"])
        // Server-Sent Event streams never end, so a fuzzer's request would only time out;
        // tests/transport.rs drives them.
        // NDJSON bodies have no serializer in schemathesis; tests/transport.rs drives the
        // bulk upload.
        .args(["--exclude-path-regex", "/events$|/snapshots/bulk$"])
        .args(["--max-examples", "8", "--max-time", "90", "--seed", "7"])
        .args(["--request-timeout", "20", "--warnings", "off"])
        .output()
        .expect("run schemathesis");
    let stdout = String::from_utf8_lossy(&out.stdout);
    // What the run got, less what the fixtures above wrote.
    let mut counts = write_successes(&server).await;
    for (op, n) in &before {
        if let Some(c) = counts.get_mut(op) {
            *c -= n;
        }
    }
    eprintln!("schemathesis on {backend}:\n{stdout}");
    let refused_moves = std::fs::read_to_string(&move_log).unwrap_or_default();
    eprintln!(
        "refused robot moves on {backend} (first 5 of {}):",
        refused_moves.lines().count()
    );
    // The hook's own example first (it is marked `ours`), then what the fuzzer made.
    let mut lines: Vec<&str> = refused_moves.lines().collect();
    lines.sort_by_key(|l| !l.contains("\"ours\": true"));
    for line in lines.iter().take(5) {
        eprintln!("  {line}");
    }
    eprintln!("2xx per write operation on {backend}:");
    for (op, n) in &counts {
        eprintln!("  {n:>6}  {op}");
    }
    assert!(
        out.status.success(),
        "schemathesis found failures on {backend} (see above)\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for op in WRITES {
        assert!(
            counts.get(*op).copied().unwrap_or(0) > 0,
            "schemathesis never got a 2xx from {op} on {backend}"
        );
    }
}

/// The write operations the fuzzer must get past validation at least once.
const WRITES: &[&str] = &[
    "POST /api/v1/worlds",
    "POST /api/v1/worlds/{id}/configurations",
    "DELETE /api/v1/worlds/{id}",
    "POST /api/v1/items",
    "POST /api/v1/tasks",
    "DELETE /api/v1/tasks/{id}",
    "POST /api/v1/tasks/{id}/sessions",
    "POST /api/v1/sessions/{id}/placements",
    "POST /api/v1/sessions/{id}/complete",
    "POST /api/v1/tasks/{id}/import",
    "POST /api/v1/tasks/{id}/train",
    "PUT /api/v1/tasks/{id}/pins/{item}",
    "DELETE /api/v1/tasks/{id}/pins/{item}",
    "POST /api/v1/environments",
    "POST /api/v1/environments/{id}/snapshots",
    "POST /api/v1/environments/{id}/moves",
];

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn schemathesis_finds_nothing_on_sqlite() {
    if !have("schemathesis") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    fuzz(&url, "sqlite").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn schemathesis_finds_nothing_on_postgres() {
    if !have("schemathesis") {
        return;
    }
    let Some(db) = common::fresh_pg().await else {
        return;
    };
    fuzz(&db.url, "postgres").await;
}

/// Every file under `dir`, relative path → contents.
fn tree(dir: &std::path::Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n != "__pycache__") {
                    stack.push(p);
                }
            } else {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

#[test]
fn python_client_is_generated_from_the_document() {
    if !have("openapi_python_client") {
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spat-client");
    let run = Command::new("bash")
        .arg(root.join("clients/python/generate.sh"))
        .arg(&out)
        .env("PYTHON", python())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let fresh = tree(&out);
    let committed = tree(&root.join("clients/python/spat-client"));
    let differ: Vec<_> = fresh
        .keys()
        .chain(committed.keys())
        .filter(|k| fresh.get(*k) != committed.get(*k))
        .collect();
    assert!(
        differ.is_empty(),
        "clients/python/spat-client differs from what openapi/openapi.json generates ({differ:?}); run clients/python/generate.sh and commit it"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn robot_example_runs_against_a_live_server() {
    if !have("httpx") || !have("attrs") {
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("spat.db").display());
    let store = spat::store::connect(&url).await.unwrap();
    let demo = spat::demo_load::load(store.as_ref(), 7).await.unwrap();
    drop(store);
    let server = Server::start(&url, &[]).await;
    // The example reads the napkin task's template: train it first.
    let napkin = demo.tasks["napkin"];
    let (status, job) = server
        .call(
            "POST",
            &format!("/api/v1/tasks/{napkin}/train"),
            Some(ADMIN),
            None,
        )
        .await;
    assert_eq!(status, 202, "{job}");
    let started = std::time::Instant::now();
    loop {
        let (_, j) = server
            .call(
                "GET",
                &format!("/api/v1/jobs/{}", job["id"]),
                Some(ADMIN),
                None,
            )
            .await;
        if j["state"] == "succeeded" {
            break;
        }
        assert!(j["state"] != "failed", "{j}");
        assert!(
            started.elapsed().as_secs() < 120,
            "training did not finish: {j}"
        );
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
    let out = Command::new(python())
        .arg(root.join("clients/python/examples/robot.py"))
        .arg(format!("http://127.0.0.1:{}", server.port))
        .arg(ADMIN)
        .env("PYTHONPATH", root.join("clients/python/spat-client"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "the robot example failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("where is"), "{stdout}");
    assert!(stdout.contains("plan: "), "{stdout}");
}
