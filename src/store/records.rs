//! The records the store reads and writes. Timestamps are epoch milliseconds.

use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::model::{Footprint, Layout, TaskItem};
use utoipa::ToSchema;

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

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq, sqlx::FromRow)]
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
    /// Surfaces retired from the environment: their history is kept, they are no longer
    /// observed or suggested.
    #[serde(default)]
    pub retired_surfaces: Vec<String>,
    /// Items retired from the environment: history kept, no longer observed or searched.
    #[serde(default)]
    pub retired_items: Vec<String>,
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

/// What storing one record did.
#[derive(Debug, Clone)]
pub enum RecordIngest {
    /// The record, and whether this call stored it (false: an idempotent replay).
    Stored(SnapshotRecord, bool),
    /// The idempotency key was used for another request; nothing written.
    KeyReused,
    /// The environment's active lists changed since the check; nothing written.
    ListsChanged,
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

/// The stored state of one (item, surface) pair of an environment's persistence model
/// (thesis Ch. 7): the pair's JSON state as the model update wrote it.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct StoredPair {
    pub item: String,
    pub surface: String,
    /// The pair's state (JSON).
    pub state: String,
}

/// An environment's persistence model as stored: environment statistics and pair states.
#[derive(Debug, Clone, PartialEq)]
pub struct PersistenceState {
    /// Environment-level state (JSON), e.g. gaps between snapshots.
    pub stats: String,
    pub pairs: Vec<StoredPair>,
}

/// A placement of a task with the configuration its session was shown.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskPlacement {
    pub placement: PlacementRecord,
    pub configuration_id: i64,
}

/// Session and placement counts of one task.
#[derive(Debug, Clone, Copy, Default, PartialEq, sqlx::FromRow)]
pub struct TaskCounts {
    pub sessions: i64,
    pub completed_sessions: i64,
    pub placements: i64,
}

/// What a training of a task saw: how many placements, and the largest placement id.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TaskWatermark {
    pub placements: i64,
    /// Largest placement id (0 when the task has none).
    pub max_placement_id: i64,
}

/// Persistence state handed to the model update inside the snapshot's transaction.
#[derive(Debug, Clone)]
pub struct PersistenceInput {
    /// Environment-level state (JSON), e.g. gaps between snapshots.
    pub stats: String,
    /// Every stored pair on the surfaces the update touches.
    pub pairs: Vec<StoredPair>,
    /// The snapshot is older than the newest stored one for its surface.
    pub out_of_order: bool,
}

/// What the model update wants written back.
#[derive(Debug, Clone)]
pub struct PersistenceOutput {
    pub stats: String,
    /// New or changed pairs.
    pub pairs: Vec<StoredPair>,
    /// The `out_of_order` flag to store with the snapshot: true when the update did not
    /// apply it (normally `input.out_of_order`; the update may know more, e.g. robot moves).
    pub out_of_order: bool,
}

/// The model update run inside the snapshot transaction.
pub type PersistenceUpdate =
    Box<dyn FnOnce(PersistenceInput) -> Result<PersistenceOutput, String> + Send>;

/// Counts for dashboards and metrics.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema, PartialEq, sqlx::FromRow)]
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
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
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

/// One line of a task's template history.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct TemplateVersionSummary {
    pub version: i64,
    pub etag: String,
    pub watermark: i64,
    pub placements: i64,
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
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema, PartialEq, sqlx::FromRow)]
pub struct Pin {
    pub task_id: i64,
    pub item: String,
    /// `surface`, `poi` or `item`.
    pub reference_kind: String,
    pub reference_name: String,
    pub created_at: i64,
}

/// A task's stored learning settings (`task_settings`): the parameters as JSON and the
/// public flag. A task without a row has the default parameters and is not public.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct TaskSettingsRecord {
    pub task_id: i64,
    pub params: String,
    pub public: i64,
    pub updated_at: i64,
}

/// Parameters queued for a task's next trained version only (`POST …/train` with a body).
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct TrainOverrideRecord {
    pub task_id: i64,
    pub params: String,
    pub created_at: i64,
}

