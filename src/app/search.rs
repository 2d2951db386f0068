//! Object search over the persistence models: suggestions (thesis Eq. 7.3), the stored
//! models, persistence curves (Fig. 7.1) and robot moves (thesis Ch. 7).

use super::persistence::{self, EnvStats, MoveSlot, decode_pairs};
use super::validate::{self, check_time};
use super::{App, AppError, AppResult};
use crate::store::{EnvironmentRecord, SnapshotRecord, now_ms};
use serde::{Deserialize, Serialize};
use spat_core::search::{
    Curve, GapStats, PairState, QueryContext, Removal, SearchOptions, Strategy, Suggestion,
    SurfaceClock, default_window, persistence_curve, suggest_with,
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
    /// `tpm` (thesis Eq. 7.3, the default), the baselines `last_seen`, `most_frequent`,
    /// `random`, `tp_random`, or beyond the thesis `routine` and `context`.
    #[param(value_type = Option<Strategy>)]
    pub strategy: Option<String>,
    /// Seed of `random` and `tp_random` (default: the environment's seed); TP Random's
    /// draw also depends on the environment's own seed.
    #[param(value_type = Option<u64>, minimum = 0)]
    pub seed: Option<String>,
    /// Return only the best `limit` surfaces (1–500; default: every active surface).
    /// `ranked` in the answer says how many there were.
    #[param(value_type = Option<u32>, minimum = 1, maximum = 500)]
    pub limit: Option<String>,
}

#[derive(Debug, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ModelsQuery {
    /// Only the pairs of this item.
    pub item: Option<String>,
    /// Only the pairs of this surface.
    pub surface: Option<String>,
    /// `tod`: include the 96-bin time-of-day sighting and removal histograms of each pair
    /// (`tod`, `left_tod`); without it they are empty arrays.
    #[param(inline, value_type = Option<ModelsDetail>)]
    pub detail: Option<String>,
    /// Pairs skipped (default 0).
    #[param(minimum = 0)]
    pub offset: Option<i64>,
    /// Pairs returned, 1–500 (default 50).
    #[param(minimum = 1, maximum = 500)]
    pub limit: Option<i64>,
}

/// Extra detail of `GET …/models`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModelsDetail {
    /// The time-of-day histograms of every pair.
    Tod,
}

/// The persistence models of an environment.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ModelsView {
    pub environment_id: i64,
    /// Seed of the removal-time draws.
    pub seed: i64,
    /// TP Random's gap statistics.
    pub gaps: GapStats,
    /// One clock per active surface, in the environment's order.
    pub clocks: Vec<SurfaceClock>,
    /// One page of the (item, surface) models that match, by item then surface (pairs of
    /// retired items and surfaces included: their history is kept).
    pub pairs: Vec<PairState>,
    /// How many pairs match.
    pub total: i64,
    pub offset: i64,
    pub limit: i64,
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
    #[param(value_type = Option<u32>, minimum = 2, maximum = 10000)]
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
    if env.retired_items.iter().any(|i| i == item) {
        return Err(AppError::invalid(
            field,
            format!("{item:?} was retired from this environment"),
        ));
    }
    if !env.items.iter().any(|i| i == item) {
        return Err(AppError::invalid(
            field,
            format!("{item:?} is not an item of this environment"),
        ));
    }
    Ok(item.to_string())
}

/// A name of the environment, active or retired (the stored models keep both).
fn any_name(
    active: &[String],
    retired: &[String],
    field: &str,
    v: &str,
    what: &str,
) -> AppResult<String> {
    if !active.iter().chain(retired).any(|n| n == v) {
        return Err(AppError::invalid(
            field,
            format!("{v:?} is not {what} of this environment"),
        ));
    }
    Ok(v.to_string())
}

