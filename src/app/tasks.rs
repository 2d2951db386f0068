//! Tasks, crowd sessions, placements and bulk import (thesis §5.3.1).

use super::auth::{hash_token, new_token, require_token};
use super::validate::{self, finite_pose, name};
use super::{AdminGrant, App, AppError, AppResult, Paged};
use crate::store::{
    ConfigurationRecord, ImportOutcome, ImportSession, NewPlacement, Page, PlacementRecord,
    SessionRecord, TaskRecord, now_ms,
};
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::model::{Layout, TaskItem};
use std::collections::{BTreeMap, HashMap, HashSet};
use utoipa::ToSchema;

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewTask {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub world_id: i64,
    /// Items a demonstration places, with counts.
    pub items: Vec<TaskItem>,
    /// Learning parameters of the task's templates: any subset of `LearnParams`; the
    /// others keep their defaults (seed 0, K method `noise_bic`, 10 folds, k_max 10,
    /// δ_prune 0.05, δ 1.1, α 0.5, …).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<spat_core::learn::LearnParams>)]
    pub params: Option<serde_json::Value>,
    /// Whether the task's template, plans and placement answers are readable without a
    /// token (default false: they need the admin or a token scoped to the task).
    #[serde(default)]
    pub public: bool,
}

/// A change of a task's learning settings (admin): any of the two members.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TaskPatch {
    /// Parameters to replace (any subset of `LearnParams`); the others stay as they are.
    /// The next retrain trains a new version with them, even without new placements.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<spat_core::learn::LearnParams>)]
    pub params: Option<serde_json::Value>,
    /// Marks the task's template, plans and placement answers public (or private again).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub public: Option<bool>,
}

/// A task with its demonstration counts.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskView {
    #[serde(flatten)]
    pub task: TaskRecord,
    pub sessions: i64,
    pub completed_sessions: i64,
    pub placements: i64,
    /// The learning parameters new versions are trained with.
    pub params: spat_core::learn::LearnParams,
    /// Whether the template, plans and placement answers are public.
    pub public: bool,
}

/// Every placement of a task, with the configuration of its session (for dashboards and
/// offline analysis; the crowd page never reads it).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskPlacement {
    #[serde(flatten)]
    pub placement: PlacementRecord,
    pub configuration_id: i64,
}

/// A started crowd session: the token, the assigned configuration and what to place.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct StartedSession {
    pub session: SessionRecord,
    /// Send as `Authorization: Bearer <token>` on this session's calls. Shown once.
    pub token: String,
    pub task: TaskRecord,
    pub configuration: ConfigurationRecord,
    pub items: Vec<TaskItem>,
}

/// A session's state, for resuming after a reload.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct SessionView {
    pub session: SessionRecord,
    pub task: TaskRecord,
    pub configuration: ConfigurationRecord,
    pub placements: Vec<PlacementRecord>,
    /// Items still to place, with counts.
    pub remaining: Vec<TaskItem>,
    /// The next free sequence number.
    pub next_seq: i64,
}

/// One placement posted by the crowd page: the item, the surface, the pose in the surface
/// frame and the order within the session.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlacementInput {
    pub item: String,
    pub surface: String,
    pub pose: Pose,
    /// Sequence number within the session (0 to 9999); a retry with the same number returns
    /// the stored placement.
    pub seq: i64,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Completion {
    pub session_id: i64,
    /// Code the crowd worker reports to be paid.
    pub completion_code: String,
    pub completed_at: i64,
}

/// One demonstration to import: a configuration of the task's world and its placements.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ImportSessionInput {
    /// The researcher's own id for the demonstration; unique per task.
    #[serde(default)]
    pub external_id: Option<String>,
    pub configuration_id: i64,
    /// In order: today's shape (`item`, `surface`, `pose`, `seq`), or the thesis's
    /// (`{"surface": {"name"}, "item": {"name", "position": {x, y, theta}}}`, whose `seq` is
    /// its place in the list unless given).
    #[serde(deserialize_with = "import_placements")]
    #[schema(value_type = Vec<ImportPlacement>)]
    pub placements: Vec<PlacementInput>,
}

/// A placement of an import, in either shape.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum ImportPlacement {
    Placement(PlacementInput),
    Thesis(ThesisPlacement),
}

/// The thesis's placement record: the surface by name, the item by name with its pose in
/// the surface frame.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ThesisPlacement {
    pub surface: Named,
    pub item: ThesisItem,
    /// Order within the session (default: the place in the list).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seq: Option<i64>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Named {
    pub name: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ThesisItem {
    pub name: String,
    /// Pose in the surface frame.
    pub position: Pose,
}

