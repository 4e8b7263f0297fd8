"""Dynamic mooring lines: a fost run coupled to MoorDyn (the optional ``[moordyn]`` extra).

:class:`MoorDyn` is a MoorDyn 2 model (Hall and Goupee 2015, *Validation of a lumped-mass mooring
line model with DeepCwind semisubmersible model test data*, Ocean Engineering 104; the
``moordyn`` package on the Python registry) from your own input file or built from fost's
:class:`~fost.CatenaryLine` s (:meth:`MoorDyn.from_lines`, :meth:`MoorDyn.from_body`). Pass it
to :func:`fost.simulate` (``moordyn=``): at every fost step its coupled objects (a whole body, or
points fixed on a body) get the body's motion and their loads come back
(``Result.forces["moordyn"]``).

MoorDyn advances its own state forward in time only, so it is stepped once per accepted fost
step, and the RK stages in between take its load held (``coupling="hold"``) or linearly
extrapolated from the last two steps (``"extrapolate"``, the default): the numerics are in Rust
(``fost_core::cummins::coupled``, whose docs say exactly what is done); this module writes
input files, creates, initialises and steps MoorDyn and turns its failures into fost errors.
What the coupling costs in accuracy is measured in ``docs/moorings.md``.
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import shutil
import tempfile
import weakref
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from .catenary import CatenaryLine
from .errors import InputError, NumericalError

__all__ = ["MoorDyn", "moordyn_available"]

#: Hydrodynamic coefficients (Cd, Ca, CdAx, CaAx) of a built file's lines by default:
#: MoorPy 1.3.0's R4 studless chain (``MoorProps_default.yaml``; DNV-OS-E301 drag adjusted
#: to the volumetric diameter, Bureau Veritas NR 493 added mass).
CHAIN_COEFFICIENTS = (1.333, 1.0, 0.639, 0.5)

#: Density (kg/m^3) of the steel-equivalent line a built file assumes when a line's diameter
#: is not given: its volumetric diameter follows from the weight in water (MoorPy's chain has
#: mass 20e3 d^2 and volumetric diameter 1.8 d: 7860 kg/m^3).
STEEL_DENSITY = 7850.0

#: Courant number of a built file's internal step: dtM = CFL * l_s / c with the segment length
#: l_s and the axial wave speed c = sqrt(EA / m). The highest axial mode of a lumped-mass line
#: is omega_max = 2 c / l_s, so CFL = 0.5 keeps omega_max dtM = 1, inside the stability region
#: of MoorDyn's RK2 (|lambda dt| < 2 on the damped axis) with a factor of two to spare.
CFL = 0.5

_ERRCODES = {
    -1: "invalid input file",
    -2: "invalid output file",
    -3: "invalid input",
    -4: "NaN in the solution",
    -5: "memory error",
    -6: "invalid value",
    -7: "not implemented",
    -255: "unhandled error",
}


def moordyn_available() -> bool:
    """Return True when the ``moordyn`` package (the ``[moordyn]`` extra) can be imported."""
    try:
        import moordyn  # type: ignore[import-untyped]  # noqa: F401
    except ImportError:
        return False
    return True


def _module() -> Any:
    try:
        import moordyn  # type: ignore[import-untyped]
    except ImportError:
        raise InputError(
            "moordyn: MoorDyn is not installed; install fost's extra with "
            "pip install 'fost[moordyn]' (moordyn==2.7.2)"
        ) from None
    return moordyn


@contextlib.contextmanager
def _captured() -> Iterator[list[str]]:
    """Send the C library's stdout and stderr to a file while inside; yield its lines after."""
    lines: list[str] = []
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        saved = [os.dup(1), os.dup(2)]
        try:
            for fd in (1, 2):
                os.dup2(tmp.fileno(), fd)
            yield lines
        finally:
            for fd, s in zip((1, 2), saved, strict=True):
                os.dup2(s, fd)
                os.close(s)
            tmp.seek(0)
            lines.extend(tmp.read().decode(errors="replace").splitlines())


