"""Floating bodies for the time and frequency domains: :class:`Body` and the tank protocol.

A :class:`Body` gathers one or several hulls (from multi-body BEM data, with their
hydrodynamic coupling), their mass, hydrostatics, viscous damping, moorings, connectors and
internal tanks. It gives the frequency-domain RAO (:meth:`Body.rao`) and prepares the Rust
time-domain system (:meth:`Body.prepare`, used by :func:`fost.simulate`).

Augmented coordinates (extension point for tanks)
-------------------------------------------------
The time-domain system integrates ``y = [x (n hull DOFs), q (m extra coordinates)]`` with constant
mass, linear damping and stiffness matrices of size n + m; radiation, excitation, moorings,
connectors and quadratic damping act on ``x`` only. A tank (any object following
:class:`TankLike`) contributes ``tank.modal_system(reference_point=..., g=...) -> (M, D, K)``, each
(6 + m_t, 6 + m_t): the top-left 6x6 blocks add to its body's, the rest appends m_t coordinates.
In the frequency domain the tank's complete liquid load enters as
``-w^2 a_tank(w) x + C_tank x`` (``tank.added_mass(omega, ...)``, ``tank.restoring(...)``).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, tank_models
from . import _validate as v
from ._interp import interp_omega
from .catenary import CatenaryLine
from .errors import InputError
from .hydro import HydroData
from .mooring import Connector, MooringItem, MooringLine, catenary_lines, split_moorings
from .rigid import MassProperties, gravity_corrected_hydrostatics

__all__ = ["Body", "KernelLike", "StateSpaceLike", "TankLike"]


@runtime_checkable
class TankLike(Protocol):
    """What :class:`Body` needs from an internal tank (implemented by the sloshing models).

    All matrices are about the body's reference point, DOFs surge..yaw, SI units.
    """

    @property
    def mass(self) -> float:
        """Liquid mass (kg)."""
        ...

    def modal_system(
        self, *, reference_point: NDArray[np.float64], g: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Mass, damping, stiffness (6 + m, 6 + m) of the liquid: hull block + m modes."""
        ...

    def added_mass(
        self, omega: NDArray[np.float64], *, reference_point: NDArray[np.float64], g: float
    ) -> NDArray[np.float64]:
        """Liquid load as an added mass (n_omega, 6, 6) in kg, kg m, kg m^2.

        Complex where the tank's modes are damped: the load is ``w^2 a(w) x``, so the imaginary
        part acts as a damping ``-w Im a(w)``.
        """
        ...

    def restoring(self, *, reference_point: NDArray[np.float64], g: float) -> NDArray[np.float64]:
        """Restoring (6, 6) of the liquid load in the frequency domain."""
        ...

    def frozen(self) -> TankLike:
        """Return the same liquid as a rigid mass (m = 0 extra coordinates)."""
        ...


class KernelLike(Protocol):
    """A retardation kernel: ``t`` (n_t,) uniform from 0 (s), ``values`` (n_t, n, n) (N/m)."""

    @property
    def t(self) -> NDArray[np.float64]:
        """Sample times (s)."""
        ...

    @property
    def values(self) -> NDArray[np.float64]:
        """K(t) (n_t, n, n) in N/m (force in DOF i per velocity of DOF j)."""
        ...


class StateSpaceLike(Protocol):
    """A radiation realisation z' = a z + b v, mu = c z + d v."""

    @property
    def a(self) -> NDArray[np.float64]:
        """State matrix (nz, nz)."""
        ...

    @property
    def b(self) -> NDArray[np.float64]:
        """Input matrix (nz, n)."""
        ...

    @property
    def c(self) -> NDArray[np.float64]:
        """Output matrix (n, nz)."""
        ...

    @property
    def d(self) -> NDArray[np.float64]:
        """Feed-through (n, n)."""
        ...


