//! In-memory read caches of the serving path (docs/design.md, "Read caches"): what a
//! cached template, plan, placement or search answer needs from the database besides the
//! immutable template versions — a task's newest version, pins and `public` flag; an
//! environment's record and its parsed persistence models; scoped tokens by hash — kept
//! in memory so a cached read costs no database round trip.
//!
//! Freshness:
//! - **this process's writes**: every store write that changes one of these calls
//!   [`Store::changed`] after its commit, or holds [`Store::changing`] across it where
//!   another reader may see the commit before the writer's answer is sent (a job's state,
//!   a snapshot on the change feed); the cache drops the entry before the write's answer
//!   is sent, so the next request on this node reads the new rows;
//! - **other nodes' writes** (PostgreSQL): the database announces every such change on
//!   the change channel (migrations `change_notify` and `cache_notify`); a listener drops
//!   the entries it names. While the listener is not connected (at start, after a dropped
//!   connection) the caches are bypassed and emptied, since announcements may be lost.
//!   SQLite serves one process, whose writes are all noted directly.
//!
//! A reader that loaded from the database stores its result only if no change was noted
//! since it started reading (an epoch counter) and no announced write that may change it
//! is under way, so an entry read before a commit can never outlive the invalidation of
//! that commit.

use super::persistence::{EnvStats, PairMemo};
use super::{AppError, AppResult};
use crate::store::{
    ChangeObserver, EnvironmentRecord, Pin, Store, StoreError, StoredChange, TokenRecord,
};
use spat_core::search::PairState;
use std::collections::HashMap;
use std::hash::Hash;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, LazyLock, Mutex, RwLock, Weak};
use std::time::Duration;

/// Entries per map beyond which a map is emptied (ids and tokens come from requests, so
/// their number is not bounded by the data).
const MAX_ENTRIES: usize = 50_000;

/// What a template answer needs of its task besides the version itself.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskHead {
    /// The newest stored version (none before the first training, or no such task).
    pub version: Option<i64>,
    /// The task's pins, by item.
    pub pins: Arc<Vec<Pin>>,
    /// An admin marked the task public (false for a task that does not exist).
    pub public: bool,
}

/// An environment's record and, loaded on demand, its parsed persistence models.
pub struct EnvEntry {
    pub env: EnvironmentRecord,
    /// By item (`None`: every pair).
    models: RwLock<HashMap<Option<String>, Arc<Models>>>,
}

/// The persistence models of an environment (of one item, or all), parsed.
#[derive(Debug)]
pub struct Models {
    pub stats: EnvStats,
    pub pairs: Vec<PairState>,
}

/// The read caches of one store (shared by every [`super::App`] over it).
#[derive(Default)]
pub struct ReadCache {
    /// Bumped by every noted change.
    epoch: AtomicU64,
    /// Writes of this process announced and not yet over: while one is, nothing it may
    /// change is kept from reads (it may be the state the write replaces).
    writing: Mutex<Vec<StoredChange>>,
    /// The caches may be used (always on SQLite; on PostgreSQL while the listener is up).
    trusted: AtomicBool,
    /// A PostgreSQL listener task is running.
    listening: AtomicBool,
    postgres: bool,
    tasks: RwLock<HashMap<i64, Arc<TaskHead>>>,
    envs: RwLock<HashMap<i64, Arc<EnvEntry>>>,
    tokens: RwLock<HashMap<String, Option<TokenRecord>>>,
    /// Decoded pair states by their stored text, for ingest and for parsing models.
    pub(crate) pairs: Arc<PairMemo>,
    /// What the listener hands on to the change feed of the store.
    pub(crate) pushes: Pushes,
}

/// What the one PostgreSQL listener of a store hands on to its change feed
/// (`app::events::ChangeFeed`): every notification it hears, and whether its connection is
/// up (so waiters may rely on being woken). Stays down on SQLite, which has no channel.
pub(crate) struct Pushes {
    pub(crate) tx: tokio::sync::broadcast::Sender<StoredChange>,
    pub(crate) up: Arc<AtomicBool>,
}

