//! Storage: one [`Store`] trait, implemented for SQLite ([`sqlite::SqliteStore`]) and
//! PostgreSQL ([`postgres::PgStore`]) from the same SQL (`$n` placeholders work on both).
//!
//! Every write runs in one transaction (`BEGIN IMMEDIATE` on SQLite), so a request either
//! stores everything it carries or nothing. Timestamps are epoch milliseconds.

pub mod postgres;
mod sql;
pub mod sqlite;

use futures::future::BoxFuture;
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout, TaskItem};
use std::sync::Arc;
use utoipa::ToSchema;

pub type BoxFut<'a, T> = BoxFuture<'a, Result<T, StoreError>>;

/// Why a storage call failed.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{0} not found")]
    NotFound(String),
    #[error("{0}")]
    Conflict(String),
    #[error("{0}")]
    Invalid(String),
    #[error("database error: {0}")]
    Db(#[from] sqlx::Error),
    #[error("stored data is corrupt: {0}")]
    Corrupt(String),
}

impl From<serde_json::Error> for StoreError {
    fn from(e: serde_json::Error) -> Self {
        StoreError::Corrupt(e.to_string())
    }
}

/// Current time in epoch milliseconds.
pub fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as i64)
        .unwrap_or(0)
}

/// `offset`/`limit` of a list request.
#[derive(Debug, Clone, Copy)]
pub struct Page {
    pub offset: i64,
    pub limit: i64,
}

/// A configuration as listed inside its world.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct ConfigurationSummary {
    pub id: i64,
    pub name: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct WorldRecord {
    pub id: i64,
    pub name: String,
    pub description: String,
    pub created_at: i64,
    pub configurations: Vec<ConfigurationSummary>,
}

/// One world configuration: the thesis's JSON layout with ids.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct ConfigurationRecord {
    pub id: i64,
    pub world_id: i64,
    pub name: String,
    pub layout: Layout,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct ItemRecord {
    pub id: i64,
    pub name: String,
    pub footprint: Footprint,
    pub created_at: i64,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct TaskRecord {
    pub id: i64,
    pub name: String,
    pub description: String,
    pub world_id: i64,
    pub items: Vec<TaskItem>,
    pub created_at: i64,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct SessionRecord {
    pub id: i64,
    pub task_id: i64,
    pub configuration_id: i64,
    #[serde(skip)]
    pub token_hash: String,
    /// `crowd` or `import`.
    pub source: String,
    pub external_id: Option<String>,
    pub created_at: i64,
    pub completed_at: Option<i64>,
    pub completion_code: Option<String>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct PlacementRecord {
    pub id: i64,
    pub session_id: i64,
    pub task_id: i64,
    pub item: String,
    pub surface: String,
    /// Pose of the item in the surface frame.
    pub pose: Pose,
    pub seq: i64,
    pub created_at: i64,
}

/// A placement to store.
#[derive(Debug, Clone, PartialEq)]
pub struct NewPlacement {
    pub item: String,
    pub surface: String,
    pub pose: Pose,
    pub seq: i64,
}

/// A session with its placements, for bulk import.
#[derive(Debug, Clone)]
pub struct ImportSession {
    pub configuration_id: i64,
    pub external_id: Option<String>,
    pub placements: Vec<NewPlacement>,
}

/// What a bulk import stored.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct ImportOutcome {
    pub task_id: i64,
    pub sessions: i64,
    pub placements: i64,
    /// True when this is the stored outcome of an earlier request with the same key.
    pub replayed: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct EnvironmentRecord {
    pub id: i64,
    pub name: String,
    pub surfaces: Vec<String>,
    pub items: Vec<String>,
    #[serde(skip)]
    pub robot_token_hash: String,
    /// Seed of the environment's removal-time samples (Alg. 5), so replays are exact.
    pub seed: i64,
    pub created_at: i64,
}

/// A stored observation snapshot.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct SnapshotRecord {
    pub id: i64,
    pub environment_id: i64,
    pub surface: String,
    /// When the robot looked, epoch ms.
    pub observed_at: i64,
    pub items: Vec<String>,
    /// `observation`, or `robot_move` for an item the robot moved itself.
    pub kind: String,
    /// True when a newer snapshot of this surface was already stored.
    pub out_of_order: bool,
    pub created_at: i64,
}

/// A snapshot to store.
#[derive(Debug, Clone)]
pub struct NewSnapshot {
    pub surface: String,
    pub observed_at: i64,
    pub items: Vec<String>,
    pub kind: String,
    pub idempotency_key: Option<String>,
}

/// Persistence state handed to the model update inside the snapshot's transaction.
#[derive(Debug, Clone)]
pub struct PersistenceInput {
    /// Environment-level state (JSON), e.g. gaps between snapshots.
    pub stats: String,
    /// `(item, surface, state JSON)` of every pair on the surfaces the update touches.
    pub pairs: Vec<(String, String, String)>,
    /// The snapshot is older than the newest stored one for its surface.
    pub out_of_order: bool,
}

/// What the model update wants written back.
#[derive(Debug, Clone)]
pub struct PersistenceOutput {
    pub stats: String,
    /// `(item, surface, state JSON)` of new or changed pairs.
    pub pairs: Vec<(String, String, String)>,
    /// The `out_of_order` flag to store with the snapshot: true when the update did not
    /// apply it (normally `input.out_of_order`; the update may know more, e.g. robot moves).
    pub out_of_order: bool,
}

/// The model update run inside the snapshot transaction.
pub type PersistenceUpdate =
    Box<dyn FnOnce(PersistenceInput) -> Result<PersistenceOutput, String> + Send>;

/// Counts for dashboards and metrics.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct Counts {
    pub worlds: i64,
    pub tasks: i64,
    pub sessions: i64,
    pub placements: i64,
    pub environments: i64,
    pub snapshots: i64,
}

/// A background job (a retrain of a task's template).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct JobRecord {
    pub id: i64,
    /// `retrain`.
    pub kind: String,
    pub task_id: i64,
    /// `pending`, `running`, `succeeded` or `failed`.
    pub state: String,
    pub attempts: i64,
    pub max_attempts: i64,
    /// Not before this time (epoch ms).
    pub run_at: i64,
    /// The lease of a running job.
    pub locked_until: Option<i64>,
    /// The worker holding the lease.
    pub owner: Option<String>,
    pub last_error: Option<String>,
    pub progress: Option<String>,
    /// What the job produced (JSON), e.g. the template version.
    #[schema(value_type = Option<Object>)]
    pub result: Option<serde_json::Value>,
    pub created_at: i64,
    pub updated_at: i64,
    pub finished_at: Option<i64>,
}

