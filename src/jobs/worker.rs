//! Workers: claim a job under a lease, keep the lease alive while it runs, record the
//! outcome; [`Workers`] is the handle that stops them.

use super::queue::WorkerConfig;
use super::retrain::retrain;
use crate::store::{JobOutcome, JobRecord, Store, now_ms};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::watch;
use tokio::task::JoinHandle;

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
    let clock = std::time::Instant::now();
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
    let label = match &outcome {
        JobOutcome::Succeeded {
            version: Some(v), ..
        } => {
            crate::metrics::training(job.task_id, v.duration_ms as f64 / 1000.0);
            "succeeded"
        }
        JobOutcome::Succeeded { version: None, .. } => "skipped",
        JobOutcome::Failed {
            retry_at: Some(_), ..
        } => "retry",
        JobOutcome::Failed { retry_at: None, .. } => "failed",
    };
    crate::metrics::job_finished(&job.kind, label, clock.elapsed().as_secs_f64());
    match store.finish_job(job.id, &owner, outcome).await {
        Ok(true) => {}
        Ok(false) => tracing::warn!(
            job = job.id,
            "lease lost before the job finished; result discarded"
        ),
        Err(e) => tracing::error!(job = job.id, error = %e, "could not record the job outcome"),
    }
}

/// A worker loop: claim, run, repeat, until `shutdown` turns true.
pub async fn worker(store: Arc<Store>, cfg: WorkerConfig, mut shutdown: watch::Receiver<bool>) {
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
            // A closed channel (the handle is gone) also means stop, never a busy loop.
            changed = shutdown.changed() => if changed.is_err() { return },
        }
    }
}

/// Running workers. [`Workers::stop`] asks them to stop and waits until each has
/// finished its current job; dropping the handle asks them to stop without waiting.
pub struct Workers {
    stop: watch::Sender<bool>,
    handles: Vec<JoinHandle<()>>,
}

impl Workers {
    /// Stops the workers and waits for them (a job in progress runs to its end).
    pub async fn stop(mut self) {
        let _ = self.stop.send(true);
        for h in std::mem::take(&mut self.handles) {
            if let Err(e) = h.await {
                tracing::error!(error = %e, "a retrain worker panicked");
            }
        }
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        let _ = self.stop.send(true);
    }
}

/// Starts `n` workers, named `owner#0`, `owner#1`, …
pub fn spawn_workers(store: Arc<Store>, cfg: &WorkerConfig, n: usize) -> Workers {
    let (stop, rx) = watch::channel(false);
    let handles = (0..n)
        .map(|i| {
            let mut c = cfg.clone();
            c.owner = format!("{}#{i}", cfg.owner);
            tokio::spawn(worker(store.clone(), c, rx.clone()))
        })
        .collect();
    Workers { stop, handles }
}
