"""Bench: asking a tank and a Gumbel fit for what they hold (the core objects built once).

Case: a rectangular tank 30 x 20 m, 8 m of oil, 5 modes per direction and 2 yaw modes, asked
for its mass, restoring, modal system and modes; a Gumbel fit of 50 maxima asked for its
0.9-quantile and its 90 % interval. Before the core's objects crossed the binding, each
property rebuilt the tank's whole liquid model in Rust and each quantile refitted the maxima;
run this on two checkouts to compare.

Run: python benches/bench_core_objects.py
"""

from __future__ import annotations

import time

import numpy as np

import fost


def per_call(f, repeat: int) -> float:
    """Mean wall time of ``f()`` in seconds over ``repeat`` calls (after one warm-up)."""
    f()
    t0 = time.perf_counter()
    for _ in range(repeat):
        f()
    return (time.perf_counter() - t0) / repeat


def main() -> None:
    tank = fost.RectangularTank(30.0, 20.0, 8.0, 870.0, (5.0, 0.0, 2.0), n_modes=5, yaw_modes=2)

    def ask_tank() -> None:
        tank.mass  # noqa: B018
        tank.restoring()
        tank.modal_system()
        tank.modes()

    fit = fost.fit_gumbel(np.random.default_rng(1).gumbel(10.0, 2.0, 50))

    def ask_fit() -> None:
        fit.quantile(0.9)
        fit.interval(0.9)

    print(f"tank: mass, restoring, modal_system, modes: {per_call(ask_tank, 200) * 1e6:.0f} us")
    print(f"Gumbel fit: quantile and interval: {per_call(ask_fit, 2000) * 1e6:.1f} us")


if __name__ == "__main__":
    main()
