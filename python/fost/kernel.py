"""Radiation retardation kernels K(t) from frequency-domain coefficients.

The radiation force of the Cummins equation is

    F_rad(t) = -A_inf x''(t) - int_0^t K(t - s) x'(s) ds,

with K (n, n) in N/m (N/rad, N m/m, N m/rad per DOF pair). The numerics are in the Rust core
(``fost_core::kernel``): Filon quadrature exact for the cubic-spline (or linear) interpolant of
the data on the user's own frequencies, a low-frequency extension, and a power-law
high-frequency tail integrated analytically with sine and cosine integrals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from ._exchange import implementation
from ._memory import require
from .errors import InputError
from .hydro import HydroData

__all__ = [
    "Kernel",
    "KernelCheck",
    "WorstError",
    "estimate_added_mass_inf",
    "kramers_kronig",
    "retardation",
]

Method = Literal["damping", "added_mass", "combined"]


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

    def significant(self, tol: float = 1e-2) -> NDArray[np.bool_]:
        """Pairs whose max_t |K_ij| >= tol sqrt(max|K_ii| max|K_jj|) (bool (n, n)).

        ``active`` keeps every pair above numerical zero (1e-8 by default); BEM data of
        symmetric hulls carry many coupling pairs at 1e-6..1e-3 of the diagonal that are
        numerical noise. A time integrator can skip the pairs outside this mask (the
        state-space fit drops them with the same rule, ``drop_tol``).
        """
        peak = np.abs(self.values).max(axis=0)
        d = np.diag(peak)
        return self.active & (peak >= tol * np.sqrt(np.outer(d, d)))

    def relative_error(self) -> NDArray[np.float64]:
        """``error / max_t |K|`` per pair (0 for inactive pairs)."""
        peak = np.abs(self.values).max(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(peak > 0, self.error / np.where(peak > 0, peak, 1.0), 0.0)

    def check(self, hd: HydroData, *, spike_threshold: float = 0.1) -> KernelCheck:
        """Compare A and B rebuilt from K (Kramers-Kronig) with the data, and flag non-causal data.

        Parameters
        ----------
        hd
            The coefficients the kernel was computed from (or others to compare with).
        spike_threshold
            A frequency is an irregular-frequency spike when B (or A) there differs from both
            neighbours, in the same sense, by more than this fraction of max|B|
            (max|A - A_inf|).

        Returns
        -------
        KernelCheck
            Per pair (n, n): ``damping_error`` = max_w |B_rebuilt - B| / max_w |B| and
            ``added_mass_error`` = max_w |A_rebuilt - A| / max_w |A - A_inf| (the thesis's
            Figs. 4.4 and 4.8 as numbers), the rebuilt arrays, and ``warnings``.

        """
        ainf = self.added_mass_inf
        if ainf is None:
            ainf = hd.added_mass_inf
        if ainf is None:
            ainf, _ = estimate_added_mass_inf(hd)
        a, b = kramers_kronig(self, hd.omega, ainf)
        n = self.n_dof
        excess = hd.added_mass - ainf[None]
        with np.errstate(invalid="ignore", divide="ignore"):
            bscale = np.abs(hd.damping).max(axis=0)
            ascale = np.abs(excess).max(axis=0)
            berr = np.where(bscale > 0, np.abs(b - hd.damping).max(axis=0) / bscale, 0.0)
            aerr = np.where(ascale > 0, np.abs(a - hd.added_mass).max(axis=0) / ascale, 0.0)
        warnings: list[str] = []
        names = self.dof_names or tuple(str(k) for k in range(n))
        wmax = float(hd.omega[-1])
        for i in range(n):
            bii = hd.damping[:, i, i]
            scale = float(np.abs(bii).max())
            # skip DOFs without damping to speak of (B/w negligible against the added mass)
            if scale < 1e-6 * wmax * float(np.abs(hd.added_mass[:, i, i]).max()):
                continue
            neg = bii < -1e-6 * scale
            if neg.any():
                k = int(np.argmin(bii))
                warnings.append(
                    f"damping[{names[i]}, {names[i]}] is negative at {int(neg.sum())} frequencies "
                    f"(min {bii[k]:.4g} at {hd.omega[k]:.4g} rad/s): not causal/passive"
                )
        diag_b = np.sqrt(np.abs(np.outer(np.diag(bscale), np.diag(bscale))))
        for i, j in self.pairs():
            if bscale[i, j] < 1e-3 * diag_b[i, j]:
                continue  # numerical noise of a pair that symmetry makes zero
            for label, y, sc in (
                ("damping", hd.damping[:, i, j], bscale[i, j]),
                ("added_mass", hd.added_mass[:, i, j], ascale[i, j]),
            ):
                ks = _spikes(hd.omega, y, spike_threshold * sc)
                if ks:
                    at = ", ".join(f"{hd.omega[k]:.4g}" for k in ks[:8])
                    more = f" and {len(ks) - 8} more" if len(ks) > 8 else ""
                    warnings.append(
                        f"{label}[{names[i]}, {names[j]}] has {len(ks)} spike(s) at {at}{more} "
                        "rad/s (irregular frequencies?)"
                    )
        diag_a = np.sqrt(np.abs(np.outer(np.diag(ascale), np.diag(ascale))))
        live_a, live_b = _live_dofs(np.diag(ascale)), _live_dofs(np.diag(bscale))
        return KernelCheck(
            omega=hd.omega,
            added_mass=a,
            damping=b,
            added_mass_error=aerr,
            damping_error=berr,
            warnings=warnings,
            dof_names=tuple(names),
            significant_added_mass=(ascale >= 1e-3 * diag_a) & np.outer(live_a, live_a),
            significant_damping=(bscale >= 1e-3 * diag_b) & np.outer(live_b, live_b),
        )

    def to_netcdf(self, path: str | PathLike[str]) -> Path:
        """Write to NetCDF4 (``kernel`` on time x influenced_dof x radiating_dof, CF units)."""
        return implementation("Kernel.to_netcdf")(self, path)

    @classmethod
    def from_netcdf(cls, path: str | PathLike[str]) -> Kernel:
        """Read a file written by :meth:`to_netcdf` (exactly)."""
        return implementation("Kernel.from_netcdf")(path)

    def __repr__(self) -> str:
        return (
            f"Kernel({self.n_dof} DOF, {len(self.pairs())} active pairs, {self.t.size} samples "
            f"{self.t[0]:g}..{self.t[-1]:g} s, method={self.settings.get('method')!r})"
        )


@dataclass(frozen=True, eq=False)
class KernelCheck:
    """Result of :meth:`Kernel.check`: Kramers-Kronig consistency of a kernel with its data."""

    omega: NDArray[np.float64]
    added_mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    added_mass_error: NDArray[np.float64]
    damping_error: NDArray[np.float64]
    warnings: list[str]

    dof_names: tuple[str, ...] = ()
    significant_added_mass: NDArray[np.bool_] | None = None
    significant_damping: NDArray[np.bool_] | None = None

    def worst(self) -> WorstError:
        """Return the largest relative errors of A and B, and the pairs where they occur.

        Pairs that are numerically zero (their largest |A - A_inf| or |B| below 1e-3 of the
        geometric mean of their two diagonal terms, e.g. those that symmetry makes zero) are
        left out: their relative error is noise over noise.
        """

        def pick(
            err: NDArray[np.float64], keep: NDArray[np.bool_] | None
        ) -> tuple[float, tuple[str, str]]:
            e = np.where(keep if keep is not None else True, err, -np.inf)
            i, j = np.unravel_index(int(np.argmax(e)), e.shape)
            names = self.dof_names or tuple(str(k) for k in range(err.shape[0]))
            return (float(err[i, j]) if np.isfinite(e[i, j]) else 0.0), (names[i], names[j])

        a, ap = pick(self.added_mass_error, self.significant_added_mass)
        b, bp = pick(self.damping_error, self.significant_damping)
        return WorstError(a, ap, b, bp)


class WorstError(NamedTuple):
    """The largest Kramers-Kronig errors of a :class:`KernelCheck` and where they occur.

    ``added_mass`` = max_w |A_rebuilt - A| / max_w |A - A_inf| at the pair ``added_mass_pair``;
    ``damping`` = max_w |B_rebuilt - B| / max_w |B| at ``damping_pair`` (fractions).
    """

    added_mass: float
    added_mass_pair: tuple[str, str]
    damping: float
    damping_pair: tuple[str, str]

    def __str__(self) -> str:
        return (
            f"added mass {100 * self.added_mass:.3g} % at {'/'.join(self.added_mass_pair)}, "
            f"damping {100 * self.damping:.3g} % at {'/'.join(self.damping_pair)} "
            "(relative to each pair's own peak; numerically zero pairs left out)"
        )


def _live_dofs(scale: NDArray[np.float64]) -> NDArray[np.bool_]:
    """DOFs whose diagonal coefficient is more than 1e-6 of the largest of its kind.

    Kinds: translations and rotations (DOF index mod 6 below or above 3), so that units compare;
    e.g. a sphere's yaw added mass (zero but for round-off) is not a DOF to speak of.
    """
    rot = np.arange(scale.size) % 6 >= 3
    out = np.ones(scale.size, bool)
    for kind in (rot, ~rot):
        if kind.any():
            out[kind] = scale[kind] > 1e-6 * scale[kind].max()
    return out


def _spikes(omega: NDArray[np.float64], y: NDArray[np.float64], height: float) -> list[int]:
    """Return the indices where y jumps by more than ``height`` from both neighbours alike."""
    if y.size < 3 or height <= 0:
        return []
    left = y[1:-1] - y[:-2]
    right = y[1:-1] - y[2:]
    spike = (left * right > 0) & (np.abs(left) > height) & (np.abs(right) > height)
    return [int(k) + 1 for k in np.flatnonzero(spike)]


def _times(t: ArrayLike) -> NDArray[np.float64]:
    tt = v.real_array(t, "t", (None,))
    if tt.size == 0:
        raise InputError("t: is empty")
    if (tt < 0).any():
        raise InputError(f"t: times must be >= 0, got {tt.min()}")
    if (np.diff(tt) <= 0).any():
        raise InputError("t: must be strictly increasing")
    return tt


# the options a named recipe sets (_core.KernelSettings.recipe); the others stay the caller's
_RECIPE_OPTIONS = (
    "method",
    "interpolation",
    "quadrature",
    "domega",
    "n_resample",
    "tail",
    "low_frequency",
    "resample_over_omega",
    "zero_tol",
)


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
    omega_range: tuple[float, float] | None = None,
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
        (Ogilvie 1964; compared in the seed thesis, Fig. 4.3).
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
        ``"bemio"``: WEC-Sim BEMIO ``radiationIRF`` (linear interpolation of B/w onto 1001
        points over the data range, trapezoid, no extension, every pair computed); overrides
        the options above.
    omega_range
        (w_min, w_max) of the resampled grid, inside the data (BEMIO's ``wMin``, ``wMax``);
        needs ``n_resample``/``domega`` (or the recipe) and no tail.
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
    if omega_range is not None:
        lo, hi = (float(x) for x in omega_range)
        opts["omega_range"] = (lo, hi)
    if recipe is not None:
        named = _core.KernelSettings.recipe(recipe)
        opts.update({k: getattr(named, k) for k in _RECIPE_OPTIONS})
    if opts["method"] not in ("damping", "added_mass", "combined"):
        raise InputError(f"method: unknown method {method!r}")
    n = hd.n_dof
    # the transforms hold complex (n_t, n_omega) tables and the kernel (n_t, n, n) values
    n_w = max(
        hd.n_omega,
        int(n_resample or 0),
        int((hd.omega[-1] - hd.omega[0]) / domega) + 1 if domega else 0,
    )
    require(
        tt.size * (32.0 * n_w + 32.0 * n * n),
        f"retardation: kernels at {tt.size:.4g} times for {n} DOFs and {n_w} frequencies",
        "use fewer times (a kernel is needed only to its decay, e.g. 60 s at the run's dt)",
    )
    ainf = None
    if added_mass_inf is not None:
        ainf = v.real_array(added_mass_inf, "added_mass_inf", (n, n))
    elif hd.added_mass_inf is not None:
        ainf = hd.added_mass_inf
    if opts["method"] != "damping" and ainf is None:
        ainf, _ = estimate_added_mass_inf(hd)
    k = _core.retardation(
        hd.omega,
        hd.damping,
        tt,
        _core.KernelSettings(**opts),
        added_mass=hd.added_mass if opts["method"] != "damping" else None,
        added_mass_inf=ainf if opts["method"] != "damping" else None,
        added_mass_zero=hd.added_mass_zero if opts["method"] != "damping" else None,
    )
    opts["recipe"] = recipe
    return Kernel(
        t=tt,
        values=k.values,
        settings=opts,
        error=k.error,
        tail=k.tail,
        tail_exponent=k.tail_exponent,
        active=k.active,
        added_mass_inf=None if ainf is None else np.array(ainf),
        dof_names=hd.dof_names,
        attrs=dict(hd.attrs),
    )


def kramers_kronig(
    kernel: Kernel, omega: ArrayLike, added_mass_inf: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rebuild A(w) and B(w) from a kernel (seed thesis eqs. 2.49, 2.50; Ogilvie 1964).

    A(w) = A_inf - (1/w) int_0^T K(t) sin(w t) dt and B(w) = int_0^T K(t) cos(w t) dt, by
    Filon quadrature exact for the cubic-spline interpolant of K on its own samples (T: the
    last sample; K must have decayed there). At w = 0, A(0) = A_inf - int t K dt.

    Parameters
    ----------
    kernel
        A :class:`Kernel`.
    omega
        Frequencies (n_w,) in rad/s, >= 0 and increasing.
    added_mass_inf
        A_inf (n, n).

    Returns
    -------
    (A, B)
        Arrays (n_w, n, n) in the units of the data.

    """
    w = v.frequencies(omega, "omega")
    n = kernel.n_dof
    ai = v.real_array(added_mass_inf, "added_mass_inf", (n, n))
    return _core.kramers_kronig(kernel.t, kernel.values, w, ai)


def estimate_added_mass_inf(
    hd: HydroData, *, duration: float | None = None, tail: bool = True
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Estimate A_inf from the damping by Ogilvie's relation, robustly over frequencies.

    A_inf = A(w) + (1/w) int_0^inf K(t) sin(w t) dt holds at every w (Ogilvie 1964; seed
    thesis eq. 2.49), with K from the damping form (:func:`retardation` defaults, tail
    included). Each data frequency gives one estimate; the result is their median and the
    spread 1.4826 times their median absolute deviation.

    Parameters
    ----------
    hd
        Coefficients (``added_mass`` and ``damping``); ``hd.added_mass_inf`` is not used.
    duration
        Length of the kernel used, s (default 2 pi / smallest frequency step, in [60, 600]).
    tail
        Include the high-frequency tail of the damping in K.

    Returns
    -------
    (A_inf, spread)
        Arrays (n, n) in kg, kg m, kg m^2.

    """
    ainf, spread, _ = _core.estimate_added_mass_inf(
        hd.omega, hd.damping, hd.added_mass, duration=duration, tail=tail
    )
    return ainf, spread