def _reason(lines: list[str]) -> str:
    """Return MoorDyn's own message: its first ``ERR`` line and the two lines after it.

    (The source location is dropped; the lines after it are the offending input line and what
    is wrong with it.)
    """
    first = next((k for k, ln in enumerate(lines) if ln.lstrip().startswith("ERR")), None)
    if first is None:
        return "MoorDyn printed no error message"
    out = [re.sub(r"^ERR \S+ \S+\(\): ", "", lines[first].strip())]
    for ln in lines[first + 1 : first + 3]:
        if ln.strip() and not ln.lstrip().startswith(("ERR", "Error (")):
            out.append(ln.strip())
    return " ".join(out)


@dataclass(frozen=True)
class _Coupled:
    """The coupled objects of an input file, in MoorDyn's DOF order (bodies, rods, points)."""

    bodies: int
    points: tuple[tuple[float, float, float], ...]
    options: dict[str, str] = field(default_factory=dict)

    @property
    def dofs(self) -> int:
        return 6 * self.bodies + 3 * len(self.points)


def _sections(text: str) -> dict[str, list[list[str]]]:
    """Rows of each ``---- NAME ----`` section (after its two header lines, for tables)."""
    out: dict[str, list[list[str]]] = {}
    name = None
    for raw in text.splitlines():
        ln = raw.strip()
        if ln.startswith("--"):
            name = re.sub(r"[^A-Z ]", "", ln.upper()).strip()
            out[name] = []
            continue
        if name is not None and ln:
            out[name].append(ln.split())
    return out


def _parse(path: Path) -> _Coupled:
    """Coupled bodies and points of a MoorDyn input file, and its options."""
    sec = _sections(path.read_text(errors="replace"))
    bodies, points, options, rods = 0, [], {}, 0
    for name, rows in sec.items():
        table = rows[2:]
        if name.startswith("BODIES") or name.startswith("BODY"):
            bodies += sum(1 for r in table if len(r) > 1 and r[1].lower() == "coupled")
            if any(len(r) > 1 and r[1].lower() == "coupledpinned" for r in table):
                raise InputError(f"moordyn: {path}: coupled pinned bodies are not supported")
        elif name.startswith("RODS") or name.startswith("ROD LIST"):
            rods += sum(1 for r in table if len(r) > 2 and r[2].lower().startswith("coupled"))
        elif name.startswith(("POINT", "CONNECTION", "NODE")) and "TYPE" not in name:
            for r in table:
                if len(r) > 4 and r[1].lower() in ("coupled", "vessel"):
                    try:
                        points.append((float(r[2]), float(r[3]), float(r[4])))
                    except ValueError:
                        raise InputError(
                            f"moordyn: {path}: point {r[0]}: position {r[2:5]} is not numeric"
                        ) from None
        elif name.startswith("OPTIONS"):
            for r in rows:
                if len(r) >= 2:
                    options[r[1].lower()] = r[0]
    if rods:
        raise InputError(
            f"moordyn: {path}: {rods} coupled rods; fost couples bodies and points only"
        )
    return _Coupled(bodies, tuple(points), options)


