"""Benchmark: the cost of the second-order (drift) force in a 3-hour run, as ratios in one process.

Each case is run with ``second_order=None`` (first order only), ``"mean"``, ``"newman"`` and
``"qtf"`` on the same sea (JONSWAP, seed 1), and the ratio of each run's process CPU time
(``time.process_time``: the Rust core runs in the calling thread, plus rayon's threads) and of
its wall time to the first-order run is printed, each the best of ``--repeat``.

Cases:
- ``fost_tank``: the FOST at 40 % fill, solid (``fost.examples.fost_tank(0.4, "solid")``, four
  exact mooring lines, convolution radiation), Hs 2 m, Tp 7 s, dt 0.1 s, output every 0.5 s.
- ``hull6``: the closed-form coupled 6-DOF hull of the tests (``tests/closed_form.py``) with a
  linear 6x6 mooring, state-space radiation (the closed-form linear step, the cheapest
  integration fost has, so the drift's share is largest), Hs 3 m, Tp 9 s, dt 0.05 s.

Drift data: the FOST's Newman and mean runs use the body's own far-field drift (the shipped hull
file holds Kochin functions); otherwise synthetic: surge D(w) = 0.5 rho g B tanh(w^2 B / g)^2 ...
for a B = 35 m wide body (the wall limit rho g B / 2 at short waves), heave and pitch a tenth;
the QTF (``qtf`` runs) on 40 frequencies 0.2 .. 3 rad/s, Newman's (D_i + D_j) / 2 times
(1 + 0.3 cos(20 (w_i - w_j))) plus an antisymmetric imaginary part, so it varies away from the
diagonal. The QTF synthesis keeps every difference frequency the QTF spans (M dw = 2.8 rad/s).

Run: python benches/bench_drift.py [--hours 3] [--repeat 2] [--case fost_tank hull6]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import fost
import fost.examples

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))


def drift_data(hd, width=35.0):
    """Mean drift (n_w, n_h, n) and a QTF (n_q, n_q, n_h, n) on 40 frequencies (module docs)."""

    def d_of(w):
        surge = 0.5 * hd.rho * hd.g * width * np.tanh(w**2 * width / hd.g) ** 2
        out = np.zeros((w.size, hd.n_dof))
        out[:, 0] = surge
        out[:, 2] = 0.1 * surge
        out[:, 4] = 0.1 * surge * 5.0
        return out

    nh = 1 if hd.headings is None else len(hd.headings)
    drift = np.repeat(d_of(hd.omega)[:, None, :], nh, axis=1)
    qw = np.linspace(0.2, 3.0, 40)
    dq = d_of(qw)
    dif = np.subtract.outer(qw, qw)
    q = 0.5 * (dq[:, None, :] + dq[None, :, :]) * (1 + 0.3 * np.cos(20 * dif))[
        :, :, None
    ] + 1j * 0.1 * np.tanh(5 * dif)[:, :, None] * dq.max(axis=0)
    return drift, qw, np.repeat(q[:, :, None, :], nh, axis=2)


def with_drift(hd):
    drift, qw, q = drift_data(hd)
    return hd.replace(drift=drift, qtf=q, qtf_omega=qw)


def cases(selected):
    out = {}
    if "fost_tank" in selected:
        hd = with_drift(fost.examples.fost_hull(fill=0.4))
        body = fost.examples.fost_tank(0.4, "solid", hull=hd)
        out["fost_tank"] = (body, fost.Jonswap(2.0, 7.0, seed=1), 0.1, 0.5, "convolution")
    if "hull6" in selected:
        from closed_form import hull6, state_space

        hd, terms = hull6()
        hd = with_drift(hd)
        body = fost.Body(
            hd,
            hydrostatics=hd.hydrostatics + np.diag([2e5, 2e5, 0, 0, 0, 1e7]),
            state_space=state_space(terms, 6),
        )
        out["hull6"] = (body, fost.Jonswap(3.0, 9.0, seed=1), 0.05, 0.5, "state_space")
    return out


def timed(body, wave, duration, dt, output_dt, radiation, mode, repeat):
    best_cpu = best_wall = np.inf
    res = None
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        res = fost.simulate(
            body, wave, duration, dt, output_dt=output_dt, radiation=radiation, second_order=mode
        )
        best_cpu = min(best_cpu, time.process_time() - c0)
        best_wall = min(best_wall, time.perf_counter() - w0)
    return best_cpu, best_wall, res


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=3.0)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--case", nargs="+", default=["fost_tank", "hull6"])
    args = ap.parse_args()
    duration = args.hours * 3600.0
    for name, (body, wave, dt, output_dt, radiation) in cases(args.case).items():
        # Prepare (kernel, system) once, outside the timings.
        fost.simulate(body, wave, 10 * dt, dt, radiation=radiation, second_order=None)
        print(
            f"\n{name}: {args.hours:g} h, dt {dt} s, output every {output_dt} s, {radiation}, "
            f"{wave!r}"
        )
        base = None
        for mode in (None, "mean", "newman", "qtf"):
            cpu, wall, res = timed(
                body, wave, duration, dt, output_dt, radiation, mode, args.repeat
            )
            if base is None:
                base = (cpu, wall)
            surge = res.motion[res.time > 600.0, 0]
            print(
                f"  second_order={mode!s:7}: CPU {cpu:7.2f} s ({cpu / base[0]:5.3f} x), wall "
                f"{wall:7.2f} s ({wall / base[1]:5.3f} x); surge mean {surge.mean():7.3f} m, "
                f"std {surge.std():6.3f} m"
            )


if __name__ == "__main__":
    main()
