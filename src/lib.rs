//! The SPAT service, in layers (see `docs/design.md`): storage ([`store`]), the
//! application's use cases ([`app`]), background retraining ([`jobs`]), the HTTP transport
//! ([`api`]) and the pages ([`pages`]). The algorithms live in the `spat-core` crate, the
//! generators and experiments in `spat-lab`.

pub mod api;
pub mod app;
pub mod demo_load;
pub mod jobs;
pub mod metrics;
pub mod pages;
pub mod rosbridge;
pub mod store;
