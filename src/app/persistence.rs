//! Glue between snapshot ingestion and the persistence models of `spat_core::search`.
//!
//! # What is stored
//! * `environments.stats`: one [`EnvStats`] JSON: the TP Random gap statistics, one
//!   [`SurfaceClock`] per surface (created on the first snapshot of the surface) and the
//!   time of the newest applied robot move per surface;
//! * `persistence_pairs.state`: one [`PairState`] per (item, surface) pair, in the compact
//!   form of [`super::stored_pair`].
//!
//! Both are written by the update closures below, which the store runs inside the write
//! transaction of the snapshot (or robot move) they belong to.
//!
//! # Order
//! Observations (single snapshots, sweeps, bulk lines) go through [`BatchModel`]: one
//! that is not older than the newest applied record (observation or robot move) of its
//! surface is folded in by Alg. 5 ([`apply_snapshot`], learned or only tracked, as the
//! stored `learn` column says); a late one makes its surface be rebuilt from the stored
//! history in time order ([`spat_core::search::rebuild_surface`]), so the models always
//! equal in-order ingestion. An observation's `out_of_order` flag says only that it
//! arrived late. A robot move is applied ([`robot_moved`], exact removal time) unless it
//! is older than the newest applied observation or move of its `from` or `to` surface;
//! such a move is stored with `out_of_order = true` and changes nothing but the surface
//! clock's `stale` count, so for moves the flag says exactly which are in the models.
//! Replaying every observation and the unflagged moves in arrival (id) order through the
//! library ([`spat_core::search::Environment`] with
//! [`spat_core::search::Environment::keep_history`]) gives the stored pair states.
//!
//! A robot move is stored as a snapshot record of kind [`ROBOT_MOVE`] with
//! `surface = from` and `items = [item, to]` ([`decode_move`]).

use crate::store::{
    EnvironmentRecord, HistoryEvent, HistoryNeed, NewObservation, NewSnapshot, ObservationInput,
    ObservationModel, ObservationOutput, PersistenceInput, PersistenceOutput, PersistenceUpdate,
    SnapshotRecord, StoredPair,
};
use serde::{Deserialize, Serialize};
use spat_core::search::{
    GapStats, Millis, MoveOutcome, PairState, SearchError, SeededSampler, Snapshot,
    SnapshotOutcome, SurfaceClock, SurfaceEvent, TimeNeighbors, UpdateMode, apply_snapshot,
    rebuild_surface, robot_moved,
};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::{Arc, Mutex};
use utoipa::ToSchema;

/// Snapshot kind of an observation.
pub const OBSERVATION: &str = "observation";
/// Snapshot kind of an item the robot moved itself.
pub const ROBOT_MOVE: &str = "robot_move";

/// Environment-level model state (the `stats` JSON of an environment).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct EnvStats {
    #[serde(default)]
    pub gaps: GapStats,
    /// Surface → clock (newest applied observation, applied and stale counts).
    #[serde(default)]
    pub clocks: BTreeMap<String, SurfaceClock>,
    /// Surface → time of the newest applied robot move from or to it.
    #[serde(default)]
    pub moves: BTreeMap<String, Millis>,
}

impl EnvStats {
    pub fn parse(json: &str) -> Result<EnvStats, String> {
        serde_json::from_str(json).map_err(|e| format!("stored model statistics: {e}"))
    }

    /// The clock of a surface (a fresh one if it has none yet).
    pub fn clock(&self, surface: &str) -> SurfaceClock {
        self.clocks
            .get(surface)
            .cloned()
            .unwrap_or_else(|| SurfaceClock::new(surface))
    }

    /// Clocks in the order of `surfaces`.
    pub fn clocks_of(&self, surfaces: &[String]) -> Vec<SurfaceClock> {
        surfaces.iter().map(|s| self.clock(s)).collect()
    }

