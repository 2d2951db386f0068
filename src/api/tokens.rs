//! Scoped tokens over HTTP (docs/access.md): the admin mints, lists and revokes them;
//! anyone may ask what the token they hold grants.

use super::error::{ApiJson, ApiResult, Problem};
use super::{Admin, AppState, Bearer};
use crate::app::tokens::{MintedToken, NewToken, WhoAmI};
use crate::store::TokenRecord;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::routing::{delete, get};
use utoipa::OpenApi;

/// Mint a scoped token (admin). The token is in this answer only; the service keeps its hash.
#[utoipa::path(post, path = "/api/v1/tokens", tag = "tokens", request_body = NewToken,
    security(("admin" = [])),
    responses((status = 201, body = MintedToken), (status = "4XX", body = Problem)))]
pub async fn mint(
    State(st): State<AppState>,
    Admin(g): Admin,
    ApiJson(t): ApiJson<NewToken>,
) -> ApiResult<(StatusCode, Json<MintedToken>)> {
    Ok((StatusCode::CREATED, Json(st.app.mint_token(&g, t).await?)))
}

/// Every scoped token, newest first, with its scope, expiry and revocation (admin).
#[utoipa::path(get, path = "/api/v1/tokens", tag = "tokens", security(("admin" = [])),
    responses((status = 200, body = Vec<TokenRecord>), (status = "4XX", body = Problem)))]
pub async fn list(
    State(st): State<AppState>,
    Admin(g): Admin,
) -> ApiResult<Json<Vec<TokenRecord>>> {
    Ok(Json(st.app.list_tokens(&g).await?))
}

/// Revoke a scoped token (admin); refused from the next request on, on every node.
#[utoipa::path(delete, path = "/api/v1/tokens/{id}", tag = "tokens", params(("id" = i64, Path)),
    security(("admin" = [])),
    responses((status = 200, body = TokenRecord), (status = "4XX", body = Problem)))]
pub async fn revoke(
    State(st): State<AppState>,
    Admin(g): Admin,
    Path(id): Path<i64>,
) -> ApiResult<Json<TokenRecord>> {
    Ok(Json(st.app.revoke_token(&g, id).await?))
}

/// What the presented token grants (`none` without one), for the dashboards.
#[utoipa::path(get, path = "/api/v1/tokens/self", tag = "tokens",
    responses((status = 200, body = WhoAmI), (status = "4XX", body = Problem)))]
pub async fn whoami(State(st): State<AppState>, token: Bearer) -> ApiResult<Json<WhoAmI>> {
    Ok(Json(st.app.whoami(token.as_deref()).await?))
}

#[derive(OpenApi)]
#[openapi(
    paths(mint, list, revoke, whoami),
    components(schemas(NewToken, MintedToken, TokenRecord, WhoAmI))
)]
pub struct TokensApi;

pub fn routes() -> axum::Router<AppState> {
    axum::Router::new()
        .route("/api/v1/tokens", get(list).post(mint))
        .route("/api/v1/tokens/self", get(whoami))
        .route("/api/v1/tokens/{id}", delete(revoke))
}