class _Run:
    """One MoorDyn instance for one fost run (made by :meth:`MoorDyn._factory`)."""

    def __init__(self, owner: MoorDyn, every: int) -> None:
        self.md = _module()
        self.owner, self.every, self.index = owner, every, 0
        self.tensions: list[list[float]] = []
        path = owner.path
        with _captured() as out:
            try:
                self.sys = self.md.Create(str(path))
            except RuntimeError:
                self.sys = None
        if self.sys is None:
            raise InputError(f"moordyn: MoorDyn could not read {path}: {_reason(out)}")
        n = self.md.NCoupledDOF(self.sys)
        if n != owner.dofs:
            self.close()
            raise InputError(
                f"moordyn: {path} couples {n} DOFs, but fost read {owner.coupled.bodies} "
                f"coupled bodies and {len(owner.coupled.points)} coupled points "
                f"({owner.dofs} DOFs) from it"
            )

    def init(self, x: Sequence[float], xd: Sequence[float]) -> list[float]:
        with _captured() as out:
            code = self.md.Init(self.sys, list(x), list(xd))
        if code != 0:
            raise NumericalError(
                f"moordyn: MoorDyn failed to initialise {self.owner.path} "
                f"(error {code}: {_ERRCODES.get(code, 'unknown')}): {_reason(out)}"
            )
        self.n_lines = self.md.GetNumberLines(self.sys)
        f = self.md.Step(self.sys, list(x), list(xd), 0.0, 0.0)
        self._record(f)
        return list(f)

    def step(self, x: Sequence[float], xd: Sequence[float], t: float, dt: float) -> list[float]:
        try:
            f = self.md.Step(self.sys, x, xd, t, dt)
        except RuntimeError as err:
            raise NumericalError(
                f"moordyn: MoorDyn failed to step from t = {t:.6g} s ({err}); "
                f"a smaller internal step (dtM in {self.owner.path}) may help"
            ) from None
        self.index += 1
        self._record(f)
        return list(f)

    def _record(self, f: Sequence[float]) -> None:
        if self.index % self.every:
            return
        if self.owner.point_tensions:
            a = np.asarray(f, dtype=float).reshape(-1, 3)
            self.tensions.append(np.linalg.norm(a, axis=1).tolist())
        else:
            h, v, _, _ = self.md.GetFASTtens(self.sys, self.n_lines)
            self.tensions.append(np.hypot(h, v).tolist())

    def close(self) -> None:
        if self.sys is not None:
            self.owner._last_tensions = np.asarray(self.tensions, dtype=float)
            with _captured():
                self.md.Close(self.sys)
            self.sys = None