fn known_surface(env: &EnvironmentRecord, field: &str, surface: Option<&str>) -> AppResult<String> {
    let surface = surface.ok_or_else(|| AppError::invalid(field, "is required"))?;
    if env.retired_surfaces.iter().any(|s| s == surface) {
        return Err(AppError::invalid(
            field,
            format!("{surface:?} was retired from this environment"),
        ));
    }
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
        let entry = self.cache.environment(&self.store, id).await?;
        let env = &entry.env;
        let item = known_item(env, "item", q.item.as_deref())?;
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
        let limit = match q.limit.as_deref() {
            None => None,
            Some(l) => match l.trim().parse::<usize>() {
                Ok(n) if (1..=500).contains(&n) => Some(n),
                _ => {
                    return Err(AppError::invalid(
                        "limit",
                        "must be a whole number from 1 to 500",
                    ));
                }
            },
        };
        let models = self.cache.models(&self.store, &entry, Some(&item)).await?;
        let (stats, pairs) = (&models.stats, &models.pairs);
        let clocks = stats.clocks_of(&env.surfaces);
        let ctx = QueryContext {
            strategy,
            seed,
            gaps: &stats.gaps,
            clocks: &clocks,
        };
        // Retired surfaces keep their models but are not suggested.
        let active = pairs
            .iter()
            .filter(|p| p.item == item && env.surfaces.contains(&p.surface));
        let opts = SearchOptions {
            env_seed: env.seed as u64,
            limit,
        };
        suggest_with(&item, at, &env.surfaces, active, &ctx, &opts)
            .map_err(|e| AppError::internal(format!("stored models are inconsistent: {e}")))
    }

    /// The pair models (first/last seen, presence, μ and its history) of an environment,
    /// one page at a time, of one item and/or surface if asked.
    pub async fn models(&self, id: i64, q: ModelsQuery) -> AppResult<ModelsView> {
        let entry = self.cache.environment(&self.store, id).await?;
        let env = &entry.env;
        let page = validate::page(q.offset, q.limit)?;
        let item = match q.item.as_deref() {
            Some(i) => Some(any_name(
                &env.items,
                &env.retired_items,
                "item",
                i,
                "an item",
            )?),
            None => None,
        };
        let surface = match q.surface.as_deref() {
            Some(s) => Some(any_name(
                &env.surfaces,
                &env.retired_surfaces,
                "surface",
                s,
                "a surface",
            )?),
            None => None,
        };
        let tod = match q.detail.as_deref() {
            None => false,
            Some("tod") => true,
            Some(_) => return Err(AppError::invalid("detail", "must be `tod`")),
        };
        let models = self
            .cache
            .models(&self.store, &entry, item.as_deref())
            .await?;
        let stats = &models.stats;
        let matching: Vec<PairState> = models
            .pairs
            .iter()
            .filter(|p| surface.as_ref().is_none_or(|s| &p.surface == s))
            .cloned()
            .collect();
        let total = matching.len() as i64;
        let pairs = matching
            .into_iter()
            .skip(page.offset as usize)
            .take(page.limit as usize)
            .map(|mut p| {
                if !tod {
                    p.tod.clear();
                    p.left_tod.clear();
                }
                p
            })
            .collect();
        Ok(ModelsView {
            environment_id: id,
            seed: env.seed,
            gaps: stats.gaps.clone(),
            clocks: stats.clocks_of(&env.surfaces),
            pairs,
            total,
            offset: page.offset,
            limit: page.limit,
        })
    }

    /// The persistence curve of one pair over a window.
    pub async fn curve(&self, id: i64, q: CurveQuery) -> AppResult<Curve> {
        let entry = self.cache.environment(&self.store, id).await?;
        let env = &entry.env;
        // Retired names keep their models, so their curves stay readable.
        let item = q
            .item
            .as_deref()
            .ok_or_else(|| AppError::invalid("item", "is required"))?;
        let item = any_name(&env.items, &env.retired_items, "item", item, "an item")?;
        let surface = q
            .surface
            .as_deref()
            .ok_or_else(|| AppError::invalid("surface", "is required"))?;
        let surface = any_name(
            &env.surfaces,
            &env.retired_surfaces,
            "surface",
            surface,
            "a surface",
        )?;
        let from = parse_time("from", q.from.as_deref())?;
        let to = parse_time("to", q.to.as_deref())?;
        let points = match q.points.as_deref() {
            None => 100,
            Some(p) => p
                .trim()
                .parse::<usize>()
                .map_err(|_| AppError::invalid("points", "must be a whole number"))?,
        };
        let models = self.cache.models(&self.store, &entry, Some(&item)).await?;
        let pair = models
            .pairs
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
        let mut env = self.writable_environment(token, id).await?;
        validate::idempotency_key(idempotency_key)?;
        // Checked against the lists as read, and stored only if they are still the lists
        // under the environment's lock; otherwise read again and check again (a move
        // naming an item a committed change just retired is refused).
        let mut attempts = 0;
        let (rec, created, item, from, to, slot) = loop {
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
            // The key names this move of this caller: the validated move with its time (a
            // move without a time is "now" at its first arrival, so compare without it).
            let named = (&item, &from, &to, m.at.as_ref().map(|_| at));
            let key = super::idempotency::IdempotencyKey::of(idempotency_key, token, &named)?;
            let snap =
                persistence::move_snapshot(&item, &from, &to, at, key.as_ref().map(|k| k.stored()));
            let slot = MoveSlot::default();
            let update = persistence::move_update(&item, &from, &to, at, slot.clone());
            let r = self
                .store
                .ingest_checked_snapshot(
                    &env,
                    &snap,
                    key.as_ref().map(|k| k.fingerprint.as_str()),
                    super::idempotency::KEY_TTL_MS,
                    &[from.clone(), to.clone()],
                    update,
                )
                .await?;
            match r {
                crate::store::RecordIngest::Stored(rec, created) => {
                    break (rec, created, item, from, to, slot);
                }
                crate::store::RecordIngest::KeyReused => return Err(super::idempotency::reused()),
                crate::store::RecordIngest::ListsChanged => {
                    attempts += 1;
                    if attempts >= super::sweeps::LIST_ATTEMPTS {
                        return Err(super::sweeps::lists_kept_changing());
                    }
                    env = self.fresh_writable_environment(token, id).await?;
                }
            }
        };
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
