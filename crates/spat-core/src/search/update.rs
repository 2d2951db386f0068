//! Observation snapshots and robot moves: Alg. 5 applied to the stored pair states
//! (thesis §7.3), plus the per-surface and per-environment bookkeeping it needs.
//!
//! Everything here is pure and deterministic. The storage layer keeps one [`PairState`] per
//! (item, surface) pair, one [`SurfaceClock`] per surface and one [`GapStats`] per
//! environment, all as JSON; [`apply_snapshot`] and [`robot_moved`] update them in place.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SearchError;
use super::model::{Millis, PairState, RemovalSampler, mu_opt_serde, removal_sample};

/// One observation snapshot: the items seen on a surface at a time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Snapshot {
    pub surface: String,
    /// Epoch ms.
    pub time: Millis,
    /// Items seen (duplicates are ignored).
    pub items: Vec<String>,
}

/// Per-surface bookkeeping: the newest applied snapshot (for out-of-order detection and the
/// context model's negative evidence).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct SurfaceClock {
    pub surface: String,
    /// Time of the newest applied snapshot of this surface.
    pub last_snapshot: Option<Millis>,
    /// Applied snapshots.
    pub snapshots: u64,
    /// Snapshots that arrived out of order (refused by [`apply_snapshot`], or applied by
    /// replay: [`super::rebuild_surface`]).
    pub stale: u64,
}

impl SurfaceClock {
    pub fn new(surface: &str) -> Self {
        SurfaceClock {
            surface: surface.to_string(),
            last_snapshot: None,
            snapshots: 0,
            stale: 0,
        }
    }
}

/// Environment-level gap statistics for TP Random: the smallest and largest positive gap
/// between consecutive applied snapshots (any surface), in arrival order.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct GapStats {
    pub snapshots: u64,
    /// Newest applied snapshot time in the environment.
    pub last_time: Option<Millis>,
    pub min_gap: Option<Millis>,
    pub max_gap: Option<Millis>,
    /// How many gaps are as long as `max_gap`, so that a late snapshot splitting one of
    /// them can tell whether the largest changes ([`GapStats::with_times`]). Absent from
    /// statistics stored before it was counted: unknown until a larger gap appears or the
    /// range is recomputed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_gaps: Option<u64>,
}

impl GapStats {
    /// Folds in an applied snapshot at `t`. Only positive gaps to the newest earlier
    /// snapshot count (two surfaces seen in the same millisecond give no gap).
    pub fn record(&mut self, t: Millis) {
        self.snapshots += 1;
        if let Some(prev) = self.last_time {
            self.fold_gap(t - prev);
        }
        self.last_time = Some(self.last_time.map_or(t, |p| p.max(t)));
    }

    /// Counts a gap into the smallest, the largest and how many are as long (a gap that is
    /// not positive counts for nothing).
    pub(crate) fn fold_gap(&mut self, gap: Millis) {
        if gap <= 0 {
            return;
        }
        self.min_gap = Some(self.min_gap.map_or(gap, |g| g.min(gap)));
        match self.max_gap {
            Some(m) if gap < m => {}
            Some(m) if gap == m => self.max_gaps = self.max_gaps.map(|n| n + 1),
            _ => {
                self.max_gap = Some(gap);
                self.max_gaps = Some(1);
            }
        }
    }
}

/// Learn (Alg. 5: μ updated) or only track (t_{i,s}, presence updated, μ and counts frozen:
/// the thesis's test phase, "we update the last seen time … this is not the same as updating
/// μ").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum UpdateMode {
    #[default]
    Learn,
    TrackOnly,
}

/// A removal detected by a snapshot (or reported by the robot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Removal {
    pub item: String,
    pub surface: String,
    /// t_f folded into μ (ms); `None` in track-only mode.
    pub t_f: Option<f64>,
    #[serde(with = "mu_opt_serde")]
    #[schema(value_type = Option<f64>)]
    pub mu: Option<f64>,
}

/// What [`apply_snapshot`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SnapshotOutcome {
    /// False when the snapshot was out of order and left every model unchanged.
    pub applied: bool,
    /// Indices into the pairs vector of states that changed (existing pairs).
    pub changed: Vec<usize>,
    /// Indices into the pairs vector of states that were created (appended).
    pub created: Vec<usize>,
    pub removals: Vec<Removal>,
}

