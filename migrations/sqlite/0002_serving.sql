-- Background retraining and versioned templates (SQLite; the PostgreSQL set has the same schema).

-- A durable job queue. At most one pending retrain per task: `dedupe_key` is set while a job
-- is pending and cleared when a worker claims it. A running job holds a lease
-- (`owner`, `locked_until`); when the lease expires another worker may take it over.
CREATE TABLE jobs (
    id           INTEGER PRIMARY KEY AUTOINCREMENT,
    kind         TEXT NOT NULL,
    task_id      INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    state        TEXT NOT NULL,
    attempts     INTEGER NOT NULL,
    max_attempts INTEGER NOT NULL,
    run_at       INTEGER NOT NULL,
    locked_until INTEGER,
    owner        TEXT,
    dedupe_key   TEXT UNIQUE,
    last_error   TEXT,
    progress     TEXT,
    result       TEXT,
    created_at   INTEGER NOT NULL,
    updated_at   INTEGER NOT NULL,
    finished_at  INTEGER
);
CREATE INDEX jobs_due ON jobs(state, run_at);
CREATE INDEX jobs_task ON jobs(task_id, state);

-- Every training that completed and was accepted (one row per template version written).
CREATE TABLE job_runs (
    id          INTEGER PRIMARY KEY AUTOINCREMENT,
    job_id      INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
    task_id     INTEGER NOT NULL,
    owner       TEXT NOT NULL,
    attempt     INTEGER NOT NULL,
    started_at  INTEGER NOT NULL,
    finished_at INTEGER NOT NULL,
    outcome     TEXT NOT NULL
);

-- Immutable template versions: every model with its parameters, and the datasets.
CREATE TABLE template_versions (
    id           INTEGER PRIMARY KEY AUTOINCREMENT,
    task_id      INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    version      INTEGER NOT NULL,
    watermark    INTEGER NOT NULL,
    placements   INTEGER NOT NULL,
    code_version TEXT NOT NULL,
    etag         TEXT NOT NULL,
    template     TEXT NOT NULL,
    datasets     TEXT NOT NULL,
    job_id       INTEGER,
    duration_ms  INTEGER NOT NULL,
    trained_at   INTEGER NOT NULL,
    UNIQUE (task_id, version)
);

-- A caller's preferred hypothesis for an item of a task (thesis §8.3, local preferences).
CREATE TABLE template_pins (
    task_id        INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    item           TEXT NOT NULL,
    reference_kind TEXT NOT NULL,
    reference_name TEXT NOT NULL,
    created_at     INTEGER NOT NULL,
    PRIMARY KEY (task_id, item)
);
