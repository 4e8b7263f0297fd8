"""The assembly of a body: data, mass, hydrostatics, damping, moorings, connectors and tanks.

:class:`BodyAssembly` holds what a :class:`~fost.body.Body` is made of and the matrices and
static loads built from it (stiffness, line forces, mean offset, tank restoring, damping
ratios); the frequency domain (:mod:`fost.body.frequency`) and the time-domain preparation
(:mod:`fost.body.time_domain`) build on it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .. import _validate as v
from ..catenary import CatenaryLine
from ..errors import InputError
from ..hydro import HydroData
from ..mooring import Connector, MooringItem, MooringLine, catenary_lines, split_moorings
from ..rigid import MassProperties, gravity_corrected_hydrostatics
from .protocols import KernelLike, StateSpaceLike, TankLike

__all__ = ["BodyAssembly"]


def _quadratic(value: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    """D2 as given: None, a vector (n,) (the diagonal) or a matrix (n, n)."""
    if value is None:
        return None
    q = v.real_array(value, "quadratic_damping")
    if q.shape == (n,):
        return np.diag(q)
    if q.shape != (n, n):
        raise InputError(f"quadratic_damping: shape {q.shape}, expected ({n},) or ({n}, {n})")
    return q


def _added_mass_inf(value: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    """A(inf) (n, n), symmetrised, or None."""
    if value is None:
        return None
    # A(inf) is symmetric in theory (Newman 1977, sec. 4.17); BEM output carries small
    # asymmetries in the coupling terms, which the time-domain mass matrix must not.
    a = v.real_array(value, "added_mass_inf", (n, n))
    return 0.5 * (a + a.T)


def _pair_tol(value: Any, n: int) -> float:
    try:
        tol = float(value)
    except (TypeError, ValueError):
        raise InputError(f"pair_tol: expected a number, got {value!r}") from None
    if not np.isfinite(tol) or tol < 0:
        raise InputError(f"pair_tol: must be finite and >= 0, got {value}")
    return tol


def _drift(value: Any, n: int) -> str:
    if value not in ("auto", "own", "file"):
        raise InputError(f"drift: expected 'auto', 'own' or 'file', got {value!r}")
    return str(value)


#: The attributes of a built body that may be given a new value (``body.linear_damping =
#: d``), each checked as the constructor checks it; every result that depends on them
#: (prepared systems, drift tables, a fitted realisation) is dropped and remade on next use.
#: Their arrays are read-only, so that an edit in place cannot leave those results stale.
_SETTABLE: dict[str, Any] = {
    "mass": lambda x, n: v.mass_matrix(x, "mass", n),
    "hydrostatics": lambda x, n: v.real_array(x, "hydrostatics", (n, n)),
    "extra_stiffness": lambda x, n: v.real_array(x, "extra_stiffness", (n, n)),
    "added_mass_inf": _added_mass_inf,
    "linear_damping": lambda x, n: v.real_array(x, "linear_damping", (n, n)),
    "quadratic_damping": _quadratic,
    "constant_force": lambda x, n: v.real_array(x, "constant_force", (n,)),
    "pair_tol": _pair_tol,
    "drift": _drift,
}


def _read_only(x: Any) -> Any:
    """Return a read-only copy of an array attribute; None and scalars pass unchanged."""
    if isinstance(x, np.ndarray):
        x = x.copy()
        x.flags.writeable = False
    return x


class BodyAssembly:
    """The parts of a :class:`~fost.body.Body` and the matrices built from them.

    The parameters are :class:`~fost.body.Body`'s.
    """

    def __init__(
        self,
        hydro: HydroData,
        mass: ArrayLike | MassProperties | Sequence[MassProperties] | None = None,
        *,
        hydrostatics: ArrayLike | None = None,
        linear_damping: ArrayLike | None = None,
        quadratic_damping: ArrayLike | None = None,
        damping_ratio: ArrayLike | float | None = None,
        moorings: Sequence[MooringItem] = (),
        connectors: Sequence[Connector] = (),
        tanks: Sequence[TankLike | tuple[TankLike, int]] = (),
        stiffness: ArrayLike | None = None,
        kernel: KernelLike | None = None,
        state_space: StateSpaceLike | None = None,
        added_mass_inf: ArrayLike | None = None,
        pair_tol: float = 1e-3,
        drift: str = "auto",
    ) -> None:
        if not isinstance(hydro, HydroData):
            raise InputError(f"hydro: expected a fost.HydroData, got {type(hydro).__name__}")
        self.hydro = hydro
        n = hydro.n_dof
        self.n = n
        props: tuple[MassProperties, ...] | None = None
        if isinstance(mass, MassProperties):  # one body: no list needed
            mass = [mass]
        if (
            isinstance(mass, Sequence)
            and len(mass) > 0
            and all(isinstance(p, MassProperties) for p in mass)
        ):
            props = tuple(p for p in mass if isinstance(p, MassProperties))
            if len(props) != hydro.n_bodies or n != 6 * hydro.n_bodies:
                raise InputError(
                    f"mass: {len(props)} MassProperties for {hydro.n_bodies} bodies of 6 DOFs"
                )
            blocks = np.zeros((n, n))
            for k, p in enumerate(props):
                blocks[6 * k : 6 * k + 6, 6 * k : 6 * k + 6] = p.matrix()
            m: Any = blocks
        else:
            m = hydro.mass if mass is None else mass
            if m is None:
                raise InputError("mass: not given and the HydroData carries none")
        #: One MassProperties per body when ``mass`` was given that way, else None.
        self.mass_properties = props
        self.mass = v.mass_matrix(m, "mass", n)
        c: Any = hydro.hydrostatics if hydrostatics is None else hydrostatics
        if hydrostatics is None and props is not None:
            c = gravity_corrected_hydrostatics(hydro, props)
        if c is None:
            raise InputError("hydrostatics: not given and the HydroData carries none")
        self.hydrostatics = v.real_array(c, "hydrostatics", (n, n))
        self.extra_stiffness = (
            np.zeros((n, n)) if stiffness is None else v.real_array(stiffness, "stiffness", (n, n))
        )
        ainf = hydro.added_mass_inf if added_mass_inf is None else added_mass_inf
        self.added_mass_inf = _added_mass_inf(ainf, n)
        self.user_linear_damping = (
            np.zeros((n, n))
            if linear_damping is None
            else v.real_array(linear_damping, "linear_damping", (n, n))
        )
        self.quadratic_damping = _quadratic(quadratic_damping, n)
        if n % 6 == 0:
            self.reference_points = np.asarray(hydro.reference_points, dtype=float)
        else:
            self.reference_points = np.zeros((0, 3))
        lines, mats, forces = split_moorings(moorings)
        cats = catenary_lines(moorings)
        if (lines or mats or forces or connectors or tanks or cats) and n % 6 != 0:
            raise InputError("moorings/connectors/tanks need 6 DOFs per body")
        self.mooring_lines: tuple[MooringLine, ...] = tuple(lines)
        self._line_tuples = [ln.core_tuple(self.reference_points) for ln in lines]
        for k, cat in cats:
            self._body_slice(cat.body, f"moorings[{k}] ({cat.label(k)})")
            cat.check(self.reference_points[cat.body], depth=hydro.depth, index=k)
        #: The catenary lines, in the order given.
        self.catenary_lines: tuple[CatenaryLine, ...] = tuple(c for _, c in cats)
        self._cat_tuples = [c.core_tuple() for c in self.catenary_lines]
        # Output columns: the core puts springs first, then catenaries.
        kinds = [
            isinstance(m, CatenaryLine)
            for m in moorings
            if isinstance(m, MooringLine | CatenaryLine)
        ]
        spring_k, cat_k = iter(range(len(lines))), iter(range(len(lines), len(kinds)))
        self.line_order: tuple[int, ...] = tuple(
            next(cat_k) if c else next(spring_k) for c in kinds
        )
        pos = [k for k, m in enumerate(moorings) if isinstance(m, MooringLine | CatenaryLine)]
        #: Names of the lines in outputs (``line<k>`` by their position in ``moorings``
        #: unless named), and their minimum breaking loads (NaN where not given).
        self.line_names: tuple[str, ...] = tuple(
            m.label(k) if isinstance(m, CatenaryLine) else f"line{k}"
            for k, m in ((k, moorings[k]) for k in pos)
        )
        self.line_mbl = np.array(
            [getattr(moorings[k], "mbl", None) or np.nan for k in pos], dtype=float
        )
        self.connectors: tuple[Connector, ...] = tuple(connectors)
        for k, cn in enumerate(self.connectors):
            if not isinstance(cn, Connector):
                raise InputError(f"connectors[{k}]: expected fost.Connector")
        self._conn_tuples = [cn.core_tuple(self.reference_points) for cn in self.connectors]
        self.mooring_matrix = np.zeros((n, n))
        self.constant_force = np.zeros(n)
        for mat in mats:
            sl = self._body_slice(mat.body, "moorings")
            self.mooring_matrix[sl, sl] += mat.matrix
        for cf in forces:
            sl = self._body_slice(cf.body, "moorings")
            self.constant_force[sl] += cf.force
        self.tanks: tuple[tuple[TankLike, int], ...] = tuple(
            (t, 0) if isinstance(t, TankLike) else (t[0], int(t[1])) for t in tanks
        )
        for k, (t, bi) in enumerate(self.tanks):
            if not isinstance(t, TankLike):
                raise InputError(f"tanks[{k}]: {type(t).__name__} does not follow fost.TankLike")
            self._body_slice(bi, "tanks")
        self.pair_tol = _pair_tol(pair_tol, n)
        self._kernel = kernel
        self._state_space = state_space
        # a realisation given by the user is kept when the body's matrices change; a fitted one
        # (weighted by the body's response) is refitted
        self._state_space_given = state_space is not None
        # the prepared Rust systems (fost.body.time_domain), a cache
        self._prepared: dict[tuple, Any] = {}
        self.linear_damping = self.user_linear_damping + self._ratio_damping(damping_ratio)
        #: Source of :meth:`drift_table`: ``"auto"``, ``"own"`` or ``"file"`` (see ``drift``).
        self.drift = _drift(drift, n)
        self._drift_cache: dict[float, NDArray[np.float64]] = {}
        self._drift_warned = False
        for name in (*_SETTABLE, "mooring_matrix", "reference_points", "user_linear_damping"):
            object.__setattr__(self, name, _read_only(getattr(self, name)))
        self._built = True

    def __setattr__(self, name: str, value: Any) -> None:
        """Check a new value of a settable attribute and drop what depended on the old one.

        The attributes of :data:`_SETTABLE` take a new value checked as the constructor
        checks it; the others that the constructor set (the data, moorings, connectors,
        tanks and what follows from them) are fixed: build a new :class:`~fost.Body`.
        """
        if name.startswith("_") or not self.__dict__.get("_built", False):
            object.__setattr__(self, name, value)
        elif name in _SETTABLE:
            object.__setattr__(self, name, _read_only(_SETTABLE[name](value, self.n)))
            if name == "mass":
                # the MassProperties the body was built from no longer describe it
                object.__setattr__(self, "mass_properties", None)
            self._prepared.clear()
            self._drift_cache.clear()
            if not self._state_space_given:
                self._state_space = None
        elif name in self.__dict__:
            raise InputError(
                f"Body.{name}: fixed when the body is built (settable: "
                f"{', '.join(_SETTABLE)}); build a new fost.Body for other changes"
            )
        else:
            object.__setattr__(self, name, value)  # the user's own annotations

    # ------------------------------------------------------------------ helpers
    def _body_slice(self, body: int, field: str) -> slice:
        if not 0 <= body < self.hydro.n_bodies:
            raise InputError(f"{field}: body index {body} out of range")
        return slice(6 * body, 6 * body + 6)

    @property
    def line_stiffness(self) -> NDArray[np.float64]:
        """Linear stiffness (n, n) of the mooring lines at the reference position."""
        return self.mooring_stiffness_at(None)

    def mooring_stiffness_at(self, offset: ArrayLike | None = None) -> NDArray[np.float64]:
        """Linear stiffness -dF/dx (n, n) of the mooring lines about the displacement ``offset``.

        ``offset`` (n,) in m, rad (the reference position when None): e.g. the mean position
        under a mean drift force (:meth:`mean_offset`). Catenaries are linearised by the
        analytic Jacobian of their exact force (:meth:`CatenaryLine.stiffness`), springs by
        central differences of theirs (the time domain's forces).
        """
        if not self._line_tuples and not self._cat_tuples:
            return np.zeros((self.n, self.n))
        if offset is None and not self._cat_tuples:
            return _core.mooring_stiffness(self._line_tuples, self.reference_points, self.n)
        x = np.zeros(self.n) if offset is None else v.real_array(offset, "offset", (self.n,))
        return _core.mooring_lines_stiffness(
            self._line_tuples, self._cat_tuples, self.reference_points, [float(e) for e in x]
        )

    def mooring_force(
        self, offset: ArrayLike | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Generalised force (n,) of the mooring lines at ``offset`` and each line's state.

        The state is (n_lines, 4): fairlead tension, anchor tension, vertical force on the
        anchor (> 0: uplift) (N) and laid length (m), lines in the order given.
        """
        x = np.zeros(self.n) if offset is None else v.real_array(offset, "offset", (self.n,))
        if not self._line_tuples and not self._cat_tuples:
            return np.zeros(self.n), np.zeros((0, 4))
        lines = _core.mooring_lines_force(
            self._line_tuples, self._cat_tuples, self.reference_points, [float(e) for e in x]
        )
        state = np.column_stack([lines.tension, lines.anchor_tension, lines.uplift, lines.laid])
        return lines.force, state[list(self.line_order)]

    def mean_offset(
        self, mean_force: ArrayLike | None = None, *, tol: float = 1e-9, max_iter: int = 100
    ) -> NDArray[np.float64]:
        """Return the static equilibrium displacement (n,) under a mean force and the moorings.

        Solves ``C x = F_lines(x) + F_mean + F_const`` (C: hydrostatics, extra stiffness and
        mooring matrices) by Newton's method with the lines' exact force and stiffness; the
        time domain settles there in calm water. ``mean_force`` (n,) is e.g. the mean wave
        drift force; zero by default.
        """
        n = self.n
        f = np.zeros(n) if mean_force is None else v.real_array(mean_force, "mean_force", (n,))
        f = f + self.constant_force
        c = self.hydrostatics + self.extra_stiffness + self.mooring_matrix + self._tank_restoring()
        x = np.zeros(n)
        scale = max(1.0, float(np.abs(f).max()), float(np.abs(self.mooring_force(x)[0]).max()))
        for _ in range(max_iter):
            r = c @ x - self.mooring_force(x)[0] - f
            if np.abs(r).max() <= tol * scale:
                return x
            k = c + self.mooring_stiffness_at(x)
            try:
                dx = np.linalg.solve(k, -r)
            except np.linalg.LinAlgError as err:
                raise InputError(
                    "mean_offset: the restoring (hydrostatics + moorings) is "
                    "singular, so there is no static equilibrium"
                ) from err
            x = x + dx
        raise InputError(
            f"mean_offset: no static equilibrium found in {max_iter} Newton "
            f"iterations (residual {np.abs(r).max():.3g} N); the moorings may "
            "not hold the mean force"
        )

    @property
    def connector_linearisation(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Linear stiffness and damping (n, n) of the connectors at the reference position."""
        if not self._conn_tuples:
            return np.zeros((self.n, self.n)), np.zeros((self.n, self.n))
        return _core.connector_linearisation(self._conn_tuples, self.reference_points, self.n)

    @property
    def total_stiffness(self) -> NDArray[np.float64]:
        """Hydrostatics + extra stiffness + mooring matrices + linearised lines and connectors."""
        return (
            self.hydrostatics
            + self.extra_stiffness
            + self.mooring_matrix
            + self.line_stiffness
            + self.connector_linearisation[0]
        )

    def _tank_restoring(self) -> NDArray[np.float64]:
        c = np.zeros((self.n, self.n))
        for tank, b in self.tanks:
            s = self._body_slice(b, "tanks")
            c[s, s] += tank.restoring(reference_point=self.reference_points[b], g=self.hydro.g)
        return c

    def _tank_added_mass(self, w: NDArray[np.float64]) -> NDArray[np.complex128]:
        a = np.zeros((w.size, self.n, self.n), complex)
        for tank, b in self.tanks:
            s = self._body_slice(b, "tanks")
            a[:, s, s] += tank.added_mass(
                w, reference_point=self.reference_points[b], g=self.hydro.g
            )
        return a

    def _ratio_damping(self, ratio: ArrayLike | float | None) -> NDArray[np.float64]:
        n = self.n
        if ratio is None:
            return np.zeros((n, n))
        z = np.broadcast_to(np.asarray(ratio, dtype=float), (n,)).copy()
        v.real_array(z, "damping_ratio", (n,))
        if (z < 0).any():
            raise InputError("damping_ratio: must be >= 0")
        hd = self.hydro
        c = np.diag(self.total_stiffness + self._tank_restoring())
        out = np.zeros((n, n))
        for i in np.flatnonzero(z):
            if c[i] <= 0:
                raise InputError(
                    f"damping_ratio: DOF {hd.dof_names[i]} has no restoring stiffness, so no "
                    "natural frequency; give its damping as linear_damping"
                )
            wn = np.sqrt(c[i] / (self.mass[i, i] + hd.added_mass[0, i, i]))
            for _ in range(100):
                wc = float(np.clip(wn, hd.omega[0], hd.omega[-1]))
                a = float(np.interp(wc, hd.omega, hd.added_mass[:, i, i]))
                a += float(self._tank_added_mass(np.array([wc]))[0, i, i].real)
                new = np.sqrt(c[i] / (self.mass[i, i] + a))
                if abs(new - wn) < 1e-12 * new:
                    break
                wn = new
            # Thesis eq. 4.12: critical damping C_r = 2 (m + A) w_n.
            out[i, i] = z[i] * 2.0 * (self.mass[i, i] + a) * wn
        return out

    def __getstate__(self) -> dict[str, Any]:
        # The prepared Rust systems are a cache; workers of a sweep prepare their own.
        state = dict(self.__dict__)
        state["_prepared"] = {}
        return state

    def __repr__(self) -> str:
        return (
            f"Body({self.hydro.n_bodies} bod{'y' if self.hydro.n_bodies == 1 else 'ies'}, "
            f"{self.n} DOF, {len(self.mooring_lines) + len(self.catenary_lines)} lines, "
            f"{len(self.connectors)} "
            f"connectors, {len(self.tanks)} tanks)"
        )
