-- Change feed across nodes (docs/design.md, "Pushed changes"): the database itself
-- announces stored template versions and snapshots on the channel `spat_changes`, so a
-- node that did not write still wakes its SSE streams and rosbridge subscriptions.
-- Statement-level triggers over the transition table send one notification per task or
-- environment per statement (PostgreSQL folds identical payloads of one transaction), so
-- a bulk upload of a million snapshots costs a handful of notifications, not a million.

CREATE FUNCTION spat_notify_template_versions() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE t BIGINT;
BEGIN
    FOR t IN SELECT DISTINCT task_id FROM new_rows LOOP
        PERFORM pg_notify('spat_changes', 'template:' || t);
    END LOOP;
    RETURN NULL;
END $$;

CREATE TRIGGER template_versions_notify AFTER INSERT ON template_versions
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_template_versions();

CREATE FUNCTION spat_notify_snapshots() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE e BIGINT;
BEGIN
    FOR e IN SELECT DISTINCT environment_id FROM new_rows LOOP
        PERFORM pg_notify('spat_changes', 'snapshots:' || e);
    END LOOP;
    RETURN NULL;
END $$;

CREATE TRIGGER snapshots_notify AFTER INSERT ON snapshots
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_snapshots();
