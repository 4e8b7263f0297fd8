"""Quasi-static elastic catenary mooring lines: :class:`CatenaryLine`.

A :class:`CatenaryLine` hangs from a fairlead on a body to an anchor on a flat seabed (the
horizontal plane through the anchor). It is solved in Rust (``fost_core::cummins::catenary``)
from the fairlead's exact position: the elastic catenary of Jonkman (2007, NREL/TP-500-41958,
eqs. 2-1 to 2-3; the equations of MAP++ and MoorPy) with the part of the line lying on the
seabed, optional seabed friction (the tension falls by ``C_B w`` per metre of laid line towards
the anchor), anchor uplift when no line is left on the seabed, and the limits handled in closed
form (slack: the line hanging vertically to the seabed; vertical; wholly on the seabed). In the
time domain it is solved at every RK stage by Newton's method warm-started from the previous
stage. :meth:`CatenaryLine.solve` gives the same force for one body displacement, for design
work; :meth:`CatenaryLine.stiffness` its linearisation (analytic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .errors import InputError
from .line_types import LineType

__all__ = ["CatenaryLine", "LineSolution"]

#: Largest stretch (d / L - 1) accepted for a line shorter than its anchor-fairlead distance.
MAX_STRETCH = 0.10


def _point(value: ArrayLike, name: str) -> tuple[float, float, float]:
    p = v.real_array(value, name, (3,))
    return (float(p[0]), float(p[1]), float(p[2]))


@dataclass(frozen=True)
class LineSolution:
    """One line solved at one body displacement (SI units).

    Attributes
    ----------
    force, moment
        Force (3,) of the line on the body at its fairlead (N) and its moment (3,) about the
        body's displaced reference point (N m), global axes.
    fairlead_tension, anchor_tension
        Tension magnitude at the fairlead and at the anchor (N).
    horizontal_tension, vertical_tension
        Horizontal and vertical tension at the fairlead (N; the vertical pulls down).
    anchor_uplift
        Vertical force on the anchor (N): > 0 when no line is left on the seabed and the anchor
        is pulled up (``uplift``).
    laid_length
        Unstretched length lying on the seabed (m).
    utilisation
        ``fairlead_tension / mbl``, or None without an MBL.

    """

    force: NDArray[np.float64]
    moment: NDArray[np.float64]
    fairlead_tension: float
    anchor_tension: float
    horizontal_tension: float
    vertical_tension: float
    anchor_uplift: float
    laid_length: float
    utilisation: float | None

    @property
    def uplift(self) -> bool:
        """True when the anchor is pulled up (no line on the seabed)."""
        return self.anchor_uplift > 0


@dataclass(frozen=True)
class CatenaryLine:
    """A quasi-static elastic catenary from a fairlead on a body to an anchor on the seabed.

    Parameters
    ----------
    fairlead
        Fairlead in body axes relative to the body's reference point (m).
    anchor
        Anchor in global axes (m); the seabed is the horizontal plane through it, which must be
        the water depth of the body's data when that is finite.
    length
        Unstretched length L (m). A line shorter than its anchor-fairlead distance is a taut
        elastic line and is accepted up to a stretch of 10 % (``MAX_STRETCH``).
    weight_in_water
        Submerged weight per length w (N/m, > 0).
    EA
        Axial stiffness (N, > 0).
    seabed_friction
        Seabed friction coefficient C_B (>= 0; 0 by default, as MoorPy's).
    body
        Index of the body the fairlead belongs to.
    name
        Label in outputs (``line<k>`` by default).
    mbl
        Minimum breaking load (N) for the utilisation outputs, or None.

    """

    fairlead: tuple[float, float, float]
    anchor: tuple[float, float, float]
    length: float
    weight_in_water: float
    EA: float
    seabed_friction: float = 0.0
    body: int = 0
    name: str | None = None
    mbl: float | None = None

    def __init__(
        self,
        fairlead: ArrayLike,
        anchor: ArrayLike,
        length: float,
        weight_in_water: float,
        EA: float,
        *,
        seabed_friction: float = 0.0,
        body: int = 0,
        name: str | None = None,
        mbl: float | None = None,
    ) -> None:
        set_ = object.__setattr__
        label = "CatenaryLine" if name is None else f"CatenaryLine {name!r}"
        set_(self, "fairlead", _point(fairlead, f"{label}: fairlead"))
        set_(self, "anchor", _point(anchor, f"{label}: anchor"))
        for field, val in (("length", length), ("weight_in_water", weight_in_water), ("EA", EA)):
            f = float(val)
            if not np.isfinite(f) or f <= 0:
                raise InputError(f"{label}: {field} must be finite and > 0, got {val}")
        set_(self, "length", float(length))
        set_(self, "weight_in_water", float(weight_in_water))
        set_(self, "EA", float(EA))
        cb = float(seabed_friction)
        if not np.isfinite(cb) or cb < 0:
            raise InputError(
                f"{label}: seabed_friction must be finite and >= 0, got {seabed_friction}"
            )
        set_(self, "seabed_friction", cb)
        set_(self, "body", int(body))
        set_(self, "name", None if name is None else str(name))
        if mbl is not None and (not np.isfinite(float(mbl)) or float(mbl) <= 0):
            raise InputError(f"{label}: mbl must be finite and > 0, got {mbl}")
        set_(self, "mbl", None if mbl is None else float(mbl))

    @classmethod
    def of_type(
        cls,
        line_type: LineType,
        fairlead: ArrayLike,
        anchor: ArrayLike,
        length: float,
        **kwargs: object,
    ) -> CatenaryLine:
        """Return a line of a :class:`~fost.LineType` (its weight in water, EA and MBL)."""
        return cls(
            fairlead,
            anchor,
            length,
            line_type.weight_in_water,
            line_type.EA,
            mbl=line_type.mbl,
            **kwargs,  # type: ignore[arg-type]
        )

    def label(self, index: int | None = None) -> str:
        """Return the line's name in outputs and errors."""
        if self.name is not None:
            return self.name
        return "CatenaryLine" if index is None else f"line{index}"

    def core_tuple(self) -> tuple:
        """Return the line as ``fost._core`` takes it."""
        return (
            self.body,
            self.fairlead,
            self.anchor,
            self.length,
            self.weight_in_water,
            self.EA,
            self.seabed_friction,
        )

    def check(
        self, reference_point: ArrayLike, *, depth: float = np.inf, index: int | None = None
    ) -> None:
        """Raise :class:`~fost.InputError` naming the line when it cannot be moored as given.

        The anchor must lie on the seabed (z = -depth when the depth is finite), the fairlead
        above the anchor's seabed, and a line shorter than its anchor-fairlead distance at the
        reference position may stretch at most ``MAX_STRETCH``.
        """
        where = f"moorings[{index}] ({self.label(index)})" if index is not None else self.label()
        o = np.asarray(reference_point, dtype=float)
        f = o + np.asarray(self.fairlead)
        a = np.asarray(self.anchor)
        if np.isfinite(depth) and abs(a[2] + depth) > 1e-6 * max(depth, 1.0):
            side = "above" if a[2] > -depth else "below"
            raise InputError(
                f"{where}: anchor at z = {a[2]:.6g} m is {side} the seabed "
                f"(z = {-depth:.6g} m, the water depth of the data); a catenary's "
                "anchor lies on the seabed"
            )
        if f[2] <= a[2]:
            raise InputError(
                f"{where}: fairlead at z = {f[2]:.6g} m is not above the seabed "
                f"at the anchor (z = {a[2]:.6g} m)"
            )
        d = float(np.linalg.norm(f - a))
        if d > self.length * (1 + MAX_STRETCH):
            raise InputError(
                f"{where}: length {self.length:.6g} m is shorter than the anchor-fairlead "
                f"distance {d:.6g} m by more than {MAX_STRETCH:.0%} (a taut elastic line is "
                f"accepted up to that stretch): lengthen the line or move the anchor"
            )

    def solve(
        self, displacement: ArrayLike | None = None, *, reference_point: ArrayLike = (0.0, 0.0, 0.0)
    ) -> LineSolution:
        """Solve the line with its body displaced by ``displacement`` (6,) (m, rad).

        ``reference_point`` is the body's reference point in global axes (m); the rotations are
        exact (zyx, as the time domain's).
        """
        x, o = self._state(displacement, reference_point)
        lines = _core.mooring_lines_force([], [self._single()], o, x)
        g, t = lines.force, float(lines.tension[0])
        return LineSolution(
            force=np.array(g[:3]),
            moment=np.array(g[3:]),
            fairlead_tension=t,
            anchor_tension=float(lines.anchor_tension[0]),
            horizontal_tension=float(np.hypot(g[0], g[1])),
            vertical_tension=float(-g[2]),
            anchor_uplift=float(lines.uplift[0]),
            laid_length=float(lines.laid[0]),
            utilisation=None if self.mbl is None else t / self.mbl,
        )

    def stiffness(
        self, displacement: ArrayLike | None = None, *, reference_point: ArrayLike = (0.0, 0.0, 0.0)
    ) -> NDArray[np.float64]:
        """Linear stiffness -dF/dx (6, 6) of the line on its body about ``displacement``.

        The analytic Jacobian of the force (N/m, N/rad, N m/m, N m/rad): the catenary's own
        stiffness (the inverse Jacobian of Jonkman's equations) through the fairlead geometry
        and the body's zyx rotation (``CatenaryLine::add_stiffness`` in
        ``fost_core::cummins::catenary`` states the formula); equal to central differences of
        the exact force to 1e-5 in every regime (``catenary/tests.rs``).
        """
        x, o = self._state(displacement, reference_point)
        return _core.mooring_lines_stiffness([], [self._single()], o, x)

    def _single(self) -> tuple:
        return (0,) + self.core_tuple()[1:]

    def _state(
        self, displacement: ArrayLike | None, reference_point: ArrayLike
    ) -> tuple[list[float], NDArray[np.float64]]:
        x = (
            np.zeros(6)
            if displacement is None
            else v.real_array(displacement, "displacement", (6,))
        )
        o = v.real_array(reference_point, "reference_point", (3,)).reshape(1, 3)
        return [float(e) for e in x], np.ascontiguousarray(o)
