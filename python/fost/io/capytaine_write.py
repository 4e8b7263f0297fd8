"""Writing :class:`~fost.HydroData` as an xarray dataset and a NetCDF file in Capytaine's layout.

The layout (dimension, variable and coordinate names, CF units, Capytaine's phase convention)
is described at :meth:`fost.HydroData.to_xarray`; :func:`fost.read_capytaine` inverts it
exactly. On import this module registers the writer and the reader as ``HydroData``'s
``to_xarray`` / ``to_netcdf`` / ``from_xarray`` / ``from_netcdf`` (:mod:`fost._exchange`:
``fost.hydro`` imports no file format).
"""

from __future__ import annotations

import json
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .._core import __version__
from .._exchange import register
from ..hydro import HydroData
from .capytaine import CAPYTAINE_CONVENTION, cf_units, read_capytaine

__all__ = ["to_dataset", "write_netcdf"]


def to_dataset(hd: HydroData) -> xr.Dataset:
    """Return ``hd`` as a dataset in Capytaine's layout (:meth:`fost.HydroData.to_xarray`)."""
    io_, rd = "influenced_dof", "radiating_dof"
    coords: dict[str, Any] = {
        "omega": hd.omega,
        io_: list(hd.dof_names),
        rd: list(hd.dof_names),
        "period": ("omega", 2 * np.pi / hd.omega),
        "freq": ("omega", hd.omega / (2 * np.pi)),
        "body": list(hd.body_names),
        "xyz": ["x", "y", "z"],
        "rho": hd.rho,
        "g": hd.g,
        "water_depth": hd.depth,
        "forward_speed": 0.0,
    }
    data: dict[str, Any] = {
        "added_mass": (("omega", io_, rd), hd.added_mass),
        "radiation_damping": (("omega", io_, rd), hd.damping),
        "reference_point": (("body", "xyz"), hd.reference_points),
    }
    if hd.excitation is not None:
        coords["wave_direction"] = hd.headings
        data["excitation_force"] = (("omega", "wave_direction", io_), hd.excitation)
    elif hd.headings is not None:
        coords["wave_direction"] = hd.headings
    if hd.drift is not None:
        data["mean_drift_force"] = (("omega", "wave_direction", io_), hd.drift)
    if hd.qtf_omega is not None:
        coords["omega_i"] = hd.qtf_omega
        coords["omega_j"] = hd.qtf_omega
        for name, q in (("qtf", hd.qtf), ("qtf_sum", hd.qtf_sum)):
            if q is not None:
                data[name] = (("omega_i", "omega_j", "wave_direction", io_), q)
    if hd.kochin_theta is not None:
        coords["theta"] = hd.kochin_theta
        if hd.kochin_diffraction is not None:
            data["kochin_diffraction"] = (
                ("omega", "wave_direction", "theta"),
                hd.kochin_diffraction,
            )
        if hd.kochin_radiation is not None:
            data["kochin_radiation"] = (("omega", rd, "theta"), hd.kochin_radiation)
    for name, value in (
        ("hydrostatic_stiffness", hd.hydrostatics),
        ("inertia_matrix", hd.mass),
        ("added_mass_inf", hd.added_mass_inf),
        ("added_mass_zero", hd.added_mass_zero),
    ):
        if value is not None:
            data[name] = ((io_, rd), value)
    attrs = dict(hd.attrs)
    attrs["phase_convention"] = CAPYTAINE_CONVENTION
    attrs["written_by"] = f"fost {__version__} HydroData.to_xarray"
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    for var in list(ds.data_vars):
        if np.iscomplexobj(ds[var].values):  # fost exp(+iwt) -> Capytaine exp(-iwt)
            ds[var] = np.conj(ds[var])
    cf_units(ds)
    return ds


def write_netcdf(hd: HydroData, path: str | PathLike[str]) -> Path:
    """Write :func:`to_dataset` of ``hd`` to a NetCDF4 file (:meth:`fost.HydroData.to_netcdf`)."""
    ds = to_dataset(hd)
    for name in list(ds.data_vars):
        if np.iscomplexobj(ds[name].values):
            var = ds[name]
            ds[name] = xr.concat([var.real, var.imag], dim="complex").assign_coords(
                complex=["re", "im"]
            )
    ds.attrs = {
        k: (v if isinstance(v, (str, int, float)) else json.dumps(v, default=str))
        for k, v in ds.attrs.items()
    }
    p = Path(path)
    enc = {
        name: {"fletcher32": True}
        for name in ds.variables
        if ds[name].ndim > 0 and ds[name].dtype.kind in "fiub"
    }
    ds.to_netcdf(p, engine="h5netcdf", encoding=enc)
    return p


register("HydroData.to_xarray", to_dataset)
register("HydroData.to_netcdf", write_netcdf)
register("HydroData.from_xarray", read_capytaine)
register("HydroData.from_netcdf", read_capytaine)
