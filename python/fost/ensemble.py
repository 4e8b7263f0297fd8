"""Many runs of one body in parallel: :func:`simulate_many`.

Every run is the Rust function that :func:`fost.simulate` calls, on the same prepared system and
on the same wave, so an ensemble's runs equal single ``simulate`` calls with the same waves (and
seeds) bit for bit. The runs are spread over all cores by rayon with the GIL released; each
worker makes its own wave: a spectral sea is synthesised in Rust a time chunk at a time as the run
reads it (``wave.stream``), regular waves and records as tables (``wave.realise``). With
``keep="statistics"`` each run is reduced to its statistics in Rust while it integrates (a
streaming accumulator fed at every output step, the same one ``Result.statistics()`` runs over a
stored series), so no output series is stored: for spectral seas a run's memory is its
components, one chunk of forcing and the statistics, growing neither with the number of runs nor
with the duration.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from . import _core, validity
from . import _validate as v
from .body import Body
from .errors import InputError
from .progress import ProgressBar
from .result import Result
from .simulate import _drift_damping, _forcing, _initial, _lines, _result, _SecondOrder, _steps
from .waves import Wave, WaveSpectrum

__all__ = ["simulate_many", "with_seed"]

# the columns of the core's summary tables, by name
_COLUMN = {name: k for k, name in enumerate(_core.SUMMARY_STATS)}


def with_seed(wave: Wave, seed: int) -> Wave:
    """Return ``wave`` with another random seed (irregular waves only)."""
    if isinstance(wave, WaveSpectrum):
        assert wave.omega is not None and wave.values is not None
        return WaveSpectrum(wave.omega, wave.values, wave.heading, int(seed))
    if not hasattr(wave, "seed"):
        raise InputError(f"seeds: {type(wave).__name__} has no random seed")
    return cast(Wave, dataclasses.replace(cast(Any, wave), seed=int(seed)))


def simulate_many(
    body: Body,
    waves: Sequence[Wave | None] | Wave,
    duration: float,
    dt: float,
    *,
    seeds: Sequence[int] | int | None = None,
    keep: str = "statistics",
    radiation: str = "convolution",
    output_dt: float | None = None,
    start: float | None = None,
    x0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    ramp: float | None = None,
    kernel_length: float | None = None,
    tank_model: str = "modal",
    second_order: str | None = "auto",
    drift_cutoff: float | None = None,
    wave_drift_damping: bool = False,
    workers: int | None = None,
    progress: bool = True,
    on_progress: Callable[[int], None] | None = None,
) -> list[Result] | Any:
    """Run many simulations of one body in parallel (all cores, GIL released).

    Parameters
    ----------
    body
        The body (or bodies), as for :func:`fost.simulate`.
    waves
        One wave per run (``None`` for calm water), or one irregular wave with ``seeds``.
    duration, dt
        Simulated time and fixed RK4 step (s), shared by all runs.
    seeds
        Random seeds (or their number, ``range(seeds)``): each wave is run once per seed
        (``len(waves) * len(seeds)`` runs, wave-major).
    keep
        ``"statistics"``: reduce each run in Rust to its statistics and return an
        :class:`xarray.Dataset` indexed by run; ``"series"``: return a list of
        :class:`~fost.Result`.
    radiation, output_dt, x0, v0, ramp, kernel_length, tank_model, second_order, drift_cutoff
        As for :func:`fost.simulate` (the drift force of each run on its own components).
    wave_drift_damping
        As for :func:`fost.simulate`; the runs must share one sea spectrum and heading (the
        seeds of one sea state), since they share one prepared system.
    start
        With ``keep="statistics"``: discard the output before this time (s), as
        ``Result.statistics(start=...)``; the whole run by default.
    workers
        Number of threads; all cores by default.
    progress
        Show a tqdm progress bar (``False`` in scripts that want silence).
    on_progress
        Called with the number of finished runs as they finish (e.g. for a GUI).

    Returns
    -------
    list of Result, or xarray.Dataset
        For ``"statistics"``: variables ``max``, ``min``, ``mean``, ``std`` (m, rad), ``tz`` (s)
        of the motions and ``velocity_std`` (m/s, rad/s; its square is the spectral moment m2)
        indexed by (``run``, ``dof``); ``tension_*`` (fairlead), ``anchor_tension_*``,
        ``laid_length_*``, ``uplift_*`` (vertical force on the anchor, > 0: uplift) by
        (``run``, ``line``), and ``utilisation`` (``tension_max`` / the line's MBL, NaN
        without one);
        ``connector_tension_*`` by (``run``, ``connector``); ``elevation_*`` by ``run``; the
        coordinates ``wave`` (repr), and ``hs``, ``tp``, ``seed`` where the waves have them.
        These equal ``simulate(...).statistics(start=start)`` of each run bit for bit.

    """
    duration = v.positive(duration, "duration")
    dt = v.positive(dt, "dt")
    if keep not in ("statistics", "series"):
        raise InputError(f"keep: expected 'statistics' or 'series', got {keep!r}")
    wave_list: list[Wave | None] = list(waves) if isinstance(waves, Sequence) else [waves]
    sea_state = None
    if seeds is not None:
        seed_list = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
        wave_list = [None if w is None else with_seed(w, s) for w in wave_list for s in seed_list]
        sea_state = np.repeat(np.arange(len(wave_list) // max(len(seed_list), 1)), len(seed_list))
    if not wave_list:
        raise InputError("waves: no runs")
    if workers is not None and int(workers) < 1:
        raise InputError(f"workers: must be >= 1, got {workers}")
    n_steps, every = _steps(duration, dt, output_dt)
    validity.check_kernel_length(body, kernel_length, radiation)
    so = _SecondOrder(second_order, drift_cutoff, wave_drift_damping)
    prep = body.prepare(
        dt,
        radiation=radiation,
        kernel_length=kernel_length,
        tank_model=tank_model,
        drift_damping=_drift_damping(body, wave_list, 2 * n_steps + 1, dt / 2, so),
    )
    size = prep.n + prep.m
    if keep == "series":
        validity.check_cost(
            n_steps,
            every,
            size,
            prep.n,
            len(body.mooring_lines),
            len(body.connectors),
            runs=len(wave_list),
            what="simulate_many",
        )
    elif n_steps * len(wave_list) > validity.LONG_RUN_STEPS:
        validity.check_cost(
            n_steps, n_steps, size, prep.n, 0, 0, runs=len(wave_list), what="simulate_many"
        )
    y0 = _initial(x0, "x0", size, prep.n)
    vel0 = _initial(v0, "v0", size, prep.n)
    n_samples, h = 2 * n_steps + 1, dt / 2
    ramps = [0.0] * len(wave_list)

    def realise(i: int) -> tuple[Any, ...]:
        out = _forcing(body, wave_list[i], prep.n, n_samples, h, ramp, so)
        ramps[i] = out[3]
        return out

    bar = ProgressBar(len(wave_list), progress, f"{len(wave_list)} runs")

    def report(done: int) -> None:
        bar(done)
        if on_progress is not None:
            on_progress(done)

    try:
        raw: Any = _core.run_many(
            prep.system,
            realise,
            len(wave_list),
            n_steps=n_steps,
            output_every=every,
            y0=y0,
            v0=vel0,
            keep="series" if keep == "series" else "statistics",
            start=-np.inf if start is None else float(start),
            workers=None if workers is None else int(workers),
            progress=report,
        )
    finally:
        bar.close()
    if keep == "series":
        results = [
            _result(
                out,
                prep,
                dt,
                {
                    "radiation": radiation,
                    "tank_model": tank_model,
                    "wave": repr(w),
                    "ramp": r,
                    "second_order": str(so.used),
                    "wave_drift_damping": "aranha" if so.damping else "none",
                },
                body,
            )
            for out, w, r in zip(raw, wave_list, ramps, strict=True)
        ]
        for res in results:
            res.attrs["validity"] = validity.flag_result(res, body)
        return results
    ds = _dataset(
        raw,
        wave_list,
        prep,
        body,
        dt * every,
        {
            "duration": duration,
            "dt": dt,
            "output_dt": dt * every,
            "radiation": radiation,
            "tank_model": tank_model,
            "second_order": str(so.used),
            "wave_drift_damping": "aranha" if so.damping else "none",
            **({} if start is None else {"start": float(start)}),
        },
    )
    if sea_state is not None:
        ds = ds.assign_coords(sea_state=("run", sea_state))
    return ds


def _dataset(
    raw: dict[str, Any],
    waves: list[Wave | None],
    prep: Any,
    body: Body,
    dt_out: float,
    attrs: dict[str, Any],
) -> Any:
    import xarray as xr

    n_runs = len(waves)
    coords: dict[str, Any] = {
        "run": np.arange(n_runs),
        "dof": list(prep.coordinate_names[: prep.n]),
        "line": list(body.line_names)
        if len(body.line_names) == raw["tensions"].shape[1]
        else np.arange(raw["tensions"].shape[1]),
        "connector": np.arange(raw["connector_tensions"].shape[1]),
        "wave": ("run", [repr(w) for w in waves]),
    }
    for name in ("hs", "tp", "seed", "heading", "gamma"):
        vals = [getattr(w, name, None) for w in waves]
        if all(x is not None for x in vals):
            coords[name] = ("run", np.asarray(vals))
    data: dict[str, Any] = {}
    lines = {
        key: _lines(raw[key], prep)
        for key in ("tensions", "anchor_tensions", "anchor_uplift", "laid_lengths")
    }
    for name, k in _COLUMN.items():
        data[name] = (("run", "dof"), raw["motion"][:, :, k])
        data[f"tension_{name}"] = (("run", "line"), lines["tensions"][:, :, k])
        if name != "tz":
            data[f"anchor_tension_{name}"] = (("run", "line"), lines["anchor_tensions"][:, :, k])
            data[f"laid_length_{name}"] = (("run", "line"), lines["laid_lengths"][:, :, k])
            data[f"uplift_{name}"] = (("run", "line"), lines["anchor_uplift"][:, :, k])
        data[f"connector_tension_{name}"] = (
            ("run", "connector"),
            raw["connector_tensions"][:, :, k],
        )
        data[f"elevation_{name}"] = (("run",), raw["elevation"][:, k])
    data["velocity_std"] = (("run", "dof"), raw["velocity"][:, :, _COLUMN["std"]])
    mbl = (
        body.line_mbl
        if len(body.line_mbl) == raw["tensions"].shape[1]
        else np.full(raw["tensions"].shape[1], np.nan)
    )
    data["utilisation"] = (("run", "line"), lines["tensions"][:, :, _COLUMN["max"]] / mbl[None, :])
    data["samples"] = (("run",), raw["samples"].astype(np.int64))
    if "tension_slack_fraction" in raw:  # fraction of the analysed samples at zero tension
        data["tension_slack_fraction"] = (("run", "line"), raw["tension_slack_fraction"])
    ds = xr.Dataset(
        data, coords=coords, attrs={**attrs, "analysed_duration": _analysed(raw, dt_out)}
    )
    ds["max"].attrs["units"] = "m or rad"
    ds["tz"].attrs["long_name"] = "mean zero up-crossing period (s)"
    validity.flag_statistics(ds, body)
    return ds


def _analysed(raw: dict[str, Any], dt_out: float) -> float:
    """Duration (s) of the analysed window (samples - 1) * output_dt of the first run."""
    return float((raw["samples"][0] - 1) * dt_out) if raw["samples"].size else 0.0