@dataclass(frozen=True)
class _Prepared:
    system: Any
    n: int
    m: int
    coordinate_names: tuple[str, ...]
    #: Column of the core's line outputs (springs, then catenaries) for each line in the
    #: order the moorings were given.
    line_order: tuple[int, ...] = ()
    added_mass_inf: Any = None
    #: The wave-drift damping (n, n) folded into the linear damping (``fost.slow_drift``), or
    #: None; reported apart as the force ``wave_drift_damping``.
    drift_damping: Any = None


class Body:
    """One floating body, or several with their hydrodynamic coupling.

    Parameters
    ----------
    hydro
        Frequency-domain coefficients (n DOFs, 6 per body).
    mass
        Rigid-body mass matrix (n, n) about the reference points; defaults to ``hydro.mass``.
        Or one :class:`~fost.MassProperties` per body (a single one, unwrapped, for one
        body; mass, centre of gravity relative to the
        body's reference point, inertia about G): the mass matrix is then built with its
        ``m z_G`` coupling terms (:meth:`MassProperties.matrix`), and the default
        hydrostatics get the gravity terms of these centres of gravity in place of those the
        data were computed with (:func:`fost.gravity_corrected_hydrostatics`).
    hydrostatics
        Hydrostatic + gravity restoring C (n, n) about the reference points, used as given;
        defaults to ``hydro.hydrostatics`` (gravity-corrected when ``mass`` is a sequence of
        :class:`~fost.MassProperties`).
    linear_damping
        Additional linear (viscous) damping D1 (n, n) in N s/m, N m s.
    quadratic_damping
        D2 as a vector (n,) or matrix (n, n): F_i = -sum_j D2_ij |x'_j| x'_j (N s^2/m^2 ...).
    damping_ratio
        Viscous damping as a fraction of critical per DOF (n,) (or a scalar for all),
        added to D1 as ``zeta_i C_r,i`` with ``C_r = 2 (m + A(w_n)) w_n`` (thesis eq. 4.12),
        ``w_n^2 = C_ii / (m_ii + A_ii(w_n))`` with the moorings' linear stiffness included.
        A DOF without stiffness must have ratio 0.
    moorings
        :class:`~fost.MooringLine`, :class:`~fost.MooringStiffness`, :class:`~fost.ConstantForce`.
    connectors
        :class:`~fost.Connector` items between bodies.
    tanks
        Internal tanks (:class:`TankLike`), each on body 0 or given as ``(tank, body_index)``.
    stiffness
        Additional linear stiffness (n, n), e.g. a global mooring matrix.
    kernel
        Retardation kernel (:class:`KernelLike`); computed with ``fost.retardation`` when needed
        and not given.
    state_space
        Radiation realisation (:class:`StateSpaceLike`); fitted with ``fost.fit_state_space``
        when needed and not given.
    added_mass_inf
        A(inf) (n, n); defaults to ``hydro.added_mass_inf``.
    pair_tol
        The convolution skips kernel pairs with max|K_ij| < pair_tol sqrt(max|K_ii| max|K_jj|):
        BEM data of symmetric hulls carry coupling pairs at 1e-6..1e-3 of the diagonal that are
        numerical noise (``Kernel.significant`` uses the same rule; the state-space fit drops
        pairs below 1e-2). 0 keeps every pair that is not exactly zero.
    drift
        Which mean wave drift coefficients :meth:`drift_table` (and so the time domain) uses:
        ``"own"``: the body's own far-field drift (:func:`fost.drift_coefficients`, from the
        data's Kochin functions and this body's RAO, so tanks, moorings and damping count);
        ``"file"``: the data's ``drift`` table, which holds for the motions of the BEM run that
        wrote it; ``"auto"`` (default): ``"own"`` when the data hold Kochin functions, else
        ``"file"``, with a warning (once per body) when this body differs from a free hull of
        the data's mass and hydrostatics (tanks, moorings, extra stiffness or damping).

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
        if ainf is not None:
            # A(inf) is symmetric in theory (Newman 1977, sec. 4.17); BEM output carries small
            # asymmetries in the coupling terms, which the time-domain mass matrix must not.
            ainf = v.real_array(ainf, "added_mass_inf", (n, n))
            ainf = 0.5 * (ainf + ainf.T)
        self.added_mass_inf = ainf
        self.user_linear_damping = (
            np.zeros((n, n))
            if linear_damping is None
            else v.real_array(linear_damping, "linear_damping", (n, n))
        )
        if quadratic_damping is None:
            self.quadratic_damping = None
        else:
            q = v.real_array(quadratic_damping, "quadratic_damping")
            if q.shape == (n,):
                q = np.diag(q)
            elif q.shape != (n, n):
                raise InputError(
                    f"quadratic_damping: shape {q.shape}, expected ({n},) or ({n}, {n})"
                )
            self.quadratic_damping = q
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
        if not np.isfinite(pair_tol) or pair_tol < 0:
            raise InputError(f"pair_tol: must be finite and >= 0, got {pair_tol}")
        self.pair_tol = float(pair_tol)
        self._kernel = kernel
        self._state_space = state_space
        self._prepared: dict[tuple, _Prepared] = {}
        self.linear_damping = self.user_linear_damping + self._ratio_damping(damping_ratio)
        if drift not in ("auto", "own", "file"):
            raise InputError(f"drift: expected 'auto', 'own' or 'file', got {drift!r}")
        #: Source of :meth:`drift_table`: ``"auto"``, ``"own"`` or ``"file"`` (see ``drift``).
        self.drift = drift
        self._drift_cache: dict[float, NDArray[np.float64]] = {}
        self._drift_warned = False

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
        g, st = _core.mooring_lines_force(
            self._line_tuples, self._cat_tuples, self.reference_points, [float(e) for e in x]
        )
        return np.asarray(g), np.asarray(st)[list(self.line_order)]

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

    # ------------------------------------------------------------------ frequency domain
    def rao(
        self,
        omega: ArrayLike | None = None,
        heading: float = 0.0,
        *,
        mean_offset: ArrayLike | None = None,
    ) -> NDArray[np.complex128]:
        """Frequency-domain RAO (n_omega, n) with moorings, linear damping and tanks.

        Solves ``[-w^2 (M + A(w) + a_tank(w)) + i w (B(w) + D1) + C + K_moor + C_tank] x = X``
        (thesis eq. 2.40; Faltinsen 1990 eq. 2.88), with ``K_moor`` the exact linearisation of
        the mooring lines (springs and catenaries: :meth:`mooring_stiffness_at`) about the
        reference position, or about ``mean_offset`` when given (e.g. the drift-displaced
        mean position, :meth:`mean_offset`), plus any mooring matrices, and ``D1`` the
        linear damping including ``damping_ratio``. Quadratic damping is not included.

        Parameters
        ----------
        omega
            Frequencies in rad/s (within the data's range, any order); the data's own by
            default.
        heading
            Wave heading in radians (interpolated between the data's headings).
        mean_offset
            Displacement (n,) (m, rad) about which the mooring lines are linearised; the
            reference position by default.

        Returns
        -------
        numpy.ndarray
            Complex motion per unit wave amplitude (m/m, rad/m), ``x(t) = Re[RAO a e^{iwt}]``.

        """
        hd = self.hydro
        if hd.excitation is None:
            raise InputError("excitation: the HydroData has no excitation force; RAOs need one")
        if omega is not None:
            w_in = v.real_array(np.atleast_1d(omega), "omega", (None,))
            order = np.argsort(w_in)
            if np.unique(w_in).size == w_in.size and (np.diff(w_in) < 0).any():
                out = np.empty((w_in.size, self.n), complex)
                out[order] = self.rao(w_in[order], heading, mean_offset=mean_offset)
                return out
        if omega is None:
            w = hd.omega
            a, b = hd.added_mass, hd.damping
        else:
            w = v.frequencies(np.atleast_1d(omega), "omega")
            if w[0] < hd.omega[0] or w[-1] > hd.omega[-1]:
                raise InputError(
                    f"omega: {w[0]:.4g}..{w[-1]:.4g} rad/s leaves the data's range "
                    f"{hd.omega[0]:.4g}..{hd.omega[-1]:.4g} rad/s"
                )
            a, b = interp_omega(w, hd.omega, hd.added_mass), interp_omega(w, hd.omega, hd.damping)
        x = self.excitation_at(w, heading)
        at = self._tank_added_mass(w)
        # A complex tank added mass: w^2 (a_r + i a_i) x = w^2 a_r x - i w (-w a_i) x.
        a = a + at.real
        b = b - w[:, None, None] * at.imag
        c = self.total_stiffness + self._tank_restoring()
        if mean_offset is not None:
            c = c - self.line_stiffness + self.mooring_stiffness_at(mean_offset)
        d = self.linear_damping + self.connector_linearisation[1]
        return _core.rao(
            np.ascontiguousarray(w),
            self.mass,
            np.ascontiguousarray(a),
            np.ascontiguousarray(b),
            d,
            np.ascontiguousarray(c),
            np.ascontiguousarray(x),
        )

    def excitation_table(self, heading: float) -> NDArray[np.complex128]:
        """Excitation X(w) (n_w, n) at ``heading`` (rad), linear between the data's headings."""
        hd = self.hydro
        if hd.excitation is None or hd.headings is None:
            raise InputError("excitation: the HydroData has no excitation force")
        return _heading_interp(hd.headings, hd.excitation, heading, "excitation")

    def drift_source(self) -> str | None:
        """Where :meth:`drift_table` takes the drift from: ``"own"``, ``"file"`` or None."""
        from .far_field import has_kochin

        if self.drift == "own" or (self.drift == "auto" and has_kochin(self.hydro)):
            return "own"
        return "file" if self.hydro.drift is not None else None

    def differences_from_bem(self) -> list[str]:
        """List what makes this body's motions differ from those of its data's BEM run.

        The data's ``drift`` (near- or far-field, from the code that wrote it) assumes the
        motions of a free hull with the data's mass and hydrostatics; each item names one thing
        this body adds (empty when it adds none, or when the data give no mass to compare).
        """
        hd = self.hydro
        out = []
        if self.tanks:
            out.append(f"{len(self.tanks)} tank(s)")
        if self.mooring_lines or self.mooring_matrix.any() or self.extra_stiffness.any():
            out.append("moorings or extra stiffness")
        if self.connectors:
            out.append("connectors")
        if self.linear_damping.any():
            out.append("linear or ratio damping")
        if hd.mass is not None and not np.allclose(self.mass, hd.mass, rtol=1e-6, atol=0):
            out.append("a mass matrix other than the data's")
        if hd.hydrostatics is not None and not np.allclose(
            self.hydrostatics, hd.hydrostatics, rtol=1e-6, atol=0
        ):
            out.append("hydrostatics other than the data's")
        return out

    def drift_table(self, heading: float) -> NDArray[np.float64] | None:
        """Mean drift force per amplitude squared (n_w, n) at ``heading`` on ``hydro.omega``.

        From :meth:`drift_source`: the body's own far-field drift (surge, sway and yaw columns,
        equal to :func:`fost.drift_coefficients`; heave, roll and pitch 0, the far field gives
        none), computed once per heading; or the data's ``drift`` (linear between headings);
        None when neither exists. A regular wave of amplitude A gives the mean load ``A^2 D``.
        """
        hd = self.hydro
        source = self.drift_source()
        if source == "own":
            key = round(float(heading), 12)
            if key not in self._drift_cache:
                from .far_field import FAR_FIELD_DOFS, far_field_drift_table

                table = np.zeros((hd.omega.size, self.n))
                table[:, list(FAR_FIELD_DOFS)] = far_field_drift_table(self, heading)
                self._drift_cache[key] = table
            return self._drift_cache[key].copy()
        if source is None or hd.headings is None or hd.drift is None:
            return None
        if self.drift == "auto" and not self._drift_warned:
            diff = self.differences_from_bem()
            if diff:
                self._drift_warned = True
                warnings.warn(
                    "drift: the data hold no Kochin functions, so the mean drift is the file's, "
                    "which assumes the motions of the BEM run that wrote it; this body adds "
                    + ", ".join(diff)
                    + ". Regenerate the data with Kochin functions for the "
                    "body's own drift, or pass drift='file' to accept the file's",
                    stacklevel=2,
                )
        return _heading_interp(hd.headings, hd.drift, heading, "drift").real

    def excitation_at(self, w: NDArray[np.float64], heading: float) -> NDArray[np.complex128]:
        """Excitation (n_w', n) interpolated to frequencies ``w`` (zero above the data)."""
        x = self.excitation_table(heading)
        return _core.interpolate_transfer(
            self.hydro.omega, np.ascontiguousarray(x), np.ascontiguousarray(w, dtype=float)
        )

    # ------------------------------------------------------------------ time domain
    @property
    def kernel(self) -> KernelLike:
        """The retardation kernel (computed on first use with ``fost.retardation``)."""
        if self._kernel is None:
            from .kernel import retardation

            t = np.arange(0.0, 60.0 + 1e-9, 0.05)
            kern: KernelLike = retardation(self.hydro, t)
            self._kernel = kern
            return kern
        return self._kernel

    @property
    def state_space(self) -> StateSpaceLike:
        """The radiation realisation (fitted on first use with ``fost.fit_state_space``)."""
        if self._state_space is None:
            from .kernel import Kernel
            from .statespace import fit_state_space

            kern = self.kernel
            if not isinstance(kern, Kernel):
                raise InputError(
                    "state_space: fost.fit_state_space fits a fost.Kernel; with "
                    "another kernel= pass state_space= as well"
                )
            # shared poles, with the error weighted by this body's own response
            ss: StateSpaceLike = fit_state_space(
                kern, body_matrices=self.augmented_matrices("modal")
            )
            self._state_space = ss
            return ss
        return self._state_space

    def mass_with_added_inf(self) -> NDArray[np.float64]:
        """M + A_inf (n, n)."""
        if self.added_mass_inf is None:
            raise InputError("added_mass_inf: not given and the HydroData carries none")
        return self.mass + self.added_mass_inf

    def augmented_matrices(self, tank_model: str = "modal") -> tuple[NDArray[np.float64], ...]:
        """Mass, linear damping and stiffness of ``y = [x, q]`` (n + m each) for the run.

        ``tank_model="modal"`` appends each tank's modal coordinates; ``"frozen"`` uses each
        tank's rigid equivalent (``tank.frozen()``, m = 0); ``"kernel"`` keeps only the impulsive
        inertia and the complete restoring (the memory is the periodic kernel load of
        :meth:`prepare`). See :mod:`fost.tank_models`.
        """
        model = tank_models.resolve(tank_model)
        n = self.n
        blocks = []
        for tank, b in self.tanks:
            mt, dt_, kt = model.system(
                tank, reference_point=self.reference_points[b], g=self.hydro.g
            )
            blocks.append((b, mt, dt_, kt))
        m_extra = sum(mt.shape[0] - 6 for _, mt, _, _ in blocks)
        size = n + m_extra
        mm, dd, kk = (np.zeros((size, size)) for _ in range(3))
        mm[:n, :n] = self.mass_with_added_inf()
        dd[:n, :n] = self.linear_damping
        kk[:n, :n] = self.hydrostatics + self.extra_stiffness + self.mooring_matrix
        off = n
        for b, mt, dt_, kt in blocks:
            mq = mt.shape[0] - 6
            for name, mat in (("mass", mt), ("damping", dt_), ("stiffness", kt)):
                if mat.shape != (6 + mq, 6 + mq):
                    raise InputError(f"tanks: modal_system {name} has shape {mat.shape}")
            idx = np.r_[6 * b : 6 * b + 6, off : off + mq]
            for big, mat in ((mm, mt), (dd, dt_), (kk, kt)):
                big[np.ix_(idx, idx)] += mat
            off += mq
        return mm, dd, kk

    def natural_periods(self, tank_model: str = "modal") -> NDArray[np.float64]:
        """Undamped natural periods (s) of the linearised system with A_inf, ascending."""
        import scipy.linalg

        mm, _, kk = self.augmented_matrices(tank_model)
        n = self.n
        kk = kk.copy()
        kk[:n, :n] += self.line_stiffness + self.connector_linearisation[0]
        ev = scipy.linalg.eigh(0.5 * (kk + kk.T), mm, eigvals_only=True)
        ev = ev[ev > 1e-12 * max(1.0, float(np.abs(ev).max()))]
        return np.sort(2 * np.pi / np.sqrt(ev))

    def prepare(
        self,
        dt: float,
        *,
        radiation: str = "convolution",
        kernel_length: float | None = None,
        tank_model: str = "modal",
        block: int | None = None,
        wave_period: float | None = None,
        drift_damping: NDArray[np.float64] | None = None,
        external: Any = None,
        catenaries: bool = True,
    ) -> _Prepared:
        """Prepare (and cache) the Rust system for time step ``dt``: prepare once, run many.

        ``wave_period``: the period of the regular wave, required by a periodic tank model
        (``tank_model="kernel"``, :mod:`fost.tank_models`), whose runs start from their periodic
        steady state (``system.starts_periodic``); ignored by the others.
        ``drift_damping`` (n, n): a sea's wave-drift damping (``fost.slow_drift``), added to
        the linear damping of the run.
        ``external``: a ``fost._core.ExternalLoad`` (a MoorDyn model, ``fost.moordyn``) added
        to the system, and ``catenaries=False`` leaves the quasi-static catenaries out (their
        dynamic lines replace them); such systems are not cached.
        """
        dt = v.positive(dt, "dt")
        model = tank_models.resolve(tank_model)
        # the tanks' periodic kernel load: its runs start from their periodic steady state
        periodic = model.periodic and bool(self.tanks)
        if not periodic:
            wave_period = None  # only the periodic load depends on it
        elif wave_period is None:
            raise model.needs_period()
        if periodic and radiation == "state_space":
            raise InputError(
                f"radiation: tank_model={model.name!r} takes the radiation memory as the "
                "retardation kernel folded over the wave period: use "
                "radiation='convolution' or 'none'"
            )
        wdd = None if drift_damping is None else np.asarray(drift_damping, dtype=float)
        key = (
            dt,
            radiation,
            kernel_length,
            tank_model,
            block,
            wave_period,
            None if wdd is None else wdd.tobytes(),
        )
        cached = external is None and catenaries
        if cached and key in self._prepared:
            return self._prepared[key]
        periods = self.natural_periods(tank_model)
        if periods.size and dt > periods[0] / 10:
            warnings.warn(
                f"dt = {dt} s is coarse for the shortest natural period {periods[0]:.4g} s "
                "(fewer than 10 steps per period: RK4 phase error above 0.1 % per radian)",
                stacklevel=3,
            )
        mm, dd, kk = self.augmented_matrices(tank_model)
        if wdd is not None:
            dd[: self.n, : self.n] += wdd
        kwargs: dict[str, Any] = {}
        if radiation == "convolution" and periodic:
            pass  # the radiation kernel is folded into the periodic load below
        elif radiation == "convolution":
            k = self.kernel
            kwargs.update(
                kernel_t=np.ascontiguousarray(k.t, dtype=float),
                kernel_values=np.ascontiguousarray(k.values, dtype=float),
                kernel_length=kernel_length,
                block=block,
                pair_rtol=max(self.pair_tol, 1e-14),
            )
        elif radiation == "state_space":
            s = self.state_space
            kwargs.update(
                ss_a=np.ascontiguousarray(s.a, dtype=float),
                ss_b=np.ascontiguousarray(s.b, dtype=float),
                ss_c=np.ascontiguousarray(s.c, dtype=float),
                ss_d=np.ascontiguousarray(s.d, dtype=float),
            )
        elif radiation != "none":
            raise InputError(
                f"radiation: expected 'convolution', 'state_space' or 'none', got {radiation!r}"
            )
        # --- sloshing: the thesis's kernel model as a periodic two-sided convolution
        if periodic:
            assert wave_period is not None  # checked above
            kp = None
            for tank, b in self.tanks:
                kt = model.periodic_kernel(
                    tank, wave_period, dt, reference_point=self.reference_points[b], g=self.hydro.g
                )
                if kp is None:
                    kp = np.zeros((kt.shape[0], self.n, self.n))
                kp[:, 6 * b : 6 * b + 6, 6 * b : 6 * b + 6] += kt
            assert kp is not None  # self.tanks is not empty
            if radiation == "convolution":
                # The causal radiation memory of a periodic motion over one period (eq. P3 of
                # fost_core::slosh::periodic), so that the whole history is one period long.
                k = self.kernel
                sel = (
                    slice(None)
                    if kernel_length is None
                    else np.asarray(k.t) <= float(kernel_length) * (1 + 1e-12)
                )
                kp = kp + np.asarray(
                    _core.slosh_fold_causal(
                        np.ascontiguousarray(np.asarray(k.t, dtype=float)[sel]),
                        np.ascontiguousarray(np.asarray(k.values, dtype=float)[sel]),
                        wave_period,
                        dt,
                    )
                )
            kwargs["periodic_kernel"] = np.ascontiguousarray(kp)
        system = _core.CumminsSystem(
            n=self.n,
            mass=mm,
            damping=dd,
            stiffness=kk,
            dt=dt,
            quadratic_damping=self.quadratic_damping,
            origins=np.ascontiguousarray(self.reference_points)
            if len(self.reference_points)
            else None,
            springs=self._line_tuples,
            catenaries=self._cat_tuples if catenaries else [],
            connectors=self._conn_tuples,
            constant_force=self.constant_force,
            external=external,
            **kwargs,
        )
        # sloshing: tanks name their modal coordinates (e.g. tank0_x1, tank0_yaw12).
        extra: list[str] = []
        for ti, (tank, b) in enumerate(self.tanks):
            m_t = (
                model.system(tank, reference_point=self.reference_points[b], g=self.hydro.g)[
                    0
                ].shape[0]
                - 6
            )
            if m_t == 0:
                continue  # no coordinates of its own (frozen, kernel)
            own = getattr(tank, "coordinate_names", None)
            own_names = list(own()) if own is not None else []
            extra += (
                [f"tank{ti}_{nm}" for nm in own_names]
                if len(own_names) == m_t
                else [f"tank{ti}_q{i}" for i in range(m_t)]
            )
        if len(extra) != mm.shape[0] - self.n:
            extra = [f"tank_q{k}" for k in range(mm.shape[0] - self.n)]
        names = tuple(self.hydro.dof_names) + tuple(extra)
        prep = _Prepared(
            system, self.n, mm.shape[0] - self.n, names, self.line_order, self.added_mass_inf, wdd
        )
        if cached:
            self._prepared[key] = prep
        return prep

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


def _heading_interp(
    headings: NDArray[np.float64], table: NDArray[Any], heading: float, field: str
) -> NDArray[np.complex128]:
    """Linear interpolation of table (n_w, n_h, n) in heading (periodic over 2 pi)."""
    heading = v.angle(heading, "heading")
    h = np.asarray(headings, dtype=float)
    d = np.angle(np.exp(1j * (h - heading)))
    k = int(np.argmin(np.abs(d)))
    if abs(d[k]) < 1e-9 or h.size == 1:
        if abs(d[k]) > 1e-6:
            raise InputError(
                f"heading: {heading} rad is not covered by the {field} data "
                f"(headings {np.round(h, 6).tolist()} rad)"
            )
        return np.asarray(table[:, k, :], dtype=complex)
    order = np.argsort(h)
    hs = h[order]
    x = (heading - hs[0]) % (2 * np.pi) + hs[0]
    j = int(np.searchsorted(hs, x))
    if j == 0 or j == hs.size:
        raise InputError(
            f"heading: {heading} rad lies outside the {field} data's headings "
            f"{np.round(hs, 6).tolist()} rad"
        )
    f = (x - hs[j - 1]) / (hs[j] - hs[j - 1])
    return np.asarray(
        table[:, order[j - 1], :] * (1 - f) + table[:, order[j], :] * f, dtype=complex
    )
