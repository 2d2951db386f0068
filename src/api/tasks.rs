//! Tasks, crowd sessions, placements and bulk import (thesis §5.3.1).

use super::error::{ApiError, ApiJson, ApiResult, finite_pose, name, parse_json, read_body};
use super::support::{PageQuery, Paged, hash_token, idempotency_key, new_token, require_token};
use super::{Admin, AppState, ClientAddr};
use crate::store::{
    ConfigurationRecord, ImportOutcome, ImportSession, NewPlacement, PlacementRecord,
    SessionRecord, TaskRecord,
};
use axum::Json;
use axum::extract::{Path, Query, Request, State};
use axum::http::{HeaderMap, StatusCode};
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
}

/// A task with its demonstration counts.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskView {
    #[serde(flatten)]
    pub task: TaskRecord,
    pub sessions: i64,
    pub completed_sessions: i64,
    pub placements: i64,
}

/// Create a task over a world's configurations.
#[utoipa::path(post, path = "/api/v1/tasks", tag = "tasks", request_body = NewTask, security(("admin" = [])),
    responses((status = 201, body = TaskView), (status = "4XX", body = super::error::Problem)))]
pub async fn create_task(
    State(st): State<AppState>,
    _: Admin,
    ApiJson(t): ApiJson<NewTask>,
) -> ApiResult<(StatusCode, Json<TaskView>)> {
    name("name", &t.name)?;
    if t.description.len() > 10_000 {
        return Err(ApiError::invalid(
            "description",
            "must be at most 10 000 bytes",
        ));
    }
    if t.items.is_empty() || t.items.len() > 64 {
        return Err(ApiError::invalid(
            "items",
            "a task places 1 to 64 item types",
        ));
    }
    let mut seen = HashSet::new();
    for (i, it) in t.items.iter().enumerate() {
        if !seen.insert(it.item.clone()) {
            return Err(ApiError::invalid(
                format!("items[{i}].item"),
                "is listed twice",
            ));
        }
        if !(1..=50).contains(&it.count) {
            return Err(ApiError::invalid(
                format!("items[{i}].count"),
                "must be between 1 and 50",
            ));
        }
        st.store.get_item(&it.item).await.map_err(|_| {
            ApiError::invalid(
                format!("items[{i}].item"),
                format!("{:?} is not in the item catalogue", it.item),
            )
        })?;
    }
    let world = st.store.get_world(t.world_id).await.map_err(|_| {
        ApiError::invalid("world_id", format!("world {} does not exist", t.world_id))
    })?;
    if world.configurations.is_empty() {
        return Err(ApiError::invalid(
            "world_id",
            "the world has no configurations",
        ));
    }
    let task = st
        .store
        .create_task(&t.name, &t.description, t.world_id, &t.items)
        .await?;
    Ok((
        StatusCode::CREATED,
        Json(TaskView {
            task,
            sessions: 0,
            completed_sessions: 0,
            placements: 0,
        }),
    ))
}

async fn task_view(st: &AppState, task: TaskRecord) -> ApiResult<TaskView> {
    let counts = st.store.task_counts(task.id).await?;
    let (sessions, completed_sessions, placements) = (
        counts.sessions,
        counts.completed_sessions,
        counts.placements,
    );
    Ok(TaskView {
        task,
        sessions,
        completed_sessions,
        placements,
    })
}

