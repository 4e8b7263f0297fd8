"""Time-domain simulation of the Cummins equation: :func:`simulate`.

(M + A_inf) x'' + int_0^t K(t - s) x'(s) ds + D1 x' + D2 |x'| x' + C x
    = F_exc(t) + F_moor(x) + F_conn(x, x') + F_const  (Cummins 1962; thesis eq. 2.44)

integrated in Rust by classical RK4 at a fixed step, the memory integral evaluated consistently
at every stage (or the state-space realisation's states stepped within it by exponential time
differencing, ETDRK4 of Cox & Matthews 2002); see ``fost_core::cummins``. The GIL is released
during the run and Ctrl-C stops it cleanly (:class:`KeyboardInterrupt`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _core, slow_drift, validity
from . import _validate as v
from .body import Body
from .errors import InputError, NumericalError
from .progress import ProgressBar
from .result import Result
from .waves import Wave

__all__ = ["simulate"]


def _initial(value: ArrayLike | None, name: str, size: int, n: int) -> list[float]:
    if value is None:
        return [0.0] * size
    a = v.real_array(value, name)
    if a.shape == (n,):
        a = np.concatenate([a, np.zeros(size - n)])
    if a.shape != (size,):
        raise InputError(f"{name}: shape {a.shape}, expected ({n},) or ({size},)")
    return a.tolist()


def simulate(
    body: Body,
    wave: Wave | None,
    duration: float,
    dt: float,
    *,
    radiation: str = "convolution",
    output_dt: float | None = None,
    x0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    ramp: float | None = None,
    kernel_length: float | None = None,
    tank_model: str = "modal",
    second_order: str | None = "auto",
    drift_cutoff: float | None = None,
    wave_drift_damping: bool = False,
    moordyn: Any = None,
    progress: bool = False,
    on_progress: Callable[[int, int], None] | None = None,
) -> Result:
    """Simulate a body in waves (or in calm water, ``wave=None``).

    Parameters
    ----------
    body
        The body (or bodies), with moorings, connectors, tanks.
    wave
        :class:`~fost.RegularWave`, :class:`~fost.Jonswap`, :class:`~fost.PiersonMoskowitz`,
        :class:`~fost.WaveSpectrum`, :class:`~fost.ElevationRecord`, or None. Spectral seas
        are synthesised a time chunk at a time while the run reads them (``wave.stream``), so
        the forcing's memory does not grow with the duration; the others are tables.
    duration
        Simulated time (s).
    dt
        Fixed RK4 step (s). A warning is issued when dt exceeds a tenth of the shortest
        natural period of the linearised system.
    radiation
        ``"convolution"`` (exact memory integral, kernel resampled to the step),
        ``"state_space"`` (fitted realisation) or ``"none"``.
    output_dt
        Output spacing (s), a multiple of dt; every step by default.
    x0, v0
        Initial displacement and velocity (n,) or (n + m,) (m, rad; m/s, rad/s).
    ramp
        Duration (s) of the start-up ramp (1 - cos(pi t / T_r)) / 2 on the wave, drift and
        constant forces; by default 20 s for irregular waves, two periods for regular waves and
        none in calm water. Pass 0 for no ramp.
    kernel_length
        Truncate the retardation kernel to this length (s); its full length by default.
    tank_model
        ``"modal"`` (tank modes as coordinates, causal), ``"kernel"`` (the thesis's model 1:
        impulsive inertia plus the internal kernel as a two-sided convolution, regular waves
        only; the run starts from its periodic steady state, found by shooting, so it takes
        no ``x0``, ``v0`` or ``ramp``, and the radiation kernel is folded over the period too)
        or ``"frozen"`` (rigid liquid).
    second_order
        The second-order (drift) wave force, reported as ``Result.forces["drift"]``:
        ``"newman"`` (mean and slow drift by Newman's approximation from the body's mean drift
        coefficients), ``"qtf"`` (mean and slow drift from the full difference-frequency QTF
        ``HydroData.qtf``), ``"mean"`` (the mean drift force only) or None. The default
        ``"auto"`` is ``"newman"`` when the body has drift coefficients and None otherwise: the
        slow drift excites the soft mooring modes, Newman's approximation is accurate at their
        low difference frequencies and cheap, and D(w) follows the body's own motions
        (``fost.slow_drift``). Regular waves get the mean drift A^2 D(w) whatever the choice
        (but None). Spectral seas and records are synthesised from their components.
    drift_cutoff
        With ``second_order="qtf"``: the highest difference frequency kept (rad/s); the QTF's
        whole frequency span by default.
    wave_drift_damping
        Add the sea's wave-drift damping by Aranha's formula (``fost.slow_drift``) to the
        slow surge, sway and yaw, reported as ``Result.forces["wave_drift_damping"]``; needs
        the body's drift coefficients and a second-order model (not None). Off by default.
    moordyn
        A :class:`~fost.MoorDyn` model coupled to the run (dynamic mooring lines, the
        ``[moordyn]`` extra), stepped once per fost step; its load is
        ``Result.forces["moordyn"]``. One built by ``MoorDyn.from_body(body)`` replaces the
        body's quasi-static catenaries, whose ``line_tensions`` columns then hold MoorDyn's
        fairlead tensions (their anchor tensions, uplift and laid lengths NaN). See
        ``docs/moorings.md``.
    progress
        Show a tqdm progress bar of the run's steps (off by default). For
        ``tank_model="kernel"`` it counts the steps of the shooting's one-period runs (one per
        unknown of the periodic state, the slow part) and of the final run, out of a total
        that grows if the shooting needs more iterations.
    on_progress
        Called as ``on_progress(done, total)`` (steps, as the bar counts them) about every
        0.1 s while the run goes on, and once at its end with ``done == total``.

    Returns
    -------
    Result

    """
    duration = v.positive(duration, "duration")
    dt = v.positive(dt, "dt")
    n_steps, every = _steps(duration, dt, output_dt)
    from .waves import RegularWave

    validity.check_kernel_length(body, kernel_length, radiation)
    validity.check_wave_band(wave, dt)
    if moordyn is not None:
        moordyn.check_body(body)
    so = _SecondOrder(second_order, drift_cutoff, wave_drift_damping)
    prep = body.prepare(
        dt,
        radiation=radiation,
        kernel_length=kernel_length,
        tank_model=tank_model,
        # a periodic tank model (the kernel model) needs it; the others ignore it
        wave_period=wave.period if isinstance(wave, RegularWave) else None,
        drift_damping=_drift_damping(body, [wave], 2 * n_steps + 1, dt / 2, so),
        external=None if moordyn is None else moordyn.load(body.reference_points, every),
        catenaries=moordyn is None or not moordyn.replaces_catenaries,
    )
    # the kernel model's runs start from their periodic steady state (found by shooting)
    periodic = prep.system.starts_periodic
    if moordyn is not None and periodic:
        raise InputError(
            f"moordyn: tank_model={tank_model!r} runs (periodic steady states) take no MoorDyn"
        )
    size = prep.n + prep.m
    validity.check_cost(n_steps, every, size, prep.n, len(body.mooring_lines), len(body.connectors))
    unstable = validity.instability(body, tank_model, prep.coordinate_names, prep.memo)
    if unstable:
        import warnings

        warnings.warn(unstable, stacklevel=2)
    if periodic and (x0 is not None or v0 is not None or ramp):
        raise InputError(
            f"tank_model: {tank_model!r} runs start from their periodic steady state "
            "(found by shooting): no x0, v0 or ramp"
        )
    y0 = _initial(x0, "x0", size, prep.n)
    vel0 = _initial(v0, "v0", size, prep.n)
    exc, eta, mean, r, sea, drift = _forcing(
        body, wave, prep.n, 2 * n_steps + 1, dt / 2, 0.0 if periodic else ramp, so
    )
    bar = ProgressBar(None, progress, "simulate", unit="step")

    def report(done: int, total: int) -> None:
        bar.set(done, total)
        if on_progress is not None:
            on_progress(done, total)

    try:
        out = prep.system.run(
            exc,
            eta,
            mean,
            n_steps=n_steps,
            output_every=every,
            y0=y0,
            v0=vel0,
            ramp=r,
            sea=sea,
            drift=drift,
            progress=report if progress or on_progress is not None else None,
        )
    except NumericalError as err:
        if unstable:  # the right word: not a time-step problem
            raise NumericalError(f"{unstable} ({err})") from None
        raise
    finally:
        bar.close()
    if moordyn is not None and moordyn.replaces_catenaries:
        _dynamic_line_columns(out, moordyn.tensions)
    res = _result(
        out,
        prep,
        dt,
        {
            "radiation": radiation,
            "tank_model": tank_model,
            "wave": repr(wave),
            "ramp": r,
            "second_order": str(so.used),
            "wave_drift_damping": "aranha" if so.damping else "none",
        },
        body,
    )
    res.attrs["validity"] = validity.flag_result(res, body)
    return res


def _steps(duration: float, dt: float, output_dt: float | None) -> tuple[int, int]:
    """Return the number of steps and the output stride (shared with ``simulate_many``)."""
    n_steps = int(round(duration / dt))
    if abs(n_steps * dt - duration) > 1e-6 * dt:
        raise InputError(f"duration: {duration} s is not a multiple of dt = {dt} s")
    every = 1 if output_dt is None else int(round(v.positive(output_dt, "output_dt") / dt))
    if every < 1 or abs(every * dt - (output_dt or dt)) > 1e-6 * dt:
        raise InputError(f"output_dt: {output_dt} s is not a multiple of dt = {dt} s")
    if every > n_steps:
        raise InputError(
            f"output_dt: {output_dt} s is longer than the duration {duration} s "
            "(the run would keep only its first sample)"
        )
    return n_steps, every


class _SecondOrder:
    """A run's second-order settings (``fost.slow_drift``); ``used``: the model it got."""

    def __init__(self, mode: str | None, cutoff: float | None, damping: bool = False) -> None:
        mode = None if mode == "none" else mode
        if mode not in slow_drift.MODES:
            raise InputError(f"second_order: expected one of {slow_drift.MODES}, got {mode!r}")
        if not isinstance(damping, bool | np.bool_):
            raise InputError(f"wave_drift_damping: expected True or False, got {damping!r}")
        self.mode, self.cutoff, self.damping = mode, cutoff, bool(damping)
        self.used: str | None = None


