//! Search suggestions (Eq. 7.1/7.3), the baselines of §7.4 and persistence curves (Fig. 7.1).

use std::collections::HashMap;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SearchError;
use super::model::{Millis, PairState, log_probability, mu_opt_serde};
use super::update::{GapStats, SurfaceClock};
use crate::rng::{SplitMix64, fnv1a64};

/// How to rank the surfaces for an item.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Temporal persistence models: rank by Eq. 7.3.
    Tpm,
    /// The surface where the item was seen last.
    LastSeen,
    /// The surface where the item was seen most often (ties to the most recent).
    MostFrequent,
    /// Uniform over the environment's surfaces (seeded).
    Random,
    /// Eq. 7.3 with μ per pair drawn uniformly between the smallest and largest gap
    /// between consecutive snapshots (seeded).
    TpRandom,
    /// Beyond the thesis (§7.4.2's failure case, §8.3): time of day + the other surfaces, see
    /// [`super::context`].
    Context,
    /// Beyond the thesis: TPM's μ with a time-of-day hazard, a time-of-day destination
    /// and negative evidence, see [`super::routine`].
    Routine,
}

impl Strategy {
    pub const ALL: [Strategy; 7] = [
        Strategy::Tpm,
        Strategy::LastSeen,
        Strategy::MostFrequent,
        Strategy::Random,
        Strategy::TpRandom,
        Strategy::Context,
        Strategy::Routine,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Strategy::Tpm => "tpm",
            Strategy::LastSeen => "last_seen",
            Strategy::MostFrequent => "most_frequent",
            Strategy::Random => "random",
            Strategy::TpRandom => "tp_random",
            Strategy::Context => "context",
            Strategy::Routine => "routine",
        }
    }

    /// True for the strategies whose answer depends on the seed.
    pub fn is_random(self) -> bool {
        matches!(self, Strategy::Random | Strategy::TpRandom)
    }
}

impl FromStr for Strategy {
    type Err = SearchError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Strategy::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| SearchError::UnknownStrategy(s.to_string()))
    }
}

impl std::fmt::Display for Strategy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One surface in a ranking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct RankedSurface {
    /// 1 = the suggestion.
    pub rank: usize,
    pub surface: String,
    /// What the strategy ranked by (higher first): P for tpm/tp_random/context, the last
    /// sighting time for last_seen, the observation count for most_frequent, 1/|S| for
    /// random.
    pub score: f64,
    /// Eq. 7.3 with the learned μ (0 if the item was never seen there in learning mode).
    pub probability: f64,
    /// Learned μ in ms; `null` when never seen there *or* never seen to leave (μ = ∞;
    /// then `last_seen` is set and `probability` is 1).
    #[serde(with = "mu_opt_serde")]
    #[schema(value_type = Option<f64>)]
    pub mu: Option<f64>,
    /// t_{i,s}; `null` if never seen there.
    pub last_seen: Option<Millis>,
    pub observations: u64,
    /// Marked present at the latest observation of the surface.
    pub present: bool,
    /// The strategy's own probability that the item is here: Eq. 7.3 for tpm/tp_random
    /// (independent per surface), a distribution over the surfaces for routine/context,
    /// 1/|S| for random; `null` for last_seen and most_frequent (no probability).
    pub p: Option<f64>,
}

/// A ranked answer to "where is `item` at `at`?".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Suggestion {
    pub item: String,
    pub at: Millis,
    pub strategy: Strategy,
    /// Seed used (random strategies only).
    pub seed: Option<u64>,
    /// The argmax (`null` if the environment has no surfaces).
    pub suggestion: Option<String>,
    /// The best surfaces first: `surfaces[0]` is the suggestion, the rest are the
    /// alternatives with their `p`. Every surface of the environment unless a `limit` was
    /// given ([`SearchOptions::limit`]). Ties: higher score, then more recent sighting,
    /// then surface name.
    pub surfaces: Vec<RankedSurface>,
    /// Number of surfaces ranked (before `limit`).
    pub ranked: usize,
    /// Negative evidence: set to the item's last sighting t_l when the item is marked
    /// present nowhere and *every* surface of the environment has been observed after
    /// t_l without it — the item is not where it was seen last, and nowhere the robot
    /// looked. `null` otherwise (or when no surface clocks were given).
    pub not_seen_since: Option<Millis>,
}

