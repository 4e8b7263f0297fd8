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
def retardation(
    omega: NDArray[np.float64],
    damping: NDArray[np.float64],
    t: NDArray[np.float64],
    *,
    added_mass: NDArray[np.float64] | None = None,
    added_mass_inf: NDArray[np.float64] | None = None,
    added_mass_zero: NDArray[np.float64] | None = None,
    method: str = "damping",
    interpolation: str = "cubic",
    quadrature: str = "filon",
    domega: float | None = None,
    n_resample: int | None = None,
    tail: bool = True,
    low_frequency: bool = True,
    tail_points: int = 5,
    zero_tol: float = 1e-8,
    resample_over_omega: bool = False,
) -> tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
]: ...

def kramers_kronig(
    t: NDArray[np.float64],
    kernel: NDArray[np.float64],
    omega: NDArray[np.float64],
    added_mass_inf: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def estimate_added_mass_inf(
    omega: NDArray[np.float64],
    damping: NDArray[np.float64],
    added_mass: NDArray[np.float64],
    *,
    duration: float | None = None,
    interpolation: str = "cubic",
    tail: bool = True,
    low_frequency: bool = True,
    tail_points: int = 5,
    zero_tol: float = 1e-8,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...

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

# (end)

# --- stats -----------------------------------------------------------------------------------

# (end)