impl Default for Pushes {
    fn default() -> Self {
        Pushes {
            tx: tokio::sync::broadcast::channel(1024).0,
            up: Arc::default(),
        }
    }
}

type Caches = Mutex<Vec<(Weak<Store>, Arc<ReadCache>)>>;

/// One cache per store of the process (tests open many stores in one process).
static CACHES: LazyLock<Caches> = LazyLock::new(Caches::default);

fn read<T>(l: &RwLock<T>) -> std::sync::RwLockReadGuard<'_, T> {
    l.read().unwrap_or_else(|p| p.into_inner())
}

fn write<T>(l: &RwLock<T>) -> std::sync::RwLockWriteGuard<'_, T> {
    l.write().unwrap_or_else(|p| p.into_inner())
}

impl ReadCache {
    /// The cache of `store`, registered to hear of its writes.
    pub fn of(store: &Arc<Store>) -> Arc<ReadCache> {
        let mut caches = CACHES.lock().unwrap_or_else(|p| p.into_inner());
        caches.retain(|(s, _)| s.strong_count() > 0);
        if let Some((_, c)) = caches
            .iter()
            .find(|(s, _)| s.upgrade().is_some_and(|s| Arc::ptr_eq(&s, store)))
        {
            return c.clone();
        }
        let postgres = store.backend() == "postgres";
        let c = Arc::new(ReadCache {
            trusted: AtomicBool::new(!postgres),
            postgres,
            ..ReadCache::default()
        });
        let weak: Weak<dyn ChangeObserver> = Arc::downgrade(&c) as Weak<ReadCache>;
        store.observe(weak);
        caches.push((Arc::downgrade(store), c.clone()));
        c
    }

    /// Whether entries may be served; on PostgreSQL starts the listener on first use.
    fn usable(self: &Arc<Self>, store: &Arc<Store>) -> bool {
        self.start_listening(store);
        self.trusted.load(Ordering::Acquire)
    }

    /// On PostgreSQL, starts the store's one listener unless it runs (it runs as long as
    /// the cache and the store live); needs a Tokio runtime.
    pub(crate) fn start_listening(self: &Arc<Self>, store: &Arc<Store>) {
        if self.postgres
            && !self.listening.load(Ordering::Acquire)
            && tokio::runtime::Handle::try_current().is_ok()
            && self
                .listening
                .compare_exchange(false, true, Ordering::AcqRel, Ordering::Acquire)
                .is_ok()
        {
            tokio::spawn(listen(Arc::downgrade(self), Arc::downgrade(store)));
        }
    }

    /// The epoch a reader notes before reading the database.
    fn begin(&self) -> u64 {
        self.epoch.load(Ordering::Acquire)
    }

    /// Stores `v` under `k` unless a change was noted since `epoch` or a write that
    /// `touches` is under way.
    fn keep<K: Eq + Hash, V>(
        &self,
        map: &RwLock<HashMap<K, V>>,
        epoch: u64,
        touches: impl Fn(StoredChange) -> bool,
        k: K,
        v: V,
    ) {
        if !self.trusted.load(Ordering::Acquire) {
            return;
        }
        let mut m = write(map);
        if !self.unchanged_since(epoch, touches) {
            return;
        }
        if m.len() >= MAX_ENTRIES {
            m.clear();
        }
        m.insert(k, v);
    }

    /// No change was noted since `epoch` and no write that `touches` (or that may change
    /// everything) is under way; checked under a lock of the map to fill, whose write lock
    /// every invalidation takes.
    fn unchanged_since(&self, epoch: u64, touches: impl Fn(StoredChange) -> bool) -> bool {
        self.epoch.load(Ordering::Acquire) == epoch
            && !self
                .writing
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .iter()
                .any(|&c| c == StoredChange::Everything || touches(c))
    }