    /// Newest applied record (observation or move) touching `surface`.
    pub fn newest(&self, surface: &str) -> Option<Millis> {
        let c = self.clocks.get(surface).and_then(|c| c.last_snapshot);
        let m = self.moves.get(surface).copied();
        c.max(m)
    }
}

/// Environment-level model state of a new environment.
pub fn initial_stats() -> String {
    serde_json::to_string(&EnvStats::default()).unwrap_or_else(|_| "{}".into())
}

/// Decodes stored pair rows ([`super::stored_pair`]); a state in the named form it was
/// stored in before must name its row's pair.
pub fn decode_pairs(rows: &[StoredPair]) -> Result<Vec<PairState>, String> {
    rows.iter()
        .map(|r| super::stored_pair::decode(&r.item, &r.surface, &r.state))
        .collect()
}

/// Decoded pair states by the stored text they were decoded from (or encoded to), so an
/// unchanged row is not parsed again: a sweep reads every pair of the surfaces it covers,
/// and parsing their JSON (two 96-bin time-of-day arrays and the μ estimates each) was
/// the largest part of its CPU after SQLite's own (docs/design.md, "A snapshot").
///
/// A hit needs the same environment, item and surface *and* byte-identical stored text,
/// and decoding is a pure function of the text, so the memo can never give a state the
/// row does not hold; an entry written for a transaction that then rolled back only stops
/// matching. Entries written from [`encode`] rely on the round trip of the stored form
/// being exact (the property tests of [`super::stored_pair`]). Bounded by
/// [`PairMemo::KEPT`] entries.
#[derive(Default)]
pub struct PairMemo {
    entries: Mutex<HashMap<u64, MemoEntry>>,
}

struct MemoEntry {
    environment_id: i64,
    text: Box<str>,
    state: PairState,
}

impl PairMemo {
    /// At most this many states are kept (a state with its text is a few KB).
    pub const KEPT: usize = 2048;

