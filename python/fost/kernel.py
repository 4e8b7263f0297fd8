"""Radiation retardation kernels K(t) from frequency-domain coefficients (issue 3).

The radiation force of the Cummins equation is

    F_rad(t) = -A_inf x''(t) - int_0^t K(t - s) x'(s) ds,

with K (n, n) in N/m (N/rad, N m/m, N m/rad per DOF pair). The numerics are in the Rust core
(``fost_core::kernel``): Filon quadrature exact for the cubic-spline (or linear) interpolant of
the data on the user's own frequencies, a low-frequency extension, and a power-law
high-frequency tail integrated analytically with sine and cosine integrals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .errors import InputError
from .hydro import HydroData

__all__ = ["Kernel", "retardation"]

Method = Literal["damping", "added_mass", "combined"]

#: The recipe of WEC-Sim's BEMIO ``radiationIRF`` (source/functions/BEMIO/radiationIRF.m):
#: linear interpolation of B/w (BEMIO stores B/(rho w)) onto ``linspace(w_0, w_N, 1001)``,
#: trapezoid, no extension.
BEMIO_RECIPE: dict[str, Any] = {
    "method": "damping",
    "interpolation": "linear",
    "quadrature": "trapezoid",
    "n_resample": 1001,
    "tail": False,
    "low_frequency": False,
    "resample_over_omega": True,
}


@dataclass(frozen=True, eq=False)
class Kernel:
    """Retardation kernels of all DOF pairs, with the settings and error estimates.

    Attributes
    ----------
    t
        Times (n_t,) in s.
    values
        K(t) (n_t, n, n), N/m etc.; ``values[k, i, j]`` is the force in DOF i per unit velocity
        of DOF j, a time ``t[k]`` earlier (per unit time).
    settings
        Every option the kernel was computed with.
    error
        Estimated max_t error per pair (n, n): interpolation (linear vs cubic interpolant of the
        data, a conservative bound), plus the tail uncertainty (tail exponents n vs n + 1), plus
        for ``combined`` half the difference of the two forms.
    tail
        max_t |contribution of the high-frequency tail| per pair (n, n).
    tail_exponent
        Fitted exponent n of the damping tail B ~ w^-n per pair (0 where none).
    active
        Pairs computed (bool (n, n)); the others are zero (negligible coefficients).
    added_mass_inf
        A_inf (n, n) used (from the data, or estimated), or None for the damping form without it.
    dof_names
        Names of the n degrees of freedom.

    """

    t: NDArray[np.float64]
    values: NDArray[np.float64]
    settings: dict[str, Any]
    error: NDArray[np.float64]
    tail: NDArray[np.float64]
    tail_exponent: NDArray[np.float64]
    active: NDArray[np.bool_]
    added_mass_inf: NDArray[np.float64] | None = None
    dof_names: tuple[str, ...] = ()
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return int(self.values.shape[1])

    @property
    def dt(self) -> float:
        """Time step of the kernel (s) when the samples are uniform, else NaN."""
        d = np.diff(self.t)
        return float(d[0]) if d.size and np.allclose(d, d[0], rtol=1e-9, atol=0) else float("nan")

    def pairs(self) -> list[tuple[int, int]]:
        """Return the active (computed, non-zero) DOF pairs (i, j)."""
        return [(int(i), int(j)) for i, j in np.argwhere(self.active)]

    def relative_error(self) -> NDArray[np.float64]:
        """``error / max_t |K|`` per pair (0 for inactive pairs)."""
        peak = np.abs(self.values).max(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(peak > 0, self.error / np.where(peak > 0, peak, 1.0), 0.0)

    def __repr__(self) -> str:
        return (
            f"Kernel({self.n_dof} DOF, {len(self.pairs())} active pairs, {self.t.size} samples "
            f"{self.t[0]:g}..{self.t[-1]:g} s, method={self.settings.get('method')!r})"
        )


def _times(t: ArrayLike) -> NDArray[np.float64]:
    tt = v.real_array(t, "t", (None,))
    if tt.size == 0:
        raise InputError("t: is empty")
    if (tt < 0).any():
        raise InputError(f"t: times must be >= 0, got {tt.min()}")
    if (np.diff(tt) <= 0).any():
        raise InputError("t: must be strictly increasing")
    return tt


def retardation(
    hd: HydroData,
    t: ArrayLike,
    *,
    method: Method = "damping",
    tail: bool = True,
    low_frequency: bool = True,
    interpolation: Literal["cubic", "linear"] = "cubic",
    quadrature: Literal["filon", "trapezoid"] = "filon",
    domega: float | None = None,
    n_resample: int | None = None,
    recipe: Literal["bemio"] | None = None,
    tail_points: int = 5,
    zero_tol: float = 1e-8,
    added_mass_inf: ArrayLike | None = None,
) -> Kernel:
    """Radiation retardation kernels K(t) of every DOF pair of ``hd``.

    Parameters
    ----------
    hd
        Frequency-domain coefficients (``omega``, ``damping``; ``added_mass`` and A_inf for the
        added-mass forms).
    t
        Times (n_t,) in s, >= 0 and increasing.
    method
        ``"damping"``: K(t) = (2/pi) int_0^inf B(w) cos(w t) dw; ``"added_mass"``:
        K(t) = -(2/pi) int_0^inf w (A(w) - A_inf) sin(w t) dw; ``"combined"``: their mean
        (seed thesis eqs. 2.47, 2.48 and Fig. 4.3; Ogilvie 1964).
    tail
        Add the high-frequency tail beyond the last frequency W: B = B(W) (W/w)^n, n fitted to
        the last ``tail_points`` frequencies; A - A_inf = d/w^2 + e/w^4 with d = -K(0) (exact
        leading term) and e for continuity at W. Integrated analytically (Si, Ci, E_n).
    low_frequency
        Extend below the first frequency w_0: B linear to 0 at w = 0; A held at A(w_0), or
        linear to ``hd.added_mass_zero`` when given.
    interpolation, quadrature
        Interpolant of the data (``"cubic"`` spline or ``"linear"``) and the rule over the data
        range (``"filon"``: exact for the interpolant on the given frequencies; ``"trapezoid"``:
        the established codes' rule).
    domega, n_resample
        Resample the data (linear interpolation) with this step (rad/s) or onto this many
        uniform points between the first and last frequency, before integrating. Only for
        reproducing other codes or the thesis's frequency-step study: Filon integration on the
        data's own grid does not need it.
    recipe
        ``"bemio"``: WEC-Sim BEMIO ``radiationIRF`` (linear interpolation onto 1001 points over
        the data range, trapezoid, no extension); overrides the options above.
    tail_points
        Number of last frequencies the tail exponent is fitted to.
    zero_tol
        A pair is skipped (K = 0) when max |B_ij| < zero_tol sqrt(max|B_ii| max|B_jj|) (and
        likewise for A - A_inf in the added-mass forms).
    added_mass_inf
        A_inf (n, n) overriding ``hd.added_mass_inf``.

    Returns
    -------
    Kernel

    """
    tt = _times(t)
    opts: dict[str, Any] = {
        "method": method,
        "interpolation": interpolation,
        "quadrature": quadrature,
        "domega": domega,
        "n_resample": n_resample,
        "tail": bool(tail),
        "low_frequency": bool(low_frequency),
        "tail_points": int(tail_points),
        "zero_tol": float(zero_tol),
        "resample_over_omega": False,
    }
    if recipe is not None:
        if recipe != "bemio":
            raise InputError(f"recipe: unknown recipe {recipe!r} (known: 'bemio')")
        opts.update(BEMIO_RECIPE)
        opts["domega"] = None
    if opts["method"] not in ("damping", "added_mass", "combined"):
        raise InputError(f"method: unknown method {method!r}")
    n = hd.n_dof
    ainf = None
    if added_mass_inf is not None:
        ainf = v.real_array(added_mass_inf, "added_mass_inf", (n, n))
    elif hd.added_mass_inf is not None:
        ainf = hd.added_mass_inf
    if opts["method"] != "damping" and ainf is None:
        raise InputError(f"added_mass_inf: required by method={opts['method']!r}")
    values, tail_c, err, expo, act = _core.retardation(
        hd.omega,
        hd.damping,
        tt,
        added_mass=hd.added_mass if opts["method"] != "damping" else None,
        added_mass_inf=ainf if opts["method"] != "damping" else None,
        added_mass_zero=hd.added_mass_zero if opts["method"] != "damping" else None,
        **opts,
    )
    opts["recipe"] = recipe
    return Kernel(
        t=tt,
        values=values,
        settings=opts,
        error=err,
        tail=tail_c,
        tail_exponent=expo,
        active=act.astype(bool),
        added_mass_inf=None if ainf is None else np.array(ainf),
        dof_names=hd.dof_names,
        attrs=dict(hd.attrs),
    )
