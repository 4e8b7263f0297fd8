"""NetCDF files of radiation kernels and state-space realisations, with CF ``units``.

A :class:`~fost.Kernel` is written on the dims ``time`` x ``influenced_dof`` x
``radiating_dof`` (``kernel``, with ``error``, ``tail``, ``tail_exponent``, ``active`` per
pair and ``added_mass_inf``); a :class:`~fost.StateSpace` as its exact modes table
(``mode_pair``, ``mode_params``, per-pair ``stats``) plus its impulse response sampled on
``time`` x ``influenced_dof`` x ``radiating_dof`` for plotting tools. Settings and free-form
attributes are JSON in the global attributes. Both load back exactly (:func:`load_kernel`,
:func:`load_state_space`).
"""

from __future__ import annotations

import json
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .. import _core
from .._exchange import register
from ..errors import ParseError
from ..kernel import Kernel
from ..statespace import StateSpace

__all__ = ["load_kernel", "load_state_space", "save_kernel", "save_state_space"]

_K_UNITS = "N/m | N | N m (translation-translation | -rotation | rotation-rotation)"


def _json(value: Any) -> str:
    def default(o: Any) -> Any:
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, np.generic):
            return o.item()
        return str(o)

    return json.dumps(value, default=default)


def _names(names: tuple[str, ...], n: int) -> list[str]:
    return list(names) if len(names) == n else [str(k) for k in range(n)]


def _open(path: str | PathLike[str], kind: str) -> xr.Dataset:
    p = Path(path)
    if not p.is_file():
        raise ParseError("no such file", file=p)
    try:
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise ParseError(f"cannot read NetCDF ({exc})", file=p) from None
    if ds.attrs.get("fost_object") != kind:
        raise ParseError(
            f"not a fost {kind} file (fost_object = {ds.attrs.get('fost_object')!r})",
            file=p,
            field="fost_object",
        )
    return ds


def save_kernel(kernel: Kernel, path: str | PathLike[str]) -> Path:
    """Write ``kernel`` to a NetCDF4 file (module docs); return the path."""
    n = kernel.n_dof
    names = _names(kernel.dof_names, n)
    io_, rd = "influenced_dof", "radiating_dof"
    data: dict[str, Any] = {
        "kernel": (
            ("time", io_, rd),
            kernel.values,
            {"units": _K_UNITS, "long_name": "retardation kernel K(t)"},
        ),
        "error": ((io_, rd), kernel.error, {"units": _K_UNITS}),
        "tail": ((io_, rd), kernel.tail, {"units": _K_UNITS}),
        "tail_exponent": ((io_, rd), kernel.tail_exponent, {"units": "1"}),
        "active": ((io_, rd), kernel.active.astype(np.int8), {"units": "1"}),
    }
    if kernel.added_mass_inf is not None:
        data["added_mass_inf"] = ((io_, rd), kernel.added_mass_inf, {"units": "kg | kg m | kg m^2"})
    ds = xr.Dataset(
        data, coords={"time": ("time", kernel.t, {"units": "s"}), io_: names, rd: names}
    )
    ds.attrs = {
        "fost_object": "Kernel",
        "settings": _json(kernel.settings),
        "attrs": _json(kernel.attrs),
        "dof_names": _json(list(kernel.dof_names)),
        "rotations": "rad",
    }
    p = Path(path)
    ds.to_netcdf(p, engine="h5netcdf")
    return p


