//! Change feeds for pushed updates (Server-Sent Events, rosbridge subscriptions): what
//! changed after a cursor, read from the database so that every node reports the changes
//! any node made (docs/design.md). Cursors are row ids, so a client that reconnects with
//! the last id it saw misses nothing.

use super::cache::ReadCache;
use super::search::SearchQuery;
use super::{App, AppResult};
use crate::store::{SnapshotRecord, Store, TemplateVersionEvent};
use spat_core::search::Suggestion;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock};
use std::time::Duration;
use tokio::sync::broadcast;

/// Rows read per poll.
const PAGE: i64 = 500;

impl App {
    /// New template versions of a task after row `after` (`None`: from now on), and the
    /// cursor to continue from.
    pub async fn template_events(
        &self,
        task_id: i64,
        after: Option<i64>,
    ) -> AppResult<(Vec<TemplateVersionEvent>, i64)> {
        let after = match after {
            Some(a) => a,
            None => {
                self.store.get_task(task_id).await?;
                return Ok((Vec::new(), self.store.template_versions_cursor().await?));
            }
        };
        let rows = self.store.task_versions_after(task_id, after, PAGE).await?;
        let next = rows.last().map_or(after, |r| r.id);
        Ok((rows, next))
    }

    /// Snapshots of an environment stored after row `after` (`None`: from now on), and the
    /// cursor to continue from.
    pub async fn snapshot_events(
        &self,
        environment_id: i64,
        after: Option<i64>,
    ) -> AppResult<(Vec<SnapshotRecord>, i64)> {
        let after = match after {
            Some(a) => a,
            None => {
                self.store.get_environment(environment_id).await?;
                return Ok((
                    Vec::new(),
                    self.store.snapshots_cursor(environment_id).await?,
                ));
            }
        };
        let rows = self
            .store
            .snapshots_after(environment_id, after, PAGE)
            .await?;
        let next = rows.last().map_or(after, |r| r.id);
        Ok((rows, next))
    }

    /// The current suggestion for every item of an environment (thesis Eq. 7.3, `tpm`).
    pub async fn all_suggestions(&self, environment_id: i64) -> AppResult<Vec<Suggestion>> {
        let env = self.cache.environment(&self.store, environment_id).await?;
        let mut out = Vec::with_capacity(env.env.items.len());
        for item in env.env.items.iter().cloned() {
            out.push(
                self.search(
                    environment_id,
                    SearchQuery {
                        item: Some(item),
                        ..SearchQuery::default()
                    },
                )
                .await?,
            );
        }
        Ok(out)
    }
}

/// True when suggestion `new` differs from `old` enough to push it: another ranking, a
/// presence flag flipped, or some surface's P moved by more than `delta` (any move when
/// `delta` is 0). The republish-on-change idea of tf2_web_republisher (thesis Ch. 3).
pub fn suggestion_changed(old: &Suggestion, new: &Suggestion, delta: f64) -> bool {
    if old.surfaces.len() != new.surfaces.len() {
        return true;
    }
    old.surfaces.iter().zip(&new.surfaces).any(|(a, b)| {
        let moved = (a.probability - b.probability).abs();
        a.surface != b.surface
            || a.present != b.present
            || moved > delta
            || (delta == 0.0 && moved > 0.0)
    })
}

/// A change some node stored, as the database announced it.
pub use crate::store::StoredChange as Change;

/// How long a PostgreSQL-backed feed waits before reading the tables anyway: the safety
/// net for notifications lost while the listening connection was being re-established.
pub const SAFETY_POLL: Duration = Duration::from_secs(5);

/// The change feed of one store: wakes the SSE streams and rosbridge subscriptions of this
/// node when any node stores a template version or snapshots. On PostgreSQL the store's
/// one listening connection (the read cache's, `app::cache`) hears what the migration's
/// triggers `NOTIFY` (docs/design.md) and hands it on here; on SQLite there is no channel
/// and waiters simply read the tables every poll. Either way the database stays the
/// source of truth: a wake-up only says "read now".
pub struct ChangeFeed {
    tx: broadcast::Sender<Change>,
    /// The listener's connection is up: a waiter may rely on being woken.
    pushed: Arc<AtomicBool>,
}

impl ChangeFeed {
    /// The feed of `store`, its listener started when the store is PostgreSQL. Needs a
    /// Tokio runtime.
    pub fn of(store: &Arc<Store>) -> ChangeFeed {
        let cache = ReadCache::of(store);
        cache.start_listening(store);
        ChangeFeed {
            tx: cache.pushes.tx.clone(),
            pushed: cache.pushes.up.clone(),
        }
    }

    /// A waiter that wakes on changes from now on; `poll` is how long it waits when the
    /// database cannot push (SQLite, or PostgreSQL while the listener reconnects).
    pub fn subscribe(&self, poll: Duration) -> Waiter {
        Waiter {
            rx: self.tx.subscribe(),
            pushed: self.pushed.clone(),
            poll,
        }
    }
}

static CLOSING: AtomicBool = AtomicBool::new(false);
static CLOSE: LazyLock<tokio::sync::Notify> = LazyLock::new(tokio::sync::Notify::new);

/// Ends every change stream of the process (the server is shutting down): waiters wake at
/// once and the streams finish, so a graceful shutdown is not held open by dashboards.
pub fn close_streams() {
    CLOSING.store(true, Ordering::Release);
    CLOSE.notify_waiters();
}

/// True once [`close_streams`] was called: a stream should end instead of waiting.
pub fn closing() -> bool {
    CLOSING.load(Ordering::Acquire)
}

/// One subscriber's view of a [`ChangeFeed`].
pub struct Waiter {
    rx: broadcast::Receiver<Change>,
    pushed: Arc<AtomicBool>,
    poll: Duration,
}

impl Waiter {
    /// Waits until a change `wanted` accepts arrives (true), or until `poll` passed —
    /// [`SAFETY_POLL`] while the database pushes changes (false). Lost wake-ups (a lagging
    /// receiver) and [`close_streams`] count as a change.
    pub async fn changed(&mut self, wanted: impl Fn(Change) -> bool) -> bool {
        let pushed = self.pushed.load(Ordering::Acquire);
        let limit = if pushed {
            SAFETY_POLL.max(self.poll)
        } else {
            self.poll
        };
        self.changed_within(limit, wanted).await
    }

    /// As [`Waiter::changed`], waiting at most `limit`.
    pub async fn changed_within(
        &mut self,
        limit: Duration,
        wanted: impl Fn(Change) -> bool,
    ) -> bool {
        let deadline = tokio::time::sleep(limit);
        tokio::pin!(deadline);
        let close = CLOSE.notified();
        tokio::pin!(close);
        if closing() {
            return true;
        }
        loop {
            tokio::select! {
                _ = &mut deadline => return false,
                _ = &mut close => return true,
                r = self.rx.recv() => match r {
                    Ok(c) if wanted(c) => return true,
                    Ok(_) => {}
                    Err(broadcast::error::RecvError::Lagged(_)) => return true,
                    Err(broadcast::error::RecvError::Closed) => {
                        deadline.as_mut().await;
                        return false;
                    }
                },
            }
        }
    }

    /// Whether the database currently pushes changes to this node.
    pub fn pushed(&self) -> bool {
        self.pushed.load(Ordering::Acquire)
    }
}
