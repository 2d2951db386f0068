//! Topics: `/spat/snapshots` (a robot publishes what it saw), `/spat/template_updates`
//! (new template versions) and `/spat/suggestions` (search suggestions, republished only
//! when they change beyond a delta).
//!
//! Subscriptions read the database, not an in-process channel: a node that did not train
//! or ingest sees the same rows (template versions by their increasing id; suggestions
//! recomputed from the stored persistence models). `/spat/suggestions` follows the idea of
//! tf2_web_republisher that the thesis measures in Ch. 3: a client names a threshold and
//! gets a message only when the ranking changes or some P moved by more than it.

use super::clock::Clock;
use super::protocol::{self, Compression, Frame};
use crate::app::environments::SnapshotInput;
use crate::app::events::{Change, ChangeFeed, SAFETY_POLL};
use crate::app::search::SearchQuery;
use crate::app::sweeps::{SweepInput, SweepSurface};
use crate::app::{App, AppError, AppResult};
use serde::Deserialize;
use serde_json::{Map, Value, json};
use spat_core::search::Suggestion;
use std::collections::{HashMap, VecDeque};
use std::time::Duration;
use tokio::sync::mpsc;

pub const SNAPSHOTS: &str = "/spat/snapshots";
pub const TEMPLATE_UPDATES: &str = "/spat/template_updates";
pub const SUGGESTIONS: &str = "/spat/suggestions";

/// What `/spat/suggestions` follows on one connection (set with the
/// `/spat/suggestion_filter` service).
#[derive(Debug, Clone)]
pub struct SuggestionFilter {
    pub environment_id: i64,
    pub items: Vec<String>,
    /// Republish when some surface's P changed by more than this (0 = on every change).
    pub delta: f64,
    pub strategy: Option<String>,
}

impl SuggestionFilter {
    /// Checks the arguments against the environment (items default to all of them).
    pub async fn new(
        app: &App,
        environment_id: i64,
        mut args: Map<String, Value>,
    ) -> AppResult<SuggestionFilter> {
        let env = app.get_environment(environment_id).await?.environment;
        let items = match args.remove("items") {
            None | Some(Value::Null) => env.items.clone(),
            Some(v) => serde_json::from_value::<Vec<String>>(v)
                .map_err(|_| AppError::invalid("items", "must be a list of item names"))?,
        };
        if items.is_empty() || items.len() > 100 {
            return Err(AppError::invalid("items", "must name 1 to 100 items"));
        }
        for (i, it) in items.iter().enumerate() {
            if !env.items.contains(it) {
                return Err(AppError::invalid(
                    format!("items[{i}]"),
                    format!("{it:?} is not an item of this environment"),
                ));
            }
        }
        let delta = match args.remove("delta") {
            None | Some(Value::Null) => 0.05,
            Some(v) => v
                .as_f64()
                .filter(|d| (0.0..=1.0).contains(d))
                .ok_or_else(|| AppError::invalid("delta", "must be a number in [0, 1]"))?,
        };
        let strategy = match args.remove("strategy") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(s),
            Some(_) => return Err(AppError::invalid("strategy", "must be a string")),
        };
        let f = SuggestionFilter {
            environment_id,
            items,
            delta,
            strategy,
        };
        // The strategy is checked by running the query once.
        f.query(app, &f.items[0], None).await?;
        Ok(f)
    }

    /// The suggestion for `item` at `at` (epoch ms; `None`: now), as `GET …/search`.
    pub async fn query(&self, app: &App, item: &str, at: Option<i64>) -> AppResult<Suggestion> {
        app.search(
            self.environment_id,
            SearchQuery {
                item: Some(item.to_string()),
                strategy: self.strategy.clone(),
                at: at.map(|t| t.to_string()),
                ..SearchQuery::default()
            },
        )
        .await
    }

    pub fn describe(&self) -> Value {
        json!({"environment_id": self.environment_id, "items": self.items,
               "delta": self.delta, "strategy": self.strategy})
    }
}

pub use crate::app::events::suggestion_changed as changed;

/// A message published on `/spat/snapshots`: one surface, or a whole sweep (one time,
/// many surfaces, surfaces seen empty included).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SnapshotMessage {
    pub environment_id: i64,
    #[serde(default)]
    pub observed_at: Option<crate::app::validate::TimeInput>,
    /// A single surface.
    #[serde(default)]
    pub surface: Option<String>,
    #[serde(default)]
    pub items: Option<Vec<String>>,
    /// A sweep.
    #[serde(default)]
    pub surfaces: Option<Vec<SweepPart>>,
    /// Retries with the same key do not duplicate (per surface for a sweep).
    #[serde(default)]
    pub idempotency_key: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPart {
    pub surface: String,
    pub items: Vec<String>,
}

