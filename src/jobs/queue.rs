//! The retrain queue: how workers behave, and the debounced scheduling of a retrain when
//! a task receives placements.

use crate::app::Notifier;
use crate::app::templates::RETRAIN;
use crate::store::{JobRecord, Store, StoreError, now_ms};
use futures::future::BoxFuture;
use std::sync::Arc;
use std::time::Duration;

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

/// Schedules a debounced retrain whenever the application reports new placements.
pub struct RetrainNotifier {
    store: Arc<Store>,
    cfg: WorkerConfig,
}

impl Notifier for RetrainNotifier {
    fn placements_arrived(&self, task_id: i64) -> BoxFuture<'static, ()> {
        let store = self.store.clone();
        let cfg = self.cfg.clone();
        Box::pin(async move {
            if let Err(e) = schedule_retrain(store.as_ref(), task_id, &cfg).await {
                tracing::warn!(task = task_id, error = %e, "could not schedule a retrain");
            }
        })
    }
}

/// The notifier to install in the application (`App::with_notifier`).
pub fn retrain_notifier(store: Arc<Store>, cfg: WorkerConfig) -> Arc<dyn Notifier> {
    Arc::new(RetrainNotifier { store, cfg })
}
