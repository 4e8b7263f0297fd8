//! Statistics of time series (issue 4: per-DOF tables as the thesis's Tables 4.5/4.6, response
//! spectra; issue 7 builds extreme values on them).

pub mod accumulator;
pub mod spectrum;
pub mod summary;

pub use accumulator::Accumulator;
pub use spectrum::welch;
pub use summary::{summary, Summary};
