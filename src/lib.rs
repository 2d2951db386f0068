//! The SPAT service: storage ([`store`]), background retraining ([`jobs`]), the HTTP API
//! ([`api`]) and the pages ([`pages`]). The algorithms live in the `spat-core` crate, the
//! generators and experiments in `spat-lab`.

pub mod api;
pub mod demo_load;
pub mod jobs;
pub mod pages;
pub mod store;