/// Per-request options of [`suggest_with`] beyond the strategy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct SearchOptions {
    /// The environment's seed (the one of its [`super::SeededSampler`]); TP Random's μ
    /// draw depends on it, so two environments do not share draws.
    pub env_seed: u64,
    /// Return only the best `limit` surfaces (`None` = all). `Some(0)` is treated as 1.
    pub limit: Option<usize>,
}

/// Environment-level inputs of a query besides the item's pairs.
#[derive(Debug, Clone, Copy)]
pub struct QueryContext<'a> {
    pub strategy: Strategy,
    /// Seed of the random strategies (ignored by the others).
    pub seed: u64,
    /// For tp_random.
    pub gaps: &'a GapStats,
    /// Surface clocks (context strategy: negative evidence); may be empty otherwise.
    pub clocks: &'a [SurfaceClock],
}

/// Parses a client-supplied time (e.g. a JSON number) into epoch ms; NaN, ±∞ and values
/// outside ±2^53 are refused.
pub fn millis_from_f64(x: f64) -> Result<Millis, SearchError> {
    const LIM: f64 = 9_007_199_254_740_992.0;
    if !x.is_finite() || x.abs() > LIM {
        return Err(SearchError::BadTime);
    }
    Ok(x.round() as Millis)
}

/// [`suggest_with`] with default options (environment seed 0, every surface).
pub fn suggest<'a, I>(
    item: &str,
    at: Millis,
    surfaces: &[String],
    pairs: I,
    ctx: &QueryContext<'_>,
) -> Result<Suggestion, SearchError>
where
    I: IntoIterator<Item = &'a PairState>,
{
    suggest_with(item, at, surfaces, pairs, ctx, &SearchOptions::default())
}

