"""Ensembles of irregular-sea runs (issue 7).

:func:`simulate_many` (threads in the Rust core), :func:`sweep` (any
``concurrent.futures.Executor``, resumable), sea-state tables, and extreme-value statistics of
the maxima (Gumbel fit; Rayleigh estimate from spectral moments).
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as v
from .body import Body
from .errors import InputError
from .result import Result
from .simulate import _result
from .waves import Jonswap, PiersonMoskowitz, WaveSpectrum

__all__ = [
    "Extremes",
    "gumbel_extremes",
    "rayleigh_maximum",
    "read_sea_states",
    "simulate_many",
    "sweep",
]

_STATS = ("max", "min", "mean", "std", "tz")
SpectralWave = Jonswap | PiersonMoskowitz | WaveSpectrum


def _steps(duration: float, dt: float, output_dt: float | None) -> tuple[int, int]:
    duration = v.positive(duration, "duration")
    dt = v.positive(dt, "dt")
    n_steps = int(round(duration / dt))
    if abs(n_steps * dt - duration) > 1e-6 * dt:
        raise InputError(f"duration: {duration} s is not a multiple of dt = {dt} s")
    every = 1 if output_dt is None else int(round(v.positive(output_dt, "output_dt") / dt))
    if every < 1 or abs(every * dt - (output_dt or dt)) > 1e-6 * dt:
        raise InputError(f"output_dt: {output_dt} s is not a multiple of dt = {dt} s")
    return n_steps, every


def simulate_many(
    body: Body,
    waves: Sequence[SpectralWave],
    duration: float,
    dt: float,
    *,
    keep: str = "statistics",
    radiation: str = "convolution",
    output_dt: float | None = None,
    ramp: float = 20.0,
    kernel_length: float | None = None,
    tank_model: str = "modal",
    progress: bool = True,
) -> Any:
    """Run many irregular seas on one body in parallel (Rust threads, GIL released).

    Each run synthesises its own sea (one realisation per thread in memory), integrates it with
    the body's prepared system, and with ``keep="statistics"`` is reduced to its statistics in
    Rust. Results equal those of single :func:`fost.simulate` calls bit for bit.

    Parameters
    ----------
    body
        The body.
    waves
        Irregular seas (:class:`~fost.Jonswap`, :class:`~fost.PiersonMoskowitz`,
        :class:`~fost.WaveSpectrum`), e.g. one sea state with several seeds.
    duration, dt, radiation, output_dt, kernel_length, tank_model
        As in :func:`fost.simulate`; statistics are taken on the output samples.
    keep
        ``"statistics"``: an :class:`xarray.Dataset` indexed by ``run`` (and ``dof``, ``line``)
        with max, min, mean, std and zero up-crossing period tz of every coordinate and line
        tension; ``"series"``: a list of :class:`~fost.Result`.
    ramp
        Start-up ramp (s), as :func:`fost.simulate`'s default for irregular seas.
    progress
        Show a tqdm progress bar (one update per batch of as many runs as there are cores).

    """
    if keep not in ("statistics", "series"):
        raise InputError(f"keep: expected 'statistics' or 'series', got {keep!r}")
    waves = list(waves)
    if not waves:
        raise InputError("waves: empty")
    for k, w in enumerate(waves):
        if not hasattr(w, "sea"):
            raise InputError(f"waves[{k}]: {type(w).__name__} is not an irregular sea")
    n_steps, every = _steps(duration, dt, output_dt)
    prep = body.prepare(dt, radiation=radiation, kernel_length=kernel_length,
                        tank_model=tank_model)
    size = prep.n + prep.m
    n_samples = 2 * n_steps + 1
    batch = max(1, os.cpu_count() or 1)
    outs: list[Any] = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(waves), desc="fost runs", unit="run")
    try:
        for start in range(0, len(waves), batch):
            seas = [w.sea(body, n_samples=n_samples, h=dt / 2)
                    for w in waves[start:start + batch]]
            outs += prep.system.run_many(seas, n_steps=n_steps, output_every=every,
                                         y0=[0.0] * size, v0=[0.0] * size, ramp=float(ramp),
                                         statistics=keep == "statistics")
            if bar is not None:
                bar.update(len(seas))
    finally:
        if bar is not None:
            bar.close()
    if keep == "series":
        return [_result(o, prep, dt, {"radiation": radiation, "tank_model": tank_model,
                                      "wave": repr(w), "ramp": float(ramp)})
                for o, w in zip(outs, waves, strict=True)]
    return _statistics_dataset(outs, waves, prep.coordinate_names, body)


def _statistics_dataset(outs: list[Any], waves: Sequence[Any], names: Sequence[str],
                        body: Body) -> Any:
    import xarray as xr

    motion = np.stack([o[0] for o in outs])  # (run, coordinate, 5)
    tens = np.stack([o[1] for o in outs]) if outs and outs[0][1].size else np.zeros(
        (len(outs), 0, 5))
    data = {name: (("run", "dof"), motion[:, :, k]) for k, name in enumerate(_STATS)}
    for k, name in enumerate(_STATS):
        data[f"tension_{name}"] = (("run", "line"), tens[:, :, k])
    coords: dict[str, Any] = {"run": np.arange(len(outs)), "dof": list(names),
                              "line": np.arange(tens.shape[1])}
    for attr in ("hs", "tp", "gamma", "heading", "seed"):
        vals = [getattr(w, attr, np.nan) for w in waves]
        coords[attr] = ("run", np.asarray(vals, dtype=float if attr != "seed" else np.int64))
    return xr.Dataset(data, coords=coords, attrs={"n_hull_dof": body.n})


# ---------------------------------------------------------------------------------- extremes
@dataclass(frozen=True)
class Extremes:
    """Gumbel fit of the maxima of several runs (one value per seed).

    ``location`` mu and ``scale`` beta of F(x) = exp(-exp(-(x - mu) / beta)); the most probable
    maximum is mu; ``percentile`` is the value not exceeded with probability ``probability``;
    ``*_ci`` are (low, high) confidence intervals at level ``confidence`` from a parametric
    bootstrap.
    """

    location: float
    scale: float
    most_probable: float
    probability: float
    percentile: float
    confidence: float
    most_probable_ci: tuple[float, float]
    percentile_ci: tuple[float, float]
    n: int


def gumbel_extremes(maxima: ArrayLike, *, probability: float = 0.9, confidence: float = 0.9,
                    n_boot: int = 500, seed: int = 0) -> Extremes:
    """Fit a Gumbel distribution to run maxima by maximum likelihood (scipy).

    DNV-RP-C205 (2010) sec. 3.9 and DNV-RP-C103: the largest value of each 3-hour run is a draw
    from the distribution of maxima; fitted over seeds, its mode is the most probable maximum.
    Confidence intervals: parametric bootstrap (``n_boot`` resamples of the fitted Gumbel).
    """
    import scipy.stats

    x = v.real_array(maxima, "maxima", (None,))
    if x.size < 3:
        raise InputError("maxima: need at least three values (seeds) for a Gumbel fit")
    if not 0 < probability < 1 or not 0 < confidence < 1:
        raise InputError("probability, confidence: must lie in (0, 1)")
    mu, beta = scipy.stats.gumbel_r.fit(x)

    def quantile(m: float, b: float) -> float:
        return float(m - b * math.log(-math.log(probability)))

    rng = np.random.default_rng(seed)
    boot = np.array([scipy.stats.gumbel_r.fit(scipy.stats.gumbel_r.rvs(
        mu, beta, size=x.size, random_state=rng)) for _ in range(n_boot)])
    lo, hi = (1 - confidence) / 2, 1 - (1 - confidence) / 2
    q = np.array([quantile(m, b) for m, b in boot])
    return Extremes(
        location=float(mu), scale=float(beta), most_probable=float(mu),
        probability=probability, percentile=quantile(mu, beta), confidence=confidence,
        most_probable_ci=(float(np.quantile(boot[:, 0], lo)), float(np.quantile(boot[:, 0], hi))),
        percentile_ci=(float(np.quantile(q, lo)), float(np.quantile(q, hi))), n=int(x.size),
    )


def rayleigh_maximum(std: float, tz: float, duration: float) -> float:
    """Most probable maximum of a narrow-band Gaussian response from one run's spectral moments.

    x_mpm = sigma sqrt(2 ln N), N = duration / T_z (Ochi 1973; DNV-RP-C205 sec. 3.5.8), with
    sigma = sqrt(m0) the standard deviation and T_z = 2 pi sqrt(m0 / m2) the zero up-crossing
    period.
    """
    n = v.positive(duration, "duration") / v.positive(tz, "tz")
    if n <= 1:
        raise InputError("duration: shorter than one zero up-crossing period")
    return float(std) * math.sqrt(2 * math.log(n))


# ---------------------------------------------------------------------------------- sweeps
def read_sea_states(path: str | PathLike[str]) -> list[dict[str, float]]:
    """Read a sea-state table: one dict per row of a CSV file.

    The header names ``hs`` (m), ``tp`` (s) and optionally ``gamma``, ``heading`` (deg, converted
    to radians) and ``probability`` (a scatter diagram's weight).
    """
    rows: list[dict[str, float]] = []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        if reader.fieldnames is None or not {"hs", "tp"} <= {f.strip().lower()
                                                             for f in reader.fieldnames}:
            raise InputError(f"{path}: the header must name at least hs and tp")
        for k, row in enumerate(reader, start=2):
            rec = {key.strip().lower(): val for key, val in row.items() if key}
            try:
                case = {name: float(val) for name, val in rec.items() if val not in ("", None)}
            except ValueError as exc:
                raise InputError(f"{path}:{k}: {exc}") from None
            if "heading" in case:
                case["heading"] = math.radians(case["heading"])
            rows.append(case)
    return rows


def _wave(case: Mapping[str, float], seed: int) -> Jonswap:
    return Jonswap(case["hs"], case["tp"], case.get("gamma", 3.3), case.get("heading", 0.0),
                   seed=seed)


def _run_case(body: Body, case: Mapping[str, float], seed: int, duration: float, dt: float,
              radiation: str, output_dt: float | None) -> Any:
    return simulate_many(body, [_wave(case, seed)], duration, dt, radiation=radiation,
                         output_dt=output_dt, progress=False)


def sweep(
    cases: Sequence[Mapping[str, float]] | str | PathLike[str],
    *,
    body: Body,
    seeds: int | Iterable[int] = 1,
    duration: float,
    dt: float,
    executor: Executor | None = None,
    out: str | PathLike[str] | None = None,
    radiation: str = "convolution",
    output_dt: float | None = None,
) -> Any:
    """Statistics of every (case, seed) of a sea-state sweep, on any executor, resumable.

    Parameters
    ----------
    cases
        Dicts of JONSWAP parameters (``hs``, ``tp``, optional ``gamma``, ``heading`` in rad), or
        the path of a CSV sea-state table (:func:`read_sea_states`).
    body
        The body (pickled to the workers of a process or cluster executor).
    seeds
        Number of seeds (0, 1, ...) or the seeds themselves.
    duration, dt, radiation, output_dt
        As in :func:`fost.simulate`.
    executor
        Any :class:`concurrent.futures.Executor` (threads, processes, or a Dask cluster through
        ``dask.distributed.Client(...).get_executor()``); None runs in this process (each case
        then still uses every core through :func:`simulate_many`).
    out
        NetCDF file of the combined result. Each finished (case, seed) is also written at once
        to ``<out>.parts/``, and a rerun skips those already there, so an interrupted sweep
        keeps what finished and resumes.

    Returns
    -------
    xarray.Dataset
        The statistics indexed by ``case`` and ``seed`` (and ``dof``, ``line``), with the case
        parameters as coordinates.

    """
    import xarray as xr

    table = read_sea_states(cases) if isinstance(cases, str | PathLike) else [dict(c) for c in
                                                                              cases]
    seed_list = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
    if not table or not seed_list:
        raise InputError("cases, seeds: nothing to run")
    parts = None if out is None else Path(str(out) + ".parts")
    if parts is not None:
        parts.mkdir(parents=True, exist_ok=True)
    done: dict[tuple[int, int], Any] = {}
    todo = []
    for ci, case in enumerate(table):
        for s in seed_list:
            path = None if parts is None else parts / f"case{ci}_seed{s}.nc"
            if path is not None and path.is_file():
                done[(ci, s)] = xr.load_dataset(path, engine="h5netcdf")
            else:
                todo.append((ci, s, case, path))

    def finish(ci: int, s: int, ds: Any, path: Path | None) -> None:
        ds = ds.isel(run=0, drop=True)
        if path is not None:
            tmp = path.with_suffix(".tmp")
            ds.to_netcdf(tmp, engine="h5netcdf")
            tmp.replace(path)
        done[(ci, s)] = ds

    args = (duration, dt, radiation, output_dt)
    if executor is None:
        for ci, s, case, path in todo:
            finish(ci, s, _run_case(body, case, s, *args), path)
    else:
        futures = {executor.submit(_run_case, body, case, s, *args): (ci, s, path)
                   for ci, s, case, path in todo}
        from concurrent.futures import as_completed

        for fut in as_completed(futures):
            ci, s, path = futures[fut]
            finish(ci, s, fut.result(), path)
    rows = [xr.concat([done[(ci, s)] for s in seed_list], dim="seed")
            for ci in range(len(table))]
    ds = xr.concat(rows, dim="case").assign_coords(case=np.arange(len(table)), seed=seed_list)
    for key in sorted({k for c in table for k in c}):
        ds = ds.assign_coords({key: ("case", [c.get(key, np.nan) for c in table])})
    ds = ds.drop_vars([c for c in ("hs", "tp", "gamma", "heading") if c in ds.coords
                       and ds[c].dims != ("case",)], errors="ignore")
    if out is not None:
        ds.to_netcdf(out, engine="h5netcdf")
    return ds


def _statistics_of(result: Result) -> NDArray[np.float64]:
    """(max, min, mean, std, tz) per coordinate of a result, as simulate_many computes them."""
    from . import _core

    return _core.summary(np.ascontiguousarray(result.coordinates), result.output_dt)


# ---------------------------------------------------------------------------------- CLI
def add_sweep_parser(sub: Any) -> None:
    """Register ``fost sweep`` on the CLI's subparsers."""
    p = sub.add_parser("sweep", help="statistics of a sea-state table over seeds (JONSWAP)")
    p.add_argument("table", help="CSV with columns hs, tp [, gamma, heading (deg)]")
    p.add_argument("--body", required=True,
                   help="Python file that defines `body` (a fost.Body)")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--duration", type=float, default=10800.0)
    p.add_argument("--dt", type=float, default=0.05)
    p.add_argument("--output-dt", type=float, default=None)
    p.add_argument("--radiation", default="convolution",
                   choices=["convolution", "state_space"])
    p.add_argument("--out", required=True, help="NetCDF file (resumes from <out>.parts/)")


def cli_sweep(args: Any) -> int:
    """Run ``fost sweep``."""
    import runpy

    ns = runpy.run_path(args.body)
    body = ns.get("body")
    if not isinstance(body, Body):
        raise InputError(f"{args.body}: must define `body`, a fost.Body")
    ds = sweep(args.table, body=body, seeds=args.seeds, duration=args.duration, dt=args.dt,
               out=args.out, radiation=args.radiation, output_dt=args.output_dt)
    print(f"fost sweep: {ds.sizes['case']} cases x {ds.sizes['seed']} seeds -> {args.out}")
    return 0
