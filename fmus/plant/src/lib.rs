//! `FlexibleJointPlant`: a single-link robot arm with a flexible joint (two-mass model),
//! as an FMU for Co-Simulation and Model Exchange in FMI 2.0 and FMI 3.0. See `docs/model.md` §1
//! and paper 1, eqs. 1–3.
#![allow(non_snake_case)] // the library is named after the model identifier
#![deny(unsafe_code)] // the C boundary is fmu-framework's; export_fmu! allows what it generates

pub mod model;
pub mod variables;

// Co-Simulation and Model Exchange from the Ode face (4 states).
fmu_framework::export_fmu!(model::Plant, ode = 4);
