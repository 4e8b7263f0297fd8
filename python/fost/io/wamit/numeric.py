"""WAMIT's numeric files ``.1 .2 .3 .4 .hst .mmx``.

Their rows, and their non-dimensional tables assembled into dimensional arrays (the scalings
in :mod:`fost.io.wamit`).

The numeric files have one row per (period, index) with the period in the first column
(IPEROUT = 1, the default; 2 = radian frequency, 3/4 = infinite/finite-depth wavenumber);
``PER = -1`` denotes the zero-frequency (infinite-period) limit and ``PER = 0`` the
infinite-frequency limit.
"""

from __future__ import annotations

import math
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...errors import InputError, ParseError
from .._checks import guard_size, mode_count
from .._text import is_number, numbers, read_lines

NUMERIC_SUFFIXES = (".1", ".2", ".3", ".4", ".hst", ".mmx")
SECOND_ORDER_SUFFIXES = (".7", ".8", ".9", ".12d", ".12s")  # read by .second_order

PathArg = str | PathLike[str]
Row = tuple[int, list[float]]  # (line number, numbers)


def _nrot(i: int) -> int:
    """1 for a rotational mode (1-based index; modes 4-6 of each body), else 0."""
    return 1 if (i - 1) % 6 >= 3 else 0


def _names(n: int) -> dict[str, Any]:
    """HydroData naming keywords for n modes (generalised modes get ``mode<k>`` names)."""
    if n % 6 == 0:
        return {}
    return {"body_names": ("body0",), "dof_names": tuple(f"mode{i + 1}" for i in range(n))}


def _omega_of(value: float, iperout: int, g: float, depth: float) -> float:
    """Radian frequency of a numeric file's first column (WAMIT manual: IPERIN/IPEROUT)."""
    if value < 0:
        return 0.0
    if value == 0:
        return math.inf
    if iperout == 1:  # period (s)
        return 2 * math.pi / value
    if iperout == 2:  # radian frequency (rad/s)
        return value
    if iperout == 3:  # infinite-depth wavenumber K = w^2 / g (ULEN = 1 m assumed)
        return math.sqrt(value * g)
    if iperout == 4:  # finite-depth wavenumber k, dispersion w^2 = g k tanh(k h)
        return math.sqrt(g * value * (math.tanh(value * depth) if math.isfinite(depth) else 1.0))
    raise InputError(f"iperout: must be 1, 2, 3 or 4, got {iperout}")


# -------------------------------------------------------------------------- numeric files
def _rows(path: Path, fld: str, counts: tuple[int, ...]) -> list[Row]:
    """Numeric rows of a WAMIT file (optional NUMHDR header skipped), column count checked."""
    lines = read_lines(path)
    rows: list[Row] = []
    for lineno, text in enumerate(lines, 1):
        if not text.strip():
            continue
        if lineno == 1 and not is_number(text.split()[0]):
            if "WAMIT" not in text.upper():
                raise ParseError(
                    "not a WAMIT numeric file (unexpected first line)", file=path, line=1, field=fld
                )
            continue
        vals = numbers(text, path, lineno, fld)
        if len(vals) not in counts:
            raise ParseError(
                f"expected {' or '.join(map(str, counts))} numbers, found {len(vals)} "
                f"(truncated or not a {path.suffix} file?)",
                file=path,
                line=lineno,
                field=fld,
            )
        rows.append((lineno, vals))
    if not rows:
        raise ParseError(
            "no data rows (empty or truncated file)", file=path, line=max(len(lines), 1), field=fld
        )
    return rows


def _groups(rows: list[Row], path: Path, fld: str) -> list[tuple[float, int, list[Row]]]:
    """Consecutive rows sharing the first column; duplicates and non-monotonic order raise."""
    out: list[tuple[float, int, list[Row]]] = []
    seen: dict[float, int] = {}
    for lineno, vals in rows:
        key = vals[0]
        if key < 0 and key != -1:
            raise ParseError(
                f"negative first column {key:g}: WAMIT writes -1 for the "
                "zero-frequency (infinite-period) limit and positive values "
                "otherwise",
                file=path,
                line=lineno,
                field="period",
            )
        if not out or key != out[-1][0]:
            if key in seen:
                raise ParseError(
                    f"duplicate frequency: {key:g} already listed at line {seen[key]}",
                    file=path,
                    line=lineno,
                    field=fld,
                )
            seen[key] = lineno
            out.append((key, lineno, []))
        out[-1][2].append((lineno, vals))
    regular = [(k, ln) for k, ln, _ in out if k > 0]
    if len(regular) > 2:
        sign = np.sign(regular[1][0] - regular[0][0])
        for (k0, _), (k1, ln1) in zip(regular, regular[1:], strict=False):
            if np.sign(k1 - k0) != sign:
                raise ParseError(
                    f"unsorted frequencies: {k1:g} after {k0:g} breaks the "
                    "monotonic order of the file",
                    file=path,
                    line=ln1,
                    field=fld,
                )
    return out


