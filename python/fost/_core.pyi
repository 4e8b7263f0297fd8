"""Type stubs of the compiled Rust extension ``fost._core`` (conversion layer only)."""

from collections.abc import Callable, Sequence
from typing import Any, Literal, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "__version__",
    "MODE_PARAMS",
    "PAIR_STATS",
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
    "GumbelFit",
    "gumbel_fits",
    "heave_correction",
    "internal_retardation",
    "internal_retardation_resampled",
    "interpolate_transfer",
    "KernelSettings",
    "j1_prime_zeros",
    "jonswap",
    "kramers_kronig",
    "ModalFit",
    "mooring_stiffness",
    "catenary_solve",
    "mooring_lines_force",
    "mooring_lines_stiffness",
    "pierson_moskowitz",
    "random_components",
    "rao",
    "rayleigh_estimate",
    "RetardationKernel",
    "retardation",
    "run_many",
    "slosh_fold_causal",
    "slosh_fold_kernel",
    "slosh_pole_images",
    "slosh_pole_kernel",
    "shared_frequency_response",
    "shared_impulse",
    "SloshTank",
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
PAIR_STATS: tuple[str, ...]
"""Columns of a per-pair state-space fit's ``stats`` table, in order."""
MODE_PARAMS: tuple[str, ...]
"""Columns of a modes table's ``mode_params`` (re_s, im_s, p, q), in order."""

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
@final
class KernelSettings:
    """Every choice a retardation kernel depends on (``fost_core::kernel::Settings``).

    An option not given keeps the core's default (damping form, cubic, Filon, tail and
    low-frequency extension, 5 tail points, zero_tol 1e-8, no resampling).
    """

    def __new__(
        cls,
        *,
        method: Literal["damping", "added_mass", "combined"] | None = None,
        interpolation: Literal["cubic", "linear"] | None = None,
        quadrature: Literal["filon", "trapezoid"] | None = None,
        domega: float | None = None,
        n_resample: int | None = None,
        tail: bool | None = None,
        low_frequency: bool | None = None,
        tail_points: int | None = None,
        zero_tol: float | None = None,
        resample_over_omega: bool | None = None,
        omega_range: tuple[float, float] | None = None,
    ) -> KernelSettings: ...
    @staticmethod
    def recipe(name: Literal["bemio"]) -> KernelSettings:
        """Return the settings of a named recipe (``"bemio"``: WEC-Sim BEMIO ``radiationIRF``)."""
    @property
    def method(self) -> Literal["damping", "added_mass", "combined"]:
        """Which coefficient the kernel is computed from."""
    @property
    def interpolation(self) -> Literal["cubic", "linear"]:
        """Interpolant of the data."""
    @property
    def quadrature(self) -> Literal["filon", "trapezoid"]:
        """Rule over the data range."""
    @property
    def domega(self) -> float | None:
        """Resampling step (rad/s), if resampled by step."""
    @property
    def n_resample(self) -> int | None:
        """Number of resampled points, if resampled by count."""
    @property
    def tail(self) -> bool:
        """Whether the fitted power-law high-frequency tail is added."""
    @property
    def low_frequency(self) -> bool:
        """Whether the [0, w_0] extension is added."""
    @property
    def tail_points(self) -> int:
        """Number of last frequencies the tail exponent is fitted to."""
    @property
    def zero_tol(self) -> float:
        """Relative size below which a DOF pair is skipped."""
    @property
    def resample_over_omega(self) -> bool:
        """Whether y / w is resampled instead of y (BEMIO)."""
    @property
    def omega_range(self) -> tuple[float, float] | None:
        """Frequency range (rad/s) of the resampled grid, if not the data's."""

