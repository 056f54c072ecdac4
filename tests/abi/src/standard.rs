//! The standard's state tables (Co-Simulation and Model Exchange), transcribed from FMI 2.0.4
//! independently of the framework's `state_machine`, so that the two check each other; and
//! the fields of a serialized FMU state the tests read.

pub use fmu_framework::state_machine::Phase;

use crate::description::ScalarVariable;

/// Whether FMI 2.0.4, section 4.2.4 (the table of the Co-Simulation state machine) allows
/// `function` in `phase`, for the states an instance of ours can reach (stepInProgress,
/// stepFailed and stepCanceled are unreachable: doStep is synchronous and never answers
/// fmi2Discard or fmi2Pending). Written from the standard, independently of the framework's
/// own table (`fmu_framework::state_machine`), so that the two check each other.
/// Functions without an instance are allowed everywhere.
pub fn standard_allows(function: &str, phase: Phase) -> bool {
    use Phase::*;
    let allowed: &[Phase] = match function {
        "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" => &Phase::ALL,
        "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => &Phase::ALL,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" => &[StepComplete],
        // Footnote 7 of the table: in the error state values are "usable for debugging only".
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" | "fmi2GetDirectionalDerivative" => {
            &[InitializationMode, StepComplete, Terminated, Error]
        }
        "fmi2GetRealOutputDerivatives" => &[StepComplete, Terminated, Error],
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" | "fmi2SetRealInputDerivatives" => {
            &[Instantiated, InitializationMode, StepComplete]
        }
        "fmi2DoStep" => &[StepComplete],
        "fmi2CancelStep" => &[], // stepInProgress only
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => &[StepComplete, Terminated],
        other => panic!("{other} is not an FMI 2.0 Co-Simulation function"),
    };
    allowed.contains(&phase)
}

/// Whether the standard allows setting `v` in `phase` (footnotes 1, 3 and 6 of the table:
/// before initialization ends any parameter or input; afterwards inputs and tunable parameters).
pub fn standard_may_set(v: &ScalarVariable, phase: Phase) -> bool {
    let settable = match phase {
        Phase::Instantiated | Phase::InitializationMode => matches!(v.causality.as_str(), "input" | "parameter"),
        Phase::StepComplete => v.causality == "input" || (v.causality == "parameter" && v.variability == "tunable"),
        _ => false,
    };
    settable && standard_allows(if v.is_real() { "fmi2SetReal" } else { "fmi2SetInteger" }, phase)
}

/// The phase recorded in a serialized FMU state (format of `fmu_framework::state_blob`:
/// magic 8, version 2, GUID length 2, GUID, then the phase code), if the blob is long enough.
pub fn blob_phase(blob: &[u8]) -> Option<Phase> {
    let at = 12 + u16::from_le_bytes([*blob.get(10)?, *blob.get(11)?]) as usize;
    Phase::from_code(*blob.get(at)?)
}

/// The number of internal values (integrator memory, controller states that are not
/// variables) in a serialized FMU state: after the variable records (vr 4, kind 1, value 8 for
/// a Real or 4 for an Integer), if the blob is long enough.
pub fn blob_internal_values(blob: &[u8]) -> Option<usize> {
    let word = |at: usize| Some(u32::from_le_bytes(blob.get(at..at + 4)?.try_into().ok()?) as usize);
    // Phase code and three flags, time, start time, tolerance, interface.
    let mut at = 12 + u16::from_le_bytes([*blob.get(10)?, *blob.get(11)?]) as usize + 4 + 24 + 1;
    let variables = word(at)?;
    at += 4;
    for _ in 0..variables {
        at += 4 + 1 + if *blob.get(at + 4)? == 0 { 8 } else { 4 };
    }
    word(at)
}

/// The time recorded in a serialized FMU state (4 bytes after the phase code).
pub fn blob_time(blob: &[u8]) -> Option<f64> {
    let at = 12 + u16::from_le_bytes([*blob.get(10)?, *blob.get(11)?]) as usize + 4;
    Some(f64::from_le_bytes(blob.get(at..at + 8)?.try_into().ok()?))
}

