"""Settings of a study (the FOST demo or a user's ``case.toml``): wave cases, runs, outputs."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from ..errors import InputError

__all__ = ["IrregularSea", "StudyConfig"]


@dataclass(frozen=True)
class IrregularSea:
    """An irregular sea state run over several seeds (thesis sec. 4.6: JONSWAP Hs 2 m, Tp 7 s).

    Parameters
    ----------
    hs, tp, gamma, heading
        JONSWAP significant height (m), peak period (s), peak enhancement, heading (rad).
    duration
        Length of each statistics window (s), after ``settle`` s of start-up (3 hours).
    settle
        Start-up discarded before the window (s): the 20 s ramp plus the slowest transients.
    seeds
        Number of random-phase realisations (seeds 1 .. seeds).
    dt, output_dt
        Integration and output steps (s).
    history
        Length of the time histories plotted (s).
    second_order
        The runs' drift force, as ``fost.simulate``'s ``second_order`` (``"none"`` for None
        in a TOML file).
    wave_drift_damping
        Add Aranha's wave-drift damping to the drift runs (``fost.simulate``'s
        ``wave_drift_damping``); off by default.

    """

    hs: float = 2.0
    tp: float = 7.0
    gamma: float = 3.3
    heading: float = 0.0
    duration: float = 10800.0
    settle: float = 300.0
    seeds: int = 10
    dt: float = 0.1
    output_dt: float = 0.5
    history: float = 600.0
    second_order: str | None = "auto"
    wave_drift_damping: bool = False


@dataclass(frozen=True)
class StudyConfig:
    """What a study computes.

    Parameters
    ----------
    periods
        Regular-wave periods (s) for time-domain RAOs (18 periods 4 ... 21 s).
    heading, amplitude
        Regular-wave heading (rad) and amplitude (m) of the RAO runs: small (0.1 m), because
        the time domain keeps the mooring geometry exact and a 1 m wave near the pitch
        resonance (about 19 deg) is no longer linear (1.5 % in surge at 10 s).
    history_period, history_amplitude
        Period and amplitude of the regular-wave time histories shown (thesis Fig. 4.15: 7 s).
    transient
        Time allowed for start-up transients before the RAO fit (s). The surge mode (period
        about 64 s, 2 % damping) decays with a time constant near 500 s, so 2000 s.
    n_fit
        Whole periods fitted per regular-wave run.
    omega_min, omega_max, n_omega
        Frequency-domain RAO grid (rad/s), clipped to the data's range.
    decay
        (DOF name, initial displacement in m or rad) of each free-decay test.
    irregular
        The irregular sea state.
    kernel_duration, kernel_dt
        Length and step of the kernels shown (s).
    kernel_steps
        Resampling steps of the frequency-step study (rad/s; thesis: 0.05, 0.005, 0.001).
    radiation
        Radiation model of the time-domain runs (``"convolution"`` or ``"state_space"``).
    dofs
        DOFs reported (names of the body's DOFs).

    """

    periods: tuple[float, ...] = tuple(float(p) for p in range(4, 22))
    heading: float = 0.0
    amplitude: float = 0.1
    history_period: float = 7.0
    history_amplitude: float = 1.0
    transient: float = 2000.0
    n_fit: int = 5
    omega_min: float = 0.0
    omega_max: float = 2.0
    n_omega: int = 1500
    decay: tuple[tuple[str, float], ...] = (("Surge", 2.0), ("Heave", 0.5), ("Pitch", 0.035))
    irregular: IrregularSea = field(default_factory=IrregularSea)
    kernel_duration: float = 80.0
    kernel_dt: float = 0.05
    kernel_steps: tuple[float, ...] = (0.05, 0.005, 0.001)
    radiation: str = "convolution"
    dofs: tuple[str, ...] = ("Surge", "Heave", "Pitch")

    def __post_init__(self) -> None:
        if not self.periods or any(not (p > 0 and math.isfinite(p)) for p in self.periods):
            raise InputError(f"periods: must be positive, got {self.periods}")
        if self.history_period <= 0:
            raise InputError("history_period: must be > 0")
        if self.irregular.seeds < 1:
            raise InputError("irregular.seeds: must be >= 1")
        if self.radiation not in ("convolution", "state_space"):
            raise InputError(f"radiation: 'convolution' or 'state_space', got {self.radiation!r}")

    @classmethod
    def quick(cls, **changes: Any) -> StudyConfig:
        """Return a reduced study for tests and a first look: 4 periods, 15-minute seas, 2 seeds."""
        base = cls(
            periods=(5.0, 7.0, 10.0, 16.0),
            transient=1500.0,
            n_fit=3,
            n_omega=600,
            irregular=IrregularSea(duration=900.0, settle=100.0, seeds=2, history=300.0),
            kernel_steps=(0.05, 0.005),
        )
        return replace(base, **changes)

    def with_(self, **changes: Any) -> StudyConfig:
        """Return a copy with some fields changed (validated again)."""
        return replace(self, **changes)
