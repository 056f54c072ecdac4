//! The FMI 2.0 C layer: one generic function per exported FMI 2.0 function (the exports
//! [`export_fmu!`](crate::export_fmu) makes forward here). Each converts the C arguments
//! (checked with the [`boundary`] helpers) and calls the safe [`Instance`] method through
//! [`boundary::with`], which owns the registry lookup, the state-machine check ([`Call`]), the
//! panic guard and the error message.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

use super::ffi::*;
use super::logging::Fmi2Sink;
use super::state_machine::{Call, Interface};
use crate::boundary::{self, check_array, named, read, slice, slice_mut, string, write, Edition, Instantiation};
use crate::instance::{CallResult, Instance};
use crate::logging::{Category, Num, Sink};
use crate::model::Model;
use crate::ode::Ode;
use crate::variables::Scalar;

/// The FMI 2.0 edition of the boundary.
pub struct Fmi2;

impl Edition for Fmi2 {
    type Call = Call;
    type Status = fmi2Status;
    const OK: fmi2Status = fmi2OK;
    const ERROR: fmi2Status = fmi2Error;
}

/// # Safety
/// As [`boundary::with_status`].
unsafe fn with_status<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: forwarded precondition.
    unsafe { boundary::with_status::<M, Fmi2>(c, call, name, f) }
}

/// # Safety
/// As [`boundary::with`].
unsafe fn with<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &str,
    f: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    // SAFETY: forwarded precondition.
    unsafe { boundary::with::<M, Fmi2>(c, call, name, f) }
}

// ---- functions without an instance ------------------------------------------------------

pub fn types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr().cast()
}

pub fn version() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// # Safety
/// Arguments as fmi2Instantiate of the standard: each pointer NULL or valid.
#[allow(clippy::too_many_arguments)]
#[allow(non_upper_case_globals)] // the standard's names, in patterns
pub unsafe fn instantiate<M: Model>(
    guid: fn() -> &'static str,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // Without the callback structure there is no way to report anything.
        // SAFETY: NULL/alignment checked by `read`; readable by the precondition.
        let Ok(callbacks) = (unsafe { read(functions, "functions") }) else { return std::ptr::null_mut() };
        // SAFETY: NULL checked; NUL-terminated by the precondition.
        let name = unsafe { string(instance_name, "instanceName") };
        let copied_name = name.as_ref().map(|n| CStr::to_owned(n)).unwrap_or_else(|_| c"(null)".to_owned());
        let sink = Fmi2Sink::new(callbacks.logger, callbacks.componentEnvironment, &copied_name)
            .map(|s| Arc::new(s) as Arc<dyn Sink>);
        // The interfaces the model declares (export_fmu! makes sure Co-Simulation is one, and
        // Model Exchange only with the model's Ode face).
        let caps = M::CAPABILITIES;
        let interface = match fmu_type {
            fmi2CoSimulation if caps.co_simulation => Ok(Interface::CoSimulation),
            fmi2ModelExchange if caps.model_exchange => Ok(Interface::ModelExchange),
            _ => {
                let offered = if caps.model_exchange {
                    "fmi2ModelExchange (0) or fmi2CoSimulation (1)"
                } else {
                    "a Co-Simulation FMU only: fmi2CoSimulation (1)"
                };
                Err(format!("fmuType {fmu_type} is not supported; {} is {offered}", M::NAME))
            }
        };
        let check_token = |guid: &'static str| {
            // SAFETY: NULL checked; NUL-terminated by the precondition.
            match unsafe { string(fmu_guid, "fmuGUID") } {
                Err(e) => Err(e),
                Ok(g) if g.to_bytes() != guid.as_bytes() => Err(format!(
                    "fmuGUID {} does not match this binary's GUID {guid} (modelDescription.xml and binary differ)",
                    g.to_string_lossy()
                )),
                Ok(_) => Ok(()),
            }
        };
        boundary::instantiate::<M, Fmi2>(Instantiation {
            function: "fmi2Instantiate",
            sink,
            logging_on: logging_on != fmi2False,
            name,
            interface,
            token: guid,
            check_token: &check_token,
        })
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is any pointer (see [`boundary::component`]); a live instance of this FMU must not be
/// used after.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: forwarded precondition.
    unsafe { boundary::free_instance::<M, Fmi2>(c, "fmi2FreeInstance") }
}