/// An observation snapshot for the batch path ([`super::Store::ingest_observations`]).
#[derive(Debug, Clone)]
pub struct NewObservation {
    /// The record (kind `observation`); its `idempotency_key` is the stored (scoped) key.
    pub snapshot: NewSnapshot,
    /// Learned from (Alg. 5) or only tracked (the thesis's test phase).
    pub learn: bool,
    /// Fingerprint of the request the idempotency key names.
    pub fingerprint: Option<String>,
}

/// One stored snapshot record as the late-data replay reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct HistoryEvent {
    pub surface: String,
    pub observed_at: i64,
    pub items: Vec<String>,
    pub kind: String,
    pub learn: bool,
    pub out_of_order: bool,
}

/// What the model of a batch of observations is given inside the write transaction.
pub struct ObservationInput<'a> {
    /// Environment-level state (JSON).
    pub stats: String,
    /// Every stored pair of the surfaces the fresh observations are of.
    pub pairs: Vec<StoredPair>,
    /// The observations to apply (idempotent replays left out), in the order given.
    pub fresh: Vec<&'a NewObservation>,
    /// When the model named late surfaces ([`ObservationModel::needs_history`]): every
    /// stored observation of those surfaces and every stored robot move, in arrival (id)
    /// order. Nothing of the other surfaces.
    pub history: Option<Vec<HistoryEvent>>,
    /// When the model asked for them: the times of every stored observation of the
    /// environment (any order), for the TP Random range.
    pub times: Option<Vec<i64>>,
    /// For each of `HistoryNeed::gap_neighbors`: the stored observation times next to it.
    pub gap_neighbors: Vec<spat_core::search::TimeNeighbors>,
}

/// What of the stored history the model of a batch needs (late data).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryNeed {
    /// Surfaces with a late observation in the batch: their events are replayed.
    pub surfaces: Vec<String>,
    /// Every stored observation time of the environment: many observations older than its
    /// newest in the batch (a history upload), for the TP Random range.
    pub times: bool,
    /// Otherwise, the times of the observations older than the environment's newest whose
    /// nearest stored observation times the range needs (`ObservationInput::gap_neighbors`).
    pub gap_neighbors: Vec<i64>,
}

/// What the model of a batch wants written back.
#[derive(Debug, Clone)]
pub struct ObservationOutput {
    pub stats: String,
    /// New or changed pairs (each at most once).
    pub pairs: Vec<StoredPair>,
    /// Per fresh observation: it arrived after a newer record of its surface.
    pub out_of_order: Vec<bool>,
}

/// The persistence-model update of a batch of observations, run inside its transaction.
pub trait ObservationModel: Send + Sync {
    /// What of the stored history [`ObservationModel::apply`] needs (late data).
    fn needs_history(&self, stats: &str, fresh: &[&NewObservation]) -> Result<HistoryNeed, String>;
    /// Whether the TP Random range needs every stored observation time after all, given the
    /// neighbours of `HistoryNeed::gap_neighbors` (a late time splits the only gap as long
    /// as the largest).
    fn needs_times(
        &self,
        stats: &str,
        fresh: &[&NewObservation],
        neighbors: &[spat_core::search::TimeNeighbors],
    ) -> Result<bool, String>;
    fn apply(&self, input: ObservationInput<'_>) -> Result<ObservationOutput, String>;
}

/// What a batch of observations stored.
#[derive(Debug, Clone, Default)]
pub struct ObservationsIngested {
    /// One record per observation given, in order (replays: the stored record).
    pub records: Vec<SnapshotRecord>,
    /// Per observation: stored by this call (false: an idempotent replay).
    pub created: Vec<bool>,
    /// The index of an observation whose key was used for another request; when set,
    /// nothing was written and `records` is empty.
    pub reused: Option<usize>,
    /// The environment's active lists were changed since the batch was checked against
    /// them (a committed change of the environment): nothing was written; check again.
    pub lists_changed: bool,
}
