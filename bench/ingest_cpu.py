#!/usr/bin/env python3
"""Server CPU per ingested snapshot: `spat serve` as its own process, this client apart.

Starts the given `spat` binary on a fresh database (SQLite file or a new PostgreSQL
database), posts the same 7-surface sweeps (4 items, every third surface sees them) as
single snapshots, as sweeps and as NDJSON bulk uploads over one keep-alive connection,
and reads the server process's user+system CPU from /proc/<pid>/stat before and after
each run, so only the server's CPU is counted (PostgreSQL's own CPU is not). Also
measures late snapshots (one snapshot older than the newest of its surface) against
histories of growing length, and with --behind snapshots older than the environment's
newest but in order for their own surface (robots posting at once). Prints a table, the goals (issue "Measured": ≤ 0.3 ms
per single snapshot, sweeps ≥ 5× the single rate, bulk ≥ 50 000/s SQLite, ≥ 20 000/s
PostgreSQL) and the ratios. Asserts nothing.

    python3 bench/ingest_cpu.py --spat target/release/spat [--backend sqlite|postgres|both] \
        [--late 300,3000,30000] [--behind 300,3000,30000]
"""

import argparse
import http.client
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import uuid

ADMIN = "bench-admin-token-" + uuid.uuid4().hex
SURFACES = [f"s{i}" for i in range(1, 8)]
ITEMS = ["a", "b", "c", "d"]
T0 = 1_600_000_000_000
TICK = os.sysconf("SC_CLK_TCK")


def seen(k, j):
    return ITEMS if (k + j) % 3 == 0 else []


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        stat = f.read()
    fields = stat.rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Client:
    def __init__(self, port):
        self.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)

    def call(self, method, path, token=None, body=None, ctype="application/json", key=None):
        headers = {"Content-Type": ctype}
        if token:
            headers["Authorization"] = f"Bearer {token}"
        if key:
            headers["Idempotency-Key"] = key
        data = None
        if body is not None:
            data = body if isinstance(body, (bytes, str)) else json.dumps(body)
        self.conn.request(method, path, body=data, headers=headers)
        r = self.conn.getresponse()
        raw = r.read()
        return r.status, raw


class Server:
    def __init__(self, spat, url):
        self.port = free_port()
        self.proc = subprocess.Popen(
            [spat, "serve", "--database-url", url, "--bind", f"127.0.0.1:{self.port}",
             "--workers", "0", "--token-rate", "1000000000"],
            env={**os.environ, "SPAT_ADMIN_TOKEN": ADMIN, "RUST_LOG": "warn"},
            stdout=subprocess.DEVNULL,
        )
        start = time.time()
        while True:
            try:
                c = Client(self.port)
                if c.call("GET", "/readyz")[0] == 200:
                    break
            except OSError:
                pass
            if time.time() - start > 60:
                raise SystemExit("server did not become ready")
            time.sleep(0.05)
        self.client = Client(self.port)

    def cpu(self):
        return cpu_seconds(self.proc.pid)

    def stop(self):
        self.proc.terminate()
        self.proc.wait()


def new_env(c, name):
    st, raw = c.call("POST", "/api/v1/environments", ADMIN,
                     {"name": name, "surfaces": SURFACES, "items": ITEMS})
    assert st == 201, raw
    b = json.loads(raw)
    return b["environment"]["id"], b["robot_token"]


