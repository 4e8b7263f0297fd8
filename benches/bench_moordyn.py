"""Benchmark: the cost of MoorDyn's dynamic lines in a FOST run, against the quasi-static ones.

The FOST (`fost.examples.fost_tank(0.4, "solid", moorings=lines)`) on the chain spread sized for
its site (`fost.examples.fost_chain_spread()`: four 98 mm chains), JONSWAP Hs = 3 m, Tp = 9 s,
dt = 0.05 s, state-space radiation: once with the quasi-static catenaries (solved at every RK
stage), once with `fost.MoorDyn.from_body(body)` (20 segments per line, MoorDyn's internal step
the CFL limit of `fost.moordyn`). Both in the same process, process CPU seconds, the body
prepared before the timing; the MoorDyn run is timed at `--minutes` and a fifth of it, and
scaled to 3 hours by the straight line through the two (MoorDyn takes the same internal steps
every second of the run, after a fixed initial-state computation). Also reported: how far the
dynamic run's surge and line tensions are from the quasi-static run's.

Run: python benches/bench_moordyn.py [--minutes 10] [--segments 20]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import fost
import fost.examples


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--segments", type=int, default=20)
    args = ap.parse_args()
    lines, _ = fost.examples.fost_chain_spread()
    body = fost.examples.fost_tank(0.4, "solid", moorings=lines)
    wave = fost.Jonswap(3.0, 9.0, seed=1)
    dur = 60.0 * args.minutes
    kw = dict(radiation="state_space", output_dt=0.5)
    fost.simulate(body, wave, 10.0, 0.05, **kw)  # prepare (state-space fit) outside the timing
    t0 = time.process_time()
    qs = fost.simulate(body, wave, dur, 0.05, **kw)
    t_qs = time.process_time() - t0
    md = fost.MoorDyn.from_body(body, segments=args.segments)
    times = []
    for d in (dur / 5, dur):
        t0 = time.process_time()
        dyn = fost.simulate(body, wave, d, 0.05, moordyn=md, **kw)
        times.append(time.process_time() - t0)
    # Linear in the duration: a fixed part (MoorDyn's initial state) and a part per second.
    slope = (times[1] - times[0]) / (dur - dur / 5)
    fixed = times[1] - slope * dur
    print(
        f"{args.minutes:g} min, {args.segments} segments: quasi-static {t_qs:.2f} s CPU, "
        f"MoorDyn {times[1]:.2f} s CPU ({times[1] / t_qs:.0f}x; {fixed:.2f} s fixed + "
        f"{1e3 * slope:.1f} ms per simulated s); per 3-hour run: quasi-static "
        f"{t_qs * 10800.0 / dur:.1f} s, MoorDyn {fixed + slope * 10800.0:.0f} s"
    )
    d = np.abs(dyn.motion[:, 0] - qs.motion[:, 0]).max()
    print(
        f"surge std {qs.motion[:, 0].std():.3f} m (quasi-static), "
        f"{dyn.motion[:, 0].std():.3f} m (MoorDyn); "
        f"max |difference| {d:.3f} m; tension max {qs.line_tensions.max() / 1e3:.0f} kN vs "
        f"{dyn.line_tensions.max() / 1e3:.0f} kN"
    )


if __name__ == "__main__":
    main()
