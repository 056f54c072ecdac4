//! `FlexibleJointArm2`: a planar two-link arm in the vertical plane with elastic joints
//! (Spong's model; paper 2, eqs. 1–2; MODEL.md §4), as an FMI 2.0 Co-Simulation FMU.
#![allow(non_snake_case)] // the library is named after the model identifier

pub mod model;
pub mod variables;

fmu_framework::export_fmu!(model::Arm2);
