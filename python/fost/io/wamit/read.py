"""Reading a WAMIT (or HydroD-via-WAMIT) run.

The numeric files are preferred; the ``.out`` listing gives the run's constants, and its tables
where no numeric file is beside it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...constants import RHO_SEAWATER, WAMIT_G
from ...errors import InputError, ParseError
from ...hydro import HydroData
from .._checks import complete_square, mode_count
from .._text import check_mass, numbers, read_lines
from .listing import _read_out
from .numeric import (
    NUMERIC_SUFFIXES,
    SECOND_ORDER_SUFFIXES,
    PathArg,
    _assemble_complex,
    _assemble_radiation,
    _check_pairs,
    _matrix,
    _names,
    _nrot,
    _read_1,
    _read_3,
    _read_hst,
    _read_mmx,
)
from .second_order import read_second_order

__all__ = ["PrintedRAO", "read_wamit", "read_wamit_rao"]


@dataclass(frozen=True)
class PrintedRAO:
    """Motion RAOs that a solver printed, for comparison with :func:`fost.rao`.

    ``rao[k, h, i]`` is the complex motion of DOF ``i`` per unit wave amplitude at ``omega[k]``
    (rad/s) and ``headings[h]`` (rad): m/m and rad/m, fost's phase convention
    ``x(t) = Re[rao a e^{i w t}]``.
    """

    omega: NDArray[np.float64]
    headings: NDArray[np.float64]
    rao: NDArray[np.complex128]
    source: str = ""


def _resolve(path: PathArg) -> tuple[Path | None, Path]:
    """(.out listing or None, common prefix) of the path a user gave."""
    p = Path(path)
    if p.is_file() and p.suffix.lower() in NUMERIC_SUFFIXES + SECOND_ORDER_SUFFIXES:
        prefix = p.with_suffix("")
        out = prefix.with_suffix(".out") if prefix.with_suffix(".out").is_file() else None
        return out, prefix
    if p.is_file():
        return p, p.with_suffix("") if p.suffix.lower() == ".out" else p
    for suffix in (".out", *NUMERIC_SUFFIXES):
        if Path(str(p) + suffix).is_file():
            out = Path(str(p) + ".out")
            return (out if out.is_file() else None), p
    raise ParseError(
        "no WAMIT file at this path or with this prefix "
        f"({', '.join(('.out',) + NUMERIC_SUFFIXES)})",
        file=p,
    )


def _keep_headings(
    x: NDArray[np.complex128] | None,
    heads: NDArray[np.float64] | None,
    keep: Sequence[float],
    prefix: Path,
) -> tuple[NDArray[np.complex128] | None, NDArray[np.float64]]:
    """Return the excitation and headings restricted to ``keep`` (rad), in that order."""
    want = np.atleast_1d(np.asarray(keep, dtype=float))
    if x is None or heads is None:
        return x, want  # no first-order headings: the second-order data is matched to these
    idx = []
    for b in want:
        k = int(np.argmin(np.abs(heads - b)))
        if abs(heads[k] - b) > 1e-6:
            raise InputError(
                f"headings: {b:.6g} rad ({np.rad2deg(b):.6g} deg) is not one of "
                f"the headings of {prefix} "
                f"({[float(f'{d:.6g}') for d in np.rad2deg(heads)]} deg)"
            )
        idx.append(k)
    return x[:, idx], heads[idx]


def _iperout_from_cfg(prefix: Path) -> int | None:
    cfg = Path(str(prefix) + ".cfg")
    if not cfg.is_file():
        return None
    for ln, text in enumerate(read_lines(cfg), 1):
        m = re.match(r"\s*IPEROUT\s*=\s*(\S+)", text, re.IGNORECASE)
        if m:
            return int(numbers(m.group(1), cfg, ln, "IPEROUT")[0])
    return None


def read_wamit(
    path: PathArg,
    *,
    rho: float | None = None,
    g: float | None = None,
    ulen: float | None = None,
    depth: float | None = None,
    iperout: int | None = None,
    headings: Sequence[float] | None = None,
) -> HydroData:
    """Read a WAMIT (or HydroD-via-WAMIT) run into dimensional SI :class:`~fost.HydroData`.

    Parameters
    ----------
    path
        The ``.out`` listing, any numeric file (``.1 .2 .3 .4 .hst .mmx``, or a second-order
        ``.7 .8 .9 .12d .12s``) or their common prefix. Numeric files beside the path are
        preferred to the listing (more digits); the listing supplies g, ULEN, depth, body
        positions and, where printed, rho.
    rho
        Water density (kg/m^3) where the ``.out`` does not print it; default 1025. Giving a
        value that contradicts the printed one raises :class:`~fost.InputError`.
    g, ulen, depth
        Gravity (m/s^2), WAMIT length scale ULEN (m) and depth (m) when there is no ``.out``;
        defaults 9.80665, 1.0 and inf.
    iperout
        Meaning of the numeric files' first column (WAMIT IPEROUT: 1 period, 2 radian
        frequency, 3/4 infinite/finite-depth wavenumber); default from ``<prefix>.cfg``, else 1.
    headings
        Keep only these wave headings (rad) of the first-order data, e.g. ``[0.0]`` to load a
        ``.12d`` computed at heading 0 only beside a ``.3`` with many headings (fost holds
        second-order data at every heading it keeps; second-order data lacking one of them
        is not loaded, with a warning). Each must be one of the file's headings (1e-6 rad).

    Returns
    -------
    HydroData
        Added mass, damping, diffraction (else Haskind) excitation, hydrostatics; A(0) and
        A(inf) where the run has the zero/infinite-period rows. ``attrs['rao']`` is not set:
        printed RAOs are read by :func:`read_wamit_rao`. ``attrs['hydrostatics_weight']``
        (from the ``.out``, ULEN = 1): per body ``[m, x_G, y_G, z_G]``, the weight
        ``m = rho V`` at the centre of gravity (VCG, relative to XBODY) that WAMIT's restoring
        contains, for :func:`fost.gravity_corrected_hydrostatics`.
        Second-order files beside the others (same prefix): mean drift from ``.7``
        (control surface), ``.8`` (momentum), ``.9`` (pressure), per mode in that order of
        preference (``attrs['drift_source']``); QTFs from ``.12d`` (``qtf``) and ``.12s``
        (``qtf_sum``) on ``qtf_omega`` (see :mod:`fost.io.wamit.second_order` and
        ``docs/conventions.md``).

    """
    out_path, prefix = _resolve(path)
    o = _read_out(out_path) if out_path is not None else None
    if o is not None and o.rho is not None:
        if rho is not None and abs(rho - o.rho) > 1e-9 * o.rho:
            raise InputError(f"rho: {rho} contradicts the {o.rho} printed in {out_path}")
        rho_v = o.rho
        rho_src = "printed in the .out"
    else:
        rho_v = RHO_SEAWATER if rho is None else float(rho)
        rho_src = "argument" if rho is not None else "default (not in WAMIT output)"
    g_v = o.g if o is not None and o.g is not None else (WAMIT_G if g is None else float(g))
    ulen_v = (
        o.ulen if o is not None and o.ulen is not None else (1.0 if ulen is None else float(ulen))
    )
    depth_v = (
        o.depth
        if o is not None and o.depth is not None
        else (math.inf if depth is None else float(depth))
    )
    ipo = iperout if iperout is not None else (_iperout_from_cfg(prefix) or 1)
    for name, val in (("rho", rho_v), ("g", g_v), ("ulen", ulen_v), ("depth", depth_v)):
        if not val > 0:
            raise InputError(f"{name}: must be > 0, got {val}")

    files = {s: Path(str(prefix) + s) for s in NUMERIC_SUFFIXES}
    have = {s: f.is_file() for s, f in files.items()}
    attrs: dict[str, Any] = {"source": str(Path(path)), "code": "WAMIT", "rho_source": rho_src}
    if o is not None and o.version:
        attrs["version"] = o.version

    if have[".1"]:
        r1 = _read_1(files[".1"], ipo, g_v, depth_v)
        n = r1["n"]
        rad = _assemble_radiation(r1["data"], n, rho_v, ulen_v)
        rad_file: Path | str = files[".1"]
    elif o is not None and o.radiation:
        data = [(w, o.lines.get(w, 0) if o.lines else 0, e) for w, e in o.radiation.items()]
        assert out_path is not None
        reg = [(w, ln, set(e)) for w, ln, e in data if 0 < w < math.inf]
        _check_pairs(reg, out_path, "added_mass", "DOF pair")
        pairs = set().union(*(set(e) for _, _, e in data))
        n = mode_count(
            {k for ij in pairs for k in ij},
            out_path,
            "added_mass",
            diagonal={i for i, j in pairs if i == j},
        )
        rad = _assemble_radiation(data, n, rho_v, ulen_v)
        rad_file = out_path
    else:
        raise ParseError(
            "no added mass: neither a .1 file nor ADDED-MASS tables in the .out",
            file=out_path or files[".1"],
            field="added_mass",
        )
    if n % 6 and ulen_v != 1.0:
        # generalised modes (beyond 6 per body) have user-defined units: no ULEN scaling known
        raise ParseError(
            f"{n} modes (generalised modes) with ULEN = {ulen_v}: their "
            "dimensional scaling is not defined here",
            file=rad_file,
            field="ULEN",
        )
    omega = rad["omega"]
    if omega.size == 0:
        raise ParseError(
            "no finite, non-zero frequency in the radiation data", file=rad_file, field="omega"
        )

    mvec = np.array([2 + _nrot(i + 1) for i in range(n)])
    xscale = rho_v * g_v * ulen_v**mvec
    excitation = heads = None
    for suffix in (".3", ".2"):
        if have[suffix]:
            ws, betas, per, _ = _read_3(files[suffix], ipo, g_v, depth_v, "excitation")
            x = _assemble_complex(omega, betas, per, n, files[suffix], "excitation")
            excitation, heads = x * xscale, np.deg2rad(betas)
            attrs["excitation_source"] = files[suffix].name
            break
    else:
        if o is not None and (o.exciting or o.haskind):
            per = o.exciting or o.haskind or {}
            betas = sorted({b for e in per.values() for b, _ in e})
            assert out_path is not None
            x = _assemble_complex(omega, betas, per, n, out_path, "excitation")
            excitation, heads = x * xscale, np.deg2rad(betas)
            attrs["excitation_source"] = (
                "out (" + ("diffraction" if o.exciting else "Haskind") + ")"
            )

    if headings is not None:
        excitation, heads = _keep_headings(excitation, heads, headings, prefix)
    hydrostatics = None
    cm = np.array([[2 + _nrot(i + 1) + _nrot(j + 1) for j in range(n)] for i in range(n)])
    if have[".hst"]:
        hst, _ = _read_hst(files[".hst"])
        complete_square(hst, n, files[".hst"], "hydrostatics")
        hydrostatics = _matrix(hst, n, files[".hst"], "hydrostatics") * rho_v * g_v * ulen_v**cm
    elif o is not None and o.hst:
        assert out_path is not None
        hydrostatics = _matrix(o.hst, n, out_path, "hydrostatics") * rho_v * g_v * ulen_v**cm
    mass = None
    if have[".mmx"]:
        mm, where = _read_mmx(files[".mmx"])
        km = np.array([[3 + _nrot(i + 1) + _nrot(j + 1) for j in range(n)] for i in range(n)])
        mass = _matrix(mm, n, files[".mmx"], "mass") * rho_v * ulen_v**km
        check_mass(mass, where, files[".mmx"])

    second, second_attrs = read_second_order(
        prefix,
        n=n,
        omega=omega,
        headings=heads,
        rho=rho_v,
        g=g_v,
        ulen=ulen_v,
        depth=depth_v,
        iperout=ipo,
    )
    attrs.update(second_attrs)
    ref = None
    names = _names(n)
    if o is not None and o.bodies and len(o.bodies) * 6 == n:
        ref = np.array(o.bodies)
        if (
            hydrostatics is not None
            and ulen_v == 1.0
            and o.volumes
            and o.cogs
            and len(o.volumes) == len(o.cogs) == len(o.bodies)
        ):
            # WAMIT's restoring holds the weight m = rho V at the printed G (body axes, i.e.
            # relative to XBODY; WAMIT User Manual v7, sec. 3.1): rows (m, x_G, y_G, z_G), for
            # fost.gravity_corrected_hydrostatics. Only with ULEN = 1, where the listing's
            # lengths and volumes are metres and m^3 whichever way WAMIT scales them.
            attrs["hydrostatics_weight"] = [
                [rho_v * vol, *cog] for vol, cog in zip(o.volumes, o.cogs, strict=True)
            ]
        if o.gdf and len(o.gdf) == len(o.bodies) and len(set(o.gdf)) == len(o.gdf):
            names = {"body_names": tuple(o.gdf)}
    try:
        return HydroData(
            **rad,
            excitation=excitation,
            hydrostatics=hydrostatics,
            mass=mass,
            rho=rho_v,
            g=g_v,
            depth=depth_v,
            reference_points=ref,
            attrs=attrs,
            **names,
            **{"headings": heads, **second},
        )
    except InputError as exc:
        raise ParseError(str(exc), file=rad_file) from None


def read_wamit_rao(
    path: PathArg, *, ulen: float | None = None, iperout: int | None = None
) -> PrintedRAO:
    """Motion RAOs that WAMIT printed: the ``.4`` file, else the ``.out`` RAO tables.

    Rotations are returned in rad/m (``xi = Xibar / ULEN`` for rotations, WAMIT manual, chapter 4).
    """
    out_path, prefix = _resolve(path)
    o = _read_out(out_path) if out_path is not None else None
    L = o.ulen if o is not None and o.ulen else (1.0 if ulen is None else ulen)
    g_v = o.g if o is not None and o.g else WAMIT_G
    depth_v = o.depth if o is not None and o.depth is not None else math.inf
    f4 = Path(str(prefix) + ".4")
    if f4.is_file():
        ipo = iperout if iperout is not None else (_iperout_from_cfg(prefix) or 1)
        ws, betas, per, n = _read_3(f4, ipo, g_v, depth_v, "rao")
        src: Path = f4
    elif o is not None and o.rao:
        per = o.rao
        ws = list(per)
        betas = sorted({b for e in per.values() for b, _ in e})
        n = max(i for e in per.values() for _, i in e)
        assert out_path is not None
        src = out_path
    else:
        raise ParseError(
            "no RAOs: no .4 file and no RESPONSE AMPLITUDE OPERATORS in the .out",
            file=f4,
            field="rao",
        )
    omega = np.array(sorted(ws))
    x = _assemble_complex(omega, betas, per, n, src, "rao")
    x = x / np.array([L ** _nrot(i + 1) for i in range(n)])
    return PrintedRAO(omega=omega, headings=np.deg2rad(betas), rao=x, source=str(src))
