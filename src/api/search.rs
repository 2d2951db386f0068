//! Object search over the API: suggestions, persistence models and curves, robot moves
//! (thesis Ch. 7).

use super::AppState;
use axum::Router;
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(paths())]
pub struct SearchApi;

/// Routes of the search endpoints.
pub fn routes() -> Router<AppState> {
    Router::new()
}
