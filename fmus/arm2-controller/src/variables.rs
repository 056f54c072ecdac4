//! The variable table of `FlexibleJointArm2Controller` (its rows but `feedforward` are crates/control-laws',
//! `control_laws::table!`, shared with `FlexibleJointArm2ModelBasedController`).

use fmu_framework::decl::enumeration;
use fmu_framework::field;
use fmu_framework::{Variability::*, Variable};

use crate::model::{Arm2Controller, Feedforward};

/// Value references, in table order (Real and Integer value references are separate spaces).
pub use control_laws::table::arm2_vr as vr;

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Arm2Controller>; 33] = control_laws::table![
    @arm2_io(input, tau_m; "Reference acceleration of q1 (model-based term only)", "Reference acceleration of q2 (model-based term only)"),
    @arm2_gains(gains),
    enumeration(vr::FEEDFORWARD, "feedforward", Fixed, &Feedforward::TYPE, Feedforward::None.value(), field!(feedforward), "Model-based term of eq. 22"),
    @arm2_nominal(nominal),
];
