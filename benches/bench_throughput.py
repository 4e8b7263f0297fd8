"""Throughput of fost.simulate_many: runs per minute on 1 and 2 cores, parallel efficiency, and
peak memory against the number of runs with keep="statistics".

Each configuration runs in a fresh subprocess (RAYON_NUM_THREADS sets the cores; ru_maxrss gives
the peak memory). The body is the closed-form 6-DOF test hull with four mooring lines (the FOST
body of issue 6 is not available here). Wall-clock times.

Run: python benches/bench_throughput.py [--hours 1] [--runs 20]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {tests!r})
import numpy as np, fost
from closed_form import hull6, kernel, state_space
hd, terms = hull6()
lines = [fost.MooringLine([10 * np.cos(a), 10 * np.sin(a), 0],
                          [110 * np.cos(a), 110 * np.sin(a), 0], 1e5, 1000.0)
         for a in np.deg2rad([45, 135, 225, 315])]
body = fost.Body(hd, kernel=kernel(terms, 6, np.arange(0, 60.0001, 0.05)),
                 state_space=state_space(terms, 6), moorings=lines,
                 damping_ratio=[0.05, 0.05, 0, 0, 0, 0.05])
waves = [fost.Jonswap(3.0, 9.0, seed=s) for s in range({runs})]
body.prepare(0.05, radiation={mode!r})
t0 = time.perf_counter()
ds = fost.simulate_many(body, waves, {duration}, 0.05, radiation={mode!r}, output_dt=0.5,
                        progress=False)
dt = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps(dict(seconds=dt, maxrss_mb=rss)))
"""


def child(mode: str, runs: int, hours: float, threads: int) -> dict:
    tests = str(Path(__file__).resolve().parents[1] / "tests")
    code = CHILD.format(tests=tests, runs=runs, mode=mode, duration=hours * 3600)
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--runs", type=int, default=20)
    args = ap.parse_args()
    for mode in ("state_space", "convolution"):
        one = child(mode, args.runs, args.hours, 1)
        two = child(mode, args.runs, args.hours, 2)
        rpm1 = 60 * args.runs / one["seconds"]
        rpm2 = 60 * args.runs / two["seconds"]
        print(f"{mode:12s} {args.hours:g} h runs: {rpm1:7.1f} runs/min on 1 core, {rpm2:7.1f} on "
              f"2 cores, parallel efficiency {100 * rpm2 / (2 * rpm1):.0f} %")
    few = child("state_space", max(2, args.runs // 5), args.hours, 2)
    many = child("state_space", args.runs, args.hours, 2)
    print(f"peak memory (keep='statistics', 2 cores): {few['maxrss_mb']:.0f} MB for "
          f"{max(2, args.runs // 5)} runs, {many['maxrss_mb']:.0f} MB for {args.runs} runs")


if __name__ == "__main__":
    main()
