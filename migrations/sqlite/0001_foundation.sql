-- SPAT foundation schema (SQLite). Timestamps are epoch milliseconds.
-- migrations/postgres/0001_foundation.sql holds the same schema for PostgreSQL.

CREATE TABLE settings (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);

CREATE TABLE worlds (
    id          INTEGER PRIMARY KEY AUTOINCREMENT,
    name        TEXT NOT NULL UNIQUE,
    description TEXT NOT NULL,
    created_at  INTEGER NOT NULL
);

-- One instance of a world's layout (thesis §4.2.2); the layout is the thesis JSON shape.
CREATE TABLE world_configurations (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    world_id   INTEGER NOT NULL REFERENCES worlds(id) ON DELETE CASCADE,
    name       TEXT NOT NULL,
    layout     TEXT NOT NULL,
    created_at INTEGER NOT NULL,
    UNIQUE (world_id, name)
);

CREATE TABLE items (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    name       TEXT NOT NULL UNIQUE,
    width      REAL NOT NULL,
    depth      REAL NOT NULL,
    created_at INTEGER NOT NULL
);

CREATE TABLE tasks (
    id          INTEGER PRIMARY KEY AUTOINCREMENT,
    name        TEXT NOT NULL UNIQUE,
    description TEXT NOT NULL,
    world_id    INTEGER NOT NULL REFERENCES worlds(id) ON DELETE CASCADE,
    items       TEXT NOT NULL,
    created_at  INTEGER NOT NULL
);

-- A crowd session: one user, one world configuration (or an imported demonstration).
CREATE TABLE crowd_sessions (
    id               INTEGER PRIMARY KEY AUTOINCREMENT,
    task_id          INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    configuration_id INTEGER NOT NULL REFERENCES world_configurations(id) ON DELETE CASCADE,
    token_hash       TEXT NOT NULL,
    source           TEXT NOT NULL,
    external_id      TEXT,
    created_at       INTEGER NOT NULL,
    completed_at     INTEGER,
    completion_code  TEXT,
    UNIQUE (task_id, external_id)
);

-- One demonstrated placement d (thesis §4.2.3): pose of the item in the surface frame.
CREATE TABLE placements (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    session_id INTEGER NOT NULL REFERENCES crowd_sessions(id) ON DELETE CASCADE,
    task_id    INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    item       TEXT NOT NULL,
    surface    TEXT NOT NULL,
    x          REAL NOT NULL,
    y          REAL NOT NULL,
    theta      REAL NOT NULL,
    seq        INTEGER NOT NULL,
    created_at INTEGER NOT NULL,
    UNIQUE (session_id, seq)
);
CREATE INDEX placements_task ON placements(task_id, id);

-- A robot's real world (thesis Ch. 7): surfaces and items, with its own robot token.
CREATE TABLE environments (
    id               INTEGER PRIMARY KEY AUTOINCREMENT,
    name             TEXT NOT NULL UNIQUE,
    surfaces         TEXT NOT NULL,
    items            TEXT NOT NULL,
    robot_token_hash TEXT NOT NULL,
    seed             INTEGER NOT NULL,
    stats            TEXT NOT NULL,
    created_at       INTEGER NOT NULL
);

-- Every observation snapshot is kept, in time order per environment.
CREATE TABLE snapshots (
    id              INTEGER PRIMARY KEY AUTOINCREMENT,
    environment_id  INTEGER NOT NULL REFERENCES environments(id) ON DELETE CASCADE,
    surface         TEXT NOT NULL,
    observed_at     INTEGER NOT NULL,
    items           TEXT NOT NULL,
    kind            TEXT NOT NULL,
    out_of_order    INTEGER NOT NULL,
    idempotency_key TEXT,
    created_at      INTEGER NOT NULL,
    UNIQUE (environment_id, idempotency_key)
);
CREATE INDEX snapshots_env_time ON snapshots(environment_id, observed_at, id);
CREATE INDEX snapshots_env_surface ON snapshots(environment_id, surface, observed_at);

-- Temporal persistence model state per (item, surface) pair (Alg. 5), kept in step with snapshots.
CREATE TABLE persistence_pairs (
    environment_id INTEGER NOT NULL REFERENCES environments(id) ON DELETE CASCADE,
    item           TEXT NOT NULL,
    surface        TEXT NOT NULL,
    state          TEXT NOT NULL,
    updated_at     INTEGER NOT NULL,
    PRIMARY KEY (environment_id, item, surface)
);

-- Idempotent bulk imports: a retried key returns the stored outcome.
CREATE TABLE imports (
    idempotency_key TEXT PRIMARY KEY,
    task_id         INTEGER NOT NULL REFERENCES tasks(id) ON DELETE CASCADE,
    sessions        INTEGER NOT NULL,
    placements      INTEGER NOT NULL,
    created_at      INTEGER NOT NULL
);
