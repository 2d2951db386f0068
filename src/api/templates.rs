//! Serving learned templates: training jobs, versioned templates with ETags, the Eq. 5.1
//! placement query, execution plans (Alg. 3/4) and pinned hypotheses.

use super::error::{ApiError, ApiJson, ApiResult, finite, finite_pose};
use super::support::{PageQuery, Paged};
use super::{Admin, AppState};
use crate::store::{JobRecord, Pin, now_ms};
use axum::Json;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post, put};
use serde::{Deserialize, Serialize};
use spat_core::geometry::Pose;
use spat_core::learn::{
    FailedDataset, Hypothesis, Model, Plan, PlanOptions, RefKind, Reference, TrainedTemplate,
    World, sample_poses,
};
use spat_core::model::Layout;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use utoipa::{IntoParams, OpenApi, ToSchema};

/// Parsed template versions, keyed by (task, version); versions are immutable.
#[derive(Default)]
pub struct TemplateCache {
    map: Mutex<HashMap<(i64, i64), Arc<Loaded>>>,
}

/// A rendered body with its ETag, and the pins it showed.
type Rendered = (Vec<Pin>, Arc<(String, String)>);

/// A stored version, parsed, with its default rendering cached.
pub struct Loaded {
    /// The `GET …/template` body without overrides and its ETag, for the pins it showed.
    rendered: Mutex<Option<Rendered>>,
    pub version: i64,
    pub etag: String,
    pub watermark: i64,
    pub placements: i64,
    pub code_version: String,
    pub trained_at: i64,
    pub duration_ms: i64,
    pub template: TrainedTemplate,
}

/// The version a request names (or the newest), parsed once and cached.
async fn load(st: &AppState, task_id: i64, version: Option<i64>) -> ApiResult<Arc<Loaded>> {
    // A task that does not exist has no versions either: the first query answers both.
    let v = match version {
        Some(v) if v < 1 => return Err(ApiError::invalid("version", "must be 1 or more")),
        Some(v) => v,
        None => match st.store.template_head(task_id).await? {
            Some(v) => v,
            None => {
                st.store.get_task(task_id).await?;
                return Err(ApiError::not_found(format!(
                    "task {task_id} has no trained template yet (it trains when placements arrive, or POST …/train)"
                )));
            }
        },
    };
    if let Some(hit) = st
        .templates
        .map
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .get(&(task_id, v))
    {
        return Ok(hit.clone());
    }
    let rec = st
        .store
        .get_template(task_id, Some(v))
        .await?
        .ok_or_else(|| {
            ApiError::not_found(format!("task {task_id} has no template version {v}"))
        })?;
    let template: TrainedTemplate = serde_json::from_str(&rec.template)
        .map_err(|e| ApiError::internal(format!("template version {v} could not be read: {e}")))?;
    let loaded = Arc::new(Loaded {
        rendered: Mutex::new(None),
        version: rec.version,
        etag: rec.etag,
        watermark: rec.watermark,
        placements: rec.placements,
        code_version: rec.code_version,
        trained_at: rec.trained_at,
        duration_ms: rec.duration_ms,
        template,
    });
    st.templates
        .map
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .insert((task_id, v), loaded.clone());
    Ok(loaded)
}

/// α and δ overrides (SPEC §5): recompute Φ and validity from the stored models.
#[derive(Debug, Deserialize, IntoParams, Default)]
#[into_params(parameter_in = Query)]
pub struct Weights {
    /// Weight of π in Φ = α·π/δ + (1 − α)·ψ, in [0, 1] (default: the template's, 0.5).
    pub alpha: Option<f64>,
    /// Validity threshold on π, > 0 (default: the template's, 1.1).
    pub delta: Option<f64>,
}

