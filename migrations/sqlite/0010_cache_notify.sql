-- Read caches across nodes: on PostgreSQL this migration adds triggers that announce
-- changes to pins, task settings, tasks, environment lists and tokens with NOTIFY. One
-- SQLite database file serves one process, whose writes tell its caches directly; this
-- migration only keeps the two schema histories in step.
SELECT 1;
