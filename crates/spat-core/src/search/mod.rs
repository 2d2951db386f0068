//! Object search with temporal persistence models (thesis Ch. 7; readings in
//! `docs/thesis-map.md`).
//!
//! # What the storage/HTTP layer calls
//!
//! State, all `Serialize + Deserialize` (JSON; μ = ∞ is `null`; new fields default, so
//! older rows load):
//! * [`PairState`] — one row per (item, surface) pair (μ, its history, first/last seen,
//!   presence, counts, and the 96-bin time-of-day sighting and removal histograms the
//!   routine model reads);
//! * [`SurfaceClock`] — one row per surface (newest applied snapshot, counts);
//! * [`GapStats`] — one row per environment (TP Random's gap range);
//! * the environment's seed, for [`SeededSampler`] and [`SearchOptions::env_seed`];
//! * for late data: per surface, its applied events in arrival order ([`SurfaceEvent`]:
//!   each snapshot with the [`UpdateMode`] it was applied with, each robot move).
//!
//! Updates (in place, nothing changed on `Err`):
//! * [`apply_snapshot`]`(clock, gaps, pairs_of_that_surface, snapshot, sampler, mode)` →
//!   [`SnapshotOutcome`] (indices of changed and appended pairs, removals, `applied`).
//!   `pairs` may be just the rows `present OR item IN snapshot.items` of that surface;
//!   `sampler` is `&SeededSampler { seed: env_seed }`; `mode` is [`UpdateMode::Learn`]
//!   or `TrackOnly` (last-seen times and presence only; μ, counts and histograms frozen —
//!   the thesis's test phase). Duplicate items in a snapshot count once. A snapshot older
//!   than `clock.last_snapshot` returns `applied: false` and changes nothing but
//!   `clock.stale`: the store then calls
//! * [`rebuild_surface`]`(surface, events_of_that_surface + the late one, sampler, stale)`
//!   → `(clock, pairs)`: every pair row of the surface replaced, in the same transaction,
//!   and `GapStats::from_times(all applied snapshot times)` (see [`late`]). The result is
//!   bit for bit what in-order ingestion gives;
//! * [`robot_moved`]`(item, from, to, time, from_pair, to_pair)` → exact removal, and the
//!   new destination state if there was none.
//!
//! Queries (read only):
//! * [`suggest_with`]`(item, at, env_surfaces, pairs_of_that_item, &QueryContext,
//!   &SearchOptions)` → [`Suggestion`] for any [`Strategy`] (`tpm`, `last_seen`,
//!   `most_frequent`, `random`, `tp_random`; beyond the thesis `routine` — see
//!   [`routine`] — and the older `context`). `QueryContext { strategy, seed, gaps, clocks }`
//!   (clocks: the environment's surface clocks, needed by `routine`, `context` and
//!   `not_seen_since`); `SearchOptions { env_seed, limit }`. The answer's `surfaces` are
//!   the best first, each with `p` (the strategy's probability), cut to `limit`;
//!   `not_seen_since` says when a sweep of every surface missed the item. [`suggest`] is
//!   `suggest_with` with default options (environment seed 0, no limit).
//!   [`millis_from_f64`] validates a client-supplied time;
//! * [`persistence_curve`]`(pair, from, to, points)` → [`Curve`] (Fig. 7.1).
//!
//! [`Environment`] holds all of it in memory (experiments, benchmark, replay reference);
//! [`Environment::keep_history`] makes it apply late snapshots by replay.
//!
//! # Readings fixed here (reasons in `docs/thesis-map.md`)
//! * t_s in Alg. 5 is the start of the *current presence run* (the time the item was seen
//!   on the surface after being marked gone, or first seen); t_l is the last sighting.
//! * μ̄ in the weighted update are the previous μ estimates (oldest first), and every new
//!   estimate is appended; μ is rounded to whole microseconds so JSON round trips exactly.
//! * The Gaussian draw is a stable hash of (environment seed, item, surface, t_c)
//!   ([`SeededSampler`]) or comes from an injected [`RemovalSampler`].
//! * Out-of-order snapshots are applied by replaying their surface in time order
//!   ([`late`]); [`apply_snapshot`] alone (without the history) refuses them.
//! * Eq. 7.3 is applied literally to every pair with a sighting (present or gone); surfaces
//!   where the item was never seen score P = 0, and so do pairs seen only in track-only
//!   mode; a pair gone with μ = ∞ (its only removals were tracked, not learned) uses the
//!   item's mean finite μ ([`query::effective_mu`]) — μ = ∞ would give P = 1 forever.
//!   Ranking uses ln P, so tiny probabilities never tie by underflow. Ties: more recent
//!   sighting, then surface name.
//! * TP Random draws one μ per (environment seed, query seed, item, surface) uniformly
//!   between the smallest and the largest positive gap between consecutive applied
//!   snapshots of the environment.

pub mod context;
pub mod env;
pub mod late;
pub mod model;
pub mod query;
pub mod routine;
pub mod update;

#[cfg(test)]
mod tests;

pub use env::Environment;
pub use late::{SurfaceEvent, TimeNeighbors, rebuild_surface};
pub use model::{
    FixedSampler, MU_HISTORY_KEPT, Millis, PairState, RemovalSampler, SeededSampler, mu_opt_serde,
    mu_serde, probability, removal_sample, weighted_mu, weighted_mu_of_sum,
};
pub use query::{
    Curve, CurvePoint, QueryContext, RankedSurface, SearchOptions, Strategy, Suggestion,
    default_window, millis_from_f64, persistence_curve, suggest, suggest_with, tp_random_mu,
};
pub use update::{
    GapStats, MoveOutcome, Removal, Snapshot, SnapshotOutcome, SurfaceClock, UpdateMode,
    apply_snapshot, robot_moved,
};

/// Every error is a client error (4xx); the models are unchanged when one is returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    #[error("unknown surface `{0}`")]
    UnknownSurface(String),
    #[error("unknown item `{0}`")]
    UnknownItem(String),
    #[error(
        "unknown strategy `{0}` (tpm, last_seen, most_frequent, random, tp_random, context, routine)"
    )]
    UnknownStrategy(String),
    #[error("{0} name must not be empty")]
    EmptyName(&'static str),
    #[error("time is not a finite epoch-millisecond value")]
    BadTime,
    #[error("state of surface `{found}` given for surface `{expected}`")]
    WrongSurface { expected: String, found: String },
    #[error("state of pair `{found}` given for `{expected}`")]
    WrongPair { expected: String, found: String },
    #[error("two states for pair `{0}`")]
    DuplicatePair(String),
    #[error("duplicate surface `{0}`")]
    DuplicateSurface(String),
    #[error("an item cannot be moved from `{0}` to itself")]
    SameSurface(String),
    #[error("time {time} is before the last sighting {last_seen}")]
    BeforeLastSeen { time: Millis, last_seen: Millis },
    #[error("bad window: {0}")]
    BadWindow(String),
}
