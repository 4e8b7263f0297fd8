"""Benchmark: whole fost.simulate runs on coupled bodies against the numpy reference in the same
process (classical RK4, the memory integral by the direct trapezoid rule over the whole kernel,
all pairs; `bench_simulate.numpy_reference`), timed on a short run and scaled.

Cases (3-hour JONSWAP, dt = 0.05 s, whole runs including the wave synthesis and the set-up of
the run, the realisation fitted once per body beforehand and reported on its own):
- a fully coupled 6-DOF hull (closed-form kernels, all 36 pairs non-zero, linear mooring):
  state space and convolution, output every step (the default) and every 10 steps;
- RM3's float alone (WAMIT data, linear mooring stiffness): state space, output every step and
  every 10 steps (a second linear case for the cost of output);
- RM3 as two bodies (12 DOF, WAMIT data, PTO and guide connectors: geometrically exact, so the
  four-stage RK4 path);
- the FOST with its four exact mooring lines, oil frozen ("solid") and sloshing ("filled").
Times are process CPU times, best of N (the machine is shared). OpenBLAS runs on one thread
(OPENBLAS_NUM_THREADS=1 unless set): its idle threads spin after a threaded numpy call and would
be counted as the process's time, on both sides.

Run: python benches/bench_coupled.py [--hours 3] [--reference-seconds 120] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads OpenBLAS

import numpy as np  # noqa: E402

import fost  # noqa: E402
import fost.examples  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[0] / "tests"))
sys.path.insert(0, str(HERE))
from bench_simulate import numpy_reference  # noqa: E402
from closed_form import hull6_full  # noqa: E402
from closed_form import kernel as closed_kernel  # noqa: E402

DT = 0.05
SHARED = HERE.parents[1] / "shared" / "data" / "real"


def reference_per_second(body, kernel_t, kernel_values, wave, seconds):
    """CPU seconds of the numpy reference per simulated second for ``body``'s linear system."""
    mm, dd, kk = body.augmented_matrices()
    nn, n = mm.shape[0], kernel_values.shape[1]
    # the kernel on the dt/2 grid (linear interpolation of the body's kernel)
    half = np.arange(0.0, kernel_t[-1] + 1e-9, DT / 2)
    kv = np.zeros((half.size, nn, nn))
    for i in range(n):
        for j in range(n):
            kv[:, i, j] = np.interp(half, kernel_t, kernel_values[:, i, j])
    n_ref = int(round(seconds / DT))
    exc = wave.realise(body, n_samples=2 * n_ref + 1, h=DT / 2).force
    exc = np.concatenate([exc, np.zeros((exc.shape[0], nn - n))], axis=1)
    t0 = time.process_time()
    numpy_reference(mm, dd, kk, kv, exc, DT, n_ref)
    return (time.process_time() - t0) / seconds


def best_run(body, wave, hours, radiation, output_dt, repeat):
    """Best-of-``repeat`` CPU time of a whole fost.simulate run."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        fost.simulate(body, wave, hours * 3600, DT, radiation=radiation, output_dt=output_dt)
        best = min(best, time.process_time() - t0)
    return best


def report(name, body, wave, args, cases, ref_per_s):
    duration = args.hours * 3600
    ref = ref_per_s * duration
    t0 = time.process_time()
    ss = body.state_space
    t_fit = time.process_time() - t0
    system = body.prepare(DT, radiation="state_space").system
    loops = {
        e: "modal closed form"
        if system.modal(e)
        else "closed-form step"
        if system.closed_form(e)
        else "four stages"
        for e in (1, 10)
    }
    path = (
        f"linear: {loops[1]} (output every step), {loops[10]} (every 10)"
        if system.is_linear()
        else "non-linear, four RK4 stages"
    )
    print(
        f"{name}: {ss.order} states ({type(ss).__name__}, fit {t_fit:.2f} s), {path}; "
        f"numpy reference {ref:.1f} s per {args.hours:g} h run "
        f"({1e6 * ref_per_s * DT:.0f} us/step)"
    )
    for radiation, output_dt in cases:
        t = best_run(body, wave, args.hours, radiation, output_dt, args.repeat)
        label = "every step" if output_dt is None else f"every {output_dt / DT:g} steps"
        print(
            f"  {radiation:12s} output {label:15s}: {1e3 * t:8.1f} ms per run "
            f"({1e6 * t / (duration / DT):.3f} us/step) -> {ref / t:6.0f}x the reference"
        )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=3.0)
    ap.add_argument("--reference-seconds", type=float, default=120.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="hull,rm3float,rm3,fost")
    args = ap.parse_args()
    only = args.only.split(",")
    wave = fost.Jonswap(3.0, 9.0, seed=1)

    if "hull" in only:
        hd, terms, t = hull6_full()
        tk = np.arange(0.0, 60.0 + 1e-9, DT)
        z = np.zeros((6, 6))
        kern = fost.Kernel(
            t=tk,
            values=closed_kernel(terms, 6, tk).values,
            settings={},
            error=z,
            tail=z,
            tail_exponent=z,
            active=np.ones((6, 6), bool),
        )
        moor = fost.MooringStiffness(t.T @ np.diag([2e5, 2e5, 0, 0, 0, 3e7]) @ t)
        body = fost.Body(hd, kernel=kern, moorings=[moor])
        pp = fost.fit_state_space(kern, method="per_pair")
        print(f"fully coupled hull: per-pair fit {pp.order} states")
        ref = reference_per_second(body, tk, kern.values, wave, args.reference_seconds)
        report(
            "fully coupled 6-DOF hull",
            body,
            wave,
            args,
            [
                ("state_space", None),
                ("state_space", 10 * DT),
                ("convolution", None),
                ("convolution", 10 * DT),
            ],
            ref,
        )

    if "rm3float" in only:
        from test_sim_rm3 import _float

        hd = fost.read_wamit(SHARED / "wecsim" / "rm3_wamit" / "rm3.out", rho=1000.0)
        body = _float(hd)
        kern = body.kernel
        sea = fost.Jonswap(2.0, 8.0, seed=1)
        ref = reference_per_second(body, kern.t, kern.values, sea, args.reference_seconds)
        report(
            "RM3 float alone (6 DOF, linear mooring)",
            body,
            sea,
            args,
            [("state_space", None), ("state_space", 10 * DT)],
            ref,
        )

    if "rm3" in only:
        sys.path.insert(0, str(HERE.parents[0] / "tests"))
        from test_sim_rm3_two_body import _system

        hd = fost.read_wamit(SHARED / "wecsim" / "rm3_wamit" / "rm3.out", rho=1000.0)
        tk = np.arange(0.0, 60.0 + 1e-9, DT)
        kern = fost.retardation(hd, tk)
        body = _system(hd, kern)
        ref = reference_per_second(
            body, tk, kern.values, fost.Jonswap(2.0, 8.0, seed=1), args.reference_seconds
        )
        report(
            "RM3 two bodies (12 DOF)",
            body,
            fost.Jonswap(2.0, 8.0, seed=1),
            args,
            [("state_space", None), ("state_space", 10 * DT), ("convolution", None)],
            ref,
        )

    if "fost" in only:
        for case in ("solid", "filled"):
            body = fost.examples.fost_tank(0.4, case)
            kern = body.kernel
            ref = reference_per_second(body, kern.t, kern.values, wave, args.reference_seconds)
            report(
                f"FOST {case}, four exact lines",
                body,
                wave,
                args,
                [("state_space", None), ("state_space", 10 * DT), ("convolution", None)],
                ref,
            )


if __name__ == "__main__":
    main()
