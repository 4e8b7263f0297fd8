"""Extreme values of ensembles: Gumbel fits over seeds and the Rayleigh estimate.

One 3-hour maximum is a single draw of a random variable; DNV-RP-C205 (2010, sec. 3.7.3) and
DNV-RP-C103 ask for several seeds per sea state and a fitted extreme-value distribution. Here the
maxima over seeds are fitted by a Gumbel distribution F(x) = exp(-exp(-(x - mu) / beta))
(Gumbel 1958, *Statistics of Extremes*), by the method of moments or by maximum likelihood
(Coles 2001, *An Introduction to Statistical Modeling of Extreme Values*, sec. 3.3), giving the
most probable maximum (the mode mu) and any percentile with asymptotic (delta-method) confidence
intervals; for comparison, the Rayleigh estimate sigma sqrt(2 ln N), N = T / Tz, from one run's
spectral moments m0 = var(x), m2 = var(x') (Longuet-Higgins 1952). The numerics are in Rust
(``fost_core::extremes``; formulas and references there).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .errors import InputError

__all__ = [
    "GumbelFit",
    "RayleighMaximum",
    "extreme_values",
    "fit_gumbel",
    "rayleigh_maximum",
    "spectral_moments",
]

_GumbelMethod = Literal["mle", "moments"]
_METHODS: dict[str, _GumbelMethod] = {
    "mle": "mle",
    "maximum_likelihood": "mle",
    "moments": "moments",
}
_MODE = float(np.exp(-1.0))  # F(mu) = e^-1: the mode's probability


def _method(method: str) -> _GumbelMethod:
    try:
        return _METHODS[method]
    except KeyError:
        raise InputError(f"method: expected 'mle' or 'moments', got {method!r}") from None


@dataclass(frozen=True)
class GumbelFit:
    """A Gumbel distribution fitted to maxima (one per run).

    Attributes
    ----------
    location, scale
        mu (the mode: the most probable maximum) and beta > 0, in the unit of the maxima
        (beta = 0 for maxima without spread: the degenerate distribution, a step at mu).
    n
        Number of maxima fitted.
    method
        ``"mle"`` or ``"moments"``.
    maxima
        The fitted values.

    """

    location: float
    scale: float
    n: int
    method: str
    maxima: NDArray[np.float64]
    _fit: _core.GumbelFit = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # the core's fit from these parameters: quantiles and intervals without refitting
        object.__setattr__(
            self, "_fit", _core.GumbelFit(self.location, self.scale, self.n, _method(self.method))
        )

    def __reduce__(self) -> tuple[Any, ...]:
        # pickled by its fields; the core's fit is remade from them
        return (type(self), (self.location, self.scale, self.n, self.method, self.maxima))

    @classmethod
    def _of(cls, fit: _core.GumbelFit, maxima: NDArray[np.float64]) -> GumbelFit:
        return cls(fit.location, fit.scale, fit.n, fit.method, maxima)

    @property
    def most_probable(self) -> float:
        """The most probable maximum, mu."""
        return self.location

    def cdf(self, x: ArrayLike) -> NDArray[np.float64]:
        """F(x) = exp(-exp(-(x - mu) / beta)); a step at mu for the degenerate fit (beta = 0)."""
        x = np.asarray(x, dtype=float)
        if self.scale == 0.0:
            return np.where(x >= self.location, 1.0, 0.0)
        return np.exp(-np.exp(-(x - self.location) / self.scale))

    def quantile(self, probability: float) -> float:
        """Return the p-quantile mu - beta ln(-ln p) (p = e^-1 gives the mode)."""
        return self._fit.quantile(float(probability))

    def interval(self, probability: float, confidence: float = 0.9) -> tuple[float, float]:
        """Two-sided asymptotic confidence interval of the p-quantile at level ``confidence``."""
        return self._fit.quantile_interval(float(probability), float(confidence))


def fit_gumbel(maxima: ArrayLike, *, method: str = "mle") -> GumbelFit:
    """Fit a Gumbel distribution to maxima (at least 3; NaN entries are dropped).

    Parameters
    ----------
    maxima
        One maximum per run (e.g. per seed of one sea state).
    method
        ``"mle"`` (maximum likelihood, Coles 2001 sec. 3.3) or ``"moments"``
        (beta = s sqrt(6) / pi, mu = mean - 0.5772 beta; Gumbel 1958).

    """
    m = _method(method)
    x = np.asarray(maxima, dtype=float).ravel()
    x = x[~np.isnan(x)]
    (fit,) = _core.gumbel_fits(np.ascontiguousarray(x[None, :]), method=m)
    return GumbelFit._of(fit, x)


@dataclass(frozen=True)
class RayleighMaximum:
    """The Rayleigh estimate of the largest value above the mean in a duration.

    Attributes
    ----------
    tz
        Mean zero up-crossing period 2 pi sqrt(m0 / m2) (s).
    n_cycles
        N = duration / tz.
    most_probable
        sigma sqrt(2 ln N).
    expected
        sigma (sqrt(2 ln N) + 0.5772 / sqrt(2 ln N)).
    quantile
        The ``probability``-quantile sigma sqrt(-2 ln(1 - p^(1/N))).
    probability
        The p of ``quantile``.

    """

    tz: NDArray[np.float64]
    n_cycles: NDArray[np.float64]
    most_probable: NDArray[np.float64]
    expected: NDArray[np.float64]
    quantile: NDArray[np.float64]
    probability: float


def rayleigh_maximum(
    std: ArrayLike, std_velocity: ArrayLike, duration: float, *, probability: float = 0.9
) -> RayleighMaximum:
    """Rayleigh estimate of the maximum from m0 = std^2 and m2 = std_velocity^2.

    Assumes a stationary, narrow-banded Gaussian response whose N = duration / Tz peaks are
    independent and Rayleigh distributed (Longuet-Higgins 1952; Rice 1945 for Tz). The values
    are measured from the mean. Arrays of any (matching) shape are accepted.
    """
    s = np.asarray(std, dtype=float)
    sv = np.asarray(std_velocity, dtype=float)
    if s.shape != sv.shape:
        raise InputError(f"std_velocity: shape {sv.shape}, std has {s.shape}")
    out = _core.rayleigh_estimate(
        np.ascontiguousarray(s.ravel() ** 2),
        np.ascontiguousarray(sv.ravel() ** 2),
        duration=v.positive(duration, "duration"),
        probability=float(probability),
    )
    return RayleighMaximum(
        tz=out.tz.reshape(s.shape),
        n_cycles=out.n_cycles.reshape(s.shape),
        most_probable=out.most_probable.reshape(s.shape),
        expected=out.expected.reshape(s.shape),
        quantile=out.quantile.reshape(s.shape),
        probability=out.probability,
    )


def spectral_moments(
    omega: ArrayLike, spectrum: ArrayLike, orders: tuple[int, ...] = (0, 2)
) -> NDArray[np.float64]:
    """Moments m_k = int w^k S(w) dw (trapezoid rule, in Rust) of spectra (n_w,) or (n_w, n_ch).

    Returns (len(orders),) or (len(orders), n_ch).
    """
    w = v.frequencies(omega, "omega")
    s = np.asarray(spectrum, dtype=float)
    one = s.ndim == 1
    s2 = np.ascontiguousarray(s[:, None] if one else s)
    m = _core.spectral_moments(w, s2, [int(k) for k in orders])
    return m[:, 0] if one else m


def _grouped(ds: Any, name: str) -> tuple[NDArray[np.float64], list[str], dict[str, Any]]:
    """Values of ``name`` as (groups, channel, seed), the group dims and their coordinates."""
    da = ds[name]
    if "seed" in da.dims:
        group = [d for d in da.dims if d not in ("seed",)]
        arr = da.transpose(*group, "seed").values
        return arr, group, {d: ds[d] for d in group if d in ds.coords}
    if "run" not in da.dims:
        raise InputError(f"{name}: expected a 'seed' or 'run' dimension, got {da.dims}")
    chans = [d for d in da.dims if d != "run"]
    labels = ds["sea_state"].values if "sea_state" in ds.coords else np.zeros(ds.sizes["run"], int)
    groups = np.unique(labels)
    n_max = max(int((labels == g).sum()) for g in groups)
    vals = da.transpose("run", *chans).values
    arr = np.full((groups.size, *vals.shape[1:], n_max), np.nan)
    for gi, g in enumerate(groups):
        sel = vals[labels == g]
        arr[gi, ..., : sel.shape[0]] = np.moveaxis(sel, 0, -1)
    coords = {"sea_state": groups, **{d: ds[d] for d in chans if d in ds.coords}}
    return arr, ["sea_state", *chans], coords


def extreme_values(
    stats: Any,
    *,
    variables: tuple[str, ...] = ("max", "tension_max"),
    probability: float = 0.9,
    confidence: float = 0.9,
    method: str = "mle",
) -> Any:
    """Gumbel fits of the maxima over seeds, per sea state and channel, and the Rayleigh estimate.

    Parameters
    ----------
    stats
        The statistics of :func:`fost.simulate_many` (runs grouped by their ``sea_state``
        coordinate, or all one sea state without it) or of :func:`fost.sweep` (dims ``case``,
        ``seed``).
    variables
        Variables of ``stats`` to fit; names ending in ``min`` are fitted as maxima of the
        negated values and reported back in sign (their lower bound is the extreme).
    probability
        The percentile p of the maximum reported besides the most probable value (e.g. 0.9).
    confidence
        Level of the two-sided confidence intervals.
    method
        ``"mle"`` or ``"moments"``.

    Returns
    -------
    xarray.Dataset
        For each variable V: ``V_mpm`` (the Gumbel mode), ``V_mpm_lower``, ``V_mpm_upper``,
        ``V_p`` (the p-quantile), ``V_p_lower``, ``V_p_upper``, ``V_location``, ``V_scale``;
        for the motions (``max``/``min``): ``rayleigh_mpm`` and ``rayleigh_p``, the mean plus
        (for ``min``: minus) the Rayleigh estimates from the first seed's run alone.

    """
    import xarray as xr

    m = _method(method)
    out: dict[str, Any] = {}
    coords: dict[str, Any] = {}
    for name in variables:
        if name not in stats:
            raise InputError(f"variables: {name!r} is not in the statistics")
        sign = -1.0 if name.endswith("min") else 1.0
        arr, dims, c = _grouped(stats, name)
        coords.update(c)
        if arr.shape[-1] < 3 or 0 in arr.shape:
            if 0 in arr.shape[:-1]:
                continue
            raise InputError(f"{name}: {arr.shape[-1]} runs per sea state; a fit needs >= 3")
        flat = np.ascontiguousarray(sign * arr.reshape(-1, arr.shape[-1]))
        # maxima without spread (a DOF the sea does not excite) get the core's degenerate fit
        t = _fit_table(
            _core.gumbel_fits(flat, method=m), float(probability), float(confidence), arr.shape[:-1]
        )
        if sign < 0:
            # a minimum is the maximum of -x: its bounds swap when the sign is restored
            t["mpm_lower"], t["mpm_upper"] = t["mpm_upper"], t["mpm_lower"]
            t["p_lower"], t["p_upper"] = t["p_upper"], t["p_lower"]
        for suffix in ("mpm", "mpm_lower", "mpm_upper", "p", "p_lower", "p_upper", "location"):
            out[f"{name}_{suffix}"] = (dims, sign * t[suffix])
        out[f"{name}_scale"] = (dims, t["scale"])
        if name in ("max", "min"):
            out.update(_rayleigh(stats, sign, probability))
    ds = xr.Dataset(out, coords=coords)
    ds.attrs.update(probability=float(probability), confidence=float(confidence), method=m)
    return ds


def _fit_table(
    fits: list[_core.GumbelFit], p: float, c: float, shape: tuple[int, ...]
) -> dict[str, NDArray[np.float64]]:
    """Named arrays of ``shape`` from the fits: location, scale, mode and p-quantile intervals."""

    def table(values: list[float]) -> NDArray[np.float64]:
        return np.asarray(values, dtype=float).reshape(shape)

    mode = [f.quantile_interval(_MODE, c) for f in fits]
    quantile = [f.quantile_interval(p, c) for f in fits]
    location = table([f.location for f in fits])
    return {
        "location": location,
        "scale": table([f.scale for f in fits]),
        "mpm": location,
        "mpm_lower": table([lo for lo, _ in mode]),
        "mpm_upper": table([hi for _, hi in mode]),
        "p": table([f.quantile(p) for f in fits]),
        "p_lower": table([lo for lo, _ in quantile]),
        "p_upper": table([hi for _, hi in quantile]),
    }


def _rayleigh(stats: Any, sign: float, probability: float) -> dict[str, Any]:
    dur = float(stats.attrs.get("analysed_duration", 0.0))
    if dur <= 0:
        raise InputError("stats: no analysed_duration attribute for the Rayleigh estimate")
    first = stats.isel(seed=0) if "seed" in stats.dims else _first_runs(stats)
    mean, std, vstd = first["mean"], first["std"], first["velocity_std"]
    r = rayleigh_maximum(std.values, vstd.values, dur, probability=probability)
    dims = list(std.dims)
    return {
        "rayleigh_mpm": (dims, mean.values + sign * r.most_probable),
        "rayleigh_p": (dims, mean.values + sign * r.quantile),
    }


def _first_runs(stats: Any) -> Any:
    """Return the first run of each sea state, indexed by ``sea_state``."""
    if "sea_state" not in stats.coords:
        return stats.isel(run=[0]).rename(run="sea_state").assign_coords(sea_state=[0])
    labels = stats["sea_state"].values
    groups = np.unique(labels)
    idx = [int(np.flatnonzero(labels == g)[0]) for g in groups]
    return (
        stats.isel(run=idx)
        .drop_vars("sea_state")
        .rename(run="sea_state")
        .assign_coords(sea_state=groups)
    )
