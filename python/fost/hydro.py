"""The frequency-domain data model: :class:`HydroData`.

Conventions (see ``docs/conventions.md``)
-----------------------------------------
- Degrees of freedom are ordered surge, sway, heave, roll, pitch, yaw for each body, body after
  body; SI units (kg, kg m, kg m^2; N s/m, ...), rotations in radians, headings in radians.
- Harmonic time dependence is WAMIT's: the incident wave elevation at the origin is
  ``eta(t) = Re[a exp(i w t)]`` and the excitation force is ``F(t) = Re[a X(w) exp(i w t)]``.
  Readers of other codes convert (Capytaine uses ``exp(-i w t)``: X_fost = conj(X_capytaine)).
- ``added_mass[k, i, j]`` is the force in DOF ``i`` due to an acceleration of DOF ``j``
  (Capytaine's ``influenced_dof``, ``radiating_dof``) at ``omega[k]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from . import _validate as v
from ._exchange import implementation
from ._interp import interp_omega
from ._second_order import kochin_arrays, qtf_arrays
from .constants import RHO_SEAWATER, G
from .errors import InputError

__all__ = ["DOF_NAMES", "HydroData", "dof_labels"]

DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


def dof_labels(body_names: Sequence[str]) -> tuple[str, ...]:
    """Return the rigid-body DOF labels of these bodies, the same whichever file they came from.

    One body: ``Surge`` ... ``Yaw``. Several bodies: ``<body>__Surge`` ... (Capytaine's
    multi-body scheme), which stays unambiguous.
    """
    if len(body_names) == 1:
        return DOF_NAMES
    return tuple(f"{bn}__{d}" for bn in body_names for d in DOF_NAMES)


def _single_body_labels(dofs: tuple[str, ...]) -> tuple[str, ...]:
    """Map a single body's ``<body>__<DOF>`` labels (any subset, any order) to ``<DOF>``."""
    split = [d.rsplit("__", 1) for d in dofs]
    if not all(len(s) == 2 and s[1] in DOF_NAMES for s in split):
        return dofs
    if len({s[0] for s in split}) != 1:
        return dofs
    return tuple(s[1] for s in split)


def _optional_matrix(value: ArrayLike | None, name: str, n: int) -> NDArray[np.float64] | None:
    return None if value is None else v.real_array(value, name, (n, n))


