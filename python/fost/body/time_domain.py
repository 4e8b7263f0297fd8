"""The time-domain preparation of a body: radiation memory, augmented matrices, the Rust system.

:meth:`BodyTimeDomain.prepare` assembles the system of the Cummins equation that
:func:`fost.simulate` runs (prepare once, run many).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core, tank_models
from .. import _validate as v
from ..errors import InputError
from .assembly import BodyAssembly
from .protocols import KernelLike, StateSpaceLike

__all__ = ["DEFAULT_KERNEL_DURATION", "DEFAULT_KERNEL_STEP", "BodyTimeDomain"]

#: Length (s) and step (s) of the kernel a body computes when none is given (:attr:`kernel`).
DEFAULT_KERNEL_DURATION = 60.0
DEFAULT_KERNEL_STEP = 0.05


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
    #: What runs work out from this system and keep for the next run of it (e.g. the static
    #: stability diagnosis of ``fost.validity.instability``): it follows from the same
    #: matrices, so it lives as long as the system (the body drops both when an attribute is
    #: set).
    memo: dict[Any, Any] = field(default_factory=dict, compare=False, repr=False)


class BodyTimeDomain(BodyAssembly):
    """The time-domain preparation of a :class:`~fost.body.Body` (kernel, state space, system)."""

    # ------------------------------------------------------------------ time domain
    @property
    def kernel(self) -> KernelLike:
        """The retardation kernel: the one given, else computed on first use.

        Computed with ``fost.retardation`` and its default settings at t = 0, 0.05, ..., 60 s
        (:data:`DEFAULT_KERNEL_DURATION`, :data:`DEFAULT_KERNEL_STEP`); give ``kernel=`` to
        :class:`~fost.Body` for another length or step (e.g. a hull whose kernel has not
        decayed by 60 s). The convolution interpolates the kernel to the run's time step.
        """
        if self._kernel is None:
            from ..kernel import retardation

            t = np.arange(0.0, DEFAULT_KERNEL_DURATION + 1e-9, DEFAULT_KERNEL_STEP)
            kern: KernelLike = retardation(self.hydro, t)
            self._kernel = kern
            return kern
        return self._kernel

    @property
    def state_space(self) -> StateSpaceLike:
        """The radiation realisation (fitted on first use with ``fost.fit_state_space``)."""
        if self._state_space is None:
            from ..kernel import Kernel
            from ..statespace import fit_state_space

            kern = self.kernel
            if not isinstance(kern, Kernel):
                raise InputError(
                    "state_space: fost.fit_state_space fits a fost.Kernel; with "
                    "another kernel= pass state_space= as well"
                )
            # shared poles, with the error weighted by this body's own response (its lines and
            # connectors linearised: a line-moored body's slow modes are where it responds)
            ss: StateSpaceLike = fit_state_space(
                kern, body_matrices=self.linearised_matrices("modal")
            )
            self._state_space = ss
            return ss
        return self._state_space

    def mass_with_added_inf(self) -> NDArray[np.float64]:
        """M + A_inf (n, n)."""
        if self.added_mass_inf is None:
            raise InputError("added_mass_inf: not given and the HydroData carries none")
        return self.mass + self.added_mass_inf

    def linearised_matrices(self, tank_model: str = "modal") -> tuple[NDArray[np.float64], ...]:
        """Return :meth:`augmented_matrices` with the lines and connectors linearised.

        The mooring lines and connectors linearised about the reference position
        (:attr:`line_stiffness`, :attr:`connector_linearisation`) are added to the hull block:
        the linear system whose natural frequencies the body has.
        """
        mm, dd, kk = self.augmented_matrices(tank_model)
        n = self.n
        k_conn, d_conn = self.connector_linearisation
        kk[:n, :n] += self.line_stiffness + k_conn
        dd[:n, :n] += d_conn
        return mm, dd, kk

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

        mm, _, kk = self.linearised_matrices(tank_model)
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
