//! `FlexibleJointArm2Controller`: paper 2's variable-structure controller with fast-mode
//! damping for a two-link arm with elastic joints, as a Co-Simulation FMU in FMI 2.0 and FMI 3.0.
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::Arm2Controller);
