//! Snapshot ingest over HTTP (in-process router) on SQLite and PostgreSQL: the same
//! 7-surface sweeps posted as single snapshots, as sweeps, and as NDJSON bulk uploads
//! (the workload of the transport bench). Prints wall time, snapshots/s and CPU ms per
//! snapshot; asserts nothing about speed. Run with
//! `cargo test --release --test ingest_bench -- --ignored --nocapture`. Its CPU column is
//! the whole test process (router and client); the server's own CPU, with `spat serve` as
//! its own process, is what `bench/ingest_cpu.py` measures.

mod common;

use axum::http::Method;
use common::TestApp;
use serde_json::{Value, json};
use std::time::Instant;

const SURFACES: [&str; 7] = ["s1", "s2", "s3", "s4", "s5", "s6", "s7"];
const ITEMS: [&str; 4] = ["a", "b", "c", "d"];
const T0: i64 = 1_600_000_000_000;

/// CPU seconds (user + system) of this process, from /proc.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// What sweep `k` saw on surface `j` (the transport bench's pattern: every third).
fn seen(k: usize, j: usize) -> Vec<&'static str> {
    ITEMS
        .into_iter()
        .filter(|_| (k + j).is_multiple_of(3))
        .collect()
}

async fn env(t: &TestApp, name: &str) -> (i64, String) {
    let r = t
        .admin_post(
            "/api/v1/environments",
            json!({"name": name, "surfaces": SURFACES, "items": ITEMS}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text);
    (
        r.body["environment"]["id"].as_i64().unwrap(),
        r.body["robot_token"].as_str().unwrap().to_string(),
    )
}

async fn run(t: &TestApp, mode: &str, n_sweeps: usize) -> (usize, f64, f64) {
    let (id, tok) = env(t, &format!("{mode} {n_sweeps}")).await;
    let (w0, c0) = (Instant::now(), cpu_seconds());
    match mode {
        "single" => {
            for k in 0..n_sweeps {
                for (j, s) in SURFACES.iter().enumerate() {
                    let body = json!({"surface": s, "observed_at": T0 + k as i64 * 60_000, "items": seen(k, j)});
                    let r = t
                        .call(
                            Method::POST,
                            &format!("/api/v1/environments/{id}/snapshots"),
                            Some(&tok),
                            Some(body),
                        )
                        .await;
                    assert_eq!(r.status, 201, "{}", r.text);
                }
            }
        }
        "sweep" => {
            for k in 0..n_sweeps {
                let sf: Vec<Value> = SURFACES
                    .iter()
                    .enumerate()
                    .map(|(j, s)| json!({"surface": s, "items": seen(k, j)}))
                    .collect();
                let body = json!({"observed_at": T0 + k as i64 * 60_000, "surfaces": sf});
                let r = t
                    .call(
                        Method::POST,
                        &format!("/api/v1/environments/{id}/sweeps"),
                        Some(&tok),
                        Some(body),
                    )
                    .await;
                assert_eq!(r.status, 201, "{}", r.text);
            }
        }
        _ => {
            // One upload per 20 000 lines at most (a robot uploading a day at a time).
            let mut k = 0;
            while k < n_sweeps {
                let end = (k + 20_000 / 7).min(n_sweeps);
                let mut nd = String::new();
                for kk in k..end {
                    for (j, s) in SURFACES.iter().enumerate() {
                        nd.push_str(&json!({"surface": s, "observed_at": T0 + kk as i64 * 60_000, "items": seen(kk, j)}).to_string());
                        nd.push('\n');
                    }
                }
                let req =
                    axum::http::Request::post(format!("/api/v1/environments/{id}/snapshots/bulk"))
                        .header("authorization", format!("Bearer {tok}"))
                        .header("content-type", "application/x-ndjson")
                        .body(axum::body::Body::from(nd))
                        .unwrap();
                let r = t.raw(req).await;
                assert_eq!(r.status, 200, "{}", r.text);
                k = end;
            }
        }
    }
    let n = n_sweeps * SURFACES.len();
    assert_eq!(
        t.store
            .list_snapshots(
                id,
                None,
                spat::store::Page {
                    offset: 0,
                    limit: 1
                }
            )
            .await
            .unwrap()
            .1,
        n as i64
    );
    (n, w0.elapsed().as_secs_f64(), cpu_seconds() - c0)
}

async fn report(t: &TestApp) {
    let mut out = String::from(
        "| path | snapshots | wall s | snapshots/s | CPU ms per snapshot |\n|---|---:|---:|---:|---:|\n",
    );
    let mut rates = Vec::new();
    // SPAT_BENCH_INGEST=single,bulk (for example) runs only the runs named
    // (single, sweep, bulk, bulk-large).
    let only = std::env::var("SPAT_BENCH_INGEST").unwrap_or_default();
    let runs = [
        ("single", "single", 300),
        ("sweep", "sweep", 300),
        ("bulk", "bulk", 3_000),
        ("bulk-large", "bulk", 30_000),
    ];
    let picked = |name: &str| only.is_empty() || only.split(',').any(|o| o == name);
    for (_, mode, n_sweeps) in runs.into_iter().filter(|(name, _, _)| picked(name)) {
        let (n, wall, cpu) = run(t, mode, n_sweeps).await;
        rates.push(n as f64 / wall);
        out.push_str(&format!(
            "| {mode} | {n} | {wall:.2} | {:.0} | {:.4} |\n",
            n as f64 / wall,
            cpu * 1000.0 / n as f64
        ));
    }
    println!(
        "\n### Ingest ({} backend, in-process, {} build)\n\n{out}",
        t.backend,
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
    );
    if rates.len() >= 2 && only.is_empty() {
        println!("sweep / single rate: {:.1}x\n", rates[1] / rates[0]);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "benchmark: prints ingest figures"]
async fn bench_ingest() {
    let t = common::sqlite().await;
    report(&t).await;
    t.finish().await;
    if let Some(t) = common::postgres().await {
        report(&t).await;
        t.finish().await;
    }
}
