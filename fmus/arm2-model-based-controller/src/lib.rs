//! `FlexibleJointArm2ModelBasedController`: paper 2's variable-structure law for the 2-link arm
//! with its nominal-model term (eq. 22) always on, as an FMI 2.0 Co-Simulation FMU: what
//! `FlexibleJointArm2Controller` computes with `feedforward = ModelBased`, without an enumeration
//! to set, for SSP tools that ignore enumerations (docs/ssp.md).
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::Arm2ModelBasedController);
