"""Type stubs of the compiled Rust extension ``fost._core`` (conversion layer only)."""

from collections.abc import Callable, Sequence
from typing import Any, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "__version__",
    "ChunkedSea",
    "CumminsSystem",
    "ExternalLoad",
    "DriftForce",
    "connector_linearisation",
    "detect_poles",
    "difference_components",
    "wave_drift_damping",
    "estimate_added_mass_inf",
    "far_field_drift",
    "fast_len",
    "filter_record",
    "forced_memory_force",
    "fit_state_space",
    "fit_state_space_shared",
    "gumbel_fit",
    "heave_correction",
    "internal_retardation",
    "internal_retardation_resampled",
    "interpolate_transfer",
    "kernel_recipe",
    "j1_prime_zeros",
    "jonswap",
    "kramers_kronig",
    "modal_assemble",
    "modal_frequency_response",
    "modal_impulse",
    "mooring_stiffness",
    "catenary_solve",
    "mooring_lines_force",
    "mooring_lines_stiffness",
    "pierson_moskowitz",
    "random_components",
    "rao",
    "rayleigh_estimate",
    "retardation",
    "run_many",
    "slosh_fold_causal",
    "slosh_fold_kernel",
    "slosh_internal_kernel",
    "slosh_periodic_kernel",
    "slosh_pole_images",
    "slosh_pole_kernel",
    "shared_frequency_response",
    "shared_impulse",
    "slosh_tank",
    "spectral_moments",
    "summary",
    "synthesis_threads",
    "synthesize_direct",
    "synthesize_grid",
    "synthesize_grid_split",
    "time_derivative",
    "welch",
]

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
def kernel_recipe(name: str) -> dict[str, Any]: ...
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
def fit_state_space_shared(
    t: NDArray[np.float64],
    kernel: NDArray[np.float64],
    *,
    omega: NDArray[np.float64] | None = None,
    damping: NDArray[np.float64] | None = None,
    excess_added_mass: NDArray[np.float64] | None = None,
    mass: NDArray[np.float64] | None = None,
    linear_damping: NDArray[np.float64] | None = None,
    stiffness: NDArray[np.float64] | None = None,
    motion_tol: float = 0.002,
    tol: float = 0.01,
    freq_tol: float = 0.01,
    max_order: int = 160,
    drop_tol: float = 1e-2,
    hankel_samples: int = 240,
    check_added_mass: bool = False,
    exclude: list[int] = ...,
) -> tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
]: ...
def shared_impulse(
    poles: NDArray[np.float64],
    b: NDArray[np.float64],
    c: NDArray[np.float64],
    t: NDArray[np.float64],
) -> NDArray[np.float64]: ...
def shared_frequency_response(
    poles: NDArray[np.float64],
    b: NDArray[np.float64],
    c: NDArray[np.float64],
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
def jonswap(
    omega: NDArray[np.float64],
    hs: float,
    tp: float,
    gamma: float = 3.3,
    sigma_a: float = 0.07,
    sigma_b: float = 0.09,
) -> NDArray[np.float64]: ...
def pierson_moskowitz(omega: NDArray[np.float64], hs: float, tp: float) -> NDArray[np.float64]: ...
def random_components(
    spectrum: NDArray[np.float64], dw: float, seed: int
) -> NDArray[np.complex128]: ...
def interpolate_transfer(
    omega: NDArray[np.float64], x: NDArray[np.complex128], w: NDArray[np.float64]
) -> NDArray[np.complex128]: ...
def synthesize_grid(
    c: NDArray[np.complex128],
    k0: int,
    transfer: NDArray[np.complex128],
    n_fft: int,
    n_samples: int,
    *,
    threads: int | None = None,
) -> NDArray[np.float64]: ...
def synthesize_grid_split(
    c: NDArray[np.complex128],
    k0: int,
    transfer: NDArray[np.complex128],
    n_fft: int,
    n_samples: int,
    *,
    split: int,
    threads: int | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def synthesis_threads(threads: int | None = None) -> int: ...
def fast_len(n: int) -> int: ...
def synthesize_direct(
    omega: NDArray[np.float64],
    c: NDArray[np.complex128],
    transfer: NDArray[np.complex128],
    h: float,
    n_samples: int,
) -> NDArray[np.float64]: ...
def filter_record(
    record: NDArray[np.float64], transfer: NDArray[np.complex128], n_fft: int, n_samples: int
) -> NDArray[np.float64]: ...
def forced_memory_force(
    t: NDArray[np.float64],
    values: NDArray[np.float64],
    h: float,
    velocity: NDArray[np.float64],
    length: float | None = None,
) -> NDArray[np.float64]: ...
def time_derivative(x: NDArray[np.float64], h: float) -> NDArray[np.float64]: ...

@final
class ChunkedSea:
    def __new__(
        cls,
        c: NDArray[np.complex128],
        k0: int,
        transfer: NDArray[np.complex128],
        n_fft: int,
        *,
        chunk: int | None = None,
    ) -> ChunkedSea: ...
    @property
    def chunk(self) -> int: ...
    @property
    def held_bytes(self) -> int: ...
    def fill(self, j0: int, rows: int) -> NDArray[np.float64]: ...

@final
class DriftForce:
    @staticmethod
    def newman(
        c: NDArray[np.complex128],
        k0: int,
        drift: NDArray[np.float64],
        n_fft: int,
        *,
        chunk: int | None = None,
    ) -> DriftForce: ...
    @staticmethod
    def qtf(
        c: NDArray[np.complex128],
        k0: int,
        dw: float,
        qtf_omega: NDArray[np.float64],
        qtf: NDArray[np.complex128],
        m_max: int,
        n_fft: int,
        *,
        chunk: int | None = None,
    ) -> DriftForce: ...
    @property
    def chunk(self) -> int: ...
    @property
    def held_bytes(self) -> int: ...
    def fill(self, j0: int, rows: int) -> NDArray[np.float64]: ...

def difference_components(
    c: NDArray[np.complex128],
    k0: int,
    dw: float,
    qtf_omega: NDArray[np.float64],
    qtf: NDArray[np.complex128],
    m_max: int,
) -> NDArray[np.complex128]: ...
def wave_drift_damping(
    omega: NDArray[np.float64],
    drift: NDArray[np.float64],
    w: NDArray[np.float64],
    a2: NDArray[np.float64],
    heading: float,
    g: float,
) -> NDArray[np.float64]: ...

# (end)

# --- cummins ---------------------------------------------------------------------------------
_Spring = tuple[int, Sequence[float], Sequence[float], float, float, bool]
_Connector = tuple[int, Sequence[float], int | None, Sequence[float], float, float, float]
_Catenary = tuple[int, Sequence[float], Sequence[float], float, float, float, float]

@final
class CumminsSystem:
    def __new__(
        cls,
        *,
        n: int,
        mass: NDArray[np.float64],
        damping: NDArray[np.float64],
        stiffness: NDArray[np.float64],
        dt: float,
        quadratic_damping: NDArray[np.float64] | None = None,
        origins: NDArray[np.float64] | None = None,
        springs: list[_Spring] = ...,
        connectors: list[_Connector] = ...,
        constant_force: NDArray[np.float64] | None = None,
        catenaries: list[_Catenary] = ...,
        kernel_t: NDArray[np.float64] | None = None,
        kernel_values: NDArray[np.float64] | None = None,
        kernel_length: float | None = None,
        block: int | None = None,
        pair_rtol: float = 1e-8,
        ss_a: NDArray[np.float64] | None = None,
        ss_b: NDArray[np.float64] | None = None,
        ss_c: NDArray[np.float64] | None = None,
        ss_d: NDArray[np.float64] | None = None,
        periodic_kernel: NDArray[np.float64] | None = None,
        external: ExternalLoad | None = None,
    ) -> CumminsSystem: ...
    def run(
        self,
        excitation: NDArray[np.float64],
        elevation: NDArray[np.float64],
        mean_force: NDArray[np.float64],
        *,
        n_steps: int,
        output_every: int,
        y0: Sequence[float],
        v0: Sequence[float],
        ramp: float,
        sea: ChunkedSea | None = None,
        drift: DriftForce | None = None,
    ) -> dict[str, Any]: ...
    def is_linear(self) -> bool: ...
    def memory_info(self) -> tuple[list[tuple[int, int]], int, int] | None: ...

@final
class ExternalLoad:
    def __new__(
        cls,
        factory: Callable[[], Any],
        objects: Sequence[tuple[int, tuple[float, float, float] | None]],
        origins: NDArray[np.float64],
        *,
        coupling: str = "extrapolate",
        name: str = "moordyn",
    ) -> ExternalLoad: ...
    def dofs(self) -> int: ...
    def drive(
        self, t: Sequence[float], y: NDArray[np.float64], v: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

def mooring_stiffness(
    springs: list[_Spring], origins: NDArray[np.float64], n: int
) -> NDArray[np.float64]: ...
def connector_linearisation(
    connectors: list[_Connector], origins: NDArray[np.float64], n: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...

# (end)

# --- mooring lines ---------------------------------------------------------------------------
def catenary_solve(line: _Catenary, x: float, z: float) -> dict[str, Any]: ...
def mooring_lines_force(
    springs: list[_Spring],
    catenaries: list[_Catenary],
    origins: NDArray[np.float64],
    x: Sequence[float],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def mooring_lines_stiffness(
    springs: list[_Spring],
    catenaries: list[_Catenary],
    origins: NDArray[np.float64],
    x0: Sequence[float],
) -> NDArray[np.float64]: ...

# --- slosh -----------------------------------------------------------------------------------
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
) -> dict[str, Any]: ...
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
    damping_ratio: float,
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
def slosh_pole_images(
    poles: list[float], masses: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]: ...
def slosh_pole_kernel(
    poles: list[float], masses: NDArray[np.float64], t: NDArray[np.float64]
) -> NDArray[np.float64]: ...
def slosh_fold_causal(
    t: NDArray[np.float64], values: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]: ...
def slosh_fold_kernel(
    t: NDArray[np.float64], values: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]: ...

# (end)

# --- stats -----------------------------------------------------------------------------------
def summary(x: NDArray[np.float64], dt: float) -> NDArray[np.float64]: ...
def welch(
    x: NDArray[np.float64], dt: float, nperseg: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...

# (end)

# --- ensemble and extremes ---------------------------------------------------------
def run_many(
    system: CumminsSystem,
    realise: Callable[
        [int],
        tuple[
            NDArray[np.float64],
            NDArray[np.float64],
            NDArray[np.float64],
            float,
            ChunkedSea | None,
            DriftForce | None,
        ],
    ],
    n_runs: int,
    *,
    n_steps: int,
    output_every: int,
    y0: Sequence[float],
    v0: Sequence[float],
    keep: str,
    start: float = 0.0,
    workers: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]] | dict[str, NDArray[np.float64]]: ...
def gumbel_fit(
    maxima: NDArray[np.float64], *, method: str, probability: float, confidence: float
) -> NDArray[np.float64]: ...
def rayleigh_estimate(
    m0: NDArray[np.float64], m2: NDArray[np.float64], *, duration: float, probability: float
) -> NDArray[np.float64]: ...
def spectral_moments(
    omega: NDArray[np.float64], s: NDArray[np.float64], orders: Sequence[int]
) -> NDArray[np.float64]: ...

# (end)

# --- far_field_drift -------------------------------------------------------------------------
def far_field_drift(
    omega: NDArray[np.float64],
    heading: float,
    theta: NDArray[np.float64],
    kochin_diffraction: NDArray[np.complex128],
    kochin_radiation: NDArray[np.complex128],
    motion: NDArray[np.complex128],
    rho: float,
    g: float,
    depth: float,
) -> NDArray[np.float64]: ...
