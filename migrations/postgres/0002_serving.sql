-- Background retraining and versioned templates (PostgreSQL; the SQLite set has the same schema).

-- A durable job queue. At most one pending retrain per task: `dedupe_key` is set while a job
-- is pending and cleared when a worker claims it. A running job holds a lease
-- (`owner`, `locked_until`); when the lease expires another worker may take it over.
CREATE TABLE jobs (
    id           BIGSERIAL PRIMARY KEY,
    kind         TEXT NOT NULL,
    task_id      BIGINT NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    state        TEXT NOT NULL,
    attempts     BIGINT NOT NULL,
    max_attempts BIGINT NOT NULL,
    run_at       BIGINT NOT NULL,
    locked_until BIGINT,
    owner        TEXT,
    dedupe_key   TEXT UNIQUE,
    last_error   TEXT,
    progress     TEXT,
    result       TEXT,
    created_at   BIGINT NOT NULL,
    updated_at   BIGINT NOT NULL,
    finished_at  BIGINT
);
CREATE INDEX jobs_due ON jobs(state, run_at);
CREATE INDEX jobs_task ON jobs(task_id, state);

-- Every training that completed and was accepted (one row per template version written).
CREATE TABLE job_runs (
    id          BIGSERIAL PRIMARY KEY,
    job_id      BIGINT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
    task_id     BIGINT NOT NULL,
    owner       TEXT NOT NULL,
    attempt     BIGINT NOT NULL,
    started_at  BIGINT NOT NULL,
    finished_at BIGINT NOT NULL,
    outcome     TEXT NOT NULL
);

-- Immutable template versions: every model with its parameters, and the datasets.
CREATE TABLE template_versions (
    id           BIGSERIAL PRIMARY KEY,
    task_id      BIGINT NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    version      BIGINT NOT NULL,
    watermark    BIGINT NOT NULL,
    placements   BIGINT NOT NULL,
    code_version TEXT NOT NULL,
    etag         TEXT NOT NULL,
    template     TEXT NOT NULL,
    datasets     TEXT NOT NULL,
    job_id       BIGINT,
    duration_ms  BIGINT NOT NULL,
    trained_at   BIGINT NOT NULL,
    UNIQUE (task_id, version)
);

-- A caller's preferred hypothesis for an item of a task (thesis §8.3, local preferences).
CREATE TABLE template_pins (
    task_id        BIGINT NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    item           TEXT NOT NULL,
    reference_kind TEXT NOT NULL,
    reference_name TEXT NOT NULL,
    created_at     BIGINT NOT NULL,
    PRIMARY KEY (task_id, item)
);
