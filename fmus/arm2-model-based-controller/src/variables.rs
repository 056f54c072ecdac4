//! The variable table of `FlexibleJointArm2ModelBasedController`: that of
//! `FlexibleJointArm2Controller` without `feedforward`, with the same names and value references
//! (the rows of both are crates/control-laws', `control_laws::table!`).

use fmu_framework::Variable;

use crate::model::Arm2ModelBasedController;

/// Value references, in table order (Real and Integer value references are separate spaces).
pub mod vr {
    pub use control_laws::table::arm2_vr::{
        DDQ_REF1, DDQ_REF2, DQ1, DQ2, DQ_REF1, DQ_REF2, DTHETA1, DTHETA2, GAMMA0, GAMMA1, GAMMA2, G_HAT, I1_HAT,
        I2_HAT, J1_HAT, J2_HAT, K2, KP, KV, L1_HAT, L2_HAT, LC1_HAT, LC2_HAT, M1_HAT, M2_HAT, PHI, Q1, Q2, Q_REF1,
        Q_REF2, TAU_M1, TAU_M2,
    };
}

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Arm2ModelBasedController>; 32] = control_laws::table![
    @arm2_io(input, tau_m; "Reference acceleration of q1 (in the model-based term)", "Reference acceleration of q2 (in the model-based term)"),
    @arm2_gains(gains),
    @arm2_nominal(nominal),
];
