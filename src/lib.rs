//! SPAT: spatial and temporal pick-and-place templates learned from what crowds and robots
//! show and see.
//!
//! The pure algorithm code ([`geometry`], [`learn`], [`search`], [`demo`], [`eval`]) does no
//! I/O and builds without the `server` feature; the service ([`store`], [`api`], [`jobs`])
//! needs it.

#[cfg(feature = "server")]
pub mod api;
pub mod bench;
pub mod demo;
#[cfg(feature = "server")]
pub mod demo_load;
pub mod eval;
pub mod geometry;
#[cfg(feature = "server")]
pub mod jobs;
pub mod learn;
pub mod model;
#[cfg(feature = "server")]
pub mod pages;
pub mod search;
#[cfg(feature = "server")]
pub mod store;
