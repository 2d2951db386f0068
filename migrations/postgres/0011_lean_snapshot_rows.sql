-- Idempotency keys are unique per environment through a partial index, which holds only
-- the snapshots that carry a key, instead of a constraint indexing every row (docs/design.md,
-- "A snapshot").
ALTER TABLE snapshots DROP CONSTRAINT snapshots_environment_id_idempotency_key_key;
CREATE UNIQUE INDEX snapshots_env_key ON snapshots(environment_id, idempotency_key)
    WHERE idempotency_key IS NOT NULL;
