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
    omega_range: tuple[float, float] | None = None,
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

def fit_state_space(
    t: NDArray[np.float64],
    kernel: NDArray[np.float64],
    *,
    omega: NDArray[np.float64] | None = None,
    damping: NDArray[np.float64] | None = None,
    excess_added_mass: NDArray[np.float64] | None = None,
    tol: float = 0.01,
    freq_tol: float = 0.01,
    max_order: int = 48,
    drop_tol: float = 1e-2,
    hankel_samples: int = 240,
    check_added_mass: bool = False,
    exclude: list[int] = ...,
    repair_passivity: bool = True,
) -> tuple[
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.int64],
]: ...
def modal_assemble(
    n: int, mode_pair: NDArray[np.int64], mode_params: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def modal_impulse(
    n: int, mode_pair: NDArray[np.int64], mode_params: NDArray[np.float64], t: NDArray[np.float64]
) -> NDArray[np.float64]: ...
def modal_frequency_response(
    n: int,
    mode_pair: NDArray[np.int64],
    mode_params: NDArray[np.float64],
    omega: NDArray[np.float64],
) -> NDArray[np.complex128]: ...

def internal_retardation(
    omega: NDArray[np.float64],
    a_internal: NDArray[np.float64],
    t: NDArray[np.float64],
    poles: list[float],
    *,
    pole_masses: NDArray[np.float64] | None = None,
    added_mass_inf: NDArray[np.float64] | None = None,
    tail: bool = True,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def internal_retardation_resampled(
    omega: NDArray[np.float64],
    a_internal: NDArray[np.float64],
    added_mass_inf: NDArray[np.float64],
    t: NDArray[np.float64],
    domega: float,
) -> NDArray[np.float64]: ...
def detect_poles(omega: NDArray[np.float64], a_internal: NDArray[np.float64]) -> list[float]: ...
def heave_correction(
    omega: NDArray[np.float64],
    a33_total: NDArray[np.float64],
    a33_external: NDArray[np.float64],
    c33_tank: float,
    *,
    g: float = 9.81,
    depth: float = ...,
) -> NDArray[np.float64]: ...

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
