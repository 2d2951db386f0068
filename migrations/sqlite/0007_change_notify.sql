-- Change feed across nodes: on PostgreSQL this migration adds triggers that announce
-- stored template versions and snapshots with NOTIFY. SQLite has no notification
-- channel (and one database file serves one node), so its feeds read the tables on a
-- short poll; this migration only keeps the two schema histories in step.
SELECT 1;
