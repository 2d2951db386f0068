//! SPAT's research code, kept out of the service: the demo world and crowd generators
//! ([`demo`]), synthetic and block-world placement generators ([`synthetic`], [`blocks`]),
//! the apartment and mobility simulators ([`sim`]), the thesis experiments ([`eval`]) and
//! the in-process benchmarks ([`bench`]). The service links it only for `spat demo`,
//! `serve --demo`, `spat eval` and `spat bench`.

pub mod bench;
pub mod blocks;
pub mod demo;
pub mod eval;
pub mod sim;
pub mod synthetic;
