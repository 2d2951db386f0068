//! Glue between snapshot ingestion and the persistence models of `spat_core::search`.
//!
//! # What is stored
//! * `environments.stats`: one [`EnvStats`] JSON: the TP Random gap statistics, one
//!   [`SurfaceClock`] per surface (created on the first snapshot of the surface) and the
//!   time of the newest applied robot move per surface;
//! * `persistence_pairs.state`: one [`PairState`] JSON per (item, surface) pair.
//!
//! Both are written by the update closures below, which the store runs inside the write
//! transaction of the snapshot (or robot move) they belong to.
//!
//! # Order
//! An observation is applied (Alg. 5, [`apply_snapshot`]) unless it is older than the
//! newest applied observation of its surface (the library's reading, see
//! [`spat_core::search::apply_snapshot`]) or older than the newest applied robot move touching
//! that surface. A robot move is applied ([`robot_moved`], exact removal time) unless it is
//! older than the newest applied observation or move of its `from` or `to` surface. What is
//! not applied is still stored, with `out_of_order = true`, and changes nothing but the
//! surface clock's `stale` count. So the stored flag says exactly which records the models
//! contain, and replaying the unflagged records in arrival (id) order through the library
//! ([`spat_core::search::Environment::ingest`] / [`spat_core::search::Environment::robot_moved`])
//! gives the stored pair states.
//!
//! A robot move is stored as a snapshot record of kind [`ROBOT_MOVE`] with
//! `surface = from` and `items = [item, to]` ([`decode_move`]).

use crate::store::{
    EnvironmentRecord, NewSnapshot, PersistenceInput, PersistenceOutput, PersistenceUpdate,
    SnapshotRecord, StoredPair,
};
use serde::{Deserialize, Serialize};
use spat_core::search::{
    GapStats, Millis, MoveOutcome, PairState, SearchError, SeededSampler, Snapshot,
    SnapshotOutcome, SurfaceClock, UpdateMode, apply_snapshot, robot_moved,
};
use std::collections::BTreeMap;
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

/// Decodes stored pair rows, checking that each state names its row's pair.
pub fn decode_pairs(rows: &[StoredPair]) -> Result<Vec<PairState>, String> {
    rows.iter()
        .map(|r| {
            let (item, surface, json) = (&r.item, &r.surface, &r.state);
            let p: PairState = serde_json::from_str(json)
                .map_err(|e| format!("stored state of {item}@{surface}: {e}"))?;
            if &p.item != item || &p.surface != surface {
                return Err(format!(
                    "stored state of {item}@{surface} names {}@{}",
                    p.item, p.surface
                ));
            }
            Ok(p)
        })
        .collect()
}

fn encode(p: &PairState) -> Result<StoredPair, String> {
    let state = serde_json::to_string(p).map_err(|e| e.to_string())?;
    Ok(StoredPair {
        item: p.item.clone(),
        surface: p.surface.clone(),
        state,
    })
}

fn stats_json(stats: &EnvStats) -> Result<String, String> {
    serde_json::to_string(stats).map_err(|e| e.to_string())
}

/// Alg. 5 for one observation, in place (`pairs`: stored states of `snap.surface`).
/// Not applied (see the module docs) → only the clock's `stale` count changes.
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
