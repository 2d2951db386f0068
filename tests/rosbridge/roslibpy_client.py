"""A ROS robot's view of SPAT through roslibpy (PyPI), written the way roslibpy's
documentation writes clients. Driven by tests/transport.rs; prints one JSON line of what
it saw. Environment: SPAT_WS_PORT, SPAT_REST_PORT, SPAT_TASK, SPAT_ENV, SPAT_ROBOT_TOKEN,
SPAT_ADMIN_TOKEN, SPAT_IMPORT_FILE, SPAT_ITEM (the template's item), SPAT_SEARCH_ITEM."""

import base64
import json
import os
import struct
import threading
import time
import urllib.request
import zlib

import roslibpy

env = os.environ
out = {}


def png_text(data):
    """Decodes the rosbridge PNG packing with the standard library only: RGB samples of an
    8-bit PNG are the bytes of the JSON text."""
    raw = base64.b64decode(data)
    assert raw[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(raw):
        (n,) = struct.unpack(">I", raw[pos : pos + 4])
        kind, body = raw[pos + 4 : pos + 8], raw[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and color == 2, "expected 8-bit RGB"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    data, stride, bpp = zlib.decompress(idat), width * 3, 3
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f, line = data[i], bytearray(data[i + 1 : i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return b"".join(rows).decode("utf8")


def wait_until(pred, seconds):
    end = time.time() + seconds
    while time.time() < end:
        if pred():
            return True
        time.sleep(0.05)
    return False


ros = roslibpy.Ros(
    host="127.0.0.1",
    port=int(env["SPAT_WS_PORT"]),
    headers={"Authorization": "Bearer " + env["SPAT_ROBOT_TOKEN"]},
)
ros.run(timeout=10)
proto = ros.factory._proto
statuses, pngs, fragments = [], [], {}
proto._message_handlers["status"] = statuses.append
proto._message_handlers["png"] = lambda m: pngs.append(json.loads(png_text(m["data"])))


def on_fragment(m):
    fragments.setdefault(m["id"], {})[m["num"]] = (m["data"], m["total"])


proto._message_handlers["fragment"] = on_fragment

task, envid = int(env["SPAT_TASK"]), int(env["SPAT_ENV"])


def call(name, args):
    service = roslibpy.Service(ros, name, "spat/Any")
    return dict(service.call(roslibpy.ServiceRequest(args), timeout=20))


# Services: the same arguments and JSON as REST.
tpl = call("/spat/get_template", {"task_id": task})
out["template_version"] = tpl["version"]
out["template_keys"] = sorted(tpl.keys())
plan = call("/spat/get_plan", {"task_id": task, "strategy": "optimal"})
out["plan_keys"] = sorted(plan.keys())
place = call("/spat/get_placement", {"task_id": task, "item": env["SPAT_ITEM"], "samples": 3, "seed": 1})
out["placement_keys"] = sorted(place.keys())
search = call("/spat/search", {"environment_id": envid, "item": env["SPAT_SEARCH_ITEM"]})
out["search_before"] = search["suggestion"]
try:
    call("/spat/get_template", {"task_id": 987654})
    out["missing_task"] = "answered"
except Exception as e:  # roslibpy raises with the service_response values
    out["missing_task"] = str(e)
try:
    call("/spat/no_such_service", {})
    out["unknown_service"] = "answered"
except Exception as e:
    out["unknown_service"] = str(e)

# Follow suggestions with a delta, publish two sweeps, see the suggestion move.
call("/spat/suggestion_filter", {"environment_id": envid, "items": [env["SPAT_SEARCH_ITEM"]], "delta": 0.05})
seen = []
suggestions = roslibpy.Topic(ros, "/spat/suggestions", "spat/Suggestion", throttle_rate=0, queue_length=10)
suggestions.subscribe(lambda m: seen.append(m["suggestion"]))
wait_until(lambda: len(seen) >= 1, 10)
snapshots = roslibpy.Topic(ros, "/spat/snapshots", "spat/Sweep")
now = int(time.time() * 1000)
item = env["SPAT_SEARCH_ITEM"]
snapshots.publish(roslibpy.Message({"environment_id": envid, "observed_at": now - 120000,
    "surfaces": [{"surface": "table", "items": [item]}, {"surface": "shelf", "items": []},
                 {"surface": "counter", "items": []}]}))
wait_until(lambda: "table" in seen, 10)
snapshots.publish(roslibpy.Message({"environment_id": envid, "observed_at": now - 60000,
    "surfaces": [{"surface": "table", "items": []}, {"surface": "shelf", "items": [item]},
                 {"surface": "counter", "items": []}]}))
wait_until(lambda: seen and seen[-1] == "shelf", 10)
out["suggestions_seen"] = seen
out["search_after"] = call("/spat/search", {"environment_id": envid, "item": item})["suggestion"]
suggestions.unsubscribe()

# A bad publish (unknown surface) is a status error with the REST problem type.
snapshots.publish(roslibpy.Message({"environment_id": envid, "surface": "roof", "items": []}))
# Unknown op and a malformed frame: status errors, the connection stays.
ros.send_on_ready(roslibpy.Message({"op": "teleport", "id": "t1"}))
proto.send_message(b"{not json")
wait_until(lambda: len(statuses) >= 5, 10)
out["statuses"] = [(s.get("problem") or {}).get("type") for s in statuses]

# PNG-compressed subscription and a fragmented service answer.
ros.send_on_ready(roslibpy.Message({"op": "call_service", "id": "frag1", "service": "/spat/get_template",
    "args": {"task_id": task}, "fragment_size": 500}))
wait_until(lambda: "frag1" in fragments and len(fragments["frag1"]) == next(iter(fragments["frag1"].values()))[1], 20)
parts = fragments.get("frag1", {})
whole = json.loads("".join(parts[i][0] for i in sorted(parts))) if parts else {}
out["fragments"] = len(parts)
out["fragmented_equals_whole"] = whole.get("values") == tpl

# Template update after an import (over REST with the admin token).
updates = []
templates = roslibpy.Topic(ros, "/spat/template_updates", "spat/TemplateVersion", compression="png")
templates.subscribe(lambda m: updates.append(m))
time.sleep(0.5)
with open(env["SPAT_IMPORT_FILE"], "rb") as f:
    req = urllib.request.Request(
        "http://127.0.0.1:%s/api/v1/tasks/%d/import" % (env["SPAT_REST_PORT"], task),
        data=f.read(), method="POST",
        headers={"Authorization": "Bearer " + env["SPAT_ADMIN_TOKEN"], "Content-Type": "application/json"})
    out["import_status"] = urllib.request.urlopen(req, timeout=30).status
wait_until(lambda: any(p.get("msg", {}).get("task_id") == task for p in pngs), 90)
out["png_updates"] = [p["msg"] for p in pngs if p.get("op") == "publish"]
ros.close()
print(json.dumps(out))
