"""Checks that say when a run's answer stops meaning what the user thinks it means.

Before a run: its memory and cost (:func:`check_cost`), a kernel length beyond the body's
kernel (:func:`check_kernel_length`), a time step against the wave band
(:func:`check_wave_band`), a statically unstable system (:func:`instability`). After it: motions
beyond the range of linear theory and slack mooring lines (:func:`flag_result`), recorded in
``Result.attrs["validity"]`` and warned about.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from ._memory import format_bytes, require
from .errors import InputError, ValidityWarning

__all__ = [
    "LONG_RUN_STEPS",
    "ROTATION_LIMIT_DEG",
    "SLACK_WARN_FRACTION",
    "check_cost",
    "check_kernel_length",
    "check_wave_band",
    "flag_result",
    "flag_statistics",
    "instability",
]

# Roll and pitch beyond this angle leave the small-angle range of linear (first-order)
# potential theory and of a linear hydrostatic restoring (sin(x) = x to 1.2 % at 15 deg).
ROTATION_LIMIT_DEG = 15.0
# A line slack more than this fraction of the time: its linear-spring model and the run's
# tension statistics no longer mean what they say (snap loads are not modelled).
SLACK_WARN_FRACTION = 0.05
# Runs of more RK4 steps than this state their cost before they start.
LONG_RUN_STEPS = 10**8
# Steps per shortest wave period below which a warning is given (the natural-period check in
# Body.prepare uses the same 10).
STEPS_PER_PERIOD = 10


def output_bytes(
    size: int, n_body: int, n_out: int, lines: int, connectors: int, components: int = 10
) -> float:
    """Bytes of one run's stored series (as ``fost_core::cummins::record`` allocates them).

    Per output sample: time and elevation, y, v, a of the ``size`` coordinates, ``components``
    force components of ``size`` each, the line and connector tensions; 8 bytes each.
    """
    del n_body
    return 8.0 * n_out * (2 + (3 + components) * size + lines + connectors)


def check_cost(
    n_steps: int,
    every: int,
    size: int,
    n: int,
    lines: int,
    connectors: int,
    runs: int = 1,
    what: str = "simulate",
) -> None:
    """Refuse output series that cannot fit (OutOfMemoryError); warn when a run is very long."""
    n_out = n_steps // max(every, 1) + 1
    need = runs * output_bytes(size, n, n_out, lines, connectors)
    require(
        need,
        f"{what}: the output series of {runs} run(s) x {n_out:.4g} samples x {size} coordinates",
        "store fewer samples (output_dt), a shorter duration, or "
        "reduce each run to its statistics (fost.simulate_many(..., keep='statistics'), "
        "whose memory does not grow with the duration)",
    )
    total = n_steps * runs
    if total > LONG_RUN_STEPS:
        warnings.warn(
            f"{what}: {total:.3g} RK4 steps ({runs} run(s) of {n_steps:.3g}) and "
            f"{format_bytes(need)} of output: expect a long run (minutes to hours); "
            "Ctrl-C stops it cleanly",
            stacklevel=4,
        )


def check_kernel_length(body: Any, kernel_length: float | None, radiation: str) -> None:
    """Refuse a kernel_length beyond the body's kernel (it would be cut short silently)."""
    if kernel_length is None or radiation != "convolution":
        return
    if not math.isfinite(kernel_length) or kernel_length <= 0:
        raise InputError(f"kernel_length: must be finite and > 0, got {kernel_length}")
    t = np.asarray(body.kernel.t, dtype=float)
    if kernel_length > t[-1] * (1 + 1e-9):
        raise InputError(
            f"kernel_length: {kernel_length:g} s is longer than the body's kernel "
            f"({t[-1]:g} s), which would cut the request short; build the body with a longer "
            f"kernel (kernel=fost.retardation(hd, np.arange(0, {kernel_length:g} + dt, dt)))"
        )


