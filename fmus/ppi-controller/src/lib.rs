//! `FlexibleJointPpiController`: the cascaded P-PI controller (paper 1, Fig. 4), inner loop on the
//! motor velocity, alone, as an FMI 2.0 Co-Simulation FMU (docs/model.md §2.1, P-PI; paper 1, Fig.
//! 4).
//! The same law and sampling as `FlexibleJointController` with `mode = CascadePPI`, without
//! any enumeration to set: SSP tools that ignore enumerations run it as intended (docs/ssp.md).
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::PpiController);
