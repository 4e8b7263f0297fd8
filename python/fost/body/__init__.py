"""Floating bodies for the time and frequency domains: :class:`Body` and the tank protocol.

A :class:`Body` gathers one or several hulls (from multi-body BEM data, with their
hydrodynamic coupling), their mass, hydrostatics, viscous damping, moorings, connectors and
internal tanks. It gives the frequency-domain RAO (:meth:`Body.rao`) and prepares the Rust
time-domain system (:meth:`Body.prepare`, used by :func:`fost.simulate`).

Its parts follow the flow: :mod:`fost.body.assembly` (what the body is made of and the matrices
and static loads built from it), :mod:`fost.body.frequency` (RAO, excitation and drift tables)
and :mod:`fost.body.time_domain` (radiation memory, augmented matrices, the prepared Rust
system); :mod:`fost.body.protocols` says what a tank, kernel or state space must provide.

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

from .frequency import BodyFrequencyDomain
from .frequency import _heading_interp as _heading_interp
from .protocols import KernelLike, StateSpaceLike, TankLike
from .time_domain import BodyTimeDomain
from .time_domain import _Prepared as _Prepared

__all__ = ["Body", "KernelLike", "StateSpaceLike", "TankLike"]


class Body(BodyFrequencyDomain, BodyTimeDomain):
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
        Retardation kernel (:class:`KernelLike`); when needed and not given, computed with
        ``fost.retardation`` at t = 0, 0.05, ..., 60 s (:attr:`kernel`).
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
