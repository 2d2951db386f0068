//! Prometheus metrics through the `prometheus` crate (the text exposition comes from its
//! encoder, not from hand-written lines).
//!
//! Three kinds of families, merged at every scrape of `GET /metrics`:
//! - **per HTTP state** ([`HttpMetrics`]): requests by method, route and status, and the
//!   latency histogram by route, recorded by the request middleware;
//! - **per process** (a static registry): retrain jobs finished and their durations by
//!   outcome, training time per task, snapshots ingested, `spat_build_info`; recorded by
//!   the one-line functions below wherever the work happens;
//! - **read at scrape time** from the store: rows stored, job queue depth by state, the
//!   newest template version per task, pool connections in use and idle.
//!
//! The queue, version and row gauges read the shared database, so every node of a
//! cluster reports the same values for them; the counters are the scraped node's own.

use crate::store::Store;
use prometheus::{
    Encoder, HistogramOpts, HistogramVec, IntCounterVec, IntGauge, IntGaugeVec, Opts, Registry,
    TextEncoder,
};
use std::sync::LazyLock;

/// Latency buckets, seconds (0.5 ms … 5 s).
const LATENCY_BUCKETS: [f64; 12] = [
    0.0005, 0.001, 0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 5.0,
];

/// Training and job buckets, seconds (10 ms … 10 min).
const JOB_BUCKETS: [f64; 12] = [
    0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0, 30.0, 120.0, 600.0,
];

fn counter_vec(r: &Registry, name: &str, help: &str, labels: &[&str]) -> IntCounterVec {
    let c = IntCounterVec::new(Opts::new(name, help), labels).expect("valid counter options");
    r.register(Box::new(c.clone()))
        .expect("metric names are unique");
    c
}

fn histogram_vec(
    r: &Registry,
    name: &str,
    help: &str,
    labels: &[&str],
    buckets: &[f64],
) -> HistogramVec {
    let h = HistogramVec::new(
        HistogramOpts::new(name, help).buckets(buckets.to_vec()),
        labels,
    )
    .expect("valid histogram options");
    r.register(Box::new(h.clone()))
        .expect("metric names are unique");
    h
}

fn gauge_vec(r: &Registry, name: &str, help: &str, labels: &[&str]) -> IntGaugeVec {
    let g = IntGaugeVec::new(Opts::new(name, help), labels).expect("valid gauge options");
    r.register(Box::new(g.clone()))
        .expect("metric names are unique");
    g
}

/// Request counters and latency of one HTTP state (one router).
pub struct HttpMetrics {
    registry: Registry,
    requests: IntCounterVec,
    latency: HistogramVec,
}

impl Default for HttpMetrics {
    fn default() -> Self {
        let registry = Registry::new();
        let requests = counter_vec(
            &registry,
            "spat_http_requests_total",
            "HTTP requests by method, route and status.",
            &["method", "route", "status"],
        );
        let latency = histogram_vec(
            &registry,
            "spat_http_request_duration_seconds",
            "Request latency by route.",
            &["route"],
            &LATENCY_BUCKETS,
        );
        HttpMetrics {
            registry,
            requests,
            latency,
        }
    }
}

impl HttpMetrics {
    /// One answered request (`route` is the matched route template, never the raw path).
    pub fn record(&self, method: &str, route: &str, status: u16, seconds: f64) {
        let code = [
            b'0' + (status / 100 % 10) as u8,
            b'0' + (status / 10 % 10) as u8,
            b'0' + (status % 10) as u8,
        ];
        // An HTTP status is three ASCII digits.
        let code = std::str::from_utf8(&code).unwrap_or("000");
        self.requests
            .with_label_values(&[method, route, code])
            .inc();
        self.latency.with_label_values(&[route]).observe(seconds);
    }
}

/// The families this process records wherever the work happens.
struct Process {
    registry: Registry,
    jobs_finished: IntCounterVec,
    job_duration: HistogramVec,
    training: HistogramVec,
    snapshots: IntCounterVec,
}

static PROCESS: LazyLock<Process> = LazyLock::new(|| {
    let registry = Registry::new();
    let jobs_finished = counter_vec(
        &registry,
        "spat_jobs_finished_total",
        "Background jobs run to an end by this node, by kind and outcome (succeeded, skipped, retry, failed).",
        &["kind", "outcome"],
    );
    let job_duration = histogram_vec(
        &registry,
        "spat_job_duration_seconds",
        "Wall time of background jobs run by this node, by kind and outcome.",
        &["kind", "outcome"],
        &JOB_BUCKETS,
    );
    let training = histogram_vec(
        &registry,
        "spat_training_duration_seconds",
        "Time to train a template version (thesis Alg. 1 to 4), by task.",
        &["task_id"],
        &JOB_BUCKETS,
    );
    let snapshots = counter_vec(
        &registry,
        "spat_snapshots_ingested_total",
        "Observation snapshots stored by this node, by how they arrived (single, sweep, bulk; REST and rosbridge alike).",
        &["via"],
    );
    let build = gauge_vec(
        &registry,
        "spat_build_info",
        "Always 1; the labels name the build.",
        &["version", "rustc_profile"],
    );
    let profile = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    build
        .with_label_values(&[env!("CARGO_PKG_VERSION"), profile])
        .set(1);
    for via in ["single", "sweep", "bulk"] {
        snapshots.with_label_values(&[via]);
    }
    Process {
        registry,
        jobs_finished,
        job_duration,
        training,
        snapshots,
    }
});