def _index(value: float, path: Path, line: int, fld: str) -> int:
    if value != int(value) or value < 1:
        raise ParseError(
            f"mode index {value:g} is not a positive integer", file=path, line=line, field=fld
        )
    return int(value)


def _check_pairs(
    blocks: list[tuple[float, int, set[Any]]], path: Path, fld: str, what: str
) -> set[Any]:
    """Every block must list the same index set (WAMIT omits an entry at all or none)."""
    union: set[Any] = set().union(*(s for _, _, s in blocks)) if blocks else set()
    for key, line, s in blocks:
        missing = sorted(union - s)
        if missing:
            raise ParseError(
                f"missing {what} {missing[0]} at {key:g} (first column) "
                f"(listed at other frequencies; truncated file?)",
                file=path,
                line=line,
                field=fld,
            )
    return union


def _read_1(path: Path, iperout: int, g: float, depth: float) -> dict[str, Any]:
    """Nondimensional A, B from a ``.1`` file; returns arrays keyed by omega."""
    fld = "added_mass"
    groups = _groups(_rows(path, fld, (4, 5)), path, fld)
    n = 0
    data: list[tuple[float, int, dict[tuple[int, int], tuple[float, float]]]] = []
    for key, line0, rows in groups:
        w = _omega_of(key, iperout, g, depth)
        special = w == 0 or math.isinf(w)
        entries: dict[tuple[int, int], tuple[float, float]] = {}
        for ln, v in rows:
            i, j = _index(v[1], path, ln, fld), _index(v[2], path, ln, fld)
            if not special and len(v) != 5:
                raise ParseError("damping column missing", file=path, line=ln, field="damping")
            mode_count({i, j}, path, fld, line=ln)
            if (i, j) in entries:
                raise ParseError(
                    f"DOF pair ({i},{j}) listed twice at {key:g}", file=path, line=ln, field=fld
                )
            entries[(i, j)] = (v[3], v[4] if len(v) == 5 else 0.0)
        data.append((w, line0, entries))
    union = _check_pairs(
        [
            (key, ln, set(e))
            for (key, *_), (w, ln, e) in zip(groups, data, strict=True)
            if 0 < w < math.inf
        ],
        path,
        fld,
        "DOF pair",
    )
    # the zero- and infinite-frequency rows list the same pairs as every other period
    for (key, *_), (w, ln, e) in zip(groups, data, strict=True):
        if (w == 0 or math.isinf(w)) and union and set(e) != union:
            odd = sorted(union ^ set(e))[0]
            raise ParseError(
                f"the {'zero' if w == 0 else 'infinite'}-frequency rows "
                f"(first column {key:g}) {'lack' if odd in union else 'add'} DOF "
                f"pair {odd} that the other periods list (truncated file?)",
                file=path,
                line=ln,
                field=fld,
            )
    pairs = union or set().union(*(set(e) for _, _, e in data))
    n = mode_count(
        {k for ij in pairs for k in ij}, path, fld, diagonal={i for i, j in pairs if i == j}
    )
    guard_size((len(data), n, n), 16, path, fld, "added mass and damping")
    return {"n": n, "data": data}


def _read_3(
    path: Path, iperout: int, g: float, depth: float, fld: str
) -> tuple[list[float], list[float], dict[float, dict[Any, complex]], int]:
    """Nondimensional complex values of a ``.2/.3/.4`` file: per omega, {(beta, i): X}."""
    groups = _groups(_rows(path, fld, (7,)), path, fld)
    betas: list[float] = []
    n = 0
    omegas: list[float] = []
    per: dict[float, dict[Any, complex]] = {}
    blocks = []
    for key, line0, rows in groups:
        w = _omega_of(key, iperout, g, depth)
        if w == 0 or math.isinf(w):
            continue
        entries: dict[tuple[float, int], complex] = {}
        for ln, v in rows:
            i = _index(v[2], path, ln, fld)
            if (v[1], i) in entries:
                raise ParseError(
                    f"mode {i} at heading {v[1]:g} deg listed twice", file=path, line=ln, field=fld
                )
            if v[1] not in betas:
                betas.append(v[1])
            entries[(v[1], i)] = complex(v[5], v[6])
            n = max(n, mode_count({i}, path, fld, line=ln))
        omegas.append(w)
        per[w] = entries
        blocks.append((key, line0, set(entries)))
    _check_pairs(blocks, path, fld, "(heading deg, mode)")
    return omegas, betas, per, n


