//! Object search over the API: suggestions, persistence models and curves, robot moves
//! (thesis Ch. 7).

use super::AppState;
use super::environments::check_time;
use super::error::{ApiError, ApiJson, ApiResult, Problem};
use super::persistence::{self, EnvStats, MoveSlot, decode_pairs};
use super::support::{idempotency_key, require_token};
use crate::store::{EnvironmentRecord, SnapshotRecord, now_ms};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::{Deserialize, Serialize};
use spat_core::search::{
    Curve, GapStats, PairState, QueryContext, Removal, Strategy, Suggestion, SurfaceClock,
    default_window, millis_from_f64, persistence_curve, suggest,
};
use utoipa::{IntoParams, OpenApi, ToSchema};

#[derive(OpenApi)]
#[openapi(paths(search, models, curve, post_move))]
pub struct SearchApi;

/// Routes of the search endpoints.
pub fn routes() -> Router<AppState> {
    Router::new()
        .route("/api/v1/environments/{id}/search", get(search))
        .route("/api/v1/environments/{id}/models", get(models))
        .route("/api/v1/environments/{id}/curve", get(curve))
        .route("/api/v1/environments/{id}/moves", post(post_move))
}

/// A client time: a finite number of epoch milliseconds between 1970 and 2500.
fn parse_time(field: &str, v: Option<&str>) -> ApiResult<Option<i64>> {
    let Some(v) = v else { return Ok(None) };
    let x: f64 = v
        .trim()
        .parse()
        .map_err(|_| ApiError::invalid(field, "must be a number of epoch milliseconds"))?;
    let t = millis_from_f64(x).map_err(|e| ApiError::invalid(field, e.to_string()))?;
    check_time(field, t).map(Some)
}

fn known_item(env: &EnvironmentRecord, field: &str, item: Option<&str>) -> ApiResult<String> {
    let item = item.ok_or_else(|| ApiError::invalid(field, "is required"))?;
    if !env.items.iter().any(|i| i == item) {
        return Err(ApiError::invalid(
            field,
            format!("{item:?} is not an item of this environment"),
        ));
    }
    Ok(item.to_string())
}

fn known_surface(env: &EnvironmentRecord, field: &str, surface: Option<&str>) -> ApiResult<String> {
    let surface = surface.ok_or_else(|| ApiError::invalid(field, "is required"))?;
    if !env.surfaces.iter().any(|s| s == surface) {
        return Err(ApiError::invalid(
            field,
            format!("{surface:?} is not a surface of this environment"),
        ));
    }
    Ok(surface.to_string())
}

/// The stored model state of an environment: statistics and every pair state (of `item`
/// only, if given).
async fn load_models(
    st: &AppState,
    id: i64,
    item: Option<&str>,
) -> ApiResult<(EnvStats, Vec<PairState>)> {
    let state = match item {
        Some(item) => st.store.item_persistence_state(id, item).await?,
        None => st.store.persistence_state(id).await?,
    };
    let stats = EnvStats::parse(&state.stats).map_err(ApiError::internal)?;
    let pairs = decode_pairs(&state.pairs).map_err(ApiError::internal)?;
    Ok((stats, pairs))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SearchQuery {
    /// The item to look for (one of the environment's items).
    pub item: Option<String>,
    /// Query time, epoch milliseconds (default: now).
    pub at: Option<String>,
    /// `tpm` (default), `last_seen`, `most_frequent`, `random`, `tp_random` or `context`.
    pub strategy: Option<String>,
    /// Seed of `random` and `tp_random` (default: the environment's seed).
    pub seed: Option<String>,
}

/// Where to look for an item: every surface ranked by the chosen strategy (thesis Eq. 7.3
/// for `tpm`), with P, μ (ms, `null` = ∞ or no model), t_{i,s} and the observation count;
/// `suggestion` is the argmax.
#[utoipa::path(get, path = "/api/v1/environments/{id}/search", tag = "search",
    params(("id" = i64, Path), SearchQuery),
    responses((status = 200, body = Suggestion), (status = "4XX", body = Problem)))]