/// Ingests a published snapshot or sweep with the connection's robot token (a sweep in
/// one transaction, as `POST …/sweeps`); returns how many surfaces were stored.
pub async fn ingest(app: &App, token: Option<&str>, msg: Value) -> AppResult<usize> {
    let m: SnapshotMessage =
        serde_json::from_value(msg).map_err(|e| AppError::BadRequest(e.to_string()))?;
    let key = m.idempotency_key.as_deref().map(str::as_bytes);
    match (m.surface, m.items, m.surfaces) {
        (Some(surface), Some(items), None) => {
            let s = SnapshotInput {
                surface,
                observed_at: m.observed_at,
                items,
                learn: None,
            };
            app.ingest_snapshot(token, m.environment_id, key, s).await?;
            Ok(1)
        }
        (None, None, Some(list)) => {
            let sweep = SweepInput {
                observed_at: m.observed_at,
                surfaces: list
                    .into_iter()
                    .map(|s| SweepSurface {
                        surface: s.surface,
                        items: s.items,
                        learn: None,
                    })
                    .collect(),
                learn: None,
            };
            let r = app
                .ingest_sweep(token, m.environment_id, key, sweep)
                .await?;
            Ok(r.snapshots.len())
        }
        _ => Err(AppError::invalid(
            "",
            "give either surface + items, or surfaces",
        )),
    }
}

/// How one subscription is delivered.
#[derive(Debug, Clone)]
pub struct Delivery {
    pub id: Option<String>,
    pub topic: String,
    pub compression: Compression,
    pub fragment_size: Option<usize>,
    /// Least time between two messages (rosbridge `throttle_rate`, ms).
    pub throttle: Duration,
    /// Messages kept while throttled; the oldest are dropped (rosbridge `queue_length`).
    pub queue_length: usize,
}

/// What a subscription publishes.
pub enum Source {
    /// New template versions of the tasks whose answers `token` may read.
    Templates {
        after_id: i64,
        token: Option<String>,
    },
    Suggestions {
        filter: SuggestionFilter,
        last: LastSuggestions,
    },
}

/// What a `/spat/suggestions` subscriber has been given, per item: a new suggestion is
/// compared with the one waiting in the queue if any, else with the last one *sent*, never
/// with the last one computed, so that a P drifting by less than the delta per
/// re-evaluation is republished once it has moved by more than the delta in all.
#[derive(Debug, Default)]
pub struct LastSuggestions {
    sent: HashMap<String, Suggestion>,
    queued: HashMap<String, Suggestion>,
}

impl LastSuggestions {
    fn basis(&self, item: &str) -> Option<&Suggestion> {
        self.queued.get(item).or_else(|| self.sent.get(item))
    }
}

/// A message waiting to be sent; `item` names the suggestion it carries.
struct Outgoing {
    item: Option<String>,
    msg: Value,
}

impl Source {
    /// New messages since the last call; suggestions are evaluated at `at` (epoch ms;
    /// `None`: now).
    async fn poll(&mut self, app: &App, at: Option<i64>) -> AppResult<Vec<Outgoing>> {
        match self {
            Source::Templates { after_id, token } => {
                let rows = app.store.template_versions_after(*after_id, 100).await?;
                let mut out = Vec::with_capacity(rows.len());
                for r in rows {
                    *after_id = r.id;
                    if app
                        .authorize_task_answers(token.as_deref(), r.task_id)
                        .await
                        .is_err()
                    {
                        continue;
                    }
                    out.push(Outgoing {
                        item: None,
                        msg: json!({"task_id": r.task_id, "version": r.version, "etag": r.etag,
                        "placements": r.placements, "trained_at": r.trained_at}),
                    });
                }
                Ok(out)
            }
            Source::Suggestions { filter, last } => {
                let mut out = Vec::new();
                for item in filter.items.clone() {
                    let s = filter.query(app, &item, at).await?;
                    let publish = last
                        .basis(&item)
                        .is_none_or(|old| changed(old, &s, filter.delta));
                    if publish {
                        let mut v = serde_json::to_value(&s)
                            .map_err(|e| AppError::internal(e.to_string()))?;
                        v["environment_id"] = json!(filter.environment_id);
                        out.push(Outgoing {
                            item: Some(item.clone()),
                            msg: v,
                        });
                        last.queued.insert(item, s);
                    }
                }
                Ok(out)
            }
        }
    }