fn weigh(t: &TrainedTemplate, w: &Weights) -> ApiResult<Option<TrainedTemplate>> {
    if w.alpha.is_none() && w.delta.is_none() {
        return Ok(None);
    }
    let alpha = finite("alpha", w.alpha.unwrap_or(t.params.alpha))?;
    let delta = finite("delta", w.delta.unwrap_or(t.params.delta))?;
    if !(0.0..=1.0).contains(&alpha) {
        return Err(ApiError::invalid("alpha", "must be between 0 and 1"));
    }
    if delta <= 0.0 {
        return Err(ApiError::invalid("delta", "must be greater than 0"));
    }
    t.reweighted(alpha, delta)
        .map(Some)
        .map_err(|e| ApiError::invalid("alpha", e.to_string()))
}

/// A pruned dataset, without its points.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PrunedDataset {
    pub key: String,
    pub item: String,
    pub reference: Reference,
    pub n: usize,
    pub reason: Option<String>,
}

/// A template version: every model (SPEC §4) sorted by Φ then π, both plans, the pins.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TemplateView {
    pub task_id: i64,
    pub version: i64,
    /// Largest placement id the training saw.
    pub watermark: i64,
    /// Placements the training saw.
    pub placements: i64,
    pub code_version: String,
    pub trained_at: i64,
    pub duration_ms: i64,
    pub params: spat_core::learn::LearnParams,
    pub items: Vec<String>,
    /// With `valid=true`, only the valid hypotheses, best first.
    pub models: Vec<Model>,
    pub plans: spat_core::learn::Plans,
    pub pruned: Vec<PrunedDataset>,
    pub failed: Vec<FailedDataset>,
    pub pins: Vec<Pin>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct TemplateQuery {
    /// A stored version (default: the newest).
    pub version: Option<i64>,
    /// Only valid models (π ≤ δ): every hypothesis, best first.
    pub valid: Option<bool>,
    pub alpha: Option<f64>,
    pub delta: Option<f64>,
}

/// The newest template of a task (or `?version=N`), with `ETag`; honours `If-None-Match`.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template", tag = "templates",
    params(("id" = i64, Path), TemplateQuery),
    responses((status = 200, body = TemplateView), (status = 304, description = "not modified"),
        (status = "4XX", body = super::error::Problem)))]
pub async fn get_template(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<TemplateQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    let l = load(&st, id, q.version).await?;
    let pins = st.store.list_pins(id).await?;
    if q.alpha.is_none() && q.delta.is_none() && q.valid != Some(true) {
        let cached = l.rendered.lock().unwrap_or_else(|p| p.into_inner()).clone();
        let rendered = match cached {
            Some((p, r)) if p == pins => r,
            _ => {
                let r = Arc::new(render(&template_view(
                    id,
                    &l,
                    &l.template,
                    false,
                    pins.clone(),
                ))?);
                *l.rendered.lock().unwrap_or_else(|p| p.into_inner()) = Some((pins, r.clone()));
                r
            }
        };
        return Ok(json_with_etag(&rendered.0, &rendered.1, &headers));
    }
    let reweighed = weigh(
        &l.template,
        &Weights {
            alpha: q.alpha,
            delta: q.delta,
        },
    )?;
    let t = reweighed.as_ref().unwrap_or(&l.template);
    let (json, etag) = render(&template_view(id, &l, t, q.valid == Some(true), pins))?;
    Ok(json_with_etag(&json, &etag, &headers))
}

fn template_view(
    id: i64,
    l: &Loaded,
    t: &TrainedTemplate,
    valid_only: bool,
    pins: Vec<Pin>,
) -> TemplateView {
    let mut models = t.models.clone();
    if valid_only {
        models.retain(|m| m.valid);
        models.sort_by(|a, b| a.pi.total_cmp(&b.pi).then_with(|| a.key.cmp(&b.key)));
    }
    TemplateView {
        task_id: id,
        version: l.version,
        watermark: l.watermark,
        placements: l.placements,
        code_version: l.code_version.clone(),
        trained_at: l.trained_at,
        duration_ms: l.duration_ms,
        params: t.params.clone(),
        items: t.items.clone(),
        models,
        plans: t.plans.clone(),
        pruned: t
            .pruned
            .iter()
            .map(|d| PrunedDataset {
                key: d.key.clone(),
                item: d.item.clone(),
                reference: d.reference.clone(),
                n: d.points.len(),
                reason: d.reason.clone(),
            })
            .collect(),
        failed: t.failed.clone(),
        pins,
    }
}

