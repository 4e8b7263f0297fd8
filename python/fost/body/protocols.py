"""What a :class:`~fost.body.Body` needs of the tanks, kernels and state spaces it is given."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ["KernelLike", "StateSpaceLike", "TankLike"]


@runtime_checkable
class TankLike(Protocol):
    """What :class:`Body` needs from an internal tank (implemented by the sloshing models).

    All matrices are about the body's reference point, DOFs surge..yaw, SI units.
    """

    @property
    def mass(self) -> float:
        """Liquid mass (kg)."""
        ...

    def modal_system(
        self, *, reference_point: NDArray[np.float64], g: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Mass, damping, stiffness (6 + m, 6 + m) of the liquid: hull block + m modes."""
        ...

    def added_mass(
        self, omega: NDArray[np.float64], *, reference_point: NDArray[np.float64], g: float
    ) -> NDArray[np.float64]:
        """Liquid load as an added mass (n_omega, 6, 6) in kg, kg m, kg m^2.

        Complex where the tank's modes are damped: the load is ``w^2 a(w) x``, so the imaginary
        part acts as a damping ``-w Im a(w)``.
        """
        ...

    def restoring(self, *, reference_point: NDArray[np.float64], g: float) -> NDArray[np.float64]:
        """Restoring (6, 6) of the liquid load in the frequency domain."""
        ...

    def frozen(self) -> TankLike:
        """Return the same liquid as a rigid mass (m = 0 extra coordinates)."""
        ...


class KernelLike(Protocol):
    """A retardation kernel: ``t`` (n_t,) uniform from 0 (s), ``values`` (n_t, n, n) (N/m)."""

    @property
    def t(self) -> NDArray[np.float64]:
        """Sample times (s)."""
        ...

    @property
    def values(self) -> NDArray[np.float64]:
        """K(t) (n_t, n, n) in N/m (force in DOF i per velocity of DOF j)."""
        ...


class StateSpaceLike(Protocol):
    """A radiation realisation z' = a z + b v, mu = c z + d v."""

    @property
    def a(self) -> NDArray[np.float64]:
        """State matrix (nz, nz)."""
        ...

    @property
    def b(self) -> NDArray[np.float64]:
        """Input matrix (nz, n)."""
        ...

    @property
    def c(self) -> NDArray[np.float64]:
        """Output matrix (n, nz)."""
        ...

    @property
    def d(self) -> NDArray[np.float64]:
        """Feed-through (n, n)."""
        ...