/// Alg. 5 for one snapshot of one surface.
///
/// * `clock`: the surface's [`SurfaceClock`]; `gaps`: the environment's [`GapStats`];
/// * `pairs`: the stored pair states of `snap.surface` (any order); new pairs are appended.
///   It must contain every pair marked `present` and every existing pair of an item in
///   `snap.items`; other pairs of the surface may be left out (they would not change), so
///   a store can load just `present OR item IN (…)` rows.
///
/// Cost: O(pairs passed + μ-history length of the pairs that were removed).
///
/// **Out of order**: a snapshot older than the newest applied snapshot of the same surface
/// is *not applied here*: the models, the clock's time and the gap statistics stay as they
/// were, only `clock.stale` is incremented, and `applied` is false. A caller that keeps
/// the surface's history applies it with [`super::rebuild_surface`] (exact: the result
/// equals in-order ingestion). A snapshot at the same millisecond as the newest one is
/// applied. Duplicate item names in `snap.items` count once.
///
/// Errors (nothing is changed): a pair or clock that belongs to another surface, two
/// states for the same item, an empty surface or item name.
pub fn apply_snapshot(
    clock: &mut SurfaceClock,
    gaps: &mut GapStats,
    pairs: &mut Vec<PairState>,
    snap: &Snapshot,
    sampler: &dyn RemovalSampler,
    mode: UpdateMode,
) -> Result<SnapshotOutcome, SearchError> {
    validate_snapshot(clock, pairs, snap)?;
    Ok(apply_validated(
        clock, gaps, pairs, snap, sampler, mode, None,
    ))
}

/// [`apply_snapshot`] for callers that guarantee the pairs all belong to `snap.surface`
/// with one state per item (the in-memory [`super::Environment`] keeps that invariant by
/// construction); skips the O(n log n) duplicate check and visits only `candidates`
/// (indices of every present pair and of every existing pair of a seen item), so the
/// cost is O(items on the surface), not O(pairs ever seen there).
pub(crate) fn apply_snapshot_trusted(
    clock: &mut SurfaceClock,
    gaps: &mut GapStats,
    pairs: &mut Vec<PairState>,
    snap: &Snapshot,
    sampler: &dyn RemovalSampler,
    mode: UpdateMode,
    candidates: &[usize],
) -> Result<SnapshotOutcome, SearchError> {
    if snap.items.iter().any(String::is_empty) {
        return Err(SearchError::EmptyName("item"));
    }
    if clock.surface != snap.surface {
        return Err(SearchError::WrongSurface {
            expected: snap.surface.clone(),
            found: clock.surface.clone(),
        });
    }
    Ok(apply_validated(
        clock,
        gaps,
        pairs,
        snap,
        sampler,
        mode,
        Some(candidates),
    ))
}

pub(crate) fn apply_validated(
    clock: &mut SurfaceClock,
    gaps: &mut GapStats,
    pairs: &mut Vec<PairState>,
    snap: &Snapshot,
    sampler: &dyn RemovalSampler,
    mode: UpdateMode,
    candidates: Option<&[usize]>,
) -> SnapshotOutcome {
    if clock.last_snapshot.is_some_and(|last| snap.time < last) {
        clock.stale += 1;
        return SnapshotOutcome {
            applied: false,
            changed: vec![],
            created: vec![],
            removals: vec![],
        };
    }
    let learn = mode == UpdateMode::Learn;
    let t_c = snap.time;
    let mut seen: Vec<&str> = snap.items.iter().map(String::as_str).collect();
    seen.sort_unstable();
    seen.dedup();

    let mut changed = Vec::new();
    let mut removals = Vec::new();
    let mut matched = vec![false; seen.len()];
    let mut visit = |idx: usize, pair: &mut PairState| {
        if let Ok(k) = seen.binary_search(&pair.item.as_str()) {
            matched[k] = true;
            pair.record_sighting(t_c, learn);
            changed.push(idx);
        } else if pair.present {
            pair.present = false;
            let t_f = if learn {
                let z = sampler.standard_normal(&pair.item, &pair.surface, t_c);
                let t_f = removal_sample(pair.first_seen, pair.last_seen, t_c, z);
                pair.fold_removal(t_f);
                Some(t_f)
            } else {
                None
            };
            removals.push(Removal {
                item: pair.item.clone(),
                surface: pair.surface.clone(),
                t_f,
                mu: t_f.map(|_| pair.mu),
            });
            changed.push(idx);
        }
    };
    match candidates {
        None => {
            for (idx, pair) in pairs.iter_mut().enumerate() {
                visit(idx, pair);
            }
        }
        Some(c) => {
            for &idx in c {
                visit(idx, &mut pairs[idx]);
            }
        }
    }
    let mut created = Vec::new();
    for (k, item) in seen.iter().enumerate() {
        if !matched[k] {
            let mut pair = PairState::new(item, &snap.surface, t_c);
            pair.record_sighting(t_c, learn);
            created.push(pairs.len());
            pairs.push(pair);
        }
    }
    clock.last_snapshot = Some(t_c);
    clock.snapshots += 1;
    gaps.record(t_c);
    SnapshotOutcome {
        applied: true,
        changed,
        created,
        removals,
    }
}