pub async fn search(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<SearchQuery>,
) -> ApiResult<Json<Suggestion>> {
    let env = st.store.get_environment(id).await?;
    let item = known_item(&env, "item", q.item.as_deref())?;
    let at = parse_time("at", q.at.as_deref())?.unwrap_or_else(now_ms);
    let strategy: Strategy = match q.strategy.as_deref() {
        None => Strategy::Tpm,
        Some(s) => s.parse().map_err(|e: spat_core::search::SearchError| {
            ApiError::invalid("strategy", e.to_string())
        })?,
    };
    let seed = match q.seed.as_deref() {
        None => env.seed as u64,
        Some(s) => s
            .trim()
            .parse::<u64>()
            .map_err(|_| ApiError::invalid("seed", "must be an unsigned 64-bit integer"))?,
    };
    let (stats, pairs) = load_models(&st, id, Some(&item)).await?;
    let clocks = stats.clocks_of(&env.surfaces);
    let ctx = QueryContext {
        strategy,
        seed,
        gaps: &stats.gaps,
        clocks: &clocks,
    };
    let s = suggest(
        &item,
        at,
        &env.surfaces,
        pairs.iter().filter(|p| p.item == item),
        &ctx,
    )
    .map_err(|e| ApiError::internal(format!("stored models are inconsistent: {e}")))?;
    Ok(Json(s))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ModelsQuery {
    /// Only the pairs of this item.
    pub item: Option<String>,
}

/// The persistence models of an environment.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ModelsView {
    pub environment_id: i64,
    /// Seed of the removal-time draws.
    pub seed: i64,
    /// TP Random's gap statistics.
    pub gaps: GapStats,
    /// One clock per surface, in the environment's order.
    pub clocks: Vec<SurfaceClock>,
    /// Every (item, surface) model, by item then surface.
    pub pairs: Vec<PairState>,
}

/// Pair models (first/last seen, presence, μ and its history) of an environment.
#[utoipa::path(get, path = "/api/v1/environments/{id}/models", tag = "search",
    params(("id" = i64, Path), ModelsQuery),
    responses((status = 200, body = ModelsView), (status = "4XX", body = Problem)))]
pub async fn models(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<ModelsQuery>,
) -> ApiResult<Json<ModelsView>> {
    let env = st.store.get_environment(id).await?;
    let item = match q.item.as_deref() {
        Some(i) => Some(known_item(&env, "item", Some(i))?),
        None => None,
    };
    let (stats, pairs) = load_models(&st, id, item.as_deref()).await?;
    Ok(Json(ModelsView {
        environment_id: id,
        seed: env.seed,
        gaps: stats.gaps.clone(),
        clocks: stats.clocks_of(&env.surfaces),
        pairs,
    }))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct CurveQuery {
    pub item: Option<String>,
    pub surface: Option<String>,
    /// Window start, epoch ms (default: the last sighting).
    pub from: Option<String>,
    /// Window end, epoch ms (default: 5 μ after the last sighting; 1 day if μ = ∞).
    pub to: Option<String>,
    /// Number of points, 2–10000 (default 100).
    pub points: Option<String>,
}

/// The persistence curve P(t) = exp(−(t − t_{i,s})/μ) of one pair over a window, as chart
/// points (thesis Fig. 7.1).
#[utoipa::path(get, path = "/api/v1/environments/{id}/curve", tag = "search",
    params(("id" = i64, Path), CurveQuery),
    responses((status = 200, body = Curve), (status = 404, body = Problem, description = "the item was never seen on the surface"),
        (status = "4XX", body = Problem)))]