/// The JSON body and its ETag (a hash of the body: equal content, equal tag).
fn render(body: &impl Serialize) -> ApiResult<(String, String)> {
    let json = serde_json::to_string(body).map_err(|e| ApiError::internal(e.to_string()))?;
    let etag = crate::jobs::etag_of(&json);
    Ok((json, etag))
}

fn json_with_etag(json: &str, etag: &str, headers: &HeaderMap) -> Response {
    let matches = headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.split(',').any(|t| t.trim() == etag || t.trim() == "*"));
    let mut res = if matches {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        (
            [(header::CONTENT_TYPE, "application/json")],
            json.to_string(),
        )
            .into_response()
    };
    if let Ok(v) = HeaderValue::from_str(etag) {
        res.headers_mut().insert(header::ETAG, v);
    }
    res
}

/// One stored version.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct VersionSummary {
    pub version: i64,
    pub etag: String,
    pub watermark: i64,
    pub placements: i64,
    pub trained_at: i64,
}

/// Every template version of a task, newest first.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/versions", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<VersionSummary>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_versions(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<VersionSummary>>> {
    st.store.get_task(id).await?;
    let rows = st.store.list_template_versions(id).await?;
    Ok(Json(
        rows.into_iter()
            .map(|v| VersionSummary {
                version: v.version,
                etag: v.etag,
                watermark: v.watermark,
                placements: v.placements,
                trained_at: v.trained_at,
            })
            .collect(),
    ))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct VersionQuery {
    pub version: Option<i64>,
}

/// The datasets of Alg. 2 behind a version, for plotting: points (x, y, θ in the reference
/// frame), before flags, hard cluster labels, the components of the fit, and the pruned
/// datasets.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/datasets", tag = "templates",
    params(("id" = i64, Path), VersionQuery),
    responses((status = 200, description = "`{datasets: [FittedDataset], pruned: [Dataset]}`", body = Object),
        (status = "4XX", body = super::error::Problem)))]
pub async fn get_datasets(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<VersionQuery>,
    headers: HeaderMap,
) -> ApiResult<Response> {
    let l = load(&st, id, q.version).await?;
    let doc = st
        .store
        .template_datasets(id, l.version)
        .await?
        .ok_or_else(|| ApiError::not_found("no datasets for this version"))?;
    let etag = format!("\"{}-d\"", l.etag.trim_matches('"'));
    if headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        == Some(etag.as_str())
    {
        return Ok(StatusCode::NOT_MODIFIED.into_response());
    }
    let mut res = ([(header::CONTENT_TYPE, "application/json")], doc).into_response();
    if let Ok(v) = HeaderValue::from_str(&etag) {
        res.headers_mut().insert(header::ETAG, v);
    }
    Ok(res)
}