/// List tasks with their counts.
#[utoipa::path(get, path = "/api/v1/tasks", tag = "tasks", params(PageQuery),
    responses((status = 200, body = Paged<TaskView>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_tasks(
    State(st): State<AppState>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<TaskView>>> {
    let page = q.page()?;
    let (tasks, total) = st.store.list_tasks(page).await?;
    let mut items = Vec::with_capacity(tasks.len());
    for t in tasks {
        items.push(task_view(&st, t).await?);
    }
    Ok(Json(Paged::new(items, total, page)))
}

/// Read a task.
#[utoipa::path(get, path = "/api/v1/tasks/{id}", tag = "tasks", params(("id" = i64, Path)),
    responses((status = 200, body = TaskView), (status = "4XX", body = super::error::Problem)))]
pub async fn get_task(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<TaskView>> {
    let t = st.store.get_task(id).await?;
    Ok(Json(task_view(&st, t).await?))
}

/// Delete a task and its demonstrations.
#[utoipa::path(delete, path = "/api/v1/tasks/{id}", tag = "tasks", params(("id" = i64, Path)),
    security(("admin" = [])), responses((status = 204), (status = "4XX", body = super::error::Problem)))]
pub async fn delete_task(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<i64>,
) -> ApiResult<StatusCode> {
    st.store.delete_task(id).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// Every placement of a task, with the configuration of its session (for dashboards and
/// offline analysis; the crowd page never reads it).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskPlacement {
    #[serde(flatten)]
    pub placement: PlacementRecord,
    pub configuration_id: i64,
}

#[utoipa::path(get, path = "/api/v1/tasks/{id}/placements", tag = "tasks", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<TaskPlacement>), (status = "4XX", body = super::error::Problem)))]
pub async fn task_placements(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<TaskPlacement>>> {
    st.store.get_task(id).await?;
    let rows = st.store.task_placements(id).await?;
    Ok(Json(
        rows.into_iter()
            .map(|r| TaskPlacement {
                placement: r.placement,
                configuration_id: r.configuration_id,
            })
            .collect(),
    ))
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

/// Start a crowd session: the server assigns one of the task's world configurations at random.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/sessions", tag = "crowd", params(("id" = i64, Path)),
    responses((status = 201, body = StartedSession), (status = "4XX", body = super::error::Problem)))]
pub async fn start_session(
    State(st): State<AppState>,
    ClientAddr(client): ClientAddr,
    Path(id): Path<i64>,
) -> ApiResult<(StatusCode, Json<StartedSession>)> {
    if !st.session_limiter.check(&format!("start:{client}")) {
        return Err(ApiError::too_many(
            "too many sessions started from this address; retry later",
        ));
    }
    let task = st.store.get_task(id).await?;
    let world = st.store.get_world(task.world_id).await?;
    if world.configurations.is_empty() {
        return Err(ApiError::conflict("the task's world has no configurations"));
    }
    let pick = rand::random_range(0..world.configurations.len());
    let configuration = st
        .store
        .get_configuration(world.configurations[pick].id)
        .await?;
    let token = new_token();
    let session = st
        .store
        .create_session(task.id, configuration.id, &hash_token(&token))
        .await?;
    let items = task.items.clone();
    Ok((
        StatusCode::CREATED,
        Json(StartedSession {
            session,
            token,
            task,
            configuration,
            items,
        }),
    ))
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

async fn session_for(st: &AppState, headers: &HeaderMap, id: i64) -> ApiResult<SessionRecord> {
    let s = st.store.get_session(id).await?;
    if s.source != "crowd" {
        return Err(ApiError::not_found(format!("session {id} does not exist")));
    }
    require_token(headers, &s.token_hash, "session")?;
    Ok(s)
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

/// Read a crowd session (needs the session token).
#[utoipa::path(get, path = "/api/v1/sessions/{id}", tag = "crowd", params(("id" = i64, Path)),
    security(("session" = [])),
    responses((status = 200, body = SessionView), (status = "4XX", body = super::error::Problem)))]
