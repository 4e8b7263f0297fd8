"""Post-processing of time-domain runs: free-decay analysis and RAOs from regular-wave runs."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _validate as v
from .body import Body
from .errors import InputError, NumericalError
from .progress import ProgressBar
from .result import Result
from .simulate import simulate
from .waves import RegularWave

__all__ = ["DecayAnalysis", "TimeDomainRAO", "decay_test", "rao_time_domain"]


@dataclass(frozen=True, eq=False, repr=False)
class DecayAnalysis:
    """Natural period and damping of a free decay.

    Attributes
    ----------
    period, damped_period, damping_ratio
        From the log decrement of successive positive peaks (thesis eqs. 4.8-4.11):
        delta = ln(x_k / x_{k+1}), zeta = delta / sqrt(4 pi^2 + delta^2), T_d = the mean peak
        spacing, T_n = T_d sqrt(1 - zeta^2) (s, -, s).
    period_fit, damping_ratio_fit
        From a least-squares fit of x(t) = A e^{-zeta w_n t} cos(w_n sqrt(1 - zeta^2) t + phi) + c.
    peak_times, peaks
        The positive peaks used (s; m or rad), refined by parabolic interpolation.
    per_cycle_damping
        zeta of each pair of successive peaks (amplitude dependence, e.g. quadratic damping).
    result
        The simulation.

    """

    dof: int
    period: float
    damped_period: float
    damping_ratio: float
    period_fit: float
    damping_ratio_fit: float
    peak_times: NDArray[np.float64]
    peaks: NDArray[np.float64]
    per_cycle_damping: NDArray[np.float64]
    result: Result

    def __repr__(self) -> str:
        name = self.result.dof_names[self.dof] if self.result is not None else f"DOF {self.dof}"
        return (
            f"DecayAnalysis({name}: T_n {self.period:.4g} s, zeta "
            f"{100 * self.damping_ratio:.3g} % (fit {self.period_fit:.4g} s, "
            f"{100 * self.damping_ratio_fit:.3g} %), {self.peaks.size} peaks)"
        )


def _peaks(
    t: NDArray[np.float64], x: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positive local maxima, refined by a parabola through the three samples around each."""
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0)) + 1
    y0, y1, y2 = x[i - 1], x[i], x[i + 1]
    den = y0 - 2 * y1 + y2
    s = np.where(den != 0, 0.5 * (y0 - y2) / np.where(den != 0, den, 1.0), 0.0)
    h = t[1] - t[0]
    return t[i] + s * h, y1 - 0.25 * (y0 - y2) * s


def analyse_decay(
    t: ArrayLike,
    x: ArrayLike,
    *,
    dof: int = 0,
    result: Result | None = None,
    min_fraction: float = 0.01,
) -> DecayAnalysis:
    """Log-decrement and damped-sine analysis of a decay record ``x(t)`` (uniform ``t``).

    Peaks below ``min_fraction`` of the first one are ignored (numerical noise).
    """
    import scipy.optimize

    t = v.real_array(t, "t", (None,))
    x = v.real_array(x, "x", (t.size,))
    tp, xp = _peaks(t, x)
    if tp.size and xp[0] > 0:
        keep = xp > min_fraction * xp[0]
        tp, xp = tp[keep], xp[keep]
    if tp.size < 3:
        raise NumericalError("decay_test: fewer than three positive peaks; run longer")
    delta = np.log(xp[:-1] / xp[1:])
    zeta_k = delta / np.sqrt(4 * np.pi**2 + delta**2)
    # Thesis eqs. 4.8-4.11: mean log decrement over the cycles, zeta from delta.
    dm = float(np.log(xp[0] / xp[-1]) / (xp.size - 1))
    zeta = dm / math.sqrt(4 * math.pi**2 + dm**2)
    td = float((tp[-1] - tp[0]) / (tp.size - 1))
    tn = td * math.sqrt(1 - zeta**2)

    wn0 = 2 * np.pi / tn

    def model(
        tt: NDArray[np.float64], a: float, z: float, wn: float, ph: float, c: float
    ) -> NDArray[np.float64]:
        wd = wn * np.sqrt(max(1 - z * z, 1e-12))
        return a * np.exp(-z * wn * tt) * np.cos(wd * tt + ph) + c

    p0 = [float(x[0]) or float(xp[0]), zeta, wn0, 0.0, 0.0]
    end = min(t.size, int(np.searchsorted(t, tp[-1])) + 1)
    try:
        popt, _ = scipy.optimize.curve_fit(model, t[:end], x[:end], p0=p0, maxfev=20000)
    except RuntimeError as exc:
        raise NumericalError(f"decay_test: damped-sine fit failed ({exc})") from None
    return DecayAnalysis(
        dof=dof,
        period=tn,
        damped_period=td,
        damping_ratio=zeta,
        period_fit=float(2 * np.pi / popt[2]),
        damping_ratio_fit=float(popt[1]),
        peak_times=tp,
        peaks=xp,
        per_cycle_damping=zeta_k,
        result=result,  # type: ignore[arg-type]
    )


