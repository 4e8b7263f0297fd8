"""Forced-motion driver in the style of OpenFAST's HydroDyn driver.

The radiation force of a prescribed motion and the excitation force of a wave, without
integrating the body.

:func:`radiation_force` returns, for a motion x(t) prescribed on a uniform time grid,

    F_rad(t) = -A_inf x''(t) - mu(t),   mu(t) = int_{t_0}^{t} K(t - s) x'(s) ds

(Cummins 1962), split into its two parts. The memory integral is the simulator's own
discretisation (trapezoid rule on the grid with its Euler-Maclaurin end correction at lag 0,
(dt^2/12) (K'(0) x'(t) - K(0) x''(t)), computed in Rust, ``fost_core::cummins::forced``),
and the body is at rest before the first sample (no ramp: the motion is the user's). Missing
derivatives are taken by second-order finite differences (Rust).

:func:`excitation_force` returns the wave excitation on the grid exactly as :func:`fost.simulate`
forces the body (same synthesis), but without a start-up ramp.

**HydroDyn's one-step lag.** HydroDyn's convolution radiation (``Conv_Radiation.f90``,
``Conv_Rdtn_CalcOutput``) sums, at time t_n, the velocity history that
``Conv_Rdtn_UpdateDiscState`` saved up to the *previous* step (``MaxInd = IndRdtn``, "from the
previous time-step"), with the same trapezoid weights (halved first and last terms). Its memory
force at t_n is therefore exactly fost's trapezoid sum of the same kernel at t_{n-1}, without
fost's end correction (an O(dt^2) term):
``F_HD(t_n) = -mu(t_{n-1})``, a one-step lag (a phase lag w dt for a sinusoid of frequency w).
A sample-by-sample comparison of fost's ``memory_force`` with HydroDyn's radiation channels for
the same prescribed motion must shift HydroDyn's by one step (or compare as dt -> 0).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .errors import InputError
from .hydro import HydroData

if TYPE_CHECKING:
    import xarray as xr

    from .body import Body
    from .kernel import Kernel
    from .waves import Wave

__all__ = ["excitation_force", "radiation_force"]


def _grid(time: ArrayLike) -> tuple[NDArray[np.float64], float]:
    t = v.real_array(time, "time", (None,))
    if t.size < 3:
        raise InputError("time: at least three samples are needed")
    d = np.diff(t)
    if (d <= 0).any() or not np.allclose(d, d[0], rtol=1e-9, atol=0):
        raise InputError("time: must be uniformly spaced and increasing (one step dt)")
    return t, float(d[0])


def _series(value: ArrayLike | None, name: str, nt: int, n: int) -> NDArray[np.float64] | None:
    if value is None:
        return None
    a = v.real_array(value, name)
    if a.ndim == 1 and n == 1:
        a = a[:, None]
    if a.shape != (nt, n):
        raise InputError(f"{name}: shape {a.shape}, expected ({nt}, {n}) (time x DOF)")
    return np.ascontiguousarray(a)


def radiation_force(
    body_or_hydro: Body | HydroData,
    time: ArrayLike,
    displacement: ArrayLike | None = None,
    velocity: ArrayLike | None = None,
    acceleration: ArrayLike | None = None,
    *,
    kernel: Kernel | None = None,
    kernel_length: float = 60.0,
) -> xr.Dataset:
    """Radiation force of a prescribed motion (HydroDyn driver style), split in its two parts.

    Parameters
    ----------
    body_or_hydro
        A :class:`~fost.Body` (its A_inf and kernel settings) or :class:`~fost.HydroData`.
    time
        Uniform times (n_t,) in s; the body is at rest before ``time[0]``.
    displacement, velocity, acceleration
        (n_t, n) in m, rad (and per s, s^2). Give at least one of displacement / velocity;
        a missing velocity or acceleration is the finite-difference derivative of the next
        lower one given.
    kernel
        The retardation kernel to use; by default :func:`fost.retardation` of the data on
        0 .. ``kernel_length`` s with the time step of ``time``.
    kernel_length
        Length (s) of the default kernel.

    Returns
    -------
    xarray.Dataset
        ``added_mass_force`` = -A_inf x'', ``memory_force`` = -mu, ``radiation_force`` (their
        sum, HydroDyn's radiation channels), on ``time`` x ``dof`` (N, N m; CF ``units``),
        and the motion used; ``attrs`` state the start (at rest, no ramp) and the kernel.

    """
    import xarray as xr

    from .body import Body
    from .kernel import retardation

    if isinstance(body_or_hydro, Body):
        hd, ainf = body_or_hydro.hydro, body_or_hydro.added_mass_inf
    elif isinstance(body_or_hydro, HydroData):
        hd, ainf = body_or_hydro, body_or_hydro.added_mass_inf
    else:
        raise InputError(
            f"body_or_hydro: expected a fost.Body or HydroData, got {type(body_or_hydro).__name__}"
        )
    t, dt = _grid(time)
    n = hd.n_dof
    x = _series(displacement, "displacement", t.size, n)
    vel = _series(velocity, "velocity", t.size, n)
    acc = _series(acceleration, "acceleration", t.size, n)
    if vel is None:
        if x is None:
            raise InputError("displacement / velocity: give at least one")
        vel = _core.time_derivative(x, dt)
    if acc is None:
        acc = _core.time_derivative(vel, dt)
    if kernel is None:
        length = v.positive(kernel_length, "kernel_length")
        kernel = retardation(hd, np.arange(int(np.floor(length / dt + 1e-9)) + 1) * dt)
    if kernel.n_dof != n:
        raise InputError(f"kernel: {kernel.n_dof} DOFs for data of {n}")
    mu = _core.forced_memory_force(
        np.ascontiguousarray(kernel.t), np.ascontiguousarray(kernel.values), dt, vel
    )
    if ainf is None:
        raise InputError(
            "added_mass_inf: the data carry no A_inf (pass a Body with one, or "
            "fost.estimate_added_mass_inf)"
        )
    fa = -acc @ np.asarray(ainf).T
    names = list(hd.dof_names)
    unit = "N | N m (force | moment)"
    data: dict[str, Any] = {
        "added_mass_force": (("time", "dof"), fa, {"units": unit, "long_name": "-A_inf x''"}),
        "memory_force": (("time", "dof"), -mu, {"units": unit, "long_name": "-int K x' ds"}),
        "radiation_force": (("time", "dof"), fa - mu, {"units": unit}),
        "velocity": (("time", "dof"), vel, {"units": "m/s | rad/s"}),
        "acceleration": (("time", "dof"), acc, {"units": "m/s^2 | rad/s^2"}),
    }
    if x is not None:
        data["displacement"] = (("time", "dof"), x, {"units": "m | rad"})
    return xr.Dataset(
        data,
        coords={"time": ("time", t, {"units": "s"}), "dof": names},
        attrs={
            "start": "at rest before time[0]; no ramp",
            "memory_integral": "trapezoid rule on the time grid, with its lag-0 end correction",
            "kernel_length_s": float(kernel.t[-1]),
            "kernel_method": str(kernel.settings.get("method", "")),
            "rotations": "rad",
        },
    )


def excitation_force(body: Body, wave: Wave, time: ArrayLike) -> xr.Dataset:
    """Wave excitation force (and elevation) on ``time`` as :func:`fost.simulate` applies it.

    ``time`` must be uniform and start at 0 (the wave's own time origin). The forces are the
    same synthesis as the simulator's (Rust), **without** the start-up ramp that
    :func:`fost.simulate` applies. An :class:`~fost.ElevationRecord` is treated at its ends as
    it says (``ends``).
    """
    import xarray as xr

    t, dt = _grid(time)
    if abs(t[0]) > 1e-9 * dt:
        raise InputError(f"time: must start at 0 (the wave's time origin), got {t[0]:g} s")
    real = wave.realise(body, n_samples=t.size, h=dt)
    force = np.asarray(real.force)[: t.size]
    names = list(body.hydro.dof_names)
    return xr.Dataset(
        {
            "excitation_force": (("time", "dof"), force, {"units": "N | N m (force | moment)"}),
            "mean_force": (("dof",), np.asarray(real.mean_force), {"units": "N | N m"}),
            "wave_elevation": (("time",), np.asarray(real.elevation)[: t.size], {"units": "m"}),
        },
        coords={"time": ("time", t, {"units": "s"}), "dof": names},
        attrs={"ramp": "none", "wave": repr(wave), "rotations": "rad"},
    )
