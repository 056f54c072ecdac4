//! A framework for FMI 2.0 FMUs in Rust: Co-Simulation, and Model Exchange for models written
//! as an ODE.
//!
//! A model crate implements [`Model`] (plain Rust physics or control law plus its variable
//! table) and calls [`export_fmu!`] once; the framework provides everything else: the C ABI
//! with its checks, the state machine, logging, FMU states and the model description.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)] // every unsafe block states why it is sound

pub mod abi;
pub mod ffi;
pub mod instance;
pub mod logging;
pub mod model;
pub mod ode;
pub mod state_blob;
pub mod state_machine;
pub mod variables;
pub mod xml;

pub use model::{Capabilities, DefaultExperiment, Experiment, Model, ModelError};
pub use ode::Ode;
pub use variables::{
    decl, quantities, units, Access, Causality, Dependency, EnumType, Field, Range, Variability, Variable,
};

/// `a == b`, usable in a constant (for `export_fmu!`'s check of the model identifier).
pub const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The [`Field`] of a place in the model, for a table row: `field!(p.j_m)` reads `m.p.j_m` and
/// writes it, converting through [`Stored`](variables::Stored) (an `f64`, or an [`fmi_enum!`]).
#[macro_export]
macro_rules! field {
    ($($place:tt)+) => {
        $crate::variables::Field {
            get: |m| $crate::variables::Stored::to_raw(m.$($place)+),
            set: |m, v| m.$($place)+ = $crate::variables::Stored::from_raw(v),
        }
    };
}