    /// `m` went out to the client.
    fn sent(&mut self, m: &Outgoing) {
        if let (Source::Suggestions { last, .. }, Some(item)) = (self, &m.item)
            && let Some(s) = last.queued.remove(item)
        {
            last.sent.insert(item.clone(), s);
        }
    }

    /// `m` was dropped from a full queue: the item's basis is its last sent message again.
    fn dropped(&mut self, m: &Outgoing) {
        if let (Source::Suggestions { last, .. }, Some(item)) = (self, &m.item) {
            last.queued.remove(item);
        }
    }
}

/// Runs one subscription until the connection's sender closes (the task is aborted on
/// `unsubscribe`). The database is read when the store's change feed announces a
/// relevant change (PostgreSQL `NOTIFY` from any node), and at least every `poll` for
/// suggestions (their P moves with time alone, thesis Eq. 7.3) or, for template updates,
/// every `poll` on SQLite and every [`SAFETY_POLL`] when changes are pushed.
pub async fn run(app: App, source: Source, d: Delivery, poll: Duration, out: mpsc::Sender<Frame>) {
    run_with_clock(app, source, d, poll, Clock::Real, out).await
}

/// [`run`] on a given clock: real time in production, a [`super::clock::SimClock`] when a
/// benchmark drives simulated hours through this same loop.
///
/// Messages wait in a queue of `queue_length` while `throttle_rate` holds them back (the
/// oldest dropped when it is full, as rosbridge does); a newer suggestion for an item
/// replaces the one of that item still waiting, so a throttled subscriber never receives
/// an item's older state after its newer one.
pub async fn run_with_clock(
    app: App,
    mut source: Source,
    d: Delivery,
    poll: Duration,
    clock: Clock,
    out: mpsc::Sender<Frame>,
) {
    let mut waiter = ChangeFeed::of(&app.store).subscribe(poll);
    let suggestions_of = match &source {
        Source::Suggestions { filter, .. } => Some(filter.environment_id),
        Source::Templates { .. } => None,
    };
    let wanted = move |c: Change| match (suggestions_of, c) {
        (Some(env), Change::Snapshots(e)) => e == env,
        (None, Change::Template(_)) => true,
        _ => false,
    };
    let mut queue: VecDeque<Outgoing> = VecDeque::new();
    let mut last_sent: Option<Duration> = None;
    let mut last_poll: Option<Duration> = None;
    let mut due = true;
    let since = |t: Duration| clock.now().saturating_sub(t);
    loop {
        let fallback = if suggestions_of.is_some() || !waiter.pushed() {
            poll
        } else {
            SAFETY_POLL
        };
        if due || last_poll.is_none_or(|t| since(t) >= fallback) {
            due = false;
            last_poll = Some(clock.now());
            match source.poll(&app, clock.at()).await {
                Ok(msgs) => {
                    for m in msgs {
                        if let Some(item) = &m.item
                            && let Some(waiting) =
                                queue.iter_mut().find(|q| q.item.as_ref() == Some(item))
                        {
                            *waiting = m;
                            continue;
                        }
                        queue.push_back(m);
                        while queue.len() > d.queue_length.max(1) {
                            if let Some(old) = queue.pop_front() {
                                source.dropped(&old);
                            }
                        }
                    }
                }
                Err(e) => {
                    let st = super::status_of(&e, d.id.as_deref());
                    if out.send(Frame::Text(st.to_string())).await.is_err() {
                        return;
                    }
                }
            }
        }
        while !queue.is_empty() {
            if last_sent.is_some_and(|t| since(t) < d.throttle) {
                break;
            }
            let Some(m) = queue.pop_front() else { break };
            let msg = json!({"op": "publish", "topic": d.topic, "msg": m.msg});
            for f in protocol::encode(&msg, d.compression, d.fragment_size) {
                if out.send(f).await.is_err() {
                    return;
                }
            }
            source.sent(&m);
            last_sent = Some(clock.now());
        }
        // Sleep until a change, the next read, or the throttle lets a queued message go.
        let next_read = last_poll.map_or(Duration::ZERO, |t| fallback.saturating_sub(since(t)));
        let limit = match (queue.is_empty(), last_sent) {
            (false, Some(t)) => next_read.min(d.throttle.saturating_sub(since(t))),
            _ => next_read,
        };
        if clock.wait(&mut waiter, limit, wanted).await {
            due = true;
        }
        if out.is_closed() || crate::app::events::closing() {
            return;
        }
    }
}
