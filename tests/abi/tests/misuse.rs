//! Misuse of the C API: every wrong call answers fmi2Error (with a message where there is an
//! instance to report through), changes nothing it should not, and leaves an instance that can
//! still be read, reset and freed.

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;

use abi_tests::prelude::*;
use fmu_framework::fmi2::ffi::*;

fn plant() -> &'static Fmu {
    Fmu::load(PLANT)
}

/// Where in the life cycle a test starts.
#[derive(Clone, Copy, Debug)]
enum Phase {
    Instantiated,
    Initializing,
    Stepping,
    Terminated,
}

fn instance_in(phase: Phase) -> Instance {
    let inst = plant().instantiate(&format!("{phase:?}"));
    if matches!(phase, Phase::Instantiated) {
        return inst;
    }
    inst.ok(inst.setup_experiment(None, 0.0, None), "fmi2SetupExperiment");
    inst.ok(inst.enter_initialization_mode(), "fmi2EnterInitializationMode");
    if matches!(phase, Phase::Initializing) {
        return inst;
    }
    inst.ok(inst.set("omega_m_start", 1.0), "fmi2SetReal(omega_m_start)"); // so that C shows in tau_s
    inst.ok(inst.exit_initialization_mode(), "fmi2ExitInitializationMode");
    inst.run([1e-3]);
    if matches!(phase, Phase::Terminated) {
        inst.ok(inst.terminate(), "fmi2Terminate");
    }
    inst
}

/// Asserts fmi2Error and a logged error message that contains every one of `words`.
fn assert_error(inst: &Instance, status: fmi2Status, words: &[&str], what: &str) {
    assert_eq!(status, fmi2Error, "{what}: status");
    let errors = inst.log.errors();
    let last = errors.last().unwrap_or_else(|| panic!("{what}: no error message logged"));
    for word in words {
        assert!(last.contains(word), "{what}: message {last:?} does not name {word:?}");
    }
}

/// After an error: the instance is in the error state (doStep refused), values can still be
/// read, and fmi2Reset gives a working instance again.
fn assert_error_state_then_recovery(inst: Instance, what: &str) {
    let time = 1e-3; // every caller stepped once
    assert_eq!(inst.do_step(time, 1e-3), fmi2Error, "{what}: doStep in the error state");
    assert!(inst.get_real(&plant().outputs()).is_ok(), "{what}: fmi2GetReal in the error state");
    inst.ok(inst.reset(), &format!("{what}: fmi2Reset"));
    inst.initialize(DEFAULT_TOLERANCE, &[("K", 8.0)]);
    assert_eq!(inst.run([1e-3; 3]).len(), 3);
    inst.ok(inst.terminate(), &format!("{what}: fmi2Terminate"));
    inst.free();
}

// ---- calls with a component that is not one ---------------------------------------------

#[test]
fn a_component_that_is_not_one_is_rejected_by_every_function() {
    let api = &plant().api;
    // Zeroed, aligned and large enough for any component: readable, but without the tag.
    let mut impostor = vec![0u64; 4096];
    let misaligned = unsafe { impostor.as_mut_ptr().cast::<u8>().add(1) };
    let components: [(&str, fmi2Component); 3] =
        [("NULL", null_mut()), ("no component", impostor.as_mut_ptr().cast()), ("misaligned", misaligned.cast())];
    let calls = component_calls();
    assert_eq!(calls.len() + 4, Api::NAMES.len(), "all but GetTypesPlatform, GetVersion, Instantiate and FreeInstance");
    for (what, c) in components {
        for (name, call) in &calls {
            assert_eq!(call(api, c), fmi2Error, "{name} with a {what} component");
        }
        unsafe { (api.fmi2FreeInstance)(c) }; // must do nothing
    }
    assert!(impostor.iter().all(|&w| w == 0), "nothing was written through the impostor");
}

// ---- array arguments ---------------------------------------------------------------------