/// Declares an FMI Enumeration once, as a Rust enum: items, values (numbered from 1, as
/// [`EnumType`] requires; checked at compile time) and descriptions (also the items' docs).
/// It gives `TYPE`, the `EnumType` for the variable table and the model description, `value`
/// and `from_value`, and the conversion [`field!`] uses, so a model stores the enum itself
/// and matches it exhaustively.
///
/// ```ignore
/// fmi_enum! {
///     /// Which velocity closes the inner loop.
///     pub enum VelocityFeedback as "VelocityFeedback" {
///         Motor = 1 => "Motor-side encoder",
///         Link = 2 => "Link-side encoder",
///     }
/// }
/// ```
#[macro_export]
macro_rules! fmi_enum {
    ($(#[$meta:meta])* $vis:vis enum $name:ident as $type_name:literal {
        $($item:ident = $value:literal => $description:literal,)+
    }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $name {
            $(#[doc = $description] $item = $value,)+
        }

        impl $name {
            /// The `EnumType` of the model description, from this declaration.
            pub const TYPE: $crate::EnumType =
                $crate::EnumType { name: $type_name, items: &[$((stringify!($item), $description),)+] };

            pub const fn value(self) -> i32 {
                self as i32
            }

            pub fn from_value(value: i32) -> Option<Self> {
                [$(Self::$item,)+].into_iter().find(|item| item.value() == value)
            }
        }

        const _: () = {
            let mut expected = 1;
            $(
                assert!($value == expected, concat!(stringify!($name), ": items are numbered 1, 2, ... in order"));
                expected += 1;
            )+
            let _ = expected;
        };

        /// A placeholder for `Model: Default`: an instance starts from its table's start value.
        impl Default for $name {
            fn default() -> Self {
                [$(Self::$item,)+][0]
            }
        }

        impl $crate::variables::Stored for $name {
            type Raw = i32;
            fn to_raw(self) -> i32 {
                self.value()
            }
            fn from_raw(raw: i32) -> Self {
                // The framework writes only values the variable's EnumType (`TYPE`) accepts.
                Self::from_value(raw).expect("an item of the enumeration's EnumType")
            }
        }
    };
}

/// Exports the FMI 2.0 API for one model type under the standard names, plus
/// `fmu_framework_model_description`, which returns the model description this binary was
/// built with (the packaging tool writes it into the `.fmu`).
///
/// - `export_fmu!(M)`: a Co-Simulation FMU (every common and Co-Simulation function of
///   `fmi2Functions.h`). No Model Exchange symbol is exported: an importer learns from the
///   model description which interfaces a binary serves and looks up only their functions.
/// - `export_fmu!(M, ode = N)`: a model with an [`Ode<N>`](crate::ode::Ode) face and
///   `Capabilities::ODE`: both interfaces in one binary (the Model Exchange functions as well),
///   and fmi2GetDirectionalDerivative from the face's analytic Jacobian.
///
/// It also gives the FMU crate unit tests: the variable table is well formed, the committed
/// `modelDescription.xml` beside the crate's manifest is what the code generates (regenerate it with
/// `UPDATE_MODEL_DESCRIPTIONS=1 cargo test`), and for an Ode face [`ode::check_face`].
#[macro_export]
macro_rules! export_fmu {
    (@common $model:ty) => {
        #[cfg(test)]
        mod fmu_framework_checks {
            #[allow(unused_imports)] // brings the path of `$model` into scope
            use super::*;

            #[test]
            fn variable_table_is_well_formed() {
                $crate::variables::check_table(<$model as $crate::Model>::variables()).unwrap();
            }

            #[test]
            fn committed_model_description_is_current() {
                $crate::xml::check_committed::<$model>(env!("CARGO_MANIFEST_DIR")).unwrap();
            }
        }

        // The model identifier is the library's name: the packager names the binary after the
        // crate's cdylib, the importer loads it by the identifier in the model description.
        const _: () = assert!(
            $crate::const_str_eq(<$model as $crate::Model>::NAME, env!("CARGO_CRATE_NAME")),
            "Model::NAME must equal the [lib] name of this FMU crate"
        );

        const _: () = assert!(
            <$model as $crate::Model>::CAPABILITIES.co_simulation,
            "the framework serves Co-Simulation only, so every model must declare it"
        );

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use ::std::ffi::c_char;
            use $crate::abi;
            use $crate::ffi::*;
            use $crate::state_machine::Call;

            type M = $model;

            fn guid() -> &'static str {
                static GUID: ::std::sync::OnceLock<String> = ::std::sync::OnceLock::new();
                GUID.get_or_init($crate::xml::guid::<M>)
            }

            #[no_mangle]
            pub extern "C" fn fmu_framework_model_description() -> *const c_char {
                static XML: ::std::sync::OnceLock<::std::ffi::CString> = ::std::sync::OnceLock::new();
                abi::model_description_ptr(&XML, $crate::xml::model_description::<M>)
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
        $crate::export_fmu!(@common $model);

        const _: () = assert!(
            !<$model as $crate::Model>::CAPABILITIES.model_exchange,
            "Model Exchange needs the model's Ode face: export_fmu!(Model, ode = N)"
        );

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use $crate::abi;
            use $crate::ffi::*;
            use $crate::state_machine::Call;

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
        $crate::export_fmu!(@common $model);

        const _: () = assert!(
            <$model as $crate::Model>::CAPABILITIES.model_exchange,
            "a model exported with its Ode face declares Capabilities::ODE"
        );

        #[cfg(test)]
        mod fmu_framework_ode_checks {
            #[allow(unused_imports)] // brings the path of `$model` into scope
            use super::*;

            #[test]
            fn ode_face_fits_the_table_and_its_jacobian_is_exact() {
                $crate::ode::check_face::<$model, $n>().unwrap();
            }
        }

        // The exported C ABI: `#[no_mangle]` and `unsafe extern "C"` forwards into `abi`, allowed here
        // (the FMU crates deny unsafe code), each unsafe block with its SAFETY line.
        #[allow(unsafe_code)]
        #[deny(unsafe_op_in_unsafe_fn)]
        const _: () = {
            use $crate::abi;
            use $crate::ffi::*;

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
