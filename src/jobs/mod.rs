//! Background retraining: a durable job queue in the database, workers that claim jobs
//! under a lease, and the training step that turns a task's placements into an immutable
//! template version.
//!
//! Claiming uses `FOR UPDATE SKIP LOCKED` on PostgreSQL and `BEGIN IMMEDIATE` on SQLite
//! (see `store::claim_job`). A worker renews its lease while it trains; a worker that dies
//! leaves a lease that expires, and another worker takes the job over. Completion is
//! fenced by the lease, so a template version is written once even if a stale worker
//! finishes late. Training runs on the blocking pool, off the async runtime.

use crate::store::{JobOutcome, JobRecord, NewTemplateVersion, Store, StoreError, now_ms};
use sha2::{Digest, Sha256};
use spat_core::learn::{LearnParams, TrainedTemplate};
use spat_core::model::{Layout, Placement};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

/// The only job kind so far.
pub const RETRAIN: &str = "retrain";

/// How workers behave.
#[derive(Debug, Clone)]
pub struct WorkerConfig {
    /// Names the worker in leases (host, process, index).
    pub owner: String,
    /// How long a claim holds before another worker may take the job over.
    pub lease: Duration,
    /// Sleep between claims when the queue is empty.
    pub poll: Duration,
    /// Attempts before a job is marked failed.
    pub max_attempts: i64,
    /// Delay from the first new placement to its retrain, so a burst trains once.
    pub debounce: Duration,
}

impl Default for WorkerConfig {
    fn default() -> Self {
        WorkerConfig {
            owner: format!("{}-{}", hostname(), std::process::id()),
            lease: Duration::from_secs(30),
            poll: Duration::from_millis(250),
            max_attempts: 5,
            debounce: Duration::from_secs(3),
        }
    }
}

fn hostname() -> String {
    std::fs::read_to_string("/etc/hostname")
        .map(|s| s.trim().to_string())
        .ok()
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "spat".into())
}

/// Queues a debounced retrain of `task_id`: a pending one absorbs it and waits
/// `debounce` after the newest placement.
pub async fn schedule_retrain(
    store: &Store,
    task_id: i64,
    cfg: &WorkerConfig,
) -> Result<JobRecord, StoreError> {
    let debounce = cfg.debounce.as_millis() as i64;
    // A steady stream still trains at least every ten debounce periods.
    store
        .enqueue_job(
            RETRAIN,
            task_id,
            now_ms() + debounce,
            cfg.max_attempts,
            true,
            10 * debounce,
        )
        .await
}

/// The hook the API calls when a task receives placements: a debounced retrain.
pub fn retrain_hook(store: Arc<Store>, cfg: WorkerConfig) -> crate::api::PlacementHook {
    Arc::new(move |task_id| {
        let store = store.clone();
        let cfg = cfg.clone();
        Box::pin(async move {
            if let Err(e) = schedule_retrain(store.as_ref(), task_id, &cfg).await {
                tracing::warn!(task = task_id, error = %e, "could not schedule a retrain");
            }
        })
    })
}

/// What one training produced, ready to store.
pub struct Trained {
    pub template: TrainedTemplate,
    pub version: NewTemplateVersion,
}

/// The ETag of a template's content: stable for equal content, different otherwise.
pub fn etag_of(template_json: &str) -> String {
    let h = hex::encode(Sha256::digest(template_json.as_bytes()));
    format!("\"{}\"", &h[..20])
}

/// Trains a template from placements and layouts (pure; run it on a blocking thread).
pub fn train_task(
    task_id: i64,
    placements: &[Placement],
    layouts: &BTreeMap<i64, Layout>,
    watermark: i64,
    params: &LearnParams,
) -> Result<Trained, String> {
    let start = std::time::Instant::now();
    let mut template =
        spat_core::learn::train(placements, layouts, params).map_err(|e| e.to_string())?;
    let datasets = std::mem::take(&mut template.datasets);
    let datasets_json = serde_json::to_string(&DatasetsDoc {
        datasets: &datasets,
        pruned: &template.pruned,
    })
    .map_err(|e| e.to_string())?;
    let template_json = serde_json::to_string(&template).map_err(|e| e.to_string())?;
    let etag = etag_of(&template_json);
    template.datasets = datasets;
    Ok(Trained {
        version: NewTemplateVersion {
            task_id,
            watermark,
            placements: placements.len() as i64,
            code_version: concat!("spat ", env!("CARGO_PKG_VERSION")).to_string(),
            etag,
            template: template_json,
            datasets: datasets_json,
            duration_ms: start.elapsed().as_millis() as i64,
        },
        template,
    })
}

#[derive(serde::Serialize)]
struct DatasetsDoc<'a> {
    datasets: &'a [spat_core::learn::FittedDataset],
    pruned: &'a [spat_core::learn::Dataset],
}

