"""Waves: regular waves, JONSWAP / Pierson-Moskowitz / user spectra, and elevation records.

Each wave realises, for a body, the wave elevation at the origin and the excitation force on the
half-step grid ``t_j = j h`` (h = dt / 2) that the RK4 integrator needs, plus the mean drift
force where the data give drift coefficients. Irregular seas are synthesised by inverse FFT on
the frequency grid ``w_k = k dw``, ``dw = 2 pi / (N h)`` with ``N h`` at least the simulated
duration, so the realisation does not repeat within the run (the random phases come from
ChaCha20 seeded with ``seed``, identical on every platform). The components are band-limited
(up to 6 w_p, a few per cent of the N / 2 bins), so the core evaluates the length-N transform
as L short ones of length N / L (polyphase, ``rust/fost-core/src/waves/polyphase.rs``), on
rayon's threads, channels with zero excitation skipped; the numbers equal the single FFT's to
rounding. A run need not hold that table: :meth:`_Spectral.stream` gives the same sea as a
``fost._core.ChunkedSea``, which the integrator fills a time chunk at a time as it reads it (a
chirp-z transform per chunk, ``rust/fost-core/src/waves/chunked.rs``; equal to the table to
rounding), so a run's memory does not grow with its duration.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from . import _validate as v
from .errors import InputError

if TYPE_CHECKING:
    from .body import Body

__all__ = [
    "ElevationRecord",
    "Jonswap",
    "PiersonMoskowitz",
    "Realisation",
    "RegularWave",
    "WaveSpectrum",
]


def _assign(obj: object, **fields: object) -> None:
    """Set the fields of a frozen dataclass from its own ``__init__``."""
    for name, val in fields.items():
        object.__setattr__(obj, name, val)


@dataclass(frozen=True, eq=False)
class Realisation:
    """One wave realisation on the half-step grid: elevation (n_s,), force (n_s, n), mean (n,)."""

    h: float
    elevation: NDArray[np.float64]
    force: NDArray[np.float64]
    mean_force: NDArray[np.float64]


#: Spectra on FFT grids and cut-off variances of recent sea states (:meth:`_Spectral.sea`):
#: (spectrum key, n_fft, h) -> (S(w_k) (K,), (band variance, total variance)). The seeds of one
#: sea state and the repeated runs of a study share them; the oldest goes beyond
#: ``_SPECTRUM_MEMO_SIZE`` entries.
_SPECTRUM_MEMO: dict[tuple, tuple[NDArray[np.float64], tuple[float, float]]] = {}
_SPECTRUM_MEMO_SIZE = 16


def _keep(kept: dict[Any, Any], key: Any, value: Any, size: int) -> None:
    """Put ``value`` in ``kept`` under ``key``, dropping the oldest entries beyond ``size``."""
    kept[key] = value
    while len(kept) > size:
        try:
            del kept[next(iter(kept))]
        except (KeyError, RuntimeError, StopIteration):  # another thread's run evicted it
            break


#: The transfer [1, X(w_k)] (K, 1 + n) of recent sea grids and headings, per body
#: (:func:`_transfer`): a body's data (``Body.hydro``, frozen, read-only arrays) are fixed
#: when it is built, so its excitation at given frequencies never changes. Held weakly, so
#: that a body's entries go with it; a few per body.
_TRANSFER: weakref.WeakKeyDictionary[Any, dict[tuple, NDArray[np.complex128]]] = (
    weakref.WeakKeyDictionary()
)
_TRANSFER_SIZE = 4


def _transfer(body: Body, w: NDArray[np.float64], heading: float) -> NDArray[np.complex128]:
    """Return the channels' transfer [1, X(w)] (K, 1 + n) of a sea, read-only.

    Channel 0 is the elevation, channels 1..n the excitation (``Body.excitation_at``); kept
    per body for the grid ``w`` and the heading, for the next run of the same sea.
    """
    try:
        kept = _TRANSFER.setdefault(body, {})
    except TypeError:  # not weakly referable: nothing kept
        kept = {}
    key = (float(heading), w.size, w.tobytes())
    tr = kept.get(key)
    if tr is None:
        x = body.excitation_at(w, heading)
        tr = np.ascontiguousarray(np.concatenate([np.ones((w.size, 1), complex), x], axis=1))
        tr.flags.writeable = False
        _keep(kept, key, tr, _TRANSFER_SIZE)
    return tr


def _energy_check(w: NDArray[np.float64], s: NDArray[np.float64], body: Body) -> None:
    """Warn when more than 1 % of the wave variance lies outside the excitation data."""
    total = float(s.sum())
    if total <= 0:
        return
    om = body.hydro.omega
    out = float(s[(w < om[0]) | (w > om[-1])].sum())
    if out > 0.01 * total:
        warnings.warn(
            f"{100 * out / total:.1f} % of the wave variance lies outside the excitation data "
            f"({om[0]:.3g}..{om[-1]:.3g} rad/s): held below, zero above",
            stacklevel=4,
        )


@dataclass(frozen=True)
class RegularWave:
    """A regular (Airy) wave ``eta(t) = a cos(w t + phase)`` at the origin.

    Parameters
    ----------
    amplitude
        Wave amplitude a (m).
    period
        Wave period T (s), w = 2 pi / T.
    heading
        Direction of travel (rad), 0 along +x.
    phase
        Phase (rad) of the elevation at the origin.

    """

    amplitude: float
    period: float
    heading: float = 0.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        v.positive(self.period, "period")
        object.__setattr__(self, "heading", v.angle(self.heading, "heading"))
        if not np.isfinite(self.amplitude) or self.amplitude < 0:
            raise InputError(f"amplitude: must be finite and >= 0, got {self.amplitude}")

    @property
    def omega(self) -> float:
        """Angular frequency (rad/s)."""
        return 2 * np.pi / self.period

    def realise(self, body: Body, *, n_samples: int, h: float) -> Realisation:
        """Elevation and excitation ``Re[a e^{i phase} X(w) e^{i w t}]`` by direct summation."""
        w = np.array([self.omega])
        om = body.hydro.omega
        if not om[0] <= w[0] <= om[-1]:
            raise InputError(
                f"period: w = {w[0]:.4g} rad/s outside the data's {om[0]:.4g}..{om[-1]:.4g} rad/s"
            )
        c = np.array([self.amplitude * np.exp(1j * self.phase)])
        x = body.excitation_at(w, self.heading)
        tr = np.concatenate([np.ones((1, 1), complex), x], axis=1)
        out = _core.synthesize_direct(w, c, np.ascontiguousarray(tr), h, n_samples)
        drift = body.drift_table(self.heading)
        mean = (
            np.zeros(body.n)
            if drift is None
            else self.amplitude**2 * np.array([np.interp(w[0], om, d) for d in drift.T])
        )
        return Realisation(h, out[:, 0].copy(), np.ascontiguousarray(out[:, 1:]), mean)


@dataclass(frozen=True)
class _Spectral:
    heading: float = 0.0
    seed: int = 0
    omega_max: float | None = None

    def density(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        raise NotImplementedError

    def _peak(self) -> float:
        raise NotImplementedError

    def sea(self, body: Body, *, n_samples: int, h: float, mean: bool = True) -> tuple:
        """Return the sea on its FFT grid, as ``fost._core`` synthesises it.

        Returns ``(spectrum (K,), dw, seed, k0, n_fft, transfer (K, 1 + n), mean_force (n,))``
        for the components w_k = (k0 + k) dw, dw = 2 pi / (n_fft h), n_fft >= n_samples
        (the transfer read-only: it is kept for the next run, :func:`_transfer`);
        ``mean=False`` leaves the mean drift force out (None; a run that makes its own).
        The spectrum and the cut-off check's variances are worked out once per sea state and
        grid (``_SPECTRUM_MEMO``); the check warns at every call.
        """
        n_fft = _core.fast_len(max(n_samples, 16))
        dw = 2 * np.pi / (n_fft * h)
        wmax = self.omega_max if self.omega_max is not None else 6.0 * self._peak()
        kmax = min(int(wmax / dw), n_fft // 2 - 1)
        w = np.arange(1, kmax + 1, dtype=np.float64) * dw
        w_lo, w_hi = 0.5 * dw, (kmax + 0.5) * dw
        key = self._memo_key()
        memo = None if key is None else _SPECTRUM_MEMO.get((key, n_fft, h))
        if memo is None:
            memo = (
                np.ascontiguousarray(self.density(w), dtype=np.float64),
                self._band_variance(w_lo, w_hi),
            )
            if key is not None:
                _keep(_SPECTRUM_MEMO, (key, n_fft, h), memo, _SPECTRUM_MEMO_SIZE)
        s = memo[0].copy()
        self._cutoff_check(w_lo, w_hi, memo[1])
        _energy_check(w, s, body)
        tr = _transfer(body, w, self.heading)
        drift = body.drift_table(self.heading)
        if not mean:
            force = None
        elif drift is None:
            force = np.zeros(body.n)
        else:
            # Mean drift in irregular seas: sum_k a_k^2 D(w_k) = 2 int S D dw (Faltinsen 1990,
            # eq. 5.43), a_k^2 = 2 S(w_k) dw.
            om = body.hydro.omega
            inside = (w >= om[0]) & (w <= om[-1])
            a2 = 2 * s * dw * inside
            force = np.array([np.sum(a2 * np.interp(w, om, d)) for d in drift.T])
        return (s, dw, int(self.seed), 1, n_fft, tr, force)

    def _memo_key(self) -> tuple | None:
        """Return the parameters the spectrum depends on (not seed, heading), as a dict key.

        None (nothing kept) for classes other than fost's own, whose ``density`` may depend
        on more than their fields.
        """
        if type(self) not in (Jonswap, PiersonMoskowitz, WaveSpectrum):
            return None
        parts: list[object] = [type(self)]
        for f in dataclasses.fields(self):
            if f.name in ("seed", "heading"):
                continue
            x = getattr(self, f.name)
            # a WaveSpectrum's arrays by value: an edit in place gives another key
            parts.append((x.dtype.str, x.shape, x.tobytes()) if isinstance(x, np.ndarray) else x)
        return tuple(parts)

    def _band_variance(self, w_lo: float, w_hi: float) -> tuple[float, float]:
        """Return the variance (m^2) in the band [w_lo, w_hi] and in the whole spectrum.

        m0 = int S dw by the trapezoid rule on a fine grid, 4000 log-spaced points from
        0.01 w_p to 60 w_p, plus the user grid of a :class:`WaveSpectrum` and the band's ends,
        so that it measures the cut-off, not the FFT grid.
        """
        wp = self._peak()
        grid = np.geomspace(0.01 * wp, 60.0 * wp, 4000)
        user = getattr(self, "omega", None)  # a WaveSpectrum's own grid
        if user is not None:
            grid = np.union1d(grid, np.asarray(user))
        grid = np.union1d(grid, [w for w in (w_lo, w_hi) if grid[0] < w < grid[-1]])
        dens = np.asarray(self.density(grid), dtype=float)
        total = float(np.trapezoid(dens, grid))
        if total <= 0:
            return 0.0, total
        inside = (grid >= w_lo) & (grid <= w_hi)
        kept = float(np.trapezoid(dens[inside], grid[inside])) if inside.sum() > 1 else 0.0
        return kept, total

    def _cutoff_check(
        self, w_lo: float, w_hi: float, variance: tuple[float, float] | None = None
    ) -> None:
        """Warn when the synthesised band [w_lo, w_hi] loses more than 1 % of the variance.

        ``variance``: :meth:`_band_variance` of the band, worked out here when not given.
        """
        kept, total = self._band_variance(w_lo, w_hi) if variance is None else variance
        if total <= 0:
            return
        if kept < 0.99 * total:
            warnings.warn(
                f"{type(self).__name__}: the synthesised band {w_lo:.4g}..{w_hi:.4g} rad/s holds "
                f"{100 * kept / total:.3g} % of the spectrum's variance (Hs "
                f"{4 * np.sqrt(max(kept, 0.0)):.4g} m of {4 * np.sqrt(total):.4g} m): "
                "omega_max (or a short run's coarse frequency step) cuts the sea",
                stacklevel=4,
            )

    def stream(
        self, body: Body, *, n_samples: int, h: float, chunk: int | None = None
    ) -> tuple[_core.ChunkedSea, NDArray[np.float64]]:
        """Return the sea as chunks made on demand, and its mean (drift) force (n,).

        The ``ChunkedSea`` fills any rows of the elevation (channel 0) and excitation
        (channels 1..n) on the grid t_j = j h; they equal :meth:`realise`'s to rounding.
        """
        s, dw, seed, k0, n_fft, tr, mean = self.sea(body, n_samples=n_samples, h=h)
        c = _core.random_components(s, dw, seed)
        return _core.ChunkedSea(c, k0, tr, n_fft, chunk=chunk), mean

    def realise(self, body: Body, *, n_samples: int, h: float) -> Realisation:
        """Synthesise elevation and excitation by inverse FFT (module docs)."""
        s, dw, seed, k0, n_fft, tr, mean = self.sea(body, n_samples=n_samples, h=h)
        c = _core.random_components(s, dw, seed)
        # Elevation and forces come back as separate contiguous arrays (no copies here).
        eta, force = _core.synthesize_grid_split(c, k0, tr, n_fft, n_samples, split=1)
        return Realisation(h, eta.reshape(-1), force, mean)


@dataclass(frozen=True)
class Jonswap(_Spectral):
    """JONSWAP sea state (DNV-RP-C205, 2010, sec. 3.5.5, with A_gamma = 1 - 0.287 ln gamma).

    Parameters
    ----------
    hs
        Significant wave height (m).
    tp
        Peak period (s).
    gamma
        Peak enhancement factor (1 gives Pierson-Moskowitz).
    heading
        Direction of travel (rad).
    seed
        Seed of the random phases (ChaCha20): the same seed gives the same sea everywhere.
    sigma_a, sigma_b
        Spectral width parameters below and above the peak.
    omega_max
        Highest component frequency (rad/s); 6 w_p by default.

    """

    hs: float = 1.0
    tp: float = 10.0
    gamma: float = 3.3
    sigma_a: float = 0.07
    sigma_b: float = 0.09

    def __init__(
        self,
        hs: float,
        tp: float,
        gamma: float = 3.3,
        heading: float = 0.0,
        seed: int = 0,
        *,
        sigma_a: float = 0.07,
        sigma_b: float = 0.09,
        omega_max: float | None = None,
    ) -> None:
        _assign(
            self,
            hs=float(hs),
            tp=float(tp),
            gamma=float(gamma),
            heading=v.angle(heading),
            sigma_a=float(sigma_a),
            sigma_b=float(sigma_b),
            seed=int(seed),
            omega_max=omega_max,
        )
        self.density(np.array([1.0]))

    def _peak(self) -> float:
        return 2 * np.pi / self.tp

    def density(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        """S(w) in m^2 s/rad."""
        return _core.jonswap(
            np.ascontiguousarray(omega, dtype=float),
            self.hs,
            self.tp,
            self.gamma,
            self.sigma_a,
            self.sigma_b,
        )


@dataclass(frozen=True)
class PiersonMoskowitz(_Spectral):
    """Pierson-Moskowitz sea state (DNV-RP-C205, 2010, eq. 3.5.5.1); see :class:`Jonswap`."""

    hs: float = 1.0
    tp: float = 10.0

    def __init__(
        self,
        hs: float,
        tp: float,
        heading: float = 0.0,
        seed: int = 0,
        *,
        omega_max: float | None = None,
    ) -> None:
        _assign(
            self,
            hs=float(hs),
            tp=float(tp),
            heading=v.angle(heading),
            seed=int(seed),
            omega_max=omega_max,
        )
        self.density(np.array([1.0]))

    def _peak(self) -> float:
        return 2 * np.pi / self.tp

    def density(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        """S(w) in m^2 s/rad."""
        return _core.pierson_moskowitz(np.ascontiguousarray(omega, dtype=float), self.hs, self.tp)


@dataclass(frozen=True, eq=False)
class WaveSpectrum(_Spectral):
    """A user spectrum S(w) (m^2 s/rad) given on a frequency grid, linear in between, 0 outside."""

    omega: NDArray[np.float64] | None = None
    values: NDArray[np.float64] | None = None

    def __init__(
        self, omega: ArrayLike, density: ArrayLike, heading: float = 0.0, seed: int = 0
    ) -> None:
        w = v.frequencies(omega, "omega")
        s = v.real_array(density, "density", (w.size,))
        if (s < 0).any():
            raise InputError("density: negative spectral density")
        _assign(
            self,
            omega=w,
            values=s,
            heading=v.angle(heading),
            seed=int(seed),
            omega_max=float(w[-1]),
        )

    def _peak(self) -> float:
        assert self.omega is not None and self.values is not None
        return float(self.omega[np.argmax(self.values)])

    def density(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        """S(w) in m^2 s/rad."""
        assert self.omega is not None and self.values is not None
        return np.interp(omega, self.omega, self.values, left=0.0, right=0.0)


@dataclass(frozen=True, eq=False)
class ElevationRecord:
    """A measured or prescribed wave elevation record at the origin.

    The record is interpolated linearly to the half-step grid and filtered by the excitation
    transfer function X(w) with one FFT. The excitation at time t depends on the elevation
    before *and after* t (X's impulse response is two-sided, tens of seconds long), so the
    record's ends need a stated treatment, ``ends``:

    ``"taper"`` (default)
        A cosine taper (1 - cos) / 2 over the first and last ``taper`` seconds brings the
        record to zero before it is filtered, zero-padded by ``pad`` seconds (no wrap-around).
        A warning says that the excitation over those seconds (and about one impulse-response
        length beyond them) is not the record's: discard it from the analysis. This is the
        honest choice for a record cut from a longer sea (the 11-19 % errors of the first and
        last 12-15 s of a 3-hour cut record become a stated, windowed loss).
    ``"periodic"``
        The record is one period of a periodic sea (e.g. synthesised on its own FFT grid): it
        is repeated, and filtered circularly over one period, which must be a multiple of the
        half step dt / 2 (period = span + one record step). Exact at both ends; no warning.
    ``"zero"``
        The record is taken as zero outside its span (zero-padded, no taper): the excitation
        near both ends is wrong by the part of X's impulse response that falls outside.
    """

    time: NDArray[np.float64]
    elevation: NDArray[np.float64]
    heading: float = 0.0
    pad: float = 200.0
    ends: str = "taper"
    taper: float = 20.0

    def __init__(
        self,
        time: ArrayLike,
        elevation: ArrayLike,
        heading: float = 0.0,
        *,
        pad: float = 200.0,
        ends: str = "taper",
        taper: float = 20.0,
    ) -> None:
        t = v.real_array(time, "time", (None,))
        e = v.real_array(elevation, "elevation", (t.size,))
        if t.size < 2 or (np.diff(t) <= 0).any():
            raise InputError("time: must be strictly increasing with at least two samples")
        if ends not in ("taper", "periodic", "zero"):
            raise InputError(f"ends: 'taper', 'periodic' or 'zero', got {ends!r}")
        if ends == "periodic" and not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-9, atol=0):
            raise InputError("time: a periodic record must be uniformly sampled")
        _assign(
            self,
            time=t,
            elevation=e,
            heading=v.angle(heading),
            pad=v.positive(pad, "pad"),
            ends=ends,
            taper=v.positive(taper, "taper"),
        )

    def realise(self, body: Body, *, n_samples: int, h: float) -> Realisation:
        """Elevation interpolated to the grid and the excitation filtered from it."""
        tg = np.arange(n_samples, dtype=np.float64) * h
        if self.ends == "periodic":
            if self.time[0] > 1e-9:
                raise InputError(
                    f"time: the record starts at {self.time[0]:.4g} s; a run starts at 0"
                )
        elif tg[-1] > self.time[-1] + 1e-9 or self.time[0] > 1e-9:
            raise InputError(
                f"time: the record covers {self.time[0]:.4g}..{self.time[-1]:.4g} s, "
                f"the run needs 0..{tg[-1]:.4g} s"
            )
        if self.ends == "periodic":
            return self._periodic(body, tg, h)
        eta = np.interp(tg, self.time, self.elevation)
        src = eta
        if self.ends == "taper":
            span = float(self.time[-1] - self.time[0])
            lt = min(self.taper, span / 2)
            # cosine (Tukey) taper over lt seconds at each end of the record
            u = np.clip(np.minimum(tg - self.time[0], self.time[-1] - tg) / lt, 0.0, 1.0)
            src = eta * 0.5 * (1 - np.cos(np.pi * u))
            warnings.warn(
                f"ElevationRecord(ends='taper'): the record is tapered to zero over its first "
                f"and last {lt:g} s before filtering, so the excitation there (and for about "
                "the excitation impulse-response length beyond) is not the record's; discard "
                "that part, or use ends='periodic' for a periodic record",
                stacklevel=3,
            )
        n_fft = _core.fast_len(n_samples + 2 * math.ceil(self.pad / h))
        w = np.arange(n_fft // 2 + 1, dtype=np.float64) * (2 * np.pi / (n_fft * h))
        x = body.excitation_at(w, self.heading)
        force = _core.filter_record(
            np.ascontiguousarray(src), np.ascontiguousarray(x), n_fft, n_samples
        )
        return Realisation(h, eta, np.ascontiguousarray(force), np.zeros(body.n))

    def _periodic(self, body: Body, tg: NDArray[np.float64], h: float) -> Realisation:
        """One period filtered circularly (FFT of exactly one period), then repeated."""
        dt_r = float(self.time[1] - self.time[0])
        period = float(self.time[-1] - self.time[0]) + dt_r
        n_per = int(round(period / h))
        if n_per < 2 or abs(n_per * h - period) > 1e-6 * h:
            raise InputError(
                f"time: the record's period {period:g} s (span + one step) is not "
                f"a multiple of dt / 2 = {h:g} s"
            )
        tp = self.time[0] + np.arange(n_per) * h
        ext_t = np.append(self.time, self.time[-1] + dt_r)
        ext_e = np.append(self.elevation, self.elevation[0])
        eta_p = np.interp(tp, ext_t, ext_e)
        w = np.arange(n_per // 2 + 1, dtype=np.float64) * (2 * np.pi / (n_per * h))
        x = body.excitation_at(w, self.heading)
        f_p = _core.filter_record(
            np.ascontiguousarray(eta_p), np.ascontiguousarray(x), n_per, n_per
        )
        idx = np.rint((tg - self.time[0]) / h).astype(np.int64) % n_per
        return Realisation(
            h, np.ascontiguousarray(eta_p[idx]), np.ascontiguousarray(f_p[idx]), np.zeros(body.n)
        )


Wave = RegularWave | Jonswap | PiersonMoskowitz | WaveSpectrum | ElevationRecord
