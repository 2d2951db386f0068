"""Schemathesis hooks for tests/contract.rs: valid example requests for every write
operation, so the fuzzer reaches the write paths (worlds, items, tasks, sessions,
placements, imports, environments, snapshots, moves, pins, deletes) with real 2xx
answers, not only 4xx.

The fixtures are made over HTTP against the server under test (`SPAT_BASE`, admin token
`SPAT_ADMIN`) the first time schemathesis asks for examples. Robot and session calls carry
their own bearer token in the case; every other operation gets the admin token from the
schemathesis configuration the test writes.
"""

import json
import os
import time
import urllib.request
import uuid

import schemathesis

BASE = os.environ["SPAT_BASE"]
ADMIN = os.environ["SPAT_ADMIN"]
_fixtures = None


def call(method, path, body=None, token=ADMIN):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(BASE + path, data=data, method=method)
    req.add_header("Content-Type", "application/json")
    if token:
        req.add_header("Authorization", "Bearer " + token)
    with urllib.request.urlopen(req) as r:
        text = r.read()
        return json.loads(text) if text else None


def unique(prefix):
    return f"{prefix} {uuid.uuid4().hex[:10]}"


def all_placements(items, surface):
    """One placement of every item a session must place, at the surface centre."""
    out = []
    for it in items:
        for _ in range(it["count"]):
            out.append({"item": it["item"], "surface": surface,
                        "pose": {"x": 0.0, "y": 0.0, "theta": 0.0}, "seq": len(out)})
    return out


def fixtures():
    global _fixtures
    if _fixtures is not None:
        return _fixtures
    world = call("GET", "/api/v1/worlds?limit=1")["items"][0]
    config = call("GET", f"/api/v1/worlds/{world['id']}/configurations")[0]
    task = call("GET", "/api/v1/tasks?limit=1")["items"][0]
    surfaces = [s["name"] for room in config["layout"]["rooms"] for s in room["surface"]]
    items = [i["item"] for i in task["items"]]
    # The robot's environment and the two crowd sessions come from the test, which puts
    # their tokens in the schemathesis configuration.
    made = json.loads(os.environ["SPAT_FIXTURES"])
    env, s1, s2 = made["env"], made["s1"], made["s2"]
    doomed_world = call("POST", "/api/v1/worlds", {
        "name": unique("Doomed world"),
        "configurations": [{"name": "only", "rooms": config["layout"]["rooms"]}]})
    doomed_task = call("POST", "/api/v1/tasks", {
        "name": unique("Doomed task"), "world_id": world["id"], "items": task["items"]})
    # A pin needs a trained template: train now and wait for the job.
    job = call("POST", f"/api/v1/tasks/{task['id']}/train")
    for _ in range(600):
        job = call("GET", f"/api/v1/jobs/{job['id']}")
        if job["state"] in ("succeeded", "failed"):
            break
        time.sleep(0.1)
    assert job["state"] == "succeeded", job
    model = call("GET", f"/api/v1/tasks/{task['id']}/template")["models"][0]
    pin = (model["item"], {"reference": model["reference"]})
    call("PUT", f"/api/v1/tasks/{task['id']}/pins/{pin[0]}", pin[1])
    s1_surface = s1["configuration"]["layout"]["rooms"][0]["surface"][0]["name"]
    _fixtures = dict(world=world, config=config, task=task, surfaces=surfaces, items=items,
                     env=env, s1=s1, s1_surface=s1_surface, s2=s2,
                     doomed_world=doomed_world, doomed_task=doomed_task, pin=pin)
    return _fixtures


