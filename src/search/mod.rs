//! Object search with temporal persistence models (thesis Ch. 7, SPEC §6).
