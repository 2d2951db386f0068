//! The OpenAPI document: every operation of the REST API, its schemas and its security
//! schemes. `openapi/openapi.json` is this document, committed; a test fails on drift.

use super::{environments, pins, placement, search, tasks, templates, worlds};
use serde_json::{Value, json};
use utoipa::OpenApi;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "SPAT",
        description = "Spatial and temporal pick-and-place templates learned from crowd demonstrations and robot observations."
    ),
    paths(
        super::healthz,
        super::readyz,
        super::metrics,
        worlds::create_world,
        worlds::list_worlds,
        worlds::get_world,
        worlds::delete_world,
        worlds::add_configuration,
        worlds::list_configurations,
        worlds::get_configuration,
        worlds::create_item,
        worlds::list_items,
        tasks::create_task,
        tasks::list_tasks,
        tasks::get_task,
        tasks::delete_task,
        tasks::patch_task,
        tasks::task_placements,
        tasks::start_session,
        tasks::get_session,
        tasks::post_placement,
        tasks::complete_session,
        tasks::import,
        environments::create_environment,
        environments::list_environments,
        environments::get_environment,
        environments::patch_environment,
        environments::post_snapshot,
        environments::list_snapshots,
    )
)]
struct ApiDoc;

/// The OpenAPI document the code describes (`openapi/openapi.json` is this, committed).
pub fn openapi() -> utoipa::openapi::OpenApi {
    let mut doc = ApiDoc::openapi();
    doc.merge(search::SearchApi::openapi());
    doc.merge(templates::TemplatesApi::openapi());
    doc.merge(placement::PlacementApi::openapi());
    doc.merge(pins::PinsApi::openapi());
    doc.merge(super::tokens::TokensApi::openapi());
    doc.merge(super::sweeps::SweepsApi::openapi());
    doc.merge(super::events::EventsApi::openapi());
    // Security schemes and per-operation requirements come from the access rule table.
    super::access::document(&mut doc);
    let mut v = serde_json::to_value(&doc).expect("the document serializes");
    complete(&mut v);
    serde_json::from_value(v).expect("the completed document is an OpenAPI document")
}

/// The error responses every operation documents, one status at a time (no `4XX`
/// wildcard), all as `application/problem+json` with the shared `Problem` schema. The
/// statuses follow from what the operation takes (docs/design.md: `api/error.rs` maps each
/// `AppError` and HTTP failure to one status):
/// - 400: a path or query parameter that does not parse, a malformed JSON body;
/// - 401/403: a missing or wrong bearer token, where the operation needs one;
/// - 404: the addressed resource (or a referenced one) does not exist;
/// - 409: a write that collides with stored state (unique names, finished sessions);
/// - 413/415: a body too large or not JSON; 422: a value outside what a field may hold;
/// - 429: a rate limit (per token, per crowd session or client); 503: the database does
///   not answer.
fn error_statuses(method: &str, path: &str, op: &Value) -> Vec<u16> {
    let has_path = path.contains('{');
    let params = op["parameters"].as_array().map_or(0, |p| p.len());
    let has_query = op["parameters"]
        .as_array()
        .is_some_and(|p| p.iter().any(|p| p["in"] == "query"));
    let has_body = op.get("requestBody").is_some();
    let secured = op.get("security").is_some();
    let write = method != "get";
    let api = path.starts_with("/api/");
    let mut s = Vec::new();
    if params > 0 || has_body {
        s.push(400);
    }
    if secured {
        s.extend([401, 403]);
    }
    if has_path {
        s.push(404);
    }
    if write && api {
        s.push(409);
    }
    if has_body {
        s.extend([413, 415]);
    }
    if has_body || has_query || has_path {
        s.push(422);
    }
    // Rate limits: per bearer token on every API operation (a token may be sent to any),
    // and per session and client address for the crowd's writes.
    if api {
        s.push(429);
    }
    if api || path == "/readyz" {
        s.push(503);
    }
    s
}

fn reason(status: u16) -> &'static str {
    match status {
        400 => "a parameter or the body could not be parsed",
        401 => "no bearer token, or a token this operation does not accept",
        403 => "the token is valid but may not do this",
        404 => "the resource (or one the request names) does not exist",
        409 => "the request conflicts with what is stored",
        412 => "the precondition (If-Match) does not hold",
        413 => "the body exceeds the size limit",
        415 => "the body is not JSON",
        422 => "a field holds a value it may not hold; `field` names it as a JSON pointer",
        429 => "rate limited; retry later",
        503 => "the database does not answer; retry later",
        _ => "error",
    }
}

fn problem_response(description: &str) -> Value {
    json!({
        "description": description,
        "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}
    })
}

