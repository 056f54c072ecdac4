//! The variable table of `FlexibleJointController` (docs/model.md §2).

use fmu_framework::decl::{enumeration, input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::{ANGLE, ANGULAR_VELOCITY, ROTATIONAL_DAMPING, ROTATIONAL_STIFFNESS, TORQUE};
use fmu_framework::variables::Quantity;
use fmu_framework::{units, Range, Variability::*, Variable};

use crate::laws::{CascadePpi, NonlinearDamping, SlidingMode, VelocityFeedback};
use crate::model::{Controller, ControllerMode};

static INTEGRAL_GAIN: Quantity = Quantity { name: "IntegralGain", unit: &units::NM_PER_RAD_S, display_unit: None };
static POSITION_LOOP_GAIN: Quantity = Quantity { name: "PositionLoopGain", unit: &units::PER_S, display_unit: None };
static ERROR_SHAPE: Quantity = Quantity { name: "InverseSquaredAngle", unit: &units::PER_RAD2, display_unit: None };

/// Value references, in table order (Real and Integer value references are separate spaces).
pub mod vr {
    pub const THETA_REF: u32 = 0;
    pub const OMEGA_REF: u32 = 1;
    pub const THETA_L: u32 = 2;
    pub const OMEGA_L: u32 = 3;
    pub const OMEGA_M: u32 = 4;
    pub const TAU_M: u32 = 5;
    pub const MODE: u32 = 23;
    pub const TAU_MAX: u32 = 6;
    pub const KP: u32 = 7;
    pub const KI: u32 = 8;
    pub const KD: u32 = 9;
    pub const KN: u32 = 10;
    pub const BETA: u32 = 11;
    pub const KPP: u32 = 12;
    pub const KVP: u32 = 13;
    pub const KVI: u32 = 14;
    pub const KVFF: u32 = 15;
    pub const VELOCITY_FEEDBACK: u32 = 24;
    pub const KP_S: u32 = 16;
    pub const KV_S: u32 = 17;
    pub const GAMMA0: u32 = 18;
    pub const GAMMA1: u32 = 19;
    pub const GAMMA2: u32 = 20;
    pub const PHI: u32 = 21;
    pub const K2: u32 = 22;
}

/// Value references of the inputs, for the output's dependencies.
const INPUTS: [u32; 5] = [vr::THETA_REF, vr::OMEGA_REF, vr::THETA_L, vr::OMEGA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Controller>; 25] = [
    input(vr::THETA_REF, "theta_ref", &ANGLE, field!(input.theta_ref), "Position reference r"),
    input(vr::OMEGA_REF, "omega_ref", &ANGULAR_VELOCITY, field!(input.omega_ref), "Reference velocity r' (P-PI feedforward, sliding mode)"),
    input(vr::THETA_L, "theta_l", &ANGLE, field!(input.theta_l), "Measured link angle"),
    input(vr::OMEGA_L, "omega_l", &ANGULAR_VELOCITY, field!(input.omega_l), "Measured link angular velocity"),
    input(vr::OMEGA_M, "omega_m", &ANGULAR_VELOCITY, field!(input.omega_m), "Measured motor angular velocity"),
    output(vr::TAU_M, "tau_m", &TORQUE, field!(tau_m), &INPUTS, "Motor torque command, from the inputs at this communication point"),
    enumeration(vr::MODE, "mode", Fixed, &ControllerMode::TYPE, ControllerMode::NonlinearDamping.value(), field!(mode), "Control law"),
    parameter(vr::TAU_MAX, "tau_max", Tunable, Some(&TORQUE), 0.0, Range::NON_NEGATIVE, field!(tau_max), "Symmetric torque limit |tau_m| <= tau_max, with anti-windup (conditional integration); 0 means no limit"),
    parameter(vr::KP, "Kp", Tunable, Some(&ROTATIONAL_STIFFNESS), NonlinearDamping::TABLE_2.kp, Range::ANY, field!(ndc.kp), "NDC proportional gain K_p"),
    parameter(vr::KI, "Ki", Tunable, Some(&INTEGRAL_GAIN), NonlinearDamping::TABLE_2.ki, Range::ANY, field!(ndc.ki), "NDC integral gain K_i"),
    parameter(vr::KD, "Kd", Tunable, Some(&ROTATIONAL_DAMPING), NonlinearDamping::TABLE_2.kd, Range::ANY, field!(ndc.kd), "NDC linear motor-velocity damping K_d"),
    parameter(vr::KN, "Kn", Tunable, Some(&ROTATIONAL_DAMPING), NonlinearDamping::TABLE_2.kn, Range::ANY, field!(ndc.kn), "NDC nonlinear damping gain K_n, scaled by Gamma(e) = 1 + tanh(-beta e^2)"),
    parameter(vr::BETA, "beta", Tunable, Some(&ERROR_SHAPE), NonlinearDamping::TABLE_2.beta, Range::ANY, field!(ndc.beta), "NDC shape beta of Gamma(e); beta < 0 raises the damping with |e|"),
    parameter(vr::KPP, "kpp", Tunable, Some(&POSITION_LOOP_GAIN), CascadePpi::TABLE_2.kpp, Range::ANY, field!(ppi.kpp), "P-PI position-loop gain k_pp"),
    parameter(vr::KVP, "kvp", Tunable, Some(&ROTATIONAL_DAMPING), CascadePpi::TABLE_2.kvp, Range::ANY, field!(ppi.kvp), "P-PI velocity-loop proportional gain k_vp"),
    parameter(vr::KVI, "kvi", Tunable, Some(&ROTATIONAL_STIFFNESS), CascadePpi::TABLE_2.kvi, Range::ANY, field!(ppi.kvi), "P-PI velocity-loop integral gain k_vi"),
    parameter(vr::KVFF, "kvff", Tunable, None, CascadePpi::TABLE_2.kvff, Range::ANY, field!(ppi.kvff), "P-PI velocity feedforward gain k_vff on omega_ref"),
    enumeration(vr::VELOCITY_FEEDBACK, "velocity_feedback", Fixed, &VelocityFeedback::TYPE, VelocityFeedback::Motor.value(), field!(velocity_feedback), "Velocity of the P-PI inner loop"),
    parameter(vr::KP_S, "kp_s", Tunable, Some(&ROTATIONAL_STIFFNESS), SlidingMode::DEFAULT.kp, Range::ANY, field!(smc.kp), "Sliding mode proportional gain k_p"),
    parameter(vr::KV_S, "kv_s", Tunable, Some(&ROTATIONAL_DAMPING), SlidingMode::DEFAULT.kv, Range::POSITIVE, field!(smc.kv), "Sliding mode derivative gain k_v (> 0); the surface is s = (k_p/k_v) e + de/dt"),
    parameter(vr::GAMMA0, "gamma0", Tunable, Some(&TORQUE), SlidingMode::DEFAULT.gamma[0], Range::NON_NEGATIVE, field!(smc.gamma[0]), "Sliding mode switching gain gamma0"),
    parameter(vr::GAMMA1, "gamma1", Tunable, None, SlidingMode::DEFAULT.gamma[1], Range::NON_NEGATIVE, field!(smc.gamma[1]), "Sliding mode switching gain gamma1 on ||x||_1 (N.m per unit of |e| + |de/dt|)"),
    parameter(vr::GAMMA2, "gamma2", Tunable, None, SlidingMode::DEFAULT.gamma[2], Range::NON_NEGATIVE, field!(smc.gamma[2]), "Sliding mode switching gain gamma2 on ||x||_1^2"),
    parameter(vr::PHI, "phi", Tunable, Some(&ANGULAR_VELOCITY), SlidingMode::DEFAULT.phi, Range::NON_NEGATIVE, field!(smc.phi), "Boundary layer: sat(s/phi) replaces sgn(s); 0 is the pure switching law"),
    parameter(vr::K2, "K2", Tunable, Some(&ROTATIONAL_DAMPING), SlidingMode::DEFAULT.k2, Range::NON_NEGATIVE, field!(smc.k2), "Fast-mode damping of the joint deflection rate, -K2 (omega_m - omega_l)"),
];
