//! Wave spectra, reproducible random phases, and FFT synthesis of the wave elevation and the
//! excitation force.
//!
//! A sea state is a sum of components eta(t) = Re sum_k c_k e^{i w_k t}, c_k = a_k e^{i phi_k},
//! a_k = sqrt(2 S(w_k) dw) (e.g. Faltinsen 1990, eq. 2.63 and sec. 2.4). On the grid
//! w_k = k dw with dw = 2 pi / (N h), the sum at t_j = j h is an inverse real FFT of length N
//! (evaluated as L of length N / L, as the components are band-limited: `polyphase`), and the
//! series repeats only after N h >= the simulated duration. The excitation force of DOF i is
//! the same sum with c_k X_i(w_k) (WAMIT convention F = Re[a X e^{i w t}]). A run that must not
//! hold its whole realisation fills it a time chunk at a time instead (`chunked`, a chirp-z
//! transform per chunk). The second-order (difference-frequency) drift force of the same
//! components is synthesised the same way (`drift`: Newman's approximation or a full QTF).

pub mod chunked;
pub mod drift;
pub mod drift_damping;
pub mod phases;
pub mod polyphase;
pub mod spectrum;
pub mod synthesis;
#[cfg(test)]
mod test_cases;

pub use chunked::{fast_len, ChunkedSynthesis};
pub use drift::{difference_components, DriftSynthesis};
pub use drift_damping::wave_drift_damping;
pub use phases::random_components;
pub use polyphase::{
    grid_threads, group_len, phase_count, synthesize_grid, synthesize_grid_blocks, synthesize_grid_into, GridOptions,
};
pub use spectrum::{jonswap, pierson_moskowitz};
pub use synthesis::{filter_record, interpolate_transfer, synthesize_direct};
