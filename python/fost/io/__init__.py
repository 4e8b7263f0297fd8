"""Readers and writers of coefficient files (WAMIT/HydroD, Capytaine, AQWA, BEMIO, ...).

Every reader returns a validated :class:`fost.HydroData` in SI units and fost's phase
convention ``Re[X e^{i w t}]``; see ``docs/conventions.md``.
"""

from __future__ import annotations

from . import capytaine_write, radiation_netcdf  # noqa: F401 (register the file methods)
from .aqwa import read_aqwa, read_aqwa_rao
from .bemio import read_bemio, write_bemio
from .capytaine import read_capytaine
from .dispatch import read_any
from .hydrodyn import ExcitationStateSpace, read_hydrodyn_ss, write_hydrodyn_ss
from .nemoh import read_nemoh
from .wadam import read_wadam, read_wadam_rao
from .wamit import PrintedRAO, read_wamit, read_wamit_rao, write_wamit

load = read_any

__all__ = [
    "ExcitationStateSpace",
    "PrintedRAO",
    "load",
    "read_any",
    "read_aqwa",
    "read_aqwa_rao",
    "read_bemio",
    "read_capytaine",
    "read_hydrodyn_ss",
    "read_nemoh",
    "read_wadam",
    "read_wadam_rao",
    "read_wamit",
    "read_wamit_rao",
    "write_bemio",
    "write_hydrodyn_ss",
    "write_wamit",
]
