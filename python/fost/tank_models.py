"""The tank models of a time-domain run (``tank_model=``): what each takes from a tank.

* ``"modal"``: each tank's sloshing modes as extra coordinates of the run
  (``tank.modal_system``), a causal model valid in any sea and in transients;
* ``"kernel"``: the thesis's model 1, the impulsive inertia, its instantaneous damping and the
  complete restoring in the matrices (``tank.impulsive_system``) and the internal kernel as a
  two-sided convolution (``tank.periodic_kernel``), which holds in periodic steady states only:
  the prepared system's runs start from their steady state, found by shooting
  (``fost_core::cummins::run``), in regular waves;
* ``"frozen"``: the liquid as a rigid body (``tank.frozen()``).

:func:`resolve` is the one place that knows these names; the rest of fost asks the
:class:`TankModel` it returns (and the prepared system, ``CumminsSystem.starts_periodic``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InputError

__all__ = ["TANK_MODELS", "TankModel", "resolve"]


@dataclass(frozen=True)
class TankModel:
    """One ``tank_model``: which tank methods give its matrices and its periodic load."""

    name: str
    #: The liquid's memory is the periodic two-sided kernel load: the run needs the period of a
    #: regular wave and starts from its periodic steady state.
    periodic: bool
    #: The tank object the model asks (the tank itself, or its rigid equivalent).
    _tank: Callable[[Any], Any]
    #: The name of that object's method giving (M, D, K), each (6 + m_t, 6 + m_t).
    _matrices: str

    def system(
        self, tank: Any, *, reference_point: NDArray[np.float64], g: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Return the tank's mass, damping and stiffness (6 + m_t each) in this model."""
        t = self._tank(tank)
        method = getattr(t, self._matrices, None)
        if method is None:
            raise InputError(f"tank_model: {type(t).__name__} has no {self.name} model")
        m, d, k = (np.asarray(a, dtype=float) for a in method(reference_point=reference_point, g=g))
        return m, d, k

    def periodic_kernel(
        self, tank: Any, period: float, dt: float, *, reference_point: NDArray[np.float64], g: float
    ) -> NDArray[np.float64]:
        """Return the tank's internal kernel folded over ``period`` (N_P, 6, 6)."""
        method = getattr(tank, "periodic_kernel", None) if self.periodic else None
        if method is None:
            raise InputError(f"tank_model: {type(tank).__name__} has no {self.name} model")
        return np.asarray(method(period, dt, reference_point=reference_point, g=g), dtype=float)

    def needs_period(self) -> InputError:
        """Return the error of a periodic model run without a regular wave's period."""
        return InputError(
            f"tank_model: {self.name!r} (the thesis's two-sided internal kernel) holds only for "
            "periodic steady states in regular waves; use tank_model='modal' for irregular "
            "waves, transients and decay tests"
        )


TANK_MODELS: dict[str, TankModel] = {
    "modal": TankModel("modal", False, lambda t: t, "modal_system"),
    "kernel": TankModel("kernel", True, lambda t: t, "impulsive_system"),
    "frozen": TankModel("frozen", False, lambda t: t.frozen(), "modal_system"),
}


def resolve(name: str) -> TankModel:
    """Return the tank model called ``name`` (an :class:`~fost.errors.InputError` otherwise)."""
    model = TANK_MODELS.get(name) if isinstance(name, str) else None
    if model is None:
        raise InputError(f"tank_model: expected 'modal', 'kernel' or 'frozen', got {name!r}")
    return model
