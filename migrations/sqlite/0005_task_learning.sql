-- Learning settings of a task (thesis Ch. 5–6 parameters, the public flag of
-- docs/access.md), a one-version parameter override of POST …/train, and the request
-- fingerprint beside a remembered import key (app/idempotency.rs).

-- One row per task that has settings; a task without a row has the default parameters
-- and is not public.
CREATE TABLE task_settings (
    task_id    INTEGER PRIMARY KEY REFERENCES tasks(id) ON DELETE CASCADE,
    params     TEXT NOT NULL,
    public     INTEGER NOT NULL,
    updated_at INTEGER NOT NULL
);

-- Parameters for the next trained version only; the retrain that uses them removes them.
CREATE TABLE train_overrides (
    task_id    INTEGER PRIMARY KEY REFERENCES tasks(id) ON DELETE CASCADE,
    params     TEXT NOT NULL,
    created_at INTEGER NOT NULL
);

ALTER TABLE imports ADD COLUMN fingerprint TEXT;
