//! SPAT: spatial and temporal pick-and-place templates learned from what crowds and robots
//! show and see.
//!
//! The pure algorithm code ([`geometry`], [`learn`], [`search`], [`demo`], [`eval`]) does no
//! I/O and builds without the `server` feature; the service ([`store`], [`api`], [`jobs`])
//! needs it.

pub mod bench;
pub mod demo;
pub mod eval;
pub mod geometry;
pub mod learn;
pub mod model;
pub mod search;
