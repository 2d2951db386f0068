-- Scoped API tokens minted by the admin (docs/access.md). Only the SHA-256 of a token is
-- stored; `revoked_at` is set once and checked on every request, so a revocation holds at
-- once on every node.
CREATE TABLE api_tokens (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    name TEXT NOT NULL,
    scope TEXT NOT NULL CHECK (scope IN ('read', 'robot', 'researcher')),
    environment_id INTEGER REFERENCES environments(id) ON DELETE CASCADE,
    task_id INTEGER REFERENCES tasks(id) ON DELETE CASCADE,
    token_hash TEXT NOT NULL UNIQUE,
    created_at INTEGER NOT NULL,
    expires_at INTEGER,
    revoked_at INTEGER
);
