-- One index fewer per stored snapshot (docs/design.md, "A snapshot"): the surface's
-- history and newest time and the environment's observation times and robot moves are
-- all found through one index on (environment, kind, surface, time). Every query that
-- looks snapshots up by surface also names the kind.
DROP INDEX snapshots_env_surface;
DROP INDEX snapshots_env_kind_time;
CREATE INDEX snapshots_env_kind_surface_time
    ON snapshots(environment_id, kind, surface, observed_at);
