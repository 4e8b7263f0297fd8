"""Internal tanks with sloshing liquid, for :class:`fost.Body` (``tanks=(...)``).

Each tank offers the protocol the simulator uses (all about the body's reference point, DOF order
surge, sway, heave, roll, pitch, yaw):

- ``modal_system(*, reference_point, g) -> (M, D, K)``, each (6 + m, 6 + m): the hull block adds
  to the body's matrices, the m modal coordinates are the sloshing modes (causal model);
- ``added_mass(omega, *, reference_point, g)`` (n_omega, 6, 6) and ``restoring(*, reference_point,
  g)`` (6, 6): the complete liquid load in the frequency domain, F = (w^2 a(w) - c) x;
- ``frozen()``: the same liquid as a rigid body (the thesis's "solid case");
- ``mass``: the liquid mass in kg (the body's own ``mass`` excludes it).

The numbers come from the Rust core (``fost_core::slosh``); the derivation with its sources
(Abramson 1966, NASA SP-106; Ibrahim 2005, *Liquid Sloshing Dynamics*; Faltinsen & Timokha
2009, *Sloshing*) is in ``docs/sloshing.md``.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from ._interp import interp_omega
from ._memory import require
from .constants import G
from .errors import InputError

__all__ = [
    "CylindricalTank",
    "FrozenTank",
    "RectangularTank",
    "SloshModes",
    "TabulatedTank",
]

_DIRECTIONS = ("x", "y", "yaw")  # the core names each mode by one of these

# the core models of each analytic tank, by their arguments (see _AnalyticTank._model)
_MODELS: weakref.WeakKeyDictionary[_AnalyticTank, dict[tuple[Any, ...], _core.SloshTank]] = (
    weakref.WeakKeyDictionary()
)


def _point(value: ArrayLike, name: str) -> tuple[float, float, float]:
    a = v.real_array(value, name, (3,))
    return (float(a[0]), float(a[1]), float(a[2]))


@dataclass(frozen=True)
class SloshModes:
    """The sloshing modes of a tank as equivalent spring-masses (tank axes).

    Attributes
    ----------
    direction
        ``"x"`` (excited by surge and pitch along the tank's x'), ``"y"`` (sway and roll) or
        ``"yaw"`` (rectangular tanks), one per mode.
    index
        Mode numbers (n, 0), or (i, j) for yaw modes, (n_modes, 2).
    omega
        Natural frequencies w_n (rad/s): w_n^2 = g k_n tanh(k_n h).
    modal_mass
        m_n in kg (kg m^2 for yaw modes).
    excitation_height
        z_n = h - (2 / k_n) tanh(k_n h / 2) above the tank bottom (m), where the tank's
        acceleration drives the mode.
    hinge_height
        z_n + g / w_n^2 (m): the height at which the mode's force acts on the tank.
    wall_elevation
        Free-surface elevation at the wall (+x' or +y' side; the corner for yaw) per unit modal
        coordinate (m/m).

    """

    direction: tuple[str, ...]
    index: NDArray[np.int64]
    omega: NDArray[np.float64]
    modal_mass: NDArray[np.float64]
    excitation_height: NDArray[np.float64]
    hinge_height: NDArray[np.float64]
    wall_elevation: NDArray[np.float64]

    @property
    def period(self) -> NDArray[np.float64]:
        """Natural periods 2 pi / w_n in s."""
        return 2 * np.pi / self.omega


class _AnalyticTank:
    """Shared implementation of the upright tanks (conversion to and from the Rust core)."""

    _shape: Literal["cylinder", "rectangle"]
    _dims: tuple[float, ...]

    def __init__(
        self,
        fill_height: float,
        density: float,
        position: ArrayLike,
        heading: float,
        n_modes: int,
        damping_ratio: float,
        yaw_modes: int,
    ) -> None:
        self.fill_height = v.positive(fill_height, "fill_height")
        self.density = v.positive(density, "density")
        self.position = _point(position, "position")
        self.heading = v.angle(heading, "heading")
        if int(n_modes) != n_modes or n_modes < 1:
            raise InputError(f"n_modes: must be an integer >= 1, got {n_modes}")
        self.n_modes = int(n_modes)
        # the modal mass, damping and stiffness matrices of a body with this tank are
        # (6 + m)^2 each, m = 2 n_modes + yaw modes (fost_core::slosh::modal): sized here first
        m = 2 * self.n_modes + int(yaw_modes)
        require(
            3 * 8.0 * (6 + m) ** 2,
            f"{type(self).__name__}(n_modes={self.n_modes}): "
            f"three ({6 + m} x {6 + m}) modal matrices",
            "a few modes per direction suffice (the rest are condensed statically)",
        )
        zeta = float(damping_ratio)
        if not (0.0 <= zeta < 1.0):
            raise InputError(f"damping_ratio: must be in [0, 1), got {damping_ratio}")
        self.damping_ratio = zeta
        self.yaw_modes = int(yaw_modes)

    # ------------------------------------------------------------------ core model
    def _model(
        self,
        *,
        reference_point: ArrayLike = (0.0, 0.0, 0.0),
        g: float = G,
        n_modes: int | None = None,
    ) -> _core.SloshTank:
        """Return the core's model of this tank placed about ``reference_point``, built once.

        Models are kept per complete argument list (geometry, liquid, placement, g, modes and
        damping), so a property asks the core for nothing new and a changed attribute gets its
        own model. They are kept beside the tank, not in it, so that pickles and fingerprints
        (``fost.sweep``) see the tank's definition only.
        """
        args = (*self._args(reference_point, g, n_modes), self.damping_ratio)
        key = tuple(tuple(a) if isinstance(a, list) else a for a in args)
        cache = _MODELS.setdefault(self, {})
        model = cache.get(key)
        if model is None:
            model = cache[key] = _core.SloshTank(*args)
        return model

    # ------------------------------------------------------------------ tank physics
    @property
    def mass(self) -> float:
        """Liquid mass m_l in kg."""
        return self._model().liquid_mass

    @property
    def volume(self) -> float:
        """Liquid volume in m^3."""
        return self.mass / self.density

    def modes(self, n_modes: int | None = None, *, g: float = G) -> SloshModes:
        """Return the sloshing modes kept as dynamic coordinates (``n_modes`` per direction).

        Parameters
        ----------
        n_modes
            Modes per horizontal direction (default: the tank's ``n_modes``).
        g
            Gravitational acceleration (m/s^2).

        """
        d = self._model(g=g, n_modes=n_modes)
        return SloshModes(
            direction=tuple(d.mode_direction),
            index=d.mode_index,
            omega=d.mode_omega,
            modal_mass=d.mode_mass,
            excitation_height=d.mode_excitation_height,
            hinge_height=d.mode_excitation_height + d.mode_hinge_length,
            wall_elevation=d.mode_wall_elevation,
        )

    def natural_frequencies(
        self, n_modes: int | None = None, *, g: float = G
    ) -> dict[str, NDArray[np.float64]]:
        """Natural sloshing frequencies (rad/s) per direction: ``{"x": ..., "y": ...}``.

        Rectangular tanks with yaw modes also give ``"yaw"`` (w_ij^2 = g k tanh(k h),
        k^2 = k_i^2 + k_j^2).

        w_n^2 = g k_n tanh(k_n h) (Abramson 1966, NASA SP-106, eqs. 2.16 and 6.1): k_n = xi_n / R
        with xi_n the zeros of J1' for a cylinder, k_n = (2n - 1) pi / L for a rectangle.
        """
        m = self.modes(n_modes, g=g)
        d = np.array(m.direction)
        return {k: m.omega[d == k] for k in _DIRECTIONS if (d == k).any()}

    def modal_masses(
        self, n_modes: int | None = None, *, g: float = G
    ) -> dict[str, NDArray[np.float64]]:
        """Modal masses m_n (kg) per direction (see the class docstring for the formula)."""
        m = self.modes(n_modes, g=g)
        d = np.array(m.direction)
        return {k: m.modal_mass[d == k] for k in ("x", "y")}

    def free_surface_inertia(self) -> NDArray[np.float64]:
        """Free-surface second moments of area [int y'^2 dA, int x'^2 dA] (m^4), tank axes."""
        return self._model().free_surface

    # ------------------------------------------------------------------ protocol
    def added_mass(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[Any]:
        """Frequency-dependent liquid inertia a(w) (n_omega, 6, 6) about ``reference_point``.

        Poles at the sloshing frequencies (an undamped tank evaluated exactly at one raises
        :class:`~fost.errors.InputError`). The load on the hull is F = (w^2 a(w) - c) x with
        ``c = restoring()``; a(w) -> the rigid liquid mass in translation as w -> 0
        (docs/sloshing.md eq. S16). Real for an undamped tank; with a modal damping ratio it is
        complex, a = a_r - i b / w with b = :meth:`damping` (so that w^2 a x = w^2 a_r x
        - i w b x), as :class:`fost.Body` expects.
        """
        w = v.frequencies(omega, "omega")
        a, b = self._model(reference_point=reference_point, g=g).frequency_load(w)
        if self.damping_ratio == 0.0:
            return a
        if w[0] <= 0.0:
            raise InputError("omega: a damped tank's complex added mass needs w > 0")
        return a - 1j * b / w[:, None, None]

    def damping(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Liquid damping b(w) (n_omega, 6, 6) from the modal damping ratio (zero by default)."""
        w = v.frequencies(omega, "omega")
        return self._model(reference_point=reference_point, g=g).frequency_load(w)[1]

    def restoring(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the static liquid restoring c (6, 6): weight terms and -rho g I_fs on roll/pitch.

        The free-surface term is the w -> 0 limit of the modes (sum_n m_n g / w_n^2 = rho I_fs);
        the modal system holds it in its coordinates, so it must not be added again.
        """
        return self._model(reference_point=reference_point, g=g).restoring

    def modal_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Mass, damping and stiffness (6 + m, 6 + m) of the hull DOFs and the m modal coordinates.

        The hull block holds the rigid-lid liquid inertia, the weight's restoring and the static
        residual of the modes not kept; the couplings drive each mode by the hull's acceleration at
        its excitation height and by gravity through the tilt (docs/sloshing.md eq. S13).
        """
        return self._model(reference_point=reference_point, g=g).system

    def frozen(self) -> FrozenTank:
        """Return the same liquid as a rigid body (the thesis's solid case)."""
        return FrozenTank(self)

    def coordinate_names(self) -> tuple[str, ...]:
        """Names of the modal coordinates in :meth:`modal_system` order: x1, .., y1, .., yaw11."""
        m = self.modes()
        return tuple(
            f"{d}{i}" if d != "yaw" else f"yaw{i}{j}"
            for d, (i, j) in zip(m.direction, m.index.tolist(), strict=True)
        )

    # ------------------------------------------------------------------ kernel model
    def _args(
        self, reference_point: ArrayLike, g: float, n_modes: int | None = None
    ) -> tuple[
        Literal["cylinder", "rectangle"],
        list[float],
        float,
        float,
        float,
        int,
        int,
        list[float],
        float,
        list[float],
    ]:
        """Return the tank's leading arguments of ``_core.SloshTank``."""
        return (
            self._shape,
            list(self._dims),
            self.fill_height,
            self.density,
            v.positive(g, "g"),
            self.n_modes if n_modes is None else int(n_modes),
            self.yaw_modes,
            list(self.position),
            self.heading,
            list(_point(reference_point, "reference_point")),
        )

    def impulsive_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Matrices (6, 6) of the kernel model: a(inf), b(inf), the complete restoring.

        a(inf) is the impulsive inertia (the w -> inf limit of :meth:`added_mass`), b(inf) the
        instantaneous part of the modal damping, sum_n 2 zeta w_n m_n b_n b_n^T (zero without
        damping; ``fost_core::slosh::periodic::impulsive_damping``); the rest of the liquid load
        is the internal kernel's convolution (:meth:`periodic_kernel`).
        """
        model = self._model(reference_point=reference_point, g=g)
        a_inf, b_inf = model.impulsive
        return a_inf, b_inf, model.restoring

    def internal_kernel(
        self, t: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the internal kernel k(t) (n_t, 6, 6) of thesis eq. 2.53 in closed form.

        k(t) = -(1/pi) int_0^inf w (a(w) - a_inf) sin(w t) dw = sum_n (m_n w_n^2 / 2)
        cos(w_n t) d_n d_n^T for t > 0 (principal value at the poles), odd in t: the load is
        F(t) = -a_inf x'' - int k(tau) x'(t - tau) dtau over all tau (two-sided).
        """
        tt = v.real_array(t, "t", (None,))
        return self._model(reference_point=reference_point, g=g).internal_kernel(tt)

    def periodic_kernel(
        self,
        period: float,
        dt: float,
        *,
        reference_point: ArrayLike = (0.0, 0.0, 0.0),
        g: float = G,
    ) -> NDArray[np.float64]:
        """Return the internal kernel periodised for a steady state of ``period`` (N_P, 6, 6).

        The two-sided convolution of a P-periodic velocity with k equals a one-period causal one
        with k_P(s) = sum_j k(s + j P); for the poles the images sum in closed form
        (``fost_core::slosh::periodic``, eq. P2; with the tank's modal damping ratio, the causal
        decaying kernel of the damped modes, ``periodic::analytic``, with b(inf) in
        :meth:`impulsive_system`, so that the steady state equals ``body.rao``). ``dt`` must
        divide ``period``.
        """
        return self._model(reference_point=reference_point, g=g).periodic_kernel(
            v.positive(period, "period"), v.positive(dt, "dt")
        )


class CylindricalTank(_AnalyticTank):
    """Upright circular cylindrical tank partly filled with liquid.

    Parameters
    ----------
    radius
        Inner radius R (m).
    fill_height
        Liquid depth h (m).
    density
        Liquid density (kg/m^3).
    position
        Centre of the tank bottom (x, y, z_bottom) in the body's axes (m).
    n_modes
        Sloshing modes kept per horizontal direction (the rest are condensed statically).
    damping_ratio
        Modal damping ratio of every mode (fraction of critical), 0 by default.

    Notes
    -----
    w_n^2 = g (xi_n / R) tanh(xi_n h / R), xi_n the zeros of J1'; m_n / m_l =
    2 (R / h) tanh(xi_n h / R) / (xi_n (xi_n^2 - 1)) (Abramson 1966, NASA SP-106, Table 6.1;
    Ibrahim 2005, eq. 7.5). R = 16 m, h = 5.28 m gives a first period of 8.03 s.

    """

    _shape = "cylinder"

    def __init__(
        self,
        radius: float,
        fill_height: float,
        density: float,
        position: ArrayLike = (0.0, 0.0, 0.0),
        *,
        n_modes: int = 5,
        damping_ratio: float = 0.0,
    ) -> None:
        self.radius = v.positive(radius, "radius")
        self._dims = (self.radius,)
        super().__init__(fill_height, density, position, 0.0, n_modes, damping_ratio, 0)

    def with_fill(self, fill_height: float) -> CylindricalTank:
        """Return the same tank at another fill level (no new BEM data needed)."""
        return CylindricalTank(
            self.radius,
            fill_height,
            self.density,
            self.position,
            n_modes=self.n_modes,
            damping_ratio=self.damping_ratio,
        )

    def __repr__(self) -> str:
        return (
            f"CylindricalTank(radius={self.radius:g}, fill_height={self.fill_height:g}, "
            f"density={self.density:g}, position={self.position})"
        )


class RectangularTank(_AnalyticTank):
    """Upright rectangular tank partly filled with liquid.

    Parameters
    ----------
    length, breadth
        Inner length L along the tank's x' and breadth B along y' (m).
    fill_height
        Liquid depth h (m).
    density
        Liquid density (kg/m^3).
    position
        Centre of the tank bottom (x, y, z_bottom) in the body's axes (m).
    heading
        Angle of the tank's x' axis from the body's x axis (rad).
    n_modes
        Sloshing modes kept per horizontal direction.
    yaw_modes
        Yaw modes (i, j) kept for i, j <= yaw_modes (their static residual is zero).
    damping_ratio
        Modal damping ratio of every mode.

    Notes
    -----
    k_n = (2n - 1) pi / L, w_n^2 = g k_n tanh(k_n h), m_n / m_l = 8 (L / h) tanh(k_n h) /
    ((2n - 1)^3 pi^3) (Abramson 1966, NASA SP-106, sect. 6.2; Graham & Rodriguez 1952).

    """

    _shape = "rectangle"

    def __init__(
        self,
        length: float,
        breadth: float,
        fill_height: float,
        density: float,
        position: ArrayLike = (0.0, 0.0, 0.0),
        heading: float = 0.0,
        *,
        n_modes: int = 5,
        yaw_modes: int = 2,
        damping_ratio: float = 0.0,
    ) -> None:
        self.length = v.positive(length, "length")
        self.breadth = v.positive(breadth, "breadth")
        self._dims = (self.length, self.breadth)
        if int(yaw_modes) != yaw_modes or yaw_modes < 0:
            raise InputError(f"yaw_modes: must be an integer >= 0, got {yaw_modes}")
        super().__init__(
            fill_height, density, position, heading, n_modes, damping_ratio, int(yaw_modes)
        )

    def with_fill(self, fill_height: float) -> RectangularTank:
        """Return the same tank at another fill level (no new BEM data needed)."""
        return RectangularTank(
            self.length,
            self.breadth,
            fill_height,
            self.density,
            self.position,
            self.heading,
            n_modes=self.n_modes,
            yaw_modes=self.yaw_modes,
            damping_ratio=self.damping_ratio,
        )

    def __repr__(self) -> str:
        return (
            f"RectangularTank(length={self.length:g}, breadth={self.breadth:g}, "
            f"fill_height={self.fill_height:g}, density={self.density:g}, "
            f"position={self.position}, heading={self.heading:g})"
        )


class FrozenTank:
    """A tank's liquid frozen into a rigid body: constant inertia, the weight's restoring, m = 0.

    Parameters
    ----------
    tank
        The liquid tank to freeze.

    """

    def __init__(self, tank: _AnalyticTank) -> None:
        self.tank = tank

    @property
    def mass(self) -> float:
        """Liquid mass in kg."""
        return self.tank.mass

    def _frozen(self, reference_point: ArrayLike, g: float) -> tuple[np.ndarray, np.ndarray]:
        return self.tank._model(reference_point=reference_point, g=g, n_modes=1).frozen

    def added_mass(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the rigid inertia (6, 6) at every frequency: (n_omega, 6, 6)."""
        w = v.frequencies(omega, "omega")
        m, _ = self._frozen(reference_point, g)
        return np.broadcast_to(m, (w.size, 6, 6)).copy()

    def damping(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Zero (n_omega, 6, 6): a rigid body dissipates nothing."""
        w = v.frequencies(omega, "omega")
        return np.zeros((w.size, 6, 6))

    def restoring(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the weight's restoring (6, 6), no free-surface term."""
        return self._frozen(reference_point, g)[1]

    def modal_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(rigid inertia, zero, weight restoring), each (6, 6): no extra coordinates."""
        m, c = self._frozen(reference_point, g)
        return m, np.zeros((6, 6)), c

    def frozen(self) -> FrozenTank:
        """Itself."""
        return self

    def impulsive_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """As :meth:`modal_system`: a rigid liquid has no memory."""
        return self.modal_system(reference_point=reference_point, g=g)

    def periodic_kernel(
        self,
        period: float,
        dt: float,
        *,
        reference_point: ArrayLike = (0.0, 0.0, 0.0),
        g: float = G,
    ) -> NDArray[np.float64]:
        """Zero kernel (N_P, 6, 6)."""
        n = int(round(v.positive(period, "period") / v.positive(dt, "dt")))
        return np.zeros((n, 6, 6))

    def __repr__(self) -> str:
        return f"FrozenTank({self.tank!r})"


class TabulatedTank:
    """Internal liquid given as a table of its added mass a_int(w), e.g. from a BEM run.

    For a WAMIT run with internal tanks, a_int = A_total - A_external (thesis eq. 4.2), with the
    heave correction of eq. 4.5 where applicable (``fost.internal_retardation`` and its helpers).
    A table has no modal model: use it with ``tank_model="kernel"`` or in the frequency domain.

    Parameters
    ----------
    omega
        Frequencies (n_omega,) in rad/s, strictly increasing.
    added_mass
        Internal added mass (n_omega, 6, 6) about ``reference_point``.
    mass
        Liquid mass in kg.
    restoring
        Static liquid restoring (6, 6) about ``reference_point`` (weight and free surface);
        zero when not given.
    rigid_inertia, rigid_restoring
        The frozen liquid's rigid inertia and restoring (6, 6) about ``reference_point``, for
        :meth:`frozen` (restoring zero when not given).
    reference_point
        The point the table refers to (m); calls must use the same one.
    added_mass_inf
        a_int(inf) (6, 6) for the kernel model; the table's last row by default.
    kernel
        Internal kernel k(t) for ``tank_model="kernel"``: an object with ``t`` (n_t,) = 0, dt,
        2 dt, ... and ``values`` (n_t, 6, 6), e.g. a :class:`fost.InternalKernel` from
        ``fost.internal_retardation`` (thesis eq. 2.53). Its time step must be the run's. Where
        the kernel carries its poles (``poles``, ``pole_masses``), their images over the wave
        period are summed in closed form and only the decaying remainder is folded; a kernel
        from the thesis's resampled recipe (``domega=``) is folded as it is, images inside its
        own length, which is the thesis's frequency-step study.

    """

    def __init__(
        self,
        omega: ArrayLike,
        added_mass: ArrayLike,
        *,
        mass: float,
        restoring: ArrayLike | None = None,
        rigid_inertia: ArrayLike | None = None,
        rigid_restoring: ArrayLike | None = None,
        reference_point: ArrayLike = (0.0, 0.0, 0.0),
        added_mass_inf: ArrayLike | None = None,
        kernel: Any = None,
    ) -> None:
        self.omega = v.frequencies(omega, "omega")
        self.table = v.real_array(added_mass, "added_mass", (self.omega.size, 6, 6))
        self._mass = v.positive(mass, "mass")
        self._restoring = (
            np.zeros((6, 6)) if restoring is None else v.real_array(restoring, "restoring", (6, 6))
        )
        self.rigid_inertia = (
            None if rigid_inertia is None else v.symmetric(rigid_inertia, "rigid_inertia", 6)
        )
        self.rigid_restoring = (
            np.zeros((6, 6))
            if rigid_restoring is None
            else v.real_array(rigid_restoring, "rigid_restoring", (6, 6))
        )
        self.reference_point = _point(reference_point, "reference_point")
        self.added_mass_inf = (
            self.table[-1].copy()
            if added_mass_inf is None
            else v.real_array(added_mass_inf, "added_mass_inf", (6, 6))
        )
        self.kernel = kernel

    @property
    def mass(self) -> float:
        """Liquid mass in kg."""
        return self._mass

    def impulsive_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Matrices (6, 6) of the kernel model: a_int(inf), zero, the given restoring."""
        self._check_point(reference_point)
        return self.added_mass_inf.copy(), np.zeros((6, 6)), self._restoring.copy()

    def periodic_kernel(
        self,
        period: float,
        dt: float,
        *,
        reference_point: ArrayLike = (0.0, 0.0, 0.0),
        g: float = G,
    ) -> NDArray[np.float64]:
        """Fold the given kernel over ``period``: (N_P, 6, 6) (see the class docstring)."""
        self._check_point(reference_point)
        if self.kernel is None:
            raise InputError(
                "kernel: a TabulatedTank needs its internal kernel for "
                "tank_model='kernel' (e.g. from fost.internal_retardation)"
            )
        t = v.real_array(self.kernel.t, "kernel.t", (None,))
        k = v.real_array(self.kernel.values, "kernel.values", (t.size, 6, 6))
        per, h = v.positive(period, "period"), v.positive(dt, "dt")
        settings = getattr(self.kernel, "settings", {}) or {}
        poles = getattr(self.kernel, "poles", None)
        if poles is None or len(poles) == 0 or settings.get("domega") is not None:
            # A kernel without separated poles (e.g. the thesis's resampled recipe): fold it
            # as it is, images inside its own length.
            return np.asarray(_core.slosh_fold_kernel(t, k, per, h))
        # Poles as poles: their images summed in closed form (eq. P2), the decaying remainder
        # folded numerically.
        p = [float(x) for x in poles]
        masses = v.real_array(self.kernel.pole_masses, "kernel.pole_masses", (len(p), 6, 6))
        remainder = k - _core.slosh_pole_kernel(p, masses, t)
        return np.asarray(_core.slosh_fold_kernel(t, remainder, per, h)) + np.asarray(
            _core.slosh_pole_images(p, masses, per, h)
        )

    def _check_point(self, reference_point: ArrayLike) -> None:
        p = _point(reference_point, "reference_point")
        if not np.allclose(p, self.reference_point, rtol=0, atol=1e-9):
            raise InputError(
                f"reference_point: the table refers to {self.reference_point}, not {p}"
            )

    def added_mass(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Interpolate the table linearly to ``omega`` (inside the table's range)."""
        self._check_point(reference_point)
        w = v.frequencies(omega, "omega")
        if w[0] < self.omega[0] or w[-1] > self.omega[-1]:
            raise InputError(
                f"omega: {w[0]:.4g}..{w[-1]:.4g} rad/s leaves the table's range "
                f"{self.omega[0]:.4g}..{self.omega[-1]:.4g} rad/s"
            )
        return interp_omega(w, self.omega, self.table)

    def damping(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Zero: an internal liquid radiates nothing (potential flow, no damping)."""
        self._check_point(reference_point)
        return np.zeros((v.frequencies(omega, "omega").size, 6, 6))

    def restoring(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the restoring given at construction."""
        self._check_point(reference_point)
        return self._restoring.copy()

    def modal_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Not available: a table has no modes. Raises :class:`~fost.errors.InputError`."""
        raise InputError(
            "tank_model: a TabulatedTank has no modal model; use "
            "tank_model='kernel' (regular waves) or an analytic tank"
        )

    def frozen(self) -> _RigidLiquid:
        """Return the liquid as a rigid body (needs ``rigid_inertia``)."""
        if self.rigid_inertia is None:
            raise InputError("rigid_inertia: needed to freeze a TabulatedTank")
        return _RigidLiquid(
            self.rigid_inertia, self.rigid_restoring, self._mass, self.reference_point
        )


class _RigidLiquid:
    """A rigid liquid given by its inertia matrix (the frozen form of a table)."""

    def __init__(
        self,
        inertia: NDArray[np.float64],
        restoring: NDArray[np.float64],
        mass: float,
        reference_point: Sequence[float],
    ) -> None:
        self.inertia = inertia
        self._restoring = restoring
        self.mass = mass
        self.reference_point = tuple(reference_point)

    def added_mass(
        self, omega: ArrayLike, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Constant inertia (n_omega, 6, 6)."""
        w = v.frequencies(omega, "omega")
        return np.broadcast_to(self.inertia, (w.size, 6, 6)).copy()

    def restoring(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> NDArray[np.float64]:
        """Return the rigid liquid's restoring given to the table."""
        return self._restoring.copy()

    def modal_system(
        self, *, reference_point: ArrayLike = (0.0, 0.0, 0.0), g: float = G
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(inertia, 0, restoring)."""
        return self.inertia.copy(), np.zeros((6, 6)), self._restoring.copy()

    def frozen(self) -> _RigidLiquid:
        """Itself."""
        return self