/// Force a retrain now (admin). A pending retrain of the task is brought forward.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/train", tag = "templates", params(("id" = i64, Path)),
    security(("admin" = [])),
    responses((status = 202, body = JobRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn train(
    State(st): State<AppState>,
    _: Admin,
    Path(id): Path<i64>,
) -> ApiResult<(StatusCode, Json<JobRecord>)> {
    st.store.get_task(id).await?;
    let job = st
        .store
        .enqueue_job(crate::jobs::RETRAIN, id, now_ms(), 5, true, 0)
        .await?;
    let job = if job.run_at > now_ms() {
        st.store.bring_forward(job.id, now_ms()).await?
    } else {
        job
    };
    Ok((StatusCode::ACCEPTED, Json(job)))
}

/// A job: state, attempts, lease, progress, outcome.
#[utoipa::path(get, path = "/api/v1/jobs/{id}", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = JobRecord), (status = "4XX", body = super::error::Problem)))]
pub async fn get_job(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<JobRecord>> {
    Ok(Json(st.store.get_job(id).await?))
}

/// Jobs of a task, newest first.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/jobs", tag = "templates", params(("id" = i64, Path), PageQuery),
    responses((status = 200, body = Paged<JobRecord>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_jobs(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<PageQuery>,
) -> ApiResult<Json<Paged<JobRecord>>> {
    let page = q.page()?;
    st.store.get_task(id).await?;
    let (items, total) = st.store.list_jobs(id, page).await?;
    Ok(Json(Paged::new(items, total, page)))
}

/// The world a robot asks about: a stored configuration, or its own layout, plus the
/// world-frame poses of items already placed.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldInput {
    /// A configuration of the task's world.
    #[serde(default)]
    pub configuration_id: Option<i64>,
    /// The robot's own rooms, surfaces and POIs (instead of a configuration).
    #[serde(default)]
    pub layout: Option<Layout>,
    /// World-frame poses of items present, by item type.
    #[serde(default)]
    pub items: BTreeMap<String, Vec<Pose>>,
}

async fn world_layout(st: &AppState, task_id: i64, w: &WorldInput) -> ApiResult<Option<Layout>> {
    for (item, poses) in &w.items {
        for (i, p) in poses.iter().enumerate() {
            finite_pose(&format!("items.{item}[{i}]"), p)?;
        }
    }
    match (&w.configuration_id, &w.layout) {
        (Some(_), Some(_)) => Err(ApiError::invalid(
            "layout",
            "give a configuration_id or a layout, not both",
        )),
        (Some(c), None) => {
            let task = st.store.get_task(task_id).await?;
            let cfg = st.store.get_configuration(*c).await.map_err(|_| {
                ApiError::invalid(
                    "configuration_id",
                    format!("configuration {c} does not exist"),
                )
            })?;
            if cfg.world_id != task.world_id {
                return Err(ApiError::invalid(
                    "configuration_id",
                    "is not a configuration of the task's world",
                ));
            }
            Ok(Some(cfg.layout))
        }
        (None, Some(l)) => {
            super::worlds::validate_layout("layout", l)?;
            Ok(Some(l.clone()))
        }
        (None, None) => Ok(None),
    }
}

/// Eq. 5.1: where to put `item` given what is present.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaceRequest {
    pub item: String,
    /// References present (surfaces, POI types, item types). Default: everything in the
    /// world given below, or every reference when no world is given.
    #[serde(default)]
    pub present: Option<Vec<Reference>>,
    #[serde(flatten)]
    pub world: WorldInput,
    /// Poses to sample from the chosen Gaussian (0–1000), for a collision-free spot.
    #[serde(default)]
    pub samples: usize,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub version: Option<i64>,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub delta: Option<f64>,
}

/// The answer: the best valid model (or the pinned one), its pose in the reference and
/// world frames, its Gaussian, samples, and the other valid hypotheses.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlaceResponse {
    pub task_id: i64,
    pub version: i64,
    pub hypothesis: Hypothesis,
    /// True when the task's pin for this item chose the model.
    pub pinned: bool,
    /// Samples in the reference frame.
    pub samples: Vec<Pose>,
    /// The same samples in the world frame of the first reference instance.
    pub samples_in_world: Vec<Pose>,
    /// Every other valid hypothesis whose reference is present, best first.
    pub alternatives: Vec<Model>,
}

/// Where should the robot put this item? (Eq. 5.1)
#[utoipa::path(post, path = "/api/v1/tasks/{id}/place", tag = "templates", params(("id" = i64, Path)),
    request_body = PlaceRequest,
    responses((status = 200, body = PlaceResponse), (status = "4XX", body = super::error::Problem)))]
