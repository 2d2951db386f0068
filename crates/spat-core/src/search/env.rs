//! An in-memory environment: the same per-pair functions the service calls, held in maps.
//! Used by the experiments, the benchmark, replay and the tests; it is also the reference
//! the stored state must equal after a replay.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::SearchError;
use super::late::{SurfaceEvent, rebuild_surface};
use super::model::{Millis, PairState, RemovalSampler, SeededSampler};
use super::query::{QueryContext, SearchOptions, Strategy, Suggestion, suggest_with};
use super::update::{
    GapStats, MoveOutcome, Snapshot, SnapshotOutcome, SurfaceClock, UpdateMode,
    apply_snapshot_trusted, robot_moved,
};

/// Everything a service stores for one environment, in one value. The lookup indices are
/// not serialised: call [`Environment::reindex`] after deserialising.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Environment {
    /// Seed of the removal-time draws ([`SeededSampler`]).
    pub seed: u64,
    /// Surfaces, in the order given.
    pub surfaces: Vec<String>,
    /// Known items; `None` accepts any item name.
    pub items: Option<Vec<String>>,
    pub gaps: GapStats,
    /// One clock per surface, same order as `surfaces`.
    pub clocks: Vec<SurfaceClock>,
    /// Pair states per surface, same order as `surfaces`.
    pub pairs: Vec<Vec<PairState>>,
    /// Per surface, every applied event in arrival order, kept only after
    /// [`Environment::keep_history`]: then a late snapshot is applied by replaying its
    /// surface in time order ([`super::rebuild_surface`]) instead of being refused.
    #[serde(default)]
    pub history: Option<Vec<Vec<SurfaceEvent>>>,
    #[serde(skip)]
    surface_index: HashMap<String, usize>,
    /// item → (surface index, index in `pairs[surface]`).
    #[serde(skip)]
    item_index: HashMap<String, Vec<(usize, usize)>>,
    /// Per surface: item → index in `pairs[surface]`.
    #[serde(skip)]
    pair_of: Vec<HashMap<String, usize>>,
    /// Per surface: indices of the pairs marked present.
    #[serde(skip)]
    present: Vec<Vec<usize>>,
}

impl Environment {
    /// An empty environment. Errors on duplicate or empty surface names.
    pub fn new(
        seed: u64,
        surfaces: &[&str],
        items: Option<&[&str]>,
    ) -> Result<Environment, SearchError> {
        let mut env = Environment {
            seed,
            surfaces: surfaces.iter().map(|s| s.to_string()).collect(),
            items: items.map(|v| {
                let mut v: Vec<String> = v.iter().map(|s| s.to_string()).collect();
                v.sort();
                v
            }),
            gaps: GapStats::default(),
            clocks: surfaces.iter().map(|s| SurfaceClock::new(s)).collect(),
            pairs: vec![Vec::new(); surfaces.len()],
            history: None,
            surface_index: HashMap::new(),
            item_index: HashMap::new(),
            pair_of: vec![HashMap::new(); surfaces.len()],
            present: vec![Vec::new(); surfaces.len()],
        };
        for (k, s) in surfaces.iter().enumerate() {
            if s.is_empty() {
                return Err(SearchError::EmptyName("surface"));
            }
            if env.surface_index.insert(s.to_string(), k).is_some() {
                return Err(SearchError::DuplicateSurface(s.to_string()));
            }
        }
        Ok(env)
    }

    /// Rebuilds the skipped indices after deserialisation.
    pub fn reindex(&mut self) {
        self.surface_index = self
            .surfaces
            .iter()
            .enumerate()
            .map(|(k, s)| (s.clone(), k))
            .collect();
        self.item_index.clear();
        self.pair_of = vec![HashMap::new(); self.surfaces.len()];
        for (s, ps) in self.pairs.iter().enumerate() {
            for (k, p) in ps.iter().enumerate() {
                self.item_index
                    .entry(p.item.clone())
                    .or_default()
                    .push((s, k));
                self.pair_of[s].insert(p.item.clone(), k);
            }
        }
        self.present = (0..self.surfaces.len())
            .map(|s| self.present_of(s))
            .collect();
    }

    fn present_of(&self, s: usize) -> Vec<usize> {
        (0..self.pairs[s].len())
            .filter(|&k| self.pairs[s][k].present)
            .collect()
    }