/// Loads what a retrain of `task_id` needs: placements (with their configurations) and
/// the layouts of the task's world, and the watermark.
async fn load_inputs(
    store: &Store,
    task_id: i64,
) -> Result<(Vec<Placement>, BTreeMap<i64, Layout>, i64), StoreError> {
    let task = store.get_task(task_id).await?;
    let rows = store.task_placements(task_id).await?;
    let watermark = rows.iter().map(|r| r.placement.id).max().unwrap_or(0);
    let placements = rows
        .into_iter()
        .map(|r| (r.placement, r.configuration_id))
        .map(|(p, configuration)| Placement {
            session: p.session_id,
            configuration,
            item: p.item,
            surface: p.surface,
            pose: p.pose,
            seq: p.seq,
        })
        .collect();
    let layouts = store
        .list_configurations(task.world_id)
        .await?
        .into_iter()
        .map(|c| (c.id, c.layout))
        .collect();
    Ok((placements, layouts, watermark))
}

/// Runs one claimed retrain job to its end (success, retry or failure).
pub async fn run_job(store: Arc<Store>, job: JobRecord, cfg: &WorkerConfig) {
    let started_at = now_ms();
    let owner = cfg.owner.clone();
    // Keep the lease alive while training.
    let hb_store = store.clone();
    let hb_owner = owner.clone();
    let lease_ms = cfg.lease.as_millis() as i64;
    let job_id = job.id;
    let heartbeat = tokio::spawn(async move {
        let every = Duration::from_millis((lease_ms / 3).max(10) as u64);
        loop {
            tokio::time::sleep(every).await;
            match hb_store
                .renew_lease(job_id, &hb_owner, now_ms() + lease_ms, "training")
                .await
            {
                Ok(true) => {}
                _ => break,
            }
        }
    });
    let outcome = retrain(store.as_ref(), &job, started_at).await;
    heartbeat.abort();
    let outcome = match outcome {
        Ok(o) => o,
        Err(error) => {
            let retry_at = (job.attempts < job.max_attempts)
                .then(|| now_ms() + 1000 * (1i64 << job.attempts.clamp(0, 8)));
            tracing::warn!(job = job.id, task = job.task_id, %error, "retrain failed");
            JobOutcome::Failed { error, retry_at }
        }
    };
    match store.finish_job(job.id, &owner, outcome).await {
        Ok(true) => {}
        Ok(false) => tracing::warn!(
            job = job.id,
            "lease lost before the job finished; result discarded"
        ),
        Err(e) => tracing::error!(job = job.id, error = %e, "could not record the job outcome"),
    }
}

async fn retrain(store: &Store, job: &JobRecord, started_at: i64) -> Result<JobOutcome, String> {
    let (placements, layouts, watermark) = load_inputs(store, job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    let versions = store
        .list_template_versions(job.task_id)
        .await
        .map_err(|e| e.to_string())?;
    if let Some(v) = versions.first()
        && v.watermark == watermark
        && v.placements == placements.len() as i64
    {
        return Ok(JobOutcome::Succeeded {
            result: serde_json::json!({"up_to_date": true, "version": v.version}),
            version: None,
            started_at,
        });
    }
    if placements.is_empty() {
        return Ok(JobOutcome::Succeeded {
            result: serde_json::json!({"skipped": "the task has no placements"}),
            version: None,
            started_at,
        });
    }
    let task_id = job.task_id;
    let trained = tokio::task::spawn_blocking(move || {
        train_task(
            task_id,
            &placements,
            &layouts,
            watermark,
            &LearnParams::default(),
        )
    })
    .await
    .map_err(|e| format!("training panicked: {e}"))??;
    let v = &trained.version;
    Ok(JobOutcome::Succeeded {
        result: serde_json::json!({
            "placements": v.placements,
            "watermark": v.watermark,
            "models": trained.template.models.len(),
            "duration_ms": v.duration_ms,
        }),
        version: Some(trained.version),
        started_at,
    })
}

/// A worker loop: claim, run, repeat, until `shutdown` turns true.
pub async fn worker(
    store: Arc<Store>,
    cfg: WorkerConfig,
    mut shutdown: tokio::sync::watch::Receiver<bool>,
) {
    let lease_ms = cfg.lease.as_millis() as i64;
    loop {
        if *shutdown.borrow() {
            return;
        }
        match store.claim_job(&cfg.owner, now_ms(), lease_ms).await {
            Ok(Some(job)) => {
                tracing::info!(
                    job = job.id,
                    task = job.task_id,
                    attempt = job.attempts,
                    "retrain claimed"
                );
                run_job(store.clone(), job, &cfg).await;
                continue;
            }
            Ok(None) => {}
            Err(e) => tracing::warn!(error = %e, "could not claim a job"),
        }
        tokio::select! {
            _ = tokio::time::sleep(cfg.poll) => {}
            _ = shutdown.changed() => {}
        }
    }
}

/// Starts `n` workers; dropping or sending `true` on the returned sender stops them.
pub fn spawn_workers(
    store: Arc<Store>,
    cfg: &WorkerConfig,
    n: usize,
) -> tokio::sync::watch::Sender<bool> {
    let (tx, rx) = tokio::sync::watch::channel(false);
    for i in 0..n {
        let mut c = cfg.clone();
        c.owner = format!("{}#{i}", cfg.owner);
        tokio::spawn(worker(store.clone(), c, rx.clone()));
    }
    tx
}
