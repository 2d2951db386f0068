-- Snapshot ingestion reads the pairs of one surface.
CREATE INDEX persistence_pairs_surface ON persistence_pairs(environment_id, surface);
