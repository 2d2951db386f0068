-- Read caches across nodes (docs/design.md, "Read caches"): besides the template versions
-- and snapshots of `change_notify`, the database announces on `spat_changes` every change
-- a node's in-memory read cache depends on, so a node that did not write drops what it
-- holds: `task:<id>` for a task's pins, settings (the `public` flag) and its deletion,
-- `environment:<id>` for an environment's item and surface lists, `tokens:<id>` for a
-- scoped token minted, revoked or removed. Statement-level where a statement may touch
-- many rows; identical payloads of one transaction are delivered once.

CREATE FUNCTION spat_notify_task_rows() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE t BIGINT;
BEGIN
    IF TG_OP = 'DELETE' THEN
        FOR t IN SELECT DISTINCT task_id FROM old_rows LOOP
            PERFORM pg_notify('spat_changes', 'task:' || t);
        END LOOP;
    ELSE
        FOR t IN SELECT DISTINCT task_id FROM new_rows LOOP
            PERFORM pg_notify('spat_changes', 'task:' || t);
        END LOOP;
    END IF;
    RETURN NULL;
END $$;

CREATE TRIGGER template_pins_notify_insert AFTER INSERT ON template_pins
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();
CREATE TRIGGER template_pins_notify_update AFTER UPDATE ON template_pins
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();
CREATE TRIGGER template_pins_notify_delete AFTER DELETE ON template_pins
    REFERENCING OLD TABLE AS old_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();
CREATE TRIGGER task_settings_notify_insert AFTER INSERT ON task_settings
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();
CREATE TRIGGER task_settings_notify_update AFTER UPDATE ON task_settings
    REFERENCING NEW TABLE AS new_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();
CREATE TRIGGER task_settings_notify_delete AFTER DELETE ON task_settings
    REFERENCING OLD TABLE AS old_rows
    FOR EACH STATEMENT EXECUTE FUNCTION spat_notify_task_rows();

CREATE FUNCTION spat_notify_task_deleted() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM pg_notify('spat_changes', 'task:' || OLD.id);
    RETURN NULL;
END $$;

CREATE TRIGGER tasks_notify_delete AFTER DELETE ON tasks
    FOR EACH ROW EXECUTE FUNCTION spat_notify_task_deleted();

-- Only the list columns: the `stats` update of every snapshot is announced as
-- `snapshots:<id>` already.
CREATE FUNCTION spat_notify_environment_lists() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM pg_notify('spat_changes', 'environment:' || NEW.id);
    RETURN NULL;
END $$;

CREATE TRIGGER environments_notify_lists
    AFTER UPDATE OF surfaces, items, retired_surfaces, retired_items ON environments
    FOR EACH ROW EXECUTE FUNCTION spat_notify_environment_lists();

CREATE FUNCTION spat_notify_tokens() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    IF TG_OP = 'DELETE' THEN
        PERFORM pg_notify('spat_changes', 'tokens:' || OLD.id);
    ELSE
        PERFORM pg_notify('spat_changes', 'tokens:' || NEW.id);
    END IF;
    RETURN NULL;
END $$;

CREATE TRIGGER api_tokens_notify AFTER INSERT OR UPDATE OR DELETE ON api_tokens
    FOR EACH ROW EXECUTE FUNCTION spat_notify_tokens();
