"""Irregular-sea stage: JONSWAP runs over several seeds, statistics with their spread.

Thesis sec. 4.6, Figs. 4.16, 4.17, Tables 4.5, 4.6; solid and filled (causal modal tank).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import FostError
from .config import StudyConfig
from .frequency_domain import dof_index, scale
from .report import Report, Table, legend_outside

__all__ = ["STATISTICS", "run_irregular"]

STATISTICS = ("max", "min", "mean", "std")


def run_irregular(
    report: Report, cases: dict[str, Any], cfg: StudyConfig, progress: Any = None
) -> dict[str, Any]:
    """Run every case in the same seas (seeds 1..n) and tabulate max, min, mean, std.

    Each run is ``settle + duration`` s long; statistics over the last ``duration`` s
    (:meth:`fost.Result.statistics`). The filled case uses the causal modal tank model
    (``tank_model="modal"``), valid in irregular seas. Returns ``stats[case]`` (seeds, dof, 4).
    """
    import matplotlib.pyplot as plt
    import xarray as xr

    import fost

    sea = cfg.irregular
    seeds = list(range(1, sea.seeds + 1))
    report.section(
        "Irregular waves",
        f"JONSWAP Hs {sea.hs:g} m, Tp {sea.tp:g} s, gamma {sea.gamma:g}, heading "
        f"{np.rad2deg(sea.heading):g} deg; {sea.duration / 3600:g} h of statistics after "
        f"{sea.settle:g} s of start-up, {len(seeds)} seeds (random phases, the same for both "
        "cases), dt = "
        f"{sea.dt:g} s, radiation by {cfg.radiation}. The filled case uses the causal modal "
        "sloshing model" + report.ref(", which the thesis could not use in irregular seas") + ".",
    )
    stats: dict[str, np.ndarray] = {}
    tension: dict[str, np.ndarray] = {}
    first: dict[str, Any] = {}
    slack: dict[str, dict[tuple[int, str], float]] = {}
    for name, body in cases.items():
        stats[name], tension[name], first[name] = _run_seeds(
            body, cfg, seeds, None, slack.setdefault(name, {}), progress
        )
    mode = None if sea.second_order in (None, "none") else sea.second_order
    drift: dict[str, Any] = {"mode": mode, "stats": {}, "tension": {}, "reason": "", "used": {}}
    if not second_order_available():
        drift["reason"] = (
            "this build of fost has no second-order wave forces "
            "(fost.simulate takes no second_order)"
        )
    elif mode is None:
        drift["reason"] = "the study's irregular.second_order is none"
    else:
        for name, body in cases.items():
            try:
                st, ten, res = _run_seeds(body, cfg, seeds, mode, {}, progress)
            except FostError as exc:
                drift["reason"] = f"{name}: {exc}"
                break
            used = str(res.attrs.get("second_order", mode)) if res is not None else mode
            if used in ("None", "none", ""):
                drift["reason"] = (
                    f"{name}: the body has no mean drift coefficients "
                    f"(second_order={mode!r} resolved to none)"
                )
                break
            drift["stats"][name], drift["tension"][name] = st, ten
            drift["used"][name] = used
        if drift["reason"]:
            drift["stats"], drift["tension"] = {}, {}

    # spectrum and elevation (Figs. 4.16, 4.17)
    res0 = next(iter(first.values()))
    wave0 = fost.Jonswap(sea.hs, sea.tp, sea.gamma, sea.heading, seeds[0])
    sel = res0.time >= sea.settle
    eta = res0.wave_elevation[sel]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6))
    from scipy.signal import welch

    fs = 1.0 / res0.output_dt
    f, p = welch(eta - eta.mean(), fs=fs, nperseg=min(eta.size, int(1200 * fs)))
    wgrid = np.linspace(0.2, 3.0, 400)
    axes[0].plot(wgrid, wave0.density(wgrid), "k", label="JONSWAP target")
    axes[0].plot(2 * np.pi * f, p / (2 * np.pi), label=f"synthesised (seed {seeds[0]})", lw=1)
    axes[0].set_xlim(0, 3)
    axes[0].set_xlabel("omega (rad/s)")
    axes[0].set_ylabel("S (m^2 s/rad)")
    legend_outside(axes[0])
    hs_est = 4 * eta.std()
    show = res0.time[sel] <= sea.settle + sea.history
    axes[1].plot(res0.time[sel][show], eta[show], "k", lw=0.8)
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("elevation at the origin (m)")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    report.figure(
        fig,
        "wave_spectrum_elevation",
        "Wave spectrum, target and synthesised, and "
        "the elevation at the origin" + report.ref(" (thesis Figs. 4.16, 4.17)") + "; 4 std(eta) = "
        f"{hs_est:.3f} m for Hs {sea.hs:g} m.",
    )

    fig, axes = plt.subplots(len(cfg.dofs), 1, figsize=(9, 2.4 * len(cfg.dofs)), sharex=True)
    for name, res in first.items():
        body = cases[name]
        w = (res.time >= sea.settle) & (res.time <= sea.settle + sea.history)
        for ax, d in zip(np.atleast_1d(axes), cfg.dofs, strict=True):
            ax.plot(res.time[w], res.motion[w, dof_index(body, d)] * scale(d), lw=0.8, label=name)
            ax.set_ylabel(d + (" (deg)" if scale(d) != 1 else " (m)"))
            ax.grid(alpha=0.3)
    legend_outside(np.atleast_1d(axes)[0])
    np.atleast_1d(axes)[-1].set_xlabel("t (s)")
    fig.tight_layout()
    report.figure(
        fig,
        "irregular_time_histories",
        f"Time histories in the irregular sea (seed {seeds[0]}), " + " against ".join(cases) + ".",
    )

    rows = []
    for name, arr in stats.items():
        for j, d in enumerate(cfg.dofs):
            unit = "deg" if scale(d) != 1 else "m"
            cells: list[Any] = [name, f"{d} ({unit})"]
            for s in range(len(STATISTICS)):
                cells += [
                    float(arr[:, j, s].mean()),
                    float(arr[:, j, s].std(ddof=1)) if len(seeds) > 1 else float("nan"),
                ]
            rows.append(cells)
    cols = ["case", "DOF"] + [f"{s} {q}" for s in STATISTICS for q in ("mean", "spread")]
    report.table(
        Table(
            "irregular_statistics",
            cols,
            rows,
            f"Statistics over {len(seeds)} seeds: mean over seeds and the spread "
            "(sample standard deviation over seeds)"
            + report.ref(" (thesis Tables 4.5, 4.6)")
            + ".",
        )
    )
    _drift_table(report, cfg, stats, tension, drift)
    ds = xr.Dataset(
        {f"statistics_{n}": (("seed", "dof", "statistic"), a) for n, a in stats.items()},
        coords={"seed": seeds, "dof": list(cfg.dofs), "statistic": list(STATISTICS)},
        attrs={
            "units": "m and deg",
            "hs": sea.hs,
            "tp": sea.tp,
            "gamma": sea.gamma,
            "duration_s": sea.duration,
        },
    )
    ds.to_netcdf(report.results_dir / "irregular_statistics.nc", engine="h5netcdf")
    for name, res in first.items():
        res.to_xarray().to_netcdf(
            report.results_dir / f"irregular_{name}_seed{seeds[0]}.nc", engine="h5netcdf"
        )
    return {
        "stats": stats,
        "seeds": seeds,
        "hs_estimate": hs_est,
        "slack": slack,
        "dofs": tuple(cfg.dofs),
        "duration": sea.duration,
        "drift": drift,
        "tension": tension,
        "energy_outside": energy_outside(wave0, next(iter(cases.values())).hydro.omega),
    }


#: Line-tension statistics (N): the largest over the lines of max, mean and std.
TENSION_STATISTICS = ("max", "mean", "std")


def second_order_available() -> bool:
    """Return whether :func:`fost.simulate` takes ``second_order`` (mean and slow drift)."""
    import inspect

    from ..simulate import simulate

    return "second_order" in inspect.signature(simulate).parameters


def _run_seeds(
    body: Any,
    cfg: StudyConfig,
    seeds: list[int],
    second_order: str | None,
    slack: dict[tuple[int, str], float],
    progress: Any,
) -> tuple[np.ndarray, np.ndarray, Any]:
    """Run one body in every seed; DOF statistics (seeds, dofs, 4), tensions (seeds, 3)."""
    import fost

    sea = cfg.irregular
    total = sea.settle + sea.duration
    arr = np.zeros((len(seeds), len(cfg.dofs), len(STATISTICS)))
    ten = np.full((len(seeds), len(TENSION_STATISTICS)), np.nan)
    first = None
    # name the choice whenever fost has it: its default adds drift where the data allow
    extra: dict[str, Any] = {"second_order": second_order} if second_order_available() else {}
    if second_order is not None and sea.wave_drift_damping:
        extra["wave_drift_damping"] = True
    for k, seed in enumerate(seeds):
        wave = fost.Jonswap(sea.hs, sea.tp, sea.gamma, sea.heading, seed)
        res = fost.simulate(
            body, wave, total, sea.dt, output_dt=sea.output_dt, radiation=cfg.radiation, **extra
        )
        st = res.statistics(start=sea.settle, degrees=True)
        for j, d in enumerate(cfg.dofs):
            i = dof_index(body, d)
            arr[k, j] = [float(st[q].values[i]) for q in STATISTICS]
        if "tension_max" in st:
            ten[k] = [float(np.max(st[f"tension_{q}"].values)) for q in TENSION_STATISTICS]
        if k == 0:
            first = res
        lt = res.line_tensions[res.time >= sea.settle]
        lines = getattr(body, "mooring_lines", ())
        for line in range(min(lt.shape[1], len(lines))):
            # a tension-only line is slack at zero tension; a linear spring that may push
            # is in compression below zero (which a real line cannot be)
            frac = float(np.mean(lt[:, line] <= 0.0))
            if frac > 0:
                kind = "slack" if lines[line].tension_only else "compression"
                slack[(line, kind)] = max(slack.get((line, kind), 0.0), frac)
        if progress is not None:
            progress.update(1)
    return arr, ten, first


def _drift_table(
    report: Report,
    cfg: StudyConfig,
    stats: dict[str, np.ndarray],
    tension: dict[str, np.ndarray],
    drift: dict[str, Any],
) -> None:
    """Surge, pitch and line-tension statistics with and without drift, side by side."""
    rows = []
    quantities = [
        (d, s) for d in ("Surge", "Pitch") if d in cfg.dofs for s in ("max", "mean", "std")
    ]
    for name in stats:
        for d, q in quantities:
            j, k = list(cfg.dofs).index(d), STATISTICS.index(q)
            a = float(stats[name][:, j, k].mean())
            b = (
                float(drift["stats"][name][:, j, k].mean())
                if name in drift["stats"]
                else "not computed"
            )
            unit = "deg" if scale(d) != 1 else "m"
            rows.append([name, f"{d} {q} ({unit})", a, b])
        for k, q in enumerate(TENSION_STATISTICS):
            a = float(np.nanmean(tension[name][:, k]))
            b = (
                float(np.nanmean(drift["tension"][name][:, k]))
                if name in drift["tension"]
                else "not computed"
            )
            rows.append([name, f"line tension {q} (N), most loaded line", a, b])
    used = ", ".join(f"{n}: {u}" for n, u in drift.get("used", {}).items()) or "none"
    cap = (
        "First-order waves against the same seas with the second-order drift force "
        f"(fost.simulate second_order={drift['mode']!r}, model used {used}: 'newman' is the "
        "mean drift and Newman's approximation of the slow drift from the body's mean drift "
        "coefficients); means over the seeds."
    )
    if drift["reason"]:
        cap += f" Drift not computed: {drift['reason']}."
    report.table(
        Table(
            "irregular_drift",
            ["case", "quantity", "first order", "with mean and slow drift"],
            rows,
            cap,
        )
    )


def energy_outside(wave: Any, omega: np.ndarray) -> float:
    """Fraction of the sea's variance m0 = int S dw outside the data's frequency range.

    The integrals by the trapezoid on 4000 points up to 10 peak frequencies (the JONSWAP tail
    beyond holds under 1e-4 of m0).
    """
    w = omega[np.isfinite(omega)]
    wp = 2 * np.pi / wave.tp
    grid = np.linspace(1e-3, 10 * wp, 4000)
    s = wave.density(grid)
    total = float(np.trapezoid(s, grid))
    inside = (grid >= w.min()) & (grid <= w.max())
    return float(1 - np.trapezoid(np.where(inside, s, 0.0), grid) / total) if total else 0.0
