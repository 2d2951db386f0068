//! Object search over the persistence models: suggestions (thesis Eq. 7.3), the stored
//! models, persistence curves (Fig. 7.1) and robot moves (thesis Ch. 7).

use super::persistence::{self, EnvStats, MoveSlot, decode_pairs};
use super::validate::{self, check_time};
use super::{App, AppError, AppResult};
use crate::store::{EnvironmentRecord, SnapshotRecord, now_ms};
use serde::{Deserialize, Serialize};
use spat_core::search::{
    Curve, GapStats, PairState, QueryContext, Removal, Strategy, Suggestion, SurfaceClock,
    default_window, persistence_curve, suggest,
};
use utoipa::{IntoParams, ToSchema};

#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SearchQuery {
    /// The item to look for (one of the environment's items).
    pub item: Option<String>,
    /// Query time: epoch milliseconds or RFC 3339 (default: now).
    #[param(value_type = Option<validate::TimeInput>)]
    pub at: Option<String>,
    /// `tpm` (default), `last_seen`, `most_frequent`, `random`, `tp_random` or `context`.
    pub strategy: Option<String>,
    /// Seed of `random` and `tp_random` (default: the environment's seed).
    pub seed: Option<String>,
}

#[derive(Debug, Default, Deserialize, IntoParams)]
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

#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct CurveQuery {
    pub item: Option<String>,
    pub surface: Option<String>,
    /// Window start: epoch milliseconds or RFC 3339 (default: the last sighting).
    #[param(value_type = Option<validate::TimeInput>)]
    pub from: Option<String>,
    /// Window end: epoch milliseconds or RFC 3339 (default: 5 μ after the last
    /// sighting; 1 day if μ = ∞).
    #[param(value_type = Option<validate::TimeInput>)]
    pub to: Option<String>,
    /// Number of points, 2–10000 (default 100).
    pub points: Option<String>,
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
    /// When: epoch milliseconds or RFC 3339 (default: now).
    #[serde(default)]
    pub at: Option<validate::TimeInput>,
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

/// A query-string time: epoch milliseconds or RFC 3339 (`validate::time_text`).
fn parse_time(field: &str, v: Option<&str>) -> AppResult<Option<i64>> {
    v.map(|v| validate::time_text(field, v)).transpose()
}

fn known_item(env: &EnvironmentRecord, field: &str, item: Option<&str>) -> AppResult<String> {
    let item = item.ok_or_else(|| AppError::invalid(field, "is required"))?;
    if !env.items.iter().any(|i| i == item) {
        return Err(AppError::invalid(
            field,
            format!("{item:?} is not an item of this environment"),
        ));
    }
    Ok(item.to_string())
}

fn known_surface(env: &EnvironmentRecord, field: &str, surface: Option<&str>) -> AppResult<String> {
    let surface = surface.ok_or_else(|| AppError::invalid(field, "is required"))?;
    if !env.surfaces.iter().any(|s| s == surface) {
        return Err(AppError::invalid(
            field,
            format!("{surface:?} is not a surface of this environment"),
        ));
    }
    Ok(surface.to_string())
}

impl App {
    /// The stored model state of an environment: statistics and every pair state (of
    /// `item` only, if given).
    async fn load_models(
        &self,
        id: i64,
        item: Option<&str>,
    ) -> AppResult<(EnvStats, Vec<PairState>)> {
        let state = match item {
            Some(item) => self.store.item_persistence_state(id, item).await?,
            None => self.store.persistence_state(id).await?,
        };
        let stats = EnvStats::parse(&state.stats).map_err(AppError::Internal)?;
        let pairs = decode_pairs(&state.pairs).map_err(AppError::Internal)?;
        Ok((stats, pairs))
    }

