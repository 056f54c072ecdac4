//! The variable table of `FlexibleJointSlidingModeController` (docs/model.md §2.1). Value references and names are those
//! of `FlexibleJointController`, so a parameter set for this FMU also fits the combined one.

use control_laws::SlidingMode;
use fmu_framework::decl::{input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::{ANGLE, ANGULAR_VELOCITY, ROTATIONAL_DAMPING, ROTATIONAL_STIFFNESS, TORQUE};
use fmu_framework::{Range, Variability::*, Variable};

use crate::model::SlidingModeController;

/// Value references (those of the same variables in `FlexibleJointController`).
pub mod vr {
    pub const THETA_REF: u32 = 0;
    pub const OMEGA_REF: u32 = 1;
    pub const THETA_L: u32 = 2;
    pub const OMEGA_L: u32 = 3;
    pub const OMEGA_M: u32 = 4;
    pub const TAU_M: u32 = 5;
    pub const TAU_MAX: u32 = 6;
    pub const KP_S: u32 = 16;
    pub const KV_S: u32 = 17;
    pub const GAMMA0: u32 = 18;
    pub const GAMMA1: u32 = 19;
    pub const GAMMA2: u32 = 20;
    pub const PHI: u32 = 21;
    pub const K2: u32 = 22;
}

/// The inputs this law reads (the others are kept so that the controller FMUs are interchangeable).
const USED: [u32; 5] = [vr::THETA_REF, vr::OMEGA_REF, vr::THETA_L, vr::OMEGA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<SlidingModeController>; 14] = [
    input(vr::THETA_REF, "theta_ref", &ANGLE, field!(c.input.theta_ref), "Position reference r"),
    input(vr::OMEGA_REF, "omega_ref", &ANGULAR_VELOCITY, field!(c.input.omega_ref), "Reference velocity r'"),
    input(vr::THETA_L, "theta_l", &ANGLE, field!(c.input.theta_l), "Measured link angle"),
    input(vr::OMEGA_L, "omega_l", &ANGULAR_VELOCITY, field!(c.input.omega_l), "Measured link angular velocity"),
    input(vr::OMEGA_M, "omega_m", &ANGULAR_VELOCITY, field!(c.input.omega_m), "Measured motor angular velocity"),
    output(vr::TAU_M, "tau_m", &TORQUE, field!(c.tau_m), &USED, "Motor torque command, from the inputs at this communication point"),
    parameter(vr::TAU_MAX, "tau_max", Tunable, Some(&TORQUE), 0.0, Range::NON_NEGATIVE, field!(c.tau_max), "Symmetric torque limit |tau_m| <= tau_max; 0 means no limit"),
    parameter(vr::KP_S, "kp_s", Tunable, Some(&ROTATIONAL_STIFFNESS), SlidingMode::DEFAULT.kp, Range::ANY, field!(c.law.kp), "Sliding mode proportional gain k_p"),
    parameter(vr::KV_S, "kv_s", Tunable, Some(&ROTATIONAL_DAMPING), SlidingMode::DEFAULT.kv, Range::POSITIVE, field!(c.law.kv), "Sliding mode derivative gain k_v (> 0); the surface is s = (k_p/k_v) e + de/dt"),
    parameter(vr::GAMMA0, "gamma0", Tunable, Some(&TORQUE), SlidingMode::DEFAULT.gamma[0], Range::NON_NEGATIVE, field!(c.law.gamma[0]), "Sliding mode switching gain gamma0"),
    parameter(vr::GAMMA1, "gamma1", Tunable, None, SlidingMode::DEFAULT.gamma[1], Range::NON_NEGATIVE, field!(c.law.gamma[1]), "Sliding mode switching gain gamma1 on ||x||_1 (N.m per unit of |e| + |de/dt|)"),
    parameter(vr::GAMMA2, "gamma2", Tunable, None, SlidingMode::DEFAULT.gamma[2], Range::NON_NEGATIVE, field!(c.law.gamma[2]), "Sliding mode switching gain gamma2 on ||x||_1^2"),
    parameter(vr::PHI, "phi", Tunable, Some(&ANGULAR_VELOCITY), SlidingMode::DEFAULT.phi, Range::NON_NEGATIVE, field!(c.law.phi), "Boundary layer: sat(s/phi) replaces sgn(s); 0 is the pure switching law"),
    parameter(vr::K2, "K2", Tunable, Some(&ROTATIONAL_DAMPING), SlidingMode::DEFAULT.k2, Range::NON_NEGATIVE, field!(c.law.k2), "Fast-mode damping of the joint deflection rate, -K2 (omega_m - omega_l)"),
];
