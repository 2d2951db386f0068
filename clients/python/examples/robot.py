"""A robot's day with SPAT, through the generated Python client (clients/python/spat-client).

    python robot.py BASE_URL ADMIN_TOKEN

Creates an environment over the demo world's surfaces, posts a sweep of snapshots (one per
surface, the robot's observations, thesis Ch. 7), asks where an item is, and reads a
task's template and execution plan (thesis Ch. 5-6). Exits non-zero on any failure.
"""

import sys
import time
import uuid

from spat_client import AuthenticatedClient, Client
from spat_client.api.environments import create_environment, post_snapshot
from spat_client.api.search import search
from spat_client.api.tasks import list_tasks
from spat_client.api.templates import get_plan, get_template
from spat_client.api.worlds import list_configurations
from spat_client.models import NewEnvironment, PlanStrategy, Problem, SnapshotInput


def ok(answer, what):
    if answer is None or isinstance(answer, Problem):
        raise SystemExit(f"{what} failed: {answer}")
    return answer


def main(base, admin_token):
    public = Client(base_url=base)
    admin = AuthenticatedClient(base_url=base, token=admin_token)

    tasks = ok(list_tasks.sync(client=public), "list tasks").items
    task = next(t for t in tasks if t.name == "napkin")
    config = ok(list_configurations.sync(task.world_id, client=public), "configurations")[0]
    surfaces = [s.name for room in config.layout.rooms for s in room.surface][:4]
    items = [i.item for i in task.items]

    created = ok(create_environment.sync(client=admin, body=NewEnvironment(
        name=f"robot example {uuid.uuid4().hex[:8]}", surfaces=surfaces, items=items)),
        "create environment")
    env_id = created.environment.id
    robot = AuthenticatedClient(base_url=base, token=created.robot_token)
    print(f"environment {env_id} over {surfaces}")

    # One sweep: every surface looked at once; the first holds the first two items.
    now = int(time.time() * 1000)
    for n, surface in enumerate(surfaces):
        seen = items[:2] if n == 0 else []
        record = ok(post_snapshot.sync(env_id, client=robot, body=SnapshotInput(
            surface=surface, items=seen, observed_at=now + n),
            idempotency_key=f"sweep-{env_id}-{n}"), f"snapshot of {surface}")
        print(f"snapshot {record.id}: {surface} holds {seen}")

    # An environment's data is private: the robot asks with its own token.
    answer = ok(search.sync(env_id, client=robot, item=items[0]), "search")
    ranked = [r.surface for r in answer.surfaces][:3]
    print(f"where is {items[0]}? {answer.suggestion} (ranked: {ranked})")

    template = ok(get_template.sync(task.id, client=public), "template")
    print(f"template v{template.version}: {len(template.models)} models")
    plan = ok(get_plan.sync(task.id, client=public, strategy=PlanStrategy.OPTIMAL), "plan")
    order = [f"{s.item}|{s.reference.name}" for s in plan.plan.steps]
    print("plan:", " -> ".join(order))
    assert order, "the plan has no steps"


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
