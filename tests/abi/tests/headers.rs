//! The framework's hand-written C types (`fmu_framework::fmi2::ffi`) and the signatures of the
//! functions `export_fmu!` exports, proved against bindings that bindgen generated from the
//! FMI 2.0 standard headers (`fmi-sys`); then the built library is driven through those
//! header-typed bindings, with fmi-sys's own printf-style C logger.

use std::collections::BTreeSet;
use std::ffi::{c_char, CStr, CString};
use std::marker::PhantomData;
use std::mem::{align_of, offset_of, size_of};
use std::sync::Mutex;

use abi_tests::header_proof::{extern_c_fns, resolve, signature_of, HasSignature, Signature};
use abi_tests::prelude::{assert_bit_identical, models, workspace_root, Api, Fmu, PLANT};
use abi_tests::type_table;
use fmi_sys::fmi2 as sys;
use fmu_framework::fmi2::ffi;

// ---- 1. types, constants and the callback structure (checked by the compiler) ------------

/// Compiles only if both arguments have the same type.
const fn same_type<T>(_: PhantomData<T>, _: PhantomData<T>) {}

macro_rules! same_types {
    ($($t:ident),* $(,)?) => {
        const _: () = { $(same_type(PhantomData::<ffi::$t>, PhantomData::<sys::$t>);)* };
    };
}

same_types!(
    fmi2Component,
    fmi2ComponentEnvironment,
    fmi2FMUstate,
    fmi2ValueReference,
    fmi2Real,
    fmi2Integer,
    fmi2Boolean,
    fmi2Char,
    fmi2String,
    fmi2Byte,
    fmi2Status,
    fmi2Type,
    fmi2StatusKind,
    fmi2CallbackLogger, // including its variadic signature
    fmi2CallbackAllocateMemory,
    fmi2CallbackFreeMemory,
    fmi2StepFinished,
);

macro_rules! same_values {
    ($($ours:ident = $header:ident),* $(,)?) => {
        const _: () = { $(assert!(ffi::$ours as u64 == sys::$header as u64, stringify!($ours));)* };
    };
}

same_values!(
    fmi2True = fmi2True,
    fmi2False = fmi2False,
    fmi2OK = fmi2Status_fmi2OK,
    fmi2Warning = fmi2Status_fmi2Warning,
    fmi2Discard = fmi2Status_fmi2Discard,
    fmi2Error = fmi2Status_fmi2Error,
    fmi2Fatal = fmi2Status_fmi2Fatal,
    fmi2Pending = fmi2Status_fmi2Pending,
    fmi2ModelExchange = fmi2Type_fmi2ModelExchange,
    fmi2CoSimulation = fmi2Type_fmi2CoSimulation,
    fmi2DoStepStatus = fmi2StatusKind_fmi2DoStepStatus,
    fmi2PendingStatus = fmi2StatusKind_fmi2PendingStatus,
    fmi2LastSuccessfulTime = fmi2StatusKind_fmi2LastSuccessfulTime,
    fmi2Terminated = fmi2StatusKind_fmi2Terminated,
);

macro_rules! same_layout {
    ($ty:ident { $($field:ident),* $(,)? }) => {
        const _: () = {
            assert!(size_of::<ffi::$ty>() == size_of::<sys::$ty>());
            assert!(align_of::<ffi::$ty>() == align_of::<sys::$ty>());
            $(assert!(offset_of!(ffi::$ty, $field) == offset_of!(sys::$ty, $field), stringify!($field));)*
        };

        /// Compiles only if every field has the header's type (and the list is complete,
        /// since a struct expression must name every field).
        fn to_header(x: ffi::$ty) -> sys::$ty {
            sys::$ty { $($field: x.$field),* }
        }
        // Referenced, so that the check compiles for every struct without being called for each.
        const _: fn(ffi::$ty) -> sys::$ty = to_header;
    };
}

same_layout!(fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment });

/// The Model Exchange struct fmi2NewDiscreteStates fills.
mod event_info {
    use super::*;
    same_layout!(fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    });
}