pub async fn place(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    ApiJson(r): ApiJson<PlaceRequest>,
) -> ApiResult<Json<PlaceResponse>> {
    if r.samples > 1000 {
        return Err(ApiError::invalid("samples", "must be at most 1000"));
    }
    let l = load(&st, id, r.version).await?;
    let reweighed = weigh(
        &l.template,
        &Weights {
            alpha: r.alpha,
            delta: r.delta,
        },
    )?;
    let t = reweighed.as_ref().unwrap_or(&l.template);
    if !t.items.contains(&r.item) {
        return Err(ApiError::invalid(
            "item",
            format!("{:?} is not an item of this template", r.item),
        ));
    }
    let layout = world_layout(&st, id, &r.world).await?;
    let world = layout.as_ref().map(|layout| World {
        layout,
        items: &r.world.items,
    });
    let present: std::collections::BTreeSet<Reference> = match (&r.present, &world) {
        (Some(p), _) => p.iter().cloned().collect(),
        (None, Some(w)) => w.present(),
        (None, None) => t.models.iter().map(|m| m.reference.clone()).collect(),
    };
    let pins = st.store.list_pins(id).await?;
    let pinned_model = pins
        .iter()
        .find(|p| p.item == r.item)
        .and_then(pin_reference)
        .filter(|rf| present.contains(rf))
        .and_then(|rf| t.model(&r.item, &rf));
    let model = match pinned_model {
        Some(m) => m.clone(),
        None => t.query(&r.item, &present).map(|h| h.model).ok_or_else(|| {
            ApiError::invalid(
                "item",
                format!(
                    "no valid model of {:?} has its reference present (δ = {})",
                    r.item, t.params.delta
                ),
            )
        })?,
    };
    let frames = world
        .as_ref()
        .map(|w| frames_by_preference(t, w, &r.item, &model.reference))
        .unwrap_or_default();
    let hypothesis = Hypothesis {
        pose_in_reference: model.mean,
        world: frames
            .iter()
            .map(|(reference_instance, frame)| spat_core::learn::WorldPose {
                reference_instance: reference_instance.clone(),
                frame: *frame,
                pose: frame.compose(&model.mean),
            })
            .collect(),
        model: model.clone(),
    };
    let samples = sample_poses(&model, r.samples, r.seed);
    let samples_in_world = frames
        .first()
        .map(|(_, f)| samples.iter().map(|s| f.compose(s)).collect())
        .unwrap_or_default();
    let alternatives = t
        .hypotheses(&r.item, Some(&present))
        .into_iter()
        .filter(|m| m.key != model.key)
        .cloned()
        .collect();
    Ok(Json(PlaceResponse {
        task_id: id,
        version: l.version,
        pinned: pinned_model.is_some(),
        hypothesis,
        samples,
        samples_in_world,
        alternatives,
    }))
}

fn pin_reference(p: &Pin) -> Option<Reference> {
    let kind = match p.reference_kind.as_str() {
        "surface" => RefKind::Surface,
        "poi" => RefKind::Poi,
        "item" => RefKind::Item,
        _ => return None,
    };
    Some(Reference {
        kind,
        name: p.reference_name.clone(),
    })
}

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, ToSchema, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Alg. 4: cheapest total Φ over the subset graph.
    #[default]
    Optimal,
    /// Alg. 3: by π.
    Greedy,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PlanQuery {
    pub strategy: Option<Strategy>,
    pub alpha: Option<f64>,
    pub delta: Option<f64>,
    pub version: Option<i64>,
    /// Ground the plan's poses in this configuration of the task's world.
    pub configuration_id: Option<i64>,
}

/// A plan step's pose in the world.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct GroundedStep {
    pub item: String,
    pub reference: Reference,
    /// The reference instance used (surface, POI instance, or `item#k`).
    pub reference_instance: Option<String>,
    /// The model's mean in the world frame; None when the reference is not in the world.
    pub pose: Option<Pose>,
}

#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct PlanView {
    pub task_id: i64,
    pub version: i64,
    pub strategy: Strategy,
    pub plan: Plan,
    /// The steps in the world frame, when a configuration or layout was given.
    pub grounded: Option<Vec<GroundedStep>>,
}