    fn slot(environment_id: i64, item: &str, surface: &str) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (environment_id, item, surface).hash(&mut h);
        h.finish()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<u64, MemoEntry>> {
        self.entries.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// [`decode_pairs`] of environment `environment_id`'s rows, through the memo.
    pub fn decode(
        &self,
        environment_id: i64,
        rows: &[StoredPair],
    ) -> Result<Vec<PairState>, String> {
        let mut out: Vec<Option<PairState>> = Vec::with_capacity(rows.len());
        {
            let memo = self.lock();
            for r in rows {
                let hit = memo
                    .get(&Self::slot(environment_id, &r.item, &r.surface))
                    .filter(|e| {
                        e.environment_id == environment_id
                            && *e.text == *r.state
                            && e.state.item == r.item
                            && e.state.surface == r.surface
                    })
                    .map(|e| e.state.clone());
                out.push(hit);
            }
        }
        let mut decoded = Vec::with_capacity(rows.len());
        for (r, hit) in rows.iter().zip(out) {
            match hit {
                Some(p) => decoded.push(p),
                None => {
                    let p = decode_pairs(std::slice::from_ref(r))?
                        .pop()
                        .ok_or("a stored state decoded to nothing")?;
                    self.remember(environment_id, &r.state, &p);
                    decoded.push(p);
                }
            }
        }
        Ok(decoded)
    }

    /// Notes that `text` is the stored text of `state` in environment `environment_id`.
    pub fn remember(&self, environment_id: i64, text: &str, state: &PairState) {
        let slot = Self::slot(environment_id, &state.item, &state.surface);
        let mut memo = self.lock();
        if memo.len() >= Self::KEPT && !memo.contains_key(&slot) {
            // Any entry: which one goes matters little, and this stays O(1) amortised.
            if let Some(&k) = memo.keys().next() {
                memo.remove(&k);
            }
        }
        memo.insert(
            slot,
            MemoEntry {
                environment_id,
                text: text.into(),
                state: state.clone(),
            },
        );
    }

    /// States kept now.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

fn encode(p: &PairState) -> Result<StoredPair, String> {
    let state = super::stored_pair::encode(p)?;
    Ok(StoredPair {
        item: p.item.clone(),
        surface: p.surface.clone(),
        state,
    })
}

fn stats_json(stats: &EnvStats) -> Result<String, String> {
    serde_json::to_string(stats).map_err(|e| e.to_string())
}

/// Alg. 5 for one observation, in place (`pairs`: stored states of `snap.surface`), for
/// the single-record path the demo loader uses (observations in time order). Older than
/// the surface's newest observation or move → not applied, only the clock's `stale`
/// count changes; the service's own path is [`BatchModel`], which replays instead.
pub fn apply_observation(
    stats: &mut EnvStats,
    pairs: &mut Vec<PairState>,
    snap: &Snapshot,
    seed: u64,
) -> Result<SnapshotOutcome, SearchError> {
    let mut clock = stats.clock(&snap.surface);
    let fenced = stats
        .moves
        .get(&snap.surface)
        .is_some_and(|&m| snap.time < m);
    let out = if fenced {
        clock.stale += 1;
        SnapshotOutcome {
            applied: false,
            changed: vec![],
            created: vec![],
            removals: vec![],
        }
    } else {
        apply_snapshot(
            &mut clock,
            &mut stats.gaps,
            pairs,
            snap,
            &SeededSampler { seed },
            UpdateMode::Learn,
        )?
    };
    stats.clocks.insert(snap.surface.clone(), clock);
    Ok(out)
}

/// The exact update of a robot move, in place. `Ok(None)` when the move is out of order
/// (nothing changed but the `from` clock's stale count); otherwise the outcome, with the
/// created destination state pushed onto `to_pairs`.
#[allow(clippy::too_many_arguments)]
pub fn apply_move(
    stats: &mut EnvStats,
    from_pair: Option<&mut PairState>,
    to_pair: Option<&mut PairState>,
    item: &str,
    from: &str,
    to: &str,
    time: Millis,
) -> Result<(Option<MoveOutcome>, Option<PairState>), SearchError> {
    let stale = [from, to]
        .iter()
        .any(|s| stats.newest(s).is_some_and(|n| time < n));
    if stale {
        let mut clock = stats.clock(from);
        clock.stale += 1;
        stats.clocks.insert(from.to_string(), clock);
        return Ok((None, None));
    }
    let (out, created) = robot_moved(item, from, to, time, from_pair, to_pair)?;
    for s in [from, to] {
        let m = stats.moves.entry(s.to_string()).or_insert(time);
        *m = (*m).max(time);
    }
    Ok((Some(out), created))
}

/// The model update a snapshot triggers, run inside its transaction.
pub fn snapshot_update(env: &EnvironmentRecord, snap: &NewSnapshot) -> PersistenceUpdate {
    let seed = env.seed as u64;
    let snapshot = Snapshot {
        surface: snap.surface.clone(),
        time: snap.observed_at,
        items: snap.items.clone(),
    };
    Box::new(move |input: PersistenceInput| {
        let mut stats = EnvStats::parse(&input.stats)?;
        let mut pairs = decode_pairs(&input.pairs)?;
        let out = apply_observation(&mut stats, &mut pairs, &snapshot, seed)
            .map_err(|e| e.to_string())?;
        let written = out
            .changed
            .iter()
            .chain(&out.created)
            .map(|&k| encode(&pairs[k]))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PersistenceOutput {
            stats: stats_json(&stats)?,
            pairs: written,
            out_of_order: !out.applied,
        })
    })
}

/// The stored record of a robot move.
pub fn move_snapshot(
    item: &str,
    from: &str,
    to: &str,
    time: Millis,
    idempotency_key: Option<String>,
) -> NewSnapshot {
    NewSnapshot {
        surface: from.to_string(),
        observed_at: time,
        items: vec![item.to_string(), to.to_string()],
        kind: ROBOT_MOVE.into(),
        idempotency_key,
    }
}

/// `(item, from, to)` of a stored robot-move record.
pub fn decode_move(rec: &SnapshotRecord) -> Option<(&str, &str, &str)> {
    match (rec.kind.as_str(), rec.items.as_slice()) {
        (ROBOT_MOVE, [item, to]) => Some((item, &rec.surface, to)),
        _ => None,
    }
}

/// Where a move update leaves what it did (the closure runs inside the store).
pub type MoveSlot = Arc<Mutex<Option<MoveOutcome>>>;

/// The exact update of a robot move, run inside the transaction that stores its record
/// (touched surfaces: `[from, to]`). What it did is left in `slot`.
pub fn move_update(
    item: &str,
    from: &str,
    to: &str,
    time: Millis,
    slot: MoveSlot,
) -> PersistenceUpdate {
    let (item, from, to) = (item.to_string(), from.to_string(), to.to_string());
    Box::new(move |input: PersistenceInput| {
        let mut stats = EnvStats::parse(&input.stats)?;
        let pairs = decode_pairs(&input.pairs)?;
        let mut from_pair = pairs
            .iter()
            .find(|p| p.item == item && p.surface == from)
            .cloned();
        let mut to_pair = pairs
            .iter()
            .find(|p| p.item == item && p.surface == to)
            .cloned();
        let (out, created) = apply_move(
            &mut stats,
            from_pair.as_mut(),
            to_pair.as_mut(),
            &item,
            &from,
            &to,
            time,
        )
        .map_err(|e| e.to_string())?;
        let applied = out.is_some();
        let mut written = Vec::new();
        if applied {
            for p in from_pair.iter().chain(&to_pair).chain(&created) {
                written.push(encode(p)?);
            }
        }
        *slot.lock().unwrap_or_else(|p| p.into_inner()) = out;
        Ok(PersistenceOutput {
            stats: stats_json(&stats)?,
            pairs: written,
            out_of_order: !applied,
        })
    })
}

/// The persistence-model update of a batch of observations (single snapshots, sweeps and
/// bulk uploads all go through it), on state decoded once per batch.
///
/// In order: an observation not older than the newest applied record (observation or
/// robot move) of its surface is folded in by Alg. 5 ([`apply_snapshot`], learned or only
/// tracked). A surface with a late observation in the batch is instead rebuilt from its
/// own stored events (its observations and the robot moves from or to it; the store
/// loads nothing of the other surfaces) plus the batch's observations of it, in time order
/// ([`spat_core::search::rebuild_surface`]; every draw is seeded by (environment seed,
/// item, surface, t_c), so the replay is exact). An observation older than the
/// environment's newest changes the TP Random range (gaps between consecutive observation
/// times): it is updated from the stored times next to each such observation
/// ([`GapStats::with_times`], two index seeks each), or recomputed from every stored time
/// ([`GapStats::from_times`]) for a batch of many or when a time splits the only gap as
/// long as the largest.
/// Either way the stored state is what in-order ingestion would have given. The stored
/// `out_of_order` flag of an observation then only says that it arrived late.
pub struct BatchModel {
    pub seed: u64,
    pub environment_id: i64,
    /// Where decoded states are looked up and the new ones noted.
    pub memo: Arc<PairMemo>,
    /// The statistics text [`ObservationModel::needs_history`] parsed, with what it parsed
    /// to: `apply` in the same transaction is given the same text and takes these instead
    /// of parsing it again.
    parsed: Mutex<Option<(String, EnvStats)>>,
}

impl BatchModel {
    pub fn new(seed: u64, environment_id: i64, memo: Arc<PairMemo>) -> BatchModel {
        BatchModel {
            seed,
            environment_id,
            memo,
            parsed: Mutex::new(None),
        }
    }