def check_wave_band(wave: Any, dt: float) -> None:
    """Warn when dt resolves the shortest period of the wave's components with < 10 steps."""
    from .waves import RegularWave, _Spectral

    if isinstance(wave, RegularWave):
        w_max = wave.omega
    elif isinstance(wave, _Spectral):
        w_max = wave.omega_max if wave.omega_max is not None else 6.0 * wave._peak()
    else:
        return
    t_min = 2 * np.pi / w_max
    if dt > t_min / STEPS_PER_PERIOD:
        warnings.warn(
            f"dt = {dt} s is coarse for the wave: its shortest component period is "
            f"{t_min:.4g} s (w = {w_max:.4g} rad/s), fewer than {STEPS_PER_PERIOD} "
            "steps per period",
            stacklevel=4,
        )


def instability(
    body: Any, tank_model: str, names: Any = (), memo: dict[Any, Any] | None = None
) -> str | None:
    """Describe a statically unstable linearised system (negative restoring), else None.

    ``memo``: a dict that lives as long as the body's matrices (a prepared system's ``memo``,
    dropped with it when a body attribute is set), which keeps the answer for the next run.
    """
    if memo is None:
        return _instability(body, tank_model, names)
    key = ("instability", tank_model, tuple(names))
    if key not in memo:
        memo[key] = _instability(body, tank_model, names)
    out: str | None = memo[key]
    return out


def _instability(body: Any, tank_model: str, names: Any) -> str | None:
    import scipy.linalg

    try:
        mm, _, kk = body.linearised_matrices(tank_model)
        ev, vec = scipy.linalg.eigh(0.5 * (kk + kk.T), mm)
    except Exception:  # noqa: BLE001 - a diagnosis only; the caller's error stands
        return None
    # negative beyond the round-off of the eigen-solution of a system whose free modes (yaw,
    # surge without moorings) have zero restoring: 1e-6 of the stiffest mode
    scale = float(np.abs(ev).max())
    bad = np.flatnonzero(ev < -1e-6 * scale)
    if not bad.size:
        return None
    k = int(bad[0])
    names = list(names)
    dom = int(np.argmax(np.abs(vec[:, k])))
    label = names[dom] if dom < len(names) else f"coordinate {dom}"
    return (
        f"the linearised system is statically unstable: {bad.size} mode(s) with negative "
        f"restoring (eigenvalue {ev[k]:.4g} 1/s^2, mostly {label}; e.g. a negative "
        "metacentric height or a negative mooring stiffness): its motions grow "
        "exponentially whatever the time step"
    )


def flag_result(res: Any, body: Any) -> dict[str, Any]:
    """Return the flags of a run: rotations beyond the linear range, slack lines (and warn)."""
    flags: dict[str, Any] = {"rotation_limit_deg": ROTATION_LIMIT_DEG}
    n = res.motion.shape[1]
    notes = []
    if n % 6 == 0 and res.motion.shape[0]:
        # |x| max of the rotations only, column by column, as max(max x, -min x): no |x| copy
        # (a fresh array, whose pages cost more to fault in than the passes do)
        x = res.motion
        peak = {
            i: float(np.rad2deg(max(x[:, i].max(), -x[:, i].min())))
            for i in range(n)
            if i % 6 in (3, 4)
        }
        for i in peak:
            if peak[i] > ROTATION_LIMIT_DEG:
                notes.append(f"{res.dof_names[i]} reaches {peak[i]:.3g} deg")
        flags["max_rotation_deg"] = {res.dof_names[i]: peak[i] for i in peak}
    if notes:
        flags["beyond_linear_range"] = notes
        warnings.warn(
            "the motions leave the range of linear theory (roll/pitch beyond "
            f"{ROTATION_LIMIT_DEG:g} deg): " + "; ".join(notes) + "; the results are "
            "those of the linear model, not of the structure",
            ValidityWarning,
            stacklevel=4,
        )
    tens = res.line_tensions
    lines = list(getattr(body, "mooring_lines", []) or [])
    if tens.shape[1] and tens.shape[0]:
        only = [bool(getattr(ln, "tension_only", True)) for ln in lines][: tens.shape[1]]
        only += [True] * (tens.shape[1] - len(only))
        # the fraction of samples at zero tension, line by line (a reduction along the rows of
        # a few columns is several times slower in numpy; the numbers are the same)
        zero = np.array([np.count_nonzero(tens[:, k] <= 0) for k in range(tens.shape[1])])
        slack = np.where(only, zero / tens.shape[0], 0.0)
        flags["slack_fraction"] = [float(s) for s in slack]
        big = [(k, s) for k, s in enumerate(slack) if s > SLACK_WARN_FRACTION]
        if big:
            warnings.warn(
                "mooring lines slack for a large part of the run: "
                + ", ".join(f"line {k} {100 * s:.3g} %" for k, s in big)
                + " of the time (a slack line "
                "carries no load; snap loads on re-tensioning are not modelled)",
                ValidityWarning,
                stacklevel=4,
            )
    return flags