class MoorDyn:
    """A MoorDyn model coupled to :func:`fost.simulate` (``moordyn=``).

    Parameters
    ----------
    path
        A MoorDyn 2 input file. Its coupled bodies (``Coupled`` in BODIES) are fost's bodies
        0, 1, ... in order (6 DOFs each: the reference point's position and fost's roll, pitch,
        yaw, as in :mod:`fost_core::cummins::geometry`); its coupled points (``Coupled`` or
        ``Vessel`` in POINTS) are points fixed on body ``body``, at their position in the file
        with the body at its reference position (3 DOFs each). Coupled rods are refused.
    body
        The body the coupled points belong to.
    coupling
        ``"extrapolate"`` (default) or ``"hold"``: the load at the RK stages between two
        MoorDyn steps (``fost_core::cummins::coupled``).

    Attributes
    ----------
    tensions
        After a run: the fairlead tension (N) of each MoorDyn line at the output times
        (n_out, n_lines); for a model built from fost's lines, the magnitude of each coupled
        point's load, else MoorDyn's fairlead tension (``GetFASTtens``).

    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        body: int = 0,
        coupling: str = "extrapolate",
    ) -> None:
        p = Path(path)
        if not p.is_file():
            raise InputError(f"moordyn: MoorDyn input file {str(p)!r} not found")
        if coupling not in ("extrapolate", "hold"):
            raise InputError(f"coupling: expected 'extrapolate' or 'hold', got {coupling!r}")
        self.path = p.resolve()
        self.body = int(body)
        self.coupling = coupling
        self.coupled = _parse(self.path)
        if self.coupled.dofs == 0:
            raise InputError(
                f"moordyn: {p} has no coupled body or point: nothing for fost to move "
                "(mark the fairleads 'Coupled' in POINTS or the vessel 'Coupled' in BODIES)"
            )
        #: True when built from fost's lines: :func:`fost.simulate` then replaces the body's
        #: quasi-static catenaries by these dynamic lines (and fills their output columns).
        self.replaces_catenaries = False
        self.point_tensions = False
        self._lines: tuple[CatenaryLine, ...] = ()
        self._points: list[tuple[int, tuple[float, ...]]] | None = None
        self._last_tensions: NDArray[np.float64] = np.zeros((0, 0))
        if self.coupled.options.get("disableouttime", "0") in ("0", "false"):
            import warnings

            warnings.warn(
                f"{p}: MoorDyn prints the time at every step unless its OPTIONS hold "
                "'1 disableOutTime'",
                stacklevel=2,
            )

    @property
    def dofs(self) -> int:
        """Number of coupled DOFs (6 per coupled body, 3 per coupled point)."""
        return self.coupled.dofs

    @property
    def tensions(self) -> NDArray[np.float64]:
        """Fairlead tensions of the last run (n_out, n_lines), N."""
        return self._last_tensions

    @classmethod
    def from_lines(
        cls,
        lines: Sequence[CatenaryLine],
        depth: float,
        *,
        reference_points: Any = ((0.0, 0.0, 0.0),),
        segments: int = 20,
        diameter: float | Sequence[float] | None = None,
        coefficients: tuple[float, float, float, float] = CHAIN_COEFFICIENTS,
        damping_ratio: float = 0.8,
        rho: float = 1025.0,
        g: float = 9.81,
        coupling: str = "extrapolate",
        dt: float | None = None,
        path: str | os.PathLike[str] | None = None,
    ) -> MoorDyn:
        """Write a MoorDyn input file of fost's catenary lines and return its model.

        Each line becomes a MoorDyn line type (its EA; a volumetric diameter, given or of the
        steel-equivalent line of the same weight in water, :data:`STEEL_DENSITY`; the mass per
        length that gives its weight in water, ``m = w / g + rho pi d^2 / 4``; the hydrodynamic
        coefficients ``coefficients`` = (Cd, Ca, CdAx, CaAx); internal damping
        ``damping_ratio`` of critical, MoorDyn's ``BA = -zeta``), a fixed anchor point, a
        coupled fairlead point (the fairlead with its body at the reference position) and a
        line of ``segments`` segments. The options set the water depth, g and rho, the
        internal step ``dt`` (by default :data:`CFL` times the shortest segment's axial transit
        time; a larger one is refused as unstable), the older dynamic-relaxation solver for the
        initial state (``ICgenDynamic``; MoorDyn's stationary solver fails on these lines when
        the fairlead is at the waterline) converged to 1e-6 in the tensions (``threshIC``; the
        default 1e-3 leaves about 1 % in the fairlead force), and no console or file output.
        The file goes to ``path`` (a temporary file by default, kept as long as the model).
        Seabed friction is not written (MoorDyn's is a different model).
        """
        if not lines:
            raise InputError("moordyn: no catenary lines to build a MoorDyn model from")
        if not (np.isfinite(depth) and depth > 0):
            raise InputError(f"depth: MoorDyn needs a finite water depth, got {depth}")
        if int(segments) < 2:
            raise InputError(f"segments: at least 2, got {segments}")
        ref = np.asarray(reference_points, dtype=float).reshape(-1, 3)
        n = len(lines)
        diam: list[Any] = (
            [diameter] * n if diameter is None or np.isscalar(diameter) else list(diameter)  # type: ignore[arg-type]
        )
        if len(diam) != n:
            raise InputError(f"diameter: {len(diam)} values for {n} lines")
        types, pts, rows, dtm = [], [], [], math.inf
        cd, ca, cdax, caax = coefficients
        for k, ln in enumerate(lines):
            if ln.body >= ref.shape[0]:
                raise InputError(
                    f"moorings[{k}] ({ln.label(k)}): body {ln.body} has no reference point"
                )
            w = ln.weight_in_water
            d = (
                math.sqrt(4 * w / (g * math.pi * (STEEL_DENSITY - rho)))
                if diam[k] is None
                else float(diam[k])  # type: ignore[arg-type]
            )
            m = w / g + rho * math.pi * d**2 / 4
            types.append(
                f"type{k + 1} {d:.10g} {m:.10g} {ln.EA:.10g} {-damping_ratio:.6g} 0 "
                f"{cd:.6g} {ca:.6g} {cdax:.6g} {caax:.6g}"
            )
            a = ln.anchor
            f = ref[ln.body] + np.asarray(ln.fairlead)
            pts.append(f"{2 * k + 1} Fixed {a[0]:.10g} {a[1]:.10g} {a[2]:.10g} 0 0 0 0")
            pts.append(f"{2 * k + 2} Coupled {f[0]:.10g} {f[1]:.10g} {f[2]:.10g} 0 0 0 0")
            rows.append(
                f"{k + 1} type{k + 1} {2 * k + 1} {2 * k + 2} {ln.length:.10g} {int(segments)} -"
            )
            dtm = min(dtm, CFL * (ln.length / segments) / math.sqrt(ln.EA / m))
        if dt is not None:
            if not (np.isfinite(dt) and 0 < dt <= dtm * (1 + 1e-9)):
                raise InputError(
                    f"dt: MoorDyn's internal step must be in (0, {dtm:.4g}] s for these lines "
                    f"(CFL {CFL} of the shortest segment's axial transit time), got {dt}"
                )
            dtm = float(dt)
        text = "\n".join(
            [
                "--------------------- MoorDyn Input File ------------------------------------",
                "written by fost (fost.MoorDyn.from_lines)",
                "----------------------- LINE TYPES ------------------------------------------",
                "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
                "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
                *types,
                "---------------------- POINTS --------------------------------",
                "ID Attachment X Y Z Mass Volume CdA Ca",
                "(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)",
                *pts,
                "---------------------- LINES --------------------------------------",
                "ID LineType AttachA AttachB UnstrLen NumSegs Outputs",
                "(#) (name) (#) (#) (m) (-) (-)",
                *rows,
                "---------------------- OPTIONS -----------------------------------------",
                "0 writeLog",
                f"{dtm:.6g} dtM",
                f"{depth:.10g} WtrDpth",
                f"{g:.10g} g",
                f"{rho:.10g} rho",
                "1 ICgenDynamic",
                "1e-6 threshIC",
                "600 TmaxIC",
                "1 disableOutput",
                "1 disableOutTime",
                "------------------------- need this line -------------------------------------",
                "",
            ]
        )
        tmp = None
        if path is None:
            tmp = tempfile.mkdtemp(prefix="fost-moordyn-")
            path = Path(tmp) / "lines.dat"
        Path(path).write_text(text)
        # The fairleads' points are the coupled ones; their body and arm come from the lines.
        md = cls(path, coupling=coupling)
        if tmp is not None:
            # The temporary file lives as long as the model.
            weakref.finalize(md, shutil.rmtree, tmp, True)
        md.point_tensions = True
        md._lines = tuple(lines)
        md._points = [(ln.body, tuple(float(c) for c in ln.fairlead)) for ln in lines]
        return md

    @classmethod
    def from_body(cls, body: Any, *, depth: float | None = None, **kwargs: Any) -> MoorDyn:
        """Return :meth:`from_lines` of a :class:`~fost.Body`'s catenary lines.

        At the body's depth (or ``depth``), rho and g. :func:`fost.simulate` then runs these
        dynamic lines instead of the body's quasi-static catenaries, and reports their fairlead
        tensions in the catenaries' ``line_tensions`` columns.
        """
        lines = getattr(body, "catenary_lines", ())
        if not lines:
            raise InputError("moordyn: the body has no CatenaryLine moorings to make dynamic")
        md = cls.from_lines(
            lines,
            body.hydro.depth if depth is None else depth,
            reference_points=body.reference_points,
            rho=body.hydro.rho,
            g=body.hydro.g,
            **kwargs,
        )
        md.replaces_catenaries = True
        return md

    def check_body(self, body: Any) -> None:
        """Raise :class:`~fost.InputError` when this model cannot be coupled to ``body``."""
        nb = np.asarray(body.reference_points).reshape(-1, 3).shape[0]
        self._objects(np.asarray(body.reference_points, dtype=float).reshape(-1, 3))
        if self.replaces_catenaries and tuple(body.catenary_lines) != self._lines:
            raise InputError(
                "moordyn: this model was built from another body's catenary lines "
                "(MoorDyn.from_body(body) builds one for this body)"
            )
        if body.n != 6 * nb:
            raise InputError(f"moordyn: the body has {body.n} DOFs; MoorDyn couples 6 per body")

    def _objects(self, reference_points: NDArray[np.float64]) -> list[tuple[int, Any]]:
        """Return the core's coupled objects for bodies with these reference points."""
        nb = reference_points.shape[0]
        pts: list[Any] | None = self._points
        if self.coupled.bodies > nb:
            raise InputError(
                f"moordyn: {self.path} couples {self.coupled.bodies} bodies; the body has {nb}"
            )
        if pts is None:
            if self.coupled.points and not 0 <= self.body < nb:
                raise InputError(f"moordyn: body {self.body} out of range ({nb} bodies)")
            o = reference_points[self.body] if self.coupled.points else np.zeros(3)
            pts = [(self.body, tuple((np.asarray(p) - o).tolist())) for p in self.coupled.points]
        return [(b, None) for b in range(self.coupled.bodies)] + list(pts)

    def load(self, reference_points: Any, every: int = 1) -> Any:
        """Return the core's external load for bodies with ``reference_points`` (n_body, 3).

        The tensions are kept every ``every`` steps (the run's output stride).
        """
        ref = np.ascontiguousarray(np.asarray(reference_points, dtype=float).reshape(-1, 3))
        return _core.ExternalLoad(
            lambda: _Run(self, every),
            self._objects(ref),
            ref,
            coupling="hold" if self.coupling == "hold" else "extrapolate",
            name="moordyn",
        )

    def forced(
        self,
        time: Any,
        displacement: Any,
        *,
        reference_points: Any = ((0.0, 0.0, 0.0),),
        velocity: Any = None,
    ) -> NDArray[np.float64]:
        """Return the model's generalised loads (n_t, n) along a prescribed body motion.

        ``displacement`` (n_t, n) of the bodies (6 DOFs each) at the increasing ``time``
        (n_t,); ``velocity`` by second-order finite differences (``numpy.gradient``) unless
        given (only its first row is used: MoorDyn is initialised at ``time[0]`` with it, then
        stepped from each time to the next along the chord between the positions, as in a
        run; the forced-motion driver of ``fost.forced``, for dynamic lines). The
        loads on each body are its force and moment about its displaced reference point.
        """
        t = np.asarray(time, dtype=float)
        x = np.ascontiguousarray(np.asarray(displacement, dtype=float))
        if x.ndim != 2 or x.shape[0] != t.size or x.shape[1] % 6:
            raise InputError(f"displacement: shape {x.shape}, expected ({t.size}, 6 per body)")
        xd = (
            np.gradient(x, t, axis=0, edge_order=2)
            if velocity is None
            else np.asarray(velocity, dtype=float)
        )
        ref = np.asarray(reference_points, dtype=float).reshape(-1, 3)
        if ref.shape[0] != x.shape[1] // 6:
            raise InputError(f"reference_points: {ref.shape[0]} for {x.shape[1] // 6} bodies")
        return np.asarray(self.load(ref).drive(t.tolist(), x, np.ascontiguousarray(xd)))

    def __repr__(self) -> str:
        return (
            f"MoorDyn({str(self.path)!r}, {self.coupled.bodies} coupled bodies, "
            f"{len(self.coupled.points)} coupled points, coupling={self.coupling!r})"
        )