// ---- instance functions -----------------------------------------------------------------
// Each `# Safety` section is the same: `c` is NULL or a live component of this FMU, and every
// other pointer is NULL or valid for the lengths given, as the FMI 2.0 standard requires.

/// # Safety
/// See the note above.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `categories` holds `n` NUL-terminated strings (the precondition; `debug_logging` checks).
    unsafe {
        with::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |inst| {
            boundary::debug_logging(inst, logging_on != fmi2False, categories, n)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", |inst| {
            let tol = (tolerance_defined != fmi2False).then_some(tolerance);
            let stop = (stop_time_defined != fmi2False).then_some(stop_time);
            inst.setup_experiment(tol, start_time, stop)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::EnterInitializationMode, "fmi2EnterInitializationMode", Instance::enter_initialization_mode)
    }
}

/// # Safety
/// See the note above.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::ExitInitializationMode, "fmi2ExitInitializationMode", Instance::exit_initialization_mode)
    }
}

/// # Safety
/// See the note above.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::Terminate, "fmi2Terminate", Instance::terminate) }
}

/// # Safety
/// See the note above.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::Reset, "fmi2Reset", Instance::reset) }
}

/// fmi2GetReal, fmi2GetInteger: one accessor for every value type.
///
/// # Safety
/// See the note above.
pub unsafe fn get<M: Model, T: Scalar>(
    c: fmi2Component,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` holds `n` readable and `value` `n` writable values (the precondition; `slice`/`slice_mut`
    // check NULL, alignment and length).
    unsafe { with::<M>(c, Call::Get, name, |inst| inst.get(slice(vr, n, "vr")?, slice_mut(value, n, "value")?)) }
}

/// fmi2SetReal, fmi2SetInteger.
///
/// # Safety
/// See the note above.
pub unsafe fn set<M: Model, T: Scalar>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` and `value` hold `n` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe { with::<M>(c, call, name, |inst| inst.set(slice(vr, n, "vr")?, slice(value, n, "value")?)) }
}

/// Boolean and String access: our models have no such variables, so any value reference is
/// unknown (an empty request is fine).
///
/// # Safety
/// See the note above.
pub unsafe fn no_variables_of_type<M: Model, T>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `vr` and `value` hold `n` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, call, name, |_| {
            let vrs = slice(vr, n, "vr")?;
            slice(value, n, "value")?;
            match vrs.first() {
                None => Ok(()),
                Some(vr) => Err(format!("unknown value reference {vr} (this FMU has no variables of that type)")),
            }
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::DoStep, "fmi2DoStep", |inst| {
            if inst.logger.wants(Category::Calls) {
                let (t, h) = (Num(current_communication_point), Num(communication_step_size));
                inst.log(Category::Calls, &format!("fmi2DoStep(t = {t}, h = {h})"));
            }
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::CancelStep, "fmi2CancelStep", |_| Ok(())) }
}

/// A capability this FMU does not declare: always fmi2Error with the reason.
///
/// # Safety
/// See the note above.
pub unsafe fn not_provided<M: Model>(
    c: fmi2Component,
    call: Call,
    name: &'static str,
    reason: &'static str,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, call, name, |_| Err(format!("not provided ({reason})"))) }
}

#[allow(non_upper_case_globals)] // the standard's names
fn kind_name(kind: fmi2StatusKind) -> CallResult<&'static str> {
    match kind {
        fmi2DoStepStatus => Ok("fmi2DoStepStatus"),
        fmi2PendingStatus => Ok("fmi2PendingStatus"),
        fmi2LastSuccessfulTime => Ok("fmi2LastSuccessfulTime"),
        fmi2Terminated => Ok("fmi2Terminated"),
        other => Err(format!("{other} is not an fmi2StatusKind")),
    }
}