def _read_hst(path: Path) -> tuple[dict[tuple[int, int], float], int]:
    fld = "hydrostatics"
    out: dict[tuple[int, int], float] = {}
    n = 0
    for ln, v in _rows(path, fld, (3,)):
        i, j = _index(v[0], path, ln, fld), _index(v[1], path, ln, fld)
        if (i, j) in out:
            raise ParseError(f"pair ({i},{j}) listed twice", file=path, line=ln, field=fld)
        out[(i, j)] = v[2]
        n = max(n, mode_count({i, j}, path, fld, line=ln))
    return out, n


def _read_mmx(path: Path) -> tuple[dict[tuple[int, int], float], dict[tuple[int, int], int]]:
    """Mass matrix of a ``.mmx`` file.

    Rows ``I J mass damping stiffness`` follow each "External force matrices:" line and its
    column header (WAMIT manual, .mmx output). The mass is nondimensionalised like the added
    mass (``rho L^k``), as WAMIT writes it.
    """
    fld = "mass"
    lines = read_lines(path)
    out: dict[tuple[int, int], float] = {}
    where: dict[tuple[int, int], int] = {}
    inside = False
    for ln, text in enumerate(lines, 1):
        if "External force matrices" in text:
            inside = True
            continue
        tok = text.split()
        if not inside or len(tok) != 5 or not (tok[0].isdigit() and tok[1].isdigit()):
            continue
        v = numbers(text, path, ln, fld)
        i, j = int(v[0]), int(v[1])
        mode_count({i, j}, path, fld, line=ln)
        if i < 1 or j < 1 or (i, j) in out:
            raise ParseError(
                f"pair ({i},{j}) {'listed twice' if (i, j) in out else 'invalid'}",
                file=path,
                line=ln,
                field=fld,
            )
        out[(i, j)] = v[2]
        where[(i - 1, j - 1)] = ln
    if not out:
        raise ParseError(
            "no 'External force matrices' rows 'I J mass damping stiffness'",
            file=path,
            line=len(lines),
            field=fld,
        )
    return out, where


# ------------------------------------------------------------------------------ assembly
def _assemble_radiation(
    data: list[tuple[float, int, dict[tuple[int, int], tuple[float, float]]]],
    n: int,
    rho: float,
    ulen: float,
) -> dict[str, Any]:
    k = np.array([[3 + _nrot(i + 1) + _nrot(j + 1) for j in range(n)] for i in range(n)])
    scale = rho * ulen**k
    regular = sorted((w, e) for w, _, e in data if 0 < w < math.inf)
    omega = np.array([w for w, _ in regular])
    a = np.zeros((omega.size, n, n))
    b = np.zeros((omega.size, n, n))
    for m, (_, e) in enumerate(regular):
        for (i, j), (abar, bbar) in e.items():
            a[m, i - 1, j - 1] = abar
            b[m, i - 1, j - 1] = bbar
    out: dict[str, Any] = {
        "omega": omega,
        "added_mass": a * scale,
        "damping": b * scale * omega[:, None, None],
    }
    for w, _, e in data:
        if w == 0 or math.isinf(w):
            mat = np.zeros((n, n))
            for (i, j), (abar, _) in e.items():
                mat[i - 1, j - 1] = abar
            out["added_mass_zero" if w == 0 else "added_mass_inf"] = mat * scale
    return out


def _assemble_complex(
    omega: NDArray[np.float64],
    betas: list[float],
    per: dict[float, dict[Any, complex]],
    n: int,
    path: Path | str,
    fld: str,
) -> NDArray[np.complex128]:
    x = np.zeros((omega.size, len(betas), n), complex)
    keys = np.array(sorted(per))
    used = set()
    for m, w in enumerate(omega):
        # the files print periods with 6 or 7 digits: match within 1e-5 relative
        k = int(np.argmin(np.abs(keys - w))) if keys.size else -1
        if k < 0 or abs(keys[k] - w) > 1e-5 * w:
            raise ParseError(
                f"no {fld} at {w:.6g} rad/s, which the added mass lists", file=path, field=fld
            )
        used.add(k)
        for (beta, i), val in per[float(keys[k])].items():
            if i > n:
                raise ParseError(
                    f"mode {i} beyond the {n} modes of the added mass", file=path, field=fld
                )
            x[m, betas.index(beta), i - 1] = val
    if len(used) != keys.size:
        extra = [keys[k] for k in range(keys.size) if k not in used]
        raise ParseError(
            f"{fld} at {extra[0]:.6g} rad/s, which the added mass lacks", file=path, field=fld
        )
    return x


def _matrix(
    entries: dict[tuple[int, int], float], n: int, path: Path | str, fld: str
) -> NDArray[np.float64]:
    c = np.zeros((n, n))
    for (i, j), val in entries.items():
        if i > n or j > n:
            raise ParseError(f"pair ({i},{j}) beyond the {n} modes", file=path, field=fld)
        c[i - 1, j - 1] = val
    return c
