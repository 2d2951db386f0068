//! `call_service`: the SPAT services, each the same use case and the same JSON as its REST
//! endpoint (docs/design.md: a transport turns its messages into `App` calls).
//!
//! | service                 | REST                                   | arguments            |
//! |-------------------------|----------------------------------------|----------------------|
//! | `/spat/get_template`    | `GET /api/v1/tasks/{id}/template`      | `task_id` + query    |
//! | `/spat/get_plan`        | `POST /api/v1/tasks/{id}/plan`         | `task_id` + body     |
//! | `/spat/get_placement`   | `POST /api/v1/tasks/{id}/place` (Eq. 5.1) | `task_id` + body  |
//! | `/spat/search`          | `GET /api/v1/environments/{id}/search` | `environment_id` + query |
//! | `/spat/suggestion_filter` | (rosbridge only) what `/spat/suggestions` follows | see `topics` |

use super::topics::SuggestionFilter;
use crate::app::auth::{Action, Resource};
use crate::app::placement::{PlaceRequest, PlanRequest};
use crate::app::search::SearchQuery;
use crate::app::templates::TemplateQuery;
use crate::app::{App, AppError, AppResult};
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

/// Services this bridge offers.
pub const SERVICES: &[&str] = &[
    "/spat/get_template",
    "/spat/get_plan",
    "/spat/get_placement",
    "/spat/search",
    "/spat/suggestion_filter",
];

/// What a service call did: the values to answer with, or a new suggestion filter.
pub enum Outcome {
    Values(Value),
    Filter(SuggestionFilter, Value),
}

/// Takes the id argument `key` out of `args`.
fn take_id(args: &mut Map<String, Value>, key: &str) -> AppResult<i64> {
    match args.remove(key) {
        Some(Value::Number(n)) => n
            .as_i64()
            .ok_or_else(|| AppError::invalid(key, "must be an integer")),
        Some(Value::String(s)) => s
            .trim()
            .parse()
            .map_err(|_| AppError::invalid(key, "must be an integer")),
        Some(_) => Err(AppError::invalid(key, "must be an integer")),
        None => Err(AppError::invalid(key, "is required")),
    }
}

/// Refuses arguments outside `allowed`.
fn only(args: &Map<String, Value>, allowed: &[&str]) -> AppResult<()> {
    match args.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(AppError::invalid(
            k.as_str(),
            "is not an argument of this service",
        )),
        None => Ok(()),
    }
}

fn parse<T: DeserializeOwned>(args: Map<String, Value>) -> AppResult<T> {
    serde_json::from_value(Value::Object(args)).map_err(|e| AppError::BadRequest(e.to_string()))
}

/// Query-string arguments arrive as strings over REST; here a JSON number or boolean is
/// accepted too and read as its text.
fn as_query_strings(args: Map<String, Value>) -> Map<String, Value> {
    args.into_iter()
        .map(|(k, v)| {
            let v = match v {
                Value::Number(n) => Value::String(n.to_string()),
                Value::Bool(b) => Value::String(b.to_string()),
                other => other,
            };
            (k, v)
        })
        .collect()
}

fn to_value(v: &impl serde::Serialize) -> AppResult<Value> {
    serde_json::to_value(v).map_err(|e| AppError::internal(e.to_string()))
}

/// Runs `service` with `args` (a JSON object, or absent/`[]`/`null` = no arguments).
/// `token` is the connection's bearer token: environment data is private to whoever the
/// access model lets read it (`App::authorize`), exactly as on REST.
pub async fn call(
    app: &App,
    token: Option<&str>,
    service: &str,
    args: Option<Value>,
) -> AppResult<Outcome> {
    let mut args = match args {
        None | Some(Value::Null) => Map::new(),
        Some(Value::Object(m)) => m,
        Some(Value::Array(a)) if a.is_empty() => Map::new(),
        Some(_) => return Err(AppError::BadRequest("args must be a JSON object".into())),
    };
    match service {
        "/spat/get_template" => {
            let id = take_id(&mut args, "task_id")?;
            app.authorize_task_answers(token, id).await?;
            only(&args, &["version", "valid", "alpha", "delta"])?;
            let q: TemplateQuery = parse(args)?;
            let r = app.template(id, q).await?;
            let v = serde_json::from_str(&r.json).map_err(|e| AppError::internal(e.to_string()))?;
            Ok(Outcome::Values(v))
        }
        "/spat/get_plan" => {
            let id = take_id(&mut args, "task_id")?;
            app.authorize_task_answers(token, id).await?;
            let r: PlanRequest = parse(args)?;
            Ok(Outcome::Values(to_value(&app.plan(id, r).await?)?))
        }
        "/spat/get_placement" => {
            let id = take_id(&mut args, "task_id")?;
            app.authorize_task_answers(token, id).await?;
            let r: PlaceRequest = parse(args)?;
            Ok(Outcome::Values(to_value(&app.place(id, r).await?)?))
        }
        "/spat/search" => {
            let id = take_id(&mut args, "environment_id")?;
            app.authorize(token, Resource::Environment(id), Action::Read)
                .await?;
            only(&args, &["item", "at", "strategy", "seed"])?;
            let q: SearchQuery = parse(as_query_strings(args))?;
            Ok(Outcome::Values(to_value(&app.search(id, q).await?)?))
        }
        "/spat/suggestion_filter" => {
            let id = take_id(&mut args, "environment_id")?;
            app.authorize(token, Resource::Environment(id), Action::Read)
                .await?;
            only(&args, &["items", "delta", "strategy"])?;
            let f = SuggestionFilter::new(app, id, args).await?;
            let echo = f.describe();
            Ok(Outcome::Filter(f, echo))
        }
        other => Err(AppError::NotFound(format!(
            "service {other:?} does not exist; services: {}",
            SERVICES.join(", ")
        ))),
    }
}
