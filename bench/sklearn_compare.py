#!/usr/bin/env python3
"""Side-by-side comparison of SPAT's dataset training with scikit-learn (targets in bench/RESULTS-learn.md).

Both sides fit exactly the same points: the SplitMix64 + Box-Muller generator of
crates/spat-lab/src/bench/learn.rs (`bench_points_noisy`) is repeated here bit for bit
(data seed 1, test seed 2); `--noise 0.3` replaces 30 % of the points (test points too)
by uniform noise on [-1, 1]^2 x [-pi, pi).

`--method thesis_cv` (default): both sides choose K by Alg. 1.
`--method noise_bic`: ours is the noise-aware default (Gaussians + uniform background, K of
smallest BIC, 3 k-means++ starts per K, stop two K past the best); scikit-learn has no
background component, so its side runs the same search with GaussianMixture.bic
(n_init=3, cap min(10, n/4), stop two K past the best) -- the same procedure and number of
fits, the nearest equivalent it offers.
Both choose K by the thesis's Alg. 1 (thesis §2.4.3, as docs/thesis-map.md reads it): 10 folds, a fresh random partition per K,
summed held-out log-likelihood from -inf, K grows while it rises, cap 10; then EM on all
points. scikit-learn: GaussianMixture(covariance_type="full", reg_covar=1e-6, tol=1e-3,
max_iter=100, init_params="k-means++", n_init=1) -- the same initialisation, stopping rule
and ridge as ours -- on ONE thread (see bench/RESULTS-learn.md), via threadpoolctl and the environment.

Our timings come from the release test `bench::learn::tests::json_figures`, run here as a
subprocess right before scikit-learn, on the same machine. Prints medians, the ratio
ours/sklearn, and the held-out log-likelihood per point on 10 000 fresh points.

Each size is measured back to back: ours (on every thread count of `--threads`), then
scikit-learn, with the 1-minute load average printed beside each figure (the machine is
shared; compare ratios taken side by side).

`--method goal`: the training-time goal of the default K choice (ours `noise_bic` at most 2x
our Alg. 1, and at least 10x faster than scikit-learn's Alg. 1 CV), all on one thread.

Usage: python3 bench/sklearn_compare.py [--sizes 1000,10000,100000] [--runs 3]
       [--noise 0.3] [--method thesis_cv|noise_bic|goal] [--threads 1,2]
       [--ours-json FILE]  (figures from a previous run instead of running cargo)
"""
import argparse
import json
import math
import os
import platform
import subprocess
import sys
import time

# One thread for BLAS/OpenMP before numpy is imported (see bench/RESULTS-learn.md).
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import numpy as np  # noqa: E402
import sklearn  # noqa: E402
from sklearn.mixture import GaussianMixture  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

MASK = (1 << 64) - 1
MIXTURE = [
    (0.5, (0.0, 0.0, 0.5), (0.05, 0.08, 0.1)),
    (0.3, (0.4, -0.2, -1.0), (0.1, 0.05, 0.2)),
    (0.2, (-0.3, 0.5, 1.8), (0.2, 0.2, 0.25)),
]


class SplitMix:
    def __init__(self, seed):
        self.s = seed & MASK

    def next_u64(self):
        self.s = (self.s + 0x9E3779B97F4A7C15) & MASK
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self):
        return (self.next_u64() >> 11) * (1.0 / (1 << 53))

    def normal(self):
        u1 = 1.0 - self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def bench_points(n, seed, noise=0.0):
    g = SplitMix(seed)
    out = np.empty((n, 3))
    for i in range(n):
        if noise > 0.0 and g.uniform() < noise:
            x = -1.0 + 2.0 * g.uniform()
            y = -1.0 + 2.0 * g.uniform()
            t = -math.pi + 2.0 * math.pi * g.uniform()
            out[i] = (x, y, t)
            continue
        u = g.uniform()
        acc = 0.0
        comp = MIXTURE[-1]
        for m in MIXTURE:
            acc += m[0]
            if u < acc:
                comp = m
                break
        _, mean, sd = comp
        x = mean[0] + sd[0] * g.normal()
        y = mean[1] + sd[1] * g.normal()
        t = mean[2] + sd[2] * g.normal()
        out[i] = (x, y, t)
    return out