def load_kernel(path: str | PathLike[str]) -> Kernel:
    """Read a file written by :func:`save_kernel` (:meth:`fost.Kernel.to_netcdf`)."""
    ds = _open(path, "Kernel")
    return Kernel(
        t=np.asarray(ds["time"].values, dtype=float),
        values=np.asarray(ds["kernel"].values, dtype=float),
        settings=json.loads(ds.attrs["settings"]),
        error=np.asarray(ds["error"].values, dtype=float),
        tail=np.asarray(ds["tail"].values, dtype=float),
        tail_exponent=np.asarray(ds["tail_exponent"].values, dtype=float),
        active=np.asarray(ds["active"].values).astype(bool),
        added_mass_inf=(
            np.asarray(ds["added_mass_inf"].values, dtype=float) if "added_mass_inf" in ds else None
        ),
        dof_names=tuple(json.loads(ds.attrs["dof_names"])),
        attrs=json.loads(ds.attrs["attrs"]),
    )


def save_state_space(
    ss: StateSpace, path: str | PathLike[str], time: np.ndarray | None = None
) -> Path:
    """Write ``ss`` (its modes, exactly, and its impulse response on ``time``); return path.

    ``time`` defaults to 0 ... 60 s in 0.1 s steps.
    """
    n = ss.n_dof
    names = _names(ss.dof_names, n)
    t = np.linspace(0.0, 60.0, 601) if time is None else np.asarray(time, dtype=float)
    io_, rd = "influenced_dof", "radiating_dof"
    ds = xr.Dataset(
        {
            "impulse_response": (
                ("time", io_, rd),
                ss.impulse(t),
                {"units": _K_UNITS, "long_name": "K_fit(t) = C exp(A t) B"},
            ),
            "mode_pair": (
                ("mode", "pair_index"),
                ss.mode_pair.astype(np.int64),
                {"units": "1", "long_name": "(i, j) of each mode"},
            ),
            "mode_params": (
                ("mode", "mode_param"),
                ss.mode_params,
                {
                    "units": "1/s | 1/s | K units | K units",
                    "long_name": "[Re s, Im s, p, q]: p e^{st} or "
                    "e^{Re s t}(p cos + q sin)(Im s t)",
                },
            ),
            "stats": (("pair", "stat"), ss.stats, {"units": "1"}),
            "fitted_pairs": (
                ("pair", "pair_index"),
                ss.fitted_pairs.astype(np.int64),
                {"units": "1"},
            ),
            "dropped": (
                ("dropped_pair", "pair_index"),
                np.asarray(ss.dropped, dtype=np.int64).reshape(-1, 2),
                {"units": "1"},
            ),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
            io_: names,
            rd: names,
            "mode_param": list(_core.MODE_PARAMS),
            "stat": list(_core.PAIR_STATS),
        },
    )
    ds.attrs = {
        "fost_object": "StateSpace",
        "n_dof": n,
        "settings": _json(ss.settings),
        "dof_names": _json(list(ss.dof_names)),
        "rotations": "rad",
    }
    p = Path(path)
    ds.to_netcdf(p, engine="h5netcdf")
    return p


def load_state_space(path: str | PathLike[str]) -> StateSpace:
    """Read a file written by :func:`save_state_space` (:meth:`fost.StateSpace.to_netcdf`)."""
    ds = _open(path, "StateSpace")
    return StateSpace(
        n_dof=int(ds.attrs["n_dof"]),
        mode_pair=np.asarray(ds["mode_pair"].values, dtype=np.int64).reshape(-1, 2),
        mode_params=np.asarray(ds["mode_params"].values, dtype=float).reshape(-1, 4),
        stats=np.asarray(ds["stats"].values, dtype=float).reshape(-1, len(_core.PAIR_STATS)),
        fitted_pairs=np.asarray(ds["fitted_pairs"].values, dtype=np.int64).reshape(-1, 2),
        dropped=np.asarray(ds["dropped"].values, dtype=np.int64).reshape(-1, 2),
        settings=json.loads(ds.attrs["settings"]),
        dof_names=tuple(json.loads(ds.attrs["dof_names"])),
    )


register("Kernel.to_netcdf", save_kernel)
register("Kernel.from_netcdf", load_kernel)
register("StateSpace.to_netcdf", save_state_space)
register("StateSpace.from_netcdf", load_state_space)