    /// Where to look for an item: every surface ranked by the chosen strategy.
    pub async fn search(&self, id: i64, q: SearchQuery) -> AppResult<Suggestion> {
        let env = self.store.get_environment(id).await?;
        let item = known_item(&env, "item", q.item.as_deref())?;
        let at = parse_time("at", q.at.as_deref())?.unwrap_or_else(now_ms);
        let strategy: Strategy = match q.strategy.as_deref() {
            None => Strategy::Tpm,
            Some(s) => s.parse().map_err(|e: spat_core::search::SearchError| {
                AppError::invalid("strategy", e.to_string())
            })?,
        };
        let seed = match q.seed.as_deref() {
            None => env.seed as u64,
            Some(s) => s
                .trim()
                .parse::<u64>()
                .map_err(|_| AppError::invalid("seed", "must be an unsigned 64-bit integer"))?,
        };
        let (stats, pairs) = self.load_models(id, Some(&item)).await?;
        let clocks = stats.clocks_of(&env.surfaces);
        let ctx = QueryContext {
            strategy,
            seed,
            gaps: &stats.gaps,
            clocks: &clocks,
        };
        suggest(
            &item,
            at,
            &env.surfaces,
            pairs.iter().filter(|p| p.item == item),
            &ctx,
        )
        .map_err(|e| AppError::internal(format!("stored models are inconsistent: {e}")))
    }

    /// The pair models (first/last seen, presence, μ and its history) of an environment.
    pub async fn models(&self, id: i64, q: ModelsQuery) -> AppResult<ModelsView> {
        let env = self.store.get_environment(id).await?;
        let item = match q.item.as_deref() {
            Some(i) => Some(known_item(&env, "item", Some(i))?),
            None => None,
        };
        let (stats, pairs) = self.load_models(id, item.as_deref()).await?;
        Ok(ModelsView {
            environment_id: id,
            seed: env.seed,
            gaps: stats.gaps.clone(),
            clocks: stats.clocks_of(&env.surfaces),
            pairs,
        })
    }

    /// The persistence curve of one pair over a window.
    pub async fn curve(&self, id: i64, q: CurveQuery) -> AppResult<Curve> {
        let env = self.store.get_environment(id).await?;
        let item = known_item(&env, "item", q.item.as_deref())?;
        let surface = known_surface(&env, "surface", q.surface.as_deref())?;
        let from = parse_time("from", q.from.as_deref())?;
        let to = parse_time("to", q.to.as_deref())?;
        let points = match q.points.as_deref() {
            None => 100,
            Some(p) => p
                .trim()
                .parse::<usize>()
                .map_err(|_| AppError::invalid("points", "must be a whole number"))?,
        };
        let (_, pairs) = self.load_models(id, Some(&item)).await?;
        let pair = pairs
            .iter()
            .find(|p| p.item == item && p.surface == surface)
            .ok_or_else(|| {
                AppError::not_found(format!("{item:?} has not been seen on {surface:?}"))
            })?;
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
        persistence_curve(pair, from, to, points)
            .map_err(|e| AppError::invalid(field, e.to_string()))
    }

    /// A robot move (robot token): the exact update of μ of (item, from) and presence on
    /// `to`, stored as a replayable record. Returns whether this call stored it.
    pub async fn robot_move(
        &self,
        token: Option<&str>,
        id: i64,
        idempotency_key: Option<&[u8]>,
        m: MoveInput,
    ) -> AppResult<(MoveResult, bool)> {
        let env = self.robot_environment(token, id).await?;
        let key = validate::idempotency_key(idempotency_key)?;
        let item = known_item(&env, "item", Some(&m.item))?;
        let from = known_surface(&env, "from", Some(&m.from))?;
        let to = known_surface(&env, "to", Some(&m.to))?;
        if from == to {
            return Err(AppError::invalid("to", "must differ from `from`"));
        }
        let at = match &m.at {
            Some(t) => validate::time("at", t)?,
            None => check_time("at", now_ms())?,
        };
        let snap = persistence::move_snapshot(&item, &from, &to, at, key);
        let slot = MoveSlot::default();
        let update = persistence::move_update(&item, &from, &to, at, slot.clone());
        let (rec, created) = self
            .store
            .ingest_snapshot(id, &snap, &[from.clone(), to.clone()], update)
            .await?;
        let outcome = slot.lock().unwrap_or_else(|p| p.into_inner()).take();
        let (_, pairs) = self.load_models(id, Some(&item)).await?;
        let pairs = pairs
            .into_iter()
            .filter(|p| p.item == item && (p.surface == from || p.surface == to))
            .collect();
        let result = MoveResult {
            applied: !rec.out_of_order,
            removal: outcome.and_then(|o| o.removal),
            snapshot: rec,
            pairs,
        };
        Ok((result, created))
    }
}