    /// From now on keep every applied event, so that late snapshots are replayed in time
    /// order (exact, see [`super::late`]) rather than refused. Call it on a fresh
    /// environment: events applied before are not in the history.
    pub fn keep_history(&mut self) {
        if self.history.is_none() {
            self.history = Some(vec![Vec::new(); self.surfaces.len()]);
        }
    }

    /// Replays snapshots (in arrival order) into a fresh environment: the reference the
    /// incrementally maintained state must equal.
    pub fn replay<'a>(
        seed: u64,
        surfaces: &[&str],
        items: Option<&[&str]>,
        snapshots: impl IntoIterator<Item = &'a Snapshot>,
    ) -> Result<Environment, SearchError> {
        let mut env = Environment::new(seed, surfaces, items)?;
        for s in snapshots {
            env.ingest(s)?;
        }
        Ok(env)
    }

    pub fn surface_id(&self, surface: &str) -> Result<usize, SearchError> {
        self.surface_index
            .get(surface)
            .copied()
            .ok_or_else(|| SearchError::UnknownSurface(surface.to_string()))
    }

    fn check_item(&self, item: &str) -> Result<(), SearchError> {
        match &self.items {
            Some(items) if items.binary_search_by(|i| i.as_str().cmp(item)).is_err() => {
                Err(SearchError::UnknownItem(item.to_string()))
            }
            _ => Ok(()),
        }
    }

    /// Alg. 5 for one snapshot ([`super::apply_snapshot`] with the environment's sampler).
    pub fn ingest(&mut self, snap: &Snapshot) -> Result<SnapshotOutcome, SearchError> {
        self.ingest_with(snap, &SeededSampler { seed: self.seed }, UpdateMode::Learn)
    }

    /// [`Self::ingest`] with an explicit sampler and mode. Unknown surface or item → error,
    /// nothing changed.
    pub fn ingest_with(
        &mut self,
        snap: &Snapshot,
        sampler: &dyn RemovalSampler,
        mode: UpdateMode,
    ) -> Result<SnapshotOutcome, SearchError> {
        let s = self.surface_id(&snap.surface)?;
        for i in &snap.items {
            self.check_item(i)?;
        }
        if snap.items.iter().any(String::is_empty) {
            return Err(SearchError::EmptyName("item"));
        }
        // With a history, a snapshot older than a robot move touching its surface is late
        // as well: applied in place it would undo the move (e.g. mark the moved item gone).
        let moved_after = self.history.as_ref().is_some_and(|h| {
            h[s].iter().any(|e| {
                matches!(
                    e,
                    SurfaceEvent::MovedOff { .. } | SurfaceEvent::MovedOn { .. }
                ) && snap.time < e.time()
            })
        });
        let late = moved_after
            || self.clocks[s]
                .last_snapshot
                .is_some_and(|last| snap.time < last);
        if late && let Some(history) = &mut self.history {
            history[s].push(SurfaceEvent::Observed {
                snapshot: snap.clone(),
                mode,
            });
            let (clock, pairs) = rebuild_surface(
                &snap.surface,
                &history[s],
                sampler,
                self.clocks[s].stale + 1,
            )?;
            self.gaps = gaps_of(history);
            self.clocks[s] = clock;
            self.pairs[s] = pairs;
            self.reindex();
            return Ok(SnapshotOutcome {
                applied: true,
                changed: (0..self.pairs[s].len()).collect(),
                created: vec![],
                removals: vec![],
            });
        }
        let prev_newest = self.gaps.last_time;
        let mut candidates = std::mem::take(&mut self.present[s]);
        let n_present = candidates.len();
        for i in &snap.items {
            if let Some(&k) = self.pair_of[s].get(i.as_str())
                && !candidates[..n_present].contains(&k)
            {
                candidates.push(k);
            }
        }
        candidates[n_present..].sort_unstable();
        let extra_start = n_present;
        let mut w = extra_start;
        for r in extra_start..candidates.len() {
            if r == extra_start || candidates[r] != candidates[w - 1] {
                candidates[w] = candidates[r];
                w += 1;
            }
        }
        candidates.truncate(w);
        let out = apply_snapshot_trusted(
            &mut self.clocks[s],
            &mut self.gaps,
            &mut self.pairs[s],
            snap,
            sampler,
            mode,
            &candidates,
        );
        let out = match out {
            Ok(out) => out,
            Err(e) => {
                self.present[s] = candidates;
                return Err(e);
            }
        };
        for &k in &out.created {
            let item = self.pairs[s][k].item.clone();
            self.item_index
                .entry(item.clone())
                .or_default()
                .push((s, k));
            self.pair_of[s].insert(item, k);
        }
        if out.applied
            && let Some(history) = &mut self.history
        {
            history[s].push(SurfaceEvent::Observed {
                snapshot: snap.clone(),
                mode,
            });
            // Another surface already saw a newer snapshot: the TP Random range is over
            // consecutive snapshots in time order.
            if prev_newest.is_some_and(|p| snap.time < p) {
                self.gaps = gaps_of(history);
            }
        }
        if out.applied {
            let ps = &self.pairs[s];
            candidates.extend_from_slice(&out.created);
            candidates.retain(|&k| ps[k].present);
        } else {
            candidates.truncate(n_present);
        }
        self.present[s] = candidates;
        Ok(out)
    }

    /// The robot moved `item` from `from` to `to` at `time` ([`robot_moved`]).
    pub fn robot_moved(
        &mut self,
        item: &str,
        from: &str,
        to: &str,
        time: Millis,
    ) -> Result<MoveOutcome, SearchError> {
        self.check_item(item)?;
        let f = self.surface_id(from)?;
        let t = self.surface_id(to)?;
        let fi = self.pair_index(item, f);
        let ti = self.pair_index(item, t);
        // Two disjoint mutable borrows (f != t is checked by robot_moved; guard anyway).
        if f == t {
            return Err(SearchError::SameSurface(from.to_string()));
        }
        let (a, b) = if f < t {
            let (lo, hi) = self.pairs.split_at_mut(t);
            (&mut lo[f], &mut hi[0])
        } else {
            let (lo, hi) = self.pairs.split_at_mut(f);
            (&mut hi[0], &mut lo[t])
        };
        let (out, created) = robot_moved(
            item,
            from,
            to,
            time,
            fi.map(|k| &mut a[k]),
            ti.map(|k| &mut b[k]),
        )?;
        if let Some(history) = &mut self.history {
            history[f].push(SurfaceEvent::MovedOff {
                item: item.to_string(),
                time,
            });
            history[t].push(SurfaceEvent::MovedOn {
                item: item.to_string(),
                time,
            });
        }
        if let Some(p) = created {
            b.push(p);
            let k = b.len() - 1;
            self.item_index
                .entry(item.to_string())
                .or_default()
                .push((t, k));
            self.pair_of[t].insert(item.to_string(), k);
        }
        self.present[f] = self.present_of(f);
        self.present[t] = self.present_of(t);
        Ok(out)
    }

    fn pair_index(&self, item: &str, surface: usize) -> Option<usize> {
        self.pair_of[surface].get(item).copied()
    }

    /// The state of one pair.
    pub fn pair(&self, item: &str, surface: &str) -> Option<&PairState> {
        let s = self.surface_index.get(surface).copied()?;
        self.pair_index(item, s).map(|k| &self.pairs[s][k])
    }

    /// Every state of `item`.
    pub fn item_pairs<'a>(&'a self, item: &str) -> impl Iterator<Item = &'a PairState> + 'a {
        self.item_index
            .get(item)
            .into_iter()
            .flatten()
            .map(move |&(s, k)| &self.pairs[s][k])
    }

    /// Ranks the surfaces for `item` at `at`.
    pub fn suggest(
        &self,
        item: &str,
        at: Millis,
        strategy: Strategy,
        seed: u64,
    ) -> Result<Suggestion, SearchError> {
        self.check_item(item)?;
        let ctx = QueryContext {
            strategy,
            seed,
            gaps: &self.gaps,
            clocks: &self.clocks,
        };
        let opts = SearchOptions {
            env_seed: self.seed,
            limit: None,
        };
        suggest_with(item, at, &self.surfaces, self.item_pairs(item), &ctx, &opts)
    }

    /// Only the argmax of [`Self::suggest`], without building the full answer's strings
    /// when the caller just needs the winner.
    pub fn best(&self, item: &str, at: Millis, strategy: Strategy, seed: u64) -> Option<String> {
        self.suggest(item, at, strategy, seed).ok()?.suggestion
    }
}

/// The TP Random range over every observation in a history, in time order.
fn gaps_of(history: &[Vec<SurfaceEvent>]) -> GapStats {
    let times: Vec<Millis> = history
        .iter()
        .flatten()
        .filter_map(|e| match e {
            SurfaceEvent::Observed { snapshot, .. } => Some(snapshot.time),
            _ => None,
        })
        .collect();
    GapStats::from_times(&times)
}