#[test]
fn null_and_misaligned_arrays_are_rejected_and_empty_ones_accepted() {
    let vr = [0u32, 0];
    for (name, call) in ARRAY_FUNCTIONS {
        let mut values = Values([0; 64]);
        let v: *mut c_void = values.0.as_mut_ptr().cast();
        let odd_vr = unsafe { vr.as_ptr().cast::<u8>().add(1).cast::<u32>() };
        let odd_v = unsafe { v.cast::<u8>().add(1).cast::<c_void>() };
        let bad: [(&str, *const u32, *mut c_void, &str); 5] = [
            ("vr NULL", null(), v, "vr is NULL"),
            ("value NULL", vr.as_ptr(), null_mut(), "value is NULL"),
            ("both NULL", null(), null_mut(), "is NULL"),
            ("vr misaligned", odd_vr, v, "vr is not aligned"),
            ("value misaligned", vr.as_ptr(), odd_v, "value is not aligned"),
        ];
        for (what, vr_ptr, value_ptr, words) in bad {
            let inst = instance_in(Phase::Initializing);
            let status = unsafe { call(&plant().api, inst.c, vr_ptr, 1, value_ptr) };
            assert_error(&inst, status, &[words], &format!("{name} with {what}"));
        }
        let inst = instance_in(Phase::Initializing);
        inst.ok(
            unsafe { call(&plant().api, inst.c, null(), 0, null_mut()) },
            &format!("{name} with nvr = 0 and NULL arrays"),
        );
    }
}

#[test]
fn an_unknown_value_reference_is_named_in_the_error() {
    for (name, call) in ARRAY_FUNCTIONS {
        let inst = instance_in(Phase::Initializing);
        let mut values = Values([0; 64]);
        let vrs = [0u32, 4242];
        let real = name.contains("Real");
        // Real: a known vr first, then the unknown one; the others have no variables at all.
        let requested = if real { &vrs[..] } else { &vrs[1..] };
        let status =
            unsafe { call(&plant().api, inst.c, requested.as_ptr(), requested.len(), values.0.as_mut_ptr().cast()) };
        assert_error(&inst, status, &[name, "unknown value reference", "4242"], name);
    }
}

// ---- values ------------------------------------------------------------------------------

#[test]
fn non_finite_inputs_and_parameters_are_rejected_and_change_nothing() {
    for name in ["tau_m", "tau_l", "J_m", "K", "C", "g", "theta_l_start"] {
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let inst = instance_in(Phase::Initializing);
            let before = inst.get(name);
            // The rejected value comes second: the first (valid) one must not be written either.
            let status = inst.set_real(&[plant().vr("tau_m"), plant().vr(name)], &[0.5, value]);
            assert_error(&inst, status, &[name, "finite"], &format!("{name} = {value}"));
            assert_eq!(inst.get(name).to_bits(), before.to_bits(), "{name} changed");
            if name != "tau_m" {
                assert_eq!(inst.get("tau_m"), 0.0, "a rejected fmi2SetReal wrote a value");
            }
        }
    }
}

#[test]
fn out_of_range_parameters_are_rejected_with_their_name() {
    let rejected = [
        ("J_m", 0.0),
        ("J_m", -1e-3),
        ("J_l", 0.0),
        ("K", -1.0),
        ("K", 0.0),
        ("C", -0.1),
        ("m_link", -1.0),
        ("d_link", -0.5),
    ];
    for (name, value) in rejected {
        let inst = instance_in(Phase::Initializing);
        assert_error(&inst, inst.set(name, value), &[name], &format!("{name} = {value}"));
    }
    let accepted = [("J_m", 1e-9), ("C", 0.0), ("m_link", 0.0), ("d_link", 0.0), ("g", -9.81)];
    for (name, value) in accepted {
        let inst = instance_in(Phase::Initializing);
        inst.ok(inst.set(name, value), &format!("{name} = {value}"));
        inst.ok(inst.exit_initialization_mode(), &format!("exit with {name} = {value}"));
    }
}

#[test]
fn only_tunable_parameters_and_inputs_can_change_after_initialization() {
    for (name, value, words) in [
        ("K", 5.0, Some("fixed")),
        ("J_m", 0.002, Some("fixed")),
        ("d_link", 1.0, Some("fixed")),
        ("theta_l_start", 1.0, Some("fixed")),
        ("theta_l", 1.0, Some("output")),
        ("tau_s", 1.0, Some("output")),
        ("C", 0.05, None),
        ("m_link", 0.5, None),
        ("tau_m", 0.1, None),
    ] {
        let inst = instance_in(Phase::Stepping);
        let status = inst.set(name, value);
        match words {
            Some(word) => assert_error(&inst, status, &[name, word], &format!("{name} after initialization")),
            None => {
                inst.ok(status, &format!("{name} after initialization"));
                assert_eq!(inst.get(name), value);
            }
        }
    }
    // The tuned damping is in the very next output: tau_s = K·Δθ + C·Δω.
    let inst = instance_in(Phase::Stepping);
    let shaft = |inst: &Instance, c: f64| {
        10.658 * (inst.get("theta_m") - inst.get("theta_l")) + c * (inst.get("omega_m") - inst.get("omega_l"))
    };
    inst.ok(inst.set("C", 0.05), "fmi2SetReal(C)");
    assert!((inst.get("tau_s") - shaft(&inst, 0.05)).abs() < 1e-12, "tau_s does not use the new C");
    inst.run([1e-3]);
}

