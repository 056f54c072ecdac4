//! The variable table of `FlexibleJointPpiController` (docs/model.md §2.1). Value references and names are those
//! of `FlexibleJointController`, so a parameter set for this FMU also fits the combined one.

use control_laws::CascadePpi;
use fmu_framework::decl::{input, output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::{ANGLE, ANGULAR_VELOCITY, ROTATIONAL_DAMPING, ROTATIONAL_STIFFNESS, TORQUE};
use fmu_framework::units;
use fmu_framework::variables::Quantity;
use fmu_framework::{Range, Variability::*, Variable};

use crate::model::PpiController;

static POSITION_LOOP_GAIN: Quantity = Quantity { name: "PositionLoopGain", unit: &units::PER_S, display_unit: None };

/// Value references (those of the same variables in `FlexibleJointController`).
pub mod vr {
    pub const THETA_REF: u32 = 0;
    pub const OMEGA_REF: u32 = 1;
    pub const THETA_L: u32 = 2;
    pub const OMEGA_L: u32 = 3;
    pub const OMEGA_M: u32 = 4;
    pub const TAU_M: u32 = 5;
    pub const TAU_MAX: u32 = 6;
    pub const KPP: u32 = 12;
    pub const KVP: u32 = 13;
    pub const KVI: u32 = 14;
    pub const KVFF: u32 = 15;
}

/// The inputs this law reads (the others are kept so that the controller FMUs are interchangeable).
const USED: [u32; 4] = [vr::THETA_REF, vr::OMEGA_REF, vr::THETA_L, vr::OMEGA_M];

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<PpiController>; 11] = [
    input(vr::THETA_REF, "theta_ref", &ANGLE, field!(c.input.theta_ref), "Position reference r"),
    input(vr::OMEGA_REF, "omega_ref", &ANGULAR_VELOCITY, field!(c.input.omega_ref), "Reference velocity r' (velocity feedforward k_vff)"),
    input(vr::THETA_L, "theta_l", &ANGLE, field!(c.input.theta_l), "Measured link angle"),
    input(vr::OMEGA_L, "omega_l", &ANGULAR_VELOCITY, field!(c.input.omega_l), "Not used by this law: the inner loop closes on omega_m (kept so that the controller FMUs are interchangeable)"),
    input(vr::OMEGA_M, "omega_m", &ANGULAR_VELOCITY, field!(c.input.omega_m), "Measured motor angular velocity"),
    output(vr::TAU_M, "tau_m", &TORQUE, field!(c.tau_m), &USED, "Motor torque command, from the inputs at this communication point"),
    parameter(vr::TAU_MAX, "tau_max", Tunable, Some(&TORQUE), 0.0, Range::NON_NEGATIVE, field!(c.tau_max), "Symmetric torque limit |tau_m| <= tau_max, with anti-windup (conditional integration); 0 means no limit"),
    parameter(vr::KPP, "kpp", Tunable, Some(&POSITION_LOOP_GAIN), CascadePpi::TABLE_2.kpp, Range::ANY, field!(c.law.kpp), "P-PI position-loop gain k_pp"),
    parameter(vr::KVP, "kvp", Tunable, Some(&ROTATIONAL_DAMPING), CascadePpi::TABLE_2.kvp, Range::ANY, field!(c.law.kvp), "P-PI velocity-loop proportional gain k_vp"),
    parameter(vr::KVI, "kvi", Tunable, Some(&ROTATIONAL_STIFFNESS), CascadePpi::TABLE_2.kvi, Range::ANY, field!(c.law.kvi), "P-PI velocity-loop integral gain k_vi"),
    parameter(vr::KVFF, "kvff", Tunable, None, CascadePpi::TABLE_2.kvff, Range::ANY, field!(c.law.kvff), "P-PI velocity feedforward gain k_vff on omega_ref"),
];
