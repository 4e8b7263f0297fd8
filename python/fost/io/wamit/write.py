"""Writing :class:`~fost.HydroData` as WAMIT numeric files (``.1``, ``.3``, ``.hst``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...hydro import HydroData
from .numeric import PathArg, _nrot

__all__ = ["write_wamit"]


def _fmt(v: float) -> str:
    return f"{v:14.6E}"


def write_wamit(hd: HydroData, prefix: PathArg, *, ulen: float = 1.0) -> Path:
    """Write ``<prefix>.1``, ``.3`` and ``.hst`` in WAMIT's numeric format; return the prefix.

    ``.3`` is written when ``hd`` has excitation, ``.hst`` when it has hydrostatics; periods in
    the first column (IPEROUT = 1) and one NUMHDR header line.

    Values are nondimensionalised as the WAMIT manual defines (see module docstring) with
    ``hd.rho``, ``hd.g`` and ``ulen``, printed as ``E14.6`` like WAMIT itself, so that
    ``read_wamit(prefix, rho=hd.rho, g=hd.g, ulen=ulen, depth=hd.depth)`` reproduces ``hd`` to
    7 significant digits. WAMIT-reading tools (OpenFAST HydroDyn, BEMIO, BEMRosetta, Capytaine)
    read these files.
    """
    p = Path(prefix)
    n = hd.n_dof
    k = np.array([[3 + _nrot(i + 1) + _nrot(j + 1) for j in range(n)] for i in range(n)])
    ascale = hd.rho * ulen**k
    header = f" WAMIT Numeric Output -- written by fost from {hd.attrs.get('source', 'memory')}"
    rows = [header[:80]]
    for label, mat in ((-1.0, hd.added_mass_zero), (0.0, hd.added_mass_inf)):
        if mat is not None:
            abar = mat / ascale
            rows += [
                f"{_fmt(label)}{i + 1:6d}{j + 1:6d}{_fmt(abar[i, j])}"
                for i in range(n)
                for j in range(n)
            ]
    order = range(hd.n_omega)  # descending period, as WAMIT lists a PER list in input order
    for m in order:
        w = hd.omega[m]
        per = 2 * np.pi / w
        abar = hd.added_mass[m] / ascale
        bbar = hd.damping[m] / (ascale * w)
        rows += [
            f"{_fmt(per)}{i + 1:6d}{j + 1:6d}{_fmt(abar[i, j])}{_fmt(bbar[i, j])}"
            for i in range(n)
            for j in range(n)
        ]
    Path(str(p) + ".1").write_text("\n".join(rows) + "\n")
    if hd.excitation is not None and hd.headings is not None:
        mvec = np.array([2 + _nrot(i + 1) for i in range(n)])
        xs = hd.rho * hd.g * ulen**mvec
        rows = [header[:80]]
        for m in order:
            per = 2 * np.pi / hd.omega[m]
            for h, beta in enumerate(np.rad2deg(hd.headings)):
                for i in range(n):
                    x = hd.excitation[m, h, i] / xs[i]
                    rows.append(
                        f"{_fmt(per)}{_fmt(beta)}{i + 1:6d}{_fmt(abs(x))}"
                        f"{_fmt(np.degrees(np.angle(x)))}{_fmt(x.real)}{_fmt(x.imag)}"
                    )
        Path(str(p) + ".3").write_text("\n".join(rows) + "\n")
    if hd.hydrostatics is not None:
        cm = np.array([[2 + _nrot(i + 1) + _nrot(j + 1) for j in range(n)] for i in range(n)])
        cbar = hd.hydrostatics / (hd.rho * hd.g * ulen**cm)
        rows = [header[:80]] + [
            f"{i + 1:6d}{j + 1:6d}{_fmt(cbar[i, j])}" for i in range(n) for j in range(n)
        ]
        Path(str(p) + ".hst").write_text("\n".join(rows) + "\n")
    return p
