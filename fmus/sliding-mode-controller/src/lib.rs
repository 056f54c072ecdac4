//! `FlexibleJointSlidingModeController`: the sliding-mode controller for one link (paper 2, eqs.
//! 3-8), alone, as an FMI 2.0 Co-Simulation FMU (docs/model.md §2.1, sliding mode; paper 2, eqs.
//! 3–8).
//! The same law and sampling as `FlexibleJointController` with `mode = SlidingMode`, without
//! any enumeration to set: SSP tools that ignore enumerations run it as intended (docs/ssp.md).
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::SlidingModeController);