/// A template version to store.
#[derive(Debug, Clone)]
pub struct NewTemplateVersion {
    pub task_id: i64,
    /// Largest placement id the training saw.
    pub watermark: i64,
    /// Number of placements it saw.
    pub placements: i64,
    pub code_version: String,
    pub etag: String,
    pub template: String,
    pub datasets: String,
    pub duration_ms: i64,
}

/// A stored, immutable template version (without its datasets).
#[derive(Debug, Clone, PartialEq)]
pub struct TemplateVersionRecord {
    pub id: i64,
    pub task_id: i64,
    pub version: i64,
    pub watermark: i64,
    pub placements: i64,
    pub code_version: String,
    pub etag: String,
    pub template: String,
    pub job_id: Option<i64>,
    pub duration_ms: i64,
    pub trained_at: i64,
}

/// How a job ended.
#[derive(Debug, Clone)]
pub enum JobOutcome {
    /// Done; `version` is written in the same transaction.
    Succeeded {
        result: serde_json::Value,
        version: Option<NewTemplateVersion>,
        started_at: i64,
    },
    /// Failed; retried at `retry_at`, or given up when None.
    Failed {
        error: String,
        retry_at: Option<i64>,
    },
}

/// A caller's preferred hypothesis for an item of a task.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq)]
pub struct Pin {
    pub task_id: i64,
    pub item: String,
    /// `surface`, `poi` or `item`.
    pub reference_kind: String,
    pub reference_name: String,
    pub created_at: i64,
}