/// Ranks every surface of the environment for `item` at `at`.
///
/// `surfaces`: the environment's surfaces; `pairs`: every stored state of `item` (any
/// surface, any order); `ctx.clocks`: the surface clocks (needed by `routine`, `context`
/// and for [`Suggestion::not_seen_since`]). Cost O(|surfaces| + |pairs|). Errors (4xx): a
/// pair of another item, a pair on a surface the environment does not have, duplicate
/// surfaces.
pub fn suggest_with<'a, I>(
    item: &str,
    at: Millis,
    surfaces: &[String],
    pairs: I,
    ctx: &QueryContext<'_>,
    opts: &SearchOptions,
) -> Result<Suggestion, SearchError>
where
    I: IntoIterator<Item = &'a PairState>,
{
    if item.is_empty() {
        return Err(SearchError::EmptyName("item"));
    }
    let mut index: HashMap<&str, usize> = HashMap::with_capacity(surfaces.len());
    for (k, s) in surfaces.iter().enumerate() {
        if index.insert(s.as_str(), k).is_some() {
            return Err(SearchError::DuplicateSurface(s.clone()));
        }
    }
    let mut slots: Vec<Option<&PairState>> = vec![None; surfaces.len()];
    for p in pairs {
        if p.item != item {
            return Err(SearchError::WrongPair {
                expected: item.to_string(),
                found: p.item.clone(),
            });
        }
        let k = *index
            .get(p.surface.as_str())
            .ok_or_else(|| SearchError::UnknownSurface(p.surface.clone()))?;
        if slots[k].is_some() {
            return Err(SearchError::DuplicatePair(format!("{item}@{}", p.surface)));
        }
        slots[k] = Some(p);
    }

    let n = surfaces.len();
    let item_mu = item_mean_mu(slots.iter().flatten().copied());
    // (sort key, reported score) per surface; larger key first.
    let mut keyed: Vec<(f64, f64)> = Vec::with_capacity(n);
    match ctx.strategy {
        Strategy::Tpm => {
            for slot in &slots {
                keyed.push(
                    match slot.and_then(|p| effective_mu(p, item_mu).map(|m| (p, m))) {
                        Some((p, mu)) => {
                            let lp = log_probability(mu, p.last_seen, at);
                            (lp, lp.exp())
                        }
                        _ => (f64::NEG_INFINITY, 0.0),
                    },
                );
            }
        }
        Strategy::TpRandom => {
            for slot in &slots {
                keyed.push(match slot {
                    Some(p) if p.observations > 0 => {
                        let mu = tp_random_mu(opts.env_seed, ctx.seed, item, &p.surface, ctx.gaps);
                        let lp = log_probability(mu, p.last_seen, at);
                        (lp, lp.exp())
                    }
                    _ => (f64::NEG_INFINITY, 0.0),
                });
            }
        }
        Strategy::LastSeen => {
            for slot in &slots {
                keyed.push(match slot {
                    Some(p) => (p.last_seen as f64, p.last_seen as f64),
                    None => (f64::NEG_INFINITY, f64::NEG_INFINITY),
                });
            }
        }
        Strategy::MostFrequent => {
            for slot in &slots {
                let c = slot.map_or(0, |p| p.observations) as f64;
                keyed.push((if slot.is_some() { c } else { -1.0 }, c));
            }
        }
        Strategy::Random => {
            let mut order: Vec<usize> = (0..n).collect();
            let mut rng = SplitMix64::new(fnv1a64(&[
                &ctx.seed.to_le_bytes(),
                item.as_bytes(),
                &[0xff],
                &at.to_le_bytes(),
            ]));
            rng.shuffle(&mut order);
            keyed = vec![(0.0, 1.0 / n.max(1) as f64); n];
            for (pos, &k) in order.iter().enumerate() {
                keyed[k].0 = (n - pos) as f64;
            }
        }
        Strategy::Context => {
            let scores = super::context::scores(item, at, surfaces, &slots, ctx.clocks)?;
            for s in scores {
                keyed.push((s, s));
            }
        }
        Strategy::Routine => {
            for s in super::routine::scores(at, surfaces, &slots, ctx.clocks) {
                keyed.push((s, s));
            }
        }
    }
    let has_p = !matches!(ctx.strategy, Strategy::LastSeen | Strategy::MostFrequent);

    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        keyed[b]
            .0
            .total_cmp(&keyed[a].0)
            .then_with(|| {
                let la = slots[a].map(|p| p.last_seen);
                let lb = slots[b].map(|p| p.last_seen);
                lb.cmp(&la)
            })
            .then_with(|| surfaces[a].cmp(&surfaces[b]))
    });
    let ranked: Vec<RankedSurface> = order
        .iter()
        .enumerate()
        .map(|(r, &k)| {
            let p = slots[k];
            RankedSurface {
                rank: r + 1,
                surface: surfaces[k].clone(),
                score: keyed[k].1,
                probability: p
                    .and_then(|p| effective_mu(p, item_mu).map(|m| (p, m)))
                    .map_or(0.0, |(p, m)| super::model::probability(m, p.last_seen, at)),
                mu: p.map(|p| p.mu),
                last_seen: p.map(|p| p.last_seen),
                observations: p.map_or(0, |p| p.observations),
                present: p.is_some_and(|p| p.present),
                p: has_p.then_some(keyed[k].1),
            }
        })
        .collect();
    let not_seen_since = swept_without(&slots, surfaces, ctx.clocks);
    let mut ranked = ranked;
    let total = ranked.len();
    if let Some(limit) = opts.limit {
        ranked.truncate(limit.max(1));
    }
    Ok(Suggestion {
        item: item.to_string(),
        at,
        strategy: ctx.strategy,
        seed: ctx.strategy.is_random().then_some(ctx.seed),
        suggestion: ranked.first().map(|r| r.surface.clone()),
        surfaces: ranked,
        ranked: total,
        not_seen_since,
    })
}

/// The item's last sighting if it is present nowhere and every surface has been observed
/// after it (see [`Suggestion::not_seen_since`]).
fn swept_without(
    slots: &[Option<&PairState>],
    surfaces: &[String],
    clocks: &[SurfaceClock],
) -> Option<Millis> {
    if clocks.is_empty() || surfaces.is_empty() || slots.iter().flatten().any(|p| p.present) {
        return None;
    }
    let t_l = slots.iter().flatten().map(|p| p.last_seen).max()?;
    let obs = super::routine::last_observations(surfaces, clocks);
    obs.iter()
        .all(|o| o.is_some_and(|t_o| t_o > t_l))
        .then_some(t_l)
}