/// An import placement in either shape, read by serde's derive all the way down so a
/// decode error names its exact member (`/0/placements/3/pose/theta`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnyPlacement {
    item: AnyItem,
    surface: AnySurface,
    #[serde(default)]
    pose: Option<Pose>,
    #[serde(default)]
    seq: Option<i64>,
}

/// Today's `"item": "Cup"` or the thesis's `"item": {"name", "position"}`.
enum AnyItem {
    Name(String),
    Thesis(ThesisItem),
}

/// Today's `"surface": "Table"` or the thesis's `"surface": {"name"}`.
enum AnySurface {
    Name(String),
    Thesis(Named),
}

/// Decodes a string as `name`, an object as `T` (through the same deserializer, so an
/// error inside the object keeps its path).
fn name_or<'de, D, T, R>(d: D, name: fn(String) -> R, object: fn(T) -> R) -> Result<R, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct V<T, R>(fn(String) -> R, fn(T) -> R);
    impl<'de, T: Deserialize<'de>, R> serde::de::Visitor<'de> for V<T, R> {
        type Value = R;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a name, or an object with a name")
        }
        fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<R, E> {
            Ok((self.0)(s.to_owned()))
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, m: A) -> Result<R, A::Error> {
            T::deserialize(serde::de::value::MapAccessDeserializer::new(m)).map(self.1)
        }
    }
    d.deserialize_any(V(name, object))
}

impl<'de> Deserialize<'de> for AnyItem {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        name_or(d, AnyItem::Name, AnyItem::Thesis)
    }
}

impl<'de> Deserialize<'de> for AnySurface {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        name_or(d, AnySurface::Name, AnySurface::Thesis)
    }
}

/// Reads an import's placements in either shape (the thesis's has an object `item`) into
/// one: what is stored and fingerprinted is the same for both. Today's shape needs `pose`
/// and `seq`; the thesis's carries the pose as `item.position` and `seq` defaults to the
/// place in the list.
fn import_placements<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Vec<PlacementInput>, D::Error> {
    use serde::de::Error;
    let raw: Vec<AnyPlacement> = Deserialize::deserialize(d)?;
    raw.into_iter()
        .enumerate()
        .map(|(i, p)| match (p.item, p.surface, p.pose) {
            (AnyItem::Thesis(t), AnySurface::Thesis(surface), None) => Ok(PlacementInput {
                item: t.name,
                surface: surface.name,
                pose: t.position,
                seq: p.seq.unwrap_or(i as i64),
            }),
            (AnyItem::Name(item), AnySurface::Name(surface), Some(pose)) => match p.seq {
                Some(seq) => Ok(PlacementInput {
                    item,
                    surface,
                    pose,
                    seq,
                }),
                None => Err(D::Error::missing_field("seq")),
            },
            (AnyItem::Name(_), AnySurface::Name(_), None) => Err(D::Error::missing_field("pose")),
            _ => Err(D::Error::custom(format!(
                "placements[{i}]: either today's shape (item, surface, pose, seq as \
                     strings and a pose) or the thesis's (surface {{name}}, item {{name, \
                     position}}), not a mix"
            ))),
        })
        .collect()
}

/// A stored placement, and whether this call stored it (false: a retry of the same seq).
pub struct PostedPlacement {
    pub placement: PlacementRecord,
    pub created: bool,
}

fn remaining(task: &TaskRecord, placements: &[PlacementRecord]) -> Vec<TaskItem> {
    let mut placed: HashMap<&str, u32> = HashMap::new();
    for p in placements {
        *placed.entry(p.item.as_str()).or_default() += 1;
    }
    task.items
        .iter()
        .filter_map(|it| {
            let left = it
                .count
                .saturating_sub(*placed.get(it.item.as_str()).unwrap_or(&0));
            (left > 0).then(|| TaskItem {
                item: it.item.clone(),
                count: left,
            })
        })
        .collect()
}

