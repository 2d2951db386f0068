-- Living environments and exact late data (thesis Ch. 7; docs/design.md).
-- A snapshot remembers whether it was learned from (Alg. 5) or only tracked (the thesis's
-- test phase), so a late snapshot can replay its surface's history exactly; and the
-- fingerprint of the request its idempotency key named.
ALTER TABLE snapshots ADD COLUMN learn BIGINT NOT NULL DEFAULT 1;
ALTER TABLE snapshots ADD COLUMN fingerprint TEXT;
-- Items and surfaces retired from an environment (JSON arrays): kept with their history,
-- no longer observed nor suggested.
ALTER TABLE environments ADD COLUMN retired_items TEXT NOT NULL DEFAULT '[]';
ALTER TABLE environments ADD COLUMN retired_surfaces TEXT NOT NULL DEFAULT '[]';