def _drift_damping(body: Body, waves: list[Any], n_samples: int, h: float, so: _SecondOrder) -> Any:
    """Return the runs' wave-drift damping (n, n) (``fost.slow_drift``), or None.

    One matrix for all ``waves`` (the runs share one prepared system): their seas must give the
    same one, as the seeds of one sea state do.
    """
    if not so.damping:
        return None
    out = None
    seen: set[str] = set()
    for wave in waves:
        # the seeds of one sea state share its spectrum, and so its damping: make it once
        same = dataclasses.is_dataclass(wave) and hasattr(wave, "seed")
        key = repr(dataclasses.replace(wave, seed=0)) if same else repr(wave)  # type: ignore[type-var]
        if key in seen:
            continue
        seen.add(key)
        if wave is None:
            raise InputError("wave_drift_damping: calm water has none (wave is None)")
        if slow_drift.resolve(body, wave.heading, so.mode) is None:
            raise InputError(
                "wave_drift_damping: needs a second-order model (second_order 'newman', "
                "'qtf' or 'mean') and the body's drift coefficients"
            )
        b = slow_drift.sea_drift_damping(body, wave, n_samples, h)
        if out is not None and not np.array_equal(b, out):
            raise InputError(
                "wave_drift_damping: the runs' seas differ (spectrum or heading), so their "
                "damping does; run each sea state on its own (fost.sweep does)"
            )
        out = b
    return out


