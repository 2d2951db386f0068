-- A stored snapshot touches fewer b-trees (docs/design.md, "A snapshot"):
-- * the id is a plain rowid alias: ids stay increasing because no snapshot is ever deleted,
--   and SQLite no longer updates `sqlite_sequence` on every insert (AUTOINCREMENT);
-- * idempotency keys are unique per environment through a partial index, which holds only
--   the snapshots that carry a key, instead of a constraint indexing every row.
-- SQLite cannot drop a table constraint, so the table is copied.
CREATE TABLE snapshots_lean (
    id              INTEGER PRIMARY KEY,
    environment_id  INTEGER NOT NULL REFERENCES environments(id) ON DELETE CASCADE,
    surface         TEXT NOT NULL,
    observed_at     INTEGER NOT NULL,
    items           TEXT NOT NULL,
    kind            TEXT NOT NULL,
    out_of_order    INTEGER NOT NULL,
    idempotency_key TEXT,
    created_at      INTEGER NOT NULL,
    learn           INTEGER NOT NULL DEFAULT 1,
    fingerprint     TEXT
);
INSERT INTO snapshots_lean (id, environment_id, surface, observed_at, items, kind,
                            out_of_order, idempotency_key, created_at, learn, fingerprint)
SELECT id, environment_id, surface, observed_at, items, kind,
       out_of_order, idempotency_key, created_at, learn, fingerprint
FROM snapshots ORDER BY id;
DROP TABLE snapshots;
ALTER TABLE snapshots_lean RENAME TO snapshots;
CREATE INDEX snapshots_env_time ON snapshots(environment_id, observed_at, id);
CREATE INDEX snapshots_env_surface ON snapshots(environment_id, surface, observed_at);
CREATE INDEX snapshots_env_kind_time ON snapshots(environment_id, kind, observed_at);
CREATE UNIQUE INDEX snapshots_env_key ON snapshots(environment_id, idempotency_key)
    WHERE idempotency_key IS NOT NULL;