    /// Drops what `change` names and bumps the epoch, under the write lock of its map (so a
    /// reader that read before cannot keep its result after).
    fn drop_entries(&self, change: StoredChange) {
        match change {
            StoredChange::Template(id) | StoredChange::Task(id) => {
                let mut m = write(&self.tasks);
                self.epoch.fetch_add(1, Ordering::AcqRel);
                m.remove(&id);
            }
            // New observations change the models, never the record: keep the entry (the
            // ingest path reads it on every snapshot), drop its models.
            StoredChange::Snapshots(id) => {
                let m = write(&self.envs);
                self.epoch.fetch_add(1, Ordering::AcqRel);
                if let Some(e) = m.get(&id) {
                    write(&e.models).clear();
                }
            }
            StoredChange::Environment(id) => {
                let mut m = write(&self.envs);
                self.epoch.fetch_add(1, Ordering::AcqRel);
                m.remove(&id);
            }
            StoredChange::Tokens => {
                let mut m = write(&self.tokens);
                self.epoch.fetch_add(1, Ordering::AcqRel);
                m.clear();
            }
            StoredChange::Everything => self.clear(),
        }
    }

    /// Drops every entry.
    fn clear(&self) {
        let mut t = write(&self.tasks);
        let mut e = write(&self.envs);
        let mut k = write(&self.tokens);
        self.epoch.fetch_add(1, Ordering::AcqRel);
        t.clear();
        e.clear();
        k.clear();
    }

    /// The newest version, pins and `public` flag of task `id`.
    pub async fn task_head(
        self: &Arc<Self>,
        store: &Arc<Store>,
        id: i64,
    ) -> Result<Arc<TaskHead>, StoreError> {
        if self.usable(store)
            && let Some(h) = read(&self.tasks).get(&id)
        {
            return Ok(h.clone());
        }
        let epoch = self.begin();
        let head = Arc::new(TaskHead {
            version: store.template_head(id).await?,
            pins: Arc::new(store.list_pins(id).await?),
            public: store.task_is_public(id).await?,
        });
        let touches = |c| matches!(c, StoredChange::Template(t) | StoredChange::Task(t) if t == id);
        self.keep(&self.tasks, epoch, touches, id, head.clone());
        Ok(head)
    }

    /// Environment `id` (its record; models load through [`ReadCache::models`]).
    pub async fn environment(
        self: &Arc<Self>,
        store: &Arc<Store>,
        id: i64,
    ) -> Result<Arc<EnvEntry>, StoreError> {
        if self.usable(store)
            && let Some(e) = read(&self.envs).get(&id)
        {
            return Ok(e.clone());
        }
        let epoch = self.begin();
        let entry = Arc::new(EnvEntry {
            env: store.get_environment(id).await?,
            models: RwLock::default(),
        });
        let touches = |c| matches!(c, StoredChange::Environment(e) if e == id);
        self.keep(&self.envs, epoch, touches, id, entry.clone());
        Ok(entry)
    }

    /// The persistence models of environment `entry` (of `item` only, if given), parsed.
    pub async fn models(
        self: &Arc<Self>,
        store: &Arc<Store>,
        entry: &EnvEntry,
        item: Option<&str>,
    ) -> AppResult<Arc<Models>> {
        let key = item.map(str::to_string);
        if self.usable(store)
            && let Some(m) = read(&entry.models).get(&key)
        {
            return Ok(m.clone());
        }
        let id = entry.env.id;
        let epoch = self.begin();
        let state = match item {
            Some(item) => store.item_persistence_state(id, item).await?,
            None => store.persistence_state(id).await?,
        };
        let models = Arc::new(Models {
            stats: EnvStats::parse(&state.stats).map_err(AppError::Internal)?,
            pairs: self
                .pairs
                .decode(id, &state.pairs)
                .map_err(AppError::Internal)?,
        });
        // Only into the entry the map still holds: a dropped entry is not revived.
        if self.trusted.load(Ordering::Acquire) {
            let envs = read(&self.envs);
            let touches = |c| matches!(c, StoredChange::Snapshots(e) | StoredChange::Environment(e) if e == id);
            if self.unchanged_since(epoch, touches)
                && envs
                    .get(&id)
                    .is_some_and(|e| std::ptr::eq(Arc::as_ptr(e), entry))
            {
                write(&entry.models).insert(key, models.clone());
            }
        }
        Ok(models)
    }