/// Checks a placement against the task and the configuration: known item, known surface,
/// finite pose on the surface footprint. Returns how many of the item a session places.
fn check_placement(
    field: &str,
    p: &PlacementInput,
    task: &TaskRecord,
    layout: &Layout,
) -> AppResult<i64> {
    let Some(it) = task.items.iter().find(|i| i.item == p.item) else {
        return Err(AppError::invalid(
            format!("{field}item"),
            format!("{:?} is not an item of this task", p.item),
        ));
    };
    if !(0..10_000).contains(&p.seq) {
        return Err(AppError::invalid(
            format!("{field}seq"),
            "must be between 0 and 9999",
        ));
    }
    finite_pose(&format!("{field}pose"), &p.pose)?;
    let Some((_, surface)) = layout.surface(&p.surface) else {
        return Err(AppError::invalid(
            format!("{field}surface"),
            format!("{:?} is not a surface of this configuration", p.surface),
        ));
    };
    if !surface.footprint.contains(p.pose.x, p.pose.y) {
        // A footprint the world never gave is the service's default: say so, so the
        // refusal is not read as a fact about the world.
        let whose = if surface.footprint_defaulted {
            "a default: the world gave no footprint for this surface"
        } else {
            "as the world gives it"
        };
        return Err(AppError::invalid(
            format!("{field}pose"),
            format!(
                "({}, {}) is off the {:?} footprint ({} × {} m, {whose}; centred on the \
                 surface frame)",
                p.pose.x, p.pose.y, p.surface, surface.footprint.width, surface.footprint.depth
            ),
        ));
    }
    Ok(it.count as i64)
}

fn new_placement(p: PlacementInput) -> NewPlacement {
    NewPlacement {
        item: p.item,
        surface: p.surface,
        pose: p.pose,
        seq: p.seq,
    }
}

impl App {
    /// Creates a task over a world's configurations.
    pub async fn create_task(&self, _: &AdminGrant, t: NewTask) -> AppResult<TaskView> {
        name("name", &t.name)?;
        validate::description(&t.description)?;
        if t.items.is_empty() || t.items.len() > 64 {
            return Err(AppError::invalid(
                "items",
                "a task places 1 to 64 item types",
            ));
        }
        let params = match &t.params {
            Some(v) => {
                super::learning::merge_params("/params", &Default::default(), v)?.into_inner()
            }
            None => Default::default(),
        };
        let mut seen = HashSet::new();
        for (i, it) in t.items.iter().enumerate() {
            if !seen.insert(it.item.clone()) {
                return Err(AppError::invalid(
                    format!("items[{i}].item"),
                    "is listed twice",
                ));
            }
            if !(1..=50).contains(&it.count) {
                return Err(AppError::invalid(
                    format!("items[{i}].count"),
                    "must be between 1 and 50",
                ));
            }
            self.store.get_item(&it.item).await.map_err(|_| {
                AppError::invalid(
                    format!("items[{i}].item"),
                    format!("{:?} is not in the item catalogue", it.item),
                )
            })?;
        }
        let world = self.store.get_world(t.world_id).await.map_err(|_| {
            AppError::invalid("world_id", format!("world {} does not exist", t.world_id))
        })?;
        if world.configurations.is_empty() {
            return Err(AppError::invalid(
                "world_id",
                "the world has no configurations",
            ));
        }
        let task = self
            .store
            .create_task(&t.name, &t.description, t.world_id, &t.items)
            .await?;
        self.put_task_settings(task.id, &params, t.public).await?;
        Ok(TaskView {
            task,
            sessions: 0,
            completed_sessions: 0,
            placements: 0,
            params,
            public: t.public,
        })
    }

    /// Changes a task's learning parameters and/or its public flag (admin).
    pub async fn patch_task(&self, _: &AdminGrant, id: i64, p: TaskPatch) -> AppResult<TaskView> {
        let task = self.store.get_task(id).await?;
        let current = self.task_settings(id).await?;
        let params = match &p.params {
            Some(v) => super::learning::merge_params("/params", &current.params, v)?.into_inner(),
            None => current.params,
        };
        let public = p.public.unwrap_or(current.public);
        self.put_task_settings(id, &params, public).await?;
        self.task_view(task).await
    }

    async fn task_view(&self, task: TaskRecord) -> AppResult<TaskView> {
        let crate::store::TaskCounts {
            sessions,
            completed_sessions,
            placements,
        } = self.store.task_counts(task.id).await?;
        let settings = self.task_settings(task.id).await?;
        Ok(TaskView {
            task,
            sessions,
            completed_sessions,
            placements,
            params: settings.params,
            public: settings.public,
        })
    }

    pub async fn list_tasks(&self, page: Page) -> AppResult<Paged<TaskView>> {
        let (tasks, total) = self.store.list_tasks(page).await?;
        let mut items = Vec::with_capacity(tasks.len());
        for t in tasks {
            items.push(self.task_view(t).await?);
        }
        Ok(Paged::new(items, total, page))
    }