def run(srv, mode, n_sweeps, keyed=False):
    c = srv.client
    eid, tok = new_env(c, f"{mode} {n_sweeps} {uuid.uuid4().hex[:6]}")
    w0, c0 = time.perf_counter(), srv.cpu()
    if mode == "refused":
        # The same request naming an unknown item: middleware, body, token and one read of
        # the environment, then a 422 before any transaction (the per-request floor).
        for k in range(n_sweeps):
            for j, s in enumerate(SURFACES):
                body = {"surface": s, "observed_at": T0 + k * 60_000, "items": ["zz"]}
                st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots", tok, body)
                assert st == 422, raw
    elif mode == "single":
        for k in range(n_sweeps):
            for j, s in enumerate(SURFACES):
                body = {"surface": s, "observed_at": T0 + k * 60_000, "items": seen(k, j)}
                key = f"k{k}-{j}" if keyed else None
                st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots", tok, body, key=key)
                assert st == 201, raw
    elif mode == "sweep":
        for k in range(n_sweeps):
            sf = [{"surface": s, "items": seen(k, j)} for j, s in enumerate(SURFACES)]
            body = {"observed_at": T0 + k * 60_000, "surfaces": sf}
            key = f"k{k}" if keyed else None
            st, raw = c.call("POST", f"/api/v1/environments/{eid}/sweeps", tok, body, key=key)
            assert st == 201, raw
    else:
        k = 0
        while k < n_sweeps:
            end = min(k + 20_000 // 7, n_sweeps)
            lines = []
            for kk in range(k, end):
                for j, s in enumerate(SURFACES):
                    lines.append(json.dumps({"surface": s, "observed_at": T0 + kk * 60_000,
                                             "items": seen(kk, j)}))
            st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots/bulk", tok,
                             "\n".join(lines) + "\n", ctype="application/x-ndjson")
            assert st == 200, raw
            k = end
    wall, cpu = time.perf_counter() - w0, srv.cpu() - c0
    return n_sweeps * len(SURFACES), wall, cpu, (eid, tok)