#[test]
fn callback_structure_is_read_as_the_header_lays_it_out() {
    unsafe extern "C" fn step_finished(_: ffi::fmi2ComponentEnvironment, _: ffi::fmi2Status) {}
    let ours = ffi::fmi2CallbackFunctions {
        logger: abi_tests::prelude::Log::logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: Some(step_finished),
        componentEnvironment: std::ptr::dangling_mut::<u64>().cast(),
    };
    // SAFETY: same size (checked above); every field is a pointer or an Option of one.
    let reinterpreted: sys::fmi2CallbackFunctions = unsafe { std::mem::transmute(ours) };
    let field_by_field = to_header(ours);
    assert_eq!(reinterpreted.logger.map(|f| f as usize), field_by_field.logger.map(|f| f as usize));
    assert_eq!(reinterpreted.stepFinished.map(|f| f as usize), Some(step_finished as *const () as usize));
    assert!(reinterpreted.allocateMemory.is_none() && reinterpreted.freeMemory.is_none());
    assert_eq!(reinterpreted.componentEnvironment, ours.componentEnvironment);
}

#[test]
fn platform_and_version_strings_are_the_headers() {
    let fmu = Fmu::load(PLANT);
    // SAFETY: both functions return static NUL-terminated strings.
    let (platform, version) =
        unsafe { (CStr::from_ptr((fmu.api.fmi2GetTypesPlatform)()), CStr::from_ptr((fmu.api.fmi2GetVersion)())) };
    assert_eq!(platform.to_bytes_with_nul(), sys::fmi2TypesPlatform);
    assert_eq!(version.to_bytes_with_nul(), sys::fmi2Version);
    assert_eq!(ffi::TYPES_PLATFORM, sys::fmi2TypesPlatform);
    assert_eq!(ffi::VERSION, sys::fmi2Version);
}

// ---- 2. every exported function against its typedef ---------------------------------------

/// Calls `$m!` with the table of every Co-Simulation and common function of
/// `fmi2Functions.h` and its typedef, after the optional leading arguments.
macro_rules! with_functions {
    ($m:ident $(, $arg:expr)?) => {
        $m! {
            $($arg;)?
            fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
            fmi2GetVersion: fmi2GetVersionTYPE,
            fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
            fmi2Instantiate: fmi2InstantiateTYPE,
            fmi2FreeInstance: fmi2FreeInstanceTYPE,
            fmi2SetupExperiment: fmi2SetupExperimentTYPE,
            fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
            fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
            fmi2Terminate: fmi2TerminateTYPE,
            fmi2Reset: fmi2ResetTYPE,
            fmi2GetReal: fmi2GetRealTYPE,
            fmi2GetInteger: fmi2GetIntegerTYPE,
            fmi2GetBoolean: fmi2GetBooleanTYPE,
            fmi2GetString: fmi2GetStringTYPE,
            fmi2SetReal: fmi2SetRealTYPE,
            fmi2SetInteger: fmi2SetIntegerTYPE,
            fmi2SetBoolean: fmi2SetBooleanTYPE,
            fmi2SetString: fmi2SetStringTYPE,
            fmi2GetFMUstate: fmi2GetFMUstateTYPE,
            fmi2SetFMUstate: fmi2SetFMUstateTYPE,
            fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
            fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
            fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
            fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
            fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
            fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
            fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
            fmi2DoStep: fmi2DoStepTYPE,
            fmi2CancelStep: fmi2CancelStepTYPE,
            fmi2GetStatus: fmi2GetStatusTYPE,
            fmi2GetRealStatus: fmi2GetRealStatusTYPE,
            fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
            fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
            fmi2GetStringStatus: fmi2GetStringStatusTYPE,
        }
    };
}

/// The struct is the only nominal type: its two paths are one type for this comparison (its
/// layout and field types are proved above).
fn canonical(name: &str) -> String {
    name.replace("fmu_framework::fmi2::ffi::", "").replace("fmi_sys::fmi2::", "")
}

macro_rules! header_table {
    ($($f:ident: $ty:ident),* $(,)?) => {
        /// (name, signature of the header's typedef)
        fn header_signatures() -> Vec<(&'static str, Signature)> {
            vec![$((stringify!($f), <sys::$ty as HasSignature>::signature(canonical))),*]
        }

        /// (name, signature of the test harness's function pointer)
        fn harness_signatures(api: &Api) -> Vec<(&'static str, Signature)> {
            vec![$((stringify!($f), signature_of(&api.$f, canonical))),*]
        }
    };
}

