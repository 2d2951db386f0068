//! The pure core of SPAT: poses and worlds ([`geometry`], [`model`]), template learning
//! from crowd placements (thesis Ch. 5–6, [`learn`]), temporal persistence models for
//! object search (Ch. 7, [`search`]) and the one deterministic random-number module
//! ([`rng`]) they share. Nothing here does I/O or knows about HTTP or databases; every
//! result is a function of its inputs and a seed.

pub mod geometry;
pub mod learn;
pub mod model;
pub mod rng;
pub mod search;
