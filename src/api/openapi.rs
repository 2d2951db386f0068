//! The OpenAPI document: every operation of the REST API, its schemas and its security
//! schemes. `openapi/openapi.json` is this document, committed; a test fails on drift.

use super::{environments, pins, placement, search, tasks, templates, worlds};
use utoipa::OpenApi;
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};

struct SecurityAddon;

impl utoipa::Modify for SecurityAddon {
    fn modify(&self, api: &mut utoipa::openapi::OpenApi) {
        let c = api.components.get_or_insert_with(Default::default);
        for (name, what) in [
            (
                "admin",
                "the admin token (SPAT_ADMIN_TOKEN, or printed at first start)",
            ),
            ("session", "the token a crowd session got when it started"),
            (
                "robot",
                "the robot token an environment got when it was created",
            ),
        ] {
            c.add_security_scheme(
                name,
                SecurityScheme::Http(
                    HttpBuilder::new()
                        .scheme(HttpAuthScheme::Bearer)
                        .description(Some(what))
                        .build(),
                ),
            );
        }
    }
}

#[derive(OpenApi)]
#[openapi(
    info(title = "SPAT", description = "Spatial and temporal pick-and-place templates learned from crowd demonstrations and robot observations."),
    paths(
        super::healthz, super::readyz, super::metrics,
        worlds::create_world, worlds::list_worlds, worlds::get_world, worlds::delete_world,
        worlds::add_configuration, worlds::list_configurations, worlds::get_configuration,
        worlds::create_item, worlds::list_items,
        tasks::create_task, tasks::list_tasks, tasks::get_task, tasks::delete_task, tasks::task_placements,
        tasks::start_session, tasks::get_session, tasks::post_placement, tasks::complete_session, tasks::import,
        environments::create_environment, environments::list_environments, environments::get_environment,
        environments::post_snapshot, environments::list_snapshots,
    ),
    modifiers(&SecurityAddon),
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
    doc
}
