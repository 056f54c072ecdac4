//! The variable table of `FlexibleJointArm2ModelBasedController`: that of
//! `FlexibleJointArm2Controller` without `feedforward`, with the same names and value references.

use fmu_framework::decl::{input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::*;
use fmu_framework::{Range, Variability::*, Variable};

use physics::arm2::ArmParams;

use control_laws::arm2::Gains;

use crate::model::Arm2ModelBasedController;

/// Value references, in table order (Real and Integer value references are separate spaces).
pub mod vr {
    pub const Q_REF1: u32 = 0;
    pub const Q_REF2: u32 = 1;
    pub const DQ_REF1: u32 = 2;
    pub const DQ_REF2: u32 = 3;
    pub const DDQ_REF1: u32 = 4;
    pub const DDQ_REF2: u32 = 5;
    pub const Q1: u32 = 6;
    pub const Q2: u32 = 7;
    pub const DQ1: u32 = 8;
    pub const DQ2: u32 = 9;
    pub const DTHETA1: u32 = 10;
    pub const DTHETA2: u32 = 11;
    pub const TAU_M1: u32 = 12;
    pub const TAU_M2: u32 = 13;
    pub const KP: u32 = 14;
    pub const KV: u32 = 15;
    pub const GAMMA0: u32 = 16;
    pub const GAMMA1: u32 = 17;
    pub const GAMMA2: u32 = 18;
    pub const PHI: u32 = 19;
    pub const K2: u32 = 20;
    pub const M1_HAT: u32 = 22;
    pub const M2_HAT: u32 = 23;
    pub const L1_HAT: u32 = 24;
    pub const LC1_HAT: u32 = 25;
    pub const LC2_HAT: u32 = 26;
    pub const I1_HAT: u32 = 27;
    pub const I2_HAT: u32 = 28;
    pub const J1_HAT: u32 = 29;
    pub const J2_HAT: u32 = 30;
    pub const G_HAT: u32 = 31;
    pub const L2_HAT: u32 = 32;
}

const INPUTS: [u32; 12] = [
    vr::Q_REF1,
    vr::Q_REF2,
    vr::DQ_REF1,
    vr::DQ_REF2,
    vr::DDQ_REF1,
    vr::DDQ_REF2,
    vr::Q1,
    vr::Q2,
    vr::DQ1,
    vr::DQ2,
    vr::DTHETA1,
    vr::DTHETA2,
];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Arm2ModelBasedController>; 32] = [
    input(vr::Q_REF1, "q_ref1", &ANGLE, field!(input.q_ref[0]), "Reference of q1"),
    input(vr::Q_REF2, "q_ref2", &ANGLE, field!(input.q_ref[1]), "Reference of q2"),
    input(vr::DQ_REF1, "dq_ref1", &ANGULAR_VELOCITY, field!(input.dq_ref[0]), "Reference velocity of q1"),
    input(vr::DQ_REF2, "dq_ref2", &ANGULAR_VELOCITY, field!(input.dq_ref[1]), "Reference velocity of q2"),
    input(vr::DDQ_REF1, "ddq_ref1", &ANGULAR_ACCELERATION, field!(input.ddq_ref[0]), "Reference acceleration of q1 (in the model-based term)"),
    input(vr::DDQ_REF2, "ddq_ref2", &ANGULAR_ACCELERATION, field!(input.ddq_ref[1]), "Reference acceleration of q2 (in the model-based term)"),
    input(vr::Q1, "q1", &ANGLE, field!(input.q[0]), "Measured link 1 angle"),
    input(vr::Q2, "q2", &ANGLE, field!(input.q[1]), "Measured link 2 angle"),
    input(vr::DQ1, "dq1", &ANGULAR_VELOCITY, field!(input.dq[0]), "Measured link 1 velocity"),
    input(vr::DQ2, "dq2", &ANGULAR_VELOCITY, field!(input.dq[1]), "Measured link 2 velocity"),
    input(vr::DTHETA1, "dtheta1", &ANGULAR_VELOCITY, field!(input.dtheta[0]), "Measured rotor 1 velocity"),
    input(vr::DTHETA2, "dtheta2", &ANGULAR_VELOCITY, field!(input.dtheta[1]), "Measured rotor 2 velocity"),
    output(vr::TAU_M1, "tau_m1", &TORQUE, field!(tau_m[0]), &INPUTS, "Motor torque command of joint 1"),
    output(vr::TAU_M2, "tau_m2", &TORQUE, field!(tau_m[1]), &INPUTS, "Motor torque command of joint 2"),
    parameter(vr::KP, "kp", Tunable, Some(&ROTATIONAL_STIFFNESS), Gains::DEFAULT.kp, Range::ANY, field!(gains.kp), "Proportional gain k_p (both joints)"),
    parameter(vr::KV, "kv", Tunable, Some(&ROTATIONAL_DAMPING), Gains::DEFAULT.kv, Range::POSITIVE, field!(gains.kv), "Derivative gain k_v (> 0); s = (k_p/k_v) e + e'"),
    parameter(vr::GAMMA0, "gamma0", Tunable, Some(&TORQUE), Gains::DEFAULT.gamma[0], Range::NON_NEGATIVE, field!(gains.gamma[0]), "Switching gain gamma0"),
    parameter(vr::GAMMA1, "gamma1", Tunable, None, Gains::DEFAULT.gamma[1], Range::NON_NEGATIVE, field!(gains.gamma[1]), "Switching gain gamma1 on ||x||_1"),
    parameter(vr::GAMMA2, "gamma2", Tunable, None, Gains::DEFAULT.gamma[2], Range::NON_NEGATIVE, field!(gains.gamma[2]), "Switching gain gamma2 on ||x||_1^2"),
    parameter(vr::PHI, "phi", Tunable, Some(&ANGULAR_VELOCITY), Gains::DEFAULT.phi, Range::NON_NEGATIVE, field!(gains.phi), "Boundary layer of sat(s/phi); 0 is the pure switching law sgn(s)"),
    parameter(vr::K2, "K2", Tunable, Some(&ROTATIONAL_DAMPING), Gains::DEFAULT.k2, Range::NON_NEGATIVE, field!(gains.k2), "Fast-mode damping -K2 (theta' - q') (both joints)"),
    parameter(vr::M1_HAT, "m1_hat", Tunable, Some(&MASS), ArmParams::DEFAULT.m[0], Range::NON_NEGATIVE, field!(nominal.m[0]), "Nominal mass of link 1"),
    parameter(vr::M2_HAT, "m2_hat", Tunable, Some(&MASS), ArmParams::DEFAULT.m[1], Range::NON_NEGATIVE, field!(nominal.m[1]), "Nominal mass of link 2"),
    parameter(vr::L1_HAT, "l1_hat", Tunable, Some(&LENGTH), ArmParams::DEFAULT.l[0], Range::NON_NEGATIVE, field!(nominal.l[0]), "Nominal length of link 1"),
    parameter(vr::LC1_HAT, "lc1_hat", Tunable, Some(&LENGTH), ArmParams::DEFAULT.lc[0], Range::NON_NEGATIVE, field!(nominal.lc[0]), "Nominal centre of mass of link 1"),
    parameter(vr::LC2_HAT, "lc2_hat", Tunable, Some(&LENGTH), ArmParams::DEFAULT.lc[1], Range::NON_NEGATIVE, field!(nominal.lc[1]), "Nominal centre of mass of link 2"),
    parameter(vr::I1_HAT, "I1_hat", Tunable, Some(&INERTIA), ArmParams::DEFAULT.i[0], Range::NON_NEGATIVE, field!(nominal.i[0]), "Nominal inertia of link 1 about its centre of mass"),
    parameter(vr::I2_HAT, "I2_hat", Tunable, Some(&INERTIA), ArmParams::DEFAULT.i[1], Range::NON_NEGATIVE, field!(nominal.i[1]), "Nominal inertia of link 2 about its centre of mass"),
    parameter(vr::J1_HAT, "J1_hat", Tunable, Some(&INERTIA), ArmParams::DEFAULT.j[0], Range::NON_NEGATIVE, field!(nominal.j[0]), "Nominal rotor inertia of joint 1"),
    parameter(vr::J2_HAT, "J2_hat", Tunable, Some(&INERTIA), ArmParams::DEFAULT.j[1], Range::NON_NEGATIVE, field!(nominal.j[1]), "Nominal rotor inertia of joint 2"),
    parameter(vr::G_HAT, "g_hat", Tunable, Some(&ACCELERATION), ArmParams::DEFAULT.g, Range::ANY, field!(nominal.g), "Nominal gravitational acceleration"),
    parameter(vr::L2_HAT, "l2_hat", Tunable, Some(&LENGTH), ArmParams::DEFAULT.l[1], Range::NON_NEGATIVE, field!(nominal.l[1]), "Nominal length of link 2 (does not enter the law)"),
];