def late_cost(srv, history_sweeps, n_late=20):
    """Server CPU per late snapshot after a bulk-loaded history of `history_sweeps` sweeps."""
    c = srv.client
    _, _, _, (eid, tok) = run(srv, "bulk", history_sweeps)
    w0, c0 = time.perf_counter(), srv.cpu()
    for i in range(n_late):
        # Late: inside the history (older than the surface's newest), between two sweeps.
        t = T0 + (history_sweeps // 2 + i) * 60_000 + 30_000
        body = {"surface": SURFACES[i % 7], "observed_at": t, "items": ["a"]}
        st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots", tok, body)
        assert st == 201, raw
        assert json.loads(raw)["out_of_order"] is True, raw
    return (time.perf_counter() - w0) / n_late * 1000, (srv.cpu() - c0) / n_late * 1000


def behind_cost(srv, history_sweeps, n_behind=20):
    """Server CPU per snapshot that is older than the environment's newest but in order for
    its own surface (what robots posting at once send), after a bulk-loaded history of
    `history_sweeps` sweeps of every surface but the last."""
    c = srv.client
    eid, tok = new_env(c, f"behind {history_sweeps} {uuid.uuid4().hex[:6]}")
    k = 0
    while k < history_sweeps:
        end = min(k + 20_000 // 6, history_sweeps)
        lines = [json.dumps({"surface": s, "observed_at": T0 + kk * 60_000, "items": seen(kk, j)})
                 for kk in range(k, end) for j, s in enumerate(SURFACES[:-1])]
        st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots/bulk", tok,
                         "\n".join(lines) + "\n", ctype="application/x-ndjson")
        assert st == 200, raw
        k = end
    w0, c0 = time.perf_counter(), srv.cpu()
    for i in range(n_behind):
        # Inside the history, newer than the last surface's own newest: not late for it.
        t = T0 + (history_sweeps // 2 + i) * 60_000 + 30_000
        body = {"surface": SURFACES[-1], "observed_at": t, "items": ["a"]}
        st, raw = c.call("POST", f"/api/v1/environments/{eid}/snapshots", tok, body)
        assert st == 201, raw
        assert json.loads(raw)["out_of_order"] is False, raw
    return (time.perf_counter() - w0) / n_behind * 1000, (srv.cpu() - c0) / n_behind * 1000


def bench(spat, backend, url, n_single, n_sweep, n_bulk, late, behind=()):
    srv = Server(spat, url)
    try:
        # Idle CPU of the server (background tasks), for reference.
        i0 = srv.cpu()
        time.sleep(2.0)
        idle = (srv.cpu() - i0) / 2.0 * 1000
        # Warm-up (connections, statement caches).
        run(srv, "single", 10)
        run(srv, "sweep", 10)
        rows = []
        for mode, n, keyed in [("refused", n_single, False),
                               ("single", n_single, False), ("single", n_single, True),
                               ("sweep", n_sweep, False), ("bulk", n_bulk, False)]:
            snaps, wall, cpu = run(srv, mode, n, keyed)[:3]
            rows.append((mode + (" (keyed)" if keyed else ""), snaps, wall, cpu))
        print(f"\n### Ingest, server CPU ({backend}, `spat serve` process, client apart)\n")
        print(f"idle server CPU: {idle:.1f} ms/s\n")
        print("| path | snapshots | wall s | snapshots/s | server CPU ms per snapshot | per request |")
        print("|---|---:|---:|---:|---:|---:|")
        per = {}
        for name, snaps, wall, cpu in rows:
            reqs = snaps if name.startswith(("single", "refused")) else (
                snaps // 7 if name == "sweep" else max(1, -(-snaps // (20_000 // 7 * 7))))
            per[name] = (snaps / wall, cpu * 1000 / snaps)
            print(f"| {name} | {snaps} | {wall:.2f} | {snaps / wall:.0f} | "
                  f"{cpu * 1000 / snaps:.4f} | {cpu * 1000 / reqs:.3f} |")
        single_rate, single_cpu = per["single"]
        sweep_rate, sweep_cpu = per["sweep"]
        bulk_rate = per["bulk"][0]
        bulk_goal = 50_000 if backend == "sqlite" else 20_000
        print()
        print(f"single snapshot: SPAT {single_cpu:.3f} ms server CPU, goal 0.300 ms, "
              f"ratio {single_cpu / 0.3:.2f} (≤ 1 meets)")
        print(f"sweep vs single rate: SPAT {sweep_rate:.0f}/s vs {single_rate:.0f}/s, "
              f"ratio {sweep_rate / single_rate:.2f} (goal ≥ 5); by CPU "
              f"{single_cpu / sweep_cpu:.2f}")
        print(f"bulk: SPAT {bulk_rate:.0f}/s, goal {bulk_goal}/s, ratio {bulk_rate / bulk_goal:.2f} (≥ 1 meets)")
        if late:
            print("\n| history (snapshots) | late snapshot wall ms | server CPU ms |")
            print("|---:|---:|---:|")
            for h in late:
                w, cpu = late_cost(srv, h)
                print(f"| {h * 7} | {w:.2f} | {cpu:.3f} |")
        if behind:
            print("\n| history (snapshots) | behind-the-newest snapshot wall ms | server CPU ms |")
            print("|---:|---:|---:|")
            for h in behind:
                w, cpu = behind_cost(srv, h)
                print(f"| {h * 6} | {w:.2f} | {cpu:.3f} |")
    finally:
        srv.stop()


def pg_url():
    base = os.environ.get("SPAT_TEST_PG_ADMIN", "postgres://postgres@127.0.0.1:5432/postgres")
    name = f"spat_bench_{os.getpid()}_{uuid.uuid4().hex[:8]}"
    subprocess.run(["psql", base, "-q", "-c", f"CREATE DATABASE {name}"], check=True)
    return base.rsplit("/", 1)[0] + "/" + name, base, name


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spat", default="target/release/spat")
    ap.add_argument("--backend", default="both", choices=["sqlite", "postgres", "both"])
    ap.add_argument("--single", type=int, default=300, help="sweeps posted as single snapshots")
    ap.add_argument("--sweep", type=int, default=300)
    ap.add_argument("--bulk", type=int, default=3000)
    ap.add_argument("--late", default="300,3000,30000",
                    help="history lengths in sweeps for the late-snapshot cost ('' skips)")
    ap.add_argument("--behind", default="",
                    help="history lengths in sweeps for the cost of a snapshot older than the "
                         "environment's newest, in order for its surface ('' skips)")
    a = ap.parse_args()
    late = [int(x) for x in a.late.split(",") if x]
    behind = [int(x) for x in a.behind.split(",") if x]
    print("uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    if a.backend in ("sqlite", "both"):
        with tempfile.TemporaryDirectory() as d:
            bench(a.spat, "sqlite", f"sqlite://{d}/bench.db", a.single, a.sweep, a.bulk, late,
                  behind)
    if a.backend in ("postgres", "both"):
        url, admin, name = pg_url()
        try:
            bench(a.spat, "postgres", url, a.single, a.sweep, a.bulk, late, behind)
        finally:
            subprocess.run(["psql", admin, "-q", "-c", f"DROP DATABASE IF EXISTS {name}"])
    print("uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())


if __name__ == "__main__":
    sys.exit(main())
