//! The variable table of `FlexibleJointNdcController` (docs/model.md §2.1). Value references and names are those
//! of `FlexibleJointController`, so a parameter set for this FMU also fits the combined one.

use control_laws::NonlinearDamping;
use fmu_framework::decl::{input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::{ANGLE, ANGULAR_VELOCITY, ROTATIONAL_DAMPING, ROTATIONAL_STIFFNESS, TORQUE};
use fmu_framework::units;
use fmu_framework::variables::Quantity;
use fmu_framework::{Range, Variability::*, Variable};

use crate::model::NdcController;

static INTEGRAL_GAIN: Quantity = Quantity { name: "IntegralGain", unit: &units::NM_PER_RAD_S, display_unit: None };
static ERROR_SHAPE: Quantity = Quantity { name: "InverseSquaredAngle", unit: &units::PER_RAD2, display_unit: None };

/// Value references (those of the same variables in `FlexibleJointController`).
pub mod vr {
    pub const THETA_REF: u32 = 0;
    pub const OMEGA_REF: u32 = 1;
    pub const THETA_L: u32 = 2;
    pub const OMEGA_L: u32 = 3;
    pub const OMEGA_M: u32 = 4;
    pub const TAU_M: u32 = 5;
    pub const TAU_MAX: u32 = 6;
    pub const KP: u32 = 7;
    pub const KI: u32 = 8;
    pub const KD: u32 = 9;
    pub const KN: u32 = 10;
    pub const BETA: u32 = 11;
}

/// The inputs this law reads (the others are kept so that the controller FMUs are interchangeable).
const USED: [u32; 3] = [vr::THETA_REF, vr::THETA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<NdcController>; 12] = [
    input(vr::THETA_REF, "theta_ref", &ANGLE, field!(c.input.theta_ref), "Position reference r"),
    input(vr::OMEGA_REF, "omega_ref", &ANGULAR_VELOCITY, field!(c.input.omega_ref), "Not used by this law (kept so that the controller FMUs are interchangeable)"),
    input(vr::THETA_L, "theta_l", &ANGLE, field!(c.input.theta_l), "Measured link angle"),
    input(vr::OMEGA_L, "omega_l", &ANGULAR_VELOCITY, field!(c.input.omega_l), "Not used by this law (kept so that the controller FMUs are interchangeable)"),
    input(vr::OMEGA_M, "omega_m", &ANGULAR_VELOCITY, field!(c.input.omega_m), "Measured motor angular velocity"),
    output(vr::TAU_M, "tau_m", &TORQUE, field!(c.tau_m), &USED, "Motor torque command, from the inputs at this communication point"),
    parameter(vr::TAU_MAX, "tau_max", Tunable, Some(&TORQUE), 0.0, Range::NON_NEGATIVE, field!(c.tau_max), "Symmetric torque limit |tau_m| <= tau_max, with anti-windup (conditional integration); 0 means no limit"),
    parameter(vr::KP, "Kp", Tunable, Some(&ROTATIONAL_STIFFNESS), NonlinearDamping::TABLE_2.kp, Range::ANY, field!(c.law.kp), "NDC proportional gain K_p"),
    parameter(vr::KI, "Ki", Tunable, Some(&INTEGRAL_GAIN), NonlinearDamping::TABLE_2.ki, Range::ANY, field!(c.law.ki), "NDC integral gain K_i"),
    parameter(vr::KD, "Kd", Tunable, Some(&ROTATIONAL_DAMPING), NonlinearDamping::TABLE_2.kd, Range::ANY, field!(c.law.kd), "NDC linear motor-velocity damping K_d"),
    parameter(vr::KN, "Kn", Tunable, Some(&ROTATIONAL_DAMPING), NonlinearDamping::TABLE_2.kn, Range::ANY, field!(c.law.kn), "NDC nonlinear damping gain K_n, scaled by Gamma(e) = 1 + tanh(-beta e^2)"),
    parameter(vr::BETA, "beta", Tunable, Some(&ERROR_SHAPE), NonlinearDamping::TABLE_2.beta, Range::ANY, field!(c.law.beta), "NDC shape beta of Gamma(e); beta < 0 raises the damping with |e|"),
];
