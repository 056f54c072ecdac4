//! The variable table of `FlexibleJointPpiController` (docs/model.md §2.1). Value references and names are those
//! of `FlexibleJointController`, so a parameter set for this FMU also fits the combined one; the rows are
//! crates/control-laws' (`control_laws::table!`), which that FMU's table uses too.

use fmu_framework::Variable;

use crate::model::PpiController;

/// Value references (those of the same variables in `FlexibleJointController`).
pub mod vr {
    pub use control_laws::table::vr::{
        KPP, KVFF, KVI, KVP, OMEGA_L, OMEGA_M, OMEGA_REF, TAU_M, TAU_MAX, THETA_L, THETA_REF,
    };
}

/// The inputs this law reads (the others are kept so that the controller FMUs are interchangeable).
const USED: [u32; 4] = [vr::THETA_REF, vr::OMEGA_REF, vr::THETA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<PpiController>; 11] = control_laws::table![
    @inputs(c.input;
        "Reference velocity r' (velocity feedforward k_vff)",
        "Not used by this law: the inner loop closes on omega_m (kept so that the controller FMUs are interchangeable)"),
    @tau_m(c.tau_m; &USED),
    @tau_max(c.tau_max; "Symmetric torque limit |tau_m| <= tau_max, with anti-windup (conditional integration); 0 means no limit"),
    @ppi(c.law),
];
