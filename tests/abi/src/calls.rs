//! Tables of calls for the misuse tests: the eight value-array functions, and every function
//! that takes a component.

use std::ffi::c_void;

use fmu_framework::fmi2::ffi::*;

use crate::api::Api;

/// A value-array function called with an untyped value pointer.
pub type ArrayFn = unsafe fn(&Api, fmi2Component, *const u32, usize, *mut c_void) -> fmi2Status;

/// The eight get/set functions of FMI 2.0, by name.
pub const ARRAY_FUNCTIONS: [(&str, ArrayFn); 8] = [
    ("fmi2GetReal", |a, c, vr, n, v| unsafe { (a.fmi2GetReal)(c, vr, n, v.cast()) }),
    ("fmi2GetInteger", |a, c, vr, n, v| unsafe { (a.fmi2GetInteger)(c, vr, n, v.cast()) }),
    ("fmi2GetBoolean", |a, c, vr, n, v| unsafe { (a.fmi2GetBoolean)(c, vr, n, v.cast()) }),
    ("fmi2GetString", |a, c, vr, n, v| unsafe { (a.fmi2GetString)(c, vr, n, v.cast()) }),
    ("fmi2SetReal", |a, c, vr, n, v| unsafe { (a.fmi2SetReal)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetInteger", |a, c, vr, n, v| unsafe { (a.fmi2SetInteger)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetBoolean", |a, c, vr, n, v| unsafe { (a.fmi2SetBoolean)(c, vr, n, v.cast_const().cast()) }),
    ("fmi2SetString", |a, c, vr, n, v| unsafe { (a.fmi2SetString)(c, vr, n, v.cast_const().cast()) }),
];

/// Zeroed storage for a few values of any type (0.0, 0, fmi2False, NULL strings).
#[repr(C, align(8))]
pub struct Values(pub [u8; 64]);

// ---- calls with an arbitrary component ----------------------------------------------------

pub type ComponentCall = (&'static str, fn(&Api, fmi2Component) -> fmi2Status);

/// Every function that takes a component, with otherwise valid arguments.
pub fn component_calls() -> Vec<ComponentCall> {
    use std::ptr::{null, null_mut};
    const VR: [u32; 1] = [0];
    // SAFETY (all): the component is the one under test; every other pointer is valid.
    vec![
        ("fmi2SetDebugLogging", |a, c| unsafe { (a.fmi2SetDebugLogging)(c, fmi2True, 0, null()) }),
        ("fmi2SetupExperiment", |a, c| unsafe { (a.fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) }),
        ("fmi2EnterInitializationMode", |a, c| unsafe { (a.fmi2EnterInitializationMode)(c) }),
        ("fmi2ExitInitializationMode", |a, c| unsafe { (a.fmi2ExitInitializationMode)(c) }),
        ("fmi2Terminate", |a, c| unsafe { (a.fmi2Terminate)(c) }),
        ("fmi2Reset", |a, c| unsafe { (a.fmi2Reset)(c) }),
        ("fmi2GetReal", |a, c| unsafe { (a.fmi2GetReal)(c, VR.as_ptr(), 1, &mut 0.0) }),
        ("fmi2GetInteger", |a, c| unsafe { (a.fmi2GetInteger)(c, VR.as_ptr(), 1, &mut 0) }),
        ("fmi2GetBoolean", |a, c| unsafe { (a.fmi2GetBoolean)(c, VR.as_ptr(), 1, &mut 0) }),
        ("fmi2GetString", |a, c| unsafe { (a.fmi2GetString)(c, VR.as_ptr(), 1, &mut null()) }),
        ("fmi2SetReal", |a, c| unsafe { (a.fmi2SetReal)(c, VR.as_ptr(), 1, &0.0) }),
        ("fmi2SetInteger", |a, c| unsafe { (a.fmi2SetInteger)(c, VR.as_ptr(), 1, &0) }),
        ("fmi2SetBoolean", |a, c| unsafe { (a.fmi2SetBoolean)(c, VR.as_ptr(), 1, &0) }),
        ("fmi2SetString", |a, c| unsafe { (a.fmi2SetString)(c, VR.as_ptr(), 1, &c"x".as_ptr()) }),
        ("fmi2GetFMUstate", |a, c| unsafe { (a.fmi2GetFMUstate)(c, &mut null_mut()) }),
        ("fmi2SetFMUstate", |a, c| unsafe { (a.fmi2SetFMUstate)(c, null_mut()) }),
        ("fmi2FreeFMUstate", |a, c| unsafe { (a.fmi2FreeFMUstate)(c, &mut null_mut()) }),
        ("fmi2SerializedFMUstateSize", |a, c| unsafe { (a.fmi2SerializedFMUstateSize)(c, null_mut(), &mut 0) }),
        ("fmi2SerializeFMUstate", |a, c| unsafe { (a.fmi2SerializeFMUstate)(c, null_mut(), [0; 8].as_mut_ptr(), 8) }),
        ("fmi2DeSerializeFMUstate", |a, c| unsafe {
            (a.fmi2DeSerializeFMUstate)(c, [0; 8].as_ptr(), 8, &mut null_mut())
        }),
        ("fmi2GetDirectionalDerivative", |a, c| unsafe {
            (a.fmi2GetDirectionalDerivative)(c, VR.as_ptr(), 1, VR.as_ptr(), 1, &1.0, &mut 0.0)
        }),
        ("fmi2SetRealInputDerivatives", |a, c| unsafe { (a.fmi2SetRealInputDerivatives)(c, VR.as_ptr(), 1, &1, &0.0) }),
        ("fmi2GetRealOutputDerivatives", |a, c| unsafe {
            (a.fmi2GetRealOutputDerivatives)(c, VR.as_ptr(), 1, &1, &mut 0.0)
        }),
        ("fmi2DoStep", |a, c| unsafe { (a.fmi2DoStep)(c, 0.0, 1e-3, fmi2True) }),
        ("fmi2CancelStep", |a, c| unsafe { (a.fmi2CancelStep)(c) }),
        ("fmi2GetStatus", |a, c| unsafe { (a.fmi2GetStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ("fmi2GetRealStatus", |a, c| unsafe { (a.fmi2GetRealStatus)(c, fmi2LastSuccessfulTime, &mut 0.0) }),
        ("fmi2GetIntegerStatus", |a, c| unsafe { (a.fmi2GetIntegerStatus)(c, fmi2DoStepStatus, &mut 0) }),
        ("fmi2GetBooleanStatus", |a, c| unsafe { (a.fmi2GetBooleanStatus)(c, fmi2Terminated, &mut 0) }),
        ("fmi2GetStringStatus", |a, c| unsafe { (a.fmi2GetStringStatus)(c, fmi2DoStepStatus, &mut null()) }),
    ]
}
