//! Server-Sent Events: a dashboard follows a task's template versions or an environment's
//! snapshots and suggestions without polling. Each event's `id` is a database row id, so
//! `Last-Event-ID` resumes exactly; the stream reads the database, so it is correct on a
//! node that did not train or ingest (docs/design.md). It reads when the store's change
//! feed says something changed (PostgreSQL `NOTIFY`, from whichever node wrote), and
//! otherwise every [`POLL`] on SQLite.

use super::AppState;
use super::error::{ApiError, ApiResult, Problem};
use crate::app::events::suggestion_changed as ranking_changed;
use crate::app::events::{Change, ChangeFeed, closing};
use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::routing::get;
use futures::Stream;
use spat_core::search::Suggestion;
use std::collections::{HashMap, VecDeque};
use std::convert::Infallible;
use std::time::Duration;
use utoipa::OpenApi;

/// How often a stream reads the database when no change is pushed to it (SQLite).
pub const POLL: Duration = Duration::from_millis(500);

#[derive(OpenApi)]
#[openapi(paths(template_events, environment_events))]
pub struct EventsApi;

pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tasks/{id}/template/events", get(template_events))
        .route("/api/v1/environments/{id}/events", get(environment_events))
}

fn last_event_id(headers: &HeaderMap) -> ApiResult<Option<i64>> {
    match headers.get("last-event-id") {
        None => Ok(None),
        Some(v) => v
            .to_str()
            .ok()
            .and_then(|s| s.trim().parse::<i64>().ok())
            .filter(|n| *n >= 0)
            .map(Some)
            .ok_or_else(|| {
                ApiError::invalid("Last-Event-ID", "must be an event id of this stream")
            }),
    }
}

fn json_event(kind: &str, id: i64, data: &impl serde::Serialize) -> Event {
    Event::default()
        .event(kind)
        .id(id.to_string())
        .data(serde_json::to_string(data).unwrap_or_default())
}

fn error_event(e: ApiError) -> Event {
    Event::default()
        .event("problem")
        .data(serde_json::to_string(&e.problem()).unwrap_or_default())
}

/// New template versions of a task (`event: version`, data: task_id, version, etag,
/// placements, trained_at). Without `Last-Event-ID` the stream starts from now.
#[utoipa::path(get, path = "/api/v1/tasks/{id}/template/events", tag = "templates",
    params(("id" = i64, Path), ("Last-Event-ID" = Option<String>, Header, description = "resume after this event")),
    responses((status = 200, content_type = "text/event-stream", body = String), (status = "4XX", body = Problem)))]
pub async fn template_events(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    headers: HeaderMap,
) -> ApiResult<Sse<impl Stream<Item = Result<Event, Infallible>>>> {
    let resume = last_event_id(&headers)?;
    let (_, cursor) = st.app.template_events(id, None).await?;
    let start = resume.unwrap_or(cursor);
    let waiter = ChangeFeed::of(&st.app.store).subscribe(POLL);
    let stream = futures::stream::unfold(
        (st, start, VecDeque::<Event>::new(), true, waiter),
        move |(st, mut cursor, mut queue, mut first, mut waiter)| async move {
            loop {
                if let Some(e) = queue.pop_front() {
                    return Some((Ok(e), (st, cursor, queue, first, waiter)));
                }
                if closing() {
                    return None; // the server is shutting down: end the stream
                }
                if !first {
                    waiter.changed(|c| c == Change::Template(id)).await;
                    if closing() {
                        return None;
                    }
                }
                first = false;
                match st.app.template_events(id, Some(cursor)).await {
                    Ok((rows, next)) => {
                        cursor = next;
                        queue.extend(rows.iter().map(|r| {
                            json_event(
                                "version",
                                r.id,
                                &serde_json::json!({
                            "task_id": r.task_id, "version": r.version, "etag": r.etag,
                            "placements": r.placements, "trained_at": r.trained_at}),
                            )
                        }));
                    }
                    Err(e) => queue.push_back(error_event(e.into())),
                }
            }
        },
    );
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}

/// An environment's applied snapshots (`event: snapshot`, data: the stored snapshot) and,
/// after them, each item's suggestion when its ranking or a P changed by more than 0.01
/// (`event: suggestion`, data: as `GET …/search`). Ids are snapshot row ids.
#[utoipa::path(get, path = "/api/v1/environments/{id}/events", tag = "search",
    params(("id" = i64, Path), ("Last-Event-ID" = Option<String>, Header, description = "resume after this event")),
    responses((status = 200, content_type = "text/event-stream", body = String), (status = "4XX", body = Problem)))]
pub async fn environment_events(
    State(st): State<AppState>,
    Path(id): Path<i64>,
    headers: HeaderMap,
) -> ApiResult<Sse<impl Stream<Item = Result<Event, Infallible>>>> {
    let resume = last_event_id(&headers)?;
    let (_, cursor) = st.app.snapshot_events(id, None).await?;
    let start = resume.unwrap_or(cursor);
    let last: HashMap<String, Suggestion> = HashMap::new();
    let waiter = ChangeFeed::of(&st.app.store).subscribe(POLL);
    let stream = futures::stream::unfold(
        (st, start, VecDeque::<Event>::new(), last, true, waiter),
        move |(st, mut cursor, mut queue, mut last, mut first, mut waiter)| async move {
            loop {
                if let Some(e) = queue.pop_front() {
                    return Some((Ok(e), (st, cursor, queue, last, first, waiter)));
                }
                if closing() {
                    return None; // the server is shutting down: end the stream
                }
                if !first {
                    waiter.changed(|c| c == Change::Snapshots(id)).await;
                    if closing() {
                        return None;
                    }
                }
                let initial = first;
                first = false;
                let rows = match st.app.snapshot_events(id, Some(cursor)).await {
                    Ok((rows, next)) => {
                        cursor = next;
                        rows
                    }
                    Err(e) => {
                        queue.push_back(error_event(e.into()));
                        continue;
                    }
                };
                if rows.is_empty() && !initial {
                    continue;
                }
                queue.extend(rows.iter().map(|r| json_event("snapshot", r.id, r)));
                match st.app.all_suggestions(id).await {
                    Ok(all) => {
                        for s in all {
                            if last
                                .get(&s.item)
                                .is_none_or(|o| ranking_changed(o, &s, 0.01))
                            {
                                queue.push_back(json_event("suggestion", cursor, &s));
                                last.insert(s.item.clone(), s);
                            }
                        }
                    }
                    Err(e) => queue.push_back(error_event(e.into())),
                }
            }
        },
    );
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}