def gmm(k, seed, n_init=1):
    return GaussianMixture(
        n_components=k,
        covariance_type="full",
        reg_covar=1e-6,
        tol=1e-3,
        max_iter=100,
        init_params="k-means++",
        n_init=n_init,
        random_state=seed,
    )


def select_k(x, folds=10, k_max=10, seed=7):
    """Alg. 1 as docs/thesis-map.md reads it."""
    n = len(x)
    folds = min(folds, n)
    cap = max(1, min(k_max, n - (n + folds - 1) // folds))
    best_l, best_k, fits = -math.inf, 1, 0
    rng = np.random.default_rng(seed)
    for k in range(1, cap + 1):
        perm = rng.permutation(n)
        total = 0.0
        for f in range(folds):
            val = perm[f::folds]
            train = np.setdiff1d(perm, val, assume_unique=True)
            m = gmm(k, seed + 1000 * k + f).fit(x[train])
            fits += 1
            total += m.score_samples(x[val]).sum()
        if total > best_l:
            best_l, best_k = total, k
        else:
            break
    return best_k, fits


def select_bic(x, k_max=10, seed=7, inits=3, patience=2):
    """K of smallest BIC over fits on all points (the procedure of our noise_bic)."""
    n = len(x)
    cap = max(1, min(k_max, n // 4))
    best_bic, best_k, best_model, fits = math.inf, 1, None, 0
    for k in range(1, cap + 1):
        m = gmm(k, seed + 1000 * k, n_init=inits).fit(x)
        fits += inits
        b = m.bic(x)
        if b < best_bic:
            best_bic, best_k, best_model = b, k, m
        if k >= best_k + patience:
            break
    return best_k, fits, best_model


def sklearn_figures(sizes, runs, test, noise=0.0, method="thesis_cv"):
    figs = []
    for n in sizes:
        x = bench_points(n, 1, noise)
        times = []
        for _ in range(runs):
            t0 = time.perf_counter()
            if method == "noise_bic":
                k, fits, final = select_bic(x)
                fits -= 1  # reported as fits + 1 below
            else:
                k, fits = select_k(x)
                final = gmm(k, 7).fit(x)
            times.append(time.perf_counter() - t0)
        figs.append(
            {
                "n": n,
                "runs": runs,
                "median_s": float(np.median(times)),
                "min_s": float(min(times)),
                "k": k,
                "fits": fits + 1,
                "heldout_mean_ll": float(final.score(test)),
            }
        )
    return figs


def ours(sizes, runs, repo, noise=0.0, method="thesis_cv", threads=1):
    env = dict(os.environ)
    env["SPAT_BENCH_THREADS"] = str(threads)
    env["SPAT_BENCH_SIZES"] = ",".join(str(s) for s in sizes)
    env["SPAT_BENCH_RUNS"] = str(runs)
    env["SPAT_BENCH_NOISE"] = str(noise)
    env["SPAT_BENCH_METHOD"] = method
    cmd = [
        "cargo", "test", "--release", "-p", "spat-lab", "--lib",
        "bench::learn::tests::json_figures", "--", "--ignored", "--nocapture",
    ]
    out = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        if line.startswith("SPAT_JSON "):
            return json.loads(line[len("SPAT_JSON "):])
    raise SystemExit("no SPAT_JSON line in cargo output:\n" + out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--ours-json", help="our figures from a previous run (JSON list)")
    ap.add_argument("--noise", type=float, default=0.0, help="share of uniform noise points")
    ap.add_argument("--method", default="thesis_cv", choices=["thesis_cv", "noise_bic", "goal"])
    ap.add_argument("--threads", default="1", help="our thread counts, comma-separated")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

    # Check the generator against the Rust test's constant.
    assert SplitMix(1).next_u64() == 0x910A2DEC89025CC1

    threads = [int(t) for t in args.threads.split(",")]
    test = bench_points(10_000, 2, args.noise)
    if args.method == "goal":
        return goal(sizes, args.runs, repo, args.noise, test)
    rows = []
    for i, n in enumerate(sizes):
        mine = {}
        for t in threads:
            load = os.getloadavg()[0]
            if args.ours_json:
                with open(args.ours_json) as f:
                    fig = json.load(f)[i]
            else:
                fig = ours([n], args.runs, repo, args.noise, args.method, t)[0]
            mine[t] = (fig, load)
        load = os.getloadavg()[0]
        with threadpool_limits(limits=1):
            theirs = sklearn_figures([n], args.runs, test, args.noise, args.method)[0]
        rows.append((mine, (theirs, load)))

    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
          f"one thread (OMP/OPENBLAS/MKL_NUM_THREADS=1 + threadpoolctl), {os.cpu_count()} CPUs")
    how = ("K by Alg. 1 (10 folds, cap 10)" if args.method == "thesis_cv"
           else "K by BIC, 3 starts per K (ours: with a uniform background component)")
    print(f"Same points both sides ({100 * args.noise:.0f} % uniform noise); {how}; full covariances, "
          "reg 1e-6, tol 1e-3, max_iter 100, k-means++ init. Medians over", args.runs, "runs; load = 1-min load average before each side.")
    hdr = (f"{'points':>8} {'thr':>3} {'ours':>10} {'load':>5} {'sklearn':>10} {'load':>5} {'speedup':>8} "
           f"{'K':>5} {'fits':>9} {'LL/pt ours':>11} {'LL/pt sk':>9} {'ΔLL %':>7}")
    print(hdr)
    for mine, (b, bload) in rows:
        for t, (a, aload) in mine.items():
            ratio = a["median_s"] / b["median_s"]
            dll = 100.0 * (a["heldout_mean_ll"] - b["heldout_mean_ll"]) / abs(b["heldout_mean_ll"])
            print(f"{a['n']:>8} {t:>3} {a['median_s']*1e3:>8.1f}ms {aload:>5.2f} {b['median_s']*1e3:>8.1f}ms {bload:>5.2f} "
                  f"{1/ratio:>7.1f}x {a['k']:>2}/{b['k']:<2} {a['fits']:>4}/{b['fits']:<4} "
                  f"{a['heldout_mean_ll']:>11.4f} {b['heldout_mean_ll']:>9.4f} {dll:>+7.2f}")


def goal(sizes, runs, repo, noise, test):
    """The training-time goal of the default K choice, one thread, back to back per size:
    ours with `noise_bic` (the default) and with `thesis_cv` (Alg. 1), then scikit-learn's
    Alg. 1 CV. Goal: noise_bic <= 2x our Alg. 1, and >= 10x faster than scikit-learn's CV."""
    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
          f"one thread everywhere, {os.cpu_count()} CPUs, {100 * noise:.0f} % uniform noise, medians over "
          f"{runs} runs; load = 1-min load average before each figure")
    print(f"{'points':>8} {'noise_bic':>11} {'load':>5} {'thesis_cv':>11} {'load':>5} {'sklearn CV':>11} {'load':>5} "
          f"{'nb/Alg1':>8} {'sk/nb':>7} {'K nb/Alg1/sk':>13}  goal")
    for n in sizes:
        l1 = os.getloadavg()[0]
        nb = ours([n], runs, repo, noise, "noise_bic", 1)[0]
        l2 = os.getloadavg()[0]
        a1 = ours([n], runs, repo, noise, "thesis_cv", 1)[0]
        l3 = os.getloadavg()[0]
        with threadpool_limits(limits=1):
            sk = sklearn_figures([n], runs, test, noise, "thesis_cv")[0]
        r_alg1 = nb["median_s"] / a1["median_s"]
        r_sk = sk["median_s"] / nb["median_s"]
        ok = "met" if r_alg1 <= 2.0 and r_sk >= 10.0 else "NOT met"
        print(f"{n:>8} {nb['median_s']*1e3:>9.1f}ms {l1:>5.2f} {a1['median_s']*1e3:>9.1f}ms {l2:>5.2f} "
              f"{sk['median_s']*1e3:>9.1f}ms {l3:>5.2f} {r_alg1:>7.2f}x {r_sk:>6.1f}x "
              f"{nb['k']:>4}/{a1['k']}/{sk['k']:<4}  {ok}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
