// A browser dashboard's view of SPAT through roslibjs (npm `roslib`), in the style of its
// documentation: authenticate() with the robot token, call services, follow suggestions
// as CBOR, template updates as PNG. Driven by tests/transport.rs; prints one JSON line.
import { Ros, Service, Topic } from "roslib";
import { readFileSync } from "node:fs";

const env = process.env;
const out = {};
const task = Number(env.SPAT_TASK);
const envId = Number(env.SPAT_ENV);
const item = env.SPAT_SEARCH_ITEM;

const ros = new Ros({ url: `ws://127.0.0.1:${env.SPAT_WS_PORT}/rosbridge` });
await new Promise((ok, fail) => {
  ros.on("connection", ok);
  ros.on("error", fail);
});
const statuses = [];
ros.on("status", (s) => statuses.push(s));
ros.authenticate(env.SPAT_ROBOT_TOKEN, "dashboard", "spat", "", Date.now(), "user", 0);

const call = (name, args) =>
  new Promise((ok, fail) =>
    new Service({ ros, name, serviceType: "spat/Any" }).callService(args, ok, fail),
  );
const until = async (pred, ms) => {
  const end = Date.now() + ms;
  while (Date.now() < end && !pred()) await new Promise((r) => setTimeout(r, 50));
};

const tpl = await call("/spat/get_template", { task_id: task });
out.template_version = tpl.version;
out.plan_version = (await call("/spat/get_plan", { task_id: task })).version;
out.placement_item = (await call("/spat/get_placement", { task_id: task, item: env.SPAT_ITEM })).item ?? null;
out.search_before = (await call("/spat/search", { environment_id: envId, item })).suggestion;
out.bad_args = await call("/spat/search", { environment_id: envId, item: "ghost" }).then(
  () => "answered",
  (problem) => problem.type,
);

await call("/spat/suggestion_filter", { environment_id: envId, items: [item], delta: 0.05 });
const seen = [];
const suggestions = new Topic({ ros, name: "/spat/suggestions", messageType: "spat/Suggestion", compression: "cbor" });
suggestions.subscribe((m) => seen.push(m.suggestion));
await until(() => seen.length >= 1, 10000);
const snapshots = new Topic({ ros, name: "/spat/snapshots", messageType: "spat/Sweep" });
snapshots.publish({
  environment_id: envId,
  observed_at: Date.now() - 30000,
  surfaces: [
    { surface: "table", items: [] },
    { surface: "shelf", items: [] },
    { surface: "counter", items: [item] },
  ],
});
await until(() => seen.at(-1) === "counter", 10000);
out.cbor_suggestions = seen;
suggestions.unsubscribe();

const updates = [];
const templates = new Topic({ ros, name: "/spat/template_updates", messageType: "spat/TemplateVersion", compression: "png" });
templates.subscribe((m) => updates.push(m));
await new Promise((r) => setTimeout(r, 500));
const res = await fetch(`http://127.0.0.1:${env.SPAT_REST_PORT}/api/v1/tasks/${task}/import`, {
  method: "POST",
  headers: { Authorization: `Bearer ${env.SPAT_ADMIN_TOKEN}`, "Content-Type": "application/json" },
  body: readFileSync(env.SPAT_IMPORT_FILE2),
});
out.import_status = res.status;
await until(() => updates.some((u) => u.task_id === task), 90000);
out.png_updates = updates;
out.statuses = statuses.map((s) => s.problem?.type ?? null);
ros.close();
console.log(JSON.stringify(out));
process.exit(0);
