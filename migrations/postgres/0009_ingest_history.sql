-- Late data replays only the late surface's events and reads the environment's observation
-- times for the TP Random range (app::persistence::BatchModel). The times come from this
-- index alone (environment, kind, time), and the robot moves, which the replay needs from
-- every surface, are found by it without reading the observations.
CREATE INDEX snapshots_env_kind_time ON snapshots(environment_id, kind, observed_at);