    /// The scoped token whose hash is `hash`, revoked or not (`None`: no such token).
    pub async fn token(
        self: &Arc<Self>,
        store: &Arc<Store>,
        hash: &str,
    ) -> Result<Option<TokenRecord>, StoreError> {
        if self.usable(store)
            && let Some(t) = read(&self.tokens).get(hash)
        {
            return Ok(t.clone());
        }
        let epoch = self.begin();
        let t = store.token_by_hash(hash).await?;
        let touches = |c| c == StoredChange::Tokens;
        self.keep(&self.tokens, epoch, touches, hash.to_string(), t.clone());
        Ok(t)
    }
}

impl ChangeObserver for ReadCache {
    // While a write is under way nothing it may change is kept, and its entries are
    // dropped both before it commits (so none is served to a reader who already sees part
    // of the write) and after (so none kept by a reader who read before the first drop
    // survives). The epoch is bumped before the write leaves the list, so a reader who
    // read the old rows and checks in between fails the epoch check.
    fn changing(&self, change: StoredChange) {
        self.writing
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(change);
        self.drop_entries(change);
    }

    fn changed(&self, change: StoredChange) {
        self.drop_entries(change);
        let mut w = self.writing.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(i) = w.iter().position(|&c| c == change) {
            w.swap_remove(i);
        }
    }
}

/// How often an idle listener checks whether its cache or store is gone.
const IDLE_CHECK: Duration = Duration::from_secs(5);

/// Hears the changes every node stores (PostgreSQL `LISTEN`), drops what they name and
/// hands them on to the change feed ([`Pushes`]); distrusts and empties the cache whenever
/// the connection is not up. The one listening connection of a node.
async fn listen(cache: Weak<ReadCache>, store: Weak<Store>) {
    loop {
        let Some(s) = store.upgrade() else { break };
        let listener = s.change_listener().await;
        drop(s);
        let mut listener = match listener {
            Ok(Some(l)) => l,
            Ok(None) => break,
            Err(e) => {
                tracing::warn!(error = %e, "read cache: could not listen; retrying");
                tokio::time::sleep(Duration::from_secs(1)).await;
                continue;
            }
        };
        {
            let Some(c) = cache.upgrade() else { break };
            // What changed while nobody listened is unknown: start empty.
            c.clear();
            c.trusted.store(true, Ordering::Release);
            c.pushes.up.store(true, Ordering::Release);
        }
        loop {
            tokio::select! {
                n = listener.try_recv() => match n {
                    Ok(Some(n)) => {
                        let Some(c) = cache.upgrade() else { return };
                        if let Some(change) = StoredChange::parse(n.payload()) {
                            c.drop_entries(change);
                            // No subscriber is no error.
                            let _ = c.pushes.tx.send(change);
                        }
                    }
                    Ok(None) => break,
                    Err(e) => {
                        tracing::warn!(error = %e, "read cache: listener stopped");
                        break;
                    }
                },
                _ = tokio::time::sleep(IDLE_CHECK) => {
                    if cache.strong_count() == 0 || store.strong_count() == 0 {
                        break;
                    }
                }
            }
        }
        let Some(c) = cache.upgrade() else { break };
        c.pushes.up.store(false, Ordering::Release);
        c.trusted.store(false, Ordering::Release);
        c.clear();
    }
    if let Some(c) = cache.upgrade() {
        c.trusted.store(false, Ordering::Release);
        c.listening.store(false, Ordering::Release);
    }
}