/// The fmi2Get*Status family. Steps are synchronous, so only fmi2LastSuccessfulTime (Real) and
/// fmi2Terminated (Boolean; this FMU never asks to terminate) have values; other kinds answer
/// fmi2Discard, as the standard says for a status that is not available.
///
/// # Safety
/// See the note above; `value` points to a writable `T`.
pub unsafe fn get_status<M: Model, T>(
    c: fmi2Component,
    name: &'static str,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(fmi2StatusKind, &Instance<M>) -> Option<T>,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `value` is NULL or points to a writable `T` (the precondition; `write` checks NULL and alignment).
    unsafe {
        with_status::<M>(c, Call::GetStatus, name, |inst| {
            let kind_text = kind_name(kind)?;
            check_array(value.cast_const(), 1, "value")?;
            match answer(kind, inst) {
                Some(v) => write(value, v, "value").map(|()| fmi2OK),
                None => {
                    inst.log(
                        Category::Warning,
                        &named(name, format_args!("{kind_text} is not available from this FMU")),
                    );
                    Ok(fmi2Discard)
                }
            }
        })
    }
}

/// # Safety
/// See the note above; `state` points to an `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is NULL or points to an `fmi2FMUstate` (the precondition; `read`/`write` check NULL, alignment).
    unsafe { with::<M>(c, Call::FmuState, "fmi2GetFMUstate", |inst| boundary::get_fmu_state(inst, state, "FMUstate")) }
}

/// # Safety
/// See the note above. The state is looked up by address, never dereferenced.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is only looked up by address, never dereferenced.
    unsafe { with::<M>(c, Call::FmuState, "fmi2SetFMUstate", |inst| inst.set_fmu_state(state as usize)) }
}

/// # Safety
/// See the note above; `state` points to an `fmi2FMUstate`, set to NULL on success.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is NULL or points to an `fmi2FMUstate` (the precondition; `read`/`write` check alignment).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2FreeFMUstate", |inst| boundary::free_fmu_state(inst, state, "FMUstate"))
    }
}

/// # Safety
/// See the note above.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `state` is only looked up; `size` is NULL or writable (the precondition; `write` checks).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2SerializedFMUstateSize", |inst| boundary::serialized_size(inst, state, size))
    }
}

/// # Safety
/// See the note above; `buffer` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `buffer` holds `size` writable bytes and at most `size` are written (the precondition; `slice_mut` checks).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2SerializeFMUstate", |inst| {
            boundary::serialize(inst, state, buffer.cast::<u8>(), size)
        })
    }
}

/// # Safety
/// See the note above; `bytes` holds `size` readable bytes, `state` points to a writable
/// `fmi2FMUstate` (its input value is not read).
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `bytes` holds `size` readable bytes, `state` is writable (the precondition; `slice`/`write` check
    // NULL and alignment).
    unsafe {
        with::<M>(c, Call::FmuState, "fmi2DeSerializeFMUstate", |inst| {
            boundary::deserialize(inst, bytes.cast::<u8>(), size, state, "FMUstate")
        })
    }
}

// ---- Model Exchange ---------------------------------------------------------------------
// Exported only for models with an Ode face (`export_fmu!(M, ode = N)`); N is the number of
// continuous states, and every array length the importer gives is checked against it.

/// # Safety
/// See the note above.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::SetTime, "fmi2SetTime", |inst| {
            if inst.logger.wants(Category::Calls) {
                inst.log(Category::Calls, &format!("fmi2SetTime(time = {})", Num(time)));
            }
            inst.set_time(time)
        })
    }
}

