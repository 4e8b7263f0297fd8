"""Retardation kernels of internal liquid (sloshing tanks) from an undamped added mass.

Seed thesis eq. 2.53: k(t) = -(1/pi) int_0^inf w (a(w) - a_inf) sin(w t) dw, with the load
F(t) = -a_inf x''(t) - int_{-inf}^{inf} k(tau) x'(t - tau) dtau (two-sided: periodic steady
states only). k is ODD in t, k(-t) = -k(t), not even as the thesis's eq. 2.52 states: with no
damping the load is in phase with the acceleration, so the Fourier transform of k,
i w (a(w) - a_inf), is imaginary and odd in w (derivation in ``fost_core::kernel::internal``).

Poles of a(w) at the sloshing frequencies are treated as poles: the terms
m_n w_n^2 / (w_n^2 - w^2) have the closed-form transform (1/2) m_n w_n^2 cos(w_n t) sgn(t)
(Gradshteyn & Ryzhik 3.723.5), and only the smooth remainder is integrated (Filon), so the
result does not depend on a frequency step. The numerics are in the Rust core.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .constants import G
from .errors import InputError

__all__ = ["InternalKernel", "heave_correction", "internal_retardation"]


@dataclass(frozen=True, eq=False)
class InternalKernel:
    """An internal-liquid kernel k(t) and the decomposition of a(w) it used.

    Attributes
    ----------
    t
        Times (n_t,) in s (any sign).
    values
        k(t) (n_t, n, n) in N/m (N s/m per second), odd in t; k(0) = 0.
    poles
        Pole (sloshing) frequencies (n_p,) in rad/s.
    pole_masses
        m_n (n_p, n, n) in kg (kg m, kg m^2), given or fitted.
    added_mass_inf
        a_inf (n, n), given or fitted.
    remainder
        max_w |a - a_inf - pole terms| (n, n): the part integrated numerically.
    settings
        Options used.

    """

    t: NDArray[np.float64]
    values: NDArray[np.float64]
    poles: NDArray[np.float64]
    pole_masses: NDArray[np.float64]
    added_mass_inf: NDArray[np.float64]
    remainder: NDArray[np.float64]
    settings: dict[str, object]


def _as_cube(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n_w,) -> (n_w, 1, 1): one DOF keeps the (n, n) layout."""
    return np.ascontiguousarray(a[:, None, None]) if a.ndim == 1 else a


def internal_retardation(
    omega: ArrayLike,
    a_internal: ArrayLike,
    t: ArrayLike,
    *,
    poles: Sequence[float] | None = None,
    pole_masses: ArrayLike | None = None,
    added_mass_inf: ArrayLike | None = None,
    tail: bool = True,
    domega: float | None = None,
) -> InternalKernel:
    """Kernel of an internal liquid from its added mass a(w) (no damping), poles as poles.

    Parameters
    ----------
    omega
        Frequencies (n_w,) in rad/s, > 0, increasing; no frequency may equal a pole.
    a_internal
        a(w) (n_w,) or (n_w, n, n), e.g. total minus external added mass of a BEM run with
        internal tanks (see :func:`heave_correction` for heave), or an analytic tank's.
    t
        Times (n_t,) in s; negative times allowed (k is odd).
    poles
        Sloshing frequencies w_n (rad/s). ``None``: found where a diagonal entry of a(w) jumps
        from large positive to large negative values.
    pole_masses
        m_n (n_p,) or (n_p, n, n) in a(w)'s units, e.g. an analytic tank's modal masses; fitted
        near each pole when ``None``.
    added_mass_inf
        a_inf; fitted to the highest frequencies when ``None``.
    tail
        Integrate the remainder's w^-2 tail beyond the last frequency analytically.
    domega
        Reproduce the thesis's procedure instead (linear resampling with this step, trapezoid,
        no pole treatment; its Figs. 4.5, 4.9, 4.10 study this step). Needs ``added_mass_inf``
        or fits it as above.

    Returns
    -------
    InternalKernel

    """
    w = v.frequencies(omega, "omega")
    a = _as_cube(v.real_array(a_internal, "a_internal"))
    if a.shape[0] != w.size or a.shape[1] != a.shape[2]:
        raise InputError(f"a_internal: shape {a.shape}, expected ({w.size},) or ({w.size}, n, n)")
    n = a.shape[1]
    tt = v.real_array(t, "t", (None,))
    found = list(poles) if poles is not None else _core.detect_poles(w, a)
    p = np.array(sorted(float(x) for x in found))
    pm = None
    if pole_masses is not None:
        pm = v.real_array(pole_masses, "pole_masses")
        pm = np.ascontiguousarray(pm.reshape(p.size, 1, 1) if pm.ndim == 1 else pm)
        if pm.shape != (p.size, n, n):
            raise InputError(f"pole_masses: shape {pm.shape}, expected ({p.size}, {n}, {n})")
    ai = None
    if added_mass_inf is not None:
        ai = v.real_array(added_mass_inf, "added_mass_inf")
        ai = np.ascontiguousarray(np.reshape(ai, (n, n)))
    k = _core.internal_retardation(
        w, a, tt, [float(x) for x in p], pole_masses=pm, added_mass_inf=ai, tail=tail
    )
    ainf = k.added_mass_inf
    values = (
        k.values
        if domega is None
        else _core.internal_retardation_resampled(w, a, ainf, tt, float(domega))
    )
    return InternalKernel(
        t=tt,
        values=values,
        poles=p,
        pole_masses=k.pole_masses,
        added_mass_inf=ainf,
        remainder=k.remainder,
        settings={
            "tail": tail,
            "domega": domega,
            "poles_given": poles is not None,
            "masses_given": pole_masses is not None,
        },
    )


def heave_correction(
    omega: ArrayLike,
    a33_total: ArrayLike,
    a33_external: ArrayLike,
    c33_tank: float,
    *,
    g: float = G,
    depth: float = math.inf,
) -> NDArray[np.float64]:
    """Internal-liquid heave added mass from BEM runs with and without tanks (thesis eq. 4.5).

    a33_int(w) = A33_total(w) - A33_external(w) - C33_tank / (g k), with k the wave number
    (w^2 = g k tanh(k h); k = w^2/g in deep water): the BEM run with internal tanks books the
    tanks' free-surface heave restoring C33_tank (N/m) as a frequency-dependent added mass.

    Returns
    -------
    ndarray
        a33_int (n_w,) in kg.

    """
    w = v.frequencies(omega, "omega")
    at = v.real_array(a33_total, "a33_total", (w.size,))
    ae = v.real_array(a33_external, "a33_external", (w.size,))
    return _core.heave_correction(w, at, ae, float(c33_tank), g=float(g), depth=float(depth))