def retardation(
    omega: NDArray[np.float64],
    damping: NDArray[np.float64],
    t: NDArray[np.float64],
    settings: KernelSettings | None = None,
    *,
    added_mass: NDArray[np.float64] | None = None,
    added_mass_inf: NDArray[np.float64] | None = None,
    added_mass_zero: NDArray[np.float64] | None = None,
) -> RetardationKernel:
    """Compute the retardation kernels of every DOF pair (``fost_core::kernel::retardation``).

    ``settings=None`` is ``KernelSettings()``: the core's defaults.
    """

@final
class RetardationKernel:
    """Retardation kernels with their diagnostics (``fost_core::kernel::Kernel``)."""

    @property
    def values(self) -> NDArray[np.float64]:
        """K(t_k)_ij (n_t, n, n)."""
    @property
    def tail(self) -> NDArray[np.float64]:
        """max_t |tail contribution| per pair (n, n)."""
    @property
    def error(self) -> NDArray[np.float64]:
        """Estimated max_t error per pair (n, n)."""
    @property
    def tail_exponent(self) -> NDArray[np.float64]:
        """Fitted damping-tail exponent per pair (n, n), 0 where no tail was used."""
    @property
    def active(self) -> NDArray[np.bool_]:
        """Pairs that were computed (n, n); the others are zero."""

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
    interpolation: Literal["cubic", "linear"] | None = None,
    tail: bool | None = None,
    low_frequency: bool | None = None,
    tail_points: int | None = None,
    zero_tol: float | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Return (A_inf, spread, per-frequency estimates) by Ogilvie's relation; ``None``: default."""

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
) -> ModalFit:
    """Fit a real modal realisation to every DOF pair of a kernel (``fost_core::statespace``)."""

