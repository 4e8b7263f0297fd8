"""Type stubs of the compiled Rust extension ``fost._core`` (conversion layer only)."""

import numpy as np
from numpy.typing import NDArray

__version__: str

# --- rao -----------------------------------------------------------------------------------
def rao(
    omega: NDArray[np.float64],
    mass: NDArray[np.float64],
    added_mass: NDArray[np.float64],
    damping: NDArray[np.float64],
    linear_damping: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    excitation: NDArray[np.complex128],
) -> NDArray[np.complex128]: ...


# (end)

# --- kernel ----------------------------------------------------------------------------------

# (end)

# --- waves -----------------------------------------------------------------------------------

# (end)

# --- cummins ---------------------------------------------------------------------------------

# (end)

# --- slosh -----------------------------------------------------------------------------------
from typing import Any as _Any  # noqa: E402

def slosh_tank(
    shape: str,
    dims: list[float],
    fill_height: float,
    density: float,
    g: float,
    n_modes: int,
    yaw_modes: int,
    position: list[float],
    heading: float,
    reference_point: list[float],
    damping_ratio: float,
    omega: NDArray[np.float64] | None = None,
) -> dict[str, _Any]: ...
def j1_prime_zeros(n: int) -> NDArray[np.float64]: ...
def slosh_periodic_kernel(
    shape: str,
    dims: list[float],
    fill_height: float,
    density: float,
    g: float,
    n_modes: int,
    yaw_modes: int,
    position: list[float],
    heading: float,
    reference_point: list[float],
    period: float,
    dt: float,
) -> NDArray[np.float64]: ...
def slosh_internal_kernel(
    shape: str,
    dims: list[float],
    fill_height: float,
    density: float,
    g: float,
    n_modes: int,
    yaw_modes: int,
    position: list[float],
    heading: float,
    reference_point: list[float],
    t: NDArray[np.float64],
) -> NDArray[np.float64]: ...
def slosh_fold_kernel(
    t: NDArray[np.float64], values: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]: ...

# (end)

# --- stats -----------------------------------------------------------------------------------

# (end)