def _forcing(
    body: Body,
    wave: Wave | None,
    n: int,
    n_samples: int,
    h: float,
    ramp: float | None,
    so: _SecondOrder | None = None,
) -> tuple[Any, Any, Any, float, Any, Any]:
    """Return one run's excitation, elevation, mean force, ramp, sea and slow-drift force.

    A spectral sea comes as a ``fost._core.ChunkedSea`` that the run fills a time chunk at a
    time (empty tables), so that its memory does not grow with the duration; regular waves and
    records as tables (sea None). The slow-drift force (``so``: ``fost.slow_drift``) is a
    ``fost._core.DriftForce`` streamed the same way, on the same components, or None (its mean
    is then in the mean force). Shared with ``simulate_many`` so that its runs equal
    ``simulate``'s bit for bit.
    """
    from .waves import ElevationRecord, RegularWave, _Spectral

    so = so or _SecondOrder("auto", None)
    sea = drift = None
    if wave is None:
        # Calm water: no excitation series at all.
        exc, eta, mean = np.zeros((0, n)), np.zeros(0), np.zeros(n)
        default_ramp = 0.0
    elif isinstance(wave, _Spectral):
        s, dw, seed, k0, n_fft, tr, _ = wave.sea(body, n_samples=n_samples, h=h, mean=False)
        c = _core.random_components(s, dw, seed)
        sea = _core.ChunkedSea(c, k0, tr, n_fft)
        exc, eta = np.zeros((0, n)), np.zeros(0)
        mean, drift = _drift(body, wave.heading, c, k0, dw, n_fft, so)
        default_ramp = 20.0
    else:
        from ._memory import require

        require(
            8.0 * 2 * n_samples * (n + 1),
            f"{type(wave).__name__}: the forcing table of "
            f"{n_samples:.4g} half-steps x {n + 1} channels",
            "use a shorter duration (spectral seas are streamed and need no table)",
        )
        real = wave.realise(body, n_samples=n_samples, h=h)
        exc, eta = real.force, real.elevation
        so.used = slow_drift.resolve(body, wave.heading, so.mode)
        if isinstance(wave, RegularWave):
            # One component: the mean drift A^2 Q-(w, w) only.
            c = np.array([wave.amplitude * np.exp(1j * wave.phase)])
            so.used = "mean" if so.used == "newman" else so.used
            mean = (
                real.mean_force
                if so.used == "mean"
                else slow_drift.mean_drift(body, wave.heading, np.array([wave.omega]), c, so.used)
            )
        elif isinstance(wave, ElevationRecord) and so.used is not None:
            c, k0, dw, n_rec = slow_drift.record_components(eta, h)
            mean, drift = _drift(body, wave.heading, c, k0, dw, n_rec, so)
        else:
            mean = np.zeros(n)
        default_ramp = 2.0 * wave.period if hasattr(wave, "period") else 20.0
    r = default_ramp if ramp is None else float(ramp)
    if body.constant_force.any() and ramp is None:
        r = max(r, 20.0)
    return (
        np.ascontiguousarray(exc),
        np.ascontiguousarray(eta),
        np.ascontiguousarray(mean, dtype=float),
        r,
        sea,
        drift,
    )