/// World frames of every instance of `reference`, the likeliest first: for a POI type
/// (several chairs on several tables), instances on the surface where the crowd put `item`
/// most often (the surface model with the most points) come first.
fn frames_by_preference(
    t: &TrainedTemplate,
    world: &World<'_>,
    item: &str,
    reference: &Reference,
) -> Vec<(String, Pose)> {
    let mut frames = world.frames(reference);
    if reference.kind != RefKind::Poi {
        return frames;
    }
    let favourite = t
        .models
        .iter()
        .filter(|m| m.item == item && m.reference.kind == RefKind::Surface)
        .max_by(|a, b| {
            a.n.cmp(&b.n)
                .then_with(|| b.reference.name.cmp(&a.reference.name))
        })
        .map(|m| m.reference.name.clone());
    if let Some(surface) = favourite
        && let Some((_, s)) = world.layout.surface(&surface)
    {
        let on_it: std::collections::BTreeSet<&str> =
            s.poi.iter().map(|p| p.name.as_str()).collect();
        // Stable: instances on the favourite surface first, document order otherwise.
        frames.sort_by_key(|(name, _)| !on_it.contains(name.as_str()));
    }
    frames
}

fn ground(
    plan: &Plan,
    t: &TrainedTemplate,
    layout: &Layout,
    items: &BTreeMap<String, Vec<Pose>>,
) -> Vec<GroundedStep> {
    let mut placed = items.clone();
    plan.steps
        .iter()
        .map(|s| {
            let world = World {
                layout,
                items: &placed,
            };
            let frame = frames_by_preference(t, &world, &s.item, &s.reference)
                .into_iter()
                .next();
            let mean = t.model(&s.item, &s.reference).map(|m| m.mean);
            let (instance, pose) = match (frame, mean) {
                (Some((name, f)), Some(m)) => (Some(name), Some(f.compose(&m))),
                _ => (None, None),
            };
            if let Some(p) = pose {
                placed.entry(s.item.clone()).or_default().push(p);
            }
            GroundedStep {
                item: s.item.clone(),
                reference: s.reference.clone(),
                reference_instance: instance,
                pose,
            }
        })
        .collect()
}

async fn plan_for(
    st: &AppState,
    id: i64,
    strategy: Strategy,
    weights: Weights,
    version: Option<i64>,
    world: WorldInput,
) -> ApiResult<PlanView> {
    let l = load(st, id, version).await?;
    let reweighed = weigh(&l.template, &weights)?;
    let t = reweighed.as_ref().unwrap_or(&l.template);
    let layout = world_layout(st, id, &world).await?;
    let pins = st
        .store
        .list_pins(id)
        .await?
        .iter()
        .filter_map(|p| pin_reference(p).map(|r| (p.item.clone(), r)))
        .collect();
    let opts = PlanOptions {
        pins,
        present: layout.as_ref().map(|l| {
            World {
                layout: l,
                items: &BTreeMap::new(),
            }
            .present()
            .into_iter()
            .filter(|r| r.kind != RefKind::Item)
            .collect()
        }),
    };
    let plan = match strategy {
        Strategy::Optimal => t.optimal_plan(&opts),
        Strategy::Greedy => t.greedy_plan(&opts),
    }
    .map_err(|e| ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, "no-plan", e.to_string()))?;
    let grounded = layout.as_ref().map(|l| ground(&plan, t, l, &world.items));
    Ok(PlanView {
        task_id: id,
        version: l.version,
        strategy,
        plan,
        grounded,
    })
}

/// The execution order (Alg. 3 greedy or Alg. 4 optimal) with cost and fallback flag.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path), PlanQuery),
    responses((status = 200, body = PlanView), (status = "4XX", body = super::error::Problem)))]
pub async fn get_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<PlanQuery>,
) -> ApiResult<Json<PlanView>> {
    let world = WorldInput {
        configuration_id: q.configuration_id,
        ..WorldInput::default()
    };
    let weights = Weights {
        alpha: q.alpha,
        delta: q.delta,
    };
    Ok(Json(
        plan_for(
            &st,
            id,
            q.strategy.unwrap_or_default(),
            weights,
            q.version,
            world,
        )
        .await?,
    ))
}

/// A plan grounded in the robot's own world.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    #[serde(default)]
    pub strategy: Strategy,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub delta: Option<f64>,
    #[serde(default)]
    pub version: Option<i64>,
    #[serde(flatten)]
    pub world: WorldInput,
}