    pub async fn get_task(&self, id: i64) -> AppResult<TaskView> {
        let t = self.store.get_task(id).await?;
        self.task_view(t).await
    }

    /// Deletes a task and its demonstrations.
    pub async fn delete_task(&self, _: &AdminGrant, id: i64) -> AppResult<()> {
        Ok(self.store.delete_task(id).await?)
    }

    pub async fn task_placements(&self, id: i64) -> AppResult<Vec<TaskPlacement>> {
        self.store.get_task(id).await?;
        let rows = self.store.task_placements(id).await?;
        Ok(rows
            .into_iter()
            .map(|row| TaskPlacement {
                placement: row.placement,
                configuration_id: row.configuration_id,
            })
            .collect())
    }

    /// Starts a crowd session on one of the task's world configurations, chosen at random.
    pub async fn start_session(&self, task_id: i64) -> AppResult<StartedSession> {
        let task = self.store.get_task(task_id).await?;
        let world = self.store.get_world(task.world_id).await?;
        if world.configurations.is_empty() {
            return Err(AppError::conflict("the task's world has no configurations"));
        }
        let pick = rand::random_range(0..world.configurations.len());
        let configuration = self
            .store
            .get_configuration(world.configurations[pick].id)
            .await?;
        let token = new_token();
        let session = self
            .store
            .create_session(task.id, configuration.id, &hash_token(&token))
            .await?;
        let items = task.items.clone();
        Ok(StartedSession {
            session,
            token,
            task,
            configuration,
            items,
        })
    }

    /// The crowd session `id`, if `token` is its token.
    async fn crowd_session(&self, token: Option<&str>, id: i64) -> AppResult<SessionRecord> {
        let s = self.store.get_session(id).await?;
        if s.source != "crowd" {
            return Err(AppError::not_found(format!("session {id} does not exist")));
        }
        require_token(token, &s.token_hash, "session")?;
        Ok(s)
    }

    /// Whether the caller may read a task's derived answers (template, versions, plans,
    /// placement answers): anyone when an admin marked the task public, otherwise as
    /// `authorize(Task(id), Read)` decides. Every transport asks this one question.
    pub async fn authorize_task_answers(&self, token: Option<&str>, id: i64) -> AppResult<()> {
        if self.store.task_is_public(id).await? {
            return Ok(());
        }
        self.authorize(token, super::Resource::Task(id), super::Action::Read)
            .await
            .map(|_| ())
    }

    /// Checks the session token before a placement (transports rate-limit in between).
    pub async fn authorize_session(&self, token: Option<&str>, id: i64) -> AppResult<()> {
        self.crowd_session(token, id).await.map(|_| ())
    }

    /// A crowd session's state (needs the session token, or the admin's).
    pub async fn get_session(&self, token: Option<&str>, id: i64) -> AppResult<SessionView> {
        let session = match self
            .authorize(token, super::Resource::Session(id), super::Action::Read)
            .await
        {
            Ok(super::Grant::Admin) => {
                let s = self.store.get_session(id).await?;
                if s.source != "crowd" {
                    return Err(AppError::not_found(format!("session {id} does not exist")));
                }
                s
            }
            _ => self.crowd_session(token, id).await?,
        };
        let task = self.store.get_task(session.task_id).await?;
        let configuration = self
            .store
            .get_configuration(session.configuration_id)
            .await?;
        let placements = self.store.session_placements(id).await?;
        let next_seq = placements.iter().map(|p| p.seq + 1).max().unwrap_or(0);
        let remaining = remaining(&task, &placements);
        Ok(SessionView {
            session,
            task,
            configuration,
            placements,
            remaining,
            next_seq,
        })
    }

    /// Stores a placement (needs the session token); idempotent on (session, seq).
    pub async fn post_placement(
        &self,
        token: Option<&str>,
        id: i64,
        p: PlacementInput,
    ) -> AppResult<PostedPlacement> {
        let session = self.crowd_session(token, id).await?;
        let task = self.store.get_task(session.task_id).await?;
        let cfg = self
            .store
            .get_configuration(session.configuration_id)
            .await?;
        let max = check_placement("", &p, &task, &cfg.layout)?;
        let (placement, created) = self
            .store
            .insert_placement(id, &new_placement(p), max)
            .await?;
        if created {
            self.placements_arrived(task.id).await;
        }
        Ok(PostedPlacement { placement, created })
    }