@dataclass(frozen=True, eq=False)
class HydroData:
    """Validated frequency-domain coefficients of one or several floating bodies, in SI units.

    Parameters
    ----------
    omega
        Wave frequencies (n_omega,) in rad/s, strictly increasing and > 0. Zero and infinite
        frequency values go in ``added_mass_zero`` and ``added_mass_inf``.
    added_mass
        Radiation added mass A(w) (n_omega, n, n): kg, kg m, kg m^2.
    damping
        Radiation (potential) damping B(w) (n_omega, n, n): N s/m, N s, N m s.
    excitation
        Complex wave excitation X(w, beta) (n_omega, n_heading, n), force per unit wave
        amplitude (N/m, N m/m), phase relative to the wave crest at the origin, WAMIT convention.
    headings
        Wave headings (n_heading,) in radians (0 = waves travelling along +x). Defaults to
        ``[0.0]`` when ``excitation`` has one heading.
    added_mass_inf, added_mass_zero
        A(inf) and A(0) (n, n), where known.
    hydrostatics
        Hydrostatic restoring matrix C (n, n) about the reference points.
    mass
        Rigid-body mass matrix M (n, n), where the source gives it (symmetric, positive definite).
    rho, g
        Water density (kg/m^3) and gravitational acceleration (m/s^2).
    depth
        Water depth in m; ``math.inf`` for deep water.
    drift
        Mean wave drift force per unit amplitude squared (n_omega, n_heading, n), N/m^2
        (N m/m^2 for moments), where the source gives it: a regular wave of amplitude A gives
        the mean force A^2 D(w).
    qtf, qtf_omega
        Difference-frequency quadratic transfer function Q-(w_i, w_j) (n_q, n_q, n_heading, n),
        complex, N/m^2 (N m/m^2), on its own frequencies ``qtf_omega`` (n_q,) rad/s, one per
        heading of ``headings`` (unidirectional seas). Hermitian in the two frequencies,
        Q-[j, i] = conj(Q-[i, j]) (checked to 1e-5 of the largest |Q| of the heading over all
        frequency pairs and DOFs); its real diagonal is the mean drift. Normalisation and
        sign: ``docs/conventions.md`` ("Second-order wave loads").
    qtf_sum
        Sum-frequency QTF Q+ (symmetric), same shape and frequencies as ``qtf``, or None.
    kochin_theta, kochin_diffraction, kochin_radiation
        Far-field (Kochin) functions on the angles ``kochin_theta`` (n_theta,) rad:
        diffraction (n_omega, n_heading, n_theta) and radiation (n_omega, n, n_theta), complex,
        Capytaine's normalisation in fost's phase convention (conjugated from Capytaine's).
    body_names
        One name per body (n // 6 of them).
    reference_points
        Point about which each body's rotations and moments are taken, (n_bodies, 3) in m.
    dof_names
        Names of the n degrees of freedom. By default (and whatever the reader found) a
        single body's are ``Surge`` ... ``Yaw``; several bodies' ``"<body>__<Surge|...>"``
        (labels ``"<b>__<DOF>"`` of one body are shortened to ``"<DOF>"``). Must be given
        when ``n`` is not a multiple of 6 (reduced, synthetic models).
    attrs
        Free-form provenance (source file, code and version); carried through NetCDF.

    """

    omega: NDArray[np.float64]
    added_mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    excitation: NDArray[np.complex128] | None = None
    headings: NDArray[np.float64] | None = None
    added_mass_inf: NDArray[np.float64] | None = None
    added_mass_zero: NDArray[np.float64] | None = None
    hydrostatics: NDArray[np.float64] | None = None
    mass: NDArray[np.float64] | None = None
    rho: float = RHO_SEAWATER
    g: float = G
    depth: float = math.inf
    drift: NDArray[np.float64] | None = None
    qtf: NDArray[np.complex128] | None = None
    qtf_omega: NDArray[np.float64] | None = None
    qtf_sum: NDArray[np.complex128] | None = None
    kochin_theta: NDArray[np.float64] | None = None
    kochin_diffraction: NDArray[np.complex128] | None = None
    kochin_radiation: NDArray[np.complex128] | None = None
    body_names: tuple[str, ...] = ()
    reference_points: NDArray[np.float64] | None = None
    dof_names: tuple[str, ...] = ()
    attrs: dict[str, Any] = field(default_factory=dict)

    def __init__(
        self,
        *,
        omega: ArrayLike,
        added_mass: ArrayLike,
        damping: ArrayLike,
        excitation: ArrayLike | None = None,
        headings: ArrayLike | None = None,
        added_mass_inf: ArrayLike | None = None,
        added_mass_zero: ArrayLike | None = None,
        hydrostatics: ArrayLike | None = None,
        mass: ArrayLike | None = None,
        rho: float = RHO_SEAWATER,
        g: float = G,
        depth: float = math.inf,
        drift: ArrayLike | None = None,
        qtf: ArrayLike | None = None,
        qtf_omega: ArrayLike | None = None,
        qtf_sum: ArrayLike | None = None,
        kochin_theta: ArrayLike | None = None,
        kochin_diffraction: ArrayLike | None = None,
        kochin_radiation: ArrayLike | None = None,
        body_names: Sequence[str] | None = None,
        reference_points: ArrayLike | None = None,
        dof_names: Sequence[str] | None = None,
        attrs: dict[str, Any] | None = None,
    ) -> None:
        w = v.frequencies(omega, "omega")
        if w[0] <= 0:
            raise InputError("omega: must be > 0; pass zero-frequency values as added_mass_zero")
        nw = w.size
        a = v.real_array(added_mass, "added_mass", (nw, None, None))
        n = a.shape[1]
        if a.shape[2] != n:
            raise InputError(f"added_mass: shape {a.shape}, expected ({nw}, n, n)")
        b = v.real_array(damping, "damping", (nw, n, n))

        if excitation is None:
            x = None
            h = None if headings is None else v.real_array(headings, "headings", (None,))
        else:
            x = v.complex_array(excitation, "excitation", (nw, None, n))
            nh = x.shape[1]
            if headings is None and nh != 1:
                raise InputError(f"headings: required when excitation has {nh} headings")
            h = v.real_array(np.zeros(1) if headings is None else headings, "headings", (nh,))
        if h is not None and (np.abs(h) > 2 * np.pi * (1 + 1e-12)).any():
            bad = float(h[np.argmax(np.abs(h))])
            raise InputError(
                f"headings: {bad:g} rad is more than 2 pi; headings are in radians "
                f"(np.deg2rad({bad:g}) = {np.deg2rad(bad):.6g})"
            )
        if h is None:  # second-order data with one heading and no excitation: heading 0
            per_heading = [
                (q, ax)
                for q, ax in ((qtf, 2), (qtf_sum, 2), (kochin_diffraction, 1))
                if q is not None
            ]
            for value, ax in per_heading:
                shape = np.shape(value)
                if len(shape) > ax and shape[ax] != 1:
                    raise InputError(
                        f"headings: required with {shape[ax]}-heading second-order data"
                    )
            if per_heading:
                h = np.zeros(1)
        nh_2 = None if h is None else h.size
        drift_a = None if drift is None else v.real_array(drift, "drift", (nw, nh_2, n))
        qtf_a, qtf_sum_a, qtf_w = qtf_arrays(qtf, qtf_sum, qtf_omega, nh_2, n)
        k_theta, k_diff, k_rad = kochin_arrays(
            kochin_theta, kochin_diffraction, kochin_radiation, nw, nh_2, n
        )

        if n % 6 == 0:
            nb = n // 6
            names = (
                tuple(body_names)
                if body_names is not None
                else tuple(f"body{i}" for i in range(nb))
            )
            if len(names) != nb:
                raise InputError(f"body_names: {len(names)} names for {nb} bodies")
            default_dofs = dof_labels(names)
        else:
            nb = 1
            names = tuple(body_names) if body_names is not None else ("body0",)
            default_dofs = ()
        dofs = tuple(dof_names) if dof_names is not None else default_dofs
        if nb == 1:  # one body: Surge..Yaw whichever reader named them
            dofs = _single_body_labels(dofs)
        if len(dofs) != n:
            raise InputError(
                f"dof_names: {len(dofs)} names for {n} degrees of freedom"
                + ("" if n % 6 == 0 else " (required when n is not a multiple of 6)")
            )
        if len(set(dofs)) != n:
            raise InputError("dof_names: names must be unique")
        ref = (
            np.zeros((len(names), 3))
            if reference_points is None
            else v.real_array(reference_points, "reference_points", (len(names), 3))
        )
        depth_f = float(depth)
        if not (depth_f > 0):
            raise InputError(f"depth: must be > 0 (math.inf for deep water), got {depth_f}")

        set_ = object.__setattr__
        set_(self, "omega", w)
        set_(self, "added_mass", a)
        set_(self, "damping", b)
        set_(self, "excitation", x)
        set_(self, "headings", h)
        set_(self, "added_mass_inf", _optional_matrix(added_mass_inf, "added_mass_inf", n))
        set_(self, "added_mass_zero", _optional_matrix(added_mass_zero, "added_mass_zero", n))
        set_(self, "hydrostatics", _optional_matrix(hydrostatics, "hydrostatics", n))
        set_(self, "mass", None if mass is None else v.mass_matrix(mass, "mass", n))
        set_(self, "rho", v.positive(rho, "rho"))
        set_(self, "g", v.positive(g, "g"))
        set_(self, "depth", depth_f)
        set_(self, "drift", drift_a)
        set_(self, "qtf", qtf_a)
        set_(self, "qtf_omega", qtf_w)
        set_(self, "qtf_sum", qtf_sum_a)
        set_(self, "kochin_theta", k_theta)
        set_(self, "kochin_diffraction", k_diff)
        set_(self, "kochin_radiation", k_rad)
        set_(self, "body_names", names)
        set_(self, "reference_points", ref)
        set_(self, "dof_names", dofs)
        set_(self, "attrs", dict(attrs or {}))
        for arr in (
            w,
            a,
            b,
            x,
            h,
            drift_a,
            ref,
            self.added_mass_inf,
            self.added_mass_zero,
            self.hydrostatics,
            self.mass,
            qtf_a,
            qtf_w,
            qtf_sum_a,
            k_theta,
            k_diff,
            k_rad,
        ):
            if arr is not None:
                arr.flags.writeable = False

    # ------------------------------------------------------------------ properties
    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom n (6 per body)."""
        return int(self.added_mass.shape[1])

    @property
    def n_bodies(self) -> int:
        """Number of bodies."""
        return len(self.body_names)

    @property
    def n_omega(self) -> int:
        """Number of frequencies."""
        return int(self.omega.size)

    def replace(self, **changes: Any) -> HydroData:
        """Return a copy with some fields replaced (validated again)."""
        kwargs = {
            name: getattr(self, name)
            for name in (
                "omega",
                "added_mass",
                "damping",
                "excitation",
                "headings",
                "added_mass_inf",
                "added_mass_zero",
                "hydrostatics",
                "mass",
                "rho",
                "g",
                "depth",
                "drift",
                "qtf",
                "qtf_omega",
                "qtf_sum",
                "kochin_theta",
                "kochin_diffraction",
                "kochin_radiation",
                "body_names",
                "reference_points",
                "dof_names",
                "attrs",
            )
        }
        kwargs.update(changes)
        return HydroData(**kwargs)

    # ------------------------------------------------------------------ xarray / NetCDF
    def to_xarray(self) -> xr.Dataset:
        """Return an :class:`xarray.Dataset` with Capytaine's dimension and variable names.

        The dataset is Capytaine's own: every complex variable is in **Capytaine's phase
        convention** ``exp(-i w t)`` (the complex conjugate of fost's, recorded in the attribute
        ``phase_convention``; :func:`fost.read_capytaine` conjugates it back), the ``omega``
        dimension carries the coordinates ``period`` (s) and ``freq`` (Hz), and the scalar
        coordinates ``rho``, ``g``, ``water_depth`` and ``forward_speed`` (0) are there, so
        Capytaine's tools (``capytaine.io.wamit.export_to_wamit``, its plots) take it as theirs.
        Every variable has a ``units`` attribute (CF); the attribute ``written_by`` marks fost's
        extras (``reference_point``, ``body``, free-form ``attrs``).

        Dims ``omega``, ``influenced_dof``, ``radiating_dof``, ``wave_direction`` (and ``body``,
        ``xyz``); variables ``added_mass``, ``radiation_damping``, ``excitation_force``
        (complex), ``hydrostatic_stiffness``, ``inertia_matrix``,
        ``added_mass_inf``, ``added_mass_zero``, ``mean_drift_force``, ``reference_point``;
        scalar coordinates ``rho``, ``g``, ``water_depth``. Second-order data, where present:
        ``qtf`` and ``qtf_sum`` on dims ``omega_i``, ``omega_j`` (both with the values of
        :attr:`qtf_omega`), ``wave_direction``, ``influenced_dof``; Capytaine's
        ``kochin_diffraction`` (``omega``, ``wave_direction``, ``theta``) and
        ``kochin_radiation`` (``omega``, ``radiating_dof``, ``theta``), conjugated like the
        other complex variables. :meth:`from_xarray` inverts it exactly.
        """
        return implementation("HydroData.to_xarray")(self)

    @classmethod
    def from_xarray(cls, ds: xr.Dataset) -> HydroData:
        """Build from a dataset of :meth:`to_xarray` or of Capytaine.

        See :func:`fost.read_capytaine`, which conjugates Capytaine's ``exp(-i w t)`` phases.
        """
        return implementation("HydroData.from_xarray")(ds)

    def to_netcdf(self, path: str | PathLike[str]) -> Path:
        """Write :meth:`to_xarray` to a NetCDF4 file; return the path.

        Complex values are split on a ``complex`` dimension (``re``, ``im``) as Capytaine
        writes them. Every variable carries an HDF5 Fletcher-32 checksum, so that a damaged
        copy of the file (a flipped bit, a zeroed block) is refused on reading instead of
        loading other numbers.
        """
        return implementation("HydroData.to_netcdf")(self, path)

    @classmethod
    def from_netcdf(cls, path: str | PathLike[str]) -> HydroData:
        """Read a NetCDF file written by :meth:`to_netcdf` (or by Capytaine)."""
        return implementation("HydroData.from_netcdf")(path)

    # ------------------------------------------------------------------ selection
    def sel_dofs(self, dofs: Sequence[str | int]) -> HydroData:
        """Keep only the given degrees of freedom (names from ``dof_names`` or indices).

        The rows and columns of the other DOFs are dropped, not condensed: the result is the
        coefficient sub-matrices, as for a body restrained in the dropped DOFs.
        """
        idx: list[int] = []
        for d in dofs:
            if isinstance(d, (int, np.integer)):
                if not -self.n_dof <= int(d) < self.n_dof:
                    raise InputError(f"dofs: index {d} out of range for {self.n_dof} DOFs")
                idx.append(int(d) % self.n_dof)
            elif d in self.dof_names:
                idx.append(self.dof_names.index(d))
            else:
                raise InputError(f"dofs: {d!r} is not one of {list(self.dof_names)}")
        if len(set(idx)) != len(idx):
            raise InputError("dofs: repeated degree of freedom")
        ix = np.array(idx)
        sub = np.ix_(ix, ix)

        def m(a: NDArray[np.float64] | None) -> NDArray[np.float64] | None:
            return None if a is None else a[sub]

        # whole bodies, each surge..yaw in order: body metadata carries over
        chunks = [idx[k : k + 6] for k in range(0, len(idx), 6)]
        full = (
            self.n_dof % 6 == 0
            and len(idx) % 6 == 0
            and all(c == list(range(c[0], c[0] + 6)) and c[0] % 6 == 0 for c in chunks)
        )
        keep_bodies = (
            [c[0] // 6 for c in chunks]
            if full
            else sorted({i // 6 for i in idx})
            if self.n_dof % 6 == 0
            else [0]
        )
        assert self.reference_points is not None
        if full:
            names = [self.body_names[b] for b in keep_bodies]
            refs = self.reference_points[keep_bodies]
        else:  # a reduced model: dof_names identify the DOFs, one (or n/6) pseudo-bodies
            joined = "+".join(self.body_names[b] for b in keep_bodies)
            nb = len(idx) // 6 if len(idx) % 6 == 0 else 1
            names = [joined] if nb == 1 else [f"{joined}[{k}]" for k in range(nb)]
            refs = np.repeat(self.reference_points[keep_bodies[:1]], nb, axis=0)
        return HydroData(
            omega=self.omega,
            added_mass=self.added_mass[:, ix][:, :, ix],
            damping=self.damping[:, ix][:, :, ix],
            excitation=None if self.excitation is None else self.excitation[:, :, ix],
            headings=self.headings,
            added_mass_inf=m(self.added_mass_inf),
            added_mass_zero=m(self.added_mass_zero),
            hydrostatics=m(self.hydrostatics),
            mass=m(self.mass),
            rho=self.rho,
            g=self.g,
            depth=self.depth,
            drift=None if self.drift is None else self.drift[:, :, ix],
            qtf=None if self.qtf is None else self.qtf[..., ix],
            qtf_omega=self.qtf_omega,
            qtf_sum=None if self.qtf_sum is None else self.qtf_sum[..., ix],
            kochin_theta=self.kochin_theta,
            kochin_diffraction=self.kochin_diffraction,
            kochin_radiation=None
            if self.kochin_radiation is None
            else self.kochin_radiation[:, ix],
            body_names=names,
            reference_points=refs,
            dof_names=[self.dof_names[i] for i in idx],
            attrs=self.attrs,
        )

    def interp(self, omega: ArrayLike) -> HydroData:
        """Linearly interpolate every frequency-dependent array to ``omega`` (rad/s).

        ``omega`` must lie inside the data's range (no extrapolation: A(w) of finite-depth
        data may grow without bound as w -> 0, and nothing here assumes a finite A(0)).
        Complex excitation is interpolated in its real and imaginary parts, and so are the
        mean drift and the Kochin functions (on ``omega``; ``kochin_theta`` is kept). The QTFs
        are *not* interpolated: they live on their own frequencies :attr:`qtf_omega`, which
        are kept unchanged with ``qtf`` and ``qtf_sum`` (their interpolation onto wave
        components belongs to the time domain that uses them).
        """
        w = v.frequencies(omega, "omega")
        lo, hi = self.omega[0], self.omega[-1]
        if w[0] < lo or w[-1] > hi:
            raise InputError(
                f"omega: {w[0]:.6g}..{w[-1]:.6g} rad/s leaves the data's range "
                f"{lo:.6g}..{hi:.6g} rad/s (no extrapolation)"
            )

        def f(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else interp_omega(w, self.omega, a)

        return self.replace(
            omega=w,
            added_mass=f(self.added_mass),
            damping=f(self.damping),
            excitation=f(self.excitation),
            drift=f(self.drift),
            kochin_diffraction=f(self.kochin_diffraction),
            kochin_radiation=f(self.kochin_radiation),
        )

    def __repr__(self) -> str:
        w = self.omega
        return (
            f"HydroData({self.n_bodies} bod{'y' if self.n_bodies == 1 else 'ies'}, "
            f"{self.n_dof} DOF, {self.n_omega} frequencies {w[0]:.4g}..{w[-1]:.4g} rad/s, "
            f"{0 if self.headings is None else self.headings.size} headings, "
            f"A_inf {'yes' if self.added_mass_inf is not None else 'no'}, "
            f"{self._second_order_summary()}"
            f"rho={self.rho:g}, g={self.g:g}, depth={self.depth:g})"
        )

    def _second_order_summary(self) -> str:
        """Return the second-order part of ``repr`` (drift, QTFs, Kochin functions)."""
        parts = []
        if self.drift is not None:
            parts.append("mean drift")
        if self.qtf_omega is not None:
            wq = self.qtf_omega
            kinds = "+".join(
                k for k, q in (("difference", self.qtf), ("sum", self.qtf_sum)) if q is not None
            )
            parts.append(f"QTF ({kinds}) {wq.size}x{wq.size} on {wq[0]:.4g}..{wq[-1]:.4g} rad/s")
        if self.kochin_theta is not None:
            parts.append(f"Kochin {self.kochin_theta.size} angles")
        return "".join(p + ", " for p in parts)