with_functions!(header_table);

/// The types written in the parameter lists of `export_fmu!`, as the macro sees them
/// (`use $crate::ffi::*; use std::ffi::c_char;`), resolved by the compiler.
fn framework_type(text: &str) -> Option<String> {
    use ffi::*;
    let table = type_table!(
        (),
        usize,
        *mut usize,
        *const c_char,
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Type,
        fmi2String,
        fmi2Status,
        fmi2StatusKind,
        fmi2FMUstate,
        *const fmi2String,
        *const fmi2CallbackFunctions,
        *const fmi2ValueReference,
        *const fmi2Real,
        *const fmi2Integer,
        *const fmi2Boolean,
        *const fmi2Byte,
        *mut fmi2Real,
        *mut fmi2Integer,
        *mut fmi2Boolean,
        *mut fmi2String,
        *mut fmi2Byte,
        *mut fmi2Status,
        *mut fmi2FMUstate,
        *mut fmi2EventInfo,
    );
    resolve(&table, text).map(canonical)
}

/// The Model Exchange functions of fmi2Functions.h and their typedefs (exported by
/// `export_fmu!(M, ode = N)` only; the test harness drives them in me.rs).
fn model_exchange_signatures() -> Vec<(&'static str, Signature)> {
    macro_rules! table {
        ($($f:ident: $ty:ident),* $(,)?) => {
            vec![$((stringify!($f), <sys::$ty as HasSignature>::signature(canonical))),*]
        };
    }
    table!(
        fmi2EnterEventMode: fmi2EnterEventModeTYPE,
        fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
        fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
        fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
        fmi2SetTime: fmi2SetTimeTYPE,
        fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
        fmi2GetDerivatives: fmi2GetDerivativesTYPE,
        fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
        fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
        fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
    )
}

/// How the `extern "C" fn`s of `source` differ from fmi2Functions.h: missing or extra
/// functions, and each signature that is not the header's.
fn differences_from_the_header(source: &str) -> Vec<String> {
    let mut header = header_signatures();
    header.extend(model_exchange_signatures());
    let exported = extern_c_fns(source, "fmi2");
    let header_names: BTreeSet<&str> = header.iter().map(|(n, _)| *n).collect();
    let exported_names: BTreeSet<&str> = exported.iter().map(|(n, ..)| n.as_str()).collect();
    let mut differences: Vec<String> =
        header_names.symmetric_difference(&exported_names).map(|n| format!("{n}: only on one side")).collect();
    for (name, params, ret) in &exported {
        let resolve =
            |t: &String| framework_type(t).unwrap_or_else(|| format!("unresolved `{t}` (add it to framework_type)"));
        let ours = Signature { params: params.iter().map(resolve).collect(), ret: resolve(ret) };
        if let Some((_, theirs)) = header.iter().find(|(n, _)| n == name) {
            if &ours != theirs {
                differences.push(format!("{name}: export_fmu! has {ours:?}, the header's {name}TYPE {theirs:?}"));
            }
        }
    }
    differences
}

fn export_fmu_source() -> String {
    std::fs::read_to_string(workspace_root().join("crates/fmu-framework/src/fmi2/export.rs"))
        .expect("crates/fmu-framework/src/fmi2/export.rs")
}

#[test]
fn every_function_exported_by_export_fmu_has_the_header_signature() {
    let source = export_fmu_source();
    // 34 common and Co-Simulation functions, 10 Model Exchange ones, and
    // fmi2GetDirectionalDerivative twice (refused without an Ode face, served with one).
    assert_eq!(extern_c_fns(&source, "fmi2").len(), 34 + 10 + 1);
    assert_eq!(differences_from_the_header(&source), Vec::<String>::new());
    let header_names: BTreeSet<&str> = header_signatures().iter().map(|(n, _)| *n).collect();
    assert_eq!(Api::NAMES.iter().copied().collect::<BTreeSet<_>>(), header_names, "the harness covers every function");
}