@final
class ModalFit:
    """A per-pair modal realisation of a kernel (``fost_core::statespace::Fits``).

    Made by :func:`fit_state_space`, or from a modes table (a fit read back; its per-pair
    statistics are then NaN): ``mode_pair`` (m, 2) [i, j], ``mode_params`` (m, 4) with columns
    :data:`MODE_PARAMS`.
    """

    def __new__(
        cls, n: int, mode_pair: NDArray[np.int64], mode_params: NDArray[np.float64]
    ) -> ModalFit: ...
    @property
    def n(self) -> int:
        """Number of DOFs."""
    @property
    def mode_pair(self) -> NDArray[np.int64]:
        """The modes' DOF pairs (m, 2) [i, j]."""
    @property
    def mode_params(self) -> NDArray[np.float64]:
        """The modes' parameters (m, 4), columns :data:`MODE_PARAMS`."""
    @property
    def fitted_pairs(self) -> NDArray[np.int64]:
        """The fitted pairs (p, 2) [i, j], in state order."""
    @property
    def dropped(self) -> NDArray[np.int64]:
        """The pairs dropped as zero (d, 2) [i, j]."""
    @property
    def stats(self) -> NDArray[np.float64]:
        """Each fitted pair's statistics (p, 7), columns :data:`PAIR_STATS`."""
    def assemble(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Return the assembled realisation (A, B, C, D)."""
    def impulse(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Return the impulse response K_fit(t) (n_t, n, n)."""
    def frequency_response(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """Return the frequency response K^_fit(w) (n_w, n, n)."""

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
    """A spectral sea made a time chunk at a time (``fost_core::waves::ChunkedSynthesis``).

    Channel 0 is the elevation, channels 1.. the excitation; a run holds O(K + chunk) numbers.
    """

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
    """The slow-drift force of one realisation, made a time chunk at a time (Newman or QTF)."""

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
    """The prepared (immutable) system of the Cummins equation; ``run`` integrates one sea."""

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
        progress: Callable[[int, int], None] | None = None,
    ) -> dict[str, Any]:
        """Integrate one realisation (a periodic system from its periodic steady state).

        ``progress(done, total)`` (steps) is called from this thread every 0.1 s while the run
        goes on and once at its end; an exception from it stops the run and is raised.
        """
    @property
    def starts_periodic(self) -> bool:
        """True when runs start from their periodic steady state (found by shooting)."""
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
@final
class SloshTank:
    """The liquid model of one upright tank placed in a hull, built once (``fost_core::slosh``).

    ``dims`` is ``[radius]`` for ``shape="cylinder"``, ``[length, breadth]`` for
    ``"rectangle"``; ``position`` the tank bottom's centre and ``heading`` its x' axis in body
    axes, ``reference_point`` the point its matrices refer to.
    """

    def __new__(
        cls,
        shape: Literal["cylinder", "rectangle"],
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
    ) -> SloshTank: ...
    @property
    def mode_direction(self) -> list[Literal["x", "y", "yaw"]]:
        """Excitation of each mode."""
    @property
    def mode_index(self) -> NDArray[np.int64]:
        """Mode numbers (n_modes, 2): (n, 0), or (i, j) for yaw modes."""
    @property
    def mode_omega(self) -> NDArray[np.float64]:
        """Natural frequencies w_n (rad/s)."""
    @property
    def mode_mass(self) -> NDArray[np.float64]:
        """Modal masses m_n (kg; kg m^2 for yaw modes)."""
    @property
    def mode_excitation_height(self) -> NDArray[np.float64]:
        """Excitation heights z_n above the tank bottom (m)."""
    @property
    def mode_hinge_length(self) -> NDArray[np.float64]:
        """Hinge length g / w_n^2 (m): the hinge height less the excitation height."""
    @property
    def mode_wall_elevation(self) -> NDArray[np.float64]:
        """Free-surface elevation at the wall per unit modal coordinate (m/m)."""
    @property
    def liquid_mass(self) -> float:
        """Liquid mass (kg)."""
    @property
    def free_surface(self) -> NDArray[np.float64]:
        """Free-surface second moments of area [int y'^2 dA, int x'^2 dA] (m^4), tank axes."""
    @property
    def system(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Modal system (mass, damping, stiffness), each (6 + m, 6 + m)."""
    @property
    def restoring(self) -> NDArray[np.float64]:
        """Static liquid restoring c (6, 6) about the reference point."""
    @property
    def frozen(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The frozen liquid: (rigid inertia, weight restoring), each (6, 6)."""
    @property
    def impulsive(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The kernel model's instantaneous matrices (a(inf), b(inf)), each (6, 6)."""
    def frequency_load(
        self, omega: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the frequency-domain liquid load (a, b), each (n_w, 6, 6)."""
    def periodic_kernel(self, period: float, dt: float) -> NDArray[np.float64]:
        """Return the periodised internal kernel (N_P, 6, 6) for wave period ``period``."""
    def internal_kernel(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Return the closed-form internal kernel (n_t, 6, 6) at times ``t``."""

def j1_prime_zeros(n: int) -> NDArray[np.float64]: ...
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

@final
class GumbelFit:
    """A Gumbel distribution fitted to maxima (``fost_core::extremes::GumbelFit``)."""

    def __new__(
        cls, location: float, scale: float, n: int, method: Literal["mle", "moments"]
    ) -> GumbelFit: ...
    @property
    def location(self) -> float:
        """Location mu: the mode, i.e. the most probable maximum."""
    @property
    def scale(self) -> float:
        """Scale beta > 0."""
    @property
    def n(self) -> int:
        """Number of maxima fitted."""
    @property
    def method(self) -> Literal["mle", "moments"]:
        """How the parameters were estimated."""
    def quantile(self, probability: float) -> float:
        """Return the p-quantile mu - beta ln(-ln p)."""
    def quantile_interval(self, probability: float, confidence: float) -> tuple[float, float]:
        """Return the two-sided asymptotic confidence interval (lower, upper) of the p-quantile."""

def gumbel_fits(
    maxima: NDArray[np.float64], *, method: Literal["mle", "moments"]
) -> list[GumbelFit]:
    """Fit a Gumbel distribution to each row of ``maxima`` (n_groups, n_samples), NaN ignored."""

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
