//! The application layer: one method of [`App`] per use case, typed inputs and results,
//! one error type ([`AppError`]). Transports (the HTTP API in `src/api`, and whichever
//! come next) extract a request, call one method and render its result; they decide
//! nothing themselves. See `docs/design.md` for the layers and the data flows.
//!
//! - [`auth`]: tokens and who may do what;
//! - [`cache`]: the in-memory read caches of the serving path and how they stay fresh;
//! - [`validate`]: input rules shared by the use cases;
//! - [`worlds`], [`tasks`]: worlds, configurations, items, tasks, crowd sessions, imports
//!   (thesis §4.2, §5.3.1);
//! - [`templates`], [`placement`]: trained templates, the Eq. 5.1 answer, plans, pins, jobs
//!   (thesis Ch. 5–6, §8.3);
//! - [`environments`], [`search`], [`persistence`]: robot environments, snapshots, robot
//!   moves and the object-search queries over the persistence models (thesis Ch. 7).

pub mod auth;
pub mod cache;
pub mod environments;
pub mod error;
pub mod events; // transport: change feeds
pub mod export;
pub mod idempotency;
pub mod learning;
pub mod persistence;
pub mod placement;
pub mod search;
pub mod stored_pair;
pub mod sweeps; // transport: sweeps and bulk upload
pub mod tasks;
pub mod template_diff;
pub mod templates;
pub mod tokens;
pub mod validate;
pub mod worlds;

pub use auth::{Action, AdminGrant, Grant, Resource};
pub use error::{AppError, AppResult};

use crate::store::{Counts, Page, Store};
use futures::future::BoxFuture;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use utoipa::ToSchema;

/// Hears about changes the application made, so other layers can react (the retrain
/// queue schedules a retrain; a change stream could forward them). Implemented outside
/// the application layer (`src/jobs`), which keeps the dependency one-way.
pub trait Notifier: Send + Sync {
    /// A task received new placements (a crowd placement or an import).
    fn placements_arrived(&self, task_id: i64) -> BoxFuture<'static, ()>;
}

/// The application: the store and what every use case shares. Cheap to clone.
#[derive(Clone)]
pub struct App {
    pub store: Arc<Store>,
    /// SHA-256 of the admin token.
    admin_token_hash: Arc<String>,
    /// Parsed template versions.
    templates: Arc<templates::TemplateCache>,
    /// Task heads, environments, tokens (`cache`), shared by every `App` of the store.
    pub(crate) cache: Arc<cache::ReadCache>,
    notifier: Option<Arc<dyn Notifier>>,
}

impl App {
    pub fn new(store: Arc<Store>, admin_token_hash: String) -> App {
        App {
            cache: cache::ReadCache::of(&store),
            store,
            admin_token_hash: Arc::new(admin_token_hash),
            templates: Arc::default(),
            notifier: None,
        }
    }

    /// The same application, telling `notifier` about changes.
    pub fn with_notifier(mut self, notifier: Arc<dyn Notifier>) -> App {
        self.notifier = Some(notifier);
        self
    }

    /// Checks the admin token; the grant is what admin use cases require.
    pub fn admin(&self, token: Option<&str>) -> AppResult<AdminGrant> {
        auth::require_token(token, &self.admin_token_hash, "admin")?;
        Ok(AdminGrant(()))
    }

    async fn placements_arrived(&self, task_id: i64) {
        if let Some(n) = &self.notifier {
            n.placements_arrived(task_id).await;
        }
    }

    /// The database answers.
    pub async fn ready(&self) -> AppResult<()> {
        let r = self.store.readiness().await;
        if r.ready {
            return Ok(());
        }
        Err(AppError::Unavailable {
            kind: "not-ready",
            detail: r
                .reason
                .unwrap_or_else(|| "the database is not ready".to_string()),
        })
    }

    /// Rows stored, by table (zeros when the database does not answer).
    pub async fn counts(&self) -> Counts {
        self.store.counts().await.unwrap_or_default()
    }
}

/// A page of a list.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct Paged<T> {
    pub items: Vec<T>,
    pub total: i64,
    pub offset: i64,
    pub limit: i64,
}

impl<T> Paged<T> {
    /// The rows of `page` out of `total`.
    pub fn new(items: Vec<T>, total: i64, page: Page) -> Paged<T> {
        Paged {
            items,
            total,
            offset: page.offset,
            limit: page.limit,
        }
    }
}