/// The execution order grounded in a configuration or the robot's own layout.
#[utoipa::path(post, path = "/api/v1/tasks/{id}/plan", tag = "templates", params(("id" = i64, Path)),
    request_body = PlanRequest,
    responses((status = 200, body = PlanView), (status = "4XX", body = super::error::Problem)))]
pub async fn post_plan(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    ApiJson(r): ApiJson<PlanRequest>,
) -> ApiResult<Json<PlanView>> {
    let weights = Weights {
        alpha: r.alpha,
        delta: r.delta,
    };
    Ok(Json(
        plan_for(&st, id, r.strategy, weights, r.version, r.world).await?,
    ))
}

/// A preferred hypothesis for an item (thesis §8.3).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PinInput {
    pub reference: Reference,
}

/// Pin the hypothesis plans and placement answers use for an item (admin).
#[utoipa::path(put, path = "/api/v1/tasks/{id}/pins/{item}", tag = "templates",
    params(("id" = i64, Path), ("item" = String, Path)), request_body = PinInput, security(("admin" = [])),
    responses((status = 200, body = Pin), (status = "4XX", body = super::error::Problem)))]
pub async fn put_pin(
    State(st): State<AppState>,
    _: Admin,
    Path((id, item)): Path<(i64, String)>,
    ApiJson(p): ApiJson<PinInput>,
) -> ApiResult<Json<Pin>> {
    let l = load(&st, id, None).await?;
    if l.template.model(&item, &p.reference).is_none() {
        return Err(ApiError::invalid(
            "reference",
            format!(
                "the template has no model of {item:?} relative to {}",
                p.reference
            ),
        ));
    }
    let kind = match p.reference.kind {
        RefKind::Surface => "surface",
        RefKind::Poi => "poi",
        RefKind::Item => "item",
    };
    let pin = Pin {
        task_id: id,
        item,
        reference_kind: kind.into(),
        reference_name: p.reference.name,
        created_at: now_ms(),
    };
    Ok(Json(st.store.set_pin(&pin).await?))
}

/// Remove a pin (admin).
#[utoipa::path(delete, path = "/api/v1/tasks/{id}/pins/{item}", tag = "templates",
    params(("id" = i64, Path), ("item" = String, Path)), security(("admin" = [])),
    responses((status = 204), (status = "4XX", body = super::error::Problem)))]
pub async fn delete_pin(
    State(st): State<AppState>,
    _: Admin,
    Path((id, item)): Path<(i64, String)>,
) -> ApiResult<StatusCode> {
    st.store.get_task(id).await?;
    st.store.delete_pin(id, &item).await?;
    Ok(StatusCode::NO_CONTENT)
}

/// The pins of a task.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/pins", tag = "templates", params(("id" = i64, Path)),
    responses((status = 200, body = Vec<Pin>), (status = "4XX", body = super::error::Problem)))]
pub async fn list_pins(
    State(st): State<AppState>,
    Path(id): Path<i64>,
) -> ApiResult<Json<Vec<Pin>>> {
    st.store.get_task(id).await?;
    Ok(Json(st.store.list_pins(id).await?))
}

#[derive(OpenApi)]
#[openapi(paths(
    get_template,
    list_versions,
    get_datasets,
    train,
    get_job,
    list_jobs,
    place,
    get_plan,
    post_plan,
    put_pin,
    delete_pin,
    list_pins
))]
pub struct TemplatesApi;

/// Routes of the template endpoints.
pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tasks/{id}/template", get(get_template))
        .route("/api/v1/tasks/{id}/template/versions", get(list_versions))
        .route("/api/v1/tasks/{id}/template/datasets", get(get_datasets))
        .route("/api/v1/tasks/{id}/train", post(train))
        .route("/api/v1/tasks/{id}/jobs", get(list_jobs))
        .route("/api/v1/jobs/{id}", get(get_job))
        .route("/api/v1/tasks/{id}/place", post(place))
        .route("/api/v1/tasks/{id}/plan", get(get_plan).post(post_plan))
        .route("/api/v1/tasks/{id}/pins", get(list_pins))
        .route(
            "/api/v1/tasks/{id}/pins/{item}",
            put(put_pin).delete(delete_pin),
        )
}
