//! The demo household world, its 16 configurations, item catalogue and thesis tasks, and the crowd generator.

pub mod crowd;
pub mod world;

pub use crowd::{CrowdSession, UnknownTask, UserKind, demo_dataset, generate, generate_sessions};
pub use world::{DemoWorld, ItemDef, TaskDef, household};