#[test]
fn setup_experiment_with_bad_arguments_is_rejected() {
    for (what, tolerance, start, stop, word) in [
        ("tolerance 0", Some(0.0), 0.0, None, "tolerance"),
        ("tolerance negative", Some(-1e-6), 0.0, None, "tolerance"),
        ("tolerance NaN", Some(f64::NAN), 0.0, None, "tolerance"),
        ("tolerance 1.5", Some(1.5), 0.0, None, "tolerance"),
        ("start NaN", None, f64::NAN, None, "startTime"),
        ("start infinite", None, f64::INFINITY, None, "startTime"),
        ("stop before start", None, 1.0, Some(0.5), "stopTime"),
        ("stop NaN", None, 0.0, Some(f64::NAN), "stopTime"),
    ] {
        let inst = instance_in(Phase::Instantiated);
        assert_error(&inst, inst.setup_experiment(tolerance, start, stop), &["fmi2SetupExperiment", word], what);
        inst.ok(inst.reset(), "fmi2Reset");
    }
}

// ---- doStep ------------------------------------------------------------------------------

#[test]
fn do_step_with_bad_arguments_is_rejected() {
    let t = 1e-3; // instance_in(Stepping) made one step
    for (what, at, h, word) in [
        ("h = 0", t, 0.0, "communicationStepSize"),
        ("h < 0", t, -1e-3, "communicationStepSize"),
        ("h NaN", t, f64::NAN, "communicationStepSize"),
        ("h infinite", t, f64::INFINITY, "communicationStepSize"),
        ("t ahead", t + 1e-3, 1e-3, "currentCommunicationPoint"),
        ("t behind", 0.0, 1e-3, "currentCommunicationPoint"),
        ("t NaN", f64::NAN, 1e-3, "currentCommunicationPoint"),
    ] {
        let inst = instance_in(Phase::Stepping);
        assert_error(&inst, inst.do_step(at, h), &["fmi2DoStep", word], what);
        assert_error_state_then_recovery(inst, what);
    }
}

#[test]
fn do_step_outside_step_mode_is_rejected() {
    for phase in [Phase::Instantiated, Phase::Initializing, Phase::Terminated] {
        let inst = instance_in(phase);
        let t = if matches!(phase, Phase::Terminated) { 1e-3 } else { 0.0 };
        assert_error(&inst, inst.do_step(t, 1e-3), &["fmi2DoStep", "not allowed"], &format!("{phase:?}"));
        inst.ok(inst.reset(), "fmi2Reset");
    }
}

// ---- instantiation ----------------------------------------------------------------------

#[test]
fn wrong_instantiation_arguments_give_null_and_a_message() {
    let fmu = plant();
    let zero_guid = "{00000000-0000-0000-0000-000000000000}";
    // The plant serves Model Exchange as well; a Co-Simulation-only FMU refuses it (below).
    let cases: [(&str, &CStr, fmi2Type, &str, &str); 4] = [
        ("wrong GUID", c"guid", fmi2CoSimulation, zero_guid, zero_guid),
        ("'%' in the GUID", c"percent", fmi2CoSimulation, "100%d", "100%%d"),
        ("unknown fmuType", c"type7", 7, &fmu.guid, "fmuType 7"),
        ("empty instance name", c"", fmi2CoSimulation, &fmu.guid, "instanceName"),
    ];
    for (what, name, ty, guid, word) in cases {
        let log = Arc::new(Log::default());
        let c = fmu.instantiate_raw(&log, name, ty, guid, true);
        assert!(c.is_null(), "{what}: an instance was made");
        let records = log.records();
        let refusal =
            records.iter().find(|r| r.status == fmi2Error).unwrap_or_else(|| panic!("{what}: nothing logged"));
        assert!(refusal.message.contains(word), "{what}: {:?} does not contain {word:?}", refusal.message);
        assert_eq!((refusal.category.as_str(), refusal.environment), ("logStatusError", log.environment()));
    }
    // Model Exchange from a Co-Simulation-only FMU (the controller).
    let controller = Fmu::load(CONTROLLER);
    let log = Arc::new(Log::default());
    assert!(controller.instantiate_raw(&log, c"me", fmi2ModelExchange, &controller.guid, true).is_null());
    assert!(
        log.errors().iter().any(|m| m.contains("fmuType 0") && m.contains("Co-Simulation FMU only")),
        "{:?}",
        log.errors()
    );

    // NULL strings, and no callbacks at all.
    let log = Arc::new(Log::default());
    let functions = log.callbacks();
    let guid = CString::new(fmu.guid.clone()).unwrap();
    let raw: [(&str, *const c_char, *const c_char, *const fmi2CallbackFunctions); 3] = [
        ("NULL instance name", null(), guid.as_ptr(), &functions),
        ("NULL GUID", c"x".as_ptr(), null(), &functions),
        ("NULL functions", c"x".as_ptr(), guid.as_ptr(), null()),
    ];
    for (what, name, guid, functions) in raw {
        let c = unsafe {
            (fmu.api.fmi2Instantiate)(name, fmi2CoSimulation, guid, c"".as_ptr(), functions, fmi2False, fmi2False)
        };
        assert!(c.is_null(), "{what}: an instance was made");
    }
    let messages = log.errors();
    assert!(messages.iter().any(|m| m.contains("instanceName is NULL")), "{messages:?}");
    assert!(messages.iter().any(|m| m.contains("fmuGUID is NULL")), "{messages:?}");
}