    /// Completes a session once every item is placed (needs the session token).
    pub async fn complete_session(&self, token: Option<&str>, id: i64) -> AppResult<Completion> {
        let session = self.crowd_session(token, id).await?;
        let task = self.store.get_task(session.task_id).await?;
        let placements = self.store.session_placements(id).await?;
        let left = remaining(&task, &placements);
        if !left.is_empty() {
            let list: Vec<String> = left
                .iter()
                .map(|i| format!("{} × {}", i.count, i.item))
                .collect();
            return Err(AppError::conflict(format!(
                "items are still to place: {}",
                list.join(", ")
            )));
        }
        let code = format!("SPAT-{}", &new_token()[..10].to_uppercase());
        let s = self.store.complete_session(id, &code).await?;
        Ok(Completion {
            session_id: id,
            completion_code: s.completion_code.unwrap_or(code),
            completed_at: s.completed_at.unwrap_or_default(),
        })
    }

    /// Bulk import of demonstrations: all are validated and stored in one transaction, or
    /// none is. An `Idempotency-Key` (`raw_key`, scoped to the caller's `token`) makes a
    /// retry of the same import return the first outcome (`replayed`); the same key with
    /// another import (or another task) is refused (`idempotency::reused`); a key older
    /// than `idempotency::KEY_TTL_MS` is forgotten.
    pub async fn import(
        &self,
        _: &AdminGrant,
        task_id: i64,
        token: Option<&str>,
        raw_key: Option<&[u8]>,
        sessions: Vec<ImportSessionInput>,
    ) -> AppResult<ImportOutcome> {
        use super::idempotency::{IdempotencyKey, KEY_TTL_MS, reused};
        let key = IdempotencyKey::of(raw_key, token, &(task_id, &sessions))?;
        if sessions.is_empty() {
            return Err(AppError::invalid("", "the import holds no sessions"));
        }
        let task = self.store.get_task(task_id).await?;
        let world_configs: BTreeMap<i64, Layout> = self
            .store
            .list_configurations(task.world_id)
            .await?
            .into_iter()
            .map(|c| (c.id, c.layout))
            .collect();
        let mut ext = HashSet::new();
        let mut out = Vec::with_capacity(sessions.len());
        for (si, s) in sessions.into_iter().enumerate() {
            let Some(layout) = world_configs.get(&s.configuration_id) else {
                return Err(AppError::invalid(
                    format!("[{si}].configuration_id"),
                    format!(
                        "{} is not a configuration of the task's world",
                        s.configuration_id
                    ),
                ));
            };
            if let Some(e) = &s.external_id {
                name(&format!("[{si}].external_id"), e)?;
                if !ext.insert(e.clone()) {
                    return Err(AppError::invalid(
                        format!("[{si}].external_id"),
                        "repeats within the import",
                    ));
                }
            }
            if s.placements.is_empty() {
                return Err(AppError::invalid(
                    format!("[{si}].placements"),
                    "a session needs at least one placement",
                ));
            }
            let mut seqs = HashSet::new();
            let mut counts: HashMap<String, i64> = HashMap::new();
            let mut placements = Vec::with_capacity(s.placements.len());
            for (pi, p) in s.placements.into_iter().enumerate() {
                let field = format!("[{si}].placements[{pi}].");
                let max = check_placement(&field, &p, &task, layout)?;
                if !seqs.insert(p.seq) {
                    return Err(AppError::invalid(
                        format!("{field}seq"),
                        "repeats within the session",
                    ));
                }
                let c = counts.entry(p.item.clone()).or_default();
                *c += 1;
                if *c > max {
                    return Err(AppError::invalid(
                        format!("{field}item"),
                        format!("more than {max} of {:?}", p.item),
                    ));
                }
                placements.push(new_placement(p));
            }
            out.push(ImportSession {
                configuration_id: s.configuration_id,
                external_id: s.external_id,
                placements,
            });
        }
        let stored = key.as_ref().map(|k| (k.stored(), k.fingerprint.clone()));
        let outcome = self
            .store
            .import(
                task_id,
                &out,
                stored.as_ref().map(|(k, f)| (k.as_str(), f.as_str())),
                now_ms() - KEY_TTL_MS,
            )
            .await?
            .ok_or_else(reused)?;
        if !outcome.replayed {
            self.placements_arrived(task_id).await;
        }
        Ok(outcome)
    }
}