/// Everything SPAT keeps. Both backends implement it from the same SQL.
pub trait Store: Send + Sync + 'static {
    /// `sqlite` or `postgres`.
    fn backend(&self) -> &'static str;
    fn ping(&self) -> BoxFut<'_, ()>;
    fn counts(&self) -> BoxFut<'_, Counts>;

    fn get_setting<'a>(&'a self, key: &'a str) -> BoxFut<'a, Option<String>>;
    /// Stores `value` under `key` unless a value exists; returns the value now stored.
    fn init_setting<'a>(&'a self, key: &'a str, value: &'a str) -> BoxFut<'a, String>;

    fn create_world<'a>(
        &'a self,
        name: &'a str,
        description: &'a str,
        configurations: &'a [(String, Layout)],
    ) -> BoxFut<'a, WorldRecord>;
    fn get_world(&self, id: i64) -> BoxFut<'_, WorldRecord>;
    fn list_worlds(&self, page: Page) -> BoxFut<'_, (Vec<WorldRecord>, i64)>;
    fn delete_world(&self, id: i64) -> BoxFut<'_, ()>;
    fn add_configuration<'a>(
        &'a self,
        world_id: i64,
        name: &'a str,
        layout: &'a Layout,
    ) -> BoxFut<'a, ConfigurationRecord>;
    fn get_configuration(&self, id: i64) -> BoxFut<'_, ConfigurationRecord>;
    fn list_configurations(&self, world_id: i64) -> BoxFut<'_, Vec<ConfigurationRecord>>;

    fn create_item<'a>(&'a self, name: &'a str, footprint: Footprint) -> BoxFut<'a, ItemRecord>;
    fn list_items(&self, page: Page) -> BoxFut<'_, (Vec<ItemRecord>, i64)>;
    fn get_item<'a>(&'a self, name: &'a str) -> BoxFut<'a, ItemRecord>;

    fn create_task<'a>(
        &'a self,
        name: &'a str,
        description: &'a str,
        world_id: i64,
        items: &'a [TaskItem],
    ) -> BoxFut<'a, TaskRecord>;
    fn get_task(&self, id: i64) -> BoxFut<'_, TaskRecord>;
    fn list_tasks(&self, page: Page) -> BoxFut<'_, (Vec<TaskRecord>, i64)>;
    fn delete_task(&self, id: i64) -> BoxFut<'_, ()>;
    /// `(sessions, completed sessions, placements)` of a task.
    fn task_counts(&self, task_id: i64) -> BoxFut<'_, (i64, i64, i64)>;

    fn create_session<'a>(
        &'a self,
        task_id: i64,
        configuration_id: i64,
        token_hash: &'a str,
    ) -> BoxFut<'a, SessionRecord>;
    fn get_session(&self, id: i64) -> BoxFut<'_, SessionRecord>;
    /// Stores a placement, idempotent on (session, seq): a retry with the same content
    /// returns the stored row and `false`; different content under a used seq is a conflict.
    /// `max_of_item` caps how many placements of this item the session may hold.
    fn insert_placement<'a>(
        &'a self,
        session_id: i64,
        placement: &'a NewPlacement,
        max_of_item: i64,
    ) -> BoxFut<'a, (PlacementRecord, bool)>;
    fn session_placements(&self, session_id: i64) -> BoxFut<'_, Vec<PlacementRecord>>;
    /// Marks a session complete with `code`; completing twice returns the first code.
    fn complete_session<'a>(&'a self, session_id: i64, code: &'a str) -> BoxFut<'a, SessionRecord>;
    /// Every placement of a task with its session's configuration id, in id order.
    fn task_placements(&self, task_id: i64) -> BoxFut<'_, Vec<(PlacementRecord, i64)>>;
    /// Stores all sessions and placements or none. A repeated `idempotency_key` returns the
    /// first outcome.
    fn import<'a>(
        &'a self,
        task_id: i64,
        sessions: &'a [ImportSession],
        idempotency_key: Option<&'a str>,
    ) -> BoxFut<'a, ImportOutcome>;

    fn create_environment<'a>(
        &'a self,
        name: &'a str,
        surfaces: &'a [String],
        items: &'a [String],
        robot_token_hash: &'a str,
        seed: i64,
        stats: &'a str,
    ) -> BoxFut<'a, EnvironmentRecord>;
    fn get_environment(&self, id: i64) -> BoxFut<'_, EnvironmentRecord>;
    fn list_environments(&self, page: Page) -> BoxFut<'_, (Vec<EnvironmentRecord>, i64)>;
    /// Stores a snapshot and, in the same transaction, the persistence-model update that
    /// `update` computes from the state of the pairs on `touched_surfaces`. A repeated
    /// idempotency key returns the stored snapshot and `false`, without running `update`.
    fn ingest_snapshot<'a>(
        &'a self,
        environment_id: i64,
        snapshot: &'a NewSnapshot,
        touched_surfaces: &'a [String],
        update: PersistenceUpdate,
    ) -> BoxFut<'a, (SnapshotRecord, bool)>;
    /// Snapshots in time order (`observed_at`, then id), optionally of one surface.
    fn list_snapshots<'a>(
        &'a self,
        environment_id: i64,
        surface: Option<&'a str>,
        page: Page,
    ) -> BoxFut<'a, (Vec<SnapshotRecord>, i64)>;
    /// `(stats JSON, every (item, surface, state JSON))` of an environment.
    #[allow(clippy::type_complexity)]
    fn persistence_state(
        &self,
        environment_id: i64,
    ) -> BoxFut<'_, (String, Vec<(String, String, String)>)>;
    /// [`Store::persistence_state`] restricted to the pairs of one item (a search query).
    #[allow(clippy::type_complexity)]
    fn item_persistence_state<'a>(
        &'a self,
        environment_id: i64,
        item: &'a str,
    ) -> BoxFut<'a, (String, Vec<(String, String, String)>)>;
    /// `(count, largest id)` of a task's placements: the watermark a training records.
    fn task_watermark(&self, task_id: i64) -> BoxFut<'_, (i64, i64)>;

    /// Queues a job due at `run_at`. With `dedupe`, a pending job of the same kind and task
    /// absorbs this one (and is returned): its due time moves to `run_at` (a trailing
    /// debounce), but never beyond `max_delay_ms` after the pending job was created.
    fn enqueue_job<'a>(
        &'a self,
        kind: &'a str,
        task_id: i64,
        run_at: i64,
        max_attempts: i64,
        dedupe: bool,
        max_delay_ms: i64,
    ) -> BoxFut<'a, JobRecord>;
    /// Claims the oldest due job (pending, or running with an expired lease) whose task has
    /// no other live running job, leasing it to `owner` until `now + lease_ms`.
    fn claim_job<'a>(
        &'a self,
        owner: &'a str,
        now: i64,
        lease_ms: i64,
    ) -> BoxFut<'a, Option<JobRecord>>;
    /// Extends the lease; false when `owner` no longer holds the job.
    fn renew_lease<'a>(
        &'a self,
        job_id: i64,
        owner: &'a str,
        until: i64,
        progress: &'a str,
    ) -> BoxFut<'a, bool>;
    /// Ends a job `owner` holds, writing the template version (if any) in the same
    /// transaction. False when the lease was lost: nothing is written.
    fn finish_job<'a>(
        &'a self,
        job_id: i64,
        owner: &'a str,
        outcome: JobOutcome,
    ) -> BoxFut<'a, bool>;
    fn get_job(&self, id: i64) -> BoxFut<'_, JobRecord>;
    fn list_jobs(&self, task_id: i64, page: Page) -> BoxFut<'_, (Vec<JobRecord>, i64)>;
    /// Number of accepted trainings of a task (rows of `job_runs`).
    fn count_job_runs(&self, task_id: i64) -> BoxFut<'_, i64>;

    /// The newest version number of a task's template (a cheap read).
    fn template_head(&self, task_id: i64) -> BoxFut<'_, Option<i64>>;
    /// Makes a pending job due at `run_at` (no later than it was).
    fn bring_forward(&self, job_id: i64, run_at: i64) -> BoxFut<'_, JobRecord>;
    /// The newest template version of a task, or a given one.
    fn get_template(
        &self,
        task_id: i64,
        version: Option<i64>,
    ) -> BoxFut<'_, Option<TemplateVersionRecord>>;
    /// `(version, etag, watermark, placements, trained_at)` of every version, newest first.
    #[allow(clippy::type_complexity)]
    fn list_template_versions(&self, task_id: i64)
    -> BoxFut<'_, Vec<(i64, String, i64, i64, i64)>>;
    /// The datasets JSON of a version.
    fn template_datasets(&self, task_id: i64, version: i64) -> BoxFut<'_, Option<String>>;

    fn set_pin<'a>(&'a self, pin: &'a Pin) -> BoxFut<'a, Pin>;
    fn delete_pin<'a>(&'a self, task_id: i64, item: &'a str) -> BoxFut<'a, ()>;
    fn list_pins(&self, task_id: i64) -> BoxFut<'_, Vec<Pin>>;
}

/// Opens the store a database URL names (`sqlite://…`, a file path, or `postgres://…`),
/// creating and migrating the schema.
pub async fn connect(url: &str) -> anyhow::Result<Arc<dyn Store>> {
    if url.starts_with("postgres://") || url.starts_with("postgresql://") {
        Ok(Arc::new(postgres::PgStore::connect(url).await?))
    } else {
        Ok(Arc::new(sqlite::SqliteStore::connect(url).await?))
    }
}
