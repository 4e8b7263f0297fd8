"""OpenFAST HydroDyn state-space files: radiation ``.ss`` (RdtnMod = 2) and excitation ``.ssexctn``.

Layout (OpenFAST ``modules/hydrodyn/src/SS_Radiation.f90``, ``SS_Excitation.f90``; written by
NREL's SS_Fitting / SS_Excitation_Fitting):

``.ss``
    line 1 title; line 2 the enabled DOFs (6 N flags); line 3 the number of states m; line 4
    the states per DOF (6 N integers; the states of DOF j drive by its velocity only); then
    A (m x m), B (m x 6N), C (6N x m), one matrix row per line.
``.ssexctn``
    line 1 title; line 2 the wave heading (deg); line 3 the time offset t_c (s); line 4 the
    number of states; line 5 states per DOF; then A (m x m), B (m x 1), C (6N x m).

HydroDyn integrates ``x' = A x + B qdot`` and takes ``y = C x`` as the radiation force
(``SS_Rad_CalcOutput``), so ``C e^{At} B = -K(t)``: the ``C`` of a ``.ss`` is minus fost's
(``mu = int K qdot``, ``F_rad = -A_inf qddot - mu``). Checked on the IEA-15 MW UMaine semi's
``.ss`` against fost's kernel of the WAMIT data it was fitted to (``tests/test_io_hydrodyn.py``).
The excitation model is driven by the wave elevation at the origin ``t_c`` seconds ahead:
``F(t) = int h(s) eta(t + t_c - s) ds``, ``h = C e^{As} B``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .. import _validate as v
from .._exchange import register
from ..errors import InputError, ParseError
from ..statespace import StateSpace, stats_table
from ._text import read_lines, to_float

__all__ = ["ExcitationStateSpace", "read_hydrodyn_ss", "write_hydrodyn_ss"]


@dataclass(frozen=True, eq=False)
class ExcitationStateSpace:
    """HydroDyn's excitation state space: ``x' = A x + B eta(t + t_c)``, ``F = C x``.

    Attributes
    ----------
    a, b, c
        A (m, m), B (m,), C (n, m) (SI: N/m, N m/m per metre of elevation).
    heading
        Wave heading (rad) the model was fitted for.
    time_offset
        t_c (s): the model is driven by the elevation t_c seconds ahead (causalised kernel).
    states_per_dof
        States of each DOF's block, as in the file.

    """

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]
    heading: float
    time_offset: float
    states_per_dof: tuple[int, ...]

    def impulse(self, t: ArrayLike) -> NDArray[np.float64]:
        """Causalised excitation impulse response ``C e^{A t} B`` (n_t, n) at times ``t`` >= 0.

        The excitation kernel of the elevation at the origin is this shifted by t_c:
        ``K_e(tau) = impulse(tau + t_c)``.
        """
        from scipy.linalg import expm

        tt = v.real_array(t, "t", (None,))
        return np.array([self.c @ (expm(self.a * s) @ self.b) for s in tt])

    def frequency_response(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """Return ``C (i w I - A)^{-1} B e^{i w t_c}`` (n_w, n), the model's X(w).

        This is the excitation per unit amplitude that the model realises if it is driven as
        the module docs say. Not verified against BEM data here: on the shared IEA-15 MW files
        (an older platform orientation than the shipped ``.3``) the magnitude agrees to about
        2 % but the phase does not.
        """
        w = v.real_array(omega, "omega", (None,))
        eye = np.eye(self.a.shape[0])
        return np.array(
            [
                self.c
                @ np.linalg.solve(1j * x * eye - self.a, self.b)
                * np.exp(1j * x * self.time_offset)
                for x in w
            ]
        )


class _Reader:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.lines = read_lines(path)
        self.k = 0

    def row(self, n: int | None, field: str) -> list[float]:
        while self.k < len(self.lines) and not self.lines[self.k].strip():
            self.k += 1
        if self.k >= len(self.lines):
            raise ParseError(
                f"file ends before {field}", file=self.path, line=len(self.lines), field=field
            )
        line = self.k + 1
        toks = self.lines[self.k].split("%")[0].split("!")[0].split()
        self.k += 1
        if n is not None:
            if len(toks) < n:
                raise ParseError(
                    f"expected {n} numbers, found {len(toks)}",
                    file=self.path,
                    line=line,
                    field=field,
                )
            toks = toks[:n]
        return [to_float(t, self.path, line, field) for t in toks]

    def matrix(self, rows: int, cols: int, field: str) -> NDArray[np.float64]:
        return np.array([self.row(cols, f"{field} row {r + 1}") for r in range(rows)])


def _ints(vals: list[float], path: Path, line: int, field: str) -> list[int]:
    out = [int(x) for x in vals]
    if any(x != y or y < 0 for x, y in zip(out, vals, strict=True)):
        raise ParseError(
            f"expected non-negative integers, found {vals}", file=path, line=line, field=field
        )
    return out


_Mode = tuple[int, int, float, float, float, float]


def _modes_of_block(
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    c: NDArray[np.float64],
    i: int,
    j: int,
    rel: float,
) -> list[_Mode]:
    """Modes (i, j, Re s, Im s, p, q) of the SISO system (a, b, c): K(t) = c e^{at} b.

    Diagonalising a = V diag(s) V^-1 gives K(t) = sum_k r_k e^{s_k t}, r_k = (c V)_k (V^-1 b)_k;
    a real pole contributes r e^{st}, a complex pair s, conj(s) with r, conj(r)
    2 e^{Re s t} (Re r cos(Im s t) - Im r sin(Im s t)) (fost's [Re s, Im s, p, q] form).
    """
    s, vec = np.linalg.eig(a)
    r = (c @ vec) * np.linalg.solve(vec, b)
    scale = np.abs(r).max() if r.size else 0.0
    out = []
    for sk, rk in zip(s, r, strict=True):
        if abs(rk) <= rel * max(scale, np.finfo(float).tiny):
            continue
        if abs(sk.imag) <= 1e-12 * max(abs(sk), 1.0):
            out.append((i, j, float(sk.real), 0.0, float(rk.real), 0.0))
        elif sk.imag > 0:
            out.append(
                (i, j, float(sk.real), float(sk.imag), 2 * float(rk.real), -2 * float(rk.imag))
            )
    return out


def read_hydrodyn_ss(path: str | PathLike[str]) -> StateSpace | ExcitationStateSpace:
    """Read a HydroDyn ``.ss`` (radiation) or ``.ssexctn`` (excitation) state-space file.

    Returns
    -------
    StateSpace
        For a ``.ss``: fost's realisation of the memory force ``mu = int K qdot`` (so
        ``C`` changes sign, module docs), one SISO block per non-zero DOF pair in real modal
        form (the file's block of input DOF j diagonalised, modes whose residue is below 1e-12
        of the block's largest dropped). ``impulse(t)`` equals ``-C e^{At} B`` of the file.
    ExcitationStateSpace
        For a ``.ssexctn`` (recognised by its extension or its heading / t_c lines).

    Errors name the file, line and matrix row (:class:`~fost.ParseError`).

    """
    p = Path(path)
    if not p.is_file():
        raise ParseError("no such file", file=p)
    rd = _Reader(p)
    rd.row(0, "title")
    rd.k = 1
    exctn = p.suffix.lower() == ".ssexctn"
    if exctn:
        (heading,) = rd.row(1, "wave heading")
        (tc,) = rd.row(1, "time offset")
        nstates = _ints(rd.row(1, "number of states"), p, rd.k, "number of states")[0]
        spd = _ints(rd.row(None, "states per DOF"), p, rd.k, "states per DOF")
        if sum(spd) != nstates:
            raise ParseError(
                f"states per DOF sum to {sum(spd)}, not {nstates}",
                file=p,
                line=rd.k,
                field="states per DOF",
            )
        a = rd.matrix(nstates, nstates, "A")
        b = rd.matrix(nstates, 1, "B")[:, 0]
        c = rd.matrix(len(spd), nstates, "C")
        return ExcitationStateSpace(
            a=a, b=b, c=c, heading=math.radians(heading), time_offset=tc, states_per_dof=tuple(spd)
        )
    enabled = _ints(rd.row(None, "enabled DOFs"), p, rd.k, "enabled DOFs")
    n = len(enabled)
    if n == 0 or n % 6:
        raise ParseError(
            f"{n} DOF flags, expected 6 per body", file=p, line=rd.k, field="enabled DOFs"
        )
    nstates = _ints(rd.row(1, "number of states"), p, rd.k, "number of states")[0]
    spd = _ints(rd.row(n, "states per DOF"), p, rd.k, "states per DOF")
    if sum(spd) != nstates:
        raise ParseError(
            f"states per DOF sum to {sum(spd)}, not {nstates}",
            file=p,
            line=rd.k,
            field="states per DOF",
        )
    a = rd.matrix(nstates, nstates, "A")
    b = rd.matrix(nstates, n, "B")
    c = rd.matrix(n, nstates, "C")
    modes: list[tuple[int, int, float, float, float, float]] = []
    k0 = 0
    for j in range(n):
        blk = slice(k0, k0 + spd[j])
        k0 += spd[j]
        if spd[j] == 0:
            continue
        for i in range(n):
            modes += _modes_of_block(a[blk, blk], b[blk, j], -c[i, blk], i, j, 1e-12)
    return _from_modes(
        n,
        modes,
        {
            "source": str(p),
            "code": "HydroDyn .ss",
            "title": rd.lines[0].strip(),
            "enabled_dofs": enabled,
        },
    )


def _from_modes(
    n: int, modes: list[tuple[int, int, float, float, float, float]], settings: dict
) -> StateSpace:
    from ..hydro import dof_labels

    pairs: list[tuple[int, int]] = []
    for m in modes:
        if not pairs or pairs[-1] != (m[0], m[1]):
            pairs.append((m[0], m[1]))
    stats = stats_table(
        [
            {
                "order": sum(1 if m[3] == 0 else 2 for m in modes if (m[0], m[1]) == pr),
                "k_error": math.nan,
                "b_error": math.nan,
                "a_error": math.nan,
                "min_damping": math.nan,
                "converged": 1.0,
                "reflected": 0.0,
            }
            for pr in pairs
        ]
    )

    def make() -> StateSpace:
        return StateSpace(
            n_dof=n,
            mode_pair=np.array([m[:2] for m in modes], dtype=np.int64).reshape(-1, 2),
            mode_params=np.array([m[2:] for m in modes], dtype=float).reshape(-1, 4),
            stats=stats,
            fitted_pairs=np.array(pairs, dtype=np.int64).reshape(-1, 2),
            dropped=np.zeros((0, 2), dtype=np.int64),
            settings=settings,
            dof_names=dof_labels([f"body{k}" for k in range(n // 6)]) if n % 6 == 0 else (),
        )

    ss = make()
    if modes:  # passivity of the diagonal, as fit_state_space reports it: min Re K^ / max Re K^
        wmax = 4.0 * max(abs(complex(m[2], m[3])) for m in modes)
        h = ss.frequency_response(np.linspace(0.0, wmax, 4001)).real
        for r, (i, j) in enumerate(pairs):
            if i == j:
                stats[r, _core.PAIR_STATS.index("min_damping")] = h[:, i, i].min() / max(
                    np.abs(h[:, i, i]).max(), 1e-300
                )
        ss = make()
    return ss


def write_hydrodyn_ss(ss: StateSpace, path: str | PathLike[str]) -> Path:
    """Write ``ss`` as a HydroDyn ``.ss`` file (RdtnMod = 2 input); return the path.

    The states are grouped by input DOF j (all fitted pairs (., j) together, HydroDyn's
    "states per DOF"), ``C`` written with HydroDyn's sign (``y = C x`` is the force, ``-mu``);
    all 6 N DOFs enabled. Values are printed with 16 significant digits, so
    :func:`read_hydrodyn_ss` gives back the same impulse response to rounding. HydroDyn reads
    the file named ``<WAMITFile>.ss``.
    """
    if ss.n_dof % 6:
        raise InputError(f"ss: {ss.n_dof} DOFs; HydroDyn's .ss holds 6 per body")
    a, b, c, _ = ss.a, ss.b, ss.c, ss.d
    n = ss.n_dof
    # state order: by input DOF j (the column of B a state's block reads)
    blocks = ss.blocks
    order: list[int] = []
    spd = [0] * n
    for j in range(n):
        for blk in blocks:
            if blk.j == j:
                order += list(range(blk.offset, blk.offset + blk.order))
                spd[j] += blk.order
    ix = np.asarray(order, dtype=int)
    a, b, c = a[np.ix_(ix, ix)], b[ix], -c[:, ix]
    m = ix.size

    def fmt(row: NDArray[np.float64]) -> str:
        return " ".join(f"{x:.16e}" for x in row)

    lines = [
        "fost StateSpace (real modal blocks per DOF pair), written for HydroDyn RdtnMod = 2",
        " ".join(["1"] * n) + "\t\t\t%Enabled DoFs",
        f"{m}\t\t\t\t\t%Radiation States",
        " ".join(str(k) for k in spd) + "\t\t\t%Radiation States per DoF",
    ]
    lines += [fmt(r) for r in a] + [fmt(r) for r in b] + [fmt(r) for r in c]
    p = Path(path)
    p.write_text("\n".join(lines) + "\n")
    return p


register("StateSpace.to_hydrodyn", write_hydrodyn_ss)
