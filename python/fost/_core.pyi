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
    "InternalKernel",
    "RayleighEstimate",
    "SharedFit",
    "SUMMARY_STATS",
    "matrix_force",
    "mooring_stiffness",
    "mooring_lines_force",
    "LineForces",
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
SUMMARY_STATS: tuple[str, ...]
"""Columns of a summary table (max, min, mean, std, tz), in order."""

# --- rao -----------------------------------------------------------------------------------
def rao(
    omega: NDArray[np.float64],
    mass: NDArray[np.float64],
    added_mass: NDArray[np.float64],
    damping: NDArray[np.float64],
    linear_damping: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    excitation: NDArray[np.complex128],
) -> NDArray[np.complex128]:
    """Return the complex RAO (n_omega, n) of [-w^2 (M + A) + i w (B + B_lin) + C] x = X."""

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
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return (A (n_w, n, n), B (n_w, n, n)) rebuilt from the kernel by Kramers-Kronig."""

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
    tol: float,
    freq_tol: float,
    max_order: int,
    drop_tol: float,
    hankel_samples: int,
    repair_passivity: bool,
    omega: NDArray[np.float64] | None = None,
    damping: NDArray[np.float64] | None = None,
    excess_added_mass: NDArray[np.float64] | None = None,
    check_added_mass: bool = False,
    exclude: list[int] = ...,
    anchors: list[float] = ...,
    anchor_body: tuple[list[float], list[float], list[float]] | None = None,
) -> ModalFit:
    """Fit a real modal realisation to every DOF pair of a kernel (``fost_core::statespace``).

    The tolerances and orders have no default here: :func:`fost.fit_state_space` holds them.
    ``anchors`` (rad/s): frequencies where a pair's transform is held to the kernel's, where its
    plain fit misses it; ``anchor_body``: the diagonals (mass with A_inf, linear damping,
    stiffness) over the kernel's DOFs of the body whose motion decides which misses count.
    """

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
    motion_tol: float,
    tol: float,
    freq_tol: float,
    max_order: int,
    drop_tol: float,
    hankel_samples: int,
    omega: NDArray[np.float64] | None = None,
    damping: NDArray[np.float64] | None = None,
    excess_added_mass: NDArray[np.float64] | None = None,
    mass: NDArray[np.float64] | None = None,
    linear_damping: NDArray[np.float64] | None = None,
    stiffness: NDArray[np.float64] | None = None,
    check_added_mass: bool = False,
    exclude: list[int] = ...,
) -> SharedFit:
    """Fit one shared-pole realisation to the whole kernel (``fost_core::statespace::shared``).

    ``omega`` and ``damping`` (both or neither) add the frequency tolerance; ``mass``,
    ``linear_damping`` and ``stiffness`` (all three or none) weight the error by the body's
    response.
    """

@final
class SharedFit:
    """A shared-pole realisation of a kernel and how it was found (``statespace::SharedFit``).

    Made by :func:`fit_state_space_shared`, or from a pole table (m, 2) [sigma, w] and B (r, n),
    C (n, r) (a fit read back, with the statistics it stored; NaN, 0 or empty where not given).
    """

    def __new__(
        cls,
        pole_table: NDArray[np.float64],
        b: NDArray[np.float64],
        c: NDArray[np.float64],
        *,
        k_error: float = ...,
        b_error: float = ...,
        a_error: float = ...,
        motion_error: float = ...,
        min_damping: float = ...,
        converged: bool = True,
        reflected: int = 0,
        era_order: int = 0,
        method: Literal["era", "vector_fit"] = "era",
        hankel_sv: list[float] = ...,
    ) -> SharedFit: ...
    @property
    def n(self) -> int:
        """Number of DOFs n."""
    @property
    def order(self) -> int:
        """Total number of states r."""
    @property
    def pole_table(self) -> NDArray[np.float64]:
        """The poles (m, 2) [sigma, w]: a real pole sigma (w = 0) or the pair sigma +- i w."""
    @property
    def b(self) -> NDArray[np.float64]:
        """Input matrix B (r, n)."""
    @property
    def c(self) -> NDArray[np.float64]:
        """Output matrix C (n, r)."""
    @property
    def k_error(self) -> float:
        """The kernel error max |K_fit - K|_ij / sqrt(max|K_ii| max|K_jj|)."""
    @property
    def b_error(self) -> float:
        """The same for B(w) (NaN without frequency data)."""
    @property
    def a_error(self) -> float:
        """The same for A(w) - A_inf (NaN without frequency data)."""
    @property
    def motion_error(self) -> float:
        """The motion-weighted error (NaN without the body's matrices)."""
    @property
    def min_damping(self) -> float:
        """Smallest eigenvalue of the fit's damping relative to the largest of the data."""
    @property
    def converged(self) -> bool:
        """Whether every tolerance was met."""
    @property
    def reflected(self) -> int:
        """Right-half-plane poles reflected in the kept model."""
    @property
    def era_order(self) -> int:
        """Order of the model before balanced truncation (ERA's, or the vector fit's)."""
    @property
    def method(self) -> Literal["era", "vector_fit"]:
        """How the poles were found: ERA, or vector fitting where ERA met no tolerance."""
    @property
    def hankel_sv(self) -> NDArray[np.float64]:
        """Singular values of the block Hankel matrix relative to the largest."""
    def assemble(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Return the assembled realisation (A block diagonal, B, C, D = 0)."""
    def impulse(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Return the impulse response K_fit(t) = C e^{A t} B (n_t, n, n)."""
    def frequency_response(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """Return the frequency response K^_fit(w) = C (i w I - A)^-1 B (n_w, n, n)."""

def internal_retardation(
    omega: NDArray[np.float64],
    a_internal: NDArray[np.float64],
    t: NDArray[np.float64],
    poles: list[float],
    *,
    pole_masses: NDArray[np.float64] | None = None,
    added_mass_inf: NDArray[np.float64] | None = None,
    tail: bool = True,
) -> InternalKernel:
    """Return the internal-liquid kernel of a(w), poles as poles (``kernel::internal``)."""

@final
class InternalKernel:
    """An internal-liquid kernel with the decomposition of a(w) it used."""

    @property
    def values(self) -> NDArray[np.float64]:
        """k(t_k)_ij (n_t, n, n), odd in t."""
    @property
    def added_mass_inf(self) -> NDArray[np.float64]:
        """a_inf (n, n), given or fitted."""
    @property
    def pole_masses(self) -> NDArray[np.float64]:
        """Pole masses m_n (n_p, n, n), given or fitted."""
    @property
    def remainder(self) -> NDArray[np.float64]:
        """max_w |a - a_inf - pole terms| (n, n): the part integrated numerically."""

def internal_retardation_resampled(
    omega: NDArray[np.float64],
    a_internal: NDArray[np.float64],
    added_mass_inf: NDArray[np.float64],
    t: NDArray[np.float64],
    domega: float,
) -> NDArray[np.float64]:
    """Return the thesis's resampled trapezoid internal kernel (n_t, n, n)."""

def detect_poles(omega: NDArray[np.float64], a_internal: NDArray[np.float64]) -> list[float]:
    """Return the poles (rad/s) found in the diagonal of a(w)."""

def heave_correction(
    omega: NDArray[np.float64],
    a33_total: NDArray[np.float64],
    a33_external: NDArray[np.float64],
    c33_tank: float,
    *,
    g: float,
    depth: float,
) -> NDArray[np.float64]:
    """Return the internal-liquid heave added mass by the heave correction of thesis eq. 4.5."""

# --- waves -----------------------------------------------------------------------------------
def jonswap(
    omega: NDArray[np.float64],
    hs: float,
    tp: float,
    gamma: float = 3.3,
    sigma_a: float = 0.07,
    sigma_b: float = 0.09,
) -> NDArray[np.float64]:
    """Return the JONSWAP spectrum S(w) (m^2 s/rad), DNV-RP-C205 eq. 3.5.5.2."""

def pierson_moskowitz(omega: NDArray[np.float64], hs: float, tp: float) -> NDArray[np.float64]:
    """Return the Pierson-Moskowitz spectrum S(w) (m^2 s/rad), DNV-RP-C205 eq. 3.5.5.1."""

def random_components(
    spectrum: NDArray[np.float64], dw: float, seed: int
) -> NDArray[np.complex128]:
    """Return the amplitudes sqrt(2 S dw) e^{i phi}, phases from ChaCha20 seeded with seed."""

def interpolate_transfer(
    omega: NDArray[np.float64], x: NDArray[np.complex128], w: NDArray[np.float64]
) -> NDArray[np.complex128]:
    """Return transfer functions (n_w, n) at w (linear in Re/Im; held below, zero above)."""

def synthesize_grid(
    c: NDArray[np.complex128],
    k0: int,
    transfer: NDArray[np.complex128],
    n_fft: int,
    n_samples: int,
    *,
    threads: int | None = None,
) -> NDArray[np.float64]:
    """Return Re sum_k c_k T(w_k) e^{i w_k t_j} on the FFT grid (n_samples, n), by inverse FFTs."""

def synthesize_grid_split(
    c: NDArray[np.complex128],
    k0: int,
    transfer: NDArray[np.complex128],
    n_fft: int,
    n_samples: int,
    *,
    split: int,
    threads: int | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return :func:`synthesize_grid`'s first ``split`` channels and the others, apart."""

def synthesis_threads(threads: int | None = None) -> int:
    """Return the number of threads the synthesis uses for ``threads`` (None: rayon's pool)."""

def fast_len(n: int) -> int:
    """Return the smallest 2^a 3^b 5^c >= n (the FFT lengths the synthesis uses)."""

def synthesize_direct(
    omega: NDArray[np.float64],
    c: NDArray[np.complex128],
    transfer: NDArray[np.complex128],
    h: float,
    n_samples: int,
) -> NDArray[np.float64]:
    """Return Re sum_k c_k T(w_k) e^{i w_k t_j} at t_j = j h by direct summation."""

def filter_record(
    record: NDArray[np.float64], transfer: NDArray[np.complex128], n_fft: int, n_samples: int
) -> NDArray[np.float64]:
    """Return a record filtered by transfer functions given on the FFT grid."""

def forced_memory_force(
    t: NDArray[np.float64],
    values: NDArray[np.float64],
    h: float,
    velocity: NDArray[np.float64],
    length: float | None = None,
) -> NDArray[np.float64]:
    """Return the radiation memory force mu (n_t, n) of a prescribed velocity history."""

def matrix_force(x: NDArray[np.float64], m: NDArray[np.float64], width: int) -> NDArray[np.float64]:
    """Return -x[:, :k] m.T of a recorded series, (n_t, width), zeros past m's rows."""

def time_derivative(x: NDArray[np.float64], h: float) -> NDArray[np.float64]:
    """Return the time derivative (n_t, n) of a series sampled every h s."""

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
    def chunk(self) -> int:
        """Rows filled per chunk."""
    @property
    def held_bytes(self) -> int:
        """Bytes held: components, chirps and transform, and the FFT buffers kept.

        The FFT buffers are counted once rows have been filled (one per thread that filled at
        once).
        """
    def fill(self, j0: int, rows: int) -> NDArray[np.float64]:
        """Return rows [j0, j0 + rows) of every channel (rows, n_ch), made in chunks."""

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
    ) -> DriftForce:
        """Return the force of Newman's approximation Q_ij = (D_i + D_j) / 2 for ``c``.

        The components ``c`` are at w_k = (k0 + k) dw, the drift coefficients ``drift``
        (K, n) at them.
        """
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
    ) -> DriftForce:
        """Return the force of the full difference-frequency QTF ``qtf`` (n_q, n_q, n).

        ``qtf`` is on ``qtf_omega``, interpolated bilinearly to the component pairs, differences
        m dw up to m = ``m_max``.
        """
    @property
    def chunk(self) -> int:
        """Rows filled per chunk."""
    @property
    def held_bytes(self) -> int:
        """Bytes of components, chirps and transform held."""
    def fill(self, j0: int, rows: int) -> NDArray[np.float64]:
        """Return rows [j0, j0 + rows) of the drift force (rows, n), made in chunks."""

def difference_components(
    c: NDArray[np.complex128],
    k0: int,
    dw: float,
    qtf_omega: NDArray[np.float64],
    qtf: NDArray[np.complex128],
    m_max: int,
) -> NDArray[np.complex128]:
    """Return the difference-frequency components b_0 .. b_M (M + 1, n) of a QTF."""

def wave_drift_damping(
    omega: NDArray[np.float64],
    drift: NDArray[np.float64],
    w: NDArray[np.float64],
    a2: NDArray[np.float64],
    heading: float,
    g: float,
) -> NDArray[np.float64]:
    """Return the wave-drift damping matrix (n, n) by Aranha's formula."""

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
    def is_linear(self) -> bool:
        """Return whether the system is linear, so that its steps can be done in closed form."""
    def closed_form(self, output_every: int = 1) -> bool:
        """Return whether a run recording every ``output_every`` steps uses a closed-form step.

        The dense product or the modal chain (:meth:`modal`). Else it evaluates the four stages:
        a non-linear system, or a large realisation whose closed forms cost more.
        """
    def modal(self, output_every: int = 1) -> bool:
        """Return whether such a run takes the closed-form step in the eigenbasis of its matrix.

        O(n_states) per step, inputs and recorded values as matrix products over blocks of
        steps; false where the step matrix has no well-conditioned eigenbasis (dense product).
        """

@final
class ExternalLoad:
    """An external model coupled to a system (``fost_core::cummins::coupled``).

    ``objects``: (body, None) for a coupled body (6 DOFs), (body, point) for a point fixed on a
    body (3 DOFs); ``origins`` (n_body, 3) the bodies' reference points.
    """

    def __new__(
        cls,
        factory: Callable[[], Any],
        objects: Sequence[tuple[int, tuple[float, float, float] | None]],
        origins: NDArray[np.float64],
        *,
        coupling: Literal["extrapolate", "hold"] = "extrapolate",
        name: str = "moordyn",
    ) -> ExternalLoad: ...
    def dofs(self) -> int:
        """Return the number of coupled DOFs (6 per body, 3 per point)."""
    def drive(
        self, t: Sequence[float], y: NDArray[np.float64], v: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Return the loads (n_t, n) of one run of the model driven along ``y``, ``v`` (n_t, n)."""

def mooring_stiffness(
    springs: list[_Spring], origins: NDArray[np.float64], n: int
) -> NDArray[np.float64]:
    """Return the linear stiffness (n, n) of mooring springs at the reference position."""

def connector_linearisation(
    connectors: list[_Connector], origins: NDArray[np.float64], n: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return the linear stiffness and damping (n, n) of connectors at the reference position."""

# --- mooring lines ---------------------------------------------------------------------------
def mooring_lines_force(
    springs: list[_Spring],
    catenaries: list[_Catenary],
    origins: NDArray[np.float64],
    x: Sequence[float],
) -> LineForces:
    """Return the generalised force and each line's state at the body state ``x`` (n,)."""

@final
class LineForces:
    """The force of a set of lines at a body state and each line's state (springs first)."""

    @property
    def force(self) -> NDArray[np.float64]:
        """Generalised force (n,) of all lines (N, N m)."""
    @property
    def tension(self) -> NDArray[np.float64]:
        """Fairlead tension per line (N)."""
    @property
    def anchor_tension(self) -> NDArray[np.float64]:
        """Anchor tension per line (N)."""
    @property
    def uplift(self) -> NDArray[np.float64]:
        """Vertical force on the anchor per line (N; > 0: uplift)."""
    @property
    def laid(self) -> NDArray[np.float64]:
        """Length lying on the seabed per line (m)."""

def mooring_lines_stiffness(
    springs: list[_Spring],
    catenaries: list[_Catenary],
    origins: NDArray[np.float64],
    x0: Sequence[float],
) -> NDArray[np.float64]:
    """Return the linear stiffness -dF/dx (n, n) of springs and catenaries about x0."""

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

def j1_prime_zeros(n: int) -> NDArray[np.float64]:
    """Return the first n zeros of J1' (a circular tank's wave numbers times R)."""

def slosh_pole_images(
    poles: list[float], masses: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]:
    """Return the periodised pole terms (N_P, n, n) of poles with mass matrices (n_p, n, n)."""

def slosh_pole_kernel(
    poles: list[float], masses: NDArray[np.float64], t: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Return the pole part (n_t, n, n) of an internal kernel at times t."""

def slosh_fold_causal(
    t: NDArray[np.float64], values: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]:
    """Return a causal (radiation) kernel folded over the wave period (N_P, n, n)."""

def slosh_fold_kernel(
    t: NDArray[np.float64], values: NDArray[np.float64], period: float, dt: float
) -> NDArray[np.float64]:
    """Return a kernel sampled at 0, dt, 2 dt, ... folded into its periodic form (N_P, n, n)."""

# --- stats -----------------------------------------------------------------------------------
def summary(x: NDArray[np.float64], dt: float) -> NDArray[np.float64]:
    """Return each column's statistics of ``x`` (n_t, n_ch): (n_ch, 5), :data:`SUMMARY_STATS`."""

def welch(
    x: NDArray[np.float64], dt: float, nperseg: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return Welch's PSD: (omega (rad/s), S (n_omega, n_ch) in unit^2 s/rad)."""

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
    keep: Literal["series", "statistics"],
    start: float = 0.0,
    workers: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]] | dict[str, NDArray[np.float64]]:
    """Run ``n_runs`` realisations of one system in parallel (``realise(i)`` gives run i's sea).

    ``keep="series"``: a list of output dicts (as :meth:`CumminsSystem.run`);
    ``keep="statistics"``: a dict of (n_runs, k, 5) summary tables (columns
    :data:`SUMMARY_STATS`) of motion, velocity, tensions, connector_tensions, elevation
    (n_runs, 5) and samples (n_runs,).
    """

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
        """Scale beta > 0 (0 for maxima without spread: the degenerate distribution)."""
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
) -> RayleighEstimate:
    """Return the Rayleigh estimates of the maxima for each (m0, m2) pair over ``duration``."""

@final
class RayleighEstimate:
    """Rayleigh estimates of the maxima of k channels, each an array (k,), above the mean."""

    @property
    def tz(self) -> NDArray[np.float64]:
        """Mean zero up-crossing period 2 pi sqrt(m0 / m2) (s)."""
    @property
    def n_cycles(self) -> NDArray[np.float64]:
        """Number of cycles N = T / Tz."""
    @property
    def most_probable(self) -> NDArray[np.float64]:
        """Most probable maximum sigma sqrt(2 ln N)."""
    @property
    def expected(self) -> NDArray[np.float64]:
        """Expected maximum sigma (sqrt(2 ln N) + gamma / sqrt(2 ln N))."""
    @property
    def quantile(self) -> NDArray[np.float64]:
        """The ``probability``-quantile of the maximum."""
    @property
    def probability(self) -> float:
        """The probability of :attr:`quantile`."""

def spectral_moments(
    omega: NDArray[np.float64], s: NDArray[np.float64], orders: Sequence[int]
) -> NDArray[np.float64]:
    """Return the moments int w^k S(w) dw (trapezoid) of each column of s: (n_k, n_ch)."""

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
) -> NDArray[np.float64]:
    """Return the far-field mean drift (n_omega, 3): surge, sway, yaw per amplitude squared."""
