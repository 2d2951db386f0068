//! Background retraining (thesis Ch. 5–6 run as a service): a durable job queue in the
//! database ([`queue`]), workers that claim jobs under a lease ([`worker`]), and the
//! training step that turns a task's placements into an immutable template version
//! ([`retrain`]). The application layer hears nothing from here; this layer implements
//! its [`crate::app::Notifier`] to schedule retrains when placements arrive.
//!
//! Claiming uses `FOR UPDATE SKIP LOCKED` on PostgreSQL and `BEGIN IMMEDIATE` on SQLite
//! (see `store::claim_job`). A worker renews its lease while it trains; a worker that dies
//! leaves a lease that expires, and another worker takes the job over. Completion is
//! fenced by the lease, so a template version is written once even if a stale worker
//! finishes late. Training runs on the blocking pool, off the async runtime.

pub mod queue;
pub mod retrain;
pub mod worker;

pub use crate::app::templates::{RETRAIN, etag_of};
pub use queue::{RetrainNotifier, WorkerConfig, retrain_notifier, schedule_retrain};
pub use retrain::{Trained, train_task};
pub use worker::{Workers, run_job, spawn_workers, worker};