/// The μ Eq. 7.3 uses for a pair, `None` when the pair has no model:
/// * seen only in track-only mode (`observations == 0`) → `None` (no model; Last Seen
///   still sees its sighting);
/// * present, or with a learned finite μ → its μ (∞ = never seen to leave, P = 1);
/// * gone with μ = ∞ (its only removals were tracked, not learned) → `item_mu`, the mean
///   finite μ of the item's other pairs (`None` if there is none): μ = ∞ would otherwise
///   claim P = 1 forever for a surface the item is known to have left.
pub fn effective_mu(p: &PairState, item_mu: Option<f64>) -> Option<f64> {
    if p.observations == 0 {
        None
    } else if p.present || p.mu.is_finite() {
        Some(p.mu)
    } else {
        item_mu
    }
}

/// Mean finite μ over an item's pairs (`None` if none).
pub fn item_mean_mu<'a>(pairs: impl IntoIterator<Item = &'a PairState>) -> Option<f64> {
    let (sum, n) = pairs
        .into_iter()
        .filter(|p| p.mu.is_finite())
        .fold((0.0, 0usize), |(s, n), p| (s + p.mu, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The μ TP Random uses for a pair: uniform in [min_gap, max_gap], a stable function of
/// (environment seed, query seed, item, surface). ∞ (P = 1, i.e. last-seen order) until
/// two snapshots exist.
pub fn tp_random_mu(env_seed: u64, seed: u64, item: &str, surface: &str, gaps: &GapStats) -> f64 {
    match (gaps.min_gap, gaps.max_gap) {
        (Some(lo), Some(hi)) => {
            let mut rng = SplitMix64::new(fnv1a64(&[
                &env_seed.to_le_bytes(),
                &seed.to_le_bytes(),
                b"tp_random",
                item.as_bytes(),
                &[0xff],
                surface.as_bytes(),
            ]));
            rng.range_f64(lo as f64, hi as f64)
        }
        _ => f64::INFINITY,
    }
}

/// One point of a persistence curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CurvePoint {
    pub t: Millis,
    pub p: f64,
}

/// P(t) of one pair over a window (thesis Fig. 7.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Curve {
    pub item: String,
    pub surface: String,
    #[serde(with = "super::model::mu_serde")]
    #[schema(value_type = Option<f64>)]
    pub mu: f64,
    pub last_seen: Millis,
    pub points: Vec<CurvePoint>,
}

/// The largest number of points a curve may have.
pub const MAX_CURVE_POINTS: usize = 10_000;

/// The default chart window of a pair: from its last sighting to 5 μ later (1 day when
/// μ = ∞).
pub fn default_window(pair: &PairState) -> (Millis, Millis) {
    let span = if pair.mu.is_finite() {
        (5.0 * pair.mu).clamp(1.0, 1e15) as Millis
    } else {
        86_400_000
    };
    (pair.last_seen, pair.last_seen + span)
}

/// `points` evenly spaced samples of Eq. 7.3 over [from, to] (both included).
pub fn persistence_curve(
    pair: &PairState,
    from: Millis,
    to: Millis,
    points: usize,
) -> Result<Curve, SearchError> {
    if to <= from {
        return Err(SearchError::BadWindow("`to` must be after `from`".into()));
    }
    if !(2..=MAX_CURVE_POINTS).contains(&points) {
        return Err(SearchError::BadWindow(format!(
            "points must be in 2..={MAX_CURVE_POINTS}"
        )));
    }
    let span = (to - from) as f64;
    let pts = (0..points)
        .map(|k| {
            let t = from + (span * k as f64 / (points - 1) as f64).round() as Millis;
            CurvePoint {
                t,
                p: pair.probability(t),
            }
        })
        .collect();
    Ok(Curve {
        item: pair.item.clone(),
        surface: pair.surface.clone(),
        mu: pair.mu,
        last_seen: pair.last_seen,
        points: pts,
    })
}