pub async fn get_session(
    State(st): State<AppState>,
    headers: HeaderMap,
    Path(id): Path<i64>,
) -> ApiResult<Json<SessionView>> {
    let session = session_for(&st, &headers, id).await?;
    let task = st.store.get_task(session.task_id).await?;
    let configuration = st.store.get_configuration(session.configuration_id).await?;
    let placements = st.store.session_placements(id).await?;
    let next_seq = placements.iter().map(|p| p.seq + 1).max().unwrap_or(0);
    let remaining = remaining(&task, &placements);
    Ok(Json(SessionView {
        session,
        task,
        configuration,
        placements,
        remaining,
        next_seq,
    }))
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

/// Checks a placement against the task and the configuration: known item, known surface,
/// finite pose on the surface footprint.
fn check_placement(
    field: &str,
    p: &PlacementInput,
    task: &TaskRecord,
    layout: &Layout,
) -> ApiResult<i64> {
    let Some(it) = task.items.iter().find(|i| i.item == p.item) else {
        return Err(ApiError::invalid(
            format!("{field}item"),
            format!("{:?} is not an item of this task", p.item),
        ));
    };
    if !(0..10_000).contains(&p.seq) {
        return Err(ApiError::invalid(
            format!("{field}seq"),
            "must be between 0 and 9999",
        ));
    }
    finite_pose(&format!("{field}pose"), &p.pose)?;
    let Some((_, surface)) = layout.surface(&p.surface) else {
        return Err(ApiError::invalid(
            format!("{field}surface"),
            format!("{:?} is not a surface of this configuration", p.surface),
        ));
    };
    if !surface.footprint.contains(p.pose.x, p.pose.y) {
        return Err(ApiError::invalid(
            format!("{field}pose"),
            format!(
                "({}, {}) is off the {:?} footprint ({} × {} m, centred on the surface frame)",
                p.pose.x, p.pose.y, p.surface, surface.footprint.width, surface.footprint.depth
            ),
        ));
    }
    Ok(it.count as i64)
}

/// Store a placement (needs the session token). Idempotent on (session, seq).
#[utoipa::path(post, path = "/api/v1/sessions/{id}/placements", tag = "crowd", params(("id" = i64, Path)),
    request_body = PlacementInput, security(("session" = [])),
    responses((status = 201, body = PlacementRecord, description = "stored"),
        (status = 200, body = PlacementRecord, description = "a retry: the placement stored before"),
        (status = "4XX", body = super::error::Problem)))]
pub async fn post_placement(
    State(st): State<AppState>,
    ClientAddr(client): ClientAddr,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(p): ApiJson<PlacementInput>,
) -> ApiResult<(StatusCode, Json<PlacementRecord>)> {
    let session = session_for(&st, &headers, id).await?;
    if !st.placement_limiter.check(&format!("s:{id}"))
        || !st.placement_limiter.check(&format!("c:{client}"))
    {
        return Err(ApiError::too_many(
            "too many placements; slow down and retry",
        ));
    }
    let task = st.store.get_task(session.task_id).await?;
    let cfg = st.store.get_configuration(session.configuration_id).await?;
    let max = check_placement("", &p, &task, &cfg.layout)?;
    let np = NewPlacement {
        item: p.item,
        surface: p.surface,
        pose: p.pose,
        seq: p.seq,
    };
    let (rec, created) = st.store.insert_placement(id, &np, max).await?;
    if created {
        st.placements_arrived(task.id).await;
    }
    Ok((
        if created {
            StatusCode::CREATED
        } else {
            StatusCode::OK
        },
        Json(rec),
    ))
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Completion {
    pub session_id: i64,
    /// Code the crowd worker reports to be paid.
    pub completion_code: String,
    pub completed_at: i64,
}

/// Complete a session once every item is placed (needs the session token).
#[utoipa::path(post, path = "/api/v1/sessions/{id}/complete", tag = "crowd", params(("id" = i64, Path)),
    security(("session" = [])),
    responses((status = 200, body = Completion), (status = "4XX", body = super::error::Problem)))]