def examples_for(method, path, f):
    """(path parameters, headers, body) of valid requests for one operation."""
    task_id, world_id, env_id = f["task"]["id"], f["world"]["id"], f["env"]["environment"]["id"]
    layout_rooms = f["config"]["layout"]["rooms"]
    s1, s2 = f["s1"], f["s2"]
    surfaces, items = f["surfaces"], f["items"]
    table = {
        ("POST", "/api/v1/worlds"): [({}, {}, {
            "name": unique("Flat"),
            "configurations": [{"name": "as built", "rooms": layout_rooms}]})],
        ("POST", "/api/v1/worlds/{id}/configurations"): [
            ({"id": world_id}, {}, {"name": unique("variant"), "rooms": layout_rooms})],
        ("DELETE", "/api/v1/worlds/{id}"): [({"id": f["doomed_world"]["id"]}, {}, None)],
        ("POST", "/api/v1/items"): [({}, {}, {
            "name": unique("cup"), "footprint": {"width": 0.08, "depth": 0.08}})],
        ("POST", "/api/v1/tasks"): [({}, {}, {
            "name": unique("Set the table"), "world_id": world_id,
            "items": f["task"]["items"]})],
        ("DELETE", "/api/v1/tasks/{id}"): [({"id": f["doomed_task"]["id"]}, {}, None)],
        ("POST", "/api/v1/tasks/{id}/sessions"): [({"id": task_id}, {}, None)],
        ("POST", "/api/v1/sessions/{id}/placements"): [(
            {"id": s1["session"]["id"]}, {},
            all_placements(s1["items"], f["s1_surface"])[0])],
        ("POST", "/api/v1/sessions/{id}/complete"): [(
            {"id": s2["session"]["id"]}, {}, None)],
        ("POST", "/api/v1/tasks/{id}/import"): [(
            {"id": task_id}, {"Idempotency-Key": uuid.uuid4().hex},
            [{"configuration_id": s2["configuration"]["id"], "external_id": unique("lab"),
              "placements": all_placements(s2["items"],
                                           s2["configuration"]["layout"]["rooms"][0]["surface"][0]["name"])}])],
        ("POST", "/api/v1/tasks/{id}/train"): [({"id": task_id}, {}, None)],
        ("PUT", "/api/v1/tasks/{id}/pins/{item}"): [(
            {"id": task_id, "item": f["pin"][0]}, {}, f["pin"][1])],
        ("DELETE", "/api/v1/tasks/{id}/pins/{item}"): [({"id": task_id, "item": f["pin"][0]}, {}, None)],
        ("POST", "/api/v1/environments"): [({}, {}, {
            "name": unique("Flat of a robot"), "surfaces": surfaces[:2], "items": items[:2]})],
        ("POST", "/api/v1/environments/{id}/snapshots"): [(
            {"id": env_id}, {"Idempotency-Key": uuid.uuid4().hex},
            {"surface": surfaces[0], "items": items[:1]})],
        ("POST", "/api/v1/environments/{id}/moves"): [(
            {"id": env_id}, {"Idempotency-Key": uuid.uuid4().hex},
            {"item": items[0], "from": surfaces[0], "to": surfaces[1]})],
    }
    return table.get((method, path), [])


# The fixtures are made now, as schemathesis loads this module, and not the first time an
# operation asks for examples: they train a template, and schemathesis charges the time an
# operation spends producing its examples to that operation's share of --max-time. An
# operation whose share ran out keeps only the examples produced so far, so the one that
# happened to make the fixtures lost its valid example (it was the robot move's).
fixtures()


@schemathesis.hook
def before_add_examples(context, examples):
    op = context.operation
    ours = []
    for params, headers, body in examples_for(op.method.upper(), op.path, fixtures()):
        kwargs = {"path_parameters": params, "headers": dict(headers)}
        if body is not None:
            kwargs["body"] = body
            kwargs["media_type"] = "application/json"
        ours.append(op.Case(**kwargs))
    # First in the list, so a share that runs out while the schema's own examples are
    # produced still keeps them.
    examples[:0] = ours


@schemathesis.hook
def after_call(context, case, response):
    """Keeps the refused robot moves (status and problem) for the test to print: the move
    is the write most sensitive to what the fuzzer stored before it."""
    log = os.environ.get("SPAT_MOVE_LOG")
    if not log or not case.operation.path.endswith("/moves"):
        return
    ours = isinstance(case.body, dict) and case.body.get("from") == fixtures()["surfaces"][0]
    if (response.status_code < 400 or response.status_code in (400, 401, 405)) and not ours:
        return  # bad ids, taken tokens and other methods are probed on purpose
    with open(log, "a") as f:
        f.write(json.dumps({"status": response.status_code, "body": case.body, "ours": ours,
                            "headers": {k: v for k, v in (case.headers or {}).items()},
                            "path": case.path_parameters,
                            "problem": response.text[:300]}, default=str) + "\n")