// ---- debug logging -----------------------------------------------------------------------

#[test]
fn set_debug_logging_accepts_declared_categories_only() {
    let declared: Vec<CString> = plant().log_categories.iter().map(|c| CString::new(c.as_str()).unwrap()).collect();
    let declared: Vec<&CStr> = declared.iter().map(CString::as_c_str).collect();
    let inst = instance_in(Phase::Stepping);
    inst.ok(inst.set_debug_logging(true, &[]), "no categories");
    inst.ok(inst.set_debug_logging(true, &declared), "all declared categories");
    for category in &declared {
        inst.ok(inst.set_debug_logging(true, &[category]), &format!("{category:?}"));
        inst.ok(inst.set_debug_logging(false, &[category]), &format!("{category:?} off"));
    }
    let status = inst.set_debug_logging(true, &[c"logCalls", c"logEverything"]);
    assert_error(&inst, status, &["logEverything", "logStatusError", "logCalls"], "unknown category");
    assert_error_state_then_recovery(inst, "unknown log category");

    let with_null = [c"logCalls".as_ptr(), null()];
    for (what, categories, n) in [("a NULL category name", with_null.as_ptr(), 2), ("NULL categories", null(), 1)] {
        let inst = instance_in(Phase::Stepping);
        let status = unsafe { (inst.api().fmi2SetDebugLogging)(inst.c, fmi2True, n, categories) };
        assert_error(&inst, status, &["NULL"], what);
    }
}

#[test]
fn debug_logging_follows_fmi2_set_debug_logging() {
    let inst = instance_in(Phase::Stepping); // instantiated with loggingOn = fmi2False
    let calls_logged = |inst: &Instance| {
        inst.log.clear();
        inst.get("theta_l");
        inst.log.records().iter().any(|r| r.category == "logCalls" && r.message.contains("fmi2GetReal"))
    };
    assert!(!calls_logged(&inst), "loggingOn = fmi2False: no debug messages");
    for (on, categories, expected) in [
        (true, &[][..], true),
        (true, &[c"logStatusWarning"][..], false),
        (true, &[c"logCalls"][..], true),
        (false, &[][..], false),
        (true, &[c"logCalls", c"logStatusWarning"][..], true),
        (false, &[c"logCalls"][..], false),
    ] {
        inst.ok(inst.set_debug_logging(on, categories), "fmi2SetDebugLogging");
        assert_eq!(calls_logged(&inst), expected, "after fmi2SetDebugLogging({on}, {categories:?})");
    }
    assert_error(&inst, inst.set("K", 1.0), &["K"], "errors are logged with debug logging off");
}

#[test]
fn a_percent_sign_reaches_the_logger_doubled() {
    let inst = instance_in(Phase::Stepping);
    let status = inst.set_debug_logging(true, &[c"50% of %s"]);
    assert_error(&inst, status, &["\"50%% of %%s\""], "'%' in a message");
    assert!(
        inst.log.messages().iter().all(|m| m.matches('%').count() % 2 == 0),
        "a lone '%': {:?}",
        inst.log.messages()
    );
}

// ---- error state and recovery -------------------------------------------------------------

