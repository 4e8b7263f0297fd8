"""Regular-wave stage: time-domain RAOs against frequency-domain ones (thesis 4.12-4.15)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .config import StudyConfig
from .frequency_domain import dof_index, scale
from .report import Report, Table, legend_outside

__all__ = ["run_regular"]


def run_regular(
    report: Report, cases: dict[str, Any], cfg: StudyConfig, progress: Any = None
) -> dict[str, Any]:
    """Regular-wave runs at ``cfg.periods`` per case; RAOs fitted over whole periods.

    Uses :func:`fost.rao_time_domain` (least-squares harmonic fit over the last ``n_fit``
    periods after ``cfg.transient`` s) and :meth:`fost.Body.rao` at the same frequencies.
    Returns per case the periods, time-domain and frequency-domain RAOs and the largest
    relative amplitude difference per DOF.
    """
    import matplotlib.pyplot as plt
    import xarray as xr

    import fost

    periods = np.array(sorted(cfg.periods, reverse=True), dtype=float)  # ascending omega
    w = 2 * np.pi / periods
    report.section(
        "Regular waves",
        f"{periods.size} regular waves of amplitude "
        f"{cfg.amplitude:g} m (small: the time domain keeps the mooring geometry "
        "exact, and a 1 m wave at the pitch resonance would leave the linear "
        "range), periods "
        f"{periods.min():g} to {periods.max():g} s, "
        f"{cfg.transient:g} s allowed for transients, RAOs fitted over the last "
        f"{cfg.n_fit} periods (fost.rao_time_domain), against the frequency-domain "
        "RAOs of the same body" + report.ref(" (thesis Figs. 4.12-4.14)") + ". The "
        "filled case is run "
        "with the causal modal tank model and with the kernel model"
        + report.ref(" (the thesis's model 1)")
        + " (the "
        "internal kernel from the added mass alone, tank_model='kernel', its "
        "periodic steady state found by shooting, 40 steps per period).",
    )
    out: dict[str, Any] = {}
    rows = []
    fig, axes = plt.subplots(
        len(cfg.dofs) + 1,
        len(cases),
        figsize=(6 * len(cases), 2.6 * (len(cfg.dofs) + 1)),
        squeeze=False,
        sharex=True,
    )
    ds_vars = {}
    for col, (name, body) in enumerate(cases.items()):
        td = []
        for p in periods:  # one call per period, for the progress bar
            r = fost.rao_time_domain(
                body,
                [p],
                cfg.amplitude,
                cfg.heading,
                transient=cfg.transient,
                n_fit=cfg.n_fit,
                radiation=cfg.radiation,
            )
            td.append(r.rao[0])
            if progress is not None:
                progress.update(1)
        td_rao = np.array(td)
        fd_rao = body.rao(w, heading=cfg.heading)
        # The thesis's model 1 (internal kernel from the added mass alone, two-sided) beside the
        # causal modal model: periodic steady states by shooting, 40 steps per period.
        kn_rao = _kernel_model_raos(body, periods, cfg, progress) if _sloshing(body) else None
        rel = {}
        for row, d in enumerate(cfg.dofs):
            i = dof_index(body, d)
            e = np.abs(td_rao[:, i]) / np.abs(fd_rao[:, i]) - 1
            rel[d] = e
            ax = axes[row, col]
            # one period only: the curve is that one point (a grid of equal values is refused)
            wf = np.linspace(w.min(), w.max(), 400) if w.size > 1 else w
            ax.plot(
                wf,
                np.abs(body.rao(wf, heading=cfg.heading)[:, i]) * scale(d),
                "k-",
                lw=1,
                label="frequency domain",
            )
            ax.plot(
                w,
                np.abs(td_rao[:, i]) * scale(d),
                "o",
                ms=4,
                label="time domain" + (" (modal tank)" if kn_rao is not None else ""),
            )
            ax.set_title(f"{name}: {d}")
            ax.set_ylabel(f"|{d}| ({'deg/m' if scale(d) != 1 else 'm/m'})")
            ax.grid(alpha=0.3)
            axes[-1, col].plot(w, 100 * e, "o-", ms=4, label=f"{d}")
            rows.append(
                [
                    name,
                    d,
                    float(np.abs(e).max()),
                    float(periods[np.argmax(np.abs(e))]),
                    float(np.abs(np.angle(td_rao[:, i] / fd_rao[:, i])).max()),
                ]
            )
            if kn_rao is not None:
                ek = np.abs(kn_rao[:, i]) / np.abs(fd_rao[:, i]) - 1
                axes[-1, col].plot(w, 100 * ek, "x--", ms=5, label=f"{d} (kernel model)")
                ax.plot(
                    w,
                    np.abs(kn_rao[:, i]) * scale(d),
                    "x",
                    ms=5,
                    label="time domain (kernel model)",
                )
                rows.append(
                    [
                        f"{name} (kernel model)",
                        d,
                        float(np.abs(ek).max()),
                        float(periods[np.argmax(np.abs(ek))]),
                        float(np.abs(np.angle(kn_rao[:, i] / fd_rao[:, i])).max()),
                    ]
                )
        legend_outside(axes[0, col])
        ax = axes[-1, col]
        ax.set_xlabel("omega (rad/s)")
        ax.set_ylabel("|TD| / |FD| - 1 (%)")
        ax.grid(alpha=0.3)
        legend_outside(ax)
        out[name] = {"periods": periods, "td": td_rao, "fd": fd_rao, "relative": rel}
        ds_vars[f"td_{name}"] = (("period", "dof"), np.abs(td_rao))
        ds_vars[f"td_phase_{name}"] = (("period", "dof"), np.angle(td_rao))
        ds_vars[f"fd_{name}"] = (("period", "dof"), np.abs(fd_rao))
        ds_vars[f"fd_phase_{name}"] = (("period", "dof"), np.angle(fd_rao))
        if kn_rao is not None:
            ds_vars[f"td_kernel_{name}"] = (("period", "dof"), np.abs(kn_rao))
            ds_vars[f"td_kernel_phase_{name}"] = (("period", "dof"), np.angle(kn_rao))
    fig.tight_layout()
    report.figure(
        fig,
        "rao_time_vs_frequency",
        "Time-domain RAOs (markers) against "
        "frequency-domain RAOs (lines), " + " and ".join(cases) + " (m/m, deg/m); "
        "the markers sit on the lines, so the bottom row gives their relative "
        "difference in %.",
    )
    report.table(
        Table(
            "rao_time_vs_frequency",
            ["case", "DOF", "max |TD/FD| - 1", "at period (s)", "max phase diff (rad)"],
            rows,
            f"Largest differences over the {periods.size} periods.",
        )
    )
    per_rows = []
    for k, p in enumerate(periods):
        per_rows.append([p] + [float(out[n]["relative"][d][k]) for n in cases for d in cfg.dofs])
    report.table(
        Table(
            "rao_time_vs_frequency_per_period",
            ["period (s)"] + [f"{n} {d}" for n in cases for d in cfg.dofs],
            per_rows,
            "|TD RAO| / |FD RAO| - 1 at every period.",
        )
    )
    xr.Dataset(
        ds_vars, coords={"period": periods, "dof": list(next(iter(cases.values())).hydro.dof_names)}
    ).to_netcdf(report.results_dir / "regular_rao.nc", engine="h5netcdf")

    # time histories at the history period (thesis Fig. 4.15)
    tp = cfg.history_period
    fig, axes = plt.subplots(
        len(cfg.dofs) + 1, 1, figsize=(9, 2.2 * (len(cfg.dofs) + 1)), sharex=True
    )
    amps: dict[str, dict[str, float]] = {}
    for name, body in cases.items():
        r = fost.rao_time_domain(
            body,
            [tp],
            cfg.history_amplitude,
            cfg.heading,
            transient=cfg.transient,
            n_fit=cfg.n_fit,
            radiation=cfg.radiation,
            keep_results=True,
        )
        res = r.results[0]
        amps[name] = {
            d: float(np.abs(r.rao[0, dof_index(body, d)]) * scale(d) * cfg.history_amplitude)
            for d in cfg.dofs
        }
        sel = res.time >= res.time[-1] - 10 * tp
        for ax, d in zip(axes[1:], cfg.dofs, strict=True):
            ax.plot(res.time[sel], res.motion[sel, dof_index(body, d)] * scale(d), label=name)
            ax.set_ylabel(d + (" (deg)" if scale(d) != 1 else " (m)"))
        axes[0].plot(res.time[sel], res.wave_elevation[sel], "k", lw=1)
    axes[0].set_ylabel("wave elevation (m)")
    legend_outside(axes[1])
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    report.figure(
        fig,
        "regular_time_histories",
        f"Time histories in the regular wave of "
        f"period {tp:g} s, amplitude {cfg.history_amplitude:g} m, after the transient"
        + report.ref(" (thesis Fig. 4.15)")
        + ". Amplitudes: "
        + "; ".join(
            f"{n}: "
            + ", ".join(f"{d} {a:.3g} {'deg' if scale(d) != 1 else 'm'}" for d, a in amp.items())
            for n, amp in amps.items()
        )
        + ".",
    )
    out["history_amplitudes"] = amps
    return out


def _sloshing(body: Any) -> bool:
    """Return whether the body carries a tank whose liquid sloshes (not a frozen one)."""
    import fost

    return any(not isinstance(entry[0], fost.FrozenTank) for entry in body.tanks)


def _kernel_model_raos(
    body: Any, periods: np.ndarray, cfg: StudyConfig, progress: Any = None
) -> np.ndarray:
    """Time-domain RAOs with ``tank_model="kernel"`` (the thesis's model 1) at every period.

    The kernel model's runs start on their periodic steady state (shooting), so no transient
    is simulated; 40 steps per period keep the shooting cheap (its cost grows with the cube of
    the steps per period) and the trapezoid convolution within about (2 pi / 40)^2 / 12 = 0.2 %.
    """
    import fost

    out = []
    for p in periods:
        r = fost.rao_time_domain(
            body,
            [p],
            cfg.amplitude,
            cfg.heading,
            dt=p / 40,
            n_fit=cfg.n_fit,
            radiation="convolution",
            tank_model="kernel",
        )
        out.append(r.rao[0])
        if progress is not None:
            progress.update(1)
    return np.array(out)
