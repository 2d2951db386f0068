#!/usr/bin/env python3
"""Server CPU per snapshot of two `spat` binaries (or settings), interleaved.

This machine's speed drifts by ±20 % from one minute to the next, more than most changes
being measured, so two runs of `ingest_cpu.py` one after the other do not compare. This
script starts the servers at once, each on its own fresh SQLite file or PostgreSQL
database, and alternates short batches (single snapshots, then sweeps of 7) between
them, so all see the same machine. Each side runs as two servers, started in the order
A B B A: an A/A run with one server per side found the server started second 5–7 %
slower, which the mirrored order cancels. It prints each side's server CPU per single
snapshot and per sweep request, the sweep-vs-single ratio by CPU, and the B/A ratios
with the spread over batches. Asserts nothing.

    python3 bench/ingest_ab.py --a BIN [--a-env K=V] --b BIN [--b-env K=V] \
        [--backend sqlite|postgres] [--rounds 8] [--batch 100]
"""

import argparse
import os
import statistics
import sys
import tempfile
import uuid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ingest_cpu as bench  # noqa: E402


def server(spat, env, backend, tmp, dropped):
    if backend == "sqlite":
        url = f"sqlite://{tmp}/{uuid.uuid4().hex[:8]}.db?mode=rwc"
    else:
        url, admin, name = bench.pg_url()
        dropped.append((admin, name))
    saved = dict(os.environ)
    os.environ.update(env)
    try:
        return bench.Server(spat, url)
    finally:
        os.environ.clear()
        os.environ.update(saved)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", required=True)
    ap.add_argument("--b", required=True)
    ap.add_argument("--a-env", action="append", default=[])
    ap.add_argument("--b-env", action="append", default=[])
    ap.add_argument("--backend", default="sqlite", choices=["sqlite", "postgres"])
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--batch", type=int, default=100,
                    help="sweeps per batch of single snapshots (7 snapshots each); a batch of "
                    "sweeps is three times as many, so each batch runs for several of the "
                    "kernel's 10 ms CPU ticks")
    a = ap.parse_args()
    envs = [dict(kv.split("=", 1) for kv in e) for e in (a.a_env, a.b_env)]
    with tempfile.TemporaryDirectory() as tmp:
        dropped = []
        bins = (a.a, a.b)
        sides = (0, 1, 1, 0)  # start order A B B A
        srvs = [server(bins[i], envs[i], a.backend, tmp, dropped) for i in sides]
        try:
            for s in srvs:  # warm-up
                bench.run(s, "single", 10)
                bench.run(s, "sweep", 10)
            per = {(i, m): [] for i in range(2) for m in ("single", "sweep")}
            for r in range(a.rounds):
                order = range(4) if r % 2 == 0 else range(3, -1, -1)
                for mode in ("single", "sweep"):
                    cost = [0.0, 0.0]
                    for k in order:
                        n = a.batch if mode == "single" else 3 * a.batch
                        snaps, _, cpu = bench.run(srvs[k], mode, n)[:3]
                        reqs = snaps if mode == "single" else snaps // 7
                        cost[sides[k]] += cpu * 1000 / reqs / 2
                    for i in range(2):
                        per[(i, mode)].append(cost[i])
        finally:
            for s in srvs:
                s.stop()
            for admin, name in dropped:
                bench.subprocess.run(["psql", admin, "-q", "-c", f"DROP DATABASE IF EXISTS {name}"])
    med = {k: statistics.median(v) for k, v in per.items()}
    print(f"\n### Interleaved A/B ({a.backend}, {a.rounds} rounds; a round is {a.batch * 7} "
          f"single snapshots and {3 * a.batch} sweeps per server, two servers per side)\n")
    print(f"A: `{a.a}` {' '.join(a.a_env)}\nB: `{a.b}` {' '.join(a.b_env)}\n")
    print("| figure (median over rounds) | A | B | B / A |")
    print("|---|---:|---:|---:|")
    for mode, name in (("single", "single snapshot, ms server CPU"),
                       ("sweep", "sweep of 7, ms server CPU per request")):
        ratios = [b / x for x, b in zip(per[(0, mode)], per[(1, mode)])]
        q = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
        print(f"| {name} | {med[(0, mode)]:.3f} | {med[(1, mode)]:.3f} | "
              f"{statistics.median(ratios):.2f} (quartiles {q[0]:.2f}–{q[2]:.2f}) |")
    for i, side in enumerate("AB"):
        print(f"| sweep vs single by CPU, {side} | "
              f"{7 * med[(i, 'single')] / med[(i, 'sweep')]:.2f} | | |")


if __name__ == "__main__":
    main()
