//! The variable table of `FlexibleJointPlant` (docs/model.md §1): the single source of the model
//! description and of get/set.

use fmu_framework::decl::{depends, derivative, enumeration, input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::*;
use fmu_framework::Dependency::{Constant, Dependent, Fixed as FixedFactor, Tunable as TunableFactor};
use fmu_framework::{Range, Variability::*, Variable};

use crate::model::{Params, Plant, Stepping};

/// Value references, in table order (Real and Integer value references are separate spaces).
pub mod vr {
    pub const TAU_M: u32 = 0;
    pub const TAU_L: u32 = 1;
    pub const THETA_L: u32 = 2;
    pub const OMEGA_L: u32 = 3;
    pub const THETA_M: u32 = 4;
    pub const OMEGA_M: u32 = 5;
    pub const TAU_S: u32 = 6;
    pub const J_M: u32 = 7;
    pub const J_L: u32 = 8;
    pub const K: u32 = 9;
    pub const C: u32 = 10;
    pub const M_LINK: u32 = 11;
    pub const D_LINK: u32 = 12;
    pub const G: u32 = 13;
    pub const THETA_L_START: u32 = 14;
    pub const OMEGA_L_START: u32 = 15;
    pub const THETA_M_START: u32 = 16;
    pub const OMEGA_M_START: u32 = 17;
    pub const DER_THETA_L: u32 = 18;
    pub const DER_OMEGA_L: u32 = 19;
    pub const DER_THETA_M: u32 = 20;
    pub const DER_OMEGA_M: u32 = 21;
    pub const STEPPING: u32 = 22;
}

/// The table. The states are the outputs θ_l, ω_l, θ_m, ω_m; the four `der(...)` rows at the
/// end are their derivatives (Model Exchange's state vector, in this order). ModelStructure
/// gives each derivative and output its exact dependencies on states and inputs, with the
/// kind of the partial derivative (Plant::jacobian): K/J terms are `fixed`, C/J terms
/// `tunable` (C can change in Event Mode), and ∂ω_l'/∂θ_l is `dependent` (gravity, cos θ_l).
#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Plant>; 23] = [
    input(vr::TAU_M, "tau_m", &TORQUE, field!(tau_m), "Motor torque"),
    input(vr::TAU_L, "tau_l", &TORQUE, field!(tau_l), "External load torque on the link (opposes positive link motion)"),
    depends(output(vr::THETA_L, "theta_l", &ANGLE, field!(x[0]), &[], "Link angle"), &[vr::THETA_L], &[Constant]),
    depends(output(vr::OMEGA_L, "omega_l", &ANGULAR_VELOCITY, field!(x[1]), &[], "Link angular velocity"), &[vr::OMEGA_L], &[Constant]),
    depends(output(vr::THETA_M, "theta_m", &ANGLE, field!(x[2]), &[], "Motor angle"), &[vr::THETA_M], &[Constant]),
    depends(output(vr::OMEGA_M, "omega_m", &ANGULAR_VELOCITY, field!(x[3]), &[], "Motor angular velocity"), &[vr::OMEGA_M], &[Constant]),
    depends(output(vr::TAU_S, "tau_s", &TORQUE, field!(tau_s), &[], "Shaft torque K(theta_m - theta_l) + C(omega_m - omega_l)"), &[vr::THETA_L, vr::OMEGA_L, vr::THETA_M, vr::OMEGA_M], &[FixedFactor, TunableFactor, FixedFactor, TunableFactor]),
    parameter(vr::J_M, "J_m", Fixed, Some(&INERTIA), Params::TABLE_1.j_m, Range::POSITIVE, field!(p.j_m), "Motor-side inertia (> 0)"),
    parameter(vr::J_L, "J_l", Fixed, Some(&INERTIA), Params::TABLE_1.j_l, Range::POSITIVE, field!(p.j_l), "Link-side inertia (> 0)"),
    parameter(vr::K, "K", Fixed, Some(&ROTATIONAL_STIFFNESS), Params::TABLE_1.k, Range::POSITIVE, field!(p.k), "Shaft stiffness (> 0)"),
    parameter(vr::C, "C", Tunable, Some(&ROTATIONAL_DAMPING), Params::TABLE_1.c, Range::NON_NEGATIVE, field!(p.c), "Shaft damping"),
    parameter(vr::M_LINK, "m_link", Tunable, Some(&MASS), Params::TABLE_1.m_link, Range::NON_NEGATIVE, field!(p.m_link), "Link mass for the gravity torque m g (d/2) sin(theta_l); 0 is a horizontal arm"),
    parameter(vr::D_LINK, "d_link", Fixed, Some(&LENGTH), Params::TABLE_1.d_link, Range::NON_NEGATIVE, field!(p.d_link), "Link length (centre of mass at d/2)"),
    parameter(vr::G, "g", Fixed, Some(&ACCELERATION), Params::TABLE_1.g, Range::ANY, field!(p.g), "Gravitational acceleration"),
    parameter(vr::THETA_L_START, "theta_l_start", Fixed, Some(&ANGLE), 0.0, Range::ANY, field!(x_start[0]), "Initial link angle"),
    parameter(vr::OMEGA_L_START, "omega_l_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[1]), "Initial link angular velocity"),
    parameter(vr::THETA_M_START, "theta_m_start", Fixed, Some(&ANGLE), 0.0, Range::ANY, field!(x_start[2]), "Initial motor angle"),
    parameter(vr::OMEGA_M_START, "omega_m_start", Fixed, Some(&ANGULAR_VELOCITY), 0.0, Range::ANY, field!(x_start[3]), "Initial motor angular velocity"),
    depends(derivative(vr::DER_THETA_L, "der(theta_l)", &ANGULAR_VELOCITY, vr::THETA_L, field!(dx[0]), "Time derivative of theta_l (= omega_l)"), &[vr::OMEGA_L], &[Constant]),
    depends(derivative(vr::DER_OMEGA_L, "der(omega_l)", &ANGULAR_ACCELERATION, vr::OMEGA_L, field!(dx[1]), "Time derivative of omega_l: link acceleration"), &[vr::THETA_L, vr::OMEGA_L, vr::THETA_M, vr::OMEGA_M, vr::TAU_L],
            &[Dependent, TunableFactor, FixedFactor, TunableFactor, FixedFactor],),
    depends(derivative(vr::DER_THETA_M, "der(theta_m)", &ANGULAR_VELOCITY, vr::THETA_M, field!(dx[2]), "Time derivative of theta_m (= omega_m)"), &[vr::OMEGA_M], &[Constant]),
    depends(derivative(vr::DER_OMEGA_M, "der(omega_m)", &ANGULAR_ACCELERATION, vr::OMEGA_M, field!(dx[3]), "Time derivative of omega_m: motor acceleration"), &[vr::THETA_L, vr::OMEGA_L, vr::THETA_M, vr::OMEGA_M, vr::TAU_M],
            &[FixedFactor, TunableFactor, FixedFactor, TunableFactor, FixedFactor],),
    enumeration(vr::STEPPING, "stepping", Fixed, &Stepping::TYPE, Stepping::ExactWhenLinear.value(), field!(stepping), "How Co-Simulation steps the plant: exactly while it is linear, or DOP853 always"),
];
