//! The FMI 3.0 misuse matrix: every FMI 3.0 function that takes an instance, called with valid
//! arguments in every state an instance of each FMU can reach, in each interface it offers
//! (Co-Simulation; Model Exchange for the plants), through the header-typed bindings.
//!
//! Expected: fmi3OK where the standard allows the call (the table below, written from FMI
//! 3.0.2 sections 2.3, 3.2 and 4.2 independently of the framework's own table, so the two check
//! each other) and the FMU provides it; otherwise fmi3Error, a logged message that starts with
//! the function's name, and the instance unchanged but for its state, which becomes Error.

mod common;

use abi_tests::fmi3::{sys, Fmu3, Instance, ERROR, OK};
use common::{Fmu, MODELS};

/// The states, with the codes the FMU state format stores.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Instantiated = 0,
    InitializationMode = 1,
    StepMode = 2,
    Terminated = 3,
    Error = 4,
    EventMode = 5,
    ContinuousTimeMode = 6,
}

use State::*;

const CS_STATES: [State; 5] = [Instantiated, InitializationMode, StepMode, Terminated, Error];
const ME_STATES: [State; 6] = [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error];

/// Every FMI 3.0 function that takes an instance (fmi3Functions.h), but fmi3FreeInstance,
/// which is legal everywhere and checked at the end of each row.
const FUNCTIONS: &[&str] = &[
    "fmi3SetDebugLogging",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Where the standard allows `function` for an instance of this interface (`me`), for an FMU
/// without structural parameters, clocks or event mode in Co-Simulation (eventModeUsed =
/// false), and with the configuration and intermediate-update states unreachable.
fn standard_allows(function: &str, me: bool, state: State) -> bool {
    let readable: &[State] = if me {
        &[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]
    } else {
        &[InitializationMode, StepMode, Terminated, Error]
    };
    let allowed: &[State] = match function {
        "fmi3SetDebugLogging" | "fmi3Reset" => {
            &[Instantiated, InitializationMode, StepMode, EventMode, ContinuousTimeMode, Terminated, Error]
        }
        "fmi3GetFMUState"
        | "fmi3SetFMUState"
        | "fmi3FreeFMUState"
        | "fmi3SerializedFMUStateSize"
        | "fmi3SerializeFMUState"
        | "fmi3DeserializeFMUState"
        | "fmi3GetNumberOfVariableDependencies"
        | "fmi3GetVariableDependencies" => {
            &[Instantiated, InitializationMode, StepMode, EventMode, ContinuousTimeMode, Terminated, Error]
        }
        "fmi3EnterInitializationMode" | "fmi3EnterConfigurationMode" => &[Instantiated],
        "fmi3ExitInitializationMode" => &[InitializationMode],
        "fmi3ExitConfigurationMode" => &[],
        "fmi3Terminate" if me => &[EventMode, ContinuousTimeMode],
        "fmi3Terminate" => &[StepMode],
        "fmi3EnterEventMode" if me => &[ContinuousTimeMode],
        "fmi3EnterEventMode" => &[],
        f if f.starts_with("fmi3Get")
            && !f.contains("Continuous")
            && !f.contains("Event")
            && !f.contains("Nominals")
            && !f.contains("Output")
            && !f.contains("Number")
            && !f.contains("FMUState")
            && !f.contains("Derivative") =>
        {
            readable
        }
        "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => readable,
        // Continuous-time mode takes only continuous inputs (Float64 here; Float32 alike).
        "fmi3SetFloat64" | "fmi3SetFloat32" if me => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode],
        f if f.starts_with("fmi3Set") && !f.contains("Continuous") && f != "fmi3SetTime" && f != "fmi3SetFMUState" => {
            if me {
                &[Instantiated, InitializationMode, EventMode]
            } else {
                &[Instantiated, InitializationMode, StepMode]
            }
        }
        "fmi3EvaluateDiscreteStates" => &[],
        "fmi3UpdateDiscreteStates" if me => &[EventMode],
        "fmi3EnterContinuousTimeMode" if me => &[EventMode],
        "fmi3CompletedIntegratorStep" | "fmi3SetContinuousStates" if me => &[ContinuousTimeMode],
        "fmi3SetTime" if me => &[EventMode, ContinuousTimeMode],
        "fmi3GetContinuousStateDerivatives" if me => &[EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi3GetEventIndicators" | "fmi3GetContinuousStates" if me => readable,
        "fmi3GetNominalsOfContinuousStates" if me => &[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error],
        "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" if me => ME_STATES.as_slice(),
        "fmi3EnterStepMode" if !me => &[EventMode],
        "fmi3GetOutputDerivatives" if !me => &[StepMode, Terminated, Error],
        "fmi3DoStep" if !me => &[StepMode],
        _ => &[],
    };
    allowed.contains(&state)
}

/// Whether this FMU provides the function at all (a capability it does not declare is refused).
fn provided(function: &str, fmu: &Fmu3) -> bool {
    match function {
        "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => fmu.model_exchange,
        "fmi3EnterConfigurationMode" | "fmi3GetOutputDerivatives" => false,
        _ => true,
    }
}

/// Calls `function` on `i` with valid arguments.
fn call(i: &Instance<'_>, function: &str) -> sys::fmi3Status {
    let (lib, c, fmu) = (&i.fmu.lib, i.c, i.fmu);
    let outputs: Vec<u32> = fmu.with("output", "Float64").iter().map(|v| v.vr).collect();
    let inputs: Vec<u32> = fmu.with("input", "Float64").iter().map(|v| v.vr).collect();
    let enums: Vec<u32> = fmu.variables.iter().filter(|v| v.kind == "Enumeration").map(|v| v.vr).collect();
    let (mut b, mut f, mut n) = (false, 0.0f64, 0usize);
    let mut values = vec![0.0f64; outputs.len()];
    let mut ints = vec![0i64; enums.len()];
    let mut x = vec![0.0f64; fmu.nx];
    let null = std::ptr::null_mut::<std::ffi::c_void>();
    let output = fmu.variables.iter().find(|v| v.causality == "output").expect("an output");
    let nd = output.dependencies.len();
    let (mut e1, mut deps, mut e2, mut kinds) = (vec![0usize; nd], vec![0u32; nd], vec![0usize; nd], vec![0u32; nd]);
    // SAFETY: header-typed calls on a live instance; every array has the length passed with it.
    unsafe {
        match function {
            "fmi3SetDebugLogging" => lib.fmi3SetDebugLogging(c, false, 0, std::ptr::null()),
            "fmi3EnterInitializationMode" => i.enter_initialization_mode(),
            "fmi3ExitInitializationMode" => lib.fmi3ExitInitializationMode(c),
            "fmi3EnterEventMode" => lib.fmi3EnterEventMode(c),
            "fmi3Terminate" => lib.fmi3Terminate(c),
            "fmi3Reset" => lib.fmi3Reset(c),
            "fmi3GetFloat64" => {
                lib.fmi3GetFloat64(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr(), outputs.len())
            }
            "fmi3SetFloat64" => {
                let zeros = vec![0.0; inputs.len()];
                lib.fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), zeros.as_ptr(), inputs.len())
            }
            "fmi3GetInt64" => lib.fmi3GetInt64(c, enums.as_ptr(), enums.len(), ints.as_mut_ptr(), enums.len()),
            // Only the state is checked: the enumerations are fixed parameters (misuse.rs-style
            // variable rules are tested in fmi3_misuse.rs).
            "fmi3SetInt64" => lib.fmi3SetInt64(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3GetFloat32" => lib.fmi3GetFloat32(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetInt8" => lib.fmi3GetInt8(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetUInt8" => lib.fmi3GetUInt8(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetInt16" => lib.fmi3GetInt16(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetUInt16" => lib.fmi3GetUInt16(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetInt32" => lib.fmi3GetInt32(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetUInt32" => lib.fmi3GetUInt32(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetUInt64" => lib.fmi3GetUInt64(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetBoolean" => lib.fmi3GetBoolean(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetString" => lib.fmi3GetString(c, std::ptr::null(), 0, null.cast(), 0),
            "fmi3GetBinary" => lib.fmi3GetBinary(c, std::ptr::null(), 0, null.cast(), null.cast(), 0),
            "fmi3GetClock" => lib.fmi3GetClock(c, std::ptr::null(), 0, null.cast()),
            "fmi3SetFloat32" => lib.fmi3SetFloat32(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetInt8" => lib.fmi3SetInt8(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetUInt8" => lib.fmi3SetUInt8(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetInt16" => lib.fmi3SetInt16(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetUInt16" => lib.fmi3SetUInt16(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetInt32" => lib.fmi3SetInt32(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetUInt32" => lib.fmi3SetUInt32(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetUInt64" => lib.fmi3SetUInt64(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetBoolean" => lib.fmi3SetBoolean(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetString" => lib.fmi3SetString(c, std::ptr::null(), 0, std::ptr::null(), 0),
            "fmi3SetBinary" => lib.fmi3SetBinary(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null(), 0),
            "fmi3SetClock" => lib.fmi3SetClock(c, std::ptr::null(), 0, std::ptr::null()),
            "fmi3GetNumberOfVariableDependencies" => lib.fmi3GetNumberOfVariableDependencies(c, output.vr, &mut n),
            "fmi3GetVariableDependencies" => lib.fmi3GetVariableDependencies(
                c,
                output.vr,
                e1.as_mut_ptr(),
                deps.as_mut_ptr(),
                e2.as_mut_ptr(),
                kinds.as_mut_ptr(),
                nd,
            ),
            "fmi3GetFMUState"
            | "fmi3SetFMUState"
            | "fmi3FreeFMUState"
            | "fmi3SerializedFMUStateSize"
            | "fmi3SerializeFMUState"
            | "fmi3DeserializeFMUState" => fmu_state(i, function),
            "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                let (known, seed) = (inputs.first().copied().unwrap_or(0), [1.0]);
                let mut out = [0.0];
                let (unknown, n_known) = (outputs[0], usize::from(!inputs.is_empty()));
                if function == "fmi3GetDirectionalDerivative" {
                    lib.fmi3GetDirectionalDerivative(
                        c,
                        &unknown,
                        1,
                        &known,
                        n_known,
                        seed.as_ptr(),
                        n_known,
                        out.as_mut_ptr(),
                        1,
                    )
                } else {
                    lib.fmi3GetAdjointDerivative(
                        c,
                        &unknown,
                        1,
                        &known,
                        n_known,
                        seed.as_ptr(),
                        1,
                        out.as_mut_ptr(),
                        n_known,
                    )
                }
            }
            "fmi3EnterConfigurationMode" => lib.fmi3EnterConfigurationMode(c),
            "fmi3ExitConfigurationMode" => lib.fmi3ExitConfigurationMode(c),
            "fmi3GetIntervalDecimal" => lib.fmi3GetIntervalDecimal(c, std::ptr::null(), 0, null.cast(), null.cast()),
            "fmi3GetIntervalFraction" => {
                lib.fmi3GetIntervalFraction(c, std::ptr::null(), 0, null.cast(), null.cast(), null.cast())
            }
            "fmi3GetShiftDecimal" => lib.fmi3GetShiftDecimal(c, std::ptr::null(), 0, null.cast()),
            "fmi3GetShiftFraction" => lib.fmi3GetShiftFraction(c, std::ptr::null(), 0, null.cast(), null.cast()),
            "fmi3SetIntervalDecimal" => lib.fmi3SetIntervalDecimal(c, std::ptr::null(), 0, std::ptr::null()),
            "fmi3SetIntervalFraction" => {
                lib.fmi3SetIntervalFraction(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null())
            }
            "fmi3SetShiftDecimal" => lib.fmi3SetShiftDecimal(c, std::ptr::null(), 0, std::ptr::null()),
            "fmi3SetShiftFraction" => {
                lib.fmi3SetShiftFraction(c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null())
            }
            "fmi3EvaluateDiscreteStates" => lib.fmi3EvaluateDiscreteStates(c),
            "fmi3UpdateDiscreteStates" => {
                let (mut b2, mut b3, mut b4, mut b5) = (false, false, false, false);
                lib.fmi3UpdateDiscreteStates(c, &mut b, &mut b2, &mut b3, &mut b4, &mut b5, &mut f)
            }
            "fmi3EnterContinuousTimeMode" => lib.fmi3EnterContinuousTimeMode(c),
            "fmi3CompletedIntegratorStep" => {
                let mut b2 = false;
                lib.fmi3CompletedIntegratorStep(c, true, &mut b, &mut b2)
            }
            "fmi3SetTime" => lib.fmi3SetTime(c, 0.0),
            "fmi3SetContinuousStates" => lib.fmi3SetContinuousStates(c, x.as_ptr(), x.len()),
            "fmi3GetContinuousStateDerivatives" => lib.fmi3GetContinuousStateDerivatives(c, x.as_mut_ptr(), x.len()),
            "fmi3GetEventIndicators" => lib.fmi3GetEventIndicators(c, null.cast(), 0),
            "fmi3GetContinuousStates" => lib.fmi3GetContinuousStates(c, x.as_mut_ptr(), x.len()),
            "fmi3GetNominalsOfContinuousStates" => lib.fmi3GetNominalsOfContinuousStates(c, x.as_mut_ptr(), x.len()),
            "fmi3GetNumberOfEventIndicators" => lib.fmi3GetNumberOfEventIndicators(c, &mut n),
            "fmi3GetNumberOfContinuousStates" => lib.fmi3GetNumberOfContinuousStates(c, &mut n),
            "fmi3EnterStepMode" => lib.fmi3EnterStepMode(c),
            "fmi3GetOutputDerivatives" => {
                let order = [1];
                lib.fmi3GetOutputDerivatives(c, outputs.as_ptr(), 1, order.as_ptr(), values.as_mut_ptr(), 1)
            }
            "fmi3DoStep" => {
                let (mut b2, mut b3) = (false, false);
                lib.fmi3DoStep(c, 0.0, 1e-3, false, &mut b, &mut b2, &mut b3, &mut f)
            }
            "fmi3ActivateModelPartition" => lib.fmi3ActivateModelPartition(c, 0, 0.0),
            other => panic!("no call for {other}"),
        }
    }
}

/// The FMU state functions, each with a state made by this instance where it needs one (made
/// with fmi3GetFMUState, itself legal in every state).
fn fmu_state(i: &Instance<'_>, function: &str) -> sys::fmi3Status {
    let (lib, c) = (&i.fmu.lib, i.c);
    let mut state: sys::fmi3FMUState = std::ptr::null_mut();
    // SAFETY: header-typed calls on a live instance with valid pointers and lengths.
    unsafe {
        if function == "fmi3GetFMUState" {
            let status = lib.fmi3GetFMUState(c, &mut state);
            lib.fmi3FreeFMUState(c, &mut state);
            return status;
        }
        assert_eq!(lib.fmi3GetFMUState(c, &mut state), OK);
        let mut size = 0;
        let status = match function {
            "fmi3SetFMUState" => lib.fmi3SetFMUState(c, state),
            "fmi3FreeFMUState" => lib.fmi3FreeFMUState(c, &mut state),
            "fmi3SerializedFMUStateSize" => lib.fmi3SerializedFMUStateSize(c, state, &mut size),
            _ => {
                assert_eq!(lib.fmi3SerializedFMUStateSize(c, state, &mut size), OK);
                let mut bytes = vec![0u8; size];
                let status = lib.fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size);
                if function == "fmi3SerializeFMUState" {
                    status
                } else {
                    let mut copy: sys::fmi3FMUState = std::ptr::null_mut();
                    let status = lib.fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut copy);
                    lib.fmi3FreeFMUState(c, &mut copy);
                    status
                }
            }
        };
        lib.fmi3FreeFMUState(c, &mut state);
        status
    }
}

/// A fresh instance of the interface, brought to `state`.
fn reach<'a>(fmu: &'a Fmu3, me: bool, state: State) -> Instance<'a> {
    let i = if me { Instance::model_exchange(fmu) } else { Instance::co_simulation(fmu) };
    let lib = &fmu.lib;
    // SAFETY: header-typed calls on a live instance.
    unsafe {
        match state {
            Instantiated => {}
            Error => {
                // A step before initialization: refused, and the instance is in Error.
                let (mut b, mut f) = (false, 0.0);
                let status = if me {
                    lib.fmi3SetTime(i.c, 0.0)
                } else {
                    lib.fmi3DoStep(i.c, 0.0, 1e-3, false, &mut b, &mut b, &mut b, &mut f)
                };
                assert_eq!(status, ERROR);
            }
            _ => {
                assert_eq!(i.enter_initialization_mode(), OK);
                if state != InitializationMode {
                    assert_eq!(lib.fmi3ExitInitializationMode(i.c), OK, "{:?}", i.log.texts());
                }
                if state == ContinuousTimeMode {
                    assert_eq!(lib.fmi3EnterContinuousTimeMode(i.c), OK);
                }
                if state == Terminated {
                    assert_eq!(lib.fmi3Terminate(i.c), OK);
                }
            }
        }
    }
    assert_eq!(i.phase_code(), state as u8, "{} reached {state:?}", fmu.model);
    i.log.clear();
    i
}

/// The blob without its phase byte: what a refused call must leave as it was.
fn without_phase(i: &Instance<'_>) -> Vec<u8> {
    let mut blob = i.blob();
    let at = i.phase_offset();
    blob.remove(at);
    // The CRC covers the phase: drop it too.
    blob.truncate(blob.len() - 4);
    blob
}

fn check_interface(fmu: &Fmu3, me: bool) -> usize {
    let states: &[State] = if me { &ME_STATES } else { &CS_STATES };
    let mut cells = 0;
    let mut failures = Vec::new();
    for &state in states {
        for &function in FUNCTIONS {
            let mut i = reach(fmu, me, state);
            let before = without_phase(&i);
            i.log.clear();
            let status = call(&i, function);
            let expected = standard_allows(function, me, state) && provided(function, fmu);
            let messages = i.log.texts();
            let cell = format!("{} {} {state:?} {function}", fmu.model, if me { "ME" } else { "CS" });
            if expected {
                if status != OK {
                    failures.push(format!("{cell}: expected fmi3OK, got {status}: {messages:?}"));
                }
            } else {
                if status != ERROR {
                    failures.push(format!("{cell}: expected fmi3Error, got {status}"));
                }
                if !messages.iter().any(|m| m.starts_with(&format!("{function}: "))) {
                    failures.push(format!("{cell}: no message naming the function: {messages:?}"));
                }
                if i.phase_code() != Error as u8 {
                    failures.push(format!("{cell}: refused, but the instance is not in Error"));
                }
                if without_phase(&i) != before {
                    failures.push(format!("{cell}: refused, but the instance changed"));
                }
            }
            // fmi3FreeInstance is legal in every state, after any call.
            i.free();
            cells += 1;
        }
    }
    assert!(failures.is_empty(), "{} of {cells} cells differ:\n{}", failures.len(), failures.join("\n"));
    cells
}

fn open(model: &str) -> Fmu3 {
    Fmu3::open(model, &Fmu::load(model).path)
}

#[test]
fn every_fmi3_function_in_every_co_simulation_state() {
    let cells: usize = MODELS.iter().map(|m| check_interface(&open(m), false)).sum();
    assert_eq!(cells, MODELS.len() * CS_STATES.len() * FUNCTIONS.len());
}

#[test]
fn every_fmi3_function_in_every_model_exchange_state_of_the_plants() {
    let plants: Vec<Fmu3> = MODELS.iter().map(|m| open(m)).filter(|f| f.model_exchange).collect();
    assert_eq!(plants.len(), 2, "the two plants offer Model Exchange");
    let cells: usize = plants.iter().map(|f| check_interface(f, true)).sum();
    assert_eq!(cells, plants.len() * ME_STATES.len() * FUNCTIONS.len());
}
