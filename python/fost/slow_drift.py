"""The second-order wave force of a run: mean drift, and slow drift at the difference frequencies.

``fost.simulate(..., second_order=...)`` picks one of

``"newman"``
    Newman's approximation (Newman 1974) from the body's mean drift coefficients D(w)
    (:meth:`fost.Body.drift_table`): Q-(w_i, w_j) ~ (D(w_i) + D(w_j)) / 2, the sign of D kept,
    every pair of components. Synthesised exactly as Re[u(t) conj(z(t))] with
    z = sum c_k e^{i w_k t}, u = sum c_k D_k e^{i w_k t} (``rust/fost-core/src/waves/drift.rs``).
``"qtf"``
    The full difference-frequency QTF ``HydroData.qtf`` on ``qtf_omega``, interpolated
    bilinearly in (w_i, w_j) to the component pairs, as a sum over the difference frequencies
    m dw, m <= M, made once per run (M dw: the QTF's whole frequency span by default).
``"mean"``
    The mean drift force sum_k a_k^2 D(w_k) = 2 int S D dw only (Faltinsen 1990, eq. 5.43).
``None``
    No second-order force.
``"auto"`` (the default)
    ``"newman"`` when the body has mean drift coefficients, else None. Newman's approximation
    is the default because the slow drift, not the mean alone, excites the soft surge, sway
    and yaw modes of a moored body (periods of a minute or more, where Newman's
    approximation holds: the QTF varies little over such small difference frequencies); it
    costs little; and it needs only D(w), which follows the body's own motions (far-field drift
    with its moorings and tanks), while a file's QTF assumes the motions of the BEM run that
    wrote it.

``wave_drift_damping=True`` (any of the above but None) adds the wave-drift damping of the
sea by Aranha's formula (Aranha 1994): the mean drift of a body moving slowly with velocity U
along the waves is D - (U / g) w (4 D + w dD/dw), so the sea damps the slow surge, sway and yaw
with B = sum_k a_k^2 (w_k / g) (4 D(w_k) + w_k D'(w_k)) against the velocity along the waves
(``rust/fost-core/src/waves/drift_damping.rs``, :func:`drift_damping`). Off by default: it is a
deep-water formula and leaves out the heading derivative (velocity across the waves); it is
added to the linear damping of the run (so it also acts, negligibly, on the wave-frequency
velocity) and reported as ``Result.forces["wave_drift_damping"]``.

The force is ``Re sum_i sum_j c_i conj(c_j) Q-_ij e^{i (w_i - w_j) t}`` for the first-order
components c_k at w_k of the run's sea (WAMIT's normalisation, ``docs/conventions.md``), on
the same components as the first-order excitation: a spectral sea's random components, a
record's discrete Fourier components, a regular wave's one component (mean only). The
sum-frequency force is not synthesised. It is streamed a time chunk at a time like the
spectral sea, and reported as ``Result.forces["drift"]``.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from .errors import InputError

if TYPE_CHECKING:
    from .body import Body

__all__ = ["MODES", "resolve", "drift_force", "mean_drift", "drift_damping", "sea_drift_damping"]

MODES = ("auto", "newman", "qtf", "mean", None)


def resolve(body: Body, heading: float, mode: str | None) -> str | None:
    """Return the second-order model a run uses: ``mode`` checked, ``"auto"`` decided."""
    if mode not in MODES:
        raise InputError(f"second_order: expected one of {MODES}, got {mode!r}")
    hd = body.hydro
    # The body's own far-field drift (Kochin functions) or the data's drift table.
    has_drift = body.drift_source() is not None
    if mode == "auto":
        return "newman" if has_drift else None
    if mode in ("newman", "mean") and not has_drift:
        raise InputError(
            f"second_order: {mode!r} needs the mean drift coefficients "
            "(HydroData.drift, or Kochin functions for the body's own far-field drift), "
            "which the body's hydrodynamic data do not hold"
        )
    if mode == "qtf" and getattr(hd, "qtf", None) is None:
        raise InputError(
            "second_order: 'qtf' needs a difference-frequency QTF (HydroData.qtf, "
            "e.g. from a WAMIT .12d file), which the body's data do not hold"
        )
    return mode


def _coverage(
    w: NDArray[np.float64], a2: NDArray[np.float64], lo: float, hi: float, what: str
) -> None:
    """Warn when more than 1 % of the wave variance lies outside [lo, hi]; refuse when all."""
    total = float(a2.sum())
    if total <= 0:
        return
    out = float(a2[(w < lo) | (w > hi)].sum())
    if out >= total * (1 - 1e-12):
        raise InputError(
            f"second_order: the {what} ({lo:.4g}..{hi:.4g} rad/s) cover none of "
            f"the sea's components ({w.min():.4g}..{w.max():.4g} rad/s): the run "
            "would have no drift force"
        )
    if out > 0.01 * total:
        warnings.warn(
            f"second_order: {100 * out / total:.1f} % of the wave variance lies "
            f"outside the {what} ({lo:.4g}..{hi:.4g} rad/s): those components carry "
            "no drift force",
            stacklevel=5,
        )


def _drift_at(
    body: Body, heading: float, w: NDArray[np.float64], a2: NDArray[np.float64]
) -> NDArray[np.float64]:
    """D(w_k) (K, n) interpolated linearly, zero outside the data (checked: `_coverage`)."""
    table = body.drift_table(heading)
    if table is None:
        raise InputError("second_order: the body has no mean drift coefficients")
    om = body.hydro.omega
    _coverage(w, a2, float(om[0]), float(om[-1]), "drift coefficients' frequencies")
    return np.ascontiguousarray(
        np.stack([np.interp(w, om, d, left=0.0, right=0.0) for d in table.T], axis=1)
    )


def _qtf_at(body: Body, heading: float) -> tuple[NDArray[np.float64], NDArray[np.complex128]]:
    """Return the QTF (n_q, n_q, n) at ``heading`` (linear in heading like the excitation)."""
    from .body import _heading_interp

    hd = body.hydro
    q, qw = getattr(hd, "qtf", None), getattr(hd, "qtf_omega", None)
    if q is None or qw is None or hd.headings is None:
        raise InputError("second_order: the body has no difference-frequency QTF")
    nq, _, nh, n = q.shape
    flat = _heading_interp(hd.headings, q.reshape(nq * nq, nh, n), heading, "qtf")
    return np.asarray(qw, dtype=float), np.ascontiguousarray(flat.reshape(nq, nq, n))


def mean_drift(
    body: Body, heading: float, w: NDArray[np.float64], c: NDArray[np.complex128], mode: str | None
) -> NDArray[np.float64]:
    """Return the mean drift force (n,) sum_k |c_k|^2 Q-(w_k, w_k) of components ``c``."""
    if mode is None:
        return np.zeros(body.n)
    a2 = np.abs(c) ** 2
    if mode == "qtf":
        # b_0 = |c|^2 Q-(w, w), Q- bilinear in (w_i, w_j) as in the slow-drift synthesis.
        qw, q = _qtf_at(body, heading)
        _coverage(w, a2, float(qw[0]), float(qw[-1]), "QTF's frequencies")
        return np.sum(
            [
                _core.difference_components(np.array([ck]), 1, float(wk), qw, q, 0)[0].real
                for ck, wk in zip(c, w, strict=True)
            ],
            axis=0,
        )
    return np.asarray(a2 @ _drift_at(body, heading, w, a2), dtype=float)


def drift_force(
    body: Body,
    heading: float,
    c: NDArray[np.complex128],
    k0: int,
    dw: float,
    n_fft: int,
    mode: str | None,
    *,
    cutoff: float | None = None,
) -> Any:
    """Return the streamed slow-drift force (``fost._core.DriftForce``), or None.

    For components ``c`` at w_k = (k0 + k) dw on the grid of ``n_fft``; None for ``mode``
    None or ``"mean"``.

    ``cutoff``: the highest difference frequency (rad/s) the QTF synthesis keeps (its M dw);
    by default the QTF's whole frequency span, so every pair it covers.
    """
    if mode not in ("newman", "qtf"):
        return None
    c = np.ascontiguousarray(c, dtype=complex)
    w = np.asarray((k0 + np.arange(c.size)) * dw, dtype=np.float64)
    a2 = np.asarray(np.abs(c) ** 2, dtype=np.float64)
    if mode == "newman":
        return _core.DriftForce.newman(c, k0, _drift_at(body, heading, w, a2), n_fft)
    qw, q = _qtf_at(body, heading)
    _coverage(w, a2, float(qw[0]), float(qw[-1]), "QTF's frequencies")
    span = float(qw[-1] - qw[0]) if cutoff is None else float(cutoff)
    if not span > 0:
        raise InputError(f"drift_cutoff: must be > 0 rad/s, got {cutoff}")
    m_max = min(int(span / dw + 1e-9), c.size - 1)
    return _core.DriftForce.qtf(c, k0, dw, qw, q, m_max, n_fft)


def record_components(
    eta: NDArray[np.float64], h: float
) -> tuple[NDArray[np.complex128], int, float, int]:
    """Return a record's components (c, 1, dw, N).

    eta_j = E_0 / N + Re sum_k c_k e^{i w_k t_j} (j < N, N its
    length, the record taken as periodic; exact but for the components at the Nyquist
    frequency), c_k = 2 E_k / N from its DFT E_k, at w_k = k dw, dw = 2 pi / (N h),
    k = 1 .. N // 2 - 1: every component (but the top one or two, at the Nyquist frequency),
    since under Newman's approximation a component outside the drift data still pairs with
    those inside.
    """
    n = int(eta.size)
    kmax = n // 2 - 1
    spec = np.fft.rfft(eta)
    return np.ascontiguousarray(2.0 * spec[1 : kmax + 1] / n), 1, 2 * np.pi / (n * h), n


def drift_damping(
    body: Body, heading: float, w: NDArray[np.float64], a2: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Return the wave-drift damping matrix (n, n) of a sea by Aranha's formula (module docs).

    ``w`` (rad/s) and ``a2`` (m^2) are the sea's components and their amplitudes squared
    (2 S(w) dw for a spectral sea, A^2 for a regular wave); the body's own mean drift
    coefficients (:meth:`fost.Body.drift_table`) at ``heading``. Rows surge, sway and yaw of
    each body, columns its surge and sway velocity: F = -B x'.
    """
    table = body.drift_table(heading)
    if table is None:
        raise InputError(
            "wave_drift_damping: needs the body's mean drift coefficients "
            "(HydroData.drift, or Kochin functions for its own far-field drift)"
        )
    w = np.ascontiguousarray(w, dtype=float)
    a2 = np.ascontiguousarray(a2, dtype=float)
    _coverage(w, a2, float(body.hydro.omega[0]), float(body.hydro.omega[-1]), "drift data")
    return np.asarray(
        _core.wave_drift_damping(
            np.ascontiguousarray(body.hydro.omega, dtype=float),
            np.ascontiguousarray(table, dtype=float),
            w,
            a2,
            float(heading),
            float(body.hydro.g),
        )
    )


def sea_drift_damping(body: Body, wave: Any, n_samples: int, h: float) -> NDArray[np.float64]:
    """Return the wave-drift damping (n, n) of ``wave`` on the run's grid (module docs).

    Spectral seas: their components' a_k^2 = 2 S(w_k) dw (the same for every seed); regular
    waves: A^2 at w. Elevation records are refused (their components follow from the record).
    """
    from .waves import RegularWave, _Spectral

    if isinstance(wave, _Spectral):
        s, dw, _seed, k0, _n_fft, _tr, _ = wave.sea(body, n_samples=n_samples, h=h, mean=False)
        w = (k0 + np.arange(np.asarray(s).size)) * dw
        return drift_damping(body, wave.heading, w, 2.0 * np.asarray(s, dtype=float) * dw)
    if isinstance(wave, RegularWave):
        return drift_damping(
            body, wave.heading, np.array([wave.omega]), np.array([wave.amplitude**2])
        )
    raise InputError(
        f"wave_drift_damping: not available for {type(wave).__name__} "
        "(spectral seas and regular waves only)"
    )
