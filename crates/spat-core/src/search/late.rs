//! Late (out-of-order) data: rebuild a surface's pair states from its history in time order.
//!
//! Alg. 5 (thesis §7.3) is defined for observations in time order. A snapshot that arrives
//! after a newer one of the same surface cannot be folded in incrementally (the pairs
//! already moved on), but every draw is a deterministic function of (environment seed,
//! item, surface, t_c) ([`super::SeededSampler`]), so replaying the surface's events
//! sorted by time gives exactly the state in-order ingestion would have given.
//!
//! # What the store must keep and call
//! Per surface, every applied event in arrival order: each observation snapshot with the
//! [`UpdateMode`] it was applied with, and each robot move touching the surface (from it:
//! [`SurfaceEvent::MovedOff`], onto it: [`SurfaceEvent::MovedOn`]). When a snapshot is
//! older than the surface clock's `last_snapshot`, call [`rebuild_surface`] inside the
//! snapshot's transaction with that history plus the late snapshot, replace *all* pair
//! rows of the surface with the result, store the returned clock, and recompute the
//! environment's TP Random range with [`super::GapStats::from_times`] over all applied
//! snapshot times. Cost: O(events of the surface × items on it).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::SearchError;
use super::model::{Millis, PairState, RemovalSampler};
use super::update::{GapStats, Snapshot, SurfaceClock, UpdateMode, apply_validated};

/// One stored event of a surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SurfaceEvent {
    /// An observation snapshot of the surface and the mode it was applied with.
    Observed {
        snapshot: Snapshot,
        mode: UpdateMode,
    },
    /// The robot took `item` off the surface at `time` (exact removal).
    MovedOff { item: String, time: Millis },
    /// The robot put `item` on the surface at `time`.
    MovedOn { item: String, time: Millis },
}

impl SurfaceEvent {
    pub fn time(&self) -> Millis {
        match self {
            SurfaceEvent::Observed { snapshot, .. } => snapshot.time,
            SurfaceEvent::MovedOff { time, .. } | SurfaceEvent::MovedOn { time, .. } => *time,
        }
    }
}

/// Replays `events` of `surface` (any order; equal times keep the given order, so pass
/// them in arrival order) into fresh pair states and a fresh clock whose `stale` count is
/// `stale`. Errors (nothing returned): an event's snapshot of another surface, an empty
/// item name.
pub fn rebuild_surface(
    surface: &str,
    events: &[SurfaceEvent],
    sampler: &dyn RemovalSampler,
    stale: u64,
) -> Result<(SurfaceClock, Vec<PairState>), SearchError> {
    if surface.is_empty() {
        return Err(SearchError::EmptyName("surface"));
    }
    let mut order: Vec<usize> = (0..events.len()).collect();
    order.sort_by_key(|&k| events[k].time()); // stable: ties keep arrival order
    let mut clock = SurfaceClock::new(surface);
    let mut gaps = GapStats::default();
    let mut pairs: Vec<PairState> = Vec::new();
    for k in order {
        match &events[k] {
            SurfaceEvent::Observed { snapshot, mode } => {
                if snapshot.surface != surface {
                    return Err(SearchError::WrongSurface {
                        expected: surface.to_string(),
                        found: snapshot.surface.clone(),
                    });
                }
                if snapshot.items.iter().any(String::is_empty) {
                    return Err(SearchError::EmptyName("item"));
                }
                apply_validated(
                    &mut clock, &mut gaps, &mut pairs, snapshot, sampler, *mode, None,
                );
            }
            SurfaceEvent::MovedOff { item, time } => {
                if let Some(p) = pairs.iter_mut().find(|p| &p.item == item)
                    && p.present
                    && *time >= p.last_seen
                {
                    p.move_off(*time);
                }
            }
            SurfaceEvent::MovedOn { item, time } => {
                match pairs.iter_mut().find(|p| &p.item == item) {
                    Some(p) => p.record_sighting(*time, true),
                    None => {
                        let mut p = PairState::new(item, surface, *time);
                        p.record_sighting(*time, true);
                        pairs.push(p);
                    }
                }
            }
        }
    }
    clock.stale = stale;
    Ok((clock, pairs))
}

impl GapStats {
    /// The TP Random range over a set of applied snapshot times (any order): what
    /// [`GapStats::record`] gives when they arrive in time order.
    pub fn from_times(times: &[Millis]) -> GapStats {
        let mut sorted = times.to_vec();
        sorted.sort_unstable();
        let mut g = GapStats::default();
        for t in sorted {
            g.record(t);
        }
        g
    }

    /// `self`, the TP Random range over a set S of times ([`GapStats::from_times`] of S),
    /// with `times` added: `from_times` of S and `times` together, without S itself.
    ///
    /// A time inside S's span splits the gap between its neighbours in S (and those added
    /// before it) in two; `neighbors` gives the neighbours in S of every such time. The
    /// smallest gap is always known afterwards (the two parts are shorter than the gap they
    /// replace), and so is the largest, from `max_gaps`, unless the split gap was the only
    /// one as long as the largest (or that count is unknown). Then, or when a time inside
    /// the span has no entry in `neighbors`, the answer is `None` and S is needed. O(k²) in
    /// the k times.
    pub fn with_times(&self, times: &[Millis], neighbors: &[TimeNeighbors]) -> Option<GapStats> {
        let mut g = self.clone();
        let mut added: Vec<Millis> = Vec::with_capacity(times.len());
        for &t in times {
            // The neighbours of t in S: none above when t is not below S's newest.
            let (mut before, mut after) = match self.last_time {
                Some(newest) if t < newest => {
                    let n = neighbors.iter().find(|n| n.at == t)?;
                    (n.before, n.after)
                }
                newest => (newest, None),
            };
            for &a in &added {
                if a <= t {
                    before = Some(before.map_or(a, |b| b.max(a)));
                } else {
                    after = Some(after.map_or(a, |b| b.min(a)));
                }
            }
            match (before, after) {
                (_, None) => g.record(t),
                (None, Some(s)) => {
                    g.snapshots += 1;
                    g.fold_gap(s - t);
                }
                (Some(p), Some(s)) => {
                    g.snapshots += 1;
                    if t > p {
                        if g.max_gap == Some(s - p) {
                            match g.max_gaps {
                                Some(n) if n > 1 => g.max_gaps = Some(n - 1),
                                _ => return None,
                            }
                        }
                        g.fold_gap(t - p);
                        g.fold_gap(s - t);
                    }
                }
            }
            added.push(t);
        }
        Some(g)
    }
}

/// The nearest stored times around `at` ([`GapStats::with_times`]): the latest at or
/// before it and the earliest after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeNeighbors {
    pub at: Millis,
    pub before: Option<Millis>,
    pub after: Option<Millis>,
}
