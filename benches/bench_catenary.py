"""Benchmark: a 3-hour FOST run on four catenary chains against the same run on the springs.

The FOST (`fost.examples.fost_tank(0.4, case)`, oil frozen or sloshing) on the thesis's four
geometrically exact springs, and the same body on the chain spread sized for its site
(`fost.examples.fost_chain_spread()`, four catenaries solved at every RK stage); JONSWAP
Hs = 3 m, Tp = 9 s, dt = 0.05 s, 3 hours, `keep="statistics"` as the study runs it (one
thread, streamed sea). Times are process CPU seconds, best of `--repeat`, both cases in the
same process, so the ratio is the cost of the catenaries.

Run: python benches/bench_catenary.py [--hours 3] [--repeat 3] [--hs 3 --tp 9]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import fost
import fost.examples


def timed(body, wave, hours, repeat, radiation):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        ds = fost.simulate_many(
            body,
            [wave],
            3600.0 * hours,
            0.05,
            output_dt=0.5,
            radiation=radiation,
            workers=1,
            progress=False,
        )
        best = min(best, time.process_time() - t0)
    return best, ds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=3.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--hs", type=float, default=3.0, help="significant wave height (m)")
    ap.add_argument("--tp", type=float, default=9.0, help="peak period (s)")
    args = ap.parse_args()
    lines, sizing = fost.examples.fost_chain_spread()
    print(sizing.summary())
    wave = fost.Jonswap(args.hs, args.tp, seed=1)
    # The line solves themselves: warm-started, one evaluation per stage.
    ln = lines[0]
    t0 = time.perf_counter()
    n = 20000
    for k in range(n):
        ln.solve([0.5 * np.sin(0.01 * k), 0, 0, 0, 0, 0])
    per_call = (time.perf_counter() - t0) / n
    print(f"CatenaryLine.solve from Python (cold solve + call overhead): {1e6 * per_call:.1f} us")
    for case in ("solid", "filled"):
        springs = fost.examples.fost_tank(0.4, case)
        chain = fost.examples.fost_tank(0.4, case, moorings=lines)
        for radiation in ("state_space", "convolution"):
            t_s, _ = timed(springs, wave, args.hours, args.repeat, radiation)
            t_c, ds = timed(chain, wave, args.hours, args.repeat, radiation)
            steps = int(round(3600 * args.hours / 0.05))
            extra = (t_c - t_s) / (steps * 4 * 4)
            print(
                f"{case:6s} {radiation:11s} {args.hours:g} h: springs {t_s:.3f} s, "
                f"4 catenaries {t_c:.3f} s CPU: +{100 * (t_c / t_s - 1):.0f} % "
                f"({1e9 * extra:.0f} ns per line and RK stage); surge max "
                f"{float(ds['max'][0, 0]):.2f} m, tension max "
                f"{float(ds['tension_max'][0].max()) / 1e3:.0f} kN"
            )


if __name__ == "__main__":
    main()
