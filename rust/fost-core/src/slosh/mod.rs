//! Internal-tank sloshing in linear potential flow (derivation in `docs/sloshing.md`).
//!
//! * [`cylinder`] and [`rectangle`] reduce an upright tank's liquid to constants in its own frame
//!   ([`tank::TankModel`]): natural frequencies, modal masses, excitation heights, rigid-lid
//!   inertia, free-surface moments;
//! * [`load`] moves loads from the tank frame to the hull's reference point;
//! * [`modal`] assembles the modes as extra coordinates of the hull's equation of motion (the
//!   causal model of `tank_model="modal"`) and eliminates them for the frequency domain;
//! * [`periodic`] is the thesis's two-sided kernel convolution for periodic steady states, a
//!   load whose runs start from their steady state ([`crate::cummins::shooting`] finds it);
//! * [`bessel`] provides the Bessel functions the cylinder needs.

pub mod bessel;
pub mod cylinder;
pub mod load;
pub mod modal;
pub mod periodic;
pub mod rectangle;
pub mod tank;

pub use load::Placement;
pub use modal::{frequency_load, frozen, restoring, system, ModalSystem};
pub use tank::{Excitation, Mode, TankModel};

#[cfg(test)]
mod tests;
