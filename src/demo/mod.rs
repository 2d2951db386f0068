//! The demo household world, its 16 configurations, item catalogue and thesis tasks, and the crowd generator.
