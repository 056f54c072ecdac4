//! `FlexibleJointReference`: the reference trajectories of the experiments (docs/model.md §3,
//! docs/ssp.md) as an FMI 2.0 Co-Simulation FMU, so that a closed loop runs in any SSP tool
//! without scripting. Its outputs are exact functions of its current time.
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::Reference);
