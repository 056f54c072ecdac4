//! The FMI 2.0 exports of [`export_fmu!`](crate::export_fmu): the `#[no_mangle]` functions
//! under the standard's names, each a thin forward into [`abi`](super::abi).

/// The FMI 2.0 half of [`export_fmu!`](crate::export_fmu) (which checks the model first); not
/// for direct use.
///
/// - `export_fmi2!(M)`: every common and Co-Simulation function of `fmi2Functions.h`, and
///   fmi2GetDirectionalDerivative refusing (no Model Exchange symbol: an importer learns from
///   the model description which interfaces a binary serves and looks up only their functions);
/// - `export_fmi2!(M, ode = N)`: also the Model Exchange functions, and
///   fmi2GetDirectionalDerivative from the Ode face's analytic Jacobian.
///
/// It also exports `fmu_framework_model_description` (the FMI 2.0 description this binary
/// was built with, for the packaging tool) and gives the FMU crate the drift test of its
/// committed `modelDescription.xml`.
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi2 {
    (@common $model:ty) => {
        #[cfg(test)]
        mod fmu_framework_fmi2_checks {
            #[allow(unused_imports)] // brings the path of `$model` into scope
            use super::*;

            #[test]
            fn committed_model_description_is_current() {
                $crate::fmi2::xml::check_committed::<$model>(env!("CARGO_MANIFEST_DIR")).unwrap();
            }
        }

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::fmi2::abi;
            use $crate::fmi2::ffi::*;
            use $crate::fmi2::state_machine::Call;

            type M = $model;

            fn guid() -> &'static str {
                static GUID: ::std::sync::OnceLock<String> = ::std::sync::OnceLock::new();
                GUID.get_or_init($crate::fmi2::xml::guid::<M>)
            }

            #[no_mangle]
            pub extern "C" fn fmu_framework_model_description() -> *const c_char {
                static XML: ::std::sync::OnceLock<::std::ffi::CString> = ::std::sync::OnceLock::new();
                $crate::boundary::model_description_ptr(&XML, $crate::fmi2::xml::model_description::<M>)
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::types_platform()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::version()
            }

            // Thin forwards: each function's precondition is the standard's, and `abi` checks what
            // can be checked (see its module documentation).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set_debug_logging`'s precondition is this function's own.
                unsafe { abi::set_debug_logging::<M>(c, on, n, categories) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid_: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: forwarded unchanged; `abi::instantiate`'s precondition is this function's own.
                unsafe { abi::instantiate::<M>(guid, name, ty, guid_, resources, functions, visible, logging_on) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: forwarded unchanged; `abi::free_instance`'s precondition is this function's own.
                unsafe { abi::free_instance::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start_time: fmi2Real,
                stop_time_defined: fmi2Boolean,
                stop_time: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::setup_experiment`'s precondition is this function's own.
                unsafe { abi::setup_experiment::<M>(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::enter_initialization_mode`'s precondition is this function's own.
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::exit_initialization_mode`'s precondition is this function's own.
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::terminate`'s precondition is this function's own.
                unsafe { abi::terminate::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::reset`'s precondition is this function's own.
                unsafe { abi::reset::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get`'s precondition is this function's own.
                unsafe { abi::get::<M, fmi2Real>(c, "fmi2GetReal", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get`'s precondition is this function's own.
                unsafe { abi::get::<M, fmi2Integer>(c, "fmi2GetInteger", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::no_variables_of_type`'s precondition is this function's own.
                unsafe { abi::no_variables_of_type::<M, _>(c, Call::Get, "fmi2GetBoolean", vr, n, value.cast_const()) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::no_variables_of_type`'s precondition is this function's own.
                unsafe { abi::no_variables_of_type::<M, _>(c, Call::Get, "fmi2GetString", vr, n, value.cast_const()) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set`'s precondition is this function's own.
                unsafe { abi::set::<M, fmi2Real>(c, Call::SetReal, "fmi2SetReal", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set`'s precondition is this function's own.
                unsafe { abi::set::<M, fmi2Integer>(c, Call::SetInteger, "fmi2SetInteger", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::no_variables_of_type`'s precondition is this function's own.
                unsafe { abi::no_variables_of_type::<M, _>(c, Call::SetBoolean, "fmi2SetBoolean", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::no_variables_of_type`'s precondition is this function's own.
                unsafe { abi::no_variables_of_type::<M, _>(c, Call::SetString, "fmi2SetString", vr, n, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_fmu_state`'s precondition is this function's own.
                unsafe { abi::get_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set_fmu_state`'s precondition is this function's own.
                unsafe { abi::set_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::free_fmu_state`'s precondition is this function's own.
                unsafe { abi::free_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                state: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::serialized_fmu_state_size`'s precondition is this function's own.
                unsafe { abi::serialized_fmu_state_size::<M>(c, state, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
                buffer: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::serialize_fmu_state`'s precondition is this function's own.
                unsafe { abi::serialize_fmu_state::<M>(c, state, buffer, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::deserialize_fmu_state`'s precondition is this function's own.
                unsafe { abi::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::not_provided`'s precondition is this function's own.
                unsafe {
                    abi::not_provided::<M>(
                        c,
                        Call::SetRealInputDerivatives,
                        "fmi2SetRealInputDerivatives",
                        "canInterpolateInputs=\"false\"",
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::not_provided`'s precondition is this function's own.
                unsafe {
                    abi::not_provided::<M>(
                        c,
                        Call::GetRealOutputDerivatives,
                        "fmi2GetRealOutputDerivatives",
                        "maxOutputDerivativeOrder=\"0\"",
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::do_step`'s precondition is this function's own.
                unsafe { abi::do_step::<M>(c, t, h, no_set_prior) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::cancel_step`'s precondition is this function's own.
                unsafe { abi::cancel_step::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_status`'s precondition is this function's own.
                unsafe { abi::get_status::<M, fmi2Status>(c, "fmi2GetStatus", kind, value, |_, _| None) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_status`'s precondition is this function's own.
                unsafe {
                    abi::get_status::<M, fmi2Real>(c, "fmi2GetRealStatus", kind, value, |k, inst| {
                        (k == fmi2LastSuccessfulTime).then(|| inst.time())
                    })
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_status`'s precondition is this function's own.
                unsafe { abi::get_status::<M, fmi2Integer>(c, "fmi2GetIntegerStatus", kind, value, |_, _| None) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_status`'s precondition is this function's own.
                unsafe {
                    abi::get_status::<M, fmi2Boolean>(c, "fmi2GetBooleanStatus", kind, value, |k, _| {
                        (k == fmi2Terminated).then_some(fmi2False)
                    })
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_status`'s precondition is this function's own.
                unsafe { abi::get_status::<M, fmi2String>(c, "fmi2GetStringStatus", kind, value, |_, _| None) }
            }
        };
    };

    ($model:ty) => {
        $crate::export_fmi2!(@common $model);

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use $crate::fmi2::abi;
            use $crate::fmi2::ffi::*;
            use $crate::fmi2::state_machine::Call;

            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::not_provided`'s precondition is this function's own.
                unsafe {
                    abi::not_provided::<M>(
                        c,
                        Call::GetDirectionalDerivative,
                        "fmi2GetDirectionalDerivative",
                        "providesDirectionalDerivative=\"false\"",
                    )
                }
            }
        };
    };

    ($model:ty, ode = $n:literal) => {
        $crate::export_fmi2!(@common $model);

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use $crate::fmi2::abi;
            use $crate::fmi2::ffi::*;

            type M = $model;
            const N: usize = $n;

            // Thin forwards: each function's precondition is the standard's, and `abi` checks what
            // can be checked (see its module documentation).
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                unknowns: *const fmi2ValueReference,
                n_unknowns: usize,
                knowns: *const fmi2ValueReference,
                n_knowns: usize,
                dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_directional_derivative`'s precondition is this function's own.
                unsafe { abi::get_directional_derivative::<M, N>(c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::enter_event_mode`'s precondition is this function's own.
                unsafe { abi::enter_event_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::new_discrete_states`'s precondition is this function's own.
                unsafe { abi::new_discrete_states::<M>(c, info) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::enter_continuous_time_mode`'s precondition is this function's own.
                unsafe { abi::enter_continuous_time_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                no_set_prior: fmi2Boolean,
                enter_event_mode: *mut fmi2Boolean,
                terminate_simulation: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::completed_integrator_step`'s precondition is this function's own.
                unsafe { abi::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate_simulation) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set_time`'s precondition is this function's own.
                unsafe { abi::set_time::<M>(c, time) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::set_continuous_states`'s precondition is this function's own.
                unsafe { abi::set_continuous_states::<M, N>(c, x, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_event_indicators`'s precondition is this function's own.
                unsafe { abi::get_event_indicators::<M>(c, indicators, ni) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_continuous_states`'s precondition is this function's own.
                unsafe { abi::get_continuous_states::<M, N>(c, x, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_derivatives`'s precondition is this function's own.
                unsafe { abi::get_derivatives::<M, N>(c, derivatives, nx) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x_nominal: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: forwarded unchanged; `abi::get_nominals`'s precondition is this function's own.
                unsafe { abi::get_nominals::<M, N>(c, x_nominal, nx) }
            }
        };
    };
}
