//! Change feeds for pushed updates (Server-Sent Events, rosbridge subscriptions): what
//! changed after a cursor, read from the database so that every node reports the changes
//! any node made (docs/design.md). Cursors are row ids, so a client that reconnects with
//! the last id it saw misses nothing.

use super::search::SearchQuery;
use super::{App, AppResult};
use crate::store::{SnapshotRecord, TemplateVersionEvent};
use spat_core::search::Suggestion;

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
        let env = self.store.get_environment(environment_id).await?;
        let mut out = Vec::with_capacity(env.items.len());
        for item in env.items {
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