    /// `text` parsed, taken from `parsed` when it is the text parsed there.
    fn stats(&self, text: &str) -> Result<EnvStats, String> {
        let kept = self.parsed.lock().unwrap_or_else(|p| p.into_inner()).take();
        match kept {
            Some((t, stats)) if t == text => Ok(stats),
            _ => EnvStats::parse(text),
        }
    }
}

/// For each fresh observation, whether it is older than the newest applied record of its
/// surface so far (stored, or earlier in the batch): it arrived late. And whether any is
/// older than the newest observation of the whole environment so far, which makes the TP
/// Random range (gaps between consecutive observations in time order) need recomputing.
fn lateness(stats: &EnvStats, fresh: &[&NewObservation]) -> (Vec<bool>, bool) {
    let mut newest: HashMap<&str, Option<Millis>> = HashMap::new();
    let mut env_newest = stats.gaps.last_time;
    let mut gaps_late = false;
    let late = fresh
        .iter()
        .map(|o| {
            let s = o.snapshot.surface.as_str();
            let n = newest.entry(s).or_insert_with(|| stats.newest(s));
            let t = o.snapshot.observed_at;
            let late = n.is_some_and(|n| t < n);
            *n = Some(n.map_or(t, |n| n.max(t)));
            gaps_late |= env_newest.is_some_and(|n| t < n);
            env_newest = Some(env_newest.map_or(t, |n| n.max(t)));
            late
        })
        .collect();
    (late, gaps_late)
}

/// Most observations older than the environment's newest that a batch takes by their
/// stored neighbours ([`GapStats::with_times`]); with more, every stored time is read.
const GAP_SEEKS: usize = 16;

/// The fresh observations' times, in batch order.
fn times_of(fresh: &[&NewObservation]) -> Vec<Millis> {
    fresh.iter().map(|o| o.snapshot.observed_at).collect()
}

fn mode_of(learn: bool) -> UpdateMode {
    if learn {
        UpdateMode::Learn
    } else {
        UpdateMode::TrackOnly
    }
}

fn snapshot_of(o: &NewObservation) -> Snapshot {
    Snapshot {
        surface: o.snapshot.surface.clone(),
        time: o.snapshot.observed_at,
        items: o.snapshot.items.clone(),
    }
}

/// The applied events of `surface` in the stored history, in arrival order: every
/// observation of it (late ones included: they are applied by replay) and every applied
/// robot move from or to it.
fn surface_events(surface: &str, history: &[HistoryEvent]) -> Vec<SurfaceEvent> {
    let mut events = Vec::new();
    for h in history {
        match h.kind.as_str() {
            OBSERVATION if h.surface == surface => events.push(SurfaceEvent::Observed {
                snapshot: Snapshot {
                    surface: h.surface.clone(),
                    time: h.observed_at,
                    items: h.items.clone(),
                },
                mode: mode_of(h.learn),
            }),
            ROBOT_MOVE if !h.out_of_order => {
                if let [item, to] = h.items.as_slice() {
                    if h.surface == surface {
                        events.push(SurfaceEvent::MovedOff {
                            item: item.clone(),
                            time: h.observed_at,
                        });
                    } else if to == surface {
                        events.push(SurfaceEvent::MovedOn {
                            item: item.clone(),
                            time: h.observed_at,
                        });
                    }
                }
            }
            _ => {}
        }
    }
    events
}

impl ObservationModel for BatchModel {
    fn needs_history(&self, text: &str, fresh: &[&NewObservation]) -> Result<HistoryNeed, String> {
        let stats = EnvStats::parse(text)?;
        let (late, gaps_late) = lateness(&stats, fresh);
        let surfaces: BTreeSet<&str> = fresh
            .iter()
            .zip(&late)
            .filter(|(_, l)| **l)
            .map(|(o, _)| o.snapshot.surface.as_str())
            .collect();
        // The TP Random range takes a late time from its stored neighbours (two index seeks
        // each) while there are few; a history upload reads every stored time instead.
        let mut inside: Vec<i64> = Vec::new();
        if gaps_late {
            inside = fresh
                .iter()
                .map(|o| o.snapshot.observed_at)
                .filter(|&t| stats.gaps.last_time.is_some_and(|newest| t < newest))
                .collect::<BTreeSet<_>>()
                .into_iter()
                .collect();
        }
        let times = inside.len() > GAP_SEEKS;
        let need = HistoryNeed {
            surfaces: surfaces.into_iter().map(str::to_string).collect(),
            times,
            gap_neighbors: if times { Vec::new() } else { inside },
        };
        *self.parsed.lock().unwrap_or_else(|p| p.into_inner()) = Some((text.to_string(), stats));
        Ok(need)
    }

