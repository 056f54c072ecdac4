//! The control laws of the single-link controllers, in one place for every FMU that runs them:
//! `FlexibleJointController` (all three, chosen by its enumeration `mode`) and the per-law FMUs
//! (`FlexibleJointNdcController`, `FlexibleJointPpiController`,
//! `FlexibleJointSlidingModeController`), which exist because several SSP tools ignore FMI 2.0
//! enumerations (docs/ssp.md).
#![forbid(unsafe_code)]

pub mod arm2;
pub mod arm_n;
pub mod sampled;
pub mod single_link;
pub mod table;

// For the paths that `table!` and `sampled_controller!` expand to in the FMU crates.
#[doc(hidden)]
pub use fmu_framework as __fmu;
#[doc(hidden)]
pub use physics as __physics;

pub use single_link::*;
