//! The variable table of `FlexibleJointReference` (docs/ssp.md).

use fmu_framework::decl::{output, parameter};
use fmu_framework::field;
use fmu_framework::quantities::{ANGLE, ANGULAR_ACCELERATION, ANGULAR_VELOCITY, TIME};
use fmu_framework::variables::{Quantity, Unit};
use fmu_framework::{Range, Variability::*, Variable};

use crate::model::Reference;

static HZ: Unit = Unit { name: "Hz", kg: 0, m: 0, s: -1, rad: 0, display: &[] };
static FREQUENCY: Quantity = Quantity { name: "Frequency", unit: &HZ, display_unit: None };

/// Value references, in table order.
pub mod vr {
    pub const THETA_REF: u32 = 0;
    pub const OMEGA_REF: u32 = 1;
    pub const ALPHA_REF: u32 = 2;
    pub const OFFSET: u32 = 3;
    pub const STEP: u32 = 4;
    pub const SINE: u32 = 5;
    pub const COSINE: u32 = 6;
    pub const FREQUENCY: u32 = 7;
    pub const T_START: u32 = 8;
}

#[rustfmt::skip] // a table: one variable per row
pub static VARIABLES: [Variable<Reference>; 9] = [
    output(vr::THETA_REF, "theta_ref", &ANGLE, field!(theta_ref), &[], "Reference position at the FMU's current time"),
    output(vr::OMEGA_REF, "omega_ref", &ANGULAR_VELOCITY, field!(omega_ref), &[], "Reference velocity, the exact derivative of theta_ref (0 for the step)"),
    output(vr::ALPHA_REF, "alpha_ref", &ANGULAR_ACCELERATION, field!(alpha_ref), &[], "Reference acceleration, the exact derivative of omega_ref"),
    parameter(vr::OFFSET, "offset", Tunable, Some(&ANGLE), 0.0, Range::ANY, field!(profile.offset), "Value of theta_ref before t_start, to which the profiles add"),
    parameter(vr::STEP, "step_amplitude", Tunable, Some(&ANGLE), 1.0, Range::ANY, field!(profile.step), "Step of this height at t_start"),
    parameter(vr::SINE, "sine_amplitude", Tunable, Some(&ANGLE), 0.0, Range::ANY, field!(profile.sine), "Amplitude A of A sin(2 pi f (t - t_start))"),
    parameter(vr::COSINE, "cosine_amplitude", Tunable, Some(&ANGLE), 0.0, Range::ANY, field!(profile.cosine), "Amplitude A of the smooth rise A (1 - cos(2 pi f (t - t_start)))"),
    parameter(vr::FREQUENCY, "frequency", Tunable, Some(&FREQUENCY), 1.0, Range::NON_NEGATIVE, field!(profile.frequency), "Frequency f of the sine and the (1 - cos) profiles"),
    parameter(vr::T_START, "t_start", Tunable, Some(&TIME), 0.0, Range::ANY, field!(profile.start_time), "Time t_start at which the profiles start (on at t = t_start)"),
];