def _dof_index(body: Body, dof: int | str) -> int:
    if isinstance(dof, str):
        names = list(body.hydro.dof_names)
        if dof not in names:
            raise InputError(f"dof: {dof!r} not among {names}")
        return names.index(dof)
    if not 0 <= int(dof) < body.n:
        raise InputError(f"dof: {dof} out of range 0..{body.n - 1}")
    return int(dof)


def decay_test(
    body: Body,
    dof: int | str,
    x0: float,
    *,
    duration: float | None = None,
    dt: float | None = None,
    radiation: str = "convolution",
    tank_model: str = "modal",
) -> DecayAnalysis:
    """Free decay from an initial displacement ``x0`` of one DOF, analysed as in the thesis.

    Parameters
    ----------
    body
        The body.
    dof
        Index or name of the DOF displaced.
    x0
        Initial displacement (m or rad).
    duration
        Length of the run (s); 15 undamped natural periods of the DOF by default.
    dt
        Time step (s); the shortest natural period / 40 (at most 0.05 s) by default.
    radiation, tank_model
        As in :func:`fost.simulate`.

    Returns
    -------
    DecayAnalysis

    """
    i = _dof_index(body, dof)
    periods = body.natural_periods(tank_model)
    if dt is None:
        dt = min(0.05, float(periods[0]) / 40) if periods.size else 0.05
    if duration is None:
        mi = body.mass_with_added_inf()[i, i]
        ci = body.total_stiffness[i, i]
        if ci <= 0:
            raise InputError(f"dof: {dof} has no restoring stiffness; give duration")
        duration = 15 * 2 * np.pi * math.sqrt(mi / ci)
    duration = math.ceil(duration / dt) * dt
    x = np.zeros(body.n)
    x[i] = float(x0)
    res = simulate(body, None, duration, dt, radiation=radiation, x0=x, tank_model=tank_model)
    sign = 1.0 if x0 >= 0 else -1.0
    out = analyse_decay(res.time, sign * res.motion[:, i], dof=i, result=res)
    return out


@dataclass(frozen=True, eq=False, repr=False)
class TimeDomainRAO:
    """RAOs fitted from regular-wave runs: ``rao`` (n_periods, n) complex per unit amplitude."""

    periods: NDArray[np.float64]
    omega: NDArray[np.float64]
    rao: NDArray[np.complex128]
    heading: float
    results: tuple[Result, ...]

    def __repr__(self) -> str:
        p = self.periods
        span = f"{p.min():g}..{p.max():g} s" if p.size else "none"
        return (
            f"TimeDomainRAO({p.size} periods {span}, {self.rao.shape[1]} DOF, heading "
            f"{self.heading:g} rad, {len(self.results)} results kept)"
        )