#[test]
fn after_any_error_the_instance_is_in_the_error_state_and_recovers_with_reset() {
    type Provoke = fn(&Instance) -> fmi2Status;
    let provocations: [(&str, Provoke); 10] = [
        ("unknown vr", |i| i.set_real(&[4242], &[1.0])),
        ("NaN input", |i| i.set("tau_m", f64::NAN)),
        ("fixed parameter", |i| i.set("K", 1.0)),
        ("output set", |i| i.set("theta_l", 1.0)),
        ("doStep h = 0", |i| i.do_step(1e-3, 0.0)),
        ("doStep at a wrong time", |i| i.do_step(5.0, 1e-3)),
        ("setupExperiment while stepping", |i| i.setup_experiment(None, 0.0, None)),
        ("exitInitializationMode twice", |i| i.exit_initialization_mode()),
        ("unknown log category", |i| i.set_debug_logging(true, &[c"nope"])),
        ("fmi2CancelStep", |i| unsafe { (i.api().fmi2CancelStep)(i.c) }),
    ];
    for (what, provoke) in provocations {
        let inst = instance_in(Phase::Stepping);
        assert_error(&inst, provoke(&inst), &[], what);
        assert_error_state_then_recovery(inst, what);
    }
}

#[test]
fn functions_that_are_not_provided_say_so() {
    let names = [
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2CancelStep",
    ];
    for (name, call) in component_calls().into_iter().filter(|(n, _)| names.contains(n)) {
        let inst = instance_in(Phase::Stepping);
        assert_error(&inst, call(&plant().api, inst.c), &[name], name);
        inst.ok(inst.reset(), "fmi2Reset");
    }
}

#[test]
fn status_functions() {
    let inst = instance_in(Phase::Stepping);
    let rows = inst.run([2e-3, 5e-4, 1e-3]);
    assert_eq!(inst.time(), Ok(rows.last().unwrap().0), "fmi2LastSuccessfulTime is the FMU's time");
    assert_eq!(inst.time(), Ok(1e-3 + 2e-3 + 5e-4 + 1e-3));

    let api = inst.api();
    let (mut status, mut real, mut int, mut boolean, mut string) = (fmi2OK, 0.0, 0, fmi2True, null());
    unsafe {
        assert_eq!((api.fmi2GetBooleanStatus)(inst.c, fmi2Terminated, &mut boolean), fmi2OK);
        assert_eq!(boolean, fmi2False);
        // Statuses this synchronous FMU does not have: fmi2Discard, as the standard says.
        assert_eq!((api.fmi2GetStatus)(inst.c, fmi2DoStepStatus, &mut status), fmi2Discard);
        assert_eq!((api.fmi2GetRealStatus)(inst.c, fmi2DoStepStatus, &mut real), fmi2Discard);
        assert_eq!((api.fmi2GetIntegerStatus)(inst.c, fmi2DoStepStatus, &mut int), fmi2Discard);
        assert_eq!((api.fmi2GetStringStatus)(inst.c, fmi2PendingStatus, &mut string), fmi2Discard);
        assert_eq!((api.fmi2GetRealStatus)(inst.c, fmi2LastSuccessfulTime, null_mut()), fmi2Error, "NULL value");
    }
    let inst = instance_in(Phase::Stepping);
    let status = unsafe { (api.fmi2GetRealStatus)(inst.c, 99, &mut real) };
    assert_error(&inst, status, &["99"], "an unknown status kind");

    let inst = instance_in(Phase::Terminated);
    assert_eq!(inst.time(), Ok(1e-3), "fmi2LastSuccessfulTime after fmi2Terminate");
}

/// An importer that hands the FMU uninitialized memory as input values: no FMU can tell, but
/// MemorySanitizer must report the FMU's first use of them (its check that they are finite),
/// inside the FMU's library. scripts/msan.sh runs it and requires that report, so that a clean
/// run of the suite means the libraries were instrumented and shared the test's runtime. Never
/// run otherwise.
#[test]
#[ignore = "uninitialized memory handed to an FMU (undefined behaviour): only scripts/msan.sh runs it"]
fn msan_sees_an_fmu_read_uninitialized_inputs() {
    let fmu = plant();
    let inst = fmu.instantiate("msan canary");
    inst.initialize(None, &[]);
    let values = std::mem::MaybeUninit::<[f64; 1]>::uninit();
    let vr = [fmu.vr("tau_m")];
    // SAFETY: not sound, on purpose: the FMU reads a value that was never written.
    let status = unsafe { (inst.api().fmi2SetReal)(inst.c, vr.as_ptr(), 1, values.as_ptr().cast()) };
    assert!(status == fmi2OK || status == fmi2Error);
}