fn validate_snapshot(
    clock: &SurfaceClock,
    pairs: &[PairState],
    snap: &Snapshot,
) -> Result<(), SearchError> {
    if snap.surface.is_empty() {
        return Err(SearchError::EmptyName("surface"));
    }
    if snap.items.iter().any(String::is_empty) {
        return Err(SearchError::EmptyName("item"));
    }
    if clock.surface != snap.surface {
        return Err(SearchError::WrongSurface {
            expected: snap.surface.clone(),
            found: clock.surface.clone(),
        });
    }
    let mut items: Vec<&str> = Vec::with_capacity(pairs.len());
    for p in pairs {
        if p.surface != snap.surface {
            return Err(SearchError::WrongSurface {
                expected: snap.surface.clone(),
                found: p.surface.clone(),
            });
        }
        items.push(&p.item);
    }
    items.sort_unstable();
    if let Some(w) = items.windows(2).find(|w| w[0] == w[1]) {
        return Err(SearchError::DuplicatePair(w[0].to_string()));
    }
    Ok(())
}

/// What [`robot_moved`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct MoveOutcome {
    /// The exact removal folded into the `from` pair; `None` when the item was not marked
    /// present there (its arrival time is unknown, so there is no duration to learn).
    pub removal: Option<Removal>,
    /// True when the destination pair was created.
    pub created: bool,
}

/// The robot moved `item` itself from `from` to `to` at `time`: the removal time is known,
/// so μ on `from` is updated with the exact t_f = time − t_s (no sampling), the item is
/// marked gone there, and it is marked present (seen) on `to` at `time`.
///
/// `from_pair` is the stored state of (item, from) if any; `to_pair` that of (item, to) —
/// `None` creates it (returned in the second slot). The surface clocks are not touched: a
/// move is not an observation of the whole surface. Errors (nothing changed): `from == to`,
/// a state of the wrong pair, a time before the last sighting on either surface.
pub fn robot_moved(
    item: &str,
    from: &str,
    to: &str,
    time: Millis,
    from_pair: Option<&mut PairState>,
    to_pair: Option<&mut PairState>,
) -> Result<(MoveOutcome, Option<PairState>), SearchError> {
    if item.is_empty() || from.is_empty() || to.is_empty() {
        return Err(SearchError::EmptyName("item or surface"));
    }
    if from == to {
        return Err(SearchError::SameSurface(from.to_string()));
    }
    for (p, s) in [(from_pair.as_deref(), from), (to_pair.as_deref(), to)] {
        if let Some(p) = p {
            if p.item != item || p.surface != s {
                return Err(SearchError::WrongPair {
                    expected: format!("{item}@{s}"),
                    found: format!("{}@{}", p.item, p.surface),
                });
            }
            if time < p.last_seen {
                return Err(SearchError::BeforeLastSeen {
                    time,
                    last_seen: p.last_seen,
                });
            }
        }
    }
    let removal = match from_pair {
        Some(p) if p.present => {
            let t_f = p.move_off(time);
            Some(Removal {
                item: item.to_string(),
                surface: from.to_string(),
                t_f: Some(t_f),
                mu: Some(p.mu),
            })
        }
        _ => None,
    };
    match to_pair {
        Some(p) => {
            p.record_sighting(time, true);
            Ok((
                MoveOutcome {
                    removal,
                    created: false,
                },
                None,
            ))
        }
        None => {
            let mut p = PairState::new(item, to, time);
            p.record_sighting(time, true);
            Ok((
                MoveOutcome {
                    removal,
                    created: true,
                },
                Some(p),
            ))
        }
    }
}