/// A background job ended with `outcome` after `seconds` (called by the job worker).
pub fn job_finished(kind: &str, outcome: &str, seconds: f64) {
    let p = &*PROCESS;
    p.jobs_finished.with_label_values(&[kind, outcome]).inc();
    p.job_duration
        .with_label_values(&[kind, outcome])
        .observe(seconds);
}

/// A template version of `task_id` was trained in `seconds`.
pub fn training(task_id: i64, seconds: f64) {
    PROCESS
        .training
        .with_label_values(&[&task_id.to_string()])
        .observe(seconds);
}

/// `n` snapshots were stored, arriving `via` (`single`, `sweep` or `bulk`), from the
/// application use case that stored them, so REST and rosbridge count alike.
pub fn snapshots_ingested(via: &str, n: u64) {
    PROCESS.snapshots.with_label_values(&[via]).inc_by(n);
}

/// The families read from the store at scrape time. A store that does not answer leaves
/// its families out (the scrape itself still succeeds; `/readyz` says why).
async fn scrape_store(store: &Store) -> Registry {
    let r = Registry::new();
    let rows = gauge_vec(&r, "spat_rows_stored", "Rows stored, by table.", &["table"]);
    let c = store.counts().await.unwrap_or_default();
    for (t, n) in [
        ("worlds", c.worlds),
        ("tasks", c.tasks),
        ("crowd_sessions", c.sessions),
        ("placements", c.placements),
        ("environments", c.environments),
        ("snapshots", c.snapshots),
    ] {
        rows.with_label_values(&[t]).set(n);
    }
    let queue = gauge_vec(
        &r,
        "spat_jobs",
        "Background jobs in the queue (the shared database), by kind and state.",
        &["kind", "state"],
    );
    // Every state is reported, zero included, so a dashboard can tell "empty" from "absent".
    for state in ["pending", "running", "succeeded", "failed"] {
        queue.with_label_values(&["retrain", state]).set(0);
    }
    if let Ok(depth) = store.job_counts_by_state().await {
        for (kind, state, n) in depth {
            queue.with_label_values(&[&kind, &state]).set(n);
        }
    }
    let versions = gauge_vec(
        &r,
        "spat_template_version",
        "The newest template version of each task (0 before the first training).",
        &["task_id"],
    );
    if let Ok(heads) = store.template_version_heads().await {
        for (task, v) in heads {
            versions.with_label_values(&[&task.to_string()]).set(v);
        }
    }
    let pool = gauge_vec(
        &r,
        "spat_db_pool_connections",
        "Connections of this node's database pool, by state (in_use, idle).",
        &["state"],
    );
    let (size, idle, most) = match store.pool() {
        crate::store::Pool::Sqlite(p) => {
            (p.size(), p.num_idle(), p.options().get_max_connections())
        }
        crate::store::Pool::Postgres(p) => {
            (p.size(), p.num_idle(), p.options().get_max_connections())
        }
    };
    let idle = idle as i64;
    pool.with_label_values(&["idle"]).set(idle);
    pool.with_label_values(&["in_use"])
        .set((size as i64 - idle).max(0));
    let max = IntGauge::new(
        "spat_db_pool_max_connections",
        "The most connections this node's pool opens.",
    )
    .expect("valid gauge options");
    max.set(i64::from(most));
    r.register(Box::new(max.clone()))
        .expect("metric names are unique");
    r
}

/// The exposition of every family: `http`'s, this process's and the store's, in the
/// Prometheus text format (version 0.0.4).
pub async fn render(http: &HttpMetrics, store: &Store) -> String {
    let scraped = scrape_store(store).await;
    let mut families = http.registry.gather();
    families.extend(PROCESS.registry.gather());
    families.extend(scraped.gather());
    families.sort_by(|a, b| a.name().cmp(b.name()));
    let mut out = Vec::new();
    if let Err(e) = TextEncoder::new().encode(&families, &mut out) {
        tracing::error!(error = %e, "could not encode the metrics");
    }
    String::from_utf8(out).unwrap_or_default()
}

/// The content type of [`render`]'s output.
pub const CONTENT_TYPE: &str = "text/plain; version=0.0.4; charset=utf-8";
