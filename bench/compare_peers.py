#!/usr/bin/env python3
"""Time allanins' overlapping Allan deviation against allantools and allan-variance on the same data,
in the same run: median wall time, its ratio to allanins' bare call (no intervals, the work the peers
do) and to its default call (with 68.3 % intervals, what users run), peak memory beyond the input, and
the largest relative difference of the results.

    python3 bench/compare_peers.py                       # N = 1.44e6, 1e7, 8.64e7; octave and 100/decade
    python3 bench/compare_peers.py --sizes 1440000 --repeats 5

Each (tool, N, grid) runs in a fresh subprocess, so that its peak resident memory can be read
(ru_maxrss) against the resident size just before the call, with the input already in memory.
Data: white rate noise, 100 Hz, seed 1 (the same array for every tool).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

RATE = 100.0


def grid_m(grid: str, n: int) -> np.ndarray:
    """Averaging factors of allanins' grids for n rate samples (max m = n // 2 for oadev)."""
    max_m = n // 2
    if grid == "octave":
        return 2 ** np.arange(int(np.floor(np.log2(max_m))) + 1)
    p = int(grid)
    k = np.arange(int(np.ceil(p * np.log10(max_m))) + 2)
    m = np.unique(np.round(10.0 ** (k / p)).astype(np.int64))
    return m[m <= max_m]


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def worker(tool: str, grid: str, n: int, repeats: int, out: str) -> None:
    y = np.random.default_rng(1).standard_normal(n)
    m = grid_m(grid, n)
    if tool in ("allanins", "allanins+intervals"):
        import allanins

        taus_arg = "octave" if grid == "octave" else int(grid)
        # allantools and allan-variance compute no confidence intervals: the like-for-like row skips them
        level = 0.683 if tool == "allanins+intervals" else None

        def call():
            r = allanins.oadev(y, rate=RATE, data_type="rate", taus=taus_arg, confidence=level)
            return r.taus, r.dev
    elif tool == "allantools":
        import allantools

        taus_arg = "octave" if grid == "octave" else m / RATE

        def call():
            t, d, _, _ = allantools.oadev(y, rate=RATE, data_type="freq", taus=taus_arg)
            return t, d
    elif tool == "allan-variance":
        import allan_variance

        def call():
            # its grid: n_clusters points log-spaced (base 2) from tau0 to tau_max, rounded to whole m
            t, avar = allan_variance.compute_avar(y, dt=1.0 / RATE, tau_max=m[-1] / RATE, n_clusters=len(m),
                                                  input_type="mean")
            return t, np.sqrt(avar)
    else:
        raise SystemExit(f"unknown tool {tool}")
    base = rss_bytes()
    resource.getrusage(resource.RUSAGE_SELF)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        taus, dev = call()
        times.append(time.perf_counter() - t0)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    np.savez(out, taus=np.asarray(taus, float), dev=np.asarray(dev, float))
    print(json.dumps({"times": times, "extra": max(0, peak - base), "input": y.nbytes}))


def run(tool, grid, n, repeats):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.npz")
        p = subprocess.run([sys.executable, __file__, "--worker", tool, grid, str(n), str(repeats), out],
                           capture_output=True, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip().splitlines()[-1] if p.stderr else "failed"
        info = json.loads(p.stdout.strip().splitlines()[-1])
        r = np.load(out)
        info["taus"], info["dev"] = r["taus"], r["dev"]
        return info, None


def largest_rel_diff(ours, theirs, n: int) -> float:
    """Largest relative difference from allanins at the taus both computed. allan-variance's cumulative
    sum has no leading zero, so it averages one term fewer per tau: its results differ by about 1/N."""
    import allanins

    y = np.random.default_rng(1).standard_normal(n)
    t = np.asarray(theirs["taus"])
    keep = np.isfinite(theirs["dev"]) & (t > 0)
    t, d = t[keep], np.asarray(theirs["dev"])[keep]
    r = allanins.oadev(y, rate=RATE, data_type="rate", taus=t, confidence=None)
    lookup = dict(zip(np.round(r.taus * RATE).astype(np.int64), r.dev))
    ours_at = np.array([lookup[int(round(x * RATE))] for x in t])
    return float(np.max(np.abs(ours_at / d - 1.0)))


def main() -> int:
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        worker(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6])
        return 0
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1440000,10000000,86400000")
    ap.add_argument("--grids", default="octave,100")
    ap.add_argument("--repeats", type=int, default=0, help="timed calls per tool (default: by size)")
    ap.add_argument("--tools", default="allantools,allan-variance")
    args = ap.parse_args()
    peers = args.tools.split(",")
    rows = []
    import allanins

    print(f"allanins {allanins.__version__}: compiled for {allanins._core.compiled_for()}, "
          f"Allan kernels at run time: {allanins._core.simd_level()}")
    print(f"{'N':>10} {'grid':>8} {'tool':>18} {'median s':>10} {'/ bare':>7} {'/ default':>9} {'extra mem':>10} "
          f"{'max rel diff':>13}")
    for n in [int(float(s)) for s in args.sizes.split(",")]:
        reps = args.repeats or (7 if n <= 2_000_000 else 3 if n <= 20_000_000 else 1)
        for grid in args.grids.split(","):
            # allanins' calls are cheap, so they are timed 9 times at least: on the VM this was measured
            # on, the first touch of fresh memory sometimes costs more than the call (see bench/README.md)
            ours, err = run("allanins", grid, n, max(reps, 9))
            if ours is None:
                print(f"allanins failed: {err}")
                return 1
            t_ours = float(np.median(ours["times"]))
            # the default call (68.3 % intervals) is what users run: every peer is also divided by it
            default, err = run("allanins+intervals", grid, n, max(reps, 9))
            if default is None:
                print(f"allanins with intervals failed: {err}")
                return 1
            t_default = float(np.median(default["times"]))
            for tool, info in (("allanins", ours), ("allanins+intervals", default)):
                t = float(np.median(info["times"]))
                print(f"{n:>10} {grid:>8} {tool:>18} {t:>10.4f} {t / t_ours:>7.2f} {t / t_default:>9.2f} "
                      f"{info['extra'] / info['input']:>9.2f}x {'':>13}", flush=True)
                rows.append((n, grid, tool, t, t / t_ours, info["extra"] / info["input"], None))
            for tool in peers:
                info, err = run(tool, grid, n, reps)
                if info is None:
                    print(f"{n:>10} {grid:>8} {tool:>18} failed: {err}")
                    continue
                t = float(np.median(info["times"]))
                diff = largest_rel_diff(ours, info, n)
                print(f"{n:>10} {grid:>8} {tool:>18} {t:>10.4f} {t / t_ours:>7.1f} {t / t_default:>9.1f} "
                      f"{info['extra'] / info['input']:>9.2f}x {diff:>13.2e}", flush=True)
                rows.append((n, grid, tool, t, t / t_ours, info["extra"] / info["input"], diff))
    return 0


if __name__ == "__main__":
    sys.exit(main())
