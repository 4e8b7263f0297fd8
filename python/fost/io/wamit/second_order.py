"""WAMIT second-order output: mean drift (``.7 .8 .9``) and QTFs (``.12d .12s``).

File layouts (as OpenFAST HydroDyn's ``WAMIT2`` module and RAFT read them, and Capytaine's
``export_wamit_8`` writes the ``.8``):

- mean drift ``.7`` (control surface), ``.8`` (momentum conservation, modes 1, 2, 6 of each
  body), ``.9`` (pressure integration): ``PER BETA1 BETA2 I Mod Pha Re Im``;
- QTFs ``.12d`` (difference frequency) and ``.12s`` (sum frequency):
  ``PER_i PER_j BETA_i BETA_j I Mod Pha Re Im``.

The first column(s) follow IPEROUT like the first-order files (period by default). Values are
nondimensional (WAMIT User Manual v7, sec. 3.8 for the mean drift, as Capytaine's
``export_wamit_8`` quotes it; HydroDyn ``WAMIT2.f90`` ``Read_DataFile3D/4D`` and RAFT
``readQTF`` dimensionalise the QTFs the same way):

    F = rho g L^k Fbar,   k = 1 for forces (modes 1-3 of each body), 2 for moments (4-6),

per wave amplitude squared (mean drift) or per product of the two amplitudes (QTFs), with
L = ULEN. Phases are WAMIT's ``Re[. e^{i w t}]``, which is fost's, so values are used as
printed. The normalisation fost holds (``docs/conventions.md``, "Second-order wave loads") is
WAMIT's: the mean drift of a regular wave of amplitude A is ``A^2 D``, and a sea
``eta = Re sum a_i e^{i w_i t}`` gives ``F2 = Re sum_ij a_i conj(a_j) Q-_ij e^{i (w_i - w_j) t}
+ Re sum_ij a_i a_j Q+_ij e^{i (w_i + w_j) t}`` (HydroDyn ``MnDrift_InitCalc``:
``sum |a_m|^2 F-(w_m, w_m)``; ``DiffQTF_InitCalc``: the mean plus
``2 Re sum_{m>n} a_m conj(a_n) F-(w_m, w_n) e^{i (w_m - w_n) t}``, the same double sum).

Only unidirectional data (``BETA1 = BETA2``) in the inertial frame is kept: bidirectional rows
and rows with a negative mode index (WAMIT's body-fixed, moving-frame loads, which HydroDyn also
skips) are counted in ``attrs`` and dropped. A QTF file may list one triangle of period pairs
(WAMIT does, e.g. the RAFT OC3 / OC4 files give PER_i <= PER_j); the other is filled from
``Q-(w_j, w_i) = conj(Q-(w_i, w_j))`` and ``Q+(w_j, w_i) = Q+(w_i, w_j)``; where both are
given they must agree to :data:`fost._second_order.HERMITIAN_RTOL`. The diagonal of Q- is
stored real (WAMIT prints Im = 0 to its last digit there).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._second_order import HERMITIAN_RTOL, pairing_scale
from ...errors import ParseError
from .numeric import _omega_of as omega_of
from .numeric import _rows as rows

__all__ = ["DRIFT_SUFFIXES", "QTF_SUFFIXES", "read_second_order"]

# precedence for the mean drift, per mode: control surface, momentum, pressure
DRIFT_SUFFIXES = (".7", ".8", ".9")
DRIFT_METHOD = {".7": "control surface", ".8": "momentum", ".9": "pressure"}
QTF_SUFFIXES = (".12d", ".12s")


def _k(mode: int) -> int:
    """Length exponent of a second-order force: 1 for forces, 2 for moments (1-based mode)."""
    return 2 if (mode - 1) % 6 >= 3 else 1


@dataclass
class _Table:
    """Unidirectional entries of one second-order file, keyed by (freq..., heading deg, mode)."""

    path: Path
    values: dict[tuple[Any, ...], complex] = field(default_factory=dict)
    lines: dict[tuple[Any, ...], int] = field(default_factory=dict)
    bidirectional: int = 0
    moving_frame: int = 0


def _read(path: Path, nfreq: int, iperout: int, g: float, depth: float) -> _Table:
    """Parse a drift (``nfreq`` = 1) or QTF (``nfreq`` = 2) file into a :class:`_Table`."""
    fld = "qtf" if nfreq == 2 else "drift"
    t = _Table(path)
    for ln, v in rows(path, fld, (7 + nfreq,)):
        periods, b1, b2 = v[:nfreq], v[nfreq], v[nfreq + 1]
        mode = v[nfreq + 2]
        if mode != int(mode) or mode == 0:
            raise ParseError(
                f"mode index {mode:g} is not a non-zero integer", file=path, line=ln, field=fld
            )
        if mode < 0:  # WAMIT: -I is the load in the body-fixed (moving) frame; HydroDyn
            t.moving_frame += 1  # skips these rows too (WAMIT2.f90, Read_DataFile4D)
            continue
        ws = tuple(omega_of(p, iperout, g, depth) for p in periods)
        if any(w == 0 or math.isinf(w) for w in ws):
            continue  # zero / infinite period rows: no second-order load to hold
        if b1 != b2:
            t.bidirectional += 1
            continue
        key = (*ws, b1, int(mode))
        if key in t.values:
            raise ParseError(
                f"mode {int(mode)} at heading {b1:g} deg and these periods "
                f"listed twice (first at line {t.lines[key]})",
                file=path,
                line=ln,
                field=fld,
            )
        t.values[key] = complex(v[-2], v[-1])
        t.lines[key] = ln
    if not t.values:
        raise ParseError(
            "no unidirectional (BETA1 = BETA2) rows at finite, non-zero periods",
            file=path,
            field=fld,
        )
    return t


def _heading_map(
    betas: list[float], first: NDArray[np.float64] | None, path: Path, what: str
) -> list[int] | None:
    """Return the index into ``betas`` of each first-order heading.

    None (with a warning) when some first-order heading has no second-order data.
    """
    if first is None:
        return list(range(len(betas)))
    first_deg = np.rad2deg(first)
    idx = []
    for b in first_deg:
        k = int(np.argmin(np.abs(np.array(betas) - b))) if betas else -1
        if k < 0 or abs(betas[k] - b) > 1e-4:
            missing = [f"{x:g}" for x in first_deg if not any(abs(x - y) <= 1e-4 for y in betas)]
            warnings.warn(
                f"{path}: {what} given at headings {[f'{x:g}' for x in betas]} deg, but the "
                f"first-order data also has {missing} deg; {what} not loaded (fost holds "
                "second-order data at every heading it keeps: read_wamit(..., headings=[...]) "
                "keeps the first-order data at the common headings only)",
                stacklevel=4,
            )
            return None
        idx.append(k)
    return idx


def _drift(
    t: _Table, omega: NDArray[np.float64], n: int, ulen: float, rho: float, g: float
) -> tuple[list[float], dict[int, NDArray[np.float64]]]:
    """Per listed mode (0-based), the dimensional drift (n_omega, n_beta) on ``omega``."""
    path = t.path
    betas = sorted({k[1] for k in t.values})
    modes = sorted({k[2] for k in t.values})
    freqs = np.array(sorted({k[0] for k in t.values}))
    if modes[-1] > n:
        ln = max(ln for k, ln in t.lines.items() if k[2] == modes[-1])
        raise ParseError(
            f"mode {modes[-1]} beyond the {n} modes of the first-order data",
            file=path,
            line=ln,
            field="drift",
        )
    # every frequency of the first-order data must be listed (the same run prints the same
    # periods; 6-7 printed digits: match within 1e-5 relative)
    pick = []
    for w in omega:
        k = int(np.argmin(np.abs(freqs - w)))
        if abs(freqs[k] - w) > 1e-5 * w:
            raise ParseError(
                f"no mean drift at {w:.6g} rad/s (period {2 * np.pi / w:.6g} s), "
                "which the first-order data lists",
                file=path,
                field="drift",
            )
        pick.append(float(freqs[k]))
    out: dict[int, NDArray[np.float64]] = {}
    for m in modes:
        d = np.zeros((omega.size, len(betas)))
        for i, w in enumerate(pick):
            for h, b in enumerate(betas):
                val = t.values.get((w, b, m))
                if val is None:
                    raise ParseError(
                        f"missing mode {m} at period {2 * np.pi / w:.6g} s, "
                        f"heading {b:g} deg (listed at other periods or "
                        "headings: truncated file?)",
                        file=path,
                        field="drift",
                    )
                d[i, h] = val.real  # BETA1 = BETA2: the mean drift is real
        out[m - 1] = d * (rho * g * ulen ** _k(m))
    return betas, out


def _qtf(
    t: _Table,
    n: int,
    ulen: float,
    rho: float,
    g: float,
    conj: bool,
) -> tuple[list[float], NDArray[np.float64], NDArray[np.complex128]]:
    """(headings deg, qtf_omega, Q (n_q, n_q, n_beta, n)) of a QTF table, both triangles."""
    path = t.path
    fld = "qtf" if conj else "qtf_sum"
    betas = sorted({k[2] for k in t.values})
    modes = sorted({k[3] for k in t.values})
    if modes[-1] > n:
        ln = max(ln for k, ln in t.lines.items() if k[3] == modes[-1])
        raise ParseError(
            f"mode {modes[-1]} beyond the {n} modes of the first-order data",
            file=path,
            line=ln,
            field=fld,
        )
    w = np.array(sorted({k[0] for k in t.values} | {k[1] for k in t.values}))
    index = {float(x): i for i, x in enumerate(w)}
    nq = w.size
    q = np.zeros((nq, nq, len(betas), n), complex)
    have = np.zeros((nq, nq, len(betas), n), bool)
    line = np.zeros((nq, nq, len(betas), n), int)
    for (wi, wj, b, m), val in t.values.items():
        a, c, h = index[wi], index[wj], betas.index(b)
        q[a, c, h, m - 1] = val
        have[a, c, h, m - 1] = True
        line[a, c, h, m - 1] = t.lines[(wi, wj, b, m)]
    scale = pairing_scale(q)
    offdiag = ~np.eye(nq, dtype=bool)
    for h, b in enumerate(betas):
        for m in modes:
            sl = (slice(None), slice(None), h, m - 1)
            given = have[sl] | have[sl].T
            if not given.all():
                a, c = (int(x) for x in np.argwhere(~given)[0])
                last = int(line[sl].max())
                raise ParseError(
                    f"missing period pair (PER_i = {2 * np.pi / w[a]:.5g} s, PER_j = "
                    f"{2 * np.pi / w[c]:.5g} s) for mode {m} at heading {b:g} deg: a "
                    f"complete QTF lists all {nq * (nq + 1) // 2} pairs of its {nq} periods "
                    f"(one triangle or both); {int(np.triu(given).sum())} given",
                    file=path,
                    line=last or None,
                    field=fld,
                )
            qm = q[sl]
            mirror = np.conj(qm.T) if conj else qm.T
            both = have[sl] & have[sl].T & offdiag
            tol = HERMITIAN_RTOL * scale[0, 0, h, 0]
            bad = both & (np.abs(qm - mirror) > tol)
            if conj and (np.abs(qm.diagonal().imag) > tol).any():
                a = int(np.argmax(np.abs(qm.diagonal().imag)))
                raise ParseError(
                    f"the diagonal PER_i = PER_j = {2 * np.pi / w[a]:.5g} s of mode {m}, "
                    f"heading {b:g} deg has Im = {qm[a, a].imag:.6g}: the mean drift must be "
                    f"real (to {HERMITIAN_RTOL:g} of the heading's largest value)",
                    file=path,
                    line=int(line[a, a, h, m - 1]) or None,
                    field=fld,
                )
            if bad.any():
                a, c = (int(x) for x in np.argwhere(bad)[0])
                rel = "conj(Q[i, j])" if conj else "Q[i, j]"
                raise ParseError(
                    f"both triangles given but Q[j, i] != {rel} (to {HERMITIAN_RTOL:g} of the "
                    f"largest value) for mode {m}, heading {b:g} deg, PER_i = "
                    f"{2 * np.pi / w[a]:.5g} s, PER_j = {2 * np.pi / w[c]:.5g} s",
                    file=path,
                    line=int(max(line[a, c, h, m - 1], line[c, a, h, m - 1])),
                    field=fld,
                )
            fill = ~have[sl]
            qm[fill] = mirror[fill]
            if conj:
                qm[np.diag_indices(nq)] = qm.diagonal().real
    dim = np.array([rho * g * ulen ** _k(m + 1) for m in range(n)])
    return betas, w, q * dim


def read_second_order(
    prefix: Path,
    *,
    n: int,
    omega: NDArray[np.float64],
    headings: NDArray[np.float64] | None,
    rho: float,
    g: float,
    ulen: float,
    depth: float,
    iperout: int,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read the ``.7 .8 .9 .12d .12s`` files beside ``prefix``.

    Returns HydroData keywords (``drift``, ``qtf``, ``qtf_sum``, ``qtf_omega``, ``headings``)
    and provenance attrs.

    The mean drift of each mode comes from the first file of ``.7`` (control surface),
    ``.8`` (momentum), ``.9`` (pressure) that lists it (``attrs['drift_source']`` records
    which); modes no file lists are zero and named in ``attrs['drift_missing_modes']``.
    Second-order data that lacks a heading of the first-order data is not loaded (warning).
    """
    kw: dict[str, Any] = {}
    attrs: dict[str, Any] = {}
    drift_files = [Path(str(prefix) + s) for s in DRIFT_SUFFIXES]
    qtf_files = [Path(str(prefix) + s) for s in QTF_SUFFIXES]
    drift = None
    source: dict[str, list[int]] = {}
    bidir: dict[str, int] = {}
    moving: dict[str, int] = {}
    for p in drift_files:
        if not p.is_file():
            continue
        t = _read(p, 1, iperout, g, depth)
        betas, per_mode = _drift(t, omega, n, ulen, rho, g)
        hmap = _heading_map(betas, headings, p, "mean drift")
        if hmap is None:
            continue
        if t.bidirectional:
            bidir[p.name] = t.bidirectional
        if t.moving_frame:
            moving[p.name] = t.moving_frame
        if headings is None:
            headings = np.deg2rad(betas)
        if drift is None:
            drift = np.zeros((omega.size, len(hmap), n))
        taken = {m - 1 for ms in source.values() for m in ms}  # 0-based
        new = [m for m in sorted(per_mode) if m not in taken]
        for m in new:
            drift[:, :, m] = per_mode[m][:, hmap]
        if new:
            source[f"{p.name} ({DRIFT_METHOD[p.suffix]})"] = [m + 1 for m in new]
    if drift is not None:
        kw["drift"] = drift
        attrs["drift_source"] = source
        taken = set().union(*source.values())
        missing = [m for m in range(1, n + 1) if m not in taken]
        if missing:
            attrs["drift_missing_modes"] = missing
    for p, name, conj in ((qtf_files[0], "qtf", True), (qtf_files[1], "qtf_sum", False)):
        if not p.is_file():
            continue
        t = _read(p, 2, iperout, g, depth)
        betas, w, q = _qtf(t, n, ulen, rho, g, conj)
        what = "difference-frequency QTF" if conj else "sum-frequency QTF"
        hmap = _heading_map(betas, headings, p, what)
        if hmap is None:
            continue
        if "qtf_omega" in kw and not np.array_equal(kw["qtf_omega"], w):
            raise ParseError(
                f"the .12s frequencies differ from the .12d's ({w.size} vs "
                f"{kw['qtf_omega'].size} periods); fost holds both on one grid",
                file=p,
                field=name,
            )
        if headings is None:
            headings = np.deg2rad(betas)
        kw[name] = q[:, :, hmap]
        kw["qtf_omega"] = w
        attrs[f"{name}_source"] = p.name
        if t.bidirectional:
            bidir[p.name] = t.bidirectional
        if t.moving_frame:
            moving[p.name] = t.moving_frame
    if bidir:
        attrs["second_order_bidirectional_rows_dropped"] = bidir
    if moving:
        attrs["second_order_moving_frame_rows_dropped"] = moving
    if headings is not None:
        kw["headings"] = headings
    return kw, attrs