def _drift(
    body: Body, heading: float, c: Any, k0: int, dw: float, n_fft: int, so: _SecondOrder
) -> tuple[Any, Any]:
    """Return the mean and streamed slow-drift force of components ``c`` (sets ``so.used``)."""
    so.used = slow_drift.resolve(body, heading, so.mode)
    w = (k0 + np.arange(c.size)) * dw
    if so.used in (None, "mean"):
        return slow_drift.mean_drift(body, heading, w, c, so.used), None
    force = slow_drift.drift_force(body, heading, c, k0, dw, n_fft, so.used, cutoff=so.cutoff)
    return np.zeros(body.n), force


def _dynamic_line_columns(out: dict[str, Any], tensions: Any) -> None:
    """Append the dynamic lines' columns (after the springs', as the catenaries' would be)."""
    t = np.asarray(tensions, dtype=float)
    out["tensions"] = np.concatenate([out["tensions"], t], axis=1)
    nan = np.full_like(t, np.nan)
    for k in ("anchor_tensions", "anchor_uplift", "laid_lengths"):
        out[k] = np.concatenate([out[k], nan], axis=1)


def _lines(arr: Any, prep: Any) -> Any:
    """Return the core's line columns (springs, then catenaries) in the given lines' order."""
    order = list(getattr(prep, "line_order", ()))
    if arr.ndim >= 2 and order == list(range(arr.shape[1])):
        return arr  # already in order (no copy of the series)
    return arr[..., order, :] if arr.ndim == 3 else arr[:, order] if order else arr


def _result(
    out: dict[str, Any], prep: Any, dt: float, attrs: dict[str, Any], body: Body | None = None
) -> Result:
    n = prep.n
    y, vel, acc = out["y"], out["v"], out["a"]
    lines = {
        k: _lines(out[k], prep)
        for k in ("tensions", "anchor_tensions", "anchor_uplift", "laid_lengths")
    }
    forces = dict(out["forces"])
    wdd = getattr(prep, "drift_damping", None)
    if wdd is not None and "linear_damping" in forces:
        # The wave-drift damping sits in the run's linear damping: report it apart.
        f = _core.matrix_force(vel, np.asarray(wdd, dtype=float), vel.shape[1])
        forces["wave_drift_damping"] = f
        forces["linear_damping"] = forces["linear_damping"] - f
    ainf = getattr(prep, "added_mass_inf", None)
    if ainf is not None and "radiation" in forces:
        # The A_inf part of the radiation force, -A_inf x'' (it sits in the mass matrix while
        # integrating): "radiation" + "radiation_added_mass" is HydroDyn's radiation force.
        forces["radiation_added_mass"] = _core.matrix_force(
            acc, np.asarray(ainf, dtype=float), acc.shape[1]
        )
    if "ramp" in attrs:
        attrs = {
            **attrs,
            "ramp_shape": "(1 - cos(pi t / ramp)) / 2 for t < ramp, on the wave, "
            "drift and constant forces; ramp in s (0: none)",
        }
    return Result(
        time=out["time"],
        motion=y[:, :n],
        velocity=vel[:, :n],
        acceleration=acc[:, :n],
        coordinates=y,
        coordinate_velocities=vel,
        forces=forces,
        line_tensions=lines["tensions"],
        connector_tensions=out["connector_tensions"],
        wave_elevation=out["elevation"] if out["elevation"].size else np.zeros(y.shape[0]),
        dof_names=prep.coordinate_names,
        dt=dt,
        attrs=attrs,
        anchor_tensions=lines["anchor_tensions"],
        anchor_uplift=lines["anchor_uplift"],
        laid_lengths=lines["laid_lengths"],
        line_names=() if body is None else body.line_names,
        line_mbl=None if body is None else body.line_mbl,
    )