/// # Safety
/// See the note above; `x` holds `nx` readable values.
pub unsafe fn set_continuous_states<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x` holds `nx` readable values (the precondition; `slice` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::SetContinuousStates, "fmi2SetContinuousStates", |inst| {
            inst.set_continuous_states(slice(x, nx, "x")?)
        })
    }
}

/// # Safety
/// See the note above; `x` holds `nx` writable values.
pub unsafe fn get_continuous_states<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetContinuousStates, "fmi2GetContinuousStates", |inst| {
            inst.get_continuous_states(slice_mut(x, nx, "x")?)
        })
    }
}

/// # Safety
/// See the note above; `derivatives` holds `nx` writable values.
pub unsafe fn get_derivatives<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `derivatives` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetDerivatives, "fmi2GetDerivatives", |inst| {
            inst.get_derivatives(slice_mut(derivatives, nx, "derivatives")?)
        })
    }
}

/// # Safety
/// See the note above; `x_nominal` holds `nx` writable values.
pub unsafe fn get_nominals<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `x_nominal` holds `nx` writable values (the precondition; `slice_mut` checks NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", |inst| {
            inst.get_nominals(slice_mut(x_nominal, nx, "x_nominal")?)
        })
    }
}

/// # Safety
/// See the note above; `indicators` holds `ni` writable values (ni must be 0 for our models).
pub unsafe fn get_event_indicators<M: Model>(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `indicators` is only checked, never read or written.
    unsafe {
        with::<M>(c, Call::GetEventIndicators, "fmi2GetEventIndicators", |inst| {
            check_array(indicators.cast_const(), ni, "eventIndicators")?;
            inst.get_event_indicators(ni)
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe { with::<M>(c, Call::EnterEventMode, "fmi2EnterEventMode", Instance::enter_event_mode) }
}

/// # Safety
/// See the note above; `info` points to a writable `fmi2EventInfo`.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // `info` is NULL or a writable `fmi2EventInfo` (the precondition; checked before `write`).
    unsafe {
        with::<M>(c, Call::NewDiscreteStates, "fmi2NewDiscreteStates", |inst| {
            // Checked before the work, so that a bad pointer changes nothing.
            check_array(info.cast_const(), 1, "fmi2EventInfo")?;
            let flags = inst.new_discrete_states()?;
            let boolean = |b: bool| if b { fmi2True } else { fmi2False };
            let answer = fmi2EventInfo {
                newDiscreteStatesNeeded: fmi2False,
                terminateSimulation: boolean(flags.terminate_simulation),
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: fmi2False,
                nextEventTimeDefined: fmi2False,
                nextEventTime: 0.0,
            };
            write(info, answer, "fmi2EventInfo")
        })
    }
}

/// # Safety
/// See the note above.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`; there is no other pointer.
    unsafe {
        with::<M>(c, Call::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", Instance::enter_continuous_time_mode)
    }
}

/// # Safety
/// See the note above; both flag pointers point to a writable `fmi2Boolean`.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // both flags are NULL or writable `fmi2Boolean`s (the precondition; checked before `write`).
    unsafe {
        with::<M>(c, Call::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", |inst| {
            check_array(enter_event_mode.cast_const(), 1, "enterEventMode")?;
            check_array(terminate_simulation.cast_const(), 1, "terminateSimulation")?;
            let flags = inst.completed_integrator_step()?;
            let boolean = |b: bool| if b { fmi2True } else { fmi2False };
            write(enter_event_mode, boolean(flags.enter_event_mode), "enterEventMode")?;
            write(terminate_simulation, boolean(flags.terminate_simulation), "terminateSimulation")
        })
    }
}

/// fmi2GetDirectionalDerivative of a model with an Ode face (both interfaces).
///
/// # Safety
/// See the note above; `unknowns` and `dv_unknown` hold `n_unknowns` values, `knowns` and
/// `dv_known` hold `n_knowns`.
pub unsafe fn get_directional_derivative<M: Ode<N>, const N: usize>(
    c: fmi2Component,
    unknowns: *const fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const fmi2ValueReference,
    n_knowns: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `with` dereferences `c` only if it is a live instance of `M`;
    // the four arrays hold the lengths given (the precondition; `slice`/`slice_mut` check NULL, alignment, length).
    unsafe {
        with::<M>(c, Call::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |inst| {
            let unknowns = slice(unknowns, n_unknowns, "vUnknown_ref")?;
            let knowns = slice(knowns, n_knowns, "vKnown_ref")?;
            let seed = slice(dv_known, n_knowns, "dvKnown")?;
            let out = slice_mut(dv_unknown, n_unknowns, "dvUnknown")?;
            inst.directional_derivative::<N>(unknowns, knowns, seed, out)
        })
    }
}