/// Fills what is uniform across operations: the error responses, response descriptions,
/// the Problem schema's extension members, and request schemas that flatten a
/// `WorldInput` (utoipa writes those as an `allOf` with a closed `WorldInput`, which no
/// body can satisfy; the merged object says what the server accepts).
fn complete(doc: &mut Value) {
    if let Some(paths) = doc["paths"].as_object_mut() {
        for (path, item) in paths.iter_mut() {
            let Some(item) = item.as_object_mut() else {
                continue;
            };
            for (method, op) in item.iter_mut() {
                constrain_parameters(op);
                let statuses = error_statuses(method, path, op);
                let responses = op["responses"].as_object_mut().expect("responses");
                // Wildcards (`4XX`, `5XX`) say nothing a status-code check can use: the
                // statuses below replace them one by one.
                responses.retain(|code, _| code.parse::<u16>().is_ok());
                for (code, r) in responses.iter_mut() {
                    let n: u16 = code.parse().unwrap_or(0);
                    if n >= 400 {
                        let d = r["description"].as_str().unwrap_or("").to_string();
                        *r = problem_response(if d.is_empty() { reason(n) } else { &d });
                    } else if r["description"].as_str().unwrap_or("").is_empty() {
                        r["description"] = json!(match n {
                            201 => "created",
                            202 => "accepted",
                            204 => "done; no body",
                            304 => "not modified (the ETag matches)",
                            _ => "success",
                        });
                    }
                }
                for s in statuses {
                    responses
                        .entry(s.to_string())
                        .or_insert_with(|| problem_response(reason(s)));
                }
            }
        }
    }
    let schemas = &mut doc["components"]["schemas"];
    schemas["Problem"] = json!({
        "type": "object",
        "description": "An RFC 9457 problem document. Members beyond the listed ones (extensions) may appear.",
        "required": ["type", "title", "status", "detail"],
        "properties": {
            "type": {"type": "string", "format": "uri", "description": "A URI naming the problem type.",
                "example": "https://spat.dev/problems/invalid-field"},
            "title": {"type": "string", "description": "The HTTP reason phrase of the status."},
            "status": {"type": "integer", "format": "int32", "minimum": 100, "maximum": 599},
            "detail": {"type": "string", "description": "What went wrong, for a human."},
            "field": {"type": ["string", "null"],
                "description": "The request field the problem is about, when known: a JSON pointer (RFC 6901) into the request's input. Body members and array elements as in the body (`/configurations/0/rooms/1/surface/2/name`, `/items/2`), the lines of an NDJSON body counted from 0 like array elements (`/3/surface`), query parameters and headers as one segment named as documented (`/limit`, `/at`, `/Idempotency-Key`); the empty string is the whole body.",
                "example": "/configurations/0/rooms/0/surface/1/name"},
            "request_id": {"type": ["string", "null"], "description": "The request id (the `X-Request-Id` response header), when one was assigned."}
        },
        "additionalProperties": true
    });
    // Every time a response carries is epoch milliseconds (UTC): say so on each, so a
    // client needs no guess. (Times taken as input are `TimeInput`: epoch ms or RFC 3339.)
    for (_, v) in schemas.as_object_mut().into_iter().flatten() {
        let props = v.get_mut("properties").and_then(Value::as_object_mut);
        for (k, p) in props.into_iter().flatten() {
            let time_like =
                k.ends_with("_at") || matches!(k.as_str(), "at" | "first_seen" | "last_seen");
            let millis = p["$ref"] == "#/components/schemas/i64"
                || p["type"] == "integer"
                || p["type"] == json!(["integer", "null"]);
            let said = p["description"]
                .as_str()
                .is_some_and(|d| d.to_ascii_lowercase().contains("epoch"));
            if time_like && millis && !said {
                let d = p["description"].as_str().unwrap_or("").trim().to_string();
                let sep = if d.is_empty() { "" } else { " " };
                p["description"] = json!(format!("{d}{sep}Epoch milliseconds (UTC)."));
            }
        }
    }
    // Names follow `app/validate.rs::name`: 1–200 characters, not blank, no control
    // characters.
    for (k, v) in schemas.as_object_mut().into_iter().flatten() {
        if k.starts_with("New") && v["properties"]["name"]["type"] == "string" {
            v["properties"]["name"]["minLength"] = json!(1);
            v["properties"]["name"]["maxLength"] = json!(200);
            v["properties"]["name"]["pattern"] = json!(NAME_PATTERN);
        }
    }
    let world = schemas["WorldInput"].clone();
    for name in ["PlaceRequest", "PlanRequest"] {
        let s = &mut schemas[name];
        let Some(parts) = s["allOf"].as_array().cloned() else {
            continue;
        };
        let mut merged = json!({"type": "object", "properties": {}, "additionalProperties": false});
        for part in parts {
            let part = if part.get("$ref").is_some() {
                world.clone()
            } else {
                part
            };
            for (k, v) in part["properties"].as_object().into_iter().flatten() {
                merged["properties"][k] = v.clone();
            }
            if let Some(req) = part["required"].as_array() {
                merged["required"] = json!(req);
            }
        }
        merged["description"] = s["description"].clone();
        if let Some(ex) = s.get("example") {
            merged["example"] = ex.clone();
        }
        *s = merged;
    }
}

/// `app/validate.rs::name` as a regular expression: no control character, at least one
/// character that is not white space.
const NAME_PATTERN: &str = r"^[^\u0000-\u001f\u007f-\u009f]*[^\s\u0000-\u001f\u007f-\u009f][^\u0000-\u001f\u007f-\u009f]*$";

/// The ranges `app/validate.rs` enforces on the shared query and header parameters
/// (`page`, template versions, `idempotency_key`).
fn constrain_parameters(op: &mut Value) {
    for p in op["parameters"].as_array_mut().into_iter().flatten() {
        let name = p["name"].as_str().unwrap_or("").to_string();
        let schema = &mut p["schema"];
        match name.as_str() {
            "offset" => schema["minimum"] = json!(0),
            "limit" => {
                schema["minimum"] = json!(1);
                schema["maximum"] = json!(500);
                p["description"] = json!("Rows to return, 1–500 (default 50).");
            }
            "version" => schema["minimum"] = json!(1),
            "Idempotency-Key" => {
                schema["minLength"] = json!(1);
                schema["maxLength"] = json!(200);
                schema["pattern"] = json!("^[\\t -~]+$");
                p["description"] = json!(
                    "Names this request of this caller (the IETF Idempotency-Key draft). The \
                     same key with the same request replays the first outcome (200) and \
                     stores nothing new; the same key with a different request is a 422 \
                     `idempotency-key-reused`. Keys belong to the caller's token (another \
                     token's equal key is another key) and are forgotten 24 hours after \
                     first use."
                );
            }
            _ => {}
        }
    }
}
