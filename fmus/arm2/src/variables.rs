//! The variable table of `FlexibleJointArm2`.

use fmu_framework::decl::{depends, derivative, input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::*;
use fmu_framework::Dependency::{Constant, Dependent, Fixed as FixedFactor};
use fmu_framework::{Range, Variability::Fixed, Variable};

use physics::arm2::ArmParams;

use crate::model::Arm2;

const HANGING: f64 = -std::f64::consts::FRAC_PI_2;

/// Value references, in table order (Real and Integer value references are separate spaces).
pub mod vr {
    pub const TAU_M1: u32 = 0;
    pub const TAU_M2: u32 = 1;
    pub const Q1: u32 = 2;
    pub const Q2: u32 = 3;
    pub const DQ1: u32 = 4;
    pub const DQ2: u32 = 5;
    pub const THETA1: u32 = 6;
    pub const THETA2: u32 = 7;
    pub const DTHETA1: u32 = 8;
    pub const DTHETA2: u32 = 9;
    pub const M1: u32 = 10;
    pub const M2: u32 = 11;
    pub const L1: u32 = 12;
    pub const L2: u32 = 13;
    pub const LC1: u32 = 14;
    pub const LC2: u32 = 15;
    pub const I1: u32 = 16;
    pub const I2: u32 = 17;
    pub const J1: u32 = 18;
    pub const J2: u32 = 19;
    pub const KJ1: u32 = 20;
    pub const KJ2: u32 = 21;
    pub const G: u32 = 22;
    pub const Q1_START: u32 = 23;
    pub const Q2_START: u32 = 24;
    pub const DQ1_START: u32 = 25;
    pub const DQ2_START: u32 = 26;
    pub const THETA1_START: u32 = 27;
    pub const THETA2_START: u32 = 28;
    pub const DTHETA1_START: u32 = 29;
    pub const DTHETA2_START: u32 = 30;
    pub const DER_Q1: u32 = 31;
    pub const DER_Q2: u32 = 32;
    pub const DER_DQ1: u32 = 33;
    pub const DER_DQ2: u32 = 34;
    pub const DER_THETA1: u32 = 35;
    pub const DER_THETA2: u32 = 36;
    pub const DER_DTHETA1: u32 = 37;
    pub const DER_DTHETA2: u32 = 38;
}

/// What the link accelerations q'' = M(q)⁻¹(...) depend on: every link state and both rotor
/// angles, all `dependent` (M⁻¹ varies with q2).
const LINK_ACCELERATION: [u32; 6] = [vr::Q1, vr::Q2, vr::DQ1, vr::DQ2, vr::THETA1, vr::THETA2];
const ALL_DEPENDENT: [fmu_framework::Dependency; 6] = [Dependent; 6];

/// The table. The states are the eight outputs; the `der(...)` rows at the end are their
/// derivatives, in state-vector order, with their exact ModelStructure dependencies
/// (ArmParams::jacobian): the rotor accelerations are linear with fixed factors K/J and 1/J.
#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Arm2>; 39] = [
    input(vr::TAU_M1, "tau_m1", &TORQUE, field!(tau_m[0]), "Motor torque of joint 1"),
    input(vr::TAU_M2, "tau_m2", &TORQUE, field!(tau_m[1]), "Motor torque of joint 2"),
    depends(output(vr::Q1, "q1", &ANGLE, field!(x[0]), &[], "Link 1 angle, from the horizontal"), &[vr::Q1], &[Constant]),
    depends(output(vr::Q2, "q2", &ANGLE, field!(x[1]), &[], "Link 2 angle, relative to link 1"), &[vr::Q2], &[Constant]),
    depends(output(vr::DQ1, "dq1", &ANGULAR_VELOCITY, field!(x[2]), &[], "Link 1 angular velocity"), &[vr::DQ1], &[Constant]),
    depends(output(vr::DQ2, "dq2", &ANGULAR_VELOCITY, field!(x[3]), &[], "Link 2 angular velocity (relative)"), &[vr::DQ2], &[Constant]),
    depends(output(vr::THETA1, "theta1", &ANGLE, field!(x[4]), &[], "Rotor 1 angle (link side of the gear)"), &[vr::THETA1], &[Constant]),
    depends(output(vr::THETA2, "theta2", &ANGLE, field!(x[5]), &[], "Rotor 2 angle (link side of the gear)"), &[vr::THETA2], &[Constant]),
    depends(output(vr::DTHETA1, "dtheta1", &ANGULAR_VELOCITY, field!(x[6]), &[], "Rotor 1 angular velocity"), &[vr::DTHETA1], &[Constant]),
    depends(output(vr::DTHETA2, "dtheta2", &ANGULAR_VELOCITY, field!(x[7]), &[], "Rotor 2 angular velocity"), &[vr::DTHETA2], &[Constant]),
    parameter(vr::M1, "m1", Fixed, Some(&MASS), ArmParams::DEFAULT.m[0], Range::POSITIVE, field!(p.m[0]), "Mass of link 1 (> 0)"),
    parameter(vr::M2, "m2", Fixed, Some(&MASS), ArmParams::DEFAULT.m[1], Range::POSITIVE, field!(p.m[1]), "Mass of link 2 (> 0)"),
    parameter(vr::L1, "l1", Fixed, Some(&LENGTH), ArmParams::DEFAULT.l[0], Range::POSITIVE, field!(p.l[0]), "Length of link 1 (> 0)"),
    parameter(vr::L2, "l2", Fixed, Some(&LENGTH), ArmParams::DEFAULT.l[1], Range::POSITIVE, field!(p.l[1]), "Length of link 2 (> 0); it does not enter the dynamics"),
    parameter(vr::LC1, "lc1", Fixed, Some(&LENGTH), ArmParams::DEFAULT.lc[0], Range::NON_NEGATIVE, field!(p.lc[0]), "Joint 1 to centre of mass of link 1"),
    parameter(vr::LC2, "lc2", Fixed, Some(&LENGTH), ArmParams::DEFAULT.lc[1], Range::NON_NEGATIVE, field!(p.lc[1]), "Joint 2 to centre of mass of link 2"),
    parameter(vr::I1, "I1", Fixed, Some(&INERTIA), ArmParams::DEFAULT.i[0], Range::NON_NEGATIVE, field!(p.i[0]), "Inertia of link 1 about its centre of mass (default m l^2/12)"),
    parameter(vr::I2, "I2", Fixed, Some(&INERTIA), ArmParams::DEFAULT.i[1], Range::NON_NEGATIVE, field!(p.i[1]), "Inertia of link 2 about its centre of mass (default m l^2/12)"),
    parameter(vr::J1, "J1", Fixed, Some(&INERTIA), ArmParams::DEFAULT.j[0], Range::POSITIVE, field!(p.j[0]), "Rotor inertia of joint 1, seen after the gear (> 0)"),
    parameter(vr::J2, "J2", Fixed, Some(&INERTIA), ArmParams::DEFAULT.j[1], Range::POSITIVE, field!(p.j[1]), "Rotor inertia of joint 2, seen after the gear (> 0)"),
    parameter(vr::KJ1, "Kj1", Fixed, Some(&ROTATIONAL_STIFFNESS), ArmParams::DEFAULT.k[0], Range::POSITIVE, field!(p.k[0]), "Stiffness of joint 1 (> 0)"),
    parameter(vr::KJ2, "Kj2", Fixed, Some(&ROTATIONAL_STIFFNESS), ArmParams::DEFAULT.k[1], Range::POSITIVE, field!(p.k[1]), "Stiffness of joint 2 (> 0)"),
    parameter(vr::G, "g", Fixed, Some(&ACCELERATION), ArmParams::DEFAULT.g, Range::ANY, field!(p.g), "Gravitational acceleration (acting along -y; q1 = -pi/2 hangs)"),
    parameter(vr::Q1_START, "q1_start", Fixed, Some(&ANGLE), HANGING, Range::ANY, field!(x_start[0]), "Initial q1 (default: hanging)"),
    parameter(vr::Q2_START, "q2_start", Fixed, Some(&ANGLE), 0.0, Range::ANY, field!(x_start[1]), "Initial q2"),
    parameter(vr::DQ1_START, "dq1_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[2]), "Initial q1'"),
    parameter(vr::DQ2_START, "dq2_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[3]), "Initial q2'"),
    parameter(vr::THETA1_START, "theta1_start", Fixed, Some(&ANGLE), HANGING, Range::ANY, field!(x_start[4]), "Initial theta1 (default: hanging, joint relaxed)"),
    parameter(vr::THETA2_START, "theta2_start", Fixed, Some(&ANGLE), 0.0, Range::ANY, field!(x_start[5]), "Initial theta2"),
    parameter(vr::DTHETA1_START, "dtheta1_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[6]), "Initial theta1'"),
    parameter(vr::DTHETA2_START, "dtheta2_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[7]), "Initial theta2'"),
    depends(derivative(vr::DER_Q1, "der(q1)", &ANGULAR_VELOCITY, vr::Q1, field!(dx[0]), "Time derivative of q1 (= dq1)"), &[vr::DQ1], &[Constant]),
    depends(derivative(vr::DER_Q2, "der(q2)", &ANGULAR_VELOCITY, vr::Q2, field!(dx[1]), "Time derivative of q2 (= dq2)"), &[vr::DQ2], &[Constant]),
    depends(derivative(vr::DER_DQ1, "der(dq1)", &ANGULAR_ACCELERATION, vr::DQ1, field!(dx[2]), "Link 1 angular acceleration"), &LINK_ACCELERATION, &ALL_DEPENDENT),
    depends(derivative(vr::DER_DQ2, "der(dq2)", &ANGULAR_ACCELERATION, vr::DQ2, field!(dx[3]), "Link 2 angular acceleration (relative)"), &LINK_ACCELERATION, &ALL_DEPENDENT),
    depends(derivative(vr::DER_THETA1, "der(theta1)", &ANGULAR_VELOCITY, vr::THETA1, field!(dx[4]), "Time derivative of theta1 (= dtheta1)"), &[vr::DTHETA1], &[Constant]),
    depends(derivative(vr::DER_THETA2, "der(theta2)", &ANGULAR_VELOCITY, vr::THETA2, field!(dx[5]), "Time derivative of theta2 (= dtheta2)"), &[vr::DTHETA2], &[Constant]),
    depends(derivative(vr::DER_DTHETA1, "der(dtheta1)", &ANGULAR_ACCELERATION, vr::DTHETA1, field!(dx[6]), "Rotor 1 angular acceleration (u1 + K1(q1 - theta1))/J1"), &[vr::TAU_M1, vr::Q1, vr::THETA1], &[FixedFactor; 3]),
    depends(derivative(vr::DER_DTHETA2, "der(dtheta2)", &ANGULAR_ACCELERATION, vr::DTHETA2, field!(dx[7]), "Rotor 2 angular acceleration (u2 + K2(q2 - theta2))/J2"), &[vr::TAU_M2, vr::Q2, vr::THETA2], &[FixedFactor; 3]),
];