def fit_harmonic(
    t: NDArray[np.float64], x: NDArray[np.float64], omega: float
) -> NDArray[np.complex128]:
    """Complex amplitude xh with x ~ Re[xh e^{i w t}] + c by least squares (per column)."""
    a = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)])
    coef = np.linalg.lstsq(a, x, rcond=None)[0]
    return coef[0] - 1j * coef[1]


def rao_time_domain(
    body: Body,
    periods: Sequence[float] | ArrayLike,
    amplitude: float = 1.0,
    heading: float = 0.0,
    *,
    dt: float | None = None,
    transient: float | None = None,
    n_fit: int = 5,
    radiation: str = "convolution",
    tank_model: str = "modal",
    keep_results: bool = False,
    progress: bool = False,
) -> TimeDomainRAO:
    """RAOs from regular-wave runs: amplitude and phase over the last whole periods of each run.

    Each run lasts ``transient + n_fit T`` with a step that divides the period; the motion over
    the last ``n_fit`` periods is fitted by ``Re[xh e^{iwt}] + c`` (least squares), and the RAO is
    ``xh / amplitude`` (WAMIT phase convention, relative to the wave crest at the origin). The
    runs are first order (``second_order=None``): no mean drift force.

    Parameters
    ----------
    body
        The body.
    periods
        Wave periods (s).
    amplitude
        Wave amplitude (m); small for a linear comparison when the body has non-linear terms.
    heading
        Wave heading (rad).
    dt
        Largest time step (s); min(0.05, T / 40) by default, reduced to divide T.
    transient
        Time (s) allowed for the start-up transient to decay; max(20 T, 200 s) by default (0
        for ``tank_model="kernel"``, whose runs start periodic).
    n_fit
        Number of whole periods fitted.
    radiation, tank_model
        As in :func:`fost.simulate`.
    keep_results
        Keep each run's :class:`Result`.
    progress
        Show a progress bar over the periods that moves inside each period's run (its steps;
        with ``tank_model="kernel"`` those of its shooting for the periodic state, too).

    """
    ps = v.real_array(periods, "periods", (None,))
    out, results = [], []
    with ProgressBar(ps.size, progress, "rao_time_domain", unit="period", fractional=True) as bar:
        for k, period in enumerate(ps):
            per = v.positive(period, "periods")
            d0 = min(0.05, per / 40) if dt is None else float(dt)
            steps = math.ceil(per / d0)
            h = per / steps
            # runs of the kernel model start periodic (shooting): no transient, no ramp
            periodic = body.prepare(
                h, radiation=radiation, tank_model=tank_model, wave_period=per
            ).system.starts_periodic
            tr = (
                (0.0 if periodic else max(20 * per, 200.0))
                if transient is None
                else float(transient)
            )
            n_tr = math.ceil(tr / per)
            duration = (n_tr + n_fit) * steps * h
            # say which single (Rust) run is going on; the bar moves inside it
            # (the shooting's cost grows with the cube of the steps per period)
            bar.note(
                f"T = {per:g} s: "
                + (
                    f"shooting, {steps} steps per period"
                    if periodic
                    else f"{round(duration / h)} steps"
                )
            )

            def inside(done: int, total: int, k: int = k) -> None:
                bar(k + done / max(total, 1))

            res = simulate(
                body,
                RegularWave(amplitude, per, heading),
                duration,
                h,
                radiation=radiation,
                tank_model=tank_model,
                ramp=None if periodic else 2 * per,
                # an RAO is a first-order transfer function: no mean drift (which a body
                # without surge restoring could not balance, and the fit's constant would absorb)
                second_order=None,
                on_progress=inside if progress else None,
            )
            sel = res.time >= res.time[-1] - n_fit * per - 1e-9 * per
            sel[-1] = False  # n_fit whole periods: drop the repeated end point
            out.append(fit_harmonic(res.time[sel], res.motion[sel], 2 * np.pi / per) / amplitude)
            if keep_results:
                results.append(res)
            bar(k + 1)
    return TimeDomainRAO(ps, 2 * np.pi / ps, np.array(out), float(heading), tuple(results))