pub async fn curve(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    Query(q): Query<CurveQuery>,
) -> ApiResult<Json<Curve>> {
    let env = st.store.get_environment(id).await?;
    let item = known_item(&env, "item", q.item.as_deref())?;
    let surface = known_surface(&env, "surface", q.surface.as_deref())?;
    let from = parse_time("from", q.from.as_deref())?;
    let to = parse_time("to", q.to.as_deref())?;
    let points = match q.points.as_deref() {
        None => 100,
        Some(p) => p
            .trim()
            .parse::<usize>()
            .map_err(|_| ApiError::invalid("points", "must be a whole number"))?,
    };
    let (_, pairs) = load_models(&st, id, Some(&item)).await?;
    let pair = pairs
        .iter()
        .find(|p| p.item == item && p.surface == surface)
        .ok_or_else(|| ApiError::not_found(format!("{item:?} has not been seen on {surface:?}")))?;
    let (d_from, d_to) = default_window(pair);
    let from = from.unwrap_or(d_from);
    let to = to.unwrap_or_else(|| {
        if from < d_to {
            d_to
        } else {
            from + (d_to - d_from)
        }
    });
    let field = if (2..=spat_core::search::query::MAX_CURVE_POINTS).contains(&points) {
        "to"
    } else {
        "points"
    };
    let c = persistence_curve(pair, from, to, points)
        .map_err(|e| ApiError::invalid(field, e.to_string()))?;
    Ok(Json(c))
}

/// The robot moved an item itself.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MoveInput {
    pub item: String,
    /// The surface it took the item from.
    pub from: String,
    /// The surface it put the item on.
    pub to: String,
    /// When, epoch milliseconds (default: now).
    #[serde(default)]
    pub at: Option<i64>,
}

/// What a robot move did.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct MoveResult {
    /// The stored record: kind `robot_move`, `surface` = from, `items` = [item, to].
    pub snapshot: SnapshotRecord,
    /// False when the move was older than the newest observation or move of `from` or
    /// `to`: stored and flagged `out_of_order`, models unchanged.
    pub applied: bool,
    /// The exact removal folded into μ of (item, from); `null` when the item was not
    /// marked present there, when not applied, or on a replayed request.
    pub removal: Option<Removal>,
    /// The states of (item, from) and (item, to) now stored.
    pub pairs: Vec<PairState>,
}

/// Report that the robot moved an item itself (robot token): the removal time is known, so
/// μ of (item, from) is updated with the exact duration (no sampling) and the item is
/// marked present on `to`. Stored as a replayable snapshot record of kind `robot_move`.
#[utoipa::path(post, path = "/api/v1/environments/{id}/moves", tag = "search",
    params(("id" = i64, Path), ("Idempotency-Key" = Option<String>, Header, description = "retries with the same key do not duplicate")),
    request_body = MoveInput, security(("robot" = [])),
    responses((status = 201, body = MoveResult), (status = 200, body = MoveResult, description = "replayed"),
        (status = "4XX", body = Problem)))]
pub async fn post_move(
    State(st): State<AppState>,
    headers: HeaderMap,
    Path(id): Path<i64>,
    ApiJson(m): ApiJson<MoveInput>,
) -> ApiResult<(StatusCode, Json<MoveResult>)> {
    let env = st.store.get_environment(id).await?;
    require_token(&headers, &env.robot_token_hash, "robot")?;
    let key = idempotency_key(&headers)?;
    let item = known_item(&env, "item", Some(&m.item))?;
    let from = known_surface(&env, "from", Some(&m.from))?;
    let to = known_surface(&env, "to", Some(&m.to))?;
    if from == to {
        return Err(ApiError::invalid("to", "must differ from `from`"));
    }
    let at = check_time("at", m.at.unwrap_or_else(now_ms))?;
    let snap = persistence::move_snapshot(&item, &from, &to, at, key);
    let slot = MoveSlot::default();
    let update = persistence::move_update(&item, &from, &to, at, slot.clone());
    let (rec, created) = st
        .store
        .ingest_snapshot(id, &snap, &[from.clone(), to.clone()], update)
        .await?;
    let outcome = slot.lock().unwrap_or_else(|p| p.into_inner()).take();
    let (_, pairs) = load_models(&st, id, Some(&item)).await?;
    let pairs = pairs
        .into_iter()
        .filter(|p| p.item == item && (p.surface == from || p.surface == to))
        .collect();
    Ok((
        if created {
            StatusCode::CREATED
        } else {
            StatusCode::OK
        },
        Json(MoveResult {
            applied: !rec.out_of_order,
            removal: outcome.and_then(|o| o.removal),
            snapshot: rec,
            pairs,
        }),
    ))
}
