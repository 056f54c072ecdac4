//! The variable table of `FlexibleJointController` (docs/model.md §2). The rows of the inputs, the output and
//! each law's parameters are crates/control-laws' (`control_laws::table!`), shared with the per-law FMUs.

use fmu_framework::decl::enumeration;
use fmu_framework::field;
use fmu_framework::{Variability::*, Variable};

use crate::laws::VelocityFeedback;
use crate::model::{Controller, ControllerMode};

/// Value references, in table order (Real and Integer value references are separate spaces).
pub use control_laws::table::vr;

/// Value references of the inputs, for the output's dependencies.
const INPUTS: [u32; 5] = [vr::THETA_REF, vr::OMEGA_REF, vr::THETA_L, vr::OMEGA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Controller>; 25] = control_laws::table![
    @inputs(input; "Reference velocity r' (P-PI feedforward, sliding mode)", "Measured link angular velocity"),
    @tau_m(tau_m; &INPUTS),
    enumeration(vr::MODE, "mode", Fixed, &ControllerMode::TYPE, ControllerMode::NonlinearDamping.value(), field!(mode), "Control law"),
    @tau_max(tau_max; "Symmetric torque limit |tau_m| <= tau_max, with anti-windup (conditional integration); 0 means no limit"),
    @ndc(ndc),
    @ppi(ppi),
    enumeration(vr::VELOCITY_FEEDBACK, "velocity_feedback", Fixed, &VelocityFeedback::TYPE, VelocityFeedback::Motor.value(), field!(velocity_feedback), "Velocity of the P-PI inner loop"),
    @smc(smc),
];
