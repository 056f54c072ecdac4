//! `FlexibleJointController`: sampled-data position controllers for a flexible-joint arm, as
//! one Co-Simulation FMU (FMI 2.0 and FMI 3.0) whose fixed parameter `mode` picks the law
//! (`docs/model.md` §2.1; paper 1 §3 and §5, paper 2 §III).
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

/// The laws live in crates/control-laws, shared with the per-law controller FMUs.
pub use control_laws::single_link as laws;
pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::Controller);