/// The check above would notice a wrong pointer constness, a wrong integer type, a missing
/// parameter or a missing function.
#[test]
fn the_signature_check_catches_wrong_signatures() {
    let source = export_fmu_source();
    let mutations = [
        ("value: *const fmi2Real", "value: *mut fmi2Real", "fmi2SetReal"),
        (
            "n: usize,\n                value: *mut fmi2Real",
            "n: u32,\n                value: *mut fmi2Real",
            "fmi2GetReal",
        ),
        ("no_set_prior: fmi2Boolean,", "", "fmi2DoStep"),
        ("fn fmi2CancelStep(", "fn fmi2CancelStepX(", "fmi2CancelStep"),
    ];
    for (from, to, function) in mutations {
        assert!(source.contains(from), "mutation source {from:?} not found");
        let differences = differences_from_the_header(&source.replacen(from, to, 1));
        assert!(
            differences.iter().any(|d| d.starts_with(function)),
            "{function}: {from:?} → {to:?} not caught: {differences:?}"
        );
    }
}

/// Every test in this crate calls the library through `abi_tests::prelude::Api`: its function pointer
/// types must be the header's too.
#[test]
fn the_test_harness_calls_with_the_header_signatures() {
    let header = header_signatures();
    for (name, ours) in harness_signatures(&Fmu::load(PLANT).api) {
        let theirs = &header.iter().find(|(n, _)| *n == name).unwrap().1;
        assert_eq!(&ours, theirs, "abi_tests::prelude::Api::{name} vs the header's {name}TYPE");
    }
}

// ---- 3. the library driven through the header-typed bindings ------------------------------

/// Records what fmi-sys's C logger (`callback_logger_handler`, which formats the message with
/// vsnprintf) hands to the `log` crate: (target = instance name, message after printf).
struct Capture(Mutex<Vec<(String, String)>>);

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        self.0.lock().unwrap().push((record.target().to_string(), record.args().to_string()));
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture(Mutex::new(Vec::new()));

fn captured(instance: &str) -> Vec<String> {
    CAPTURE.0.lock().unwrap().iter().filter(|(t, _)| t == instance).map(|(_, m)| m.clone()).collect()
}

macro_rules! assert_exported {
    ($binding:expr; $($f:ident: $ty:ident),* $(,)?) => {
        $(assert!($binding.$f.is_ok(), "{} is not exported", stringify!($f));)*
    };
}

const PARAMETERS: [(&str, f64); 3] = [("C", 0.001), ("theta_m_start", 0.1), ("m_link", 0.2)];

/// A Co-Simulation-only FMU (a controller) exports no Model Exchange function; one that
/// declares <ModelExchange> (a plant) exports them all.
#[test]
fn model_exchange_functions_are_exported_exactly_by_the_fmus_that_serve_it() {
    let model_exchange_exports = |path: &std::path::Path| {
        // SAFETY: an FMU library; the bindings type each symbol as the header declares it.
        let b = unsafe { sys::Fmi2Binding::new(path) }.expect("load with fmi-sys");
        [
            b.fmi2EnterEventMode.is_ok(),
            b.fmi2NewDiscreteStates.is_ok(),
            b.fmi2EnterContinuousTimeMode.is_ok(),
            b.fmi2CompletedIntegratorStep.is_ok(),
            b.fmi2SetTime.is_ok(),
            b.fmi2SetContinuousStates.is_ok(),
            b.fmi2GetDerivatives.is_ok(),
            b.fmi2GetEventIndicators.is_ok(),
            b.fmi2GetContinuousStates.is_ok(),
            b.fmi2GetNominalsOfContinuousStates.is_ok(),
        ]
    };
    // The registry has FMUs of both kinds, so neither case goes unchecked.
    let mut kinds = [false; 2];
    for model in models() {
        let fmu = Fmu::load(model);
        let serves = fmu.xml.contains("<ModelExchange");
        kinds[usize::from(serves)] = true;
        let exports = model_exchange_exports(&fmu.path);
        if serves {
            assert!(!exports.contains(&false), "{model} serves Model Exchange but lacks one of its functions");
        } else {
            assert!(!exports.contains(&true), "{model}, a Co-Simulation-only FMU, exports Model Exchange functions");
        }
    }
    assert_eq!(kinds, [true; 2], "the registry has no FMU of one kind (Co-Simulation only, Model Exchange)");
}

