"""Sweeps over sea states and seeds, on one machine or a cluster: :func:`sweep`.

A sweep runs every case (a sea state: Hs, Tp, ...) with every seed. One case (all its seeds,
run in parallel by :func:`fost.simulate_many`) is one task: in this process by default, or on
any :class:`concurrent.futures.Executor` (processes, or a cluster: Dask's
``distributed.Client(...).get_executor()``, which dask-jobqueue's schedulers feed with
workers on an HPC queue without any change here). The results are one :class:`xarray.Dataset`
indexed by ``case`` and ``seed``; with ``out`` it is rewritten to NetCDF (atomically) after each
finished case, so an interrupted sweep keeps what finished, and calling :func:`sweep` again with
the same arguments runs only the missing cases.
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import io
import math
import os
import re
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .body import Body
from .ensemble import simulate_many
from .errors import InputError, ParseError
from .progress import ProgressBar
from .waves import Jonswap, PiersonMoskowitz

__all__ = ["SeaStates", "read_sea_states", "sweep"]

_CASE_KEYS = ("hs", "tp", "gamma", "heading", "spectrum", "probability")
_SPECTRA = ("jonswap", "pierson_moskowitz")


@dataclass(frozen=True, eq=False)
class SeaStates:
    """A table of sea states (one case each).

    Attributes
    ----------
    hs, tp
        Significant wave height (m) and peak period (s) per case.
    probability
        Probability of occurrence per case (sums to 1 for a scatter diagram), NaN if unknown.
    gamma
        JONSWAP peak enhancement per case (3.3 by default).
    heading
        Wave heading per case (rad).

    """

    hs: NDArray[np.float64]
    tp: NDArray[np.float64]
    probability: NDArray[np.float64]
    gamma: NDArray[np.float64]
    heading: NDArray[np.float64]

    @classmethod
    def from_scatter(
        cls,
        hs: ArrayLike,
        tp: ArrayLike,
        occurrence: ArrayLike,
        *,
        gamma: float = 3.3,
        heading: float = 0.0,
    ) -> SeaStates:
        """Cases from a scatter diagram: ``occurrence[i, j]`` for Hs ``hs[i]`` and Tp ``tp[j]``.

        Empty cells are dropped; the occurrences are normalised to probabilities.
        """
        h = np.asarray(hs, dtype=float)
        t = np.asarray(tp, dtype=float)
        occ = np.asarray(occurrence, dtype=float)
        if occ.shape != (h.size, t.size):
            raise InputError(f"occurrence: shape {occ.shape}, expected ({h.size}, {t.size})")
        if not np.isfinite(occ).all() or (occ < 0).any() or occ.sum() <= 0:
            raise InputError("occurrence: must be finite, >= 0 and not all zero")
        i, j = np.nonzero(occ > 0)
        return cls(
            h[i],
            t[j],
            occ[i, j] / occ.sum(),
            np.full(i.size, float(gamma)),
            np.full(i.size, float(heading)),
        )

    def __len__(self) -> int:
        return int(self.hs.size)

    def cases(self) -> list[dict[str, float]]:
        """Return the cases as dicts for :func:`sweep`."""
        return [
            {
                "hs": float(self.hs[k]),
                "tp": float(self.tp[k]),
                "gamma": float(self.gamma[k]),
                "heading": float(self.heading[k]),
                "probability": float(self.probability[k]),
            }
            for k in range(len(self))
        ]


def _key(name: str) -> str:
    """Header cell to a key: lower case, units in brackets and spaces dropped."""
    return re.sub(r"[\s_]*[\[(].*?[\])]", "", name.strip().lower()).replace(" ", "_")


def _number(text: str, path: Path, line: int, field: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ParseError(f"not a number: {text!r}", file=path, line=line, field=field) from None
    if not math.isfinite(value):
        raise ParseError(f"not a finite number: {text!r}", file=path, line=line, field=field)
    return value


def read_sea_states(path: str | PathLike[str]) -> SeaStates:
    """Read a sea-state table from a CSV file.

    Two layouts are recognised (``#`` starts a comment line):

    * a list, with a header naming the columns ``hs`` (m), ``tp`` (s) and optionally
      ``probability`` (or ``occurrence``/``count``, normalised to sum 1), ``gamma``,
      ``heading_deg`` (degrees) or ``heading`` (radians); units in brackets are ignored;
    * a scatter diagram: the first row holds a label and then the Tp values, each further row an
      Hs value and then the occurrences (empty cells and zeros are dropped).
    """
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ParseError(f"cannot read file ({exc.strerror})", file=p) from None
    if b"\x00" in raw[:4096]:
        raise ParseError("binary file where a CSV table was expected", file=p, line=1)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")  # a spreadsheet's Latin-1 header ("Hs [m]", "dir [°]")
    try:
        rows = [
            (k + 1, r)
            for k, r in enumerate(csv.reader(io.StringIO(text, newline="")))
            if r and not r[0].lstrip().startswith("#") and any(c.strip() for c in r)
        ]
    except csv.Error as exc:
        raise ParseError(f"not a CSV table ({exc})", file=p) from None
    if len(rows) < 2:
        raise ParseError("needs a header and at least one row", file=p, line=1)
    line0, header = rows[0]
    keys = [_key(c) for c in header]
    if "hs" in keys and "tp" in keys:
        return _read_list(p, keys, rows[1:])
    tps = [_number(c, p, line0, f"column {j + 1}") for j, c in enumerate(header[1:]) if c.strip()]
    if not tps:
        raise ParseError(
            "neither a list (columns hs, tp) nor a scatter diagram (Tp values "
            "across the first row)",
            file=p,
            line=line0,
        )
    for j, t in enumerate(tps):
        _check_positive(t, p, line0, f"tp (column {j + 2})")
        if j and t in tps[:j]:
            raise ParseError(f"tp = {t:g} s listed twice", file=p, line=line0, field="tp")
    hs, occ = [], []
    seen: dict[float, int] = {}
    for line, r in rows[1:]:
        h = _check_positive(_number(r[0], p, line, "hs"), p, line, "hs")
        if h in seen:
            raise ParseError(
                f"hs = {h:g} m listed twice (first at line {seen[h]})",
                file=p,
                line=line,
                field="hs",
            )
        seen[h] = line
        hs.append(h)
        if len([c for c in r[len(tps) + 1 :] if c.strip()]):
            raise ParseError(
                f"more cells than the {len(tps)} Tp values of the header",
                file=p,
                line=line,
                field="occurrence",
            )
        cells = [c.strip() for c in r[1 : len(tps) + 1]] + [""] * (len(tps) + 1 - len(r))
        row = [
            0.0 if not c else _number(c, p, line, f"tp={tps[j]:g}")
            for j, c in enumerate(cells[: len(tps)])
        ]
        for j, val in enumerate(row):
            if not math.isfinite(val) or val < 0:
                raise ParseError(
                    f"occurrence {val:g}: must be finite and >= 0",
                    file=p,
                    line=line,
                    field=f"tp={tps[j]:g}",
                )
        occ.append(row)
    if not any(any(r) for r in occ):
        raise ParseError("all occurrences are zero", file=p, line=line0, field="occurrence")
    short = [line for line, r in rows[1:] if len(r) < len(tps) + 1]
    if short:
        warnings.warn(
            f"{p}:{short[0]}: {len(short)} row(s) with fewer cells than the {len(tps)} "
            "Tp values of the header, read as empty (a row cut short?)",
            stacklevel=2,
        )
    steps = np.diff(np.sort(hs))
    if not steps.size:
        warnings.warn(
            f"{p}: a scatter diagram of one Hs row (is the table cut short?)", stacklevel=2
        )
    elif steps.size > 1 and steps.max() > 1.5 * steps.min():
        warnings.warn(
            f"{p}: the Hs rows are not evenly spaced (steps {steps.min():g} to "
            f"{steps.max():g} m): is a row missing?",
            stacklevel=2,
        )
    return SeaStates.from_scatter(hs, tps, occ)


def _check_positive(value: float, path: Path, line: int, field: str) -> float:
    if not math.isfinite(value) or value <= 0:
        raise ParseError(f"{value:g}: must be finite and > 0", file=path, line=line, field=field)
    return value


def _read_list(p: Path, keys: list[str], rows: list[tuple[int, list[str]]]) -> SeaStates:
    aliases = {"occurrence": "probability", "count": "probability", "prob": "probability"}
    named_probability = "probability" in keys or "prob" in keys
    keys = [aliases.get(k, k) for k in keys]
    known = {"hs", "tp", "probability", "gamma", "heading", "heading_deg", "heading_rad"}
    for k in keys:
        if k and k not in known:
            raise ParseError(
                f"unknown column {k!r} (known: {sorted(known)})", file=p, line=1, field=k
            )
    if len(set(k for k in keys if k)) != len([k for k in keys if k]):
        raise ParseError("a column named twice", file=p, line=1, field="header")
    cols: dict[str, list[float]] = {k: [] for k in keys if k}
    for line, r in rows:
        if len([c for c in r[len(keys) :] if c.strip()]):
            raise ParseError(
                f"more cells than the {len(keys)} columns of the header", file=p, line=line
            )
        r = list(r) + [""] * (len(keys) - len(r))
        for k, c in zip(keys, r, strict=False):
            if not k:
                continue
            val = _number(c, p, line, k) if c.strip() else math.nan
            if k in ("hs", "tp"):
                _check_positive(val, p, line, k)  # required: never empty, NaN, <= 0
            elif k == "probability" and not (math.isnan(val) or (math.isfinite(val) and val >= 0)):
                raise ParseError(f"{val:g}: must be finite and >= 0", file=p, line=line, field=k)
            elif k == "gamma" and not (math.isnan(val) or (math.isfinite(val) and val >= 1)):
                raise ParseError(f"{val:g}: JONSWAP gamma must be >= 1", file=p, line=line, field=k)
            elif not (math.isnan(val) or math.isfinite(val)):
                raise ParseError(f"{val:g}: must be finite", file=p, line=line, field=k)
            cols[k].append(val)
    n = len(cols["hs"])
    if "probability" in cols:
        prob_in = np.asarray(cols["probability"], dtype=float)
        if np.isnan(prob_in).any() and not np.isnan(prob_in).all():
            first_nan = int(np.argmax(np.isnan(prob_in)))
            raise ParseError(
                "probability: empty cell among given probabilities",
                file=p,
                line=rows[first_nan][0],
                field="probability",
            )
        if np.isfinite(prob_in).all() and prob_in.sum() <= 0:
            raise ParseError("probability: all zero", file=p, line=rows[0][0], field="probability")

    def col(name: str, default: float) -> NDArray[np.float64]:
        a = np.asarray(cols.get(name, [default] * n), dtype=float)
        return np.where(np.isnan(a), default, a)

    prob = np.asarray(cols.get("probability", [math.nan] * n), dtype=float)
    if "probability" in cols and np.isfinite(prob).all() and prob.sum() > 0:
        total = float(prob.sum())
        if named_probability and prob.max() <= 1 and abs(total - 1) > 1e-3:
            # fractions (all <= 1) that do not sum to 1: a row lost or repeated (counts and
            # percentages are normalised without a word)
            warnings.warn(
                f"{p}: the probabilities sum to {total:.6g}, not 1: normalised; is "
                "a row missing or repeated?",
                stacklevel=3,
            )
        prob = prob / total
    table = np.column_stack(
        [
            cols["hs"],
            cols["tp"],
            col("gamma", 3.3),
            col("heading_deg", 0.0)
            if "heading_deg" in cols
            else col("heading_rad" if "heading_rad" in cols else "heading", 0.0),
        ]
    )
    _, first, count = np.unique(table, axis=0, return_index=True, return_counts=True)
    if (count > 1).any():
        again = int(sorted(set(range(n)) - set(first.tolist()))[0])
        raise ParseError(
            "this sea state (hs, tp, gamma, heading) is listed twice", file=p, line=rows[again][0]
        )
    heading = (
        np.deg2rad(col("heading_deg", 0.0))
        if "heading_deg" in cols
        else col("heading_rad" if "heading_rad" in cols else "heading", 0.0)
    )
    return SeaStates(
        np.asarray(cols["hs"], dtype=float),
        np.asarray(cols["tp"], dtype=float),
        prob,
        col("gamma", 3.3),
        heading,
    )


def _cases(
    cases: SeaStates | Iterable[Mapping[str, Any]] | str | PathLike[str],
) -> list[dict[str, Any]]:
    if isinstance(cases, str | PathLike):
        cases = read_sea_states(cases)
    if isinstance(cases, SeaStates):
        cases = cases.cases()
    out = []
    for k, c in enumerate(cases):
        bad = set(c) - set(_CASE_KEYS)
        if bad:
            raise InputError(f"cases[{k}]: unknown keys {sorted(bad)} (known: {_CASE_KEYS})")
        if "hs" not in c or "tp" not in c:
            raise InputError(f"cases[{k}]: needs 'hs' and 'tp'")
        spectrum = str(c.get("spectrum", "jonswap"))
        if spectrum not in _SPECTRA:
            raise InputError(f"cases[{k}]: spectrum {spectrum!r} not in {_SPECTRA}")
        case: dict[str, Any] = {
            "hs": float(c["hs"]),
            "tp": float(c["tp"]),
            "gamma": float(c.get("gamma", 1.0 if spectrum != "jonswap" else 3.3)),
            "heading": float(c.get("heading", 0.0)),
            "spectrum": spectrum,
            "probability": float(c.get("probability", math.nan)),
        }
        try:  # every case is checked before the first one runs
            if not math.isfinite(case["heading"]):
                raise InputError(f"heading: must be finite, got {case['heading']}")
            if not (math.isnan(case["probability"]) or case["probability"] >= 0):
                raise InputError(f"probability: must be >= 0, got {case['probability']}")
            _wave(case, 0)
        except InputError as exc:
            raise InputError(f"cases[{k}]: {exc}") from None
        out.append(case)
    if not out:
        raise InputError("cases: empty")
    return out


def _wave(case: Mapping[str, Any], seed: int) -> Jonswap | PiersonMoskowitz:
    if case.get("spectrum", "jonswap") == "pierson_moskowitz":
        return PiersonMoskowitz(case["hs"], case["tp"], heading=case["heading"], seed=seed)
    return Jonswap(case["hs"], case["tp"], gamma=case["gamma"], heading=case["heading"], seed=seed)


def run_case(
    body: Body, case: Mapping[str, Any], seeds: Sequence[int], settings: Mapping[str, Any]
) -> Any:
    """Run one case with all its seeds (the task a :func:`sweep` sends to an executor).

    Returns the statistics of :func:`fost.simulate_many` indexed by ``seed``.
    """
    waves = [_wave(case, int(s)) for s in seeds]
    ds: Any = simulate_many(
        body,
        waves,
        settings["duration"],
        settings["dt"],
        keep="statistics",
        **{k: v for k, v in settings.items() if k not in ("duration", "dt")},
    )
    drop = [c for c in ("wave", "hs", "tp", "heading", "gamma", "seed", "run") if c in ds.coords]
    return ds.drop_vars(drop).rename(run="seed").assign_coords(seed=np.asarray(seeds))


def sweep(
    cases: SeaStates | Iterable[Mapping[str, Any]] | str | PathLike[str],
    *,
    body: Body,
    seeds: Sequence[int] | int = 10,
    duration: float = 10800.0,
    dt: float,
    executor: cf.Executor | None = None,
    out: str | PathLike[str] | None = None,
    radiation: str = "convolution",
    output_dt: float | None = None,
    start: float | None = None,
    kernel_length: float | None = None,
    tank_model: str = "modal",
    second_order: str | None = "auto",
    drift_cutoff: float | None = None,
    wave_drift_damping: bool = False,
    workers: int | None = None,
    progress: bool = True,
) -> Any:
    """Run every case with every seed; results as one Dataset indexed by case and seed.

    Parameters
    ----------
    cases
        Sea states: dicts with ``hs`` (m), ``tp`` (s) and optionally ``gamma``, ``heading``
        (rad), ``spectrum`` (``"jonswap"`` or ``"pierson_moskowitz"``), ``probability``; or a
        :class:`SeaStates`; or the path of a CSV table (:func:`read_sea_states`).
    body
        The body; pickled (without its prepared Rust systems) to a process or cluster
        executor's workers, which prepare their own.
    seeds
        Random seeds, or their number (``range(seeds)``).
    duration, dt
        Duration of each run and the RK4 step (s).
    executor
        Any :class:`concurrent.futures.Executor`, one task per case; None runs the cases here,
        one after the other, each with all cores. For a cluster use Dask:
        ``distributed.Client(cluster).get_executor()`` (``pip install fost[cluster]``).
    out
        NetCDF file rewritten after each finished case; an existing file of the same sweep is
        resumed (its finished cases are not run again), one of another sweep is refused.
    radiation, output_dt, start, kernel_length, tank_model, second_order, drift_cutoff
        As for :func:`fost.simulate_many`.
    wave_drift_damping
        As for :func:`fost.simulate_many` (each case with its own sea's wave-drift damping).
    workers
        Threads per case (all cores of the machine running it by default).
    progress
        Show a tqdm progress bar of the finished cases.

    Returns
    -------
    xarray.Dataset
        The statistics of :func:`fost.simulate_many` with dims (``case``, ``seed``, ...), the
        case parameters ``hs``, ``tp``, ``gamma``, ``heading``, ``probability`` as coordinates
        along ``case``, and ``done`` (case), True for the cases that finished. Each run's
        statistics equal those of a single :func:`fost.simulate` call with the same seed,
        bit for bit.

    """
    case_list = _cases(cases)
    seed_list = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
    if not seed_list:
        raise InputError("seeds: none")
    settings: dict[str, Any] = {
        "duration": float(duration),
        "dt": float(dt),
        "radiation": radiation,
        "output_dt": output_dt,
        "start": start,
        "kernel_length": kernel_length,
        "tank_model": tank_model,
        "second_order": second_order,
        "drift_cutoff": drift_cutoff,
        "wave_drift_damping": bool(wave_drift_damping),
        "workers": workers,
        "progress": False,
    }
    signature = _signature(settings, seed_list)
    signature.update(_body_signature(body, radiation))
    done: dict[int, Any] = {}
    path = None if out is None else Path(out)
    if path is not None and path.exists():
        done = _resume(path, case_list, signature)
    todo = [k for k in range(len(case_list)) if k not in done]
    bar = ProgressBar(len(case_list), progress, f"{len(case_list)} cases x {len(seed_list)} seeds")
    bar(len(done))
    try:
        if executor is None:
            for k in todo:
                done[k] = run_case(body, case_list[k], seed_list, settings)
                _finish(path, done, case_list, seed_list, signature, bar)
        else:
            futures = {
                executor.submit(run_case, body, case_list[k], seed_list, settings): k for k in todo
            }
            try:
                for f in cf.as_completed(futures):
                    done[futures[f]] = f.result()
                    _finish(path, done, case_list, seed_list, signature, bar)
            finally:
                for f in futures:
                    f.cancel()
    finally:
        bar.close()
    return _assemble(done, case_list, seed_list, signature)


def _signature(settings: Mapping[str, Any], seeds: list[int]) -> dict[str, Any]:
    """Return what must match for a file to be resumed (stored as attributes)."""
    sig = {
        k: ("none" if v is None else int(v) if isinstance(v, bool) else v)
        for k, v in settings.items()
        if k
        in (
            "duration",
            "dt",
            "radiation",
            "output_dt",
            "start",
            "kernel_length",
            "tank_model",
            "second_order",
            "drift_cutoff",
            "wave_drift_damping",
        )
    }
    sig["seeds"] = ",".join(str(s) for s in seeds)
    return {f"sweep_{k}": v for k, v in sig.items()}


def _body_signature(body: Body, radiation: str) -> dict[str, Any]:
    """Fingerprint of the body (data, mass, moorings, tanks, the kernel it runs with), version.

    The radiation model the run uses is resolved first (``body.kernel`` or
    ``body.state_space``, computed once here if not given), so that a body built the same way
    gives the same fingerprint whether or not it has run before.
    """
    from . import _core
    from .fingerprint import fingerprint

    if not isinstance(body, Body):
        raise InputError(f"body: expected a fost.Body, got {type(body).__name__}")
    if radiation == "convolution":
        body.kernel  # noqa: B018 - resolves the lazily computed kernel
    elif radiation == "state_space":
        body.state_space  # noqa: B018
    state = {
        k: v
        for k, v in vars(body).items()
        if not (k == "_kernel" and radiation not in ("convolution", "state_space"))
        and not (k == "_state_space" and radiation != "state_space")
    }
    return {"sweep_body": fingerprint(state), "sweep_fost_version": str(_core.__version__)}


def _case_table(case_list: list[dict[str, Any]]) -> dict[str, Any]:
    """Return the case parameters as coordinates along ``case``."""
    table: dict[str, Any] = {
        name: ("case", np.asarray([c[name] for c in case_list], dtype=float))
        for name in ("hs", "tp", "gamma", "heading", "probability")
    }
    table["spectrum"] = ("case", np.asarray([c["spectrum"] for c in case_list], dtype=str))
    return table


def _assemble(
    done: Mapping[int, Any],
    case_list: list[dict[str, Any]],
    seeds: list[int],
    signature: Mapping[str, Any],
) -> Any:
    import xarray as xr

    if not done:
        raise InputError("sweep: no finished case to assemble")
    template = next(iter(done.values()))
    blank = xr.full_like(template.astype(float), np.nan)
    parts = [done.get(k, blank) for k in range(len(case_list))]
    ds = xr.concat(
        parts, dim="case", data_vars="all", coords="minimal", compat="override", join="override"
    )
    ds = ds.assign_coords(case=np.arange(len(case_list)), **_case_table(case_list))
    ds["done"] = ("case", np.asarray([k in done for k in range(len(case_list))]))
    ds.attrs.update(template.attrs)
    ds.attrs.update(signature)
    return ds


def _finish(
    path: Path | None,
    done: Mapping[int, Any],
    case_list: list[dict[str, Any]],
    seeds: list[int],
    signature: Mapping[str, Any],
    bar: ProgressBar,
) -> None:
    """Record a finished case: rewrite the file atomically (write, then rename) and report."""
    bar(len(done))
    if path is None:
        return
    ds = _assemble(done, case_list, seeds, signature)
    tmp = path.with_name(path.name + ".part")
    ds.to_netcdf(tmp, engine="h5netcdf")
    os.replace(tmp, path)


def _resume(
    path: Path, case_list: list[dict[str, Any]], signature: Mapping[str, Any]
) -> dict[int, Any]:
    """Return the finished cases stored in ``path``, after checking it holds this very sweep."""
    import xarray as xr

    try:
        with xr.open_dataset(path, engine="h5netcdf") as f:
            ds = f.load()
        if "done" not in ds or "case" not in ds.dims:
            raise ValueError("no 'done' variable or 'case' dimension")
    except Exception as exc:  # noqa: BLE001 - h5py/xarray/OS errors all mean the same here
        raise InputError(
            f"out: {path} exists but cannot be read as a fost sweep file "
            f"({type(exc).__name__}: {exc}). fost writes it atomically (a '.part' file, then "
            "a rename), so it was damaged afterwards (a full disk, a copy cut short) or is "
            "another file; move it away to start the sweep again (its finished cases are "
            "lost), or restore a good copy to resume"
        ) from None
    body_fp = ds.attrs.get("sweep_body")
    if body_fp is None:
        raise InputError(
            f"out: {path} records no body fingerprint (written by an older fost), "
            "so it cannot be shown to hold this body's results; choose another "
            "file or remove it"
        )
    if str(body_fp) != str(signature["sweep_body"]):
        raise InputError(
            f"out: {path} holds the results of another body (fingerprint {str(body_fp)[:12]}, "
            f"this body's {str(signature['sweep_body'])[:12]}: its hydrodynamic data, mass, "
            "moorings, tanks or kernel differ); resuming would mix two bodies' results. "
            "Choose another file, or remove this one to start again"
        )
    for k, val in signature.items():
        if str(ds.attrs.get(k)) != str(val):
            raise InputError(
                f"out: {path} holds another sweep ({k} = {ds.attrs.get(k)!r}, "
                f"this one has {val!r}); remove it or choose another file"
            )
    if ds.sizes.get("case") != len(case_list):
        raise InputError(
            f"out: {path} holds {ds.sizes.get('case')} cases, this sweep {len(case_list)}"
        )
    for name in ("hs", "tp", "gamma", "heading"):
        if not np.allclose(ds[name].values, [c[name] for c in case_list], rtol=1e-12):
            raise InputError(f"out: {path} holds other cases ({name} differs)")
    keep = [
        c
        for c in ("hs", "tp", "gamma", "heading", "probability", "spectrum", "case")
        if c in ds.coords
    ]
    return {
        int(k): ds.isel(case=int(k)).drop_vars(keep + ["done"])
        for k in np.flatnonzero(ds["done"].values)
    }


# ---------------------------------------------------------------------------------- CLI
def add_sweep_parser(sub: Any) -> None:
    """Register ``fost sweep`` on the CLI's subparsers."""
    p = sub.add_parser("sweep", help="statistics of a sea-state table over seeds")
    p.add_argument(
        "table",
        help="CSV sea-state table: a list (hs, tp [, probability, gamma, "
        "heading_deg]) or a scatter diagram (Tp across, Hs down)",
    )
    p.add_argument("--body", required=True, help="Python file that defines `body` (a fost.Body)")
    p.add_argument("--seeds", type=int, default=10, help="number of seeds (0, 1, ...)")
    p.add_argument("--out", required=True, help="NetCDF file; an existing one is resumed")
    p.add_argument("--duration", type=float, default=10800.0, help="s (default 3 hours)")
    p.add_argument("--dt", type=float, default=0.05, help="RK4 step (s)")
    p.add_argument("--output-dt", type=float, default=None, help="output spacing (s)")
    p.add_argument(
        "--start",
        type=float,
        default=None,
        help="discard the output before this time (s) in the statistics",
    )
    p.add_argument("--radiation", default="convolution", choices=["convolution", "state_space"])
    p.add_argument("--workers", type=int, default=None, help="threads (all cores by default)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def cli_sweep(args: Any) -> int:
    """Run ``fost sweep``."""
    import runpy
    import sys

    from .errors import FostError

    try:
        body = runpy.run_path(args.body).get("body")
        if not isinstance(body, Body):
            raise InputError(f"--body: {args.body} must define `body`, a fost.Body")
        ds = sweep(
            args.table,
            body=body,
            seeds=args.seeds,
            duration=args.duration,
            dt=args.dt,
            out=args.out,
            radiation=args.radiation,
            output_dt=args.output_dt,
            start=args.start,
            workers=args.workers,
            progress=not args.no_progress,
        )
    except (FostError, OSError) as exc:
        print(f"fost sweep: {exc}", file=sys.stderr)
        return 1
    print(f"fost sweep: {ds.sizes['case']} cases x {ds.sizes['seed']} seeds -> {args.out}")
    return 0