def flag_statistics(ds: Any, body: Any) -> None:
    """Set the same flags from an ensemble's statistics (``keep="statistics"``) in ``ds``.

    Rotations from ``max``/``min``; ``tension_slack_fraction`` (run, line), the fraction of the
    analysed samples at zero tension (counted in Rust while the run integrates), and
    ``tension_slack``, True where ``tension_min`` is 0 (slack at least once).
    """
    n = ds.sizes.get("dof", 0)
    notes = []
    if n and n % 6 == 0:
        peak = np.rad2deg(np.maximum(np.abs(ds["max"].values), np.abs(ds["min"].values)))
        for i, name in enumerate(ds["dof"].values):
            if i % 6 in (3, 4) and np.nanmax(peak[:, i]) > ROTATION_LIMIT_DEG:
                notes.append(f"{name} reaches {np.nanmax(peak[:, i]):.3g} deg")
    ds.attrs["rotation_limit_deg"] = ROTATION_LIMIT_DEG
    if notes:
        ds.attrs["beyond_linear_range"] = "; ".join(notes)
        warnings.warn(
            "the motions leave the range of linear theory (roll/pitch beyond "
            f"{ROTATION_LIMIT_DEG:g} deg): " + "; ".join(notes),
            ValidityWarning,
            stacklevel=4,
        )
    if ds.sizes.get("line", 0):
        lines = list(getattr(body, "mooring_lines", []) or [])
        only = np.array(
            [bool(getattr(ln, "tension_only", True)) for ln in lines]
            + [True] * (ds.sizes["line"] - len(lines))
        )[: ds.sizes["line"]]
        slack = (ds["tension_min"].values <= 0) & only[None, :]
        ds["tension_slack"] = (("run", "line"), slack)
        if "tension_slack_fraction" in ds:
            frac = np.where(only[None, :], ds["tension_slack_fraction"].values, 0.0)
            ds["tension_slack_fraction"] = (("run", "line"), frac)
            big = frac > SLACK_WARN_FRACTION
            if big.any():
                worst = np.unravel_index(int(np.argmax(frac)), frac.shape)
                warnings.warn(
                    f"mooring lines slack for a large part of {int(big.any(axis=1).sum())} of "
                    f"{frac.shape[0]} runs (up to {100 * frac[worst]:.3g} % of the time, line "
                    f"{worst[1]}, run {worst[0]}; see 'tension_slack_fraction'): a slack line "
                    "carries no load and snap loads are not modelled",
                    ValidityWarning,
                    stacklevel=4,
                )
        elif slack.any():
            runs = int(slack.any(axis=1).sum())
            warnings.warn(
                f"mooring lines went slack in {runs} of {slack.shape[0]} runs "
                "(tension_min = 0; see 'tension_slack'): a slack line carries no load "
                "and snap loads are not modelled",
                ValidityWarning,
                stacklevel=4,
            )
