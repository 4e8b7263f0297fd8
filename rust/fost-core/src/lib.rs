//! # fost-core
//!
//! The numerical core of fost: everything that costs time lives here, as plain functions on
//! `ndarray` views, with no Python in sight (`cargo test` runs it without an interpreter).
//!
//! Conventions (shared with the Python layer, see `docs/conventions.md`):
//! - degrees of freedom are ordered surge, sway, heave, roll, pitch, yaw per body, SI units,
//!   rotations in radians;
//! - harmonic quantities follow WAMIT: `eta(t) = Re[a e^{i w t}]`, `F(t) = Re[a X(w) e^{i w t}]`;
//! - arrays indexed by frequency put the frequency first: `(n_omega, n, n)`.
//!
//! Errors are values ([`FostError`]); no function of this crate panics on bad input.

// Each module says what it holds in its own (inner) docs: outer `///` docs here would make
// rustdoc resolve the modules' intra-doc links in the crate root.
pub mod alloc;
pub mod error;
pub mod validate;

pub mod rao;

pub mod cummins;
pub mod ensemble;
pub mod extremes;
pub mod far_field_drift;
pub mod kernel;
pub mod slosh;
pub mod statespace;
pub mod stats;
pub mod waves;

pub use error::{FostError, Result};