pub async fn complete_session(
    State(st): State<AppState>,
    headers: HeaderMap,
    Path(id): Path<i64>,
) -> ApiResult<Json<Completion>> {
    let session = session_for(&st, &headers, id).await?;
    let task = st.store.get_task(session.task_id).await?;
    let placements = st.store.session_placements(id).await?;
    let left = remaining(&task, &placements);
    if !left.is_empty() {
        let list: Vec<String> = left
            .iter()
            .map(|i| format!("{} × {}", i.count, i.item))
            .collect();
        return Err(ApiError::conflict(format!(
            "items are still to place: {}",
            list.join(", ")
        )));
    }
    let code = format!("SPAT-{}", &new_token()[..10].to_uppercase());
    let s = st.store.complete_session(id, &code).await?;
    Ok(Json(Completion {
        session_id: id,
        completion_code: s.completion_code.unwrap_or(code),
        completed_at: s.completed_at.unwrap_or_default(),
    }))
}

/// One demonstration to import: a configuration of the task's world and its placements.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ImportSessionInput {
    /// The researcher's own id for the demonstration; unique per task.
    #[serde(default)]
    pub external_id: Option<String>,
    pub configuration_id: i64,
    pub placements: Vec<PlacementInput>,
}

/// Bulk import of demonstrations (admin): a JSON array of sessions, or NDJSON with one
/// session per line. All are validated and stored in one transaction, or none is.
/// An `Idempotency-Key` header makes a retry return the first outcome.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/import", tag = "tasks", params(("id" = i64, Path),
        ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body(content = Vec<ImportSessionInput>, content_type = "application/json", description = "a JSON array of sessions, or NDJSON (Content-Type: application/x-ndjson) with one session per line"),
    security(("admin" = [])),
    responses((status = 201, body = ImportOutcome), (status = 200, body = ImportOutcome, description = "replayed"),
        (status = "4XX", body = super::error::Problem)))]
pub async fn import(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<i64>,
    req: Request,
) -> ApiResult<(StatusCode, Json<ImportOutcome>)> {
    let key = idempotency_key(req.headers())?;
    let ndjson = req
        .headers()
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| {
            v.starts_with("application/x-ndjson") || v.starts_with("application/ndjson")
        });
    let body = read_body(req, &()).await?;
    let sessions: Vec<ImportSessionInput> = if ndjson {
        let text = std::str::from_utf8(&body)
            .map_err(|_| ApiError::bad_request("the body is not UTF-8"))?;
        let mut out = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            out.push(parse_json(line.as_bytes()).map_err(|e| {
                let f = e.field.clone().unwrap_or_default();
                ApiError {
                    detail: format!("line {}: {}", n + 1, e.detail),
                    field: Some(format!("[{n}]{f}")),
                    ..e
                }
            })?);
        }
        out
    } else {
        parse_json(&body)?
    };
    if sessions.is_empty() {
        return Err(ApiError::invalid("", "the import holds no sessions"));
    }
    let task = st.store.get_task(id).await?;
    let world_configs: BTreeMap<i64, Layout> = st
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
            return Err(ApiError::invalid(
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
                return Err(ApiError::invalid(
                    format!("[{si}].external_id"),
                    "repeats within the import",
                ));
            }
        }
        if s.placements.is_empty() {
            return Err(ApiError::invalid(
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
                return Err(ApiError::invalid(
                    format!("{field}seq"),
                    "repeats within the session",
                ));
            }
            let c = counts.entry(p.item.clone()).or_default();
            *c += 1;
            if *c > max {
                return Err(ApiError::invalid(
                    format!("{field}item"),
                    format!("more than {max} of {:?}", p.item),
                ));
            }
            placements.push(NewPlacement {
                item: p.item,
                surface: p.surface,
                pose: p.pose,
                seq: p.seq,
            });
        }
        out.push(ImportSession {
            configuration_id: s.configuration_id,
            external_id: s.external_id,
            placements,
        });
    }
    let outcome = st.store.import(id, &out, key.as_deref()).await?;
    if !outcome.replayed {
        st.placements_arrived(id).await;
    }
    Ok((
        if outcome.replayed {
            StatusCode::OK
        } else {
            StatusCode::CREATED
        },
        Json(outcome),
    ))
}
