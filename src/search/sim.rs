//! Simulators for the experiments.