/// Whether FMI 2.0.4, section 3.2.3 (the table "calling sequence of Model Exchange C
/// functions") allows `function` in `phase`. Written from the standard's table, independently
/// of the framework's (`fmu_framework::state_machine`), so that the two check each other:
///
/// | function | allowed in |
/// |---|---|
/// | fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate | everywhere (no instance) |
/// | fmi2SetDebugLogging, fmi2FreeInstance, fmi2Reset, the six FMU-state functions | every state |
/// | fmi2SetupExperiment, fmi2EnterInitializationMode | instantiated |
/// | fmi2ExitInitializationMode | initialization mode |
/// | fmi2Terminate, fmi2EnterEventMode, fmi2SetTime | event mode, continuous-time mode |
/// | fmi2NewDiscreteStates, fmi2EnterContinuousTimeMode | event mode |
/// | fmi2CompletedIntegratorStep, fmi2SetContinuousStates | continuous-time mode |
/// | fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative, fmi2GetEventIndicators, fmi2GetContinuousStates | initialization, event, continuous-time mode, terminated, error (footnote 7: values for debugging only) |
/// | fmi2GetDerivatives | event, continuous-time mode, terminated, error |
/// | fmi2GetNominalsOfContinuousStates | instantiated, event, continuous-time mode, terminated, error |
/// | fmi2SetReal | instantiated (1), initialization (2), event (3), continuous-time mode (4) |
/// | fmi2SetInteger, fmi2SetBoolean, fmi2SetString | instantiated (1), initialization (2), event mode (3) |
/// | the Co-Simulation functions (fmi2DoStep, fmi2CancelStep, fmi2Get*Status, fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives) | nowhere: not part of Model Exchange |
///
/// The footnotes (1)–(4) on which variables may be set are [`standard_may_set_me`].
pub fn standard_allows_me(function: &str, phase: Phase) -> bool {
    use Phase::*;
    const EVERY: [Phase; 6] = Phase::MODEL_EXCHANGE;
    const READABLE: [Phase; 5] = [InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error];
    let allowed: &[Phase] = match function {
        "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" => &EVERY,
        "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => &EVERY,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" | "fmi2EnterEventMode" | "fmi2SetTime" => &[EventMode, ContinuousTimeMode],
        "fmi2NewDiscreteStates" | "fmi2EnterContinuousTimeMode" => &[EventMode],
        "fmi2CompletedIntegratorStep" | "fmi2SetContinuousStates" => &[ContinuousTimeMode],
        "fmi2GetReal"
        | "fmi2GetInteger"
        | "fmi2GetBoolean"
        | "fmi2GetString"
        | "fmi2GetDirectionalDerivative"
        | "fmi2GetEventIndicators"
        | "fmi2GetContinuousStates" => &READABLE,
        "fmi2GetDerivatives" => &[EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi2GetNominalsOfContinuousStates" => &[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi2SetReal" => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode],
        "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => &[Instantiated, InitializationMode, EventMode],
        "fmi2DoStep"
        | "fmi2CancelStep"
        | "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives" => &[],
        other => panic!("{other} is not an FMI 2.0 function"),
    };
    allowed.contains(&phase)
}

/// Whether the ME table's footnotes allow setting `v` in `phase` (FMI 2.0.4 §3.2.3):
/// (1) instantiated: variability ≠ constant with initial = exact or approx (our parameters;
/// an input has no `initial`); (2) initialization mode: initial = exact, or causality = input;
/// (3) event mode: causality = input, or a tunable parameter; (4) continuous-time mode:
/// causality = input and variability = continuous.
pub fn standard_may_set_me(v: &ScalarVariable, phase: Phase) -> bool {
    let (input, parameter) = (v.causality == "input", v.causality == "parameter");
    let settable = match phase {
        Phase::Instantiated => parameter,
        Phase::InitializationMode => parameter || input,
        Phase::EventMode => input || (parameter && v.variability == "tunable"),
        Phase::ContinuousTimeMode => input && v.variability == "continuous",
        _ => false,
    };
    settable && standard_allows_me(if v.is_real() { "fmi2SetReal" } else { "fmi2SetInteger" }, phase)
}
