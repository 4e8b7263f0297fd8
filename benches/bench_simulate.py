"""Benchmark: fost's Cummins integrator against a plain numpy implementation of the same equations.

Reference (numpy, same process): classical RK4 at dt = 0.05 s, the memory integral by the direct
trapezoid rule over a 60 s kernel (1200 lags, kernel resampled on the dt/2 grid, evaluated at
every stage with the stage's own velocity), 6 DOF, all 36 pairs, one matrix-vector product per
stage. It is timed on a shorter run and scaled to a simulated hour (said in the output).
fost: a 3-hour JONSWAP run in convolution and state-space modes, with the cost of each stage
(kernel, synthesis, integration) reported separately; the synthesis also split into its
components + phases (spectrum, transfer interpolation, ChaCha20 phases) and its FFTs (polyphase
inverse FFTs on rayon's threads: process CPU and wall time, and on one thread).

Times are process CPU times (time.process_time: the Rust core runs in the calling thread), so
that other load on a shared machine does not distort the ratios.

Run: python benches/bench_simulate.py [--hours 3] [--reference-seconds 300]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import fost

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from closed_form import hull6, kernel, state_space  # noqa: E402

DT = 0.05
KERNEL_LENGTH = 60.0


def numpy_reference(mass, damping, stiffness, kvals, exc, dt, n_steps):
    """RK4 + direct trapezoid memory integral; kvals (2L+1, n, n) = K(m dt / 2)."""
    n = mass.shape[0]
    lags = (kvals.shape[0] - 1) // 2 + 1
    minv = np.linalg.inv(mass)
    # Kmat_c[i, m n + j] = K((L - 1 - m) dt + c dt)_{ij}: the newest velocity is the last row.
    kmats = []
    for s in range(3):
        idx = 2 * np.arange(lags - 1, -1, -1) + s
        kk = np.where(
            (idx < kvals.shape[0])[:, None, None], kvals[np.minimum(idx, kvals.shape[0] - 1)], 0.0
        )
        kmats.append(np.ascontiguousarray(kk.transpose(1, 0, 2).reshape(n, lags * n)))
    k0 = kvals[0]
    hist = np.zeros((lags - 1 + n_steps + 1, n))  # lags - 1 leading zeros (rest before t = 0)
    x = np.zeros(n)
    v = np.zeros(n)
    out = np.empty((n_steps + 1, n))
    h = dt

    def accel(t_idx, xs, vs, mu):
        return minv @ (exc[t_idx] - mu - damping @ vs - stiffness @ xs)

    for k in range(n_steps + 1):
        hist[lags - 1 + k] = v
        out[k] = x
        if k == n_steps:
            break
        window = hist[k : k + lags].ravel()
        base = []
        for s in range(3):
            c = s / 2
            b = h * (kmats[s] @ window)
            if k < lags:
                b -= 0.5 * h * kvals[min(2 * k + s, kvals.shape[0] - 1)] @ hist[lags - 1]
            b -= (1 - c) * 0.5 * h * kvals[s] @ v
            base.append(b)
        a1 = accel(2 * k, x, v, base[0])
        v2 = v + 0.5 * h * a1
        x2 = x + 0.5 * h * v
        a2 = accel(2 * k + 1, x2, v2, base[1] + 0.25 * h * k0 @ v2)
        v3 = v + 0.5 * h * a2
        x3 = x + 0.5 * h * v2
        a3 = accel(2 * k + 1, x3, v3, base[1] + 0.25 * h * k0 @ v3)
        v4 = v + h * a3
        x4 = x + h * v3
        a4 = accel(2 * k + 2, x4, v4, base[2] + 0.5 * h * k0 @ v4)
        x = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4)
        v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=3.0)
    ap.add_argument("--reference-seconds", type=float, default=300.0)
    args = ap.parse_args()
    duration = args.hours * 3600

    import scipy.linalg  # noqa: F401  (imported before timing: a one-off cost of the process)

    hd, terms = hull6()
    t_kernel = np.arange(0, KERNEL_LENGTH + 1e-9, DT)
    t0 = time.process_time()
    kern = kernel(terms, 6, t_kernel)
    t_k = time.process_time() - t0
    ss = state_space(terms, 6)
    moor = fost.MooringStiffness(np.diag([2e5, 2e5, 0, 0, 0, 3e7]))
    body = fost.Body(hd, kernel=kern, state_space=ss, moorings=[moor])
    print(
        f"system: closed-form 6-DOF coupled hull ({len(terms)} non-zero kernel pairs, "
        f"{ss.a.shape[0]} states), kernel {KERNEL_LENGTH:g} s, dt = {DT} s"
    )
    try:
        real = fost.read_wamit(
            Path(__file__).resolve().parents[2]
            / "shared"
            / "data"
            / "real"
            / "wecsim"
            / "rm3_wamit"
            / "rm3.out"
        )
        t0 = time.process_time()
        fost.retardation(real, t_kernel)
        print(
            f"kernel (fost.retardation, RM3 12 DOF, {t_kernel.size} samples, "
            f"{real.n_omega} frequencies): {1e3 * (time.process_time() - t0):.1f} ms"
        )
    except (FileNotFoundError, AttributeError, fost.FostError) as exc:
        print(f"kernel timing on RM3 skipped ({exc})")

    wave = fost.Jonswap(3.0, 9.0, seed=1)
    n_steps = int(round(duration / DT))
    synthesis_report(body, wave, 2 * n_steps + 1, DT / 2, args.hours)
    timings = {}
    results = {}
    # The thesis's four geometrically exact springs (1e5 N/m, 1000 N pretension): non-linear,
    # so both modes evaluate the four RK4 stages (the linear body above takes the closed-form
    # step in state-space mode).
    lines = [
        fost.MooringLine(
            fairlead=(17.5 * c, 17.5 * s, -5.0),
            anchor=(80 * c, 80 * s, -30.0),
            stiffness=1e5,
            pretension=1000.0,
        )
        for c, s in ((1, 0), (0, 1), (-1, 0), (0, -1))
    ]
    moored = fost.Body(hd, kernel=kern, state_space=ss, moorings=lines)
    cases = [
        ("convolution", body),
        ("state_space", body),
        ("convolution", moored),
        ("state_space", moored),
    ]
    for mode, b in cases:
        t0 = time.process_time()
        prep = b.prepare(DT, radiation=mode)
        t_prep = time.process_time() - t0
        # Best of 3 (process CPU): the machine is shared.
        t_syn = t_wall = t_int = float("inf")
        for _ in range(3):
            t0, w0 = time.process_time(), time.perf_counter()
            real_w = wave.realise(b, n_samples=2 * n_steps + 1, h=DT / 2)
            t_syn = min(t_syn, time.process_time() - t0)
            t_wall = min(t_wall, time.perf_counter() - w0)
            t0 = time.process_time()
            out = prep.system.run(
                real_w.force,
                real_w.elevation,
                real_w.mean_force,
                n_steps=n_steps,
                output_every=10,
                y0=[0.0] * 6,
                v0=[0.0] * 6,
                ramp=20.0,
            )
            t_int = min(t_int, time.process_time() - t0)
            del real_w
        # The same run streamed (what fost.simulate does for a spectral sea): the chunked
        # synthesis inside the run, serial, one chunk of forcing held.
        t_str = t_str_wall = float("inf")
        for _ in range(3):
            t0, w0 = time.process_time(), time.perf_counter()
            sea, mean = wave.stream(b, n_samples=2 * n_steps + 1, h=DT / 2)
            prep.system.run(
                np.zeros((0, 6)),
                np.zeros(0),
                mean,
                n_steps=n_steps,
                output_every=10,
                y0=[0.0] * 6,
                v0=[0.0] * 6,
                ramp=20.0,
                sea=sea,
            )
            t_str = min(t_str, time.process_time() - t0)
            t_str_wall = min(t_str_wall, time.perf_counter() - w0)
        path = "closed-form linear step" if prep.system.closed_form(10) else "four RK4 stages"
        key = mode if b is body else f"{mode} + 4 lines"
        timings[key] = (t_prep, t_syn, t_int, t_wall, t_str, t_str_wall)
        if b is body:
            results[mode] = out["y"]
        info = prep.system.memory_info()
        extra = "" if info is None else (f", {len(info[0])} pairs, {info[1]} lags, block {info[2]}")
        print(
            f"fost {key:24s} {args.hours:g} h: prepare {1e3 * t_prep:7.1f} ms, synthesis "
            f"{1e3 * t_syn:7.1f} ms CPU ({1e3 * t_wall:.1f} ms wall), integration "
            f"{1e3 * t_int:7.1f} ms ({1e6 * t_int / n_steps:.3f} us/step, {path}{extra}); "
            f"streamed (synthesis in the run) {1e3 * t_str:7.1f} ms CPU, "
            f"{1e3 * t_str_wall:.1f} ms wall in all"
        )
    diff = np.abs(results["convolution"] - results["state_space"]).max(0) / results[
        "state_space"
    ].std(0).clip(1e-30)
    print(
        "state space vs convolution, max |diff| / std per DOF (surge, heave, pitch): "
        + ", ".join(f"{diff[i]:.2e}" for i in (0, 2, 4))
    )

    # numpy reference on a shorter run, same equations, all 36 pairs.
    n_ref = int(round(args.reference_seconds / DT))
    half = np.arange(0, KERNEL_LENGTH + 1e-9, DT / 2)
    kv = kernel(terms, 6, half).values
    exc = wave.realise(body, n_samples=2 * n_ref + 1, h=DT / 2).force
    mm, dd, kk = body.augmented_matrices()
    t0 = time.process_time()
    ref = numpy_reference(mm, dd, kk, kv, exc, DT, n_ref)
    t_ref = time.process_time() - t0
    prep = body.prepare(DT, radiation="convolution")
    chk = prep.system.run(
        exc,
        np.zeros(0),
        np.zeros(6),
        n_steps=n_ref,
        output_every=1,
        y0=[0.0] * 6,
        v0=[0.0] * 6,
        ramp=0.0,
    )
    agree = np.abs(chk["y"] - ref).max() / np.abs(ref).max()
    per_hour_ref = t_ref * 3600 / args.reference_seconds
    print(
        f"numpy reference: {t_ref:.2f} s for {args.reference_seconds:g} s simulated "
        f"({1e6 * t_ref / n_ref:.0f} us/step) -> {per_hour_ref:.1f} s per simulated hour, "
        f"{per_hour_ref * args.hours:.1f} s per {args.hours:g} h run (scaled); fost "
        f"convolution equals it to {agree:.1e} (relative; the reference "
        "samples the closed-form kernel at dt/2, fost interpolates the dt-sampled one)"
    )
    for key, (_, t_syn, t_int, t_wall, t_str, t_str_wall) in timings.items():
        ratio = per_hour_ref * duration / 3600
        print(
            f"ratio numpy / fost {key:24s}: {ratio / t_int:6.0f}x integration only; per run "
            f"with a table {ratio / (t_syn + t_int):6.0f}x (synthesis CPU + integration), "
            f"{ratio / (t_wall + t_int):6.0f}x (synthesis wall on "
            f"{fost._core.synthesis_threads()} threads); streamed (fost.simulate) "
            f"{ratio / t_str:6.0f}x CPU, {ratio / t_str_wall:6.0f}x wall; preparation (once "
            "per body and dt) not counted"
        )
    print(f"(kernel construction of the closed-form test kernel: {1e3 * t_k:.1f} ms)")
    rm3_float(duration, per_hour_ref)


def synthesis_report(body, wave, n_samples: int, h: float, hours: float) -> None:
    """The synthesis split into components + phases and FFTs (process CPU and wall time, each
    the best of 5 after one untimed call: the first call of a process also pays for the thread
    pool, the FFT plans and fresh pages)."""

    def best(f):
        f()
        cpu, wall = np.inf, np.inf
        for _ in range(5):
            w0, t0 = time.perf_counter(), time.process_time()
            out = f()
            cpu, wall = min(cpu, time.process_time() - t0), min(wall, time.perf_counter() - w0)
        return 1e3 * cpu, 1e3 * wall, out

    def components():
        s, dw, seed, k0, n_fft, tr, _ = wave.sea(body, n_samples=n_samples, h=h)
        return fost._core.random_components(s, dw, seed), k0, n_fft, tr

    t_c, _, (c, k0, n_fft, tr) = best(components)
    t_f, w_f, _ = best(
        lambda: fost._core.synthesize_grid_split(c, k0, tr, n_fft, n_samples, split=1)
    )
    t_1, _, _ = best(
        lambda: fost._core.synthesize_grid_split(c, k0, tr, n_fft, n_samples, split=1, threads=1)
    )
    t_r, w_r, _ = best(lambda: wave.realise(body, n_samples=n_samples, h=h))
    t_ch, w_ch, _ = best(lambda: fost._core.ChunkedSea(c, k0, tr, n_fft).fill(0, n_samples))
    sea = fost._core.ChunkedSea(c, k0, tr, n_fft)
    zero = int((~tr.any(axis=0)).sum())
    print(
        f"synthesis {hours:g} h ({n_samples} samples, {c.size} components of n_fft = {n_fft}, "
        f"{tr.shape[1]} channels of which {zero} zero): components + phases {t_c:.1f} ms, "
        f"FFTs {t_f:.1f} ms CPU / {w_f:.1f} ms wall on {fost._core.synthesis_threads()} "
        f"threads ({t_1:.1f} ms on 1 thread); realise in all {t_r:.1f} ms CPU / "
        f"{w_r:.1f} ms wall (best of 5); chunked (streamed runs: chirp-z per chunk of "
        f"{sea.chunk} rows, serial, {sea.held_bytes / 2**20:.2f} MiB held) {t_ch:.1f} ms CPU "
        f"/ {w_ch:.1f} ms wall for all rows"
    )


def rm3_float(duration: float, per_hour_ref: float) -> None:
    """The same runs for RM3's float (WAMIT data, fost's kernel and fitted state space)."""
    try:
        from test_sim_rm3 import _float

        hd = fost.read_wamit(
            Path(__file__).resolve().parents[2]
            / "shared"
            / "data"
            / "real"
            / "wecsim"
            / "rm3_wamit"
            / "rm3.out",
            rho=1000.0,
        )
    except (FileNotFoundError, fost.FostError) as exc:
        print(f"RM3 float skipped ({exc})")
        return
    body = _float(hd)
    t0 = time.process_time()
    ss = body.state_space
    t_fit = time.process_time() - t0
    n_steps = int(round(duration / DT))
    wave = fost.Jonswap(2.0, 8.0, seed=1)
    real_w = wave.realise(body, n_samples=2 * n_steps + 1, h=DT / 2)
    for mode in ("convolution", "state_space"):
        prep = body.prepare(DT, radiation=mode)
        t0 = time.process_time()
        prep.system.run(
            real_w.force,
            real_w.elevation,
            real_w.mean_force,
            n_steps=n_steps,
            output_every=10,
            y0=[0.0] * 6,
            v0=[0.0] * 6,
            ramp=20.0,
        )
        t_int = time.process_time() - t0
        info = prep.system.memory_info()
        what = (
            f"{len(info[0])} pairs" if info else f"{ss.a.shape[0]} states, fit {1e3 * t_fit:.0f} ms"
        )
        print(
            f"RM3 float {mode:12s} ({what}): {1e6 * t_int / n_steps:.2f} us/step, "
            f"{per_hour_ref / (t_int * 3600 / duration):.0f}x the numpy reference "
            "(integration only)"
        )


if __name__ == "__main__":
    main()