#[test]
fn the_library_works_through_bindings_generated_from_the_headers() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
    let fmu = Fmu::load(PLANT);
    // SAFETY: an FMU library; the bindings type each symbol as the header declares it.
    let b = unsafe { sys::Fmi2Binding::new(&fmu.path) }.expect("load with fmi-sys");
    with_functions!(assert_exported, b);

    let name = "through-fmi-sys";
    let callbacks = sys::fmi2CallbackFunctions {
        logger: Some(sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let (c_name, guid) = (CString::new(name).unwrap(), CString::new(fmu.guid.clone()).unwrap());
    let (yes, no) = (sys::fmi2True as sys::fmi2Boolean, sys::fmi2False as sys::fmi2Boolean);
    let ok = sys::fmi2Status_fmi2OK;
    let outputs = fmu.outputs();
    let mut rows = Vec::new();
    // SAFETY: the standard's call sequence, every pointer valid for its call.
    unsafe {
        let c = b.fmi2Instantiate(
            c_name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks,
            no,
            no,
        );
        assert!(!c.is_null());
        assert_eq!(b.fmi2SetupExperiment(c, yes, 1e-10, 0.0, yes, 1.0), ok);
        assert_eq!(b.fmi2EnterInitializationMode(c), ok);
        for (p, v) in PARAMETERS {
            assert_eq!(b.fmi2SetReal(c, &fmu.vr(p), 1, &v), ok, "{p}");
        }
        assert_eq!(b.fmi2ExitInitializationMode(c), ok);
        let mut t = 0.0;
        let step = |t: &mut f64, rows: &mut Vec<(f64, Vec<f64>)>| {
            assert_eq!(b.fmi2DoStep(c, *t, 1e-3, no), ok);
            *t += 1e-3;
            let mut y = vec![0.0; outputs.len()];
            assert_eq!(b.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()), ok);
            rows.push((*t, y));
        };
        for _ in 0..100 {
            step(&mut t, &mut rows);
        }
        let mut now = 0.0;
        assert_eq!(b.fmi2GetRealStatus(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut now), ok);
        assert_eq!(now, t);

        let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(b.fmi2GetFMUstate(c, &mut state), ok);
        let mut size = 0;
        assert_eq!(b.fmi2SerializedFMUstateSize(c, state, &mut size), ok);
        let mut blob = vec![0 as sys::fmi2Byte; size];
        assert_eq!(b.fmi2SerializeFMUstate(c, state, blob.as_mut_ptr(), size), ok);
        for _ in 0..100 {
            step(&mut t, &mut rows);
        }
        let mut restored: sys::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(b.fmi2DeSerializeFMUstate(c, blob.as_ptr(), size, &mut restored), ok);
        assert_eq!(b.fmi2SetFMUstate(c, restored), ok);
        for state in [&mut state, &mut restored] {
            assert_eq!(b.fmi2FreeFMUstate(c, state), ok);
            assert!(state.is_null());
        }
        let after_restore: Vec<_> = rows[100..].to_vec();
        rows.truncate(100);
        t = now;
        for _ in 0..100 {
            step(&mut t, &mut rows);
        }
        assert_bit_identical(&rows[100..], &after_restore, "after restoring the deserialized state");

        // printf-style logging: a '%' in a message reaches the logger as "%%", so the C
        // logger's vsnprintf prints it as the '%' it was.
        let categories: [*const c_char; 2] = [c"logCalls".as_ptr(), c"a%%b%d".as_ptr()];
        assert_eq!(b.fmi2SetDebugLogging(c, yes, 1, categories.as_ptr()), ok);
        assert_eq!(b.fmi2SetDebugLogging(c, yes, 2, categories.as_ptr()), sys::fmi2Status_fmi2Error);
        let messages = captured(name);
        assert!(messages.iter().any(|m| m.contains("unknown log category \"a%%b%d\"")), "{messages:?}");

        assert_eq!(b.fmi2Reset(c), ok);
        b.fmi2FreeInstance(c);
    }

    // The same run through the framework-typed harness gives the same numbers.
    let inst = fmu.instantiate("through-the-harness");
    inst.ok(inst.setup_experiment(Some(1e-10), 0.0, Some(1.0)), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    for (p, v) in PARAMETERS {
        inst.ok(inst.set(p, v), p);
    }
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    assert_bit_identical(&inst.run([1e-3; 200]), &rows, "header-typed vs framework-typed calls");
}