    fn needs_times(
        &self,
        text: &str,
        fresh: &[&NewObservation],
        neighbors: &[TimeNeighbors],
    ) -> Result<bool, String> {
        let parsed = self.parsed.lock().unwrap_or_else(|p| p.into_inner());
        let gaps = match &*parsed {
            Some((t, stats)) if t == text => stats.gaps.clone(),
            _ => EnvStats::parse(text)?.gaps,
        };
        drop(parsed);
        Ok(gaps.with_times(&times_of(fresh), neighbors).is_none())
    }

    fn apply(&self, input: ObservationInput<'_>) -> Result<ObservationOutput, String> {
        let mut stats = self.stats(&input.stats)?;
        let (late, gaps_late) = lateness(&stats, &input.fresh);
        let stored_gaps = gaps_late.then(|| stats.gaps.clone());
        let late_surfaces: BTreeSet<&str> = input
            .fresh
            .iter()
            .zip(&late)
            .filter(|(_, l)| **l)
            .map(|(o, _)| o.snapshot.surface.as_str())
            .collect();
        let mut by_surface: BTreeMap<String, Vec<PairState>> = BTreeMap::new();
        for p in self.memo.decode(self.environment_id, &input.pairs)? {
            by_surface.entry(p.surface.clone()).or_default().push(p);
        }
        let sampler = SeededSampler { seed: self.seed };
        let mut dirty: BTreeSet<(String, usize)> = BTreeSet::new();
        for o in &input.fresh {
            let surface = o.snapshot.surface.as_str();
            if late_surfaces.contains(surface) {
                // Its surface is rebuilt below; the environment's gap statistics still
                // take its time here, in batch order, unless they are rebuilt too.
                if !gaps_late {
                    stats.gaps.record(o.snapshot.observed_at);
                }
                continue;
            }
            let pairs = by_surface.entry(surface.to_string()).or_default();
            let mut clock = stats.clock(surface);
            let out = apply_snapshot(
                &mut clock,
                &mut stats.gaps,
                pairs,
                &snapshot_of(o),
                &sampler,
                mode_of(o.learn),
            )
            .map_err(|e| e.to_string())?;
            stats.clocks.insert(surface.to_string(), clock);
            for k in out.changed.into_iter().chain(out.created) {
                dirty.insert((surface.to_string(), k));
            }
        }
        if !late_surfaces.is_empty() {
            let history = input
                .history
                .as_deref()
                .ok_or("late observations need the stored history")?;
            for &surface in &late_surfaces {
                let mut events = surface_events(surface, history);
                let mut stale = stats.clock(surface).stale;
                for (o, l) in input.fresh.iter().zip(&late) {
                    if o.snapshot.surface == surface {
                        stale += *l as u64;
                        events.push(SurfaceEvent::Observed {
                            snapshot: snapshot_of(o),
                            mode: mode_of(o.learn),
                        });
                    }
                }
                let (clock, pairs) = rebuild_surface(surface, &events, &sampler, stale)
                    .map_err(|e| e.to_string())?;
                for k in 0..pairs.len() {
                    dirty.insert((surface.to_string(), k));
                }
                stats.clocks.insert(surface.to_string(), clock);
                by_surface.insert(surface.to_string(), pairs);
            }
        }
        if let Some(stored_gaps) = stored_gaps {
            stats.gaps = match input.times.as_deref() {
                Some(stored) => {
                    let times: Vec<Millis> = stored
                        .iter()
                        .copied()
                        .chain(input.fresh.iter().map(|o| o.snapshot.observed_at))
                        .collect();
                    GapStats::from_times(&times)
                }
                None => stored_gaps
                    .with_times(&times_of(&input.fresh), &input.gap_neighbors)
                    .ok_or("late observations need the stored observation times")?,
            };
        }
        let pairs = dirty
            .iter()
            .map(|(s, k)| {
                let p = &by_surface[s][*k];
                let stored = encode(p)?;
                self.memo.remember(self.environment_id, &stored.state, p);
                Ok(stored)
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(ObservationOutput {
            stats: stats_json(&stats)?,
            pairs,
            out_of_order: late,
        })
    }
}

#[cfg(test)]
mod memo_tests {
    use super::*;

    fn stored(p: &PairState) -> StoredPair {
        encode(p).unwrap()
    }

    fn pair(item: &str, surface: &str, t: Millis) -> PairState {
        let mut p = PairState::new(item, surface, t);
        p.observations = 3;
        p.mu = 1234.5;
        p.mu_history = vec![1000.25, 1234.5];
        p.tod = vec![1; 96];
        p
    }

    #[test]
    fn the_memo_gives_what_decoding_gives_and_follows_the_stored_text() {
        let memo = PairMemo::default();
        let a = pair("cup", "shelf", 10);
        let rows = vec![stored(&a), stored(&pair("book", "shelf", 20))];
        let plain = decode_pairs(&rows).unwrap();
        assert_eq!(memo.decode(1, &rows).unwrap(), plain);
        assert_eq!(memo.len(), 2);
        // Hits give the same states.
        assert_eq!(memo.decode(1, &rows).unwrap(), plain);
        // A new text for the pair (another write) is decoded, not served from the memo.
        let mut a2 = a.clone();
        a2.last_seen = 99;
        let rows2 = vec![stored(&a2)];
        assert_eq!(memo.decode(1, &rows2).unwrap(), vec![a2.clone()]);
        // Another environment with the same names shares nothing.
        assert_eq!(memo.decode(2, &rows).unwrap(), plain);
        // What an update remembers is what its text decodes to.
        let mut a3 = a2.clone();
        a3.observations += 1;
        let text = stored(&a3).state;
        memo.remember(1, &text, &a3);
        let row = StoredPair {
            item: "cup".into(),
            surface: "shelf".into(),
            state: text,
        };
        assert_eq!(
            memo.decode(1, std::slice::from_ref(&row)).unwrap(),
            vec![a3]
        );
    }

    #[test]
    fn the_memo_keeps_pairs_apart_and_its_bound() {
        let memo = PairMemo::default();
        let a = pair("cup", "shelf", 10);
        let text = stored(&a).state;
        memo.remember(1, &text, &a);
        // The same text in another pair's row (the stored form names no pair) is that
        // pair's state, as without the memo, never the remembered one.
        let other = StoredPair {
            item: "book".into(),
            surface: "shelf".into(),
            state: text,
        };
        let got = memo.decode(1, std::slice::from_ref(&other)).unwrap();
        assert_eq!(got, decode_pairs(&[other]).unwrap());
        assert_eq!(
            (got[0].item.as_str(), got[0].surface.as_str()),
            ("book", "shelf")
        );
        // A named state (the form stored before) in another pair's row is refused.
        let named = StoredPair {
            item: "book".into(),
            surface: "shelf".into(),
            state: serde_json::to_string(&a).unwrap(),
        };
        assert!(memo.decode(1, &[named]).is_err());
        for k in 0..(PairMemo::KEPT + 10) {
            let p = pair(&format!("item {k}"), "shelf", k as Millis);
            memo.remember(1, &stored(&p).state, &p);
        }
        assert_eq!(memo.len(), PairMemo::KEPT);
    }
}
